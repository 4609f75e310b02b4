//! The static variable table a model declares (with [`crate::declare!`]), the FMI 2.0
//! attribute enums (one definition, also used by `fmi2-description` to read and write model
//! descriptions), and the lookups and setting rules the layer applies.

use crate::state_machine::Phase;

/// Value type of a variable; the order is the sort order of a model's variable table.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum VarType {
    Real,
    Integer,
    Boolean,
    String,
}

impl VarType {
    /// The element name in a model description (`Real`, ...).
    pub const fn as_str(self) -> &'static str {
        match self {
            VarType::Real => "Real",
            VarType::Integer => "Integer",
            VarType::Boolean => "Boolean",
            VarType::String => "String",
        }
    }
}

/// FMI 2.0 causality; `Deserialize` reads the model description's attribute value.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, serde::Deserialize)]
#[serde(rename_all = "camelCase")]
pub enum Causality {
    Parameter,
    CalculatedParameter,
    Input,
    Output,
    /// The default when a description leaves the attribute out.
    #[default]
    Local,
    Independent,
}

impl Causality {
    /// The attribute value in a model description (`calculatedParameter`, ...).
    pub const fn as_str(self) -> &'static str {
        match self {
            Causality::Parameter => "parameter",
            Causality::CalculatedParameter => "calculatedParameter",
            Causality::Input => "input",
            Causality::Output => "output",
            Causality::Local => "local",
            Causality::Independent => "independent",
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, serde::Deserialize)]
#[serde(rename_all = "camelCase")]
pub enum Variability {
    Constant,
    Fixed,
    Tunable,
    Discrete,
    /// The default when a description leaves the attribute out.
    #[default]
    Continuous,
}

impl Variability {
    pub const fn as_str(self) -> &'static str {
        match self {
            Variability::Constant => "constant",
            Variability::Fixed => "fixed",
            Variability::Tunable => "tunable",
            Variability::Discrete => "discrete",
            Variability::Continuous => "continuous",
        }
    }
}

/// FMI 2.0 `initial`: how the start value of a variable is obtained.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Deserialize)]
#[serde(rename_all = "camelCase")]
pub enum Initial {
    Exact,
    Approx,
    Calculated,
}

impl Initial {
    pub const fn as_str(self) -> &'static str {
        match self {
            Initial::Exact => "exact",
            Initial::Approx => "approx",
            Initial::Calculated => "calculated",
        }
    }
}

/// What the layer needs to know of a variable to check a call (its declaration, see
/// [`crate::declare!`], holds the rest).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VariableInfo {
    pub name: &'static str,
    pub vr: u32,
    pub ty: VarType,
    pub causality: Causality,
    pub variability: Variability,
}

/// An FMI 3.0 variable: a scalar, or an array whose elements are FMI 2.0 variables of the same
/// declaration. Its value reference is its first element's; the declarations keep value
/// references unique across types, as FMI 3.0 asks, so the 2.0 and 3.0 descriptions share them.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Variable3 {
    /// The name without an index (`k_v`).
    pub name: &'static str,
    pub vr: u32,
    pub ty: VarType,
    /// The value references of the elements, in array order (`[vr]` for a scalar).
    pub elements: &'static [u32],
    /// `Some(n)` for an array of `n` elements (FMI 3.0 `Dimension start="n"`).
    pub dimension: Option<u32>,
    /// The description: the declaration's doc comment, `{n}` read as the range of elements.
    pub doc: &'static str,
    /// An InitialUnknown: an output computed (not exact) in Initialization Mode, or a
    /// calculated parameter.
    pub initial_unknown: bool,
    /// What it depends on in Initialization Mode (3.0 value references, sorted); `None` when
    /// undeclared: every input and parameter.
    pub initial_dependencies: Option<&'static [u32]>,
}

/// The value reference FMI 3.0's one independent variable, `time`, has in every model (the
/// declarations start at 1, so no declared variable takes it).
pub const TIME_VR: u32 = 0;

/// Binary search in a table of 3.0 variables sorted by value reference.
pub fn position3(table: &[Variable3], vr: u32) -> Option<usize> {
    table.binary_search_by(|v| v.vr.cmp(&vr)).ok()
}

/// Binary search; the table must be sorted by (type, vr) (checked at instantiation).
pub fn position(table: &[VariableInfo], ty: VarType, vr: u32) -> Option<usize> {
    table.binary_search_by(|v| (v.ty, v.vr).cmp(&(ty, vr))).ok()
}

/// The variable (type, vr) of model `M`, through its (possibly generated) index.
pub fn lookup<M: crate::FmuModel>(ty: VarType, vr: u32) -> Option<&'static VariableInfo> {
    M::variable_index(ty, vr).and_then(|i| M::variables().get(i))
}

/// `Err` names the first out-of-order pair.
pub fn check_sorted(table: &[VariableInfo]) -> Result<(), String> {
    match table.windows(2).find(|w| (w[0].ty, w[0].vr) >= (w[1].ty, w[1].vr)) {
        None => Ok(()),
        Some(w) => Err(format!(
            "variable table not sorted by (type, value reference) without duplicates at '{}' / '{}'",
            w[0].name, w[1].name
        )),
    }
}

/// May `v` be set in `phase`? (FMI 2.0 co-simulation state machine, restricted to
/// what this layer exposes: inputs and parameters.)
pub fn settable(v: &VariableInfo, phase: Phase) -> bool {
    let before_init = matches!(phase, Phase::Instantiated | Phase::InitializationMode);
    match (v.causality, v.variability) {
        (_, Variability::Constant) => false,
        (Causality::Input, _) => before_init || phase == Phase::StepComplete,
        (Causality::Parameter, Variability::Tunable) => before_init || phase == Phase::StepComplete,
        (Causality::Parameter, _) => before_init,
        _ => false,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn var(causality: Causality, variability: Variability) -> VariableInfo {
        VariableInfo {
            name: "x",
            vr: 0,
            ty: VarType::Real,
            causality,
            variability,
        }
    }

    #[test]
    fn setting_rules() {
        use Phase::*;
        let fixed = var(Causality::Parameter, Variability::Fixed);
        let tunable = var(Causality::Parameter, Variability::Tunable);
        let input = var(Causality::Input, Variability::Continuous);
        let output = var(Causality::Output, Variability::Continuous);
        for p in [Instantiated, InitializationMode] {
            assert!(settable(&fixed, p) && settable(&tunable, p) && settable(&input, p));
        }
        assert!(!settable(&fixed, StepComplete));
        assert!(settable(&tunable, StepComplete) && settable(&input, StepComplete));
        for p in [Instantiated, InitializationMode, StepComplete, Terminated] {
            assert!(!settable(&output, p));
        }
        assert!(!settable(&input, Terminated) && !settable(&input, Error));
    }

    #[test]
    fn lookup_and_sorting() {
        static T: &[VariableInfo] = &[
            VariableInfo {
                name: "a",
                vr: 1,
                ty: VarType::Real,
                causality: Causality::Input,
                variability: Variability::Continuous,
            },
            VariableInfo {
                name: "b",
                vr: 5,
                ty: VarType::Real,
                causality: Causality::Output,
                variability: Variability::Continuous,
            },
            VariableInfo {
                name: "c",
                vr: 1,
                ty: VarType::Integer,
                causality: Causality::Output,
                variability: Variability::Discrete,
            },
        ];
        assert!(check_sorted(T).is_ok());
        assert_eq!(T[position(T, VarType::Real, 5).unwrap()].name, "b");
        assert_eq!(T[position(T, VarType::Integer, 1).unwrap()].name, "c");
        assert!(position(T, VarType::Integer, 5).is_none());
        assert!(position(T, VarType::Boolean, 1).is_none());
        let mut bad = T.to_vec();
        bad.swap(0, 1);
        assert!(check_sorted(&bad).unwrap_err().contains("'b' / 'a'"));
    }
}
