//! PX4's uORB messages as its uXRCE-DDS bridge puts them on the wire: plain CDR (XCDR1, little
//! endian), fields in the order of the `.msg` files, no keys.
//!
//! Source: PX4/px4_msgs, branch release/1.16, commit 392e831c1f659429ca83902e66820d7094591410
//! (PX4 v1.16). The fields used here are the same from release/1.15 up to main at a4a9864
//! (checked field by field); what changes between versions is VehicleStatus past `nav_state`
//! (read only up to there) and its topic name suffix (see [`crate::topics`]).
//!
//! Each struct lists every field up to the last one this crate needs, in order; the writer side
//! structs are complete. The DDS type name is `px4_msgs::msg::dds_::<Name>_` (ROS 2 convention).

use serde::{Deserialize, Serialize};

/// `VehicleStatus.arming_state` when armed.
pub const ARMING_STATE_ARMED: u8 = 2;
/// `VehicleStatus.nav_state` in offboard mode.
pub const NAVIGATION_STATE_OFFBOARD: u8 = 14;

/// `VehicleOdometry.pose_frame`.
pub const POSE_FRAME_NED: u8 = 1;
pub const POSE_FRAME_FRD: u8 = 2;
/// `VehicleOdometry.velocity_frame`.
pub const VELOCITY_FRAME_NED: u8 = 1;
pub const VELOCITY_FRAME_FRD: u8 = 2;
pub const VELOCITY_FRAME_BODY_FRD: u8 = 3;

/// `VehicleCommand.command` values (MAVLink's MAV_CMD numbers).
pub const VEHICLE_CMD_DO_SET_MODE: u32 = 176;
pub const VEHICLE_CMD_COMPONENT_ARM_DISARM: u32 = 400;
/// DO_SET_MODE param1: MAV_MODE_FLAG_CUSTOM_MODE_ENABLED; param2: PX4_CUSTOM_MAIN_MODE_OFFBOARD.
pub const MODE_FLAG_CUSTOM_MODE_ENABLED: f32 = 1.0;
pub const PX4_CUSTOM_MAIN_MODE_OFFBOARD: f32 = 6.0;

/// `VehicleCommandAck.result` values (MAVLink's MAV_RESULT numbers) that are not a refusal.
pub const VEHICLE_CMD_RESULT_ACCEPTED: u8 = 0;
pub const VEHICLE_CMD_RESULT_DENIED: u8 = 2;
pub const VEHICLE_CMD_RESULT_IN_PROGRESS: u8 = 5;

/// ActuatorMotors.NUM_CONTROLS.
pub const NUM_CONTROLS: usize = 12;

/// msg/OffboardControlMode.msg (no MESSAGE_VERSION: topic `fmu/in/offboard_control_mode`).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct OffboardControlMode {
    pub timestamp: u64,
    pub position: bool,
    pub velocity: bool,
    pub acceleration: bool,
    pub attitude: bool,
    pub body_rate: bool,
    pub thrust_and_torque: bool,
    pub direct_actuator: bool,
}

/// msg/ActuatorMotors.msg, MESSAGE_VERSION 0. `control`: [−1, 1] (motors [0, 1]); NaN = stop.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ActuatorMotors {
    pub timestamp: u64,
    pub timestamp_sample: u64,
    pub reversible_flags: u16,
    pub control: [f32; NUM_CONTROLS],
}

/// msg/VehicleCommand.msg, MESSAGE_VERSION 0.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct VehicleCommand {
    pub timestamp: u64,
    pub param1: f32,
    pub param2: f32,
    pub param3: f32,
    pub param4: f32,
    pub param5: f64,
    pub param6: f64,
    pub param7: f32,
    pub command: u32,
    pub target_system: u8,
    pub target_component: u8,
    pub source_system: u8,
    pub source_component: u16,
    pub confirmation: u8,
    pub from_external: bool,
}

/// msg/VehicleCommandAck.msg (complete): MESSAGE_VERSION 0 up to PX4 v1.17, 1 on main (the
/// same fields; only the topic name differs, see [`crate::topics`]). PX4 addresses the ack to
/// the command's source: `target_system`/`target_component` are our ids.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct VehicleCommandAck {
    pub timestamp: u64,
    pub command: u32,
    pub result: u8,
    pub result_param1: u8,
    pub result_param2: i32,
    pub target_system: u8,
    pub target_component: u16,
    pub from_external: bool,
}

/// msg/VehicleOdometry.msg, MESSAGE_VERSION 0 (complete).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct VehicleOdometry {
    pub timestamp: u64,
    pub timestamp_sample: u64,
    pub pose_frame: u8,
    pub position: [f32; 3],
    pub q: [f32; 4],
    pub velocity_frame: u8,
    pub velocity: [f32; 3],
    pub angular_velocity: [f32; 3],
    pub position_variance: [f32; 3],
    pub orientation_variance: [f32; 3],
    pub velocity_variance: [f32; 3],
    pub reset_counter: u8,
    pub quality: i8,
}

/// msg/VehicleStatus.msg up to `nav_state` (the same prefix in MESSAGE_VERSION 0 to 4); the
/// rest of the sample is not read.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct VehicleStatusHead {
    pub timestamp: u64,
    pub armed_time: u64,
    pub takeoff_time: u64,
    pub arming_state: u8,
    pub latest_arming_reason: u8,
    pub latest_disarming_reason: u8,
    pub nav_state_timestamp: u64,
    pub nav_state_user_intention: u8,
    pub nav_state: u8,
}

/// msg/TimesyncStatus.msg (no MESSAGE_VERSION: topic `fmu/out/timesync_status`): PX4's own
/// measurement of its timesync with the agent side, published by the uXRCE-DDS client.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct TimesyncStatus {
    pub timestamp: u64,
    pub source_protocol: u8,
    pub remote_timestamp: u64,
    pub observed_offset: i64,
    pub estimated_offset: i64,
    /// µs.
    pub round_trip_time: u32,
}

/// DDS type names, as the bridge registers them.
pub mod type_names {
    pub const OFFBOARD_CONTROL_MODE: &str = "px4_msgs::msg::dds_::OffboardControlMode_";
    pub const ACTUATOR_MOTORS: &str = "px4_msgs::msg::dds_::ActuatorMotors_";
    pub const VEHICLE_COMMAND: &str = "px4_msgs::msg::dds_::VehicleCommand_";
    pub const VEHICLE_COMMAND_ACK: &str = "px4_msgs::msg::dds_::VehicleCommandAck_";
    pub const VEHICLE_ODOMETRY: &str = "px4_msgs::msg::dds_::VehicleOdometry_";
    pub const VEHICLE_STATUS: &str = "px4_msgs::msg::dds_::VehicleStatus_";
    pub const TIMESYNC_STATUS: &str = "px4_msgs::msg::dds_::TimesyncStatus_";
}

#[cfg(test)]
mod tests {
    //! Byte offsets worked out by hand from the `.msg` files and the CDR alignment rule (each
    //! primitive at a multiple of its size, counted from the start of the payload).
    use super::*;
    use rustdds::no_key::{DeserializerAdapter, SerializerAdapter};
    use rustdds::{CDRDeserializerAdapter, CDRSerializerAdapter, RepresentationIdentifier};

    fn bytes<T: Serialize>(v: &T) -> Vec<u8> {
        CDRSerializerAdapter::<T>::to_bytes(v).unwrap().to_vec()
    }

    fn decode<T: serde::de::DeserializeOwned + 'static>(b: &[u8]) -> T {
        CDRDeserializerAdapter::<T>::from_bytes(b, RepresentationIdentifier::CDR_LE).unwrap()
    }

    #[test]
    fn offboard_control_mode_is_a_u64_and_seven_bools() {
        let b = bytes(&OffboardControlMode {
            timestamp: 0x0102_0304_0506_0708,
            direct_actuator: true,
            ..Default::default()
        });
        assert_eq!(b.len(), 15);
        assert_eq!(&b[..8], &[8, 7, 6, 5, 4, 3, 2, 1]);
        assert_eq!(&b[8..], &[0, 0, 0, 0, 0, 0, 1]);
    }

    #[test]
    fn actuator_motors_controls_start_at_byte_20() {
        let mut control = [f32::NAN; NUM_CONTROLS];
        control[0] = 0.5;
        control[3] = 0.25;
        let b = bytes(&ActuatorMotors {
            timestamp: 1,
            timestamp_sample: 2,
            reversible_flags: 0xABCD,
            control,
        });
        assert_eq!(b.len(), 20 + 4 * 12);
        assert_eq!(b[8], 2);
        assert_eq!(&b[16..18], &[0xCD, 0xAB]);
        assert_eq!(&b[20..24], &0.5f32.to_le_bytes());
        assert_eq!(&b[32..36], &0.25f32.to_le_bytes());
        assert!(f32::from_le_bytes(b[24..28].try_into().unwrap()).is_nan());
    }

    #[test]
    fn vehicle_command_has_its_doubles_on_8_and_its_u16_after_a_pad() {
        let b = bytes(&VehicleCommand {
            param5: 1.5,
            param6: -2.0,
            param7: 3.0,
            command: 400,
            target_system: 7,
            target_component: 8,
            source_system: 9,
            source_component: 0x0102,
            confirmation: 3,
            from_external: true,
            ..Default::default()
        });
        assert_eq!(b.len(), 56);
        assert_eq!(&b[24..32], &1.5f64.to_le_bytes());
        assert_eq!(&b[32..40], &(-2.0f64).to_le_bytes());
        assert_eq!(&b[40..44], &3.0f32.to_le_bytes());
        assert_eq!(&b[44..48], &400u32.to_le_bytes());
        assert_eq!(&b[48..51], &[7, 8, 9]);
        assert_eq!(&b[52..56], &[2, 1, 3, 1]);
    }

    #[test]
    fn vehicle_command_ack_decodes_from_hand_laid_bytes() {
        let mut b = vec![0u8; 25];
        b[8..12].copy_from_slice(&400u32.to_le_bytes());
        b[12] = 1; // result: temporarily rejected
        b[13] = 7; // result_param1
        b[16..20].copy_from_slice(&(-3i32).to_le_bytes()); // after a 2-byte pad
        b[20] = 1; // target_system
        b[22..24].copy_from_slice(&191u16.to_le_bytes()); // after a 1-byte pad
        b[24] = 1;
        let a: VehicleCommandAck = decode(&b);
        assert_eq!((a.command, a.result, a.result_param1), (400, 1, 7));
        assert_eq!(a.result_param2, -3);
        assert_eq!((a.target_system, a.target_component), (1, 191));
        assert!(a.from_external);
    }

    #[test]
    fn vehicle_odometry_decodes_from_hand_laid_bytes() {
        let mut b = vec![0u8; 114];
        b[..8].copy_from_slice(&10u64.to_le_bytes());
        b[8..16].copy_from_slice(&20u64.to_le_bytes());
        b[16] = POSE_FRAME_NED;
        b[20..24].copy_from_slice(&1.0f32.to_le_bytes()); // position[0]
        b[32..36].copy_from_slice(&0.5f32.to_le_bytes()); // q[0]
        b[48] = VELOCITY_FRAME_BODY_FRD;
        b[52..56].copy_from_slice(&2.0f32.to_le_bytes()); // velocity[0]
        b[64..68].copy_from_slice(&3.0f32.to_le_bytes()); // angular_velocity[0]
        b[112] = 4; // reset_counter
        b[113] = 0xFF; // quality −1
        let o: VehicleOdometry = decode(&b);
        assert_eq!((o.timestamp, o.timestamp_sample), (10, 20));
        assert_eq!((o.pose_frame, o.velocity_frame), (1, 3));
        assert_eq!((o.position[0], o.q[0], o.velocity[0]), (1.0, 0.5, 2.0));
        assert_eq!(o.angular_velocity[0], 3.0);
        assert_eq!((o.reset_counter, o.quality), (4, -1));
    }

    #[test]
    fn vehicle_status_head_aligns_nav_state_timestamp_on_32() {
        // Longer than the head, as a real sample is: the rest is not read.
        let mut b = vec![0u8; 90];
        b[24] = ARMING_STATE_ARMED;
        b[32..40].copy_from_slice(&77u64.to_le_bytes());
        b[40] = 2;
        b[41] = NAVIGATION_STATE_OFFBOARD;
        let s: VehicleStatusHead = decode(&b);
        assert_eq!(s.arming_state, ARMING_STATE_ARMED);
        assert_eq!(s.nav_state_timestamp, 77);
        assert_eq!((s.nav_state_user_intention, s.nav_state), (2, 14));
    }

    #[test]
    fn timesync_status_has_its_round_trip_on_byte_40() {
        // u64 @0, u8 @8, u64 @16 (padded), i64 @24, i64 @32, u32 @40.
        let t = TimesyncStatus {
            round_trip_time: 0x0102_0304,
            ..Default::default()
        };
        let b = bytes(&t);
        assert_eq!(b.len(), 44);
        assert_eq!(&b[40..44], &[4, 3, 2, 1]);
        assert_eq!(decode::<TimesyncStatus>(&b), t);
    }
}
