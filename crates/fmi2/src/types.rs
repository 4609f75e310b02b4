//! The C types of `fmi2TypesPlatform.h` and `fmi2FunctionTypes.h`, and the
//! function pointer types of every exported call, so the macro-generated exports
//! are checked against the header's signatures at compile time.

use std::ffi::{c_char, c_double, c_int, c_uint, c_void};

pub type Component = *mut c_void;
pub type ComponentEnvironment = *mut c_void;
pub type FmuStatePtr = *mut c_void;
pub type ValueReference = c_uint;
pub type Real = c_double;
pub type Integer = c_int;
/// `fmi2Boolean` is an `int`; `fmi2True` = 1, `fmi2False` = 0.
pub type Boolean = c_int;
pub type Char = c_char;
pub type FmiString = *const c_char;
pub type Byte = c_char;

pub const FMI2_TRUE: Boolean = 1;
pub const FMI2_FALSE: Boolean = 0;

/// `fmi2Status`. Returned by value only (never read from the caller, so an
/// out-of-range value can never be turned into this enum).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum Status {
    Ok = 0,
    Warning = 1,
    Discard = 2,
    Error = 3,
    Fatal = 4,
    Pending = 5,
}

impl Status {
    pub fn name(self) -> &'static str {
        match self {
            Status::Ok => "fmi2OK",
            Status::Warning => "fmi2Warning",
            Status::Discard => "fmi2Discard",
            Status::Error => "fmi2Error",
            Status::Fatal => "fmi2Fatal",
            Status::Pending => "fmi2Pending",
        }
    }
}

/// `fmi2Type`. Arrives from C as an `int`: [`Fmi2Type::from_raw`] checks it.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Fmi2Type {
    ModelExchange = 0,
    CoSimulation = 1,
}

impl Fmi2Type {
    pub fn from_raw(v: c_int) -> Option<Self> {
        match v {
            0 => Some(Self::ModelExchange),
            1 => Some(Self::CoSimulation),
            _ => None,
        }
    }
}

/// `fmi2StatusKind` values (passed as `int`).
pub mod status_kind {
    use std::ffi::c_int;
    pub const DO_STEP_STATUS: c_int = 0;
    pub const PENDING_STATUS: c_int = 1;
    pub const LAST_SUCCESSFUL_TIME: c_int = 2;
    pub const TERMINATED: c_int = 3;
}

/// `fmi2CallbackLogger`: C-variadic; status is an `fmi2Status` enum, i.e. an `int`.
pub type CallbackLogger = unsafe extern "C" fn(
    env: ComponentEnvironment,
    instance_name: FmiString,
    status: c_int,
    category: FmiString,
    message: FmiString,
    ...
);
pub type CallbackAllocateMemory = unsafe extern "C" fn(nobj: usize, size: usize) -> *mut c_void;
pub type CallbackFreeMemory = unsafe extern "C" fn(obj: *mut c_void);
pub type StepFinished = unsafe extern "C" fn(env: ComponentEnvironment, status: c_int);

/// `fmi2CallbackFunctions`; NULL function pointers are `None`.
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct CallbackFunctions {
    pub logger: Option<CallbackLogger>,
    pub allocate_memory: Option<CallbackAllocateMemory>,
    pub free_memory: Option<CallbackFreeMemory>,
    pub step_finished: Option<StepFinished>,
    pub component_environment: ComponentEnvironment,
}

/// Signatures of `fmi2FunctionTypes.h` (the `fmi2XxxTYPE` typedefs).
pub mod fn_types {
    use super::*;
    use std::ffi::c_int;

    pub type GetTypesPlatform = unsafe extern "C" fn() -> *const c_char;
    pub type GetVersion = unsafe extern "C" fn() -> *const c_char;
    pub type SetDebugLogging =
        unsafe extern "C" fn(Component, Boolean, usize, *const FmiString) -> Status;
    pub type Instantiate = unsafe extern "C" fn(
        FmiString,
        c_int,
        FmiString,
        FmiString,
        *const CallbackFunctions,
        Boolean,
        Boolean,
    ) -> Component;
    pub type FreeInstance = unsafe extern "C" fn(Component);
    pub type SetupExperiment =
        unsafe extern "C" fn(Component, Boolean, Real, Real, Boolean, Real) -> Status;
    pub type Simple = unsafe extern "C" fn(Component) -> Status;
    pub type GetReal =
        unsafe extern "C" fn(Component, *const ValueReference, usize, *mut Real) -> Status;
    pub type GetInteger =
        unsafe extern "C" fn(Component, *const ValueReference, usize, *mut Integer) -> Status;
    pub type GetBoolean =
        unsafe extern "C" fn(Component, *const ValueReference, usize, *mut Boolean) -> Status;
    pub type GetString =
        unsafe extern "C" fn(Component, *const ValueReference, usize, *mut FmiString) -> Status;
    pub type SetReal =
        unsafe extern "C" fn(Component, *const ValueReference, usize, *const Real) -> Status;
    pub type SetInteger =
        unsafe extern "C" fn(Component, *const ValueReference, usize, *const Integer) -> Status;
    pub type SetBoolean =
        unsafe extern "C" fn(Component, *const ValueReference, usize, *const Boolean) -> Status;
    pub type SetString =
        unsafe extern "C" fn(Component, *const ValueReference, usize, *const FmiString) -> Status;
    pub type GetFmuState = unsafe extern "C" fn(Component, *mut FmuStatePtr) -> Status;
    pub type SetFmuState = unsafe extern "C" fn(Component, FmuStatePtr) -> Status;
    pub type FreeFmuState = unsafe extern "C" fn(Component, *mut FmuStatePtr) -> Status;
    pub type SerializedFmuStateSize =
        unsafe extern "C" fn(Component, FmuStatePtr, *mut usize) -> Status;
    pub type SerializeFmuState =
        unsafe extern "C" fn(Component, FmuStatePtr, *mut Byte, usize) -> Status;
    pub type DeSerializeFmuState =
        unsafe extern "C" fn(Component, *const Byte, usize, *mut FmuStatePtr) -> Status;
    pub type GetDirectionalDerivative = unsafe extern "C" fn(
        Component,
        *const ValueReference,
        usize,
        *const ValueReference,
        usize,
        *const Real,
        *mut Real,
    ) -> Status;
    pub type SetRealInputDerivatives = unsafe extern "C" fn(
        Component,
        *const ValueReference,
        usize,
        *const Integer,
        *const Real,
    ) -> Status;
    pub type GetRealOutputDerivatives = unsafe extern "C" fn(
        Component,
        *const ValueReference,
        usize,
        *const Integer,
        *mut Real,
    ) -> Status;
    pub type DoStep = unsafe extern "C" fn(Component, Real, Real, Boolean) -> Status;
    pub type GetStatus = unsafe extern "C" fn(Component, c_int, *mut Status) -> Status;
    pub type GetRealStatus = unsafe extern "C" fn(Component, c_int, *mut Real) -> Status;
    pub type GetIntegerStatus = unsafe extern "C" fn(Component, c_int, *mut Integer) -> Status;
    pub type GetBooleanStatus = unsafe extern "C" fn(Component, c_int, *mut Boolean) -> Status;
    pub type GetStringStatus = unsafe extern "C" fn(Component, c_int, *mut FmiString) -> Status;
}
