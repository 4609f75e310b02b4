//! A vehicle over MAVLink 2 (common dialect), on UDP or a serial port ([`Transport`]): state in from ODOMETRY or
//! HIL_STATE_QUATERNION, PWM out as HIL_ACTUATOR_CONTROLS, HEARTBEAT both ways, arming by
//! COMMAND_LONG MAV_CMD_COMPONENT_ARM_DISARM answered by COMMAND_ACK. Frame conversion is
//! entirely in [`crate::protocol::frames`].

use crate::protocol::authority::{Authority, Refusal};
use crate::protocol::frames;
use crate::protocol::signing::{Auth, Signing};
use crate::protocol::timesync::{Answer, Probes};
use crate::transport::serial::SerialLink;
use crate::transport::udp::{MavSocket, Received};
use crate::transport::Transport;
use mac_adapter_core::config::{MavlinkConfig, MeasurementSource, SerialConfig};
use mac_adapter_core::motors::MotorConfig;
use mac_adapter_core::sample_gate::{Gated, SampleGate};
use mac_adapter_core::vehicle::{
    LinkStats, OperatorCommand, ReadMode, ReadOutcome, Vehicle, VehicleError,
};
use mavlink::dialects::common::{
    MavAutopilot, MavCmd, MavMessage, MavModeFlag, MavResult, MavState, MavType, COMMAND_ACK_DATA,
    COMMAND_LONG_DATA, HEARTBEAT_DATA, TIMESYNC_DATA,
};
use mavlink::MavHeader;
use std::time::Duration;

/// Nanoseconds on CLOCK_MONOTONIC (the clock mac-adapter's loop runs on): the heartbeat
/// period, the drain and wait bounds, and our TIMESYNC stamps in real time.
// time_t / c_long are i64 here but not on every target.
#[allow(clippy::unnecessary_cast)]
fn now_ns() -> i64 {
    let mut ts = libc::timespec {
        tv_sec: 0,
        tv_nsec: 0,
    };
    // SAFETY: `ts` is a valid out-pointer; CLOCK_MONOTONIC always exists on Linux.
    unsafe { libc::clock_gettime(libc::CLOCK_MONOTONIC, &mut ts) };
    ts.tv_sec as i64 * 1_000_000_000 + ts.tv_nsec as i64
}

/// A seed from the kernel's random source (the clock if it cannot give one).
fn random_seed() -> u64 {
    let mut seed = 0u64;
    // SAFETY: writes at most 8 bytes into `seed`.
    let n = unsafe { libc::getrandom((&mut seed as *mut u64).cast(), 8, 0) };
    if n == 8 {
        seed
    } else {
        now_ns() as u64
    }
}

/// Blocking receives wake at least this often so a stop request is seen.
const WAIT_SLICE: Duration = Duration::from_millis(5);
/// MAV_CMD_COMPONENT_ARM_DISARM param2 that forces a disarm in flight (MAVLink's "kill").
const FORCE_DISARM: f32 = 21196.0;

pub struct MavlinkVehicle {
    cfg: MavlinkConfig,
    /// The serial port to open instead of the UDP socket.
    serial: Option<SerialConfig>,
    motors: MotorConfig,
    socket: Option<Transport>,
    lockstep: bool,
    active: bool,
    armed: bool,
    requested_arm: Option<bool>,
    /// The last arm/disarm command sent and its confirmation count (0 on the first send,
    /// +1 per repeat of the same command, as MAVLink's command protocol wants).
    last_arm_command: Option<bool>,
    confirmation: u8,
    /// The sample check; its answer time stamps our commands.
    gate: SampleGate,
    last_heartbeat_ns: i64,
    /// Last actuator message, re-sent when a lockstep vehicle repeats its sample (our answer
    /// was lost).
    last_command: Option<MavMessage>,
    pub resent_commands: u64,
    operator: Option<OperatorCommand>,
    /// The GCS command that `acknowledge` answers, and its sender's system/component.
    pending_ack: Option<(MavCmd, u8, u8)>,
    arm_refusal: Option<u8>,
    /// Our TIMESYNC probes and the round trips taken for them (by the loop).
    probes: Probes,
    stats: LinkStats,
    /// Who may arm, re-arm, disarm or kill.
    authority: Authority,
}

impl MavlinkVehicle {
    /// Over UDP (`cfg.local` ↔ `cfg.remote`).
    pub fn new(cfg: &MavlinkConfig) -> Self {
        MavlinkVehicle {
            cfg: cfg.clone(),
            serial: None,
            motors: MotorConfig::default(),
            socket: None,
            lockstep: false,
            active: false,
            armed: false,
            requested_arm: None,
            last_arm_command: None,
            confirmation: 0,
            gate: SampleGate::new(cfg.max_time_jump_s, cfg.rebase_after_samples),
            last_heartbeat_ns: i64::MIN / 2,
            last_command: None,
            resent_commands: 0,
            operator: None,
            pending_ack: None,
            arm_refusal: None,
            probes: Probes::new(
                (cfg.target_system, cfg.target_component),
                cfg.own_ids(),
                cfg.signing.is_some(),
                random_seed(),
            ),
            stats: LinkStats::default(),
            authority: Authority::new(
                &cfg.authority,
                (cfg.target_system, cfg.target_component),
                cfg.signing.is_some(),
            ),
        }
    }

    /// Over the serial port `serial` (ids, source and timing from `cfg`).
    pub fn serial(cfg: &MavlinkConfig, serial: &SerialConfig) -> Self {
        MavlinkVehicle {
            serial: Some(serial.clone()),
            ..Self::new(cfg)
        }
    }

    /// Maps u1..u4 to the target's motor outputs with `motors` (default: sent as they are).
    pub fn with_motors(mut self, motors: &MotorConfig) -> Self {
        self.motors = motors.clone();
        self
    }

    fn socket(&mut self) -> Result<&mut Transport, VehicleError> {
        self.socket
            .as_mut()
            .ok_or_else(|| VehicleError::Io("MAVLink link not configured".into()))
    }

    fn open(&self) -> Result<Transport, VehicleError> {
        let (sys, comp) = self.cfg.own_ids();
        match &self.serial {
            None => MavSocket::bind(self.cfg.local, Some(self.cfg.remote), sys, comp)
                .map(Transport::Udp)
                .map_err(|e| {
                    VehicleError::config(
                        "vehicle.mavlink.local",
                        format!("cannot bind {}: {e}", self.cfg.local),
                    )
                }),
            Some(sc) => SerialLink::open(&sc.device, sc.baud, sys, comp)
                .map(Transport::Serial)
                .map_err(|e| {
                    VehicleError::config(
                        "vehicle.serial.device",
                        format!("cannot open {} at {} baud: {e}", sc.device, sc.baud),
                    )
                }),
        }
    }

    /// The key and timestamps of `[vehicle.mavlink.signing]`, if it is there.
    fn open_signing(&self) -> Result<Option<Signing>, VehicleError> {
        let Some(sc) = &self.cfg.signing else {
            return Ok(None);
        };
        Signing::open(sc, "vehicle.mavlink.signing")
            .map(Some)
            .map_err(VehicleError::Config)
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

    /// COMMAND_ACK to the system/component that sent the command.
    fn send_ack(&mut self, (command, sys, comp): (MavCmd, u8, u8), result: MavResult) {
        let ack = MavMessage::COMMAND_ACK(COMMAND_ACK_DATA {
            command,
            result,
            target_system: sys,
            target_component: comp,
            ..COMMAND_ACK_DATA::default()
        });
        if let Some(s) = self.socket.as_mut() {
            s.send(&ack);
        }
    }

    /// A COMMAND_LONG addressed to this adapter (or broadcast), from any system on the link
    /// (a GCS is routed through the vehicle).
    fn command(&mut self, from: MavHeader, c: &COMMAND_LONG_DATA, auth: Auth) {
        let sender = (c.command, from.system_id as u8, from.component_id);
        let (sys, comp) = self.cfg.own_ids();
        let to_us = (c.target_system == 0 || c.target_system == sys)
            && (c.target_component == 0 || c.target_component == comp);
        if !to_us {
            self.stats.ignored += 1;
            return;
        }
        self.stats.commands_received += 1;
        if let Err(why) = self
            .authority
            .judge(from.system_id, from.component_id, auth)
        {
            match why {
                Refusal::Foreign => self.stats.foreign_commands += 1,
                Refusal::Unsigned => self.stats.unsigned += 1,
            }
            self.send_ack(sender, MavResult::MAV_RESULT_DENIED);
            return;
        }
        if c.command != MavCmd::MAV_CMD_COMPONENT_ARM_DISARM {
            self.send_ack(sender, MavResult::MAV_RESULT_UNSUPPORTED);
            return;
        }
        let cmd = if c.param1 >= 0.5 {
            OperatorCommand::Rearm
        } else if c.param2 == FORCE_DISARM {
            OperatorCommand::Kill
        } else {
            OperatorCommand::Disarm
        };
        // A kill or disarm outranks a re-arm that came in the same period.
        if !(self.operator.is_some() && cmd == OperatorCommand::Rearm) {
            self.operator = Some(cmd);
        }
        self.pending_ack = Some(sender);
    }

    /// Handles one message from the vehicle's address.
    fn handle(&mut self, header: MavHeader, msg: MavMessage) -> Option<Gated> {
        let auth = self
            .socket
            .as_ref()
            .map_or(Auth::Unsigned, Transport::last_auth);
        if let MavMessage::COMMAND_LONG(c) = &msg {
            self.command(header, c, auth);
            return None;
        }
        // Judged on their own (source, target, signature, probe): another node's exchange
        // routed through the vehicle must not set our delay.
        if let MavMessage::TIMESYNC(t) = &msg {
            if t.tc1 != 0 {
                self.timesync_answered(header, t, auth);
            } else {
                self.stats.ignored += 1;
            }
            return None;
        }
        if auth == Auth::Unsigned
            && self
                .cfg
                .signing
                .as_ref()
                .is_some_and(|s| !s.accept_unsigned_telemetry)
        {
            self.stats.unsigned += 1;
            return None;
        }
        // Everything else must come from the configured vehicle (system and component).
        if header.system_id != self.cfg.target_system as u32
            || header.component_id != self.cfg.target_component
        {
            self.stats.misaddressed += 1;
            return None;
        }
        let (time_usec, reset_counter, m) = match (&msg, self.cfg.source) {
            (MavMessage::ODOMETRY(o), MeasurementSource::Odometry) => {
                match frames::from_odometry(o) {
                    Ok(m) => (o.time_usec, Some(o.reset_counter), m),
                    Err(_) => {
                        self.stats.ignored += 1;
                        return None;
                    }
                }
            }
            (MavMessage::HIL_STATE_QUATERNION(h), MeasurementSource::HilStateQuaternion) => (
                h.time_usec,
                None,
                frames::from_hil_state_quaternion(h, &self.cfg.origin),
            ),
            (MavMessage::HEARTBEAT(h), _) => {
                self.stats.status_received += 1;
                self.armed = h
                    .base_mode
                    .contains(MavModeFlag::MAV_MODE_FLAG_SAFETY_ARMED);
                return None;
            }
            (MavMessage::COMMAND_ACK(a), _)
                if a.command == MavCmd::MAV_CMD_COMPONENT_ARM_DISARM =>
            {
                match a.result {
                    MavResult::MAV_RESULT_ACCEPTED => {
                        if let Some(want) = self.requested_arm.take() {
                            self.armed = want;
                        }
                    }
                    MavResult::MAV_RESULT_IN_PROGRESS => {}
                    refused => {
                        if self.requested_arm.take() == Some(true) {
                            self.arm_refusal = Some(refused as u8);
                        }
                    }
                }
                return None;
            }
            _ => {
                self.stats.ignored += 1;
                return None;
            }
        };
        let gated = self.gate.check(time_usec, reset_counter, m);
        if gated == Gated::Repeat && self.lockstep {
            if let Some(cmd) = self.last_command.clone() {
                self.resent_commands += 1;
                if let Some(s) = self.socket.as_mut() {
                    s.send(&cmd);
                }
            }
        }
        Some(gated)
    }

    /// A TIMESYNC answer (tc1: the vehicle's clock, ts1: a probe's stamp echoed), taken only
    /// as the answer to a probe of ours ([`Probes`]; every refusal is counted). The round trip
    /// runs from the clock the probe kept: in real time our monotonic clock; in lockstep the
    /// vehicle time of the sample we were answering, so the round trip is in the vehicle's
    /// time, which is the only time a lockstep vehicle's delays pass in.
    fn timesync_answered(&mut self, header: MavHeader, t: &TIMESYNC_DATA, auth: Auth) {
        let (lockstep, max_jump_ns) = (self.lockstep, self.cfg.max_time_jump_s * 1e9);
        let answer = Answer {
            from: (header.system_id, header.component_id),
            to: (t.target_system, t.target_component),
            auth,
            ts1: t.ts1,
        };
        let tc1 = t.tc1;
        let _ = self.probes.answer(&answer, |sent_ns| {
            let rtt_ns = if lockstep {
                tc1.saturating_sub(sent_ns)
            } else {
                now_ns().saturating_sub(sent_ns)
            };
            // In lockstep both ends are the vehicle's clock: across its jump or reboot the
            // difference is no round trip (negative, or longer than a jump the clock believes).
            let believable = rtt_ns >= 0 && !(lockstep && rtt_ns as f64 > max_jump_ns);
            believable.then_some(rtt_ns)
        });
    }

    /// Real time: reads what has arrived, within the drain bounds; keeps the newest sample.
    fn drain(&mut self) -> Result<ReadOutcome, VehicleError> {
        let deadline = now_ns() + (self.cfg.drain_max_s * 1e9) as i64;
        let mut newest = None;
        let mut left = self.cfg.drain_max_datagrams;
        loop {
            match self.socket()?.recv()? {
                Received::Message(h, msg) => {
                    if let Some(Gated::Sample(s)) = self.handle(h, msg) {
                        newest = Some(s);
                    }
                }
                Received::Dropped => {}
                Received::Empty => break,
            }
            // At least one read per period; the bounds only stop a drain with more to come.
            left -= 1;
            if left == 0 || now_ns() >= deadline {
                self.stats.drain_limited += 1;
                break;
            }
        }
        Ok(newest.map_or(ReadOutcome::Nothing, ReadOutcome::New))
    }

    /// Lockstep: waits for the next measurement; anything else is handled on the way.
    fn wait(&mut self, timeout_s: f64) -> Result<ReadOutcome, VehicleError> {
        let deadline = now_ns() + (timeout_s * 1e9) as i64;
        while now_ns() < deadline {
            if let Received::Message(h, msg) = self.socket()?.recv()? {
                match self.handle(h, msg) {
                    Some(Gated::Sample(s)) => return Ok(ReadOutcome::New(s)),
                    Some(Gated::Unusable) => return Ok(ReadOutcome::Unusable),
                    Some(Gated::Repeat) | None => {}
                }
            }
        }
        Ok(ReadOutcome::Nothing)
    }

    /// Answers the GCS command taken with `take_operator_command`.
    pub fn acknowledge(&mut self, accepted: bool) {
        if let Some(cmd) = self.pending_ack.take() {
            let result = if accepted {
                MavResult::MAV_RESULT_ACCEPTED
            } else {
                MavResult::MAV_RESULT_DENIED
            };
            self.send_ack(cmd, result);
        }
    }
}

impl Vehicle for MavlinkVehicle {
    fn on_configure(&mut self, lockstep: bool) -> Result<(), VehicleError> {
        let mut socket = self.open()?;
        if let Some(s) = self.open_signing()? {
            socket.set_signing(s);
        }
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
        // The next run's timestamps start after this run's.
        if let Some(s) = self.socket.as_ref().and_then(Transport::signing) {
            s.persist().map_err(|e| {
                VehicleError::Io(format!("cannot keep the signing timestamps: {e}"))
            })?;
        }
        Ok(())
    }

    fn read(&mut self, _t: f64, _dt: f64, mode: ReadMode) -> Result<ReadOutcome, VehicleError> {
        match mode {
            ReadMode::Poll => self.drain(),
            ReadMode::Wait { timeout_s } => self.wait(timeout_s),
        }
    }

    fn send_pwm(
        &mut self,
        _t: f64,
        _dt: f64,
        pwm: &[f64; 4],
        armed: bool,
    ) -> Result<(), VehicleError> {
        // Stamped with the sample it answers, so a lockstep vehicle can match them.
        let time_usec = self.gate.answer_time_usec();
        let msg = MavMessage::HIL_ACTUATOR_CONTROLS(frames::to_actuator_controls(
            &self.motors.to_target(pwm, armed),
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
        // Signed frames can no longer be sent: no arm that the link cannot carry on.
        if let Some(s) = self.socket.as_ref().and_then(Transport::signing) {
            if arm && s.exhausted() {
                return Err(VehicleError::Io(s.exhausted_message()));
            }
        }
        self.requested_arm = Some(arm);
        // Confirmation counts repeats of one command; a different command starts at 0.
        if self.last_arm_command == Some(arm) {
            self.confirmation = self.confirmation.saturating_add(1);
        } else {
            self.confirmation = 0;
            self.last_arm_command = Some(arm);
        }
        let msg = MavMessage::COMMAND_LONG(COMMAND_LONG_DATA {
            param1: if arm { 1.0 } else { 0.0 },
            command: MavCmd::MAV_CMD_COMPONENT_ARM_DISARM,
            target_system: self.cfg.target_system,
            target_component: self.cfg.target_component,
            confirmation: self.confirmation,
            ..Default::default()
        });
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
            s.link = sock.counters();
        }
        self.gate.count_into(&mut s);
        s.round_trip_rejects = self.probes.rejects;
        s
    }

    fn take_operator_command(&mut self) -> Option<OperatorCommand> {
        self.operator.take()
    }

    fn take_arm_refusal(&mut self) -> Option<u8> {
        self.arm_refusal.take()
    }

    fn acknowledge_operator(&mut self, accepted: bool) {
        self.acknowledge(accepted);
    }

    fn probe_round_trip(&mut self) -> Result<bool, VehicleError> {
        let clock_ns = if self.lockstep {
            (self.gate.answer_time_usec() as i64).saturating_mul(1000)
        } else {
            now_ns()
        };
        let ts1 = self.probes.send(clock_ns);
        let msg = MavMessage::TIMESYNC(TIMESYNC_DATA {
            tc1: 0,
            ts1,
            target_system: self.cfg.target_system,
            target_component: self.cfg.target_component,
        });
        self.socket()?.send(&msg);
        Ok(true)
    }

    fn take_round_trip(&mut self) -> Option<f64> {
        self.probes.take()
    }
}
