"""The FMI 3.0 FMUs' aarch64-linux binaries are flown, not only built: a minimal FMI 3.0
importer (tests/fmi3/fmi3_step.c), compiled for aarch64 and run under qemu-aarch64, steps each
model's aarch64 binary on recorded inputs, and the same importer compiled for the host steps the
x86_64-linux binary on the same inputs. The two runs must agree, to libm's round-off: every
output of the plant, the controller (on the measurements of the paper's closed loop) and the wind
(steady wind and 1 − cos gusts).

It needs gcc, gcc-aarch64-linux-gnu and qemu-user (packaging/lib/setup.sh:
ensure_aarch64_toolchain): without them it fails, it does not skip."""

import os
import shutil
import subprocess

import numpy as np
import pytest

from conftest import DIST, ROOT, SSP
from cosim import archive, crosscheck, fmpy_master, ssp

SOURCE = os.path.join(ROOT, "tests", "fmi3", "fmi3_step.c")
SYSROOT = "/usr/aarch64-linux-gnu"


@pytest.fixture(scope="module")
def importers(tmp_path_factory):
    """(host build, aarch64 build) of the minimal importer."""
    for tool in ("gcc", "aarch64-linux-gnu-gcc", "qemu-aarch64"):
        assert shutil.which(tool), f"{tool} is missing: packaging/lib/setup.sh ensure_aarch64_toolchain installs it"
    out = tmp_path_factory.mktemp("fmi3-importer")
    built = []
    for cc, name in (("gcc", "host"), ("aarch64-linux-gnu-gcc", "aarch64")):
        exe = str(out / f"fmi3_step-{name}")
        subprocess.run([cc, "-O2", "-Wall", "-Wextra", "-Werror", "-o", exe, SOURCE, "-ldl"], check=True)
        built.append(exe)
    return built


@pytest.fixture(scope="module")
def measurements():
    """The paper's closed loop, first 10 s, through fmpy (FMI 2.0)."""
    return fmpy_master.run(ssp.load(SSP), 0.001, 10.0, [])


def _fly(exe, qemu, library, token, step, inputs, in_vrs, out_vrs, n_out, sets):
    args = (["qemu-aarch64", "-L", SYSROOT] if qemu else []) + [
        exe, library, token, repr(step), ",".join(map(str, in_vrs)), ",".join(map(str, out_vrs)), str(n_out)
    ] + [f"{vr}={x!r}" for vr, x in sets]
    text = "\n".join(" ".join(repr(float(x)) for x in row) for row in inputs) + "\n"
    p = subprocess.run(args, input=text, capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    assert p.stderr == "", p.stderr
    return np.loadtxt(p.stdout.splitlines(), ndmin=2)


def _case(model, measurements):
    """(step, input names, inputs, Float64 parameters set) of each model's case."""
    if model == "QuadrotorPlant":
        names, rows = crosscheck._plant_inputs(0.0286125)
        return crosscheck.STEP, names[1:], rows[:, 1:], {}
    measured = ["x", "y", "z", "vx", "vy", "vz", "theta", "phi", "psi", "theta_dot", "phi_dot", "psi_dot"]
    if model == "MixingAdaptiveController":
        return 0.001, measured, np.column_stack([measurements.column(n) for n in measured]), {}
    gust = {"steady_x": 2.0, "steady_y": -1.0, "gust_x_amplitude": 3.0, "gust_x_start": 1.0,
            "gust_x_duration": 2.0, "gust_z_amplitude": 0.5, "gust_z_start": 4.0, "gust_z_duration": 1.5}
    return 0.001, ["z"], measurements.column("z")[:, None], gust


@pytest.mark.parametrize("model", ["QuadrotorPlant", "MixingAdaptiveController", "WindDisturbance"])
def test_the_aarch64_binary_flies_as_the_x86_64_one(importers, measurements, model, tmp_path):
    from fmpy import read_model_description

    path = os.path.join(DIST, f"{model}-fmi3.fmu")
    assert os.path.isfile(path), f"{path} is missing: run packaging/build_fmus.sh"
    unzipped = archive.extract_fmu(path)
    try:
        md = read_model_description(unzipped)
        by_name = {v.name: v for v in md.modelVariables}
        step, in_names, inputs, params = _case(model, measurements)
        outputs = [v for v in md.modelVariables if v.causality == "output" and v.type == "Float64"]
        n_out = sum(int(v.shape[0]) if v.dimensions else 1 for v in outputs)
        sets = [(by_name[n].valueReference, x) for n, x in params.items()]
        common = (md.guid, step, inputs, [by_name[n].valueReference for n in in_names],
                  [v.valueReference for v in outputs], n_out, sets)
        lib = os.path.join(unzipped, "binaries", "{}", f"{model}.so")
        host = _fly(importers[0], False, lib.format("x86_64-linux"), *common)
        arm = _fly(importers[1], True, lib.format("aarch64-linux"), *common)
    finally:
        shutil.rmtree(unzipped, ignore_errors=True)
    assert host.shape == arm.shape == (len(inputs), 1 + n_out)
    # The case moves the outputs: not a comparison of constants.
    assert np.max(np.ptp(host[:, 1:], axis=0)) > 1e-3
    # IEEE-754 doubles without fused multiply-add on both; only libm may round differently
    # (as for the companion computer's mac-adapter): within 1e-9 of each signal's scale, a
    # scale of at least 1e-3. Measured: the plant and the wind bit for bit, the controller's
    # mixing weights within 5e-13 (from 5 s, when the first leg starts).
    scale = np.maximum(np.max(np.abs(host), axis=0), 1e-3)
    worst = float(np.max(np.abs(host - arm) / scale))
    assert worst <= 1e-9, worst
