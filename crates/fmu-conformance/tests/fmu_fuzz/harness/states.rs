//! FMU states: get, set, free, serialise, and buffers given back intact, corrupted or tampered.

use super::*;

impl Run<'_> {
    /// The k-th handle made, live if it or a live handle with the same address (memory reused)
    /// is live.
    pub(super) fn made(&self, k: u8) -> Option<(FmuStatePtr, bool)> {
        if self.handles.is_empty() {
            return None;
        }
        let p = self.handles[k as usize % self.handles.len()].ptr;
        Some((p, self.handles.iter().any(|h| h.ptr == p && h.live)))
    }

    pub(super) fn record(&mut self, ptr: FmuStatePtr, rec: StateRec) {
        for h in &mut self.handles {
            if h.ptr == ptr && h.live {
                h.rec = rec.clone();
            }
        }
    }

    pub(super) fn live_rec(&self, ptr: FmuStatePtr) -> StateRec {
        self.handles
            .iter()
            .rev()
            .find(|h| h.ptr == ptr && h.live)
            .unwrap()
            .rec
            .clone()
    }

    pub(super) fn get_state(&mut self, slot: Slot) -> Outcome {
        let legal = legal(Call::GetFmuState, self.known.phase);
        let (mut s, existing_live) = match slot {
            Slot::Existing(k) => match self.made(k) {
                Some((p, live)) => (p, Some(live)),
                None => (ptr::null_mut(), None),
            },
            Slot::New => (ptr::null_mut(), None),
            Slot::Foreign => (self.junk.ptr(), Some(false)),
        };
        let before = s;
        let expect = if legal && existing_live != Some(false) {
            Expect::Ok
        } else {
            Expect::Error
        };
        let (c, f) = (self.inst().c, self.api().get_fmu_state);
        let what = format!("fmi2GetFMUstate({slot:?})");
        // SAFETY: an out-pointer holding NULL, a state of this FMU, or one it must refuse.
        let st = self.call(&what, expect, || unsafe { f(c, &mut s) })?;
        if !succeeded(st) {
            return Ok(());
        }
        let rec = StateRec {
            known: self.known,
            values: Some(self.read()?),
        };
        if existing_live == Some(true) {
            if s != before {
                return Err(self.fail(&what, "an existing state was not updated in place"));
            }
            self.record(s, rec);
        } else {
            if s.is_null() {
                return Err(self.fail(&what, "fmi2OK but no state"));
            }
            self.handles.push(HandleRec {
                ptr: s,
                live: true,
                rec,
            });
        }
        Ok(())
    }

    pub(super) fn handle_ptr(&mut self, h: Handle) -> (FmuStatePtr, bool) {
        match h {
            Handle::Made(k) => self.made(k).unwrap_or((ptr::null_mut(), false)),
            Handle::Null => (ptr::null_mut(), false),
            Handle::Foreign => (self.junk.ptr(), false),
        }
    }

    pub(super) fn set_state(&mut self, h: Handle) -> Outcome {
        let (p, live) = self.handle_ptr(h);
        let (c, f) = (self.inst().c, self.api().set_fmu_state);
        let what = format!("fmi2SetFMUstate({h:?})");
        // SAFETY: a state of this FMU or one it must refuse.
        let st = self.call(
            &what,
            if live { Expect::Ok } else { Expect::Error },
            || unsafe { f(c, p) },
        )?;
        if !succeeded(st) {
            return Ok(());
        }
        let rec = self.live_rec(p);
        self.known = rec.known;
        if let Some(values) = rec.values {
            if self.read()? != values {
                return Err(self.fail(&what, "values differ from those when the state was taken"));
            }
        }
        Ok(())
    }

    pub(super) fn free_state(&mut self, h: Handle, null_pointer: bool) -> Outcome {
        let (mut p, live) = self.handle_ptr(h);
        let expect = if null_pointer || p.is_null() || live {
            Expect::Ok
        } else {
            Expect::Error
        };
        let (c, f) = (self.inst().c, self.api().free_fmu_state);
        let what = format!("fmi2FreeFMUstate({h:?}, NULL pointer {null_pointer})");
        let freed = p;
        // SAFETY: NULL, a pointer to NULL, to a state of this FMU, or to one it must refuse.
        let st = self.call(&what, expect, || unsafe {
            f(
                c,
                if null_pointer {
                    ptr::null_mut()
                } else {
                    &mut p
                },
            )
        })?;
        if succeeded(st) && !null_pointer && live {
            if !p.is_null() {
                return Err(self.fail(&what, "the state pointer was not set to NULL"));
            }
            for r in &mut self.handles {
                if r.ptr == freed {
                    r.live = false;
                }
            }
        }
        Ok(())
    }

    pub(super) fn serialize(&mut self, h: Handle, size: SizePick) -> Outcome {
        let (p, live) = self.handle_ptr(h);
        let (c, api) = (self.inst().c, self.api());
        let (fs, fser) = (api.serialized_fmu_state_size, api.serialize_fmu_state);
        let mut n = 0usize;
        let null_size = matches!(size, SizePick::NullSize);
        let what = format!("fmi2SerializedFMUstateSize({h:?}, NULL size {null_size})");
        // SAFETY: a state of this FMU or one it must refuse; a valid or NULL out-pointer.
        let st = self.call(
            &what,
            if live && !null_size {
                Expect::Ok
            } else {
                Expect::Error
            },
            || unsafe { fs(c, p, if null_size { ptr::null_mut() } else { &mut n }) },
        )?;
        if !succeeded(st) {
            return Ok(());
        }
        let (len, null_buffer) = match size {
            SizePick::Off(d) => {
                let off = n.saturating_add_signed(d as isize);
                (if off == n { n + 1 } else { off }, false)
            }
            SizePick::NullBuffer => (n, true),
            _ => (n, false),
        };
        let mut buf = vec![0u8; len.max(1)];
        let right = len == n && !null_buffer;
        let what =
            format!("fmi2SerializeFMUstate({h:?}, size {len} of {n}, NULL buffer {null_buffer})");
        // SAFETY: a buffer of at least `len` bytes, or NULL (refused).
        let st = self.call(
            &what,
            if right { Expect::Ok } else { Expect::Error },
            || unsafe {
                fser(
                    c,
                    p,
                    if null_buffer {
                        ptr::null_mut()
                    } else {
                        buf.as_mut_ptr().cast()
                    },
                    len,
                )
            },
        )?;
        if succeeded(st) {
            buf.truncate(n);
            let rec = self.live_rec(p);
            self.buffers.push(BufRec { bytes: buf, rec });
        }
        Ok(())
    }

    pub(super) fn deserialize(&mut self, k: u8, edit: Edit, slot: Slot) -> Outcome {
        if self.buffers.is_empty() && legal(Call::GetFmuState, self.known.phase) {
            // Something to tamper with: the current state, serialised (each call checked).
            self.get_state(Slot::New)?;
            let last = (self.handles.len() - 1) as u8;
            self.serialize(Handle::Made(last), SizePick::Right)?;
            self.free_state(Handle::Made(last), false)?;
        }
        let (good, rec, known_reals) =
            match self.buffers.get(k as usize % self.buffers.len().max(1)) {
                Some(b) => {
                    let reals: Vec<f64> = b
                        .rec
                        .values
                        .as_ref()
                        .map(|v| v.reals.iter().map(|r| f64::from_bits(*r)).collect())
                        .unwrap_or_default();
                    (b.bytes.clone(), Some(b.rec.clone()), reals)
                }
                None => (self.t.other_buffer.clone(), None, Vec::new()),
            };
        let edited = if rec.is_some() {
            buffers::apply(edit, &good, &known_reals, &self.t.other_buffer)
        } else {
            Edited::MustRefuse(good)
        };
        let (bytes, buffer_expect, new_rec) = match edited {
            Edited::MustRefuse(b) => (b, Expect::Error, None),
            Edited::Intact(b) => (b, Expect::Ok, rec),
            Edited::Tampered(b) => {
                let parsed =
                    buffers::layer_part(&b).and_then(|l| Some((l, Phase::from_index(l.phase)?)));
                match parsed {
                    Some((l, phase))
                        if l.start.is_finite()
                            && l.time.is_finite()
                            && l.stop.is_none_or(|s| s.is_finite() && s >= l.start) =>
                    {
                        let known = Known {
                            phase,
                            start: l.start,
                            stop: l.stop,
                            time: l.time,
                            ordinary: false,
                        };
                        (
                            b,
                            Expect::Either,
                            Some(StateRec {
                                known,
                                values: None,
                            }),
                        )
                    }
                    // An undecodable phase, Fatal, or a clock no call sequence can produce.
                    _ => (b, Expect::Error, None),
                }
            }
        };
        let (mut s, existing_live) = match slot {
            Slot::Existing(k) => match self.made(k) {
                Some((p, live)) => (p, Some(live)),
                None => (ptr::null_mut(), None),
            },
            Slot::New => (ptr::null_mut(), None),
            Slot::Foreign => (self.junk.ptr(), Some(false)),
        };
        let before = s;
        let expect = if existing_live == Some(false) {
            Expect::Error
        } else {
            buffer_expect
        };
        let (c, f) = (self.inst().c, self.api().deserialize_fmu_state);
        let what = format!(
            "fmi2DeSerializeFMUstate({edit:?} of buffer {k}, {} bytes, {slot:?})",
            bytes.len()
        );
        // SAFETY: a buffer of bytes.len() bytes; an out-pointer to NULL, to a state of this FMU,
        // or to one it must refuse.
        let st = self.call(&what, expect, || unsafe {
            f(c, bytes.as_ptr().cast(), bytes.len(), &mut s)
        })?;
        if !succeeded(st) {
            return Ok(());
        }
        let rec = new_rec.expect("success only where a record exists");
        if existing_live == Some(true) {
            if s != before {
                return Err(self.fail(&what, "an existing state was not updated in place"));
            }
            self.record(s, rec);
        } else {
            if s.is_null() {
                return Err(self.fail(&what, "fmi2OK but no state"));
            }
            self.handles.push(HandleRec {
                ptr: s,
                live: true,
                rec,
            });
        }
        Ok(())
    }
}
