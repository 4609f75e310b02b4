//! The MAVLink vehicle against a raw UDP peer on loopback, one message at a time: draining past
//! dropped datagrams, accepting only the configured system/component,
//! timestamps that jump (item 5), GCS commands (disarm, kill, the operator's re-arm, unsupported
//! ones) with their COMMAND_ACK (items 3 and 7) and the confirmation count of repeated commands
//! (item 10).

use mac_adapter_core::config::MavlinkConfig;
use mac_adapter_core::vehicle::{OperatorCommand, ReadMode, ReadOutcome, Vehicle};
use mac_test_support::adapter::*;
use mavlink::dialects::common::{
    MavCmd, MavMessage, MavModeFlag, MavResult, COMMAND_ACK_DATA, COMMAND_LONG_DATA, HEARTBEAT_DATA,
};
use mavlink::MavHeader;
use mixing_adaptive::Measurements;
use std::time::{Duration, Instant};
use vehicle_mavlink::protocol::frames;
use vehicle_mavlink::protocol::mavlink_vehicle::MavlinkVehicle;
use vehicle_mavlink::transport::udp::{decode, encode};

/// The vehicle's end of the link and the adapter's vehicle interface, both on loopback.
struct Pair {
    peer: UdpSocket,
    adapter_addr: std::net::SocketAddr,
    v: MavlinkVehicle,
    seq: u8,
}

impl Pair {
    fn new() -> Pair {
        Pair::with(|_| {})
    }

    fn with(adjust: impl FnOnce(&mut MavlinkConfig)) -> Pair {
        let peer = UdpSocket::bind("127.0.0.1:0").unwrap();
        peer.set_read_timeout(Some(Duration::from_millis(200)))
            .unwrap();
        let port = free_port();
        let mut cfg = MavlinkConfig {
            local: format!("127.0.0.1:{port}").parse().unwrap(),
            remote: peer.local_addr().unwrap(),
            // Debug builds read slowly: the time bound is not what these tests are about.
            drain_max_s: 0.05,
            ..MavlinkConfig::default()
        };
        adjust(&mut cfg);
        let mut v = MavlinkVehicle::new(&cfg);
        v.on_configure(false).unwrap();
        v.on_activate().unwrap();
        let mut p = Pair {
            peer,
            adapter_addr: cfg.local,
            v,
            seq: 0,
        };
        p.expect(|m| matches!(m, MavMessage::HEARTBEAT(_))); // the adapter's first heartbeat
        p
    }

    fn send_as(&mut self, sys: u8, comp: u8, msg: &MavMessage) {
        let mut buf = [0u8; 280];
        let h = MavHeader {
            system_id: sys as u32,
            component_id: comp,
            sequence: self.seq,
        };
        self.seq = self.seq.wrapping_add(1);
        let n = encode(&mut buf, h, msg);
        self.peer.send_to(&buf[..n], self.adapter_addr).unwrap();
    }

    /// From the configured vehicle (system 1, component 1).
    fn send(&mut self, msg: &MavMessage) {
        self.send_as(1, 1, msg);
    }

    fn odometry(&mut self, time_usec: u64, z: f64) {
        let m = Measurements {
            z,
            ..Measurements::default()
        };
        self.send(&MavMessage::ODOMETRY(frames::to_odometry(&m, time_usec)));
    }

    /// Waits for the datagrams to land, then one real-time read.
    fn poll(&mut self) -> Option<u64> {
        std::thread::sleep(Duration::from_millis(20));
        match self.v.read(0.0, 5e-4, ReadMode::Poll).unwrap() {
            ReadOutcome::New(s) => Some(s.time_usec),
            _ => None,
        }
    }

    /// The next message from the adapter that `want` accepts (others are skipped).
    fn expect(&mut self, want: impl Fn(&MavMessage) -> bool) -> MavMessage {
        let t0 = Instant::now();
        let mut buf = [0u8; 512];
        while t0.elapsed() < Duration::from_secs(2) {
            if let Ok(n) = self.peer.recv(&mut buf) {
                if let Ok((_, m)) = decode(&buf[..n]) {
                    if want(&m) {
                        return m;
                    }
                }
            }
        }
        panic!("the adapter did not send the expected message");
    }
}

fn heartbeat(armed: bool) -> MavMessage {
    MavMessage::HEARTBEAT(HEARTBEAT_DATA {
        base_mode: if armed {
            MavModeFlag::MAV_MODE_FLAG_SAFETY_ARMED
        } else {
            MavModeFlag::empty()
        },
        ..HEARTBEAT_DATA::default()
    })
}

#[test]
fn a_read_drains_past_corrupt_and_foreign_datagrams() {
    let mut p = Pair::new();
    p.odometry(1000, 0.45);
    assert_eq!(p.poll(), Some(1000));
    // 25 garbage datagrams, then a valid sample: one read must reach the sample.
    for i in 0..25u8 {
        p.peer.send_to(&[0xFD, i, 0, 0, 1], p.adapter_addr).unwrap();
    }
    p.odometry(1500, 0.45);
    assert_eq!(p.poll(), Some(1500));
    // Valid heartbeats from another port (foreign), then a sample.
    let other = UdpSocket::bind("127.0.0.1:0").unwrap();
    let mut buf = [0u8; 280];
    let n = encode(
        &mut buf,
        MavHeader {
            system_id: 1,
            component_id: 1,
            sequence: 0,
        },
        &heartbeat(false),
    );
    for _ in 0..50 {
        other.send_to(&buf[..n], p.adapter_addr).unwrap();
    }
    p.odometry(2000, 0.45);
    assert_eq!(p.poll(), Some(2000));
    // Several samples in one period: the newest is kept.
    for t in [2500, 3000, 3500] {
        p.odometry(t, 0.45);
    }
    assert_eq!(p.poll(), Some(3500));
    let s = p.v.stats();
    assert_eq!(s.link.corrupt, 25);
    assert_eq!(s.link.foreign, 50);
}

#[test]
fn the_drain_is_bounded_and_goes_on_next_period() {
    let mut p = Pair::with(|c| c.drain_max_datagrams = 10);
    for i in 0..25u8 {
        p.peer.send_to(&[0xFD, i, 0, 0, 1], p.adapter_addr).unwrap();
    }
    p.odometry(1000, 0.45);
    assert_eq!(p.poll(), None);
    assert_eq!(p.v.stats().drain_limited, 1);
    assert_eq!(p.poll(), None);
    assert_eq!(p.poll(), Some(1000));
    assert_eq!(p.v.stats().link.corrupt, 25);
}

#[test]
fn only_the_configured_system_and_component_count() {
    let mut p = Pair::new();
    p.send(&heartbeat(true));
    p.poll();
    assert!(p.v.is_armed());
    // A camera (component 100) and a relayed GCS heartbeat (system 255) say "not armed".
    p.send_as(1, 100, &heartbeat(false));
    p.send_as(255, 190, &heartbeat(false));
    p.poll();
    assert!(p.v.is_armed(), "a foreign heartbeat changed the armed flag");
    // Odometry from another component is not a sample.
    let m = Measurements::default();
    p.send_as(1, 100, &MavMessage::ODOMETRY(frames::to_odometry(&m, 5000)));
    assert_eq!(p.poll(), None);
    p.send(&heartbeat(false));
    p.poll();
    assert!(!p.v.is_armed());
    assert_eq!(p.v.stats().misaddressed, 3);
}

#[test]
fn a_far_future_timestamp_does_not_poison_the_stream() {
    let mut p = Pair::new();
    p.odometry(1000, 0.45);
    assert_eq!(p.poll(), Some(1000));
    p.odometry(1_000_000_000_000, 0.45);
    assert_eq!(p.poll(), None);
    p.odometry(1500, 0.45);
    assert_eq!(
        p.poll(),
        Some(1500),
        "stream poisoned by one far-future stamp"
    );
    p.odometry(2000, 0.45);
    assert_eq!(p.poll(), Some(2000));
}

#[test]
fn a_vehicle_clock_that_goes_back_is_followed() {
    let mut p = Pair::new();
    p.odometry(50_000_000, 0.45);
    assert_eq!(p.poll(), Some(50_000_000));
    // Reboot: the clock restarts. A few consistent samples re-base it.
    let mut fresh = Vec::new();
    for i in 0..8u64 {
        p.odometry(1000 + 500 * i, 0.45);
        fresh.push(p.poll());
    }
    assert_eq!(fresh[7], Some(4500), "{fresh:?}");
    assert!(fresh[..4].iter().all(Option::is_none), "{fresh:?}");
}

#[test]
fn a_reset_counter_change_is_an_estimator_reset() {
    let mut p = Pair::new();
    let mut o = frames::to_odometry(&Measurements::default(), 9_000_000);
    o.reset_counter = 1;
    p.send(&MavMessage::ODOMETRY(o.clone()));
    assert_eq!(p.poll(), Some(9_000_000));
    o.time_usec = 100;
    o.reset_counter = 2;
    p.send(&MavMessage::ODOMETRY(o));
    assert_eq!(p.poll(), Some(100));
}

#[test]
fn a_gcs_disarm_is_taken_and_acknowledged() {
    let mut p = Pair::new();
    let disarm = |force: bool, target_system: u8, target_component: u8| {
        MavMessage::COMMAND_LONG(COMMAND_LONG_DATA {
            command: MavCmd::MAV_CMD_COMPONENT_ARM_DISARM,
            param1: 0.0,
            param2: if force { 21196.0 } else { 0.0 },
            target_system,
            target_component,
            ..COMMAND_LONG_DATA::default()
        })
    };
    // From the GCS (system 255), to the adapter (the vehicle's system 1, component 191), and
    // broadcast.
    p.send_as(255, 190, &disarm(false, 1, 191));
    p.poll();
    assert_eq!(p.v.take_operator_command(), Some(OperatorCommand::Disarm));
    p.v.acknowledge_operator(true);
    let ack = p.expect(|m| matches!(m, MavMessage::COMMAND_ACK(_)));
    let MavMessage::COMMAND_ACK(a) = ack else {
        unreachable!()
    };
    assert_eq!(a.command, MavCmd::MAV_CMD_COMPONENT_ARM_DISARM);
    assert_eq!(a.result, MavResult::MAV_RESULT_ACCEPTED);
    p.send_as(255, 190, &disarm(true, 0, 0));
    p.poll();
    assert_eq!(p.v.take_operator_command(), Some(OperatorCommand::Kill));
    // Addressed to the autopilot (system 1, component 1), or to another system: not ours.
    p.send_as(255, 190, &disarm(true, 1, 1));
    p.poll();
    assert_eq!(p.v.take_operator_command(), None);
    p.send_as(255, 190, &disarm(true, 2, 0));
    p.poll();
    assert_eq!(p.v.take_operator_command(), None);
}

#[test]
fn confirmation_counts_repeats_of_one_command_only() {
    let mut p = Pair::new();
    let mut sent = Vec::new();
    for arm in [true, true, true, false, false, true] {
        p.v.request_arm(arm).unwrap();
        let m = p.expect(|m| matches!(m, MavMessage::COMMAND_LONG(_)));
        if let MavMessage::COMMAND_LONG(c) = m {
            sent.push((c.param1, c.confirmation));
        }
    }
    assert_eq!(
        sent,
        vec![(1.0, 0), (1.0, 1), (1.0, 2), (0.0, 0), (0.0, 1), (1.0, 0)]
    );
}

/// The next message from the adapter that `want` accepts, with its header.
fn expect_with_header(p: &mut Pair, want: impl Fn(&MavMessage) -> bool) -> (MavHeader, MavMessage) {
    let t0 = Instant::now();
    let mut buf = [0u8; 512];
    while t0.elapsed() < Duration::from_secs(2) {
        if let Ok(n) = p.peer.recv(&mut buf) {
            if let Ok((h, m)) = decode(&buf[..n]) {
                if want(&m) {
                    return (h, m);
                }
            }
        }
    }
    panic!("the adapter did not send the expected message");
}

#[test]
fn the_adapter_speaks_as_the_vehicles_companion_computer() {
    // A companion computer's identity: the vehicle's system id (target_system = 1) with component 191
    // (MAV_COMP_ID_ONBOARD_COMPUTER), not a GCS's system 255.
    let mut p = Pair::new();
    p.v.request_arm(true).unwrap();
    let (h, _) = expect_with_header(&mut p, |m| matches!(m, MavMessage::COMMAND_LONG(_)));
    assert_eq!((h.system_id, h.component_id), (1, 191));
    // Both are configurable; an explicit system id wins over the vehicle's.
    let mut p = Pair::with(|c| {
        c.target_system = 7;
        c.component_id = 194;
    });
    p.v.request_arm(true).unwrap();
    let (h, _) = expect_with_header(&mut p, |m| matches!(m, MavMessage::COMMAND_LONG(_)));
    assert_eq!((h.system_id, h.component_id), (7, 194));
    let mut p = Pair::with(|c| c.system_id = Some(42));
    p.v.request_arm(true).unwrap();
    let (h, _) = expect_with_header(&mut p, |m| matches!(m, MavMessage::COMMAND_LONG(_)));
    assert_eq!((h.system_id, h.component_id), (42, 191));
}

fn arm_ack(result: MavResult) -> MavMessage {
    MavMessage::COMMAND_ACK(COMMAND_ACK_DATA {
        command: MavCmd::MAV_CMD_COMPONENT_ARM_DISARM,
        result,
        ..COMMAND_ACK_DATA::default()
    })
}

#[test]
fn an_arm_ack_from_another_system_or_component_does_not_arm() {
    // Acks from other ids: a camera (1, 100) or a relayed GCS (255, 190) answering our arm request.
    let mut p = Pair::new();
    p.v.request_arm(true).unwrap();
    p.send_as(1, 100, &arm_ack(MavResult::MAV_RESULT_ACCEPTED));
    p.send_as(255, 190, &arm_ack(MavResult::MAV_RESULT_ACCEPTED));
    p.poll();
    assert!(!p.v.is_armed(), "a foreign COMMAND_ACK armed the vehicle");
    assert_eq!(p.v.take_arm_refusal(), None);
    assert_eq!(p.v.stats().misaddressed, 2);
    // The request is still open: the configured vehicle's own ACK arms it.
    p.send(&arm_ack(MavResult::MAV_RESULT_ACCEPTED));
    p.poll();
    assert!(p.v.is_armed());
    assert_eq!(p.v.stats().misaddressed, 2);
}

#[test]
fn an_arm_denied_from_another_system_or_component_is_no_refusal() {
    let mut p = Pair::new();
    p.v.request_arm(true).unwrap();
    p.send_as(1, 100, &arm_ack(MavResult::MAV_RESULT_DENIED));
    p.send_as(255, 190, &arm_ack(MavResult::MAV_RESULT_DENIED));
    p.poll();
    assert_eq!(
        p.v.take_arm_refusal(),
        None,
        "a foreign DENIED was a refusal"
    );
    assert_eq!(p.v.stats().misaddressed, 2);
    // The same DENIED from the configured vehicle is one.
    p.send(&arm_ack(MavResult::MAV_RESULT_DENIED));
    p.poll();
    assert_eq!(
        p.v.take_arm_refusal(),
        Some(MavResult::MAV_RESULT_DENIED as u8)
    );
    assert!(!p.v.is_armed());
}

#[test]
fn a_gcs_arm_command_is_the_operators_rearm() {
    // Re-arming: after a vehicle-side disarm only the operator re-arms; a GCS
    // COMMAND_LONG ARM_DISARM with param1 = 1 is that operator command.
    let mut p = Pair::new();
    p.send_as(
        255,
        190,
        &MavMessage::COMMAND_LONG(COMMAND_LONG_DATA {
            command: MavCmd::MAV_CMD_COMPONENT_ARM_DISARM,
            param1: 1.0,
            target_system: 1,
            target_component: 191,
            ..COMMAND_LONG_DATA::default()
        }),
    );
    p.poll();
    assert_eq!(p.v.take_operator_command(), Some(OperatorCommand::Rearm));
    assert_eq!(p.v.take_operator_command(), None);
    // The adapter only asks the vehicle to arm itself; the GCS command arms nothing directly.
    assert!(!p.v.is_armed());
    p.v.acknowledge_operator(true);
    let MavMessage::COMMAND_ACK(a) = p.expect(|m| matches!(m, MavMessage::COMMAND_ACK(_))) else {
        unreachable!()
    };
    assert_eq!(a.command, MavCmd::MAV_CMD_COMPONENT_ARM_DISARM);
    assert_eq!(a.result, MavResult::MAV_RESULT_ACCEPTED);
    assert_eq!((a.target_system, a.target_component), (255, 190));
}

#[test]
fn a_command_the_adapter_does_not_handle_is_answered_unsupported() {
    let mut p = Pair::new();
    p.send_as(
        255,
        190,
        &MavMessage::COMMAND_LONG(COMMAND_LONG_DATA {
            command: MavCmd::MAV_CMD_NAV_TAKEOFF,
            target_system: 1,
            target_component: 191,
            ..COMMAND_LONG_DATA::default()
        }),
    );
    p.poll();
    let MavMessage::COMMAND_ACK(a) = p.expect(|m| matches!(m, MavMessage::COMMAND_ACK(_))) else {
        unreachable!()
    };
    assert_eq!(a.command, MavCmd::MAV_CMD_NAV_TAKEOFF);
    assert_eq!(a.result, MavResult::MAV_RESULT_UNSUPPORTED);
    assert_eq!((a.target_system, a.target_component), (255, 190));
    assert_eq!(p.v.take_operator_command(), None);
    assert_eq!(p.v.stats().commands_received, 1);
}
