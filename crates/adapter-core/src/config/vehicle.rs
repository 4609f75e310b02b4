//! `[vehicle]`: which vehicle, its MAVLink link (UDP or serial) and its motors.

use super::error::{err, positive, FieldError};
use super::mavlink::{AuthorityConfig, GeoOrigin, SigningConfig};
use crate::motors::MotorConfig;
use serde::{Deserialize, Serialize};
use std::net::SocketAddr;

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
    pub(super) fn validate(&self) -> Result<(), FieldError> {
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
    /// Who may arm, re-arm, disarm or kill (vehicle-mavlink's `protocol::authority`).
    pub authority: AuthorityConfig,
    /// MAVLink 2 message signing (vehicle-mavlink's `protocol::signing`); none = off.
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

    pub(super) fn validate(&self) -> Result<(), FieldError> {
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

#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct VehicleConfig {
    pub kind: VehicleKind,
    pub mavlink: MavlinkConfig,
    pub serial: SerialConfig,
    /// The paper's u1..u4 → the target's motor outputs (order, thrust curve, idle, range).
    pub motors: MotorConfig,
    /// The in-process simulation's physics (`kind = "simulation"`): the simulator's own
    /// section, read and checked by mac-adapter-sim, so the flight configuration does not
    /// know the simulator's settings.
    pub simulation: toml::Table,
}

impl VehicleConfig {
    pub(super) fn validate(&self) -> Result<(), FieldError> {
        self.mavlink.validate()?;
        self.motors.validate("vehicle.motors")?;
        match self.kind {
            VehicleKind::Serial => self.serial.validate()?,
            VehicleKind::Simulation | VehicleKind::Mavlink => {}
        }
        Ok(())
    }
}
