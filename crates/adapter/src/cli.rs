//! The command line the binaries share (`BINARY CONFIG.toml [--OPTION VALUE]`), and the body of
//! mac-adapter's main, which mac-adapter-inprocess reuses with its own choice of vehicle.

use crate::flight_loop::{AdapterError, StopReason};
use mac_adapter_core::config::{AdapterConfig, FieldError, ValidConfig, VehicleKind};
use mac_adapter_core::controller::FlightController;
use mac_adapter_core::vehicle::Vehicle;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::sync::atomic::AtomicBool;
use std::sync::Arc;
use vehicle_mavlink::protocol::mavlink_vehicle::MavlinkVehicle;

/// The configuration file and the value of the one optional flag.
pub struct Args {
    pub config: PathBuf,
    pub option: Option<String>,
}

/// Parses the process arguments; `Err` is the exit code to return (usage printed, on stdout for
/// `--help` with success, on stderr with status 2 otherwise).
pub fn parse(usage: &str, option_flag: &str) -> Result<Args, ExitCode> {
    let wrong = || {
        eprintln!("{usage}");
        ExitCode::from(2)
    };
    let mut args = std::env::args().skip(1);
    let mut config = None;
    let mut option = None;
    while let Some(a) = args.next() {
        match a.as_str() {
            "-h" | "--help" => {
                println!("{usage}");
                return Err(ExitCode::SUCCESS);
            }
            flag if flag == option_flag => option = Some(args.next().ok_or_else(wrong)?),
            _ if config.is_none() => config = Some(PathBuf::from(a)),
            _ => return Err(wrong()),
        }
    }
    let config = config.ok_or_else(wrong)?;
    Ok(Args { config, option })
}

/// A vehicle chosen by the file's `vehicle.kind`, or why this binary cannot fly that kind.
pub type BuiltVehicle = Result<Box<dyn Vehicle>, FieldError>;

/// The vehicles of the flight binary: the ones on a real link.
pub fn flight_vehicle(cfg: &AdapterConfig) -> BuiltVehicle {
    match cfg.vehicle.kind {
        VehicleKind::Mavlink => Ok(Box::new(
            MavlinkVehicle::new(&cfg.vehicle.mavlink).with_motors(&cfg.vehicle.motors),
        )),
        VehicleKind::Serial => Ok(Box::new(
            MavlinkVehicle::serial(&cfg.vehicle.mavlink, &cfg.vehicle.serial)
                .with_motors(&cfg.vehicle.motors),
        )),
        VehicleKind::Simulation => Err(FieldError {
            field: "vehicle.kind".into(),
            message: "\"simulation\" is not built into the flight binary: run the file with \
                      mac-adapter-inprocess (crate mac-adapter-sim)"
                .into(),
        }),
    }
}

/// The usage of a flight binary (mac-adapter, mac-adapter-inprocess, mac-px4): its file
/// holds `what`.
pub fn flight_usage(name: &str, what: &str) -> String {
    format!(
        "Usage: {name} CONFIG.toml [--log PATH]\n\
         Flies the mixing adaptive controller against {what}.\n\
         \n  --log PATH   write the flight log to PATH (instead of log.path)\
         \n  -h, --help   print this help and exit\n\
         \nSIGINT/SIGTERM stop through the shutdown; SIGUSR1 re-arms after a disarm.\
         \nExit status: 0 done, 1 stopped by an error (after the shutdown), 2 configuration error."
    )
}

/// `NAME CONFIG.toml [--log PATH]`: runs the loop until SIGINT/SIGTERM, the configured flight
/// time or the run limit and prints the report. SIGUSR1 is the operator's re-arm. Exit status:
/// 0 done, 1 stopped by an error (after the shutdown), 2 configuration error.
pub fn adapter_main(name: &str, build: impl FnOnce(&AdapterConfig) -> BuiltVehicle) -> ExitCode {
    let usage = flight_usage(name, "the vehicle CONFIG.toml names in [vehicle]");
    let args = match parse(&usage, "--log") {
        Ok(a) => a,
        Err(code) => return code,
    };
    let path = args.config;
    let valid = match crate::config_file::from_file(&path) {
        Ok(c) => c,
        Err(e) => {
            eprintln!("{name}: {}: {e}", path.display());
            return ExitCode::from(2);
        }
    };
    let vehicle = match build(valid.config()) {
        Ok(v) => v,
        Err(e) => {
            eprintln!("{name}: {}: {e}", path.display());
            return ExitCode::from(2);
        }
    };
    fly(name, &path, valid, args.option, vehicle)
}

/// Flies `vehicle` with `valid` (the log at `log` if given), with the signal handlers
/// installed, and prints the report; the exit status as [`adapter_main`] documents it.
pub fn fly(
    name: &str,
    path: &Path,
    valid: ValidConfig,
    log: Option<String>,
    vehicle: impl Vehicle,
) -> ExitCode {
    let (cfg, ctrl, designed) = match valid.into_parts() {
        Ok(parts) => parts,
        Err(e) => {
            eprintln!("{name}: {}: {e}", path.display());
            return ExitCode::from(2);
        }
    };
    fly_controller(name, path, cfg, ctrl, designed, log, vehicle)
}

/// [`fly`] with the controller given (`designed`: the command delay it is designed for,
/// samples); `cfg` is a validated configuration.
pub fn fly_controller<C: FlightController>(
    name: &str,
    path: &Path,
    mut cfg: AdapterConfig,
    ctrl: C,
    designed: usize,
    log: Option<String>,
    vehicle: impl Vehicle,
) -> ExitCode {
    if let Some(log) = log {
        cfg.log.path = Some(PathBuf::from(log));
    }
    // Signals only set a flag; the loop sends zero PWM before anything else on its way out.
    let stop = Arc::new(AtomicBool::new(false));
    let rearm = Arc::new(AtomicBool::new(false));
    use signal_hook::consts::{SIGINT, SIGTERM, SIGUSR1};
    for (sig, flag) in [(SIGINT, &stop), (SIGTERM, &stop), (SIGUSR1, &rearm)] {
        if let Err(e) = signal_hook::flag::register(sig, flag.clone()) {
            eprintln!("{name}: cannot install handler for signal {sig}: {e}");
            return ExitCode::FAILURE;
        }
    }
    let ready = |rt: &Option<crate::flight_loop::clock::RealtimeStatus>| match rt {
        Some(s) => eprintln!("{name}: real time: {s}"),
        None => eprintln!("{name}: lockstep (no real-time scheduling needed)"),
    };
    match crate::flight_loop::run_controller(cfg, ctrl, designed, vehicle, &stop, &rearm, ready) {
        Ok(report) => {
            println!("{report}");
            if let Some(e) = &report.controller_fault {
                eprintln!("{name}: the controller failed in flight: {e}");
            }
            if let StopReason::Error(e) = &report.stopped_by {
                eprintln!("{name}: stopped by an error after a clean shutdown: {e}");
                return ExitCode::FAILURE;
            }
            if let StopReason::ArmRefused(e) = &report.stopped_by {
                eprintln!("{name}: arming refused: {e}");
                return ExitCode::FAILURE;
            }
            ExitCode::SUCCESS
        }
        Err(AdapterError::Config(e)) => {
            eprintln!("{name}: {}: {e}", path.display());
            ExitCode::from(2)
        }
        Err(e) => {
            eprintln!("{name}: {e}");
            ExitCode::FAILURE
        }
    }
}
