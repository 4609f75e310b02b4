//! The adapter's TOML file, parsed from text (reading it from disk is mac-adapter's;
//! mac-sim-vehicle's file is in the mac-adapter-sim crate). The controller
//! section is the core's `ControllerConfig` as-is; every other section is the adapter's. Unknown keys are errors, and
//! every error names its dotted field path (core errors are passed through under `controller.`).

pub mod bandwidth;
mod delay;
mod error;
mod fmu;
mod log;
mod mavlink;
mod safety;
mod timing;
mod toml_file;
mod vehicle;

pub use delay::{DelayConfig, HoldReference};
pub use error::{err, non_negative, positive, prefixed, FieldError};
pub use fmu::{
    FmuSection, ParameterValue, ADAPTER_OWNED_PARAMETERS, FMU_DESIGN_KEYS, MAX_LOCKSTEP_STEP_BUDGET,
};
pub use log::{LogConfig, OnFull, MAX_QUEUE_CAPACITY};
pub use mavlink::{
    AuthorityConfig, GeoOrigin, OperatorId, SigningConfig, GROUND_STATION, SIGNATURE_LEN,
};
pub use safety::{EnvelopeConfig, FailsafeAction, Recovery, SafetyConfig};
pub use timing::{Clocking, LoopConfig, RealtimeConfig};
pub use toml_file::parse_toml;
pub use vehicle::{
    MavlinkConfig, MeasurementSource, SerialConfig, VehicleConfig, VehicleKind,
    MAV_COMP_ID_ONBOARD_COMPUTER,
};

use mixing_adaptive::config::CommandDelay;
use mixing_adaptive::{Controller, ControllerConfig};
use serde::{Deserialize, Serialize};
use std::fmt;
use std::path::PathBuf;
use toml_file::has_key;

/// The adapter's whole file.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct AdapterConfig {
    pub controller: ControllerConfig,
    pub vehicle: VehicleConfig,
    #[serde(rename = "loop")]
    pub loop_timing: LoopConfig,
    pub realtime: RealtimeConfig,
    pub safety: SafetyConfig,
    pub envelope: EnvelopeConfig,
    pub log: LogConfig,
    pub reference: HoldReference,
    pub delay: DelayConfig,
    /// `[controller] fmu` and `[controller.parameters]`: the controller FMU flown in place of
    /// the linked core (only mac-adapter-fmu flies it; mac-adapter refuses such a file).
    #[serde(skip)]
    pub fmu: Option<FmuSection>,
}

/// Keys an adapter file must set: an empty file would otherwise fly the defaults at
/// SCHED_FIFO 80 against whatever answers on the default port.
const REQUIRED: [&str; 2] = ["loop.mode", "vehicle.kind"];
const REQUIRED_MAVLINK: &str = "vehicle.mavlink.remote";
const REQUIRED_SERIAL: &str = "vehicle.serial.device";

impl AdapterConfig {
    /// Parses and validates an adapter file; the keys every file must set (`REQUIRED`) must be there.
    pub fn from_toml(text: &str) -> Result<ValidConfig, FieldError> {
        let (text, fmu) = fmu::split(text)?;
        let text = text.as_str();
        let mut c: AdapterConfig = parse_toml(text)?;
        c.fmu = fmu;
        // A real link has a delay: unless the file gives one, the adapter measures it.
        if !has_key(text, "controller.command_delay") {
            c.controller.command_delay = CommandDelay::Auto;
        }
        let valid = c.validate()?;
        let mut required: Vec<&str> = REQUIRED.to_vec();
        match c.vehicle.kind {
            VehicleKind::Mavlink => required.push(REQUIRED_MAVLINK),
            VehicleKind::Serial => required.push(REQUIRED_SERIAL),
            VehicleKind::Simulation => {}
        }
        for key in required {
            if !has_key(text, key) {
                return err(
                    key,
                    "is required (the file must say how the loop is clocked and which vehicle it flies)",
                );
            }
        }
        Ok(valid)
    }

    pub fn sample_period(&self) -> f64 {
        self.controller.sample_period
    }

    /// The controller's configuration designed for `delay_samples` of command delay (the
    /// measured one, for "auto"), taking its references as inputs: the loop gives it the
    /// square, the hold point or the descent.
    pub fn controller_for(&self, delay_samples: usize) -> ControllerConfig {
        let mut c = self.controller.clone();
        c.command_delay = CommandDelay::Seconds(delay_samples as f64 * c.sample_period);
        c.reference = mixing_adaptive::config::ReferenceSource::Inputs;
        c
    }

    /// The configured design delay in samples; `None` for "auto" (measured before arming).
    pub fn configured_delay_samples(&self) -> Result<Option<usize>, FieldError> {
        match self.controller.command_delay {
            CommandDelay::Auto => Ok(None),
            CommandDelay::Seconds(_) => self
                .controller
                .delay_samples()
                .map(Some)
                .map_err(|e| prefixed("controller", e)),
        }
    }

    pub fn on_full(&self) -> OnFull {
        self.log.on_full.unwrap_or(match self.loop_timing.mode {
            Clocking::Realtime => OnFull::Drop,
            Clocking::Lockstep => OnFull::Wait,
        })
    }

    /// Everything the parser cannot see, section by section, and the core's own checks: the
    /// linked core is designed here, once, and the valid configuration holds it. With an FMU
    /// the FMU's design is its own (checked when it is initialised, before arming): only the
    /// `[controller]` settings the adapter uses are checked here.
    pub fn validate(&self) -> Result<ValidConfig, FieldError> {
        // "auto" is designed once measured; until then the undelayed design must hold.
        let design_samples = self.configured_delay_samples()?.unwrap_or(0);
        let controller = match &self.fmu {
            None => Some(
                Controller::new(&self.controller_for(design_samples))
                    .map_err(|e| prefixed("controller", e))?,
            ),
            Some(_) => {
                fmu::check_adapter_settings(&self.controller)?;
                None
            }
        };
        let ts = self.controller.sample_period;
        self.delay.validate(ts)?;
        self.loop_timing.validate(ts)?;
        self.realtime.validate()?;
        self.safety.validate(&self.controller)?;
        self.envelope.validate()?;
        self.log.validate()?;
        self.vehicle.validate()?;
        if let Some(f) = &self.fmu {
            f.validate(self.loop_timing.mode == Clocking::Lockstep)?;
        }
        if self.vehicle.kind == VehicleKind::Serial {
            bandwidth::check(self)?;
        }
        Ok(ValidConfig {
            config: self.clone(),
            controller,
            design_samples,
        })
    }
}

/// A configuration that passed every check, and the linked core it designs (built once, in
/// [`AdapterConfig::validate`]; none when the file flies an FMU).
pub struct ValidConfig {
    config: AdapterConfig,
    controller: Option<Controller>,
    design_samples: usize,
}

/// The controller has no `Debug`: the configuration it was designed from tells it.
impl fmt::Debug for ValidConfig {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("ValidConfig")
            .field("config", &self.config)
            .field("design_samples", &self.design_samples)
            .finish_non_exhaustive()
    }
}

impl ValidConfig {
    pub fn config(&self) -> &AdapterConfig {
        &self.config
    }

    /// Writes the flight log to `path` instead of `log.path` (a file path is checked when the
    /// log is created, not here).
    pub fn log_to(&mut self, path: PathBuf) {
        self.config.log.path = Some(path);
    }

    /// Resolves `controller.fmu` against `dir` (the file's directory) unless absolute.
    pub fn resolve_fmu(&mut self, dir: &std::path::Path) {
        if let Some(f) = &mut self.config.fmu {
            f.resolve(dir);
        }
    }

    /// The configuration, the designed linked core, and the command delay it is designed for
    /// (samples; 0 for "auto" until the link is measured). `Err` for a file that flies an FMU:
    /// it has no linked core (mac-adapter-fmu flies it, from [`ValidConfig::into_fmu_parts`]).
    pub fn into_parts(self) -> Result<(AdapterConfig, Controller, usize), FieldError> {
        match self.controller {
            Some(c) => Ok((self.config, c, self.design_samples)),
            None => err(
                "controller.fmu",
                "this runner flies the linked core: fly a controller FMU with mac-adapter-fmu",
            ),
        }
    }

    /// The configuration and the command delay the controller is designed for (samples; 0
    /// for "auto" until the link is measured): the parts of a file that flies an FMU.
    pub fn into_fmu_parts(self) -> (AdapterConfig, usize) {
        (self.config, self.design_samples)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_required_keys_are_enough() {
        let c = AdapterConfig::from_toml(
            "[loop]\nmode = \"lockstep\"\n[vehicle]\nkind = \"simulation\"\n",
        )
        .unwrap();
        let c = c.config();
        assert_eq!(c.loop_timing.mode, Clocking::Lockstep);
        assert!(c.envelope.enabled);
        // A file measures its link unless it gives the delay.
        assert_eq!(c.controller.command_delay, CommandDelay::Auto);
        let given = AdapterConfig::from_toml(
            "[controller]\ncommand_delay = 0.001\n[loop]\nmode = \"lockstep\"\n[vehicle]\nkind = \"simulation\"\n",
        )
        .unwrap();
        assert_eq!(
            given.config().controller.command_delay,
            CommandDelay::Seconds(0.001)
        );
    }
}
