//! The hardware adapter flying a controller FMU: the artefact validated in co-simulation is the
//! one on the vehicle. `[controller] fmu = "Controller.fmu"` names it; the adapter loads it,
//! checks its interface against the I/O [`contract`], sets `[controller.parameters]`,
//! initialises it and times its step, all before arming; then flies it in place of the linked
//! core through [`mac_adapter_core::controller::FlightController`] ([`fmu_controller`]).
//!
//! The FMI importer (the `fmi` crate, through cosim-native's loader) is linked here only: the
//! flight binary mac-adapter links none of it.

#![deny(rustdoc::broken_intra_doc_links)]

pub mod contract;
pub mod declared_units;
pub mod fmu_controller;
pub mod isolation;

pub use fmu_controller::FmuController;
pub use isolation::{HostOptions, IsolatedFmu};

use mac_adapter_core::config::{AdapterConfig, FieldError, ValidConfig};
use std::path::Path;

/// A configuration file read for the FMU path: validated, its FMU path resolved against the
/// file's directory. `Err`: the refusal naming the field.
pub fn read_config(path: &Path) -> Result<ValidConfig, FieldError> {
    let mut valid = mac_adapter::config_file::from_file(path)?;
    let dir = path.parent().unwrap_or(Path::new("."));
    valid.resolve_fmu(dir);
    if valid.config().fmu.is_none() {
        return Err(FieldError::new(
            "controller.fmu",
            "is required by mac-adapter-fmu (the file flies the linked core: use mac-adapter)",
        ));
    }
    Ok(valid)
}

/// The FMU controller of a valid configuration, designed for its configured command delay
/// (0 for "auto" until the link is measured before the first arm): loaded, checked and timed.
pub fn load(cfg: &AdapterConfig) -> Result<(FmuController, usize), FieldError> {
    let designed = cfg.configured_delay_samples()?.unwrap_or(0);
    Ok((FmuController::load(cfg, designed)?, designed))
}

/// The FMU controller of a valid configuration in a host process (`opts.exe`), as [`load`]
/// loads it in this one: loaded, checked and timed in the host before arming.
pub fn load_isolated(
    cfg: &AdapterConfig,
    opts: &HostOptions,
) -> Result<(IsolatedFmu, usize), FieldError> {
    let designed = cfg.configured_delay_samples()?.unwrap_or(0);
    Ok((IsolatedFmu::load(cfg, designed, opts)?, designed))
}
