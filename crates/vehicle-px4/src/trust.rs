//! The trust boundary of the topics mac-px4 reads (`fmu/out/*`): without it any participant on
//! the domain (a stray `ros2 topic pub`, a `ros2 bag play`, a second simulator) could publish
//! "disarmed" or a made-up odometry and the motors would follow it.
//!
//! Each read topic's publisher is pinned: the one writer that DDS discovery (or its first
//! sample) shows on it, while no arm is requested. All pinned writers belong to one participant,
//! as PX4's bridge has one. Any other writer on a read topic is foreign: while one is there the
//! adapter refuses to arm, and its samples are dropped, in flight or not, so they never reach
//! the motors. Pins stay put from the arm request until the next disarm; before that, a pinned
//! writer that is gone from discovery (the bridge restarted) lets the topic be pinned again.
//!
//! What this does not stop: a node that forges RTPS messages with the bridge's own GUID. That
//! takes DDS Security (authenticated participants, signed messages).
//!
//! Runs on the DDS thread (it allocates there, never in the loop); the loop sees atomics.

use rustdds::GUID;

/// Read topics: odometry, status, the two names of the command ack, and the timesync status.
pub const TOPICS: usize = 5;
/// Foreign writers remembered (to tell about each once); more are still refused and counted.
const MAX_REPORTED: usize = 64;

fn participant(w: &GUID) -> [u8; 12] {
    let b = w.to_bytes();
    let mut p = [0u8; 12];
    p.copy_from_slice(&b[..12]);
    p
}

/// What a sample's writer means.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Verdict {
    /// The pinned writer (possibly pinned just now): the sample is used.
    Pinned,
    /// Another writer: the sample is dropped. `new`: not told about before; `listed`: not seen
    /// since the last discovery poll (the count of foreign writers present may have grown).
    Foreign { new: bool, listed: bool },
}

#[derive(Debug, Default)]
pub struct Trust {
    pinned: [Option<GUID>; TOPICS],
    participant: Option<[u8; 12]>,
    /// Writers on each topic as of the last discovery poll.
    discovered: [Vec<GUID>; TOPICS],
    /// Writers other than the pinned one whose samples came since that poll.
    sampled: [Vec<GUID>; TOPICS],
    reported: Vec<(usize, GUID)>,
    /// An arm is requested or the vehicle flies: the pins do not move.
    holding: bool,
    /// Distinct foreign writers met.
    pub foreign_writers: u64,
}

impl Trust {
    pub fn pinned(&self, topic: usize) -> Option<GUID> {
        self.pinned[topic]
    }

    pub fn set_holding(&mut self, holding: bool) {
        self.holding = holding;
    }

    fn may_pin(&self, topic: usize, w: &GUID) -> bool {
        !self.holding
            && self.pinned[topic].is_none()
            && self.participant.is_none_or(|p| p == participant(w))
            && self.discovered[topic].iter().all(|d| d == w)
            && self.sampled[topic].iter().all(|d| d == w)
    }

    fn pin(&mut self, topic: usize, w: GUID) {
        self.pinned[topic] = Some(w);
        self.participant = Some(participant(&w));
    }

    /// Counts `w` as foreign on `topic`; true the first time it is met there.
    fn foreign(&mut self, topic: usize, w: GUID) -> bool {
        if self.reported.contains(&(topic, w)) {
            return false;
        }
        self.foreign_writers += 1;
        if self.reported.len() < MAX_REPORTED {
            self.reported.push((topic, w));
        }
        true
    }

    /// The writers discovery shows on each topic now. Returns the foreign writers not met
    /// before, to be told about.
    pub fn discovered(&mut self, writers: [Vec<GUID>; TOPICS]) -> Vec<(usize, GUID)> {
        self.discovered = writers;
        for s in &mut self.sampled {
            s.clear();
        }
        if !self.holding {
            for t in 0..TOPICS {
                if self.pinned[t].is_some_and(|p| !self.discovered[t].contains(&p)) {
                    self.pinned[t] = None;
                }
            }
            if self.pinned.iter().all(Option::is_none) {
                self.participant = None;
            }
            for t in 0..TOPICS {
                if let [w] = self.discovered[t][..] {
                    if self.may_pin(t, &w) {
                        self.pin(t, w);
                    }
                }
            }
        }
        let mut new = Vec::new();
        for t in 0..TOPICS {
            for w in self.discovered[t].clone() {
                if self.pinned[t] != Some(w) && self.foreign(t, w) {
                    new.push((t, w));
                }
            }
        }
        new
    }

    /// A sample from `w` on `topic`: used only if `w` is the pinned writer.
    pub fn sample(&mut self, topic: usize, w: GUID) -> Verdict {
        if self.pinned[topic] == Some(w) {
            return Verdict::Pinned;
        }
        if self.may_pin(topic, &w) {
            self.pin(topic, w);
            return Verdict::Pinned;
        }
        let listed = !self.sampled[topic].contains(&w);
        if listed {
            self.sampled[topic].push(w);
        }
        Verdict::Foreign {
            new: self.foreign(topic, w),
            listed,
        }
    }

    /// Writers on the read topics other than the pinned ones, now.
    pub fn foreign_present(&self) -> u32 {
        let mut n = 0;
        for t in 0..TOPICS {
            let mut seen: Vec<&GUID> = Vec::new();
            for w in self.discovered[t].iter().chain(&self.sampled[t]) {
                if self.pinned[t] != Some(*w) && !seen.contains(&w) {
                    seen.push(w);
                    n += 1;
                }
            }
        }
        n
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Writer `entity` of participant `p`.
    fn w(p: u8, entity: u8) -> GUID {
        let mut b = [0u8; 16];
        b[..12].fill(p);
        b[12..].copy_from_slice(&[0, 0, entity, 0x02]);
        GUID::from_bytes(b)
    }

    fn topics(list: &[(usize, GUID)]) -> [Vec<GUID>; TOPICS] {
        let mut t: [Vec<GUID>; TOPICS] = Default::default();
        for (i, g) in list {
            t[*i].push(*g);
        }
        t
    }

    #[test]
    fn the_bridges_writers_are_pinned_and_a_second_writer_is_foreign() {
        let mut tr = Trust::default();
        assert!(tr
            .discovered(topics(&[(0, w(1, 1)), (1, w(1, 2))]))
            .is_empty());
        assert_eq!(tr.foreign_present(), 0);
        assert_eq!(tr.pinned(0), Some(w(1, 1)));
        // A second participant publishes status and odometry.
        let new = tr.discovered(topics(&[
            (0, w(1, 1)),
            (0, w(9, 1)),
            (1, w(1, 2)),
            (1, w(9, 2)),
        ]));
        assert_eq!(new, vec![(0, w(9, 1)), (1, w(9, 2))]);
        assert_eq!(tr.foreign_present(), 2);
        assert_eq!(
            tr.sample(1, w(9, 2)),
            Verdict::Foreign {
                new: false,
                listed: true
            }
        );
        assert_eq!(tr.sample(1, w(1, 2)), Verdict::Pinned);
        // Gone again: clear to arm.
        tr.discovered(topics(&[(0, w(1, 1)), (1, w(1, 2))]));
        assert_eq!(tr.foreign_present(), 0);
        assert_eq!(tr.foreign_writers, 2);
    }

    #[test]
    fn two_writers_before_any_pin_leave_the_topic_unpinned() {
        let mut tr = Trust::default();
        tr.discovered(topics(&[(1, w(1, 2)), (1, w(9, 2))]));
        assert_eq!(tr.pinned(1), None);
        assert_eq!(tr.foreign_present(), 2);
        assert!(matches!(tr.sample(1, w(1, 2)), Verdict::Foreign { .. }));
    }

    #[test]
    fn a_writer_of_another_participant_is_foreign_even_alone_on_its_topic() {
        let mut tr = Trust::default();
        tr.discovered(topics(&[(0, w(1, 1))]));
        // The ack topic the bridge does not publish, from someone else.
        let new = tr.discovered(topics(&[(0, w(1, 1)), (3, w(9, 5))]));
        assert_eq!(new, vec![(3, w(9, 5))]);
        assert_eq!(tr.pinned(3), None);
        assert_eq!(tr.foreign_present(), 1);
    }

    #[test]
    fn a_first_sample_pins_like_discovery_and_a_stranger_sample_does_not() {
        let mut tr = Trust::default();
        assert_eq!(tr.sample(0, w(1, 1)), Verdict::Pinned);
        assert_eq!(
            tr.sample(1, w(9, 2)),
            Verdict::Foreign {
                new: true,
                listed: true
            }
        );
        assert_eq!(
            tr.sample(1, w(9, 2)),
            Verdict::Foreign {
                new: false,
                listed: false
            }
        );
        // Seen by its samples only (discovery lags): still there for the arm check.
        assert_eq!(tr.foreign_present(), 1);
    }

    #[test]
    fn while_holding_the_pins_stay_and_newcomers_are_dropped() {
        let mut tr = Trust::default();
        tr.discovered(topics(&[(0, w(1, 1)), (1, w(1, 2))]));
        tr.set_holding(true);
        // The bridge's writer vanishes in flight and a stranger takes the topic alone.
        let new = tr.discovered(topics(&[(0, w(1, 1)), (1, w(9, 2))]));
        assert_eq!(new, vec![(1, w(9, 2))]);
        assert_eq!(tr.pinned(1), Some(w(1, 2)));
        assert_eq!(
            tr.sample(1, w(9, 2)),
            Verdict::Foreign {
                new: false,
                listed: true
            }
        );
        // Disarmed: a restarted bridge (new GUIDs, same participant rule) is pinned again.
        tr.set_holding(false);
        tr.discovered(topics(&[(0, w(2, 1)), (1, w(2, 2))]));
        assert_eq!(tr.pinned(1), Some(w(2, 2)));
        assert_eq!(tr.pinned(0), Some(w(2, 1)));
        assert_eq!(tr.foreign_present(), 0);
    }
}
