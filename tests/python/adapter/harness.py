"""Running mac-adapter as a child process for the independent-peer tests: the binary (built by
cargo if needed: debug profile, as `cargo test` leaves it; or MAC_ADAPTER_BIN), and the fixtures.
Not a conftest.py: tests/python's test modules import their own `conftest` by name."""

import os
import re
import signal
import socket
import subprocess

import pytest

SIGTERM = signal.SIGTERM


def free_port():
    s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    s.bind(("127.0.0.1", 0))
    port = s.getsockname()[1]
    s.close()
    return port


class Child:
    """An adapter binary run as a child process on one configuration file: its exit, its
    signals, and the counters of the run report it prints."""

    def __init__(self, binary, config):
        self.name = os.path.basename(binary)
        self.proc = subprocess.Popen([binary, config], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        self.out = self.err = None

    def exited(self):
        return self.proc.poll() is not None

    def signal(self, sig=SIGTERM):
        if not self.exited():
            self.proc.send_signal(sig)

    def finish(self, sig=SIGTERM, timeout=20):
        """Stops the adapter (if still running) and returns its exit code."""
        self.signal(sig)
        try:
            self.out, self.err = self.proc.communicate(timeout=timeout)
        except subprocess.TimeoutExpired:
            self.proc.kill()
            self.out, self.err = self.proc.communicate()
            pytest.fail(f"{self.name} did not stop: {self.err}")
        return self.proc.returncode

    def count(self, name):
        """A counter of the run report, e.g. count("failsafes")."""
        m = re.search(rf"\b{name} (\d+)", self.out or "")
        assert m, f"no '{name}' in the report:\n{self.out}\n{self.err}"
        return int(m.group(1))


class Adapter(Child):
    """mac-adapter as a child process, configured for one test."""

    def __init__(self, binary, tmp, port, vehicle_port, mode="lockstep", extra="", max_run_s=60.0, controller=""):
        self.log = os.path.join(tmp, "flight.csv")
        config = os.path.join(tmp, "adapter.toml")
        with open(config, "w") as f:
            f.write(
                f"""[controller]
reference = "inputs"
{controller}
[vehicle]
kind = "mavlink"
[vehicle.mavlink]
local = "127.0.0.1:{port}"
remote = "127.0.0.1:{vehicle_port}"
[loop]
mode = "{mode}"
max_run_s = {max_run_s}
[realtime]
fifo_priority = 0
lock_memory = false
[log]
path = "{self.log}"
{extra}
"""
            )
        self.port = port
        super().__init__(binary, config)

    def rows(self):
        """The flight log: header and rows of floats (every line must be whole)."""
        with open(self.log) as f:
            text = f.read()
        assert text.endswith("\n"), "torn last line in the flight log"
        lines = text.splitlines()
        header = lines[0].split(",")
        return header, [[float(x) for x in l.split(",")] for l in lines[1:]]


ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))


def cargo_binary(package, binary, override_env):
    """The debug `binary` of `package`, built by cargo if needed (a no-op when `cargo test`
    already built it); `override_env` names a variable that points at another build instead
    (e.g. an older one)."""
    if os.environ.get(override_env):
        return os.environ[override_env]
    target = os.environ.get("CARGO_TARGET_DIR", os.path.join(ROOT, "target"))
    cargo = os.environ.get("CARGO", "cargo")
    subprocess.run([cargo, "build", "-q", "-p", package, "--bin", binary], cwd=ROOT, check=True, timeout=1200)
    path = os.path.join(target, "debug", binary)
    assert os.path.exists(path), path
    return path


@pytest.fixture(scope="session")
def adapter_bin():
    return cargo_binary("mac-adapter", "mac-adapter", "MAC_ADAPTER_BIN")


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
