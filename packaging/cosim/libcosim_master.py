"""Runs the SSP as it is under libcosim (PyPI libcosimpy), recording the same columns as the fmpy
master. libcosim's fixed-step algorithm is Jacobi-type: all FMUs step in parallel and outputs are
transferred after the step, so the plant sees the controller's output one communication step
later than in the Gauss-Seidel masters; compare it with `fmpy_master.run(..., algorithm="jacobi")`."""

import os
import tempfile
import time

import numpy as np

from . import UserError, archive, overrides, ssp
from .fmpy_master import Result, column_names


def run(ssp_path, step=None, stop_time=None):
    """`step` in seconds (None: the SSP's own FixedStepAlgorithm annotation); `stop_time` in
    seconds (None: the SSP's DefaultExperiment). Records every Real output of every component,
    in the SSD's component order, named as the fmpy master names them."""
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level

    log_output_level(CosimLogLevel.WARNING)  # libcosim's trace output would drown the summary

    if not os.path.isfile(ssp_path):
        raise UserError(f"system description not found: {ssp_path}")
    if step is not None and not step > 0:
        raise UserError(f"communication step must be positive, got {step}")
    system = ssp.describe(ssp_path)
    stop_time = system.stop_time if stop_time is None else stop_time
    if stop_time is None:
        raise UserError(f"{ssp_path}: the SSD gives no stop time; pass one")
    h = step if step is not None else system.step_size
    if h is None:
        raise UserError(f"{ssp_path} declares no FixedStepAlgorithm step; pass step=")
    # libcosim loads FMI 1.0 and 2.0 FMUs only: an FMI 3.0 component is named here, before
    # libcosim fails to build the execution without saying why.
    with ssp.load(ssp_path) as loaded:
        for name, path in loaded.fmu_paths.items():
            version = archive.model_description(path, f"{ssp_path}: {name}").fmiVersion
            if not version.startswith(("1.", "2.")):
                raise UserError(f"{ssp_path}: component '{name}' is an FMI {version} FMU, which libcosim does not "
                                "load (fly the system with `--master fmpy`, or with `cosim-native --ssp`)")
    # The bindings as the other masters read them: libcosim would take what they refuse.
    for name, comp in system.components.items():
        for pname, (kind, text) in comp.parameters.items():
            if kind in ("Real", "Integer", "Boolean"):
                overrides.value(kind, text, f"{name}.{pname}")
    # libcosim unpacks the archive it is given by itself: it gets a copy rebuilt from checked
    # entries, and its own temporary files go under the same directory, removed at the end.
    with tempfile.TemporaryDirectory(prefix="libcosim-") as work:
        clean = ssp.sanitised_copy(ssp_path, work)
        saved = os.environ.get("TMPDIR")
        os.environ["TMPDIR"] = work
        try:
            return _run(clean, ssp_path, system, step, stop_time, h)
        finally:
            if saved is None:
                del os.environ["TMPDIR"]
            else:
                os.environ["TMPDIR"] = saved


def _run(clean, ssp_path, system, step, stop_time, h):
    from libcosimpy.CosimEnums import CosimVariableType
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimObserver import CosimObserver

    try:
        if step is None:
            execution = CosimExecution.from_ssp_file(ssp_path=clean)
        else:
            execution = CosimExecution.from_ssp_file(ssp_path=clean, step_size=int(round(step * 1e9)))
    except AssertionError as e:
        raise UserError(f"libcosim could not load {ssp_path}: {e}")
    slaves = {s.name.decode(): s.index for s in execution.slave_infos()}
    variables = {
        name: {v.name.decode(): v for v in execution.slave_variables(index)} for name, index in slaves.items()
    }
    n_steps = int(round(stop_time / h))
    observer = CosimObserver.create_time_series(buffer_size=n_steps + 2)
    execution.add_observer(observer)
    recorded = []
    for comp in system.components:
        for name, v in variables[comp].items():
            # causality 2 = output, type 0 = real in libcosim's C API enums
            if v.causality == 2 and v.type == 0:
                observer.start_time_series(slaves[comp], v.reference, CosimVariableType.REAL)
                recorded.append((comp, name, v.reference))
    started = time.perf_counter()
    if not execution.step(n_steps):
        raise UserError("libcosim failed while stepping (see its log)")
    wall = time.perf_counter() - started
    # The observer keeps the outputs after each step j = 1..n, at t_j = j*h: rows t_1 .. t_n.
    data = None
    for i, (comp, name, ref) in enumerate(recorded, start=1):
        times, steps, values = observer.time_series_real_samples(slaves[comp], ref, from_step=1, sample_count=n_steps)
        if data is None:
            data = np.empty((len(values), 1 + len(recorded)))
            data[:, 0] = np.asarray(times) * 1e-9
        data[:, i] = values
    by_component = [(c, [n for comp, n, _ in recorded if comp == c]) for c in system.components]
    columns = column_names(by_component)
    case = {"step": h, "stop_time": stop_time, "overrides": {}, "algorithm": "libcosim (jacobi)"}
    return Result(columns, data, wall, None, case)

