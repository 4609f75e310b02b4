"""Any SSP's closed loop driven by fmpy's low-level API: FMU2Slave for an FMI 2.0 FMU, FMU3Slave for
an FMI 3.0 one (each FMU's modelDescription.xml says which, by its fmiVersion; one system may mix
them).

Master algorithm (the same as the native Rust master's; for the paper's system it is the
in-process baseline's): the components step in the SSD's order. At each communication point
t_k = k*h each component in turn takes its inputs from the current outputs of their sources
(along the SSP connections) and steps [t_k, t_k+h). Row k records each component's outputs as the
round exchanged them: after its step when a component later in the order reads them, before it
otherwise (for the paper's system: the plant's state at t_k and the controller's command for
[t_k, t_k+h)). Jacobi: every component reads the outputs as they were at t_k, then all step.

FMI 3.0: co-simulation without event mode and without early return (what the FMUs of this
project declare). Variables are seen as FMI 2.0 scalars: Float64 as Real, Int32 as Integer,
Boolean as Boolean, and each element of an array `k[i]` (1-based, as the FMI 2.0 descriptions
name them), so a system's SSD, its recorded columns and `--set controller.k_v[3]=...` are the
same for both standards. An array element can be set (the whole array is written with the
other elements as last set) and is recorded, but it cannot be the end of a connection.
"""

import ctypes
import itertools
import os
import shutil
import time
from dataclasses import dataclass

import numpy as np
from fmpy import read_model_description
from fmpy.fmi2 import (
    FMU2Slave,
    fmi2CallbackFunctions,
    fmi2CallbackLoggerTYPE,
    fmi2CallbackAllocateMemoryTYPE,
    fmi2CallbackFreeMemoryTYPE,
)
from fmpy.fmi1 import FMICallException
from fmpy.fmi3 import FMU3Slave, fmi3Boolean, fmi3Float64
import fmpy

from . import UserError, archive, overrides as override_text, ssp


# FMI 2.0 messages: fmpy's logger proxy (fmpy.logging.addLoggerProxy, which formats the FMU's
# printf arguments) keeps one logger for the whole process, the last one given to it. So every
# instance gets the same one, _route, and its own componentEnvironment, by which _route files
# each message with the instance that logged it (a message lost to another instance would
# leave "no message logged" in an error).
_SINKS = {}  # componentEnvironment -> the message list of the instance it stands for
_ENVIRONMENTS = itertools.count(1)


def _route(env, instance, status, category, message):
    sink = _SINKS.get(env)
    if sink is not None:
        sink.append(message.decode("utf-8", "replace"))


_ROUTER = fmi2CallbackLoggerTYPE(_route)  # lives as long as the module: the proxy may call it any time


@dataclass
class Result:
    columns: list  # names, "time" first
    data: np.ndarray  # one row per communication point
    wall_time: float  # seconds for the stepping loop
    fmu_time: float | None  # seconds inside FMU calls (with profile=True)
    case: dict  # what was run: step, stop time, overrides

    def column(self, name):
        return self.data[:, self.columns.index(name)]


class _Fmu:
    """One FMU instance with its variables by name and a logger that keeps the messages."""

    def __init__(self, path, instance_name):
        self.path = path
        if not os.path.isfile(path):
            raise UserError(f"FMU not found: {path} (build it with packaging/build_fmus.sh)")
        self.unzipdir = archive.extract_fmu(path)
        try:
            self._open(instance_name)
        except BaseException:
            shutil.rmtree(self.unzipdir, ignore_errors=True)
            raise

    def _open(self, instance_name):
        try:
            self.md = read_model_description(self.unzipdir)
        except Exception as e:  # fmpy raises plain Exceptions for bad descriptions
            raise UserError(f"{self.path}: not a readable FMU ({e})")
        if self.md.coSimulation is None:
            raise UserError(f"{self.path}: the FMU has no co-simulation interface")
        self.messages = []
        self.fmi3 = self.md.fmiVersion.startswith("3.")
        if self.fmi3:
            self._open3(instance_name)
            return
        self.variables = self.md.modelVariables
        self.vars = {v.name: v for v in self.md.modelVariables}
        try:
            self.slave = FMU2Slave(
                guid=self.md.guid,
                unzipDirectory=self.unzipdir,
                modelIdentifier=self.md.coSimulation.modelIdentifier,
                instanceName=instance_name,
            )
        except Exception as e:  # fmpy raises plain Exceptions for a missing or unloadable binary
            raise UserError(f"{self.path}: cannot load the FMU's binary ({e})")
        # Keep references to the callbacks: ctypes must not free them while the FMU lives.
        self._environment = next(_ENVIRONMENTS)
        _SINKS[self._environment] = self.messages
        self.callbacks = fmi2CallbackFunctions()
        self.callbacks.logger = _ROUTER
        self.callbacks.componentEnvironment = self._environment
        self.callbacks.allocateMemory = fmi2CallbackAllocateMemoryTYPE(fmpy.calloc)
        self.callbacks.freeMemory = fmi2CallbackFreeMemoryTYPE(fmpy.free)
        try:
            from fmpy.logging import addLoggerProxy

            addLoggerProxy(ctypes.byref(self.callbacks))  # formats "%s", msg as printf would
        except Exception:
            pass
        try:
            self.slave.instantiate(callbacks=self.callbacks)
        except Exception as e:
            raise UserError(f"{self.path}: fmi2Instantiate failed ({e}; {self.last_error()})")

    def _open3(self, instance_name):
        """The FMI 3.0 FMU: its variables as FMI 2.0 scalars, the instance, and the raw calls in
        the FMI 2.0 master's signatures (see the module's docstring)."""
        self.variables = _scalars3(self.path, self.md)
        self.vars = {v.name: v for v in self.variables}
        self._arrays = {}  # array VR -> its values as last set
        try:
            self.slave = FMU3Slave(
                guid=self.md.guid,
                unzipDirectory=self.unzipdir,
                modelIdentifier=self.md.coSimulation.modelIdentifier,
                instanceName=instance_name,
            )
        except Exception as e:  # fmpy raises plain Exceptions for a missing or unloadable binary
            raise UserError(f"{self.path}: cannot load the FMU's binary ({e})")
        try:
            self.slave.instantiate(eventModeUsed=False, earlyReturnAllowed=False, logMessage=self._log3)
        except Exception as e:
            raise UserError(f"{self.path}: fmi3InstantiateCoSimulation failed ({e}; {self.last_error()})")

    def _log3(self, env, status, category, message):
        self.messages.append(message.decode("utf-8", "replace"))

    def setup(self, start_time):
        """Before the parameters: FMI 2.0's fmi2SetupExperiment (FMI 3.0 takes the start time on
        entering initialisation)."""
        if not self.fmi3:
            self.slave.setupExperiment(startTime=start_time)
        self._start_time = start_time

    def initialise(self):
        if self.fmi3:
            # No stop time, as fmi2SetupExperiment above gives none.
            self.slave.enterInitializationMode(startTime=self._start_time)
        else:
            self.slave.enterInitializationMode()
        self.slave.exitInitializationMode()

    def real_calls(self):
        """(get, set, doStep) with the FMI 2.0 signatures: get(c, vrs, n, buffer),
        set(c, vrs, n, buffer), doStep(c, t, h, noSetFMUStatePriorToCurrentPoint)."""
        s = self.slave
        if not self.fmi3:
            return s.fmi2GetReal, s.fmi2SetReal, s.fmi2DoStep
        get64, set64, step3 = s.fmi3GetFloat64, s.fmi3SetFloat64, s.fmi3DoStep
        flags = [fmi3Boolean() for _ in range(3)]
        last = fmi3Float64()
        refs = [ctypes.byref(f) for f in flags] + [ctypes.byref(last)]

        def get(c, vrs, n, buf):
            return get64(c, vrs, n, buf, n)

        def put(c, vrs, n, buf):
            return set64(c, vrs, n, buf, n)

        def step(c, t, h, no_set):
            status = step3(c, t, h, bool(no_set), *refs)
            if flags[1].value:  # terminateSimulation
                raise UserError(f"{self.md.modelName} asked to terminate the simulation at t = {last.value}")
            return status

        return get, put, step

    def record_call(self, names):
        """(get, VRs, count) that read the Real variables `names` into a buffer of `count` doubles
        with get(c, VRs, count, buffer). FMI 3.0: an array is read by its own VR, so its elements
        must be listed together and in order (all outputs are)."""
        if not self.fmi3:
            return self.slave.fmi2GetReal, self.vrs(names), len(names)
        vrs = _array_vrs(self, names)
        get64 = self.slave.fmi3GetFloat64
        nvr = len(vrs)

        def get(c, v, n, buf):
            return get64(c, v, nvr, buf, n)

        return get, vrs, len(names)

    def boolean_call(self, names):
        """(get, VRs, count, buffer) reading the Boolean variables `names` with
        get(c, VRs, count, buffer)."""
        n = len(names)
        if not self.fmi3:
            return self.slave.fmi2GetBoolean, self.vrs(names), n, (ctypes.c_int * n)()
        vrs = _array_vrs(self, names)
        get_b = self.slave.fmi3GetBoolean
        nvr = len(vrs)

        def get(c, v, count, buf):
            return get_b(c, v, nvr, buf, count)

        return get, vrs, n, (fmi3Boolean * n)()

    def connector_vrs(self, names):
        """The VRs of connection ends: scalars only in FMI 3.0."""
        for n in names:
            v = self.vars.get(n)
            if self.fmi3 and v is not None and v.array is not None:
                raise UserError(f"{self.path}: '{n}' is an element of an FMI 3.0 array, which a connection "
                                "cannot end at or start from (the master connects scalars)")
        return self.vrs(names)

    def last_error(self):
        return self.messages[-1] if self.messages else "no message logged"

    def vrs(self, names):
        return (ctypes.c_uint32 * len(names))(*[self.vars[n].valueReference for n in names])

    def set_by_name(self, name, text, what):
        v = self.vars.get(name)
        if v is None:
            raise UserError(f"{what.partition('.')[0]} has no variable '{name}'")
        if v.causality not in ("parameter", "input"):
            raise UserError(f"'{what}' is not a parameter or input")
        if v.type not in ("Real", "Integer", "Boolean"):
            raise UserError(f"'{what}' is of type {v.type}, which the tools do not set")
        x = override_text.value(v.type, text, what)
        if self.fmi3:
            self._set3(v, x, text, what)
            return
        try:
            if v.type == "Real":
                self.slave.setReal([v.valueReference], [x])
            elif v.type == "Integer":
                self.slave.setInteger([v.valueReference], [x])
            else:
                self.slave.setBoolean([v.valueReference], [x])
        except FMICallException:
            raise UserError(f"'{what}' = {text} refused by {self.md.modelName}: {self.last_error()}")

    def _set3(self, v, x, text, what):
        s = self.slave
        vr, values = v.valueReference, [x]
        if v.array is not None:
            vr, index, _ = v.array
            values = self._arrays.setdefault(vr, list(v.array_start))
            values[index] = x
        try:
            if v.type == "Real":
                s.setFloat64([vr], values)
            elif v.type == "Integer":
                s.setInt32([vr], values)
            else:
                s.setBoolean([vr], values)
        except FMICallException:
            raise UserError(f"'{what}' = {text} refused by {self.md.modelName}: {self.last_error()}")

    def free(self):
        try:
            self.slave.terminate()
        except FMICallException:
            pass
        self.slave.freeInstance()
        _SINKS.pop(getattr(self, "_environment", None), None)
        shutil.rmtree(self.unzipdir, ignore_errors=True)  # a sweep runs many flights per process


class StepRefused(UserError):
    """A component refused a step (or an exchange around it): the message names it and the time;
    `result` holds the rows before that step (a sweep records when the flight diverged)."""

    def __init__(self, message, time, result):
        super().__init__(message)
        self.time = time
        self.result = result


ALGORITHMS = ("gauss-seidel", "jacobi")


def run(system, step=0.001, stop_time=None, overrides=None, fmu_paths=None, profile=False, algorithm="gauss-seidel",
        booleans=()):
    """Runs the closed loop of `system` (an ssp.System). `overrides`: ["plant.Jx=0.05", ...];
    `fmu_paths`: {"controller": path, ...} to use other FMU files for some components.
    `algorithm`: "gauss-seidel" (in the SSD's component order) or "jacobi" (all step on the
    outputs of t_k, as libcosim does). `booleans`: Boolean outputs to record too, as
    "component.name" columns of 0.0/1.0 after the Real ones. A refused step raises StepRefused."""
    if algorithm not in ALGORITHMS:
        raise UserError(f"unknown algorithm '{algorithm}' (choose {' or '.join(ALGORITHMS)})")
    if not (isinstance(step, (int, float)) and step > 0 and np.isfinite(step)):
        raise UserError(f"communication step must be a positive number of seconds, got {step}")
    stop_time = system.stop_time if stop_time is None else stop_time
    if stop_time is None:
        raise UserError(f"{system.name}: the SSD gives no stop time; pass one")
    if not (stop_time > 0):
        raise UserError(f"stop time must be positive, got {stop_time}")
    paths = dict(system.fmu_paths)
    for name, path in (fmu_paths or {}).items():
        if name not in paths:
            raise UserError(f"no component '{name}' in {system.name} to take the FMU {path}")
        paths[name] = path
    sets = override_text.group(overrides, list(system.components))
    for text in overrides or []:
        override_text.connected(text, system)
    fmus = {}
    try:
        for name in system.components:
            fmus[name] = _Fmu(paths[name], name)
        ssp.check_connections(system, {name: _Variables(f.variables) for name, f in fmus.items()})
        for name, fmu in fmus.items():
            fmu.setup(0.0)
            # The SSP's parameter bindings first, then the user's overrides.
            for pname, (_, value) in system.components[name].parameters.items():
                fmu.set_by_name(pname, value, f"{name}.{pname}")
            for pname, value in sets[name].items():
                fmu.set_by_name(pname, value, f"{name}.{pname}")
            try:
                fmu.initialise()
            except FMICallException:
                raise UserError(f"{name} refused its parameters: {fmu.last_error()}")
        extra = []
        for item in booleans:
            comp, _, name = item.partition(".")
            v = fmus[comp].vars.get(name) if comp in fmus else None
            if v is None or v.causality != "output" or v.type != "Boolean":
                raise UserError(f"'{item}' is not a Boolean output of a component")
            extra.append((comp, name))
        result = _step_loop(system, fmus, step, stop_time, profile, sets, algorithm == "jacobi", extra)
        result.case["fmus"] = paths  # which FMU file each component ran
        return result
    finally:
        for fmu in fmus.values():
            fmu.free()


def column_names(recorded):
    """recorded: [(component, [output names])] -> "time" and each output's name, or
    "component.name" where two components share that name."""
    count = {}
    for _, names in recorded:
        for n in names:
            count[n] = count.get(n, 0) + 1
    return ["time"] + [n if count[n] == 1 else f"{comp}.{n}" for comp, names in recorded for n in names]


class _Feed:
    """The Real connections from one source component into one target: VR arrays and a buffer."""

    def __init__(self, source, src_fmu, dst_fmu, connections):
        self.source = source
        self.n = len(connections)
        self.from_vrs = src_fmu.connector_vrs([c.start_connector for c in connections])
        self.to_vrs = dst_fmu.connector_vrs([c.end_connector for c in connections])
        self.buffer = (ctypes.c_double * self.n)()


def _step_loop(system, fmus, h, stop_time, profile, sets, jacobi, booleans=()):
    order = list(system.components)
    slaves = [fmus[n].slave for n in order]
    # Wiring from the SSP: per component, one feed per source component.
    feeds = []
    for name in order:
        by_source = {}
        for c in system.inputs_of(name):
            by_source.setdefault(c.start_element, []).append(c)
        feeds.append([(order.index(src), _Feed(src, fmus[src], fmus[name], cs)) for src, cs in by_source.items()])
    read_later = [any(src == i for later in feeds[i + 1 :] for src, _ in later) for i in range(len(order))]
    # Everything worth recording: all Real outputs of every component.
    recorded = [(n, [v.name for v in fmus[n].variables if v.causality == "output" and v.type == "Real"]) for n in order]
    rec_calls = [fmus[n].record_call(names) for n, names in recorded]
    rec_vrs = [vrs for _, vrs, _ in rec_calls]
    rec_bufs = [(ctypes.c_double * len(names))() for _, names in recorded]
    rec_np = [np.frombuffer(b, dtype=np.float64) for b in rec_bufs]
    offsets = np.cumsum([1] + [len(names) for _, names in recorded])
    # Boolean outputs asked for: per component (VRs, fmi2Boolean buffer, columns), or None.
    bool_plan = [None] * len(order)
    column = int(offsets[-1])
    for comp, name in booleans:
        i = order.index(comp)
        if bool_plan[i] is None:
            bool_plan[i] = ([], [])
        bool_plan[i][0].append(name)
        bool_plan[i][1].append(column)
        column += 1
    bool_bufs = []  # (buffer, its columns) per component that records Booleans
    bool_get = [None] * len(order)
    for i, plan_i in enumerate(bool_plan):
        if plan_i is not None:
            names, cols = plan_i
            bool_get[i] = fmus[order[i]].boolean_call(names)
            bool_bufs.append((bool_get[i][3], cols))
    n_steps = int(round(stop_time / h))
    data = np.empty((n_steps, column))
    comps = [s.component for s in slaves]
    calls = [fmus[n].real_calls() for n in order]
    get = [c[0] for c in calls]
    put = [c[1] for c in calls]
    step = [c[2] for c in calls]
    # Per component: (component, get, set, step, feeds as (source get, source component, feed),
    # record VRs, count, buffer, read after the step?, row slice).
    plan = []
    for i in range(len(order)):
        sources = [(get[src], comps[src], f) for src, f in feeds[i]]
        record = rec_calls[i][0]
        g = record if bool_get[i] is None else _also_booleans(record, *bool_get[i])
        plan.append((comps[i], g, put[i], step[i], sources, rec_vrs[i], len(recorded[i][1]), rec_bufs[i], read_later[i]))
    fmu_time = 0.0
    clock = time.perf_counter
    started = clock()
    k, t = 0, 0.0
    try:
        for k in range(n_steps):
            t = k * h
            if profile:
                t0 = clock()
            if jacobi:
                for comp, g, _, _, sources, rvr, nr, rbuf, _ in plan:
                    for sg, sc, f in sources:
                        sg(sc, f.from_vrs, f.n, f.buffer)
                    g(comp, rvr, nr, rbuf)
                for comp, _, p, s, sources, _, _, _, _ in plan:
                    for _, _, f in sources:
                        p(comp, f.to_vrs, f.n, f.buffer)
                    s(comp, t, h, 1)
            else:
                for comp, g, p, s, sources, rvr, nr, rbuf, after in plan:
                    for sg, sc, f in sources:
                        sg(sc, f.from_vrs, f.n, f.buffer)
                        p(comp, f.to_vrs, f.n, f.buffer)
                    if after:
                        s(comp, t, h, 1)
                        g(comp, rvr, nr, rbuf)
                    else:
                        g(comp, rvr, nr, rbuf)
                        s(comp, t, h, 1)
            if profile:
                fmu_time += clock() - t0
            row = data[k]
            row[0] = t
            for i, values in enumerate(rec_np):
                row[offsets[i] : offsets[i + 1]] = values
            for buf, cols in bool_bufs:
                row[cols] = [1.0 if v else 0.0 for v in buf]
    except FMICallException as e:
        refused = "; ".join(f"{n}: {fmus[n].last_error()}" for n in order if fmus[n].messages) or "no message logged"
        partial = Result(names_of(recorded, booleans), data[:k], clock() - started, None, _case(h, stop_time, sets, jacobi))
        raise StepRefused(f"{e} at t = {t} ({refused})", t, partial)
    wall = clock() - started
    return Result(names_of(recorded, booleans), data, wall, fmu_time if profile else None, _case(h, stop_time, sets, jacobi))


def names_of(recorded, booleans):
    return column_names(recorded) + [f"{c}.{n}" for c, n in booleans]


def _case(h, stop_time, sets, jacobi):
    return {"step": h, "stop_time": stop_time, "overrides": sets, "algorithm": "jacobi" if jacobi else "gauss-seidel"}


def _also_booleans(get_real, get_boolean, vrs, n, buf):
    """A component's record call that also reads its recorded Boolean outputs, at the same moment."""

    def record(comp, rvr, nr, rbuf):
        get_real(comp, rvr, nr, rbuf)
        get_boolean(comp, vrs, n, buf)

    return record


class _Variables:
    """What ssp.check_connections reads of a model description: its variables."""

    def __init__(self, variables):
        self.modelVariables = variables


@dataclass
class _Scalar:
    """An FMI 3.0 variable, or one element of an array, as an FMI 2.0 scalar."""

    name: str
    causality: str
    type: str  # Real, Integer, Boolean (FMI 2.0's names)
    valueReference: int
    start: object
    array: tuple | None = None  # (array VR, 0-based index, size) for an array's element
    array_start: tuple = ()  # the array's start values, for an element


_TYPES3 = {"Float64": "Real", "Int32": "Integer", "Boolean": "Boolean"}


def _scalars3(path, md):
    """The variables of an FMI 3.0 description as FMI 2.0 scalars, in file order; an array
    `k` of n elements (fixed size, one dimension) gives k[1] .. k[n]. Other types keep their
    FMI 3.0 name (the tools do not set or record them)."""
    out = []
    for v in md.modelVariables:
        ty = _TYPES3.get(v.type, v.type)
        if not v.dimensions:
            out.append(_Scalar(v.name, v.causality, ty, v.valueReference, v.start))
            continue
        shape = getattr(v, "shape", ())
        if len(v.dimensions) != 1 or len(shape) != 1 or any(d.valueReference is not None for d in v.dimensions):
            raise UserError(f"{path}: '{v.name}' is not a one-dimensional array of fixed size, which the tools do not read")
        size = int(shape[0])
        starts = tuple(override_text.value(ty, t, v.name) for t in v.start.split()) if v.start is not None else ()
        if v.start is not None and len(starts) != size:
            raise UserError(f"{path}: '{v.name}' has {len(starts)} start values for {size} elements")
        for i in range(size):
            out.append(_Scalar(f"{v.name}[{i + 1}]", v.causality, ty, v.valueReference,
                               starts[i] if starts else None, (v.valueReference, i, size), starts))
    return out


def _array_vrs(fmu, names):
    """The FMI 3.0 VRs that read `names` in order with one call: each scalar's own, each array's
    once, for all its elements listed together from the first."""
    vrs, i = [], 0
    while i < len(names):
        v = fmu.vars[names[i]]
        if v.array is None:
            vrs.append(v.valueReference)
            i += 1
            continue
        vr, _, size = v.array
        whole = [f"{names[i].rpartition('[')[0]}[{k + 1}]" for k in range(size)]
        if names[i : i + size] != whole:
            raise UserError(f"{fmu.path}: the elements of an FMI 3.0 array are read together, in order: {whole}")
        vrs.append(vr)
        i += size
    return (ctypes.c_uint32 * len(vrs))(*vrs)
