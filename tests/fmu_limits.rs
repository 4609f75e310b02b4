//! The min/max the model descriptions declare are the core's ranges (`mixing_adaptive::limits`),
//! and the packaged FMUs enforce exactly them at fmi2SetReal: so XML, binding and core cannot
//! drift apart.

mod fmu_support;

use fmi2_description::model::{Causality, VarType};
use fmu_support::*;
use mixing_adaptive::limits::{self, Range};

/// The core range each Real input/parameter of each FMU must declare (written out here, on
/// purpose, as the independent statement the three others are checked against).
fn core_range(fmu: &str, name: &str) -> Range {
    use limits::*;
    let shared = match name {
        "Jx" | "Jy" | "Jz" => Some(INERTIA),
        "K" => Some(THRUST_GAIN),
        "K_psi" => Some(YAW_GAIN),
        "w" => Some(BANDWIDTH),
        "l" => Some(ARM_LENGTH),
        "m" => Some(MASS),
        "g" => Some(GRAVITY),
        _ => None,
    };
    if let Some(r) = shared {
        return r;
    }
    let indexed = |prefix: &str| name.starts_with(prefix) && name.ends_with(']');
    if fmu == CONTROLLER {
        match name {
            "x" | "y" | "z" | "x_ref" | "y_ref" | "z_ref" => POSITION,
            "square_x0" | "square_y0" | "square_side" | "square_altitude" => POSITION,
            "vx" | "vy" | "vz" | "vx_ref" | "vy_ref" => VELOCITY,
            "theta" | "phi" | "psi" | "psi_ref" | "square_yaw" => ANGLE,
            "theta_dot" | "phi_dot" | "psi_dot" => RATE,
            "ax_ref" | "ay_ref" => ACCELERATION,
            "sample_period" => SAMPLE_PERIOD,
            "lambda" => LAMBDA,
            "p0" => COVARIANCE,
            "alpha_hat0" | "alpha_min" | "alpha_max" => ALPHA,
            "forgetting" => FORGETTING,
            "kp" | "kd" => OUTER_GAIN,
            "angle_limit" => ANGLE_LIMIT,
            "pwm_min" | "pwm_max" => PWM,
            "candidate_r" | "altitude_r" | "yaw_r" => LQR_R,
            "leg_duration" => LEG_DURATION,
            _ if indexed("Omega_min[") || indexed("Omega_max[") => ALPHA,
            _ if ["k_int[", "k_err[", "k_rate[", "k_v["]
                .iter()
                .any(|p| indexed(p)) =>
            {
                GAIN
            }
            _ if ["candidate_q[", "altitude_q[", "yaw_q["]
                .iter()
                .any(|p| indexed(p)) =>
            {
                LQR_Q
            }
            _ if indexed("leg_start[") => TRAJECTORY_TIME,
            _ => panic!("{fmu}: no core range for {name}"),
        }
    } else if fmu == "WindDisturbance" {
        match name {
            "z" => POSITION,
            "steady_x" | "steady_y" | "steady_z" => WIND_SPEED,
            "gust_x_amplitude" | "gust_y_amplitude" | "gust_z_amplitude" => WIND_SPEED,
            "gust_x_duration" | "gust_y_duration" | "gust_z_duration" => GUST_DURATION,
            "gust_x_start" | "gust_y_start" | "gust_z_start" => TRAJECTORY_TIME,
            "w20" => W20,
            "heading" => ANGLE,
            "sample_period" => SAMPLE_PERIOD,
            _ => panic!("{fmu}: no core range for {name}"),
        }
    } else {
        match name {
            "u1" | "u2" | "u3" | "u4" => PWM,
            "wind_x" | "wind_y" | "wind_z" => VELOCITY,
            "x0" | "y0" | "z0" => POSITION,
            "vx0" | "vy0" | "vz0" => VELOCITY,
            "theta0" | "phi0" | "psi0" => ANGLE,
            "theta_dot0" | "phi_dot0" | "psi_dot0" => RATE,
            "T1_0" | "T2_0" | "T3_0" | "T4_0" => THRUST,
            "d_theta" | "d_phi" | "d_psi" | "d_x" | "d_y" | "d_z" => DRAG,
            "max_substep" => MAX_SUBSTEP,
            "noise_position_std" => NOISE_POSITION_STD,
            "noise_velocity_std" => NOISE_VELOCITY_STD,
            "noise_angle_std" => NOISE_ANGLE_STD,
            "noise_rate_std" => NOISE_RATE_STD,
            _ => panic!("{fmu}: no core range for {name}"),
        }
    }
}

fn settable_reals(fmu: &Fmu) -> Vec<&fmi2_description::model::ScalarVariable> {
    fmu.variables()
        .iter()
        .filter(|v| v.var_type() == Some(VarType::Real))
        .filter(|v| matches!(v.causality, Causality::Input | Causality::Parameter))
        .collect()
}

#[test]
fn declared_min_max_are_the_core_ranges() {
    for fmu in all() {
        for v in settable_reals(fmu) {
            let r = v.real.as_ref().unwrap();
            let want = core_range(fmu.id, &v.name);
            assert_eq!(
                (r.min, r.max),
                (Some(want.min), Some(want.max)),
                "{}: {} declares min/max {:?}/{:?}, the core allows {want}",
                fmu.id,
                v.name,
                r.min,
                r.max
            );
        }
    }
}

#[test]
fn each_fmu_accepts_exactly_its_declared_range_at_set_real() {
    for fmu in all() {
        let i = Instance::new(fmu);
        for v in settable_reals(fmu) {
            let r = v.real.as_ref().unwrap();
            let (min, max) = (r.min.unwrap(), r.max.unwrap());
            let vr = v.value_reference;
            for ok in [min, max] {
                i.expect(i.set_real(vr, ok), OK, &format!("{} = {ok:e}", v.name));
            }
            for bad in [min.next_down(), max.next_up()] {
                i.expect(i.set_real(vr, bad), ERROR, &format!("{} = {bad:e}", v.name));
                i.assert_logged(ERROR, &format!("{} = {bad:?}: must be in [", v.name));
            }
            assert_eq!(
                i.get_real(vr),
                max,
                "{}: a refused value was stored",
                v.name
            );
        }
    }
}
