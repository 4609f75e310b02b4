"""The closed loop driven by fmpy's low-level FMU2Slave API.

Master algorithm (the same as the in-process baseline and the native Rust master): at each
communication point t_k = k*h the plant's outputs go to the controller's inputs along the SSP
connections, the controller steps [t_k, t_k+h), its outputs go to the plant, the plant steps
[t_k, t_k+h). One row per communication point records what the controller saw and did.
"""

import ctypes
import os
import time
from dataclasses import dataclass

import numpy as np
from fmpy import read_model_description, extract
from fmpy.fmi2 import (
    FMU2Slave,
    fmi2CallbackFunctions,
    fmi2CallbackLoggerTYPE,
    fmi2CallbackAllocateMemoryTYPE,
    fmi2CallbackFreeMemoryTYPE,
)
from fmpy.fmi1 import FMICallException
import fmpy

from . import UserError, ssp

# Recorded per step: every plant output and every controller output, by name.
CONTROLLER = "controller"
PLANT = "plant"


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
        if not os.path.isfile(path):
            raise UserError(f"FMU not found: {path} (build it with packaging/build_fmus.sh)")
        try:
            self.md = read_model_description(path)
        except Exception as e:  # fmpy raises plain Exceptions for bad archives
            raise UserError(f"{path}: not a readable FMU ({e})")
        self.vars = {v.name: v for v in self.md.modelVariables}
        self.messages = []
        self.unzipdir = extract(path)
        self.slave = FMU2Slave(
            guid=self.md.guid,
            unzipDirectory=self.unzipdir,
            modelIdentifier=self.md.coSimulation.modelIdentifier,
            instanceName=instance_name,
        )
        # Keep references to the callbacks: ctypes must not free them while the FMU lives.
        self._logger = fmi2CallbackLoggerTYPE(self._log)
        self.callbacks = fmi2CallbackFunctions()
        self.callbacks.logger = self._logger
        self.callbacks.allocateMemory = fmi2CallbackAllocateMemoryTYPE(fmpy.calloc)
        self.callbacks.freeMemory = fmi2CallbackFreeMemoryTYPE(fmpy.free)
        try:
            from fmpy.logging import addLoggerProxy

            addLoggerProxy(ctypes.byref(self.callbacks))  # formats "%s", msg as printf would
        except Exception:
            pass
        self.slave.instantiate(callbacks=self.callbacks)

    def _log(self, env, instance, status, category, message):
        self.messages.append(message.decode("utf-8", "replace"))

    def last_error(self):
        return self.messages[-1] if self.messages else "no message logged"

    def vrs(self, names):
        return (ctypes.c_uint32 * len(names))(*[self.vars[n].valueReference for n in names])

    def set_by_name(self, name, text, what):
        v = self.vars.get(name)
        if v is None or v.causality not in ("parameter", "input"):
            raise UserError(f"unknown parameter '{what}' ({self.md.modelName} has no parameter or input '{name}')")
        try:
            if v.type == "Real":
                self.slave.setReal([v.valueReference], [float(text)])
            elif v.type == "Integer":
                self.slave.setInteger([v.valueReference], [int(text)])
            elif v.type == "Boolean":
                flag = {"true": True, "1": True, "false": False, "0": False}.get(str(text).lower())
                if flag is None:
                    raise ValueError
                self.slave.setBoolean([v.valueReference], [flag])
            else:
                raise UserError(f"'{what}' is of type {v.type}, which the tools do not set")
        except ValueError:
            raise UserError(f"'{what}': '{text}' is not a valid {v.type} value")
        except FMICallException:
            raise UserError(f"'{what}' = {text} refused by {self.md.modelName}: {self.last_error()}")

    def free(self):
        try:
            self.slave.terminate()
        except FMICallException:
            pass
        self.slave.freeInstance()


def _parse_overrides(overrides):
    """["plant.Jx=0.05", ...] -> {"plant": {"Jx": "0.05"}, ...}"""
    out = {CONTROLLER: {}, PLANT: {}}
    for item in overrides or []:
        if "=" not in item:
            raise UserError(f"parameter override '{item}' is not of the form component.name=value")
        key, value = item.split("=", 1)
        comp, _, name = key.partition(".")
        if comp not in out or not name:
            raise UserError(f"parameter override '{item}': the name must start with 'controller.' or 'plant.'")
        out[comp][name] = value
    return out


ALGORITHMS = ("gauss-seidel", "jacobi")


def run(system, step=0.001, stop_time=None, overrides=None, fmu_paths=None, profile=False, algorithm="gauss-seidel"):
    """Runs the closed loop of `system` (an ssp.System). `overrides`: ["plant.Jx=0.05", ...];
    `fmu_paths`: {"controller": path, "plant": path} to use other FMU files. `algorithm`:
    "gauss-seidel" (controller first, its output reaches the plant in the same step: the
    in-process baseline) or "jacobi" (both step on the previous outputs, as libcosim does)."""
    if algorithm not in ALGORITHMS:
        raise UserError(f"unknown algorithm '{algorithm}' (choose {' or '.join(ALGORITHMS)})")
    if not (isinstance(step, (int, float)) and step > 0 and np.isfinite(step)):
        raise UserError(f"communication step must be a positive number of seconds, got {step}")
    stop_time = system.stop_time if stop_time is None else stop_time
    if not (stop_time > 0):
        raise UserError(f"stop time must be positive, got {stop_time}")
    paths = dict(system.fmu_paths)
    paths.update(fmu_paths or {})
    sets = _parse_overrides(overrides)
    fmus = {}
    try:
        for name in (CONTROLLER, PLANT):
            fmus[name] = _Fmu(paths[name], name)
        for name, fmu in fmus.items():
            fmu.slave.setupExperiment(startTime=0.0)
            # The SSP's parameter bindings first, then the user's overrides.
            for pname, (_, value) in system.components[name].parameters.items():
                fmu.set_by_name(pname, value, f"{name}.{pname}")
            for pname, value in sets[name].items():
                fmu.set_by_name(pname, value, f"{name}.{pname}")
            try:
                fmu.slave.enterInitializationMode()
                fmu.slave.exitInitializationMode()
            except FMICallException:
                raise UserError(f"{name} refused its parameters: {fmu.last_error()}")
        return _step_loop(system, fmus, step, stop_time, profile, sets, algorithm == "jacobi")
    finally:
        for fmu in fmus.values():
            fmu.free()


def _step_loop(system, fmus, h, stop_time, profile, sets, jacobi):
    ctrl, plant = fmus[CONTROLLER].slave, fmus[PLANT].slave
    # Wiring from the SSP: plant outputs -> controller inputs, controller outputs -> plant inputs.
    to_ctrl = system.inputs_of(CONTROLLER)
    to_plant = system.inputs_of(PLANT)
    meas_from = fmus[PLANT].vrs([c.start_connector for c in to_ctrl])
    meas_to = fmus[CONTROLLER].vrs([c.end_connector for c in to_ctrl])
    u_from = fmus[CONTROLLER].vrs([c.start_connector for c in to_plant])
    u_to = fmus[PLANT].vrs([c.end_connector for c in to_plant])
    meas = (ctypes.c_double * len(to_ctrl))()
    u = (ctypes.c_double * len(to_plant))()
    # Everything else worth recording: all Real outputs of both FMUs.
    rec_plant = [v.name for v in fmus[PLANT].md.modelVariables if v.causality == "output" and v.type == "Real"]
    rec_ctrl = [v.name for v in fmus[CONTROLLER].md.modelVariables if v.causality == "output" and v.type == "Real"]
    rp_vr, rc_vr = fmus[PLANT].vrs(rec_plant), fmus[CONTROLLER].vrs(rec_ctrl)
    rp, rc = (ctypes.c_double * len(rec_plant))(), (ctypes.c_double * len(rec_ctrl))()
    rp_np, rc_np = np.frombuffer(rp, dtype=np.float64), np.frombuffer(rc, dtype=np.float64)
    n_steps = int(round(stop_time / h))
    data = np.empty((n_steps, 1 + len(rec_plant) + len(rec_ctrl)))
    n_p = len(rec_plant)
    get_c, set_c, step_c = ctrl.fmi2GetReal, ctrl.fmi2SetReal, ctrl.fmi2DoStep
    get_p, set_p, step_p = plant.fmi2GetReal, plant.fmi2SetReal, plant.fmi2DoStep
    cc, pc = ctrl.component, plant.component
    nm, nu, nrp, nrc = len(to_ctrl), len(to_plant), len(rec_plant), len(rec_ctrl)
    fmu_time = 0.0
    clock = time.perf_counter
    started = clock()
    for k in range(n_steps):
        t = k * h
        if profile:
            t0 = clock()
        get_p(pc, meas_from, nm, meas)
        get_p(pc, rp_vr, nrp, rp)
        set_c(cc, meas_to, nm, meas)
        if jacobi:
            # The plant steps on the controller's previous output (recorded with it).
            get_c(cc, u_from, nu, u)
            get_c(cc, rc_vr, nrc, rc)
            set_p(pc, u_to, nu, u)
            step_c(cc, t, h, 1)
            step_p(pc, t, h, 1)
        else:
            step_c(cc, t, h, 1)
            get_c(cc, u_from, nu, u)
            get_c(cc, rc_vr, nrc, rc)
            set_p(pc, u_to, nu, u)
            step_p(pc, t, h, 1)
        if profile:
            fmu_time += clock() - t0
        row = data[k]
        row[0] = t
        row[1 : 1 + n_p] = rp_np
        row[1 + n_p :] = rc_np
    wall = clock() - started
    case = {"step": h, "stop_time": stop_time, "overrides": sets, "algorithm": "jacobi" if jacobi else "gauss-seidel"}
    return Result(["time"] + rec_plant + rec_ctrl, data, wall, fmu_time if profile else None, case)
