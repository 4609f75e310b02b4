//! How the loop's periods are paced, behind one small trait: absolute deadlines on the monotonic
//! clock (real time), the vehicle's samples (lockstep, where the read itself waits), or a
//! count of periods (a virtual clock: the real-time rules, with no wall clock in them).
//!
//! Overruns (real time): a period whose work ends after the next deadline counts as an overrun;
//! the next deadline stays where it was (the loop catches up) unless it fell more than 10
//! periods behind, when the deadlines are re-based on now (counted as a resync) instead of
//! bursting.

use crate::flight_loop::clock::{now_ns, sleep_until};
use crate::flight_loop::stats::{Histogram, LoopStats};
use mac_adapter_core::vehicle::ReadMode;

/// Re-base the deadlines when a wake-up is later than this many periods.
const RESYNC_AFTER_PERIODS: i64 = 10;

pub trait Pacer {
    /// Waits until the next period may start; returns how late it started, ns.
    fn next_period(&mut self) -> i64;
    /// How this period reads the vehicle.
    fn read_mode(&self) -> ReadMode;
    /// Whether a read that brought nothing means the stream timed out (lockstep), rather than
    /// "nothing yet" (real time).
    fn nothing_is_timeout(&self) -> bool;
    /// Whether work that ended at `end_ns` (monotonic) missed the next deadline.
    fn overran(&self, end_ns: i64) -> bool;
    /// Puts the pacing's own statistics (lateness, resyncs) into the loop's.
    fn report(&mut self, stats: &mut LoopStats);
}

/// Real time: one period every `ts`, on absolute deadlines from `start_ns`.
pub struct Deadlines {
    period_ns: i64,
    deadline: i64,
    lateness: Histogram,
    resyncs: u64,
}

impl Deadlines {
    pub fn new(ts: f64, start_ns: i64) -> Self {
        Deadlines {
            period_ns: (ts * 1e9).round() as i64,
            deadline: start_ns,
            lateness: Histogram::default(),
            resyncs: 0,
        }
    }
}

impl Pacer for Deadlines {
    fn next_period(&mut self) -> i64 {
        self.deadline += self.period_ns;
        sleep_until(self.deadline);
        let wake = now_ns();
        let late = wake - self.deadline;
        self.lateness.record_ns(late);
        if late > RESYNC_AFTER_PERIODS * self.period_ns {
            self.deadline = wake;
            self.resyncs += 1;
        }
        late
    }

    fn read_mode(&self) -> ReadMode {
        ReadMode::Poll
    }

    fn nothing_is_timeout(&self) -> bool {
        false
    }

    fn overran(&self, end_ns: i64) -> bool {
        end_ns > self.deadline + self.period_ns
    }

    fn report(&mut self, stats: &mut LoopStats) {
        stats.lateness = std::mem::take(&mut self.lateness);
        stats.resyncs = self.resyncs;
    }
}

/// Lockstep: a period starts at once; its read waits for the vehicle's next sample.
pub struct Lockstep {
    timeout_s: f64,
}

impl Lockstep {
    pub fn new(timeout_s: f64) -> Self {
        Lockstep { timeout_s }
    }
}

impl Pacer for Lockstep {
    fn next_period(&mut self) -> i64 {
        0
    }

    fn read_mode(&self) -> ReadMode {
        ReadMode::Wait {
            timeout_s: self.timeout_s,
        }
    }

    fn nothing_is_timeout(&self) -> bool {
        true
    }

    fn overran(&self, _end_ns: i64) -> bool {
        false
    }

    fn report(&mut self, _stats: &mut LoopStats) {}
}

/// A virtual clock: a period starts at once and is read as in real time (polled; nothing means
/// "not yet", and staleness is counted in periods). For a vehicle whose own clock is the
/// loop's period count, such as a test's scripted link, the flight is then the same on an idle
/// machine and a loaded one.
#[derive(Debug, Default)]
pub struct Virtual;

impl Pacer for Virtual {
    fn next_period(&mut self) -> i64 {
        0
    }

    fn read_mode(&self) -> ReadMode {
        ReadMode::Poll
    }

    fn nothing_is_timeout(&self) -> bool {
        false
    }

    fn overran(&self, _end_ns: i64) -> bool {
        false
    }

    fn report(&mut self, _stats: &mut LoopStats) {}
}
