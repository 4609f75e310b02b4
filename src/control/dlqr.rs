//! Discrete-time LQR for small single-input systems.
//!
//! Minimises Σ xₖᵀQxₖ + 2xₖᵀN uₖ + R uₖ² for xₖ₊₁ = Φxₖ + Γuₖ. The cross term is removed first
//! (Φ̃ = Φ − ΓR⁻¹Nᵀ, Q̃ = Q − NR⁻¹Nᵀ); the discrete algebraic Riccati equation (DARE) of the
//! reduced problem is solved by the structure-preserving doubling algorithm (Chu, Fan, Lin 2005),
//! which converges quadratically with no eigenvector ordering and stops after a fixed bound
//! with an error instead of iterating for ever. It needs (Φ, Γ) stabilisable and (Q̃, Φ̃)
//! detectable; the ZOH cost of a continuous design is positive definite, so the second holds.

use super::lqr::LqrError;
use nalgebra::{DMatrix, SMatrix, SVector};

/// Doubling steps before giving up. The error after k steps shrinks like ρ^(2^k) (ρ the
/// closed-loop spectral radius): 64 steps reach round-off even for ρ = 1 − 1e-15.
const MAX_DOUBLINGS: usize = 64;

/// Result of a discrete LQR design: gain `K` (u = −Kx) and Riccati solution `X`.
#[derive(Debug, Clone)]
pub struct DlqrSolution<const N: usize> {
    pub gain: SVector<f64, N>,
    pub riccati: SMatrix<f64, N, N>,
    /// ‖DARE residual‖_F / (‖ΦᵀXΦ‖_F + ‖X‖_F + ‖Q‖_F + ‖correction term‖_F).
    pub relative_residual: f64,
    /// Spectral radius of Φ − ΓKᵀ (below 1).
    pub spectral_radius: f64,
}

/// Single-input discrete LQR with state weight `q`, cross weight `n` and input weight `r`.
pub fn dlqr<const N: usize>(
    phi: &SMatrix<f64, N, N>,
    gamma: &SVector<f64, N>,
    q: &SMatrix<f64, N, N>,
    n: &SVector<f64, N>,
    r: f64,
) -> Result<DlqrSolution<N>, LqrError> {
    if !(r.is_finite() && r > 0.0) {
        return Err(LqrError::InvalidWeights(format!("R = {r:?} must be > 0")));
    }
    let finite = |m: &[f64]| m.iter().all(|v| v.is_finite());
    if !(finite(phi.as_slice()) && finite(gamma.as_slice()) && finite(n.as_slice())) {
        return Err(no_solution("Φ, Γ or N is not finite"));
    }
    if !finite(q.as_slice()) || (q - q.transpose()).norm() > 1e-12 * q.norm() {
        return Err(LqrError::InvalidWeights(
            "Q must be finite and symmetric".into(),
        ));
    }
    let phi_r = phi - gamma * n.transpose() / r;
    let q_r = q - n * n.transpose() / r;
    let min_eig = symmetric_min_eigenvalue(&q_r);
    if min_eig < -1e-10 * q.norm().max(1.0) {
        return Err(LqrError::InvalidWeights(format!(
            "[[Q, N], [Nᵀ, R]] must be positive semi-definite (Q − NR⁻¹Nᵀ has eigenvalue {min_eig:e})"
        )));
    }
    let x = doubling(&phi_r, &(gamma * gamma.transpose() / r), &q_r)?;
    let denominator = r + (gamma.transpose() * x * gamma)[0];
    let gain = (x * phi).transpose() * gamma / denominator + n / denominator;
    let closed = phi - gamma * gain.transpose();
    let spectral_radius = spectral_radius(&closed);
    if spectral_radius.is_nan() || spectral_radius >= 1.0 {
        return Err(no_solution(&format!(
            "closed loop Φ − ΓK has spectral radius {spectral_radius:?} ≥ 1"
        )));
    }
    let relative_residual = relative_residual(phi, gamma, q, n, r, &x);
    if relative_residual.is_nan() || relative_residual >= 1e-8 {
        return Err(no_solution(&format!(
            "DARE residual {relative_residual:e} did not converge"
        )));
    }
    Ok(DlqrSolution {
        gain,
        riccati: x,
        relative_residual,
        spectral_radius,
    })
}

/// SDA for X = ΦᵀXΦ − ΦᵀX(I + GX)⁻¹GXΦ + Q with G = ΓR⁻¹Γᵀ (the form without cross term).
fn doubling<const N: usize>(
    phi: &SMatrix<f64, N, N>,
    g: &SMatrix<f64, N, N>,
    q: &SMatrix<f64, N, N>,
) -> Result<SMatrix<f64, N, N>, LqrError> {
    let id = SMatrix::<f64, N, N>::identity();
    let (mut a, mut g, mut h) = (*phi, *g, *q);
    for _ in 0..MAX_DOUBLINGS {
        let w = (id + g * h)
            .try_inverse()
            .ok_or_else(|| no_solution("I + G H became singular in the doubling iteration"))?;
        let wa = w * a;
        let next_h = h + a.transpose() * h * wa;
        let next_g = g + a * w * g * a.transpose();
        a *= wa;
        // Symmetrise: round-off would otherwise accumulate in the skew part.
        let next_h = (next_h + next_h.transpose()) * 0.5;
        g = (next_g + next_g.transpose()) * 0.5;
        let change = (next_h - h).norm();
        h = next_h;
        if !h.iter().all(|v| v.is_finite()) {
            return Err(no_solution(
                "doubling iteration diverged (not stabilisable or not detectable)",
            ));
        }
        if change <= 1e-15 * h.norm() {
            return Ok(h);
        }
    }
    Err(no_solution(&format!(
        "doubling iteration did not converge in {MAX_DOUBLINGS} steps \
         (a closed-loop pole on the unit circle: not stabilisable or not detectable)"
    )))
}

fn relative_residual<const N: usize>(
    phi: &SMatrix<f64, N, N>,
    gamma: &SVector<f64, N>,
    q: &SMatrix<f64, N, N>,
    n: &SVector<f64, N>,
    r: f64,
    x: &SMatrix<f64, N, N>,
) -> f64 {
    let ptxp = phi.transpose() * x * phi;
    let cross = phi.transpose() * x * gamma + n;
    let correction = cross * cross.transpose() / (r + (gamma.transpose() * x * gamma)[0]);
    let res = ptxp - x - correction + q;
    res.norm() / (ptxp.norm() + x.norm() + correction.norm() + q.norm())
}

/// Largest eigenvalue modulus (infinite for non-finite matrices, where Schur would not stop).
pub fn spectral_radius<const N: usize>(m: &SMatrix<f64, N, N>) -> f64 {
    if m.iter().any(|v| !v.is_finite()) {
        return f64::INFINITY;
    }
    let eig = DMatrix::from_iterator(N, N, m.iter().copied()).complex_eigenvalues();
    eig.iter().map(|l| l.norm()).fold(0.0, f64::max)
}

fn symmetric_min_eigenvalue<const N: usize>(m: &SMatrix<f64, N, N>) -> f64 {
    let sym = (m + m.transpose()) * 0.5;
    DMatrix::from_iterator(N, N, sym.iter().copied())
        .symmetric_eigenvalues()
        .min()
}

fn no_solution(why: &str) -> LqrError {
    LqrError::NoStabilisingSolution(why.to_string())
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Matrix1, Matrix2, Vector1, Vector2};

    /// Scalar DARE b²X² + (r(1 − a²) − qb²)X − qr = 0, positive root (worked by hand from
    /// X = a²X − a²b²X²/(r + b²X) + q).
    fn scalar_riccati(a: f64, b: f64, q: f64, r: f64) -> f64 {
        let p = r * (1.0 - a * a) - q * b * b;
        (-p + (p * p + 4.0 * b * b * q * r).sqrt()) / (2.0 * b * b)
    }

    fn scalar(a: f64, b: f64, q: f64, n: f64, r: f64) -> DlqrSolution<1> {
        dlqr(
            &Matrix1::new(a),
            &Vector1::new(b),
            &Matrix1::new(q),
            &Vector1::new(n),
            r,
        )
        .unwrap()
    }

    #[test]
    fn scalar_unstable_plant_matches_the_closed_form() {
        // a = 2, b = q = r = 1: X² − 4X − 1 = 0, X = 2 + √5; K = abX/(r + b²X) = 2X/(1 + X).
        let sol = scalar(2.0, 1.0, 1.0, 0.0, 1.0);
        let x = 2.0 + 5f64.sqrt();
        assert!((sol.riccati[0] - x).abs() < 1e-12 * x, "{}", sol.riccati[0]);
        assert!((sol.gain[0] - 2.0 * x / (1.0 + x)).abs() < 1e-12);
        assert!((scalar_riccati(2.0, 1.0, 1.0, 1.0) - x).abs() < 1e-12);
    }

    #[test]
    fn scalar_cases_match_the_closed_form() {
        for (a, b, q, r) in [
            (0.5, 2.0, 3.0, 0.5),
            (1.0, 0.1, 1.0, 10.0),
            (-3.0, 1.0, 0.5, 1.0),
        ] {
            let sol = scalar(a, b, q, 0.0, r);
            let x = scalar_riccati(a, b, q, r);
            assert!(
                (sol.riccati[0] - x).abs() < 1e-10 * x.max(1.0),
                "a = {a}: {} vs {x}",
                sol.riccati[0]
            );
            assert!(sol.spectral_radius < 1.0);
        }
    }

    #[test]
    fn unweighted_unstable_mode_is_refused_not_left_unstable() {
        // q = 0, |a| > 1: (Q, Φ) is not detectable, which doubling needs; the answer must be
        // an error, never the non-stabilising solution X = 0 (gain 0).
        let e = dlqr(
            &Matrix1::new(-3.0),
            &Vector1::new(1.0),
            &Matrix1::new(0.0),
            &Vector1::new(0.0),
            1.0,
        )
        .unwrap_err();
        assert!(matches!(e, LqrError::NoStabilisingSolution(_)), "{e}");
    }

    #[test]
    fn cross_term_is_the_same_problem_with_a_shifted_input() {
        // u = v − (n/r) x turns q x² + 2n x u + r u² into (q − n²/r) x² + r v² on
        // x⁺ = (a − bn/r) x + b v: same Riccati solution, gain shifted by n/r.
        let (a, b, q, n, r) = (1.2, 0.7, 2.0, 0.4, 0.5);
        let with = scalar(a, b, q, n, r);
        let reduced = scalar(a - b * n / r, b, q - n * n / r, 0.0, r);
        assert!((with.riccati[0] - reduced.riccati[0]).abs() < 1e-12);
        assert!((with.gain[0] - (reduced.gain[0] + n / r)).abs() < 1e-12);
    }

    #[test]
    fn uncontrollable_unstable_mode_is_an_error_not_a_hang() {
        let phi = Matrix2::new(1.5, 0.0, 0.0, 0.5);
        let gamma = Vector2::new(0.0, 1.0);
        let e = dlqr(&phi, &gamma, &Matrix2::identity(), &Vector2::zeros(), 1.0).unwrap_err();
        assert!(matches!(e, LqrError::NoStabilisingSolution(_)), "{e}");
    }

    #[test]
    fn uncontrollable_marginal_mode_is_an_error_not_a_hang() {
        // A mode on the unit circle that no input reaches: no stabilising X.
        let phi = Matrix2::new(1.0, 0.0, 0.0, 0.5);
        let gamma = Vector2::new(0.0, 1.0);
        let q = Matrix2::new(0.0, 0.0, 0.0, 1.0);
        let e = dlqr(&phi, &gamma, &q, &Vector2::zeros(), 1.0).unwrap_err();
        assert!(matches!(e, LqrError::NoStabilisingSolution(_)), "{e}");
    }

    #[test]
    fn bad_weights_are_reported() {
        let phi = Matrix2::new(1.0, 0.1, 0.0, 1.0);
        let gamma = Vector2::new(0.0, 0.1);
        let zero = Vector2::zeros();
        assert!(matches!(
            dlqr(&phi, &gamma, &Matrix2::identity(), &zero, 0.0),
            Err(LqrError::InvalidWeights(_))
        ));
        assert!(matches!(
            dlqr(&phi, &gamma, &Matrix2::new(1.0, 0.0, 0.0, -1.0), &zero, 1.0),
            Err(LqrError::InvalidWeights(_))
        ));
        // A cross weight too large for Q and R: the joint weight is indefinite.
        assert!(matches!(
            dlqr(
                &phi,
                &gamma,
                &Matrix2::identity(),
                &Vector2::new(2.0, 0.0),
                1.0
            ),
            Err(LqrError::InvalidWeights(_))
        ));
    }
}
