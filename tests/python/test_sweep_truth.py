"""A sweep that tells the truth: its exit status says whether every run was flown (a diverged
flight is a result, a failed run is not), one sweep at a time writes a dataset, every row
carries the hash of its full run description and `--resume` refuses a row that does not match
it, a resumed dataset equals a fresh one, and every path that builds runs keeps the limit."""

import os
import shutil
import subprocess
import sys
import time

import numpy as np
import pyarrow as pa
import pyarrow.parquet as pq
import pytest

from conftest import DIST, NATIVE_BIN, ROOT, SSP
from cosim import sweep, sweep_spec as sp

PYTHON = sys.executable
SSP3 = os.path.join(DIST, "PaperExperiment-fmi3.ssp")
COMPARED = [n for n, _ in sweep.DESCRIPTION if n != "master_version"] + sweep.metric_names() + ["status", "error"]


def cosim(*args, timeout=300):
    return subprocess.run([PYTHON, "-m", "cosim", *args], cwd=ROOT, capture_output=True, text=True, timeout=timeout)


def sweep_args(out, *more, ssp=SSP):
    return ["sweep", "--ssp", ssp, "--native", NATIVE_BIN, "--workers", "1", "--stop-time", "0.5", "--no-progress",
            "--out", str(out), *more]


def test_a_sweep_with_a_failed_run_exits_non_zero_unless_failed_runs_are_accepted(tmp_path):
    # plant.Jx=-1 is refused by the plant: a failed run (never flown); 0.03 flies.
    grid = ["--grid", "plant.Jx=-1,0.03"]
    p = cosim(*sweep_args(tmp_path / "a.parquet", *grid))
    assert p.returncode == 1, (p.returncode, p.stdout, p.stderr)
    assert '"failed": 1' in p.stdout and '"ok": 1' in p.stdout, p.stdout
    assert "1 of 2 runs failed" in p.stderr and "--accept-failed" in p.stderr, p.stderr
    accepted = cosim(*sweep_args(tmp_path / "b.parquet", *grid, "--accept-failed"))
    assert accepted.returncode == 0, accepted.stderr
    assert len(sweep.read_results(str(tmp_path / "b.parquet"))) == 2


def test_diverged_flights_are_results_and_leave_the_exit_status_zero(tmp_path):
    # 1/J = 1 on fixed candidate 7 tips over within a few seconds: a divergence, not a failure.
    p = cosim("sweep", "--ssp", SSP, "--native", NATIVE_BIN, "--workers", "1", "--stop-time", "20", "--no-progress",
              "--set", "plant.Jx=1.0", "--set", "plant.Jy=1.0", "--set", "controller.adaptive=false",
              "--grid", "controller.fixed_candidate=7", "--out", str(tmp_path / "d.parquet"))
    assert p.returncode == 0, p.stderr
    assert '"diverged": 1' in p.stdout, p.stdout


def test_peak_memory_that_no_task_reported_is_unknown_not_zero():
    from cosim.__main__ import _megabytes

    assert _megabytes(None) == "unknown"
    assert _megabytes(7.4) == "7 MB"
    # A batch lost with its worker reports nothing: the peak stays what was measured, or unknown.
    assert sweep._known_max(None, None) is None
    assert sweep._known_max(None, 80.0) == 80.0 and sweep._known_max(90.0, None) == 90.0


def _wait_for(predicate, what, limit=120.0):
    deadline = time.monotonic() + limit
    while not predicate():
        if time.monotonic() > deadline:
            raise AssertionError(f"gave up waiting for {what}")
        time.sleep(0.02)


def test_a_second_sweep_on_the_same_out_is_refused_naming_the_first(tmp_path):
    out = tmp_path / "shared.parquet"
    lock = out / ".sweep.lock"
    first = subprocess.Popen([PYTHON, "-m", "cosim", *sweep_args(out, "--seeds", "1:4")], cwd=ROOT,
                             stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        _wait_for(lambda: (lock.exists() and lock.stat().st_size > 0) or first.poll() is not None,
                  "the first sweep to take its lock")
        assert first.poll() is None, first.communicate()
        second = cosim(*sweep_args(out, "--seeds", "1:4", ssp=SSP3))
        stdout, stderr = first.communicate(timeout=300)
    finally:
        if first.poll() is None:
            first.kill()
    assert first.returncode == 0, stderr
    assert second.returncode == 2, (second.stdout, second.stderr)
    assert "being written by another sweep" in second.stderr and f"process {first.pid}" in second.stderr, second.stderr
    table = sweep.read_results(str(out))
    assert set(table.column("ssp").to_pylist()) == {"PaperExperiment"} and len(table) == 4
    # The lock went with the first sweep: the dataset can be resumed.
    again = cosim(*sweep_args(out, "--seeds", "1:4", "--resume"))
    assert again.returncode == 0 and "skipped 4" in again.stdout, again.stderr


def _runs(stop_time=0.5):
    base = sweep.describe_base(SSP, "native", 0.001, stop_time)
    return sp.expand(base, [sp.parse_axis("plant.Jx,plant.Jy=0.02,0.05")], seeds=(1, 2),
                     fixed=["plant.noise_position_std=0.002"])


def _table(path):
    rows = sorted(sweep.read_results(str(path)).to_pylist(), key=lambda r: r["run_id"])
    return [{k: r[k] for k in COMPARED} for r in rows]


def _same(a, b):
    assert [r["run_id"] for r in a] == [r["run_id"] for r in b]
    for x, y in zip(a, b):
        for k in COMPARED:
            if isinstance(x[k], float):
                assert np.array_equal(x[k], y[k], equal_nan=True), k
            else:
                assert x[k] == y[k], k


def test_each_row_proves_its_description_and_a_resumed_dataset_equals_a_fresh_one(tmp_path):
    runs = _runs()
    fresh, resumed = tmp_path / "fresh.parquet", tmp_path / "resumed.parquet"
    assert sweep.run_sweep(SSP, runs, str(fresh), workers=1, progress=False) == (len(runs), 0)
    assert sweep.run_sweep(SSP, runs[:2], str(resumed), workers=1, progress=False) == (2, 0)
    assert sweep.run_sweep(SSP, runs, str(resumed), workers=1, progress=False, resume=True) == (len(runs) - 2, 2)
    _same(_table(fresh), _table(resumed))
    with open(NATIVE_BIN, "rb") as f:
        digest = sp.sha256(f.read())
    for row in _table(fresh):
        desc = sweep.description_of(row)
        assert row["description_sha256"] == desc.proof(digest)


def _edit_rows(path, edit):
    """Rewrites the dataset with `edit(row)` applied to its first row (run_id kept)."""
    rows = sorted(sweep.read_results(str(path)).to_pylist(), key=lambda r: r["run_id"])
    edit(rows[0])
    shutil.rmtree(path)
    os.makedirs(path)
    pq.write_table(pa.Table.from_pylist(rows, schema=sweep.schema()), os.path.join(path, "part-0.parquet"))
    return rows[0]["run_id"]


def test_resume_refuses_a_row_whose_description_was_edited(tmp_path):
    runs = _runs()
    out = tmp_path / "edited.parquet"
    sweep.run_sweep(SSP, runs[:2], str(out), workers=1, progress=False)

    def invent(row):
        row["overrides"] = row["overrides"] + "\ncontroller.Jx=0.5"
        row["xy_rms"] = 0.0

    edited = _edit_rows(out, invent)
    p = cosim(*sweep_args(out, "--grid", "plant.Jx,plant.Jy=0.02,0.05", "--seeds", "1:2", "--set",
                          "plant.noise_position_std=0.002", "--resume"))
    assert p.returncode == 2, (p.stdout, p.stderr)
    assert "do not match their run description" in p.stderr and edited in p.stderr, p.stderr
    assert len(sweep.read_results(str(out))) == 2  # nothing appended


def test_resume_refuses_rows_flown_by_another_build_of_the_master(tmp_path):
    runs = _runs()
    out = tmp_path / "rebuilt.parquet"
    sweep.run_sweep(SSP, runs[:2], str(out), workers=1, progress=False)
    rebuilt = tmp_path / "cosim-native"
    shutil.copy(NATIVE_BIN, rebuilt)
    with open(rebuilt, "ab") as f:
        f.write(b"\0another build")  # runs the same, hashes differently
    with pytest.raises(sweep.UserError, match="another build of the master"):
        sweep.run_sweep(SSP, runs, str(out), workers=1, progress=False, resume=True, native=str(rebuilt))


def test_the_robustness_map_keeps_the_limit_of_runs():
    p = cosim("robustness-map", "--points", "20000", "--seeds", "1", "--out", "/nonexistent/map.parquet",
              timeout=120)
    assert p.returncode == 2, (p.stdout, p.stderr)
    assert "160000 runs" in p.stderr and f"more than {sp.MAX_RUNS}" in p.stderr, p.stderr
    assert "cosim sweep:" not in p.stdout  # refused before the sweep started
    p = cosim("robustness-map", "--points", "0", "--out", "/nonexistent/map.parquet")
    assert p.returncode == 2 and "--points: 0: give 1 or more" in p.stderr, p.stderr


@pytest.mark.parametrize("option, value, why", [
    ("--batch", "many", "give auto, off or a number of runs"),
    ("--batch", "0", "give auto, off or a number of runs"),
    ("--workers", "0", "give 1 or more"),
    ("--step", "0", "--step must be a positive number"),
    ("--stop-time", "nan", "--stop-time must be a positive number"),
])
def test_sweep_options_that_cannot_be_honoured_are_refused_naming_the_option(option, value, why, tmp_path):
    out = tmp_path / "never.parquet"
    p = cosim("sweep", "--ssp", SSP, "--seeds", "1:2", option, value, "--out", str(out), "--no-progress")
    assert p.returncode == 2, (p.stdout, p.stderr)
    assert why in p.stderr and "Traceback" not in p.stderr, p.stderr
    assert not out.exists()


def test_every_path_that_builds_runs_keeps_the_limit():
    base = sweep.describe_base(SSP, "native", 0.001, 0.5)
    runs = [sp.RunDescription(base.ssp_name, base.ssp_sha256, (f"plant.Jx={i}",), 1, "native", 0.001, 0.5)
            for i in range(sp.MAX_RUNS + 1)]
    with pytest.raises(sweep.UserError, match=f"{sp.MAX_RUNS + 1} runs, more than {sp.MAX_RUNS}"):
        sweep.run_sweep(SSP, runs, "/nonexistent/out.parquet", progress=False)
