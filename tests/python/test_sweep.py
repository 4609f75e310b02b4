"""Sweeps: the metrics' definitions on signals with known answers, the run descriptions, the native
master's compact output, both masters giving the same metrics, and a real dask LocalCluster with
2 workers running a small sweep (a failing run is a row, resume, equality with a serial run)."""

import math
import os
import subprocess
import sys

import numpy as np
import pytest

from conftest import NATIVE_BIN, ROOT, SSP
from cosim import metrics, sweep, sweep_spec as sp

PYTHON = sys.executable


def _signals(n=100, step=0.1, **over):
    t = np.arange(n) * step
    s = {k: np.zeros(n) for k in ("x", "y", "z", "x_ref", "y_ref", "z_ref", "theta", "phi", "alpha_hat_pitch",
                                  "alpha_hat_roll", "saturated")}
    s["time"] = t
    s.update(over)
    return s


def test_flight_metrics_on_signals_with_known_answers():
    n = 100  # 10 s at 0.1 s
    sat = np.zeros(n)
    sat[:25] = 1.0
    theta = np.full(n, 0.3)
    phi = np.full(n, 0.4)
    est = np.full(n, 30.0)
    s = _signals(x=np.full(n, 0.03), y=np.full(n, -0.04), z=np.full(n, 0.5), z_ref=np.full(n, 0.48), theta=theta,
                 phi=phi, saturated=sat, alpha_hat_pitch=est, alpha_hat_roll=est)
    m = metrics.flight_metrics(s, 0.1, 33.0, 20.0, True)
    assert m["xy_rms"] == pytest.approx(0.05)
    assert m["z_rms"] == pytest.approx(0.02)
    assert m["max_tilt"] == pytest.approx(math.acos(math.cos(0.3) * math.cos(0.4)))
    assert m["sat_fraction"] == 0.25
    assert math.isnan(m["divergence_time"])
    # The run is 10 s long: no estimate at 20 s and later.
    assert math.isnan(m["est_err_pitch_20"]) and math.isnan(m["est_err_roll_93"])


def test_estimate_errors_at_20_60_93_s_and_none_without_estimation():
    step, n = 0.5, 186  # the last row is t = 92.5 = stop - step
    t = np.arange(n) * step
    est = 25.0 + t  # 45 at 20 s, 85 at 60 s, 117.5 in the last row
    s = _signals(n, step, alpha_hat_pitch=est, alpha_hat_roll=est)
    m = metrics.flight_metrics(s, step, 40.0, 50.0, True)
    assert (m["est_err_pitch_20"], m["est_err_roll_20"]) == (5.0, 5.0)
    assert (m["est_err_pitch_60"], m["est_err_roll_60"]) == (45.0, 35.0)
    assert (m["est_err_pitch_93"], m["est_err_roll_93"]) == (77.5, 67.5)
    fixed = metrics.flight_metrics(s, step, 40.0, 50.0, False)
    assert all(math.isnan(fixed[k]) for k in fixed if k.startswith("est_err"))


@pytest.mark.parametrize("signal, value, at", [("theta", 1.2, 4.0), ("x", 6.0, 2.5), ("z", -5.5, 7.0), ("phi", np.nan, 1.0)])
def test_divergence_is_the_first_row_beyond_the_limits(signal, value, at):
    s = _signals()
    s[signal][int(round(at / 0.1)):] = value
    assert metrics.flight_metrics(s, 0.1, 1.0, 1.0, False)["divergence_time"] == pytest.approx(at)


def test_a_refused_step_is_a_divergence_at_its_time():
    m = metrics.flight_metrics(_signals(), 0.1, 1.0, 1.0, False, stopped_at=10.0)
    assert m["divergence_time"] == 10.0


def test_descriptions_from_grids_samples_and_seeds():
    assert sp.parse_range("1:3:3", "--grid") == ("1.0", "2.0", "3.0")
    assert sp.parse_range("1:100:3:log", "--grid") == ("1.0", "10.0", "100.0")
    base = sp.RunDescription("S", "abc", ("plant.noise_rate_std=0.01",), None, "native", 0.001, None)
    runs = sp.expand(base, [sp.parse_axis("plant.Jx,plant.Jy=0.02,0.04"), sp.parse_axis("controller.adaptive=true,false")],
                     seeds=(1, 2, 3))
    assert len(runs) == 2 * 2 * 3
    assert runs[0].overrides == ("plant.noise_rate_std=0.01", "plant.Jx=0.02", "plant.Jy=0.02", "controller.adaptive=true")
    assert len({r.run_id for r in runs}) == len(runs)
    for method in ("random", "sobol", "lhs"):
        drawn = sp.expand(base, sampled=[(("plant.Jx",), 0.02, 0.05), (("plant.m",), 1.0, 2.0)], method=method,
                          n_samples=8, sample_seed=7)
        values = np.array([[float(o.split("=")[1]) for o in r.overrides[1:]] for r in drawn])
        assert values.shape == (8, 2)
        assert np.all((values[:, 0] >= 0.02) & (values[:, 0] <= 0.05) & (values[:, 1] >= 1.0) & (values[:, 1] <= 2.0))
        again = sp.expand(base, sampled=[(("plant.Jx",), 0.02, 0.05), (("plant.m",), 1.0, 2.0)], method=method,
                          n_samples=8, sample_seed=7)
        assert [r.run_id for r in again] == [r.run_id for r in drawn]
    # LHS: one point in each of the 8 strata of every dimension.
    lhs = sp.samples("lhs", [(("a",), 0.0, 1.0)], 8, 3)
    assert sorted(int(float(v[0]) * 8) for v in lhs) == list(range(8))


def _native(*args):
    return subprocess.run([NATIVE_BIN, "--ssp", SSP, *args], capture_output=True)


def test_native_binary_output_is_the_csv_s_columns_and_records_booleans(tmp_path):
    csv = tmp_path / "run.csv"
    assert _native("--stop-time", "10", "--set", "controller.pwm_max=0.0287", "--out", str(csv)).returncode == 0
    full = np.genfromtxt(csv, delimiter=",", names=True)
    p = _native("--stop-time", "10", "--set", "controller.pwm_max=0.0287", "--record", "theta,x_ref_active,controller.saturated,u1,u2,u3,u4",
                "--format", "binary", "--out", "-")
    assert p.returncode == 0, p.stderr
    header, _, body = p.stdout.partition(b"\n")
    assert header.decode().split(",") == ["time", "theta", "x_ref_active", "controller.saturated", "u1", "u2", "u3", "u4"]
    data = np.frombuffer(body, "<f8").reshape(-1, 8)
    assert data.shape == (10000, 8)
    for i, name in enumerate(["time", "theta", "x_ref_active"]):
        assert np.array_equal(data[:, i], full[name]), name
    sat = data[:, 3]
    assert set(np.unique(sat)) == {0.0, 1.0}
    # Saturated exactly when a PWM command sits on a limit (pwm_min is 0).
    u = data[:, 4:]
    assert np.array_equal(sat == 1.0, np.any((u == 0.0287) | (u == 0.0), axis=1))
    bad = _native("--stop-time", "1", "--record", "no_such_output", "--format", "binary", "--out", "-")
    assert bad.returncode == 2 and b"no_such_output" in bad.stderr and bad.stdout == b""


def _flight(master, overrides, stop_time=None):
    from cosim import flight

    with open(SSP, "rb") as f:
        ssp_bytes = f.read()
    with open(NATIVE_BIN, "rb") as f:
        native = f.read()
    base = sweep.describe_base(SSP, master, 0.001, stop_time)
    desc = sp.RunDescription(base.ssp_name, base.ssp_sha256, tuple(overrides), 1, master, 0.001, stop_time)
    return flight.run_flight(desc, ssp_bytes, native, sp.sha256(native))


METRICS = sweep.metric_names()


def test_both_masters_give_the_same_metrics_on_a_saturating_and_a_diverging_flight():
    saturating = ["controller.pwm_max=0.0289", "plant.noise_position_std=0.001"]
    a, b = _flight("native", saturating, 21.0), _flight("fmpy", saturating, 21.0)
    assert a["status"] == b["status"] == "ok"
    assert 0.05 < a["sat_fraction"] < 0.9 and not math.isnan(a["est_err_pitch_20"])
    for m in METRICS:
        assert np.array_equal(a[m], b[m], equal_nan=True), m
    # 1/J = 1 on candidate 7: the vehicle tips over, and later the master's step is refused.
    diverging = ["plant.Jx=1.0", "plant.Jy=1.0", "controller.adaptive=false", "controller.fixed_candidate=7"]
    a, b = _flight("native", diverging), _flight("fmpy", diverging)
    assert a["status"] == b["status"] == "diverged"
    assert "at t = " in a["error"] and "at t = " in b["error"]
    assert 0 < a["divergence_time"] < 93
    for m in METRICS:
        assert np.array_equal(a[m], b[m], equal_nan=True), m


@pytest.fixture(scope="module")
def cluster():
    from dask.distributed import LocalCluster

    c = LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None)
    yield c
    c.close()


def _tiny_runs():
    base = sweep.describe_base(SSP, "native", 0.001, 1.5)
    runs = sp.expand(base, [sp.parse_axis("plant.Jx,plant.Jy=0.02,0.05"), sp.parse_axis("controller.adaptive=true,false")],
                     seeds=(1, 2), fixed=["plant.noise_position_std=0.002", "plant.noise_rate_std=0.01"])
    # A run the plant refuses (Jx must be positive): a row with its error.
    runs.append(sp.RunDescription(base.ssp_name, base.ssp_sha256, ("plant.Jx=-1",), 1, "native", 0.001, 1.5))
    return runs


def _rows(path):
    return {r["run_id"]: r for r in sweep.read_results(path).to_pylist()}


def test_sweep_on_two_workers_records_every_run_resumes_and_equals_the_serial_run(cluster, tmp_path):
    runs = _tiny_runs()
    out = str(tmp_path / "sweep.parquet")
    # First half, as if the sweep had been interrupted; then the whole list with resume.
    done, skipped = sweep.run_sweep(SSP, runs[:4], out, scheduler=cluster.scheduler_address, progress=False)
    assert (done, skipped) == (4, 0)
    with pytest.raises(Exception, match="--resume"):
        sweep.run_sweep(SSP, runs, out, scheduler=cluster.scheduler_address, progress=False)
    done, skipped = sweep.run_sweep(SSP, runs, out, scheduler=cluster.scheduler_address, progress=False, resume=True)
    assert (done, skipped) == (len(runs) - 4, 4)
    rows = _rows(out)
    assert sorted(rows) == sorted(r.run_id for r in runs)  # one row per run, none twice
    assert len({r["worker"] for r in rows.values()}) == 2  # both workers flew
    failed = rows[runs[-1].run_id]
    assert failed["status"] == "failed" and "Jx" in failed["error"] and math.isnan(failed["xy_rms"])
    for r in runs[:-1]:
        row = rows[r.run_id]
        assert row["status"] == "ok", row["error"]
        assert sweep.description_of(row) == r
        assert row["seed"] == r.seed and row["master_version"].startswith("cosim-native sha256:")
    # Bit for bit the metrics of the same descriptions flown one after the other in this process.
    serial = {row["run_id"]: row for row in sweep.run_serial(SSP, runs)}
    for run_id, row in rows.items():
        assert row["status"] == serial[run_id]["status"]
        for m in METRICS:
            assert np.array_equal(row[m], serial[run_id][m], equal_nan=True), (m, run_id)
    # Noise seeds matter: same parameters, seeds 1 and 2 differ.
    assert rows[runs[0].run_id]["xy_rms"] != rows[runs[1].run_id]["xy_rms"]


def test_sweep_command_line_with_a_scheduler_address(cluster, tmp_path):
    out = tmp_path / "cli.parquet"
    args = [PYTHON, "-m", "cosim", "sweep", "--ssp", SSP, "--native", NATIVE_BIN, "--stop-time", "1", "--sobol",
            "plant.Jx,plant.Jy=0.02:0.05", "--samples", "4", "--seeds", "1:2", "--scheduler", cluster.scheduler_address,
            "--out", str(out), "--no-progress"]
    p = subprocess.run(args, cwd=ROOT, capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    assert "ran 8, skipped 0" in p.stdout and '"ok": 8' in p.stdout
    assert len(sweep.read_results(str(out))) == 8
    bad = subprocess.run([PYTHON, "-m", "cosim", "sweep", "--ssp", SSP, "--grid", "plant.nope=1,2", "--out", str(tmp_path / "x")],
                         cwd=ROOT, capture_output=True, text=True)
    assert bad.returncode == 2 and "plant.nope" in bad.stderr


def test_two_sweeps_through_one_client_both_fly(cluster, tmp_path):
    """A client kept for several sweeps (the API's `client=`, the benchmark): the second sweep
    ships the same SSP again while the first one's copy is being released on the workers."""
    from dask.distributed import Client

    runs = [r for r in _tiny_runs() if r.overrides != ("plant.Jx=-1",)][:4]
    with Client(cluster) as client:
        for k in range(3):
            out = str(tmp_path / f"again{k}.parquet")
            done, _ = sweep.run_sweep(SSP, runs, out, client=client, progress=False)
            assert done == len(runs)
            rows = _rows(out)
            assert all(r["status"] == "ok" for r in rows.values()), [r["error"] for r in rows.values()]
