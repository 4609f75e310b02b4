//! The FMI 3.0 layer in process, on a small declared model (a lag with an array gain and a
//! panic trigger): panics are contained as fmi3Fatal, a NULL logger is allowed, a model without
//! a 3.0 interface is refused with the reason, and the step path allocates nothing. (The packaged
//! FMUs are tested through their binaries in crate fmu-conformance.)

use std::ffi::{c_char, c_int, c_void, CStr};
use std::sync::Mutex;

use fmi2::fmi3::abi;
use fmi2::fmi3::types::Status;
use fmi2::{FmuModel, ModelError};
use mac_test_support::counting_allocator::{allocations_in, CountingAllocator};
use serde::{Deserialize, Serialize};

#[global_allocator]
static ALLOCATOR: CountingAllocator = CountingAllocator;

mod common;

#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct LagConfig {
    pub k: [f64; 3],
    pub panic_at: i32,
    pub on: bool,
}

#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Lag {
    pub config: LagConfig,
    pub u: f64,
    pub y: f64,
    pub count: i32,
}

mod iface {
    use super::Lag;

    fmi2::declare! {
        /// A lag y' = (k1 + k2 + k3) u - y, for the tests of the FMI 3.0 layer.
        model Lag("lag3") as s, config s.config, experiment(0.0, 1.0, 0.01),
            guid("{5b1d7c2e-3a4f-5c6d-8e9f-0a1b2c3d4e5f}"), fmi3_arrays(all());

        /// input
        VR_U = 1 "u": Real input continuous => s.u;
        /// output
        VR_Y = 2 "y": Real output continuous after[VR_K] => s.y;
        /// gain {n}
        VR_K[3] = 3 "k": Real parameter fixed => s.config.k[i];
        /// do_step panics at this count (0: never)
        VR_PANIC_AT = 6 "panic_at": Integer parameter tunable => s.config.panic_at;
        /// enabled
        VR_ON = 7 "on": Boolean parameter fixed => s.config.on;
    }
}
use iface::*;

// By hand rather than `exported`: exports would clash with those of the FMU crates that the
// test support links into this binary. The calls go through the generic functions instead.
impl fmi2::Interface for Lag {
    const GUID: &'static str = GUID;
    const MODEL_IDENTIFIER: &'static str = MODEL_IDENTIFIER;

    fn variables() -> &'static [fmi2::VariableInfo] {
        VARIABLES
    }
    fn variable_index(ty: fmi2::VarType, vr: u32) -> Option<usize> {
        variable_index(ty, vr)
    }
    fn variables3() -> Result<&'static [fmi2::Variable3], &'static str> {
        VARIABLES3
    }
    fn variable3_index(vr: u32) -> Option<usize> {
        variable3_index(vr)
    }
    fn get_real(&self, vr: u32) -> Result<f64, ModelError> {
        self.declared_get_real(vr)
    }
    fn set_real(&mut self, vr: u32, v: f64) -> Result<(), ModelError> {
        Self::declared_check_real(vr, v)?;
        self.declared_set_real(vr, v)
    }
    fn check_real(&self, vr: u32, v: f64) -> Result<(), ModelError> {
        Self::declared_check_real(vr, v)
    }
    fn get_integer(&self, vr: u32) -> Result<i32, ModelError> {
        self.declared_get_integer(vr)
    }
    fn set_integer(&mut self, vr: u32, v: i32) -> Result<(), ModelError> {
        self.declared_set_integer(vr, v)
    }
    fn get_boolean(&self, vr: u32) -> Result<bool, ModelError> {
        self.declared_get_boolean(vr)
    }
    fn set_boolean(&mut self, vr: u32, v: bool) -> Result<(), ModelError> {
        self.declared_set_boolean(vr, v)
    }
}

impl FmuModel for Lag {
    fn instantiate(_resources: Option<&std::path::Path>) -> Self {
        Lag {
            config: LagConfig {
                k: [1.0, 2.0, 3.0],
                panic_at: 0,
                on: true,
            },
            u: 0.0,
            y: 0.0,
            count: 0,
        }
    }

    fn exit_initialization(&mut self) -> Result<(), ModelError> {
        Ok(())
    }

    fn do_step(&mut self, _t: f64, h: f64) -> Result<(), ModelError> {
        self.count += 1;
        if self.count == self.config.panic_at {
            panic!("the lag was told to panic at step {}", self.count);
        }
        let k: f64 = self.config.k.iter().sum();
        self.y += h * (k * self.u - self.y);
        Ok(())
    }
}

static LOG: Mutex<Vec<(c_int, String)>> = Mutex::new(Vec::new());

unsafe extern "C" fn record(
    _env: *mut c_void,
    status: c_int,
    _category: *const c_char,
    message: *const c_char,
) {
    // SAFETY: the layer passes a NUL-terminated message.
    let text = unsafe { CStr::from_ptr(message) }
        .to_string_lossy()
        .into_owned();
    LOG.lock().unwrap().push((status, text));
}

fn logged(needle: &str) -> bool {
    LOG.lock().unwrap().iter().any(|(_, m)| m.contains(needle))
}

fn instantiate(log: bool) -> *mut c_void {
    // SAFETY: valid strings; the callback is a plain function.
    unsafe {
        abi::instantiate_co_simulation::<Lag>(
            c"lag".as_ptr(),
            c"{5b1d7c2e-3a4f-5c6d-8e9f-0a1b2c3d4e5f}".as_ptr(),
            std::ptr::null(),
            0,
            0,
            0,
            0,
            std::ptr::null(),
            0,
            std::ptr::null_mut(),
            if log { Some(record) } else { None },
            None,
        )
    }
}

fn init(c: *mut c_void) {
    // SAFETY: a live instance.
    unsafe {
        assert_eq!(
            abi::enter_initialization_mode::<Lag>(c, 0, 0.0, 0.0, 0, 0.0),
            Status::Ok
        );
        assert_eq!(abi::exit_initialization_mode::<Lag>(c), Status::Ok);
    }
}

fn step(c: *mut c_void, t: f64, h: f64) -> Status {
    let (mut a, mut b, mut e, mut last) = (0, 0, 0, 0.0);
    // SAFETY: a live instance, valid out-pointers.
    unsafe { abi::do_step::<Lag>(c, t, h, 0, &mut a, &mut b, &mut e, &mut last) }
}

#[test]
fn a_panic_in_the_model_is_fatal_with_a_message_and_only_free_remains() {
    let c = instantiate(true);
    assert!(!c.is_null());
    let at = 3;
    // SAFETY: a live instance; arrays of one element.
    unsafe {
        assert_eq!(
            abi::set_int32::<Lag>(c, &VR_PANIC_AT, 1, &at, 1),
            Status::Ok
        )
    };
    init(c);
    assert_eq!(step(c, 0.0, 0.01), Status::Ok);
    assert_eq!(step(c, 0.01, 0.01), Status::Ok);
    assert_eq!(step(c, 0.02, 0.01), Status::Fatal);
    assert!(logged(
        "panic in the model: the lag was told to panic at step 3"
    ));
    assert!(logged("only fmi3FreeInstance is allowed now"));
    assert_eq!(step(c, 0.03, 0.01), Status::Error);
    let mut y = 0.0;
    // SAFETY: a live (fatal) instance.
    unsafe {
        assert_eq!(
            abi::get_float64::<Lag>(c, &VR_Y, 1, &mut y, 1),
            Status::Error
        );
        abi::free_instance::<Lag>(c);
    }
}

#[test]
fn without_a_logger_the_calls_still_answer() {
    let c = instantiate(false);
    assert!(!c.is_null(), "FMI 3.0 allows a NULL logMessage");
    init(c);
    assert_eq!(
        step(c, 0.0, 0.0),
        Status::Error,
        "h = 0 is refused, logged to nobody"
    );
    assert_eq!(step(c, 0.0, 0.01), Status::Ok);
    // SAFETY: a live instance.
    unsafe { abi::free_instance::<Lag>(c) };
}

#[test]
fn the_array_and_its_dependencies_come_from_the_declaration() {
    const {
        assert!(
            FMI3_ARRAYS && !FMI3_IS_FMI2,
            "fmi3_arrays(all()) presents the arrays"
        )
    };
    let table = VARIABLES3.expect("the lag has a 3.0 interface");
    let k = table.iter().find(|v| v.name == "k").unwrap();
    assert_eq!(
        (k.vr, k.dimension, k.elements),
        (3, Some(3), &[3u32, 4, 5][..])
    );
    let y = table.iter().find(|v| v.name == "y").unwrap();
    assert!(y.initial_unknown);
    assert_eq!(
        y.initial_dependencies,
        Some(&[3u32][..]),
        "k[1..3] is the array k"
    );
}

#[test]
fn declarations_fmi3_cannot_take_give_no_3_0_interface_and_say_why() {
    let why = common::toy::iface::VARIABLES3.expect_err("the toy shares value references");
    assert!(why.contains("value reference 0"), "{why}");
}

#[test]
fn the_step_path_does_not_allocate() {
    let c = instantiate(true);
    init(c);
    let k = [0.5, 0.25, 0.25];
    let vrs = [VR_Y, VR_K_1];
    let mut out = [0.0; 4];
    let mut t = 0.0;
    let (allocations, ()) = allocations_in(|| {
        for _ in 0..1000 {
            // SAFETY: a live instance; arrays of the sizes given.
            unsafe {
                assert_eq!(abi::set_float64::<Lag>(c, &VR_U, 1, &0.3, 1), Status::Ok);
                assert_eq!(step(c, t, 0.001), Status::Ok);
                assert_eq!(
                    abi::get_float64::<Lag>(c, vrs.as_ptr(), 2, out.as_mut_ptr(), 4),
                    Status::Ok
                );
            }
            t += 0.001;
        }
    });
    assert_eq!(allocations, 0, "allocations on the FMI 3.0 step path");
    assert_eq!(&out[1..], &[1.0, 2.0, 3.0]);
    // SAFETY: a fixed parameter in Step Mode: refused (and allowed to allocate its message).
    unsafe {
        assert_eq!(
            abi::set_float64::<Lag>(c, &VR_K_1, 1, k.as_ptr(), 3),
            Status::Error
        )
    };
    // SAFETY: a live instance.
    unsafe { abi::free_instance::<Lag>(c) };
}
