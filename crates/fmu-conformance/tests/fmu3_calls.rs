//! The FMI 3.0 face of every packaged FMU, called as an FMI 3.0 importer calls it: the calls a
//! co-simulation run makes, the refusals (wrong token, event mode, illegal sequences, NULLs,
//! wrong types and sizes, NaN), arrays against their 2.0 elements, variable dependencies, and
//! FMU states (round trip, tampering, a 2.0 state offered to 3.0).

use std::ffi::CStr;

use fmu_conformance::fmi3::{all3, fmu3, Instance3, FMI3_FUNCTIONS};
use fmu_conformance::{Instance, CONTROLLER, ERROR, OK};

#[test]
fn every_fmi3_function_is_exported_and_the_version_is_3_0() {
    for f in all3() {
        for name in FMI3_FUNCTIONS {
            let sym = format!("{name}\0");
            // SAFETY: only the address is looked up.
            let found = unsafe { f.fmu.library().get::<*const ()>(sym.as_bytes()) }.is_ok();
            assert!(found, "{}: {name} is not exported", f.fmu.id);
        }
        // SAFETY: a NUL-terminated static string.
        let v = unsafe { CStr::from_ptr((f.api.get_version)()) };
        assert_eq!(v.to_str().unwrap(), "3.0");
    }
}

#[test]
fn a_run_steps_with_no_early_return_and_time_advances() {
    for f in all3() {
        let i = Instance3::new(f);
        i.init();
        let mut t = 0.0;
        for _ in 0..20 {
            let (s, flags, last) = i.step(t, 1e-3);
            i.expect(s, OK, "fmi3DoStep");
            assert_eq!(
                flags,
                [0, 0, 0],
                "{}: eventHandlingNeeded/terminate/earlyReturn",
                f.fmu.id
            );
            t += 1e-3;
            assert_eq!(last, t, "{}: lastSuccessfulTime", f.fmu.id);
        }
        assert_eq!(
            i.get_f64(&[0], 1).unwrap(),
            vec![t],
            "{}: time (VR 0)",
            f.fmu.id
        );
        for (name, vr, n) in f.variables_with("causality=\"output\"") {
            if !f.xml.contains(&format!("<Float64 name=\"{name}\"")) {
                continue; // a Boolean output
            }
            let values = i.get_f64(&[vr], n).unwrap();
            assert!(
                values.iter().all(|v| v.is_finite()),
                "{}: {name} = {values:?}",
                f.fmu.id
            );
        }
        // SAFETY: a live instance.
        i.expect(unsafe { (f.api.terminate)(i.c) }, OK, "fmi3Terminate");
        assert!(
            i.log.entries().iter().all(|e| e.status == OK),
            "{:#?}",
            i.log.entries()
        );
    }
}

#[test]
fn instantiation_refuses_a_wrong_token_event_mode_and_model_exchange() {
    for f in all3() {
        let log = Instance3::try_new(f, "{00000000-0000-0000-0000-000000000000}", false)
            .err()
            .expect("a wrong token is refused");
        assert!(
            !log.find("wrong instantiationToken").is_empty(),
            "{:#?}",
            log.entries()
        );
        let log = Instance3::try_new(f, &f.token, true)
            .err()
            .expect("eventModeUsed is refused");
        assert!(!log.find("hasEventMode").is_empty(), "{:#?}", log.entries());
        let token = std::ffi::CString::new(f.token.as_str()).unwrap();
        // SAFETY: valid strings, no logger.
        let me = unsafe {
            (f.api.instantiate_model_exchange)(
                c"me".as_ptr(),
                token.as_ptr(),
                std::ptr::null(),
                0,
                0,
                std::ptr::null_mut(),
                None,
            )
        };
        assert!(me.is_null(), "{}: model exchange", f.fmu.id);
    }
}

#[test]
fn illegal_sequences_and_unsupported_modes_are_errors_with_a_message() {
    let f = fmu3(CONTROLLER);
    let i = Instance3::new(f);
    let (s, _, _) = i.step(0.0, 1e-3);
    i.expect(s, ERROR, "fmi3DoStep before initialisation");
    i.assert_logged(
        ERROR,
        "illegal call sequence: fmi3DoStep in state Instantiated",
    );
    i.init();
    // SAFETY: a live instance.
    unsafe {
        i.expect((f.api.enter_event_mode)(i.c), ERROR, "fmi3EnterEventMode");
        i.expect((f.api.enter_step_mode)(i.c), ERROR, "fmi3EnterStepMode");
    }
    i.assert_logged(ERROR, "hasEventMode");
    i.expect(
        i.enter(0.0, None),
        ERROR,
        "fmi3EnterInitializationMode in StepMode",
    );
    i.assert_logged(ERROR, "in state StepMode");
    // Still usable: the refusals changed nothing.
    i.expect(i.step(0.0, 1e-3).0, OK, "fmi3DoStep after refusals");
}

#[test]
fn a_pointer_of_one_standard_is_refused_by_the_other() {
    let f = fmu3(CONTROLLER);
    let two = Instance::new(f.fmu);
    let (mut a, mut b, mut c, mut last) = (0u8, 0u8, 0u8, 0.0);
    // SAFETY: the FMU must recognise the FMI 2.0 component as no FMI 3.0 instance.
    let s = unsafe { (f.api.do_step)(two.c, 0.0, 1e-3, 0, &mut a, &mut b, &mut c, &mut last) };
    assert_eq!(s, ERROR);
    let three = Instance3::new(f);
    // SAFETY: likewise the other way round.
    let s = unsafe { (f.fmu.api.do_step)(three.c, 0.0, 1e-3, 0) };
    assert_eq!(s, ERROR);
}

#[test]
fn nulls_sizes_types_and_nan_are_refused_and_change_nothing() {
    for f in all3() {
        let i = Instance3::new(f);
        // SAFETY: NULL arrays with counts > 0 must be refused without being read.
        unsafe {
            let s = (f.api.get_float64)(i.c, std::ptr::null(), 1, std::ptr::null_mut(), 1);
            i.expect(s, ERROR, "NULL arrays");
        }
        i.assert_logged(ERROR, "NULL array");
        let params = f.variables_with("causality=\"parameter\"");
        let (name, vr, n) = params
            .iter()
            .find(|(_, vr, _)| i.get_f64(&[*vr], 1).is_ok())
            .cloned()
            .expect("a scalar Float64 parameter");
        assert_eq!(n, 1);
        let before = i.get_f64(&[vr], 1).unwrap();
        i.expect(i.get_f64(&[vr], 2).unwrap_err(), ERROR, "nValues too large");
        i.assert_logged(ERROR, "nValues = 2");
        i.expect(i.set_f64(&[vr], &[f64::NAN]), ERROR, "NaN");
        i.assert_logged(ERROR, &name);
        let mut out = [0i32];
        // SAFETY: arrays of the sizes given.
        let s = unsafe { (f.api.get_int32)(i.c, &vr, 1, out.as_mut_ptr(), 1) };
        i.expect(s, ERROR, "fmi3GetInt32 of a Float64");
        i.assert_logged(ERROR, "is a Float64");
        let mut out = [0f32];
        // SAFETY: arrays of the sizes given.
        let s = unsafe { (f.api.get_float32)(i.c, &vr, 1, out.as_mut_ptr(), 1) };
        i.expect(s, ERROR, "fmi3GetFloat32");
        // All or nothing: a good value beside a bad one is not applied either.
        let (_, vr2, _) = params
            .iter()
            .rev()
            .find(|(_, v, _)| *v != vr && i.get_f64(&[*v], 1).is_ok())
            .cloned()
            .unwrap();
        i.expect(
            i.set_f64(&[vr, vr2], &[before[0], f64::INFINITY]),
            ERROR,
            "one bad value",
        );
        assert_eq!(i.get_f64(&[vr], 1).unwrap(), before);
        i.expect(i.set_f64(&[0], &[1.0]), ERROR, "setting time");
        i.assert_logged(ERROR, "'time'");
    }
}

/// The 2.0 value references a 3.0 variable stands for: itself (a scalar, `k_v[3]` included) or
/// its elements `name[1]` ... `name[n]` (an array).
fn fmi2_elements(f: &fmu_conformance::fmi3::Fmu3, name: &str, vr: u32, n: usize) -> Vec<u32> {
    if n == 1 {
        assert_eq!(
            f.fmu.vr(name),
            vr,
            "{name}: the 2.0 and 3.0 value references differ"
        );
        return vec![vr];
    }
    (1..=n).map(|k| f.fmu.vr(&format!("{name}[{k}]"))).collect()
}

#[test]
fn every_real_parameter_is_its_fmi2_variables_in_order() {
    let f = fmu3(CONTROLLER);
    let reals: Vec<_> = f
        .variables_with("causality=\"parameter\"")
        .into_iter()
        .filter(|(name, _, _)| {
            let base = name.split('[').next().unwrap_or(name);
            f.fmu.variables().iter().any(|v| {
                v.real.is_some() && (v.name == *name || v.name.starts_with(&format!("{base}[")))
            })
        })
        .collect();
    // k_v: the scalars k_v[1] .. k_v[7] (the packaged build) or one array of 7 (fmi3-arrays).
    let k_v: usize = reals
        .iter()
        .filter(|(name, _, _)| name == "k_v" || name.starts_with("k_v["))
        .map(|(_, _, n)| n)
        .sum();
    assert_eq!(k_v, 7, "{reals:?}");
    let three = Instance3::new(f);
    let two = Instance::new(f.fmu);
    for (name, vr, n) in reals {
        let elements = fmi2_elements(f, &name, vr, n);
        let via2 = two.get_reals(&elements).unwrap();
        let via3 = three.get_f64(&[vr], n).unwrap();
        assert_eq!(via3, via2, "{name}");
        // Setting the 3.0 variable sets the 2.0 elements.
        let halved: Vec<f64> = via2.iter().map(|x| x * 0.5).collect();
        three.expect(three.set_f64(&[vr], &halved), OK, "set the variable");
        assert_eq!(three.get_f64(&[vr], n).unwrap(), halved, "{name}");
    }
}

#[test]
fn the_packaged_controller_presents_its_arrays_as_the_fmi2_scalars() {
    let f = fmu3(CONTROLLER);
    let all = f.variables_with("causality=");
    assert!(all.iter().all(|(_, _, n)| *n == 1), "an array: {all:?}");
    for name in ["beta_pitch[1]", "beta_roll[7]", "k_v[3]", "Omega_min[2]"] {
        let (_, vr, _) = all.iter().find(|(n, _, _)| n == name).unwrap();
        assert_eq!(*vr, f.fmu.vr(name), "{name}");
    }
    assert!(f.xml.contains(r#"variableNamingConvention="structured""#));
    // Asking an element's value reference for the seven values of an array is an error.
    let three = Instance3::new(f);
    assert!(three.get_f64(&[f.fmu.vr("beta_pitch[1]")], 7).is_err());
}

#[test]
fn dependencies_follow_the_description() {
    for f in all3() {
        let i = Instance3::new(f);
        let outputs = f.variables_with("causality=\"output\"");
        let (name, vr, _) = outputs[0].clone();
        let mut n = usize::MAX;
        // SAFETY: valid out-pointer.
        i.expect(
            unsafe { (f.api.get_number_of_variable_dependencies)(i.c, vr, &mut n) },
            OK,
            "initial",
        );
        let listed = initial_dependencies(&f.xml, vr);
        if let Some(listed) = &listed {
            assert_eq!(n, listed.len(), "{}: {name}", f.fmu.id);
            let mut ind = vec![0u32; n];
            let (mut e1, mut e2, mut kinds) = (vec![9usize; n], vec![9usize; n], vec![0i32; n]);
            // SAFETY: arrays of n elements.
            let s = unsafe {
                (f.api.get_variable_dependencies)(
                    i.c,
                    vr,
                    e1.as_mut_ptr(),
                    ind.as_mut_ptr(),
                    e2.as_mut_ptr(),
                    kinds.as_mut_ptr(),
                    n,
                )
            };
            i.expect(s, OK, "fmi3GetVariableDependencies");
            assert_eq!(&ind, listed);
            assert!(kinds.iter().all(|&k| k == 5) && e1.iter().chain(&e2).all(|&e| e == 0));
        }
        i.init();
        // SAFETY: valid out-pointer.
        i.expect(
            unsafe { (f.api.get_number_of_variable_dependencies)(i.c, vr, &mut n) },
            OK,
            "step mode",
        );
        assert_eq!(
            n, 0,
            "{}: {name} after initialisation (Output dependencies=\"\")",
            f.fmu.id
        );
        let (_, param, _) = f.variables_with("causality=\"parameter\"")[0].clone();
        // SAFETY: valid out-pointer.
        i.expect(
            unsafe { (f.api.get_number_of_variable_dependencies)(i.c, param, &mut n) },
            ERROR,
            "a parameter",
        );
    }
}

/// The `dependencies` of the InitialUnknown `vr` in the 3.0 description, if listed.
fn initial_dependencies(xml: &str, vr: u32) -> Option<Vec<u32>> {
    let key = format!("<InitialUnknown valueReference=\"{vr}\"");
    let line = xml.lines().find(|l| l.contains(&key))?;
    let a = line.find("dependencies=\"")? + "dependencies=\"".len();
    let list = &line[a..a + line[a..].find('"')?];
    Some(
        list.split_whitespace()
            .map(|v| v.parse().unwrap())
            .collect(),
    )
}

#[test]
fn fmu_states_round_trip_and_tampered_or_foreign_ones_are_refused() {
    for f in all3() {
        let i = Instance3::new(f);
        i.init();
        for k in 0..5 {
            i.expect(i.step(k as f64 * 1e-3, 1e-3).0, OK, "step");
        }
        let state = i.get_state();
        let bytes = i.serialize(state);
        let outputs: Vec<u32> = f
            .variables_with("causality=\"output\"")
            .iter()
            .filter(|(_, vr, n)| i.get_f64(&[*vr], *n).is_ok())
            .map(|(_, vr, _)| *vr)
            .collect();
        let n: usize = f
            .variables_with("causality=\"output\"")
            .iter()
            .filter(|(_, vr, _)| outputs.contains(vr))
            .map(|(_, _, n)| n)
            .sum();
        for k in 5..10 {
            i.expect(i.step(k as f64 * 1e-3, 1e-3).0, OK, "step");
        }
        let straight = i.get_f64(&outputs, n).unwrap();
        let (s, restored) = i.deserialize(&bytes);
        i.expect(s, OK, "deserialize");
        // SAFETY: a state of this instance.
        i.expect(
            unsafe { (f.api.set_fmu_state)(i.c, restored) },
            OK,
            "set state",
        );
        for k in 5..10 {
            i.expect(i.step(k as f64 * 1e-3, 1e-3).0, OK, "step after restore");
        }
        let again = i.get_f64(&outputs, n).unwrap();
        assert_eq!(
            straight.iter().map(|x| x.to_bits()).collect::<Vec<_>>(),
            again.iter().map(|x| x.to_bits()).collect::<Vec<_>>()
        );
        let mut tampered = bytes.clone();
        let mid = tampered.len() / 2;
        tampered[mid] ^= 0x40;
        i.expect(i.deserialize(&tampered).0, ERROR, "a tampered state");
        i.assert_logged(ERROR, "checksum");
        // A state serialised through FMI 2.0 is not an FMI 3.0 state.
        let two = Instance::new(f.fmu);
        let bytes2 = two.serialize(two.get_state());
        i.expect(i.deserialize(&bytes2).0, ERROR, "a 2.0 state");
        i.assert_logged(ERROR, "wrong magic");
        // A state of another instance is refused.
        let other = Instance3::new(f);
        // SAFETY: a state pointer of another instance: refused without being read.
        i.expect(
            unsafe { (f.api.set_fmu_state)(other.c, state) },
            ERROR,
            "a foreign state",
        );
    }
}
