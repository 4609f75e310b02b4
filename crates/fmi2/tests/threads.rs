//! Several instances stepped concurrently equal serial runs; an instance may be
//! created, stepped and freed on three different threads.

mod common;

use common::toy::*;
use common::Fmu;
use fmi2::Status;

fn run_one(gain: f64) -> Vec<u64> {
    let f = Fmu::new("t");
    assert_eq!(f.set_real(VR_GAIN, gain), Status::Ok);
    f.init(0.0);
    f.run(0.0, 0.001, 2000)
}

#[test]
fn concurrent_equals_serial() {
    let gains = [0.5, 1.0, 1.5, 2.0, 2.5, 3.0];
    let serial: Vec<_> = gains.iter().map(|&g| run_one(g)).collect();
    let parallel: Vec<_> = std::thread::scope(|s| {
        let hs: Vec<_> = gains.iter().map(|&g| s.spawn(move || run_one(g))).collect();
        hs.into_iter().map(|h| h.join().unwrap()).collect()
    });
    assert_eq!(serial, parallel);
    assert_ne!(serial[0], serial[1]);
}

#[test]
fn instantiate_step_free_on_different_threads() {
    let f = std::thread::spawn(|| Fmu::new("hop")).join().unwrap();
    let f = std::thread::spawn(move || {
        f.init(0.0);
        f.run(0.0, 0.01, 10);
        f
    })
    .join()
    .unwrap();
    let count = std::thread::spawn(move || {
        let c = f.get_integer(VR_COUNT);
        drop(f);
        c
    })
    .join()
    .unwrap();
    assert_eq!(count, Ok(10));
}
