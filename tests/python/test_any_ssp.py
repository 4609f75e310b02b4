"""The masters run any SSP, not only the paper's two components: here a third component (a twin
plant fed the same commands) is added to the SSD alone, with no change to any master."""

import subprocess

import numpy as np

from conftest import NATIVE_BIN, make_ssp
from cosim import fmpy_master, ssp
from test_ssp_readers import add_twin_plant


def test_a_third_component_runs_in_fmpy_and_native_and_both_agree_exactly(tmp_path):
    path = make_ssp(tmp_path / "twin.ssp", add_twin_plant)
    r = fmpy_master.run(ssp.load(path), 0.001, 8.0)
    # Shared output names are prefixed with the component; the controller's are unique.
    for name in ("plant.x", "twin.x", "plant.theta", "twin.theta", "u1", "alpha_hat_pitch"):
        assert name in r.columns, name
    # The twin takes the same commands from the same start, so it flies the same samples.
    for name in ("x", "y", "z", "theta", "phi", "psi", "vx"):
        assert np.array_equal(r.column(f"plant.{name}"), r.column(f"twin.{name}")), name
    assert np.ptp(r.column("plant.x")) > 0.1  # the first leg moved it: not a comparison of constants
    out = tmp_path / "native.csv"
    p = subprocess.run([NATIVE_BIN, "--ssp", path, "--stop-time", "8", "--out", str(out)], capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    with open(out) as f:
        header = f.readline().strip().split(",")
    native = np.loadtxt(out, delimiter=",", skiprows=1)
    assert header == r.columns
    assert np.array_equal(native, r.data)


def test_overrides_name_any_component(tmp_path):
    from cosim import UserError
    import pytest

    path = make_ssp(tmp_path / "twin.ssp", add_twin_plant)
    r = fmpy_master.run(ssp.load(path), 0.001, 7.0, ["twin.Jx=0.05"])
    # A softer twin (larger Jx) on the same commands now pitches differently from the plant.
    assert not np.array_equal(r.column("plant.theta"), r.column("twin.theta"))
    with pytest.raises(UserError, match=r"no component 'wind' \(the system has controller, plant, twin\)"):
        fmpy_master.run(ssp.load(path), 0.001, 2.0, ["wind.speed=3"])
