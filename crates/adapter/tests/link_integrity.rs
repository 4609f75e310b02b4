//! Measurements and signatures another node cannot steer. A relay between the adapter and the
//! simulated vehicle (lockstep, answering TIMESYNC 12 ms late) adds, before every sample, a
//! TIMESYNC from the vehicle's address and ids addressed to 255/190 that carries the current
//! vehicle time: another node's exchange as a router on the vehicle forwards it. The adapter
//! must still measure 12 ms and design for 3 samples, and count what it refused. A peer that
//! holds the key and signs one frame at the end of the 48 bits must not drag the adapter's
//! signature timestamps past them.

use mac_adapter::flight_loop::StopReason;
use mac_adapter::AdapterConfig;
use mac_adapter_core::config::{Clocking, SigningConfig};
use mac_adapter_core::vehicle::Vehicle;
use mac_adapter_sim::config::SimServerConfig;
use mac_test_support::adapter::*;
use mavlink::dialects::common::{MavMessage, HEARTBEAT_DATA, TIMESYNC_DATA};
use mavlink::MavHeader;
use std::net::SocketAddr;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::Arc;
use std::time::Duration;
use vehicle_mavlink::protocol::mavlink_vehicle::MavlinkVehicle;
use vehicle_mavlink::protocol::signing::{Signing, MAX_TIMESTAMP};
use vehicle_mavlink::transport::udp::{decode, encode, MavSocket, Received};

const RATE_HZ: f64 = 250.0;
const DELAY_S: f64 = 0.012;

fn delayed_vehicle() -> SimServerConfig {
    let mut s = sim_config(Clocking::Lockstep);
    s.sample_period = 1.0 / RATE_HZ;
    s.physics.plant.command_delay = DELAY_S;
    s
}

fn adapter(name: &str) -> AdapterConfig {
    let dir = temp_dir(name);
    let mut c = adapter_config(Clocking::Lockstep, &dir.join("log.csv"));
    c.controller.sample_period = 1.0 / RATE_HZ;
    c.controller.design = mixing_adaptive::config::GainDesign::Discrete;
    c.controller.command_delay = mixing_adaptive::config::CommandDelay::Auto;
    c.safety.arm_after_healthy_s = AdapterConfig::default().safety.arm_after_healthy_s;
    c.loop_timing.flight_s = Some(2.0);
    c
}

/// The time_usec of a sample from the vehicle, if `msg` is one.
fn sample_time_usec(msg: &MavMessage) -> Option<u64> {
    match msg {
        MavMessage::ODOMETRY(o) => Some(o.time_usec),
        MavMessage::HIL_STATE_QUATERNION(h) => Some(h.time_usec),
        _ => None,
    }
}

/// A UDP relay between the adapter and the vehicle that puts `forge(sample time)` ahead of
/// every sample the vehicle sends.
struct Relay {
    addr: SocketAddr,
    stop: Arc<AtomicBool>,
    forged: Arc<AtomicU64>,
    handle: std::thread::JoinHandle<()>,
}

impl Relay {
    fn start(vehicle: SocketAddr, forge: fn(u64) -> MavMessage) -> Self {
        let socket = UdpSocket::bind("127.0.0.1:0").unwrap();
        socket
            .set_read_timeout(Some(Duration::from_millis(5)))
            .unwrap();
        let addr = socket.local_addr().unwrap();
        let stop = Arc::new(AtomicBool::new(false));
        let forged = Arc::new(AtomicU64::new(0));
        let (stop2, forged2) = (stop.clone(), forged.clone());
        let handle = std::thread::spawn(move || {
            let mut adapter: Option<SocketAddr> = None;
            let mut buf = [0u8; 512];
            let mut sequence = 0u8;
            while !stop2.load(Ordering::Relaxed) {
                let Ok((n, from)) = socket.recv_from(&mut buf) else {
                    continue;
                };
                if from != vehicle {
                    adapter = Some(from);
                    let _ = socket.send_to(&buf[..n], vehicle);
                    continue;
                }
                let Some(to) = adapter else { continue };
                if let Some(t) = decode(&buf[..n])
                    .ok()
                    .and_then(|(_, m)| sample_time_usec(&m))
                {
                    let mut out = [0u8; 280];
                    let header = MavHeader {
                        system_id: 1,
                        component_id: 1,
                        sequence,
                    };
                    sequence = sequence.wrapping_add(1);
                    let len = encode(&mut out, header, &forge(t));
                    let _ = socket.send_to(&out[..len], to);
                    forged2.fetch_add(1, Ordering::Relaxed);
                }
                let _ = socket.send_to(&buf[..n], to);
            }
        });
        Relay {
            addr,
            stop,
            forged,
            handle,
        }
    }

    fn finish(self) -> u64 {
        self.stop.store(true, Ordering::Relaxed);
        self.handle.join().unwrap();
        self.forged.load(Ordering::Relaxed)
    }
}

/// Another node's TIMESYNC answer, forwarded by the vehicle: to the GCS, at the vehicle's time.
fn answer_to_the_gcs(time_usec: u64) -> MavMessage {
    let now_ns = (time_usec * 1000) as i64;
    MavMessage::TIMESYNC(TIMESYNC_DATA {
        tc1: now_ns.max(1),
        ts1: now_ns,
        target_system: 255,
        target_component: 190,
    })
}

/// The same, broadcast: addressed to no one, so only the probe match can refuse it.
fn broadcast_answer(time_usec: u64) -> MavMessage {
    match answer_to_the_gcs(time_usec) {
        MavMessage::TIMESYNC(t) => MavMessage::TIMESYNC(TIMESYNC_DATA {
            target_system: 0,
            target_component: 0,
            ..t
        }),
        other => other,
    }
}

fn fly_through_relay(name: &str, forge: fn(u64) -> MavMessage) -> (mac_adapter::RunReport, u64) {
    let sim = RunningSim::start(&delayed_vehicle());
    let relay = Relay::start(sim.addr, forge);
    let mut c = adapter(name);
    c.vehicle.mavlink.remote = relay.addr;
    let stop = AtomicBool::new(false);
    let report =
        mac_adapter::run(&c, MavlinkVehicle::new(&c.vehicle.mavlink), &stop, |_| {}).unwrap();
    let forged = relay.finish();
    sim.finish();
    (report, forged)
}

fn assert_measures_the_real_12_ms(report: &mac_adapter::RunReport, forged: u64) {
    assert!(forged > 100, "the relay forged {forged} answers");
    assert_eq!(report.stopped_by, StopReason::FlightDone, "{report}");
    assert_eq!(report.link_delay.design_samples, 3, "{report}");
    let rtt = report.link_delay.round_trip_s.expect("not measured");
    assert!((rtt - DELAY_S).abs() < 1e-6, "{report}");
}

#[test]
fn a_timesync_for_the_gcs_does_not_set_the_delay() {
    let (report, forged) = fly_through_relay("integrity-gcs", answer_to_the_gcs);
    assert_measures_the_real_12_ms(&report, forged);
    let r = report.link.round_trip_rejects;
    assert!(r.not_for_us >= forged - 1, "{report}");
    assert_eq!(r.total(), r.not_for_us, "{report}");
}

#[test]
fn a_broadcast_timesync_for_no_probe_of_ours_does_not_set_the_delay() {
    let (report, forged) = fly_through_relay("integrity-broadcast", broadcast_answer);
    assert_measures_the_real_12_ms(&report, forged);
    let r = report.link.round_trip_rejects;
    // It names a probe by the vehicle time, which is not what a probe of ours carries: even
    // when the vehicle repeats a sample whose probe is out, the forgery is no answer to it.
    assert!(r.unknown_probe >= forged - 1, "{report}");
    assert_eq!(r.repeated, 0, "a forgery took a probe's answer: {report}");
}

fn key_file(dir: &std::path::Path, key: [u8; 32]) -> std::path::PathBuf {
    let path = dir.join("signing.key");
    std::fs::write(&path, key).unwrap();
    std::fs::set_permissions(&path, std::os::unix::fs::PermissionsExt::from_mode(0o600)).unwrap();
    path
}

#[test]
fn a_far_future_signed_frame_does_not_drag_the_timestamps_to_the_end_of_48_bits() {
    let dir = temp_dir("integrity-future");
    let key = [9u8; 32];
    let mut c = adapter_config(Clocking::Lockstep, &dir.join("log.csv"));
    let signing = SigningConfig {
        key_file: key_file(&dir, key),
        link_id: 0,
        accept_unsigned_telemetry: false,
        timestamp_file: Some(dir.join("timestamps")),
    };
    let _ = std::fs::remove_file(signing.timestamp_path());
    c.vehicle.mavlink.signing = Some(signing.clone());
    // The key holder on the vehicle's address.
    let mut peer = MavSocket::bind("127.0.0.1:0".parse().unwrap(), None, 255, 190).unwrap();
    peer.set_wait(Some(Duration::from_millis(50))).unwrap();
    c.vehicle.mavlink.remote = peer.local_addr().unwrap();
    let mut adapter = MavlinkVehicle::new(&c.vehicle.mavlink);
    adapter.on_configure(true).unwrap();
    adapter.on_activate().unwrap();
    // Its heartbeat names the adapter; the peer's checking end starts from the wall clock.
    peer.set_signing(Signing::new(
        key,
        0,
        vehicle_mavlink::protocol::signing::wall_timestamp(),
        dir.join("peer"),
    ));
    assert!(matches!(peer.recv().unwrap(), Received::Message(..)));
    // One HEARTBEAT signed at 2^48 − 3.
    let mut far = Signing::new(key, 0, MAX_TIMESTAMP - 2, dir.join("far"));
    let mut buf = [0u8; 280];
    let msg = MavMessage::HEARTBEAT(HEARTBEAT_DATA::default());
    let header = MavHeader {
        system_id: 255,
        component_id: 190,
        sequence: 0,
    };
    let n = far.encode(&mut buf, header, &msg);
    assert!(n > 0);
    peer.send_raw(&buf[..n]);
    let mut sent_after = 0;
    for _ in 0..200 {
        let _ = adapter.read(0.0, 0.004, mac_adapter_core::vehicle::ReadMode::Poll);
        adapter.send_pwm(0.0, 0.004, &[0.0; 4], false).unwrap();
        std::thread::sleep(Duration::from_millis(1));
    }
    // Every frame the adapter sent since verifies at the peer: newer than the last, no wrap.
    while let Received::Message(..) = peer.recv().unwrap() {
        sent_after += 1;
    }
    assert!(sent_after >= 150, "{sent_after} frames verified");
    assert_eq!(peer.counters.bad_signatures, 0, "{:?}", peer.counters);
    let stats = adapter.stats();
    assert_eq!(stats.link.future_signatures, 1, "{:?}", stats.link);
    adapter.on_deactivate().unwrap();
    let text = std::fs::read_to_string(signing.timestamp_path()).unwrap();
    let stored: u64 = text
        .lines()
        .find_map(|l| l.strip_prefix("timestamp "))
        .unwrap()
        .parse()
        .unwrap();
    let wall = vehicle_mavlink::protocol::signing::wall_timestamp();
    assert!(
        stored <= MAX_TIMESTAMP && stored < wall + 6_000_000,
        "stored {stored}"
    );
}
