"""The masters agree: fmpy (Gauss-Seidel), the native Rust master and the core's in-process loop
give the same samples bit for bit; fmpy (Jacobi) = libcosim running the SSP as it is, to
round-off (libcosim forms t and h from integer nanoseconds)."""

import numpy as np

from conftest import SSP, fmpy_run, in_process_run
from cosim import libcosim_master

COMPARED = ["x", "y", "z", "vx", "vy", "theta", "phi", "psi", "theta_dot", "phi_dot", "alpha_hat_pitch",
            "alpha_hat_roll", "u1", "u2", "u3", "u4", "theta_ref", "phi_ref"]


def relative_difference(a, b):
    """max |a - b| / max |b|: relative to the signal's own scale (no division by zero crossings).
    Signals that stay at round-off level (yaw never leaves ~1e-15 rad) are taken at a 1e-6 scale."""
    return float(np.max(np.abs(a - b)) / max(np.max(np.abs(b)), 1e-6))


def test_fmpy_gauss_seidel_matches_the_in_process_core_bit_for_bit():
    for inverse_inertia in (None, 15.0):
        r = fmpy_run(inverse_inertia)
        base = in_process_run(inverse_inertia)
        assert len(base) == r.data.shape[0] == 93000
        assert np.array_equal(r.column("time"), base["time"])
        for name in COMPARED:
            # Same algorithm, same arithmetic in the same order: identical doubles.
            assert np.array_equal(r.column(name), base[name]), (inverse_inertia, name, relative_difference(r.column(name), base[name]))


def test_libcosim_runs_the_ssp_as_it_is_and_matches_fmpy_jacobi():
    lc = libcosim_master.run(SSP, None, 93.0)
    fj = fmpy_run(None, "jacobi")
    # libcosim's rows are t_1..t_n; the fmpy master's row k is t_k, so compare rows 1..n-1.
    t = lc.column("time")
    assert np.allclose(t, np.arange(1, len(t) + 1) * 1e-3, rtol=0, atol=1e-12)
    n = len(t) - 1
    for name in COMPARED:
        a, b = fj.column(name)[1 : n + 1], lc.column(name)[:n]
        # Same algorithm; libcosim forms t and h from integer nanoseconds, which differs from
        # k*h in the last bits, so agreement is to round-off growth rather than bit for bit.
        d = relative_difference(a, b)
        assert d <= 1e-6, (name, d)
    # And the paper's criteria hold under libcosim too.
    assert abs(lc.column("alpha_hat_pitch")[-1] - 1 / 0.03) < 0.05 / 0.03


def test_jacobi_and_gauss_seidel_differ_only_by_the_one_step_actuation_delay():
    gs, j = fmpy_run(None), fmpy_run(None, "jacobi")
    # Not the same samples (the plant sees u one step later)...
    assert relative_difference(j.column("x"), gs.column("x")) > 1e-9
    # ...but the same flight to well under a millimetre.
    assert np.max(np.abs(j.column("x") - gs.column("x"))) < 1e-3


def test_native_rust_master_matches_fmpy_bit_for_bit(tmp_path):
    import subprocess

    from conftest import NATIVE_BIN

    out = tmp_path / "native.csv"
    p = subprocess.run([NATIVE_BIN, "--ssp", SSP, "--out", str(out)], capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    with open(out) as f:
        header = f.readline().strip().split(",")
    native = np.loadtxt(out, delimiter=",", skiprows=1)
    r = fmpy_run(None)
    # Every recorded column, by the same names, and the same doubles (the CSV holds each value's
    # shortest round-trip form).
    assert header == r.columns
    assert native.shape == r.data.shape
    for i, name in enumerate(header):
        assert np.array_equal(native[:, i], r.data[:, i]), name
