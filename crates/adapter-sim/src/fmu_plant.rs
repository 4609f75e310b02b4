//! The plant as the packaged FMU (`dist/QuadrotorPlant.fmu`), loaded through the `fmi` crate
//! importer (via `cosim-native`'s loader): the simulated vehicle then flies the very binary that
//! the co-simulation validated.

use crate::plant_backend::PlantBackend;
use cosim_native::{load, Unit};
use mixing_adaptive::{ConfigError, Measurements, PlantConfig};
use std::path::Path;

const OUTPUTS: [&str; 12] = Measurements::NAMES;

pub struct FmuPlant {
    unit: Unit,
    vr_u: [u32; 4],
    vr_out: [u32; 16],
    out: [f64; 16],
    time: f64,
}

// SAFETY: an FMI 2.0 instance may be used from any thread as long as calls are not concurrent
// (our FMUs have no globals or thread-locals, checked by tests/fmu_*.rs); the simulated vehicle
// owns the plant and calls it from one thread at a time.
unsafe impl Send for FmuPlant {}

fn err(message: String) -> ConfigError {
    ConfigError {
        field: "plant_fmu".into(),
        message,
    }
}

/// The plant FMU's parameters for a core plant configuration (from the FMU's declarations).
fn parameters(c: &PlantConfig) -> Vec<(String, String)> {
    quadrotor_plant::parameters(c)
        .into_iter()
        .map(|(name, value)| (name.to_string(), value.to_string()))
        .collect()
}

impl FmuPlant {
    pub fn new(path: &Path, config: &PlantConfig) -> Result<Self, ConfigError> {
        if config.noise.seed > u32::MAX as u64 {
            return Err(err(format!(
                "noise.seed {} does not fit the FMU's 32-bit noise_seed",
                config.noise.seed
            )));
        }
        let mut unit = load("plant", path).map_err(|e| err(e.to_string()))?;
        for (name, value) in parameters(config) {
            unit.set_by_name(&name, &value).map_err(err)?;
        }
        unit.initialise(0.0).map_err(err)?;
        let vr = |n: &str| unit.vr(n).map_err(err);
        let mut vr_out = [0u32; 16];
        for (slot, name) in vr_out
            .iter_mut()
            .zip(OUTPUTS.iter().copied().chain(["T1", "T2", "T3", "T4"]))
        {
            *slot = vr(name)?;
        }
        let vr_u = [vr("u1")?, vr("u2")?, vr("u3")?, vr("u4")?];
        let mut plant = FmuPlant {
            unit,
            vr_u,
            vr_out,
            out: [0.0; 16],
            time: 0.0,
        };
        plant.read_outputs().map_err(err)?;
        Ok(plant)
    }

    fn read_outputs(&mut self) -> Result<(), String> {
        self.unit.get_reals(&self.vr_out, &mut self.out)
    }
}

impl PlantBackend for FmuPlant {
    fn step(&mut self, pwm: &[f64; 4], dt: f64) -> Result<(), String> {
        self.unit.set_reals(&self.vr_u, pwm)?;
        self.unit.do_step(self.time, dt)?;
        // t_k = k·dt would need k here; the FMU accepts round-off in the continuation check.
        self.time += dt;
        self.read_outputs()
    }

    fn measurements(&self) -> Measurements {
        let mut a = [0.0; 12];
        a.copy_from_slice(&self.out[..12]);
        Measurements::from_array(&a)
    }

    fn thrusts(&self) -> [f64; 4] {
        [self.out[12], self.out[13], self.out[14], self.out[15]]
    }
}
