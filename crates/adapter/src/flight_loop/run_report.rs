//! What a run ends with: the report printed by the binary, why the loop stopped, and the errors
//! that keep it from starting.

use crate::flight_log::LogReport;
use crate::flight_loop::clock::RealtimeStatus;
use crate::flight_loop::stats::StatsSummary;
use mac_adapter_core::config::FieldError;
use mac_adapter_core::safety::Mode;
use mac_adapter_core::tick::LinkDelayReport;
use mac_adapter_core::vehicle::{LinkStats, VehicleError};
use std::fmt;

#[derive(Debug)]
pub enum AdapterError {
    Config(FieldError),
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
            VehicleError::Config(e) => AdapterError::Config(e),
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
    /// Arming was refused by the adapter itself (fresh state slower than the controller, a
    /// link slower than the design stands, or a delay it cannot measure).
    ArmRefused(String),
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
    pub link_delay: LinkDelayReport,
    /// The controller's failure that started a failsafe, in its own words.
    pub controller_fault: Option<String>,
}

impl fmt::Display for RunReport {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(
            f,
            "stopped by {:?} in mode {}: {} periods ({:.3} s loop time, {} flying) in {:.3} s wall = {:.1}× real time",
            self.stopped_by,
            self.final_mode.name(),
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
            "link: sent {} received {} corrupt {} foreign {} wrong-ids {} stale {} ignored {} heartbeats {} commands {} interrupted {} drain-limited {} skipped-bytes {}",
            l.link.sent,
            l.link.received,
            l.link.corrupt,
            l.link.foreign,
            l.misaddressed,
            l.stale_samples,
            l.ignored,
            l.status_received,
            l.commands_received,
            l.link.interrupted,
            l.drain_limited,
            l.link.skipped_bytes
        )?;
        writeln!(
            f,
            "authority: foreign-commands {} unsigned {} bad-signatures {} future-signatures {} signing-exhausted {} foreign-writers {}",
            l.foreign_commands,
            l.unsigned,
            l.link.bad_signatures,
            l.link.future_signatures,
            l.link.signing_exhausted,
            l.foreign_writers
        )?;
        let r = &l.round_trip_rejects;
        writeln!(
            f,
            "round-trip answers refused: not-for-us {} wrong-source {} unsigned-answers {} unknown-probe {} repeated {} implausible {} out-of-order {}",
            r.not_for_us,
            r.wrong_source,
            r.unsigned,
            r.unknown_probe,
            r.repeated,
            r.implausible,
            r.out_of_order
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
        let d = &self.link_delay;
        writeln!(
            f,
            "round trip: before arming {} designed for {} samples probes {} replies {} late in flight {} longest in flight {:.1} ms",
            d.round_trip_s
                .map_or("not measured".into(), |r| format!("{:.1} ms", 1e3 * r)),
            d.design_samples,
            d.probes,
            d.replies,
            d.late_replies,
            1e3 * d.longest_in_flight_s
        )?;
        for e in &self.shutdown_errors {
            writeln!(f, "shutdown error: {e}")?;
        }
        if let Some(e) = &self.controller_fault {
            writeln!(f, "controller failed: {e}")?;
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
