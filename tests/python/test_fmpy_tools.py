"""fmpy's own checks on each FMU alone: `fmpy validate` and `fmpy simulate` with default start
values (the checklist's importer runs)."""

import os
import subprocess

import numpy as np
import pytest
from fmpy import simulate_fmu
from fmpy.validation import validate_fmu

from conftest import ALL_FMUS, CONTROLLER_FMU, DIST, PLANT_FMU, ROOT


HOVER_PWM = 1.4 * 9.81 / (4 * 120)


def test_fmpy_validate_finds_no_problem_in_any_fmu():
    assert len(ALL_FMUS) >= 3 and CONTROLLER_FMU in ALL_FMUS and PLANT_FMU in ALL_FMUS
    for fmu in ALL_FMUS:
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


def test_wind_alone_is_calm_by_default_and_blows_with_its_parameters():
    fmu = os.path.join(DIST, "WindDisturbance.fmu")
    r = simulate_fmu(fmu, stop_time=5.0, output_interval=0.01)
    assert len(r) == 501 and not np.any(r["wind_x"]) and not np.any(r["wind_z"])
    start = {"steady_x": 2.0, "gust_z_amplitude": 1.5, "gust_z_start": 1.0, "gust_z_duration": 2.0}
    r = simulate_fmu(fmu, stop_time=5.0, output_interval=0.01, start_values=start)
    assert np.all(r["wind_x"] == 2.0)
    # The 1-cos gust peaks at 1.5 m/s at t = 2 s and is over by t = 3 s.
    t = r["time"]
    assert r["wind_z"][np.argmin(np.abs(t - 2.0))] == pytest.approx(1.5, abs=1e-12)
    assert not np.any(r["wind_z"][t > 3.0 + 1e-9])
