//! Configuration errors name their field by dotted path; core errors keep the core's names.

use mac_adapter::config::{AdapterConfig, SimServerConfig};

fn field(toml: &str) -> (String, String) {
    let e = AdapterConfig::from_toml(toml).unwrap_err();
    (e.field, e.message)
}

#[test]
fn unknown_fields_are_named_with_their_path() {
    let (f, m) = field("[loop]\nratee = 5\n");
    assert_eq!(f, "loop.ratee", "{m}");
    assert!(m.contains("unknown field `ratee`"), "{m}");
    assert_eq!(field("[controller]\nfoo = 1\n").0, "controller.foo");
    assert_eq!(
        field("[vehicle.mavlink]\nremote_port = 1\n").0,
        "vehicle.mavlink.remote_port"
    );
    assert_eq!(field("typo = 1\n").0, "typo");
}

#[test]
fn wrong_types_and_values_are_named() {
    assert_eq!(
        field("[safety]\nstale_after_periods = -3\n").0,
        "safety.stale_after_periods"
    );
    assert_eq!(field("[loop]\nmode = \"fast\"\n").0, "loop.mode");
    assert_eq!(
        field("[vehicle.mavlink]\nremote = \"nowhere\"\n").0,
        "vehicle.mavlink.remote"
    );
    assert_eq!(
        field("[safety]\nstale_after_periods = 0\n").0,
        "safety.stale_after_periods"
    );
    assert_eq!(field("[log]\nqueue_capacity = 1\n").0, "log.queue_capacity");
    assert_eq!(
        field("[realtime]\nfifo_priority = 120\n").0,
        "realtime.fifo_priority"
    );
    assert_eq!(
        field("[safety]\ndescend_pwm_fraction = 100.0\n").0,
        "safety.descend_pwm_fraction"
    );
}

#[test]
fn bad_rate_is_named() {
    let (f, m) = field("[loop]\nrate_hz = 1000\n");
    assert_eq!(f, "loop.rate_hz");
    assert!(m.contains("0.0005"), "{m}");
    assert_eq!(field("[loop]\nrate_hz = 0\n").0, "loop.rate_hz");
    assert!(AdapterConfig::from_toml("[loop]\nrate_hz = 2000\n").is_ok());
}

#[test]
fn controller_errors_pass_the_core_field_through() {
    let (f, m) = field("[controller]\nsample_period = 0.002\n");
    assert_eq!(f, "controller.sample_period");
    assert!(m.contains("unstable"), "{m}");
    assert_eq!(
        field("[controller.vehicle]\njx = -1.0\n").0,
        "controller.vehicle.jx"
    );
    assert_eq!(
        field("[controller.estimator]\nalpha_hat0 = 80.0\n").0,
        "controller.estimator.alpha_hat0"
    );
    let (f, _) =
        field("[vehicle]\nkind = \"simulation\"\n[vehicle.simulation.plant.vehicle]\nm = 0.0\n");
    assert_eq!(f, "vehicle.simulation.plant.vehicle.m");
}

#[test]
fn sim_vehicle_errors_are_named() {
    let e = SimServerConfig::from_toml("[faults]\nloss_rate = 2.0\n").unwrap_err();
    assert_eq!(e.field, "faults.loss_rate");
    let e = SimServerConfig::from_toml("[faults]\nstal_start_s = 1.0\n").unwrap_err();
    assert_eq!(e.field, "faults.stal_start_s");
    let e = SimServerConfig::from_toml("sample_period = -1.0\n").unwrap_err();
    assert_eq!(e.field, "sample_period");
}

#[test]
fn shipped_examples_are_valid() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("examples");
    let mut n = 0;
    for entry in std::fs::read_dir(&dir).unwrap() {
        let p = entry.unwrap().path();
        if p.extension().is_some_and(|e| e == "toml") {
            let text = std::fs::read_to_string(&p).unwrap();
            let name = p.file_name().unwrap().to_string_lossy().to_string();
            if name.starts_with("sim-vehicle") {
                SimServerConfig::from_toml(&text).unwrap_or_else(|e| panic!("{name}: {e}"));
            } else {
                AdapterConfig::from_toml(&text).unwrap_or_else(|e| panic!("{name}: {e}"));
            }
            n += 1;
        }
    }
    assert!(n >= 3);
}

#[test]
fn the_binary_reports_the_field_and_exits_2() {
    let dir = std::env::temp_dir().join(format!("mac-cfg-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join("bad.toml");
    std::fs::write(&p, "[loop]\nrate_hz = 500\n").unwrap();
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_mac-adapter"))
        .arg(&p)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("loop.rate_hz"), "{err}");
    std::fs::remove_dir_all(&dir).ok();
}
