//! The hardware adapter: the mixing adaptive controller of the root crate bound to a vehicle,
//! in real time or lockstep, with arming, watchdog, failsafe and a flight log.
//!
//! - [`vehicle`]: the ros2_control-shaped interface and its lifecycle/output guard
//!   ([`vehicle::VehicleSession`]); [`sample_gate`]: the one sample check of every backend
//!   ([`sample_clock`]: which timestamps are new); [`motors`]: u1..u4 → the target's motors
//! - [`transport`]: MAVLink frames over UDP ([`transport::udp`]) or a serial line
//!   ([`transport::serial`], [`transport::stream_framer`])
//! - [`protocol`]: the MAVLink vehicle ([`protocol::mavlink_vehicle`]), its frames, signing,
//!   operator authority and the serial line's bandwidth check
//! - [`safety`]: arming, watchdog, failsafe and its descent, the state-rate check (no I/O);
//!   [`envelope`]: the flight envelope
//! - [`flight_loop`]: the loop over one tick, its pacing, clock, statistics and report;
//!   [`link_delay`]: the link's round trip and the delay designed for; [`flight_log`]: the record and its columns, SPSC queue → CSV writer thread
//! - [`config`]: the TOML file, checked per section; [`cli`]: the command line and the main
//!
//! The simulated vehicle (in process or mac-sim-vehicle) is the crate mac-adapter-sim: the flight
//! binary links none of it.

#![deny(rustdoc::broken_intra_doc_links)]

pub mod cli;
pub mod config;
pub mod envelope;
pub mod flight_log;
pub mod flight_loop;
pub mod link_delay;
pub mod motors;
pub mod protocol;
pub mod safety;
pub mod sample_clock;
pub mod sample_gate;
pub mod transport;
pub mod vehicle;

pub use config::AdapterConfig;
pub use flight_loop::{run, run_with, RunReport};
