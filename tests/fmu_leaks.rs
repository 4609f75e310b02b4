//! Thousands of instantiate/free cycles leak no memory, file descriptors or threads
//! (checklist item 22). Alone in its own test binary so that no other test's allocations or
//! files disturb the process-wide measurements.

mod fmu_support;

use std::ffi::CString;

use fmu_support::*;

const CYCLES: usize = 2000;
const WARM_UP: usize = 200;
/// Allowed RSS growth over CYCLES cycles of both FMUs. One leaked instance or FMU state per
/// cycle would be at least a few hundred bytes × 4000, i.e. well above this.
const RSS_TOLERANCE: u64 = 1 << 20;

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
