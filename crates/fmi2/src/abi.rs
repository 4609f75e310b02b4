//! The exported calls, written once, generic over the model. `export_fmu!`
//! turns each into a `#[no_mangle] extern "C"` function.
//!
//! Every function here is `unsafe` with the same contract, the FMI 2.0 standard's:
//! pointers are NULL or valid for the sizes given, a component is what
//! fmi2Instantiate returned, a state what fmi2GetFMUstate/DeSerialize returned.
//! Each converts pointers to references/slices (checking NULLs), then calls the
//! safe `Instance` method inside `panic_guard::contain` (a silent `catch_unwind`).
#![allow(clippy::missing_safety_doc)] // the contract is the module doc above

use crate::panic_guard::contain;
use std::ffi::{c_char, c_int, CStr};
use std::path::PathBuf;

use crate::instance::Instance;
use crate::logger::{Category, Logger};
use crate::model::FmuModel;
use crate::state_machine::{self as sm, Call, Phase, Standard};
use crate::types::*;
use crate::uri;
use crate::variables;

/// Text of a panic payload.
pub(crate) fn panic_text(payload: &(dyn std::any::Any + Send)) -> &str {
    payload
        .downcast_ref::<&str>()
        .copied()
        .or_else(|| payload.downcast_ref::<String>().map(String::as_str))
        .unwrap_or("(non-string panic payload)")
}

/// Find the FMI 2.0 instance, check the state mask, run `f`, contain panics.
unsafe fn with_instance<M: FmuModel>(
    c: Component,
    call: Call,
    f: impl FnOnce(&mut Instance<M>) -> Status,
) -> Status {
    // SAFETY: caller contract.
    unsafe { with_instance_of(c, &sm::FMI2, call, f) }
}

/// Find the instance made through `std`, check the state mask, run `f`, contain panics.
pub(crate) unsafe fn with_instance_of<M: FmuModel>(
    c: *mut std::ffi::c_void,
    std: &Standard,
    call: Call,
    f: impl FnOnce(&mut Instance<M>) -> Status,
) -> Status {
    // SAFETY: caller contract (module doc); foreign pointers are refused by tag.
    let Some(inst) = (unsafe { Instance::<M>::from_component(c, std) }) else {
        return Status::Error;
    };
    if !call.allowed_in(inst.layer.phase) {
        return inst.illegal(call);
    }
    let ptr: *mut Instance<M> = inst;
    // SAFETY: `ptr` is the live instance; the closure's borrow ends with the closure.
    match contain(|| f(unsafe { &mut *ptr })) {
        Ok(status) => status,
        Err(payload) => {
            // SAFETY: the panicking borrow is gone; only phase and logger are used,
            // both plain data the panic cannot have left half-written.
            let inst = unsafe { &mut *ptr };
            inst.layer.phase = Phase::Fatal;
            let msg = panic_text(payload.as_ref());
            let _ = contain(|| {
                inst.logger.log(
                    Status::Fatal,
                    Category::StatusFatal,
                    format_args!(
                        "{}: panic in the model: {msg}; only {} is allowed now",
                        call.name, std.free_instance.name
                    ),
                )
            });
            Status::Fatal
        }
    }
}

/// `Some(&[])` for n = 0 (any pointer), `None` for NULL with n > 0.
pub(crate) unsafe fn slice<'a, T>(p: *const T, n: usize) -> Option<&'a [T]> {
    if n == 0 {
        Some(&[])
    } else if p.is_null() {
        None
    } else {
        // SAFETY: caller contract: p valid for n elements.
        Some(unsafe { std::slice::from_raw_parts(p, n) })
    }
}

pub(crate) unsafe fn slice_mut<'a, T>(p: *mut T, n: usize) -> Option<&'a mut [T]> {
    if n == 0 {
        Some(&mut [])
    } else if p.is_null() {
        None
    } else {
        // SAFETY: caller contract: p valid and exclusive for n elements.
        Some(unsafe { std::slice::from_raw_parts_mut(p, n) })
    }
}

pub(crate) fn null_arg<M: FmuModel>(inst: &Instance<M>, call: Call) -> Status {
    inst.logger
        .error(format_args!("{}: NULL array with nvr > 0", call.name));
    Status::Error
}

pub fn get_types_platform<M: FmuModel>() -> *const c_char {
    c"default".as_ptr()
}

pub fn get_version<M: FmuModel>() -> *const c_char {
    c"2.0".as_ptr()
}

pub unsafe fn set_debug_logging<M: FmuModel>(
    c: Component,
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
                    inst.logger
                        .error(format_args!("{}: NULL category name", call.name));
                    return Status::Error;
                }
                names.push(CStr::from_ptr(p));
            }
            inst.set_debug_logging(on != FMI2_FALSE, &names)
        })
    }
}

/// NULL (after logging why, when there is a logger) for anything but a proper
/// co-simulation request for this FMU.
pub unsafe fn instantiate<M: FmuModel>(
    instance_name: FmiString,
    fmu_type: c_int,
    guid: FmiString,
    resource_location: FmiString,
    functions: *const CallbackFunctions,
    _visible: Boolean,
    logging_on: Boolean,
) -> Component {
    // SAFETY: caller contract; `functions` is copied, no caller pointer is kept.
    let result = contain(|| unsafe {
        instantiate_inner::<M>(
            instance_name,
            fmu_type,
            guid,
            resource_location,
            functions,
            logging_on,
        )
    });
    result.unwrap_or(std::ptr::null_mut())
}

unsafe fn instantiate_inner<M: FmuModel>(
    instance_name: FmiString,
    fmu_type: c_int,
    guid: FmiString,
    resource_location: FmiString,
    functions: *const CallbackFunctions,
    logging_on: Boolean,
) -> Component {
    if functions.is_null() {
        return std::ptr::null_mut(); // nobody to tell
    }
    // SAFETY: non-NULL, points to an fmi2CallbackFunctions (caller contract).
    let callbacks = unsafe { *functions };
    if callbacks.logger.is_none() {
        return std::ptr::null_mut(); // ditto
    }
    let text = |p: FmiString| {
        // SAFETY: non-NULL C strings from the caller are NUL-terminated.
        (!p.is_null()).then(|| unsafe { CStr::from_ptr(p) })
    };
    let name = text(instance_name);
    let logger = Logger::new(callbacks, name.unwrap_or(c""), logging_on != FMI2_FALSE);
    let refuse = |logger: &Logger, why: std::fmt::Arguments<'_>| {
        logger.error(format_args!("fmi2Instantiate: {why}"));
        std::ptr::null_mut()
    };
    match name {
        None => return refuse(&logger, format_args!("instanceName is NULL")),
        Some(n) if n.is_empty() => return refuse(&logger, format_args!("instanceName is empty")),
        Some(_) => {}
    }
    match Fmi2Type::from_raw(fmu_type) {
        Some(Fmi2Type::CoSimulation) => {}
        Some(Fmi2Type::ModelExchange) => {
            return refuse(
                &logger,
                format_args!(
                    "{} supports co-simulation only, fmi2ModelExchange was requested",
                    M::MODEL_IDENTIFIER
                ),
            )
        }
        None => {
            return refuse(
                &logger,
                format_args!("fmuType = {fmu_type} is not an fmi2Type"),
            )
        }
    }
    let given = text(guid).map(|g| g.to_string_lossy());
    if given.as_deref() != Some(M::GUID) {
        return refuse(
            &logger,
            format_args!(
                "wrong GUID {} (this FMU, {}, has {}): the modelDescription.xml does not belong to this binary",
                given.as_deref().unwrap_or("NULL"),
                M::MODEL_IDENTIFIER,
                M::GUID
            ),
        );
    }
    if let Err(e) = variables::check_sorted(M::variables()) {
        return refuse(&logger, format_args!("{e}"));
    }
    let resources: Option<PathBuf> = match text(resource_location) {
        None => None,
        Some(uri) => match uri::resource_path(&uri.to_string_lossy()) {
            Ok(p) => Some(p),
            Err(e) => {
                logger.log(
                    Status::Warning,
                    Category::StatusWarning,
                    format_args!("fmi2Instantiate: {e}; continuing without resources"),
                );
                None
            }
        },
    };
    // Panics in the model's constructor surface here: log and return NULL.
    let inst = match contain(|| Instance::<M>::new(&sm::FMI2, logger.clone(), resources)) {
        Ok(i) => i,
        Err(payload) => {
            logger.log(
                Status::Fatal,
                Category::StatusFatal,
                format_args!(
                    "fmi2Instantiate: panic in the model: {}",
                    panic_text(payload.as_ref())
                ),
            );
            return std::ptr::null_mut();
        }
    };
    let inst = Box::new(inst);
    inst.logger.log(
        Status::Ok,
        Category::Events,
        format_args!(
            "instantiated {} (resources: {:?})",
            M::MODEL_IDENTIFIER,
            inst.resources()
        ),
    );
    Box::into_raw(inst).cast()
}

pub unsafe fn free_instance<M: FmuModel>(c: Component) {
    // SAFETY: caller contract.
    let Some(inst) = (unsafe { Instance::<M>::from_component(c, &sm::FMI2) }) else {
        return;
    };
    inst.retire();
    let ptr: *mut Instance<M> = inst;
    // SAFETY: came from Box::into_raw in instantiate; the importer gives it up now.
    // A panic in a model's Drop is contained (the memory may then leak).
    let _ = contain(|| drop(unsafe { Box::from_raw(ptr) }));
}

pub unsafe fn setup_experiment<M: FmuModel>(
    c: Component,
    _tolerance_defined: Boolean,
    _tolerance: Real,
    start_time: Real,
    stop_time_defined: Boolean,
    stop_time: Real,
) -> Status {
    let stop = (stop_time_defined != FMI2_FALSE).then_some(stop_time);
    // SAFETY: caller contract.
    unsafe {
        with_instance::<M>(c, sm::SETUP_EXPERIMENT, |i| {
            i.setup_experiment(start_time, stop)
        })
    }
}

pub unsafe fn enter_initialization_mode<M: FmuModel>(c: Component) -> Status {
    // SAFETY: caller contract.
    unsafe {
        with_instance::<M>(c, sm::ENTER_INITIALIZATION_MODE, |i| {
            i.enter_initialization_mode()
        })
    }
}

pub unsafe fn exit_initialization_mode<M: FmuModel>(c: Component) -> Status {
    // SAFETY: caller contract.
    unsafe {
        with_instance::<M>(c, sm::EXIT_INITIALIZATION_MODE, |i| {
            i.exit_initialization_mode()
        })
    }
}

pub unsafe fn terminate<M: FmuModel>(c: Component) -> Status {
    // SAFETY: caller contract.
    unsafe { with_instance::<M>(c, sm::TERMINATE, |i| i.terminate()) }
}

pub unsafe fn reset<M: FmuModel>(c: Component) -> Status {
    // SAFETY: caller contract.
    unsafe { with_instance::<M>(c, sm::RESET, |i| i.reset()) }
}

/// Getter shape shared by Real/Integer/Boolean.
unsafe fn get<M: FmuModel, T>(
    c: Component,
    call: Call,
    vr: *const ValueReference,
    nvr: usize,
    value: *mut T,
    f: impl FnOnce(&Instance<M>, &[u32], &mut [T]) -> Status,
) -> Status {
    // SAFETY: caller contract (arrays valid for nvr elements or NULL).
    unsafe {
        with_instance::<M>(c, call, |inst| {
            match (slice(vr, nvr), slice_mut(value, nvr)) {
                (Some(v), Some(out)) => f(inst, v, out),
                _ => null_arg(inst, call),
            }
        })
    }
}

/// Setter shape shared by Real/Integer/Boolean.
unsafe fn set<M: FmuModel, T>(
    c: Component,
    call: Call,
    vr: *const ValueReference,
    nvr: usize,
    value: *const T,
    f: impl FnOnce(&mut Instance<M>, &[u32], &[T]) -> Status,
) -> Status {
    // SAFETY: caller contract (arrays valid for nvr elements or NULL).
    unsafe {
        with_instance::<M>(c, call, |inst| match (slice(vr, nvr), slice(value, nvr)) {
            (Some(v), Some(vals)) => f(inst, v, vals),
            _ => null_arg(inst, call),
        })
    }
}

pub unsafe fn get_real<M: FmuModel>(
    c: Component,
    vr: *const ValueReference,
    nvr: usize,
    value: *mut Real,
) -> Status {
    // SAFETY: caller contract.
    unsafe { get::<M, _>(c, sm::GET_REAL, vr, nvr, value, Instance::get_real) }
}

pub unsafe fn get_integer<M: FmuModel>(
    c: Component,
    vr: *const ValueReference,
    nvr: usize,
    value: *mut Integer,
) -> Status {
    // SAFETY: caller contract.
    unsafe { get::<M, _>(c, sm::GET_INTEGER, vr, nvr, value, Instance::get_integer) }
}

pub unsafe fn get_boolean<M: FmuModel>(
    c: Component,
    vr: *const ValueReference,
    nvr: usize,
    value: *mut Boolean,
) -> Status {
    // SAFETY: caller contract.
    unsafe { get::<M, _>(c, sm::GET_BOOLEAN, vr, nvr, value, Instance::get_boolean) }
}

pub unsafe fn get_string<M: FmuModel>(
    c: Component,
    vr: *const ValueReference,
    nvr: usize,
    value: *mut FmiString,
) -> Status {
    // SAFETY: caller contract.
    unsafe {
        get::<M, _>(c, sm::GET_STRING, vr, nvr, value, |i, v, _| {
            i.string_access(sm::GET_STRING, v)
        })
    }
}

pub unsafe fn set_real<M: FmuModel>(
    c: Component,
    vr: *const ValueReference,
    nvr: usize,
    value: *const Real,
) -> Status {
    // SAFETY: caller contract.
    unsafe { set::<M, _>(c, sm::SET_REAL, vr, nvr, value, Instance::set_real) }
}

pub unsafe fn set_integer<M: FmuModel>(
    c: Component,
    vr: *const ValueReference,
    nvr: usize,
    value: *const Integer,
) -> Status {
    // SAFETY: caller contract.
    unsafe { set::<M, _>(c, sm::SET_INTEGER, vr, nvr, value, Instance::set_integer) }
}

pub unsafe fn set_boolean<M: FmuModel>(
    c: Component,
    vr: *const ValueReference,
    nvr: usize,
    value: *const Boolean,
) -> Status {
    // SAFETY: caller contract.
    unsafe { set::<M, _>(c, sm::SET_BOOLEAN, vr, nvr, value, Instance::set_boolean) }
}

pub unsafe fn set_string<M: FmuModel>(
    c: Component,
    vr: *const ValueReference,
    nvr: usize,
    value: *const FmiString,
) -> Status {
    // SAFETY: caller contract.
    unsafe {
        set::<M, _>(c, sm::SET_STRING, vr, nvr, value, |i, v, _| {
            i.string_access(sm::SET_STRING, v)
        })
    }
}

/// `*mut FmuStatePtr` out-parameter as a reference, or an error.
unsafe fn with_slot<M: FmuModel>(
    c: *mut std::ffi::c_void,
    std: &Standard,
    call: Call,
    slot: *mut FmuStatePtr,
    f: impl FnOnce(&mut Instance<M>, &mut FmuStatePtr) -> Status,
) -> Status {
    // SAFETY: caller contract; NULL is checked.
    unsafe {
        with_instance_of::<M>(c, std, call, |inst| match slot.as_mut() {
            Some(s) => f(inst, s),
            None => {
                inst.logger
                    .error(format_args!("{}: FMU state pointer is NULL", call.name));
                Status::Error
            }
        })
    }
}

// The FMU state calls of both standards (FMI 3.0's differ from 2.0's in names and in the
// instance they accept, which `std` gives).

pub(crate) unsafe fn get_fmu_state_of<M: FmuModel>(
    c: *mut std::ffi::c_void,
    std: &Standard,
    state: *mut FmuStatePtr,
) -> Status {
    // SAFETY: caller contract.
    unsafe { with_slot::<M>(c, std, std.get_fmu_state, state, |i, s| i.get_fmu_state(s)) }
}

pub(crate) unsafe fn set_fmu_state_of<M: FmuModel>(
    c: *mut std::ffi::c_void,
    std: &Standard,
    state: FmuStatePtr,
) -> Status {
    // SAFETY: caller contract.
    unsafe { with_instance_of::<M>(c, std, std.set_fmu_state, |i| i.set_fmu_state(state)) }
}

/// Freeing NULL, or a pointer to NULL, is harmless.
pub(crate) unsafe fn free_fmu_state_of<M: FmuModel>(
    c: *mut std::ffi::c_void,
    std: &Standard,
    state: *mut FmuStatePtr,
) -> Status {
    if state.is_null() {
        return Status::Ok;
    }
    // SAFETY: caller contract.
    unsafe {
        with_slot::<M>(c, std, std.free_fmu_state, state, |i, s| {
            i.free_fmu_state(s)
        })
    }
}

pub(crate) unsafe fn serialized_fmu_state_size_of<M: FmuModel>(
    c: *mut std::ffi::c_void,
    std: &Standard,
    state: FmuStatePtr,
    size: *mut usize,
) -> Status {
    let call = std.serialized_fmu_state_size;
    // SAFETY: caller contract; NULL is checked.
    unsafe {
        with_instance_of::<M>(c, std, call, |i| match size.as_mut() {
            Some(size) => i.serialized_size(state, size),
            None => null_arg(i, call),
        })
    }
}

pub(crate) unsafe fn serialize_fmu_state_of<M: FmuModel>(
    c: *mut std::ffi::c_void,
    std: &Standard,
    state: FmuStatePtr,
    bytes: *mut u8,
    size: usize,
) -> Status {
    let call = std.serialize_fmu_state;
    // SAFETY: caller contract: `bytes` valid for `size` bytes.
    unsafe {
        with_instance_of::<M>(c, std, call, |i| match slice_mut(bytes, size) {
            Some(out) => i.serialize(state, out),
            None => null_arg(i, call),
        })
    }
}

pub(crate) unsafe fn deserialize_fmu_state_of<M: FmuModel>(
    c: *mut std::ffi::c_void,
    std: &Standard,
    bytes: *const u8,
    size: usize,
    state: *mut FmuStatePtr,
) -> Status {
    let call = std.deserialize_fmu_state;
    // SAFETY: caller contract: `bytes` valid for `size` bytes.
    unsafe {
        with_slot::<M>(c, std, call, state, |i, s| match slice(bytes, size) {
            Some(b) => i.deserialize(b, s),
            None => null_arg(i, call),
        })
    }
}

pub unsafe fn get_fmu_state<M: FmuModel>(c: Component, state: *mut FmuStatePtr) -> Status {
    // SAFETY: caller contract.
    unsafe { get_fmu_state_of::<M>(c, &sm::FMI2, state) }
}

pub unsafe fn set_fmu_state<M: FmuModel>(c: Component, state: FmuStatePtr) -> Status {
    // SAFETY: caller contract.
    unsafe { set_fmu_state_of::<M>(c, &sm::FMI2, state) }
}

/// Freeing NULL, or a pointer to NULL, is harmless.
pub unsafe fn free_fmu_state<M: FmuModel>(c: Component, state: *mut FmuStatePtr) -> Status {
    // SAFETY: caller contract.
    unsafe { free_fmu_state_of::<M>(c, &sm::FMI2, state) }
}

pub unsafe fn serialized_fmu_state_size<M: FmuModel>(
    c: Component,
    state: FmuStatePtr,
    size: *mut usize,
) -> Status {
    // SAFETY: caller contract.
    unsafe { serialized_fmu_state_size_of::<M>(c, &sm::FMI2, state, size) }
}

pub unsafe fn serialize_fmu_state<M: FmuModel>(
    c: Component,
    state: FmuStatePtr,
    bytes: *mut Byte,
    size: usize,
) -> Status {
    // SAFETY: caller contract: `bytes` valid for `size` bytes.
    unsafe { serialize_fmu_state_of::<M>(c, &sm::FMI2, state, bytes.cast(), size) }
}

pub unsafe fn deserialize_fmu_state<M: FmuModel>(
    c: Component,
    bytes: *const Byte,
    size: usize,
    state: *mut FmuStatePtr,
) -> Status {
    // SAFETY: caller contract: `bytes` valid for `size` bytes.
    unsafe { deserialize_fmu_state_of::<M>(c, &sm::FMI2, bytes.cast(), size, state) }
}

#[allow(clippy::too_many_arguments)]
pub unsafe fn get_directional_derivative<M: FmuModel>(
    c: Component,
    _unknown: *const ValueReference,
    _n_unknown: usize,
    _known: *const ValueReference,
    _n_known: usize,
    _dv_known: *const Real,
    _dv_unknown: *mut Real,
) -> Status {
    let call = sm::GET_DIRECTIONAL_DERIVATIVE;
    // SAFETY: caller contract; no array is read.
    unsafe {
        with_instance::<M>(c, call, |i| {
            i.unsupported(call, "not supported (providesDirectionalDerivative=false)")
        })
    }
}

pub unsafe fn set_real_input_derivatives<M: FmuModel>(
    c: Component,
    _vr: *const ValueReference,
    _nvr: usize,
    _order: *const Integer,
    _value: *const Real,
) -> Status {
    let call = sm::SET_REAL_INPUT_DERIVATIVES;
    // SAFETY: caller contract; no array is read.
    unsafe {
        with_instance::<M>(c, call, |i| {
            i.unsupported(call, "not supported (canInterpolateInputs=false)")
        })
    }
}

pub unsafe fn get_real_output_derivatives<M: FmuModel>(
    c: Component,
    _vr: *const ValueReference,
    _nvr: usize,
    _order: *const Integer,
    _value: *mut Real,
) -> Status {
    let call = sm::GET_REAL_OUTPUT_DERIVATIVES;
    // SAFETY: caller contract; no array is read.
    unsafe {
        with_instance::<M>(c, call, |i| {
            i.unsupported(call, "not supported (maxOutputDerivativeOrder=0)")
        })
    }
}

pub unsafe fn do_step<M: FmuModel>(
    c: Component,
    t: Real,
    h: Real,
    _no_set_prior: Boolean,
) -> Status {
    // SAFETY: caller contract.
    unsafe { with_instance::<M>(c, sm::DO_STEP, |i| i.do_step(t, h)) }
}

pub unsafe fn cancel_step<M: FmuModel>(c: Component) -> Status {
    let call = sm::CANCEL_STEP;
    // SAFETY: caller contract.
    unsafe {
        with_instance::<M>(c, call, |i| {
            i.unsupported(call, "no step is in progress: fmi2DoStep is synchronous")
        })
    }
}

pub unsafe fn get_status<M: FmuModel>(c: Component, _kind: c_int, _value: *mut Status) -> Status {
    // SAFETY: caller contract; `value` is not written.
    unsafe { with_instance::<M>(c, sm::GET_STATUS, |i| i.status_query(sm::GET_STATUS)) }
}

pub unsafe fn get_real_status<M: FmuModel>(
    c: Component,
    _kind: c_int,
    _value: *mut Real,
) -> Status {
    // SAFETY: caller contract; `value` is not written.
    unsafe {
        with_instance::<M>(c, sm::GET_REAL_STATUS, |i| {
            i.status_query(sm::GET_REAL_STATUS)
        })
    }
}

pub unsafe fn get_integer_status<M: FmuModel>(
    c: Component,
    _kind: c_int,
    _value: *mut Integer,
) -> Status {
    // SAFETY: caller contract; `value` is not written.
    unsafe {
        with_instance::<M>(c, sm::GET_INTEGER_STATUS, |i| {
            i.status_query(sm::GET_INTEGER_STATUS)
        })
    }
}

pub unsafe fn get_boolean_status<M: FmuModel>(
    c: Component,
    _kind: c_int,
    _value: *mut Boolean,
) -> Status {
    // SAFETY: caller contract; `value` is not written.
    unsafe {
        with_instance::<M>(c, sm::GET_BOOLEAN_STATUS, |i| {
            i.status_query(sm::GET_BOOLEAN_STATUS)
        })
    }
}

pub unsafe fn get_string_status<M: FmuModel>(
    c: Component,
    _kind: c_int,
    _value: *mut FmiString,
) -> Status {
    // SAFETY: caller contract; `value` is not written.
    unsafe {
        with_instance::<M>(c, sm::GET_STRING_STATUS, |i| {
            i.status_query(sm::GET_STRING_STATUS)
        })
    }
}

/// The instance behind a component, for tests and tools (read-only).
pub unsafe fn instance<'a, M: FmuModel>(c: Component) -> Option<&'a Instance<M>> {
    // SAFETY: caller contract.
    unsafe { Instance::<M>::from_component(c, &sm::FMI2).map(|i| &*i) }
}
