"""B-spline spans in Bernstein form: the Bezier coefficients of each span.

On a span ``[t_r, t_{r+1}]`` every B-spline basis function is a polynomial, so a
combination of the Bernstein polynomials in ``s = (u - t_r) / (t_{r+1} - t_r)``: a
span's derivative control points (proof of seed Thm 3.1) convert once to Bezier
coefficients, after which a parameter costs ``sum_i C(n, i) b_i s^i (1 - s)^(n - i)``
per derivative instead of the Cox-de Boor triangle (seed eq. 2.1) of the span's
degree. The small-query path (:mod:`cadbertrand.pointwise`) and the vectorized path's
gathered branch (:func:`cadbertrand.bspline.local_derivatives`) evaluate integral
curves this way.
"""

from __future__ import annotations

from functools import cache
from math import comb
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

if TYPE_CHECKING:
    from .bspline import _SpanTable

__all__ = ["coefficients", "matrices"]

@cache
def _triangle_layout(degree: int) -> tuple:
    """The constants of :func:`matrices` for one degree ``d``, by level
    ``p = 1..d``: where the four knots of each function's two factors sit in a span's
    window ``t_{r-d} .. t_{r+d+1}``, where the factors go in the level's two
    ``(d + 1, d)`` matrices (row: function ``i``; column: the function ``i - 1`` or ``i``
    of the level below), and the ``(p, p + 1)`` degree-raising matrices that take a
    coefficient ``f_j`` to ``j`` with weight ``(p - j) / p`` (the ``1 - s`` part) or to
    ``j + 1`` with weight ``(j + 1) / p`` (the ``s`` part)."""
    d = degree
    lv, fn = [], []  # (level index, function) of the existing rise terms, fall terms
    for p in range(1, d + 1):
        lv += [(p - 1, i) for i in range(1, p + 1)]
        fn += [(p - 1, i) for i in range(p)]
    rise = np.array(lv, dtype=np.intp).T  # rows: level, function
    fall = np.array(fn, dtype=np.intp).T
    p_r, p_f = rise[0] + 1, fall[0] + 1
    knots_at = (
        d + rise[1] - p_r,  # t_{r-p+i}
        d + rise[1],  # t_{r+i}
        d + fall[1] + 1,  # t_{r+i+1}
        d + fall[1] - p_f + 1,  # t_{r-p+i+1}
    )
    raise0, raise1 = [], []
    for p in range(1, d + 1):
        j = np.arange(p)
        e0 = np.zeros((p, p + 1))
        e1 = np.zeros((p, p + 1))
        e0[j, j] = (p - j) / p
        e1[j, j + 1] = (j + 1) / p
        raise0.append(e0)
        raise1.append(e1)
    return rise, fall, knots_at, raise0, raise1


def matrices(
    knots: NDArray[np.float64], degree: int, spans: NDArray[np.intp], low: int
) -> list[NDArray[np.float64]]:
    """The Bernstein coefficients of the B-spline basis functions on each of ``spans``.

    Entry ``p - low`` (``p = low..degree``) is ``(S, p + 1, p + 1)``: row ``i`` holds
    the Bezier coefficients, in ``s = (u - t_r) / (t_{r+1} - t_r)``, of
    ``N_{r-p+i, p}`` on the span ``[t_r, t_{r+1}]``. It is the Cox-de Boor recursion
    (seed eq. 2.1) run on coefficients: ``N_{r-p+i, p}`` is ``N_{r-p+i, p-1}`` times
    ``(u - t_{r-p+i}) / (t_{r+i} - t_{r-p+i})`` plus ``N_{r-p+i+1, p-1}`` times
    ``(t_{r+i+1} - u) / (t_{r+i+1} - t_{r-p+i+1})``, and a Bernstein polynomial of
    degree ``p - 1`` times ``l0 (1 - s) + l1 s`` has the coefficients
    ``((p - j) / p) l0 f_j + (j / p) l1 f_{j-1}``. As matrices, level ``p`` is
    ``R0 F E0 + R1 F E1`` with ``F`` the level below, ``R0``, ``R1`` its factors at
    ``s = 0`` and ``s = 1`` (two non-zeros a row) and ``E0``, ``E1`` the degree raising.
    Every factor is non-negative on the span, so nothing cancels, and each column sums
    to one (the basis is a partition of unity): a spline's Bezier coefficients are
    convex combinations of its control points.
    """
    d, m = degree, spans.size
    rise, fall, (lo_at, hi_at, up_at, lo1_at), raise0, raise1 = _triangle_layout(d)
    window = knots[spans[:, None] - d + np.arange(2 * d + 2)]  # t_{r-d} .. t_{r+d+1}
    a, b = window[:, d, None], window[:, d + 1, None]
    lo, hi, up, lo1 = window[:, lo_at], window[:, hi_at], window[:, up_at], window[:, lo1_at]
    # both denominators straddle the span, so they are positive
    rise_den, fall_den = hi - lo, up - lo1
    # per level: rows 0..d the factors at s = 0, rows d+1..2d+1 those at s = 1
    fac = np.zeros((m, d, 2 * (d + 1), d))
    fac[:, rise[0], rise[1], rise[1] - 1] = (a - lo) / rise_den
    fac[:, rise[0], d + 1 + rise[1], rise[1] - 1] = (b - lo) / rise_den
    fac[:, fall[0], fall[1], fall[1]] = (up - a) / fall_den
    fac[:, fall[0], d + 1 + fall[1], fall[1]] = (up - b) / fall_den
    level = np.ones((m, 1, 1))
    out = [level] if low == 0 else []
    for p in range(1, d + 1):
        x = fac[:, p - 1, :, :p] @ level  # (m, 2 (d + 1), p)
        level = x[:, : p + 1] @ raise0[p - 1] + x[:, d + 1 : d + p + 2] @ raise1[p - 1]
        if p >= low:
            out.append(level)
    return out


@cache
def _binomials(n: int) -> NDArray[np.float64]:
    return np.array([comb(n, i) for i in range(n + 1)], dtype=float)[None, :, None]


def coefficients(
    table: _SpanTable, knots: NDArray[np.float64], degree: int, spans: NDArray[np.intp]
) -> list[NDArray[np.float64]]:
    """For each derivative ``k = 0..min(order, degree)`` of the span table: the Bezier
    coefficients of the ``k``-th derivative on each of ``spans`` in the table's local
    units (its derivative control points converted), each multiplied by its binomial
    ``C(n, i)``, ``n = degree - k``: ``(S, n + 1, cols)``, three columns, five for the
    first and second derivatives, whose two bound columns the masks need."""
    top = len(table.dcp_shapes) - 1
    mats = matrices(knots, degree, spans, degree - top)
    slots = table.slot[spans]
    out = []
    for k in range(top + 1):
        n = degree - k
        cols = 5 if k in (1, 2) else 3
        local = table.dcp[slots, k, : n + 1, :cols]  # (S, n + 1, cols)
        bez = np.matmul(mats[top - k].transpose(0, 2, 1), local)
        bez *= _binomials(n)
        out.append(bez)
    return out
