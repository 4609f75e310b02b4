//! FMI 3.0 FMUs through the native master: the paper's systems flown on the 3.0 FMUs give the
//! doubles of the 2.0 FMUs, every output bit for bit (a 5 s flight here; the 93 s one is
//! tests/python/test_native_fmi3.py's), parameter overrides of scalars and of array elements
//! reach a 3.0 FMU as they reach a 2.0 one, one system may mix 2.0 and 3.0 FMUs, and each 3.0 FMU
//! loads and steps on its own.
//!
//! The artefacts are dist/'s (packaging/build_fmus.sh); without them the test builds the FMU
//! libraries and packages them itself, into the target directory's cosim-native-fmi3-dist/.

use cosim_native::{load, open_ssp, run, Case, Run};
use fmi2_description::model::{Causality, VarType};
use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::OnceLock;

const FLIGHT_S: f64 = 5.0;

fn workspace_root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

const NEEDED: [&str; 9] = [
    "MixingAdaptiveController.fmu",
    "PaperExperiment.ssp",
    "PaperExperiment-fmi3.ssp",
    "PaperExperimentWind.ssp",
    "PaperExperimentWind-fmi3.ssp",
    "MixingAdaptiveController-fmi3.fmu",
    "QuadrotorPlant-fmi3.fmu",
    "WindDisturbance-fmi3.fmu",
    "QuadrotorPlant.fmu",
];

/// dist/ when it holds every artefact used here, otherwise a directory packaged by this test.
fn dist() -> &'static Path {
    static DIST: OnceLock<PathBuf> = OnceLock::new();
    DIST.get_or_init(|| {
        let dist = workspace_root().join("dist");
        if NEEDED.iter().all(|f| dist.join(f).exists()) {
            return dist;
        }
        let out = target_dir().join("cosim-native-fmi3-dist");
        package(&out);
        out
    })
}

fn target_dir() -> PathBuf {
    std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| workspace_root().join("target"))
}

/// Builds the FMU libraries (release, as build_fmus.sh does) and packages them into `out`.
fn package(out: &Path) {
    let root = workspace_root();
    let target = target_dir();
    // A release test holds the lock of the release build directory: it needs its own.
    let target = if cfg!(debug_assertions) {
        target
    } else {
        target.join("cosim-native-fmi3-test")
    };
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let status = Command::new(&cargo)
        .args(["build", "--release"])
        .args(["-p", "fmu-controller", "-p", "fmu-plant", "-p", "fmu-wind"])
        .args(["-p", "packager"])
        .arg("--target-dir")
        .arg(&target)
        .current_dir(&root)
        .status()
        .expect("cannot run cargo to build the FMU libraries");
    assert!(status.success(), "building the FMU libraries failed");
    let status = Command::new(target.join("release/package-fmus"))
        .arg("--target-dir")
        .arg(target.join("release"))
        .args(["--platforms", "linux64"])
        .arg("--out")
        .arg(out)
        .current_dir(&root)
        .status()
        .expect("cannot run package-fmus");
    assert!(status.success(), "packaging the FMUs failed");
}

fn case(stop: f64, overrides: &[&str]) -> Case {
    Case {
        step: 0.001,
        stop_time: Some(stop),
        overrides: overrides.iter().map(|o| o.parse().unwrap()).collect(),
        record: Vec::new(),
    }
}

fn fly(ssp: &str, case: &Case) -> Result<Run, String> {
    let system = open_ssp(&dist().join(ssp)).map_err(|e| e.to_string())?;
    let r = run(&system, case).map_err(|e| e.to_string())?;
    match r.stopped {
        Some(e) => Err(e),
        None => Ok(r),
    }
}

/// The error that ends a run that must fail.
fn refusal(ssp: &str, case: &Case) -> String {
    match fly(ssp, case) {
        Ok(_) => panic!("{ssp} flew, but it should have been refused"),
        Err(e) => e,
    }
}

/// Same columns, in the same order, and the same doubles, bit for bit.
fn assert_identical(a: &Run, b: &Run, what: &str) {
    assert_eq!(a.columns, b.columns, "{what}: columns");
    assert_eq!(a.len(), b.len(), "{what}: rows");
    for (k, (ra, rb)) in a.rows().zip(b.rows()).enumerate() {
        for ((name, x), y) in a.columns.iter().zip(ra).zip(rb) {
            assert!(
                x.to_bits() == y.to_bits(),
                "{what}: row {k}, {name}: {x:e} (2.0) != {y:e} (3.0)"
            );
        }
    }
}

#[test]
fn the_paper_flight_on_fmi3_fmus_equals_the_fmi2_flight_bit_for_bit() {
    for (v2, v3) in [
        ("PaperExperiment.ssp", "PaperExperiment-fmi3.ssp"),
        ("PaperExperimentWind.ssp", "PaperExperimentWind-fmi3.ssp"),
    ] {
        let c = case(FLIGHT_S, &[]);
        let a = fly(v2, &c).unwrap();
        let b = fly(v3, &c).unwrap();
        assert_eq!(a.len(), (FLIGHT_S / 0.001).round() as usize);
        // The Boolean output too, when recorded by name.
        assert!(a.columns.len() > 40, "{:?}", a.columns);
        assert_identical(&a, &b, v3);
    }
}

/// The paper's SSP with the 2.0 controller and the 3.0 plant, written to `path`.
fn mixed_ssp(path: &Path) {
    use std::io::{Read, Write};
    let open = |name: &str| zip::ZipArchive::new(std::fs::File::open(dist().join(name)).unwrap());
    let (mut v2, mut v3) = (
        open("PaperExperiment.ssp").unwrap(),
        open("PaperExperiment-fmi3.ssp").unwrap(),
    );
    let read = |z: &mut zip::ZipArchive<std::fs::File>, name: &str| {
        let mut bytes = Vec::new();
        z.by_name(name).unwrap().read_to_end(&mut bytes).unwrap();
        bytes
    };
    let ssd = String::from_utf8(read(&mut v3, "SystemStructure.ssd")).unwrap();
    let ssd = ssd.replace(
        "resources/MixingAdaptiveController-fmi3.fmu",
        "resources/MixingAdaptiveController.fmu",
    );
    let controller = read(&mut v2, "resources/MixingAdaptiveController.fmu");
    let plant = read(&mut v3, "resources/QuadrotorPlant-fmi3.fmu");
    let mut out = zip::ZipWriter::new(std::fs::File::create(path).unwrap());
    let options = zip::write::SimpleFileOptions::default();
    for (name, bytes) in [
        ("SystemStructure.ssd", ssd.as_bytes()),
        ("resources/MixingAdaptiveController.fmu", &controller[..]),
        ("resources/QuadrotorPlant-fmi3.fmu", &plant[..]),
    ] {
        out.start_file(name, options).unwrap();
        out.write_all(bytes).unwrap();
    }
    out.finish().unwrap();
}

#[test]
fn a_system_may_mix_fmi2_and_fmi3_fmus() {
    let dir = tempfile::tempdir().unwrap();
    let ssp = dir.path().join("Mixed.ssp");
    mixed_ssp(&ssp);
    let system = open_ssp(&ssp).unwrap();
    let c = case(FLIGHT_S, &[]);
    let mixed = run(&system, &c).unwrap();
    assert!(mixed.stopped.is_none(), "{:?}", mixed.stopped);
    assert_identical(
        &fly("PaperExperiment.ssp", &c).unwrap(),
        &mixed,
        "2.0 controller, 3.0 plant",
    );
}

#[test]
fn overrides_of_scalars_and_array_elements_reach_an_fmi3_fmu_as_an_fmi2_one() {
    // The altitude loop's LQR weights shape the climb from t = 0.
    let set = [
        "controller.altitude_q[3]=20000",
        "controller.k_err[4]=0.08",
        "controller.adaptive=true",
        "plant.Jx=0.032",
        "plant.noise_seed=3",
    ];
    let mut c = case(2.0, &set);
    c.record = ["x", "z", "alpha_hat_pitch", "beta_pitch[4]", "saturated"]
        .map(String::from)
        .to_vec();
    let a = fly("PaperExperiment.ssp", &c).unwrap();
    let b = fly("PaperExperiment-fmi3.ssp", &c).unwrap();
    assert_identical(&a, &b, "overrides");
}

#[test]
fn an_array_element_set_by_name_is_read_back_with_its_neighbours_unchanged() {
    let read = |fmu: &str| {
        let mut u = load("controller", &dist().join(fmu)).unwrap();
        u.set_by_name("k_v[3]", "0.5").unwrap();
        u.set_by_name("Omega_max[6]", "46").unwrap();
        u.set_by_name("adaptive", "false").unwrap();
        u.set_by_name("fixed_candidate", "3").unwrap();
        u.initialise(0.0).unwrap();
        let names = ["k_v[2]", "k_v[3]", "k_v[4]", "Omega_max[5]", "Omega_max[6]"];
        let vrs: Vec<u32> = names.iter().map(|n| u.vr(n).unwrap()).collect();
        let mut values = vec![0.0; vrs.len()];
        u.get_reals(&vrs, &mut values).unwrap();
        u.terminate();
        values
    };
    let v2 = read("MixingAdaptiveController.fmu");
    let v3 = read("MixingAdaptiveController-fmi3.fmu");
    assert_eq!(v2, v3);
    assert_eq!(v3[1], 0.5);
    assert_eq!(v3[4], 46.0);
    assert_eq!([v3[0], v3[2], v3[3]], [0.8188, 1.02, 38.0]);
}

#[test]
fn an_fmi3_fmu_refusing_a_parameter_says_why_as_an_fmi2_one_does() {
    let c = case(1.0, &["plant.Jx=-1"]);
    let e2 = refusal("PaperExperiment.ssp", &c);
    let e3 = refusal("PaperExperiment-fmi3.ssp", &c);
    assert!(e2.contains("must be"), "{e2}");
    // The FMU's own message, after the name of the call it refused (fmi2SetReal, fmi3SetFloat64).
    let why = |e: &str| {
        e.rsplit_once("SetReal: ")
            .or(e.rsplit_once("SetFloat64: "))
            .unwrap()
            .1
            .to_string()
    };
    assert_eq!(why(&e2), why(&e3), "2.0: {e2}\n3.0: {e3}");
    assert!(e3.contains("fmi3SetFloat64: Jx = -1"), "{e3}");
    let c = case(1.0, &["controller.k_v[8]=1"]);
    let e = refusal("PaperExperiment-fmi3.ssp", &c);
    assert!(e.contains("has no variable 'k_v[8]'"), "{e}");
    let e = refusal(
        "PaperExperiment-fmi3.ssp",
        &case(1.0, &["controller.k_v[3]=x"]),
    );
    assert!(e.contains("is not a valid Real value"), "{e}");
}

#[test]
fn each_fmi3_fmu_loads_and_steps_on_its_own() {
    for fmu in [
        "MixingAdaptiveController-fmi3.fmu",
        "QuadrotorPlant-fmi3.fmu",
        "WindDisturbance-fmi3.fmu",
    ] {
        let mut u = load("unit", &dist().join(fmu)).unwrap_or_else(|e| panic!("{fmu}: {e}"));
        assert_eq!(u.fmi_version, cosim_native::FmiVersion::V3, "{fmu}");
        let vars = &u.md.model_variables.variables;
        let inputs: Vec<(u32, f64)> = vars
            .iter()
            .filter(|v| v.causality == Causality::Input && v.var_type() == Some(VarType::Real))
            .map(|v| {
                (
                    v.value_reference,
                    v.real.as_ref().and_then(|r| r.start).unwrap(),
                )
            })
            .collect();
        let outputs: Vec<u32> = vars
            .iter()
            .filter(|v| v.causality == Causality::Output && v.var_type() == Some(VarType::Real))
            .map(|v| v.value_reference)
            .collect();
        let booleans: Vec<u32> = vars
            .iter()
            .filter(|v| v.causality == Causality::Output && v.var_type() == Some(VarType::Boolean))
            .map(|v| v.value_reference)
            .collect();
        assert!(!outputs.is_empty(), "{fmu}");
        let (in_vrs, in_values): (Vec<u32>, Vec<f64>) = inputs.into_iter().unzip();
        u.initialise(0.0).unwrap();
        let mut out = vec![0.0; outputs.len()];
        let mut flags = vec![0; booleans.len()];
        for k in 0..200 {
            let t = k as f64 * 0.001;
            u.set_reals(&in_vrs, &in_values).unwrap();
            u.do_step(t, 0.001).unwrap_or_else(|e| panic!("{fmu}: {e}"));
            u.get_reals(&outputs, &mut out).unwrap();
            u.get_booleans(&booleans, &mut flags).unwrap();
            assert!(out.iter().all(|x| x.is_finite()), "{fmu} at {t}: {out:?}");
        }
        u.terminate();
    }
}

#[test]
fn a_model_description_of_another_fmi_version_is_refused() {
    assert_eq!(
        cosim_native::FmiVersion::of(r#"<fmiModelDescription fmiVersion="3.0" modelName="m"/>"#),
        Ok(cosim_native::FmiVersion::V3)
    );
    assert_eq!(
        cosim_native::FmiVersion::of(r#"<fmiModelDescription fmiVersion="2.0" modelName="m"/>"#),
        Ok(cosim_native::FmiVersion::V2)
    );
    let e =
        cosim_native::FmiVersion::of(r#"<fmiModelDescription fmiVersion="1.0" modelName="m"/>"#)
            .unwrap_err();
    assert!(e.contains("FMI 2.0 and FMI 3.0"), "{e}");
}
