"""The win64 binaries are tested, not only built: the native Rust master, cross-compiled for
Windows, runs the paper's closed loop from the SSP on the win64 DLLs under wine, and flies what
the linux64 binaries fly, with and without the wind FMU; it also runs the cross-check bundle's
win64 folders, and their results pass the checker against the references. Also: every FMU ships both platforms, and the DLLs
import only DLLs that every Windows has (libgcc and libwinpthread are linked in, not imported)."""

import os
import shutil
import subprocess
import zipfile

import numpy as np
import pytest

from conftest import ALL_FMUS, CONTROLLER_FMU, DIST, NATIVE_BIN, PLANT_FMU, ROOT, SSP

WIND_SSP = os.path.join(DIST, "PaperExperimentWind.ssp")
# The same system on the FMI 3.0 FMUs (binaries/x86_64-windows, x86_64-linux, aarch64-linux).
SSP3 = os.path.join(DIST, "PaperExperiment-fmi3.ssp")

WINDOWS_MASTER = os.path.join(ROOT, "target", "x86_64-pc-windows-gnu", "release", "cosim-native.exe")
STUB_SOURCE = os.path.join(ROOT, "tests", "windows", "bcryptprimitives_stub.c")
# DLLs of Windows itself (and of wine). Anything else (libgcc_s_seh-1.dll, libwinpthread-1.dll,
# a Rust or MSVC runtime) would make the FMU fail to load on a machine without that library.
SYSTEM_DLLS = {"kernel32.dll", "ntdll.dll", "msvcrt.dll", "userenv.dll", "ws2_32.dll", "advapi32.dll",
               "bcryptprimitives.dll", "bcrypt.dll", "api-ms-win-core-synch-l1-2-0.dll"}


def imported_dlls(dll):
    out = subprocess.run(["x86_64-w64-mingw32-objdump", "-p", dll], capture_output=True, text=True, check=True).stdout
    return {line.split("DLL Name:")[1].strip().lower() for line in out.splitlines() if "DLL Name:" in line}


def test_every_model_is_covered():
    assert CONTROLLER_FMU in ALL_FMUS and PLANT_FMU in ALL_FMUS


@pytest.mark.parametrize("fmu", ALL_FMUS)
def test_every_fmu_ships_linux64_and_win64_and_the_dll_needs_only_system_dlls(fmu, tmp_path):
    identifier = os.path.basename(fmu)[: -len(".fmu")]
    with zipfile.ZipFile(fmu) as z:
        binaries = sorted(n for n in z.namelist() if n.startswith("binaries/"))
        assert binaries == [f"binaries/linux64/{identifier}.so", f"binaries/win64/{identifier}.dll"]
        dll = tmp_path / f"{identifier}.dll"
        dll.write_bytes(z.read(f"binaries/win64/{identifier}.dll"))
    assert dll.read_bytes()[:2] == b"MZ"
    imports = imported_dlls(str(dll))
    assert "kernel32.dll" in imports  # the parse found the import table
    assert imports <= SYSTEM_DLLS, imports - SYSTEM_DLLS
    # And it exports the FMI 2.0 co-simulation API under the standard names.
    exports = subprocess.run(["x86_64-w64-mingw32-objdump", "-p", str(dll)], capture_output=True, text=True).stdout
    for name in ("fmi2Instantiate", "fmi2DoStep", "fmi2GetReal", "fmi2SerializeFMUstate"):
        assert f"] {name}\n" in exports, name


def relative_difference(a, b):
    """max |a - b| / max |b|, signals at round-off level taken at a 1e-6 scale (as in
    test_agreement.py)."""
    return float(np.max(np.abs(a - b)) / max(np.max(np.abs(b)), 1e-6))


def read_csv(path):
    with open(path) as f:
        header = f.readline().strip().split(",")
    return header, np.loadtxt(path, delimiter=",", skiprows=1)


def windows_path(path):
    """wine's Z: drive is the Linux root."""
    return "Z:" + str(path).replace("/", "\\")


@pytest.fixture(scope="module")
def wine(tmp_path_factory):
    """A directory holding the Windows master, and a function that runs it there under wine."""
    assert os.path.isfile(WINDOWS_MASTER), f"{WINDOWS_MASTER} is missing: packaging/run_all_tests.sh builds it"
    root = tmp_path_factory.mktemp("wine")
    run_dir = root / "win"
    run_dir.mkdir()
    shutil.copy(WINDOWS_MASTER, run_dir)
    # wine 8.0 has no bcryptprimitives.dll; Rust's std imports ProcessPrng from it. The stub goes
    # beside the executable, where the loader finds it for the exe and for the FMU DLLs.
    subprocess.run(["x86_64-w64-mingw32-gcc", "-O2", "-shared", "-o", str(run_dir / "bcryptprimitives.dll"),
                    STUB_SOURCE, "-ladvapi32"], check=True)
    env = dict(os.environ, WINEPREFIX=str(root / "prefix"), WINEDEBUG="-all", WINEDLLOVERRIDES="mscoree,mshtml=")

    def run(*args):
        return subprocess.run(["wine", str(run_dir / "cosim-native.exe"), *args],
                              capture_output=True, text=True, env=env, timeout=300)

    run.dir = run_dir
    return run


def test_the_win64_binaries_fly_the_paper_closed_loop_under_wine_like_linux64(wine, tmp_path):
    run_dir = wine.dir
    win_csv = run_dir / "flight.csv"
    p = wine("--ssp", windows_path(SSP), "--out", windows_path(win_csv))
    assert p.returncode == 0, p.stdout + p.stderr
    assert "93000 steps" in p.stdout, p.stdout
    linux_csv = tmp_path / "linux.csv"
    subprocess.run([NATIVE_BIN, "--ssp", SSP, "--out", str(linux_csv)], check=True, capture_output=True)
    wh, w = read_csv(win_csv)
    lh, l = read_csv(linux_csv)
    assert wh == lh and w.shape == l.shape == (93000, len(lh))
    assert np.array_equal(w[:, 0], l[:, 0])
    # Not bit for bit: the win64 DLLs call mingw's msvcrt libm (sin, cos, exp, ...), which rounds
    # some results differently from glibc's. Those last-bit differences grow a little through
    # the closed loop; 1e-6 of each signal's scale bounds them with a wide margin (measured:
    # 2e-8, on the yaw rate at its 1e-6 floor).
    for i, name in enumerate(lh[1:], start=1):
        assert relative_difference(w[:, i], l[:, i]) <= 1e-6, (name, relative_difference(w[:, i], l[:, i]))
    # The same flight: the square was flown (the comparison is not of constants).
    x = lh.index("x")
    assert np.ptp(w[:, x]) > 0.9


@pytest.mark.parametrize("model", ["QuadrotorPlant", "MixingAdaptiveController"])
def test_the_win64_folders_of_the_cross_check_bundle_pass_under_wine(wine, model, tmp_path):
    from cosim import crosscheck
    from fmpy.util import read_ref_opt_file

    d = os.path.join(DIST, "cross-check", "fmus", "2.0", "cs", "win64", "mixing-adaptive", "0.1.0", model)
    assert os.path.isdir(d), f"{d} is missing: packaging/build_cross_check.sh writes it"
    opts = read_ref_opt_file(os.path.join(d, f"{model}_ref.opt"))
    out = tmp_path / "win64.csv"
    p = wine("--fmu", windows_path(os.path.join(d, f"{model}.fmu")), "--inputs", windows_path(os.path.join(d, f"{model}_in.csv")),
             "--step", repr(opts["StepSize"]), "--stop-time", repr(opts["StopTime"]), "--out", windows_path(out))
    assert p.returncode == 0, p.stdout + p.stderr
    assert crosscheck.check(str(out), d) == []
    # And closer than the band: the linux64 reference to 1e-6 of each signal's scale (libm).
    rh, ref = read_csv(os.path.join(d, f"{model}_ref.csv"))
    wh, win = read_csv(out)
    assert wh == rh and win.shape == ref.shape
    for i, name in enumerate(rh[1:], start=1):
        assert relative_difference(win[:, i], ref[:, i]) <= 1e-6, name


def test_the_win64_wind_fmu_flies_the_wind_ssp_under_wine_like_linux64(wine, tmp_path):
    # 10 s of moderate turbulence: the seeded noise is portable (ChaCha), the rest is libm.
    win_csv = tmp_path / "wind_win64.csv"
    p = wine("--ssp", windows_path(WIND_SSP), "--stop-time", "10", "--out", windows_path(win_csv))
    assert p.returncode == 0, p.stdout + p.stderr
    linux_csv = tmp_path / "wind_linux64.csv"
    subprocess.run([NATIVE_BIN, "--ssp", WIND_SSP, "--stop-time", "10", "--out", str(linux_csv)],
                   check=True, capture_output=True)
    wh, w = read_csv(win_csv)
    lh, l = read_csv(linux_csv)
    assert wh == lh and w.shape == l.shape
    for i, name in enumerate(lh[1:], start=1):
        assert relative_difference(w[:, i], l[:, i]) <= 1e-6, (name, relative_difference(w[:, i], l[:, i]))
    # The wind blew (the comparison is not of zeros).
    assert np.std(w[:, wh.index("wind_x")]) > 1.0


def test_the_win64_master_flies_the_fmi3_ssp_on_the_x86_64_windows_binaries_like_linux(wine, tmp_path):
    assert os.path.isfile(SSP3), f"{SSP3} is missing: packaging/build_fmus.sh writes it"
    win_csv = wine.dir / "flight-fmi3.csv"
    p = wine("--ssp", windows_path(SSP3), "--out", windows_path(win_csv))
    assert p.returncode == 0, p.stdout + p.stderr
    assert "93000 steps" in p.stdout, p.stdout
    linux_csv = tmp_path / "linux-fmi3.csv"
    subprocess.run([NATIVE_BIN, "--ssp", SSP3, "--out", str(linux_csv)], check=True, capture_output=True)
    wh, w = read_csv(win_csv)
    lh, l = read_csv(linux_csv)
    assert wh == lh and w.shape == l.shape == (93000, len(lh))
    assert "beta_pitch[7]" in wh  # the elements of the 3.0 arrays, recorded
    assert np.array_equal(w[:, 0], l[:, 0])
    # The tolerance of the 2.0 flight above, for the same reason (mingw's msvcrt libm); measured:
    # 2.2e-8, on the yaw rate at its 1e-6 floor, 14 of the 46 outputs bit for bit identical.
    for i, name in enumerate(lh[1:], start=1):
        assert relative_difference(w[:, i], l[:, i]) <= 1e-6, (name, relative_difference(w[:, i], l[:, i]))
    x = lh.index("x")
    assert np.ptp(w[:, x]) > 0.9
    # And on Windows too the 3.0 FMUs fly what the 2.0 FMUs fly, bit for bit (the same code
    # behind both APIs, the same libm): 10 s of both under wine.
    short = {}
    for label, ssp in (("fmi2", SSP), ("fmi3", SSP3)):
        out = wine.dir / f"short-{label}.csv"
        p = wine("--ssp", windows_path(ssp), "--stop-time", "10", "--out", windows_path(out))
        assert p.returncode == 0, p.stdout + p.stderr
        with open(out) as f:
            short[label] = f.read()
    assert short["fmi3"] == short["fmi2"]
