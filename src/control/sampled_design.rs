//! Discrete LQR design of one axis at the controller's sample period (`design = "discrete"`).
//!
//! Dynamics: exactly the loop the controller runs ([`sampled_axis`]: ZOH plant, forward-Euler
//! integrator). Cost: the continuous design's own cost ∫ xᵀQx + R u² dt, integrated exactly over
//! each hold interval (Van Loan 1978), which gives a full state weight Q_d, a cross weight N_d
//! and R_d. Using Q·Ts, R·Ts instead would drop what happens between samples, which at 100 Hz
//! is most of a yaw transient. The integrator's value inside the interval is taken as the exact
//! ∫e (the forward-Euler step differs by O(Ts²)); as Ts → 0 the design tends to the continuous
//! LQR gain.

use super::axis_model::{axis_matrices, sampled_axis, Gain};
use super::delay::{mismatched_poles, predictor_gain, DelayedGain};
use super::dlqr::{dlqr, DlqrSolution};
use super::lqr::LqrError;
use super::sampled_stability::{judge_poles, SampledLoopError};
use nalgebra::{Matrix4, SMatrix, Vector4};

/// Exact ZOH cost over one period `ts`: (Q_d, N_d, R_d) such that the continuous cost of one
/// hold interval from state x with input u is xᵀQ_d x + 2xᵀN_d u + R_d u².
pub fn sampled_weights(
    sigma: f64,
    w: f64,
    q: &[f64; 4],
    r: f64,
    ts: f64,
) -> (Matrix4<f64>, Vector4<f64>, f64) {
    // ξ = [x; u] with u held: ξ̇ = Ā ξ, Ā = [[A, B], [0, 0]]; weight Q̄ = diag(Q, R).
    let (a, b) = axis_matrices(sigma, w);
    let mut a_bar = SMatrix::<f64, 5, 5>::zeros();
    a_bar.fixed_view_mut::<4, 4>(0, 0).copy_from(&a);
    a_bar.fixed_view_mut::<4, 1>(0, 4).copy_from(&b);
    let mut q_bar = SMatrix::<f64, 5, 5>::zeros();
    for (i, qi) in q.iter().enumerate() {
        q_bar[(i, i)] = *qi;
    }
    q_bar[(4, 4)] = r;
    // Van Loan: exp([[−Āᵀ, Q̄], [0, Ā]]·Ts) = [[F11, F12], [0, F22]], ∫₀^Ts e^{Āᵀt} Q̄ e^{Āt} dt
    // = F22ᵀ F12.
    let mut c = SMatrix::<f64, 10, 10>::zeros();
    c.fixed_view_mut::<5, 5>(0, 0)
        .copy_from(&(-a_bar.transpose()));
    c.fixed_view_mut::<5, 5>(0, 5).copy_from(&q_bar);
    c.fixed_view_mut::<5, 5>(5, 5).copy_from(&a_bar);
    let f = (c * ts).exp();
    let f12 = f.fixed_view::<5, 5>(0, 5).into_owned();
    let f22 = f.fixed_view::<5, 5>(5, 5).into_owned();
    let w_int = f22.transpose() * f12;
    let w_int = (w_int + w_int.transpose()) * 0.5;
    (
        w_int.fixed_view::<4, 4>(0, 0).into_owned(),
        w_int.fixed_view::<4, 1>(0, 4).into_owned(),
        w_int[(4, 4)],
    )
}

/// Discrete LQR of one axis sampled at `ts`, with the continuous weights `q` (diagonal, state
/// order) and `r`.
pub fn design_axis_sampled(
    sigma: f64,
    w: f64,
    q: &[f64; 4],
    r: f64,
    ts: f64,
) -> Result<DlqrSolution<4>, LqrError> {
    if !(ts.is_finite() && ts > 0.0) {
        return Err(LqrError::InvalidWeights(format!(
            "sample period {ts:?} must be > 0"
        )));
    }
    if let Some((i, qi)) = q.iter().enumerate().find(|(_, v)| v.is_nan() || **v < 0.0) {
        return Err(LqrError::InvalidWeights(format!(
            "q[{i}] = {qi:?} must be ≥ 0"
        )));
    }
    if !(r.is_finite() && r > 0.0) {
        return Err(LqrError::InvalidWeights(format!("R = {r:?} must be > 0")));
    }
    let (phi, gamma) = sampled_axis(sigma, w, ts);
    let (qd, nd, rd) = sampled_weights(sigma, w, q, r, ts);
    dlqr(&phi, &gamma, &qd, &nd, rd)
}

/// The gain of [`design_axis_sampled`].
pub fn design_axis_sampled_gain(
    sigma: f64,
    w: f64,
    q: &[f64; 4],
    r: f64,
    ts: f64,
) -> Result<Gain, LqrError> {
    let k = design_axis_sampled(sigma, w, q, r, ts)?.gain;
    Ok([k[0], k[1], k[2], k[3]])
}

/// Softening steps of √10 tried at most: R × 10⁸.
const MAX_SOFTENING_STEPS: u32 = 16;

/// The discrete design of one axis for `d` samples of command delay that also stands a wrong
/// delay. With (q, r) as given, the predictor form (`control::delay`) is the optimum for
/// exactly d samples, but a fast loop (yaw above all: σ is 30 times the pitch axis's) goes
/// unstable when the commands arrive a sample earlier or later than designed. So R is raised
/// by the least power of √10 at which the loop stays stable, with the damping margin, for
/// every actual delay from 0 to d + 1 samples; the factor is kept in the gain's `r_scale`.
pub fn design_axis_delayed(
    sigma: f64,
    w: f64,
    q: &[f64; 4],
    r: f64,
    ts: f64,
    d: usize,
) -> Result<DelayedGain, LqrError> {
    let undelayed = design_axis_sampled_gain(sigma, w, q, r, ts)?;
    if d == 0 {
        return Ok(DelayedGain::undelayed(&undelayed));
    }
    for step in 0..=MAX_SOFTENING_STEPS {
        let scale = 10f64.powf(0.5 * step as f64);
        let k = design_axis_sampled_gain(sigma, w, q, r * scale, ts)?;
        let mut gain = predictor_gain(sigma, w, &k, ts, d);
        gain.r_scale = scale;
        if stands_delay_errors(sigma, w, &gain, ts, d) {
            return Ok(gain);
        }
    }
    Err(LqrError::NoStabilisingSolution(format!(
        "no R up to ×1e8 keeps the loop stable for actual delays of 0–{} samples",
        d + 1
    )))
}

/// The loop designed for `d` samples is stable, with the damping margin, for every actual delay
/// from 0 to d + 1 samples.
pub fn stands_delay_errors(sigma: f64, w: f64, k: &DelayedGain, ts: f64, d: usize) -> bool {
    first_delay_error(sigma, w, k, ts, d).is_none()
}

/// The loop designed for `d` samples is stable (spectral radius below 1) with the commands
/// arriving `actual` samples late.
pub fn stable_with_delay(
    sigma: f64,
    w: f64,
    k: &DelayedGain,
    ts: f64,
    d: usize,
    actual: usize,
) -> bool {
    mismatched_poles(sigma, w, k, ts, d, actual)
        .is_some_and(|poles| poles.iter().all(|z| z.norm() < 1.0))
}

/// The first actual delay from 0 to d + 1 samples at which the loop designed for `d` fails the
/// stability check, and why.
pub fn first_delay_error(
    sigma: f64,
    w: f64,
    k: &DelayedGain,
    ts: f64,
    d: usize,
) -> Option<(usize, SampledLoopError)> {
    (0..=d + 1).find_map(|actual| {
        let verdict = mismatched_poles(sigma, w, k, ts, d, actual)
            .ok_or(SampledLoopError::Overflow)
            .and_then(|poles| judge_poles(&poles, ts));
        verdict.err().map(|e| (actual, e))
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// ∫₀^Ts e^{Āᵀt} Q̄ e^{Āt} dt by composite Simpson's rule, independently of Van Loan's
    /// block exponential.
    fn quadrature(sigma: f64, w: f64, q: &[f64; 4], r: f64, ts: f64) -> SMatrix<f64, 5, 5> {
        let (a, b) = axis_matrices(sigma, w);
        let mut a_bar = SMatrix::<f64, 5, 5>::zeros();
        a_bar.fixed_view_mut::<4, 4>(0, 0).copy_from(&a);
        a_bar.fixed_view_mut::<4, 1>(0, 4).copy_from(&b);
        let mut q_bar = SMatrix::<f64, 5, 5>::zeros();
        for i in 0..4 {
            q_bar[(i, i)] = q[i];
        }
        q_bar[(4, 4)] = r;
        let n = 2000;
        let h = ts / n as f64;
        let f = |t: f64| {
            let e = (a_bar * t).exp();
            e.transpose() * q_bar * e
        };
        let mut sum = f(0.0) + f(ts);
        for k in 1..n {
            sum += f(k as f64 * h) * if k % 2 == 1 { 4.0 } else { 2.0 };
        }
        sum * (h / 3.0)
    }

    #[test]
    fn zoh_weights_match_quadrature_of_the_continuous_cost() {
        // Yaw at 100 Hz: the hardest case, σ Ts² = 4.8 (the plant moves far in one hold).
        for (sigma, q, r, ts) in [
            (48000.0, [400.0, 0.0, 15000.0, 40.0], 2000.0, 1e-2),
            (342.857, [180.0, 0.0, 25000.0, 40.0], 12000.0, 4e-3),
        ] {
            let (qd, nd, rd) = sampled_weights(sigma, 15.0, &q, r, ts);
            let want = quadrature(sigma, 15.0, &q, r, ts);
            let scale = want.norm();
            for i in 0..4 {
                for j in 0..4 {
                    assert!(
                        (qd[(i, j)] - want[(i, j)]).abs() < 1e-9 * scale,
                        "Q_d[{i}][{j}]"
                    );
                }
                assert!((nd[i] - want[(i, 4)]).abs() < 1e-9 * scale, "N_d[{i}]");
            }
            assert!((rd - want[(4, 4)]).abs() < 1e-9 * scale, "R_d");
        }
    }

    #[test]
    fn zoh_weights_are_q_ts_and_r_ts_to_first_order() {
        let q = [180.0, 0.0, 25000.0, 40.0];
        let ts = 1e-7;
        let (qd, nd, rd) = sampled_weights(342.857, 15.0, &q, 12000.0, ts);
        for i in 0..4 {
            assert!(
                (qd[(i, i)] - q[i] * ts).abs() < 1e-5 * q[2] * ts,
                "Q_d[{i}][{i}]"
            );
        }
        assert!(nd.norm() < 1e-5 * q[2] * ts);
        assert!((rd - 12000.0 * ts).abs() < 1e-6 * 12000.0 * ts);
    }

    #[test]
    fn bad_sample_period_or_weights_are_errors() {
        let q = [1.0, 10.0, 0.0, 2200.0];
        for ts in [0.0, -1e-3, f64::NAN, f64::INFINITY] {
            assert!(
                design_axis_sampled(1600.0, 15.0, &q, 3000.0, ts).is_err(),
                "{ts}"
            );
        }
        assert!(design_axis_sampled(1600.0, 15.0, &[-1.0, 0.0, 0.0, 0.0], 3000.0, 1e-3).is_err());
        assert!(design_axis_sampled(1600.0, 15.0, &q, 0.0, 1e-3).is_err());
    }

    #[test]
    fn the_delay_aware_yaw_loop_stands_delays_from_zero_to_one_past_its_own() {
        // Yaw at 250 Hz, designed for 3 samples (12 ms): with the given R the predictor loop is
        // stable only at exactly 3; the softened design at every delay from 0 to 4.
        let (sigma, w, q, r, ts, d) = (48000.0, 15.0, [400.0, 0.0, 15000.0, 40.0], 2000.0, 4e-3, 3);
        let k = design_axis_sampled_gain(sigma, w, &q, r, ts).unwrap();
        let plain = predictor_gain(sigma, w, &k, ts, d);
        assert!(!stands_delay_errors(sigma, w, &plain, ts, d));
        let stable_at = |g: &DelayedGain, actual| {
            let poles = mismatched_poles(sigma, w, g, ts, d, actual).unwrap();
            poles.iter().all(|z| z.norm() < 1.0)
        };
        assert!(stable_at(&plain, 3));
        assert!(!stable_at(&plain, 2) && !stable_at(&plain, 4));
        let robust = design_axis_delayed(sigma, w, &q, r, ts, d).unwrap();
        assert!(robust.r_scale > 1.0, "{}", robust.r_scale);
        for actual in 0..=d + 1 {
            assert!(stable_at(&robust, actual), "actual delay {actual}");
        }
        // A loop that already stands them is not softened: the altitude loop.
        let alt = design_axis_delayed(342.857, w, &[180.0, 0.0, 25000.0, 40.0], 12000.0, ts, d);
        assert_eq!(alt.unwrap().r_scale, 1.0);
    }

    #[test]
    fn with_the_delay_it_was_designed_for_the_mismatch_model_is_the_designed_loop() {
        // The mismatch model at actual = designed has the designed poles, plus the decay of the
        // actuator model's error (e^{−w Ts}).
        let (sigma, w, ts, d) = (48000.0, 15.0, 1e-2, 2);
        let k =
            design_axis_sampled_gain(sigma, w, &[400.0, 0.0, 15000.0, 40.0], 2000.0, ts).unwrap();
        let g = predictor_gain(sigma, w, &k, ts, d);
        let designed = crate::control::delay::delayed_poles(sigma, w, &g, ts, d).unwrap();
        let mismatch = mismatched_poles(sigma, w, &g, ts, d, d).unwrap();
        assert_eq!(mismatch.len(), designed.len() + 1);
        for p in designed.iter().filter(|z| z.norm() > 1e-3) {
            let nearest = mismatch
                .iter()
                .map(|z| (z - p).norm())
                .fold(f64::MAX, f64::min);
            assert!(nearest < 1e-6, "{p}: {mismatch:?}");
        }
        let decay = (-w * ts).exp();
        assert!(mismatch
            .iter()
            .any(|z| (z.re - decay).abs() < 1e-9 && z.im.abs() < 1e-9));
    }
}
