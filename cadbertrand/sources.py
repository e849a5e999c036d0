"""Reading and writing curves: JSON files, STEP files and the built-in examples.

``load_curve`` is the one entry point the CLI and scripts use. JSON and the
numpy-only example never import a CAD kernel; STEP files and ``example:helix``
load OCP (and build123d for the helix) on demand.
"""

from __future__ import annotations

import json
import math
import os
import stat
from collections import OrderedDict
from collections.abc import Callable, Mapping
from pathlib import Path
from typing import Any

import numpy as np

from .checks import fmt, guarded, require_curve
from .curve import BSplineCurve
from .errors import ArgumentTypeError, CadBertrandError, CurveError, InputFileError, RangeError
from .outputs import Output, check_output, write_output

__all__ = ["EXAMPLES", "atomic_write", "dumps_json", "dumps_records", "load_curve", "save_curve"]


def _paper_3_10() -> BSplineCurve:
    """The seed's Example 3.10: a cubic Bezier curve as an open B-spline on [0, 1]."""
    return BSplineCurve(
        3,
        [0, 0, 0, 0, 1, 1, 1, 1],
        [[4, 2, 2], [2, 1, 4], [3, 4, 1], [3, 5, 5]],
    )


def _helix() -> BSplineCurve:
    """build123d's ``Helix(pitch=5, height=20, radius=3)`` (a degree-12 B-spline)."""
    try:
        import build123d
    except ImportError:  # pragma: no cover - the extra is part of the test set-up
        raise InputFileError(
            "example:helix needs build123d: pip install 'cadbertrand[build123d]'"
        ) from None
    from .occ import from_occ

    return from_occ(build123d.Helix(pitch=5, height=20, radius=3))


#: The built-in examples, by name (``example:NAME``).
EXAMPLES: dict[str, Callable[[], BSplineCurve]] = {
    "paper-3.10": _paper_3_10,
    "helix": _helix,
}


#: The largest JSON curve file read (bytes): 200,000 control points take about 15 MB.
MAX_JSON_BYTES = 256 * 1024 * 1024
_FLOAT_MAX = float(np.finfo(np.float64).max)


def _reject_constant(name: str) -> float:
    raise ValueError(f"{name} is not a number JSON allows")


def _json_int(text: str) -> int:
    value = int(text)
    if abs(value) > _FLOAT_MAX:
        raise ValueError(f"the integer {fmt(value)} is beyond the float range")
    return value


def _json_float(text: str) -> float:
    value = float(text)
    if not math.isfinite(value):
        raise ValueError(f"the number {text[:24]} is beyond the float range")
    return value


def _regular_file(path: Path, what: str) -> os.stat_result:
    """``path``'s status, refusing a missing path or one that is not a regular file."""
    try:
        st = path.stat()
    except FileNotFoundError:
        raise InputFileError(f"{path}: no such file") from None
    except OSError as exc:
        raise InputFileError(f"{path}: cannot read ({exc.strerror})") from None
    if not stat.S_ISREG(st.st_mode):
        raise InputFileError(f"{path}: not a regular file; {what} is read from a file")
    return st


def _read_json(path: Path) -> Any:
    st = _regular_file(path, "a curve")
    if st.st_size > MAX_JSON_BYTES:
        raise InputFileError(
            f"{path}: {st.st_size} bytes, more than the {MAX_JSON_BYTES} a curve file may hold"
        )
    try:
        with path.open("rb") as f:
            raw = f.read(MAX_JSON_BYTES + 1)
        if len(raw) > MAX_JSON_BYTES:
            raise InputFileError(f"{path}: more than the {MAX_JSON_BYTES} bytes a curve may hold")
        text = raw.decode("utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        reason = exc.strerror if isinstance(exc, OSError) and exc.strerror else exc
        raise InputFileError(f"{path}: cannot read ({reason})") from None
    try:
        return json.loads(
            text,
            parse_constant=_reject_constant,
            parse_int=_json_int,
            parse_float=_json_float,
        )
    except RecursionError:
        raise InputFileError(f"{path}: malformed JSON (nested too deeply)") from None
    except ValueError as exc:
        raise InputFileError(f"{path}: malformed JSON ({exc})") from None


def _split_step_selector(source: str) -> tuple[str, int | None]:
    head, sep, tail = source.rpartition(":")
    if sep and head.lower().endswith((".step", ".stp")):
        if not (tail.isascii() and tail.isdigit()):
            raise InputFileError(
                f"{source}: the edge selector after ':' must be an index >= 0 "
                "(ASCII digits)"
            )
        return head, int(tail)
    return source, None


@guarded
def load_curve(source: str | os.PathLike[str] | Mapping[str, Any]) -> BSplineCurve:
    """Load a curve from wherever a user has one.

    Parameters
    ----------
    source
        * a dict in the JSON format (``degree``, ``knots``, ``control_points``,
          optional ``weights``);
        * a path to such a ``.json`` file;
        * a path to a STEP file (``.step``/``.stp``), optionally with ``:INDEX``
          selecting an edge by its 0-based index among the file's distinct edges
          (``part.step:2``; default the first, index 0);
        * ``example:NAME`` for a built-in example (see :data:`EXAMPLES`).

    Raises
    ------
    CurveError, InputFileError
        With a message that names the problem.
    """
    if isinstance(source, Mapping):
        return BSplineCurve.from_dict(source)
    if not isinstance(source, (str, os.PathLike)):
        raise ArgumentTypeError(
            f"a curve source is a path, 'example:NAME' or a dict, got {type(source).__name__}"
        )
    text = os.fspath(source)
    if not isinstance(text, str):
        raise ArgumentTypeError("a curve source path must be text, not bytes")
    if text.startswith("example:"):
        name = text[len("example:") :]
        if name not in EXAMPLES:
            raise InputFileError(
                f"unknown example {name!r}; known examples: {', '.join(sorted(EXAMPLES))}"
            )
        return EXAMPLES[name]()
    path_text, index = _split_step_selector(text)
    path = Path(path_text)
    suffix = path.suffix.lower()
    if suffix == ".json":
        data = _read_json(path)
        try:
            return BSplineCurve.from_dict(data)
        except CurveError as exc:
            raise CurveError(f"{path}: {exc}") from None
    if suffix in (".step", ".stp"):
        return _load_step(path, 0 if index is None else index)
    raise InputFileError(
        f"{text}: unknown curve source; give a .json or .step file or example:NAME"
    )


#: STEP files read in this process, by path, device, inode, size and modification
#: time: one read serves every edge query until the file changes.
_STEP_CACHE: OrderedDict[tuple[Any, ...], list[Any]] = OrderedDict()
_STEP_CACHE_SIZE = 4


def _step_edges(path: Path) -> list[Any]:
    st = _regular_file(path, "a STEP file")
    key = (os.path.realpath(path), st.st_dev, st.st_ino, st.st_size, st.st_mtime_ns)
    if key in _STEP_CACHE:
        _STEP_CACHE.move_to_end(key)
        return _STEP_CACHE[key]
    from .occ import read_step_edges

    edges = read_step_edges(str(path))
    _STEP_CACHE[key] = edges
    while len(_STEP_CACHE) > _STEP_CACHE_SIZE:
        _STEP_CACHE.popitem(last=False)
    return edges


def _load_step(path: Path, index: int) -> BSplineCurve:
    from .occ import from_occ

    edges = _step_edges(path)
    if not edges:
        raise InputFileError(f"{path}: the STEP file holds no edges")
    if index >= len(edges):
        raise InputFileError(
            f"{path}: edge index {index} is out of range; the file has {len(edges)} "
            f"edges (0-{len(edges) - 1})"
        )
    try:
        return from_occ(edges[index])
    except CadBertrandError as exc:
        raise CurveError(f"{path}:{index}: {exc}") from None


def atomic_write(path: str | os.PathLike[str] | Output, write: Callable[[str], None]) -> None:
    """Write a file by the output rules of :mod:`cadbertrand.outputs`: ``write`` fills a
    temporary file, which replaces a regular ``path`` atomically (or is written through
    to a stream such as ``/dev/null``); on any failure nothing is left behind.

    Raises
    ------
    InputFileError
        If the target cannot be written or may not be replaced (a folder, a socket).
    """
    write_output(path if isinstance(path, Output) else check_output(path), write)


def dumps_json(data: Any) -> str:
    """JSON text with NaN and infinities refused (they are not JSON).

    Raises
    ------
    RangeError
        If a number is NaN or infinite: such a result is refused, never written.
    """
    try:
        return json.dumps(data, indent=2, allow_nan=False)
    except ValueError:
        raise RangeError("a result is not finite (NaN or an overflow); nothing written") from None


def dumps_records(records: list[dict[str, Any]]) -> str:
    """A JSON list with one record a line (NaN refused: undefined values are ``null``)."""
    try:
        body = ",\n".join("  " + json.dumps(r, allow_nan=False) for r in records)
    except ValueError:
        raise RangeError("a result is not finite (NaN or an overflow); nothing written") from None
    return "[\n" + body + "\n]" if records else "[]"


@guarded
def save_curve(curve: BSplineCurve, path: str | os.PathLike[str] | Output) -> None:
    """Write ``curve`` as a JSON file (by the output rules: atomically for a file)."""
    require_curve(curve)
    text = dumps_json(curve.to_dict()) + "\n"

    def write(tmp: str) -> None:
        Path(tmp).write_text(text, encoding="utf-8")

    atomic_write(path, write)
