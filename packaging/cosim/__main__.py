"""Command line: `python -m cosim run ...` runs the paper's experiment through fmpy (or libcosim),
writes the CSV and the figures, and prints a summary. `python -m cosim --help` for options."""

import argparse
import json
import os
import sys
import time

from . import UserError, paths

# The WindDisturbance FMU's turbulence_level for each preset.
WIND_LEVELS = {"light": 1, "moderate": 2, "severe": 3}


def _parser():
    p = argparse.ArgumentParser(prog="cosim", description=__doc__)
    sub = p.add_subparsers(dest="command", required=True)
    r = sub.add_parser("run", help="run the closed loop of the paper's experiment")
    r.add_argument("--ssp", default=None,
                   help="system description (default: the checkout's dist/PaperExperiment.ssp, with --wind dist/PaperExperimentWind.ssp)")
    r.add_argument("--wind", choices=list(WIND_LEVELS), default=None,
                   help="Dryden turbulence preset (W20 = 15/30/45 kn): sets the wind component's turbulence_level")
    r.add_argument("--controller-fmu", help="use this controller FMU instead of the SSP's")
    r.add_argument("--plant-fmu", help="use this plant FMU instead of the SSP's")
    r.add_argument("--master", choices=["fmpy", "libcosim"], default="fmpy")
    r.add_argument("--algorithm", choices=["gauss-seidel", "jacobi"], default="gauss-seidel",
                   help="fmpy master ordering (libcosim is always jacobi)")
    r.add_argument("--step", type=float, default=0.001, help="communication step in s (default: %(default)s)")
    r.add_argument("--stop-time", type=float, default=None, help="default: the SSP's stop time")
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
    _sweep_parsers(sub)
    b = sub.add_parser("crosscheck-bundle", help="write the FMI cross-check bundle for importer tests")
    b.add_argument("--dist", default=paths.DIST, help="where the FMUs are (default: %(default)s)")
    b.add_argument("--out", default=paths.dist("cross-check"), help="bundle root (default: %(default)s)")
    b.add_argument("--native", default=paths.NATIVE, help="native master (default: %(default)s)")
    c = sub.add_parser("crosscheck", help="validate an importer's result against a bundle reference")
    c.add_argument("result", help="the importer's result CSV (time first, one column per variable)")
    c.add_argument("--reference", required=True, help="a bundle model folder, or a *_ref.csv beside its *_ref.opt")
    return p


def _sweep_parsers(sub):
    s = sub.add_parser("sweep", help="run many flights on dask: grids, random and quasi-random samples, seeds",
                       description="Each run is (SSP, overrides, seed); one Parquet row per run with its metrics.")
    _sweep_common(s)
    s.add_argument("--grid", action="append", default=[], metavar="NAME[,NAME]=VALUES",
                   help="grid axis: a,b,c or lo:hi:n[:log]; several names get the same value (repeatable)")
    for method in ("random", "sobol", "lhs"):
        s.add_argument(f"--{method}", action="append", default=[], metavar="NAME[,NAME]=LO:HI",
                       help=f"{'uniform random' if method == 'random' else method.upper()} samples over [LO, HI] (repeatable)")
    s.add_argument("--samples", type=int, default=0, help="number of random or quasi-random points")
    s.add_argument("--sample-seed", type=int, default=0, help="seed of the random and quasi-random samples")
    s.add_argument("--seeds", default=None, help="run seeds (plant.noise_seed, wind.seed): a,b,c or lo:hi")
    s.add_argument("--out", default="out/sweep.parquet", help="Parquet dataset directory (default: %(default)s)")
    m = sub.add_parser("robustness-map", help="the paper's square over 1/J in [1, 50] x {adaptive, fixed 1..7} x seeds")
    _sweep_common(m)
    m.add_argument("--wind", choices=list(WIND_LEVELS), default=None, help="fly in Dryden turbulence (the wind SSP)")
    m.add_argument("--points", type=_positive_int, default=50, help="values of 1/J, evenly spaced in [1, 50] (default: %(default)s)")
    m.add_argument("--seeds", default="1:3", help="noise seeds (default: %(default)s)")
    m.add_argument("--out", default=None, help="Parquet dataset (default: out/robustness_map[_WIND].parquet)")
    m.add_argument("--figure", default=None, help="figure (default: out/robustness_map[_WIND].png)")


def _positive_int(text):
    try:
        n = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"'{text}' is not a whole number")
    if n < 1:
        raise argparse.ArgumentTypeError(f"{n}: give 1 or more")
    return n


def _batch(text):
    """--batch: "auto", "off" (None: a task per run) or a positive number of runs a task."""
    if text in ("auto", "off"):
        return None if text == "off" else text
    try:
        return _positive_int(text)
    except argparse.ArgumentTypeError:
        raise argparse.ArgumentTypeError(f"'{text}': give auto, off or a number of runs (1 or more)")


def _sweep_common(p):
    p.add_argument("--ssp", default=None, help="system description (default: the checkout's dist/PaperExperiment.ssp)")
    p.add_argument("--master", choices=["native", "fmpy"], default="native",
                   help="native Rust master (fast) or fmpy (the reference) (default: %(default)s)")
    p.add_argument("--native", default=paths.NATIVE, help="native master binary (default: %(default)s)")
    p.add_argument("--step", type=float, default=0.001, help="communication step in s (default: %(default)s)")
    p.add_argument("--stop-time", type=float, default=None, help="default: the SSP's stop time")
    p.add_argument("--set", action="append", default=[], metavar="COMPONENT.NAME=VALUE", help="fixed override (repeatable)")
    p.add_argument("--scheduler", default=None, help="address of an existing dask scheduler (default: a LocalCluster)")
    p.add_argument("--workers", type=_positive_int, default=None, help="LocalCluster worker processes (default: one per core)")
    p.add_argument("--resume", action="store_true",
                   help="skip the runs already in --out (each row checked against its run description)")
    p.add_argument("--accept-failed", action="store_true",
                   help="exit 0 even when runs failed (status 'failed': never flown); diverged runs are results "
                        "and never make the exit status non-zero")
    p.add_argument("--batch", type=_batch, default="auto",
                   help="native master: runs per task, flown in one process: auto (about 1.5 s of flights, from a "
                        "measured flight), a number, or off (a task and a process per run) (default: %(default)s)")
    p.add_argument("--memory-limit", default="2GiB",
                   help="LocalCluster: memory of each worker, beyond which its nanny restarts it (default: %(default)s)")
    p.add_argument("--no-progress", action="store_true")


def _sweep(args):
    from . import sweep, sweep_spec as sp

    ssp_path = args.ssp or paths.dist("PaperExperimentWind.ssp" if getattr(args, "wind", None) else "PaperExperiment.ssp")
    fixed = list(args.set)
    if getattr(args, "wind", None):
        fixed = [f"wind.turbulence_level={WIND_LEVELS[args.wind]}"] + fixed
    from . import flight

    base = sweep.describe_base(ssp_path, args.master, args.step, args.stop_time, fixed)
    roles = flight.Roles(ssp_path)
    settings = [("the --wind preset" if getattr(args, "wind", None) and i == 0 else f"--set {item}", item)
                for i, item in enumerate(fixed)]
    if args.command == "sweep":
        axes = [sp.parse_axis(g) for g in args.grid]
        sampled = [(m, sp.parse_bounds(b, f"--{m}")) for m in ("random", "sobol", "lhs") for b in getattr(args, m)]
        if len({m for m, _ in sampled}) > 1:
            raise UserError("use one of --random, --sobol, --lhs per sweep (their points are joint samples)")
        method = sampled[0][0] if sampled else "random"
        seeds = sp.parse_seeds(args.seeds) if args.seeds else (None,)
        settings += [(f"--grid {n}", n) for a in axes for n in a.names]
        settings += [(f"--{m} {n}", n) for m, b in sampled for n in b[0]]
        sweep.check_settings(roles, settings, args.seeds is not None)
        runs = sp.expand(base, axes, [b for _, b in sampled], method, args.samples, args.sample_seed, seeds)
        out = args.out
    else:
        import numpy as np

        from . import robustness

        settings += [("the robustness map", n) for n in robustness.swept_names(roles.plant, roles.controller)]
        sweep.check_settings(roles, settings, True)
        grid = np.linspace(1.0, 50.0, args.points)
        runs = robustness.runs(base, grid, sp.parse_seeds(args.seeds), roles.plant, roles.controller)
        suffix = f"_{args.wind}" if args.wind else ""
        out = args.out or f"out/robustness_map{suffix}.parquet"
    print(f"cosim sweep: {len(runs)} runs of {os.path.basename(ssp_path)} through {args.master} -> {out}")
    batch = args.batch
    stats = {}
    started = time.monotonic()
    done, skipped = sweep.run_sweep(ssp_path, runs, out, args.scheduler, args.workers, args.native, args.resume,
                                    not args.no_progress, batch=batch, memory_limit=args.memory_limit, stats=stats)
    elapsed = time.monotonic() - started
    if stats.get("tasks"):
        print(f"cosim sweep: {stats['tasks']} tasks of up to {stats['batch_size']} runs; {done} flights in "
              f"{elapsed:.1f} s ({60 * done / elapsed:.0f} flights/min with the cluster's start); peak memory "
              f"{_megabytes(stats['worker_rss_mb'])} a worker process, {_megabytes(stats['master_rss_mb'])} a master "
              "process")
    rows = sweep.read_results(out).to_pylist()
    mine = {r.run_id for r in runs}
    rows = [r for r in rows if r["run_id"] in mine]
    print(f"cosim sweep: ran {done}, skipped {skipped} already done; by status {sweep.summarize(rows)}")
    failed = sum(n for status, n in sweep.counts(rows).items() if status not in sweep.RESULTS)
    missing = len(mine) - len({r["run_id"] for r in rows})
    if args.command == "robustness-map":
        from . import robustness

        summary = robustness.table(rows, roles.plant, roles.controller)
        figure = args.figure or f"out/robustness_map{suffix}.png"
        what = f"{args.wind} turbulence" if args.wind else "no wind"
        title = f"Robustness map: paper's square, {what}, {len(sp.parse_seeds(args.seeds))} noise seeds, {args.master} master"
        robustness.figure(summary, figure, title)
        print(f"  wrote {figure}")
        print(robustness.format_table(robustness.wins_ties_losses(summary)))
    return _sweep_status(failed, missing, len(mine), args.accept_failed)


def _sweep_status(failed, missing, total, accept_failed):
    """The exit status of a sweep: 1 when a run has no row, or failed and --accept-failed was
    not given (the rows are kept either way)."""
    if missing:
        print(f"cosim sweep: error: {missing} of {total} runs have no row in the dataset", file=sys.stderr)
        return 1
    if failed and not accept_failed:
        print(f"cosim sweep: error: {failed} of {total} runs failed (their `error` column says why); pass "
              "--accept-failed to take them as they are", file=sys.stderr)
        return 1
    return 0


def _megabytes(value):
    return "unknown" if value is None else f"{value:.0f} MB"


def _crosscheck(args):
    from . import crosscheck

    if args.command == "crosscheck-bundle":
        for folder in crosscheck.write_bundle(args.dist, args.out, args.native, paths.ROOT):
            print(f"wrote {folder}")
        return 0
    problems = crosscheck.check(args.result, args.reference)
    for p in problems:
        print(f"cosim crosscheck: {args.result}: {p}")
    if not problems:
        print(f"cosim crosscheck: {args.result}: passed")
    return 1 if problems else 0


def _component_with(models, variable, causality):
    """The one component whose FMU has `variable` with that causality, by its SSD name: the
    vehicle is the one that outputs the attitude, the controller the one that can adapt."""
    found = [n for n, md in models.items() if any(v.name == variable and v.causality == causality for v in md.modelVariables)]
    if len(found) != 1:
        raise UserError(f"this option needs exactly one component with {causality} '{variable}', found {found or 'none'}")
    return found[0]


def _wind(models):
    return _component_with(models, "turbulence_level", "parameter")


def _plant(models):
    return _component_with(models, "theta", "output")


def _controller(models):
    return _component_with(models, "adaptive", "parameter")


def _true_inertias(models, overrides):
    """The plant's Jx, Jy as the run uses them: the FMU's start values, then the overrides."""
    plant = _plant(models)
    start = {v.name: float(v.start) for v in models[plant].modelVariables if v.name in ("Jx", "Jy")}
    for item in overrides:
        key, _, value = item.partition("=")
        try:
            if key in (f"{plant}.Jx", f"{plant}.Jy"):
                start[key.split(".", 1)[1]] = float(value)
        except ValueError:
            pass  # the FMU master reports the bad value
    return start["Jx"], start["Jy"]


def _models(system, args):
    """Component name -> fmpy ModelDescription of the FMU the run uses."""
    from .archive import model_description as read_model_description

    paths = dict(system.fmu_paths)
    if args.controller_fmu or args.plant_fmu:
        first = {name: read_model_description(p) for name, p in paths.items()}  # the SSP's own
        if args.controller_fmu:
            paths[_controller(first)] = args.controller_fmu
        if args.plant_fmu:
            paths[_plant(first)] = args.plant_fmu
    models = {}
    for name, path in paths.items():
        models[name] = read_model_description(path)
    return paths, models


def _sha256_of(path):
    import hashlib

    h = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


def _ssp_identity(ssp_path):
    """The SSP as a summary names it: its file name and the SHA-256 of its bytes."""
    return {"file": os.path.basename(ssp_path), "sha256": _sha256_of(ssp_path)}


def _fmu_identities(system, paths, models):
    """Per component, what it ran: the FMU's model name and GUID (from its modelDescription.xml),
    the SHA-256 of the .fmu, and where it came from: the SSP entry, or the file given with
    --controller-fmu/--plant-fmu. No extracted path: those are removed after the run."""
    out = {}
    for comp, path in paths.items():
        md = models[comp]
        from_ssp = path == system.fmu_paths.get(comp)
        out[comp] = {
            "model": md.modelName,
            "guid": md.guid,
            "sha256": _sha256_of(path),
            "source": f"ssp:{system.components[comp].source}" if from_ssp else os.path.abspath(path),
        }
    return out


def _run_label(args, mode, jx, jy):
    """What a figure says the run was: its mode, the fixed candidate, the true 1/J and the wind."""
    from .plots import RunLabel

    case = f"true 1/Jx = {1 / jx:.1f}" if abs(jx - jy) > 1e-12 else f"true 1/J = {1 / jx:.1f}"
    if abs(jx - jy) > 1e-12:
        case += f", 1/Jy = {1 / jy:.1f}"
    if args.wind:
        case += f", wind {args.wind}"
    return RunLabel(mode=mode, fixed_candidate=args.fixed_candidate, case=case)


def _run_one(args, mode):
    from . import csv_out, metrics, plots, ssp

    ssp_path = args.ssp or paths.dist("PaperExperimentWind.ssp" if args.wind else "PaperExperiment.ssp")
    with ssp.load(ssp_path) as system:
        return _run_loaded(args, mode, ssp_path, system)


def _run_loaded(args, mode, ssp_path, system):
    from . import csv_out, metrics, plots

    paths, models = _models(system, args)
    overrides = list(args.set)
    if args.wind:
        overrides = [f"{_wind(models)}.turbulence_level={WIND_LEVELS[args.wind]}"] + overrides
    if args.inverse_inertia is not None:
        if not args.inverse_inertia > 0:
            raise UserError(f"--inverse-inertia must be positive, got {args.inverse_inertia}")
        j = 1.0 / args.inverse_inertia
        plant = _plant(models)
        overrides = [f"{plant}.Jx={j!r}", f"{plant}.Jy={j!r}"] + overrides
    if mode == "fixed":
        controller = _controller(models)
        overrides.append(f"{controller}.adaptive=false")
        if args.fixed_candidate is not None:
            overrides.append(f"{controller}.fixed_candidate={args.fixed_candidate}")
    if args.master == "fmpy":
        from . import fmpy_master

        result = fmpy_master.run(system, args.step, args.stop_time, overrides, paths, args.profile, args.algorithm)
    else:
        from . import libcosim_master

        if overrides != list(args.set) or args.set or paths != system.fmu_paths:
            raise UserError("the libcosim master runs the SSP as it is: use the fmpy master for overrides")
        result = libcosim_master.run(ssp_path, args.step, args.stop_time)
    jx, jy = _true_inertias(models, overrides)
    result.true_inertias = (jx, jy)
    suffix = "" if mode == "adaptive" else "_fixed"
    name = f"{args.name}{suffix}"
    csv_path = csv_out.write(result, os.path.join(args.out, f"{name}.csv"))
    s = metrics.summary(result, jx, jy, adaptive=mode == "adaptive")
    case = {k: v for k, v in result.case.items() if k != "fmus"}  # extracted paths, gone after the run
    record = {"ssp": _ssp_identity(ssp_path), "fmus": _fmu_identities(system, paths, models), "case": case}
    with open(os.path.join(args.out, f"{name}_summary.json"), "w") as f:
        json.dump({**record, "mode": mode, "master": args.master, "summary": s}, f, indent=2, default=str)
    figures = [] if args.no_plots else plots.experiment_figures(result, jx, jy, args.out, name, _run_label(args, mode, jx, jy))
    print(metrics.format_summary(f"{mode} ({args.master}, h = {args.step} s)", s, mode == "adaptive"))
    print(f"  wrote {csv_path}" + (f" and {len(figures)} figures" if figures else ""))
    return result


def main(argv=None):
    args = _parser().parse_args(argv)
    if args.command in ("sweep", "robustness-map"):
        try:
            return _sweep(args)
        except UserError as e:
            print(f"cosim: error: {e}", file=sys.stderr)
            return 2
    if args.command in ("crosscheck", "crosscheck-bundle"):
        try:
            return _crosscheck(args)
        except UserError as e:
            print(f"cosim: error: {e}", file=sys.stderr)
            return 2
    try:
        if not (args.step > 0):
            raise UserError(f"--step must be a positive number of seconds, got {args.step}")
        os.makedirs(args.out, exist_ok=True)
        modes = ["adaptive", "fixed"] if args.mode == "both" else [args.mode]
        results = {m: _run_one(args, m) for m in modes}
        if len(results) > 1 and not args.no_plots:
            from . import plots

            jx, jy = results["adaptive"].true_inertias
            labels = {m: _run_label(args, m, jx, jy) for m in results}
            path = plots.comparison_figure(results, jx, jy, args.out, f"{args.name}_comparison.png", labels)
            print(f"  wrote {path}")
    except UserError as e:
        print(f"cosim: error: {e}", file=sys.stderr)
        return 2
    return 0


def _main():
    """main, with Ctrl-C as one line and status 130 (the temporary files are gone by then:
    each is removed by the block or the object that made it)."""
    try:
        return main()
    except KeyboardInterrupt:
        print("cosim: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(_main())
