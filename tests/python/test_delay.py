"""Command delay in co-simulation: the plant FMU's `command_delay` holds each PWM command back
before it acts, the controller FMU's `command_delay` designs every loop for it. At 250 Hz with
12 ms both masters fly the square on the same doubles; the undelayed design on the same plant
does not."""

import hashlib
import subprocess

import numpy as np

from conftest import CLOSED_LOOP_BIN, NATIVE_BIN, SSP
from cosim import fmpy_master, ssp

RATE = ["controller.design=1", "controller.sample_period=0.004"]
PLANT_DELAY = ["plant.command_delay=0.012"]
DESIGNED = ["controller.command_delay=0.012"]
STOP = 25.0


def fmpy(overrides):
    return fmpy_master.run(ssp.load(SSP), 0.004, STOP, overrides)


def tracking_error(r, until=20.0):
    """The largest x-y distance from the reference in force, and |z − 0.45|, up to `until` s."""
    t = r.column("time")
    keep = t <= until
    ex = r.column("x")[keep] - r.column("x_ref_active")[keep]
    ey = r.column("y")[keep] - r.column("y_ref_active")[keep]
    return float(np.max(np.hypot(ex, ey))), float(np.max(np.abs(r.column("z")[keep] - 0.45)))


def test_the_delay_aware_controller_flies_a_delayed_plant_in_fmpy_and_the_native_master(tmp_path):
    r = fmpy(RATE + PLANT_DELAY + DESIGNED)
    xy, z = tracking_error(r)
    assert xy < 0.1 and z < 0.1, (xy, z)
    out = tmp_path / "native.csv"
    args = [NATIVE_BIN, "--ssp", SSP, "--step", "0.004", "--stop-time", str(STOP), "--out", str(out)]
    for s in RATE + PLANT_DELAY + DESIGNED:
        args += ["--set", s]
    p = subprocess.run(args, capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    with open(out) as f:
        header = f.readline().strip().split(",")
    native = np.loadtxt(out, delimiter=",", skiprows=1)
    assert header == r.columns and native.shape == r.data.shape
    for i, name in enumerate(header):
        assert np.array_equal(native[:, i], r.data[:, i]), name


def test_the_plants_delay_is_real_the_undelayed_design_is_lost_on_it():
    r = fmpy(RATE + PLANT_DELAY)
    xy, z = tracking_error(r)
    assert xy > 0.1 or z > 0.1, (xy, z)


def test_the_delay_reaches_the_plant_exactly_three_steps_late():
    """The plant's rotor thrust answers the first non-hover command three 4 ms steps after the
    undelayed plant does."""
    prompt = fmpy(RATE + DESIGNED + ["plant.command_delay=0"])
    late = fmpy(RATE + DESIGNED + PLANT_DELAY)
    t1p, t1l = prompt.column("T1"), late.column("T1")
    hover = t1p[0]
    first = lambda t1: int(np.argmax(np.abs(t1 - hover) > 1e-12))
    assert first(t1l) == first(t1p) + 3, (first(t1p), first(t1l))


# sha256 of `closed-loop --out` (the paper's 93 s flight in process, defaults) written by the
# build before command_delay existed (commit 450b103).
PREVIOUS_BUILDS_FLIGHT = "2184ecd522b99ef657a9719ca243a89e1decbdc6b4c75032fb22af622ffdf1d8"


def test_without_delay_the_in_process_flight_is_the_previous_builds_bit_for_bit(tmp_path):
    out = tmp_path / "closed_loop.csv"
    subprocess.run([CLOSED_LOOP_BIN, "--out", str(out)], check=True, capture_output=True)
    assert hashlib.sha256(out.read_bytes()).hexdigest() == PREVIOUS_BUILDS_FLIGHT
