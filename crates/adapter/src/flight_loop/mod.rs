//! The control loop: a loop over one [`FlightLoop::tick`] (read → envelope → safety →
//! controller → write → log), paced by a [`Pacer`] (absolute deadlines in real time, the
//! vehicle's samples in lockstep). The period's decisions are mac-adapter-core's
//! [`Tick`]; here are the vehicle's I/O, the clock and the log queue around them. Nothing in a
//! tick allocates, locks or touches a file. Every
//! way out (signal, flight done, run limit, an I/O error) goes through the one shutdown: motors
//! zero, disarm, deactivate (each step tried even if an earlier one failed, each logged), then
//! the log is drained.

pub mod clock;
pub mod pacing;
pub mod run_report;
pub mod stats;

use crate::flight_log::FlightLog;
use crate::flight_loop::clock::{enter_realtime, now_ns, RealtimeRequest, RealtimeStatus};
use crate::flight_loop::pacing::{Deadlines, Lockstep, Pacer};
use crate::flight_loop::stats::LoopStats;
use mac_adapter_core::config::{AdapterConfig, Clocking, FieldError, ValidConfig};
use mac_adapter_core::controller::FlightController;
use mac_adapter_core::controller::LinkedCore;
use mac_adapter_core::safety::{Event, Output};
use mac_adapter_core::tick::{LinkInput, Reading, Tick, Timing};
use mac_adapter_core::vehicle::{
    Command, OperatorCommand, ReadMode, Vehicle, VehicleError, VehicleSession,
};
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Duration;

pub use crate::flight_loop::run_report::{AdapterError, RunReport, StopReason};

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
    let (cfg, ctrl, designed) = valid.into_parts().map_err(AdapterError::Config)?;
    run_controller(cfg, ctrl, designed, vehicle, stop, rearm, on_ready)
}

/// [`run_valid`] with the controller given: `ctrl` (designed for `designed` samples of
/// command delay) is the one flown, `cfg` a validated configuration.
pub fn run_controller<V: Vehicle, C: FlightController>(
    cfg: AdapterConfig,
    ctrl: C,
    designed: usize,
    vehicle: V,
    stop: &AtomicBool,
    rearm: &AtomicBool,
    on_ready: impl FnOnce(&Option<RealtimeStatus>),
) -> Result<RunReport, AdapterError> {
    let lockstep = cfg.loop_timing.mode == Clocking::Lockstep;
    let realtime = RealtimeRequest {
        fifo_priority: cfg.realtime.fifo_priority,
        lock_memory: cfg.realtime.lock_memory,
        cpu: cfg.realtime.cpu,
    };
    let (timeout_s, ts) = (cfg.loop_timing.lockstep_timeout_s, cfg.sample_period());
    let mut fl = FlightLoop::with_controller(cfg, ctrl, designed, vehicle, rearm, lockstep)?;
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

/// [`run`] in real-time mode on the caller's pacer: polled reads and staleness counted in
/// periods, as on the wall clock, but each period starts when `pacer` says. With
/// [`pacing::Virtual`] and a vehicle clocked by the loop's periods, a test of a rule about
/// time (stale stream, loss, delay, arming) passes or fails on the code alone. No real-time
/// requests are made.
pub fn run_paced<V: Vehicle, P: Pacer>(
    cfg: &AdapterConfig,
    vehicle: V,
    pacer: &mut P,
    stop: &AtomicBool,
) -> Result<RunReport, AdapterError> {
    if cfg.loop_timing.mode != Clocking::Realtime {
        return Err(AdapterError::Config(FieldError::new(
            "loop.mode",
            "a paced run reads as in real time: set \"realtime\"",
        )));
    }
    let (cfg, ctrl, designed) = cfg
        .validate()
        .and_then(|valid| valid.into_parts())
        .map_err(AdapterError::Config)?;
    let rearm = AtomicBool::new(false);
    let mut fl = FlightLoop::with_controller(cfg, ctrl, designed, vehicle, &rearm, false)?;
    fl.activate()?;
    let start = now_ns();
    let (stopped_by, periods) = fl.fly(pacer, stop);
    let wall_s = (now_ns() - start) as f64 * 1e-9;
    fl.shutdown(periods, stopped_by, wall_s, None)
}

/// The vehicle, the log and the loop's statistics around the period's decisions ([`Tick`]);
/// built once, before the first period, so a tick only reads and writes fields.
pub struct FlightLoop<'a, V, C = LinkedCore> {
    session: VehicleSession<V>,
    tick: Tick<C>,
    log: FlightLog,
    stats: LoopStats,
    rearm: &'a AtomicBool,
    ts: f64,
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
        let (cfg, ctrl, designed) = valid.into_parts().map_err(AdapterError::Config)?;
        FlightLoop::with_controller(cfg, ctrl, designed, vehicle, rearm, lockstep)
    }
}

impl<'a, V: Vehicle, C: FlightController> FlightLoop<'a, V, C> {
    /// [`FlightLoop::new`] with the controller given (designed for `designed` samples).
    pub fn with_controller(
        cfg: AdapterConfig,
        ctrl: C,
        designed: usize,
        vehicle: V,
        rearm: &'a AtomicBool,
        lockstep: bool,
    ) -> Result<Self, AdapterError> {
        let ts = cfg.sample_period();
        let candidates = ctrl.candidates();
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
        Ok(FlightLoop {
            session,
            tick: Tick::new(cfg, ctrl, designed),
            log,
            stats: LoopStats::default(),
            rearm,
            ts,
        })
    }

    /// Activates the vehicle interface (the last step before the first tick).
    pub fn activate(&mut self) -> Result<(), VehicleError> {
        self.session.activate()
    }

    /// Ticks until a stop condition or an error; returns why, and the periods run.
    fn fly<P: Pacer>(&mut self, pacer: &mut P, stop: &AtomicBool) -> (StopReason, u64) {
        let clock = &self.tick.config().loop_timing;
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
            if flight_k.is_some_and(|f| self.tick.flight_periods() >= f) {
                break StopReason::FlightDone;
            }
            let lateness = pacer.next_period();
            if let Err(e) = self.tick(k, lateness, pacer) {
                break StopReason::Error(e.to_string());
            }
            k += 1;
            if let Some(why) = self.tick.take_refusal() {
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
        let (cmd, reference) = self.tick.command(&out);
        let t_ctrl = self.tick.controller().time();
        // Before the command: a lockstep vehicle then takes the probe while it waits for the
        // command, at the time of the sample it answers.
        if self.tick.probe_due(&out) {
            let answered = self.session.probe_round_trip()?;
            self.tick.probe_sent(answered);
        }
        self.write(t, &cmd)?;
        let work_end = now_ns();
        let compute = work_end - work_start;
        self.stats.compute.record_ns(compute);
        if pacer.overran(work_end) {
            self.stats.overruns += 1;
        }
        let timing = Timing {
            lateness_ns: lateness,
            compute_ns: compute,
        };
        self.log.push(&self.tick.record(
            k,
            t,
            t_ctrl,
            &out,
            &reading,
            timing,
            reference,
            self.session.last_sent,
        ));
        Ok(())
    }

    /// Reads the vehicle and hands the outcome and any round trip to the decisions.
    fn read(&mut self, t: f64, mode: ReadMode, timeout: bool) -> Result<Reading, VehicleError> {
        let outcome = self.session.read(t, self.ts, mode)?;
        let session = &self.session;
        let r = self
            .tick
            .take_sample(outcome, || session.stats().clock.fresh, timeout);
        while let Some(rtt) = self.session.take_round_trip() {
            self.tick.round_trip(rtt);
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
        let vehicle_armed = self.session.is_armed();
        let arm_refused = self.session.take_arm_refusal();
        let out = self.tick.safety_step(
            r,
            LinkInput {
                operator,
                vehicle_armed,
                arm_refused,
            },
        );
        if let (Some(_), Some(accepted)) = (from_gcs, out.operator_accepted) {
            self.session.acknowledge_operator(accepted);
        }
        if let Some(arm) = out.arm_request {
            self.session.request_arm(arm)?;
        }
        Ok(out)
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
        let pwm_sent = self.session.last_sent;
        self.log
            .push(&self.tick.final_record(k, t, event, arm_request, pwm_sent));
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
        let o = self.tick.controller().output();
        let link = self.session.stats();
        let s = self.tick.safety_counts();
        Ok(RunReport {
            periods: k,
            flight_periods: self.tick.flight_periods(),
            stats: self.stats.summary(),
            link,
            log,
            failsafes: s.failsafes,
            vehicle_disarms: s.vehicle_disarms,
            bad_samples: self.tick.bad_samples() + link.non_finite,
            envelope_violations: s.envelope_violations,
            operator_commands: s.operator_commands,
            arm_refusals: s.arm_refusals,
            shutdown_errors,
            non_finite_commands: self.session.non_finite_commands,
            realtime,
            final_mode: self.tick.mode(),
            stopped_by,
            wall_s,
            loop_s: k as f64 * self.ts,
            final_alpha_hat: [o.alpha_hat_pitch, o.alpha_hat_roll],
            controller_fault: self.tick.controller_fault().map(str::to_owned),
            link_delay: self.tick.link_delay(),
        })
    }
}
