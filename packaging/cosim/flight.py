"""One flight of a sweep, as a worker runs it: the SSP (and the native master) arrive as bytes,
are cached on the worker by content hash, and the flight's metrics come back as one row. Nothing
here assumes a shared filesystem, and nothing raises: a run that fails is a row with its error."""

import atexit
import os
import socket
import stat
import subprocess
import tempfile
import time

import numpy as np

from . import UserError, metrics
from .sweep_spec import SEED_PARAMETERS, sha256

# What the metrics read (see metrics.flight_metrics), by master column name.
SIGNALS = {
    "x": "x", "y": "y", "z": "z", "x_ref": "x_ref_active", "y_ref": "y_ref_active", "z_ref": "z_ref_active",
    "theta": "theta", "phi": "phi", "alpha_hat_pitch": "alpha_hat_pitch", "alpha_hat_roll": "alpha_hat_roll",
}


def cache_dir():
    """This user's sweep cache: <temp dir>/cosim-sweep-cache-<uid>, a directory of mode 0700.
    A link there, or a directory of another user, is refused: nothing in it could be trusted."""
    root = os.path.join(tempfile.gettempdir(), f"cosim-sweep-cache-{os.getuid()}")
    try:
        os.mkdir(root, 0o700)
    except FileExistsError:
        pass
    st = os.lstat(root)
    if not stat.S_ISDIR(st.st_mode) or st.st_uid != os.getuid():
        raise UserError(f"sweep cache {root} is a link or not this user's directory: refusing to use it")
    if stat.S_IMODE(st.st_mode) != 0o700:
        os.chmod(root, 0o700)
    return root


def _holds(path, digest):
    """Whether `path` is a regular file of this user whose content has the sha256 `digest`."""
    try:
        st = os.lstat(path)
        if not stat.S_ISREG(st.st_mode) or st.st_uid != os.getuid():
            return False
        with open(path, "rb") as f:
            return sha256(f.read()) == digest
    except OSError:
        return False


def _write(root, data, prefix, suffix, mode):
    fd, tmp = tempfile.mkstemp(dir=root, prefix=prefix, suffix=suffix)
    try:
        with os.fdopen(fd, "wb") as f:
            f.write(data)
        os.chmod(tmp, mode)
    except BaseException:
        os.remove(tmp)
        raise
    return tmp


def _verified(data, digest, what):
    if sha256(data) != digest:
        raise UserError(f"the {what} shipped to the worker does not have the sha256 {digest} its run names")


def cached(data, digest, suffix):
    """Path of `data` in this user's cache, under its content hash: a file found there is
    re-hashed before each use and rewritten (atomically) when it does not match."""
    _verified(data, digest, "SSP")
    root = cache_dir()
    path = os.path.join(root, digest + suffix)
    if not _holds(path, digest):
        os.replace(_write(root, data, ".", suffix, 0o600), path)
    return path


_OWN_PROGRAMS = {}  # digest -> the copy of the program this process wrote


def own_program(data, digest):
    """A copy of the program `data` that this process wrote itself (a new, randomly named file in
    this user's cache, removed at exit), re-hashed before each use: a file someone else left in
    the cache, even under the right name, is never run."""
    _verified(data, digest, "native master")
    path = _OWN_PROGRAMS.get(digest)
    if path is None or not _holds(path, digest):
        path = _write(cache_dir(), data, digest[:16] + "-", "-cosim-native", 0o700)
        _OWN_PROGRAMS[digest] = path
        atexit.register(_remove, path)
    return path


def _remove(path):
    try:
        os.remove(path)
    except OSError:
        pass


class Roles:
    """Which component is the controller, which the plant, and the seed parameters, read from
    the system's model descriptions by their variables (any SSP with these FMUs)."""

    def __init__(self, ssp_path):
        from . import ssp
        from .archive import model_description

        system = ssp.load(ssp_path)
        models = {n: model_description(p) for n, p in system.fmu_paths.items()}
        self.system = system

        def with_var(name, causality):
            found = [n for n, md in models.items() if any(v.name == name and v.causality == causality for v in md.modelVariables)]
            if len(found) != 1:
                raise UserError(f"a sweep needs exactly one component with {causality} '{name}', found {found or 'none'}")
            return found[0]

        self.plant = with_var("theta", "output")
        self.controller = with_var("saturated", "output")
        self.seeds = [f"{n}.{v.name}" for n, md in models.items() for v in md.modelVariables
                      if v.causality == "parameter" and v.type == "Integer" and v.name in SEED_PARAMETERS]
        self.start = {f"{n}.{v.name}": v.start for n, md in models.items() for v in md.modelVariables if v.causality == "parameter"}
        self.types = {f"{n}.{v.name}": v.type for n, md in models.items() for v in md.modelVariables
                      if v.causality in ("parameter", "input")}
        # The SSP's own bindings override the FMUs' start values.
        for n, comp in system.components.items():
            for pname, (_, value) in comp.parameters.items():
                self.start[f"{n}.{pname}"] = value


def effective(roles, overrides):
    """The value of every parameter as the run sets it: start, SSP binding, then the overrides."""
    values = dict(roles.start)
    for item in overrides:
        key, _, value = item.partition("=")
        values[key] = value
    return values


def all_overrides(roles, desc):
    """The seed's settings, then the description's overrides. Nothing is set twice: a value
    that another would replace is refused, so the description says what flies."""
    seeded = [] if desc.seed is None else [f"{p}={desc.seed}" for p in roles.seeds]
    seen = {}
    for item in desc.overrides:
        key = item.partition("=")[0]
        if desc.seed is not None and key in roles.seeds:
            raise UserError(f"override '{item}' sets {key}, which the run's seed ({desc.seed}, --seeds) sets too: "
                            "give the seed one way")
        if key in seen:
            raise UserError(f"{key} is set twice ('{seen[key]}' and '{item}'): one would silently replace the other")
        seen[key] = item
    return seeded + list(desc.overrides)


def _flag(text):
    return str(text).lower() in ("true", "1")


def run_flight(desc, ssp_bytes, native_bytes=None, native_digest=None):
    """Runs one description and returns its row (description, metrics, status)."""
    started = time.perf_counter()
    row = {"run_id": desc.run_id, "ssp": desc.ssp_name, "ssp_sha256": desc.ssp_sha256,
           "overrides": "\n".join(desc.overrides), "seed": desc.seed, "master": desc.master,
           "master_version": None, "step": desc.step, "stop_time": desc.stop_time,
           "status": "failed", "error": None, "worker": f"{socket.gethostname()}:{os.getpid()}"}
    row.update(metrics.flight_metrics({"time": np.empty(0)}, desc.step, 0.0, 0.0, False))
    try:
        ssp_path = cached(ssp_bytes, desc.ssp_sha256, ".ssp")
        roles = _roles(ssp_path, desc.ssp_sha256)
        overrides = all_overrides(roles, desc)
        values = effective(roles, overrides)
        alpha_pitch = 1.0 / float(values[f"{roles.plant}.Jx"])
        alpha_roll = 1.0 / float(values[f"{roles.plant}.Jy"])
        estimating = _flag(values[f"{roles.controller}.adaptive"])
        if desc.master == "native":
            if native_bytes is None:
                raise UserError("the native master was not shipped to the worker")
            binary = own_program(native_bytes, native_digest)
            row["master_version"] = f"cosim-native sha256:{native_digest[:16]}"
            signals, stopped, error = _native(binary, ssp_path, desc, overrides, roles)
        elif desc.master == "fmpy":
            import fmpy

            row["master_version"] = f"fmpy {fmpy.__version__}"
            signals, stopped, error = _fmpy(ssp_path, desc, overrides, roles)
        else:
            raise UserError(f"unknown master '{desc.master}' (native or fmpy)")
        if signals is None:
            row["error"] = error
        else:
            row.update(metrics.flight_metrics(signals, desc.step, alpha_pitch, alpha_roll, estimating, stopped))
            row["error"] = error
            row["status"] = "ok" if np.isnan(row["divergence_time"]) else "diverged"
    except Exception as e:  # a failed run is a row, never a crashed sweep
        row["error"] = f"{type(e).__name__}: {e}" if not isinstance(e, UserError) else str(e)
    row["wall_time"] = time.perf_counter() - started
    return row


_ROLES = {}


def _base_row(desc):
    row = {"run_id": desc.run_id, "ssp": desc.ssp_name, "ssp_sha256": desc.ssp_sha256,
           "overrides": "\n".join(desc.overrides), "seed": desc.seed, "master": desc.master,
           "master_version": None, "step": desc.step, "stop_time": desc.stop_time,
           "status": "failed", "error": None, "worker": f"{socket.gethostname()}:{os.getpid()}"}
    row.update(metrics.flight_metrics({"time": np.empty(0)}, desc.step, 0.0, 0.0, False))
    row["wall_time"] = 0.0
    return row


def _batch_line(roles, desc):
    """The batch mode's description of one run (see `cosim-native --help`); numbers as text,
    which the master parses exactly."""
    overrides = all_overrides(roles, desc)
    values = effective(roles, overrides)
    return {"id": desc.run_id, "set": overrides, "step": repr(desc.step),
            "stop_time": None if desc.stop_time is None else repr(desc.stop_time),
            "true_alpha_pitch": repr(1.0 / float(values[f"{roles.plant}.Jx"])),
            "true_alpha_roll": repr(1.0 / float(values[f"{roles.plant}.Jy"])),
            "estimating": _flag(values[f"{roles.controller}.adaptive"])}


def _batch_process(binary, ssp_path, roles, lines):
    """Flies `lines` in one `cosim-native --batch` process: (answers by id, the process's error
    or None). The answers are flushed line by line, so those of the runs flown before a crash
    are there."""
    import json

    args = [binary, "--batch", "--ssp", ssp_path, "--record", ",".join(_record_names(roles))]
    text = "".join(json.dumps(line) + "\n" for line in lines).encode()
    p = subprocess.run(args, input=text, capture_output=True)
    answers = {}
    for raw in p.stdout.split(b"\n"):
        try:
            answer = json.loads(raw)
        except ValueError:  # the last line of a process that died while writing it
            continue
        answers[answer["id"]] = answer
    error = None
    if p.returncode:
        why = p.stderr.decode("utf-8", "replace").strip().removeprefix("cosim-native: error: ")
        signal = f"killed by signal {-p.returncode}" if p.returncode < 0 else f"exit status {p.returncode}"
        error = f"cosim-native --batch ended ({signal}){': ' + why if why else ''}"
    return answers, error


def run_batch(descs, ssp_bytes, native_bytes, native_digest):
    """Flies a batch of native-master runs in one `cosim-native --batch` process and returns
    their rows, in order. A run that fails or diverges is a row; a process that dies (an FMU
    that crashes it) loses only the runs it had not answered yet, which are flown again, each
    in a process of its own, and are failed rows only if that one dies too. Also returns the
    batch's time and resources: {"seconds": the batch's time here, "rss_mb": the peak resident
    MB of this worker process, "child_rss_mb": of the master process, as it reports it, or None}."""
    import resource

    started = time.perf_counter()
    rows = {d.run_id: _base_row(d) for d in descs}
    lines = {}
    try:
        if native_bytes is None:
            raise UserError("the native master was not shipped to the worker")
        ssp_path = cached(ssp_bytes, descs[0].ssp_sha256, ".ssp")
        roles = _roles(ssp_path, descs[0].ssp_sha256)
        binary = own_program(native_bytes, native_digest)
    except Exception as e:
        for row in rows.values():
            row["error"] = f"{type(e).__name__}: {e}" if not isinstance(e, UserError) else str(e)
        return [rows[d.run_id] for d in descs], _resources(resource, started)
    for d in descs:
        rows[d.run_id]["master_version"] = f"cosim-native sha256:{native_digest[:16]}"
        try:
            lines[d.run_id] = _batch_line(roles, d)
        except Exception as e:
            rows[d.run_id]["error"] = f"{type(e).__name__}: {e}" if not isinstance(e, UserError) else str(e)
    todo = [lines[d.run_id] for d in descs if d.run_id in lines]
    answers, error = _batch_process(binary, ssp_path, roles, todo) if todo else ({}, None)
    for line in todo:
        if line["id"] not in answers:  # the process died before this run's answer
            again, again_error = _batch_process(binary, ssp_path, roles, [line])
            if line["id"] in again:
                answers[line["id"]] = again[line["id"]]
            else:
                rows[line["id"]]["error"] = again_error or error or "cosim-native --batch gave no answer"
    reported = [a["peak_rss_kb"] for a in answers.values() if a.get("peak_rss_kb")]  # null where unknown
    for run_id, answer in answers.items():
        row = rows[run_id]
        row.update({k: float(v) for k, v in answer["metrics"].items()})
        row["error"] = answer["error"]
        row["wall_time"] = answer["wall_time"]
        if answer["flown"]:
            row["status"] = "ok" if np.isnan(row["divergence_time"]) else "diverged"
    return [rows[d.run_id] for d in descs], _resources(resource, started, max(reported) / 1024 if reported else None)


def _resources(resource, started, master_mb=None):
    return {"seconds": time.perf_counter() - started,
            "rss_mb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024, "child_rss_mb": master_mb}


def _roles(ssp_path, digest):
    if digest not in _ROLES:
        _ROLES[digest] = Roles(ssp_path)
    return _ROLES[digest]


def _record_names(roles):
    return [SIGNALS[k] for k in SIGNALS] + [f"{roles.controller}.saturated"]


def _signals(columns, data, roles):
    col = {c: i for i, c in enumerate(columns)}
    signals = {"time": data[:, col["time"]]}
    for key, name in SIGNALS.items():
        signals[key] = data[:, col[name]]
    signals["saturated"] = data[:, col[f"{roles.controller}.saturated"]]
    return signals


def _native(binary, ssp_path, desc, overrides, roles):
    """(signals, time of a refused step or None, error or None); signals None: no flight."""
    args = [binary, "--ssp", ssp_path, "--step", repr(desc.step), "--record", ",".join(_record_names(roles)),
            "--format", "binary", "--out", "-"]
    if desc.stop_time is not None:
        args += ["--stop-time", repr(desc.stop_time)]
    for item in overrides:
        args += ["--set", item]
    p = subprocess.run(args, capture_output=True)
    error = p.stderr.decode("utf-8", "replace").strip().removeprefix("cosim-native: error: ") if p.returncode else None
    header, newline, body = p.stdout.partition(b"\n")
    if not newline:  # refused before the first step
        return None, None, error or "cosim-native wrote no output"
    columns = header.decode().split(",")
    data = np.frombuffer(body, dtype="<f8").reshape(-1, len(columns))
    stopped = len(data) * desc.step if p.returncode else None
    return _signals(columns, data, roles), stopped, error


def _fmpy(ssp_path, desc, overrides, roles):
    from . import fmpy_master

    system = roles.system  # its FMUs were extracted once per worker
    booleans = [f"{roles.controller}.saturated"]
    try:
        r = fmpy_master.run(system, desc.step, desc.stop_time, overrides, booleans=booleans)
    except fmpy_master.StepRefused as e:
        return _signals(e.result.columns, e.result.data, roles), e.time, str(e)
    except UserError as e:
        return None, None, str(e)
    return _signals(r.columns, r.data, roles), None, None
