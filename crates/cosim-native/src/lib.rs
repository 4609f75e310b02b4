//! The native master: the same loop as the fmpy master (see packaging/cosim/fmpy_master.py) on
//! the same packaged FMUs, loaded through the `fmi` crate, for any SSP: components, their order
//! and the wiring all come from the SSD (see [`run`]). FMI 2.0 and FMI 3.0 (co-simulation) FMUs
//! are both accepted, each component by the `fmiVersion` of its own model description, and may
//! be mixed in one system (see [`component`]).

#![deny(rustdoc::broken_intra_doc_links)]

pub mod archive;
mod batch;
pub mod component;
mod error;
mod fmi_version;
mod fmu_log;
mod input_table;
pub mod metrics;
mod overrides;
mod recording;
mod run;
mod signals;
mod ssp;
mod standalone;
mod unit;

pub use batch::{Flown, Loaded};
pub use error::Error;
pub use fmi_version::FmiVersion;
pub use input_table::InputTable;
pub use overrides::Override;
pub use run::{run, Case, Run};
pub use signals::{interrupted, stop_on_signals, INTERRUPTED_MESSAGE};
pub use ssp::{open_ssp, System};
pub use standalone::{run_standalone, STANDALONE_CELLS};
pub use unit::{load, Unit};
