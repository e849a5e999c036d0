"""Solids and surfaces for the CAD world: tubes along curves, Bertrand strips, STL.

OCP is imported lazily, in the functions. Curves alone cannot go into an STL file
(it holds triangles), so the tube (a solid) and the strip (a face) are the forms
to mesh.

* **Tube**: a circle of radius ``r`` in the normal plane at the start, swept along
  the curve with OCCT's ``BRepOffsetAPI_MakePipeShell`` in *corrected Frenet* mode
  (``GeomFill_CorrectedFrenet``): a frame that follows the tangent with as little
  rotation as it can and does not flip or twist where the curvature vanishes, as
  the plain Frenet frame does at inflections. The sweep is closed into a solid.
* **Bertrand strip**: the ruled surface ``S(t, v) = (1 - v) alpha(t) + v beta(t)``
  between a curve and its mate (OCCT's ``GeomFill::Surface``), whose rulings at
  equal parameter are the common normals when the mate keeps the parameter
  correspondence (as :func:`cadbertrand.bertrand_mate` does).
"""

from __future__ import annotations

from collections.abc import Sequence
from itertools import pairwise
from typing import Any

import numpy as np
from numpy.typing import NDArray

from .bounds import curvature_reaches
from .checks import guarded, positive, require_curve
from .curve import BSplineCurve
from .errors import CurveError, InputFileError
from .frenet import frenet
from .occ import quiet_kernel, to_occ, to_occ_edge
from .shape_checks import require_deflection, require_shapes

__all__ = ["bertrand_strip", "mesh_is_needed", "tube", "tube_along", "wire_of", "write_stl"]


@guarded
def tube(curve: BSplineCurve, radius: float) -> Any:
    """A solid tube of ``radius`` around ``curve`` (an OCP ``TopoDS_Solid``).

    Raises
    ------
    CurveError
        For a non-positive radius, a tangent undefined at the start, a radius
        that reaches the smallest radius of curvature anywhere (decided with the
        guaranteed per-span bound of :func:`cadbertrand.bounds.curvature_reaches`,
        not by sampling: the tube would intersect itself), or a sweep OCCT cannot
        close.
    """
    start = _check_tube_radius(curve, radius)
    return _sweep_circle([to_occ_edge(curve)], start.point, start.tangent, radius)


#: Largest turn of the tangent (rad) at a join of a wire that a tube follows smoothly.
JOIN_ANGLE_TOL = 1e-3


@guarded
def tube_along(curves: Sequence[BSplineCurve], radius: float) -> Any:
    """One solid tube of ``radius`` along consecutive curves (a wire's edges, each
    running the way the wire does), the radius checked on every curve.

    Raises
    ------
    CurveError
        As :func:`tube`, and where the tangent turns by more than
        ``JOIN_ANGLE_TOL`` at a join (the tube would kink there), naming the join.
    """
    starts = [_check_tube_radius(c, radius) for c in curves]
    for i, (a, b) in enumerate(pairwise(curves)):
        ta, tb = frenet(a, a.domain[1]).tangent, frenet(b, b.domain[0]).tangent
        turn = float(np.arctan2(np.linalg.norm(np.cross(ta, tb)), np.dot(ta, tb)))
        if not turn <= JOIN_ANGLE_TOL:
            raise CurveError(
                f"the tangent turns by {turn:.3g} rad at the join of edges {i} and {i + 1}: "
                "a tube would kink there; give the edges one by one"
            )
    start = starts[0]
    return _sweep_circle([wire_of(curves)], start.point, start.tangent, radius)


def _check_tube_radius(curve: BSplineCurve, radius: float) -> Any:
    """The frame at the start, after refusing radii the curve cannot carry."""
    require_curve(curve)
    radius = positive(radius, "the tube radius", CurveError)
    start = frenet(curve, curve.domain[0])
    if not start.regular:
        raise CurveError(
            "the tangent is undefined at the start of the curve: cannot place the tube"
        )
    # a guaranteed bound per span, not samples: a peak between samples counts too
    where = curvature_reaches(curve, 1.0 / radius)
    if where is not None:
        at = frenet(curve, where)
        rho = 1.0 / float(at.curvature) if at.regular and at.curvature > 0 else 0.0
        raise CurveError(
            f"tube radius {radius:g} reaches the radius of curvature ({rho:.6g} at "
            f"t = {where:.9g}): the tube would intersect itself"
        )
    return start


def _sweep_circle(spine_parts: Sequence[Any], point: Any, tangent: Any, radius: float) -> Any:
    """OCCT's pipe sweep of a circle (in the normal plane at ``point``) along the
    edges or wire ``spine_parts``, corrected-Frenet mode, closed into a solid."""
    from OCP.BRepBuilderAPI import BRepBuilderAPI_MakeEdge, BRepBuilderAPI_MakeWire
    from OCP.BRepCheck import BRepCheck_Analyzer
    from OCP.BRepOffsetAPI import BRepOffsetAPI_MakePipeShell
    from OCP.gp import gp_Ax2, gp_Circ, gp_Dir, gp_Pnt
    from OCP.Standard import Standard_Failure
    from OCP.TopAbs import TopAbs_WIRE

    if len(spine_parts) == 1 and spine_parts[0].ShapeType() == TopAbs_WIRE:
        spine = spine_parts[0]
    else:
        maker = BRepBuilderAPI_MakeWire()
        for part in spine_parts:
            maker.Add(part)
        spine = maker.Wire()
    axis = gp_Ax2(gp_Pnt(*point.tolist()), gp_Dir(*tangent.tolist()))
    profile = BRepBuilderAPI_MakeWire(BRepBuilderAPI_MakeEdge(gp_Circ(axis, radius)).Edge()).Wire()
    try:
        with quiet_kernel():
            sweep = BRepOffsetAPI_MakePipeShell(spine)
            sweep.SetMode(False)  # corrected Frenet: no flips at inflections
            sweep.Add(profile, False, False)
            sweep.Build()
            closed = sweep.IsDone() and sweep.MakeSolid()
    except Standard_Failure as exc:
        raise CurveError(f"OpenCascade could not sweep the tube: {exc}") from None
    if not closed:
        raise CurveError("OpenCascade could not sweep the tube into a solid")
    shape = sweep.Shape()
    if not BRepCheck_Analyzer(shape).IsValid():
        raise CurveError("OpenCascade swept an invalid tube")
    return shape


@guarded
def bertrand_strip(curve: BSplineCurve, mate: BSplineCurve) -> Any:
    """The ruled face between ``curve`` and ``mate`` by equal parameter (OCP ``TopoDS_Face``).

    Raises
    ------
    CurveError
        If the two curves do not share their parameter domain.
    """
    require_curve(curve)
    require_curve(mate, "mate")
    from OCP.BRepBuilderAPI import BRepBuilderAPI_MakeFace
    from OCP.GeomFill import GeomFill

    if curve.domain != mate.domain:
        raise CurveError(
            f"the strip joins equal parameters: domains {curve.domain} and {mate.domain} differ"
        )
    surface = GeomFill.Surface_s(to_occ(curve), to_occ(mate))
    maker = BRepBuilderAPI_MakeFace(surface, 1e-7)
    if not maker.IsDone():  # pragma: no cover - a ruled B-spline surface always works
        raise CurveError("OpenCascade could not make the strip's face")
    return maker.Face()


def wire_of(curves: Sequence[BSplineCurve], closed: bool = False) -> Any:
    """An OCP wire of consecutive curves whose ends meet within tolerance: a shared
    vertex at each join, its tolerance the measured gap (``closed``: the last curve's
    end joins the first one's start too)."""
    from OCP.BRep import BRep_Builder
    from OCP.BRepBuilderAPI import BRepBuilderAPI_MakeEdge, BRepBuilderAPI_MakeWire
    from OCP.gp import gp_Pnt
    from OCP.TopoDS import TopoDS_Vertex

    from .bspline import evaluate

    builder = BRep_Builder()

    def vertex(points: list[NDArray[np.float64]]) -> Any:
        mid = np.mean(points, axis=0)
        gap = max(float(np.linalg.norm(p - mid)) for p in points)
        v = TopoDS_Vertex()
        builder.MakeVertex(v, gp_Pnt(*mid.tolist()), max(1.001 * gap, 1e-7))
        return v

    starts = [evaluate(c, c.domain[0]) for c in curves]
    ends = [evaluate(c, c.domain[1]) for c in curves]
    vertices = [vertex([starts[0]])]
    vertices += [vertex([ends[i], starts[i + 1]]) for i in range(len(curves) - 1)]
    vertices.append(vertex([ends[-1]]))
    if closed:
        vertices[0] = vertices[-1] = vertex([ends[-1], starts[0]])
    wire = BRepBuilderAPI_MakeWire()
    for i, c in enumerate(curves):
        maker = BRepBuilderAPI_MakeEdge(to_occ(c), vertices[i], vertices[i + 1], *c.domain)
        if not maker.IsDone():
            raise CurveError(f"OpenCascade could not make edge {i} of the mate's wire")
        wire.Add(maker.Edge())
    if not wire.IsDone():
        raise CurveError("OpenCascade could not join the mate's edges into a wire")
    return wire.Wire()


def mesh_is_needed(shapes: list[Any]) -> None:
    """Refuse to mesh shapes without faces (bare curves give an empty STL file)."""
    from OCP.TopAbs import TopAbs_FACE
    from OCP.TopExp import TopExp_Explorer

    for shape in shapes:
        if TopExp_Explorer(shape, TopAbs_FACE).More():
            return
    raise InputFileError(
        "an STL file holds surfaces, and curves have none: add --tube R or --strip"
    )


@guarded
def write_stl(path: str, shapes: list[Any], deflection: float) -> None:
    """Mesh ``shapes`` (linear ``deflection``, 0.2 rad angular) into one binary STL file.

    Written atomically: a temporary file beside ``path`` replaces it only when
    complete.
    """
    require_shapes(shapes)
    deflection = positive(deflection, "deflection")
    require_deflection(shapes, deflection)
    from OCP.BRep import BRep_Builder
    from OCP.BRepMesh import BRepMesh_IncrementalMesh
    from OCP.StlAPI import StlAPI_Writer
    from OCP.TopoDS import TopoDS_Compound

    from .sources import atomic_write

    mesh_is_needed(shapes)
    builder = BRep_Builder()
    compound = TopoDS_Compound()
    builder.MakeCompound(compound)
    for shape in shapes:
        builder.Add(compound, shape)
    BRepMesh_IncrementalMesh(compound, deflection, False, 0.2, False)

    def write(tmp: str) -> None:
        writer = StlAPI_Writer()
        writer.ASCIIMode = False
        with quiet_kernel():
            ok = writer.Write(compound, tmp)
        if not ok:
            raise OSError(f"OpenCascade could not write {path}")

    atomic_write(path, write)
