//! What [`crate::declare!`] generates its items from, at run time: a binding crate lists its
//! variables once (name, value reference, type, causality, variability, unit, range,
//! description, and the accessor into the binding struct) and gets from it:
//!
//! - the `VR_*` constants, `MODEL_IDENTIFIER`, the sorted `VARIABLES` table and its
//!   `variable_index` (what the layer looks value references up in);
//! - `declared_get_*` / `declared_set_*` / `declared_check_*` methods on the binding struct
//!   (the range check names the variable and its range);
//! - [`Declared`], the data `fmi2-description` writes `modelDescription.xml` from, the map from
//!   a core configuration field to the FMU variable ([`variable_for_field`]) and the parameter
//!   values of an instance ([`parameter_values`]).
//!
//! Start values are not declared: they are what a freshly instantiated model holds.

use std::fmt;

use crate::model::{FmuModel, ModelError};
use crate::number::Compact;
use crate::variables::{Causality, Initial, VarType, VariableInfo};

/// The declared min/max of a variable.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Bounds {
    None,
    Real { min: f64, max: f64 },
    Integer { min: i32, max: i32 },
}

/// Everything declared about one variable.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Declaration {
    pub info: VariableInfo,
    /// The `initial` attribute (by causality: parameters exact, outputs calculated, inputs none;
    /// `initial(...)` in the declaration overrides it).
    pub initial: Option<Initial>,
    /// The doc comment of the declaration, as written (see [`Declaration::description`]).
    pub doc: &'static str,
    pub unit: Option<&'static str>,
    pub bounds: Bounds,
    /// The accessor as written (`s.config.vehicle.jx`), for [`variable_for_field`].
    pub accessor: Option<&'static str>,
    /// The core configuration field, where it is not the accessor (`field("...")`).
    pub field: Option<&'static str>,
    /// InitialUnknowns dependencies (value references); `None` = not declared (FMI 2.0: depends
    /// on every known).
    pub initial_dependencies: Option<&'static [u32]>,
}

impl Declaration {
    /// The description: the doc comment's lines joined, trimmed.
    pub fn description(&self) -> String {
        self.doc.split_whitespace().collect::<Vec<_>>().join(" ")
    }

    /// Inputs and parameters: what an importer sets.
    pub fn is_known(&self) -> bool {
        matches!(self.info.causality, Causality::Input | Causality::Parameter)
    }

    /// The core configuration field path this variable sets (`vehicle.jx`), if it sets one.
    pub fn core_field(&self, core_config: &str) -> Option<String> {
        if let Some(f) = self.field {
            return Some(f.to_string());
        }
        let accessor = without_spaces(self.accessor?);
        let prefix = format!("{}.", without_spaces(core_config));
        accessor.strip_prefix(&prefix).map(str::to_string)
    }
}

fn without_spaces(s: &str) -> String {
    s.chars().filter(|c| !c.is_whitespace()).collect()
}

/// What a model description says about the model itself.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ModelInfo {
    /// modelName and modelIdentifier.
    pub identifier: &'static str,
    /// The doc comment of the model, as written.
    pub doc: &'static str,
    /// DefaultExperiment: start time, stop time, step size.
    pub default_experiment: [f64; 3],
    /// The path of the core configuration in the accessors (`s.config`).
    pub core_config: &'static str,
}

impl ModelInfo {
    pub fn description(&self) -> String {
        self.doc.split_whitespace().collect::<Vec<_>>().join(" ")
    }
}

/// A model whose variables are declared with [`crate::declare!`] (implemented by the macro).
pub trait Declared: FmuModel {
    const MODEL: ModelInfo;
    /// In declaration order, which is the order of the model description (its indices).
    fn declarations() -> &'static [Declaration];
}

/// The check of a Real input or parameter at fmi2SetReal; the message names the variable and
/// the range.
pub fn check_real(name: &str, v: f64, bounds: Bounds) -> Result<(), ModelError> {
    match bounds {
        Bounds::Real { min, max } if !(v >= min && v <= max) => Err(ModelError::new(format!(
            "{name} = {v:?}: must be in [{min:?}, {max:?}]"
        ))),
        Bounds::None if !v.is_finite() => Err(ModelError::new(format!(
            "{name} = {}: must be a finite number",
            Compact(v)
        ))),
        _ => Ok(()),
    }
}

/// The check of an Integer parameter at fmi2SetInteger.
pub fn check_integer(name: &str, v: i32, bounds: Bounds) -> Result<(), ModelError> {
    match bounds {
        Bounds::Integer { min, max } if !(min..=max).contains(&v) => Err(ModelError::new(format!(
            "{name} = {v}: must be in {min}..={max}"
        ))),
        _ => Ok(()),
    }
}

/// The FMU variable(s) a core configuration field (as a `ConfigError` names it) is set by:
/// the variables whose core field is `field` or lies under it (`subsets[6]` covers
/// `subsets[6][0]` and `subsets[6][1]`). Many are summarised without their indices
/// (`k_int/k_err/k_rate/k_v`); a field no variable sets is returned as it is.
pub fn variable_for_field<M: Declared>(field: &str) -> String {
    let field = without_spaces(field);
    let under = |path: &str| {
        path.strip_prefix(field.as_str())
            .is_some_and(|rest| rest.is_empty() || rest.starts_with(['[', '.']))
    };
    let names: Vec<&str> = M::declarations()
        .iter()
        .filter(|d| d.is_known())
        .filter(|d| {
            d.core_field(M::MODEL.core_config)
                .is_some_and(|p| under(&p))
        })
        .map(|d| d.info.name)
        .collect();
    match names.len() {
        0 => field,
        1 | 2 => names.join("/"),
        _ => {
            let mut bases: Vec<&str> = Vec::new();
            for n in names {
                let base = n.split('[').next().unwrap_or(n);
                if !bases.contains(&base) {
                    bases.push(base);
                }
            }
            bases.join("/")
        }
    }
}

/// A variable's value, for tools that set variables by name (`Display` is what they parse).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Value {
    Real(f64),
    Integer(i32),
    Boolean(bool),
}

impl fmt::Display for Value {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Value::Real(x) => write!(f, "{x}"),
            Value::Integer(i) => write!(f, "{i}"),
            Value::Boolean(b) => write!(f, "{b}"),
        }
    }
}

/// The value of a declared variable of `model`, through its getters.
pub fn value_of<M: Declared>(model: &M, d: &Declaration) -> Result<Value, ModelError> {
    let vr = d.info.vr;
    match d.info.ty {
        VarType::Real => model.get_real(vr).map(Value::Real),
        VarType::Integer => model.get_integer(vr).map(Value::Integer),
        VarType::Boolean => model.get_boolean(vr).map(Value::Boolean),
        VarType::String => Err(ModelError::new(format!(
            "string variable '{}' is not supported",
            d.info.name
        ))),
    }
}

/// Every parameter of `model` with its value, in declaration order: what a tool sets to give
/// an instance of the FMU the same parameters.
pub fn parameter_values<M: Declared>(model: &M) -> Vec<(&'static str, Value)> {
    M::declarations()
        .iter()
        .filter(|d| d.info.causality == Causality::Parameter)
        .filter_map(|d| value_of(model, d).ok().map(|v| (d.info.name, v)))
        .collect()
}

/// The default `initial` of a declared variable by causality.
pub const fn default_initial(c: Causality) -> Option<Initial> {
    match c {
        Causality::Parameter => Some(Initial::Exact),
        Causality::Output | Causality::CalculatedParameter | Causality::Local => {
            Some(Initial::Calculated)
        }
        Causality::Input | Causality::Independent => None,
    }
}

const fn before(a: &VariableInfo, b: &VariableInfo) -> bool {
    let (ta, tb) = (a.ty as u8, b.ty as u8);
    ta < tb || (ta == tb && a.vr < b.vr)
}

/// The table sorted by (type, value reference), at compile time; a duplicate (type, value
/// reference) stops the build.
pub const fn sorted<const N: usize>(mut table: [VariableInfo; N]) -> [VariableInfo; N] {
    let mut i = 1;
    while i < N {
        let mut j = i;
        while j > 0 && before(&table[j], &table[j - 1]) {
            let t = table[j];
            table[j] = table[j - 1];
            table[j - 1] = t;
            j -= 1;
        }
        i += 1;
    }
    let mut k = 1;
    while k < N {
        if !before(&table[k - 1], &table[k]) {
            panic!("two variables declare the same type and value reference");
        }
        k += 1;
    }
    table
}

/// Position of (type, vr) in a sorted table, at compile time.
pub const fn index_of<const N: usize>(table: &[VariableInfo; N], ty: VarType, vr: u32) -> usize {
    let mut i = 0;
    while i < N {
        if table[i].ty as u8 == ty as u8 && table[i].vr == vr {
            return i;
        }
        i += 1;
    }
    panic!("variable not in the table");
}

/// The `guid` attribute of a model description (`include_bytes!` of it), at compile time: the
/// FMU's GUID is the one the committed description carries (a test checks that the
/// description is what the declarations generate, GUID included).
pub const fn guid_in(xml: &[u8]) -> [u8; 38] {
    const KEY: &[u8] = b" guid=\"";
    let mut at = 0;
    while at + KEY.len() + 39 <= xml.len() {
        let mut k = 0;
        while k < KEY.len() && xml[at + k] == KEY[k] {
            k += 1;
        }
        if k == KEY.len() {
            let mut out = [0u8; 38];
            let mut i = 0;
            while i < 38 {
                let c = xml[at + k + i];
                if !(c.is_ascii_hexdigit() || c == b'-' || c == b'{' || c == b'}') {
                    panic!("the model description's guid is not a braced UUID");
                }
                out[i] = c;
                i += 1;
            }
            if xml[at + k + 38] != b'"' {
                panic!("the model description's guid is not a braced UUID");
            }
            return out;
        }
        at += 1;
    }
    panic!("the model description has no guid attribute");
}

/// `description_guid!(include_bytes!("…/modelDescription/X.xml"))`: the GUID as a `&'static str`.
#[macro_export]
macro_rules! description_guid {
    ($bytes:expr) => {{
        const BYTES: [u8; 38] = $crate::declare::guid_in($bytes);
        // SAFETY: `guid_in` returns ASCII only (hex digits, '-', braces).
        const GUID: &str = unsafe { ::core::str::from_utf8_unchecked(&BYTES) };
        GUID
    }};
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Variability;

    fn info(name: &'static str, ty: VarType, vr: u32) -> VariableInfo {
        VariableInfo {
            name,
            vr,
            ty,
            causality: Causality::Parameter,
            variability: Variability::Fixed,
        }
    }

    #[test]
    fn tables_sort_by_type_then_value_reference() {
        let t = sorted([
            info("b", VarType::Integer, 1),
            info("c", VarType::Real, 7),
            info("a", VarType::Real, 2),
        ]);
        let names: Vec<_> = t.iter().map(|v| v.name).collect();
        assert_eq!(names, ["a", "c", "b"]);
        assert_eq!(index_of(&t, VarType::Integer, 1), 2);
    }

    #[test]
    fn the_guid_is_read_from_the_root_element() {
        let xml = br#"<fmiModelDescription fmiVersion="2.0"
            guid="{bf1a968c-2e92-5da5-b75c-704d30a9825e}" x="1">"#;
        assert_eq!(&guid_in(xml), b"{bf1a968c-2e92-5da5-b75c-704d30a9825e}");
    }

    #[test]
    fn range_messages_name_the_variable_and_the_range() {
        let b = Bounds::Real {
            min: 0.001,
            max: 1e6,
        };
        assert!(check_real("d", 0.001, b).is_ok());
        let e = check_real("d", 0.0, b).unwrap_err();
        assert_eq!(e.0, "d = 0.0: must be in [0.001, 1000000.0]");
        assert!(check_real("d", f64::NAN, b).is_err());
        let e = check_real("free", f64::INFINITY, Bounds::None).unwrap_err();
        assert!(e.0.starts_with("free = "), "{e}");
        let e = check_integer("level", 4, Bounds::Integer { min: 0, max: 3 }).unwrap_err();
        assert_eq!(e.0, "level = 4: must be in 0..=3");
        assert!(check_integer("seed", -7, Bounds::None).is_ok());
    }
}
