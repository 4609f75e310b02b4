//! mac-sim-vehicle CONFIG.toml [--bind ADDR]
//! Serves the simulated quadrotor over MAVLink/UDP. Prints `listening on ADDR` first, then runs
//! until SIGINT/SIGTERM, the run limit, or the adapter going silent; prints its status at the end.

#![deny(rustdoc::broken_intra_doc_links)]

use mac_adapter::config_file::read_file;
use mac_adapter_sim::config::SimServerConfig;
use mac_adapter_sim::sim_server::SimServer;
use std::io::Write;
use std::process::ExitCode;
use std::sync::atomic::AtomicBool;
use std::sync::Arc;

const USAGE: &str = "Usage: mac-sim-vehicle CONFIG.toml [--bind ADDR]
Serves the simulated quadrotor over MAVLink/UDP until SIGINT/SIGTERM, the run limit, or the
adapter going silent.

  --bind ADDR   listen on ADDR (instead of the file's bind)
  -h, --help    print this help and exit";

fn main() -> ExitCode {
    let args = match mac_adapter::cli::parse(USAGE, "--bind") {
        Ok(a) => a,
        Err(code) => return code,
    };
    let path = args.config;
    let bind = args.option;
    let mut cfg: SimServerConfig = match read_file(&path) {
        Ok(c) => c,
        Err(e) => {
            eprintln!("mac-sim-vehicle: {}: {e}", path.display());
            return ExitCode::from(2);
        }
    };
    if let Some(b) = bind {
        match b.parse() {
            Ok(a) => cfg.bind = a,
            Err(e) => {
                eprintln!("mac-sim-vehicle: --bind {b}: {e}");
                return ExitCode::from(2);
            }
        }
    }
    let server = match SimServer::new(&cfg) {
        Ok(s) => s,
        Err(e) => {
            eprintln!("mac-sim-vehicle: {}: {e}", path.display());
            return ExitCode::from(2);
        }
    };
    let stop = Arc::new(AtomicBool::new(false));
    for sig in [signal_hook::consts::SIGINT, signal_hook::consts::SIGTERM] {
        if signal_hook::flag::register(sig, stop.clone()).is_err() {
            return ExitCode::FAILURE;
        }
    }
    println!("listening on {}", server.local_addr());
    let _ = std::io::stdout().flush();
    let (why, st) = server.run(&stop);
    println!("stopped: {why:?}");
    println!("{st:?}");
    ExitCode::SUCCESS
}
