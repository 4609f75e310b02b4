//! What FMI 2.0 (and the project's rules on top: bad input is an error, never a panic) allows
//! each call to return, given what the harness knows of the instance.

use std::ffi::c_int;

use fmu_conformance::{status_name, DISCARD, ERROR, FATAL, OK, WARNING};

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Phase {
    Instantiated,
    InitializationMode,
    StepComplete,
    Terminated,
    /// After an fmi2Error that the FMU says left it unusable (only reads, Reset, SetFMUstate,
    /// state bookkeeping and FreeInstance remain).
    Error,
}

impl Phase {
    /// From the variant index the layer serialises.
    pub fn from_index(i: u8) -> Option<Phase> {
        Some(match i {
            0 => Phase::Instantiated,
            1 => Phase::InitializationMode,
            2 => Phase::StepComplete,
            3 => Phase::Terminated,
            4 => Phase::Error,
            _ => return None,
        })
    }
}

/// The calls by the states they are legal in (FMI 2.0 co-simulation state machine, as the
/// layer's `state_machine.rs` implements it).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Call {
    Setup,
    Enter,
    Exit,
    Terminate,
    Set,
    DoStep,
    GetFmuState,
}
// Every other call (logging, Reset, reads, Set/Free/Serialize/DeSerialize FMUstate,
// unsupported calls, status queries) is legal in every state but Fatal.

pub fn legal(call: Call, phase: Phase) -> bool {
    use Phase::*;
    match call {
        Call::Setup | Call::Enter => phase == Instantiated,
        Call::Exit => phase == InitializationMode,
        Call::Terminate | Call::DoStep => phase == StepComplete,
        Call::Set => matches!(phase, Instantiated | InitializationMode | StepComplete),
        Call::GetFmuState => phase != Error,
    }
}

/// What the harness knows of an instance (or of the moment a state was taken).
#[derive(Debug, Clone, Copy)]
pub struct Known {
    pub phase: Phase,
    pub start: f64,
    pub stop: Option<f64>,
    /// Where the last step ended: the next currentCommunicationPoint.
    pub time: f64,
    /// Only start values, ordinary inputs and ordinary times so far: every legal call with
    /// ordinary arguments must then succeed (a refusal would be a false alarm to an importer).
    pub ordinary: bool,
}

impl Known {
    pub fn fresh() -> Known {
        Known {
            phase: Phase::Instantiated,
            start: 0.0,
            stop: None,
            time: 0.0,
            ordinary: true,
        }
    }
}

/// The statuses a call may return.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Expect {
    /// fmi2OK exactly (the normal path: some importers treat a warning as failure).
    Ok,
    /// fmi2Error exactly (illegal sequence, bad argument the standard or the project refuses).
    Error,
    /// Success (OK, Warning) or a refusal (Error): the FMU judges the values.
    Either,
    /// fmi2Discard or fmi2Error (asynchronous status queries of a synchronous FMU).
    DiscardOrError,
}

impl Expect {
    /// None if `got` is allowed, else why not.
    pub fn judge(self, got: c_int) -> Option<String> {
        if got == FATAL {
            return Some("fmi2Fatal: the instance is dead (a panic or worse)".into());
        }
        if !(OK..=ERROR).contains(&got) {
            return Some(format!("{} ({got}): not allowed here", status_name(got)));
        }
        let fine = match self {
            Expect::Ok => got == OK,
            Expect::Error => got == ERROR,
            Expect::Either => got == OK || got == WARNING || got == ERROR,
            Expect::DiscardOrError => got == DISCARD || got == ERROR,
        };
        (!fine).then(|| format!("returned {}, expected {self:?}", status_name(got)))
    }
}

pub fn succeeded(status: c_int) -> bool {
    status == OK || status == WARNING
}
