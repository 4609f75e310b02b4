//! The in-process plant behind a link whose faults are scripted in the vehicle's own time: state
//! at the vehicle's rate, silences (stalls), seeded loss both ways and a delay of whole loop
//! periods each way. Its clock is the loop's period count (the `t` of each read), so flown with
//! the loop's virtual clock (`mac_adapter::flight_loop::pacing::Virtual`) the same script gives
//! the same flight on any machine, however loaded: a test of a rule about time checks the
//! rule, not the scheduler.
//!
//! Per loop period at time `t` the vehicle steps its plant up to `t` on the command it holds
//! (commands take effect when their delay has passed), sends one sample per vehicle period
//! through the faults, and the read gives the newest sample that has arrived by `t`.

use crate::config::SimPhysics;
use crate::sim_vehicle::SimCore;
use mac_adapter_core::vehicle::{LinkStats, ReadMode, ReadOutcome, Sample, Vehicle, VehicleError};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::collections::VecDeque;
use std::sync::{Arc, Mutex};

/// What the link does to the stream, in the vehicle's time.
#[derive(Debug, Clone, PartialEq)]
pub struct LinkScript {
    /// The vehicle's state period, s (a whole multiple of the loop's period).
    pub sample_period: f64,
    /// First silence: no sample is sent from this vehicle time on for `stall_duration_s`.
    pub stall_start_s: Option<f64>,
    pub stall_duration_s: f64,
    /// Silences again every this many seconds after the first.
    pub stall_repeat_s: Option<f64>,
    /// Fraction of samples and of commands lost (seeded, independent draws).
    pub loss_rate: f64,
    pub seed: u64,
    /// One-way delay in loop periods, for samples and commands alike.
    pub delay_periods: u32,
}

impl LinkScript {
    /// A clean link at `sample_period`.
    pub fn clean(sample_period: f64) -> Self {
        LinkScript {
            sample_period,
            stall_start_s: None,
            stall_duration_s: 0.0,
            stall_repeat_s: None,
            loss_rate: 0.0,
            seed: 0,
            delay_periods: 0,
        }
    }

    /// Whether vehicle time `t_us` falls in a silence.
    fn stalled(&self, t_us: u64) -> bool {
        let Some(start) = self.stall_start_s else {
            return false;
        };
        let (start, dur) = (to_us(start), to_us(self.stall_duration_s));
        if t_us < start {
            return false;
        }
        let since = t_us - start;
        let since = match self.stall_repeat_s.map(to_us) {
            Some(r) if r > 0 => since % r,
            _ => since,
        };
        since < dur
    }
}

/// What the script did, for the test's own checks.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct ScriptCounters {
    pub samples_sent: u64,
    pub withheld: u64,
    pub lost_out: u64,
    pub lost_in: u64,
    pub commands_applied: u64,
    pub arm_requests: u64,
    pub disarm_requests: u64,
    /// The vehicle's own armed flag when the loop deactivated it.
    pub armed_at_end: bool,
    /// Whether the plant ever ran (it is held on its stand until the first armed command).
    pub physics_ran: bool,
}

fn to_us(s: f64) -> u64 {
    (s * 1e6).round() as u64
}

/// Samples and commands in flight hold a handful of entries at once (the delay is a few
/// periods): sized once so a period never allocates.
const IN_FLIGHT: usize = 64;

pub struct ScriptedLinkVehicle {
    physics: SimPhysics,
    script: LinkScript,
    core: Option<SimCore>,
    rng: ChaCha8Rng,
    delay_us: u64,
    /// Samples on their way to the loop: (arrival time µs, sample).
    samples: VecDeque<(u64, Sample)>,
    /// Commands on their way to the plant: (effect time µs, PWM, armed flag).
    commands: VecDeque<(u64, [f64; 4], bool)>,
    held: ([f64; 4], bool),
    round_trip: Option<f64>,
    stats: LinkStats,
    counters: ScriptCounters,
    /// The counters, published when the loop deactivates the vehicle (no lock in a period).
    published: Arc<Mutex<ScriptCounters>>,
}

impl ScriptedLinkVehicle {
    /// The vehicle with `physics`, its plant stepped every `script.sample_period`, behind a
    /// link doing what `script` says; `loop_period` is the controller's (the delay's unit).
    pub fn new(physics: &SimPhysics, script: LinkScript, loop_period: f64) -> Self {
        ScriptedLinkVehicle {
            physics: physics.clone(),
            rng: ChaCha8Rng::seed_from_u64(script.seed),
            delay_us: script.delay_periods as u64 * to_us(loop_period),
            script,
            core: None,
            samples: VecDeque::with_capacity(IN_FLIGHT),
            commands: VecDeque::with_capacity(IN_FLIGHT),
            held: ([0.0; 4], false),
            round_trip: None,
            stats: LinkStats::default(),
            counters: ScriptCounters::default(),
            published: Arc::default(),
        }
    }

    /// Where the counters appear once the run has shut the vehicle down.
    pub fn counters(&self) -> Arc<Mutex<ScriptCounters>> {
        self.published.clone()
    }

    /// The plant's state (the truth, whatever the link delivered).
    pub fn core(&self) -> Option<&SimCore> {
        self.core.as_ref()
    }

    fn lost(&mut self) -> bool {
        self.script.loss_rate > 0.0 && self.rng.gen::<f64>() < self.script.loss_rate
    }

    /// Sends the plant's current sample through the faults.
    fn send_sample(&mut self) -> Result<(), VehicleError> {
        let s = self.core_mut()?.sample();
        if self.script.stalled(s.time_usec) {
            self.counters.withheld += 1;
        } else if self.lost() {
            self.counters.lost_out += 1;
        } else {
            self.samples.push_back((s.time_usec + self.delay_us, s));
            self.counters.samples_sent += 1;
        }
        Ok(())
    }

    /// Steps the plant up to `t_us`, one vehicle period at a time, applying the commands that
    /// have arrived and sending a sample after each step.
    fn advance_to(&mut self, t_us: u64) -> Result<(), VehicleError> {
        loop {
            let core = self.core_mut()?;
            let dt_us = to_us(core.dt());
            let next = core.time_usec() + dt_us;
            if next > t_us {
                return Ok(());
            }
            let now = core.time_usec();
            while let Some(&(due, pwm, armed)) = self.commands.front() {
                if due > now {
                    break;
                }
                self.commands.pop_front();
                self.held = (pwm, armed);
                self.counters.commands_applied += 1;
            }
            let (pwm, armed) = self.held;
            self.core_mut()?
                .command(&pwm, armed)
                .map_err(VehicleError::Io)?;
            self.send_sample()?;
        }
    }

    fn core_mut(&mut self) -> Result<&mut SimCore, VehicleError> {
        self.core
            .as_mut()
            .ok_or_else(|| VehicleError::Io("simulation not configured".into()))
    }
}

impl Vehicle for ScriptedLinkVehicle {
    fn on_configure(&mut self, _lockstep: bool) -> Result<(), VehicleError> {
        let core = SimCore::new(&self.physics, self.script.sample_period)
            .map_err(|e| VehicleError::Io(e.to_string()))?;
        self.core = Some(core);
        Ok(())
    }

    fn on_activate(&mut self) -> Result<(), VehicleError> {
        // The sample at vehicle time 0, as a vehicle streams before anyone commands it.
        self.send_sample()
    }

    fn on_deactivate(&mut self) -> Result<(), VehicleError> {
        let core = self.core_mut()?;
        let (armed, ran) = (core.armed(), core.physics_running());
        self.counters.armed_at_end = armed;
        self.counters.physics_ran = ran;
        if let Ok(mut c) = self.published.lock() {
            *c = self.counters;
        }
        Ok(())
    }

    fn read(&mut self, t: f64, _dt: f64, _mode: ReadMode) -> Result<ReadOutcome, VehicleError> {
        let t_us = to_us(t);
        self.advance_to(t_us)?;
        let mut newest = None;
        while let Some(&(arrives, s)) = self.samples.front() {
            if arrives > t_us {
                break;
            }
            self.samples.pop_front();
            self.stats.link.received += 1;
            self.stats.clock.fresh += 1;
            newest = Some(s);
        }
        Ok(newest.map_or(ReadOutcome::Nothing, ReadOutcome::New))
    }

    fn send_pwm(
        &mut self,
        t: f64,
        _dt: f64,
        pwm: &[f64; 4],
        armed: bool,
    ) -> Result<(), VehicleError> {
        self.stats.link.sent += 1;
        if self.lost() {
            self.counters.lost_in += 1;
            return Ok(());
        }
        self.commands
            .push_back((to_us(t) + self.delay_us, *pwm, armed));
        Ok(())
    }

    fn request_arm(&mut self, arm: bool) -> Result<(), VehicleError> {
        if arm {
            self.counters.arm_requests += 1;
        } else {
            self.counters.disarm_requests += 1;
        }
        self.core_mut()?.set_armed(arm);
        Ok(())
    }

    fn is_armed(&self) -> bool {
        self.core.as_ref().is_some_and(SimCore::armed)
    }

    fn stats(&self) -> LinkStats {
        self.stats
    }

    fn probe_round_trip(&mut self) -> Result<bool, VehicleError> {
        // The link's delay both ways and the plant's own command delay; the probe itself is
        // never lost (the loss of probes is mac-sim-vehicle's to test, over TIMESYNC).
        let link = 2.0 * self.delay_us as f64 * 1e-6;
        self.round_trip = Some(link + self.physics.plant.command_delay);
        Ok(true)
    }

    fn take_round_trip(&mut self) -> Option<f64> {
        self.round_trip.take()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn silences_repeat_on_the_vehicle_clock() {
        let mut s = LinkScript::clean(5e-4);
        s.stall_start_s = Some(0.02);
        s.stall_duration_s = 0.02;
        s.stall_repeat_s = Some(0.04);
        let stalled: Vec<bool> = [0, 19_999, 20_000, 39_999, 40_000, 60_000, 80_000]
            .iter()
            .map(|&t| s.stalled(t))
            .collect();
        assert_eq!(stalled, [false, false, true, true, false, true, false]);
        s.stall_repeat_s = None;
        assert!(!s.stalled(60_000));
    }
}
