//! The frame sizes of the serial line's bandwidth check
//! ([`mac_adapter_core::config::bandwidth`], part of validating a configuration) are the
//! `mavlink` crate's message definitions: [`frame_bytes`] of a message type, and the test that
//! the check's table agrees with them.

use mac_adapter_core::config::bandwidth::FRAME_OVERHEAD;
use mavlink::MessageData;

/// The largest MAVLink 2 frame of a message (payload not truncated), bytes.
pub fn frame_bytes<M: MessageData>() -> usize {
    M::ENCODED_LEN + FRAME_OVERHEAD
}

#[cfg(test)]
mod tests {
    use super::*;
    use mac_adapter_core::config::bandwidth::{self, payload};
    use mavlink::dialects::common::{
        HEARTBEAT_DATA, HIL_ACTUATOR_CONTROLS_DATA, HIL_STATE_QUATERNION_DATA, ODOMETRY_DATA,
    };

    #[test]
    fn frame_sizes_are_the_mavlink_2_maxima() {
        // Payload lengths summed from the field types of common.xml / minimal.xml: ODOMETRY
        // 230 + 3 extension bytes (reset_counter, estimator_type, quality), HIL_STATE_QUATERNION
        // 64, HIL_ACTUATOR_CONTROLS 81, HEARTBEAT 9; plus 10 header and 2 CRC bytes.
        assert_eq!(frame_bytes::<ODOMETRY_DATA>(), 245);
        assert_eq!(frame_bytes::<HIL_STATE_QUATERNION_DATA>(), 76);
        assert_eq!(frame_bytes::<HIL_ACTUATOR_CONTROLS_DATA>(), 93);
        assert_eq!(frame_bytes::<HEARTBEAT_DATA>(), 21);
    }

    #[test]
    fn the_checks_table_is_the_dialects() {
        for (table, frame) in [
            (payload::ODOMETRY, frame_bytes::<ODOMETRY_DATA>()),
            (
                payload::HIL_STATE_QUATERNION,
                frame_bytes::<HIL_STATE_QUATERNION_DATA>(),
            ),
            (
                payload::HIL_ACTUATOR_CONTROLS,
                frame_bytes::<HIL_ACTUATOR_CONTROLS_DATA>(),
            ),
            (payload::HEARTBEAT, frame_bytes::<HEARTBEAT_DATA>()),
        ] {
            assert_eq!(bandwidth::frame_bytes(table), frame);
        }
    }
}
