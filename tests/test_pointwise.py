"""The small-query path (:mod:`cadbertrand.pointwise`) against the vectorized path.

Up to ``SMALL_QUERY`` parameters ``frenet`` computes on Python floats; the same
query padded past the threshold runs the vectorized numpy path. The two perform the
same operations in the same order where the vectorized path gathers control points
per parameter, so they agree bit for bit there; the vectorized path's per-span
matrix products (many parameters per span) sum in another order, so there the two
differ by the rounding of those sums as the quantity's conditioning amplifies it
(measured up to 1e-13 relative in curvature on random curves): held to 1e4 ulps.
"""

from __future__ import annotations

import numpy as np
from hypothesis import given

from cadbertrand import frenet, load_curve
from cadbertrand.pointwise import SMALL_QUERY_RATIONAL

from .conftest import curves, sample_parameters

FIELDS = ("point", "tangent", "normal", "binormal", "curvature", "torsion", "speed")


def _same(f, g, n: int, ulps: float, scale: float) -> None:
    assert np.array_equal(f.valid, g.valid[:n]) and np.array_equal(f.regular, g.regular[:n])
    eps = np.finfo(float).eps
    for name in FIELDS:
        a, b = getattr(f, name), getattr(g, name)[:n]
        assert np.array_equal(np.isnan(a), np.isnan(b)), name
        ok = ~np.isnan(b)
        if name == "point":
            tol = ulps * eps * (scale + np.abs(b[ok]).max(initial=0.0))
        elif name in ("curvature", "speed"):
            tol = ulps * eps * np.abs(b[ok])
        elif name == "torsion":
            tol = ulps * eps * (np.abs(b[ok]) + f.curvature[ok])
        else:
            tol = ulps * eps
        assert np.all(np.abs(a[ok] - b[ok]) <= tol), name


@given(curves(min_degree=1, max_degree=12, rational=None, clamped=None))
def test_small_query_equals_the_gathered_vectorized_path(curve):
    u = sample_parameters(curve, n=5)[:SMALL_QUERY_RATIONAL]
    f = frenet(curve, u)
    g = frenet(curve, np.r_[u, u, u])  # past the threshold, few per span: gathered
    _same(f, g, u.size, 0.0, curve.scale)


@given(curves(min_degree=1, max_degree=12, rational=None, clamped=None))
def test_small_query_equals_the_grouped_vectorized_path(curve):
    a, b = curve.domain
    u = np.r_[a, b, np.random.default_rng(0).uniform(a, b, SMALL_QUERY_RATIONAL - 2)]
    f = frenet(curve, u)
    g = frenet(curve, np.r_[u, np.linspace(a, b, 3000)])  # many per span: grouped
    _same(f, g, u.size, 1e4, curve.scale)


def test_small_query_on_the_helix_at_its_knots():
    """build123d's helix (degree 12, knots of multiplicity 11): a scalar query, exactly
    at every knot, equals the vectorized answer."""
    helix = load_curve("example:helix")
    knots = np.unique(helix.knots)
    for t in knots.tolist():
        f, g = frenet(helix, t), frenet(helix, np.r_[t, knots, knots])
        for name in FIELDS:
            assert np.array_equal(getattr(f, name), getattr(g, name)[0]), name
