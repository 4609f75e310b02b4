"""Tracking and estimation metrics of a run (the same criteria as the core's closed-loop tests)."""

import numpy as np


def summary(result, true_jx, true_jy, settle=1.0):
    """Dict of RMS errors (after `settle` s), final estimates and timing."""
    t = result.column("time")
    keep = t >= settle
    if not keep.any():
        # A flight shorter than the settling time: measured over all of it.
        keep = np.ones_like(keep)
    ex = result.column("x") - result.column("x_ref_active")
    ey = result.column("y") - result.column("y_ref_active")
    ez = result.column("z") - result.column("z_ref_active")
    duration = result.case["stop_time"]
    return {
        "xy_rms": float(np.sqrt(np.mean(ex[keep] ** 2 + ey[keep] ** 2))),
        "z_rms": float(np.sqrt(np.mean(ez[keep] ** 2))),
        "z_max_error": float(np.max(np.abs(ez[keep]))),
        "alpha_hat_pitch": float(result.column("alpha_hat_pitch")[-1]),
        "alpha_hat_roll": float(result.column("alpha_hat_roll")[-1]),
        "true_alpha_pitch": 1.0 / true_jx,
        "true_alpha_roll": 1.0 / true_jy,
        "wall_time": result.wall_time,
        "real_time_factor": duration / result.wall_time,
        "fmu_time": result.fmu_time,
    }


def format_summary(label, s, adaptive=True):
    estimates = (
        f"  1/Jx estimate {s['alpha_hat_pitch']:.3f} (true {s['true_alpha_pitch']:.3f}), "
        f"1/Jy estimate {s['alpha_hat_roll']:.3f} (true {s['true_alpha_roll']:.3f})"
        if adaptive
        else f"  fixed candidate, no estimation (true 1/Jx {s['true_alpha_pitch']:.3f}, 1/Jy {s['true_alpha_roll']:.3f})"
    )
    lines = [
        f"{label}:",
        f"  x-y tracking RMS {100 * s['xy_rms']:.2f} cm, z RMS {100 * s['z_rms']:.3f} cm (max {100 * s['z_max_error']:.3f} cm)",
        estimates,
        f"  run time {s['wall_time']:.2f} s, {s['real_time_factor']:.1f}x real time",
    ]
    if s.get("fmu_time") is not None:
        lines.append(f"  time inside the FMUs {s['fmu_time']:.2f} s ({100 * s['fmu_time'] / s['wall_time']:.0f} %)")
    return "\n".join(lines)
