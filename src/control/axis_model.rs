//! The unified per-axis linear model (eq. 6) and its sampled-data closed loop.
//!
//! State x = [∫(η−ηd), η−ηd, η̇, v]; ẋ = A x + B u with A = `[[0,1,0,0],[0,0,1,0],[0,0,0,σ],[0,0,0,−w]]`,
//! B = `[0,0,0,w]ᵀ`. The controller runs u = −kᵀx at a sample period Ts with a forward-Euler integrator
//! and a zero-order hold, which is what [`sampled_axis`] models exactly.

use super::lqr::{lqr, LqrError, LqrSolution};
use nalgebra::{Complex, DMatrix, Matrix4, SMatrix, Vector4};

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

/// The axis as the controller samples it, xₖ₊₁ = Φxₖ + Γuₖ: plant (e, ė, v) under zero-order
/// hold over `ts`, integrator I ← I + Ts·e (the controller's forward-Euler step).
pub fn sampled_axis(sigma: f64, w: f64, ts: f64) -> (Matrix4<f64>, Vector4<f64>) {
    // ZOH of the 3-state plant via the exponential of the augmented matrix [[A3, B3], [0, 0]]·Ts.
    let mut aug = SMatrix::<f64, 4, 4>::zeros();
    aug[(0, 1)] = 1.0;
    aug[(1, 2)] = sigma;
    aug[(2, 2)] = -w;
    aug[(2, 3)] = w;
    let phi_aug = (aug * ts).exp();
    let mut phi = Matrix4::<f64>::zeros();
    let mut gamma = Vector4::<f64>::zeros();
    phi[(0, 0)] = 1.0;
    phi[(0, 1)] = ts;
    for i in 0..3 {
        for j in 0..3 {
            phi[(i + 1, j + 1)] = phi_aug[(i, j)];
        }
        gamma[i + 1] = phi_aug[(i, 3)];
    }
    (phi, gamma)
}

/// Eigenvalues of the sampled closed loop Φ − Γkᵀ; `None` if it overflowed (e.g. Ts = 1e100,
/// where nalgebra's Schur iteration would not terminate on inf/NaN entries).
pub fn sampled_poles(sigma: f64, w: f64, k: &Gain, ts: f64) -> Option<[Complex<f64>; 4]> {
    let (phi, gamma) = sampled_axis(sigma, w, ts);
    let closed = phi - gamma * Vector4::from(*k).transpose();
    if closed.iter().any(|v| !v.is_finite()) {
        return None;
    }
    let eig = DMatrix::from_iterator(4, 4, closed.iter().copied()).complex_eigenvalues();
    Some([eig[0], eig[1], eig[2], eig[3]])
}

/// Spectral radius of the sampled closed loop (u = −k·[I, e, ė, v]). Below 1 means stable.
pub fn sampled_spectral_radius(sigma: f64, w: f64, k: &Gain, ts: f64) -> f64 {
    sampled_poles(sigma, w, k, ts).map_or(f64::INFINITY, |poles| {
        poles.iter().map(|z| z.norm()).fold(0.0, f64::max)
    })
}
