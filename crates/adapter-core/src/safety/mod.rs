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
pub mod state_rate;

pub use descent::Descent;
pub use event::Event;

use crate::config::{FailsafeAction, Recovery, SafetyConfig};
use crate::envelope::Violation;
use crate::vehicle::OperatorCommand;
use descent::{Cause, Law};
use state_rate::{refusal_message, SlowStream, StateRate};

#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Mode {
    Waiting,
    Arming,
    Flying,
    /// Bringing the vehicle down (or cut), with the descent's own state.
    Failsafe(Descent),
    /// Motors off until an operator re-arms.
    Held,
    /// The final rows of the log: motors zero, then disarm.
    Shutdown,
}

impl Mode {
    /// The number in the log's `mode` column.
    pub fn code(&self) -> u8 {
        match self {
            Mode::Waiting => 0,
            Mode::Arming => 1,
            Mode::Flying => 2,
            Mode::Failsafe(_) => 3,
            Mode::Held => 4,
            Mode::Shutdown => 5,
        }
    }

    /// The mode's name, as the run report prints it.
    pub fn name(&self) -> &'static str {
        match self {
            Mode::Waiting => "Waiting",
            Mode::Arming => "Arming",
            Mode::Flying => "Flying",
            Mode::Failsafe(_) => "Failsafe",
            Mode::Held => "Held",
            Mode::Shutdown => "Shutdown",
        }
    }

    /// Before flight: the state rate is measured and arming may be refused.
    fn disarmed(&self) -> bool {
        matches!(self, Mode::Waiting | Mode::Arming)
    }
}

/// What the motors get this period.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Action {
    MotorsOff,
    /// Run the controller on its own reference and send its PWM.
    Control,
    /// The closed-loop descent: the controller holds (x, y, ψ) and the attitude; the collective
    /// follows the vertical speed (z up, m/s): [x, y, vz, ψ].
    Descend([f64; 4]),
    /// The same PWM on all four rotors (open-loop descent).
    Equal(f64),
}

/// The last valid state the descent works from.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct State {
    pub x: f64,
    pub y: f64,
    pub z: f64,
    pub psi: f64,
    /// Vertical velocity, z up, m/s.
    pub vz: f64,
}

#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Input {
    /// A new, finite sample inside the envelope arrived this period.
    pub fresh_valid: bool,
    /// The vehicle time of that sample, µs, and the vehicle's running count of accepted
    /// samples (`LinkStats::clock.fresh`; 0 if it does not count): the state rate.
    pub sample_time_usec: u64,
    pub samples_produced: u64,
    /// Lockstep only: the wait for the sample timed out.
    pub timed_out: bool,
    pub vehicle_armed: bool,
    /// This period's sample was outside the envelope.
    pub violation: Option<Violation>,
    pub operator: Option<OperatorCommand>,
    /// The vehicle refused an arm request (MAV_RESULT code).
    pub arm_refused: Option<u8>,
    /// The link's round trip is longer than the flying design stands (`crate::link_delay`).
    pub link_too_slow: bool,
    /// The controller's last step failed (an FMU's error, a non-finite output, a step over
    /// its budget): the failsafe, open loop, never a recovery.
    pub controller_failed: bool,
    /// Last valid state (held when no valid sample came).
    pub state: State,
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Output {
    pub mode: Mode,
    pub action: Action,
    /// Some(true): send an arm request now; Some(false): a disarm request.
    pub arm_request: Option<bool>,
    /// Periods since the last new valid sample.
    pub stale_periods: u32,
    pub event: Event,
    /// The answer to this period's operator command, if there was one.
    pub operator_accepted: Option<bool>,
}

/// What the safety counted over a run (for the run report).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Counts {
    pub failsafes: u32,
    /// Times the vehicle disarmed on its own while flying.
    pub vehicle_disarms: u32,
    pub envelope_violations: u64,
    pub operator_commands: u32,
    /// Arms refused, by the vehicle or before the request (state rate, link).
    pub arm_refusals: u32,
}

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
mod tests {
    use super::*;

    const TS: f64 = 5e-4;

    impl Safety {
        /// A period without an arm check from outside.
        fn tick(&mut self, input: Input) -> Output {
            self.step(input, || Ok(()))
        }
    }
    const G: f64 = 9.81;

    fn cfg() -> SafetyConfig {
        SafetyConfig {
            arm_after_healthy_s: 0.01, // 20 periods
            stale_after_periods: 5,
            ..SafetyConfig::default()
        }
    }

    fn at(z: f64) -> State {
        State {
            z,
            ..State::default()
        }
    }

    fn tick(s: &mut Safety, fresh: bool, armed: bool) -> Output {
        s.tick(Input {
            fresh_valid: fresh,
            vehicle_armed: armed,
            state: at(0.45),
            ..Input::default()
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
        let mut s = Safety::new(&cfg(), TS, 0.03, G);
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
    fn arm_retries_are_bounded_and_a_refusal_stops_them() {
        let mut c = cfg();
        c.arm_max_attempts = 3;
        let mut s = Safety::new(&c, TS, 0.03, G);
        let mut requests = 0;
        let mut gave_up = None;
        for i in 0..20_000 {
            let o = tick(&mut s, true, false);
            requests += (o.arm_request == Some(true)) as u32;
            if o.event == Event::ArmGaveUp {
                gave_up = Some(i);
                assert_eq!(o.arm_request, Some(false));
            }
        }
        assert_eq!(requests, 3);
        assert!(gave_up.is_some());
        assert_eq!(s.mode(), Mode::Held);

        // A DENIED answer: no more requests at all.
        let mut s = Safety::new(&cfg(), TS, 0.03, G);
        while tick(&mut s, true, false).arm_request != Some(true) {}
        let o = s.tick(Input {
            fresh_valid: true,
            arm_refused: Some(2),
            ..Input::default()
        });
        assert_eq!((o.mode, o.event), (Mode::Held, Event::ArmDenied));
        for _ in 0..10_000 {
            assert_eq!(tick(&mut s, true, false).arm_request, None);
        }
        assert_eq!(s.counts().arm_refusals, 1);
    }

    #[test]
    fn a_vehicle_disarm_holds_the_motors_until_an_operator_rearms() {
        let mut s = Safety::new(&cfg(), TS, 0.03, G);
        fly(&mut s);
        let o = tick(&mut s, true, false);
        assert_eq!((o.mode, o.event), (Mode::Held, Event::VehicleDisarmed));
        // A healthy stream for a long time: no arm request, motors off.
        for _ in 0..20_000 {
            let o = tick(&mut s, true, false);
            assert_eq!(
                (o.mode, o.action, o.arm_request),
                (Mode::Held, Action::MotorsOff, None)
            );
        }
        let o = s.tick(Input {
            fresh_valid: true,
            operator: Some(OperatorCommand::Rearm),
            ..Input::default()
        });
        assert_eq!((o.mode, o.event), (Mode::Waiting, Event::OperatorRearm));
        // And then the whole healthy period again before the arm request.
        let mut n = 0;
        while tick(&mut s, true, false).arm_request != Some(true) {
            n += 1;
        }
        assert_eq!(n, 19);
        assert_eq!(s.counts().vehicle_disarms, 1);
    }

    #[test]
    fn gcs_kill_cuts_at_once_and_gcs_disarm_lands_first() {
        let mut s = Safety::new(&cfg(), TS, 0.03, G);
        fly(&mut s);
        let kill = |s: &mut Safety, cmd| {
            s.tick(Input {
                fresh_valid: true,
                vehicle_armed: true,
                operator: Some(cmd),
                state: at(0.45),
                ..Input::default()
            })
        };
        let o = kill(&mut s, OperatorCommand::Kill);
        assert_eq!(
            (o.mode, o.action, o.arm_request),
            (Mode::Held, Action::MotorsOff, Some(false))
        );
        assert_eq!(o.operator_accepted, Some(true));

        let mut s = Safety::new(&cfg(), TS, 0.03, G);
        fly(&mut s);
        let o = kill(&mut s, OperatorCommand::Disarm);
        assert_eq!(o.event, Event::GcsLand);
        assert_eq!(o.action, Action::Descend([0.0, 0.0, -0.5, 0.0]));
        assert_eq!(s.counts().failsafes, 0);
    }

    #[test]
    fn closed_loop_descent_follows_the_rate_to_the_ground_then_cuts() {
        let mut s = Safety::new(&cfg(), TS, 0.03, G);
        fly(&mut s);
        // A sample outside the envelope (z = 1e6) starts the failsafe …
        let o = s.tick(Input {
            violation: Some(Violation::Position),
            vehicle_armed: true,
            state: at(3.25),
            ..Input::default()
        });
        assert!(matches!(o.mode, Mode::Failsafe(_)));
        assert_eq!(o.event, Event::FailsafeEnvelope);
        // … and with valid samples again, the descent asks for 0.5 m/s down until landed.
        let mut z = 3.25;
        let mut cut_at = None;
        for i in 0..40_000 {
            let o = s.tick(Input {
                fresh_valid: true,
                vehicle_armed: true,
                state: State {
                    z,
                    vz: -0.5,
                    ..State::default()
                },
                ..Input::default()
            });
            match o.action {
                Action::Descend([_, _, vz, _]) => {
                    assert_eq!(vz, -0.5);
                    z += vz * TS; // a vehicle that tracks perfectly, without a ground
                }
                Action::MotorsOff => {
                    assert_eq!(o.arm_request, Some(false));
                    assert_eq!(o.event, Event::Landed);
                    cut_at = Some(i);
                    break;
                }
                a => panic!("{a:?}"),
            }
        }
        // Cut 5 cm below the ground: (3.25 + 0.05) / 0.5 s.
        let t = cut_at.unwrap() as f64 * TS;
        assert!((t - 6.6).abs() < 2.0 * TS, "landed after {t} s");
        // On a real ground the vehicle stops: landed at rest within 5 cm.
        let o = s.tick(Input::default());
        assert_eq!(o.action, Action::MotorsOff);
    }

    #[test]
    fn open_loop_descent_lasts_as_long_as_the_last_altitude_needs() {
        let mut s = Safety::new(&cfg(), TS, 0.03, G);
        fly(&mut s);
        let mut equal_periods = 0;
        let mut hover_periods = 0;
        for _ in 0..100_000 {
            let o = s.tick(Input {
                vehicle_armed: true,
                state: at(3.25),
                ..Input::default()
            });
            match o.action {
                Action::Equal(u) if u < 0.03 => equal_periods += 1,
                Action::Equal(_) => hover_periods += 1,
                Action::Control => {}
                Action::MotorsOff => break,
                a => panic!("{a:?}"),
            }
        }
        // a = g·0.05: 0.5 m/s after 1.02 s (0.255 m), then 2.995 m at 0.5 m/s + 0.5 s margin.
        let t_a = 0.5 / (G * 0.05);
        let t_b = (3.25 - 0.25 * t_a) / 0.5 + 0.5;
        assert!(
            (equal_periods as f64 * TS - t_a).abs() < 1e-3,
            "{equal_periods}"
        );
        assert!(
            (hover_periods as f64 * TS - t_b).abs() < 1e-3,
            "{hover_periods}"
        );
    }

    #[test]
    fn a_tilt_beyond_the_envelope_cuts() {
        let mut s = Safety::new(&cfg(), TS, 0.03, G);
        fly(&mut s);
        let o = s.tick(Input {
            violation: Some(Violation::Tilt),
            vehicle_armed: true,
            state: at(1.0),
            ..Input::default()
        });
        assert_eq!(
            (o.event, o.action, o.arm_request),
            (Event::FailsafeTilt, Action::MotorsOff, Some(false))
        );
    }

    #[test]
    fn a_failed_controller_descends_open_loop_and_never_recovers() {
        let mut c = cfg();
        c.recovery = Recovery::Resume;
        let mut s = Safety::new(&c, TS, 0.03, G);
        fly(&mut s);
        let o = s.tick(Input {
            fresh_valid: true,
            vehicle_armed: true,
            controller_failed: true,
            state: at(1.0),
            ..Input::default()
        });
        assert!(matches!(o.mode, Mode::Failsafe(_)));
        assert_eq!(o.event, Event::FailsafeController);
        // Open loop although the state is valid: the controller is stepped no more.
        assert_eq!(o.action, Action::Equal(0.95 * 0.03));
        assert_eq!(s.counts().failsafes, 1);
        for _ in 0..10_000 {
            let o = tick(&mut s, true, true);
            assert!(matches!(o.mode, Mode::Failsafe(_)), "recovered");
            assert!(!matches!(o.action, Action::Control | Action::Descend(_)));
        }
    }

    #[test]
    fn a_controller_failing_in_a_descent_turns_it_open_loop() {
        let mut s = Safety::new(&cfg(), TS, 0.03, G);
        fly(&mut s);
        let o = s.tick(Input {
            violation: Some(Violation::Position),
            vehicle_armed: true,
            state: at(1.0),
            ..Input::default()
        });
        assert_eq!(o.event, Event::FailsafeEnvelope);
        assert!(matches!(
            tick(&mut s, true, true).action,
            Action::Descend(_)
        ));
        let o = s.tick(Input {
            fresh_valid: true,
            vehicle_armed: true,
            controller_failed: true,
            state: at(1.0),
            ..Input::default()
        });
        assert_eq!(o.event, Event::FailsafeController);
        assert!(matches!(o.action, Action::Equal(_)));
    }

    #[test]
    fn stall_descends_then_cuts_and_latches() {
        let mut s = Safety::new(&cfg(), TS, 0.03, G);
        fly(&mut s);
        for _ in 0..5 {
            assert_eq!(tick(&mut s, false, true).action, Action::Control);
        }
        let o = tick(&mut s, false, true);
        assert!(matches!(o.mode, Mode::Failsafe(_)));
        assert_eq!(o.action, Action::Equal(0.95 * 0.03));
        assert_eq!(s.counts().failsafes, 1);
        let mut disarms = 0;
        let mut off = 0;
        for _ in 1..20_000 {
            let o = tick(&mut s, false, true);
            disarms += (o.arm_request == Some(false)) as u32;
            off += (o.action == Action::MotorsOff) as u32;
        }
        assert_eq!(disarms, 1);
        assert!(off > 10_000);
        // Latch: a healthy stream does not bring control back, nor does a re-arm.
        for _ in 0..10_000 {
            assert!(matches!(tick(&mut s, true, false).mode, Mode::Failsafe(_)));
        }
        let o = s.tick(Input {
            fresh_valid: true,
            operator: Some(OperatorCommand::Rearm),
            ..Input::default()
        });
        assert!(matches!(o.mode, Mode::Failsafe(_)));
        assert_eq!(o.operator_accepted, Some(false));
    }

    #[test]
    fn resume_after_a_stall_once_healthy_again() {
        let mut c = cfg();
        c.recovery = Recovery::Resume;
        c.recover_after_healthy_s = 0.05; // 100 periods
        let mut s = Safety::new(&c, TS, 0.03, G);
        fly(&mut s);
        for _ in 0..50 {
            tick(&mut s, false, true);
        }
        assert!(matches!(s.mode(), Mode::Failsafe(_)));
        for i in 0..100 {
            let o = tick(&mut s, true, true);
            if i < 99 {
                assert!(matches!(o.mode, Mode::Failsafe(_)), "{i}");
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
        let mut s = Safety::new(&c, TS, 0.03, G);
        fly(&mut s);
        for _ in 0..6 {
            tick(&mut s, false, true);
        }
        let o = tick(&mut s, false, true);
        assert!(matches!(o.mode, Mode::Failsafe(_)));
        assert_eq!(o.action, Action::MotorsOff);
        for _ in 0..=(c.recover_after_healthy_s / TS) as usize {
            tick(&mut s, true, false);
        }
        assert_eq!(s.mode(), Mode::Waiting);
        fly(&mut s);
    }

    #[test]
    fn lockstep_timeout_is_stale_at_once() {
        let mut s = Safety::new(&cfg(), TS, 0.03, G);
        fly(&mut s);
        let o = s.tick(Input {
            timed_out: true,
            vehicle_armed: true,
            ..Input::default()
        });
        assert!(matches!(o.mode, Mode::Failsafe(_)));
    }

    #[test]
    fn an_arm_check_refusal_sends_no_arm_request_and_is_told_once() {
        let mut s = Safety::new(&cfg(), TS, 0.03, G);
        let input = Input {
            fresh_valid: true,
            state: at(0.45),
            ..Input::default()
        };
        let mut checks = 0;
        let o = loop {
            let o = s.step(input, || {
                checks += 1;
                Err("too slow".into())
            });
            if o.event == Event::ArmRequested {
                break o;
            }
        };
        assert_eq!(checks, 1);
        assert_eq!((o.arm_request, o.action), (None, Action::MotorsOff));
        assert_eq!(s.counts().arm_refusals, 1);
        assert_eq!(s.take_refusal().as_deref(), Some("too slow"));
        assert_eq!(s.take_refusal(), None);
    }
}
