//! mac-sim-vehicle's TOML file, and the simulated physics ([`SimPhysics`]) it shares with the
//! in-process vehicle, which reads it from the adapter's `[vehicle.simulation]`.

use mac_adapter_core::config::GeoOrigin;
use mac_adapter_core::config::{
    err, non_negative, parse_toml, positive, prefixed, AdapterConfig, MeasurementSource,
};
pub use mac_adapter_core::config::{Clocking, FieldError, SerialConfig};
use mac_adapter_core::motors::MotorConfig;
use mixing_adaptive::Plant;
use mixing_adaptive::PlantConfig;
use serde::{Deserialize, Serialize};
use std::net::SocketAddr;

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

impl SimPhysics {
    /// The in-process vehicle's physics: the adapter file's `[vehicle.simulation]`, checked
    /// here (errors name `vehicle.simulation.…`).
    pub fn from_adapter(cfg: &AdapterConfig) -> Result<Self, FieldError> {
        let table = toml::Value::Table(cfg.vehicle.simulation.clone());
        let physics: SimPhysics = serde_path_to_error::deserialize(table).map_err(|e| {
            let path = e.path().to_string();
            let field = if path == "." {
                "vehicle.simulation".to_string()
            } else {
                format!("vehicle.simulation.{path}")
            };
            FieldError::new(&field, e.into_inner().to_string())
        })?;
        Plant::new(&physics.plant).map_err(|e| prefixed("vehicle.simulation.plant", e))?;
        Ok(physics)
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
    /// Serial only: probability that garbage (1..=`garbage_max_bytes` bytes, never 0xFD)
    /// precedes a frame.
    pub garbage_rate: f64,
    pub garbage_max_bytes: usize,
    /// Serial only: probability that a frame is written in two parts with a pause between.
    pub split_rate: f64,
    /// From this vehicle time on, s, TIMESYNC answers come `timesync_extra_delay_s` later
    /// than the command delay: a link whose round trip grows in flight.
    pub timesync_extra_from_s: Option<f64>,
    pub timesync_extra_delay_s: f64,
}

/// mac-sim-vehicle's whole file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SimServerConfig {
    pub bind: SocketAddr,
    /// Serve over this serial port instead of UDP (`bind` is then unused).
    pub serial: Option<SerialConfig>,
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
    /// How the target's motor outputs map back to u1..u4 (the adapter's `vehicle.motors`).
    pub motors: MotorConfig,
    /// Answer TIMESYNC requests (after `physics.plant.command_delay`, as PX4 and ArduPilot
    /// answer them at once); false plays a vehicle that never does.
    pub answer_timesync: bool,
}

impl Default for SimServerConfig {
    fn default() -> Self {
        SimServerConfig {
            bind: SocketAddr::from(([127, 0, 0, 1], 14560)),
            serial: None,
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
            motors: MotorConfig::default(),
            answer_timesync: true,
        }
    }
}

impl SimServerConfig {
    pub fn from_toml(text: &str) -> Result<Self, FieldError> {
        let c: SimServerConfig = parse_toml(text)?;
        c.validate()?;
        Ok(c)
    }

    pub fn validate(&self) -> Result<(), FieldError> {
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
            ("faults.garbage_rate", f.garbage_rate),
            ("faults.split_rate", f.split_rate),
        ] {
            if !(0.0..=1.0).contains(&p) {
                return err(name, format!("{p} is not a probability in [0, 1]"));
            }
        }
        if f.garbage_max_bytes > 64 {
            return err("faults.garbage_max_bytes", "must be ≤ 64");
        }
        non_negative("faults.delay_s", f.delay_s)?;
        non_negative("faults.timesync_extra_delay_s", f.timesync_extra_delay_s)?;
        if let Some(s) = f.timesync_extra_from_s {
            non_negative("faults.timesync_extra_from_s", s)?;
        }
        non_negative("faults.stall_duration_s", f.stall_duration_s)?;
        if let Some(s) = f.stall_start_s {
            non_negative("faults.stall_start_s", s)?;
        }
        if let Some(r) = f.stall_repeat_s {
            positive("faults.stall_repeat_s", r)?;
        }
        self.motors.validate("motors")?;
        Plant::new(&self.physics.plant).map_err(|e| prefixed("physics.plant", e))?;
        Ok(())
    }
}
