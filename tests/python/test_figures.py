"""What the report figures say, read from the plotting code's own figure descriptions.

The runs here are synthetic (a hover with a small square-like motion): the figures' words, not
the flight, are under test. One test renders every figure, to check the descriptions draw.
"""

from dataclasses import dataclass

import numpy as np

from cosim import plots

JX = JY = 0.03


@dataclass
class FakeResult:
    columns: list
    data: np.ndarray

    def column(self, name):
        return self.data[:, self.columns.index(name)]


def _run(estimate=25.0, z_wobble=2e-5):
    t = np.linspace(0.0, 10.0, 501)
    signals = {
        "time": t,
        "x": np.sin(t) / 2, "y": np.cos(t) / 2, "z": 0.45 + z_wobble * np.sin(5 * t),
        "x_ref_active": np.sin(t) / 2, "y_ref_active": np.cos(t) / 2, "z_ref_active": np.full_like(t, 0.45),
        "theta": 0.01 * np.sin(t), "phi": 0.01 * np.cos(t), "theta_ref": 0.01 * np.sin(t), "phi_ref": 0.01 * np.cos(t),
        "alpha_hat_pitch": np.full_like(t, estimate), "alpha_hat_roll": np.full_like(t, estimate),
    }
    return FakeResult(list(signals), np.column_stack(list(signals.values())))


def _lines(panel):
    return [line.label for line in panel.lines]


def test_single_run_figures_are_in_the_papers_order_and_name_mode_and_case():
    label = plots.RunLabel(mode="adaptive", case="true 1/J = 33.3")
    specs = plots.experiment_figure_specs(_run(33.0), JX, JY, "paper", label)
    assert [s.title.split(":")[0] for s in specs] == ["Fig. 5", "Fig. 6", "Fig. 7", "Fig. 8", "Fig. 9"]
    for s in specs:
        assert "adaptive" in s.title and "true 1/J = 33.3" in s.title, s.title


def test_fixed_mode_plots_no_estimate_and_names_the_candidate():
    label = plots.RunLabel(mode="fixed", fixed_candidate=3, case="true 1/J = 33.3")
    fig5 = plots.experiment_figure_specs(_run(), JX, JY, "paper", label)[0]
    panel = fig5.panels[0]
    assert not any("estimate" in text for text in _lines(panel)), _lines(panel)
    assert "fixed candidate 3" in fig5.title and "no estimation" in panel.title
    assert [text for _, text, _ in panel.hlines] == ["true 1/Jx = 1/Jy = 33.3"]
    default = plots.experiment_figure_specs(_run(), JX, JY, "paper", plots.RunLabel(mode="fixed"))[0]
    assert f"fixed candidate {plots.DEFAULT_FIXED_CANDIDATE}" in default.title


def test_the_estimate_panel_has_a_unit_and_the_true_values():
    fig5 = plots.experiment_figure_specs(_run(33.0), 0.03, 0.025, "paper", plots.RunLabel())[0]
    panel = fig5.panels[0]
    assert panel.ylabel == "1/J (1/(kg m²))"
    assert _lines(panel) == ["estimate of 1/Jx", "estimate of 1/Jy"]
    assert [text for _, text, _ in panel.hlines] == ["true 1/Jx = 33.3", "true 1/Jy = 40.0"]


def test_a_z_held_to_micrometres_is_drawn_on_a_readable_range():
    fig8 = plots.experiment_figure_specs(_run(z_wobble=2e-5), JX, JY, "paper", plots.RunLabel())[3]
    z = fig8.panels[2]
    assert z.ylabel == "z (m)"
    lo, hi = z.ylim
    assert abs((hi - lo) - plots.MIN_Z_SPAN) < 1e-12 and lo < 0.45 < hi
    # A z that really moves keeps matplotlib's own range.
    assert plots.experiment_figure_specs(_run(z_wobble=0.05), JX, JY, "p", plots.RunLabel())[3].panels[2].ylim is None


def test_comparison_shows_both_axes_units_true_value_and_the_fixed_candidate():
    runs = {"adaptive": _run(33.0), "fixed": _run()}
    labels = {"adaptive": plots.RunLabel(mode="adaptive"), "fixed": plots.RunLabel(mode="fixed", fixed_candidate=2)}
    spec = plots.comparison_figure_spec(runs, JX, JY, "c.png", labels)
    estimates = spec.panels[2]
    assert _lines(estimates) == ["1/Jx, adaptive", "1/Jy, adaptive"]
    assert estimates.ylabel == "1/J (1/(kg m²))"
    assert [text for _, text, _ in estimates.hlines] == ["true 1/Jx = 1/Jy = 33.3"]
    assert "fixed candidate 2 does not estimate" in estimates.title
    assert "fixed candidate 2" in _lines(spec.panels[1])


def test_every_figure_renders(tmp_path):
    label = plots.RunLabel(mode="fixed", fixed_candidate=4, case="case")
    paths = plots.experiment_figures(_run(), JX, JY, str(tmp_path), "p", label)
    paths.append(plots.comparison_figure({"adaptive": _run(33.0), "fixed": _run()}, JX, JY, str(tmp_path)))
    assert len(paths) == 6
    for p in paths:
        with open(p, "rb") as f:
            assert f.read(8) == b"\x89PNG\r\n\x1a\n"
