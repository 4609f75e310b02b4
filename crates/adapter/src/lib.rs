//! The hardware adapter: the mixing adaptive controller of the root crate bound to a vehicle,
//! in real time or lockstep, with arming, watchdog, failsafe and a flight log.
//!
//! - [`vehicle`]: the ros2_control-shaped interface and its lifecycle/output guard
//! - [`mavlink_vehicle`]: the MAVLink vehicle over a [`transport`]: [`link`] (UDP) or
//!   [`serial_link`] ([`stream_framer`]; [`bandwidth`]: the start-up check of the line)
//! - [`frames`]: the one place where z-up (paper) meets NED/FRD (wire); [`motors`]: u1..u4 →
//!   the target's motor order, thrust curve, idle and range
//! - [`flight_loop`]: the loop over one tick; [`pacing`]: deadlines or lockstep; [`run_report`]
//! - [`clock`]: deadlines and real-time requests; [`stats`]: histograms
//! - [`safety`]: arming/watchdog/failsafe, its descent and the state-rate check; [`flight_log`]:
//!   the record and its columns, SPSC queue → CSV writer thread
//! - [`authority`]: who may arm, disarm or kill; [`signing`]: MAVLink 2 message signing
//! - [`config`]: the TOML file; [`cli`]: the command line and the binary's main
//!
//! The simulated vehicle (in process or mac-sim-vehicle) is the crate mac-adapter-sim: the flight
//! binary links none of it.

pub mod authority;
pub mod bandwidth;
pub mod cli;
pub mod clock;
pub mod config;
pub mod envelope;
pub mod flight_log;
pub mod flight_loop;
pub mod frames;
pub mod link;
pub mod link_delay;
pub mod mavlink_vehicle;
pub mod motors;
pub mod pacing;
pub mod run_report;
pub mod safety;
pub mod sample_clock;
pub mod sample_gate;
pub mod serial_link;
pub mod signing;
pub mod stats;
pub mod stream_framer;
pub mod transport;
pub mod vehicle;

pub use config::AdapterConfig;
pub use flight_loop::{run, run_with, RunReport};
