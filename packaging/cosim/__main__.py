"""Command line: `python -m cosim run ...` runs the paper's experiment through fmpy (or libcosim),
writes the CSV and the figures, and prints a summary. `python -m cosim --help` for options."""

import argparse
import json
import os
import sys

from . import UserError


def _parser():
    p = argparse.ArgumentParser(prog="cosim", description=__doc__)
    sub = p.add_subparsers(dest="command", required=True)
    r = sub.add_parser("run", help="run the closed loop of the paper's experiment")
    r.add_argument("--ssp", default="dist/PaperExperiment.ssp", help="system description (default: %(default)s)")
    r.add_argument("--controller-fmu", help="use this controller FMU instead of the SSP's")
    r.add_argument("--plant-fmu", help="use this plant FMU instead of the SSP's")
    r.add_argument("--master", choices=["fmpy", "libcosim"], default="fmpy")
    r.add_argument("--algorithm", choices=["gauss-seidel", "jacobi"], default="gauss-seidel",
                   help="fmpy master ordering (libcosim is always jacobi)")
    r.add_argument("--step", type=float, default=0.001, help="communication step in s (default: %(default)s)")
    r.add_argument("--stop-time", type=float, default=None, help="default: the SSP's stop time (93 s)")
    r.add_argument("--inverse-inertia", type=float, default=None, metavar="A",
                   help="true 1/Jx = 1/Jy of the plant (default: nominal 33.3)")
    r.add_argument("--mode", choices=["adaptive", "fixed", "both"], default="adaptive")
    r.add_argument("--fixed-candidate", type=int, default=None, help="candidate used in fixed mode (default 5)")
    r.add_argument("--set", action="append", default=[], metavar="COMPONENT.NAME=VALUE",
                   help="parameter override, e.g. plant.Jx=0.05 (repeatable)")
    r.add_argument("--out", default="out", help="output directory (default: %(default)s)")
    r.add_argument("--name", default="paper_experiment", help="base name of the outputs")
    r.add_argument("--no-plots", action="store_true")
    r.add_argument("--profile", action="store_true", help="measure the time spent inside the FMUs")
    return p


def _true_inertias(overrides):
    jx = jy = 0.03
    for item in overrides:
        key, _, value = item.partition("=")
        try:
            if key == "plant.Jx":
                jx = float(value)
            elif key == "plant.Jy":
                jy = float(value)
        except ValueError:
            pass  # the FMU master reports the bad value
    return jx, jy


def _run_one(args, mode):
    from . import csv_out, metrics, plots

    overrides = list(args.set)
    if args.inverse_inertia is not None:
        if not args.inverse_inertia > 0:
            raise UserError(f"--inverse-inertia must be positive, got {args.inverse_inertia}")
        j = 1.0 / args.inverse_inertia
        overrides = [f"plant.Jx={j!r}", f"plant.Jy={j!r}"] + overrides
    if mode == "fixed":
        overrides.append("controller.adaptive=false")
        if args.fixed_candidate is not None:
            overrides.append(f"controller.fixed_candidate={args.fixed_candidate}")
    if args.master == "fmpy":
        from . import fmpy_master, ssp

        system = ssp.load(args.ssp)
        paths = {k: v for k, v in (("controller", args.controller_fmu), ("plant", args.plant_fmu)) if v}
        result = fmpy_master.run(system, args.step, args.stop_time, overrides, paths, args.profile, args.algorithm)
    else:
        from . import libcosim_master

        if overrides != list(args.set) or args.set:
            raise UserError("the libcosim master runs the SSP as it is: use the fmpy master for overrides")
        result = libcosim_master.run(args.ssp, args.step, args.stop_time or 93.0)
    jx, jy = _true_inertias(overrides)
    suffix = "" if mode == "adaptive" else "_fixed"
    name = f"{args.name}{suffix}"
    csv_path = csv_out.write(result, os.path.join(args.out, f"{name}.csv"))
    s = metrics.summary(result, jx, jy)
    with open(os.path.join(args.out, f"{name}_summary.json"), "w") as f:
        json.dump({"case": result.case, "mode": mode, "master": args.master, "summary": s}, f, indent=2, default=str)
    figures = [] if args.no_plots else plots.experiment_figures(result, jx, jy, args.out, name)
    print(metrics.format_summary(f"{mode} ({args.master}, h = {args.step} s)", s, mode == "adaptive"))
    print(f"  wrote {csv_path}" + (f" and {len(figures)} figures" if figures else ""))
    return result


def main(argv=None):
    args = _parser().parse_args(argv)
    try:
        if not (args.step > 0):
            raise UserError(f"--step must be a positive number of seconds, got {args.step}")
        os.makedirs(args.out, exist_ok=True)
        modes = ["adaptive", "fixed"] if args.mode == "both" else [args.mode]
        results = {m: _run_one(args, m) for m in modes}
        if len(results) > 1 and not args.no_plots:
            from . import plots

            path = plots.comparison_figure(results, args.out, f"{args.name}_comparison.png")
            print(f"  wrote {path}")
    except UserError as e:
        print(f"cosim: error: {e}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
