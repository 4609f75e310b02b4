//! A small FMI 2.0 (and, in [`fmi3`], FMI 3.0) co-simulation importer for the conformance
//! suites in `tests/`: it unzips the
//! PACKAGED `.fmu` files from `dist/` (built by `packaging/build_fmus.sh`), dlopens the
//! `binaries/linux64/<id>.so` inside and resolves every `fmi2*` function with its C type, as
//! fmpy, libcosim or OMSimulator do. Statuses are read as plain `c_int` so that a misbehaving
//! FMU returning an out-of-range value is a test failure, not undefined behaviour.

#![deny(rustdoc::broken_intra_doc_links)]

use std::ffi::{c_char, c_int, c_void, CStr, CString};
use std::io::Read;
use std::path::{Path, PathBuf};
use std::ptr;
use std::sync::OnceLock;

pub mod fmi3;

use fmi2::types::{
    Boolean, Byte, CallbackFunctions, Component, FmiString, FmuStatePtr, Integer, Real,
    ValueReference,
};
use fmi2_description::model::{Causality, ModelDescription, ScalarVariable, StartValue, VarType};
pub use fmi2_test_logger::{Entry, Sink};

pub const OK: c_int = 0;
pub const WARNING: c_int = 1;
pub const DISCARD: c_int = 2;
pub const ERROR: c_int = 3;
pub const FATAL: c_int = 4;

pub const ME: c_int = 0;
pub const CS: c_int = 1;

pub const CONTROLLER: &str = "MixingAdaptiveController";
pub const PLANT: &str = "QuadrotorPlant";

/// The model identifier of every model description in modelDescription/, sorted. The suites
/// run on all of them, so a new FMU is tested without an edit here.
pub fn ids() -> &'static [&'static str] {
    static IDS: OnceLock<Vec<&'static str>> = OnceLock::new();
    IDS.get_or_init(|| {
        let dir = project_root().join("modelDescription");
        let xmls = packager::model_descriptions_in(&dir).unwrap_or_else(|e| panic!("{e}"));
        let mut ids: Vec<&'static str> = xmls
            .iter()
            .map(|xml| {
                let id = packager::model_identifier(xml).unwrap_or_else(|e| panic!("{e}"));
                &*Box::leak(id.into_boxed_str())
            })
            .collect();
        ids.sort_unstable();
        assert!(ids.len() >= 2, "modelDescription/ has {ids:?}");
        ids
    })
}

pub fn status_name(s: c_int) -> &'static str {
    match s {
        OK => "fmi2OK",
        WARNING => "fmi2Warning",
        DISCARD => "fmi2Discard",
        ERROR => "fmi2Error",
        FATAL => "fmi2Fatal",
        5 => "fmi2Pending",
        _ => "(not an fmi2Status)",
    }
}

/// The workspace root: `dist/`, `modelDescription/` and `target/` are found from there, so the
/// suites run the same from any directory.
pub fn project_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../..")
        .canonicalize()
        .expect("the workspace root exists")
}

pub fn dist_dir() -> PathBuf {
    project_root().join("dist")
}

/// `dist/<id>.fmu`, or a failure that says how to make it. Refuses a stale dist/ (see
/// [`assert_dist_is_fresh`]): these tests are of what the sources build, not of an old package.
pub fn fmu_path(id: &str) -> PathBuf {
    let p = dist_dir().join(format!("{id}.fmu"));
    assert!(
        p.is_file(),
        "{} is missing: run packaging/build_fmus.sh (from {}) first; it builds the FMUs in \
         release mode and packages them into dist/",
        p.display(),
        project_root().display()
    );
    static FRESH: OnceLock<()> = OnceLock::new();
    FRESH.get_or_init(assert_dist_is_fresh);
    p
}

/// Newest modification time of the files under `dir`.
fn newest_under(dir: &Path) -> std::time::SystemTime {
    let mut newest = std::time::SystemTime::UNIX_EPOCH;
    let Ok(entries) = std::fs::read_dir(dir) else {
        return newest;
    };
    for entry in entries.flatten() {
        let path = entry.path();
        let time = if path.is_dir() {
            newest_under(&path)
        } else {
            entry
                .metadata()
                .and_then(|m| m.modified())
                .unwrap_or(newest)
        };
        newest = newest.max(time);
    }
    newest
}

/// The crate under crates/ whose `[lib] name` is `lib_name` (the binding of one FMU).
fn binding_crate(lib_name: &str) -> Option<PathBuf> {
    let crates = project_root().join("crates");
    std::fs::read_dir(crates).ok()?.flatten().find_map(|e| {
        let manifest = std::fs::read_to_string(e.path().join("Cargo.toml")).ok()?;
        manifest
            .contains(&format!("name = \"{lib_name}\""))
            .then(|| e.path())
    })
}

/// dist/ must hold what the sources build now: every model description in dist/ equals its
/// source, every packaged linux64 binary equals the release build, and that build is newer than
/// every source it comes from (the core, the fmi2 layer and its declare! macro, the shared
/// binding helpers, its own
/// binding crate and its model description).
pub fn assert_dist_is_fresh() {
    let root = project_root();
    let stale = |why: String| -> ! {
        panic!("dist/ is stale ({why}): run packaging/build_fmus.sh to rebuild and repackage")
    };
    let shared = [
        root.join("src"),
        root.join("crates/fmi2/src"),
        root.join("crates/fmi2-macros/src"),
        root.join("crates/fmu-common/src"),
    ];
    let newest_shared = shared.iter().map(|d| newest_under(d)).max().unwrap();
    let xmls = packager::model_descriptions_in(&root.join("modelDescription"))
        .unwrap_or_else(|e| panic!("{e}"));
    for xml in xmls {
        let text = std::fs::read_to_string(&xml).unwrap();
        let id = packager::model_identifier(&xml).unwrap_or_else(|e| panic!("{e}"));
        let archive = read_zip(&dist_dir().join(format!("{id}.fmu")));
        let entry = |name: &str| archive.iter().find(|e| e.name == name).map(|e| &e.data);
        if entry("modelDescription.xml").map(|d| d.as_slice()) != Some(text.as_bytes()) {
            stale(format!(
                "dist/{id}.fmu has another modelDescription.xml than modelDescription/"
            ));
        }
        // The packager's own rule for which library holds the model (`lib<crate lib name>.so`).
        let library = packager::library_file_name(&id, packager::Platform::Linux64);
        let lib_name = &library["lib".len()..library.len() - ".so".len()];
        let built = root.join("target/release").join(&library);
        let Ok(bytes) = std::fs::read(&built) else {
            stale(format!("{} is missing", built.display()))
        };
        if entry(&format!("binaries/linux64/{id}.so")) != Some(&bytes) {
            stale(format!(
                "dist/{id}.fmu holds another binary than {}",
                built.display()
            ));
        }
        let own =
            binding_crate(lib_name).unwrap_or_else(|| panic!("no crate builds lib {lib_name}"));
        let newest_source = newest_shared
            .max(newest_under(&own.join("src")))
            .max(std::fs::metadata(&xml).and_then(|m| m.modified()).unwrap());
        let built_at = std::fs::metadata(&built)
            .and_then(|m| m.modified())
            .unwrap();
        if built_at < newest_source {
            stale(format!(
                "a source changed after {} was built",
                built.display()
            ));
        }
    }
}

/// One entry of a zip archive, as stored.
pub struct ZipEntry {
    pub raw_name: Vec<u8>,
    pub name: String,
    pub compression: zip::CompressionMethod,
    pub is_dir: bool,
    pub is_symlink: bool,
    pub encrypted: bool,
    pub data: Vec<u8>,
}

pub fn read_zip(path: &Path) -> Vec<ZipEntry> {
    let file = std::fs::File::open(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut archive =
        zip::ZipArchive::new(file).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    (0..archive.len())
        .map(|i| {
            let mut f = archive.by_index(i).expect("zip entry");
            let name = f.name().expect("entry name").into_owned();
            let mut data = Vec::new();
            if f.is_file() {
                f.read_to_end(&mut data).expect("entry data");
            }
            ZipEntry {
                raw_name: f.name_raw().to_vec(),
                name,
                compression: f.compression(),
                is_dir: f.is_dir(),
                is_symlink: f.is_symlink(),
                encrypted: f.encrypted(),
                data,
            }
        })
        .collect()
}

/// Unzip `dist/<id>.fmu` into `dir`.
pub fn unzip_fmu(id: &str, dir: &Path) {
    for e in read_zip(&fmu_path(id)) {
        assert!(
            !e.name.starts_with('/') && !e.name.contains(".."),
            "unsafe entry {}",
            e.name
        );
        let target = dir.join(&e.name);
        if e.is_dir {
            std::fs::create_dir_all(&target).unwrap();
            continue;
        }
        std::fs::create_dir_all(target.parent().unwrap()).unwrap();
        std::fs::write(&target, &e.data).unwrap();
    }
}

// The importer's own transcription of fmi2FunctionTypes.h, kept apart from the exporter's list
// (`fmi2::for_each_fmi2_function!`) on purpose: statuses are read as plain ints, so any value
// an FMU returns is seen, and a slip in the exporter's list cannot hide behind the same slip here.
macro_rules! api {
    ($($field:ident = $sym:literal: fn($($arg:ty),*) $(-> $ret:ty)?;)*) => {
        /// Every FMI 2.0 common and co-simulation function, as resolved from the library.
        pub struct Api {
            $(pub $field: unsafe extern "C" fn($($arg),*) $(-> $ret)?,)*
        }

        /// The names an importer resolves (fmi2Functions.h, common + co-simulation).
        pub const FMI2_CS_FUNCTIONS: &[&str] = &[$($sym),*];

        impl Api {
            /// # Safety
            /// `lib` is an FMI 2.0 FMU binary whose symbols have the standard's types.
            unsafe fn load(lib: &libloading::Library) -> Result<Api, String> {
                Ok(Api {
                    $($field: unsafe {
                        *lib.get::<unsafe extern "C" fn($($arg),*) $(-> $ret)?>(
                            concat!($sym, "\0").as_bytes(),
                        )
                        .map_err(|e| format!("{}: {e}", $sym))?
                    },)*
                })
            }
        }
    };
}

api! {
    get_types_platform = "fmi2GetTypesPlatform": fn() -> *const c_char;
    get_version = "fmi2GetVersion": fn() -> *const c_char;
    set_debug_logging = "fmi2SetDebugLogging": fn(Component, Boolean, usize, *const FmiString) -> c_int;
    instantiate = "fmi2Instantiate": fn(FmiString, c_int, FmiString, FmiString, *const CallbackFunctions, Boolean, Boolean) -> Component;
    free_instance = "fmi2FreeInstance": fn(Component);
    setup_experiment = "fmi2SetupExperiment": fn(Component, Boolean, Real, Real, Boolean, Real) -> c_int;
    enter_initialization_mode = "fmi2EnterInitializationMode": fn(Component) -> c_int;
    exit_initialization_mode = "fmi2ExitInitializationMode": fn(Component) -> c_int;
    terminate = "fmi2Terminate": fn(Component) -> c_int;
    reset = "fmi2Reset": fn(Component) -> c_int;
    get_real = "fmi2GetReal": fn(Component, *const ValueReference, usize, *mut Real) -> c_int;
    get_integer = "fmi2GetInteger": fn(Component, *const ValueReference, usize, *mut Integer) -> c_int;
    get_boolean = "fmi2GetBoolean": fn(Component, *const ValueReference, usize, *mut Boolean) -> c_int;
    get_string = "fmi2GetString": fn(Component, *const ValueReference, usize, *mut FmiString) -> c_int;
    set_real = "fmi2SetReal": fn(Component, *const ValueReference, usize, *const Real) -> c_int;
    set_integer = "fmi2SetInteger": fn(Component, *const ValueReference, usize, *const Integer) -> c_int;
    set_boolean = "fmi2SetBoolean": fn(Component, *const ValueReference, usize, *const Boolean) -> c_int;
    set_string = "fmi2SetString": fn(Component, *const ValueReference, usize, *const FmiString) -> c_int;
    get_fmu_state = "fmi2GetFMUstate": fn(Component, *mut FmuStatePtr) -> c_int;
    set_fmu_state = "fmi2SetFMUstate": fn(Component, FmuStatePtr) -> c_int;
    free_fmu_state = "fmi2FreeFMUstate": fn(Component, *mut FmuStatePtr) -> c_int;
    serialized_fmu_state_size = "fmi2SerializedFMUstateSize": fn(Component, FmuStatePtr, *mut usize) -> c_int;
    serialize_fmu_state = "fmi2SerializeFMUstate": fn(Component, FmuStatePtr, *mut Byte, usize) -> c_int;
    deserialize_fmu_state = "fmi2DeSerializeFMUstate": fn(Component, *const Byte, usize, *mut FmuStatePtr) -> c_int;
    get_directional_derivative = "fmi2GetDirectionalDerivative": fn(Component, *const ValueReference, usize, *const ValueReference, usize, *const Real, *mut Real) -> c_int;
    set_real_input_derivatives = "fmi2SetRealInputDerivatives": fn(Component, *const ValueReference, usize, *const Integer, *const Real) -> c_int;
    get_real_output_derivatives = "fmi2GetRealOutputDerivatives": fn(Component, *const ValueReference, usize, *const Integer, *mut Real) -> c_int;
    do_step = "fmi2DoStep": fn(Component, Real, Real, Boolean) -> c_int;
    cancel_step = "fmi2CancelStep": fn(Component) -> c_int;
    get_status = "fmi2GetStatus": fn(Component, c_int, *mut c_int) -> c_int;
    get_real_status = "fmi2GetRealStatus": fn(Component, c_int, *mut Real) -> c_int;
    get_integer_status = "fmi2GetIntegerStatus": fn(Component, c_int, *mut Integer) -> c_int;
    get_boolean_status = "fmi2GetBooleanStatus": fn(Component, c_int, *mut Boolean) -> c_int;
    get_string_status = "fmi2GetStringStatus": fn(Component, c_int, *mut FmiString) -> c_int;
}

/// A loaded FMU: its model description and its functions. Loaded once per test process and
/// never unloaded (as importers that keep FMUs for the process lifetime).
pub struct Fmu {
    pub id: &'static str,
    pub xml: String,
    pub md: ModelDescription,
    pub api: Api,
    /// Where the library was mapped from (deleted after loading; the mapping stays).
    pub library_path: PathBuf,
    _lib: libloading::Library,
}

fn load(id: &'static str) -> Fmu {
    let tmp = tempfile::Builder::new()
        .prefix(&format!("fmu-test-{id}-"))
        .tempdir()
        .expect("temp dir");
    unzip_fmu(id, tmp.path());
    let xml = std::fs::read_to_string(tmp.path().join("modelDescription.xml"))
        .expect("modelDescription.xml at the archive root");
    let md = fmi2_description::parse(&xml).unwrap_or_else(|e| panic!("{id}: {e}"));
    let library_path = tmp.path().join(format!("binaries/linux64/{id}.so"));
    // SAFETY: loading runs the library's initialisers; ours has none beyond Rust's std.
    let lib = unsafe { libloading::Library::new(&library_path) }
        .unwrap_or_else(|e| panic!("dlopen {}: {e}", library_path.display()));
    // SAFETY: the FMU's exports have the fmi2FunctionTypes.h signatures declared in `api!`.
    let api = unsafe { Api::load(&lib) }.unwrap_or_else(|e| panic!("{id}: missing export {e}"));
    // The temporary directory goes now; the mapped library stays valid on Linux.
    drop(tmp);
    Fmu {
        id,
        xml,
        md,
        api,
        library_path,
        _lib: lib,
    }
}

/// The FMU of `id` (one of [`ids`]), loaded on first use and kept for the process.
pub fn fmu(id: &str) -> &'static Fmu {
    static LOADED: OnceLock<Vec<OnceLock<Fmu>>> = OnceLock::new();
    let slots = LOADED.get_or_init(|| ids().iter().map(|_| OnceLock::new()).collect());
    let i = ids()
        .iter()
        .position(|known| *known == id)
        .unwrap_or_else(|| panic!("unknown FMU {id} (modelDescription/ has {:?})", ids()));
    slots[i].get_or_init(|| load(ids()[i]))
}

pub fn controller() -> &'static Fmu {
    fmu(CONTROLLER)
}

pub fn plant() -> &'static Fmu {
    fmu(PLANT)
}

/// Every packaged FMU (one per model description).
pub fn all() -> Vec<&'static Fmu> {
    ids().iter().map(|id| fmu(id)).collect()
}

impl Fmu {
    /// The loaded library: the FMI 3.0 functions are resolved from it too ([`fmi3`]).
    pub fn library(&self) -> &libloading::Library {
        &self._lib
    }

    /// Another FMU of the project (the next one in [`ids`]): for the tests that hand one FMU's
    /// pointers, GUID or states to another.
    pub fn other(&self) -> &'static Fmu {
        let i = ids().iter().position(|id| *id == self.id).unwrap();
        fmu(ids()[(i + 1) % ids().len()])
    }

    pub fn variables(&self) -> &[ScalarVariable] {
        &self.md.model_variables.variables
    }

    pub fn var(&self, name: &str) -> &ScalarVariable {
        self.variables()
            .iter()
            .find(|v| v.name == name)
            .unwrap_or_else(|| panic!("{} has no variable {name}", self.id))
    }

    pub fn vr(&self, name: &str) -> u32 {
        self.var(name).value_reference
    }

    /// The names of the Real inputs, in XML order (every FMU of the project has one).
    pub fn real_inputs(&self) -> Vec<&str> {
        let inputs: Vec<&str> = self
            .variables()
            .iter()
            .filter(|v| v.causality == Causality::Input && v.var_type() == Some(VarType::Real))
            .map(|v| v.name.as_str())
            .collect();
        assert!(!inputs.is_empty(), "{} has no Real input", self.id);
        inputs
    }

    /// A Real parameter whose declared minimum is > 0, so 0 and negative values are refused.
    pub fn positive_parameter(&self) -> &str {
        self.variables()
            .iter()
            .find(|v| {
                v.causality == Causality::Parameter
                    && v.real.as_ref().and_then(|r| r.min).is_some_and(|m| m > 0.0)
            })
            .map(|v| v.name.as_str())
            .unwrap_or_else(|| panic!("{} has no parameter with min > 0", self.id))
    }

    /// Value references of every variable of type `ty`, in XML order.
    pub fn vrs(&self, ty: VarType) -> Vec<u32> {
        self.variables()
            .iter()
            .filter(|v| v.var_type() == Some(ty))
            .map(|v| v.value_reference)
            .collect()
    }

    pub fn vars_with(&self, causality: Causality) -> Vec<&ScalarVariable> {
        self.variables()
            .iter()
            .filter(|v| v.causality == causality)
            .collect()
    }

    /// A value reference that no variable of any type has.
    pub fn unknown_vr(&self) -> u32 {
        let max = self
            .variables()
            .iter()
            .map(|v| v.value_reference)
            .max()
            .unwrap_or(0);
        max + 1000
    }

    pub fn guid(&self) -> &str {
        &self.md.guid
    }

    pub fn log_categories(&self) -> Vec<String> {
        self.md
            .log_categories
            .as_ref()
            .map(|l| l.categories.iter().map(|c| c.name.clone()).collect())
            .unwrap_or_default()
    }

    pub fn version(&self) -> String {
        // SAFETY: returns a static NUL-terminated string.
        unsafe { CStr::from_ptr((self.api.get_version)()) }
            .to_string_lossy()
            .into_owned()
    }

    pub fn types_platform(&self) -> String {
        // SAFETY: returns a static NUL-terminated string.
        unsafe { CStr::from_ptr((self.api.get_types_platform)()) }
            .to_string_lossy()
            .into_owned()
    }

    /// Raw fmi2Instantiate with the test logger writing into `sink`.
    pub fn instantiate_raw(
        &self,
        name: Option<&CStr>,
        fmu_type: c_int,
        guid: Option<&CStr>,
        resources: Option<&CStr>,
        sink: &Sink,
        logging_on: bool,
    ) -> Component {
        let cb = callbacks(sink);
        let p = |s: Option<&CStr>| s.map_or(ptr::null(), CStr::as_ptr);
        // SAFETY: valid strings or NULL, a valid callbacks struct (copied by the FMU).
        unsafe {
            (self.api.instantiate)(
                p(name),
                fmu_type,
                p(guid),
                p(resources),
                &cb,
                0,
                logging_on as c_int,
            )
        }
    }
}

pub fn callbacks(sink: &Sink) -> CallbackFunctions {
    CallbackFunctions {
        logger: Some(fmi2_test_logger::logger()),
        allocate_memory: None,
        free_memory: None,
        step_finished: None,
        component_environment: sink.env(),
    }
}

/// Instantiation options.
pub struct Opts<'a> {
    pub name: &'a str,
    pub logging_on: bool,
    pub resources: Option<&'a str>,
}

impl Default for Opts<'_> {
    fn default() -> Self {
        Opts {
            name: "instance",
            logging_on: false,
            resources: None,
        }
    }
}

/// One instance with its own log. Freed on drop. May be moved between threads (FMI 2.0: an
/// instance is used by one thread at a time).
pub struct Instance {
    pub fmu: &'static Fmu,
    pub c: Component,
    pub sink: Box<Sink>,
}

// SAFETY: the component is used from one thread at a time; `Instance` is moved, not shared.
unsafe impl Send for Instance {}

impl Instance {
    pub fn new(fmu: &'static Fmu) -> Instance {
        Self::with(fmu, Opts::default())
    }

    pub fn with(fmu: &'static Fmu, opts: Opts<'_>) -> Instance {
        Self::try_with(fmu, opts).unwrap_or_else(|sink| {
            panic!(
                "{}: fmi2Instantiate returned NULL: {:#?}",
                fmu.id,
                sink.entries()
            )
        })
    }

    pub fn try_with(fmu: &'static Fmu, opts: Opts<'_>) -> Result<Instance, Box<Sink>> {
        let sink = Sink::new();
        let name = CString::new(opts.name).unwrap();
        let guid = CString::new(fmu.guid()).unwrap();
        let res = opts.resources.map(|r| CString::new(r).unwrap());
        let c = fmu.instantiate_raw(
            Some(&name),
            CS,
            Some(&guid),
            res.as_deref(),
            &sink,
            opts.logging_on,
        );
        if c.is_null() {
            Err(sink)
        } else {
            Ok(Instance { fmu, c, sink })
        }
    }

    fn api(&self) -> &'static Api {
        &self.fmu.api
    }

    pub fn log(&self) -> Vec<Entry> {
        self.sink.entries()
    }

    /// Assert a message containing `needle` was logged with `status`.
    pub fn assert_logged(&self, status: c_int, needle: &str) {
        assert!(
            self.sink.find(needle).iter().any(|e| e.status == status),
            "{}: expected a {} message containing {needle:?}; log: {:#?}",
            self.fmu.id,
            status_name(status),
            self.log()
        );
    }

    /// `assert_eq!` on a status, showing the log on failure.
    #[track_caller]
    pub fn expect(&self, got: c_int, want: c_int, what: &str) {
        assert_eq!(
            got,
            want,
            "{}: {what} returned {} instead of {}; log: {:#?}",
            self.fmu.id,
            status_name(got),
            status_name(want),
            self.log()
        );
    }

    pub fn setup(&self, start: f64, stop: Option<f64>) -> c_int {
        // SAFETY: live component.
        unsafe {
            (self.api().setup_experiment)(
                self.c,
                0,
                0.0,
                start,
                stop.is_some() as c_int,
                stop.unwrap_or(0.0),
            )
        }
    }
    pub fn enter(&self) -> c_int {
        // SAFETY: live component.
        unsafe { (self.api().enter_initialization_mode)(self.c) }
    }
    pub fn exit(&self) -> c_int {
        // SAFETY: live component.
        unsafe { (self.api().exit_initialization_mode)(self.c) }
    }
    /// SetupExperiment(start 0, no stop), Enter, Exit: all asserted fmi2OK.
    #[track_caller]
    pub fn init(&self) {
        self.expect(self.setup(0.0, None), OK, "fmi2SetupExperiment");
        self.expect(self.enter(), OK, "fmi2EnterInitializationMode");
        self.expect(self.exit(), OK, "fmi2ExitInitializationMode");
    }
    pub fn step(&self, t: f64, h: f64) -> c_int {
        // SAFETY: live component.
        unsafe { (self.api().do_step)(self.c, t, h, 1) }
    }
    pub fn terminate(&self) -> c_int {
        // SAFETY: live component.
        unsafe { (self.api().terminate)(self.c) }
    }
    pub fn reset(&self) -> c_int {
        // SAFETY: live component.
        unsafe { (self.api().reset)(self.c) }
    }
    pub fn set_debug_logging(&self, on: bool, categories: &[&CStr]) -> c_int {
        let p: Vec<FmiString> = categories.iter().map(|c| c.as_ptr()).collect();
        // SAFETY: live component, valid array of strings.
        unsafe { (self.api().set_debug_logging)(self.c, on as c_int, p.len(), p.as_ptr()) }
    }

    pub fn get_reals(&self, vrs: &[u32]) -> Result<Vec<f64>, c_int> {
        let mut out = vec![f64::NAN; vrs.len()];
        // SAFETY: arrays of nvr elements.
        let s = unsafe { (self.api().get_real)(self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr()) };
        if s == OK {
            Ok(out)
        } else {
            Err(s)
        }
    }
    pub fn get_integers(&self, vrs: &[u32]) -> Result<Vec<i32>, c_int> {
        let mut out = vec![i32::MIN; vrs.len()];
        // SAFETY: arrays of nvr elements.
        let s =
            unsafe { (self.api().get_integer)(self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr()) };
        if s == OK {
            Ok(out)
        } else {
            Err(s)
        }
    }
    pub fn get_booleans(&self, vrs: &[u32]) -> Result<Vec<c_int>, c_int> {
        let mut out = vec![-7; vrs.len()];
        // SAFETY: arrays of nvr elements.
        let s =
            unsafe { (self.api().get_boolean)(self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr()) };
        if s == OK {
            Ok(out)
        } else {
            Err(s)
        }
    }
    #[track_caller]
    pub fn get_real(&self, vr: u32) -> f64 {
        match self.get_reals(&[vr]) {
            Ok(v) => v[0],
            Err(s) => panic!(
                "{}: fmi2GetReal({vr}) = {}: {:#?}",
                self.fmu.id,
                status_name(s),
                self.log()
            ),
        }
    }
    #[track_caller]
    pub fn real(&self, name: &str) -> f64 {
        self.get_real(self.fmu.vr(name))
    }
    pub fn set_reals(&self, vrs: &[u32], values: &[f64]) -> c_int {
        assert_eq!(vrs.len(), values.len());
        // SAFETY: arrays of nvr elements.
        unsafe { (self.api().set_real)(self.c, vrs.as_ptr(), vrs.len(), values.as_ptr()) }
    }
    pub fn set_real(&self, vr: u32, v: f64) -> c_int {
        self.set_reals(&[vr], &[v])
    }
    pub fn set_real_named(&self, name: &str, v: f64) -> c_int {
        self.set_real(self.fmu.vr(name), v)
    }
    pub fn set_integer(&self, vr: u32, v: i32) -> c_int {
        // SAFETY: one element each.
        unsafe { (self.api().set_integer)(self.c, &vr, 1, &v) }
    }
    pub fn set_integer_named(&self, name: &str, v: i32) -> c_int {
        self.set_integer(self.fmu.vr(name), v)
    }
    pub fn set_boolean(&self, vr: u32, v: bool) -> c_int {
        let v = v as c_int;
        // SAFETY: one element each.
        unsafe { (self.api().set_boolean)(self.c, &vr, 1, &v) }
    }

    /// Every declared variable's value, as bits (Real), or value (Integer, Boolean), in XML
    /// order. Panics (with the log) if any read fails.
    #[track_caller]
    pub fn snapshot(&self) -> Vec<u64> {
        let reals = self
            .get_reals(&self.fmu.vrs(VarType::Real))
            .unwrap_or_else(|s| panic!("GetReal(all) = {}: {:#?}", status_name(s), self.log()));
        let ints = self
            .get_integers(&self.fmu.vrs(VarType::Integer))
            .unwrap_or_else(|s| panic!("GetInteger(all) = {}: {:#?}", status_name(s), self.log()));
        let bools = self
            .get_booleans(&self.fmu.vrs(VarType::Boolean))
            .unwrap_or_else(|s| panic!("GetBoolean(all) = {}: {:#?}", status_name(s), self.log()));
        reals
            .iter()
            .map(|r| r.to_bits())
            .chain(ints.iter().map(|&i| i as u32 as u64))
            .chain(bools.iter().map(|&b| b as u32 as u64))
            .collect()
    }

    /// Sets every Real input to a deterministic function of the step index `k` and `seed`
    /// (start value plus a small excursion), all asserted fmi2OK.
    #[track_caller]
    pub fn drive_inputs(&self, k: usize, seed: f64) {
        let inputs: Vec<(u32, f64)> = self
            .fmu
            .vars_with(Causality::Input)
            .iter()
            .filter_map(|v| match v.start() {
                Some(StartValue::Real(s)) => Some((v.value_reference, s)),
                _ => None,
            })
            .collect();
        let (vrs, vals): (Vec<u32>, Vec<f64>) = inputs
            .iter()
            .enumerate()
            .map(|(i, &(vr, s))| {
                let wiggle = 0.2 * (0.05 * k as f64 + 0.7 * i as f64 + seed).sin();
                (vr, s + wiggle * s.abs().max(0.05))
            })
            .unzip();
        self.expect(self.set_reals(&vrs, &vals), OK, "fmi2SetReal(inputs)");
    }

    /// From t0 on, `n` steps of `h` with driven inputs; a snapshot after each step.
    #[track_caller]
    pub fn run(&self, t0: f64, h: f64, n: usize, seed: f64) -> Vec<Vec<u64>> {
        (0..n)
            .map(|k| {
                self.drive_inputs(k, seed);
                let t = t0 + k as f64 * h;
                self.expect(self.step(t, h), OK, "fmi2DoStep");
                self.snapshot()
            })
            .collect()
    }

    pub fn get_state(&self) -> FmuStatePtr {
        let mut s: FmuStatePtr = ptr::null_mut();
        // SAFETY: valid out-pointer holding NULL (ask for a new state).
        let st = unsafe { (self.api().get_fmu_state)(self.c, &mut s) };
        self.expect(st, OK, "fmi2GetFMUstate");
        assert!(!s.is_null());
        s
    }
    // The state is an opaque handle passed to the FMU, which must check it (negative tests
    // hand it bad ones on purpose): nothing here dereferences it.
    #[allow(clippy::not_unsafe_ptr_arg_deref)]
    pub fn set_state(&self, s: FmuStatePtr) -> c_int {
        // SAFETY: a state from this FMU (or, for negative tests, a deliberately bad one the
        // FMU must refuse by its tag check).
        unsafe { (self.api().set_fmu_state)(self.c, s) }
    }
    pub fn free_state(&self, mut s: FmuStatePtr) {
        // SAFETY: a state from this FMU.
        let st = unsafe { (self.api().free_fmu_state)(self.c, &mut s) };
        self.expect(st, OK, "fmi2FreeFMUstate");
        assert!(s.is_null(), "fmi2FreeFMUstate must clear the pointer");
    }
    // The state is an opaque handle passed to the FMU, which must check it (negative tests
    // hand it bad ones on purpose): nothing here dereferences it.
    #[allow(clippy::not_unsafe_ptr_arg_deref)]
    pub fn serialize(&self, s: FmuStatePtr) -> Vec<u8> {
        let mut size = 0usize;
        // SAFETY: a state from this FMU, valid out-pointer.
        let st = unsafe { (self.api().serialized_fmu_state_size)(self.c, s, &mut size) };
        self.expect(st, OK, "fmi2SerializedFMUstateSize");
        let mut buf = vec![0u8; size];
        // SAFETY: buffer of `size` bytes.
        let st =
            unsafe { (self.api().serialize_fmu_state)(self.c, s, buf.as_mut_ptr().cast(), size) };
        self.expect(st, OK, "fmi2SerializeFMUstate");
        buf
    }
    pub fn deserialize(&self, bytes: &[u8]) -> Result<FmuStatePtr, c_int> {
        let mut s: FmuStatePtr = ptr::null_mut();
        // SAFETY: buffer of bytes.len() bytes, valid out-pointer holding NULL.
        let st = unsafe {
            (self.api().deserialize_fmu_state)(self.c, bytes.as_ptr().cast(), bytes.len(), &mut s)
        };
        if st == OK {
            assert!(!s.is_null());
            Ok(s)
        } else {
            assert!(s.is_null(), "a refused buffer must not produce a state");
            Err(st)
        }
    }
}

impl Drop for Instance {
    fn drop(&mut self) {
        // SAFETY: live component, freed once.
        unsafe { (self.fmu.api.free_instance)(self.c) };
    }
}

/// The environment pointer type the logger receives (for identity checks).
pub fn env_of(sink: &Sink) -> *mut c_void {
    sink.env()
}

/// `file:///...` URI of a path, percent-encoding everything but unreserved characters and `/`.
pub fn file_uri(path: &Path, triple_slash: bool) -> String {
    use std::os::unix::ffi::OsStrExt;
    let mut s = String::from(if triple_slash { "file://" } else { "file:" });
    for &b in path.as_os_str().as_bytes() {
        if b.is_ascii_alphanumeric() || b"/-._~".contains(&b) {
            s.push(b as char);
        } else {
            s.push_str(&format!("%{b:02X}"));
        }
    }
    s
}

/// Relative comparison: |a − b| ≤ tol·max(|a|, |b|) (exact equality for zeros).
pub fn close(a: f64, b: f64, tol: f64) -> bool {
    a == b || (a - b).abs() <= tol * a.abs().max(b.abs())
}

/// CRC-32 (IEEE) as the FMU-state format uses it, written here bitwise so the tests that reseal
/// tampered states do not share the FMU's implementation.
pub fn crc32(data: &[u8]) -> u32 {
    let mut crc = !0u32;
    for &byte in data {
        crc ^= byte as u32;
        for _ in 0..8 {
            crc = if crc & 1 != 0 {
                (crc >> 1) ^ 0xEDB8_8320
            } else {
                crc >> 1
            };
        }
    }
    !crc
}
