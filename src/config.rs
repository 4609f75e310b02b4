//! The controller configuration: every tunable of the paper in one serde struct, with the
//! paper's values as defaults, and its validation into a ready-to-run [`Design`].

use crate::control::axis_model::{design_axis_gain, Gain};
use crate::control::delay::{delay_samples, predictor_gain, DelayedGain, MAX_DELAY_SAMPLES};
use crate::control::estimator::EstimatorParams;
use crate::control::mixing::{CandidateSet, MAX_CANDIDATES};
use crate::control::sampled_design::{
    design_axis_delayed, design_axis_sampled_gain, first_delay_error, stable_with_delay,
};
use crate::control::sampled_stability::check_delayed_loop;
use crate::limits;
use crate::params::VehicleParams;
use crate::reference::SquareTrajectory;
use serde::{Deserialize, Serialize};
use std::fmt;

pub use crate::control::estimator::EstimatorMethod;
pub use crate::error::ConfigError;

/// Table I of the paper, reordered into the state order [∫e, e, ė, v] (the printed columns are
/// [e, ė, v, ∫e]: see the book, "The paper's equations as implemented").
pub const TABLE_I: [Gain; 7] = [
    [0.0183, 0.0644, 0.0221, 0.7547],
    [0.0183, 0.0636, 0.0194, 0.8188],
    [0.0183, 0.0626, 0.0162, 0.9235],
    [0.0183, 0.0620, 0.0141, 1.0200],
    [0.0183, 0.0616, 0.0127, 1.1000],
    [0.0183, 0.0613, 0.0117, 1.1700],
    [0.0183, 0.0611, 0.0110, 1.2400],
];

/// Table I exactly as printed, columns [k1, k2, k3, k4]; kept to document the ordering trap.
pub const TABLE_I_AS_PRINTED: [Gain; 7] = [
    [0.0644, 0.0221, 0.7547, 0.0183],
    [0.0636, 0.0194, 0.8188, 0.0183],
    [0.0626, 0.0162, 0.9235, 0.0183],
    [0.0620, 0.0141, 1.0200, 0.0183],
    [0.0616, 0.0127, 1.1000, 0.0183],
    [0.0613, 0.0117, 1.1700, 0.0183],
    [0.0611, 0.0110, 1.2400, 0.0183],
];

/// Subsets Ω_j of α = 1/J (section IV).
pub const PAPER_SUBSETS: [[f64; 2]; 7] = [
    [0.0, 10.0],
    [7.0, 17.0],
    [14.0, 24.0],
    [21.0, 31.0],
    [28.0, 38.0],
    [35.0, 45.0],
    [42.0, 50.0],
];

/// Where the pitch/roll candidate gains come from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum CandidateDesign {
    /// Use `candidate_gains` as given (default: Table I in state order).
    Table,
    /// Synthesise each candidate by LQR at the centre a_j of its subset with
    /// `candidate_q`, `candidate_r`.
    Lqr,
}

/// How the loop gains are designed for the sample period.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum GainDesign {
    /// The paper's continuous-time gains (Table I, continuous LQR), run sampled at Ts.
    /// Refused at a Ts where a sampled loop is unstable or barely stable (the yaw loop
    /// needs Ts ≤ ~1 ms: the book, "The paper's equations as implemented").
    #[default]
    Paper,
    /// Every fixed loop and candidate synthesised by discrete LQR (DARE) on its axis model
    /// sampled at Ts, with the same Q and R (the exact ZOH integral of the continuous cost).
    /// Candidates always come from `candidate_q`, `candidate_r` at the subset centres: their
    /// defaults are the weights that reproduce Table I, which prints no weights of its own.
    Discrete,
}

/// Diagonal LQR weights for one fixed loop.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LoopWeights {
    pub q: [f64; 4],
    pub r: f64,
}

/// Estimator settings (eqs. 22–23).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct EstimatorConfig {
    /// The estimator (the FMU's Integer `estimator`: 0 least squares, 1 instrumental variable).
    pub method: EstimatorMethod,
    /// Pole λ of the stable filter 1/(s+λ).
    pub lambda: f64,
    /// Initial covariance p(0); must be large because μ is of order 1e-4.
    pub p0: f64,
    /// Initial estimate α̂(0).
    pub alpha_hat0: f64,
    /// Forgetting factor β of eq. 23.
    pub forgetting: f64,
    /// Bound on the covariance p, as least-squares implementations with forgetting keep it:
    /// without excitation p grows by (1 + β Ts) per sample and would reach infinity.
    pub p_max: f64,
    /// Projection set Ω = [alpha_min, alpha_max].
    pub alpha_min: f64,
    pub alpha_max: f64,
}

impl Default for EstimatorConfig {
    fn default() -> Self {
        EstimatorConfig {
            method: EstimatorMethod::LeastSquares,
            lambda: 15.0,
            p0: 1e9,
            alpha_hat0: 25.0,
            forgetting: 0.0,
            p_max: 1e12,
            alpha_min: 0.0,
            alpha_max: 50.0,
        }
    }
}

/// Outer position loop; the paper leaves it open, these defaults are in the book's "The paper's
/// equations as implemented".
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct OuterLoopConfig {
    pub kp: f64,
    pub kd: f64,
    /// Limit on |θd| and |φd| in rad.
    pub angle_limit: f64,
}

impl Default for OuterLoopConfig {
    fn default() -> Self {
        OuterLoopConfig {
            kp: 1.44,
            kd: 2.04,
            angle_limit: 0.2,
        }
    }
}

/// Where the controller takes its position/yaw references from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ReferenceSource {
    /// The reference inputs given with each step.
    Inputs,
    /// The built-in square of the paper's experiment, from the controller's own clock.
    PaperSquare,
}

/// Time from the state a command answers to the command acting on the plant: the link, the
/// flight stack's output path and the ESCs. The design compensates it in whole samples,
/// rounded up (`control::delay`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum CommandDelay {
    /// A known delay, s (`command_delay = 0.012`).
    Seconds(f64),
    /// `command_delay = "auto"`: the adapter measures the link before arming and designs for
    /// what it finds. The core alone cannot measure, so it refuses this.
    Auto,
}

impl Default for CommandDelay {
    fn default() -> Self {
        CommandDelay::Seconds(0.0)
    }
}

/// The form of [`CommandDelay`] in formats that are not self-describing (an FMU's saved state):
/// a plain enum.
#[derive(Serialize, Deserialize)]
enum CompactDelay {
    Seconds(f64),
    Auto,
}

impl Serialize for CommandDelay {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match (s.is_human_readable(), self) {
            (true, CommandDelay::Seconds(v)) => s.serialize_f64(*v),
            (true, CommandDelay::Auto) => s.serialize_str("auto"),
            (false, CommandDelay::Seconds(v)) => CompactDelay::Seconds(*v).serialize(s),
            (false, CommandDelay::Auto) => CompactDelay::Auto.serialize(s),
        }
    }
}

impl<'de> Deserialize<'de> for CommandDelay {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct Visitor;
        impl serde::de::Visitor<'_> for Visitor {
            type Value = CommandDelay;
            fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str("a delay in seconds or \"auto\"")
            }
            fn visit_f64<E: serde::de::Error>(self, v: f64) -> Result<CommandDelay, E> {
                Ok(CommandDelay::Seconds(v))
            }
            fn visit_i64<E: serde::de::Error>(self, v: i64) -> Result<CommandDelay, E> {
                Ok(CommandDelay::Seconds(v as f64))
            }
            fn visit_u64<E: serde::de::Error>(self, v: u64) -> Result<CommandDelay, E> {
                Ok(CommandDelay::Seconds(v as f64))
            }
            fn visit_str<E: serde::de::Error>(self, v: &str) -> Result<CommandDelay, E> {
                if v == "auto" {
                    Ok(CommandDelay::Auto)
                } else {
                    Err(E::custom(format!(
                        "'{v}' is not a delay: give seconds or \"auto\""
                    )))
                }
            }
        }
        if !d.is_human_readable() {
            return Ok(match CompactDelay::deserialize(d)? {
                CompactDelay::Seconds(v) => CommandDelay::Seconds(v),
                CompactDelay::Auto => CommandDelay::Auto,
            });
        }
        d.deserialize_any(Visitor)
    }
}

/// Everything the controller needs; defaults are the paper's values.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ControllerConfig {
    /// Control sample period Ts in s (0.5 ms; with `design = paper` the yaw loop needs
    /// Ts ≤ 0.976 ms, see README "Rate-aware design").
    pub sample_period: f64,
    /// How the loop gains are designed for `sample_period`.
    pub design: GainDesign,
    /// The command delay every loop is designed for (0: none, the paper's assumption).
    pub command_delay: CommandDelay,
    /// Nominal vehicle parameters the controller is designed with.
    pub vehicle: VehicleParams,
    /// Subsets Ω_j = [min, max] of α = 1/J, one per candidate, ordered and overlapping.
    pub subsets: Vec<[f64; 2]>,
    pub candidate_design: CandidateDesign,
    /// Candidate gains in state order [∫e, e, ė, v] (used when `candidate_design = table`).
    pub candidate_gains: Vec<Gain>,
    /// Weights for `candidate_design = lqr`.
    pub candidate_q: [f64; 4],
    pub candidate_r: f64,
    pub estimator: EstimatorConfig,
    pub altitude: LoopWeights,
    pub yaw: LoopWeights,
    pub outer: OuterLoopConfig,
    pub pwm_min: f64,
    pub pwm_max: f64,
    /// false: fixed mode, candidate `fixed_candidate` only, no adaptation.
    pub adaptive: bool,
    /// 1-based index of the candidate used in fixed mode.
    pub fixed_candidate: usize,
    pub reference: ReferenceSource,
    pub square: SquareTrajectory,
}

impl Default for ControllerConfig {
    fn default() -> Self {
        ControllerConfig {
            sample_period: 5e-4,
            design: GainDesign::Paper,
            command_delay: CommandDelay::default(),
            vehicle: VehicleParams::default(),
            subsets: PAPER_SUBSETS.to_vec(),
            candidate_design: CandidateDesign::Table,
            candidate_gains: TABLE_I.to_vec(),
            candidate_q: [1.0, 10.0, 0.0, 2200.0],
            candidate_r: 3000.0,
            estimator: EstimatorConfig::default(),
            altitude: LoopWeights {
                q: [180.0, 0.0, 25000.0, 40.0],
                r: 12000.0,
            },
            yaw: LoopWeights {
                q: [400.0, 0.0, 15000.0, 40.0],
                r: 2000.0,
            },
            outer: OuterLoopConfig::default(),
            pwm_min: 0.0,
            pwm_max: 1.0,
            adaptive: true,
            fixed_candidate: 5,
            reference: ReferenceSource::Inputs,
            square: SquareTrajectory::default(),
        }
    }
}

fn err<T>(field: impl Into<String>, message: impl Into<String>) -> Result<T, ConfigError> {
    Err(ConfigError {
        field: field.into(),
        message: message.into(),
    })
}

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

    fn candidate_gains_checked(&self) -> Result<Vec<Gain>, ConfigError> {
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

    /// One fixed loop's gain, by the configured design.
    fn fixed_loop_gain(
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
}

impl ControllerConfig {
    /// One loop's gain on the state augmented with `d` commands in flight: `design =
    /// "discrete"` designs it for the delay (softened where the loop would not stand a wrong
    /// delay, `sampled_design::design_axis_delayed`); `"paper"` keeps the given gain
    /// `undelayed` and applies it to the predicted state.
    fn delayed_gain(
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

impl GainDesign {
    /// The name a configuration file uses.
    pub fn name(self) -> &'static str {
        match self {
            GainDesign::Paper => "\"paper\"",
            GainDesign::Discrete => "\"discrete\"",
        }
    }
}
