"""Sweep throughput: flights per minute of the paper's 93 s square through the native master on
a dask LocalCluster of 1 and of 2 worker processes, for both paths: batches of runs in one
`cosim-native --batch` process a task (the sweep's default), and a task and a process per flight
(`--batch off`). The cluster's start and one warm-up task per worker are not
timed: the time is from the first submission to the last row written. Then the robustness map
(1200 flights) from its one command, timed whole (cluster start included). The table goes into
docs/src/performance.md between its bench_sweep markers (--no-write: print only).
`--flights N` (per-flight path, default 40), `--batch-flights N` (batch path, default 160),
`--workers 1,2`, `--no-map`."""

import argparse
import dataclasses
import os
import re
import subprocess
import sys
import tempfile
import time

from cosim import sweep, sweep_spec as sp

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)

BOOK = os.path.join(ROOT, "docs", "src", "performance.md")
BEGIN, END = "<!-- bench_sweep.py writes this table: begin -->", "<!-- bench_sweep.py: end -->"


def _runs(base, n, first_seed):
    # Different noise seeds, so every flight is a distinct run (no caching anywhere).
    noise = ["plant.noise_position_std=0.001", "plant.noise_rate_std=0.01"]
    return sp.expand(base, seeds=tuple(range(first_seed, first_seed + n)), fixed=noise)


def _cpu_seconds():
    """CPU time of this process and of its finished children (user + system)."""
    import resource

    return sum(resource.getrusage(who).ru_utime + resource.getrusage(who).ru_stime
               for who in (resource.RUSAGE_SELF, resource.RUSAGE_CHILDREN))


def measure(ssp, workers, flights, batch):
    """Flights/min on a LocalCluster of `workers` processes (batch: "auto" or None)."""
    from dask.distributed import Client, LocalCluster

    base = sweep.describe_base(ssp, "native")
    sweep._package_on_path()
    with LocalCluster(n_workers=workers, threads_per_worker=1, processes=True, dashboard_address=None) as cluster, \
            Client(cluster) as client:
        out = tempfile.mkdtemp(prefix="bench-sweep-")
        warm = _runs(dataclasses.replace(base, stop_time=1.0), workers, 10_000)
        sweep.run_sweep(ssp, warm, os.path.join(out, "warm"), client=client, progress=False, batch=None)
        runs = _runs(base, flights, 1)
        stats = {}
        cpu = sum(client.run(_cpu_seconds).values()) + _cpu_seconds()
        started = time.perf_counter()
        done, _ = sweep.run_sweep(ssp, runs, os.path.join(out, "timed"), client=client, progress=False, batch=batch,
                                  stats=stats)
        elapsed = time.perf_counter() - started
        cpu = sum(client.run(_cpu_seconds).values()) + _cpu_seconds() - cpu
        rows = sweep.read_results(os.path.join(out, "timed")).to_pylist()
    bad = sum(r["status"] != "ok" for r in rows)
    rate = 60.0 * done / elapsed
    path = "batch" if batch else "per flight"
    size = f", batches of {stats.get('batch_size')}" if batch else ""
    print(f"{path}, {workers} worker(s): {done} flights of 93 s in {elapsed:.1f} s = {rate:.1f} flights/min{size}"
          f"{f' ({bad} not ok)' if bad else ''}; {cpu / done:.3f} CPU s a flight (workers, masters, client)",
          flush=True)
    stats["cpu_per_flight"] = cpu / done
    return rate, stats.get("batch_size"), stats


def robustness_map():
    """The 1200-flight map's one command (what packaging/robustness_map.sh runs), timed whole."""
    out = tempfile.mkdtemp(prefix="bench-map-")
    args = [sys.executable, "-m", "cosim", "robustness-map", "--out", os.path.join(out, "map.parquet"), "--figure",
            os.path.join(out, "map.png"), "--no-progress"]
    started = time.perf_counter()
    p = subprocess.run(args, cwd=ROOT, capture_output=True, text=True)
    elapsed = time.perf_counter() - started
    if p.returncode:
        raise SystemExit(f"the robustness map failed:\n{p.stderr}")
    print(p.stdout, end="")
    m = re.search(r"ran (\d+)", p.stdout)
    flights = int(m.group(1)) if m else 1200
    print(f"robustness map: {flights} flights in {elapsed:.1f} s = {60 * flights / elapsed:.0f} flights/min", flush=True)
    return elapsed, flights, p.stdout


def table(results, map_result, cores, load):
    lines = [BEGIN, "", "| path | flights | 1 worker | 2 workers | 1 → 2 workers | CPU a flight, 2 workers | "
             f"{cores} cores' worth of that |", "|---|---|---|---|---|---|---|"]
    names = {"batch": "batches in one `cosim-native --batch` process a task (default)",
             "per flight": "a task and a process per flight (`--batch off`)"}
    for path, (flights, rates, size, cpu) in results.items():
        cells = [f"{rates[w]:.1f} flights/min" if w in rates else "—" for w in (1, 2)]
        scaling = f"**{rates[2] / rates[1]:.2f}×**" if 1 in rates and 2 in rates else "—"
        label = names[path] + (f", batches of up to {size}" if size else "")
        c = cpu.get(2, cpu.get(1))
        lines.append(f"| {label} | {flights} | {cells[0]} | {cells[1]} | {scaling} | {c:.3f} s | "
                     f"{60 * cores / c:.0f} flights/min |")
    lines.append("")
    lines.append("The CPU a flight is the user and system time of the sweep's processes (the workers, the master "
                 "processes they start, this client with the scheduler) over the timed flights; the last column is "
                 "the rate that CPU cost allows on all the machine's cores, what the sweep would reach with the "
                 "cores to itself.")
    lines.append("")
    if map_result:
        elapsed, flights, _ = map_result
        lines.append(f"The robustness map from its one command (`python -m cosim robustness-map`, {flights} flights "
                     f"on a LocalCluster of one worker per core, the cluster's start included): **{elapsed:.1f} s**, "
                     f"{60 * flights / elapsed:.0f} flights/min.")
        lines.append("")
    lines.append(f"Machine: {cores} cores; load average {load:.1f} at the end (`os.getloadavg`). Measured "
                 f"{time.strftime('%Y-%m-%d', time.gmtime())} by `packaging/bench_sweep.sh`.")
    if load > cores:
        lines.append(f"A load average above the {cores} cores means that other jobs shared them: the sweep got "
                     "less than its cores, the rates are lower bounds, and the scaling says little.")
    lines.append("")
    if 1 in results.get("batch", (0, {}))[1] and 1 in results.get("per flight", (0, {}))[1]:
        lines += cluster_arithmetic(60.0 / results["batch"][1][1], 60.0 / results["per flight"][1][1])
    lines.append(END)
    return "\n".join(lines)


SCHEDULER_TASKS_PER_S = 1000  # dask: 200 us to 1 ms of the scheduler's time a task


def cluster_arithmetic(c, c_flight, flights=100_000, workers=100):
    """What `flights` cost on `workers` one-core workers, from a flight's measured cost on one
    worker: c (batch path), c_flight (a task per flight)."""
    rate = SCHEDULER_TASKS_PER_S
    batch = sweep.BATCH_SECONDS
    k_min = workers / (0.1 * rate * c)  # flights a task for <= 10 % of the scheduler
    per_task = workers / batch
    cap = flights // (2 * workers)
    text = f"""### A cluster: {flights:,} flights on {workers} workers

The arithmetic takes a flight's cost on one worker (one core) from the 1-worker column above,
on this machine as loaded then: c = 60 s / {60 / c:.1f} = {c:.3f} s on the batch path,
{c_flight:.3f} s on the per-flight path.

- **{flights:,} flights on {workers} workers**: {flights:,} × {c:.3f} s / {workers} = {flights * c / workers:.0f} s,
  plus the cluster's start, the SSP and the master shipped once to each worker (about 3 MB),
  and the last batches' tail (about one batch, {batch:g} s). The per-flight path:
  {flights * c_flight / workers:.0f} s, and {flights:,} tasks.
- **Where the scheduler becomes the limit.** dask's scheduler spends 200 µs to 1 ms of its own
  time on a task (dask's documentation), so it hands out at most about {rate:,} tasks/s. W
  workers that each finish a task every T s ask for W / T tasks/s. With a task per flight
  (T = {c_flight:.3f} s), {workers} workers ask for {workers / c_flight:.0f} tasks/s, and at about
  {rate * c_flight:.0f} workers the scheduler is saturated: more workers add nothing. The client,
  which takes every result and writes its rows, is a limit of the same kind.
- **The batch size that keeps it away.** A task of k flights lasts k·c, so the scheduler's
  share is W / (k·c · {rate:,} tasks/s). Under 10 % of it needs k ≥ W / ({0.1 * rate:.0f}·c):
  k ≥ {k_min:.0f} flights ({k_min * c:.1f} s tasks) for {workers} workers, ten times that for ten
  times the workers. The default {batch:g} s batches ({batch / c:.0f} flights) take
  {per_task:.0f} tasks/s on {workers} workers, {100 * per_task / rate:.0f} % of the scheduler,
  and reach its limit at about {rate * batch:,.0f} workers; beyond that, raise `BATCH_SECONDS`
  or give `--batch N`. The rule of at least two tasks a worker caps a batch at
  {flights:,} / {2 * workers} = {cap} flights here: it does not bind.
"""
    return text.splitlines() + [""]


def write_book(text):
    with open(BOOK) as f:
        book = f.read()
    if BEGIN not in book or END not in book:
        raise SystemExit(f"{BOOK} has no bench_sweep markers")
    head, rest = book.split(BEGIN, 1)
    _, tail = rest.split(END, 1)
    with open(BOOK, "w") as f:
        f.write(head + text + tail)
    print(f"wrote the table into {os.path.relpath(BOOK, ROOT)}")


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--ssp", default="dist/PaperExperiment.ssp")
    p.add_argument("--flights", type=int, default=40, help="flights of the per-flight path (default: %(default)s)")
    p.add_argument("--batch-flights", type=int, default=160, help="flights of the batch path (default: %(default)s)")
    p.add_argument("--workers", default="1,2")
    p.add_argument("--paths", default="batch,per flight")
    p.add_argument("--no-map", action="store_true", help="do not time the robustness map")
    p.add_argument("--no-write", action="store_true", help="print the table, do not write it into the book")
    args = p.parse_args()
    os.chdir(ROOT)
    workers = [int(w) for w in args.workers.split(",")]
    results = {}
    for path in args.paths.split(","):
        batch, flights = ("auto", args.batch_flights) if path == "batch" else (None, args.flights)
        rates, size, cpu = {}, None, {}
        for n in workers:
            rates[n], s, st = measure(args.ssp, n, flights, batch)
            size, cpu[n] = size or s, st["cpu_per_flight"]
        results[path] = (flights, rates, size, cpu)
        if 1 in rates and 2 in rates:
            print(f"{path}: scaling 1 -> 2 workers {rates[2] / rates[1]:.2f}x", flush=True)
    map_result = None if args.no_map else robustness_map()
    text = table(results, map_result, os.cpu_count(), os.getloadavg()[0])
    print(text)
    if not args.no_write:
        write_book(text)


if __name__ == "__main__":
    main()
