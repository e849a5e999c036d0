"""Normal pieces and combs of CAD edges and wires: the kind given comes back.

:func:`normal_pieces`, :func:`curvature_comb` and :func:`torsion_comb` take a
:class:`~cadbertrand.BSplineCurve`, an OCP ``Geom_Curve``, ``TopoDS_Edge`` or
``TopoDS_Wire``, a build123d ``Edge`` or ``Wire`` (or a one-edge ``Curve``), or a
CadQuery ``Edge``, ``Wire`` or a ``Workplane`` holding one. The mathematics is in
the kernel-free :mod:`cadbertrand.pieces` and :mod:`cadbertrand.combs`; this module
only takes the curves out of the shapes and puts the results back, importing the
kernel when called.

An edge is taken in its own direction: a REVERSED edge's curve is reversed, so a
piece starts where the edge starts (as build123d's ``position_at(0)`` says). A
wire's edges are taken in the order and direction the wire runs
(``BRepTools_WireExplorer``), and a wire is also split at a join where the normal
jumps or is undefined.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from .combs import Comb, comb
from .curve import BSplineCurve
from .errors import CurveError, DegenerateGeometryError
from .pieces import (
    DEFAULT_ANGLE_TOL,
    DEFAULT_MIN_CURVATURE,
    DEFAULT_ZERO_TOL,
    normal_breaks,
    piece_intervals,
    sub_curve,
)

__all__ = ["curvature_comb", "normal_pieces", "oriented_edges", "reversed_curve", "torsion_comb"]


def reversed_curve(curve: BSplineCurve) -> BSplineCurve:
    """The same curve run backwards on the same domain: ``C(a + b - t)`` (exact)."""
    a, b = curve.domain
    k = curve.knots
    # the domain ends map to each other: t -> t_d + t_{m-d} - t
    knots = (a + b) - k[::-1]
    w = None if curve.weights is None else curve.weights[::-1]
    return BSplineCurve(curve.degree, knots, curve.control_points[::-1], w)


def _kind(obj: Any) -> str:
    if isinstance(obj, BSplineCurve):
        return "curve"
    root = type(obj).__module__.split(".")[0]
    if root in ("build123d", "cadquery", "OCP"):
        return root
    raise CurveError(
        f"cannot take curves from a {type(obj).__name__}; expected a BSplineCurve, an OCP, "
        "build123d or CadQuery edge or wire"
    )


def _unwrap(obj: Any, kind: str) -> Any:
    """The OCP object inside a build123d / CadQuery object (a Workplane's one object)."""
    if kind == "cadquery" and type(obj).__name__ == "Workplane":
        vals = obj.vals()
        if len(vals) != 1:
            raise CurveError(f"the Workplane holds {len(vals)} objects; give it one edge or wire")
        obj = vals[0]
    if kind in ("build123d", "cadquery"):
        wrapped = getattr(obj, "wrapped", None)
        if wrapped is None:
            raise CurveError(f"the {type(obj).__name__} is empty")
        return wrapped
    return obj


def oriented_edges(shape: Any) -> list[Any]:
    """The OCP edges of an edge or wire (``TopoDS_Shape``), in the order and
    orientation the wire runs."""
    from OCP.BRepTools import BRepTools_WireExplorer
    from OCP.TopAbs import TopAbs_COMPOUND, TopAbs_EDGE, TopAbs_WIRE
    from OCP.TopExp import TopExp_Explorer

    from .ocp_compat import topods_edge, topods_wire

    kind = shape.ShapeType()
    if kind == TopAbs_COMPOUND:  # a build123d Curve: one edge or one wire inside
        inner = []
        for what in (TopAbs_WIRE, TopAbs_EDGE):
            exp = TopExp_Explorer(shape, what)
            while exp.More():
                inner.append(exp.Current())
                exp.Next()
            if inner:
                break
        if len(inner) != 1:
            raise CurveError("the compound holds more than one edge or wire; give one")
        shape, kind = inner[0], inner[0].ShapeType()
    if kind == TopAbs_EDGE:
        return [topods_edge(shape)]
    if kind == TopAbs_WIRE:
        out = []
        exp = BRepTools_WireExplorer(topods_wire(shape))
        while exp.More():
            out.append(exp.Current())
            exp.Next()
        return out
    raise CurveError("the shape is neither an edge nor a wire")


def _edge_curve(edge: Any) -> BSplineCurve:
    """The edge's curve in the edge's direction (REVERSED applied)."""
    from OCP.TopAbs import TopAbs_FORWARD, TopAbs_REVERSED

    from .occ import from_occ

    curve = from_occ(edge.Oriented(TopAbs_FORWARD))
    return reversed_curve(curve) if edge.Orientation() == TopAbs_REVERSED else curve


@dataclass(frozen=True)
class _Source:
    kind: str  # "curve", "OCP", "build123d", "cadquery"
    geom: bool  # an OCP Geom_Curve (not a shape)
    wire: bool
    curves: list[BSplineCurve]
    closed: bool = False  # a closed wire


def _source(obj: Any) -> _Source:
    kind = _kind(obj)
    if kind == "curve":
        return _Source(kind, False, False, [obj])
    inner = _unwrap(obj, kind)
    from OCP.Geom import Geom_Curve
    from OCP.TopAbs import TopAbs_WIRE
    from OCP.TopoDS import TopoDS_Shape

    from .occ import from_occ

    if isinstance(inner, Geom_Curve):
        return _Source(kind, True, False, [from_occ(inner)])
    if not isinstance(inner, TopoDS_Shape) or inner.IsNull():
        raise CurveError(f"cannot take curves from a {type(obj).__name__}")
    edges = oriented_edges(inner)
    wire = inner.ShapeType() == TopAbs_WIRE or len(edges) > 1
    closed = False
    if wire:
        from OCP.BRep import BRep_Tool

        closed = BRep_Tool.IsClosed_s(inner) if inner.ShapeType() == TopAbs_WIRE else False
    return _Source(kind, False, wire, [_edge_curve(e) for e in edges], closed)


def _label(obj: Any, label: str) -> Any:
    obj.label = label
    return obj


def _edge_out(curve: BSplineCurve, kind: str, label: str) -> Any:
    from .occ import to_occ_edge

    edge = to_occ_edge(curve)
    if kind == "build123d":
        import build123d

        return _label(build123d.Edge(edge), label)
    if kind == "cadquery":
        import cadquery

        return cadquery.Edge(edge)
    return edge


def _wire_out(curves: list[BSplineCurve], kind: str, label: str) -> Any:
    from OCP.BRepBuilderAPI import BRepBuilderAPI_MakeWire

    from .occ import to_occ_edge

    maker = BRepBuilderAPI_MakeWire()
    for c in curves:
        maker.Add(to_occ_edge(c))
    if not maker.IsDone():  # pragma: no cover - consecutive pieces meet
        raise CurveError("OpenCascade could not join the pieces into a wire")
    wire = maker.Wire()
    if kind == "build123d":
        import build123d

        return _label(build123d.Wire(wire), label)
    if kind == "cadquery":
        import cadquery

        return cadquery.Wire(wire)
    return wire


def _join_angle(left: BSplineCurve, right: BSplineCurve, zero_tol: float) -> float:
    """Angle (rad) between the normal at the end of ``left`` and at the start of
    ``right``; NaN where either is undefined."""
    from .frenet import frenet

    fl, fr = frenet(left, left.domain[1]), frenet(right, right.domain[0])
    ok = (
        fl.valid
        and fr.valid
        and fl.curvature * left.scale > zero_tol
        and fr.curvature * right.scale > zero_tol
    )
    if not ok:
        return float("nan")
    n1, n2 = np.asarray(fl.normal), np.asarray(fr.normal)
    return float(np.arctan2(np.linalg.norm(np.cross(n1, n2)), np.dot(n1, n2)))


def normal_pieces(
    shape: Any,
    *,
    zero_tol: float = DEFAULT_ZERO_TOL,
    angle_tol: float = DEFAULT_ANGLE_TOL,
    min_curvature: float = DEFAULT_MIN_CURVATURE,
) -> list[Any]:
    """Split a curve, edge or wire where its principal normal vanishes or jumps.

    Inflections, straight runs and points of zero speed are cut out (the pieces
    stop just short of a zero of the curvature, where ``kappa L`` reaches
    ``min_curvature``); at knots and at a wire's joins where the normal jumps by
    more than ``angle_tol`` the curve is cut. Along each piece the normal is
    defined and continuous, so a Bertrand mate (principal normals shared, seed
    section 1) can be built along it (:func:`cadbertrand.bertrand_mate`). See
    :mod:`cadbertrand.pieces`.

    Parameters
    ----------
    shape
        A ``BSplineCurve``; an OCP ``Geom_Curve``, ``TopoDS_Edge`` or ``TopoDS_Wire``;
        a build123d ``Edge``, ``Wire`` or one-edge ``Curve``; a CadQuery ``Edge``,
        ``Wire`` or a ``Workplane`` holding one.
    zero_tol, angle_tol, min_curvature
        As in :func:`cadbertrand.pieces.normal_pieces`.

    Returns
    -------
    list
        The pieces, in order, of the kind given: ``BSplineCurve`` (in the curve's own
        parameter), OCP ``Geom_BSplineCurve`` for a ``Geom_Curve``, edges for an
        edge (build123d ``Edge``, CadQuery ``Edge``, ``TopoDS_Edge``), wires for a
        wire (each piece the run of edges between two breaks; on a closed wire
        a piece runs across the first vertex when the normal is continuous
        there). build123d pieces are labelled ``"piece 0"``, ``"piece 1"``, ..
        (after the input's own label, if any).

    Raises
    ------
    DegenerateGeometryError
        When nothing has a normal (every edge straight).
    CurveError
        For objects that are not curves, edges or wires.
    """
    src = _source(shape)
    runs: list[list[BSplineCurve]] = []
    open_run = False  # whether the last run reaches the end of the previous curve
    for i, curve in enumerate(src.curves):
        breaks = normal_breaks(curve, zero_tol=zero_tol, angle_tol=angle_tol)
        spans = piece_intervals(curve, breaks, min_curvature=min_curvature)
        a, b = curve.domain
        for j, (lo, hi) in enumerate(spans):
            piece = sub_curve(curve, lo, hi)
            joins = (
                src.wire
                and j == 0
                and i > 0
                and open_run
                and lo == a
                and _join_angle(runs[-1][-1], piece, zero_tol) <= angle_tol
            )
            if joins:
                runs[-1].append(piece)
            else:
                runs.append([piece])
        open_run = bool(spans) and spans[-1][1] == b
    if not runs:
        raise DegenerateGeometryError(
            "no piece has a principal normal: the curve is straight throughout"
        )
    closing = (
        src.closed
        and len(runs) > 1
        and open_run
        and runs[0][0].domain[0] == src.curves[0].domain[0]
        and _join_angle(runs[-1][-1], runs[0][0], zero_tol) <= angle_tol
    )
    if closing:  # a closed wire smooth across its first vertex: one piece across it
        runs[0] = runs.pop() + runs[0]
    if src.kind == "curve":
        return [run[0] for run in runs]
    if src.geom:
        from .occ import to_occ

        return [to_occ(run[0]) for run in runs]
    base = getattr(shape, "label", "") or ""
    labels = [f"{base} piece {i}".strip() for i in range(len(runs))]
    if src.wire:
        return [_wire_out(run, src.kind, lab) for run, lab in zip(runs, labels, strict=True)]
    return [_edge_out(run[0], src.kind, lab) for run, lab in zip(runs, labels, strict=True)]


#: Viewer colours (RGB) of the build123d combs.
_COMB_COLOURS = {"curvature comb": (0.85, 0.4, 0.1), "torsion comb": (0.2, 0.55, 0.3)}


def _comb_out(combs: list[Comb], kind: str, label: str) -> Any:
    from OCP.BRep import BRep_Builder
    from OCP.BRepBuilderAPI import BRepBuilderAPI_MakeEdge
    from OCP.gp import gp_Pnt
    from OCP.TopoDS import TopoDS_Compound

    builder = BRep_Builder()
    compound = TopoDS_Compound()
    builder.MakeCompound(compound)
    for c in combs:
        for p, q in c.segments.tolist():
            builder.Add(compound, BRepBuilderAPI_MakeEdge(gp_Pnt(*p), gp_Pnt(*q)).Edge())
    if kind == "build123d":
        import build123d

        out = build123d.Compound(compound)
        out.label = label
        out.color = build123d.Color(*_COMB_COLOURS[label])
        return out
    if kind == "cadquery":
        import cadquery

        return cadquery.Compound(compound)
    return compound


def _combs(shape: Any, quantity: str, kw: dict[str, Any]) -> Any:
    src = _source(shape)
    if src.kind == "curve":
        return comb(src.curves[0], quantity, **kw)
    if kw.get("scale") is None:
        # one scale for every edge of a wire: the largest value sets the longest tooth
        first = [comb(c, quantity, **kw) for c in src.curves]
        top = max((float(np.nanmax(np.abs(c.value))) for c in first if c.valid.any()), default=0)
        size = max(c.scale for c in src.curves)
        length = kw.get("max_tooth") or 0.1 * size
        kw = {**kw, "scale": length / top if top > 0 else 0.0}
        if not kw["scale"]:
            kw["scale"] = None
    combs = [comb(c, quantity, **kw) for c in src.curves]
    return _comb_out(combs, src.kind, f"{quantity} comb")


def curvature_comb(
    shape: Any,
    *,
    count: int = 100,
    max_tooth: float | None = None,
    scale: float | None = None,
    outward: bool = True,
) -> Any:
    """The curvature comb of a curve, edge or wire, as edges a viewer shows.

    Teeth along ``-N`` (``+N`` with ``outward=False``) of length ``scale * kappa``
    at ``count`` points per edge evenly spaced in arc length, tips joined; none
    where the curvature is zero. See :mod:`cadbertrand.combs`.

    Returns
    -------
    :class:`cadbertrand.combs.Comb` for a ``BSplineCurve`` (its ``segments`` are a
    ``(k, 2, 3)`` array); a build123d ``Compound`` (labelled ``"curvature comb"``,
    coloured) of line edges for build123d input, a CadQuery ``Compound`` for CadQuery input,
    an OCP ``TopoDS_Compound`` for OCP input. A wire's edges share one scale.
    """
    kw = {"count": count, "max_tooth": max_tooth, "scale": scale, "outward": outward}
    return _combs(shape, "curvature", kw)


def torsion_comb(
    shape: Any,
    *,
    count: int = 100,
    max_tooth: float | None = None,
    scale: float | None = None,
) -> Any:
    """The torsion comb: teeth along ``B`` of signed length ``scale * tau``.

    Like :func:`curvature_comb`; no tooth where the curvature (and so the torsion)
    is undefined; a planar curve has teeth of length zero, hence only its outline
    (on the curve itself).
    """
    kw = {"count": count, "max_tooth": max_tooth, "scale": scale}
    return _combs(shape, "torsion", kw)
