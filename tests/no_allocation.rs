//! The controller step, the plant step and the wind samples never touch the heap (counting
//! global allocator).

use mixing_adaptive::{Controller, ControllerConfig, Measurements, Plant, PlantConfig, References};

use mac_test_support::counting_allocator::{allocations_in, CountingAllocator};

#[global_allocator]
static ALLOCATOR: CountingAllocator = CountingAllocator;
use mixing_adaptive::config::EstimatorMethod;

#[test]
fn controller_and_plant_steps_do_not_allocate() {
    for method in [
        EstimatorMethod::LeastSquares,
        EstimatorMethod::InstrumentalVariable,
    ] {
        let mut cfg = ControllerConfig {
            reference: mixing_adaptive::config::ReferenceSource::PaperSquare,
            ..Default::default()
        };
        cfg.estimator.method = method;
        steps_of(&cfg);
    }
    // The counter works: an allocation outside the step path is seen.
    assert_eq!(allocations_in(|| drop(vec![1u8; 16])).0, 1);
}

fn steps_of(cfg: &ControllerConfig) {
    let mut controller = Controller::new(cfg).unwrap();
    let mut plant_cfg = PlantConfig::default();
    plant_cfg.noise.seed = 3;
    plant_cfg.noise.position_std = 1e-3;
    let mut plant = Plant::new(&plant_cfg).unwrap();
    let refs = References::default();
    let mut steps = 0u32;
    let (allocations, ()) = allocations_in(|| {
        for _ in 0..20_000 {
            let m: Measurements = *plant.measurements();
            let u = controller.step(&m, &refs).pwm;
            plant.step(&u, 5e-4);
            steps += 1;
        }
    });
    assert_eq!(steps, 20_000);
    assert_eq!(allocations, 0, "{allocations} allocations in the step path");
}

#[test]
fn wind_samples_and_a_plant_in_wind_do_not_allocate() {
    use mixing_adaptive::wind::{Wind, WindConfig};
    let mut cfg = WindConfig {
        turbulence_level: 3,
        seed: 5,
        ..Default::default()
    };
    cfg.gusts[0].amplitude = 2.0;
    let mut wind = Wind::new(&cfg, 0.45).unwrap();
    let mut plant_cfg = PlantConfig::default();
    plant_cfg.options.drag = [0.0, 0.0, 0.0, 0.3, 0.3, 0.3];
    let mut plant = Plant::new(&plant_cfg).unwrap();
    let u = [plant_cfg.vehicle.hover_pwm(); 4];
    let (allocations, ()) = allocations_in(|| {
        for k in 1..=20_000u32 {
            // A climbing altitude: the Dryden scales (and the cached transition) change each
            // sample.
            let z = 3.0 + f64::from(k) * 1e-3;
            wind.try_advance_to(f64::from(k) * 1e-3, z).unwrap();
            plant.set_wind(wind.velocity()).unwrap();
            plant.step(&u, 1e-3);
        }
    });
    assert_ne!(wind.velocity(), [0.0; 3]);
    assert_eq!(allocations, 0, "{allocations} allocations");
    assert_eq!(allocations_in(|| drop(vec![1u8; 16])).0, 1);
}
