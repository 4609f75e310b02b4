"""mac-px4's trust boundary against a second Cyclone DDS participant on the vehicle's own domain
and namespace, publishing on the topics the adapter reads (`vehicle_status`, `vehicle_odometry`,
the command ack), as a stray `ros2 topic pub` or `ros2 bag play` would. Each test is bounded in
time."""

import signal

import pytest

import px4_types as px
from px4_peer import Endpoints, Px4Peer
from test_px4 import Adapter, _domains, arm_commands, assert_clean_shutdown, finite, motors, px4_bin  # noqa: F401

WILD = dict(
    pose_frame=px.POSE_FRAME_NED, position=[5.0, 5.0, -5.0], q=[0.7071, 0.7071, 0.0, 0.0],
    velocity_frame=px.VELOCITY_FRAME_BODY_FRD, velocity=[3.0, 0.0, 0.0], angular_velocity=[5.0, 0.0, 0.0],
)


class Intruder:
    """A second participant with PX4's writers on the same topics."""

    def __init__(self, domain):
        self.ends = Endpoints(domain)
        self.stamp = 10**9

    def leave(self):
        """Deletes the participant and its entities (children first), as a process exit would."""
        e = self.ends
        for entity in (e.offboard, e.motors, e.command, e.odometry, e.status, e.ack, e.dp):
            entity.__del__()

    def publish(self, v=None):
        """A "disarmed, position mode" status, a wild odometry and a refused arm ack addressed to
        the adapter (1/191)."""
        self.stamp += 1000
        self.ends.status.write(px.VehicleStatus(timestamp=self.stamp, arming_state=px.ARMING_STATE_DISARMED,
                                                nav_state=px.NAV_POSCTL, system_id=1, component_id=1))
        self.ends.odometry.write(px.VehicleOdometry(timestamp=self.stamp, timestamp_sample=self.stamp, **WILD))
        self.ends.ack.write(px.VehicleCommandAck(timestamp=self.stamp, command=px.CMD_ARM_DISARM,
                                                 result=px.RESULT_DENIED, target_system=1, target_component=191))


@pytest.fixture
def setup(px4_bin, tmp_path):  # noqa: F811
    started = []

    def start(intruder_first=False, **kw):
        domain = next(_domains)
        v = Px4Peer(domain)
        intruder = Intruder(domain) if intruder_first else None
        a = Adapter(px4_bin, str(tmp_path), domain, "realtime", **kw)
        started.append(a)
        return v, a, domain, intruder

    yield start
    for a in started:
        if not a.exited():
            a.proc.kill()
            a.proc.wait()


def test_a_foreign_participant_in_flight_changes_no_motor_command(setup):
    v, a, domain, _ = setup()
    intruder = {}

    def join(v):
        intruder["i"] = Intruder(domain)

    def publish(v):
        intruder["i"].publish()

    # Flying from ≈ 1 s; the intruder joins at 1.5 s and publishes at 50 Hz from 2.0 to 3.0 s.
    events = {1.5: join}
    events.update({2.0 + 0.02 * i: publish for i in range(50)})
    events[3.6] = lambda v: a.signal()
    v.realtime(4.0, events=events, stop_when=a.exited)
    rc = a.finish()
    assert_clean_shutdown(v, a, rc)
    flying = motors(v, 1.2, 3.5)
    assert flying and all(finite(c) and all(0.0 < x < 1.0 for x in c) for c in flying), "motors cut or changed"
    for name in ["failsafes", "vehicle disarms", "envelope violations", "arm refusals"]:
        assert a.count(name) == 0, a.out
    during = [p for t, p in v.trace if 1.5 <= t <= 3.5]
    assert during and all(abs(p[2] + 0.45) < 0.05 for p in during), "the hover was disturbed"
    # Told about, counted, and every sample of theirs dropped.
    assert "a second writer on rt/fmu/out/vehicle_status_v1" in a.err, a.err
    assert "a second writer on rt/fmu/out/vehicle_odometry" in a.err, a.err
    assert a.count("foreign-writers") >= 2, a.out
    assert a.count("foreign") >= 50, a.out
    assert v.arming_state == px.ARMING_STATE_DISARMED  # the shutdown's disarm, nobody else's


def test_a_second_writer_after_the_vehicles_refuses_the_arm(setup):
    # The vehicle's writers are pinned first; the intruder joins at 1 s, before the arm (2 s
    # of healthy state are asked for): the arm request is refused, nothing is sent to PX4.
    v, a, domain, _ = setup(safety="arm_after_healthy_s = 2.0\n")
    intruder = {}

    def join(v):
        intruder["i"] = Intruder(domain)

    events = {1.0: join}
    events.update({1.2 + 0.05 * i: lambda v: intruder["i"].publish() for i in range(40)})
    events[3.5] = lambda v: a.signal()
    v.realtime(4.0, events=events, stop_when=a.exited)
    rc = a.finish()
    assert rc == 0, a.err
    assert not arm_commands(v, 1.0), f"arm sent with a second writer on the domain: {v.commands}"
    assert not [c for c in v.commands if c[1] == px.CMD_DO_SET_MODE], v.commands
    assert not any(finite(c) for _, c in v.motor_log), "motors commanded"
    assert a.count("arm refusals") == 1, a.out
    assert "arm refused" in a.err and "besides the vehicle's" in a.err, a.err
    assert "a second writer on rt/fmu/out/vehicle_odometry" in a.err, a.err


def test_the_adapter_refuses_to_arm_while_a_second_writer_is_there(setup):
    # Both participants are there before the adapter starts. Whichever discovery shows first,
    # the adapter never arms: with the vehicle's writers pinned the arm request is refused;
    # with both contending for a topic nothing is pinned, no state is taken, and no arm is
    # requested at all.
    v, a, _, intruder = setup(intruder_first=True)
    events = {0.1 + 0.05 * i: lambda v: intruder.publish() for i in range(40)}
    events[2.5] = lambda v: a.signal()
    v.realtime(3.0, events=events, stop_when=a.exited)
    rc = a.finish()
    assert rc == 0, a.err
    assert not arm_commands(v, 1.0), f"arm sent with a second writer on the domain: {v.commands}"
    assert not [c for c in v.commands if c[1] == px.CMD_DO_SET_MODE], v.commands
    assert not any(finite(c) for _, c in v.motor_log), "motors commanded"
    assert "a second writer on rt/fmu/out/vehicle_status_v1" in a.err, a.err
    assert v.arming_state == px.ARMING_STATE_DISARMED
    refusals = a.count("arm refusals")
    assert refusals <= 1, a.out
    if refusals:
        assert "arm refused" in a.err and "besides the vehicle's" in a.err, a.err
    assert a.count("foreign") >= 1 and a.count("foreign-writers") >= 2, a.out


def test_once_the_second_writer_is_gone_the_adapter_arms_again(setup):
    # Present from the start, gone at 1 s. If the vehicle's writers were pinned first, the arm
    # was refused and only the operator's re-arm (SIGUSR1 at 2.5 s) arms; if the two contended
    # for a topic, no state was taken until the intruder left, and the arm follows it.
    v, a, _, intruder = setup(intruder_first=True)
    events = {0.1 + 0.05 * i: lambda v: intruder.publish() for i in range(16)}
    events[1.0] = lambda v: intruder.leave()
    events[2.5] = lambda v: a.signal(signal.SIGUSR1)
    events[5.0] = lambda v: a.signal()
    v.realtime(5.5, events=events, stop_when=a.exited)
    rc = a.finish()
    assert_clean_shutdown(v, a, rc)
    arms = [c[0] for c in v.commands if c[1] == px.CMD_ARM_DISARM and c[2] == 1.0]
    assert arms and min(arms) >= 1.0, f"armed while the intruder was there: {v.commands}\n{a.err}"
    if a.count("arm refusals") == 1:
        assert min(arms) >= 2.5, f"re-armed without the operator: {v.commands}"
    flying = motors(v, 4.0, 4.9)
    assert flying and all(finite(c) for c in flying), f"not flying\n{a.err}"
