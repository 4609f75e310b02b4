//! Round-trip probes (MAVLink TIMESYNC) and the answers taken for them. A TIMESYNC with
//! `tc1 ≠ 0` is an answer to somebody's probe: it is a round trip of ours only when it comes
//! from the vehicle, is addressed to us (or to everyone), is signed when signing is on, and
//! echoes in `ts1` a probe of ours that has not been answered yet. Anything else (another
//! node's exchange routed through the vehicle, a second answer, an answer to nothing) is
//! counted by reason and not taken: it would set the delay the controller is designed for.
//!
//! A probe's `ts1` is its clock stamp plus a random offset of up to [`NONCE_NS`], and the round
//! trip is reckoned from the stamp kept here, never from what comes back: in lockstep the stamp
//! is the vehicle time of the sample, which every node on the link sees, and a forged answer
//! must not be able to name the probe from it. (Without signing this raises the bar; with
//! signing only the key holders can answer at all.)
//!
//! Probes and answers are kept in fixed rings: a period's work allocates nothing.

use crate::protocol::signing::Auth;
use mac_adapter_core::vehicle::RoundTripRejects;

/// Probes remembered until answered: at one probe a period, this many periods of round trip.
pub const OUTSTANDING: usize = 64;
/// Answers taken and not yet handed to the loop (it takes them every period).
const TAKEN: usize = 16;
/// The random part of a probe's `ts1`, ns: 2^24 (about 17 ms) of guessing for a forger, and
/// a value still near our clock for a vehicle that logs it.
pub const NONCE_NS: u64 = 1 << 24;

/// Why an answer was not taken.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Rejection {
    NotForUs,
    WrongSource,
    Unsigned,
    UnknownProbe,
    Repeated,
    Implausible,
}

/// One TIMESYNC answer as it arrived.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Answer {
    /// The header's system and component.
    pub from: (u32, u8),
    /// The message's target system and component (0: everyone).
    pub to: (u8, u8),
    pub auth: Auth,
    pub ts1: i64,
}

#[derive(Debug, Clone, Copy, Default)]
struct Probe {
    /// What went out, and what an answer must echo.
    ts1: i64,
    /// The clock when it went out: what the round trip is reckoned from.
    clock_ns: i64,
    sent: bool,
    answered: bool,
}

/// The probes of one link and the round trips taken for them.
#[derive(Debug, Clone)]
pub struct Probes {
    vehicle: (u8, u8),
    own: (u8, u8),
    signed_only: bool,
    probes: [Probe; OUTSTANDING],
    next_probe: usize,
    last_ts1: i64,
    /// xorshift64* state for the nonces.
    random: u64,
    taken: [f64; TAKEN],
    taken_head: usize,
    taken_len: usize,
    pub rejects: RoundTripRejects,
}

impl Probes {
    /// `vehicle`: the (system, component) answers must come from; `own`: ours, which they
    /// must be addressed to; `signed_only`: signing is on; `seed`: for the nonces (from the
    /// system's random source: a forger must not know it).
    pub fn new(vehicle: (u8, u8), own: (u8, u8), signed_only: bool, seed: u64) -> Self {
        Probes {
            vehicle,
            own,
            signed_only,
            probes: [Probe::default(); OUTSTANDING],
            next_probe: 0,
            last_ts1: i64::MIN,
            random: seed | 1,
            taken: [0.0; TAKEN],
            taken_head: 0,
            taken_len: 0,
            rejects: RoundTripRejects::default(),
        }
    }

    /// The `ts1` of a new probe stamped `clock_ns`: the stamp plus a nonce, and later than
    /// every earlier one, so each probe is told apart by it (a lockstep vehicle may repeat its
    /// sample time). Remembered until answered or [`OUTSTANDING`] newer probes push it out.
    pub fn send(&mut self, clock_ns: i64) -> i64 {
        let nonce = (self.next_random() % NONCE_NS) as i64;
        let ts1 = clock_ns
            .saturating_add(nonce)
            .max(self.last_ts1.saturating_add(1));
        self.last_ts1 = ts1;
        self.probes[self.next_probe] = Probe {
            ts1,
            clock_ns,
            sent: true,
            answered: false,
        };
        self.next_probe = (self.next_probe + 1) % OUTSTANDING;
        ts1
    }

    fn next_random(&mut self) -> u64 {
        let mut x = self.random;
        x ^= x >> 12;
        x ^= x << 25;
        x ^= x >> 27;
        self.random = x;
        x.wrapping_mul(0x2545_F491_4F6C_DD1D)
    }

    /// Judges an answer; `round_trip_ns` turns the clock stamp of the probe it answers into a
    /// round trip, `None` when that cannot be one. A taken round trip waits for [`Probes::take`].
    pub fn answer(
        &mut self,
        a: &Answer,
        round_trip_ns: impl FnOnce(i64) -> Option<i64>,
    ) -> Result<(), Rejection> {
        let verdict = self.judge(a, round_trip_ns);
        match verdict {
            Ok(rtt_ns) => self.keep(rtt_ns as f64 * 1e-9),
            Err(why) => {
                let r = &mut self.rejects;
                let counter = match why {
                    Rejection::NotForUs => &mut r.not_for_us,
                    Rejection::WrongSource => &mut r.wrong_source,
                    Rejection::Unsigned => &mut r.unsigned,
                    Rejection::UnknownProbe => &mut r.unknown_probe,
                    Rejection::Repeated => &mut r.repeated,
                    Rejection::Implausible => &mut r.implausible,
                };
                *counter += 1;
            }
        }
        verdict.map(|_| ())
    }

    fn judge(
        &mut self,
        a: &Answer,
        round_trip_ns: impl FnOnce(i64) -> Option<i64>,
    ) -> Result<i64, Rejection> {
        let (vs, vc) = self.vehicle;
        if a.from != (u32::from(vs), vc) {
            return Err(Rejection::WrongSource);
        }
        let (sys, comp) = self.own;
        let (ts, tc) = a.to;
        if !((ts == 0 || ts == sys) && (tc == 0 || tc == comp)) {
            return Err(Rejection::NotForUs);
        }
        // Before the match: an unsigned answer must not use up the probe it names.
        if self.signed_only && a.auth != Auth::Signed {
            return Err(Rejection::Unsigned);
        }
        let probe = self
            .probes
            .iter_mut()
            .find(|p| p.sent && p.ts1 == a.ts1)
            .ok_or(Rejection::UnknownProbe)?;
        if probe.answered {
            return Err(Rejection::Repeated);
        }
        probe.answered = true;
        round_trip_ns(probe.clock_ns)
            .filter(|r| *r >= 0)
            .ok_or(Rejection::Implausible)
    }

    fn keep(&mut self, rtt_s: f64) {
        let at = (self.taken_head + self.taken_len) % TAKEN;
        self.taken[at] = rtt_s;
        if self.taken_len == TAKEN {
            // The loop takes them every period; should it not, the oldest goes.
            self.taken_head = (self.taken_head + 1) % TAKEN;
        } else {
            self.taken_len += 1;
        }
    }

    /// The oldest round trip taken and not yet handed on, s.
    pub fn take(&mut self) -> Option<f64> {
        if self.taken_len == 0 {
            return None;
        }
        let r = self.taken[self.taken_head];
        self.taken_head = (self.taken_head + 1) % TAKEN;
        self.taken_len -= 1;
        Some(r)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const VEHICLE: (u8, u8) = (1, 1);
    const US: (u8, u8) = (1, 191);

    fn answer(ts1: i64) -> Answer {
        Answer {
            from: (1, 1),
            to: US,
            auth: Auth::Signed,
            ts1,
        }
    }

    fn rtt_12_ms(_: i64) -> Option<i64> {
        Some(12_000_000)
    }

    #[test]
    fn an_answer_to_our_probe_is_taken_once() {
        let mut p = Probes::new(VEHICLE, US, false, 7);
        let ts1 = p.send(1_000);
        assert_eq!(p.answer(&answer(ts1), rtt_12_ms), Ok(()));
        assert_eq!(p.take(), Some(0.012));
        assert_eq!(p.take(), None);
        assert_eq!(p.answer(&answer(ts1), rtt_12_ms), Err(Rejection::Repeated));
        assert_eq!(p.rejects.repeated, 1);
        assert_eq!(p.take(), None, "a repeat is not a second round trip");
    }

    #[test]
    fn every_answer_of_a_period_is_taken_in_order() {
        let mut p = Probes::new(VEHICLE, US, false, 7);
        let a = p.send(1_000);
        let b = p.send(2_000);
        p.answer(&answer(a), |_| Some(4_000_000)).unwrap();
        p.answer(&answer(b), |_| Some(8_000_000)).unwrap();
        assert_eq!(p.take(), Some(0.004));
        assert_eq!(p.take(), Some(0.008));
        assert_eq!(p.take(), None);
    }

    #[test]
    fn an_answer_addressed_to_another_node_is_not_ours() {
        let mut p = Probes::new(VEHICLE, US, false, 7);
        let ts1 = p.send(1_000);
        let gcs = Answer {
            to: (255, 190),
            ..answer(ts1)
        };
        assert_eq!(p.answer(&gcs, rtt_12_ms), Err(Rejection::NotForUs));
        let our_system_other_component = Answer {
            to: (1, 1),
            ..answer(ts1)
        };
        assert_eq!(
            p.answer(&our_system_other_component, rtt_12_ms),
            Err(Rejection::NotForUs)
        );
        assert_eq!(p.rejects.not_for_us, 2);
        // Broadcast (or a TIMESYNC without the target fields) is for everyone.
        let broadcast = Answer {
            to: (0, 0),
            ..answer(ts1)
        };
        assert_eq!(p.answer(&broadcast, rtt_12_ms), Ok(()));
    }

    #[test]
    fn an_answer_from_another_node_than_the_vehicle_is_refused() {
        let mut p = Probes::new(VEHICLE, US, false, 7);
        let ts1 = p.send(1_000);
        for from in [(255, 190), (1, 2), (257, 1)] {
            let a = Answer {
                from,
                ..answer(ts1)
            };
            assert_eq!(p.answer(&a, rtt_12_ms), Err(Rejection::WrongSource));
        }
        assert_eq!(p.rejects.wrong_source, 3);
        assert_eq!(p.answer(&answer(ts1), rtt_12_ms), Ok(()), "still open");
    }

    #[test]
    fn with_signing_an_unsigned_answer_is_refused_and_leaves_the_probe_open() {
        let mut p = Probes::new(VEHICLE, US, true, 7);
        let ts1 = p.send(1_000);
        let unsigned = Answer {
            auth: Auth::Unsigned,
            ..answer(ts1)
        };
        assert_eq!(p.answer(&unsigned, |_| Some(0)), Err(Rejection::Unsigned));
        assert_eq!(p.rejects.unsigned, 1);
        assert_eq!(p.answer(&answer(ts1), rtt_12_ms), Ok(()));
        assert_eq!(p.take(), Some(0.012));
    }

    #[test]
    fn an_answer_to_a_probe_never_sent_or_long_forgotten_is_unknown() {
        let mut p = Probes::new(VEHICLE, US, false, 7);
        assert_eq!(
            p.answer(&answer(5_000), rtt_12_ms),
            Err(Rejection::UnknownProbe)
        );
        let first = p.send(1_000);
        assert_eq!(
            p.answer(&answer(first + 1), rtt_12_ms),
            Err(Rejection::UnknownProbe)
        );
        for k in 0..OUTSTANDING as i64 {
            p.send(2_000 + k);
        }
        assert_eq!(
            p.answer(&answer(first), rtt_12_ms),
            Err(Rejection::UnknownProbe),
            "pushed out by newer probes"
        );
        assert_eq!(p.rejects.unknown_probe, 3);
        assert_eq!(p.rejects.total(), 3);
    }

    #[test]
    fn the_stamp_is_not_the_clock_and_the_round_trip_is_reckoned_from_the_clock() {
        let mut p = Probes::new(VEHICLE, US, false, 0x1234_5678);
        let clock = 4_000_000_000;
        let ts1 = p.send(clock);
        assert_ne!(ts1, clock, "a forger knowing the clock names the probe");
        assert_eq!(
            p.answer(&answer(clock), rtt_12_ms),
            Err(Rejection::UnknownProbe)
        );
        p.answer(&answer(ts1), |sent| Some(clock + 12_000_000 - sent))
            .unwrap();
        assert_eq!(p.take(), Some(0.012));
        // Another seed, other stamps.
        let mut q = Probes::new(VEHICLE, US, false, 99);
        assert_ne!(q.send(clock), ts1);
    }

    #[test]
    fn a_round_trip_that_cannot_be_one_is_implausible() {
        let mut p = Probes::new(VEHICLE, US, false, 7);
        let a = p.send(1_000);
        let b = p.send(2_000);
        assert_eq!(
            p.answer(&answer(a), |_| Some(-1)),
            Err(Rejection::Implausible)
        );
        assert_eq!(p.answer(&answer(b), |_| None), Err(Rejection::Implausible));
        assert_eq!(p.rejects.implausible, 2);
        assert_eq!(p.take(), None);
    }

    #[test]
    fn probes_with_the_same_clock_get_their_own_stamps() {
        let mut p = Probes::new(VEHICLE, US, false, 7);
        let a = p.send(1_000);
        let b = p.send(1_000);
        let c = p.send(900);
        assert!(a < b && b < c, "{a} {b} {c}");
        assert!((1_000..1_000 + NONCE_NS as i64 * 3).contains(&c), "{c}");
        p.answer(&answer(b), rtt_12_ms).unwrap();
        p.answer(&answer(a), rtt_12_ms).unwrap();
        assert_eq!(p.answer(&answer(b), rtt_12_ms), Err(Rejection::Repeated));
    }
}
