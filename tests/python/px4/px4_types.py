"""PX4's uORB messages for the stand-in vehicle, written from PX4/px4_msgs release/1.16 (commit
392e831c1f659429ca83902e66820d7094591410, PX4 v1.16) independently of the Rust crate: every field
of each message, in order, with the DDS type names of PX4's uXRCE-DDS bridge."""

from dataclasses import dataclass, field

import cyclonedds.idl.types as t
from cyclonedds.idl import IdlStruct

NAN = float("nan")


def _floats(n, value=0.0):
    return field(default_factory=lambda: [value] * n)


@dataclass
class OffboardControlMode(IdlStruct, typename="px4_msgs::msg::dds_::OffboardControlMode_"):
    timestamp: t.uint64 = 0
    position: bool = False
    velocity: bool = False
    acceleration: bool = False
    attitude: bool = False
    body_rate: bool = False
    thrust_and_torque: bool = False
    direct_actuator: bool = False


@dataclass
class ActuatorMotors(IdlStruct, typename="px4_msgs::msg::dds_::ActuatorMotors_"):
    timestamp: t.uint64 = 0
    timestamp_sample: t.uint64 = 0
    reversible_flags: t.uint16 = 0
    control: t.array[t.float32, 12] = _floats(12, NAN)


@dataclass
class VehicleCommand(IdlStruct, typename="px4_msgs::msg::dds_::VehicleCommand_"):
    timestamp: t.uint64 = 0
    param1: t.float32 = 0.0
    param2: t.float32 = 0.0
    param3: t.float32 = 0.0
    param4: t.float32 = 0.0
    param5: t.float64 = 0.0
    param6: t.float64 = 0.0
    param7: t.float32 = 0.0
    command: t.uint32 = 0
    target_system: t.uint8 = 0
    target_component: t.uint8 = 0
    source_system: t.uint8 = 0
    source_component: t.uint16 = 0
    confirmation: t.uint8 = 0
    from_external: bool = False


@dataclass
class VehicleCommandAck(IdlStruct, typename="px4_msgs::msg::dds_::VehicleCommandAck_"):
    timestamp: t.uint64 = 0
    command: t.uint32 = 0
    result: t.uint8 = 0
    result_param1: t.uint8 = 0
    result_param2: t.int32 = 0
    target_system: t.uint8 = 0
    target_component: t.uint16 = 0
    from_external: bool = False


@dataclass
class TimesyncStatus(IdlStruct, typename="px4_msgs::msg::dds_::TimesyncStatus_"):
    timestamp: t.uint64 = 0
    source_protocol: t.uint8 = 0
    remote_timestamp: t.uint64 = 0
    observed_offset: t.int64 = 0
    estimated_offset: t.int64 = 0
    round_trip_time: t.uint32 = 0


@dataclass
class VehicleOdometry(IdlStruct, typename="px4_msgs::msg::dds_::VehicleOdometry_"):
    timestamp: t.uint64 = 0
    timestamp_sample: t.uint64 = 0
    pose_frame: t.uint8 = 0
    position: t.array[t.float32, 3] = _floats(3)
    q: t.array[t.float32, 4] = _floats(4)
    velocity_frame: t.uint8 = 0
    velocity: t.array[t.float32, 3] = _floats(3)
    angular_velocity: t.array[t.float32, 3] = _floats(3)
    position_variance: t.array[t.float32, 3] = _floats(3)
    orientation_variance: t.array[t.float32, 3] = _floats(3)
    velocity_variance: t.array[t.float32, 3] = _floats(3)
    reset_counter: t.uint8 = 0
    quality: t.int8 = 0


@dataclass
class VehicleStatus(IdlStruct, typename="px4_msgs::msg::dds_::VehicleStatus_"):
    """MESSAGE_VERSION 1: the topic is fmu/out/vehicle_status_v1."""

    timestamp: t.uint64 = 0
    armed_time: t.uint64 = 0
    takeoff_time: t.uint64 = 0
    arming_state: t.uint8 = 0
    latest_arming_reason: t.uint8 = 0
    latest_disarming_reason: t.uint8 = 0
    nav_state_timestamp: t.uint64 = 0
    nav_state_user_intention: t.uint8 = 0
    nav_state: t.uint8 = 0
    executor_in_charge: t.uint8 = 0
    valid_nav_states_mask: t.uint32 = 0
    can_set_nav_states_mask: t.uint32 = 0
    failure_detector_status: t.uint16 = 0
    hil_state: t.uint8 = 0
    vehicle_type: t.uint8 = 0
    failsafe: bool = False
    failsafe_and_user_took_over: bool = False
    failsafe_defer_state: t.uint8 = 0
    gcs_connection_lost: bool = False
    gcs_connection_lost_counter: t.uint8 = 0
    high_latency_data_link_lost: bool = False
    is_vtol: bool = False
    is_vtol_tailsitter: bool = False
    in_transition_mode: bool = False
    in_transition_to_fw: bool = False
    system_type: t.uint8 = 0
    system_id: t.uint8 = 0
    component_id: t.uint8 = 0
    safety_button_available: bool = False
    safety_off: bool = False
    power_input_valid: bool = False
    usb_connected: bool = False
    open_drone_id_system_present: bool = False
    open_drone_id_system_healthy: bool = False
    parachute_system_present: bool = False
    parachute_system_healthy: bool = False
    rc_calibration_in_progress: bool = False
    calibration_enabled: bool = False
    pre_flight_checks_pass: bool = False


POSE_FRAME_NED = 1
VELOCITY_FRAME_BODY_FRD = 3
ARMING_STATE_DISARMED, ARMING_STATE_ARMED = 1, 2
NAV_POSCTL, NAV_AUTO_LAND, NAV_OFFBOARD = 2, 18, 14
CMD_DO_SET_MODE, CMD_ARM_DISARM = 176, 400
RESULT_ACCEPTED, RESULT_TEMPORARILY_REJECTED, RESULT_DENIED = 0, 1, 2
