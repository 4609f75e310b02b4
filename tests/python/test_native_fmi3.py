"""The native Rust master runs FMI 3.0 FMUs: the paper's full flight (93 s) from
dist/PaperExperiment-fmi3.ssp, whose FMUs are the FMI 3.0 packaging of the same binaries, gives
the doubles of the FMI 2.0 SSP's flight bit for bit, every recorded output; so does the flight
with the wind FMU. The 3.0 artefacts come from packaging/build_fmus.sh: without them these tests
fail (they are not optional)."""

import os
import subprocess

import numpy as np
import pytest

from conftest import DIST, NATIVE_BIN, SSP

SSP3 = os.path.join(DIST, "PaperExperiment-fmi3.ssp")
WIND_SSP = os.path.join(DIST, "PaperExperimentWind.ssp")
WIND_SSP3 = os.path.join(DIST, "PaperExperimentWind-fmi3.ssp")


def fly(ssp, out, *args):
    """The native master's flight of `ssp` as (header, raw little-endian f64 rows, summary)."""
    assert os.path.isfile(ssp), f"{ssp} is missing: packaging/build_fmus.sh writes it"
    p = subprocess.run([NATIVE_BIN, "--ssp", ssp, "--format", "binary", "--out", str(out), *args],
                       capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    data = out.read_bytes()
    end = data.index(b"\n")
    header = data[:end].decode().split(",")
    rows = np.frombuffer(data[end + 1:], dtype="<f8").reshape(-1, len(header))
    return header, rows, p.stdout


def assert_bit_for_bit(h2, r2, h3, r3):
    assert h3 == h2
    assert r3.shape == r2.shape
    for i, name in enumerate(h2):
        # The bits, not only the values (a -0.0 for a 0.0 or another NaN would count).
        same = r3[:, i].view("<u8") == r2[:, i].view("<u8")
        assert same.all(), (name, int(np.argmin(same)))


@pytest.mark.parametrize("ssp2,ssp3", [(SSP, SSP3), (WIND_SSP, WIND_SSP3)], ids=["paper", "wind"])
def test_the_fmi3_flight_equals_the_fmi2_flight_bit_for_bit(ssp2, ssp3, tmp_path):
    h2, r2, _ = fly(ssp2, tmp_path / "fmi2.bin")
    h3, r3, summary = fly(ssp3, tmp_path / "fmi3.bin")
    assert "93000 steps" in summary, summary
    assert r2.shape == (93000, len(h2))
    assert_bit_for_bit(h2, r2, h3, r3)
    # Every output of every component: the mixing weights (3.0 arrays) among them.
    assert "beta_pitch[7]" in h3 and "alpha_hat_pitch" in h3
    # The paper's flight, not a constant one: the square flown, 1/Jx identified.
    assert np.ptp(r3[:, h3.index("x")]) > 0.9
    assert abs(r3[-1, h3.index("alpha_hat_pitch")] - 1 / 0.03) < 0.05 / 0.03


def test_fmi3_overrides_of_scalars_and_array_elements_fly_as_fmi2_ones(tmp_path):
    # A Boolean, an Int32, Float64 scalars and an element of a Float64 array; the Boolean output
    # is recorded (3.0: fmi3GetBoolean).
    args = ["--stop-time", "20", "--set", "plant.Jx=0.05", "--set", "plant.inertial_coupling=true",
            "--set", "controller.k_err[4]=0.07", "--set", "controller.fixed_candidate=4",
            "--record", "x,theta,alpha_hat_pitch,beta_pitch[4],saturated"]
    h2, r2, _ = fly(SSP, tmp_path / "fmi2.bin", *args)
    h3, r3, _ = fly(SSP3, tmp_path / "fmi3.bin", *args)
    assert r2.shape == (20000, 6)
    assert_bit_for_bit(h2, r2, h3, r3)


def test_an_fmi3_fmu_refusing_a_parameter_says_why(tmp_path):
    p = subprocess.run([NATIVE_BIN, "--ssp", SSP3, "--stop-time", "1", "--set", "plant.Jx=-1"],
                       capture_output=True, text=True)
    assert p.returncode == 2
    # The FMU's message (through fmi3LogMessageCallback), as the 2.0 FMU gives it.
    assert "'plant.Jx' = -1 refused by QuadrotorPlant: fmi3SetFloat64: Jx = -1.0: must be in" in p.stderr, p.stderr


@pytest.mark.parametrize("model,inputs", [
    ("QuadrotorPlant", {"u1": 0.0286, "u2": 0.0286, "u3": 0.029, "u4": 0.0282}),
    ("MixingAdaptiveController", {"x": -0.45, "z": 0.5, "theta": 0.01, "phi_dot": -0.02}),
], ids=["plant", "controller"])
def test_one_fmi3_fmu_on_recorded_inputs_gives_the_fmi2_fmus_results(model, inputs, tmp_path):
    # --fmu, as the FMI cross-check runs an FMU: held inputs (a step and a ramp), every output.
    names = list(inputs)
    rows = [",".join(["time", *names])]
    for k in range(2001):
        t = k * 0.001
        rows.append(",".join([repr(t), *(repr(v * (1 + 0.1 * (t > 0.5)) + 0.01 * t) for v in inputs.values())]))
    table = tmp_path / "in.csv"
    table.write_text("\n".join(rows) + "\n")
    out = {}
    for version, fmu in (("2.0", f"{model}.fmu"), ("3.0", f"{model}-fmi3.fmu")):
        path = os.path.join(DIST, fmu)
        assert os.path.isfile(path), f"{path} is missing: packaging/build_fmus.sh writes it"
        csv = tmp_path / f"{version}.csv"
        p = subprocess.run([NATIVE_BIN, "--fmu", path, "--inputs", str(table), "--step", "0.001", "--stop-time", "2",
                            "--out", str(csv)], capture_output=True, text=True)
        assert p.returncode == 0, p.stderr
        out[version] = csv.read_text()
    # Each value's shortest round-trip form: equal text is equal bits.
    assert out["3.0"] == out["2.0"]
    assert len(out["3.0"].splitlines()) == 2002
