//! The offboard proof of life on the wire (rustdds on loopback): its rate does not depend on how
//! often the control loop writes, and it stops once the loop stops.

use mac_adapter_core::vehicle::Vehicle;
use rustdds::no_key::DataReader;
use rustdds::{CDRDeserializerAdapter, DomainParticipantBuilder, TopicKind};
use std::net::{IpAddr, Ipv4Addr};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};
use vehicle_px4::msgs::{type_names, OffboardControlMode};
use vehicle_px4::topics::{reader_qos, TopicNames};
use vehicle_px4::{Px4Config, Px4Vehicle};

const LOOPBACK: IpAddr = IpAddr::V4(Ipv4Addr::LOCALHOST);

/// Arrival times (since `t0`) of OffboardControlMode samples with direct_actuator set.
fn listen(domain: u16, t0: Instant, stop: Arc<AtomicBool>) -> Arc<Mutex<Vec<f64>>> {
    let arrivals = Arc::new(Mutex::new(Vec::new()));
    let out = arrivals.clone();
    let participant = DomainParticipantBuilder::new(domain)
        .with_only_networks([LOOPBACK])
        .build()
        .unwrap();
    let name = TopicNames::new("", 1).offboard_control_mode;
    let qos = reader_qos(16);
    let topic = participant
        .create_topic(
            name,
            type_names::OFFBOARD_CONTROL_MODE.into(),
            &qos,
            TopicKind::NoKey,
        )
        .unwrap();
    let subscriber = participant.create_subscriber(&qos).unwrap();
    let mut reader: DataReader<OffboardControlMode, CDRDeserializerAdapter<_>> = subscriber
        .create_datareader_no_key_cdr(&topic, Some(qos))
        .unwrap();
    std::thread::spawn(move || {
        let _keep = participant;
        while !stop.load(Ordering::Relaxed) {
            while let Ok(Some(s)) = reader.take_next_sample() {
                if s.value().direct_actuator {
                    out.lock().unwrap().push(t0.elapsed().as_secs_f64());
                }
            }
            std::thread::sleep(Duration::from_millis(1));
        }
    });
    arrivals
}

fn sleep_until(t0: Instant, t: f64) {
    if let Some(d) = Duration::from_secs_f64(t).checked_sub(t0.elapsed()) {
        std::thread::sleep(d);
    }
}

#[test]
fn a_slow_loop_keeps_the_rate_and_a_stopped_loop_ends_the_proof_of_life() {
    let domain = 150 + (std::process::id() % 40) as u16;
    let cfg = Px4Config {
        domain_id: domain,
        only_networks: vec![LOOPBACK],
        offboard_rate_hz: 10.0,
        loop_alive_s: 0.3,
        ..Px4Config::default()
    };
    let t0 = Instant::now();
    let stop = Arc::new(AtomicBool::new(false));
    let arrivals = listen(domain, t0, stop.clone());
    let mut v = Px4Vehicle::open(&cfg).unwrap();
    v.on_configure(false).unwrap();
    v.on_activate().unwrap();
    // A 4 Hz loop: far slower than the proof of life, still alive by loop_alive_s.
    let mut t = 0.0;
    while t < 3.0 {
        v.send_pwm(t, 0.25, &[0.0; 4], false).unwrap();
        t += 0.25;
        sleep_until(t0, t);
    }
    // The loop hangs: no more commands.
    let hung_at = t0.elapsed().as_secs_f64();
    sleep_until(t0, hung_at + 1.5);
    v.on_deactivate().unwrap();
    stop.store(true, Ordering::Relaxed);
    let a = arrivals.lock().unwrap().clone();
    // Discovery takes a moment; from 1 s on the stream must be there.
    let window: Vec<f64> = a
        .iter()
        .copied()
        .filter(|&x| (1.0..hung_at).contains(&x))
        .collect();
    let span = hung_at - 1.0;
    assert!(
        window.len() as f64 >= 0.7 * 10.0 * span,
        "{} proofs of life in {span:.2} s (want ≈ 10 Hz): {a:?}",
        window.len()
    );
    let max_gap = window
        .windows(2)
        .map(|w| w[1] - w[0])
        .fold(0.0f64, f64::max);
    assert!(max_gap < 0.5, "gap of {max_gap:.3} s: PX4 needs 2 Hz");
    // The last command was at hung_at − 0.25 s; the proof of life ends loop_alive_s after it
    // (plus one proof period and scheduling slack).
    let after: Vec<f64> = a.iter().copied().filter(|&x| x > hung_at + 0.35).collect();
    assert!(
        after.is_empty(),
        "proof of life went on after the loop hung at {hung_at:.3}: {after:?}"
    );
}
