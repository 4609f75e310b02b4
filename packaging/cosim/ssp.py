"""Reads the system description (SSP 1.0) that couples the controller and the plant: components,
their FMUs, parameter bindings and the name-to-name connections. Every master takes its wiring
from here, so it is written down once (by the packager, from the model descriptions)."""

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
    stop_time: float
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
    stop = float(exp.get("stopTime", "93")) if exp is not None else 93.0
    step = None
    for alg in root.iter():
        if alg.tag.endswith("FixedStepAlgorithm"):
            step = float(alg.get("baseStepSize"))
    return root.get("name"), components, connections, stop, step


def load(ssp_path, workdir=None):
    """Opens an .ssp archive, extracts its FMUs to `workdir` (a temporary directory by default)
    and returns the System."""
    if not os.path.isfile(ssp_path):
        raise UserError(f"system description not found: {ssp_path} (build it with packaging/build_fmus.sh)")
    try:
        archive = zipfile.ZipFile(ssp_path)
    except zipfile.BadZipFile:
        raise UserError(f"{ssp_path} is not an SSP archive (not a zip file)")
    with archive:
        try:
            text = archive.read("SystemStructure.ssd")
        except KeyError:
            raise UserError(f"{ssp_path} has no SystemStructure.ssd")
        name, components, connections, stop, step = _parse_ssd(text)
        workdir = workdir or tempfile.mkdtemp(prefix="ssp-")
        fmu_paths = {}
        for comp in components.values():
            target = os.path.join(workdir, os.path.basename(comp.source))
            with open(target, "wb") as f:
                f.write(archive.read(comp.source))
            fmu_paths[comp.name] = target
    return System(name, components, connections, stop, step, fmu_paths)
