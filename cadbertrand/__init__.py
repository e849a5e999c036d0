"""cadbertrand: exact Frenet apparatus and Bertrand mates of B-spline curves.

The numpy core (:mod:`~cadbertrand.curve`, :mod:`~cadbertrand.bspline`,
:mod:`~cadbertrand.frenet`, :mod:`~cadbertrand.closed_form`) never imports a CAD
kernel; :mod:`~cadbertrand.occ` talks to OpenCascade (OCP, build123d, CadQuery)
and imports it only when called.
"""

from __future__ import annotations

from .bertrand import pair_at
from .bspline import derivative_curve, derivatives, evaluate, insert_knot, split
from .cad_pieces import curvature_comb, normal_pieces, torsion_comb
from .combs import Comb
from .curve import BSplineCurve
from .errors import (
    CadBertrandError,
    CurveError,
    DegenerateGeometryError,
    InputFileError,
    ParameterError,
)
from .frenet import FrenetFrame, FrenetMethod, frenet
from .mate import Classification, CurveKind, MateReport, MateResult, bertrand_mate, classify
from .occ import from_occ, to_build123d, to_cadquery, to_occ, to_occ_edge, write_step
from .pair_check import PairCheck, check_pair
from .pieces import BreakKind, NormalBreak, normal_breaks
from .plot import plot_curves
from .shapes import bertrand_strip, tube, write_stl
from .sources import EXAMPLES, load_curve, save_curve

__version__ = "0.1.0"

__all__ = [
    "EXAMPLES",
    "BSplineCurve",
    "BreakKind",
    "CadBertrandError",
    "Classification",
    "Comb",
    "CurveError",
    "CurveKind",
    "DegenerateGeometryError",
    "FrenetFrame",
    "FrenetMethod",
    "InputFileError",
    "MateReport",
    "MateResult",
    "NormalBreak",
    "PairCheck",
    "ParameterError",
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
