"""The two SSD readers (Python: packaging/cosim/ssp.py; Rust: crates/packager/src/ssp.rs, printed
by `cosim-native --describe`) read the same structure from the same files, and both refuse bad
wiring in the same words."""

import json
import subprocess

import pytest

from conftest import NATIVE_BIN, SSP, make_ssp
from cosim import UserError, ssp


def rust_view(path):
    p = subprocess.run([NATIVE_BIN, "--describe", "--ssp", str(path)], capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    return json.loads(p.stdout)


def python_view(path):
    s = ssp.describe(str(path))
    return {
        "name": s.name,
        "components": [
            {"name": c.name, "source": c.source,
             "parameters": [{"name": n, "ty": ty, "value": v} for n, (ty, v) in c.parameters.items()]}
            for c in s.components.values()
        ],
        "connections": [
            {"from_element": c.start_element, "from_connector": c.start_connector,
             "to_element": c.end_element, "to_connector": c.end_connector}
            for c in s.connections
        ],
        "stop_time": s.stop_time,
        "step_size": s.step_size,
    }


def without_default_experiment(ssd):
    start = ssd.index("<ssd:DefaultExperiment")
    end = ssd.index("</ssd:DefaultExperiment>") + len("</ssd:DefaultExperiment>")
    return ssd[:start] + ssd[end:]


@pytest.mark.parametrize("edit", ["as packaged", "no default experiment", "three components"])
def test_both_readers_see_the_same_structure(tmp_path, edit):
    if edit == "as packaged":
        path = SSP
    elif edit == "no default experiment":
        path = make_ssp(tmp_path / "bare.ssp", without_default_experiment)
    else:
        path = make_ssp(tmp_path / "twin.ssp", add_twin_plant)
    py, rust = python_view(path), rust_view(path)
    assert py == rust
    if edit == "no default experiment":
        assert py["stop_time"] is None and py["step_size"] is None
    if edit == "as packaged":
        assert [c["name"] for c in py["components"]] == ["controller", "plant"]
        assert py["stop_time"] == 93.0 and py["step_size"] == 0.001


def add_twin_plant(ssd):
    """A third component: a second plant, fed the same PWM commands as the first."""
    plant = ssd[ssd.index('<ssd:Component name="plant"') : ssd.index("</ssd:Component>", ssd.index('<ssd:Component name="plant"')) + len("</ssd:Component>")]
    twin = plant.replace('name="plant"', 'name="twin"')
    ssd = ssd.replace("</ssd:Elements>", twin + "\n    </ssd:Elements>")
    wires = "".join(
        f'      <ssd:Connection startElement="controller" startConnector="u{i}" endElement="twin" endConnector="u{i}"/>\n'
        for i in range(1, 5)
    )
    return ssd.replace("    </ssd:Connections>", wires + "    </ssd:Connections>")


def feed_u1_twice(ssd):
    extra = '      <ssd:Connection startElement="controller" startConnector="u2" endElement="plant" endConnector="u1"/>\n'
    return ssd.replace("    </ssd:Connections>", extra + "    </ssd:Connections>")


def test_both_masters_refuse_an_input_fed_twice(tmp_path):
    from cosim import fmpy_master

    path = make_ssp(tmp_path / "twice.ssp", feed_u1_twice)
    expected = "connection controller.u2 -> plant.u1: input plant.u1 is already fed by controller.u1"
    with pytest.raises(UserError) as e:
        fmpy_master.run(ssp.load(str(path)), 0.001, 0.01)
    assert str(e.value) == expected
    p = subprocess.run([NATIVE_BIN, "--ssp", str(path), "--stop-time", "0.01"], capture_output=True, text=True)
    assert p.returncode == 2
    assert p.stderr.strip() == f"cosim-native: error: {expected}"


def test_a_stop_time_is_required_when_the_ssd_gives_none(tmp_path):
    from cosim import fmpy_master

    path = make_ssp(tmp_path / "bare.ssp", without_default_experiment)
    with pytest.raises(UserError, match="gives no stop time"):
        fmpy_master.run(ssp.load(str(path)), 0.001)
    p = subprocess.run([NATIVE_BIN, "--ssp", str(path)], capture_output=True, text=True)
    assert p.returncode == 2 and "gives no stop time" in p.stderr, p.stderr


def test_the_ssd_gives_one_step_to_libcosim_and_to_omsimulator():
    """The OSP annotation (libcosim) and OMSimulator's FixedStepMaster annotation carry the same
    step, the system's own (packaging/systems/PaperExperiment.toml)."""
    import tomllib
    import xml.etree.ElementTree as ET
    import zipfile

    from conftest import ROOT

    with open(f"{ROOT}/packaging/systems/PaperExperiment.toml", "rb") as f:
        declared = tomllib.load(f)["step_size"]
    with zipfile.ZipFile(SSP) as z:
        root = ET.fromstring(z.read("SystemStructure.ssd"))
    ns = {"ssd": "http://ssp-standard.org/SSP1/SystemStructureDescription",
          "ssc": "http://ssp-standard.org/SSP1/SystemStructureCommon",
          "oms": "https://raw.githubusercontent.com/OpenModelica/OMSimulator/master/schema/oms.xsd",
          "osp": "http://opensimulationplatform.com/SSP/OSPAnnotations"}
    oms = root.findall("ssd:System/ssd:Annotations/ssc:Annotation[@type='org.openmodelica']"
                       "/oms:Annotations/oms:SimulationInformation/oms:FixedStepMaster", ns)
    osp = root.findall(".//osp:FixedStepAlgorithm", ns)
    assert len(oms) == 1 and len(osp) == 1
    assert float(oms[0].get("stepSize")) == float(osp[0].get("baseStepSize")) == declared
