//! The native master: the same loop as the fmpy master (see packaging/cosim/fmpy_master.py) on
//! the same packaged FMUs, loaded through the `fmi` crate, for any SSP: components, their order
//! and the wiring all come from the SSD (see [`run`]). FMI 2.0 and FMI 3.0 (co-simulation) FMUs
//! are both accepted, each component by the `fmiVersion` of its own model description, and may
//! be mixed in one system (see [`component`]).

#![deny(rustdoc::broken_intra_doc_links)]

use component::{Component, Value};
use fmi::fmi2::import::Fmi2Import;
use fmi::fmi3::import::Fmi3Import;
use fmi::schema::traits::FmiModelDescription;
use fmi::traits::FmiImport;
use fmi2_description::model::{Causality, ModelDescription, VarType};
use packager::ssp::{read_system_structure, SystemDescription};
use std::path::Path;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, OnceLock};

pub mod archive;
pub mod component;
mod fmu_log;
pub mod metrics;

/// The error of a run stopped by SIGINT or SIGTERM (the temporary files are removed by then).
pub const INTERRUPTED_MESSAGE: &str = "interrupted";

static STOP: OnceLock<Arc<AtomicBool>> = OnceLock::new();

/// From now on SIGINT and SIGTERM stop a run at its next step or extraction chunk, as an
/// error, so every temporary directory is removed on the way out (the default action would
/// end the process on the spot and leave them).
pub fn stop_on_signals() -> Result<(), String> {
    let flag = STOP.get_or_init(|| Arc::new(AtomicBool::new(false)));
    for signal in [signal_hook::consts::SIGINT, signal_hook::consts::SIGTERM] {
        signal_hook::flag::register(signal, Arc::clone(flag))
            .map_err(|e| format!("cannot handle signal {signal}: {e}"))?;
    }
    Ok(())
}

/// Whether a SIGINT or SIGTERM arrived (after [`stop_on_signals`]).
pub fn interrupted() -> bool {
    STOP.get().is_some_and(|f| f.load(Ordering::Relaxed))
}

/// One parameter override, `component.variable=value`, as every master's `--set` takes it.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Override {
    pub component: String,
    pub variable: String,
    pub value: String,
}

impl std::str::FromStr for Override {
    type Err = String;

    /// The grammar and the messages are the Python master's too (packaging/cosim/overrides.py);
    /// tests/data/override_cases.json holds the cases both must answer alike.
    fn from_str(text: &str) -> Result<Self, String> {
        let malformed = || format!("override '{text}' is not of the form component.variable=value");
        let (key, value) = text.split_once('=').ok_or_else(malformed)?;
        let (component, variable) = key.split_once('.').ok_or_else(malformed)?;
        if component.is_empty() || variable.is_empty() {
            return Err(malformed());
        }
        Ok(Override {
            component: component.into(),
            variable: variable.into(),
            value: value.into(),
        })
    }
}

impl std::fmt::Display for Override {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}.{}={}", self.component, self.variable, self.value)
    }
}

/// A loaded FMU instance with its model description (for names → value references): for an
/// FMI 3.0 FMU the scalar-only description [`component::flatten`] makes of it, whose array
/// elements (`k_v[3]`) have handles for value references.
pub struct Unit {
    pub name: String,
    pub md: ModelDescription,
    /// The FMI version the FMU was loaded through: "2.0" or "3.0".
    pub fmi_version: &'static str,
    component: Box<dyn Component>,
}

impl Unit {
    fn variable(&self, name: &str) -> Result<&fmi2_description::model::ScalarVariable, String> {
        self.md
            .model_variables
            .variables
            .iter()
            .find(|v| v.name == name)
            .ok_or_else(|| format!("{} has no variable '{name}'", self.name))
    }

    /// setupExperiment(start) → enter → exit initialisation (parameters set before); for FMI
    /// 3.0, enter (start, no stop time) → exit.
    pub fn initialise(&mut self, start_time: f64) -> Result<(), String> {
        self.component.initialise(start_time, None, None)
    }

    /// As an importer running one FMU on recorded inputs does it (fmpy's simulate_fmu, the
    /// cross-check's importers): setupExperiment with the stop time, enter initialisation, the
    /// inputs at the start time, exit.
    pub fn initialise_with_inputs(
        &mut self,
        start_time: f64,
        stop_time: f64,
        vrs: &[u32],
        values: &[f64],
    ) -> Result<(), String> {
        self.component
            .initialise(start_time, Some(stop_time), Some((vrs, values)))
    }

    pub fn get_booleans(&mut self, vrs: &[u32], values: &mut [i32]) -> Result<(), String> {
        self.component.get_booleans(vrs, values)
    }

    pub fn get_reals(&mut self, vrs: &[u32], values: &mut [f64]) -> Result<(), String> {
        self.component.get_reals(vrs, values)
    }

    pub fn set_reals(&mut self, vrs: &[u32], values: &[f64]) -> Result<(), String> {
        self.component.set_reals(vrs, values)
    }

    pub fn do_step(&mut self, t: f64, h: f64) -> Result<(), String> {
        self.component.do_step(t, h)
    }

    /// Terminates the instance (errors are ignored: the run is over).
    pub fn terminate(&mut self) {
        self.component.terminate();
    }

    /// Back to the state right after instantiation (see [`Component::reset`]).
    pub fn reset(&mut self) -> Result<(), String> {
        self.component.reset()
    }

    pub fn vr(&self, name: &str) -> Result<u32, String> {
        Ok(self.variable(name)?.value_reference)
    }

    /// Sets a parameter or input from text, by its declared type.
    pub fn set_by_name(&mut self, name: &str, text: &str) -> Result<(), String> {
        let v = self.variable(name)?.clone();
        if !matches!(v.causality, Causality::Parameter | Causality::Input) {
            return Err(format!(
                "'{}.{name}' is not a parameter or input",
                self.name
            ));
        }
        let bad = |ty: &str| format!("'{}.{name}': '{text}' is not a valid {ty} value", self.name);
        let value = match v.var_type() {
            Some(VarType::Real) => Value::Real(text.parse().map_err(|_| bad("Real"))?),
            Some(VarType::Integer) => Value::Integer(text.parse().map_err(|_| bad("Integer"))?),
            Some(VarType::Boolean) => {
                // Case-insensitive, as the Python master (which also gets Python's True/False).
                match text.to_ascii_lowercase().as_str() {
                    "true" | "1" => Value::Boolean(true),
                    "false" | "0" => Value::Boolean(false),
                    _ => return Err(bad("Boolean")),
                }
            }
            _ => {
                return Err(format!(
                    "'{}.{name}' has a type the master does not set",
                    self.name
                ))
            }
        };
        self.component
            .set_value(v.value_reference, value)
            .map_err(|e| {
                let why = fmu_log::take_last(&self.name).unwrap_or(e);
                format!(
                    "'{}.{name}' = {text} refused by {}: {why}",
                    self.name, self.md.model_name
                )
            })
    }
}

/// An SSP opened for running: its description and the FMUs extracted next to it.
pub struct System {
    pub description: SystemDescription,
    _dir: tempfile::TempDir,
    fmu_paths: Vec<(String, std::path::PathBuf)>,
}

/// Opens an SSP: checks the archive, reads its SSD, and extracts each component's FMU to
/// `<component>.fmu` in a new temporary directory (removed when the System is dropped). Two
/// components may have FMUs of one file name in different folders.
pub fn open_ssp(path: &Path) -> Result<System, String> {
    let label = path.display().to_string();
    let err = |e: &dyn std::fmt::Display| format!("{label}: {e}");
    let mut zip = archive::Archive::open(path, &label)?;
    if !zip.has("SystemStructure.ssd") {
        return Err(format!("{label} has no SystemStructure.ssd"));
    }
    let text = zip.read_text("SystemStructure.ssd")?;
    let description = read_system_structure(&text)?;
    let mut names = std::collections::HashSet::new();
    for c in &description.components {
        if !packager::plain_file_name(&c.name) {
            return Err(format!(
                "{label}: component name '{}' is not a plain file name",
                c.name
            ));
        }
        if !names.insert(c.name.as_str()) {
            return Err(format!(
                "{label}: component name '{}' is used twice",
                c.name
            ));
        }
    }
    let dir = tempfile::Builder::new()
        .prefix("ssp-")
        .tempdir()
        .map_err(|e| err(&e))?;
    let mut fmu_paths = Vec::new();
    for c in &description.components {
        let (name, source) = (&c.name, &c.source);
        if !zip.has(source) {
            return Err(format!(
                "{label}: component '{name}' names {source}, which the archive does not hold"
            ));
        }
        let target = dir.path().join(format!("{name}.fmu"));
        zip.extract(source, &target, &interrupted)?;
        // The FMU's own entries pass the same checks now, before it is unpacked.
        archive::Archive::open(&target, &format!("{label}: {source}"))?;
        fmu_paths.push((name.clone(), target));
    }
    Ok(System {
        description,
        _dir: dir,
        fmu_paths,
    })
}

/// Loads an FMU through the `fmi` crate and instantiates it for co-simulation as `name`,
/// through the FMI 2.0 or the FMI 3.0 importer as its model description's `fmiVersion` says.
/// The archive is unpacked here, through the checks of [`archive`], into a temporary directory
/// that the import owns and removes.
pub fn load(name: &str, path: &Path) -> Result<Unit, String> {
    let label = path.display().to_string();
    let err = |e: &dyn std::fmt::Debug| format!("{label}: {e:?}");
    fmu_log::install();
    let mut zip = archive::Archive::open(path, &label)?;
    if !zip.has("modelDescription.xml") {
        return Err(format!("{label}: not an FMU (no modelDescription.xml)"));
    }
    let text = zip.read_text("modelDescription.xml")?;
    let major = fmi_major_version(&text).map_err(|e| format!("{label}: {e}"))?;
    let dir = tempfile::Builder::new()
        .prefix("fmu-")
        .tempdir()
        .map_err(|e| format!("{label}: {e}"))?;
    zip.extract_all(dir.path(), &interrupted)?;
    let (md, fmi_version, component): (_, _, Box<dyn Component>) = match major {
        2 => {
            let import = <Fmi2Import as FmiImport>::new(dir, &text).map_err(|e| err(&e))?;
            let md = fmi2_description::parse(&text).map_err(|e| err(&e))?;
            let unit = component::Fmi2::new(name, import).map_err(|e| err(&e))?;
            (md, "2.0", Box::new(unit))
        }
        3 => {
            let import = <Fmi3Import as FmiImport>::new(dir, &text)
                .map_err(|e| format!("{label}: the FMI 3.0 model description: {e}"))?;
            let (md, layout) = component::flatten(import.model_description())
                .map_err(|e| format!("{label}: {e}"))?;
            let unit =
                component::Fmi3::new(name, import, layout).map_err(|e| format!("{label}: {e}"))?;
            (md, "3.0", Box::new(unit))
        }
        _ => unreachable!("fmi_major_version answers 2 or 3"),
    };
    Ok(Unit {
        name: name.to_string(),
        md,
        fmi_version,
        component,
    })
}

/// The major version of the `fmiVersion` a model description declares: 2 or 3 (others are
/// refused).
pub fn fmi_major_version(model_description: &str) -> Result<u64, String> {
    let min: fmi::schema::minimal::MinModelDescription =
        fmi::schema::deserialize(model_description)
            .map_err(|e| format!("cannot read the model description's fmiVersion: {e}"))?;
    let version = min.version().map_err(|e| {
        format!(
            "fmiVersion '{}' is not a version: {e}",
            min.version_string()
        )
    })?;
    match version.major {
        2 | 3 => Ok(version.major),
        _ => Err(format!(
            "fmiVersion '{}': this master runs FMI 2.0 and FMI 3.0 FMUs",
            min.version_string()
        )),
    }
}

/// What to run: step, stop time, parameter overrides and what to record.
pub struct Case {
    pub step: f64,
    /// `None`: the SSD's DefaultExperiment stop time.
    pub stop_time: Option<f64>,
    pub overrides: Vec<Override>,
    /// Outputs to record, by name or `component.name`, Real or Boolean (as 0.0/1.0); empty:
    /// every Real output. A sweep records only what its metrics read, at every step.
    pub record: Vec<String>,
}

/// The recorded run: columns ("time", then every Real output of every component, in the SSD's
/// component order, or the outputs the case selected) and rows.
pub struct Run {
    pub columns: Vec<String>,
    /// Row-major, `columns.len()` values per row (one flat allocation for the whole run).
    pub data: Vec<f64>,
    pub wall_time: f64,
    /// Why the run ended before the stop time: the refused step's error, with its time. The
    /// rows before that step are kept (a sweep records when a flight diverged).
    pub stopped: Option<String>,
}

impl Run {
    pub fn rows(&self) -> impl Iterator<Item = &[f64]> {
        self.data.chunks(self.columns.len())
    }

    pub fn len(&self) -> usize {
        self.data.len() / self.columns.len()
    }

    pub fn is_empty(&self) -> bool {
        self.data.is_empty()
    }
}

fn real_outputs(u: &Unit) -> Vec<(String, u32)> {
    u.md.model_variables
        .variables
        .iter()
        .filter(|v| v.causality == Causality::Output && v.var_type() == Some(VarType::Real))
        .map(|v| (v.name.clone(), v.value_reference))
        .collect()
}

fn index(units: &[Unit], name: &str) -> Result<usize, String> {
    units
        .iter()
        .position(|u| u.name == name)
        .ok_or_else(|| format!("no component '{name}'"))
}

/// The Real connections into one component: source component, its VRs, and the target VRs.
struct Feed {
    from: usize,
    from_vrs: Vec<u32>,
    to_vrs: Vec<u32>,
    buffer: Vec<f64>,
}

/// Column names: an output's own name, or `component.name` where two components share it.
fn column_names(units: &[Unit], recorded: &[Vec<(String, u32)>]) -> Vec<String> {
    let mut columns = vec!["time".to_string()];
    for (u, outs) in units.iter().zip(recorded) {
        for (name, _) in outs {
            let shared = recorded
                .iter()
                .filter(|o| o.iter().any(|(n, _)| n == name))
                .count()
                > 1;
            columns.push(if shared {
                format!("{}.{name}", u.name)
            } else {
                name.clone()
            });
        }
    }
    columns
}

/// The recorded outputs of one component: Real and Boolean value references, the row
/// columns they go to, and scratch buffers (allocated once, before the loop).
struct Recording {
    real_vrs: Vec<u32>,
    real_cols: Vec<usize>,
    reals: Vec<f64>,
    bool_vrs: Vec<u32>,
    bool_cols: Vec<usize>,
    bools: Vec<i32>,
}

impl Recording {
    fn new() -> Self {
        Recording {
            real_vrs: Vec::new(),
            real_cols: Vec::new(),
            reals: Vec::new(),
            bool_vrs: Vec::new(),
            bool_cols: Vec::new(),
            bools: Vec::new(),
        }
    }

    fn add(&mut self, vr: u32, column: usize, boolean: bool) {
        if boolean {
            self.bool_vrs.push(vr);
            self.bool_cols.push(column);
            self.bools.push(0);
        } else {
            self.real_vrs.push(vr);
            self.real_cols.push(column);
            self.reals.push(0.0);
        }
    }

    fn record(&mut self, unit: &mut Unit, row: &mut [f64]) -> Result<(), String> {
        if !self.real_vrs.is_empty() {
            unit.get_reals(&self.real_vrs, &mut self.reals)?;
            for (c, v) in self.real_cols.iter().zip(&self.reals) {
                row[*c] = *v;
            }
        }
        if !self.bool_vrs.is_empty() {
            unit.get_booleans(&self.bool_vrs, &mut self.bools)?;
            for (c, b) in self.bool_cols.iter().zip(&self.bools) {
                row[*c] = if *b != 0 { 1.0 } else { 0.0 };
            }
        }
        Ok(())
    }
}

/// The output `name` (bare, or `component.name`) as (component, value reference, Boolean?).
fn find_output(units: &[Unit], name: &str) -> Result<(usize, u32, bool), String> {
    let qualified = name
        .split_once('.')
        .and_then(|(c, n)| units.iter().position(|u| u.name == c).map(|i| (i, n)));
    let candidates: Vec<(usize, &str)> = match qualified {
        Some(found) => vec![found],
        None => (0..units.len()).map(|i| (i, name)).collect(),
    };
    let mut found = Vec::new();
    for (i, n) in candidates {
        let v = units[i].md.model_variables.variables.iter().find(|v| {
            v.name == n
                && v.causality == Causality::Output
                && matches!(v.var_type(), Some(VarType::Real | VarType::Boolean))
        });
        if let Some(v) = v {
            found.push((i, v.value_reference, v.var_type() == Some(VarType::Boolean)));
        }
    }
    match found.as_slice() {
        [one] => Ok(*one),
        [] => Err(format!(
            "--record '{name}': no component has a Real or Boolean output of that name"
        )),
        _ => Err(format!(
            "--record '{name}': several components output it; name it as component.{name}"
        )),
    }
}

/// Column names and one [`Recording`] per component: every Real output, or the selection.
fn recordings(units: &[Unit], select: &[String]) -> Result<(Vec<String>, Vec<Recording>), String> {
    let mut plans: Vec<Recording> = units.iter().map(|_| Recording::new()).collect();
    if select.is_empty() {
        let recorded: Vec<Vec<(String, u32)>> = units.iter().map(real_outputs).collect();
        let mut column = 1;
        for (plan, outs) in plans.iter_mut().zip(&recorded) {
            for (_, vr) in outs {
                plan.add(*vr, column, false);
                column += 1;
            }
        }
        return Ok((column_names(units, &recorded), plans));
    }
    let mut columns = vec!["time".to_string()];
    for name in select {
        let (i, vr, boolean) = find_output(units, name)?;
        plans[i].add(vr, columns.len(), boolean);
        columns.push(name.clone());
    }
    Ok((columns, plans))
}

/// Runs any SSP: every component of the SSD, Gauss–Seidel in the SSD's component order. At
/// t_k = k·h each component in turn takes its inputs from the outputs of their sources as they
/// are at that moment, then steps [t_k, t_k + h). Row k records each component's outputs as the
/// round exchanged them: after its step when a component later in the order reads them, before
/// it otherwise (for the paper's system: the plant's state at t_k and the controller's command
/// for [t_k, t_k + h)).
pub fn run(system: &System, case: &Case) -> Result<Run, String> {
    check_case(system, case)?;
    let mut loaded = Loaded::new(system, &case.record)?;
    let mut data = Vec::new();
    let flown = loaded.fly(case, &mut |row| data.extend_from_slice(row))?;
    Ok(Run {
        columns: loaded.columns,
        data,
        wall_time: flown.wall_time,
        stopped: flown.stopped.map(|(_, e)| e),
    })
}

/// The step and stop time of a case, and its overrides of inputs that a connection feeds
/// (their override would be ignored): refused before anything is loaded. Returns the stop time.
fn check_case(system: &System, case: &Case) -> Result<f64, String> {
    if !(case.step.is_finite() && case.step > 0.0) {
        return Err(format!(
            "communication step must be positive, got {}",
            case.step
        ));
    }
    let stop = case
        .stop_time
        .or(system.description.stop_time)
        .ok_or("the SSD gives no stop time: pass one")?;
    if !(stop.is_finite() && stop > 0.0) {
        return Err(format!("stop time must be positive, got {stop}"));
    }
    for o in &case.overrides {
        let fed = system
            .description
            .connections
            .iter()
            .find(|c| c.to_element == o.component && c.to_connector == o.variable);
        if let Some(c) = fed {
            return Err(format!(
                "override '{o}': {}.{} is an input fed by the connection {}.{} -> {}.{}, which sets it every step",
                o.component, o.variable, c.from_element, c.from_connector, c.to_element, c.to_connector
            ));
        }
    }
    Ok(stop)
}

/// How one flight of [`Loaded::fly`] ended.
pub struct Flown {
    /// Rows given to the callback.
    pub rows: usize,
    pub wall_time: f64,
    /// The refused step (its index) and its error, with its time.
    pub stopped: Option<(usize, String)>,
}

/// A system's components loaded and wired once, to fly many cases one after the other (the
/// batch mode): the SSP is extracted and every FMU loaded and instantiated once; each flight
/// after the first starts from a reset of every instance (fmi2Reset, fmi3Reset), which brings
/// back the state right after instantiation. Should a reset be refused, the components are
/// loaded again.
pub struct Loaded<'s> {
    system: &'s System,
    units: Vec<Unit>,
    feeds: Vec<Vec<Feed>>,
    read_later: Vec<bool>,
    plans: Vec<Recording>,
    /// The recorded columns: "time", then the outputs (see [`Case::record`]).
    pub columns: Vec<String>,
    /// The instances are as instantiated (no flight since).
    fresh: bool,
}

impl<'s> Loaded<'s> {
    /// Loads every component of `system`, checks the connections and plans the wiring and the
    /// recording of `record` (see [`Case::record`]).
    pub fn new(system: &'s System, record: &[String]) -> Result<Self, String> {
        let mut units = Vec::new();
        for (name, path) in &system.fmu_paths {
            units.push(load(name, path)?);
        }
        let models: Vec<_> = units.iter().map(|u| (u.name.as_str(), &u.md)).collect();
        packager::ssp::check_connections(&system.description.connections, &models)?;
        // Wiring from the SSP, grouped per receiving component and source.
        let mut feeds: Vec<Vec<Feed>> = units.iter().map(|_| Vec::new()).collect();
        for c in &system.description.connections {
            let (from, to) = (
                index(&units, &c.from_element)?,
                index(&units, &c.to_element)?,
            );
            let (from_vr, to_vr) = (
                units[from].vr(&c.from_connector)?,
                units[to].vr(&c.to_connector)?,
            );
            let group = match feeds[to].iter_mut().position(|f| f.from == from) {
                Some(g) => g,
                None => {
                    feeds[to].push(Feed {
                        from,
                        from_vrs: Vec::new(),
                        to_vrs: Vec::new(),
                        buffer: Vec::new(),
                    });
                    feeds[to].len() - 1
                }
            };
            let f = &mut feeds[to][group];
            f.from_vrs.push(from_vr);
            f.to_vrs.push(to_vr);
            f.buffer.push(0.0);
        }
        // Record after the step when a later component reads the outputs in the same round.
        let read_later: Vec<bool> = (0..units.len())
            .map(|i| feeds[i + 1..].iter().flatten().any(|f| f.from == i))
            .collect();
        let (columns, plans) = recordings(&units, record)?;
        Ok(Loaded {
            system,
            units,
            feeds,
            read_later,
            plans,
            columns,
            fresh: true,
        })
    }

    /// Flies one case (its `record` is the one given to [`Loaded::new`]): every row, "time"
    /// then the recorded outputs, goes to `on_row` as it is made; none is kept. A refused step
    /// ends the flight (in [`Flown::stopped`]); an error before the first step is an `Err`.
    pub fn fly(&mut self, case: &Case, on_row: &mut dyn FnMut(&[f64])) -> Result<Flown, String> {
        let stop = check_case(self.system, case)?;
        let h = case.step;
        if !self.fresh {
            let reset: Result<(), String> = self.units.iter_mut().try_for_each(|u| u.reset());
            if reset.is_err() {
                // Fresh instances instead (the FMUs are extracted and loaded again).
                let again = Loaded::new(self.system, &[])?;
                self.units = again.units;
            }
        }
        self.fresh = false;
        let units = &mut self.units;
        // Parameters right after instantiation (the SSP's bindings, then the overrides), as
        // importers commonly do, then initialisation.
        for (comp, described) in units.iter_mut().zip(&self.system.description.components) {
            for p in &described.parameters {
                comp.set_by_name(&p.name, &p.value)?;
            }
        }
        for o in &case.overrides {
            let i = units
                .iter()
                .position(|u| u.name == o.component)
                .ok_or_else(|| {
                    let names: Vec<_> = units.iter().map(|u| u.name.as_str()).collect();
                    format!(
                        "override '{o}': no component '{}' (the system has {})",
                        o.component,
                        names.join(", ")
                    )
                })?;
            units[i].set_by_name(&o.variable, &o.value)?;
        }
        for u in units.iter_mut() {
            u.initialise(0.0)?;
        }
        let width = self.columns.len();
        let steps = (stop / h).round() as usize;
        let mut row = vec![0.0; width];
        let mut stopped = None;
        let mut rows = 0;
        let started = std::time::Instant::now();
        for k in 0..steps {
            if interrupted() {
                return Err(INTERRUPTED_MESSAGE.into());
            }
            let t = k as f64 * h;
            row[0] = t;
            if let Err(e) = exchange_and_step(
                units,
                &mut self.feeds,
                &mut self.plans,
                &self.read_later,
                &mut row,
                t,
                h,
            ) {
                stopped = Some((k, format!("{e} at t = {t}")));
                break;
            }
            on_row(&row);
            rows += 1;
        }
        let wall_time = started.elapsed().as_secs_f64();
        for u in units.iter_mut() {
            u.terminate();
        }
        Ok(Flown {
            rows,
            wall_time,
            stopped,
        })
    }
}

/// One Gauss–Seidel round at t: each component in order takes its inputs, then steps and
/// records its outputs into `row` (after the step when a later component reads them).
fn exchange_and_step(
    units: &mut [Unit],
    feeds: &mut [Vec<Feed>],
    plans: &mut [Recording],
    read_later: &[bool],
    row: &mut [f64],
    t: f64,
    h: f64,
) -> Result<(), String> {
    for i in 0..units.len() {
        for f in feeds[i].iter_mut() {
            units[f.from].get_reals(&f.from_vrs, &mut f.buffer)?;
        }
        let u = &mut units[i];
        for f in &feeds[i] {
            u.set_reals(&f.to_vrs, &f.buffer)?;
        }
        if read_later[i] {
            u.do_step(t, h)?;
            plans[i].record(u, row)?;
        } else {
            plans[i].record(u, row)?;
            u.do_step(t, h)?;
        }
    }
    Ok(())
}

/// Recorded Real inputs: a CSV with `time` first, then one column per input, on the
/// communication grid.
pub struct InputTable {
    pub names: Vec<String>,
    /// (time, values) rows, times increasing.
    pub rows: Vec<(f64, Vec<f64>)>,
}

impl InputTable {
    pub fn read(path: &Path) -> Result<Self, String> {
        let text = std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
        let err = |line: usize, what: String| format!("{}:{line}: {what}", path.display());
        let mut lines = text
            .lines()
            .enumerate()
            .filter(|(_, l)| !l.trim().is_empty());
        let (_, header) = lines.next().ok_or_else(|| err(1, "empty file".into()))?;
        let mut names = header
            .split(',')
            .map(|n| n.trim().trim_matches('"').to_string());
        if names.next().as_deref() != Some("time") {
            return Err(err(1, "the first column must be 'time'".into()));
        }
        let names: Vec<String> = names.collect();
        let mut rows: Vec<(f64, Vec<f64>)> = Vec::new();
        for (i, line) in lines {
            let cells: Result<Vec<f64>, _> = line.split(',').map(|c| c.trim().parse()).collect();
            let cells = cells.map_err(|_| err(i + 1, format!("not a row of numbers: '{line}'")))?;
            if let Some(bad) = cells.iter().find(|c| !c.is_finite()) {
                return Err(err(i + 1, format!("{bad} is not a finite number")));
            }
            if cells.len() != names.len() + 1 {
                return Err(err(
                    i + 1,
                    format!("{} values, the header has {}", cells.len(), names.len() + 1),
                ));
            }
            if rows.last().is_some_and(|(t, _)| cells[0] <= *t) {
                return Err(err(i + 1, format!("time {} does not increase", cells[0])));
            }
            rows.push((cells[0], cells[1..].to_vec()));
        }
        if rows.is_empty() {
            return Err(err(2, "no rows".into()));
        }
        Ok(InputTable { names, rows })
    }

    /// Refuses a table that does not give the inputs from the start time on: before its first
    /// row they would be taken from a later time.
    fn covers(&self, start: f64, tolerance: f64) -> Result<(), String> {
        let first = self.rows[0].0;
        if first > start + tolerance {
            return Err(format!(
                "the input file starts at {first} s, after the start time {start} s"
            ));
        }
        Ok(())
    }

    /// The row in force at `t`: the last one at or before it (inputs are held over a step).
    fn at(&self, t: f64, tolerance: f64) -> &[f64] {
        let n = self.rows.partition_point(|(rt, _)| *rt <= t + tolerance);
        &self.rows[n.saturating_sub(1)].1
    }
}

/// Values (rows times columns) a standalone run holds in memory: 8 bytes each, 800 MB in all.
pub const STANDALONE_CELLS: usize = 100_000_000;

/// The number of steps from 0 to `stop` at `h`, and the tolerance on times: refused unless
/// `stop` is finite, positive and a whole number of steps (the rows end at the stop time).
fn standalone_steps(stop: f64, h: f64) -> Result<(usize, f64), String> {
    if !(stop.is_finite() && stop > 0.0) {
        return Err(format!("stop time must be positive, got {stop}"));
    }
    let tolerance = 1e-9 * h;
    let steps = (stop / h).round();
    if (steps * h - stop).abs() > 1e-9 * stop.max(h) {
        return Err(format!(
            "stop time {stop} s is not a whole number of steps of {h} s"
        ));
    }
    if steps >= STANDALONE_CELLS as f64 {
        return Err(format!(
            "{steps} steps are more than a standalone run records ({STANDALONE_CELLS} values)"
        ));
    }
    Ok((steps as usize, tolerance))
}

/// One FMU on its own, as the FMI cross-check runs it: inputs from `inputs` (held over each
/// step), outputs recorded after initialisation (row 0, at the start time) and after every
/// step (row k at t_k = k·h): the rows fmpy's simulate_fmu gives for the same inputs.
pub fn run_standalone(fmu: &Path, inputs: &InputTable, case: &Case) -> Result<Run, String> {
    if !(case.step.is_finite() && case.step > 0.0) {
        return Err(format!(
            "communication step must be positive, got {}",
            case.step
        ));
    }
    if !case.overrides.is_empty() {
        return Err(
            "parameter overrides are for SSP runs; a standalone run uses start values".into(),
        );
    }
    if !case.record.is_empty() {
        return Err("--record is for SSP runs; a standalone run records every Real output".into());
    }
    let h = case.step;
    let stop = case.stop_time.ok_or("a standalone run needs a stop time")?;
    let (steps, tolerance) = standalone_steps(stop, h)?;
    inputs.covers(0.0, tolerance)?;
    let mut unit = load("model", fmu)?;
    let mut input_vrs = Vec::new();
    for name in &inputs.names {
        let v = unit.variable(name)?;
        if v.causality != Causality::Input || v.var_type() != Some(VarType::Real) {
            return Err(format!(
                "input file column '{name}' is not a Real input of the FMU"
            ));
        }
        input_vrs.push(v.value_reference);
    }
    unit.initialise_with_inputs(0.0, stop, &input_vrs, inputs.at(0.0, tolerance))?;
    let outputs = real_outputs(&unit);
    let out_vrs: Vec<u32> = outputs.iter().map(|v| v.1).collect();
    let width = 1 + out_vrs.len();
    let cells = (steps + 1)
        .checked_mul(width)
        .filter(|&n| n <= STANDALONE_CELLS)
        .ok_or_else(|| {
            format!(
                "{} steps of {width} columns are more than a standalone run records ({STANDALONE_CELLS} values)",
                steps + 1
            )
        })?;
    let mut data = vec![0.0; cells];
    let started = std::time::Instant::now();
    let mut rows = data.chunks_mut(width);
    if let Some(first) = rows.next() {
        unit.get_reals(&out_vrs, &mut first[1..])?;
    }
    for (k, row) in rows.enumerate() {
        let t = k as f64 * h;
        unit.set_reals(&input_vrs, inputs.at(t, tolerance))?;
        unit.do_step(t, h)?;
        row[0] = (k + 1) as f64 * h;
        unit.get_reals(&out_vrs, &mut row[1..])?;
    }
    let wall_time = started.elapsed().as_secs_f64();
    unit.terminate();
    if let Some(i) = data.iter().position(|v| !v.is_finite()) {
        let (row, column) = (i / width, i % width);
        return Err(format!(
            "output '{}' is {} at t = {} s: a result that is not a finite number is refused",
            outputs[column - 1].0,
            data[i],
            data[row * width]
        ));
    }
    let mut columns = vec!["time".to_string()];
    columns.extend(outputs.into_iter().map(|v| v.0));
    Ok(Run {
        columns,
        data,
        wall_time,
        stopped: None,
    })
}

#[cfg(test)]
mod override_grammar {
    use super::Override;

    /// The grammar cases of the table both masters' tests share (tests/python/test_cli.py runs
    /// every case, grammar and system alike, through both command lines).
    #[test]
    fn parse_cases_of_the_shared_table() {
        let text = include_str!("../../../tests/data/override_cases.json");
        let table: serde_json::Value = serde_json::from_str(text).unwrap();
        let mut checked = 0;
        for case in table["cases"].as_array().unwrap() {
            let set = case["set"].as_str().unwrap();
            let parsed = set.parse::<Override>();
            if case["stage"] == "parse" {
                assert_eq!(parsed.unwrap_err(), case["error"].as_str().unwrap());
                checked += 1;
            } else {
                let o = parsed.unwrap();
                assert_eq!(o.to_string(), set, "round trip");
            }
        }
        assert_eq!(checked, 4);
    }
}

#[cfg(test)]
mod standalone_inputs {
    use super::{standalone_steps, InputTable, STANDALONE_CELLS};

    fn table(text: &str) -> Result<InputTable, String> {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("in.csv");
        std::fs::write(&path, text).unwrap();
        InputTable::read(&path)
    }

    #[test]
    fn a_cell_that_is_not_finite_is_refused() {
        for cell in ["nan", "inf", "-inf", "NaN"] {
            let e = table(&format!("time,u\n0,1\n0.001,{cell}\n"))
                .err()
                .unwrap();
            assert!(
                e.contains(":3: ") && e.contains("is not a finite number"),
                "{e}"
            );
        }
        assert!(table("time,u\n0,1\n0.001,2\n").is_ok());
    }

    #[test]
    fn a_table_that_starts_after_the_start_time_is_refused() {
        let t = table("time,u\n0.5,1\n1,2\n").unwrap();
        let e = t.covers(0.0, 1e-12).unwrap_err();
        assert!(e.contains("starts at 0.5 s"), "{e}");
        assert!(table("time,u\n0,1\n").unwrap().covers(0.0, 1e-12).is_ok());
    }

    #[test]
    fn a_stop_time_that_is_not_finite_positive_or_a_whole_number_of_steps_is_refused() {
        for stop in [f64::INFINITY, f64::NAN, -1.0, 0.0] {
            assert!(standalone_steps(stop, 0.001)
                .unwrap_err()
                .contains("must be positive"));
        }
        let e = standalone_steps(0.0015, 0.001).unwrap_err();
        assert!(e.contains("not a whole number of steps"), "{e}");
        // A stop time whose rows could not be held (nor their count multiplied out).
        let e = standalone_steps(1e300, 1.0).unwrap_err();
        assert!(e.contains(&STANDALONE_CELLS.to_string()), "{e}");
        assert_eq!(standalone_steps(93.0, 0.001).unwrap().0, 93_000);
        assert_eq!(standalone_steps(10.0, 0.1).unwrap().0, 100);
    }
}
