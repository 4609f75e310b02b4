//! The simulated vehicle of the hardware adapter, in its own crate so the flight binary
//! (mac-adapter) links none of it (nor, through the FMU plant, the FMI importer).
//!
//! - [`sim_vehicle`]: [`sim_vehicle::SimCore`] (plant + arming + clock) and the in-process vehicle
//! - [`plant_backend`]: the core plant or the packaged FMU ([`fmu_plant`])
//! - [`scripted_link`]: the in-process plant behind a link scripted in vehicle time (stalls,
//!   loss, delay), for the loop's virtual clock
//! - [`sim_server`]: mac-sim-vehicle's engine over MAVLink/UDP; [`faults`]: its fault injection
//! - [`config`]: mac-sim-vehicle's TOML file

#![deny(rustdoc::broken_intra_doc_links)]

pub mod config;
pub mod faults;
pub mod fmu_plant;
pub mod plant_backend;
pub mod scripted_link;
pub mod sim_server;
pub mod sim_vehicle;

pub use config::SimServerConfig;
