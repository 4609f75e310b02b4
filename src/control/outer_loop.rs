//! Outer position loop: desired accelerations from position/velocity errors, turned into pitch and
//! roll references by inverting the small-angle translational dynamics of eq. 2.

use crate::config::OuterLoopConfig;
use crate::reference::References;
use crate::signals::Measurements;

/// (θd, φd), each limited to ±`angle_limit`.
#[inline]
pub fn attitude_references(
    cfg: &OuterLoopConfig,
    g: f64,
    m: &Measurements,
    r: &References,
) -> (f64, f64) {
    let ax = r.ax + cfg.kp * (r.x - m.x) + cfg.kd * (r.vx - m.vx);
    let ay = r.ay + cfg.kp * (r.y - m.y) + cfg.kd * (r.vy - m.vy);
    let (s, c) = m.psi.sin_cos();
    let lim = cfg.angle_limit;
    (
        ((c * ax + s * ay) / g).clamp(-lim, lim),
        ((s * ax - c * ay) / g).clamp(-lim, lim),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn forward_error_pitches_forward_and_left_error_rolls_negative() {
        let cfg = OuterLoopConfig::default();
        let m = Measurements::default();
        let r = References {
            x: 0.1,
            ..Default::default()
        };
        let (th, ph) = attitude_references(&cfg, 9.81, &m, &r);
        assert!((th - 1.44 * 0.1 / 9.81).abs() < 1e-15);
        assert_eq!(ph, 0.0);
        let r = References {
            y: 0.1,
            ..Default::default()
        };
        let (th, ph) = attitude_references(&cfg, 9.81, &m, &r);
        assert_eq!(th, 0.0);
        assert!((ph + 1.44 * 0.1 / 9.81).abs() < 1e-15);
        let far = References {
            x: 100.0,
            ..Default::default()
        };
        assert_eq!(attitude_references(&cfg, 9.81, &m, &far).0, 0.2);
    }
}
