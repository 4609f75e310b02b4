//! Invalid configuration values are refused with an error naming the field.

use mixing_adaptive::closed_loop::ClosedLoopConfig;
use mixing_adaptive::config::CandidateDesign;
use mixing_adaptive::{Controller, ControllerConfig, Plant, PlantConfig};

fn controller_error(edit: impl FnOnce(&mut ControllerConfig)) -> (String, String) {
    let mut cfg = ControllerConfig::default();
    edit(&mut cfg);
    let e = Controller::new(&cfg).unwrap_err();
    (e.field, e.message)
}

#[test]
fn non_positive_or_nan_physical_values() {
    assert_eq!(controller_error(|c| c.vehicle.jx = 0.0).0, "vehicle.jx");
    assert_eq!(controller_error(|c| c.vehicle.jy = -0.03).0, "vehicle.jy");
    assert_eq!(controller_error(|c| c.vehicle.m = f64::NAN).0, "vehicle.m");
    assert_eq!(controller_error(|c| c.vehicle.m = 0.0).0, "vehicle.m");
    let mut p = PlantConfig::default();
    p.vehicle.jz = -1.0;
    assert_eq!(Plant::new(&p).unwrap_err().field, "vehicle.jz");
}

#[test]
fn sample_period_must_be_positive() {
    assert_eq!(
        controller_error(|c| c.sample_period = 0.0).0,
        "sample_period"
    );
    assert_eq!(
        controller_error(|c| c.sample_period = -1e-3).0,
        "sample_period"
    );
    assert_eq!(
        controller_error(|c| c.sample_period = f64::NAN).0,
        "sample_period"
    );
}

#[test]
fn subsets_empty_unordered_non_overlapping_or_not_covering() {
    let (f, m) = controller_error(|c| c.subsets[2] = [20.0, 20.0]);
    assert_eq!(f, "subsets[2]");
    assert!(m.contains("empty"), "{m}");
    let (f, m) = controller_error(|c| c.subsets[3] = [24.5, 31.0]);
    assert_eq!(f, "subsets[3]");
    assert!(m.contains("does not overlap"), "{m}");
    let (f, m) = controller_error(|c| c.subsets[6] = [42.0, 48.0]);
    assert_eq!(f, "subsets");
    assert!(m.contains("does not cover"), "{m}");
    assert_eq!(controller_error(|c| c.subsets.clear()).0, "subsets");
    assert_eq!(
        controller_error(|c| c.subsets[1][0] = f64::NAN).0,
        "subsets[1]"
    );
}

#[test]
fn gains_estimator_and_limits() {
    assert_eq!(
        controller_error(|c| {
            c.candidate_gains.pop();
        })
        .0,
        "candidate_gains"
    );
    assert_eq!(
        controller_error(|c| c.candidate_gains[4][2] = f64::INFINITY).0,
        "candidate_gains[4][2]"
    );
    assert_eq!(controller_error(|c| c.estimator.p0 = 0.0).0, "estimator.p0");
    assert_eq!(
        controller_error(|c| c.estimator.lambda = -15.0).0,
        "estimator.lambda"
    );
    assert_eq!(
        controller_error(|c| c.estimator.alpha_hat0 = 60.0).0,
        "estimator.alpha_hat0"
    );
    assert_eq!(controller_error(|c| c.pwm_max = -1.0).0, "pwm_max");
    assert_eq!(
        controller_error(|c| c.fixed_candidate = 8).0,
        "fixed_candidate"
    );
    assert_eq!(controller_error(|c| c.altitude.r = 0.0).0, "altitude.r");
    assert_eq!(controller_error(|c| c.outer.kp = f64::NAN).0, "outer.kp");
    let (f, _) = controller_error(|c| {
        c.candidate_design = CandidateDesign::Lqr;
        c.candidate_r = -1.0
    });
    assert_eq!(f, "candidate_r");
}

#[test]
fn yaw_loop_is_refused_at_500_hz_and_accepted_at_2_khz() {
    let (f, m) = controller_error(|c| c.sample_period = 2e-3);
    assert_eq!(f, "sample_period");
    assert!(m.contains("yaw loop"), "{m}");
    let ok = ControllerConfig {
        sample_period: 5e-4,
        ..Default::default()
    };
    assert!(Controller::new(&ok).is_ok());
}

#[test]
fn closed_loop_step_must_be_a_multiple_of_the_sample_period() {
    let cfg = ClosedLoopConfig {
        communication_step: Some(7e-4),
        ..Default::default()
    };
    assert_eq!(
        cfg.samples_per_step().unwrap_err().field,
        "communication_step"
    );
    let cfg = ClosedLoopConfig {
        communication_step: Some(1e-3),
        ..Default::default()
    };
    assert_eq!(cfg.samples_per_step().unwrap(), 2);
}

#[test]
fn configuration_round_trips_through_toml_and_rejects_unknown_fields() {
    let cfg = ClosedLoopConfig::paper_experiment(0.05, 0.02);
    let text = toml::to_string(&cfg).unwrap();
    let back: ClosedLoopConfig = toml::from_str(&text).unwrap();
    assert_eq!(back, cfg);
    let partial: ClosedLoopConfig = toml::from_str("[plant.vehicle]\njx = 0.05\n").unwrap();
    assert_eq!(partial.plant.vehicle.jx, 0.05);
    assert_eq!(partial.controller, ControllerConfig::default());
    let e = toml::from_str::<ClosedLoopConfig>("[controller]\nsample_perod = 1e-3\n").unwrap_err();
    assert!(e.to_string().contains("sample_perod"), "{e}");
}

#[test]
fn overflowing_values_are_refused_not_iterated_forever() {
    // Each passes its own check (finite, > 0) but overflows the design.
    assert_eq!(
        controller_error(|c| c.sample_period = 1e100).0,
        "sample_period"
    );
    // Physically meaningless values are refused by their range, naming the field and the range.
    assert_eq!(
        controller_error(|c| c.vehicle.l = 1e308),
        (
            "vehicle.l".into(),
            "1e308 is outside the allowed range [0.001, 10.0]".into()
        )
    );
    assert_eq!(
        controller_error(|c| c.subsets[0][1] = 1e308),
        (
            "subsets[0]".into(),
            "1e308 is outside the allowed range [0.0, 1000000.0]".into()
        )
    );
}

/// Found by the FMU call-sequence fuzzer (seed 3785378940542091091): a tiny pwm_max was named
/// in a 60-digit decimal.
#[test]
fn messages_print_doubles_compactly() {
    let (field, message) = controller_error(|c| c.pwm_max = 3.077933546026189e-47);
    assert_eq!(field, "pwm_max");
    assert_eq!(
        message,
        "hover needs PWM 0.0286, outside [0.0, 3.077933546026189e-47]"
    );
}
