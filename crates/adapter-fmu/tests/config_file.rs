//! `[controller] fmu` in a file: the path is the file's directory's, the parameters keep their
//! types (in name order), and the linked-core runner refuses the file.

use mac_adapter_core::config::{ParameterValue, VehicleKind};
use mac_test_support::adapter::temp_dir;
use std::sync::atomic::AtomicBool;

const FILE: &str = r#"
[controller]
fmu = "controllers/Pd.fmu"
fmu_step_budget = 0.25
[controller.parameters]
hover = 0.3
adaptive = false
[loop]
mode = "lockstep"
[vehicle]
kind = "simulation"
"#;

#[test]
fn the_fmu_path_is_relative_to_the_files_directory() {
    let dir = temp_dir("fmu-config");
    let path = dir.join("adapter.toml");
    std::fs::write(&path, FILE).unwrap();
    let valid = mac_adapter_fmu::read_config(&path).unwrap();
    let fmu = valid.config().fmu.clone().unwrap();
    assert_eq!(fmu.path, dir.join("controllers/Pd.fmu"));
    assert_eq!(fmu.step_budget, 0.25);
    assert_eq!(
        fmu.parameters,
        vec![
            ("adaptive".to_string(), ParameterValue::Boolean(false)),
            ("hover".to_string(), ParameterValue::Real(0.3)),
        ]
    );
    // The rest of [controller] is the core's as before.
    assert_eq!(valid.config().vehicle.kind, VehicleKind::Simulation);
    // A file that names no FMU is mac-adapter's.
    std::fs::write(
        &path,
        "[loop]\nmode = \"lockstep\"\n[vehicle]\nkind = \"simulation\"\n",
    )
    .unwrap();
    let e = mac_adapter_fmu::read_config(&path).unwrap_err();
    assert_eq!(e.field, "controller.fmu");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn the_linked_core_runner_refuses_a_file_with_an_fmu() {
    let valid = mac_adapter_core::config::AdapterConfig::from_toml(FILE).unwrap();
    let v = mac_adapter_sim::sim_vehicle::SimVehicle::new(
        &Default::default(),
        valid.config().sample_period(),
    );
    let stop = AtomicBool::new(false);
    let rearm = AtomicBool::new(false);
    let e = mac_adapter::flight_loop::run_valid(valid, v, &stop, &rearm, |_| {}).unwrap_err();
    assert!(
        e.to_string().contains("controller.fmu") && e.to_string().contains("mac-adapter-fmu"),
        "{e}"
    );
}
