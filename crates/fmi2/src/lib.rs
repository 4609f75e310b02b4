//! FMI 2.0 co-simulation export layer, written once for every model.
//!
//! A model implements [`FmuModel`]; a binding crate (a `cdylib`) writes
//! `fmi2::export_fmu!(MyModel);` and gets every FMI 2.0 common and co-simulation
//! function, each a one-line delegation to a generic function in [`abi`].
//! The layer checks value references, the call sequence, step continuity and
//! pointers; logs through the importer's callback; snapshots and serialises FMU
//! state; and contains panics (`fmi2Fatal`). Binding crates must keep the default
//! `panic = "unwind"` for that containment to work.

pub mod abi;
pub mod binding;
pub mod declare;
pub mod fmu_state;
pub mod instance;
pub mod logger;
pub mod model;
pub mod number;
pub mod owned_states;
pub mod panic_guard;
pub mod state_machine;
pub mod types;
pub mod uri;
pub mod variables;

pub use instance::Instance;
pub use logger::REQUIRED_LOG_CATEGORIES;
pub use model::{FmuModel, ModelError};
pub use number::Compact;
pub use state_machine::Phase;
pub use types::Status;
pub use variables::{Causality, Initial, VarType, Variability, VariableInfo};

/// Export every FMI 2.0 common and co-simulation function for `$model`.
///
/// Use once, at the root of a `cdylib` crate. Each function's type is checked
/// against the `fmi2FunctionTypes.h` signature in [`types::fn_types`].
#[macro_export]
macro_rules! export_fmu {
    ($model:ty) => {
        $crate::__export_fmu_fns!($model);
        // Compile-time check of every signature against fmi2FunctionTypes.h.
        const _: () = {
            use $crate::types::fn_types as t;
            let _: t::GetTypesPlatform = fmi2GetTypesPlatform;
            let _: t::GetVersion = fmi2GetVersion;
            let _: t::SetDebugLogging = fmi2SetDebugLogging;
            let _: t::Instantiate = fmi2Instantiate;
            let _: t::FreeInstance = fmi2FreeInstance;
            let _: t::SetupExperiment = fmi2SetupExperiment;
            let _: t::Simple = fmi2EnterInitializationMode;
            let _: t::Simple = fmi2ExitInitializationMode;
            let _: t::Simple = fmi2Terminate;
            let _: t::Simple = fmi2Reset;
            let _: t::GetReal = fmi2GetReal;
            let _: t::GetInteger = fmi2GetInteger;
            let _: t::GetBoolean = fmi2GetBoolean;
            let _: t::GetString = fmi2GetString;
            let _: t::SetReal = fmi2SetReal;
            let _: t::SetInteger = fmi2SetInteger;
            let _: t::SetBoolean = fmi2SetBoolean;
            let _: t::SetString = fmi2SetString;
            let _: t::GetFmuState = fmi2GetFMUstate;
            let _: t::SetFmuState = fmi2SetFMUstate;
            let _: t::FreeFmuState = fmi2FreeFMUstate;
            let _: t::SerializedFmuStateSize = fmi2SerializedFMUstateSize;
            let _: t::SerializeFmuState = fmi2SerializeFMUstate;
            let _: t::DeSerializeFmuState = fmi2DeSerializeFMUstate;
            let _: t::GetDirectionalDerivative = fmi2GetDirectionalDerivative;
            let _: t::SetRealInputDerivatives = fmi2SetRealInputDerivatives;
            let _: t::GetRealOutputDerivatives = fmi2GetRealOutputDerivatives;
            let _: t::DoStep = fmi2DoStep;
            let _: t::Simple = fmi2CancelStep;
            let _: t::GetStatus = fmi2GetStatus;
            let _: t::GetRealStatus = fmi2GetRealStatus;
            let _: t::GetIntegerStatus = fmi2GetIntegerStatus;
            let _: t::GetBooleanStatus = fmi2GetBooleanStatus;
            let _: t::GetStringStatus = fmi2GetStringStatus;
        };
    };
}

/// Implementation detail of [`export_fmu!`]: the functions themselves.
#[doc(hidden)]
#[macro_export]
macro_rules! __export_fmu_fns {
    ($model:ty) => {
        $crate::__export_fmu_fns!(@fns $model;
            fmi2SetDebugLogging => set_debug_logging(c: $crate::types::Component, on: $crate::types::Boolean, n: usize, cats: *const $crate::types::FmiString) -> $crate::types::Status;
            fmi2SetupExperiment => setup_experiment(c: $crate::types::Component, tol_def: $crate::types::Boolean, tol: f64, start: f64, stop_def: $crate::types::Boolean, stop: f64) -> $crate::types::Status;
            fmi2EnterInitializationMode => enter_initialization_mode(c: $crate::types::Component) -> $crate::types::Status;
            fmi2ExitInitializationMode => exit_initialization_mode(c: $crate::types::Component) -> $crate::types::Status;
            fmi2Terminate => terminate(c: $crate::types::Component) -> $crate::types::Status;
            fmi2Reset => reset(c: $crate::types::Component) -> $crate::types::Status;
            fmi2GetReal => get_real(c: $crate::types::Component, vr: *const u32, n: usize, v: *mut f64) -> $crate::types::Status;
            fmi2GetInteger => get_integer(c: $crate::types::Component, vr: *const u32, n: usize, v: *mut $crate::types::Integer) -> $crate::types::Status;
            fmi2GetBoolean => get_boolean(c: $crate::types::Component, vr: *const u32, n: usize, v: *mut $crate::types::Boolean) -> $crate::types::Status;
            fmi2GetString => get_string(c: $crate::types::Component, vr: *const u32, n: usize, v: *mut $crate::types::FmiString) -> $crate::types::Status;
            fmi2SetReal => set_real(c: $crate::types::Component, vr: *const u32, n: usize, v: *const f64) -> $crate::types::Status;
            fmi2SetInteger => set_integer(c: $crate::types::Component, vr: *const u32, n: usize, v: *const $crate::types::Integer) -> $crate::types::Status;
            fmi2SetBoolean => set_boolean(c: $crate::types::Component, vr: *const u32, n: usize, v: *const $crate::types::Boolean) -> $crate::types::Status;
            fmi2SetString => set_string(c: $crate::types::Component, vr: *const u32, n: usize, v: *const $crate::types::FmiString) -> $crate::types::Status;
            fmi2GetFMUstate => get_fmu_state(c: $crate::types::Component, s: *mut $crate::types::FmuStatePtr) -> $crate::types::Status;
            fmi2SetFMUstate => set_fmu_state(c: $crate::types::Component, s: $crate::types::FmuStatePtr) -> $crate::types::Status;
            fmi2FreeFMUstate => free_fmu_state(c: $crate::types::Component, s: *mut $crate::types::FmuStatePtr) -> $crate::types::Status;
            fmi2SerializedFMUstateSize => serialized_fmu_state_size(c: $crate::types::Component, s: $crate::types::FmuStatePtr, size: *mut usize) -> $crate::types::Status;
            fmi2SerializeFMUstate => serialize_fmu_state(c: $crate::types::Component, s: $crate::types::FmuStatePtr, b: *mut $crate::types::Byte, size: usize) -> $crate::types::Status;
            fmi2DeSerializeFMUstate => deserialize_fmu_state(c: $crate::types::Component, b: *const $crate::types::Byte, size: usize, s: *mut $crate::types::FmuStatePtr) -> $crate::types::Status;
            fmi2GetDirectionalDerivative => get_directional_derivative(c: $crate::types::Component, u: *const u32, nu: usize, k: *const u32, nk: usize, dk: *const f64, du: *mut f64) -> $crate::types::Status;
            fmi2SetRealInputDerivatives => set_real_input_derivatives(c: $crate::types::Component, vr: *const u32, n: usize, o: *const $crate::types::Integer, v: *const f64) -> $crate::types::Status;
            fmi2GetRealOutputDerivatives => get_real_output_derivatives(c: $crate::types::Component, vr: *const u32, n: usize, o: *const $crate::types::Integer, v: *mut f64) -> $crate::types::Status;
            fmi2DoStep => do_step(c: $crate::types::Component, t: f64, h: f64, no_prior: $crate::types::Boolean) -> $crate::types::Status;
            fmi2CancelStep => cancel_step(c: $crate::types::Component) -> $crate::types::Status;
            fmi2GetStatus => get_status(c: $crate::types::Component, k: ::std::ffi::c_int, v: *mut $crate::types::Status) -> $crate::types::Status;
            fmi2GetRealStatus => get_real_status(c: $crate::types::Component, k: ::std::ffi::c_int, v: *mut f64) -> $crate::types::Status;
            fmi2GetIntegerStatus => get_integer_status(c: $crate::types::Component, k: ::std::ffi::c_int, v: *mut $crate::types::Integer) -> $crate::types::Status;
            fmi2GetBooleanStatus => get_boolean_status(c: $crate::types::Component, k: ::std::ffi::c_int, v: *mut $crate::types::Boolean) -> $crate::types::Status;
            fmi2GetStringStatus => get_string_status(c: $crate::types::Component, k: ::std::ffi::c_int, v: *mut $crate::types::FmiString) -> $crate::types::Status;
        );

        /// Returns "default".
        #[no_mangle]
        pub extern "C" fn fmi2GetTypesPlatform() -> *const ::std::ffi::c_char {
            $crate::abi::get_types_platform()
        }

        /// Returns "2.0".
        #[no_mangle]
        pub extern "C" fn fmi2GetVersion() -> *const ::std::ffi::c_char {
            $crate::abi::get_version()
        }

        /// # Safety
        /// FMI 2.0 caller contract.
        #[no_mangle]
        pub unsafe extern "C" fn fmi2Instantiate(
            name: $crate::types::FmiString,
            ty: ::std::ffi::c_int,
            guid: $crate::types::FmiString,
            resources: $crate::types::FmiString,
            functions: *const $crate::types::CallbackFunctions,
            visible: $crate::types::Boolean,
            logging_on: $crate::types::Boolean,
        ) -> $crate::types::Component {
            // SAFETY: forwarded caller contract.
            unsafe { $crate::abi::instantiate::<$model>(name, ty, guid, resources, functions, visible, logging_on) }
        }

        /// # Safety
        /// FMI 2.0 caller contract.
        #[no_mangle]
        pub unsafe extern "C" fn fmi2FreeInstance(c: $crate::types::Component) {
            // SAFETY: forwarded caller contract.
            unsafe { $crate::abi::free_instance::<$model>(c) }
        }
    };
    (@fns $model:ty; $($export:ident => $generic:ident($($arg:ident: $ty:ty),*) -> $ret:ty;)*) => {
        $(
            /// # Safety
            /// FMI 2.0 caller contract.
            #[no_mangle]
            pub unsafe extern "C" fn $export($($arg: $ty),*) -> $ret {
                // SAFETY: forwarded caller contract.
                unsafe { $crate::abi::$generic::<$model>($($arg),*) }
            }
        )*
    };
}

/// Inside `impl FmuModel for ...`: the identity and variable table items, taken from the
/// declarations ([`declare!`] gives `MODEL_IDENTIFIER`, `VARIABLES` and `variable_index`;
/// `GUID` comes from [`description_guid!`]), all in scope.
#[macro_export]
macro_rules! generated_interface {
    () => {
        const GUID: &'static str = GUID;
        const MODEL_IDENTIFIER: &'static str = MODEL_IDENTIFIER;

        fn variables() -> &'static [$crate::VariableInfo] {
            VARIABLES
        }

        fn variable_index(ty: $crate::VarType, vr: u32) -> Option<usize> {
            variable_index(ty, vr)
        }
    };
}
