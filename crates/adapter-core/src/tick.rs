//! The decisions of one period of the loop, without its I/O: taking a sample (NaN/∞ and the
//! envelope), the safety step, the controller step and the motor command, the link's round
//! trip and the delay the controller is designed for, and the period's log record. The runner
//! (mac-adapter's `flight_loop`) reads the vehicle, passes what it brought here, writes the
//! command and queues the record; nothing here allocates, except the one redesign of the
//! controller for a measured delay at the first arm, before any motor turns, and the copy of a
//! failed controller's message, once. The controller is any [`FlightController`]: the linked
//! core, or a controller FMU (mac-adapter-fmu).

use crate::config::AdapterConfig;
use crate::controller::FlightController;
use crate::envelope::{self, Violation};
use crate::link_delay::LinkDelay;
use crate::log_record::LogRecord;
use crate::safety::{descent, Action, Counts, Event, Input, Mode, Output, Safety, State};
use crate::vehicle::{Command, OperatorCommand, ReadOutcome};
use mixing_adaptive::config::ReferenceSource;
use mixing_adaptive::{Controller, Measurements, References};

use mixing_adaptive::config::DELAY_MARGIN_SCAN as MARGIN_SCAN;

/// The link's round trip as the run saw it ([`crate::link_delay`]).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct LinkDelayReport {
    /// The round trip measured before arming (the configured percentile), s.
    pub round_trip_s: Option<f64>,
    /// Samples of command delay the flying controller was designed for.
    pub design_samples: usize,
    pub probes: u64,
    pub replies: u64,
    /// Replies in flight later than the design stands.
    pub late_replies: u64,
    pub longest_in_flight_s: f64,
}

/// The link's round trip (probes, replies) and the design delay decided at the first arm.
struct DelayDesign {
    link: LinkDelay,
    /// The most delay the flying design stands, samples (computed with the design, not in a
    /// tick: it allocates).
    margin: usize,
    probes_answered: bool,
    last_round_trip: f64,
    report: LinkDelayReport,
    designed_for_link: bool,
}

impl DelayDesign {
    /// Decides the delay the controller flies with from the round trip measured while
    /// waiting (`link_delay`). At the first arm with "auto" the controller is designed for it:
    /// the one period of a run that allocates, before any motor turns. Later arms keep that
    /// design and only check the link against it. `Err`: the refusal, with the numbers.
    fn for_the_link<C: FlightController>(
        &mut self,
        cfg: &AdapterConfig,
        ts: f64,
        ctrl: &mut C,
    ) -> Result<(), String> {
        let configured = cfg.configured_delay_samples().map_err(|e| e.to_string())?;
        let configured =
            configured.or(self.designed_for_link.then_some(self.report.design_samples));
        let configured = configured.map(|d| (d, self.margin));
        let decision = self.link.decide(configured, self.probes_answered)?;
        let d = decision.design_samples;
        if d != ctrl.delay_samples() {
            ctrl.redesign(cfg, d).map_err(|e| {
                format!(
                    "the design for the measured command delay of {d} samples ({:.1} ms) is \
                     refused: {e}",
                    1e3 * d as f64 * ts
                )
            })?;
            self.margin = ctrl.delay_margin_samples(MARGIN_SCAN);
        }
        self.designed_for_link = true;
        self.link.fly_with(self.margin);
        self.report.round_trip_s = decision.round_trip;
        self.report.design_samples = d;
        Ok(())
    }
}

/// What one period's read brought.
#[derive(Debug, Clone, Copy, Default)]
pub struct Reading {
    /// Something arrived (used or not).
    pub fresh: bool,
    /// A new sample that passed the checks: it is now the state the controller sees.
    pub fresh_valid: bool,
    /// The vehicle's running count of accepted samples, with that sample.
    pub produced: u64,
    /// Lockstep: the wait ended without a sample.
    pub timed_out: bool,
    pub violation: Option<Violation>,
}

/// What the vehicle link says besides the sample, for the safety step.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct LinkInput {
    /// An operator's command (from the link, or the operator's re-arm).
    pub operator: Option<OperatorCommand>,
    /// The vehicle reports itself armed.
    pub vehicle_armed: bool,
    /// The vehicle refused an arm request (its result code).
    pub arm_refused: Option<u8>,
}

/// What a period timed and sent, for its log record.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Timing {
    /// Late start of the period, ns.
    pub lateness_ns: i64,
    /// The period's work, ns.
    pub compute_ns: i64,
}

/// Everything the decisions carry from one period to the next; built once, before the first
/// period, so a period only reads and writes fields. `C`: the controller flown (the linked
/// core unless a controller FMU is flown).
pub struct Tick<C = Controller> {
    cfg: AdapterConfig,
    ctrl: C,
    safety: Safety,
    ts: f64,
    /// The square (controller time) or the hold point is the reference.
    square: bool,
    hold: References,
    /// The last valid state and its vehicle time.
    meas: Measurements,
    sample_time: u64,
    /// Samples dropped for a NaN/∞.
    bad: u64,
    /// Periods flown under the controller.
    flight: u64,
    /// The link's round trip and the delay the controller is designed for.
    delay: DelayDesign,
    /// The controller failed (the next safety step enters the failsafe), and its message.
    fault: Option<String>,
    /// A failure is pending for the next safety step.
    fault_pending: bool,
}

impl<C: FlightController> Tick<C> {
    /// The decisions of a valid configuration's parts ([`crate::config::ValidConfig::into_parts`]):
    /// the controller designed for `designed` samples of delay (0 for "auto" until the link is
    /// measured before the first arm).
    pub fn new(cfg: AdapterConfig, ctrl: C, designed: usize) -> Self {
        let ts = cfg.sample_period();
        let margin = ctrl.delay_margin_samples(MARGIN_SCAN);
        let vp = &cfg.controller.vehicle;
        let h = cfg.reference;
        Tick {
            ctrl,
            safety: Safety::new(&cfg.safety, ts, vp.hover_pwm(), vp.g),
            ts,
            square: cfg.controller.reference == ReferenceSource::PaperSquare,
            hold: References {
                x: h.x,
                y: h.y,
                z: h.z,
                psi: h.psi,
                ..References::default()
            },
            meas: Measurements::default(),
            sample_time: 0,
            bad: 0,
            flight: 0,
            delay: DelayDesign {
                link: LinkDelay::new(&cfg.delay, ts),
                margin,
                probes_answered: false,
                last_round_trip: 0.0,
                report: LinkDelayReport {
                    design_samples: designed,
                    ..LinkDelayReport::default()
                },
                designed_for_link: false,
            },
            fault: None,
            fault_pending: false,
            cfg,
        }
    }

    pub fn config(&self) -> &AdapterConfig {
        &self.cfg
    }

    /// The sample period, s.
    pub fn sample_period(&self) -> f64 {
        self.ts
    }

    pub fn controller(&self) -> &C {
        &self.ctrl
    }

    /// Takes what a read brought. NaN/∞ never reaches the controller: such a sample is
    /// dropped and counts as missing; so does a sample outside the envelope. `produced`
    /// gives the vehicle's count of accepted samples (asked only for a sample that is used);
    /// `timeout`: a read with nothing new is a lockstep timeout.
    pub fn take_sample(
        &mut self,
        outcome: ReadOutcome,
        produced: impl FnOnce() -> u64,
        timeout: bool,
    ) -> Reading {
        let mut r = Reading::default();
        match outcome {
            ReadOutcome::New(s) => {
                r.fresh = true;
                if s.measurements.first_non_finite().is_some() {
                    self.bad += 1;
                } else if let Some(v) = envelope::check(&self.cfg.envelope, &s.measurements) {
                    r.violation = Some(v);
                } else {
                    self.meas = s.measurements;
                    self.sample_time = s.time_usec;
                    r.produced = produced();
                    r.fresh_valid = true;
                }
            }
            ReadOutcome::Unusable => {}
            ReadOutcome::Nothing => r.timed_out = timeout,
        }
        r
    }

    /// A reply to a round-trip probe arrived: `rtt`, s.
    pub fn round_trip(&mut self, rtt: f64) {
        let flying = matches!(self.safety.mode(), Mode::Flying);
        self.delay.link.reply(rtt, flying);
        self.delay.last_round_trip = rtt;
    }

    /// Advances the safety state machine with this period's reading and what the link says.
    /// Arming is refused on a link slower than the design stands, or one "auto" cannot
    /// measure; at the first arm with "auto" the controller is designed for the measured delay.
    pub fn safety_step(&mut self, r: &Reading, link: LinkInput) -> Output {
        let m = &self.meas;
        let input = Input {
            fresh_valid: r.fresh_valid,
            sample_time_usec: self.sample_time,
            samples_produced: r.produced,
            timed_out: r.timed_out,
            vehicle_armed: link.vehicle_armed,
            violation: r.violation,
            operator: link.operator,
            arm_refused: link.arm_refused,
            link_too_slow: self.delay.link.too_slow(),
            controller_failed: std::mem::take(&mut self.fault_pending),
            state: State {
                x: m.x,
                y: m.y,
                z: m.z,
                psi: m.psi,
                vz: m.vz,
            },
        };
        self.safety.step(input, || {
            self.delay.for_the_link(&self.cfg, self.ts, &mut self.ctrl)
        })
    }

    /// The motor command for the safety's action (stepping the controller when it acts), and
    /// the reference it followed.
    pub fn command(&mut self, out: &Output) -> (Command, References) {
        let given = if self.square {
            self.cfg.controller.square.sample(self.ctrl.time())
        } else {
            self.hold
        };
        match out.action {
            Action::Control => {
                self.flight += 1;
                let pwm = self.controlled(&given, None);
                (pwm, given)
            }
            Action::Descend([x, y, vz, psi]) => {
                // The controller keeps x, y, ψ and the attitude (its altitude error is held at
                // zero); the collective is a speed loop around hover, so the rate is the one set.
                let r = References {
                    x,
                    y,
                    z: self.meas.z,
                    psi,
                    ..References::default()
                };
                let hover = self.cfg.controller.vehicle.hover_pwm();
                let u_z = descent::collective(hover, vz, self.meas.vz);
                // The descent's collective is what acts: the controller's delay line and
                // actuator model must know it.
                let pwm = self.controlled(&r, Some(u_z));
                (pwm, r)
            }
            Action::Equal(u) => (Command::Pwm([u; 4]), given),
            Action::MotorsOff => (Command::MotorsOff, given),
        }
    }

    /// The controller's command for reference `r` (`collective`: the descent's). A failed
    /// step sends hover PWM on all four rotors this one period (the open-loop descent's
    /// start) and takes its message; the next safety step enters the failsafe.
    fn controlled(&mut self, r: &References, collective: Option<f64>) -> Command {
        match self.ctrl.step(&self.meas, r, collective) {
            Ok(o) => Command::Pwm(o.pwm),
            Err(why) => {
                if self.fault.is_none() {
                    self.fault = Some(why.to_owned());
                }
                self.fault_pending = true;
                Command::Pwm([self.cfg.controller.vehicle.hover_pwm(); 4])
            }
        }
    }

    /// The controller's failure, if it failed (its message, as it gave it).
    pub fn controller_fault(&self) -> Option<&str> {
        self.fault.as_deref()
    }

    /// Whether a round-trip probe is due this period (the safety's output says if flying).
    pub fn probe_due(&mut self, out: &Output) -> bool {
        self.delay.link.probe_due(matches!(out.mode, Mode::Flying))
    }

    /// A probe was sent; `answered`: the vehicle answers probes.
    pub fn probe_sent(&mut self, answered: bool) {
        self.delay.probes_answered |= answered;
    }

    /// The log record of period `k` at loop time `t`: `t_ctrl` is the controller's time
    /// before its step, `pwm_sent` what the vehicle was sent.
    #[allow(clippy::too_many_arguments)]
    pub fn record(
        &self,
        k: u64,
        t: f64,
        t_ctrl: f64,
        out: &Output,
        reading: &Reading,
        timing: Timing,
        reference: References,
        pwm_sent: [f64; 4],
    ) -> LogRecord {
        LogRecord {
            k,
            t,
            t_ctrl,
            mode: out.mode,
            fresh: reading.fresh,
            stale_periods: out.stale_periods,
            sample_time_usec: self.sample_time,
            lateness_us: timing.lateness_ns as f32 * 1e-3,
            compute_us: timing.compute_ns as f32 * 1e-3,
            measured: self.meas,
            reference,
            output: *self.ctrl.output(),
            pwm_sent,
            event: out.event,
            arm_request: out.arm_request,
            round_trip_ms: (1e3 * self.delay.last_round_trip) as f32,
        }
    }

    /// A final record (mode Shutdown) of period `k` at loop time `t`.
    pub fn final_record(
        &self,
        k: u64,
        t: f64,
        event: Event,
        arm_request: Option<bool>,
        pwm_sent: [f64; 4],
    ) -> LogRecord {
        LogRecord {
            k,
            t,
            t_ctrl: self.ctrl.time(),
            mode: Mode::Shutdown,
            sample_time_usec: self.sample_time,
            measured: self.meas,
            output: *self.ctrl.output(),
            pwm_sent,
            event,
            arm_request,
            ..LogRecord::default()
        }
    }

    /// Why the safety refused an arm of its own, once.
    pub fn take_refusal(&mut self) -> Option<String> {
        self.safety.take_refusal()
    }

    pub fn mode(&self) -> Mode {
        self.safety.mode()
    }

    pub fn safety_counts(&self) -> Counts {
        self.safety.counts()
    }

    /// Periods flown under the controller.
    pub fn flight_periods(&self) -> u64 {
        self.flight
    }

    /// Samples dropped for a NaN/∞ (those the vehicle dropped are its own count).
    pub fn bad_samples(&self) -> u64 {
        self.bad
    }

    /// The link's round trip as the run saw it so far.
    pub fn link_delay(&self) -> LinkDelayReport {
        LinkDelayReport {
            probes: self.delay.link.probes,
            replies: self.delay.link.replies,
            late_replies: self.delay.link.late_replies,
            longest_in_flight_s: self.delay.link.longest_in_flight,
            ..self.delay.report
        }
    }
}
