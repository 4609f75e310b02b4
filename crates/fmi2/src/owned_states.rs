//! The FMU states an instance has handed out (fmi2GetFMUstate, fmi2DeSerializeFMUstate) and not
//! yet had back through fmi2FreeFMUstate. FMI 2.0 says fmi2FreeInstance frees all memory the FMU
//! allocated, so the instance owns its states and frees the remaining ones when it is dropped.
//!
//! A handle is dereferenced only after it is found among them, so a foreign pointer (another
//! FMU, another instance, garbage) or a stale one (already freed) is refused without being read.
//! States are therefore tied to the instance that made them; to move one to another instance,
//! serialise it.

use std::collections::HashSet;
use std::ptr::NonNull;

use crate::fmu_state::Snapshot;
use crate::types::FmuStatePtr;

pub struct OwnedStates<M> {
    live: HashSet<NonNull<Snapshot<M>>>,
}

// SAFETY: every pointer in `live` came from a Box this set alone owns (the importer's copies are
// opaque handles, used only through this instance, by one thread at a time); moving the set
// moves that ownership, exactly as moving a Vec<Box<Snapshot<M>>> would.
unsafe impl<M: Send> Send for OwnedStates<M> {}

impl<M> OwnedStates<M> {
    pub fn new() -> Self {
        OwnedStates {
            live: HashSet::new(),
        }
    }

    /// Take ownership of a new state; the returned handle is the importer's `fmi2FMUstate`.
    pub fn hand_out(&mut self, snapshot: Snapshot<M>) -> FmuStatePtr {
        let p = NonNull::from(Box::leak(Box::new(snapshot)));
        self.live.insert(p);
        p.as_ptr().cast()
    }

    fn find(&self, handle: FmuStatePtr) -> Option<NonNull<Snapshot<M>>> {
        let p = NonNull::new(handle.cast::<Snapshot<M>>())?;
        self.live.contains(&p).then_some(p)
    }

    /// The state behind `handle`, if this instance handed it out and it is not yet freed.
    pub fn get(&self, handle: FmuStatePtr) -> Option<&Snapshot<M>> {
        // SAFETY: found in `live`: a Box we own, not freed; the borrow of `self` keeps it so.
        self.find(handle).map(|p| unsafe { p.as_ref() })
    }

    /// As [`OwnedStates::get`], for overwriting it.
    pub fn get_mut(&mut self, handle: FmuStatePtr) -> Option<&mut Snapshot<M>> {
        // SAFETY: as in `get`; `&mut self` makes the access exclusive.
        self.find(handle).map(|mut p| unsafe { p.as_mut() })
    }

    /// Free the state behind `handle`; false (and nothing freed) if it is not one of ours.
    pub fn free(&mut self, handle: FmuStatePtr) -> bool {
        let Some(p) = self.find(handle) else {
            return false;
        };
        self.live.remove(&p);
        // SAFETY: came from Box::leak in `hand_out` and has just left `live`: freed once.
        drop(unsafe { Box::from_raw(p.as_ptr()) });
        true
    }

    /// States handed out and not yet freed.
    pub fn len(&self) -> usize {
        self.live.len()
    }

    pub fn is_empty(&self) -> bool {
        self.live.is_empty()
    }
}

impl<M> Default for OwnedStates<M> {
    fn default() -> Self {
        Self::new()
    }
}

impl<M> Drop for OwnedStates<M> {
    fn drop(&mut self) {
        for p in self.live.drain() {
            // SAFETY: as in `free`: each pointer leaves `live` exactly once.
            drop(unsafe { Box::from_raw(p.as_ptr()) });
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fmu_state::LayerState;
    use std::rc::Rc;

    /// Counts its live copies through the Rc's strong count.
    fn snapshot(token: &Rc<()>) -> Snapshot<Rc<()>> {
        Snapshot {
            layer: LayerState::new(),
            model: Rc::clone(token),
        }
    }

    #[test]
    fn dropping_the_owner_frees_what_was_not_freed() {
        let token = Rc::new(());
        let mut owned = OwnedStates::new();
        let handles: Vec<_> = (0..5).map(|_| owned.hand_out(snapshot(&token))).collect();
        assert_eq!(Rc::strong_count(&token), 6);
        assert!(owned.free(handles[2]));
        assert!(
            !owned.free(handles[2]),
            "second free of the same handle is refused"
        );
        assert_eq!(Rc::strong_count(&token), 5);
        assert_eq!(owned.len(), 4);
        drop(owned);
        assert_eq!(Rc::strong_count(&token), 1);
    }

    #[test]
    fn only_own_live_handles_are_found() {
        let token = Rc::new(());
        let mut a = OwnedStates::new();
        let mut b = OwnedStates::new();
        let ha = a.hand_out(snapshot(&token));
        let hb = b.hand_out(snapshot(&token));
        assert!(a.get(ha).is_some());
        assert!(a.get(hb).is_none(), "another owner's handle");
        assert!(a.get(std::ptr::null_mut()).is_none());
        let mut junk = [0u64; 4];
        assert!(a.get_mut(junk.as_mut_ptr().cast()).is_none());
        assert!(a.free(ha));
        assert!(a.get(ha).is_none(), "a freed handle");
        assert!(a.is_empty());
    }
}
