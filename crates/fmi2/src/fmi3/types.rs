//! The C types of `fmi3PlatformTypes.h` and `fmi3FunctionTypes.h` that the exports use.
//!
//! `fmi3Boolean` and `fmi3Clock` are C `bool`s; they arrive as `u8` so that a foreign byte that
//! is neither 0 nor 1 cannot become an invalid Rust `bool` (any non-zero byte is true).

use std::ffi::{c_char, c_int, c_void};

pub type Instance = *mut c_void;
pub type InstanceEnvironment = *mut c_void;
pub type FmuState = *mut c_void;
pub type ValueReference = u32;
pub type Float32 = f32;
pub type Float64 = f64;
pub type Int8 = i8;
pub type UInt8 = u8;
pub type Int16 = i16;
pub type UInt16 = u16;
pub type Int32 = i32;
pub type UInt32 = u32;
pub type Int64 = i64;
pub type UInt64 = u64;
pub type Boolean = u8;
pub type Char = c_char;
pub type FmiString = *const c_char;
pub type Byte = u8;
pub type Binary = *const u8;
pub type Clock = u8;
/// `fmi3DependencyKind`, written into the importer's array as the `int` the enum is.
pub type DependencyKind = c_int;
/// `fmi3IntervalQualifier`.
pub type IntervalQualifier = c_int;

/// `fmi3Dependent`: the only kind this layer reports (no per-element or finer kinds).
pub const DEPENDENT: DependencyKind = 5;

/// `fmi3Status`. Returned by value only.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum Status {
    Ok = 0,
    Warning = 1,
    Discard = 2,
    Error = 3,
    Fatal = 4,
}

impl From<crate::Status> for Status {
    /// The instance's answer in FMI 3.0 terms (it never answers Pending, which 3.0 lacks).
    fn from(s: crate::Status) -> Status {
        match s {
            crate::Status::Ok => Status::Ok,
            crate::Status::Warning => Status::Warning,
            crate::Status::Discard => Status::Discard,
            crate::Status::Error | crate::Status::Pending => Status::Error,
            crate::Status::Fatal => Status::Fatal,
        }
    }
}

pub use crate::logger::LogMessageCallback;
pub type ClockUpdateCallback = unsafe extern "C" fn(env: InstanceEnvironment);
pub type IntermediateUpdateCallback = unsafe extern "C" fn(
    env: InstanceEnvironment,
    intermediate_update_time: Float64,
    intermediate_variable_set_requested: Boolean,
    intermediate_variable_get_allowed: Boolean,
    intermediate_step_finished: Boolean,
    can_return_early: Boolean,
    early_return_requested: *mut Boolean,
    early_return_time: *mut Float64,
);
pub type LockPreemptionCallback = unsafe extern "C" fn();
pub type UnlockPreemptionCallback = unsafe extern "C" fn();

/// Every FMI 3.0 function, written once, as `fmi3FunctionTypes.h` declares it: exported name,
/// `fmi3XxxTYPE` name (without the prefix), the generic implementation in [`super::abi`], the
/// parameters and the return type. As [`crate::for_each_fmi2_function!`], for FMI 3.0.
#[doc(hidden)]
#[macro_export]
macro_rules! for_each_fmi3_function {
    ($callback:ident $(, $extra:tt)*) => {
        $crate::$callback! { $($extra)* ;
            fmi3GetVersion: GetVersion => get_version() -> *const ::std::ffi::c_char;
            fmi3SetDebugLogging: SetDebugLogging => set_debug_logging(c: $crate::fmi3::types::Instance, on: $crate::fmi3::types::Boolean, n: usize, categories: *const $crate::fmi3::types::FmiString) -> $crate::fmi3::types::Status;
            fmi3InstantiateModelExchange: InstantiateModelExchange => instantiate_model_exchange(name: $crate::fmi3::types::FmiString, token: $crate::fmi3::types::FmiString, resources: $crate::fmi3::types::FmiString, visible: $crate::fmi3::types::Boolean, logging_on: $crate::fmi3::types::Boolean, env: $crate::fmi3::types::InstanceEnvironment, log: Option<$crate::fmi3::types::LogMessageCallback>) -> $crate::fmi3::types::Instance;
            fmi3InstantiateCoSimulation: InstantiateCoSimulation => instantiate_co_simulation(name: $crate::fmi3::types::FmiString, token: $crate::fmi3::types::FmiString, resources: $crate::fmi3::types::FmiString, visible: $crate::fmi3::types::Boolean, logging_on: $crate::fmi3::types::Boolean, event_mode_used: $crate::fmi3::types::Boolean, early_return_allowed: $crate::fmi3::types::Boolean, required: *const $crate::fmi3::types::ValueReference, n_required: usize, env: $crate::fmi3::types::InstanceEnvironment, log: Option<$crate::fmi3::types::LogMessageCallback>, update: Option<$crate::fmi3::types::IntermediateUpdateCallback>) -> $crate::fmi3::types::Instance;
            fmi3InstantiateScheduledExecution: InstantiateScheduledExecution => instantiate_scheduled_execution(name: $crate::fmi3::types::FmiString, token: $crate::fmi3::types::FmiString, resources: $crate::fmi3::types::FmiString, visible: $crate::fmi3::types::Boolean, logging_on: $crate::fmi3::types::Boolean, env: $crate::fmi3::types::InstanceEnvironment, log: Option<$crate::fmi3::types::LogMessageCallback>, clock: Option<$crate::fmi3::types::ClockUpdateCallback>, lock: Option<$crate::fmi3::types::LockPreemptionCallback>, unlock: Option<$crate::fmi3::types::UnlockPreemptionCallback>) -> $crate::fmi3::types::Instance;
            fmi3FreeInstance: FreeInstance => free_instance(c: $crate::fmi3::types::Instance) -> ();
            fmi3EnterInitializationMode: EnterInitializationMode => enter_initialization_mode(c: $crate::fmi3::types::Instance, tol_def: $crate::fmi3::types::Boolean, tol: $crate::fmi3::types::Float64, start: $crate::fmi3::types::Float64, stop_def: $crate::fmi3::types::Boolean, stop: $crate::fmi3::types::Float64) -> $crate::fmi3::types::Status;
            fmi3ExitInitializationMode: ExitInitializationMode => exit_initialization_mode(c: $crate::fmi3::types::Instance) -> $crate::fmi3::types::Status;
            fmi3EnterEventMode: EnterEventMode => enter_event_mode(c: $crate::fmi3::types::Instance) -> $crate::fmi3::types::Status;
            fmi3Terminate: Terminate => terminate(c: $crate::fmi3::types::Instance) -> $crate::fmi3::types::Status;
            fmi3Reset: Reset => reset(c: $crate::fmi3::types::Instance) -> $crate::fmi3::types::Status;
            fmi3GetFloat32: GetFloat32 => get_float32(c: $crate::fmi3::types::Instance, vr: *const $crate::fmi3::types::ValueReference, nvr: usize, v: *mut $crate::fmi3::types::Float32, n: usize) -> $crate::fmi3::types::Status;
            fmi3GetFloat64: GetFloat64 => get_float64(c: $crate::fmi3::types::Instance, vr: *const $crate::fmi3::types::ValueReference, nvr: usize, v: *mut $crate::fmi3::types::Float64, n: usize) -> $crate::fmi3::types::Status;
            fmi3GetInt8: GetInt8 => get_int8(c: $crate::fmi3::types::Instance, vr: *const $crate::fmi3::types::ValueReference, nvr: usize, v: *mut $crate::fmi3::types::Int8, n: usize) -> $crate::fmi3::types::Status;
            fmi3GetUInt8: GetUInt8 => get_uint8(c: $crate::fmi3::types::Instance, vr: *const $crate::fmi3::types::ValueReference, nvr: usize, v: *mut $crate::fmi3::types::UInt8, n: usize) -> $crate::fmi3::types::Status;
            fmi3GetInt16: GetInt16 => get_int16(c: $crate::fmi3::types::Instance, vr: *const $crate::fmi3::types::ValueReference, nvr: usize, v: *mut $crate::fmi3::types::Int16, n: usize) -> $crate::fmi3::types::Status;
            fmi3GetUInt16: GetUInt16 => get_uint16(c: $crate::fmi3::types::Instance, vr: *const $crate::fmi3::types::ValueReference, nvr: usize, v: *mut $crate::fmi3::types::UInt16, n: usize) -> $crate::fmi3::types::Status;
            fmi3GetInt32: GetInt32 => get_int32(c: $crate::fmi3::types::Instance, vr: *const $crate::fmi3::types::ValueReference, nvr: usize, v: *mut $crate::fmi3::types::Int32, n: usize) -> $crate::fmi3::types::Status;
            fmi3GetUInt32: GetUInt32 => get_uint32(c: $crate::fmi3::types::Instance, vr: *const $crate::fmi3::types::ValueReference, nvr: usize, v: *mut $crate::fmi3::types::UInt32, n: usize) -> $crate::fmi3::types::Status;
            fmi3GetInt64: GetInt64 => get_int64(c: $crate::fmi3::types::Instance, vr: *const $crate::fmi3::types::ValueReference, nvr: usize, v: *mut $crate::fmi3::types::Int64, n: usize) -> $crate::fmi3::types::Status;
            fmi3GetUInt64: GetUInt64 => get_uint64(c: $crate::fmi3::types::Instance, vr: *const $crate::fmi3::types::ValueReference, nvr: usize, v: *mut $crate::fmi3::types::UInt64, n: usize) -> $crate::fmi3::types::Status;
            fmi3GetBoolean: GetBoolean => get_boolean(c: $crate::fmi3::types::Instance, vr: *const $crate::fmi3::types::ValueReference, nvr: usize, v: *mut $crate::fmi3::types::Boolean, n: usize) -> $crate::fmi3::types::Status;
            fmi3GetString: GetString => get_string(c: $crate::fmi3::types::Instance, vr: *const $crate::fmi3::types::ValueReference, nvr: usize, v: *mut $crate::fmi3::types::FmiString, n: usize) -> $crate::fmi3::types::Status;
            fmi3GetBinary: GetBinary => get_binary(c: $crate::fmi3::types::Instance, vr: *const $crate::fmi3::types::ValueReference, nvr: usize, sizes: *mut usize, v: *mut $crate::fmi3::types::Binary, n: usize) -> $crate::fmi3::types::Status;
            fmi3GetClock: GetClock => get_clock(c: $crate::fmi3::types::Instance, vr: *const $crate::fmi3::types::ValueReference, nvr: usize, v: *mut $crate::fmi3::types::Clock) -> $crate::fmi3::types::Status;
            fmi3SetFloat32: SetFloat32 => set_float32(c: $crate::fmi3::types::Instance, vr: *const $crate::fmi3::types::ValueReference, nvr: usize, v: *const $crate::fmi3::types::Float32, n: usize) -> $crate::fmi3::types::Status;
            fmi3SetFloat64: SetFloat64 => set_float64(c: $crate::fmi3::types::Instance, vr: *const $crate::fmi3::types::ValueReference, nvr: usize, v: *const $crate::fmi3::types::Float64, n: usize) -> $crate::fmi3::types::Status;
            fmi3SetInt8: SetInt8 => set_int8(c: $crate::fmi3::types::Instance, vr: *const $crate::fmi3::types::ValueReference, nvr: usize, v: *const $crate::fmi3::types::Int8, n: usize) -> $crate::fmi3::types::Status;
            fmi3SetUInt8: SetUInt8 => set_uint8(c: $crate::fmi3::types::Instance, vr: *const $crate::fmi3::types::ValueReference, nvr: usize, v: *const $crate::fmi3::types::UInt8, n: usize) -> $crate::fmi3::types::Status;
            fmi3SetInt16: SetInt16 => set_int16(c: $crate::fmi3::types::Instance, vr: *const $crate::fmi3::types::ValueReference, nvr: usize, v: *const $crate::fmi3::types::Int16, n: usize) -> $crate::fmi3::types::Status;
            fmi3SetUInt16: SetUInt16 => set_uint16(c: $crate::fmi3::types::Instance, vr: *const $crate::fmi3::types::ValueReference, nvr: usize, v: *const $crate::fmi3::types::UInt16, n: usize) -> $crate::fmi3::types::Status;
            fmi3SetInt32: SetInt32 => set_int32(c: $crate::fmi3::types::Instance, vr: *const $crate::fmi3::types::ValueReference, nvr: usize, v: *const $crate::fmi3::types::Int32, n: usize) -> $crate::fmi3::types::Status;
            fmi3SetUInt32: SetUInt32 => set_uint32(c: $crate::fmi3::types::Instance, vr: *const $crate::fmi3::types::ValueReference, nvr: usize, v: *const $crate::fmi3::types::UInt32, n: usize) -> $crate::fmi3::types::Status;
            fmi3SetInt64: SetInt64 => set_int64(c: $crate::fmi3::types::Instance, vr: *const $crate::fmi3::types::ValueReference, nvr: usize, v: *const $crate::fmi3::types::Int64, n: usize) -> $crate::fmi3::types::Status;
            fmi3SetUInt64: SetUInt64 => set_uint64(c: $crate::fmi3::types::Instance, vr: *const $crate::fmi3::types::ValueReference, nvr: usize, v: *const $crate::fmi3::types::UInt64, n: usize) -> $crate::fmi3::types::Status;
            fmi3SetBoolean: SetBoolean => set_boolean(c: $crate::fmi3::types::Instance, vr: *const $crate::fmi3::types::ValueReference, nvr: usize, v: *const $crate::fmi3::types::Boolean, n: usize) -> $crate::fmi3::types::Status;
            fmi3SetString: SetString => set_string(c: $crate::fmi3::types::Instance, vr: *const $crate::fmi3::types::ValueReference, nvr: usize, v: *const $crate::fmi3::types::FmiString, n: usize) -> $crate::fmi3::types::Status;
            fmi3SetBinary: SetBinary => set_binary(c: $crate::fmi3::types::Instance, vr: *const $crate::fmi3::types::ValueReference, nvr: usize, sizes: *const usize, v: *const $crate::fmi3::types::Binary, n: usize) -> $crate::fmi3::types::Status;
            fmi3SetClock: SetClock => set_clock(c: $crate::fmi3::types::Instance, vr: *const $crate::fmi3::types::ValueReference, nvr: usize, v: *const $crate::fmi3::types::Clock) -> $crate::fmi3::types::Status;
            fmi3GetNumberOfVariableDependencies: GetNumberOfVariableDependencies => get_number_of_variable_dependencies(c: $crate::fmi3::types::Instance, vr: $crate::fmi3::types::ValueReference, n: *mut usize) -> $crate::fmi3::types::Status;
            fmi3GetVariableDependencies: GetVariableDependencies => get_variable_dependencies(c: $crate::fmi3::types::Instance, dependent: $crate::fmi3::types::ValueReference, element_of_dependent: *mut usize, independents: *mut $crate::fmi3::types::ValueReference, element_of_independents: *mut usize, kinds: *mut $crate::fmi3::types::DependencyKind, n: usize) -> $crate::fmi3::types::Status;
            fmi3GetFMUState: GetFmuState => get_fmu_state(c: $crate::fmi3::types::Instance, s: *mut $crate::fmi3::types::FmuState) -> $crate::fmi3::types::Status;
            fmi3SetFMUState: SetFmuState => set_fmu_state(c: $crate::fmi3::types::Instance, s: $crate::fmi3::types::FmuState) -> $crate::fmi3::types::Status;
            fmi3FreeFMUState: FreeFmuState => free_fmu_state(c: $crate::fmi3::types::Instance, s: *mut $crate::fmi3::types::FmuState) -> $crate::fmi3::types::Status;
            fmi3SerializedFMUStateSize: SerializedFmuStateSize => serialized_fmu_state_size(c: $crate::fmi3::types::Instance, s: $crate::fmi3::types::FmuState, size: *mut usize) -> $crate::fmi3::types::Status;
            fmi3SerializeFMUState: SerializeFmuState => serialize_fmu_state(c: $crate::fmi3::types::Instance, s: $crate::fmi3::types::FmuState, bytes: *mut $crate::fmi3::types::Byte, size: usize) -> $crate::fmi3::types::Status;
            fmi3DeserializeFMUState: DeserializeFmuState => deserialize_fmu_state(c: $crate::fmi3::types::Instance, bytes: *const $crate::fmi3::types::Byte, size: usize, s: *mut $crate::fmi3::types::FmuState) -> $crate::fmi3::types::Status;
            fmi3GetDirectionalDerivative: GetDirectionalDerivative => get_directional_derivative(c: $crate::fmi3::types::Instance, unknowns: *const $crate::fmi3::types::ValueReference, n_unknowns: usize, knowns: *const $crate::fmi3::types::ValueReference, n_knowns: usize, seed: *const $crate::fmi3::types::Float64, n_seed: usize, sensitivity: *mut $crate::fmi3::types::Float64, n_sensitivity: usize) -> $crate::fmi3::types::Status;
            fmi3GetAdjointDerivative: GetAdjointDerivative => get_adjoint_derivative(c: $crate::fmi3::types::Instance, unknowns: *const $crate::fmi3::types::ValueReference, n_unknowns: usize, knowns: *const $crate::fmi3::types::ValueReference, n_knowns: usize, seed: *const $crate::fmi3::types::Float64, n_seed: usize, sensitivity: *mut $crate::fmi3::types::Float64, n_sensitivity: usize) -> $crate::fmi3::types::Status;
            fmi3EnterConfigurationMode: EnterConfigurationMode => enter_configuration_mode(c: $crate::fmi3::types::Instance) -> $crate::fmi3::types::Status;
            fmi3ExitConfigurationMode: ExitConfigurationMode => exit_configuration_mode(c: $crate::fmi3::types::Instance) -> $crate::fmi3::types::Status;
            fmi3GetIntervalDecimal: GetIntervalDecimal => get_interval_decimal(c: $crate::fmi3::types::Instance, vr: *const $crate::fmi3::types::ValueReference, nvr: usize, intervals: *mut $crate::fmi3::types::Float64, qualifiers: *mut $crate::fmi3::types::IntervalQualifier) -> $crate::fmi3::types::Status;
            fmi3GetIntervalFraction: GetIntervalFraction => get_interval_fraction(c: $crate::fmi3::types::Instance, vr: *const $crate::fmi3::types::ValueReference, nvr: usize, counters: *mut $crate::fmi3::types::UInt64, resolutions: *mut $crate::fmi3::types::UInt64, qualifiers: *mut $crate::fmi3::types::IntervalQualifier) -> $crate::fmi3::types::Status;
            fmi3GetShiftDecimal: GetShiftDecimal => get_shift_decimal(c: $crate::fmi3::types::Instance, vr: *const $crate::fmi3::types::ValueReference, nvr: usize, shifts: *mut $crate::fmi3::types::Float64) -> $crate::fmi3::types::Status;
            fmi3GetShiftFraction: GetShiftFraction => get_shift_fraction(c: $crate::fmi3::types::Instance, vr: *const $crate::fmi3::types::ValueReference, nvr: usize, counters: *mut $crate::fmi3::types::UInt64, resolutions: *mut $crate::fmi3::types::UInt64) -> $crate::fmi3::types::Status;
            fmi3SetIntervalDecimal: SetIntervalDecimal => set_interval_decimal(c: $crate::fmi3::types::Instance, vr: *const $crate::fmi3::types::ValueReference, nvr: usize, intervals: *const $crate::fmi3::types::Float64) -> $crate::fmi3::types::Status;
            fmi3SetIntervalFraction: SetIntervalFraction => set_interval_fraction(c: $crate::fmi3::types::Instance, vr: *const $crate::fmi3::types::ValueReference, nvr: usize, counters: *const $crate::fmi3::types::UInt64, resolutions: *const $crate::fmi3::types::UInt64) -> $crate::fmi3::types::Status;
            fmi3SetShiftDecimal: SetShiftDecimal => set_shift_decimal(c: $crate::fmi3::types::Instance, vr: *const $crate::fmi3::types::ValueReference, nvr: usize, shifts: *const $crate::fmi3::types::Float64) -> $crate::fmi3::types::Status;
            fmi3SetShiftFraction: SetShiftFraction => set_shift_fraction(c: $crate::fmi3::types::Instance, vr: *const $crate::fmi3::types::ValueReference, nvr: usize, counters: *const $crate::fmi3::types::UInt64, resolutions: *const $crate::fmi3::types::UInt64) -> $crate::fmi3::types::Status;
            fmi3EvaluateDiscreteStates: EvaluateDiscreteStates => evaluate_discrete_states(c: $crate::fmi3::types::Instance) -> $crate::fmi3::types::Status;
            fmi3UpdateDiscreteStates: UpdateDiscreteStates => update_discrete_states(c: $crate::fmi3::types::Instance, update_needed: *mut $crate::fmi3::types::Boolean, terminate: *mut $crate::fmi3::types::Boolean, nominals_changed: *mut $crate::fmi3::types::Boolean, values_changed: *mut $crate::fmi3::types::Boolean, next_time_defined: *mut $crate::fmi3::types::Boolean, next_time: *mut $crate::fmi3::types::Float64) -> $crate::fmi3::types::Status;
            fmi3EnterContinuousTimeMode: EnterContinuousTimeMode => enter_continuous_time_mode(c: $crate::fmi3::types::Instance) -> $crate::fmi3::types::Status;
            fmi3CompletedIntegratorStep: CompletedIntegratorStep => completed_integrator_step(c: $crate::fmi3::types::Instance, no_prior: $crate::fmi3::types::Boolean, enter_event: *mut $crate::fmi3::types::Boolean, terminate: *mut $crate::fmi3::types::Boolean) -> $crate::fmi3::types::Status;
            fmi3SetTime: SetTime => set_time(c: $crate::fmi3::types::Instance, t: $crate::fmi3::types::Float64) -> $crate::fmi3::types::Status;
            fmi3SetContinuousStates: SetContinuousStates => set_continuous_states(c: $crate::fmi3::types::Instance, x: *const $crate::fmi3::types::Float64, n: usize) -> $crate::fmi3::types::Status;
            fmi3GetContinuousStateDerivatives: GetContinuousStateDerivatives => get_continuous_state_derivatives(c: $crate::fmi3::types::Instance, dx: *mut $crate::fmi3::types::Float64, n: usize) -> $crate::fmi3::types::Status;
            fmi3GetEventIndicators: GetEventIndicators => get_event_indicators(c: $crate::fmi3::types::Instance, z: *mut $crate::fmi3::types::Float64, n: usize) -> $crate::fmi3::types::Status;
            fmi3GetContinuousStates: GetContinuousStates => get_continuous_states(c: $crate::fmi3::types::Instance, x: *mut $crate::fmi3::types::Float64, n: usize) -> $crate::fmi3::types::Status;
            fmi3GetNominalsOfContinuousStates: GetNominalsOfContinuousStates => get_nominals_of_continuous_states(c: $crate::fmi3::types::Instance, nominals: *mut $crate::fmi3::types::Float64, n: usize) -> $crate::fmi3::types::Status;
            fmi3GetNumberOfEventIndicators: GetNumberOfEventIndicators => get_number_of_event_indicators(c: $crate::fmi3::types::Instance, n: *mut usize) -> $crate::fmi3::types::Status;
            fmi3GetNumberOfContinuousStates: GetNumberOfContinuousStates => get_number_of_continuous_states(c: $crate::fmi3::types::Instance, n: *mut usize) -> $crate::fmi3::types::Status;
            fmi3EnterStepMode: EnterStepMode => enter_step_mode(c: $crate::fmi3::types::Instance) -> $crate::fmi3::types::Status;
            fmi3GetOutputDerivatives: GetOutputDerivatives => get_output_derivatives(c: $crate::fmi3::types::Instance, vr: *const $crate::fmi3::types::ValueReference, nvr: usize, orders: *const $crate::fmi3::types::Int32, v: *mut $crate::fmi3::types::Float64, n: usize) -> $crate::fmi3::types::Status;
            fmi3DoStep: DoStep => do_step(c: $crate::fmi3::types::Instance, t: $crate::fmi3::types::Float64, h: $crate::fmi3::types::Float64, no_prior: $crate::fmi3::types::Boolean, event_needed: *mut $crate::fmi3::types::Boolean, terminate: *mut $crate::fmi3::types::Boolean, early_return: *mut $crate::fmi3::types::Boolean, last_time: *mut $crate::fmi3::types::Float64) -> $crate::fmi3::types::Status;
            fmi3ActivateModelPartition: ActivateModelPartition => activate_model_partition(c: $crate::fmi3::types::Instance, clock: $crate::fmi3::types::ValueReference, t: $crate::fmi3::types::Float64) -> $crate::fmi3::types::Status;
        }
    };
}

/// Implementation detail of [`fn_types`]: one typedef per listed function.
#[doc(hidden)]
#[macro_export]
macro_rules! __fmi3_typedefs {
    (; $($export:ident: $typedef:ident => $generic:ident($($arg:ident: $ty:ty),*) -> $ret:ty;)*) => {
        $(
            #[doc = concat!("`", stringify!($export), "TYPE` of `fmi3FunctionTypes.h`.")]
            pub type $typedef = unsafe extern "C" fn($($ty),*) -> $ret;
        )*
    };
}

/// Signatures of `fmi3FunctionTypes.h` (the `fmi3XxxTYPE` typedefs), for importers written in
/// Rust (the tests) that call an FMU through function pointers.
pub mod fn_types {
    crate::for_each_fmi3_function!(__fmi3_typedefs);
}
