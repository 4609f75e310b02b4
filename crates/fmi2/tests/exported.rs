//! `export_fmu!` expands, type-checks against fmi2FunctionTypes.h (inside the
//! macro) and the exported functions work when called as an importer would.

mod common;

use std::ffi::{c_int, CStr, CString};
use std::ptr;

use common::toy::*;
use common::{callbacks, Toy};
use fmi2::types::FmuStatePtr;
use fmi2::Status;
use fmi2_test_logger::Sink;

fmi2::export_fmu!(Toy);

#[test]
fn exported_functions_drive_a_simulation() {
    let sink = Sink::new();
    let cb = callbacks(&sink);
    let name = CString::new("exported").unwrap();
    let guid = CString::new(GUID).unwrap();
    let uri = CString::new("file:///opt/fmu/resources").unwrap();
    unsafe {
        assert_eq!(CStr::from_ptr(fmi2GetVersion()).to_str().unwrap(), "2.0");
        assert_eq!(
            CStr::from_ptr(fmi2GetTypesPlatform()).to_str().unwrap(),
            "default"
        );
        let c = fmi2Instantiate(name.as_ptr(), 1, guid.as_ptr(), uri.as_ptr(), &cb, 0, 0);
        assert!(!c.is_null());
        let cats = [c"logEvents".as_ptr()];
        assert_eq!(fmi2SetDebugLogging(c, 1, 1, cats.as_ptr()), Status::Ok);
        let u = 0.5;
        assert_eq!(fmi2SetReal(c, &VR_U, 1, &u), Status::Ok);
        assert_eq!(fmi2SetupExperiment(c, 0, 0.0, 0.0, 1, 1.0), Status::Ok);
        assert_eq!(fmi2EnterInitializationMode(c), Status::Ok);
        assert_eq!(fmi2ExitInitializationMode(c), Status::Ok);
        let mut state: FmuStatePtr = ptr::null_mut();
        assert_eq!(fmi2GetFMUstate(c, &mut state), Status::Ok);
        let mut t = 0.0;
        for _ in 0..10 {
            assert_eq!(fmi2DoStep(c, t, 0.1, 1), Status::Ok);
            t += 0.1;
        }
        let mut y = 0.0;
        assert_eq!(fmi2GetReal(c, &VR_Y, 1, &mut y), Status::Ok);
        assert!(y != 0.0);
        let mut n: c_int = 0;
        assert_eq!(fmi2GetInteger(c, &VR_COUNT, 1, &mut n), Status::Ok);
        assert_eq!(n, 10);
        let mut b: c_int = 0;
        assert_eq!(fmi2GetBoolean(c, &VR_ENABLED, 1, &mut b), Status::Ok);
        assert_eq!(b, 1);
        let mut size = 0;
        assert_eq!(fmi2SerializedFMUstateSize(c, state, &mut size), Status::Ok);
        let mut buf = vec![0 as std::ffi::c_char; size];
        assert_eq!(
            fmi2SerializeFMUstate(c, state, buf.as_mut_ptr(), size),
            Status::Ok
        );
        let mut state2: FmuStatePtr = ptr::null_mut();
        assert_eq!(
            fmi2DeSerializeFMUstate(c, buf.as_ptr(), size, &mut state2),
            Status::Ok
        );
        assert_eq!(fmi2SetFMUstate(c, state2), Status::Ok);
        let mut y0 = 1.0;
        assert_eq!(fmi2GetReal(c, &VR_Y, 1, &mut y0), Status::Ok);
        assert_eq!(y0, 0.0);
        assert_eq!(fmi2FreeFMUstate(c, &mut state), Status::Ok);
        assert_eq!(fmi2FreeFMUstate(c, &mut state2), Status::Ok);
        assert_eq!(fmi2CancelStep(c), Status::Error);
        assert_eq!(fmi2Terminate(c), Status::Ok, "restored to StepComplete");
        fmi2FreeInstance(c);
    }
    let log = sink.entries();
    assert!(log
        .iter()
        .any(|e| e.category.as_deref() == Some("logEvents")));
    assert!(log.iter().any(|e| e.message.contains("fmi2CancelStep")));
}
