//! SIGTERM while the FMU's step never returns: the mac-adapter-fmu binary stops waiting for
//! its FMU host at once and shuts down as documented (zero command first, disarm, the whole
//! log), long before the lockstep timeout (60 s here) would have ended the wait.

mod misbehaving;

use mac_adapter_core::config::{AdapterConfig, Clocking};
use mac_test_support::adapter::*;
use misbehaving::*;
use std::io::{BufRead, BufReader, Read};
use std::process::{Command, Stdio};
use std::sync::mpsc;
use std::time::{Duration, Instant};

#[test]
fn sigterm_during_a_hung_step_shuts_down_as_documented() {
    let _g = serial();
    let dir = temp_dir("fmu-sigterm-hung");
    let log = dir.join("flight.csv");
    let fmu = misbehaving_fmu(&dir, Misbehaviour::Hang, 2000);
    let sim = RunningSim::start(&sim_config(Clocking::Lockstep));
    let hover = AdapterConfig::default().controller.vehicle.hover_pwm();
    let config = dir.join("adapter.toml");
    std::fs::write(
        &config,
        format!(
            "[controller]\nreference = \"inputs\"\nfmu = \"{}\"\nfmu_step_budget = 20.0\n\
             [controller.parameters]\nhover = {hover:?}\n\
             [vehicle]\nkind = \"mavlink\"\n\
             [vehicle.mavlink]\nremote = \"{}\"\n\
             [loop]\nmode = \"lockstep\"\nmax_run_s = 200.0\nlockstep_timeout_s = 60.0\n\
             [realtime]\nfifo_priority = 0\nlock_memory = false\n\
             [safety]\narm_after_healthy_s = 0.05\n\
             [log]\npath = \"{}\"\n",
            fmu.display(),
            sim.addr,
            log.display()
        ),
    )
    .unwrap();
    let mut child = Command::new(env!("CARGO_BIN_EXE_mac-adapter-fmu"))
        .arg(&config)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // The FMU (in the host, whose stderr is the adapter's) says when it stops returning.
    let stderr = child.stderr.take().unwrap();
    let (tx, rx) = mpsc::channel();
    let reader = std::thread::spawn(move || {
        let mut all = String::new();
        for line in BufReader::new(stderr).lines().map_while(Result::ok) {
            if line.contains("misbehaving (pause)") {
                tx.send(()).ok();
            }
            all.push_str(&line);
            all.push('\n');
        }
        all
    });
    let t0 = Instant::now();
    rx.recv_timeout(Duration::from_secs(60))
        .expect("the FMU never hung");
    // The loop is waiting for the hung step now (lockstep: no reply, no period).
    std::thread::sleep(Duration::from_millis(200));
    let hung = sim.now();
    assert!(hung.last_command_armed, "{hung:?}");
    // SAFETY: plain kill(2) on our own child.
    assert_eq!(unsafe { libc::kill(child.id() as i32, libc::SIGTERM) }, 0);
    let signalled = Instant::now();
    let status = loop {
        if let Some(s) = child.try_wait().unwrap() {
            break s;
        }
        // Generous for a loaded machine, far below the 60 s lockstep timeout.
        if signalled.elapsed() > Duration::from_secs(20) {
            child.kill().ok();
            child.wait().ok();
            panic!("mac-adapter-fmu did not exit on SIGTERM during a hung step");
        }
        std::thread::sleep(Duration::from_millis(10));
    };
    let mut out = String::new();
    child
        .stdout
        .take()
        .unwrap()
        .read_to_string(&mut out)
        .unwrap();
    let err = reader.join().unwrap();
    println!("{out}\n{err}\n({:?} in all)", t0.elapsed());
    assert!(status.success(), "exit {status:?}");
    assert!(out.contains("stopped by Signal"), "{out}");
    assert!(
        out.contains("abandoned for the shutdown"),
        "the cause is not in the report: {out}"
    );
    std::thread::sleep(Duration::from_millis(50));
    let (_, st) = sim.finish();
    assert_eq!(st.last_command, [0.0; 4]);
    assert!(!st.last_command_armed);
    assert!(st.disarm_requests >= 1 && !st.armed);
    // The whole log: every period the report counted, and the shutdown's two rows.
    // "stopped by Signal in mode Flying: N periods (...)"
    let words: Vec<&str> = out.split_whitespace().collect();
    let periods: u64 = words
        .iter()
        .position(|w| *w == "periods")
        .and_then(|i| words[i - 1].parse().ok())
        .expect("no period count");
    let l = Log::read(&log);
    assert_eq!(l.rows.len() as u64, periods, "{out}");
    assert!(out.contains("dropped 0"), "{out}");
    assert_eq!(l.shutdown_values("event"), vec![16.0, 17.0]);
    assert!(std::fs::read_to_string(&log).unwrap().ends_with('\n'));
    std::fs::remove_dir_all(&dir).ok();
}
