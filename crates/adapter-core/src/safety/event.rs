//! The transitions worth telling the operator: logged by number in the `event` column and
//! told in words by the log writer.

#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[repr(u8)]
pub enum Event {
    #[default]
    None = 0,
    ArmRequested = 1,
    Armed = 2,
    VehicleDisarmed = 3,
    FailsafeStale = 4,
    FailsafeEnvelope = 5,
    FailsafeTilt = 6,
    GcsLand = 7,
    GcsKill = 8,
    OperatorRearm = 9,
    ArmDenied = 10,
    ArmGaveUp = 11,
    OpenLoopDescent = 12,
    Landed = 13,
    DescentEnded = 14,
    Recovered = 15,
    ShutdownZero = 16,
    ShutdownDisarm = 17,
    RearmRefused = 18,
    FailsafeRoundTrip = 19,
    FailsafeController = 20,
}

impl Event {
    /// The number in the log's `event` column.
    pub fn code(self) -> u8 {
        self as u8
    }

    /// What the operator is told.
    pub fn text(self) -> &'static str {
        match self {
            Event::None => "",
            Event::ArmRequested => "stream healthy: arm requested",
            Event::Armed => "vehicle armed: flying",
            Event::VehicleDisarmed => "vehicle disarmed in flight: motors off until an operator re-arms (SIGUSR1 or GCS arm)",
            Event::FailsafeStale => "failsafe: stream stale",
            Event::FailsafeEnvelope => "failsafe: state outside the flight envelope",
            Event::FailsafeTilt => "failsafe: tilt beyond the envelope, motors cut",
            Event::GcsLand => "GCS disarm: landing, then disarm",
            Event::GcsKill => "GCS kill (or a GCS disarm before flight): motors off until an operator re-arms",
            Event::OperatorRearm => "operator re-arm: arming sequence again",
            Event::ArmDenied => "arm refused by the vehicle: motors off until an operator re-arms",
            Event::ArmGaveUp => "no arm confirmation after safety.arm_max_attempts requests: motors off until an operator re-arms",
            Event::OpenLoopDescent => "state lost: open-loop descent",
            Event::Landed => "landed: motors cut",
            Event::DescentEnded => "descent time over: motors cut",
            Event::Recovered => "stream healthy again: control resumed",
            Event::ShutdownZero => "shutdown: motors zero",
            Event::ShutdownDisarm => "shutdown: disarm",
            Event::RearmRefused => "re-arm refused: the failsafe is latched until restart",
            Event::FailsafeRoundTrip => "failsafe: the link's round trip is longer than the design stands",
            Event::FailsafeController => "failsafe: the controller failed (its message is in the run report): open-loop descent",
        }
    }
}
