//! Serde mirror of the subset of `fmi2ModelDescription.xsd` this project uses.
//!
//! Attributes carry quick-xml's `@` prefix; absent optional attributes are `None`
//! so that validation can tell "absent" from "empty" (this matters for
//! `dependencies`, which an importer uses to order its calls).

use serde::Deserialize;

#[derive(Debug, Clone, Deserialize, PartialEq)]
#[serde(rename = "fmiModelDescription")]
pub struct ModelDescription {
    #[serde(rename = "@fmiVersion")]
    pub fmi_version: String,
    #[serde(rename = "@modelName")]
    pub model_name: String,
    #[serde(rename = "@guid")]
    pub guid: String,
    #[serde(rename = "@description", default)]
    pub description: Option<String>,
    #[serde(rename = "@generationTool", default)]
    pub generation_tool: Option<String>,
    #[serde(rename = "@variableNamingConvention", default)]
    pub variable_naming_convention: Option<String>,
    #[serde(rename = "@numberOfEventIndicators", default)]
    pub number_of_event_indicators: Option<u32>,
    #[serde(rename = "ModelExchange", default)]
    pub model_exchange: Option<ModelExchange>,
    #[serde(rename = "CoSimulation", default)]
    pub co_simulation: Option<CoSimulation>,
    #[serde(rename = "UnitDefinitions", default)]
    pub unit_definitions: Option<UnitDefinitions>,
    #[serde(rename = "TypeDefinitions", default)]
    pub type_definitions: Option<TypeDefinitions>,
    #[serde(rename = "LogCategories", default)]
    pub log_categories: Option<LogCategories>,
    #[serde(rename = "DefaultExperiment", default)]
    pub default_experiment: Option<DefaultExperiment>,
    #[serde(rename = "ModelVariables")]
    pub model_variables: ModelVariables,
    #[serde(rename = "ModelStructure")]
    pub model_structure: ModelStructure,
}

/// Only its presence matters: this layer refuses Model Exchange.
#[derive(Debug, Clone, Deserialize, PartialEq)]
pub struct ModelExchange {
    #[serde(rename = "@modelIdentifier")]
    pub model_identifier: String,
}

#[derive(Debug, Clone, Deserialize, PartialEq, Default)]
pub struct CoSimulation {
    #[serde(rename = "@modelIdentifier")]
    pub model_identifier: String,
    #[serde(rename = "@needsExecutionTool", default)]
    pub needs_execution_tool: bool,
    #[serde(rename = "@canHandleVariableCommunicationStepSize", default)]
    pub can_handle_variable_communication_step_size: bool,
    #[serde(rename = "@canInterpolateInputs", default)]
    pub can_interpolate_inputs: bool,
    #[serde(rename = "@maxOutputDerivativeOrder", default)]
    pub max_output_derivative_order: u32,
    #[serde(rename = "@canRunAsynchronuously", default)]
    pub can_run_asynchronuously: bool,
    #[serde(rename = "@canBeInstantiatedOnlyOncePerProcess", default)]
    pub can_be_instantiated_only_once_per_process: bool,
    #[serde(rename = "@canNotUseMemoryManagementFunctions", default)]
    pub can_not_use_memory_management_functions: bool,
    #[serde(rename = "@canGetAndSetFMUstate", default)]
    pub can_get_and_set_fmu_state: bool,
    #[serde(rename = "@canSerializeFMUstate", default)]
    pub can_serialize_fmu_state: bool,
    #[serde(rename = "@providesDirectionalDerivative", default)]
    pub provides_directional_derivative: bool,
}

#[derive(Debug, Clone, Deserialize, PartialEq, Default)]
pub struct UnitDefinitions {
    #[serde(rename = "Unit", default)]
    pub units: Vec<Unit>,
}

#[derive(Debug, Clone, Deserialize, PartialEq)]
pub struct Unit {
    #[serde(rename = "@name")]
    pub name: String,
}

#[derive(Debug, Clone, Deserialize, PartialEq, Default)]
pub struct TypeDefinitions {
    #[serde(rename = "SimpleType", default)]
    pub simple_types: Vec<SimpleType>,
}

#[derive(Debug, Clone, Deserialize, PartialEq)]
pub struct SimpleType {
    #[serde(rename = "@name")]
    pub name: String,
    #[serde(rename = "Real", default)]
    pub real: Option<RealType>,
}

#[derive(Debug, Clone, Deserialize, PartialEq, Default)]
pub struct RealType {
    #[serde(rename = "@unit", default)]
    pub unit: Option<String>,
    #[serde(rename = "@displayUnit", default)]
    pub display_unit: Option<String>,
}

#[derive(Debug, Clone, Deserialize, PartialEq, Default)]
pub struct LogCategories {
    #[serde(rename = "Category", default)]
    pub categories: Vec<Category>,
}

#[derive(Debug, Clone, Deserialize, PartialEq)]
pub struct Category {
    #[serde(rename = "@name")]
    pub name: String,
    #[serde(rename = "@description", default)]
    pub description: Option<String>,
}

#[derive(Debug, Clone, Deserialize, PartialEq, Default)]
pub struct DefaultExperiment {
    #[serde(rename = "@startTime", default)]
    pub start_time: Option<f64>,
    #[serde(rename = "@stopTime", default)]
    pub stop_time: Option<f64>,
    #[serde(rename = "@tolerance", default)]
    pub tolerance: Option<f64>,
    #[serde(rename = "@stepSize", default)]
    pub step_size: Option<f64>,
}

#[derive(Debug, Clone, Deserialize, PartialEq, Default)]
pub struct ModelVariables {
    #[serde(rename = "ScalarVariable", default)]
    pub variables: Vec<ScalarVariable>,
}

/// The attribute enums are the export layer's own (one definition for reading, writing and
/// running an FMU).
pub use fmi2::{Causality, Initial, VarType, Variability};

#[derive(Debug, Clone, Deserialize, PartialEq)]
pub struct ScalarVariable {
    #[serde(rename = "@name")]
    pub name: String,
    #[serde(rename = "@valueReference")]
    pub value_reference: u32,
    #[serde(rename = "@description", default)]
    pub description: Option<String>,
    #[serde(rename = "@causality", default)]
    pub causality: Causality,
    #[serde(rename = "@variability", default)]
    pub variability: Variability,
    #[serde(rename = "@initial", default)]
    pub initial: Option<Initial>,
    #[serde(rename = "Real", default)]
    pub real: Option<RealVar>,
    #[serde(rename = "Integer", default)]
    pub integer: Option<IntegerVar>,
    #[serde(rename = "Boolean", default)]
    pub boolean: Option<BooleanVar>,
    #[serde(rename = "String", default)]
    pub string: Option<StringVar>,
    /// Not supported by this project; kept so validation can name it.
    #[serde(rename = "Enumeration", default)]
    pub enumeration: Option<EnumerationVar>,
}

#[derive(Debug, Clone, Deserialize, PartialEq, Default)]
pub struct RealVar {
    #[serde(rename = "@declaredType", default)]
    pub declared_type: Option<String>,
    #[serde(rename = "@start", default)]
    pub start: Option<f64>,
    #[serde(rename = "@unit", default)]
    pub unit: Option<String>,
    #[serde(rename = "@displayUnit", default)]
    pub display_unit: Option<String>,
    #[serde(rename = "@min", default)]
    pub min: Option<f64>,
    #[serde(rename = "@max", default)]
    pub max: Option<f64>,
    #[serde(rename = "@nominal", default)]
    pub nominal: Option<f64>,
}

#[derive(Debug, Clone, Deserialize, PartialEq, Default)]
pub struct IntegerVar {
    #[serde(rename = "@start", default)]
    pub start: Option<i32>,
    #[serde(rename = "@min", default)]
    pub min: Option<i32>,
    #[serde(rename = "@max", default)]
    pub max: Option<i32>,
}

#[derive(Debug, Clone, Deserialize, PartialEq, Default)]
pub struct BooleanVar {
    #[serde(rename = "@start", default)]
    pub start: Option<bool>,
}

#[derive(Debug, Clone, Deserialize, PartialEq, Default)]
pub struct StringVar {
    #[serde(rename = "@start", default)]
    pub start: Option<String>,
}

#[derive(Debug, Clone, Deserialize, PartialEq, Default)]
pub struct EnumerationVar {
    #[serde(rename = "@declaredType", default)]
    pub declared_type: Option<String>,
}

/// Start value of a variable, whatever its type.
#[derive(Debug, Clone, PartialEq)]
pub enum StartValue {
    Real(f64),
    Integer(i32),
    Boolean(bool),
    String(String),
}

impl ScalarVariable {
    /// The value type, or `None` when there is no supported type element.
    pub fn var_type(&self) -> Option<VarType> {
        match (
            &self.real,
            &self.integer,
            &self.boolean,
            &self.string,
            &self.enumeration,
        ) {
            (Some(_), None, None, None, None) => Some(VarType::Real),
            (None, Some(_), None, None, None) => Some(VarType::Integer),
            (None, None, Some(_), None, None) => Some(VarType::Boolean),
            (None, None, None, Some(_), None) => Some(VarType::String),
            _ => None,
        }
    }

    pub fn start(&self) -> Option<StartValue> {
        if let Some(r) = &self.real {
            return r.start.map(StartValue::Real);
        }
        if let Some(i) = &self.integer {
            return i.start.map(StartValue::Integer);
        }
        if let Some(b) = &self.boolean {
            return b.start.map(StartValue::Boolean);
        }
        if let Some(s) = &self.string {
            return s.start.clone().map(StartValue::String);
        }
        None
    }

    /// `initial` as written, or the FMI 2.0 default for this causality/variability
    /// (`None` where the standard allows no `initial` at all: inputs, independent).
    pub fn effective_initial(&self) -> Option<Initial> {
        self.initial
            .or_else(|| crate::rules::default_initial(self.causality, self.variability))
    }
}

#[derive(Debug, Clone, Deserialize, PartialEq, Default)]
pub struct ModelStructure {
    #[serde(rename = "Outputs", default)]
    pub outputs: Option<UnknownList>,
    #[serde(rename = "Derivatives", default)]
    pub derivatives: Option<UnknownList>,
    #[serde(rename = "InitialUnknowns", default)]
    pub initial_unknowns: Option<UnknownList>,
}

#[derive(Debug, Clone, Deserialize, PartialEq, Default)]
pub struct UnknownList {
    #[serde(rename = "Unknown", default)]
    pub unknowns: Vec<Unknown>,
}

#[derive(Debug, Clone, Deserialize, PartialEq)]
pub struct Unknown {
    /// 1-based index into `ModelVariables`.
    #[serde(rename = "@index")]
    pub index: usize,
    /// Space-separated 1-based indices; `None` = attribute absent (= "depends on all").
    #[serde(rename = "@dependencies", default)]
    pub dependencies: Option<String>,
    #[serde(rename = "@dependenciesKind", default)]
    pub dependencies_kind: Option<String>,
}

impl Unknown {
    /// Parsed dependency indices; `None` when absent, `Some(Err)` text when malformed.
    pub fn dependency_indices(&self) -> Option<Result<Vec<usize>, String>> {
        self.dependencies.as_ref().map(|d| {
            d.split_whitespace()
                .map(|s| {
                    s.parse::<usize>()
                        .map_err(|_| format!("bad dependency index '{s}'"))
                })
                .collect()
        })
    }
}

impl UnknownList {
    pub fn indices(&self) -> Vec<usize> {
        self.unknowns.iter().map(|u| u.index).collect()
    }
}
