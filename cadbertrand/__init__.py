"""cadbertrand: exact Frenet apparatus and Bertrand mates of B-spline curves.

The numpy core (:mod:`~cadbertrand.curve`, :mod:`~cadbertrand.bspline`,
:mod:`~cadbertrand.frenet`, :mod:`~cadbertrand.closed_form`) never imports a CAD
kernel; :mod:`~cadbertrand.occ` talks to OpenCascade (OCP, build123d, CadQuery)
and imports it only when called.

The functions exported here that take a curve (``frenet``, ``pair_at``,
``bertrand_mate``, ``check_pair``, ``classify``, ``tube``, ``bertrand_strip``,
``write_step``, ``write_stl``, ``plot_curves``) are those of :mod:`cadbertrand.cad.api`:
they take a ``BSplineCurve`` (straight to the numpy core) or an OCP, build123d or
CadQuery edge or wire, and answer in the caller's world. build123d builder objects:
``cadbertrand.BertrandMate``, ``Tube``, ``BertrandTubes`` (:mod:`cadbertrand.cad.bd_objects`,
loaded on first use); CadQuery ``Workplane`` methods: ``import cadbertrand.cad.cq_plugin``.
"""

from __future__ import annotations

from typing import Any

from .bspline import derivative_curve, derivatives, evaluate, insert_knot, split
from .cad.api import (
    WireMateReport,
    bertrand_mate,
    bertrand_strip,
    check_pair,
    classify,
    frenet,
    pair_at,
    plot_curves,
    tube,
    write_step,
    write_stl,
)
from .cad_pieces import curvature_comb, normal_pieces, torsion_comb
from .combs import Comb
from .curve import BSplineCurve
from .errors import (
    ArgumentTypeError,
    CadBertrandError,
    CurveError,
    CurveTypeError,
    DegenerateGeometryError,
    InputFileError,
    KernelError,
    ParameterError,
    RangeError,
)
from .frenet import FrenetFrame, FrenetMethod
from .mate import Classification, CurveKind, MateReport, MateResult
from .occ import from_occ, to_build123d, to_cadquery, to_occ, to_occ_edge
from .pair_check import PairCheck
from .pieces import BreakKind, NormalBreak, normal_breaks
from .sources import EXAMPLES, load_curve, save_curve

__version__ = "0.1.0"

_BUILD123D_OBJECTS = ("BertrandMate", "BertrandTubes", "Tube")


def __getattr__(name: str) -> Any:
    """build123d's builder objects, imported (with build123d) on first use."""
    if name in _BUILD123D_OBJECTS:
        from .cad import bd_objects

        return getattr(bd_objects, name)
    raise AttributeError(f"module 'cadbertrand' has no attribute {name!r}")


__all__ = [
    "EXAMPLES",
    "ArgumentTypeError",
    "BSplineCurve",
    "BertrandMate",
    "BertrandTubes",
    "BreakKind",
    "CadBertrandError",
    "Classification",
    "Comb",
    "CurveError",
    "CurveKind",
    "CurveTypeError",
    "DegenerateGeometryError",
    "FrenetFrame",
    "FrenetMethod",
    "InputFileError",
    "KernelError",
    "MateReport",
    "MateResult",
    "NormalBreak",
    "PairCheck",
    "ParameterError",
    "RangeError",
    "Tube",
    "WireMateReport",
    "bertrand_mate",
    "bertrand_strip",
    "check_pair",
    "classify",
    "curvature_comb",
    "derivative_curve",
    "derivatives",
    "evaluate",
    "frenet",
    "from_occ",
    "insert_knot",
    "load_curve",
    "normal_breaks",
    "normal_pieces",
    "pair_at",
    "plot_curves",
    "save_curve",
    "split",
    "to_build123d",
    "to_cadquery",
    "to_occ",
    "to_occ_edge",
    "torsion_comb",
    "tube",
    "write_step",
    "write_stl",
]
