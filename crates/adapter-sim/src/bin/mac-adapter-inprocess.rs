//! mac-adapter-inprocess CONFIG.toml [--log PATH]
//! mac-adapter's loop with the simulated vehicle in the same process (`vehicle.kind =
//! "simulation"`: no sockets, deterministic); any other kind is flown as mac-adapter flies it.

#![deny(rustdoc::broken_intra_doc_links)]

use mac_adapter_core::config::VehicleKind;
use mac_adapter_sim::config::SimPhysics;
use mac_adapter_sim::sim_vehicle::SimVehicle;

fn main() -> std::process::ExitCode {
    mac_adapter::cli::adapter_main("mac-adapter-inprocess", |cfg| match cfg.vehicle.kind {
        VehicleKind::Simulation => Ok(Box::new(SimVehicle::new(
            &SimPhysics::from_adapter(cfg)?,
            cfg.sample_period(),
        ))),
        _ => mac_adapter::cli::flight_vehicle(cfg),
    })
}
