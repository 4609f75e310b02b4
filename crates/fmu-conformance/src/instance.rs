//! One FMI 2.0 instance with its own log, and the calls a suite makes on it.

use crate::{status_name, Api, Entry, Fmu, CS, OK};
use fmi2::types::{CallbackFunctions, Component, FmiString, FmuStatePtr};
use fmi2_description::model::{Causality, StartValue, VarType};
use fmi2_test_logger::Sink;
use std::ffi::{c_int, c_void, CStr, CString};
use std::ptr;

pub fn callbacks(sink: &Sink) -> CallbackFunctions {
    CallbackFunctions {
        logger: Some(fmi2_test_logger::logger()),
        allocate_memory: None,
        free_memory: None,
        step_finished: None,
        component_environment: sink.env(),
    }
}

/// Instantiation options.
pub struct Opts<'a> {
    pub name: &'a str,
    pub logging_on: bool,
    pub resources: Option<&'a str>,
}

impl Default for Opts<'_> {
    fn default() -> Self {
        Opts {
            name: "instance",
            logging_on: false,
            resources: None,
        }
    }
}

/// One instance with its own log. Freed on drop. May be moved between threads (FMI 2.0: an
/// instance is used by one thread at a time).
pub struct Instance {
    pub fmu: &'static Fmu,
    pub c: Component,
    pub sink: Box<Sink>,
}

// SAFETY: the component is used from one thread at a time; `Instance` is moved, not shared.
unsafe impl Send for Instance {}

impl Instance {
    pub fn new(fmu: &'static Fmu) -> Instance {
        Self::with(fmu, Opts::default())
    }

    pub fn with(fmu: &'static Fmu, opts: Opts<'_>) -> Instance {
        Self::try_with(fmu, opts).unwrap_or_else(|sink| {
            panic!(
                "{}: fmi2Instantiate returned NULL: {:#?}",
                fmu.id,
                sink.entries()
            )
        })
    }

    pub fn try_with(fmu: &'static Fmu, opts: Opts<'_>) -> Result<Instance, Box<Sink>> {
        let sink = Sink::new();
        let name = CString::new(opts.name).unwrap();
        let guid = CString::new(fmu.guid()).unwrap();
        let res = opts.resources.map(|r| CString::new(r).unwrap());
        let c = fmu.instantiate_raw(
            Some(&name),
            CS,
            Some(&guid),
            res.as_deref(),
            &sink,
            opts.logging_on,
        );
        if c.is_null() {
            Err(sink)
        } else {
            Ok(Instance { fmu, c, sink })
        }
    }

    fn api(&self) -> &'static Api {
        &self.fmu.api
    }

    pub fn log(&self) -> Vec<Entry> {
        self.sink.entries()
    }

    /// Assert a message containing `needle` was logged with `status`.
    pub fn assert_logged(&self, status: c_int, needle: &str) {
        assert!(
            self.sink.find(needle).iter().any(|e| e.status == status),
            "{}: expected a {} message containing {needle:?}; log: {:#?}",
            self.fmu.id,
            status_name(status),
            self.log()
        );
    }

    /// `assert_eq!` on a status, showing the log on failure.
    #[track_caller]
    pub fn expect(&self, got: c_int, want: c_int, what: &str) {
        assert_eq!(
            got,
            want,
            "{}: {what} returned {} instead of {}; log: {:#?}",
            self.fmu.id,
            status_name(got),
            status_name(want),
            self.log()
        );
    }

    pub fn setup(&self, start: f64, stop: Option<f64>) -> c_int {
        // SAFETY: live component.
        unsafe {
            (self.api().setup_experiment)(
                self.c,
                0,
                0.0,
                start,
                stop.is_some() as c_int,
                stop.unwrap_or(0.0),
            )
        }
    }
    pub fn enter(&self) -> c_int {
        // SAFETY: live component.
        unsafe { (self.api().enter_initialization_mode)(self.c) }
    }
    pub fn exit(&self) -> c_int {
        // SAFETY: live component.
        unsafe { (self.api().exit_initialization_mode)(self.c) }
    }
    /// SetupExperiment(start 0, no stop), Enter, Exit: all asserted fmi2OK.
    #[track_caller]
    pub fn init(&self) {
        self.expect(self.setup(0.0, None), OK, "fmi2SetupExperiment");
        self.expect(self.enter(), OK, "fmi2EnterInitializationMode");
        self.expect(self.exit(), OK, "fmi2ExitInitializationMode");
    }
    pub fn step(&self, t: f64, h: f64) -> c_int {
        // SAFETY: live component.
        unsafe { (self.api().do_step)(self.c, t, h, 1) }
    }
    pub fn terminate(&self) -> c_int {
        // SAFETY: live component.
        unsafe { (self.api().terminate)(self.c) }
    }
    pub fn reset(&self) -> c_int {
        // SAFETY: live component.
        unsafe { (self.api().reset)(self.c) }
    }
    pub fn set_debug_logging(&self, on: bool, categories: &[&CStr]) -> c_int {
        let p: Vec<FmiString> = categories.iter().map(|c| c.as_ptr()).collect();
        // SAFETY: live component, valid array of strings.
        unsafe { (self.api().set_debug_logging)(self.c, on as c_int, p.len(), p.as_ptr()) }
    }

    pub fn get_reals(&self, vrs: &[u32]) -> Result<Vec<f64>, c_int> {
        let mut out = vec![f64::NAN; vrs.len()];
        // SAFETY: arrays of nvr elements.
        let s = unsafe { (self.api().get_real)(self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr()) };
        if s == OK {
            Ok(out)
        } else {
            Err(s)
        }
    }
    pub fn get_integers(&self, vrs: &[u32]) -> Result<Vec<i32>, c_int> {
        let mut out = vec![i32::MIN; vrs.len()];
        // SAFETY: arrays of nvr elements.
        let s =
            unsafe { (self.api().get_integer)(self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr()) };
        if s == OK {
            Ok(out)
        } else {
            Err(s)
        }
    }
    pub fn get_booleans(&self, vrs: &[u32]) -> Result<Vec<c_int>, c_int> {
        let mut out = vec![-7; vrs.len()];
        // SAFETY: arrays of nvr elements.
        let s =
            unsafe { (self.api().get_boolean)(self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr()) };
        if s == OK {
            Ok(out)
        } else {
            Err(s)
        }
    }
    #[track_caller]
    pub fn get_real(&self, vr: u32) -> f64 {
        match self.get_reals(&[vr]) {
            Ok(v) => v[0],
            Err(s) => panic!(
                "{}: fmi2GetReal({vr}) = {}: {:#?}",
                self.fmu.id,
                status_name(s),
                self.log()
            ),
        }
    }
    #[track_caller]
    pub fn real(&self, name: &str) -> f64 {
        self.get_real(self.fmu.vr(name))
    }
    pub fn set_reals(&self, vrs: &[u32], values: &[f64]) -> c_int {
        assert_eq!(vrs.len(), values.len());
        // SAFETY: arrays of nvr elements.
        unsafe { (self.api().set_real)(self.c, vrs.as_ptr(), vrs.len(), values.as_ptr()) }
    }
    pub fn set_real(&self, vr: u32, v: f64) -> c_int {
        self.set_reals(&[vr], &[v])
    }
    pub fn set_real_named(&self, name: &str, v: f64) -> c_int {
        self.set_real(self.fmu.vr(name), v)
    }
    pub fn set_integer(&self, vr: u32, v: i32) -> c_int {
        // SAFETY: one element each.
        unsafe { (self.api().set_integer)(self.c, &vr, 1, &v) }
    }
    pub fn set_integer_named(&self, name: &str, v: i32) -> c_int {
        self.set_integer(self.fmu.vr(name), v)
    }
    pub fn set_boolean(&self, vr: u32, v: bool) -> c_int {
        let v = v as c_int;
        // SAFETY: one element each.
        unsafe { (self.api().set_boolean)(self.c, &vr, 1, &v) }
    }

    /// Every declared variable's value, as bits (Real), or value (Integer, Boolean), in XML
    /// order. Panics (with the log) if any read fails.
    #[track_caller]
    pub fn snapshot(&self) -> Vec<u64> {
        let reals = self
            .get_reals(&self.fmu.vrs(VarType::Real))
            .unwrap_or_else(|s| panic!("GetReal(all) = {}: {:#?}", status_name(s), self.log()));
        let ints = self
            .get_integers(&self.fmu.vrs(VarType::Integer))
            .unwrap_or_else(|s| panic!("GetInteger(all) = {}: {:#?}", status_name(s), self.log()));
        let bools = self
            .get_booleans(&self.fmu.vrs(VarType::Boolean))
            .unwrap_or_else(|s| panic!("GetBoolean(all) = {}: {:#?}", status_name(s), self.log()));
        reals
            .iter()
            .map(|r| r.to_bits())
            .chain(ints.iter().map(|&i| i as u32 as u64))
            .chain(bools.iter().map(|&b| b as u32 as u64))
            .collect()
    }

    /// Sets every Real input to a deterministic function of the step index `k` and `seed`
    /// (start value plus a small excursion), all asserted fmi2OK.
    #[track_caller]
    pub fn drive_inputs(&self, k: usize, seed: f64) {
        let inputs: Vec<(u32, f64)> = self
            .fmu
            .vars_with(Causality::Input)
            .iter()
            .filter_map(|v| match v.start() {
                Some(StartValue::Real(s)) => Some((v.value_reference, s)),
                _ => None,
            })
            .collect();
        let (vrs, vals): (Vec<u32>, Vec<f64>) = inputs
            .iter()
            .enumerate()
            .map(|(i, &(vr, s))| {
                let wiggle = 0.2 * (0.05 * k as f64 + 0.7 * i as f64 + seed).sin();
                (vr, s + wiggle * s.abs().max(0.05))
            })
            .unzip();
        self.expect(self.set_reals(&vrs, &vals), OK, "fmi2SetReal(inputs)");
    }

    /// From t0 on, `n` steps of `h` with driven inputs; a snapshot after each step.
    #[track_caller]
    pub fn run(&self, t0: f64, h: f64, n: usize, seed: f64) -> Vec<Vec<u64>> {
        (0..n)
            .map(|k| {
                self.drive_inputs(k, seed);
                let t = t0 + k as f64 * h;
                self.expect(self.step(t, h), OK, "fmi2DoStep");
                self.snapshot()
            })
            .collect()
    }

    pub fn get_state(&self) -> FmuStatePtr {
        let mut s: FmuStatePtr = ptr::null_mut();
        // SAFETY: valid out-pointer holding NULL (ask for a new state).
        let st = unsafe { (self.api().get_fmu_state)(self.c, &mut s) };
        self.expect(st, OK, "fmi2GetFMUstate");
        assert!(!s.is_null());
        s
    }
    // The state is an opaque handle passed to the FMU, which must check it (negative tests
    // hand it bad ones on purpose): nothing here dereferences it.
    #[allow(clippy::not_unsafe_ptr_arg_deref)]
    pub fn set_state(&self, s: FmuStatePtr) -> c_int {
        // SAFETY: a state from this FMU (or, for negative tests, a deliberately bad one the
        // FMU must refuse by its tag check).
        unsafe { (self.api().set_fmu_state)(self.c, s) }
    }
    pub fn free_state(&self, mut s: FmuStatePtr) {
        // SAFETY: a state from this FMU.
        let st = unsafe { (self.api().free_fmu_state)(self.c, &mut s) };
        self.expect(st, OK, "fmi2FreeFMUstate");
        assert!(s.is_null(), "fmi2FreeFMUstate must clear the pointer");
    }
    // The state is an opaque handle passed to the FMU, which must check it (negative tests
    // hand it bad ones on purpose): nothing here dereferences it.
    #[allow(clippy::not_unsafe_ptr_arg_deref)]
    pub fn serialize(&self, s: FmuStatePtr) -> Vec<u8> {
        let mut size = 0usize;
        // SAFETY: a state from this FMU, valid out-pointer.
        let st = unsafe { (self.api().serialized_fmu_state_size)(self.c, s, &mut size) };
        self.expect(st, OK, "fmi2SerializedFMUstateSize");
        let mut buf = vec![0u8; size];
        // SAFETY: buffer of `size` bytes.
        let st =
            unsafe { (self.api().serialize_fmu_state)(self.c, s, buf.as_mut_ptr().cast(), size) };
        self.expect(st, OK, "fmi2SerializeFMUstate");
        buf
    }
    pub fn deserialize(&self, bytes: &[u8]) -> Result<FmuStatePtr, c_int> {
        let mut s: FmuStatePtr = ptr::null_mut();
        // SAFETY: buffer of bytes.len() bytes, valid out-pointer holding NULL.
        let st = unsafe {
            (self.api().deserialize_fmu_state)(self.c, bytes.as_ptr().cast(), bytes.len(), &mut s)
        };
        if st == OK {
            assert!(!s.is_null());
            Ok(s)
        } else {
            assert!(s.is_null(), "a refused buffer must not produce a state");
            Err(st)
        }
    }
}

impl Drop for Instance {
    fn drop(&mut self) {
        // SAFETY: live component, freed once.
        unsafe { (self.fmu.api.free_instance)(self.c) };
    }
}

/// The environment pointer type the logger receives (for identity checks).
pub fn env_of(sink: &Sink) -> *mut c_void {
    sink.env()
}
