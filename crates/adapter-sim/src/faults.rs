//! Fault injection for the simulated vehicle's link: loss (both directions), added delay,
//! single-byte corruption, stalls (nothing sent for a while), and on a stream link (serial)
//! garbage bytes between frames and frames written in two parts. Seeded ChaCha8, so a fault
//! pattern is the same on every run with the same file.

use crate::config::FaultConfig;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::collections::VecDeque;
use vehicle_mavlink::transport::Transport;

#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct FaultCounters {
    pub lost_out: u64,
    pub lost_in: u64,
    pub corrupted: u64,
    pub delayed: u64,
    /// Datagrams not sent because a stall was on.
    pub withheld: u64,
    pub stalls: u64,
    /// Stream links: garbage bytes written between frames, and frames written in two parts.
    pub garbage_bytes: u64,
    pub split_frames: u64,
}

/// STX of a MAVLink 2 frame: never part of the injected garbage, so every garbage byte is one
/// the reader must skip (and counts).
const STX_V2: u8 = 0xFD;
/// Pause between the two parts of a split frame: long enough for the reader to see the first.
const SPLIT_PAUSE: std::time::Duration = std::time::Duration::from_micros(300);

pub struct Faults {
    cfg: FaultConfig,
    rng: ChaCha8Rng,
    queue: VecDeque<(i64, [u8; 280], usize)>,
    stall_until_ns: Option<i64>,
    next_stall_t: Option<f64>,
    pub counters: FaultCounters,
}

impl Faults {
    pub fn new(cfg: &FaultConfig) -> Self {
        Faults {
            cfg: cfg.clone(),
            rng: ChaCha8Rng::seed_from_u64(cfg.seed),
            queue: VecDeque::with_capacity(1024),
            stall_until_ns: None,
            next_stall_t: cfg.stall_start_s,
            counters: FaultCounters::default(),
        }
    }

    /// Starts or ends a stall; `sim_t` is the vehicle clock, `now` the monotonic clock (ns).
    pub fn update_stall(&mut self, sim_t: f64, now: i64) {
        if let Some(until) = self.stall_until_ns {
            if now >= until {
                self.stall_until_ns = None;
            }
        }
        if let Some(start) = self.next_stall_t {
            if self.stall_until_ns.is_none() && sim_t >= start {
                self.stall_until_ns = Some(now + (self.cfg.stall_duration_s * 1e9) as i64);
                self.counters.stalls += 1;
                self.next_stall_t = self.cfg.stall_repeat_s.map(|r| start + r);
            }
        }
    }

    pub fn stalled(&self) -> bool {
        self.stall_until_ns.is_some()
    }

    /// Whether an incoming datagram is lost.
    pub fn lose_incoming(&mut self) -> bool {
        let lost = self.cfg.loss_rate > 0.0 && self.rng.gen::<f64>() < self.cfg.loss_rate;
        self.counters.lost_in += lost as u64;
        lost
    }

    /// Sends a frame through the faults.
    pub fn send(&mut self, sock: &mut Transport, mut frame: [u8; 280], len: usize, now: i64) {
        if self.stalled() {
            self.counters.withheld += 1;
            return;
        }
        if self.cfg.loss_rate > 0.0 && self.rng.gen::<f64>() < self.cfg.loss_rate {
            self.counters.lost_out += 1;
            return;
        }
        if self.cfg.corrupt_rate > 0.0 && self.rng.gen::<f64>() < self.cfg.corrupt_rate {
            let i = self.rng.gen_range(0..len);
            frame[i] ^= self.rng.gen_range(1..=255u8);
            self.counters.corrupted += 1;
        }
        if self.cfg.delay_s > 0.0 {
            self.counters.delayed += 1;
            self.queue
                .push_back((now + (self.cfg.delay_s * 1e9) as i64, frame, len));
        } else {
            self.write(sock, &frame[..len]);
        }
    }

    /// Writes one frame; on a stream, maybe after garbage and maybe in two parts.
    fn write(&mut self, sock: &mut Transport, frame: &[u8]) {
        if !sock.is_stream() {
            sock.send_raw(frame);
            return;
        }
        if self.cfg.garbage_rate > 0.0 && self.rng.gen::<f64>() < self.cfg.garbage_rate {
            let n = self.rng.gen_range(1..=self.cfg.garbage_max_bytes.max(1));
            let mut junk = [0u8; 64];
            for b in junk.iter_mut().take(n) {
                *b = self.rng.gen_range(0..=255u8);
                if *b == STX_V2 {
                    *b = 0;
                }
            }
            sock.send_raw(&junk[..n]);
            self.counters.garbage_bytes += n as u64;
        }
        if self.cfg.split_rate > 0.0 && self.rng.gen::<f64>() < self.cfg.split_rate {
            let cut = self.rng.gen_range(1..frame.len());
            sock.send_raw(&frame[..cut]);
            std::thread::sleep(SPLIT_PAUSE);
            sock.send_raw(&frame[cut..]);
            self.counters.split_frames += 1;
        } else {
            sock.send_raw(frame);
        }
    }

    /// Sends the delayed frames that are due.
    pub fn pump(&mut self, sock: &mut Transport, now: i64) {
        while self.queue.front().is_some_and(|(due, _, _)| *due <= now) {
            if let Some((_, frame, len)) = self.queue.pop_front() {
                self.write(sock, &frame[..len]);
            }
        }
    }
}
