#!/usr/bin/python3
"""Results files that tkasim did not write (issue 19 item 1): a corpus of crafted and damaged
copies of a real study file goes through `tkasim export-vtk`, `tkasim study --resume`,
`tkasim serve` (every API request the page makes) and the Python reader
(scripts/tkasim_results.py). Each must end with exit code 0, 1 or 2 and a message, never a
signal, a hang or a huge allocation; a crafted file (an object of the wrong shape, type or size)
must be refused with exit code 2 (serve: at its start, or with status 500 to a request) and a
message that names the object.

The crafted and truncated files also go through the results-file fuzz target
(tests/fuzz/results_file_fuzz.cpp, in process: readResultsFile with series) when it is given.

Bit-flipped copies (TKASIM_FLIPS, default 60, fixed seed): every tool must end cleanly on every
one; no crash is accepted (each reader reads a file first in a child process), except, under the
sanitizer build, a sanitizer's report from inside HDF5 (see sanitizer_report). The table printed
at the end counts the outcomes per tool.

Usage: crafted_results_test.py TKASIM SCRATCH_FOLDER [RESULTS_FILE_CORPUS]
"""

import collections
import json
import os
import random
import re
import resource
import shutil
import signal
import subprocess
import sys
import time
import urllib.error
import urllib.parse
import urllib.request

import h5py
import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
SCRIPTS = os.path.join(HERE, "..", "..", "scripts")
TKASIM, WORK = sys.argv[1], sys.argv[2]
FUZZ_CORPUS = sys.argv[3] if len(sys.argv) > 3 else None
SEED = 19  # the corpus is the same on every run
TIME_LIMIT_S = 120
MAX_RSS_KB = 1 << 20  # 1 GiB: far above what reading this 2-case file needs

STUDY = """name = "crafted"
label = "tilt {design.insert.tilt_deg} deg"
[activity]
duration_s = 0.3
settle_s = 0.1
end_flexion_deg = 10
[[axis]]
key = "design.insert.tilt_deg"
values = [0, 4]
"""

# Reads everything a plot script reads: every case, every series.
READER = """
import sys
sys.path.insert(0, sys.argv[1])
import tkasim_results as tr
def main():
    with tr.ResultsFile(sys.argv[2]) as rf:
        for case in rf.cases:
            for name in case.channels():
                case.values(name)
    return 0
tr.run_main(main)
"""

failures = []
hdf5_crashes = []
outcomes = collections.Counter()  # (tool, file kind, outcome) -> count


def run(args, cwd):
    """(exit code or -signal, stderr, max RSS in KiB); kills the process after TIME_LIMIT_S."""
    env = dict(os.environ, HDF5_USE_FILE_LOCKING="FALSE")
    start = time.monotonic()
    with open(os.path.join(cwd, "err.txt"), "w+") as err:
        process = subprocess.Popen(args, cwd=cwd, stdout=subprocess.DEVNULL, stderr=err, env=env)
        while True:
            pid, status, usage = os.wait4(process.pid, os.WNOHANG)
            if pid:
                break
            if time.monotonic() - start > TIME_LIMIT_S:
                process.kill()
                pid, status, usage = os.wait4(process.pid, 0)
                return "hung", "", usage.ru_maxrss
            time.sleep(0.01)
        err.seek(0)
        text = err.read()
    code = os.waitstatus_to_exitcode(status)
    return code, text, usage.ru_maxrss


# No crash is accepted from any tool. HDF5 1.10 writes two structures without checksums even in
# the 1.8 file format tkasim uses: the global heap (variable-length strings: H5HG_read copies an
# object a damaged collection no longer has) and the direct blocks of a dense group's fractal
# heap (link names: "free(): invalid pointer" inside H5Literate). A flipped bit there crashes
# HDF5 itself (12 of 100 flipped copies crashed h5py before its reader was guarded), so every
# reader reads a file first in a child process and refuses it when that child dies:
# study/store/results_guard.hpp (export-vtk, --resume; `tkasim serve` for every read) and
# read_in_child_first in scripts/tkasim_results.py.


# Under the sanitizer build (scripts/test --sanitize) a report is a failure, unless the frame
# that made it is inside HDF5 on a flipped file: that is HDF5's own overrun above, which
# AddressSanitizer reports (it checks HDF5's memcpy and free without HDF5 being instrumented)
# before it could crash; a report ends the child with exit code 1, not a signal, so the guard
# lets the reader go on and the reader reports it again (results_guard.hpp: a finding is never
# taken for a damaged file). Only this kind is listed as known.
FRAME = re.compile(r"^\s*#\d+ 0x[0-9a-f]+ in (\S+) \(([^)+]*)")
SANITIZER_FRAMES = ("__asan", "__interceptor", "__sanitizer", "__ubsan", "memcpy", "memmove",
                    "memset", "free", "malloc", "realloc", "calloc", "strlen")


def sanitizer_report(err):
    """'' without a report, else 'hdf5' when its first frame outside the runtime is in HDF5, else
    the report's first line."""
    if "ERROR: AddressSanitizer" not in err and "runtime error:" not in err:
        return ""
    for line in err.splitlines():
        match = FRAME.match(line)
        if match and not match.group(1).startswith(SANITIZER_FRAMES):
            return "hdf5" if "libhdf5" in match.group(2) else line.strip()
    return next(line for line in err.splitlines() if "ERROR:" in line or "runtime error:" in line)


def check(name, tool, outcome, expect_refusal, names):
    code, err, rss = outcome
    where = f"{name} / {tool}"
    known = False
    report = sanitizer_report(err) if code != "hung" else ""
    if report == "hdf5" and name.startswith("flipped"):
        hdf5_crashes.append(f"{where}: a sanitizer's report inside HDF5")
        known = True
    elif report:
        failures.append(f"{where}: sanitizer report: {report}\n{err[-3000:]}")
    if code == "hung":
        failures.append(f"{where}: still running after {TIME_LIMIT_S} s")
    elif code < 0 and known:
        hdf5_crashes.append(f"{where}: killed by {signal.Signals(-code).name}")
    elif code < 0:
        failures.append(f"{where}: killed by {signal.Signals(-code).name}\n{err[-2000:]}")
    elif code not in (0, 1, 2):
        failures.append(f"{where}: exit code {code}\n{err[-2000:]}")
    elif code == 2 and ("Traceback" in err or not err.strip()):
        failures.append(f"{where}: exit 2 without a clean message\n{err[-2000:]}")
    elif expect_refusal and code != 2:
        failures.append(f"{where}: a crafted file was accepted (exit {code})")
    elif expect_refusal and names and not any(n in err for n in names):
        failures.append(f"{where}: the message names none of {names}: {err.strip()[-500:]}")
    if rss > MAX_RSS_KB and known:
        hdf5_crashes.append(f"{where}: used {rss / 1024:.0f} MiB")
    elif rss > MAX_RSS_KB:
        failures.append(f"{where}: used {rss / 1024:.0f} MiB")
    outcomes[(tool, "flipped" if name.startswith("flipped") else "other",
              "hung" if code == "hung" else "signal" if code < 0 else f"exit {code}")] += 1


def get(url):
    """(HTTP status, body text) of a GET; (0, reason) when no answer came."""
    try:
        with urllib.request.urlopen(url, timeout=TIME_LIMIT_S) as answer:
            return answer.status, answer.read().decode("utf-8", errors="replace")
    except urllib.error.HTTPError as e:
        return e.code, e.read().decode("utf-8", errors="replace")
    except (urllib.error.URLError, OSError) as e:
        return 0, str(e)


def serve(path, cwd):
    """`tkasim serve` on the file, asked what the page asks: the file, the cases, and for every
    case its channels, all its series, its 3-D scene, its model and its CSV; then the
    evaluations, and SIGTERM. (exit code, text, max RSS in KiB) as run() gives them, where the
    text is stderr and every answer of status 500 (a read the server refused), and the exit
    code is 2 when a request was refused that way (or the server's own code when it refused the
    file at its start), -signal when it died, "hung" when it did not answer in time."""
    env = dict(os.environ, HDF5_USE_FILE_LOCKING="FALSE")
    start = time.monotonic()
    with open(os.path.join(cwd, "err.txt"), "w+") as err:
        process = subprocess.Popen([TKASIM, "serve", path, "--port", "0"], cwd=cwd,
                                   stdout=subprocess.PIPE, stderr=err, env=env, text=True)
        url = None
        for line in process.stdout:  # ends when the server exits
            match = re.match(r"serving (http://\S+) ", line)
            if match:
                url = match.group(1).rstrip("/")
                break
        refusals = []
        if url:
            def ask(request):
                status, body = get(url + request)
                if status == 500 or status == 0:
                    refusals.append(f"GET {request}: {status} {body}")
                return status, body
            status, body = ask("/api/file")
            status, body = ask("/api/cases")
            ids = [c["id"] for c in json.loads(body)["cases"]] if status == 200 else []
            for case in ids:
                base = "/api/cases/" + urllib.parse.quote(case, safe="")
                status, body = ask(base + "/channels")
                names = [c["name"] for c in json.loads(body)] if status == 200 else []
                if names:
                    ask(base + "/series?" + urllib.parse.urlencode(
                        [("channel", n) for n in names[:256]]))
                for what in ("/scene?frames=2", "/model", "/csv"):
                    ask(base + what)
            ask("/api/evaluations")
            os.kill(process.pid, signal.SIGTERM)  # not reaped yet (a zombie at worst): still ours
        while True:
            pid, status, usage = os.wait4(process.pid, os.WNOHANG)
            if pid:
                break
            if time.monotonic() - start > TIME_LIMIT_S:
                os.kill(process.pid, signal.SIGKILL)
                pid, status, usage = os.wait4(process.pid, 0)
                return "hung", "", usage.ru_maxrss
            time.sleep(0.01)
        process.stdout.close()
        err.seek(0)
        text = err.read()
    code = os.waitstatus_to_exitcode(status)
    if code == 0 and refusals:
        code = 2
    return code, text + "\n".join(refusals), usage.ru_maxrss


def try_all(name, path, expect_refusal=False, names=(),
            tools=("export-vtk", "resume", "serve", "python")):
    folder = os.path.dirname(path)
    if "export-vtk" in tools:
        out = os.path.join(folder, "vtk")
        shutil.rmtree(out, ignore_errors=True)
        check(name, "export-vtk", run([TKASIM, "export-vtk", path, "-o", out, "--frames", "2",
                                       "--mesh-spacing-mm", "6"], folder),
              expect_refusal, names)
    if "resume" in tools:
        copy = path + ".resume.h5"
        shutil.copyfile(path, copy)
        check(name, "study --resume", run([TKASIM, "study", os.path.join(WORK, "crafted.toml"),
                                           "-o", copy, "--resume", "--threads", "1"], folder),
              expect_refusal, names)
        os.remove(copy)
    if "serve" in tools:
        check(name, "serve", serve(path, folder), expect_refusal, names)
    if "python" in tools:
        check(name, "python reader", run(["/usr/bin/python3", "-c", READER, SCRIPTS, path],
                                         folder), expect_refusal, names)


def crafted(name, valid, edit):
    folder = os.path.join(WORK, name)
    os.makedirs(folder, exist_ok=True)
    path = os.path.join(folder, name + ".h5")
    shutil.copyfile(valid, path)
    with h5py.File(path, "r+") as f:
        edit(f)
    return path


def replace_attr(obj, name, value):
    del obj.attrs[name]
    obj.attrs[name] = value


def replace_dataset(group, name, **kwargs):
    del group[name]
    group.create_dataset(name, **kwargs)


def main():
    shutil.rmtree(WORK, ignore_errors=True)
    os.makedirs(WORK)
    with open(os.path.join(WORK, "crafted.toml"), "w") as f:
        f.write(STUDY)
    valid = os.path.join(WORK, "valid.h5")
    code, err, _ = run([TKASIM, "study", "crafted.toml", "-o", valid, "--threads", "1"], WORK)
    assert code == 0, err
    with h5py.File(valid, "r") as f:
        case = sorted(f["runs"].keys())[0]
        channels = list(f[f"runs/{case}/series"].keys())
    run_path = f"runs/{case}"
    series = f"{run_path}/series/{channels[0]}"
    cases = h5py.File(valid, "r")["cases"][()]
    str_dt = h5py.string_dtype()

    # The valid file itself passes (exit 0) through every tool.
    folder = os.path.join(WORK, "valid")
    os.makedirs(folder)
    shutil.copyfile(valid, os.path.join(folder, "valid.h5"))
    for tool, args in (("export-vtk", [TKASIM, "export-vtk", "valid.h5", "-o", "vtk",
                                       "--frames", "2", "--mesh-spacing-mm", "6"]),
                       ("python", ["/usr/bin/python3", "-c", READER, SCRIPTS, "valid.h5"])):
        code, err, _ = run(args, folder)
        if code != 0:
            failures.append(f"valid / {tool}: exit {code}: {err}")
    code, err, _ = serve("valid.h5", folder)
    if code != 0:
        failures.append(f"valid / serve: exit {code}: {err}")
    # tkasim writes HDF5's 1.8 format (superblock version 2: checksummed metadata), which h5ls
    # reads; a file in the earliest format (what tkasim wrote before) still reads and resumes.
    old = os.path.join(folder, "earliest.h5")
    subprocess.run(["h5repack", valid, old], check=True)  # default bounds: earliest
    for path, version in ((valid, 2), (old, 0)):
        with open(path, "rb") as f:
            found = f.read(9)[8]
        if found != version:
            failures.append(f"{path}: superblock version {found}, not {version}")
    for tool, args in (("h5ls", ["h5ls", "-r", "valid.h5"]),
                       ("earliest / export-vtk", [TKASIM, "export-vtk", "earliest.h5", "-o",
                                                  "vtk_old", "--frames", "2",
                                                  "--mesh-spacing-mm", "6"]),
                       ("earliest / python", ["/usr/bin/python3", "-c", READER, SCRIPTS,
                                              "earliest.h5"]),
                       ("earliest / study --resume", [TKASIM, "study",
                                                      os.path.join(WORK, "crafted.toml"), "-o",
                                                      "earliest.h5", "--resume", "--threads",
                                                      "1"])):
        code, err, _ = run(args, folder)
        if code != 0:
            failures.append(f"valid / {tool}: exit {code}: {err}")

    # Crafted objects: each must be refused by name.
    edits = {
        "format_version_4_ints": (lambda f: replace_attr(f, "format_version",
                                                         np.arange(4, dtype=np.int64)),
                                  ["format_version"]),
        "format_version_string": (lambda f: replace_attr(f, "format_version", "1"),
                                  ["format_version"]),
        "format_array": (lambda f: replace_attr(f, "format", np.array(
            ["tkasim-results"] * 3, dtype=str_dt)), ["format"]),
        "kind_integer": (lambda f: replace_attr(f, "kind", np.int64(3)), ["kind"]),
        "cases_2d": (lambda f: replace_dataset(f, "cases", data=np.stack([cases, cases])),
                     ["/cases"]),
        "cases_floats": (lambda f: replace_dataset(f, "cases", data=np.zeros(5)), ["/cases"]),
        "cases_id_float": (lambda f: replace_dataset(f, "cases", data=np.zeros(
            2, dtype=[("index", "i4"), ("id", "f8")])), ["/cases", "id"]),
        "provenance_2d_text": (lambda f: replace_dataset(
            f["provenance"], "input_toml", data=np.array([["a", "b"]], dtype=object),
            dtype=str_dt), ["input_toml"]),
        "model_toml_integer": (lambda f: replace_dataset(f[run_path], "model_toml",
                                                         data=np.int64(7)), ["model_toml"]),
        "complete_array": (lambda f: replace_attr(f[run_path], "complete",
                                                  np.ones(3, dtype=np.int64)), ["complete"]),
        "wall_time_string": (lambda f: replace_attr(f[run_path], "wall_time_s", "fast"),
                             ["wall_time_s"]),
        "series_2d": (lambda f: replace_dataset(f[f"{run_path}/series"], channels[0],
                                                data=np.zeros((3, 4))), [channels[0]]),
        "series_integers": (lambda f: replace_dataset(f[f"{run_path}/series"], channels[0],
                                                      data=np.arange(10)), [channels[0]]),
        "series_oversized": (lambda f: replace_dataset(
            f[f"{run_path}/series"], channels[0], shape=(250_000_000,), dtype="f8",
            chunks=(16384,), compression="gzip"), [channels[0]]),
        "series_short": (lambda f: replace_dataset(f[f"{run_path}/series"], channels[-1],
                                                   data=np.zeros(3)), [channels[-1], "samples"]),
        "unit_array": (lambda f: replace_attr(f[series], "unit",
                                              np.array(["m", "s"], dtype=str_dt)), ["unit"]),
    }
    for name, (edit, names) in edits.items():
        path = crafted(name, valid, edit)
        # study --resume reads /cases and the run groups' attributes and texts, not the series;
        # the Python reader reads no provenance and no model text
        tools = ["export-vtk", "resume", "serve", "python"]
        if name.startswith(("series", "unit")):
            tools.remove("resume")
        if name.startswith(("provenance", "model_toml")):
            tools.remove("python")
        try_all(name, path, expect_refusal=True, names=names, tools=tools)

    data = open(valid, "rb").read()
    rng = random.Random(SEED)
    crafted_files = [os.path.join(WORK, n, n + ".h5") for n in edits] + [valid]
    # Truncated copies: every tool ends cleanly.
    for share in (0.02, 0.3, 0.6, 0.95, 0.999):
        name = f"truncated_{share}"
        folder = os.path.join(WORK, name)
        os.makedirs(folder)
        path = os.path.join(folder, name + ".h5")
        with open(path, "wb") as f:
            f.write(data[:int(len(data) * share)])
        try_all(name, path)
        crafted_files.append(path)
    if FUZZ_CORPUS:
        code, err, _ = run([FUZZ_CORPUS] + crafted_files, WORK)
        if code != 0:
            failures.append(f"results_file fuzz target on the crafted files: exit {code}\n{err[-2000:]}")
    # Bit-flipped copies: every tool ends cleanly (a flip may also leave a readable file).
    for k in range(int(os.environ.get("TKASIM_FLIPS", "60"))):
        name = f"flipped_{k}"
        folder = os.path.join(WORK, name)
        os.makedirs(folder)
        path = os.path.join(folder, name + ".h5")
        mutant = bytearray(data)
        for _ in range(rng.randint(1, 4)):
            offset = rng.randrange(len(mutant))
            mutant[offset] ^= 1 << rng.randrange(8)
        with open(path, "wb") as f:
            f.write(mutant)
        try_all(name, path)

    for (tool, kind, outcome), count in sorted(outcomes.items()):
        print(f"{tool:16} {kind:8} {outcome:8} {count}")
    for crash in hdf5_crashes:
        print("KNOWN HDF5 FINDING (a sanitizer's report inside HDF5)  " + crash)
    for failure in failures:
        print("FAIL  " + failure)
    print(f"{len(failures)} failures")
    return 1 if failures else 0


if __name__ == "__main__":
    resource.setrlimit(resource.RLIMIT_CORE, (0, 0))
    sys.exit(main())
