//! FMI 3.0 co-simulation without event mode: the states are those of [`crate::Phase`] (Step Mode is
//! `StepComplete`), and per function the states in which the call is legal. Event mode,
//! configuration mode, clocks, model exchange and scheduled execution are not offered: their
//! calls answer fmi3Error with a message that says so.

#[cfg(test)]
use crate::state_machine::Phase;
use crate::state_machine::{call, Call, Standard, FATAL, INIT, INST, NOT_FATAL, STEP, TERM};

pub const FREE_INSTANCE: Call = call("fmi3FreeInstance", NOT_FATAL | FATAL);
pub const SET_DEBUG_LOGGING: Call = call("fmi3SetDebugLogging", NOT_FATAL);
pub const ENTER_INITIALIZATION_MODE: Call = call("fmi3EnterInitializationMode", INST);
pub const EXIT_INITIALIZATION_MODE: Call = call("fmi3ExitInitializationMode", INIT);
pub const TERMINATE: Call = call("fmi3Terminate", STEP);
pub const RESET: Call = call("fmi3Reset", NOT_FATAL);
/// Reads in `Instantiated` return start values, as with FMI 2.0.
pub const GET_FLOAT64: Call = call("fmi3GetFloat64", NOT_FATAL);
pub const GET_INT32: Call = call("fmi3GetInt32", NOT_FATAL);
pub const GET_BOOLEAN: Call = call("fmi3GetBoolean", NOT_FATAL);
/// Per-variable rules (causality/variability) are applied on top.
pub const SET_FLOAT64: Call = call("fmi3SetFloat64", INST | INIT | STEP);
pub const SET_INT32: Call = call("fmi3SetInt32", INST | INIT | STEP);
pub const SET_BOOLEAN: Call = call("fmi3SetBoolean", INST | INIT | STEP);
pub const GET_NUMBER_OF_VARIABLE_DEPENDENCIES: Call =
    call("fmi3GetNumberOfVariableDependencies", NOT_FATAL);
pub const GET_VARIABLE_DEPENDENCIES: Call = call("fmi3GetVariableDependencies", NOT_FATAL);
pub const GET_FMU_STATE: Call = call("fmi3GetFMUState", INST | INIT | STEP | TERM);
pub const SET_FMU_STATE: Call = call("fmi3SetFMUState", NOT_FATAL);
pub const FREE_FMU_STATE: Call = call("fmi3FreeFMUState", NOT_FATAL | FATAL);
pub const SERIALIZED_FMU_STATE_SIZE: Call = call("fmi3SerializedFMUStateSize", NOT_FATAL);
pub const SERIALIZE_FMU_STATE: Call = call("fmi3SerializeFMUState", NOT_FATAL);
pub const DESERIALIZE_FMU_STATE: Call = call("fmi3DeserializeFMUState", NOT_FATAL);
pub const DO_STEP: Call = call("fmi3DoStep", STEP);

/// A call this layer does not offer: legal in any state that is not Fatal, answered with an
/// error that says why.
pub const fn unsupported(name: &'static str) -> Call {
    call(name, NOT_FATAL)
}

/// FMI 3.0 co-simulation.
pub static FMI3: Standard = Standard {
    name: "FMI 3.0",
    instance_tag: 0x464d_4933_494e_5354, // "FMI3INST"
    state_magic: b"FMI3RSST",
    step_phase: "StepMode",
    free_instance: FREE_INSTANCE,
    set_debug_logging: SET_DEBUG_LOGGING,
    setup_experiment: ENTER_INITIALIZATION_MODE,
    enter_initialization_mode: ENTER_INITIALIZATION_MODE,
    exit_initialization_mode: EXIT_INITIALIZATION_MODE,
    get_real: GET_FLOAT64,
    get_integer: GET_INT32,
    get_boolean: GET_BOOLEAN,
    set_real: SET_FLOAT64,
    set_integer: SET_INT32,
    set_boolean: SET_BOOLEAN,
    get_fmu_state: GET_FMU_STATE,
    set_fmu_state: SET_FMU_STATE,
    free_fmu_state: FREE_FMU_STATE,
    serialized_fmu_state_size: SERIALIZED_FMU_STATE_SIZE,
    serialize_fmu_state: SERIALIZE_FMU_STATE,
    deserialize_fmu_state: DESERIALIZE_FMU_STATE,
    do_step: DO_STEP,
};

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn masks() {
        assert!(DO_STEP.allowed_in(Phase::StepComplete));
        assert!(!DO_STEP.allowed_in(Phase::InitializationMode));
        assert!(ENTER_INITIALIZATION_MODE.allowed_in(Phase::Instantiated));
        assert!(!ENTER_INITIALIZATION_MODE.allowed_in(Phase::StepComplete));
        assert!(FREE_INSTANCE.allowed_in(Phase::Fatal));
        assert!(!unsupported("fmi3EnterEventMode").allowed_in(Phase::Fatal));
        assert_eq!(FMI3.phase_name(Phase::StepComplete), "StepMode");
        assert_ne!(FMI3.instance_tag, crate::state_machine::FMI2.instance_tag);
        assert_ne!(FMI3.state_magic, crate::state_machine::FMI2.state_magic);
    }
}
