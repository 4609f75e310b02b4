//! One FMU instance: the model, the layer's clock and state, the logger, and the
//! safe-Rust implementation of every call (the `abi` module only converts pointers).

use std::ffi::CStr;
use std::path::PathBuf;

use crate::fmu_state::{self, LayerState, Snapshot};
use crate::logger::{Category, Logger};
use crate::model::{FmuModel, ModelError};
use crate::number::{Compact, CompactOption};
use crate::owned_states::OwnedStates;
use crate::state_machine::{Call, Phase, Standard};
use crate::types::{FmuStatePtr, Status};
use crate::variables::{self, VarType};

/// Behind every `fmi2Component` and `fmi3Instance`. `repr(C)` with tag and GUID first, so a
/// pointer from another FMU built on this layer (loaded in the same process), or one made
/// through the other standard, is refused.
#[repr(C)]
pub struct Instance<M: FmuModel> {
    tag: u64,
    guid: &'static str,
    /// The standard the instance was made through: its calls' names and rules.
    pub(crate) std: &'static Standard,
    pub(crate) logger: Logger,
    resources: Option<PathBuf>,
    pub(crate) layer: LayerState,
    pub(crate) model: M,
    /// FMU states handed out and not yet freed; dropped (freed) with the instance.
    states: OwnedStates<M>,
}

impl<M: FmuModel> Instance<M> {
    pub fn new(std: &'static Standard, logger: Logger, resources: Option<PathBuf>) -> Self {
        let model = M::instantiate(resources.as_deref());
        Instance {
            tag: std.instance_tag,
            guid: M::GUID,
            std,
            logger,
            resources,
            layer: LayerState::new(),
            model,
            states: OwnedStates::new(),
        }
    }

    /// # Safety
    /// `c` is NULL or what fmi2Instantiate (fmi3InstantiateCoSimulation for `std` = FMI 3.0)
    /// returned and not yet freed.
    pub(crate) unsafe fn from_component<'a>(
        c: *mut std::ffi::c_void,
        std: &Standard,
    ) -> Option<&'a mut Self> {
        if c.is_null() {
            return None;
        }
        let p = c.cast::<Self>();
        // SAFETY: tag and guid are the first repr(C) fields of every Instance<_>;
        // the rest is only touched after both match.
        unsafe {
            if (*p).tag != std.instance_tag || (*p).guid != M::GUID {
                return None;
            }
            Some(&mut *p)
        }
    }

    /// Mark as freed (a second fmi2FreeInstance of a stale pointer is then refused
    /// while the memory is still mapped).
    pub(crate) fn retire(&mut self) {
        self.tag = 0;
    }

    pub fn model(&self) -> &M {
        &self.model
    }

    pub fn phase(&self) -> Phase {
        self.layer.phase
    }

    pub fn resources(&self) -> Option<&std::path::Path> {
        self.resources.as_deref()
    }

    /// FMU states handed out and not yet freed (fmi2FreeInstance frees them).
    pub fn live_states(&self) -> usize {
        self.states.len()
    }

    pub(crate) fn illegal(&self, call: Call) -> Status {
        self.logger.error(format_args!(
            "illegal call sequence: {} in state {}",
            call.name,
            self.std.phase_name(self.layer.phase)
        ));
        Status::Error
    }

    pub(crate) fn fail(&self, call: Call, e: &ModelError) -> Status {
        self.logger.error(format_args!("{}: {}", call.name, e));
        Status::Error
    }

    pub(crate) fn fail_msg(&self, call: Call, msg: &str) -> Status {
        self.logger.error(format_args!("{}: {}", call.name, msg));
        Status::Error
    }

    fn event(&self, args: std::fmt::Arguments<'_>) {
        self.logger.log(Status::Ok, Category::Events, args);
    }

    pub fn set_debug_logging(&mut self, on: bool, categories: &[&CStr]) -> Status {
        match self.logger.set_debug_logging(on, categories) {
            Ok(()) => Status::Ok,
            Err(e) => self.fail_msg(self.std.set_debug_logging, &e),
        }
    }

    pub fn setup_experiment(&mut self, start: f64, stop: Option<f64>) -> Status {
        let call = self.std.setup_experiment;
        if !start.is_finite() {
            return self.fail_msg(
                call,
                &format!("startTime = {}: must be finite", Compact(start)),
            );
        }
        if let Some(stop) = stop {
            if !(stop.is_finite() && stop >= start) {
                return self.fail_msg(
                    call,
                    &format!(
                        "stopTime = {}: must be finite and >= startTime = {}",
                        Compact(stop),
                        Compact(start)
                    ),
                );
            }
        }
        self.layer.start_time = start;
        self.layer.stop_time = stop;
        self.layer.time = start;
        self.event(format_args!(
            "setup experiment: start {}, stop {}",
            Compact(start),
            CompactOption(stop)
        ));
        Status::Ok
    }

    pub fn enter_initialization_mode(&mut self) -> Status {
        match self.model.enter_initialization(self.layer.start_time) {
            Ok(()) => {
                self.layer.phase = Phase::InitializationMode;
                self.event(format_args!("entered initialization mode"));
                Status::Ok
            }
            Err(e) => {
                self.layer.phase = Phase::Error;
                self.fail(self.std.enter_initialization_mode, &e)
            }
        }
    }

    pub fn exit_initialization_mode(&mut self) -> Status {
        match self.model.exit_initialization() {
            Ok(()) => {
                self.layer.phase = Phase::StepComplete;
                self.layer.time = self.layer.start_time;
                self.event(format_args!("exited initialization mode"));
                Status::Ok
            }
            Err(e) => {
                self.layer.phase = Phase::Error;
                self.fail(self.std.exit_initialization_mode, &e)
            }
        }
    }

    pub fn terminate(&mut self) -> Status {
        self.layer.phase = Phase::Terminated;
        self.event(format_args!(
            "terminated at t = {}",
            Compact(self.layer.time)
        ));
        Status::Ok
    }

    /// Back to Instantiated with a fresh model from the same resources.
    pub fn reset(&mut self) -> Status {
        self.model = M::instantiate(self.resources.as_deref());
        self.layer = LayerState::new();
        self.event(format_args!("reset"));
        Status::Ok
    }

    /// Shared by the typed getters: VR check, then the model, element by element (`pairs`:
    /// a 2.0 value reference and where its value goes). No allocation unless something fails.
    pub(crate) fn get_values<'o, T: 'o>(
        &self,
        call: Call,
        ty: VarType,
        pairs: impl Iterator<Item = (u32, &'o mut T)>,
        get: impl Fn(&M, u32) -> Result<T, ModelError>,
    ) -> Status {
        for (vr, slot) in pairs {
            if variables::lookup::<M>(ty, vr).is_none() {
                return self.fail_msg(call, &format!("unknown value reference {vr}"));
            }
            match get(&self.model, vr) {
                Ok(v) => *slot = v,
                Err(e) => return self.fail(call, &e),
            }
        }
        Status::Ok
    }

    /// Shared by the typed setters, all or nothing: first every value is checked (VR,
    /// causality/variability/state, then the model's own `check`, which also judges NaN and
    /// infinity); only when all pass are they applied. `pairs` (a 2.0 value reference and its
    /// value) is walked twice. No allocation unless something fails.
    pub(crate) fn set_values<T: Copy>(
        &mut self,
        call: Call,
        ty: VarType,
        pairs: impl Iterator<Item = (u32, T)> + Clone,
        check: impl Fn(&M, u32, T) -> Result<(), ModelError>,
        set: impl Fn(&mut M, u32, T) -> Result<(), ModelError>,
    ) -> Status {
        let phase = self.layer.phase;
        for (vr, v) in pairs.clone() {
            let Some(info) = variables::lookup::<M>(ty, vr) else {
                return self.fail_msg(call, &format!("unknown value reference {vr}"));
            };
            if !variables::settable(info, phase) {
                return self.fail_msg(
                    call,
                    &format!(
                        "variable '{}' ({} {}) cannot be set in state {}",
                        info.name,
                        info.variability.as_str(),
                        info.causality.as_str(),
                        self.std.phase_name(phase)
                    ),
                );
            }
            if let Err(e) = check(&self.model, vr, v) {
                return self.fail(call, &e);
            }
        }
        for (vr, v) in pairs {
            if let Err(e) = set(&mut self.model, vr, v) {
                return self.fail(call, &e);
            }
        }
        Status::Ok
    }

    pub fn get_real(&self, vrs: &[u32], out: &mut [f64]) -> Status {
        let pairs = vrs.iter().copied().zip(out.iter_mut());
        self.get_values(self.std.get_real, VarType::Real, pairs, M::get_real)
    }

    pub fn get_integer(&self, vrs: &[u32], out: &mut [i32]) -> Status {
        let pairs = vrs.iter().copied().zip(out.iter_mut());
        self.get_values(
            self.std.get_integer,
            VarType::Integer,
            pairs,
            M::get_integer,
        )
    }

    pub fn get_boolean(&self, vrs: &[u32], out: &mut [i32]) -> Status {
        let pairs = vrs.iter().copied().zip(out.iter_mut());
        self.get_values(self.std.get_boolean, VarType::Boolean, pairs, |m, vr| {
            m.get_boolean(vr).map(i32::from)
        })
    }

    pub fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> Status {
        let pairs = vrs.iter().copied().zip(values.iter().copied());
        self.set_values(
            self.std.set_real,
            VarType::Real,
            pairs,
            M::check_real,
            M::set_real,
        )
    }

    pub fn set_integer(&mut self, vrs: &[u32], values: &[i32]) -> Status {
        let pairs = vrs.iter().copied().zip(values.iter().copied());
        self.set_values(
            self.std.set_integer,
            VarType::Integer,
            pairs,
            M::check_integer,
            M::set_integer,
        )
    }

    /// Any non-zero fmi2Boolean is true.
    pub fn set_boolean(&mut self, vrs: &[u32], values: &[i32]) -> Status {
        let pairs = vrs.iter().copied().zip(values.iter().copied());
        self.set_values(
            self.std.set_boolean,
            VarType::Boolean,
            pairs,
            |m, vr, v| m.check_boolean(vr, v != 0),
            |m, vr, v| m.set_boolean(vr, v != 0),
        )
    }

    /// String variables are not supported by the trait: say which one was asked for.
    pub fn string_access(&self, call: Call, vrs: &[u32]) -> Status {
        match vrs.first() {
            None => Status::Ok,
            Some(vr) => match variables::lookup::<M>(VarType::String, *vr) {
                None => self.fail_msg(call, &format!("unknown value reference {vr}")),
                Some(v) => self.fail_msg(
                    call,
                    &format!("string variable '{}' is not supported", v.name),
                ),
            },
        }
    }

    pub fn do_step(&mut self, t: f64, h: f64) -> Status {
        let call = self.std.do_step;
        if !(h.is_finite() && h > 0.0) {
            return self.fail_msg(
                call,
                &format!(
                    "communicationStepSize = {}: must be finite and > 0",
                    Compact(h)
                ),
            );
        }
        let expected = self.layer.time;
        // Allow the round-off of an importer that accumulates its own time.
        let tolerance = 1e-9 * expected.abs().max(1.0) + 1e-12;
        if !t.is_finite() || (t - expected).abs() > tolerance {
            return self.fail_msg(
                call,
                &format!("currentCommunicationPoint = {t:?} does not continue the last step, which ended at {expected:?}"),
            );
        }
        if t + h <= t {
            // (t and h are finite here.)
            // Below the spacing of doubles at t (1e-3 at t = 1e17), t + h rounds back to t.
            return self.fail_msg(
                call,
                &format!(
                    "communicationStepSize = {} at currentCommunicationPoint = {}: t + h rounds to t \
                     (doubles there are {} apart), time cannot advance at that magnitude",
                    Compact(h),
                    Compact(t),
                    Compact(spacing_at(t))
                ),
            );
        }
        if let Some(stop) = self.layer.stop_time {
            // FMI 2.0 (fmi2SetupExperiment): computing past a defined stop time is an error.
            if t + h > stop + 1e-9 * stop.abs().max(1.0) {
                return self.fail_msg(
                    call,
                    &format!(
                        "step to {} goes past the stopTime {} set by fmi2SetupExperiment",
                        Compact(t + h),
                        Compact(stop)
                    ),
                );
            }
        }
        match self.model.do_step(t, h) {
            Ok(()) => {
                self.layer.time = t + h;
                match self.model.take_warning() {
                    None => Status::Ok,
                    Some(w) => {
                        self.logger.log(
                            Status::Warning,
                            Category::StatusWarning,
                            format_args!("{}: {w}", call.name),
                        );
                        Status::Warning
                    }
                }
            }
            Err(e) => {
                self.layer.phase = Phase::Error;
                self.fail(call, &e)
            }
        }
    }

    /// Put `snap` where `*slot` says: a new state for NULL, else over the state it points to.
    fn store(&mut self, call: Call, snap: Snapshot<M>, slot: &mut FmuStatePtr) -> Status {
        if slot.is_null() {
            *slot = self.states.hand_out(snap);
            return Status::Ok;
        }
        match self.states.get_mut(*slot) {
            Some(existing) => {
                *existing = snap;
                Status::Ok
            }
            None => self.fail_msg(
                call,
                "*FMUstate is not NULL and not an FMU state of this FMU instance",
            ),
        }
    }

    /// fmi2GetFMUstate: a new snapshot, or overwrite the one `*slot` points to.
    pub fn get_fmu_state(&mut self, slot: &mut FmuStatePtr) -> Status {
        let snap = Snapshot::new(self.layer, self.model.clone());
        self.store(self.std.get_fmu_state, snap, slot)
    }

    pub fn set_fmu_state(&mut self, state: FmuStatePtr) -> Status {
        let call = self.std.set_fmu_state;
        let Some(s) = self.states.get(state) else {
            return self.fail_msg(
                call,
                "FMUstate is NULL or not an FMU state of this FMU instance",
            );
        };
        // A snapshot taken from this instance met the invariants then; an in-memory one can
        // still have been written over by the importer, so check it again.
        if let Err(e) = s.layer.check() {
            return self.fail_msg(call, &format!("FMU state refused, nothing changed: {e}"));
        }
        if let Err(e) = s.model.validate_restored(s.layer.phase) {
            return self.fail_msg(call, &format!("FMU state refused, nothing changed: {e}"));
        }
        self.model = s.model.clone();
        self.layer = s.layer;
        Status::Ok
    }

    /// Freeing a NULL state is harmless; the importer's pointer is cleared.
    pub fn free_fmu_state(&mut self, slot: &mut FmuStatePtr) -> Status {
        if slot.is_null() {
            return Status::Ok;
        }
        if !self.states.free(*slot) {
            return self.fail_msg(
                self.std.free_fmu_state,
                "FMUstate is not an FMU state of this FMU instance (or was freed already)",
            );
        }
        *slot = std::ptr::null_mut();
        Status::Ok
    }

    fn encoded(&self, call: Call, state: FmuStatePtr) -> Result<Vec<u8>, Status> {
        let Some(s) = self.states.get(state) else {
            return Err(self.fail_msg(
                call,
                "FMUstate is NULL or not an FMU state of this FMU instance",
            ));
        };
        fmu_state::encode(self.std, &s.layer, &s.model).map_err(|e| self.fail_msg(call, &e))
    }

    pub fn serialized_size(&self, state: FmuStatePtr, size: &mut usize) -> Status {
        match self.encoded(self.std.serialized_fmu_state_size, state) {
            Ok(bytes) => {
                *size = bytes.len();
                Status::Ok
            }
            Err(s) => s,
        }
    }

    pub fn serialize(&self, state: FmuStatePtr, out: &mut [u8]) -> Status {
        let call = self.std.serialize_fmu_state;
        match self.encoded(call, state) {
            Ok(bytes) if bytes.len() == out.len() => {
                out.copy_from_slice(&bytes);
                Status::Ok
            }
            Ok(bytes) => self.fail_msg(
                call,
                &format!(
                    "buffer size {} differs from fmi2SerializedFMUstateSize = {}",
                    out.len(),
                    bytes.len()
                ),
            ),
            Err(s) => s,
        }
    }

    pub fn deserialize(&mut self, bytes: &[u8], slot: &mut FmuStatePtr) -> Status {
        let call = self.std.deserialize_fmu_state;
        let (layer, model) = match fmu_state::decode::<M>(self.std, bytes) {
            Ok(s) => s,
            Err(e) => return self.fail_msg(call, &e),
        };
        if let Err(e) = layer.check() {
            return self.fail_msg(call, &format!("serialized FMU state refused: {e}"));
        }
        if let Err(e) = model.validate_restored(layer.phase) {
            return self.fail_msg(call, &format!("serialized FMU state refused: {e}"));
        }
        self.store(call, Snapshot::new(layer, model), slot)
    }

    /// Calls this layer does not implement.
    pub fn unsupported(&self, call: Call, why: &str) -> Status {
        self.fail_msg(call, why)
    }

    /// Asynchronous status queries: fmi2DoStep never returns fmi2Pending.
    pub fn status_query(&self, call: Call) -> Status {
        self.logger.log(
            Status::Discard,
            Category::StatusDiscard,
            format_args!(
                "{}: not supported: fmi2DoStep is synchronous and never returns fmi2Pending",
                call.name
            ),
        );
        Status::Discard
    }
}

/// Distance from |t| to the next larger double: the smallest step that still moves t.
fn spacing_at(t: f64) -> f64 {
    let a = t.abs();
    f64::from_bits(a.to_bits() + 1) - a
}
