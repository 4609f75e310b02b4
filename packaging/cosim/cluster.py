"""What a dask cluster needs before a sweep's first task, checked on every process that
unpickles a task: the scheduler (it deserialises the task graph) and each worker. dask pickles
functions by reference (`cosim.flight.run_batch`), so each of those processes must import this
package, at the same version and with the same source as this one (dask's "Manage
Environments": the same packages, ideally the same versions, everywhere). Each worker also runs
its own copy of the native master once, so a worker that cannot run it (another platform) is
found before any run. A cluster that lacks something is refused with a UserError that names
the part, the processes and the fix; nothing is submitted."""

import hashlib
import os
import subprocess
import time
import uuid

from . import UserError

DISTRIBUTION = "mixing-adaptive"  # the pip name of this package (pyproject.toml)
INSTALL = ("install the same mixing-adaptive package in the environment of every dask process "
           "(`pip install -e .` from the checkout, or its wheel) and restart them")
WORKER_WAIT = 30.0  # s: how long a scheduler may take to report its first worker
MASTER_CHECK_SECONDS = 120.0  # s: for every worker to run the master once, on a loaded machine


def identity():
    """This process's cosim package: its installed version and the SHA-256 of its sources
    (one hash over every module's name and bytes, in order)."""
    from importlib import metadata

    try:
        version = metadata.version(DISTRIBUTION)
    except metadata.PackageNotFoundError:
        version = None
    here = os.path.dirname(os.path.abspath(__file__))
    h = hashlib.sha256()
    for name in sorted(n for n in os.listdir(here) if n.endswith(".py")):
        with open(os.path.join(here, name), "rb") as f:
            h.update(name.encode() + b"\0" + f.read() + b"\0")
    return {"version": version, "source_sha256": h.hexdigest()}


def describe(ident):
    if ident["version"] is None:
        return f"cosim (not installed as {DISTRIBUTION}), source {ident['source_sha256'][:12]}"
    return f"{DISTRIBUTION} {ident['version']}, source {ident['source_sha256'][:12]}"


def _compare(where, theirs, ours):
    """A problem line for a process whose identity (or failure to report one) differs."""
    if isinstance(theirs, BaseException):
        return f"{where} cannot import the cosim package ({type(theirs).__name__}: {theirs})"
    if theirs != ours:
        return f"{where} has {describe(theirs)}, this command {describe(ours)}"
    return None


def check_package(client):
    """Refuses a cluster whose scheduler or any worker lacks this package, or has another
    version or source of it. Returns the worker addresses."""
    ours = identity()
    try:
        client.wait_for_workers(1, timeout=WORKER_WAIT)
    except Exception:
        raise UserError(f"the dask scheduler {client.scheduler.address} has no worker after {WORKER_WAIT:.0f} s: "
                        "start `dask worker` processes for it")
    problems = []
    try:
        on_scheduler = client.run_on_scheduler(identity)
    except Exception as e:  # the scheduler could not unpickle the function: it lacks the package
        on_scheduler = e
    problems.append(_compare(f"the scheduler {client.scheduler.address}", on_scheduler, ours))
    on_workers = client.run(identity, on_error="return")
    for worker in sorted(on_workers):
        problems.append(_compare(f"worker {worker}", on_workers[worker], ours))
    problems = [p for p in problems if p]
    if problems:
        raise UserError("the dask cluster cannot run this sweep:\n  " + "\n  ".join(problems) + f"\n  fix: {INSTALL}")
    return sorted(on_workers)


def master_identity(native_bytes, native_digest):
    """On a worker: the SHA-256 of the copy of the native master it runs, once it has run it
    (`--help`); raises if the copy differs or does not run here."""
    from . import flight

    path = flight.own_program(native_bytes, native_digest)
    p = subprocess.run([path, "--help"], capture_output=True, timeout=60)
    if p.returncode:
        raise RuntimeError(f"`cosim-native --help` exited with status {p.returncode}: "
                           f"{p.stderr.decode('utf-8', 'replace').strip()[:200]}")
    with open(path, "rb") as f:
        return hashlib.sha256(f.read()).hexdigest()


def _result_unless_gone(client, worker, future, deadline):
    """The check's answer from `worker`, or None once the worker has left the cluster (a task
    pinned to it would wait for it for ever)."""
    from dask.distributed import TimeoutError as DaskTimeout

    while True:
        try:
            return future.result(timeout=1.0)
        except (DaskTimeout, TimeoutError):
            if worker not in client.scheduler_info(n_workers=-1)["workers"]:
                future.cancel()
                return None
            if time.monotonic() > deadline:
                raise TimeoutError(f"no answer in {MASTER_CHECK_SECONDS:.0f} s")


def check_master(client, workers, native_future, native_digest):
    """Refuses a cluster any of whose workers cannot run the native master shipped to it, or
    runs one with another hash."""
    futures = {w: client.submit(master_identity, native_future, native_digest, workers=[w], allow_other_workers=False,
                                pure=False, key=f"cosim-master-check-{i}-{uuid.uuid4().hex[:12]}")
               for i, w in enumerate(workers)}
    problems = []
    deadline = time.monotonic() + MASTER_CHECK_SECONDS
    for worker, future in futures.items():
        try:
            digest = _result_unless_gone(client, worker, future, deadline)
        except Exception as e:
            problems.append(f"worker {worker} cannot run the native master ({type(e).__name__}: {e})")
            continue
        if digest is None:  # the worker left the cluster: it runs no task of this sweep
            continue
        if digest != native_digest:
            problems.append(f"worker {worker} runs a native master of sha256 {digest[:16]}..., not {native_digest[:16]}...")
    if problems:
        raise UserError("the dask cluster cannot run this sweep:\n  " + "\n  ".join(problems) +
                        "\n  fix: workers on Linux x86-64 with glibc (the native master's platform), or --master fmpy")
