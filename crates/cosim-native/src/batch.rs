//! Batch mode: a system loaded and wired once, flown for many cases one after the other.

use crate::recording::{recordings, Recording};
use crate::run::{check_case, exchange_and_step, index, Feed};
use crate::{interrupted, load, Case, Error, System, Unit};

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
    pub(crate) system: &'s System,
    pub(crate) units: Vec<Unit>,
    pub(crate) feeds: Vec<Vec<Feed>>,
    pub(crate) read_later: Vec<bool>,
    pub(crate) plans: Vec<Recording>,
    /// The recorded columns: "time", then the outputs (see [`Case::record`]).
    pub columns: Vec<String>,
    /// The instances are as instantiated (no flight since).
    pub(crate) fresh: bool,
}

impl<'s> Loaded<'s> {
    /// Loads every component of `system`, checks the connections and plans the wiring and the
    /// recording of `record` (see [`Case::record`]).
    pub fn new(system: &'s System, record: &[String]) -> Result<Self, Error> {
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
    pub fn fly(&mut self, case: &Case, on_row: &mut dyn FnMut(&[f64])) -> Result<Flown, Error> {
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
                return Err(Error::Interrupted);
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
