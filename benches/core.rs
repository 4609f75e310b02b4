//! Criterion benchmarks for the core's hot paths (targets in README.md).

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use mixing_adaptive::closed_loop::{run_with, ClosedLoopConfig};
use mixing_adaptive::config::ReferenceSource;
use mixing_adaptive::{Controller, ControllerConfig, Measurements, Plant, PlantConfig, References};

fn controller_sample(c: &mut Criterion) {
    let cfg = ControllerConfig {
        reference: ReferenceSource::PaperSquare,
        ..Default::default()
    };
    let mut controller = Controller::new(&cfg).unwrap();
    // A moving, excited measurement so the estimators and all 7 bumps do real work.
    let mut k = 0u64;
    c.bench_function(
        "controller sample (4 axes, 2 estimators, 7 candidates)",
        |b| {
            b.iter(|| {
                k += 1;
                let s = (k % 1000) as f64 * 1e-3;
                let m = Measurements {
                    x: -0.5 + 0.01 * s,
                    y: -0.5,
                    z: 0.45,
                    theta: 0.01 * s,
                    phi: -0.01 * s,
                    theta_dot: 0.02 * (s - 0.5),
                    phi_dot: -0.02 * (s - 0.5),
                    ..Default::default()
                };
                black_box(controller.step(black_box(&m), &References::default()).pwm)
            })
        },
    );
}

fn plant_step(c: &mut Criterion) {
    let mut plant = Plant::new(&PlantConfig::default()).unwrap();
    let u = [0.0287, 0.0285, 0.0286, 0.0286];
    c.bench_function("plant RK4 step (0.5 ms)", |b| {
        b.iter(|| {
            plant.step(black_box(&u), 5e-4);
            black_box(plant.measurements().z)
        })
    });
}

fn experiment(c: &mut Criterion) {
    let cfg = ClosedLoopConfig::default();
    let mut group = c.benchmark_group("closed loop");
    group.sample_size(10);
    group.bench_function("paper experiment, 93 s at 2 kHz", |b| {
        b.iter(|| {
            let mut last = 0.0;
            run_with(&cfg, |r| last = r.output.alpha_hat_pitch).unwrap();
            black_box(last)
        })
    });
    group.finish();
}

criterion_group!(benches, controller_sample, plant_step, experiment);
criterion_main!(benches);
