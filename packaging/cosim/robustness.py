"""The robustness map: the paper's square flown over the whole range of 1/J, adaptive against
each fixed candidate, over several noise seeds; a figure and a wins/ties/losses table.
`python -m cosim robustness-map` (packaging/robustness_map.sh) runs it as one sweep."""

import numpy as np

from . import UserError, sweep_spec as sp

CONTROLLERS = ["adaptive"] + [f"fixed {k}" for k in range(1, 8)]
# Measurement noise of the map's flights (a motion-capture-like sensor): the seed then matters.
NOISE = {"noise_position_std": "0.001", "noise_velocity_std": "0.01", "noise_angle_std": "0.001",
         "noise_rate_std": "0.01"}
TIE = 0.05  # adaptive ties a fixed candidate when their mean x-y RMS differ by at most 5 %


def controller_overrides(name, controller="controller"):
    if name == "adaptive":
        return [f"{controller}.adaptive=true"]
    return [f"{controller}.adaptive=false", f"{controller}.fixed_candidate={name.split()[1]}"]


def swept_names(plant="plant", controller="controller"):
    """Every parameter the map sets itself (no other setting may name them)."""
    return ([f"{plant}.{k}" for k in NOISE] + [f"{plant}.Jx", f"{plant}.Jy", f"{controller}.adaptive",
                                                f"{controller}.fixed_candidate"])


def runs(base, inverse_inertias, seeds, plant="plant", controller="controller"):
    """Every (1/J, controller, seed) as a run description; Jx = Jy = 1/(1/J). Refused beyond
    a sweep's limit of runs, before the list is built."""
    count = len(inverse_inertias) * len(CONTROLLERS) * len(seeds)
    if count > sp.MAX_RUNS:
        raise UserError(f"the robustness map would list {count} runs ({len(inverse_inertias)} values of 1/J x "
                        f"{len(CONTROLLERS)} controllers x {len(seeds)} seeds), more than {sp.MAX_RUNS}: "
                        "fewer --points or --seeds")
    out = []
    noise = [f"{plant}.{k}={v}" for k, v in NOISE.items()]
    for a in inverse_inertias:
        j = repr(1.0 / float(a))
        for c in CONTROLLERS:
            for seed in seeds:
                overrides = tuple(list(base.overrides) + noise + [f"{plant}.Jx={j}", f"{plant}.Jy={j}"]
                                  + controller_overrides(c, controller))
                out.append(sp.RunDescription(base.ssp_name, base.ssp_sha256, overrides, seed, base.master, base.step,
                                             base.stop_time))
    return out


def label(row, plant="plant", controller="controller"):
    """(1/J, controller name) of a result row, from its overrides."""
    values = dict(item.split("=", 1) for item in row["overrides"].split("\n"))
    a = 1.0 / float(values[f"{plant}.Jx"])
    if values.get(f"{controller}.adaptive", "true").lower() in ("true", "1"):
        return a, "adaptive"
    return a, f"fixed {values[f'{controller}.fixed_candidate']}"


def table(rows, plant="plant", controller="controller"):
    """Per (1/J, controller): mean x-y RMS (inf if any seed diverged or failed), mean estimate
    errors, how many seeds diverged."""
    groups = {}
    for r in rows:
        groups.setdefault(label(r, plant, controller), []).append(r)
    out = {}
    for key, rs in groups.items():
        bad = sum(r["status"] != "ok" for r in rs)
        out[key] = {"xy_rms": float("inf") if bad else float(np.mean([r["xy_rms"] for r in rs])), "diverged": bad,
                    "seeds": len(rs)}
        for when in ("20", "60", "93"):
            errs = [(r[f"est_err_pitch_{when}"] + r[f"est_err_roll_{when}"]) / 2 for r in rs if r["status"] == "ok"]
            out[key][f"est_err_{when}"] = float(np.mean(errs)) if errs else float("nan")
    return out


def verdict(adaptive, fixed):
    """'win', 'tie' or 'loss' of adaptive against one fixed candidate at one 1/J (mean x-y RMS;
    a diverged flight is infinitely bad, so two diverged ones tie)."""
    if np.isinf(adaptive) and np.isinf(fixed):
        return "tie"
    if abs(adaptive - fixed) <= TIE * min(adaptive, fixed):
        return "tie"
    return "win" if adaptive < fixed else "loss"


def _ranges(values):
    """[1, 2, 3, 7, 8] on the grid -> "1–3, 7–8" (runs of consecutive grid points)."""
    if not values:
        return "—"
    return ", ".join(f"{lo:g}" if lo == hi else f"{lo:g}–{hi:g}" for lo, hi in values)


def wins_ties_losses(summary):
    """Rows (opponent, wins, ties, losses, where it wins, where it loses); the 1/J ranges are
    runs of consecutive grid values."""
    grid = sorted({a for a, _ in summary})
    opponents = [c for c in CONTROLLERS[1:] if any((a, c) in summary for a in grid)]
    lines = []
    for opp in opponents + ["best fixed"]:
        marks = []
        for a in grid:
            if (a, "adaptive") not in summary:
                continue
            ad = summary[(a, "adaptive")]["xy_rms"]
            if opp == "best fixed":
                fx = min(summary[(a, c)]["xy_rms"] for c in opponents if (a, c) in summary)
            elif (a, opp) in summary:
                fx = summary[(a, opp)]["xy_rms"]
            else:
                continue
            marks.append((a, verdict(ad, fx)))
        lines.append((opp, *[sum(m == v for _, m in marks) for v in ("win", "tie", "loss")],
                      _ranges(_runs(marks, "win")), _ranges(_runs(marks, "loss"))))
    return lines


def _runs(marks, which):
    out = []
    for i, (a, m) in enumerate(marks):
        if m != which:
            continue
        if out and i > 0 and marks[i - 1][1] == which:
            out[-1] = (out[-1][0], a)
        else:
            out.append((a, a))
    return out


def format_table(lines):
    head = "| adaptive against | wins | ties | losses | 1/J where adaptive wins | 1/J where it loses |\n|---|---|---|---|---|---|"
    body = "\n".join(f"| {o} | {w} | {t} | {l} | {rw} | {rl} |" for o, w, t, l, rw, rl in lines)
    return head + "\n" + body


def figure(summary, path, title):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    grid = sorted({a for a, _ in summary})
    fig, (ax1, ax2) = plt.subplots(2, 1, figsize=(9, 8), sharex=True)
    colours = plt.cm.viridis(np.linspace(0, 0.9, 7))
    finite = [v["xy_rms"] for v in summary.values() if np.isfinite(v["xy_rms"])]
    top = max(finite) * 2 if finite else 1.0
    for i, c in enumerate(CONTROLLERS):
        xs = [a for a in grid if (a, c) in summary]
        ys = np.array([summary[(a, c)]["xy_rms"] for a in xs]) * 100
        style = dict(color="crimson", lw=2.2, zorder=5) if c == "adaptive" else dict(color=colours[i - 1], lw=1.0)
        ax1.plot(xs, np.where(np.isfinite(ys), ys, np.nan), label=c, **style)
        div = [a for a in xs if summary[(a, c)]["diverged"]]
        if div:
            ax1.scatter(div, [top * 100] * len(div), marker="x", s=25, color=style["color"], zorder=6)
    ax1.set_yscale("log")
    ax1.set_ylabel("x-y tracking RMS (cm), mean over seeds")
    ax1.set_title(title + "\n(x at the top: a seed diverged there)")
    ax1.legend(ncol=4, fontsize=8)
    ax1.grid(True, which="both", alpha=0.3)
    for when, style in (("20", ":"), ("60", "--"), ("93", "-")):
        xs = [a for a in grid if (a, "adaptive") in summary]
        ys = [summary[(a, "adaptive")][f"est_err_{when}"] for a in xs]
        ax2.plot(xs, ys, style, color="crimson", label=f"adaptive, at {when} s")
    ax2.set_yscale("log")
    ax2.set_xlabel("true 1/J = 1/Jx = 1/Jy (1/(kg m²))")
    ax2.set_ylabel("|1/J estimate − 1/J|, mean of pitch, roll, seeds")
    ax2.legend(fontsize=8)
    ax2.grid(True, which="both", alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path
