//! `WindDisturbance`: the wind model of `mixing-adaptive` (steady wind, Dryden turbulence,
//! 1−cos gusts) as an FMI 2.0 co-simulation FMU. Outputs wind_x, wind_y, wind_z, named as the
//! plant's inputs, so a system wires them name to name; input z is the vehicle's altitude. The
//! interface is declared once, in `interface.rs`; `modelDescription/WindDisturbance.xml` is
//! written from it.

#![deny(rustdoc::broken_intra_doc_links)]

mod interface;

use fmi2::{FmuModel, ModelError};
use mixing_adaptive::wind::{Wind, WindConfig};
use mixing_adaptive::ConfigError;
use serde::{Deserialize, Serialize};

pub use interface::DECLARATIONS;

#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct WindFmu {
    config: WindConfig,
    /// Held altitude input, m.
    z: f64,
    /// The seed as the importer sees it (an fmi2Integer).
    seed: i32,
    /// The wind's clock starts here: sample k is at start_time + k Ts.
    start_time: f64,
    /// Built at exitInitializationMode (before: a preview from the parameters set so far).
    wind: Option<Wind>,
}

fn config_error(e: &ConfigError) -> ModelError {
    fmu_common::config_error::<WindFmu>(e)
}

impl WindFmu {
    fn build(&self) -> Result<Wind, ModelError> {
        let mut cfg = self.config.clone();
        cfg.seed = self.seed as u32 as u64;
        Wind::new(&cfg, self.z).map_err(|e| config_error(&e))
    }

    /// The outputs wind_x, wind_y, wind_z.
    fn velocity(&self) -> Result<[f64; 3], ModelError> {
        let wind = self.wind.as_ref().ok_or_else(|| {
            ModelError::new("wind: not built (the parameters set so far are invalid)")
        })?;
        Ok(wind.velocity())
    }

    /// Keeps the pre-initialisation preview of the outputs current.
    fn preview(&mut self) {
        self.wind = self.build().ok();
    }
}

impl FmuModel for WindFmu {
    fn instantiate(_resources: Option<&std::path::Path>) -> Self {
        let mut fmu = WindFmu {
            config: WindConfig::default(),
            z: 0.0,
            seed: 0,
            start_time: 0.0,
            wind: None,
        };
        fmu.preview();
        fmu
    }

    /// One validation: every stored value passes its fmi2Set* check, and the generator meets
    /// the invariants of a fresh one (`Wind::validate`) built from these parameters.
    fn validate_state(&self, initialized: bool) -> Result<(), ModelError> {
        self.declared_check_stored()?;
        if !self.start_time.is_finite() {
            return Err(ModelError::new("start time: must be finite"));
        }
        match &self.wind {
            Some(wind) => {
                wind.validate().map_err(|e| config_error(&e))?;
                if wind.config() != self.build()?.config() {
                    return Err(ModelError::new(
                        "the parameters differ from the configuration the wind was built from",
                    ));
                }
                Ok(())
            }
            None if initialized => Err(ModelError::new("wind: missing after initialisation")),
            None => Ok(()),
        }
    }

    fn enter_initialization(&mut self, start_time: f64) -> Result<(), ModelError> {
        self.start_time = start_time;
        Ok(())
    }

    fn exit_initialization(&mut self) -> Result<(), ModelError> {
        self.wind = Some(self.build()?);
        Ok(())
    }

    fn do_step(&mut self, t: f64, h: f64) -> Result<(), ModelError> {
        let z = self.z;
        let elapsed = t + h - self.start_time;
        let wind = self
            .wind
            .as_mut()
            .ok_or_else(|| ModelError::new("wind not initialised"))?;
        wind.try_advance_to(elapsed, z)
            .map_err(|e| ModelError::new(format!("communicationStepSize = {h:?} s: {e}")))
    }
}

#[cfg(test)]
mod tests {
    use super::interface::*;
    use super::*;
    use fmi2::Interface;

    #[test]
    fn bad_parameters_are_refused_naming_the_variable() {
        let mut w = WindFmu::instantiate(None);
        let e = w.set_real(VR_GUST_Y_DURATION, 0.0).unwrap_err();
        assert!(
            e.0.starts_with("gust_y_duration = 0.0: must be in [0.001"),
            "{e}"
        );
        assert_eq!(w.get_real(VR_GUST_Y_DURATION).unwrap(), 1.0);
        let e = w.set_integer(VR_TURBULENCE_LEVEL, 4).unwrap_err();
        assert!(e.0.contains("turbulence_level"), "{e}");
        let e = w.set_real(VR_Z, f64::NAN).unwrap_err();
        assert!(e.0.starts_with("z = NaN"), "{e}");
    }

    #[test]
    fn core_field_names_map_to_variables() {
        let v = fmi2::declare::variable_for_field::<WindFmu>;
        assert_eq!(v("steady[2]"), "steady_z");
        assert_eq!(v("gusts[1].start"), "gust_y_start");
        assert_eq!(
            v("gusts[1]"),
            "gust_y_amplitude/gust_y_duration/gust_y_start"
        );
        assert_eq!(v("w20"), "w20");
        assert_eq!(v("not_a_field"), "not_a_field");
    }

    #[test]
    fn committed_model_description_is_current() {
        let path = concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../modelDescription/WindDisturbance.xml"
        );
        fmi2_description::check_committed::<WindFmu>(path.as_ref())
            .unwrap_or_else(|e| panic!("{e}"));
    }

    #[test]
    fn committed_model_description_fmi3_is_current() {
        let path = concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../modelDescription/fmi3/WindDisturbance.xml"
        );
        fmi2_description::check_committed3::<WindFmu>(path.as_ref())
            .unwrap_or_else(|e| panic!("{e}"));
    }

    #[test]
    fn a_gust_flies_on_the_fmu_clock_from_the_start_time() {
        let mut w = WindFmu::instantiate(None);
        w.set_real(VR_GUST_X_AMPLITUDE, 2.0).unwrap();
        w.set_real(VR_GUST_X_START, 0.5).unwrap();
        w.enter_initialization(10.0).unwrap();
        w.exit_initialization().unwrap();
        // Steps of 1 ms from t = 10 s: at t = 11 s the gust (0.5 s .. 1.5 s) is at its peak.
        for k in 0..1000 {
            w.do_step(10.0 + k as f64 * 1e-3, 1e-3).unwrap();
        }
        assert_eq!(w.get_real(VR_WIND_X).unwrap(), 2.0);
        assert_eq!(w.get_real(VR_WIND_Y).unwrap(), 0.0);
        w.validate_state(true).unwrap();
    }
}
