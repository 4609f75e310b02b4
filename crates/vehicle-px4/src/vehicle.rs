//! [`Px4Vehicle`]: PX4 in offboard mode with direct actuator control, as a
//! [`mac_adapter_core::vehicle::Vehicle`].
//!
//! - state in from VehicleOdometry (stamped by `timestamp_sample`, reset by `reset_counter`);
//! - PWM out as ActuatorMotors in the airframe's motor order (`px4.layout`; NaN = motors off);
//! - arming: VehicleCommand DO_SET_MODE (offboard), then COMPONENT_ARM_DISARM; a refusal of
//!   either in VehicleCommandAck is the vehicle refusing the arm;
//! - "armed" is the vehicle's own word in VehicleStatus: armed *and* in offboard. A disarm by
//!   the vehicle or a switch out of offboard (RC, failsafe, GCS) reads as a vehicle disarm, and
//!   the loop stops flying exactly as with the MAVLink backend.

use crate::bridge::{ArmingAck, Bridge, Outgoing};
use crate::config::Px4Config;
use crate::convert::{from_odometry, px4_motors, to_controls};
use crate::msgs::{
    VehicleCommand, VehicleOdometry, ARMING_STATE_ARMED, MODE_FLAG_CUSTOM_MODE_ENABLED,
    NAVIGATION_STATE_OFFBOARD, PX4_CUSTOM_MAIN_MODE_OFFBOARD, VEHICLE_CMD_COMPONENT_ARM_DISARM,
    VEHICLE_CMD_DO_SET_MODE, VEHICLE_CMD_RESULT_ACCEPTED, VEHICLE_CMD_RESULT_DENIED,
    VEHICLE_CMD_RESULT_IN_PROGRESS,
};
use mac_adapter::flight_loop::clock::now_ns;
use mac_adapter_core::motors::MotorConfig;
use mac_adapter_core::sample_gate::{Gated, SampleGate};
use mac_adapter_core::vehicle::{LinkStats, ReadMode, ReadOutcome, Vehicle, VehicleError};
use std::sync::atomic::Ordering;
use std::time::Duration;

/// Lockstep waits poll the queue this often.
const WAIT_SLICE: Duration = Duration::from_micros(50);

pub struct Px4Vehicle {
    cfg: Px4Config,
    motors: MotorConfig,
    bridge: Option<Bridge>,
    /// The sample check; its answer time stamps the motor commands.
    gate: SampleGate,
    /// Our own disarm request holds "not armed" until we ask to arm again (the vehicle's status
    /// may still say armed for a while).
    disarm_requested: bool,
    /// An arm request is outstanding: a refusal of its mode switch or of the arm itself, in
    /// `vehicle_command_ack`, ends it (reported once).
    arm_pending: bool,
    /// Sequence number of the last [`ArmingAck`] looked at.
    ack_seen: u32,
    /// An arm request refused here: another writer than the vehicle's on a topic read.
    refused_untrusted: bool,
    lockstep: bool,
    /// Lockstep: the last motor command, re-sent when the vehicle repeats its sample (our
    /// answer was lost: DDS here is best effort).
    last_motors: Option<Outgoing>,
    pub resent_commands: u64,
    /// `Shared::timesync_received` when the loop last took a round trip.
    timesync_seen: u64,
    stats: LinkStats,
}

impl Px4Vehicle {
    /// Checks the configuration; DDS starts at configure.
    pub fn open(cfg: &Px4Config) -> Result<Self, VehicleError> {
        cfg.validate().map_err(VehicleError::Config)?;
        Ok(Px4Vehicle {
            cfg: cfg.clone(),
            motors: px4_motors(cfg.layout),
            bridge: None,
            gate: SampleGate::new(cfg.max_time_jump_s, cfg.rebase_after_samples),
            disarm_requested: false,
            arm_pending: false,
            ack_seen: 0,
            refused_untrusted: false,
            lockstep: false,
            last_motors: None,
            resent_commands: 0,
            timesync_seen: 0,
            stats: LinkStats::default(),
        })
    }

    fn bridge(&mut self) -> Result<&mut Bridge, VehicleError> {
        self.bridge
            .as_mut()
            .ok_or_else(|| VehicleError::Io("PX4 DDS bridge not configured".into()))
    }

    /// One odometry message through the sample check (`None`: not a state this backend reads).
    fn judge(&mut self, o: &VehicleOdometry) -> Option<Gated> {
        let Ok(m) = from_odometry(o) else {
            self.stats.ignored += 1;
            return None;
        };
        let time_usec = if o.timestamp_sample != 0 {
            o.timestamp_sample
        } else {
            o.timestamp
        };
        let gated = self.gate.check(time_usec, Some(o.reset_counter), m);
        if gated == Gated::Repeat {
            if let (true, Some(m), Some(b)) =
                (self.lockstep, self.last_motors, self.bridge.as_mut())
            {
                b.send(m);
                self.resent_commands += 1;
            }
        }
        Some(gated)
    }

    /// Real time: everything queued; the newest fresh sample wins.
    fn drain(&mut self) -> Result<ReadOutcome, VehicleError> {
        let mut newest = None;
        while let Ok(o) = self.bridge()?.odometry.pop() {
            if let Some(Gated::Sample(s)) = self.judge(&o) {
                newest = Some(s);
            }
        }
        Ok(newest.map_or(ReadOutcome::Nothing, ReadOutcome::New))
    }

    /// Lockstep: the next sample, or nothing after `timeout_s`.
    fn wait(&mut self, timeout_s: f64) -> Result<ReadOutcome, VehicleError> {
        let deadline = now_ns() + (timeout_s * 1e9) as i64;
        loop {
            while let Ok(o) = self.bridge()?.odometry.pop() {
                match self.judge(&o) {
                    Some(Gated::Sample(s)) => return Ok(ReadOutcome::New(s)),
                    Some(Gated::Unusable) => return Ok(ReadOutcome::Unusable),
                    Some(Gated::Repeat) | None => {}
                }
            }
            if now_ns() >= deadline {
                return Ok(ReadOutcome::Nothing);
            }
            std::thread::sleep(WAIT_SLICE);
        }
    }

    fn command(&self, command: u32, param1: f32, param2: f32) -> VehicleCommand {
        VehicleCommand {
            command,
            param1,
            param2,
            target_system: self.cfg.target_system,
            target_component: self.cfg.target_component,
            source_system: self.cfg.system_id,
            source_component: self.cfg.component_id as u16,
            from_external: true,
            ..VehicleCommand::default()
        }
    }
}

impl Vehicle for Px4Vehicle {
    fn on_configure(&mut self, lockstep: bool) -> Result<(), VehicleError> {
        self.lockstep = lockstep;
        self.bridge = Some(Bridge::start(&self.cfg)?);
        Ok(())
    }

    fn on_activate(&mut self) -> Result<(), VehicleError> {
        let b = self.bridge()?;
        b.alive();
        b.shared.active.store(true, Ordering::Relaxed);
        Ok(())
    }

    fn on_deactivate(&mut self) -> Result<(), VehicleError> {
        self.bridge()?.shared.active.store(false, Ordering::Relaxed);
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
        let control = to_controls(pwm, armed, &self.motors);
        let timestamp_sample = self.gate.answer_time_usec();
        let out = Outgoing::Motors {
            control,
            timestamp_sample,
        };
        let b = self.bridge()?;
        b.alive();
        b.send(out);
        if self.lockstep {
            self.last_motors = Some(out);
        }
        Ok(())
    }

    fn request_arm(&mut self, arm: bool) -> Result<(), VehicleError> {
        let shared = &self.bridge()?.shared;
        if arm {
            // Never arm while someone besides the vehicle publishes what the loop reads.
            let others = shared.foreign_present.load(Ordering::Relaxed);
            if others > 0 {
                eprintln!("mac-px4: arm refused: {others} writer(s) besides the vehicle's on the topics read (see above); motors stay off until they are gone and the operator re-arms (SIGUSR1)");
                self.refused_untrusted = true;
                return Ok(());
            }
        }
        shared.holding.store(arm, Ordering::Relaxed);
        if arm {
            // Offboard first: PX4 arms in offboard only with the proof of life already flowing.
            let mode = self.command(
                VEHICLE_CMD_DO_SET_MODE,
                MODE_FLAG_CUSTOM_MODE_ENABLED,
                PX4_CUSTOM_MAIN_MODE_OFFBOARD,
            );
            self.bridge()?.send(Outgoing::Command(mode));
            self.disarm_requested = false;
            self.arm_pending = true;
        } else {
            self.arm_pending = false;
            // Never wait for the vehicle to confirm a disarm before treating motors as off.
            self.disarm_requested = true;
        }
        let c = self.command(
            VEHICLE_CMD_COMPONENT_ARM_DISARM,
            if arm { 1.0 } else { 0.0 },
            0.0,
        );
        self.bridge()?.send(Outgoing::Command(c));
        Ok(())
    }

    /// PX4's refusal of our arm request: of the switch to offboard (which would leave the
    /// vehicle armed in another mode) or of the arm itself. The MAV_RESULT code, once.
    fn take_arm_refusal(&mut self) -> Option<u8> {
        if std::mem::take(&mut self.refused_untrusted) {
            return Some(VEHICLE_CMD_RESULT_DENIED);
        }
        let word = self
            .bridge
            .as_ref()?
            .shared
            .arming_ack
            .load(Ordering::Acquire);
        let ack = ArmingAck::unpack(word);
        if ack.seq == self.ack_seen {
            return None;
        }
        self.ack_seen = ack.seq;
        let refused = !matches!(
            ack.result,
            VEHICLE_CMD_RESULT_ACCEPTED | VEHICLE_CMD_RESULT_IN_PROGRESS
        );
        (self.arm_pending && refused).then(|| {
            self.arm_pending = false;
            ack.result
        })
    }

    /// PX4 measures its own timesync round trip and publishes it (`timesync_status`): there is
    /// nothing to send, and each new status is one measurement.
    fn probe_round_trip(&mut self) -> Result<bool, VehicleError> {
        Ok(true)
    }

    fn take_round_trip(&mut self) -> Option<f64> {
        let s = &self.bridge.as_ref()?.shared;
        let received = s.timesync_received.load(Ordering::Acquire);
        if received == self.timesync_seen {
            return None;
        }
        self.timesync_seen = received;
        Some(s.round_trip_us.load(Ordering::Relaxed) as f64 * 1e-6)
    }

    fn is_armed(&self) -> bool {
        let Some(b) = self.bridge.as_ref() else {
            return false;
        };
        let s = &b.shared;
        !self.disarm_requested
            && s.arming_state.load(Ordering::Relaxed) == ARMING_STATE_ARMED
            && s.nav_state.load(Ordering::Relaxed) == NAVIGATION_STATE_OFFBOARD
    }

    fn stats(&self) -> LinkStats {
        let mut st = self.stats;
        self.gate.count_into(&mut st);
        if let Some(b) = self.bridge.as_ref() {
            let s = &b.shared;
            let get = |c: &std::sync::atomic::AtomicU64| c.load(Ordering::Relaxed);
            st.link.received = get(&s.odometry_received) + get(&s.status_received);
            st.link.corrupt = get(&s.corrupt);
            st.link.sent = get(&s.sent);
            st.link.send_errors = get(&s.send_errors) + get(&s.commands_dropped);
            // A full queue means the loop fell behind the stream: counted as a drain limit.
            st.drain_limited = get(&s.odometry_dropped);
            st.status_received = get(&s.status_received);
            // Acks addressed to another system or component (a GCS's, a second companion's).
            st.misaddressed = get(&s.foreign_acks);
            // Writers other than the vehicle's on a topic read, and their samples (dropped).
            st.foreign_writers = get(&s.foreign_writers);
            st.link.foreign = get(&s.foreign_samples);
            let r = &mut st.round_trip_rejects;
            r.wrong_source = get(&s.timesync_foreign);
            r.out_of_order = get(&s.timesync_out_of_order);
            r.implausible = get(&s.timesync_implausible);
        }
        st
    }
}
