//! Call-sequence fuzzer of the FMI 3.0 face of the packaged FMUs: proptest draws sequences of
//! FMI 3.0 calls (lifecycle, steps with random t and h, sets with extreme and non-finite values,
//! reads of random value references and sizes, NULL arrays, FMU states got, restored, freed,
//! serialised and handed back tampered, event mode). Each status must be an fmi3Status other
//! than Fatal; a call illegal in the state the instance is known to be in must be fmi3Error;
//! after every successful step the Float64 outputs are finite.
//!
//! Bounded in `cargo test`; `FUZZ3_SEED=<u64>` and `FUZZ3_CASES=<n>` replay or lengthen a run.

use std::ffi::c_void;

use proptest::prelude::*;
use proptest::test_runner::{Config, RngSeed, TestRunner};

use fmu_conformance::fmi3::{all3, Fmu3, Instance3};
use fmu_conformance::{ERROR, FATAL, OK};

#[derive(Debug, Clone)]
enum Op {
    Enter(f64),
    Exit,
    Step { skew: f64, h: f64 },
    Set { pick: usize, value: f64 },
    Get { vr: u32, extra: usize },
    NullGet,
    SaveState,
    RestoreState { pick: usize },
    FreeState { pick: usize },
    Reload { tamper: Option<usize> },
    EventMode,
    Terminate,
    Reset,
}

fn value() -> impl Strategy<Value = f64> {
    prop_oneof![
        -10.0..10.0f64,
        Just(f64::NAN),
        Just(f64::INFINITY),
        Just(-1e300),
        Just(0.0),
        Just(1e-3),
    ]
}

fn op() -> impl Strategy<Value = Op> {
    prop_oneof![
        value().prop_map(Op::Enter),
        Just(Op::Exit),
        (
            prop_oneof![Just(0.0), Just(0.0), Just(1e-3), Just(f64::NAN)],
            prop_oneof![
                Just(1e-3),
                Just(1e-3),
                Just(5e-4),
                Just(0.0),
                Just(-1.0),
                Just(f64::INFINITY)
            ]
        )
            .prop_map(|(skew, h)| Op::Step { skew, h }),
        (0..64usize, value()).prop_map(|(pick, value)| Op::Set { pick, value }),
        (0..200u32, 0..3usize).prop_map(|(vr, extra)| Op::Get { vr, extra }),
        Just(Op::NullGet),
        Just(Op::SaveState),
        (0..4usize).prop_map(|pick| Op::RestoreState { pick }),
        (0..4usize).prop_map(|pick| Op::FreeState { pick }),
        proptest::option::of(0..4096usize).prop_map(|tamper| Op::Reload { tamper }),
        Just(Op::EventMode),
        Just(Op::Terminate),
        Just(Op::Reset),
    ]
}

/// What the oracle knows of the instance's state; `Unknown` after a refusal that may have
/// left it in Error.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Known {
    Instantiated,
    Init,
    Step,
    Terminated,
    Unknown,
}

struct Run {
    f: &'static Fmu3,
    i: Instance3,
    known: Known,
    time: f64,
    states: Vec<(*mut c_void, Known, f64)>,
    settable: Vec<u32>,
    outputs: Vec<(u32, usize)>,
}

impl Run {
    fn status(&self, s: i32, what: &str) -> Result<i32, TestCaseError> {
        prop_assert!(
            (OK..FATAL).contains(&s),
            "{}: {what} returned {s}; log: {:#?}",
            self.f.fmu.id,
            self.i.log.entries()
        );
        Ok(s)
    }

    fn illegal_unless(&self, s: i32, legal: bool, what: &str) -> Result<(), TestCaseError> {
        if self.known != Known::Unknown && !legal {
            prop_assert_eq!(
                s,
                ERROR,
                "{}: {} in {:?} must be refused",
                self.f.fmu.id,
                what,
                self.known
            );
        }
        Ok(())
    }

    fn apply(&mut self, op: &Op) -> Result<(), TestCaseError> {
        let api = &self.f.api;
        let c = self.i.c;
        match *op {
            Op::Enter(start) => {
                let s = self.status(self.i.enter(start, None), "enter")?;
                self.illegal_unless(
                    s,
                    self.known == Known::Instantiated,
                    "fmi3EnterInitializationMode",
                )?;
                if s == OK {
                    self.known = Known::Init;
                    self.time = start;
                } else if self.known == Known::Instantiated && start.is_finite() {
                    self.known = Known::Unknown;
                }
            }
            Op::Exit => {
                let s = self.status(self.i.exit(), "exit")?;
                self.illegal_unless(s, self.known == Known::Init, "fmi3ExitInitializationMode")?;
                if s == OK {
                    self.known = Known::Step;
                } else if self.known == Known::Init {
                    self.known = Known::Unknown;
                }
            }
            Op::Step { skew, h } => {
                let (s, flags, last) = self.i.step(self.time + skew, h);
                let s = self.status(s, "fmi3DoStep")?;
                self.illegal_unless(s, self.known == Known::Step, "fmi3DoStep")?;
                prop_assert_eq!(flags, [0, 0, 0]);
                if s == OK || s == fmu_conformance::WARNING {
                    self.time = last;
                    for &(vr, n) in &self.outputs {
                        let v = self
                            .i
                            .get_f64(&[vr], n)
                            .map_err(|e| TestCaseError::fail(format!("read output {vr}: {e}")))?;
                        prop_assert!(
                            v.iter().all(|x| x.is_finite()),
                            "{}: output {} = {:?}",
                            self.f.fmu.id,
                            vr,
                            v
                        );
                    }
                } else if self.known == Known::Step && skew == 0.0 && h > 0.0 && h.is_finite() {
                    // A refused well-formed step is the model's: the instance may be in Error.
                    self.known = Known::Unknown;
                }
            }
            Op::Set { pick, value } => {
                let vr = self.settable[pick % self.settable.len()];
                let s = self.status(self.i.set_f64(&[vr], &[value]), "fmi3SetFloat64")?;
                if !value.is_finite() {
                    prop_assert_eq!(s, ERROR, "non-finite value accepted for {}", vr);
                }
            }
            Op::Get { vr, extra } => {
                let _ = self
                    .i
                    .get_f64(&[vr], 1 + extra)
                    .map_err(|s| self.status(s, "get"));
            }
            Op::NullGet => {
                // SAFETY: NULL arrays with counts: refused without being read.
                let s =
                    unsafe { (api.get_float64)(c, std::ptr::null(), 2, std::ptr::null_mut(), 2) };
                prop_assert_eq!(self.status(s, "NULL get")?, ERROR);
            }
            Op::SaveState => {
                let mut st = std::ptr::null_mut();
                // SAFETY: a live instance, valid out-pointer.
                let s = self.status(unsafe { (api.get_fmu_state)(c, &mut st) }, "get state")?;
                if s == OK {
                    self.states.push((st, self.known, self.time));
                }
            }
            Op::RestoreState { pick } => {
                if let Some(&(st, known, time)) = self.states.get(pick) {
                    // SAFETY: a state of this instance (or one freed: then refused).
                    let s = self.status(unsafe { (api.set_fmu_state)(c, st) }, "set state")?;
                    if s == OK {
                        self.known = known;
                        self.time = time;
                    }
                }
            }
            Op::FreeState { pick } => {
                if pick < self.states.len() {
                    let (mut st, _, _) = self.states.remove(pick);
                    // SAFETY: a state of this instance.
                    prop_assert_eq!(
                        self.status(unsafe { (api.free_fmu_state)(c, &mut st) }, "free")?,
                        OK
                    );
                    prop_assert!(st.is_null());
                }
            }
            Op::Reload { tamper } => {
                if let Some(&(st, known, time)) = self.states.last() {
                    let mut bytes = self.i.serialize(st);
                    if let Some(k) = tamper {
                        let n = bytes.len();
                        bytes[k % n] ^= 0x5a;
                    }
                    let (s, new) = self.i.deserialize(&bytes);
                    let s = self.status(s, "deserialize")?;
                    if tamper.is_some() {
                        prop_assert_eq!(s, ERROR, "a tampered state was accepted");
                    } else {
                        prop_assert_eq!(s, OK);
                        self.states.push((new, known, time));
                    }
                }
            }
            Op::EventMode => {
                // SAFETY: a live instance.
                prop_assert_eq!(
                    self.status(unsafe { (api.enter_event_mode)(c) }, "event mode")?,
                    ERROR
                );
            }
            Op::Terminate => {
                // SAFETY: a live instance.
                let s = self.status(unsafe { (api.terminate)(c) }, "terminate")?;
                self.illegal_unless(s, self.known == Known::Step, "fmi3Terminate")?;
                if s == OK {
                    self.known = Known::Terminated;
                }
            }
            Op::Reset => {
                // SAFETY: a live instance.
                prop_assert_eq!(self.status(unsafe { (api.reset)(c) }, "reset")?, OK);
                self.known = Known::Instantiated;
                self.time = 0.0;
            }
        }
        Ok(())
    }
}

fn run(f: &'static Fmu3, ops: &[Op]) -> Result<(), TestCaseError> {
    let settable = f
        .variables_with("causality=\"parameter\"")
        .into_iter()
        .chain(f.variables_with("causality=\"input\""))
        .filter(|(name, _, n)| *n == 1 && f.xml.contains(&format!("<Float64 name=\"{name}\"")))
        .map(|(_, vr, _)| vr)
        .collect();
    let outputs = f
        .variables_with("causality=\"output\"")
        .into_iter()
        .filter(|(name, _, _)| f.xml.contains(&format!("<Float64 name=\"{name}\"")))
        .map(|(_, vr, n)| (vr, n))
        .collect();
    let mut r = Run {
        f,
        i: Instance3::new(f),
        known: Known::Instantiated,
        time: 0.0,
        states: Vec::new(),
        settable,
        outputs,
    };
    for op in ops {
        r.apply(op)?;
    }
    Ok(())
}

#[test]
fn random_fmi3_call_sequences_keep_the_standard_and_the_invariants() {
    let seed: u64 = std::env::var("FUZZ3_SEED")
        .ok()
        .map_or(0x6675_7a7a_335f_6d75, |v| v.parse().expect("FUZZ3_SEED"));
    let cases: u32 = std::env::var("FUZZ3_CASES")
        .ok()
        .map_or(300, |v| v.parse().expect("FUZZ3_CASES"));
    for f in all3() {
        let config = Config {
            cases,
            rng_seed: RngSeed::Fixed(seed),
            failure_persistence: None,
            ..Config::default()
        };
        let mut runner = TestRunner::new(config);
        let result = runner.run(&proptest::collection::vec(op(), 1..40), |ops| run(f, &ops));
        if let Err(e) = result {
            panic!("{}: {e}\nreplay: FUZZ3_SEED={seed} FUZZ3_CASES={cases} cargo test --test fmu3_fuzz_calls", f.fmu.id);
        }
    }
}
