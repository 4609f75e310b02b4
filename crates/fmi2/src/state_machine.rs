//! The co-simulation states and, per function, the bit mask of states in which
//! the call is legal (the floor plan of Reference-FMUs' fmi2Functions.c).

use serde::{Deserialize, Serialize};

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum Phase {
    Instantiated = 1 << 0,
    InitializationMode = 1 << 1,
    StepComplete = 1 << 2,
    Terminated = 1 << 3,
    /// A call failed in a way that leaves the model unusable: Reset, SetFMUstate,
    /// reads and FreeInstance remain.
    Error = 1 << 4,
    /// A panic: only FreeInstance remains.
    Fatal = 1 << 5,
}

impl Phase {
    pub fn bit(self) -> u32 {
        self as u32
    }

    /// Past exitInitializationMode, with a model built from its parameters.
    pub fn initialized(self) -> bool {
        matches!(self, Phase::StepComplete | Phase::Terminated)
    }

    pub fn name(self) -> &'static str {
        match self {
            Phase::Instantiated => "Instantiated",
            Phase::InitializationMode => "InitializationMode",
            Phase::StepComplete => "StepComplete",
            Phase::Terminated => "Terminated",
            Phase::Error => "Error",
            Phase::Fatal => "Fatal",
        }
    }
}

/// A function's name and the states it may be called in.
#[derive(Debug, Clone, Copy)]
pub struct Call {
    pub name: &'static str,
    pub mask: u32,
}

impl Call {
    pub fn allowed_in(self, phase: Phase) -> bool {
        self.mask & phase.bit() != 0
    }
}

pub(crate) const INST: u32 = Phase::Instantiated as u32;
pub(crate) const INIT: u32 = Phase::InitializationMode as u32;
pub(crate) const STEP: u32 = Phase::StepComplete as u32;
pub(crate) const TERM: u32 = Phase::Terminated as u32;
pub(crate) const ERR: u32 = Phase::Error as u32;
pub(crate) const FATAL: u32 = Phase::Fatal as u32;
pub(crate) const NOT_FATAL: u32 = INST | INIT | STEP | TERM | ERR;

pub(crate) const fn call(name: &'static str, mask: u32) -> Call {
    Call { name, mask }
}

pub const SET_DEBUG_LOGGING: Call = call("fmi2SetDebugLogging", NOT_FATAL);
pub const FREE_INSTANCE: Call = call("fmi2FreeInstance", NOT_FATAL | FATAL);
pub const SETUP_EXPERIMENT: Call = call("fmi2SetupExperiment", INST);
pub const ENTER_INITIALIZATION_MODE: Call = call("fmi2EnterInitializationMode", INST);
pub const EXIT_INITIALIZATION_MODE: Call = call("fmi2ExitInitializationMode", INIT);
pub const TERMINATE: Call = call("fmi2Terminate", STEP);
pub const RESET: Call = call("fmi2Reset", NOT_FATAL);
/// Reads in `Instantiated` return start values (lenient: some importers read before they
/// enter initialisation).
pub const GET_REAL: Call = call("fmi2GetReal", NOT_FATAL);
pub const GET_INTEGER: Call = call("fmi2GetInteger", NOT_FATAL);
pub const GET_BOOLEAN: Call = call("fmi2GetBoolean", NOT_FATAL);
pub const GET_STRING: Call = call("fmi2GetString", NOT_FATAL);
/// Per-variable rules (causality/variability) are applied on top.
pub const SET_REAL: Call = call("fmi2SetReal", INST | INIT | STEP);
pub const SET_INTEGER: Call = call("fmi2SetInteger", INST | INIT | STEP);
pub const SET_BOOLEAN: Call = call("fmi2SetBoolean", INST | INIT | STEP);
pub const SET_STRING: Call = call("fmi2SetString", INST | INIT | STEP);
/// A snapshot must be taken in a sound state; restoring is how one leaves Error.
pub const GET_FMU_STATE: Call = call("fmi2GetFMUstate", INST | INIT | STEP | TERM);
pub const SET_FMU_STATE: Call = call("fmi2SetFMUstate", NOT_FATAL);
pub const FREE_FMU_STATE: Call = call("fmi2FreeFMUstate", NOT_FATAL | FATAL);
pub const SERIALIZED_FMU_STATE_SIZE: Call = call("fmi2SerializedFMUstateSize", NOT_FATAL);
pub const SERIALIZE_FMU_STATE: Call = call("fmi2SerializeFMUstate", NOT_FATAL);
pub const DESERIALIZE_FMU_STATE: Call = call("fmi2DeSerializeFMUstate", NOT_FATAL);
pub const DO_STEP: Call = call("fmi2DoStep", STEP);
/// Unsupported calls: any non-fatal state, they answer with a message.
pub const GET_DIRECTIONAL_DERIVATIVE: Call = call("fmi2GetDirectionalDerivative", NOT_FATAL);
pub const SET_REAL_INPUT_DERIVATIVES: Call = call("fmi2SetRealInputDerivatives", NOT_FATAL);
pub const GET_REAL_OUTPUT_DERIVATIVES: Call = call("fmi2GetRealOutputDerivatives", NOT_FATAL);
pub const CANCEL_STEP: Call = call("fmi2CancelStep", NOT_FATAL);
pub const GET_STATUS: Call = call("fmi2GetStatus", NOT_FATAL);
pub const GET_REAL_STATUS: Call = call("fmi2GetRealStatus", NOT_FATAL);
pub const GET_INTEGER_STATUS: Call = call("fmi2GetIntegerStatus", NOT_FATAL);
pub const GET_BOOLEAN_STATUS: Call = call("fmi2GetBooleanStatus", NOT_FATAL);
pub const GET_STRING_STATUS: Call = call("fmi2GetStringStatus", NOT_FATAL);

/// What an [`crate::Instance`] needs to know of the standard it was made through: the tag that
/// marks its pointers, the magic of its serialised states, and the calls it checks and names in
/// its messages. FMI 2.0 and FMI 3.0 co-simulation share the states of [`Phase`] (3.0's Step Mode
/// is 2.0's StepComplete) and every rule of the instance; they differ in these.
#[derive(Debug)]
pub struct Standard {
    /// "FMI 2.0", for messages.
    pub name: &'static str,
    /// The first field of every instance made through this standard.
    pub instance_tag: u64,
    /// The first bytes of a state serialised through this standard.
    pub state_magic: &'static [u8; 8],
    /// The standard's name of [`Phase::StepComplete`].
    pub step_phase: &'static str,
    pub free_instance: Call,
    pub set_debug_logging: Call,
    /// Where the start and stop time arrive (fmi2SetupExperiment, fmi3EnterInitializationMode).
    pub setup_experiment: Call,
    pub enter_initialization_mode: Call,
    pub exit_initialization_mode: Call,
    pub get_real: Call,
    pub get_integer: Call,
    pub get_boolean: Call,
    pub set_real: Call,
    pub set_integer: Call,
    pub set_boolean: Call,
    pub get_fmu_state: Call,
    pub set_fmu_state: Call,
    pub free_fmu_state: Call,
    pub serialized_fmu_state_size: Call,
    pub serialize_fmu_state: Call,
    pub deserialize_fmu_state: Call,
    pub do_step: Call,
}

impl Standard {
    /// The standard's name of `phase`.
    pub fn phase_name(&self, phase: Phase) -> &'static str {
        match phase {
            Phase::StepComplete => self.step_phase,
            other => other.name(),
        }
    }
}

/// FMI 2.0 co-simulation.
pub static FMI2: Standard = Standard {
    name: "FMI 2.0",
    instance_tag: 0x464d_4932_494e_5354, // "FMI2INST"
    state_magic: b"FMI2RSST",
    step_phase: "StepComplete",
    free_instance: FREE_INSTANCE,
    set_debug_logging: SET_DEBUG_LOGGING,
    setup_experiment: SETUP_EXPERIMENT,
    enter_initialization_mode: ENTER_INITIALIZATION_MODE,
    exit_initialization_mode: EXIT_INITIALIZATION_MODE,
    get_real: GET_REAL,
    get_integer: GET_INTEGER,
    get_boolean: GET_BOOLEAN,
    set_real: SET_REAL,
    set_integer: SET_INTEGER,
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
        assert!(!DO_STEP.allowed_in(Phase::Instantiated));
        assert!(SETUP_EXPERIMENT.allowed_in(Phase::Instantiated));
        assert!(!SETUP_EXPERIMENT.allowed_in(Phase::StepComplete));
        assert!(FREE_INSTANCE.allowed_in(Phase::Fatal));
        for c in [
            RESET,
            GET_REAL,
            SET_FMU_STATE,
            SET_DEBUG_LOGGING,
            CANCEL_STEP,
        ] {
            assert!(!c.allowed_in(Phase::Fatal), "{}", c.name);
        }
        assert!(SET_FMU_STATE.allowed_in(Phase::Error));
        assert!(!GET_FMU_STATE.allowed_in(Phase::Error));
        assert!(!SET_REAL.allowed_in(Phase::Terminated));
    }
}
