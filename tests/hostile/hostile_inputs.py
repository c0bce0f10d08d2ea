"""Hostile inputs, one list for every entry point: the command line (build/core/adaseg), the
Python module (adaseg.read then adaseg.segment, in a subprocess so that a crash is seen) and
the MeshLab filter inside the real headless meshlabserver (which reads the file with MeshLab's
own importer, so its column says whether MeshLab refused the file or our filter ran).

Used by tests/python/test_hostile_inputs.py (assertions) and scripts/hostile-inputs (the
markdown table of docs/hostile-inputs.md). Only the standard library and NumPy are needed to
write the inputs; the runners need the built command line, the installed adaseg module and,
for MeshLab, meshlabserver, xvfb-run and the plugin from the build.

    CASES                      the list: name, what it is, how to write it, what should happen
    write_inputs(folder)       writes every case's file(s) under folder/<case>/
    run_cli(cases, work, cli)  -> {case: result}; run_python(...); run_meshlab(...)
    markdown_table(...)        case | CLI | Python | MeshLab
"""

from __future__ import annotations

import dataclasses
import json
import math
import os
import random
import re
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path
from typing import Any, Callable, Dict, List, Optional, Sequence, Tuple

import numpy as np

ROOT = Path(__file__).resolve().parents[2]
TIMEOUT = float(os.environ.get("ADASEG_HOSTILE_TIMEOUT", 120))  # seconds per run: longer is a hang

# ----------------------------------------------------------------------------- clouds


def three_planes(n: int = 3000, seed: int = 1) -> np.ndarray:
    """Three faces of a unit cube's corner (x = 0, y = 0, z = 0): three segments."""
    rng = np.random.default_rng(seed)
    points = rng.uniform(0.0, 1.0, size=(n, 3))
    points[np.arange(n), np.arange(n) % 3] = 0.0
    return points


def coplanar(n: int = 2000, seed: int = 2) -> np.ndarray:
    """A tilted square: every point on one plane."""
    rng = np.random.default_rng(seed)
    u, v = rng.uniform(-1, 1, size=(2, n))
    a, b = np.array([1.0, 0.0, 0.5]), np.array([0.0, 1.0, -0.25])
    return np.outer(u, a) + np.outer(v, b) + np.array([3.0, -2.0, 1.0])


def clump_with_outliers(n: int, seed: int = 4) -> np.ndarray:
    """n - 10 points in a ball of radius ~1e-3 and 10 points about 1000 away: Eq. 1's alpha0
    (the diagonal over cbrt(N)) covers the whole clump, so every neighbourhood holds it all."""
    rng = np.random.default_rng(seed)
    points = rng.normal(size=(n, 3)) * 1e-3
    points[:10] = rng.uniform(-1000, 1000, size=(10, 3))
    return points


def physical_memory() -> int:
    try:
        return os.sysconf("SC_PHYS_PAGES") * os.sysconf("SC_PAGE_SIZE")
    except (ValueError, OSError, AttributeError):
        return 16 << 30


def over_the_limit_count() -> int:
    """Points of a clump whose neighbour lists (4 bytes a pair, the core's estimate x 1.1)
    would exceed the default limit, half the physical memory, by about 2.25 times."""
    return int(1.5 * math.sqrt(physical_memory() / 2 / 4.4))


# ----------------------------------------------------------------------------- writers


def ply_bytes(points: np.ndarray, dtype: str = "<f4", count: Optional[Any] = None,
              rows: Optional[int] = None) -> bytes:
    """A binary little-endian PLY of x, y, z; count: the header's vertex count (default the
    number of points), rows: how many points' data to write (default all)."""
    kind = {"<f4": "float", "<f8": "double"}[dtype]
    count = len(points) if count is None else count
    header = (f"ply\nformat binary_little_endian 1.0\nelement vertex {count}\n"
              f"property {kind} x\nproperty {kind} y\nproperty {kind} z\nend_header\n").encode()
    data = np.ascontiguousarray(points, dtype=dtype)
    return header + data[: len(points) if rows is None else rows].tobytes()


def ascii_ply(count: Any, rows: Sequence[str]) -> bytes:
    header = (f"ply\nformat ascii 1.0\nelement vertex {count}\nproperty float x\n"
              "property float y\nproperty float z\nend_header\n")
    return (header + "".join(r + "\n" for r in rows)).encode()


def pcd_header(points: Any, data: str) -> bytes:
    return (f"# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n"
            f"WIDTH {points}\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS {points}\nDATA {data}\n").encode()


def xyz_rows(points: np.ndarray) -> List[str]:
    return [f"{x!r} {y!r} {z!r}" for x, y, z in points.tolist()]


def garbage(n: int = 4096, seed: int = 7) -> bytes:
    return random.Random(seed).randbytes(n)


# ----------------------------------------------------------------------------- the cases


@dataclasses.dataclass(frozen=True)
class Case:
    name: str
    what: str
    # Writes the case's input into its own folder and returns the input's path (bytes, as
    # file names need not be UTF-8). For in-memory cases, an .npy the Python column loads.
    make: Callable[[bytes], bytes]
    expect: str  # "refused" or "segments"
    # Who refuses: "reader" (the file; the message names it), "core" (segment() on the
    # points: the command line prefixes the file, segment() on an array cannot) or "output"
    # (the command line's output rules).
    by: str = "reader"
    message: Tuple[str, ...] = ()  # what the refusal's message must hold besides the file
    python_error: str = "InputError"  # the exception class adaseg.read/segment raises
    output: str = "new"  # the command line's -o: new | input | missing-folder | existing
    in_memory: bool = False  # only the Python column: segment() on an array
    python_options: Dict[str, Any] = dataclasses.field(default_factory=dict)
    python_only: bool = False  # a Python option with no command line or MeshLab counterpart
    nonfinite_rows: bool = False  # segments, and every non-finite row must get label -1
    min_segments: int = 1
    # MeshLab hands our filter what its own importer made of the file, which is not always
    # what our readers make of it (its coordinates are float32, say). Where that changes the
    # outcome: what the filter should do then ("refused" with these message parts, or
    # "segments"), or "importer" (MeshLab's importer does not load it), and why.
    meshlab_expect: Optional[Tuple[str, Tuple[str, ...]]] = None
    meshlab_why: str = ""

    @property
    def entry_points(self) -> Tuple[str, ...]:
        if self.in_memory or self.python_only:
            return ("python",)
        if self.output != "new":
            return ("cli", "python")  # MeshLab's -o is MeshLab's own
        return ("cli", "python", "meshlab")


def _write(folder: bytes, name: bytes, data: bytes) -> bytes:
    path = os.path.join(folder, name)
    with open(path, "wb") as f:
        f.write(data)
    return path


def _file(name: str, data: Callable[[], bytes]) -> Callable[[bytes], bytes]:
    return lambda folder: _write(folder, os.fsencode(name), data())


def _array(points: Callable[[], np.ndarray]) -> Callable[[bytes], bytes]:
    def make(folder: bytes) -> bytes:
        path = os.path.join(folder, b"points.npy")
        with open(path, "wb") as f:
            np.save(f, points())
        return path
    return make


def _missing(folder: bytes) -> bytes:
    return os.path.join(folder, b"missing.ply")


def _folder(folder: bytes) -> bytes:
    path = os.path.join(folder, b"cloud.ply")
    os.mkdir(path)
    return path


def _nan_some() -> np.ndarray:
    p = three_planes(3000, 3)
    p[::100, 0] = np.nan
    p[50::100, 1] = np.inf
    p[75::300, 2] = -np.inf
    return p


def _nan_all() -> np.ndarray:
    p = np.full((50, 3), np.nan)
    p[::2, 1] = np.inf
    p[::5] = -np.inf
    return p


def _named_ply(name: bytes, points: Callable[[], np.ndarray]) -> Callable[[bytes], bytes]:
    return lambda folder: _write(folder, name, ply_bytes(points()))


CASES: List[Case] = [
    Case("missing_file", "a path that does not exist", _missing, "refused",
         message=("No such file or directory",), python_error="FileNotFoundError"),
    Case("empty_file", "an empty .ply", _file("empty.ply", lambda: b""), "refused",
         message=("empty file",)),
    Case("folder_as_file", "a folder named cloud.ply", _folder, "refused",
         message=("is a folder",)),
    Case("garbage_ply", "4 KiB of random bytes named .ply", _file("garbage.ply", garbage),
         "refused", message=("not a PLY file",)),
    Case("garbage_pcd", "4 KiB of random bytes named .pcd", _file("garbage.pcd", garbage),
         "refused", message=("not a PCD file",)),
    Case("garbage_xyz", "4 KiB of random bytes named .xyz", _file("garbage.xyz", garbage),
         "refused", message=("line 1: binary data",)),
    Case("ply_ascii_huge_count", "ASCII PLY whose header claims 10^12 vertices, 3 rows of data",
         _file("huge.ply", lambda: ascii_ply(10**12, ["0 0 0", "1 0 0", "0 1 0"])), "refused",
         message=("declares 1000000000000 'vertex' elements", "ends after 3", "line 10")),
    Case("ply_binary_huge_count", "binary PLY whose header claims 10^12 vertices, 3 points of data",
         _file("huge.ply", lambda: ply_bytes(three_planes(3), count=10**12)), "refused",
         message=("truncated binary data", "declares 1000000000000 'vertex'")),
    Case("ply_binary_truncated", "binary PLY: header 1000 vertices, data for 100",
         _file("short.ply", lambda: ply_bytes(three_planes(1000), rows=100)), "refused",
         message=("truncated binary data", "declares 1000 'vertex'", "within vertex 100")),
    Case("ply_negative_count", "PLY header 'element vertex -5'",
         _file("negative.ply", lambda: ascii_ply(-5, ["0 0 0"])), "refused",
         message=("line 3", "invalid count '-5'")),
    Case("ply_text_count", "PLY header 'element vertex many'",
         _file("text.ply", lambda: ascii_ply("many", ["0 0 0"])), "refused",
         message=("line 3", "invalid count 'many'")),
    Case("pcd_huge_points", "ASCII PCD claiming POINTS 10^12, 2 rows of data",
         _file("huge.pcd", lambda: pcd_header(10**12, "ascii") + b"0 0 0\n1 0 0\n"), "refused",
         message=("declares 1000000000000 points", "ends after 2")),
    Case("pcd_binary_truncated", "binary PCD: POINTS 1000, data for 100",
         _file("short.pcd", lambda: pcd_header(1000, "binary")
               + three_planes(100).astype("<f4").tobytes()), "refused",
         message=("truncated binary data", "1000 points", "within point 100")),
    Case("xyz_too_few_columns", "XYZ whose line 7 has two columns",
         _file("short_row.xyz", lambda: "\n".join(
             r if i != 6 else "0.5 0.5" for i, r in enumerate(xyz_rows(three_planes(40)))).encode()),
         "refused", message=("line 7", "2 values")),
    Case("xyz_text_in_number", "XYZ whose line 5 has 'abc' for y",
         _file("text.xyz", lambda: "\n".join(
             r if i != 4 else "0.1 abc 0.3" for i, r in enumerate(xyz_rows(three_planes(40)))).encode()),
         "refused", message=("line 5", "'abc' is not a number")),
    Case("off_face_trailing_value", "OFF of 3000 points whose first face line is '3 0 1 2 400000000' "
         "(OpenMesh would read the value as the next face's vertex count)",
         _file("trailing.off", lambda: ("OFF\n3000 2 0\n" + "\n".join(xyz_rows(three_planes())) +
                                        "\n3 0 1 2 400000000\n3 0 1 2\n").encode()),
         "refused", message=("line 3003: face 0: values after its 3 vertex indices",)),
    Case("nonfinite_all", "binary PLY of 50 points, every one with a NaN or infinite coordinate",
         _file("nan_all.ply", lambda: ply_bytes(_nan_all())), "refused", by="core",
         message=("need at least 16 points with finite coordinates, got 0 of 50",),
         python_error="ValueError"),
    Case("nonfinite_some", "3000 points on three planes, 70 rows with NaN or +-inf",
         _file("nan_some.ply", lambda: ply_bytes(_nan_some())), "segments", nonfinite_rows=True,
         min_segments=3),
    Case("one_point", "a single point", _file("one.xyz", lambda: b"1 2 3\n"), "refused",
         by="core", message=("need at least 16 points", "got 1 of 1"), python_error="ValueError"),
    Case("two_points", "two points", _file("two.xyz", lambda: b"1 2 3\n4 5 6\n"), "refused",
         by="core", message=("need at least 16 points", "got 2 of 2"), python_error="ValueError"),
    Case("identical", "100 copies of one point",
         _file("same.ply", lambda: ply_bytes(np.tile([1.5, -2.0, 3.25], (100, 1)))), "refused",
         by="core", message=("all points are identical",), python_error="ValueError"),
    Case("collinear", "200 points on one line",
         _file("line.ply", lambda: ply_bytes(np.outer(np.linspace(0, 1, 200), [1, 2, -3]) + 5)),
         "refused", by="core", message=("all points lie on one line",), python_error="ValueError"),
    Case("coplanar", "2000 points on one tilted plane (valid: one segment)",
         _file("plane.ply", lambda: ply_bytes(coplanar())), "segments"),
    Case("dense_whole_cloud", "8000 points: a clump of radius 1e-3 and 10 points 1000 away; "
         "every neighbourhood holds the whole clump (64e6 pairs, under the limit)",
         _file("clump.ply", lambda: ply_bytes(clump_with_outliers(8000))), "segments"),
    Case("neighbour_limit", "a clump as above sized from this machine's memory so that its "
         "neighbour lists would need over twice the default limit (half the RAM)",
         _file("clump_big.ply", lambda: ply_bytes(clump_with_outliers(over_the_limit_count()))),
         "refused", by="core", message=("neighbour lists would need at least", "GiB allowed"),
         python_error="ValueError"),
    Case("neighbour_limit_lowered", "the 8000-point clump with max_neighbour_bytes=10**8 "
         "(Python only: neither the command line nor MeshLab has the option)",
         _file("clump.ply", lambda: ply_bytes(clump_with_outliers(8000))), "refused", by="core",
         message=("neighbour lists would need at least", "0.0931 GiB allowed"),
         python_error="ValueError", python_options={"max_neighbour_bytes": 10**8}, python_only=True),
    Case("offset_1e6", "three planes shifted by (1e6, -2e6, 3e6), float64 (valid)",
         _file("offset.ply", lambda: ply_bytes(three_planes() + [1e6, -2e6, 3e6], "<f8")),
         "segments", min_segments=3, meshlab_expect=("segments", ()),
         meshlab_why="MeshLab keeps float32 coordinates: at 1e6 their step is 0.06-0.25, so the "
                     "planes are coarse and the segments differ"),
    Case("huge_1e300", "three planes scaled by 1e300, float64",
         _file("huge.ply", lambda: ply_bytes(three_planes() * 1e300, "<f8")), "refused", by="core",
         message=("the points span", "rescale the cloud"), python_error="ValueError",
         meshlab_expect=("refused", ("got 0 of 3000",)),
         meshlab_why="MeshLab's float32 coordinates make 1e300 infinite"),
    Case("tiny_1e-13", "three planes scaled by 1e-13, float64 (spans 1.7e-13; valid)",
         _file("tiny.ply", lambda: ply_bytes(three_planes() * 1e-13, "<f8")), "segments",
         min_segments=3),
    Case("tiny_1e-101", "three planes scaled by 1e-101, float64",
         _file("tinier.ply", lambda: ply_bytes(three_planes() * 1e-101, "<f8")), "refused", by="core",
         message=("the points span", "rescale the cloud"), python_error="ValueError",
         meshlab_expect=("refused", ("all points are identical",)),
         meshlab_why="MeshLab's float32 coordinates make 1e-101 zero"),
    Case("far_outlier_1e200", "three planes and one point at 1e200, float64",
         _file("far.ply", lambda: ply_bytes(np.vstack([three_planes(), [[1e200, 0, 0]]]), "<f8")),
         "refused", by="core", message=("the points span", "rescale the cloud"),
         python_error="ValueError", meshlab_expect=("segments", ()),
         meshlab_why="MeshLab's float32 coordinates make 1e200 infinite: that point gets -1"),
    Case("non_utf8_name", "a valid cloud whose file name has the byte 0xff (cloud_\\xff.ply)",
         _named_ply(b"cloud_\xff.ply", three_planes), "segments", min_segments=3,
         meshlab_expect=("importer", ()),
         meshlab_why="meshlabserver decodes its arguments as UTF-8 (0xff becomes U+FFFD) and "
                     "does not find the file"),
    Case("non_utf8_name_garbage", "random bytes named bad_\\xff.ply",
         lambda folder: _write(folder, b"bad_\xff.ply", garbage()), "refused",
         message=("not a PLY file",)),
    Case("output_is_input", "-o names the input file", _file("in.ply", lambda: ply_bytes(three_planes())),
         "refused", by="output", message=("is the input file",), output="input"),
    Case("output_missing_folder", "-o in a folder that does not exist",
         _file("in.ply", lambda: ply_bytes(three_planes())), "refused", by="output",
         message=("does not exist",), output="missing-folder"),
    Case("output_exists", "-o names an existing file, no --force",
         _file("in.ply", lambda: ply_bytes(three_planes())), "refused", by="output",
         message=("exists (use --force to overwrite)",), output="existing"),
    Case("array_nonfinite_some", "segment() on a float32 array with NaN and inf rows",
         _array(lambda: _nan_some().astype(np.float32)), "segments", in_memory=True,
         nonfinite_rows=True, min_segments=3),
    Case("array_nonfinite_all", "segment() on an array of +-inf and NaN",
         _array(_nan_all), "refused", by="core", in_memory=True,
         message=("got 0 of 50",), python_error="ValueError"),
    Case("array_huge_1e300", "segment() on three planes times 1e300",
         _array(lambda: three_planes() * 1e300), "refused", by="core", in_memory=True,
         message=("rescale the cloud",), python_error="ValueError"),
]

BY_NAME = {c.name: c for c in CASES}


def write_inputs(folder: Path, cases: Sequence[Case] = CASES) -> Dict[str, bytes]:
    """Writes each case's input into folder/<case>/; returns {case: input path}."""
    inputs = {}
    for case in cases:
        d = os.fsencode(folder / case.name)
        if os.path.isdir(d):
            shutil.rmtree(d)
        os.makedirs(d)
        inputs[case.name] = case.make(d)
    return inputs


# ----------------------------------------------------------------------------- helpers


def signal_name(code: int) -> Optional[str]:
    """The signal a subprocess died from (negative return code), or None."""
    if code >= 0:
        return None
    try:
        return signal.Signals(-code).name
    except ValueError:
        return f"signal {-code}"


def listing(folder: bytes) -> Dict[bytes, bytes]:
    """Every file under folder with its contents (folders as b"<dir>")."""
    out = {}
    for dirpath, dirnames, filenames in os.walk(folder):
        for name in dirnames:
            out[os.path.relpath(os.path.join(dirpath, name), folder)] = b"<dir>"
        for name in filenames:
            path = os.path.join(dirpath, name)
            with open(path, "rb") as f:
                out[os.path.relpath(path, folder)] = f.read()
    return out


_PROGRESS = re.compile(r"^adaseg: [a-z ]+$")


def first_message(stderr: str) -> str:
    """The first line of stderr that is not a progress line ("adaseg: density")."""
    for line in stderr.splitlines():
        if line.strip() and not _PROGRESS.match(line):
            return line
    return ""


def find_cli() -> Optional[str]:
    path = os.environ.get("ADASEG_CLI") or str(ROOT / "build" / "core" / "adaseg")
    return path if os.path.isfile(path) and os.access(path, os.X_OK) else None


def find_meshlab() -> Tuple[Optional[str], str]:
    """(the plugin from the build, "") or (None, why MeshLab's column cannot run)."""
    plugin = os.environ.get("ADASEG_MESHLAB_PLUGIN") or str(
        ROOT / "build" / "plugin_meshlab" / "libfilter_adaseg.so")
    if not os.path.isfile(plugin):
        return None, f"the MeshLab plugin is not built ({plugin} missing; scripts/build with MeshLab's source)"
    if not os.path.exists("/usr/bin/meshlabserver"):
        return None, "meshlabserver not installed (apt-get install meshlab)"
    if shutil.which("xvfb-run") is None:
        return None, "xvfb-run not installed (apt-get install xvfb xauth)"
    return plugin, ""


# ----------------------------------------------------------------------------- command line


def run_cli(cases: Sequence[Case], work: Path, inputs: Dict[str, bytes], cli: str) -> Dict[str, Dict[str, Any]]:
    """adaseg segment IN -o OUT.ply for each case, each in a folder of its own."""
    results = {}
    for case in cases:
        if "cli" not in case.entry_points:
            continue
        results[case.name] = _run_cli_case(case, work, inputs[case.name], cli)
    return results


def _output_for(case: Case, out_dir: bytes, input_path: bytes) -> bytes:
    if case.output == "input":
        return input_path
    if case.output == "missing-folder":
        return os.path.join(out_dir, b"no_such_folder", b"out.ply")
    out = os.path.join(out_dir, b"out.ply")
    if case.output == "existing":
        with open(out, "wb") as f:
            f.write(b"keep me")
    return out


def _run_command(command: Sequence[bytes], case: Case, out_dir: bytes, input_path: bytes) -> Dict[str, Any]:
    """Runs COMMAND segment IN -o OUT for a case, OUT in a fresh out_dir: the outcome, its
    stderr, and what it left beside the output and the input (new_files: new in out_dir;
    changed_files: created, changed or removed in either folder)."""
    shutil.rmtree(out_dir, ignore_errors=True)
    os.makedirs(out_dir)
    out = _output_for(case, out_dir, input_path)
    folders = (out_dir, os.path.dirname(input_path))
    before = [listing(d) for d in folders]
    start = time.monotonic()
    try:
        run = subprocess.run([*command, b"segment", input_path, b"-o", out], capture_output=True,
                             timeout=TIMEOUT)
    except subprocess.TimeoutExpired:
        return {"outcome": "timeout", "seconds": TIMEOUT}
    seconds = time.monotonic() - start
    after = [listing(d) for d in folders]
    stderr = run.stderr.decode("utf-8", "surrogateescape")
    changed = [os.fsdecode(k) for b, a in zip(before, after) for k in set(a) | set(b) if a.get(k) != b.get(k)]
    died_of = signal_name(run.returncode)
    return {"outcome": "segmented" if run.returncode == 0 else "crashed" if died_of else "refused",
            "exit": run.returncode, "signal": died_of, "seconds": seconds,
            "message": first_message(stderr), "stderr": stderr,
            "input": os.fsdecode(input_path), "output": os.fsdecode(out),
            "new_files": sorted(os.fsdecode(k) for k in after[0] if k not in before[0]),
            "changed_files": sorted(changed)}


def _run_cli_case(case: Case, work: Path, input_path: bytes, cli: str) -> Dict[str, Any]:
    result = _run_command([os.fsencode(cli)], case, os.fsencode(work / "cli" / case.name), input_path)
    if result["outcome"] == "segmented":
        m = re.search(r"(\d+) segments", result["stderr"])
        result["segments"] = int(m.group(1)) if m else None
        if os.path.exists(os.fsencode(result["output"])):
            result.update(_labels_summary(os.fsencode(result["output"]), input_path))
    return result


def _labels_summary(out: bytes, input_path: bytes) -> Dict[str, Any]:
    """Reads a segmented output back with the module (label -1 where a coordinate was not
    finite in the input)."""
    import adaseg
    labels = adaseg.read(out)["label"]
    points = adaseg.read(input_path)["positions"]
    finite = np.all(np.isfinite(points), axis=1)
    return {"points": int(labels.size), "nonfinite": int((~finite).sum()),
            "nonfinite_unassigned": bool(np.all(labels[~finite] == -1)),
            "finite_unassigned": int((labels[finite] == -1).sum())}


# ----------------------------------------------------------------------------- Python

_PYTHON_RUNNER = r"""
import json, os, sys
import numpy as np
import adaseg
spec = json.loads(sys.argv[1])
path = bytes.fromhex(spec["path"])
out = {"stage": "read"}
try:
    if spec["in_memory"]:
        with open(path, "rb") as f:
            points = np.load(f)
    else:
        points = adaseg.read(path)["positions"]
    out["stage"] = "segment"
    r = adaseg.segment(points, **spec["options"])
    finite = np.all(np.isfinite(points), axis=1)
    out.update(outcome="segmented", segments=int(r.n_segments), points=int(r.labels.size),
               nonfinite=int((~finite).sum()),
               nonfinite_unassigned=bool(np.all(r.labels[~finite] == -1)),
               finite_unassigned=int((r.labels[finite] == -1).sum()))
except BaseException as e:
    out.update(outcome="refused", type=type(e).__name__,
               classes=[c.__name__ for c in type(e).__mro__], message=str(e))
sys.stdout.write(json.dumps(out))
"""


def run_python(cases: Sequence[Case], work: Path, inputs: Dict[str, bytes],
               python: str = sys.executable) -> Dict[str, Dict[str, Any]]:
    """adaseg.read then adaseg.segment (or segment on the array) in a subprocess per case;
    the output cases run the Python command line (python -m adaseg segment), which has the
    C++ command's output rules."""
    results = {}
    for case in cases:
        if "python" not in case.entry_points:
            continue
        path = inputs[case.name]
        start = time.monotonic()
        if case.output != "new":
            results[case.name] = _run_python_cli(case, work, path, python)
            continue
        spec = {"path": path.hex(), "in_memory": case.in_memory, "options": case.python_options}
        try:
            run = subprocess.run([python, "-c", _PYTHON_RUNNER, json.dumps(spec)],
                                 capture_output=True, timeout=TIMEOUT)
        except subprocess.TimeoutExpired:
            results[case.name] = {"outcome": "timeout", "seconds": TIMEOUT}
            continue
        result: Dict[str, Any] = {"exit": run.returncode, "signal": signal_name(run.returncode),
                                  "seconds": time.monotonic() - start,
                                  "stderr": run.stderr.decode("utf-8", "replace"),
                                  "input": os.fsdecode(path)}
        if run.returncode != 0:
            result["outcome"] = "crashed"
        else:
            result.update(json.loads(run.stdout))
        results[case.name] = result
    return results


def _run_python_cli(case: Case, work: Path, input_path: bytes, python: str) -> Dict[str, Any]:
    result = _run_command([os.fsencode(python), b"-m", b"adaseg"], case,
                          os.fsencode(work / "python-cli" / case.name), input_path)
    result["python_cli"] = True
    return result


# ----------------------------------------------------------------------------- MeshLab

# Every parameter of the filter at its default, in declaration order (meshlabserver asserts
# otherwise): the example script shipped with the plugin.
DEFAULT_SCRIPT = ROOT / "plugin_meshlab" / "self_adaptive_segmentation.mlx"


def run_meshlab(cases: Sequence[Case], work: Path, inputs: Dict[str, bytes], plugin: str,
                python: str = sys.executable) -> Dict[str, Dict[str, Any]]:
    """Every case in one xvfb-run (one X server): a private prefix that loads the plugin
    from the build (tests/meshlab/make-prefix), then meshlabserver -i IN -o OUT -m vc vq -s
    SCRIPT per case, run by this module's worker."""
    folder = work / "meshlab"
    shutil.rmtree(folder, ignore_errors=True)
    folder.mkdir(parents=True)
    prefix = folder / "prefix"
    subprocess.run([str(ROOT / "tests" / "meshlab" / "make-prefix"), str(prefix), plugin], check=True)
    shutil.copyfile(DEFAULT_SCRIPT, folder / "script.mlx")
    jobs = []
    for case in cases:
        if "meshlab" not in case.entry_points:
            continue
        out_dir = folder / case.name
        out_dir.mkdir()
        jobs.append({"case": case.name, "input": inputs[case.name].hex(),
                     "output": os.fsencode(out_dir / "out.ply").hex(), "log": str(out_dir / "meshlab.log")})
    (folder / "jobs.json").write_text(json.dumps({"server": str(prefix / "bin" / "meshlabserver"),
                                                  "script": str(folder / "script.mlx"), "jobs": jobs}))
    run = subprocess.run(["xvfb-run", "-a", "-s", "-screen 0 640x480x24", python, __file__,
                          "--meshlab-worker", str(folder / "jobs.json"), str(folder / "results.json")],
                         capture_output=True, text=True, timeout=TIMEOUT * len(jobs) + 60)
    if run.returncode != 0 or not (folder / "results.json").exists():
        raise RuntimeError(f"the MeshLab batch failed (exit {run.returncode}):\n{run.stdout}\n{run.stderr}")
    raw = json.loads((folder / "results.json").read_text())
    return {name: classify_meshlab(r) for name, r in raw.items()}


def _meshlab_worker(jobs_file: str, results_file: str) -> None:
    spec = json.loads(Path(jobs_file).read_text())
    results = {}
    for job in spec["jobs"]:
        out = bytes.fromhex(job["output"])
        start = time.monotonic()
        with open(job["log"], "wb") as log:
            try:
                run = subprocess.run([spec["server"], b"-i", bytes.fromhex(job["input"]), b"-o", out,
                                      b"-m", b"vc", b"vq", b"-s", spec["script"]],
                                     stdout=log, stderr=subprocess.STDOUT, timeout=TIMEOUT)
                code = run.returncode
            except subprocess.TimeoutExpired:
                code = None
        results[job["case"]] = {"exit": code, "seconds": time.monotonic() - start,
                                "log": Path(job["log"]).read_bytes().decode("utf-8", "replace"),
                                "output_exists": os.path.exists(out),
                                "leftovers": sorted(os.fsdecode(n) for n in os.listdir(os.path.dirname(out))
                                                    if n != b"meshlab.log" and os.path.join(os.path.dirname(out), n) != out)}
    Path(results_file).write_text(json.dumps(results))


_FILTER = "Self-Adaptive Segmentation: "


def _importer_reason(log: str) -> str:
    """What meshlabserver says about a file its importer did not load."""
    lines = log.splitlines()
    for line in lines:
        if "Assertion" in line or "terminate called" in line or "what()" in line:
            return line.strip()
    for line in lines:
        if line.startswith("MeshLabServer: Failed loading of"):
            return line.split(" from dir ")[0].replace("MeshLabServer: ", "")
        if line.startswith("Error encountered while opening file"):
            return "no importer for this file extension"  # meshlabserver's message for that case
        if "Opening Failure" in line or "Opening Error" in line or "Error details" in line:
            return line.strip()
    return next((line for line in reversed(lines) if line.strip()), "")


def classify_meshlab(r: Dict[str, Any]) -> Dict[str, Any]:
    """importer_refused / importer_crashed (MeshLab's own importer, before our filter ran),
    filter_refused (our filter's message), segmented, crashed (after the mesh was loaded:
    our filter's fault, or MeshLab's writer's) or timeout."""
    log = r["log"]
    out = dict(r)
    loaded = re.search(r"Mesh .* loaded has (\d+) vn", log)
    out["loaded_vertices"] = int(loaded.group(1)) if loaded else None
    code = r["exit"]
    out["signal"] = signal_name(code) if code is not None else None
    # The filter's log entries ("LOG: 2 Self-Adaptive Segmentation: ..."); meshlabserver
    # also prints progress texts without a line break before them.
    entries = [line.split(_FILTER, 1)[1] for line in log.splitlines()
               if line.startswith("LOG: ") and _FILTER in line]
    done = [m for m in entries if re.match(r"\d+ points, alpha .*, \d+ segments$", m)]
    last = next((line for line in reversed(log.splitlines()) if line.strip()), "")
    if code is None:
        out["outcome"] = "timeout"
        out["message"] = last
    elif not loaded:
        refused = "It was not possible to import mesh" in log and code == 255
        out["outcome"] = "importer_refused" if refused else "importer_crashed"
        out["message"] = _importer_reason(log)
    elif out["signal"] or code not in (0, 255):
        out["outcome"] = "crashed"
        out["message"] = last
    elif done and code == 0:
        out["outcome"] = "segmented"
        out["segments"] = int(re.search(r"(\d+) segments$", done[-1]).group(1))
        out["message"] = done[-1]
    elif entries and code == 255 and "Problem with filter" in log:
        out["outcome"] = "filter_refused"
        out["message"] = entries[-1]
    else:
        out["outcome"] = "unknown"
        out["message"] = last
    return out


# ----------------------------------------------------------------------------- the table


def _short(text: str, work: Path, limit: int = 240) -> str:
    for prefix in (str(work / "inputs") + "/", str(work) + "/"):
        text = text.replace(prefix, "")
    for name in sorted(BY_NAME, key=len, reverse=True):  # the case's own folders
        for folder in ("python-cli/", "cli/", "meshlab/", ""):
            text = text.replace(f"{folder}{name}/", "")
    text = text.replace("|", "\\|").replace("`", "'")
    text = text.encode("utf-8", "backslashreplace").decode("utf-8")
    return text if len(text) <= limit else text[: limit - 1] + "…"


def cell(entry: str, r: Optional[Dict[str, Any]], work: Path) -> str:
    if r is None:
        return "n/a"
    outcome = r["outcome"]
    if outcome == "timeout":
        return f"**timeout** ({TIMEOUT} s)"
    if entry == "meshlab":
        msg = _short(r.get("message", ""), work)
        loaded = r.get("loaded_vertices")
        return {"importer_refused": f"MeshLab's importer refused it: `{msg}`",
                "importer_crashed": f"MeshLab's importer died ({r.get('signal') or r['exit']}), "
                                    f"before our filter: `{msg}`",
                "filter_refused": f"loaded {loaded} vertices; filter: `{msg}`",
                "segmented": f"loaded {loaded} vertices; segments: {r.get('segments')}",
                "crashed": f"**crashed** ({r.get('signal') or r['exit']}): `{msg}`"}.get(
                    outcome, f"**{outcome}**: `{msg}`")
    if outcome == "crashed":
        return f"**crashed** ({r.get('signal') or r.get('exit')})"
    if outcome == "segmented":
        text = f"exit 0, segments: {r.get('segments')}" if entry == "cli" else f"segments: {r.get('segments')}"
        if r.get("nonfinite"):
            text += f"; the {r['nonfinite']} non-finite rows -1" if r.get("nonfinite_unassigned") else \
                "; **non-finite rows labelled**"
        return text
    if entry == "cli" or r.get("python_cli"):
        prefix = "`python -m adaseg`: " if r.get("python_cli") else ""
        return f"{prefix}exit {r['exit']}: `{_short(r['message'], work)}`"
    return f"{r['type']}: `{_short(r['message'], work)}`"


def markdown_table(results: Dict[str, Dict[str, Dict[str, Any]]], work: Path,
                   meshlab_note: str = "") -> str:
    rows = ["| case | input | CLI (`adaseg segment IN -o OUT.ply`) | Python (`adaseg.read` + `segment`) | MeshLab (meshlabserver + filter) |",
            "|---|---|---|---|---|"]
    for case in CASES:
        cells = []
        for entry in ("cli", "python", "meshlab"):
            if entry not in case.entry_points:
                cells.append("n/a")
            elif entry == "meshlab" and meshlab_note:
                cells.append(f"skipped: {meshlab_note}")
            else:
                cells.append(cell(entry, results.get(entry, {}).get(case.name), work))
        rows.append(f"| `{case.name}` | {case.what.replace('|', '/')} | " + " | ".join(cells) + " |")
    return "\n".join(rows) + "\n"


def run_all(work: Path, python: str = sys.executable) -> Tuple[Dict[str, Dict[str, Dict[str, Any]]], str]:
    """Writes the inputs under work/inputs and runs every entry point that is there."""
    inputs = write_inputs(work / "inputs")
    results: Dict[str, Dict[str, Dict[str, Any]]] = {}
    cli = find_cli()
    results["cli"] = run_cli(CASES, work, inputs, cli) if cli else {}
    results["python"] = run_python(CASES, work, inputs, python)
    plugin, why = find_meshlab()
    results["meshlab"] = run_meshlab(CASES, work, inputs, plugin, python) if plugin else {}
    return results, why


if __name__ == "__main__":
    if len(sys.argv) == 4 and sys.argv[1] == "--meshlab-worker":
        _meshlab_worker(sys.argv[2], sys.argv[3])
    else:
        sys.exit("usage: hostile_inputs.py --meshlab-worker JOBS.json RESULTS.json "
                 "(the table: scripts/hostile-inputs)")
