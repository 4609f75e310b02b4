//! SIGTERM during flight: the mac-adapter binary (a child process) must send a zero command
//! first, disarm, and leave a complete flight log; in real time, where the signal lands in the
//! deadline sleep, and in lockstep, where it lands in a blocking receive (EINTR) most of the
//! time. The real-time flight is at 250 Hz with the default staleness limit (20 periods, 80 ms):
//! what is tested is the way out, so the flight is one a loaded machine keeps up with; a
//! failsafe on the way (the loop's own lateness) still ends through the same shutdown.

use mac_adapter_core::config::Clocking;
use mac_test_support::adapter::*;
use std::io::Read;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

#[test]
fn sigterm_cuts_motors_first_and_leaves_a_complete_log() {
    let _g = serial();
    let dir = temp_dir("sigterm");
    let log = dir.join("flight.csv");
    let mut sim_cfg = sim_config(Clocking::Realtime);
    sim_cfg.sample_period = 0.004;
    let sim = RunningSim::start(&sim_cfg);
    let config = dir.join("adapter.toml");
    std::fs::write(
        &config,
        format!(
            "[controller]\nreference = \"paper_square\"\n\
             sample_period = 0.004\ndesign = \"discrete\"\n\
             [vehicle]\nkind = \"mavlink\"\n\
             [vehicle.mavlink]\nlocal = \"127.0.0.1:0\"\nremote = \"{}\"\n\
             [loop]\nmode = \"realtime\"\nmax_run_s = 20.0\n\
             [realtime]\nfifo_priority = 0\nlock_memory = false\n\
             [safety]\narm_after_healthy_s = 0.05\n\
             [log]\npath = \"{}\"\n",
            sim.addr,
            log.display()
        ),
    )
    .unwrap();
    let mut child = Command::new(env!("CARGO_BIN_EXE_mac-adapter"))
        .arg(&config)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();

    // Wait until the vehicle has flown for a second under the adapter's commands.
    let t0 = Instant::now();
    while !(sim.now().physics_running && sim.now().time > 1.0 && sim.now().last_command_armed) {
        assert!(
            t0.elapsed() < Duration::from_secs(15),
            "never flew: {:?}",
            sim.now()
        );
        std::thread::sleep(Duration::from_millis(20));
    }
    let flying = sim.now();
    assert!(flying.last_command.iter().all(|u| *u > 0.01));
    // SAFETY: plain kill(2) on our own child.
    assert_eq!(unsafe { libc::kill(child.id() as i32, libc::SIGTERM) }, 0);

    let status = loop {
        if let Some(s) = child.try_wait().unwrap() {
            break s;
        }
        assert!(
            t0.elapsed() < Duration::from_secs(30),
            "adapter did not exit"
        );
        std::thread::sleep(Duration::from_millis(10));
    };
    let mut out = String::new();
    child
        .stdout
        .take()
        .unwrap()
        .read_to_string(&mut out)
        .unwrap();
    println!("{out}");
    assert!(status.success(), "exit {status:?}");
    assert!(out.contains("stopped by Signal"), "{out}");
    std::thread::sleep(Duration::from_millis(50));
    let (_, st) = sim.finish();

    // The last command the vehicle got is motors off, and it was told to disarm.
    assert_eq!(st.last_command, [0.0; 4]);
    assert!(!st.last_command_armed);
    assert!(st.disarm_requests >= 1 && !st.armed);

    // The log is complete: every period the report counted, each line whole.
    let written: u64 = out
        .lines()
        .find_map(|l| l.strip_prefix("log: written "))
        .and_then(|r| r.split_whitespace().next())
        .and_then(|n| n.parse().ok())
        .expect("no log line in the report");
    let periods: u64 = out
        .split_whitespace()
        .skip_while(|w| *w != "Flying:" && *w != "Failsafe:")
        .nth(1)
        .and_then(|n| n.parse().ok())
        .expect("no period count");
    assert!(out.contains("dropped 0"), "{out}");
    let l = Log::read(&log);
    assert_eq!(l.rows.len() as u64, periods);
    assert_eq!(written, periods + 2);
    assert_eq!(l.shutdown_values("event"), vec![16.0, 17.0]);
    let text = std::fs::read_to_string(&log).unwrap();
    assert!(text.ends_with('\n'));
    std::fs::remove_dir_all(&dir).ok();
}

/// One lockstep flight stopped by `signal` once flying; checks the shutdown and the log.
fn lockstep_signal(run: usize, signal: i32) {
    let dir = temp_dir(&format!("sig-lockstep-{run}"));
    let log = dir.join("flight.csv");
    let sim = RunningSim::start(&sim_config(Clocking::Lockstep));
    let config = dir.join("adapter.toml");
    std::fs::write(
        &config,
        format!(
            "[controller]\nreference = \"paper_square\"\n\
             [vehicle]\nkind = \"mavlink\"\n\
             [vehicle.mavlink]\nremote = \"{}\"\n\
             [loop]\nmode = \"lockstep\"\nmax_run_s = 200.0\n\
             [safety]\narm_after_healthy_s = 0.05\n\
             [log]\npath = \"{}\"\n",
            sim.addr,
            log.display()
        ),
    )
    .unwrap();
    let mut child = Command::new(env!("CARGO_BIN_EXE_mac-adapter"))
        .arg(&config)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let t0 = Instant::now();
    // Fly a varying while (0.3–1 s of vehicle time) so the signal lands at different places.
    let fly_s = 0.3 + 0.1 * run as f64;
    while !(sim.now().time > fly_s && sim.now().last_command_armed) {
        assert!(
            t0.elapsed() < Duration::from_secs(30),
            "never flew: {:?}",
            sim.now()
        );
        std::thread::sleep(Duration::from_millis(2));
    }
    // SAFETY: plain kill(2) on our own child.
    assert_eq!(unsafe { libc::kill(child.id() as i32, signal) }, 0);
    let status = loop {
        if let Some(s) = child.try_wait().unwrap() {
            break s;
        }
        assert!(
            t0.elapsed() < Duration::from_secs(40),
            "adapter did not exit"
        );
        std::thread::sleep(Duration::from_millis(5));
    };
    let mut out = String::new();
    child
        .stdout
        .take()
        .unwrap()
        .read_to_string(&mut out)
        .unwrap();
    let mut err = String::new();
    child
        .stderr
        .take()
        .unwrap()
        .read_to_string(&mut err)
        .unwrap();
    assert!(status.success(), "run {run}: exit {status:?}\n{out}\n{err}");
    assert!(out.contains("stopped by Signal"), "run {run}: {out}");
    std::thread::sleep(Duration::from_millis(50));
    let (_, st) = sim.finish();
    assert_eq!(st.last_command, [0.0; 4], "run {run}");
    assert!(
        !st.last_command_armed && !st.armed && st.disarm_requests >= 1,
        "run {run}: {st:?}"
    );
    let text = std::fs::read_to_string(&log).unwrap();
    assert!(text.ends_with('\n'), "run {run}: torn last line");
    let l = Log::read(&log);
    assert_eq!(l.shutdown_values("event"), vec![16.0, 17.0], "run {run}");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn sigterm_and_sigint_in_lockstep_always_go_through_the_shutdown() {
    let _g = serial();
    for run in 0..8 {
        let signal = if run % 2 == 0 {
            libc::SIGTERM
        } else {
            libc::SIGINT
        };
        lockstep_signal(run, signal);
    }
}
