"""mac-adapter against an independent pymavlink vehicle (peer.py) on 127.0.0.1: a clean flight,
then the defects a real link shows. Each test is bounded in time."""

import multiprocessing
import os
import signal
import threading
import time

from harness import adapter, adapter_bin, free_port  # noqa: F401 (fixtures)
from peer import HOVER_PWM, Vehicle, from_euler, mav

ARM_DISARM = mav.MAV_CMD_COMPONENT_ARM_DISARM


def start(adapter, altitude=0.45, **kw):
    port = free_port()
    v = Vehicle(port, altitude=altitude)
    a = adapter(v.port, port, **kw)
    return v, a


def end(v, a, sig=signal.SIGTERM):
    rc = a.finish(sig)
    time.sleep(0.05)
    v.receive()  # the shutdown's commands
    return rc


def commands(v, t0, t1):
    return [(pwm, armed) for t, pwm, armed in v.commands if t0 <= t < t1]


def arm_requests(v, t0=0.0, t1=1e9, value=1.0):
    return [r for r in v.arm_requests if t0 <= r[0] < t1 and r[1] == value]


def assert_clean_shutdown(v, a, rc):
    assert rc == 0, f"exit {rc}\n{a.out}\n{a.err}"
    assert "stopped by Signal" in a.out, a.out
    pwm, armed = v.commands[-1][1:]
    assert pwm == [0.0] * 4 and not armed, v.commands[-1]
    assert v.arm_requests[-1][1] == 0.0 and not v.armed, v.arm_requests[-1]
    header, rows = a.rows()
    mode = header.index("mode")
    assert [r[mode] for r in rows[-2:]] == [5.0, 5.0], "the final zero/disarm rows are missing"


def test_clean_lockstep_hover_and_shutdown(adapter):
    v, a = start(adapter)
    v.lockstep(3.0, events={2.0: lambda v: a.signal()}, stop_when=a.exited)
    rc = end(v, a)
    assert_clean_shutdown(v, a, rc)
    assert a.count("failsafes") == 0
    # Frames: the core's (−0.5, −0.5, 0.45) z-up is NED (−0.5, +0.5, −0.45) here.
    x, y, z = v.body.p
    assert abs(x + 0.5) < 0.02 and abs(y - 0.5) < 0.02 and abs(z + 0.45) < 0.02, v.body.p
    assert len(arm_requests(v)) == 1


def _flood(port, seconds, out):
    import socket as s

    from peer import mav as m

    # On a real link the flood comes over the wire; here it shares this machine's two cores with
    # the Python vehicle, below its priority.
    os.nice(10)

    junk = s.socket(s.AF_INET, s.SOCK_DGRAM)
    other = s.socket(s.AF_INET, s.SOCK_DGRAM)
    hb = m.MAVLink_heartbeat_message(m.MAV_TYPE_QUADROTOR, 0, 0, 0, 0, 3).pack(m.MAVLink(None, 1, 1))
    garbage = foreign = 0
    t0 = time.monotonic()
    ms = 0
    while time.monotonic() - t0 < seconds:
        for i in range(50):  # 50k/s
            junk.sendto(bytes([0xFD, i % 40, 0, garbage % 251, 1, 1, 0, 0, 0, 0, 0, 0]), ("127.0.0.1", port))
            garbage += 1
        for _ in range(5):  # 5k/s valid heartbeats from a foreign port
            other.sendto(hb, ("127.0.0.1", port))
            foreign += 1
        ms += 1
        time.sleep(max(0.0, t0 + ms * 1e-3 - time.monotonic()))
    out.put((garbage, foreign))


def kernel_drops(port):
    """Datagrams the kernel dropped at the loopback UDP socket on `port` (/proc/net/udp's last
    column: a full receive buffer)."""
    local = f"0100007F:{port:04X}"
    with open("/proc/net/udp") as f:
        for line in f.readlines()[1:]:
            fields = line.split()
            if fields[1] == local:
                return int(fields[-1])
    return 0


def test_flood_and_foreign_heartbeats_leave_every_sample_to_the_adapter(adapter):
    # Lockstep at the default staleness limit: the flight is the vehicle's clock, not the
    # machine's, so the flood must not cost the adapter a single sample (no failsafe), and
    # every flood datagram is read and counted or is one the kernel dropped (its own count).
    v, a = start(adapter, extra="[safety]\narm_after_healthy_s = 0.05\n")
    q = multiprocessing.Queue()
    flood = multiprocessing.Process(target=_flood, args=(a.port, 1.5, q))
    drops = []

    def flood_then_stop():
        flood.join(10)
        time.sleep(0.3)  # the adapter reads what is left
        drops.append(kernel_drops(a.port))
        a.signal()

    stopper = threading.Thread(target=flood_then_stop)
    v.lockstep(120.0, events={1.0: lambda v: (flood.start(), stopper.start())}, stop_when=a.exited,
               wall_limit=90.0)
    garbage, foreign = q.get(timeout=10)
    stopper.join(5)
    rc = end(v, a)
    assert_clean_shutdown(v, a, rc)
    assert garbage > 1000 and foreign > 100, (garbage, foreign)
    corrupt, seen = a.count("corrupt"), a.count("foreign")
    assert corrupt <= garbage and seen <= foreign, a.out
    assert corrupt + seen + drops[0] >= garbage + foreign, (a.out, drops)
    assert a.count("failsafes") == 0, a.out
    header, rows = a.rows()
    fresh = header.index("fresh")
    assert all(r[fresh] == 1.0 for r in rows[:-2]), "a period went without its sample"
    during = [p for t, p, _ in v.trace if t >= 1.0]
    assert during and all(abs(p[2] + 0.45) < 0.05 for p in during), "altitude lost in the flood"


def test_foreign_heartbeats_and_odometry_do_not_touch_the_motors(adapter):
    v, a = start(adapter)
    camera = mav.MAVLink(None, srcSystem=1, srcComponent=100)
    gcs = mav.MAVLink(None, srcSystem=255, srcComponent=190)

    def noise(v):
        v.heartbeat(armed=False, mavlink=camera)
        v.heartbeat(armed=False, mavlink=gcs)
        nan = float("nan")
        v.send(camera.odometry_encode(v.time_usec, 1, 12, 5.0, 5.0, -5.0, [1, 0, 0, 0], 0, 0, 0, 0, 0, 0, [nan] * 21, [nan] * 21, 0, 0), camera)

    events = {1.0 + 0.01 * i: noise for i in range(100)}
    events[2.5] = lambda v: a.signal()
    v.lockstep(3.0, events=events, stop_when=a.exited)
    rc = end(v, a)
    assert_clean_shutdown(v, a, rc)
    flying = commands(v, 1.0, 2.4)
    assert flying and all(armed and min(pwm) > 0.01 for pwm, armed in flying), "motors cut by a foreign heartbeat"
    assert len(arm_requests(v)) == 1, v.arm_requests
    assert abs(v.altitude() - 0.45) < 0.03
    assert a.count("wrong-ids") >= 300, a.out


def test_a_vehicle_disarm_holds_the_motors_until_the_operator_rearms(adapter):
    v, a = start(adapter)

    def disarm(v):
        v.armed = False
        v.heartbeat()

    events = {1.0: disarm, 2.0: lambda v: a.signal(signal.SIGUSR1), 3.0: lambda v: a.signal()}
    v.lockstep(4.0, events=events, stop_when=a.exited)
    rc = end(v, a)
    assert_clean_shutdown(v, a, rc)
    assert arm_requests(v, 1.0, 2.0) == [], "re-armed without the operator"
    assert all(not armed for _, armed in commands(v, 1.01, 2.0))
    # SIGUSR1: the arming sequence again (0.5 s of healthy stream first), then flying.
    assert arm_requests(v, 2.4, 2.6), v.arm_requests
    assert any(armed for _, armed in commands(v, 2.6, 3.0))


def test_a_denied_arm_is_not_retried_and_says_why(adapter):
    v, a = start(adapter)
    v.deny_arm = True
    v.lockstep(2.5, events={2.0: lambda v: a.signal()}, stop_when=a.exited)
    rc = end(v, a)
    assert rc == 0, a.err
    assert len(arm_requests(v)) == 1, v.arm_requests
    assert "arm refused by the vehicle" in a.err, a.err
    assert a.count("arm refusals") == 1, a.out


def _command(v, param1, param2, target=(1, 191)):
    gcs = mav.MAVLink(None, srcSystem=255, srcComponent=190)
    v.send(gcs.command_long_encode(target[0], target[1], ARM_DISARM, 0, param1, param2, 0, 0, 0, 0, 0), gcs)


def test_a_gcs_kill_cuts_at_once_and_is_acknowledged(adapter):
    v, a = start(adapter)
    events = {1.0: lambda v: _command(v, 0.0, 21196.0), 1.5: lambda v: a.signal()}
    v.lockstep(2.0, events=events, stop_when=a.exited)
    rc = end(v, a)
    assert_clean_shutdown(v, a, rc)
    assert (ARM_DISARM, mav.MAV_RESULT_ACCEPTED) in v.acks, v.acks
    assert arm_requests(v, 1.0, 1.01, value=0.0), "no disarm sent to the vehicle"
    assert all(pwm == [0.0] * 4 for pwm, _ in commands(v, 1.002, 1.5))


def test_a_gcs_disarm_in_flight_lands_at_the_descent_rate(adapter):
    v, a = start(adapter, altitude=1.0, extra="[reference]\nz = 1.0\n")
    events = {1.0: lambda v: _command(v, 0.0, 0.0), 5.0: lambda v: a.signal()}
    v.lockstep(5.5, events=events, stop_when=a.exited)
    rc = end(v, a)
    assert_clean_shutdown(v, a, rc)
    assert (ARM_DISARM, mav.MAV_RESULT_ACCEPTED) in v.acks, v.acks
    touchdown = next(vel for t, p, vel in v.trace if t > 1.0 and -p[2] <= 0.05)
    assert touchdown[2] < 0.7, f"touchdown at {touchdown[2]} m/s"
    assert arm_requests(v, 1.0, 5.0, value=0.0), "not disarmed after landing"


def test_a_far_future_timestamp_and_a_vehicle_reboot_do_not_end_the_flight(adapter):
    v, a = start(adapter)

    def jump(offset):
        def f(v):
            v.time_offset_usec = offset

        return f

    def reboot(v):
        v.time_offset_usec = 1000 - v.time_usec  # the vehicle clock restarts near zero

    events = {1.0: jump(10**12), 1.0004: jump(0), 1.5: reboot, 2.5: lambda v: a.signal()}
    v.lockstep(3.0, events=events, stop_when=a.exited, wall_limit=30.0)
    rc = end(v, a)
    assert_clean_shutdown(v, a, rc)
    assert a.count("failsafes") == 0, a.out
    assert a.count("rejected") >= 1 and a.count("re-based") == 1, a.out
    assert all(armed for _, armed in commands(v, 1.0, 2.4))
    assert abs(v.altitude() - 0.45) < 0.03


def test_an_altitude_spike_never_drives_the_motors_to_full(adapter):
    v, a = start(adapter)

    def spike(v):
        v.fake = lambda s: {**s, "p": [s["p"][0], s["p"][1], -1e6]}

    def clear(v):
        v.fake = None

    v.lockstep(3.0, events={1.0: spike, 1.2: clear, 2.5: lambda v: a.signal()}, stop_when=a.exited)
    rc = end(v, a)
    assert_clean_shutdown(v, a, rc)
    worst = max(max(pwm) for pwm, _ in commands(v, 1.0, 2.5))
    assert worst < 2.0 * HOVER_PWM, f"PWM {worst} on a reading of z = 1e6 m"
    assert a.count("failsafes") == 1 and a.count("envelope violations") >= 1, a.out


def test_an_inverted_reading_cuts_the_motors(adapter):
    v, a = start(adapter)

    def invert(v):
        v.fake = lambda s: {**s, "q": list(from_euler(3.0, 0.0, 0.0))}

    def clear(v):
        v.fake = None

    v.lockstep(2.0, events={1.0: invert, 1.0005: clear, 1.5: lambda v: a.signal()}, stop_when=a.exited)
    rc = end(v, a)
    assert_clean_shutdown(v, a, rc)
    assert all(pwm == [0.0] * 4 for pwm, _ in commands(v, 1.001, 1.5))
    assert arm_requests(v, 1.0, 1.01, value=0.0), "no disarm after the inverted reading"


def test_sigterm_in_lockstep_always_goes_through_the_shutdown(adapter):
    for run in range(4):
        v, a = start(adapter)
        at = 0.5 + 0.13 * run
        v.lockstep(3.0, events={at: lambda v: a.signal()}, stop_when=a.exited)
        rc = end(v, a)
        assert_clean_shutdown(v, a, rc)
