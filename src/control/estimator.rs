//! Least-squares estimation of α = 1/J with projection (eqs. 21–23, 25), one per axis.
//!
//! Parametric model z = α μ with z = s/(s+λ)·η̇ and μ = 2Kl·w/((s+λ)(s+w))·u. Since w/(s+w)·u is
//! the actuator state v, μ = 2Kl/(s+λ)·v, driven by the controller's internal actuator model.
//! Both filters are discretised exactly for inputs held over a sample. The update of p is the
//! semi-implicit step p ← p(1+βTs)/(1 + Ts p μ²/m²), which keeps p > 0 for every input, and α̂
//! uses the updated p so its step gain stays below one (no overshoot for p(0) ~ 1e9). p is kept
//! at most p_max: with forgetting and no excitation it grows by (1 + βTs) per sample.
//! With the inputs conditioned to the envelope (`crate::limits`) every term is bounded, so α̂,
//! p and both filters stay finite; a non-finite step is skipped all the same.
//!
//! Two samplings of the parametric model. `exact_sampling = false` (the paper's, with
//! `design = "paper"`): both filters run on their inputs held over a sample. But η̇ ramps and
//! v relaxes within a sample, so z ≠ α μ by a term of order Ts: on the paper's square α̂
//! settles 0.3 % high at 2 kHz, and (with the discrete gains) 7.5 % high at 100 Hz. `exact_sampling = true` (`design =
//! "discrete"`): the model of the sampled plant itself. Over one sample, with the command u
//! held and v relaxing to it, η̇(k) − η̇(k−1) = α·2Kl·∫v dt exactly, and ∫v dt is known from v
//! and u (`advance`). Both sides go through the same stable filter, the discrete 1/(s+λ) with
//! the continuous one's DC gain, so z = α μ holds at the samples for any Ts.

/// Which estimator of α = 1/J the adaptive controller runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum EstimatorMethod {
    /// The paper's least squares with projection (eqs. 21–23). Sensor noise on the rate biases
    /// it high (`crate::control::instrumental` says why).
    #[default]
    LeastSquares,
    /// The same model and filters, with instruments from a noise-free shadow of the loop that
    /// flies the reference: unbiased under sensor noise, as long as the reference does not
    /// depend on the measurements.
    InstrumentalVariable,
}

/// Estimator settings (see [`crate::config::EstimatorConfig`] for the defaults).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct EstimatorParams {
    pub lambda: f64,
    /// 2·K·l, the known factor of σ = 2Kl·α.
    pub input_gain: f64,
    pub alpha_min: f64,
    pub alpha_max: f64,
    pub forgetting: f64,
    pub p0: f64,
    /// Bound on p (forgetting without excitation would grow it without limit).
    pub p_max: f64,
    pub alpha_hat0: f64,
    /// The parametric model of the sampled plant (see the module text), not the continuous
    /// filters on held inputs.
    pub exact_sampling: bool,
    /// The estimator this axis runs (the instrumental one always samples exactly).
    pub method: EstimatorMethod,
}

/// State of one estimator; plain data so it can be copied into an FMU state.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct LeastSquaresEstimator {
    params: EstimatorParams,
    ts: f64,
    /// e^{−λTs}, and the input weight: (1 − e^{−λTs})/λ on held inputs, (1 − e^{−λTs})/(λTs)
    /// on increments (exact sampling); precomputed.
    decay: f64,
    input_weight: f64,
    /// Held inputs: η̇/(s+λ), so that z = η̇ − λ·zeta. Exact sampling: z itself.
    zeta: f64,
    mu: f64,
    /// Exact sampling: η̇ at the last sample, and 2Kl·∫v dt over the sample since then.
    last_rate: f64,
    pending_input: f64,
    alpha_hat: f64,
    p: f64,
}

impl LeastSquaresEstimator {
    pub fn new(params: EstimatorParams, ts: f64) -> Self {
        let decay = (-params.lambda * ts).exp();
        let held_weight = (1.0 - decay) / params.lambda;
        LeastSquaresEstimator {
            params,
            ts,
            decay,
            input_weight: if params.exact_sampling {
                held_weight / ts
            } else {
                held_weight
            },
            zeta: 0.0,
            mu: 0.0,
            last_rate: 0.0,
            pending_input: 0.0,
            alpha_hat: params.alpha_hat0,
            p: params.p0,
        }
    }

    /// One sample: `eta_dot` is the measured rate, `v` the modelled actuator state of the axis
    /// at this sample (held inputs only; exact sampling takes the input from `advance`).
    /// Returns the new α̂.
    #[inline]
    pub fn update(&mut self, eta_dot: f64, v: f64) -> f64 {
        let pr = &self.params;
        let (z, mu) = if pr.exact_sampling {
            // Both filters take this sample's interval: z = α μ at the samples.
            self.zeta = self.decay * self.zeta + self.input_weight * (eta_dot - self.last_rate);
            self.mu = self.decay * self.mu + self.input_weight * self.pending_input;
            self.last_rate = eta_dot;
            (self.zeta, self.mu)
        } else {
            (eta_dot - pr.lambda * self.zeta, self.mu)
        };
        let m2 = 1.0 + mu * mu;
        let inside = self.alpha_hat > pr.alpha_min && self.alpha_hat < pr.alpha_max;
        if inside {
            let p =
                self.p * (1.0 + pr.forgetting * self.ts) / (1.0 + self.ts * self.p * mu * mu / m2);
            // min() also keeps the old p should the update be NaN (it cannot be for finite data).
            self.p = p.min(pr.p_max);
        }
        let epsilon = (z - self.alpha_hat * mu) / m2;
        let step = self.ts * self.p * epsilon * mu;
        // Projection onto Ω: a step that would leave [α_min, α_max] stops on the boundary; from
        // the boundary only steps back inside are taken.
        if step.is_finite() {
            self.alpha_hat = (self.alpha_hat + step).clamp(pr.alpha_min, pr.alpha_max);
        }
        if !pr.exact_sampling {
            self.zeta = self.decay * self.zeta + self.input_weight * eta_dot;
            self.mu = self.decay * self.mu + self.input_weight * pr.input_gain * v;
        }
        self.alpha_hat
    }

    /// Exact sampling: the axis's ∫v dt over the sample that starts now (from the actuator
    /// model and the command held over it), for the next `update`. Without it, nothing.
    #[inline]
    pub fn advance(&mut self, v_integral: f64) {
        self.pending_input = self.params.input_gain * v_integral;
    }

    pub fn alpha_hat(&self) -> f64 {
        self.alpha_hat
    }

    pub fn covariance(&self) -> f64 {
        self.p
    }

    /// The covariance is held at p_max (conditioned, see `update`).
    pub fn covariance_at_bound(&self) -> bool {
        self.p >= self.params.p_max
    }

    pub fn regressor(&self) -> f64 {
        self.mu
    }

    pub fn params(&self) -> &EstimatorParams {
        &self.params
    }

    /// The invariants every estimator state meets, whatever its inputs were: the same
    /// parameters and precomputed constants as a fresh one at period `ts`, α̂ in Ω,
    /// 0 ≤ p ≤ p_max, and filters within the bounds their inputs' envelope implies
    /// (|η̇| ≤ `rate_bound`, |v| ≤ `v_bound`). `Err` names the field.
    pub fn check(
        &self,
        params: &EstimatorParams,
        ts: f64,
        rate_bound: f64,
        v_bound: f64,
    ) -> Result<(), &'static str> {
        let fresh = LeastSquaresEstimator::new(*params, ts);
        if self.params != *params
            || self.ts != ts
            || self.decay != fresh.decay
            || self.input_weight != fresh.input_weight
        {
            return Err("parameters (differ from the design)");
        }
        let pr = &self.params;
        if !(self.alpha_hat >= pr.alpha_min && self.alpha_hat <= pr.alpha_max) {
            return Err("alpha_hat (outside Ω)");
        }
        if !(self.p >= 0.0 && self.p <= pr.p_max) {
            return Err("p (outside [0, p_max])");
        }
        // Each filter is a convex blend of its old value and input/λ: it stays within the
        // input bound / λ (1e-9 of slack for round-off).
        let slack = 1.0 + 1e-9;
        let within = |x: f64, bound: f64| crate::limits::Range::new(-bound, bound).contains(x);
        // On increments (exact sampling) the rate filter's input is at most 2·rate_bound per
        // sample, the regressor's at most input_gain·v_bound·Ts.
        let zeta_bound = if pr.exact_sampling {
            2.0 * rate_bound / (pr.lambda * ts)
        } else {
            rate_bound / pr.lambda
        };
        if !within(self.zeta, slack * zeta_bound) {
            return Err("zeta (rate filter out of its bound)");
        }
        if !within(self.mu, slack * pr.input_gain * v_bound / pr.lambda) {
            return Err("mu (regressor filter out of its bound)");
        }
        if !within(self.last_rate, rate_bound) {
            return Err("last_rate (outside the rate envelope)");
        }
        if !within(self.pending_input, slack * pr.input_gain * v_bound * ts) {
            return Err("pending_input (more than the actuator envelope gives in a sample)");
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn params() -> EstimatorParams {
        EstimatorParams {
            lambda: 15.0,
            input_gain: 48.0,
            alpha_min: 0.0,
            alpha_max: 50.0,
            forgetting: 0.0,
            p0: 1e9,
            p_max: 1e12,
            alpha_hat0: 25.0,
            exact_sampling: false,
            method: EstimatorMethod::LeastSquares,
        }
    }

    /// Simulates η̈ = 2Kl·α·v with v a rich (two-sine) signal, integrated finely, sampled at Ts.
    fn run_channel(alpha: f64, est: &mut LeastSquaresEstimator, seconds: f64, amplitude: f64) {
        let ts = 5e-4;
        let sub = 20;
        let h = ts / sub as f64;
        let mut eta_dot = 0.0;
        let mut t: f64 = 0.0;
        for _ in 0..(seconds / ts) as usize {
            let v_at = |t: f64| amplitude * ((3.0 * t).sin() + 0.5 * (7.3 * t).sin());
            est.update(eta_dot, v_at(t));
            for _ in 0..sub {
                // Midpoint rule on η̇' = 48 α v(t).
                eta_dot += h * 48.0 * alpha * v_at(t + 0.5 * h);
                t += h;
            }
        }
    }

    #[test]
    fn converges_to_a_known_alpha_within_one_percent() {
        let mut est = LeastSquaresEstimator::new(params(), 5e-4);
        run_channel(20.0, &mut est, 20.0, 1e-3);
        let a = est.alpha_hat();
        assert!((a - 20.0).abs() < 0.2, "α̂ = {a}");
        assert!(est.covariance() > 0.0);
    }

    /// η̈ = 48 α v with the command u held over each sample of `ts` and v relaxing to it at
    /// w = 15 rad/s (as the controller's actuator model has it), integrated finely. Returns α̂
    /// after `seconds`; `exact` picks the estimator's sampling.
    fn sampled_channel(alpha: f64, ts: f64, exact: bool, seconds: f64) -> f64 {
        let (w, sub) = (15.0, 200);
        let h = ts / sub as f64;
        let mut est = LeastSquaresEstimator::new(
            EstimatorParams {
                exact_sampling: exact,
                ..params()
            },
            ts,
        );
        let (mut eta_dot, mut v, mut t) = (0.0, 0.0f64, 0.0f64);
        for _ in 0..(seconds / ts).round() as usize {
            let u = 1e-3 * ((3.0 * t).sin() + 0.5 * (7.3 * t).sin());
            est.update(eta_dot, v);
            let a = (-w * ts).exp();
            est.advance(ts * u + (1.0 - a) / w * (v - u));
            for _ in 0..sub {
                // Exact for v over the sub-step, midpoint for η̇.
                let v_mid = u + (v - u) * (-w * 0.5 * h).exp();
                eta_dot += h * 48.0 * alpha * v_mid;
                v = u + (v - u) * (-w * h).exp();
                t += h;
            }
        }
        est.alpha_hat()
    }

    #[test]
    fn exact_sampling_is_unbiased_at_100_hz_where_held_inputs_are_not() {
        let exact = sampled_channel(20.0, 0.01, true, 60.0);
        assert!((exact - 20.0).abs() < 1e-3 * 20.0, "exact: α̂ = {exact}");
        let held = sampled_channel(20.0, 0.01, false, 60.0);
        assert!((held - 20.0).abs() > 0.03 * 20.0, "held: α̂ = {held}");
        // At 2 kHz held inputs are close (0.4 % here), as the paper ran them.
        let fast = sampled_channel(20.0, 5e-4, false, 60.0);
        assert!(
            (fast - 20.0).abs() < 0.01 * 20.0,
            "held at 2 kHz: α̂ = {fast}"
        );
    }

    #[test]
    fn projection_keeps_alpha_in_omega_and_p_positive_under_adversarial_input() {
        let mut est = LeastSquaresEstimator::new(params(), 5e-4);
        let mut seen_max: f64 = f64::MIN;
        let mut seen_min: f64 = f64::MAX;
        // Inconsistent data: huge rates with tiny/huge/alternating regressor inputs.
        for k in 0..200_000u32 {
            let s = if k % 3 == 0 { 1.0 } else { -1.0 };
            let eta_dot = s * 1e4 * ((k % 17) as f64 - 8.0);
            let v = match k % 5 {
                0 => 0.0,
                1 => 1e-9,
                2 => -1e6,
                3 => 1e6,
                _ => s * 0.3,
            };
            let a = est.update(eta_dot, v);
            seen_max = seen_max.max(a);
            seen_min = seen_min.min(a);
            assert!(
                est.covariance() > 0.0 && est.covariance().is_finite(),
                "p = {}",
                est.covariance()
            );
        }
        assert!(
            seen_min >= 0.0 && seen_max <= 50.0,
            "[{seen_min}, {seen_max}]"
        );
        // The adversarial data did push α̂ to both edges, so the projection was exercised.
        assert_eq!(seen_min, 0.0);
        assert_eq!(seen_max, 50.0);
    }

    #[test]
    fn without_excitation_the_estimate_stays_put() {
        let mut est = LeastSquaresEstimator::new(params(), 5e-4);
        for _ in 0..10_000 {
            est.update(0.0, 0.0);
        }
        assert_eq!(est.alpha_hat(), 25.0);
        assert_eq!(est.covariance(), 1e9);
    }
}
