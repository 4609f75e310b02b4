//! Estimation of α = 1/J by instrumental variables: the least-squares estimator's model and
//! filters, with the regressor in the correlations replaced by an instrument that the
//! sensor noise cannot reach.
//!
//! Why least squares is biased under sensor noise. The parametric model z = α μ holds for the
//! true rate; with a measured rate η̇ + n it reads z = α μ + e, e = s/(s+λ)·n (exact sampling:
//! the same filter on the increments of n). e is the noise itself plus a tail, −λ/(s+λ)·n, that
//! remembers the noise of the last ~1/λ seconds. μ is made from the controller's own commands,
//! and every command fed back a measured rate: a positive n(k) drives the command and, through
//! the actuator, μ negative over the samples after k, while the tail of e over those samples is
//! negative too. So `E[e μ] > 0` and least squares, which solves `E[(z − α̂μ)μ] = 0`, settles at
//! `α̂ = α + E[e μ]/E[μ²]`, too high. A measurement held over several samples (a master whose
//! communication step is a multiple of Ts, a sensor slower than the loop) puts n itself, not
//! only its tail, into the z of the samples whose μ it already drove, and the bias grows.
//! The derivation and the runs that check it are in the book's chapter on the estimator.
//!
//! The instrument. ξ is μ's filter applied to the actuator states of a noise-free shadow of the
//! loop that flies the same reference (`crate::control::reference_shadow`). It is correlated
//! with the reference-driven part of μ and with nothing the sensors add, so `E[ξ e] = 0` and the
//! estimate α̂ = Σ ξ z / Σ ξ μ is consistent, whatever the noise's colour, whatever the hold.
//! The estimate is kept in that closed form, as an information D = 1/p₀ + Σ Ts ξμ/m² and a
//! moment A = α̂₀/p₀ + Σ Ts ξz/m² (the prior α̂₀ weighs 1/p₀, as in least squares), so no
//! convergence rate depends on how well the shadow's scale matches the vehicle's. Forgetting
//! discounts both by 1/(1 + βTs) per sample, as it does p⁻¹ in least squares. The normalisation
//! m² = 1 + ξ² uses the instrument, which carries no noise.
//!
//! Held measurements. A master whose communication step spans n samples hands the controller
//! one measurement for all n, and the plant gets only the last command of the n. So the
//! estimator works on the intervals between fresh measurements: over each, the command that
//! acted is the last one issued before it ended, held from its start (exact for a master that
//! steps the controller before the plant; with n = 1 it is the per-sample model). Its own
//! actuator model follows those commands; the controller's, which the gains feed back, does not
//! change. A measurement that stays the same for `MAX_HELD_SAMPLES` samples closes the interval
//! all the same (a vehicle at rest in a noise-free simulation).
//!
//! Bounds. α̂ is A/D projected onto `[α_min, α_max]`. D is kept at least 1/p_max (p ≤ p_max): when
//! a sample would take it below (ξ and μ briefly of opposite sign, or forgetting without
//! excitation), the estimator restarts from its current α̂ with that weight. Both filters run on
//! the exact-sampling model whatever the gain design, so the estimate has no O(Ts) offset.
//! With the inputs conditioned to the envelope every term is bounded; a non-finite step is
//! skipped.

use super::estimator::EstimatorParams;
use serde::{Deserialize, Serialize};

/// The longest interval between fresh measurements the estimator waits for, in samples.
pub const MAX_HELD_SAMPLES: u32 = 64;

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct InstrumentalEstimator {
    params: EstimatorParams,
    ts: f64,
    /// e^{−λTs} and e^{−wTs} (w: the actuator bandwidth), precomputed.
    decay: f64,
    actuator_decay: f64,
    actuator_bandwidth: f64,
    /// 1/(1 + βTs).
    discount: f64,
    /// z, μ and ξ: the filtered rate increments, regressor and instrument.
    z: f64,
    mu: f64,
    xi: f64,
    /// η̇ at the last fresh measurement (`None` before the first).
    last_rate: Option<f64>,
    /// The axis actuator state of this estimator's model, at the last fresh measurement.
    actuator: f64,
    /// The axis command issued last, samples since the last fresh measurement, and the
    /// shadow's ∫v dt over them.
    command: f64,
    held: u32,
    shadow_integral: f64,
    /// D, and A − α̂₀·D (kept relative to the prior so that α̂ = α̂₀ + (A − α̂₀D)/D is α̂₀
    /// exactly until data arrive).
    information: f64,
    moment: f64,
    alpha_hat: f64,
}

impl InstrumentalEstimator {
    /// `actuator_bandwidth` is the rotors' w. The actuator model starts at rest, as the
    /// controller's does at hover (a pitch or roll share of 0).
    pub fn new(params: EstimatorParams, ts: f64, actuator_bandwidth: f64) -> Self {
        InstrumentalEstimator {
            params,
            ts,
            decay: (-params.lambda * ts).exp(),
            actuator_decay: (-actuator_bandwidth * ts).exp(),
            actuator_bandwidth,
            discount: 1.0 / (1.0 + params.forgetting * ts),
            z: 0.0,
            mu: 0.0,
            xi: 0.0,
            last_rate: None,
            actuator: 0.0,
            command: 0.0,
            held: 0,
            shadow_integral: 0.0,
            information: 1.0 / params.p0,
            moment: 0.0,
            alpha_hat: params.alpha_hat0,
        }
    }

    /// One sample with the measured rate `eta_dot`; `fresh` says whether the measurement is new
    /// (not the one of the previous sample held). Returns the new α̂.
    #[inline]
    pub fn update(&mut self, eta_dot: f64, fresh: bool) -> f64 {
        let Some(last_rate) = self.last_rate else {
            self.last_rate = Some(eta_dot);
            return self.alpha_hat;
        };
        if !fresh && self.held < MAX_HELD_SAMPLES {
            return self.alpha_hat;
        }
        let n = self.held.max(1);
        let span = n as f64 * self.ts;
        // The interval's command acted from its start: ∫v dt, and where v ends.
        let settle = self.actuator_decay.powi(n as i32);
        let u = self.command;
        let v_integral = span * u + (1.0 - settle) / self.actuator_bandwidth * (self.actuator - u);
        self.actuator = settle * self.actuator + (1.0 - settle) * u;
        let pr = &self.params;
        let decay = self.decay.powi(n as i32);
        let weight = (1.0 - decay) / (pr.lambda * span);
        self.z = decay * self.z + weight * (eta_dot - last_rate);
        self.mu = decay * self.mu + weight * pr.input_gain * v_integral;
        self.xi = decay * self.xi + weight * pr.input_gain * self.shadow_integral;
        self.last_rate = Some(eta_dot);
        self.held = 0;
        self.shadow_integral = 0.0;
        self.correlate(span, n)
    }

    /// Adds the interval's correlations and forms α̂ = A/D.
    #[inline]
    fn correlate(&mut self, span: f64, n: u32) -> f64 {
        let pr = &self.params;
        let weight = span / (1.0 + self.xi * self.xi);
        let discount = self.discount.powi(n as i32);
        let information = discount * self.information + weight * self.xi * self.mu;
        let residual = self.z - pr.alpha_hat0 * self.mu;
        let moment = discount * self.moment + weight * self.xi * residual;
        if !(information.is_finite() && moment.is_finite()) {
            return self.alpha_hat;
        }
        let floor = 1.0 / pr.p_max;
        if information >= floor {
            self.information = information;
            self.moment = moment;
            let estimate = pr.alpha_hat0 + moment / information;
            if estimate.is_finite() {
                self.alpha_hat = estimate.clamp(pr.alpha_min, pr.alpha_max);
            }
        } else {
            // Restart from the estimate in force with the least weight p_max allows.
            self.information = floor;
            self.moment = (self.alpha_hat - pr.alpha_hat0) * floor;
        }
        self.alpha_hat
    }

    /// After a sample's command: the axis command that acts from now (the saturated PWM's axis
    /// share) and the shadow's ∫v dt over the coming sample.
    #[inline]
    pub fn issue(&mut self, axis_command: f64, shadow_integral: f64) {
        self.command = axis_command;
        self.held += 1;
        self.shadow_integral += shadow_integral;
    }

    pub fn alpha_hat(&self) -> f64 {
        self.alpha_hat
    }

    /// p = 1/D, the least-squares covariance's counterpart (at most p_max, also when D sits
    /// on its floor 1/p_max and the division rounds up).
    pub fn covariance(&self) -> f64 {
        (1.0 / self.information).min(self.params.p_max)
    }

    pub fn covariance_at_bound(&self) -> bool {
        self.information <= 1.0 / self.params.p_max
    }

    pub fn regressor(&self) -> f64 {
        self.mu
    }

    pub fn params(&self) -> &EstimatorParams {
        &self.params
    }

    /// The invariants every state meets (as `LeastSquaresEstimator::check`): the design's
    /// parameters and constants, α̂ in Ω, D ≥ 1/p_max and finite, filters within the bounds
    /// their inputs imply (|η̇| ≤ `rate_bound`, |v| ≤ `v_bound`, the shadow's ∫v dt per sample
    /// ≤ `instrument_bound`). `Err` names the field.
    pub fn check(
        &self,
        params: &EstimatorParams,
        ts: f64,
        rate_bound: f64,
        v_bound: f64,
        instrument_bound: f64,
    ) -> Result<(), &'static str> {
        let fresh = InstrumentalEstimator::new(*params, ts, self.actuator_bandwidth);
        if self.params != *params
            || self.ts != ts
            || self.decay != fresh.decay
            || self.actuator_decay != fresh.actuator_decay
            || self.discount != fresh.discount
        {
            return Err("parameters (differ from the design)");
        }
        let pr = &self.params;
        if !(self.alpha_hat >= pr.alpha_min && self.alpha_hat <= pr.alpha_max) {
            return Err("alpha_hat (outside Ω)");
        }
        if !(self.information >= 1.0 / pr.p_max && self.information.is_finite()) {
            return Err("information (below 1/p_max or not finite)");
        }
        if !self.moment.is_finite() {
            return Err("moment (not finite)");
        }
        if self.held > MAX_HELD_SAMPLES {
            return Err("held (more samples than an interval may hold)");
        }
        let slack = 1.0 + 1e-9;
        let within = |x: f64, bound: f64| crate::limits::Range::new(-bound, bound).contains(x);
        let g = pr.input_gain;
        // Each filter blends its old value with its input's mean rate over the interval.
        if !within(self.z, slack * 2.0 * rate_bound / (pr.lambda * ts)) {
            return Err("z (rate filter out of its bound)");
        }
        if !within(self.mu, slack * g * v_bound / pr.lambda) {
            return Err("mu (regressor filter out of its bound)");
        }
        if !within(self.xi, slack * g * instrument_bound / (pr.lambda * ts)) {
            return Err("xi (instrument filter out of its bound)");
        }
        if !self.last_rate.is_none_or(|r| within(r, rate_bound)) {
            return Err("last_rate (outside the rate envelope)");
        }
        if !within(self.actuator, v_bound) || !within(self.command, v_bound) {
            return Err("actuator (outside the actuator envelope)");
        }
        let held_bound = slack * instrument_bound * self.held as f64;
        if !within(self.shadow_integral, held_bound) {
            return Err("shadow_integral (more than the shadow gives over the interval)");
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::EstimatorMethod;
    use crate::control::estimator::LeastSquaresEstimator;
    use rand::SeedableRng;
    use rand_distr::{Distribution, Normal};

    fn params(method: EstimatorMethod) -> EstimatorParams {
        EstimatorParams {
            lambda: 15.0,
            input_gain: 48.0,
            alpha_min: 0.0,
            alpha_max: 100.0,
            forgetting: 0.0,
            p0: 1e9,
            p_max: 1e12,
            alpha_hat0: 25.0,
            exact_sampling: true,
            method,
        }
    }

    const W: f64 = 15.0;
    const DRIVE: f64 = 1e-3;
    const GAIN: f64 = 0.05;

    /// One axis in closed loop: η̈ = 48 α v, v relaxing to the command at w, the command a
    /// reference-driven part minus a rate feedback of the *measured* rate (σ-noisy, and held
    /// over `hold` samples, of which only the last command reaches the plant, as a master with
    /// a longer communication step does). Returns (least squares, instrumental) α̂.
    fn noisy_axis(alpha: f64, noise: f64, hold: usize, seconds: f64) -> (f64, f64) {
        let ts = 5e-4;
        let sub = 10;
        let h = ts / sub as f64;
        let mut ls = LeastSquaresEstimator::new(params(EstimatorMethod::LeastSquares), ts);
        let mut iv =
            InstrumentalEstimator::new(params(EstimatorMethod::InstrumentalVariable), ts, W);
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
        let normal = Normal::new(0.0, 1.0).unwrap();
        let (mut rate, mut v, mut v_model) = (0.0f64, 0.0f64, 0.0f64);
        let (mut v_shadow, mut rate_shadow) = (0.0f64, 0.0f64);
        let (a, relax) = ((-W * ts).exp(), (1.0 - (-W * ts).exp()) / W);
        let mut measured = 0.0;
        let steps = (seconds / ts) as usize;
        for k in 0..steps {
            let t = k as f64 * ts;
            let fresh = k % hold == 0;
            if fresh {
                measured = rate + noise * normal.sample(&mut rng);
            }
            ls.update(measured, v_model);
            iv.update(measured, fresh);
            let drive = DRIVE * ((1.3 * t).sin() + (0.4 * t).sin().signum());
            let u = drive - GAIN * measured;
            // The shadow: the same loop on the drive alone, without noise (Euler is enough).
            let u_shadow = drive - GAIN * rate_shadow;
            let shadow_integral = ts * u_shadow + relax * (v_shadow - u_shadow);
            rate_shadow += 48.0 * alpha * shadow_integral;
            v_shadow = a * v_shadow + (1.0 - a) * u_shadow;
            iv.issue(u, shadow_integral);
            let model_integral = ts * u + relax * (v_model - u);
            ls.advance(model_integral);
            v_model = a * v_model + (1.0 - a) * u;
            if k % hold == hold - 1 {
                let applied = u;
                // The plant gets this batch's last command over the whole batch.
                for _ in 0..sub * hold {
                    let v_mid = applied + (v - applied) * (-W * 0.5 * h).exp();
                    rate += h * 48.0 * alpha * v_mid;
                    v = applied + (v - applied) * (-W * h).exp();
                }
            }
        }
        (ls.alpha_hat(), iv.alpha_hat())
    }

    #[test]
    fn rate_noise_fed_back_biases_least_squares_high_but_not_the_instruments() {
        let (ls, iv) = noisy_axis(30.0, 0.03, 1, 60.0);
        assert!(ls > 30.0 * 1.1, "least squares: α̂ = {ls}");
        assert!((iv - 30.0).abs() < 0.04 * 30.0, "instrumental: α̂ = {iv}");
    }

    #[test]
    fn a_measurement_held_over_two_samples_does_not_bias_the_instruments() {
        let (ls, iv) = noisy_axis(30.0, 0.03, 2, 60.0);
        assert!(ls > 30.0 * 1.1, "least squares: α̂ = {ls}");
        assert!((iv - 30.0).abs() < 0.04 * 30.0, "instrumental: α̂ = {iv}");
    }

    #[test]
    fn without_noise_both_agree_with_the_truth() {
        let (ls, iv) = noisy_axis(30.0, 0.0, 1, 60.0);
        assert!((ls - 30.0).abs() < 0.005 * 30.0, "least squares: α̂ = {ls}");
        assert!((iv - 30.0).abs() < 0.005 * 30.0, "instrumental: α̂ = {iv}");
    }

    #[test]
    fn without_excitation_the_estimate_stays_put() {
        let p = params(EstimatorMethod::InstrumentalVariable);
        let mut est = InstrumentalEstimator::new(p, 5e-4, W);
        for _ in 0..10_000 {
            est.update(0.0, true);
            est.issue(0.0, 0.0);
        }
        assert_eq!(est.alpha_hat(), 25.0);
        assert!((est.covariance() / 1e9 - 1.0).abs() < 1e-12);
    }

    #[test]
    fn adversarial_inputs_keep_alpha_in_omega_and_the_state_within_its_bounds() {
        let p = params(EstimatorMethod::InstrumentalVariable);
        let ts = 5e-4;
        let (rate_bound, v_bound, shadow_bound) = (1e4, 1e6, 1e6 * ts);
        let mut est = InstrumentalEstimator::new(p, ts, W);
        let (mut lo, mut hi) = (f64::MAX, f64::MIN);
        for k in 0..200_000u32 {
            let s = if k % 3 == 0 { 1.0 } else { -1.0 };
            let rate = s * 1e3 * ((k % 17) as f64 - 8.0);
            let a = est.update(rate, k % 7 != 0);
            lo = lo.min(a);
            hi = hi.max(a);
            let u = match k % 5 {
                0 => 0.0,
                1 => 1e-9,
                2 => -v_bound,
                3 => v_bound,
                _ => s * 0.3,
            };
            let shadow = if k % 11 < 5 {
                shadow_bound
            } else {
                -s * shadow_bound
            };
            est.issue(u, shadow);
            assert_eq!(est.check(&p, ts, rate_bound, v_bound, shadow_bound), Ok(()));
        }
        // The data pushed α̂ onto both edges of Ω, so the projection was exercised.
        assert_eq!((lo, hi), (0.0, 100.0));
    }
}
