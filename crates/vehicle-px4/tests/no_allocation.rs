//! The loop's side of Px4Vehicle (read with samples waiting, send_pwm, request_arm, is_armed)
//! never touches the heap: DDS allocates, but on its own thread (counting global allocator,
//! per thread).

use mac_adapter_core::vehicle::{ReadMode, ReadOutcome, Vehicle};
use rustdds::{DomainParticipantBuilder, TopicKind};
use std::net::{IpAddr, Ipv4Addr};
use std::time::{Duration, Instant};
use vehicle_px4::msgs::{type_names, VehicleOdometry, POSE_FRAME_NED, VELOCITY_FRAME_NED};
use vehicle_px4::topics::{writer_qos, TopicNames};
use vehicle_px4::{Px4Config, Px4Vehicle};

use mac_test_support::counting_allocator::{allocations_in, CountingAllocator};

#[global_allocator]
static ALLOCATOR: CountingAllocator = CountingAllocator;

const LOOPBACK: IpAddr = IpAddr::V4(Ipv4Addr::LOCALHOST);

#[test]
fn the_loop_side_does_not_allocate() {
    let domain = 195 + (std::process::id() % 30) as u16;
    let cfg = Px4Config {
        domain_id: domain,
        only_networks: vec![LOOPBACK],
        ..Px4Config::default()
    };
    // A vehicle's odometry writer.
    let participant = DomainParticipantBuilder::new(domain)
        .with_only_networks([LOOPBACK])
        .build()
        .unwrap();
    let qos = writer_qos();
    let topic = participant
        .create_topic(
            TopicNames::new("", 1).vehicle_odometry,
            type_names::VEHICLE_ODOMETRY.into(),
            &qos,
            TopicKind::NoKey,
        )
        .unwrap();
    let writer = participant
        .create_publisher(&qos)
        .unwrap()
        .create_datawriter_no_key_cdr::<VehicleOdometry>(&topic, None)
        .unwrap();
    let mut stamp = 0u64;
    let mut publish = |n: usize| {
        for _ in 0..n {
            stamp += 1000;
            let o = VehicleOdometry {
                timestamp_sample: stamp,
                pose_frame: POSE_FRAME_NED,
                q: [1.0, 0.0, 0.0, 0.0],
                velocity_frame: VELOCITY_FRAME_NED,
                position: [0.0, 0.0, -0.45],
                ..Default::default()
            };
            writer.write(o, None).unwrap();
        }
    };

    let mut v = Px4Vehicle::open(&cfg).unwrap();
    v.on_configure(false).unwrap();
    v.on_activate().unwrap();
    // Until discovery is done and samples come through (outside the count).
    let t0 = Instant::now();
    loop {
        publish(1);
        std::thread::sleep(Duration::from_millis(20));
        if matches!(
            v.read(0.0, 5e-4, ReadMode::Poll).unwrap(),
            ReadOutcome::New(_)
        ) {
            break;
        }
        assert!(
            t0.elapsed() < Duration::from_secs(10),
            "no odometry came through"
        );
    }
    publish(5);
    std::thread::sleep(Duration::from_millis(50));
    let (n, got) = allocations_in(|| {
        let got = v.read(0.0, 5e-4, ReadMode::Poll).unwrap();
        for k in 0..100 {
            v.send_pwm(k as f64 * 5e-4, 5e-4, &[0.3; 4], k % 2 == 0)
                .unwrap();
            let _ = v.is_armed();
            let _ = v.read(0.0, 5e-4, ReadMode::Poll).unwrap();
        }
        v.request_arm(true).unwrap();
        v.request_arm(false).unwrap();
        got
    });
    assert!(
        matches!(got, ReadOutcome::New(_)),
        "the counted read had no sample: {got:?}"
    );
    assert_eq!(n, 0, "allocations on the loop's side");
    v.on_deactivate().unwrap();
}
