//! The FMI 2.0 calls of both packaged FMUs, driven as an importer drives them:
//! instantiation, logging, call sequence, value access, stepping, reset, FMU state.

use std::ffi::{c_int, CString};
use std::ptr;

use fmi2::types::FmuStatePtr;
use fmi2_description::model::{Causality, StartValue, VarType};
use fmu_conformance::*;

const H: f64 = 1e-3;

/// A parameter each FMU accepts being changed (for "set before SetupExperiment").
fn tweakable_parameter(fmu: &Fmu) -> (&str, f64) {
    let name = match fmu.id {
        CONTROLLER => "kp",
        PLANT => return ("d_x", 0.1),
        // Any other FMU: a parameter with min > 0, raised by 1 %.
        _ => fmu.positive_parameter(),
    };
    match fmu.var(name).start() {
        Some(StartValue::Real(s)) => (name, 1.01 * s),
        other => panic!("{}: {name} start {other:?}", fmu.id),
    }
}

#[test]
fn export_list_resolves_and_versions_are_fmi_2_0_default() {
    for fmu in all() {
        // Loading resolved every name of FMI2_CS_FUNCTIONS with its C type.
        assert_eq!(FMI2_CS_FUNCTIONS.len(), 34);
        assert_eq!(fmu.version(), "2.0", "{}", fmu.id);
        assert_eq!(fmu.types_platform(), "default", "{}", fmu.id);
        assert_eq!(
            fmu.library_path.file_name().unwrap().to_str().unwrap(),
            format!("{}.so", fmu.id)
        );
    }
}

#[test]
fn instantiate_with_wrong_guid_returns_null_and_logs_why() {
    for fmu in all() {
        let sink = Sink::new();
        // '%' and '#' in user text must arrive literally (the FMU passes "%s", msg).
        let guid = c"{wrong-guid-%d%x%%#}";
        let c = fmu.instantiate_raw(Some(c"i"), CS, Some(guid), None, &sink, false);
        assert!(c.is_null(), "{}", fmu.id);
        let hits = sink.find("wrong GUID {wrong-guid-%d%x%%#}");
        assert_eq!(hits.len(), 1, "{}: {:#?}", fmu.id, sink.entries());
        assert_eq!(hits[0].status, ERROR);
        assert_eq!(hits[0].category.as_deref(), Some("logStatusError"));
        // The other FMU's GUID is wrong too.
        let other = CString::new(fmu.other().guid()).unwrap();
        let c = fmu.instantiate_raw(Some(c"i"), CS, Some(&other), None, &sink, false);
        assert!(c.is_null());
        // NULL GUID.
        let c = fmu.instantiate_raw(Some(c"i"), CS, None, None, &sink, false);
        assert!(c.is_null());
        assert!(
            !sink.find("wrong GUID NULL").is_empty(),
            "{:#?}",
            sink.entries()
        );
    }
}

#[test]
fn instantiate_with_null_or_empty_name_returns_null_and_logs_why() {
    for fmu in all() {
        let guid = CString::new(fmu.guid()).unwrap();
        let sink = Sink::new();
        let c = fmu.instantiate_raw(None, CS, Some(&guid), None, &sink, false);
        assert!(c.is_null(), "{}", fmu.id);
        assert!(!sink.find("instanceName is NULL").is_empty());
        let c = fmu.instantiate_raw(Some(c""), CS, Some(&guid), None, &sink, false);
        assert!(c.is_null(), "{}", fmu.id);
        assert!(!sink.find("instanceName is empty").is_empty());
        assert!(sink.entries().iter().all(|e| e.status == ERROR));
    }
}

#[test]
fn instantiate_model_exchange_or_unknown_type_returns_null() {
    for fmu in all() {
        let guid = CString::new(fmu.guid()).unwrap();
        let sink = Sink::new();
        let c = fmu.instantiate_raw(Some(c"me"), ME, Some(&guid), None, &sink, true);
        assert!(c.is_null(), "{}", fmu.id);
        assert!(
            !sink.find("co-simulation only").is_empty(),
            "{:#?}",
            sink.entries()
        );
        let c = fmu.instantiate_raw(Some(c"x"), 7, Some(&guid), None, &sink, true);
        assert!(c.is_null());
        assert!(!sink.find("fmuType = 7").is_empty());
    }
}

#[test]
fn instantiate_without_callbacks_or_logger_returns_null() {
    for fmu in all() {
        let guid = CString::new(fmu.guid()).unwrap();
        // SAFETY: NULL callbacks must be refused, not dereferenced.
        let c = unsafe {
            (fmu.api.instantiate)(
                c"i".as_ptr(),
                CS,
                guid.as_ptr(),
                ptr::null(),
                ptr::null(),
                0,
                0,
            )
        };
        assert!(c.is_null(), "{}", fmu.id);
        let sink = Sink::new();
        let mut cb = callbacks(&sink);
        cb.logger = None;
        // SAFETY: valid callbacks struct with a NULL logger.
        let c = unsafe {
            (fmu.api.instantiate)(c"i".as_ptr(), CS, guid.as_ptr(), ptr::null(), &cb, 0, 0)
        };
        assert!(c.is_null(), "{}", fmu.id);
    }
}

#[test]
fn illegal_call_sequences_return_error_and_log_illegal_call_sequence() {
    for fmu in all() {
        let i = Instance::new(fmu);
        i.expect(i.step(0.0, H), ERROR, "fmi2DoStep before init");
        i.assert_logged(
            ERROR,
            "illegal call sequence: fmi2DoStep in state Instantiated",
        );
        i.expect(i.exit(), ERROR, "fmi2ExitInitializationMode before Enter");
        i.assert_logged(ERROR, "illegal call sequence: fmi2ExitInitializationMode");
        i.expect(i.terminate(), ERROR, "fmi2Terminate before init");
        i.expect(i.setup(0.0, None), OK, "fmi2SetupExperiment");
        i.expect(i.enter(), OK, "fmi2EnterInitializationMode");
        i.expect(i.step(0.0, H), ERROR, "fmi2DoStep in initialization mode");
        i.assert_logged(
            ERROR,
            "illegal call sequence: fmi2DoStep in state InitializationMode",
        );
        i.expect(i.enter(), ERROR, "second fmi2EnterInitializationMode");
        i.expect(i.exit(), OK, "fmi2ExitInitializationMode");
        i.expect(i.setup(0.0, None), ERROR, "fmi2SetupExperiment after init");
        i.expect(i.exit(), ERROR, "second fmi2ExitInitializationMode");
        // The illegal calls left the instance usable.
        i.expect(i.step(0.0, H), OK, "fmi2DoStep");
        i.expect(i.terminate(), OK, "fmi2Terminate");
        i.expect(i.step(H, H), ERROR, "fmi2DoStep after terminate");
        i.assert_logged(
            ERROR,
            "illegal call sequence: fmi2DoStep in state Terminated",
        );
        let vr = fmu.vrs(VarType::Real)[0];
        i.expect(i.set_real(vr, 0.0), ERROR, "fmi2SetReal after terminate");
        // Reads stay legal after terminate.
        i.snapshot();
    }
}

#[test]
fn fixed_parameters_cannot_be_set_after_initialization() {
    for fmu in all() {
        let (name, value) = tweakable_parameter(fmu);
        let i = Instance::new(fmu);
        i.init();
        i.expect(i.set_real_named(name, value), ERROR, "fmi2SetReal(fixed)");
        i.assert_logged(ERROR, &format!("variable '{name}'"));
        // Inputs can still be set.
        let input = fmu.vars_with(fmi2_description::model::Causality::Input)[0];
        let v = match input.start() {
            Some(StartValue::Real(s)) => s,
            other => panic!("{other:?}"),
        };
        i.expect(
            i.set_real(input.value_reference, v),
            OK,
            "fmi2SetReal(input)",
        );
        i.expect(i.step(0.0, H), OK, "fmi2DoStep");
    }
}

#[test]
fn inputs_and_parameters_set_before_setup_experiment_are_accepted() {
    for fmu in all() {
        for stop in [None, Some(93.0)] {
            let i = Instance::new(fmu);
            let (name, value) = tweakable_parameter(fmu);
            i.expect(i.set_real_named(name, value), OK, "fmi2SetReal(parameter)");
            let input = fmu.vars_with(fmi2_description::model::Causality::Input)[0];
            i.expect(
                i.set_real(input.value_reference, 0.0125),
                OK,
                "fmi2SetReal(input)",
            );
            i.expect(i.setup(0.0, stop), OK, "fmi2SetupExperiment");
            i.expect(i.enter(), OK, "fmi2EnterInitializationMode");
            i.expect(i.exit(), OK, "fmi2ExitInitializationMode");
            assert_eq!(i.real(name), value, "{}: {name}", fmu.id);
            assert_eq!(i.get_real(input.value_reference), 0.0125);
            i.expect(i.step(0.0, H), OK, "fmi2DoStep");
        }
    }
}

#[test]
fn unknown_value_references_give_error() {
    for fmu in all() {
        let i = Instance::new(fmu);
        let bad = fmu.unknown_vr();
        let good = fmu.vrs(VarType::Real)[0];
        assert_eq!(i.get_reals(&[bad]), Err(ERROR), "{}", fmu.id);
        assert_eq!(i.get_reals(&[good, bad]), Err(ERROR));
        i.assert_logged(ERROR, &format!("unknown value reference {bad}"));
        assert_eq!(i.get_integers(&[bad]), Err(ERROR));
        assert_eq!(i.get_booleans(&[bad]), Err(ERROR));
        i.expect(i.set_real(bad, 1.0), ERROR, "fmi2SetReal(unknown)");
        i.expect(i.set_integer(bad, 1), ERROR, "fmi2SetInteger(unknown)");
        i.expect(i.set_boolean(bad, true), ERROR, "fmi2SetBoolean(unknown)");
        let mut s: *const std::ffi::c_char = ptr::null();
        // SAFETY: one VR, one output slot.
        let st = unsafe { (fmu.api.get_string)(i.c, &bad, 1, &mut s) };
        i.expect(st, ERROR, "fmi2GetString(unknown)");
        let v = c"x".as_ptr();
        // SAFETY: one VR, one string.
        let st = unsafe { (fmu.api.set_string)(i.c, &bad, 1, &v) };
        i.expect(st, ERROR, "fmi2SetString(unknown)");
        // The instance is fine afterwards.
        i.init();
        i.expect(i.step(0.0, H), OK, "fmi2DoStep");
    }
}

#[test]
fn zero_length_value_arrays_are_ok() {
    for fmu in all() {
        let i = Instance::new(fmu);
        let api = &fmu.api;
        for phase in 0..2 {
            // SAFETY: nvr = 0: the arrays are not touched (NULL is allowed).
            unsafe {
                assert_eq!((api.get_real)(i.c, ptr::null(), 0, ptr::null_mut()), OK);
                assert_eq!((api.get_integer)(i.c, ptr::null(), 0, ptr::null_mut()), OK);
                assert_eq!((api.get_boolean)(i.c, ptr::null(), 0, ptr::null_mut()), OK);
                assert_eq!((api.get_string)(i.c, ptr::null(), 0, ptr::null_mut()), OK);
                assert_eq!((api.set_real)(i.c, ptr::null(), 0, ptr::null()), OK);
                assert_eq!((api.set_integer)(i.c, ptr::null(), 0, ptr::null()), OK);
                assert_eq!((api.set_boolean)(i.c, ptr::null(), 0, ptr::null()), OK);
                assert_eq!((api.set_string)(i.c, ptr::null(), 0, ptr::null()), OK);
            }
            if phase == 0 {
                i.init();
            }
        }
        // NULL arrays with nvr > 0 are an error, not a crash.
        // SAFETY: the FMU must check the NULL before reading.
        let st = unsafe { (api.get_real)(i.c, ptr::null(), 1, ptr::null_mut()) };
        i.expect(st, ERROR, "fmi2GetReal(NULL, 1)");
    }
}

#[test]
fn reads_before_initialization_return_xml_start_values() {
    for fmu in all() {
        let i = Instance::new(fmu);
        for v in fmu.variables() {
            let vr = v.value_reference;
            // FMI 2.0: every input and parameter declares a start value, so none is skipped.
            if matches!(v.causality, Causality::Input | Causality::Parameter) {
                assert!(v.start().is_some(), "{}: {} has no start", fmu.id, v.name);
            }
            match v.start() {
                Some(StartValue::Real(s)) => {
                    assert_eq!(i.get_real(vr), s, "{}: {}", fmu.id, v.name);
                }
                Some(StartValue::Integer(s)) => {
                    assert_eq!(i.get_integers(&[vr]), Ok(vec![s]), "{}: {}", fmu.id, v.name);
                }
                Some(StartValue::Boolean(s)) => {
                    assert_eq!(
                        i.get_booleans(&[vr]),
                        Ok(vec![s as c_int]),
                        "{}: {}",
                        fmu.id,
                        v.name
                    );
                }
                Some(StartValue::String(_)) => panic!("no String variables expected"),
                None => continue,
            }
        }
        // Same in initialization mode.
        i.expect(i.setup(0.0, None), OK, "fmi2SetupExperiment");
        i.expect(i.enter(), OK, "fmi2EnterInitializationMode");
        for v in fmu.variables() {
            if let Some(StartValue::Real(s)) = v.start() {
                assert_eq!(i.get_real(v.value_reference), s, "{}: {}", fmu.id, v.name);
            }
        }
    }
}

#[test]
fn every_declared_variable_is_readable_after_init_and_after_each_step() {
    for fmu in all() {
        let i = Instance::new(fmu);
        let n = fmu.variables().len();
        assert_eq!(i.snapshot().len(), n);
        i.init();
        assert_eq!(i.snapshot().len(), n);
        let runs = i.run(0.0, H, 25, 0.0);
        assert!(runs.iter().all(|s| s.len() == n));
        // One by one, too, and every Real is a finite number.
        for v in fmu.variables() {
            let vr = v.value_reference;
            match v.var_type().unwrap() {
                VarType::Real => {
                    let x = i.get_real(vr);
                    assert!(x.is_finite(), "{}: {} = {x}", fmu.id, v.name);
                }
                VarType::Integer => {
                    // The integer variables are parameters: after init and steps they still
                    // read as set (here: their start values), within their declared range.
                    let x = i.get_integers(&[vr]).unwrap()[0];
                    let int = v.integer.as_ref().unwrap();
                    assert_eq!(Some(x), int.start, "{}: {}", fmu.id, v.name);
                    assert!(
                        int.min.is_none_or(|m| x >= m),
                        "{}: {} = {x}",
                        fmu.id,
                        v.name
                    );
                    assert!(
                        int.max.is_none_or(|m| x <= m),
                        "{}: {} = {x}",
                        fmu.id,
                        v.name
                    );
                }
                VarType::Boolean => {
                    let b = i.get_booleans(&[vr]).unwrap()[0];
                    assert!(b == 0 || b == 1, "{}: {} = {b}", fmu.id, v.name);
                }
                VarType::String => panic!("no String variables expected"),
            }
        }
    }
}

#[test]
fn messages_arrive_literally_with_instance_name_environment_and_declared_category() {
    for fmu in all() {
        let name = "inst %s%d%x%%# ü";
        let a = Instance::with(
            fmu,
            Opts {
                name,
                logging_on: true,
                ..Opts::default()
            },
        );
        let b = Instance::with(
            fmu,
            Opts {
                name: "other",
                logging_on: true,
                ..Opts::default()
            },
        );
        b.sink.clear();
        // User text inside a message: an unknown log category name.
        let cat = c"log%d%x%%#Nope";
        a.expect(
            a.set_debug_logging(true, &[cat]),
            ERROR,
            "fmi2SetDebugLogging(unknown category)",
        );
        a.assert_logged(ERROR, "unknown log category 'log%d%x%%#Nope'");
        a.init();
        let log = a.log();
        assert!(!log.is_empty());
        let declared = fmu.log_categories();
        for e in &log {
            // The test logger only records through the environment pointer it was given, so
            // each entry proves the FMU passed our componentEnvironment back.
            assert_eq!(e.instance.as_deref(), Some(name), "{}: {e:?}", fmu.id);
            let c = e.category.as_deref().expect("non-NULL category");
            assert!(
                declared.iter().any(|d| d == c),
                "{}: undeclared {c}",
                fmu.id
            );
        }
        // Nothing of a's arrived at b's environment.
        assert!(b.log().is_empty(), "{}: {:#?}", fmu.id, b.log());
    }
}

#[test]
fn errors_are_logged_with_debug_logging_off_and_events_only_when_on() {
    for fmu in all() {
        let quiet = Instance::new(fmu);
        quiet.init();
        assert!(
            quiet.log().is_empty(),
            "{}: logging off but got {:#?}",
            fmu.id,
            quiet.log()
        );
        let bad = fmu.unknown_vr();
        assert_eq!(quiet.get_reals(&[bad]), Err(ERROR));
        let log = quiet.log();
        assert_eq!(log.len(), 1, "{:#?}", log);
        assert_eq!(log[0].status, ERROR);
        assert_eq!(log[0].category.as_deref(), Some("logStatusError"));
        // Switching debug logging off explicitly keeps errors.
        quiet.expect(
            quiet.set_debug_logging(false, &[]),
            OK,
            "fmi2SetDebugLogging",
        );
        quiet.sink.clear();
        quiet.expect(quiet.step(0.0, -1.0), ERROR, "fmi2DoStep(h < 0)");
        assert_eq!(quiet.log().len(), 1);

        let loud = Instance::with(
            fmu,
            Opts {
                logging_on: true,
                ..Opts::default()
            },
        );
        loud.init();
        loud.assert_logged(OK, "exited initialization mode");
        let events = loud.sink.find("exited initialization mode");
        assert_eq!(events[0].category.as_deref(), Some("logEvents"));
        // Selective switch-off of logEvents.
        loud.expect(
            loud.set_debug_logging(false, &[c"logEvents"]),
            OK,
            "fmi2SetDebugLogging(off, logEvents)",
        );
        loud.sink.clear();
        loud.expect(loud.terminate(), OK, "fmi2Terminate");
        assert!(loud.log().is_empty(), "{:#?}", loud.log());
    }
}

#[test]
fn do_step_rejects_non_positive_step_sizes() {
    for fmu in all() {
        let i = Instance::new(fmu);
        i.init();
        for h in [0.0, -1e-3, f64::NAN, f64::INFINITY] {
            i.expect(i.step(0.0, h), ERROR, &format!("fmi2DoStep(h = {h})"));
        }
        i.assert_logged(ERROR, "communicationStepSize = 0");
        i.assert_logged(ERROR, "communicationStepSize = -0.001");
        // Nothing happened: the first proper step still starts at 0.
        i.expect(i.step(0.0, H), OK, "fmi2DoStep");
    }
}

#[test]
fn do_step_rejects_a_communication_point_that_does_not_continue() {
    for fmu in all() {
        let i = Instance::new(fmu);
        i.init();
        i.expect(i.step(0.5, H), ERROR, "fmi2DoStep(t = 0.5) at start");
        i.assert_logged(ERROR, "does not continue");
        i.expect(i.step(0.0, H), OK, "fmi2DoStep(0)");
        i.expect(i.step(0.0, H), ERROR, "fmi2DoStep repeating t = 0");
        i.expect(i.step(2.0 * H, H), ERROR, "fmi2DoStep skipping a step");
        // Round-off of an importer accumulating its own time is accepted.
        i.expect(i.step(H + 1e-15, H), OK, "fmi2DoStep(t + round-off)");
        // So are varying step sizes (canHandleVariableCommunicationStepSize).
        let mut t = 2.0 * H + 1e-15;
        for h in [2.5e-4, 3e-3, 1e-4, 1e-2, 7e-4] {
            i.expect(i.step(t, h), OK, &format!("fmi2DoStep(h = {h})"));
            t += h;
        }
    }
}

#[test]
fn normal_path_returns_exactly_fmi2_ok() {
    for fmu in all() {
        let i = Instance::with(
            fmu,
            Opts {
                logging_on: true,
                resources: Some("file:///tmp/resources"),
                ..Opts::default()
            },
        );
        i.expect(
            i.set_debug_logging(true, &[c"logAll"]),
            OK,
            "fmi2SetDebugLogging",
        );
        i.expect(i.setup(0.0, Some(1.0)), OK, "fmi2SetupExperiment");
        i.expect(i.enter(), OK, "fmi2EnterInitializationMode");
        i.expect(i.exit(), OK, "fmi2ExitInitializationMode");
        let mut t = 0.0;
        for k in 0..100 {
            i.drive_inputs(k, 1.0);
            i.expect(i.step(t, H), OK, "fmi2DoStep");
            t += H;
            i.snapshot();
        }
        let s = i.get_state();
        i.serialize(s);
        i.expect(i.set_state(s), OK, "fmi2SetFMUstate");
        i.free_state(s);
        i.expect(i.terminate(), OK, "fmi2Terminate");
        i.expect(i.reset(), OK, "fmi2Reset");
        assert!(
            i.log().iter().all(|e| e.status == OK),
            "{}: non-OK messages on the normal path: {:#?}",
            fmu.id,
            i.log()
        );
    }
}

/// Parameter change, init, a driven run; everything read back after each step.
fn scripted_run(i: &Instance) -> Vec<Vec<u64>> {
    let (name, value) = tweakable_parameter(i.fmu);
    i.expect(i.set_real_named(name, value), OK, "fmi2SetReal(parameter)");
    i.init();
    let mut out = vec![i.snapshot()];
    out.extend(i.run(0.0, H, 60, 0.3));
    out
}

#[test]
fn reset_restores_start_values_and_a_second_run_reproduces_the_first_bit_for_bit() {
    for fmu in all() {
        let i = Instance::new(fmu);
        let start = i.snapshot();
        let first = scripted_run(&i);
        i.expect(i.terminate(), OK, "fmi2Terminate");
        i.expect(i.reset(), OK, "fmi2Reset");
        assert_eq!(i.snapshot(), start, "{}: start values not restored", fmu.id);
        let second = scripted_run(&i);
        assert!(
            first == second,
            "{}: second run after reset differs",
            fmu.id
        );
        // Reset from the middle of a run (no terminate) too.
        i.expect(i.reset(), OK, "fmi2Reset");
        assert_eq!(i.snapshot(), start);
        assert!(scripted_run(&i) == first);
        // And a fresh instance agrees.
        let fresh = Instance::new(fmu);
        assert!(scripted_run(&fresh) == first);
    }
}

#[test]
fn fmu_state_get_step_set_step_reproduces() {
    for fmu in all() {
        let i = Instance::new(fmu);
        i.init();
        i.run(0.0, H, 10, 0.0);
        let at = i.snapshot();
        let s = i.get_state();
        let t0 = 10.0 * H;
        let a = i.run(t0, H, 30, 2.0);
        i.expect(i.set_state(s), OK, "fmi2SetFMUstate");
        assert_eq!(i.snapshot(), at, "{}: state not restored", fmu.id);
        let b = i.run(t0, H, 30, 2.0);
        assert!(a == b, "{}: replay from FMU state differs", fmu.id);
        // Overwrite the same state with a later one (GetFMUstate with *state != NULL).
        let mut slot = s;
        // SAFETY: slot holds our state.
        let st = unsafe { (fmu.api.get_fmu_state)(i.c, &mut slot) };
        i.expect(st, OK, "fmi2GetFMUstate(reuse)");
        assert_eq!(slot, s, "the existing state is updated in place");
        let later = i.snapshot();
        i.run(t0 + 30.0 * H, H, 5, 0.0);
        i.expect(i.set_state(slot), OK, "fmi2SetFMUstate");
        assert_eq!(i.snapshot(), later);
        i.free_state(slot);
    }
}

#[test]
fn serialized_state_restored_into_a_fresh_instance_gives_identical_outputs() {
    for fmu in all() {
        let a = Instance::new(fmu);
        a.init();
        a.run(0.0, H, 15, 0.5);
        let s = a.get_state();
        let bytes = a.serialize(s);
        a.free_state(s);
        let at = a.snapshot();
        let t0 = 15.0 * H;
        let rest_a = a.run(t0, H, 25, 4.0);

        // Fresh, not even initialised.
        let b = Instance::new(fmu);
        let s = b.deserialize(&bytes).unwrap_or_else(|st| {
            panic!(
                "{}: deserialize = {}: {:#?}",
                fmu.id,
                status_name(st),
                b.log()
            )
        });
        b.expect(b.set_state(s), OK, "fmi2SetFMUstate");
        // Re-serialising gives the same bytes.
        assert!(b.serialize(s) == bytes);
        b.free_state(s);
        assert_eq!(b.snapshot(), at, "{}", fmu.id);
        let rest_b = b.run(t0, H, 25, 4.0);
        assert!(rest_a == rest_b, "{}: restored instance diverges", fmu.id);
    }
}

#[test]
fn corrupted_truncated_and_foreign_state_buffers_give_error() {
    for fmu in all() {
        let i = Instance::new(fmu);
        i.init();
        i.run(0.0, H, 3, 0.0);
        let s = i.get_state();
        let bytes = i.serialize(s);
        i.free_state(s);
        assert!(bytes.len() > 64);
        let before = i.snapshot();
        // One flipped bit anywhere: header, GUID, payload, checksum.
        for pos in [
            0,
            9,
            14,
            bytes.len() / 3,
            bytes.len() / 2,
            bytes.len() - 5,
            bytes.len() - 1,
        ] {
            for bit in [0, 7] {
                let mut bad = bytes.clone();
                bad[pos] ^= 1 << bit;
                assert_eq!(
                    i.deserialize(&bad),
                    Err(ERROR),
                    "{}: flipped bit {bit} of byte {pos} accepted",
                    fmu.id
                );
            }
        }
        i.assert_logged(ERROR, "corrupted");
        for len in [0, 1, 8, 20, bytes.len() / 2, bytes.len() - 1] {
            assert_eq!(
                i.deserialize(&bytes[..len]),
                Err(ERROR),
                "{}: truncated to {len} accepted",
                fmu.id
            );
        }
        let mut longer = bytes.clone();
        longer.push(0);
        assert_eq!(i.deserialize(&longer), Err(ERROR), "{}: extended", fmu.id);
        // The other FMU's buffer.
        let o = Instance::new(fmu.other());
        o.init();
        let os = o.get_state();
        let foreign = o.serialize(os);
        assert_eq!(i.deserialize(&foreign), Err(ERROR), "{}: foreign", fmu.id);
        i.assert_logged(ERROR, "belongs to another FMU");
        // The other FMU's in-memory state pointer.
        i.expect(i.set_state(os), ERROR, "fmi2SetFMUstate(foreign)");
        o.free_state(os);
        // Garbage bytes.
        assert_eq!(i.deserialize(&vec![0xA5; bytes.len()]), Err(ERROR));
        // Nothing of it touched the instance.
        assert_eq!(i.snapshot(), before);
        i.expect(i.step(3.0 * H, H), OK, "fmi2DoStep");
    }
}

#[test]
fn freeing_a_null_state_is_harmless() {
    for fmu in all() {
        let i = Instance::new(fmu);
        let mut s: FmuStatePtr = ptr::null_mut();
        // SAFETY: pointer to a NULL state.
        let st = unsafe { (fmu.api.free_fmu_state)(i.c, &mut s) };
        i.expect(st, OK, "fmi2FreeFMUstate(&NULL)");
        // SAFETY: NULL pointer-to-state.
        let st = unsafe { (fmu.api.free_fmu_state)(i.c, ptr::null_mut()) };
        i.expect(st, OK, "fmi2FreeFMUstate(NULL)");
        i.expect(i.set_state(ptr::null_mut()), ERROR, "fmi2SetFMUstate(NULL)");
        i.init();
        i.expect(i.step(0.0, H), OK, "fmi2DoStep");
    }
}

#[test]
fn unsupported_calls_return_error_or_discard_with_a_message() {
    for fmu in all() {
        let i = Instance::new(fmu);
        i.init();
        i.expect(i.step(0.0, H), OK, "fmi2DoStep");
        let api = &fmu.api;
        let vr = fmu.vrs(VarType::Real)[0];
        let order: c_int = 1;
        let mut x = 0.0;
        let dv = 1.0;
        // SAFETY: valid pointers throughout (the FMU must not need them anyway).
        let results = unsafe {
            let mut st: c_int = -1;
            let mut int: c_int = 0;
            let mut b: c_int = 0;
            let mut s: *const std::ffi::c_char = ptr::null();
            [
                ("fmi2CancelStep", (api.cancel_step)(i.c)),
                ("fmi2GetStatus", (api.get_status)(i.c, 0, &mut st)),
                ("fmi2GetRealStatus", (api.get_real_status)(i.c, 2, &mut x)),
                (
                    "fmi2GetIntegerStatus",
                    (api.get_integer_status)(i.c, 0, &mut int),
                ),
                (
                    "fmi2GetBooleanStatus",
                    (api.get_boolean_status)(i.c, 3, &mut b),
                ),
                (
                    "fmi2GetStringStatus",
                    (api.get_string_status)(i.c, 1, &mut s),
                ),
                (
                    "fmi2GetDirectionalDerivative",
                    (api.get_directional_derivative)(i.c, &vr, 1, &vr, 1, &dv, &mut x),
                ),
                (
                    "fmi2SetRealInputDerivatives",
                    (api.set_real_input_derivatives)(i.c, &vr, 1, &order, &dv),
                ),
                (
                    "fmi2GetRealOutputDerivatives",
                    (api.get_real_output_derivatives)(i.c, &vr, 1, &order, &mut x),
                ),
            ]
        };
        for (name, st) in results {
            assert!(
                st == ERROR || st == DISCARD,
                "{}: {name} returned {}",
                fmu.id,
                status_name(st)
            );
            assert!(
                i.log().iter().any(|e| e.message.starts_with(name)),
                "{}: {name} logged nothing: {:#?}",
                fmu.id,
                i.log()
            );
        }
        // None of it broke the instance.
        i.expect(i.step(H, H), OK, "fmi2DoStep");
    }
}

#[test]
fn calls_with_a_null_or_foreign_component_are_refused() {
    for fmu in all() {
        // SAFETY: NULL components must be refused without dereferencing.
        unsafe {
            assert_eq!((fmu.api.do_step)(ptr::null_mut(), 0.0, H, 1), ERROR);
            assert_eq!((fmu.api.reset)(ptr::null_mut()), ERROR);
            (fmu.api.free_instance)(ptr::null_mut());
        }
        // The other FMU's instance, in the same process (both libraries are loaded).
        let o = Instance::new(fmu.other());
        // SAFETY: a live component of the other FMU; the tag/GUID check must refuse it.
        unsafe {
            assert_eq!(
                (fmu.api.enter_initialization_mode)(o.c),
                ERROR,
                "{}",
                fmu.id
            );
            let mut x = 0.0;
            let vr = 1;
            assert_eq!((fmu.api.get_real)(o.c, &vr, 1, &mut x), ERROR);
        }
        // ... which stays untouched and usable.
        o.init();
        o.expect(o.step(0.0, H), OK, "fmi2DoStep");
    }
}

#[test]
fn do_step_past_a_defined_stop_time_returns_error() {
    for fmu in all() {
        let i = Instance::new(fmu);
        i.expect(
            i.setup(0.0, Some(2.0 * H)),
            OK,
            "fmi2SetupExperiment(stop = 2 ms)",
        );
        i.expect(i.enter(), OK, "fmi2EnterInitializationMode");
        i.expect(i.exit(), OK, "fmi2ExitInitializationMode");
        i.expect(i.step(0.0, H), OK, "fmi2DoStep to 1 ms");
        // Ends at the stop time up to round-off: fine.
        i.expect(i.step(H, H + 1e-16), OK, "fmi2DoStep to 2 ms");
        i.expect(
            i.step(2.0 * H + 1e-16, H),
            ERROR,
            "fmi2DoStep past stopTime",
        );
    }
}
