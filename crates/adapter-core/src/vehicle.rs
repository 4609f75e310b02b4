//! The vehicle interface, shaped like a ros2_control hardware interface:
//! configure → activate → periodic read(t, dt) / write(t, dt) → deactivate.
//!
//! Implementations (vehicle-mavlink's `MavlinkVehicle`, vehicle-px4's, mac-adapter-sim's `sim_vehicle`) only move
//! data; the lifecycle and the "no thrust unless active and armed" rule live once, in
//! [`VehicleSession`].

use crate::config::FieldError;
use crate::sample_clock::ClockCounters;
use mixing_adaptive::Measurements;
use std::fmt;

/// One measurement from the vehicle, stamped with the vehicle's own time.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Sample {
    pub time_usec: u64,
    pub measurements: Measurements,
}

/// What `read` should do when no new sample is there yet.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ReadMode {
    /// Take what has arrived, never block (real-time clocking).
    Poll,
    /// Block until a new sample arrives or `timeout_s` of wall time passes (lockstep).
    Wait { timeout_s: f64 },
}

/// Result of one `read`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ReadOutcome {
    /// A sample newer than any before.
    New(Sample),
    /// Lockstep: a sample came but was not usable (non-finite, out-of-line timestamp); it was
    /// answered, so the vehicle goes on. Not a timeout.
    Unusable,
    /// Nothing new (real time: not yet; lockstep: the wait timed out).
    Nothing,
}

/// An operator's command that arrived through the vehicle link (a GCS COMMAND_LONG).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum OperatorCommand {
    /// Disarm: in flight, land (closed-loop descent) and then disarm.
    Disarm,
    /// Forced disarm (param2 = 21196): motors off at once.
    Kill,
    /// Allow arming again after a disarm (by the vehicle, the GCS, or a refused arm).
    Rearm,
}

/// Counters of one link end (a transport's: datagrams or frames).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct LinkCounters {
    pub sent: u64,
    pub received: u64,
    /// Datagrams that were not a valid frame (bad CRC, truncated, unknown id, signed).
    pub corrupt: u64,
    /// Valid datagrams from an address other than the peer.
    pub foreign: u64,
    pub send_errors: u64,
    /// Signed frames refused: wrong key, replayed, stale or future timestamp.
    pub bad_signatures: u64,
    /// Of `bad_signatures`: timestamps more than a minute ahead of ours.
    pub future_signatures: u64,
    /// Frames not sent because our signature timestamps reached 2^48 − 1.
    pub signing_exhausted: u64,
    /// Receives interrupted by a signal (EINTR), retried.
    pub interrupted: u64,
    /// Stream links (serial): bytes skipped between frames.
    pub skipped_bytes: u64,
}

/// Link health as seen by the adapter, for every backend: what was dropped, and why.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct LinkStats {
    pub link: LinkCounters,
    /// Measurements that arrived but were not newer than the last one (duplicates, reordering).
    pub stale_samples: u64,
    /// Timestamp handling: duplicates, rejected jumps, re-based clocks, estimator resets.
    pub clock: ClockCounters,
    /// Measurements with a NaN/∞, dropped before the controller.
    pub non_finite: u64,
    /// Messages of a kind or frame the adapter does not use.
    pub ignored: u64,
    /// Valid messages for or from another system/component than the configured pair
    /// (MAVLink: telemetry with other ids; PX4: command acks addressed to someone else).
    pub misaddressed: u64,
    /// Periods whose read stopped at the drain bound with datagrams left.
    pub drain_limited: u64,
    /// Vehicle status messages (MAVLink HEARTBEAT, PX4 VehicleStatus).
    pub status_received: u64,
    /// COMMAND_LONGs addressed to the adapter (answered with COMMAND_ACK).
    pub commands_received: u64,
    /// Commands refused because their sender is not an operator (answered DENIED).
    pub foreign_commands: u64,
    /// Messages refused because signing is on and they were not signed (commands always;
    /// telemetry unless unsigned telemetry is accepted).
    pub unsigned: u64,
    /// Writers on a topic the adapter reads other than the one pinned (DDS).
    pub foreign_writers: u64,
    /// Round-trip answers (MAVLink TIMESYNC, PX4 timesync_status) not taken, by reason.
    pub round_trip_rejects: RoundTripRejects,
}

/// Why round-trip answers were not taken: each is something other than the answer to a
/// probe of ours, and taking it would let another node set the delay the controller is
/// designed for.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct RoundTripRejects {
    /// Addressed to another system or component.
    pub not_for_us: u64,
    /// From another system or component than the vehicle (MAVLink), or another writer than
    /// the pinned one (DDS).
    pub wrong_source: u64,
    /// Signing is on and the answer was not signed.
    pub unsigned: u64,
    /// Its `ts1` is no probe of ours waiting for an answer.
    pub unknown_probe: u64,
    /// A second answer to a probe already answered.
    pub repeated: u64,
    /// A round trip that cannot be one: negative, or longer than the clock believes.
    pub implausible: u64,
    /// DDS: a status not newer than the last one taken.
    pub out_of_order: u64,
}

impl RoundTripRejects {
    pub fn total(&self) -> u64 {
        self.not_for_us
            + self.wrong_source
            + self.unsigned
            + self.unknown_probe
            + self.repeated
            + self.implausible
            + self.out_of_order
    }
}

#[derive(Debug, Clone, PartialEq)]
pub enum VehicleError {
    Io(String),
    /// A configured resource that cannot be used (address in use, bad local IP): names the field.
    Config(FieldError),
    /// A call that the lifecycle state does not allow, e.g. write before activate.
    Lifecycle {
        call: &'static str,
        state: Lifecycle,
    },
    /// A thrust command while not armed.
    NotArmed,
}

impl fmt::Display for VehicleError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            VehicleError::Io(e) => write!(f, "vehicle I/O: {e}"),
            VehicleError::Config(e) => write!(f, "{e}"),
            VehicleError::Lifecycle { call, state } => {
                write!(f, "{call} is not allowed while {state:?}")
            }
            VehicleError::NotArmed => write!(f, "thrust command refused: vehicle not armed"),
        }
    }
}

impl std::error::Error for VehicleError {}

impl VehicleError {
    /// A [`VehicleError::Config`] naming `field`.
    pub fn config(field: &str, message: impl Into<String>) -> Self {
        VehicleError::Config(FieldError::new(field, message))
    }
}

impl From<std::io::Error> for VehicleError {
    fn from(e: std::io::Error) -> Self {
        VehicleError::Io(e.to_string())
    }
}

/// The raw operations a vehicle implements; call them through [`VehicleSession`].
pub trait Vehicle: Send {
    /// Open resources (sockets, files); no traffic yet.
    fn on_configure(&mut self, lockstep: bool) -> Result<(), VehicleError>;
    /// Start talking to the vehicle (heartbeats).
    fn on_activate(&mut self) -> Result<(), VehicleError>;
    /// Stop talking; resources stay open.
    fn on_deactivate(&mut self) -> Result<(), VehicleError>;
    fn read(&mut self, t: f64, dt: f64, mode: ReadMode) -> Result<ReadOutcome, VehicleError>;
    /// Send PWM u1..u4 (already clamped); `armed` false means a motors-off command.
    fn send_pwm(
        &mut self,
        t: f64,
        dt: f64,
        pwm: &[f64; 4],
        armed: bool,
    ) -> Result<(), VehicleError>;
    /// Ask the vehicle to arm or disarm; the answer shows up in [`Vehicle::is_armed`].
    fn request_arm(&mut self, arm: bool) -> Result<(), VehicleError>;
    /// The vehicle's own word on being armed (ACK / heartbeat).
    fn is_armed(&self) -> bool;
    fn stats(&self) -> LinkStats;
    /// An operator command received since the last call (GCS COMMAND_LONG).
    fn take_operator_command(&mut self) -> Option<OperatorCommand> {
        None
    }
    /// A refused arm request since the last call: the MAV_RESULT code (DENIED, FAILED, …).
    fn take_arm_refusal(&mut self) -> Option<u8> {
        None
    }
    /// Answers the last operator command (COMMAND_ACK accepted or denied).
    fn acknowledge_operator(&mut self, _accepted: bool) {}
    /// Sends a round-trip probe (MAVLink TIMESYNC); `Ok(false)`: this vehicle has none.
    fn probe_round_trip(&mut self) -> Result<bool, VehicleError> {
        Ok(false)
    }
    /// The round trip of a probe answered since the last call, s; called until `None`, so
    /// every answer of the period counts.
    fn take_round_trip(&mut self) -> Option<f64> {
        None
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Lifecycle {
    Unconfigured,
    Inactive,
    Active,
}

/// A motor command as the control loop asks for it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Command {
    MotorsOff,
    Pwm([f64; 4]),
}

/// Wraps a [`Vehicle`] with its lifecycle state and the output guard: PWM is clamped to
/// [pwm_min, pwm_max], a non-finite PWM becomes motors-off, and thrust is refused unless the
/// interface is active and the vehicle armed. Motors-off is always allowed while active.
pub struct VehicleSession<V> {
    vehicle: V,
    state: Lifecycle,
    pwm_min: f64,
    pwm_max: f64,
    /// Commands turned into motors-off because they held NaN/∞.
    pub non_finite_commands: u64,
    /// Last PWM actually sent (zeros for motors-off).
    pub last_sent: [f64; 4],
}

impl<V: Vehicle> VehicleSession<V> {
    pub fn new(vehicle: V, pwm_min: f64, pwm_max: f64) -> Self {
        VehicleSession {
            vehicle,
            state: Lifecycle::Unconfigured,
            pwm_min,
            pwm_max,
            non_finite_commands: 0,
            last_sent: [0.0; 4],
        }
    }

    pub fn state(&self) -> Lifecycle {
        self.state
    }

    pub fn vehicle(&self) -> &V {
        &self.vehicle
    }

    fn require(&self, call: &'static str, want: Lifecycle) -> Result<(), VehicleError> {
        if self.state == want {
            Ok(())
        } else {
            Err(VehicleError::Lifecycle {
                call,
                state: self.state,
            })
        }
    }

    pub fn configure(&mut self, lockstep: bool) -> Result<(), VehicleError> {
        self.require("configure", Lifecycle::Unconfigured)?;
        self.vehicle.on_configure(lockstep)?;
        self.state = Lifecycle::Inactive;
        Ok(())
    }

    pub fn activate(&mut self) -> Result<(), VehicleError> {
        self.require("activate", Lifecycle::Inactive)?;
        self.vehicle.on_activate()?;
        self.state = Lifecycle::Active;
        Ok(())
    }

    pub fn deactivate(&mut self) -> Result<(), VehicleError> {
        self.require("deactivate", Lifecycle::Active)?;
        self.vehicle.on_deactivate()?;
        self.state = Lifecycle::Inactive;
        Ok(())
    }

    pub fn read(&mut self, t: f64, dt: f64, mode: ReadMode) -> Result<ReadOutcome, VehicleError> {
        self.require("read", Lifecycle::Active)?;
        self.vehicle.read(t, dt, mode)
    }

    pub fn write(&mut self, t: f64, dt: f64, cmd: &Command) -> Result<(), VehicleError> {
        self.require("write", Lifecycle::Active)?;
        let pwm = match cmd {
            Command::Pwm(p) if p.iter().all(|u| u.is_finite()) => {
                if !self.vehicle.is_armed() {
                    return Err(VehicleError::NotArmed);
                }
                Some(p.map(|u| u.clamp(self.pwm_min, self.pwm_max)))
            }
            Command::Pwm(_) => {
                self.non_finite_commands += 1;
                None
            }
            Command::MotorsOff => None,
        };
        let armed = pwm.is_some();
        let pwm = pwm.unwrap_or([0.0; 4]);
        self.last_sent = pwm;
        self.vehicle.send_pwm(t, dt, &pwm, armed)
    }

    pub fn request_arm(&mut self, arm: bool) -> Result<(), VehicleError> {
        self.require("request_arm", Lifecycle::Active)?;
        self.vehicle.request_arm(arm)
    }

    pub fn is_armed(&self) -> bool {
        self.vehicle.is_armed()
    }

    pub fn stats(&self) -> LinkStats {
        self.vehicle.stats()
    }

    pub fn take_operator_command(&mut self) -> Option<OperatorCommand> {
        self.vehicle.take_operator_command()
    }

    pub fn take_arm_refusal(&mut self) -> Option<u8> {
        self.vehicle.take_arm_refusal()
    }

    pub fn acknowledge_operator(&mut self, accepted: bool) {
        self.vehicle.acknowledge_operator(accepted)
    }

    pub fn probe_round_trip(&mut self) -> Result<bool, VehicleError> {
        self.require("probe_round_trip", Lifecycle::Active)?;
        self.vehicle.probe_round_trip()
    }

    pub fn take_round_trip(&mut self) -> Option<f64> {
        self.vehicle.take_round_trip()
    }
}

/// A boxed vehicle is a vehicle: a binary picks the kind from its file at run time.
impl<V: Vehicle + ?Sized> Vehicle for Box<V> {
    fn on_configure(&mut self, lockstep: bool) -> Result<(), VehicleError> {
        (**self).on_configure(lockstep)
    }
    fn on_activate(&mut self) -> Result<(), VehicleError> {
        (**self).on_activate()
    }
    fn on_deactivate(&mut self) -> Result<(), VehicleError> {
        (**self).on_deactivate()
    }
    fn read(&mut self, t: f64, dt: f64, mode: ReadMode) -> Result<ReadOutcome, VehicleError> {
        (**self).read(t, dt, mode)
    }
    fn send_pwm(
        &mut self,
        t: f64,
        dt: f64,
        pwm: &[f64; 4],
        armed: bool,
    ) -> Result<(), VehicleError> {
        (**self).send_pwm(t, dt, pwm, armed)
    }
    fn request_arm(&mut self, arm: bool) -> Result<(), VehicleError> {
        (**self).request_arm(arm)
    }
    fn is_armed(&self) -> bool {
        (**self).is_armed()
    }
    fn stats(&self) -> LinkStats {
        (**self).stats()
    }
    fn take_operator_command(&mut self) -> Option<OperatorCommand> {
        (**self).take_operator_command()
    }
    fn take_arm_refusal(&mut self) -> Option<u8> {
        (**self).take_arm_refusal()
    }
    fn acknowledge_operator(&mut self, accepted: bool) {
        (**self).acknowledge_operator(accepted)
    }
    fn probe_round_trip(&mut self) -> Result<bool, VehicleError> {
        (**self).probe_round_trip()
    }
    fn take_round_trip(&mut self) -> Option<f64> {
        (**self).take_round_trip()
    }
}
