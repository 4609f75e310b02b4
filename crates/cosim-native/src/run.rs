//! What to run ([`Case`]), what a run records ([`Run`]), and one run of a whole SSP.

use crate::recording::Recording;
use crate::Error;
use crate::{Loaded, Override, System, Unit};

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

pub(crate) fn index(units: &[Unit], name: &str) -> Result<usize, String> {
    units
        .iter()
        .position(|u| u.name == name)
        .ok_or_else(|| format!("no component '{name}'"))
}

/// The Real connections into one component: source component, its VRs, and the target VRs.
pub(crate) struct Feed {
    pub(crate) from: usize,
    pub(crate) from_vrs: Vec<u32>,
    pub(crate) to_vrs: Vec<u32>,
    pub(crate) buffer: Vec<f64>,
}

/// Runs any SSP: every component of the SSD, Gauss–Seidel in the SSD's component order. At
/// t_k = k·h each component in turn takes its inputs from the outputs of their sources as they
/// are at that moment, then steps [t_k, t_k + h). Row k records each component's outputs as the
/// round exchanged them: after its step when a component later in the order reads them, before
/// it otherwise (for the paper's system: the plant's state at t_k and the controller's command
/// for [t_k, t_k + h)).
pub fn run(system: &System, case: &Case) -> Result<Run, Error> {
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
pub(crate) fn check_case(system: &System, case: &Case) -> Result<f64, String> {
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

/// One Gauss–Seidel round at t: each component in order takes its inputs, then steps and
/// records its outputs into `row` (after the step when a later component reads them).
pub(crate) fn exchange_and_step(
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
