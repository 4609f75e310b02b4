//! The `[px4]` section: which vehicle on which DDS domain, and the proof-of-life timing.

use mac_adapter_core::config::{err, FieldError};
use mac_adapter_core::motors::MotorLayout;
use serde::{Deserialize, Serialize};
use std::net::IpAddr;

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Px4Config {
    /// DDS domain (ROS_DOMAIN_ID; PX4's UXRCE_DDS_DOM_ID), 0–232.
    pub domain_id: u16,
    /// Topic namespace (PX4's `uxrce_dds_client start -n NS` / UXRCE_DDS_NS_IDX); "" = none.
    pub namespace: String,
    /// MESSAGE_VERSION of PX4's VehicleStatus, which names its topic: 0 for PX4 ≤ v1.15
    /// (`vehicle_status`), 1 for v1.16 and v1.17 (`vehicle_status_v1`).
    pub vehicle_status_version: u32,
    /// The vehicle's MAV_SYS_ID (VehicleCommand.target_system).
    pub target_system: u8,
    /// The autopilot's component id (VehicleCommand.target_component).
    pub target_component: u8,
    /// This adapter's ids in its commands: the vehicle's system id and a companion component.
    pub system_id: u8,
    pub component_id: u8,
    /// OffboardControlMode is published at this rate, from the DDS thread, Hz (PX4 wants ≥ 2).
    pub offboard_rate_hz: f64,
    /// The proof of life stops once the control loop has not written a command for this long,
    /// s: a hung loop must let PX4's offboard-loss failsafe (COM_OF_LOSS_T) act.
    pub loop_alive_s: f64,
    /// The airframe's motor geometry (PX4's `CA_*` outputs): which ActuatorMotors control is
    /// which rotor. Required in the file (`crate::file`): a wrong guess flips the vehicle.
    pub layout: MotorLayout,
    /// Local addresses DDS may use (multicast, advertised locators); empty = all interfaces.
    pub only_networks: Vec<IpAddr>,
    /// A sample stamped further than this after the last one is not believed, s.
    pub max_time_jump_s: f64,
    /// This many consecutive, mutually consistent samples re-base the clock (reboot, jump).
    pub rebase_after_samples: u32,
}

impl Default for Px4Config {
    fn default() -> Self {
        Px4Config {
            domain_id: 0,
            namespace: String::new(),
            vehicle_status_version: 1,
            target_system: 1,
            target_component: 1,
            system_id: 1,
            component_id: 191,
            offboard_rate_hz: 10.0,
            loop_alive_s: 0.3,
            layout: MotorLayout::Paper,
            only_networks: Vec::new(),
            max_time_jump_s: 1.0,
            rebase_after_samples: 5,
        }
    }
}

/// Largest domain id whose RTPS ports (7400 + 250·id + …) fit in 16 bits.
pub const MAX_DOMAIN_ID: u16 = 232;

impl Px4Config {
    pub fn validate(&self) -> Result<(), FieldError> {
        if self.domain_id > MAX_DOMAIN_ID {
            return err(
                "px4.domain_id",
                format!("{} must be at most {MAX_DOMAIN_ID}", self.domain_id),
            );
        }
        let ns = &self.namespace;
        let ok = ns.split('/').all(|part| {
            !part.is_empty() && part.chars().all(|c| c.is_ascii_alphanumeric() || c == '_')
        });
        if !ns.is_empty() && !ok {
            return err(
                "px4.namespace",
                format!("{ns:?} must be names of letters, digits and '_', separated by single '/' (no leading or trailing '/')"),
            );
        }
        let r = self.offboard_rate_hz;
        if !(r.is_finite() && (2.0..=1000.0).contains(&r)) {
            return err(
                "px4.offboard_rate_hz",
                format!("{r} must be in [2, 1000] (PX4 needs the proof of life at 2 Hz or more)"),
            );
        }
        let a = self.loop_alive_s;
        if !(a.is_finite() && a > 0.0 && a <= 1.0) {
            return err(
                "px4.loop_alive_s",
                format!(
                    "{a} must be in (0, 1] s: below PX4's COM_OF_LOSS_T, so a hung loop is noticed"
                ),
            );
        }
        let j = self.max_time_jump_s;
        if !(j.is_finite() && j > 0.0) {
            return err(
                "px4.max_time_jump_s",
                format!("{j} must be a finite number > 0"),
            );
        }
        if self.rebase_after_samples == 0 {
            return err("px4.rebase_after_samples", "0 must be at least 1");
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn field_of(c: Px4Config) -> String {
        c.validate().unwrap_err().field
    }

    #[test]
    fn the_defaults_are_valid() {
        Px4Config::default().validate().unwrap();
    }

    #[test]
    fn each_bad_value_names_its_field() {
        let d = Px4Config::default;
        assert_eq!(
            field_of(Px4Config {
                domain_id: 233,
                ..d()
            }),
            "px4.domain_id"
        );
        for ns in ["/uav", "uav/", "a//b", "uav-1"] {
            let c = Px4Config {
                namespace: ns.into(),
                ..d()
            };
            assert_eq!(field_of(c), "px4.namespace", "{ns}");
        }
        assert!(Px4Config {
            namespace: "fleet/uav_2".into(),
            ..d()
        }
        .validate()
        .is_ok());
        assert_eq!(
            field_of(Px4Config {
                offboard_rate_hz: 1.5,
                ..d()
            }),
            "px4.offboard_rate_hz"
        );
        assert_eq!(
            field_of(Px4Config {
                loop_alive_s: 0.0,
                ..d()
            }),
            "px4.loop_alive_s"
        );
        assert_eq!(
            field_of(Px4Config {
                loop_alive_s: f64::NAN,
                ..d()
            }),
            "px4.loop_alive_s"
        );
        assert_eq!(
            field_of(Px4Config {
                max_time_jump_s: -1.0,
                ..d()
            }),
            "px4.max_time_jump_s"
        );
        assert_eq!(
            field_of(Px4Config {
                rebase_after_samples: 0,
                ..d()
            }),
            "px4.rebase_after_samples"
        );
    }
}
