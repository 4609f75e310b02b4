"""One writer per results dataset: an exclusive lock (flock) on `<dataset>/.sweep.lock`, held
for a sweep's whole life, with the holder's process, host, start time and command written in
it, so that a second sweep on the same `--out` is refused naming the first. The lock is the
kernel's: it goes with the process however that ends, and a stale file locks nothing."""

import fcntl
import json
import os
import socket
import sys
import time

from . import UserError

NAME = ".sweep.lock"  # a leading dot: Parquet readers skip it


class DatasetLock:
    def __init__(self, path):
        self.path = path
        self.fd = None

    def __enter__(self):
        if os.path.isfile(self.path):
            raise UserError(f"{self.path} is a file; the results are a Parquet directory (dataset)")
        os.makedirs(self.path, exist_ok=True)
        fd = os.open(os.path.join(self.path, NAME), os.O_RDWR | os.O_CREAT, 0o644)
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            holder = os.read(fd, 4096).decode("utf-8", "replace")
            os.close(fd)
            raise UserError(f"{self.path} is being written by another sweep ({_describe(holder)}): "
                            "wait for it to end, or choose another --out")
        except BaseException:
            os.close(fd)
            raise
        os.ftruncate(fd, 0)
        holder = {"pid": os.getpid(), "host": socket.gethostname(), "started": time.strftime("%Y-%m-%d %H:%M:%S %Z"),
                  "command": " ".join(sys.argv)}
        os.pwrite(fd, json.dumps(holder).encode(), 0)
        self.fd = fd
        return self

    def __exit__(self, *exc):
        os.ftruncate(self.fd, 0)
        os.close(self.fd)  # releases the lock
        self.fd = None


def _describe(text):
    try:
        h = json.loads(text)
        return f"process {h['pid']} on {h['host']}, started {h['started']}: {h['command']}"
    except (ValueError, KeyError, TypeError):
        return "a sweep that is starting"
