//! `MixingAdaptiveController`: the mixing adaptive controller of `mixing-adaptive` as an FMI 2.0
//! co-simulation FMU. The interface is `modelDescription/MixingAdaptiveController.xml`.
//!
//! Sample-and-hold on a fixed grid: samples happen at t0 + k·Ts (Ts = `sample_period`). A
//! communication step [t, t+h) executes every sample whose time falls inside it, on the inputs
//! held at t, and the outputs are those of the last sample. So a step that is a multiple of Ts
//! runs h/Ts samples; a step that is not still keeps the samples on the grid (a step shorter than
//! Ts may run none and hold the outputs); varying steps are fine.

mod interface {
    include!(concat!(env!("OUT_DIR"), "/interface.rs"));
}

use fmi2::binding::{finite, in_range, non_negative, positive};
use fmi2::{FmuModel, ModelError};
use fmu_common::variable_for_field;
use interface::*;
use mixing_adaptive::config::{CandidateDesign, ReferenceSource};
use mixing_adaptive::{Controller, ControllerConfig, Measurements, References};
use serde::{Deserialize, Serialize};

#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct ControllerFmu {
    /// Parameters, as the importer set them.
    config: ControllerConfig,
    measured: Measurements,
    given: References,
    /// The controller: built from the defaults at instantiation (so outputs can be read at once),
    /// rebuilt from the parameters at exitInitializationMode.
    controller: Controller,
    /// The reference in force at the last sample (outputs `*_ref_active`).
    active: References,
    start_time: f64,
    samples_done: u64,
}

fmi2::field_table!(fn param / fn param_mut for ControllerFmu: f64 { s =>
    VR_SAMPLE_PERIOD => s.config.sample_period,
    VR_JX => s.config.vehicle.jx,
    VR_JY => s.config.vehicle.jy,
    VR_JZ => s.config.vehicle.jz,
    VR_K => s.config.vehicle.k_thrust,
    VR_K_PSI => s.config.vehicle.k_yaw,
    VR_W => s.config.vehicle.w,
    VR_L => s.config.vehicle.l,
    VR_M => s.config.vehicle.m,
    VR_G => s.config.vehicle.g,
    VR_OMEGA_MIN_1 => s.config.subsets[0][0],
    VR_OMEGA_MAX_1 => s.config.subsets[0][1],
    VR_OMEGA_MIN_2 => s.config.subsets[1][0],
    VR_OMEGA_MAX_2 => s.config.subsets[1][1],
    VR_OMEGA_MIN_3 => s.config.subsets[2][0],
    VR_OMEGA_MAX_3 => s.config.subsets[2][1],
    VR_OMEGA_MIN_4 => s.config.subsets[3][0],
    VR_OMEGA_MAX_4 => s.config.subsets[3][1],
    VR_OMEGA_MIN_5 => s.config.subsets[4][0],
    VR_OMEGA_MAX_5 => s.config.subsets[4][1],
    VR_OMEGA_MIN_6 => s.config.subsets[5][0],
    VR_OMEGA_MAX_6 => s.config.subsets[5][1],
    VR_OMEGA_MIN_7 => s.config.subsets[6][0],
    VR_OMEGA_MAX_7 => s.config.subsets[6][1],
    VR_K_INT_1 => s.config.candidate_gains[0][0],
    VR_K_ERR_1 => s.config.candidate_gains[0][1],
    VR_K_RATE_1 => s.config.candidate_gains[0][2],
    VR_K_V_1 => s.config.candidate_gains[0][3],
    VR_K_INT_2 => s.config.candidate_gains[1][0],
    VR_K_ERR_2 => s.config.candidate_gains[1][1],
    VR_K_RATE_2 => s.config.candidate_gains[1][2],
    VR_K_V_2 => s.config.candidate_gains[1][3],
    VR_K_INT_3 => s.config.candidate_gains[2][0],
    VR_K_ERR_3 => s.config.candidate_gains[2][1],
    VR_K_RATE_3 => s.config.candidate_gains[2][2],
    VR_K_V_3 => s.config.candidate_gains[2][3],
    VR_K_INT_4 => s.config.candidate_gains[3][0],
    VR_K_ERR_4 => s.config.candidate_gains[3][1],
    VR_K_RATE_4 => s.config.candidate_gains[3][2],
    VR_K_V_4 => s.config.candidate_gains[3][3],
    VR_K_INT_5 => s.config.candidate_gains[4][0],
    VR_K_ERR_5 => s.config.candidate_gains[4][1],
    VR_K_RATE_5 => s.config.candidate_gains[4][2],
    VR_K_V_5 => s.config.candidate_gains[4][3],
    VR_K_INT_6 => s.config.candidate_gains[5][0],
    VR_K_ERR_6 => s.config.candidate_gains[5][1],
    VR_K_RATE_6 => s.config.candidate_gains[5][2],
    VR_K_V_6 => s.config.candidate_gains[5][3],
    VR_K_INT_7 => s.config.candidate_gains[6][0],
    VR_K_ERR_7 => s.config.candidate_gains[6][1],
    VR_K_RATE_7 => s.config.candidate_gains[6][2],
    VR_K_V_7 => s.config.candidate_gains[6][3],
    VR_CANDIDATE_Q_1 => s.config.candidate_q[0],
    VR_CANDIDATE_Q_2 => s.config.candidate_q[1],
    VR_CANDIDATE_Q_3 => s.config.candidate_q[2],
    VR_CANDIDATE_Q_4 => s.config.candidate_q[3],
    VR_CANDIDATE_R => s.config.candidate_r,
    VR_LAMBDA => s.config.estimator.lambda,
    VR_P0 => s.config.estimator.p0,
    VR_ALPHA_HAT0 => s.config.estimator.alpha_hat0,
    VR_FORGETTING => s.config.estimator.forgetting,
    VR_ALPHA_MIN => s.config.estimator.alpha_min,
    VR_ALPHA_MAX => s.config.estimator.alpha_max,
    VR_ALTITUDE_Q_1 => s.config.altitude.q[0],
    VR_ALTITUDE_Q_2 => s.config.altitude.q[1],
    VR_ALTITUDE_Q_3 => s.config.altitude.q[2],
    VR_ALTITUDE_Q_4 => s.config.altitude.q[3],
    VR_ALTITUDE_R => s.config.altitude.r,
    VR_YAW_Q_1 => s.config.yaw.q[0],
    VR_YAW_Q_2 => s.config.yaw.q[1],
    VR_YAW_Q_3 => s.config.yaw.q[2],
    VR_YAW_Q_4 => s.config.yaw.q[3],
    VR_YAW_R => s.config.yaw.r,
    VR_KP => s.config.outer.kp,
    VR_KD => s.config.outer.kd,
    VR_ANGLE_LIMIT => s.config.outer.angle_limit,
    VR_PWM_MIN => s.config.pwm_min,
    VR_PWM_MAX => s.config.pwm_max,
    VR_SQUARE_X0 => s.config.square.start[0],
    VR_SQUARE_Y0 => s.config.square.start[1],
    VR_SQUARE_SIDE => s.config.square.side,
    VR_SQUARE_ALTITUDE => s.config.square.altitude,
    VR_SQUARE_YAW => s.config.square.yaw,
    VR_LEG_START_1 => s.config.square.leg_starts[0],
    VR_LEG_START_2 => s.config.square.leg_starts[1],
    VR_LEG_START_3 => s.config.square.leg_starts[2],
    VR_LEG_START_4 => s.config.square.leg_starts[3],
    VR_LEG_DURATION => s.config.square.leg_duration,

});

fmi2::field_table!(fn input / fn input_mut for ControllerFmu: f64 { s =>
    VR_X => s.measured.x, VR_Y => s.measured.y, VR_Z => s.measured.z,
    VR_VX => s.measured.vx, VR_VY => s.measured.vy, VR_VZ => s.measured.vz,
    VR_THETA => s.measured.theta, VR_PHI => s.measured.phi, VR_PSI => s.measured.psi,
    VR_THETA_DOT => s.measured.theta_dot, VR_PHI_DOT => s.measured.phi_dot,
    VR_PSI_DOT => s.measured.psi_dot,
    VR_X_REF => s.given.x, VR_Y_REF => s.given.y, VR_Z_REF => s.given.z,
    VR_PSI_REF => s.given.psi, VR_VX_REF => s.given.vx, VR_VY_REF => s.given.vy,
    VR_AX_REF => s.given.ax, VR_AY_REF => s.given.ay,
});

impl ControllerFmu {
    /// The check a parameter must pass on its own, at the fmi2SetReal that sets it; checks that
    /// need several parameters (subsets covering Ω, loop stability) run at exitInitializationMode.
    fn check_param(vr: u32, v: f64) -> Result<f64, ModelError> {
        match vr {
            VR_SAMPLE_PERIOD | VR_JX | VR_JY | VR_JZ | VR_K | VR_K_PSI | VR_W | VR_L | VR_M
            | VR_G | VR_CANDIDATE_R | VR_LAMBDA | VR_P0 | VR_ALTITUDE_R | VR_YAW_R
            | VR_ANGLE_LIMIT | VR_LEG_DURATION => positive(VARIABLES, vr, v),
            VR_FORGETTING
            | VR_ALPHA_MIN
            | VR_KP
            | VR_KD
            | VR_CANDIDATE_Q_1..=VR_CANDIDATE_Q_4
            | VR_ALTITUDE_Q_1..=VR_ALTITUDE_Q_4
            | VR_YAW_Q_1..=VR_YAW_Q_4
            | VR_LEG_START_1..=VR_LEG_START_4 => non_negative(VARIABLES, vr, v),
            _ => finite(VARIABLES, vr, v),
        }
    }

    fn output(&self, vr: u32) -> Option<f64> {
        let o = self.controller.output();
        let beta = |first: u32, weights: &[f64]| weights[(vr - first) as usize];
        Some(match vr {
            VR_U1 => o.pwm[0],
            VR_U2 => o.pwm[1],
            VR_U3 => o.pwm[2],
            VR_U4 => o.pwm[3],
            VR_ALPHA_HAT_PITCH => o.alpha_hat_pitch,
            VR_ALPHA_HAT_ROLL => o.alpha_hat_roll,
            VR_THETA_REF => o.theta_ref,
            VR_PHI_REF => o.phi_ref,
            VR_U_THETA => o.u_theta,
            VR_U_PHI => o.u_phi,
            VR_U_Z => o.u_z,
            VR_U_PSI => o.u_psi,
            VR_X_REF_ACTIVE => self.active.x,
            VR_Y_REF_ACTIVE => self.active.y,
            VR_Z_REF_ACTIVE => self.active.z,
            VR_PSI_REF_ACTIVE => self.active.psi,
            VR_BETA_PITCH_1..=VR_BETA_PITCH_7 => beta(VR_BETA_PITCH_1, &o.beta_pitch),
            VR_BETA_ROLL_1..=VR_BETA_ROLL_7 => beta(VR_BETA_ROLL_1, &o.beta_roll),
            _ => return None,
        })
    }
}

impl FmuModel for ControllerFmu {
    fmi2::generated_interface!();

    fn instantiate(_resources: Option<&std::path::Path>) -> Self {
        let config = ControllerConfig::default();
        // The paper's defaults always validate (tests/config_errors.rs and the unit test below).
        let controller = Controller::new(&config).expect("default configuration is valid");
        let mut fmu = ControllerFmu {
            config,
            measured: Measurements::default(),
            given: References::default(),
            active: References::default(),
            controller,
            start_time: 0.0,
            samples_done: 0,
        };
        // Start values of the inputs, from the XML table (one source of truth).
        for v in VARIABLES {
            if let (fmi2::Causality::Input, fmi2::Start::Real(start)) = (v.causality, v.start) {
                if let Some(slot) = fmu.input_mut(v.vr) {
                    *slot = start;
                }
            }
        }
        fmu.active = fmu.controller.reference(&fmu.given);
        fmu
    }

    fn get_real(&self, vr: u32) -> Result<f64, ModelError> {
        self.input(vr)
            .copied()
            .or_else(|| self.output(vr))
            .or_else(|| self.param(vr).copied())
            .ok_or_else(|| ModelError::unknown_vr(vr))
    }

    fn set_real(&mut self, vr: u32, v: f64) -> Result<(), ModelError> {
        if let Some(slot) = self.input_mut(vr) {
            // A non-finite measurement or reference is refused and the last good value kept.
            *slot = finite(VARIABLES, vr, v)?;
            return Ok(());
        }
        let v = Self::check_param(vr, v)?;
        *self
            .param_mut(vr)
            .ok_or_else(|| ModelError::unknown_vr(vr))? = v;
        Ok(())
    }

    fn get_integer(&self, vr: u32) -> Result<i32, ModelError> {
        let c = &self.config;
        Ok(match vr {
            VR_CANDIDATE_DESIGN => (c.candidate_design == CandidateDesign::Lqr) as i32,
            VR_FIXED_CANDIDATE => c.fixed_candidate as i32,
            VR_TRAJECTORY => (c.reference == ReferenceSource::PaperSquare) as i32,
            _ => return Err(ModelError::unknown_vr(vr)),
        })
    }

    fn set_integer(&mut self, vr: u32, v: i32) -> Result<(), ModelError> {
        let c = &mut self.config;
        match vr {
            VR_CANDIDATE_DESIGN => {
                c.candidate_design = match in_range(VARIABLES, vr, v, 0, 1)? {
                    0 => CandidateDesign::Table,
                    _ => CandidateDesign::Lqr,
                }
            }
            VR_FIXED_CANDIDATE => {
                c.fixed_candidate = in_range(VARIABLES, vr, v, 1, c.subsets.len() as i32)? as usize
            }
            VR_TRAJECTORY => {
                c.reference = match in_range(VARIABLES, vr, v, 0, 1)? {
                    0 => ReferenceSource::Inputs,
                    _ => ReferenceSource::PaperSquare,
                }
            }
            _ => return Err(ModelError::unknown_vr(vr)),
        }
        Ok(())
    }

    fn get_boolean(&self, vr: u32) -> Result<bool, ModelError> {
        match vr {
            VR_ADAPTIVE => Ok(self.config.adaptive),
            VR_SATURATED => Ok(self.controller.output().saturated),
            _ => Err(ModelError::unknown_vr(vr)),
        }
    }

    fn set_boolean(&mut self, vr: u32, v: bool) -> Result<(), ModelError> {
        match vr {
            VR_ADAPTIVE => self.config.adaptive = v,
            _ => return Err(ModelError::unknown_vr(vr)),
        }
        Ok(())
    }

    fn enter_initialization(&mut self, start_time: f64) -> Result<(), ModelError> {
        self.start_time = start_time;
        Ok(())
    }

    fn exit_initialization(&mut self) -> Result<(), ModelError> {
        let mut controller = Controller::new(&self.config).map_err(|e| {
            ModelError::new(format!("{}: {}", variable_for_field(&e.field), e.message))
        })?;
        controller.set_time(self.start_time);
        self.controller = controller;
        self.samples_done = 0;
        self.active = self.controller.reference(&self.given);
        Ok(())
    }

    fn do_step(&mut self, t: f64, h: f64) -> Result<(), ModelError> {
        let ts = self.config.sample_period;
        let end = t + h;
        // A sample that falls on `end` (within round-off) belongs to the next step.
        let tolerance = 1e-9 * ts;
        loop {
            let next = self.start_time + self.samples_done as f64 * ts;
            if next >= end - tolerance {
                break;
            }
            self.controller.step(&self.measured, &self.given);
            self.active = *self.controller.reference_used();
            self.samples_done += 1;
        }
        Ok(())
    }
}

fmi2::export_fmu!(ControllerFmu);

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_build_and_inputs_start_at_the_hover_corner() {
        let c = ControllerFmu::instantiate(None);
        assert_eq!(c.get_real(VR_X).unwrap(), -0.5);
        assert_eq!(c.get_real(VR_Z_REF).unwrap(), 0.45);
        assert_eq!(c.get_real(VR_AX_REF).unwrap(), 0.0);
        assert!((c.get_real(VR_U1).unwrap() - 1.4 * 9.81 / 480.0).abs() < 1e-15);
    }

    #[test]
    fn parameters_read_back_what_the_core_uses() {
        let c = ControllerFmu::instantiate(None);
        assert_eq!(c.get_real(VR_K_V_1).unwrap(), 0.7547);
        assert_eq!(c.get_real(VR_K_INT_7).unwrap(), 0.0183);
        assert_eq!(c.get_real(VR_OMEGA_MAX_7).unwrap(), 50.0);
        assert_eq!(c.get_real(VR_ALTITUDE_R).unwrap(), 12000.0);
        assert_eq!(c.get_real(VR_LEG_START_4).unwrap(), 71.0);
    }

    #[test]
    fn subset_gap_is_reported_at_initialisation_naming_the_variable() {
        let mut c = ControllerFmu::instantiate(None);
        c.set_real(VR_OMEGA_MIN_4, 24.5).unwrap();
        let e = c.exit_initialization().unwrap_err();
        assert!(e.0.starts_with("Omega_min[4]/Omega_max[4]"), "{e}");
        let mut c = ControllerFmu::instantiate(None);
        c.set_real(VR_OMEGA_MAX_7, 45.0).unwrap();
        let e = c.exit_initialization().unwrap_err();
        assert!(e.0.contains("does not cover"), "{e}");
    }

    #[test]
    fn samples_stay_on_the_grid_whatever_the_step() {
        let mut c = ControllerFmu::instantiate(None);
        c.exit_initialization().unwrap();
        c.do_step(0.0, 1e-3).unwrap();
        assert_eq!(c.samples_done, 2);
        c.do_step(1e-3, 2e-4).unwrap(); // sample at 1.0 ms
        c.do_step(1.2e-3, 2e-4).unwrap(); // none (next at 1.5 ms)
        assert_eq!(c.samples_done, 3);
        c.do_step(1.4e-3, 7e-4).unwrap(); // 1.5 and 2.0 ms
        assert_eq!(c.samples_done, 5);
    }
}

#[cfg(test)]
mod interface_tests {
    use super::interface::*;

    /// The binding matches some value references as ranges (`VR_BETA_PITCH_1..=VR_BETA_PITCH_7`);
    /// this holds only while the XML numbers each group contiguously, in order.
    #[test]
    fn value_reference_ranges_used_by_the_binding_are_contiguous() {
        let name = |vr: u32| VARIABLES.iter().find(|v| v.vr == vr).map(|v| v.name);
        let groups: [(&str, u32, u32); 7] = [
            ("beta_pitch", VR_BETA_PITCH_1, VR_BETA_PITCH_7),
            ("beta_roll", VR_BETA_ROLL_1, VR_BETA_ROLL_7),
            ("candidate_q", VR_CANDIDATE_Q_1, VR_CANDIDATE_Q_4),
            ("altitude_q", VR_ALTITUDE_Q_1, VR_ALTITUDE_Q_4),
            ("yaw_q", VR_YAW_Q_1, VR_YAW_Q_4),
            ("leg_start", VR_LEG_START_1, VR_LEG_START_4),
            ("beta_pitch", VR_BETA_PITCH_1, VR_BETA_PITCH_1 + 6),
        ];
        for (base, first, last) in groups {
            for (i, vr) in (first..=last).enumerate() {
                let expected = format!("{base}[{}]", i + 1);
                assert_eq!(name(vr), Some(expected.as_str()), "VR {vr}");
            }
        }
    }
}
