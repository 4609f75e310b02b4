//! The envelope the core works in: closed ranges for every parameter and every signal.
//!
//! Configuration validation refuses a parameter outside its range (naming the field and the
//! range); `Controller::step` conditions every measurement and reference into its range before
//! use. Together they make every product in a sample bounded, so outputs and states stay finite
//! for any input. The ranges are physical and generous: a quadrotor's position is not 1e308 m.
//! The model descriptions declare the same ranges as min/max: each FMU's interface.rs names the
//! constant in `in(...)`, and crates/fmu-conformance/tests/fmu_limits.rs checks that the packaged
//! FMUs enforce them.

use crate::error::ConfigError;

/// A closed interval [min, max].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Range {
    pub min: f64,
    pub max: f64,
}

impl Range {
    pub const fn new(min: f64, max: f64) -> Self {
        Range { min, max }
    }

    /// NaN is in no range.
    #[inline]
    pub fn contains(&self, v: f64) -> bool {
        v >= self.min && v <= self.max
    }

    /// The nearest value in the range; NaN becomes `nan_to` (callers pick a safe value).
    #[inline]
    pub fn condition(&self, v: f64, nan_to: f64) -> f64 {
        // max/min are branch-free (and return the other operand for NaN); the select keeps
        // NaN out.
        let clamped = v.max(self.min).min(self.max);
        if v.is_nan() {
            nan_to
        } else {
            clamped
        }
    }

    /// `field` must lie in the range.
    pub fn check(&self, field: &str, v: f64) -> Result<(), ConfigError> {
        if self.contains(v) {
            Ok(())
        } else {
            Err(ConfigError {
                field: field.into(),
                message: format!("{v:?} is outside the allowed range {self}"),
            })
        }
    }
}

impl std::fmt::Display for Range {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "[{:?}, {:?}]", self.min, self.max)
    }
}

// --- Signals (measurements and references), conditioned in every controller sample. ---

/// Position and position references, m.
pub const POSITION: Range = Range::new(-1e4, 1e4);
/// Velocity and velocity feed-forward, m/s.
pub const VELOCITY: Range = Range::new(-1e3, 1e3);
/// Acceleration feed-forward, m/s².
pub const ACCELERATION: Range = Range::new(-1e3, 1e3);
/// Euler angles and the yaw reference, rad (yaw is not wrapped by the plant: many turns).
pub const ANGLE: Range = Range::new(-1e3, 1e3);
/// Body rates, rad/s.
pub const RATE: Range = Range::new(-1e3, 1e3);

// --- Controller parameters. ---

/// Sample period Ts, s: 100 kHz to 10 Hz. The lower end bounds the samples per second of
/// simulated time; a longer period is refused anyway by the sampled-stability check.
pub const SAMPLE_PERIOD: Range = Range::new(1e-5, 0.1);
/// Command delay, s: from the state a command answers to the command acting on the plant
/// (a second at most; at a given rate also at most `control::delay::MAX_DELAY_SAMPLES`).
pub const COMMAND_DELAY: Range = Range::new(0.0, 1.0);
/// Inertias Jx, Jy, Jz, kg m² (a 20 g micro quadrotor has ~1e-5).
pub const INERTIA: Range = Range::new(1e-6, 1e2);
/// Actuator gain K, N per unit PWM.
pub const THRUST_GAIN: Range = Range::new(1e-3, 1e5);
/// Thrust-to-moment gain Kψ, N m per N.
pub const YAW_GAIN: Range = Range::new(1e-4, 1e2);
/// Actuator bandwidth w, rad/s.
pub const BANDWIDTH: Range = Range::new(1e-2, 1e4);
/// Arm length l, m.
pub const ARM_LENGTH: Range = Range::new(1e-3, 1e1);
/// Mass m, kg.
pub const MASS: Range = Range::new(1e-3, 1e4);
/// Gravity g, m/s².
pub const GRAVITY: Range = Range::new(0.1, 100.0);
/// α = 1/J and everything on its axis (subsets, Ω, α̂(0)), 1/(kg m²): J ≥ 1e-6 kg m².
pub const ALPHA: Range = Range::new(0.0, 1e6);
/// Every entry of every loop gain (given or designed).
pub const GAIN: Range = Range::new(-1e6, 1e6);
/// LQR state weights q.
pub const LQR_Q: Range = Range::new(0.0, 1e12);
/// LQR input weight r.
pub const LQR_R: Range = Range::new(1e-6, 1e12);
/// Estimator filter pole λ, 1/s.
pub const LAMBDA: Range = Range::new(1e-3, 1e4);
/// Initial covariance p(0) and its bound p_max.
pub const COVARIANCE: Range = Range::new(1e-6, 1e15);
/// Forgetting factor β, 1/s: p grows by at most (1 + β Ts) per sample, and stops at p_max.
pub const FORGETTING: Range = Range::new(0.0, 100.0);
/// Outer-loop gains kp (1/s²) and kd (1/s).
pub const OUTER_GAIN: Range = Range::new(0.0, 1e3);
/// Limit on |θd|, |φd|, rad: below π/2, where the small-angle inversion has no meaning.
pub const ANGLE_LIMIT: Range = Range::new(1e-3, 1.5);
/// PWM limits (and the plant's PWM inputs).
pub const PWM: Range = Range::new(-1e3, 1e3);
/// Built-in square: leg start times and leg duration, s.
pub const TRAJECTORY_TIME: Range = Range::new(0.0, 1e6);
/// Built-in square: duration of one leg, s.
pub const LEG_DURATION: Range = Range::new(1e-2, 1e6);
/// Integrator states ∫e: a backstop beyond anti-windup (e ≤ 2e4 per axis, so 1e6 is ~50 s of
/// the largest possible error at Ts = 0.1 s).
pub const INTEGRAL: Range = Range::new(-1e6, 1e6);

// --- Plant parameters. ---

/// Drag coefficients, 1/s.
pub const DRAG: Range = Range::new(0.0, 1e3);
/// Longest RK4 sub-step, s.
pub const MAX_SUBSTEP: Range = Range::new(1e-9, 1.0);
/// Measurement noise standard deviations: position (m), velocity (m/s), angle (rad), rate
/// (rad/s). A draw stays within ±~40 σ, so noisy outputs stay finite and near the envelope.
pub const NOISE_POSITION_STD: Range = Range::new(0.0, 10.0);
pub const NOISE_VELOCITY_STD: Range = Range::new(0.0, 10.0);
pub const NOISE_ANGLE_STD: Range = Range::new(0.0, 1.0);
pub const NOISE_RATE_STD: Range = Range::new(0.0, 10.0);
/// Initial rotor thrusts, N.
pub const THRUST: Range = Range::new(-1e6, 1e6);

// --- Wind parameters. ---

/// Steady wind components and gust amplitudes, m/s (a hurricane is ~70 m/s).
pub const WIND_SPEED: Range = Range::new(-100.0, 100.0);
/// Wind speed at 6 m that sets the Dryden intensities, m/s.
pub const W20: Range = Range::new(0.0, 100.0);
/// Duration of a 1−cos gust, s.
pub const GUST_DURATION: Range = Range::new(1e-3, 1e6);

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn condition_clamps_and_maps_nan() {
        let r = Range::new(-1.0, 2.0);
        assert_eq!(r.condition(5.0, 0.5), 2.0);
        assert_eq!(r.condition(-1e308, 0.5), -1.0);
        assert_eq!(r.condition(f64::NAN, 0.5), 0.5);
        assert_eq!(r.condition(f64::INFINITY, 0.5), 2.0);
        assert_eq!(r.condition(1.5, 0.5), 1.5);
        assert!(!r.contains(f64::NAN));
        assert!(r
            .check("f", 3.0)
            .unwrap_err()
            .message
            .contains("[-1.0, 2.0]"));
    }
}
