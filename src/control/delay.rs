//! Commands still in flight: the delay-aware form of an axis gain.
//!
//! When each command reaches the plant d samples after the state it answers, the axis as the
//! controller samples it is ξ = [x; b₁ … b_d]: x the axis state of [`sampled_axis`], b₁ the
//! command acting now, b_d the one issued at the last sample. x⁺ = Φx + Γb₁, bᵢ⁺ = bᵢ₊₁, b_d⁺ = u.
//!
//! The exact hold cost of a sample is c(x_k, b₁), the cost of the command that really acts. As
//! b₁ at sample k + d is u_k, Σ_k c(x_k, u_{k−d}) equals Σ_k c(x_{k+d}, u_k) plus the cost of
//! the commands already in flight, which no decision changes. And x_{k+d} = Φᵈx + Σᵢ Φᵈ⁻ⁱΓbᵢ is
//! known at k. So the LQR of the augmented model, with the same Q, R and exact hold cost, is the
//! undelayed discrete gain applied to that prediction: u = −kᵀ(Φᵈx + Σᵢ Φᵈ⁻ⁱΓbᵢ). Its closed
//! loop has the undelayed loop's poles and d more at zero. The same prediction turns any other
//! gain (the paper's continuous ones) into a delay-compensated one.

use super::axis_model::{sampled_axis, Gain};
use nalgebra::{Complex, DMatrix, Matrix4, Vector4};

/// Most samples of command delay a design may compensate.
pub const MAX_DELAY_SAMPLES: usize = 32;

/// Gains on the commands in flight, oldest first (b₁ … b_d), zero beyond d.
pub type InFlightGain = [f64; MAX_DELAY_SAMPLES];

/// One loop's gain on the augmented state: u = −(state·x + Σᵢ `in_flight[i]`·bᵢ₊₁).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct DelayedGain {
    pub state: Gain,
    pub in_flight: InFlightGain,
    /// The factor the loop's R was raised by so that it stands a wrong delay (1: not at all;
    /// `sampled_design::design_axis_delayed`).
    pub r_scale: f64,
}

impl DelayedGain {
    /// The undelayed gain `k` itself (d = 0): no command is in flight.
    pub fn undelayed(k: &Gain) -> Self {
        DelayedGain {
            state: *k,
            in_flight: [0.0; MAX_DELAY_SAMPLES],
            r_scale: 1.0,
        }
    }
}

/// Whole samples of delay for `delay` seconds at period `ts`, rounded up (a fraction of a
/// sample costs a whole one: the command acts from the next sample after it arrives). A
/// relative 1e-9 absorbs round-off, so 12 ms at 4 ms is 3 samples, not 4.
pub fn delay_samples(delay: f64, ts: f64) -> usize {
    let samples = delay / ts;
    let whole = samples.round();
    if (samples - whole).abs() <= 1e-9 * samples.max(1.0) {
        whole as usize
    } else {
        samples.ceil() as usize
    }
}

/// `k` applied to the state predicted d samples ahead on the axis (σ, w) sampled at `ts`.
pub fn predictor_gain(sigma: f64, w: f64, k: &Gain, ts: f64, d: usize) -> DelayedGain {
    if d == 0 {
        return DelayedGain::undelayed(k);
    }
    let (phi, gamma) = sampled_axis(sigma, w, ts);
    let kt = Vector4::from(*k).transpose();
    let mut gain = DelayedGain::undelayed(&[0.0; 4]);
    // kᵀΦʲ for j = 0 … d: bᵢ (1-based) enters through kᵀΦᵈ⁻ⁱΓ.
    let mut k_phi = kt;
    for i in (0..d).rev() {
        gain.in_flight[i] = (k_phi * gamma)[0];
        k_phi *= phi;
    }
    gain.state = [k_phi[0], k_phi[1], k_phi[2], k_phi[3]];
    gain
}

/// The augmented model (Φₐ, Γₐ) of size 4 + d.
pub fn augmented_axis(sigma: f64, w: f64, ts: f64, d: usize) -> (DMatrix<f64>, DMatrix<f64>) {
    let (phi, gamma): (Matrix4<f64>, Vector4<f64>) = sampled_axis(sigma, w, ts);
    let n = 4 + d;
    let mut a = DMatrix::zeros(n, n);
    let mut b = DMatrix::zeros(n, 1);
    a.view_mut((0, 0), (4, 4)).copy_from(&phi);
    if d == 0 {
        b.view_mut((0, 0), (4, 1)).copy_from(&gamma);
        return (a, b);
    }
    a.view_mut((0, 4), (4, 1)).copy_from(&gamma);
    for i in 0..d - 1 {
        a[(4 + i, 5 + i)] = 1.0;
    }
    b[(n - 1, 0)] = 1.0;
    (a, b)
}

/// Poles of the augmented closed loop Φₐ − Γₐkₐᵀ; `None` if it overflowed.
pub fn delayed_poles(
    sigma: f64,
    w: f64,
    k: &DelayedGain,
    ts: f64,
    d: usize,
) -> Option<Vec<Complex<f64>>> {
    let (a, b) = augmented_axis(sigma, w, ts, d);
    let mut row = DMatrix::zeros(1, 4 + d);
    for (i, v) in k.state.iter().chain(&k.in_flight[..d]).enumerate() {
        row[(0, i)] = *v;
    }
    let closed = a - b * row;
    if closed.iter().any(|v| !v.is_finite()) {
        return None;
    }
    Some(closed.complex_eigenvalues().iter().copied().collect())
}

/// Poles of the loop designed for `designed` samples of delay when the plant's commands really
/// arrive `actual` samples late. The controller's actuator model follows the command it
/// believes acts (the oldest of its `designed` in flight), the real actuator the one that does;
/// so the state is [∫e, e, ė, v, v̂, u_{k−1} … u_{k−M}], M = max(designed, actual).
pub fn mismatched_poles(
    sigma: f64,
    w: f64,
    k: &DelayedGain,
    ts: f64,
    designed: usize,
    actual: usize,
) -> Option<Vec<Complex<f64>>> {
    let (phi, gamma) = sampled_axis(sigma, w, ts);
    let memory = designed.max(actual);
    let n = 5 + memory;
    // Index of u_{k−j} (j ≥ 1).
    let past = |j: usize| 4 + j;
    let mut command = DMatrix::zeros(1, n);
    for (i, ki) in k.state.iter().enumerate() {
        // The gain on v is on the controller's model v̂.
        command[(0, if i == 3 { 4 } else { i })] = -ki;
    }
    for i in 1..=designed {
        command[(0, past(designed + 1 - i))] -= k.in_flight[i - 1];
    }
    let acting_after = |delay: usize| {
        if delay == 0 {
            command.clone()
        } else {
            let mut row = DMatrix::zeros(1, n);
            row[(0, past(delay))] = 1.0;
            row
        }
    };
    let acting = acting_after(actual);
    let believed = acting_after(designed);
    let mut next = DMatrix::zeros(n, n);
    for r in 0..4 {
        for c in 0..4 {
            next[(r, c)] = phi[(r, c)];
        }
        let row = next.row(r) + &acting * gamma[r];
        next.set_row(r, &row);
    }
    let decay = phi[(3, 3)];
    next[(4, 4)] = decay;
    let row = next.row(4) + &believed * (1.0 - decay);
    next.set_row(4, &row);
    if memory > 0 {
        next.set_row(past(1), &command.row(0));
        for j in 2..=memory {
            next[(past(j), past(j - 1))] = 1.0;
        }
    }
    if next.iter().any(|v| !v.is_finite()) {
        return None;
    }
    Some(next.complex_eigenvalues().iter().copied().collect())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::control::sampled_design::{design_axis_sampled_gain, sampled_weights};

    const YAW_Q: [f64; 4] = [400.0, 0.0, 15000.0, 40.0];

    /// Σₖ ξₖᵀ Q ξₖ from ξ₀ = each unit vector (the trace of the cost matrix), for ξ⁺ = A ξ,
    /// by doubling: P ← P + AᵀPA, A ← A².
    fn total_cost(a: &DMatrix<f64>, q: &DMatrix<f64>) -> f64 {
        let (mut a, mut p) = (a.clone(), q.clone());
        for _ in 0..40 {
            p = &p + a.transpose() * &p * &a;
            a = &a * &a;
        }
        p.trace()
    }

    /// The cost of the command that acts: c(x_k, b₁) with the exact hold weights, as a state
    /// weight on ξ.
    fn acting_command_cost(sigma: f64, ts: f64, d: usize) -> DMatrix<f64> {
        let (qd, nd, rd) = sampled_weights(sigma, 15.0, &YAW_Q, 2000.0, ts);
        let n = 4 + d;
        let mut q = DMatrix::zeros(n, n);
        q.view_mut((0, 0), (4, 4)).copy_from(&qd);
        q.view_mut((0, 4), (4, 1)).copy_from(&nd);
        q.view_mut((4, 0), (1, 4)).copy_from(&nd.transpose());
        q[(4, 4)] = rd;
        q
    }

    fn closed_loop(sigma: f64, ts: f64, d: usize, k: &[f64]) -> DMatrix<f64> {
        let (a, b) = augmented_axis(sigma, 15.0, ts, d);
        a - b * DMatrix::from_row_slice(1, 4 + d, k)
    }

    #[test]
    fn the_predictor_gain_minimises_the_cost_of_the_commands_that_act() {
        // Yaw at 250 Hz with 1 and 3 samples in flight: no small change of any element of the
        // augmented gain lowers the true cost Σ c(x_k, u_{k−d}), computed on the augmented loop
        // independently of the prediction argument.
        let (sigma, ts) = (48000.0, 4e-3);
        let k = design_axis_sampled_gain(sigma, 15.0, &YAW_Q, 2000.0, ts).unwrap();
        for d in [1, 3] {
            let g = predictor_gain(sigma, 15.0, &k, ts, d);
            let best: Vec<f64> = g.state.iter().chain(&g.in_flight[..d]).copied().collect();
            let q = acting_command_cost(sigma, ts, d);
            let optimum = total_cost(&closed_loop(sigma, ts, d, &best), &q);
            assert!(optimum.is_finite(), "d = {d}");
            for i in 0..best.len() {
                for step in [1e-3, -1e-3] {
                    let mut other = best.clone();
                    other[i] += step * best[i].abs().max(1e-6);
                    let cost = total_cost(&closed_loop(sigma, ts, d, &other), &q);
                    assert!(
                        cost >= optimum * (1.0 - 1e-12),
                        "d = {d}: gain[{i}] {step:+e} lowers the cost {optimum} to {cost}"
                    );
                }
            }
        }
    }

    #[test]
    fn the_delayed_loop_keeps_the_undelayed_poles_and_adds_d_at_zero() {
        let (sigma, ts) = (48000.0, 1e-2);
        let k = design_axis_sampled_gain(sigma, 15.0, &YAW_Q, 2000.0, ts).unwrap();
        let undelayed = delayed_poles(sigma, 15.0, &DelayedGain::undelayed(&k), ts, 0).unwrap();
        let d = 3;
        let delayed =
            delayed_poles(sigma, 15.0, &predictor_gain(sigma, 15.0, &k, ts, d), ts, d).unwrap();
        assert_eq!(delayed.len(), 4 + d);
        // (A nilpotent block's eigenvalues come out of round-off as its cube root here.)
        let near_zero = delayed.iter().filter(|z| z.norm() < 1e-3).count();
        assert_eq!(near_zero, d, "{delayed:?}");
        for p in &undelayed {
            let nearest = delayed
                .iter()
                .map(|z| (z - p).norm())
                .fold(f64::MAX, f64::min);
            assert!(nearest < 1e-6, "pole {p} lost: {delayed:?}");
        }
    }

    #[test]
    fn without_delay_the_gain_is_the_undelayed_one_bit_for_bit() {
        let k = [0.1, 0.2, -0.3, 0.4];
        assert_eq!(predictor_gain(48000.0, 15.0, &k, 1e-3, 0).state, k);
        assert_eq!(
            predictor_gain(48000.0, 15.0, &k, 1e-3, 0).in_flight,
            [0.0; MAX_DELAY_SAMPLES]
        );
    }

    #[test]
    fn delay_rounds_up_to_whole_samples_but_not_on_round_off() {
        assert_eq!(delay_samples(0.0, 4e-3), 0);
        assert_eq!(delay_samples(0.012, 0.004), 3);
        assert_eq!(delay_samples(0.03, 0.01), 3);
        assert_eq!(delay_samples(0.0121, 0.004), 4);
        assert_eq!(delay_samples(1e-4, 4e-3), 1);
        assert_eq!(delay_samples(1.5e-3, 5e-4), 3);
    }
}
