//! The FMI 3.0 side of the suites' importer: the same packaged library as the 2.0 one (one
//! binary exports both standards), its `fmi3*` functions resolved with the importer's own
//! transcription of `fmi3FunctionTypes.h`, and the 3.0 model description of `modelDescription/fmi3/`.
//! Statuses are plain `c_int` and Booleans plain bytes, so any value an FMU returns is seen.

use std::ffi::{c_char, c_int, c_void, CStr, CString};
use std::sync::{Mutex, OnceLock};

use crate::{fmu, ids, project_root, Fmu};

type Inst = *mut c_void;
type Vr = u32;
type LogFn = unsafe extern "C" fn(*mut c_void, c_int, *const c_char, *const c_char);

// The importer's transcription of fmi3FunctionTypes.h (the functions the suites call), apart
// from the exporter's list on purpose, as for FMI 2.0.
macro_rules! api3 {
    ($($field:ident = $sym:literal: fn($($arg:ty),*) $(-> $ret:ty)?;)*) => {
        /// The FMI 3.0 functions the suites call, resolved from the library.
        pub struct Api3 {
            $(pub $field: unsafe extern "C" fn($($arg),*) $(-> $ret)?,)*
        }

        impl Api3 {
            /// # Safety
            /// `lib` exports the FMI 3.0 functions with the standard's types.
            unsafe fn load(lib: &libloading::Library) -> Result<Api3, String> {
                Ok(Api3 {
                    $($field: unsafe {
                        *lib.get::<unsafe extern "C" fn($($arg),*) $(-> $ret)?>(
                            concat!($sym, "\0").as_bytes(),
                        )
                        .map_err(|e| format!("{}: {e}", $sym))?
                    },)*
                })
            }
        }
    };
}

api3! {
    get_version = "fmi3GetVersion": fn() -> *const c_char;
    instantiate_co_simulation = "fmi3InstantiateCoSimulation": fn(*const c_char, *const c_char, *const c_char, u8, u8, u8, u8, *const Vr, usize, *mut c_void, Option<LogFn>, *const c_void) -> Inst;
    instantiate_model_exchange = "fmi3InstantiateModelExchange": fn(*const c_char, *const c_char, *const c_char, u8, u8, *mut c_void, Option<LogFn>) -> Inst;
    free_instance = "fmi3FreeInstance": fn(Inst);
    enter_initialization_mode = "fmi3EnterInitializationMode": fn(Inst, u8, f64, f64, u8, f64) -> c_int;
    exit_initialization_mode = "fmi3ExitInitializationMode": fn(Inst) -> c_int;
    enter_event_mode = "fmi3EnterEventMode": fn(Inst) -> c_int;
    enter_step_mode = "fmi3EnterStepMode": fn(Inst) -> c_int;
    terminate = "fmi3Terminate": fn(Inst) -> c_int;
    reset = "fmi3Reset": fn(Inst) -> c_int;
    get_float64 = "fmi3GetFloat64": fn(Inst, *const Vr, usize, *mut f64, usize) -> c_int;
    set_float64 = "fmi3SetFloat64": fn(Inst, *const Vr, usize, *const f64, usize) -> c_int;
    get_float32 = "fmi3GetFloat32": fn(Inst, *const Vr, usize, *mut f32, usize) -> c_int;
    get_int32 = "fmi3GetInt32": fn(Inst, *const Vr, usize, *mut i32, usize) -> c_int;
    set_int32 = "fmi3SetInt32": fn(Inst, *const Vr, usize, *const i32, usize) -> c_int;
    get_boolean = "fmi3GetBoolean": fn(Inst, *const Vr, usize, *mut u8, usize) -> c_int;
    set_boolean = "fmi3SetBoolean": fn(Inst, *const Vr, usize, *const u8, usize) -> c_int;
    get_number_of_variable_dependencies = "fmi3GetNumberOfVariableDependencies": fn(Inst, Vr, *mut usize) -> c_int;
    get_variable_dependencies = "fmi3GetVariableDependencies": fn(Inst, Vr, *mut usize, *mut Vr, *mut usize, *mut c_int, usize) -> c_int;
    get_fmu_state = "fmi3GetFMUState": fn(Inst, *mut *mut c_void) -> c_int;
    set_fmu_state = "fmi3SetFMUState": fn(Inst, *mut c_void) -> c_int;
    free_fmu_state = "fmi3FreeFMUState": fn(Inst, *mut *mut c_void) -> c_int;
    serialized_fmu_state_size = "fmi3SerializedFMUStateSize": fn(Inst, *mut c_void, *mut usize) -> c_int;
    serialize_fmu_state = "fmi3SerializeFMUState": fn(Inst, *mut c_void, *mut u8, usize) -> c_int;
    deserialize_fmu_state = "fmi3DeserializeFMUState": fn(Inst, *const u8, usize, *mut *mut c_void) -> c_int;
    do_step = "fmi3DoStep": fn(Inst, f64, f64, u8, *mut u8, *mut u8, *mut u8, *mut f64) -> c_int;
}

/// Every function `fmi3Functions.h` declares: an FMU exports them all, whatever it supports.
pub const FMI3_FUNCTIONS: &[&str] = &[
    "fmi3GetVersion",
    "fmi3SetDebugLogging",
    "fmi3InstantiateModelExchange",
    "fmi3InstantiateCoSimulation",
    "fmi3InstantiateScheduledExecution",
    "fmi3FreeInstance",
    "fmi3EnterInitializationMode",
    "fmi3ExitInitializationMode",
    "fmi3EnterEventMode",
    "fmi3Terminate",
    "fmi3Reset",
    "fmi3GetFloat32",
    "fmi3GetFloat64",
    "fmi3GetInt8",
    "fmi3GetUInt8",
    "fmi3GetInt16",
    "fmi3GetUInt16",
    "fmi3GetInt32",
    "fmi3GetUInt32",
    "fmi3GetInt64",
    "fmi3GetUInt64",
    "fmi3GetBoolean",
    "fmi3GetString",
    "fmi3GetBinary",
    "fmi3GetClock",
    "fmi3SetFloat32",
    "fmi3SetFloat64",
    "fmi3SetInt8",
    "fmi3SetUInt8",
    "fmi3SetInt16",
    "fmi3SetUInt16",
    "fmi3SetInt32",
    "fmi3SetUInt32",
    "fmi3SetInt64",
    "fmi3SetUInt64",
    "fmi3SetBoolean",
    "fmi3SetString",
    "fmi3SetBinary",
    "fmi3SetClock",
    "fmi3GetNumberOfVariableDependencies",
    "fmi3GetVariableDependencies",
    "fmi3GetFMUState",
    "fmi3SetFMUState",
    "fmi3FreeFMUState",
    "fmi3SerializedFMUStateSize",
    "fmi3SerializeFMUState",
    "fmi3DeserializeFMUState",
    "fmi3GetDirectionalDerivative",
    "fmi3GetAdjointDerivative",
    "fmi3EnterConfigurationMode",
    "fmi3ExitConfigurationMode",
    "fmi3GetIntervalDecimal",
    "fmi3GetIntervalFraction",
    "fmi3GetShiftDecimal",
    "fmi3GetShiftFraction",
    "fmi3SetIntervalDecimal",
    "fmi3SetIntervalFraction",
    "fmi3SetShiftDecimal",
    "fmi3SetShiftFraction",
    "fmi3EvaluateDiscreteStates",
    "fmi3UpdateDiscreteStates",
    "fmi3EnterContinuousTimeMode",
    "fmi3CompletedIntegratorStep",
    "fmi3SetTime",
    "fmi3SetContinuousStates",
    "fmi3GetContinuousStateDerivatives",
    "fmi3GetEventIndicators",
    "fmi3GetContinuousStates",
    "fmi3GetNominalsOfContinuousStates",
    "fmi3GetNumberOfEventIndicators",
    "fmi3GetNumberOfContinuousStates",
    "fmi3EnterStepMode",
    "fmi3GetOutputDerivatives",
    "fmi3DoStep",
    "fmi3ActivateModelPartition",
];

/// One model's FMI 3.0 face: its 3.0 description and functions.
pub struct Fmu3 {
    pub fmu: &'static Fmu,
    pub xml: String,
    pub token: String,
    pub api: Api3,
}

impl Fmu3 {
    /// The value reference of the 3.0 variable `name`, read from the 3.0 description.
    pub fn vr(&self, name: &str) -> u32 {
        let key = format!(" name=\"{name}\" valueReference=\"");
        let at = self
            .xml
            .find(&key)
            .unwrap_or_else(|| panic!("{}: no 3.0 variable {name}", self.fmu.id))
            + key.len();
        let end = self.xml[at..].find('"').unwrap() + at;
        self.xml[at..end].parse().unwrap()
    }

    /// The 3.0 variables with `attribute` (e.g. `causality="output"`): (name, vr, element
    /// count), in description order.
    pub fn variables_with(&self, attribute: &str) -> Vec<(String, u32, usize)> {
        let mut out = Vec::new();
        let body = &self.xml[self.xml.find("<ModelVariables>").unwrap()
            ..self.xml.find("</ModelVariables>").unwrap()];
        let mut rest = body;
        while let Some(start) = rest.find("\n    <") {
            rest = &rest[start + 6..];
            let line_end = rest.find('\n').unwrap_or(rest.len());
            let line = &rest[..line_end];
            if !line.contains(attribute) {
                continue;
            }
            let attr = |key: &str| {
                let k = format!(" {key}=\"");
                let a = line.find(&k)? + k.len();
                Some(line[a..a + line[a..].find('"')?].to_string())
            };
            let (Some(name), Some(vr)) = (attr("name"), attr("valueReference")) else {
                continue;
            };
            let len = if line.ends_with("/>") {
                1
            } else {
                let dim = &rest[line_end..];
                let k = "<Dimension start=\"";
                let a = dim.find(k).unwrap() + k.len();
                dim[a..a + dim[a..].find('"').unwrap()].parse().unwrap()
            };
            out.push((name, vr.parse().unwrap(), len));
        }
        out
    }
}

fn attribute(xml: &str, key: &str) -> String {
    let k = format!(" {key}=\"");
    let a = xml.find(&k).unwrap_or_else(|| panic!("no {key}")) + k.len();
    xml[a..a + xml[a..].find('"').unwrap()].to_string()
}

/// The FMI 3.0 face of model `id`, loaded on first use and kept for the process.
pub fn fmu3(id: &str) -> &'static Fmu3 {
    static LOADED: OnceLock<Vec<OnceLock<Fmu3>>> = OnceLock::new();
    let slots = LOADED.get_or_init(|| ids().iter().map(|_| OnceLock::new()).collect());
    let i = ids().iter().position(|known| *known == id).unwrap();
    slots[i].get_or_init(|| {
        let fmu = fmu(ids()[i]);
        let path = project_root().join(format!("modelDescription/fmi3/{}.xml", fmu.id));
        let xml =
            std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        assert_eq!(attribute(&xml, "fmiVersion"), "3.0");
        let token = attribute(&xml, "instantiationToken");
        // SAFETY: the library exports the fmi3 functions with the types transcribed above.
        let api =
            unsafe { Api3::load(fmu.library()) }.unwrap_or_else(|e| panic!("{}: {e}", fmu.id));
        Fmu3 {
            fmu,
            xml,
            token,
            api,
        }
    })
}

/// Every model's FMI 3.0 face.
pub fn all3() -> Vec<&'static Fmu3> {
    ids().iter().map(|id| fmu3(id)).collect()
}

/// One logged message of an FMI 3.0 instance.
#[derive(Debug, Clone)]
pub struct Entry3 {
    pub status: c_int,
    pub category: String,
    pub message: String,
}

/// Where an instance's messages go (its `instanceEnvironment`).
#[derive(Default)]
pub struct Log3 {
    entries: Mutex<Vec<Entry3>>,
}

impl Log3 {
    pub fn entries(&self) -> Vec<Entry3> {
        self.entries.lock().unwrap().clone()
    }

    pub fn find(&self, needle: &str) -> Vec<Entry3> {
        self.entries()
            .into_iter()
            .filter(|e| e.message.contains(needle))
            .collect()
    }
}

unsafe extern "C" fn record(
    env: *mut c_void,
    status: c_int,
    category: *const c_char,
    message: *const c_char,
) {
    let text = |p: *const c_char| {
        // SAFETY: the FMU passes NUL-terminated strings (a NULL is recorded as such).
        if p.is_null() {
            "(NULL)".to_string()
        } else {
            unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned()
        }
    };
    // SAFETY: env is the Log3 the instance was made with; it outlives the instance.
    let log = unsafe { &*(env as *const Log3) };
    log.entries.lock().unwrap().push(Entry3 {
        status,
        category: text(category),
        message: text(message),
    });
}

/// The importer's log callback.
pub fn log_callback() -> LogFn {
    record
}

/// One FMI 3.0 instance with its own log; freed on drop.
pub struct Instance3 {
    pub fmu: &'static Fmu3,
    pub c: Inst,
    pub log: Box<Log3>,
}

// SAFETY: the instance is used from one thread at a time; moved, not shared.
unsafe impl Send for Instance3 {}

impl Instance3 {
    pub fn new(fmu: &'static Fmu3) -> Instance3 {
        Self::try_new(fmu, &fmu.token, false).unwrap_or_else(|log| {
            panic!(
                "{}: fmi3InstantiateCoSimulation returned NULL: {:#?}",
                fmu.fmu.id,
                log.entries()
            )
        })
    }

    /// Instantiate with `token` and `event_mode_used`; the log on refusal.
    pub fn try_new(
        fmu: &'static Fmu3,
        token: &str,
        event_mode_used: bool,
    ) -> Result<Instance3, Box<Log3>> {
        let log = Box::<Log3>::default();
        let name = CString::new("instance").unwrap();
        let token = CString::new(token).unwrap();
        // SAFETY: valid strings; the log outlives the instance (it moves with it).
        let c = unsafe {
            (fmu.api.instantiate_co_simulation)(
                name.as_ptr(),
                token.as_ptr(),
                std::ptr::null(),
                0,
                0,
                u8::from(event_mode_used),
                0,
                std::ptr::null(),
                0,
                &*log as *const Log3 as *mut c_void,
                Some(record),
                std::ptr::null(),
            )
        };
        if c.is_null() {
            Err(log)
        } else {
            Ok(Instance3 { fmu, c, log })
        }
    }

    #[track_caller]
    pub fn expect(&self, got: c_int, want: c_int, what: &str) {
        assert_eq!(
            got,
            want,
            "{}: {what}; log: {:#?}",
            self.fmu.fmu.id,
            self.log.entries()
        );
    }

    #[track_caller]
    pub fn assert_logged(&self, status: c_int, needle: &str) {
        assert!(
            self.log.find(needle).iter().any(|e| e.status == status),
            "{}: expected a status-{status} message containing {needle:?}; log: {:#?}",
            self.fmu.fmu.id,
            self.log.entries()
        );
    }

    pub fn enter(&self, start: f64, stop: Option<f64>) -> c_int {
        // SAFETY: a live instance.
        unsafe {
            (self.fmu.api.enter_initialization_mode)(
                self.c,
                0,
                0.0,
                start,
                u8::from(stop.is_some()),
                stop.unwrap_or(0.0),
            )
        }
    }

    pub fn exit(&self) -> c_int {
        // SAFETY: a live instance.
        unsafe { (self.fmu.api.exit_initialization_mode)(self.c) }
    }

    pub fn init(&self) {
        self.expect(
            self.enter(0.0, None),
            crate::OK,
            "fmi3EnterInitializationMode",
        );
        self.expect(self.exit(), crate::OK, "fmi3ExitInitializationMode");
    }

    /// fmi3DoStep: status, eventHandlingNeeded, terminateSimulation, earlyReturn, lastSuccessfulTime.
    pub fn step(&self, t: f64, h: f64) -> (c_int, [u8; 3], f64) {
        let (mut ev, mut term, mut early, mut last) = (7u8, 7u8, 7u8, f64::NAN);
        // SAFETY: a live instance, valid out-pointers.
        let s = unsafe {
            (self.fmu.api.do_step)(self.c, t, h, 0, &mut ev, &mut term, &mut early, &mut last)
        };
        (s, [ev, term, early], last)
    }

    pub fn get_f64(&self, vrs: &[u32], n: usize) -> Result<Vec<f64>, c_int> {
        let mut out = vec![f64::NAN; n];
        // SAFETY: arrays of the sizes given.
        let s = unsafe {
            (self.fmu.api.get_float64)(self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr(), n)
        };
        if s == crate::OK {
            Ok(out)
        } else {
            Err(s)
        }
    }

    pub fn set_f64(&self, vrs: &[u32], values: &[f64]) -> c_int {
        // SAFETY: arrays of the sizes given.
        unsafe {
            (self.fmu.api.set_float64)(
                self.c,
                vrs.as_ptr(),
                vrs.len(),
                values.as_ptr(),
                values.len(),
            )
        }
    }

    pub fn get_state(&self) -> *mut c_void {
        let mut s = std::ptr::null_mut();
        // SAFETY: a live instance, valid out-pointer.
        self.expect(
            unsafe { (self.fmu.api.get_fmu_state)(self.c, &mut s) },
            crate::OK,
            "fmi3GetFMUState",
        );
        s
    }

    // The state is an opaque handle the FMU must check: nothing here dereferences it.
    #[allow(clippy::not_unsafe_ptr_arg_deref)]
    pub fn serialize(&self, state: *mut c_void) -> Vec<u8> {
        let mut size = 0usize;
        // SAFETY: a live instance and state, valid out-pointers and buffer.
        unsafe {
            self.expect(
                (self.fmu.api.serialized_fmu_state_size)(self.c, state, &mut size),
                crate::OK,
                "size",
            );
            let mut bytes = vec![0u8; size];
            self.expect(
                (self.fmu.api.serialize_fmu_state)(self.c, state, bytes.as_mut_ptr(), size),
                crate::OK,
                "serialize",
            );
            bytes
        }
    }

    /// fmi3DeserializeFMUState into a new state: (status, state).
    pub fn deserialize(&self, bytes: &[u8]) -> (c_int, *mut c_void) {
        let mut s = std::ptr::null_mut();
        // SAFETY: a live instance, a buffer of its size.
        let status = unsafe {
            (self.fmu.api.deserialize_fmu_state)(self.c, bytes.as_ptr(), bytes.len(), &mut s)
        };
        (status, s)
    }
}

impl Drop for Instance3 {
    fn drop(&mut self) {
        // SAFETY: freed once, here.
        unsafe { (self.fmu.api.free_instance)(self.c) }
    }
}
