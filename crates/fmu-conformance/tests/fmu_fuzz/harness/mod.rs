//! Makes a case's calls against a packaged FMU and checks each one: its status against the
//! oracle, the log (every error explained, no double printed in full), and after every success
//! the invariants: all Reals finite, Booleans 0 or 1, and for the controller u1..u4 within
//! [pwm_min, pwm_max] once initialised.

use std::ffi::{c_int, CString};
use std::ptr;
use std::time::Duration;

use fmi2::types::{FmiString, FmuStatePtr};
use fmi2_description::model::{Causality, Initial, ScalarVariable, VarType, Variability};

use super::buffers::{self, Edited};
use super::ops::*;
use super::oracle::{legal, succeeded, Call, Expect, Known, Phase};
use super::watchdog;
use fmu_conformance::{
    status_name, Api, Entry, Fmu, Instance, Opts, Sink, CONTROLLER, CS, ERROR, ME, OK,
};

mod calls;
mod states;
mod values;

/// A call slower than this fails its case (release FMUs; one doStep is bounded by design, to
/// well under a second; the margin is for a loaded machine).
pub const SOFT_LIMIT: Duration = Duration::from_secs(10);
/// A log message with this many digits in a row prints a double in full.
const DIGIT_RUN: usize = 25;

/// What the harness needs of one FMU, computed once.
pub struct Target {
    pub fmu: &'static Fmu,
    reals: Vec<ScalarVariable>,
    integers: Vec<ScalarVariable>,
    booleans: Vec<ScalarVariable>,
    real_vrs: Vec<u32>,
    integer_vrs: Vec<u32>,
    boolean_vrs: Vec<u32>,
    categories: Vec<CString>,
    /// Controller only: VRs of u1..u4, pwm_min, pwm_max.
    pwm: Option<([u32; 4], u32, u32)>,
    /// A serialized state of the other FMU (must be refused).
    other_buffer: Vec<u8>,
}

impl Target {
    pub fn new(fmu: &'static Fmu) -> Target {
        let of = |ty| -> Vec<ScalarVariable> {
            fmu.variables()
                .iter()
                .filter(|v| v.var_type() == Some(ty))
                .cloned()
                .collect()
        };
        let reals = of(VarType::Real);
        let integers = of(VarType::Integer);
        let booleans = of(VarType::Boolean);
        let vrs = |v: &[ScalarVariable]| v.iter().map(|v| v.value_reference).collect::<Vec<_>>();
        let pwm = (fmu.id == CONTROLLER).then(|| {
            (
                [fmu.vr("u1"), fmu.vr("u2"), fmu.vr("u3"), fmu.vr("u4")],
                fmu.vr("pwm_min"),
                fmu.vr("pwm_max"),
            )
        });
        let other = Instance::new(fmu.other());
        other.init();
        let s = other.get_state();
        let other_buffer = other.serialize(s);
        other.free_state(s);
        Target {
            fmu,
            real_vrs: vrs(&reals),
            integer_vrs: vrs(&integers),
            boolean_vrs: vrs(&booleans),
            reals,
            integers,
            booleans,
            categories: fmu
                .log_categories()
                .into_iter()
                .map(|c| CString::new(c).unwrap())
                .collect(),
            pwm,
            other_buffer,
        }
    }

    fn declared(&self, ty: Ty) -> &[ScalarVariable] {
        match ty {
            Ty::Real => &self.reals,
            Ty::Integer => &self.integers,
            Ty::Boolean => &self.booleans,
            Ty::String => &[],
        }
    }

    /// The variable picked, or None for a value reference the type does not have.
    fn pick(&self, ty: Ty, p: VrPick) -> (u32, Option<&ScalarVariable>) {
        let vars = self.declared(ty);
        match p {
            VrPick::Declared(k) if !vars.is_empty() => {
                let v = &vars[k as usize % vars.len()];
                (v.value_reference, Some(v))
            }
            VrPick::Declared(_) => (self.fmu.unknown_vr(), None),
            VrPick::Unknown(vr) => match vars.iter().find(|v| v.value_reference == vr) {
                Some(v) => (vr, Some(v)),
                None => (vr, None),
            },
        }
    }
}

/// Every declared value, Reals as bits.
#[derive(Debug, Clone, PartialEq)]
struct Values {
    reals: Vec<u64>,
    integers: Vec<i32>,
    booleans: Vec<c_int>,
}

#[derive(Debug, Clone)]
struct StateRec {
    known: Known,
    /// The values when the state was taken; None for a tampered buffer's state.
    values: Option<Values>,
}

struct HandleRec {
    ptr: FmuStatePtr,
    live: bool,
    rec: StateRec,
}

struct BufRec {
    bytes: Vec<u8>,
    rec: StateRec,
}

/// Memory that is no FMU state of anyone's.
struct Junk([u64; 16]);

impl Junk {
    fn ptr(&mut self) -> FmuStatePtr {
        self.0.as_mut_ptr().cast()
    }
}

pub struct Run<'a> {
    t: &'a Target,
    inst: Option<Instance>,
    known: Known,
    /// Values right after instantiation (fmi2Reset must bring them back).
    fresh: Option<Values>,
    handles: Vec<HandleRec>,
    /// Kept across instances of the same FMU: deserialising into another instance is legal.
    buffers: Vec<BufRec>,
    junk: Box<Junk>,
    /// The calls made so far in this case, for the failure message.
    trace: Vec<String>,
    /// What the last checked call logged, for the failure message.
    last_log: Vec<Entry>,
}

type Outcome = Result<(), String>;

impl<'a> Run<'a> {
    pub fn new(t: &'a Target) -> Run<'a> {
        Run {
            t,
            inst: None,
            known: Known::fresh(),
            fresh: None,
            handles: Vec::new(),
            buffers: Vec::new(),
            junk: Box::new(Junk([0x5A5A_5A5A_5A5A_5A5A; 16])),
            trace: Vec::new(),
            last_log: Vec::new(),
        }
    }

    fn fail(&self, what: &str, why: &str) -> String {
        let mut log = self.last_log.clone();
        if let Some(i) = &self.inst {
            log.extend(i.sink.entries());
        }
        let start = self.trace.len().saturating_sub(12);
        format!(
            "{}: {what}: {why}\nharness knows: {:?}\nlast calls:\n  {}\nlog of the last call: {log:#?}",
            self.t.fmu.id,
            self.known,
            self.trace[start..].join("\n  ")
        )
    }

    fn inst(&self) -> &Instance {
        self.inst.as_ref().expect("a live instance")
    }

    fn api(&self) -> &'static Api {
        let fmu: &'static Fmu = self.t.fmu;
        &fmu.api
    }

    /// Make one call, timed, and check its status and what it logged.
    fn call(
        &mut self,
        what: &str,
        expect: Expect,
        f: impl FnOnce() -> c_int,
    ) -> Result<c_int, String> {
        self.call_logged(what, expect, true, f)
    }

    /// As `call`; `logged` false for calls that have no instance to log through.
    fn call_logged(
        &mut self,
        what: &str,
        expect: Expect,
        logged: bool,
        f: impl FnOnce() -> c_int,
    ) -> Result<c_int, String> {
        self.trace.push(format!("{what} [{:?}]", self.known.phase));
        let (status, took) = watchdog::timed(what, f);
        if took > SOFT_LIMIT {
            return Err(self.fail(what, &format!("took {took:?}, more than {SOFT_LIMIT:?}")));
        }
        if let Some(why) = expect.judge(status) {
            return Err(self.fail(what, &why));
        }
        if logged {
            self.check_log(what, status)?;
        }
        let name = what.split('(').next().unwrap_or(what);
        watchdog::tally(format!(
            "{name} in {:?} -> {}",
            self.known.phase,
            status_name(status)
        ));
        if let Some(t) = self.trace.last_mut() {
            t.push_str(&format!(" -> {}", status_name(status)));
        }
        Ok(status)
    }

    /// Every fmi2Error comes with an error message; no message prints a double in full.
    fn check_log(&mut self, what: &str, status: c_int) -> Outcome {
        let Some(i) = &self.inst else { return Ok(()) };
        let entries = i.sink.entries();
        i.sink.clear();
        self.last_log = entries.clone();
        if status == ERROR && !entries.iter().any(|e| e.status == ERROR) {
            return Err(self.fail(what, "returned fmi2Error without logging an error"));
        }
        for e in &entries {
            let mut run = 0;
            if e.message.chars().any(|c| {
                run = if c.is_ascii_digit() { run + 1 } else { 0 };
                run >= DIGIT_RUN
            }) {
                return Err(self.fail(
                    what,
                    &format!("message prints a number in full: {:?}", e.message),
                ));
            }
        }
        Ok(())
    }

    fn read(&self) -> Result<Values, String> {
        let i = self.inst();
        let api = &i.fmu.api;
        let mut reals = vec![f64::NAN; self.t.real_vrs.len()];
        let mut integers = vec![i32::MIN; self.t.integer_vrs.len()];
        let mut booleans = vec![-7; self.t.boolean_vrs.len()];
        // SAFETY: arrays of matching lengths.
        let s = unsafe {
            [
                (api.get_real)(
                    i.c,
                    self.t.real_vrs.as_ptr(),
                    reals.len(),
                    reals.as_mut_ptr(),
                ),
                (api.get_integer)(
                    i.c,
                    self.t.integer_vrs.as_ptr(),
                    integers.len(),
                    integers.as_mut_ptr(),
                ),
                (api.get_boolean)(
                    i.c,
                    self.t.boolean_vrs.as_ptr(),
                    booleans.len(),
                    booleans.as_mut_ptr(),
                ),
            ]
        };
        if s != [OK; 3] {
            return Err(self.fail("reading every variable", &format!("statuses {s:?}")));
        }
        i.sink.clear();
        Ok(Values {
            reals: reals.iter().map(|r| r.to_bits()).collect(),
            integers,
            booleans,
        })
    }

    /// The safety invariants, checked after every successful call outside the Error state.
    fn check_invariants(&self, after: &str) -> Outcome {
        if self.inst.is_none() || self.known.phase == Phase::Error {
            return Ok(());
        }
        let v = self.read()?;
        for (var, bits) in self.t.reals.iter().zip(&v.reals) {
            let x = f64::from_bits(*bits);
            if !x.is_finite() {
                return Err(self.fail(after, &format!("{} = {x} after success", var.name)));
            }
        }
        for (var, b) in self.t.booleans.iter().zip(&v.booleans) {
            if *b != 0 && *b != 1 {
                return Err(self.fail(after, &format!("Boolean {} = {b}", var.name)));
            }
        }
        if let (Some((u, lo, hi)), Phase::StepComplete | Phase::Terminated) =
            (self.t.pwm, self.known.phase)
        {
            let get = |vr: u32| {
                let k = self.t.real_vrs.iter().position(|&x| x == vr).unwrap();
                f64::from_bits(v.reals[k])
            };
            let (lo, hi) = (get(lo), get(hi));
            for (k, vr) in u.iter().enumerate() {
                let x = get(*vr);
                if !(lo <= x && x <= hi) {
                    return Err(self.fail(
                        after,
                        &format!(
                            "u{} = {x:e} outside [pwm_min, pwm_max] = [{lo:e}, {hi:e}]",
                            k + 1
                        ),
                    ));
                }
            }
        }
        Ok(())
    }

    /// After a refused transition the FMU may have stayed where it was or gone to Error; ask
    /// it with the one call the layer refuses in Error only (fmi2GetFMUstate).
    fn probe_phase(&mut self) -> Outcome {
        let mut s: FmuStatePtr = ptr::null_mut();
        let c = self.inst().c;
        let api = self.api();
        let f = api.get_fmu_state;
        // SAFETY: live component, valid out-pointer holding NULL.
        let st = self.call("probe: fmi2GetFMUstate", Expect::Either, || unsafe {
            f(c, &mut s)
        })?;
        if st == ERROR {
            self.known.phase = Phase::Error;
            return Ok(());
        }
        let free = api.free_fmu_state;
        // SAFETY: the state just handed out.
        self.call("probe: fmi2FreeFMUstate", Expect::Ok, || unsafe {
            free(c, &mut s)
        })?;
        Ok(())
    }

    pub fn run(&mut self, case: &Case) -> Outcome {
        self.instantiate(false, false)?;
        for (k, op) in case.ops.iter().enumerate() {
            watchdog::set_op(k);
            self.op(op)?;
            if self.inst.is_some() {
                self.check_invariants(&format!("op #{k} {op:?}"))?;
            }
        }
        Ok(())
    }

    fn instantiate(&mut self, logging_on: bool, odd_resources: bool) -> Outcome {
        self.free_instance();
        let opts = Opts {
            name: "fuzz",
            logging_on,
            resources: odd_resources.then_some("http://example.org/%zz%20res"),
        };
        self.trace.push(format!(
            "fmi2Instantiate(logging {logging_on}, odd resources {odd_resources})"
        ));
        let i = Instance::try_with(self.t.fmu, opts).map_err(|sink| {
            self.fail("fmi2Instantiate", &format!("NULL: {:#?}", sink.entries()))
        })?;
        self.inst = Some(i);
        self.known = Known::fresh();
        self.fresh = Some(self.read()?);
        self.check_log("fmi2Instantiate", OK)
    }

    /// fmi2FreeInstance; the states still out go with it (the standard frees them with the instance) and are forgotten here.
    fn free_instance(&mut self) {
        if self.inst.take().is_some() {
            self.trace.push("fmi2FreeInstance".into());
        }
        self.handles.clear();
    }

    fn op(&mut self, op: &Op) -> Outcome {
        if let Op::Instantiate(how) = op {
            return match how {
                Instantiation::Valid {
                    logging_on,
                    odd_resources,
                } => self.instantiate(*logging_on, *odd_resources),
                other => self.refused_instantiation(*other),
            };
        }
        if let Op::NullComponent { which } = op {
            return self.null_component(*which);
        }
        if self.inst.is_none() {
            return Ok(()); // nothing to call until the next instantiation
        }
        match op {
            Op::Instantiate(_) | Op::NullComponent { .. } => unreachable!(),
            Op::FreeInstance => {
                self.free_instance();
                Ok(())
            }
            Op::Init { start } => {
                self.setup(None, *start, None)?;
                if self.known.phase == Phase::Instantiated {
                    self.enter()?;
                }
                if self.known.phase == Phase::InitializationMode {
                    self.exit()?;
                }
                Ok(())
            }
            Op::Run { steps, h } => {
                for _ in 0..*steps {
                    if self.known.phase != Phase::StepComplete {
                        break;
                    }
                    self.do_step(TimePick::Expected, *h, true)?;
                    self.check_invariants("fmi2DoStep in a run")?;
                }
                Ok(())
            }
            Op::SetDebugLogging {
                on,
                categories,
                null_array,
            } => self.set_debug_logging(*on, categories, *null_array),
            Op::Setup {
                tolerance,
                start,
                stop,
            } => self.setup(*tolerance, *start, *stop),
            Op::Enter => self.enter(),
            Op::Exit => self.exit(),
            Op::Terminate => self.terminate(),
            Op::Reset => self.reset(),
            Op::Get {
                ty,
                vrs,
                null_arrays,
            } => self.get(*ty, vrs, *null_arrays),
            Op::Set {
                ty,
                values,
                null_arrays,
            } => self.set(*ty, values, *null_arrays),
            Op::DoStep { t, h, no_set_prior } => self.do_step(*t, *h, *no_set_prior),
            Op::CancelStep => {
                let (c, f) = (self.inst().c, self.api().cancel_step);
                // SAFETY: live component.
                self.call("fmi2CancelStep", Expect::Error, || unsafe { f(c) })
                    .map(drop)
            }
            Op::StatusQuery {
                which,
                kind,
                null_value,
            } => self.status_query(*which, *kind, *null_value),
            Op::Unsupported { which } => self.unsupported(*which),
            Op::GetState(slot) => self.get_state(*slot),
            Op::SetState(h) => self.set_state(*h),
            Op::FreeState {
                handle,
                null_pointer,
            } => self.free_state(*handle, *null_pointer),
            Op::Serialize { handle, size } => self.serialize(*handle, *size),
            Op::Deserialize { buffer, edit, slot } => self.deserialize(*buffer, *edit, *slot),
        }
    }
}
