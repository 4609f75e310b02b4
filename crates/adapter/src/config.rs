//! The adapter's TOML file (mac-sim-vehicle's is in the mac-adapter-sim crate). The controller
//! section is the core's `ControllerConfig` as-is; every other section is the adapter's. Unknown keys are errors, and
//! every error names its dotted field path (core errors are passed through under `controller.`).

use crate::authority::AuthorityConfig;
use crate::frames::GeoOrigin;
use crate::motors::MotorConfig;
use crate::signing::SigningConfig;
use mixing_adaptive::config::CommandDelay;
use mixing_adaptive::{ConfigError, Controller, ControllerConfig, Plant, PlantConfig};
use serde::de::DeserializeOwned;
use serde::{Deserialize, Serialize};
use std::fmt;
use std::net::SocketAddr;
use std::path::{Path, PathBuf};

/// A configuration problem, naming the field by its dotted path.
#[derive(Debug, Clone, PartialEq)]
pub struct FieldError {
    pub field: String,
    pub message: String,
}

impl fmt::Display for FieldError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: {}", self.field, self.message)
    }
}

impl std::error::Error for FieldError {}

impl FieldError {
    pub fn new(field: &str, message: impl Into<String>) -> Self {
        FieldError {
            field: field.into(),
            message: message.into(),
        }
    }
}

/// `Err` naming `field`: the one way the configuration's checks fail.
pub fn err<T>(field: &str, message: impl Into<String>) -> Result<T, FieldError> {
    Err(FieldError::new(field, message))
}

pub fn prefixed(prefix: &str, e: ConfigError) -> FieldError {
    FieldError {
        field: format!("{prefix}.{}", e.field),
        message: e.message,
    }
}

pub fn positive(field: &str, v: f64) -> Result<(), FieldError> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        err(field, format!("{v} must be a finite number > 0"))
    }
}

pub fn non_negative(field: &str, v: f64) -> Result<(), FieldError> {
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

impl LoopConfig {
    fn validate(&self, ts: f64) -> Result<(), FieldError> {
        if let Some(rate) = self.rate_hz {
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
        if let Some(d) = self.flight_s {
            positive("loop.flight_s", d)?;
        }
        if let Some(d) = self.max_run_s {
            positive("loop.max_run_s", d)?;
        }
        positive("loop.lockstep_timeout_s", self.lockstep_timeout_s)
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

impl RealtimeConfig {
    fn validate(&self) -> Result<(), FieldError> {
        if !(0..=99).contains(&self.fifo_priority) {
            return err(
                "realtime.fifo_priority",
                "must be in 0..=99 (0 = do not ask)",
            );
        }
        Ok(())
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FailsafeAction {
    /// Motors to zero at once and disarm.
    Cut,
    /// Land: closed-loop on altitude at `descend_rate_mps` while the state is valid; open-loop
    /// equal PWM (a duration planned from the last known altitude) once it is lost; then cut.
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
    /// Closed-loop descent: the altitude reference falls at this rate, m/s.
    pub descend_rate_mps: f64,
    /// Altitude of the ground in the core frame (z up), m.
    pub ground_z: f64,
    /// Closed-loop descent: landed (motors cut) within this height of the ground at rest, m.
    pub landed_height_m: f64,
    /// Open-loop descent (state lost): PWM fraction of hover while speeding up to
    /// `descend_rate_mps`; then hover PWM until the last known altitude is covered; then cut.
    pub descend_pwm_fraction: f64,
    pub recovery: Recovery,
    pub recover_after_healthy_s: f64,
    /// Re-send the arm request this often until the vehicle confirms, s.
    pub arm_retry_s: f64,
    /// Arm requests before giving up (then motors stay off until an operator re-arms).
    pub arm_max_attempts: u32,
}

impl Default for SafetyConfig {
    fn default() -> Self {
        SafetyConfig {
            arm_after_healthy_s: 0.5,
            stale_after_periods: 20,
            failsafe: FailsafeAction::Descend,
            descend_rate_mps: 0.5,
            ground_z: 0.0,
            landed_height_m: 0.05,
            descend_pwm_fraction: 0.95,
            recovery: Recovery::Latch,
            recover_after_healthy_s: 0.5,
            arm_retry_s: 0.2,
            arm_max_attempts: 10,
        }
    }
}

impl SafetyConfig {
    /// `controller`: the open-loop descent's PWM is a fraction of its hover PWM.
    fn validate(&self, controller: &ControllerConfig) -> Result<(), FieldError> {
        non_negative("safety.arm_after_healthy_s", self.arm_after_healthy_s)?;
        if self.stale_after_periods == 0 {
            return err("safety.stale_after_periods", "must be ≥ 1");
        }
        let fraction = self.descend_pwm_fraction;
        non_negative("safety.descend_pwm_fraction", fraction)?;
        if fraction * controller.vehicle.hover_pwm() > controller.pwm_max {
            return err(
                "safety.descend_pwm_fraction",
                format!("{fraction} × hover PWM exceeds pwm_max"),
            );
        }
        if fraction >= 1.0 {
            return err(
                "safety.descend_pwm_fraction",
                format!("{fraction} must be < 1 (below hover, or it would not descend)"),
            );
        }
        positive("safety.descend_rate_mps", self.descend_rate_mps)?;
        if !self.ground_z.is_finite() {
            return err("safety.ground_z", "must be finite");
        }
        non_negative("safety.landed_height_m", self.landed_height_m)?;
        non_negative(
            "safety.recover_after_healthy_s",
            self.recover_after_healthy_s,
        )?;
        positive("safety.arm_retry_s", self.arm_retry_s)?;
        if self.arm_max_attempts == 0 {
            return err("safety.arm_max_attempts", "must be ≥ 1");
        }
        Ok(())
    }
}

/// The flight envelope: a sample outside it never reaches the controller, and in flight it
/// starts the failsafe (a tilt beyond `max_tilt_rad` cuts the motors: equal thrust would drive
/// a tipped-over vehicle into the ground).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct EnvelopeConfig {
    pub enabled: bool,
    /// Position box in the core frame (x north, y west, z up), [min, max] m.
    pub x: [f64; 2],
    pub y: [f64; 2],
    pub z: [f64; 2],
    /// |θ| and |φ| limit, rad.
    pub max_tilt_rad: f64,
    /// Limit on each velocity component, m/s.
    pub max_speed_mps: f64,
    /// Limit on each Euler-angle rate, rad/s.
    pub max_rate_rad_s: f64,
}

impl Default for EnvelopeConfig {
    fn default() -> Self {
        EnvelopeConfig {
            enabled: true,
            x: [-10.0, 10.0],
            y: [-10.0, 10.0],
            z: [-1.0, 20.0],
            max_tilt_rad: 0.8,
            max_speed_mps: 5.0,
            max_rate_rad_s: 8.0,
        }
    }
}

impl EnvelopeConfig {
    fn validate(&self) -> Result<(), FieldError> {
        for (name, [lo, hi]) in [
            ("envelope.x", self.x),
            ("envelope.y", self.y),
            ("envelope.z", self.z),
        ] {
            if !(lo.is_finite() && hi.is_finite() && lo < hi) {
                return err(name, format!("[{lo}, {hi}] must be finite with min < max"));
            }
        }
        positive("envelope.max_tilt_rad", self.max_tilt_rad)?;
        positive("envelope.max_speed_mps", self.max_speed_mps)?;
        positive("envelope.max_rate_rad_s", self.max_rate_rad_s)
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

impl LogConfig {
    fn validate(&self) -> Result<(), FieldError> {
        if !(2..=MAX_QUEUE_CAPACITY).contains(&self.queue_capacity) {
            return err(
                "log.queue_capacity",
                format!(
                    "{} must be in 2..={MAX_QUEUE_CAPACITY} (records of ≈ 0.5 kB each)",
                    self.queue_capacity
                ),
            );
        }
        positive("log.flush_interval_s", self.flush_interval_s)
    }
}

/// The link's round trip, measured before arming and watched in flight (`crate::link_delay`).
/// With `controller.command_delay = "auto"` (the default in a file) the controller is designed
/// for what it measures.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct DelayConfig {
    /// The delay no round trip shows, s: the flight stack's output path and the ESCs' update.
    pub actuation_s: f64,
    /// Round-trip probes (MAVLink TIMESYNC) per second in flight (every period before).
    pub probe_hz: f64,
    /// The quantile of the wait's replies taken as the link's round trip.
    pub percentile: f64,
    /// Replies the wait must bring before an arm with `command_delay = "auto"`.
    pub min_replies: u32,
    /// In flight, this many replies in a row later than the design stands are a failsafe.
    pub late_replies_for_failsafe: u32,
}

impl Default for DelayConfig {
    fn default() -> Self {
        DelayConfig {
            actuation_s: 0.0,
            probe_hz: 50.0,
            percentile: 0.95,
            min_replies: 5,
            late_replies_for_failsafe: 5,
        }
    }
}

impl DelayConfig {
    fn validate(&self, ts: f64) -> Result<(), FieldError> {
        if !(0.0..=1.0).contains(&self.actuation_s) {
            return err(
                "delay.actuation_s",
                format!("{} must be in [0, 1] s", self.actuation_s),
            );
        }
        positive("delay.probe_hz", self.probe_hz)?;
        if self.probe_hz * ts > 1.0 {
            return err(
                "delay.probe_hz",
                format!(
                    "{} Hz is faster than the loop ({} Hz)",
                    self.probe_hz,
                    1.0 / ts
                ),
            );
        }
        if !(self.percentile > 0.0 && self.percentile <= 1.0) {
            return err(
                "delay.percentile",
                format!("{} must be in (0, 1]", self.percentile),
            );
        }
        let window = crate::link_delay::WINDOW as u32;
        if !(1..=window).contains(&self.min_replies) {
            return err("delay.min_replies", format!("must be in 1..={window}"));
        }
        if self.late_replies_for_failsafe == 0 {
            return err("delay.late_replies_for_failsafe", "must be ≥ 1");
        }
        Ok(())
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
    /// MAVLink over UDP (`vehicle.mavlink`).
    #[default]
    Mavlink,
    /// MAVLink over a serial port (`vehicle.serial`; ids, source and timing from
    /// `vehicle.mavlink`).
    Serial,
    /// The plant in this process (no sockets): deterministic (mac-adapter-inprocess only).
    Simulation,
}

/// The serial port of `vehicle.kind = "serial"`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SerialConfig {
    pub device: String,
    pub baud: u32,
    /// Start-up refuses a configuration whose periodic traffic needs more than this fraction
    /// of the line in either direction (8N1: 10 bits per byte).
    pub max_load: f64,
}

impl Default for SerialConfig {
    fn default() -> Self {
        SerialConfig {
            device: String::new(),
            baud: 921_600,
            max_load: 0.8,
        }
    }
}

impl SerialConfig {
    fn validate(&self) -> Result<(), FieldError> {
        if self.baud == 0 {
            return err("vehicle.serial.baud", "must be > 0");
        }
        if !(self.max_load > 0.0 && self.max_load <= 1.0) {
            return err(
                "vehicle.serial.max_load",
                format!("{} must be in (0, 1]", self.max_load),
            );
        }
        Ok(())
    }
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
    /// The adapter's own system id; none = the vehicle's (`target_system`), as a companion
    /// computer on the vehicle has.
    pub system_id: Option<u8>,
    /// The adapter's component id: MAV_COMP_ID_ONBOARD_COMPUTER (191) by default.
    pub component_id: u8,
    /// The vehicle (autopilot) the adapter talks to.
    pub target_system: u8,
    pub target_component: u8,
    pub source: MeasurementSource,
    /// Tangent-plane origin for `source = "hil_state_quaternion"`.
    pub origin: GeoOrigin,
    pub heartbeat_period_s: f64,
    /// Datagrams read per period at most (real time), before the rest waits a period.
    pub drain_max_datagrams: u32,
    /// Time spent reading per period at most (real time), s.
    pub drain_max_s: f64,
    /// A sample stamped further than this after the last one is not believed, s.
    pub max_time_jump_s: f64,
    /// This many consecutive, mutually consistent samples re-base the clock (reboot, jump).
    pub rebase_after_samples: u32,
    /// Who may arm, re-arm, disarm or kill ([`crate::authority`]).
    pub authority: AuthorityConfig,
    /// MAVLink 2 message signing ([`crate::signing`]); none = off.
    pub signing: Option<SigningConfig>,
}

/// MAVLink's component id of a companion computer.
pub const MAV_COMP_ID_ONBOARD_COMPUTER: u8 = 191;

impl MavlinkConfig {
    /// The adapter's (system, component) on the wire.
    pub fn own_ids(&self) -> (u8, u8) {
        (
            self.system_id.unwrap_or(self.target_system),
            self.component_id,
        )
    }
}

impl Default for MavlinkConfig {
    fn default() -> Self {
        MavlinkConfig {
            local: SocketAddr::from(([127, 0, 0, 1], 0)),
            remote: SocketAddr::from(([127, 0, 0, 1], 14560)),
            system_id: None,
            component_id: MAV_COMP_ID_ONBOARD_COMPUTER,
            target_system: 1,
            target_component: 1,
            source: MeasurementSource::Odometry,
            origin: GeoOrigin::default(),
            heartbeat_period_s: 1.0,
            drain_max_datagrams: 1024,
            drain_max_s: 2e-4,
            max_time_jump_s: 1.0,
            rebase_after_samples: 5,
            authority: AuthorityConfig::default(),
            signing: None,
        }
    }
}

impl MavlinkConfig {
    fn validate(&self) -> Result<(), FieldError> {
        positive(
            "vehicle.mavlink.heartbeat_period_s",
            self.heartbeat_period_s,
        )?;
        if self.drain_max_datagrams == 0 {
            return err("vehicle.mavlink.drain_max_datagrams", "must be ≥ 1");
        }
        positive("vehicle.mavlink.drain_max_s", self.drain_max_s)?;
        positive("vehicle.mavlink.max_time_jump_s", self.max_time_jump_s)?;
        if self.rebase_after_samples == 0 {
            return err("vehicle.mavlink.rebase_after_samples", "must be ≥ 1");
        }
        self.authority.validate("vehicle.mavlink.authority")?;
        if let Some(s) = &self.signing {
            s.validate("vehicle.mavlink.signing")?;
        }
        Ok(())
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
    pub serial: SerialConfig,
    /// The paper's u1..u4 → the target's motor outputs (order, thrust curve, idle, range).
    pub motors: MotorConfig,
    pub simulation: SimPhysics,
}

impl VehicleConfig {
    fn validate(&self) -> Result<(), FieldError> {
        self.mavlink.validate()?;
        self.motors.validate("vehicle.motors")?;
        match self.kind {
            VehicleKind::Serial => self.serial.validate()?,
            VehicleKind::Simulation => {
                Plant::new(&self.simulation.plant)
                    .map_err(|e| prefixed("vehicle.simulation.plant", e))?;
            }
            VehicleKind::Mavlink => {}
        }
        Ok(())
    }
}

/// The adapter's whole file.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct AdapterConfig {
    pub controller: ControllerConfig,
    pub vehicle: VehicleConfig,
    #[serde(rename = "loop")]
    pub loop_timing: LoopConfig,
    pub realtime: RealtimeConfig,
    pub safety: SafetyConfig,
    pub envelope: EnvelopeConfig,
    pub log: LogConfig,
    pub reference: HoldReference,
    pub delay: DelayConfig,
}

/// Keys an adapter file must set: an empty file would otherwise fly the defaults at
/// SCHED_FIFO 80 against whatever answers on the default port.
const REQUIRED: [&str; 2] = ["loop.mode", "vehicle.kind"];
const REQUIRED_MAVLINK: &str = "vehicle.mavlink.remote";
const REQUIRED_SERIAL: &str = "vehicle.serial.device";

/// Largest flight-log queue (records of ≈ 0.5 kB: ≈ 130 MB, 2 min at 2 kHz).
pub const MAX_QUEUE_CAPACITY: usize = 1 << 18;

/// 1-based line and column of byte `offset` in `text`.
fn line_column(text: &str, offset: usize) -> (usize, usize) {
    let before = &text[..offset.min(text.len())];
    let line = before.matches('\n').count() + 1;
    let column = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    (line, column)
}

/// Parses TOML, naming the dotted path of the offending key and its line:column on failure.
pub fn parse_toml<T: DeserializeOwned>(text: &str) -> Result<T, FieldError> {
    let de = toml::Deserializer::new(text);
    serde_path_to_error::deserialize(de).map_err(|e| {
        let path = e.path().to_string();
        let inner = e.into_inner();
        let at = inner.span().map(|s| line_column(text, s.start));
        let message = match at {
            Some((l, c)) => format!("line {l}, column {c}: {}", inner.message()),
            None => inner.message().to_string(),
        };
        FieldError {
            field: if path == "." { "(file)".into() } else { path },
            message,
        }
    })
}

fn read_text(path: &Path) -> Result<String, FieldError> {
    std::fs::read_to_string(path).map_err(|e| FieldError {
        field: "(file)".into(),
        message: format!("{}: {e}", path.display()),
    })
}

pub fn read_file<T: DeserializeOwned>(path: &Path) -> Result<T, FieldError> {
    parse_toml(&read_text(path)?)
}

/// Whether the dotted `key` is set in the TOML `text` (which parsed already).
fn has_key(text: &str, key: &str) -> bool {
    let Ok(table) = text.parse::<toml::Table>() else {
        return false;
    };
    let mut parts = key.split('.');
    let Some(first) = parts.next() else {
        return false;
    };
    let mut value = table.get(first);
    for p in parts {
        value = value.and_then(|v| v.get(p));
    }
    value.is_some()
}

impl AdapterConfig {
    /// Parses and validates an adapter file; the keys every file must set (`REQUIRED`) must be there.
    pub fn from_toml(text: &str) -> Result<ValidConfig, FieldError> {
        let mut c: AdapterConfig = parse_toml(text)?;
        // A real link has a delay: unless the file gives one, the adapter measures it.
        if !has_key(text, "controller.command_delay") {
            c.controller.command_delay = CommandDelay::Auto;
        }
        let valid = c.validate()?;
        let mut required: Vec<&str> = REQUIRED.to_vec();
        match c.vehicle.kind {
            VehicleKind::Mavlink => required.push(REQUIRED_MAVLINK),
            VehicleKind::Serial => required.push(REQUIRED_SERIAL),
            VehicleKind::Simulation => {}
        }
        for key in required {
            if !has_key(text, key) {
                return err(
                    key,
                    "is required (the file must say how the loop is clocked and which vehicle it flies)",
                );
            }
        }
        Ok(valid)
    }

    pub fn from_file(path: &Path) -> Result<ValidConfig, FieldError> {
        Self::from_toml(&read_text(path)?)
    }

    pub fn sample_period(&self) -> f64 {
        self.controller.sample_period
    }

    /// The controller's configuration designed for `delay_samples` of command delay (the
    /// measured one, for "auto"), taking its references as inputs: the loop gives it the
    /// square, the hold point or the descent.
    pub fn controller_for(&self, delay_samples: usize) -> ControllerConfig {
        let mut c = self.controller.clone();
        c.command_delay = CommandDelay::Seconds(delay_samples as f64 * c.sample_period);
        c.reference = mixing_adaptive::config::ReferenceSource::Inputs;
        c
    }

    /// The configured design delay in samples; `None` for "auto" (measured before arming).
    pub fn configured_delay_samples(&self) -> Result<Option<usize>, FieldError> {
        match self.controller.command_delay {
            CommandDelay::Auto => Ok(None),
            CommandDelay::Seconds(_) => self
                .controller
                .delay_samples()
                .map(Some)
                .map_err(|e| prefixed("controller", e)),
        }
    }

    pub fn on_full(&self) -> OnFull {
        self.log.on_full.unwrap_or(match self.loop_timing.mode {
            Clocking::Realtime => OnFull::Drop,
            Clocking::Lockstep => OnFull::Wait,
        })
    }

    /// Everything the parser cannot see, section by section, and the core's own checks: the
    /// controller is designed here, once, and the valid configuration holds it.
    pub fn validate(&self) -> Result<ValidConfig, FieldError> {
        // "auto" is designed once measured; until then the undelayed design must hold.
        let design_samples = self.configured_delay_samples()?.unwrap_or(0);
        let controller = Controller::new(&self.controller_for(design_samples))
            .map_err(|e| prefixed("controller", e))?;
        let ts = self.controller.sample_period;
        self.delay.validate(ts)?;
        self.loop_timing.validate(ts)?;
        self.realtime.validate()?;
        self.safety.validate(&self.controller)?;
        self.envelope.validate()?;
        self.log.validate()?;
        self.vehicle.validate()?;
        if self.vehicle.kind == VehicleKind::Serial {
            crate::bandwidth::check(self)?;
        }
        Ok(ValidConfig {
            config: self.clone(),
            controller,
            design_samples,
        })
    }
}

/// A configuration that passed every check, and the controller it designs (built once, in
/// [`AdapterConfig::validate`]).
pub struct ValidConfig {
    config: AdapterConfig,
    controller: Controller,
    design_samples: usize,
}

/// The controller has no `Debug`: the configuration it was designed from tells it.
impl fmt::Debug for ValidConfig {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("ValidConfig")
            .field("config", &self.config)
            .field("design_samples", &self.design_samples)
            .finish_non_exhaustive()
    }
}

impl ValidConfig {
    pub fn config(&self) -> &AdapterConfig {
        &self.config
    }

    /// Writes the flight log to `path` instead of `log.path` (a file path is checked when the
    /// log is created, not here).
    pub fn log_to(&mut self, path: PathBuf) {
        self.config.log.path = Some(path);
    }

    /// The configuration, the designed controller, and the command delay it is designed for
    /// (samples; 0 for "auto" until the link is measured).
    pub fn into_parts(self) -> (AdapterConfig, Controller, usize) {
        (self.config, self.controller, self.design_samples)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn line_and_column_are_one_based() {
        let t = "a = 1\nbb = [\n";
        assert_eq!(line_column(t, 0), (1, 1));
        assert_eq!(line_column(t, 6), (2, 1));
        assert_eq!(line_column(t, 11), (2, 6));
    }

    #[test]
    fn the_required_keys_are_enough() {
        let c = AdapterConfig::from_toml(
            "[loop]\nmode = \"lockstep\"\n[vehicle]\nkind = \"simulation\"\n",
        )
        .unwrap();
        let c = c.config();
        assert_eq!(c.loop_timing.mode, Clocking::Lockstep);
        assert!(c.vehicle.simulation.hold_until_armed.0);
        assert!(c.envelope.enabled);
        // A file measures its link unless it gives the delay.
        assert_eq!(c.controller.command_delay, CommandDelay::Auto);
        let given = AdapterConfig::from_toml(
            "[controller]\ncommand_delay = 0.001\n[loop]\nmode = \"lockstep\"\n[vehicle]\nkind = \"simulation\"\n",
        )
        .unwrap();
        assert_eq!(
            given.config().controller.command_delay,
            CommandDelay::Seconds(0.001)
        );
    }
}
