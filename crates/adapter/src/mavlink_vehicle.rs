//! A vehicle over MAVLink 2 / UDP (common dialect): state in from ODOMETRY or
//! HIL_STATE_QUATERNION, PWM out as HIL_ACTUATOR_CONTROLS, HEARTBEAT both ways, arming by
//! COMMAND_LONG MAV_CMD_COMPONENT_ARM_DISARM answered by COMMAND_ACK. Frame conversion is
//! entirely in [`crate::frames`].

use crate::clock::now_ns;
use crate::config::{MavlinkConfig, MeasurementSource};
use crate::frames;
use crate::link::MavSocket;
use crate::vehicle::{LinkStats, ReadMode, ReadOutcome, Sample, Vehicle, VehicleError};
use mavlink::dialects::common::{
    MavAutopilot, MavCmd, MavMessage, MavModeFlag, MavResult, MavState, MavType, COMMAND_LONG_DATA,
    HEARTBEAT_DATA,
};
use std::time::Duration;

/// Blocking receives wake at least this often so a stop request is seen.
const WAIT_SLICE: Duration = Duration::from_millis(5);

pub struct MavlinkVehicle {
    cfg: MavlinkConfig,
    socket: Option<MavSocket>,
    lockstep: bool,
    active: bool,
    armed: bool,
    requested_arm: Option<bool>,
    confirmation: u8,
    last_time_usec: Option<u64>,
    last_heartbeat_ns: i64,
    /// Last actuator message, re-sent when a lockstep vehicle repeats its sample (our answer
    /// was lost).
    last_command: Option<MavMessage>,
    pub resent_commands: u64,
    stats: LinkStats,
}

impl MavlinkVehicle {
    pub fn new(cfg: &MavlinkConfig) -> Self {
        MavlinkVehicle {
            cfg: cfg.clone(),
            socket: None,
            lockstep: false,
            active: false,
            armed: false,
            requested_arm: None,
            confirmation: 0,
            last_time_usec: None,
            last_heartbeat_ns: i64::MIN / 2,
            last_command: None,
            resent_commands: 0,
            stats: LinkStats::default(),
        }
    }

    fn socket(&mut self) -> Result<&mut MavSocket, VehicleError> {
        self.socket
            .as_mut()
            .ok_or_else(|| VehicleError::Io("MAVLink socket not configured".into()))
    }

    fn heartbeat(&mut self) {
        let base_mode = if self.armed {
            MavModeFlag::MAV_MODE_FLAG_SAFETY_ARMED
        } else {
            MavModeFlag::empty()
        };
        let msg = MavMessage::HEARTBEAT(HEARTBEAT_DATA {
            custom_mode: 0,
            mavtype: MavType::MAV_TYPE_ONBOARD_CONTROLLER,
            autopilot: MavAutopilot::MAV_AUTOPILOT_INVALID,
            base_mode,
            system_status: if self.active {
                MavState::MAV_STATE_ACTIVE
            } else {
                MavState::MAV_STATE_STANDBY
            },
            mavlink_version: 3,
        });
        if let Some(s) = self.socket.as_mut() {
            s.send(&msg);
        }
        self.last_heartbeat_ns = now_ns();
    }

    fn heartbeat_if_due(&mut self) {
        let period = (self.cfg.heartbeat_period_s * 1e9) as i64;
        if now_ns() - self.last_heartbeat_ns >= period {
            self.heartbeat();
        }
    }

    /// Handles one message; returns a sample if it is a new measurement.
    fn handle(&mut self, msg: MavMessage) -> Option<Sample> {
        let (time_usec, m) = match (&msg, self.cfg.source) {
            (MavMessage::ODOMETRY(o), MeasurementSource::Odometry) => {
                match frames::from_odometry(o) {
                    Ok(m) => (o.time_usec, m),
                    Err(_) => {
                        self.stats.ignored += 1;
                        return None;
                    }
                }
            }
            (MavMessage::HIL_STATE_QUATERNION(h), MeasurementSource::HilStateQuaternion) => (
                h.time_usec,
                frames::from_hil_state_quaternion(h, &self.cfg.origin),
            ),
            (MavMessage::HEARTBEAT(h), _) => {
                self.stats.heartbeats_received += 1;
                self.armed = h
                    .base_mode
                    .contains(MavModeFlag::MAV_MODE_FLAG_SAFETY_ARMED);
                return None;
            }
            (MavMessage::COMMAND_ACK(a), _)
                if a.command == MavCmd::MAV_CMD_COMPONENT_ARM_DISARM =>
            {
                if a.result == MavResult::MAV_RESULT_ACCEPTED {
                    if let Some(want) = self.requested_arm.take() {
                        self.armed = want;
                    }
                }
                return None;
            }
            _ => {
                self.stats.ignored += 1;
                return None;
            }
        };
        if self.last_time_usec.is_some_and(|last| time_usec <= last) {
            self.stats.stale_samples += 1;
            if self.lockstep && self.last_time_usec == Some(time_usec) {
                if let Some(cmd) = self.last_command.clone() {
                    self.resent_commands += 1;
                    if let Some(s) = self.socket.as_mut() {
                        s.send(&cmd);
                    }
                }
            }
            return None;
        }
        self.last_time_usec = Some(time_usec);
        Some(Sample {
            time_usec,
            measurements: m,
        })
    }
}

impl Vehicle for MavlinkVehicle {
    fn on_configure(&mut self, lockstep: bool) -> Result<(), VehicleError> {
        let socket = MavSocket::bind(
            self.cfg.local,
            Some(self.cfg.remote),
            self.cfg.system_id,
            self.cfg.component_id,
        )?;
        socket.set_wait(if lockstep { Some(WAIT_SLICE) } else { None })?;
        self.lockstep = lockstep;
        self.socket = Some(socket);
        Ok(())
    }

    fn on_activate(&mut self) -> Result<(), VehicleError> {
        self.active = true;
        self.heartbeat();
        Ok(())
    }

    fn on_deactivate(&mut self) -> Result<(), VehicleError> {
        self.active = false;
        self.heartbeat();
        Ok(())
    }

    fn read(&mut self, _t: f64, _dt: f64, mode: ReadMode) -> Result<ReadOutcome, VehicleError> {
        let mut newest = None;
        match mode {
            ReadMode::Poll => {
                // Drain everything that arrived; keep the newest measurement.
                while let Some((_, msg)) = self.socket()?.recv()? {
                    if let Some(s) = self.handle(msg) {
                        newest = Some(s);
                    }
                }
            }
            ReadMode::Wait { timeout_s } => {
                let deadline = now_ns() + (timeout_s * 1e9) as i64;
                while newest.is_none() && now_ns() < deadline {
                    if let Some((_, msg)) = self.socket()?.recv()? {
                        newest = self.handle(msg);
                    }
                }
            }
        }
        Ok(newest.map_or(ReadOutcome::Nothing, ReadOutcome::New))
    }

    fn send_pwm(
        &mut self,
        _t: f64,
        _dt: f64,
        pwm: &[f64; 4],
        armed: bool,
    ) -> Result<(), VehicleError> {
        // Stamped with the sample it answers, so a lockstep vehicle can match them.
        let time_usec = self.last_time_usec.unwrap_or(0);
        let msg = MavMessage::HIL_ACTUATOR_CONTROLS(frames::to_actuator_controls(
            pwm,
            time_usec,
            armed,
            self.lockstep,
        ));
        self.socket()?.send(&msg);
        if self.lockstep {
            self.last_command = Some(msg);
        }
        self.heartbeat_if_due();
        Ok(())
    }

    fn request_arm(&mut self, arm: bool) -> Result<(), VehicleError> {
        self.requested_arm = Some(arm);
        let msg = MavMessage::COMMAND_LONG(COMMAND_LONG_DATA {
            param1: if arm { 1.0 } else { 0.0 },
            command: MavCmd::MAV_CMD_COMPONENT_ARM_DISARM,
            target_system: self.cfg.target_system,
            target_component: self.cfg.target_component,
            confirmation: self.confirmation,
            ..Default::default()
        });
        self.confirmation = self.confirmation.wrapping_add(1);
        self.socket()?.send(&msg);
        if !arm {
            // Never wait for a disarm to be acknowledged before treating motors as off.
            self.armed = false;
        }
        Ok(())
    }

    fn is_armed(&self) -> bool {
        self.armed
    }

    fn stats(&self) -> LinkStats {
        let mut s = self.stats;
        if let Some(sock) = self.socket.as_ref() {
            s.link = sock.counters;
        }
        s
    }
}
