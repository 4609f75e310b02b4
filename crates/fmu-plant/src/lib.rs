//! `QuadrotorPlant`: the nonlinear Qball-X4 model of `mixing-adaptive` as an FMI 2.0
//! co-simulation FMU. Each communication step is integrated with RK4 sub-steps no longer than
//! `max_substep`, inputs u1..u4 held. The interface is `modelDescription/QuadrotorPlant.xml`.

mod interface {
    include!(concat!(env!("OUT_DIR"), "/interface.rs"));
}

use fmi2::{FmuModel, ModelError};
use fmu_common::legacy_config_error as config_error;
use interface::*;
use mixing_adaptive::limits::{self, Range};
use mixing_adaptive::{Plant, PlantConfig};
use serde::{Deserialize, Serialize};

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

fmi2::field_table!(fn param / fn param_mut for PlantFmu: f64 { s =>
    VR_JX => s.config.vehicle.jx, VR_JY => s.config.vehicle.jy, VR_JZ => s.config.vehicle.jz,
    VR_K => s.config.vehicle.k_thrust, VR_K_PSI => s.config.vehicle.k_yaw,
    VR_W => s.config.vehicle.w, VR_L => s.config.vehicle.l, VR_M => s.config.vehicle.m,
    VR_G => s.config.vehicle.g,
    VR_D_THETA => s.config.options.drag[0], VR_D_PHI => s.config.options.drag[1],
    VR_D_PSI => s.config.options.drag[2], VR_D_X => s.config.options.drag[3],
    VR_D_Y => s.config.options.drag[4], VR_D_Z => s.config.options.drag[5],
    VR_X0 => s.config.initial.position[0], VR_Y0 => s.config.initial.position[1],
    VR_Z0 => s.config.initial.position[2],
    VR_VX0 => s.config.initial.velocity[0], VR_VY0 => s.config.initial.velocity[1],
    VR_VZ0 => s.config.initial.velocity[2],
    VR_THETA0 => s.config.initial.attitude[0], VR_PHI0 => s.config.initial.attitude[1],
    VR_PSI0 => s.config.initial.attitude[2],
    VR_THETA_DOT0 => s.config.initial.rates[0], VR_PHI_DOT0 => s.config.initial.rates[1],
    VR_PSI_DOT0 => s.config.initial.rates[2],
    VR_T1_0 => s.initial_thrust[0], VR_T2_0 => s.initial_thrust[1],
    VR_T3_0 => s.initial_thrust[2], VR_T4_0 => s.initial_thrust[3],
    VR_MAX_SUBSTEP => s.config.max_substep,
    VR_NOISE_POSITION_STD => s.config.noise.position_std,
    VR_NOISE_VELOCITY_STD => s.config.noise.velocity_std,
    VR_NOISE_ANGLE_STD => s.config.noise.angle_std,
    VR_NOISE_RATE_STD => s.config.noise.rate_std,
});

impl PlantFmu {
    /// The range of a Real input or parameter (the XML declares the same as min/max).
    fn range(vr: u32) -> Option<Range> {
        use limits::*;
        Some(match vr {
            VR_U1 | VR_U2 | VR_U3 | VR_U4 => PWM,
            VR_WIND_X | VR_WIND_Y | VR_WIND_Z => VELOCITY,
            VR_JX | VR_JY | VR_JZ => INERTIA,
            VR_K => THRUST_GAIN,
            VR_K_PSI => YAW_GAIN,
            VR_W => BANDWIDTH,
            VR_L => ARM_LENGTH,
            VR_M => MASS,
            VR_G => GRAVITY,
            VR_D_THETA | VR_D_PHI | VR_D_PSI | VR_D_X | VR_D_Y | VR_D_Z => DRAG,
            VR_X0 | VR_Y0 | VR_Z0 => POSITION,
            VR_VX0 | VR_VY0 | VR_VZ0 => VELOCITY,
            VR_THETA0 | VR_PHI0 | VR_PSI0 => ANGLE,
            VR_THETA_DOT0 | VR_PHI_DOT0 | VR_PSI_DOT0 => RATE,
            VR_T1_0 | VR_T2_0 | VR_T3_0 | VR_T4_0 => THRUST,
            VR_MAX_SUBSTEP => MAX_SUBSTEP,
            VR_NOISE_POSITION_STD => NOISE_POSITION_STD,
            VR_NOISE_VELOCITY_STD => NOISE_VELOCITY_STD,
            VR_NOISE_ANGLE_STD => NOISE_ANGLE_STD,
            VR_NOISE_RATE_STD => NOISE_RATE_STD,
            _ => return None,
        })
    }

    /// The check a Real input or parameter must pass on its own, at the fmi2SetReal that sets
    /// it (`check_real` and `set_real` share it, so a passing check means the set succeeds).
    fn checked_real(vr: u32, v: f64) -> Result<f64, ModelError> {
        let range = Self::range(vr).ok_or_else(|| ModelError::unknown_vr(vr))?;
        fmu_common::in_range(VARIABLES, vr, v, range)
    }

    fn output(&self, vr: u32) -> Option<f64> {
        let plant = self.plant.as_ref()?;
        let m = plant.measurements();
        let t = plant.thrusts();
        Some(match vr {
            VR_X => m.x,
            VR_Y => m.y,
            VR_Z => m.z,
            VR_VX => m.vx,
            VR_VY => m.vy,
            VR_VZ => m.vz,
            VR_THETA => m.theta,
            VR_PHI => m.phi,
            VR_PSI => m.psi,
            VR_THETA_DOT => m.theta_dot,
            VR_PHI_DOT => m.phi_dot,
            VR_PSI_DOT => m.psi_dot,
            VR_T1 => t[0],
            VR_T2 => t[1],
            VR_T3 => t[2],
            VR_T4 => t[3],
            _ => return None,
        })
    }

    /// The plant as the parameters describe it (before initialisation: a preview, so outputs
    /// read before exitInitializationMode already show the initial state).
    fn build(&self) -> Result<Plant, ModelError> {
        let mut cfg = self.config.clone();
        cfg.noise.seed = self.noise_seed as u32 as u64;
        cfg.initial.thrust = (!self.start_in_hover).then_some(self.initial_thrust);
        Plant::new(&cfg).map_err(|e| config_error(&e))
    }
}

/// Index of input u1..u4.
fn input_index(vr: u32) -> Option<usize> {
    match vr {
        VR_U1 => Some(0),
        VR_U2 => Some(1),
        VR_U3 => Some(2),
        VR_U4 => Some(3),
        _ => None,
    }
}

/// Index of input wind_x, wind_y, wind_z.
fn wind_index(vr: u32) -> Option<usize> {
    match vr {
        VR_WIND_X => Some(0),
        VR_WIND_Y => Some(1),
        VR_WIND_Z => Some(2),
        _ => None,
    }
}

impl FmuModel for PlantFmu {
    fmi2::generated_interface!();

    fn instantiate(_resources: Option<&std::path::Path>) -> Self {
        let config = PlantConfig::default();
        let hover_pwm = config.vehicle.hover_pwm();
        let hover_thrust = config.vehicle.m * config.vehicle.g / 4.0;
        let mut fmu = PlantFmu {
            config,
            u: [hover_pwm; 4],
            wind: [0.0; 3],
            noise_seed: 0,
            start_in_hover: true,
            initial_thrust: [hover_thrust; 4],
            plant: None,
        };
        fmu.plant = fmu.build().ok();
        fmu
    }

    fn get_real(&self, vr: u32) -> Result<f64, ModelError> {
        input_index(vr)
            .map(|i| self.u[i])
            .or_else(|| wind_index(vr).map(|i| self.wind[i]))
            .or_else(|| self.output(vr))
            .or_else(|| self.param(vr).copied())
            .ok_or_else(|| ModelError::unknown_vr(vr))
    }

    fn check_real(&self, vr: u32, v: f64) -> Result<(), ModelError> {
        Self::checked_real(vr, v).map(|_| ())
    }

    fn set_real(&mut self, vr: u32, v: f64) -> Result<(), ModelError> {
        // A refused value changes nothing: the last good value is kept.
        let v = Self::checked_real(vr, v)?;
        if let Some(i) = input_index(vr) {
            self.u[i] = v;
            return Ok(());
        }
        if let Some(i) = wind_index(vr) {
            self.wind[i] = v;
            return Ok(());
        }
        *self
            .param_mut(vr)
            .ok_or_else(|| ModelError::unknown_vr(vr))? = v;
        // Keep the pre-initialisation preview of the outputs current.
        self.plant = self.build().ok();
        Ok(())
    }

    fn get_integer(&self, vr: u32) -> Result<i32, ModelError> {
        match vr {
            VR_NOISE_SEED => Ok(self.noise_seed),
            _ => Err(ModelError::unknown_vr(vr)),
        }
    }

    fn set_integer(&mut self, vr: u32, v: i32) -> Result<(), ModelError> {
        match vr {
            VR_NOISE_SEED => self.noise_seed = v,
            _ => return Err(ModelError::unknown_vr(vr)),
        }
        self.plant = self.build().ok();
        Ok(())
    }

    fn get_boolean(&self, vr: u32) -> Result<bool, ModelError> {
        match vr {
            VR_INERTIAL_COUPLING => Ok(self.config.options.inertial_coupling),
            VR_START_IN_HOVER => Ok(self.start_in_hover),
            _ => Err(ModelError::unknown_vr(vr)),
        }
    }

    fn set_boolean(&mut self, vr: u32, v: bool) -> Result<(), ModelError> {
        match vr {
            VR_INERTIAL_COUPLING => self.config.options.inertial_coupling = v,
            VR_START_IN_HOVER => self.start_in_hover = v,
            _ => return Err(ModelError::unknown_vr(vr)),
        }
        self.plant = self.build().ok();
        Ok(())
    }

    fn check_integer(&self, vr: u32, _v: i32) -> Result<(), ModelError> {
        match vr {
            VR_NOISE_SEED => Ok(()),
            _ => Err(ModelError::unknown_vr(vr)),
        }
    }

    fn check_boolean(&self, vr: u32, _v: bool) -> Result<(), ModelError> {
        match vr {
            VR_INERTIAL_COUPLING | VR_START_IN_HOVER => Ok(()),
            _ => Err(ModelError::unknown_vr(vr)),
        }
    }

    /// One validation: every stored value passes its fmi2SetReal check, and the plant (the
    /// preview before initialisation) meets the invariants of a fresh one
    /// (`Plant::validate`) and is the one these parameters build; after initialisation it must
    /// exist.
    fn validate_state(&self, initialized: bool) -> Result<(), ModelError> {
        for v in VARIABLES {
            let value = input_index(v.vr)
                .map(|i| self.u[i])
                .or_else(|| wind_index(v.vr).map(|i| self.wind[i]))
                .or_else(|| self.param(v.vr).copied());
            if let Some(value) = value {
                Self::checked_real(v.vr, value)?;
            }
        }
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

fmi2::export_fmu!(PlantFmu);

#[cfg(test)]
mod tests {
    use super::*;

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
    fn outputs_before_initialisation_show_the_initial_state() {
        let mut p = PlantFmu::instantiate(None);
        assert_eq!(p.get_real(VR_X).unwrap(), -0.5);
        p.set_real(VR_Z0, 1.0).unwrap();
        assert_eq!(p.get_real(VR_Z).unwrap(), 1.0);
        assert!((p.get_real(VR_T1).unwrap() - 1.4 * 9.81 / 4.0).abs() < 1e-12);
    }
}
