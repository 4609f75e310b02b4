//! The paper's experiment in one process: estimates converge, the square is tracked, z holds.

use mixing_adaptive::closed_loop::{run, summarise, ClosedLoopConfig};

/// Runs the 93 s experiment at 2 kHz for true 1/J = `inv_j` on both axes and checks the
/// closed-loop criteria of the core issue.
fn check_experiment(inv_j: f64) {
    let cfg = ClosedLoopConfig::paper_experiment(1.0 / inv_j, 1.0 / inv_j);
    let records = run(&cfg).unwrap();
    assert_eq!(records.len(), 186_000);
    // "After take-over": the first second is the start transient (none here: hover start).
    let s = summarise(&records, 1.0);
    let rel = |a: f64| (a - inv_j).abs() / inv_j;
    assert!(
        rel(s.final_alpha_hat_pitch) < 0.05,
        "pitch α̂ = {}",
        s.final_alpha_hat_pitch
    );
    assert!(
        rel(s.final_alpha_hat_roll) < 0.05,
        "roll α̂ = {}",
        s.final_alpha_hat_roll
    );
    assert!(s.xy_rms < 0.02, "x–y RMS {} m", s.xy_rms);
    assert!(s.z_max_error < 0.01, "z error {} m", s.z_max_error);
    assert_eq!(s.saturated_samples, 0);
    // The vehicle really flew the square: it reached the far corner.
    let far = records
        .iter()
        .find(|r| (r.time - 40.0).abs() < 1e-9)
        .unwrap();
    assert!((far.measured.x - 0.5).abs() < 0.02 && (far.measured.y - 0.5).abs() < 0.02);
}

#[test]
fn nominal_inertia() {
    check_experiment(1.0 / 0.03);
}

#[test]
fn light_inertia_fifteen() {
    check_experiment(15.0);
}

#[test]
fn heavy_inertia_forty_five() {
    check_experiment(45.0);
}

#[test]
fn fixed_mode_keeps_its_candidate_and_does_not_adapt() {
    let mut cfg = ClosedLoopConfig::paper_experiment(1.0 / 45.0, 1.0 / 45.0);
    cfg.controller.adaptive = false;
    cfg.controller.fixed_candidate = 2;
    cfg.duration = Some(30.0);
    let records = run(&cfg).unwrap();
    let last = records.last().unwrap().output;
    assert_eq!(last.alpha_hat_pitch, 25.0);
    assert_eq!(last.beta_pitch[1], 1.0);
    assert_eq!(last.beta_pitch.iter().sum::<f64>(), 1.0);
}

#[test]
fn same_configuration_same_run_bit_for_bit_even_with_noise() {
    let mut cfg = ClosedLoopConfig::default();
    cfg.plant.noise.seed = 42;
    cfg.plant.noise.position_std = 1e-3;
    cfg.plant.noise.rate_std = 1e-3;
    cfg.duration = Some(10.0);
    let a = run(&cfg).unwrap();
    let b = run(&cfg).unwrap();
    assert_eq!(a, b);
    cfg.plant.noise.seed = 43;
    assert_ne!(a, run(&cfg).unwrap());
}
