"""Parameter sweeps on dask.distributed: the run descriptions become tasks on workers (a
LocalCluster of one single-threaded process per core by default, or any scheduler by its
address), and each finished task's rows are appended to a Parquet dataset, with a progress bar
in flights/min. Through the native master a task flies a batch of runs in one `cosim-native
--batch` process (flight.run_batch), sized from a measured flight time so that it lasts about
BATCH_SECONDS; through fmpy (or with batch=None) a task is one run (flight.run_flight).
`run_sweep` is the API; `python -m cosim sweep` the command line (see __main__.py)."""

import json
import os
import time
import uuid

import numpy as np

from . import UserError, cluster, flight, paths
from .dataset_lock import DatasetLock
from .sweep_spec import MAX_RUNS, RunDescription, sha256

DESCRIPTION = [("run_id", "string"), ("ssp", "string"), ("ssp_sha256", "string"), ("overrides", "string"),
               ("seed", "int64"), ("master", "string"), ("master_version", "string"), ("step", "float64"),
               ("stop_time", "float64"), ("description_sha256", "string")]
STATUS = [("status", "string"), ("error", "string"), ("worker", "string"), ("wall_time", "float64")]
DEFAULT_NATIVE = paths.NATIVE
BATCH_SECONDS = 1.5  # what a batch task should last: long beside the scheduler's ~1 ms a task
MAX_BATCH = 500
DEFAULT_MEMORY_LIMIT = "2GiB"  # per LocalCluster worker: its nanny restarts a worker beyond it


def metric_names():
    """The metric columns, in order (from the one definition in metrics.py)."""
    from . import metrics

    return list(metrics.flight_metrics({"time": np.empty(0)}, 1.0, 0.0, 0.0, True))


def schema():
    import pyarrow as pa

    fields = DESCRIPTION + [(m, "float64") for m in metric_names()] + STATUS
    return pa.schema([(n, getattr(pa, t)()) for n, t in fields])


class ResultsWriter:
    """A Parquet dataset (a directory of part files): every flush writes the rows gathered so
    far as one more complete part file (written aside, then renamed), so an interrupted sweep
    leaves readable results that `--resume` continues from."""

    def __init__(self, path, flush_rows=64, flush_seconds=5.0, proofs=None):
        self.path = path
        self.proofs = proofs or {}  # run_id -> its description_sha256, stamped on its row
        self.rows = []
        self.flush_rows, self.flush_seconds = flush_rows, flush_seconds
        self.last = time.monotonic()
        if os.path.isfile(path):
            raise UserError(f"{path} is a file; the results are a Parquet directory (dataset)")
        os.makedirs(path, exist_ok=True)

    def add(self, row):
        self.add_batch([row])

    def add_batch(self, rows):
        """A task's rows, together: a part file holds whole batches (resume continues from
        batch boundaries)."""
        for row in rows:
            row["description_sha256"] = self.proofs.get(row["run_id"])
        self.rows.extend(rows)
        if len(self.rows) >= self.flush_rows or time.monotonic() - self.last >= self.flush_seconds:
            self.flush()

    def flush(self):
        import pyarrow as pa
        import pyarrow.parquet as pq

        self.last = time.monotonic()
        if not self.rows:
            return
        table = pa.Table.from_pylist(self.rows, schema=schema())
        name = f"part-{time.time_ns():020d}-{uuid.uuid4().hex[:8]}.parquet"
        tmp = os.path.join(self.path, "." + name + ".tmp")
        pq.write_table(table, tmp)
        os.replace(tmp, os.path.join(self.path, name))
        self.rows = []


def read_results(path):
    """The results so far as a pyarrow Table (empty when there are none)."""
    import pyarrow.parquet as pq

    parts = sorted(f for f in os.listdir(path) if f.endswith(".parquet")) if os.path.isdir(path) else []
    if not parts:
        return schema().empty_table()
    return pq.read_table(path, schema=schema())


def done_ids(path):
    return set(read_results(path).column("run_id").to_pylist())


def _resumable(path, runs, master_sha256):
    """The run ids already in `path`, which must hold results of this SSP through this master
    binary, each row matching its description (a resumed sweep appends to it: rows of another
    system, of another build of the master, or edited would mix in unnoticed)."""
    try:
        table = read_results(path)
    except Exception as e:  # pyarrow: not Parquet, or another schema
        raise UserError(f"--resume: {path} is not a dataset of sweep results ({type(e).__name__}: {e})")
    theirs = set(zip(table.column("ssp_sha256").to_pylist(), table.column("master").to_pylist()))
    ours = (runs[0].ssp_sha256, runs[0].master)
    foreign = theirs - {ours}
    if foreign:
        sha, master = sorted(foreign, key=str)[0]
        raise UserError(f"--resume: {path} holds runs of another SSP or master (sha256 {str(sha)[:16]}..., {master}), "
                        f"not of this one ({ours[0][:16]}..., {ours[1]}): choose another --out")
    bad = [r for r in table.to_pylist() if not _row_matches(r, master_sha256)]
    if bad:
        raise UserError(f"--resume: {len(bad)} row(s) of {path} do not match their run description (the first: run "
                        f"{bad[0]['run_id']}): flown by another build of the master, or edited since; "
                        "choose another --out")
    return set(table.column("run_id").to_pylist())


def _row_matches(row, master_sha256):
    """Whether the row's description, with this sweep's master, gives its run_id and its
    description_sha256 again."""
    desc = description_of(row)
    return desc.run_id == row["run_id"] and desc.proof(master_sha256) == row["description_sha256"]


def master_sha256(master, native_digest):
    """What identifies the master: the native binary's SHA-256; for fmpy, one over fmpy's
    version and this package's sources (cluster.identity, the same on every worker)."""
    if master == "native":
        return native_digest
    import fmpy

    return sha256(f"fmpy {fmpy.__version__}\0cosim {cluster.identity()['source_sha256']}".encode())


def describe_base(ssp_path, master, step=0.001, stop_time=None, overrides=()):
    """The description every run of a sweep starts from: the SSP by name and content hash."""
    if not os.path.isfile(ssp_path):
        raise UserError(f"system description not found: {ssp_path} (build it with packaging/build_fmus.sh)")
    if master not in ("native", "fmpy"):
        raise UserError(f"unknown master '{master}' (native or fmpy)")
    if not (np.isfinite(step) and step > 0):
        raise UserError(f"--step must be a positive number of seconds, got {step}")
    if stop_time is not None and not (np.isfinite(stop_time) and stop_time > 0):
        raise UserError(f"--stop-time must be a positive number of seconds, got {stop_time}")
    with open(ssp_path, "rb") as f:
        digest = sha256(f.read())
    name = os.path.splitext(os.path.basename(ssp_path))[0]
    return RunDescription(name, digest, tuple(overrides), None, master, float(step),
                          None if stop_time is None else float(stop_time))


def check_names(ssp_path, runs):
    """Refuses, before any run, an override that names no parameter or input of the system."""
    roles = flight.Roles(ssp_path)
    for run in runs[:1] + runs[-1:]:
        for item in run.overrides:
            key = item.partition("=")[0]
            if key not in roles.types:
                raise UserError(f"override '{item}': the system has no parameter or input '{key}'")
    return roles


def check_settings(roles, settings, seeded):
    """Refuses, before any run, settings whose value would not be the one flown. `settings`:
    (where it comes from, "component.name=value" or "component.name") for every parameter a
    sweep sets, fixed or swept; `seeded`: whether --seeds sets the seed parameters. Refused: a
    name the system lacks, an input a connection sets every step, one name set twice, and a
    seed parameter beside --seeds."""
    from . import overrides

    first = {}
    for origin, text in settings:
        key = text.partition("=")[0]
        if key not in roles.types:
            raise UserError(f"override '{text}': the system has no parameter or input '{key}'")
        why = overrides.fed(key, roles.system)
        if why:
            raise UserError(f"{origin}: {why}")
        if seeded and key in roles.seeds:
            raise UserError(f"{origin} sets {key}, which --seeds sets for every run: give the seed one way")
        if key in first:
            raise UserError(f"{key} is set twice ({first[key]} and {origin}): one would silently replace the other")
        first[key] = origin


def _payload(ssp_path, master, native):
    with open(ssp_path, "rb") as f:
        ssp_bytes = f.read()
    if master != "native":
        return ssp_bytes, None, None
    if not os.path.isfile(native):
        raise UserError(f"native master not found: {native} (build it with packaging/build_fmus.sh)")
    with open(native, "rb") as f:
        native_bytes = f.read()
    return ssp_bytes, native_bytes, sha256(native_bytes)


def run_serial(ssp_path, runs, native=DEFAULT_NATIVE, batch=True):
    """The same flights from this process, one after the other (the reference for the sweep):
    through the native master as one batch (batch=True) or a process each, as the sweep's
    path; through fmpy, in this process."""
    masters = {r.master for r in runs}
    payloads = {m: _payload(ssp_path, m, native) for m in masters}
    native_runs = [r for r in runs if r.master == "native"]
    rows = {}
    if batch and native_runs:
        rows = {row["run_id"]: row for row in flight.run_batch(native_runs, *payloads["native"])[0]}
    return [rows[r.run_id] if r.run_id in rows else flight.run_flight(r, *payloads[r.master]) for r in runs]


def run_sweep(ssp_path, runs, out, scheduler=None, workers=None, native=DEFAULT_NATIVE, resume=False, progress=True,
              client=None, batch="auto", memory_limit=DEFAULT_MEMORY_LIMIT, stats=None):
    """Runs the descriptions on dask and appends one row per run to the Parquet dataset `out`,
    which it holds locked for its whole life (one writer per dataset). `scheduler`: address of
    an existing cluster; else a LocalCluster with `workers` processes (default: one per core)
    of at most `memory_limit` each, or the given `client`. The cluster is checked before the
    first run (cluster.py): a scheduler or worker that cannot run the tasks is refused.
    `resume`: skip the runs already in `out` (each row checked against its description).
    `batch` (native master): "auto" (sized from the first batches' flight time), a number of
    runs a task, or None (a task and a process per run, the fmpy path's way). `stats`: a dict
    to fill with the batch size and the workers' peak memory (None where unknown). Returns
    (rows run now, runs skipped)."""
    if not runs:
        return 0, 0
    if len(runs) > MAX_RUNS:
        raise UserError(f"the sweep lists {len(runs)} runs, more than {MAX_RUNS}: split it into several sweeps")
    if len({(r.ssp_sha256, r.master) for r in runs}) != 1:
        raise UserError("one sweep runs one SSP through one master")
    ids = [r.run_id for r in runs]
    if len(set(ids)) != len(ids):
        raise UserError("the sweep lists the same run twice (same SSP, overrides and seed)")
    ssp_bytes, native_bytes, native_digest = _payload(ssp_path, runs[0].master, native)
    proof_master = master_sha256(runs[0].master, native_digest)
    with DatasetLock(out):
        if not resume and done_ids(out):
            raise UserError(f"{out} already holds results: pass --resume to continue it, or choose another --out")
        skip = _resumable(out, runs, proof_master) if resume else set()
        todo = [r for r in runs if r.run_id not in skip]
        if not todo:
            return 0, len(runs)
        writer = ResultsWriter(out, proofs={r.run_id: r.proof(proof_master) for r in todo})
        own = None
        if client is None:
            from dask.distributed import Client, LocalCluster

            if scheduler:
                try:
                    client = own = Client(scheduler, timeout=cluster.WORKER_WAIT)
                except (OSError, TimeoutError, ValueError) as e:
                    raise UserError(f"cannot reach the dask scheduler {scheduler} ({type(e).__name__}: {e}): "
                                    "start one with `dask scheduler`, or leave out --scheduler for a LocalCluster")
            else:
                own = Client(LocalCluster(n_workers=workers or os.cpu_count() or 1, threads_per_worker=1,
                                          processes=True, dashboard_address=None, memory_limit=memory_limit))
                client = own
        try:
            names = cluster.check_package(client)
            # The FMUs and the master go to every worker once, as bytes: no shared filesystem.
            # Unique keys (hash=False): with content-hashed keys, a sweep that ships the same
            # bytes as the one before it could find them released under it ("Could not find
            # data"), and lose every run.
            ssp_future = client.scatter(ssp_bytes, broadcast=True, hash=False)
            native_future = None
            if native_bytes is not None:
                native_future = client.scatter(native_bytes, broadcast=True, hash=False)
                cluster.check_master(client, names, native_future, native_digest)
            shipped = (ssp_future, native_future, native_digest)
            if runs[0].master == "native" and batch is not None:
                done = _submit_batches(client, todo, shipped, writer, progress, batch, {} if stats is None else stats)
            else:
                done = _submit(client, todo, shipped, writer, progress)
            return done, len(runs) - len(todo)
        finally:
            writer.flush()
            if own is not None:
                local = own.cluster
                own.close()
                if local is not None:
                    local.close()


def _submit(client, todo, shipped, writer, progress):
    from dask.distributed import as_completed

    futures = [client.submit(flight.run_flight, r, *shipped, key=f"flight-{r.run_id}", pure=False, retries=0)
               for r in todo]
    bar = _bar(len(futures), progress)
    n = 0
    try:
        for future in as_completed(futures):
            try:
                row = future.result()
            except Exception as e:  # the worker process itself died: still one row
                row = _lost(todo[futures.index(future)], e)
            writer.add(row)
            n += 1
            bar.update(1)
    finally:
        bar.close()
    return n


def _batch_size(per_flight, remaining, workers):
    """Runs a task: about BATCH_SECONDS of flights, and at least two tasks a worker for what
    remains (so that the last ones end together)."""
    size = int(round(BATCH_SECONDS / max(per_flight, 1e-6)))
    size = min(size, -(-remaining // (2 * max(workers, 1))))
    return max(1, min(size, MAX_BATCH))


def _submit_batches(client, todo, shipped, writer, progress, batch, stats):
    """Batches of runs as tasks (flight.run_batch), two tasks a worker in flight. With
    batch="auto", the first task of each worker flies 2 runs, and every further batch is sized
    from the flights measured so far (their tasks' time per flight, see _batch_size). A batch
    whose worker died is re-run by the scheduler (dask's allowed-failures); one that keeps
    killing workers comes back as one failed row per run."""
    from dask.distributed import as_completed

    batches = {}
    pending = list(todo)
    measured = {"seconds": 0.0, "flights": 0}

    def workers():
        return max(1, len(client.nthreads()))

    def size_now(n_workers):
        if batch != "auto":
            return max(1, int(batch))
        if not measured["flights"]:
            return 2
        return _batch_size(measured["seconds"] / measured["flights"], len(pending), n_workers)

    def submit(queue):
        size = size_now(workers())
        descs = pending[:size]
        del pending[:size]
        future = client.submit(flight.run_batch, descs, *shipped,
                               key=f"flights-{descs[0].run_id}-{len(descs)}-{uuid.uuid4().hex[:8]}", pure=False,
                               retries=0)
        batches[future] = descs
        stats["batch_size"] = max(stats.get("batch_size") or 0, size)
        if queue is not None:
            queue.add(future)
        return future

    stats.update({"batch_size": None, "tasks": 0, "worker_rss_mb": None, "master_rss_mb": None})
    first = [submit(None) for _ in range(2 * workers()) if pending]
    queue = as_completed(first)
    bar = _bar(len(todo), progress)
    n, started = 0, time.monotonic()
    try:
        for future in queue:
            descs = batches.pop(future)
            try:
                rows, used = future.result()
            except Exception as e:  # the batch killed its workers, or was lost with them
                rows, used = [_lost(d, e) for d in descs], {}
            if "seconds" in used:
                measured["seconds"] += used["seconds"]
                measured["flights"] += len(descs)
            in_flight = len(batches)
            while pending and in_flight < 2 * workers():
                submit(queue)
                in_flight += 1
            writer.add_batch(rows)
            stats["tasks"] += 1
            for key, measured_key in (("worker_rss_mb", "rss_mb"), ("master_rss_mb", "child_rss_mb")):
                stats[key] = _known_max(stats[key], used.get(measured_key))
            n += len(rows)
            bar.update(len(rows))
            elapsed = time.monotonic() - started
            if elapsed > 0:
                bar.set_postfix_str(f"{60.0 * n / elapsed:.0f} flights/min, batch {stats['batch_size']}", refresh=False)
    finally:
        bar.close()
    stats["flights_per_min"] = 60.0 * n / max(time.monotonic() - started, 1e-9)
    return n


def _known_max(known, value):
    """The larger of two peak memories, either of which may be unknown (None)."""
    if value is None:
        return known
    return value if known is None else max(known, value)


def _lost(desc, error):
    """The row of a run whose worker died under it (the task raised on the scheduler's side)."""
    return {"run_id": desc.run_id, "ssp": desc.ssp_name, "ssp_sha256": desc.ssp_sha256,
            "overrides": "\n".join(desc.overrides), "seed": desc.seed, "master": desc.master, "step": desc.step,
            "stop_time": desc.stop_time, "status": "failed", "error": f"task lost: {type(error).__name__}: {error}"}


def _bar(total, enabled):
    from tqdm import tqdm

    return tqdm(total=total, unit="flight", disable=not enabled, smoothing=0.1)


def description_of(row):
    """The RunDescription recorded in a result row (to rerun it exactly)."""
    return RunDescription(row["ssp"], row["ssp_sha256"], tuple(row["overrides"].split("\n")) if row["overrides"] else (),
                          row["seed"], row["master"], row["step"], row["stop_time"])


# What a row's status means: a result (the flight was flown, and its metrics say how it went:
# a map's diverged flights are what it measures) or a failure (no flight: a refused setting, a
# master or worker that died).
RESULTS = ("ok", "diverged")
FAILURES = ("failed",)


def counts(rows):
    """Rows by status."""
    out = {}
    for r in rows:
        out[r["status"]] = out.get(r["status"], 0) + 1
    return out


def summarize(rows):
    """Counts by status, for the command's last line."""
    return json.dumps(counts(rows), sort_keys=True)
