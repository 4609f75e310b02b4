//! Shared set-up for the integration tests: loopback only, ephemeral ports, bounded runs.

use mac_adapter::flight_log::read_log;
use mac_adapter::RunReport;
use mac_adapter_core::config::OnFull;
use mac_adapter_core::config::{AdapterConfig, Clocking, VehicleKind};
use mac_adapter_core::controller::FlightController;
use mac_adapter_core::log_record::Layout;
use mac_adapter_core::vehicle::{
    LinkStats, OperatorCommand, ReadMode, ReadOutcome, Vehicle, VehicleError,
};
use mac_adapter_sim::config::{SimPhysics, SimServerConfig};
use mac_adapter_sim::scripted_link::{LinkScript, ScriptCounters, ScriptedLinkVehicle};
use mac_adapter_sim::sim_server::{SimServer, SimStatus, SimStop};
use mixing_adaptive::closed_loop::Record;
use mixing_adaptive::config::ReferenceSource;
use mixing_adaptive::{ControllerOutput, Measurements, References};
pub use std::net::UdpSocket;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex, MutexGuard};
use vehicle_mavlink::protocol::mavlink_vehicle::MavlinkVehicle;

/// Real-time tests share 2 cores: run them one at a time.
pub fn serial() -> MutexGuard<'static, ()> {
    static LOCK: Mutex<()> = Mutex::new(());
    LOCK.lock().unwrap_or_else(|e| e.into_inner())
}

/// A loopback port that was free a moment ago (for a process whose port the test must know).
pub fn free_port() -> u16 {
    UdpSocket::bind("127.0.0.1:0")
        .unwrap()
        .local_addr()
        .unwrap()
        .port()
}

pub fn temp_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("mac-adapter-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

pub fn sim_config(mode: Clocking) -> SimServerConfig {
    SimServerConfig {
        bind: "127.0.0.1:0".parse().unwrap(),
        mode,
        max_run_s: Some(300.0),
        idle_timeout_s: 1.0,
        ..SimServerConfig::default()
    }
}

pub fn adapter_config(mode: Clocking, log: &Path) -> AdapterConfig {
    let mut c = AdapterConfig::default();
    c.loop_timing.mode = mode;
    c.loop_timing.max_run_s = Some(200.0);
    c.vehicle.kind = VehicleKind::Mavlink;
    c.vehicle.mavlink.local = "127.0.0.1:0".parse().unwrap();
    c.log.path = Some(log.to_path_buf());
    c.controller.reference = ReferenceSource::PaperSquare;
    // Shared CI cores: do not ask for SCHED_FIFO or locked memory in tests.
    c.realtime.fifo_priority = 0;
    c.realtime.lock_memory = false;
    c.safety.arm_after_healthy_s = 0.05;
    c
}

/// Starts the simulated vehicle on its own thread.
pub struct RunningSim {
    pub addr: std::net::SocketAddr,
    pub status: Arc<Mutex<SimStatus>>,
    stop: Arc<AtomicBool>,
    handle: std::thread::JoinHandle<(SimStop, SimStatus)>,
}

impl RunningSim {
    pub fn start(cfg: &SimServerConfig) -> Self {
        Self::serve(SimServer::new(cfg).unwrap())
    }

    /// Runs a server that is already built (e.g. over a serial link).
    pub fn serve(server: SimServer) -> Self {
        let addr = server.local_addr();
        let status = server.status();
        let stop = Arc::new(AtomicBool::new(false));
        let s2 = stop.clone();
        let handle = std::thread::spawn(move || server.run(&s2));
        RunningSim {
            addr,
            status,
            stop,
            handle,
        }
    }

    pub fn now(&self) -> SimStatus {
        *self.status.lock().unwrap()
    }

    pub fn finish(self) -> (SimStop, SimStatus) {
        self.stop.store(true, Ordering::Relaxed);
        self.handle.join().unwrap()
    }
}

/// Flies the adapter (this thread) against a simulated vehicle (another thread).
pub fn fly(sim: &SimServerConfig, adapter: &mut AdapterConfig) -> (RunReport, SimStatus) {
    let running = RunningSim::start(sim);
    adapter.vehicle.mavlink.remote = running.addr;
    let stop = AtomicBool::new(false);
    let report = mac_adapter::run(
        adapter,
        MavlinkVehicle::new(&adapter.vehicle.mavlink),
        &stop,
        |_| {},
    )
    .unwrap();
    let (_, status) = running.finish();
    (report, status)
}

/// Flies `ctrl`, designed for `designed` samples of command delay, against a simulated vehicle
/// on another thread (`adapter` already validated): the report and the vehicle's last status,
/// taken once the vehicle has had 50 ms to receive the shutdown's last commands.
pub fn fly_controller<C: FlightController>(
    sim: &SimServerConfig,
    adapter: &mut AdapterConfig,
    ctrl: C,
    designed: usize,
) -> (RunReport, SimStatus) {
    let running = RunningSim::start(sim);
    adapter.vehicle.mavlink.remote = running.addr;
    let stop = AtomicBool::new(false);
    let rearm = AtomicBool::new(false);
    let report = mac_adapter::flight_loop::run_controller(
        adapter.clone(),
        ctrl,
        designed,
        MavlinkVehicle::new(&adapter.vehicle.mavlink),
        &stop,
        &rearm,
        |_| {},
    )
    .unwrap();
    std::thread::sleep(std::time::Duration::from_millis(50));
    let (_, status) = running.finish();
    (report, status)
}

/// A real-time configuration for [`fly_scripted`]: the safety limits are the defaults (only the
/// arming wait is the tests' short one); the log waits instead of dropping, since the virtual
/// clock runs as fast as the CPU does.
pub fn scripted_config(log: &Path) -> AdapterConfig {
    let mut c = adapter_config(Clocking::Realtime, log);
    c.vehicle.kind = VehicleKind::Simulation;
    c.log.on_full = Some(OnFull::Wait);
    c
}

/// Flies the real-time loop on its virtual clock against the plant behind a link doing what
/// `script` says. Nothing in it reads the wall clock: the same flight on any machine.
pub fn fly_scripted(adapter: &AdapterConfig, script: LinkScript) -> (RunReport, ScriptCounters) {
    let vehicle = ScriptedLinkVehicle::new(&SimPhysics::default(), script, adapter.sample_period());
    let counters = vehicle.counters();
    let stop = AtomicBool::new(false);
    let report = mac_adapter::run_paced(
        adapter,
        vehicle,
        &mut mac_adapter::flight_loop::pacing::Virtual,
        &stop,
    )
    .unwrap();
    let c = *counters.lock().unwrap();
    (report, c)
}

/// Mode code of the log's final rows (motors zero, disarm).
pub const SHUTDOWN: f64 = 5.0;

/// A flight log read back: the loop's rows, and the shutdown rows after them apart.
pub struct Log {
    pub header: Vec<String>,
    /// The column table the header was checked against.
    pub layout: Layout,
    pub rows: Vec<Vec<f64>>,
    pub shutdown: Vec<Vec<f64>>,
}

impl Log {
    pub fn read(path: &Path) -> Log {
        let log = read_log(path).unwrap();
        let (header, layout, mut rows) = (log.header, log.layout, log.rows);
        let mode = layout.index("mode").unwrap();
        let first = rows
            .iter()
            .position(|r| r[mode] == SHUTDOWN)
            .unwrap_or(rows.len());
        let shutdown = rows.split_off(first);
        Log {
            header,
            layout,
            rows,
            shutdown,
        }
    }

    /// Column `name` of the shutdown rows.
    pub fn shutdown_values(&self, name: &str) -> Vec<f64> {
        let c = self.col(name);
        self.shutdown.iter().map(|r| r[c]).collect()
    }

    pub fn col(&self, name: &str) -> usize {
        self.layout
            .index(name)
            .unwrap_or_else(|| panic!("no column {name}"))
    }

    pub fn values(&self, name: &str) -> Vec<f64> {
        let c = self.col(name);
        self.rows.iter().map(|r| r[c]).collect()
    }

    /// Flying rows (mode 2) as the core's records, for `closed_loop::summarise`.
    pub fn flight_records(&self) -> Vec<Record> {
        let c = |n: &str| self.col(n);
        let (t, mode) = (c("t_ctrl"), c("mode"));
        let m: Vec<usize> = Measurements::NAMES
            .iter()
            .map(|n| c(&format!("m_{n}")))
            .collect();
        let (rx, ry, rz) = (c("ref_x"), c("ref_y"), c("ref_z"));
        let (ap, ar, sat) = (c("alpha_hat_pitch"), c("alpha_hat_roll"), c("saturated"));
        self.rows
            .iter()
            .filter(|r| r[mode] == 2.0)
            .map(|r| {
                let mut a = [0.0; 12];
                for (i, ci) in m.iter().enumerate() {
                    a[i] = r[*ci];
                }
                Record {
                    time: r[t],
                    measured: Measurements::from_array(&a),
                    reference: References {
                        x: r[rx],
                        y: r[ry],
                        z: r[rz],
                        ..References::default()
                    },
                    output: ControllerOutput {
                        alpha_hat_pitch: r[ap],
                        alpha_hat_roll: r[ar],
                        saturated: r[sat] != 0.0,
                        ..ControllerOutput::default()
                    },
                }
            })
            .collect()
    }
}

/// A vehicle whose every read result passes through `map` before the loop sees it: the faults
/// the tests inject (NaN, implausible states, read errors). Everything else is `inner`'s, and
/// every PWM command on its way to `inner` must be finite, whatever the reads were.
pub struct MapRead<V, F> {
    pub inner: V,
    pub map: F,
}

impl<V, F> Vehicle for MapRead<V, F>
where
    V: Vehicle,
    F: FnMut(Result<ReadOutcome, VehicleError>) -> Result<ReadOutcome, VehicleError> + Send,
{
    fn on_configure(&mut self, lockstep: bool) -> Result<(), VehicleError> {
        self.inner.on_configure(lockstep)
    }
    fn on_activate(&mut self) -> Result<(), VehicleError> {
        self.inner.on_activate()
    }
    fn on_deactivate(&mut self) -> Result<(), VehicleError> {
        self.inner.on_deactivate()
    }
    fn read(&mut self, t: f64, dt: f64, mode: ReadMode) -> Result<ReadOutcome, VehicleError> {
        (self.map)(self.inner.read(t, dt, mode))
    }
    fn send_pwm(
        &mut self,
        t: f64,
        dt: f64,
        pwm: &[f64; 4],
        armed: bool,
    ) -> Result<(), VehicleError> {
        assert!(
            pwm.iter().all(|u| u.is_finite()),
            "non-finite PWM reached the vehicle: {pwm:?}"
        );
        self.inner.send_pwm(t, dt, pwm, armed)
    }
    fn request_arm(&mut self, arm: bool) -> Result<(), VehicleError> {
        self.inner.request_arm(arm)
    }
    fn is_armed(&self) -> bool {
        self.inner.is_armed()
    }
    fn stats(&self) -> LinkStats {
        self.inner.stats()
    }
    fn take_operator_command(&mut self) -> Option<OperatorCommand> {
        self.inner.take_operator_command()
    }
    fn take_arm_refusal(&mut self) -> Option<u8> {
        self.inner.take_arm_refusal()
    }
    fn acknowledge_operator(&mut self, accepted: bool) {
        self.inner.acknowledge_operator(accepted)
    }
    fn probe_round_trip(&mut self) -> Result<bool, VehicleError> {
        self.inner.probe_round_trip()
    }
    fn take_round_trip(&mut self) -> Option<f64> {
        self.inner.take_round_trip()
    }
}
