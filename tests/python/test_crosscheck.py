"""The cross-check bundle: its layout, fmpy and the native master run through it and pass the
checker, and the checker does fail a result that is off."""

import os
import subprocess
import sys

import numpy as np
import pytest

from conftest import DIST, NATIVE_BIN, ROOT

MODELS = ("QuadrotorPlant", "MixingAdaptiveController")
FMI = ("2.0", "3.0")


@pytest.fixture(scope="module")
def bundle(tmp_path_factory):
    from cosim import crosscheck

    out = tmp_path_factory.mktemp("cross-check")
    crosscheck.write_bundle(DIST, str(out), NATIVE_BIN, ROOT)
    return out


def folder(bundle, model, platform="linux64", fmi="2.0"):
    return os.path.join(bundle, "fmus", fmi, "cs", platform, "mixing-adaptive", "0.1.0", model)


def test_the_bundle_has_the_cross_check_layout(bundle):
    from fmpy import read_model_description

    assert sorted(os.listdir(os.path.join(bundle, "fmus"))) == list(FMI)
    for fmi in FMI:
        assert sorted(os.listdir(os.path.join(bundle, "fmus", fmi, "cs"))) == ["linux64", "win64"]
        for platform in ("linux64", "win64"):
            for model in MODELS:
                d = folder(bundle, model, platform, fmi)
                assert sorted(os.listdir(d)) == sorted(
                    [f"{model}.fmu", f"{model}_in.csv", f"{model}_ref.csv", f"{model}_ref.opt", "ReadMe.md"]
                )
                # The cross-check's rules: result files of at most 1 MB, FMUs of at most 10 MB.
                assert os.path.getsize(os.path.join(d, f"{model}_ref.csv")) < 1_000_000
                assert os.path.getsize(os.path.join(d, f"{model}.fmu")) < 10_000_000
                assert read_model_description(os.path.join(d, f"{model}.fmu")).fmiVersion == fmi
                with open(os.path.join(d, f"{model}.fmu"), "rb") as a:
                    shipped = "" if fmi == "2.0" else "-fmi3"
                    with open(os.path.join(DIST, f"{model}{shipped}.fmu"), "rb") as b:
                        assert a.read() == b.read(), d
                with open(os.path.join(d, "ReadMe.md")) as f:
                    assert f"FMI {fmi} co-simulation FMU" in f.read()
    from fmpy.util import read_ref_opt_file

    opts = read_ref_opt_file(os.path.join(folder(bundle, "QuadrotorPlant"), "QuadrotorPlant_ref.opt"))
    assert (opts["StepSize"], opts["StartTime"], opts["StopTime"]) == (0.01, 0.0, 3.0)


def test_the_fmi3_references_are_the_fmi2_ones_without_the_array_elements(bundle):
    for model in MODELS:
        with open(os.path.join(folder(bundle, model), f"{model}_ref.csv")) as f:
            v2 = [line.rstrip("\n").split(",") for line in f]
        with open(os.path.join(folder(bundle, model, fmi="3.0"), f"{model}_ref.csv")) as f:
            v3 = [line.rstrip("\n").split(",") for line in f]
        keep = [i for i, n in enumerate(v2[0]) if not n.endswith("]")]
        assert [[row[i] for i in keep] for row in v2] == v3
        if model == "MixingAdaptiveController":
            assert "beta_pitch[1]" in v2[0] and len(keep) < len(v2[0])


def run_fmpy(d, model, out):
    from fmpy import simulate_fmu
    from fmpy.util import read_csv, read_ref_opt_file, write_csv

    opts = read_ref_opt_file(os.path.join(d, f"{model}_ref.opt"))
    result = simulate_fmu(os.path.join(d, f"{model}.fmu"), input=read_csv(os.path.join(d, f"{model}_in.csv")),
                          output_interval=opts["StepSize"], stop_time=opts["StopTime"])
    # fmpy writes an FMI 3.0 array as one cell of space-separated numbers: only scalars go to the CSV.
    write_csv(out, result, columns=[n for n in result.dtype.names[1:] if result.dtype[n].shape == ()])
    return result


def checker(result, reference):
    return subprocess.run([sys.executable, "-m", "cosim", "crosscheck", str(result), "--reference", reference],
                          capture_output=True, text=True)


@pytest.mark.parametrize("fmi", FMI)
@pytest.mark.parametrize("model", MODELS)
def test_fmpy_through_the_bundle_passes_and_matches_the_reference(bundle, model, fmi, tmp_path):
    d = folder(bundle, model, fmi=fmi)
    result = run_fmpy(d, model, tmp_path / "fmpy.csv")
    p = checker(tmp_path / "fmpy.csv", d)
    assert p.returncode == 0 and "passed" in p.stdout, p.stdout + p.stderr
    # The same samples to round-off: fmpy interpolates the inputs linearly between the rows,
    # which at a row's own time gives its value only to the last bit (u0 + 1.0*(u1 - u0)).
    ref = np.genfromtxt(os.path.join(d, f"{model}_ref.csv"), delimiter=",", names=True, deletechars="")
    assert len(ref) == len(result) and np.array_equal(result["time"], ref["time"])
    for name in ("x", "z", "theta", "T1") if model == "QuadrotorPlant" else ("u1", "u4", "theta_ref", "alpha_hat_pitch"):
        scale = max(np.max(np.abs(ref[name])), 1e-6)
        assert np.max(np.abs(result[name] - ref[name])) <= 1e-9 * scale, name
    # The case is not trivial: the signals move.
    moving = "z" if model == "QuadrotorPlant" else "u1"
    assert np.ptp(result[moving]) > 1e-3


@pytest.mark.parametrize("fmi", FMI)
@pytest.mark.parametrize("model", MODELS)
def test_the_native_master_through_the_bundle_passes_and_matches_fmpy(bundle, model, fmi, tmp_path):
    """The bundle's references are the native master's own results, so passing the checker
    alone would be circular: its result is also held against fmpy's, another importer's, on the
    same FMU and inputs, every Real output (what a standalone native run records) at every
    sample."""
    d = folder(bundle, model, fmi=fmi)
    out = tmp_path / "native.csv"
    from fmpy.util import read_ref_opt_file

    opts = read_ref_opt_file(os.path.join(d, f"{model}_ref.opt"))
    p = subprocess.run([NATIVE_BIN, "--fmu", os.path.join(d, f"{model}.fmu"), "--inputs", os.path.join(d, f"{model}_in.csv"),
                        "--step", repr(opts["StepSize"]), "--stop-time", repr(opts["StopTime"]), "--out", str(out)],
                       capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    p = checker(out, d)
    assert p.returncode == 0, p.stdout + p.stderr
    native = np.genfromtxt(out, delimiter=",", names=True, deletechars="")
    fmpy_result = run_fmpy(d, model, tmp_path / "fmpy.csv")
    assert len(native) == len(fmpy_result) and np.array_equal(native["time"], fmpy_result["time"])
    scalars = [n for n in fmpy_result.dtype.names[1:] if fmpy_result.dtype[n].shape == () and fmpy_result.dtype[n].kind == "f"]
    assert len(scalars) >= 4, scalars
    assert set(scalars) <= set(native.dtype.names), sorted(set(scalars) - set(native.dtype.names))
    for name in scalars:
        # fmpy's inputs are interpolated at a row's own time to the last bit (see above).
        scale = max(np.max(np.abs(fmpy_result[name])), 1e-6)
        assert np.max(np.abs(native[name] - fmpy_result[name])) <= 1e-9 * scale, name


def test_the_checker_fails_results_that_are_off(bundle, tmp_path):
    d = folder(bundle, "QuadrotorPlant")
    ref = os.path.join(d, "QuadrotorPlant_ref.csv")
    with open(ref) as f:
        header = f.readline().strip().split(",")
    data = np.loadtxt(ref, delimiter=",", skiprows=1)

    def write(name, rows, names=header):
        path = tmp_path / name
        np.savetxt(path, rows, delimiter=",", header=",".join(names), comments="", fmt="%.17g")
        return path

    z = header.index("z")
    off = data.copy()
    off[:, z] += 0.5 * np.ptp(data[:, z])  # half the signal's range above: outside the 10 % band
    p = checker(write("off.csv", off), d)
    assert p.returncode == 1 and "'z':" in p.stdout and "outside the band" in p.stdout, p.stdout
    p = checker(write("short.csv", data[: len(data) // 2]), d)
    assert p.returncode == 1 and "before the stop time 3 s" in p.stdout, p.stdout
    keep = [i for i, n in enumerate(header) if n != "theta"]
    p = checker(write("missing.csv", data[:, keep], [header[i] for i in keep]), d)
    assert p.returncode == 1 and "variable 'theta' is missing" in p.stdout, p.stdout
    # Within the band (5 % of the range) still passes: the rule is a tolerance, not equality.
    near = data.copy()
    near[:, z] += 0.05 * np.ptp(data[:, z])
    assert checker(write("near.csv", near), d).returncode == 0


def test_the_bundle_in_dist_is_what_the_writer_makes_now(bundle):
    """dist/cross-check (written by packaging/build_cross_check.sh in the test command) is
    current and deterministic: the same files, byte for byte, as a fresh write."""
    shipped = os.path.join(DIST, "cross-check")
    assert os.path.isdir(shipped), f"{shipped} is missing: run packaging/build_cross_check.sh"

    def files(root):
        return sorted(os.path.relpath(os.path.join(d, f), root) for d, _, fs in os.walk(root) for f in fs)

    assert files(shipped) == files(bundle)
    for rel in files(bundle):
        with open(os.path.join(shipped, rel), "rb") as a, open(os.path.join(bundle, rel), "rb") as b:
            assert a.read() == b.read(), rel
