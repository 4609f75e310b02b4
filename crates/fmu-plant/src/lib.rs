//! `QuadrotorPlant`: the nonlinear Qball-X4 model of `mixing-adaptive` as an FMI 2.0
//! co-simulation FMU. Each communication step is integrated with RK4 sub-steps no longer than
//! `max_substep`, inputs u1..u4 held. The interface is declared once, in `interface.rs`;
//! `modelDescription/QuadrotorPlant.xml` is written from it.

#![deny(rustdoc::broken_intra_doc_links)]

mod interface;

use fmi2::declare::Value;
use fmi2::{FmuModel, ModelError};
use mixing_adaptive::{Measurements, Plant, PlantConfig};
use serde::{Deserialize, Serialize};

pub use interface::DECLARATIONS;

#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct PlantFmu {
    config: PlantConfig,
    /// Held PWM inputs u1..u4.
    u: [f64; 4],
    /// Held air velocity inputs wind_x, wind_y, wind_z (m/s, world frame).
    #[serde(default)]
    wind: [f64; 3],
    /// Scratch for the noise seed as the importer sees it (an fmi2Integer).
    noise_seed: i32,
    start_in_hover: bool,
    initial_thrust: [f64; 4],
    /// Built at exitInitializationMode from the parameters.
    plant: Option<Plant>,
}

fn config_error(e: &mixing_adaptive::ConfigError) -> ModelError {
    fmu_common::config_error::<PlantFmu>(e)
}

impl PlantFmu {
    /// An instance with the parameters of `config` (and the inputs of a hover).
    fn with_config(config: &PlantConfig) -> Self {
        let hover_pwm = config.vehicle.hover_pwm();
        let hover_thrust = config.vehicle.m * config.vehicle.g / 4.0;
        let mut fmu = PlantFmu {
            config: config.clone(),
            u: [hover_pwm; 4],
            wind: [0.0; 3],
            noise_seed: config.noise.seed as u32 as i32,
            start_in_hover: config.initial.thrust.is_none(),
            initial_thrust: config.initial.thrust.unwrap_or([hover_thrust; 4]),
            plant: None,
        };
        fmu.plant = fmu.build().ok();
        fmu
    }

    /// The plant (before initialisation: the preview), for the outputs.
    fn built(&self) -> Result<&Plant, ModelError> {
        self.plant.as_ref().ok_or_else(|| {
            ModelError::new("plant: not built (the parameters set so far are invalid)")
        })
    }

    fn measured(&self) -> Result<Measurements, ModelError> {
        Ok(*self.built()?.measurements())
    }

    fn thrusts(&self) -> Result<[f64; 4], ModelError> {
        Ok(self.built()?.thrusts())
    }

    /// The plant as the parameters describe it (before initialisation: a preview, so outputs
    /// read before exitInitializationMode already show the initial state).
    fn build(&self) -> Result<Plant, ModelError> {
        let mut cfg = self.config.clone();
        cfg.noise.seed = self.noise_seed as u32 as u64;
        cfg.initial.thrust = (!self.start_in_hover).then_some(self.initial_thrust);
        Plant::new(&cfg).map_err(|e| config_error(&e))
    }

    /// Keeps the pre-initialisation preview of the outputs current (after a parameter set).
    fn rebuild_preview(&mut self) {
        self.plant = self.build().ok();
    }
}

/// Every parameter of the FMU, by name, for the plant configuration `config`: what a tool sets
/// to simulate `config` with this FMU (`noise.seed` must fit 32 bits).
pub fn parameters(config: &PlantConfig) -> Vec<(&'static str, Value)> {
    fmi2::declare::parameter_values(&PlantFmu::with_config(config))
}

impl FmuModel for PlantFmu {
    fn instantiate(_resources: Option<&std::path::Path>) -> Self {
        PlantFmu::with_config(&PlantConfig::default())
    }

    /// One validation: every stored value passes its fmi2SetReal check, and the plant (the
    /// preview before initialisation) meets the invariants of a fresh one
    /// (`Plant::validate`) and is the one these parameters build; after initialisation it must
    /// exist.
    fn validate_state(&self, initialized: bool) -> Result<(), ModelError> {
        self.declared_check_stored()?;
        match &self.plant {
            Some(plant) => {
                plant.validate().map_err(|e| config_error(&e))?;
                let built = self.build()?;
                // The plant (or preview) is always rebuilt from the current parameters.
                if plant.config() != built.config() {
                    return Err(ModelError::new(
                        "the parameters differ from the configuration the plant was built from",
                    ));
                }
                Ok(())
            }
            None if initialized => Err(ModelError::new("plant: missing after initialisation")),
            None => Ok(()),
        }
    }

    fn exit_initialization(&mut self) -> Result<(), ModelError> {
        self.plant = Some(self.build()?);
        Ok(())
    }

    fn do_step(&mut self, _t: f64, h: f64) -> Result<(), ModelError> {
        let plant = self
            .plant
            .as_mut()
            .ok_or_else(|| ModelError::new("plant not initialised"))?;
        plant.set_wind(self.wind).map_err(|e| config_error(&e))?;
        plant.try_step(&self.u, h).map_err(ModelError::new)
    }
}

#[cfg(test)]
mod tests {
    use super::interface::*;
    use super::*;
    use fmi2::Interface;

    #[test]
    fn bad_parameters_are_refused_naming_the_variable() {
        let mut p = PlantFmu::instantiate(None);
        let e = p.set_real(VR_JX, 0.0).unwrap_err();
        assert!(e.0.starts_with("Jx = 0"), "{e}");
        assert_eq!(p.get_real(VR_JX).unwrap(), 0.03, "refused value not stored");
        let e = p.set_real(VR_U3, f64::NAN).unwrap_err();
        assert!(e.0.starts_with("u3 = NaN"), "{e}");
        let e = p.set_real(VR_D_Z, -1.0).unwrap_err();
        assert!(e.0.starts_with("d_z"), "{e}");
    }

    #[test]
    fn core_field_names_map_to_variables() {
        let v = fmi2::declare::variable_for_field::<PlantFmu>;
        assert_eq!(v("vehicle.jx"), "Jx");
        assert_eq!(v("vehicle.k_yaw"), "K_psi");
        assert_eq!(v("options.drag[5]"), "d_z");
        assert_eq!(v("initial.velocity[2]"), "vz0");
        assert_eq!(v("initial.rates[0]"), "theta_dot0");
        assert_eq!(v("initial.thrust[3]"), "T4_0");
        assert_eq!(v("initial.thrust"), "T1_0/T2_0/T3_0/T4_0");
        assert_eq!(v("noise.rate_std"), "noise_rate_std");
    }

    #[test]
    fn parameters_of_a_configuration_are_every_parameter_by_name() {
        let mut config = PlantConfig::default();
        config.vehicle.jx = 0.05;
        config.options.drag[3] = 0.25;
        config.noise.seed = u32::MAX as u64;
        config.initial.thrust = Some([1.0, 2.0, 3.0, 4.0]);
        let p = parameters(&config);
        let get = |n: &str| p.iter().find(|(name, _)| *name == n).map(|(_, v)| *v);
        assert_eq!(get("Jx"), Some(Value::Real(0.05)));
        assert_eq!(get("d_x"), Some(Value::Real(0.25)));
        assert_eq!(get("noise_seed"), Some(Value::Integer(-1)));
        assert_eq!(get("start_in_hover"), Some(Value::Boolean(false)));
        assert_eq!(get("T3_0"), Some(Value::Real(3.0)));
        assert_eq!(get("u1"), None, "inputs are not parameters");
        assert_eq!(p.len(), 40);
    }

    #[test]
    fn committed_model_description_is_current() {
        let path = concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../modelDescription/QuadrotorPlant.xml"
        );
        fmi2_description::check_committed::<PlantFmu>(path.as_ref())
            .unwrap_or_else(|e| panic!("{e}"));
    }

    #[test]
    fn committed_model_description_fmi3_is_current() {
        let path = concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../modelDescription/fmi3/QuadrotorPlant.xml"
        );
        fmi2_description::check_committed3::<PlantFmu>(path.as_ref())
            .unwrap_or_else(|e| panic!("{e}"));
    }

    #[test]
    fn outputs_before_initialisation_show_the_initial_state() {
        let mut p = PlantFmu::instantiate(None);
        assert_eq!(p.get_real(VR_X).unwrap(), -0.5);
        p.set_real(VR_Z0, 1.0).unwrap();
        assert_eq!(p.get_real(VR_Z).unwrap(), 1.0);
        assert!((p.get_real(VR_T1).unwrap() - 1.4 * 9.81 / 4.0).abs() < 1e-12);
    }
}
