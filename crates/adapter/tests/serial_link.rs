//! MAVLink over a serial port, on a pseudo-terminal pair: the simulated vehicle holds the master
//! end, the adapter opens the slave's device path (termios and baud through the serialport
//! crate) and flies with garbage between frames and frames written in two parts; and the
//! start-up bandwidth check refuses a line too slow for the configured stream.

use mac_adapter_core::config::bandwidth;
use mac_adapter_core::config::{AdapterConfig, Clocking, MeasurementSource, VehicleKind};
use mac_adapter_sim::config::SimMessage;
use mac_adapter_sim::sim_server::SimServer;
use mac_test_support::adapter::*;
use serialport::{SerialPort, TTYPort};
use std::sync::atomic::AtomicBool;
use vehicle_mavlink::protocol::mavlink_vehicle::MavlinkVehicle;
use vehicle_mavlink::transport::serial::SerialLink;
use vehicle_mavlink::transport::Transport;

#[test]
fn a_lockstep_flight_over_a_pty_survives_garbage_and_split_frames() {
    let dir = temp_dir("serial-flight");
    let (master, slave) = TTYPort::pair().expect("no pseudo-terminal pair");
    // The slave stays open here (so the master never sees a hang-up); pair() neither locks it
    // nor sets TIOCEXCL, so the adapter opens it by its path (exclusively) like a real device.
    let device = slave.name().expect("the slave end has a path");

    let mut sim = sim_config(Clocking::Lockstep);
    sim.message = SimMessage::HilStateQuaternion;
    sim.faults.seed = 7;
    sim.faults.garbage_rate = 0.05;
    sim.faults.garbage_max_bytes = 16;
    sim.faults.split_rate = 0.05;
    let link = SerialLink::from_port(master, sim.system_id, sim.component_id).unwrap();
    let running = RunningSim::serve(SimServer::over(&sim, Transport::Serial(link)).unwrap());

    let mut cfg = adapter_config(Clocking::Lockstep, &dir.join("log.csv"));
    cfg.vehicle.kind = VehicleKind::Serial;
    cfg.vehicle.mavlink.source = MeasurementSource::HilStateQuaternion;
    cfg.vehicle.serial.device = device;
    // 2 kHz HIL_STATE_QUATERNION (76 B) is 1.52 Mbit/s: 38 % of 4 Mbaud.
    cfg.vehicle.serial.baud = 4_000_000;
    cfg.loop_timing.flight_s = Some(3.0);
    cfg.validate().unwrap();
    let report = mac_adapter::run(
        &cfg,
        MavlinkVehicle::serial(&cfg.vehicle.mavlink, &cfg.vehicle.serial),
        &AtomicBool::new(false),
        |_| {},
    )
    .unwrap();
    let (_, status) = running.finish();
    println!("{report}\n{status:?}");
    assert_eq!(report.flight_periods, 6000);
    assert_eq!(report.failsafes, 0);
    let f = status.faults;
    assert!(f.garbage_bytes > 100 && f.split_frames > 100, "{f:?}");
    // Every garbage byte the adapter read was skipped (none is 0xFD, so none looks like a frame
    // start) and no frame was lost to it or to the splits. Only the garbage in front of the
    // last few frames, which the vehicle sends after the adapter's final read (the answers to
    // the shutdown's commands: a sample, an ACK, a heartbeat), is never read.
    let skipped = report.link.link.skipped_bytes;
    assert!(
        skipped <= f.garbage_bytes,
        "{skipped} > {}",
        f.garbage_bytes
    );
    assert!(
        f.garbage_bytes - skipped <= 4 * sim.faults.garbage_max_bytes as u64,
        "skipped {skipped} of {} garbage bytes",
        f.garbage_bytes
    );
    assert_eq!(report.link.link.corrupt, 0);
    // The vehicle saw the last command as motors off and was disarmed.
    assert_eq!(status.last_command, [0.0; 4]);
    assert!(!status.armed);
    drop(slave);
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn a_signed_lockstep_flight_over_a_pty_verifies_every_frame_both_ways() {
    use mac_adapter_core::config::SigningConfig;
    use std::os::unix::fs::PermissionsExt;
    use vehicle_mavlink::protocol::signing::{wall_timestamp, Signing};
    let dir = temp_dir("serial-signed");
    let key = [0x5Au8; 32];
    let key_file = dir.join("signing.key");
    std::fs::write(&key_file, key).unwrap();
    std::fs::set_permissions(&key_file, std::fs::Permissions::from_mode(0o600)).unwrap();
    let (master, slave) = TTYPort::pair().expect("no pseudo-terminal pair");
    let device = slave.name().expect("the slave end has a path");

    // The simulated vehicle signs with the same key and drops frames that do not verify.
    let mut sim = sim_config(Clocking::Lockstep);
    sim.message = SimMessage::HilStateQuaternion;
    sim.faults.seed = 11;
    sim.faults.garbage_rate = 0.05;
    sim.faults.garbage_max_bytes = 16;
    sim.faults.split_rate = 0.05;
    let mut link = SerialLink::from_port(master, sim.system_id, sim.component_id).unwrap();
    link.set_signing(Signing::new(key, 1, wall_timestamp(), dir.join("sim.ts")));
    let running = RunningSim::serve(SimServer::over(&sim, Transport::Serial(link)).unwrap());

    let mut cfg = adapter_config(Clocking::Lockstep, &dir.join("log.csv"));
    cfg.vehicle.kind = VehicleKind::Serial;
    cfg.vehicle.mavlink.source = MeasurementSource::HilStateQuaternion;
    cfg.vehicle.mavlink.signing = Some(SigningConfig {
        key_file: key_file.clone(),
        link_id: 0,
        accept_unsigned_telemetry: false,
        timestamp_file: None,
    });
    cfg.vehicle.serial.device = device;
    cfg.vehicle.serial.baud = 4_000_000;
    cfg.loop_timing.flight_s = Some(2.0);
    cfg.validate().unwrap();
    let report = mac_adapter::run(
        &cfg,
        MavlinkVehicle::serial(&cfg.vehicle.mavlink, &cfg.vehicle.serial),
        &AtomicBool::new(false),
        |_| {},
    )
    .unwrap();
    let (_, status) = running.finish();
    println!("{report}\n{status:?}");
    // Every state sample was signed and verified (unsigned state would not be flown on).
    assert_eq!(report.flight_periods, 4000);
    assert_eq!(report.failsafes, 0);
    assert_eq!(
        (report.link.unsigned, report.link.link.bad_signatures),
        (0, 0)
    );
    assert_eq!(report.link.link.corrupt, 0);
    // And the vehicle took the adapter's signed commands: armed, flown, and disarmed at the end.
    assert_eq!(status.last_command, [0.0; 4]);
    assert!(!status.armed);
    let kept = std::fs::read_to_string(dir.join("signing.key.timestamp")).unwrap();
    assert!(
        kept.contains("ended\n") && kept.contains("stream 1 "),
        "{kept}"
    );
    drop(slave);
    std::fs::remove_dir_all(&dir).ok();
}

const SERIAL: &str = "[loop]\nmode = \"realtime\"\n[vehicle]\nkind = \"serial\"\n\
                      [vehicle.serial]\ndevice = \"/dev/ttyUSB0\"\n";

#[test]
fn two_kilohertz_odometry_does_not_fit_921600_baud_and_the_refusal_has_the_numbers() {
    let e = AdapterConfig::from_toml(&format!("{SERIAL}baud = 921600\n")).unwrap_err();
    assert_eq!(e.field, "vehicle.serial.baud", "{e}");
    // Inbound: 2000 Hz × 245 B × 10 bit/B + 1 Hz × 21 B × 10 bit/B = 4 900 210 bit/s,
    // 4 900 210 / 921 600 = 531.7 %. At 80 %: (737 280 − 210) / 2450 = 300.8 → 300 Hz;
    // 4 900 210 / 0.8 = 6 125 262.5 → 6 125 263 baud.
    for part in [
        "vehicle → adapter",
        "ODOMETRY 245 B at 2000 Hz",
        "4900210 bit/s",
        "531.7 %",
        "≤ 300 Hz",
        "≥ 6125263 baud",
    ] {
        assert!(e.message.contains(part), "{part:?} not in: {}", e.message);
    }
}

#[test]
fn the_bandwidth_check_passes_a_stream_that_fits_and_counts_the_outbound_side() {
    // The check alone (the paper's gains are refused at 250 Hz by the controller's own check).
    let mut c = AdapterConfig::default();
    c.vehicle.kind = VehicleKind::Serial;
    c.vehicle.serial.baud = 921_600;
    c.controller.sample_period = 0.004;
    // 250 Hz: 250 × 245 × 10 + 210 = 612 710 bit/s = 66.5 % of 921 600: fits under 80 %.
    bandwidth::check(&c).unwrap();
    c.vehicle.serial.max_load = 0.6;
    let e = bandwidth::check(&c).unwrap_err();
    assert!(e.message.contains("66.5 %"), "{e}");
    // HIL_STATE_QUATERNION in (76 B) fits 1 Mbaud at 1 kHz (760 210 bit/s = 76.0 %), but the
    // actuator stream out (93 B: 930 000 + our 1 Hz heartbeat 210 = 93.0 %) does not.
    c.vehicle.serial.max_load = 0.8;
    c.vehicle.serial.baud = 1_000_000;
    c.vehicle.mavlink.source = MeasurementSource::HilStateQuaternion;
    c.controller.sample_period = 0.001;
    let e = bandwidth::check(&c).unwrap_err();
    assert!(e.message.contains("adapter → vehicle"), "{e}");
    assert!(e.message.contains("93.0 %"), "{e}");
}
