"""Reading tkasim results files (HDF5; layout in results/README.md).

Shared by plot_run.py, plot_study.py, summarize.py and plot_optimization.py. Uses only Debian's
python3-h5py and python3-numpy.

    with ResultsFile("results/dkb.h5") as rf:
        for case in rf.select(where=["design.post.ap_mm=0"]):
            flex = case.values("flexion")                # deg
            f, unit = case.display("force_tf_total")     # ×BW when body_weight_N is known

    with ResultsSet(["results/a.h5", "results/b.h5"]) as rs:   # several files compared
        for case in rs.select(where=["post.ap_mm=0"]):
            print(case.file_tag, case.id)                # 'a' / 'b': which file it came from
"""

import os
import re
import resource
import signal
import sys

# Reading a file that tkasim still has open for writing must not fail on HDF5's file lock.
os.environ.setdefault("HDF5_USE_FILE_LOCKING", "FALSE")

import h5py  # noqa: E402
import numpy as np  # noqa: E402

FORMAT = "tkasim-results"
FORMAT_VERSION = 1

# The fixed columns of /cases; every other column is a swept parameter.
CASE_FIELDS = ("index", "id", "label", "hash", "status", "message", "wall_time_s")

STATUSES = ("completed", "not_a_number", "diverged", "femur_off_insert",
            "controller_saturated", "wall_time_limit", "input_rejected", "failed", "pending")
UNFINISHED = ("", "pending")  # a case that has not run (yet)

BW_LABEL = "×BW"


class TkasimError(Exception):
    """A problem with the user's input (file, case, option): printed without a traceback."""


# What a reader accepts before it reads (a results file may come from anyone): the limits of
# study/store (hdf5_table.hpp kMaxTableBytes, results_file.hpp kMaxSeriesSamples) and deflate's
# largest compression ratio, so that a damaged or crafted header cannot make it allocate more
# than the file backs.
MAX_TABLE_BYTES = 1 << 30
MAX_SERIES_SAMPLES = 1 << 26
MAX_DEFLATE_RATIO = 1100.0


# The first read of a file happens in a forked child process (read_in_child_first), with its
# address space limited to what the parent uses plus this much (and a multiple of the file size):
# a size field that a damaged file declares then makes the child fail, not the reader.
GUARD_MEMORY_BYTES = 512 << 20
GUARD_MEMORY_PER_FILE_BYTE = 16
# The child's exit code when it refused the file (the reason comes back through a pipe); 0 when
# it read everything.
GUARD_REFUSED = 3


def fail(message, code=2):
    print(f"error: {message}", file=sys.stderr)
    sys.exit(code)


def run_main(main):
    """Runs main() and turns TkasimError (and a closed pipe) into a message and exit code 2."""
    try:
        code = main()
    except TkasimError as e:
        fail(str(e))
    except BrokenPipeError:
        code = 0
    except (OSError, KeyError, ValueError, TypeError, RuntimeError) as e:
        # h5py's errors on a damaged file (a truncated or bit-flipped copy, a crafted object)
        fail(f"cannot read the results file: {type(e).__name__}: {e}")
    sys.exit(code or 0)


def to_str(value):
    """HDF5 strings come back as str, bytes or numpy bytes depending on how they were written."""
    if isinstance(value, (bytes, np.bytes_)):
        return value.decode("utf-8", errors="replace")
    if isinstance(value, np.ndarray) and value.shape == ():
        return to_str(value[()])
    return value if isinstance(value, str) else str(value)


def _attr(obj, name, default=None):
    if name not in obj.attrs:
        return default
    v = obj.attrs[name]
    if isinstance(v, (bytes, np.bytes_, str)):
        return to_str(v)
    if isinstance(v, np.ndarray):
        if v.shape == () or v.size == 1:
            v = v.reshape(-1)[0]
            return to_str(v) if isinstance(v, (bytes, np.bytes_)) else v.item()
        return [to_str(x) if isinstance(x, (bytes, np.bytes_)) else x for x in v.tolist()]
    if isinstance(v, np.generic):
        return v.item()
    return v


def attrs_dict(obj):
    return {k: _attr(obj, k) for k in obj.attrs.keys()}


class _Refusal(Exception):
    """An object the guard's walk could not read, or will not read (its message names it)."""


_READ_ERRORS = (OSError, KeyError, ValueError, TypeError, RuntimeError)


def _walk_every_object(h5, path):
    """Reads every attribute and dataset of the file once, through every group's links, the way
    the readers below and the plot scripts do (link iteration, attributes, whole datasets).
    Raises _Refusal at the first object that does not read, whose read would allocate more than
    the file backs, or that points outside the file. A file tkasim wrote reads without an error;
    after an error HDF5 may decode the same bytes differently when they are read again in
    another order (a group whose link iteration failed on a checksum crashed the next
    iteration), so the reader does not go on with such a file."""
    def refuse(obj, what):
        raise _Refusal(f"{path}: {obj.name}: {what}; the file is damaged or not what tkasim "
                       "writes (or tkasim is writing it: try again when it has flushed)")

    seen = set()
    todo = [h5]
    while todo:
        obj = todo.pop()
        try:
            for name in obj.attrs.keys():
                obj.attrs[name]
            if isinstance(obj, h5py.Dataset):
                declared = int(np.prod(obj.shape or (1,), dtype=float)) * obj.dtype.itemsize
                stored = obj.id.get_storage_size()
                ratio = MAX_DEFLATE_RATIO if obj.compression else 1.0
                if declared > (1 << 20) and declared > ratio * stored:
                    refuse(obj, f"declares {declared} bytes of data but stores only {stored}")
                obj[()]
                continue
            for name in obj.keys():
                link = obj.get(name, getlink=True)
                if isinstance(link, h5py.ExternalLink):
                    refuse(obj, f"link {name!r} points to another file ({link.filename}); "
                                "tkasim writes none")
                if not isinstance(link, h5py.HardLink):
                    continue  # a soft link: its target is read through its hard link
                child = obj[name]
                address = h5py.h5o.get_info(child.id).addr
                if address not in seen:
                    seen.add(address)
                    todo.append(child)
        except _READ_ERRORS as e:
            refuse(obj, f"cannot read it ({type(e).__name__}: {e})")


def read_in_child_first(path):
    """Reads the whole file once in a forked child process (issue 19): HDF5 1.10 checks no
    checksum on some of its own structures (the global heap of variable-length strings, the
    blocks of link names and of dense attributes), and a damaged one can make HDF5 itself
    overrun a buffer or free a wild pointer, which kills Python before any check of this module
    runs. Raises TkasimError naming the file when the child was killed by a signal, ran out of
    the memory it is given (GUARD_MEMORY_BYTES beyond what this process uses, plus
    GUARD_MEMORY_PER_FILE_BYTE per byte of the file), or met an object that does not read
    (_walk_every_object). When the child read everything (or could not open the file at all:
    open_h5 then says why), the caller reads the file itself. A file that a writer changes
    between the two reads is not covered."""
    size = os.path.getsize(path)
    read_end, write_end = os.pipe()
    pid = os.fork()
    if pid == 0:
        code = 1
        try:
            os.close(read_end)
            resource.setrlimit(resource.RLIMIT_CORE, (0, 0))  # the crash is the finding
            for sig in (signal.SIGSEGV, signal.SIGBUS, signal.SIGFPE, signal.SIGILL,
                        signal.SIGABRT):
                signal.signal(sig, signal.SIG_DFL)
            with open("/proc/self/statm") as statm:
                in_use = int(statm.read().split()[0]) * os.sysconf("SC_PAGE_SIZE")
            limit = in_use + GUARD_MEMORY_BYTES + GUARD_MEMORY_PER_FILE_BYTE * size
            resource.setrlimit(resource.RLIMIT_AS, (limit, limit))
            code = 0
            with h5py.File(path, "r") as h5:
                _walk_every_object(h5, path)
        except _Refusal as e:
            os.write(write_end, str(e).encode("utf-8", errors="replace"))
            code = GUARD_REFUSED
        except MemoryError:
            os.write(write_end, f"{path}: reading it needs more than "
                                f"{GUARD_MEMORY_BYTES >> 20} MiB plus {GUARD_MEMORY_PER_FILE_BYTE}"
                                " times its size: a size in the file is damaged or crafted"
                                .encode())
            code = GUARD_REFUSED
        except BaseException:
            code = 1
        finally:
            os._exit(code)  # nothing of this process's buffers or handles is flushed twice
    os.close(write_end)
    with os.fdopen(read_end, "rb") as pipe:
        reason = pipe.read().decode("utf-8", errors="replace")
    _, status = os.waitpid(pid, 0)
    if os.WIFSIGNALED(status):
        name = signal.Signals(os.WTERMSIG(status)).name
        raise TkasimError(f"{path}: HDF5 could not decode the file (killed by {name} while "
                          "reading it in a child process): the file is damaged or was not "
                          "written by HDF5")
    if os.WEXITSTATUS(status) == GUARD_REFUSED:
        raise TkasimError(reason)


def open_h5(path):
    """Opens path read-only, or raises TkasimError with a message that names the file. The file
    is read once in a child process first (read_in_child_first)."""
    if not os.path.exists(path):
        raise TkasimError(f"{path}: no such file")
    if os.path.isdir(path):
        raise TkasimError(f"{path} is a directory, not a tkasim results file")
    read_in_child_first(path)
    try:
        return h5py.File(path, "r")
    except OSError as e:
        if not h5py.is_hdf5(path):
            raise TkasimError(f"{path} is not a tkasim results file (not an HDF5 file)") from None
        raise TkasimError(f"{path}: cannot open ({e}); is tkasim still writing it?") from None


def _not_tkasim(obj, what):
    return TkasimError(f"{obj.file.filename}: {obj.name}: {what} (not what tkasim writes)")


def table_columns(dataset):
    """A compound dataset as {field: 1-D numpy array}, strings decoded to str (object arrays)."""
    if not isinstance(dataset, h5py.Dataset):
        raise _not_tkasim(dataset, "is not a table")
    if dataset.dtype.names is None:
        raise _not_tkasim(dataset, "is not a compound table")
    if len(dataset.shape) != 1:
        raise _not_tkasim(dataset, f"is not one-dimensional (shape {dataset.shape})")
    if dataset.shape[0] * 8 * len(dataset.dtype.names) > MAX_TABLE_BYTES:
        raise _not_tkasim(dataset, f"declares {dataset.shape[0]} rows, more than a reader accepts")
    data = np.atleast_1d(dataset[()])
    out = {}
    for name in data.dtype.names:
        col = data[name]
        if col.dtype.kind in ("O", "S", "U"):
            col = np.array([to_str(x) for x in col], dtype=object)
        out[name] = col
    return out


def parse_value(text):
    """'2' -> 2.0, 'fixed' -> 'fixed'."""
    try:
        return float(text)
    except ValueError:
        return text


def format_value(v, digits=6):
    """A parameter value for legends and tables: 2.0 -> '2', 0.25 -> '0.25'."""
    if isinstance(v, (float, np.floating)):
        if not np.isfinite(v):
            return str(v)
        if float(v).is_integer():
            return str(int(v))
        return f"{v:.{digits}g}"
    if isinstance(v, (int, np.integer)):
        return str(int(v))
    return str(v)


class Series:
    """One output channel: values (1-D float64 array), unit, description."""

    def __init__(self, name, values, unit, description):
        self.name, self.values, self.unit, self.description = name, values, unit, description

    def __len__(self):
        return len(self.values)


# The attributes of /runs/<id> a reader uses, and their types.
RUN_ATTRIBUTES = {"complete": (int,), "status": (str,), "message": (str,), "label": (str,),
                  "hash": (str,), "wall_time_s": (float, int), "body_weight_N": (float, int),
                  "end_time_s": (float, int)}


def check_series(ds):
    """Raises TkasimError unless ds is a 1-D float64 dataset of at most MAX_SERIES_SAMPLES whose
    stored bytes can hold the samples it declares."""
    if not isinstance(ds, h5py.Dataset):
        raise _not_tkasim(ds, "is not a dataset")
    if len(ds.shape) != 1:
        raise _not_tkasim(ds, f"is not one-dimensional (shape {ds.shape})")
    if ds.dtype.kind != "f" or ds.dtype.itemsize != 8:
        raise _not_tkasim(ds, f"is not float64 ({ds.dtype})")
    n = ds.shape[0]
    if n > MAX_SERIES_SAMPLES:
        raise _not_tkasim(ds, f"declares {n} samples, more than a reader accepts")
    if ds.chunks is not None and (len(ds.chunks) != 1 or ds.chunks[0] > (1 << 20)):
        raise _not_tkasim(ds, f"has chunks of {ds.chunks} samples")
    ratio = MAX_DEFLATE_RATIO if ds.compression == "gzip" else 1.0
    if n > 0 and 8.0 * n > ratio * ds.id.get_storage_size():
        raise _not_tkasim(ds, f"declares {n} samples but stores only "
                              f"{ds.id.get_storage_size()} bytes")


class Case:
    """One row of /cases, with its run (/runs/<id>) when the case produced one."""

    def __init__(self, rf, row, params, outputs=(), figures=()):
        self.rf = rf
        self.index = int(row.get("index", -1))
        self.id = row["id"]
        self.label = row.get("label", "") or ""
        self.hash = row.get("hash", "")
        self.status = row.get("status", "")
        self.message = row.get("message", "")
        self.wall_time_s = float(row.get("wall_time_s", np.nan))
        self.params = {k: row[k] for k in params}
        self.file_tag = ""  # set by ResultsSet when several files are compared
        self.outputs = {k: float(row[k]) for k in outputs}  # NaN: not measured (failed, pending)
        self.figures = {k: float(row[k]) for k in figures}  # stored summary figures (/cases)
        group = rf.h5.get(f"runs/{self.id}")
        self.group = group if isinstance(group, h5py.Group) else None
        self.attrs = attrs_dict(self.group) if self.group is not None else {}
        for name, kind in RUN_ATTRIBUTES.items():
            if name in self.attrs and not isinstance(self.attrs[name], kind):
                raise _not_tkasim(self.group, f"attribute {name!r} is not a {kind[0].__name__}")
        if not self.status:
            self.status = self.attrs.get("status", "")
        if not self.message:
            self.message = self.attrs.get("message", "")
        self._cache = {}

    # ---- case facts
    @property
    def half_written(self):
        """A /runs group the writer did not finish (it writes attribute complete = 1 last)."""
        if self.group is None:
            return False
        if "complete" in self.group.attrs:
            return self.attrs.get("complete") != 1
        return self.rf.uses_complete

    @property
    def has_run(self):
        return (self.group is not None and isinstance(self.group.get("series"), h5py.Group)
                and not self.half_written and self.status not in UNFINISHED)

    def why_no_run(self):
        if self.half_written:
            return "its /runs group is half-written (the writer was stopped)"
        if self.status in UNFINISHED:
            return "it has not run yet (status pending)"
        return f"status {self.status}" + (f": {self.message}" if self.message else "")

    @property
    def completed(self):
        return self.status == "completed"

    @property
    def stopped_early(self):
        return self.has_run and not self.completed

    @property
    def body_weight_N(self):
        bw = self.attrs.get("body_weight_N")
        try:
            bw = float(bw)
        except (TypeError, ValueError):
            return None
        return bw if np.isfinite(bw) and bw > 0 else None

    def model_toml(self):
        if self.group is None or "model_toml" not in self.group:
            return ""
        return to_str(self.group["model_toml"][()])

    # ---- channels
    def channels(self):
        if not self.has_run:
            return []
        return list(self.group["series"].keys())

    def has(self, name):
        return self.has_run and name in self.group["series"]

    def series(self, name):
        """The channel as a Series, or None when absent."""
        if name in self._cache:
            return self._cache[name]
        s = None
        if self.has(name):
            ds = self.group["series"][name]
            check_series(ds)
            first = self.group["series"][self.channels()[0]]
            if ds.shape != first.shape:
                raise _not_tkasim(ds, f"has {ds.shape[0]} samples, {first.name} {first.shape[0]}")
            values = np.asarray(ds[()], dtype=float).reshape(-1)
            # the description: the dataset's own attribute (files before /channels), else the
            # file's channel catalogue
            description = _attr(ds, "description", None)
            if description is None:
                description = self.rf.channel_descriptions().get(name, "")
            s = Series(name, values, _attr(ds, "unit", ""), description)
            if not isinstance(s.unit, str) or not isinstance(s.description, str):
                raise _not_tkasim(ds, "attribute 'unit' or 'description' is not a string")
        self._cache[name] = s
        return s

    def values(self, name):
        s = self.series(name)
        return None if s is None else s.values

    def nonzero(self, name):
        """True when the channel exists and has a finite value that is not 0."""
        v = self.values(name)
        if v is None or v.size == 0:
            return False
        finite = v[np.isfinite(v)]
        return finite.size > 0 and bool(np.any(finite != 0.0))

    def display(self, name, force_unit="BW"):
        """(values, unit label) for plots and tables: forces (unit N) in ×BW when the case knows
        its body weight and force_unit == 'BW'; everything else in its stored unit."""
        s = self.series(name)
        if s is None:
            return None, ""
        if s.unit == "N" and force_unit == "BW" and self.body_weight_N:
            return s.values / self.body_weight_N, BW_LABEL
        return s.values, s.unit

    def ligament_names(self):
        """Names of ligaments with a total channel ligament.<name>.force (bundles excluded)."""
        names = []
        for ch in self.channels():
            parts = ch.split(".")
            if len(parts) == 3 and parts[0] == "ligament" and parts[2] == "force":
                names.append(parts[1])
        return names

    def legend(self, params=None, mode="auto"):
        return case_legend(self, params if params is not None else self.rf.params, mode)

    def __repr__(self):
        return f"Case({self.id!r}, status={self.status!r})"


def short_key(key, all_keys=()):
    """design.post.ap_mm -> post.ap_mm (the shortest dotted suffix unique among all_keys)."""
    parts = key.split(".")
    for n in range(min(2, len(parts)), len(parts) + 1):
        suffix = ".".join(parts[-n:])
        clash = [k for k in all_keys if k != key and (k == suffix or k.endswith("." + suffix))]
        if not clash:
            return suffix
    return key


def case_legend(case, params, mode="auto"):
    """Legend text for a case: 'label', 'params' (swept values), 'id', or 'auto' (the label when
    it is set, else the swept values, else the id)."""
    by_params = ", ".join(f"{short_key(k, params)}={format_value(case.params[k])}" for k in params)
    if mode == "params":
        return by_params or case.id
    if mode == "id":
        return case.id
    if mode == "label":
        return case.label or case.id
    return case.label or by_params or case.id


_WHERE = re.compile(r"^\s*([^=!<>]+?)\s*(==|=|!=|<=|>=|<|>)\s*(.*?)\s*$")


class ResultsFile:
    """An open tkasim results file. Raises TkasimError when path is not one."""

    def __init__(self, path):
        self.path = path
        self.h5 = open_h5(path)
        self._channel_descriptions = None  # read on first use (channel_descriptions)
        try:
            self._check()
            self._read_cases()
        except Exception:
            self.h5.close()
            raise

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def close(self):
        try:
            self.h5.close()
        except Exception:
            pass

    def _check(self):
        for name in ("format", "format_version"):
            if name in self.h5.attrs and self.h5.attrs.get_id(name).shape != ():
                raise _not_tkasim(self.h5, f"attribute {name!r} is not a scalar")
        fmt = _attr(self.h5, "format")
        if fmt != FORMAT:
            raise TkasimError(f"{self.path} is not a tkasim results file "
                              f"(no format attribute '{FORMAT}')")
        self.attrs = attrs_dict(self.h5)
        for name in ("kind", "name", "engine_version", "git_commit", "started_utc", "finished_utc"):
            if name in self.attrs and not isinstance(self.attrs[name], str):
                raise _not_tkasim(self.h5, f"attribute {name!r} is not a string")
        version = self.attrs.get("format_version")
        if "format_version" in self.attrs and not isinstance(version, int):
            raise _not_tkasim(self.h5, "attribute 'format_version' is not an integer")
        if isinstance(version, (int, float)) and version > FORMAT_VERSION:
            print(f"warning: {self.path} has format_version {version}; these scripts read "
                  f"version {FORMAT_VERSION} and may miss newer content", file=sys.stderr)
        self.kind = self.attrs.get("kind", "")
        self.name = self.attrs.get("name", "") or os.path.splitext(os.path.basename(self.path))[0]
        if "cases" not in self.h5:
            raise TkasimError(f"{self.path} is a tkasim results file without a /cases table "
                              "(was it written completely?)")

    def channel_descriptions(self):
        """{channel: description} from /channels, the file's channel catalogue (written once per
        file; older files have a description attribute on each series dataset instead: {})."""
        if self._channel_descriptions is None:
            self._channel_descriptions = {}
            if "channels" in self.h5:
                table = table_columns(self.h5["channels"])
                if "name" not in table or "description" not in table:
                    raise _not_tkasim(self.h5["channels"], "has no 'name' or 'description' field")
                for name, text in zip(table["name"], table["description"]):
                    if not isinstance(name, str) or not isinstance(text, str):
                        raise _not_tkasim(self.h5["channels"], "has a field that is not a string")
                    self._channel_descriptions[name] = text
        return self._channel_descriptions

    def _read_cases(self):
        cols = table_columns(self.h5["cases"])
        if "id" not in cols:
            raise TkasimError(f"{self.path}: /cases has no 'id' column")
        for name in ("id", "label", "hash", "status", "message"):
            if name in cols and cols[name].dtype != object:
                raise _not_tkasim(self.h5["cases"], f"field {name!r} is not a string")
        # /case_columns (when present) names each further column's role, unit and description:
        # "parameter" (a varied model key) or "output" (a scalar measured on the case's run)
        self.column_info = {}
        if isinstance(self.h5.get("case_columns"), h5py.Dataset):
            info = table_columns(self.h5["case_columns"])
            for i, name in enumerate(info.get("name", [])):
                self.column_info[name] = {k: info[k][i] for k in info if k != "name"}
        self.outputs = [k for k in cols if k not in CASE_FIELDS
                        and self.column_info.get(k, {}).get("role") == "output"]
        # the summary figures of each case's run (role "figure"; taken after the settling hold)
        self.figures = [k for k in cols if k not in CASE_FIELDS
                        and self.column_info.get(k, {}).get("role") == "figure"]
        self.params = [k for k in cols if k not in CASE_FIELDS and k not in self.outputs
                       and k not in self.figures]
        # tkasim marks every finished /runs group with complete = 1; when the file's groups
        # carry that mark, a group without it is half-written
        runs = self.h5.get("runs")
        self.uses_complete = isinstance(runs, h5py.Group) and any(
            "complete" in runs[k].attrs for k in runs if isinstance(runs.get(k), h5py.Group))
        n = len(cols["id"])
        self.cases = []
        for i in range(n):
            row = {k: (v[i].item() if isinstance(v[i], np.generic) else v[i])
                   for k, v in cols.items()}
            self.cases.append(Case(self, row, self.params, self.outputs, self.figures))

    @property
    def stem(self):
        return os.path.splitext(os.path.basename(self.path))[0]

    @property
    def finished(self):
        return bool(self.attrs.get("finished_utc"))

    def title(self):
        """'name (kind)' for figure titles."""
        return f"{self.name} ({self.kind})" if self.kind else self.name

    def case(self, case_id):
        for c in self.cases:
            if c.id == case_id:
                return c
        raise TkasimError(f"{self.path}: no case '{case_id}' (cases: "
                          f"{', '.join(c.id for c in self.cases) or 'none'})")

    def column_unit(self, name):
        """Unit of a /cases column from /case_columns ('' when the file does not say)."""
        return self.column_info.get(name, {}).get("unit", "")

    def cases_with_runs(self):
        return [c for c in self.cases if c.has_run]

    def varying_params(self, cases=None):
        """Swept parameters that take more than one value among cases."""
        cases = self.cases if cases is None else cases
        out = []
        for k in self.params:
            vals = {format_value(c.params[k]) for c in cases}
            if len(vals) > 1:
                out.append(k)
        return out

    def resolve_key(self, key):
        """A /cases column from its full name or a unique dotted suffix (post.ap_mm)."""
        columns = list(CASE_FIELDS) + self.params
        if key in columns:
            return key
        matches = [c for c in columns if c.endswith("." + key)]
        if len(matches) == 1:
            return matches[0]
        if len(matches) > 1:
            raise TkasimError(f"--where {key}: ambiguous, matches {', '.join(matches)}")
        raise TkasimError(f"--where {key}: no such column in /cases of {self.path} "
                          f"(swept parameters: {', '.join(self.params) or 'none'}; "
                          f"also {', '.join(CASE_FIELDS)})")

    def select(self, where=(), ids=None, missing_columns="error"):
        """Cases matching every KEY<op>VALUE of where (op: = == != < <= > >=; '=' accepts a
        comma-separated list of values) and, when ids is given, whose id is listed.
        missing_columns="none": a KEY that is no column of this file matches no case (for
        ResultsSet, where it must be a column of some file) instead of raising."""
        cases = list(self.cases)
        if ids:
            wanted = [i for i in ids if i]
            known = {c.id for c in cases}
            missing = [i for i in wanted if i not in known]
            if missing:
                raise TkasimError(f"{self.path}: no case {', '.join(missing)} (cases: "
                                  f"{', '.join(c.id for c in cases)})")
            order = {i: n for n, i in enumerate(wanted)}
            cases = sorted((c for c in cases if c.id in order), key=lambda c: order[c.id])
        for expr in where or ():
            m = _WHERE.match(expr)
            if not m:
                raise TkasimError(f"--where {expr!r}: expected KEY=VALUE (or != < <= > >=)")
            try:
                key = self.resolve_key(m.group(1))
            except TkasimError:
                if missing_columns != "none":
                    raise
                return []
            op, text = m.group(2), m.group(3)
            cases = [c for c in cases if _matches(_case_value(c, key), op, text)]
        return cases


def file_tags(paths):
    """Short distinct names of results files for legends and tables: the file stems, with the
    parent folder where two stems are equal, and '#n' where that is not enough."""
    stems = [os.path.splitext(os.path.basename(p))[0] for p in paths]
    tags = [s if stems.count(s) == 1 else
            os.path.join(os.path.basename(os.path.dirname(os.path.abspath(p))), s)
            for p, s in zip(paths, stems)]
    return [t if tags.count(t) == 1 else f"{t}#{i + 1}" for i, t in enumerate(tags)]


class ResultsSet:
    """Several results files read together to compare them (two `tkasim run` outputs, two
    studies). Every case keeps its file (case.rf) and carries case.file_tag (file_tags() of
    the paths) when there is more than one file; params is the union of the files' swept
    parameters in order of appearance, and a case of a file without one of them has None."""

    def __init__(self, paths):
        if not paths:
            raise TkasimError("no results file given")
        self.files = []
        try:
            for path in paths:
                self.files.append(ResultsFile(path))
        except Exception:
            self.close()
            raise
        self.tags = file_tags(paths) if len(paths) > 1 else [""]
        self.params = []
        for rf in self.files:
            self.params += [k for k in rf.params if k not in self.params]
        for rf, tag in zip(self.files, self.tags):
            for c in rf.cases:
                c.file_tag = tag
                for k in self.params:
                    c.params.setdefault(k, None)
        self.cases = [c for rf in self.files for c in rf.cases]

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def close(self):
        for rf in self.files:
            rf.close()

    @property
    def several(self):
        return len(self.files) > 1

    def varying_params(self, cases=None):
        """Swept parameters that take more than one value (None counts as one) among cases."""
        cases = self.cases if cases is None else cases
        return [k for k in self.params
                if len({format_value(c.params.get(k)) for c in cases}) > 1]

    def select(self, where=(), ids=None):
        """The cases of every file that match (ResultsFile.select); with several files an id
        of ids is 'TAG:ID' (one file's case) or 'ID' (that case of every file having it), and a
        --where KEY must be a column of at least one file (the others have no match)."""
        if not self.several:
            return self.files[0].select(where=where, ids=ids)
        for expr in where or ():
            m = _WHERE.match(expr)
            if m and not any(_resolves(rf, m.group(1)) for rf in self.files):
                self.files[0].resolve_key(m.group(1))  # raises with the message of one file
        chosen = []
        for rf, tag in zip(self.files, self.tags):
            file_ids = None
            if ids:
                file_ids = [i[len(tag) + 1:] if i.startswith(tag + ":") else i for i in ids
                            if i.startswith(tag + ":") or ":" not in i]
                file_ids = [i for i in file_ids if _has_case(rf, i)]  # the rest: reported below
                if not file_ids:
                    continue
            chosen += rf.select(where=where, ids=file_ids, missing_columns="none")
        if ids:
            found = {c.id for c in chosen} | {f"{c.file_tag}:{c.id}" for c in chosen}
            missing = [i for i in ids if i and i not in found]
            if missing:
                raise TkasimError(f"no case {', '.join(missing)} in {self.path} (cases: "
                                  f"{', '.join(c.file_tag + ':' + c.id for c in self.cases)})")
        return chosen

    @property
    def path(self):
        return ", ".join(rf.path for rf in self.files)

    @property
    def name(self):
        """For figure titles: the file's name, or the files' tags when there are several."""
        return " vs ".join(self.tags) if self.several else self.files[0].name

    @property
    def stem(self):
        return "_vs_".join(rf.stem for rf in self.files)

    def title(self):
        if not self.several:
            return self.files[0].title()
        return " vs ".join(f"{tag} = {rf.title()}" for tag, rf in zip(self.tags, self.files))


def _resolves(rf, key):
    try:
        rf.resolve_key(key)
        return True
    except TkasimError:
        return False


def _has_case(rf, case_id):
    return any(c.id == case_id for c in rf.cases)


def _case_value(case, key):
    if key in case.params:
        return case.params[key]
    return {"index": case.index, "id": case.id, "label": case.label, "hash": case.hash,
            "status": case.status, "message": case.message,
            "wall_time_s": case.wall_time_s}[key]


def _equal(value, text):
    if isinstance(value, (int, float, np.integer, np.floating)) and not isinstance(value, bool):
        try:
            target = float(text)
        except ValueError:
            return False
        return abs(float(value) - target) <= 1e-9 * max(1.0, abs(target))
    return str(value) == text


def _matches(value, op, text):
    if op in ("=", "=="):
        return any(_equal(value, t.strip()) for t in text.split(","))
    if op == "!=":
        return not any(_equal(value, t.strip()) for t in text.split(","))
    try:
        a, b = float(value), float(text)
    except (TypeError, ValueError):
        a, b = str(value), text
    return {"<": a < b, "<=": a <= b, ">": a > b, ">=": a >= b}[op]


def add_selection_args(parser):
    parser.add_argument("--where", action="append", default=[], metavar="KEY=VALUE",
                        help="keep cases whose /cases column KEY (a swept parameter such as "
                             "design.post.ap_mm, or a unique suffix like post.ap_mm; also id, "
                             "label, status) equals VALUE; VALUE may be a comma-separated list; "
                             "!=, <, <=, >, >= also work; repeat to combine (AND)")
    parser.add_argument("--cases", default="", metavar="ID,...",
                        help="keep only these case ids, in this order (with several files, "
                             "TAG:ID names the case of one file; TAG is the file's stem)")


def selected_cases(rf, args):
    """The cases of a ResultsFile or ResultsSet chosen by --where and --cases."""
    ids = [s.strip() for s in args.cases.split(",")] if getattr(args, "cases", "") else None
    cases = rf.select(where=args.where, ids=ids)
    if not cases:
        raise TkasimError(f"{rf.path}: no case matches the selection "
                          f"({' '.join(args.where)} {args.cases})".rstrip())
    return cases


def interp_crossing(x, y, threshold):
    """First x where y rises to threshold (linear interpolation), or NaN."""
    y = np.asarray(y, dtype=float)
    above = np.where(np.isfinite(y) & (y > threshold))[0]
    if above.size == 0:
        return float("nan")
    i = int(above[0])
    if i == 0 or not np.isfinite(y[i - 1]) or not np.isfinite(x[i - 1]):
        return float(x[i])
    y0, y1 = y[i - 1], y[i]
    return float(x[i - 1] + (threshold - y0) / (y1 - y0) * (x[i] - x[i - 1]))
