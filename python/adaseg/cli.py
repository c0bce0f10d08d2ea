"""The ``adaseg`` command (``python -m adaseg``), in Python over the bindings: the C++ command
line's ``segment``, ``evaluate`` and ``synthetic`` with the same flags, files and exit codes
(0 done, 1 error, 2 usage, 130 interrupted)."""

from __future__ import annotations

import argparse
import json
import math
import os
import signal
import sys
import tempfile
import time
from typing import Any, Dict, List, Optional, Sequence

from . import _core, _params, _progress
from . import io as _files
from ._segment import segment

EXIT_OK, EXIT_ERROR, EXIT_USAGE, EXIT_INTERRUPTED = 0, 1, 2, 130

DESCRIPTION = """\
adaseg: self-adaptive point-cloud segmentation (Fan et al. 2017).

IN: .ply (ASCII/binary), .pcd (ASCII/binary), .xyz/.txt/.csv, .off/.obj/.stl (mesh vertices),
.las/.laz (with laspy)."""


class UsageError(Exception):
    def __init__(self, message: str, parser: Optional[argparse.ArgumentParser] = None) -> None:
        super().__init__(message)
        self.parser = parser


class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> None:  # type: ignore[override]
        raise UsageError(message, self)


def _positive_whole(flag: str):
    def parse(text: str) -> int:
        try:
            value = float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"'{text}' is not a number") from None
        if not (value >= 1 and value == int(value)):
            raise argparse.ArgumentTypeError(f"{flag} must be a positive whole number")
        return int(value)
    return parse


def _number(text: str) -> float:
    try:
        return float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"'{text}' is not a number") from None


def _sigma(text: str) -> Any:
    return "auto" if text == "auto" else _number(text)


def _noise(text: str) -> float:
    value = _number(text)
    if not 0 <= value < 1:
        raise argparse.ArgumentTypeError("--noise is a fraction of the diagonal in [0, 1)")
    return value


def _add_segment_options(p: argparse.ArgumentParser) -> None:
    p.add_argument("input", metavar="IN", help="the point cloud")
    p.add_argument("--sigma", type=_sigma, default=_params.DEFAULT_SIGMA, metavar="S|auto",
                   help="normal threshold on the 1 - |cos| scale, 0 < S <= 1; smaller gives more "
                        "segments (default 0.005, about 5.7 degrees); auto: sigma-factor times "
                        "the cloud's own normal spread")
    p.add_argument("--threads", type=_positive_whole("--threads"), metavar="N",
                   help="worker threads (default: all cores)")
    p.add_argument("--stats", metavar="FILE.json",
                   help="alpha, sigma, segment sizes, seeds and seconds per stage")
    p.add_argument("--decision-graph", metavar="FILE",
                   help="the decision graph as SVG, and beside it FILE with .csv: "
                        "index,density,diversity,score,label,is_seed")
    p.add_argument("--ascii", action="store_true", help="write ASCII PLY (default: binary)")
    p.add_argument("-f", "--force", action="store_true", help="overwrite existing output files")
    p.add_argument("-q", "--quiet", action="store_true", help="no progress on stderr")
    a = p.add_argument_group("advanced (the paper's ambiguous readings; defaults measured, see docs/algorithm.md)")
    d = _core.Params()  # every default is the core's own
    a.add_argument("--normals", choices=_core.CHOICES["normal_method"], default=d.normal_method,
                   help=f"Eq. 8 solver, used with --relocation off (default {d.normal_method})")
    a.add_argument("--residual-scale", type=_number, default=d.residual_scale, metavar="X",
                   help=f"lambda = 1/(X alpha)^2 in Eqs. 8-9 (default {d.residual_scale:g})")
    a.add_argument("--reweighting", choices=_core.CHOICES["reweighting"], default=d.reweighting,
                   help=f"robust solver's weights (default {d.reweighting})")
    a.add_argument("--relocation", choices=_core.CHOICES["relocation"], default=d.relocation,
                   help=f"noise relocation, Eq. 9; its plane fit gives the normals (default {d.relocation})")
    a.add_argument("--curvature-gain", choices=_core.CHOICES["curvature_gain"], default=d.curvature_gain,
                   help=f"G in Eq. 12 (default {d.curvature_gain})")
    a.add_argument("--connectivity", choices=_core.CHOICES["connectivity"], default=d.connectivity,
                   help=f"reading of Sect. 4.2 (default {d.connectivity})")
    a.add_argument("--reference", choices=_core.CHOICES["normal_reference"], default=d.normal_reference,
                   help=f"normal compared with: current seed or segment's first (default {d.normal_reference})")
    a.add_argument("--small-segments", choices=_core.CHOICES["small_segments"], default=d.small_segments,
                   help=f"(default {d.small_segments})")
    a.add_argument("--min-segment", type=_number, default=d.min_segment_neighbourhoods, metavar="X",
                   help=f"small = fewer than X mean neighbourhoods (default {d.min_segment_neighbourhoods:g})")
    a.add_argument("--sigma-factor", type=_number, default=d.sigma_factor, metavar="X",
                   help=f"with --sigma auto: X times the normal spread (default {d.sigma_factor:g})")

def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(prog="adaseg", description=DESCRIPTION,
                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--version", action="version", version=f"adaseg {_core.__version__}")
    commands = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    commands.required = True
    seg = commands.add_parser("segment", help="segment a point cloud, write labels and colours")
    _add_segment_options(seg)
    seg.add_argument("-o", "--output", required=True, metavar="OUT.ply",
                     help="PLY with an int 'label' (-1: unassigned), a colour per segment and "
                          "every property of the input (clashing ones renamed input_*)")
    ev = commands.add_parser("evaluate", help="segment and compare with a per-point property")
    _add_segment_options(ev)
    ev.add_argument("-o", "--output", metavar="OUT.ply", help="also write the segmented cloud")
    ev.add_argument("--truth", required=True, metavar="NAME",
                    help="the per-point property holding the true parts")
    syn = commands.add_parser("synthetic", help="a test scene (planes, box, cylinder, sphere) "
                                                "with its true parts in the property 'part'")
    syn.add_argument("output", metavar="OUT.ply")
    syn.add_argument("--points", type=_positive_whole("--points"), default=20000, metavar="N")
    syn.add_argument("--noise", type=_noise, default=0.0, metavar="F")
    syn.add_argument("--seed", type=_positive_whole("--seed"), default=1, metavar="S")
    syn.add_argument("--ascii", action="store_true", help="write ASCII PLY (default: binary)")
    syn.add_argument("-f", "--force", action="store_true", help="overwrite an existing file")
    syn.add_argument("-q", "--quiet", action="store_true", help="print nothing")
    return parser


def _options(args: argparse.Namespace) -> Dict[str, Any]:
    return {
        "normal_method": args.normals, "residual_scale": args.residual_scale,
        "reweighting": args.reweighting,
        "relocation": args.relocation, "curvature_gain": args.curvature_gain,
        "connectivity": args.connectivity, "normal_reference": args.reference,
        "small_segments": args.small_segments, "min_segment_neighbourhoods": args.min_segment,
        "sigma_factor": args.sigma_factor,
    }


def _check_outputs(outputs: List[str], input_path: Optional[str], force: bool) -> None:
    """Before any work: never the input, never an existing file unless --force, and the
    folder must exist."""
    for out in outputs:
        if input_path and os.path.exists(out) and os.path.exists(input_path) \
                and os.path.samefile(out, input_path):
            raise RuntimeError(f"{out}: is the input file; choose another output")
        if os.path.exists(out) and not force:
            raise RuntimeError(f"{out}: exists (use --force to overwrite)")
        folder = os.path.dirname(out)
        if folder and not os.path.isdir(folder):
            raise RuntimeError(f"{out}: folder {folder} does not exist")


def _write_json_atomically(path: str, data: Dict[str, Any]) -> None:
    folder = os.path.dirname(os.path.abspath(path))
    descriptor, temporary = tempfile.mkstemp(prefix=".adaseg-", suffix=".tmp", dir=folder)
    try:
        with os.fdopen(descriptor, "w") as f:
            # As the C++ command line lays it out: one key a line, lists and objects inline.
            f.write("{\n" + ",\n".join(f"  {json.dumps(k)}: {json.dumps(v)}" for k, v in data.items())
                    + "\n}\n")
            f.flush()
            os.fsync(f.fileno())
        os.replace(temporary, path)
    except BaseException:
        if os.path.exists(temporary):
            os.unlink(temporary)
        raise


def _json_number(x: float) -> Any:
    return x if math.isfinite(x) else None


def _stats(args: argparse.Namespace, result: Any, seconds: float, ari: Optional[float]) -> Dict[str, Any]:
    sizes = result.segment_sizes()
    stats: Dict[str, Any] = {
        "input": args.input, "points": result.n_points, "finite_points": result.n_finite,
        "initial_radius": _json_number(result.initial_alpha), "radius": _json_number(result.alpha),
        "mean_neighbours": _json_number(result.mean_neighbours),
        "normal_spread": _json_number(result.normal_spread), "sigma": result.sigma,
        "sigma_automatic": result.sigma_automatic, "segments": result.n_segments,
        "unassigned": result.n_unassigned,
    }
    if ari is not None:
        stats["adjusted_rand_index"] = ari
    stats["segment_sizes"] = [int(s) for s in sizes]
    stats["seeds"] = [int(s) for s in result.seeds]
    stats["seconds"] = dict(result.timings)
    stats["total_seconds"] = seconds
    return stats


def _run_synthetic(args: argparse.Namespace, written: List[str]) -> int:
    _check_outputs([args.output], None, args.force)
    points, parts = _core.primitives_scene(args.points, args.noise, args.seed)
    _files.write(args.output, points.astype("float32"), ascii=args.ascii, part=parts)
    written.append(args.output)
    if not args.quiet:
        print(f"adaseg: wrote {args.output} ({args.points} points, 10 parts)", file=sys.stderr)
    return EXIT_OK


def _run_segment(args: argparse.Namespace, written: List[str]) -> int:
    try:
        params = _params.make_params(args.sigma, args.threads, _options(args))
    except (TypeError, ValueError) as error:
        raise UsageError(str(error)) from None
    outputs = [o for o in [args.output, args.stats] if o]
    graph_csv = ""
    if args.decision_graph:
        graph_csv = os.path.splitext(args.decision_graph)[0] + ".csv"
        outputs += [args.decision_graph, graph_csv]
    _check_outputs(outputs, args.input, args.force)

    start = time.monotonic()
    cloud = _files.read(args.input)
    positions = cloud.pop("positions")
    truth = None
    if args.command == "evaluate":
        if args.truth not in cloud:
            raise RuntimeError(f"{args.input}: has no property '{args.truth}'")
        truth = cloud[args.truth]
    progress: Any = None
    if not args.quiet:
        progress = True if sys.stderr.isatty() else _progress._LineReporter()
    options = _options(args)
    try:
        result = segment(positions, args.sigma, threads=args.threads, progress=progress, **options)
    except ValueError as error:
        raise RuntimeError(f"{args.input}: {error}") from None
    elapsed = time.monotonic() - start
    ari = None
    if truth is not None:
        ari = _core.adjusted_rand_index(truth.astype("int64").astype("int32"), result.labels)

    if args.output:
        _files.write(args.output, positions, result.labels, ascii=args.ascii, **cloud)
        written.append(args.output)
    if args.decision_graph:
        from . import _io
        _io.write_decision_graph(os.fsencode(args.decision_graph), os.fsencode(graph_csv),
                                 result.density, result.diversity, result.score, result.labels,
                                 result.seeds, "Decision graph: " + os.path.basename(args.input))
        written += [args.decision_graph, graph_csv]
    if args.stats:
        _write_json_atomically(args.stats, _stats(args, result, elapsed, ari))
        written.append(args.stats)

    if not args.quiet or args.command == "evaluate":
        stream = sys.stdout if args.command == "evaluate" else sys.stderr
        line = (f"adaseg: {result.n_points} points, alpha {result.alpha:.6g}, sigma {result.sigma:.6g}"
                f"{'' if params.sigma is not None else ' (automatic)'}, {result.n_segments} segments")
        if ari is not None:
            line += f", adjusted Rand index {ari:.6g}"
        print(f"{line}, {elapsed:.6g} s", file=stream)
    return EXIT_OK


def _raise_interrupt(signum: int, frame: Any) -> None:
    raise KeyboardInterrupt


def main(argv: Optional[Sequence[str]] = None) -> int:
    """Runs the command line; returns the exit code."""
    parser = build_parser()
    argv = list(sys.argv[1:] if argv is None else argv)
    written: List[str] = []
    previous_term = None
    try:
        try:
            args = parser.parse_args(argv)
        except SystemExit as exit_:  # --help, --version
            return int(exit_.code or 0)
        try:
            previous_term = signal.signal(signal.SIGTERM, _raise_interrupt)
        except ValueError:  # not the main thread
            previous_term = None
        if args.command == "synthetic":
            return _run_synthetic(args, written)
        return _run_segment(args, written)
    except UsageError as error:
        print(f"adaseg: {error}\n", file=sys.stderr)
        (error.parser or parser).print_usage(sys.stderr)
        return EXIT_USAGE
    except KeyboardInterrupt:
        what = "nothing was written" if not written else "wrote only " + ", ".join(written)
        print(f"\nadaseg: interrupted; {what}", file=sys.stderr)
        return EXIT_INTERRUPTED
    except (OSError, ValueError, RuntimeError, ImportError, TypeError) as error:
        print(f"adaseg: error: {error}", file=sys.stderr)
        return EXIT_ERROR
    finally:
        if previous_term is not None:
            signal.signal(signal.SIGTERM, previous_term)


def entry_point() -> None:
    """The console script."""
    sys.exit(main())
