//! Configuration errors name their field by dotted path; core errors keep the core's names.

use mac_adapter_core::config::AdapterConfig;
use mac_adapter_sim::config::SimServerConfig;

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
    assert!(AdapterConfig::from_toml(
        "[loop]\nmode = \"realtime\"\nrate_hz = 2000\n[vehicle]\nkind = \"simulation\"\n"
    )
    .is_ok());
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
    // The adapter's examples and the simulated vehicle's (crate mac-adapter-sim).
    let here = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let dirs = [here.join("examples"), here.join("../adapter-sim/examples")];
    let mut n = 0;
    for entry in dirs.iter().flat_map(|d| std::fs::read_dir(d).unwrap()) {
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
    assert!(n >= 4);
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

#[test]
fn an_empty_file_is_refused_naming_a_required_key() {
    let (f, m) = field("");
    assert_eq!(f, "loop.mode", "{m}");
    assert!(m.contains("required"), "{m}");
    let (f, _) = field("[loop]\nmode = \"lockstep\"\n");
    assert_eq!(f, "vehicle.kind");
    let (f, _) = field("[loop]\nmode = \"lockstep\"\n[vehicle]\nkind = \"mavlink\"\n");
    assert_eq!(f, "vehicle.mavlink.remote");
}

#[test]
fn toml_syntax_errors_keep_line_and_column() {
    let (_, m) = field("[loop]\nmode = \"lockstep\"\nmax_run_s = = 3\n");
    assert!(m.contains("line 3, column"), "{m}");
    let (f, m) = field("[safety]\n\nstale_after_periods = \"many\"\n");
    assert_eq!(f, "safety.stale_after_periods");
    assert!(m.contains("line 3, column 23"), "{m}");
}

#[test]
fn a_huge_log_queue_is_refused_before_allocating() {
    let (f, m) = field("[log]\nqueue_capacity = 100000000000\n");
    assert_eq!(f, "log.queue_capacity", "{m}");
    assert!(m.contains("262144"), "{m}");
}

fn run_binary(dir: &std::path::Path, toml: &str) -> (Option<i32>, String) {
    let p = dir.join("adapter.toml");
    std::fs::write(&p, toml).unwrap();
    let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_mac-adapter"))
        .arg(&p)
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    // A refused file ends at once; a run that starts is a failure of this test: bound it.
    let t0 = std::time::Instant::now();
    while child.try_wait().unwrap().is_none() {
        if t0.elapsed() > std::time::Duration::from_secs(10) {
            child.kill().ok();
        }
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    let out = child.wait_with_output().unwrap();
    (
        out.status.code(),
        String::from_utf8_lossy(&out.stderr).to_string(),
    )
}

const BASE: &str = "[loop]\nmode = \"lockstep\"\nmax_run_s = 0.01\n\
    [realtime]\nfifo_priority = 0\nlock_memory = false\n[vehicle]\nkind = \"mavlink\"\n";

#[test]
fn a_port_in_use_or_a_bad_local_address_names_the_field_and_the_address() {
    let dir = std::env::temp_dir().join(format!("mac-cfg-bind-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let taken = std::net::UdpSocket::bind("127.0.0.1:0").unwrap();
    let addr = taken.local_addr().unwrap();
    let (code, err) = run_binary(
        &dir,
        &format!("{BASE}[vehicle.mavlink]\nlocal = \"{addr}\"\nremote = \"127.0.0.1:9\"\n"),
    );
    assert_eq!(code, Some(2), "{err}");
    assert!(
        err.contains("vehicle.mavlink.local") && err.contains(&addr.to_string()),
        "{err}"
    );
    // 192.0.2.1 (TEST-NET-1) is not an address of this machine.
    let (code, err) = run_binary(
        &dir,
        &format!(
            "{BASE}[vehicle.mavlink]\nlocal = \"192.0.2.1:14550\"\nremote = \"127.0.0.1:9\"\n"
        ),
    );
    assert_eq!(code, Some(2), "{err}");
    assert!(
        err.contains("vehicle.mavlink.local") && err.contains("192.0.2.1:14550"),
        "{err}"
    );
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn a_missing_log_directory_names_the_path() {
    let dir = std::env::temp_dir().join(format!("mac-cfg-log-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let missing = dir.join("no-such-dir").join("flight.csv");
    let (code, err) = run_binary(
        &dir,
        &format!(
            "{BASE}[vehicle.mavlink]\nremote = \"127.0.0.1:9\"\n[log]\npath = \"{}\"\n",
            missing.display()
        ),
    );
    assert_eq!(code, Some(2), "{err}");
    assert!(
        err.contains("log.path") && err.contains("no-such-dir"),
        "{err}"
    );
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn the_flight_binary_refuses_the_in_process_simulation_naming_the_other_binary() {
    let dir = std::env::temp_dir().join(format!("mac-cfg-sim-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let (code, err) = run_binary(
        &dir,
        "[loop]\nmode = \"lockstep\"\nmax_run_s = 0.01\n[vehicle]\nkind = \"simulation\"\n",
    );
    assert_eq!(code, Some(2), "{err}");
    assert!(
        err.contains("vehicle.kind") && err.contains("mac-adapter-inprocess"),
        "{err}"
    );
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn the_binary_refuses_a_serial_line_too_slow_for_the_stream_before_opening_it() {
    let dir = std::env::temp_dir().join(format!("mac-cfg-serial-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let (code, err) = run_binary(
        &dir,
        "[loop]\nmode = \"realtime\"\n[vehicle]\nkind = \"serial\"\n\
         [vehicle.serial]\ndevice = \"/nonexistent/tty\"\nbaud = 921600\n",
    );
    assert_eq!(code, Some(2), "{err}");
    // The refusal is the bandwidth's, not a failed open of the (missing) device.
    assert!(
        err.contains("vehicle.serial.baud") && err.contains("ODOMETRY 245 B at 2000 Hz"),
        "{err}"
    );
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn the_example_file_with_operators_parses() {
    let p = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/adapter.toml");
    let valid = mac_adapter::config_file::from_file(&p).unwrap();
    let c = valid.config();
    let a = &c.vehicle.mavlink.authority;
    assert_eq!(
        (a.operators[0].system, a.operators[0].component, a.autopilot),
        (255, 190, true)
    );
    assert!(c.vehicle.mavlink.signing.is_none());
}

#[test]
fn authority_and_signing_errors_are_named() {
    let m = "[loop]\nmode = \"lockstep\"\n[vehicle]\nkind = \"mavlink\"\n[vehicle.mavlink]\nremote = \"127.0.0.1:9\"\n";
    assert_eq!(
        field(&format!(
            "{m}[vehicle.mavlink.authority]\noperators = [{{ system = 0, component = 190 }}]\n"
        ))
        .0,
        "vehicle.mavlink.authority.operators[0]"
    );
    assert_eq!(
        field(&format!(
            "{m}[vehicle.mavlink.authority]\noperators = [{{ system = 255 }}]\n"
        ))
        .0,
        "vehicle.mavlink.authority.operators[0]"
    );
    assert_eq!(
        field(&format!("{m}[vehicle.mavlink.signing]\nlink_id = 1\n")).0,
        "vehicle.mavlink.signing"
    );
    assert_eq!(
        field(&format!(
            "{m}[vehicle.mavlink.signing]\nkey_file = \"k\"\nlinkid = 1\n"
        ))
        .0,
        "vehicle.mavlink.signing.linkid"
    );
}

#[test]
fn a_missing_or_open_key_file_stops_the_binary_naming_the_field() {
    let dir = std::env::temp_dir().join(format!("mac-cfg-key-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let key = dir.join("key");
    let toml = format!(
        "{BASE}[vehicle.mavlink]\nremote = \"127.0.0.1:9\"\n[vehicle.mavlink.signing]\nkey_file = \"{}\"\n",
        key.display()
    );
    let (code, err) = run_binary(&dir, &toml);
    assert_eq!(code, Some(2), "{err}");
    assert!(err.contains("vehicle.mavlink.signing.key_file"), "{err}");
    std::fs::write(&key, [1u8; 32]).unwrap();
    use std::os::unix::fs::PermissionsExt;
    std::fs::set_permissions(&key, std::fs::Permissions::from_mode(0o604)).unwrap();
    let (code, err) = run_binary(&dir, &toml);
    assert_eq!(code, Some(2), "{err}");
    assert!(err.contains("chmod 600"), "{err}");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn the_estimator_is_chosen_in_the_controller_section() {
    use mixing_adaptive::config::EstimatorMethod;
    let toml = "[loop]\nmode = \"realtime\"\nrate_hz = 2000\n[vehicle]\nkind = \"simulation\"\n\
                [controller.estimator]\nmethod = \"instrumental_variable\"\n";
    let (config, controller, _) = AdapterConfig::from_toml(toml)
        .unwrap()
        .into_parts()
        .unwrap();
    assert_eq!(
        config.controller.estimator.method,
        EstimatorMethod::InstrumentalVariable
    );
    let (pitch, roll) = controller.estimators();
    for est in [pitch, roll] {
        assert_eq!(est.params().method, EstimatorMethod::InstrumentalVariable);
    }
    let (f, m) = field("[controller.estimator]\nmethod = \"kalman\"\n");
    assert_eq!(f, "controller.estimator.method", "{m}");
    assert!(m.contains("least_squares"), "{m}");
}
