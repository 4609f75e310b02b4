//! The in-process vehicle's physics, read from the adapter file's `[vehicle.simulation]`:
//! its errors name the field under `vehicle.simulation`, and its defaults hold the vehicle on
//! its stand until armed.

use mac_adapter::AdapterConfig;
use mac_adapter_sim::config::SimPhysics;

fn physics(toml: &str) -> Result<SimPhysics, mac_adapter_core::config::FieldError> {
    let valid = AdapterConfig::from_toml(&format!("[loop]\nmode = \"lockstep\"\n{toml}")).unwrap();
    SimPhysics::from_adapter(valid.config())
}

#[test]
fn plant_errors_pass_the_core_field_through() {
    let e =
        physics("[vehicle]\nkind = \"simulation\"\n[vehicle.simulation.plant.vehicle]\nm = 0.0\n")
            .unwrap_err();
    assert_eq!(e.field, "vehicle.simulation.plant.vehicle.m");
}

#[test]
fn unknown_keys_are_named_with_their_path() {
    let e = physics(
        "[vehicle]\nkind = \"simulation\"\n[vehicle.simulation]\nplant_bakend = \"core\"\n",
    )
    .unwrap_err();
    assert_eq!(e.field, "vehicle.simulation.plant_bakend");
}

#[test]
fn the_defaults_hold_the_vehicle_until_armed() {
    let p = physics("[vehicle]\nkind = \"simulation\"\n").unwrap();
    assert!(p.hold_until_armed.0);
}

#[test]
fn the_shipped_in_process_example_reads() {
    let p =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/adapter-inprocess.toml");
    let valid = mac_adapter::config_file::from_file(&p).unwrap();
    SimPhysics::from_adapter(valid.config()).unwrap();
}
