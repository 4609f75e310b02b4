//! The other calls: instantiation refusals, logging, the life cycle (setup, enter, exit, terminate,
//! reset), doStep, and the calls that must refuse (NULL component, unsupported, status queries).

use super::*;

impl Run<'_> {
    pub(super) fn refused_instantiation(&mut self, how: Instantiation) -> Outcome {
        let fmu = self.t.fmu;
        let sink = Sink::new();
        let guid = CString::new(fmu.guid()).unwrap();
        let wrong = CString::new("{00000000-0000-0000-0000-000000000000}").unwrap();
        let (name, ty, g) = match how {
            Instantiation::WrongGuid => (Some(c"fuzz"), CS, Some(wrong.as_c_str())),
            Instantiation::ModelExchange => (Some(c"fuzz"), ME, Some(guid.as_c_str())),
            Instantiation::BadType(t) => {
                let t = if t == ME || t == CS { 7 } else { t };
                (Some(c"fuzz"), t, Some(guid.as_c_str()))
            }
            Instantiation::NullName => (None, CS, Some(guid.as_c_str())),
            Instantiation::EmptyName => (Some(c""), CS, Some(guid.as_c_str())),
            Instantiation::NullGuid => (Some(c"fuzz"), CS, None),
            Instantiation::NullCallbacks | Instantiation::Valid { .. } => {
                (Some(c"fuzz"), CS, Some(guid.as_c_str()))
            }
        };
        let what = format!("fmi2Instantiate({how:?})");
        self.trace.push(what.clone());
        let (c, _) = watchdog::timed(&what, || match how {
            // SAFETY: valid strings; NULL callbacks, which the FMU must refuse.
            Instantiation::NullCallbacks => unsafe {
                (fmu.api.instantiate)(
                    c"fuzz".as_ptr(),
                    CS,
                    guid.as_ptr(),
                    ptr::null(),
                    ptr::null(),
                    0,
                    0,
                )
            },
            _ => fmu.instantiate_raw(name, ty, g, None, &sink, false),
        });
        if !c.is_null() {
            // SAFETY: what the FMU just returned.
            unsafe { (fmu.api.free_instance)(c) };
            return Err(self.fail(&what, "returned an instance"));
        }
        let explained = sink.entries().iter().any(|e| e.status == ERROR);
        if !matches!(how, Instantiation::NullCallbacks) && !explained {
            return Err(self.fail(&what, "returned NULL without logging why"));
        }
        Ok(())
    }

    pub(super) fn null_component(&mut self, which: u8) -> Outcome {
        let api = &self.t.fmu.api;
        let n = ptr::null_mut();
        let vr = 1u32;
        let mut x = 0.0;
        let mut s: FmuStatePtr = ptr::null_mut();
        let what = format!("call #{} with a NULL component", which % 8);
        // SAFETY: a NULL component, which every call must refuse without touching anything.
        let st = self.call_logged(&what, Expect::Error, false, || unsafe {
            match which % 8 {
                0 => (api.do_step)(n, 0.0, 1e-3, 1),
                1 => (api.get_real)(n, &vr, 1, &mut x),
                2 => (api.set_real)(n, &vr, 1, &x),
                3 => (api.enter_initialization_mode)(n),
                4 => (api.terminate)(n),
                5 => (api.reset)(n),
                6 => (api.get_fmu_state)(n, &mut s),
                _ => {
                    (api.free_instance)(n);
                    ERROR
                }
            }
        });
        st.map(drop)
    }

    pub(super) fn set_debug_logging(
        &mut self,
        on: bool,
        categories: &[Category],
        null_array: bool,
    ) -> Outcome {
        let cats = &self.t.categories;
        let unknown = c"logNothingLikeThis";
        let ptrs: Vec<FmiString> = categories
            .iter()
            .map(|c| match c {
                Category::Declared(k) if !cats.is_empty() => {
                    cats[*k as usize % cats.len()].as_ptr()
                }
                Category::Declared(_) | Category::Unknown => unknown.as_ptr(),
                Category::Null => ptr::null(),
            })
            .collect();
        let bad = ptrs.iter().any(|p| p.is_null() || *p == unknown.as_ptr());
        let null_array = null_array && !ptrs.is_empty();
        let expect = if bad || null_array {
            Expect::Error
        } else {
            Expect::Ok
        };
        let (c, f) = (self.inst().c, self.api().set_debug_logging);
        let arr = if null_array {
            ptr::null()
        } else {
            ptrs.as_ptr()
        };
        let what = format!("fmi2SetDebugLogging({on}, {categories:?}, null array {null_array})");
        // SAFETY: an array of ptrs.len() C strings or NULLs (or a NULL array, refused).
        self.call(&what, expect, || unsafe {
            f(c, on as c_int, ptrs.len(), arr)
        })
        .map(drop)
    }

    pub(super) fn setup(
        &mut self,
        tolerance: Option<f64>,
        start: f64,
        stop: Option<f64>,
    ) -> Outcome {
        let good = start.is_finite() && stop.is_none_or(|s| s.is_finite() && s >= start);
        let expect = match (legal(Call::Setup, self.known.phase), good) {
            (true, true) => Expect::Ok,
            _ => Expect::Error,
        };
        let (c, f) = (self.inst().c, self.api().setup_experiment);
        let what =
            format!("fmi2SetupExperiment(tol {tolerance:?}, start {start:e}, stop {stop:?})");
        // SAFETY: live component.
        let st = self.call(&what, expect, || unsafe {
            f(
                c,
                tolerance.is_some() as c_int,
                tolerance.unwrap_or(0.0),
                start,
                stop.is_some() as c_int,
                stop.unwrap_or(0.0),
            )
        })?;
        if succeeded(st) {
            self.known.start = start;
            self.known.stop = stop;
            self.known.time = start;
            self.known.ordinary &= start.abs() < 1e6 && stop.is_none();
        }
        Ok(())
    }

    /// Enter or Exit: fmi2OK when everything so far was ordinary; a refusal may leave Error.
    pub(super) fn transition(&mut self, call: Call, what: &str, to: Phase) -> Outcome {
        let legal = legal(call, self.known.phase);
        let expect = match (legal, self.known.ordinary) {
            (false, _) => Expect::Error,
            (true, true) => Expect::Ok,
            (true, false) => Expect::Either,
        };
        let c = self.inst().c;
        let api = self.api();
        let f = if call == Call::Enter {
            api.enter_initialization_mode
        } else {
            api.exit_initialization_mode
        };
        // SAFETY: live component.
        let st = self.call(what, expect, || unsafe { f(c) })?;
        if !legal {
            return Ok(());
        }
        if succeeded(st) {
            self.known.phase = to;
            self.known.time = self.known.start;
            Ok(())
        } else {
            self.probe_phase()
        }
    }

    pub(super) fn enter(&mut self) -> Outcome {
        self.transition(
            Call::Enter,
            "fmi2EnterInitializationMode",
            Phase::InitializationMode,
        )
    }

    pub(super) fn exit(&mut self) -> Outcome {
        self.transition(
            Call::Exit,
            "fmi2ExitInitializationMode",
            Phase::StepComplete,
        )
    }

    pub(super) fn terminate(&mut self) -> Outcome {
        let legal = legal(Call::Terminate, self.known.phase);
        let (c, f) = (self.inst().c, self.api().terminate);
        // SAFETY: live component.
        let st = self.call(
            "fmi2Terminate",
            if legal { Expect::Ok } else { Expect::Error },
            || unsafe { f(c) },
        )?;
        if legal && succeeded(st) {
            self.known.phase = Phase::Terminated;
        }
        Ok(())
    }

    pub(super) fn reset(&mut self) -> Outcome {
        let (c, f) = (self.inst().c, self.api().reset);
        // SAFETY: live component.
        self.call("fmi2Reset", Expect::Ok, || unsafe { f(c) })?;
        self.known = Known::fresh();
        let now = self.read()?;
        if Some(&now) != self.fresh.as_ref() {
            return Err(self.fail(
                "fmi2Reset",
                "values differ from those right after instantiation",
            ));
        }
        Ok(())
    }

    pub(super) fn do_step(&mut self, t: TimePick, h: f64, no_set_prior: bool) -> Outcome {
        let k = self.known;
        let t = match t {
            TimePick::Expected => k.time,
            TimePick::Nudged(x) => {
                if k.time == 0.0 {
                    x
                } else {
                    k.time * (1.0 + x)
                }
            }
            TimePick::Offset(x) => k.time + x,
            TimePick::Raw(x) => x,
        };
        let scale = k.time.abs().max(1.0);
        let d = (t - k.time).abs();
        let exact = t == k.time;
        let near = d <= 2e-9 * scale + 2e-12; // the layer allows 1e-9·scale + 1e-12
        let legal = legal(Call::DoStep, k.phase);
        // Legal, a positive finite h, t continuing the last step, and time that moves.
        let takes = legal && h.is_finite() && h > 0.0 && near && t + h > t;
        let refused = !takes;
        let past_stop = k
            .stop
            .map(|s| (t + h > s + 2e-9 * s.abs().max(1.0), t + h > s));
        let expect = if refused || past_stop.is_some_and(|p| p.0) {
            Expect::Error
        } else if k.ordinary
            && exact
            && (1e-4..=0.1).contains(&h)
            && t.abs() < 1e6
            && past_stop.is_none_or(|p| !p.1)
        {
            Expect::Ok
        } else {
            Expect::Either
        };
        let (c, f) = (self.inst().c, self.api().do_step);
        let what = format!("fmi2DoStep(t {t:e}, h {h:e})");
        // SAFETY: live component.
        let st = self.call(&what, expect, || unsafe {
            f(c, t, h, no_set_prior as c_int)
        })?;
        if !legal {
            return Ok(());
        }
        if succeeded(st) {
            self.known.time = t + h;
            Ok(())
        } else if expect == Expect::Either {
            self.probe_phase()
        } else {
            Ok(()) // a refusal of the arguments: nothing changed
        }
    }

    pub(super) fn status_query(&mut self, which: u8, kind: c_int, null_value: bool) -> Outcome {
        let (c, api) = (self.inst().c, self.api());
        let (a, b, d, e, g) = (
            api.get_status,
            api.get_real_status,
            api.get_integer_status,
            api.get_boolean_status,
            api.get_string_status,
        );
        let mut st_out = -1;
        let mut r = 0.0;
        let mut i = 0;
        let mut s: FmiString = ptr::null();
        let what = format!(
            "status query #{} (kind {kind}, NULL value {null_value})",
            which % 5
        );
        // SAFETY: valid out-pointers (or NULL: a synchronous FMU has nothing to write).
        let status = self.call(&what, Expect::DiscardOrError, || unsafe {
            match which % 5 {
                0 => a(
                    c,
                    kind,
                    if null_value {
                        ptr::null_mut()
                    } else {
                        &mut st_out
                    },
                ),
                1 => b(c, kind, if null_value { ptr::null_mut() } else { &mut r }),
                2 => d(c, kind, if null_value { ptr::null_mut() } else { &mut i }),
                3 => e(c, kind, if null_value { ptr::null_mut() } else { &mut i }),
                _ => g(c, kind, if null_value { ptr::null_mut() } else { &mut s }),
            }
        });
        status.map(drop)
    }

    pub(super) fn unsupported(&mut self, which: u8) -> Outcome {
        let (c, api) = (self.inst().c, self.api());
        let (dd, sid, god) = (
            api.get_directional_derivative,
            api.set_real_input_derivatives,
            api.get_real_output_derivatives,
        );
        let vr = self.t.real_vrs[0];
        let order: c_int = 1;
        let mut x = 0.0;
        let one = 1.0;
        let what = format!("unsupported call #{}", which % 3);
        // SAFETY: valid one-element arrays.
        let status = self.call(&what, Expect::Error, || unsafe {
            match which % 3 {
                0 => dd(c, &vr, 1, &vr, 1, &one, &mut x),
                1 => sid(c, &vr, 1, &order, &one),
                _ => god(c, &vr, 1, &order, &mut x),
            }
        });
        status.map(drop)
    }
}
