"""Who may command the motors, against the independent pymavlink vehicle (peer.py): commands
from a node that is not an operator, and MAVLink 2 signing with pymavlink's own implementation
on the other end (its signed frames must be obeyed; the adapter's must verify in pymavlink).
A GCS's or a stranger's frames come through the vehicle's socket, as a router on the vehicle
would forward them. Each test is bounded in time."""

import os
import time

from harness import adapter, adapter_bin, free_port  # noqa: F401 (fixtures)
from peer import Vehicle, mav
from test_peer import arm_requests, assert_clean_shutdown, commands, end

ARM_DISARM = mav.MAV_CMD_COMPONENT_ARM_DISARM
KILL = 21196.0


def wall_timestamp():
    """Signature timestamp now: 10 µs units since 2015-01-01."""
    return int((time.time() - 1420070400) * 1e5)


def sender(system, component, key=None):
    m = mav.MAVLink(None, srcSystem=system, srcComponent=component)
    if key is not None:
        m.signing.secret_key = key
        m.signing.link_id = 0
        m.signing.sign_outgoing = True
        m.signing.timestamp = wall_timestamp()
    return m


def command(v, who, param1, param2=0.0):
    """A COMMAND_LONG ARM_DISARM to the adapter (1/191); returns the bytes sent."""
    data = who.command_long_encode(1, 191, ARM_DISARM, 0, param1, param2, 0, 0, 0, 0, 0).pack(who)
    v.sock.sendto(data, v.adapter)
    return data


def disarm_on_the_vehicle(v):
    v.armed = False
    v.heartbeat()


def start(adapter, key=None, extra="", **kw):
    port = free_port()
    v = Vehicle(port)
    if key is not None:
        # The vehicle signs what it sends and takes only frames signed with the key.
        v.mav = sender(1, 1, key)
        v.rx.signing.secret_key = key
    a = adapter(v.port, port, extra=extra, **kw)
    return v, a


def key_file(tmp_path, key, mode=0o600):
    path = tmp_path / "signing.key"
    path.write_bytes(key)
    os.chmod(path, mode)
    return path


def signing_section(path, more=""):
    return f'[vehicle.mavlink.signing]\nkey_file = "{path}"\n{more}'


# --- operator authority, default configuration (no signing) --------------------------------


def test_a_stranger_cannot_rearm_after_a_vehicle_side_disarm(adapter):
    v, a = start(adapter)
    stranger = sender(42, 100)
    events = {1.0: disarm_on_the_vehicle, 1.5: lambda v: command(v, stranger, 1.0), 3.0: lambda v: a.signal()}
    v.lockstep(3.5, events=events, stop_when=a.exited)
    rc = end(v, a)
    assert_clean_shutdown(v, a, rc)
    assert arm_requests(v, 1.0, 3.0) == [], f"re-armed by system 42: {v.arm_requests}"
    after = commands(v, 1.01, 3.0)
    assert after and not any(armed for _, armed in after), "motors driven after a stranger's arm"
    assert (ARM_DISARM, mav.MAV_RESULT_DENIED) in v.acks, v.acks
    assert a.count("foreign-commands") == 1, a.out
    # The operator's own re-arm (SIGUSR1) is what the safety counts; the stranger's is not one.
    assert a.count("operator commands") == 0, a.out


def test_a_stranger_cannot_kill_or_disarm_in_flight(adapter):
    v, a = start(adapter)
    stranger = sender(42, 100)
    camera = sender(1, 100)  # the vehicle's system id, but not its autopilot
    events = {
        1.0: lambda v: command(v, stranger, 0.0, KILL),
        1.2: lambda v: command(v, stranger, 0.0),
        1.4: lambda v: command(v, camera, 0.0, KILL),
        2.5: lambda v: a.signal(),
    }
    v.lockstep(3.0, events=events, stop_when=a.exited)
    rc = end(v, a)
    assert_clean_shutdown(v, a, rc)
    flying = commands(v, 1.0, 2.4)
    assert flying and all(armed and min(pwm) > 0.01 for pwm, armed in flying), "motors cut by a stranger"
    assert arm_requests(v, 0.0, 2.4, value=0.0) == [], "disarm sent to the vehicle on a stranger's word"
    assert abs(v.altitude() - 0.45) < 0.03
    assert v.acks.count((ARM_DISARM, mav.MAV_RESULT_DENIED)) == 3, v.acks
    assert a.count("foreign-commands") == 3, a.out


# --- signing -------------------------------------------------------------------------------


def test_signed_both_ways_the_flight_runs_and_a_signed_gcs_kill_is_obeyed(adapter, tmp_path):
    key = os.urandom(32)
    v, a = start(adapter, key, extra=signing_section(key_file(tmp_path, key)))
    gcs = sender(255, 190, key)
    events = {1.5: lambda v: command(v, gcs, 0.0, KILL), 2.0: lambda v: a.signal()}
    v.lockstep(2.5, events=events, stop_when=a.exited)
    rc = end(v, a)
    assert_clean_shutdown(v, a, rc)
    # Everything the vehicle took from the adapter passed pymavlink's signature check.
    assert v.rx.signing.goodsig_count > 2000 and v.rx.signing.badsig_count == 0, vars(v.rx.signing)
    assert v.rx.signing.reject_count == 0
    flying = commands(v, 1.0, 1.5)
    assert flying and all(armed and min(pwm) > 0.01 for pwm, armed in flying), "no signed flight"
    assert all(pwm == [0.0] * 4 for pwm, _ in commands(v, 1.502, 2.0)), "signed kill not obeyed"
    assert (ARM_DISARM, mav.MAV_RESULT_ACCEPTED) in v.acks, v.acks
    assert a.count("bad-signatures") == 0 and a.count("unsigned") == 0, a.out
    # The timestamps are kept beside the key for the next run.
    assert (tmp_path / "signing.key.timestamp").exists()


def test_with_signing_an_unsigned_kill_from_the_gcs_ids_is_refused(adapter, tmp_path):
    key = os.urandom(32)
    v, a = start(adapter, key, extra=signing_section(key_file(tmp_path, key)))
    forged = sender(255, 190)  # the ground station's ids, no key
    wrong_key = sender(255, 190, os.urandom(32))
    events = {
        1.0: lambda v: command(v, forged, 0.0, KILL),
        1.2: lambda v: command(v, wrong_key, 0.0, KILL),
        2.5: lambda v: a.signal(),
    }
    v.lockstep(3.0, events=events, stop_when=a.exited)
    rc = end(v, a)
    assert_clean_shutdown(v, a, rc)
    flying = commands(v, 1.0, 2.4)
    assert flying and all(armed and min(pwm) > 0.01 for pwm, armed in flying), "motors cut by an unsigned kill"
    assert arm_requests(v, 0.0, 2.4, value=0.0) == []
    assert a.count("unsigned") >= 1 and a.count("bad-signatures") == 1, a.out
    # The unsigned one is answered (signed, so the vehicle's pymavlink took it): DENIED.
    assert (ARM_DISARM, mav.MAV_RESULT_DENIED) in v.acks, v.acks


def test_a_replayed_signed_arm_is_refused(adapter, tmp_path):
    key = os.urandom(32)
    v, a = start(adapter, key, extra=signing_section(key_file(tmp_path, key)))
    gcs = sender(255, 190, key)
    captured = {}

    def arm(v):
        # A signed arm while flying: obeyed (nothing to do), and recorded by an eavesdropper.
        captured["frame"] = command(v, gcs, 1.0)

    def replay(v):
        v.sock.sendto(captured["frame"], v.adapter)

    events = {0.8: arm, 1.0: disarm_on_the_vehicle, 1.5: replay, 3.0: lambda v: a.signal()}
    v.lockstep(3.5, events=events, stop_when=a.exited)
    rc = end(v, a)
    assert_clean_shutdown(v, a, rc)
    assert arm_requests(v, 1.0, 3.0) == [], f"re-armed by a replayed frame: {v.arm_requests}"
    assert not any(armed for _, armed in commands(v, 1.01, 3.0))
    assert a.count("bad-signatures") == 1, a.out


def test_with_signing_unsigned_vehicle_state_is_not_flown_on_unless_allowed(adapter, tmp_path):
    key = os.urandom(32)
    path = key_file(tmp_path, key)
    port = free_port()
    v = Vehicle(port)  # signs nothing
    v.rx.signing.secret_key = key
    # Real time: in lockstep the unanswered samples would stall the vehicle instead.
    a = adapter(v.port, port, mode="realtime", extra=signing_section(path))
    v.realtime(1.5, dt=1e-3)
    a.finish()
    assert arm_requests(v) == [], "armed on unsigned state"
    assert a.count("unsigned") > 500, a.out
    # Allowed: the unsigned state is flown on; commands still have to be signed, and so do
    # TIMESYNC answers (so "auto" has nothing to measure: the delay is given).
    v, a = start(adapter, extra=signing_section(path, "accept_unsigned_telemetry = true\n"),
                 controller="command_delay = 0.0")
    v.rx.signing.secret_key = key
    events = {1.0: lambda v: command(v, sender(255, 190), 0.0, KILL), 1.5: lambda v: a.signal()}
    v.lockstep(2.0, events=events, stop_when=a.exited)
    rc = end(v, a)
    assert_clean_shutdown(v, a, rc)
    assert len(arm_requests(v)) == 1
    assert all(armed for _, armed in commands(v, 0.8, 1.4)), "unsigned kill obeyed"


def test_a_key_file_others_can_read_is_refused(adapter, tmp_path):
    key = os.urandom(32)
    v, a = start(adapter, extra=signing_section(key_file(tmp_path, key, mode=0o644)))
    deadline = time.monotonic() + 30
    while not a.exited() and time.monotonic() < deadline:
        time.sleep(0.05)
    rc = a.finish()
    assert rc == 2, (rc, a.err)
    assert "vehicle.mavlink.signing.key_file" in a.err and "chmod 600" in a.err, a.err
