//! The hardware adapter: the mixing adaptive controller of the root crate bound to a vehicle,
//! in real time or lockstep, with arming, watchdog, failsafe and a flight log. This crate is
//! the runner and its I/O; the decisions are mac-adapter-core's, the MAVLink vehicle is
//! vehicle-mavlink's.
//!
//! - [`flight_loop`]: the loop over one tick (the decisions: [`mac_adapter_core::tick`]), its
//!   pacing, clock, statistics and report
//! - [`flight_log`]: the SPSC queue → CSV writer thread, and the reader that checks a log
//!   against the column table ([`mac_adapter_core::log_record`])
//! - [`config_file`]: reading the TOML file (parsed and checked by
//!   [`mac_adapter_core::config`]); [`cli`]: the command line and the main
//!
//! The simulated vehicle (in process or mac-sim-vehicle) is the crate mac-adapter-sim: the flight
//! binary links none of it.

#![deny(rustdoc::broken_intra_doc_links)]

pub mod cli;
pub mod config_file;
pub mod flight_log;
pub mod flight_loop;

pub use flight_loop::{run, run_paced, run_with, RunReport};
pub use mac_adapter_core::config::AdapterConfig;
