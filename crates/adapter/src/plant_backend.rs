//! The plant behind the simulated vehicles. Today: `mixing_adaptive::Plant` in process.
//! An FMU-backed plant (dist/QuadrotorPlant.fmu through an FMI 2.0 importer: inputs u1..u4,
//! outputs x … psi_dot, T1..T4) implements this same trait and is selected in
//! [`crate::config::SimPhysics::plant_backend`]; nothing else changes.

use crate::config::PlantBackendKind;
use mixing_adaptive::{ConfigError, Measurements, Plant, PlantConfig};

pub trait PlantBackend: Send {
    /// Advance by `dt` with PWM held.
    fn step(&mut self, pwm: &[f64; 4], dt: f64) -> Result<(), String>;
    /// Measurement at the end of the last step.
    fn measurements(&self) -> Measurements;
    /// Rotor thrusts T1..T4 in N (for logs and tests).
    fn thrusts(&self) -> [f64; 4];
}

/// The core's plant, stepped directly: deterministic, bit for bit.
pub struct CorePlant(pub Plant);

impl PlantBackend for CorePlant {
    fn step(&mut self, pwm: &[f64; 4], dt: f64) -> Result<(), String> {
        self.0.step(pwm, dt);
        Ok(())
    }

    fn measurements(&self) -> Measurements {
        *self.0.measurements()
    }

    fn thrusts(&self) -> [f64; 4] {
        self.0.thrusts()
    }
}

/// Builds the configured backend.
pub fn build(
    kind: PlantBackendKind,
    plant: &PlantConfig,
) -> Result<Box<dyn PlantBackend>, ConfigError> {
    match kind {
        PlantBackendKind::Core => Ok(Box::new(CorePlant(Plant::new(plant).map_err(|e| {
            ConfigError {
                field: format!("plant.{}", e.field),
                message: e.message,
            }
        })?))),
        // Plug-in point for the FMU importer: construct it here from `plant`'s parameters.
    }
}
