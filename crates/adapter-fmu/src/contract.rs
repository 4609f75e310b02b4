//! The I/O contract of a controller FMU: the one table the mapping reads
//! ([`crate::fmu_controller`] looks every row up in the FMU's model description, checks its
//! causality, type and unit, and reads or writes the field the row names).
//!
//! | variable | causality | type | unit | required | the adapter's field |
//! |---|---|---|---|---|---|
//! | `x`, `y`, `z` | input | Real | m | yes | measured position (z up) |
//! | `vx`, `vy`, `vz` | input | Real | m/s | yes | measured velocity |
//! | `theta`, `phi`, `psi` | input | Real | rad | yes | measured pitch, roll, yaw |
//! | `theta_dot`, `phi_dot`, `psi_dot` | input | Real | rad/s | yes | measured rates |
//! | `x_ref`, `y_ref`, `z_ref` | input | Real | m | yes | reference position |
//! | `psi_ref` | input | Real | rad | yes | reference yaw |
//! | `vx_ref`, `vy_ref` | input | Real | m/s | yes | velocity feed-forward |
//! | `ax_ref`, `ay_ref` | input | Real | m/s2 | yes | acceleration feed-forward |
//! | `u1`..`u4` | output | Real | (none) | yes | the PWM commands sent |
//! | `saturated` | output | Boolean | | yes | a PWM hit its limit |
//! | `alpha_hat_pitch`, `alpha_hat_roll` | output | Real | 1/kg.m2 | no | the estimates |
//! | `theta_ref`, `phi_ref` | output | Real | rad | no | the attitude references |
//! | `u_theta`, `u_phi`, `u_z`, `u_psi` | output | Real | (none) | no | the virtual inputs |
//! | `beta_pitch[1..n]`, `beta_roll[1..n]` | output | Real | (none) | no | the mixing weights |
//!
//! An optional output the FMU lacks is logged as NaN (its columns are there, empty of
//! meaning); the mixing weights have as many log columns as the FMU has `beta_pitch[i]`.

/// Which way a variable goes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Direction {
    Input,
    Output,
}

/// A contract variable's FMI type.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    Real,
    Boolean,
}

/// The adapter's field a variable reads or fills.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Field {
    /// `Measurements` in its interface order (`Measurements::NAMES`).
    Measured(usize),
    /// `References`: x, y, z, psi, vx, vy, ax, ay.
    Reference(usize),
    /// `pwm[i]`.
    Pwm(usize),
    Saturated,
    AlphaHatPitch,
    AlphaHatRoll,
    ThetaRef,
    PhiRef,
    UTheta,
    UPhi,
    UZ,
    UPsi,
    /// `beta_pitch[1..n]` (the row's name is the array's: `beta_pitch[i]` in the FMU).
    BetaPitch,
    BetaRoll,
}

/// One row of the contract.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Row {
    pub name: &'static str,
    pub direction: Direction,
    pub kind: Kind,
    /// The declared unit; `None`: the variable declares none (or any, for a Boolean).
    pub unit: Option<&'static str>,
    pub required: bool,
    pub field: Field,
}

const fn input(name: &'static str, unit: &'static str, field: Field) -> Row {
    Row {
        name,
        direction: Direction::Input,
        kind: Kind::Real,
        unit: Some(unit),
        required: true,
        field,
    }
}

const fn output(
    name: &'static str,
    unit: Option<&'static str>,
    required: bool,
    field: Field,
) -> Row {
    Row {
        name,
        direction: Direction::Output,
        kind: Kind::Real,
        unit,
        required,
        field,
    }
}

use Field::*;

/// The contract, in the order the mapping reads it.
pub const CONTRACT: [Row; 35] = [
    input("x", "m", Measured(0)),
    input("y", "m", Measured(1)),
    input("z", "m", Measured(2)),
    input("vx", "m/s", Measured(3)),
    input("vy", "m/s", Measured(4)),
    input("vz", "m/s", Measured(5)),
    input("theta", "rad", Measured(6)),
    input("phi", "rad", Measured(7)),
    input("psi", "rad", Measured(8)),
    input("theta_dot", "rad/s", Measured(9)),
    input("phi_dot", "rad/s", Measured(10)),
    input("psi_dot", "rad/s", Measured(11)),
    input("x_ref", "m", Reference(0)),
    input("y_ref", "m", Reference(1)),
    input("z_ref", "m", Reference(2)),
    input("psi_ref", "rad", Reference(3)),
    input("vx_ref", "m/s", Reference(4)),
    input("vy_ref", "m/s", Reference(5)),
    input("ax_ref", "m/s2", Reference(6)),
    input("ay_ref", "m/s2", Reference(7)),
    output("u1", None, true, Pwm(0)),
    output("u2", None, true, Pwm(1)),
    output("u3", None, true, Pwm(2)),
    output("u4", None, true, Pwm(3)),
    Row {
        name: "saturated",
        direction: Direction::Output,
        kind: Kind::Boolean,
        unit: None,
        required: true,
        field: Saturated,
    },
    output("alpha_hat_pitch", Some("1/kg.m2"), false, AlphaHatPitch),
    output("alpha_hat_roll", Some("1/kg.m2"), false, AlphaHatRoll),
    output("theta_ref", Some("rad"), false, ThetaRef),
    output("phi_ref", Some("rad"), false, PhiRef),
    output("u_theta", None, false, UTheta),
    output("u_phi", None, false, UPhi),
    output("u_z", None, false, UZ),
    output("u_psi", None, false, UPsi),
    output("beta_pitch", None, false, BetaPitch),
    output("beta_roll", None, false, BetaRoll),
];
