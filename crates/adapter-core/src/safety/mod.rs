//! Arming, watchdog, flight envelope, failsafe and operator commands as one state machine,
//! advanced once per period. It sees only what came this period (a new valid sample, an
//! envelope violation, the vehicle's armed flag, an operator command, a refused arm) and the
//! last valid state, so it is tested without any I/O.
//!
//! Stream health: stale when no new valid sample came for more than `stale_after_periods`
//! periods (lockstep: a wait that timed out counts as stale at once). A sample outside the
//! envelope is not valid.
//!
//! Modes: Waiting (motors off) → healthy for `arm_after_healthy_s` → Arming (request arm, motors
//! off, at most `arm_max_attempts` requests) → vehicle confirms → Flying (controller in charge).
//! Flying → stale or outside the envelope → Failsafe. Flying → the vehicle disarms → Held.
//! Held: motors off until an operator re-arms (SIGUSR1, or a GCS arm command); then Waiting.
//! A refused arm (DENIED, …) or arm requests without an answer also end in Held.
//!
//! Arming is refused, and the run ends with the reason, on state slower than the controller
//! ([`state_rate`]) or when the arm check the loop passes in (the link's delay) says no.
//!
//! Failsafe: the [`descent`] (`descend`), or a cut (`cut`, and a tilt beyond the envelope, at
//! once). GCS disarm in flight: the same closed-loop landing, then Held; GCS kill: cut now,
//! Held. Recovery after a stall: `latch` stays in Failsafe until restart; `resume` waits until
//! the stream has been healthy for `recover_after_healthy_s`, then returns to Flying if the
//! vehicle is still armed and was not cut, or to Waiting (the arming sequence) if it was.

pub mod descent;
mod event;
mod period;
pub mod state_rate;

pub use descent::Descent;
pub use event::Event;
pub use period::{Action, Counts, Input, Mode, Output, State};

use crate::config::{FailsafeAction, Recovery, SafetyConfig};
use crate::envelope::Violation;
use crate::vehicle::OperatorCommand;
use descent::{Cause, Law};
use state_rate::{refusal_message, SlowStream, StateRate};

pub struct Safety {
    cfg: SafetyConfig,
    ts: f64,
    law: Law,
    mode: Mode,
    k: u64,
    since_valid: u32,
    ever_valid: bool,
    /// The last sample was outside the envelope (cleared by the next valid one).
    violating: bool,
    healthy: u64,
    last_arm_request: u64,
    arm_attempts: u32,
    /// The fresh-state period measured before arming, and the one found too slow to arm on.
    state_rate: StateRate,
    /// While waiting: a stream too slow to ever become healthy, i.e. with every interval
    /// longer than `stale_limit_us` (the staleness limit, `stale_after_periods` + 1 periods).
    slow_stream: SlowStream,
    stale_limit_us: u64,
    /// Why arming was refused (taken by the loop, which ends the run with it).
    refusal: Option<String>,
    counts: Counts,
}

impl Safety {
    /// `g`: gravity of the controller's vehicle model (plans the open-loop descent).
    pub fn new(cfg: &SafetyConfig, ts: f64, hover_pwm: f64, g: f64) -> Self {
        Safety {
            cfg: cfg.clone(),
            ts,
            law: Law::new(cfg, ts, hover_pwm, g),
            mode: Mode::Waiting,
            k: 0,
            since_valid: 0,
            ever_valid: false,
            violating: false,
            healthy: 0,
            last_arm_request: 0,
            arm_attempts: 0,
            state_rate: StateRate::default(),
            slow_stream: SlowStream::default(),
            stale_limit_us: ((cfg.stale_after_periods as f64 + 1.0) * ts * 1e6) as u64,
            refusal: None,
            counts: Counts::default(),
        }
    }

    pub fn mode(&self) -> Mode {
        self.mode
    }

    pub fn counts(&self) -> Counts {
        self.counts
    }

    /// Why arming was refused this period, once: the run ends with it.
    pub fn take_refusal(&mut self) -> Option<String> {
        self.refusal.take()
    }

    fn periods(&self, s: f64) -> u64 {
        (s / self.ts).round() as u64
    }

    /// One period. `arm_check` runs when an arming sequence starts (after the state-rate
    /// check); its `Err` refuses the arm with that reason.
    pub fn step(&mut self, input: Input, arm_check: impl FnOnce() -> Result<(), String>) -> Output {
        self.k += 1;
        let n = self.cfg.stale_after_periods;
        if input.fresh_valid {
            self.since_valid = 0;
            self.ever_valid = true;
            self.violating = false;
            if self.mode.disarmed() {
                let (t, produced) = (input.sample_time_usec, input.samples_produced);
                self.state_rate.sample(t, produced);
                self.slow_stream.sample(t, produced, self.stale_limit_us);
            }
        } else if input.timed_out {
            self.since_valid = self.since_valid.max(n).saturating_add(1);
        } else {
            self.since_valid = self.since_valid.saturating_add(1);
        }
        if input.violation.is_some() {
            self.violating = true;
            self.counts.envelope_violations += 1;
        }
        if input.operator.is_some() {
            self.counts.operator_commands += 1;
        }
        let stale = !self.ever_valid || self.since_valid > n;
        self.healthy = if stale || self.violating {
            0
        } else {
            self.healthy + 1
        };

        let mut out = Output {
            mode: self.mode,
            action: Action::MotorsOff,
            arm_request: None,
            stale_periods: self.since_valid,
            event: Event::None,
            operator_accepted: input.operator.map(|_| true),
        };
        match self.mode {
            Mode::Waiting => self.waiting(&input, stale, &mut out),
            Mode::Arming => self.arming(&input, stale, &mut out),
            Mode::Flying => self.flying(&input, stale, &mut out),
            Mode::Failsafe(d) => self.failsafe(d, &input, stale, &mut out),
            Mode::Held | Mode::Shutdown => {
                if input.operator == Some(OperatorCommand::Rearm) {
                    self.mode = Mode::Waiting;
                    self.healthy = 0;
                    out.event = Event::OperatorRearm;
                }
            }
        }
        self.check_arming(stale, &mut out, arm_check);
        out.mode = self.mode;
        out
    }

    /// The state rate is measured over the healthy stream before arming only; arming is
    /// refused on a stream too slow to ever be healthy (no arm request would come), on state
    /// slower than the controller, or by `arm_check`.
    fn check_arming(
        &mut self,
        stale: bool,
        out: &mut Output,
        arm_check: impl FnOnce() -> Result<(), String>,
    ) {
        if !self.mode.disarmed() {
            self.state_rate = StateRate::default();
            self.slow_stream = SlowStream::default();
            return;
        }
        if stale {
            self.state_rate = StateRate::default();
        }
        let refusal = if let Some(p) = self.slow_stream.steady_period() {
            Some(refusal_message(p, self.ts))
        } else if let Some(p) = self
            .state_rate
            .too_slow_for(self.ts)
            .filter(|_| out.arm_request == Some(true))
        {
            Some(refusal_message(p, self.ts))
        } else if out.event == Event::ArmRequested {
            arm_check().err()
        } else {
            None
        };
        if let Some(why) = refusal {
            self.refusal = Some(why);
            self.counts.arm_refusals += 1;
            out.arm_request = None;
            out.action = Action::MotorsOff;
        }
    }

    fn hold_motors(&mut self, out: &mut Output, event: Event) {
        self.mode = Mode::Held;
        out.action = Action::MotorsOff;
        out.arm_request = Some(false);
        out.event = event;
    }

    fn waiting(&mut self, input: &Input, stale: bool, out: &mut Output) {
        if matches!(
            input.operator,
            Some(OperatorCommand::Disarm | OperatorCommand::Kill)
        ) {
            return self.hold_motors(out, Event::GcsKill);
        }
        if !stale && self.healthy >= self.periods(self.cfg.arm_after_healthy_s).max(1) {
            self.mode = Mode::Arming;
            self.last_arm_request = self.k;
            self.arm_attempts = 1;
            out.arm_request = Some(true);
            out.event = Event::ArmRequested;
        }
    }

    fn arming(&mut self, input: &Input, stale: bool, out: &mut Output) {
        if matches!(
            input.operator,
            Some(OperatorCommand::Disarm | OperatorCommand::Kill)
        ) {
            return self.hold_motors(out, Event::GcsKill);
        }
        if input.arm_refused.is_some() {
            self.counts.arm_refusals += 1;
            return self.hold_motors(out, Event::ArmDenied);
        }
        if stale || self.violating {
            self.mode = Mode::Waiting;
            out.arm_request = Some(false);
        } else if input.vehicle_armed {
            self.mode = Mode::Flying;
            out.action = Action::Control;
            out.event = Event::Armed;
        } else if self.k - self.last_arm_request >= self.periods(self.cfg.arm_retry_s).max(1) {
            if self.arm_attempts >= self.cfg.arm_max_attempts {
                return self.hold_motors(out, Event::ArmGaveUp);
            }
            self.last_arm_request = self.k;
            self.arm_attempts += 1;
            out.arm_request = Some(true);
        }
    }

    fn flying(&mut self, input: &Input, stale: bool, out: &mut Output) {
        let (cause, event, tilt) = match input.operator {
            Some(OperatorCommand::Kill) => return self.hold_motors(out, Event::GcsKill),
            Some(OperatorCommand::Disarm) => (Cause::Gcs, Event::GcsLand, false),
            _ if stale => (Cause::Stream, Event::FailsafeStale, false),
            _ => match input.violation {
                Some(Violation::Tilt) => (Cause::Envelope, Event::FailsafeTilt, true),
                Some(_) => (Cause::Envelope, Event::FailsafeEnvelope, false),
                None if !input.vehicle_armed => {
                    self.counts.vehicle_disarms += 1;
                    return self.hold_motors(out, Event::VehicleDisarmed);
                }
                None if input.controller_failed => {
                    (Cause::Controller, Event::FailsafeController, false)
                }
                None if input.link_too_slow => (Cause::Link, Event::FailsafeRoundTrip, false),
                None => {
                    out.action = Action::Control;
                    return;
                }
            },
        };
        if cause != Cause::Gcs {
            self.counts.failsafes += 1;
        }
        let cut = tilt || self.cfg.failsafe == FailsafeAction::Cut;
        let mut d = Descent::start(cause, &input.state, cut);
        // The entering event is the one told; the descent's own (open loop, landed) wait.
        self.descend(&mut d, input, stale, out);
        out.event = event;
        self.mode = Mode::Failsafe(d);
    }

    fn failsafe(&mut self, mut d: Descent, input: &Input, stale: bool, out: &mut Output) {
        match input.operator {
            Some(OperatorCommand::Kill) => {
                d.cut = true;
                out.event = Event::GcsKill;
            }
            Some(OperatorCommand::Rearm) => {
                out.operator_accepted = Some(false);
                out.event = Event::RearmRefused;
            }
            _ => {}
        }
        let failed_now = input.controller_failed && d.cause != Cause::Controller;
        if failed_now {
            // The controller failed during the descent: the rest of it is open loop.
            d.cause = Cause::Controller;
        }
        let recovered = self.cfg.recovery == Recovery::Resume
            && d.cause != Cause::Gcs
            && d.cause != Cause::Controller
            && !stale
            && !self.violating
            && !input.link_too_slow
            && self.healthy >= self.periods(self.cfg.recover_after_healthy_s).max(1);
        if recovered && input.vehicle_armed && !d.disarm_sent {
            self.mode = Mode::Flying;
            out.action = Action::Control;
            out.event = Event::Recovered;
            return;
        }
        if recovered {
            // Motors were cut: back through the arming sequence.
            self.mode = Mode::Waiting;
            self.healthy = 0;
            return;
        }
        self.descend(&mut d, input, stale, out);
        if failed_now {
            // The cause is told (its text says the descent is open loop now).
            out.event = Event::FailsafeController;
        }
        self.mode = if d.cause == Cause::Gcs && d.disarm_sent {
            Mode::Held
        } else {
            Mode::Failsafe(d)
        };
    }

    /// The descent's period into `out`.
    fn descend(&self, d: &mut Descent, input: &Input, stale: bool, out: &mut Output) {
        // A failed controller is stepped no more: its descent is the open-loop one.
        let valid = !stale && !self.violating && d.cause != Cause::Controller;
        let step = d.step(&self.law, self.k, &input.state, valid);
        out.action = step.action;
        if step.disarm {
            out.arm_request = Some(false);
        }
        if let Some(e) = step.event {
            out.event = e;
        }
    }
}

#[cfg(test)]
mod tests;
