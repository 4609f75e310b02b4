//! The designed controller ([`Design`]) and the loop gains a configuration designs into it.

use super::{
    err, CandidateDesign, ConfigError, ControllerConfig, GainDesign, LoopWeights, TABLE_I,
};
use crate::control::axis_model::{design_axis_gain, Gain};
use crate::control::delay::{predictor_gain, DelayedGain};
use crate::control::estimator::EstimatorParams;
use crate::control::mixing::CandidateSet;
use crate::control::sampled_design::{
    design_axis_delayed, design_axis_sampled_gain, stable_with_delay,
};
use crate::limits;
use serde::{Deserialize, Serialize};
use std::fmt;

/// The validated, designed controller: everything derived from a configuration once.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Design {
    pub config: ControllerConfig,
    pub candidates: CandidateSet,
    /// The undelayed gains of the fixed loops (the candidates' are in `candidates`).
    pub altitude_gain: Gain,
    pub yaw_gain: Gain,
    /// Samples of command delay the loops compensate, and the fixed loops' gains on the
    /// augmented state (the undelayed ones when it is 0).
    pub delay_samples: usize,
    pub altitude_delayed: DelayedGain,
    pub yaw_delayed: DelayedGain,
    pub pitch_estimator: EstimatorParams,
    pub roll_estimator: EstimatorParams,
}

/// How far past its own delay a design's margin is looked for, in samples: the adapter
/// (flying the linked core) and the controller FMU (its `delay_margin`) scan alike, so both
/// report the same margin for the same design.
pub const DELAY_MARGIN_SCAN: usize = 8;

impl Design {
    /// The longest actual command delay, in samples, at which every loop is still stable, for
    /// every delay from none up to it (scanned to `delay_samples + scan` at most). Hosts
    /// that measure their delay refuse or fail safe beyond it. A design for d > 0 stands at
    /// least d + 1 (with the damping margin, `sampled_design::design_axis_delayed`).
    pub fn delay_margin_samples(&self, scan: usize) -> usize {
        let c = &self.config;
        let (w, ts, d) = (c.vehicle.w, c.sample_period, self.delay_samples);
        let stable = |actual| {
            self.loops()
                .all(|(_, sigma, k)| stable_with_delay(sigma, w, k, ts, d, actual))
        };
        (1..=d + scan)
            .take_while(|&actual| stable(actual))
            .last()
            .unwrap_or(0)
    }

    /// Every loop the controller flies, as it is checked: the fixed loops, and each candidate
    /// on the axis at its subset's centre; with its axis gain σ and its gain on the state
    /// augmented with the commands in flight.
    pub fn loops(&self) -> impl Iterator<Item = (LoopName, f64, &DelayedGain)> {
        let v = &self.config.vehicle;
        let fixed = [
            (
                LoopName::Altitude,
                v.sigma_altitude(),
                &self.altitude_delayed,
            ),
            (LoopName::Yaw, v.sigma_yaw(), &self.yaw_delayed),
        ];
        let candidates = (0..self.candidates.len()).map(move |j| {
            let sigma = v.sigma_per_alpha() * self.candidates.centre(j);
            (
                LoopName::Candidate(j + 1),
                sigma,
                self.candidates.delayed(j),
            )
        });
        fixed.into_iter().chain(candidates)
    }
}

/// A loop of [`Design::loops`], as refusals name it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LoopName {
    Altitude,
    Yaw,
    /// 1-based.
    Candidate(usize),
}

impl fmt::Display for LoopName {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            LoopName::Altitude => f.write_str("altitude"),
            LoopName::Yaw => f.write_str("yaw"),
            LoopName::Candidate(j) => write!(f, "pitch/roll candidate {j}"),
        }
    }
}

impl ControllerConfig {
    pub(super) fn candidate_gains_checked(&self) -> Result<Vec<Gain>, ConfigError> {
        match (self.design, self.candidate_design) {
            (GainDesign::Paper, CandidateDesign::Table) => {
                if self.candidate_gains.len() != self.subsets.len() {
                    return err(
                        "candidate_gains",
                        format!(
                            "{} gains for {} subsets",
                            self.candidate_gains.len(),
                            self.subsets.len()
                        ),
                    );
                }
                for (j, k) in self.candidate_gains.iter().enumerate() {
                    for (i, v) in k.iter().enumerate() {
                        limits::GAIN.check(&format!("candidate_gains[{j}][{i}]"), *v)?;
                    }
                }
                Ok(self.candidate_gains.clone())
            }
            (GainDesign::Discrete, CandidateDesign::Table) if self.candidate_gains != TABLE_I => {
                // Given gains carry no weights to redesign them with; ignoring them silently
                // would fly something else than the user wrote.
                err(
                    "candidate_gains",
                    "design = \"discrete\" synthesises every candidate from candidate_q and \
                     candidate_r (whose defaults reproduce Table I); gains other than Table I \
                     cannot be redesigned: use design = \"paper\" to fly them, or \
                     candidate_design = \"lqr\" with your weights",
                )
            }
            (_, CandidateDesign::Lqr) | (GainDesign::Discrete, CandidateDesign::Table) => {
                let weights = LoopWeights {
                    q: self.candidate_q,
                    r: self.candidate_r,
                };
                self.subsets
                    .iter()
                    .enumerate()
                    .map(|(j, [lo, hi])| {
                        let centre = 0.5 * (lo + hi);
                        let sigma = self.vehicle.sigma_per_alpha() * centre;
                        self.design_weights(
                            &format!("candidate {}", j + 1),
                            sigma,
                            &weights,
                            "candidate_q",
                            "candidate_r",
                        )
                    })
                    .collect()
            }
        }
    }

    /// One fixed loop's gain, by the configured design.
    pub(super) fn fixed_loop_gain(
        &self,
        name: &str,
        sigma: f64,
        weights: &LoopWeights,
    ) -> Result<Gain, ConfigError> {
        self.design_weights(
            name,
            sigma,
            weights,
            &format!("{name}.q"),
            &format!("{name}.r"),
        )
    }

    /// LQR gain for diagonal `weights` on the axis with gain σ: continuous (`design = paper`)
    /// or discrete at the sample period (`design = discrete`).
    fn design_weights(
        &self,
        name: &str,
        sigma: f64,
        weights: &LoopWeights,
        q_field: &str,
        r_field: &str,
    ) -> Result<Gain, ConfigError> {
        for (i, q) in weights.q.iter().enumerate() {
            limits::LQR_Q.check(&format!("{q_field}[{i}]"), *q)?;
        }
        limits::LQR_R.check(r_field, weights.r)?;
        let w = self.vehicle.w;
        let gain = match self.design {
            GainDesign::Paper => design_axis_gain(sigma, w, &weights.q, weights.r),
            GainDesign::Discrete => {
                design_axis_sampled_gain(sigma, w, &weights.q, weights.r, self.sample_period)
            }
        }
        .or_else(|e| err(q_field, format!("{name} loop: {e}")))?;
        // A designed gain outside the envelope would make the step's products overflow.
        if let Some(k) = gain.iter().find(|k| !limits::GAIN.contains(**k)) {
            return err(
                q_field,
                format!(
                    "{name} loop: the design gives gain {k:?}, outside {}; change the weights",
                    limits::GAIN
                ),
            );
        }
        Ok(gain)
    }

    /// One loop's gain on the state augmented with `d` commands in flight: `design =
    /// "discrete"` designs it for the delay (softened where the loop would not stand a wrong
    /// delay, `sampled_design::design_axis_delayed`); `"paper"` keeps the given gain
    /// `undelayed` and applies it to the predicted state.
    pub(super) fn delayed_gain(
        &self,
        name: &str,
        sigma: f64,
        weights: &LoopWeights,
        (q_field, r_field): (&str, &str),
        undelayed: &Gain,
        d: usize,
    ) -> Result<DelayedGain, ConfigError> {
        let (w, ts) = (self.vehicle.w, self.sample_period);
        if d == 0 {
            return Ok(DelayedGain::undelayed(undelayed));
        }
        let gain = match self.design {
            GainDesign::Paper => predictor_gain(sigma, w, undelayed, ts, d),
            GainDesign::Discrete => design_axis_delayed(sigma, w, &weights.q, weights.r, ts, d)
                .or_else(|e| {
                    err(
                        r_field,
                        format!("{name} loop with a command delay of {d} samples: {e}"),
                    )
                })?,
        };
        let all = gain.state.iter().chain(&gain.in_flight[..d]);
        if let Some(k) = all.copied().find(|k| !limits::GAIN.contains(*k)) {
            return err(
                q_field,
                format!(
                    "{name} loop with a command delay of {d} samples: the design gives gain \
                     {k:?}, outside {}; change the weights",
                    limits::GAIN
                ),
            );
        }
        Ok(gain)
    }
}
