//! Mixing adaptive control for quadrotors (Büyükkabasakal, Fidan, Savran, Köksal, ECC 2015):
//! the control core and the plant model. Pure Rust, no FFI and no I/O, so the same code runs
//! inside an FMU, in a real-time loop on a vehicle, and in tests.
//!
//! Conventions: world frame z-up as in the paper; per-axis state x = [∫(η−ηd), η−ηd, η̇, v];
//! α = 1/J for pitch (Jx) and roll (Jy).

#![deny(rustdoc::broken_intra_doc_links)]

pub mod closed_loop;
pub mod config;
pub mod control;
pub mod error;
pub mod limits;
pub mod params;
pub mod plant;
pub mod reference;
pub mod signals;
pub mod wind;

pub use config::{ConfigError, ControllerConfig};
pub use control::controller::{Conditioning, Controller};
pub use params::VehicleParams;
pub use plant::{Plant, PlantConfig};
pub use reference::{References, SquareTrajectory};
pub use signals::{ControllerOutput, Measurements};
