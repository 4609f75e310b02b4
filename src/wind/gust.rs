//! Discrete 1−cos gust on one axis: v(t) = A/2 (1 − cos(2π (t − t0)/d)) for t0 ≤ t ≤ t0 + d,
//! zero otherwise (the full-wave form of CS-25.341 and MIL-F-8785C's discrete gust, which
//! returns to zero after `duration` instead of holding its peak).

use crate::config::ConfigError;
use serde::{Deserialize, Serialize};

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Gust {
    /// Peak velocity A, m/s (0 = no gust; negative blows along −axis).
    pub amplitude: f64,
    /// Duration d of the whole gust, s (the peak is at t0 + d/2).
    pub duration: f64,
    /// Start time t0, s.
    pub start: f64,
}

impl Default for Gust {
    fn default() -> Self {
        Gust {
            amplitude: 0.0,
            duration: 1.0,
            start: 0.0,
        }
    }
}

impl Gust {
    pub fn validate(&self, field: &str) -> Result<(), ConfigError> {
        use crate::limits::*;
        WIND_SPEED.check(&format!("{field}.amplitude"), self.amplitude)?;
        GUST_DURATION.check(&format!("{field}.duration"), self.duration)?;
        TRAJECTORY_TIME.check(&format!("{field}.start"), self.start)
    }

    /// The gust velocity at time `t`, m/s.
    #[inline]
    pub fn at(&self, t: f64) -> f64 {
        let s = t - self.start;
        if self.amplitude == 0.0 || !(0.0..=self.duration).contains(&s) {
            return 0.0;
        }
        0.5 * self.amplitude * (1.0 - (std::f64::consts::TAU * s / self.duration).cos())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn one_minus_cos_shape_is_exact() {
        let g = Gust {
            amplitude: 4.0,
            duration: 2.0,
            start: 1.0,
        };
        assert_eq!(g.at(0.999), 0.0);
        assert_eq!(g.at(1.0), 0.0);
        // Peak A at the middle, half of it at a quarter and three quarters.
        assert_eq!(g.at(2.0), 4.0);
        assert!((g.at(1.5) - 2.0).abs() < 1e-15);
        assert!((g.at(2.5) - 2.0).abs() < 1e-15);
        // An arbitrary point against the formula written out.
        let t = 1.3;
        let expected = 2.0 * (1.0 - (std::f64::consts::PI * 0.3).cos());
        assert!((g.at(t) - expected).abs() < 1e-15);
        assert!(g.at(3.0).abs() < 1e-15);
        assert_eq!(g.at(3.001), 0.0);
    }
}
