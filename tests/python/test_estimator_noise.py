"""The 1/J estimators under the robustness map's sensor noise, through the native master: one
row of the book's bias table (sigma_rate = 0.01 rad/s, 1/J = 33.33, seeds 1-3), and the
noise-free flight. The figures are those `packaging/estimator_bias.py table` prints."""

import importlib.util
import os

import pytest

from conftest import NATIVE_BIN, ROOT, SSP


def _script(name):
    """A script of packaging/ as a module (it is a command, not part of the cosim package)."""
    spec = importlib.util.spec_from_file_location(name, os.path.join(ROOT, "packaging", f"{name}.py"))
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


estimator_bias = _script("estimator_bias")

TRUTH = 100.0 / 3.0
SEEDS = (1, 2, 3)


def final_estimates(estimator, seed, rate_std, noise=None):
    return estimator_bias.flight(NATIVE_BIN, SSP, TRUTH, estimator, seed, rate_std, noise=noise)


@pytest.mark.parametrize("seed", SEEDS)
def test_instrumental_variable_ends_within_2_percent_under_the_maps_noise(seed):
    for axis, estimate in zip(("pitch", "roll"), final_estimates(1, seed, 0.01)):
        assert abs(estimate / TRUTH - 1.0) < 0.02, (axis, seed, estimate)


def test_least_squares_row_of_the_table_is_biased_high_by_more_than_10_percent():
    # The paper's estimator on the same flights: the bias the instrumental one removes.
    runs = [final_estimates(0, s, 0.01) for s in SEEDS]
    for axis in (0, 1):
        mean = sum(r[axis] for r in runs) / len(runs)
        assert 1.10 < mean / TRUTH < 1.25, (axis, mean)


@pytest.mark.parametrize("estimator", (0, 1))
def test_noise_free_flights_end_within_half_a_percent(estimator):
    quiet = {k: 0.0 for k in estimator_bias.MAP_NOISE}
    for estimate in final_estimates(estimator, 1, 0.0, noise=quiet):
        assert abs(estimate / TRUTH - 1.0) < 0.005, (estimator, estimate)
