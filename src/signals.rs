//! Signals exchanged between controller, plant and their hosts (z-up world frame of the paper).

use crate::control::mixing::MAX_CANDIDATES;
use serde::{Deserialize, Serialize};

/// What the vehicle measures: position, velocity, Euler angles (θ pitch, φ roll, ψ yaw) and rates.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct Measurements {
    pub x: f64,
    pub y: f64,
    pub z: f64,
    pub vx: f64,
    pub vy: f64,
    pub vz: f64,
    pub theta: f64,
    pub phi: f64,
    pub psi: f64,
    pub theta_dot: f64,
    pub phi_dot: f64,
    pub psi_dot: f64,
}

impl Measurements {
    /// Names in the FMU interface order.
    pub const NAMES: [&'static str; 12] = [
        "x",
        "y",
        "z",
        "vx",
        "vy",
        "vz",
        "theta",
        "phi",
        "psi",
        "theta_dot",
        "phi_dot",
        "psi_dot",
    ];

    pub fn to_array(&self) -> [f64; 12] {
        [
            self.x,
            self.y,
            self.z,
            self.vx,
            self.vy,
            self.vz,
            self.theta,
            self.phi,
            self.psi,
            self.theta_dot,
            self.phi_dot,
            self.psi_dot,
        ]
    }

    pub fn from_array(a: &[f64; 12]) -> Self {
        Measurements {
            x: a[0],
            y: a[1],
            z: a[2],
            vx: a[3],
            vy: a[4],
            vz: a[5],
            theta: a[6],
            phi: a[7],
            psi: a[8],
            theta_dot: a[9],
            phi_dot: a[10],
            psi_dot: a[11],
        }
    }

    /// Index of the first non-finite entry, if any.
    pub fn first_non_finite(&self) -> Option<usize> {
        self.to_array().iter().position(|v| !v.is_finite())
    }
}

/// One controller sample's results.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ControllerOutput {
    /// PWM commands after saturation (eq. 5).
    pub pwm: [f64; 4],
    /// Virtual inputs uθ, uφ, uz, uψ as commanded (before saturation of the PWM).
    pub u_theta: f64,
    pub u_phi: f64,
    pub u_z: f64,
    pub u_psi: f64,
    pub theta_ref: f64,
    pub phi_ref: f64,
    pub alpha_hat_pitch: f64,
    pub alpha_hat_roll: f64,
    /// Mixing weights β_j (only the first `candidate count` entries are meaningful).
    pub beta_pitch: [f64; MAX_CANDIDATES],
    pub beta_roll: [f64; MAX_CANDIDATES],
    /// True if any PWM command hit a limit at this sample.
    pub saturated: bool,
}

impl Default for ControllerOutput {
    fn default() -> Self {
        ControllerOutput {
            pwm: [0.0; 4],
            u_theta: 0.0,
            u_phi: 0.0,
            u_z: 0.0,
            u_psi: 0.0,
            theta_ref: 0.0,
            phi_ref: 0.0,
            alpha_hat_pitch: 0.0,
            alpha_hat_roll: 0.0,
            beta_pitch: [0.0; MAX_CANDIDATES],
            beta_roll: [0.0; MAX_CANDIDATES],
            saturated: false,
        }
    }
}
