//! A real C-variadic `fmi2CallbackLogger` for tests.
//!
//! Stable Rust can call but not define C-variadic functions, and calling a
//! non-variadic function through a variadic pointer is undefined behaviour. So the
//! logger is ten lines of C (compiled by `cc`), which formats with `vsnprintf`
//! exactly as an importer does and hands the result to a Rust [`Sink`] passed as
//! the component environment.

#![deny(rustdoc::broken_intra_doc_links)]

use std::ffi::{c_char, c_int, c_void, CStr};
use std::sync::Mutex;

/// One logger call as the importer would print it.
#[derive(Debug, Clone, PartialEq)]
pub struct Entry {
    /// `None` when the FMU passed NULL (which it must never do).
    pub instance: Option<String>,
    pub status: c_int,
    pub category: Option<String>,
    pub message: String,
}

type Record = unsafe extern "C" fn(*mut c_void, *const c_char, c_int, *const c_char, *const c_char);

/// Collects logger calls; pass `sink.env()` as `componentEnvironment`.
#[repr(C)]
pub struct Sink {
    record: Record, // must stay first: logger.c reads it
    entries: Mutex<Vec<Entry>>,
}

unsafe extern "C" {
    fn fmi2_test_logger(
        env: *mut c_void,
        instance: *const c_char,
        status: c_int,
        category: *const c_char,
        message: *const c_char,
        ...
    );
}

/// The logger, typed as `fmi2CallbackLogger`.
pub type Logger =
    unsafe extern "C" fn(*mut c_void, *const c_char, c_int, *const c_char, *const c_char, ...);

pub fn logger() -> Logger {
    fmi2_test_logger
}

/// SAFETY: only called by logger.c with `sink` = a live `Sink` and NUL-terminated
/// strings (or NULL) valid for the duration of the call.
unsafe extern "C" fn record(
    sink: *mut c_void,
    instance: *const c_char,
    status: c_int,
    category: *const c_char,
    message: *const c_char,
) {
    let text = |p: *const c_char| {
        // SAFETY: see above; NULL is checked first.
        (!p.is_null()).then(|| unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned())
    };
    // SAFETY: `sink` is the `Sink` whose address the test passed as environment.
    let sink = unsafe { &*(sink as *const Sink) };
    let entry = Entry {
        instance: text(instance),
        status,
        category: text(category),
        message: text(message).unwrap_or_default(),
    };
    sink.entries.lock().unwrap().push(entry);
}

impl Sink {
    /// Boxed so its address (the environment pointer) stays put.
    pub fn new() -> Box<Sink> {
        Box::new(Sink {
            record,
            entries: Mutex::new(Vec::new()),
        })
    }

    pub fn env(&self) -> *mut c_void {
        self as *const Sink as *mut c_void
    }

    pub fn entries(&self) -> Vec<Entry> {
        self.entries.lock().unwrap().clone()
    }

    pub fn clear(&self) {
        self.entries.lock().unwrap().clear();
    }

    /// Messages containing `needle`.
    pub fn find(&self, needle: &str) -> Vec<Entry> {
        self.entries()
            .into_iter()
            .filter(|e| e.message.contains(needle))
            .collect()
    }
}
