//! mac-adapter-fmu CONFIG.toml [--log PATH]
//! Flies the controller FMU that CONFIG.toml names in `[controller] fmu` against the
//! configured vehicle, as mac-adapter flies the linked core. The FMU runs in a host process
//! this binary starts from its own executable and supervises: the FMU is loaded, checked
//! against the I/O contract, parameterised, initialised and timed there before arming, and
//! whatever it does in flight (hang, spin, crash, exit) is a failsafe of this process.
//! Exit status: 0 done, 1 stopped by an error (after the shutdown), 2 configuration error
//! (an FMU refused before arming included).

#![deny(rustdoc::broken_intra_doc_links)]

use mac_adapter::cli;
use mac_adapter_fmu::isolation::host;
use mac_adapter_fmu::HostOptions;
use std::process::ExitCode;
use std::sync::atomic::AtomicBool;
use std::sync::Arc;

fn main() -> ExitCode {
    if std::env::args_os()
        .nth(1)
        .is_some_and(|a| a == host::HOST_ARG)
    {
        return host::serve();
    }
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
    // A shutdown signal during a step the FMU never ends makes the adapter stop waiting for
    // it; the flight loop's own handlers (installed next to these) do the shutdown.
    let abandon = Arc::new(AtomicBool::new(false));
    use signal_hook::consts::{SIGINT, SIGTERM};
    for sig in [SIGINT, SIGTERM] {
        if let Err(e) = signal_hook::flag::register(sig, abandon.clone()) {
            eprintln!("{name}: cannot install handler for signal {sig}: {e}");
            return ExitCode::FAILURE;
        }
    }
    let exe = match std::env::current_exe() {
        Ok(p) => p,
        Err(e) => {
            eprintln!("{name}: cannot find its own executable for the FMU host: {e}");
            return ExitCode::FAILURE;
        }
    };
    let opts = HostOptions {
        exe,
        abandon: Some(abandon),
    };
    let (ctrl, designed) = match mac_adapter_fmu::load_isolated(&cfg, &opts) {
        Ok(c) => c,
        Err(e) => return fail(&e),
    };
    eprintln!(
        "{name}: {} loaded in the FMU host (pid {}): step p99 {:.1} µs before arming",
        ctrl.path().display(),
        ctrl.host_id(),
        1e6 * ctrl.step_p99_s
    );
    cli::fly_controller(name, &path, cfg, ctrl, designed, args.option, vehicle)
}
