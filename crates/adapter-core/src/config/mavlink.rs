//! The `[vehicle.mavlink]` tables that are plain data: message signing, who may command the
//! adapter, and the geodetic origin of HIL_STATE_QUATERNION. The MAVLink backend
//! (vehicle-mavlink) uses them; here they are only parsed and checked.

use super::error::{err, FieldError};
use serde::{Deserialize, Serialize};
use std::path::PathBuf;

/// Link id, timestamp (6 bytes) and signature (6 bytes) after the CRC of a signed MAVLink 2 frame.
pub const SIGNATURE_LEN: usize = 13;

/// `[vehicle.mavlink.signing]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SigningConfig {
    /// The 32-byte secret key (raw, or 64 hex digits); readable by its owner only.
    pub key_file: PathBuf,
    /// Link id of our signatures (the link's number on this system).
    #[serde(default)]
    pub link_id: u8,
    /// Still take unsigned telemetry (state, heartbeats, acks) from the vehicle. Commands are
    /// never taken unsigned.
    #[serde(default)]
    pub accept_unsigned_telemetry: bool,
    /// Where the timestamps are kept; default: the key file's path + ".timestamp".
    #[serde(default)]
    pub timestamp_file: Option<PathBuf>,
}

impl SigningConfig {
    pub fn timestamp_path(&self) -> PathBuf {
        self.timestamp_file.clone().unwrap_or_else(|| {
            let mut p = self.key_file.clone().into_os_string();
            p.push(".timestamp");
            PathBuf::from(p)
        })
    }

    pub fn validate(&self, prefix: &str) -> Result<(), FieldError> {
        if self.key_file.as_os_str().is_empty() {
            return err(&format!("{prefix}.key_file"), "must name the key file");
        }
        Ok(())
    }
}

/// A sender's (system, component) ids.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OperatorId {
    pub system: u8,
    pub component: u8,
}

/// MAVLink's ground station: system 255, MAV_COMP_ID_MISSIONPLANNER (190).
pub const GROUND_STATION: OperatorId = OperatorId {
    system: 255,
    component: 190,
};

/// `[vehicle.mavlink.authority]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct AuthorityConfig {
    /// Who may arm, re-arm, disarm or kill (besides the autopilot, if `autopilot`).
    pub operators: Vec<OperatorId>,
    /// The vehicle's own autopilot (`target_system`/`target_component`) is an operator.
    pub autopilot: bool,
}

impl Default for AuthorityConfig {
    fn default() -> Self {
        AuthorityConfig {
            operators: vec![GROUND_STATION],
            autopilot: true,
        }
    }
}

impl AuthorityConfig {
    pub fn validate(&self, prefix: &str) -> Result<(), FieldError> {
        for (i, o) in self.operators.iter().enumerate() {
            // 0 is MAVLink's broadcast id: no sender has it.
            if o.system == 0 || o.component == 0 {
                return err(
                    &format!("{prefix}.operators[{i}]"),
                    format!(
                        "{}/{}: system and component ids of a sender are 1..=255 (0 is broadcast)",
                        o.system, o.component
                    ),
                );
            }
        }
        Ok(())
    }
}

/// Local tangent-plane origin for HIL_STATE_QUATERNION (flat earth: fine over a lab's metres).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct GeoOrigin {
    pub lat_deg: f64,
    pub lon_deg: f64,
    pub alt_m: f64,
}

impl Default for GeoOrigin {
    fn default() -> Self {
        GeoOrigin {
            lat_deg: 47.397742,
            lon_deg: 8.545594,
            alt_m: 488.0,
        }
    }
}
