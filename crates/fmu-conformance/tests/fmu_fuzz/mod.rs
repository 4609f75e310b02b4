//! The call-sequence fuzzer of the packaged FMUs (tests/fmu_fuzz_calls.rs): proptest draws
//! sequences of fmi2 calls (ops), the harness makes them against the `.so` from dist/ and checks
//! each status against the oracle and, after every success, the safety invariants.

pub mod buffers;
pub mod harness;
pub mod ops;
pub mod oracle;
pub mod watchdog;
