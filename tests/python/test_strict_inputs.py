"""Inputs that cannot be honoured exactly are refused, naming what is wrong: `cosim-native
--batch` lines with an unknown key or a value of the wrong type, a standalone run whose stop time
is not a whole number of steps or whose inputs are not finite, and a cross-check result with
values that are not numbers or too few samples to compare. And every master quotes the FMU's
own message for a value it refuses, in both standards."""

import json
import os
import subprocess
import sys

import numpy as np
import pytest

from conftest import DIST, NATIVE_BIN, PLANT_FMU, ROOT, SSP

PYTHON = sys.executable
SSP3 = os.path.join(DIST, "PaperExperiment-fmi3.ssp")


def batch(*lines):
    text = "".join((line if isinstance(line, str) else json.dumps(line)) + "\n" for line in lines)
    p = subprocess.run([NATIVE_BIN, "--batch", "--ssp", SSP], input=text, capture_output=True, text=True, timeout=120)
    assert p.returncode == 0, p.stderr
    return [json.loads(line) for line in p.stdout.splitlines()]


@pytest.mark.parametrize("line, key, why", [
    ({"id": "a", "set": "plant.Jx=1", "stop_time": "0.01"}, '"set"', "expected a sequence"),
    ({"id": "b", "sets": ["plant.Jx=1"], "stop_time": "0.01"}, '"sets"', "unknown field"),
    ({"id": "c", "stop-time": "0.01"}, '"stop-time"', "unknown field"),
    ({"id": "d", "estimating": "yes", "stop_time": "0.01"}, '"estimating"', "expected a boolean"),
    ({"id": "e", "step": "nan", "stop_time": "0.01"}, '"step"', "not a finite number"),
    ({"id": "f", "true_alpha_pitch": [1], "stop_time": "0.01"}, '"true_alpha_pitch"', ""),
])
def test_a_batch_line_with_an_unknown_key_or_a_wrong_type_is_refused_naming_the_key(line, key, why):
    [answer] = batch(line)
    assert answer["id"] == line["id"]
    assert answer["flown"] is False, answer
    assert f"key {key}" in answer["error"] and why in answer["error"], answer["error"]


def test_a_batch_line_that_is_not_an_object_is_refused_and_a_good_one_flies():
    bad, good = batch(json.dumps(["r", [], None, None, None, None, False]),
                      {"id": "g", "set": ["plant.Jx=0.03"], "stop_time": "0.01", "estimating": True})
    assert bad["flown"] is False and "not a JSON object" in bad["error"], bad
    assert good["flown"] is True and good["error"] is None, good


def standalone(tmp_path, inputs, *args):
    path = tmp_path / "in.csv"
    path.write_text(inputs)
    return subprocess.run([NATIVE_BIN, "--fmu", PLANT_FMU, "--inputs", str(path), "--out", str(tmp_path / "o.csv"),
                           *args], capture_output=True, text=True, timeout=120)


def test_a_standalone_run_refuses_what_it_cannot_honour_exactly(tmp_path):
    hover = "time,u1,u2,u3,u4\n0,0.5,0.5,0.5,0.5\n"
    # Steps beyond what a run can hold (their count would overflow the row buffer's size).
    p = standalone(tmp_path, hover, "--stop-time", "1e300", "--step", "1")
    assert p.returncode == 2 and "more than a standalone run records" in p.stderr, p.stderr
    p = standalone(tmp_path, hover, "--stop-time", "0.0015", "--step", "0.001")
    assert p.returncode == 2 and "not a whole number of steps" in p.stderr, p.stderr
    p = standalone(tmp_path, hover + "0.001,nan,0.5,0.5,0.5\n", "--stop-time", "0.002", "--step", "0.001")
    assert p.returncode == 2 and "in.csv:3:" in p.stderr and "not a finite number" in p.stderr, p.stderr
    p = standalone(tmp_path, "time,u1,u2,u3,u4\n0.5,0.5,0.5,0.5,0.5\n", "--stop-time", "1", "--step", "0.001")
    assert p.returncode == 2 and "starts at 0.5 s" in p.stderr, p.stderr
    ok = standalone(tmp_path, hover, "--stop-time", "0.01", "--step", "0.001")
    assert ok.returncode == 0, ok.stderr


def _reference(tmp_path):
    t = np.round(np.arange(0, 1.0 + 0.005, 0.01), 10)
    y = np.sin(2 * np.pi * t)
    np.savetxt(tmp_path / "M_ref.csv", np.column_stack([t, y]), delimiter=",", header="time,y", comments="",
               fmt="%.17g")
    (tmp_path / "M_ref.opt").write_text("StepSize, 0.01\nStartTime, 0\nStopTime, 1\n")
    return t, y


def test_the_cross_check_fails_a_result_with_too_few_samples_or_values_that_are_not_numbers(tmp_path):
    from cosim import crosscheck

    t, y = _reference(tmp_path)
    ref = str(tmp_path / "M_ref.csv")

    def result(name, tt, yy):
        path = tmp_path / name
        np.savetxt(path, np.column_stack([tt, yy]), delimiter=",", header="time,y", comments="", fmt="%.17g")
        return str(path)

    assert crosscheck.check(result("same.csv", t, y), ref) == []
    ends = crosscheck.check(result("ends.csv", t[[0, -1]], y[[0, -1]]), ref)
    assert len(ends) == 1 and "too few to compare" in ends[0], ends
    holey = y.copy()
    holey[40:60] = np.nan
    nan = crosscheck.check(result("nan.csv", t, holey), ref)
    assert len(nan) == 1 and "'y' is nan in row 41" in nan[0], nan


def run(*args):
    return subprocess.run([PYTHON, "-m", "cosim", "run", "--no-plots", "--stop-time", "0.01", *args], cwd=ROOT,
                          capture_output=True, text=True, timeout=300)


# Values the controller refuses, each with the FMU's own reason.
REFUSED = [
    (["--mode", "fixed", "--fixed-candidate", "9"], "fixed_candidate = 9: must be in 1..=7"),  # an Integer
    (["--set", "controller.pwm_max=-5"], "pwm_max: -5.0 must exceed pwm_min"),  # a Real
]


@pytest.mark.parametrize("ssp", [SSP, SSP3], ids=["fmi2", "fmi3"])
@pytest.mark.parametrize("args, message", REFUSED, ids=["integer", "real"])
def test_the_fmpy_master_quotes_the_fmu_s_message_for_a_refused_value(ssp, args, message, tmp_path):
    p = run("--ssp", ssp, "--out", str(tmp_path), *args)
    assert p.returncode == 2, p.stderr
    assert message in p.stderr and "no message logged" not in p.stderr, p.stderr


@pytest.mark.parametrize("ssp", [SSP, SSP3], ids=["fmi2", "fmi3"])
@pytest.mark.parametrize("setting, message", [("controller.fixed_candidate=9", REFUSED[0][1]),
                                              ("controller.pwm_max=-5", REFUSED[1][1])], ids=["integer", "real"])
def test_the_native_master_quotes_the_fmu_s_message_for_a_refused_value(ssp, setting, message):
    p = subprocess.run([NATIVE_BIN, "--ssp", ssp, "--stop-time", "0.01", "--set", setting, "--out", os.devnull],
                       capture_output=True, text=True, timeout=120)
    assert p.returncode == 2 and message in p.stderr, p.stderr


def test_the_messages_name_the_masters_the_options_offer(tmp_path):
    p = run("--ssp", SSP3, "--master", "libcosim", "--out", str(tmp_path))
    assert p.returncode == 2, p.stderr
    assert "--master fmpy" in p.stderr and "cosim-native" in p.stderr, p.stderr
