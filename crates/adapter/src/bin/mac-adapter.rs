//! mac-adapter CONFIG.toml [--log PATH]
//! Runs the mixing adaptive controller against the configured vehicle until SIGINT/SIGTERM,
//! the configured flight time, or the run limit; prints the run report on stdout.

use mac_adapter::config::{read_file, AdapterConfig, VehicleKind};
use mac_adapter::mavlink_vehicle::MavlinkVehicle;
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
    let mut cfg: AdapterConfig = match read_file(&path).and_then(|c: AdapterConfig| {
        c.validate()?;
        Ok(c)
    }) {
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
    for sig in [signal_hook::consts::SIGINT, signal_hook::consts::SIGTERM] {
        if let Err(e) = signal_hook::flag::register(sig, stop.clone()) {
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
        VehicleKind::Mavlink => mac_adapter::run(
            &cfg,
            MavlinkVehicle::new(&cfg.vehicle.mavlink),
            &stop,
            ready,
        ),
        VehicleKind::Simulation => mac_adapter::run(
            &cfg,
            SimVehicle::new(&cfg.vehicle.simulation, dt),
            &stop,
            ready,
        ),
    };
    match result {
        Ok(report) => {
            println!("{report}");
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("mac-adapter: {e}");
            ExitCode::FAILURE
        }
    }
}
