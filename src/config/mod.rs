//! The controller configuration: every tunable of the paper in one serde struct, with the
//! paper's values as defaults, and its validation into a ready-to-run [`Design`].
//!
//! One job per file: [`ControllerConfig`] and its parts with their defaults here, Table I in
//! `table_i`, [`CommandDelay`] and its serde in `command_delay`, the validation in `validate`
//! and the designed loops ([`Design`]) in `design`.

mod command_delay;
mod design;
mod table_i;
mod validate;

use crate::control::axis_model::Gain;
use crate::params::VehicleParams;
use crate::reference::SquareTrajectory;
use serde::{Deserialize, Serialize};

pub use self::command_delay::CommandDelay;
pub use self::design::{Design, LoopName, DELAY_MARGIN_SCAN};
pub use self::table_i::{PAPER_SUBSETS, TABLE_I, TABLE_I_AS_PRINTED};
pub use crate::control::estimator::EstimatorMethod;
pub use crate::error::ConfigError;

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

impl GainDesign {
    /// The name a configuration file uses.
    pub fn name(self) -> &'static str {
        match self {
            GainDesign::Paper => "\"paper\"",
            GainDesign::Discrete => "\"discrete\"",
        }
    }
}
