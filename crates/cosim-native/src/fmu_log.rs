//! The FMUs' log messages. The `fmi` crate hands every fmi2CallbackLogger message to the `log`
//! crate (target = instance name); this logger keeps the last one per instance, so that an
//! error can say *why* an FMU refused a call ("Jx = -1: must be in [1e-6, 100]") instead of
//! only its status. Only failing and warning calls log (the master instantiates with debug
//! logging off), so the lock is never taken in a healthy step.

use std::sync::{Mutex, Once};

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
