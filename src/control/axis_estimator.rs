//! The estimator of one axis, as the configuration chooses it: the paper's least squares or
//! the instrumental-variable estimator that sensor noise does not bias.

use super::estimator::{EstimatorParams, LeastSquaresEstimator};
use super::instrumental::InstrumentalEstimator;
use crate::config::EstimatorMethod;

/// Which inputs the controller owes its estimators after each command.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum EstimatorInputs {
    /// Held-input least squares: nothing (it reads v̂ at the next update).
    None,
    /// Exact-sampling least squares: ∫v dt of the actuator model over the coming sample.
    ActuatorIntegral,
    /// Instrumental variables: the acting axis command and the shadow's ∫v dt.
    CommandAndShadow,
}
use serde::{Deserialize, Serialize};

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum AxisEstimator {
    LeastSquares(LeastSquaresEstimator),
    Instrumental(InstrumentalEstimator),
}

impl AxisEstimator {
    /// `actuator_bandwidth`: the rotors' w (the instrumental estimator models the actuator).
    pub fn new(params: EstimatorParams, ts: f64, actuator_bandwidth: f64) -> Self {
        match params.method {
            EstimatorMethod::LeastSquares => {
                AxisEstimator::LeastSquares(LeastSquaresEstimator::new(params, ts))
            }
            EstimatorMethod::InstrumentalVariable => AxisEstimator::Instrumental(
                InstrumentalEstimator::new(params, ts, actuator_bandwidth),
            ),
        }
    }

    /// One sample: the measured rate, (held-input least squares) the modelled actuator state
    /// of the axis, and (instrumental) whether the measurement is fresh. Returns the new α̂.
    #[inline]
    pub fn update(&mut self, eta_dot: f64, v: f64, fresh: bool) -> f64 {
        match self {
            AxisEstimator::LeastSquares(e) => e.update(eta_dot, v),
            AxisEstimator::Instrumental(e) => e.update(eta_dot, fresh),
        }
    }

    pub fn inputs(&self) -> EstimatorInputs {
        match self {
            AxisEstimator::LeastSquares(e) if e.params().exact_sampling => {
                EstimatorInputs::ActuatorIntegral
            }
            AxisEstimator::LeastSquares(_) => EstimatorInputs::None,
            AxisEstimator::Instrumental(_) => EstimatorInputs::CommandAndShadow,
        }
    }

    /// Exact-sampling least squares: ∫v dt over the coming sample.
    #[inline]
    pub fn advance(&mut self, v_integral: f64) {
        if let AxisEstimator::LeastSquares(e) = self {
            e.advance(v_integral);
        }
    }

    /// Instrumental: the axis command acting from now and the shadow's ∫v dt over the sample.
    #[inline]
    pub fn issue(&mut self, axis_command: f64, shadow_integral: f64) {
        if let AxisEstimator::Instrumental(e) = self {
            e.issue(axis_command, shadow_integral);
        }
    }

    pub fn alpha_hat(&self) -> f64 {
        match self {
            AxisEstimator::LeastSquares(e) => e.alpha_hat(),
            AxisEstimator::Instrumental(e) => e.alpha_hat(),
        }
    }

    /// The covariance p (for the instrumental estimator, the inverse of its information).
    pub fn covariance(&self) -> f64 {
        match self {
            AxisEstimator::LeastSquares(e) => e.covariance(),
            AxisEstimator::Instrumental(e) => e.covariance(),
        }
    }

    pub fn covariance_at_bound(&self) -> bool {
        match self {
            AxisEstimator::LeastSquares(e) => e.covariance_at_bound(),
            AxisEstimator::Instrumental(e) => e.covariance_at_bound(),
        }
    }

    pub fn regressor(&self) -> f64 {
        match self {
            AxisEstimator::LeastSquares(e) => e.regressor(),
            AxisEstimator::Instrumental(e) => e.regressor(),
        }
    }

    pub fn params(&self) -> &EstimatorParams {
        match self {
            AxisEstimator::LeastSquares(e) => e.params(),
            AxisEstimator::Instrumental(e) => e.params(),
        }
    }

    /// The estimator's invariants (see each estimator's `check`); `instrument_bound` is the
    /// largest ∫v dt the reference shadow gives in a sample.
    pub fn check(
        &self,
        params: &EstimatorParams,
        ts: f64,
        rate_bound: f64,
        v_bound: f64,
        instrument_bound: f64,
    ) -> Result<(), &'static str> {
        match self {
            AxisEstimator::LeastSquares(e) => e.check(params, ts, rate_bound, v_bound),
            AxisEstimator::Instrumental(e) => {
                e.check(params, ts, rate_bound, v_bound, instrument_bound)
            }
        }
    }
}
