//! The control loop: per period read → safety → controller → write → log, clocked by absolute
//! deadlines (real time) or by the vehicle's samples (lockstep). Nothing in the loop allocates
//! or touches a file. On stop (signal, flight done, run limit) the motors get zero first, then
//! the vehicle is disarmed and deactivated, then the log is drained.
//!
//! Overruns: a period whose work ends after the next deadline counts as an overrun; the next
//! deadline stays where it was (the loop catches up) unless it fell more than 10 periods behind,
//! when the deadlines are re-based on now (counted as a resync) instead of bursting.

use crate::clock::{enter_realtime, now_ns, sleep_until, RealtimeRequest, RealtimeStatus};
use crate::config::{AdapterConfig, AdapterConfigError, Clocking};
use crate::flight_log::{FlightLog, LogRecord, LogReport};
use crate::safety::{Action, Input, Mode, Safety};
use crate::stats::{LoopStats, StatsSummary};
use crate::vehicle::{Command, Hardware, LinkStats, ReadMode, ReadOutcome, Vehicle, VehicleError};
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
        AdapterError::Vehicle(e)
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StopReason {
    Signal,
    FlightDone,
    RunLimit,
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
            "link: sent {} received {} corrupt {} foreign {} stale {} ignored {} heartbeats {}",
            l.link.sent,
            l.link.received,
            l.link.corrupt,
            l.link.foreign,
            l.stale_samples,
            l.ignored,
            l.heartbeats_received
        )?;
        writeln!(
            f,
            "safety: failsafes {} vehicle disarms {} bad samples {} non-finite commands {}",
            self.failsafes, self.vehicle_disarms, self.bad_samples, self.non_finite_commands
        )?;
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

/// Runs the adapter until `stop` is set, the flight is done, or the run limit is reached.
/// `on_ready` is called once the vehicle is active and real time is set up (for messages).
pub fn run<V: Vehicle>(
    cfg: &AdapterConfig,
    vehicle: V,
    stop: &AtomicBool,
    on_ready: impl FnOnce(&Option<RealtimeStatus>),
) -> Result<RunReport, AdapterError> {
    cfg.validate().map_err(AdapterError::Config)?;
    let ts = cfg.sample_period();
    let ts_ns = (ts * 1e9).round() as i64;
    let lockstep = cfg.clock.mode == Clocking::Lockstep;
    let mut ctrl = Controller::new(&cfg.controller).map_err(|e| {
        AdapterError::Config(AdapterConfigError {
            field: format!("controller.{}", e.field),
            message: e.message,
        })
    })?;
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
        .map_err(AdapterError::Log)?,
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
    let given = References {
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
    let mut safety = Safety::new(&cfg.safety, ts, cfg.controller.vehicle.hover_pwm());
    let mut stats = LoopStats::default();
    let max_k = cfg.clock.max_run_s.map(|s| (s / ts).round() as u64);
    let flight_k = cfg.clock.flight_s.map(|s| (s / ts).round() as u64);
    let mut meas = Measurements::default();
    let mut sample_time = 0u64;
    let (mut k, mut flight, mut bad) = (0u64, 0u64, 0u64);
    let start = now_ns();
    let mut deadline = start;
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
            stats.lateness.record_ns(lateness);
            if lateness > 10 * ts_ns {
                deadline = wake;
                stats.resyncs += 1;
            }
        }
        let work_start = now_ns();
        let t = k as f64 * ts;

        let mut fresh = false;
        let mut fresh_valid = false;
        if let ReadOutcome::New(s) = hw.read(t, ts, read_mode)? {
            fresh = true;
            // NaN/∞ never reaches the controller: the sample is dropped and counts as missing.
            if s.measurements.first_non_finite().is_none() {
                meas = s.measurements;
                sample_time = s.time_usec;
                fresh_valid = true;
            } else {
                bad += 1;
            }
        }
        let out = safety.tick(Input {
            fresh_valid,
            timed_out: lockstep && !fresh,
            vehicle_armed: hw.is_armed(),
        });
        if let Some(arm) = out.arm_request {
            hw.request_arm(arm)?;
        }
        let reference = ctrl.reference(&given);
        let t_ctrl = ctrl.time();
        let cmd = match out.action {
            Action::Control => {
                flight += 1;
                Command::Pwm(ctrl.step(&meas, &given).pwm)
            }
            Action::Equal(u) => Command::Pwm([u; 4]),
            Action::MotorsOff => Command::MotorsOff,
        };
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
        });
        k += 1;
    };
    let wall_s = (now_ns() - start) as f64 * 1e-9;

    // Motors to zero first, then disarm, then close the link; the log last.
    let t = k as f64 * ts;
    let shutdown = (|| -> Result<(), VehicleError> {
        hw.write(t, ts, &Command::MotorsOff)?;
        hw.request_arm(false)?;
        hw.write(t, ts, &Command::MotorsOff)?;
        hw.deactivate()
    })();
    let log_report = log.finish().map_err(AdapterError::Log)?;
    shutdown?;
    let o = ctrl.output();
    Ok(RunReport {
        periods: k,
        flight_periods: flight,
        stats: stats.summary(),
        link: hw.stats(),
        log: log_report,
        failsafes: safety.failsafes,
        vehicle_disarms: safety.vehicle_disarms,
        bad_samples: bad,
        non_finite_commands: hw.non_finite_commands,
        realtime: rt,
        final_mode: safety.mode(),
        stopped_by,
        wall_s,
        loop_s: k as f64 * ts,
        final_alpha_hat: [o.alpha_hat_pitch, o.alpha_hat_roll],
    })
}
