//! The wall-clock loop itself, on whatever machine runs the tests: a small smoke suite whose
//! assertions hold on a loaded 2-core VM. A flight either happens, and then is checked by what
//! the loop guarantees whatever its lateness (every period logged or counted as dropped, a
//! failsafe only after the stream really went stale), or the adapter refuses it on its own
//! measurement, and then the refusal is the documented one. No rate or lateness is asserted.
//!
//! The real-time requests at their defaults (`fifo_priority = 80`, `lock_memory = true`) are
//! checked against the kernel's view of the running binary (`/proc/<pid>`): granted to a
//! process allowed them, refused with the fallback to SCHED_OTHER to one that is not (a child
//! with RLIMIT_RTPRIO and RLIMIT_MEMLOCK at 0, and as root dropped to `nobody`).

use mac_adapter::flight_loop::StopReason;
use mac_adapter_core::config::Clocking;
use mac_test_support::adapter::*;
use mixing_adaptive::config::{GainDesign, ReferenceSource};
use std::io::Read;
use std::os::unix::process::CommandExt;
use std::path::Path;
use std::process::{Command, Stdio};
use std::sync::atomic::AtomicBool;
use std::time::{Duration, Instant};
use vehicle_mavlink::protocol::mavlink_vehicle::MavlinkVehicle;

/// What the kernel says about a running process: the highest SCHED_FIFO priority of any of its
/// threads (None: all SCHED_OTHER), and its locked memory in kB.
#[derive(Debug, Default, Clone, Copy, PartialEq)]
struct KernelView {
    fifo: Option<u32>,
    locked_kb: u64,
}

fn kernel_view(pid: u32) -> Option<KernelView> {
    let status = std::fs::read_to_string(format!("/proc/{pid}/status")).ok()?;
    let locked_kb = status
        .lines()
        .find_map(|l| l.strip_prefix("VmLck:"))
        .and_then(|v| v.split_whitespace().next()?.parse().ok())?;
    let mut fifo = None;
    for task in std::fs::read_dir(format!("/proc/{pid}/task")).ok()? {
        let Ok(stat) = std::fs::read_to_string(task.ok()?.path().join("stat")) else {
            continue;
        };
        // Fields after the command name (which may hold spaces): state is field 3, rt_priority
        // field 40 and policy field 41.
        let rest: Vec<&str> = stat[stat.rfind(')')? + 1..].split_whitespace().collect();
        let (prio, policy): (u32, u32) = (rest.get(37)?.parse().ok()?, rest.get(38)?.parse().ok()?);
        if policy == libc::SCHED_FIFO as u32 {
            fifo = fifo.max(Some(prio));
        }
    }
    Some(KernelView { fifo, locked_kb })
}

/// Whether a thread of this process may take SCHED_FIFO at `priority` (tried on a thread of its
/// own, which exits at once): what the kernel will answer the adapter started from here.
fn fifo_allowed(priority: i32) -> bool {
    std::thread::spawn(move || {
        let param = libc::sched_param {
            sched_priority: priority,
        };
        // SAFETY: pid 0 = this short-lived thread; `param` is valid.
        unsafe { libc::sched_setscheduler(0, libc::SCHED_FIFO, &param) == 0 }
    })
    .join()
    .unwrap()
}

/// capabilities(7): the bit of CAP_IPC_LOCK in the capability sets.
const CAP_IPC_LOCK: u32 = 14;

/// Whether this process holds CAP_IPC_LOCK (mlockall then ignores RLIMIT_MEMLOCK).
fn can_lock_memory() -> bool {
    let status = std::fs::read_to_string("/proc/self/status").unwrap();
    let eff = status
        .lines()
        .find_map(|l| l.strip_prefix("CapEff:"))
        .and_then(|v| u64::from_str_radix(v.trim(), 16).ok())
        .unwrap_or(0);
    eff & (1 << CAP_IPC_LOCK) != 0
}

/// The adapter's file for a 250 Hz real-time hover with the default real-time requests (no
/// `[realtime]` table) and the default staleness limit.
fn default_realtime_file(dir: &Path, vehicle: std::net::SocketAddr) -> std::path::PathBuf {
    let config = dir.join("adapter.toml");
    std::fs::write(
        &config,
        format!(
            "[controller]\nreference = \"inputs\"\nsample_period = 0.004\ndesign = \"discrete\"\n\
             [vehicle]\nkind = \"mavlink\"\n\
             [vehicle.mavlink]\nlocal = \"127.0.0.1:0\"\nremote = \"{vehicle}\"\n\
             [loop]\nmode = \"realtime\"\nmax_run_s = 3.0\n\
             [safety]\narm_after_healthy_s = 0.05\n\
             [log]\npath = \"{}\"\n",
            dir.join("flight.csv").display()
        ),
    )
    .unwrap();
    config
}

/// A finished run of the binary: what it printed, and the kernel's view while it ran (the
/// largest locked size and the highest FIFO priority seen).
struct BinaryRun {
    stdout: String,
    stderr: String,
    seen: KernelView,
}

fn run_binary(mut cmd: Command) -> BinaryRun {
    let mut child = cmd
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut seen = KernelView::default();
    let t0 = Instant::now();
    while child.try_wait().unwrap().is_none() {
        if let Some(v) = kernel_view(child.id()) {
            seen.fifo = seen.fifo.max(v.fifo);
            seen.locked_kb = seen.locked_kb.max(v.locked_kb);
        }
        assert!(
            t0.elapsed() < Duration::from_secs(60),
            "adapter did not exit"
        );
        std::thread::sleep(Duration::from_millis(10));
    }
    let (mut stdout, mut stderr) = (String::new(), String::new());
    child
        .stdout
        .take()
        .unwrap()
        .read_to_string(&mut stdout)
        .unwrap();
    child
        .stderr
        .take()
        .unwrap()
        .read_to_string(&mut stderr)
        .unwrap();
    BinaryRun {
        stdout,
        stderr,
        seen,
    }
}

/// The start-up line that says what the real-time requests got.
fn realtime_line(stderr: &str) -> &str {
    stderr
        .lines()
        .find(|l| l.starts_with("mac-adapter: real time: "))
        .unwrap_or_else(|| panic!("no real-time line in: {stderr}"))
}

/// A run of the binary ended through its shutdown: a flight, or a documented arming refusal.
fn assert_ran_to_its_shutdown(run: &BinaryRun) {
    let out = &run.stdout;
    assert!(
        out.contains("stopped by "),
        "no report: {out}\n{}",
        run.stderr
    );
    if out.contains("stopped by ArmRefused") {
        assert!(run.stderr.contains("arming refused: "), "{}", run.stderr);
    } else {
        assert!(out.contains("stopped by RunLimit"), "{out}");
    }
}

#[test]
fn the_default_requests_are_granted_to_a_process_allowed_them() {
    let _g = serial();
    let dir = temp_dir("rt-defaults");
    let mut sim_cfg = sim_config(Clocking::Realtime);
    sim_cfg.sample_period = 0.004;
    let sim = RunningSim::start(&sim_cfg);
    let config = default_realtime_file(&dir, sim.addr);
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_mac-adapter"));
    cmd.arg(&config);
    let run = run_binary(cmd);
    sim.finish();
    println!("{}\n{}\n{:?}", run.stdout, run.stderr, run.seen);
    let line = realtime_line(&run.stderr);
    // What the adapter says is what the kernel saw.
    if fifo_allowed(80) {
        assert!(line.contains("SCHED_FIFO priority 80"), "{line}");
        assert_eq!(run.seen.fifo, Some(80), "{line}");
    } else {
        assert!(line.contains("SCHED_FIFO refused ("), "{line}");
        assert_eq!(run.seen.fifo, None, "{line}");
    }
    if line.contains("memory locked") {
        assert!(run.seen.locked_kb > 0, "{line}, {:?}", run.seen);
    } else {
        assert!(line.contains("mlockall refused ("), "{line}");
        assert!(!can_lock_memory(), "refused with CAP_IPC_LOCK: {line}");
        assert_eq!(run.seen.locked_kb, 0);
    }
    if can_lock_memory() {
        assert!(line.contains("memory locked"), "{line}");
    }
    assert_ran_to_its_shutdown(&run);
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn without_privileges_the_requests_are_refused_and_it_runs_on_sched_other() {
    let _g = serial();
    let dir = temp_dir("rt-unprivileged");
    let mut sim_cfg = sim_config(Clocking::Realtime);
    sim_cfg.sample_period = 0.004;
    let sim = RunningSim::start(&sim_cfg);
    let config = default_realtime_file(&dir, sim.addr);
    // SAFETY: geteuid has no preconditions.
    let root = unsafe { libc::geteuid() } == 0;
    if root {
        // `nobody` writes the log here.
        use std::os::unix::fs::PermissionsExt;
        std::fs::set_permissions(&dir, std::fs::Permissions::from_mode(0o777)).unwrap();
    }
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_mac-adapter"));
    cmd.arg(&config);
    // SAFETY: setrlimit is async-signal-safe; nothing else runs between fork and exec.
    unsafe {
        cmd.pre_exec(|| {
            let zero = libc::rlimit {
                rlim_cur: 0,
                rlim_max: 0,
            };
            for r in [libc::RLIMIT_RTPRIO, libc::RLIMIT_MEMLOCK] {
                if libc::setrlimit(r, &zero) != 0 {
                    return Err(std::io::Error::last_os_error());
                }
            }
            Ok(())
        });
    }
    if root {
        // Root's capabilities pass both limits: drop them with the user.
        cmd.uid(65534).gid(65534);
    }
    let run = run_binary(cmd);
    sim.finish();
    println!("{}\n{}\n{:?}", run.stdout, run.stderr, run.seen);
    let line = realtime_line(&run.stderr);
    assert!(
        line.contains("SCHED_FIFO refused (") && line.contains("running SCHED_OTHER"),
        "{line}"
    );
    assert!(line.contains("mlockall refused ("), "{line}");
    assert!(!line.contains("not requested"), "{line}");
    assert_eq!(run.seen, KernelView::default(), "{line}");
    // And it carries on without them: through the whole run to its shutdown and the log.
    assert_ran_to_its_shutdown(&run);
    assert!(dir.join("flight.csv").exists());
    std::fs::remove_dir_all(&dir).ok();
}

/// Log event codes of the failsafes a loaded machine can provoke (`Event` in mac-adapter-core).
const STALE: f64 = 4.0;
const ENVELOPE: f64 = 5.0;
const ROUND_TRIP: f64 = 19.0;

/// The number after `before` and up to `after` in `text`.
fn number_between(text: &str, before: &str, after: &str) -> Option<f64> {
    let rest = &text[text.find(before)? + before.len()..];
    rest[..rest.find(after)?].trim().parse().ok()
}

/// Whether `why` is one of the two refusals the adapter makes on its own measurement of the
/// link, with the measured figure past the limit it names.
fn refused_on_a_measurement(why: &str) -> bool {
    if let Some(hz) = number_between(why, "state arrives at ", " Hz, the controller") {
        let ctrl = number_between(why, "the controller runs at ", " Hz").unwrap_or(f64::NAN);
        return hz < ctrl / 1.1 + 1.0;
    }
    let measured = number_between(why, " ms is ", " samples");
    let stands = number_between(why, "stands at most ", " samples");
    why.starts_with("the link's round trip (")
        && matches!((measured, stands), (Some(m), Some(s)) if m > s)
}

#[test]
fn a_real_time_hover_flies_or_the_machine_is_refused_as_documented() {
    let _g = serial();
    let dir = temp_dir("rt-smoke");
    let mut cfg = adapter_config(Clocking::Realtime, &dir.join("log.csv"));
    cfg.controller.reference = ReferenceSource::Inputs;
    cfg.controller.design = GainDesign::Discrete;
    cfg.loop_timing.flight_s = Some(2.0);
    cfg.loop_timing.max_run_s = Some(4.0);
    let sim = RunningSim::start(&sim_config(Clocking::Realtime));
    cfg.vehicle.mavlink.remote = sim.addr;
    let report = mac_adapter::run(
        &cfg,
        MavlinkVehicle::new(&cfg.vehicle.mavlink),
        &AtomicBool::new(false),
        |_| {},
    )
    .unwrap();
    let (_, status) = sim.finish();
    println!("{report}\n{status:?}");
    let l = Log::read(cfg.log.path.as_ref().unwrap());
    // Whatever happened, every period is in the log or counted as dropped, and the run ended
    // with motors off and the vehicle told to disarm.
    assert_eq!(report.log.written + report.log.dropped, report.periods + 2);
    assert_eq!((l.rows.len() + l.shutdown.len()) as u64, report.log.written);
    assert_eq!(status.last_command, [0.0; 4]);
    assert!(!status.armed);
    match &report.stopped_by {
        StopReason::ArmRefused(why) => {
            // Refused on what it measured: state slower than the controller by more than the
            // tolerance, or a round trip longer than the design stands.
            assert!(
                refused_on_a_measurement(why),
                "not a documented refusal: {why}"
            );
            assert_eq!((report.flight_periods, report.arm_refusals), (0, 1));
            assert!(!status.physics_running);
        }
        StopReason::FlightDone | StopReason::RunLimit => {
            let mode = l.values("mode");
            if let Some(f) = mode.iter().position(|m| *m == 3.0) {
                // A failsafe only on what the loop measured: more periods without a valid
                // sample than the limit (the default 20), round trips later than the design
                // stands, or a state outside the envelope (late periods hold a command longer).
                let event = l.values("event")[f];
                let n = cfg.safety.stale_after_periods as f64;
                match event {
                    STALE => assert!(
                        l.values("stale_periods")[f] > n,
                        "stale failsafe at row {f}: {report}"
                    ),
                    ROUND_TRIP => assert!(report.link_delay.late_replies > 0, "{report}"),
                    ENVELOPE => assert!(report.envelope_violations > 0, "{report}"),
                    e => panic!("failsafe event {e} at row {f}: {report}"),
                }
            } else {
                assert_eq!(report.stopped_by, StopReason::FlightDone);
                assert_eq!(report.flight_periods, 4000);
                let z = l.values("m_z");
                let first = l.values("fresh").iter().position(|f| *f == 1.0).unwrap();
                // Late periods hold a command longer: a hover, not the lockstep's millimetres.
                assert!(z[first..].iter().all(|z| (z - 0.45).abs() < 0.05));
            }
        }
        other => panic!("stopped by {other:?}: {report}"),
    }
    std::fs::remove_dir_all(&dir).ok();
}
