//! A loaded FMU, loaded once per test process, and its model description's queries.

use crate::{callbacks, ids, unzip_fmu, Api, CONTROLLER, PLANT};
use fmi2::types::Component;
use fmi2_description::model::{Causality, ModelDescription, ScalarVariable, VarType};
use fmi2_test_logger::Sink;
use std::ffi::{c_int, CStr};
use std::path::PathBuf;
use std::ptr;
use std::sync::OnceLock;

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
    /// The loaded library: the FMI 3.0 functions are resolved from it too ([`crate::fmi3`]).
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
