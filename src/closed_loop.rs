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

#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ClosedLoopConfig {
    pub controller: ControllerConfig,
    pub plant: PlantConfig,
    /// Communication step h in s; `None` = the controller's sample period.
    pub communication_step: Option<f64>,
    /// Length of the run in s; `None` = the square trajectory's duration.
    pub duration: Option<f64>,
}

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
    /// The controller's output computed from it (held on the plant until the next point).
    pub output: ControllerOutput,
}

/// Runs the loop; one record per communication point from t = 0 to the end (exclusive).
pub fn run(cfg: &ClosedLoopConfig) -> Result<Vec<Record>, ConfigError> {
    let mut records = Vec::new();
    run_with(cfg, |r| records.push(*r))?;
    Ok(records)
}

/// Runs the loop and hands each record to `sink` (nothing is stored: for long runs and benches).
pub fn run_with(cfg: &ClosedLoopConfig, mut sink: impl FnMut(&Record)) -> Result<(), ConfigError> {
    let mut controller = Controller::new(&cfg.controller)?;
    let mut plant = Plant::new(&cfg.plant)?;
    let n = cfg.samples_per_step()?;
    let h = cfg.step();
    let steps = (cfg.duration() / h).round() as usize;
    let square = cfg.controller.square;
    for k in 0..steps {
        let t = k as f64 * h;
        let measured = *plant.measurements();
        let given = square.sample(t);
        let reference = controller.reference(&given);
        for _ in 0..n {
            controller.step(&measured, &given);
        }
        let output = *controller.output();
        plant.step(&output.pwm, h);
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
    pub final_alpha_hat_pitch: f64,
    pub final_alpha_hat_roll: f64,
    pub saturated_samples: usize,
}

pub fn summarise(records: &[Record], from: f64) -> Summary {
    let mut sum_sq = 0.0;
    let mut count = 0usize;
    let mut z_max: f64 = 0.0;
    let mut saturated = 0;
    for r in records.iter().filter(|r| r.time >= from) {
        let (ex, ey) = (r.measured.x - r.reference.x, r.measured.y - r.reference.y);
        sum_sq += ex * ex + ey * ey;
        count += 1;
        z_max = z_max.max((r.measured.z - r.reference.z).abs());
        saturated += r.output.saturated as usize;
    }
    let last = records.last().map(|r| r.output).unwrap_or_default();
    Summary {
        xy_rms: (sum_sq / count.max(1) as f64).sqrt(),
        z_max_error: z_max,
        final_alpha_hat_pitch: last.alpha_hat_pitch,
        final_alpha_hat_roll: last.alpha_hat_roll,
        saturated_samples: saturated,
    }
}
