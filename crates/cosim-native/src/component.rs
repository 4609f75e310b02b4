//! One loaded FMU instance behind one interface, [`Component`], whatever its FMI version: the
//! master's loop, its recordings and its overrides call only this. [`Fmi2`] speaks FMI 2.0
//! through the `fmi` crate's 2.0 importer (the calls the master always made, in the same order);
//! [`Fmi3`] speaks FMI 3.0 co-simulation through its 3.0 importer.
//!
//! The master addresses variables by the names and value references of an FMI 2.0 style,
//! scalar-only description ([`fmi2_description::model::ModelDescription`]). For a 3.0 FMU that
//! description is made by [`flatten`] from the 3.0 one: a scalar keeps its value reference; an
//! array `k_v` of 7 becomes the scalars `k_v[1]` .. `k_v[7]` (`k[i,j]` for more dimensions, row
//! major), whose "value references" are handles ([`ELEMENT`] | index) that [`Fmi3`] resolves to
//! the array and the element. An FMI 3.0 array is read and written whole: reading an element
//! reads its array; writing one writes the array with the values the master last gave it
//! (starting from the start values), so every other element keeps its value.

use crate::fmu_log;
use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation as _, Common as _, InstanceCS as InstanceCS2};
use fmi::fmi3::import::Fmi3Import;
use fmi::fmi3::instance::InstanceCS as InstanceCS3;
use fmi::fmi3::schema::{self as s3, InitializableVariableTrait as _};
use fmi::fmi3::{CoSimulation as _, Fmi3Model as _, GetSet as _};
use fmi2_description::model::{
    BooleanVar, Causality, CoSimulation, DefaultExperiment, Initial, IntegerVar, ModelDescription,
    ModelStructure, ModelVariables, RealVar, ScalarVariable, Variability,
};

/// A value the master sets from text (a parameter binding or an override).
#[derive(Debug, Clone, Copy)]
pub enum Value {
    Real(f64),
    Integer(i32),
    Boolean(bool),
}

/// The calls the master makes on an instance. Errors are complete messages, except those of
/// [`Component::set_value`]: the status only, which the caller words (with the FMU's message
/// from the master's logger under the instance's name, where it logged one).
pub trait Component {
    /// Initialisation: the experiment (start; stop when given), enter initialisation mode, the
    /// `inputs` at the start time when given, exit initialisation mode.
    fn initialise(
        &mut self,
        start_time: f64,
        stop_time: Option<f64>,
        inputs: Option<(&[u32], &[f64])>,
    ) -> Result<(), String>;
    fn get_reals(&mut self, vrs: &[u32], values: &mut [f64]) -> Result<(), String>;
    fn set_reals(&mut self, vrs: &[u32], values: &[f64]) -> Result<(), String>;
    /// Booleans as 0/1.
    fn get_booleans(&mut self, vrs: &[u32], values: &mut [i32]) -> Result<(), String>;
    fn set_value(&mut self, vr: u32, value: Value) -> Result<(), String>;
    fn do_step(&mut self, t: f64, h: f64) -> Result<(), String>;
    fn terminate(&mut self);
    /// Back to the state right after instantiation (fmi2Reset, fmi3Reset): start values, no
    /// experiment. The next flight of a batch starts from here.
    fn reset(&mut self) -> Result<(), String>;
}

/// "`component` refused `what`: the message the FMU logged" (its status when it logged none).
pub fn refused(component: &str, what: &str, status: &dyn std::fmt::Debug) -> String {
    let why = fmu_log::take_last(component).unwrap_or_else(|| format!("{status:?}"));
    format!("{component} refused {what}: {why}")
}

/// An FMI 2.0 co-simulation instance.
pub struct Fmi2 {
    name: String,
    instance: InstanceCS2,
    // The import owns the extracted files; it must outlive the instance (fields drop in order).
    _import: Fmi2Import,
}

impl Fmi2 {
    pub fn new(name: &str, import: Fmi2Import) -> Result<Fmi2, fmi::Error> {
        let instance = import.instantiate_cs(name, false, false)?;
        Ok(Fmi2 {
            name: name.to_string(),
            instance,
            _import: import,
        })
    }
}

impl Component for Fmi2 {
    fn initialise(
        &mut self,
        start_time: f64,
        stop_time: Option<f64>,
        inputs: Option<(&[u32], &[f64])>,
    ) -> Result<(), String> {
        let name = &self.name;
        let i = &mut self.instance;
        i.setup_experiment(None, start_time, stop_time)
            .map_err(|e| format!("{name}: setupExperiment: {e:?}"))?;
        i.enter_initialization_mode()
            .map_err(|e| format!("{name}: enterInitializationMode: {e:?}"))?;
        if let Some((vrs, values)) = inputs {
            i.set_real(vrs, values)
                .map_err(|e| format!("{name}: fmi2SetReal of the inputs at {start_time}: {e:?}"))?;
        }
        i.exit_initialization_mode()
            .map_err(|e| refused(name, "its parameters", &e))?;
        Ok(())
    }

    fn get_reals(&mut self, vrs: &[u32], values: &mut [f64]) -> Result<(), String> {
        self.instance
            .get_real(vrs, values)
            .map(|_| ())
            .map_err(|e| refused(&self.name, "fmi2GetReal", &e))
    }

    fn set_reals(&mut self, vrs: &[u32], values: &[f64]) -> Result<(), String> {
        self.instance
            .set_real(vrs, values)
            .map(|_| ())
            .map_err(|e| refused(&self.name, "fmi2SetReal", &e))
    }

    fn get_booleans(&mut self, vrs: &[u32], values: &mut [i32]) -> Result<(), String> {
        self.instance
            .get_boolean(vrs, values)
            .map(|_| ())
            .map_err(|e| format!("{}: fmi2GetBoolean: {e:?}", self.name))
    }

    fn set_value(&mut self, vr: u32, value: Value) -> Result<(), String> {
        let vr = [vr];
        let status = match value {
            Value::Real(x) => self.instance.set_real(&vr, &[x]),
            Value::Integer(x) => self.instance.set_integer(&vr, &[x]),
            Value::Boolean(x) => self.instance.set_boolean(&vr, &[x as i32]),
        };
        status.map(|_| ()).map_err(|e| format!("{e:?}"))
    }

    fn do_step(&mut self, t: f64, h: f64) -> Result<(), String> {
        self.instance
            .do_step(t, h, true)
            .map(|_| ())
            .map_err(|e| refused(&self.name, "fmi2DoStep", &e))
    }

    fn terminate(&mut self) {
        let _ = self.instance.terminate();
    }

    fn reset(&mut self) -> Result<(), String> {
        self.instance
            .reset()
            .map(|_| ())
            .map_err(|e| refused(&self.name, "fmi2Reset", &e))
    }
}

/// The bit that marks a handle to an element of a 3.0 array (value references of the FMU must
/// stay below it).
pub const ELEMENT: u32 = 1 << 31;

/// The values of a 3.0 array as the master last set them (start values until then).
#[derive(Debug, Clone)]
enum Values {
    Real(Vec<f64>),
    Integer(Vec<i32>),
    Boolean(Vec<bool>),
}

impl Values {
    fn len(&self) -> usize {
        match self {
            Values::Real(v) => v.len(),
            Values::Integer(v) => v.len(),
            Values::Boolean(v) => v.len(),
        }
    }
}

/// One array variable of a 3.0 FMU.
#[derive(Debug, Clone)]
struct Array {
    vr: u32,
    values: Values,
}

/// How the 3.0 FMU's arrays map to the flat description's element handles.
#[derive(Debug, Clone, Default)]
pub struct Layout {
    arrays: Vec<Array>,
    /// Per element handle (without [`ELEMENT`]): its array and its index in it.
    elements: Vec<(usize, usize)>,
}

/// The FMI 2.0 style, scalar-only description of a 3.0 FMU (see the module doc) and the layout
/// of its arrays. Float64, Int32 and Boolean variables are described (an FMU's other types are
/// left out: the master neither sets nor records them); an array must have fixed sizes.
pub fn flatten(md: &s3::Fmi3ModelDescription) -> Result<(ModelDescription, Layout), String> {
    let mut layout = Layout::default();
    let mut variables = Vec::new();
    for v in &md.model_variables.variables {
        let (var, starts): (&dyn s3::ArrayableVariableTrait, Values) = match v {
            s3::Variable::Float64(x) => (x, Values::Real(x.start().unwrap_or(&[]).to_vec())),
            s3::Variable::Int32(x) => (x, Values::Integer(x.start().unwrap_or(&[]).to_vec())),
            s3::Variable::Boolean(x) => (x, Values::Boolean(x.start().unwrap_or(&[]).to_vec())),
            _ => continue,
        };
        let initial = match v {
            s3::Variable::Float64(x) => x.initial(),
            s3::Variable::Int32(x) => x.initial(),
            s3::Variable::Boolean(x) => x.initial(),
            _ => None,
        };
        if var.value_reference() & ELEMENT != 0 {
            return Err(format!(
                "variable '{}': value reference {} is beyond what this master handles ({})",
                var.name(),
                var.value_reference(),
                ELEMENT - 1
            ));
        }
        let mut sizes = Vec::new();
        for d in var.dimensions() {
            match d {
                s3::Dimension::Fixed(n) => sizes.push(*n as usize),
                s3::Dimension::Variable(vr) => {
                    return Err(format!(
                        "variable '{}': an array sized by variable {vr} is not supported",
                        var.name()
                    ))
                }
            }
        }
        let scalar = |name: String, vr: u32, start: Option<Values>| ScalarVariable {
            name,
            value_reference: vr,
            description: var.description().map(str::to_string),
            causality: causality(var.causality()),
            variability: variability(var.variability()),
            initial: initial.map(initial2),
            real: match &start {
                Some(Values::Real(s)) => Some(RealVar {
                    start: s.first().copied(),
                    ..RealVar::default()
                }),
                _ => None,
            },
            integer: match &start {
                Some(Values::Integer(s)) => Some(IntegerVar {
                    start: s.first().copied(),
                    ..IntegerVar::default()
                }),
                _ => None,
            },
            boolean: match &start {
                Some(Values::Boolean(s)) => Some(BooleanVar {
                    start: s.first().copied(),
                }),
                _ => None,
            },
            string: None,
            enumeration: None,
        };
        let one = |values: &Values, i: usize| -> Values {
            match values {
                Values::Real(s) => Values::Real(s.get(i).copied().into_iter().collect()),
                Values::Integer(s) => Values::Integer(s.get(i).copied().into_iter().collect()),
                Values::Boolean(s) => Values::Boolean(s.get(i).copied().into_iter().collect()),
            }
        };
        if sizes.is_empty() {
            variables.push(scalar(
                var.name().to_string(),
                var.value_reference(),
                Some(starts),
            ));
            continue;
        }
        let n: usize = sizes.iter().product();
        // One start value stands for every element; otherwise there is one per element (an
        // output or a variable without start: zeros, never written by the master).
        let values = match (starts.len(), starts) {
            (1, Values::Real(s)) => Values::Real(vec![s[0]; n]),
            (1, Values::Integer(s)) => Values::Integer(vec![s[0]; n]),
            (1, Values::Boolean(s)) => Values::Boolean(vec![s[0]; n]),
            (0, Values::Real(_)) => Values::Real(vec![0.0; n]),
            (0, Values::Integer(_)) => Values::Integer(vec![0; n]),
            (0, Values::Boolean(_)) => Values::Boolean(vec![false; n]),
            (k, values) if k == n => values,
            (k, _) => {
                return Err(format!(
                    "variable '{}': {k} start values for {n} elements",
                    var.name()
                ))
            }
        };
        let a = layout.arrays.len();
        for i in 0..n {
            let handle = ELEMENT | layout.elements.len() as u32;
            layout.elements.push((a, i));
            variables.push(scalar(
                element_name(var.name(), &sizes, i),
                handle,
                Some(one(&values, i)),
            ));
        }
        layout.arrays.push(Array {
            vr: var.value_reference(),
            values,
        });
    }
    let co_simulation = md.co_simulation.as_ref().map(|cs| CoSimulation {
        model_identifier: cs.model_identifier.clone(),
        ..CoSimulation::default()
    });
    let default_experiment = md.default_experiment.as_ref().map(|d| DefaultExperiment {
        start_time: d.start_time,
        stop_time: d.stop_time,
        tolerance: d.tolerance,
        step_size: d.step_size,
    });
    let flat = ModelDescription {
        fmi_version: md.fmi_version.clone(),
        model_name: md.model_name.clone(),
        guid: md.instantiation_token.clone(),
        description: md.description.clone(),
        generation_tool: md.generation_tool.clone(),
        variable_naming_convention: md.variable_naming_convention.clone(),
        number_of_event_indicators: None,
        model_exchange: None,
        co_simulation,
        unit_definitions: None,
        type_definitions: None,
        log_categories: None,
        default_experiment,
        model_variables: ModelVariables { variables },
        model_structure: ModelStructure::default(),
    };
    Ok((flat, layout))
}

/// `name[i]`, or `name[i,j,...]` (1-based, row major) for element `flat` of an array.
fn element_name(name: &str, sizes: &[usize], flat: usize) -> String {
    let mut index = vec![0; sizes.len()];
    let mut rest = flat;
    for (slot, n) in index.iter_mut().zip(sizes).rev() {
        *slot = rest % n + 1;
        rest /= n;
    }
    let index: Vec<String> = index.iter().map(usize::to_string).collect();
    format!("{name}[{}]", index.join(","))
}

fn causality(c: s3::Causality) -> Causality {
    match c {
        s3::Causality::Parameter | s3::Causality::StructuralParameter => Causality::Parameter,
        s3::Causality::CalculatedParameter => Causality::CalculatedParameter,
        s3::Causality::Input => Causality::Input,
        s3::Causality::Output => Causality::Output,
        s3::Causality::Local | s3::Causality::Dependent => Causality::Local,
        s3::Causality::Independent => Causality::Independent,
    }
}

fn variability(v: s3::Variability) -> Variability {
    match v {
        s3::Variability::Constant => Variability::Constant,
        s3::Variability::Fixed => Variability::Fixed,
        s3::Variability::Tunable => Variability::Tunable,
        s3::Variability::Discrete => Variability::Discrete,
        s3::Variability::Continuous => Variability::Continuous,
    }
}

fn initial2(i: s3::Initial) -> Initial {
    match i {
        s3::Initial::Exact => Initial::Exact,
        s3::Initial::Approx => Initial::Approx,
        s3::Initial::Calculated => Initial::Calculated,
    }
}

/// An FMI 3.0 co-simulation instance (no event mode, no early return).
pub struct Fmi3 {
    name: String,
    instance: InstanceCS3,
    layout: Layout,
    /// The layout as instantiated (start values), restored by a reset.
    start_layout: Layout,
    /// Scratch for the calls on element handles, kept between calls (no allocation per step).
    vrs: Vec<u32>,
    reals: Vec<f64>,
    bools: Vec<bool>,
    picks: Vec<usize>,
    // The import owns the extracted files; it must outlive the instance (fields drop in order).
    _import: Fmi3Import,
}

impl Fmi3 {
    pub fn new(name: &str, import: Fmi3Import, layout: Layout) -> Result<Fmi3, String> {
        let mark = fmu_log::fmi3_mark();
        let instance = import
            .instantiate_cs(name, false, false, false, false, &[])
            .map_err(|e| {
                let why = fmu_log::fmi3_since(mark).unwrap_or_else(|| format!("{e:?}"));
                format!("{name}: fmi3InstantiateCoSimulation: {why}")
            })?;
        Ok(Fmi3 {
            name: name.to_string(),
            instance,
            start_layout: layout.clone(),
            layout,
            vrs: Vec::new(),
            reals: Vec::new(),
            bools: Vec::new(),
            picks: Vec::new(),
            _import: import,
        })
    }

    /// A failed call's message: what the FMU logged during it (filed under the instance's name,
    /// as the FMI 2.0 logger does, for [`refused()`] and the callers of
    /// [`Component::set_value`]), or its status.
    fn refused(&self, mark: u64, what: &str, status: &dyn std::fmt::Debug) -> String {
        fmu_log::claim_fmi3(&self.name, mark);
        refused(&self.name, what, status)
    }

    /// For a get on `handles` holding element handles: the value references to ask for (each
    /// array whole, once) in `self.vrs`, and per handle its place among the values, in
    /// `self.picks`. Returns how many values the call gives.
    fn plan(&mut self, handles: &[u32]) -> usize {
        self.vrs.clear();
        self.picks.clear();
        let mut arrays: Vec<(usize, usize)> = Vec::new(); // (array, first value's place)
        let mut n = 0;
        for &h in handles {
            if h & ELEMENT == 0 {
                self.vrs.push(h);
                self.picks.push(n);
                n += 1;
                continue;
            }
            let (a, i) = self.layout.elements[(h & !ELEMENT) as usize];
            let first = match arrays.iter().find(|(b, _)| *b == a) {
                Some((_, first)) => *first,
                None => {
                    let array = &self.layout.arrays[a];
                    self.vrs.push(array.vr);
                    arrays.push((a, n));
                    n += array.values.len();
                    n - array.values.len()
                }
            };
            self.picks.push(first + i);
        }
        n
    }

    /// A handle that is no element handle of this FMU (from a caller that made it up).
    fn check(&self, handles: &[u32]) -> Result<(), String> {
        match handles
            .iter()
            .find(|&&h| h & ELEMENT != 0 && (h & !ELEMENT) as usize >= self.layout.elements.len())
        {
            Some(h) => Err(format!(
                "{}: no variable has value reference {h}",
                self.name
            )),
            None => Ok(()),
        }
    }

    /// Writes the arrays whose elements `handles` name, after updating them with `values`, and
    /// the scalars among them: one fmi3SetFloat64 (or Int32, Boolean) per type.
    fn set_elements(&mut self, handles: &[u32], values: &[Value]) -> Result<(), String> {
        self.check(handles)?;
        let mut touched = Vec::new();
        let mut reals = (Vec::new(), Vec::new());
        let mut ints = (Vec::new(), Vec::new());
        let mut bools = (Vec::new(), Vec::new());
        for (&h, v) in handles.iter().zip(values) {
            if h & ELEMENT == 0 {
                match *v {
                    Value::Real(x) => (reals.0.push(h), reals.1.push(x)),
                    Value::Integer(x) => (ints.0.push(h), ints.1.push(x)),
                    Value::Boolean(x) => (bools.0.push(h), bools.1.push(x)),
                };
                continue;
            }
            let (a, i) = self.layout.elements[(h & !ELEMENT) as usize];
            match (&mut self.layout.arrays[a].values, *v) {
                (Values::Real(s), Value::Real(x)) => s[i] = x,
                (Values::Integer(s), Value::Integer(x)) => s[i] = x,
                (Values::Boolean(s), Value::Boolean(x)) => s[i] = x,
                _ => return Err(format!("{}: value of the wrong type for {h}", self.name)),
            }
            if !touched.contains(&a) {
                touched.push(a);
            }
        }
        for a in touched {
            let array = &self.layout.arrays[a];
            match &array.values {
                Values::Real(s) => (reals.0.push(array.vr), reals.1.extend_from_slice(s)),
                Values::Integer(s) => (ints.0.push(array.vr), ints.1.extend_from_slice(s)),
                Values::Boolean(s) => (bools.0.push(array.vr), bools.1.extend_from_slice(s)),
            };
        }
        let mark = fmu_log::fmi3_mark();
        if !reals.0.is_empty() {
            self.instance
                .set_float64(&reals.0, &reals.1)
                .map_err(|e| self.status(mark, &e))?;
        }
        if !ints.0.is_empty() {
            self.instance
                .set_int32(&ints.0, &ints.1)
                .map_err(|e| self.status(mark, &e))?;
        }
        if !bools.0.is_empty() {
            self.instance
                .set_boolean(&bools.0, &bools.1)
                .map_err(|e| self.status(mark, &e))?;
        }
        Ok(())
    }

    /// A failed set's status, its logged message filed under the instance's name.
    fn status(&self, mark: u64, e: &dyn std::fmt::Debug) -> String {
        fmu_log::claim_fmi3(&self.name, mark);
        format!("{e:?}")
    }
}

impl Component for Fmi3 {
    fn initialise(
        &mut self,
        start_time: f64,
        stop_time: Option<f64>,
        inputs: Option<(&[u32], &[f64])>,
    ) -> Result<(), String> {
        let mark = fmu_log::fmi3_mark();
        fmi::fmi3::Common::enter_initialization_mode(
            &mut self.instance,
            None,
            start_time,
            stop_time,
        )
        .map_err(|e| self.refused(mark, "fmi3EnterInitializationMode", &e))?;
        if let Some((vrs, values)) = inputs {
            self.set_reals(vrs, values)
                .map_err(|e| format!("{e} (the inputs at {start_time})"))?;
        }
        let mark = fmu_log::fmi3_mark();
        fmi::fmi3::Common::exit_initialization_mode(&mut self.instance)
            .map_err(|e| self.refused(mark, "its parameters", &e))?;
        Ok(())
    }

    fn get_reals(&mut self, vrs: &[u32], values: &mut [f64]) -> Result<(), String> {
        let mark = fmu_log::fmi3_mark();
        if vrs.iter().all(|h| h & ELEMENT == 0) {
            return self
                .instance
                .get_float64(vrs, values)
                .map(|_| ())
                .map_err(|e| self.refused(mark, "fmi3GetFloat64", &e));
        }
        self.check(vrs)?;
        let n = self.plan(vrs);
        self.reals.resize(n, 0.0);
        self.instance
            .get_float64(&self.vrs, &mut self.reals)
            .map_err(|e| self.refused(mark, "fmi3GetFloat64", &e))?;
        for (v, &p) in values.iter_mut().zip(&self.picks) {
            *v = self.reals[p];
        }
        Ok(())
    }

    fn set_reals(&mut self, vrs: &[u32], values: &[f64]) -> Result<(), String> {
        let mark = fmu_log::fmi3_mark();
        if vrs.iter().all(|h| h & ELEMENT == 0) {
            return self
                .instance
                .set_float64(vrs, values)
                .map(|_| ())
                .map_err(|e| self.refused(mark, "fmi3SetFloat64", &e));
        }
        let values: Vec<Value> = values.iter().map(|&x| Value::Real(x)).collect();
        self.set_elements(vrs, &values)
            .map_err(|e| refused(&self.name, "fmi3SetFloat64", &e))
    }

    fn get_booleans(&mut self, vrs: &[u32], values: &mut [i32]) -> Result<(), String> {
        let mark = fmu_log::fmi3_mark();
        self.check(vrs)?;
        let n = self.plan(vrs);
        self.bools.resize(n, false);
        self.instance
            .get_boolean(&self.vrs, &mut self.bools)
            .map_err(|e| self.refused(mark, "fmi3GetBoolean", &e))?;
        for (v, &p) in values.iter_mut().zip(&self.picks) {
            *v = self.bools[p] as i32;
        }
        Ok(())
    }

    fn set_value(&mut self, vr: u32, value: Value) -> Result<(), String> {
        self.set_elements(&[vr], &[value])
    }

    fn do_step(&mut self, t: f64, h: f64) -> Result<(), String> {
        let mark = fmu_log::fmi3_mark();
        let (mut event, mut terminate, mut early, mut last) = (false, false, false, t);
        self.instance
            .do_step(
                t,
                h,
                true,
                &mut event,
                &mut terminate,
                &mut early,
                &mut last,
            )
            .map_err(|e| self.refused(mark, "fmi3DoStep", &e))?;
        if early || terminate || event {
            return Err(format!(
                "{} ended fmi3DoStep at {last} asking for {} (the master asked for none of these)",
                self.name,
                if terminate {
                    "termination"
                } else if event {
                    "event handling"
                } else {
                    "an early return"
                }
            ));
        }
        Ok(())
    }

    fn terminate(&mut self) {
        let _ = fmi::fmi3::Common::terminate(&mut self.instance);
    }

    fn reset(&mut self) -> Result<(), String> {
        let mark = fmu_log::fmi3_mark();
        fmi::fmi3::Common::reset(&mut self.instance)
            .map_err(|e| self.refused(mark, "fmi3Reset", &e))?;
        // The arrays' values as the master set them go back to their start values too.
        self.layout = self.start_layout.clone();
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use fmi::schema::traits::FmiModelDescription;

    const XML: &str = r#"<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="M" instantiationToken="{t}" description="a &gt; b">
  <CoSimulation modelIdentifier="M"/>
  <UnitDefinitions><Unit name="m"><BaseUnit m="1"/></Unit></UnitDefinitions>
  <TypeDefinitions><Float64Type name="Length" quantity="Length" unit="m"/></TypeDefinitions>
  <ModelVariables>
    <Float64 name="time" valueReference="0" causality="independent" variability="continuous"/>
    <Float64 name="x" valueReference="1" description="Ts > 1 ms" causality="input" declaredType="Length" start="0.5"/>
    <Int32 name="k" valueReference="2" causality="parameter" variability="fixed" start="1 2 3 4 5 6">
      <Dimension start="2"/>
      <Dimension start="3"/>
    </Int32>
    <Boolean name="on" valueReference="3" causality="parameter" variability="fixed" start="true">
      <Dimension start="2"/>
    </Boolean>
    <Float64 name="y" valueReference="4" causality="output" declaredType="Length"><Dimension start="2"/></Float64>
    <String name="s" valueReference="5" causality="parameter" variability="fixed"><Start value="a"/></String>
  </ModelVariables>
  <ModelStructure><Output valueReference="4"/></ModelStructure>
</fmiModelDescription>"#;

    #[test]
    fn units_through_declared_types_are_read_as_written_and_the_arrays_are_flattened() {
        let md = s3::Fmi3ModelDescription::deserialize(XML).unwrap();
        let (flat, layout) = flatten(&md).unwrap();
        let names: Vec<&str> = flat
            .model_variables
            .variables
            .iter()
            .map(|v| v.name.as_str())
            .collect();
        let want = [
            "time", "x", "k[1,1]", "k[1,2]", "k[1,3]", "k[2,1]", "k[2,2]", "k[2,3]", "on[1]",
            "on[2]", "y[1]", "y[2]",
        ];
        assert_eq!(names, want);
        let v = &flat.model_variables.variables;
        assert_eq!(
            (v[1].value_reference, v[1].causality),
            (1, Causality::Input)
        );
        assert_eq!(v[1].real.as_ref().unwrap().start, Some(0.5));
        assert_eq!(v[2].value_reference, ELEMENT);
        assert_eq!(v[7].value_reference, ELEMENT | 5);
        assert_eq!(v[7].integer.as_ref().unwrap().start, Some(6));
        assert_eq!(v[9].boolean.as_ref().unwrap().start, Some(true));
        assert_eq!(layout.arrays.len(), 3);
        assert_eq!(layout.elements[5], (0, 5));
        assert_eq!(layout.elements[7], (1, 1));
        assert_eq!(flat.co_simulation.unwrap().model_identifier, "M");
    }

    #[test]
    fn every_committed_fmi3_description_is_read_as_written() {
        let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../modelDescription");
        for sub in ["fmi3", "fmi3-arrays"] {
            let Ok(entries) = std::fs::read_dir(dir.join(sub)) else {
                continue;
            };
            for e in entries {
                let path = e.unwrap().path();
                let xml = std::fs::read_to_string(&path).unwrap();
                let md = s3::Fmi3ModelDescription::deserialize(&xml)
                    .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
                flatten(&md).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
            }
        }
    }

    #[test]
    fn a_start_value_per_element_or_one_for_all() {
        let xml = XML.replace(r#"start="1 2 3 4 5 6""#, r#"start="1 2""#);
        let md = s3::Fmi3ModelDescription::deserialize(&xml).unwrap();
        let e = flatten(&md).unwrap_err();
        assert!(e.contains("'k': 2 start values for 6 elements"), "{e}");
    }
}
