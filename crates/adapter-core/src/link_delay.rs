//! The link's round trip: probed at a fixed rate (MAVLink TIMESYNC), measured over the healthy
//! wait before arming, and watched in flight.
//!
//! Before arming it decides the delay the controller is designed for: with
//! `controller.command_delay = "auto"`, the round trip (a high percentile of the wait's
//! replies, in whole samples) plus `delay.actuation_s`, the part no probe sees (flight stack
//! output, ESCs); with a number, that number, provided the measured delay is within what the
//! design stands (`Design::delay_margin_samples`: every loop stable). In flight, replies later
//! than that margin, several in a row, make the link too slow: a failsafe.
//!
//! In lockstep the round trip is in the vehicle's time (nothing else passes for a lockstep
//! vehicle). In real time it is wall time, and it is the command delay too: a vehicle that
//! steps on its own clock takes a probe, like a command, at its next step, and the wait of its
//! reply for the loop's next read equals the age of the state the loop reads (both are the
//! phase between the two clocks). So even an ideal link is about one sample in real time.
//!
//! Everything is fixed-size: the per-period work allocates nothing.

use crate::config::DelayConfig;
use mixing_adaptive::control::delay::delay_samples;

/// Replies kept for the percentile (the last ones of the wait).
pub const WINDOW: usize = 64;

/// The last [`WINDOW`] round trips, s.
#[derive(Debug, Clone, Copy)]
pub struct RoundTrips {
    values: [f64; WINDOW],
    len: usize,
    next: usize,
}

impl Default for RoundTrips {
    fn default() -> Self {
        RoundTrips {
            values: [0.0; WINDOW],
            len: 0,
            next: 0,
        }
    }
}

impl RoundTrips {
    pub fn push(&mut self, rtt: f64) {
        self.values[self.next] = rtt;
        self.next = (self.next + 1) % WINDOW;
        self.len = (self.len + 1).min(WINDOW);
    }

    pub fn len(&self) -> usize {
        self.len
    }

    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// The nearest-rank `p` quantile (0 < p ≤ 1), or `None` without replies.
    pub fn percentile(&self, p: f64) -> Option<f64> {
        if self.len == 0 {
            return None;
        }
        let mut sorted = self.values;
        let kept = &mut sorted[..self.len];
        kept.sort_unstable_by(f64::total_cmp);
        let rank = ((p * self.len as f64).ceil() as usize).clamp(1, self.len);
        Some(kept[rank - 1])
    }
}

/// What the measurement before arming decided.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Decision {
    /// The measured round trip (the configured percentile), s; `None` if the vehicle does not
    /// answer probes.
    pub round_trip: Option<f64>,
    /// Samples of delay the controller is to be designed for.
    pub design_samples: usize,
}

/// The monitor: when to probe, what came back, and the verdicts.
#[derive(Debug, Clone, Copy)]
pub struct LinkDelay {
    cfg: DelayConfig,
    ts: f64,
    probe_every: u64,
    since_probe: u64,
    /// Replies while waiting to arm (cleared when a wait starts again).
    pub waiting: RoundTrips,
    /// The delay the flying controller stands, in samples (its design's margin).
    stands_samples: Option<usize>,
    late_in_a_row: u32,
    pub probes: u64,
    pub replies: u64,
    /// Replies in flight later than the design stands.
    pub late_replies: u64,
    pub longest_in_flight: f64,
}

impl LinkDelay {
    pub fn new(cfg: &DelayConfig, ts: f64) -> Self {
        LinkDelay {
            cfg: *cfg,
            ts,
            probe_every: ((1.0 / (cfg.probe_hz * ts)).round() as u64).max(1),
            since_probe: u64::MAX / 2,
            waiting: RoundTrips::default(),
            stands_samples: None,
            late_in_a_row: 0,
            probes: 0,
            replies: 0,
            late_replies: 0,
            longest_in_flight: 0.0,
        }
    }

    /// Whether to send a probe this period: every period before the controller flies (the
    /// wait before arming is short, and the traffic of flight is not there yet), then at
    /// `probe_hz`, counted in periods so lockstep probes at the same rate of loop time as
    /// real time.
    pub fn probe_due(&mut self, flying: bool) -> bool {
        self.since_probe += 1;
        if !flying || self.since_probe >= self.probe_every {
            self.since_probe = 0;
            self.probes += 1;
            true
        } else {
            false
        }
    }

    /// A reply of `rtt` s; `flying`: the controller is in control (the margin applies).
    pub fn reply(&mut self, rtt: f64, flying: bool) {
        if !(rtt.is_finite() && rtt >= 0.0) {
            return;
        }
        self.replies += 1;
        match (flying, self.stands_samples) {
            (true, Some(stands)) => {
                self.longest_in_flight = self.longest_in_flight.max(rtt);
                if self.samples(rtt) > stands {
                    self.late_replies += 1;
                    self.late_in_a_row = self.late_in_a_row.saturating_add(1);
                } else {
                    self.late_in_a_row = 0;
                }
            }
            _ => self.waiting.push(rtt),
        }
    }

    /// A new wait for the arm: measure afresh.
    pub fn restart_wait(&mut self) {
        self.waiting = RoundTrips::default();
    }

    /// The link is slower than the design stands: several late replies in a row.
    pub fn too_slow(&self) -> bool {
        self.late_in_a_row >= self.cfg.late_replies_for_failsafe
    }

    /// A round trip in whole samples (nearest).
    fn samples(&self, rtt: f64) -> usize {
        (rtt / self.ts).round() as usize
    }

    fn actuation_samples(&self) -> usize {
        delay_samples(self.cfg.actuation_s, self.ts)
    }

    /// The delay the link shows plus actuation, in samples, from the wait's replies;
    /// `None` with fewer than `min_replies`.
    pub fn measured_samples(&self) -> Option<(f64, usize)> {
        if self.waiting.len() < self.cfg.min_replies as usize {
            return None;
        }
        let rtt = self.waiting.percentile(self.cfg.percentile)?;
        Some((rtt, self.samples(rtt) + self.actuation_samples()))
    }

    /// Decides the design delay before arming. `configured`: `None` for "auto", else the
    /// configured delay in samples and the most its design stands. `answers`: the vehicle
    /// answers probes at all. `Err` is the refusal to arm, with the numbers and the fix.
    pub fn decide(
        &self,
        configured: Option<(usize, usize)>,
        answers: bool,
    ) -> Result<Decision, String> {
        let ms = |samples: usize| 1e3 * samples as f64 * self.ts;
        let measured = self.measured_samples();
        match (configured, measured) {
            (None, None) => Err(if answers {
                format!(
                    "controller.command_delay = \"auto\" needs {} round-trip replies before \
                     arming and the vehicle answered {} of {} probes (MAVLink TIMESYNC, PX4 \
                     timesync_status): lengthen safety.arm_after_healthy_s, or give \
                     controller.command_delay in seconds",
                    self.cfg.min_replies,
                    self.waiting.len(),
                    self.probes
                )
            } else {
                "controller.command_delay = \"auto\" measures the link's round trip, but this \
                 vehicle does not answer round-trip probes: give \
                 controller.command_delay in seconds (the link, flight stack and ESC delay)"
                    .into()
            }),
            (None, Some((rtt, samples))) => Ok(Decision {
                round_trip: Some(rtt),
                design_samples: samples,
            }),
            (Some((design, stands)), Some((rtt, samples))) if samples > stands => Err(format!(
                "the link's round trip ({:.0}th percentile {:.1} ms) plus delay.actuation_s = \
                 {:.1} ms is {samples} samples ({:.1} ms), but controller.command_delay = {:.1} \
                 ms ({design} samples) stands at most {stands} samples: set \
                 controller.command_delay = \"auto\" or at least {:.4} s",
                100.0 * self.cfg.percentile,
                1e3 * rtt,
                1e3 * self.cfg.actuation_s,
                ms(samples),
                ms(design),
                samples as f64 * self.ts
            )),
            (Some((design, _)), measured) => Ok(Decision {
                round_trip: measured.map(|m| m.0),
                design_samples: design,
            }),
        }
    }

    /// From now on replies are judged against `stands_samples`.
    pub fn fly_with(&mut self, stands_samples: usize) {
        self.stands_samples = Some(stands_samples);
        self.late_in_a_row = 0;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn monitor(ts: f64) -> LinkDelay {
        LinkDelay::new(&DelayConfig::default(), ts)
    }

    #[test]
    fn percentile_is_nearest_rank_over_the_last_replies() {
        let mut r = RoundTrips::default();
        assert_eq!(r.percentile(0.95), None);
        for v in 1..=20 {
            r.push(v as f64);
        }
        assert_eq!(r.percentile(0.95), Some(19.0));
        assert_eq!(r.percentile(1.0), Some(20.0));
        for _ in 0..WINDOW {
            r.push(0.5);
        }
        assert_eq!(r.percentile(1.0), Some(0.5), "old replies are forgotten");
    }

    #[test]
    fn auto_designs_for_the_measured_round_trip_plus_actuation() {
        let mut m = monitor(0.004);
        m.cfg.actuation_s = 0.002; // half a sample: one more
        for _ in 0..20 {
            m.reply(0.012, false);
        }
        let d = m.decide(None, true).unwrap();
        assert_eq!(d.design_samples, 4);
        assert_eq!(d.round_trip, Some(0.012));
    }

    #[test]
    fn a_configured_delay_is_honoured_unless_the_link_is_slower_than_it_stands() {
        let mut m = monitor(0.004);
        for _ in 0..20 {
            m.reply(0.016, false);
        }
        assert_eq!(m.decide(Some((3, 4)), true).unwrap().design_samples, 3);
        let e = m.decide(Some((2, 3)), true).unwrap_err();
        for part in ["16.0 ms", "4 samples", "8.0 ms", "at most 3", "0.0160 s"] {
            assert!(e.contains(part), "{part}: {e}");
        }
        // Without replies a configured delay is taken as it is; "auto" is refused.
        let silent = monitor(0.004);
        assert_eq!(
            silent.decide(Some((0, 1)), false).unwrap().design_samples,
            0
        );
        assert!(silent
            .decide(None, false)
            .unwrap_err()
            .contains("does not answer"));
        assert!(silent
            .decide(None, true)
            .unwrap_err()
            .contains("answered 0 of"));
    }

    #[test]
    fn late_replies_in_a_row_make_the_link_too_slow_and_a_good_one_clears_it() {
        let mut m = monitor(0.004);
        m.cfg.late_replies_for_failsafe = 3;
        m.fly_with(4); // 16 ms
        for _ in 0..2 {
            m.reply(0.030, true);
        }
        assert!(!m.too_slow());
        m.reply(0.012, true);
        m.reply(0.030, true);
        m.reply(0.030, true);
        assert!(!m.too_slow(), "the good reply broke the run");
        m.reply(0.030, true);
        assert!(m.too_slow());
        assert_eq!(m.late_replies, 5);
        m.reply(0.004, true);
        assert!(!m.too_slow());
    }

    #[test]
    fn probes_go_out_at_the_configured_rate_in_periods() {
        let mut m = monitor(0.004); // 50 Hz at 250 Hz: every 5th period
        let due: Vec<bool> = (0..10).map(|_| m.probe_due(true)).collect();
        assert_eq!(due.iter().filter(|d| **d).count(), 2);
        assert!(due[0], "the first period probes at once");
        assert!((0..10).all(|_| m.probe_due(false)), "waiting: every period");
    }
}
