"""A stand-in PX4 for the mac-px4 tests: Eclipse Cyclone DDS (its Python binding) on the wire,
speaking what PX4's uXRCE-DDS bridge speaks, and the rigid-body quadrotor of the MAVLink peer
(tests/python/adapter/peer.py: NED world, FRD body, first-order rotors; no Rust project code).

What it does of PX4's offboard logic: it switches to offboard (DO_SET_MODE 1/6) only while the
proof of life (OffboardControlMode with direct_actuator) is fresh; it arms on
COMPONENT_ARM_DISARM; ActuatorMotors drive the rotors only while armed in offboard (NaN = off),
numbered as PX4's quad "+" airframe numbers them and taken as relative thrust (THR_MDL_FAC = 0);
and its offboard-loss failsafe (COM_OF_LOSS_T = 0.5 s here) leaves offboard and, having no
position controller of its own, cuts the motors and disarms. Commands for another system id
are ignored, as PX4 does; every other command gets a VehicleCommandAck addressed to its source
(`fmu/out/vehicle_command_ack`, or `..._v1` as on PX4 main). `deny_arm` makes it refuse arming
(TEMPORARILY_REJECTED, as PX4 does when a pre-arm check fails); `foreign_ack` makes it first
answer a GCS's arm request, refused, in the same topic."""

import math
import os
import sys
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "adapter"))

# Loopback only, unicast discovery (lo has no multicast): before the first participant.
os.environ["CYCLONEDDS_URI"] = (
    "<CycloneDDS><Domain Id='any'><General><Interfaces><NetworkInterface name='lo'/></Interfaces>"
    "<AllowMulticast>false</AllowMulticast></General><Discovery><ParticipantIndex>auto</ParticipantIndex>"
    "<MaxAutoParticipantIndex>30</MaxAutoParticipantIndex><Peers><Peer address='127.0.0.1'/></Peers>"
    "</Discovery></Domain></CycloneDDS>"
)

from cyclonedds.domain import DomainParticipant  # noqa: E402
from cyclonedds.pub import DataWriter  # noqa: E402
from cyclonedds.qos import Policy, Qos  # noqa: E402
from cyclonedds.sub import DataReader  # noqa: E402
from cyclonedds.topic import Topic  # noqa: E402

import px4_types as px  # noqa: E402
from peer import Body, rotate  # noqa: E402  (the MAVLink peer's plant)

OFFBOARD_LOSS_S = 0.5
# PX4's quad "+" geometry (ROMFS airframe "quad_plus"): motor 1 right, 2 left, 3 front, 4 rear.
# The plant's rotors are aft, fore, left (port), right (starboard): rotor i is motor
# PLUS_MOTOR_OF_ROTOR[i] (0-based).
PLUS_MOTOR_OF_ROTOR = (3, 2, 1, 0)
XCDR1 = Policy.DataRepresentation(use_cdrv0_representation=True)
# PX4's bridge: writers best effort, transient local, keep last; readers best effort, volatile.
OUT_QOS = Qos(Policy.Reliability.BestEffort, Policy.Durability.TransientLocal, Policy.History.KeepLast(1), XCDR1)
IN_QOS = Qos(Policy.Reliability.BestEffort, Policy.Durability.Volatile, Policy.History.KeepLast(32), XCDR1)


def topic_name(namespace, direction, name):
    ns = f"{namespace}/" if namespace else ""
    return f"rt/{ns}fmu/{direction}/{name}"


def valid(reader, kind):
    return [m for m in reader.take(N=64) if isinstance(m, kind)]


class Endpoints:
    """PX4's side of the five topics on one domain and namespace."""

    def __init__(self, domain, namespace="", ack_version=0):
        self.dp = DomainParticipant(domain)

        def topic(direction, name, kind):
            return Topic(self.dp, topic_name(namespace, direction, name), kind)

        self.offboard = DataReader(self.dp, topic("in", "offboard_control_mode", px.OffboardControlMode), qos=IN_QOS)
        self.motors = DataReader(self.dp, topic("in", "actuator_motors", px.ActuatorMotors), qos=IN_QOS)
        self.command = DataReader(self.dp, topic("in", "vehicle_command", px.VehicleCommand), qos=IN_QOS)
        self.odometry = DataWriter(self.dp, topic("out", "vehicle_odometry", px.VehicleOdometry), qos=OUT_QOS)
        self.status = DataWriter(self.dp, topic("out", "vehicle_status_v1", px.VehicleStatus), qos=OUT_QOS)
        ack = "vehicle_command_ack" + (f"_v{ack_version}" if ack_version else "")
        self.ack = DataWriter(self.dp, topic("out", ack, px.VehicleCommandAck), qos=OUT_QOS)
        self.timesync = DataWriter(self.dp, topic("out", "timesync_status", px.TimesyncStatus), qos=OUT_QOS)


class Px4Peer:
    """The vehicle; `altitude` and `start` (core x, y) place it on its stand."""

    def __init__(self, domain, namespace="", altitude=0.45, start=(-0.5, -0.5), sysid=1, ack_version=0,
                 deny_arm=False, foreign_ack=False, round_trip_us=None):
        self.ends = Endpoints(domain, namespace, ack_version)
        # PX4's uXRCE-DDS client publishes its timesync round trip; None: this stand-in does not.
        self.round_trip_us = round_trip_us
        self.deny_arm = deny_arm
        self.foreign_ack = foreign_ack
        self.sysid = sysid
        self.body = Body((start[0], -start[1], -altitude))
        self.time_usec = 0
        self.arming_state = px.ARMING_STATE_DISARMED
        self.nav_state = px.NAV_POSCTL
        self.last_offboard = None  # vehicle time (s) of the last proof of life
        self.controls = [px.NAN] * 4
        self.running = False  # on the stand until the first armed command
        self.commands = []  # (t, command, param1, param2, target_system)
        self.foreign_commands = 0
        self.acks = []  # (t, command, result, target system, target component) as sent
        self.motor_log = []  # (t, controls[:4]) as received
        self.offboard_times = []  # vehicle time of each proof of life
        self.failsafe_at = None
        self.trace = []  # (t, NED position)
        self.last_status = -1.0

    # --- PX4's logic ------------------------------------------------------------------------
    def now(self):
        return self.time_usec * 1e-6

    def armed_offboard(self):
        return self.arming_state == px.ARMING_STATE_ARMED and self.nav_state == px.NAV_OFFBOARD

    def offboard_alive(self):
        return self.last_offboard is not None and self.now() - self.last_offboard <= OFFBOARD_LOSS_S

    def set_state(self, arming=None, nav=None):
        changed = (arming not in (None, self.arming_state)) or (nav not in (None, self.nav_state))
        self.arming_state = self.arming_state if arming is None else arming
        self.nav_state = self.nav_state if nav is None else nav
        if changed:
            self.publish_status()

    def disarm(self):
        """A vehicle-side disarm (RC switch, kill, landing detector)."""
        self.set_state(arming=px.ARMING_STATE_DISARMED)

    def handle_command(self, c):
        if c.target_system not in (0, self.sysid):
            self.foreign_commands += 1
            return
        self.commands.append((self.now(), c.command, c.param1, c.param2, c.target_system))
        result = px.RESULT_ACCEPTED
        if c.command == px.CMD_DO_SET_MODE and c.param1 == 1.0 and c.param2 == 6.0:
            if self.offboard_alive():
                self.set_state(nav=px.NAV_OFFBOARD)
            else:
                result = px.RESULT_TEMPORARILY_REJECTED
        elif c.command == px.CMD_ARM_DISARM:
            if c.param1 > 0.5:
                if self.deny_arm:
                    result = px.RESULT_TEMPORARILY_REJECTED
                else:
                    self.set_state(arming=px.ARMING_STATE_ARMED)
            else:
                self.set_state(arming=px.ARMING_STATE_DISARMED)
            if self.foreign_ack:
                # A GCS (255/190) asked to arm too and was refused: not the adapter's answer.
                self.acknowledge(c.command, px.RESULT_DENIED, 255, 190)
        self.acknowledge(c.command, result, c.source_system, c.source_component)

    def acknowledge(self, command, result, system, component):
        self.acks.append((self.now(), command, result, system, component))
        self.ends.ack.write(px.VehicleCommandAck(timestamp=self.time_usec, command=command, result=result,
                                                 target_system=system, target_component=component))

    def receive(self):
        # take() also returns invalid samples (instance-state changes): only data counts.
        for m in valid(self.ends.offboard, px.OffboardControlMode):
            if m.direct_actuator:
                self.last_offboard = self.now()
                self.offboard_times.append(self.now())
        for c in valid(self.ends.command, px.VehicleCommand):
            self.handle_command(c)
        stamps = []
        for m in valid(self.ends.motors, px.ActuatorMotors):
            self.controls = list(m.control[:4])
            self.motor_log.append((self.now(), self.controls))
            stamps.append(m.timestamp_sample)
        return stamps

    def failsafe(self):
        if self.armed_offboard() and not self.offboard_alive():
            self.failsafe_at = self.now()
            self.set_state(arming=px.ARMING_STATE_DISARMED, nav=px.NAV_AUTO_LAND)

    # --- wire out ---------------------------------------------------------------------------
    def publish_status(self):
        self.ends.status.write(
            px.VehicleStatus(
                timestamp=self.time_usec, arming_state=self.arming_state, nav_state=self.nav_state,
                nav_state_user_intention=self.nav_state, system_id=self.sysid, component_id=1,
                vehicle_type=1, pre_flight_checks_pass=True,
            )
        )
        self.last_status = self.now()

    def publish_timesync(self):
        if self.round_trip_us is not None:
            self.ends.timesync.write(px.TimesyncStatus(timestamp=self.time_usec, source_protocol=2,
                                                       round_trip_time=self.round_trip_us))

    def publish_odometry(self, time_usec=None):
        t = self.time_usec if time_usec is None else time_usec
        b = self.body
        v_frd = rotate((b.q[0], -b.q[1], -b.q[2], -b.q[3]), b.v)
        self.ends.odometry.write(
            px.VehicleOdometry(
                timestamp=t, timestamp_sample=t, pose_frame=px.POSE_FRAME_NED,
                position=list(b.p), q=list(b.q), velocity_frame=px.VELOCITY_FRAME_BODY_FRD,
                velocity=list(v_frd), angular_velocity=list(b.w),
                position_variance=[0.0] * 3, orientation_variance=[0.0] * 3, velocity_variance=[0.0] * 3,
            )
        )

    # --- physics ----------------------------------------------------------------------------
    def advance(self, dt):
        on = self.armed_offboard()
        motors = [0.0 if math.isnan(c) else min(max(c, 0.0), 1.0) for c in self.controls]
        u = [motors[i] for i in PLUS_MOTOR_OF_ROTOR] if on else [0.0] * 4
        self.running |= on and any(c > 0.0 for c in u)
        if self.running:
            for _ in range(2):
                self.body.step(u, dt / 2)
        self.time_usec += int(round(dt * 1e6))
        self.trace.append((self.now(), list(self.body.p)))

    def altitude(self):
        return -self.body.p[2]

    def realtime(self, seconds, dt=1e-3, events=None, stop_when=lambda: False, status_period=0.2):
        """Fixed-rate odometry on the monotonic clock; the latest motor command is held. `events`
        maps vehicle time (s) to a callable run once when it is reached."""
        events = dict(events or {})
        t0 = time.monotonic()
        k = 0
        while k * dt < seconds and not stop_when():
            k += 1
            delay = t0 + k * dt - time.monotonic()
            if delay > 0:
                time.sleep(delay)
            now = self.now()
            for at in sorted(a for a in events if a <= now):
                events.pop(at)(self)
            self.receive()
            self.failsafe()
            self.advance(dt)
            self.publish_odometry()
            self.publish_timesync()
            if self.now() - self.last_status >= status_period:
                self.publish_status()

    def lockstep(self, seconds, dt=5e-4, events=None, stop_when=lambda: False, wall_limit=60.0, status_period=0.2):
        """One odometry sample, then wait for the ActuatorMotors that answers it (its
        timestamp_sample; the sample is re-sent after 20 ms: DDS is best effort here)."""
        events = dict(events or {})
        end = self.time_usec + int(seconds * 1e6)
        wall0 = time.monotonic()
        while self.time_usec < end and not stop_when():
            assert time.monotonic() - wall0 < wall_limit, "lockstep run took too long"
            now = self.now()
            for at in sorted(a for a in events if a <= now):
                events.pop(at)(self)
            if now - self.last_status >= status_period:
                self.publish_status()
            want = self.time_usec
            self.publish_timesync()
            self.publish_odometry()
            sent = time.monotonic()
            while True:
                if want in self.receive() or stop_when():
                    break
                if time.monotonic() - sent > 0.02:
                    self.publish_odometry(want)
                    sent = time.monotonic()
                    assert time.monotonic() - wall0 < wall_limit, "adapter stopped answering"
                time.sleep(0.00005)
            self.failsafe()
            self.advance(dt)
