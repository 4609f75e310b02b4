//! One 1 ms communication step of each packaged FMU through the C ABI: set every Real input,
//! fmi2DoStep, get every Real output (targets: ≤ 2 µs each, README.md).

use cosim_native::{load, Unit};
use criterion::{black_box, criterion_group, criterion_main, Criterion};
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

fn bench_unit(c: &mut Criterion, label: &str, mut unit: Unit, inputs: Vec<f64>) {
    unit.initialise(0.0).unwrap();
    let vin = real_vrs(&unit, Causality::Input);
    let vout = real_vrs(&unit, Causality::Output);
    assert_eq!(vin.len(), inputs.len());
    let mut out = vec![0.0; vout.len()];
    let h = 1e-3;
    let mut k = 0u64;
    c.bench_function(label, |b| {
        b.iter(|| {
            unit.set_reals(&vin, &inputs).unwrap();
            unit.do_step(k as f64 * h, h).unwrap();
            unit.get_reals(&vout, &mut out).unwrap();
            k += 1;
            black_box(out[0])
        })
    });
}

fn controller(c: &mut Criterion) {
    let mut unit = load("controller", &fmu("MixingAdaptiveController.fmu")).unwrap();
    unit.set_by_name("trajectory", "1").unwrap(); // the built-in square: the mixing does real work
    let mut inputs = vec![0.0; 20];
    inputs[0] = -0.5;
    inputs[1] = -0.5;
    inputs[2] = 0.45;
    bench_unit(
        c,
        "controller FMU: set 20 inputs + fmi2DoStep(1 ms) + get 32 outputs",
        unit,
        inputs,
    );
}

fn plant(c: &mut Criterion) {
    let unit = load("plant", &fmu("QuadrotorPlant.fmu")).unwrap();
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
    bench_unit(
        c,
        "plant FMU: set 7 inputs + fmi2DoStep(1 ms) + get 16 outputs",
        unit,
        inputs,
    );
}

criterion_group!(benches, controller, plant);
criterion_main!(benches);
