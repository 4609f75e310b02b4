//! Test harness: a toy model and a small importer driving the generic calls in
//! `fmi2::abi` with a real C-variadic logger.
#![allow(dead_code)]

pub mod toy;

use std::ffi::{c_int, CStr, CString};
use std::ptr;

use fmi2::abi;
use fmi2::types::{CallbackFunctions, Component, FmuStatePtr};
use fmi2::Status;
use fmi2_test_logger::{Entry, Sink};
pub use toy::Toy;

pub const CS: c_int = 1;
pub const ME: c_int = 0;

pub fn callbacks(sink: &Sink) -> CallbackFunctions {
    CallbackFunctions {
        logger: Some(fmi2_test_logger::logger()),
        allocate_memory: None,
        free_memory: None,
        step_finished: None,
        component_environment: sink.env(),
    }
}

/// An instance plus its log. The component pointer may be sent across threads.
pub struct Fmu {
    pub c: Component,
    pub sink: Box<Sink>,
}

// SAFETY: an instance may be used from any one thread at a time; `Fmu` is moved,
// never shared.
unsafe impl Send for Fmu {}

impl Fmu {
    pub fn try_new(name: &str, logging_on: bool, uri: Option<&str>) -> (Component, Box<Sink>) {
        let sink = Sink::new();
        let cb = callbacks(&sink);
        let name = CString::new(name).unwrap();
        let guid = CString::new(toy::GUID).unwrap();
        let uri = uri.map(|u| CString::new(u).unwrap());
        let c = unsafe {
            abi::instantiate::<Toy>(
                name.as_ptr(),
                CS,
                guid.as_ptr(),
                uri.as_ref().map_or(ptr::null(), |u| u.as_ptr()),
                &cb,
                0,
                logging_on as c_int,
            )
        };
        (c, sink)
    }

    pub fn new(name: &str) -> Fmu {
        let (c, sink) = Self::try_new(name, false, Some("file:///tmp/toy%20res"));
        assert!(!c.is_null(), "instantiate failed: {:?}", sink.entries());
        Fmu { c, sink }
    }

    pub fn log(&self) -> Vec<Entry> {
        self.sink.entries()
    }

    /// Assert that a message containing `needle` was logged with `status`.
    pub fn assert_logged(&self, status: Status, needle: &str) {
        let hits = self.sink.find(needle);
        assert!(
            hits.iter().any(|e| e.status == status as c_int),
            "expected {status:?} message containing {needle:?}, log: {:#?}",
            self.log()
        );
    }

    pub fn setup(&self, start: f64) -> Status {
        unsafe { abi::setup_experiment::<Toy>(self.c, 0, 0.0, start, 0, 0.0) }
    }
    pub fn enter(&self) -> Status {
        unsafe { abi::enter_initialization_mode::<Toy>(self.c) }
    }
    pub fn exit(&self) -> Status {
        unsafe { abi::exit_initialization_mode::<Toy>(self.c) }
    }
    /// Setup at `start`, enter and exit initialisation, all asserted OK.
    pub fn init(&self, start: f64) {
        assert_eq!(self.setup(start), Status::Ok);
        assert_eq!(self.enter(), Status::Ok);
        assert_eq!(self.exit(), Status::Ok, "{:#?}", self.log());
    }
    pub fn step(&self, t: f64, h: f64) -> Status {
        unsafe { abi::do_step::<Toy>(self.c, t, h, 1) }
    }
    pub fn terminate(&self) -> Status {
        unsafe { abi::terminate::<Toy>(self.c) }
    }
    pub fn reset(&self) -> Status {
        unsafe { abi::reset::<Toy>(self.c) }
    }
    pub fn get_reals(&self, vrs: &[u32]) -> Result<Vec<f64>, Status> {
        let mut out = vec![f64::NAN; vrs.len()];
        let s = unsafe { abi::get_real::<Toy>(self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr()) };
        if s == Status::Ok {
            Ok(out)
        } else {
            Err(s)
        }
    }
    pub fn get_real(&self, vr: u32) -> f64 {
        self.get_reals(&[vr])
            .unwrap_or_else(|s| panic!("get_real({vr}) = {s:?}: {:#?}", self.log()))[0]
    }
    pub fn set_real(&self, vr: u32, v: f64) -> Status {
        unsafe { abi::set_real::<Toy>(self.c, &vr, 1, &v) }
    }
    pub fn get_integer(&self, vr: u32) -> Result<i32, Status> {
        let mut v = -99;
        let s = unsafe { abi::get_integer::<Toy>(self.c, &vr, 1, &mut v) };
        if s == Status::Ok {
            Ok(v)
        } else {
            Err(s)
        }
    }
    pub fn set_integer(&self, vr: u32, v: i32) -> Status {
        unsafe { abi::set_integer::<Toy>(self.c, &vr, 1, &v) }
    }
    pub fn get_boolean(&self, vr: u32) -> Result<c_int, Status> {
        let mut v = -99;
        let s = unsafe { abi::get_boolean::<Toy>(self.c, &vr, 1, &mut v) };
        if s == Status::Ok {
            Ok(v)
        } else {
            Err(s)
        }
    }
    pub fn set_boolean(&self, vr: u32, v: c_int) -> Status {
        unsafe { abi::set_boolean::<Toy>(self.c, &vr, 1, &v) }
    }
    pub fn set_debug_logging(&self, on: bool, cats: &[&CStr]) -> Status {
        let ptrs: Vec<_> = cats.iter().map(|c| c.as_ptr()).collect();
        unsafe { abi::set_debug_logging::<Toy>(self.c, on as c_int, ptrs.len(), ptrs.as_ptr()) }
    }
    pub fn get_state(&self) -> FmuStatePtr {
        let mut s: FmuStatePtr = ptr::null_mut();
        assert_eq!(
            unsafe { abi::get_fmu_state::<Toy>(self.c, &mut s) },
            Status::Ok
        );
        assert!(!s.is_null());
        s
    }
    pub fn set_state(&self, s: FmuStatePtr) -> Status {
        unsafe { abi::set_fmu_state::<Toy>(self.c, s) }
    }
    pub fn free_state(&self, mut s: FmuStatePtr) {
        assert_eq!(
            unsafe { abi::free_fmu_state::<Toy>(self.c, &mut s) },
            Status::Ok
        );
        assert!(s.is_null());
    }
    pub fn serialize(&self, s: FmuStatePtr) -> Vec<u8> {
        let mut size = 0usize;
        assert_eq!(
            unsafe { abi::serialized_fmu_state_size::<Toy>(self.c, s, &mut size) },
            Status::Ok
        );
        let mut buf = vec![0u8; size];
        assert_eq!(
            unsafe { abi::serialize_fmu_state::<Toy>(self.c, s, buf.as_mut_ptr().cast(), size) },
            Status::Ok
        );
        buf
    }
    pub fn deserialize(&self, bytes: &[u8]) -> Result<FmuStatePtr, Status> {
        let mut s: FmuStatePtr = ptr::null_mut();
        let st = unsafe {
            abi::deserialize_fmu_state::<Toy>(self.c, bytes.as_ptr().cast(), bytes.len(), &mut s)
        };
        if st == Status::Ok {
            Ok(s)
        } else {
            Err(st)
        }
    }
    pub fn model(&self) -> Toy {
        unsafe { abi::instance::<Toy>(self.c) }
            .expect("live instance")
            .model()
            .clone()
    }
    /// Outputs after each of `n` steps of `h` starting at `t0`, as bit patterns.
    pub fn run(&self, t0: f64, h: f64, n: usize) -> Vec<u64> {
        let mut out = Vec::with_capacity(n);
        let mut t = t0;
        for _ in 0..n {
            assert_eq!(self.step(t, h), Status::Ok, "{:#?}", self.log());
            t += h;
            out.push(self.get_real(toy::VR_Y).to_bits());
        }
        out
    }
}

impl Drop for Fmu {
    fn drop(&mut self) {
        unsafe { abi::free_instance::<Toy>(self.c) };
    }
}
