//! The control loop: a loop over one [`FlightLoop::tick`] (read → envelope → safety →
//! controller → write → log), paced by a [`Pacer`] (absolute deadlines in real time, the
//! vehicle's samples in lockstep). Nothing in a tick allocates, locks or touches a file. Every
//! way out (signal, flight done, run limit, an I/O error) goes through the one shutdown: motors
//! zero, disarm, deactivate (each step tried even if an earlier one failed, each logged), then
//! the log is drained.

pub mod clock;
pub mod pacing;
pub mod run_report;
pub mod stats;

use crate::config::{AdapterConfig, Clocking, FieldError, ValidConfig};
use crate::envelope::{self, Violation};
use crate::flight_log::{FlightLog, LogRecord};
use crate::flight_loop::clock::{enter_realtime, now_ns, RealtimeRequest, RealtimeStatus};
use crate::flight_loop::pacing::{Deadlines, Lockstep, Pacer};
use crate::flight_loop::stats::LoopStats;
use crate::link_delay::LinkDelay;
use crate::safety::{descent, Action, Event, Input, Mode, Output, Safety, State};
use crate::vehicle::{
    Command, OperatorCommand, ReadMode, ReadOutcome, Vehicle, VehicleError, VehicleSession,
};
use mixing_adaptive::config::ReferenceSource;
use mixing_adaptive::{Controller, Measurements, References};
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Duration;

pub use crate::flight_loop::run_report::{AdapterError, LinkDelayReport, RunReport, StopReason};

/// How far past its own delay a design's margin is looked for, in samples.
const MARGIN_SCAN: usize = 8;

/// Flags the operator sets from outside the loop (signal handlers).
#[derive(Default)]
pub struct Operator {
    /// Stop: shutdown and exit (SIGINT, SIGTERM).
    pub stop: AtomicBool,
    /// Allow arming again after a disarm (SIGUSR1).
    pub rearm: AtomicBool,
}

/// Runs the adapter until `stop` is set, the flight is done, or the run limit is reached.
/// `on_ready` is called once the vehicle is active and real time is set up (for messages).
pub fn run<V: Vehicle>(
    cfg: &AdapterConfig,
    vehicle: V,
    stop: &AtomicBool,
    on_ready: impl FnOnce(&Option<RealtimeStatus>),
) -> Result<RunReport, AdapterError> {
    let rearm = AtomicBool::new(false);
    run_with(cfg, vehicle, stop, &rearm, on_ready)
}

/// [`run`] with an operator re-arm flag (swapped back to false when taken).
pub fn run_with<V: Vehicle>(
    cfg: &AdapterConfig,
    vehicle: V,
    stop: &AtomicBool,
    rearm: &AtomicBool,
    on_ready: impl FnOnce(&Option<RealtimeStatus>),
) -> Result<RunReport, AdapterError> {
    let valid = cfg.validate().map_err(AdapterError::Config)?;
    run_valid(valid, vehicle, stop, rearm, on_ready)
}

/// [`run_with`] for a configuration validated already: its controller is the one flown.
pub fn run_valid<V: Vehicle>(
    valid: ValidConfig,
    vehicle: V,
    stop: &AtomicBool,
    rearm: &AtomicBool,
    on_ready: impl FnOnce(&Option<RealtimeStatus>),
) -> Result<RunReport, AdapterError> {
    let cfg = valid.config();
    let lockstep = cfg.loop_timing.mode == Clocking::Lockstep;
    let realtime = RealtimeRequest {
        fifo_priority: cfg.realtime.fifo_priority,
        lock_memory: cfg.realtime.lock_memory,
        cpu: cfg.realtime.cpu,
    };
    let (timeout_s, ts) = (cfg.loop_timing.lockstep_timeout_s, cfg.sample_period());
    let mut fl = FlightLoop::new(valid, vehicle, rearm, lockstep)?;
    let rt = (!lockstep).then(|| enter_realtime(&realtime));
    fl.activate()?;
    on_ready(&rt);
    let start = now_ns();
    let (stopped_by, periods) = if lockstep {
        fl.fly(&mut Lockstep::new(timeout_s), stop)
    } else {
        fl.fly(&mut Deadlines::new(ts, start), stop)
    };
    let wall_s = (now_ns() - start) as f64 * 1e-9;
    fl.shutdown(periods, stopped_by, wall_s, rt)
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
    fn for_the_link(
        &mut self,
        cfg: &AdapterConfig,
        ts: f64,
        ctrl: &mut Controller,
    ) -> Result<(), String> {
        let configured = cfg.configured_delay_samples().map_err(|e| e.to_string())?;
        let configured =
            configured.or(self.designed_for_link.then_some(self.report.design_samples));
        let configured = configured.map(|d| (d, self.margin));
        let decision = self.link.decide(configured, self.probes_answered)?;
        let d = decision.design_samples;
        if d != ctrl.design().delay_samples {
            *ctrl = Controller::new(&cfg.controller_for(d)).map_err(|e| {
                format!(
                    "the design for the measured command delay of {d} samples ({:.1} ms) is \
                     refused: controller.{e}",
                    1e3 * d as f64 * ts
                )
            })?;
            self.margin = ctrl.design().delay_margin_samples(MARGIN_SCAN);
        }
        self.designed_for_link = true;
        self.link.fly_with(self.margin);
        self.report.round_trip_s = decision.round_trip;
        self.report.design_samples = d;
        Ok(())
    }
}

/// What one period's read brought.
#[derive(Default)]
struct Reading {
    /// Something arrived (used or not).
    fresh: bool,
    /// A new sample that passed the checks: it is now `meas`.
    fresh_valid: bool,
    /// The vehicle's running count of accepted samples, with that sample.
    produced: u64,
    /// Lockstep: the wait ended without a sample.
    timed_out: bool,
    violation: Option<Violation>,
}

/// Everything the loop carries from one period to the next; built once, before the first
/// period, so a tick only reads and writes fields.
pub struct FlightLoop<'a, V> {
    cfg: AdapterConfig,
    session: VehicleSession<V>,
    ctrl: Controller,
    safety: Safety,
    log: FlightLog,
    stats: LoopStats,
    rearm: &'a AtomicBool,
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
}

impl<'a, V: Vehicle> FlightLoop<'a, V> {
    /// Configures the vehicle and opens the log, with the controller the valid configuration
    /// designed (for the configured delay; for "auto", undelayed until the link is measured
    /// before the first arm).
    pub fn new(
        valid: ValidConfig,
        vehicle: V,
        rearm: &'a AtomicBool,
        lockstep: bool,
    ) -> Result<Self, AdapterError> {
        let (cfg, ctrl, designed) = valid.into_parts();
        let ts = cfg.sample_period();
        let candidates = ctrl.design().candidates.len();
        let margin = ctrl.design().delay_margin_samples(MARGIN_SCAN);
        let mut session =
            VehicleSession::new(vehicle, cfg.controller.pwm_min, cfg.controller.pwm_max);
        session.configure(lockstep)?;
        let log = match &cfg.log.path {
            Some(p) => FlightLog::create(
                p,
                cfg.log.queue_capacity,
                Duration::from_secs_f64(cfg.log.flush_interval_s),
                candidates,
                cfg.on_full(),
            )
            .map_err(|e| {
                AdapterError::Config(FieldError {
                    field: "log.path".into(),
                    message: format!("cannot create {}: {e}", p.display()),
                })
            })?,
            None => FlightLog::events_only(cfg.log.queue_capacity, cfg.on_full())
                .map_err(AdapterError::Log)?,
        };
        let vp = &cfg.controller.vehicle;
        let h = cfg.reference;
        Ok(FlightLoop {
            session,
            ctrl,
            safety: Safety::new(&cfg.safety, ts, vp.hover_pwm(), vp.g),
            log,
            stats: LoopStats::default(),
            rearm,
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
            cfg,
        })
    }

    /// Activates the vehicle interface (the last step before the first tick).
    pub fn activate(&mut self) -> Result<(), VehicleError> {
        self.session.activate()
    }

    /// Ticks until a stop condition or an error; returns why, and the periods run.
    fn fly<P: Pacer>(&mut self, pacer: &mut P, stop: &AtomicBool) -> (StopReason, u64) {
        let clock = &self.cfg.loop_timing;
        let max_k = clock.max_run_s.map(|s| (s / self.ts).round() as u64);
        let flight_k = clock.flight_s.map(|s| (s / self.ts).round() as u64);
        let mut k = 0u64;
        let why = loop {
            if stop.load(Ordering::Relaxed) {
                break StopReason::Signal;
            }
            if max_k.is_some_and(|m| k >= m) {
                break StopReason::RunLimit;
            }
            if flight_k.is_some_and(|f| self.flight >= f) {
                break StopReason::FlightDone;
            }
            let lateness = pacer.next_period();
            if let Err(e) = self.tick(k, lateness, pacer) {
                break StopReason::Error(e.to_string());
            }
            k += 1;
            if let Some(why) = self.safety.take_refusal() {
                break StopReason::ArmRefused(why);
            }
        };
        pacer.report(&mut self.stats);
        (why, k)
    }

    /// One period: read → envelope → safety → controller → write → log.
    pub fn tick<P: Pacer>(&mut self, k: u64, lateness: i64, pacer: &P) -> Result<(), VehicleError> {
        let work_start = now_ns();
        let t = k as f64 * self.ts;
        let reading = self.read(t, pacer.read_mode(), pacer.nothing_is_timeout())?;
        let out = self.safety_step(&reading)?;
        let (cmd, reference) = self.command(&out);
        let t_ctrl = self.ctrl.time();
        // Before the command: a lockstep vehicle then takes the probe while it waits for the
        // command, at the time of the sample it answers.
        if self.delay.link.probe_due(matches!(out.mode, Mode::Flying)) {
            self.delay.probes_answered |= self.session.probe_round_trip()?;
        }
        self.write(t, &cmd)?;
        let work_end = now_ns();
        let compute = work_end - work_start;
        self.stats.compute.record_ns(compute);
        if pacer.overran(work_end) {
            self.stats.overruns += 1;
        }
        self.log.push(&LogRecord {
            k,
            t,
            t_ctrl,
            mode: out.mode,
            fresh: reading.fresh,
            stale_periods: out.stale_periods,
            sample_time_usec: self.sample_time,
            lateness_us: lateness as f32 * 1e-3,
            compute_us: compute as f32 * 1e-3,
            measured: self.meas,
            reference,
            output: *self.ctrl.output(),
            pwm_sent: self.session.last_sent,
            event: out.event,
            arm_request: out.arm_request,
            round_trip_ms: (1e3 * self.delay.last_round_trip) as f32,
        });
        Ok(())
    }

    /// Reads the vehicle. NaN/∞ never reaches the controller: such a sample is dropped and
    /// counts as missing; so does a sample outside the envelope.
    fn read(&mut self, t: f64, mode: ReadMode, timeout: bool) -> Result<Reading, VehicleError> {
        let mut r = Reading::default();
        match self.session.read(t, self.ts, mode)? {
            ReadOutcome::New(s) => {
                r.fresh = true;
                if s.measurements.first_non_finite().is_some() {
                    self.bad += 1;
                } else if let Some(v) = envelope::check(&self.cfg.envelope, &s.measurements) {
                    r.violation = Some(v);
                } else {
                    self.meas = s.measurements;
                    self.sample_time = s.time_usec;
                    r.produced = self.session.stats().clock.fresh;
                    r.fresh_valid = true;
                }
            }
            ReadOutcome::Unusable => {}
            ReadOutcome::Nothing => r.timed_out = timeout,
        }
        if let Some(rtt) = self.session.take_round_trip() {
            let flying = matches!(self.safety.mode(), Mode::Flying);
            self.delay.link.reply(rtt, flying);
            self.delay.last_round_trip = rtt;
        }
        Ok(r)
    }

    /// Advances the safety state machine with this period's reading and operator input, and
    /// passes on its answers (ACK to the GCS, arm requests).
    fn safety_step(&mut self, r: &Reading) -> Result<Output, VehicleError> {
        let from_gcs = self.session.take_operator_command();
        let operator = from_gcs.or_else(|| {
            self.rearm
                .swap(false, Ordering::Relaxed)
                .then_some(OperatorCommand::Rearm)
        });
        let m = &self.meas;
        let input = Input {
            fresh_valid: r.fresh_valid,
            sample_time_usec: self.sample_time,
            samples_produced: r.produced,
            timed_out: r.timed_out,
            vehicle_armed: self.session.is_armed(),
            violation: r.violation,
            operator,
            arm_refused: self.session.take_arm_refusal(),
            link_too_slow: self.delay.link.too_slow(),
            state: State {
                x: m.x,
                y: m.y,
                z: m.z,
                psi: m.psi,
                vz: m.vz,
            },
        };
        // Never arm on a link slower than the design stands, or one "auto" cannot measure.
        let out = self.safety.step(input, || {
            self.delay.for_the_link(&self.cfg, self.ts, &mut self.ctrl)
        });
        if let (Some(_), Some(accepted)) = (from_gcs, out.operator_accepted) {
            self.session.acknowledge_operator(accepted);
        }
        if let Some(arm) = out.arm_request {
            self.session.request_arm(arm)?;
        }
        Ok(out)
    }

    /// The motor command for the safety's action, and the reference it followed.
    fn command(&mut self, out: &Output) -> (Command, References) {
        let given = if self.square {
            self.cfg.controller.square.sample(self.ctrl.time())
        } else {
            self.hold
        };
        match out.action {
            Action::Control => {
                self.flight += 1;
                (Command::Pwm(self.ctrl.step(&self.meas, &given).pwm), given)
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
                let o = self.ctrl.step_with_collective(&self.meas, &r, |_| u_z);
                (Command::Pwm(o.pwm), r)
            }
            Action::Equal(u) => (Command::Pwm([u; 4]), given),
            Action::MotorsOff => (Command::MotorsOff, given),
        }
    }

    fn write(&mut self, t: f64, cmd: &Command) -> Result<(), VehicleError> {
        match self.session.write(t, self.ts, cmd) {
            // The vehicle disarmed under us: motors-off is the only command left.
            Err(VehicleError::NotArmed) => self.session.write(t, self.ts, &Command::MotorsOff),
            r => r,
        }
    }

    /// A final log row (mode Shutdown) after period `k`.
    fn final_row(&mut self, k: u64, t: f64, event: Event, arm_request: Option<bool>) {
        self.log.push(&LogRecord {
            k,
            t,
            t_ctrl: self.ctrl.time(),
            mode: Mode::Shutdown,
            sample_time_usec: self.sample_time,
            measured: self.meas,
            output: *self.ctrl.output(),
            pwm_sent: self.session.last_sent,
            event,
            arm_request,
            ..LogRecord::default()
        });
    }

    /// The single way out: motors to zero first, then disarm, then close the link; the log
    /// last. Every step is tried and logged even if one before it failed.
    fn shutdown(
        mut self,
        k: u64,
        stopped_by: StopReason,
        wall_s: f64,
        realtime: Option<RealtimeStatus>,
    ) -> Result<RunReport, AdapterError> {
        let t = k as f64 * self.ts;
        let mut shutdown_errors = Vec::new();
        let mut note = |r: Result<(), VehicleError>| {
            if let Err(e) = r {
                shutdown_errors.push(e.to_string());
            }
        };
        note(self.session.write(t, self.ts, &Command::MotorsOff));
        self.final_row(k, t, Event::ShutdownZero, None);
        note(self.session.request_arm(false));
        note(self.session.write(t, self.ts, &Command::MotorsOff));
        self.final_row(k + 1, t, Event::ShutdownDisarm, Some(false));
        note(self.session.deactivate());
        let log = self.log.finish().map_err(AdapterError::Log)?;
        let o = self.ctrl.output();
        let link = self.session.stats();
        let s = self.safety.counts();
        Ok(RunReport {
            periods: k,
            flight_periods: self.flight,
            stats: self.stats.summary(),
            link,
            log,
            failsafes: s.failsafes,
            vehicle_disarms: s.vehicle_disarms,
            bad_samples: self.bad + link.non_finite,
            envelope_violations: s.envelope_violations,
            operator_commands: s.operator_commands,
            arm_refusals: s.arm_refusals,
            shutdown_errors,
            non_finite_commands: self.session.non_finite_commands,
            realtime,
            final_mode: self.safety.mode(),
            stopped_by,
            wall_s,
            loop_s: k as f64 * self.ts,
            final_alpha_hat: [o.alpha_hat_pitch, o.alpha_hat_roll],
            link_delay: LinkDelayReport {
                probes: self.delay.link.probes,
                replies: self.delay.link.replies,
                late_replies: self.delay.link.late_replies,
                longest_in_flight_s: self.delay.link.longest_in_flight,
                ..self.delay.report
            },
        })
    }
}
