//! The LQR design reproduces the paper's printed fixed-loop gains (section IV B, C).

use mixing_adaptive::control::axis_model::{axis_matrices, design_axis};
use mixing_adaptive::control::lqr::{lqr, LqrError};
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
    // A structural fact of this model (NOTES.md): k1 = √(q1/R).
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
