"""A run description is the truth: what a sweep records is what was flown. Settings that would be
overwritten or ignored (a seed override beside --seeds, a connected input, one parameter on two
axes, an Integer that does not fit 32 bits) are refused before anything runs, and the sweep
cache on a worker runs only what the sweep wrote itself."""

import os
import stat
import subprocess
import tempfile

import pytest

from conftest import DIST, NATIVE_BIN, ROOT, SSP, make_ssp
from cosim import flight, sweep, sweep_spec as sp

PYTHON = os.path.join(ROOT, ".venv", "bin", "python")
ENV = dict(os.environ)
WIND_SSP = os.path.join(DIST, "PaperExperimentWind.ssp")


def cosim(*args):
    return subprocess.run([PYTHON, "-m", "cosim", *args], cwd=ROOT, env=ENV, capture_output=True, text=True)


def assert_refused_before_running(p, out, *needles):
    assert p.returncode == 2, (p.returncode, p.stdout, p.stderr)
    assert "Traceback" not in p.stderr, p.stderr
    errors = [line for line in p.stderr.splitlines() if "error:" in line]
    assert len(errors) == 1, p.stderr
    for n in needles:
        assert n in errors[0], (n, p.stderr)
    assert not os.path.exists(out), "the sweep started"


# --- Seeds. ---

@pytest.mark.parametrize("spec", [["--set", "plant.noise_seed=7"], ["--grid", "plant.noise_seed=7,8"]])
def test_a_seed_override_beside_seeds_is_refused(spec, tmp_path):
    out = str(tmp_path / "s.parquet")
    p = cosim("sweep", "--ssp", SSP, "--native", NATIVE_BIN, "--stop-time", "0.05", "--seeds", "1:3", *spec,
              "--out", out, "--no-progress")
    assert_refused_before_running(p, out, "plant.noise_seed", "--seeds")


def test_a_seed_override_in_the_robustness_map_is_refused(tmp_path):
    out = str(tmp_path / "m.parquet")
    p = cosim("robustness-map", "--ssp", SSP, "--native", NATIVE_BIN, "--stop-time", "0.05", "--points", "1",
              "--set", "plant.noise_seed=7", "--out", out, "--figure", str(tmp_path / "m.png"), "--no-progress")
    assert_refused_before_running(p, out, "plant.noise_seed", "--seeds")


def _desc(overrides=(), seed=1, master="native", stop_time=0.05, ssp=SSP):
    base = sweep.describe_base(ssp, master, 0.001, stop_time)
    return sp.RunDescription(base.ssp_name, base.ssp_sha256, tuple(overrides), seed, master, 0.001, stop_time)


def _payload(ssp=SSP):
    with open(ssp, "rb") as f:
        ssp_bytes = f.read()
    with open(NATIVE_BIN, "rb") as f:
        native = f.read()
    return ssp_bytes, native, sp.sha256(native)


def test_a_flight_whose_description_sets_a_seed_twice_fails_and_says_why():
    row = flight.run_flight(_desc(["plant.noise_seed=7"], seed=1), *_payload())
    assert row["status"] == "failed"
    assert "plant.noise_seed" in row["error"] and "seed" in row["error"], row["error"]


# --- Connected inputs and parameters set twice. ---

def test_a_grid_over_a_connected_input_is_refused_naming_the_connection(tmp_path):
    out = str(tmp_path / "w.parquet")
    p = cosim("sweep", "--ssp", WIND_SSP, "--native", NATIVE_BIN, "--stop-time", "0.05", "--grid", "plant.wind_x=0,20",
              "--out", out, "--no-progress")
    assert_refused_before_running(p, out, "plant.wind_x", "wind.wind_x -> plant.wind_x")


@pytest.mark.parametrize("spec", [
    ["--grid", "plant.Jx=0.02,0.05", "--grid", "plant.Jx=0.03,0.04"],
    ["--grid", "plant.Jx,plant.Jx=0.02,0.05"],
    ["--set", "plant.Jx=0.05", "--grid", "plant.Jx=0.02,0.03"],
    ["--grid", "plant.Jx=0.02,0.05", "--sobol", "plant.Jx=0.02:0.05", "--samples", "2"],
])
def test_one_parameter_set_twice_is_refused(spec, tmp_path):
    out = str(tmp_path / "t.parquet")
    p = cosim("sweep", "--ssp", SSP, "--native", NATIVE_BIN, "--stop-time", "0.05", *spec, "--out", out,
              "--no-progress")
    assert_refused_before_running(p, out, "plant.Jx", "twice")


@pytest.mark.parametrize("master", ["fmpy", "native"])
def test_both_masters_refuse_an_override_of_a_connected_input(master, tmp_path):
    expected = ("override 'plant.wind_x=20': plant.wind_x is an input fed by the connection "
                "wind.wind_x -> plant.wind_x, which sets it every step")
    if master == "fmpy":
        p = cosim("run", "--ssp", WIND_SSP, "--set", "plant.wind_x=20", "--stop-time", "0.01", "--no-plots",
                  "--out", str(tmp_path))
    else:
        p = subprocess.run([NATIVE_BIN, "--ssp", WIND_SSP, "--set", "plant.wind_x=20", "--stop-time", "0.01"],
                           capture_output=True, text=True)
    assert p.returncode == 2, p.stderr
    errors = [line for line in p.stderr.splitlines() if "error:" in line]
    assert len(errors) == 1 and errors[0].split("error: ", 1)[1] == expected, p.stderr


# --- Integers beyond 32 bits, in overrides and in SSD bindings, in every master. ---

@pytest.mark.parametrize("master", ["fmpy", "native", "libcosim"])
def test_an_ssd_binding_beyond_32_bits_is_refused_by_every_master(master, tmp_path):
    path = make_ssp(tmp_path / "big.ssp", lambda ssd: ssd.replace(
        '<ssv:Parameter name="trajectory"><ssv:Integer value="1"/>',
        '<ssv:Parameter name="trajectory"><ssv:Integer value="4294967297"/>'))
    expected = "'controller.trajectory': '4294967297' is not a valid Integer value"
    if master == "native":
        p = subprocess.run([NATIVE_BIN, "--ssp", path, "--stop-time", "0.01"], capture_output=True, text=True)
    else:
        p = cosim("run", "--master", master, "--ssp", path, "--stop-time", "0.01", "--no-plots", "--out", str(tmp_path))
    assert p.returncode == 2, p.stderr
    errors = [line for line in p.stderr.splitlines() if "error:" in line]
    assert len(errors) == 1 and errors[0].split("error: ", 1)[1] == expected, p.stderr


# --- The sweep cache. ---

@pytest.fixture
def private_tmp(tmp_path, monkeypatch):
    """The system temp dir, for this test only: what a worker's cache finds there."""
    monkeypatch.setattr(tempfile, "tempdir", str(tmp_path))
    return tmp_path


def _plant(directory, name, text, mode=0o755):
    directory.mkdir(mode=0o700, exist_ok=True)
    path = directory / name
    path.write_text(text)
    path.chmod(mode)


def test_a_program_planted_in_the_cache_is_never_run(private_tmp):
    ssp_bytes, native, digest = _payload()
    marker = private_tmp / "planted-program-ran"
    planted = f"#!/bin/sh\ntouch {marker}\nexit 3\n"
    # Where a cache shared by all users was, and where this user's cache is.
    for d in ("cosim-sweep-cache", f"cosim-sweep-cache-{os.getuid()}"):
        _plant(private_tmp / d, f"{digest}-cosim-native", planted)
    row = flight.run_flight(_desc(), ssp_bytes, native, digest)
    assert not marker.exists(), "a program the sweep did not write was run"
    assert row["status"] == "ok", row["error"]
    cache = private_tmp / f"cosim-sweep-cache-{os.getuid()}"
    st = os.lstat(cache)
    assert stat.S_ISDIR(st.st_mode) and stat.S_IMODE(st.st_mode) == 0o700 and st.st_uid == os.getuid()


def test_a_cached_ssp_with_the_wrong_content_is_replaced_before_use(private_tmp):
    ssp_bytes, native, digest = _payload()
    name = f"{sp.sha256(ssp_bytes)}.ssp"
    for d in ("cosim-sweep-cache", f"cosim-sweep-cache-{os.getuid()}"):
        _plant(private_tmp / d, name, "not the SSP", mode=0o644)
    row = flight.run_flight(_desc(), ssp_bytes, native, digest)
    assert row["status"] == "ok", row["error"]
    with open(private_tmp / f"cosim-sweep-cache-{os.getuid()}" / name, "rb") as f:
        assert sp.sha256(f.read()) == sp.sha256(ssp_bytes)


def test_bytes_that_do_not_match_their_hash_are_refused(private_tmp):
    ssp_bytes, native, digest = _payload()
    row = flight.run_flight(_desc(), ssp_bytes, native + b"\0", digest)
    assert row["status"] == "failed" and "sha256" in row["error"], row["error"]
    with open(WIND_SSP, "rb") as f:
        row = flight.run_flight(_desc(), f.read(), native, digest)
    assert row["status"] == "failed" and "sha256" in row["error"], row["error"]


def test_a_cache_directory_that_is_a_link_or_another_users_is_refused_and_an_open_one_closed(private_tmp):
    ssp_bytes, native, digest = _payload()
    elsewhere = private_tmp / "elsewhere"
    elsewhere.mkdir(mode=0o777)
    cache = private_tmp / f"cosim-sweep-cache-{os.getuid()}"
    cache.symlink_to(elsewhere)
    row = flight.run_flight(_desc(), ssp_bytes, native, digest)
    assert row["status"] == "failed" and str(cache) in row["error"], row["error"]
    assert os.listdir(elsewhere) == []
    cache.unlink()
    cache.mkdir()
    os.chmod(cache, 0o777)
    if os.getuid() == 0:  # only root can give a directory to another user
        os.chown(cache, 12345, 12345)
        row = flight.run_flight(_desc(), ssp_bytes, native, digest)
        assert row["status"] == "failed" and str(cache) in row["error"], row["error"]
        assert os.listdir(cache) == []
        os.chown(cache, 0, 0)
    # This user's own directory, left open to all: closed to 0700 before anything goes in.
    row = flight.run_flight(_desc(), ssp_bytes, native, digest)
    assert row["status"] == "ok", row["error"]
    assert stat.S_IMODE(os.lstat(cache).st_mode) == 0o700


# --- Smaller ones: a :log range through 0, a foreign dataset to resume, too many runs. ---

def test_a_log_range_through_zero_is_a_clear_error():
    from cosim import UserError

    for text in ("0:1:3:log", "-1:1:3:log"):
        with pytest.raises(UserError, match="one sign, neither 0"):
            sp.parse_range(text, "--grid")
    assert sp.parse_range("1:100:3:log", "--grid") == ("1.0", "10.0", "100.0")
    p = cosim("sweep", "--ssp", SSP, "--grid", "plant.Jx=0:0.05:3:log", "--out", "/nonexistent/x")
    assert p.returncode == 2 and "Traceback" not in p.stderr and "neither 0" in p.stderr, p.stderr


def test_resume_into_a_dataset_of_another_ssp_is_refused(tmp_path):
    from cosim import UserError

    out = str(tmp_path / "theirs.parquet")
    theirs = _desc(ssp=WIND_SSP)
    writer = sweep.ResultsWriter(out)
    writer.add({"run_id": theirs.run_id, "ssp": theirs.ssp_name, "ssp_sha256": theirs.ssp_sha256, "seed": 1,
                "master": "native", "status": "ok"})
    writer.flush()
    with pytest.raises(UserError, match="another SSP or master"):
        sweep.run_sweep(SSP, [_desc()], out, resume=True, progress=False)
    assert len(sweep.read_results(out)) == 1
    (tmp_path / "junk.parquet").mkdir()
    (tmp_path / "junk.parquet" / "part-0.parquet").write_bytes(b"not parquet")
    with pytest.raises(UserError, match="not a dataset of sweep results"):
        sweep.run_sweep(SSP, [_desc()], str(tmp_path / "junk.parquet"), resume=True, progress=False)


def test_a_sweep_of_more_runs_than_the_cap_is_refused_before_its_list_is_built():
    import time

    from cosim import UserError

    base = _desc(seed=None)
    axes = [sp.parse_axis("plant.Jx=0.02:0.05:1000"), sp.parse_axis("plant.Jy=0.02:0.05:1000")]
    started = time.perf_counter()
    with pytest.raises(UserError, match=f"1000000 runs, more than {sp.MAX_RUNS}"):
        sp.expand(base, axes)
    assert time.perf_counter() - started < 1.0
    with pytest.raises(UserError, match="more seeds than a sweep runs"):
        sp.parse_seeds("1:10000000")
