//! Logging through the importer's `fmi2CallbackLogger` or `fmi3LogMessageCallback`.
//!
//! To FMI 2.0 the message always travels as data (`"%s", msg`) because importers apply
//! printf formatting; errors are logged whatever debug logging says; the category
//! is never NULL and always one of the declared ones.

use std::ffi::{c_int, CStr, CString};
use std::fmt;

use crate::types::{CallbackFunctions, Status};

/// The log categories every FMU built on this layer declares and uses (the model description
/// lists them, with [`Category::description`]).
pub const REQUIRED_LOG_CATEGORIES: &[&str] = &[
    "logEvents",
    "logStatusWarning",
    "logStatusDiscard",
    "logStatusError",
    "logStatusFatal",
    "logAll",
];

/// The categories of `REQUIRED_LOG_CATEGORIES`, in the same order.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Category {
    Events,
    StatusWarning,
    StatusDiscard,
    StatusError,
    StatusFatal,
    All,
}

impl Category {
    pub const ALL: [Category; 6] = [
        Category::Events,
        Category::StatusWarning,
        Category::StatusDiscard,
        Category::StatusError,
        Category::StatusFatal,
        Category::All,
    ];

    pub fn name(self) -> &'static CStr {
        match self {
            Category::Events => c"logEvents",
            Category::StatusWarning => c"logStatusWarning",
            Category::StatusDiscard => c"logStatusDiscard",
            Category::StatusError => c"logStatusError",
            Category::StatusFatal => c"logStatusFatal",
            Category::All => c"logAll",
        }
    }

    /// The `description` of the category in a model description.
    pub fn description(self) -> &'static str {
        match self {
            Category::Events => "Events: initialisation, resets, state restores",
            Category::StatusWarning => "Warnings",
            Category::StatusDiscard => "Discarded calls: unsupported status queries",
            Category::StatusError => "Errors: rejected values and calls",
            Category::StatusFatal => "Fatal errors: internal faults contained at the C boundary",
            Category::All => "Everything, including per-call debug messages",
        }
    }

    fn bit(self) -> u32 {
        1 << (self as u32)
    }

    pub fn from_name(name: &[u8]) -> Option<Category> {
        Self::ALL.into_iter().find(|c| c.name().to_bytes() == name)
    }
}

/// `fmi3LogMessageCallback`: not variadic; the status is an `fmi3Status` enum, an `int`.
pub type LogMessageCallback = unsafe extern "C" fn(
    env: *mut std::ffi::c_void,
    status: c_int,
    category: *const std::ffi::c_char,
    message: *const std::ffi::c_char,
);

/// Where messages go: the callback of the standard the instance was made through.
#[derive(Clone, Copy)]
enum Sink {
    Fmi2(CallbackFunctions),
    Fmi3 {
        environment: *mut std::ffi::c_void,
        callback: Option<LogMessageCallback>,
    },
}

/// The importer's callbacks (copied: we keep none of the caller's pointers) and
/// the debug-logging switches.
#[derive(Clone)]
pub struct Logger {
    sink: Sink,
    instance_name: CString,
    logging_on: bool,
    enabled: u32,
}

// SAFETY: the callbacks and the environment pointer belong to the importer, which
// may use an instance from any one thread at a time (FMI 2.0 leaves thread
// safety to it); the layer adds no shared state.
unsafe impl Send for Logger {}

impl Logger {
    /// `logging_on` as given to fmi2Instantiate: all categories on or off.
    pub fn new(callbacks: CallbackFunctions, instance_name: &CStr, logging_on: bool) -> Logger {
        Logger::with_sink(Sink::Fmi2(callbacks), instance_name, logging_on)
    }

    /// For an FMI 3.0 instance: `callback` (may be NULL, then nothing is logged) with the
    /// importer's `instanceEnvironment`.
    pub fn fmi3(
        environment: *mut std::ffi::c_void,
        callback: Option<LogMessageCallback>,
        instance_name: &CStr,
        logging_on: bool,
    ) -> Logger {
        let sink = Sink::Fmi3 {
            environment,
            callback,
        };
        Logger::with_sink(sink, instance_name, logging_on)
    }

    fn with_sink(sink: Sink, instance_name: &CStr, logging_on: bool) -> Logger {
        Logger {
            sink,
            instance_name: instance_name.to_owned(),
            logging_on,
            enabled: if logging_on { u32::MAX } else { 0 },
        }
    }

    pub fn instance_name(&self) -> &CStr {
        &self.instance_name
    }

    /// fmi2SetDebugLogging: with no categories, all of them; unknown names are an error
    /// (nothing changes then).
    pub fn set_debug_logging(&mut self, on: bool, categories: &[&CStr]) -> Result<(), String> {
        let mut bits = 0;
        for c in categories {
            match Category::from_name(c.to_bytes()) {
                // logAll stands for every category.
                Some(Category::All) => bits = u32::MAX,
                Some(cat) => bits |= cat.bit(),
                None => return Err(format!("unknown log category '{}'", c.to_string_lossy())),
            }
        }
        if categories.is_empty() {
            bits = u32::MAX;
        }
        if on {
            self.enabled |= bits;
            self.logging_on = true;
        } else {
            self.enabled &= !bits;
            self.logging_on = self.enabled != 0;
        }
        Ok(())
    }

    /// Discards and worse always go out. So do warnings, unless the importer chose categories
    /// that leave logStatusWarning out: a call that returns fmi2Warning has logged its reason
    /// (FMI 2.0), also with debug logging off. The rest follows fmi2SetDebugLogging.
    pub fn is_enabled(&self, status: Status, category: Category) -> bool {
        let chosen = self.logging_on && self.enabled & category.bit() != 0;
        status >= Status::Discard || chosen || (status == Status::Warning && !self.logging_on)
    }

    /// Format and send, unless filtered out (then nothing is formatted or allocated).
    pub fn log(&self, status: Status, category: Category, args: fmt::Arguments<'_>) {
        if !self.is_enabled(status, category) {
            return;
        }
        let has_callback = match self.sink {
            Sink::Fmi2(callbacks) => callbacks.logger.is_some(),
            Sink::Fmi3 { callback, .. } => callback.is_some(),
        };
        if !has_callback {
            return;
        }
        let text = fmt::format(args).replace('\0', "\u{FFFD}");
        // Cannot fail: NULs were just replaced.
        let msg = CString::new(text).unwrap_or_default();
        match self.sink {
            Sink::Fmi2(CallbackFunctions {
                logger: Some(logger),
                component_environment,
                ..
            }) => {
                // SAFETY: the logger is the importer's fmi2CallbackLogger; every string is
                // NUL-terminated and outlives the call; the variadic part is exactly one
                // `const char*`, matching the "%s" format.
                unsafe {
                    logger(
                        component_environment,
                        self.instance_name.as_ptr(),
                        status as c_int,
                        category.name().as_ptr(),
                        c"%s".as_ptr(),
                        msg.as_ptr(),
                    )
                }
            }
            Sink::Fmi3 {
                environment,
                callback: Some(callback),
            } => {
                // fmi3Status has no Pending: the layer never logs with it.
                let status = (status as c_int).min(Status::Fatal as c_int);
                // SAFETY: the importer's fmi3LogMessageCallback; both strings are
                // NUL-terminated and outlive the call.
                unsafe { callback(environment, status, category.name().as_ptr(), msg.as_ptr()) }
            }
            _ => {}
        }
    }

    pub fn error(&self, args: fmt::Arguments<'_>) {
        self.log(Status::Error, Category::StatusError, args);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn categories_are_the_declared_ones() {
        let names: Vec<&str> = Category::ALL
            .iter()
            .map(|c| c.name().to_str().unwrap())
            .collect();
        assert_eq!(names, REQUIRED_LOG_CATEGORIES);
    }

    fn no_callbacks() -> CallbackFunctions {
        CallbackFunctions {
            logger: None,
            allocate_memory: None,
            free_memory: None,
            step_finished: None,
            component_environment: std::ptr::null_mut(),
        }
    }

    #[test]
    fn filtering() {
        let mut l = Logger::new(no_callbacks(), c"i", false);
        assert!(l.is_enabled(Status::Error, Category::StatusError));
        assert!(l.is_enabled(Status::Fatal, Category::StatusFatal));
        assert!(!l.is_enabled(Status::Ok, Category::Events));
        l.set_debug_logging(true, &[c"logEvents"]).unwrap();
        assert!(l.is_enabled(Status::Ok, Category::Events));
        assert!(!l.is_enabled(Status::Warning, Category::StatusWarning));
        l.set_debug_logging(true, &[]).unwrap();
        assert!(l.is_enabled(Status::Warning, Category::StatusWarning));
        l.set_debug_logging(false, &[c"logEvents"]).unwrap();
        assert!(!l.is_enabled(Status::Ok, Category::Events));
        assert!(l.is_enabled(Status::Warning, Category::StatusWarning));
        l.set_debug_logging(false, &[]).unwrap();
        // Debug logging off: warnings still reach the importer (the call returns fmi2Warning).
        assert!(l.is_enabled(Status::Warning, Category::StatusWarning));
        assert!(!l.is_enabled(Status::Ok, Category::Events));
        l.set_debug_logging(true, &[c"logAll"]).unwrap();
        assert!(l.is_enabled(Status::Ok, Category::Events));
        assert!(l
            .set_debug_logging(true, &[c"logNope"])
            .unwrap_err()
            .contains("logNope"));
    }
}
