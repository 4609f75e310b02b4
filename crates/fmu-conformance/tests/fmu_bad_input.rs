//! Bad inputs and parameters are refused with a message naming the variable, the instance stays
//! usable (directly, or after fmi2Reset), and the FMUs never write to stdout or stderr.

use std::process::Command;
use std::sync::mpsc;
use std::time::Duration;

use fmi2_description::model::StartValue;
use fmu_conformance::*;

const H: f64 = 1e-3;

fn start_of(fmu: &Fmu, name: &str) -> f64 {
    match fmu.var(name).start() {
        Some(StartValue::Real(s)) => s,
        other => panic!("{}: {name} start {other:?}", fmu.id),
    }
}

/// Non-finite values for `input` are refused before and after initialisation, naming it; the
/// last good value is kept and the instance steps on once the input is corrected.
fn check_non_finite_input(fmu: &'static Fmu, input: &str) {
    let i = Instance::new(fmu);
    let start = start_of(fmu, input);
    for (phase, v) in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY]
        .into_iter()
        .enumerate()
    {
        i.expect(
            i.set_real_named(input, v),
            ERROR,
            &format!("fmi2SetReal({input} = {v})"),
        );
        i.assert_logged(ERROR, &format!("{input} = {v}"));
        assert_eq!(i.real(input), start, "{}: refused value was stored", fmu.id);
        if phase == 0 {
            i.init();
        }
    }
    // Corrected: accepted, and the instance steps normally.
    i.expect(
        i.set_real_named(input, 0.5 * start + 0.01),
        OK,
        "fmi2SetReal(finite)",
    );
    for k in 0..5 {
        i.expect(
            i.step(k as f64 * H, H),
            OK,
            "fmi2DoStep after a refused input",
        );
    }
    assert!(i.snapshot().len() == fmu.variables().len());
}

#[test]
fn controller_non_finite_theta_is_refused_naming_it_and_the_instance_stays_usable() {
    check_non_finite_input(controller(), "theta");
}

#[test]
fn plant_non_finite_u1_is_refused_naming_it_and_the_instance_stays_usable() {
    check_non_finite_input(plant(), "u1");
}

/// Each value is refused at fmi2SetReal with a message naming `name`; the parameter keeps its
/// start value and initialisation then succeeds.
fn check_refused_parameter(fmu: &'static Fmu, name: &str, values: &[f64]) {
    let i = Instance::new(fmu);
    let start = start_of(fmu, name);
    for &v in values {
        i.expect(
            i.set_real_named(name, v),
            ERROR,
            &format!("fmi2SetReal({name} = {v})"),
        );
        i.assert_logged(ERROR, &format!("fmi2SetReal: {name} = {v}"));
        assert_eq!(i.real(name), start);
    }
    i.init();
    i.expect(i.step(0.0, H), OK, "fmi2DoStep");
}

#[test]
fn plant_non_positive_jx_is_refused_at_set_real_naming_jx() {
    check_refused_parameter(plant(), "Jx", &[0.0, -0.03, -0.0, f64::NAN]);
}

#[test]
fn controller_non_positive_sample_period_is_refused_naming_it() {
    check_refused_parameter(controller(), "sample_period", &[0.0, -5e-4, f64::INFINITY]);
}

#[test]
fn controller_subsets_not_covering_omega_fail_at_exit_initialization_naming_omega() {
    let fmu = controller();
    let i = Instance::new(fmu);
    let start = i.snapshot();
    // Accepted on its own: only the set of subsets as a whole is wrong.
    i.expect(
        i.set_real_named("Omega_max[7]", 45.0),
        OK,
        "fmi2SetReal(Omega_max[7])",
    );
    i.expect(i.setup(0.0, None), OK, "fmi2SetupExperiment");
    i.expect(i.enter(), OK, "fmi2EnterInitializationMode");
    i.expect(i.exit(), ERROR, "fmi2ExitInitializationMode");
    let hits = i.sink.find("fmi2ExitInitializationMode: Omega");
    assert_eq!(hits.len(), 1, "{:#?}", i.log());
    assert_eq!(hits[0].status, ERROR);
    assert!(hits[0].message.contains("does not cover"), "{:?}", hits[0]);
    // The instance is in an error state now: no stepping...
    i.expect(i.step(0.0, H), ERROR, "fmi2DoStep after a failed init");
    // ...but fmi2Reset brings it back, with start values.
    i.expect(i.reset(), OK, "fmi2Reset");
    assert_eq!(i.snapshot(), start);
    i.init();
    let after_reset = i.run(0.0, H, 40, 1.0);
    let fresh = Instance::new(fmu);
    fresh.init();
    assert!(after_reset == fresh.run(0.0, H, 40, 1.0));
}

#[test]
fn after_refused_calls_and_reset_both_fmus_run_normally() {
    for fmu in all() {
        let i = Instance::new(fmu);
        let input = fmu.real_inputs()[0];
        let param = fmu.positive_parameter();
        i.expect(i.set_real_named(param, -1.0), ERROR, "fmi2SetReal(-1)");
        i.expect(i.set_real_named(input, f64::NAN), ERROR, "fmi2SetReal(NaN)");
        i.init();
        i.expect(i.step(0.0, 0.0), ERROR, "fmi2DoStep(h = 0)");
        i.expect(i.step(1.0, H), ERROR, "fmi2DoStep(t = 1)");
        i.run(0.0, H, 10, 0.0);
        i.expect(i.reset(), OK, "fmi2Reset");
        i.init();
        let got = i.run(0.0, H, 30, 2.0);
        let fresh = Instance::new(fmu);
        fresh.init();
        assert!(got == fresh.run(0.0, H, 30, 2.0), "{}", fmu.id);
    }
}

/// Every call path, good and bad, of both FMUs, with debug logging on and off.
fn noisy_scenario() {
    for fmu in all() {
        for logging_on in [false, true] {
            let opts = || Opts {
                name: "quiet %s check",
                logging_on,
                resources: Some("file:///nonexistent/res%20dir"),
            };
            let i = Instance::with(fmu, opts());
            i.set_debug_logging(true, &[c"logAll"]);
            i.set_debug_logging(true, &[c"logNope"]);
            i.step(0.0, H);
            i.get_reals(&[fmu.unknown_vr()]).ok();
            i.set_real_named(fmu.real_inputs()[0], f64::NAN);
            i.set_real_named(fmu.positive_parameter(), 0.0);
            i.init();
            i.step(0.0, -1.0);
            i.step(5.0, H);
            i.run(0.0, H, 20, 0.0);
            let s = i.get_state();
            let mut bytes = i.serialize(s);
            bytes[20] ^= 1;
            i.deserialize(&bytes).ok();
            i.free_state(s);
            // SAFETY: unsupported calls with valid pointers.
            unsafe {
                (fmu.api.cancel_step)(i.c);
                let mut st = 0;
                (fmu.api.get_status)(i.c, 0, &mut st);
            }
            i.terminate();
            i.step(0.0, H);
            i.reset();
            if fmu.id == CONTROLLER {
                i.set_real_named("Omega_max[7]", 45.0);
                i.setup(0.0, None);
                i.enter();
                i.exit();
                i.reset();
            }
            drop(i);
            let sink = Sink::new();
            let c = fmu.instantiate_raw(Some(c"x"), ME, Some(c"{bad}"), None, &sink, logging_on);
            assert!(c.is_null());
            let c = fmu.instantiate_raw(None, CS, None, None, &sink, logging_on);
            assert!(c.is_null());
            let i = Instance::with(
                fmu,
                Opts {
                    resources: Some("http://example.org"),
                    ..opts()
                },
            );
            drop(i);
        }
    }
}

#[test]
#[ignore = "child process of fmus_write_nothing_to_stdout_or_stderr (run by it)"]
fn quiet_scenario_child() {
    noisy_scenario();
}

#[test]
fn fmus_write_nothing_to_stdout_or_stderr() {
    // The scenario runs in a child process (this test binary, filtered to one test) so that
    // everything written to file descriptors 1 and 2, by anyone, is seen here.
    let out = Command::new(std::env::current_exe().unwrap())
        .args([
            "quiet_scenario_child",
            "--exact",
            "--ignored",
            "--nocapture",
            "--test-threads=1",
        ])
        .env_remove("RUST_LOG")
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        out.status.success(),
        "child failed: {}\nstdout:\n{stdout}\nstderr:\n{stderr}",
        out.status
    );
    assert!(
        stdout.contains("test quiet_scenario_child ... ok"),
        "the child did not run the scenario:\n{stdout}"
    );
    // Only the test harness's own lines.
    for line in stdout.lines() {
        let harness = line.is_empty()
            || line.starts_with("running 1 test")
            || line == "test quiet_scenario_child ... ok"
            || line.starts_with("test result: ok.");
        assert!(
            harness,
            "unexpected output on stdout: {line:?}\nall:\n{stdout}"
        );
    }
    assert!(stderr.is_empty(), "output on stderr:\n{stderr}");
}

/// Runs `f` on its own thread; `None` if it has not returned after `secs` (the thread is then
/// left behind, spinning, until the test process exits).
fn within<T: Send + 'static>(secs: u64, f: impl FnOnce() -> T + Send + 'static) -> Option<T> {
    let (tx, rx) = mpsc::channel();
    std::thread::spawn(move || {
        let _ = tx.send(f());
    });
    rx.recv_timeout(Duration::from_secs(secs)).ok()
}

#[test]
fn controller_overflowing_parameters_are_refused_instead_of_hanging() {
    let cases = [
        ("sample_period", 1e100),
        ("l", 1e308),
        ("Omega_max[1]", 1e308),
    ];
    // All at once, each on its own thread, so the test takes 10 s, not 30 s, when they hang.
    let waiting: Vec<_> = cases
        .iter()
        .map(|&(name, v)| {
            let (tx, rx) = mpsc::channel();
            std::thread::spawn(move || {
                let i = Instance::new(controller());
                let set = i.set_real_named(name, v);
                let _ = i.setup(0.0, None);
                let _ = i.enter();
                let _ = tx.send((set, i.exit()));
            });
            (name, v, rx)
        })
        .collect();
    let deadline = std::time::Instant::now() + Duration::from_secs(10);
    for (name, v, rx) in waiting {
        let left = deadline.saturating_duration_since(std::time::Instant::now());
        let (set, exit) = rx
            .recv_timeout(left)
            .unwrap_or_else(|_| panic!("{name} = {v:e}: fmi2ExitInitializationMode hangs"));
        assert!(set == ERROR || exit == ERROR, "{name} = {v:e} accepted");
    }
}

/// The FMU's sub-step cap: with the smallest declared max_substep (accepted), a step that needs
/// up to the cap of RK4 sub-steps is flown, and one that needs more is refused with a message,
/// at once, instead of running for minutes.
#[test]
fn plant_do_step_beyond_the_sub_step_cap_is_refused_not_flown() {
    let min_substep = mixing_adaptive::limits::MAX_SUBSTEP.min;
    let cap = mixing_adaptive::plant::MAX_SUBSTEPS as f64;
    // Half the cap and ten times it: clear of the rounding of ceil(h / max_substep) at the cap.
    let within_cap = 0.5 * cap * min_substep;
    let beyond_cap = 10.0 * cap * min_substep;
    let statuses = within(60, move || {
        let i = Instance::new(plant());
        i.expect(
            i.set_real_named("max_substep", min_substep),
            OK,
            "max_substep at its declared minimum",
        );
        i.init();
        // Thrust off its start value, so a flown step moves the plant.
        i.drive_inputs(1, 0.0);
        let initial = i.snapshot();
        let flown = i.step(0.0, within_cap);
        let after_flown = i.snapshot();
        let refused = i.step(within_cap, beyond_cap);
        if refused == ERROR {
            i.assert_logged(ERROR, "sub-steps");
        }
        let moved = after_flown != initial;
        (flown, moved, refused, after_flown == i.snapshot())
    });
    // Without the cap the refused step flies 1e7 RK4 sub-steps: tens of seconds, or minutes.
    let (flown, flown_moved_the_plant, refused, refused_left_the_state) =
        statuses.expect("fmi2DoStep beyond the sub-step cap did not return in 60 s");
    assert_eq!(flown, OK, "a step of {within_cap} s (half the cap)");
    assert!(
        flown_moved_the_plant,
        "the flown step left every variable as it was"
    );
    assert_eq!(
        refused,
        ERROR,
        "a step of {beyond_cap} s ({} sub-steps): {}",
        beyond_cap / min_substep,
        status_name(refused)
    );
    assert!(
        refused_left_the_state,
        "the refused step changed the plant's variables"
    );
}

#[test]
fn plant_step_that_produces_non_finite_outputs_is_not_ok() {
    // Beyond the declared ranges these are refused at fmi2SetReal.
    for (name, v) in [("d_x", 1e30), ("w", 1e30)] {
        let i = Instance::new(plant());
        i.expect(i.set_real_named(name, v), ERROR, name);
    }
    // Within them, explicit RK4 still diverges with the stiffest actuator and the longest
    // sub-step (w h = 1e4, error ×4e14 per step): that must be reported, not returned as fmi2OK.
    for (name, v, h) in [("w", 1e4, 1.0)] {
        let i = Instance::new(plant());
        i.expect(i.set_real_named(name, v), OK, name);
        i.expect(i.set_real_named("max_substep", 1.0), OK, "max_substep");
        i.init();
        let mut statuses = Vec::new();
        for k in 0..60 {
            i.drive_inputs(k, 0.0);
            statuses.push(i.step(k as f64 * h, h));
            if statuses[k] != OK {
                break;
            }
        }
        let finite = i
            .get_reals(&plant().vrs(fmi2_description::model::VarType::Real))
            .unwrap()
            .iter()
            .all(|x| x.is_finite());
        assert!(
            finite || statuses.iter().any(|&s| s != OK),
            "{name} = {v:e}: non-finite outputs after fmi2OK steps"
        );
        assert!(
            statuses.contains(&ERROR),
            "{name} = {v:e}: the divergence was not reported: {statuses:?}"
        );
    }
}
