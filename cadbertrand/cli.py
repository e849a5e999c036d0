"""The ``cadbertrand`` command line.

Exit status: 0 success, 1 a negative answer, 2 bad input or usage (a one-line
message on stderr, no traceback, no output file). JSON and ``example:paper-3.10``
inputs never import OCP or build123d.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import NoReturn

import numpy as np

from .curve import BSplineCurve
from .errors import CadBertrandError, InputFileError
from .frenet import FrenetFrame, frenet
from .sources import atomic_write, dumps_json, dumps_records, load_curve, save_curve

__all__ = ["main"]

CURVE_HELP = (
    "a curve: FILE.json, FILE.step[:INDEX] (0-based edge index, default 0), "
    "or example:NAME (paper-3.10, helix)"
)


class _Parser(argparse.ArgumentParser):
    """An argument parser whose usage errors are one line and exit with status 2."""

    def error(self, message: str) -> NoReturn:
        self.exit(2, f"{self.prog}: error: {message} (see --help)\n")


def _parameter(text: str) -> float | str:
    if text in ("start", "end"):
        return text
    try:
        return float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(
            f"not a parameter: {text!r} (a number, 'start' or 'end')"
        ) from None


def _positive_int(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        value = 0
    if value < 1:
        raise argparse.ArgumentTypeError(f"not a positive integer: {text!r}")
    return value


def resolve_parameters(
    curve: BSplineCurve, at: Sequence[float | str] | None, samples: int | None, default: int = 5
) -> np.ndarray:
    """The parameters named by ``--at`` (numbers, ``start``, ``end``) and ``--samples``."""
    a, b = curve.domain
    values = [a if v == "start" else b if v == "end" else float(v) for v in at or []]
    if samples is not None or not values:
        n = samples if samples is not None else default
        values.extend(np.linspace(a, b, n).tolist() if n > 1 else [a])
    return np.asarray(values, dtype=float)


def _fmt_vec(v: np.ndarray) -> str:
    if not np.all(np.isfinite(v)):
        return "undefined"
    return "(" + ", ".join(f"{x + 0.0: .9g}" for x in v) + ")"


def _fmt_num(x: float) -> str:
    return f"{x:.12g}" if np.isfinite(x) else "undefined"


def format_frames(frame: FrenetFrame) -> str:
    """A readable table: one block per parameter."""
    lines = []
    for i, t in enumerate(np.atleast_1d(frame.t)):
        note = ""
        if not frame.regular[i]:
            note = "  (zero speed: the frame is undefined)"
        elif not frame.valid[i]:
            note = "  (zero curvature: normal, binormal and torsion are undefined)"
        lines.append(f"t = {t:.12g}{note}")
        for name in ("point", "tangent", "normal", "binormal"):
            lines.append(f"  {name:<10} {_fmt_vec(getattr(frame, name)[i])}")
        lines.append(f"  {'curvature':<10} {_fmt_num(frame.curvature[i])}")
        lines.append(f"  {'torsion':<10} {_fmt_num(frame.torsion[i])}")
    return "\n".join(lines)


def _cmd_frame(args: argparse.Namespace) -> int:
    curve = load_curve(args.curve)
    u = resolve_parameters(curve, args.at, args.samples)
    frame = frenet(curve, u, method=args.method)
    text = dumps_records(frame.records()) if args.json else format_frames(frame)
    emit(text, args.output)
    return 0


def emit(text: str, output: str | None) -> None:
    """Print ``text``, or write it (atomically) to ``output`` when given."""
    if output is None:
        print(text)
        return

    def write(tmp: str) -> None:
        Path(tmp).write_text(text + "\n", encoding="utf-8")

    atomic_write(output, write)


def _cmd_demo(args: argparse.Namespace) -> int:
    from .demo import run_demo

    return run_demo(args)


FRAME_EXAMPLE = """\
examples:
  cadbertrand frame example:paper-3.10 --at 0 --at 0.5 --at end
  cadbertrand frame part.step:1 --samples 11 --json -o frames.json
"""

DEMO_EXAMPLE = """\
examples:
  cadbertrand demo
  cadbertrand demo -o /tmp/bertrand
"""


def _point(text: str) -> tuple[float, float, float]:
    try:
        values = tuple(float(v) for v in text.split(","))
    except ValueError:
        values = ()
    if len(values) != 3:
        raise argparse.ArgumentTypeError(f"not a point X,Y,Z: {text!r}")
    return values  # type: ignore[return-value]


def _curve_output(path: str) -> str:
    """Check an output path's kind before any work is done."""
    if Path(path).suffix.lower() not in (".json", ".step", ".stp"):
        raise InputFileError(f"{path}: the output must be a .json or .step file")
    return path


def write_curve(curve: BSplineCurve, path: str, name: str) -> None:
    """Write one curve as JSON (the core format) or as a named edge in a STEP file."""
    if Path(path).suffix.lower() == ".json":
        save_curve(curve, path)
        return
    from .occ import to_occ_edge, write_step

    write_step(path, [(name, to_occ_edge(curve))])


def _cmd_pair(args: argparse.Namespace) -> int:
    from .bertrand import pair_at

    out = _curve_output(args.output)
    curve = load_curve(args.curve)
    through = None
    if args.through:
        through = args.through[0] if len(args.through) == 1 else args.through
    at = args.at[0] if len(args.at) == 1 else args.at
    mate = pair_at(curve, at, theta=args.theta, k=args.k, offset=args.offset, through=through)
    u = resolve_parameters(curve, args.at, None)
    f1, f2 = frenet(curve, u), frenet(mate, u)
    moved = curve.translated(f2.point[0] - f1.point[0])  # the default template (Thm 3.9)
    changed = np.flatnonzero(np.any(mate.control_points != moved.control_points, axis=1))
    write_curve(mate, out, "bertrand-pair")
    for i, t in enumerate(u):
        ang = float(
            np.arctan2(
                np.linalg.norm(np.cross(f1.normal[i], f2.normal[i])), f1.normal[i] @ f2.normal[i]
            )
        )
        print(
            f"t = {t:.12g}: second curve through {_fmt_vec(f2.point[i])}, "
            f"angle between the normals {ang:.3g} rad"
        )
    print(f"control points chosen (the rest are the first curve's, translated): {changed.tolist()}")
    print(f"wrote {out}")
    return 0


def _cmd_mate(args: argparse.Namespace) -> int:
    import warnings

    from .mate import bertrand_mate

    out = _curve_output(args.output)
    curve = load_curve(args.curve)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)  # they are in the report
        mate, report = bertrand_mate(curve, args.distance, args.tol)
    write_curve(mate, out, "bertrand-mate")
    if args.json:
        print(dumps_json({**report.to_dict(), "output": out}))
        return 0
    c = report.classification
    print(
        f"curve: {c.kind.value}" + (f" (a = {c.a:.9g}, b = {c.b:.9g})" if c.a is not None else "")
    )
    print(
        f"Bertrand pair at distance {report.distance:g}: "
        f"{'yes' if report.is_bertrand_pair else 'no'}"
    )
    print(f"mate: degree {report.degree}, {report.n_control_points} control points")
    print(
        f"max deviation from alpha + {report.distance:g} N: {report.max_deviation:.3g} "
        f"(tol {report.tol:g}, {report.check_samples} check points)"
    )
    print(f"max angle between the normals: {report.max_normal_angle:.3g} rad")
    for note in report.warnings:
        print(f"warning: {note}")
    print(f"wrote {out}")
    return 0


def _cmd_check(args: argparse.Namespace) -> int:
    from .mate import check_pair

    a, b = load_curve(args.a), load_curve(args.b)
    res = check_pair(a, b, tol=args.tol, samples=args.samples, angle_tol=args.angle_tol)
    if args.json:
        print(dumps_json(res.to_dict()))
    else:
        print(f"Bertrand pair: {'yes' if res.is_pair else 'no'} ({res.samples} samples)")
        print(f"  normal line of A misses B by at most {res.max_miss:.3g} (tol {res.tol:g})")
        print(f"  max angle between the normals: {res.max_normal_angle:.3g} rad")
        print(f"  distance along the normal: {res.distance_min:.9g} .. {res.distance_max:.9g}")
        print(f"  angle between the tangents: {res.angle_min:.9g} .. {res.angle_max:.9g} rad")
    return 0 if res.is_pair else 1


PAIR_EXAMPLE = """\
examples:
  # the seed's Example 3.10, corrected: theta = 0, k = 1, through (4,0,3)
  cadbertrand pair example:paper-3.10 --at start --k 1 --through 4,0,3 -o pair.json
  cadbertrand pair part.step:0 --at 0.4 --theta 0.7 --offset 2 -o pair.step
"""

MATE_EXAMPLE = """\
example:
  cadbertrand mate example:helix --distance 1 -o mate.step
"""

CHECK_EXAMPLE = """\
example:
  cadbertrand mate example:helix --distance 1 -o mate.json
  cadbertrand check example:helix mate.json     # exit 0: a Bertrand pair
"""


def _add_pair_commands(sub: argparse._SubParsersAction) -> None:
    raw = argparse.RawDescriptionHelpFormatter
    p = sub.add_parser(
        "pair",
        help="a second curve forming a Bertrand pair at given parameters",
        description="Choose control points of a second curve so the two share their principal "
        "normal at the given parameters (seed Thms 3.6-3.9, erratum E4 mended).",
        epilog=PAIR_EXAMPLE,
        formatter_class=raw,
    )
    p.add_argument("curve", metavar="CURVE", help=CURVE_HELP)
    p.add_argument(
        "--at",
        action="append",
        type=_parameter,
        metavar="T",
        required=True,
        help="contact parameter: start, end or a number; repeat for more (one per span)",
    )
    p.add_argument(
        "--theta",
        type=float,
        default=0.0,
        metavar="RAD",
        help="turn of the second tangent in the rectifying plane (default 0)",
    )
    p.add_argument("--k", type=float, default=0.0, help="the free coefficient k (default 0)")
    where = p.add_mutually_exclusive_group()
    where.add_argument(
        "--offset",
        type=float,
        default=0.0,
        metavar="D",
        help="the second curve passes through alpha(t) + D N(t) (default 0)",
    )
    where.add_argument(
        "--through",
        type=_point,
        action="append",
        metavar="X,Y,Z",
        help="the point the second curve passes through (one per --at)",
    )
    p.add_argument("-o", "--output", required=True, metavar="OUT", help="OUT.json or OUT.step")
    p.set_defaults(func=_cmd_pair)

    p = sub.add_parser(
        "mate",
        help="the whole-curve Bertrand mate alpha + D N, with a report",
        description="Fit the mate alpha(t) + D N(t) within a tolerance, measure it, and say "
        "whether the curve is planar, a circular helix, a Bertrand curve or none.",
        epilog=MATE_EXAMPLE,
        formatter_class=raw,
    )
    p.add_argument("curve", metavar="CURVE", help=CURVE_HELP)
    p.add_argument(
        "--distance",
        type=float,
        required=True,
        metavar="D",
        help="signed distance along the principal normal",
    )
    p.add_argument("--tol", type=float, default=1e-6, help="fitting tolerance (default 1e-6)")
    p.add_argument("-o", "--output", required=True, metavar="OUT", help="OUT.json or OUT.step")
    p.add_argument("--json", action="store_true", help="print the report as JSON")
    p.set_defaults(func=_cmd_mate)

    p = sub.add_parser(
        "check",
        help="decide whether two curves form a Bertrand pair",
        description="Sample A, find where each normal line meets B, and measure how parallel "
        "the normals are and how constant the distance and the tangent angle stay. "
        "Exit 0 for a pair, 1 for not.",
        epilog=CHECK_EXAMPLE,
        formatter_class=raw,
    )
    p.add_argument("a", metavar="A", help=CURVE_HELP)
    p.add_argument("b", metavar="B", help="the second curve, as A")
    p.add_argument(
        "--samples",
        type=_positive_int,
        default=101,
        metavar="N",
        help="parameters of A to examine (default 101)",
    )
    p.add_argument("--tol", type=float, default=1e-6, help="distance tolerance (default 1e-6)")
    p.add_argument(
        "--angle-tol",
        type=float,
        default=1e-4,
        metavar="RAD",
        help="angle tolerance (default 1e-4)",
    )
    p.add_argument("--json", action="store_true", help="print the numbers as JSON")
    p.set_defaults(func=_cmd_check)


class Progress:
    """Progress on stderr when it is a terminal; silent when piped or redirected."""

    def __init__(self, total: int, label: str) -> None:
        self.total, self.label, self.done = total, label, 0
        self.live = sys.stderr.isatty()

    def step(self, what: str) -> None:
        self.done += 1
        if self.live:
            sys.stderr.write(f"\r{self.label}: {self.done}/{self.total} {what[:50]:<50}")
            sys.stderr.flush()

    def close(self) -> None:
        if self.live:
            sys.stderr.write("\r" + " " * (len(self.label) + 60) + "\r")
            sys.stderr.flush()


EXPORT_KINDS = (".step", ".stp", ".stl", ".png")


def _cmd_export(args: argparse.Namespace) -> int:
    out = args.output
    kind = Path(out).suffix.lower()
    if kind not in EXPORT_KINDS:
        raise InputFileError(f"{out}: the output must be a .step, .stl or .png file")
    if args.strip and len(args.curves) != 2:
        raise InputFileError(
            f"--strip takes two curves, the curve and its mate; got {len(args.curves)}"
        )
    if args.tube is not None and not (np.isfinite(args.tube) and args.tube > 0):
        raise InputFileError(f"--tube takes a positive radius, got {args.tube!r}")
    if kind == ".stl" and args.tube is None and not args.strip:
        raise InputFileError(
            "an STL file holds surfaces, and curves have none: add --tube R or --strip"
        )
    steps = len(args.curves) + (len(args.curves) if args.tube is not None else 0) + int(args.strip)
    progress = Progress(steps, "export")
    curves, names = [], []
    for source in args.curves:
        curves.append(load_curve(source))
        names.append(_display_name(source, len(names)))
        progress.step(source)
    if kind == ".png":
        from .plot import plot_curves

        size = plot_curves(out, curves, names, normals_between=(0, 1) if args.strip else None)
        progress.close()
        print(f"wrote {out} ({size[0]} x {size[1]} pixels)")
        return 0
    from .occ import to_occ_edge, write_step
    from .shapes import bertrand_strip, tube, write_stl

    shapes: list[tuple[str, object]] = []
    if kind != ".stl":
        shapes += [(name, to_occ_edge(c)) for name, c in zip(names, curves, strict=True)]
    if args.tube is not None:
        for name, c in zip(names, curves, strict=True):
            shapes.append((f"{name}-tube", tube(c, args.tube)))
            progress.step(f"tube {name}")
    if args.strip:
        shapes.append(("bertrand-strip", bertrand_strip(curves[0], curves[1])))
        progress.step("strip")
    if kind == ".stl":
        scale = max(c.scale for c in curves)
        deflection = 0.02 * args.tube if args.tube is not None else 1e-3 * scale
        write_stl(out, [s for _, s in shapes], deflection)
    else:
        write_step(out, shapes)
    progress.close()
    print(f"wrote {out}: " + ", ".join(name for name, _ in shapes))
    return 0


def _display_name(source: str, index: int) -> str:
    if source.startswith("example:"):
        return source[len("example:") :]
    stem = Path(source.split(":")[0] if ".st" in source.lower() else source).stem
    return stem or f"curve-{index}"


EXPORT_EXAMPLE = """\
examples:
  cadbertrand mate example:helix --distance 1 -o mate.json
  cadbertrand export example:helix mate.json -o pair.step --tube 0.2 --strip
  cadbertrand export example:helix mate.json -o pair.stl --tube 0.2 --strip
  cadbertrand export example:helix mate.json -o pair.png --strip
"""


def _add_export_command(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "export",
        help="curves, tubes and the Bertrand strip to STEP, STL or PNG",
        description="Write curves as named STEP edges, tubes around them as solids, the "
        "ruled strip of common normals between a curve and its mate as a face, or a "
        "picture. STL needs a surface: --tube or --strip.",
        epilog=EXPORT_EXAMPLE,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    p.add_argument("curves", nargs="+", metavar="CURVE", help=CURVE_HELP)
    p.add_argument(
        "-o", "--output", required=True, metavar="OUT", help="OUT.step, OUT.stl or OUT.png"
    )
    p.add_argument(
        "--tube",
        type=float,
        metavar="R",
        help="add a solid tube of radius R around each curve (corrected-Frenet sweep)",
    )
    p.add_argument(
        "--strip",
        action="store_true",
        help="add the ruled strip between two curves (the curve and its mate)",
    )
    p.set_defaults(func=_cmd_export)


def build_parser() -> argparse.ArgumentParser:
    """The argument parser with every subcommand."""
    parser = _Parser(
        prog="cadbertrand",
        description="Frenet apparatus and Bertrand mates of B-spline curves.",
    )
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)

    p = sub.add_parser(
        "frame",
        help="the Frenet apparatus of a curve",
        description="Tangent, normal, binormal, curvature and torsion at parameters of a curve.",
        epilog=FRAME_EXAMPLE,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    p.add_argument("curve", metavar="CURVE", help=CURVE_HELP)
    p.add_argument(
        "--at",
        action="append",
        type=_parameter,
        metavar="T",
        help="a parameter (a number, 'start' or 'end'); repeat for more",
    )
    p.add_argument(
        "--samples",
        type=_positive_int,
        metavar="N",
        help="N evenly spaced parameters over the domain, ends included (default 5 "
        "when no --at is given)",
    )
    p.add_argument(
        "--method",
        choices=["derivatives", "closed-form"],
        default="derivatives",
        help="vectorized derivatives (default) or the seed's closed forms (Thms 3.3-3.5)",
    )
    p.add_argument("--json", action="store_true", help="print JSON records instead of a table")
    p.add_argument("-o", "--output", metavar="OUT", help="write to OUT instead of printing")
    p.set_defaults(func=_cmd_frame)

    p = sub.add_parser(
        "demo",
        help="run the demonstration",
        description="The seed's Example 3.10 with its corrected Bertrand pair (erratum E5), and "
        "build123d's helix with its mate at distance 1, tubes and the strip of common normals; "
        "JSON, STEP, STL and PNG files are written into DIR.",
        epilog=DEMO_EXAMPLE,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    p.add_argument(
        "-o",
        "--output",
        default="cadbertrand-demo",
        metavar="DIR",
        help="the folder to write into (default ./cadbertrand-demo)",
    )
    p.set_defaults(func=_cmd_demo)
    _add_pair_commands(sub)
    _add_export_command(sub)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; return the exit status."""
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        return int(args.func(args))
    except CadBertrandError as exc:
        print(f"cadbertrand {args.command}: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:  # pragma: no cover - interactive only
        print("cadbertrand: interrupted", file=sys.stderr)
        return 130


def entry_point() -> None:  # pragma: no cover - the console script
    """The ``cadbertrand`` console script."""
    sys.exit(main())
