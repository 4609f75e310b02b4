"""Tracking and estimation metrics of a run (the same criteria as the core's closed-loop tests).
Each metric has one definition here: `summary` (cosim run) and `flight_metrics` (cosim sweep,
for either master) both use these functions."""

import numpy as np

SETTLE = 1.0  # s: the RMS errors leave out the first second (the start from hover)
# A flight has diverged from the first row where the vehicle tilts beyond this (rad, the angle
# between body and world z) or is this far from its reference (m, horizontally or in z), or a
# recorded signal is not finite. The controller limits its tilt references to 0.2 rad.
DIVERGENCE_TILT = 1.0
DIVERGENCE_DISTANCE = 5.0
ESTIMATE_TIMES = (20.0, 60.0, 93.0)


def settled(t, settle=SETTLE):
    """The samples after the settling time; all of them for a flight shorter than that."""
    keep = t >= settle
    return keep if keep.any() else np.ones_like(keep)


def xy_rms(t, ex, ey, settle=SETTLE):
    keep = settled(t, settle)
    return float(np.sqrt(np.mean(ex[keep] ** 2 + ey[keep] ** 2)))


def z_rms(t, ez, settle=SETTLE):
    keep = settled(t, settle)
    return float(np.sqrt(np.mean(ez[keep] ** 2)))


def tilt(theta, phi):
    """Angle between the body z axis and the world z axis (rad)."""
    return np.arccos(np.clip(np.cos(theta) * np.cos(phi), -1.0, 1.0))


def divergence_time(t, ex, ey, ez, tilts, signals):
    """Time of the first diverged row (see DIVERGENCE_*), or NaN."""
    with np.errstate(invalid="ignore"):
        bad = (tilts > DIVERGENCE_TILT) | (np.hypot(ex, ey) > DIVERGENCE_DISTANCE) | (np.abs(ez) > DIVERGENCE_DISTANCE)
    for s in signals:
        bad |= ~np.isfinite(s)
    hits = np.flatnonzero(bad)
    return float(t[hits[0]]) if hits.size else float("nan")


def value_at(t, values, when, step):
    """The recorded value at time `when`: the row at round(when/step), or the last row for
    `when` at the end of the run (its last row is t = stop - step); NaN if the run never got there."""
    k = int(round(when / step))
    if k >= len(t):
        k = len(t) - 1 if len(t) and when <= t[-1] + step * 1.5 else -1
    return float(values[k]) if k >= 0 else float("nan")


def flight_metrics(signals, step, true_alpha_pitch, true_alpha_roll, estimating, stopped_at=None):
    """The sweep's metrics of one flight. `signals`: arrays by name (time, x, y, z, x_ref, y_ref,
    z_ref, theta, phi, alpha_hat_pitch, alpha_hat_roll, saturated), one entry per communication
    step; `estimating`: the estimators run (adaptive mode), else the estimate errors are NaN;
    `stopped_at`: the time of a step the master refused (a divergence too)."""
    t = signals["time"]
    nan = float("nan")
    out = {"xy_rms": nan, "z_rms": nan, "max_tilt": nan, "sat_fraction": nan}
    for when in ESTIMATE_TIMES:
        out[f"est_err_pitch_{when:g}"] = nan
        out[f"est_err_roll_{when:g}"] = nan
    out["divergence_time"] = nan if stopped_at is None else float(stopped_at)
    if len(t) == 0:
        return out
    ex, ey, ez = signals["x"] - signals["x_ref"], signals["y"] - signals["y_ref"], signals["z"] - signals["z_ref"]
    tilts = tilt(signals["theta"], signals["phi"])
    with np.errstate(over="ignore", invalid="ignore"):
        out["xy_rms"] = xy_rms(t, ex, ey) if t[-1] >= SETTLE else nan
        out["z_rms"] = z_rms(t, ez) if t[-1] >= SETTLE else nan
    out["max_tilt"] = float(np.max(tilts))
    out["sat_fraction"] = float(np.mean(signals["saturated"]))
    if estimating:
        for when in ESTIMATE_TIMES:
            out[f"est_err_pitch_{when:g}"] = abs(value_at(t, signals["alpha_hat_pitch"], when, step) - true_alpha_pitch)
            out[f"est_err_roll_{when:g}"] = abs(value_at(t, signals["alpha_hat_roll"], when, step) - true_alpha_roll)
    seen = divergence_time(t, ex, ey, ez, tilts, [signals[k] for k in ("x", "y", "z", "theta", "phi")])
    if not np.isnan(seen) and not seen >= out["divergence_time"]:
        out["divergence_time"] = seen
    return out


def summary(result, true_jx, true_jy, settle=SETTLE, adaptive=True):
    """Dict of RMS errors (after `settle` s), final estimates and timing. A fixed-mode run does
    not estimate: its estimates are None, not the estimator's untouched initial value."""
    t = result.column("time")
    keep = settled(t, settle)
    ex = result.column("x") - result.column("x_ref_active")
    ey = result.column("y") - result.column("y_ref_active")
    ez = result.column("z") - result.column("z_ref_active")
    duration = result.case["stop_time"]
    return {
        "xy_rms": xy_rms(t, ex, ey, settle),
        "z_rms": z_rms(t, ez, settle),
        "z_max_error": float(np.max(np.abs(ez[keep]))),
        "alpha_hat_pitch": float(result.column("alpha_hat_pitch")[-1]) if adaptive else None,
        "alpha_hat_roll": float(result.column("alpha_hat_roll")[-1]) if adaptive else None,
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
