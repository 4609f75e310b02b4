//! The control loop: per period read → envelope → safety → controller → write → log, clocked by
//! absolute deadlines (real time) or by the vehicle's samples (lockstep). Nothing in the loop
//! allocates or touches a file. Every way out (signal, flight done, run limit, an I/O error)
//! goes through the shutdown: motors zero, disarm, deactivate (each step tried even if an
//! earlier one failed, each logged), then the log is drained.
//!
//! Overruns: a period whose work ends after the next deadline counts as an overrun; the next
//! deadline stays where it was (the loop catches up) unless it fell more than 10 periods behind,
//! when the deadlines are re-based on now (counted as a resync) instead of bursting.

use crate::clock::{enter_realtime, now_ns, sleep_until, RealtimeRequest, RealtimeStatus};
use crate::config::{AdapterConfig, AdapterConfigError, Clocking};
use crate::envelope;
use crate::flight_log::{FlightLog, LogRecord, LogReport};
use crate::safety::{Action, Event, Input, Mode, Safety, State};
use crate::stats::{Histogram, LoopStats, StatsSummary};
use crate::vehicle::{
    Command, Hardware, LinkStats, OperatorCommand, ReadMode, ReadOutcome, Vehicle, VehicleError,
};
use mixing_adaptive::config::ReferenceSource;
use mixing_adaptive::control::pwm::mix;
use mixing_adaptive::{Controller, Measurements, References};
use std::fmt;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Duration;

#[derive(Debug)]
pub enum AdapterError {
    Config(AdapterConfigError),
    Vehicle(VehicleError),
    Log(std::io::Error),
}

impl fmt::Display for AdapterError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            AdapterError::Config(e) => write!(f, "configuration: {e}"),
            AdapterError::Vehicle(e) => write!(f, "{e}"),
            AdapterError::Log(e) => write!(f, "flight log: {e}"),
        }
    }
}

impl std::error::Error for AdapterError {}

impl From<VehicleError> for AdapterError {
    fn from(e: VehicleError) -> Self {
        match e {
            VehicleError::Config { field, message } => {
                AdapterError::Config(AdapterConfigError { field, message })
            }
            e => AdapterError::Vehicle(e),
        }
    }
}

#[derive(Debug, Clone, PartialEq, Eq)]
pub enum StopReason {
    Signal,
    FlightDone,
    RunLimit,
    /// A vehicle I/O error ended the flight (after the shutdown).
    Error(String),
}

#[derive(Debug, Clone)]
pub struct RunReport {
    pub periods: u64,
    pub flight_periods: u64,
    pub stats: StatsSummary,
    pub link: LinkStats,
    pub log: LogReport,
    pub failsafes: u32,
    pub vehicle_disarms: u32,
    /// Samples that arrived with a NaN/∞ and were not used.
    pub bad_samples: u64,
    /// Samples outside the flight envelope (not used).
    pub envelope_violations: u64,
    /// Operator commands (GCS COMMAND_LONG, SIGUSR1 re-arm) and refused arm requests.
    pub operator_commands: u32,
    pub arm_refusals: u32,
    /// Errors met during the shutdown (each step is still tried).
    pub shutdown_errors: Vec<String>,
    pub non_finite_commands: u64,
    pub realtime: Option<RealtimeStatus>,
    pub final_mode: Mode,
    pub stopped_by: StopReason,
    pub wall_s: f64,
    /// Loop time covered (periods × Ts), s.
    pub loop_s: f64,
    pub final_alpha_hat: [f64; 2],
}

impl fmt::Display for RunReport {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(
            f,
            "stopped by {:?} in mode {:?}: {} periods ({:.3} s loop time, {} flying) in {:.3} s wall = {:.1}× real time",
            self.stopped_by,
            self.final_mode,
            self.periods,
            self.loop_s,
            self.flight_periods,
            self.wall_s,
            self.loop_s / self.wall_s.max(1e-9)
        )?;
        writeln!(f, "loop: {}", self.stats)?;
        let l = &self.link;
        writeln!(
            f,
            "link: sent {} received {} corrupt {} foreign {} wrong-ids {} stale {} ignored {} heartbeats {} commands {} interrupted {} drain-limited {}",
            l.link.sent,
            l.link.received,
            l.link.corrupt,
            l.link.foreign,
            l.wrong_ids,
            l.stale_samples,
            l.ignored,
            l.heartbeats_received,
            l.commands_received,
            l.link.interrupted,
            l.drain_limited
        )?;
        let c = &l.clock;
        writeln!(
            f,
            "timestamps: duplicates {} rejected {} re-based {} estimator resets {}",
            c.duplicates, c.rejected, c.rebased, c.resets
        )?;
        writeln!(
            f,
            "safety: failsafes {} vehicle disarms {} bad samples {} envelope violations {} operator commands {} arm refusals {} non-finite commands {}",
            self.failsafes,
            self.vehicle_disarms,
            self.bad_samples,
            self.envelope_violations,
            self.operator_commands,
            self.arm_refusals,
            self.non_finite_commands
        )?;
        for e in &self.shutdown_errors {
            writeln!(f, "shutdown error: {e}")?;
        }
        writeln!(
            f,
            "estimates: 1/Jx {:.3} 1/Jy {:.3}",
            self.final_alpha_hat[0], self.final_alpha_hat[1]
        )?;
        write!(
            f,
            "log: written {} dropped {} waits {}",
            self.log.written, self.log.dropped, self.log.waits
        )
    }
}

/// Closed-loop descent: collective = hover·(1 + gain·(vz_ref − vz)); with thrust ∝ PWM the
/// vertical speed settles with a time constant 1/(g·gain) ≈ 0.2 s.
const DESCENT_SPEED_GAIN: f64 = 0.5;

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
    cfg.validate().map_err(AdapterError::Config)?;
    let ts = cfg.sample_period();
    let ts_ns = (ts * 1e9).round() as i64;
    let lockstep = cfg.clock.mode == Clocking::Lockstep;
    // The loop gives the controller its references (the square, the hold point, or the
    // descent), so the controller always takes them as inputs.
    let mut ctrl_cfg = cfg.controller.clone();
    ctrl_cfg.reference = ReferenceSource::Inputs;
    let mut ctrl = Controller::new(&ctrl_cfg).map_err(|e| {
        AdapterError::Config(AdapterConfigError {
            field: format!("controller.{}", e.field),
            message: e.message,
        })
    })?;
    let square = cfg.controller.reference == ReferenceSource::PaperSquare;
    let candidates = ctrl.design().candidates.len();
    let mut hw = Hardware::new(vehicle, cfg.controller.pwm_min, cfg.controller.pwm_max);
    hw.configure(lockstep)?;
    let mut log = match &cfg.log.path {
        Some(p) => FlightLog::create(
            p,
            cfg.log.queue_capacity,
            Duration::from_secs_f64(cfg.log.flush_interval_s),
            candidates,
            cfg.on_full(),
        )
        .map_err(|e| {
            AdapterError::Config(AdapterConfigError {
                field: "log.path".into(),
                message: format!("cannot create {}: {e}", p.display()),
            })
        })?,
        None => FlightLog::disabled(),
    };
    let rt = (!lockstep).then(|| {
        enter_realtime(&RealtimeRequest {
            fifo_priority: cfg.realtime.fifo_priority,
            lock_memory: cfg.realtime.lock_memory,
            cpu: cfg.realtime.cpu,
        })
    });
    hw.activate()?;
    on_ready(&rt);

    let hold = cfg.reference;
    let hold_ref = References {
        x: hold.x,
        y: hold.y,
        z: hold.z,
        psi: hold.psi,
        ..References::default()
    };
    let read_mode = if lockstep {
        ReadMode::Wait {
            timeout_s: cfg.clock.lockstep_timeout_s,
        }
    } else {
        ReadMode::Poll
    };
    let vp = &cfg.controller.vehicle;
    let mut safety = Safety::new(&cfg.safety, ts, vp.hover_pwm(), vp.g);
    let mut stats = LoopStats::default();
    let max_k = cfg.clock.max_run_s.map(|s| (s / ts).round() as u64);
    let flight_k = cfg.clock.flight_s.map(|s| (s / ts).round() as u64);
    let mut meas = Measurements::default();
    let mut sample_time = 0u64;
    let (mut k, mut flight, mut bad) = (0u64, 0u64, 0u64);
    // Lateness and resyncs are recorded outside the period (the closure holds `stats`).
    let mut late = Histogram::default();
    let mut resyncs = 0u64;
    let start = now_ns();
    let mut deadline = start;
    // One period; an error ends the loop, and the shutdown below still runs.
    let mut period =
        |k: u64, flight: &mut u64, lateness: i64, deadline: i64| -> Result<(), VehicleError> {
            let work_start = now_ns();
            let t = k as f64 * ts;
            let mut fresh = false;
            let mut fresh_valid = false;
            let mut timed_out = false;
            let mut violation = None;
            match hw.read(t, ts, read_mode)? {
                ReadOutcome::New(s) => {
                    fresh = true;
                    // NaN/∞ never reaches the controller: the sample is dropped and counts as
                    // missing; so does a sample outside the envelope.
                    if s.measurements.first_non_finite().is_some() {
                        bad += 1;
                    } else if let Some(v) = envelope::check(&cfg.envelope, &s.measurements) {
                        violation = Some(v);
                    } else {
                        meas = s.measurements;
                        sample_time = s.time_usec;
                        fresh_valid = true;
                    }
                }
                ReadOutcome::Unusable => {}
                ReadOutcome::Nothing => timed_out = lockstep,
            }
            let from_gcs = hw.take_operator_command();
            let operator = from_gcs.or_else(|| {
                rearm
                    .swap(false, Ordering::Relaxed)
                    .then_some(OperatorCommand::Rearm)
            });
            let out = safety.tick(Input {
                fresh_valid,
                timed_out,
                vehicle_armed: hw.is_armed(),
                violation,
                operator,
                arm_refused: hw.take_arm_refusal(),
                state: State {
                    x: meas.x,
                    y: meas.y,
                    z: meas.z,
                    psi: meas.psi,
                    vz: meas.vz,
                },
            });
            if let (Some(_), Some(accepted)) = (from_gcs, out.operator_accepted) {
                hw.acknowledge_operator(accepted);
            }
            if let Some(arm) = out.arm_request {
                hw.request_arm(arm)?;
            }
            let given = if square {
                cfg.controller.square.sample(ctrl.time())
            } else {
                hold_ref
            };
            let (cmd, reference) = match out.action {
                Action::Control => {
                    *flight += 1;
                    (Command::Pwm(ctrl.step(&meas, &given).pwm), given)
                }
                Action::Descend([x, y, vz, psi]) => {
                    // The controller keeps x, y, ψ and the attitude (its altitude error is held at
                    // zero); the collective is a speed loop around hover, so the rate is the one set.
                    let r = References {
                        x,
                        y,
                        z: meas.z,
                        psi,
                        ..References::default()
                    };
                    let o = ctrl.step(&meas, &r);
                    let hover = vp.hover_pwm();
                    let u_z = (hover * (1.0 + DESCENT_SPEED_GAIN * (vz - meas.vz)))
                        .clamp(0.5 * hover, 1.5 * hover);
                    (Command::Pwm(mix(o.u_theta, o.u_phi, u_z, o.u_psi)), r)
                }
                Action::Equal(u) => (Command::Pwm([u; 4]), given),
                Action::MotorsOff => (Command::MotorsOff, given),
            };
            let t_ctrl = ctrl.time();
            match hw.write(t, ts, &cmd) {
                // The vehicle disarmed under us: motors-off is the only command left.
                Err(VehicleError::NotArmed) => hw.write(t, ts, &Command::MotorsOff)?,
                r => r?,
            }
            let work_end = now_ns();
            let compute = work_end - work_start;
            stats.compute.record_ns(compute);
            if !lockstep && work_end > deadline + ts_ns {
                stats.overruns += 1;
            }
            log.push(&LogRecord {
                k,
                t,
                t_ctrl,
                mode: out.mode as u8,
                fresh,
                stale_periods: out.stale_periods,
                sample_time_usec: sample_time,
                lateness_us: lateness as f32 * 1e-3,
                compute_us: compute as f32 * 1e-3,
                measured: meas,
                reference,
                output: *ctrl.output(),
                pwm_sent: hw.last_sent,
                event: out.event as u8,
                arm_request: out.arm_request.map_or(0, |a| if a { 1 } else { -1 }),
            });
            Ok(())
        };
    let stopped_by = loop {
        if stop.load(Ordering::Relaxed) {
            break StopReason::Signal;
        }
        if max_k.is_some_and(|m| k >= m) {
            break StopReason::RunLimit;
        }
        if flight_k.is_some_and(|f| flight >= f) {
            break StopReason::FlightDone;
        }
        let mut lateness = 0i64;
        if !lockstep {
            deadline += ts_ns;
            sleep_until(deadline);
            let wake = now_ns();
            lateness = wake - deadline;
            late.record_ns(lateness);
            if lateness > 10 * ts_ns {
                deadline = wake;
                resyncs += 1;
            }
        }
        if let Err(e) = period(k, &mut flight, lateness, deadline) {
            break StopReason::Error(e.to_string());
        }
        k += 1;
    };
    let wall_s = (now_ns() - start) as f64 * 1e-9;

    // Motors to zero first, then disarm, then close the link; the log last. Every step is
    // tried and logged even if one before it failed.
    let t = k as f64 * ts;
    let mut shutdown_errors = Vec::new();
    let mut note = |r: Result<(), VehicleError>| {
        if let Err(e) = r {
            shutdown_errors.push(e.to_string());
        }
    };
    let final_row = |log: &mut FlightLog, hw: &Hardware<V>, k: u64, event: Event, arm: i8| {
        log.push(&LogRecord {
            k,
            t,
            t_ctrl: ctrl.time(),
            mode: Mode::Shutdown as u8,
            sample_time_usec: sample_time,
            measured: meas,
            output: *ctrl.output(),
            pwm_sent: hw.last_sent,
            event: event as u8,
            arm_request: arm,
            ..LogRecord::default()
        });
    };
    note(hw.write(t, ts, &Command::MotorsOff));
    final_row(&mut log, &hw, k, Event::ShutdownZero, 0);
    note(hw.request_arm(false));
    note(hw.write(t, ts, &Command::MotorsOff));
    final_row(&mut log, &hw, k + 1, Event::ShutdownDisarm, -1);
    note(hw.deactivate());
    let log_report = log.finish().map_err(AdapterError::Log)?;
    stats.lateness = late;
    stats.resyncs = resyncs;
    let o = ctrl.output();
    let link = hw.stats();
    Ok(RunReport {
        periods: k,
        flight_periods: flight,
        stats: stats.summary(),
        link,
        log: log_report,
        failsafes: safety.failsafes,
        vehicle_disarms: safety.vehicle_disarms,
        bad_samples: bad + link.non_finite,
        envelope_violations: safety.envelope_violations,
        operator_commands: safety.operator_commands,
        arm_refusals: safety.arm_refusals,
        shutdown_errors,
        non_finite_commands: hw.non_finite_commands,
        realtime: rt,
        final_mode: safety.mode(),
        stopped_by,
        wall_s,
        loop_s: k as f64 * ts,
        final_alpha_hat: [o.alpha_hat_pitch, o.alpha_hat_roll],
    })
}
