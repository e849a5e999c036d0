"""The public functions, for curves of every world (see :mod:`cadbertrand.cad.world`).

Each takes a ``BSplineCurve`` (handled at once by the numpy core, no kernel
imported), an OCP ``Geom_Curve`` / ``TopoDS_Edge`` / ``TopoDS_Wire``, a build123d
``Edge`` / ``Wire`` / one-edge ``Curve``, or a CadQuery ``Edge`` / ``Wire`` /
``Workplane`` holding one, and answers in the caller's world: ``BSplineCurve`` in,
``BSplineCurve`` out; build123d in, build123d ``Edge`` / ``Wire`` / ``Solid`` /
``Face`` / ``Compound`` out (with a ``label`` and a ``color``); CadQuery in, CadQuery
out; OCP in, OCP out.

Positions: on a ``BSplineCurve`` (and raw OCP input) the curve's own parameter; on
build123d objects ``position_at`` / ``tangent_at`` positions (``0..1`` by arc length,
orientation applied; ``position_mode=PositionMode.LENGTH`` for distances); on
CadQuery objects ``positionAt`` / ``tangentAt`` positions (``0..1`` by arc length).
"""

from __future__ import annotations

import warnings
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from itertools import pairwise
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from ..bertrand import pair_at as _pair_at
from ..checks import number, parameters, positive
from ..curve import BSplineCurve
from ..errors import CadBertrandError, CurveError, DegenerateGeometryError
from ..frenet import DEFAULT_CURVATURE_RTOL, FrenetFrame, FrenetMethod
from ..frenet import frenet as _frenet
from ..mate import Classification, MateReport, MateResult
from ..mate import bertrand_mate as _bertrand_mate
from ..mate import classify as _classify
from ..pair_check import PairCheck
from ..pair_check import check_pair as _check_pair
from ..shapes import wire_of
from .world import Path, World, as_path, curve_out, is_closed, shape_out, to_shape

__all__ = [
    "WireMateReport",
    "bertrand_mate",
    "bertrand_strip",
    "check_pair",
    "classify",
    "frenet",
    "pair_at",
    "plot_curves",
    "tube",
    "write_step",
    "write_stl",
]

#: Colours given to results in build123d (viewers such as ocp_vscode show them).
COLORS = {"mate": "orange", "tube": "steelblue", "mate-tube": "darkorange", "strip": "gold"}


def frenet(
    curve: Any,
    t: ArrayLike,
    *,
    position_mode: Any = None,
    method: FrenetMethod | str = FrenetMethod.DERIVATIVES,
    curvature_rtol: float = DEFAULT_CURVATURE_RTOL,
) -> FrenetFrame:
    """The Frenet apparatus of ``curve`` at the positions ``t``.

    Parameters
    ----------
    curve : BSplineCurve, OCP, build123d or CadQuery edge or wire
    t : float or (m,) array_like of float
        On a ``BSplineCurve`` (and OCP input): the curve's own parameter, in
        ``curve.domain``. On a build123d edge or wire: its ``position_at`` positions,
        ``0..1`` by arc length with the orientation applied, so that
        ``frenet(edge, u).point == edge.position_at(u)`` and
        ``.tangent == edge.tangent_at(u)`` (distances with
        ``position_mode=PositionMode.LENGTH``). On a CadQuery edge or wire: its
        ``positionAt`` / ``tangentAt`` positions, ``0..1`` by arc length. At a join of
        a wire the next edge is taken. The arc length is OCCT's
        ``GCPnts_AbscissaPoint`` at a tolerance of ``1e-12`` of the length (checked
        against Gauss-Legendre quadrature to 1e-12); build123d and CadQuery call it at
        OCCT's default tolerance, which on some splines is off by up to 1.5 % of the
        length (``position_at`` then differs by as much; on the parts tested they
        agree within 1e-9 of the part's size).
    position_mode : build123d ``PositionMode``, optional
        For build123d input only.
    method, curvature_rtol
        As for :func:`cadbertrand.frenet.frenet` (seed Thms 3.3-3.5 with
        ``method="closed-form"``).

    Returns
    -------
    FrenetFrame
        ``t`` holds the positions as given. ``speed`` is ``|dC/dt|`` for the curve's
        own parameter, and ``|dC/du|`` for positions: the path's length for ``0..1``
        positions, 1 for distances.
    """
    if isinstance(curve, BSplineCurve) and position_mode is None:
        return _frenet(curve, t, method=method, curvature_rtol=curvature_rtol)
    path = as_path(curve, position_mode)
    if path.uses_parameters:
        return _frenet(path.curves[0], t, method=method, curvature_rtol=curvature_rtol)
    scalar = np.ndim(t) == 0
    u = np.atleast_1d(parameters(t)).astype(np.float64)
    index, params = path.locate(u)
    parts: list[FrenetFrame | None] = [None] * len(path.curves)
    for i in np.unique(index):
        rows = np.flatnonzero(index == i)
        parts[i] = _frenet(
            path.curves[i], params[rows], method=method, curvature_rtol=curvature_rtol
        )
    fields = {}
    for name in FrenetFrame.__dataclass_fields__:
        if name == "t":
            continue
        sample = getattr(next(p for p in parts if p is not None), name)
        out = np.empty((u.size, *sample.shape[1:]), dtype=sample.dtype)
        for i, part in enumerate(parts):
            if part is not None:
                out[index == i] = getattr(part, name)
        fields[name] = out
    rate = 1.0 if path.by_length else float(path.lengths.sum())
    fields["speed"] = np.where(fields["regular"], rate, np.nan)
    frame = FrenetFrame(t=u, **fields)
    for name in FrenetFrame.__dataclass_fields__:
        getattr(frame, name).setflags(write=False)
    if scalar:
        return FrenetFrame(*(getattr(frame, f)[0] for f in FrenetFrame.__dataclass_fields__))
    return frame


def _parameters(path: Path, curve: BSplineCurve, at: Any) -> Any:
    """Contacts ``at`` (positions, 'start', 'end') as parameters of the one curve."""
    if path.uses_parameters:
        return at
    items = [at] if isinstance(at, (str, int, float, np.floating, np.integer)) else list(at)
    out: list[float | str] = []
    for item in items:
        out.append(item if isinstance(item, str) else float(path.locate([item])[1][0]))
    return out[0] if len(out) == 1 and not isinstance(at, (list, tuple, np.ndarray)) else out


def pair_at(
    curve: Any,
    at: Any,
    theta: ArrayLike = 0.0,
    k: ArrayLike = 0.0,
    offset: ArrayLike = 0.0,
    through: ArrayLike | None = None,
    template: Any = None,
    *,
    position_mode: Any = None,
) -> Any:
    """A second curve forming a Bertrand pair with ``curve`` at the contact(s) ``at``
    (seed Thms 3.6-3.9, erratum E4 mended; see :func:`cadbertrand.bertrand.pair_at`).

    ``curve`` is one edge of any world; ``at`` holds ``'start'``, ``'end'`` or
    positions: the curve's own parameter on a ``BSplineCurve`` and OCP input, the
    library's ``0..1`` positions on build123d and CadQuery edges (orientation
    applied for build123d, so ``'start'`` is ``edge @ 0``). ``template`` may be of any
    world. Returns the second curve in the caller's world (a build123d ``Edge``
    labelled ``bertrand-pair``, a CadQuery ``Edge``, ...).
    """
    plain = position_mode is None and isinstance(curve, BSplineCurve)
    if plain and (template is None or isinstance(template, BSplineCurve)):
        return _pair_at(curve, at, theta, k, offset, through, template)
    path = as_path(curve, position_mode)
    one = path.single("pair_at")
    tmpl = None if template is None else as_path(template).single("pair_at's template")
    second = _pair_at(one, _parameters(path, one, at), theta, k, offset, through, tmpl)
    return curve_out(path, second, "bertrand-pair", COLORS["mate"])


@dataclass(frozen=True)
class WireMateReport:
    """What :func:`bertrand_mate` measured along a wire, edge by edge.

    Attributes
    ----------
    pieces : tuple of MateReport
        One per edge, in the wire's order; each fitted within ``tol / 3``.
    max_deviation, max_normal_angle : float
        The largest over the edges.
    join_gaps : (k - 1,) tuple of float
        Distances between consecutive mate edges at the joins, measured (``k`` of
        them for a closed wire, whose mate is closed too).
    is_bertrand_pair : bool
        Whether every edge with its mate edge is a Bertrand pair.
    """

    pieces: tuple[MateReport, ...]
    max_deviation: float
    max_normal_angle: float
    join_gaps: tuple[float, ...]
    is_bertrand_pair: bool
    tol: float




def _join_check(path: Path, distance: float, tol: float, closed: bool) -> None:
    """Refuse wires whose mate would jump at a join (the normal jumps or vanishes there);
    a closed wire's closing join included."""
    ends = np.cumsum(path.lengths)
    total = float(ends[-1])
    count = len(path.curves)
    for i in range(count - 1 + int(closed)):
        a, b = path.curves[i], path.curves[(i + 1) % count]
        fa, fb = _frenet(a, a.domain[1]), _frenet(b, b.domain[0])
        where = (
            f"at the join of edges {i} and {(i + 1) % count} (position {ends[i] / total:.6g}, "
            + ("point ({:.6g}, {:.6g}, {:.6g}))".format(*fa.point))
        )
        if not (fa.valid and fb.valid):
            raise DegenerateGeometryError(
                f"the principal normal is undefined {where}: the mate has no start there; "
                "cadbertrand.normal_pieces splits the wire into the pieces along which a mate "
                "exists"
            )
        jump = float(
            np.linalg.norm(fb.point + distance * fb.normal - fa.point - distance * fa.normal)
        )
        if jump > tol / 3:
            angle = float(np.arccos(np.clip(fa.normal @ fb.normal, -1.0, 1.0)))
            raise DegenerateGeometryError(
                f"the normal jumps by {angle:.3g} rad {where}: the mates of the two edges "
                f"would be {jump:.3g} apart (tol {tol:g}); cadbertrand.normal_pieces splits the "
                "wire into the pieces along which a mate exists"
            )


def _wire_out(
    path: Path, curves: Sequence[BSplineCurve], label: str, color: str, closed: bool
) -> Any:
    if path.world is World.CURVE:
        return list(curves)
    return shape_out(path.world, wire_of(curves, closed), label, color)


def bertrand_mate(
    curve: Any,
    distance: float,
    tol: float = 1e-6,
    *,
    angle_tol: float | None = None,
    max_refinements: int = 12,
    check_per_span: int = 40,
) -> MateResult:
    """The Bertrand mate ``alpha + distance N`` of an edge or a wire, in the caller's world.

    As :func:`cadbertrand.mate.bertrand_mate` for one edge: a ``BSplineCurve`` gives a
    ``BSplineCurve``, a build123d edge a build123d ``Edge`` (labelled ``mate``), a
    CadQuery edge a CadQuery ``Edge``, an OCP edge an OCP edge; the mate runs the way
    the edge runs in its library and keeps the parameter correspondence of the
    curve's own parameter (not of the library's 0..1 positions).

    A wire whose mate is continuous across its joins (equal normals there, and
    the offset points within ``tol / 3``) gets one mate: a wire of one mate edge per
    edge, each fitted within ``tol / 3``, so consecutive ones meet within ``tol``
    (the gaps are measured and reported in a :class:`WireMateReport`). A wire whose
    normal jumps or vanishes at a join is refused, the join named. A closed wire
    (its ends within ``1e-7`` of its size) gets a closed mate, the closing join
    checked as the others.
    """
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        result = _mate_in_world(curve, distance, tol, angle_tol, max_refinements, check_per_span)
    for w in caught:  # re-issued at the caller's line
        warnings.warn(w.message, w.category, stacklevel=2)
    return result


def _mate_in_world(
    curve: Any,
    distance: float,
    tol: float,
    angle_tol: float | None,
    max_refinements: int,
    check_per_span: int,
) -> MateResult:
    path = as_path(curve)
    if len(path.curves) == 1 and not path.is_wire:
        mate, report = _bertrand_mate(
            path.curves[0],
            distance,
            tol,
            angle_tol=angle_tol,
            max_refinements=max_refinements,
            check_per_span=check_per_span,
        )
        return MateResult(curve_out(path, mate, "mate", COLORS["mate"]), report)
    distance, tol = number(distance, "distance"), positive(tol, "tol")
    closed = is_closed(path)
    _join_check(path, distance, tol, closed)
    mates, reports = [], []
    for c in path.curves:
        m, r = _bertrand_mate(
            c,
            distance,
            tol / 3,
            angle_tol=angle_tol,
            max_refinements=max_refinements,
            check_per_span=check_per_span,
        )
        mates.append(m)
        reports.append(r)
    from ..bspline import evaluate

    gaps = tuple(
        float(np.linalg.norm(evaluate(a, a.domain[1]) - evaluate(b, b.domain[0])))
        for a, b in pairwise([*mates, mates[0]] if closed else mates)
    )
    if gaps and max(gaps) > tol:  # pragma: no cover - guaranteed by the fits and the check
        raise CadBertrandError(f"the mate's edges meet {max(gaps):.3g} apart, beyond tol {tol:g}")
    angles = [r.max_normal_angle for r in reports]
    summary = WireMateReport(
        pieces=tuple(reports),
        max_deviation=max(r.max_deviation for r in reports),
        max_normal_angle=float(np.nanmax(angles)) if np.isfinite(angles).any() else float("nan"),
        join_gaps=gaps,
        is_bertrand_pair=all(r.is_bertrand_pair for r in reports),
        tol=float(tol),
    )
    return MateResult(_wire_out(path, mates, "mate", COLORS["mate"], closed), summary)  # type: ignore[arg-type]


def _paired(a: Any, b: Any, what: str) -> tuple[Path, list[tuple[BSplineCurve, BSplineCurve]]]:
    pa, pb = as_path(a), as_path(b)
    if len(pa.curves) != len(pb.curves):
        raise CurveError(
            f"{what} pairs edge with edge: {len(pa.curves)} edges and {len(pb.curves)} edges"
        )
    return pa, list(zip(pa.curves, pb.curves, strict=True))


def check_pair(
    a: Any, b: Any, tol: float = 1e-6, samples: int = 101, angle_tol: float = 1e-4
) -> PairCheck:
    """Whether ``a`` and ``b`` form a Bertrand pair (see
    :func:`cadbertrand.pair_check.check_pair`); edges or wires of any world, wires
    checked edge by edge (the numbers are then the extremes over the edges)."""
    if isinstance(a, BSplineCurve) and isinstance(b, BSplineCurve):
        return _check_pair(a, b, tol, samples, angle_tol)
    _, pairs = _paired(a, b, "check_pair")
    checks = [_check_pair(x, y, tol, samples, angle_tol) for x, y in pairs]
    if len(checks) == 1:
        return checks[0]
    return PairCheck(
        is_pair=all(c.is_pair for c in checks),
        samples=sum(c.samples for c in checks),
        max_miss=max(c.max_miss for c in checks),
        max_normal_angle=max(
            (c.max_normal_angle for c in checks if np.isfinite(c.max_normal_angle)),
            default=float("nan"),
        ),
        distance_min=min(c.distance_min for c in checks),
        distance_max=max(c.distance_max for c in checks),
        angle_min=min(c.angle_min for c in checks),
        angle_max=max(c.angle_max for c in checks),
        tol=float(tol),
        b_normal_missing=sum(c.b_normal_missing for c in checks),
    )


def classify(curve: Any, **kwargs: Any) -> Classification:
    """What kind of curve ``curve`` is (one edge of any world; see
    :func:`cadbertrand.mate.classify`)."""
    if isinstance(curve, BSplineCurve):
        return _classify(curve, **kwargs)
    return _classify(as_path(curve).single("classify"), **kwargs)


def tube(curve: Any, radius: float, *, label: str = "tube", color: Any = None) -> Any:
    """A solid tube of ``radius`` around an edge or a wire, in the caller's world.

    OCCT's pipe sweep, measured before it is returned (see
    :func:`cadbertrand.shapes.tube`), the radius checked against the smallest radius
    of curvature. A ``BSplineCurve`` or
    OCP input gives an OCP ``TopoDS_Solid``, build123d a ``Solid`` with ``label`` and
    ``color``, CadQuery a ``Solid``.
    """
    from ..shapes import tube as _tube
    from ..shapes import tube_along

    if isinstance(curve, BSplineCurve):
        return _tube(curve, radius)
    path = as_path(curve)
    solid = (
        _tube(path.curves[0], radius) if len(path.curves) == 1 else tube_along(path.curves, radius)
    )
    return shape_out(path.world, solid, label, color or COLORS["tube"])


def bertrand_strip(
    curve: Any, mate: Any, *, label: str = "bertrand-strip", color: Any = None
) -> Any:
    """The ruled strip of common normals between ``curve`` and its ``mate``, by equal
    parameter (OCCT's ``GeomFill::Surface``; see :func:`cadbertrand.shapes.bertrand_strip`).

    Edges give one face (an OCP ``TopoDS_Face``, a build123d or CadQuery ``Face``),
    wires a compound of one face per edge pair.
    """
    from ..shapes import bertrand_strip as _strip

    if isinstance(curve, BSplineCurve) and isinstance(mate, BSplineCurve):
        return _strip(curve, mate)
    path, pairs = _paired(curve, mate, "bertrand_strip")
    faces = [_strip(a, b) for a, b in pairs]
    from .world import _occ_compound

    shape = faces[0] if len(faces) == 1 else _occ_compound(faces)
    world = path.world if path.world is not World.CURVE else as_path(mate).world
    return shape_out(world, shape, label, color or COLORS["strip"])


def _named(shapes: Any) -> list[tuple[str, Any, Any]]:
    """``(name, OCP shape, colour or None)`` for each item; repeated names made distinct."""
    if isinstance(shapes, Mapping):
        items: Iterable[Any] = list(shapes.items())
    elif (
        isinstance(shapes, (str, bytes))
        or not isinstance(shapes, Iterable)
        or hasattr(shapes, "wrapped")
    ):
        items = [shapes]
    else:
        items = list(shapes)
    flat: list[Any] = []
    for item in items:  # a build123d shape with children (an assembly): its children
        children = [] if isinstance(item, tuple) else list(getattr(item, "children", ()) or ())
        flat += children if children and hasattr(item, "wrapped") else [item]
    out: list[tuple[str, Any, Any]] = []
    seen: set[str] = set()
    for i, item in enumerate(flat):
        if isinstance(item, tuple) and len(item) == 2 and isinstance(item[0], str):
            name, shape = item
        else:
            shape = item
            name = str(getattr(shape, "label", "") or "") or f"shape-{i}"
        color = getattr(shape, "color", None)
        base, n = name, 2
        while name in seen:
            name, n = f"{base}-{n}", n + 1
        seen.add(name)
        out.append((name, to_shape(shape), _rgb(color)))
    if not out:
        raise CurveError("nothing to write: give at least one shape")
    return out


def _rgb(color: Any) -> tuple[float, float, float] | None:
    if color is None:
        return None
    try:
        values = tuple(float(x) for x in tuple(color)[:3])
    except TypeError:
        return None
    return values if len(values) == 3 else None  # type: ignore[return-value]


def write_step(path: str, shapes: Any) -> None:
    """Write shapes to one STEP file, atomically, each a named part of one assembly.

    ``shapes`` is a list of ``(name, shape)`` pairs, a ``{name: shape}`` mapping, or
    shapes alone (named by their build123d ``label``, else ``shape-I``; a build123d
    shape with ``children``, such as :class:`~cadbertrand.BertrandTubes` or what
    ``import_step`` returns, is written as its children); a shape may be a
    ``BSplineCurve``, an OCP curve or shape, a build123d or CadQuery shape or a
    CadQuery ``Workplane``. Repeated names are made distinct (``tube``, ``tube-2``).
    build123d's ``import_step`` and CadQuery's ``Assembly.importStep`` read every
    name back; build123d colours are written too.
    """
    from ..occ import write_step as _write

    _write(path, _named(shapes))


def write_stl(path: str, shapes: Any, deflection: float) -> None:
    """Mesh shapes of any world (see :func:`write_step`) into one binary STL file,
    atomically (OCCT's ``BRepMesh``, linear ``deflection``, 0.2 rad angular)."""
    from ..shapes import write_stl as _write

    _write(path, [shape for _, shape, _ in _named(shapes)], deflection)


def plot_curves(
    path: Any, curves: Sequence[Any], names: Sequence[str] | None = None, **kwargs: Any
) -> Any:
    """:func:`cadbertrand.plot.plot_curves` for curves of any world (edges drawn as
    their libraries walk them; a wire's edges one by one)."""
    from ..plot import plot_curves as _plot

    if isinstance(curves, (str, bytes)) or not isinstance(curves, Sequence):
        return _plot(path, curves, names, **kwargs)  # refused there, with its message
    flat = [c if isinstance(c, BSplineCurve) else as_path(c).single("plot_curves") for c in curves]
    return _plot(path, flat, names, **kwargs)
