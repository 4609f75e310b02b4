//! A controller FMU (FMI 2.0 co-simulation) as the tick's controller: loaded, checked against
//! the [`CONTRACT`], parameterised and initialised before the loop starts; then one
//! set-inputs / `fmi2DoStep` / get-outputs per period, into buffers sized at load.
//!
//! Per period the importer (the `fmi` crate) calls straight into the FMU's C functions with
//! the slices it is given: it allocates nothing, except that an FMU's log message (only a
//! failing or warning call logs) is formatted into a `String` by its logger callback. What
//! the FMU itself does inside `fmi2DoStep` (allocate, lock, block) the adapter cannot see:
//! the step's CPU time is measured against the budget every period, and before arming.

use crate::contract::{Direction, Field, Kind, Row, CONTRACT};
use crate::declared_units::DeclaredUnits;
use cosim_native::Unit;
use fmi2_description::model::{Causality, ScalarVariable, VarType};
use mac_adapter_core::config::{AdapterConfig, FieldError, FmuSection, ParameterValue};
use mac_adapter_core::controller::FlightController;
use mixing_adaptive::{ControllerOutput, Measurements, References};
use std::path::Path;

/// The clock a step is timed on, named in messages: the thread's CPU time, in real time and in
/// lockstep alike. It counts the FMU's own work (a step that computes or spins), which a
/// scheduler's preemption of a shared machine does not add to; a loop that the machine holds up
/// is late as the linked core's is, and the loop's own lateness and staleness rules judge that.
const STEP_CLOCK: &str = "the thread's CPU time";

/// Now on the step clock ([`STEP_CLOCK`]), ns (one system call).
fn thread_cpu_ns() -> u128 {
    let mut t = libc::timespec {
        tv_sec: 0,
        tv_nsec: 0,
    };
    // SAFETY: a valid clock id and a pointer to a live timespec.
    unsafe { libc::clock_gettime(libc::CLOCK_THREAD_CPUTIME_ID, &mut t) };
    t.tv_sec as u128 * 1_000_000_000 + t.tv_nsec as u128
}

/// The measurements and references of a vehicle at rest at the hold point: what the steps
/// timed before arming (and the isolation benchmark) fly.
pub fn at_the_hold_point(cfg: &AdapterConfig) -> (Measurements, References) {
    let h = cfg.reference;
    let m = Measurements {
        x: h.x,
        y: h.y,
        z: h.z,
        psi: h.psi,
        ..Measurements::default()
    };
    let r = References {
        x: h.x,
        y: h.y,
        z: h.z,
        psi: h.psi,
        ..References::default()
    };
    (m, r)
}

/// Steps timed on a scratch instance before arming, for the p99.
pub const TIMING_STEPS: usize = 2000;

/// The most mixing weights the log can take.
const MAX_BETA: usize = 16;

/// Where an output's value goes.
#[derive(Debug, Clone, Copy)]
struct OutSlot {
    field: Field,
    /// The index of a weight (`beta_*[index + 1]`).
    index: usize,
}

/// The contract looked up in one FMU: value references, in the buffers' order.
#[derive(Debug, Clone)]
pub struct Mapping {
    input_vrs: Vec<u32>,
    input_fields: Vec<Field>,
    output_vrs: Vec<u32>,
    output_slots: Vec<OutSlot>,
    saturated_vr: u32,
    /// `beta_pitch[i]` the FMU has (the log's candidate columns).
    candidates: usize,
}

fn variable<'a>(unit: &'a Unit, name: &str) -> Option<&'a ScalarVariable> {
    unit.md
        .model_variables
        .variables
        .iter()
        .find(|v| v.name == name)
}

/// Checks one contract variable: `Ok(None)` an optional one the FMU lacks.
fn check(unit: &Unit, units: &DeclaredUnits, name: &str, row: &Row) -> Result<Option<u32>, String> {
    let Some(v) = variable(unit, name) else {
        if row.required {
            return Err(format!(
                "{name}: the FMU has no variable {name} (the contract's {} {name} is required)",
                match row.direction {
                    Direction::Input => "input",
                    Direction::Output => "output",
                }
            ));
        }
        return Ok(None);
    };
    let (want, causality) = match row.direction {
        Direction::Input => (Causality::Input, "input"),
        Direction::Output => (Causality::Output, "output"),
    };
    if v.causality != want {
        return Err(format!(
            "{name}: causality {:?}, the contract needs {causality}",
            v.causality
        ));
    }
    let ty = match row.kind {
        Kind::Real => VarType::Real,
        Kind::Boolean => VarType::Boolean,
    };
    if v.var_type() != Some(ty) {
        return Err(format!(
            "{name}: type {:?}, the contract needs {:?}",
            v.var_type(),
            row.kind
        ));
    }
    if let Some(u) = row.unit {
        let declared = units.get(name);
        if declared != Some(u) {
            return Err(format!(
                "{name}: unit {}, the contract needs \"{u}\"",
                declared.map_or("none".into(), |d| format!("\"{d}\""))
            ));
        }
    }
    Ok(Some(v.value_reference))
}

impl Mapping {
    /// Reads the [`CONTRACT`] against `unit`'s model description and its declared `units`.
    /// `Err` names the variable.
    pub fn new(unit: &Unit, units: &DeclaredUnits) -> Result<Mapping, String> {
        let mut m = Mapping {
            input_vrs: Vec::new(),
            input_fields: Vec::new(),
            output_vrs: Vec::new(),
            output_slots: Vec::new(),
            saturated_vr: 0,
            candidates: 0,
        };
        for row in &CONTRACT {
            match row.field {
                Field::BetaPitch | Field::BetaRoll => {
                    let mut n = 0;
                    for i in 0..MAX_BETA {
                        let name = format!("{}[{}]", row.name, i + 1);
                        let Some(vr) = check(unit, units, &name, row)? else {
                            break;
                        };
                        m.output_vrs.push(vr);
                        m.output_slots.push(OutSlot {
                            field: row.field,
                            index: i,
                        });
                        n += 1;
                    }
                    if row.field == Field::BetaPitch {
                        m.candidates = n;
                    } else if n != m.candidates {
                        return Err(format!(
                            "beta_roll: {n} weights, beta_pitch has {}",
                            m.candidates
                        ));
                    }
                }
                _ => {
                    let Some(vr) = check(unit, units, row.name, row)? else {
                        continue;
                    };
                    match (row.direction, row.field) {
                        (Direction::Input, f) => {
                            m.input_vrs.push(vr);
                            m.input_fields.push(f);
                        }
                        (Direction::Output, Field::Saturated) => m.saturated_vr = vr,
                        (Direction::Output, f) => {
                            m.output_vrs.push(vr);
                            m.output_slots.push(OutSlot { field: f, index: 0 });
                        }
                    }
                }
            }
        }
        Ok(m)
    }
}

/// The FMU's variable that reports the delay margin its design stands, s.
pub const MARGIN_VARIABLE: &str = "delay_margin";

/// The most command delay the FMU's design stands, in samples: the FMU's own
/// [`MARGIN_VARIABLE`] when it has one (the packaged FMU reports the linked core's margin),
/// else `[controller] delay_margin`, else the delay it is designed for and no more.
fn margin_samples(unit: &mut Unit, setup: &Setup) -> Result<usize, FieldError> {
    let s = &setup.section;
    let ts = setup.ts;
    let in_samples = |seconds: f64| (seconds / ts + 1e-9).floor() as usize;
    let Some(v) = variable(unit, MARGIN_VARIABLE) else {
        let Some(seconds) = s.delay_margin else {
            return Ok(setup.delay_samples);
        };
        let samples = in_samples(seconds);
        if samples < setup.delay_samples {
            return Err(FieldError::new(
                "controller.delay_margin",
                format!(
                    "{seconds} s ({samples} samples) is shorter than the command delay the FMU \
                     is designed for ({} samples, {:.4} s): a design stands at least its own \
                     delay",
                    setup.delay_samples,
                    setup.delay_samples as f64 * ts
                ),
            ));
        }
        return Ok(samples);
    };
    let field = |m: String| FieldError::new("controller.fmu", format!("{MARGIN_VARIABLE}: {m}"));
    let readable = matches!(
        v.causality,
        Causality::CalculatedParameter | Causality::Output
    );
    if !readable || v.var_type() != Some(VarType::Real) {
        return Err(field(format!(
            "{:?} {:?}, the adapter reads a Real calculated parameter or output (s)",
            v.var_type(),
            v.causality
        )));
    }
    let vr = v.value_reference;
    let mut value = [0.0];
    unit.get_reals(&[vr], &mut value).map_err(field)?;
    let seconds = value[0];
    if !(seconds.is_finite() && seconds >= 0.0) {
        return Err(field(format!("{seconds} is not a delay in seconds")));
    }
    if let Some(given) = s.delay_margin {
        return Err(FieldError::new(
            "controller.delay_margin",
            format!(
                "{given} s: the FMU reports the margin its design stands ({MARGIN_VARIABLE} = \
                 {seconds} s), the file may not give another"
            ),
        ));
    }
    Ok(in_samples(seconds))
}

/// What the adapter sets on the FMU besides `[controller.parameters]`.
#[derive(Debug, Clone)]
struct Setup {
    section: FmuSection,
    ts: f64,
    delay_samples: usize,
}

/// A loaded, initialised controller FMU and its buffers.
pub struct FmuController {
    unit: Unit,
    map: Mapping,
    inputs: Vec<f64>,
    outputs: Vec<f64>,
    output: ControllerOutput,
    /// Communication steps done (the FMU's grid is k·Ts).
    k: u64,
    /// The controller's time, summed as the linked core sums it (the square is sampled at it).
    time: f64,
    budget_ns: u128,
    pwm_limits: (f64, f64),
    /// The step times measured before arming: p99, s.
    pub step_p99_s: f64,
    /// The most command delay the design stands, samples ([`margin_samples`]).
    margin_samples: usize,
    fault: String,
    setup: Setup,
}

fn parameter_text(v: ParameterValue) -> String {
    match v {
        ParameterValue::Real(x) => format!("{x:?}"),
        ParameterValue::Integer(i) => i.to_string(),
        ParameterValue::Boolean(b) => b.to_string(),
    }
}

/// Sets `name` if the FMU has it (the adapter-owned parameters a foreign FMU may lack).
fn set_if_present(unit: &mut Unit, name: &str, text: &str) -> Result<(), String> {
    if variable(unit, name).is_some() {
        unit.set_by_name(name, text)?;
    }
    Ok(())
}

/// Loads, checks and initialises one instance. `Err`: the refusal, naming its field.
fn instantiate(setup: &Setup) -> Result<(Unit, Mapping), FieldError> {
    let s = &setup.section;
    let field = |f: &str, m: String| FieldError::new(f, m);
    let mut unit = cosim_native::load("controller", &s.path)
        .map_err(|e| field("controller.fmu", e.to_string()))?;
    let in_file = |e: String| field("controller.fmu", format!("{}: {e}", s.path.display()));
    let units = DeclaredUnits::of(&unit, &s.path).map_err(in_file)?;
    let map = Mapping::new(&unit, &units).map_err(in_file)?;
    let ts = setup.ts;
    let owned = [
        ("sample_period", format!("{ts:?}")),
        (
            "command_delay",
            format!("{:?}", setup.delay_samples as f64 * ts),
        ),
        ("trajectory", "0".to_string()),
    ];
    for (name, text) in &owned {
        set_if_present(&mut unit, name, text)
            .map_err(|e| field("controller.fmu", format!("{name}: {e}")))?;
    }
    for (name, v) in &s.parameters {
        unit.set_by_name(name, &parameter_text(*v))
            .map_err(|e| field(&format!("controller.parameters.{name}"), e))?;
    }
    unit.initialise(0.0)
        .map_err(|e| field("controller.parameters", e))?;
    Ok((unit, map))
}

/// The text of a panic payload (the importer's message).
fn panic_text(payload: &(dyn std::any::Any + Send)) -> String {
    payload
        .downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| payload.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "a non-text panic".into())
}

impl FmuController {
    /// Loads the FMU of `cfg.fmu` for the design delay `delay_samples`, times
    /// [`TIMING_STEPS`] steps on a scratch instance (refused when their p99 is over the
    /// budget), and instantiates the one that flies. All of it before the loop starts. An
    /// FMU that makes the importer panic (a status it does not know) is refused like any other.
    pub fn load(cfg: &AdapterConfig, delay_samples: usize) -> Result<Self, FieldError> {
        std::panic::catch_unwind(|| Self::load_unguarded(cfg, delay_samples)).unwrap_or_else(
            |payload| {
                let what = panic_text(payload.as_ref());
                Err(FieldError::new(
                    "controller.fmu",
                    format!(
                        "the FMU made the importer panic before arming ({what}): it answered \
                         a status the standard does not allow there, such as fmi2Pending"
                    ),
                ))
            },
        )
    }

    fn load_unguarded(cfg: &AdapterConfig, delay_samples: usize) -> Result<Self, FieldError> {
        let Some(section) = cfg.fmu.clone() else {
            return Err(FieldError::new(
                "controller.fmu",
                "is required by this runner",
            ));
        };
        let ts = cfg.sample_period();
        let setup = Setup {
            section,
            ts,
            delay_samples,
        };
        let budget_ns = (setup.section.step_budget * ts * 1e9) as u128;
        let mut c = FmuController::from_setup(setup, cfg)?;
        c.budget_ns = budget_ns;
        let p99 = c.time_steps(cfg)?;
        let steps = c.k;
        let budget_s = budget_ns as f64 * 1e-9;
        if p99 > budget_s {
            return Err(FieldError::new(
                "controller.fmu_step_budget",
                format!(
                    "the FMU's step takes {:.1} µs ({}, p99 of {steps} steps before arming), \
                     over the budget of {:.1} µs ({} of the {:.1} µs period)",
                    1e6 * p99,
                    STEP_CLOCK,
                    1e6 * budget_s,
                    c.setup.section.step_budget,
                    1e6 * ts
                ),
            ));
        }
        // The timed instance has a history: the one that flies starts afresh.
        let mut flying = FmuController::from_setup(c.setup.clone(), cfg)?;
        flying.budget_ns = budget_ns;
        flying.step_p99_s = p99;
        Ok(flying)
    }

    fn from_setup(setup: Setup, cfg: &AdapterConfig) -> Result<Self, FieldError> {
        let (mut unit, map) = instantiate(&setup)?;
        let margin_samples = margin_samples(&mut unit, &setup)?;
        let mut output = ControllerOutput::default();
        let nan = f64::NAN;
        output.alpha_hat_pitch = nan;
        output.alpha_hat_roll = nan;
        output.theta_ref = nan;
        output.phi_ref = nan;
        output.u_theta = nan;
        output.u_phi = nan;
        output.u_z = nan;
        output.u_psi = nan;
        let mut c = FmuController {
            inputs: vec![0.0; map.input_vrs.len()],
            outputs: vec![0.0; map.output_vrs.len()],
            unit,
            map,
            output,
            k: 0,
            time: 0.0,
            budget_ns: u128::MAX,
            pwm_limits: (cfg.controller.pwm_min, cfg.controller.pwm_max),
            step_p99_s: 0.0,
            margin_samples,
            fault: String::new(),
            setup,
        };
        // What the FMU gives after initialisation is the output before its first step.
        c.read_outputs()
            .map_err(|e| FieldError::new("controller.fmu", format!("after initialisation: {e}")))?;
        Ok(c)
    }

    /// The p99 of [`TIMING_STEPS`] steps at the hold point, at rest, s.
    fn time_steps(&mut self, cfg: &AdapterConfig) -> Result<f64, FieldError> {
        let (m, r) = at_the_hold_point(cfg);
        let mut times = Vec::with_capacity(TIMING_STEPS);
        let budget = self.budget_ns as f64 * 1e-9;
        let mut over = 0;
        for _ in 0..TIMING_STEPS {
            let start = thread_cpu_ns();
            if let Err(e) = self.exchange(&m, &r) {
                return Err(FieldError::new(
                    "controller.fmu",
                    format!("a step before arming failed: {e}"),
                ));
            }
            let took = (thread_cpu_ns() - start) as f64 * 1e-9;
            times.push(took);
            over += usize::from(took > budget);
            if over > TIMING_STEPS / 100 {
                // The p99 is over the budget already: the rest would only take longer.
                break;
            }
        }
        times.sort_by(f64::total_cmp);
        Ok(times[(times.len() * 99) / 100])
    }

    /// Inputs in, one doStep, outputs out, into `self.output` (no allocation unless it fails).
    fn exchange(&mut self, m: &Measurements, r: &References) -> Result<(), String> {
        let meas = m.to_array();
        let refs = [r.x, r.y, r.z, r.psi, r.vx, r.vy, r.ax, r.ay];
        for (v, f) in self.inputs.iter_mut().zip(&self.map.input_fields) {
            *v = match *f {
                Field::Measured(i) => meas[i],
                Field::Reference(i) => refs[i],
                _ => unreachable!("the mapping's inputs are measurements and references"),
            };
        }
        let ts = self.setup.ts;
        self.unit.set_reals(&self.map.input_vrs, &self.inputs)?;
        self.unit.do_step(self.k as f64 * ts, ts)?;
        self.k += 1;
        self.time += ts;
        self.read_outputs()
    }

    /// The FMU's outputs into `self.output` (an output it lacks stays NaN).
    fn read_outputs(&mut self) -> Result<(), String> {
        self.unit
            .get_reals(&self.map.output_vrs, &mut self.outputs)?;
        let mut sat = [0i32];
        self.unit.get_booleans(&[self.map.saturated_vr], &mut sat)?;
        let o = &mut self.output;
        o.saturated = sat[0] != 0;
        for (v, s) in self.outputs.iter().zip(&self.map.output_slots) {
            if !v.is_finite() {
                let name = CONTRACT
                    .iter()
                    .find(|row| row.field == s.field)
                    .map_or("an output", |row| row.name);
                return Err(format!("the FMU's output {name} is {v} (not finite)"));
            }
            match s.field {
                Field::Pwm(i) => o.pwm[i] = *v,
                Field::AlphaHatPitch => o.alpha_hat_pitch = *v,
                Field::AlphaHatRoll => o.alpha_hat_roll = *v,
                Field::ThetaRef => o.theta_ref = *v,
                Field::PhiRef => o.phi_ref = *v,
                Field::UTheta => o.u_theta = *v,
                Field::UPhi => o.u_phi = *v,
                Field::UZ => o.u_z = *v,
                Field::UPsi => o.u_psi = *v,
                Field::BetaPitch => o.beta_pitch[s.index] = *v,
                Field::BetaRoll => o.beta_roll[s.index] = *v,
                _ => {}
            }
        }
        Ok(())
    }

    /// The FMU's file.
    pub fn path(&self) -> &Path {
        &self.setup.section.path
    }
}

impl FlightController for FmuController {
    fn step(
        &mut self,
        measured: &Measurements,
        given: &References,
        collective: Option<f64>,
    ) -> Result<&ControllerOutput, &str> {
        if !self.fault.is_empty() {
            return Err(&self.fault);
        }
        let start = thread_cpu_ns();
        // The importer panics on a status it does not know (fmi2Pending from a synchronous
        // doStep): that is this FMU failing, a failsafe like any other, not the end of the
        // process. Nothing is allocated unless it panics.
        let r = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
            self.exchange(measured, given)
        }))
        .unwrap_or_else(|payload| {
            let what = panic_text(payload.as_ref());
            Err(format!(
                "the FMU's step panicked in the importer ({what}): it answered a status \
                 the standard does not allow there, such as fmi2Pending"
            ))
        });
        let took = thread_cpu_ns() - start;
        match r {
            Err(e) => self.fault = e,
            Ok(()) if took > self.budget_ns => {
                self.fault = format!(
                    "the FMU's step took {:.1} µs ({}), over the budget of {:.1} µs",
                    took as f64 * 1e-3,
                    STEP_CLOCK,
                    self.budget_ns as f64 * 1e-3
                )
            }
            Ok(()) => {}
        }
        if !self.fault.is_empty() {
            return Err(&self.fault);
        }
        if let Some(u_z) = collective {
            // The descent's collective replaces the FMU's: the four PWMs move by the
            // difference of the collectives (eq. 5), within the PWM limits. The FMU's own
            // delay line and actuator model do not learn of it.
            let o = &mut self.output;
            let mean = 0.25 * o.pwm.iter().sum::<f64>();
            let (lo, hi) = self.pwm_limits;
            for p in &mut o.pwm {
                *p = (*p + u_z - mean).clamp(lo, hi);
            }
        }
        Ok(&self.output)
    }

    fn output(&self) -> &ControllerOutput {
        &self.output
    }

    fn time(&self) -> f64 {
        self.time
    }

    fn delay_samples(&self) -> usize {
        self.setup.delay_samples
    }

    /// What the FMU reports (its [`MARGIN_VARIABLE`]), or the file's `[controller]
    /// delay_margin`, or its own delay: read once per instance, at its initialisation.
    fn delay_margin_samples(&self, _scan: usize) -> usize {
        self.margin_samples
    }

    fn candidates(&self) -> usize {
        self.map.candidates
    }

    /// Instantiates the FMU anew with `command_delay` = `delay_samples` samples (before the
    /// first arm only: the archive is extracted again).
    fn redesign(&mut self, cfg: &AdapterConfig, delay_samples: usize) -> Result<(), String> {
        let setup = Setup {
            delay_samples,
            ..self.setup.clone()
        };
        let budget = self.budget_ns;
        let p99 = self.step_p99_s;
        *self = FmuController::from_setup(setup, cfg).map_err(|e| e.to_string())?;
        self.budget_ns = budget;
        self.step_p99_s = p99;
        Ok(())
    }
}
