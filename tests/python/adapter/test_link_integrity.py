"""The link's measurement and signatures cannot be steered by another node, against the
independent pymavlink vehicle (peer.py). The vehicle answers the adapter's TIMESYNC probes 12 ms
late in its own time (lockstep, 250 Hz), and once a period forwards a TIMESYNC of another
exchange: addressed to the ground station (255/190), carrying the vehicle's current time. A key
holder on the vehicle's address signs one HEARTBEAT at the end of the 48-bit timestamps. Each
test is bounded in time."""

import os
import re
import struct
import time

from harness import adapter, adapter_bin, free_port  # noqa: F401 (fixtures)
from peer import Vehicle, mav
from test_authority import key_file, sender, signing_section
from test_peer import assert_clean_shutdown, end

DT = 0.004
DELAY_US = 12000
CONTROLLER = 'sample_period = 0.004\ndesign = "discrete"\ncommand_delay = "auto"\n'
MAX_TIMESTAMP = 2**48 - 1


def timesync_frame(mavlink, tc1, ts1, target_system, target_component):
    """A TIMESYNC frame with MAVLink 2's target extension, which this pymavlink's dialect
    lacks: the payload is packed here, the frame (CRC, signing) by pymavlink."""
    msg = mav.MAVLink_timesync_message(tc1, ts1)
    payload = struct.pack("<qqBB", tc1, ts1, target_system, target_component)
    return msg._pack(mavlink, msg.crc_extra, payload)


class LateVehicle(Vehicle):
    """Answers TIMESYNC probes DELAY_US of vehicle time after they arrive; after every step
    also sends `forge(mavlink, vehicle time ns)`, if set, with `forger` (default: its own)."""

    def __init__(self, port, forge=None, forger=None):
        super().__init__(port)
        self.answer_timesync = False
        self.due = []  # (vehicle time due, µs; ts1 to echo)
        self.forge = forge
        self.forger = forger
        parse = self.rx.parse_buffer

        def parse_and_queue(data):
            msgs = parse(data) or []
            for m in msgs:
                if m.get_type() == "TIMESYNC" and m.tc1 == 0:
                    self.due.append((self.time_usec + DELAY_US, m.ts1))
            return msgs

        self.rx.parse_buffer = parse_and_queue

    def advance(self, dt):
        super().advance(dt)
        for due, ts1 in [d for d in self.due if d[0] <= self.time_usec]:
            self.send(self.mav.timesync_encode(due * 1000, ts1))
        self.due = [d for d in self.due if d[0] > self.time_usec]
        if self.forge:
            frame = self.forge(self.forger or self.mav, self.time_usec * 1000)
            self.sock.sendto(frame, self.adapter)


def to_the_gcs(mavlink, now_ns):
    return timesync_frame(mavlink, now_ns, now_ns, 255, 190)


def broadcast(mavlink, now_ns):
    return timesync_frame(mavlink, now_ns, now_ns, 0, 0)


def round_trip(a):
    m = re.search(r"round trip: before arming ([\d.]+) ms designed for (\d+) samples", a.out or "")
    assert m, a.out
    return float(m.group(1)), int(m.group(2))


def fly(adapter, v, port, extra=""):
    a = adapter(v.port, port, controller=CONTROLLER, extra=extra)
    v.lockstep(2.0, dt=DT, events={1.5: lambda v: a.signal()}, stop_when=a.exited, wall_limit=20.0)
    rc = end(v, a)
    return a, rc


def test_a_timesync_for_the_gcs_does_not_set_the_delay(adapter):
    port = free_port()
    v = LateVehicle(port, forge=to_the_gcs)
    a, rc = fly(adapter, v, port)
    assert_clean_shutdown(v, a, rc)
    assert round_trip(a) == (12.0, 3), a.out
    assert a.count("not-for-us") > 300, a.out


def test_a_broadcast_timesync_naming_the_vehicle_time_is_no_answer_to_a_probe(adapter):
    port = free_port()
    v = LateVehicle(port, forge=broadcast)
    a, rc = fly(adapter, v, port)
    assert_clean_shutdown(v, a, rc)
    assert round_trip(a) == (12.0, 3), a.out
    assert a.count("unknown-probe") > 300 and a.count("repeated") == 0, a.out


def test_with_signing_only_signed_answers_for_us_count(adapter, tmp_path):
    key = os.urandom(32)
    port = free_port()
    # The forwarded exchange is signed by its sender; a second node adds unsigned answers.
    v = LateVehicle(port, forge=to_the_gcs)
    v.mav = sender(1, 1, key)
    v.forger = v.mav
    v.rx.signing.secret_key = key
    unsigned = sender(1, 1)
    late_advance = v.advance

    def advance(dt):
        late_advance(dt)
        v.sock.sendto(broadcast(unsigned, v.time_usec * 1000), v.adapter)

    v.advance = advance
    a, rc = fly(adapter, v, port, extra=signing_section(key_file(tmp_path, key)))
    assert_clean_shutdown(v, a, rc)
    assert round_trip(a) == (12.0, 3), a.out
    assert a.count("not-for-us") > 300 and a.count("unsigned-answers") > 300, a.out
    assert v.rx.signing.badsig_count == 0, vars(v.rx.signing)


def stored_timestamp(path):
    m = re.search(r"^timestamp (\d+)$", path.read_text(), re.M)
    assert m, path.read_text()
    return int(m.group(1))


def wall_timestamp():
    return int((time.time() - 1420070400) * 1e5)


def test_a_far_future_signed_frame_does_not_wrap_the_adapters_timestamps(adapter, tmp_path):
    key = os.urandom(32)
    port = free_port()
    v = Vehicle(port)
    v.mav = sender(1, 1, key)
    v.rx.signing.secret_key = key
    a = adapter(v.port, port, extra=signing_section(key_file(tmp_path, key)))
    holder = sender(255, 190, key)
    holder.signing.timestamp = MAX_TIMESTAMP - 2

    def far_future(v):
        v.heartbeat(mavlink=holder)

    events = {0.3: far_future, 2.0: lambda v: a.signal()}
    v.lockstep(2.5, events=events, stop_when=a.exited, wall_limit=20.0)
    rc = end(v, a)
    assert_clean_shutdown(v, a, rc)
    # Every frame of the adapter after it passed pymavlink's check: newer than the last.
    s = v.rx.signing
    assert s.goodsig_count > 2000 and s.badsig_count == 0 and s.reject_count == 0, vars(s)
    assert a.count("future-signatures") == 1, a.out
    stored = stored_timestamp(tmp_path / "signing.key.timestamp")
    assert stored <= MAX_TIMESTAMP and stored < wall_timestamp() + 6_000_000, stored


def test_a_corrupt_timestamp_file_is_refused(adapter, tmp_path):
    key = os.urandom(32)
    path = key_file(tmp_path, key)
    (tmp_path / "signing.key.timestamp").write_text("timestamp 281474976711259\nended\n")
    v = Vehicle(free_port())
    a = adapter(v.port, free_port(), extra=signing_section(path))
    deadline = time.monotonic() + 30
    while not a.exited() and time.monotonic() < deadline:
        time.sleep(0.05)
    rc = a.finish()
    assert rc == 2, (rc, a.err)
    assert "vehicle.mavlink.signing.timestamp_file" in a.err and "48 bits" in a.err, a.err
