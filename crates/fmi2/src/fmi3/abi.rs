//! The FMI 3.0 calls, written once, generic over the model, over the same [`Instance`] as the
//! FMI 2.0 ones: [`crate::export_fmu!`] turns each into a `#[no_mangle] extern "C"` function.
//!
//! Every function here is `unsafe` with the FMI 3.0 standard's contract: pointers are NULL or
//! valid for the sizes given, an instance is what fmi3InstantiateCoSimulation returned, a state
//! what fmi3GetFMUState/fmi3DeserializeFMUState returned. Each converts pointers to slices
//! (checking NULLs), then calls the safe method inside the panic containment of
//! [`crate::abi`]. A pointer made through FMI 2.0 is refused here, and the other way round.
#![allow(clippy::missing_safety_doc)] // the contract is the module doc above
#![allow(clippy::too_many_arguments)] // the signatures are the standard's

use std::ffi::{c_char, CStr};
use std::path::PathBuf;

use super::calls::{self as sm, unsupported as not_offered, FMI3};
use super::types::*;
use crate::abi::{null_arg, panic_text, slice, slice_mut, with_instance_of};
use crate::instance::Instance as Inner;
use crate::logger::{Category, Logger};
use crate::model::FmuModel;
use crate::state_machine::Call;
use crate::types::Status as Status2;
use crate::variables::{self, VarType};

unsafe fn with_instance<M: FmuModel>(
    c: Instance,
    call: Call,
    f: impl FnOnce(&mut Inner<M>) -> Status2,
) -> Status {
    // SAFETY: caller contract.
    unsafe { with_instance_of(c, &FMI3, call, f) }.into()
}

/// A call this layer does not offer, answered fmi3Error with `why` (fmi3Error also for a
/// pointer that is no instance of this FMU).
unsafe fn refuse<M: FmuModel>(c: Instance, name: &'static str, why: &'static str) -> Status {
    let call = not_offered(name);
    // SAFETY: caller contract; no argument but the instance is read.
    unsafe {
        with_instance::<M>(c, call, |i| {
            i.fail_msg(call, why);
            Status2::Error
        })
    }
}

pub fn get_version<M: FmuModel>() -> *const c_char {
    c"3.0".as_ptr()
}

pub unsafe fn set_debug_logging<M: FmuModel>(
    c: Instance,
    on: Boolean,
    n: usize,
    categories: *const FmiString,
) -> Status {
    let call = sm::SET_DEBUG_LOGGING;
    // SAFETY: caller contract.
    unsafe {
        with_instance::<M>(c, call, |inst| {
            let Some(raw) = slice(categories, n) else {
                return null_arg(inst, call);
            };
            let mut names = Vec::with_capacity(raw.len());
            for &p in raw {
                if p.is_null() {
                    inst.fail_msg(call, "NULL category name");
                    return Status2::Error;
                }
                names.push(CStr::from_ptr(p));
            }
            inst.set_debug_logging(on != 0, &names)
        })
    }
}

/// Model exchange is not offered: NULL, after saying so.
pub unsafe fn instantiate_model_exchange<M: FmuModel>(
    name: FmiString,
    _token: FmiString,
    _resources: FmiString,
    _visible: Boolean,
    _logging_on: Boolean,
    env: InstanceEnvironment,
    log: Option<LogMessageCallback>,
) -> Instance {
    // SAFETY: caller contract.
    unsafe { refuse_instantiation::<M>(name, env, log, "model exchange") }
}

/// Scheduled execution is not offered: NULL, after saying so.
pub unsafe fn instantiate_scheduled_execution<M: FmuModel>(
    name: FmiString,
    _token: FmiString,
    _resources: FmiString,
    _visible: Boolean,
    _logging_on: Boolean,
    env: InstanceEnvironment,
    log: Option<LogMessageCallback>,
    _clock: Option<ClockUpdateCallback>,
    _lock: Option<LockPreemptionCallback>,
    _unlock: Option<UnlockPreemptionCallback>,
) -> Instance {
    // SAFETY: caller contract.
    unsafe { refuse_instantiation::<M>(name, env, log, "scheduled execution") }
}

unsafe fn refuse_instantiation<M: FmuModel>(
    name: FmiString,
    env: InstanceEnvironment,
    log: Option<LogMessageCallback>,
    kind: &str,
) -> Instance {
    let _ = crate::panic_guard::contain(|| {
        // SAFETY: a non-NULL instanceName is NUL-terminated (caller contract).
        let name = (!name.is_null()).then(|| unsafe { CStr::from_ptr(name) });
        let logger = Logger::fmi3(env, log, name.unwrap_or(c""), true);
        logger.error(format_args!(
            "{} supports co-simulation only, {kind} was requested",
            M::MODEL_IDENTIFIER
        ));
    });
    std::ptr::null_mut()
}

/// NULL (after logging why) for anything but a proper co-simulation request for this FMU.
pub unsafe fn instantiate_co_simulation<M: FmuModel>(
    name: FmiString,
    token: FmiString,
    resources: FmiString,
    _visible: Boolean,
    logging_on: Boolean,
    event_mode_used: Boolean,
    _early_return_allowed: Boolean,
    required: *const ValueReference,
    n_required: usize,
    env: InstanceEnvironment,
    log: Option<LogMessageCallback>,
    _update: Option<IntermediateUpdateCallback>,
) -> Instance {
    let result = crate::panic_guard::contain(|| {
        // SAFETY: caller contract; no caller pointer is kept.
        unsafe {
            instantiate_inner::<M>(
                name,
                token,
                resources,
                logging_on != 0,
                event_mode_used != 0,
                (required, n_required),
                env,
                log,
            )
        }
    });
    result.unwrap_or(std::ptr::null_mut())
}

unsafe fn instantiate_inner<M: FmuModel>(
    name: FmiString,
    token: FmiString,
    resources: FmiString,
    logging_on: bool,
    event_mode_used: bool,
    (required, n_required): (*const ValueReference, usize),
    env: InstanceEnvironment,
    log: Option<LogMessageCallback>,
) -> Instance {
    let text = |p: FmiString| {
        // SAFETY: non-NULL C strings from the caller are NUL-terminated.
        (!p.is_null()).then(|| unsafe { CStr::from_ptr(p) })
    };
    let name = text(name);
    let logger = Logger::fmi3(env, log, name.unwrap_or(c""), logging_on);
    let refuse = |logger: &Logger, why: std::fmt::Arguments<'_>| {
        logger.error(format_args!("fmi3InstantiateCoSimulation: {why}"));
        std::ptr::null_mut()
    };
    match name {
        None => return refuse(&logger, format_args!("instanceName is NULL")),
        Some(n) if n.is_empty() => return refuse(&logger, format_args!("instanceName is empty")),
        Some(_) => {}
    }
    let given = text(token).map(|g| g.to_string_lossy());
    if given.as_deref() != Some(M::GUID) {
        return refuse(
            &logger,
            format_args!(
                "wrong instantiationToken {} (this FMU, {}, has {}): the modelDescription.xml does not belong to this binary",
                given.as_deref().unwrap_or("NULL"),
                M::MODEL_IDENTIFIER,
                M::GUID
            ),
        );
    }
    if let Err(why) = M::variables3() {
        return refuse(
            &logger,
            format_args!("{} has no FMI 3.0 interface: {why}", M::MODEL_IDENTIFIER),
        );
    }
    if event_mode_used {
        return refuse(
            &logger,
            format_args!(
                "eventModeUsed = true, but {} has no event mode (hasEventMode=\"false\")",
                M::MODEL_IDENTIFIER
            ),
        );
    }
    // SAFETY: caller contract: valid for n_required elements or NULL.
    if unsafe { slice(required, n_required) }.is_none() {
        return refuse(
            &logger,
            format_args!(
                "requiredIntermediateVariables is NULL with nRequiredIntermediateVariables > 0"
            ),
        );
    }
    if let Err(e) = variables::check_sorted(M::variables()) {
        return refuse(&logger, format_args!("{e}"));
    }
    // A native path, as FMI 3.0 gives it; the folder need not exist (an FMU without
    // resources), which the model handles as it does under FMI 2.0.
    let resources: Option<PathBuf> =
        text(resources).map(|p| PathBuf::from(p.to_string_lossy().into_owned()));
    let inst =
        match crate::panic_guard::contain(|| Inner::<M>::new(&FMI3, logger.clone(), resources)) {
            Ok(i) => i,
            Err(payload) => {
                logger.log(
                    Status2::Fatal,
                    Category::StatusFatal,
                    format_args!(
                        "fmi3InstantiateCoSimulation: panic in the model: {}",
                        panic_text(payload.as_ref())
                    ),
                );
                return std::ptr::null_mut();
            }
        };
    let inst = Box::new(inst);
    inst.logger.log(
        Status2::Ok,
        Category::Events,
        format_args!(
            "instantiated {} through FMI 3.0 (resources: {:?})",
            M::MODEL_IDENTIFIER,
            inst.resources()
        ),
    );
    Box::into_raw(inst).cast()
}

pub unsafe fn free_instance<M: FmuModel>(c: Instance) {
    // SAFETY: caller contract.
    let Some(inst) = (unsafe { Inner::<M>::from_component(c, &FMI3) }) else {
        return;
    };
    inst.retire();
    let ptr: *mut Inner<M> = inst;
    // SAFETY: came from Box::into_raw in instantiate; the importer gives it up now.
    let _ = crate::panic_guard::contain(|| drop(unsafe { Box::from_raw(ptr) }));
}

pub unsafe fn enter_initialization_mode<M: FmuModel>(
    c: Instance,
    _tolerance_defined: Boolean,
    _tolerance: Float64,
    start_time: Float64,
    stop_time_defined: Boolean,
    stop_time: Float64,
) -> Status {
    let stop = (stop_time_defined != 0).then_some(stop_time);
    // SAFETY: caller contract.
    unsafe {
        with_instance::<M>(c, sm::ENTER_INITIALIZATION_MODE, |i| {
            match i.setup_experiment(start_time, stop) {
                Status2::Ok => i.enter_initialization_mode(),
                refused => refused,
            }
        })
    }
}

/// Without event mode, Initialization Mode leads straight to Step Mode.
pub unsafe fn exit_initialization_mode<M: FmuModel>(c: Instance) -> Status {
    // SAFETY: caller contract.
    unsafe {
        with_instance::<M>(c, sm::EXIT_INITIALIZATION_MODE, |i| {
            i.exit_initialization_mode()
        })
    }
}

pub unsafe fn enter_event_mode<M: FmuModel>(c: Instance) -> Status {
    // SAFETY: caller contract.
    unsafe {
        refuse::<M>(
            c,
            "fmi3EnterEventMode",
            "not supported (hasEventMode=\"false\")",
        )
    }
}

pub unsafe fn terminate<M: FmuModel>(c: Instance) -> Status {
    // SAFETY: caller contract.
    unsafe { with_instance::<M>(c, sm::TERMINATE, |i| i.terminate()) }
}

pub unsafe fn reset<M: FmuModel>(c: Instance) -> Status {
    // SAFETY: caller contract.
    unsafe { with_instance::<M>(c, sm::RESET, |i| i.reset()) }
}

/// The getter shape: value references and values as slices, NULLs refused.
unsafe fn get<M: FmuModel, T>(
    c: Instance,
    call: Call,
    vr: *const ValueReference,
    nvr: usize,
    value: *mut T,
    n: usize,
    f: impl FnOnce(&Inner<M>, &[u32], &mut [T]) -> Status2,
) -> Status {
    // SAFETY: caller contract (arrays valid for their sizes or NULL).
    unsafe {
        with_instance::<M>(c, call, |inst| {
            match (slice(vr, nvr), slice_mut(value, n)) {
                (Some(v), Some(out)) => f(inst, v, out),
                _ => null_arg(inst, call),
            }
        })
    }
}

/// The setter shape.
unsafe fn set<M: FmuModel, T>(
    c: Instance,
    call: Call,
    vr: *const ValueReference,
    nvr: usize,
    value: *const T,
    n: usize,
    f: impl FnOnce(&mut Inner<M>, &[u32], &[T]) -> Status2,
) -> Status {
    // SAFETY: caller contract (arrays valid for their sizes or NULL).
    unsafe {
        with_instance::<M>(c, call, |inst| match (slice(vr, nvr), slice(value, n)) {
            (Some(v), Some(vals)) => f(inst, v, vals),
            _ => null_arg(inst, call),
        })
    }
}

pub unsafe fn get_float64<M: FmuModel>(
    c: Instance,
    vr: *const ValueReference,
    nvr: usize,
    value: *mut Float64,
    n: usize,
) -> Status {
    let call = sm::GET_FLOAT64;
    // SAFETY: caller contract.
    unsafe {
        get::<M, _>(c, call, vr, nvr, value, n, |i, v, out| {
            i.get3(call, VarType::Real, v, out, |t| t, M::get_real)
        })
    }
}

pub unsafe fn get_int32<M: FmuModel>(
    c: Instance,
    vr: *const ValueReference,
    nvr: usize,
    value: *mut Int32,
    n: usize,
) -> Status {
    let call = sm::GET_INT32;
    // SAFETY: caller contract.
    unsafe {
        get::<M, _>(c, call, vr, nvr, value, n, |i, v, out| {
            i.get3(call, VarType::Integer, v, out, |_| 0, M::get_integer)
        })
    }
}

pub unsafe fn get_boolean<M: FmuModel>(
    c: Instance,
    vr: *const ValueReference,
    nvr: usize,
    value: *mut Boolean,
    n: usize,
) -> Status {
    let call = sm::GET_BOOLEAN;
    // SAFETY: caller contract.
    unsafe {
        get::<M, _>(c, call, vr, nvr, value, n, |i, v, out| {
            i.get3(
                call,
                VarType::Boolean,
                v,
                out,
                |_| 0,
                |m, vr| m.get_boolean(vr).map(u8::from),
            )
        })
    }
}

pub unsafe fn set_float64<M: FmuModel>(
    c: Instance,
    vr: *const ValueReference,
    nvr: usize,
    value: *const Float64,
    n: usize,
) -> Status {
    let call = sm::SET_FLOAT64;
    // SAFETY: caller contract.
    unsafe {
        set::<M, _>(c, call, vr, nvr, value, n, |i, v, vals| {
            i.set3(call, VarType::Real, v, vals, M::check_real, M::set_real)
        })
    }
}

pub unsafe fn set_int32<M: FmuModel>(
    c: Instance,
    vr: *const ValueReference,
    nvr: usize,
    value: *const Int32,
    n: usize,
) -> Status {
    let call = sm::SET_INT32;
    // SAFETY: caller contract.
    unsafe {
        set::<M, _>(c, call, vr, nvr, value, n, |i, v, vals| {
            i.set3(
                call,
                VarType::Integer,
                v,
                vals,
                M::check_integer,
                M::set_integer,
            )
        })
    }
}

/// Any non-zero byte is true.
pub unsafe fn set_boolean<M: FmuModel>(
    c: Instance,
    vr: *const ValueReference,
    nvr: usize,
    value: *const Boolean,
    n: usize,
) -> Status {
    let call = sm::SET_BOOLEAN;
    // SAFETY: caller contract.
    unsafe {
        set::<M, _>(c, call, vr, nvr, value, n, |i, v, vals| {
            i.set3(
                call,
                VarType::Boolean,
                v,
                vals,
                |m, vr, b| m.check_boolean(vr, b != 0),
                |m, vr, b| m.set_boolean(vr, b != 0),
            )
        })
    }
}

/// The getters and setters of the types no model here declares: each value reference is
/// refused, naming the variable's type; no value is read or written.
macro_rules! absent_types {
    ($($get:ident $set:ident $ty:ty, $gname:literal $sname:literal;)*) => {
        $(
            pub unsafe fn $get<M: FmuModel>(
                c: Instance,
                vr: *const ValueReference,
                nvr: usize,
                _value: *mut $ty,
                _n: usize,
            ) -> Status {
                // SAFETY: caller contract.
                unsafe { absent::<M>(c, $gname, vr, nvr) }
            }

            pub unsafe fn $set<M: FmuModel>(
                c: Instance,
                vr: *const ValueReference,
                nvr: usize,
                _value: *const $ty,
                _n: usize,
            ) -> Status {
                // SAFETY: caller contract.
                unsafe { absent::<M>(c, $sname, vr, nvr) }
            }
        )*
    };
}

absent_types! {
    get_float32 set_float32 Float32, "fmi3GetFloat32" "fmi3SetFloat32";
    get_int8 set_int8 Int8, "fmi3GetInt8" "fmi3SetInt8";
    get_uint8 set_uint8 UInt8, "fmi3GetUInt8" "fmi3SetUInt8";
    get_int16 set_int16 Int16, "fmi3GetInt16" "fmi3SetInt16";
    get_uint16 set_uint16 UInt16, "fmi3GetUInt16" "fmi3SetUInt16";
    get_uint32 set_uint32 UInt32, "fmi3GetUInt32" "fmi3SetUInt32";
    get_int64 set_int64 Int64, "fmi3GetInt64" "fmi3SetInt64";
    get_uint64 set_uint64 UInt64, "fmi3GetUInt64" "fmi3SetUInt64";
    get_string set_string FmiString, "fmi3GetString" "fmi3SetString";
}

unsafe fn absent<M: FmuModel>(
    c: Instance,
    name: &'static str,
    vr: *const ValueReference,
    nvr: usize,
) -> Status {
    let call = not_offered(name);
    // SAFETY: caller contract.
    unsafe {
        with_instance::<M>(c, call, |inst| match slice(vr, nvr) {
            Some(v) => inst.absent_type3(call, v),
            None => null_arg(inst, call),
        })
    }
}

pub unsafe fn get_binary<M: FmuModel>(
    c: Instance,
    vr: *const ValueReference,
    nvr: usize,
    _sizes: *mut usize,
    _value: *mut Binary,
    _n: usize,
) -> Status {
    // SAFETY: caller contract.
    unsafe { absent::<M>(c, "fmi3GetBinary", vr, nvr) }
}

pub unsafe fn set_binary<M: FmuModel>(
    c: Instance,
    vr: *const ValueReference,
    nvr: usize,
    _sizes: *const usize,
    _value: *const Binary,
    _n: usize,
) -> Status {
    // SAFETY: caller contract.
    unsafe { absent::<M>(c, "fmi3SetBinary", vr, nvr) }
}

pub unsafe fn get_clock<M: FmuModel>(
    c: Instance,
    vr: *const ValueReference,
    nvr: usize,
    _value: *mut Clock,
) -> Status {
    // SAFETY: caller contract.
    unsafe { absent::<M>(c, "fmi3GetClock", vr, nvr) }
}

pub unsafe fn set_clock<M: FmuModel>(
    c: Instance,
    vr: *const ValueReference,
    nvr: usize,
    _value: *const Clock,
) -> Status {
    // SAFETY: caller contract.
    unsafe { absent::<M>(c, "fmi3SetClock", vr, nvr) }
}

pub unsafe fn get_number_of_variable_dependencies<M: FmuModel>(
    c: Instance,
    vr: ValueReference,
    n: *mut usize,
) -> Status {
    let call = sm::GET_NUMBER_OF_VARIABLE_DEPENDENCIES;
    // SAFETY: caller contract; NULL is checked.
    unsafe {
        with_instance::<M>(c, call, |inst| {
            let Some(n) = n.as_mut() else {
                return null_arg(inst, call);
            };
            match inst.dependencies3(call, vr) {
                Ok(deps) => {
                    *n = deps.iter::<M>().count();
                    Status2::Ok
                }
                Err(s) => s,
            }
        })
    }
}

pub unsafe fn get_variable_dependencies<M: FmuModel>(
    c: Instance,
    dependent: ValueReference,
    element_of_dependent: *mut usize,
    independents: *mut ValueReference,
    element_of_independents: *mut usize,
    kinds: *mut DependencyKind,
    n: usize,
) -> Status {
    let call = sm::GET_VARIABLE_DEPENDENCIES;
    // SAFETY: caller contract (each array valid for n elements or NULL).
    unsafe {
        with_instance::<M>(c, call, |inst| {
            let deps = match inst.dependencies3(call, dependent) {
                Ok(d) => d,
                Err(s) => return s,
            };
            let count = deps.iter::<M>().count();
            if n != count {
                return inst.fail_msg(
                    call,
                    &format!(
                        "nDependencies = {n}, but the variable has {count} (fmi3GetNumberOfVariableDependencies)"
                    ),
                );
            }
            let arrays = (
                slice_mut(element_of_dependent, n),
                slice_mut(independents, n),
                slice_mut(element_of_independents, n),
                slice_mut(kinds, n),
            );
            let (Some(ed), Some(ind), Some(ei), Some(k)) = arrays else {
                return null_arg(inst, call);
            };
            for (j, vr) in deps.iter::<M>().enumerate() {
                // Element index 0: the whole variable (providesPerElementDependencies="false").
                ed[j] = 0;
                ind[j] = vr;
                ei[j] = 0;
                k[j] = DEPENDENT;
            }
            Status2::Ok
        })
    }
}

pub unsafe fn get_fmu_state<M: FmuModel>(c: Instance, state: *mut FmuState) -> Status {
    // SAFETY: caller contract.
    unsafe { crate::abi::get_fmu_state_of::<M>(c, &FMI3, state) }.into()
}

pub unsafe fn set_fmu_state<M: FmuModel>(c: Instance, state: FmuState) -> Status {
    // SAFETY: caller contract.
    unsafe { crate::abi::set_fmu_state_of::<M>(c, &FMI3, state) }.into()
}

/// Freeing NULL, or a pointer to NULL, is harmless.
pub unsafe fn free_fmu_state<M: FmuModel>(c: Instance, state: *mut FmuState) -> Status {
    // SAFETY: caller contract.
    unsafe { crate::abi::free_fmu_state_of::<M>(c, &FMI3, state) }.into()
}

pub unsafe fn serialized_fmu_state_size<M: FmuModel>(
    c: Instance,
    state: FmuState,
    size: *mut usize,
) -> Status {
    // SAFETY: caller contract.
    unsafe { crate::abi::serialized_fmu_state_size_of::<M>(c, &FMI3, state, size) }.into()
}

pub unsafe fn serialize_fmu_state<M: FmuModel>(
    c: Instance,
    state: FmuState,
    bytes: *mut Byte,
    size: usize,
) -> Status {
    // SAFETY: caller contract: `bytes` valid for `size` bytes.
    unsafe { crate::abi::serialize_fmu_state_of::<M>(c, &FMI3, state, bytes, size) }.into()
}

pub unsafe fn deserialize_fmu_state<M: FmuModel>(
    c: Instance,
    bytes: *const Byte,
    size: usize,
    state: *mut FmuState,
) -> Status {
    // SAFETY: caller contract: `bytes` valid for `size` bytes.
    unsafe { crate::abi::deserialize_fmu_state_of::<M>(c, &FMI3, bytes, size, state) }.into()
}

/// fmi3DoStep: synchronous, never early, never asking for event handling or termination.
/// `lastSuccessfulTime` is where the instance's clock stands after a call that ran.
pub unsafe fn do_step<M: FmuModel>(
    c: Instance,
    t: Float64,
    h: Float64,
    _no_set_prior: Boolean,
    event_needed: *mut Boolean,
    terminate: *mut Boolean,
    early_return: *mut Boolean,
    last_time: *mut Float64,
) -> Status {
    let call = sm::DO_STEP;
    // The flags are false whatever happens, also when the call is refused before it runs.
    for flag in [event_needed, terminate, early_return] {
        // SAFETY: caller contract: each is NULL or valid for one fmi3Boolean.
        if let Some(f) = unsafe { flag.as_mut() } {
            *f = 0;
        }
    }
    // SAFETY: caller contract; NULL out-parameters are refused before anything runs.
    unsafe {
        with_instance::<M>(c, call, |i| {
            let (Some(ev), Some(term), Some(early), Some(last)) = (
                event_needed.as_mut(),
                terminate.as_mut(),
                early_return.as_mut(),
                last_time.as_mut(),
            ) else {
                return i.fail_msg(
                    call,
                    "NULL out-parameter (eventHandlingNeeded, terminateSimulation, earlyReturn or lastSuccessfulTime)",
                );
            };
            let status = i.do_step(t, h);
            (*ev, *term, *early) = (0, 0, 0);
            *last = i.layer.time;
            status
        })
    }
}

/// The calls of the modes this layer does not offer: fmi3Error, saying why.
macro_rules! not_offered {
    ($($f:ident($($arg:ident: $ty:ty),*) => $name:literal, $why:literal;)*) => {
        $(
            pub unsafe fn $f<M: FmuModel>(c: Instance, $($arg: $ty),*) -> Status {
                let _ = ($($arg),*);
                // SAFETY: caller contract; only the instance is read.
                unsafe { refuse::<M>(c, $name, $why) }
            }
        )*
    };
}

not_offered! {
    get_directional_derivative(_u: *const ValueReference, _nu: usize, _k: *const ValueReference, _nk: usize, _s: *const Float64, _ns: usize, _o: *mut Float64, _no: usize) => "fmi3GetDirectionalDerivative", "not supported (providesDirectionalDerivatives=\"false\")";
    get_adjoint_derivative(_u: *const ValueReference, _nu: usize, _k: *const ValueReference, _nk: usize, _s: *const Float64, _ns: usize, _o: *mut Float64, _no: usize) => "fmi3GetAdjointDerivative", "not supported (providesAdjointDerivatives=\"false\")";
    enter_configuration_mode() => "fmi3EnterConfigurationMode", "not supported: the model has no structural parameters";
    exit_configuration_mode() => "fmi3ExitConfigurationMode", "not supported: the model has no structural parameters";
    get_interval_decimal(_vr: *const ValueReference, _n: usize, _i: *mut Float64, _q: *mut IntervalQualifier) => "fmi3GetIntervalDecimal", "not supported: the model has no clocks";
    get_interval_fraction(_vr: *const ValueReference, _n: usize, _counters: *mut UInt64, _r: *mut UInt64, _q: *mut IntervalQualifier) => "fmi3GetIntervalFraction", "not supported: the model has no clocks";
    get_shift_decimal(_vr: *const ValueReference, _n: usize, _s: *mut Float64) => "fmi3GetShiftDecimal", "not supported: the model has no clocks";
    get_shift_fraction(_vr: *const ValueReference, _n: usize, _counters: *mut UInt64, _r: *mut UInt64) => "fmi3GetShiftFraction", "not supported: the model has no clocks";
    set_interval_decimal(_vr: *const ValueReference, _n: usize, _i: *const Float64) => "fmi3SetIntervalDecimal", "not supported: the model has no clocks";
    set_interval_fraction(_vr: *const ValueReference, _n: usize, _counters: *const UInt64, _r: *const UInt64) => "fmi3SetIntervalFraction", "not supported: the model has no clocks";
    set_shift_decimal(_vr: *const ValueReference, _n: usize, _s: *const Float64) => "fmi3SetShiftDecimal", "not supported: the model has no clocks";
    set_shift_fraction(_vr: *const ValueReference, _n: usize, _counters: *const UInt64, _r: *const UInt64) => "fmi3SetShiftFraction", "not supported: the model has no clocks";
    evaluate_discrete_states() => "fmi3EvaluateDiscreteStates", "not supported (providesEvaluateDiscreteStates=\"false\")";
    update_discrete_states(_a: *mut Boolean, _b: *mut Boolean, _values_changed: *mut Boolean, _d: *mut Boolean, _e: *mut Boolean, _t: *mut Float64) => "fmi3UpdateDiscreteStates", "not supported (hasEventMode=\"false\")";
    enter_continuous_time_mode() => "fmi3EnterContinuousTimeMode", "not supported: co-simulation only, no model exchange";
    completed_integrator_step(_p: Boolean, _e: *mut Boolean, _t: *mut Boolean) => "fmi3CompletedIntegratorStep", "not supported: co-simulation only, no model exchange";
    set_time(_t: Float64) => "fmi3SetTime", "not supported: co-simulation only, no model exchange";
    set_continuous_states(_x: *const Float64, _n: usize) => "fmi3SetContinuousStates", "not supported: co-simulation only, no model exchange";
    get_continuous_state_derivatives(_x: *mut Float64, _n: usize) => "fmi3GetContinuousStateDerivatives", "not supported: co-simulation only, no model exchange";
    get_event_indicators(_x: *mut Float64, _n: usize) => "fmi3GetEventIndicators", "not supported: co-simulation only, no model exchange";
    get_continuous_states(_x: *mut Float64, _n: usize) => "fmi3GetContinuousStates", "not supported: co-simulation only, no model exchange";
    get_nominals_of_continuous_states(_x: *mut Float64, _n: usize) => "fmi3GetNominalsOfContinuousStates", "not supported: co-simulation only, no model exchange";
    get_number_of_event_indicators(_n: *mut usize) => "fmi3GetNumberOfEventIndicators", "not supported: co-simulation only, no model exchange";
    get_number_of_continuous_states(_n: *mut usize) => "fmi3GetNumberOfContinuousStates", "not supported: co-simulation only, no model exchange";
    enter_step_mode() => "fmi3EnterStepMode", "illegal call: without event mode the FMU enters Step Mode at fmi3ExitInitializationMode";
    get_output_derivatives(_vr: *const ValueReference, _nvr: usize, _o: *const Int32, _v: *mut Float64, _n: usize) => "fmi3GetOutputDerivatives", "not supported (maxOutputDerivativeOrder=0)";
    activate_model_partition(_clock: ValueReference, _t: Float64) => "fmi3ActivateModelPartition", "not supported: co-simulation only, no scheduled execution";
}

/// The instance behind an FMI 3.0 pointer, for tests and tools (read-only).
pub unsafe fn instance<'a, M: FmuModel>(c: Instance) -> Option<&'a Inner<M>> {
    // SAFETY: caller contract.
    unsafe { Inner::<M>::from_component(c, &FMI3).map(|i| &*i) }
}
