//! The adapter's and the simulated vehicle's TOML files. The controller section is the core's
//! `ControllerConfig` as-is; every other section is the adapter's. Unknown keys are errors, and
//! every error names its dotted field path (core errors are passed through under `controller.`).

use crate::frames::GeoOrigin;
use mixing_adaptive::{ConfigError, Controller, ControllerConfig, Plant, PlantConfig};
use serde::de::DeserializeOwned;
use serde::{Deserialize, Serialize};
use std::fmt;
use std::net::SocketAddr;
use std::path::{Path, PathBuf};

/// A configuration problem, naming the field by its dotted path.
#[derive(Debug, Clone, PartialEq)]
pub struct AdapterConfigError {
    pub field: String,
    pub message: String,
}

impl fmt::Display for AdapterConfigError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: {}", self.field, self.message)
    }
}

impl std::error::Error for AdapterConfigError {}

fn err<T>(field: &str, message: impl Into<String>) -> Result<T, AdapterConfigError> {
    Err(AdapterConfigError {
        field: field.into(),
        message: message.into(),
    })
}

fn prefixed(prefix: &str, e: ConfigError) -> AdapterConfigError {
    AdapterConfigError {
        field: format!("{prefix}.{}", e.field),
        message: e.message,
    }
}

fn positive(field: &str, v: f64) -> Result<(), AdapterConfigError> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        err(field, format!("{v} must be a finite number > 0"))
    }
}

fn non_negative(field: &str, v: f64) -> Result<(), AdapterConfigError> {
    if v.is_finite() && v >= 0.0 {
        Ok(())
    } else {
        err(field, format!("{v} must be a finite number ≥ 0"))
    }
}

/// How the loop is clocked.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Clocking {
    /// Fixed rate, absolute deadlines on the monotonic clock.
    #[default]
    Realtime,
    /// One period per vehicle sample, as fast as the vehicle goes.
    Lockstep,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct LoopConfig {
    pub mode: Clocking,
    /// Optional; if given it must equal 1 / controller.sample_period.
    pub rate_hz: Option<f64>,
    /// Stop after this much flight (controller time since arming), s; none = until a signal.
    pub flight_s: Option<f64>,
    /// Stop after this much loop time in any state, s (a bound for unattended runs).
    pub max_run_s: Option<f64>,
    /// Lockstep: wall time to wait for the next sample before the stream counts as stale.
    pub lockstep_timeout_s: f64,
}

impl Default for LoopConfig {
    fn default() -> Self {
        LoopConfig {
            mode: Clocking::Realtime,
            rate_hz: None,
            flight_s: None,
            max_run_s: None,
            lockstep_timeout_s: 0.2,
        }
    }
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct RealtimeConfig {
    /// SCHED_FIFO priority for the control thread (1–99); 0 = do not ask.
    pub fifo_priority: i32,
    /// mlockall(MCL_CURRENT | MCL_FUTURE) so page faults do not hit the loop.
    pub lock_memory: bool,
    /// Pin the control thread to this CPU.
    pub cpu: Option<usize>,
}

impl Default for RealtimeConfig {
    fn default() -> Self {
        RealtimeConfig {
            fifo_priority: 80,
            lock_memory: true,
            cpu: None,
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FailsafeAction {
    /// Motors to zero at once and disarm.
    Cut,
    /// Equal PWM of `descend_pwm_fraction` × hover on all rotors for `descend_time_s`, then cut.
    Descend,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Recovery {
    /// A failsafe lasts until the adapter is restarted.
    Latch,
    /// Control resumes once the stream is healthy again for `recover_after_healthy_s`
    /// (after a cut, through the arming sequence again).
    Resume,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SafetyConfig {
    /// Arm only after the stream has been healthy this long, s.
    pub arm_after_healthy_s: f64,
    /// The stream is stale when no new valid sample came for more than this many periods.
    pub stale_after_periods: u32,
    pub failsafe: FailsafeAction,
    pub descend_pwm_fraction: f64,
    pub descend_time_s: f64,
    pub recovery: Recovery,
    pub recover_after_healthy_s: f64,
    /// Re-send the arm request this often until the vehicle confirms, s.
    pub arm_retry_s: f64,
}

impl Default for SafetyConfig {
    fn default() -> Self {
        SafetyConfig {
            arm_after_healthy_s: 0.5,
            stale_after_periods: 20,
            failsafe: FailsafeAction::Descend,
            descend_pwm_fraction: 0.95,
            descend_time_s: 2.0,
            recovery: Recovery::Latch,
            recover_after_healthy_s: 0.5,
            arm_retry_s: 0.2,
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum OnFull {
    /// Count and drop the record (never stall a real-time loop).
    Drop,
    /// Wait for the writer (lockstep: there is no deadline to miss).
    Wait,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct LogConfig {
    /// CSV file; none = no flight log.
    pub path: Option<PathBuf>,
    /// Records the queue holds (≈ 0.5 kB each).
    pub queue_capacity: usize,
    pub flush_interval_s: f64,
    /// Default: drop in real time, wait in lockstep.
    pub on_full: Option<OnFull>,
}

impl Default for LogConfig {
    fn default() -> Self {
        LogConfig {
            path: None,
            queue_capacity: 16384,
            flush_interval_s: 0.25,
            on_full: None,
        }
    }
}

/// Setpoint used when `controller.reference = "inputs"`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct HoldReference {
    pub x: f64,
    pub y: f64,
    pub z: f64,
    pub psi: f64,
}

impl Default for HoldReference {
    fn default() -> Self {
        HoldReference {
            x: -0.5,
            y: -0.5,
            z: 0.45,
            psi: 0.0,
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum VehicleKind {
    #[default]
    Mavlink,
    /// The plant in this process (no sockets): deterministic.
    Simulation,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum MeasurementSource {
    #[default]
    Odometry,
    HilStateQuaternion,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct MavlinkConfig {
    pub local: SocketAddr,
    pub remote: SocketAddr,
    pub system_id: u8,
    pub component_id: u8,
    pub target_system: u8,
    pub target_component: u8,
    pub source: MeasurementSource,
    /// Tangent-plane origin for `source = "hil_state_quaternion"`.
    pub origin: GeoOrigin,
    pub heartbeat_period_s: f64,
}

impl Default for MavlinkConfig {
    fn default() -> Self {
        MavlinkConfig {
            local: SocketAddr::from(([127, 0, 0, 1], 0)),
            remote: SocketAddr::from(([127, 0, 0, 1], 14560)),
            system_id: 255,
            component_id: 191,
            target_system: 1,
            target_component: 1,
            source: MeasurementSource::Odometry,
            origin: GeoOrigin::default(),
            heartbeat_period_s: 1.0,
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PlantBackendKind {
    /// `mixing_adaptive::Plant` in process.
    #[default]
    Core,
    /// The packaged plant FMU at `plant_fmu`, through the `fmi` crate importer.
    Fmu,
}

/// The simulated vehicle's physics (shared by the in-process vehicle and mac-sim-vehicle).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SimPhysics {
    pub plant_backend: PlantBackendKind,
    /// Path of QuadrotorPlant.fmu, for `plant_backend = "fmu"`.
    pub plant_fmu: Option<std::path::PathBuf>,
    /// Physics is held (vehicle on its stand at the initial state) until the first armed
    /// command; from then on it always runs.
    pub hold_until_armed: HoldUntilArmed,
    pub plant: PlantConfig,
}

/// A bool defaulting to true (serde's `default` on a bool gives false).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(transparent)]
pub struct HoldUntilArmed(pub bool);

impl Default for HoldUntilArmed {
    fn default() -> Self {
        HoldUntilArmed(true)
    }
}

#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct VehicleConfig {
    pub kind: VehicleKind,
    pub mavlink: MavlinkConfig,
    pub simulation: SimPhysics,
}

/// The adapter's whole file.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct AdapterConfig {
    pub controller: ControllerConfig,
    pub vehicle: VehicleConfig,
    #[serde(rename = "loop")]
    pub clock: LoopConfig,
    pub realtime: RealtimeConfig,
    pub safety: SafetyConfig,
    pub log: LogConfig,
    pub reference: HoldReference,
}

/// Parses TOML, naming the dotted path of the offending key on failure.
pub fn parse_toml<T: DeserializeOwned>(text: &str) -> Result<T, AdapterConfigError> {
    let de = toml::Deserializer::new(text);
    serde_path_to_error::deserialize(de).map_err(|e| {
        let path = e.path().to_string();
        let inner = e.into_inner();
        AdapterConfigError {
            field: if path == "." { "(file)".into() } else { path },
            message: inner.message().to_string(),
        }
    })
}

pub fn read_file<T: DeserializeOwned>(path: &Path) -> Result<T, AdapterConfigError> {
    let text = std::fs::read_to_string(path).map_err(|e| AdapterConfigError {
        field: "(file)".into(),
        message: format!("{}: {e}", path.display()),
    })?;
    parse_toml(&text)
}

impl AdapterConfig {
    pub fn from_toml(text: &str) -> Result<Self, AdapterConfigError> {
        let c: AdapterConfig = parse_toml(text)?;
        c.validate()?;
        Ok(c)
    }

    pub fn sample_period(&self) -> f64 {
        self.controller.sample_period
    }

    pub fn on_full(&self) -> OnFull {
        self.log.on_full.unwrap_or(match self.clock.mode {
            Clocking::Realtime => OnFull::Drop,
            Clocking::Lockstep => OnFull::Wait,
        })
    }

    /// Everything the parser cannot see: ranges, consistency, and the core's own checks.
    pub fn validate(&self) -> Result<(), AdapterConfigError> {
        Controller::new(&self.controller).map_err(|e| prefixed("controller", e))?;
        let ts = self.controller.sample_period;
        if let Some(rate) = self.clock.rate_hz {
            positive("loop.rate_hz", rate)?;
            if (rate * ts - 1.0).abs() > 1e-9 {
                return err(
                    "loop.rate_hz",
                    format!(
                        "{rate} Hz does not match controller.sample_period = {ts} s ({} Hz)",
                        1.0 / ts
                    ),
                );
            }
        }
        if let Some(d) = self.clock.flight_s {
            positive("loop.flight_s", d)?;
        }
        if let Some(d) = self.clock.max_run_s {
            positive("loop.max_run_s", d)?;
        }
        positive("loop.lockstep_timeout_s", self.clock.lockstep_timeout_s)?;
        if !(0..=99).contains(&self.realtime.fifo_priority) {
            return err(
                "realtime.fifo_priority",
                "must be in 0..=99 (0 = do not ask)",
            );
        }
        let s = &self.safety;
        non_negative("safety.arm_after_healthy_s", s.arm_after_healthy_s)?;
        if s.stale_after_periods == 0 {
            return err("safety.stale_after_periods", "must be ≥ 1");
        }
        non_negative("safety.descend_pwm_fraction", s.descend_pwm_fraction)?;
        let hover = self.controller.vehicle.hover_pwm();
        if s.descend_pwm_fraction * hover > self.controller.pwm_max {
            return err(
                "safety.descend_pwm_fraction",
                format!("{} × hover PWM exceeds pwm_max", s.descend_pwm_fraction),
            );
        }
        non_negative("safety.descend_time_s", s.descend_time_s)?;
        non_negative("safety.recover_after_healthy_s", s.recover_after_healthy_s)?;
        positive("safety.arm_retry_s", s.arm_retry_s)?;
        if self.log.queue_capacity < 2 {
            return err("log.queue_capacity", "must be ≥ 2");
        }
        positive("log.flush_interval_s", self.log.flush_interval_s)?;
        positive(
            "vehicle.mavlink.heartbeat_period_s",
            self.vehicle.mavlink.heartbeat_period_s,
        )?;
        if self.vehicle.kind == VehicleKind::Simulation {
            Plant::new(&self.vehicle.simulation.plant)
                .map_err(|e| prefixed("vehicle.simulation.plant", e))?;
        }
        Ok(())
    }
}

/// Which message the simulated vehicle sends its state in.
pub type SimMessage = MeasurementSource;

/// Fault injection of mac-sim-vehicle (all off by default; seeded, so reproducible).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct FaultConfig {
    pub seed: u64,
    /// Probability that a datagram is lost, each direction.
    pub loss_rate: f64,
    /// Added one-way delay of outgoing datagrams, s.
    pub delay_s: f64,
    /// Probability that an outgoing datagram has one byte flipped.
    pub corrupt_rate: f64,
    /// Stop sending at this simulated time, s (none = no stall).
    pub stall_start_s: Option<f64>,
    /// Length of the stall in wall time, s.
    pub stall_duration_s: f64,
    /// Repeat the stall this often (simulated time), s; none = once.
    pub stall_repeat_s: Option<f64>,
}

/// mac-sim-vehicle's whole file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SimServerConfig {
    pub bind: SocketAddr,
    pub mode: Clocking,
    pub sample_period: f64,
    pub message: SimMessage,
    pub origin: GeoOrigin,
    pub system_id: u8,
    pub component_id: u8,
    /// Stop after this much wall time, s (none = until a signal or idle).
    pub max_run_s: Option<f64>,
    /// Stop when the adapter has been silent this long after first contact, s.
    pub idle_timeout_s: f64,
    /// Lockstep: re-send the current sample if no command came within this wall time, s.
    pub resend_after_s: f64,
    pub heartbeat_period_s: f64,
    pub physics: SimPhysics,
    pub faults: FaultConfig,
}

impl Default for SimServerConfig {
    fn default() -> Self {
        SimServerConfig {
            bind: SocketAddr::from(([127, 0, 0, 1], 14560)),
            mode: Clocking::Lockstep,
            sample_period: 5e-4,
            message: SimMessage::Odometry,
            origin: GeoOrigin::default(),
            system_id: 1,
            component_id: 1,
            max_run_s: None,
            idle_timeout_s: 2.0,
            resend_after_s: 0.02,
            heartbeat_period_s: 1.0,
            physics: SimPhysics::default(),
            faults: FaultConfig::default(),
        }
    }
}

impl SimServerConfig {
    pub fn from_toml(text: &str) -> Result<Self, AdapterConfigError> {
        let c: SimServerConfig = parse_toml(text)?;
        c.validate()?;
        Ok(c)
    }

    pub fn validate(&self) -> Result<(), AdapterConfigError> {
        positive("sample_period", self.sample_period)?;
        positive("idle_timeout_s", self.idle_timeout_s)?;
        positive("resend_after_s", self.resend_after_s)?;
        positive("heartbeat_period_s", self.heartbeat_period_s)?;
        if let Some(d) = self.max_run_s {
            positive("max_run_s", d)?;
        }
        let f = &self.faults;
        for (name, p) in [
            ("faults.loss_rate", f.loss_rate),
            ("faults.corrupt_rate", f.corrupt_rate),
        ] {
            if !(0.0..=1.0).contains(&p) {
                return err(name, format!("{p} is not a probability in [0, 1]"));
            }
        }
        non_negative("faults.delay_s", f.delay_s)?;
        non_negative("faults.stall_duration_s", f.stall_duration_s)?;
        if let Some(s) = f.stall_start_s {
            non_negative("faults.stall_start_s", s)?;
        }
        if let Some(r) = f.stall_repeat_s {
            positive("faults.stall_repeat_s", r)?;
        }
        Plant::new(&self.physics.plant).map_err(|e| prefixed("physics.plant", e))?;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn empty_file_is_the_default() {
        assert_eq!(
            AdapterConfig::from_toml("").unwrap(),
            AdapterConfig::default()
        );
        assert!(
            AdapterConfig::default()
                .vehicle
                .simulation
                .hold_until_armed
                .0
        );
    }
}
