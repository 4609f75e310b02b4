"""Batched sweeps: `cosim-native --batch` flies many runs in one process with the same doubles
as a fresh process each, its streaming metrics equal metrics.py's (the tolerance is stated and
measured here), a master process that crashes fails only the runs it had not answered, which
are flown again one by one, and a real multi-process cluster (a `dask scheduler` and two `dask
worker` processes over TCP on loopback) loses no run when one of its workers is killed."""

import math
import os
import signal
import socket
import stat
import subprocess
import sys
import time

import numpy as np
import pytest

from conftest import NATIVE_BIN, ROOT, SSP
from cosim import flight, sweep, sweep_spec as sp

PYTHON = sys.executable
METRICS = sweep.metric_names()
# The RMS errors: numpy's mean sums pairwise, the master's streaming sums are compensated; both
# are within a few units in the last place (ulp) of the exact sum. max_tilt: numpy's own cos and
# arccos against the C library's. Over the robustness map's 1200 flights the largest differences
# were 2 ulp (RMS, in 18 % of the flights) and 1 ulp (max_tilt, in 31 flights). Every other
# metric: bit for bit.
TOLERANCE_ULPS = {"xy_rms": 4, "z_rms": 4, "max_tilt": 2}


def _payload():
    with open(SSP, "rb") as f:
        ssp_bytes = f.read()
    with open(NATIVE_BIN, "rb") as f:
        native = f.read()
    return ssp_bytes, native, sp.sha256(native)


def _desc(overrides, stop_time, seed=1):
    base = sweep.describe_base(SSP, "native", 0.001, stop_time)
    return sp.RunDescription(base.ssp_name, base.ssp_sha256, tuple(overrides), seed, "native", 0.001, stop_time)


# Nominal (adaptive, noise), saturating (a low PWM limit) and diverging (1/J = 1 on candidate 7:
# tips over, then the master's step is refused), and one the plant refuses (a failed row).
FLIGHTS = {
    "nominal": _desc(["plant.noise_position_std=0.001", "plant.noise_rate_std=0.01"], 21.0),
    "saturating": _desc(["controller.pwm_max=0.0289", "plant.noise_position_std=0.001"], 21.0),
    "diverging": _desc(["plant.Jx=1.0", "plant.Jy=1.0", "controller.adaptive=false", "controller.fixed_candidate=7"],
                       None),
    "refused": _desc(["plant.Jx=-1"], 1.0),
}


@pytest.fixture(scope="module")
def batched():
    """The four flights in one batch process, and each in a batch process of its own."""
    payload = _payload()
    descs = list(FLIGHTS.values())
    together, used = flight.run_batch(descs, *payload)
    alone = [flight.run_batch([d], *payload)[0][0] for d in descs]
    return dict(zip(FLIGHTS, together)), dict(zip(FLIGHTS, alone)), used


def test_a_batch_gives_the_same_doubles_as_a_fresh_process_per_run(batched):
    together, alone, used = batched
    for name in FLIGHTS:
        a, b = together[name], alone[name]
        assert a["status"] == b["status"] and a["error"] == b["error"], name
        for m in METRICS:
            assert np.array_equal(a[m], b[m], equal_nan=True), (name, m)
    assert [together[n]["status"] for n in FLIGHTS] == ["ok", "ok", "diverged", "failed"]
    assert "Jx" in together["refused"]["error"] and "at t = " in together["diverging"]["error"]
    assert 0.05 < together["saturating"]["sat_fraction"] < 0.9
    assert used["seconds"] > 0 and used["child_rss_mb"] > 0


def _ulps(a, b):
    return abs(int(np.float64(a).view(np.int64)) - int(np.float64(b).view(np.int64)))


def test_the_master_s_metrics_equal_metrics_py_s_on_the_same_flights(batched):
    """metrics.py on every row piped out of a process per run (`--batch off`) against the
    master's streaming metrics of the same flights."""
    together, _, _ = batched
    ssp_bytes, native, digest = _payload()
    worst = 0
    for name, desc in FLIGHTS.items():
        piped = flight.run_flight(desc, ssp_bytes, native, digest)
        streamed = together[name]
        assert piped["status"] == streamed["status"], name
        for m in METRICS:
            a, b = piped[m], streamed[m]
            if m in TOLERANCE_ULPS and not math.isnan(a):
                worst = max(worst, _ulps(a, b))
                assert _ulps(a, b) <= TOLERANCE_ULPS[m], (name, m, a, b)
            else:
                assert np.array_equal(a, b, equal_nan=True), (name, m, a, b)
    print(f"largest difference of the RMS errors and max_tilt: {worst} ulp")


def _crashing_master(tmp_path):
    """A master that crashes (SIGKILL) in any batch of more than one run, after answering the
    first: the real one, on the first line of its input only."""
    script = tmp_path / "crashing-master"
    script.write_text(f"""#!/bin/sh
input=$(cat)
n=$(printf '%s\\n' "$input" | grep -c .)
if [ "$n" -gt 1 ]; then
    printf '%s\\n' "$input" | head -n 1 | {NATIVE_BIN} "$@"
    kill -9 $$
fi
printf '%s\\n' "$input" | exec {NATIVE_BIN} "$@"
""")
    script.chmod(script.stat().st_mode | stat.S_IXUSR)
    data = script.read_bytes()
    return data, sp.sha256(data)


def test_a_crashed_master_fails_only_the_rest_of_its_batch_which_is_flown_again_one_by_one(tmp_path):
    descs = [_desc(["plant.noise_position_std=0.001"], 0.5, seed) for seed in (1, 2, 3)]
    with open(SSP, "rb") as f:
        ssp_bytes = f.read()
    data, digest = _crashing_master(tmp_path)
    rows, _ = flight.run_batch(descs, ssp_bytes, data, digest)
    assert [r["run_id"] for r in rows] == [d.run_id for d in descs]
    assert [r["status"] for r in rows] == ["ok"] * 3, [r["error"] for r in rows]
    reference, _ = flight.run_batch(descs, *_payload())
    for a, b in zip(rows, reference):
        for m in METRICS:
            assert np.array_equal(a[m], b[m], equal_nan=True), m


def _children(pid):
    """The child processes of `pid` (of any of its threads: dask runs tasks in a thread)."""
    out = []
    try:
        for tid in os.listdir(f"/proc/{pid}/task"):
            with open(f"/proc/{pid}/task/{tid}/children") as f:
                out += f.read().split()
    except OSError:
        pass
    return out


def _free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


# The dask command of this environment with the cosim package made unimportable: its path
# (the editable install's) taken out of sys.path, and checked gone.
WITHOUT_PACKAGE = """
import importlib.util, os, sys
package_dir = os.path.realpath(sys.argv.pop(1))
sys.path[:] = [p for p in sys.path if os.path.realpath(p or ".") != package_dir]
assert importlib.util.find_spec("cosim") is None, "cosim is still importable"
from dask.cli import run_cli
sys.argv[0] = "dask"
run_cli()
"""


def _dask(*args, log, package=True):
    """A `dask` process as dask documents them: no PYTHONPATH, no project path. It imports
    the cosim package from the environment (installed there, as dask asks of every process
    of a cluster), or, with package=False, cannot import it at all."""
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    if package:
        command = [os.path.join(os.path.dirname(PYTHON), "dask"), *args]
    else:
        command = [PYTHON, "-c", WITHOUT_PACKAGE, os.path.join(ROOT, "packaging"), *args]
    return subprocess.Popen(command, stdout=log, stderr=subprocess.STDOUT, env=env, start_new_session=True, cwd="/")


def _stop(p):
    if p.poll() is None:
        os.killpg(p.pid, signal.SIGTERM)
        try:
            p.wait(10)
        except subprocess.TimeoutExpired:
            os.killpg(p.pid, signal.SIGKILL)
            p.wait()


def test_a_multi_process_cluster_loses_no_run_when_a_worker_is_killed(tmp_path):
    """`dask scheduler` and two `dask worker` processes over TCP on loopback, used through
    `python -m cosim sweep --scheduler`. One worker is killed (SIGKILL) while it flies a batch:
    the scheduler gives that batch to the other worker, and every run has one row, equal to
    the same run flown on its own."""
    from dask.distributed import Client

    port = _free_port()
    address = f"tcp://127.0.0.1:{port}"
    log = open(tmp_path / "cluster.log", "w")
    procs = [_dask("scheduler", "--host", "127.0.0.1", "--port", str(port), "--no-dashboard", log=log)]
    try:
        for _ in range(2):
            procs.append(_dask("worker", address, "--nthreads", "1", "--no-nanny", "--no-dashboard",
                               "--host", "127.0.0.1", log=log))
        with Client(address, timeout=30) as client:
            client.wait_for_workers(2, timeout=60)
            pids = client.run(os.getpid)
            out = tmp_path / "killed.parquet"
            # 24 flights of 30 s in batches of 4: six tasks, three a worker.
            args = [PYTHON, "-m", "cosim", "sweep", "--ssp", SSP, "--native", NATIVE_BIN, "--stop-time", "30",
                    "--grid", "plant.Jx,plant.Jy=0.02,0.03,0.04,0.05", "--grid", "controller.adaptive=true,false",
                    "--seeds", "1:3", "--set", "plant.noise_position_std=0.001", "--batch", "4",
                    "--scheduler", address, "--out", str(out), "--no-progress"]
            started = time.monotonic()
            sweep_proc = subprocess.Popen(args, cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
            victim, lost = None, []
            while victim is None and time.monotonic() - started < 60 and sweep_proc.poll() is None:
                # Batches only: the cluster check's own tasks (flights-... are the sweep's).
                busy = {w: [k for k in keys if str(k).startswith("flights-")]
                        for w, keys in client.processing().items()}
                busy = {w: keys for w, keys in busy.items() if keys}
                # A worker whose master process is flying its batch: killed then.
                flying = [w for w in sorted(busy) if _children(pids[w])]
                if flying:
                    victim = flying[0]
                    lost = [str(k) for k in busy[victim]]
                    os.kill(pids[victim], signal.SIGKILL)
                time.sleep(0.01)
            stdout, stderr = sweep_proc.communicate(timeout=120)
            elapsed = time.monotonic() - started
        assert sweep_proc.returncode == 0, stderr
        assert victim is not None, "the sweep ended before a worker could be killed"
        assert "ran 24, skipped 0" in stdout and '"ok": 24' in stdout, stdout
        table = sweep.read_results(str(out)).to_pylist()
        ids = [r["run_id"] for r in table]
        assert len(ids) == len(set(ids)) == 24  # none lost, none twice
        # The batches the killed worker held were flown again, by the other worker.
        by_id = {r["run_id"]: r for r in table}
        firsts = [key.split("-")[1] for key in lost]
        assert firsts and all(not by_id[f]["worker"].endswith(f":{pids[victim]}") for f in firsts)
        # The rows of the re-run batch(es) and every other row: the same doubles as each run
        # flown on its own from this process.
        reference = {r["run_id"]: r for r in sweep.run_serial(SSP, [sweep.description_of(r) for r in table],
                                                               NATIVE_BIN)}
        for r in table:
            for m in METRICS:
                assert np.array_equal(r[m], reference[r["run_id"]][m], equal_nan=True), m
        print(f"killed {victim} while it flew {lost}; the sweep took {elapsed:.1f} s; every row identical to "
              "the same run flown again")
    finally:
        for p in reversed(procs):
            _stop(p)
        log.close()


def _cluster(tmp_path, name, scheduler_package, worker_package):
    port = _free_port()
    address = f"tcp://127.0.0.1:{port}"
    log = open(tmp_path / f"{name}.log", "w")
    procs = [_dask("scheduler", "--host", "127.0.0.1", "--port", str(port), "--no-dashboard", log=log,
                   package=scheduler_package)]
    for _ in range(2):
        procs.append(_dask("worker", address, "--nthreads", "1", "--no-nanny", "--no-dashboard", "--host", "127.0.0.1",
                           log=log, package=worker_package))
    return address, procs, log


@pytest.mark.parametrize("scheduler_package, worker_package, refused", [
    (True, True, None),  # the reproduction: 4 of 4 ok
    (False, True, "the scheduler"),
    (True, False, "worker tcp://127.0.0.1:"),
])
def test_a_cluster_started_as_dask_documents_runs_the_sweep_or_is_refused_naming_what_it_lacks(
        tmp_path, scheduler_package, worker_package, refused):
    from dask.distributed import Client

    address, procs, log = _cluster(tmp_path, "cluster", scheduler_package, worker_package)
    try:
        with Client(address, timeout=30) as client:
            client.wait_for_workers(2, timeout=60)
        out = tmp_path / "x.parquet"
        args = [PYTHON, "-m", "cosim", "sweep", "--ssp", SSP, "--native", NATIVE_BIN, "--stop-time", "2",
                "--grid", "controller.adaptive=true,false", "--seeds", "1:2", "--scheduler", address,
                "--out", str(out), "--no-progress"]
        p = subprocess.run(args, cwd=ROOT, capture_output=True, text=True, timeout=300)
    finally:
        for proc in reversed(procs):
            _stop(proc)
        log.close()
    if refused is None:
        assert p.returncode == 0, p.stderr
        assert '"ok": 4' in p.stdout, p.stdout
        return
    assert p.returncode == 2, (p.stdout, p.stderr)
    assert "cannot import the cosim package" in p.stderr and refused in p.stderr, p.stderr
    assert "pip install -e ." in p.stderr, p.stderr
    assert len(sweep.read_results(str(out))) == 0  # refused before any run
