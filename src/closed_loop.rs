//! The closed loop in one process (core + plant, no FMI): the baseline the co-simulation must
//! reproduce. It follows the same master algorithm as the FMU masters: at each communication
//! point the plant's measurement goes to the controller, which runs ⌈h/Ts⌉ samples on it (held),
//! and its last PWM is held on the plant over the next communication step.

use crate::config::{ConfigError, ControllerConfig};
use crate::control::controller::Controller;
use crate::plant::{Plant, PlantConfig};
use crate::reference::References;
use crate::signals::{ControllerOutput, Measurements};
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ClosedLoopConfig {
    pub controller: ControllerConfig,
    pub plant: PlantConfig,
    /// Communication step h in s; `None` = the controller's sample period.
    pub communication_step: Option<f64>,
    /// Length of the run in s; `None` = the square trajectory's duration.
    pub duration: Option<f64>,
    /// Transport and computation delay, in communication steps: the plant gets each command
    /// this many steps after the measurement it answers (hover before the first arrives).
    pub command_delay_steps: usize,
}

/// Most steps of delay a run may model (a second at 1 kHz).
pub const MAX_COMMAND_DELAY_STEPS: usize = 1000;

impl ClosedLoopConfig {
    /// The paper's experiment with true inertias `jx`, `jy` (the controller keeps its nominal ones).
    pub fn paper_experiment(jx: f64, jy: f64) -> Self {
        let mut c = ClosedLoopConfig::default();
        c.plant.vehicle.jx = jx;
        c.plant.vehicle.jy = jy;
        c
    }

    pub fn step(&self) -> f64 {
        self.communication_step
            .unwrap_or(self.controller.sample_period)
    }

    pub fn duration(&self) -> f64 {
        self.duration.unwrap_or(self.controller.square.duration)
    }

    fn check_delay(&self) -> Result<(), ConfigError> {
        if self.command_delay_steps > MAX_COMMAND_DELAY_STEPS {
            return Err(ConfigError {
                field: "command_delay_steps".into(),
                message: format!(
                    "{} must be at most {MAX_COMMAND_DELAY_STEPS}",
                    self.command_delay_steps
                ),
            });
        }
        Ok(())
    }

    /// Controller samples per communication step; h must be a whole multiple of Ts.
    pub fn samples_per_step(&self) -> Result<usize, ConfigError> {
        let h = self.step();
        let ts = self.controller.sample_period;
        if !(h.is_finite() && h > 0.0) {
            return Err(ConfigError {
                field: "communication_step".into(),
                message: format!("{h:?} must be > 0"),
            });
        }
        let n = (h / ts).round();
        if n < 1.0 || (n * ts - h).abs() > 1e-9 * h {
            return Err(ConfigError {
                field: "communication_step".into(),
                message: format!("{h:?} s is not a whole multiple of the sample period {ts:?} s"),
            });
        }
        Ok(n as usize)
    }
}

/// One communication point.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Record {
    pub time: f64,
    /// What the controller saw at this point.
    pub measured: Measurements,
    pub reference: References,
    /// The controller's output computed from it, held on the plant over one communication
    /// step once it arrives there (`command_delay_steps` points later; at once by default).
    pub output: ControllerOutput,
}

/// Runs the loop; one record per communication point from t = 0 to the end (exclusive).
pub fn run(cfg: &ClosedLoopConfig) -> Result<Vec<Record>, ConfigError> {
    let mut records = Vec::new();
    run_with(cfg, |r| records.push(*r))?;
    Ok(records)
}

/// Runs the loop and hands each record to `sink` (nothing is stored: for long runs and benches).
pub fn run_with(cfg: &ClosedLoopConfig, sink: impl FnMut(&Record)) -> Result<(), ConfigError> {
    fly(cfg, Controller::new(&cfg.controller)?, sink)
}

/// The loop of [`run_with`] with a given controller (tests fly refused designs through it).
pub(crate) fn fly(
    cfg: &ClosedLoopConfig,
    mut controller: Controller,
    mut sink: impl FnMut(&Record),
) -> Result<(), ConfigError> {
    let mut plant = Plant::new(&cfg.plant)?;
    let n = cfg.samples_per_step()?;
    cfg.check_delay()?;
    let h = cfg.step();
    let steps = (cfg.duration() / h).round() as usize;
    let square = cfg.controller.square;
    // Commands on their way to the plant, oldest first.
    let hover = [cfg.plant.vehicle.hover_pwm(); 4];
    let mut in_flight = std::collections::VecDeque::with_capacity(cfg.command_delay_steps + 1);
    in_flight.extend(std::iter::repeat_n(hover, cfg.command_delay_steps));
    for k in 0..steps {
        let t = k as f64 * h;
        let measured = *plant.measurements();
        let given = square.sample(t);
        let reference = controller.reference(&given);
        for _ in 0..n {
            controller.step(&measured, &given);
        }
        let output = *controller.output();
        in_flight.push_back(output.pwm);
        let applied = in_flight.pop_front().unwrap_or(output.pwm);
        plant.step(&applied, h);
        sink(&Record {
            time: t,
            measured,
            reference,
            output,
        });
    }
    Ok(())
}

/// Tracking metrics over the records with time ≥ `from`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Summary {
    pub xy_rms: f64,
    pub z_max_error: f64,
    pub z_rms: f64,
    /// Largest angle between the body and world z axes, rad: acos(cos θ cos φ).
    pub max_tilt: f64,
    pub final_alpha_hat_pitch: f64,
    pub final_alpha_hat_roll: f64,
    pub saturated_samples: usize,
    /// Saturated records over all records considered (records are communication points).
    pub saturated_fraction: f64,
}

pub fn summarise(records: &[Record], from: f64) -> Summary {
    let mut sum_sq = 0.0;
    let mut z_sum_sq = 0.0;
    let mut count = 0usize;
    let mut z_max: f64 = 0.0;
    let mut max_tilt: f64 = 0.0;
    let mut saturated = 0;
    for r in records.iter().filter(|r| r.time >= from) {
        let m = &r.measured;
        let (ex, ey) = (m.x - r.reference.x, m.y - r.reference.y);
        let ez = m.z - r.reference.z;
        sum_sq += ex * ex + ey * ey;
        z_sum_sq += ez * ez;
        count += 1;
        z_max = z_max.max(ez.abs());
        // NaN-proof: a NaN attitude (a diverged flight) counts as a full tumble.
        let tilt = (m.theta.cos() * m.phi.cos()).clamp(-1.0, 1.0).acos();
        max_tilt = max_tilt.max(if tilt.is_nan() { PI } else { tilt });
        saturated += r.output.saturated as usize;
    }
    let last = records.last().map(|r| r.output).unwrap_or_default();
    let n = count.max(1) as f64;
    Summary {
        xy_rms: (sum_sq / n).sqrt(),
        z_max_error: z_max,
        z_rms: (z_sum_sq / n).sqrt(),
        max_tilt,
        final_alpha_hat_pitch: last.alpha_hat_pitch,
        final_alpha_hat_roll: last.alpha_hat_roll,
        saturated_samples: saturated,
        saturated_fraction: saturated as f64 / n,
    }
}

#[cfg(test)]
mod tests {
    //! The refusal of `design = "paper"` is not arbitrary: flown anyway, through the design
    //! step without its sampled-stability check, those gains lose the vehicle.
    use super::*;
    use crate::config::GainDesign;

    /// 2 s from hover with a 0.01 rad yaw offset to excite the yaw loop; `checked = false`
    /// flies the design even where validation refuses it.
    fn two_seconds(design: GainDesign, ts: f64, checked: bool) -> (Summary, Measurements) {
        let mut cfg = ClosedLoopConfig::default();
        cfg.controller.design = design;
        cfg.controller.sample_period = ts;
        cfg.plant.initial.attitude[2] = 0.01;
        cfg.duration = Some(2.0);
        let designed = if checked {
            cfg.controller.validated()
        } else {
            cfg.controller.designed_unchecked()
        };
        let mut records = Vec::new();
        fly(&cfg, Controller::from_design(designed.unwrap()), |r| {
            records.push(*r)
        })
        .unwrap();
        let last = records.last().unwrap().measured;
        (summarise(&records, 0.0), last)
    }

    #[test]
    fn a_delayed_command_reaches_the_plant_that_many_steps_late() {
        let mut cfg = ClosedLoopConfig::default();
        cfg.plant.initial.attitude[2] = 0.01; // the controller answers at once
        cfg.duration = Some(0.01);
        cfg.command_delay_steps = 3;
        let delayed = run(&cfg).unwrap();
        cfg.command_delay_steps = 0;
        let prompt = run(&cfg).unwrap();
        // For three steps the plant holds hover, whatever the controller said.
        let h = cfg.step();
        let mut hovering = Plant::new(&cfg.plant).unwrap();
        let hover = [cfg.plant.vehicle.hover_pwm(); 4];
        for (k, record) in delayed.iter().enumerate().skip(1).take(3) {
            hovering.step(&hover, h);
            assert_eq!(record.measured, *hovering.measurements(), "step {k}");
        }
        assert_ne!(prompt[3].measured, delayed[3].measured);
        // Then it gets the first command: one step more of the prompt run's first input.
        let mut late = hovering.clone();
        late.step(&prompt[0].output.pwm, h);
        assert_eq!(delayed[4].measured, *late.measurements());
        cfg.command_delay_steps = MAX_COMMAND_DELAY_STEPS + 1;
        assert_eq!(run(&cfg).unwrap_err().field, "command_delay_steps");
    }

    #[test]
    fn paper_gains_really_diverge_at_500_250_and_100_hz() {
        for ts in [2e-3, 4e-3, 1e-2] {
            let refused = ControllerConfig {
                sample_period: ts,
                ..Default::default()
            };
            assert!(refused.validated().is_err(), "Ts = {ts} must be refused");
            let (paper, _) = two_seconds(GainDesign::Paper, ts, false);
            // The yaw loop saturates the rotors, and the vehicle leaves its altitude.
            assert!(paper.saturated_fraction > 0.9, "Ts = {ts}: {paper:?}");
            assert!(paper.z_max_error > 1.0, "Ts = {ts}: {paper:?}");
            // The discrete design at the same rate settles the same offset without saturating.
            let (discrete, last) = two_seconds(GainDesign::Discrete, ts, true);
            assert_eq!(discrete.saturated_samples, 0, "Ts = {ts}");
            assert!(discrete.z_max_error < 1e-3, "Ts = {ts}: {discrete:?}");
            assert!(last.psi.abs() < 0.2 * 0.01, "Ts = {ts}: ψ = {}", last.psi);
        }
    }

    #[test]
    fn paper_gains_at_1_khz_are_a_few_percent_from_a_limit_cycle() {
        // Refused at 1 ms as barely stable; 5 % slower the same gains hold the rotors in
        // saturation nearly all the time, while at 1 ms itself they (just) settle.
        let at_1khz = ControllerConfig {
            sample_period: 1e-3,
            ..Default::default()
        };
        assert!(at_1khz.validated().is_err());
        let (at_1ms, _) = two_seconds(GainDesign::Paper, 1e-3, false);
        assert!(at_1ms.saturated_fraction < 0.01, "{at_1ms:?}");
        let (slower, _) = two_seconds(GainDesign::Paper, 1.05e-3, false);
        assert!(slower.saturated_fraction > 0.9, "{slower:?}");
        for ts in [1e-3, 1.05e-3] {
            let (discrete, last) = two_seconds(GainDesign::Discrete, ts, true);
            assert_eq!(discrete.saturated_samples, 0, "Ts = {ts}");
            assert!(last.psi.abs() < 0.2 * 0.01, "Ts = {ts}: ψ = {}", last.psi);
        }
    }
}
