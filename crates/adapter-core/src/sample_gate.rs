//! The one check a vehicle's measurement passes before it becomes a [`Sample`], whatever the
//! backend (MAVLink, PX4): finite values, then a time that is new on the stream
//! ([`SampleClock`]). The gate also keeps the time the next command answers: every measurement
//! that came (used or not) is answered, so a lockstep vehicle goes on.

use crate::sample_clock::{SampleClock, Verdict};
use crate::vehicle::Sample;
use mixing_adaptive::Measurements;

/// What one measurement meant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Gated {
    /// New and usable.
    Sample(Sample),
    /// Not usable (non-finite, a time out of line), but answered.
    Unusable,
    /// The last sample again: in lockstep the vehicle lost our answer, so resend it.
    Repeat,
}

/// The sample check and its counts.
pub struct SampleGate {
    clock: SampleClock,
    answer_time_usec: u64,
    /// Measurements with a NaN/∞.
    non_finite: u64,
    /// Measurements not newer than the last one (repeats, reordering, rejected jumps).
    stale: u64,
}

impl SampleGate {
    /// `max_jump_s` and `confirm` as [`SampleClock::new`].
    pub fn new(max_jump_s: f64, confirm: u32) -> Self {
        SampleGate {
            clock: SampleClock::new(max_jump_s, confirm),
            answer_time_usec: 0,
            non_finite: 0,
            stale: 0,
        }
    }

    /// Checks a measurement stamped `time_usec` (`reset_counter`: the estimator's, if the
    /// message carries one).
    pub fn check(&mut self, time_usec: u64, reset_counter: Option<u8>, m: Measurements) -> Gated {
        if m.first_non_finite().is_some() {
            self.non_finite += 1;
            self.answer_time_usec = time_usec;
            return Gated::Unusable;
        }
        match self.clock.judge(time_usec, reset_counter) {
            Verdict::Fresh => {
                self.answer_time_usec = time_usec;
                Gated::Sample(Sample {
                    time_usec,
                    measurements: m,
                })
            }
            Verdict::Duplicate => {
                self.stale += 1;
                Gated::Repeat
            }
            Verdict::Rejected => {
                self.stale += 1;
                self.answer_time_usec = time_usec;
                Gated::Unusable
            }
        }
    }

    /// The vehicle time the next command answers: the last measurement that came.
    pub fn answer_time_usec(&self) -> u64 {
        self.answer_time_usec
    }

    /// Writes the gate's counts into a backend's link statistics.
    pub fn count_into(&self, stats: &mut crate::vehicle::LinkStats) {
        stats.non_finite = self.non_finite;
        stats.stale_samples = self.stale;
        stats.clock = self.clock.counters;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn gate() -> SampleGate {
        SampleGate::new(1.0, 3)
    }

    #[test]
    fn a_non_finite_measurement_is_unusable_but_answered() {
        let mut g = gate();
        let m = Measurements {
            z: f64::NAN,
            ..Measurements::default()
        };
        assert_eq!(g.check(5_000, None, m), Gated::Unusable);
        assert_eq!(g.answer_time_usec(), 5_000);
        let mut s = crate::vehicle::LinkStats::default();
        g.count_into(&mut s);
        assert_eq!((s.non_finite, s.stale_samples), (1, 0));
    }

    #[test]
    fn a_repeat_asks_for_the_answer_again_and_a_jump_back_is_answered() {
        let mut g = gate();
        let m = Measurements::default();
        assert!(matches!(g.check(10_000, None, m), Gated::Sample(s) if s.time_usec == 10_000));
        assert_eq!(g.check(10_000, None, m), Gated::Repeat);
        assert_eq!(g.check(4_000, None, m), Gated::Unusable);
        assert_eq!(g.answer_time_usec(), 4_000);
        let mut s = crate::vehicle::LinkStats::default();
        g.count_into(&mut s);
        assert_eq!((s.non_finite, s.stale_samples, s.clock.fresh), (0, 2, 1));
    }
}
