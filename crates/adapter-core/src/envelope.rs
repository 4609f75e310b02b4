//! The flight envelope check: is a (finite) measurement one the controller may act on?

use crate::config::EnvelopeConfig;
use mixing_adaptive::Measurements;

/// Which limit a measurement broke (the first found, tilt first: it decides the failsafe).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Violation {
    Tilt,
    Position,
    Velocity,
    Rate,
}

fn outside([lo, hi]: [f64; 2], v: f64) -> bool {
    v < lo || v > hi
}

/// `None` when `m` is inside the envelope (or the envelope is off).
pub fn check(cfg: &EnvelopeConfig, m: &Measurements) -> Option<Violation> {
    if !cfg.enabled {
        return None;
    }
    if m.theta.abs() > cfg.max_tilt_rad || m.phi.abs() > cfg.max_tilt_rad {
        return Some(Violation::Tilt);
    }
    if outside(cfg.x, m.x) || outside(cfg.y, m.y) || outside(cfg.z, m.z) {
        return Some(Violation::Position);
    }
    if [m.vx, m.vy, m.vz]
        .iter()
        .any(|v| v.abs() > cfg.max_speed_mps)
    {
        return Some(Violation::Velocity);
    }
    if [m.theta_dot, m.phi_dot, m.psi_dot]
        .iter()
        .any(|r| r.abs() > cfg.max_rate_rad_s)
    {
        return Some(Violation::Rate);
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_limit_is_checked() {
        let c = EnvelopeConfig::default();
        let hover = Measurements {
            z: 0.45,
            ..Measurements::default()
        };
        assert_eq!(check(&c, &hover), None);
        let with = |f: fn(&mut Measurements)| {
            let mut m = hover;
            f(&mut m);
            check(&c, &m)
        };
        assert_eq!(with(|m| m.z = 1e6), Some(Violation::Position));
        assert_eq!(with(|m| m.x = 1e6), Some(Violation::Position));
        assert_eq!(with(|m| m.phi = 3.0), Some(Violation::Tilt));
        assert_eq!(with(|m| m.vy = -6.0), Some(Violation::Velocity));
        assert_eq!(with(|m| m.psi_dot = 9.0), Some(Violation::Rate));
        let off = EnvelopeConfig {
            enabled: false,
            ..c.clone()
        };
        let mut m = hover;
        m.z = 1e6;
        assert_eq!(check(&off, &m), None);
    }
}
