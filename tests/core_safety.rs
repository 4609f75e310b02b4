//! Bad input to the core (which the FMUs and the hardware adapter share): refused parameters,
//! conditioned inputs, the bounded covariance, and `Controller::validate` / `Plant::validate`
//! on restored (here: edited serialised) states.

use mixing_adaptive::limits;
use mixing_adaptive::{Controller, ControllerConfig, Measurements, Plant, PlantConfig, References};

fn hover_inputs() -> (Measurements, References) {
    let m = Measurements {
        x: -0.5,
        y: -0.5,
        z: 0.45,
        ..Default::default()
    };
    let r = References {
        x: -0.5,
        y: -0.5,
        z: 0.45,
        ..Default::default()
    };
    (m, r)
}

fn assert_pwm_in_range(c: &Controller, what: &str) {
    let cfg = c.config();
    for p in c.output().pwm {
        assert!(
            p.is_finite() && p >= cfg.pwm_min && p <= cfg.pwm_max,
            "{what}: PWM {p}"
        );
    }
    for i in c.integrals() {
        assert!(i.is_finite(), "{what}: integrator {i}");
    }
}

#[test]
fn item1_sample_period_1e_9_is_refused_naming_the_field_and_range() {
    let cfg = ControllerConfig {
        sample_period: 1e-9,
        ..Default::default()
    };
    let e = Controller::new(&cfg).unwrap_err();
    assert_eq!(e.field, "sample_period");
    assert!(e.message.contains("[1e-5, 0.1]"), "{}", e.message);
}

#[test]
fn item2_extreme_finite_measurements_give_finite_pwm_within_limits_and_recover() {
    let (hover_m, r) = hover_inputs();
    for (k, v) in [1e308, -1.7e308, f64::MAX, f64::MIN, 5e-324]
        .into_iter()
        .enumerate()
    {
        for channel in 0..12 {
            let mut c = Controller::new(&ControllerConfig::default()).unwrap();
            let mut a = hover_m.to_array();
            a[channel] = v;
            let m = Measurements::from_array(&a);
            for _ in 0..200 {
                c.step(&m, &r);
                assert_pwm_in_range(&c, &format!("{} = {v:e}", Measurements::NAMES[channel]));
            }
            // Back to normal measurements: nothing is stuck at NaN.
            for _ in 0..200 {
                c.step(&hover_m, &r);
            }
            assert_pwm_in_range(&c, "after recovery");
            assert!(c.output().alpha_hat_pitch.is_finite(), "case {k}");
            c.validate().unwrap();
        }
    }
}

#[test]
fn item2_extreme_finite_references_give_finite_pwm_within_limits() {
    let (m, _) = hover_inputs();
    let mut c = Controller::new(&ControllerConfig::default()).unwrap();
    let r = References {
        x: 1e308,
        vx: -1e308,
        ax: f64::MAX,
        psi: -f64::MAX,
        ..Default::default()
    };
    for _ in 0..200 {
        c.step(&m, &r);
        assert_pwm_in_range(&c, "extreme references");
    }
    c.validate().unwrap();
}

#[test]
fn item3_forgetting_10_in_a_100_s_hover_keeps_the_covariance_at_p_max_and_alpha_finite() {
    let mut cfg = ControllerConfig::default();
    cfg.estimator.forgetting = 10.0;
    let mut c = Controller::new(&cfg).unwrap();
    let (m, r) = hover_inputs();
    for _ in 0..(100.0 / cfg.sample_period) as usize {
        c.step(&m, &r);
    }
    let (pitch, roll) = c.estimators();
    for est in [pitch, roll] {
        // (1 + 10·Ts)^200000 would be ~1e433: the bound is what stops it.
        assert_eq!(est.covariance(), cfg.estimator.p_max);
        assert_eq!(est.alpha_hat(), 25.0);
    }
    assert_pwm_in_range(&c, "after 100 s");
    c.validate().unwrap();
}

#[test]
fn item6_plant_noise_std_beyond_its_range_is_refused_naming_it() {
    let mut cfg = PlantConfig::default();
    cfg.noise.velocity_std = 1.7e308;
    let e = Plant::new(&cfg).unwrap_err();
    assert_eq!(e.field, "noise.velocity_std");
    assert!(e.message.contains("[0.0, 10.0]"), "{}", e.message);
    cfg.noise.velocity_std = limits::NOISE_VELOCITY_STD.max;
    cfg.noise.seed = 11;
    let mut p = Plant::new(&cfg).unwrap();
    for _ in 0..1000 {
        p.try_step(&[cfg.vehicle.hover_pwm(); 4], 1e-3).unwrap();
        assert!(p.measurements().first_non_finite().is_none());
    }
    p.validate().unwrap();
}

/// A stepped controller as a TOML value (serde, as a saved state holds it), edited, and back.
fn edited_controller(edit: impl FnOnce(&mut toml::Table)) -> Controller {
    let mut c = Controller::new(&ControllerConfig::default()).unwrap();
    let (m, r) = hover_inputs();
    for _ in 0..10 {
        c.step(&m, &r);
    }
    let mut table = toml::Table::try_from(&c).unwrap();
    edit(&mut table);
    table.try_into().unwrap()
}

fn table<'a>(t: &'a mut toml::Table, path: &[&str]) -> &'a mut toml::Table {
    path.iter()
        .fold(t, |t, key| t.get_mut(*key).unwrap().as_table_mut().unwrap())
}

#[test]
fn items4_and_5_validate_refuses_a_restored_controller_with_bad_fields_naming_them() {
    let untouched = edited_controller(|_| {});
    untouched.validate().unwrap();
    type Edit = Box<dyn Fn(&mut toml::Table)>;
    let cases: Vec<(Edit, &str)> = vec![
        (
            Box::new(|t| {
                table(t, &["design", "config"]).insert("sample_period".into(), f64::NAN.into());
            }),
            "sample_period",
        ),
        (
            Box::new(|t| {
                table(t, &["design", "config"]).insert("sample_period".into(), 1e-300.into());
            }),
            "sample_period",
        ),
        (
            Box::new(|t| {
                table(t, &["design", "config", "outer"])
                    .insert("angle_limit".into(), (-0.2).into());
            }),
            "outer.angle_limit",
        ),
        (
            Box::new(|t| {
                let cfg = table(t, &["design", "config"]);
                cfg.get_mut("subsets")
                    .unwrap()
                    .as_array_mut()
                    .unwrap()
                    .pop();
            }),
            "subsets",
        ),
        (
            Box::new(|t| {
                let est = table(t, &["pitch_estimator", "LeastSquares"]);
                est.insert("p".into(), f64::INFINITY.into());
            }),
            "pitch_estimator",
        ),
        (
            Box::new(|t| {
                let v = t.get_mut("integral").unwrap().as_array_mut().unwrap();
                v[2] = f64::NAN.into();
            }),
            "integral[2]",
        ),
        (
            Box::new(|t| {
                let v = t.get_mut("v_hat").unwrap().as_array_mut().unwrap();
                v[0] = 7.0.into();
            }),
            "v_hat[0]",
        ),
        (
            Box::new(|t| {
                // The design's own copy of a gain, changed without its configuration.
                let d = table(t, &["design"]);
                let k = d.get_mut("yaw_gain").unwrap().as_array_mut().unwrap();
                k[1] = 0.5.into();
            }),
            "design",
        ),
    ];
    for (edit, field) in cases {
        let c = edited_controller(edit);
        let e = c.validate().unwrap_err();
        assert_eq!(e.field, field, "{e}");
    }
}
