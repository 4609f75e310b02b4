//! One 1 ms communication step of each packaged FMU through the C ABI: set every Real input,
//! doStep, get every Real output (targets: ≤ 2 µs each, README.md), through FMI 2.0
//! (`<Model>.fmu`) and, beside it, FMI 3.0 (`<Model>-fmi3.fmu`, the same binary): the 3.0 step
//! is held to within 10 % of the 2.0 one (docs/src/performance.md).
//!
//! With `FMU_STEP_CALLS=<n>` it runs `n` steps of each case (of the one `FMU_STEP_CASE` names,
//! e.g. `controller 3.0`) without criterion, for an instruction count under callgrind
//! (`benches/fmi3_vs_fmi2.sh`): the same count whatever else the machine runs.

use cosim_native::{load, Unit};
use criterion::{black_box, Criterion};
use fmi2_description::model::{Causality, VarType};
use std::path::PathBuf;

fn fmu(name: &str) -> PathBuf {
    let p = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../dist")
        .join(name);
    assert!(
        p.exists(),
        "{} missing: run packaging/build_fmus.sh",
        p.display()
    );
    p
}

fn real_vrs(u: &Unit, causality: Causality) -> Vec<u32> {
    u.md.model_variables
        .variables
        .iter()
        .filter(|v| v.causality == causality && v.var_type() == Some(VarType::Real))
        .map(|v| v.value_reference)
        .collect()
}

/// One initialised FMU and the step the benchmark times.
struct Case {
    label: String,
    unit: Unit,
    vin: Vec<u32>,
    vout: Vec<u32>,
    inputs: Vec<f64>,
    out: Vec<f64>,
    k: u64,
}

impl Case {
    fn new(label: String, mut unit: Unit, inputs: Vec<f64>) -> Case {
        unit.initialise(0.0).unwrap();
        let vin = real_vrs(&unit, Causality::Input);
        let vout = real_vrs(&unit, Causality::Output);
        assert_eq!(vin.len(), inputs.len());
        Case {
            label,
            out: vec![0.0; vout.len()],
            unit,
            vin,
            vout,
            inputs,
            k: 0,
        }
    }

    /// Set the inputs, one 1 ms step, get the outputs.
    fn step(&mut self) -> f64 {
        let h = 1e-3;
        self.unit.set_reals(&self.vin, &self.inputs).unwrap();
        self.unit.do_step(self.k as f64 * h, h).unwrap();
        self.unit.get_reals(&self.vout, &mut self.out).unwrap();
        self.k += 1;
        self.out[0]
    }
}

/// The FMU file of `model` in `standard` ("2.0" or "3.0").
fn file(model: &str, standard: &str) -> String {
    match standard {
        "3.0" => format!("{model}-fmi3.fmu"),
        _ => format!("{model}.fmu"),
    }
}

fn do_step(standard: &str) -> &'static str {
    if standard == "3.0" {
        "fmi3DoStep"
    } else {
        "fmi2DoStep"
    }
}

fn controller(standard: &str) -> Case {
    let file = file("MixingAdaptiveController", standard);
    let mut unit = load("controller", &fmu(&file)).unwrap();
    unit.set_by_name("trajectory", "1").unwrap(); // the built-in square: the mixing does real work
    let mut inputs = vec![0.0; 20];
    inputs[0] = -0.5;
    inputs[1] = -0.5;
    inputs[2] = 0.45;
    let step = do_step(standard);
    let label = format!("controller FMU: set 20 inputs + {step}(1 ms) + get 32 outputs");
    Case::new(label, unit, inputs)
}

fn plant(standard: &str) -> Case {
    let unit = load("plant", &fmu(&file("QuadrotorPlant", standard))).unwrap();
    // Hover PWM on u1..u4, still air on wind_x..wind_z.
    let inputs = unit
        .md
        .model_variables
        .variables
        .iter()
        .filter(|v| v.causality == Causality::Input && v.var_type() == Some(VarType::Real))
        .map(|v| {
            if v.name.starts_with('u') {
                0.0286125
            } else {
                0.0
            }
        })
        .collect();
    let step = do_step(standard);
    let label = format!("plant FMU: set 7 inputs + {step}(1 ms) + get 16 outputs");
    Case::new(label, unit, inputs)
}

/// Loads and initialises one model's case in a standard.
type Maker = fn(&str) -> Case;

/// Every case, or the one `only` names (`<model> <standard>`), each FMU loaded only if chosen.
fn cases(only: Option<&str>) -> Vec<Case> {
    let makers: [(&str, Maker); 2] = [("controller", controller), ("plant", plant)];
    let mut cases = Vec::new();
    for (model, make) in makers {
        for standard in ["2.0", "3.0"] {
            if only.is_none_or(|o| o == format!("{model} {standard}")) {
                cases.push(make(standard));
            }
        }
    }
    assert!(!cases.is_empty(), "FMU_STEP_CASE={only:?} names no case");
    cases
}

fn main() {
    if let Ok(n) = std::env::var("FMU_STEP_CALLS") {
        let n: u64 = n.parse().expect("FMU_STEP_CALLS is a number of steps");
        let only = std::env::var("FMU_STEP_CASE").ok();
        for mut case in cases(only.as_deref()) {
            for _ in 0..n {
                black_box(case.step());
            }
            println!("{}: {n} steps", case.label);
        }
        return;
    }
    let mut c = Criterion::default().configure_from_args();
    for mut case in cases(None) {
        let label = case.label.clone();
        c.bench_function(&label, |b| b.iter(|| black_box(case.step())));
    }
    c.final_summary();
}
