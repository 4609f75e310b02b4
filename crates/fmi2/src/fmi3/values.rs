//! Variable access through FMI 3.0 value references: a 3.0 variable is a scalar or an array of
//! 2.0 variables ([`Variable3`]), so every call is a walk over elements that ends in the
//! instance's 2.0 accessors, with the same checks, all or nothing, and no allocation.

use crate::instance::Instance;
use crate::model::{FmuModel, ModelError};
use crate::state_machine::{Call, Phase};
use crate::types::Status;
use crate::variables::{Variable3, VariableInfo, TIME_VR};
use crate::{Causality, VarType};

/// The FMI 3.0 name of a type.
pub fn type_name(ty: VarType) -> &'static str {
    match ty {
        VarType::Real => "Float64",
        VarType::Integer => "Int32",
        VarType::Boolean => "Boolean",
        VarType::String => "String",
    }
}

/// FMI 3.0's independent variable: the instance's time.
pub static TIME: Variable3 = Variable3 {
    name: "time",
    vr: TIME_VR,
    ty: VarType::Real,
    elements: &[],
    dimension: None,
    doc: "Simulation time",
    initial_unknown: false,
    initial_dependencies: Some(&[]),
};

/// The 3.0 variable `vr` of `M` (`time` included).
#[inline]
pub fn variable<M: FmuModel>(vr: u32) -> Option<&'static Variable3> {
    if vr == TIME_VR {
        return Some(&TIME);
    }
    let table = M::variables3().ok()?;
    M::variable3_index(vr).and_then(|i| table.get(i))
}

impl<M: FmuModel> Instance<M> {
    /// The 3.0 variable `vr`, which must be of type `ty`; or the failed call's status, logged.
    /// Small enough to inline into the getters and setters: every failure is worded out of line.
    #[inline(always)]
    fn typed3(&self, call: Call, ty: VarType, vr: u32) -> Result<&'static Variable3, Status> {
        match variable::<M>(vr) {
            Some(v) if v.ty == ty => Ok(v),
            other => Err(self.not_of_type(call, vr, other)),
        }
    }

    /// Why `vr` is no variable of type `ty` (unknown, or of another type), logged.
    #[cold]
    #[inline(never)]
    fn not_of_type(&self, call: Call, vr: u32, found: Option<&'static Variable3>) -> Status {
        let Some(v) = found else {
            return self.fail_msg(call, &format!("unknown value reference {vr}"));
        };
        self.fail_msg(
            call,
            &format!(
                "variable '{}' (value reference {vr}) is a {}, not a {}",
                v.name,
                type_name(v.ty),
                call.name
                    .trim_start_matches("fmi3Get")
                    .trim_start_matches("fmi3Set")
            ),
        )
    }

    #[cold]
    #[inline(never)]
    fn wrong_count(&self, call: Call, n_values: usize, nvr: usize, total: usize) -> Status {
        self.fail_msg(
            call,
            &format!(
                "nValues = {n_values}, but the {nvr} variable(s) asked for hold {total} value(s)"
            ),
        )
    }

    #[cold]
    #[inline(never)]
    fn model_refused(&self, call: Call, err: &ModelError) -> Status {
        self.fail(call, err)
    }

    /// Why element `e` of `v` cannot be set now (`info`: its 2.0 variable), logged.
    #[cold]
    #[inline(never)]
    fn not_settable(
        &self,
        call: Call,
        v: &Variable3,
        e: u32,
        info: Option<&VariableInfo>,
    ) -> Status {
        if v.vr == TIME_VR {
            return self.fail_msg(
                call,
                "variable 'time' (independent) cannot be set: it advances with fmi3DoStep",
            );
        }
        let Some(info) = info else {
            return self.fail_msg(call, &format!("unknown value reference {e}"));
        };
        self.fail_msg(
            call,
            &format!(
                "variable '{}' ({} {}) cannot be set in state {}",
                v.name,
                info.variability.as_str(),
                info.causality.as_str(),
                self.std.phase_name(self.layer.phase)
            ),
        )
    }

    /// fmi3Get* of a type the model declares: one pass over the variables, element by element
    /// through the model's 2.0 getter. No allocation unless something fails.
    pub(crate) fn get3<T: Copy>(
        &self,
        call: Call,
        ty: VarType,
        vrs: &[u32],
        out: &mut [T],
        time: impl Fn(f64) -> T,
        get: impl Fn(&M, u32) -> Result<T, ModelError>,
    ) -> Status {
        if M::FMI3_IS_FMI2 {
            return self.get3_scalars(call, ty, vrs, out, time, get);
        }
        let mut at = 0;
        for &vr in vrs {
            let v = match self.typed3(call, ty, vr) {
                Ok(v) => v,
                Err(s) => return s,
            };
            if vr == TIME_VR {
                if let Some(slot) = out.get_mut(at) {
                    *slot = time(self.layer.time);
                }
                at += 1;
                continue;
            }
            for &e in v.elements {
                if let Some(slot) = out.get_mut(at) {
                    match get(&self.model, e) {
                        Ok(x) => *slot = x,
                        Err(err) => return self.model_refused(call, &err),
                    }
                }
                at += 1;
            }
        }
        if at != out.len() {
            return self.wrong_count(call, out.len(), vrs.len(), at);
        }
        Status::Ok
    }

    /// fmi3Set* of a type the model declares, all or nothing: every element is checked (state,
    /// causality and variability, then the model's own check) before any is set. No
    /// allocation unless something fails.
    pub(crate) fn set3<T: Copy>(
        &mut self,
        call: Call,
        ty: VarType,
        vrs: &[u32],
        values: &[T],
        check: impl Fn(&M, u32, T) -> Result<(), ModelError>,
        set: impl Fn(&mut M, u32, T) -> Result<(), ModelError>,
    ) -> Status {
        if M::FMI3_IS_FMI2 {
            return self.set3_scalars(call, ty, vrs, values, check, set);
        }
        let phase = self.layer.phase;
        let mut at = 0;
        // When every variable is a scalar, value k goes to vrs[k]: the second pass needs no
        // lookup.
        let mut scalars = true;
        for &vr in vrs {
            let v = match self.typed3(call, ty, vr) {
                Ok(v) => v,
                Err(s) => return s,
            };
            if vr == TIME_VR {
                return self.not_settable(call, v, vr, None);
            }
            scalars &= v.dimension.is_none();
            for &e in v.elements {
                let info = crate::variables::lookup::<M>(ty, e);
                match info {
                    Some(info) if crate::variables::settable(info, phase) => {}
                    _ => return self.not_settable(call, v, e, info),
                }
                if let Some(&x) = values.get(at) {
                    if let Err(err) = check(&self.model, e, x) {
                        return self.model_refused(call, &err);
                    }
                }
                at += 1;
            }
        }
        if at != values.len() {
            return self.wrong_count(call, values.len(), vrs.len(), at);
        }
        if scalars {
            for (&vr, &x) in vrs.iter().zip(values) {
                if let Err(err) = set(&mut self.model, vr, x) {
                    return self.model_refused(call, &err);
                }
            }
            return Status::Ok;
        }
        let mut values = values.iter();
        for &vr in vrs {
            for &e in variable::<M>(vr).map_or(&[][..], |v| v.elements) {
                if let Some(&x) = values.next() {
                    if let Err(err) = set(&mut self.model, e, x) {
                        return self.model_refused(call, &err);
                    }
                }
            }
        }
        Status::Ok
    }

    /// [`Self::get3`] of a model whose 3.0 variables are its 2.0 ones (`FMI3_IS_FMI2`): one
    /// lookup in the 2.0 table per value reference, as FMI 2.0 does; `time` besides.
    #[inline(always)]
    fn get3_scalars<T: Copy>(
        &self,
        call: Call,
        ty: VarType,
        vrs: &[u32],
        out: &mut [T],
        time: impl Fn(f64) -> T,
        get: impl Fn(&M, u32) -> Result<T, ModelError>,
    ) -> Status {
        if vrs.len() != out.len() {
            return self.count_or_variable(call, ty, vrs, out.len());
        }
        for (&vr, slot) in vrs.iter().zip(out) {
            if crate::variables::lookup::<M>(ty, vr).is_some() {
                match get(&self.model, vr) {
                    Ok(x) => *slot = x,
                    Err(err) => return self.model_refused(call, &err),
                }
            } else if vr == TIME_VR && TIME.ty == ty {
                *slot = time(self.layer.time);
            } else {
                return self.not_of_type(call, vr, variable::<M>(vr));
            }
        }
        Status::Ok
    }

    /// [`Self::set3`] of a model whose 3.0 variables are its 2.0 ones (`FMI3_IS_FMI2`): one
    /// lookup in the 2.0 table per value reference, all or nothing, as FMI 2.0 does.
    #[inline(always)]
    fn set3_scalars<T: Copy>(
        &mut self,
        call: Call,
        ty: VarType,
        vrs: &[u32],
        values: &[T],
        check: impl Fn(&M, u32, T) -> Result<(), ModelError>,
        set: impl Fn(&mut M, u32, T) -> Result<(), ModelError>,
    ) -> Status {
        if vrs.len() != values.len() {
            return self.count_or_variable(call, ty, vrs, values.len());
        }
        let phase = self.layer.phase;
        for (&vr, &x) in vrs.iter().zip(values) {
            match crate::variables::lookup::<M>(ty, vr) {
                Some(info) if crate::variables::settable(info, phase) => {}
                info => return self.not_settable_scalar(call, ty, vr, info),
            }
            if let Err(err) = check(&self.model, vr, x) {
                return self.model_refused(call, &err);
            }
        }
        for (&vr, &x) in vrs.iter().zip(values) {
            if let Err(err) = set(&mut self.model, vr, x) {
                return self.model_refused(call, &err);
            }
        }
        Status::Ok
    }

    /// A get or set of `n_values` values on scalars `vrs` (as many values as variables): the
    /// first variable that is not of type `ty`, else the wrong count, logged.
    #[cold]
    #[inline(never)]
    fn count_or_variable(&self, call: Call, ty: VarType, vrs: &[u32], n_values: usize) -> Status {
        for &vr in vrs {
            if let Err(s) = self.typed3(call, ty, vr) {
                return s;
            }
        }
        self.wrong_count(call, n_values, vrs.len(), vrs.len())
    }

    /// Why the scalar `vr` (`info`: its 2.0 variable of type `ty`, if any) cannot be set now.
    #[cold]
    #[inline(never)]
    fn not_settable_scalar(
        &self,
        call: Call,
        ty: VarType,
        vr: u32,
        info: Option<&VariableInfo>,
    ) -> Status {
        match self.typed3(call, ty, vr) {
            Ok(v) => self.not_settable(call, v, vr, info),
            Err(s) => s,
        }
    }

    /// fmi3Get*/fmi3Set* of a type the model declares no variable of: any value reference is
    /// an error that names the variable's real type.
    pub(crate) fn absent_type3(&self, call: Call, vrs: &[u32]) -> Status {
        let Some(&vr) = vrs.first() else {
            return Status::Ok;
        };
        match variable::<M>(vr) {
            None => self.fail_msg(call, &format!("unknown value reference {vr}")),
            Some(v) => self.fail_msg(
                call,
                &format!(
                    "variable '{}' (value reference {vr}) is a {}: {} has no variable of this type",
                    v.name,
                    type_name(v.ty),
                    M::MODEL_IDENTIFIER
                ),
            ),
        }
    }

    /// The independents of the unknown `vr` in the current state: in Instantiated and
    /// Initialization Mode its InitialUnknown dependencies, afterwards those of an output,
    /// which are none (every output is computed from the state at the end of a step).
    pub(crate) fn dependencies3(&self, call: Call, vr: u32) -> Result<Dependencies, Status> {
        let Some(v) = variable::<M>(vr) else {
            return Err(self.fail_msg(call, &format!("unknown value reference {vr}")));
        };
        let causality = match v.elements.first() {
            Some(&e) => crate::variables::lookup::<M>(v.ty, e).map(|i| i.causality),
            None => Some(Causality::Independent),
        };
        let initializing = matches!(
            self.layer.phase,
            Phase::Instantiated | Phase::InitializationMode
        );
        match causality {
            Some(Causality::Output) if !initializing => Ok(Dependencies::Listed(&[])),
            Some(Causality::Output | Causality::CalculatedParameter)
                if initializing && v.initial_unknown =>
            {
                Ok(match v.initial_dependencies {
                    Some(deps) => Dependencies::Listed(deps),
                    None => Dependencies::AllKnowns,
                })
            }
            _ => Err(self.fail_msg(
                call,
                &format!(
                    "variable '{}' is not an unknown in state {}: only outputs (and, before \
                     initialisation ends, the initial unknowns) have dependencies",
                    v.name,
                    self.std.phase_name(self.layer.phase)
                ),
            )),
        }
    }
}

/// What an unknown depends on.
pub(crate) enum Dependencies {
    /// These 3.0 value references.
    Listed(&'static [u32]),
    /// Every input and parameter (the declaration names none).
    AllKnowns,
}

impl Dependencies {
    /// The value references, walked without allocating.
    pub(crate) fn iter<M: FmuModel>(&self) -> impl Iterator<Item = u32> + '_ {
        let (listed, all): (&[u32], bool) = match self {
            Dependencies::Listed(d) => (d, false),
            Dependencies::AllKnowns => (&[], true),
        };
        let knowns = M::variables3()
            .unwrap_or(&[])
            .iter()
            .filter(move |v| all && is_known::<M>(v))
            .map(|v| v.vr);
        listed.iter().copied().chain(knowns)
    }
}

fn is_known<M: FmuModel>(v: &Variable3) -> bool {
    v.elements
        .first()
        .and_then(|&e| crate::variables::lookup::<M>(v.ty, e))
        .is_some_and(|i| matches!(i.causality, Causality::Input | Causality::Parameter))
}
