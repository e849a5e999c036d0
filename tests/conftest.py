"""Shared test helpers: random curve strategies and the OpenCascade oracle."""

from __future__ import annotations

import importlib.util

import numpy as np
import pytest
from hypothesis import HealthCheck, settings
from hypothesis import strategies as st

from cadbertrand import BSplineCurve

settings.register_profile(
    "default",
    max_examples=60,
    deadline=None,
    suppress_health_check=[HealthCheck.too_slow],
)
settings.load_profile("default")

#: Why CadQuery tests skip: the second test environment holds build123d 0.13 (OCP 8),
#: which CadQuery 2.8 (OCP 7.9) cannot share.
CADQUERY_MISSING = "CadQuery is not installed (the build123d 0.13 / OCP 8 environment)"
HAS_CADQUERY = importlib.util.find_spec("cadquery") is not None
#: Mark a test that needs CadQuery.
needs_cadquery = pytest.mark.skipif(not HAS_CADQUERY, reason=CADQUERY_MISSING)


@st.composite
def curves(
    draw: st.DrawFn,
    min_degree: int = 2,
    max_degree: int = 7,
    rational: bool | None = None,
    clamped: bool | None = True,
    repeated: bool = True,
) -> BSplineCurve:
    """Random curves: degree in range, interior knots possibly repeated (up to
    multiplicity ``degree``; at such a knot right-hand limits are compared), knot
    ranges shifted and scaled, rational or not, clamped or not."""
    d = draw(st.integers(min_degree, max_degree))
    n_inner = draw(st.integers(0, 5))
    seed = draw(st.integers(0, 2**32 - 1))
    rng = np.random.default_rng(seed)
    inner = np.sort(rng.uniform(0.05, 0.95, n_inner))
    # Keep knots apart: closely spaced knots make every evaluator ill-conditioned.
    if n_inner > 1 and np.diff(inner).min() < 0.03:
        inner = np.linspace(0.1, 0.9, n_inner)
    if repeated and n_inner and d >= 2 and draw(st.booleans()):
        mult = draw(st.integers(2, d))
        inner = np.sort(np.r_[inner, [inner[0]] * (mult - 1)])
    is_clamped = draw(st.booleans()) if clamped is None else clamped
    if is_clamped:
        knots = np.r_[np.zeros(d + 1), inner, np.ones(d + 1)]
    else:
        ends = np.linspace(-0.6, 0.0, d + 1)[:-1], np.linspace(1.0, 1.6, d + 1)[1:]
        knots = np.r_[ends[0], 0.0, inner, 1.0, ends[1]]
    scale = 10.0 ** draw(st.floats(-2, 2))
    shift = draw(st.floats(-50, 50))
    knots = knots * scale + shift
    n1 = knots.size - d - 1
    pts = rng.normal(size=(n1, 3)) * 10.0 ** draw(st.floats(-1, 2))
    is_rational = draw(st.booleans()) if rational is None else rational
    weights = rng.uniform(0.5, 2.0, n1) if is_rational else None
    return BSplineCurve(d, knots, pts, weights)


def sample_parameters(curve: BSplineCurve, n: int = 7, seed: int = 0) -> np.ndarray:
    """Both ends, every distinct knot in the domain, and random interior points."""
    a, b = curve.domain
    k = curve.knots
    rng = np.random.default_rng(seed)
    inside = np.unique(k[(k >= a) & (k <= b)])
    return np.unique(np.r_[a, b, inside, rng.uniform(a, b, n)])


def occ_apparatus(geom, t: float) -> dict[str, object]:
    """OCCT's view at ``t``: ``GeomLProp_CLProps`` for T, N, curvature; D1..D3 for torsion.

    Returns NaN normal where OCCT says the curvature is zero (``Normal()`` raises).
    """
    from OCP.GeomLProp import GeomLProp_CLProps
    from OCP.gp import gp_Dir, gp_Pnt, gp_Vec

    props = GeomLProp_CLProps(geom, t, 3, 1e-300)
    p = props.Value()
    tangent = gp_Dir()
    props.Tangent(tangent)
    curvature = props.Curvature()
    normal = np.full(3, np.nan)
    if curvature > 0:
        nd = gp_Dir()
        props.Normal(nd)
        normal = np.array([nd.X(), nd.Y(), nd.Z()])
    pnt, v1, v2, v3 = gp_Pnt(), gp_Vec(), gp_Vec(), gp_Vec()
    geom.D3(t, pnt, v1, v2, v3)
    d1, d2, d3 = (np.array([v.X(), v.Y(), v.Z()]) for v in (v1, v2, v3))
    c = np.cross(d1, d2)
    torsion = float(np.dot(c, d3) / np.dot(c, c))
    return {
        "point": np.array([p.X(), p.Y(), p.Z()]),
        "tangent": np.array([tangent.X(), tangent.Y(), tangent.Z()]),
        "normal": normal,
        "curvature": curvature,
        "torsion": torsion,
        "d1": d1,
        "d2": d2,
        "d3": d3,
    }


def angle(u: np.ndarray, v: np.ndarray) -> float:
    """Angle between two vectors (rad), accurate for small angles."""
    return float(np.arctan2(np.linalg.norm(np.cross(u, v)), np.dot(u, v)))
