#!/usr/bin/env python3
"""Runs the packaged FMUs and SSPs in the FMI importers a user has built, and writes the
compatibility table into README.md and docs/src/cross-check.md between their check_importers
markers (--no-write: print only).

    packaging/check_importers.py [--fmusim PATH] [--fmi-sim PATH] [--omsimulator PATH]
                                 [--fmucheck PATH] [--version-of IMPORTER=TEXT] [--dist DIR]
                                 [--keep DIR] [--timeout S] [--no-write]

Give any subset of the importers. Each one runs every `<Model>.fmu` and `<Model>-fmi3.fmu` of
dist/ that its FMI versions cover, alone for 10 s at h = 1 ms, and, if it reads SSPs, every
`<System>.ssp` and `<System>-fmi3.ssp` for the system's own stop time. A run is
- clean: the importer ends without error, its result file reaches the stop time with finite
  values, and its log holds no error;
- errors logged: the result is complete, but the log counts errors;
- failed: the importer exits with an error, times out, or its result is missing, empty, short
  of the stop time or not finite.
None of these tools is on a registry CI reaches, so this runs by hand (docs/src/fmi/importers.md
says how each was built); dist/ comes from packaging/build_fmus.sh --linux64."""

import argparse
import csv
import dataclasses
import datetime
import glob
import math
import os
import platform
import re
import shutil
import signal
import subprocess
import sys
import tempfile
import xml.etree.ElementTree as ET
import zipfile

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
README = os.path.join(ROOT, "README.md")
BOOK = os.path.join(ROOT, "docs", "src", "cross-check.md")
BEGIN = "<!-- check_importers.py writes this table: begin -->"
END = "<!-- check_importers.py: end -->"

FMU_STOP_TIME = 10.0
STEP = 0.001
# The 1/J estimates the paper's flight ends on, compared between the 2.0 and 3.0 SSPs.
ESTIMATES = ("alpha_hat_pitch", "alpha_hat_roll")

CLEAN, ERRORS, FAILED = "clean", "errors logged", "failed"


# --- the importers -------------------------------------------------------------------------------

@dataclasses.dataclass(frozen=True)
class Importer:
    """How to run one importer and how to read its log."""

    name: str
    fmi_versions: tuple  # the FMI versions of the FMUs it reads
    # (exe, fmu, result file, stop time, step) -> the command that runs one FMU alone
    fmu_command: object
    # Counts the errors a log reports: an explicit summary where the tool prints one, else the
    # error lines. Returns (count, first error message or "").
    count_errors: object
    version_args: tuple
    version_pattern: str  # the version in the output of `exe *version_args`
    # (exe, ssp, result file, stop time) -> the command that runs one SSP; None: it runs none
    ssp_command: object = None
    ssp_versions: tuple = ()
    # Whether a non-zero exit status means the run failed (the Compliance Checker's does not).
    exit_status_is_verdict: bool = True


def _first(lines):
    """The first error message, its runs of spaces made one."""
    return " ".join(lines[0].split()) if lines else ""


def fmusim_fmu(exe, fmu, out, stop, step):
    return [exe, "--interface-type", "cs", "--stop-time", f"{stop}", "--output-interval", f"{step}",
            "--log-level", "warning", "--logging-on", "--output-file", out, fmu]


def fmusim_errors(log):
    """fmusim prefixes the FMU's messages with their status, `[Error] ...`; its own failures are
    plain lines (`Failed to ...`), which come with a non-zero exit status."""
    errors = [line for line in log.splitlines() if re.match(r"\s*\[(Error|Fatal)\]", line)]
    return len(errors), _first(errors)


def fmi_sim_fmu(exe, fmu, out, stop, step):
    return [exe, "--model", fmu, "-o", out, "co-simulation", "-f", f"{stop}", "--output-interval", f"{step}"]


def fmi_sim_errors(log):
    """fmi-sim ends a failed run with `Error: ...` (and a non-zero exit status)."""
    errors = [line for line in log.splitlines() if re.match(r"\s*Error\b", line)]
    return len(errors), _first(errors)


def omsimulator_fmu(exe, fmu, out, stop, step):
    return [exe, "--mode=cs", f"--stopTime={stop}", f"--stepSize={step}", f"--resultFile={out}", fmu]


def omsimulator_ssp(exe, ssp, out, stop):
    # Its command line ignores the SSD's stop time; the step comes from the SSP's annotation.
    return [exe, f"--stopTime={stop}", f"--resultFile={out}", ssp]


def omsimulator_errors(log):
    """OMSimulator prints `error:   [...] message` lines and ends with a summary
    `info:    N errors`; the summary counts the errors it stopped printing, so it wins."""
    errors = [line for line in log.splitlines() if re.match(r"\s*error:", line)]
    summary = re.findall(r"info:\s+(\d+) errors", log)
    return (int(summary[-1]) if summary else len(errors)), _first(errors)


def fmucheck_fmu(exe, fmu, out, stop, step):
    return [exe, "-k", "cs", "-h", f"{step}", "-s", f"{stop}", "-o", out, fmu]


def fmucheck_errors(log):
    """The Compliance Checker ends with `Checker reported: ... N Error(s)`, and prints the FMU's own
    error messages as `[FMU][...][FMU status:Error] ...`; its exit status is not the verdict. The
    count is the larger of its summary and the error lines (a crash leaves no summary)."""
    errors = [line for line in log.splitlines()
              if re.search(r"\[(ERROR|FATAL)\]|\[FMU status:(Error|Fatal)\]", line)]
    summary = re.findall(r"(\d+) Error\(s\)", log)
    return max(int(summary[-1]) if summary else 0, len(errors)), _first(errors)


IMPORTERS = {
    "fmusim": Importer("fmusim", ("2.0", "3.0"), fmusim_fmu, fmusim_errors, ("--version",), r"fmusim (\S+)"),
    "fmi-sim": Importer("fmi-sim", ("2.0", "3.0"), fmi_sim_fmu, fmi_sim_errors, ("--version",), r"fmi-sim (\S+)"),
    "omsimulator": Importer("OMSimulator", ("2.0", "3.0"), omsimulator_fmu, omsimulator_errors, ("--version",),
                            r"OMSimulator (\S+)", ssp_command=omsimulator_ssp, ssp_versions=("2.0", "3.0")),
    # It reads FMI 1.0 and 2.0 only ("Error in FMU version detection" on 3.0). Without arguments
    # it prints its usage, headed by its version (a build outside Subversion calls itself "Test").
    "fmucheck": Importer("fmuCheck", ("2.0",), fmucheck_fmu, fmucheck_errors, (),
                         r"FMI compliance checker (\S+ \[FMILibrary: \S+\])", exit_status_is_verdict=False),
}


# --- a run's result file -------------------------------------------------------------------------

@dataclasses.dataclass(frozen=True)
class Result:
    rows: int
    last_time: float
    finite: bool
    last: dict  # column name -> the last row's text as the importer printed it


def _finite(cell):
    """Whether every number in a cell is finite (fmusim writes an array as space-separated values);
    text that is no number is not checked."""
    for token in cell.strip().strip('"').split():
        if token in ("true", "false"):
            continue
        try:
            if not math.isfinite(float(token)):
                return False
        except ValueError:
            pass
    return True


def read_result(path):
    """The result CSV's row count, last time and last row; None if there is no file. Every importer
    here writes the time first (OMSimulator repeats it: the first one counts)."""
    if not os.path.exists(path):
        return None
    with open(path, newline="") as f:
        reader = csv.reader(f)
        header = next(reader, None) or []
        names = [h.strip().strip('"') for h in header]
        rows, finite, last = 0, True, None
        for row in reader:
            if not row:
                continue
            rows += 1
            last = row
            finite = finite and all(_finite(c) for c in row)
    if last is None:
        return Result(0, math.nan, True, {})
    try:
        last_time = float(last[0])
    except ValueError:
        last_time = math.nan
    return Result(rows, last_time, finite, {n: v.strip() for n, v in zip(names, last)})


# --- the verdict ---------------------------------------------------------------------------------

@dataclasses.dataclass(frozen=True)
class Verdict:
    kind: str  # CLEAN, ERRORS or FAILED
    detail: str = ""


def decide(importer, exit_status, timed_out, log, result, stop_time):
    """One run's verdict from what the importer left: its exit status, its log and its result."""
    count, first_error = importer.count_errors(log)
    logged = ""
    if count > 0:
        logged = f"{count} error{'s' if count != 1 else ''}" + (f", the first: {first_error}" if first_error else "")

    def failed(reason):
        return Verdict(FAILED, f"{reason}; {logged}" if logged else reason)

    if timed_out:
        return failed("timed out")
    if importer.exit_status_is_verdict and exit_status != 0:
        return failed(f"exit status {exit_status}" + ("" if logged else f" ({last_line(log)})"))
    if result is None:
        return failed("no result file")
    if result.rows == 0:
        return failed("the result file holds no row")
    if not result.finite:
        return failed("non-finite values in the result")
    if not result.last_time >= stop_time - 1e-9:
        return failed(f"the result stops at t = {result.last_time:g} s of {stop_time:g} s")
    if count > 0:
        return Verdict(ERRORS, logged)
    return Verdict(CLEAN)


def last_line(log):
    lines = [line.strip() for line in log.splitlines() if line.strip()]
    return lines[-1] if lines else "no output"


# --- running -------------------------------------------------------------------------------------

@dataclasses.dataclass(frozen=True)
class Run:
    importer: str
    file: str  # base name in dist/
    verdict: Verdict
    result: object  # Result or None


def execute(command, cwd, timeout):
    """(exit status, timed out, stdout and stderr together). The importer runs in its own process
    group, so a timeout ends all it started."""
    env = dict(os.environ, RUST_BACKTRACE="0")
    with open(os.path.join(cwd, "log.txt"), "w+") as log:
        proc = subprocess.Popen(command, cwd=cwd, stdout=log, stderr=subprocess.STDOUT, env=env,
                                start_new_session=True)
        try:
            status, timed_out = proc.wait(timeout=timeout), False
        except subprocess.TimeoutExpired:
            os.killpg(proc.pid, signal.SIGKILL)
            status, timed_out = proc.wait(), True
        log.seek(0)
        return status, timed_out, log.read()


def ssp_stop_time(ssp):
    """The stop time of the SSD's DefaultExperiment."""
    with zipfile.ZipFile(ssp) as archive:
        root = ET.fromstring(archive.read("SystemStructure.ssd"))
    for element in root.iter():
        if element.tag.endswith("}DefaultExperiment") and "stopTime" in element.attrib:
            return float(element.attrib["stopTime"])
    sys.exit(f"check_importers.py: {ssp} has no DefaultExperiment stopTime")


def by_model_then_version(path):
    name = os.path.basename(path)
    return name.removesuffix(".fmu").removesuffix(".ssp").removesuffix("-fmi3"), fmi_version(name)


def fmi_version(path):
    return "3.0" if path.removesuffix(".fmu").removesuffix(".ssp").endswith("-fmi3") else "2.0"


def run_one(key, exe, path, work, timeout):
    importer = IMPORTERS[key]
    cwd = os.path.join(work, key, os.path.basename(path))
    os.makedirs(cwd, exist_ok=True)
    out = os.path.join(cwd, "result.csv")
    if path.endswith(".ssp"):
        stop = ssp_stop_time(path)
        command = importer.ssp_command(exe, path, out, stop)
    else:
        stop = FMU_STOP_TIME
        command = importer.fmu_command(exe, path, out, stop, STEP)
    status, timed_out, log = execute(command, cwd, timeout)
    result = read_result(out)
    verdict = decide(importer, status, timed_out, log, result, stop)
    said = f": {verdict.detail}" if verdict.detail else ""
    print(f"{importer.name:12} {os.path.basename(path):38} {verdict.kind}{said}", flush=True)
    return Run(key, os.path.basename(path), verdict, result)


def importer_version(key, exe):
    """The version the importer prints about itself."""
    importer = IMPORTERS[key]
    try:
        out = subprocess.run([exe, *importer.version_args], capture_output=True, text=True, timeout=60,
                             env=dict(os.environ, RUST_BACKTRACE="0"))
    except (OSError, subprocess.TimeoutExpired) as e:
        return f"unknown ({e})"
    match = re.search(importer.version_pattern, out.stdout + out.stderr)
    return match.group(1) if match else "unknown"


# --- the table -----------------------------------------------------------------------------------

def cell(run):
    verdict = run.verdict
    if verdict.kind == CLEAN and run.file.endswith(".ssp"):
        return f"clean, to t = {run.result.last_time:g} s"
    if not verdict.detail:
        return verdict.kind
    detail = verdict.detail
    if len(detail) > 240:
        detail = detail[:237] + "..."
    return f"{verdict.kind}: {detail.replace('|', '/').replace('`', '')}"


def estimates(result):
    """The 1/J estimates of the flight's last row, as the importer printed them."""
    if result is None:
        return None
    found = {}
    for name, text in result.last.items():
        for estimate in ESTIMATES:
            if name == estimate or name.endswith("." + estimate):
                found[estimate] = text
    return found if len(found) == len(ESTIMATES) else None


def compare_estimates(runs):
    """A sentence per importer and system: the last 1/J estimates of the 2.0 and 3.0 SSPs."""
    sentences = []
    for run in runs:
        if not run.file.endswith(".ssp") or fmi_version(run.file) != "2.0":
            continue
        twin = run.file.removesuffix(".ssp") + "-fmi3.ssp"
        other = next((r for r in runs if r.importer == run.importer and r.file == twin), None)
        if other is None:
            continue
        a, b = estimates(run.result), estimates(other.result)
        name = IMPORTERS[run.importer].name
        if a is None or b is None:
            ended = [f"`{r.file}` ends on " + ", ".join(f"{k} = {e[k]}" for k in ESTIMATES)
                     for r, e in ((run, a), (other, b)) if e is not None]
            missing = " and ".join(f"`{r.file}`" for r, e in ((run, a), (other, b)) if e is None)
            sentences.append(f"- {name}: " + "".join(s + "; " for s in ended)
                             + f"no final 1/J estimate from {missing}, nothing to compare.")
            continue
        same = "the same to the printed digits" if a == b else "**different**"
        shown = ", ".join(f"{k} = {a[k]}" + ("" if a[k] == b[k] else f" / {b[k]}") for k in ESTIMATES)
        sentences.append(f"- {name}, `{run.file}` and `{twin}` end on {shown}: {same}.")
    return sentences


# What packaging/build_fmus.sh builds the FMUs and SSPs from.
FMU_SOURCES = ("Cargo.toml", "Cargo.lock", "src", "crates", "modelDescription", "packaging/systems")


def stamp(dist, versions):
    """When, on what and with which FMUs the table was made: the FMUs are named by the newest
    commit of the sources they are built from, in the repository that holds dist/."""
    repo = os.path.dirname(os.path.abspath(dist))

    def git(*args):
        return subprocess.run(["git", "-C", repo, *args], capture_output=True, text=True).stdout.strip()

    commit = git("log", "-1", "--format=%h", "--", *FMU_SOURCES) or "unknown"
    dirty = git("status", "--porcelain", "--untracked-files=no", "--", *FMU_SOURCES)
    when = datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M UTC")
    machine = f"{platform.system()} {platform.release()} {platform.machine()}, {cpu_name()}, {os.cpu_count()} cores"
    tools = ", ".join(f"{IMPORTERS[k].name} {v}" for k, v in versions.items())
    return (f"Last run {when} by `packaging/check_importers.py`, on FMUs built from commit {commit}"
            f"{' with uncommitted changes' if dirty else ''}; {machine}; {tools}.")


def cpu_name():
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown CPU"


def book_table(runs, files, keys, versions, dist):
    by = {(r.importer, r.file): r for r in runs}
    header = "| file | " + " | ".join(f"{IMPORTERS[k].name} {versions[k]}" for k in keys) + " |"
    lines = [BEGIN, "", stamp(dist, versions), "", header, "|---" * (len(keys) + 1) + "|"]
    for f in files:
        cells = []
        for k in keys:
            run = by.get((k, f))
            cells.append(cell(run) if run else "— (" + not_run_reason(k, f) + ")")
        lines.append(f"| `{f}` | " + " | ".join(cells) + " |")
    comparison = compare_estimates(runs)
    if comparison:
        lines += ["", "The flights' final 1/J estimates, as the importer printed them:", *comparison]
    lines += ["", END]
    return "\n".join(lines)


def not_run_reason(key, file):
    importer = IMPORTERS[key]
    if file.endswith(".ssp"):
        return "runs no SSP" if not importer.ssp_versions else f"runs FMI {', '.join(importer.ssp_versions)} SSPs only"
    return f"reads FMI {', '.join(importer.fmi_versions)} only"


def readme_table(runs, files, keys, versions, dist):
    """One row per importer, one column per kind of file: the count of clean runs, and the files
    that were not."""
    groups = [("FMI 2.0 FMUs", lambda f: f.endswith(".fmu") and fmi_version(f) == "2.0"),
              ("FMI 3.0 FMUs", lambda f: f.endswith(".fmu") and fmi_version(f) == "3.0"),
              ("FMI 2.0 SSPs", lambda f: f.endswith(".ssp") and fmi_version(f) == "2.0"),
              ("FMI 3.0 SSPs", lambda f: f.endswith(".ssp") and fmi_version(f) == "3.0")]
    lines = [BEGIN, "", stamp(dist, versions), "",
             "| importer | " + " | ".join(g for g, _ in groups) + " |", "|---" * (len(groups) + 1) + "|"]
    for k in keys:
        cells = []
        for _, member in groups:
            mine = [r for r in runs if r.importer == k and member(r.file)]
            if not mine:
                cells.append("—")
                continue
            clean = [r for r in mine if r.verdict.kind == CLEAN]
            others = [f"`{r.file}` {r.verdict.kind}" for r in mine if r.verdict.kind != CLEAN]
            cells.append(f"{len(clean)} of {len(mine)} clean" + ("; " + ", ".join(others) if others else ""))
        lines.append(f"| {IMPORTERS[k].name} {versions[k]} | " + " | ".join(cells) + " |")
    lines += ["", "Per file, with what each importer says: `docs/src/cross-check.md`.", "", END]
    return "\n".join(lines)


def write_between_markers(path, text):
    with open(path) as f:
        content = f.read()
    if BEGIN not in content or END not in content:
        sys.exit(f"check_importers.py: {path} has no {BEGIN} ... {END} markers")
    head, rest = content.split(BEGIN, 1)
    tail = rest.split(END, 1)[1]
    with open(path, "w") as f:
        f.write(head + text + tail)


# --- the command line ----------------------------------------------------------------------------

def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--fmusim", metavar="PATH", help="Reference-FMUs' fmusim")
    parser.add_argument("--fmi-sim", metavar="PATH", dest="fmi_sim", help="fmi-sim (crates.io)")
    parser.add_argument("--omsimulator", metavar="PATH", help="OMSimulator's command line")
    parser.add_argument("--fmucheck", metavar="PATH", help="the FMU Compliance Checker (fmuCheck.linux64)")
    parser.add_argument("--dist", default=os.path.join(ROOT, "dist"), help="the FMUs and SSPs (default dist/)")
    parser.add_argument("--keep", metavar="DIR", help="keep each run's log and result under DIR")
    parser.add_argument("--version-of", metavar="IMPORTER=TEXT", action="append", default=[],
                        help="the version to show for an importer that does not print its own, e.g. "
                             "fmucheck='c704b98, FMIL 2.0.3' (repeatable)")
    parser.add_argument("--timeout", type=float, default=900.0, help="seconds a run may take (default 900)")
    parser.add_argument("--no-write", action="store_true", help="print the tables, write neither file")
    args = parser.parse_args(argv)

    given = {"fmusim": args.fmusim, "fmi-sim": args.fmi_sim, "omsimulator": args.omsimulator,
             "fmucheck": args.fmucheck}
    exes = {k: v for k, v in given.items() if v}
    if not exes:
        parser.error("give at least one importer (--fmusim, --fmi-sim, --omsimulator, --fmucheck)")
    for key, exe in exes.items():
        found = shutil.which(exe)
        if found is None:
            parser.error(f"{IMPORTERS[key].name}: {exe} is not an executable")
        exes[key] = os.path.abspath(found)
    fmus = sorted(glob.glob(os.path.join(args.dist, "*.fmu")), key=by_model_then_version)
    ssps = sorted(glob.glob(os.path.join(args.dist, "*.ssp")), key=by_model_then_version)
    if not fmus:
        parser.error(f"no FMU in {args.dist}: run packaging/build_fmus.sh --linux64 first")

    versions = {k: importer_version(k, exe) for k, exe in exes.items()}
    for said in args.version_of:
        key, _, text = said.partition("=")
        if key not in exes or not text:
            parser.error(f"--version-of {said}: expected IMPORTER=TEXT with IMPORTER one of {', '.join(exes)}")
        versions[key] = text
    if args.keep:
        os.makedirs(args.keep, exist_ok=True)
        runs = run_all(exes, fmus, ssps, args.keep, args.timeout)
        print(f"logs and results: {args.keep}")
    else:
        # The SSPs' results are some 100 MB each: they go when the verdicts are in.
        with tempfile.TemporaryDirectory(prefix="check-importers-") as work:
            runs = run_all(exes, fmus, ssps, work, args.timeout)
    files = [os.path.basename(p) for p in fmus + ssps]
    keys = list(exes)
    book = book_table(runs, files, keys, versions, args.dist)
    readme = readme_table(runs, files, keys, versions, args.dist)
    print("\n" + book + "\n\n" + readme)
    if not args.no_write:
        write_between_markers(BOOK, book)
        write_between_markers(README, readme)


def run_all(exes, fmus, ssps, work, timeout):
    """Every importer on every FMU and SSP it reads, one run at a time."""
    runs = []
    for key, exe in exes.items():
        importer = IMPORTERS[key]
        runs += [run_one(key, exe, path, work, timeout) for path in fmus if fmi_version(path) in importer.fmi_versions]
        runs += [run_one(key, exe, path, work, timeout) for path in ssps if fmi_version(path) in importer.ssp_versions]
    return runs


if __name__ == "__main__":
    main()
