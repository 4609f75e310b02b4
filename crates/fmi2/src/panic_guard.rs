//! Panic containment that stays silent: a panic inside an FMI call is turned into fmi2Fatal and
//! logged through the importer's logger, so the default hook's "thread panicked" line must not
//! reach the importer's stderr. The hook is chained: panics outside FMI calls (in a Rust host
//! that links this crate) still go to the previous hook. The flag and the hook belong to this
//! layer, not to any model; the cdylib carries its own std, so the host's hook is untouched.

use std::cell::Cell;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::sync::Once;

thread_local! {
    static INSIDE_FMI_CALL: Cell<bool> = const { Cell::new(false) };
}

static INSTALL_HOOK: Once = Once::new();

/// Runs `f`, returning `Err(payload)` if it panicked, without printing anything.
pub fn contain<R>(f: impl FnOnce() -> R) -> std::thread::Result<R> {
    INSTALL_HOOK.call_once(|| {
        let previous = std::panic::take_hook();
        std::panic::set_hook(Box::new(move |info| {
            if !INSIDE_FMI_CALL.with(Cell::get) {
                previous(info)
            }
        }));
    });
    let outer = INSIDE_FMI_CALL.with(|c| c.replace(true));
    let result = catch_unwind(AssertUnwindSafe(f));
    INSIDE_FMI_CALL.with(|c| c.set(outer));
    result
}

#[cfg(test)]
mod tests {
    use super::contain;

    #[test]
    fn a_contained_panic_is_returned_and_the_flag_is_restored() {
        let r = contain(|| -> u32 { panic!("boom %s") });
        let payload = r.unwrap_err();
        assert_eq!(payload.downcast_ref::<&str>(), Some(&"boom %s"));
        assert_eq!(contain(|| 7).unwrap(), 7);
        assert!(!super::INSIDE_FMI_CALL.with(std::cell::Cell::get));
    }
}
