"""What a sweep runs: the list of run descriptions. A run is fully described by (SSP, overrides,
seed): the SSP by name and content hash, the overrides as "component.name=value" texts, and the
seed, which sets every seed parameter of the system (the plant's `noise_seed`, the wind's
`seed`). The grids, random and quasi-random samples and seeds given here expand into that list."""

import hashlib
import itertools
import json
from dataclasses import asdict, dataclass

import numpy as np

from . import UserError

SEED_PARAMETERS = ("noise_seed", "seed")  # Integer parameters the run's seed sets
MAX_RUNS = 100_000  # runs in one sweep: the list is built in memory (about 0.5 KB a run)


@dataclass(frozen=True)
class RunDescription:
    ssp_name: str
    ssp_sha256: str
    overrides: tuple  # ("plant.Jx=0.05", ...), applied in order after the seed
    seed: int | None  # None: the SSP's own seeds
    master: str  # "native" or "fmpy"
    step: float
    stop_time: float | None  # None: the SSD's

    @property
    def run_id(self):
        """Content id of the description: resume skips the ids already in the results."""
        text = json.dumps(asdict(self), sort_keys=True)
        return hashlib.sha256(text.encode()).hexdigest()[:20]

    def proof(self, master_sha256):
        """SHA-256 of the full run description: this description and the hash of the master
        that flies it (the native binary's, or fmpy's version with this package's sources).
        Each result row stores it; `--resume` derives it again from the row and refuses a row
        where the two differ (an edited row, or one flown by another master)."""
        text = json.dumps({**asdict(self), "overrides": list(self.overrides), "master_sha256": master_sha256},
                          sort_keys=True)
        return hashlib.sha256(text.encode()).hexdigest()


@dataclass(frozen=True)
class Axis:
    """One swept dimension: the parameters it sets (all to the same value) and its values."""

    names: tuple
    values: tuple


def parse_range(text, what):
    """"a,b,c" -> the values; "lo:hi:n" -> n evenly spaced values; "lo:hi:n:log" -> geometric."""
    parts = text.split(":")
    try:
        if len(parts) == 1:
            return tuple(v.strip() for v in text.split(","))
        lo, hi, n = float(parts[0]), float(parts[1]), int(parts[2])
    except (ValueError, IndexError):
        raise UserError(f"{what} '{text}': give values a,b,c or lo:hi:n[:log]")
    if n < 1 or (len(parts) == 4 and parts[3] != "log") or len(parts) > 4:
        raise UserError(f"{what} '{text}': give values a,b,c or lo:hi:n[:log] with n >= 1")
    if len(parts) == 4 and not (lo * hi > 0):
        raise UserError(f"{what} '{text}': a :log range needs lo and hi of one sign, neither 0")
    if n > MAX_RUNS:
        raise UserError(f"{what} '{text}': {n} values, more than a sweep runs ({MAX_RUNS})")
    values = np.geomspace(lo, hi, n) if len(parts) == 4 else np.linspace(lo, hi, n)
    return tuple(repr(float(v)) for v in values)


def parse_axis(text, what="--grid"):
    """"plant.Jx,plant.Jy=0.02:0.05:4" -> Axis(("plant.Jx", "plant.Jy"), (4 values))."""
    if "=" not in text:
        raise UserError(f"{what} '{text}' is not NAME[,NAME...]=VALUES")
    names, values = text.split("=", 1)
    return Axis(tuple(n.strip() for n in names.split(",")), parse_range(values, what))


def parse_bounds(text, what):
    """"plant.Jx=0.02:0.05" -> (("plant.Jx",), 0.02, 0.05) for random and quasi-random samples."""
    if "=" not in text or text.count(":") != 1:
        raise UserError(f"{what} '{text}' is not NAME[,NAME...]=LO:HI")
    names, bounds = text.split("=", 1)
    try:
        lo, hi = (float(b) for b in bounds.split(":"))
    except ValueError:
        raise UserError(f"{what} '{text}': LO and HI must be numbers")
    return tuple(n.strip() for n in names.split(",")), lo, hi


def samples(method, bounds, n, sample_seed):
    """n joint points over the bounds: "random" (uniform), "sobol" or "lhs" (scipy.stats.qmc),
    seeded by sample_seed. Returns one tuple of value texts per point."""
    if not bounds:
        return [()]
    d = len(bounds)
    if method == "random":
        unit = np.random.default_rng(sample_seed).random((n, d))
    elif method in ("sobol", "lhs"):
        from scipy.stats import qmc

        engine = qmc.Sobol(d, scramble=True, seed=sample_seed) if method == "sobol" else qmc.LatinHypercube(d, seed=sample_seed)
        unit = engine.random(n)
    else:
        raise UserError(f"unknown sampling '{method}' (random, sobol or lhs)")
    lo = np.array([b[1] for b in bounds])
    hi = np.array([b[2] for b in bounds])
    points = lo + unit * (hi - lo)
    return [tuple(repr(float(v)) for v in row) for row in points]


def expand(base, axes=(), sampled=(), method="random", n_samples=0, sample_seed=0, seeds=(None,), fixed=()):
    """The run descriptions: every combination of the grid axes, times the n_samples joint
    samples of the `sampled` bounds, times the seeds. `base`: a RunDescription whose overrides
    come first (the fixed settings); `fixed`: more overrides applied to every run."""
    if sampled and n_samples < 1:
        raise UserError("random or quasi-random bounds need --samples N (N >= 1)")
    count = len(seeds) * (n_samples if sampled else 1)
    for a in axes:
        count *= len(a.values)
    if count > MAX_RUNS:
        raise UserError(f"the sweep would list {count} runs, more than {MAX_RUNS}: split it into several sweeps")
    points = samples(method, list(sampled), n_samples, sample_seed)
    runs = []
    for combo in itertools.product(*[a.values for a in axes]):
        for point in points:
            for seed in seeds:
                overrides = list(base.overrides) + list(fixed)
                for axis, value in zip(axes, combo):
                    overrides += [f"{n}={value}" for n in axis.names]
                for (names, _, _), value in zip(sampled, point):
                    overrides += [f"{n}={value}" for n in names]
                runs.append(RunDescription(base.ssp_name, base.ssp_sha256, tuple(overrides), seed, base.master, base.step,
                                           base.stop_time))
    return runs


def parse_seeds(text):
    """"1,2,3" or "1:10" (inclusive) -> the seeds."""
    try:
        if ":" in text:
            lo, hi = (int(x) for x in text.split(":"))
            if hi - lo >= MAX_RUNS:
                raise UserError(f"--seeds '{text}': more seeds than a sweep runs ({MAX_RUNS})")
            return tuple(range(lo, hi + 1))
        return tuple(int(x) for x in text.split(","))
    except ValueError:
        raise UserError(f"--seeds '{text}': give a,b,c or lo:hi")


def sha256(data):
    return hashlib.sha256(data).hexdigest()
