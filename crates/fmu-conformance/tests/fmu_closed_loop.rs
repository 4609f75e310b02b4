//! Closed-loop sanity: the two packaged FMUs coupled by a master in this test reproduce the
//! in-process closed loop of `mixing_adaptive::closed_loop::run`.

use fmi2_description::model::VarType;
use fmu_conformance::*;
use mixing_adaptive::closed_loop::{run, ClosedLoopConfig, Record};
use mixing_adaptive::config::ReferenceSource;
use mixing_adaptive::{ControllerConfig, Measurements};

const H: f64 = 1e-3;
const DURATION: f64 = 10.0;
const TOL: f64 = 1e-12;

/// Controller outputs compared with the core's, by FMU name.
fn core_outputs(r: &Record) -> Vec<(String, f64)> {
    let o = &r.output;
    let mut v = vec![
        ("u1".to_string(), o.pwm[0]),
        ("u2".into(), o.pwm[1]),
        ("u3".into(), o.pwm[2]),
        ("u4".into(), o.pwm[3]),
        ("alpha_hat_pitch".into(), o.alpha_hat_pitch),
        ("alpha_hat_roll".into(), o.alpha_hat_roll),
        ("theta_ref".into(), o.theta_ref),
        ("phi_ref".into(), o.phi_ref),
        ("u_theta".into(), o.u_theta),
        ("u_phi".into(), o.u_phi),
        ("u_z".into(), o.u_z),
        ("u_psi".into(), o.u_psi),
    ];
    for j in 0..7 {
        v.push((format!("beta_pitch[{}]", j + 1), o.beta_pitch[j]));
        v.push((format!("beta_roll[{}]", j + 1), o.beta_roll[j]));
    }
    v
}

#[test]
fn coupled_fmus_reproduce_the_core_closed_loop_for_10_s_at_1_ms() {
    let cfg = ClosedLoopConfig {
        communication_step: Some(H),
        duration: Some(DURATION),
        controller: ControllerConfig {
            reference: ReferenceSource::PaperSquare,
            ..ControllerConfig::default()
        },
        ..ClosedLoopConfig::default()
    };
    let records = run(&cfg).expect("core closed loop");
    let steps = (DURATION / H).round() as usize;
    assert_eq!(records.len(), steps);

    let (cf, pf) = (controller(), plant());
    let c = Instance::new(cf);
    let p = Instance::new(pf);
    c.expect(
        c.set_integer_named("trajectory", 1),
        OK,
        "fmi2SetInteger(trajectory)",
    );
    c.init();
    p.init();

    // Wiring by name: plant measurements -> controller inputs, u1..u4 back.
    let meas_p: Vec<u32> = Measurements::NAMES.iter().map(|n| pf.vr(n)).collect();
    let meas_c: Vec<u32> = Measurements::NAMES.iter().map(|n| cf.vr(n)).collect();
    let u_names = ["u1", "u2", "u3", "u4"];
    let u_c: Vec<u32> = u_names.iter().map(|n| cf.vr(n)).collect();
    let u_p: Vec<u32> = u_names.iter().map(|n| pf.vr(n)).collect();
    let outs = core_outputs(&records[0]);
    let out_vrs: Vec<u32> = outs.iter().map(|(n, _)| cf.vr(n)).collect();
    let ref_vrs: Vec<u32> = [
        "x_ref_active",
        "y_ref_active",
        "z_ref_active",
        "psi_ref_active",
    ]
    .iter()
    .map(|n| cf.vr(n))
    .collect();
    let saturated_vr = cf.vr("saturated");
    assert_eq!(cf.var("saturated").var_type(), Some(VarType::Boolean));
    let ts = cfg.controller.sample_period;
    let samples = cfg.samples_per_step().unwrap();
    assert_eq!(samples, 2);
    let mut clock = 0.0f64;
    let mut worst = (0.0f64, String::new());
    let mut check = |k: usize, what: &str, fmu: f64, core: f64| {
        if !close(fmu, core, TOL) {
            panic!(
                "t = {:.3} s (step {k}): {what}: FMU {fmu:e}, core {core:e} (dist/ is built from \
                 the sources by packaging/build_fmus.sh: if src/ changed since, rebuild first)",
                k as f64 * H
            );
        }
        let rel = if fmu == core {
            0.0
        } else {
            (fmu - core).abs() / fmu.abs().max(core.abs())
        };
        if rel > worst.0 {
            worst = (rel, format!("{what} at step {k}"));
        }
    };
    for (k, rec) in records.iter().enumerate() {
        let t = k as f64 * H;
        assert_eq!(rec.time, t);
        let y = p.get_reals(&meas_p).unwrap();
        for (j, (&fmu, core)) in y.iter().zip(rec.measured.to_array()).enumerate() {
            check(k, Measurements::NAMES[j], fmu, core);
        }
        c.expect(c.set_reals(&meas_c, &y), OK, "controller fmi2SetReal");
        c.expect(c.step(t, H), OK, "controller fmi2DoStep");
        let got = c.get_reals(&out_vrs).unwrap();
        for (&fmu, (name, core)) in got.iter().zip(core_outputs(rec)) {
            check(k, &name, fmu, core);
        }
        let sat = c.get_booleans(&[saturated_vr]).unwrap()[0];
        assert_eq!(sat != 0, rec.output.saturated, "saturated at step {k}");
        // The reference in force at the last sample of the step: the core's controller clock
        // is a running sum of Ts (so is the FMU's), replicated here operation for operation.
        let square = &cfg.controller.square;
        assert_eq!(
            square.sample(clock),
            rec.reference,
            "clock replica at step {k}"
        );
        for _ in 1..samples {
            clock += ts;
        }
        let r = square.sample(clock);
        clock += ts;
        let active = c.get_reals(&ref_vrs).unwrap();
        for (&fmu, (name, core)) in
            active
                .iter()
                .zip([("x", r.x), ("y", r.y), ("z", r.z), ("psi", r.psi)])
        {
            check(k, &format!("{name}_ref_active"), fmu, core);
        }
        let u = c.get_reals(&u_c).unwrap();
        p.expect(p.set_reals(&u_p, &u), OK, "plant fmi2SetReal");
        p.expect(p.step(t, H), OK, "plant fmi2DoStep");
    }
    // The flight went somewhere: the square's first leg moved the vehicle.
    let first = records[0].measured;
    let last = records[steps - 1].measured;
    assert!((last.x - first.x).abs() + (last.y - first.y).abs() + (last.z - first.z).abs() > 0.1);
    println!("worst relative difference: {:e} ({})", worst.0, worst.1);
}
