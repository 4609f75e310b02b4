"""fmpy's own checks on each FMU alone: `fmpy validate` and `fmpy simulate` with default start
values (the checklist's importer runs)."""

import subprocess

import numpy as np
from fmpy import simulate_fmu
from fmpy.validation import validate_fmu

from conftest import CONTROLLER_FMU, PLANT_FMU, ROOT

HOVER_PWM = 1.4 * 9.81 / (4 * 120)


def all_fmus():
    """dist/<id>.fmu for every model description in modelDescription/ (a new FMU is validated
    without an edit here)."""
    import glob
    import os
    import xml.etree.ElementTree as ET

    ids = sorted(ET.parse(p).getroot().find("CoSimulation").get("modelIdentifier")
                 for p in glob.glob(os.path.join(ROOT, "modelDescription", "*.xml")))
    assert len(ids) >= 2, ids
    return [os.path.join(ROOT, "dist", f"{i}.fmu") for i in ids]


def test_fmpy_validate_finds_no_problem_in_any_fmu():
    fmus = all_fmus()
    assert CONTROLLER_FMU in fmus and PLANT_FMU in fmus
    for fmu in fmus:
        assert validate_fmu(fmu) == [], fmu
        cli = subprocess.run([f"{ROOT}/.venv/bin/fmpy", "validate", fmu], capture_output=True, text=True)
        assert cli.returncode == 0 and "No problems found" in cli.stdout, cli.stdout + cli.stderr


def test_plant_alone_with_default_start_values_stays_in_hover():
    r = simulate_fmu(PLANT_FMU, stop_time=5.0, output_interval=0.01)
    assert len(r) == 501 and r["time"][-1] == 5.0
    # Default inputs are the hover PWM and the default initial state is hover at the corner.
    assert np.allclose(r["z"], 0.45, atol=1e-12)
    assert np.allclose(r["x"], -0.5, atol=1e-12)
    assert np.allclose(r["T1"], 1.4 * 9.81 / 4, rtol=1e-12)


def test_controller_alone_with_default_start_values_commands_hover():
    r = simulate_fmu(CONTROLLER_FMU, stop_time=5.0, output_interval=0.01)
    assert len(r) == 501 and r["time"][-1] == 5.0
    # Inputs default to the vehicle hovering on its reference: the command stays the hover PWM.
    for name in ("u1", "u2", "u3", "u4"):
        assert np.allclose(r[name], HOVER_PWM, rtol=1e-9), name
    assert np.all(r["alpha_hat_pitch"] == 25.0)  # no excitation, no adaptation
    weights = sum(r[f"beta_pitch[{j}]"] for j in range(1, 8))
    assert np.allclose(weights, 1.0, atol=1e-12)
