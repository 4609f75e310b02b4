//! The mac-sim-vehicle binary serves a lockstep flight to the adapter and stops by itself when
//! the adapter goes silent.

use mac_adapter_core::config::Clocking;
use mac_test_support::adapter::*;
use std::io::{BufRead, BufReader, Read};
use std::process::{Command, Stdio};
use std::sync::atomic::AtomicBool;
use std::time::{Duration, Instant};
use vehicle_mavlink::protocol::mavlink_vehicle::MavlinkVehicle;

#[test]
fn sim_vehicle_binary_flies_lockstep_and_exits_when_idle() {
    let dir = temp_dir("bin");
    let sim_cfg = dir.join("sim.toml");
    std::fs::write(
        &sim_cfg,
        "bind = \"127.0.0.1:0\"\nmode = \"lockstep\"\nidle_timeout_s = 0.5\nmax_run_s = 60.0\n",
    )
    .unwrap();
    let mut sim = Command::new(env!("CARGO_BIN_EXE_mac-sim-vehicle"))
        .arg(&sim_cfg)
        .stdout(Stdio::piped())
        .spawn()
        .unwrap();
    let mut out = BufReader::new(sim.stdout.take().unwrap());
    let mut first = String::new();
    out.read_line(&mut first).unwrap();
    let addr = first
        .trim()
        .strip_prefix("listening on ")
        .unwrap()
        .parse()
        .unwrap();

    let mut cfg = adapter_config(Clocking::Lockstep, &dir.join("log.csv"));
    cfg.vehicle.mavlink.remote = addr;
    cfg.loop_timing.flight_s = Some(2.0);
    let r = mac_adapter::run(
        &cfg,
        MavlinkVehicle::new(&cfg.vehicle.mavlink),
        &AtomicBool::new(false),
        |_| {},
    )
    .unwrap();
    assert_eq!(r.flight_periods, 4000);
    assert_eq!(r.failsafes, 0);

    let t0 = Instant::now();
    let status = loop {
        if let Some(s) = sim.try_wait().unwrap() {
            break s;
        }
        assert!(
            t0.elapsed() < Duration::from_secs(10),
            "sim vehicle did not stop"
        );
        std::thread::sleep(Duration::from_millis(20));
    };
    assert!(status.success());
    let mut rest = String::new();
    out.read_to_string(&mut rest).unwrap();
    assert!(rest.contains("stopped: Idle"), "{rest}");
    assert!(
        rest.contains("last_command: [0.0, 0.0, 0.0, 0.0]"),
        "{rest}"
    );
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn inprocess_binary_flies_the_simulated_vehicle_of_the_file() {
    let dir = temp_dir("bin-inprocess");
    let cfg = dir.join("adapter.toml");
    std::fs::write(
        &cfg,
        "[controller]\nreference = \"paper_square\"\n[vehicle]\nkind = \"simulation\"\n\
         [loop]\nmode = \"lockstep\"\nflight_s = 1.0\n[safety]\narm_after_healthy_s = 0.05\n",
    )
    .unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_mac-adapter-inprocess"))
        .arg(&cfg)
        .output()
        .unwrap();
    let report = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{report}\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(report.contains("stopped by FlightDone"), "{report}");
    assert!(report.contains("2000 flying"), "{report}");
    std::fs::remove_dir_all(&dir).ok();
}
