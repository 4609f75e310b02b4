"""The command-line tool: outputs a report needs, and clear one-line errors for bad input."""

import os
import subprocess

import numpy as np
import pytest
from matplotlib import image

from conftest import CONTROLLER_FMU, ROOT
from cosim import csv_out

PYTHON = os.path.join(ROOT, ".venv", "bin", "python")


def cosim(*args, cwd=ROOT):
    return subprocess.run([PYTHON, "-m", "cosim", "run", *args], cwd=cwd, capture_output=True, text=True)


def test_both_modes_write_csv_with_the_columns_and_non_trivial_figures(tmp_path):
    p = cosim("--mode", "both", "--stop-time", "30", "--inverse-inertia", "15", "--out", str(tmp_path))
    assert p.returncode == 0, p.stderr
    assert "x-y tracking RMS" in p.stdout and "real time" in p.stdout
    header = (tmp_path / "paper_experiment.csv").read_text().split("\n", 1)[0].split(",")
    assert header[: len(csv_out.REQUIRED)] == csv_out.REQUIRED
    rows = np.loadtxt(tmp_path / "paper_experiment.csv", delimiter=",", skiprows=1)
    assert rows.shape[0] == 30000
    pngs = sorted(f for f in os.listdir(tmp_path) if f.endswith(".png"))
    assert "paper_experiment_comparison.png" in pngs
    for kind in ("trajectory_3d", "xy_path", "xyz_time", "inverse_inertia", "attitude"):
        assert f"paper_experiment_{kind}.png" in pngs and f"paper_experiment_fixed_{kind}.png" in pngs
    for f in pngs:
        path = tmp_path / f
        assert 15_000 < path.stat().st_size < 2_000_000, f
        pixels = image.imread(path)[..., :3]
        # Not blank: many distinct colours, a real spread of intensity.
        assert pixels.std() > 0.05, f
        assert len(np.unique(pixels.reshape(-1, 3), axis=0)) > 50, f


def test_the_summary_names_the_ssp_and_each_fmu_by_guid_not_by_temporary_path(tmp_path):
    import hashlib
    import json
    import xml.etree.ElementTree as ET

    from conftest import SSP

    p = cosim("--stop-time", "1", "--no-plots", "--out", str(tmp_path))
    assert p.returncode == 0, p.stderr
    text = (tmp_path / "paper_experiment_summary.json").read_text()
    summary = json.loads(text)
    with open(SSP, "rb") as f:
        assert summary["ssp"] == {"file": "PaperExperiment.ssp", "sha256": hashlib.sha256(f.read()).hexdigest()}
    models = {"controller": "MixingAdaptiveController", "plant": "QuadrotorPlant"}
    assert set(summary["fmus"]) == set(models)
    for component, model in models.items():
        xml = ET.parse(os.path.join(ROOT, "modelDescription", f"{model}.xml")).getroot()
        entry = summary["fmus"][component]
        assert entry["model"] == xml.get("modelName") == model
        assert entry["guid"] == xml.get("guid") and entry["guid"].startswith("{"), entry
        assert entry["source"] == f"ssp:resources/{model}.fmu"
        assert len(entry["sha256"]) == 64
    # Nothing points into the directories the run extracted to and removed.
    import tempfile

    assert tempfile.gettempdir() not in text and "ssp-" not in text, text


@pytest.mark.parametrize(
    "args, expected",
    [
        (["--controller-fmu", "/nonexistent/Controller.fmu"], "FMU not found"),
        (["--step", "0"], "--step must be a positive number"),
        (["--step", "-0.001"], "--step must be a positive number"),
        (["--step", "abc"], "invalid float value"),
        (["--ssp", "/nonexistent.ssp"], "system description not found"),
    ],
)
def test_bad_input_gives_a_one_line_error_and_exit_status_2(args, expected, tmp_path):
    p = cosim(*args, "--stop-time", "1", "--no-plots", "--out", str(tmp_path))
    assert p.returncode == 2, (p.returncode, p.stdout, p.stderr)
    assert expected in p.stderr, p.stderr
    assert "Traceback" not in p.stderr
    # One error line (argparse also prints its usage above it).
    assert len([line for line in p.stderr.splitlines() if "error:" in line]) == 1, p.stderr


def _override_cases():
    import json

    with open(os.path.join(ROOT, "tests", "data", "override_cases.json")) as f:
        return [(c["set"], c["error"]) for c in json.load(f)["cases"]]


def _fly(master, settings, out_dir):
    """Flies 10 ms of the paper's SSP through `master` with `settings` (--set each); returns
    the finished process and, when it succeeded, the CSV's last row as {column: value}."""
    import csv

    from conftest import NATIVE_BIN, SSP

    sets = [arg for item in settings for arg in ("--set", item)]
    os.makedirs(out_dir, exist_ok=True)
    if master == "fmpy":
        p = cosim(*sets, "--stop-time", "0.01", "--no-plots", "--out", str(out_dir))
        result = os.path.join(out_dir, "paper_experiment.csv")
    else:
        result = os.path.join(out_dir, "native.csv")
        p = subprocess.run(
            [NATIVE_BIN, "--ssp", SSP, *sets, "--stop-time", "0.01", "--out", result], capture_output=True, text=True
        )
    if p.returncode != 0:
        return p, None
    with open(result, newline="") as f:
        last = list(csv.DictReader(f))[-1]
    return p, {k: float(v) for k, v in last.items()}


# How each accepted setting of the override table shows in a flight: the settings that make it
# visible, and what its last row must show. Each is also checked against the same flight
# without it, which must differ (a dropped override leaves the default's flight).
ACCEPTED_OVERRIDE_EFFECTS = {
    # Fixed mode flies the fixed candidate (5) alone; the adaptive mix starts on candidate 4.
    "controller.adaptive=FALSE": ([], lambda row: row["beta_pitch[5]"] == 1.0 and row["beta_roll[5]"] == 1.0),
    # Seeds draw other noise only where there is noise.
    "plant.noise_seed=2147483647": (["plant.noise_position_std=0.01"], lambda row: True),
}


@pytest.mark.parametrize("master", ["fmpy", "native"])
@pytest.mark.parametrize("setting, expected", _override_cases())
def test_both_masters_answer_every_override_alike(master, setting, expected, tmp_path):
    """One table (tests/data/override_cases.json; its grammar cases are also the native
    master's unit test): the same --set gets the same answer from both command lines, and an
    accepted one reaches the FMU: the flight shows it."""
    if not expected:
        assert setting in ACCEPTED_OVERRIDE_EFFECTS, f"{setting}: say in ACCEPTED_OVERRIDE_EFFECTS how a flight shows it"
        visible_with, shows = ACCEPTED_OVERRIDE_EFFECTS[setting]
        p, row = _fly(master, [*visible_with, setting], tmp_path / "with")
        assert p.returncode == 0, p.stderr
        _, default_row = _fly(master, visible_with, tmp_path / "without")
        assert row != default_row, f"{setting}: the flight is the same as without it ({master})"
        assert shows(row), f"{setting}: the flight does not show it ({master}): {row}"
        return
    p, _ = _fly(master, [setting], tmp_path)
    if master == "fmpy":
        errors = [line for line in p.stderr.splitlines() if "error:" in line]
    else:
        errors = p.stderr.strip().splitlines()
    assert p.returncode == 2, (p.returncode, p.stdout, p.stderr)
    assert len(errors) == 1, p.stderr
    assert errors[0].split("error: ", 1)[1].startswith(expected), p.stderr


def test_controller_fmu_override_is_used(tmp_path):
    import json
    import shutil

    # A copy elsewhere runs, and the summary says that this file, not the SSP's, was flown.
    copy = tmp_path / "OtherController.fmu"
    shutil.copy(CONTROLLER_FMU, copy)
    p = cosim("--controller-fmu", str(copy), "--stop-time", "2", "--no-plots", "--out", str(tmp_path))
    assert p.returncode == 0, p.stderr
    with open(tmp_path / "paper_experiment_summary.json") as f:
        fmus = json.load(f)["fmus"]
    assert fmus["controller"]["source"] == str(copy)
    assert fmus["plant"]["source"] == "ssp:resources/QuadrotorPlant.fmu"  # the SSP's own
    # A broken file at that path is what fails: the override is really read.
    copy.write_bytes(b"not a zip")
    p = cosim("--controller-fmu", str(copy), "--stop-time", "2", "--no-plots", "--out", str(tmp_path))
    assert p.returncode == 2 and str(copy) in p.stderr, p.stderr


@pytest.mark.parametrize(
    "args, expected",
    [
        (["--ssp", "/nonexistent.ssp"], "/nonexistent.ssp"),
        (["--step", "0"], "communication step must be positive"),
        (["--step", "abc"], "'abc' is not a number"),
        (["--bogus"], "unknown option '--bogus'"),
    ],
)
def test_native_master_bad_input_gives_a_one_line_error_and_exit_status_2(args, expected):
    from conftest import NATIVE_BIN, SSP

    full = args if "--ssp" in args else ["--ssp", SSP, *args]
    p = subprocess.run([NATIVE_BIN, *full, "--stop-time", "0.01"], capture_output=True, text=True)
    assert p.returncode == 2, (p.returncode, p.stdout, p.stderr)
    assert expected in p.stderr, p.stderr
    assert len(p.stderr.strip().splitlines()) == 1, p.stderr
