//! The hardware adapter's decisions, without I/O: what the loop does with each sample, and
//! the checked configuration it does it with.
//!
//! - [`tick`]: one period's decisions (take the sample, the safety step, the controller
//!   step, the motor command, the log record), for the runner in mac-adapter;
//!   [`controller`]: the controller it steps (the linked core, or a controller FMU)
//! - [`safety`]: arming, watchdog, failsafe and its descent, the state-rate check;
//!   [`envelope`]: the flight envelope; [`link_delay`]: the link's round trip and the delay
//!   designed for
//! - [`vehicle`]: the ros2_control-shaped vehicle interface and its lifecycle/output guard
//!   ([`vehicle::VehicleSession`]); [`sample_gate`]: the one sample check of every backend
//!   ([`sample_clock`]: which timestamps are new); [`motors`]: u1..u4 → the target's motors
//! - [`config`]: the adapter's configuration, parsed from text and checked per section into
//!   a [`config::ValidConfig`] (the serial line's bandwidth included)
//! - [`log_record`]: one row of the flight log and its column table
//!
//! It does no I/O: no sockets, files, threads, clocks or signals. Time comes in as values (the
//! vehicle's sample times, the runner's loop time). The runner (pacing, clock, log writer,
//! command line) is mac-adapter; the vehicles are vehicle-mavlink, vehicle-px4 and
//! mac-adapter-sim.

#![deny(rustdoc::broken_intra_doc_links)]

pub mod config;
pub mod controller;
pub mod envelope;
pub mod link_delay;
pub mod log_record;
pub mod motors;
pub mod safety;
pub mod sample_clock;
pub mod sample_gate;
pub mod tick;
pub mod vehicle;
