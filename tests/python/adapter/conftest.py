"""The mac-adapter binary for the independent-peer tests: built by cargo if needed (debug
profile, as `cargo test` leaves it), run on 127.0.0.1 only, every run bounded in time."""

import os
import subprocess

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))


@pytest.fixture(scope="session")
def adapter_bin():
    # MAC_ADAPTER_BIN: run the peer against another build (e.g. an older one).
    if os.environ.get("MAC_ADAPTER_BIN"):
        return os.environ["MAC_ADAPTER_BIN"]
    target = os.environ.get("CARGO_TARGET_DIR", os.path.join(ROOT, "target"))
    cargo = os.environ.get("CARGO", "cargo")
    # A no-op when `cargo test` already built it; otherwise builds the debug binary.
    subprocess.run([cargo, "build", "-q", "-p", "mac-adapter", "--bin", "mac-adapter"], cwd=ROOT, check=True, timeout=1200)
    path = os.path.join(target, "debug", "mac-adapter")
    assert os.path.exists(path), path
    return path


from harness import Adapter  # noqa: E402


@pytest.fixture
def adapter(adapter_bin, tmp_path):
    started = []

    def start(vehicle_port, port, **kw):
        a = Adapter(adapter_bin, str(tmp_path), port, vehicle_port, **kw)
        started.append(a)
        return a

    yield start
    for a in started:
        if not a.exited():
            a.proc.kill()
            a.proc.wait()
