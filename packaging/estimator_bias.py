"""The 1/J estimators under sensor noise, through the native master: the tables of the book's
estimator chapter.

    python packaging/estimator_bias.py table     # bias vs sigma_rate x 1/J, both estimators
    python packaging/estimator_bias.py causes    # which noise, the hold, and lambda

Every flight is the paper's 93 s square (dist/PaperExperiment.ssp) with the map's sensor noise
(position 1 mm, velocity 1 cm/s, angle 1 mrad) and the rate noise of the row; the figure is
alpha_hat at the end of the flight, pitch and roll, averaged over the seeds. Prints Markdown.
"""

import argparse
import csv
import io
import os
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor

ESTIMATORS = {0: "least squares (paper)", 1: "instrumental variable"}
MAP_NOISE = {"noise_position_std": 0.001, "noise_velocity_std": 0.01, "noise_angle_std": 0.001}


def flight(native, ssp, inverse_inertia, estimator, seed, rate_std, step=0.001, noise=None, extra=()):
    """(alpha_hat pitch, alpha_hat roll) at the end of one flight."""
    j = repr(1.0 / inverse_inertia)
    noise = dict(MAP_NOISE if noise is None else noise, noise_rate_std=rate_std)
    sets = [f"plant.Jx={j}", f"plant.Jy={j}", f"plant.noise_seed={seed}", f"controller.estimator={estimator}"]
    sets += [f"plant.{k}={v!r}" for k, v in noise.items()] + list(extra)
    cmd = [native, "--ssp", ssp, "--step", repr(step), "--record", "alpha_hat_pitch,alpha_hat_roll", "--out", "-"]
    for s in sets:
        cmd += ["--set", s]
    out = subprocess.run(cmd, check=True, capture_output=True, text=True).stdout
    rows = list(csv.DictReader(io.StringIO(out)))
    last = rows[-1]
    return float(last["alpha_hat_pitch"]), float(last["alpha_hat_roll"])


def mean_estimates(pool, args, inverse_inertia, estimator, rate_std, **kw):
    seeds = range(1, args.seeds + 1)
    runs = list(pool.map(lambda s: flight(args.native, args.ssp, inverse_inertia, estimator, s, rate_std, **kw),
                         seeds))
    pitch = sum(r[0] for r in runs) / len(runs)
    roll = sum(r[1] for r in runs) / len(runs)
    worst = max(max(abs(p / inverse_inertia - 1), abs(q / inverse_inertia - 1)) for p, q in runs)
    return pitch, roll, worst


def percent(estimate, truth):
    return f"{100.0 * (estimate / truth - 1.0):+.1f} %"


def table(pool, args):
    print(f"alpha_hat at 93 s (pitch / roll, mean of seeds 1-{args.seeds}) and the error of the mean; "
          "worst: the largest error of any single seed and axis.\n")
    print("| sigma_rate (rad/s) | 1/J | estimator | alpha_hat pitch / roll | error pitch / roll | worst |")
    print("|---:|---:|---|---|---|---:|")
    for rate in args.rates:
        for a in args.inverse_inertias:
            for est, name in ESTIMATORS.items():
                p, r, worst = mean_estimates(pool, args, a, est, rate)
                print(f"| {rate:g} | {a:g} | {name} | {p:.2f} / {r:.2f} | {percent(p, a)} / {percent(r, a)} "
                      f"| {100 * worst:.1f} % |", flush=True)


def causes(pool, args):
    a = 100.0 / 3.0
    print(f"Least squares, 1/J = {a:.2f}, alpha_hat at 93 s (mean of seeds 1-{args.seeds}).\n")
    print("| noise | step (s) | lambda (1/s) | alpha_hat pitch / roll | error pitch / roll |")
    print("|---|---:|---:|---|---|")
    none = {k: 0.0 for k in MAP_NOISE}
    cases = [
        ("none", none, 0.0, 0.001, 15.0),
        ("rate 0.01 only", none, 0.01, 0.001, 15.0),
        ("position, velocity, angle only", None, 0.0, 0.001, 15.0),
        ("all (the map's)", None, 0.01, 0.001, 15.0),
        ("all, step = Ts (no hold)", None, 0.01, 0.0005, 15.0),
        ("all, lambda = 5", None, 0.01, 0.001, 5.0),
        ("all, lambda = 45", None, 0.01, 0.001, 45.0),
    ]
    for label, noise, rate, step, lam in cases:
        p, r, _ = mean_estimates(pool, args, a, 0, rate, step=step, noise=noise, extra=(f"controller.lambda={lam!r}",))
        print(f"| {label} | {step:g} | {lam:g} | {p:.2f} / {r:.2f} | {percent(p, a)} / {percent(r, a)} |", flush=True)


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("what", choices=["table", "causes"])
    p.add_argument("--native", default="target/release/cosim-native")
    p.add_argument("--ssp", default="dist/PaperExperiment.ssp")
    p.add_argument("--seeds", type=int, default=3, help="seeds 1..N (default: %(default)s)")
    p.add_argument("--rates", type=float, nargs="+", default=[0.0, 0.003, 0.01, 0.03])
    p.add_argument("--inverse-inertias", type=float, nargs="+", default=[15.0, 100.0 / 3.0, 45.0])
    args = p.parse_args()
    for f in (args.native, args.ssp):
        if not os.path.exists(f):
            sys.exit(f"estimator_bias: {f} is missing: run packaging/build_fmus.sh first")
    with ThreadPoolExecutor(max_workers=os.cpu_count() or 2) as pool:
        (table if args.what == "table" else causes)(pool, args)


if __name__ == "__main__":
    main()
