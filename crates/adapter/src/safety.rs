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
//! Failsafe `descend`: while the state is valid, the controller holds x, y, ψ and the attitude
//! while the collective descends at `descend_rate_mps` (closed loop on the measured vertical
//! speed) to the ground; landed → cut. With the state
//! lost, open-loop equal PWM: below hover until falling at `descend_rate_mps`, then hover PWM
//! for the time the last known altitude takes at that rate (+ a margin), then cut. `cut`, and a
//! tilt beyond the envelope, cut at once. Every cut sends one disarm request.
//! GCS disarm in flight: the same closed-loop landing, then Held; GCS kill: cut now, Held.
//! Recovery after a stall: `latch` stays in Failsafe until restart; `resume` waits until the
//! stream has been healthy for `recover_after_healthy_s`, then returns to Flying if the vehicle
//! is still armed and was not cut, or to Waiting (the arming sequence) if it was.

use crate::config::{FailsafeAction, Recovery, SafetyConfig};
use crate::envelope::Violation;
use crate::vehicle::OperatorCommand;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[repr(u8)]
pub enum Mode {
    Waiting = 0,
    Arming = 1,
    Flying = 2,
    Failsafe = 3,
    /// Motors off until an operator re-arms.
    Held = 4,
    /// The final rows of the log: motors zero, then disarm.
    Shutdown = 5,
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

/// A transition worth telling the operator (logged in the `event` column, printed by the
/// log writer).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[repr(u8)]
pub enum Event {
    None = 0,
    ArmRequested = 1,
    Armed = 2,
    VehicleDisarmed = 3,
    FailsafeStale = 4,
    FailsafeEnvelope = 5,
    FailsafeTilt = 6,
    GcsLand = 7,
    GcsKill = 8,
    OperatorRearm = 9,
    ArmDenied = 10,
    ArmGaveUp = 11,
    OpenLoopDescent = 12,
    Landed = 13,
    DescentEnded = 14,
    Recovered = 15,
    ShutdownZero = 16,
    ShutdownDisarm = 17,
    RearmRefused = 18,
    FailsafeRoundTrip = 19,
}

impl Event {
    pub fn text(code: u8) -> &'static str {
        match code {
            1 => "stream healthy: arm requested",
            2 => "vehicle armed: flying",
            3 => "vehicle disarmed in flight: motors off until an operator re-arms (SIGUSR1 or GCS arm)",
            4 => "failsafe: stream stale",
            5 => "failsafe: state outside the flight envelope",
            6 => "failsafe: tilt beyond the envelope, motors cut",
            7 => "GCS disarm: landing, then disarm",
            8 => "GCS kill (or a GCS disarm before flight): motors off until an operator re-arms",
            9 => "operator re-arm: arming sequence again",
            10 => "arm refused by the vehicle: motors off until an operator re-arms",
            11 => "no arm confirmation after safety.arm_max_attempts requests: motors off until an operator re-arms",
            12 => "state lost: open-loop descent",
            13 => "landed: motors cut",
            14 => "descent time over: motors cut",
            15 => "stream healthy again: control resumed",
            16 => "shutdown: motors zero",
            17 => "shutdown: disarm",
            18 => "re-arm refused: the failsafe is latched until restart",
            19 => "failsafe: the link's round trip is longer than the design stands",
            _ => "",
        }
    }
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

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Cause {
    Stream,
    Envelope,
    Gcs,
    Link,
}

/// Open-loop descent plan, in periods from its start.
#[derive(Debug, Clone, Copy)]
struct OpenLoop {
    start: u64,
    accelerate: u64,
    end: u64,
}

pub struct Safety {
    cfg: SafetyConfig,
    ts: f64,
    hover_pwm: f64,
    g: f64,
    mode: Mode,
    k: u64,
    since_valid: u32,
    ever_valid: bool,
    /// The last sample was outside the envelope (cleared by the next valid one).
    violating: bool,
    healthy: u64,
    last_arm_request: u64,
    arm_attempts: u32,
    cause: Cause,
    disarm_sent: bool,
    cut: bool,
    /// Closed-loop descent: start period and altitude of the ramp, and the held x, y, ψ.
    ramp: Option<(u64, f64)>,
    hold: [f64; 3],
    open_loop: Option<OpenLoop>,
    pub failsafes: u32,
    /// Times the vehicle disarmed on its own while flying.
    pub vehicle_disarms: u32,
    pub envelope_violations: u64,
    pub operator_commands: u32,
    pub arm_refusals: u32,
}

impl Safety {
    /// `g`: gravity of the controller's vehicle model (plans the open-loop descent).
    pub fn new(cfg: &SafetyConfig, ts: f64, hover_pwm: f64, g: f64) -> Self {
        Safety {
            cfg: cfg.clone(),
            ts,
            hover_pwm,
            g,
            mode: Mode::Waiting,
            k: 0,
            since_valid: 0,
            ever_valid: false,
            violating: false,
            healthy: 0,
            last_arm_request: 0,
            arm_attempts: 0,
            cause: Cause::Stream,
            disarm_sent: false,
            cut: false,
            ramp: None,
            hold: [0.0; 3],
            open_loop: None,
            failsafes: 0,
            vehicle_disarms: 0,
            envelope_violations: 0,
            operator_commands: 0,
            arm_refusals: 0,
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
            self.violating = false;
        } else if input.timed_out {
            self.since_valid = self.since_valid.max(n).saturating_add(1);
        } else {
            self.since_valid = self.since_valid.saturating_add(1);
        }
        if input.violation.is_some() {
            self.violating = true;
            self.envelope_violations += 1;
        }
        if input.operator.is_some() {
            self.operator_commands += 1;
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
            Mode::Failsafe => self.failsafe(&input, stale, &mut out),
            Mode::Held | Mode::Shutdown => {
                if input.operator == Some(OperatorCommand::Rearm) {
                    self.mode = Mode::Waiting;
                    self.healthy = 0;
                    out.event = Event::OperatorRearm;
                }
            }
        }
        out.mode = self.mode;
        out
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
            self.arm_refusals += 1;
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
        match input.operator {
            Some(OperatorCommand::Kill) => return self.hold_motors(out, Event::GcsKill),
            Some(OperatorCommand::Disarm) => {
                self.enter_failsafe(Cause::Gcs, input);
                out.event = Event::GcsLand;
                let mut ignored = Event::None;
                out.action = self.descend(input, stale, &mut out.arm_request, &mut ignored);
                return;
            }
            _ => {}
        }
        if stale {
            self.enter_failsafe(Cause::Stream, input);
            out.event = Event::FailsafeStale;
        } else if let Some(v) = input.violation {
            self.enter_failsafe(Cause::Envelope, input);
            out.event = Event::FailsafeEnvelope;
            if v == Violation::Tilt {
                self.cut = true;
                out.event = Event::FailsafeTilt;
            }
        } else if !input.vehicle_armed {
            self.vehicle_disarms += 1;
            return self.hold_motors(out, Event::VehicleDisarmed);
        } else if input.link_too_slow {
            self.enter_failsafe(Cause::Link, input);
            out.event = Event::FailsafeRoundTrip;
        } else {
            out.action = Action::Control;
            return;
        }
        let mut ignored = Event::None;
        out.action = self.descend(input, stale, &mut out.arm_request, &mut ignored);
    }

    fn failsafe(&mut self, input: &Input, stale: bool, out: &mut Output) {
        match input.operator {
            Some(OperatorCommand::Kill) => {
                self.cut = true;
                out.event = Event::GcsKill;
            }
            Some(OperatorCommand::Rearm) => {
                out.operator_accepted = Some(false);
                out.event = Event::RearmRefused;
            }
            _ => {}
        }
        let recovered = self.cfg.recovery == Recovery::Resume
            && self.cause != Cause::Gcs
            && !stale
            && !self.violating
            && !input.link_too_slow
            && self.healthy >= self.periods(self.cfg.recover_after_healthy_s).max(1);
        if recovered && input.vehicle_armed && !self.disarm_sent {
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
        out.action = self.descend(input, stale, &mut out.arm_request, &mut out.event);
        if self.cause == Cause::Gcs && self.disarm_sent {
            self.mode = Mode::Held;
        }
    }

    fn enter_failsafe(&mut self, cause: Cause, input: &Input) {
        self.mode = Mode::Failsafe;
        self.cause = cause;
        self.disarm_sent = false;
        self.cut = self.cfg.failsafe == FailsafeAction::Cut;
        self.ramp = None;
        self.open_loop = None;
        self.hold = [input.state.x, input.state.y, input.state.psi];
        if cause != Cause::Gcs {
            self.failsafes += 1;
        }
    }

    /// The descent (or the cut) for this period.
    fn descend(
        &mut self,
        input: &Input,
        stale: bool,
        arm_request: &mut Option<bool>,
        event: &mut Event,
    ) -> Action {
        if !self.cut {
            let action = if !stale && !self.violating {
                self.closed_loop(input, event)
            } else {
                self.open_loop(input, event)
            };
            if let Some(a) = action {
                return a;
            }
            self.cut = true;
        }
        if !self.disarm_sent {
            self.disarm_sent = true;
            *arm_request = Some(false);
        }
        Action::MotorsOff
    }

    fn closed_loop(&mut self, input: &Input, event: &mut Event) -> Option<Action> {
        self.open_loop = None;
        let s = input.state;
        let (k0, z0) = *self.ramp.get_or_insert((self.k, s.z));
        let t = (self.k - k0) as f64 * self.ts;
        let (ground, h) = (self.cfg.ground_z, self.cfg.landed_height_m);
        let rate = self.cfg.descend_rate_mps;
        // On the ground at rest; or below it (a simulated plant without a ground).
        let landed = (s.z <= ground + h && s.vz.abs() <= 0.2 * rate) || s.z < ground - h;
        // Bound: twice the descent's time plus settling, so a vehicle that cannot get down
        // is cut all the same.
        let overdue = t > 2.0 * (z0 - ground).max(0.0) / rate + 5.0;
        if landed || overdue {
            *event = if landed {
                Event::Landed
            } else {
                Event::DescentEnded
            };
            return None;
        }
        let [x, y, psi] = self.hold;
        Some(Action::Descend([x, y, -rate, psi]))
    }

    fn open_loop(&mut self, input: &Input, event: &mut Event) -> Option<Action> {
        self.ramp = None;
        if self.open_loop.is_none() {
            *event = Event::OpenLoopDescent;
            self.open_loop = Some(self.plan(input.state));
        }
        let p = self.open_loop?;
        let elapsed = self.k - p.start;
        if elapsed < p.accelerate {
            Some(Action::Equal(
                self.cfg.descend_pwm_fraction * self.hover_pwm,
            ))
        } else if elapsed < p.end {
            Some(Action::Equal(self.hover_pwm))
        } else {
            *event = Event::DescentEnded;
            None
        }
    }

    /// Open loop from the last known height h and vertical speed: below-hover PWM speeds the
    /// fall up to the descent rate at a = g·(1 − fraction), hover PWM then holds that speed
    /// until h is covered; 0.5 s margin at hover for the estimate's error, then cut.
    fn plan(&self, s: State) -> OpenLoop {
        let h = (s.z - self.cfg.ground_z).max(0.0);
        let v0 = -s.vz; // downward speed
        let vd = self.cfg.descend_rate_mps;
        let a = self.g * (1.0 - self.cfg.descend_pwm_fraction);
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
        let accelerate = self.periods(t_a);
        OpenLoop {
            start: self.k,
            accelerate,
            end: accelerate + self.periods(t_b + 0.5),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const TS: f64 = 5e-4;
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
        assert_eq!(s.arm_refusals, 1);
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
        assert_eq!(s.vehicle_disarms, 1);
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
        assert_eq!(s.failsafes, 0);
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
        assert_eq!((o.mode, o.event), (Mode::Failsafe, Event::FailsafeEnvelope));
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
    fn stall_descends_then_cuts_and_latches() {
        let mut s = Safety::new(&cfg(), TS, 0.03, G);
        fly(&mut s);
        for _ in 0..5 {
            assert_eq!(tick(&mut s, false, true).action, Action::Control);
        }
        let o = tick(&mut s, false, true);
        assert_eq!(o.mode, Mode::Failsafe);
        assert_eq!(o.action, Action::Equal(0.95 * 0.03));
        assert_eq!(s.failsafes, 1);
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
            assert_eq!(tick(&mut s, true, false).mode, Mode::Failsafe);
        }
        let o = s.tick(Input {
            fresh_valid: true,
            operator: Some(OperatorCommand::Rearm),
            ..Input::default()
        });
        assert_eq!((o.mode, o.operator_accepted), (Mode::Failsafe, Some(false)));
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
        let mut s = Safety::new(&c, TS, 0.03, G);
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
        let mut s = Safety::new(&cfg(), TS, 0.03, G);
        fly(&mut s);
        let o = s.tick(Input {
            timed_out: true,
            vehicle_armed: true,
            ..Input::default()
        });
        assert_eq!(o.mode, Mode::Failsafe);
    }
}
