//! The reference of the paper's experiment: hover at a corner, then a 1 m square in x–y flown as
//! four minimum-jerk (quintic) legs, altitude and yaw constant, 93 s in all.

use crate::error::ConfigError;
use serde::{Deserialize, Serialize};

/// Position/yaw references with velocity and acceleration feed-forward (z-up frame).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct References {
    pub x: f64,
    pub y: f64,
    pub z: f64,
    pub psi: f64,
    pub vx: f64,
    pub vy: f64,
    pub ax: f64,
    pub ay: f64,
}

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SquareTrajectory {
    /// First corner (x, y), where the vehicle starts in hover, m.
    pub start: [f64; 2],
    /// Side length, m; corners are visited counter-clockwise seen from above.
    pub side: f64,
    pub altitude: f64,
    pub yaw: f64,
    /// Start times of the four legs, s.
    pub leg_starts: [f64; 4],
    /// Duration of each leg, s.
    pub leg_duration: f64,
    /// Length of the experiment, s.
    pub duration: f64,
}

impl Default for SquareTrajectory {
    fn default() -> Self {
        SquareTrajectory {
            start: [-0.5, -0.5],
            side: 1.0,
            altitude: 0.45,
            yaw: 0.0,
            leg_starts: [5.0, 27.0, 49.0, 71.0],
            leg_duration: 5.0,
            duration: 93.0,
        }
    }
}

/// Minimum-jerk blend s(τ) = 10τ³ − 15τ⁴ + 6τ⁵ and its first two derivatives in τ.
fn min_jerk(tau: f64) -> (f64, f64, f64) {
    let t = tau.clamp(0.0, 1.0);
    let (t2, t3) = (t * t, t * t * t);
    (
        t3 * (10.0 - 15.0 * t + 6.0 * t2),
        30.0 * t2 * (1.0 - 2.0 * t + t2),
        60.0 * t * (1.0 - 3.0 * t + 2.0 * t2),
    )
}

impl SquareTrajectory {
    /// Corner k (0..=4; 4 is the start again).
    fn corner(&self, k: usize) -> [f64; 2] {
        let [x0, y0] = self.start;
        let s = self.side;
        match k % 4 {
            0 => [x0, y0],
            1 => [x0 + s, y0],
            2 => [x0 + s, y0 + s],
            _ => [x0, y0 + s],
        }
    }

    /// Reference at time `t` (before the first leg: the start corner).
    pub fn sample(&self, t: f64) -> References {
        let mut from = self.corner(0);
        let mut to = from;
        let mut tau_rate = 0.0;
        let mut tau = 0.0;
        for (k, &t0) in self.leg_starts.iter().enumerate() {
            if t >= t0 {
                from = self.corner(k);
                to = self.corner(k + 1);
                tau = (t - t0) / self.leg_duration;
                tau_rate = if tau < 1.0 {
                    1.0 / self.leg_duration
                } else {
                    0.0
                };
            }
        }
        let (s, ds, dds) = min_jerk(tau);
        let (dx, dy) = (to[0] - from[0], to[1] - from[1]);
        References {
            x: from[0] + s * dx,
            y: from[1] + s * dy,
            z: self.altitude,
            psi: self.yaw,
            vx: ds * tau_rate * dx,
            vy: ds * tau_rate * dy,
            ax: dds * tau_rate * tau_rate * dx,
            ay: dds * tau_rate * tau_rate * dy,
        }
    }

    pub fn validate(&self, prefix: &str) -> Result<(), ConfigError> {
        let bad = |name: &str, why: String| {
            Err(ConfigError {
                field: format!("{prefix}.{name}"),
                message: why,
            })
        };
        let range =
            |name: &str, r: crate::limits::Range, v: f64| r.check(&format!("{prefix}.{name}"), v);
        for (i, v) in self.start.iter().enumerate() {
            range(&format!("start[{i}]"), crate::limits::POSITION, *v)?;
        }
        range("side", crate::limits::POSITION, self.side)?;
        range("altitude", crate::limits::POSITION, self.altitude)?;
        range("yaw", crate::limits::ANGLE, self.yaw)?;
        range(
            "leg_duration",
            crate::limits::LEG_DURATION,
            self.leg_duration,
        )?;
        if !(self.duration.is_finite() && self.duration > 0.0) {
            return bad("duration", format!("{:?} must be > 0", self.duration));
        }
        for i in 0..4 {
            let t0 = self.leg_starts[i];
            let ok = crate::limits::TRAJECTORY_TIME.contains(t0)
                && (i == 0 || t0 >= self.leg_starts[i - 1] + self.leg_duration);
            if !ok {
                return bad(
                    &format!("leg_starts[{i}]"),
                    format!(
                        "{t0:?} must be in {} and start after the previous leg ends",
                        crate::limits::TRAJECTORY_TIME
                    ),
                );
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn visits_the_corners_and_is_at_rest_between_legs() {
        let sq = SquareTrajectory::default();
        let at = |t| sq.sample(t);
        assert_eq!((at(0.0).x, at(0.0).y), (-0.5, -0.5));
        assert_eq!((at(10.0).x, at(10.0).y), (0.5, -0.5));
        assert_eq!((at(40.0).x, at(40.0).y), (0.5, 0.5));
        assert_eq!((at(60.0).x, at(60.0).y), (-0.5, 0.5));
        assert_eq!((at(93.0).x, at(93.0).y), (-0.5, -0.5));
        assert_eq!(at(20.0).vx, 0.0);
        assert_eq!(at(20.0).ax, 0.0);
        assert_eq!(at(10.0).z, 0.45);
    }

    #[test]
    fn feed_forward_is_the_derivative_of_the_position() {
        let sq = SquareTrajectory::default();
        let h = 1e-6;
        for t in [5.3, 6.7, 8.1, 28.2, 51.0, 73.9] {
            let (a, b) = (sq.sample(t - h), sq.sample(t + h));
            let r = sq.sample(t);
            assert!(((b.x - a.x) / (2.0 * h) - r.vx).abs() < 1e-6, "vx at {t}");
            assert!(((b.y - a.y) / (2.0 * h) - r.vy).abs() < 1e-6, "vy at {t}");
            assert!(((b.vx - a.vx) / (2.0 * h) - r.ax).abs() < 1e-5, "ax at {t}");
            assert!(((b.vy - a.vy) / (2.0 * h) - r.ay).abs() < 1e-5, "ay at {t}");
        }
        // Peak speed of a quintic leg: 1.875 · side / duration.
        assert!((sq.sample(7.5).vx - 0.375).abs() < 1e-12);
    }
}
