//! Validation of a [`ControllerConfig`]: every field against its envelope (`limits`), the
//! fields against each other, and the designed loops against the sample period and delay.

use super::{err, CommandDelay, ConfigError, ControllerConfig, Design, GainDesign, LoopWeights};
use crate::control::delay::{delay_samples, DelayedGain, MAX_DELAY_SAMPLES};
use crate::control::estimator::EstimatorParams;
use crate::control::mixing::{CandidateSet, MAX_CANDIDATES};
use crate::control::sampled_design::first_delay_error;
use crate::control::sampled_stability::check_delayed_loop;
use crate::limits;

impl ControllerConfig {
    /// Checks every field and designs the loops; the first problem found is returned.
    pub fn validated(&self) -> Result<Design, ConfigError> {
        let design = self.designed_unchecked()?;
        self.check_sampled_stability(&design)?;
        Ok(design)
    }

    /// Everything [`ControllerConfig::validated`] does except refusing a sample period at
    /// which a sampled loop is unstable. Only for tests that show that the refusal is real.
    pub(crate) fn designed_unchecked(&self) -> Result<Design, ConfigError> {
        limits::SAMPLE_PERIOD.check("sample_period", self.sample_period)?;
        self.vehicle.validate("vehicle")?;
        self.check_estimator()?;
        self.check_subsets()?;
        let delay = self.delay_samples()?;
        let gains = self.candidate_gains_checked()?;
        let v = &self.vehicle;
        let candidate_weights = LoopWeights {
            q: self.candidate_q,
            r: self.candidate_r,
        };
        let candidates = CandidateSet::new(&self.subsets, &gains).with_delay(|j, centre, k| {
            let sigma = v.sigma_per_alpha() * centre;
            let fields = ("candidate_q", "candidate_r");
            let name = format!("candidate {}", j + 1);
            self.delayed_gain(&name, sigma, &candidate_weights, fields, k, delay)
        })?;
        let altitude_gain = self.fixed_loop_gain("altitude", v.sigma_altitude(), &self.altitude)?;
        let yaw_gain = self.fixed_loop_gain("yaw", v.sigma_yaw(), &self.yaw)?;
        let altitude_delayed = self.delayed_gain(
            "altitude",
            v.sigma_altitude(),
            &self.altitude,
            ("altitude.q", "altitude.r"),
            &altitude_gain,
            delay,
        )?;
        let yaw_delayed = self.delayed_gain(
            "yaw",
            v.sigma_yaw(),
            &self.yaw,
            ("yaw.q", "yaw.r"),
            &yaw_gain,
            delay,
        )?;
        self.check_outer_and_pwm()?;
        if self.fixed_candidate == 0 || self.fixed_candidate > candidates.len() {
            return err(
                "fixed_candidate",
                format!(
                    "{} is not in 1..={}",
                    self.fixed_candidate,
                    candidates.len()
                ),
            );
        }
        self.square.validate("square")?;
        let e = &self.estimator;
        let estimator = |input_gain| EstimatorParams {
            lambda: e.lambda,
            input_gain,
            alpha_min: e.alpha_min,
            alpha_max: e.alpha_max,
            forgetting: e.forgetting,
            p0: e.p0,
            p_max: e.p_max,
            alpha_hat0: e.alpha_hat0,
            exact_sampling: self.design == GainDesign::Discrete,
            method: e.method,
        };
        Ok(Design {
            config: self.clone(),
            candidates,
            altitude_gain,
            yaw_gain,
            delay_samples: delay,
            altitude_delayed,
            yaw_delayed,
            pitch_estimator: estimator(v.sigma_per_alpha()),
            roll_estimator: estimator(v.sigma_per_alpha()),
        })
    }

    /// The command delay in whole samples at the sample period.
    pub fn delay_samples(&self) -> Result<usize, ConfigError> {
        let seconds = match self.command_delay {
            CommandDelay::Seconds(s) => s,
            CommandDelay::Auto => {
                return err(
                    "command_delay",
                    "\"auto\" is measured by the adapter on its link before arming; here give \
                     the delay in seconds",
                )
            }
        };
        limits::COMMAND_DELAY.check("command_delay", seconds)?;
        let d = delay_samples(seconds, self.sample_period);
        if d > MAX_DELAY_SAMPLES {
            return err(
                "command_delay",
                format!(
                    "{seconds:?} s is {d} samples at sample_period = {:?} s; at most \
                     {MAX_DELAY_SAMPLES} can be compensated (lengthen sample_period)",
                    self.sample_period
                ),
            );
        }
        Ok(d)
    }

    fn check_estimator(&self) -> Result<(), ConfigError> {
        let e = &self.estimator;
        limits::LAMBDA.check("estimator.lambda", e.lambda)?;
        limits::COVARIANCE.check("estimator.p0", e.p0)?;
        limits::COVARIANCE.check("estimator.p_max", e.p_max)?;
        if e.p0 > e.p_max {
            return err(
                "estimator.p0",
                format!("{:?} must not exceed p_max = {:?}", e.p0, e.p_max),
            );
        }
        limits::FORGETTING.check("estimator.forgetting", e.forgetting)?;
        limits::ALPHA.check("estimator.alpha_min", e.alpha_min)?;
        limits::ALPHA.check("estimator.alpha_max", e.alpha_max)?;
        if e.alpha_max <= e.alpha_min {
            return err(
                "estimator.alpha_max",
                format!(
                    "{:?} must exceed alpha_min = {:?}",
                    e.alpha_max, e.alpha_min
                ),
            );
        }
        limits::ALPHA.check("estimator.alpha_hat0", e.alpha_hat0)?;
        if !(e.alpha_min..=e.alpha_max).contains(&e.alpha_hat0) {
            return err(
                "estimator.alpha_hat0",
                format!(
                    "{:?} is outside Ω = [{:?}, {:?}]",
                    e.alpha_hat0, e.alpha_min, e.alpha_max
                ),
            );
        }
        Ok(())
    }

    fn check_subsets(&self) -> Result<(), ConfigError> {
        let s = &self.subsets;
        if s.is_empty() {
            return err("subsets", "at least one subset is needed");
        }
        if s.len() > MAX_CANDIDATES {
            return err(
                "subsets",
                format!("{} subsets; at most {MAX_CANDIDATES}", s.len()),
            );
        }
        for (j, [lo, hi]) in s.iter().enumerate() {
            let field = format!("subsets[{j}]");
            limits::ALPHA.check(&field, *lo)?;
            limits::ALPHA.check(&field, *hi)?;
            if hi <= lo {
                return err(field, format!("[{lo:?}, {hi:?}] is empty"));
            }
            if j > 0 {
                let [plo, phi] = s[j - 1];
                if *lo <= plo {
                    return err(field, "subsets must be ordered by their lower bound");
                }
                if *lo >= phi {
                    return err(
                        field,
                        format!("[{lo:?}, {hi:?}] does not overlap the previous subset [{plo:?}, {phi:?}]"),
                    );
                }
            }
        }
        let e = &self.estimator;
        let (first, last) = (s[0][0], s[s.len() - 1][1]);
        if first > e.alpha_min || last < e.alpha_max {
            return err(
                "subsets",
                format!(
                    "their union [{first:?}, {last:?}] does not cover Ω = [{:?}, {:?}]",
                    e.alpha_min, e.alpha_max
                ),
            );
        }
        Ok(())
    }

    fn check_outer_and_pwm(&self) -> Result<(), ConfigError> {
        limits::OUTER_GAIN.check("outer.kp", self.outer.kp)?;
        limits::OUTER_GAIN.check("outer.kd", self.outer.kd)?;
        limits::ANGLE_LIMIT.check("outer.angle_limit", self.outer.angle_limit)?;
        limits::PWM.check("pwm_min", self.pwm_min)?;
        limits::PWM.check("pwm_max", self.pwm_max)?;
        if self.pwm_max <= self.pwm_min {
            return err(
                "pwm_max",
                format!(
                    "{:?} must exceed pwm_min = {:?}",
                    self.pwm_max, self.pwm_min
                ),
            );
        }
        let hover = self.vehicle.hover_pwm();
        if !(self.pwm_min..=self.pwm_max).contains(&hover) {
            return err(
                "pwm_max",
                format!(
                    "hover needs PWM {hover:.4}, outside [{:?}, {:?}]",
                    self.pwm_min, self.pwm_max
                ),
            );
        }
        Ok(())
    }

    /// Refuses a sample period at which any loop of the sampled-data controller is unstable or
    /// barely stable (`control::sampled_stability`), naming the loop and the design.
    fn check_sampled_stability(&self, design: &Design) -> Result<(), ConfigError> {
        let v = &self.vehicle;
        let ts = self.sample_period;
        let d = design.delay_samples;
        let delay = if d == 0 {
            String::new()
        } else {
            format!(
                ", command delay {d} samples = {:.1} ms",
                1e3 * d as f64 * ts
            )
        };
        let check = |name: String, sigma: f64, k: &DelayedGain| {
            check_delayed_loop(sigma, v.w, k, ts, d).or_else(|e| {
                err(
                    "sample_period",
                    format!(
                        "{name} loop (design = {}{delay}) {}",
                        self.design.name(),
                        e.describe(ts)
                    ) + self.remedy(),
                )
            })?;
            // Real delay jitters: a design must also stand one sample more, or any less.
            match first_delay_error(sigma, v.w, k, ts, d) {
                Some((actual, e)) if d > 0 => err(
                    "command_delay",
                    format!(
                        "{name} loop (design = {}{delay}) stands only its own delay: with the \
                         commands arriving after {actual} samples it {}",
                        self.design.name(),
                        e.describe(ts)
                    ) + self.remedy(),
                ),
                _ => Ok(()),
            }
        };
        for (name, sigma, k) in design.loops() {
            check(name.to_string(), sigma, k)?;
        }
        Ok(())
    }

    fn remedy(&self) -> &'static str {
        match self.design {
            GainDesign::Paper => {
                "; design = \"discrete\" synthesises the loops for this \
                                  sample period and delay, or shorten sample_period"
            }
            GainDesign::Discrete => "; change the weights or the sample period",
        }
    }
}
