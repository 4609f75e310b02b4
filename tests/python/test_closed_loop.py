"""End to end through fmpy: the paper's experiment meets the core's closed-loop criteria for the
nominal inertia and for true 1/J = 15 and 45."""

import numpy as np
import pytest

from conftest import fmpy_run
from cosim import metrics


@pytest.mark.parametrize("inverse_inertia", [None, 15.0, 45.0])
def test_paper_experiment_through_fmpy_meets_the_criteria(inverse_inertia):
    r = fmpy_run(inverse_inertia)
    assert r.data.shape[0] == 93000
    j = 0.03 if inverse_inertia is None else 1.0 / inverse_inertia
    s = metrics.summary(r, j, j)
    for axis in ("pitch", "roll"):
        truth = s[f"true_alpha_{axis}"]
        assert abs(s[f"alpha_hat_{axis}"] - truth) / truth < 0.05, (axis, s)
    assert s["xy_rms"] < 0.02, s
    assert s["z_max_error"] < 0.01, s
    # No saturation: every PWM stays strictly inside [0, 1].
    for k in range(1, 5):
        u = r.column(f"u{k}")
        assert np.all((u > 0.0) & (u < 1.0))
