//! The FMI 2.0 co-simulation functions an importer resolves from an FMU's library.

use fmi2::types::{
    Boolean, Byte, CallbackFunctions, Component, FmiString, FmuStatePtr, Integer, Real,
    ValueReference,
};
use std::ffi::{c_char, c_int};

// The importer's own transcription of fmi2FunctionTypes.h, kept apart from the exporter's list
// (`fmi2::for_each_fmi2_function!`) on purpose: statuses are read as plain ints, so any value
// an FMU returns is seen, and a slip in the exporter's list cannot hide behind the same slip here.
macro_rules! api {
    ($($field:ident = $sym:literal: fn($($arg:ty),*) $(-> $ret:ty)?;)*) => {
        /// Every FMI 2.0 common and co-simulation function, as resolved from the library.
        pub struct Api {
            $(pub $field: unsafe extern "C" fn($($arg),*) $(-> $ret)?,)*
        }

        /// The names an importer resolves (fmi2Functions.h, common + co-simulation).
        pub const FMI2_CS_FUNCTIONS: &[&str] = &[$($sym),*];

        impl Api {
            /// # Safety
            /// `lib` is an FMI 2.0 FMU binary whose symbols have the standard's types.
            pub(crate) unsafe fn load(lib: &libloading::Library) -> Result<Api, String> {
                Ok(Api {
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

api! {
    get_types_platform = "fmi2GetTypesPlatform": fn() -> *const c_char;
    get_version = "fmi2GetVersion": fn() -> *const c_char;
    set_debug_logging = "fmi2SetDebugLogging": fn(Component, Boolean, usize, *const FmiString) -> c_int;
    instantiate = "fmi2Instantiate": fn(FmiString, c_int, FmiString, FmiString, *const CallbackFunctions, Boolean, Boolean) -> Component;
    free_instance = "fmi2FreeInstance": fn(Component);
    setup_experiment = "fmi2SetupExperiment": fn(Component, Boolean, Real, Real, Boolean, Real) -> c_int;
    enter_initialization_mode = "fmi2EnterInitializationMode": fn(Component) -> c_int;
    exit_initialization_mode = "fmi2ExitInitializationMode": fn(Component) -> c_int;
    terminate = "fmi2Terminate": fn(Component) -> c_int;
    reset = "fmi2Reset": fn(Component) -> c_int;
    get_real = "fmi2GetReal": fn(Component, *const ValueReference, usize, *mut Real) -> c_int;
    get_integer = "fmi2GetInteger": fn(Component, *const ValueReference, usize, *mut Integer) -> c_int;
    get_boolean = "fmi2GetBoolean": fn(Component, *const ValueReference, usize, *mut Boolean) -> c_int;
    get_string = "fmi2GetString": fn(Component, *const ValueReference, usize, *mut FmiString) -> c_int;
    set_real = "fmi2SetReal": fn(Component, *const ValueReference, usize, *const Real) -> c_int;
    set_integer = "fmi2SetInteger": fn(Component, *const ValueReference, usize, *const Integer) -> c_int;
    set_boolean = "fmi2SetBoolean": fn(Component, *const ValueReference, usize, *const Boolean) -> c_int;
    set_string = "fmi2SetString": fn(Component, *const ValueReference, usize, *const FmiString) -> c_int;
    get_fmu_state = "fmi2GetFMUstate": fn(Component, *mut FmuStatePtr) -> c_int;
    set_fmu_state = "fmi2SetFMUstate": fn(Component, FmuStatePtr) -> c_int;
    free_fmu_state = "fmi2FreeFMUstate": fn(Component, *mut FmuStatePtr) -> c_int;
    serialized_fmu_state_size = "fmi2SerializedFMUstateSize": fn(Component, FmuStatePtr, *mut usize) -> c_int;
    serialize_fmu_state = "fmi2SerializeFMUstate": fn(Component, FmuStatePtr, *mut Byte, usize) -> c_int;
    deserialize_fmu_state = "fmi2DeSerializeFMUstate": fn(Component, *const Byte, usize, *mut FmuStatePtr) -> c_int;
    get_directional_derivative = "fmi2GetDirectionalDerivative": fn(Component, *const ValueReference, usize, *const ValueReference, usize, *const Real, *mut Real) -> c_int;
    set_real_input_derivatives = "fmi2SetRealInputDerivatives": fn(Component, *const ValueReference, usize, *const Integer, *const Real) -> c_int;
    get_real_output_derivatives = "fmi2GetRealOutputDerivatives": fn(Component, *const ValueReference, usize, *const Integer, *mut Real) -> c_int;
    do_step = "fmi2DoStep": fn(Component, Real, Real, Boolean) -> c_int;
    cancel_step = "fmi2CancelStep": fn(Component) -> c_int;
    get_status = "fmi2GetStatus": fn(Component, c_int, *mut c_int) -> c_int;
    get_real_status = "fmi2GetRealStatus": fn(Component, c_int, *mut Real) -> c_int;
    get_integer_status = "fmi2GetIntegerStatus": fn(Component, c_int, *mut Integer) -> c_int;
    get_boolean_status = "fmi2GetBooleanStatus": fn(Component, c_int, *mut Boolean) -> c_int;
    get_string_status = "fmi2GetStringStatus": fn(Component, c_int, *mut FmiString) -> c_int;
}
