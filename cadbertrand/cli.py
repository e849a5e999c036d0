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
from .errors import CadBertrandError
from .frenet import FrenetFrame, frenet
from .sources import atomic_write, dumps_records, load_curve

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
example:
  cadbertrand demo
"""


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
        description="The Frenet apparatus of the seed's Example 3.10 and of build123d's helix.",
        epilog=DEMO_EXAMPLE,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    p.set_defaults(func=_cmd_demo)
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
