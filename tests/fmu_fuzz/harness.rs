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
use crate::fmu_support::{
    status_name, Api, Entry, Fmu, Instance, Opts, Sink, CONTROLLER, CS, ERROR, ME, OK,
};

/// A call slower than this fails its case (release FMUs; one doStep is bounded by design).
pub const SOFT_LIMIT: Duration = Duration::from_secs(5);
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

/// FMI 2.0 2.2.7: which variables fmi2Set* may change in which state.
fn settable(v: &ScalarVariable, phase: Phase) -> bool {
    if v.variability == Variability::Constant {
        return false;
    }
    let exact_or_approx = match v.initial {
        Some(Initial::Exact | Initial::Approx) => true,
        Some(Initial::Calculated) => false,
        None => v.causality == Causality::Parameter,
    };
    match phase {
        Phase::Instantiated | Phase::InitializationMode => {
            exact_or_approx || v.causality == Causality::Input
        }
        Phase::StepComplete => {
            v.causality == Causality::Input
                || (v.causality == Causality::Parameter && v.variability == Variability::Tunable)
        }
        Phase::Terminated | Phase::Error => false,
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

    /// fmi2FreeInstance; the states still out go with it (item 9) and are forgotten here.
    fn free_instance(&mut self) {
        if self.inst.take().is_some() {
            self.trace.push("fmi2FreeInstance".into());
        }
        self.handles.clear();
    }

    fn refused_instantiation(&mut self, how: Instantiation) -> Outcome {
        let fmu = self.t.fmu;
        let sink = Sink::new();
        let guid = CString::new(fmu.guid()).unwrap();
        let wrong = CString::new("{00000000-0000-0000-0000-000000000000}").unwrap();
        let (name, ty, g) = match how {
            Instantiation::WrongGuid => (Some(c"fuzz"), CS, Some(wrong.as_c_str())),
            Instantiation::ModelExchange => (Some(c"fuzz"), ME, Some(guid.as_c_str())),
            Instantiation::BadType(t) => {
                let t = if t == ME || t == CS { 7 } else { t };
                (Some(c"fuzz"), t, Some(guid.as_c_str()))
            }
            Instantiation::NullName => (None, CS, Some(guid.as_c_str())),
            Instantiation::EmptyName => (Some(c""), CS, Some(guid.as_c_str())),
            Instantiation::NullGuid => (Some(c"fuzz"), CS, None),
            Instantiation::NullCallbacks | Instantiation::Valid { .. } => {
                (Some(c"fuzz"), CS, Some(guid.as_c_str()))
            }
        };
        let what = format!("fmi2Instantiate({how:?})");
        self.trace.push(what.clone());
        let (c, _) = watchdog::timed(&what, || match how {
            // SAFETY: valid strings; NULL callbacks, which the FMU must refuse.
            Instantiation::NullCallbacks => unsafe {
                (fmu.api.instantiate)(
                    c"fuzz".as_ptr(),
                    CS,
                    guid.as_ptr(),
                    ptr::null(),
                    ptr::null(),
                    0,
                    0,
                )
            },
            _ => fmu.instantiate_raw(name, ty, g, None, &sink, false),
        });
        if !c.is_null() {
            // SAFETY: what the FMU just returned.
            unsafe { (fmu.api.free_instance)(c) };
            return Err(self.fail(&what, "returned an instance"));
        }
        let explained = sink.entries().iter().any(|e| e.status == ERROR);
        if !matches!(how, Instantiation::NullCallbacks) && !explained {
            return Err(self.fail(&what, "returned NULL without logging why"));
        }
        Ok(())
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

    fn null_component(&mut self, which: u8) -> Outcome {
        let api = &self.t.fmu.api;
        let n = ptr::null_mut();
        let vr = 1u32;
        let mut x = 0.0;
        let mut s: FmuStatePtr = ptr::null_mut();
        let what = format!("call #{} with a NULL component", which % 8);
        // SAFETY: a NULL component, which every call must refuse without touching anything.
        let st = self.call_logged(&what, Expect::Error, false, || unsafe {
            match which % 8 {
                0 => (api.do_step)(n, 0.0, 1e-3, 1),
                1 => (api.get_real)(n, &vr, 1, &mut x),
                2 => (api.set_real)(n, &vr, 1, &x),
                3 => (api.enter_initialization_mode)(n),
                4 => (api.terminate)(n),
                5 => (api.reset)(n),
                6 => (api.get_fmu_state)(n, &mut s),
                _ => {
                    (api.free_instance)(n);
                    ERROR
                }
            }
        });
        st.map(drop)
    }

    fn set_debug_logging(
        &mut self,
        on: bool,
        categories: &[Category],
        null_array: bool,
    ) -> Outcome {
        let cats = &self.t.categories;
        let unknown = c"logNothingLikeThis";
        let ptrs: Vec<FmiString> = categories
            .iter()
            .map(|c| match c {
                Category::Declared(k) if !cats.is_empty() => {
                    cats[*k as usize % cats.len()].as_ptr()
                }
                Category::Declared(_) | Category::Unknown => unknown.as_ptr(),
                Category::Null => ptr::null(),
            })
            .collect();
        let bad = ptrs.iter().any(|p| p.is_null() || *p == unknown.as_ptr());
        let null_array = null_array && !ptrs.is_empty();
        let expect = if bad || null_array {
            Expect::Error
        } else {
            Expect::Ok
        };
        let (c, f) = (self.inst().c, self.api().set_debug_logging);
        let arr = if null_array {
            ptr::null()
        } else {
            ptrs.as_ptr()
        };
        let what = format!("fmi2SetDebugLogging({on}, {categories:?}, null array {null_array})");
        // SAFETY: an array of ptrs.len() C strings or NULLs (or a NULL array, refused).
        self.call(&what, expect, || unsafe {
            f(c, on as c_int, ptrs.len(), arr)
        })
        .map(drop)
    }

    fn setup(&mut self, tolerance: Option<f64>, start: f64, stop: Option<f64>) -> Outcome {
        let good = start.is_finite() && stop.is_none_or(|s| s.is_finite() && s >= start);
        let expect = match (legal(Call::Setup, self.known.phase), good) {
            (true, true) => Expect::Ok,
            _ => Expect::Error,
        };
        let (c, f) = (self.inst().c, self.api().setup_experiment);
        let what =
            format!("fmi2SetupExperiment(tol {tolerance:?}, start {start:e}, stop {stop:?})");
        // SAFETY: live component.
        let st = self.call(&what, expect, || unsafe {
            f(
                c,
                tolerance.is_some() as c_int,
                tolerance.unwrap_or(0.0),
                start,
                stop.is_some() as c_int,
                stop.unwrap_or(0.0),
            )
        })?;
        if succeeded(st) {
            self.known.start = start;
            self.known.stop = stop;
            self.known.time = start;
            self.known.ordinary &= start.abs() < 1e6 && stop.is_none();
        }
        Ok(())
    }

    /// Enter or Exit: fmi2OK when everything so far was ordinary; a refusal may leave Error.
    fn transition(&mut self, call: Call, what: &str, to: Phase) -> Outcome {
        let legal = legal(call, self.known.phase);
        let expect = match (legal, self.known.ordinary) {
            (false, _) => Expect::Error,
            (true, true) => Expect::Ok,
            (true, false) => Expect::Either,
        };
        let c = self.inst().c;
        let api = self.api();
        let f = if call == Call::Enter {
            api.enter_initialization_mode
        } else {
            api.exit_initialization_mode
        };
        // SAFETY: live component.
        let st = self.call(what, expect, || unsafe { f(c) })?;
        if !legal {
            return Ok(());
        }
        if succeeded(st) {
            self.known.phase = to;
            self.known.time = self.known.start;
            Ok(())
        } else {
            self.probe_phase()
        }
    }

    fn enter(&mut self) -> Outcome {
        self.transition(
            Call::Enter,
            "fmi2EnterInitializationMode",
            Phase::InitializationMode,
        )
    }

    fn exit(&mut self) -> Outcome {
        self.transition(
            Call::Exit,
            "fmi2ExitInitializationMode",
            Phase::StepComplete,
        )
    }

    fn terminate(&mut self) -> Outcome {
        let legal = legal(Call::Terminate, self.known.phase);
        let (c, f) = (self.inst().c, self.api().terminate);
        // SAFETY: live component.
        let st = self.call(
            "fmi2Terminate",
            if legal { Expect::Ok } else { Expect::Error },
            || unsafe { f(c) },
        )?;
        if legal && succeeded(st) {
            self.known.phase = Phase::Terminated;
        }
        Ok(())
    }

    fn reset(&mut self) -> Outcome {
        let (c, f) = (self.inst().c, self.api().reset);
        // SAFETY: live component.
        self.call("fmi2Reset", Expect::Ok, || unsafe { f(c) })?;
        self.known = Known::fresh();
        let now = self.read()?;
        if Some(&now) != self.fresh.as_ref() {
            return Err(self.fail(
                "fmi2Reset",
                "values differ from those right after instantiation",
            ));
        }
        Ok(())
    }

    fn get(&mut self, ty: Ty, picks: &[VrPick], null_arrays: bool) -> Outcome {
        let picked: Vec<(u32, bool)> = picks
            .iter()
            .map(|p| {
                let (vr, var) = self.t.pick(ty, *p);
                (vr, var.is_some())
            })
            .collect();
        let vrs: Vec<u32> = picked.iter().map(|p| p.0).collect();
        let n = vrs.len();
        let null = null_arrays && n > 0;
        let expect = if null || picked.iter().any(|p| !p.1) {
            Expect::Error
        } else {
            Expect::Ok
        };
        let what = format!(
            "fmi2Get{ty:?}({vrs:?}{})",
            if null { ", NULL arrays" } else { "" }
        );
        let (c, api) = (self.inst().c, self.api());
        let vr_ptr = if null { ptr::null() } else { vrs.as_ptr() };
        let mut reals = vec![f64::NAN; n];
        let mut ints = vec![-7; n];
        let mut strs: Vec<FmiString> = vec![ptr::null(); n];
        let (gr, gi, gb, gs) = (
            api.get_real,
            api.get_integer,
            api.get_boolean,
            api.get_string,
        );
        // SAFETY: arrays of n elements (or NULL arrays, which must be refused).
        let st = self.call(&what, expect, || unsafe {
            match ty {
                Ty::Real => gr(
                    c,
                    vr_ptr,
                    n,
                    if null {
                        ptr::null_mut()
                    } else {
                        reals.as_mut_ptr()
                    },
                ),
                Ty::Integer => gi(
                    c,
                    vr_ptr,
                    n,
                    if null {
                        ptr::null_mut()
                    } else {
                        ints.as_mut_ptr()
                    },
                ),
                Ty::Boolean => gb(
                    c,
                    vr_ptr,
                    n,
                    if null {
                        ptr::null_mut()
                    } else {
                        ints.as_mut_ptr()
                    },
                ),
                Ty::String => gs(
                    c,
                    vr_ptr,
                    n,
                    if null {
                        ptr::null_mut()
                    } else {
                        strs.as_mut_ptr()
                    },
                ),
            }
        })?;
        if succeeded(st) && self.known.phase != Phase::Error {
            if ty == Ty::Real && reals.iter().any(|r| !r.is_finite()) {
                return Err(self.fail(&what, &format!("fmi2OK with non-finite values {reals:?}")));
            }
            if ty == Ty::Boolean && ints.iter().any(|b| *b != 0 && *b != 1) {
                return Err(self.fail(&what, &format!("fmi2OK with Booleans {ints:?}")));
            }
        }
        Ok(())
    }

    fn set(&mut self, ty: Ty, values: &[(VrPick, Val)], null_arrays: bool) -> Outcome {
        struct One {
            vr: u32,
            known: bool,
            settable: bool,
            causality: Option<Causality>,
            real: f64,
            int: c_int,
            ordinary: bool,
        }
        let phase = self.known.phase;
        let ones: Vec<One> = values
            .iter()
            .map(|(p, v)| {
                let (vr, var) = self.t.pick(ty, *p);
                let start_real = var
                    .and_then(|v| v.real.as_ref())
                    .and_then(|r| r.start)
                    .unwrap_or(0.0);
                let start_int = var
                    .and_then(|v| v.integer.as_ref())
                    .and_then(|i| i.start)
                    .unwrap_or(0);
                let (real, int) = match *v {
                    Val::Near(w) => (
                        start_real + w * start_real.abs().max(0.1),
                        if ty == Ty::Boolean {
                            (w > 0.0) as c_int
                        } else {
                            start_int.saturating_add((w * 3.0).round() as i32)
                        },
                    ),
                    Val::Bits(x) => (
                        x,
                        if ty == Ty::Boolean {
                            (x.to_bits() % 3) as c_int
                        } else {
                            x as i32
                        },
                    ),
                    Val::Int(i) => (i as f64, i),
                };
                let input = var.is_some_and(|v| v.causality == Causality::Input);
                One {
                    vr,
                    known: var.is_some(),
                    settable: var.is_some_and(|v| settable(v, phase)),
                    causality: var.map(|v| v.causality),
                    real,
                    int,
                    ordinary: input && matches!(v, Val::Near(w) if w.abs() <= 0.5),
                }
            })
            .collect();
        let n = ones.len();
        let null = null_arrays && n > 0;
        let structural_error = !legal(Call::Set, phase)
            || null
            || ones
                .iter()
                .any(|o| !o.known || !o.settable || (ty == Ty::Real && !o.real.is_finite()));
        let all_ordinary = ones.iter().all(|o| o.ordinary);
        let expect = if structural_error {
            Expect::Error
        } else if self.known.ordinary && all_ordinary && ty == Ty::Real {
            Expect::Ok
        } else {
            Expect::Either
        };
        let before = self.read()?;
        let vrs: Vec<u32> = ones.iter().map(|o| o.vr).collect();
        let reals: Vec<f64> = ones.iter().map(|o| o.real).collect();
        let ints: Vec<c_int> = ones.iter().map(|o| o.int).collect();
        let strs: Vec<FmiString> = ones.iter().map(|_| c"text".as_ptr()).collect();
        let what = format!(
            "fmi2Set{ty:?}({vrs:?}, {}{})",
            if ty == Ty::Real {
                format!("{reals:?}")
            } else {
                format!("{ints:?}")
            },
            if null { ", NULL arrays" } else { "" }
        );
        let (c, api) = (self.inst().c, self.api());
        let (sr, si, sb, ss) = (
            api.set_real,
            api.set_integer,
            api.set_boolean,
            api.set_string,
        );
        let vp = if null { ptr::null() } else { vrs.as_ptr() };
        // SAFETY: arrays of n elements (or NULL arrays, which must be refused).
        let st = self.call(&what, expect, || unsafe {
            match ty {
                Ty::Real => sr(c, vp, n, if null { ptr::null() } else { reals.as_ptr() }),
                Ty::Integer => si(c, vp, n, if null { ptr::null() } else { ints.as_ptr() }),
                Ty::Boolean => sb(c, vp, n, if null { ptr::null() } else { ints.as_ptr() }),
                Ty::String => ss(c, vp, n, if null { ptr::null() } else { strs.as_ptr() }),
            }
        })?;
        let after = self.read()?;
        if !succeeded(st) {
            // All or nothing: a refused call changes no value.
            if after != before {
                return Err(self.fail(&what, "refused, yet values changed (not all-or-nothing)"));
            }
            return Ok(());
        }
        // What was set reads back (the last value of a VR named twice).
        let index = |vrs: &[u32], vr: u32| vrs.iter().position(|&x| x == vr).unwrap();
        for (k, o) in ones.iter().enumerate() {
            if ones[k + 1..].iter().any(|later| later.vr == o.vr) {
                continue;
            }
            let ok = match ty {
                Ty::Real => f64::from_bits(after.reals[index(&self.t.real_vrs, o.vr)]) == o.real,
                Ty::Integer => after.integers[index(&self.t.integer_vrs, o.vr)] == o.int,
                Ty::Boolean => {
                    after.booleans[index(&self.t.boolean_vrs, o.vr)] == (o.int != 0) as c_int
                }
                Ty::String => true,
            };
            if !ok {
                return Err(self.fail(
                    &what,
                    &format!("value reference {} does not read back what was set", o.vr),
                ));
            }
        }
        let parameter = ones
            .iter()
            .any(|o| o.causality == Some(Causality::Parameter));
        if n > 0 && (!all_ordinary || parameter || ty != Ty::Real) {
            self.known.ordinary = false;
        }
        Ok(())
    }

    fn do_step(&mut self, t: TimePick, h: f64, no_set_prior: bool) -> Outcome {
        let k = self.known;
        let t = match t {
            TimePick::Expected => k.time,
            TimePick::Nudged(x) => {
                if k.time == 0.0 {
                    x
                } else {
                    k.time * (1.0 + x)
                }
            }
            TimePick::Offset(x) => k.time + x,
            TimePick::Raw(x) => x,
        };
        let scale = k.time.abs().max(1.0);
        let d = (t - k.time).abs();
        let exact = t == k.time;
        let near = d <= 2e-9 * scale + 2e-12; // the layer allows 1e-9·scale + 1e-12
        let legal = legal(Call::DoStep, k.phase);
        // Legal, a positive finite h, t continuing the last step, and time that moves.
        let takes = legal && h.is_finite() && h > 0.0 && near && t + h > t;
        let refused = !takes;
        let past_stop = k
            .stop
            .map(|s| (t + h > s + 2e-9 * s.abs().max(1.0), t + h > s));
        let expect = if refused || past_stop.is_some_and(|p| p.0) {
            Expect::Error
        } else if k.ordinary
            && exact
            && (1e-4..=0.1).contains(&h)
            && t.abs() < 1e6
            && past_stop.is_none_or(|p| !p.1)
        {
            Expect::Ok
        } else {
            Expect::Either
        };
        let (c, f) = (self.inst().c, self.api().do_step);
        let what = format!("fmi2DoStep(t {t:e}, h {h:e})");
        // SAFETY: live component.
        let st = self.call(&what, expect, || unsafe {
            f(c, t, h, no_set_prior as c_int)
        })?;
        if !legal {
            return Ok(());
        }
        if succeeded(st) {
            self.known.time = t + h;
            Ok(())
        } else if expect == Expect::Either {
            self.probe_phase()
        } else {
            Ok(()) // a refusal of the arguments: nothing changed
        }
    }

    fn status_query(&mut self, which: u8, kind: c_int, null_value: bool) -> Outcome {
        let (c, api) = (self.inst().c, self.api());
        let (a, b, d, e, g) = (
            api.get_status,
            api.get_real_status,
            api.get_integer_status,
            api.get_boolean_status,
            api.get_string_status,
        );
        let mut st_out = -1;
        let mut r = 0.0;
        let mut i = 0;
        let mut s: FmiString = ptr::null();
        let what = format!(
            "status query #{} (kind {kind}, NULL value {null_value})",
            which % 5
        );
        // SAFETY: valid out-pointers (or NULL: a synchronous FMU has nothing to write).
        let status = self.call(&what, Expect::DiscardOrError, || unsafe {
            match which % 5 {
                0 => a(
                    c,
                    kind,
                    if null_value {
                        ptr::null_mut()
                    } else {
                        &mut st_out
                    },
                ),
                1 => b(c, kind, if null_value { ptr::null_mut() } else { &mut r }),
                2 => d(c, kind, if null_value { ptr::null_mut() } else { &mut i }),
                3 => e(c, kind, if null_value { ptr::null_mut() } else { &mut i }),
                _ => g(c, kind, if null_value { ptr::null_mut() } else { &mut s }),
            }
        });
        status.map(drop)
    }

    fn unsupported(&mut self, which: u8) -> Outcome {
        let (c, api) = (self.inst().c, self.api());
        let (dd, sid, god) = (
            api.get_directional_derivative,
            api.set_real_input_derivatives,
            api.get_real_output_derivatives,
        );
        let vr = self.t.real_vrs[0];
        let order: c_int = 1;
        let mut x = 0.0;
        let one = 1.0;
        let what = format!("unsupported call #{}", which % 3);
        // SAFETY: valid one-element arrays.
        let status = self.call(&what, Expect::Error, || unsafe {
            match which % 3 {
                0 => dd(c, &vr, 1, &vr, 1, &one, &mut x),
                1 => sid(c, &vr, 1, &order, &one),
                _ => god(c, &vr, 1, &order, &mut x),
            }
        });
        status.map(drop)
    }

    /// The k-th handle made, live if it or a live handle with the same address (memory reused)
    /// is live.
    fn made(&self, k: u8) -> Option<(FmuStatePtr, bool)> {
        if self.handles.is_empty() {
            return None;
        }
        let p = self.handles[k as usize % self.handles.len()].ptr;
        Some((p, self.handles.iter().any(|h| h.ptr == p && h.live)))
    }

    fn record(&mut self, ptr: FmuStatePtr, rec: StateRec) {
        for h in &mut self.handles {
            if h.ptr == ptr && h.live {
                h.rec = rec.clone();
            }
        }
    }

    fn live_rec(&self, ptr: FmuStatePtr) -> StateRec {
        self.handles
            .iter()
            .rev()
            .find(|h| h.ptr == ptr && h.live)
            .unwrap()
            .rec
            .clone()
    }

    fn get_state(&mut self, slot: Slot) -> Outcome {
        let legal = legal(Call::GetFmuState, self.known.phase);
        let (mut s, existing_live) = match slot {
            Slot::Existing(k) => match self.made(k) {
                Some((p, live)) => (p, Some(live)),
                None => (ptr::null_mut(), None),
            },
            Slot::New => (ptr::null_mut(), None),
            Slot::Foreign => (self.junk.ptr(), Some(false)),
        };
        let before = s;
        let expect = if legal && existing_live != Some(false) {
            Expect::Ok
        } else {
            Expect::Error
        };
        let (c, f) = (self.inst().c, self.api().get_fmu_state);
        let what = format!("fmi2GetFMUstate({slot:?})");
        // SAFETY: an out-pointer holding NULL, a state of this FMU, or one it must refuse.
        let st = self.call(&what, expect, || unsafe { f(c, &mut s) })?;
        if !succeeded(st) {
            return Ok(());
        }
        let rec = StateRec {
            known: self.known,
            values: Some(self.read()?),
        };
        if existing_live == Some(true) {
            if s != before {
                return Err(self.fail(&what, "an existing state was not updated in place"));
            }
            self.record(s, rec);
        } else {
            if s.is_null() {
                return Err(self.fail(&what, "fmi2OK but no state"));
            }
            self.handles.push(HandleRec {
                ptr: s,
                live: true,
                rec,
            });
        }
        Ok(())
    }

    fn handle_ptr(&mut self, h: Handle) -> (FmuStatePtr, bool) {
        match h {
            Handle::Made(k) => self.made(k).unwrap_or((ptr::null_mut(), false)),
            Handle::Null => (ptr::null_mut(), false),
            Handle::Foreign => (self.junk.ptr(), false),
        }
    }

    fn set_state(&mut self, h: Handle) -> Outcome {
        let (p, live) = self.handle_ptr(h);
        let (c, f) = (self.inst().c, self.api().set_fmu_state);
        let what = format!("fmi2SetFMUstate({h:?})");
        // SAFETY: a state of this FMU or one it must refuse.
        let st = self.call(
            &what,
            if live { Expect::Ok } else { Expect::Error },
            || unsafe { f(c, p) },
        )?;
        if !succeeded(st) {
            return Ok(());
        }
        let rec = self.live_rec(p);
        self.known = rec.known;
        if let Some(values) = rec.values {
            if self.read()? != values {
                return Err(self.fail(&what, "values differ from those when the state was taken"));
            }
        }
        Ok(())
    }

    fn free_state(&mut self, h: Handle, null_pointer: bool) -> Outcome {
        let (mut p, live) = self.handle_ptr(h);
        let expect = if null_pointer || p.is_null() || live {
            Expect::Ok
        } else {
            Expect::Error
        };
        let (c, f) = (self.inst().c, self.api().free_fmu_state);
        let what = format!("fmi2FreeFMUstate({h:?}, NULL pointer {null_pointer})");
        let freed = p;
        // SAFETY: NULL, a pointer to NULL, to a state of this FMU, or to one it must refuse.
        let st = self.call(&what, expect, || unsafe {
            f(
                c,
                if null_pointer {
                    ptr::null_mut()
                } else {
                    &mut p
                },
            )
        })?;
        if succeeded(st) && !null_pointer && live {
            if !p.is_null() {
                return Err(self.fail(&what, "the state pointer was not set to NULL"));
            }
            for r in &mut self.handles {
                if r.ptr == freed {
                    r.live = false;
                }
            }
        }
        Ok(())
    }

    fn serialize(&mut self, h: Handle, size: SizePick) -> Outcome {
        let (p, live) = self.handle_ptr(h);
        let (c, api) = (self.inst().c, self.api());
        let (fs, fser) = (api.serialized_fmu_state_size, api.serialize_fmu_state);
        let mut n = 0usize;
        let null_size = matches!(size, SizePick::NullSize);
        let what = format!("fmi2SerializedFMUstateSize({h:?}, NULL size {null_size})");
        // SAFETY: a state of this FMU or one it must refuse; a valid or NULL out-pointer.
        let st = self.call(
            &what,
            if live && !null_size {
                Expect::Ok
            } else {
                Expect::Error
            },
            || unsafe { fs(c, p, if null_size { ptr::null_mut() } else { &mut n }) },
        )?;
        if !succeeded(st) {
            return Ok(());
        }
        let (len, null_buffer) = match size {
            SizePick::Off(d) => {
                let off = n.saturating_add_signed(d as isize);
                (if off == n { n + 1 } else { off }, false)
            }
            SizePick::NullBuffer => (n, true),
            _ => (n, false),
        };
        let mut buf = vec![0u8; len.max(1)];
        let right = len == n && !null_buffer;
        let what =
            format!("fmi2SerializeFMUstate({h:?}, size {len} of {n}, NULL buffer {null_buffer})");
        // SAFETY: a buffer of at least `len` bytes, or NULL (refused).
        let st = self.call(
            &what,
            if right { Expect::Ok } else { Expect::Error },
            || unsafe {
                fser(
                    c,
                    p,
                    if null_buffer {
                        ptr::null_mut()
                    } else {
                        buf.as_mut_ptr().cast()
                    },
                    len,
                )
            },
        )?;
        if succeeded(st) {
            buf.truncate(n);
            let rec = self.live_rec(p);
            self.buffers.push(BufRec { bytes: buf, rec });
        }
        Ok(())
    }

    fn deserialize(&mut self, k: u8, edit: Edit, slot: Slot) -> Outcome {
        if self.buffers.is_empty() && legal(Call::GetFmuState, self.known.phase) {
            // Something to tamper with: the current state, serialised (each call checked).
            self.get_state(Slot::New)?;
            let last = (self.handles.len() - 1) as u8;
            self.serialize(Handle::Made(last), SizePick::Right)?;
            self.free_state(Handle::Made(last), false)?;
        }
        let (good, rec, known_reals) =
            match self.buffers.get(k as usize % self.buffers.len().max(1)) {
                Some(b) => {
                    let reals: Vec<f64> = b
                        .rec
                        .values
                        .as_ref()
                        .map(|v| v.reals.iter().map(|r| f64::from_bits(*r)).collect())
                        .unwrap_or_default();
                    (b.bytes.clone(), Some(b.rec.clone()), reals)
                }
                None => (self.t.other_buffer.clone(), None, Vec::new()),
            };
        let edited = if rec.is_some() {
            buffers::apply(edit, &good, &known_reals, &self.t.other_buffer)
        } else {
            Edited::MustRefuse(good)
        };
        let (bytes, buffer_expect, new_rec) = match edited {
            Edited::MustRefuse(b) => (b, Expect::Error, None),
            Edited::Intact(b) => (b, Expect::Ok, rec),
            Edited::Tampered(b) => {
                let parsed =
                    buffers::layer_part(&b).and_then(|l| Some((l, Phase::from_index(l.phase)?)));
                match parsed {
                    Some((l, phase))
                        if l.start.is_finite()
                            && l.time.is_finite()
                            && l.time >= l.start
                            && l.stop.is_none_or(|s| s.is_finite() && s >= l.start) =>
                    {
                        let known = Known {
                            phase,
                            start: l.start,
                            stop: l.stop,
                            time: l.time,
                            ordinary: false,
                        };
                        (
                            b,
                            Expect::Either,
                            Some(StateRec {
                                known,
                                values: None,
                            }),
                        )
                    }
                    // An undecodable phase, Fatal, or a clock no call sequence can produce.
                    _ => (b, Expect::Error, None),
                }
            }
        };
        let (mut s, existing_live) = match slot {
            Slot::Existing(k) => match self.made(k) {
                Some((p, live)) => (p, Some(live)),
                None => (ptr::null_mut(), None),
            },
            Slot::New => (ptr::null_mut(), None),
            Slot::Foreign => (self.junk.ptr(), Some(false)),
        };
        let before = s;
        let expect = if existing_live == Some(false) {
            Expect::Error
        } else {
            buffer_expect
        };
        let (c, f) = (self.inst().c, self.api().deserialize_fmu_state);
        let what = format!(
            "fmi2DeSerializeFMUstate({edit:?} of buffer {k}, {} bytes, {slot:?})",
            bytes.len()
        );
        // SAFETY: a buffer of bytes.len() bytes; an out-pointer to NULL, to a state of this FMU,
        // or to one it must refuse.
        let st = self.call(&what, expect, || unsafe {
            f(c, bytes.as_ptr().cast(), bytes.len(), &mut s)
        })?;
        if !succeeded(st) {
            return Ok(());
        }
        let rec = new_rec.expect("success only where a record exists");
        if existing_live == Some(true) {
            if s != before {
                return Err(self.fail(&what, "an existing state was not updated in place"));
            }
            self.record(s, rec);
        } else {
            if s.is_null() {
                return Err(self.fail(&what, "fmi2OK but no state"));
            }
            self.handles.push(HandleRec {
                ptr: s,
                live: true,
                rec,
            });
        }
        Ok(())
    }
}
