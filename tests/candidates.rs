//! Table I: the column-order trap, and LQR synthesis of candidates.

use mixing_adaptive::config::{CandidateDesign, TABLE_I, TABLE_I_AS_PRINTED};
use mixing_adaptive::control::axis_model::{axis_matrices, sampled_spectral_radius};
use mixing_adaptive::ControllerConfig;
use nalgebra::{DMatrix, Vector4};

/// Damping ratio of the least-damped closed-loop pole of eq. 6 with u = −kᵀx.
fn min_damping(sigma: f64, k: &[f64; 4]) -> f64 {
    let (a, b) = axis_matrices(sigma, 15.0);
    let closed = a - b * Vector4::from(*k).transpose();
    let eig = DMatrix::from_iterator(4, 4, closed.iter().copied()).complex_eigenvalues();
    eig.iter()
        .map(|l| -l.re / l.norm())
        .fold(f64::INFINITY, f64::min)
}

#[test]
fn table_one_in_state_order_is_well_damped_at_nominal() {
    let sigma = 48.0 * (1.0 / 0.03);
    for (j, k) in TABLE_I.iter().enumerate() {
        let zeta = min_damping(sigma, k);
        assert!(zeta > 0.3, "candidate {} damping {zeta}", j + 1);
        assert!(sampled_spectral_radius(sigma, 15.0, k, 5e-4) < 1.0);
    }
}

#[test]
fn table_one_as_printed_is_not() {
    // Read as [∫e, e, ė, v] the printed rows give a nearly undamped (or unstable) loop.
    let sigma = 48.0 * (1.0 / 0.03);
    for k in TABLE_I_AS_PRINTED.iter() {
        let zeta = min_damping(sigma, k);
        assert!(zeta < 0.1, "printed order damping {zeta}");
    }
}

#[test]
fn lqr_synthesis_reproduces_rows_three_to_seven() {
    let cfg = ControllerConfig {
        candidate_design: CandidateDesign::Lqr,
        ..Default::default()
    };
    let design = cfg.validated().unwrap();
    for (j, printed) in TABLE_I.iter().enumerate().skip(2) {
        let got = design.candidates.gain(j);
        for i in 0..4 {
            let rel = (got[i] - printed[i]).abs() / printed[i];
            assert!(
                rel < 0.007,
                "row {} gain {i}: {} vs {}",
                j + 1,
                got[i],
                printed[i]
            );
        }
    }
}
