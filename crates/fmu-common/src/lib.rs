//! Shared by the controller and plant FMU bindings: the FMU variable that a core configuration
//! field (as named in a `ConfigError`) corresponds to, so errors raised by the core at
//! exitInitializationMode name what the user actually set; and the range check both bindings
//! apply at fmi2SetReal, with the core's ranges (`mixing_adaptive::limits`).

use fmi2::binding::{name_of, Table};
use fmi2::ModelError;
use mixing_adaptive::limits::Range;

/// A Real input or parameter must lie in `range` (the model description declares it as
/// min/max); the message names the variable and the range.
pub fn in_range(table: Table, vr: u32, v: f64, range: Range) -> Result<f64, ModelError> {
    if range.contains(v) {
        Ok(v)
    } else {
        Err(ModelError::new(format!(
            "{} = {v:?}: must be in {range}",
            name_of(table, vr)
        )))
    }
}

/// A core configuration error as the FMU reports it: the variable's name (from the model's
/// declarations), then the message.
pub fn config_error<M: fmi2::declare::Declared>(e: &mixing_adaptive::ConfigError) -> ModelError {
    ModelError::new(format!(
        "{}: {}",
        fmi2::declare::variable_for_field::<M>(&e.field),
        e.message
    ))
}

/// As [`config_error`], for a binding whose variables are not declared yet.
pub fn legacy_config_error(e: &mixing_adaptive::ConfigError) -> ModelError {
    ModelError::new(format!("{}: {}", variable_for_field(&e.field), e.message))
}

/// Splits `name[3]rest` into ("name", Some(3), "rest").
fn split_index(field: &str) -> (&str, Option<usize>, &str) {
    if let Some(open) = field.find('[') {
        if let Some(close) = field[open..].find(']') {
            if let Ok(i) = field[open + 1..open + close].parse() {
                return (&field[..open], Some(i), &field[open + close + 1..]);
            }
        }
    }
    (field, None, "")
}

const GAIN_NAMES: [&str; 4] = ["k_int", "k_err", "k_rate", "k_v"];
const DRAG_NAMES: [&str; 6] = ["d_theta", "d_phi", "d_psi", "d_x", "d_y", "d_z"];
const INITIAL_NAMES: [(&str, [&str; 3]); 4] = [
    ("initial.position", ["x0", "y0", "z0"]),
    ("initial.velocity", ["vx0", "vy0", "vz0"]),
    ("initial.attitude", ["theta0", "phi0", "psi0"]),
    ("initial.rates", ["theta_dot0", "phi_dot0", "psi_dot0"]),
];

/// FMU variable name(s) for a core field path (0-based indices become 1-based).
pub fn variable_for_field(field: &str) -> String {
    let (base, index, rest) = split_index(field);
    let one_based = |name: &str| match index {
        Some(i) => format!("{name}[{}]", i + 1),
        None => name.to_string(),
    };
    match base {
        "vehicle.jx" => "Jx".into(),
        "vehicle.jy" => "Jy".into(),
        "vehicle.jz" => "Jz".into(),
        "vehicle.k_thrust" => "K".into(),
        "vehicle.k_yaw" => "K_psi".into(),
        "subsets" => match index {
            Some(i) => format!("Omega_min[{0}]/Omega_max[{0}]", i + 1),
            None => "Omega_min/Omega_max".into(),
        },
        "candidate_gains" => {
            let (_, component, _) = split_index(rest);
            match (index, component) {
                (Some(j), Some(i)) if i < 4 => format!("{}[{}]", GAIN_NAMES[i], j + 1),
                _ => "k_int/k_err/k_rate/k_v".into(),
            }
        }
        "candidate_q" | "leg_start" => one_based(base),
        "altitude.q" => one_based("altitude_q"),
        "altitude.r" => "altitude_r".into(),
        "yaw.q" => one_based("yaw_q"),
        "yaw.r" => "yaw_r".into(),
        "square.start" => match index {
            Some(0) => "square_x0".into(),
            Some(1) => "square_y0".into(),
            _ => "square_x0/square_y0".into(),
        },
        "square.leg_starts" => one_based("leg_start"),
        "square.leg_duration" => "leg_duration".into(),
        "options.drag" => match index {
            Some(i) if i < 6 => DRAG_NAMES[i].into(),
            _ => "d_*".into(),
        },
        "initial.thrust" => match index {
            Some(i) if i < 4 => format!("T{}_0", i + 1),
            _ => "T1_0..T4_0".into(),
        },
        "initial.position" | "initial.velocity" | "initial.attitude" | "initial.rates" => {
            let names = INITIAL_NAMES
                .iter()
                .find(|(b, _)| *b == base)
                .map(|(_, n)| n);
            match (names, index) {
                (Some(n), Some(i)) if i < 3 => n[i].into(),
                _ => "x0..psi_dot0".into(),
            }
        }
        "initial" => "x0..psi_dot0".into(),
        _ => {
            for (prefix, replacement) in [
                ("vehicle.", ""),
                ("estimator.", ""),
                ("outer.", ""),
                ("square.", "square_"),
                ("noise.", "noise_"),
            ] {
                if let Some(tail) = field.strip_prefix(prefix) {
                    return format!("{replacement}{tail}");
                }
            }
            field.to_string()
        }
    }
}

#[cfg(test)]
mod tests {
    use super::variable_for_field as v;

    #[test]
    fn maps_core_fields_to_fmu_variables() {
        assert_eq!(v("vehicle.jx"), "Jx");
        assert_eq!(v("vehicle.k_yaw"), "K_psi");
        assert_eq!(v("vehicle.m"), "m");
        assert_eq!(v("sample_period"), "sample_period");
        assert_eq!(v("subsets[6]"), "Omega_min[7]/Omega_max[7]");
        assert_eq!(v("subsets"), "Omega_min/Omega_max");
        assert_eq!(v("candidate_gains[4][2]"), "k_rate[5]");
        assert_eq!(v("candidate_q[0]"), "candidate_q[1]");
        assert_eq!(v("estimator.alpha_hat0"), "alpha_hat0");
        assert_eq!(v("altitude.q[3]"), "altitude_q[4]");
        assert_eq!(v("yaw.r"), "yaw_r");
        assert_eq!(v("outer.angle_limit"), "angle_limit");
        assert_eq!(v("square.start[1]"), "square_y0");
        assert_eq!(v("square.leg_starts[2]"), "leg_start[3]");
        assert_eq!(v("square.side"), "square_side");
        assert_eq!(v("options.drag[5]"), "d_z");
        assert_eq!(v("noise.rate_std"), "noise_rate_std");
        assert_eq!(v("fixed_candidate"), "fixed_candidate");
        assert_eq!(v("initial.velocity[2]"), "vz0");
        assert_eq!(v("initial.rates[0]"), "theta_dot0");
        assert_eq!(v("initial.thrust[3]"), "T4_0");
    }
}
