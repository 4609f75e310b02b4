//! The LQR design reproduces the paper's printed fixed-loop gains (section IV B, C), and the
//! discrete design at the sample period tends to them as the period shrinks.

use mixing_adaptive::control::axis_model::{axis_matrices, design_axis, sampled_spectral_radius};
use mixing_adaptive::control::lqr::{lqr, LqrError};
use mixing_adaptive::control::sampled_design::design_axis_sampled;
use mixing_adaptive::VehicleParams;
use nalgebra::{Matrix4, Vector4};

fn assert_four_digits(got: [f64; 4], printed: [f64; 4]) {
    for (g, p) in got.iter().zip(printed) {
        // "To the printed 4 digits": rounding to 4 decimals gives the printed value.
        assert!(
            (g - p).abs() <= 0.5e-4 + 1e-12,
            "got {got:?}, printed {printed:?}"
        );
    }
}

#[test]
fn altitude_gains_match_the_paper() {
    let v = VehicleParams::default();
    let sol = design_axis(
        v.sigma_altitude(),
        v.w,
        &[180.0, 0.0, 25000.0, 40.0],
        12000.0,
    )
    .unwrap();
    assert!(
        sol.relative_residual < 1e-9,
        "residual {}",
        sol.relative_residual
    );
    let k = sol.gain;
    assert_four_digits([k[0], k[1], k[2], k[3]], [0.1225, 0.5966, 1.4532, 7.2120]);
}

#[test]
fn yaw_gains_match_the_paper() {
    let v = VehicleParams::default();
    assert_eq!(v.sigma_yaw(), 48000.0);
    let sol = design_axis(v.sigma_yaw(), v.w, &[400.0, 0.0, 15000.0, 40.0], 2000.0).unwrap();
    assert!(
        sol.relative_residual < 1e-9,
        "residual {}",
        sol.relative_residual
    );
    let k = sol.gain;
    assert_four_digits([k[0], k[1], k[2], k[3]], [0.4472, 1.5655, 2.7402, 131.4320]);
}

#[test]
fn integrator_gain_is_sqrt_q1_over_r() {
    // A structural fact of this model (docs/src/control/equations.md): k1 = √(q1/R).
    let sol = design_axis(1600.0, 15.0, &[1.0, 10.0, 0.0, 2200.0], 3000.0).unwrap();
    assert!((sol.gain[0] - (1.0f64 / 3000.0).sqrt()).abs() < 1e-10);
}

#[test]
fn riccati_residual_is_tiny_for_every_candidate_design_point() {
    for centre in [5.0, 12.0, 19.0, 26.0, 33.0, 40.0, 46.0] {
        let sol = design_axis(48.0 * centre, 15.0, &[1.0, 10.0, 0.0, 2200.0], 3000.0).unwrap();
        assert!(
            sol.relative_residual < 1e-9,
            "α = {centre}: {}",
            sol.relative_residual
        );
    }
}

#[test]
fn a_pair_without_stabilising_solution_is_an_error() {
    // σ = 0 cuts the actuator off from the attitude: the double integrator is uncontrollable.
    let (a, b) = axis_matrices(0.0, 15.0);
    let q = Matrix4::from_diagonal(&Vector4::new(1.0, 1.0, 1.0, 1.0));
    let e = lqr(&a, &b, &q, 1.0).unwrap_err();
    assert!(matches!(e, LqrError::NoStabilisingSolution(_)), "{e}");
}

#[test]
fn discrete_design_tends_to_the_continuous_fixed_loop_gains_as_the_sample_period_shrinks() {
    // The continuous gains are the paper's printed ones (tests above).
    let v = VehicleParams::default();
    let loops = [
        (v.sigma_altitude(), [180.0, 0.0, 25000.0, 40.0], 12000.0),
        (v.sigma_yaw(), [400.0, 0.0, 15000.0, 40.0], 2000.0),
    ];
    for (sigma, q, r) in loops {
        let continuous = design_axis(sigma, v.w, &q, r).unwrap().gain;
        let worst = |ts: f64| {
            let sol = design_axis_sampled(sigma, v.w, &q, r, ts).unwrap();
            assert!(
                sol.relative_residual < 1e-12,
                "residual {}",
                sol.relative_residual
            );
            (0..4)
                .map(|i| (sol.gain[i] - continuous[i]).abs() / continuous[i])
                .fold(0.0, f64::max)
        };
        // First order in Ts: the yaw loop's poles are at ~1400 rad/s, so 1 µs is 0.1 %.
        let (coarse, fine) = (worst(1e-5), worst(1e-6));
        assert!(fine < 2e-3, "σ = {sigma}: {fine} at 1 µs");
        assert!(
            fine < 0.2 * coarse,
            "σ = {sigma}: {coarse} at 10 µs, {fine} at 1 µs"
        );
    }
}

#[test]
fn discrete_design_stabilises_the_yaw_loop_where_the_paper_gains_do_not() {
    let v = VehicleParams::default();
    let (q, r) = ([400.0, 0.0, 15000.0, 40.0], 2000.0);
    let paper = design_axis(v.sigma_yaw(), v.w, &q, r).unwrap().gain;
    let paper = [paper[0], paper[1], paper[2], paper[3]];
    for ts in [2e-3, 4e-3, 1e-2] {
        let sol = design_axis_sampled(v.sigma_yaw(), v.w, &q, r, ts).unwrap();
        let k = [sol.gain[0], sol.gain[1], sol.gain[2], sol.gain[3]];
        assert!(
            sampled_spectral_radius(v.sigma_yaw(), v.w, &paper, ts) > 1.0,
            "Ts = {ts}"
        );
        let rho = sampled_spectral_radius(v.sigma_yaw(), v.w, &k, ts);
        assert!(rho < 1.0, "Ts = {ts}: ρ = {rho}");
        assert!((rho - sol.spectral_radius).abs() < 1e-12);
    }
}
