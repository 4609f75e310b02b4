"""The FMI 3.0 FMUs (dist/<Model>-fmi3.fmu) and SSPs (dist/<System>-fmi3.ssp) through fmpy: they
validate, simulate standalone without a warning, fly the paper's flights bit for bit as the
FMI 2.0 ones do (the same binary behind the other API), ship the same binaries in FMI 3.0's
platform folders plus an AArch64 build, and refuse what they must through FMU3Slave.

None of these skips: a missing artefact fails (packaging/build_fmus.sh makes them all)."""

import glob
import os
import shutil
import zipfile

import numpy as np
import pytest

from conftest import DIST, ROOT, SSP, fmpy_run
from cosim import UserError, archive, fmpy_master, ssp

MODELS = sorted(os.path.basename(x)[: -len(".xml")] for x in glob.glob(os.path.join(ROOT, "modelDescription", "fmi3", "*.xml")))
SSP3 = os.path.join(DIST, "PaperExperiment-fmi3.ssp")
WIND_SSP = os.path.join(DIST, "PaperExperimentWind.ssp")
WIND_SSP3 = os.path.join(DIST, "PaperExperimentWind-fmi3.ssp")
PLATFORMS3 = {"x86_64-linux": ("linux64", "so"), "x86_64-windows": ("win64", "dll"), "aarch64-linux": (None, "so")}


def fmu3(model):
    path = os.path.join(DIST, f"{model}-fmi3.fmu")
    assert os.path.isfile(path), f"{path} is missing: run packaging/build_fmus.sh"
    return path


def test_every_model_has_an_fmi3_description():
    assert MODELS == ["MixingAdaptiveController", "QuadrotorPlant", "WindDisturbance"]


@pytest.mark.parametrize("model", MODELS)
def test_the_fmi3_fmu_validates_and_declares_fmi3(model):
    from fmpy import read_model_description
    from fmpy.validation import validate_fmu

    path = fmu3(model)
    assert validate_fmu(path) == []
    md = read_model_description(path)
    assert md.fmiVersion == "3.0"
    assert md.coSimulation.modelIdentifier == model
    with zipfile.ZipFile(path) as z:
        shipped = z.read("modelDescription.xml")
    with open(os.path.join(ROOT, "modelDescription", "fmi3", f"{model}.xml"), "rb") as f:
        assert shipped == f.read(), "the shipped description is not modelDescription/fmi3/"


@pytest.mark.parametrize("model", MODELS)
def test_the_fmi3_fmu_simulates_standalone_without_a_warning(model):
    from fmpy import simulate_fmu

    logged = []

    def log(env, status, category, message):
        logged.append((status, message.decode("utf-8", "replace")))

    result = simulate_fmu(fmu3(model), stop_time=5.0, output_interval=0.01, debug_logging=True, logger=log)
    assert len(result) >= 500
    assert np.all(np.isfinite(result["time"]))
    problems = [m for m in logged if m[0] >= 1]  # fmi3Warning and above
    assert problems == [], problems


@pytest.mark.parametrize("model", MODELS)
def test_the_fmi3_fmu_ships_the_fmi2_binaries_in_fmi3_folders_and_an_aarch64_build(model):
    with zipfile.ZipFile(fmu3(model)) as z3, zipfile.ZipFile(os.path.join(DIST, f"{model}.fmu")) as z2:
        binaries = sorted(n for n in z3.namelist() if n.startswith("binaries/") and not n.endswith("/"))
        assert binaries == sorted(f"binaries/{p}/{model}.{ext}" for p, (_, ext) in PLATFORMS3.items())
        for platform, (v2, ext) in PLATFORMS3.items():
            data = z3.read(f"binaries/{platform}/{model}.{ext}")
            if v2 is not None:
                assert data == z2.read(f"binaries/{v2}/{model}.{ext}"), f"{platform} differs from {v2}"
        arm = z3.read(f"binaries/aarch64-linux/{model}.so")
        # ELF, 64-bit, little-endian, shared object, e_machine EM_AARCH64 (183).
        assert arm[:4] == b"\x7fELF" and arm[4] == 2 and arm[5] == 1, arm[:8]
        assert int.from_bytes(arm[16:18], "little") == 3  # ET_DYN
        assert int.from_bytes(arm[18:20], "little") == 183
        assert any(n.startswith("documentation/") for n in z3.namelist())
        index = z3.read("documentation/index.html").decode()
        assert "FMI 3.0 co-simulation, x86_64-linux, x86_64-windows, aarch64-linux." in index


@pytest.mark.parametrize("ssp3, ssp2", [(SSP3, SSP), (WIND_SSP3, WIND_SSP)])
def test_the_fmi3_ssp_is_the_fmi2_ssd_on_the_fmi3_fmus(ssp3, ssp2):
    assert os.path.isfile(ssp3), f"{ssp3} is missing: run packaging/build_fmus.sh"
    with zipfile.ZipFile(ssp3) as a, zipfile.ZipFile(ssp2) as b:
        ssd3, ssd2 = a.read("SystemStructure.ssd").decode(), b.read("SystemStructure.ssd").decode()
        assert ssd3 != ssd2 and ssd3.replace("-fmi3.fmu", ".fmu") == ssd2
        fmus = sorted(n for n in a.namelist() if n.endswith(".fmu"))
        assert fmus and all(n.endswith("-fmi3.fmu") for n in fmus)
        for n in fmus:
            with open(os.path.join(DIST, os.path.basename(n)), "rb") as f:
                assert a.read(n) == f.read(), n


def _assert_same_flight(r3, r2):
    assert r3.columns == r2.columns
    assert r3.data.shape == r2.data.shape
    assert r3.data.dtype == r2.data.dtype == np.float64
    # Every sample of every column, as raw doubles.
    assert np.array_equal(r3.data, r2.data)
    assert r3.data.tobytes() == r2.data.tobytes()


def test_the_paper_flight_from_the_fmi3_ssp_equals_the_fmi2_flight_bit_for_bit():
    r2 = fmpy_run()  # the 93 s flight test_closed_loop.py checks against the paper's criteria
    system = ssp.load(SSP3)
    r3 = fmpy_master.run(system, 0.001, None, [])
    assert r3.data.shape[0] == 93000
    assert "beta_pitch[7]" in r3.columns and "alpha_hat_roll" in r3.columns
    _assert_same_flight(r3, r2)
    assert np.ptp(r3.column("x")) > 0.5  # the square was flown


def test_the_wind_flight_from_the_fmi3_ssp_equals_the_fmi2_flight_bit_for_bit():
    r2 = fmpy_master.run(ssp.load(WIND_SSP), 0.001, None, [], booleans=())
    r3 = fmpy_master.run(ssp.load(WIND_SSP3), 0.001, None, [])
    assert r3.data.shape[0] == 93000
    _assert_same_flight(r3, r2)
    assert np.std(r3.column("wind_x")) > 1.0


def test_overrides_reach_fmi3_scalars_and_array_elements_as_in_fmi2():
    sets = ["plant.Jx=0.05", "controller.k_v[3]=0.95", "controller.adaptive=false", "controller.fixed_candidate=3"]
    # 6 s: the first leg starts at 5 s, and with it the pitch loop that k_v weighs.
    r2 = fmpy_master.run(ssp.load(SSP), 0.001, 6.0, sets)
    r3 = fmpy_master.run(ssp.load(SSP3), 0.001, 6.0, sets)
    _assert_same_flight(r3, r2)
    # The element override took: without it candidate 3 flies otherwise.
    other = fmpy_master.run(ssp.load(SSP3), 0.001, 6.0, [s for s in sets if "k_v" not in s])
    assert not np.array_equal(other.data, r3.data)
    with pytest.raises(UserError, match=r"controller has no variable 'k_v\[8\]'"):
        fmpy_master.run(ssp.load(SSP3), 0.001, 1.0, ["controller.k_v[8]=1"])
    with pytest.raises(UserError, match=r"'controller.k_v\[2\]' = nan refused by MixingAdaptiveController: .*k_v"):
        fmpy_master.run(ssp.load(SSP3), 0.001, 1.0, ["controller.k_v[2]=nan"])


def test_boolean_outputs_are_recorded_as_in_fmi2():
    r2 = fmpy_master.run(ssp.load(SSP), 0.001, 6.0, [], booleans=["controller.saturated"])
    r3 = fmpy_master.run(ssp.load(SSP3), 0.001, 6.0, [], booleans=["controller.saturated"])
    assert r3.columns[-1] == "controller.saturated"
    _assert_same_flight(r3, r2)


def test_a_system_may_mix_fmi2_and_fmi3_fmus():
    r2 = fmpy_master.run(ssp.load(SSP), 0.001, 3.0, [])
    mixed = fmpy_master.run(ssp.load(SSP), 0.001, 3.0, [], fmu_paths={"plant": fmu3("QuadrotorPlant")})
    _assert_same_flight(mixed, r2)


def test_libcosim_names_the_fmi3_component_it_cannot_load():
    from cosim import libcosim_master

    with pytest.raises(UserError, match=r"component 'controller' is an FMI 3.0 FMU, which libcosim does not load"):
        libcosim_master.run(SSP3, None, 1.0)


@pytest.mark.parametrize("model", MODELS)
def test_each_fmi3_variable_is_the_fmi2_one_with_its_unit_through_a_declared_type(model):
    # Scalars where FMI 2.0 has them (no importer is locked out by arrays), and the unit on the
    # variable's type, where every importer's schema reads it.
    from fmpy import read_model_description

    md2 = read_model_description(os.path.join(ROOT, "modelDescription", f"{model}.xml"))
    md3 = read_model_description(os.path.join(ROOT, "modelDescription", "fmi3", f"{model}.xml"))
    v2 = {v.name: v for v in md2.modelVariables}
    v3 = {v.name: v for v in md3.modelVariables if v.name != "time"}
    assert list(v3) == list(v2)
    for name, v in v3.items():
        assert v.valueReference == v2[name].valueReference and not v.dimensions, name
        assert v.unit is None, f"{name}: a unit on the variable"
        assert (v.declaredType.unit if v.declaredType else None) == v2[name].unit, name
        if v.declaredType is not None:
            assert v.declaredType.quantity == v.declaredType.name, name


# Robustness through fmpy's low-level FMU3Slave.


class _Slave:
    """One FMU3Slave over an extracted -fmi3.fmu, keeping what it logs."""

    def __init__(self, model, token=None):
        from fmpy import read_model_description
        from fmpy.fmi3 import FMU3Slave

        self.dir = archive.extract_fmu(fmu3(model))
        self.md = read_model_description(self.dir)
        self.vars = {v.name: v for v in self.md.modelVariables}
        self.logged = []
        self.slave = FMU3Slave(guid=token or self.md.guid, unzipDirectory=self.dir, modelIdentifier=model,
                               instanceName="robustness")

    def log(self, env, status, category, message):
        self.logged.append((status, message.decode("utf-8", "replace")))

    def instantiate(self):
        self.slave.instantiate(eventModeUsed=False, earlyReturnAllowed=False, logMessage=self.log)

    def close(self, instantiated=True):
        if instantiated:
            self.slave.freeInstance()
        else:
            self.slave.freeLibrary()
        shutil.rmtree(self.dir, ignore_errors=True)


def test_a_wrong_instantiation_token_is_refused_with_a_message():
    s = _Slave("QuadrotorPlant", token="{00000000-0000-0000-0000-000000000000}")
    try:
        with pytest.raises(Exception, match="Failed to instantiate"):
            s.instantiate()
        assert s.logged, "no message logged"
        assert any(status >= 3 and "00000000-0000-0000-0000-000000000000" in m for status, m in s.logged), s.logged
    finally:
        s.close(instantiated=False)


@pytest.mark.parametrize("model, parameter", [("QuadrotorPlant", "Jx"), ("MixingAdaptiveController", "k_v[2]")])
def test_nan_on_a_parameter_is_an_error_naming_it(model, parameter):
    from fmpy.fmi1 import FMICallException

    s = _Slave(model)
    try:
        s.instantiate()
        v = s.vars[parameter]
        n = int(v.shape[0]) if v.dimensions else 1
        with pytest.raises(FMICallException) as e:
            s.slave.setFloat64([v.valueReference], [float("nan")] * n)
        assert e.value.status >= 3  # fmi3Error
        assert any(status >= 3 and parameter in m for status, m in s.logged), s.logged
    finally:
        s.close()


def test_do_step_before_initialisation_is_an_error():
    from fmpy.fmi1 import FMICallException

    s = _Slave("QuadrotorPlant")
    try:
        s.instantiate()
        with pytest.raises(FMICallException) as e:
            s.slave.doStep(0.0, 0.001)
        assert e.value.status >= 3
        assert any(status >= 3 for status, _ in s.logged), s.logged
    finally:
        s.close()


def test_the_master_names_an_fmi3_fmu_that_refuses_to_instantiate(tmp_path):
    # The FMI 3.0 controller with another instantiation token in its description.
    src = fmu3("MixingAdaptiveController")
    bad = tmp_path / "bad-fmi3.fmu"
    with zipfile.ZipFile(src) as a, zipfile.ZipFile(bad, "w", zipfile.ZIP_DEFLATED) as b:
        for item in a.infolist():
            data = a.read(item.filename)
            if item.filename == "modelDescription.xml":
                text = data.decode()
                token = text.split('instantiationToken="', 1)[1].split('"', 1)[0]
                data = text.replace(token, "{11111111-1111-1111-1111-111111111111}").encode()
            b.writestr(item, data)
    with pytest.raises(UserError, match=r"fmi3InstantiateCoSimulation failed"):
        fmpy_master.run(ssp.load(SSP3), 0.001, 1.0, [], fmu_paths={"controller": str(bad)})
