//! The plant behind the simulated vehicles: `mixing_adaptive::Plant` in process, or the packaged
//! plant FMU through an FMI 2.0 importer ([`crate::fmu_plant`]), selected by
//! [`crate::config::SimPhysics::plant_backend`].

use crate::config::{PlantBackendKind, SimPhysics};
use mixing_adaptive::{ConfigError, Measurements, Plant};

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
pub fn build(physics: &SimPhysics) -> Result<Box<dyn PlantBackend>, ConfigError> {
    let plant = &physics.plant;
    match physics.plant_backend {
        PlantBackendKind::Core => Ok(Box::new(CorePlant(Plant::new(plant).map_err(|e| {
            ConfigError {
                field: format!("plant.{}", e.field),
                message: e.message,
            }
        })?))),
        PlantBackendKind::Fmu => {
            let path = physics.plant_fmu.as_ref().ok_or_else(|| ConfigError {
                field: "plant_fmu".into(),
                message: "plant_backend = \"fmu\" needs plant_fmu = path of QuadrotorPlant.fmu"
                    .into(),
            })?;
            Ok(Box::new(crate::fmu_plant::FmuPlant::new(path, plant)?))
        }
    }
}
