//! SIGINT and SIGTERM as a stop request that runs and extractions check between steps.

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, OnceLock};

/// The error of a run stopped by SIGINT or SIGTERM (the temporary files are removed by then).
pub const INTERRUPTED_MESSAGE: &str = "interrupted";

static STOP: OnceLock<Arc<AtomicBool>> = OnceLock::new();

/// From now on SIGINT and SIGTERM stop a run at its next step or extraction chunk, as an
/// error, so every temporary directory is removed on the way out (the default action would
/// end the process on the spot and leave them).
pub fn stop_on_signals() -> Result<(), String> {
    let flag = STOP.get_or_init(|| Arc::new(AtomicBool::new(false)));
    for signal in [signal_hook::consts::SIGINT, signal_hook::consts::SIGTERM] {
        signal_hook::flag::register(signal, Arc::clone(flag))
            .map_err(|e| format!("cannot handle signal {signal}: {e}"))?;
    }
    Ok(())
}

/// Whether a SIGINT or SIGTERM arrived (after [`stop_on_signals`]).
pub fn interrupted() -> bool {
    STOP.get().is_some_and(|f| f.load(Ordering::Relaxed))
}
