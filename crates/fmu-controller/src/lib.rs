//! `MixingAdaptiveController`: the mixing adaptive controller of `mixing-adaptive` as an FMI 2.0
//! co-simulation FMU. The interface is `modelDescription/MixingAdaptiveController.xml`.
//!
//! Sample-and-hold on a fixed grid: samples happen at t0 + k·Ts (Ts = `sample_period`). A
//! communication step [t, t+h) executes every sample whose time falls inside it, on the inputs
//! held at t, and the outputs are those of the last sample. So a step that is a multiple of Ts
//! runs h/Ts samples; a step that is not still keeps the samples on the grid (a step shorter than
//! Ts may run none and hold the outputs); varying steps are fine. One step runs at most
//! [`MAX_SAMPLES_PER_STEP`] samples, so it ends in bounded time.
//!
//! Every Real input and parameter is checked against its range (`mixing_adaptive::limits`,
//! declared as min/max in the XML) at fmi2SetReal; the whole configuration is checked by the
//! core at exitInitializationMode, and again, with every dynamic state, when a saved state is
//! restored ([`FmuModel::validate_state`]). In Initialization Mode the outputs are those of a
//! preview controller built from the parameters set so far.

mod interface {
    include!(concat!(env!("OUT_DIR"), "/interface.rs"));
}

use fmi2::binding::in_range;
use fmi2::{FmuModel, ModelError};
use fmu_common::legacy_config_error as config_error;
use interface::*;
use mixing_adaptive::config::{CandidateDesign, ReferenceSource};
use mixing_adaptive::limits::{self, Range};
use mixing_adaptive::{Conditioning, Controller, ControllerConfig, Measurements, References};
use serde::{Deserialize, Serialize};

/// Most controller samples one fmi2DoStep may run (the plant bounds its RK4 sub-steps alike):
/// about 0.2 s of work.
pub const MAX_SAMPLES_PER_STEP: f64 = 1e6;

/// The interface has seven candidates (Omega_*[1..7], k_*[1..7], beta_*[1..7]).
const CANDIDATES: usize = 7;

#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct ControllerFmu {
    /// Parameters, as the importer set them.
    config: ControllerConfig,
    measured: Measurements,
    given: References,
    /// The controller: built from the defaults at instantiation (so outputs can be read at once),
    /// rebuilt as a preview whenever a parameter is set in Initialization Mode (outputs then
    /// reflect the parameters so far; an invalid combination keeps the last valid preview), and
    /// built for good at exitInitializationMode.
    controller: Controller,
    /// The reference in force at the last sample (outputs `*_ref_active`).
    active: References,
    start_time: f64,
    samples_done: u64,
    /// exitInitializationMode succeeded: the controller is built from `config`.
    initialized: bool,
    /// The kinds of conditioning already reported as a warning (each is reported once, so a
    /// bound that holds for a long time does not flood the importer's log).
    warned: Conditioning,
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
    /// The range of a Real input or parameter (the XML declares the same as min/max).
    fn range(vr: u32) -> Option<Range> {
        use limits::*;
        Some(match vr {
            VR_X | VR_Y | VR_Z | VR_X_REF | VR_Y_REF | VR_Z_REF => POSITION,
            VR_VX | VR_VY | VR_VZ | VR_VX_REF | VR_VY_REF => VELOCITY,
            VR_THETA | VR_PHI | VR_PSI | VR_PSI_REF => ANGLE,
            VR_THETA_DOT | VR_PHI_DOT | VR_PSI_DOT => RATE,
            VR_AX_REF | VR_AY_REF => ACCELERATION,
            VR_SAMPLE_PERIOD => SAMPLE_PERIOD,
            VR_JX | VR_JY | VR_JZ => INERTIA,
            VR_K => THRUST_GAIN,
            VR_K_PSI => YAW_GAIN,
            VR_W => BANDWIDTH,
            VR_L => ARM_LENGTH,
            VR_M => MASS,
            VR_G => GRAVITY,
            VR_OMEGA_MIN_1..=VR_OMEGA_MAX_7 => ALPHA,
            VR_K_INT_1..=VR_K_V_7 => GAIN,
            VR_CANDIDATE_Q_1..=VR_CANDIDATE_Q_4
            | VR_ALTITUDE_Q_1..=VR_ALTITUDE_Q_4
            | VR_YAW_Q_1..=VR_YAW_Q_4 => LQR_Q,
            VR_CANDIDATE_R | VR_ALTITUDE_R | VR_YAW_R => LQR_R,
            VR_LAMBDA => LAMBDA,
            VR_P0 => COVARIANCE,
            VR_ALPHA_HAT0 | VR_ALPHA_MIN | VR_ALPHA_MAX => ALPHA,
            VR_FORGETTING => FORGETTING,
            VR_KP | VR_KD => OUTER_GAIN,
            VR_ANGLE_LIMIT => ANGLE_LIMIT,
            VR_PWM_MIN | VR_PWM_MAX => PWM,
            VR_SQUARE_X0 | VR_SQUARE_Y0 | VR_SQUARE_SIDE | VR_SQUARE_ALTITUDE => POSITION,
            VR_SQUARE_YAW => ANGLE,
            VR_LEG_START_1..=VR_LEG_START_4 => TRAJECTORY_TIME,
            VR_LEG_DURATION => LEG_DURATION,
            _ => return None,
        })
    }

    /// The check a Real input or parameter must pass on its own, at the fmi2SetReal that sets
    /// it (`check_real` and `set_real` share it, so a passing check means the set succeeds);
    /// checks that need several parameters (subsets covering Ω, loop stability) run at
    /// exitInitializationMode.
    fn checked_real(vr: u32, v: f64) -> Result<f64, ModelError> {
        let range = Self::range(vr).ok_or_else(|| ModelError::unknown_vr(vr))?;
        fmu_common::in_range(VARIABLES, vr, v, range)
    }

    /// As [`ControllerFmu::checked_real`], for the Integer parameters.
    fn checked_integer(vr: u32, v: i32) -> Result<i32, ModelError> {
        match vr {
            VR_CANDIDATE_DESIGN | VR_TRAJECTORY => in_range(VARIABLES, vr, v, 0, 1),
            VR_FIXED_CANDIDATE => in_range(VARIABLES, vr, v, 1, CANDIDATES as i32),
            _ => Err(ModelError::unknown_vr(vr)),
        }
    }

    /// Names the first parameter whose value differs from the configuration the controller
    /// was built from (the error path of `validate_state`).
    fn differing_parameter(&self) -> ModelError {
        let built = ControllerFmu {
            config: self.controller.config().clone(),
            ..self.clone()
        };
        if built.validate_values().is_err() {
            return ModelError::new(
                "the controller was built from a configuration of another shape (Omega_min/Omega_max, k_*)",
            );
        }
        let differs = |v: &fmi2::VariableInfo| match v.ty {
            fmi2::VarType::Real => {
                let bits = |m: &Self| m.get_real(v.vr).ok().map(f64::to_bits);
                bits(self) != bits(&built)
            }
            fmi2::VarType::Integer => self.get_integer(v.vr).ok() != built.get_integer(v.vr).ok(),
            fmi2::VarType::Boolean => self.get_boolean(v.vr).ok() != built.get_boolean(v.vr).ok(),
            _ => false,
        };
        let name = VARIABLES
            .iter()
            .filter(|v| v.causality == fmi2::Causality::Parameter)
            .find(|v| differs(v))
            .map_or("a parameter", |v| v.name);
        ModelError::new(format!(
            "{name}: differs from the value the controller was built from"
        ))
    }

    /// In Initialization Mode: rebuild the preview from the parameters set so far.
    fn refresh_preview(&mut self) {
        if self.initialized {
            return;
        }
        if let Ok(mut preview) = Controller::new(&self.config) {
            preview.set_time(self.start_time);
            self.controller = preview;
        }
    }

    /// The parameter and input checks of fmi2SetReal/SetInteger, on every stored value, and the
    /// shape the value-reference table relies on (seven subsets and gains).
    fn validate_values(&self) -> Result<(), ModelError> {
        let c = &self.config;
        if c.subsets.len() != CANDIDATES || c.candidate_gains.len() != CANDIDATES {
            return Err(ModelError::new(format!(
                "Omega_min/Omega_max and k_*: {} subsets and {} candidate gains, the interface has {CANDIDATES}",
                c.subsets.len(),
                c.candidate_gains.len()
            )));
        }
        for v in VARIABLES {
            if let Some(value) = self.input(v.vr).or_else(|| self.param(v.vr)) {
                Self::checked_real(v.vr, *value)?;
            }
        }
        Self::checked_integer(
            VR_FIXED_CANDIDATE,
            c.fixed_candidate.min(i32::MAX as usize) as i32,
        )?;
        if !self.start_time.is_finite() {
            return Err(ModelError::new(format!(
                "startTime = {:?}: must be finite",
                self.start_time
            )));
        }
        Ok(())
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
            VR_X_REF_ACTIVE => self.active().x,
            VR_Y_REF_ACTIVE => self.active().y,
            VR_Z_REF_ACTIVE => self.active().z,
            VR_PSI_REF_ACTIVE => self.active().psi,
            VR_BETA_PITCH_1..=VR_BETA_PITCH_7 => beta(VR_BETA_PITCH_1, &o.beta_pitch),
            VR_BETA_ROLL_1..=VR_BETA_ROLL_7 => beta(VR_BETA_ROLL_1, &o.beta_roll),
            _ => return None,
        })
    }

    /// The reference in force: at the last sample, or (before initialisation) the one the
    /// preview would use with the inputs and parameters set so far.
    fn active(&self) -> References {
        if self.initialized {
            self.active
        } else {
            self.controller.reference(&self.given)
        }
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
            initialized: false,
            warned: Conditioning::default(),
        };
        // The inputs start at the first corner of the square, hovering.
        let sq = &fmu.config.square;
        let (x, y, z) = (sq.start[0], sq.start[1], sq.altitude);
        (fmu.measured.x, fmu.measured.y, fmu.measured.z) = (x, y, z);
        (fmu.given.x, fmu.given.y, fmu.given.z) = (x, y, z);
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

    fn check_real(&self, vr: u32, v: f64) -> Result<(), ModelError> {
        Self::checked_real(vr, v).map(|_| ())
    }

    fn set_real(&mut self, vr: u32, v: f64) -> Result<(), ModelError> {
        // A refused value changes nothing: the last good value is kept.
        let v = Self::checked_real(vr, v)?;
        if let Some(slot) = self.input_mut(vr) {
            *slot = v;
            return Ok(());
        }
        *self
            .param_mut(vr)
            .ok_or_else(|| ModelError::unknown_vr(vr))? = v;
        self.refresh_preview();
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

    fn check_integer(&self, vr: u32, v: i32) -> Result<(), ModelError> {
        Self::checked_integer(vr, v).map(|_| ())
    }

    fn set_integer(&mut self, vr: u32, v: i32) -> Result<(), ModelError> {
        let v = Self::checked_integer(vr, v)?;
        let c = &mut self.config;
        match vr {
            VR_CANDIDATE_DESIGN => {
                c.candidate_design = match v {
                    0 => CandidateDesign::Table,
                    _ => CandidateDesign::Lqr,
                }
            }
            VR_FIXED_CANDIDATE => c.fixed_candidate = v as usize,
            _ => {
                c.reference = match v {
                    0 => ReferenceSource::Inputs,
                    _ => ReferenceSource::PaperSquare,
                }
            }
        }
        self.refresh_preview();
        Ok(())
    }

    fn get_boolean(&self, vr: u32) -> Result<bool, ModelError> {
        match vr {
            VR_ADAPTIVE => Ok(self.config.adaptive),
            VR_SATURATED => Ok(self.controller.output().saturated),
            _ => Err(ModelError::unknown_vr(vr)),
        }
    }

    fn check_boolean(&self, vr: u32, _v: bool) -> Result<(), ModelError> {
        match vr {
            VR_ADAPTIVE => Ok(()),
            _ => Err(ModelError::unknown_vr(vr)),
        }
    }

    fn set_boolean(&mut self, vr: u32, v: bool) -> Result<(), ModelError> {
        self.check_boolean(vr, v)?;
        self.config.adaptive = v;
        self.refresh_preview();
        Ok(())
    }

    /// One validation: the values pass the fmi2Set* checks, and the controller meets the
    /// invariants of a fresh one (`Controller::validate`: the configuration, the design it
    /// gives, every dynamic state finite and in bounds). After initialisation the controller
    /// must also be the one built from these parameters (the differing one is named).
    fn validate_state(&self, initialized: bool) -> Result<(), ModelError> {
        self.validate_values()?;
        // (A state taken in the Error phase may be from before or after initialisation.)
        if initialized && !self.initialized {
            return Err(ModelError::new(
                "the model's initialisation flag disagrees with the FMU phase",
            ));
        }
        if self.initialized && self.config != *self.controller.config() {
            return Err(self.differing_parameter());
        }
        self.controller.validate().map_err(|e| config_error(&e))?;
        let a = &self.active;
        let active = [a.x, a.y, a.z, a.psi, a.vx, a.vy, a.ax, a.ay];
        if active.iter().any(|v| !v.is_finite()) {
            return Err(ModelError::new("*_ref_active: must be finite"));
        }
        Ok(())
    }

    /// A state that claims to be from before exitInitializationMode (Instantiated or
    /// InitializationMode) must hold an uninitialised model: there, parameter sets rebuild only
    /// the preview, so an initialised model would drift from its parameters (found by the
    /// call-sequence fuzzer: a resealed StepComplete state relabelled InitializationMode).
    fn validate_restored(&self, phase: fmi2::Phase) -> Result<(), ModelError> {
        let before_initialisation = matches!(
            phase,
            fmi2::Phase::Instantiated | fmi2::Phase::InitializationMode
        );
        if before_initialisation && self.initialized {
            return Err(ModelError::new(format!(
                "the model's initialisation flag disagrees with the FMU phase {}",
                phase.name()
            )));
        }
        self.validate_state(phase.initialized())
    }

    fn enter_initialization(&mut self, start_time: f64) -> Result<(), ModelError> {
        self.start_time = start_time;
        self.controller.set_time(start_time);
        Ok(())
    }

    fn exit_initialization(&mut self) -> Result<(), ModelError> {
        let mut controller = Controller::new(&self.config).map_err(|e| config_error(&e))?;
        controller.set_time(self.start_time);
        self.controller = controller;
        self.samples_done = 0;
        self.active = self.controller.reference(&self.given);
        self.initialized = true;
        self.warned = Conditioning::default();
        Ok(())
    }

    /// The controller accepts and conditions some things (README, "Safety invariants"); each
    /// kind is reported once, as a warning, when it first happens.
    fn take_warning(&mut self) -> Option<String> {
        let new = self.controller.take_conditioning().without(self.warned);
        if new.is_empty() {
            return None;
        }
        self.warned = self.warned.union(new);
        Some(format!("accepted and conditioned: {}", new.describe()))
    }

    fn do_step(&mut self, t: f64, h: f64) -> Result<(), ModelError> {
        let ts = self.config.sample_period;
        let end = t + h;
        // A sample that falls on `end` (within round-off) belongs to the next step.
        let tolerance = 1e-9 * ts;
        let first = self.start_time + self.samples_done as f64 * ts;
        let due = ((end - tolerance - first) / ts).ceil();
        if due.is_nan() || due > MAX_SAMPLES_PER_STEP {
            return Err(ModelError::new(format!(
                "communicationStepSize = {h:?} s needs {due:e} samples of sample_period = {ts:?} s \
                 (at most {MAX_SAMPLES_PER_STEP:e} per step): take shorter steps"
            )));
        }
        // The bound above also caps the loop (two more for round-off at the edges).
        for _ in 0..MAX_SAMPLES_PER_STEP as u64 + 2 {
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
    fn preview_follows_parameters_until_initialisation_then_stays() {
        let mut c = ControllerFmu::instantiate(None);
        c.set_real(VR_M, 1.6).unwrap();
        let hover = 1.6 * 9.81 / 480.0;
        assert!((c.get_real(VR_U1).unwrap() - hover).abs() < 1e-15);
        // An invalid combination keeps the last valid preview.
        c.set_real(VR_OMEGA_MAX_7, 45.0).unwrap();
        assert!((c.get_real(VR_U1).unwrap() - hover).abs() < 1e-15);
        c.set_real(VR_OMEGA_MAX_7, 50.0).unwrap();
        c.exit_initialization().unwrap();
        c.validate_state(true).unwrap();
        // A snapshot taken in the Error phase (initialized = false) after initialisation.
        c.validate_state(false).unwrap();
        let mut edited = c.clone();
        edited.config.sample_period = 4e-4;
        let e = edited.validate_state(true).unwrap_err();
        assert!(e.0.starts_with("sample_period: differs"), "{e}");
        c.set_real(VR_X_REF, 0.25).unwrap();
        // After initialisation *_ref_active is what the last sample used.
        assert_eq!(c.get_real(VR_X_REF_ACTIVE).unwrap(), -0.5);
        c.do_step(0.0, 1e-3).unwrap();
        assert_eq!(c.get_real(VR_X_REF_ACTIVE).unwrap(), 0.25);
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
        // The range table matches these two interleaved groups as ranges too.
        for vr in VR_OMEGA_MIN_1..=VR_OMEGA_MAX_7 {
            assert!(
                name(vr).is_some_and(|n| n.starts_with("Omega_m")),
                "VR {vr}"
            );
        }
        for vr in VR_K_INT_1..=VR_K_V_7 {
            let n = name(vr).unwrap_or("");
            let gain = ["k_int[", "k_err[", "k_rate[", "k_v["]
                .iter()
                .any(|p| n.starts_with(p));
            assert!(gain, "VR {vr} is {n}");
        }
    }
}
