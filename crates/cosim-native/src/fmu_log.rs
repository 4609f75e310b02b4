//! The FMUs' log messages. The `fmi` crate hands every fmi2CallbackLogger message to the `log`
//! crate (target = instance name); this logger keeps the last one per instance, so that an
//! error can say *why* an FMU refused a call ("Jx = -1: must be in [1e-6, 100]") instead of
//! only its status. Only failing and warning calls log (the master instantiates with debug
//! logging off), so the lock is never taken in a healthy step.
//!
//! An FMI 3.0 message carries no instance name (the crate's fmi3LogMessageCallback sets the
//! target to the category, module path `fmu`): it is kept per thread, numbered, since the FMU
//! logs it on the thread of the call that failed. A 3.0 component notes the number before a
//! call ([`fmi3_mark`]) and, when the call fails, files what was logged since under its name
//! ([`claim_fmi3`]), where [`take_last`] finds it as it finds a 2.0 message.

use std::cell::RefCell;
use std::sync::{Mutex, Once};

thread_local! {
    /// The number of FMI 3.0 messages logged on this thread, and the last one.
    static FMI3: RefCell<(u64, Option<String>)> = const { RefCell::new((0, None)) };
}

/// The module path the `fmi` crate gives FMI 3.0 messages.
const FMI3_MODULE: &str = "fmu";

static LAST: Mutex<Vec<(String, String)>> = Mutex::new(Vec::new());
static LOGGER: LastMessage = LastMessage;

struct LastMessage;

impl log::Log for LastMessage {
    fn enabled(&self, metadata: &log::Metadata) -> bool {
        metadata.level() <= log::Level::Warn
    }

    fn log(&self, record: &log::Record) {
        if !self.enabled(record.metadata()) {
            return;
        }
        if record.module_path() == Some(FMI3_MODULE) {
            let message = record.args().to_string();
            FMI3.with(|m| {
                let mut m = m.borrow_mut();
                m.0 += 1;
                m.1 = Some(message);
            });
            return;
        }
        // A poisoned lock only means another thread panicked mid-update: the data is a list of
        // strings and still usable.
        let mut last = LAST.lock().unwrap_or_else(|p| p.into_inner());
        let message = record.args().to_string();
        match last
            .iter_mut()
            .find(|(target, _)| target == record.target())
        {
            Some(entry) => entry.1 = message,
            None => last.push((record.target().to_string(), message)),
        }
    }

    fn flush(&self) {}
}

/// Installs the logger once per process (a host program that installed its own keeps it: then
/// errors carry only the status).
pub fn install() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        if log::set_logger(&LOGGER).is_ok() {
            log::set_max_level(log::LevelFilter::Warn);
        }
    });
}

/// The last warning or error that instance `name` logged, taken (so it is reported once).
pub fn take_last(name: &str) -> Option<String> {
    let mut last = LAST.lock().unwrap_or_else(|p| p.into_inner());
    let i = last.iter().position(|(target, _)| target == name)?;
    Some(last.swap_remove(i).1)
}

/// How many FMI 3.0 messages this thread has seen: note it before a call.
pub fn fmi3_mark() -> u64 {
    FMI3.with(|m| m.borrow().0)
}

/// The last FMI 3.0 message logged on this thread since `mark`, taken.
pub fn fmi3_since(mark: u64) -> Option<String> {
    FMI3.with(|m| {
        let mut m = m.borrow_mut();
        if m.0 > mark {
            m.1.take()
        } else {
            None
        }
    })
}

/// Files the FMI 3.0 message logged since `mark` (if any) as instance `name`'s last one.
pub fn claim_fmi3(name: &str, mark: u64) {
    if let Some(message) = fmi3_since(mark) {
        let mut last = LAST.lock().unwrap_or_else(|p| p.into_inner());
        match last.iter_mut().find(|(target, _)| target == name) {
            Some(entry) => entry.1 = message,
            None => last.push((name.to_string(), message)),
        }
    }
}
