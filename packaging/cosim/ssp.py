"""Reads a system description (SSP 1.0): components in stepping order, their FMUs, parameter
bindings, the connections and the default experiment. This is the project's only SSD reader in
Python; the Rust one (crates/packager/src/ssp.rs) must read the same structure from the same file
(tests/python/test_ssp_readers.py). Every master takes its wiring from here."""

import os
import tempfile
import xml.etree.ElementTree as ET
import zipfile
from dataclasses import dataclass, field

from . import UserError

NS = {
    "ssd": "http://ssp-standard.org/SSP1/SystemStructureDescription",
    "ssc": "http://ssp-standard.org/SSP1/SystemStructureCommon",
    "ssv": "http://ssp-standard.org/SSP1/SystemStructureParameterValues",
}


@dataclass
class Component:
    name: str
    source: str  # path inside the SSP, e.g. resources/QuadrotorPlant.fmu
    parameters: dict = field(default_factory=dict)  # name -> (type, value as text)


@dataclass
class Connection:
    start_element: str
    start_connector: str
    end_element: str
    end_connector: str


@dataclass
class System:
    name: str
    components: dict  # name -> Component
    connections: list
    stop_time: float | None  # None: the SSD gives none
    step_size: float | None
    fmu_paths: dict  # component name -> extracted .fmu path

    def inputs_of(self, component):
        """Connections ending at `component`, in file order."""
        return [c for c in self.connections if c.end_element == component]


def _parse_ssd(text):
    root = ET.fromstring(text)
    system = root.find("ssd:System", NS)
    if system is None:
        raise UserError("SystemStructure.ssd has no ssd:System element")
    components = {}
    for comp in system.iterfind("ssd:Elements/ssd:Component", NS):
        params = {}
        for p in comp.iterfind(".//ssv:Parameter", NS):
            for child in p:
                tag = child.tag.split("}")[1]
                params[p.get("name")] = (tag, child.get("value"))
        components[comp.get("name")] = Component(comp.get("name"), comp.get("source"), params)
    connections = [
        Connection(c.get("startElement"), c.get("startConnector"), c.get("endElement"), c.get("endConnector"))
        for c in system.iterfind("ssd:Connections/ssd:Connection", NS)
    ]
    exp = root.find("ssd:DefaultExperiment", NS)
    stop = _number(exp.get("stopTime"), "stopTime") if exp is not None else None
    step = None
    for alg in root.iter():
        if alg.tag.endswith("FixedStepAlgorithm"):
            step = _number(alg.get("baseStepSize"), "baseStepSize")
    return root.get("name"), components, connections, stop, step


def _number(text, what):
    if text is None:
        return None
    try:
        return float(text)
    except ValueError:
        raise UserError(f"SystemStructure.ssd: {what} = '{text}' is not a number")


def check_connections(system, models):
    """Refuses wiring no master can run (the same rules as the Rust check_connections): unknown
    components or connectors, a start that is not an output, an end that is not an input,
    mismatched types, and an input fed twice. `models`: component name -> fmpy ModelDescription."""
    fed = {}
    for c in system.connections:
        what = f"connection {c.start_element}.{c.start_connector} -> {c.end_element}.{c.end_connector}"

        def variable(element, connector):
            md = models.get(element)
            if md is None:
                raise UserError(f"{what}: connection names unknown component '{element}'")
            for v in md.modelVariables:
                if v.name == connector:
                    return v
            raise UserError(f"{what}: component '{element}' has no variable '{connector}'")

        start, end = variable(c.start_element, c.start_connector), variable(c.end_element, c.end_connector)
        if start.causality != "output":
            raise UserError(f"{what}: the start is not an output")
        if end.causality != "input":
            raise UserError(f"{what}: the end is not an input")
        if start.type != end.type:
            raise UserError(f"{what}: type {start.type} does not match type {end.type}")
        key = (c.end_element, c.end_connector)
        if key in fed:
            raise UserError(f"{what}: input {key[0]}.{key[1]} is already fed by {fed[key]}")
        fed[key] = f"{c.start_element}.{c.start_connector}"


def _open(ssp_path):
    if not os.path.isfile(ssp_path):
        raise UserError(f"system description not found: {ssp_path} (build it with packaging/build_fmus.sh)")
    try:
        return zipfile.ZipFile(ssp_path)
    except zipfile.BadZipFile:
        raise UserError(f"{ssp_path} is not an SSP archive (not a zip file)")


def _read(archive, ssp_path):
    try:
        text = archive.read("SystemStructure.ssd")
    except KeyError:
        raise UserError(f"{ssp_path} has no SystemStructure.ssd")
    try:
        return _parse_ssd(text)
    except ET.ParseError as e:
        raise UserError(f"{ssp_path}: SystemStructure.ssd is not well-formed XML ({e})")


def describe(ssp_path):
    """The System of an .ssp archive without extracting its FMUs (fmu_paths is empty)."""
    with _open(ssp_path) as archive:
        name, components, connections, stop, step = _read(archive, ssp_path)
    return System(name, components, connections, stop, step, {})


def load(ssp_path, workdir=None):
    """Opens an .ssp archive, extracts its FMUs to `workdir` (a temporary directory by default)
    and returns the System."""
    with _open(ssp_path) as archive:
        name, components, connections, stop, step = _read(archive, ssp_path)
        workdir = workdir or tempfile.mkdtemp(prefix="ssp-")
        fmu_paths = {}
        for comp in components.values():
            target = os.path.join(workdir, os.path.basename(comp.source))
            try:
                data = archive.read(comp.source)
            except KeyError:
                raise UserError(f"{ssp_path}: component '{comp.name}' names {comp.source}, which the archive does not hold")
            with open(target, "wb") as f:
                f.write(data)
            fmu_paths[comp.name] = target
    return System(name, components, connections, stop, step, fmu_paths)
