//! mac-adapter CONFIG.toml [--log PATH]
//! Runs the mixing adaptive controller against the configured vehicle until SIGINT/SIGTERM,
//! the configured flight time, or the run limit; prints the run report on stdout.
//! SIGUSR1 is the operator's re-arm: after a disarm (by the vehicle, the GCS, or a refused
//! arm) the motors stay off until it comes (or a GCS COMMAND_LONG arm to the adapter).
//! Exit status: 0 done, 1 stopped by an error (after the shutdown), 2 configuration error.

#![deny(rustdoc::broken_intra_doc_links)]

fn main() -> std::process::ExitCode {
    mac_adapter::cli::adapter_main("mac-adapter", mac_adapter::cli::flight_vehicle)
}
