//! The period at which fresh state arrives, measured from the vehicle's own timestamps before
//! arming, and the check that refuses to control faster than that. A controller
//! stepped at Ts on state that is new only every k·Ts runs its estimator and integrators on
//! held values and is designed for the wrong Ts: the in-process flights at 500 Hz state with
//! the 2 kHz controller already limit-cycle.
//!
//! The period is the mean interval between the first and the last fresh sample of the healthy
//! stream before the arm request (a few hundred samples in practice), counting every sample the
//! vehicle's clock accepted: in real time two samples can land in one period and the loop uses
//! the later, but the vehicle did produce both. Vehicle stamps are in µs, so over that run the
//! mean is exact to well under 1 %; the tolerance (`TOLERANCE`, 10 %) is for lost frames,
//! which lengthen the mean interval: one sample in eleven may be lost before a stream at the
//! controller's rate is refused. A stream at 1/k of the rate (k ≥ 2) is ≥ 100 % slow.
//!
//! A stream slower than the staleness limit itself is never healthy, so it is caught before
//! that, while waiting: [`SlowStream`].

/// Fraction by which the measured state period may exceed the controller's.
pub const TOLERANCE: f64 = 0.10;

#[derive(Debug, Clone, Copy, Default)]
pub struct StateRate {
    first: Option<u64>,
    last: u64,
    intervals: u64,
    /// The vehicle's count of accepted samples at the last one taken.
    produced: u64,
}

impl StateRate {
    /// Takes a fresh sample's vehicle time (µs) and the vehicle's running count of accepted
    /// samples (`LinkStats::clock.fresh`; a vehicle that does not count gives 0, and then each
    /// sample taken counts as one). A time that goes back (a reset or re-based vehicle clock)
    /// starts the measurement again.
    pub fn sample(&mut self, time_usec: u64, produced: u64) {
        match self.first {
            Some(_) if time_usec > self.last => {
                self.last = time_usec;
                self.intervals += produced.saturating_sub(self.produced).max(1);
                self.produced = produced;
            }
            Some(_) if time_usec == self.last => {}
            _ => {
                *self = StateRate {
                    first: Some(time_usec),
                    last: time_usec,
                    intervals: 0,
                    produced,
                };
            }
        }
    }

    /// The mean state period in s, once two fresh samples came.
    pub fn period(&self) -> Option<f64> {
        let first = self.first?;
        (self.intervals > 0).then(|| (self.last - first) as f64 * 1e-6 / self.intervals as f64)
    }

    /// `Some(period)` when the measured state period is too long for a controller at `ts`.
    pub fn too_slow_for(&self, ts: f64) -> Option<f64> {
        self.period().filter(|p| *p > ts * (1.0 + TOLERANCE))
    }
}

/// Consecutive slow intervals that make a stream steadily too slow to ever become healthy.
pub const STEADY_INTERVALS: u64 = 10;

/// A stream that is alive but steadily slower than the staleness limit: every interval between
/// its samples is longer than the loop tolerates, so it never becomes healthy and
/// [`StateRate`] (measured over the healthy stream) never sees it. Without this the adapter
/// would wait for ever without a word. One long gap (a vehicle still booting) followed by a
/// fast stream is not steady: the run of slow intervals starts again after any fast one.
#[derive(Debug, Clone, Copy, Default)]
pub struct SlowStream {
    last: Option<u64>,
    /// The vehicle's count of accepted samples at the last one taken (as for [`StateRate`]).
    produced: u64,
    run: u64,
    run_us: u64,
}

impl SlowStream {
    /// Takes a fresh sample's vehicle time (µs) and the vehicle's running count of accepted
    /// samples; `limit_us` is the longest interval the loop tolerates without going stale.
    /// Samples the loop skipped (two in one period) count, so a stall of the loop does not
    /// make the stream look slower than it is.
    pub fn sample(&mut self, time_usec: u64, produced: u64, limit_us: u64) {
        match self.last {
            Some(last) if time_usec > last => {
                let d = time_usec - last;
                let n = produced.saturating_sub(self.produced).max(1);
                if d > limit_us * n {
                    self.run += n;
                    self.run_us += d;
                } else {
                    (self.run, self.run_us) = (0, 0);
                }
            }
            Some(last) if time_usec == last => return,
            // First sample, or the vehicle clock went back: start again.
            _ => (self.run, self.run_us) = (0, 0),
        }
        self.last = Some(time_usec);
        self.produced = produced;
    }

    /// The mean period (s) of the last [`STEADY_INTERVALS`] intervals or more, once all of
    /// them were slow.
    pub fn steady_period(&self) -> Option<f64> {
        (self.run >= STEADY_INTERVALS).then(|| self.run_us as f64 * 1e-6 / self.run as f64)
    }
}

/// The one-line refusal: both rates and the fix.
pub fn refusal_message(state_period: f64, ts: f64) -> String {
    format!(
        "state arrives at {:.0} Hz, the controller runs at {:.0} Hz: set controller.sample_period = {} and controller.design = \"discrete\"",
        1.0 / state_period,
        1.0 / ts,
        round_period(state_period)
    )
}

/// The state period to 4 significant digits (a value a user can paste).
fn round_period(p: f64) -> f64 {
    let scale = 10f64.powi(3 - p.log10().floor() as i32);
    (p * scale).round() / scale
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mean_period_of_a_250_hz_stream() {
        let mut r = StateRate::default();
        assert_eq!(r.period(), None);
        for i in 0..100u64 {
            r.sample(1_000_000 + 4000 * i, 0);
        }
        assert!((r.period().unwrap() - 0.004).abs() < 1e-12);
        assert_eq!(r.too_slow_for(0.0005), Some(r.period().unwrap()));
        assert_eq!(r.too_slow_for(0.004), None);
    }

    #[test]
    fn a_few_lost_frames_pass_a_slower_stream_does_not() {
        // 2 kHz with every 20th frame lost: 5 % longer mean interval.
        let mut r = StateRate::default();
        let stamps = (0..400u64).filter(|i| i % 20 != 19).map(|i| 500 * i);
        stamps.for_each(|t| r.sample(t, 0));
        assert_eq!(r.too_slow_for(0.0005), None);
        // 1.6 kHz (625 µs) against a 2 kHz controller: 25 % slow.
        let mut r = StateRate::default();
        (0..400u64).for_each(|i| r.sample(625 * i, 0));
        assert!(r.too_slow_for(0.0005).is_some());
    }

    #[test]
    fn clock_going_back_restarts_and_duplicates_are_ignored() {
        let mut r = StateRate::default();
        (0..10u64).for_each(|i| r.sample(50_000_000 + 10_000 * i, 0));
        (0..10u64).for_each(|i| {
            r.sample(1000 + 500 * i, 0);
            r.sample(1000 + 500 * i, 0);
        });
        assert!((r.period().unwrap() - 0.0005).abs() < 1e-12);
    }

    #[test]
    fn samples_superseded_within_a_period_still_count() {
        // A 2 kHz vehicle whose samples the loop takes only every other period (jitter): the
        // vehicle's counter says two were produced per interval seen.
        let mut r = StateRate::default();
        (0..100u64).for_each(|i| r.sample(1000 * i, 2 * i + 1));
        assert!((r.period().unwrap() - 0.0005).abs() < 1e-12);
        assert_eq!(r.too_slow_for(0.0005), None);
    }

    #[test]
    fn a_steadily_slow_stream_is_seen_a_boot_gap_is_not() {
        // 50 Hz against a 10.5 ms limit: slow from the second interval on.
        let mut s = SlowStream::default();
        (0..=STEADY_INTERVALS).for_each(|i| s.sample(1_000_000 + 20_000 * i, 0, 10_500));
        assert!((s.steady_period().unwrap() - 0.02).abs() < 1e-12);
        // The same stream with a sample the loop skipped (the vehicle counted it): same period.
        let mut s = SlowStream::default();
        let taken = (0..=STEADY_INTERVALS + 1).filter(|&i| i != 4);
        taken.for_each(|i| s.sample(1_000_000 + 20_000 * i, i + 1, 10_500));
        assert!((s.steady_period().unwrap() - 0.02).abs() < 1e-12);
        // One second of silence, then 2 kHz: one slow interval, then the run is broken.
        let mut s = SlowStream::default();
        s.sample(0, 0, 10_500);
        (0..100u64).for_each(|i| s.sample(1_000_000 + 500 * i, 0, 10_500));
        assert_eq!(s.steady_period(), None);
        // A clock that goes back starts the count again.
        let mut s = SlowStream::default();
        (0..STEADY_INTERVALS).for_each(|i| s.sample(1_000_000 + 20_000 * i, 0, 10_500));
        (0..5u64).for_each(|i| s.sample(20_000 * i, 0, 10_500));
        assert_eq!(s.steady_period(), None);
    }

    #[test]
    fn message_names_both_rates_and_the_fix() {
        assert_eq!(
            refusal_message(0.004, 0.0005),
            "state arrives at 250 Hz, the controller runs at 2000 Hz: set controller.sample_period = 0.004 and controller.design = \"discrete\""
        );
        assert!(refusal_message(0.0040001, 0.0005).contains("sample_period = 0.004 "));
    }
}
