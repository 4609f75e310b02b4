//! FMU state: snapshot/restore, serialisation, and refusal of bad buffers.

mod common;

use std::ptr;

use common::toy::*;
use common::{Fmu, Toy};
use fmi2::abi;
use fmi2::types::FmuStatePtr;
use fmi2::Status;

fn started() -> Fmu {
    let f = Fmu::new("state");
    assert_eq!(f.set_real(VR_U, 0.8), Status::Ok);
    f.init(0.0);
    f.run(0.0, 0.01, 50);
    f
}

#[test]
fn get_step_set_step_reproduces() {
    let f = started();
    let s = f.get_state();
    let first = f.run(0.5, 0.01, 100);
    assert_eq!(f.set_state(s), Status::Ok);
    assert_eq!(f.get_integer(VR_COUNT), Ok(50));
    assert_eq!(f.run(0.5, 0.01, 100), first, "same bits after restore");
    // The restored clock: the next step must start where the snapshot stood.
    assert_eq!(f.set_state(s), Status::Ok);
    assert_eq!(f.step(1.5, 0.01), Status::Error);
    assert_eq!(f.step(0.5, 0.01), Status::Ok);
    f.free_state(s);
}

#[test]
fn get_into_existing_state_overwrites_it() {
    let f = started();
    let mut s = f.get_state();
    f.run(0.5, 0.01, 10);
    let y = f.get_real(VR_Y);
    assert_eq!(
        unsafe { abi::get_fmu_state::<Toy>(f.c, &mut s) },
        Status::Ok
    );
    f.run(0.6, 0.01, 10);
    assert_eq!(f.set_state(s), Status::Ok);
    assert_eq!(f.get_real(VR_Y), y);
    f.free_state(s);
}

#[test]
fn set_state_recovers_from_error_state() {
    let f = started();
    let s = f.get_state();
    let expected = f.run(0.5, 0.01, 20);
    assert_eq!(f.set_state(s), Status::Ok);
    // A model error in fmi2DoStep puts the instance into Error.
    assert_eq!(f.set_real(VR_U, 1000.0), Status::Ok);
    assert_eq!(f.step(0.5, 0.01), Status::Error);
    f.assert_logged(
        Status::Error,
        "fmi2DoStep: u = 1000: must be within [-100, 100]",
    );
    assert_eq!(f.step(0.5, 0.01), Status::Error);
    f.assert_logged(Status::Error, "fmi2DoStep in state Error");
    let mut probe: FmuStatePtr = ptr::null_mut();
    assert_eq!(
        unsafe { abi::get_fmu_state::<Toy>(f.c, &mut probe) },
        Status::Error,
        "no snapshot of an Error state"
    );
    // Restoring the snapshot is the standard's way out.
    assert_eq!(f.set_state(s), Status::Ok);
    assert_eq!(f.run(0.5, 0.01, 20), expected);
    f.free_state(s);
}

#[test]
fn snapshot_restores_the_phase() {
    let g = Fmu::new("init-state");
    assert_eq!(g.setup(0.0), Status::Ok);
    assert_eq!(g.enter(), Status::Ok);
    let si = g.get_state();
    assert_eq!(g.exit(), Status::Ok);
    assert_eq!(g.set_state(si), Status::Ok);
    assert_eq!(
        g.step(0.0, 0.1),
        Status::Error,
        "back in InitializationMode"
    );
    assert_eq!(g.exit(), Status::Ok);
    assert_eq!(g.step(0.0, 0.1), Status::Ok);
    g.free_state(si);
}

#[test]
fn free_null_is_harmless() {
    let f = started();
    unsafe {
        assert_eq!(abi::free_fmu_state::<Toy>(f.c, ptr::null_mut()), Status::Ok);
        let mut s: FmuStatePtr = ptr::null_mut();
        assert_eq!(abi::free_fmu_state::<Toy>(f.c, &mut s), Status::Ok);
        assert_eq!(
            abi::set_fmu_state::<Toy>(f.c, ptr::null_mut()),
            Status::Error
        );
        // A pointer that is not a state of ours is refused.
        let mut junk = [0u64; 8];
        assert_eq!(
            abi::set_fmu_state::<Toy>(f.c, junk.as_mut_ptr().cast()),
            Status::Error
        );
    }
    f.assert_logged(Status::Error, "not an FMU state of this FMU");
}

#[test]
fn serialize_deserialize_into_fresh_instance() {
    let f = started();
    let s = f.get_state();
    let bytes = f.serialize(s);
    let expected = f.run(0.5, 0.01, 100);
    let model_after = f.model();

    let g = Fmu::new("fresh");
    let s2 = g.deserialize(&bytes).expect("deserialize");
    assert_eq!(g.set_state(s2), Status::Ok);
    assert_eq!(g.get_integer(VR_COUNT), Ok(50));
    assert_eq!(g.run(0.5, 0.01, 100), expected);
    assert_eq!(g.model(), model_after);
    // Serialising again gives the same bytes.
    assert_eq!(g.serialize(s2), bytes);
    g.free_state(s2);
    f.free_state(s);
}

#[test]
fn wrong_buffer_size_is_refused() {
    let f = started();
    let s = f.get_state();
    let mut size = 0usize;
    assert_eq!(
        unsafe { abi::serialized_fmu_state_size::<Toy>(f.c, s, &mut size) },
        Status::Ok
    );
    let mut buf = vec![0u8; size - 1];
    assert_eq!(
        unsafe { abi::serialize_fmu_state::<Toy>(f.c, s, buf.as_mut_ptr().cast(), buf.len()) },
        Status::Error
    );
    f.assert_logged(Status::Error, "differs from fmi2SerializedFMUstateSize");
    f.free_state(s);
}

/// Recompute the trailing CRC after an edit, so a check behind it is reached.
fn reseal(b: &mut [u8]) {
    let n = b.len() - 4;
    let crc = crc32fast::hash(&b[..n]);
    b[n..].copy_from_slice(&crc.to_le_bytes());
}

#[test]
fn bad_buffers_are_refused_precisely() {
    let f = started();
    let s = f.get_state();
    let good = f.serialize(s);
    f.free_state(s);
    let guid_len = GUID.len();
    let payload_at = 8 + 2 + 2 + guid_len + 8;

    let cases: Vec<(&str, Vec<u8>, &str)> = vec![
        ("empty", vec![], "truncated: no header"),
        ("short header", good[..10].to_vec(), "truncated in header"),
        (
            "magic",
            {
                let mut b = good.clone();
                b[0] = b'X';
                b
            },
            "wrong magic bytes",
        ),
        (
            "version",
            {
                let mut b = good.clone();
                b[8] = 9;
                reseal(&mut b);
                b
            },
            "format version 9",
        ),
        ("truncated", good[..good.len() - 7].to_vec(), "wrong length"),
        (
            "trailing",
            {
                let mut b = good.clone();
                b.push(0);
                b
            },
            "wrong length",
        ),
        (
            "bit flip",
            {
                let mut b = good.clone();
                b[payload_at + 3] ^= 0x10;
                b
            },
            "corrupted: checksum",
        ),
        (
            "foreign guid",
            {
                let mut b = good.clone();
                b[12] = if b[12] == b'a' { b'b' } else { b'a' };
                reseal(&mut b);
                b
            },
            "belongs to another FMU or interface",
        ),
        (
            "bad payload",
            {
                // Valid frame, garbage payload of the same length.
                let mut b = good.clone();
                for x in &mut b[payload_at..payload_at + 9] {
                    *x = 0xff;
                }
                reseal(&mut b);
                b
            },
            "payload cannot be decoded",
        ),
    ];
    for (what, bytes, needle) in cases {
        let g = Fmu::new("bad");
        assert_eq!(g.deserialize(&bytes), Err(Status::Error), "{what}");
        g.assert_logged(Status::Error, needle);
    }
    // The untouched buffer still works.
    let g = Fmu::new("good");
    let s = g.deserialize(&good).unwrap();
    g.free_state(s);
}

#[test]
fn a_resealed_layer_state_must_meet_the_fresh_invariants() {
    let f = started();
    let s = f.get_state();
    let good = f.serialize(s);
    f.free_state(s);
    // The payload starts with the layer state: phase (1 byte), startTime, stopTime (tag 0:
    // none), time.
    let p = 8 + 2 + 2 + GUID.len() + 8;
    assert_eq!(good[p + 9], 0, "no stop time in this state");
    let time_at = p + 10;
    let edit = |at: usize, v: f64| {
        let mut b = good.clone();
        b[at..at + 8].copy_from_slice(&v.to_le_bytes());
        reseal(&mut b);
        b
    };
    let cases = [
        (edit(time_at, f64::NAN), "time = NaN: must be finite"),
        (edit(time_at, f64::INFINITY), "time = inf: must be finite"),
        (
            edit(p + 1, f64::INFINITY),
            "startTime = inf: must be finite",
        ),
        (
            {
                let mut b = good.clone();
                b[p] = 5; // Fatal
                reseal(&mut b);
                b
            },
            "phase = Fatal",
        ),
    ];
    for (bytes, needle) in cases {
        let g = Fmu::new("tampered layer");
        assert_eq!(g.deserialize(&bytes), Err(Status::Error), "{needle}");
        g.assert_logged(Status::Error, needle);
    }
    // Round-off may carry the clock below startTime (the fuzzer found it): still restorable.
    let h = Fmu::new("clock below start");
    h.init(1.0);
    assert_eq!(h.step(1.0 - 5e-10, 1e-12), Status::Ok);
    let s = h.get_state();
    let bytes = h.serialize(s);
    h.free_state(s);
    let s = h.deserialize(&bytes).expect("a reachable state restores");
    assert_eq!(h.set_state(s), Status::Ok);
    h.free_state(s);
    // The same edit with a legal value is taken.
    let g = Fmu::new("legal edit");
    let s = g.deserialize(&edit(time_at, 0.5)).unwrap();
    assert_eq!(g.set_state(s), Status::Ok);
    assert_eq!(g.step(0.5, 0.01), Status::Ok);
    g.free_state(s);
}

#[test]
fn the_model_judges_a_restored_state_by_its_exact_phase() {
    let f = started(); // stepped 50 times
    let s = f.get_state();
    let good = f.serialize(s);
    f.free_state(s);
    let p = 8 + 2 + 2 + GUID.len() + 8;
    let with_phase = |phase: u8| {
        let mut b = good.clone();
        b[p] = phase;
        reseal(&mut b);
        b
    };
    let g = Fmu::new("phase edited");
    assert_eq!(g.deserialize(&with_phase(1)), Err(Status::Error));
    g.assert_logged(
        Status::Error,
        "serialized FMU state refused: count = 50: a state in InitializationMode has not stepped",
    );
    // The same buffer claiming Error (also `initialized == false`) passes the toy's rule.
    let s = g.deserialize(&with_phase(4)).expect("an Error-phase state");
    g.free_state(s);
}
