//! Every call must return in bounded time: an importer cannot interrupt one that hangs. A call
//! that takes longer than the soft limit fails its case like any other finding (and is shrunk);
//! one that has not
//! returned after the hard limit cannot be interrupted, so a watchdog thread prints the seed,
//! the sequence and the call, then ends the process.

use std::collections::BTreeMap;
use std::io::Write;
use std::sync::atomic::{AtomicU64, AtomicUsize, Ordering};
use std::sync::{Mutex, OnceLock};
use std::time::{Duration, Instant};

static BASE: OnceLock<Instant> = OnceLock::new();
/// Nanoseconds since BASE when the running call started, 0 when none runs.
static STARTED: AtomicU64 = AtomicU64::new(0);
static OP: AtomicUsize = AtomicUsize::new(0);
static CALL: Mutex<String> = Mutex::new(String::new());
static CONTEXT: Mutex<String> = Mutex::new(String::new());

fn now_ns() -> u64 {
    BASE.get_or_init(Instant::now).elapsed().as_nanos() as u64 + 1
}

/// Start the watchdog (once per process).
pub fn start(hard_limit: Duration) {
    static STARTED_ONCE: OnceLock<()> = OnceLock::new();
    STARTED_ONCE.get_or_init(|| {
        now_ns();
        std::thread::spawn(move || loop {
            std::thread::sleep(Duration::from_millis(100));
            let started = STARTED.load(Ordering::Relaxed);
            if started != 0 && now_ns().saturating_sub(started) > hard_limit.as_nanos() as u64 {
                let context = CONTEXT.lock().map(|c| c.clone()).unwrap_or_default();
                let call = CALL.lock().map(|c| c.clone()).unwrap_or_default();
                // Straight to the file descriptor: the test harness captures `eprintln!`.
                let _ = writeln!(
                    std::io::stderr(),
                    "\nFMU call-sequence fuzzer: {call} has not returned after {hard_limit:?} \
                     (op #{} of the case below); stopping the process.\n{context}",
                    OP.load(Ordering::Relaxed)
                );
                std::process::exit(2);
            }
        });
    });
}

/// What to print if a call hangs: the seed and the case being run.
pub fn set_context(text: String) {
    if let Ok(mut c) = CONTEXT.lock() {
        *c = text;
    }
}

pub fn set_op(index: usize) {
    OP.store(index, Ordering::Relaxed);
}

/// Run one call, `what`, returning its result and how long it took.
pub fn timed<R>(what: &str, f: impl FnOnce() -> R) -> (R, Duration) {
    if let Ok(mut c) = CALL.lock() {
        c.clear();
        c.push_str(what);
    }
    let t0 = Instant::now();
    STARTED.store(now_ns(), Ordering::Relaxed);
    let r = f();
    STARTED.store(0, Ordering::Relaxed);
    let took = t0.elapsed();
    if let Ok(mut slowest) = SLOWEST.lock() {
        if took > slowest.0 {
            *slowest = (took, what.to_string());
        }
    }
    (r, took)
}

/// The slowest call so far and how long it took.
static SLOWEST: Mutex<(Duration, String)> = Mutex::new((Duration::ZERO, String::new()));

pub fn slowest() -> (Duration, String) {
    SLOWEST.lock().map(|s| s.clone()).unwrap_or_default()
}

/// How often each (call, phase, status) came up: printed at the end, to see what a run reached.
static TALLY: Mutex<BTreeMap<String, u64>> = Mutex::new(BTreeMap::new());

pub fn tally(key: String) {
    if let Ok(mut t) = TALLY.lock() {
        *t.entry(key).or_default() += 1;
    }
}

pub fn tally_report() -> String {
    let t = TALLY.lock().map(|t| t.clone()).unwrap_or_default();
    t.iter().map(|(k, n)| format!("{n:>8}  {k}\n")).collect()
}
