//! A hostile link on loopback: a 50k datagram/s garbage flood and 5k/s valid heartbeats from a
//! foreign port, for 1.5 s, while the adapter hovers against the simulated vehicle at the
//! default staleness limit. Lockstep, so the flight is the vehicle's clock and not the
//! machine's: the flood must not keep the adapter from a single sample (every period flown, no
//! failsafe), every flood datagram must be read and counted or be one the kernel dropped (its
//! own count, `/proc/net/udp`), and the log must stay intact. The real-time drain's bound per
//! period is `mavlink_link.rs`'s.

use mac_adapter::flight_loop::StopReason;
use mac_adapter_core::config::Clocking;
use mac_test_support::adapter::*;
use mavlink::dialects::common::{MavMessage, HEARTBEAT_DATA};
use mavlink::MavHeader;
use mixing_adaptive::config::ReferenceSource;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::{Duration, Instant};
use vehicle_mavlink::protocol::mavlink_vehicle::MavlinkVehicle;
use vehicle_mavlink::transport::udp::encode;

const GARBAGE_PER_MS: usize = 50;
const FOREIGN_PER_MS: usize = 5;

/// Datagrams the kernel dropped at the loopback UDP socket on `port` (`/proc/net/udp`'s last
/// column: a full receive buffer), or 0 if no such socket is open.
fn kernel_drops(port: u16) -> u64 {
    let table = std::fs::read_to_string("/proc/net/udp").unwrap();
    let local = format!("0100007F:{port:04X}");
    table
        .lines()
        .skip(1)
        .map(|l| l.split_whitespace().collect::<Vec<_>>())
        .find(|f| f.get(1) == Some(&local.as_str()))
        .and_then(|f| f.last().and_then(|d| d.parse().ok()))
        .unwrap_or(0)
}

/// Sends the flood to `to` for `secs`, paced per millisecond; returns (garbage, foreign) sent.
fn flood(to: std::net::SocketAddr, secs: f64) -> (u64, u64) {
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
    let mut cfg = adapter_config(Clocking::Lockstep, &dir.join("log.csv"));
    cfg.controller.reference = ReferenceSource::Inputs;
    let port = free_port();
    cfg.vehicle.mavlink.local = format!("127.0.0.1:{port}").parse().unwrap();
    let sim = RunningSim::start(&sim_config(Clocking::Lockstep));
    cfg.vehicle.mavlink.remote = sim.addr;
    let to = cfg.vehicle.mavlink.local;
    let status = sim.status.clone();
    let stop = Arc::new(AtomicBool::new(false));
    let stop_flood = stop.clone();
    // The flood starts once the vehicle is flying; the flight ends a while after it.
    let flooder = std::thread::spawn(move || {
        let t0 = Instant::now();
        while !status.lock().unwrap().physics_running {
            assert!(t0.elapsed() < Duration::from_secs(30), "never flew");
            std::thread::sleep(Duration::from_millis(5));
        }
        let sent = flood(to, 1.5);
        std::thread::sleep(Duration::from_millis(300));
        let drops = kernel_drops(to.port());
        stop_flood.store(true, Ordering::Relaxed);
        (sent, drops)
    });
    let report = mac_adapter::run(
        &cfg,
        MavlinkVehicle::new(&cfg.vehicle.mavlink),
        &stop,
        |_| {},
    )
    .unwrap();
    let ((garbage, foreign), drops) = flooder.join().unwrap();
    let (_, status) = sim.finish();
    println!("{report}\nsent garbage {garbage} foreign {foreign}, kernel drops {drops}");
    assert!(
        garbage > 1000 && foreign > 100,
        "no flood: {garbage}, {foreign}"
    );
    let l = &report.link;
    // Counted as what they are, never more than were sent; the rest the kernel dropped.
    assert!(l.link.corrupt <= garbage, "{} > {garbage}", l.link.corrupt);
    assert!(l.link.foreign <= foreign, "{} > {foreign}", l.link.foreign);
    assert!(
        l.link.corrupt + l.link.foreign + drops >= garbage + foreign,
        "flood datagrams unaccounted for: read {} + {}, dropped {drops} of {garbage} + {foreign}",
        l.link.corrupt,
        l.link.foreign
    );
    assert_eq!(report.stopped_by, StopReason::Signal);
    assert_eq!(report.failsafes, 0, "{report}");
    assert!(status.disarm_requests >= 1);
    let log = Log::read(cfg.log.path.as_ref().unwrap());
    assert_eq!(log.rows.len() as u64, report.periods);
    assert_eq!(log.shutdown.len(), 2);
    let (z, mode) = (log.values("m_z"), log.values("mode"));
    assert!(mode.iter().all(|m| *m != 3.0));
    // Every period waited for its sample and got it: none timed out behind the flood.
    assert!(log.values("fresh").iter().all(|f| *f == 1.0));
    assert!(
        z.iter().all(|z| (z - 0.45).abs() < 0.01),
        "altitude off during the flood"
    );
    std::fs::remove_dir_all(&dir).ok();
}
