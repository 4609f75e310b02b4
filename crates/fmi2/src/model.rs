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

/// One FMU's behaviour. Clone + serde give FMU state snapshots and their
/// serialisation for free.
pub trait FmuModel:
    Clone + Send + serde::Serialize + serde::de::DeserializeOwned + 'static
{
    /// Interface GUID (generated `GUID`); fmi2Instantiate checks it.
    const GUID: &'static str;
    const MODEL_IDENTIFIER: &'static str;

    /// All variables, sorted by (type, vr) (generated `VARIABLES`).
    fn variables() -> &'static [VariableInfo];

    /// Position of (type, vr) in [`FmuModel::variables`]. The default is a binary search;
    /// bindings return the generated `variable_index`, a jump table.
    fn variable_index(ty: crate::VarType, vr: u32) -> Option<usize> {
        crate::variables::position(Self::variables(), ty, vr)
    }

    /// Fresh instance with start values (resource dir decoded from the URI, if any).
    fn instantiate(resources: Option<&Path>) -> Self;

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

    fn enter_initialization(&mut self, _start_time: f64) -> Result<(), ModelError> {
        Ok(())
    }
    /// Validate parameters and build internals.
    fn exit_initialization(&mut self) -> Result<(), ModelError>;
    fn do_step(&mut self, current_time: f64, step: f64) -> Result<(), ModelError>;
}
