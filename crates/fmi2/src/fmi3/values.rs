//! Variable access through FMI 3.0 value references: a 3.0 variable is a scalar or an array of
//! 2.0 variables ([`Variable3`]), so every call is a walk over elements that ends in the
//! instance's 2.0 accessors, with the same checks, all or nothing, and no allocation.

use crate::instance::Instance;
use crate::model::{FmuModel, ModelError};
use crate::state_machine::{Call, Phase};
use crate::types::Status;
use crate::variables::{position3, Variable3, TIME_VR};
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
pub fn variable<M: FmuModel>(vr: u32) -> Option<&'static Variable3> {
    if vr == TIME_VR {
        return Some(&TIME);
    }
    let table = M::variables3().unwrap_or(&[]);
    position3(table, vr).map(|i| &table[i])
}

impl<M: FmuModel> Instance<M> {
    /// The variables of `vrs`, each of type `ty`, and their number of values in total; or the
    /// failed call's status, logged.
    fn resolve3(
        &self,
        call: Call,
        ty: VarType,
        vrs: &[u32],
        n_values: usize,
    ) -> Result<(), Status> {
        let mut total = 0usize;
        for &vr in vrs {
            let Some(v) = variable::<M>(vr) else {
                return Err(self.fail_msg(call, &format!("unknown value reference {vr}")));
            };
            if v.ty != ty {
                return Err(self.fail_msg(
                    call,
                    &format!(
                        "variable '{}' (value reference {vr}) is a {}, not a {}",
                        v.name,
                        type_name(v.ty),
                        call.name
                            .trim_start_matches("fmi3Get")
                            .trim_start_matches("fmi3Set")
                    ),
                ));
            }
            total += if v.vr == TIME_VR { 1 } else { v.elements.len() };
        }
        if total != n_values {
            return Err(self.fail_msg(
                call,
                &format!(
                    "nValues = {n_values}, but the {} variable(s) asked for hold {total} value(s)",
                    vrs.len()
                ),
            ));
        }
        Ok(())
    }

    /// The element value references of `vrs`, in order (`time` excluded: callers check it).
    fn elements3(vrs: &[u32]) -> impl Iterator<Item = u32> + Clone + '_ {
        vrs.iter()
            .flat_map(|&vr| variable::<M>(vr).map_or(&[][..], |v| v.elements))
            .copied()
    }

    /// fmi3Get* of a type the model declares.
    pub(crate) fn get3<T: Copy>(
        &self,
        call: Call,
        ty: VarType,
        vrs: &[u32],
        out: &mut [T],
        time: impl Fn(f64) -> T,
        get: impl Fn(&M, u32) -> Result<T, ModelError>,
    ) -> Status {
        if let Err(s) = self.resolve3(call, ty, vrs, out.len()) {
            return s;
        }
        if vrs.contains(&TIME_VR) {
            // Rare (a master reading time): walk variable by variable.
            let mut at = 0;
            for &vr in vrs {
                if vr == TIME_VR {
                    out[at] = time(self.layer.time);
                    at += 1;
                    continue;
                }
                let els = variable::<M>(vr).map_or(&[][..], |v| v.elements);
                let pairs = els.iter().copied().zip(out[at..at + els.len()].iter_mut());
                let s = self.get_values(call, ty, pairs, &get);
                if s != Status::Ok {
                    return s;
                }
                at += els.len();
            }
            return Status::Ok;
        }
        self.get_values(call, ty, Self::elements3(vrs).zip(out.iter_mut()), get)
    }

    /// fmi3Set* of a type the model declares: all or nothing.
    pub(crate) fn set3<T: Copy>(
        &mut self,
        call: Call,
        ty: VarType,
        vrs: &[u32],
        values: &[T],
        check: impl Fn(&M, u32, T) -> Result<(), ModelError>,
        set: impl Fn(&mut M, u32, T) -> Result<(), ModelError>,
    ) -> Status {
        if let Err(s) = self.resolve3(call, ty, vrs, values.len()) {
            return s;
        }
        if vrs.contains(&TIME_VR) {
            return self.fail_msg(
                call,
                "variable 'time' (independent) cannot be set: it advances with fmi3DoStep",
            );
        }
        let pairs = Self::elements3(vrs).zip(values.iter().copied());
        self.set_values(call, ty, pairs, check, set)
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
