//! mac-adapter CONFIG.toml [--log PATH]
//! Runs the mixing adaptive controller against the configured vehicle until SIGINT/SIGTERM,
//! the configured flight time, or the run limit; prints the run report on stdout.
//! SIGUSR1 is the operator's re-arm: after a disarm (by the vehicle, the GCS, or a refused
//! arm) the motors stay off until it comes (or a GCS COMMAND_LONG arm to the adapter).
//! Exit status: 0 done, 1 stopped by an error (after the shutdown), 2 configuration error.

use mac_adapter::config::{AdapterConfig, VehicleKind};
use mac_adapter::mavlink_vehicle::MavlinkVehicle;
use mac_adapter::rt_loop::{AdapterError, StopReason};
use mac_adapter::sim_vehicle::SimVehicle;
use std::path::PathBuf;
use std::process::ExitCode;
use std::sync::atomic::AtomicBool;
use std::sync::Arc;

const USAGE: &str = "usage: mac-adapter CONFIG.toml [--log PATH]";

fn main() -> ExitCode {
    let args = match mac_adapter::cli::parse(USAGE, "--log") {
        Ok(a) => a,
        Err(code) => return code,
    };
    let path = args.config;
    let log = args.option.map(PathBuf::from);
    let mut cfg = match AdapterConfig::from_file(&path) {
        Ok(c) => c,
        Err(e) => {
            eprintln!("mac-adapter: {}: {e}", path.display());
            return ExitCode::from(2);
        }
    };
    if log.is_some() {
        cfg.log.path = log;
    }
    // Signals only set a flag; the loop sends zero PWM before anything else on its way out.
    let stop = Arc::new(AtomicBool::new(false));
    let rearm = Arc::new(AtomicBool::new(false));
    use signal_hook::consts::{SIGINT, SIGTERM, SIGUSR1};
    for (sig, flag) in [(SIGINT, &stop), (SIGTERM, &stop), (SIGUSR1, &rearm)] {
        if let Err(e) = signal_hook::flag::register(sig, flag.clone()) {
            eprintln!("mac-adapter: cannot install handler for signal {sig}: {e}");
            return ExitCode::FAILURE;
        }
    }
    let ready = |rt: &Option<mac_adapter::clock::RealtimeStatus>| match rt {
        Some(s) => eprintln!("mac-adapter: real time: {s}"),
        None => eprintln!("mac-adapter: lockstep (no real-time scheduling needed)"),
    };
    let dt = cfg.sample_period();
    let result = match cfg.vehicle.kind {
        VehicleKind::Mavlink => mac_adapter::rt_loop::run_with(
            &cfg,
            MavlinkVehicle::new(&cfg.vehicle.mavlink),
            &stop,
            &rearm,
            ready,
        ),
        VehicleKind::Simulation => mac_adapter::rt_loop::run_with(
            &cfg,
            SimVehicle::new(&cfg.vehicle.simulation, dt),
            &stop,
            &rearm,
            ready,
        ),
    };
    match result {
        Ok(report) => {
            println!("{report}");
            if let StopReason::Error(e) = &report.stopped_by {
                eprintln!("mac-adapter: stopped by an error after a clean shutdown: {e}");
                return ExitCode::FAILURE;
            }
            ExitCode::SUCCESS
        }
        Err(AdapterError::Config(e)) => {
            eprintln!("mac-adapter: {}: {e}", path.display());
            ExitCode::from(2)
        }
        Err(e) => {
            eprintln!("mac-adapter: {e}");
            ExitCode::FAILURE
        }
    }
}
