//! Hostile input against the packaged FMUs: one regression test per defect found (refused
//! values, the all-or-nothing fmi2SetReal, the step that cannot advance time), and the one
//! validation that exitInitializationMode, fmi2SetFMUstate and fmi2DeSerializeFMUstate share
//! (tampered saved states).

use std::sync::mpsc;
use std::time::Duration;

use fmi2_description::model::{Causality, StartValue, VarType};
use fmu_conformance::*;

const H: f64 = 1e-3;

/// Runs `f` on its own thread; `None` if it has not returned after `secs` (the thread is then
/// left behind, spinning, until the test process exits).
fn within<T: Send + 'static>(secs: u64, f: impl FnOnce() -> T + Send + 'static) -> Option<T> {
    let (tx, rx) = mpsc::channel();
    std::thread::spawn(move || {
        let _ = tx.send(f());
    });
    rx.recv_timeout(Duration::from_secs(secs)).ok()
}

fn reals(i: &Instance, names: &[&str]) -> Vec<f64> {
    names.iter().map(|n| i.real(n)).collect()
}

// --- bounded doStep, tiny sample periods refused. ---

#[test]
fn item1_controller_sample_period_1e_9_is_refused_naming_it_and_its_range() {
    let i = Instance::new(controller());
    i.expect(
        i.set_real_named("sample_period", 1e-9),
        ERROR,
        "fmi2SetReal(sample_period = 1e-9)",
    );
    i.assert_logged(ERROR, "sample_period = 1e-9: must be in [1e-5, 0.1]");
    assert_eq!(i.real("sample_period"), 5e-4, "the last good value is kept");
}

#[test]
fn item1_controller_do_step_with_a_huge_step_is_refused_in_bounded_time() {
    for h in [1e6, 1e300] {
        let result = within(10, move || {
            let i = Instance::new(controller());
            i.init();
            let status = i.step(0.0, h);
            (status, i.log())
        });
        let (status, log) = result.unwrap_or_else(|| panic!("fmi2DoStep(h = {h:e}) hangs"));
        assert_eq!(status, ERROR, "h = {h:e}: {log:#?}");
        assert!(
            log.iter().any(|e| e.status == ERROR
                && e.message.contains("communicationStepSize")
                && e.message.contains("sample_period")),
            "h = {h:e}: the message must name communicationStepSize and sample_period: {log:#?}"
        );
    }
}

// --- extreme finite inputs. ---

#[test]
fn item2_controller_refuses_measurements_outside_the_envelope_and_outputs_stay_finite() {
    for (name, v) in [("vx", 1e308), ("x", -1.7e308), ("theta_dot", f64::MAX)] {
        let i = Instance::new(controller());
        i.init();
        let before = i.real(name);
        i.expect(
            i.set_real_named(name, v),
            ERROR,
            &format!("fmi2SetReal({name})"),
        );
        i.assert_logged(ERROR, &format!("{name} = {v:?}: must be in ["));
        assert_eq!(i.real(name), before, "{name}: the last good value is kept");
        for k in 0..20 {
            i.expect(i.step(k as f64 * H, H), OK, "fmi2DoStep");
        }
        for u in reals(&i, &["u1", "u2", "u3", "u4", "alpha_hat_pitch", "u_theta"]) {
            assert!(u.is_finite(), "{name} = {v:e}: output {u}");
        }
    }
}

// --- forgetting without excitation. ---

#[test]
fn item3_controller_with_forgetting_10_keeps_finite_estimates_in_a_100_s_hover() {
    let i = Instance::new(controller());
    i.expect(
        i.set_real_named("forgetting", 10.0),
        OK,
        "fmi2SetReal(forgetting)",
    );
    i.init();
    // Hover at the start corner (the input start values): no excitation for 100 s. The
    // covariance grows by (1 + forgetting·Ts) per sample until it reaches p_max (1e12), after
    // ln(1000)/ln(1.005) ≈ 1385 samples (0.69 s): that step is accepted with one logged
    // warning (fmi2Warning), every other step is fmi2OK.
    let h = 0.1;
    let statuses: Vec<i32> = (0..1000).map(|k| i.step(k as f64 * h, h)).collect();
    let warned: Vec<usize> = (0..statuses.len())
        .filter(|&k| statuses[k] == WARNING)
        .collect();
    assert_eq!(warned, [6], "statuses: {statuses:?}");
    assert!(statuses.iter().all(|&s| s == OK || s == WARNING));
    let warnings: Vec<_> = i
        .log()
        .into_iter()
        .filter(|e| e.status == WARNING)
        .collect();
    assert_eq!(warnings.len(), 1, "{warnings:#?}");
    assert!(
        warnings[0].message.contains("covariance reached p_max"),
        "{warnings:#?}"
    );
    let names = ["alpha_hat_pitch", "alpha_hat_roll", "u1", "u2", "u3", "u4"];
    for (name, v) in names.iter().zip(reals(&i, &names)) {
        assert!(v.is_finite(), "{name} = {v} after 100 s");
    }
    // The initial estimate is still in force: nothing excited the estimator.
    assert_eq!(i.real("alpha_hat_pitch"), 25.0);
    assert_eq!(
        i.real("beta_pitch[4]"),
        1.0,
        "the mixing fell back to another candidate"
    );
}

// --- tampered saved states. ---

/// Edits the postcard payload of a serialized state (format in crates/fmi2/src/fmu_state.rs:
/// magic, version u16, GUID length u16, GUID, payload length u64, payload, CRC32), then fixes
/// the payload length and the checksum.
fn tampered(bytes: &[u8], edit: impl FnOnce(&mut Vec<u8>)) -> Vec<u8> {
    let guid_len = u16::from_le_bytes([bytes[10], bytes[11]]) as usize;
    let head = 12 + guid_len;
    let len = u64::from_le_bytes(bytes[head..head + 8].try_into().unwrap()) as usize;
    let mut payload = bytes[head + 8..head + 8 + len].to_vec();
    assert_eq!(head + 8 + len + 4, bytes.len(), "unexpected state layout");
    assert_eq!(
        crc32(&bytes[..bytes.len() - 4]).to_le_bytes(),
        bytes[bytes.len() - 4..],
        "the checksum helper disagrees with the FMU"
    );
    edit(&mut payload);
    let mut out = bytes[..head].to_vec();
    out.extend_from_slice(&(payload.len() as u64).to_le_bytes());
    out.extend_from_slice(&payload);
    let crc = crc32(&out);
    out.extend_from_slice(&crc.to_le_bytes());
    out
}

fn positions(hay: &[u8], needle: &[u8]) -> Vec<usize> {
    (0..=hay.len().saturating_sub(needle.len()))
        .filter(|&p| &hay[p..p + needle.len()] == needle)
        .collect()
}

/// Replaces the double `from` by `to` at its first occurrence only, or at every one.
fn replace_double(payload: &mut [u8], from: f64, to: f64, all: bool) {
    let at = positions(payload, &from.to_le_bytes());
    assert!(!at.is_empty(), "{from} not found in the payload");
    for p in if all { &at[..] } else { &at[..1] } {
        payload[*p..*p + 8].copy_from_slice(&to.to_le_bytes());
    }
}

/// An initialised controller with `name` set to a distinctive value, stepped a little, and
/// its serialized state.
fn saved_controller(name: &str, distinctive: f64) -> (Instance, Vec<u8>) {
    let i = Instance::new(controller());
    i.expect(i.set_real_named(name, distinctive), OK, name);
    i.init();
    i.run(0.0, H, 5, 0.3);
    let s = i.get_state();
    let bytes = i.serialize(s);
    i.free_state(s);
    (i, bytes)
}

/// The tampered buffer is refused, naming `field`, and the instance goes on stepping normally
/// (in bounded time) from where it was.
fn assert_refused_and_usable(i: Instance, bytes: Vec<u8>, field: &'static str, what: String) {
    let result = within(10, move || {
        let refused = match i.deserialize(&bytes) {
            Err(status) => status == ERROR,
            Ok(state) => {
                let set = i.set_state(state);
                i.free_state(state);
                set == ERROR
            }
        };
        let named = i.log().iter().any(|e| {
            e.status == ERROR && e.message.contains("refused") && e.message.contains(field)
        });
        let step = i.step(5.0 * H, H);
        let snapshot_ok = i.get_reals(&i.fmu.vrs(VarType::Real)).is_ok();
        (refused, named, step, snapshot_ok, i.log())
    });
    let (refused, named, step, snapshot_ok, log) =
        result.unwrap_or_else(|| panic!("{what}: the instance hangs after the tampered state"));
    assert!(refused, "{what}: accepted; {log:#?}");
    assert!(named, "{what}: the refusal must name {field}; {log:#?}");
    assert_eq!(step, OK, "{what}: fmi2DoStep after the refusal; {log:#?}");
    assert!(
        snapshot_ok,
        "{what}: fmi2GetReal after the refusal; {log:#?}"
    );
}

#[test]
fn item4_saved_state_with_a_bad_sample_period_is_refused_naming_it() {
    let distinctive = 4.321e-4;
    for bad in [f64::NAN, 0.0, -5e-4, 1e-300] {
        for all in [false, true] {
            let (i, bytes) = saved_controller("sample_period", distinctive);
            let bytes = tampered(&bytes, |p| replace_double(p, distinctive, bad, all));
            let what = format!("sample_period = {bad:e} (every copy: {all})");
            assert_refused_and_usable(i, bytes, "sample_period", what);
        }
    }
}

#[test]
fn item5_saved_state_with_a_negative_angle_limit_is_refused_naming_it() {
    let distinctive = 0.2123;
    for all in [false, true] {
        let (i, bytes) = saved_controller("angle_limit", distinctive);
        let bytes = tampered(&bytes, |p| replace_double(p, distinctive, -0.2, all));
        let what = format!("angle_limit = -0.2 (every copy: {all})");
        assert_refused_and_usable(i, bytes, "angle_limit", what);
    }
}

#[test]
fn item5_saved_state_with_a_shortened_subsets_list_is_refused_naming_it() {
    // postcard: a Vec<[f64; 2]> is its length (varint) followed by the pairs.
    let subsets = [
        [0.0, 10.0],
        [7.0, 17.0],
        [14.0, 24.0],
        [21.0, 31.0],
        [28.0, 38.0],
        [35.0, 45.0],
        [42.0, 50.0],
    ];
    let encode = |pairs: &[[f64; 2]]| {
        let mut v = vec![pairs.len() as u8];
        for x in pairs.iter().flatten() {
            v.extend_from_slice(&x.to_le_bytes());
        }
        v
    };
    let (full, short) = (encode(&subsets), encode(&subsets[..6]));
    for all in [false, true] {
        let (i, bytes) = saved_controller("kp", 1.44);
        let bytes = tampered(&bytes, |p| {
            let mut at = positions(p, &full);
            assert!(!at.is_empty(), "subsets not found in the payload");
            if !all {
                at.truncate(1);
            }
            // From the back, so earlier positions stay valid.
            for pos in at.into_iter().rev() {
                p.splice(pos..pos + full.len(), short.iter().copied());
            }
        });
        let what = format!("six subsets (every copy: {all})");
        assert_refused_and_usable(i, bytes, "Omega_min", what);
    }
}

#[test]
fn plant_saved_state_with_a_non_finite_or_out_of_range_value_is_refused() {
    let distinctive = 0.0123;
    for bad in [f64::NAN, 1e308] {
        let i = Instance::new(plant());
        i.expect(
            i.set_real_named("noise_velocity_std", distinctive),
            OK,
            "fmi2SetReal",
        );
        i.init();
        i.run(0.0, H, 5, 0.3);
        let s = i.get_state();
        let bytes = i.serialize(s);
        i.free_state(s);
        let bytes = tampered(&bytes, |p| replace_double(p, distinctive, bad, true));
        assert_refused_and_usable(
            i,
            bytes,
            "noise_velocity_std",
            format!("plant noise {bad:e}"),
        );
    }
}

// --- plant noise bounds. ---

#[test]
fn item6_plant_refuses_a_huge_noise_std_and_the_largest_accepted_keeps_outputs_finite() {
    let i = Instance::new(plant());
    i.expect(
        i.set_real_named("noise_velocity_std", 1.7e308),
        ERROR,
        "fmi2SetReal(noise_velocity_std = 1.7e308)",
    );
    i.assert_logged(
        ERROR,
        "noise_velocity_std = 1.7e308: must be in [0.0, 10.0]",
    );
    for name in [
        "noise_position_std",
        "noise_velocity_std",
        "noise_angle_std",
        "noise_rate_std",
    ] {
        let max = i.fmu.var(name).real.as_ref().and_then(|r| r.max).unwrap();
        i.expect(i.set_real_named(name, max), OK, name);
    }
    i.init();
    for k in 0..200 {
        i.expect(i.step(k as f64 * H, H), OK, "fmi2DoStep");
        let out = i.get_reals(&i.fmu.vrs(VarType::Real)).unwrap();
        assert!(out.iter().all(|v| v.is_finite()), "step {k}: {out:?}");
    }
}

// --- outputs in Initialization Mode. ---

#[test]
fn item7_outputs_in_initialization_mode_reflect_the_parameters_and_inputs_set_so_far() {
    let i = Instance::new(controller());
    i.expect(i.setup(0.0, None), OK, "fmi2SetupExperiment");
    i.expect(i.enter(), OK, "fmi2EnterInitializationMode");
    for (name, v) in [
        ("m", 1.6),
        ("alpha_hat0", 30.0),
        ("x_ref", 0.3),
        ("psi_ref", 0.1),
    ] {
        i.expect(i.set_real_named(name, v), OK, name);
    }
    // Hover command m g / (4 K) with the new mass; K = 120 N, g = 9.81 m/s².
    let hover = 1.6 * 9.81 / (4.0 * 120.0);
    let expected = [
        ("u1", hover),
        ("u4", hover),
        ("alpha_hat_pitch", 30.0),
        ("alpha_hat_roll", 30.0),
        ("x_ref_active", 0.3),
        ("psi_ref_active", 0.1),
    ];
    let check = |when: &str| {
        for (name, want) in expected {
            let got = i.real(name);
            assert!(
                close(got, want, 1e-12),
                "{when}: {name} = {got}, expected {want}"
            );
        }
    };
    check("in Initialization Mode");
    i.expect(i.exit(), OK, "fmi2ExitInitializationMode");
    check("after exitInitializationMode");
}

// --- the declared InitialUnknowns dependencies are the true ones. ---

/// Values of the InitialUnknowns (as f64) with their names.
fn initial_unknowns(i: &Instance) -> Vec<(String, f64)> {
    let md = &i.fmu.md;
    let vars = &md.model_variables.variables;
    let unknowns = md.model_structure.initial_unknowns.clone().unwrap();
    unknowns
        .unknowns
        .iter()
        .map(|u| {
            let v = &vars[u.index - 1];
            let value = match v.var_type() {
                Some(VarType::Real) => i.get_real(v.value_reference),
                Some(VarType::Boolean) => i.get_booleans(&[v.value_reference]).unwrap()[0] as f64,
                Some(VarType::Integer) => i.get_integers(&[v.value_reference]).unwrap()[0] as f64,
                other => panic!("{}: type {other:?}", v.name),
            };
            (v.name.clone(), value)
        })
        .collect()
}

/// Sets `known` to a changed, acceptable value; false if none was accepted.
fn perturb(i: &Instance, var: &fmi2_description::model::ScalarVariable) -> bool {
    let vr = var.value_reference;
    match var.start() {
        Some(StartValue::Real(s)) => {
            let range = var.real.as_ref().unwrap();
            let candidates = [s * 1.05 + 0.01, s * 0.95 - 0.01];
            candidates.iter().any(|&v| {
                range.min.is_none_or(|m| v >= m)
                    && range.max.is_none_or(|m| v <= m)
                    && i.set_real(vr, v) == OK
            })
        }
        Some(StartValue::Integer(s)) => [s + 1, s - 1].iter().any(|&v| i.set_integer(vr, v) == OK),
        Some(StartValue::Boolean(b)) => i.set_boolean(vr, !b) == OK,
        _ => false,
    }
}

/// Every FMU's InitialUnknowns dependencies are generated from its declarations: probe them all.
#[test]
fn item8_initial_unknowns_change_only_with_their_declared_dependencies() {
    for fmu in all() {
        initial_unknowns_change_only_with_their_declared_dependencies(fmu);
    }
}

fn initial_unknowns_change_only_with_their_declared_dependencies(fmu: &'static Fmu) {
    let md = &fmu.md;
    let vars = &md.model_variables.variables;
    let declared: Vec<(String, Vec<usize>)> = md
        .model_structure
        .initial_unknowns
        .clone()
        .unwrap()
        .unknowns
        .iter()
        .map(|u| {
            let deps = u.dependency_indices().map(|d| d.unwrap());
            (vars[u.index - 1].name.clone(), deps.unwrap_or_default())
        })
        .collect();
    let baseline = {
        let i = Instance::new(fmu);
        i.init();
        initial_unknowns(&i)
    };
    let mut perturbed = 0;
    for (k, var) in vars.iter().enumerate() {
        let known = matches!(var.causality, Causality::Input | Causality::Parameter);
        if !known {
            continue;
        }
        let i = Instance::new(fmu);
        i.expect(i.setup(0.0, None), OK, "fmi2SetupExperiment");
        i.expect(i.enter(), OK, "fmi2EnterInitializationMode");
        if !perturb(&i, var) {
            continue;
        }
        let in_init = initial_unknowns(&i);
        if i.exit() != OK {
            continue; // the change alone makes the configuration invalid
        }
        perturbed += 1;
        let after = initial_unknowns(&i);
        for (((name, deps), (_, base)), (_, now)) in declared.iter().zip(&baseline).zip(&after) {
            if base.to_bits() != now.to_bits() {
                assert!(
                    deps.contains(&(k + 1)),
                    "{}: {name} changed ({base} -> {now}) with {}, which it does not declare as a dependency",
                    fmu.id,
                    var.name
                );
            }
        }
        assert_eq!(
            in_init, after,
            "{}: {}: Initialization Mode showed other values",
            fmu.id, var.name
        );
    }
    let knowns = vars
        .iter()
        .filter(|v| matches!(v.causality, Causality::Input | Causality::Parameter))
        .count();
    assert!(
        perturbed * 3 > knowns * 2,
        "{}: only {perturbed} of {knowns} knowns could be perturbed",
        fmu.id
    );
}

// --- fmi2SetReal is all or nothing. ---

#[test]
fn item10_set_real_with_one_bad_value_changes_nothing() {
    for fmu in all() {
        // Two inputs (the wind FMU has one: then it is both) and a parameter with min > 0.
        let inputs = fmu.real_inputs();
        let (good_input, bad_input) = (inputs[0], inputs[inputs.len().min(2) - 1]);
        let param = fmu.positive_parameter();
        let good_param = match fmu.var(param).start() {
            Some(StartValue::Real(s)) => s * 1.01,
            other => panic!("{}: {param} start {other:?}", fmu.id),
        };
        let i = Instance::new(fmu);
        let before = i.snapshot();
        let vrs = [fmu.vr(good_input), fmu.vr(bad_input), fmu.vr(param)];
        i.expect(
            i.set_reals(&vrs, &[0.1, f64::NAN, good_param]),
            ERROR,
            "fmi2SetReal(good, NaN, good)",
        );
        let vrs = [fmu.vr(good_input), fmu.vr(param), fmu.vr(good_input)];
        i.expect(
            i.set_reals(&vrs, &[0.1, -1.0, 0.1]),
            ERROR,
            "fmi2SetReal(good, -1 where min > 0, good)",
        );
        assert_eq!(
            i.snapshot(),
            before,
            "{}: a refused call changed values",
            fmu.id
        );
        i.init();
        let before = i.snapshot();
        let vrs = [fmu.vr(good_input), fmu.vr(bad_input)];
        i.expect(
            i.set_reals(&vrs, &[0.1, 1e308]),
            ERROR,
            "fmi2SetReal(good, 1e308)",
        );
        assert_eq!(
            i.snapshot(),
            before,
            "{}: a refused call changed values",
            fmu.id
        );
    }
}

/// Found by the call-sequence fuzzer (seed 13654627670598779594): a StepComplete state
/// relabelled InitializationMode (phase byte edited, checksum resealed) was accepted, and a
/// later parameter set left the controller built from other parameters than the ones shown.
#[test]
fn saved_state_relabelled_to_initialization_mode_is_refused() {
    let (i, bytes) = saved_controller("Jx", 0.0312);
    let bytes = tampered(&bytes, |p| {
        // The payload starts with the layer state, whose first field is the phase (postcard:
        // the variant index; 2 = StepComplete, 1 = InitializationMode).
        assert_eq!(p[0], 2, "a StepComplete state");
        p[0] = 1;
    });
    let what = "StepComplete state relabelled InitializationMode".to_string();
    assert_refused_and_usable(i, bytes, "initialisation flag", what);
}

// --- a step too small to move time at its magnitude is an error. ---

#[test]
fn item10_do_step_that_cannot_advance_time_at_1e17_is_refused() {
    // Doubles near 1e17 are 16 apart, so 1e17 + 1e-3 == 1e17: time would never move.
    assert_eq!(1e17 + H, 1e17);
    for fmu in [controller(), plant()] {
        let i = Instance::new(fmu);
        i.expect(
            i.setup(1e17, None),
            OK,
            "fmi2SetupExperiment(startTime = 1e17)",
        );
        i.expect(i.enter(), OK, "fmi2EnterInitializationMode");
        i.expect(i.exit(), OK, "fmi2ExitInitializationMode");
        i.expect(i.step(1e17, H), ERROR, "fmi2DoStep(t = 1e17, h = 1e-3)");
        i.assert_logged(
            ERROR,
            "communicationStepSize = 0.001 at currentCommunicationPoint = 1e17: t + h rounds to t \
             (doubles there are 16 apart), time cannot advance at that magnitude",
        );
    }
}

// --- The wind's turbulence filter: what follows from the parameters is re-derived on restore. ---

/// An initialised wind FMU in Dryden turbulence (W20 = 12.3 m/s, seed 4), stepped a little, and
/// its serialized state, with the position of σ_w (0.1 W20) in the payload.
fn saved_wind() -> (Instance, Vec<u8>) {
    let i = Instance::new(fmu("WindDisturbance"));
    i.expect(i.set_real_named("w20", 12.3), OK, "fmi2SetReal(w20)");
    i.expect(i.set_integer_named("seed", 4), OK, "fmi2SetInteger(seed)");
    i.init();
    for k in 0..5 {
        i.expect(i.set_real_named("z", 0.45), OK, "fmi2SetReal(z)");
        i.expect(i.step(k as f64 * H, H), OK, "fmi2DoStep");
    }
    let s = i.get_state();
    let bytes = i.serialize(s);
    i.free_state(s);
    (i, bytes)
}

/// Scales the doubles at `at` (payload offsets) by `factor`.
fn scale_doubles(p: &mut [u8], at: &[usize], factor: f64) {
    for &q in at {
        let v = f64::from_le_bytes(p[q..q + 8].try_into().unwrap());
        p[q..q + 8].copy_from_slice(&(v * factor).to_le_bytes());
    }
}

#[test]
fn wind_saved_state_whose_turbulence_filter_disagrees_with_its_parameters_is_refused() {
    // σ_w = 0.1 W20 (MIL-F-8785C's low-altitude form); the Dryden state serialises σ_u, σ_v,
    // σ_w, then the transition: a, b, Φ (2×2×2), and the Cholesky factors (2×2×2; the second
    // pair of rows drives the vertical component).
    let sigma_w: f64 = 0.1 * 12.3;
    // Offsets of the doubles to scale, from σ_w's.
    let vertical_gain: fn(usize) -> Vec<usize> =
        |s| (0..4).map(|k| s + 8 + 8 * (2 + 8 + 4 + k)).collect();
    let sigma: fn(usize) -> Vec<usize> = |s| vec![s];
    let cases = [
        ("the vertical noise gain ×20", vertical_gain),
        ("σ_w ×20", sigma),
    ];
    for (what, offsets) in cases {
        let (i, bytes) = saved_wind();
        let bytes = tampered(&bytes, |p| {
            let at = positions(p, &sigma_w.to_le_bytes());
            assert_eq!(at.len(), 1, "σ_w must appear once in the payload");
            scale_doubles(p, &offsets(at[0]), 20.0);
        });
        assert_refused_and_usable(i, bytes, "turbulence", what.to_string());
    }
}
