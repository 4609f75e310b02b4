//! `[controller] fmu` in a file: the path is the file's directory's, the parameters keep their
//! types (in name order), and the linked-core runner refuses the file.

mod common;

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

/// A 250 Hz file flying the packaged FMU with the discrete design given to the FMU.
const AT_250_HZ: &str = r#"
[controller]
fmu = "MixingAdaptiveController.fmu"
sample_period = 0.004
command_delay = 0.0
[controller.parameters]
design = 1
[loop]
mode = "lockstep"
[vehicle]
kind = "simulation"
"#;

#[test]
fn the_period_is_checked_against_the_design_the_fmu_flies() {
    let dir = temp_dir("fmu-config-250hz");
    let path = dir.join("adapter.toml");
    let packaged = common::packaged_fmu();
    std::fs::copy(&packaged, dir.join("MixingAdaptiveController.fmu")).unwrap();
    std::fs::write(&path, AT_250_HZ).unwrap();
    // The linked core's default design ("paper") is not what the FMU flies: no refusal.
    let valid = mac_adapter_fmu::read_config(&path).unwrap();
    let (cfg, _) = valid.into_fmu_parts();
    // The FMU takes the pair, and flies it.
    let (fmu, _) = mac_adapter_fmu::load(&cfg).unwrap();
    assert!(fmu.step_p99_s > 0.0);
    // The paper's gains at 250 Hz: the FMU refuses them itself, before arming.
    std::fs::write(&path, AT_250_HZ.replace("design = 1", "design = 0")).unwrap();
    let (cfg, _) = mac_adapter_fmu::read_config(&path)
        .unwrap()
        .into_fmu_parts();
    let e = match mac_adapter_fmu::load(&cfg) {
        Ok(_) => panic!("the FMU flew the paper's gains at 250 Hz"),
        Err(e) => e,
    };
    assert!(e.message.contains("sample_period"), "{e}");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn the_fmus_design_has_one_place() {
    let dir = temp_dir("fmu-config-one-place");
    let path = dir.join("adapter.toml");
    // The design in [controller] would design the linked core, which an FMU file does not fly.
    let twice = AT_250_HZ.replace(
        "command_delay = 0.0\n",
        "command_delay = 0.0\ndesign = \"discrete\"\n",
    );
    std::fs::write(&path, twice).unwrap();
    let e = mac_adapter_fmu::read_config(&path).unwrap_err();
    assert_eq!(e.field, "controller.design", "{e}");
    assert!(e.message.contains("[controller.parameters]"), "{e}");
    // So are the estimator's and the loops' tables.
    for table in [
        "[controller.estimator]\nlambda = 2.0\n",
        "[controller.yaw]\nr = 1.0\n",
    ] {
        std::fs::write(&path, format!("{AT_250_HZ}{table}")).unwrap();
        let e = mac_adapter_fmu::read_config(&path).unwrap_err();
        assert!(
            e.field == "controller.estimator" || e.field == "controller.yaw",
            "{e}"
        );
    }
    // A linked-core file keeps them: they are the core's design.
    std::fs::write(
        &path,
        "[controller]\nsample_period = 0.004\ndesign = \"discrete\"\n[loop]\nmode = \"lockstep\"\n[vehicle]\nkind = \"simulation\"\n",
    )
    .unwrap();
    let valid = mac_adapter::config_file::from_file(&path).unwrap();
    assert!(valid.into_parts().is_ok());
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn the_example_file_flies_the_packaged_fmu() {
    let _s = mac_test_support::adapter::serial();
    let example =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/paper-square.toml");
    let valid = mac_adapter_fmu::read_config(&example).unwrap();
    let (mut cfg, _) = valid.into_fmu_parts();
    let fmu = cfg.fmu.clone().unwrap();
    assert_eq!(
        fmu.path.canonicalize().unwrap(),
        common::packaged_fmu().canonicalize().unwrap()
    );
    assert_eq!(
        cfg.loop_timing.mode,
        mac_adapter_core::config::Clocking::Realtime
    );
    // Its settings, flown in lockstep for 2 s against mac-sim-vehicle's engine (a real-time
    // flight's outcome would depend on the machine's load).
    let dir = temp_dir("fmu-config-example");
    cfg.loop_timing.mode = mac_adapter_core::config::Clocking::Lockstep;
    cfg.loop_timing.flight_s = Some(2.0);
    cfg.realtime.fifo_priority = 0;
    cfg.realtime.lock_memory = false;
    cfg.log.path = Some(dir.join("example.csv"));
    cfg.vehicle.mavlink.local = "127.0.0.1:0".parse().unwrap();
    cfg.fmu.as_mut().unwrap().step_budget = common::TEST_BUDGET;
    let sim = mac_test_support::adapter::sim_config(mac_adapter_core::config::Clocking::Lockstep);
    let report = common::fly_fmu(&sim, &mut cfg).unwrap();
    println!("{report}");
    assert_eq!(report.failsafes, 0, "{report}");
    assert_eq!(report.flight_periods, 4000);
    std::fs::remove_dir_all(&dir).ok();
}
