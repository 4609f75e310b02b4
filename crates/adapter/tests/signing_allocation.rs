//! Signing every frame sent and checking every signed frame received (the loop's per-period
//! link work with `[vehicle.mavlink.signing]`) never touches the heap (counting global
//! allocator, per thread).

use mavlink::dialects::common::{MavMessage, HIL_ACTUATOR_CONTROLS_DATA, ODOMETRY_DATA};
use std::net::SocketAddr;
use vehicle_mavlink::protocol::signing::{wall_timestamp, Auth, Signing};
use vehicle_mavlink::transport::udp::{MavSocket, Received};

use mac_test_support::counting_allocator::{allocations_in, CountingAllocator};

#[global_allocator]
static ALLOCATOR: CountingAllocator = CountingAllocator;

#[test]
fn signed_sends_and_verified_receives_do_not_allocate() {
    let any: SocketAddr = "127.0.0.1:0".parse().unwrap();
    let mut vehicle = MavSocket::bind(any, None, 1, 1).unwrap();
    let mut adapter = MavSocket::bind(any, Some(vehicle.local_addr().unwrap()), 1, 191).unwrap();
    let dir = std::env::temp_dir();
    let key = [3u8; 32];
    adapter.set_signing(Signing::new(key, 0, wall_timestamp(), dir.join("a")));
    vehicle.set_signing(Signing::new(key, 0, wall_timestamp(), dir.join("v")));
    adapter
        .set_wait(Some(std::time::Duration::from_millis(200)))
        .unwrap();
    vehicle
        .set_wait(Some(std::time::Duration::from_millis(200)))
        .unwrap();
    let odometry = MavMessage::ODOMETRY(ODOMETRY_DATA::default());
    let controls = MavMessage::HIL_ACTUATOR_CONTROLS(HIL_ACTUATOR_CONTROLS_DATA::default());
    // The vehicle learns the adapter's address from its first frame (outside the count).
    adapter.send(&controls);
    assert!(matches!(vehicle.recv().unwrap(), Received::Message(..)));
    let (n, got) = allocations_in(|| {
        let mut got = 0;
        for _ in 0..500 {
            vehicle.send(&odometry);
            if let Received::Message(_, MavMessage::ODOMETRY(_)) = adapter.recv().unwrap() {
                got += (adapter.last_auth() == Auth::Signed) as u32;
            }
            adapter.send(&controls);
            let _ = vehicle.recv().unwrap();
        }
        got
    });
    assert_eq!(got, 500, "signed frames lost or not verified");
    assert_eq!(adapter.counters.bad_signatures, 0);
    assert_eq!(n, 0, "{n} allocations");
}
