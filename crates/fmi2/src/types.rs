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

/// Every FMI 2.0 common and co-simulation function, written once, as `fmi2FunctionTypes.h`
/// declares it: exported name, `fmi2XxxTYPE` name (without the prefix), the generic
/// implementation in [`crate::abi`], the parameters and the return type. Passes the list to
/// `$callback!`, which makes of it what it needs: [`fn_types`] (the typedefs) and
/// [`export_fmu!`](crate::export_fmu) (the `#[no_mangle]` exports). The compiler checks each
/// export against its implementation in `abi`; the importer tests (the `fmi` crate, whose
/// bindings bindgen generates from the standard's header) check them against the header.
#[doc(hidden)]
#[macro_export]
macro_rules! for_each_fmi2_function {
    ($callback:ident $(, $extra:tt)*) => {
        $crate::$callback! { $($extra)* ;
            fmi2GetTypesPlatform: GetTypesPlatform => get_types_platform() -> *const ::std::ffi::c_char;
            fmi2GetVersion: GetVersion => get_version() -> *const ::std::ffi::c_char;
            fmi2SetDebugLogging: SetDebugLogging => set_debug_logging(c: $crate::types::Component, on: $crate::types::Boolean, n: usize, categories: *const $crate::types::FmiString) -> $crate::types::Status;
            fmi2Instantiate: Instantiate => instantiate(name: $crate::types::FmiString, ty: ::std::ffi::c_int, guid: $crate::types::FmiString, resources: $crate::types::FmiString, functions: *const $crate::types::CallbackFunctions, visible: $crate::types::Boolean, logging_on: $crate::types::Boolean) -> $crate::types::Component;
            fmi2FreeInstance: FreeInstance => free_instance(c: $crate::types::Component) -> ();
            fmi2SetupExperiment: SetupExperiment => setup_experiment(c: $crate::types::Component, tol_def: $crate::types::Boolean, tol: $crate::types::Real, start: $crate::types::Real, stop_def: $crate::types::Boolean, stop: $crate::types::Real) -> $crate::types::Status;
            fmi2EnterInitializationMode: EnterInitializationMode => enter_initialization_mode(c: $crate::types::Component) -> $crate::types::Status;
            fmi2ExitInitializationMode: ExitInitializationMode => exit_initialization_mode(c: $crate::types::Component) -> $crate::types::Status;
            fmi2Terminate: Terminate => terminate(c: $crate::types::Component) -> $crate::types::Status;
            fmi2Reset: Reset => reset(c: $crate::types::Component) -> $crate::types::Status;
            fmi2GetReal: GetReal => get_real(c: $crate::types::Component, vr: *const $crate::types::ValueReference, n: usize, v: *mut $crate::types::Real) -> $crate::types::Status;
            fmi2GetInteger: GetInteger => get_integer(c: $crate::types::Component, vr: *const $crate::types::ValueReference, n: usize, v: *mut $crate::types::Integer) -> $crate::types::Status;
            fmi2GetBoolean: GetBoolean => get_boolean(c: $crate::types::Component, vr: *const $crate::types::ValueReference, n: usize, v: *mut $crate::types::Boolean) -> $crate::types::Status;
            fmi2GetString: GetString => get_string(c: $crate::types::Component, vr: *const $crate::types::ValueReference, n: usize, v: *mut $crate::types::FmiString) -> $crate::types::Status;
            fmi2SetReal: SetReal => set_real(c: $crate::types::Component, vr: *const $crate::types::ValueReference, n: usize, v: *const $crate::types::Real) -> $crate::types::Status;
            fmi2SetInteger: SetInteger => set_integer(c: $crate::types::Component, vr: *const $crate::types::ValueReference, n: usize, v: *const $crate::types::Integer) -> $crate::types::Status;
            fmi2SetBoolean: SetBoolean => set_boolean(c: $crate::types::Component, vr: *const $crate::types::ValueReference, n: usize, v: *const $crate::types::Boolean) -> $crate::types::Status;
            fmi2SetString: SetString => set_string(c: $crate::types::Component, vr: *const $crate::types::ValueReference, n: usize, v: *const $crate::types::FmiString) -> $crate::types::Status;
            fmi2GetFMUstate: GetFmuState => get_fmu_state(c: $crate::types::Component, s: *mut $crate::types::FmuStatePtr) -> $crate::types::Status;
            fmi2SetFMUstate: SetFmuState => set_fmu_state(c: $crate::types::Component, s: $crate::types::FmuStatePtr) -> $crate::types::Status;
            fmi2FreeFMUstate: FreeFmuState => free_fmu_state(c: $crate::types::Component, s: *mut $crate::types::FmuStatePtr) -> $crate::types::Status;
            fmi2SerializedFMUstateSize: SerializedFmuStateSize => serialized_fmu_state_size(c: $crate::types::Component, s: $crate::types::FmuStatePtr, size: *mut usize) -> $crate::types::Status;
            fmi2SerializeFMUstate: SerializeFmuState => serialize_fmu_state(c: $crate::types::Component, s: $crate::types::FmuStatePtr, bytes: *mut $crate::types::Byte, size: usize) -> $crate::types::Status;
            fmi2DeSerializeFMUstate: DeSerializeFmuState => deserialize_fmu_state(c: $crate::types::Component, bytes: *const $crate::types::Byte, size: usize, s: *mut $crate::types::FmuStatePtr) -> $crate::types::Status;
            fmi2GetDirectionalDerivative: GetDirectionalDerivative => get_directional_derivative(c: $crate::types::Component, unknowns: *const $crate::types::ValueReference, n_unknowns: usize, knowns: *const $crate::types::ValueReference, n_knowns: usize, dv_known: *const $crate::types::Real, dv_unknown: *mut $crate::types::Real) -> $crate::types::Status;
            fmi2SetRealInputDerivatives: SetRealInputDerivatives => set_real_input_derivatives(c: $crate::types::Component, vr: *const $crate::types::ValueReference, n: usize, order: *const $crate::types::Integer, v: *const $crate::types::Real) -> $crate::types::Status;
            fmi2GetRealOutputDerivatives: GetRealOutputDerivatives => get_real_output_derivatives(c: $crate::types::Component, vr: *const $crate::types::ValueReference, n: usize, order: *const $crate::types::Integer, v: *mut $crate::types::Real) -> $crate::types::Status;
            fmi2DoStep: DoStep => do_step(c: $crate::types::Component, t: $crate::types::Real, h: $crate::types::Real, no_prior: $crate::types::Boolean) -> $crate::types::Status;
            fmi2CancelStep: CancelStep => cancel_step(c: $crate::types::Component) -> $crate::types::Status;
            fmi2GetStatus: GetStatus => get_status(c: $crate::types::Component, kind: ::std::ffi::c_int, v: *mut $crate::types::Status) -> $crate::types::Status;
            fmi2GetRealStatus: GetRealStatus => get_real_status(c: $crate::types::Component, kind: ::std::ffi::c_int, v: *mut $crate::types::Real) -> $crate::types::Status;
            fmi2GetIntegerStatus: GetIntegerStatus => get_integer_status(c: $crate::types::Component, kind: ::std::ffi::c_int, v: *mut $crate::types::Integer) -> $crate::types::Status;
            fmi2GetBooleanStatus: GetBooleanStatus => get_boolean_status(c: $crate::types::Component, kind: ::std::ffi::c_int, v: *mut $crate::types::Boolean) -> $crate::types::Status;
            fmi2GetStringStatus: GetStringStatus => get_string_status(c: $crate::types::Component, kind: ::std::ffi::c_int, v: *mut $crate::types::FmiString) -> $crate::types::Status;
        }
    };
}

/// Implementation detail of [`fn_types`]: one typedef per listed function.
#[doc(hidden)]
#[macro_export]
macro_rules! __fmi2_typedefs {
    (; $($export:ident: $typedef:ident => $generic:ident($($arg:ident: $ty:ty),*) -> $ret:ty;)*) => {
        $(
            #[doc = concat!("`", stringify!($export), "TYPE` of `fmi2FunctionTypes.h`.")]
            pub type $typedef = unsafe extern "C" fn($($ty),*) -> $ret;
        )*
    };
}

/// Signatures of `fmi2FunctionTypes.h` (the `fmi2XxxTYPE` typedefs), for importers written in
/// Rust (the tests) that call an FMU through function pointers.
pub mod fn_types {
    crate::for_each_fmi2_function!(__fmi2_typedefs);
}
