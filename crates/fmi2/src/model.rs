//! What a model provides. It knows nothing of the C ABI: the layer checks value
//! references, states and pointers before calling it.

use std::fmt;
use std::path::Path;

use crate::variables::VariableInfo;

/// A model's refusal, with a message that names the variable, e.g.
/// `"Jx = -1: must be > 0"`. The layer logs it and returns `fmi2Error`.
#[derive(Debug, Clone, PartialEq)]
pub struct ModelError(pub String);

impl ModelError {
    pub fn new(msg: impl Into<String>) -> Self {
        ModelError(msg.into())
    }

    /// For a value reference the model does not handle for that type.
    pub fn unknown_vr(vr: u32) -> Self {
        ModelError(format!("unknown value reference {vr}"))
    }
}

impl fmt::Display for ModelError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for ModelError {}

/// What a model's declarations give ([`crate::declare!`] implements it): its identity, its
/// variable table and the accessors of its variables.
pub trait Interface: Sized {
    /// Interface GUID (the committed description's, [`crate::description_guid!`]);
    /// fmi2Instantiate checks it.
    const GUID: &'static str;
    const MODEL_IDENTIFIER: &'static str;

    /// All variables, sorted by (type, vr) (`VARIABLES` of [`crate::declare!`]).
    fn variables() -> &'static [VariableInfo];

    /// Position of (type, vr) in [`Interface::variables`]. The default is a binary search;
    /// bindings return the declared `variable_index`, a jump table.
    fn variable_index(ty: crate::VarType, vr: u32) -> Option<usize> {
        crate::variables::position(Self::variables(), ty, vr)
    }

    /// The FMI 3.0 variables, sorted by value reference; or why the model has no FMI 3.0
    /// interface (fmi3InstantiateCoSimulation refuses it with that message).
    fn variables3() -> Result<&'static [crate::variables::Variable3], &'static str> {
        Err("no FMI 3.0 variable table: the model is not declared with fmi2::declare!")
    }

    /// Position of the 3.0 variable `vr` in [`Interface::variables3`]. The default is a binary
    /// search; bindings return the declared `variable3_index`, a jump table.
    fn variable3_index(vr: u32) -> Option<usize> {
        crate::variables::position3(Self::variables3().ok()?, vr)
    }

    /// Every FMI 3.0 variable but `time` is the FMI 2.0 variable of its value reference (no
    /// array is presented as one): the FMI 3.0 gets and sets then look up the 2.0 table alone.
    const FMI3_IS_FMI2: bool = false;

    fn get_real(&self, vr: u32) -> Result<f64, ModelError>;
    fn set_real(&mut self, vr: u32, v: f64) -> Result<(), ModelError>;

    fn get_integer(&self, vr: u32) -> Result<i32, ModelError> {
        Err(ModelError::unknown_vr(vr))
    }
    fn set_integer(&mut self, vr: u32, _v: i32) -> Result<(), ModelError> {
        Err(ModelError::unknown_vr(vr))
    }
    fn get_boolean(&self, vr: u32) -> Result<bool, ModelError> {
        Err(ModelError::unknown_vr(vr))
    }
    fn set_boolean(&mut self, vr: u32, _v: bool) -> Result<(), ModelError> {
        Err(ModelError::unknown_vr(vr))
    }

    /// Would `set_real(vr, v)` accept `v`? Checked for every value of an fmi2SetReal before
    /// any is applied, so a call with one bad value changes nothing (all or nothing). The
    /// default accepts everything and leaves the judgement to `set_real`.
    fn check_real(&self, _vr: u32, _v: f64) -> Result<(), ModelError> {
        Ok(())
    }
    /// As [`Interface::check_real`], for fmi2SetInteger.
    fn check_integer(&self, _vr: u32, _v: i32) -> Result<(), ModelError> {
        Ok(())
    }
    /// As [`Interface::check_real`], for fmi2SetBoolean.
    fn check_boolean(&self, _vr: u32, _v: bool) -> Result<(), ModelError> {
        Ok(())
    }
}

/// One FMU's behaviour. Clone + serde give FMU state snapshots and their
/// serialisation for free.
pub trait FmuModel:
    Interface + Clone + Send + serde::Serialize + serde::de::DeserializeOwned + 'static
{
    /// Fresh instance with start values (resource dir decoded from the URI, if any).
    fn instantiate(resources: Option<&Path>) -> Self;

    /// The invariants every instance that has left Initialization Mode meets (parameters in
    /// range, internal states finite, ...). A state restored by fmi2SetFMUstate or
    /// fmi2DeSerializeFMUstate must meet exactly these or be refused, naming the field.
    /// `initialized` is false for a state taken before exitInitializationMode, where only
    /// the parameter checks apply.
    fn validate_state(&self, _initialized: bool) -> Result<(), ModelError> {
        Ok(())
    }

    /// As [`FmuModel::validate_state`], told the exact phase the restored state claims:
    /// InitializationMode and Error both have `initialized == false`, yet only the first can
    /// come from fmi2GetFMUstate (the layer takes no snapshot in Error), so a model can hold an
    /// InitializationMode state to the InitializationMode invariants. The layer calls this one;
    /// the default defers to `validate_state`.
    fn validate_restored(&self, phase: crate::Phase) -> Result<(), ModelError> {
        self.validate_state(phase.initialized())
    }

    /// What the model accepted but had to condition during the last successful fmi2DoStep
    /// (a state held at a bound, say), as one message. The layer logs it as a warning and
    /// returns fmi2Warning, as FMI 2.0 asks when a warning was logged. Polled after every
    /// successful step, so it must be cheap when there is nothing to say; the default never has.
    fn take_warning(&mut self) -> Option<String> {
        None
    }

    fn enter_initialization(&mut self, _start_time: f64) -> Result<(), ModelError> {
        Ok(())
    }
    /// Validate parameters and build internals.
    fn exit_initialization(&mut self) -> Result<(), ModelError>;
    fn do_step(&mut self, current_time: f64, step: f64) -> Result<(), ModelError>;
}
