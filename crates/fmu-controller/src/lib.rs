//! `MixingAdaptiveController`: the mixing adaptive controller of `mixing-adaptive` as an FMI 2.0
//! co-simulation FMU. The interface is declared once, in `interface.rs`;
//! `modelDescription/MixingAdaptiveController.xml` is written from it.
//!
//! Sample-and-hold on a fixed grid: samples happen at t0 + k·Ts (Ts = `sample_period`). A
//! communication step [t, t+h) executes every sample whose time falls inside it, on the inputs
//! held at t, and the outputs are those of the last sample. So a step that is a multiple of Ts
//! runs h/Ts samples; a step that is not still keeps the samples on the grid (a step shorter than
//! Ts may run none and hold the outputs); varying steps are fine. One step runs at most
//! [`MAX_SAMPLES_PER_STEP`] samples, so it ends in bounded time.
//!
//! Every Real input and parameter is checked against its range (`mixing_adaptive::limits`,
//! declared with the variable and written as min/max into the XML) at fmi2SetReal; the whole
//! configuration is checked by the core at exitInitializationMode, and again, with every
//! dynamic state, when a saved state is restored ([`FmuModel::validate_state`]). In Initialization Mode the outputs are those of a
//! preview controller built from the parameters set so far.

#![deny(rustdoc::broken_intra_doc_links)]

mod interface;

use fmi2::{FmuModel, Interface, ModelError};
use interface::*;
use mixing_adaptive::{Conditioning, Controller, ControllerConfig, Measurements, References};
use serde::{Deserialize, Serialize};

pub use interface::DECLARATIONS;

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

fn config_error(e: &mixing_adaptive::ConfigError) -> ModelError {
    fmu_common::config_error::<ControllerFmu>(e)
}

impl ControllerFmu {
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
        self.declared_check_stored()?;
        if !self.start_time.is_finite() {
            return Err(ModelError::new(format!(
                "startTime = {:?}: must be finite",
                self.start_time
            )));
        }
        Ok(())
    }

    /// The delay margin of the design in force (the preview's before initialisation), s:
    /// the scan the adapter uses for the linked core, in whole samples.
    fn delay_margin(&self) -> f64 {
        let design = self.controller.design();
        let samples = design.delay_margin_samples(mixing_adaptive::config::DELAY_MARGIN_SCAN);
        samples as f64 * self.config.sample_period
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
    fn design_parameter_selects_the_rate_aware_gains() {
        // 250 Hz: the paper's gains are refused (the yaw loop is unstable sampled that slowly),
        // the discrete design is accepted and flies a sample.
        let mut c = ControllerFmu::instantiate(None);
        assert_eq!(c.get_integer(VR_DESIGN).unwrap(), 0);
        c.set_real(VR_SAMPLE_PERIOD, 0.004).unwrap();
        let e = c.exit_initialization().unwrap_err();
        assert!(e.0.starts_with("sample_period"), "{e}");
        assert!(e.0.contains("discrete"), "{e}");
        let mut c = ControllerFmu::instantiate(None);
        c.set_real(VR_SAMPLE_PERIOD, 0.004).unwrap();
        c.set_integer(VR_DESIGN, 1).unwrap();
        c.exit_initialization().unwrap();
        c.do_step(0.0, 0.004).unwrap();
        assert!(c.get_real(VR_U1).unwrap().is_finite());
        assert!(c.set_integer(VR_DESIGN, 2).is_err());
    }

    #[test]
    fn the_delay_margin_is_the_linked_cores() {
        use mixing_adaptive::config::{CommandDelay, DELAY_MARGIN_SCAN};
        let mut c = ControllerFmu::instantiate(None);
        c.set_real(VR_SAMPLE_PERIOD, 5e-4).unwrap();
        c.set_real(VR_COMMAND_DELAY, 1e-3).unwrap();
        c.exit_initialization().unwrap();
        let config = ControllerConfig {
            sample_period: 5e-4,
            command_delay: CommandDelay::Seconds(1e-3),
            ..ControllerConfig::default()
        };
        let core = Controller::new(&config).unwrap();
        let samples = core.design().delay_margin_samples(DELAY_MARGIN_SCAN);
        // A design for 2 samples stands more than its own delay.
        assert!(samples > 2, "{samples}");
        assert_eq!(c.get_real(VR_DELAY_MARGIN).unwrap(), samples as f64 * 5e-4);
        // It is a calculated parameter: the importer cannot set it.
        assert!(c.set_real(VR_DELAY_MARGIN, 1.0).is_err());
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
    fn core_field_names_map_to_variables() {
        let v = fmi2::declare::variable_for_field::<ControllerFmu>;
        assert_eq!(v("vehicle.jx"), "Jx");
        assert_eq!(v("vehicle.m"), "m");
        assert_eq!(v("sample_period"), "sample_period");
        assert_eq!(v("subsets[6]"), "Omega_min[7]/Omega_max[7]");
        assert_eq!(v("subsets"), "Omega_min/Omega_max");
        assert_eq!(v("candidate_gains[4][2]"), "k_rate[5]");
        assert_eq!(v("candidate_gains"), "k_int/k_err/k_rate/k_v");
        assert_eq!(v("candidate_q[0]"), "candidate_q[1]");
        assert_eq!(v("estimator.alpha_hat0"), "alpha_hat0");
        assert_eq!(v("altitude.q[3]"), "altitude_q[4]");
        assert_eq!(v("yaw.r"), "yaw_r");
        assert_eq!(v("outer.angle_limit"), "angle_limit");
        assert_eq!(v("square.start[1]"), "square_y0");
        assert_eq!(v("square.start"), "square_x0/square_y0");
        assert_eq!(v("square.leg_starts[2]"), "leg_start[3]");
        assert_eq!(v("square.side"), "square_side");
        assert_eq!(v("fixed_candidate"), "fixed_candidate");
        assert_eq!(v("reference"), "trajectory");
    }

    #[test]
    fn committed_model_description_is_current() {
        let path = concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../modelDescription/MixingAdaptiveController.xml"
        );
        fmi2_description::check_committed::<ControllerFmu>(path.as_ref())
            .unwrap_or_else(|e| panic!("{e}"));
    }

    #[test]
    fn committed_model_description_fmi3_is_current() {
        // The opt-in build of arrays (feature fmi3-arrays) has its own committed description.
        let path = if crate::interface::FMI3_ARRAYS {
            concat!(
                env!("CARGO_MANIFEST_DIR"),
                "/../../modelDescription/fmi3-arrays/MixingAdaptiveController.xml"
            )
        } else {
            concat!(
                env!("CARGO_MANIFEST_DIR"),
                "/../../modelDescription/fmi3/MixingAdaptiveController.xml"
            )
        };
        fmi2_description::check_committed3::<ControllerFmu>(path.as_ref())
            .unwrap_or_else(|e| panic!("{e}"));
    }

    #[test]
    fn an_instrumental_estimators_saved_state_restores_and_flies_on_identically() {
        let mut c = ControllerFmu::instantiate(None);
        c.set_integer(VR_ESTIMATOR, 1).unwrap();
        c.set_integer(VR_TRAJECTORY, 1).unwrap();
        assert_eq!(c.get_integer(VR_ESTIMATOR).unwrap(), 1);
        c.exit_initialization().unwrap();
        let mut t = 0.0;
        for _ in 0..15_000 {
            c.do_step(t, 1e-3).unwrap();
            t += 1e-3;
        }
        // The estimator has moved: the state saved is not the initial one.
        assert_ne!(c.get_real(VR_ALPHA_HAT_PITCH).unwrap(), 25.0);
        let bytes = fmi2::fmu_state::encode(
            &fmi2::state_machine::FMI2,
            &fmi2::fmu_state::LayerState::new(),
            &c,
        )
        .unwrap();
        let (_, mut restored) =
            fmi2::fmu_state::decode::<ControllerFmu>(&fmi2::state_machine::FMI2, &bytes).unwrap();
        restored.validate_state(true).unwrap();
        for _ in 0..3000 {
            c.do_step(t, 1e-3).unwrap();
            restored.do_step(t, 1e-3).unwrap();
            t += 1e-3;
        }
        for vr in [VR_ALPHA_HAT_PITCH, VR_ALPHA_HAT_ROLL, VR_U1] {
            assert_eq!(c.get_real(vr).unwrap(), restored.get_real(vr).unwrap());
        }
        // An out-of-range choice is refused at the boundary, naming it.
        assert!(c.set_integer(VR_ESTIMATOR, 2).is_err());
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
