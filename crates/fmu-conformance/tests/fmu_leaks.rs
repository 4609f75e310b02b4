//! Thousands of instantiate/free cycles leak no memory, file descriptors or threads,
//! and fmi2FreeInstance frees the FMU states the importer never freed (the FMU owns them).
//! In their own test binary so that no other test's
//! allocations or files disturb the process-wide measurements; they take turns.

use std::ffi::CString;
use std::sync::Mutex;

use fmu_conformance::*;

const CYCLES: usize = 2000;
const WARM_UP: usize = 200;
/// Allowed RSS growth over CYCLES cycles of both FMUs. One leaked instance or FMU state per
/// cycle would be at least a few hundred bytes × 4000, i.e. well above this.
const RSS_TOLERANCE: u64 = 1 << 20;

/// Each test measures the whole process: one at a time.
static MEASURING: Mutex<()> = Mutex::new(());

fn rss_bytes() -> u64 {
    let statm = std::fs::read_to_string("/proc/self/statm").unwrap();
    let resident: u64 = statm.split_whitespace().nth(1).unwrap().parse().unwrap();
    // SAFETY: sysconf has no preconditions.
    let page = unsafe { libc::sysconf(libc::_SC_PAGESIZE) } as u64;
    resident * page
}

fn open_fds() -> usize {
    std::fs::read_dir("/proc/self/fd").unwrap().count()
}

fn threads() -> usize {
    let status = std::fs::read_to_string("/proc/self/status").unwrap();
    status
        .lines()
        .find_map(|l| l.strip_prefix("Threads:"))
        .unwrap()
        .trim()
        .parse()
        .unwrap()
}

/// One importer's life of an instance, touching every allocating path: logging, parameter
/// setting, init, steps, FMU state get/serialise/deserialise/free, a refused call, and a
/// refused instantiation.
fn cycle(fmu: &'static Fmu, k: usize) {
    let i = Instance::with(
        fmu,
        Opts {
            name: "leak check",
            logging_on: k & 1 == 0,
            resources: Some("file:///tmp/res%20dir"),
        },
    );
    i.init();
    i.run(0.0, 1e-3, 3, k as f64);
    let s = i.get_state();
    let bytes = i.serialize(s);
    let s2 = i.deserialize(&bytes).unwrap();
    i.expect(i.set_state(s2), OK, "fmi2SetFMUstate");
    i.free_state(s2);
    i.free_state(s);
    assert_eq!(i.get_reals(&[fmu.unknown_vr()]), Err(ERROR));
    i.expect(i.terminate(), OK, "fmi2Terminate");
    drop(i);
    let sink = Sink::new();
    let c = fmu.instantiate_raw(
        Some(c"x"),
        CS,
        Some(&CString::new("{bad}").unwrap()),
        None,
        &sink,
        true,
    );
    assert!(c.is_null());
}

#[test]
fn two_thousand_instantiate_free_cycles_leak_no_memory_fds_or_threads() {
    let _turn = MEASURING.lock().unwrap_or_else(|e| e.into_inner());
    let fmus = all();
    for k in 0..WARM_UP {
        for &f in &fmus {
            cycle(f, k);
        }
    }
    let (rss0, fds0, threads0) = (rss_bytes(), open_fds(), threads());
    for k in 0..CYCLES {
        for &f in &fmus {
            cycle(f, k);
        }
    }
    let (rss1, fds1, threads1) = (rss_bytes(), open_fds(), threads());
    let growth = rss1.saturating_sub(rss0);
    assert!(
        growth <= RSS_TOLERANCE,
        "RSS grew by {growth} bytes over {CYCLES} cycles of each FMU ({rss0} -> {rss1})"
    );
    assert_eq!(fds1, fds0, "open file descriptors changed");
    assert_eq!(threads1, threads0, "thread count changed");
}

const STATES: usize = 2000;

/// Bytes the C allocator has handed out and not had back, over all threads (the FMUs allocate
/// through it).
fn heap_in_use() -> usize {
    // SAFETY: mallinfo2 has no preconditions.
    unsafe { libc::mallinfo2() }.uordblks
}

/// An instance that hands out STATES FMU states (GetFMUstate and DeSerializeFMUstate) and is
/// freed with every one of them still out.
fn instance_freed_with_its_states_out(fmu: &'static Fmu) {
    let i = Instance::new(fmu);
    i.init();
    i.run(0.0, 1e-3, 3, 0.0);
    let first = i.get_state();
    let bytes = i.serialize(first);
    let mut states = vec![first];
    for k in 1..STATES {
        states.push(if k % 2 == 0 {
            i.get_state()
        } else {
            i.deserialize(&bytes).unwrap()
        });
    }
    drop(i); // fmi2FreeInstance; the importer never calls fmi2FreeFMUstate
}

#[test]
fn free_instance_frees_the_fmu_states_the_importer_never_freed() {
    let _turn = MEASURING.lock().unwrap_or_else(|e| e.into_inner());
    for fmu in all() {
        instance_freed_with_its_states_out(fmu); // one-time allocations happen here
        let before = heap_in_use();
        instance_freed_with_its_states_out(fmu);
        let after = heap_in_use();
        // A leaked state holds at least the model (hundreds of bytes): 2000 of them are MBs.
        let growth = after.saturating_sub(before);
        assert!(
            growth < 256 << 10,
            "{}: {growth} bytes still allocated after fmi2FreeInstance of an instance with \
             {STATES} FMU states out ({before} -> {after})",
            fmu.id
        );
    }
}
