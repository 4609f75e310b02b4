//! Continuous-time LQR for small systems.
//!
//! The stabilising solution X of the algebraic Riccati equation
//! `AᵀX + XA − XBR⁻¹BᵀX + Q = 0` is found with the matrix-sign iteration on the Hamiltonian
//! (robust, no eigenvector ordering needed) and then polished with Newton–Kleinman steps, each a
//! Lyapunov solve, which restore full accuracy for the badly scaled yaw loop (σ = 48000).

use nalgebra::{DMatrix, SMatrix, SVector};
use std::fmt;

/// Why no LQR gain could be produced.
#[derive(Debug, Clone, PartialEq)]
pub enum LqrError {
    /// The Hamiltonian has eigenvalues on (or numerically at) the imaginary axis, or the sign
    /// iteration diverged: (A, B) is not stabilisable or (Q, A) not detectable.
    NoStabilisingSolution(String),
    /// Q must be symmetric positive semi-definite and R positive.
    InvalidWeights(String),
}

impl fmt::Display for LqrError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            LqrError::NoStabilisingSolution(why) => {
                write!(f, "no stabilising Riccati solution: {why}")
            }
            LqrError::InvalidWeights(why) => write!(f, "invalid LQR weights: {why}"),
        }
    }
}

impl std::error::Error for LqrError {}

/// Result of an LQR design: gain `K` (u = −Kx) and Riccati solution `X`.
#[derive(Debug, Clone)]
pub struct LqrSolution<const N: usize> {
    pub gain: SVector<f64, N>,
    pub riccati: SMatrix<f64, N, N>,
    /// ‖residual‖_F / (‖Q‖_F + ‖AᵀX‖_F + ‖XA‖_F + ‖XBR⁻¹BᵀX‖_F).
    pub relative_residual: f64,
}

/// Single-input continuous LQR: minimise ∫ xᵀQx + R u² dt for ẋ = Ax + Bu.
pub fn lqr<const N: usize>(
    a: &SMatrix<f64, N, N>,
    b: &SVector<f64, N>,
    q: &SMatrix<f64, N, N>,
    r: f64,
) -> Result<LqrSolution<N>, LqrError> {
    check_weights(q, r)?;
    let s = b * b.transpose() / r; // B R⁻¹ Bᵀ
                                   // Overflowed inputs (σ = 2Kl/J with l = 1e308, say) have no meaningful solution, and the
                                   // eigenvalue iterations below need finite matrices to terminate.
    if a.iter().chain(s.iter()).any(|v| !v.is_finite()) {
        return Err(no_solution("A or B R⁻¹ Bᵀ is not finite"));
    }
    let x0 = sign_iteration(a, &s, q)?;
    let x = newton_kleinman(a, b, &s, q, r, x0)?;
    let gain = x * b / r;
    let closed = a - b * gain.transpose();
    if !is_hurwitz(&closed) {
        return Err(LqrError::NoStabilisingSolution(
            "closed loop A − BK is not Hurwitz".into(),
        ));
    }
    let relative_residual = relative_residual(a, &s, q, &x);
    if relative_residual.is_nan() || relative_residual >= 1e-8 {
        return Err(LqrError::NoStabilisingSolution(format!(
            "Riccati residual {relative_residual:e} did not converge"
        )));
    }
    Ok(LqrSolution {
        gain,
        riccati: x,
        relative_residual,
    })
}

fn check_weights<const N: usize>(q: &SMatrix<f64, N, N>, r: f64) -> Result<(), LqrError> {
    if !(r.is_finite() && r > 0.0) {
        return Err(LqrError::InvalidWeights(format!("R = {r:?} must be > 0")));
    }
    if q.iter().any(|v| !v.is_finite()) || (q - q.transpose()).norm() > 1e-12 * q.norm() {
        return Err(LqrError::InvalidWeights(
            "Q must be finite and symmetric".into(),
        ));
    }
    let min_eig = DMatrix::from_iterator(N, N, q.iter().copied())
        .symmetric_eigenvalues()
        .min();
    if min_eig < -1e-12 * q.norm().max(1.0) {
        return Err(LqrError::InvalidWeights(format!(
            "Q must be positive semi-definite (smallest eigenvalue {min_eig:?})"
        )));
    }
    Ok(())
}

/// Matrix-sign iteration on H = [[A, −S], [−Q, −Aᵀ]] with determinant scaling.
fn sign_iteration<const N: usize>(
    a: &SMatrix<f64, N, N>,
    s: &SMatrix<f64, N, N>,
    q: &SMatrix<f64, N, N>,
) -> Result<SMatrix<f64, N, N>, LqrError> {
    let n = N;
    let mut z = DMatrix::<f64>::zeros(2 * n, 2 * n);
    z.view_mut((0, 0), (n, n)).copy_from(a);
    z.view_mut((0, n), (n, n)).copy_from(&(-s));
    z.view_mut((n, 0), (n, n)).copy_from(&(-q));
    z.view_mut((n, n), (n, n)).copy_from(&(-a.transpose()));
    for _ in 0..100 {
        let inv = z
            .clone()
            .try_inverse()
            .ok_or_else(|| no_solution("Hamiltonian iterate became singular"))?;
        let det = z.determinant().abs();
        // Scaling by |det|^(−1/2n) makes the iteration converge in a few steps even when the
        // Hamiltonian's eigenvalues span several decades.
        let c = if det.is_finite() && det > 0.0 {
            det.powf(-1.0 / (2 * n) as f64)
        } else {
            1.0
        };
        let next = (&z * c + inv / c) * 0.5;
        let change = (&next - &z).norm() / next.norm();
        z = next;
        if !change.is_finite() {
            return Err(no_solution("sign iteration diverged"));
        }
        if change < 1e-13 {
            break;
        }
    }
    // Stable invariant subspace (sign −1): (Z + I) [I; X] = 0  ⇔  [Z12; Z22 + I] X = −[Z11 + I; Z21].
    let w11 = z.view((0, 0), (n, n)) + DMatrix::identity(n, n);
    let w12 = z.view((0, n), (n, n)).into_owned();
    let w21 = z.view((n, 0), (n, n)).into_owned();
    let w22 = z.view((n, n), (n, n)) + DMatrix::identity(n, n);
    let mut lhs = DMatrix::zeros(2 * n, n);
    lhs.view_mut((0, 0), (n, n)).copy_from(&w12);
    lhs.view_mut((n, 0), (n, n)).copy_from(&w22);
    let mut rhs = DMatrix::zeros(2 * n, n);
    rhs.view_mut((0, 0), (n, n)).copy_from(&(-w11));
    rhs.view_mut((n, 0), (n, n)).copy_from(&(-w21));
    let svd = lhs.svd(true, true);
    let smax = svd.singular_values.max();
    let smin = svd.singular_values.min();
    if smin.is_nan() || smin <= 1e-12 * smax {
        return Err(no_solution(
            "Hamiltonian has eigenvalues on the imaginary axis (not stabilisable or not detectable)",
        ));
    }
    let x = svd
        .solve(&rhs, 0.0)
        .map_err(|e| no_solution(&format!("least-squares solve failed: {e}")))?;
    let x = SMatrix::<f64, N, N>::from_iterator(x.iter().copied());
    Ok((x + x.transpose()) * 0.5)
}

/// Newton–Kleinman refinement: K = R⁻¹BᵀX, solve (A−BK)ᵀX' + X'(A−BK) = −(Q + KᵀRK).
fn newton_kleinman<const N: usize>(
    a: &SMatrix<f64, N, N>,
    b: &SVector<f64, N>,
    s: &SMatrix<f64, N, N>,
    q: &SMatrix<f64, N, N>,
    r: f64,
    mut x: SMatrix<f64, N, N>,
) -> Result<SMatrix<f64, N, N>, LqrError> {
    for _ in 0..8 {
        let k = x * b / r;
        let ac = a - b * k.transpose();
        if !is_hurwitz(&ac) {
            return Err(no_solution("initial Riccati estimate is not stabilising"));
        }
        let rhs = -(q + k * k.transpose() * r);
        let next = lyapunov(&ac, &rhs)?;
        let next = (next + next.transpose()) * 0.5;
        let done = (next - x).norm() <= 1e-15 * next.norm();
        x = next;
        if done || relative_residual(a, s, q, &x) < 1e-14 {
            break;
        }
    }
    Ok(x)
}

/// Solves AᵀX + XA = C by the Kronecker form (fine for N ≤ 6).
fn lyapunov<const N: usize>(
    a: &SMatrix<f64, N, N>,
    c: &SMatrix<f64, N, N>,
) -> Result<SMatrix<f64, N, N>, LqrError> {
    let n = N;
    let mut m = DMatrix::<f64>::zeros(n * n, n * n);
    let id = DMatrix::<f64>::identity(n, n);
    let at = a.transpose();
    // vec(AᵀX + XA) = (I ⊗ Aᵀ + Aᵀ ⊗ I) vec(X) with column-major vec.
    for i in 0..n {
        for j in 0..n {
            for k in 0..n {
                for l in 0..n {
                    m[(i * n + k, j * n + l)] += id[(i, j)] * at[(k, l)] + at[(i, j)] * id[(k, l)];
                }
            }
        }
    }
    let rhs = DMatrix::from_iterator(n * n, 1, c.iter().copied());
    let sol = m
        .lu()
        .solve(&rhs)
        .ok_or_else(|| no_solution("Lyapunov equation is singular"))?;
    Ok(SMatrix::<f64, N, N>::from_iterator(sol.iter().copied()))
}

fn relative_residual<const N: usize>(
    a: &SMatrix<f64, N, N>,
    s: &SMatrix<f64, N, N>,
    q: &SMatrix<f64, N, N>,
    x: &SMatrix<f64, N, N>,
) -> f64 {
    let atx = a.transpose() * x;
    let xa = x * a;
    let xsx = x * s * x;
    let res = atx + xa - xsx + q;
    res.norm() / (q.norm() + atx.norm() + xa.norm() + xsx.norm())
}

/// All eigenvalues strictly in the open left half-plane.
pub fn is_hurwitz<const N: usize>(m: &SMatrix<f64, N, N>) -> bool {
    if m.iter().any(|v| !v.is_finite()) {
        return false;
    }
    let eig = DMatrix::from_iterator(N, N, m.iter().copied()).complex_eigenvalues();
    eig.iter().all(|l| l.re < 0.0)
}

fn no_solution(why: &str) -> LqrError {
    LqrError::NoStabilisingSolution(why.to_string())
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Matrix2, Vector2};

    #[test]
    fn scalar_riccati_matches_closed_form() {
        // ẋ = a x + b u: X = (a + sqrt(a² + b² q / r)) r / b².
        let (a, b, q, r) = (1.5, 2.0, 3.0, 0.5);
        let sol = lqr(
            &SMatrix::<f64, 1, 1>::new(a),
            &SVector::<f64, 1>::new(b),
            &SMatrix::<f64, 1, 1>::new(q),
            r,
        )
        .unwrap();
        let expected = (a + (a * a + b * b * q / r).sqrt()) * r / (b * b);
        assert!((sol.riccati[0] - expected).abs() < 1e-12 * expected);
    }

    #[test]
    fn uncontrollable_unstable_mode_is_reported() {
        let a = Matrix2::new(1.0, 0.0, 0.0, -1.0);
        let b = Vector2::new(0.0, 1.0);
        let err = lqr(&a, &b, &Matrix2::identity(), 1.0).unwrap_err();
        assert!(matches!(err, LqrError::NoStabilisingSolution(_)), "{err}");
    }

    #[test]
    fn overflowed_inputs_are_refused_instead_of_iterating_forever() {
        let a = Matrix2::new(0.0, 1.0, 0.0, f64::INFINITY);
        let b = Vector2::new(0.0, 1.0);
        assert!(matches!(
            lqr(&a, &b, &Matrix2::identity(), 1.0),
            Err(LqrError::NoStabilisingSolution(_))
        ));
    }

    #[test]
    fn bad_weights_are_reported() {
        let a = Matrix2::new(0.0, 1.0, 0.0, 0.0);
        let b = Vector2::new(0.0, 1.0);
        assert!(matches!(
            lqr(&a, &b, &Matrix2::identity(), 0.0),
            Err(LqrError::InvalidWeights(_))
        ));
        assert!(matches!(
            lqr(&a, &b, &Matrix2::new(1.0, 0.0, 0.0, -1.0), 1.0),
            Err(LqrError::InvalidWeights(_))
        ));
    }
}
