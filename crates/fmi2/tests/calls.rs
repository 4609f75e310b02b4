//! Instantiation, call sequence, value access, stepping, logging, reset, panics.

mod common;

use std::ffi::{c_int, CString};
use std::ptr;

use common::toy::*;
use common::{callbacks, Fmu, Toy, CS, ME};
use fmi2::abi;
use fmi2::Status;
use fmi2_test_logger::Sink;

fn instantiate_with(
    name: *const i8,
    ty: c_int,
    guid: &str,
    cb: Option<&fmi2::types::CallbackFunctions>,
) -> fmi2::types::Component {
    let guid = CString::new(guid).unwrap();
    unsafe {
        abi::instantiate::<Toy>(
            name,
            ty,
            guid.as_ptr(),
            ptr::null(),
            cb.map_or(ptr::null(), |c| c as *const _),
            0,
            0,
        )
    }
}

fn error_messages(sink: &Sink) -> Vec<String> {
    sink.entries()
        .into_iter()
        .filter(|e| e.status == Status::Error as c_int)
        .map(|e| e.message)
        .collect()
}

#[test]
fn instantiate_refusals_return_null_after_logging() {
    let sink = Sink::new();
    let cb = callbacks(&sink);
    let name = c"inst";

    assert!(instantiate_with(name.as_ptr(), CS, "{wrong}", Some(&cb)).is_null());
    let m = error_messages(&sink);
    assert!(
        m[0].contains("wrong GUID {wrong}") && m[0].contains(GUID),
        "{m:?}"
    );

    sink.clear();
    assert!(instantiate_with(ptr::null(), CS, GUID, Some(&cb)).is_null());
    assert!(error_messages(&sink)[0].contains("instanceName is NULL"));

    sink.clear();
    assert!(instantiate_with(c"".as_ptr(), CS, GUID, Some(&cb)).is_null());
    assert!(error_messages(&sink)[0].contains("instanceName is empty"));

    sink.clear();
    assert!(instantiate_with(name.as_ptr(), ME, GUID, Some(&cb)).is_null());
    assert!(error_messages(&sink)[0].contains("co-simulation only"));

    sink.clear();
    assert!(instantiate_with(name.as_ptr(), 7, GUID, Some(&cb)).is_null());
    assert!(error_messages(&sink)[0].contains("fmuType = 7"));

    // No callbacks / no logger: NULL, nothing to log with, no crash.
    assert!(instantiate_with(name.as_ptr(), CS, GUID, None).is_null());
    let mut no_logger = cb;
    no_logger.logger = None;
    assert!(instantiate_with(name.as_ptr(), CS, GUID, Some(&no_logger)).is_null());

    // A refusal is logged even with loggingOn = false, with a non-NULL category.
    for e in sink.entries() {
        assert_eq!(e.category.as_deref(), Some("logStatusError"));
        assert!(e.instance.is_some());
    }

    // And the proper call succeeds.
    let c = instantiate_with(name.as_ptr(), CS, GUID, Some(&cb));
    assert!(!c.is_null());
    unsafe { abi::free_instance::<Toy>(c) };
}

#[test]
fn legal_sequence_and_start_values() {
    let f = Fmu::new("seq");
    // Reads before initialisation return start values.
    assert_eq!(f.get_real(VR_GAIN), 2.0);
    assert_eq!(f.get_real(VR_RATE), 0.5);
    assert_eq!(f.get_real(VR_U), 0.25);
    assert_eq!(f.get_integer(VR_COUNT), Ok(0));
    assert_eq!(f.get_integer(VR_PANIC_AT), Ok(-1));
    assert_eq!(f.get_boolean(VR_ENABLED), Ok(1));
    // Parameters and inputs right after instantiation, before SetupExperiment.
    assert_eq!(f.set_real(VR_GAIN, 3.0), Status::Ok);
    assert_eq!(f.set_real(VR_U, 1.0), Status::Ok);
    assert_eq!(f.set_boolean(VR_ENABLED, 1), Status::Ok);
    f.init(0.0);
    assert_eq!(f.get_real(VR_TWICE_GAIN), 6.0);
    assert_eq!(f.step(0.0, 0.1), Status::Ok);
    assert_eq!(f.step(0.1, 0.05), Status::Ok, "varying h is allowed");
    assert_eq!(f.get_integer(VR_COUNT), Ok(2));
    assert!(f.get_real(VR_Y) > 0.0);
    assert_eq!(f.terminate(), Status::Ok);
    assert_eq!(f.get_integer(VR_COUNT), Ok(2), "reads after terminate");
    assert!(
        f.log().is_empty(),
        "nothing logged with logging off on the normal path: {:#?}",
        f.log()
    );
}

#[test]
fn stop_time_defined_true_and_false() {
    let f = Fmu::new("stop");
    assert_eq!(
        unsafe { abi::setup_experiment::<Toy>(f.c, 1, 1e-6, 0.0, 1, 10.0) },
        Status::Ok
    );
    let g = Fmu::new("nostop");
    assert_eq!(
        unsafe { abi::setup_experiment::<Toy>(g.c, 0, 0.0, 0.0, 0, f64::NAN) },
        Status::Ok
    );
    let h = Fmu::new("badstop");
    assert_eq!(
        unsafe { abi::setup_experiment::<Toy>(h.c, 0, 0.0, 1.0, 1, 0.5) },
        Status::Error
    );
    h.assert_logged(Status::Error, "stopTime = 0.5");
}

#[test]
fn illegal_sequences() {
    let f = Fmu::new("illegal");
    assert_eq!(f.step(0.0, 0.1), Status::Error);
    f.assert_logged(
        Status::Error,
        "illegal call sequence: fmi2DoStep in state Instantiated",
    );
    assert_eq!(f.exit(), Status::Error);
    f.assert_logged(
        Status::Error,
        "illegal call sequence: fmi2ExitInitializationMode in state Instantiated",
    );
    assert_eq!(f.terminate(), Status::Error);
    assert_eq!(f.setup(0.0), Status::Ok);
    assert_eq!(f.enter(), Status::Ok);
    assert_eq!(f.setup(0.0), Status::Error);
    f.assert_logged(
        Status::Error,
        "fmi2SetupExperiment in state InitializationMode",
    );
    assert_eq!(f.enter(), Status::Error);
    assert_eq!(f.step(0.0, 0.1), Status::Error);
    f.assert_logged(Status::Error, "fmi2DoStep in state InitializationMode");
    assert_eq!(f.exit(), Status::Ok);
    assert_eq!(f.enter(), Status::Error);
    f.assert_logged(
        Status::Error,
        "fmi2EnterInitializationMode in state StepComplete",
    );
    // A rejected call changes nothing: stepping still works.
    assert_eq!(f.step(0.0, 0.1), Status::Ok);
    assert_eq!(f.terminate(), Status::Ok);
    assert_eq!(f.step(0.1, 0.1), Status::Error);
    f.assert_logged(Status::Error, "fmi2DoStep in state Terminated");
    assert_eq!(f.set_real(VR_U, 1.0), Status::Error);
    f.assert_logged(Status::Error, "fmi2SetReal in state Terminated");
    // NULL component: error, no crash.
    assert_eq!(
        unsafe { abi::do_step::<Toy>(ptr::null_mut(), 0.0, 0.1, 0) },
        Status::Error
    );
    unsafe { abi::free_instance::<Toy>(ptr::null_mut()) };
}

#[test]
fn setting_rules_follow_causality_and_variability() {
    let f = Fmu::new("rules");
    assert_eq!(f.set_real(VR_Y, 1.0), Status::Error);
    f.assert_logged(
        Status::Error,
        "variable 'y' (continuous output) cannot be set in state Instantiated",
    );
    assert_eq!(f.set_real(VR_TWICE_GAIN, 1.0), Status::Error);
    assert_eq!(f.set_integer(VR_COUNT, 5), Status::Error);
    f.init(0.0);
    assert_eq!(
        f.set_real(VR_GAIN, 5.0),
        Status::Error,
        "fixed parameter after init"
    );
    f.assert_logged(
        Status::Error,
        "variable 'gain' (fixed parameter) cannot be set in state StepComplete",
    );
    assert_eq!(f.set_boolean(VR_ENABLED, 0), Status::Error);
    assert_eq!(f.set_real(VR_RATE, 0.7), Status::Ok, "tunable parameter");
    assert_eq!(f.set_real(VR_U, 0.7), Status::Ok, "input");
    assert_eq!(f.set_integer(VR_PANIC_AT, 100), Status::Ok);
    assert_eq!(f.get_real(VR_RATE), 0.7);
    assert_eq!(f.get_real(VR_GAIN), 2.0);
}

#[test]
fn value_references_and_arrays() {
    let f = Fmu::new("vr");
    // Unknown VR for the type (3 is a Real VR, not an Integer one).
    assert_eq!(f.get_reals(&[VR_GAIN, 99]), Err(Status::Error));
    f.assert_logged(Status::Error, "fmi2GetReal: unknown value reference 99");
    assert_eq!(f.get_integer(3), Err(Status::Error));
    f.assert_logged(Status::Error, "fmi2GetInteger: unknown value reference 3");
    assert_eq!(f.set_real(42, 1.0), Status::Error);
    f.assert_logged(Status::Error, "fmi2SetReal: unknown value reference 42");
    // Several at once, in the caller's order.
    assert_eq!(
        f.get_reals(&[VR_U, VR_GAIN, VR_RATE]),
        Ok(vec![0.25, 2.0, 0.5])
    );
    // nvr = 0 is fine, even with NULL arrays.
    unsafe {
        assert_eq!(
            abi::get_real::<Toy>(f.c, ptr::null(), 0, ptr::null_mut()),
            Status::Ok
        );
        assert_eq!(
            abi::set_real::<Toy>(f.c, ptr::null(), 0, ptr::null()),
            Status::Ok
        );
        assert_eq!(
            abi::get_string::<Toy>(f.c, ptr::null(), 0, ptr::null_mut()),
            Status::Ok
        );
        // NULL arrays with nvr > 0 are an error.
        let vr = VR_GAIN;
        assert_eq!(
            abi::get_real::<Toy>(f.c, &vr, 1, ptr::null_mut()),
            Status::Error
        );
        assert_eq!(
            abi::set_real::<Toy>(f.c, ptr::null(), 1, &1.0),
            Status::Error
        );
    }
    f.assert_logged(Status::Error, "NULL array with nvr > 0");
    // Strings: declared but unsupported, and named.
    let mut s: fmi2::types::FmiString = ptr::null();
    assert_eq!(
        unsafe { abi::get_string::<Toy>(f.c, &VR_LABEL, 1, &mut s) },
        Status::Error
    );
    f.assert_logged(Status::Error, "string variable 'label' is not supported");
    assert_eq!(
        unsafe { abi::get_string::<Toy>(f.c, &7, 1, &mut s) },
        Status::Error
    );
    f.assert_logged(Status::Error, "fmi2GetString: unknown value reference 7");
}

#[test]
fn model_errors_name_the_variable() {
    let f = Fmu::new("nan");
    assert_eq!(f.set_real(VR_U, f64::NAN), Status::Error);
    f.assert_logged(Status::Error, "fmi2SetReal: u = NaN: must be finite");
    assert_eq!(f.set_real(VR_RATE, f64::INFINITY), Status::Error);
    f.assert_logged(Status::Error, "rate = inf: must be finite");
    assert_eq!(f.get_real(VR_U), 0.25, "rejected value not applied");

    let g = Fmu::new("badparam");
    assert_eq!(g.set_real(VR_GAIN, -1.0), Status::Ok);
    assert_eq!(g.setup(0.0), Status::Ok);
    assert_eq!(g.enter(), Status::Ok);
    assert_eq!(g.exit(), Status::Error);
    g.assert_logged(
        Status::Error,
        "fmi2ExitInitializationMode: gain = -1: must be > 0",
    );
    // Error state: stepping refused, reset recovers.
    assert_eq!(g.step(0.0, 0.1), Status::Error);
    g.assert_logged(Status::Error, "fmi2DoStep in state Error");
    assert_eq!(g.reset(), Status::Ok);
    assert_eq!(g.get_real(VR_GAIN), 2.0);
    g.init(0.0);
}

#[test]
fn do_step_checks_step_and_time() {
    let f = Fmu::new("step");
    f.init(1.0);
    for h in [0.0, -0.1, f64::NAN, f64::INFINITY] {
        assert_eq!(f.step(1.0, h), Status::Error, "h = {h}");
    }
    f.assert_logged(
        Status::Error,
        "communicationStepSize = 0: must be finite and > 0",
    );
    f.assert_logged(Status::Error, "communicationStepSize = -0.1");
    assert_eq!(
        f.step(0.0, 0.1),
        Status::Error,
        "does not start at startTime"
    );
    f.assert_logged(
        Status::Error,
        "currentCommunicationPoint = 0.0 does not continue the last step, which ended at 1.0",
    );
    assert_eq!(f.step(1.0, 0.1), Status::Ok);
    assert_eq!(f.step(1.2, 0.1), Status::Error, "gap");
    assert_eq!(f.step(1.05, 0.1), Status::Error, "overlap");
    assert_eq!(f.step(f64::NAN, 0.1), Status::Error);
    // Round-off of an importer that keeps its own clock is accepted.
    let t = (1.0 + 0.1) * (1.0 + 1e-12);
    assert_ne!(t, 1.0 + 0.1);
    assert_eq!(f.step(t, 0.1), Status::Ok);
    // Many small steps accumulated by the importer.
    let mut t = 1.0 + 0.1 + 0.1;
    for _ in 0..1000 {
        assert_eq!(f.step(t, 0.001), Status::Ok);
        t += 0.001;
    }
    assert_eq!(f.get_integer(VR_COUNT), Ok(1002));
}

#[test]
fn logging_is_literal_and_filtered() {
    let sink = Sink::new();
    let cb = callbacks(&sink);
    let name = CString::new("log %s %d #1").unwrap();
    // A GUID with printf directives: the refusal message echoes it.
    let guid = CString::new("%s %d # %n %%").unwrap();
    let c = unsafe {
        abi::instantiate::<Toy>(name.as_ptr(), CS, guid.as_ptr(), ptr::null(), &cb, 0, 0)
    };
    assert!(c.is_null());
    let e = &sink.entries()[0];
    assert!(
        e.message.contains("wrong GUID %s %d # %n %%"),
        "{}",
        e.message
    );
    assert_eq!(e.instance.as_deref(), Some("log %s %d #1"));

    // Debug logging: events only when enabled; errors always.
    let (c, sink) = Fmu::try_new("dbg", false, None);
    let f = Fmu { c, sink };
    f.init(0.0);
    assert!(f.log().is_empty());
    assert_eq!(f.set_debug_logging(true, &[c"logEvents"]), Status::Ok);
    assert_eq!(f.terminate(), Status::Ok);
    let log = f.log();
    assert_eq!(log.len(), 1, "{log:#?}");
    assert_eq!(log[0].category.as_deref(), Some("logEvents"));
    assert_eq!(log[0].status, Status::Ok as c_int);
    assert!(log[0].message.contains("terminated"));
    assert_eq!(f.set_debug_logging(true, &[c"logBogus"]), Status::Error);
    f.assert_logged(Status::Error, "unknown log category 'logBogus'");
    assert_eq!(f.set_debug_logging(false, &[]), Status::Ok);
    f.sink.clear();
    assert_eq!(f.reset(), Status::Ok);
    assert!(f.log().is_empty(), "events off again");
    assert_eq!(f.step(0.0, 1.0), Status::Error);
    assert_eq!(f.log().len(), 1, "errors are logged with debug logging off");

    // loggingOn at instantiation turns everything on; the environment is passed through.
    let (c, sink) = Fmu::try_new("on", true, None);
    let g = Fmu { c, sink };
    let log = g.log();
    assert!(
        log.iter().any(|e| e.message.contains("instantiated toy")),
        "{log:#?}"
    );
    assert!(log
        .iter()
        .all(|e| e.instance.as_deref() == Some("on") && e.category.is_some()));
}

#[test]
fn resource_uri_is_decoded() {
    let f = Fmu::new("res");
    assert_eq!(f.model().resources, Some("/tmp/toy res".into()));
    // Not a file URI: warning (when logging is on), and no resources.
    let (c, sink) = Fmu::try_new("badres", true, Some("http://example.org/x"));
    let g = Fmu { c, sink };
    assert_eq!(g.model().resources, None);
    g.assert_logged(Status::Warning, "is not a file: URI");
}

#[test]
fn reset_reproduces_the_first_run_bit_for_bit() {
    let f = Fmu::new("reset");
    assert_eq!(f.set_real(VR_GAIN, 1.5), Status::Ok);
    f.init(0.0);
    let first = f.run(0.0, 0.01, 200);
    let res_before = f.model().resources.clone();
    assert_eq!(f.reset(), Status::Ok);
    assert_eq!(f.get_real(VR_GAIN), 2.0, "start values restored");
    assert_eq!(f.get_integer(VR_COUNT), Ok(0));
    assert_eq!(f.model().resources, res_before, "same resources");
    assert_eq!(f.set_real(VR_GAIN, 1.5), Status::Ok);
    f.init(0.0);
    assert_eq!(f.run(0.0, 0.01, 200), first);
    // And equals a fresh instance.
    let g = Fmu::new("fresh");
    assert_eq!(g.set_real(VR_GAIN, 1.5), Status::Ok);
    g.init(0.0);
    assert_eq!(g.run(0.0, 0.01, 200), first);
}

#[test]
fn unsupported_calls_answer_with_a_message() {
    let f = Fmu::new("unsup");
    f.init(0.0);
    unsafe {
        assert_eq!(abi::cancel_step::<Toy>(f.c), Status::Error);
        assert_eq!(
            abi::get_directional_derivative::<Toy>(
                f.c,
                ptr::null(),
                0,
                ptr::null(),
                0,
                ptr::null(),
                ptr::null_mut()
            ),
            Status::Error
        );
        assert_eq!(
            abi::set_real_input_derivatives::<Toy>(f.c, ptr::null(), 0, ptr::null(), ptr::null()),
            Status::Error
        );
        assert_eq!(
            abi::get_real_output_derivatives::<Toy>(
                f.c,
                ptr::null(),
                0,
                ptr::null(),
                ptr::null_mut()
            ),
            Status::Error
        );
        let mut st = Status::Ok;
        assert_eq!(abi::get_status::<Toy>(f.c, 0, &mut st), Status::Discard);
        let mut r = 0.0;
        assert_eq!(abi::get_real_status::<Toy>(f.c, 2, &mut r), Status::Discard);
        let mut i = 0;
        assert_eq!(
            abi::get_integer_status::<Toy>(f.c, 0, &mut i),
            Status::Discard
        );
        assert_eq!(
            abi::get_boolean_status::<Toy>(f.c, 3, &mut i),
            Status::Discard
        );
        let mut s = ptr::null();
        assert_eq!(
            abi::get_string_status::<Toy>(f.c, 1, &mut s),
            Status::Discard
        );
    }
    f.assert_logged(Status::Error, "fmi2CancelStep: no step is in progress");
    f.assert_logged(Status::Error, "fmi2GetDirectionalDerivative: not supported");
    f.assert_logged(Status::Error, "fmi2SetRealInputDerivatives: not supported");
    f.assert_logged(Status::Error, "fmi2GetRealOutputDerivatives: not supported");
    f.assert_logged(Status::Discard, "fmi2GetStatus: not supported");
    f.assert_logged(Status::Discard, "fmi2GetStringStatus: not supported");
    // None of this disturbed the instance.
    assert_eq!(f.step(0.0, 0.1), Status::Ok);
}

#[test]
fn panic_in_model_is_fatal_not_abort() {
    let f = Fmu::new("panic");
    assert_eq!(f.set_integer(VR_PANIC_AT, 2), Status::Ok);
    f.init(0.0);
    assert_eq!(f.step(0.0, 0.1), Status::Ok);
    assert_eq!(f.step(0.1, 0.1), Status::Ok);
    assert_eq!(f.step(0.2, 0.1), Status::Fatal);
    let fatal: Vec<_> = f
        .log()
        .into_iter()
        .filter(|e| e.status == Status::Fatal as c_int)
        .collect();
    assert_eq!(fatal.len(), 1);
    assert_eq!(fatal[0].category.as_deref(), Some("logStatusFatal"));
    assert!(
        fatal[0].message.contains("toy model panics at count 2"),
        "{}",
        fatal[0].message
    );
    // Only FreeInstance is legal now.
    assert_eq!(f.get_reals(&[VR_Y]), Err(Status::Error));
    assert_eq!(f.reset(), Status::Error);
    assert_eq!(f.step(0.2, 0.1), Status::Error);
    f.assert_logged(
        Status::Error,
        "illegal call sequence: fmi2Reset in state Fatal",
    );
    // Drop frees it (FreeInstance is legal in Fatal).
}

#[test]
fn exported_version_strings() {
    let v = unsafe { std::ffi::CStr::from_ptr(abi::get_version::<Toy>()) };
    assert_eq!(v.to_str().unwrap(), "2.0");
    let p = unsafe { std::ffi::CStr::from_ptr(abi::get_types_platform::<Toy>()) };
    assert_eq!(p.to_str().unwrap(), "default");
}

#[test]
fn thousands_of_instantiate_free_cycles() {
    for i in 0..2000 {
        let f = Fmu::new("cycle");
        if i % 100 == 0 {
            f.init(0.0);
            assert_eq!(f.step(0.0, 0.1), Status::Ok);
        }
    }
}

/// A run of `n` or more decimal digits: a double printed in full (1e300 has 301 digits).
fn has_digit_run(text: &str, n: usize) -> bool {
    let mut run = 0;
    text.chars().any(|c| {
        run = if c.is_ascii_digit() { run + 1 } else { 0 };
        run >= n
    })
}

#[test]
fn messages_show_doubles_compactly() {
    let (c, sink) = Fmu::try_new("digits", true, None);
    let f = Fmu { c, sink };
    let setup = |start: f64, stop: f64| unsafe {
        abi::setup_experiment::<Toy>(f.c, 0, 0.0, start, 1, stop)
    };
    assert_eq!(setup(1e300, 1e299), Status::Error);
    f.assert_logged(
        Status::Error,
        "stopTime = 1e299: must be finite and >= startTime = 1e300",
    );
    assert_eq!(setup(1e17, 2e17), Status::Ok);
    assert_eq!(f.enter(), Status::Ok);
    assert_eq!(f.exit(), Status::Ok);
    assert_eq!(f.step(1e17, -1e300), Status::Error);
    f.assert_logged(
        Status::Error,
        "communicationStepSize = -1e300: must be finite and > 0",
    );
    assert_eq!(f.step(1e17, -5e-324), Status::Error);
    f.assert_logged(Status::Error, "communicationStepSize = -5e-324");
    assert_eq!(f.step(1e17, 1e300), Status::Error);
    f.assert_logged(
        Status::Error,
        "step to 1e300 goes past the stopTime 2e17 set by fmi2SetupExperiment",
    );
    assert_eq!(f.step(1e17, 64.0), Status::Ok);
    assert_eq!(f.terminate(), Status::Ok);
    f.assert_logged(Status::Ok, "terminated at t = 1.0000000000000006e17");
    f.assert_logged(Status::Ok, "setup experiment: start 1e17, stop 2e17");
    let log = f.log();
    assert!(log.len() >= 8, "{log:#?}");
    for e in log {
        assert!(!has_digit_run(&e.message, 20), "{:?}", e.message);
    }
}

#[test]
fn do_step_refuses_a_step_that_cannot_advance_time() {
    let f = Fmu::new("huge t");
    f.init(1e17);
    // Doubles near 1e17 are 16 apart: 1e17 + 1e-3 == 1e17.
    assert_eq!(1e17 + 1e-3, 1e17);
    assert_eq!(f.step(1e17, 1e-3), Status::Error);
    f.assert_logged(
        Status::Error,
        "fmi2DoStep: communicationStepSize = 0.001 at currentCommunicationPoint = 1e17: t + h \
         rounds to t (doubles there are 16 apart), time cannot advance at that magnitude",
    );
    assert_eq!(
        f.step(1e17, 8.0),
        Status::Error,
        "half the spacing rounds back"
    );
    assert_eq!(f.get_integer(VR_COUNT), Ok(0), "the model did not step");
    // A refusal, not an Error state: a step that does move time is taken.
    assert_eq!(f.step(1e17, 64.0), Status::Ok);
    assert_eq!(f.get_integer(VR_COUNT), Ok(1));
    assert_eq!(f.step(1e17 + 64.0, 1e-3), Status::Error);
}

#[test]
fn set_real_with_several_values_is_all_or_nothing() {
    let f = Fmu::new("all or nothing");
    let before = (f.get_real(VR_U), f.get_real(VR_RATE));
    let set = |vrs: &[u32], vals: &[f64]| unsafe {
        abi::set_real::<Toy>(f.c, vrs.as_ptr(), vrs.len(), vals.as_ptr())
    };
    // Good values first, then a refused one: nothing is applied.
    assert_eq!(
        set(&[VR_U, VR_RATE, VR_GAIN], &[0.9, 0.7, f64::NAN]),
        Status::Error
    );
    f.assert_logged(Status::Error, "gain = NaN: must be finite");
    assert_eq!(set(&[VR_U, VR_RATE, 99], &[0.9, 0.7, 1.0]), Status::Error);
    f.assert_logged(Status::Error, "unknown value reference 99");
    assert_eq!(set(&[VR_U, VR_Y], &[0.9, 1.0]), Status::Error);
    f.assert_logged(
        Status::Error,
        "variable 'y' (continuous output) cannot be set",
    );
    assert_eq!((f.get_real(VR_U), f.get_real(VR_RATE)), before);
    // All good: all applied.
    assert_eq!(set(&[VR_U, VR_RATE], &[0.9, 0.7]), Status::Ok);
    assert_eq!((f.get_real(VR_U), f.get_real(VR_RATE)), (0.9, 0.7));
}
