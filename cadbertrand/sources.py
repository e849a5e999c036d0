"""Reading and writing curves: JSON files, STEP files and the built-in examples.

``load_curve`` is the one entry point the CLI and scripts use. JSON and the
numpy-only example never import a CAD kernel; STEP files and ``example:helix``
load OCP (and build123d for the helix) on demand.
"""

from __future__ import annotations

import json
import os
import tempfile
from collections.abc import Callable, Mapping
from pathlib import Path
from typing import Any

from .curve import BSplineCurve
from .errors import CadBertrandError, CurveError, InputFileError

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


def _reject_constant(name: str) -> float:
    raise ValueError(f"{name} is not a number JSON allows")


def _read_json(path: Path) -> Any:
    try:
        text = path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise InputFileError(f"{path}: no such file") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise InputFileError(f"{path}: cannot read ({exc})") from None
    try:
        return json.loads(text, parse_constant=_reject_constant)
    except ValueError as exc:
        raise InputFileError(f"{path}: malformed JSON ({exc})") from None


def _split_step_selector(source: str) -> tuple[str, int | None]:
    head, sep, tail = source.rpartition(":")
    if sep and head.lower().endswith((".step", ".stp")):
        if not tail.isdigit():
            raise InputFileError(f"{source}: the edge selector after ':' must be an index >= 0")
        return head, int(tail)
    return source, None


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
    text = os.fspath(source)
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


def _load_step(path: Path, index: int) -> BSplineCurve:
    if not path.is_file():
        raise InputFileError(f"{path}: no such file")
    from .occ import from_occ, read_step_edges

    edges = read_step_edges(str(path))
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


def atomic_write(path: str | os.PathLike[str], write: Callable[[str], None]) -> None:
    """Write a file atomically: ``write`` fills a temporary file beside ``path``,
    which then replaces ``path``. On any failure nothing is left behind.

    Raises
    ------
    InputFileError
        If the directory does not exist or cannot be written.
    """
    target = Path(path)
    folder = target.parent if str(target.parent) else Path(".")
    if not folder.is_dir():
        raise InputFileError(f"{target}: cannot write, no such directory {folder}")
    try:
        fd, tmp = tempfile.mkstemp(prefix=f".{target.name}.", suffix=target.suffix, dir=folder)
    except OSError as exc:
        raise InputFileError(f"{target}: cannot write ({exc.strerror})") from None
    os.close(fd)
    try:
        os.chmod(tmp, 0o644)
        write(tmp)
        os.replace(tmp, target)
    except OSError as exc:
        raise InputFileError(f"{target}: cannot write ({exc.strerror or exc})") from None
    finally:
        if os.path.exists(tmp):
            os.unlink(tmp)


def dumps_json(data: Any) -> str:
    """JSON text with NaN and infinities refused (they are not JSON)."""
    return json.dumps(data, indent=2, allow_nan=False)


def dumps_records(records: list[dict[str, Any]]) -> str:
    """A JSON list with one record a line (NaN refused: undefined values are ``null``)."""
    body = ",\n".join("  " + json.dumps(r, allow_nan=False) for r in records)
    return "[\n" + body + "\n]" if records else "[]"


def save_curve(curve: BSplineCurve, path: str | os.PathLike[str]) -> None:
    """Write ``curve`` as a JSON file (atomically)."""
    text = dumps_json(curve.to_dict()) + "\n"

    def write(tmp: str) -> None:
        Path(tmp).write_text(text, encoding="utf-8")

    atomic_write(path, write)
