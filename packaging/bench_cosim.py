"""Benchmark of the 93 s experiment at h = 1 ms under the three masters (fmpy, libcosim, native
Rust), and the share of the fmpy run spent inside our FMUs. Run by packaging/bench_cosim.sh.

The share of the fmpy run spent inside our FMUs is measured with `perf record` (Debian's
linux-perf) on a process running the fmpy master: the samples in the two FMU libraries (plus
libm, which they call for sin/cos/exp; an upper bound) over all samples of the process. As a
second, cruder bound: the native Rust master's time (the same FMU calls with no interpreter
around them, but with the importer's own overhead) over the fmpy time. Each master runs `repeat`
times; the best time is reported."""

import argparse
import os
import subprocess
import sys
import time

from cosim import fmpy_master, libcosim_master, ssp

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

SSP = os.path.join(ROOT, "dist", "PaperExperiment.ssp")
NATIVE = os.path.join(ROOT, "target", "release", "cosim-native")


def best(f, repeat):
    return min(f() for _ in range(repeat))


def native_time():
    out = subprocess.run([NATIVE, "--ssp", SSP], capture_output=True, text=True, check=True).stdout
    # "cosim-native: 93000 steps of 0.001 s in 0.401 s (232x real time)"
    return float(out.split(" in ")[1].split(" s")[0])


FMPY_RUN = (
    "from cosim import ssp, fmpy_master; "
    "fmpy_master.run(ssp.load({ssp!r}), 0.001)"
)


def perf_share():
    """Percent of the fmpy master process's samples inside our FMUs (and libm), or None."""
    import shutil
    import tempfile

    if shutil.which("perf") is None:
        return None
    data = os.path.join(tempfile.mkdtemp(), "fmpy.perf")
    code = FMPY_RUN.format(ssp=SSP)
    rec = subprocess.run(["perf", "record", "-F", "2000", "-o", data, sys.executable, "-c", code],
                         capture_output=True, text=True)
    if rec.returncode != 0:
        return None
    rep = subprocess.run(["perf", "report", "-i", data, "--sort", "dso", "--stdio"], capture_output=True, text=True)
    share = {}
    for line in rep.stdout.splitlines():
        parts = line.split()
        if len(parts) == 2 and parts[0].endswith("%"):
            share[parts[1]] = float(parts[0][:-1])
    fmus = share.get("MixingAdaptiveController.so", 0.0) + share.get("QuadrotorPlant.so", 0.0)
    return fmus, fmus + share.get("libm.so.6", 0.0)


def main():
    p = argparse.ArgumentParser(description=__doc__)
    p.add_argument("--repeat", type=int, default=3)
    args = p.parse_args()
    system = ssp.load(SSP)
    fmpy_t = best(lambda: fmpy_master.run(system, 0.001).wall_time, args.repeat)
    lib_t = best(lambda: libcosim_master.run(SSP, 0.001, 93.0).wall_time, args.repeat)
    nat_t = best(native_time, args.repeat)
    print("93 s experiment, h = 1 ms, best of", args.repeat)
    print(f"  fmpy master (FMU2Slave):  {fmpy_t:6.3f} s   (target <= 3 s)")
    print(f"  libcosim (SSP as is):     {lib_t:6.3f} s")
    print(f"  native Rust (fmi crate):  {nat_t:6.3f} s   (target <= 0.5 s)")
    measured = perf_share()
    if measured is None:
        print("  inside our FMUs (perf):   not measured (install Debian's linux-perf)")
    else:
        print(f"  inside our FMUs (perf):   {measured[0]:5.1f} % of the fmpy process's samples, "
              f"{measured[1]:.1f} % with libm (target <= 10 %)")
    print(f"  native time / fmpy time:  {100 * nat_t / fmpy_t:5.1f} % (cruder upper bound: includes the importer's overhead)")


if __name__ == "__main__":
    main()
