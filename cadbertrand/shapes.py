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

from typing import Any

import numpy as np

from .bounds import curvature_reaches
from .curve import BSplineCurve
from .errors import CurveError, InputFileError
from .frenet import frenet
from .occ import quiet_kernel, to_occ, to_occ_edge

__all__ = ["bertrand_strip", "mesh_is_needed", "tube", "write_stl"]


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
    from OCP.BRepBuilderAPI import BRepBuilderAPI_MakeEdge, BRepBuilderAPI_MakeWire
    from OCP.BRepCheck import BRepCheck_Analyzer
    from OCP.BRepOffsetAPI import BRepOffsetAPI_MakePipeShell
    from OCP.gp import gp_Ax2, gp_Circ, gp_Dir, gp_Pnt
    from OCP.Standard import Standard_Failure

    if not (np.isfinite(radius) and radius > 0):
        raise CurveError(f"the tube radius must be a positive number, got {radius!r}")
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
    spine = BRepBuilderAPI_MakeWire(to_occ_edge(curve)).Wire()
    axis = gp_Ax2(gp_Pnt(*start.point.tolist()), gp_Dir(*start.tangent.tolist()))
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


def bertrand_strip(curve: BSplineCurve, mate: BSplineCurve) -> Any:
    """The ruled face between ``curve`` and ``mate`` by equal parameter (OCP ``TopoDS_Face``).

    Raises
    ------
    CurveError
        If the two curves do not share their parameter domain.
    """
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


def write_stl(path: str, shapes: list[Any], deflection: float) -> None:
    """Mesh ``shapes`` (linear ``deflection``, 0.2 rad angular) into one binary STL file.

    Written atomically: a temporary file beside ``path`` replaces it only when
    complete.
    """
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
