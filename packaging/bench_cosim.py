"""Benchmark of the 93 s experiment at h = 1 ms under the three masters (fmpy, libcosim, native
Rust), and the share of the fmpy run spent inside our FMUs. Run by packaging/bench_cosim.sh.

The time inside the FMUs is measured by the native Rust master, whose loop makes the same FMU
calls as the fmpy master with no interpreter around them: its wall time is (an upper bound of)
the FMU work the fmpy run contains. Each master runs `repeat` times; the best time is reported."""

import argparse
import os
import subprocess
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "packaging"))

from cosim import fmpy_master, libcosim_master, ssp  # noqa: E402

SSP = os.path.join(ROOT, "dist", "PaperExperiment.ssp")
NATIVE = os.path.join(ROOT, "target", "release", "cosim-native")


def best(f, repeat):
    return min(f() for _ in range(repeat))


def native_time():
    out = subprocess.run([NATIVE, "--ssp", SSP], capture_output=True, text=True, check=True).stdout
    # "cosim-native: 93000 steps of 0.001 s in 0.401 s (232x real time)"
    return float(out.split(" in ")[1].split(" s")[0])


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
    print(f"  inside our FMUs:          {100 * nat_t / fmpy_t:5.1f} % of the fmpy run (target <= 10 %)")


if __name__ == "__main__":
    main()
