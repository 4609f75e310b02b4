"""An independent MAVLink vehicle for the mac-adapter tests: pymavlink on the wire and its own
rigid-body quadrotor (quaternion attitude, NED world, FRD body, first-order rotors), no project
code. It speaks what a PX4/ArduPilot-style HIL vehicle speaks: ODOMETRY out, HIL_ACTUATOR_CONTROLS
in, HEARTBEAT both ways, COMMAND_LONG arm/disarm answered by COMMAND_ACK, TIMESYNC answered at
once with the vehicle's clock.

Rotor layout (the paper's): T1 − T2 pitches the nose down (about −y FRD), T3 − T4 rolls right
(about +x FRD), (T1 + T2) − (T3 + T4) yaws left (about −z FRD)."""

import math
import os
import socket
import time

os.environ.setdefault("MAVLINK20", "1")
from pymavlink.dialects.v20 import common as mav  # noqa: E402

M, G, K, W, L, K_YAW = 1.4, 9.81, 120.0, 15.0, 0.2, 4.0
J = (0.03, 0.03, 0.04)  # roll, pitch, yaw inertia (kg m²)
ARMED = mav.MAV_MODE_FLAG_SAFETY_ARMED
HOVER_PWM = M * G / (4 * K)


def qmul(a, b):
    aw, ax, ay, az = a
    bw, bx, by, bz = b
    return (
        aw * bw - ax * bx - ay * by - az * bz,
        aw * bx + ax * bw + ay * bz - az * by,
        aw * by - ax * bz + ay * bw + az * bx,
        aw * bz + ax * by - ay * bx + az * bw,
    )


def rotate(q, v):
    """Body → world."""
    w, x, y, z = qmul(qmul(q, (0.0, *v)), (q[0], -q[1], -q[2], -q[3]))
    return (x, y, z)


def from_euler(roll, pitch, yaw):
    cr, sr = math.cos(roll / 2), math.sin(roll / 2)
    cp, sp = math.cos(pitch / 2), math.sin(pitch / 2)
    cy, sy = math.cos(yaw / 2), math.sin(yaw / 2)
    return (
        cr * cp * cy + sr * sp * sy,
        sr * cp * cy - cr * sp * sy,
        cr * sp * cy + sr * cp * sy,
        cr * cp * sy - sr * sp * cy,
    )


class Body:
    """Rigid body in NED with rotors and a flat ground at z = 0; starts at `pos` (NED, m) with
    hover thrust."""

    def __init__(self, pos):
        self.p = list(pos)
        self.v = [0.0, 0.0, 0.0]
        self.q = (1.0, 0.0, 0.0, 0.0)
        self.w = [0.0, 0.0, 0.0]
        self.t = [M * G / 4] * 4

    def step(self, u, dt):
        t1, t2, t3, t4 = self.t
        a = rotate(self.q, (0.0, 0.0, -(t1 + t2 + t3 + t4) / M))
        for i in range(3):
            self.v[i] += dt * (a[i] + (G if i == 2 else 0.0))
            self.p[i] += dt * self.v[i]
        tau = (L * (t3 - t4), -L * (t1 - t2), -K_YAW * (t1 + t2 - t3 - t4))
        wx, wy, wz = self.w
        jw = (J[0] * wx, J[1] * wy, J[2] * wz)
        gyro = (wy * jw[2] - wz * jw[1], wz * jw[0] - wx * jw[2], wx * jw[1] - wy * jw[0])
        self.w = [self.w[i] + dt * (tau[i] - gyro[i]) / J[i] for i in range(3)]
        dq = qmul(self.q, (0.0, *self.w))
        q = [self.q[i] + 0.5 * dt * dq[i] for i in range(4)]
        n = math.sqrt(sum(c * c for c in q))
        self.q = tuple(c / n for c in q)
        self.t = [ti + dt * W * (K * ui - ti) for ti, ui in zip(self.t, u)]
        # The ground (NED z = 0) stops the fall; resting on it, the body does not turn.
        if self.p[2] >= 0.0:
            self.p[2] = 0.0
            if self.v[2] > 0.0:
                self.v = [0.0, 0.0, 0.0]
            if sum(self.t) < M * G:
                self.w = [0.0, 0.0, 0.0]


class Vehicle:
    """The vehicle end of the link, on 127.0.0.1. `adapter` is the adapter's address (the
    vehicle sends to it first); the adapter learns nothing else about it."""

    def __init__(self, adapter_port, altitude=0.45, sysid=1, compid=1):
        self.sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        self.sock.bind(("127.0.0.1", 0))
        self.sock.setblocking(False)
        self.port = self.sock.getsockname()[1]
        self.adapter = ("127.0.0.1", adapter_port)
        self.mav = mav.MAVLink(None, srcSystem=sysid, srcComponent=compid)
        self.rx = mav.MAVLink(None)
        self.rx.robust_parsing = True
        self.body = Body((-0.5, 0.5, -altitude))  # core (−0.5, −0.5, z) in NED
        self.armed = False
        self.time_usec = 0
        self.time_offset_usec = 0
        self.reset_counter = 0
        self.pwm = [0.0] * 4
        self.cmd_armed = False
        self.answered = None
        self.arm_requests = []  # (vehicle time s, param1, confirmation)
        self.acks = []  # COMMAND_ACK received: (command, result)
        self.commands = []  # (vehicle time s, pwm, armed flag)
        self.last_heartbeat = -1.0
        self.fake = None  # function(state dict) -> state dict, for wrong readings
        self.running = False  # on the stand until the first armed command
        self.deny_arm = False  # answer arm requests with MAV_RESULT_DENIED
        self.answer_timesync = True
        self.trace = []  # (vehicle time s, NED position, NED velocity) after each step

    # --- wire -------------------------------------------------------------------------------
    def send(self, msg, mavlink=None):
        self.sock.sendto(msg.pack(mavlink or self.mav), self.adapter)

    def heartbeat(self, armed=None, mavlink=None):
        armed = self.armed if armed is None else armed
        self.send(
            mav.MAVLink_heartbeat_message(
                mav.MAV_TYPE_QUADROTOR, mav.MAV_AUTOPILOT_GENERIC, ARMED if armed else 0, 0,
                mav.MAV_STATE_ACTIVE if armed else mav.MAV_STATE_STANDBY, 3,
            ),
            mavlink,
        )

    def state(self):
        b = self.body
        v_frd = rotate((b.q[0], -b.q[1], -b.q[2], -b.q[3]), b.v)
        return {"p": list(b.p), "q": list(b.q), "v": list(v_frd), "w": list(b.w)}

    def send_sample(self, time_usec=None):
        s = self.state()
        if self.fake:
            s = self.fake(s)
        t = self.time_usec + self.time_offset_usec if time_usec is None else time_usec
        nan = float("nan")
        self.send(
            self.mav.odometry_encode(
                t, mav.MAV_FRAME_LOCAL_NED, mav.MAV_FRAME_BODY_FRD, *s["p"], s["q"], *s["v"], *s["w"],
                [nan] + [0.0] * 20, [nan] + [0.0] * 20, self.reset_counter, 0,
            )
        )
        return t

    def receive(self):
        """Handles everything that arrived; returns the time_usec of each actuator message."""
        stamps = []
        while True:
            try:
                data = self.sock.recv(2048)
            except BlockingIOError:
                return stamps
            for m in self.rx.parse_buffer(data) or []:
                kind = m.get_type()
                if kind == "HIL_ACTUATOR_CONTROLS":
                    self.pwm = list(m.controls[:4])
                    self.cmd_armed = bool(m.mode & ARMED)
                    self.commands.append((self.time_usec * 1e-6, self.pwm, self.cmd_armed))
                    stamps.append(m.time_usec)
                elif kind == "COMMAND_LONG" and m.command == mav.MAV_CMD_COMPONENT_ARM_DISARM:
                    self.arm_requests.append((self.time_usec * 1e-6, m.param1, m.confirmation))
                    if m.param1 > 0.5 and self.deny_arm:
                        self.send(self.mav.command_ack_encode(m.command, mav.MAV_RESULT_DENIED))
                        continue
                    self.armed = m.param1 > 0.5
                    self.send(self.mav.command_ack_encode(m.command, mav.MAV_RESULT_ACCEPTED))
                    self.heartbeat()
                elif kind == "COMMAND_ACK":
                    self.acks.append((m.command, m.result))
                elif kind == "TIMESYNC" and m.tc1 == 0 and self.answer_timesync:
                    # As PX4 and ArduPilot answer: tc1 is our clock (ns), ts1 theirs, echoed.
                    self.send(self.mav.timesync_encode(max(1, self.time_usec * 1000), m.ts1))

    # --- physics ----------------------------------------------------------------------------
    def advance(self, dt):
        on = self.armed and self.cmd_armed
        self.running |= on
        u = self.pwm if on else [0.0] * 4
        if self.running:
            for _ in range(2):
                self.body.step(u, dt / 2)
        self.time_usec += int(round(dt * 1e6))
        self.trace.append((self.time_usec * 1e-6, list(self.body.p), list(self.body.v)))

    def altitude(self):
        return -self.body.p[2]

    # --- runs -------------------------------------------------------------------------------
    def lockstep(self, seconds, dt=5e-4, events=None, stop_when=lambda: False, wall_limit=60.0):
        """One sample, then wait for the command that answers it (re-sent after 20 ms);
        `events` maps vehicle time (s) to a callable run once when it is reached. Ends after
        `seconds` of vehicle time or once `stop_when()` is true (e.g. the adapter exited)."""
        events = dict(events or {})
        end = self.time_usec + int(seconds * 1e6)
        wall0 = time.monotonic()
        while self.time_usec < end and not stop_when():
            assert time.monotonic() - wall0 < wall_limit, "lockstep run took too long"
            now = self.time_usec * 1e-6
            for at in sorted(k for k in events if k <= now):
                events.pop(at)(self)
            if now - self.last_heartbeat >= 1.0:
                self.heartbeat()
                self.last_heartbeat = now
            want = self.send_sample()
            sent = time.monotonic()
            while True:
                if want in self.receive() or stop_when():
                    break
                if time.monotonic() - sent > 0.02:
                    self.send_sample(want)
                    sent = time.monotonic()
                    assert time.monotonic() - wall0 < wall_limit, "adapter stopped answering"
                time.sleep(0.00005)
            self.advance(dt)

    def realtime(self, seconds, dt=1e-3, events=None, stop_when=lambda: False):
        """Fixed-rate samples on the monotonic clock; the latest command is held."""
        events = dict(events or {})
        t0 = time.monotonic()
        k = 0
        while k * dt < seconds and not stop_when():
            k += 1
            delay = t0 + k * dt - time.monotonic()
            if delay > 0:
                time.sleep(delay)
            now = self.time_usec * 1e-6
            for at in sorted(k2 for k2 in events if k2 <= now):
                events.pop(at)(self)
            self.receive()
            self.advance(dt)
            self.send_sample()
            if now - self.last_heartbeat >= 1.0:
                self.heartbeat()
                self.last_heartbeat = now
