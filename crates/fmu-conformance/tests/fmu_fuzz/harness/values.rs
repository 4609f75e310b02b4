//! fmi2Get*/fmi2Set*: the VR rules, NULL arrays, all-or-nothing, values read back.

use super::*;

/// FMI 2.0 2.2.7: which variables fmi2Set* may change in which state.
fn settable(v: &ScalarVariable, phase: Phase) -> bool {
    if v.variability == Variability::Constant {
        return false;
    }
    let exact_or_approx = match v.initial {
        Some(Initial::Exact | Initial::Approx) => true,
        Some(Initial::Calculated) => false,
        None => v.causality == Causality::Parameter,
    };
    match phase {
        Phase::Instantiated | Phase::InitializationMode => {
            exact_or_approx || v.causality == Causality::Input
        }
        Phase::StepComplete => {
            v.causality == Causality::Input
                || (v.causality == Causality::Parameter && v.variability == Variability::Tunable)
        }
        Phase::Terminated | Phase::Error => false,
    }
}

impl Run<'_> {
    pub(super) fn get(&mut self, ty: Ty, picks: &[VrPick], null_arrays: bool) -> Outcome {
        let picked: Vec<(u32, bool)> = picks
            .iter()
            .map(|p| {
                let (vr, var) = self.t.pick(ty, *p);
                (vr, var.is_some())
            })
            .collect();
        let vrs: Vec<u32> = picked.iter().map(|p| p.0).collect();
        let n = vrs.len();
        let null = null_arrays && n > 0;
        let expect = if null || picked.iter().any(|p| !p.1) {
            Expect::Error
        } else {
            Expect::Ok
        };
        let what = format!(
            "fmi2Get{ty:?}({vrs:?}{})",
            if null { ", NULL arrays" } else { "" }
        );
        let (c, api) = (self.inst().c, self.api());
        let vr_ptr = if null { ptr::null() } else { vrs.as_ptr() };
        let mut reals = vec![f64::NAN; n];
        let mut ints = vec![-7; n];
        let mut strs: Vec<FmiString> = vec![ptr::null(); n];
        let (gr, gi, gb, gs) = (
            api.get_real,
            api.get_integer,
            api.get_boolean,
            api.get_string,
        );
        // SAFETY: arrays of n elements (or NULL arrays, which must be refused).
        let st = self.call(&what, expect, || unsafe {
            match ty {
                Ty::Real => gr(
                    c,
                    vr_ptr,
                    n,
                    if null {
                        ptr::null_mut()
                    } else {
                        reals.as_mut_ptr()
                    },
                ),
                Ty::Integer => gi(
                    c,
                    vr_ptr,
                    n,
                    if null {
                        ptr::null_mut()
                    } else {
                        ints.as_mut_ptr()
                    },
                ),
                Ty::Boolean => gb(
                    c,
                    vr_ptr,
                    n,
                    if null {
                        ptr::null_mut()
                    } else {
                        ints.as_mut_ptr()
                    },
                ),
                Ty::String => gs(
                    c,
                    vr_ptr,
                    n,
                    if null {
                        ptr::null_mut()
                    } else {
                        strs.as_mut_ptr()
                    },
                ),
            }
        })?;
        if succeeded(st) && self.known.phase != Phase::Error {
            if ty == Ty::Real && reals.iter().any(|r| !r.is_finite()) {
                return Err(self.fail(&what, &format!("fmi2OK with non-finite values {reals:?}")));
            }
            if ty == Ty::Boolean && ints.iter().any(|b| *b != 0 && *b != 1) {
                return Err(self.fail(&what, &format!("fmi2OK with Booleans {ints:?}")));
            }
        }
        Ok(())
    }

    pub(super) fn set(&mut self, ty: Ty, values: &[(VrPick, Val)], null_arrays: bool) -> Outcome {
        struct One {
            vr: u32,
            known: bool,
            settable: bool,
            causality: Option<Causality>,
            real: f64,
            int: c_int,
            ordinary: bool,
        }
        let phase = self.known.phase;
        let ones: Vec<One> = values
            .iter()
            .map(|(p, v)| {
                let (vr, var) = self.t.pick(ty, *p);
                let start_real = var
                    .and_then(|v| v.real.as_ref())
                    .and_then(|r| r.start)
                    .unwrap_or(0.0);
                let start_int = var
                    .and_then(|v| v.integer.as_ref())
                    .and_then(|i| i.start)
                    .unwrap_or(0);
                let (real, int) = match *v {
                    Val::Near(w) => (
                        start_real + w * start_real.abs().max(0.1),
                        if ty == Ty::Boolean {
                            (w > 0.0) as c_int
                        } else {
                            start_int.saturating_add((w * 3.0).round() as i32)
                        },
                    ),
                    Val::Bits(x) => (
                        x,
                        if ty == Ty::Boolean {
                            (x.to_bits() % 3) as c_int
                        } else {
                            x as i32
                        },
                    ),
                    Val::Int(i) => (i as f64, i),
                };
                let input = var.is_some_and(|v| v.causality == Causality::Input);
                One {
                    vr,
                    known: var.is_some(),
                    settable: var.is_some_and(|v| settable(v, phase)),
                    causality: var.map(|v| v.causality),
                    real,
                    int,
                    ordinary: input && matches!(v, Val::Near(w) if w.abs() <= 0.5),
                }
            })
            .collect();
        let n = ones.len();
        let null = null_arrays && n > 0;
        let structural_error = !legal(Call::Set, phase)
            || null
            || ones
                .iter()
                .any(|o| !o.known || !o.settable || (ty == Ty::Real && !o.real.is_finite()));
        let all_ordinary = ones.iter().all(|o| o.ordinary);
        let expect = if structural_error {
            Expect::Error
        } else if self.known.ordinary && all_ordinary && ty == Ty::Real {
            Expect::Ok
        } else {
            Expect::Either
        };
        let before = self.read()?;
        let vrs: Vec<u32> = ones.iter().map(|o| o.vr).collect();
        let reals: Vec<f64> = ones.iter().map(|o| o.real).collect();
        let ints: Vec<c_int> = ones.iter().map(|o| o.int).collect();
        let strs: Vec<FmiString> = ones.iter().map(|_| c"text".as_ptr()).collect();
        let what = format!(
            "fmi2Set{ty:?}({vrs:?}, {}{})",
            if ty == Ty::Real {
                format!("{reals:?}")
            } else {
                format!("{ints:?}")
            },
            if null { ", NULL arrays" } else { "" }
        );
        let (c, api) = (self.inst().c, self.api());
        let (sr, si, sb, ss) = (
            api.set_real,
            api.set_integer,
            api.set_boolean,
            api.set_string,
        );
        let vp = if null { ptr::null() } else { vrs.as_ptr() };
        // SAFETY: arrays of n elements (or NULL arrays, which must be refused).
        let st = self.call(&what, expect, || unsafe {
            match ty {
                Ty::Real => sr(c, vp, n, if null { ptr::null() } else { reals.as_ptr() }),
                Ty::Integer => si(c, vp, n, if null { ptr::null() } else { ints.as_ptr() }),
                Ty::Boolean => sb(c, vp, n, if null { ptr::null() } else { ints.as_ptr() }),
                Ty::String => ss(c, vp, n, if null { ptr::null() } else { strs.as_ptr() }),
            }
        })?;
        let after = self.read()?;
        if !succeeded(st) {
            // All or nothing: a refused call changes no value.
            if after != before {
                return Err(self.fail(&what, "refused, yet values changed (not all-or-nothing)"));
            }
            return Ok(());
        }
        // What was set reads back (the last value of a VR named twice).
        let index = |vrs: &[u32], vr: u32| vrs.iter().position(|&x| x == vr).unwrap();
        for (k, o) in ones.iter().enumerate() {
            if ones[k + 1..].iter().any(|later| later.vr == o.vr) {
                continue;
            }
            let ok = match ty {
                Ty::Real => f64::from_bits(after.reals[index(&self.t.real_vrs, o.vr)]) == o.real,
                Ty::Integer => after.integers[index(&self.t.integer_vrs, o.vr)] == o.int,
                Ty::Boolean => {
                    after.booleans[index(&self.t.boolean_vrs, o.vr)] == (o.int != 0) as c_int
                }
                Ty::String => true,
            };
            if !ok {
                return Err(self.fail(
                    &what,
                    &format!("value reference {} does not read back what was set", o.vr),
                ));
            }
        }
        let parameter = ones
            .iter()
            .any(|o| o.causality == Some(Causality::Parameter));
        if n > 0 && (!all_ordinary || parameter || ty != Ty::Real) {
            self.known.ordinary = false;
        }
        Ok(())
    }
}
