//! Which vehicle timestamps start a new sample. A sample is fresh when its time is after the last
//! accepted one and not further ahead than `max_jump_us`. Anything else (a far-future stamp, a
//! clock that went back) is rejected, unless `confirm` consecutive samples agree on the new time
//! base: then the clock is re-based, as a MAVLink time-sync peer does after a run of large
//! offsets (PX4 resets its filter after 5). A change of ODOMETRY `reset_counter` means the
//! vehicle's estimator was reset: the sample is taken at once and the clock re-based.

#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct ClockCounters {
    /// Samples accepted as new (including those a later one superseded within a period).
    pub fresh: u64,
    /// Samples with the same time as the last accepted one (repeats, lockstep re-sends).
    pub duplicates: u64,
    /// Samples rejected because their time was behind or too far ahead of the stream.
    pub rejected: u64,
    /// Times a consistent run of samples re-based the clock (reboot, clock jump).
    pub rebased: u64,
    /// Estimator resets announced by `reset_counter`.
    pub resets: u64,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Verdict {
    Fresh,
    Duplicate,
    Rejected,
}

pub struct SampleClock {
    max_jump_us: u64,
    confirm: u32,
    last: Option<u64>,
    reset_counter: Option<u8>,
    /// Latest time of a run of rejected samples that are monotonic among themselves.
    candidate: Option<(u64, u32)>,
    pub counters: ClockCounters,
}

impl SampleClock {
    pub fn new(max_jump_s: f64, confirm: u32) -> Self {
        SampleClock {
            max_jump_us: (max_jump_s * 1e6) as u64,
            confirm: confirm.max(1),
            last: None,
            reset_counter: None,
            candidate: None,
            counters: ClockCounters::default(),
        }
    }

    /// The time of the last accepted sample.
    pub fn last(&self) -> Option<u64> {
        self.last
    }

    /// Judges a sample stamped `time_usec` (`reset_counter`: ODOMETRY's, if the message has one).
    pub fn judge(&mut self, time_usec: u64, reset_counter: Option<u8>) -> Verdict {
        let reset = match (self.reset_counter, reset_counter) {
            (Some(a), Some(b)) => a != b,
            _ => false,
        };
        if reset_counter.is_some() {
            self.reset_counter = reset_counter;
        }
        if reset {
            self.counters.resets += 1;
            return self.accept(time_usec);
        }
        let Some(last) = self.last else {
            return self.accept(time_usec);
        };
        if time_usec == last {
            self.counters.duplicates += 1;
            return Verdict::Duplicate;
        }
        if time_usec > last && time_usec - last <= self.max_jump_us {
            return self.accept(time_usec);
        }
        // Out of line with the stream: count it towards a new time base.
        let run = match self.candidate {
            Some((t, n)) if time_usec > t && time_usec - t <= self.max_jump_us => n + 1,
            _ => 1,
        };
        if run >= self.confirm {
            self.counters.rebased += 1;
            return self.accept(time_usec);
        }
        self.candidate = Some((time_usec, run));
        self.counters.rejected += 1;
        Verdict::Rejected
    }

    fn accept(&mut self, time_usec: u64) -> Verdict {
        self.counters.fresh += 1;
        self.last = Some(time_usec);
        self.candidate = None;
        Verdict::Fresh
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// 2 kHz stream stamps from `t0` µs.
    fn stream(c: &mut SampleClock, t0: u64, n: u64) -> Vec<Verdict> {
        (0..n).map(|i| c.judge(t0 + 500 * i, None)).collect()
    }

    #[test]
    fn one_far_future_stamp_is_rejected_and_the_stream_goes_on() {
        let mut c = SampleClock::new(1.0, 5);
        assert!(stream(&mut c, 1000, 10)
            .iter()
            .all(|v| *v == Verdict::Fresh));
        assert_eq!(c.judge(1_000_000_000_000, None), Verdict::Rejected);
        // The next regular samples are fresh again.
        assert!(stream(&mut c, 6000, 10)
            .iter()
            .all(|v| *v == Verdict::Fresh));
        assert_eq!(c.counters.rejected, 1);
        assert_eq!(c.counters.rebased, 0);
    }

    #[test]
    fn a_clock_that_goes_back_is_followed_after_a_few_samples() {
        let mut c = SampleClock::new(1.0, 5);
        stream(&mut c, 50_000_000, 100);
        // Vehicle reboot: its clock restarts near zero.
        let v = stream(&mut c, 1000, 10);
        assert_eq!(&v[..4], &[Verdict::Rejected; 4]);
        assert!(v[4..].iter().all(|v| *v == Verdict::Fresh), "{v:?}");
        assert_eq!(c.counters.rebased, 1);
        assert_eq!(c.last(), Some(1000 + 9 * 500));
    }

    #[test]
    fn reset_counter_change_is_taken_at_once() {
        let mut c = SampleClock::new(1.0, 5);
        for i in 0..10 {
            assert_eq!(c.judge(10_000 + i * 500, Some(3)), Verdict::Fresh);
        }
        assert_eq!(c.judge(200, Some(4)), Verdict::Fresh);
        assert_eq!(c.judge(700, Some(4)), Verdict::Fresh);
        assert_eq!(c.counters.resets, 1);
        // Same counter, time back: an ordinary rejection.
        assert_eq!(c.judge(100, Some(4)), Verdict::Rejected);
    }

    #[test]
    fn duplicates_and_reordering_are_not_fresh() {
        let mut c = SampleClock::new(1.0, 5);
        stream(&mut c, 1000, 3);
        assert_eq!(c.judge(2000, None), Verdict::Duplicate);
        assert_eq!(c.judge(1500, None), Verdict::Rejected);
        assert_eq!(c.judge(2500, None), Verdict::Fresh);
    }
}
