//! Topic names and QoS as PX4's uXRCE-DDS client creates them (src/modules/uxrce_dds_client:
//! utilities.hpp, dds_topics.yaml, dds_topics.h.em).
//!
//! Names: `rt/[<namespace>/]fmu/{in,out}/<topic>` (ROS 2's "rt/" prefix); from PX4 v1.16 on, a
//! message with MESSAGE_VERSION > 0 gets `_v<N>` appended (VehicleStatus: v1 in PX4 v1.16 and
//! v1.17, v4 on main at the time of writing; none before v1.16).
//!
//! QoS: PX4's writers (`fmu/out`) are best effort, transient local, keep last; its readers
//! (`fmu/in`) best effort, volatile, keep last. This side matches them: best-effort readers
//! and writers, volatile (a volatile reader matches a transient-local writer).

use rustdds::policy::{Durability, History, Reliability};
use rustdds::{QosPolicies, QosPolicyBuilder};

/// The topics of the backend, for one vehicle.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct TopicNames {
    pub offboard_control_mode: String,
    pub actuator_motors: String,
    pub vehicle_command: String,
    pub vehicle_odometry: String,
    pub vehicle_status: String,
    /// VehicleCommandAck under both of its names: `vehicle_command_ack` (MESSAGE_VERSION 0, up
    /// to PX4 v1.17) and `vehicle_command_ack_v1` (main). A PX4 publishes one of them.
    pub vehicle_command_ack: [String; 2],
    /// PX4's timesync with the agent side (its round trip).
    pub timesync_status: String,
}

fn name(namespace: &str, direction: &str, topic: &str, version: u32) -> String {
    let ns = if namespace.is_empty() {
        String::new()
    } else {
        format!("{namespace}/")
    };
    let suffix = if version == 0 {
        String::new()
    } else {
        format!("_v{version}")
    };
    format!("rt/{ns}fmu/{direction}/{topic}{suffix}")
}

impl TopicNames {
    pub fn new(namespace: &str, vehicle_status_version: u32) -> Self {
        TopicNames {
            offboard_control_mode: name(namespace, "in", "offboard_control_mode", 0),
            actuator_motors: name(namespace, "in", "actuator_motors", 0),
            vehicle_command: name(namespace, "in", "vehicle_command", 0),
            vehicle_odometry: name(namespace, "out", "vehicle_odometry", 0),
            vehicle_status: name(namespace, "out", "vehicle_status", vehicle_status_version),
            vehicle_command_ack: [0, 1].map(|v| name(namespace, "out", "vehicle_command_ack", v)),
            timesync_status: name(namespace, "out", "timesync_status", 0),
        }
    }
}

/// QoS of this side's readers of `fmu/out` topics.
pub fn reader_qos(depth: i32) -> QosPolicies {
    QosPolicyBuilder::new()
        .reliability(Reliability::BestEffort)
        .durability(Durability::Volatile)
        .history(History::KeepLast { depth })
        .build()
}

/// QoS of this side's writers of `fmu/in` topics.
pub fn writer_qos() -> QosPolicies {
    QosPolicyBuilder::new()
        .reliability(Reliability::BestEffort)
        .durability(Durability::Volatile)
        .history(History::KeepLast { depth: 8 })
        .build()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_follow_the_bridge() {
        let t = TopicNames::new("", 1);
        assert_eq!(t.actuator_motors, "rt/fmu/in/actuator_motors");
        assert_eq!(t.vehicle_odometry, "rt/fmu/out/vehicle_odometry");
        assert_eq!(t.vehicle_status, "rt/fmu/out/vehicle_status_v1");
        assert_eq!(
            t.vehicle_command_ack,
            [
                "rt/fmu/out/vehicle_command_ack",
                "rt/fmu/out/vehicle_command_ack_v1"
            ]
        );
        let t = TopicNames::new("uav2", 0);
        assert_eq!(
            t.offboard_control_mode,
            "rt/uav2/fmu/in/offboard_control_mode"
        );
        assert_eq!(t.vehicle_status, "rt/uav2/fmu/out/vehicle_status");
    }
}
