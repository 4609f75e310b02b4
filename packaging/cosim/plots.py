"""The report figures: the paper's Figs. 5-9 from one run, and an adaptive/fixed overlay.

Each figure is first described as data (`Figure`, `Panel`, `Line`): titles, axis labels with
units, the lines and their legends. Only `render` touches matplotlib. The tests read the
descriptions, so what a figure says is checked without reading pixels.
"""

import os
from dataclasses import dataclass, field

import numpy as np

# The default candidate in fixed mode (the controller FMU's `fixed_candidate` start value).
DEFAULT_FIXED_CANDIDATE = 5
# The narrowest z range a panel shows, m: a hover held to micrometres would otherwise be drawn
# as noise on an offset axis.
MIN_Z_SPAN = 0.02


@dataclass
class Line:
    label: str
    x: np.ndarray
    y: np.ndarray
    style: str = "-"
    z: np.ndarray = None  # only in a 3-D panel


@dataclass
class Panel:
    xlabel: str
    ylabel: str
    lines: list
    title: str = ""
    zlabel: str = ""
    ylim: tuple = None
    zlim: tuple = None
    equal_aspect: bool = False
    hlines: list = field(default_factory=list)  # (value, label, style)


@dataclass
class Figure:
    filename: str
    title: str
    panels: list
    size: tuple = (8, 5)
    columns: int = 1
    projection: str = None  # "3d" for the trajectory


@dataclass
class RunLabel:
    """What one run was: its mode, the fixed candidate (fixed mode), and the case (e.g. 1/J)."""

    mode: str = "adaptive"
    fixed_candidate: int = None
    case: str = ""

    def text(self):
        mode = self.mode
        if self.mode == "fixed":
            mode = f"fixed candidate {self.fixed_candidate or DEFAULT_FIXED_CANDIDATE}"
        return f"{mode}, {self.case}" if self.case else mode


def _z_limits(*series):
    lo = min(float(np.min(s)) for s in series)
    hi = max(float(np.max(s)) for s in series)
    if hi - lo >= MIN_Z_SPAN:
        return None
    mid = 0.5 * (lo + hi)
    return (mid - MIN_Z_SPAN / 2, mid + MIN_Z_SPAN / 2)


def _estimate_panel(t, columns, true_jx, true_jy, label, title="1/J estimates"):
    """The 1/J panel: the estimates (adaptive only) and the true values. In fixed mode the
    estimators do not run, so no estimate is drawn."""
    lines = []
    if label.mode == "adaptive":
        lines = [Line("estimate of 1/Jx", t, columns("alpha_hat_pitch")),
                 Line("estimate of 1/Jy", t, columns("alpha_hat_roll"))]
    same = abs(true_jx - true_jy) < 1e-12
    hlines = [(1 / true_jx, f"true 1/Jx{' = 1/Jy' if same else ''} = {1 / true_jx:.1f}", "--")]
    if not same:
        hlines.append((1 / true_jy, f"true 1/Jy = {1 / true_jy:.1f}", ":"))
    if label.mode == "fixed":
        title += f" (fixed candidate {label.fixed_candidate or DEFAULT_FIXED_CANDIDATE}: no estimation)"
    return Panel("time (s)", "1/J (1/(kg m²))", lines, title=title, ylim=(-2, 52), hlines=hlines)


def experiment_figure_specs(result, true_jx, true_jy, prefix="paper", label=None):
    """The descriptions of Figs. 5-9 for one run, in the paper's order."""
    label = label or RunLabel()
    c = result.column
    t = c("time")
    run = f" — {label.text()}"

    fig5 = Figure(f"{prefix}_inverse_inertia.png", f"Fig. 5: inertia estimates{run}",
                  [_estimate_panel(t, c, true_jx, true_jy, label, title="")], size=(8, 4.5))
    fig6 = Figure(f"{prefix}_trajectory_3d.png", f"Fig. 6: 3-D trajectory{run}",
                  [Panel("x (m)", "y (m)", [Line("actual", c("x"), c("y"), z=c("z")),
                                            Line("desired", c("x_ref_active"), c("y_ref_active"), "--",
                                                 z=c("z_ref_active"))], zlabel="z (m)", zlim=(0, 0.6))],
                  size=(7, 5.5), projection="3d")
    fig7 = Figure(f"{prefix}_xy_path.png", f"Fig. 7: x-y tracking{run}",
                  [Panel("x (m)", "y (m)", [Line("desired square", c("x_ref_active"), c("y_ref_active"), "--"),
                                            Line("actual", c("x"), c("y"))], equal_aspect=True)], size=(6, 6))
    position = []
    for n in "xyz":
        actual, desired = c(n), c(f"{n}_ref_active")
        ylim = _z_limits(actual, desired) if n == "z" else None
        position.append(Panel("time (s)", f"{n} (m)", [Line("actual", t, actual), Line("desired", t, desired, "--")],
                              ylim=ylim))
    fig8 = Figure(f"{prefix}_xyz_time.png", f"Fig. 8: position against time{run}", position, size=(8, 7))
    attitude = [Panel("time (s)", label_text, [Line("measured", t, c(n)), Line("reference", t, c(f"{n}_ref"), "--")])
                for n, label_text in (("theta", "pitch θ (rad)"), ("phi", "roll φ (rad)"))]
    fig9 = Figure(f"{prefix}_attitude.png", f"Fig. 9: attitude against its references{run}", attitude, size=(8, 5.5))
    return [fig5, fig6, fig7, fig8, fig9]


def comparison_figure_spec(results, true_jx, true_jy, name="comparison_adaptive_fixed.png", labels=None):
    """The overlay of several runs ({name: result}): x-y path, tracking error, and both 1/J
    estimates with their true values. `labels` ({name: RunLabel}) say what each run was."""
    labels = {key: (labels or {}).get(key) or RunLabel(mode="fixed" if "fixed" in key else "adaptive")
              for key in results}
    first = next(iter(results.values()))
    path = [Line("desired", first.column("x_ref_active"), first.column("y_ref_active"), "--")]
    error, estimates = [], []
    for key, r in results.items():
        text = labels[key].text()
        t = r.column("time")
        err = np.hypot(r.column("x") - r.column("x_ref_active"), r.column("y") - r.column("y_ref_active"))
        path.append(Line(text, r.column("x"), r.column("y")))
        error.append(Line(text, t, 100 * err))
        if labels[key].mode == "adaptive":
            estimates.append(Line(f"1/Jx, {text}", t, r.column("alpha_hat_pitch")))
            estimates.append(Line(f"1/Jy, {text}", t, r.column("alpha_hat_roll"), ":"))
    title = "1/J estimates"
    fixed = [label.text() for label in labels.values() if label.mode == "fixed"]
    if fixed:
        title += "; " + ", ".join(f"{text} does not estimate" for text in fixed)
    same = abs(true_jx - true_jy) < 1e-12
    hlines = [(1 / true_jx, f"true 1/Jx{' = 1/Jy' if same else ''} = {1 / true_jx:.1f}", "--")]
    if not same:
        hlines.append((1 / true_jy, f"true 1/Jy = {1 / true_jy:.1f}", ":"))
    panels = [
        Panel("x (m)", "y (m)", path, title="x-y path", equal_aspect=True),
        Panel("time (s)", "x-y error (cm)", error, title="tracking error"),
        Panel("time (s)", "1/J (1/(kg m²))", estimates, title=title, ylim=(-2, 52), hlines=hlines),
    ]
    cases = {label.case for label in labels.values() if label.case}
    title = "Adaptive against fixed" + (f" — {', '.join(sorted(cases))}" if cases else "")
    return Figure(name, title, panels, size=(15, 4.8), columns=3)


def render(spec, out_dir):
    """Draws one figure description into out_dir; returns the file's path."""
    import matplotlib

    matplotlib.use("Agg")  # files only, no display needed
    import matplotlib.pyplot as plt

    fig = plt.figure(figsize=spec.size)
    rows = int(np.ceil(len(spec.panels) / spec.columns))
    shared = None
    for i, panel in enumerate(spec.panels):
        kw = {"projection": spec.projection} if spec.projection else {}
        if spec.columns == 1 and shared is not None:
            kw["sharex"] = shared
        ax = fig.add_subplot(rows, spec.columns, i + 1, **kw)
        if spec.columns == 1 and shared is None and len(spec.panels) > 1:
            shared = ax
        for line in panel.lines:
            if line.z is not None:
                ax.plot(line.x, line.y, line.z, line.style, label=line.label)
            else:
                ax.plot(line.x, line.y, line.style, label=line.label)
        for value, text, style in panel.hlines:
            ax.axhline(value, color="k", linestyle=style, label=text)
        ax.set_xlabel(panel.xlabel)
        ax.set_ylabel(panel.ylabel)
        if panel.zlabel:
            ax.set_zlabel(panel.zlabel)
        if panel.zlim:
            ax.set_zlim(*panel.zlim)
        if panel.ylim:
            ax.set_ylim(*panel.ylim)
        if panel.title:
            ax.set_title(panel.title)
        if panel.equal_aspect:
            ax.set_aspect("equal")
        if spec.projection != "3d":
            ax.ticklabel_format(axis="y", useOffset=False)
            ax.grid(True)
        if panel.lines or panel.hlines:
            ax.legend(loc="upper right", fontsize="small")
    fig.suptitle(spec.title)
    fig.tight_layout()
    path = os.path.join(out_dir, spec.filename)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def experiment_figures(result, true_jx, true_jy, out_dir, prefix="paper", label=None):
    """Writes the PNGs of Figs. 5-9 for one run; returns their paths."""
    return [render(s, out_dir) for s in experiment_figure_specs(result, true_jx, true_jy, prefix, label)]


def comparison_figure(results, true_jx, true_jy, out_dir, name="comparison_adaptive_fixed.png", labels=None):
    """Writes the adaptive/fixed overlay; returns its path."""
    return render(comparison_figure_spec(results, true_jx, true_jy, name, labels), out_dir)
