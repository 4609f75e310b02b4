"""mac-adapter-fmu (the adapter flying a controller FMU) against the independent pymavlink
vehicle (peer.py): the packaged MixingAdaptiveController.fmu flies as mac-adapter's linked core
does, bit for bit; a foreign PD controller in C (crates/adapter-fmu/tests/foreign, compiled and
zipped here) flies a hover; its NaN, fmi2Error, fmi2Fatal and slow-step variants end in the
failsafe with the FMU's message; one that hangs, spins, segfaults, aborts or exits in its host
process (misbehave.c) ends in the open-loop descent, the cut and a disarm; an FMU without u4 is
refused before arming (exit 2, naming u4); mac-adapter refuses a file that names an FMU.

Needs dist/MixingAdaptiveController.fmu (bash packaging/build_fmus.sh --linux64) and cc."""

import os
import subprocess
import zipfile

import pytest

from harness import ROOT, Adapter, adapter_bin, cargo_binary, free_port  # noqa: F401 (fixtures)
from peer import HOVER_PWM, Vehicle

FOREIGN = os.path.join(ROOT, "crates", "adapter-fmu", "tests", "foreign")
PACKAGED = os.path.join(ROOT, "dist", "MixingAdaptiveController.fmu")
# The loop's own timing: differs from run to run.
TIMING = {"lateness_us", "compute_us", "round_trip_ms"}
FLYING, FAILSAFE = 2.0, 3.0


@pytest.fixture(scope="session")
def fmu_bin():
    return cargo_binary("mac-adapter-fmu", "mac-adapter-fmu", "MAC_ADAPTER_FMU_BIN")


def foreign_fmu(tmp, variant="", drop_u4=False):
    """pd_hover.c compiled with -D<variant> and zipped with its model description."""
    so = os.path.join(tmp, f"PdHover{variant}.so")
    flags = [f"-D{variant}"] if variant else []
    subprocess.run(["cc", "-shared", "-fPIC", "-O2", *flags, "-o", so, os.path.join(FOREIGN, "pd_hover.c"), "-lm"], check=True)
    with open(os.path.join(FOREIGN, "model_description.xml")) as f:
        xml = f.read()
    if drop_u4:
        lines = [l for l in xml.splitlines() if "<!--U4-->" not in l and 'index="24"' not in l]
        xml = "\n".join(lines).replace('index="25"', 'index="24"')
    fmu = os.path.join(tmp, f"PdHover{variant}{'-no-u4' if drop_u4 else ''}.fmu")
    with zipfile.ZipFile(fmu, "w") as z:
        z.writestr("modelDescription.xml", xml)
        z.write(so, "binaries/linux64/PdHover.so")
    return fmu


def fly(binary, tmp, controller, seconds=3.0, name="a"):
    """A lockstep flight of `seconds` (vehicle time) against a fresh pymavlink vehicle, the
    adapter stopped by SIGTERM at the end; returns the adapter and its exit code."""
    d = os.path.join(tmp, name)
    os.makedirs(d, exist_ok=True)
    port = free_port()
    v = Vehicle(port, altitude=0.45)
    a = Adapter(binary, d, port, v.port, controller=controller)
    v.lockstep(seconds, events={seconds - 0.1: lambda v: a.signal()}, stop_when=a.exited)
    rc = a.finish()
    return a, rc, v


def pd(fmu):
    # "command_delay" is given: the lockstep pymavlink link answers at once. The budget is 10 ms
    # (the machine is shared with compilers; the slow variant's 20 ms step is over it).
    return f'fmu = "{fmu}"\ncommand_delay = 0.0\nfmu_step_budget = 20.0\n[controller.parameters]\nhover = {HOVER_PWM!r}'


def test_the_packaged_fmu_flies_like_the_linked_core(adapter_bin, fmu_bin, tmp_path):
    if not os.path.exists(PACKAGED):
        pytest.fail(f"{PACKAGED} is missing: run bash packaging/build_fmus.sh --linux64")
    tmp = str(tmp_path)
    linked, rc, _ = fly(adapter_bin, tmp, "command_delay = 0.0", name="linked")
    assert rc == 0, linked.err
    fmu, rc, _ = fly(fmu_bin, tmp, f'fmu = "{PACKAGED}"\ncommand_delay = 0.0\nfmu_step_budget = 20.0', name="fmu")
    assert rc == 0, fmu.err
    assert fmu.count("failsafes") == 0
    h1, r1 = linked.rows()
    h2, r2 = fmu.rows()
    assert h1 == h2
    mode = h1.index("mode")
    f1 = [r for r in r1 if r[mode] == FLYING]
    f2 = [r for r in r2 if r[mode] == FLYING]
    n = min(len(f1), len(f2))
    assert n > 4000, (len(f1), len(f2))
    cols = [i for i, c in enumerate(h1) if c not in TIMING and c not in ("k", "t", "stale_periods", "fresh")]
    for k in range(n):
        for c in cols:
            a, b = f1[k][c], f2[k][c]
            assert a == b or (a != a and b != b), f"flight row {k}, {h1[c]}: linked {a} FMU {b}"


def test_a_foreign_pd_fmu_flies_a_hover(fmu_bin, tmp_path):
    tmp = str(tmp_path)
    a, rc, v = fly(fmu_bin, tmp, pd(foreign_fmu(tmp)))
    assert rc == 0, a.err
    assert a.count("failsafes") == 0
    # The core's (−0.5, −0.5, 0.45) z-up is NED (−0.5, +0.5, −0.45) here.
    x, y, z = v.body.p
    assert abs(x + 0.5) < 0.1 and abs(y - 0.5) < 0.1 and abs(z + 0.45) < 0.05, v.body.p


@pytest.mark.parametrize(
    "variant,message",
    [
        ("FAULT_NAN", "u1 is NaN"),
        ("FAULT_ERROR", "the altitude loop diverged (test fault)"),
        ("FAULT_FATAL", "the model is corrupted (test fault)"),
        ("FAULT_SLOW", "over the budget"),
    ],
)
def test_a_failing_fmu_ends_in_the_failsafe(fmu_bin, tmp_path, variant, message):
    tmp = str(tmp_path)
    a, rc, _ = fly(fmu_bin, tmp, pd(foreign_fmu(tmp, variant)), seconds=4.0)
    assert a.count("failsafes") == 1, a.out
    assert "controller failed: " in a.out and message in a.out, a.out
    assert message in a.err
    header, rows = a.rows()
    mode, event = header.index("mode"), header.index("event")
    assert 20.0 in [r[event] for r in rows], "no controller failsafe event in the log"
    assert sum(1 for r in rows if r[mode] == FLYING) == 4001
    assert FAILSAFE in [r[mode] for r in rows]


def test_an_fmu_without_u4_is_refused_before_arming(fmu_bin, tmp_path):
    tmp = str(tmp_path)
    port = free_port()
    a = Adapter(fmu_bin, tmp, port, free_port(), controller=pd(foreign_fmu(tmp, drop_u4=True)))
    # It exits by itself, before any signal handler is installed.
    a.out, a.err = a.proc.communicate(timeout=60)
    rc = a.proc.returncode
    assert rc == 2, (rc, a.err)
    assert "u4: the FMU has no variable u4" in a.err, a.err
    assert not os.path.exists(a.log) or os.path.getsize(a.log) == 0


def test_the_linked_core_binary_refuses_a_file_with_an_fmu(adapter_bin, tmp_path):
    tmp = str(tmp_path)
    a = Adapter(adapter_bin, tmp, free_port(), free_port(), controller=pd(foreign_fmu(tmp)))
    a.out, a.err = a.proc.communicate(timeout=60)
    assert a.proc.returncode == 2, (a.proc.returncode, a.err)
    assert "controller.fmu" in a.err and "mac-adapter-fmu" in a.err, a.err


def misbehaving_fmu(tmp, what):
    """misbehave.c (the PD controller, its doStep misbehaving from step 4000 on) with
    -DMISBEHAVE_<what>, zipped with the PD controller's model description."""
    so = os.path.join(tmp, f"PdHover-{what}.so")
    src = os.path.join(FOREIGN, "misbehave.c")
    subprocess.run(["cc", "-shared", "-fPIC", "-O2", f"-DMISBEHAVE_{what}", "-o", so, src, "-lm"], check=True)
    fmu = os.path.join(tmp, f"PdHover-{what}.fmu")
    with zipfile.ZipFile(fmu, "w") as z:
        z.write(os.path.join(FOREIGN, "model_description.xml"), "modelDescription.xml")
        z.write(so, "binaries/linux64/PdHover.so")
    return fmu


DESCENT_ENDED, CONTROLLER_FAILSAFE = 14.0, 20.0


@pytest.mark.parametrize(
    "what,message",
    [
        ("HANG", "no reply within 0.200 s"),
        ("SPIN", "of the host's CPU time without answering"),
        ("SEGV", "SIGSEGV"),
        ("ABORT", "SIGABRT"),
        ("EXIT", "exit status: 3"),
    ],
)
def test_an_fmu_that_takes_its_process_down_ends_in_the_descent_and_a_disarm(fmu_bin, tmp_path, what, message):
    """The FMU runs in mac-adapter-fmu's host process: a hang, spin, crash or exit there is the
    controller failsafe, whose open-loop descent cuts the motors and disarms the vehicle."""
    tmp = str(tmp_path)
    a, rc, v = fly(fmu_bin, tmp, pd(misbehaving_fmu(tmp, what)), seconds=6.0)
    assert rc == 0, a.err
    assert a.count("failsafes") == 1, a.out
    assert "controller failed: " in a.out and message in a.out, a.out
    header, rows = a.rows()
    mode, event = header.index("mode"), header.index("event")
    assert sum(1 for r in rows if r[mode] == FLYING) == 4001
    events = [r[event] for r in rows]
    at, cut = events.index(CONTROLLER_FAILSAFE), events.index(DESCENT_ENDED)
    # From 0.45 m: 1.02 s speeding up to 0.5 m/s, 0.39 s at it, 0.5 s margin.
    assert 0 < cut - at <= 2 * 2000, (at, cut)
    pwm = [header.index(f"pwm_sent_{i}") for i in range(1, 5)]
    assert all(rows[k][pwm[0]] > 0 and len({rows[k][i] for i in pwm}) == 1 for k in range(at, cut))
    assert all(rows[k][i] == 0.0 for k in range(cut, len(rows)) for i in pwm)
    # The cut's disarm reached the vehicle before the end of the run (the shutdown's is later).
    t_cut = rows[cut][header.index("t")]
    disarms = [t for t, p1, _ in v.arm_requests if p1 < 0.5]
    assert disarms and disarms[0] <= t_cut + 0.05, (disarms, t_cut)
    assert v.pwm == [0.0] * 4 and not v.armed
