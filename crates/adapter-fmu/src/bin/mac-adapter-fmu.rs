//! mac-adapter-fmu CONFIG.toml [--log PATH]
//! Flies the controller FMU that CONFIG.toml names in `[controller] fmu` against the
//! configured vehicle, as mac-adapter flies the linked core: the FMU is loaded, checked
//! against the I/O contract, parameterised, initialised and timed before arming.
//! Exit status: 0 done, 1 stopped by an error (after the shutdown), 2 configuration error
//! (an FMU refused before arming included).

#![deny(rustdoc::broken_intra_doc_links)]

use mac_adapter::cli;
use std::process::ExitCode;

fn main() -> ExitCode {
    let name = "mac-adapter-fmu";
    let usage = cli::flight_usage(
        name,
        "the vehicle CONFIG.toml names in [vehicle], with the controller FMU of [controller] fmu",
    );
    let args = match cli::parse(&usage, "--log") {
        Ok(a) => a,
        Err(code) => return code,
    };
    let path = args.config;
    let fail = |e: &dyn std::fmt::Display| {
        eprintln!("{name}: {}: {e}", path.display());
        ExitCode::from(2)
    };
    let valid = match mac_adapter_fmu::read_config(&path) {
        Ok(v) => v,
        Err(e) => return fail(&e),
    };
    let vehicle = match cli::flight_vehicle(valid.config()) {
        Ok(v) => v,
        Err(e) => return fail(&e),
    };
    let (cfg, _) = valid.into_fmu_parts();
    let (ctrl, designed) = match mac_adapter_fmu::load(&cfg) {
        Ok(c) => c,
        Err(e) => return fail(&e),
    };
    eprintln!(
        "{name}: {} loaded: step p99 {:.1} µs before arming",
        ctrl.path().display(),
        1e6 * ctrl.step_p99_s
    );
    cli::fly_controller(name, &path, cfg, ctrl, designed, args.option, vehicle)
}
