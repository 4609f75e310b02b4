//! The instrumental-variable estimator with the discrete design and with the delay-aware
//! design, in process, under the robustness map's sensor noise: least squares ends well above
//! the truth, the instrumental estimator within 2 % (the native-master rows with the paper's
//! design are in tests/python/test_estimator_noise.py).

use mixing_adaptive::closed_loop::{run_with, ClosedLoopConfig};
use mixing_adaptive::config::{CommandDelay, EstimatorMethod, GainDesign, ReferenceSource};

const TRUTH: f64 = 100.0 / 3.0;

/// The paper's square at 250 Hz (discrete design) with the map's noise, seed 1; `delay` seconds
/// of command delay in the plant, designed for. Returns the final (pitch, roll) α̂.
fn final_estimates(method: EstimatorMethod, delay: f64) -> (f64, f64) {
    let mut cfg = ClosedLoopConfig::default();
    let c = &mut cfg.controller;
    c.sample_period = 0.004;
    c.design = GainDesign::Discrete;
    c.reference = ReferenceSource::PaperSquare;
    c.command_delay = CommandDelay::Seconds(delay);
    c.estimator.method = method;
    cfg.plant.command_delay = delay;
    let n = &mut cfg.plant.noise;
    (n.seed, n.position_std, n.velocity_std) = (1, 0.001, 0.01);
    (n.angle_std, n.rate_std) = (0.001, 0.01);
    let mut last = (0.0, 0.0);
    run_with(&cfg, |r| {
        last = (r.output.alpha_hat_pitch, r.output.alpha_hat_roll)
    })
    .unwrap();
    last
}

fn error(estimate: f64) -> f64 {
    estimate / TRUTH - 1.0
}

#[test]
fn discrete_design_least_squares_is_biased_and_the_instruments_are_not() {
    let (p, r) = final_estimates(EstimatorMethod::LeastSquares, 0.0);
    assert!(error(p) > 0.1 && error(r) > 0.1, "least squares: {p}, {r}");
    let (p, r) = final_estimates(EstimatorMethod::InstrumentalVariable, 0.0);
    assert!(
        error(p).abs() < 0.02 && error(r).abs() < 0.02,
        "instrumental: {p}, {r}"
    );
}

#[test]
fn delay_aware_design_the_instruments_stay_within_2_percent() {
    let (p, r) = final_estimates(EstimatorMethod::InstrumentalVariable, 0.008);
    assert!(
        error(p).abs() < 0.02 && error(r).abs() < 0.02,
        "instrumental: {p}, {r}"
    );
}
