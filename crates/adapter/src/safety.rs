//! Arming, watchdog and failsafe as one state machine, advanced once per period. It sees only
//! "was there a new valid sample this period" and the vehicle's armed flag, so it is tested
//! without any I/O.
//!
//! Stream health: stale when no new valid (finite) sample came for more than
//! `stale_after_periods` periods (lockstep: a wait that timed out counts as stale at once).
//!
//! Modes: Waiting (motors off) → healthy for `arm_after_healthy_s` → Arming (request arm, motors
//! off) → vehicle confirms → Flying (controller in charge) → stale → Failsafe.
//! Failsafe: `cut` = motors off and disarm; `descend` = equal hover·fraction PWM for
//! `descend_time_s`, then motors off and disarm.
//! Recovery after a stall: `latch` stays in Failsafe until restart; `resume` waits until the
//! stream has been healthy for `recover_after_healthy_s`, then returns to Flying if the vehicle
//! is still armed (the controller's state and clock were frozen during the failsafe, so the
//! reference resumes where it stopped), or to Waiting, i.e. the arming sequence, if it was cut.

use crate::config::{FailsafeAction, Recovery, SafetyConfig};

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[repr(u8)]
pub enum Mode {
    Waiting = 0,
    Arming = 1,
    Flying = 2,
    Failsafe = 3,
}

/// What the motors get this period.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Action {
    MotorsOff,
    /// Run the controller and send its PWM.
    Control,
    /// The same PWM on all four rotors (descend failsafe).
    Equal(f64),
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Input {
    /// A new, finite sample arrived this period.
    pub fresh_valid: bool,
    /// Lockstep only: the wait for the sample timed out.
    pub timed_out: bool,
    pub vehicle_armed: bool,
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Output {
    pub mode: Mode,
    pub action: Action,
    /// Some(true): send an arm request now; Some(false): a disarm request.
    pub arm_request: Option<bool>,
    /// Periods since the last new valid sample.
    pub stale_periods: u32,
}

pub struct Safety {
    cfg: SafetyConfig,
    ts: f64,
    hover_pwm: f64,
    mode: Mode,
    k: u64,
    since_valid: u32,
    ever_valid: bool,
    healthy: u64,
    last_arm_request: u64,
    failsafe_since: u64,
    disarm_sent: bool,
    pub failsafes: u32,
    /// Times the vehicle disarmed on its own while flying.
    pub vehicle_disarms: u32,
}

impl Safety {
    pub fn new(cfg: &SafetyConfig, ts: f64, hover_pwm: f64) -> Self {
        Safety {
            cfg: cfg.clone(),
            ts,
            hover_pwm,
            mode: Mode::Waiting,
            k: 0,
            since_valid: 0,
            ever_valid: false,
            healthy: 0,
            last_arm_request: 0,
            failsafe_since: 0,
            disarm_sent: false,
            failsafes: 0,
            vehicle_disarms: 0,
        }
    }

    pub fn mode(&self) -> Mode {
        self.mode
    }

    fn periods(&self, s: f64) -> u64 {
        (s / self.ts).round() as u64
    }

    pub fn tick(&mut self, input: Input) -> Output {
        self.k += 1;
        let n = self.cfg.stale_after_periods;
        if input.fresh_valid {
            self.since_valid = 0;
            self.ever_valid = true;
        } else if input.timed_out {
            self.since_valid = self.since_valid.max(n).saturating_add(1);
        } else {
            self.since_valid = self.since_valid.saturating_add(1);
        }
        let stale = !self.ever_valid || self.since_valid > n;
        self.healthy = if stale { 0 } else { self.healthy + 1 };

        let mut arm_request = None;
        let action = match self.mode {
            Mode::Waiting => {
                if !stale && self.healthy >= self.periods(self.cfg.arm_after_healthy_s).max(1) {
                    self.mode = Mode::Arming;
                    self.last_arm_request = self.k;
                    arm_request = Some(true);
                }
                Action::MotorsOff
            }
            Mode::Arming => {
                if stale {
                    self.mode = Mode::Waiting;
                    arm_request = Some(false);
                    Action::MotorsOff
                } else if input.vehicle_armed {
                    self.mode = Mode::Flying;
                    Action::Control
                } else {
                    if self.k - self.last_arm_request >= self.periods(self.cfg.arm_retry_s).max(1) {
                        self.last_arm_request = self.k;
                        arm_request = Some(true);
                    }
                    Action::MotorsOff
                }
            }
            Mode::Flying => {
                if stale {
                    self.enter_failsafe();
                    self.failsafe_action(&mut arm_request)
                } else if !input.vehicle_armed {
                    self.vehicle_disarms += 1;
                    self.mode = Mode::Waiting;
                    Action::MotorsOff
                } else {
                    Action::Control
                }
            }
            Mode::Failsafe => {
                let recovered = self.cfg.recovery == Recovery::Resume
                    && !stale
                    && self.healthy >= self.periods(self.cfg.recover_after_healthy_s).max(1);
                if recovered && input.vehicle_armed && !self.disarm_sent {
                    self.mode = Mode::Flying;
                    Action::Control
                } else if recovered {
                    // Motors were cut: back through the arming sequence.
                    self.mode = Mode::Waiting;
                    self.healthy = 0;
                    Action::MotorsOff
                } else {
                    self.failsafe_action(&mut arm_request)
                }
            }
        };
        Output {
            mode: self.mode,
            action,
            arm_request,
            stale_periods: self.since_valid,
        }
    }

    fn enter_failsafe(&mut self) {
        self.mode = Mode::Failsafe;
        self.failsafe_since = self.k;
        self.disarm_sent = false;
        self.failsafes += 1;
    }

    fn failsafe_action(&mut self, arm_request: &mut Option<bool>) -> Action {
        let descending = self.cfg.failsafe == FailsafeAction::Descend
            && self.k - self.failsafe_since < self.periods(self.cfg.descend_time_s);
        if descending {
            Action::Equal(self.cfg.descend_pwm_fraction * self.hover_pwm)
        } else {
            if !self.disarm_sent {
                self.disarm_sent = true;
                *arm_request = Some(false);
            }
            Action::MotorsOff
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const TS: f64 = 5e-4;

    fn cfg() -> SafetyConfig {
        SafetyConfig {
            arm_after_healthy_s: 0.01, // 20 periods
            stale_after_periods: 5,
            ..SafetyConfig::default()
        }
    }

    fn tick(s: &mut Safety, fresh: bool, armed: bool) -> Output {
        s.tick(Input {
            fresh_valid: fresh,
            timed_out: false,
            vehicle_armed: armed,
        })
    }

    /// Runs to Flying, returning the number of ticks it took.
    fn fly(s: &mut Safety) -> usize {
        for i in 0..1000 {
            let armed = s.mode() == Mode::Arming;
            if tick(s, true, armed).mode == Mode::Flying {
                return i;
            }
        }
        panic!("never flew");
    }

    #[test]
    fn arms_only_after_a_healthy_stream() {
        let mut s = Safety::new(&cfg(), TS, 0.03);
        // No sample at all: never arms.
        for _ in 0..100 {
            let o = tick(&mut s, false, false);
            assert_eq!((o.mode, o.arm_request), (Mode::Waiting, None));
        }
        // A stream with a 6-period gap every 15 periods is never healthy for 20 periods.
        for i in 0..1000 {
            let o = tick(&mut s, i % 15 >= 6, false);
            assert_eq!(o.mode, Mode::Waiting, "armed on a stale stream at {i}");
        }
        // After a clear gap, a steady stream arms after 20 periods.
        for _ in 0..6 {
            tick(&mut s, false, false);
        }
        let mut requested = None;
        for i in 0..25 {
            if tick(&mut s, true, false).arm_request == Some(true) {
                requested = Some(i);
                break;
            }
        }
        assert_eq!(requested, Some(19));
        assert_eq!(s.mode(), Mode::Arming);
        // Motors stay off until the vehicle confirms; the request is repeated.
        let mut repeats = 0;
        for _ in 0..1000 {
            let o = tick(&mut s, true, false);
            assert_eq!(o.action, Action::MotorsOff);
            repeats += (o.arm_request == Some(true)) as u32;
        }
        assert_eq!(repeats, 2); // every 0.2 s = 400 periods
        assert_eq!(tick(&mut s, true, true).action, Action::Control);
    }

    #[test]
    fn stall_triggers_descend_then_cut_and_latches() {
        let mut s = Safety::new(&cfg(), TS, 0.03);
        fly(&mut s);
        for _ in 0..5 {
            assert_eq!(tick(&mut s, false, true).action, Action::Control);
        }
        let o = tick(&mut s, false, true);
        assert_eq!(o.mode, Mode::Failsafe);
        assert_eq!(o.action, Action::Equal(0.95 * 0.03));
        assert_eq!(s.failsafes, 1);
        // Descend lasts 2 s = 4000 periods, then cut with one disarm request.
        let mut disarms = 0;
        for i in 1..5000 {
            let o = tick(&mut s, false, true);
            disarms += (o.arm_request == Some(false)) as u32;
            if i < 4000 {
                assert!(matches!(o.action, Action::Equal(_)), "{i}");
            } else {
                assert_eq!(o.action, Action::MotorsOff, "{i}");
            }
        }
        assert_eq!(disarms, 1);
        // Latch: a healthy stream does not bring control back.
        for _ in 0..10_000 {
            assert_eq!(tick(&mut s, true, false).mode, Mode::Failsafe);
        }
    }

    #[test]
    fn resume_after_a_stall_once_healthy_again() {
        let mut c = cfg();
        c.recovery = Recovery::Resume;
        c.recover_after_healthy_s = 0.05; // 100 periods
        let mut s = Safety::new(&c, TS, 0.03);
        fly(&mut s);
        for _ in 0..50 {
            tick(&mut s, false, true);
        }
        assert_eq!(s.mode(), Mode::Failsafe);
        for i in 0..100 {
            let o = tick(&mut s, true, true);
            if i < 99 {
                assert_eq!(o.mode, Mode::Failsafe, "{i}");
            } else {
                assert_eq!((o.mode, o.action), (Mode::Flying, Action::Control));
            }
        }
    }

    #[test]
    fn resume_after_a_cut_goes_through_arming_again() {
        let mut c = cfg();
        c.recovery = Recovery::Resume;
        c.failsafe = FailsafeAction::Cut;
        let mut s = Safety::new(&c, TS, 0.03);
        fly(&mut s);
        for _ in 0..6 {
            tick(&mut s, false, true);
        }
        let o = tick(&mut s, false, true);
        assert_eq!((o.mode, o.action), (Mode::Failsafe, Action::MotorsOff));
        for _ in 0..=(c.recover_after_healthy_s / TS) as usize {
            tick(&mut s, true, false);
        }
        assert_eq!(s.mode(), Mode::Waiting);
        fly(&mut s);
    }

    #[test]
    fn lockstep_timeout_is_stale_at_once() {
        let mut s = Safety::new(&cfg(), TS, 0.03);
        fly(&mut s);
        let o = s.tick(Input {
            fresh_valid: false,
            timed_out: true,
            vehicle_armed: true,
        });
        assert_eq!(o.mode, Mode::Failsafe);
    }
}
