//! What the safety state machine is in, takes and gives each period: its [`Mode`], the
//! [`Input`] of a period, the [`Output`] with the motors' [`Action`], and the run's [`Counts`].

use super::{Descent, Event};
use crate::envelope::Violation;
use crate::vehicle::OperatorCommand;

#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Mode {
    Waiting,
    Arming,
    Flying,
    /// Bringing the vehicle down (or cut), with the descent's own state.
    Failsafe(Descent),
    /// Motors off until an operator re-arms.
    Held,
    /// The final rows of the log: motors zero, then disarm.
    Shutdown,
}

impl Mode {
    /// The number in the log's `mode` column.
    pub fn code(&self) -> u8 {
        match self {
            Mode::Waiting => 0,
            Mode::Arming => 1,
            Mode::Flying => 2,
            Mode::Failsafe(_) => 3,
            Mode::Held => 4,
            Mode::Shutdown => 5,
        }
    }

    /// The mode's name, as the run report prints it.
    pub fn name(&self) -> &'static str {
        match self {
            Mode::Waiting => "Waiting",
            Mode::Arming => "Arming",
            Mode::Flying => "Flying",
            Mode::Failsafe(_) => "Failsafe",
            Mode::Held => "Held",
            Mode::Shutdown => "Shutdown",
        }
    }

    /// Before flight: the state rate is measured and arming may be refused.
    pub(super) fn disarmed(&self) -> bool {
        matches!(self, Mode::Waiting | Mode::Arming)
    }
}

/// What the motors get this period.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Action {
    MotorsOff,
    /// Run the controller on its own reference and send its PWM.
    Control,
    /// The closed-loop descent: the controller holds (x, y, ψ) and the attitude; the collective
    /// follows the vertical speed (z up, m/s): [x, y, vz, ψ].
    Descend([f64; 4]),
    /// The same PWM on all four rotors (open-loop descent).
    Equal(f64),
}

/// The last valid state the descent works from.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct State {
    pub x: f64,
    pub y: f64,
    pub z: f64,
    pub psi: f64,
    /// Vertical velocity, z up, m/s.
    pub vz: f64,
}

#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Input {
    /// A new, finite sample inside the envelope arrived this period.
    pub fresh_valid: bool,
    /// The vehicle time of that sample, µs, and the vehicle's running count of accepted
    /// samples (`LinkStats::clock.fresh`; 0 if it does not count): the state rate.
    pub sample_time_usec: u64,
    pub samples_produced: u64,
    /// Lockstep only: the wait for the sample timed out.
    pub timed_out: bool,
    pub vehicle_armed: bool,
    /// This period's sample was outside the envelope.
    pub violation: Option<Violation>,
    pub operator: Option<OperatorCommand>,
    /// The vehicle refused an arm request (MAV_RESULT code).
    pub arm_refused: Option<u8>,
    /// The link's round trip is longer than the flying design stands (`crate::link_delay`).
    pub link_too_slow: bool,
    /// The controller's last step failed (an FMU's error, a non-finite output, a step over
    /// its budget): the failsafe, open loop, never a recovery.
    pub controller_failed: bool,
    /// Last valid state (held when no valid sample came).
    pub state: State,
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Output {
    pub mode: Mode,
    pub action: Action,
    /// Some(true): send an arm request now; Some(false): a disarm request.
    pub arm_request: Option<bool>,
    /// Periods since the last new valid sample.
    pub stale_periods: u32,
    pub event: Event,
    /// The answer to this period's operator command, if there was one.
    pub operator_accepted: Option<bool>,
}

/// What the safety counted over a run (for the run report).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Counts {
    pub failsafes: u32,
    /// Times the vehicle disarmed on its own while flying.
    pub vehicle_disarms: u32,
    pub envelope_violations: u64,
    pub operator_commands: u32,
    /// Arms refused, by the vehicle or before the request (state rate, link).
    pub arm_refusals: u32,
}
