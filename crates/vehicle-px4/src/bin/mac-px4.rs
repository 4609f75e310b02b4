//! mac-px4 CONFIG.toml [--log PATH]
//! mac-adapter's loop flying a PX4 vehicle over its uXRCE-DDS topics (direct motor control in
//! offboard mode). The file holds mac-adapter's sections and `[px4]` instead of `[vehicle]`.
//! Signals and exit status as mac-adapter: SIGINT/SIGTERM stop (through the shutdown), SIGUSR1
//! re-arms after a disarm; 0 done, 1 stopped by an error, 2 configuration error.

#![deny(rustdoc::broken_intra_doc_links)]

use std::process::ExitCode;
use vehicle_px4::Px4Vehicle;

fn main() -> ExitCode {
    let usage = mac_adapter::cli::flight_usage(
        "mac-px4",
        "a PX4 vehicle over uXRCE-DDS; CONFIG.toml holds [px4] instead of [vehicle]",
    );
    let args = match mac_adapter::cli::parse(&usage, "--log") {
        Ok(a) => a,
        Err(code) => return code,
    };
    let path = args.config;
    let parsed = std::fs::read_to_string(&path)
        .map_err(|e| e.to_string())
        .and_then(|t| vehicle_px4::file::parse(&t).map_err(|e| e.to_string()));
    let (cfg, px4) = match parsed {
        Ok(c) => c,
        Err(e) => {
            eprintln!("mac-px4: {}: {e}", path.display());
            return ExitCode::from(2);
        }
    };
    let hover = cfg.config().controller.vehicle.hover_pwm();
    if let Some(w) = vehicle_px4::convert::implausible_hover(hover) {
        eprintln!("mac-px4: warning: {w}");
    }
    let vehicle = match Px4Vehicle::open(&px4) {
        Ok(v) => v,
        Err(e) => {
            eprintln!("mac-px4: {}: {e}", path.display());
            return ExitCode::from(2);
        }
    };
    mac_adapter::cli::fly("mac-px4", &path, cfg, args.option, vehicle)
}
