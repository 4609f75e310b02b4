"""mac-px4 (rustdds) against a stand-in PX4 written with Cyclone DDS (px4_peer.py) on loopback:
a step flown over DDS, the vehicle's offboard-loss failsafe when the adapter dies, a vehicle-side
disarm or mode switch, and traffic of another domain or namespace. Each test is bounded in time."""

import itertools
import os
import re
import signal
import time

import pytest

import px4_types as px
from px4_peer import Endpoints, Px4Peer
from harness import Child, cargo_binary  # noqa: E402  (tests/python/adapter, on the path via px4_peer)

# A domain per test (a foreign one beside it): tests never hear each other's participants.
_domains = itertools.count(20 + 2 * (os.getpid() % 50), 2)


@pytest.fixture(scope="session")
def px4_bin():
    return cargo_binary("vehicle-px4", "mac-px4", "MAC_PX4_BIN")


class Adapter(Child):
    """mac-px4 as a child process, configured for one test."""

    def __init__(self, binary, tmp, domain, mode, reference=(-0.5, -0.5, 0.45), max_run_s=30.0, extra="",
                 layout="px4_quad_plus", safety="", controller=""):
        config = os.path.join(tmp, "px4.toml")
        x, y, z = reference
        # The stand-in publishes odometry at 1 kHz in real time (a Python peer cannot hold
        # 2 kHz on a loaded machine), so the controller runs at that rate with the gains
        # designed for it; the adapter refuses to arm a 2 kHz controller on 1 kHz state.
        rate = 'sample_period = 0.001\ndesign = "discrete"\n' if mode == "realtime" else ""
        with open(config, "w") as f:
            f.write(
                f"""[controller]
reference = "inputs"
{rate}{controller}[reference]
x = {x}
y = {y}
z = {z}
[loop]
mode = "{mode}"
max_run_s = {max_run_s}
[realtime]
fifo_priority = 0
lock_memory = false
[safety]
stale_after_periods = 1000
{safety}[px4]
domain_id = {domain}
layout = "{layout}"
only_networks = ["127.0.0.1"]
{extra}
"""
            )
        super().__init__(binary, config)


@pytest.fixture
def fly(px4_bin, tmp_path):
    started = []

    def start(mode="realtime", start=(-0.5, -0.5), peer=None, **kw):
        domain = next(_domains)
        v = Px4Peer(domain, start=start, **(peer or {}))
        a = Adapter(px4_bin, str(tmp_path), domain, mode, **kw)
        started.append(a)
        return v, a, domain

    yield start
    for a in started:
        if not a.exited():
            a.proc.kill()
            a.proc.wait()


def finite(c):
    return all(x == x for x in c)


def motors(v, t0, t1=1e9):
    return [c for t, c in v.motor_log if t0 <= t < t1]


def arm_commands(v, value, t0=0.0):
    return [c for c in v.commands if c[1] == px.CMD_ARM_DISARM and c[2] == value and c[0] >= t0]


def assert_clean_shutdown(v, a, rc):
    assert rc == 0, f"exit {rc}\n{a.out}\n{a.err}"
    assert "stopped by Signal" in a.out, a.out
    time.sleep(0.05)
    v.receive()  # the shutdown's messages
    assert not finite(v.motor_log[-1][1]), f"last motors not NaN (off): {v.motor_log[-1]}"
    assert v.commands[-1][1:3] == (px.CMD_ARM_DISARM, 0.0), v.commands[-1]
    assert v.arming_state == px.ARMING_STATE_DISARMED


def test_a_step_flies_over_dds_in_lockstep(fly):
    # 0.3 m forward and 0.15 m up from the stand; lockstep: state at 2 kHz whatever the load.
    # The acks come as from PX4 main (`vehicle_command_ack_v1`), each arm answered first by a
    # refusal addressed to a GCS, which is not the adapter's.
    peer = {"ack_version": 1, "foreign_ack": True}
    v, a, _ = fly("lockstep", start=(-0.2, -0.5), reference=(-0.5, -0.5, 0.6), peer=peer)
    v.lockstep(6.0, events={5.5: lambda v: a.signal()}, stop_when=a.exited, wall_limit=60.0)
    rc = a.finish()
    assert_clean_shutdown(v, a, rc)
    assert a.count("failsafes") == 0, a.out
    # Offboard before arming, both once: PX4 arms in offboard only after the mode switch.
    kinds = [c[1] for c in v.commands]
    assert kinds[:2] == [px.CMD_DO_SET_MODE, px.CMD_ARM_DISARM], v.commands
    assert len(arm_commands(v, 1.0)) == 1, v.commands
    assert a.count("arm refusals") == 0 and a.count("wrong-ids") >= 1, a.out
    flying = motors(v, 1.0, 5.4)
    assert flying and all(finite(c) and all(0.0 < x < 1.0 for x in c) for c in flying)
    # The core's (−0.5, −0.5, 0.6) z-up is NED (−0.5, +0.5, −0.6).
    x, y, z = [p for t, p in v.trace if t >= 5.4][0]
    assert abs(x + 0.5) < 0.02 and abs(y - 0.5) < 0.01, (x, y)
    assert abs(-z - 0.6) < 0.05, z
    # It moved: 0.3 m in x, 0.1 m or more in z.
    x1, _, z1 = [p for t, p in v.trace if t >= 1.0][0]
    assert x1 > -0.3 and -z1 < 0.5, (x1, z1)


def test_auto_designs_for_px4s_own_timesync_round_trip(fly):
    # The stand-in's timesync_status says 1.5 ms: three samples at 2 kHz (lockstep); the paper's
    # gains do not stand that, the discrete design does.
    peer = {"round_trip_us": 1500}
    v, a, _ = fly("lockstep", peer=peer, safety="arm_after_healthy_s = 0.5\n",
                  controller='command_delay = "auto"\ndesign = "discrete"\n')
    v.lockstep(3.0, events={2.5: lambda v: a.signal()}, stop_when=a.exited, wall_limit=60.0)
    rc = a.finish()
    assert_clean_shutdown(v, a, rc)
    assert "round trip: before arming 1.5 ms designed for 3 samples" in a.out, a.out
    assert a.count("failsafes") == 0, a.out


def test_auto_without_px4s_timesync_refuses_to_arm(fly):
    v, a, _ = fly("lockstep", controller='command_delay = "auto"\n')
    v.lockstep(2.0, stop_when=a.exited, wall_limit=60.0)
    rc = a.finish()
    assert rc != 0 and "arming refused" in a.err, (rc, a.err)
    assert "round-trip" in a.err, a.err
    assert not arm_commands(v, 1.0), v.commands


def test_a_refused_arm_is_not_retried_and_the_adapter_says_why(fly):
    # PX4 refuses to arm (a pre-arm check failed): TEMPORARILY_REJECTED in vehicle_command_ack.
    v, a, _ = fly("lockstep", peer={"deny_arm": True})
    v.lockstep(3.0, events={2.5: lambda v: a.signal()}, stop_when=a.exited, wall_limit=60.0)
    rc = a.finish()
    assert rc == 0, a.err
    assert a.count("arm refusals") == 1, a.out
    # Told on stderr although no flight log was asked for.
    assert re.search(r"^mac-px4: t = [0-9.]+ s: arm refused by the vehicle", a.err, re.M), a.err
    # One arm request, then the disarm that holds the motors; never armed, motors never on.
    assert len(arm_commands(v, 1.0)) == 1, v.commands
    assert arm_commands(v, 0.0), v.commands
    assert v.arming_state == px.ARMING_STATE_DISARMED
    assert not any(finite(c) for _, c in v.motor_log), "motors commanded on a refused arm"


def test_the_paper_motor_numbering_on_a_quad_plus_airframe_does_not_fly(fly):
    # The stand-in is a quad "+" airframe. Told "paper", the adapter puts the pitch pair's
    # commands on the roll pair and reverses yaw: the vehicle tips over and the envelope's
    # failsafe stops it. The step test above flies only because the layout is right.
    v, a, _ = fly("lockstep", layout="paper", start=(-0.2, -0.5), reference=(-0.5, -0.5, 0.6))
    v.lockstep(4.0, events={3.5: lambda v: a.signal()}, stop_when=a.exited, wall_limit=60.0)
    a.finish()
    assert a.count("failsafes") >= 1, a.out
    assert a.count("envelope violations") >= 1, a.out


def test_the_vehicle_failsafe_cuts_the_motors_when_the_adapter_is_killed(fly):
    v, a, _ = fly()
    v.realtime(4.0, events={2.0: lambda v: a.signal(signal.SIGKILL)})
    a.finish()
    assert v.failsafe_at is not None, "no offboard-loss failsafe"
    # The proof of life came until the kill, then stopped; 0.5 s later the vehicle acted.
    last = max(t for t in v.offboard_times if t < v.failsafe_at)
    assert 1.8 <= last <= 2.1, v.offboard_times[-5:]
    assert 0.5 < v.failsafe_at - last <= 0.6, (last, v.failsafe_at)
    assert not [t for t in v.offboard_times if t > v.failsafe_at]
    # Flying until the kill, and nothing from the adapter said stop: its last motors were thrust.
    assert motors(v, 1.0, 1.9) and all(finite(c) for c in motors(v, 1.0, 1.9))
    assert finite(v.motor_log[-1][1]), "the adapter was killed; it cannot have sent motors-off"
    assert not v.armed_offboard()
    assert max(v.body.t) < 0.05, v.body.t  # rotor thrust (N) has decayed


@pytest.mark.parametrize("by", ["disarm", "mode switch"])
def test_a_vehicle_side_disarm_or_mode_switch_stops_the_adapters_motors(fly, by):
    v, a, _ = fly()

    def act(v):
        if by == "disarm":
            v.disarm()
        else:
            v.set_state(nav=px.NAV_POSCTL)

    v.realtime(3.5, events={2.0: act, 3.0: lambda v: a.signal()}, stop_when=a.exited)
    rc = a.finish()
    assert rc == 0, a.err
    assert all(finite(c) for c in motors(v, 1.0, 2.0)), "not flying before"
    after = motors(v, 2.1)
    assert after and not any(finite(c) for c in after), "motors commanded after the vehicle stopped them"
    assert a.count("vehicle disarms") == 1, a.out
    # No new arming or mode switch: that is the operator's call (SIGUSR1).
    assert not arm_commands(v, 1.0, 2.0)
    assert not [c for c in v.commands if c[1] == px.CMD_DO_SET_MODE and c[0] >= 2.0]


def test_another_domain_or_namespace_does_not_reach_the_adapter(fly):
    v, a, domain = fly()
    # Wild state and a disarmed status from a vehicle on the next domain and one in "uav9".
    ghosts = [Endpoints(domain + 1), Endpoints(domain, "uav9")]
    wild = px.VehicleOdometry(
        timestamp_sample=1, pose_frame=px.POSE_FRAME_NED, position=[5.0, 5.0, -5.0],
        q=[0.7071, 0.7071, 0.0, 0.0], velocity_frame=px.VELOCITY_FRAME_BODY_FRD,
        velocity=[3.0, 0.0, 0.0], angular_velocity=[5.0, 0.0, 0.0],
    )

    def noise(v):
        for g in ghosts:
            wild.timestamp_sample += 1000
            wild.timestamp = wild.timestamp_sample
            g.odometry.write(wild)
            g.status.write(px.VehicleStatus(arming_state=px.ARMING_STATE_DISARMED, nav_state=px.NAV_POSCTL))

    events = {0.2 + 0.01 * i: noise for i in range(300)}
    events[3.5] = lambda v: a.signal()
    v.realtime(4.0, events=events, stop_when=a.exited)
    rc = a.finish()
    assert_clean_shutdown(v, a, rc)
    for name in ["failsafes", "vehicle disarms", "envelope violations"]:
        assert a.count(name) == 0, a.out
    during = [p for t, p in v.trace if 1.0 <= t <= 3.4]
    assert during and all(abs(p[2] + 0.45) < 0.05 for p in during), "the hover was disturbed"
    assert motors(v, 1.0, 3.4) and all(finite(c) for c in motors(v, 1.0, 3.4))
    # And nothing of the adapter's reached the ghosts.
    for g in ghosts:
        assert not g.motors.take(N=64) and not g.command.take(N=64) and not g.offboard.take(N=64)


def test_the_stand_ins_messages_have_pxs_cdr_layout():
    # Sizes and offsets worked out by hand from the .msg files (CDR: each primitive aligned to
    # its size, after the 4-byte encapsulation header), as the Rust side's msgs.rs tests do.
    def body(m):
        b = m.serialize(use_version_2=False)
        assert b[:2] == b"\x00\x01", "not XCDR1 little endian"
        return b[4:]

    assert len(body(px.OffboardControlMode())) == 15
    assert len(body(px.ActuatorMotors())) == 68
    assert len(body(px.VehicleCommand())) == 56
    assert len(body(px.VehicleOdometry())) == 114
    s = body(px.VehicleStatus(arming_state=2, nav_state_timestamp=77, nav_state=14))
    assert (s[24], s[32], s[41]) == (2, 77, 14)
