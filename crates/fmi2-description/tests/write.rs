//! The writer on a small declared model: start values from a fresh instance, min/max from the
//! declared ranges, ModelStructure from causality and the declared dependencies, a GUID that
//! is the interface hash; and the currency check of a committed file.

use fmi2::{FmuModel, Interface, ModelError};
use fmi2_description::{check_committed, interface_guid, model_description, parse, validate};
use serde::{Deserialize, Serialize};

#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Lag {
    config: LagConfig,
    u: f64,
    y: f64,
}

#[derive(Debug, Clone, Serialize, Deserialize)]
struct LagConfig {
    tau: f64,
    order: i32,
    clamp: bool,
}

struct Range {
    min: f64,
    max: f64,
}

const TAU: Range = Range {
    min: 1e-6,
    max: 100.0,
};

mod iface {
    use super::{Lag, TAU};

    fmi2::declare! {
        /// A first-order lag
        /// y' = (u - y) / tau.
        model Lag("Lag") as s, config s.config, experiment(0.0, 2.5, 0.01);

        /// the input
        VR_U = 1 "u": Real input continuous ["m"] => s.u;
        /// the lagged input
        VR_Y = 2 "y": Real output continuous ["m"] after[VR_TAU, VR_U] => s.y;
        /// time constant & more
        VR_TAU = 3 "tau": Real parameter fixed ["s"] in(TAU) => s.config.tau;
        VR_ORDER = 4 "order": Integer parameter fixed in(1..=2) => s.config.order;
        VR_CLAMP = 5 "clamp": Boolean parameter tunable => s.config.clamp;
    }
}
use iface::*;

impl Interface for Lag {
    const GUID: &'static str = "{00000000-0000-0000-0000-000000000000}";
    const MODEL_IDENTIFIER: &'static str = MODEL_IDENTIFIER;

    fn variables() -> &'static [fmi2::VariableInfo] {
        VARIABLES
    }
    fn get_real(&self, vr: u32) -> Result<f64, ModelError> {
        self.declared_get_real(vr)
    }
    fn set_real(&mut self, vr: u32, v: f64) -> Result<(), ModelError> {
        self.declared_set_real(vr, v)
    }
    fn get_integer(&self, vr: u32) -> Result<i32, ModelError> {
        self.declared_get_integer(vr)
    }
    fn get_boolean(&self, vr: u32) -> Result<bool, ModelError> {
        self.declared_get_boolean(vr)
    }
}

impl FmuModel for Lag {
    fn instantiate(_resources: Option<&std::path::Path>) -> Self {
        Lag {
            config: LagConfig {
                tau: 0.25,
                order: 1,
                clamp: true,
            },
            u: -1.5,
            y: 0.0,
        }
    }
    fn exit_initialization(&mut self) -> Result<(), ModelError> {
        Ok(())
    }
    fn do_step(&mut self, _t: f64, _h: f64) -> Result<(), ModelError> {
        Ok(())
    }
}

#[test]
fn the_description_is_written_from_the_declarations_and_an_instance() {
    let xml = model_description::<Lag>().unwrap();
    let md = parse(&xml).unwrap();
    assert_eq!(validate(&md), Vec::<String>::new());
    assert_eq!(md.guid, interface_guid(&md));
    assert_eq!(md.model_name, "Lag");
    assert_eq!(
        md.description.as_deref(),
        Some("A first-order lag y' = (u - y) / tau.")
    );
    let de = md.default_experiment.unwrap();
    assert_eq!((de.stop_time, de.step_size), (Some(2.5), Some(0.01)));
    let v = &md.model_variables.variables;
    let names: Vec<&str> = v.iter().map(|v| v.name.as_str()).collect();
    assert_eq!(names, ["u", "y", "tau", "order", "clamp"]);
    assert_eq!(v[0].real.as_ref().unwrap().start, Some(-1.5));
    assert_eq!(
        v[1].real.as_ref().unwrap().start,
        None,
        "outputs are calculated"
    );
    let tau = v[2].real.as_ref().unwrap();
    assert_eq!(
        (tau.min, tau.max, tau.start, tau.unit.as_deref()),
        (Some(1e-6), Some(100.0), Some(0.25), Some("s"))
    );
    assert_eq!(v[2].description.as_deref(), Some("time constant & more"));
    let order = v[3].integer.as_ref().unwrap();
    assert_eq!(
        (order.min, order.max, order.start),
        (Some(1), Some(2), Some(1))
    );
    assert_eq!(v[4].boolean.as_ref().unwrap().start, Some(true));
    let unit_definitions = md.unit_definitions.unwrap();
    let units: Vec<&str> = unit_definitions
        .units
        .iter()
        .map(|u| u.name.as_str())
        .collect();
    assert_eq!(units, ["m", "s"], "the units the variables use, no others");
    let outputs = md.model_structure.outputs.unwrap();
    assert_eq!(outputs.indices(), [2]);
    assert_eq!(outputs.unknowns[0].dependencies.as_deref(), Some(""));
    let initial = md.model_structure.initial_unknowns.unwrap();
    assert_eq!(initial.indices(), [2]);
    assert_eq!(initial.unknowns[0].dependencies.as_deref(), Some("1 3"));
}

#[test]
fn a_stale_committed_description_fails_naming_the_command() {
    let dir = std::env::temp_dir().join(format!("fmi2-write-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("Lag.xml");
    let fresh = model_description::<Lag>().unwrap();
    std::fs::write(&path, &fresh).unwrap();
    assert_eq!(check_committed::<Lag>(&path), Ok(()));
    std::fs::write(&path, fresh.replace("\"the input\"", "\"an input\"")).unwrap();
    let err = check_committed::<Lag>(&path).unwrap_err();
    assert!(
        err.contains("WRITE_MODEL_DESCRIPTIONS=1 cargo test"),
        "{err}"
    );
    assert!(err.contains("an input"), "{err}");
    std::fs::remove_dir_all(&dir).unwrap();
}
