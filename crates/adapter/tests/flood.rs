//! A hostile link on loopback in real time: a 50k datagram/s garbage flood and 5k/s valid
//! heartbeats from a foreign port, for 1.5 s, while the adapter hovers against the simulated
//! vehicle. Every datagram must be read (and counted as dropped), and the flight and the log
//! must stay intact.

use mac_adapter_core::config::Clocking;
use mac_test_support::adapter::*;
use mavlink::dialects::common::{MavMessage, HEARTBEAT_DATA};
use mavlink::MavHeader;
use mixing_adaptive::config::ReferenceSource;
use std::sync::atomic::AtomicBool;
use std::time::{Duration, Instant};
use vehicle_mavlink::protocol::mavlink_vehicle::MavlinkVehicle;
use vehicle_mavlink::transport::udp::encode;

const GARBAGE_PER_MS: usize = 50;
const FOREIGN_PER_MS: usize = 5;

/// Sends the flood to `to` for `secs`, paced per millisecond; returns (garbage, foreign) sent.
fn flood(to: std::net::SocketAddr, start_after: Duration, secs: f64) -> (u64, u64) {
    std::thread::sleep(start_after);
    let junk = UdpSocket::bind("127.0.0.1:0").unwrap();
    let foreign = UdpSocket::bind("127.0.0.1:0").unwrap();
    let mut hb = [0u8; 280];
    let n = encode(
        &mut hb,
        MavHeader {
            system_id: 1,
            component_id: 1,
            sequence: 0,
        },
        &MavMessage::HEARTBEAT(HEARTBEAT_DATA::default()),
    );
    let (mut g, mut f) = (0u64, 0u64);
    let t0 = Instant::now();
    let mut ms = 0u64;
    while t0.elapsed().as_secs_f64() < secs {
        for i in 0..GARBAGE_PER_MS {
            // MAVLink-looking junk: right start byte, wrong everything else.
            let bytes = [
                0xFD,
                (i % 40) as u8,
                0,
                (g % 251) as u8,
                1,
                1,
                0,
                0,
                0,
                0,
                0,
                0,
            ];
            if junk.send_to(&bytes, to).is_ok() {
                g += 1;
            }
        }
        for _ in 0..FOREIGN_PER_MS {
            if foreign.send_to(&hb[..n], to).is_ok() {
                f += 1;
            }
        }
        ms += 1;
        let next = Duration::from_millis(ms);
        if let Some(wait) = next.checked_sub(t0.elapsed()) {
            std::thread::sleep(wait);
        }
    }
    (g, f)
}

#[test]
fn a_garbage_flood_and_foreign_heartbeats_leave_the_flight_and_the_log_intact() {
    let _g = serial();
    let dir = temp_dir("flood");
    let mut cfg = adapter_config(Clocking::Realtime, &dir.join("log.csv"));
    cfg.controller.reference = ReferenceSource::Inputs;
    cfg.safety.stale_after_periods = 100; // shared CI cores: scheduling gaps are not the test
    cfg.loop_timing.max_run_s = Some(3.0);
    let port = free_port();
    cfg.vehicle.mavlink.local = format!("127.0.0.1:{port}").parse().unwrap();
    let sim = RunningSim::start(&sim_config(Clocking::Realtime));
    cfg.vehicle.mavlink.remote = sim.addr;
    let to = cfg.vehicle.mavlink.local;
    // The flood starts once the vehicle is flying (arming takes ~0.1 s).
    let flooder = std::thread::spawn(move || flood(to, Duration::from_millis(700), 1.5));
    let report = mac_adapter::run(
        &cfg,
        MavlinkVehicle::new(&cfg.vehicle.mavlink),
        &AtomicBool::new(false),
        |_| {},
    )
    .unwrap();
    let (garbage, foreign) = flooder.join().unwrap();
    let (_, status) = sim.finish();
    println!("{report}\nsent garbage {garbage} foreign {foreign}");
    assert!(garbage > 30_000, "the flood itself was too slow: {garbage}");
    let l = &report.link;
    // Every datagram that reached the socket is read and counted; a few may be lost by the
    // kernel when the adapter is descheduled on a busy machine.
    assert!(
        l.link.corrupt as f64 >= 0.8 * garbage as f64,
        "read {} of {garbage} garbage datagrams",
        l.link.corrupt
    );
    assert!(
        l.link.foreign as f64 >= 0.8 * foreign as f64,
        "read {} of {foreign} foreign heartbeats",
        l.link.foreign
    );
    assert_eq!(report.failsafes, 0);
    assert!(report.flight_periods > 4000 && status.disarm_requests >= 1);
    let log = Log::read(cfg.log.path.as_ref().unwrap());
    assert_eq!(log.rows.len() as u64, report.periods);
    assert_eq!(log.shutdown.len(), 2);
    let z = log.values("m_z");
    let mode = log.values("mode");
    let flying: Vec<f64> = z
        .iter()
        .zip(&mode)
        .filter(|(_, m)| **m == 2.0)
        .map(|(z, _)| *z)
        .collect();
    assert!(
        flying.iter().all(|z| (z - 0.45).abs() < 0.01),
        "altitude off during the flood"
    );
    std::fs::remove_dir_all(&dir).ok();
}
