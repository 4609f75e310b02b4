"""Sweep throughput: flights per minute of the paper's 93 s square through the native master on
a dask LocalCluster of 1 and of 2 worker processes (README numbers). The cluster's start and one
warm-up flight per worker are not timed: the time is from the first submission to the last row
written. `--flights N` (default 40), `--workers 1,2`, `--master native|fmpy`."""

import argparse
import dataclasses
import os
import sys
import tempfile
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__))))

from cosim import sweep, sweep_spec as sp  # noqa: E402


def _runs(base, n, first_seed):
    # Different noise seeds, so every flight is a distinct run (no caching anywhere).
    noise = ["plant.noise_position_std=0.001", "plant.noise_rate_std=0.01"]
    return sp.expand(base, seeds=tuple(range(first_seed, first_seed + n)), fixed=noise)


def main():
    p = argparse.ArgumentParser(description=__doc__)
    p.add_argument("--ssp", default="dist/PaperExperiment.ssp")
    p.add_argument("--master", default="native", choices=["native", "fmpy"])
    p.add_argument("--flights", type=int, default=40)
    p.add_argument("--workers", default="1,2")
    args = p.parse_args()
    from dask.distributed import Client, LocalCluster

    base = sweep.describe_base(args.ssp, args.master)
    rates = {}
    for n in (int(w) for w in args.workers.split(",")):
        sweep._package_on_path()
        with LocalCluster(n_workers=n, threads_per_worker=1, processes=True, dashboard_address=None) as cluster, \
                Client(cluster) as client:
            out = tempfile.mkdtemp(prefix="bench-sweep-")
            warm = _runs(dataclasses.replace(base, stop_time=1.0), n, 10_000)
            sweep.run_sweep(args.ssp, warm, os.path.join(out, "warm"), client=client, progress=False)
            runs = _runs(base, args.flights, 1)
            started = time.perf_counter()
            done, _ = sweep.run_sweep(args.ssp, runs, os.path.join(out, "timed"), client=client, progress=False)
            elapsed = time.perf_counter() - started
            rows = sweep.read_results(os.path.join(out, "timed")).to_pylist()
            bad = [r for r in rows if r["status"] != "ok"]
            rates[n] = 60.0 * done / elapsed
            print(f"{n} worker(s): {done} flights of 93 s in {elapsed:.1f} s = {rates[n]:.1f} flights/min"
                  f"{f' ({len(bad)} not ok)' if bad else ''}")
    if 1 in rates and 2 in rates:
        print(f"scaling 1 -> 2 workers: {rates[2] / rates[1]:.2f}x")
    print(f"machine: {os.cpu_count()} cores; load average {os.getloadavg()[0]:.1f} at the end")


if __name__ == "__main__":
    main()
