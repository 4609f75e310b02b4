//! Several instances and both FMUs in one process, threads, and the resource location URI.
//! Leaks are in fmu_leaks.rs, alone in their process.

use std::sync::{Arc, Barrier};
use std::thread;

use fmu_conformance::*;

const H: f64 = 1e-3;
const STEPS: usize = 200;

fn reference_run(fmu: &'static Fmu, seed: f64) -> Vec<Vec<u64>> {
    let i = Instance::new(fmu);
    i.init();
    i.run(0.0, H, STEPS, seed)
}

#[test]
fn concurrent_instances_on_threads_equal_serial_results() {
    let seeds = [0.0, 1.0, 2.5, 4.0];
    let jobs: Vec<(&'static Fmu, f64)> = all()
        .into_iter()
        .flat_map(|f| seeds.iter().map(move |&s| (f, s)))
        .collect();
    let serial: Vec<Vec<Vec<u64>>> = jobs.iter().map(|&(f, s)| reference_run(f, s)).collect();
    // Different seeds give different runs, so a mix-up between instances would show.
    assert!(serial[0] != serial[1]);
    let barrier = Arc::new(Barrier::new(jobs.len()));
    let concurrent: Vec<Vec<Vec<u64>>> = thread::scope(|scope| {
        let handles: Vec<_> = jobs
            .iter()
            .map(|&(f, s)| {
                let barrier = barrier.clone();
                scope.spawn(move || {
                    let i = Instance::new(f);
                    i.init();
                    barrier.wait();
                    i.run(0.0, H, STEPS, s)
                })
            })
            .collect();
        handles.into_iter().map(|h| h.join().unwrap()).collect()
    });
    for (k, ((f, s), (a, b))) in jobs.iter().zip(serial.iter().zip(&concurrent)).enumerate() {
        assert!(
            a == b,
            "job {k} ({} seed {s}): concurrent run differs",
            f.id
        );
    }
}

#[test]
fn instantiate_on_one_thread_step_on_another_free_on_a_third() {
    for fmu in all() {
        let expected = reference_run(fmu, 3.0);
        let inst = thread::spawn(move || {
            let i = Instance::new(fmu);
            i.init();
            i
        })
        .join()
        .unwrap();
        let (inst, got) = thread::spawn(move || {
            let got = inst.run(0.0, H, STEPS, 3.0);
            (inst, got)
        })
        .join()
        .unwrap();
        assert!(got == expected, "{}: run on another thread differs", fmu.id);
        thread::spawn(move || {
            assert_eq!(inst.terminate(), OK);
            drop(inst); // fmi2FreeInstance on a third thread
        })
        .join()
        .unwrap();
    }
}

#[test]
fn the_controller_and_plant_fmus_are_loaded_into_one_process_at_once() {
    let (c, p) = (controller(), plant());
    assert_ne!(c.api.do_step as usize, p.api.do_step as usize);
    assert_ne!(c.api.instantiate as usize, p.api.instantiate as usize);
    let alone_c = reference_run(c, 0.0);
    let alone_p = reference_run(p, 0.0);
    // Interleaved: one of each, stepped alternately.
    let ic = Instance::new(c);
    let ip = Instance::new(p);
    ic.init();
    ip.init();
    for k in 0..STEPS {
        for (i, alone) in [(&ic, &alone_c), (&ip, &alone_p)] {
            i.drive_inputs(k, 0.0);
            i.expect(i.step(k as f64 * H, H), OK, "fmi2DoStep");
            assert!(i.snapshot() == alone[k], "{} step {k}", i.fmu.id);
        }
    }
}

/// `instantiated <id> (resources: Some("<path>"))` as logged with logging on.
fn instantiate_with_uri(fmu: &'static Fmu, uri: &str) -> Instance {
    let i = Instance::with(
        fmu,
        Opts {
            logging_on: true,
            resources: Some(uri),
            ..Opts::default()
        },
    );
    assert!(
        !i.log().iter().any(|e| e.status != OK),
        "{}: {uri}: {:#?}",
        fmu.id,
        i.log()
    );
    i
}

#[test]
fn resource_location_uris_with_spaces_plus_escapes_and_non_ascii_are_accepted() {
    let parent = tempfile::tempdir().unwrap();
    let dir = parent.path().join("res dir+ü");
    std::fs::create_dir(&dir).unwrap();
    let path = dir.to_str().unwrap().to_string();
    let encoded = file_uri(&dir, true); // file:///tmp/.../res%20dir%2B%C3%BC
    assert!(encoded.contains("res%20dir%2B%C3%BC"), "{encoded}");
    let uris = [
        encoded.clone(),
        file_uri(&dir, false),                        // file:/tmp/...
        format!("file://{path}"),                     // raw space, '+', ü
        format!("file:{path}"),                       // file:/ form, raw
        encoded.replace("%2B", "+"),                  // literal '+' with %20
        format!("file://localhost{}", &encoded[7..]), // with host
        format!("{encoded}/"),                        // trailing slash
    ];
    for fmu in all() {
        for uri in &uris {
            let i = instantiate_with_uri(fmu, uri);
            let want = if uri.ends_with('/') {
                format!("(resources: Some(\"{path}/\"))")
            } else {
                format!("(resources: Some(\"{path}\"))")
            };
            i.assert_logged(OK, &want);
            i.init();
            i.expect(i.step(0.0, H), OK, "fmi2DoStep");
        }
        // No resource location at all is fine too.
        let i = Instance::with(
            fmu,
            Opts {
                logging_on: true,
                ..Opts::default()
            },
        );
        i.assert_logged(OK, "(resources: None)");
        // A URI that is not a local file: URI is a warning, not a failure.
        let i = Instance::with(
            fmu,
            Opts {
                logging_on: true,
                resources: Some("http://example.org/r"),
                ..Opts::default()
            },
        );
        i.assert_logged(WARNING, "not a file: URI");
        i.init();
    }
}
