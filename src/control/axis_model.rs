//! The unified per-axis linear model (eq. 6) and its sampled-data closed loop.
//!
//! State x = [∫(η−ηd), η−ηd, η̇, v]; ẋ = A x + B u with A = [[0,1,0,0],[0,0,1,0],[0,0,0,σ],[0,0,0,−w]],
//! B = [0,0,0,w]ᵀ. The controller runs u = −kᵀx at a sample period Ts with a forward-Euler integrator
//! and a zero-order hold, which is what [`sampled_spectral_radius`] models.

use super::lqr::{lqr, LqrError, LqrSolution};
use nalgebra::{DMatrix, Matrix4, SMatrix, Vector4};

pub type Gain = [f64; 4];

/// Continuous-time (A, B) of eq. 6.
pub fn axis_matrices(sigma: f64, w: f64) -> (Matrix4<f64>, Vector4<f64>) {
    #[rustfmt::skip]
    let a = Matrix4::new(
        0.0, 1.0, 0.0, 0.0,
        0.0, 0.0, 1.0, 0.0,
        0.0, 0.0, 0.0, sigma,
        0.0, 0.0, 0.0, -w,
    );
    (a, Vector4::new(0.0, 0.0, 0.0, w))
}

/// LQR gain for one axis with diagonal weights `q` (state order) and scalar `r`.
pub fn design_axis_gain(sigma: f64, w: f64, q: &[f64; 4], r: f64) -> Result<Gain, LqrError> {
    let LqrSolution { gain, .. } = design_axis(sigma, w, q, r)?;
    Ok([gain[0], gain[1], gain[2], gain[3]])
}

/// Full LQR solution for one axis (gain, Riccati matrix, residual).
pub fn design_axis(sigma: f64, w: f64, q: &[f64; 4], r: f64) -> Result<LqrSolution<4>, LqrError> {
    let (a, b) = axis_matrices(sigma, w);
    lqr(&a, &b, &Matrix4::from_diagonal(&Vector4::from(*q)), r)
}

/// Spectral radius of the sampled closed loop: plant (e, ė, v) under zero-order hold over `ts`,
/// integrator I ← I + Ts·e, u = −k·[I, e, ė, v]. Below 1 means stable.
pub fn sampled_spectral_radius(sigma: f64, w: f64, k: &Gain, ts: f64) -> f64 {
    // ZOH of the 3-state plant via the exponential of the augmented matrix [[A3, B3], [0, 0]]·Ts.
    let mut aug = SMatrix::<f64, 4, 4>::zeros();
    aug[(0, 1)] = 1.0;
    aug[(1, 2)] = sigma;
    aug[(2, 2)] = -w;
    aug[(2, 3)] = w;
    let phi_aug = (aug * ts).exp();
    let mut closed = Matrix4::<f64>::zeros();
    // Row 0: integrator.
    closed[(0, 0)] = 1.0;
    closed[(0, 1)] = ts;
    for i in 0..3 {
        for j in 0..3 {
            closed[(i + 1, j + 1)] = phi_aug[(i, j)];
        }
        let gamma = phi_aug[(i, 3)];
        for j in 0..4 {
            closed[(i + 1, j)] -= gamma * k[j];
        }
    }
    // An overflowed design (e.g. Ts = 1e100) is unstable by definition; nalgebra's Schur
    // iteration would not terminate on inf/NaN entries.
    if closed.iter().any(|v| !v.is_finite()) {
        return f64::INFINITY;
    }
    let eig = DMatrix::from_iterator(4, 4, closed.iter().copied()).complex_eigenvalues();
    eig.iter().map(|l| l.norm()).fold(0.0, f64::max)
}
