//! mac-sim-vehicle's engine: a [`SimCore`] served over MAVLink on UDP or a serial port, in lockstep (one sample,
//! then wait for the command that answers it) or real time (fixed rate, latest command held),
//! through [`Faults`]. The peer is learned from its first datagram.

use crate::config::{Clocking, FieldError, SimMessage, SimServerConfig};
use crate::faults::{FaultCounters, Faults};
use crate::sim_vehicle::SimCore;
use mac_adapter::flight_loop::clock::{now_ns, sleep_until};
use mac_adapter_core::vehicle::LinkCounters;
use mavlink::dialects::common::{
    MavAutopilot, MavCmd, MavMessage, MavModeFlag, MavResult, MavState, MavType, COMMAND_ACK_DATA,
    HEARTBEAT_DATA, TIMESYNC_DATA,
};
use std::collections::VecDeque;
use std::net::SocketAddr;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex};
use std::time::Duration;
use vehicle_mavlink::protocol::frames;
use vehicle_mavlink::transport::serial::SerialLink;
use vehicle_mavlink::transport::udp::{MavSocket, Received};
use vehicle_mavlink::transport::Transport;

/// Live view of the vehicle, for tests and the final report.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct SimStatus {
    pub time: f64,
    pub armed: bool,
    pub physics_running: bool,
    pub position: [f64; 3],
    pub samples_sent: u64,
    /// Actuator messages received (any sample).
    pub commands: u64,
    /// PWM and armed flag of the last actuator message received.
    pub last_command: [f64; 4],
    pub last_command_armed: bool,
    pub arm_requests: u64,
    pub disarm_requests: u64,
    pub resends: u64,
    pub link: LinkCounters,
    pub faults: FaultCounters,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SimStop {
    Signal,
    Idle,
    RunLimit,
}

pub struct SimServer {
    cfg: SimServerConfig,
    sock: Transport,
    core: SimCore,
    faults: Faults,
    status: Arc<Mutex<SimStatus>>,
    st: SimStatus,
    /// Latest command: PWM, armed flag, the sample time it answers.
    command: ([f64; 4], bool, u64),
    last_rx_ns: Option<i64>,
    last_heartbeat_ns: i64,
    /// TIMESYNC requests waiting for their answer: (vehicle time due, ns; the stamp to echo).
    /// They are answered after the plant's command delay, as a command would take effect.
    timesync_due: VecDeque<(i64, i64)>,
}

impl SimServer {
    /// Binds `cfg.bind` (UDP) or opens `cfg.serial`.
    pub fn new(cfg: &SimServerConfig) -> Result<Self, FieldError> {
        cfg.validate()?;
        let (sys, comp) = (cfg.system_id, cfg.component_id);
        let sock = match &cfg.serial {
            None => MavSocket::bind(cfg.bind, None, sys, comp)
                .map(Transport::Udp)
                .map_err(|e| FieldError {
                    field: "bind".into(),
                    message: format!("{}: {e}", cfg.bind),
                })?,
            Some(s) => SerialLink::open(&s.device, s.baud, sys, comp)
                .map(Transport::Serial)
                .map_err(|e| FieldError {
                    field: "serial.device".into(),
                    message: format!("{}: {e}", s.device),
                })?,
        };
        Self::over(cfg, sock)
    }

    /// Serves over a link that is already open (e.g. one end of a pseudo-terminal pair).
    pub fn over(cfg: &SimServerConfig, sock: Transport) -> Result<Self, FieldError> {
        cfg.validate()?;
        let core = SimCore::new(&cfg.physics, cfg.sample_period).map_err(|e| FieldError {
            field: format!("physics.{}", e.field),
            message: e.message,
        })?;
        Ok(SimServer {
            faults: Faults::new(&cfg.faults),
            cfg: cfg.clone(),
            sock,
            core,
            status: Arc::new(Mutex::new(SimStatus::default())),
            st: SimStatus::default(),
            command: ([0.0; 4], false, 0),
            last_rx_ns: None,
            last_heartbeat_ns: i64::MIN / 2,
            timesync_due: VecDeque::new(),
        })
    }

    pub fn local_addr(&self) -> SocketAddr {
        match &self.sock {
            Transport::Udp(s) => s.local_addr().unwrap_or(self.cfg.bind),
            Transport::Serial(_) => self.cfg.bind,
        }
    }

    pub fn status(&self) -> Arc<Mutex<SimStatus>> {
        self.status.clone()
    }

    fn send(&mut self, msg: &MavMessage) {
        let (frame, len) = self.sock.frame(msg);
        self.faults.send(&mut self.sock, frame, len, now_ns());
    }

    fn send_sample(&mut self) {
        let s = self.core.sample();
        let msg = match self.cfg.message {
            SimMessage::Odometry => {
                MavMessage::ODOMETRY(frames::to_odometry(&s.measurements, s.time_usec))
            }
            SimMessage::HilStateQuaternion => MavMessage::HIL_STATE_QUATERNION(
                frames::to_hil_state_quaternion(&s.measurements, s.time_usec, &self.cfg.origin),
            ),
        };
        self.send(&msg);
        self.st.samples_sent += 1;
    }

    fn heartbeat_if_due(&mut self) {
        let now = now_ns();
        if now - self.last_heartbeat_ns < (self.cfg.heartbeat_period_s * 1e9) as i64 {
            return;
        }
        self.last_heartbeat_ns = now;
        let armed = self.core.armed();
        let msg = MavMessage::HEARTBEAT(HEARTBEAT_DATA {
            custom_mode: 0,
            mavtype: MavType::MAV_TYPE_QUADROTOR,
            autopilot: MavAutopilot::MAV_AUTOPILOT_INVALID,
            base_mode: if armed {
                MavModeFlag::MAV_MODE_FLAG_SAFETY_ARMED
            } else {
                MavModeFlag::empty()
            },
            system_status: if armed {
                MavState::MAV_STATE_ACTIVE
            } else {
                MavState::MAV_STATE_STANDBY
            },
            mavlink_version: 3,
        });
        self.send(&msg);
    }

    /// Receives one datagram (if any); returns true if something arrived.
    fn receive_one(&mut self) -> bool {
        let msg = match self.sock.recv() {
            Ok(Received::Message(_, msg)) => msg,
            Ok(Received::Dropped) => return true,
            _ => return false,
        };
        self.last_rx_ns = Some(now_ns());
        if self.faults.lose_incoming() {
            return true;
        }
        match msg {
            MavMessage::HIL_ACTUATOR_CONTROLS(a) => {
                let (outputs, armed) = frames::from_actuator_controls(&a);
                let pwm = self.cfg.motors.from_target(&outputs, armed);
                self.st.commands += 1;
                self.st.last_command = pwm;
                self.st.last_command_armed = armed;
                self.command = (pwm, armed, a.time_usec);
            }
            MavMessage::TIMESYNC(t) if t.tc1 == 0 && self.cfg.answer_timesync => {
                let f = &self.cfg.faults;
                let grown = f
                    .timesync_extra_from_s
                    .is_some_and(|from| self.core.time() >= from);
                let extra = if grown { f.timesync_extra_delay_s } else { 0.0 };
                let delay = self.cfg.physics.plant.command_delay + extra;
                let delay_ns = (delay * 1e9).round() as i64;
                // The vehicle clock its samples carry, so an answer at once is a round trip of 0.
                let now_ns = self.core.time_usec() as i64 * 1000;
                self.timesync_due.push_back((now_ns + delay_ns, t.ts1));
                self.answer_timesync();
            }
            MavMessage::COMMAND_LONG(c) => {
                let result = if c.command == MavCmd::MAV_CMD_COMPONENT_ARM_DISARM {
                    let arm = c.param1 > 0.5;
                    if arm {
                        self.st.arm_requests += 1;
                    } else {
                        self.st.disarm_requests += 1;
                    }
                    self.core.set_armed(arm);
                    self.last_heartbeat_ns = i64::MIN / 2; // tell the new state at once
                    MavResult::MAV_RESULT_ACCEPTED
                } else {
                    MavResult::MAV_RESULT_UNSUPPORTED
                };
                let ack = MavMessage::COMMAND_ACK(COMMAND_ACK_DATA {
                    command: c.command,
                    result,
                    ..COMMAND_ACK_DATA::default()
                });
                self.send(&ack);
            }
            _ => {}
        }
        true
    }

    /// Answers every TIMESYNC whose delay has passed in vehicle time; tc1 is the time it was
    /// due (the vehicle's clock, in ns).
    fn answer_timesync(&mut self) {
        let now_ns = self.core.time_usec() as i64 * 1000;
        while let Some(&(due, ts1)) = self.timesync_due.front() {
            if due > now_ns {
                break;
            }
            self.timesync_due.pop_front();
            let reply = MavMessage::TIMESYNC(TIMESYNC_DATA {
                tc1: due.max(1),
                ts1,
                ..TIMESYNC_DATA::default()
            });
            self.send(&reply);
        }
    }

    fn publish(&mut self) {
        let m = self.core.sample().measurements;
        self.st.time = self.core.time();
        self.st.armed = self.core.armed();
        self.st.physics_running = self.core.physics_running();
        self.st.position = [m.x, m.y, m.z];
        self.st.link = self.sock.counters();
        self.st.faults = self.faults.counters;
        if let Ok(mut s) = self.status.lock() {
            *s = self.st;
        }
    }

    fn should_stop(&self, stop: &AtomicBool, start: i64) -> Option<SimStop> {
        let now = now_ns();
        if stop.load(Ordering::Relaxed) {
            return Some(SimStop::Signal);
        }
        if self
            .cfg
            .max_run_s
            .is_some_and(|m| (now - start) as f64 * 1e-9 >= m)
        {
            return Some(SimStop::RunLimit);
        }
        if self
            .last_rx_ns
            .is_some_and(|t| (now - t) as f64 * 1e-9 >= self.cfg.idle_timeout_s)
        {
            return Some(SimStop::Idle);
        }
        None
    }

    /// Serves until stopped; returns why, with the final status.
    pub fn run(mut self, stop: &AtomicBool) -> (SimStop, SimStatus) {
        let start = now_ns();
        let why = match self.cfg.mode {
            Clocking::Lockstep => self.run_lockstep(stop, start),
            Clocking::Realtime => self.run_realtime(stop, start),
        };
        self.publish();
        (why, self.st)
    }

    fn run_lockstep(&mut self, stop: &AtomicBool, start: i64) -> SimStop {
        let _ = self.sock.set_wait(Some(Duration::from_millis(1)));
        // Wait for the adapter to make itself known.
        while !self.sock.has_peer() {
            if let Some(why) = self.should_stop(stop, start) {
                return why;
            }
            self.receive_one();
        }
        let resend_ns = (self.cfg.resend_after_s * 1e9) as i64;
        loop {
            self.faults.update_stall(self.core.time(), now_ns());
            self.heartbeat_if_due();
            self.send_sample();
            let mut sent_at = now_ns();
            let want = self.core.time_usec();
            // Wait for the command that answers this sample.
            loop {
                if let Some(why) = self.should_stop(stop, start) {
                    return why;
                }
                let now = now_ns();
                self.faults.pump(&mut self.sock, now);
                self.faults.update_stall(self.core.time(), now);
                if self.receive_one() && self.command.2 == want {
                    break;
                }
                if now_ns() - sent_at > resend_ns {
                    self.st.resends += 1;
                    self.send_sample();
                    sent_at = now_ns();
                }
            }
            let (pwm, armed, _) = self.command;
            if let Err(e) = self.core.command(&pwm, armed) {
                eprintln!("mac-sim-vehicle: plant step failed: {e}");
                return SimStop::Signal;
            }
            self.command.2 = u64::MAX; // consumed
            self.answer_timesync();
            if self.st.samples_sent.is_multiple_of(64) {
                self.publish();
            }
        }
    }

    fn run_realtime(&mut self, stop: &AtomicBool, start: i64) -> SimStop {
        let _ = self.sock.set_wait(None);
        let ts_ns = (self.cfg.sample_period * 1e9).round() as i64;
        let mut deadline = start;
        loop {
            if let Some(why) = self.should_stop(stop, start) {
                return why;
            }
            deadline += ts_ns;
            sleep_until(deadline);
            let now = now_ns();
            if now - deadline > 10 * ts_ns {
                deadline = now; // fell far behind: re-base instead of bursting
            }
            while self.receive_one() {}
            // Zero-order hold of the latest command over this period.
            let (pwm, armed, _) = self.command;
            if let Err(e) = self.core.command(&pwm, armed) {
                eprintln!("mac-sim-vehicle: plant step failed: {e}");
                return SimStop::Signal;
            }
            self.faults.update_stall(self.core.time(), now);
            self.answer_timesync();
            if self.sock.has_peer() {
                self.send_sample();
                self.heartbeat_if_due();
            }
            self.faults.pump(&mut self.sock, now_ns());
            self.publish();
        }
    }
}
