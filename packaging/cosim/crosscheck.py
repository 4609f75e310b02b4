"""A bundle for importer tests in the FMI cross-check's layout, and a checker with its rules.

`write_bundle` writes fmus/<fmi>/cs/<platform>/<tool>/<version>/<Model>/ for FMI 2.0 and 3.0
and every platform the cross-check names that the FMUs ship (linux64, win64): the .fmu (for
3.0, dist/<Model>-fmi3.fmu under the model's name), <Model>_in.csv (its inputs), <Model>_ref.csv
(the native master's run of the FMI 2.0 FMU on those inputs), <Model>_ref.opt (step, start,
stop, tolerance) and a ReadMe.md. The FMI 3.0 FMU runs the same binary behind the other API,
so its reference is the same run, less the array elements (an FMI 3.0 result has one column per
array). `check`
validates any importer's result against such a reference the way the cross-check does: each
reference signal, resampled on 1000 points, gets a band 10 % of its range high (a constant
signal: 10 % of its value, or 0.5 around zero) and 21 samples wide; a result with more than
10 % of its samples outside the band of some signal fails."""

import os
import shutil
import subprocess
import tomllib

import numpy as np

from . import UserError

TOOL = "mixing-adaptive"
PLATFORMS = ("linux64", "win64")
# FMI version -> the FMU's file name in dist/ for a model.
STANDARDS = {"2.0": "{model}.fmu", "3.0": "{model}-fmi3.fmu"}
STEP = 0.01  # 10 ms: keeps every _ref.csv under the cross-check's 1 MB


def _version(root):
    """The root package's version, also where it takes the workspace's (`version.workspace`)."""
    with open(os.path.join(root, "Cargo.toml"), "rb") as f:
        manifest = tomllib.load(f)
    version = manifest["package"]["version"]
    if isinstance(version, dict) and version.get("workspace"):
        version = manifest["workspace"]["package"]["version"]
    return version


def _write_csv(path, names, data):
    np.savetxt(path, data, delimiter=",", header=",".join(names), comments="", fmt="%.17g")


_BOOLEANS = {"true": 1.0, "false": 0.0}


def _cell(text, path, line):
    text = text.strip()
    try:
        return _BOOLEANS[text.lower()] if text.lower() in _BOOLEANS else float(text)
    except ValueError:
        raise UserError(f"{path}:{line}: '{text}' is not a number")


def _read_csv(path):
    """Header and rows of a result CSV; Boolean cells (as fmpy writes them) become 1 and 0."""
    with open(path) as f:
        names = [n.strip().strip('"') for n in f.readline().strip().split(",")]
        rows = [[_cell(c, path, i) for c in line.split(",")] for i, line in enumerate(f, start=2) if line.strip()]
    if any(len(r) != len(names) for r in rows):
        raise UserError(f"{path}: a row's number of values differs from the header's {len(names)}")
    return names, np.array(rows, dtype=float).reshape(len(rows), len(names))


def _plant_inputs(hover):
    """Hover, a 10 % climb step, a short pitch pulse on rotor 1, hover again: 3 s."""
    t = np.round(np.arange(0, 3.0 + STEP / 2, STEP), 10)
    u = np.full((len(t), 4), hover)
    u[(t >= 1.0) & (t < 2.0)] *= 1.1
    u[(t >= 2.0) & (t < 2.1), 0] *= 1.02
    return ["time", "u1", "u2", "u3", "u4"], np.column_stack([t, u])


def _controller_inputs(native_bin, ssp, workdir):
    """The measurements of the paper's closed loop (first leg of the square), sampled every STEP:
    the controller sees a vehicle flying away from the hover reference it keeps by default."""
    flight = os.path.join(workdir, "closed_loop.csv")
    subprocess.run([native_bin, "--ssp", ssp, "--stop-time", "10", "--out", flight], check=True, capture_output=True)
    names, data = _read_csv(flight)
    measured = ["x", "y", "z", "vx", "vy", "vz", "theta", "phi", "psi", "theta_dot", "phi_dot", "psi_dot"]
    every = int(round(STEP / (data[1, 0] - data[0, 0])))
    rows = data[::every]
    return ["time"] + measured, np.column_stack([np.round(rows[:, 0], 10)] + [rows[:, names.index(n)] for n in measured])


def write_bundle(dist, out, native_bin, root):
    """Writes the bundle for the FMUs in `dist` into `out`; returns the model folders written."""
    ssp = os.path.join(dist, "PaperExperiment.ssp")
    cases = {
        "QuadrotorPlant": lambda work: _plant_inputs(_hover_pwm(dist)),
        "MixingAdaptiveController": lambda work: _controller_inputs(native_bin, ssp, work),
    }
    version = _version(root)
    written = []
    work = os.path.join(out, ".work")
    os.makedirs(work, exist_ok=True)
    for model, make_inputs in cases.items():
        fmus = {fmi: os.path.join(dist, name.format(model=model)) for fmi, name in STANDARDS.items()}
        for fmu in fmus.values():
            if not os.path.isfile(fmu):
                raise UserError(f"FMU not found: {fmu} (build it with packaging/build_fmus.sh)")
        fmu = fmus["2.0"]
        names, inputs = make_inputs(work)
        stop = float(inputs[-1, 0])
        in_csv = os.path.join(work, f"{model}_in.csv")
        ref_csv = os.path.join(work, f"{model}_ref.csv")
        _write_csv(in_csv, names, inputs)
        p = subprocess.run([native_bin, "--fmu", fmu, "--inputs", in_csv, "--step", repr(STEP),
                            "--stop-time", repr(stop), "--out", ref_csv], capture_output=True, text=True)
        if p.returncode != 0:
            raise UserError(f"the reference run of {model} failed: {p.stderr.strip()}")
        ref_names, ref = _read_csv(ref_csv)
        scalars = [i for i, n in enumerate(ref_names) if not n.endswith("]")]
        ref3_csv = os.path.join(work, f"{model}_ref3.csv")
        with open(ref_csv) as f:
            f.readline()
            lines = [line.rstrip("\n").split(",") for line in f if line.strip()]
        with open(ref3_csv, "w") as f:  # the same cells, as text: nothing is reformatted
            f.write(",".join(ref_names[i] for i in scalars) + "\n")
            for cells in lines:
                f.write(",".join(cells[i] for i in scalars) + "\n")
        for fmi, fmu in fmus.items():
            for platform in PLATFORMS:
                folder = os.path.join(out, "fmus", fmi, "cs", platform, TOOL, version, model)
                os.makedirs(folder, exist_ok=True)
                shutil.copy(fmu, os.path.join(folder, f"{model}.fmu"))
                shutil.copy(in_csv, folder)
                shutil.copy(ref_csv if fmi == "2.0" else ref3_csv, os.path.join(folder, f"{model}_ref.csv"))
                with open(os.path.join(folder, f"{model}_ref.opt"), "w") as f:
                    f.write(f"StepSize,{STEP!r}\nStartTime,0.0\nStopTime,{stop!r}\nRelTol,1e-06\n")
                with open(os.path.join(folder, "ReadMe.md"), "w") as f:
                    f.write(_readme(model, platform, version, stop, fmi))
                written.append(folder)
    shutil.rmtree(work)
    return written


def _hover_pwm(dist):
    from .archive import model_description

    md = model_description(os.path.join(dist, "QuadrotorPlant.fmu"))
    return float(next(v.start for v in md.modelVariables if v.name == "u1"))


def _readme(model, platform, version, stop, fmi="2.0"):
    what = {
        "QuadrotorPlant": "the plant alone under PWM inputs: hover, a 10 % climb step at 1 s, a "
        "2 % pulse on rotor 1 from 2.0 to 2.1 s, then hover",
        "MixingAdaptiveController": "the controller alone on the measurements recorded from the "
        "paper's closed loop (first 10 s), its references at their start values",
    }[model]
    if fmi == "2.0":
        reference = ("- `{model}_ref.csv` was computed by the project's native Rust master (the `fmi` crate) with the\n"
                     "  linux64 binary; the win64 binary flies the same closed loop to within 1e-6 of each signal's\n"
                     "  scale (libm differs), far inside the validation band.\n").format(model=model)
        platforms = ""
    else:
        reference = (f"- `{model}_ref.csv` is the reference of the FMI 2.0 folder of the same model: the native Rust\n"
                     "  master's run of the same binary through its FMI 2.0 API, without the array elements (an\n"
                     "  FMI 3.0 importer writes an array as one column). fmpy through the FMI 3.0 API matches it to\n"
                     "  1e-9 of each signal's scale.\n")
        platforms = ("- The FMU ships binaries/x86_64-linux, x86_64-windows and aarch64-linux (the same builds as\n"
                     "  the FMI 2.0 FMU's linux64 and win64); no event mode, clocks or intermediate update.\n")
    return f"""# {model} ({TOOL} {version}, {platform})

FMI {fmi} co-simulation FMU from the {TOOL} project, for importer tests.

- Case: {what}.
- Simulate from 0 to {stop:g} s with a fixed communication step of {STEP:g} s, inputs from
  `{model}_in.csv` held over each step, all other variables at their start values.
{reference}{platforms}- Validate with `python -m cosim crosscheck RESULT.csv --reference <this folder>` (the
  cross-check's rules: a band 10 % of each signal's range high and 21 samples wide; more than
  10 % of the samples outside it fails).
"""


BAND_WIDTH = 21  # samples: the cross-check rules' band is this wide


def _not_finite(names, data, columns, what):
    """A problem line for the first value of `columns` that is not a finite number, or None."""
    bad = ~np.isfinite(data[:, columns])
    if not bad.any():
        return None
    row, k = np.argwhere(bad)[0]
    return f"{what} '{names[columns[k]]}' is {data[row, columns[k]]} in row {row + 1}: not a finite number"


def _band_outliers(t, y, t_ref, y_ref, t_start, t_stop, num=1000, width=BAND_WIDTH, height=0.1):
    """Fraction of the result's samples outside the band around the reference."""
    t_band = np.linspace(t_start, t_stop, num)
    keep = np.concatenate(([True], np.diff(t_ref) > 0))
    y_band = np.interp(t_band, t_ref[keep], y_ref[keep])
    lo, hi = float(np.min(y_band)), float(np.max(y_band))
    if lo == hi:
        w = 0.5 if lo == 0 else abs(lo) * height
    else:
        w = (hi - lo) * height
    half = width // 2
    padded = np.pad(y_band, half, mode="symmetric")
    windows = np.lib.stride_tricks.sliding_window_view(padded, width)
    y_min = windows.min(axis=1) - w
    y_max = windows.max(axis=1) + w
    inside = (t > t_band[0]) & (t < t_band[-1])
    out = ((y < np.interp(t, t_band, y_min)) | (y > np.interp(t, t_band, y_max))) & inside
    return float(np.sum(out)) / len(out)


def check(result_csv, reference):
    """Problems of `result_csv` against a bundle folder (or a _ref.csv beside its _ref.opt): an
    empty list when it passes."""
    if os.path.isdir(reference):
        refs = [f for f in os.listdir(reference) if f.endswith("_ref.csv")]
        if len(refs) != 1:
            raise UserError(f"{reference}: expected one *_ref.csv, found {refs or 'none'}")
        reference = os.path.join(reference, refs[0])
    opt_path = reference[: -len("_ref.csv")] + "_ref.opt"
    if not os.path.isfile(reference) or not os.path.isfile(opt_path):
        raise UserError(f"reference not found: {reference} with {opt_path}")
    with open(opt_path) as f:
        opts = {k.strip(): float(v) for k, v in (line.split(",", 1) for line in f if "," in line)}
    t_start, t_stop = opts["StartTime"], opts["StopTime"]
    ref_names, ref = _read_csv(reference)
    if not os.path.isfile(result_csv):
        raise UserError(f"result not found: {result_csv}")
    names, res = _read_csv(result_csv)
    if res.shape[0] < 2:
        return ["the result must have at least two samples"]
    t = res[:, 0]
    if t[0] > t_start:
        return [f"the result starts at {t[0]:g} s, after the start time {t_start:g} s"]
    if t[-1] < t_stop:
        return [f"the result ends at {t[-1]:g} s, before the stop time {t_stop:g} s"]
    missing = [n for n in ref_names[1:] if n not in names]
    if missing:
        return [f"variable '{n}' is missing" for n in missing]
    # A NaN is neither above nor below the band: it would pass unseen. So would a result with
    # too few samples inside the interval to be compared with a band this wide.
    broken = _not_finite(ref_names, ref, list(range(len(ref_names))), f"{reference}: the reference's")
    if broken:
        raise UserError(broken)
    compared = [0] + [names.index(n) for n in ref_names[1:]]
    broken = _not_finite(names, res, compared, "the result's")
    if broken:
        return [broken]
    inside = int(np.sum((t > t_start) & (t < t_stop)))
    if inside < BAND_WIDTH:
        return [f"the result has {inside} samples between the start and the stop time, fewer than the band's "
                f"width of {BAND_WIDTH}: too few to compare"]
    problems = []
    for i, name in enumerate(ref_names[1:], start=1):
        share = _band_outliers(t, res[:, names.index(name)], ref[:, 0], ref[:, i], t_start, t_stop)
        if share > 0.1:
            problems.append(f"'{name}': {share:.0%} of the samples are outside the band (at most 10 %)")
    return problems
