//! The failsafe's descent: its state (what started it, the held position, the ramp or the
//! open-loop plan) and the laws that bring the vehicle down.
//!
//! `descend`: while the state is valid, the controller holds x, y, ψ and the attitude while the
//! collective descends at `descend_rate_mps` (closed loop on the measured vertical speed, see
//! [`collective`]) to the ground; landed → cut. With the state lost, open-loop equal PWM: below
//! hover until falling at `descend_rate_mps`, then hover PWM for the time the last known
//! altitude takes at that rate (+ a margin), then cut. A cut sends one disarm request.

use super::{Action, Event, State};
use crate::config::SafetyConfig;

/// Closed-loop descent: collective = hover·(1 + gain·(vz_ref − vz)); with thrust ∝ PWM the
/// vertical speed settles with a time constant 1/(g·gain) ≈ 0.2 s.
const DESCENT_SPEED_GAIN: f64 = 0.5;

/// The collective of the closed-loop descent: a speed loop around hover toward `vz_ref` (z up,
/// m/s), bounded to half and one and a half hover.
pub fn collective(hover_pwm: f64, vz_ref: f64, vz: f64) -> f64 {
    (hover_pwm * (1.0 + DESCENT_SPEED_GAIN * (vz_ref - vz))).clamp(0.5 * hover_pwm, 1.5 * hover_pwm)
}

/// What started the failsafe.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Cause {
    Stream,
    Envelope,
    /// A GCS disarm in flight: land, then hold (never a recovery).
    Gcs,
    Link,
    /// The controller failed: the descent is open loop (it is stepped no more).
    Controller,
}

/// Open-loop descent plan, in periods from its start.
#[derive(Debug, Clone, Copy, PartialEq)]
struct OpenLoop {
    start: u64,
    accelerate: u64,
    end: u64,
}

/// The descent's fixed parameters, from the safety section and the vehicle model.
#[derive(Debug, Clone, Copy)]
pub struct Law {
    ts: f64,
    hover_pwm: f64,
    /// Gravity of the controller's vehicle model (plans the open-loop descent).
    g: f64,
    ground_z: f64,
    landed_height_m: f64,
    rate_mps: f64,
    pwm_fraction: f64,
}

impl Law {
    pub fn new(cfg: &SafetyConfig, ts: f64, hover_pwm: f64, g: f64) -> Self {
        Law {
            ts,
            hover_pwm,
            g,
            ground_z: cfg.ground_z,
            landed_height_m: cfg.landed_height_m,
            rate_mps: cfg.descend_rate_mps,
            pwm_fraction: cfg.descend_pwm_fraction,
        }
    }

    fn periods(&self, s: f64) -> u64 {
        (s / self.ts).round() as u64
    }
}

/// One period of the descent.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Step {
    pub action: Action,
    /// Send the one disarm request now (the motors were just cut).
    pub disarm: bool,
    pub event: Option<Event>,
}

/// The failsafe's own state, from its start to the cut and after.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Descent {
    pub cause: Cause,
    /// The disarm request went out (the motors are cut).
    pub disarm_sent: bool,
    /// Motors off from now on (a cut failsafe, a tilt, a GCS kill, the end of the descent).
    pub cut: bool,
    /// Closed loop: start period and altitude of the ramp.
    ramp: Option<(u64, f64)>,
    /// The held x, y, ψ.
    hold: [f64; 3],
    open_loop: Option<OpenLoop>,
}

impl Descent {
    /// A descent from `state`; `cut`: motors off at once.
    pub fn start(cause: Cause, state: &State, cut: bool) -> Self {
        Descent {
            cause,
            disarm_sent: false,
            cut,
            ramp: None,
            hold: [state.x, state.y, state.psi],
            open_loop: None,
        }
    }

    /// The descent (or the cut) for period `k`; `valid`: this period's state is usable.
    pub fn step(&mut self, law: &Law, k: u64, state: &State, valid: bool) -> Step {
        let mut event = None;
        if !self.cut {
            let action = if valid {
                self.closed_loop(law, k, state, &mut event)
            } else {
                self.open_loop(law, k, state, &mut event)
            };
            if let Some(action) = action {
                return Step {
                    action,
                    disarm: false,
                    event,
                };
            }
            self.cut = true;
        }
        let disarm = !self.disarm_sent;
        self.disarm_sent = true;
        Step {
            action: Action::MotorsOff,
            disarm,
            event,
        }
    }

    fn closed_loop(
        &mut self,
        law: &Law,
        k: u64,
        s: &State,
        event: &mut Option<Event>,
    ) -> Option<Action> {
        self.open_loop = None;
        let (k0, z0) = *self.ramp.get_or_insert((k, s.z));
        let t = (k - k0) as f64 * law.ts;
        let (ground, h, rate) = (law.ground_z, law.landed_height_m, law.rate_mps);
        // On the ground at rest; or below it (a simulated plant without a ground).
        let landed = (s.z <= ground + h && s.vz.abs() <= 0.2 * rate) || s.z < ground - h;
        // Bound: twice the descent's time plus settling, so a vehicle that cannot get down
        // is cut all the same.
        let overdue = t > 2.0 * (z0 - ground).max(0.0) / rate + 5.0;
        if landed || overdue {
            *event = Some(if landed {
                Event::Landed
            } else {
                Event::DescentEnded
            });
            return None;
        }
        let [x, y, psi] = self.hold;
        Some(Action::Descend([x, y, -rate, psi]))
    }

    fn open_loop(
        &mut self,
        law: &Law,
        k: u64,
        s: &State,
        event: &mut Option<Event>,
    ) -> Option<Action> {
        self.ramp = None;
        let p = *self.open_loop.get_or_insert_with(|| {
            *event = Some(Event::OpenLoopDescent);
            plan(law, k, s)
        });
        let elapsed = k - p.start;
        if elapsed < p.accelerate {
            Some(Action::Equal(law.pwm_fraction * law.hover_pwm))
        } else if elapsed < p.end {
            Some(Action::Equal(law.hover_pwm))
        } else {
            *event = Some(Event::DescentEnded);
            None
        }
    }
}

/// Open loop from the last known height h and vertical speed: below-hover PWM speeds the
/// fall up to the descent rate at a = g·(1 − fraction), hover PWM then holds that speed
/// until h is covered; 0.5 s margin at hover for the estimate's error, then cut.
fn plan(law: &Law, k: u64, s: &State) -> OpenLoop {
    let h = (s.z - law.ground_z).max(0.0);
    let v0 = -s.vz; // downward speed
    let vd = law.rate_mps;
    let a = law.g * (1.0 - law.pwm_fraction);
    let (t_a, t_b) = if v0 >= vd {
        (0.0, h / v0)
    } else {
        let t_a = (vd - v0) / a;
        let d_a = 0.5 * (v0 + vd) * t_a;
        if d_a >= h {
            ((-v0 + (v0 * v0 + 2.0 * a * h).sqrt()) / a, 0.0)
        } else {
            (t_a, (h - d_a) / vd)
        }
    };
    let accelerate = law.periods(t_a);
    OpenLoop {
        start: k,
        accelerate,
        end: accelerate + law.periods(t_b + 0.5),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_collective_follows_the_speed_error_within_its_bounds() {
        assert_eq!(collective(0.6, -0.5, -0.5), 0.6);
        assert!((collective(0.6, -0.5, 0.0) - 0.6 * 0.75).abs() < 1e-12);
        assert_eq!(collective(0.6, -0.5, 10.0), 0.5 * 0.6);
        assert_eq!(collective(0.6, 10.0, 0.0), 1.5 * 0.6);
    }
}
