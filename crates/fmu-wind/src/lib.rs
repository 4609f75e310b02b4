//! `WindDisturbance`: the wind model of `mixing-adaptive` (steady wind, Dryden turbulence,
//! 1−cos gusts) as an FMI 2.0 co-simulation FMU. Outputs wind_x, wind_y, wind_z, named as the
//! plant's inputs, so a system wires them name to name; input z is the vehicle's altitude. The
//! interface is `modelDescription/WindDisturbance.xml`.

mod interface {
    include!(concat!(env!("OUT_DIR"), "/interface.rs"));
}

use fmi2::binding::in_range;
use fmi2::{FmuModel, ModelError};
use interface::*;
use mixing_adaptive::limits::{self, Range};
use mixing_adaptive::wind::{Wind, WindConfig};
use mixing_adaptive::ConfigError;
use serde::{Deserialize, Serialize};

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

fmi2::field_table!(fn param / fn param_mut for WindFmu: f64 { s =>
    VR_STEADY_X => s.config.steady[0], VR_STEADY_Y => s.config.steady[1],
    VR_STEADY_Z => s.config.steady[2],
    VR_W20 => s.config.w20, VR_HEADING => s.config.heading,
    VR_SAMPLE_PERIOD => s.config.sample_period,
    VR_GUST_X_AMPLITUDE => s.config.gusts[0].amplitude,
    VR_GUST_X_DURATION => s.config.gusts[0].duration,
    VR_GUST_X_START => s.config.gusts[0].start,
    VR_GUST_Y_AMPLITUDE => s.config.gusts[1].amplitude,
    VR_GUST_Y_DURATION => s.config.gusts[1].duration,
    VR_GUST_Y_START => s.config.gusts[1].start,
    VR_GUST_Z_AMPLITUDE => s.config.gusts[2].amplitude,
    VR_GUST_Z_DURATION => s.config.gusts[2].duration,
    VR_GUST_Z_START => s.config.gusts[2].start,
});

/// The FMU variable a core field path (as named in a `ConfigError`) corresponds to.
fn variable_for_field(field: &str) -> String {
    const AXES: [&str; 3] = ["x", "y", "z"];
    let axis = |i: u8| {
        let index = i.checked_sub(b'0').map_or(usize::MAX, usize::from);
        AXES.get(index).copied().unwrap_or("?")
    };
    let b = field.as_bytes();
    match field {
        f if f.starts_with("steady[") && b.len() > 7 => format!("steady_{}", axis(b[7])),
        f if f.starts_with("gusts[") && b.len() > 9 => {
            format!("gust_{}_{}", axis(b[6]), field.get(9..).unwrap_or(""))
        }
        other => other.to_string(),
    }
}

fn config_error(e: &ConfigError) -> ModelError {
    ModelError::new(format!("{}: {}", variable_for_field(&e.field), e.message))
}

impl WindFmu {
    /// The range of a Real input or parameter (the XML declares the same as min/max).
    fn range(vr: u32) -> Option<Range> {
        use limits::*;
        Some(match vr {
            VR_Z => POSITION,
            VR_STEADY_X | VR_STEADY_Y | VR_STEADY_Z => WIND_SPEED,
            VR_GUST_X_AMPLITUDE | VR_GUST_Y_AMPLITUDE | VR_GUST_Z_AMPLITUDE => WIND_SPEED,
            VR_GUST_X_DURATION | VR_GUST_Y_DURATION | VR_GUST_Z_DURATION => GUST_DURATION,
            VR_GUST_X_START | VR_GUST_Y_START | VR_GUST_Z_START => TRAJECTORY_TIME,
            VR_W20 => W20,
            VR_HEADING => ANGLE,
            VR_SAMPLE_PERIOD => SAMPLE_PERIOD,
            _ => return None,
        })
    }

    fn checked_real(vr: u32, v: f64) -> Result<f64, ModelError> {
        let range = Self::range(vr).ok_or_else(|| ModelError::unknown_vr(vr))?;
        fmu_common::in_range(VARIABLES, vr, v, range)
    }

    fn checked_integer(vr: u32, v: i32) -> Result<i32, ModelError> {
        match vr {
            VR_TURBULENCE_LEVEL => in_range(VARIABLES, vr, v, 0, 3),
            VR_SEED => Ok(v),
            _ => Err(ModelError::unknown_vr(vr)),
        }
    }

    fn build(&self) -> Result<Wind, ModelError> {
        let mut cfg = self.config.clone();
        cfg.seed = self.seed as u32 as u64;
        Wind::new(&cfg, self.z).map_err(|e| config_error(&e))
    }

    fn output(&self, vr: u32) -> Option<f64> {
        let w = self.wind.as_ref()?.velocity();
        Some(match vr {
            VR_WIND_X => w[0],
            VR_WIND_Y => w[1],
            VR_WIND_Z => w[2],
            _ => return None,
        })
    }

    /// Keeps the pre-initialisation preview of the outputs current.
    fn preview(&mut self) {
        self.wind = self.build().ok();
    }
}

impl FmuModel for WindFmu {
    fmi2::generated_interface!();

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

    fn get_real(&self, vr: u32) -> Result<f64, ModelError> {
        match vr {
            VR_Z => Some(self.z),
            _ => self.output(vr).or_else(|| self.param(vr).copied()),
        }
        .ok_or_else(|| ModelError::unknown_vr(vr))
    }

    fn check_real(&self, vr: u32, v: f64) -> Result<(), ModelError> {
        Self::checked_real(vr, v).map(|_| ())
    }

    fn set_real(&mut self, vr: u32, v: f64) -> Result<(), ModelError> {
        // A refused value changes nothing: the last good value is kept.
        let v = Self::checked_real(vr, v)?;
        if vr == VR_Z {
            // The altitude is held for the samples of the next step; it changes no sample taken.
            self.z = v;
            return Ok(());
        }
        *self
            .param_mut(vr)
            .ok_or_else(|| ModelError::unknown_vr(vr))? = v;
        self.preview();
        Ok(())
    }

    fn get_integer(&self, vr: u32) -> Result<i32, ModelError> {
        match vr {
            VR_TURBULENCE_LEVEL => Ok(self.config.turbulence_level),
            VR_SEED => Ok(self.seed),
            _ => Err(ModelError::unknown_vr(vr)),
        }
    }

    fn check_integer(&self, vr: u32, v: i32) -> Result<(), ModelError> {
        Self::checked_integer(vr, v).map(|_| ())
    }

    fn set_integer(&mut self, vr: u32, v: i32) -> Result<(), ModelError> {
        let v = Self::checked_integer(vr, v)?;
        match vr {
            VR_TURBULENCE_LEVEL => self.config.turbulence_level = v,
            _ => self.seed = v,
        }
        self.preview();
        Ok(())
    }

    /// One validation: every stored value passes its fmi2Set* check, and the generator meets
    /// the invariants of a fresh one (`Wind::validate`) built from these parameters.
    fn validate_state(&self, initialized: bool) -> Result<(), ModelError> {
        for v in VARIABLES {
            let value = match v.vr {
                VR_Z => Some(self.z),
                vr => self.param(vr).copied(),
            };
            if let Some(value) = value {
                Self::checked_real(v.vr, value)?;
            }
        }
        Self::checked_integer(VR_TURBULENCE_LEVEL, self.config.turbulence_level)?;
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

fmi2::export_fmu!(WindFmu);

#[cfg(test)]
mod tests {
    use super::*;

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
        assert_eq!(variable_for_field("steady[2]"), "steady_z");
        assert_eq!(variable_for_field("gusts[1].start"), "gust_y_start");
        assert_eq!(variable_for_field("w20"), "w20");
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
