//! The adapter's side of an isolated FMU: a [`FlightController`] that hands each period's
//! inputs to the host process and waits for its outputs until the step's [`Deadline`]. A late,
//! missing or malformed reply, or the host's end, is the controller failing (the tick's
//! failsafe and open-loop descent): the host is killed at once and never asked again.

use super::channel::Readiness;
use super::process::HostProcess;
use super::setup::HostSetup;
use super::wire::{self, Reply, Request, REPLY_BYTES, REQUEST_BYTES};
use crate::fmu_controller::TIMING_STEPS;
use mac_adapter_core::config::{AdapterConfig, Clocking, FieldError};
use mac_adapter_core::controller::FlightController;
use mixing_adaptive::{ControllerOutput, Measurements, References};
use std::cell::{Cell, RefCell};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::{Duration, Instant};

/// Wall time allowed for extracting, instantiating and initialising the FMU (and for a
/// redesign or a margin query), besides the timed steps.
pub const LOAD_ALLOWANCE: Duration = Duration::from_secs(10);

/// The longest a wait sleeps before it looks at the shutdown flag and the host's CPU time.
const SLICE: Duration = Duration::from_millis(5);

/// When a period's reply is late.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Deadline {
    /// A wall-clock limit alone (loading, a redesign, a margin query).
    Wall(Duration),
    /// A step in flight. The host's CPU time over the step budget is a step that computes or
    /// spins: the FMU's own work, which a scheduler's preemption of a shared machine does not
    /// add to. No reply within `hang_after` on the wall is a step that blocks or hangs: in real
    /// time that is the safety's staleness limit (`safety.stale_after_periods` periods, the
    /// silence the adapter stands from the vehicle too), so a loop that the machine holds up
    /// fares as the linked core's does; in lockstep it is `loop.lockstep_timeout_s`.
    Cpu {
        budget_ns: u128,
        hang_after: Duration,
        hang_limit: &'static str,
    },
}

impl Deadline {
    fn for_loop(cfg: &AdapterConfig, step_budget: f64) -> Self {
        let budget = Duration::from_secs_f64(step_budget * cfg.sample_period());
        let (hang_after, hang_limit) = match cfg.loop_timing.mode {
            Clocking::Realtime => (
                Duration::from_secs_f64(
                    f64::from(cfg.safety.stale_after_periods) * cfg.sample_period(),
                ),
                "safety.stale_after_periods",
            ),
            Clocking::Lockstep => (
                Duration::from_secs_f64(cfg.loop_timing.lockstep_timeout_s),
                "loop.lockstep_timeout_s",
            ),
        };
        Deadline::Cpu {
            budget_ns: budget.as_nanos(),
            hang_after: hang_after.max(budget),
            hang_limit,
        }
    }
}

/// How the proxy is started.
#[derive(Debug, Clone, Default)]
pub struct HostOptions {
    /// The executable that serves as the host (`mac-adapter-fmu` itself).
    pub exe: PathBuf,
    /// Set by the shutdown signals: a wait for the host ends at once when it is set.
    pub abandon: Option<Arc<AtomicBool>>,
}

/// A controller FMU flown in a host process the adapter supervises.
pub struct IsolatedFmu {
    host: HostProcess,
    deadline: Deadline,
    abandon: Option<Arc<AtomicBool>>,
    /// The request sequence: a reply must carry the one sent.
    seq: Cell<u64>,
    request: [u8; REQUEST_BYTES],
    reply: Box<[u8; REPLY_BYTES]>,
    output: ControllerOutput,
    /// A reply's output before it is checked.
    incoming: ControllerOutput,
    time: f64,
    delay_samples: usize,
    candidates: usize,
    /// The step times the host measured before arming: p99, s.
    pub step_p99_s: f64,
    path: PathBuf,
    fault: String,
    /// A failure outside a step (a margin query), for the next step to report.
    pending: RefCell<Option<String>>,
}

/// Why a wait for a reply ended without one.
enum NoReply {
    Late(String),
    Ended(String),
    Abandoned,
    Channel(std::io::Error),
}

impl IsolatedFmu {
    /// Starts the host, which loads, checks, times and initialises the FMU of `cfg.fmu` for
    /// `delay_samples` of design delay; waits for it on the wall for [`LOAD_ALLOWANCE`] plus
    /// the timed steps' budget. `Err`: the host's refusal, or its failure, naming the field.
    pub fn load(
        cfg: &AdapterConfig,
        delay_samples: usize,
        opts: &HostOptions,
    ) -> Result<Self, FieldError> {
        let refuse = |m: String| FieldError::new("controller.fmu", m);
        let Some(section) = cfg.fmu.as_ref() else {
            return Err(refuse("is required by this runner".into()));
        };
        let setup = HostSetup::new(cfg, delay_samples)
            .to_json()
            .map_err(refuse)?;
        let host = HostProcess::spawn(&opts.exe, &setup).map_err(|e| {
            refuse(format!(
                "cannot start the FMU host {}: {e}",
                opts.exe.display()
            ))
        })?;
        let mut p = IsolatedFmu {
            host,
            deadline: Deadline::for_loop(cfg, section.step_budget),
            abandon: opts.abandon.clone(),
            seq: Cell::new(0),
            request: [0; REQUEST_BYTES],
            reply: Box::new([0; REPLY_BYTES]),
            output: ControllerOutput::default(),
            incoming: ControllerOutput::default(),
            time: 0.0,
            delay_samples,
            candidates: 0,
            step_p99_s: 0.0,
            path: section.path.clone(),
            fault: String::new(),
            pending: RefCell::new(None),
        };
        let timed = Duration::from_secs_f64(
            TIMING_STEPS as f64 * section.step_budget * cfg.sample_period(),
        );
        p.await_loaded(0, LOAD_ALLOWANCE + timed, "before arming")
            .map_err(|(field, m)| FieldError::new(&field, m))?;
        Ok(p)
    }

    /// The FMU's file.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// The host's process id.
    pub fn host_id(&self) -> u32 {
        self.host.id()
    }

    /// Waits on the wall for the `Loaded` answer to request `seq`. `Err`: (field, message).
    fn await_loaded(
        &mut self,
        seq: u64,
        limit: Duration,
        when: &str,
    ) -> Result<(), (String, String)> {
        let refused = |m: String| ("controller.fmu".to_string(), m);
        let n = match self.await_datagram(Deadline::Wall(limit)) {
            Ok(n) => n,
            Err(why) => {
                self.host.kill();
                return Err(refused(self.no_reply_text(why, when)));
            }
        };
        let mut out = ControllerOutput::default();
        match wire::decode_reply(&self.reply[..n.min(REPLY_BYTES)], seq, &mut out) {
            Ok(Reply::Loaded {
                step_p99_s,
                candidates,
                delay_samples,
                time,
                ..
            }) if n == REPLY_BYTES => {
                self.output = out;
                self.step_p99_s = step_p99_s;
                self.candidates = candidates;
                self.delay_samples = delay_samples;
                self.time = time;
                Ok(())
            }
            Ok(Reply::Refused { field, message }) => {
                let e = (field.to_string(), message.to_string());
                self.host.kill();
                Err(e)
            }
            Ok(r) => {
                self.host.kill();
                Err(refused(format!(
                    "the FMU host answered {r:?} {when}, not the loaded FMU"
                )))
            }
            Err(bad) => {
                self.host.kill();
                Err(refused(format!("the FMU host answered {bad} {when}")))
            }
        }
    }

    fn no_reply_text(&mut self, why: NoReply, when: &str) -> String {
        match why {
            NoReply::Late(what) => format!("the FMU host did not answer {when}: {what}"),
            NoReply::Ended(status) => {
                format!("the FMU host process ended {when} ({status}): the FMU crashed or exited")
            }
            NoReply::Abandoned => format!(
                "the wait for the FMU host {when} was abandoned for the shutdown (SIGTERM or \
                 SIGINT)"
            ),
            NoReply::Channel(e) => format!("the FMU host's channel failed {when}: {e}"),
        }
    }

    /// Sends the encoded request (already in `self.request`).
    fn send(&self) -> Result<(), NoReply> {
        self.host
            .channel
            .send(&self.request)
            .map_err(|e| match e.raw_os_error() {
                Some(libc::EPIPE) | Some(libc::ECONNRESET) => {
                    NoReply::Ended("it was gone before the request".into())
                }
                _ => NoReply::Channel(e),
            })
    }

    /// Waits for one datagram under `deadline`, into `self.reply`: its length.
    fn await_datagram(&mut self, deadline: Deadline) -> Result<usize, NoReply> {
        let start = Instant::now();
        let (limit, cpu) = match deadline {
            Deadline::Wall(d) => (d, None),
            Deadline::Cpu {
                budget_ns,
                hang_after,
                hang_limit,
            } => (
                hang_after,
                Some((budget_ns, hang_limit, self.host.cpu_time_ns())),
            ),
        };
        loop {
            let elapsed = start.elapsed();
            if elapsed >= limit {
                return Err(NoReply::Late(match cpu {
                    None => format!("no reply within {:.3} s (wall time)", limit.as_secs_f64()),
                    Some((_, hang_limit, cpu0)) => format!(
                        "no reply within {:.3} s ({hang_limit}, wall time) after {:.1} ms of \
                         the host's CPU time: the step blocks or hangs",
                        limit.as_secs_f64(),
                        (self.host.cpu_time_ns() - cpu0) as f64 * 1e-6
                    ),
                }));
            }
            match self.host.channel.wait((limit - elapsed).min(SLICE)) {
                Ok(Readiness::Ready) => {
                    return match self.host.channel.recv(&mut self.reply[..]) {
                        // The end of a SOCK_SEQPACKET stream: the host's end is closed.
                        Ok(0) => Err(NoReply::Ended(self.host.ending())),
                        Ok(n) => Ok(n),
                        Err(e) => Err(NoReply::Channel(e)),
                    };
                }
                Ok(Readiness::HungUp) => return Err(NoReply::Ended(self.host.ending())),
                Ok(Readiness::Quiet) => {}
                Err(e) => return Err(NoReply::Channel(e)),
            }
            if self
                .abandon
                .as_ref()
                .is_some_and(|a| a.load(Ordering::Relaxed))
            {
                return Err(NoReply::Abandoned);
            }
            if let Some((budget_ns, _, cpu0)) = cpu {
                let used = self.host.cpu_time_ns().saturating_sub(cpu0);
                if used > budget_ns {
                    return Err(NoReply::Late(format!(
                        "it computed for {:.1} ms of the host's CPU time without answering, \
                         over the budget of {:.3} ms: the step spins",
                        used as f64 * 1e-6,
                        budget_ns as f64 * 1e-6
                    )));
                }
            }
        }
    }

    /// Records the failure, kills the host: it is never asked again.
    fn fail(&mut self, message: String) {
        self.host.kill();
        self.fault = message;
    }

    fn next_seq(&self) -> u64 {
        let s = self.seq.get() + 1;
        self.seq.set(s);
        s
    }

    /// One period through the host (no allocation unless it fails).
    fn exchange(
        &mut self,
        measured: &Measurements,
        given: &References,
        collective: Option<f64>,
    ) -> Result<(), String> {
        let seq = self.next_seq();
        let r = Request::Step {
            measured: *measured,
            given: *given,
            collective,
        };
        wire::encode_request(&r, seq, &mut self.request);
        let got = self
            .send()
            .and_then(|()| self.await_datagram(self.deadline));
        let n = got.map_err(|why| self.no_reply_text(why, "in flight"))?;
        let reply = wire::decode_reply(&self.reply[..n.min(REPLY_BYTES)], seq, &mut self.incoming);
        match reply {
            Ok(Reply::Stepped { time, output }) if n == REPLY_BYTES => {
                if let Some(p) = output.pwm.iter().find(|p| !p.is_finite()) {
                    return Err(format!("the FMU host answered a PWM of {p}"));
                }
                self.time = time;
                self.output = self.incoming;
                Ok(())
            }
            Ok(Reply::Failed { message }) => Err(message.to_string()),
            Ok(r) => Err(format!("the FMU host answered {r:?} to a step")),
            Err(bad) => Err(format!("the FMU host answered {bad} to a step")),
        }
    }

    /// A request outside a period (a margin query): waits on the wall for
    /// [`LOAD_ALLOWANCE`], on its own buffers (the query has `&self`).
    fn margin(&self, scan: usize) -> Result<usize, String> {
        if !self.fault.is_empty() {
            return Err(self.fault.clone());
        }
        let seq = self.next_seq();
        let mut request = [0u8; REQUEST_BYTES];
        wire::encode_request(&Request::Margin { scan }, seq, &mut request);
        self.host
            .channel
            .send(&request)
            .map_err(|e| format!("the FMU host's channel failed asking for the margin: {e}"))?;
        let start = Instant::now();
        loop {
            let left = LOAD_ALLOWANCE.saturating_sub(start.elapsed());
            if left.is_zero() {
                return Err("the FMU host did not answer the margin query".into());
            }
            match self.host.channel.wait(left.min(SLICE)) {
                Ok(Readiness::Ready) => break,
                Ok(Readiness::Quiet) => {}
                Ok(Readiness::HungUp) => {
                    return Err("the FMU host process ended asked for the margin".into())
                }
                Err(e) => return Err(format!("the FMU host's channel failed: {e}")),
            }
        }
        let mut buf = vec![0u8; REPLY_BYTES];
        let n = self
            .host
            .channel
            .recv(&mut buf)
            .map_err(|e| e.to_string())?;
        if n == 0 {
            return Err("the FMU host process ended asked for the margin".into());
        }
        let mut out = ControllerOutput::default();
        match wire::decode_reply(&buf[..n.min(REPLY_BYTES)], seq, &mut out) {
            Ok(Reply::Margin { samples }) if n == REPLY_BYTES => Ok(samples),
            Ok(r) => Err(format!("the FMU host answered {r:?} to the margin query")),
            Err(bad) => Err(format!("the FMU host answered {bad} to the margin query")),
        }
    }
}

impl FlightController for IsolatedFmu {
    fn step(
        &mut self,
        measured: &Measurements,
        given: &References,
        collective: Option<f64>,
    ) -> Result<&ControllerOutput, &str> {
        if let Some(e) = self.pending.get_mut().take() {
            self.fail(e);
        }
        if !self.fault.is_empty() {
            return Err(&self.fault);
        }
        if let Err(e) = self.exchange(measured, given, collective) {
            self.fail(e);
            return Err(&self.fault);
        }
        Ok(&self.output)
    }

    fn output(&self) -> &ControllerOutput {
        &self.output
    }

    fn time(&self) -> f64 {
        self.time
    }

    fn delay_samples(&self) -> usize {
        self.delay_samples
    }

    /// The host's answer; a host that cannot answer stands no delay (the next step fails).
    fn delay_margin_samples(&self, scan: usize) -> usize {
        match self.margin(scan) {
            Ok(m) => m,
            Err(e) => {
                if self.fault.is_empty() {
                    // SAFETY: kill(2) on the host's pid: with no fault recorded the proxy has
                    // not reaped it, so the pid is still the host's (alive or a zombie).
                    unsafe { libc::kill(self.host.id() as libc::pid_t, libc::SIGKILL) };
                }
                self.pending.borrow_mut().get_or_insert(e);
                0
            }
        }
    }

    fn candidates(&self) -> usize {
        self.candidates
    }

    fn redesign(&mut self, _cfg: &AdapterConfig, delay_samples: usize) -> Result<(), String> {
        if !self.fault.is_empty() {
            return Err(self.fault.clone());
        }
        let seq = self.next_seq();
        wire::encode_request(&Request::Redesign { delay_samples }, seq, &mut self.request);
        if let Err(why) = self.send() {
            let m = self.no_reply_text(why, "asked to redesign");
            self.fail(m.clone());
            return Err(m);
        }
        self.await_loaded(seq, LOAD_ALLOWANCE, "asked to redesign")
            .map_err(|(field, m)| {
                let m = format!("{field}: {m}");
                self.fault = m.clone();
                m
            })
    }
}
