//! Thousands of instantiate/free cycles leak no memory, file descriptors or threads,
//! and fmi2FreeInstance frees the FMU states the importer never freed (the FMU owns them).
//! In their own test binary so that no other test's
//! allocations or files disturb the process-wide measurements; they take turns.

use std::ffi::CString;
use std::sync::Mutex;

use fmu_conformance::*;

/// Cycles of each FMU in each of the two measured halves.
const CYCLES: usize = 1000;
const WARM_UP: usize = 200;
/// Allowed heap growth over the second half's CYCLES cycles of both FMUs: 8 bytes a cycle (the
/// test harness's own buffers move by a few KiB). The smallest allocation malloc hands out takes
/// 32 bytes, so one lost allocation in every cycle (of either FMU, or of the importer) grows the
/// heap by at least 32 × CYCLES, four times this.
const HEAP_TOLERANCE: usize = 8 * CYCLES;
/// Allowed RSS growth over all 2 × CYCLES cycles: memory mapped outside malloc (a library loaded
/// again, a thread's stack) comes in pages, and one page a cycle is 8 MiB.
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

fn cycles(fmus: &[&'static Fmu], ks: std::ops::Range<usize>) {
    for k in ks {
        for &f in fmus {
            cycle(f, k);
        }
    }
}

/// The heap is measured after a first half, then after a second: what a first cycle or a
/// growing cache allocates once lands in the first half; a leak in every cycle lands in both.
#[test]
fn two_thousand_instantiate_free_cycles_leak_no_memory_fds_or_threads() {
    let _turn = MEASURING.lock().unwrap_or_else(|e| e.into_inner());
    let fmus = all();
    cycles(&fmus, 0..WARM_UP);
    let (rss0, fds0, threads0) = (rss_bytes(), open_fds(), threads());
    cycles(&fmus, WARM_UP..WARM_UP + CYCLES);
    let heap_half = heap_in_use();
    cycles(&fmus, WARM_UP + CYCLES..WARM_UP + 2 * CYCLES);
    let heap_end = heap_in_use();
    let (rss1, fds1, threads1) = (rss_bytes(), open_fds(), threads());
    let heap_growth = heap_end.saturating_sub(heap_half);
    assert!(
        heap_growth < HEAP_TOLERANCE,
        "the heap grew by {heap_growth} bytes over {CYCLES} cycles of each FMU \
         ({heap_half} -> {heap_end}): memory is lost in every cycle"
    );
    let growth = rss1.saturating_sub(rss0);
    assert!(
        growth <= RSS_TOLERANCE,
        "RSS grew by {growth} bytes over {} cycles of each FMU ({rss0} -> {rss1})",
        2 * CYCLES
    );
    assert_eq!(fds1, fds0, "open file descriptors changed");
    assert_eq!(threads1, threads0, "thread count changed");
}

const STATES: usize = 2000;

/// Bytes the C allocator has handed out and not had back, over all threads and arenas, in its
/// heaps and in the blocks it maps on its own (the FMUs and the importer allocate through it).
fn heap_in_use() -> usize {
    // SAFETY: mallinfo2 has no preconditions.
    let info = unsafe { libc::mallinfo2() };
    info.uordblks + info.hblkhd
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
        // 8 bytes a state: a leaked state is at least one allocation of malloc's (32 bytes),
        // and holds the model (hundreds of bytes).
        let growth = after.saturating_sub(before);
        assert!(
            growth < 8 * STATES,
            "{}: {growth} bytes still allocated after fmi2FreeInstance of an instance with \
             {STATES} FMU states out ({before} -> {after})",
            fmu.id
        );
    }
}
