//! Call-sequence fuzzer for the PACKAGED FMUs (dist/*.fmu, loaded as an importer does): proptest
//! draws random sequences of every FMI 2.0 co-simulation call, with random value references
//! (unknown ones included), extreme and non-finite values, NULL and empty arrays, random t and
//! h, FMU states got, set, freed, serialised and given back corrupted or tampered and resealed.
//! Each status is checked against what the standard and the project's rules require in the
//! state the instance is in, and after every success the safety invariants (README, "Safety
//! invariants"): outputs finite, u1..u4 within [pwm_min, pwm_max]. See tests/fmu_fuzz/.
//!
//! Bounded run in `cargo test` (about a minute in a debug build). Environment:
//! - `FUZZ_SEED=<u64>`: the seed (every failure prints it, so a run replays). The default is
//!   fixed, so the test command is reproducible anywhere; `FUZZ_SEED=random` draws a fresh one,
//!   as the long runs do.
//! - `FUZZ_CASES=<n>`: number of sequences (default 4000); `FUZZ_MAX_LEN=<n>`: calls per
//!   sequence (default 48).
//!
//! Long runs: `packaging/fuzz_fmus.sh --minutes N`.

mod fmu_fuzz;
use std::time::Duration;

use proptest::test_runner::{Config, RngSeed, TestError, TestRunner};

use fmu_conformance::all;
use fmu_fuzz::harness::{Run, Target};
use fmu_fuzz::{ops, watchdog};

/// A call that has not returned after this long stops the process (it cannot be interrupted).
const HARD_LIMIT: Duration = Duration::from_secs(60);

fn env<T: std::str::FromStr>(name: &str, default: T) -> T {
    match std::env::var(name) {
        Ok(v) => v
            .parse()
            .unwrap_or_else(|_| panic!("{name}={v} is not a valid value")),
        Err(_) => default,
    }
}

/// The test command's seed: fixed, so its result depends only on the code.
const DEFAULT_SEED: u64 = 0x6675_7a7a_5f66_6d75; // "fuzz_fmu"

fn random_seed() -> u64 {
    let t = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .unwrap();
    (t.as_nanos() as u64) ^ ((std::process::id() as u64) << 32)
}

#[test]
fn random_call_sequences_keep_the_standard_and_the_invariants() {
    let seed: u64 = match std::env::var("FUZZ_SEED").as_deref() {
        Ok("random") => random_seed(),
        _ => env("FUZZ_SEED", DEFAULT_SEED),
    };
    let cases: u32 = env("FUZZ_CASES", 4000);
    let max_len: usize = env("FUZZ_MAX_LEN", 48);
    let replay = format!(
        "replay: FUZZ_SEED={seed} FUZZ_CASES={cases} FUZZ_MAX_LEN={max_len} \
         cargo test --test fmu_fuzz_calls"
    );
    // Shown with --nocapture, and in every failure message.
    println!("FMU call-sequence fuzzer: seed {seed}, {cases} cases ({replay})");
    watchdog::start(HARD_LIMIT);
    let targets: Vec<Target> = all().into_iter().map(Target::new).collect();
    let config = Config {
        cases,
        rng_seed: RngSeed::Fixed(seed),
        failure_persistence: None,
        // Shrinking re-runs sequences; keep it bounded like everything else.
        max_shrink_iters: 4000,
        max_shrink_time: 120_000,
        ..Config::default()
    };
    let mut runner = TestRunner::new(config);
    let result = runner.run(&ops::case(max_len), |case| {
        watchdog::set_context(format!("seed {seed} ({replay}); case:\n{case:#?}"));
        Run::new(&targets[case.fmu])
            .run(&case)
            .map_err(proptest::test_runner::TestCaseError::fail)
    });
    println!(
        "calls made (name in phase -> status):\n{}",
        watchdog::tally_report()
    );
    let (took, call) = watchdog::slowest();
    println!("slowest call: {call}, {took:?}");
    match result {
        Ok(()) => {}
        Err(TestError::Fail(why, case)) => panic!(
            "FMU call-sequence fuzzer found a failure (seed {seed}; {replay}):\n{why}\n\
             minimal sequence, for {}:\n{:#?}",
            targets[case.fmu].fmu.id, case.ops
        ),
        Err(e) => panic!("FMU call-sequence fuzzer (seed {seed}): {e}"),
    }
}
