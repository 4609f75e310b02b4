//! Commands on their way to the rotors: the link, the flight stack's output path and the ESCs
//! between a controller and the vehicle. Each command acts from the first plant step that
//! starts `delay` s (of plant time) or more after it was given; until the first one arrives,
//! the initial command (hover) acts.

use serde::{Deserialize, Serialize};
use std::collections::VecDeque;

/// Most commands a delay line holds: the delay over the plant's step, plus one.
pub const MAX_IN_FLIGHT: usize = 4096;

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DelayLine {
    delay: f64,
    /// (time given, command), oldest first; all given less than `delay` before the last step.
    in_flight: VecDeque<(f64, [f64; 4])>,
    acting: [f64; 4],
}

impl DelayLine {
    /// An empty line of `delay` s (≥ 0) with `initial` acting; its storage is reserved here, so
    /// no later call allocates.
    pub fn new(delay: f64, initial: [f64; 4]) -> Self {
        let capacity = if delay > 0.0 { MAX_IN_FLIGHT } else { 0 };
        DelayLine {
            delay,
            in_flight: VecDeque::with_capacity(capacity),
            acting: initial,
        }
    }

    pub fn delay(&self) -> f64 {
        self.delay
    }

    /// The command that acted over the last step.
    pub fn acting(&self) -> &[f64; 4] {
        &self.acting
    }

    /// `u` given at plant time `now`, before a step of `dt`: the command that acts over it.
    /// `Err` when the line would hold more than [`MAX_IN_FLIGHT`] commands.
    pub fn pass(&mut self, now: f64, u: &[f64; 4], dt: f64) -> Result<[f64; 4], String> {
        if self.delay == 0.0 {
            return Ok(*u);
        }
        if self.in_flight.len() >= MAX_IN_FLIGHT {
            return Err(format!(
                "a command delay of {:?} s at steps of {dt:?} s holds more than {MAX_IN_FLIGHT} \
                 commands in flight: lengthen the step or shorten command_delay",
                self.delay
            ));
        }
        self.in_flight.push_back((now, *u));
        // Round-off in the accumulated plant time must not cost a whole step.
        let due = now + 1e-6 * dt;
        while let Some(&(given, command)) = self.in_flight.front() {
            if given + self.delay > due {
                break;
            }
            self.acting = command;
            self.in_flight.pop_front();
        }
        Ok(self.acting)
    }

    /// The commands in flight and the one acting are finite, and no more than the line holds.
    pub fn check(&self) -> Result<(), String> {
        if self.in_flight.len() > MAX_IN_FLIGHT {
            return Err(format!("holds {} commands", self.in_flight.len()));
        }
        let finite = |u: &[f64; 4]| u.iter().all(|v| v.is_finite());
        if !finite(&self.acting)
            || self
                .in_flight
                .iter()
                .any(|(t, u)| !t.is_finite() || !finite(u))
        {
            return Err("holds a non-finite command or time".into());
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_command_acts_from_the_first_step_after_its_delay() {
        let hover = [0.3; 4];
        let mut line = DelayLine::new(0.012, hover);
        let h = 0.004;
        let mut t = 0.0;
        let mut acting = Vec::new();
        for k in 0..6 {
            let u = [k as f64; 4];
            acting.push(line.pass(t, &u, h).unwrap()[0]);
            t += h;
        }
        // Given at 0, 4, 8 … ms; 12 ms late: hover for three steps, then 0, 1, 2.
        assert_eq!(acting, [0.3, 0.3, 0.3, 0.0, 1.0, 2.0]);
    }

    #[test]
    fn a_fraction_of_a_step_costs_a_whole_one_and_zero_is_no_line() {
        let mut line = DelayLine::new(0.001, [9.0; 4]);
        assert_eq!(line.pass(0.0, &[1.0; 4], 0.004).unwrap(), [9.0; 4]);
        assert_eq!(line.pass(0.004, &[2.0; 4], 0.004).unwrap(), [1.0; 4]);
        let mut none = DelayLine::new(0.0, [9.0; 4]);
        assert_eq!(none.pass(0.0, &[1.0; 4], 0.004).unwrap(), [1.0; 4]);
    }

    #[test]
    fn a_line_longer_than_it_can_hold_is_an_error_not_an_allocation() {
        let mut line = DelayLine::new(1.0, [0.0; 4]);
        let capacity = line.in_flight.capacity();
        let h = 1e-4;
        let mut result = Ok([0.0; 4]);
        for k in 0..=MAX_IN_FLIGHT {
            result = line.pass(k as f64 * h, &[0.0; 4], h);
            if result.is_err() {
                break;
            }
        }
        assert!(result.unwrap_err().contains("command delay"));
        assert_eq!(line.in_flight.capacity(), capacity);
    }
}
