"""Hostile and careless archives against every reader of this project's files: entries that leave
the extraction directory, links, entries that inflate beyond the limits, temp directories left
behind (also after an error or Ctrl-C), and two FMUs with the same file name."""

import os
import signal
import subprocess
import sys
import time
import zipfile

import numpy as np
import pytest

from conftest import NATIVE_BIN, PLANT_FMU, ROOT, SSP

PYTHON = os.path.join(ROOT, ".venv", "bin", "python")
ENV = dict(os.environ)
ENTRY_LIMIT = 256 * 1024 * 1024  # the documented limit of one inflated entry, bytes


def cosim_run(*args, env=None, **kw):
    return subprocess.run([PYTHON, "-m", "cosim", "run", *args], cwd=ROOT, env=env or ENV, capture_output=True,
                          text=True, **kw)


def native(*args, env=None):
    return subprocess.run([NATIVE_BIN, *args], capture_output=True, text=True, env=env)


def rewrite_zip(src, dst, replace=None, extra=()):
    """A copy of the zip `src` with some entries replaced ({name: bytes or a path to copy from})
    and `extra` entries (name, bytes[, ZipInfo edit]) added."""
    replace = replace or {}
    with zipfile.ZipFile(src) as zin, zipfile.ZipFile(dst, "w", zipfile.ZIP_DEFLATED) as zout:
        for item in zin.infolist():
            if item.filename in replace:
                new = replace[item.filename]
                if isinstance(new, bytes):
                    zout.writestr(item.filename, new)
                else:
                    zout.write(new, item.filename)
            else:
                zout.writestr(item, zin.read(item.filename))
        for name, data, *edit in extra:
            info = zipfile.ZipInfo(name)
            info.compress_type = zipfile.ZIP_DEFLATED
            if edit:
                edit[0](info)
            zout.writestr(info, data)
    return str(dst)


def as_symlink(info):
    info.create_system = 3  # unix
    info.external_attr = (0o120777 << 16)


def escaping(landing):
    """An entry name that climbs out of any extraction directory, down to `landing`."""
    return "../" * 40 + str(landing).lstrip("/") + "/pwned"


def run_master(master, ssp_path, tmp_path, *extra):
    if master == "native":
        p = native("--ssp", ssp_path, "--stop-time", "0.01", *extra)
        return p, p.stderr.strip().splitlines()
    p = cosim_run("--master", master, "--ssp", ssp_path, "--stop-time", "0.01", "--no-plots",
                  "--out", str(tmp_path / "out"), *extra)
    return p, [line for line in p.stderr.splitlines() if "error:" in line]


def assert_refused(p, errors, *needles):
    assert p.returncode == 2, (p.returncode, p.stdout, p.stderr)
    assert "Traceback" not in p.stderr and "panicked" not in p.stderr, p.stderr
    assert len(errors) == 1, p.stderr
    for n in needles:
        assert n in errors[0], (n, p.stderr)


# --- Entries that leave the archive (zip slip), absolute paths and links. ---

@pytest.mark.parametrize("master", ["libcosim", "fmpy", "native"])
@pytest.mark.parametrize("where", ["in the SSP", "in an FMU inside it"])
def test_an_entry_that_climbs_out_is_refused_and_nothing_is_written_outside(master, where, tmp_path):
    landing = tmp_path / "landing"
    landing.mkdir()
    name = escaping(landing)
    if where == "in the SSP":
        evil = rewrite_zip(SSP, tmp_path / "evil.ssp", extra=[(name, b"echo pwned\n")])
    else:
        fmu = rewrite_zip(PLANT_FMU, tmp_path / "QuadrotorPlant.fmu", extra=[(name, b"echo pwned\n")])
        evil = rewrite_zip(SSP, tmp_path / "evil.ssp", replace={"resources/QuadrotorPlant.fmu": fmu})
    p, errors = run_master(master, evil, tmp_path)
    assert not (landing / "pwned").exists(), f"{master} wrote outside its directory"
    assert os.listdir(landing) == []
    assert_refused(p, errors, f"entry '{name}'", "leaves")


@pytest.mark.parametrize("master", ["libcosim", "fmpy", "native"])
@pytest.mark.parametrize("kind", ["absolute", "symlink"])
def test_absolute_entries_and_links_are_refused(master, kind, tmp_path):
    if kind == "absolute":
        name, extra, needle = "/tmp/absolute-entry", (), "leaves"
        extra = [(name, b"x")]
    else:
        name, needle = "resources/link", "link"
        extra = [(name, b"/etc/passwd", as_symlink)]
    evil = rewrite_zip(SSP, tmp_path / "evil.ssp", extra=extra)
    p, errors = run_master(master, evil, tmp_path)
    assert_refused(p, errors, f"entry '{name}'", needle)


# --- Entries that inflate beyond the limit; memory stays bounded below it. ---

def zeros_entry(dst, name, size):
    """A deflated entry of `size` zero bytes, written in chunks (the test itself stays small)."""
    with zipfile.ZipFile(dst, "a", zipfile.ZIP_DEFLATED, compresslevel=1) as z:
        with z.open(name, "w", force_zip64=True) as f:
            chunk = bytes(1 << 20)
            for _ in range(size >> 20):
                f.write(chunk)


def ssp_with_a_bomb(tmp_path):
    """The packaged SSP whose plant FMU entry inflates to 16 MiB beyond the entry limit."""
    path = tmp_path / "bomb.ssp"
    with zipfile.ZipFile(SSP) as zin, zipfile.ZipFile(path, "w", zipfile.ZIP_DEFLATED) as zout:
        for item in zin.infolist():
            if item.filename != "resources/QuadrotorPlant.fmu":
                zout.writestr(item, zin.read(item.filename))
    zeros_entry(path, "resources/QuadrotorPlant.fmu", ENTRY_LIMIT + (16 << 20))
    assert zipfile.ZipFile(path).getinfo("resources/QuadrotorPlant.fmu").compress_size < 2_000_000
    return str(path)


@pytest.mark.parametrize("master", ["libcosim", "fmpy", "native", "native --describe"])
def test_an_entry_beyond_the_limit_is_refused_naming_it_and_the_limit(master, tmp_path):
    bomb = ssp_with_a_bomb(tmp_path)
    if master == "native --describe":
        p = native("--describe", "--ssp", bomb)
        errors = p.stderr.strip().splitlines()
    else:
        p, errors = run_master(master, bomb, tmp_path)
    assert_refused(p, errors, "entry 'resources/QuadrotorPlant.fmu'", f"the limit of {ENTRY_LIMIT} bytes")


def lie_about_size(path, name, declared):
    """Rewrites the uncompressed size of entry `name` in its local header and in the central
    directory: a header that claims far less than the entry inflates to."""
    data = bytearray(open(path, "rb").read())
    with zipfile.ZipFile(path) as z:
        info = z.getinfo(name)
    assert info.file_size < 0xFFFFFFFF and info.header_offset < 0xFFFFFFFF, "no zip64 here"
    local = info.header_offset
    assert data[local:local + 4] == b"PK\x03\x04"
    data[local + 22:local + 26] = declared.to_bytes(4, "little")
    central = len(data)
    while True:
        central = data.rindex(b"PK\x01\x02", 0, central)
        if data[central + 46:central + 46 + len(name)] == name.encode():
            break
    data[central + 24:central + 28] = declared.to_bytes(4, "little")
    open(path, "wb").write(bytes(data))


@pytest.mark.parametrize("master", ["fmpy", "native"])
def test_an_entry_that_inflates_beyond_its_header_is_refused(master, tmp_path):
    path = tmp_path / "liar.ssp"
    # The SSD names it as the plant's FMU, so every master has to read it.
    ssd = zipfile.ZipFile(SSP).read("SystemStructure.ssd").replace(b"resources/QuadrotorPlant.fmu", b"resources/liar.bin")
    rewrite_zip(SSP, path, replace={"SystemStructure.ssd": ssd})
    with zipfile.ZipFile(path, "a", zipfile.ZIP_DEFLATED, compresslevel=1) as z, z.open("resources/liar.bin", "w") as f:
        for _ in range((ENTRY_LIMIT >> 20) + 16):
            f.write(bytes(1 << 20))
    lie_about_size(path, "resources/liar.bin", 1000)
    p, errors = run_master(master, str(path), tmp_path)
    assert_refused(p, errors, "entry 'resources/liar.bin'")


def padded_plant(tmp_path, pad):
    """The plant FMU with `pad` MiB of stored (uncompressed) bytes in it: a valid FMU, and a big
    SSP entry that deflates to almost nothing."""
    fmu = tmp_path / "QuadrotorPlant.fmu"
    with zipfile.ZipFile(PLANT_FMU) as zin, zipfile.ZipFile(fmu, "w", zipfile.ZIP_DEFLATED) as zout:
        for item in zin.infolist():
            zout.writestr(item, zin.read(item.filename))
        with zout.open(zipfile.ZipInfo("resources/padding.bin"), "w") as f:
            for _ in range(pad):
                f.write(bytes(1 << 20))
    z = zipfile.ZipFile(fmu)
    assert z.getinfo("resources/padding.bin").compress_type == zipfile.ZIP_STORED
    return rewrite_zip(SSP, tmp_path / "padded.ssp", replace={"resources/QuadrotorPlant.fmu": str(fmu)})


PAD_MIB = 96


def test_the_python_reader_streams_entries_to_disk(tmp_path):
    padded = padded_plant(tmp_path, PAD_MIB)
    code = ("import resource, sys\n"
            "from cosim import fmpy_master, ssp\n"
            "before = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss\n"
            "with ssp.load(sys.argv[1]) as system:\n"
            "    fmpy_master.run(system, 0.001, 0.01)\n"
            "print(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss - before)\n")
    p = subprocess.run([PYTHON, "-c", code, padded], env=ENV, capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    grown_mib = int(p.stdout.strip().splitlines()[-1]) / 1024
    assert grown_mib < PAD_MIB / 2, f"peak memory grew by {grown_mib:.0f} MiB for a {PAD_MIB} MiB entry"


def test_the_native_reader_streams_entries_to_disk(tmp_path):
    padded = padded_plant(tmp_path, PAD_MIB)
    code = ("import resource, subprocess, sys\n"
            "p = subprocess.run(sys.argv[1:])\n"
            "print(p.returncode, resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss)\n")
    p = subprocess.run([PYTHON, "-c", code, NATIVE_BIN, "--ssp", padded, "--stop-time", "0.01"], capture_output=True,
                       text=True)
    status, peak = p.stdout.strip().splitlines()[-1].split()
    assert status == "0", p.stderr
    peak_mib = int(peak) / 1024
    assert peak_mib < PAD_MIB / 2, f"cosim-native peaked at {peak_mib:.0f} MiB for a {PAD_MIB} MiB entry"


# --- Temp directories are removed: after a run, an error, and Ctrl-C. ---

def tmp_env(tmp_path):
    tmp = tmp_path / "tmp"
    tmp.mkdir()
    return tmp, dict(ENV, TMPDIR=str(tmp))


@pytest.mark.parametrize("master", ["fmpy", "libcosim", "native"])
@pytest.mark.parametrize("outcome", ["ok", "refused parameter"])
def test_no_temp_directory_is_left_after_a_run_or_an_error(master, outcome, tmp_path):
    tmp, env = tmp_env(tmp_path)
    # A parameter the plant refuses, once the FMUs are extracted (libcosim refuses any override).
    extra = ["--set", "plant.Jx=-1"] if outcome != "ok" else []
    if master == "native":
        p = native("--ssp", SSP, "--stop-time", "0.05", *extra, env=env)
    else:
        p = cosim_run("--master", master, "--stop-time", "0.05", "--no-plots", "--out", str(tmp_path / "out"),
                      *extra, env=env)
    assert p.returncode == (0 if outcome == "ok" else 2), p.stderr
    assert os.listdir(tmp) == []


def _interrupt_when_extracted(args, tmp, env):
    p = subprocess.Popen(args, cwd=ROOT, env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    deadline = time.monotonic() + 60
    while not os.listdir(tmp) and time.monotonic() < deadline and p.poll() is None:
        time.sleep(0.01)
    assert p.poll() is None, "the run ended before it could be interrupted"
    time.sleep(1.0)  # well into the run: FMUs extracted and loaded
    p.send_signal(signal.SIGINT)
    out, err = p.communicate(timeout=60)
    return p.returncode, err


@pytest.mark.parametrize("master", ["fmpy", "native"])
def test_no_temp_directory_is_left_after_ctrl_c(master, tmp_path):
    tmp, env = tmp_env(tmp_path)
    if master == "native":
        args = [NATIVE_BIN, "--ssp", SSP, "--stop-time", "5000", "--record", "x", "--format", "binary",
                "--out", str(tmp_path / "run.bin")]
    else:
        args = [PYTHON, "-m", "cosim", "run", "--stop-time", "93", "--no-plots", "--out", str(tmp_path / "out")]
    status, err = _interrupt_when_extracted(args, tmp, env)
    assert status == 130, (status, err)
    assert "interrupted" in err and "Traceback" not in err, err
    assert os.listdir(tmp) == []


def test_a_sweep_flight_leaves_only_the_cache(tmp_path):
    tmp, env = tmp_env(tmp_path)
    code = ("import sys\n"
            "from cosim import flight, sweep, sweep_spec as sp\n"
            "ssp, native = sys.argv[1], sys.argv[2]\n"
            "data = open(ssp, 'rb').read(); exe = open(native, 'rb').read()\n"
            "for master in ('fmpy', 'native'):\n"
            "    base = sweep.describe_base(ssp, master, 0.001, 0.05)\n"
            "    row = flight.run_flight(base, data, exe, sp.sha256(exe))\n"
            "    assert row['status'] == 'ok', row['error']\n")
    p = subprocess.run([PYTHON, "-c", code, SSP, NATIVE_BIN], env=env, capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    assert os.listdir(tmp) == [f"cosim-sweep-cache-{os.getuid()}"]


# --- Two FMUs with one file name, in different folders. ---

def same_file_names(tmp_path):
    from conftest import CONTROLLER_FMU

    path = tmp_path / "same_names.ssp"
    with zipfile.ZipFile(SSP) as zin, zipfile.ZipFile(path, "w", zipfile.ZIP_DEFLATED) as zout:
        ssd = zin.read("SystemStructure.ssd").decode()
        ssd = ssd.replace('source="resources/MixingAdaptiveController.fmu"', 'source="resources/controller/model.fmu"')
        ssd = ssd.replace('source="resources/QuadrotorPlant.fmu"', 'source="resources/plant/model.fmu"')
        zout.writestr("SystemStructure.ssd", ssd)
        zout.write(CONTROLLER_FMU, "resources/controller/model.fmu")
        zout.write(PLANT_FMU, "resources/plant/model.fmu")
    return str(path)


def test_two_fmus_with_one_file_name_each_run_as_their_component(tmp_path):
    from cosim import fmpy_master, ssp

    path = same_file_names(tmp_path)
    with ssp.load(path) as a, ssp.load(SSP) as b:
        ours, packaged = fmpy_master.run(a, 0.001, 0.5), fmpy_master.run(b, 0.001, 0.5)
    assert ours.columns == packaged.columns and np.array_equal(ours.data, packaged.data)
    out = tmp_path / "native.csv"
    p = native("--ssp", path, "--stop-time", "0.5", "--out", str(out))
    assert p.returncode == 0, p.stderr
    assert np.array_equal(np.loadtxt(out, delimiter=",", skiprows=1), packaged.data)
    p = cosim_run("--master", "libcosim", "--ssp", path, "--stop-time", "0.5", "--no-plots", "--out", str(tmp_path / "lc"))
    assert p.returncode == 0, p.stderr


def test_component_names_that_are_not_plain_file_names_are_refused(tmp_path):
    from conftest import make_ssp

    path = make_ssp(tmp_path / "slash.ssp", lambda ssd: ssd.replace('name="plant"', 'name="../plant"').replace(
        'endElement="plant"', 'endElement="../plant"').replace('startElement="plant"', 'startElement="../plant"'))
    for master in ("fmpy", "native"):
        p, errors = run_master(master, path, tmp_path)
        assert_refused(p, errors, "component name '../plant' is not a plain file name")


def test_an_fmu_without_its_binary_is_a_one_line_error(tmp_path):
    from conftest import CONTROLLER_FMU

    bare = tmp_path / "NoBinary.fmu"
    with zipfile.ZipFile(CONTROLLER_FMU) as zin, zipfile.ZipFile(bare, "w", zipfile.ZIP_DEFLATED) as zout:
        for item in zin.infolist():
            if not item.filename.startswith("binaries/"):
                zout.writestr(item, zin.read(item.filename))
    p = cosim_run("--controller-fmu", str(bare), "--stop-time", "0.01", "--no-plots", "--out", str(tmp_path / "out"))
    errors = [line for line in p.stderr.splitlines() if "error:" in line]
    assert_refused(p, errors, str(bare), "binary")


def _hostile(case, tmp_path):
    import warnings

    path = tmp_path / f"{case.replace(' ', '_')}.ssp"
    if case == "climbs out":
        return rewrite_zip(SSP, path, extra=[("resources/../../x", b"x")])
    if case == "absolute":
        return rewrite_zip(SSP, path, extra=[("/x", b"x")])
    if case == "backslash":
        return rewrite_zip(SSP, path, extra=[("..\\x", b"x")])
    if case == "link":
        return rewrite_zip(SSP, path, extra=[("resources/l", b"/etc/passwd", as_symlink)])
    if case == "twice":
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            return rewrite_zip(SSP, path, extra=[("SystemStructure.ssd", b"<x/>")])
    return ssp_with_a_bomb(tmp_path)


@pytest.mark.parametrize("case", ["climbs out", "absolute", "backslash", "link", "twice", "too big"])
def test_the_two_readers_refuse_alike_in_the_same_words(case, tmp_path):
    from cosim import UserError, ssp

    path = _hostile(case, tmp_path)
    with pytest.raises(UserError) as e:
        ssp.describe(path)
    p = native("--describe", "--ssp", path)
    assert p.returncode == 2, p.stderr
    assert p.stderr.strip() == f"cosim-native: error: {e.value}"
    assert str(e.value).startswith(f"{path}: entry '")
