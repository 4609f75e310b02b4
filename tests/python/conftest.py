"""Shared fixtures: paths to the packaged FMUs and cached closed-loop runs (each 93 s run is
done once per session and shared by the tests that check it)."""

import functools
import glob
import os
import subprocess
import tempfile

import numpy as np
import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

DIST = os.path.join(ROOT, "dist")
SSP = os.path.join(DIST, "PaperExperiment.ssp")
CONTROLLER_FMU = os.path.join(DIST, "MixingAdaptiveController.fmu")
PLANT_FMU = os.path.join(DIST, "QuadrotorPlant.fmu")
# Every model in modelDescription/ ships as dist/<model>.fmu (the XML file is named after it).
ALL_FMUS = sorted(os.path.join(DIST, os.path.basename(x)[: -len(".xml")] + ".fmu")
                  for x in glob.glob(os.path.join(ROOT, "modelDescription", "*.xml")))
CLOSED_LOOP_BIN = os.path.join(ROOT, "target", "release", "closed-loop")
NATIVE_BIN = os.path.join(ROOT, "target", "release", "cosim-native")


@pytest.fixture(scope="session", autouse=True)
def packaged():
    for p in (SSP, CONTROLLER_FMU, PLANT_FMU, CLOSED_LOOP_BIN, NATIVE_BIN):
        if not os.path.exists(p):
            pytest.exit(f"{p} is missing: run packaging/build_fmus.sh first", returncode=3)


@functools.lru_cache(maxsize=None)
def fmpy_run(inverse_inertia=None, algorithm="gauss-seidel", stop_time=None, adaptive=True):
    from cosim import fmpy_master, ssp

    overrides = []
    if inverse_inertia is not None:
        j = 1.0 / inverse_inertia
        overrides += [f"plant.Jx={j!r}", f"plant.Jy={j!r}"]
    if not adaptive:
        overrides.append("controller.adaptive=false")
    return fmpy_master.run(ssp.load(SSP), 0.001, stop_time, overrides, algorithm=algorithm)


_WORK = tempfile.mkdtemp(prefix="cosim-tests-")


@functools.lru_cache(maxsize=None)
def in_process_run(inverse_inertia=None):
    """The core's in-process closed loop at h = 1 ms with the built-in square, as a structured array."""
    out = os.path.join(_WORK, f"in_process_{inverse_inertia}.csv")
    args = [CLOSED_LOOP_BIN, "--step", "0.001", "--builtin-reference", "--out", out]
    if inverse_inertia is not None:
        args += ["--jx", repr(1.0 / inverse_inertia), "--jy", repr(1.0 / inverse_inertia)]
    subprocess.run(args, check=True, capture_output=True)
    return np.genfromtxt(out, delimiter=",", names=True)


def make_ssp(path, edit):
    """A copy of the packaged SSP whose SystemStructure.ssd is `edit(text)`; the FMUs are kept."""
    import zipfile

    with zipfile.ZipFile(SSP) as src, zipfile.ZipFile(path, "w", zipfile.ZIP_DEFLATED) as dst:
        for item in src.infolist():
            data = src.read(item.filename)
            if item.filename == "SystemStructure.ssd":
                data = edit(data.decode("utf-8")).encode("utf-8")
            dst.writestr(item, data)
    return str(path)
