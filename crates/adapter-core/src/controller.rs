//! The controller the loop flies, as the tick sees it: one step per period (measurements and
//! references in, the output with its PWM out), and what the delay design before the first
//! arm needs. The linked core ([`mixing_adaptive::Controller`]) is one implementation; a
//! controller FMU (the crate mac-adapter-fmu) is another.

use crate::config::AdapterConfig;
use mixing_adaptive::{Controller, ControllerOutput, Measurements, References};

/// A controller the tick steps once per period.
pub trait FlightController {
    /// One period. `collective`: the failsafe descent's collective replaces the controller's
    /// own (None: the controller's). `Err`: the controller failed (its message); the tick
    /// sends no command of it and the safety machine enters the failsafe. It must not
    /// allocate, lock or block: it runs inside the period.
    fn step(
        &mut self,
        measured: &Measurements,
        given: &References,
        collective: Option<f64>,
    ) -> Result<&ControllerOutput, &str>;

    /// The output of the last step (what the log records).
    fn output(&self) -> &ControllerOutput;

    /// The controller's time, s: the paper square is sampled at it.
    fn time(&self) -> f64;

    /// Samples of command delay the flying design is for.
    fn delay_samples(&self) -> usize;

    /// The most delay the flying design stands, samples, looked for up to `scan` past its
    /// own (may allocate: called with a design, never in a period).
    fn delay_margin_samples(&self, scan: usize) -> usize;

    /// The number of mixing candidates the log has columns for.
    fn candidates(&self) -> usize;

    /// Designs the controller anew for `delay_samples` of command delay: before the first arm
    /// only (it may allocate, load or instantiate). `Err`: the refusal, naming the field.
    fn redesign(&mut self, cfg: &AdapterConfig, delay_samples: usize) -> Result<(), String>;
}

/// The linked core: the design is the core's own.
impl FlightController for Controller {
    #[inline]
    fn step(
        &mut self,
        measured: &Measurements,
        given: &References,
        collective: Option<f64>,
    ) -> Result<&ControllerOutput, &str> {
        Ok(match collective {
            None => Controller::step(self, measured, given),
            Some(u_z) => self.step_with_collective(measured, given, |_| u_z),
        })
    }

    fn output(&self) -> &ControllerOutput {
        Controller::output(self)
    }

    fn time(&self) -> f64 {
        Controller::time(self)
    }

    fn delay_samples(&self) -> usize {
        self.design().delay_samples
    }

    fn delay_margin_samples(&self, scan: usize) -> usize {
        self.design().delay_margin_samples(scan)
    }

    fn candidates(&self) -> usize {
        self.design().candidates.len()
    }

    fn redesign(&mut self, cfg: &AdapterConfig, delay_samples: usize) -> Result<(), String> {
        *self = Controller::new(&cfg.controller_for(delay_samples))
            .map_err(|e| format!("controller.{e}"))?;
        Ok(())
    }
}

/// The linked core, by the name the runner uses for its default controller.
pub type LinkedCore = Controller;
