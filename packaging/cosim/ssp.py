"""Reads a system description (SSP 1.0): components in stepping order, their FMUs, parameter
bindings, the connections and the default experiment. This is the project's only SSD reader in
Python; the Rust one (crates/packager/src/ssp.rs) must read the same structure from the same file
(tests/python/test_ssp_readers.py). Every master takes its wiring from here."""

import os
import shutil
import tempfile
import weakref
import xml.etree.ElementTree as ET
import zipfile
from dataclasses import dataclass, field

from . import UserError, archive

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
    _finalizer: object = field(default=None, repr=False, compare=False)

    def close(self):
        """Removes the extracted FMUs (load's temporary directory)."""
        if self._finalizer is not None:
            self._finalizer()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def connection_into(self, component, variable):
        """The connection that feeds `component.variable`, or None."""
        for c in self.connections:
            if c.end_element == component and c.end_connector == variable:
                return c
        return None

    def inputs_of(self, component):
        """Connections ending at `component`, in file order."""
        return [c for c in self.connections if c.end_element == component]


def _parse_ssd(text):
    root = ET.fromstring(text)
    system = root.find("ssd:System", NS)
    if system is None:
        raise UserError("SystemStructure.ssd has no ssd:System element")
    components = []
    for comp in system.iterfind("ssd:Elements/ssd:Component", NS):
        params = {}
        for p in comp.iterfind(".//ssv:Parameter", NS):
            for child in p:
                tag = child.tag.split("}")[1]
                params[p.get("name")] = (tag, child.get("value"))
        components.append(Component(comp.get("name"), comp.get("source"), params))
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
        return archive.Archive(ssp_path)
    except UserError as e:
        if "not a zip archive" in str(e):
            raise UserError(f"{ssp_path} is not an SSP archive (not a zip file)")
        raise


def plain_file_name(name):
    """Whether `name` can name a file in a directory and nothing else: not empty, not . or ..,
    no separator or NUL (component names become file names when FMUs are extracted)."""
    return bool(name) and name not in (".", "..") and not any(c in name for c in "/\\\0")


def _check_components(ssp_path, components):
    seen = set()
    for comp in components:
        if comp.name is None or not plain_file_name(comp.name):
            raise UserError(f"{ssp_path}: component name '{comp.name}' is not a plain file name")
        if comp.name in seen:
            raise UserError(f"{ssp_path}: component name '{comp.name}' is used twice")
        seen.add(comp.name)
        if comp.source is None:
            raise UserError(f"{ssp_path}: component '{comp.name}' names no source FMU")


def _read(archive_, ssp_path):
    try:
        text = archive_.read_text("SystemStructure.ssd")
    except KeyError:
        raise UserError(f"{ssp_path} has no SystemStructure.ssd")
    try:
        name, components, connections, stop, step = _parse_ssd(text)
    except ET.ParseError as e:
        raise UserError(f"{ssp_path}: SystemStructure.ssd is not well-formed XML ({e})")
    _check_components(ssp_path, components)
    return name, {c.name: c for c in components}, connections, stop, step


def describe(ssp_path):
    """The System of an .ssp archive without extracting its FMUs (fmu_paths is empty)."""
    with _open(ssp_path) as a:
        name, components, connections, stop, step = _read(a, ssp_path)
    return System(name, components, connections, stop, step, {})


def load(ssp_path):
    """Opens an .ssp archive, extracts each component's FMU to <component>.fmu in a new
    temporary directory and returns the System. The directory goes with the System: `close()`
    or a `with` block removes it, and so does garbage collection or the interpreter's exit
    (also after Ctrl-C)."""
    with _open(ssp_path) as a:
        name, components, connections, stop, step = _read(a, ssp_path)
        workdir = tempfile.mkdtemp(prefix="ssp-")
        system = System(name, components, connections, stop, step, {})
        system._finalizer = weakref.finalize(system, shutil.rmtree, workdir, True)
        try:
            for comp in components.values():
                # Under the component's own name: two FMUs may share a file name in the SSP.
                target = os.path.join(workdir, comp.name + ".fmu")
                if not a.has(comp.source):
                    raise UserError(f"{ssp_path}: component '{comp.name}' names {comp.source}, which the archive does not hold")
                a.extract(comp.source, target)
                # The FMU's own entries pass the same checks now, before any master unpacks it.
                archive.Archive(target, f"{ssp_path}: {comp.source}").close()
                system.fmu_paths[comp.name] = target
        except BaseException:
            system.close()
            raise
    return system


def sanitised_copy(ssp_path, directory):
    """A copy of the SSP for a tool that unpacks archives by itself (libcosim), rebuilt from
    checked entries: every FMU in it (entries ending in .fmu) is rebuilt from its own checked
    entries, every other file is copied through the same checks. Returns the copy's path,
    inside `directory`."""
    out = os.path.join(directory, os.path.basename(ssp_path))
    scratch = os.path.join(directory, "scratch.fmu")
    with _open(ssp_path) as a, zipfile.ZipFile(out, "w", zipfile.ZIP_DEFLATED) as z:
        _read(a, ssp_path)  # a system the other masters accept
        for info in a.zip.infolist():
            if info.is_dir():
                continue
            if info.filename.lower().endswith(".fmu"):
                a.extract(info.filename, scratch)
                rebuilt = scratch + ".clean"
                _rebuild(scratch, rebuilt, f"{ssp_path}: {info.filename}")
                z.write(rebuilt, info.filename)
                os.remove(scratch)
                os.remove(rebuilt)
                continue
            with z.open(zipfile.ZipInfo(info.filename, date_time=info.date_time), "w") as f:
                a.stream(info, f, archive.ENTRY_LIMIT)
    return out


def _rebuild(fmu_path, out, label):
    """The FMU's entries, checked, written into a new zip of regular files and directories only."""
    with archive.Archive(fmu_path, label) as src, zipfile.ZipFile(out, "w", zipfile.ZIP_DEFLATED) as dst:
        for info in src.zip.infolist():
            clean = zipfile.ZipInfo(info.filename, date_time=info.date_time)
            clean.compress_type = zipfile.ZIP_DEFLATED
            if info.is_dir():
                clean.external_attr = (0o40755 << 16) | 0x10
                dst.writestr(clean, b"")
                continue
            clean.external_attr = 0o100644 << 16 if not (info.external_attr >> 16) & 0o111 else 0o100755 << 16
            with dst.open(clean, "w") as f:
                src.stream(info, f, archive.ENTRY_LIMIT)
