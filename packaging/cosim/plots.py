"""The report figures: the paper's Figs. 5-9 from one run, and an adaptive/fixed overlay."""

import os

import matplotlib

matplotlib.use("Agg")  # files only, no display needed
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def _save(fig, path):
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def _stacked_against_reference(t, rows, names, title, size, path):
    """One panel per (signal, reference, y label), sharing the time axis."""
    fig, axes = plt.subplots(len(rows), 1, figsize=size, sharex=True)
    for ax, (signal, reference, label) in zip(axes, rows):
        ax.plot(t, signal, label=names[0])
        ax.plot(t, reference, "--", label=names[1])
        ax.set_ylabel(label)
        ax.grid(True)
    axes[0].legend(loc="upper right")
    axes[0].set_title(title)
    axes[-1].set_xlabel("time (s)")
    return _save(fig, path)


def experiment_figures(result, true_jx, true_jy, out_dir, prefix="paper"):
    """Writes the PNGs for one run; returns their paths."""
    c = result.column
    t = c("time")
    paths = []

    fig = plt.figure(figsize=(7, 5.5))
    ax = fig.add_subplot(projection="3d")
    ax.plot(c("x"), c("y"), c("z"), label="actual")
    ax.plot(c("x_ref_active"), c("y_ref_active"), c("z_ref_active"), "--", label="desired")
    ax.set(xlabel="x (m)", ylabel="y (m)", zlabel="z (m)", title="3-D trajectory (cf. Fig. 6)")
    ax.set_zlim(0, 0.6)
    ax.legend()
    paths.append(_save(fig, os.path.join(out_dir, f"{prefix}_trajectory_3d.png")))

    fig, ax = plt.subplots(figsize=(6, 6))
    ax.plot(c("x_ref_active"), c("y_ref_active"), "--", color="k", label="desired square")
    ax.plot(c("x"), c("y"), label="actual")
    ax.set(xlabel="x (m)", ylabel="y (m)", title="x-y tracking (cf. Fig. 7)", aspect="equal")
    ax.grid(True)
    ax.legend()
    paths.append(_save(fig, os.path.join(out_dir, f"{prefix}_xy_path.png")))

    rows = [(c(n), c(f"{n}_ref_active"), f"{n} (m)") for n in "xyz"]
    path = os.path.join(out_dir, f"{prefix}_xyz_time.png")
    paths.append(_stacked_against_reference(t, rows, ("actual", "desired"), "Position against time (cf. Fig. 8)", (8, 7), path))

    fig, ax = plt.subplots(figsize=(8, 4.5))
    ax.plot(t, c("alpha_hat_pitch"), label="estimate of 1/Jx")
    ax.plot(t, c("alpha_hat_roll"), label="estimate of 1/Jy")
    same = abs(true_jx - true_jy) < 1e-12
    ax.axhline(1 / true_jx, color="k", linestyle="--", label=f"true 1/Jx{' = 1/Jy' if same else ''} = {1 / true_jx:.1f}")
    if not same:
        ax.axhline(1 / true_jy, color="grey", linestyle=":", label=f"true 1/Jy = {1 / true_jy:.1f}")
    ax.set(xlabel="time (s)", ylabel="1/J (1/kg m²)", title="Inertia estimates (cf. Fig. 5)", ylim=(-2, 52))
    ax.grid(True)
    ax.legend()
    paths.append(_save(fig, os.path.join(out_dir, f"{prefix}_inverse_inertia.png")))

    rows = [(c(n), c(f"{n}_ref"), label) for n, label in (("theta", "pitch θ (rad)"), ("phi", "roll φ (rad)"))]
    path = os.path.join(out_dir, f"{prefix}_attitude.png")
    title = "Attitude against its references (cf. Fig. 9)"
    paths.append(_stacked_against_reference(t, rows, ("measured", "reference"), title, (8, 5.5), path))
    return paths


def comparison_figure(results, out_dir, name="comparison_adaptive_fixed.png"):
    """Overlays several runs ({label: result}): x-y path, tracking error and 1/Jx estimate."""
    fig, axes = plt.subplots(1, 3, figsize=(15, 4.8))
    first = next(iter(results.values()))
    axes[0].plot(first.column("x_ref_active"), first.column("y_ref_active"), "--", color="k", label="desired")
    for label, r in results.items():
        t = r.column("time")
        err = np.hypot(r.column("x") - r.column("x_ref_active"), r.column("y") - r.column("y_ref_active"))
        axes[0].plot(r.column("x"), r.column("y"), label=label)
        axes[1].plot(t, 100 * err, label=label)
        if "fixed" not in label:  # fixed mode does not estimate: its alpha_hat is just the initial value
            axes[2].plot(t, r.column("alpha_hat_pitch"), label=label)
    axes[0].set(xlabel="x (m)", ylabel="y (m)", title="x-y path", aspect="equal")
    axes[1].set(xlabel="time (s)", ylabel="x-y error (cm)", title="tracking error")
    axes[2].set(xlabel="time (s)", ylabel="1/Jx estimate", title="estimate of 1/Jx (fixed mode does not estimate)")
    for ax in axes:
        ax.grid(True)
        ax.legend()
    return _save(fig, os.path.join(out_dir, name))
