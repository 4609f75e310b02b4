//! The DDS side, on its own thread: it owns the participant, its readers and writers. The
//! control loop talks to it only through two wait-free SPSC queues and atomics, so nothing in
//! the loop's period allocates or takes a lock (rustdds does both, here, off the loop).
//!
//! The thread also publishes OffboardControlMode (PX4's proof of life) at a fixed rate of its
//! own, so a slow or jittery loop never starves it; but only while the loop is alive: once the
//! loop has not handed over a command for `loop_alive_s`, the proof of life stops and PX4's
//! offboard-loss failsafe takes over, as it should for a hung companion.

use crate::config::Px4Config;
use crate::msgs::{
    type_names, ActuatorMotors, OffboardControlMode, TimesyncStatus, VehicleCommand,
    VehicleCommandAck, VehicleOdometry, VehicleStatusHead, NUM_CONTROLS,
    VEHICLE_CMD_COMPONENT_ARM_DISARM, VEHICLE_CMD_DO_SET_MODE,
};
use crate::timesync::{StatusCheck, StatusRejection};
use crate::topics::{reader_qos, writer_qos, TopicNames};
use crate::trust::{Trust, Verdict, TOPICS};
use mac_adapter::flight_loop::clock::now_ns;
use mac_adapter_core::vehicle::VehicleError;
use rustdds::mio1::{Events, Interest, Poll, Token, Waker};
use rustdds::no_key::{DataReader, DataWriter};
use rustdds::{
    CDRDeserializerAdapter, CDRSerializerAdapter, DomainParticipant, DomainParticipantBuilder,
    TopicKind, GUID,
};
use std::sync::atomic::{AtomicBool, AtomicI64, AtomicU32, AtomicU64, AtomicU8, Ordering};
use std::sync::{mpsc, Arc};
use std::thread::JoinHandle;
use std::time::{Duration, SystemTime, UNIX_EPOCH};

/// What the loop hands to the DDS thread.
#[derive(Debug, Clone, Copy)]
pub enum Outgoing {
    Motors {
        control: [f32; NUM_CONTROLS],
        timestamp_sample: u64,
    },
    Command(VehicleCommand),
}

/// Queue lengths: a few periods of the fastest loop; a full queue drops (and counts).
const QUEUE: usize = 64;

const WAKE: Token = Token(0);
const ODOMETRY: Token = Token(1);
const STATUS: Token = Token(2);
const ACKS: [Token; 2] = [Token(3), Token(4)];
const TIMESYNC: Token = Token(5);
/// Read topics in [`Trust`]'s numbering.
const T_ODOMETRY: usize = 0;
const T_STATUS: usize = 1;
const T_ACKS: [usize; 2] = [2, 3];
const T_TIMESYNC: usize = 4;
/// How often the writers DDS discovery knows are looked at.
const DISCOVERY_PERIOD_NS: i64 = 50_000_000;

/// The last answer to one of our arming commands, in one atomic word so the loop never sees a
/// command of one ack with the result of another: a sequence number (bits 32..), the command
/// (bits 8..24) and the result (bits 0..8). Sequence 0 = none yet.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ArmingAck {
    pub seq: u32,
    pub command: u32,
    pub result: u8,
}

impl ArmingAck {
    fn pack(self) -> u64 {
        (u64::from(self.seq) << 32)
            | (u64::from(self.command & 0xFFFF) << 8)
            | u64::from(self.result)
    }

    pub fn unpack(word: u64) -> ArmingAck {
        ArmingAck {
            seq: (word >> 32) as u32,
            command: ((word >> 8) & 0xFFFF) as u32,
            result: word as u8,
        }
    }
}

/// State shared between the loop and the DDS thread (atomics only).
#[derive(Default)]
pub struct Shared {
    pub stop: AtomicBool,
    /// Between on_activate and on_deactivate.
    pub active: AtomicBool,
    /// Monotonic time of the loop's last command, ns.
    pub loop_alive_ns: AtomicI64,
    pub arming_state: AtomicU8,
    pub nav_state: AtomicU8,
    pub status_received: AtomicU64,
    pub odometry_received: AtomicU64,
    /// Samples that did not decode (wrong layout or representation).
    pub corrupt: AtomicU64,
    /// Odometry dropped because the loop's queue was full.
    pub odometry_dropped: AtomicU64,
    pub sent: AtomicU64,
    pub send_errors: AtomicU64,
    /// Commands the loop could not queue (queue full).
    pub commands_dropped: AtomicU64,
    pub proof_of_life_sent: AtomicU64,
    /// [`ArmingAck`] packed: the latest ack of DO_SET_MODE or COMPONENT_ARM_DISARM addressed
    /// to our ids.
    pub arming_ack: AtomicU64,
    /// Acks of any command addressed to another system or component: counted, else ignored.
    pub foreign_acks: AtomicU64,
    /// PX4's timesync round trip (µs) of its latest TimesyncStatus, and how many came.
    pub round_trip_us: AtomicU64,
    pub timesync_received: AtomicU64,
    /// Timesync statuses not taken: another writer's, out of order, implausible.
    pub timesync_foreign: AtomicU64,
    pub timesync_out_of_order: AtomicU64,
    pub timesync_implausible: AtomicU64,
    /// Set by the loop from its arm request to its disarm: the pinned writers stay put.
    pub holding: AtomicBool,
    /// Writers other than the pinned ones on the read topics now: arming is refused.
    pub foreign_present: AtomicU32,
    /// Distinct foreign writers met, and the samples of theirs dropped.
    pub foreign_writers: AtomicU64,
    pub foreign_samples: AtomicU64,
}

/// The loop's end of the bridge.
pub struct Bridge {
    pub shared: Arc<Shared>,
    pub odometry: rtrb::Consumer<VehicleOdometry>,
    commands: rtrb::Producer<Outgoing>,
    waker: Arc<Waker>,
    thread: Option<JoinHandle<()>>,
}

impl Bridge {
    /// Starts the DDS thread; returns once its participant, readers and writers exist.
    pub fn start(cfg: &Px4Config) -> Result<Bridge, VehicleError> {
        let shared = Arc::new(Shared::default());
        let (odo_tx, odo_rx) = rtrb::RingBuffer::new(QUEUE);
        let (cmd_tx, cmd_rx) = rtrb::RingBuffer::new(QUEUE);
        let (ready_tx, ready_rx) = mpsc::channel();
        let cfg2 = cfg.clone();
        let sh = shared.clone();
        let thread = std::thread::Builder::new()
            .name("px4-dds".into())
            .spawn(move || match Endpoints::open(&cfg2) {
                Ok((mut ends, poll, waker)) => {
                    let _ = ready_tx.send(Ok(waker));
                    ends.run(poll, &cfg2, &sh, odo_tx, cmd_rx);
                }
                Err(e) => {
                    let _ = ready_tx.send(Err(e));
                }
            })
            .map_err(|e| VehicleError::Io(format!("cannot start the DDS thread: {e}")))?;
        let waker = ready_rx
            .recv()
            .map_err(|_| VehicleError::Io("the DDS thread ended during set-up".into()))??;
        Ok(Bridge {
            shared,
            odometry: odo_rx,
            commands: cmd_tx,
            waker,
            thread: Some(thread),
        })
    }

    /// Queues one message for the DDS thread and wakes it (an eventfd write: no lock).
    pub fn send(&mut self, out: Outgoing) {
        if self.commands.push(out).is_err() {
            self.shared.commands_dropped.fetch_add(1, Ordering::Relaxed);
        }
        let _ = self.waker.wake();
    }

    /// The loop is alive now (it handed over a command).
    pub fn alive(&self) {
        self.shared.loop_alive_ns.store(now_ns(), Ordering::Relaxed);
    }
}

impl Drop for Bridge {
    fn drop(&mut self) {
        self.shared.stop.store(true, Ordering::Relaxed);
        let _ = self.waker.wake();
        if let Some(t) = self.thread.take() {
            let _ = t.join();
        }
    }
}

type Reader<T> = DataReader<T, CDRDeserializerAdapter<T>>;
type Writer<T> = DataWriter<T, CDRSerializerAdapter<T>>;

/// The DDS entities (owned by the thread). The participant must outlive its endpoints.
struct Endpoints {
    odometry: Reader<VehicleOdometry>,
    status: Reader<VehicleStatusHead>,
    acks: [Reader<VehicleCommandAck>; 2],
    timesync: Reader<TimesyncStatus>,
    offboard: Writer<OffboardControlMode>,
    motors: Writer<ActuatorMotors>,
    command: Writer<VehicleCommand>,
    /// The read topics' names, in [`Trust`]'s numbering (discovery reports writers by name).
    read_names: [String; TOPICS],
    trust: Trust,
    timesync_check: StatusCheck,
    participant: DomainParticipant,
}

fn dds_error(what: &str, e: impl std::fmt::Debug) -> VehicleError {
    VehicleError::Io(format!("DDS {what}: {e:?}"))
}

/// Wall-clock µs: what a ROS 2 node stamps with; PX4's timesync maps it to its own clock.
fn stamp_us() -> u64 {
    SystemTime::now()
        .duration_since(UNIX_EPOCH)
        .map_or(0, |d| d.as_micros() as u64)
}

impl Endpoints {
    fn open(cfg: &Px4Config) -> Result<(Endpoints, Poll, Arc<Waker>), VehicleError> {
        let mut builder = DomainParticipantBuilder::new(cfg.domain_id);
        if !cfg.only_networks.is_empty() {
            builder = builder.with_only_networks(cfg.only_networks.iter().copied());
        }
        let participant = builder.build().map_err(|e| {
            VehicleError::config(
                "px4.domain_id",
                format!("cannot join DDS domain {}: {e:?}", cfg.domain_id),
            )
        })?;
        let names = TopicNames::new(&cfg.namespace, cfg.vehicle_status_version);
        let wq = writer_qos();
        let publisher = participant
            .create_publisher(&wq)
            .map_err(|e| dds_error("publisher", e))?;
        let subscriber = participant
            .create_subscriber(&reader_qos(1))
            .map_err(|e| dds_error("subscriber", e))?;
        let topic = |name: &str, type_name: &str| {
            participant
                .create_topic(name.into(), type_name.into(), &wq, TopicKind::NoKey)
                .map_err(|e| dds_error(&format!("topic {name}"), e))
        };
        let odometry = subscriber
            .create_datareader_no_key_cdr::<VehicleOdometry>(
                &topic(&names.vehicle_odometry, type_names::VEHICLE_ODOMETRY)?,
                Some(reader_qos(16)),
            )
            .map_err(|e| dds_error("odometry reader", e))?;
        let status = subscriber
            .create_datareader_no_key_cdr::<VehicleStatusHead>(
                &topic(&names.vehicle_status, type_names::VEHICLE_STATUS)?,
                Some(reader_qos(4)),
            )
            .map_err(|e| dds_error("status reader", e))?;
        let mut acks = Vec::with_capacity(2);
        for name in &names.vehicle_command_ack {
            let reader = subscriber
                .create_datareader_no_key_cdr::<VehicleCommandAck>(
                    &topic(name, type_names::VEHICLE_COMMAND_ACK)?,
                    Some(reader_qos(8)),
                )
                .map_err(|e| dds_error("vehicle_command_ack reader", e))?;
            acks.push(reader);
        }
        let acks: [Reader<VehicleCommandAck>; 2] = acks
            .try_into()
            .map_err(|_| dds_error("vehicle_command_ack readers", "not two"))?;
        let timesync = subscriber
            .create_datareader_no_key_cdr::<TimesyncStatus>(
                &topic(&names.timesync_status, type_names::TIMESYNC_STATUS)?,
                Some(reader_qos(4)),
            )
            .map_err(|e| dds_error("timesync_status reader", e))?;
        let offboard = publisher
            .create_datawriter_no_key_cdr::<OffboardControlMode>(
                &topic(
                    &names.offboard_control_mode,
                    type_names::OFFBOARD_CONTROL_MODE,
                )?,
                None,
            )
            .map_err(|e| dds_error("offboard_control_mode writer", e))?;
        let motors = publisher
            .create_datawriter_no_key_cdr::<ActuatorMotors>(
                &topic(&names.actuator_motors, type_names::ACTUATOR_MOTORS)?,
                None,
            )
            .map_err(|e| dds_error("actuator_motors writer", e))?;
        let command = publisher
            .create_datawriter_no_key_cdr::<VehicleCommand>(
                &topic(&names.vehicle_command, type_names::VEHICLE_COMMAND)?,
                None,
            )
            .map_err(|e| dds_error("vehicle_command writer", e))?;
        let poll = Poll::new()?;
        let waker = Arc::new(Waker::new(poll.registry(), WAKE)?);
        let [ack0, ack1] = names.vehicle_command_ack.clone();
        let mut ends = Endpoints {
            odometry,
            status,
            acks,
            timesync,
            offboard,
            motors,
            command,
            read_names: [
                names.vehicle_odometry,
                names.vehicle_status,
                ack0,
                ack1,
                names.timesync_status,
            ],
            trust: Trust::default(),
            timesync_check: StatusCheck::default(),
            participant,
        };
        poll.registry()
            .register(&mut ends.odometry, ODOMETRY, Interest::READABLE)?;
        poll.registry()
            .register(&mut ends.status, STATUS, Interest::READABLE)?;
        for (reader, token) in ends.acks.iter_mut().zip(ACKS) {
            poll.registry()
                .register(reader, token, Interest::READABLE)?;
        }
        poll.registry()
            .register(&mut ends.timesync, TIMESYNC, Interest::READABLE)?;
        Ok((ends, poll, waker))
    }

    fn run(
        &mut self,
        mut poll: Poll,
        cfg: &Px4Config,
        sh: &Shared,
        mut odo_tx: rtrb::Producer<VehicleOdometry>,
        mut cmd_rx: rtrb::Consumer<Outgoing>,
    ) {
        let period_ns = (1e9 / cfg.offboard_rate_hz) as i64;
        let alive_ns = (cfg.loop_alive_s * 1e9) as i64;
        let mut events = Events::with_capacity(8);
        let mut next_proof = now_ns();
        let mut next_discovery = now_ns();
        while !sh.stop.load(Ordering::Relaxed) {
            let next = next_proof.min(next_discovery);
            let wait = (next - now_ns()).clamp(0, period_ns);
            // EINTR and the like: just go round again.
            let _ = poll.poll(&mut events, Some(Duration::from_nanos(wait as u64)));
            self.trust.set_holding(sh.holding.load(Ordering::Relaxed));
            if now_ns() >= next_discovery {
                self.look_at_discovery(sh);
                next_discovery = now_ns() + DISCOVERY_PERIOD_NS;
            }
            // Edge-triggered sources: drain everything on any wake-up.
            loop {
                match self.odometry.take_next_sample() {
                    Ok(Some(s)) if !self.trusted(sh, T_ODOMETRY, s.sample_info().writer_guid()) => {
                    }
                    Ok(Some(s)) => {
                        sh.odometry_received.fetch_add(1, Ordering::Relaxed);
                        if odo_tx.push(s.into_value()).is_err() {
                            sh.odometry_dropped.fetch_add(1, Ordering::Relaxed);
                        }
                    }
                    Ok(None) => break,
                    // Counted; the rest waits for the next wake-up (never spins on an error).
                    Err(_) => {
                        sh.corrupt.fetch_add(1, Ordering::Relaxed);
                        break;
                    }
                }
            }
            loop {
                match self.status.take_next_sample() {
                    Ok(Some(s)) if !self.trusted(sh, T_STATUS, s.sample_info().writer_guid()) => {}
                    Ok(Some(s)) => {
                        let s = s.into_value();
                        sh.arming_state.store(s.arming_state, Ordering::Relaxed);
                        sh.nav_state.store(s.nav_state, Ordering::Relaxed);
                        sh.status_received.fetch_add(1, Ordering::Relaxed);
                    }
                    Ok(None) => break,
                    // Counted; the rest waits for the next wake-up (never spins on an error).
                    Err(_) => {
                        sh.corrupt.fetch_add(1, Ordering::Relaxed);
                        break;
                    }
                }
            }
            self.take_acks(cfg, sh);
            self.take_timesync(sh);
            while let Ok(out) = cmd_rx.pop() {
                self.write(sh, out);
            }
            let now = now_ns();
            if now >= next_proof {
                let alive = now - sh.loop_alive_ns.load(Ordering::Relaxed) <= alive_ns;
                if sh.active.load(Ordering::Relaxed) && alive {
                    let msg = OffboardControlMode {
                        timestamp: stamp_us(),
                        direct_actuator: true,
                        ..Default::default()
                    };
                    let ok = self.offboard.write(msg, None).is_ok();
                    count(sh, ok);
                    if ok {
                        sh.proof_of_life_sent.fetch_add(1, Ordering::Relaxed);
                    }
                }
                next_proof += period_ns;
                if next_proof <= now {
                    next_proof = now + period_ns;
                }
            }
        }
    }

    /// Acks of our arming commands go to the loop ([`ArmingAck`]); an ack for anybody else is
    /// only counted (a GCS's arm being refused says nothing about ours).
    fn take_acks(&mut self, cfg: &Px4Config, sh: &Shared) {
        for (i, topic) in T_ACKS.into_iter().enumerate() {
            loop {
                match self.acks[i].take_next_sample() {
                    Ok(Some(s)) if !self.trusted(sh, topic, s.sample_info().writer_guid()) => {}
                    Ok(Some(s)) => {
                        let a = s.into_value();
                        let ours = a.target_system == cfg.system_id
                            && a.target_component == u16::from(cfg.component_id);
                        if !ours {
                            sh.foreign_acks.fetch_add(1, Ordering::Relaxed);
                            continue;
                        }
                        if a.command == VEHICLE_CMD_COMPONENT_ARM_DISARM
                            || a.command == VEHICLE_CMD_DO_SET_MODE
                        {
                            let seq = ArmingAck::unpack(sh.arming_ack.load(Ordering::Relaxed))
                                .seq
                                .wrapping_add(1)
                                .max(1);
                            let ack = ArmingAck {
                                seq,
                                command: a.command,
                                result: a.result,
                            };
                            sh.arming_ack.store(ack.pack(), Ordering::Release);
                        }
                    }
                    Ok(None) => break,
                    Err(_) => {
                        sh.corrupt.fetch_add(1, Ordering::Relaxed);
                        break;
                    }
                }
            }
        }
    }

    /// PX4's timesync round trip, for the loop's delay measurement: the pinned writer's, when
    /// it could be a measurement ([`StatusCheck`]).
    fn take_timesync(&mut self, sh: &Shared) {
        loop {
            match self.timesync.take_next_sample() {
                Ok(Some(s)) if !self.trusted(sh, T_TIMESYNC, s.sample_info().writer_guid()) => {
                    sh.timesync_foreign.fetch_add(1, Ordering::Relaxed);
                }
                Ok(Some(s)) => match self.timesync_check.judge(&s.into_value()) {
                    Ok(rtt_us) => {
                        sh.round_trip_us.store(u64::from(rtt_us), Ordering::Relaxed);
                        sh.timesync_received.fetch_add(1, Ordering::Release);
                    }
                    Err(StatusRejection::OutOfOrder) => {
                        sh.timesync_out_of_order.fetch_add(1, Ordering::Relaxed);
                    }
                    Err(StatusRejection::Implausible) => {
                        sh.timesync_implausible.fetch_add(1, Ordering::Relaxed);
                    }
                },
                Ok(None) => break,
                Err(_) => {
                    sh.corrupt.fetch_add(1, Ordering::Relaxed);
                    break;
                }
            }
        }
    }

    /// Whether a sample of `writer` on read topic `topic` may be used; a foreign writer's is
    /// counted and dropped (and the writer told about the first time).
    fn trusted(&mut self, sh: &Shared, topic: usize, writer: GUID) -> bool {
        match self.trust.sample(topic, writer) {
            Verdict::Pinned => true,
            Verdict::Foreign { new, listed } => {
                sh.foreign_samples.fetch_add(1, Ordering::Relaxed);
                if new {
                    self.tell_foreign(topic, writer);
                }
                if listed {
                    self.publish_trust(sh);
                }
                false
            }
        }
    }

    /// Pins the read topics' writers from discovery, and tells about any other writer.
    fn look_at_discovery(&mut self, sh: &Shared) {
        let mut found: [Vec<GUID>; TOPICS] = Default::default();
        for w in self.participant.discovered_writers() {
            let p = &w.publication_topic_data;
            if let Some(t) = self.read_names.iter().position(|n| *n == p.topic_name) {
                found[t].push(p.key);
            }
        }
        for (topic, writer) in self.trust.discovered(found) {
            self.tell_foreign(topic, writer);
        }
        self.publish_trust(sh);
    }

    fn publish_trust(&self, sh: &Shared) {
        sh.foreign_present
            .store(self.trust.foreign_present(), Ordering::Relaxed);
        sh.foreign_writers
            .store(self.trust.foreign_writers, Ordering::Relaxed);
    }

    fn tell_foreign(&self, topic: usize, writer: GUID) {
        let pinned = match self.trust.pinned(topic) {
            Some(p) => format!("{p:?}"),
            None => "none yet".into(),
        };
        eprintln!(
            "mac-px4: a second writer on {}: {writer:?} (pinned: {pinned}); its samples are dropped, and arming is refused while it is there",
            self.read_names[topic]
        );
    }

    fn write(&mut self, sh: &Shared, out: Outgoing) {
        let ok = match out {
            Outgoing::Motors {
                control,
                timestamp_sample,
            } => self
                .motors
                .write(
                    ActuatorMotors {
                        timestamp: stamp_us(),
                        timestamp_sample,
                        reversible_flags: 0,
                        control,
                    },
                    None,
                )
                .is_ok(),
            Outgoing::Command(mut c) => {
                c.timestamp = stamp_us();
                self.command.write(c, None).is_ok()
            }
        };
        count(sh, ok);
    }
}

fn count(sh: &Shared, ok: bool) {
    let c = if ok { &sh.sent } else { &sh.send_errors };
    c.fetch_add(1, Ordering::Relaxed);
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_arming_ack_survives_its_packing() {
        let a = ArmingAck {
            seq: u32::MAX,
            command: VEHICLE_CMD_COMPONENT_ARM_DISARM,
            result: 4,
        };
        assert_eq!(ArmingAck::unpack(a.pack()), a);
        assert_eq!(ArmingAck::unpack(0).seq, 0);
    }
}
