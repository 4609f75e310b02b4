"""The third FMU, WindDisturbance, in PaperExperimentWind.ssp: it flies in fmpy and the native
master bit for bit and in libcosim from the SSP as it is; zero wind flies the paper's flight;
the turbulence is reproducible by seed; `--wind LEVEL` picks the preset."""

import json
import os
import subprocess

import numpy as np
import pytest

from conftest import DIST, NATIVE_BIN, SSP, fmpy_run
from cosim import fmpy_master, libcosim_master, ssp

WIND_SSP = os.path.join(DIST, "PaperExperimentWind.ssp")
FLIGHT = ["x", "y", "z", "vx", "vy", "vz", "theta", "phi", "psi", "u1", "u2", "u3", "u4", "alpha_hat_pitch"]
CALM = ["wind.turbulence_level=0"]
NO_DRAG = ["plant.d_x=0", "plant.d_y=0", "plant.d_z=0"]


def wind_run(stop_time, overrides=(), algorithm="gauss-seidel"):
    return fmpy_master.run(ssp.load(WIND_SSP), 0.001, stop_time, list(overrides), algorithm=algorithm)


def test_the_wind_ssp_flies_in_fmpy_and_native_bit_for_bit(tmp_path):
    r = wind_run(10.0)
    # Moderate turbulence: W20 = 30 kn, σ_u = 0.1 W20 / 0.185^0.4 ≈ 3 m/s at the held 10 ft.
    assert 1.0 < np.std(r.column("wind_x")) < 6.0
    assert np.std(r.column("wind_z")) > 0.3
    out = tmp_path / "native.csv"
    p = subprocess.run([NATIVE_BIN, "--ssp", WIND_SSP, "--stop-time", "10", "--out", str(out)],
                       capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    with open(out) as f:
        header = f.readline().strip().split(",")
    assert header == r.columns
    assert np.array_equal(np.loadtxt(out, delimiter=",", skiprows=1), r.data)


def test_libcosim_runs_the_wind_ssp_as_it_is_and_matches_fmpy_jacobi():
    lc = libcosim_master.run(WIND_SSP, None, 10.0)
    fj = wind_run(10.0, algorithm="jacobi")
    n = len(lc.column("time")) - 1
    assert n == 9999
    for name in FLIGHT + ["wind_x", "wind_y", "wind_z"]:
        a, b = fj.column(name)[1 : n + 1], lc.column(name)[:n]
        # As for the paper's SSP: libcosim's integer-nanosecond t and h differ from k h in the
        # last bits, so the agreement is to round-off growth.
        d = float(np.max(np.abs(a - b)) / max(np.max(np.abs(b)), 1e-6))
        assert d <= 1e-6, (name, d)


def test_zero_wind_flies_the_paper_flight_bit_for_bit():
    paper = fmpy_run(None, stop_time=10.0)
    calm = wind_run(10.0, CALM + NO_DRAG)
    assert not np.any(calm.column("wind_x")) and not np.any(calm.column("wind_z"))
    for name in FLIGHT:
        assert np.array_equal(calm.column(name), paper.column(name)), name
    # With drag on, zero wind through the connections is the same as no wind inputs at all.
    dragged = fmpy_master.run(ssp.load(SSP), 0.001, 10.0, [s.replace("=0", "=0.3") for s in NO_DRAG])
    calm_dragged = wind_run(10.0, CALM)
    for name in FLIGHT:
        assert np.array_equal(calm_dragged.column(name), dragged.column(name)), name
    assert not np.array_equal(dragged.column("x"), paper.column("x"))


def test_turbulence_is_reproducible_by_seed():
    a, b = wind_run(3.0), wind_run(3.0)
    assert np.array_equal(a.data, b.data)
    other = wind_run(3.0, ["wind.seed=2"])
    assert not np.array_equal(other.column("wind_x"), a.column("wind_x"))
    assert not np.array_equal(other.column("x"), a.column("x"))


def test_wind_level_selects_the_preset_and_the_wind_ssp(tmp_path):
    from cosim.__main__ import main

    std = {}
    for level in ("light", "severe"):
        assert main(["run", "--wind", level, "--stop-time", "5", "--no-plots", "--out", str(tmp_path), "--name", level]) == 0
        with open(tmp_path / f"{level}_summary.json") as f:
            summary = json.load(f)
        assert summary["case"]["overrides"]["wind"] == {"turbulence_level": {"light": "1", "severe": "3"}[level]}
        csv = tmp_path / f"{level}.csv"
        with open(csv) as f:
            column = f.readline().strip().split(",").index("wind_y")
        std[level] = np.std(np.loadtxt(csv, delimiter=",", skiprows=1, usecols=column))
    # W20 = 45 kn against 15 kn: three times the intensity (the correlation time differs too, so
    # the 5 s sample spreads are not exactly in that ratio).
    assert 2.0 * std["light"] < std["severe"] < 4.5 * std["light"], std
