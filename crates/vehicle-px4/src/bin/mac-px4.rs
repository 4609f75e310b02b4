//! mac-px4 CONFIG.toml [--log PATH]
//! mac-adapter's loop flying a PX4 vehicle over its uXRCE-DDS topics (direct motor control in
//! offboard mode). The file holds mac-adapter's sections and `[px4]` instead of `[vehicle]`.
//! Signals and exit status as mac-adapter: SIGINT/SIGTERM stop (through the shutdown), SIGUSR1
//! re-arms after a disarm; 0 done, 1 stopped by an error, 2 configuration error.

use mac_adapter::rt_loop::{AdapterError, StopReason};
use std::path::PathBuf;
use std::process::ExitCode;
use std::sync::atomic::AtomicBool;
use std::sync::Arc;
use vehicle_px4::Px4Vehicle;

const USAGE: &str = "usage: mac-px4 CONFIG.toml [--log PATH]";

fn main() -> ExitCode {
    let args = match mac_adapter::cli::parse(USAGE, "--log") {
        Ok(a) => a,
        Err(code) => return code,
    };
    let path = args.config;
    let parsed = std::fs::read_to_string(&path)
        .map_err(|e| e.to_string())
        .and_then(|t| vehicle_px4::file::parse(&t).map_err(|e| e.to_string()));
    let (mut cfg, px4) = match parsed {
        Ok(c) => c,
        Err(e) => {
            eprintln!("mac-px4: {}: {e}", path.display());
            return ExitCode::from(2);
        }
    };
    if let Some(w) = vehicle_px4::convert::implausible_hover(cfg.controller.vehicle.hover_pwm()) {
        eprintln!("mac-px4: warning: {w}");
    }
    if let Some(log) = args.option {
        cfg.log.path = Some(PathBuf::from(log));
    }
    let vehicle = match Px4Vehicle::open(&px4) {
        Ok(v) => v,
        Err(e) => {
            eprintln!("mac-px4: {}: {e}", path.display());
            return ExitCode::from(2);
        }
    };
    let stop = Arc::new(AtomicBool::new(false));
    let rearm = Arc::new(AtomicBool::new(false));
    use signal_hook::consts::{SIGINT, SIGTERM, SIGUSR1};
    for (sig, flag) in [(SIGINT, &stop), (SIGTERM, &stop), (SIGUSR1, &rearm)] {
        if let Err(e) = signal_hook::flag::register(sig, flag.clone()) {
            eprintln!("mac-px4: cannot install handler for signal {sig}: {e}");
            return ExitCode::FAILURE;
        }
    }
    let ready = |rt: &Option<mac_adapter::clock::RealtimeStatus>| match rt {
        Some(s) => eprintln!("mac-px4: real time: {s}"),
        None => eprintln!("mac-px4: lockstep"),
    };
    match mac_adapter::run_with(&cfg, vehicle, &stop, &rearm, ready) {
        Ok(report) => {
            println!("{report}");
            if let StopReason::Error(e) = &report.stopped_by {
                eprintln!("mac-px4: stopped by an error after a clean shutdown: {e}");
                return ExitCode::FAILURE;
            }
            if let StopReason::ArmRefused(e) = &report.stopped_by {
                eprintln!("mac-px4: arming refused: {e}");
                return ExitCode::FAILURE;
            }
            ExitCode::SUCCESS
        }
        Err(AdapterError::Config(e)) => {
            eprintln!("mac-px4: {}: {e}", path.display());
            ExitCode::from(2)
        }
        Err(e) => {
            eprintln!("mac-px4: {e}");
            ExitCode::FAILURE
        }
    }
}
