//! Which of PX4's `timesync_status` messages are round trips to take. PX4's uXRCE-DDS client
//! measures its round trip with the agent and publishes it; the adapter sends no probe, so
//! the value is taken only from the pinned writer ([`crate::trust`]) and only when it could be
//! a measurement: newer than the last one taken, and a round trip a link can have.

use crate::msgs::TimesyncStatus;

/// The longest round trip taken, µs: a link slower than a second is no link to fly on, and
/// a value beyond it is a corrupt or forged one.
pub const MAX_ROUND_TRIP_US: u32 = 1_000_000;

/// Why a status was not taken.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StatusRejection {
    /// Its timestamp is not newer than the last status taken.
    OutOfOrder,
    /// Zero, or longer than [`MAX_ROUND_TRIP_US`].
    Implausible,
}

/// The timestamp of the last status taken.
#[derive(Debug, Clone, Copy, Default)]
pub struct StatusCheck {
    last_timestamp: Option<u64>,
}

impl StatusCheck {
    /// The round trip of `t` in µs, or why it is not one to take.
    pub fn judge(&mut self, t: &TimesyncStatus) -> Result<u32, StatusRejection> {
        if self.last_timestamp.is_some_and(|last| t.timestamp <= last) {
            return Err(StatusRejection::OutOfOrder);
        }
        if t.round_trip_time == 0 || t.round_trip_time > MAX_ROUND_TRIP_US {
            return Err(StatusRejection::Implausible);
        }
        self.last_timestamp = Some(t.timestamp);
        Ok(t.round_trip_time)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn status(timestamp: u64, round_trip_time: u32) -> TimesyncStatus {
        TimesyncStatus {
            timestamp,
            round_trip_time,
            ..TimesyncStatus::default()
        }
    }

    #[test]
    fn newer_sane_statuses_are_taken() {
        let mut c = StatusCheck::default();
        assert_eq!(c.judge(&status(0, 1500)), Ok(1500));
        assert_eq!(
            c.judge(&status(500, MAX_ROUND_TRIP_US)),
            Ok(MAX_ROUND_TRIP_US)
        );
    }

    #[test]
    fn a_status_not_newer_than_the_last_taken_is_out_of_order() {
        let mut c = StatusCheck::default();
        c.judge(&status(1000, 1500)).unwrap();
        assert_eq!(
            c.judge(&status(1000, 1500)),
            Err(StatusRejection::OutOfOrder)
        );
        assert_eq!(c.judge(&status(999, 10)), Err(StatusRejection::OutOfOrder));
        assert_eq!(c.judge(&status(1001, 1500)), Ok(1500));
    }

    #[test]
    fn a_zero_or_huge_round_trip_is_implausible_and_moves_nothing() {
        let mut c = StatusCheck::default();
        c.judge(&status(1000, 1500)).unwrap();
        assert_eq!(c.judge(&status(2000, 0)), Err(StatusRejection::Implausible));
        assert_eq!(
            c.judge(&status(3000, u32::MAX)),
            Err(StatusRejection::Implausible)
        );
        assert_eq!(
            c.judge(&status(1500, 1500)),
            Ok(1500),
            "the last taken stays 1000"
        );
    }
}
