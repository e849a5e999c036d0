"""Vectorized B-spline algorithms: spans, basis functions, derivatives, knot insertion.

Every function takes a scalar or an array of parameters and runs the same code for
both (``np.atleast_1d`` on the way in, unwrapped on the way out).

Which side of a knot: a parameter that equals an interior knot is evaluated on the
span to its *right* (the right-hand limit of the derivatives), as OpenCascade does;
the end of the domain ``t_{m-d}`` is evaluated on the last span, from the left.
"""

from __future__ import annotations

from itertools import pairwise
from math import comb
from typing import NamedTuple

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .checks import count, guarded, number, parameters, require_curve
from .curve import BSplineCurve
from .errors import CurveError, DegenerateGeometryError, ParameterError

__all__ = [
    "check_parameters",
    "component_derivatives",
    "derivative_control_points",
    "derivative_curve",
    "derivatives",
    "evaluate",
    "find_spans",
    "insert_knot",
    "leading_points_matrix",
    "leading_side",
    "left_piece",
    "local_derivatives",
    "right_piece",
    "split",
]

# Parameters per block in the vectorized evaluators: keeps the (degree, block)
# temporaries in cache and bounds memory for million-point queries.
_BLOCK = 16384
#: The same for the gathered path, whose (degree, columns, block) gathers must stay
#: in cache.
_GATHER_BLOCK = 1024


@guarded
def check_parameters(curve: BSplineCurve, t: ArrayLike) -> NDArray[np.float64]:
    """Return ``t`` as a 1-D float array after checking it lies in the domain.

    Raises
    ------
    ParameterError
        If a parameter is not a finite number or lies outside ``curve.domain``.
    """
    require_curve(curve)
    t = parameters(t)
    try:
        u = np.atleast_1d(np.asarray(t, dtype=np.float64))
    except (TypeError, ValueError):
        raise ParameterError(f"parameters must be numbers, got {t!r}") from None
    if u.ndim != 1:
        raise ParameterError(f"parameters must be a scalar or a flat array, got shape {u.shape}")
    if u.size == 0:
        raise ParameterError("no parameters given: the array is empty")
    bad = np.flatnonzero(~np.isfinite(u))
    if bad.size:
        raise ParameterError(f"parameter {float(u[bad[0]])!r} is not finite")
    a, b = curve.domain
    out = np.flatnonzero((u < a) | (u > b))
    if out.size:
        raise ParameterError(f"parameter {float(u[out[0]])!r} is outside the domain [{a!r}, {b!r}]")
    return u


def find_spans(curve: BSplineCurve, u: NDArray[np.float64]) -> NDArray[np.intp]:
    """Span index ``r`` with ``t_r <= u < t_{r+1}`` for each parameter ((m,) int).

    Interior knots go to the span on their right; the domain end to the last
    non-empty span.
    """
    k, d = curve.knots, curve.degree
    last = k.size - d - 2  # index r of the last span [t_r, t_{r+1}) inside the domain
    while k[last] == k[last + 1]:
        last -= 1
    r = np.searchsorted(k, u, side="right")
    r -= 1
    np.maximum(r, d, out=r)
    return np.minimum(r, last, out=r)


def derivative_control_points(
    points: NDArray[np.float64], knots: NDArray[np.float64], degree: int, order: int
) -> list[NDArray[np.float64]]:
    """Control points of the derivative curves up to ``order`` (proof of seed Thm 3.1).

    ``b_i^(r) = (d - r + 1) / (t_{i+d+1} - t_{i+r}) (b_{i+1}^(r-1) - b_i^(r-1))``: the
    ``r``-th derivative is the B-spline of degree ``d - r`` on the knots with ``r``
    knots cut from each end. A zero knot difference means the basis function is
    identically zero, and the point is set to zero (the seed's ``0/0 = 0``).

    Returns
    -------
    list of (n + 1 - r, dim) float
        Entry ``r`` holds ``b^(r)``; entry 0 is ``points`` itself.
    """
    out = [points]
    n1 = points.shape[0]
    for r in range(1, min(order, degree) + 1):
        prev = out[-1]
        i = np.arange(n1 - r)
        den = knots[i + degree + 1] - knots[i + r]
        coef = np.divide(degree - r + 1, den, out=np.zeros_like(den), where=den > 0)
        out.append(coef[:, None] * (prev[1:] - prev[:-1]))
    return out


def _basis_rows(
    knots: NDArray[np.float64],
    degree: int,
    u: NDArray[np.float64],
    span: NDArray[np.intp],
    low: int,
) -> list[NDArray[np.float64]]:
    """Non-zero basis functions of degrees ``low..degree`` at ``u`` ((m,) float).

    ``span`` is one span index ``r`` for all points ((1,) int) or one per point
    ((m,) int). Entry ``j - low`` is ``(j + 1, m)``: ``N_{r-j+s, j}(u)`` for
    ``s = 0..j``, the triangle of the Cox-de Boor recursion (seed eq. 2.1),
    vectorized over the points. Denominators are knot differences that contain the
    span, so they are positive on a non-empty span.
    """
    p = degree
    r = span[None, :]
    idx = np.arange(1, p + 1)[:, None]
    left = u[None, :] - knots[r + 1 - idx]  # left[j-1] = u - t_{r+1-j}
    right = knots[r + idx] - u[None, :]  # right[j-1] = t_{r+j} - u
    row = np.ones((1, u.size))
    rows = [row] if low == 0 else []
    for j in range(1, p + 1):
        rr = right[:j]
        ll = left[j - 1 :: -1] if j > 1 else left[:1]
        # rr[s] + ll[s] = t_{r+1+s} - t_{r+1-j+s}: a constant of the span
        s = np.arange(j)[:, None]
        temp = row / (knots[r + 1 + s] - knots[r + 1 - j + s])
        new = np.empty((j + 1, u.size))
        np.multiply(rr[:1], temp[:1], out=new[:1])
        np.multiply(ll[-1:], temp[-1:], out=new[j:])
        if j > 1:
            np.add(rr[1:] * temp[1:], ll[:-1] * temp[:-1], out=new[1:j])
        row = new
        if j >= low:
            rows.append(row)
    return rows


def _basis_rows_gathered(
    table: _SpanTable,
    knots: NDArray[np.float64],
    degree: int,
    u: NDArray[np.float64],
    span: NDArray[np.intp],
    slot: NDArray[np.intp],
    low: int,
) -> list[NDArray[np.float64]]:
    """:func:`_basis_rows` for one span per parameter, with the knot differences taken
    from the table (the same values, gathered instead of recomputed)."""
    p = degree
    kr = table.knot_rows.take(slot, axis=1)
    left = u - kr[:p]  # left[j-1] = u - t_{r+1-j}
    right = kr[p : 2 * p] - u  # right[j-1] = t_{r+j} - u
    row = np.ones((1, u.size))
    rows = [row] if low == 0 else []
    for j in range(1, p + 1):
        at = 2 * p + j * (j - 1) // 2
        temp = row / kr[at : at + j]
        new = np.empty((j + 1, u.size))
        np.multiply(right[:1], temp[:1], out=new[:1])
        np.multiply(left[:1], temp[-1:], out=new[j:])
        if j > 1:
            a = right[1:j] * temp[1:]
            a += left[j - 1 : 0 : -1] * temp[:-1]
            new[1:j] = a
        row = new
        if j >= low:
            rows.append(row)
    return rows


def _bernstein_rows(
    knots: NDArray[np.float64],
    degree: int,
    u: NDArray[np.float64],
    span: NDArray[np.intp],
    low: int,
) -> list[NDArray[np.float64]]:
    """:func:`_basis_rows_gathered`'s rows for the span table's Bezier coefficients
    (:meth:`_SpanTable.bezier_by_span`, binomials folded in): entry ``n - low`` is
    ``(n + 1, m)``, ``s^i (1 - s)^(n - i)`` with ``s = (u - t_r) / (t_{r+1} - t_r)`` and
    ``1 - s`` formed as ``(t_{r+1} - u) / (t_{r+1} - t_r)``. Products of non-negative
    factors: each is exact to a few ulps."""
    a, b = knots[span], knots[span + 1]
    h = b - a
    sp = np.empty((degree + 1, u.size))
    tp = np.empty((degree + 1, u.size))
    sp[0] = tp[0] = 1.0
    np.divide(u - a, h, out=sp[1])
    np.divide(b - u, h, out=tp[1])
    for i in range(2, degree + 1):
        np.multiply(sp[i - 1], sp[1], out=sp[i])
        np.multiply(tp[i - 1], tp[1], out=tp[i])
    return [sp[: n + 1] * tp[n::-1] for n in range(low, degree + 1)]


#: Spans converted to Bernstein form together, on the first query in any of them
#: (numpy's per-call cost dominates a conversion, so a block costs little more than one
#: span: measured, the helix's 8 spans of degree 12 0.43 ms, 32 spans of the 200-pole
#: cubic 0.26 ms).
BEZIER_BLOCK = 32
#: At most this many blocks are converted in one vectorized pass (bounds the
#: conversion's temporaries).
_BEZIER_PASS = 8

#: Below this many parameters per span on average, evaluation gathers control
#: points per parameter instead of looping over spans (which costs Python time
#: per span).
_GROUP_MIN = 128


# -- evaluation in coordinates local to each span ---------------------------------
#
# Every span ``[t_r, t_{r+1})`` is evaluated in its own frame: coordinates relative
# to one of its control points ``b_ref`` and scaled by a power of two to unit size,
# parameters scaled by a power of two to the domain's length, weights by a power of
# two to the span's largest. Powers of two scale exactly, so nothing is lost, while
# a curve far from the origin keeps the digits of its own size (``w b`` of a distant
# point would round at the size of its distance), and coordinates near 1e77 or
# 1e-100 and domains of length 1e-60 keep their squares and products finite.


class _SpanTable:
    """Per-span local data of one curve (cached on the curve).

    ``slot[r]`` is the row of span ``r``; row ``s`` holds the reference point
    ``ref[s]`` ((3,) float), the exponent ``expo[s]`` such that a local coordinate
    ``x`` means ``ref + x 2**expo``, and the derivative control points of the span
    ``dcp[s, k, i]`` ((order + 1, d + 1, cols) float) in local units with the
    parameter scaled by ``2**-pexp``. Columns: the homogeneous local points
    (``w (b - b_ref)``, ``w``; only ``b - b_ref`` if integral), then two columns of
    bounds, ``|D_k| (w |b - b_ref|)`` and ``|D_k| w``, where ``|D_k|`` is the
    derivative-control-point map with its entries' absolute values (the entries of
    a difference operator alternate in sign, so running the recursion with sums
    instead of differences gives exactly ``|D_k|``).
    """

    def __init__(self, curve: BSplineCurve, order: int) -> None:
        k, d = curve.knots, curve.degree
        last = k.size - d - 2
        spans = np.arange(d, last + 1)
        spans = spans[k[spans] < k[spans + 1]]
        self.slot = np.full(k.size, -1, dtype=np.intp)
        self.slot[spans] = np.arange(spans.size)
        idx = spans[:, None] - d + np.arange(d + 1)[None, :]  # (S, d + 1)
        pts = curve.control_points
        big = float(np.abs(pts).max())
        gexp = int(np.frexp(big)[1]) if big > 0 else 0
        g = np.ldexp(pts, -gexp)  # exact: every coordinate now below 1
        # The reference point: the heaviest control point of the span (the point is
        # drawn towards it, and its own term then carries no rounding), the middle
        # one of an integral curve.
        pick = d // 2 if curve.weights is None else np.argmax(curve.weights[idx], axis=1)
        ref = g[spans - d + pick]
        loc = g[idx] - ref[:, None, :]
        size = np.abs(loc).max(axis=(1, 2))
        sexp = np.where(size > 0, np.frexp(size)[1], 0).astype(np.intp)
        loc = np.ldexp(loc, -sexp[:, None, None])
        self.ref = np.ldexp(ref, gexp)  # the control point itself, exactly
        self.expo = sexp + gexp
        dist = np.sqrt(np.einsum("sij,sij->si", loc, loc))
        if curve.weights is None:
            w = np.ones(idx.shape)
            cols = [loc, dist[..., None], w[..., None]]
            self.loc, self.w = loc, None
        else:
            w = curve.weights[idx]
            w = np.ldexp(w, -np.frexp(w.max(axis=1))[1][:, None])
            cols = [loc * w[..., None], w[..., None], (dist * w)[..., None], w[..., None]]
            self.loc, self.w = loc, w
        level = np.concatenate(cols, axis=2)  # (S, d + 1, cols)
        a, b = curve.domain
        with np.errstate(over="ignore"):
            reach = float(k[-1] - k[0])
        if not np.isfinite(reach):
            raise DegenerateGeometryError(
                f"the knots span [{float(k[0])!r}, {float(k[-1])!r}], whose length is not "
                "representable as a float"
            )
        self.pexp = int(np.frexp(b - a)[1])
        top = min(order, d)
        nb = 2  # bound columns, last
        self.dcp = np.zeros((spans.size, order + 1, d + 1, level.shape[2]))
        self.dcp[:, 0] = level
        for q in range(1, top + 1):
            g0 = spans[:, None] - d + np.arange(d + 1 - q)[None, :]
            den = np.ldexp(k[g0 + d + 1] - k[g0 + q], -self.pexp)
            coef = ((d - q + 1) / den)[..., None]
            new = np.empty((spans.size, d + 1 - q, level.shape[2]))
            new[..., :-nb] = coef * (level[:, 1:, :-nb] - level[:, :-1, :-nb])
            new[..., -nb:] = coef * (level[:, 1:, -nb:] + level[:, :-1, -nb:])
            self.dcp[:, q, : d + 1 - q] = new
            level = new
        self.order = order
        self.degree = d
        # for gathering per parameter: the derivative control points of each k as
        # rows of one table ((sum_k (d + 1 - k) cols_k, S), no bound columns for k = 0
        # or 3), the span last
        by_span = self.dcp.transpose(1, 2, 3, 0)
        blocks = [by_span[q, : d + 1 - q, : None if q in (1, 2) else -2] for q in range(top + 1)]
        self.dcp_shapes = [b.shape[:2] for b in blocks]
        self.dcp_by_span = np.ascontiguousarray(
            np.concatenate([b.reshape(-1, spans.size) for b in blocks], axis=0)
        )
        # one table gathered once per block: the knots t_{r+1-j} (rows 0..d-1) and
        # t_{r+j} (rows d..2d-1), j = 1..d, then the knot differences of level j
        # (rows ``2d + j (j - 1) / 2 + s``), t_{r+1+s} - t_{r+1-j+s}, of each span
        j = np.arange(1, d + 1)[:, None]
        q = np.arange(d)
        parts = [k[spans[None, :] + 1 - j], k[spans[None, :] + j]]
        parts += [
            (k[spans[:, None] + 1 + q[:i]] - k[spans[:, None] + 1 - i + q[:i]]).T
            for i in range(1, d + 1)
        ]
        self.knot_rows = np.ascontiguousarray(np.concatenate(parts, axis=0))
        self._bezier: NDArray[np.float64] | None = None
        self._bezier_done: NDArray[np.bool_] | None = None
        self._bezier_all = False
        self._bezier_t: NDArray[np.float64] | None = None

    def bezier_by_span(
        self, knots: NDArray[np.float64], slots: NDArray[np.intp] | None = None
    ) -> NDArray[np.float64]:
        """:attr:`dcp_by_span` in Bernstein form: every span's Bezier coefficients of
        each derivative, binomials folded in (:func:`cadbertrand.bernstein.coefficients`;
        integral curves), in the same rows. Blocks of :data:`BEZIER_BLOCK` spans are
        converted on first use: those holding ``slots`` (table rows), or all; the
        small-query and the vectorized paths share them."""
        if self._bezier_all:
            return self._bezier  # type: ignore[return-value]
        count = self.dcp_by_span.shape[1]
        if self._bezier is None:
            self._bezier = np.empty_like(self.dcp_by_span)
            self._bezier_done = np.zeros(-(-count // BEZIER_BLOCK), dtype=bool)
        done = self._bezier_done
        wanted = np.arange(done.size) if slots is None else np.unique(slots // BEZIER_BLOCK)
        todo = wanted[~done[wanted]]
        if todo.size:
            from .bernstein import coefficients

            spans = np.flatnonzero(self.slot >= 0)  # span of each table row
            for lo in range(0, todo.size, _BEZIER_PASS):
                blocks = todo[lo : lo + _BEZIER_PASS]
                rows = (blocks[:, None] * BEZIER_BLOCK + np.arange(BEZIER_BLOCK)).ravel()
                rows = rows[rows < count]
                parts = coefficients(self, knots, self.degree, spans[rows])
                self._bezier[:, rows] = np.concatenate(
                    [b.transpose(1, 2, 0).reshape(-1, rows.size) for b in parts], axis=0
                )
                done[blocks] = True
            self._bezier_all = bool(done.all())
        return self._bezier

    def bezier_per_span(self, knots: NDArray[np.float64]) -> NDArray[np.float64]:
        """:meth:`bezier_by_span` of every span, transposed, ``(S, rows)`` and
        C-contiguous: each span's coefficients together, for the compiled kernel (kept
        once made)."""
        if self._bezier_t is None:
            self._bezier_t = np.ascontiguousarray(self.bezier_by_span(knots).T)
        return self._bezier_t


def _span_table(curve: BSplineCurve, order: int) -> _SpanTable:
    cache = curve.__dict__.setdefault("_span_cache", {})
    key = max(order, 3)
    if key not in cache:
        cache[key] = _SpanTable(curve, key)
    return cache[key]


def _local_homogeneous(
    curve: BSplineCurve, u: NDArray[np.float64], order: int
) -> tuple[NDArray[np.float64], NDArray[np.intp], _SpanTable]:
    """``(order + 1, cols, m)``: local homogeneous derivatives and bounds, the table row
    of each parameter ((m,) int) and the table.

    The ``k``-th derivative is the basis of degree ``d - k`` times the span's
    derivative control points (A3.2 of Piegl & Tiller). Many parameters per span:
    grouped by span, one small matrix product per derivative. Few: one vectorized
    pass with the coefficients gathered per parameter; for an integral curve these are
    the span's Bezier coefficients against the Bernstein polynomials
    (:mod:`cadbertrand.bernstein`, :func:`_bernstein_rows`), for a rational one the
    derivative control points against the basis functions.
    """
    d = curve.degree
    top = min(order, d)
    table = _span_table(curve, order)
    span = find_spans(curve, u)
    slot = table.slot[span]
    cols = table.dcp.shape[3]
    out = np.zeros((order + 1, cols, u.size))
    # spans in use: counted as runs (the unique spans of sorted parameters; more for
    # unsorted ones, which the gathered path takes without sorting)
    runs = int(np.count_nonzero(span[1:] != span[:-1])) + 1
    if u.size < _GROUP_MIN * runs:
        integral = curve.weights is None
        by_span = table.bezier_by_span(curve.knots, slot) if integral else table.dcp_by_span
        for c0 in range(0, u.size, _GATHER_BLOCK):
            sl = slice(c0, c0 + _GATHER_BLOCK)
            s = slot[sl]
            if integral:
                rows = _bernstein_rows(curve.knots, d, u[sl], span[sl], d - top)
            else:
                rows = _basis_rows_gathered(table, curve.knots, d, u[sl], span[sl], s, d - top)
            gathered = by_span.take(s, axis=1)
            at = 0
            for k in range(top + 1):
                # the bound columns (last two) serve the first and second derivatives
                nj, nc = table.dcp_shapes[k]
                dk = gathered[at : at + nj * nc].reshape(nj, nc, -1)  # (d - k + 1, nc, m)
                at += nj * nc
                # sum_j dk[j] basis[j], the terms added in order of j (the reduced
                # axis is the outer one: einsum adds term by term, as the compiled
                # kernel does)
                np.einsum("jcm,jm->cm", dk, rows[top - k], out=out[k, :nc, sl])
        return out, slot, table
    perm = None
    if u.size > 1 and np.any(span[1:] < span[:-1]):
        perm = np.argsort(span, kind="stable")
        u, span = u[perm], span[perm]
    cuts = np.r_[0, np.flatnonzero(np.diff(span)) + 1, u.size]
    for lo, hi in pairwise(cuts.tolist()):
        r = int(span[lo])
        s = int(table.slot[r])
        for c0 in range(lo, hi, _BLOCK):
            c1 = min(c0 + _BLOCK, hi)
            rows = _basis_rows(curve.knots, d, u[c0:c1], span[lo : lo + 1], d - top)
            for k in range(top + 1):
                np.matmul(table.dcp[s, k, : d - k + 1].T, rows[top - k], out=out[k, :, c0:c1])
    if perm is not None:
        unsorted = np.empty_like(out)
        unsorted[:, :, perm] = out
        out = unsorted
    return out, slot, table


def _basis_derivatives(
    knots: NDArray[np.float64], d: int, u: NDArray[np.float64], span: NDArray[np.intp], pexp: int
) -> list[NDArray[np.float64]]:
    """``N^(k)`` for k = 0..3 of the span's degree-``d`` basis functions, each (d + 1, m),
    with the parameter scaled by ``2**-pexp``.

    ``N_{j,p}^(k) = p (N_{j,p-1}^(k-1) / (t_{j+p} - t_j)
    - N_{j+1,p-1}^(k-1) / (t_{j+p+1} - t_{j+1}))``, applied ``k`` times to the basis of
    degree ``d - k`` (Piegl & Tiller eq. 2.9).
    """
    top = min(3, d)
    rows = _basis_rows(knots, d, u, span, d - top)
    out = [rows[top]]
    last = knots.size - 1
    for k in range(1, 4):
        if k > top:
            out.append(np.zeros_like(rows[top]))
            continue
        v = rows[top - k]  # degree d - k
        for p in range(d - k + 1, d + 1):
            # degree p from degree p - 1: j = r - p + s, s = 0..p
            j = span[None, :] - p + np.arange(p + 1)[:, None]
            lo = np.ldexp(knots[np.minimum(j + p, last)] - knots[j], -pexp)
            hi = np.ldexp(
                knots[np.minimum(j + p + 1, last)] - knots[np.minimum(j + 1, last)], -pexp
            )
            new = np.zeros((p + 1, u.size))
            with np.errstate(divide="ignore", invalid="ignore"):
                new[1:] += np.where(lo[1:] > 0, v / lo[1:], 0.0)
                new[:-1] -= np.where(hi[:-1] > 0, v / hi[:-1], 0.0)
            v = p * new
        out.append(v)
    return out


def _reduce(
    x: NDArray[np.float64], by: NDArray[np.float64], pivot: NDArray[np.intp]
) -> NDArray[np.float64]:
    """``x - (x_pivot / by_pivot) by`` per column, the pivot entry set to exactly zero."""
    cols = np.arange(x.shape[1])
    piv = by[pivot, cols]
    ok = piv != 0
    f = np.divide(x[pivot, cols], piv, out=np.zeros(x.shape[1]), where=ok)
    y = x - f * by
    y[pivot[ok], cols[ok]] = 0.0
    return y


def _rational_frame_terms(
    curve: BSplineCurve, u: NDArray[np.float64], span: NDArray[np.intp], table: _SpanTable
) -> tuple[NDArray[np.float64], ...]:
    """``c, C', D2, D3, m1, m2`` ((3, m) and (m,)) of a rational curve in local units,
    ``D2`` reduced against ``C'`` and ``D3`` against both, in the coefficients of
    ``q_j = b_j - C``.

    With ``a_j, b_j, c_j = N_j^(k) w_j / w`` (k = 1, 2, 3): ``C' = sum a_j q_j``,
    ``D2 = sum b_j q_j``, ``D3 = sum c_j q_j``. ``b`` is reduced by ``a`` at the pivot
    ``j1`` (the largest ``|a_j q_j|``), ``c`` by ``a`` at ``j1`` and by the reduced
    ``b`` at its own pivot: the pivot terms are then exactly zero instead of rounding
    noise, and ``C' x D2`` and ``det(C', D2, D3)`` are unchanged in exact arithmetic.
    It matters where a heavy weight makes ``C'``, ``D2`` and ``D3`` nearly parallel:
    at a clamped start with ``w_1 >> w_0`` the binormal part of ``D3`` comes from
    ``b_3`` alone and is otherwise swamped by the rounding of the terms along
    ``b_1 - b_0``. ``m1``, ``m2``: ``sum |a_j| |q_j|`` and ``sum |b_j| |q_j|`` (reduced).
    """
    d = curve.degree
    slot = table.slot[span]
    out = [np.empty((3, u.size)) for _ in range(4)] + [np.empty(u.size), np.empty(u.size)]
    for c0 in range(0, u.size, _BLOCK):
        sl = slice(c0, c0 + _BLOCK)
        g = _basis_derivatives(curve.knots, d, u[sl], span[sl], table.pexp)
        w = table.w[slot[sl]].T  # (d + 1, m)
        loc = table.loc[slot[sl]].transpose(1, 2, 0)  # (d + 1, 3, m)
        nw = [gk * w for gk in g]
        wsum = nw[0].sum(axis=0)
        # normalized first (w / w is exactly 1), so that a point at a clamped end is
        # exactly its control point
        p = np.einsum("jm,jim->im", nw[0] / wsum, loc)
        q = loc - p[None]
        qn = np.sqrt(np.einsum("jim,jim->jm", q, q))
        a, b, c = nw[1] / wsum, nw[2] / wsum, nw[3] / wsum
        j1 = np.argmax(np.abs(a) * qn, axis=0)
        b = _reduce(b, a, j1)
        c = _reduce(c, a, j1)
        c = _reduce(c, b, np.argmax(np.abs(b) * qn, axis=0))
        out[0][:, sl] = p
        out[1][:, sl] = np.einsum("jm,jim->im", a, q)
        out[2][:, sl] = np.einsum("jm,jim->im", b, q)
        out[3][:, sl] = np.einsum("jm,jim->im", c, q)
        out[4][sl] = np.einsum("jm,jm->m", np.abs(a), qn)
        out[5][sl] = np.einsum("jm,jm->m", np.abs(b), qn)
    return tuple(out)


class LocalDerivatives(NamedTuple):
    """Derivatives in span-local units (see :func:`local_derivatives`).

    ``ref`` (3, m) and ``expo`` (m,) int place the point: ``C = ref + c[0] 2**expo``;
    ``C^(k) = c[k] 2**(expo - k pexp)``. ``d2``, ``d3`` ((3, m)) are the reduced
    second and third derivatives, ``m1``, ``m2`` ((m,)) the rounding scales of the
    first and second derivatives, all in the same local units as ``c[k]``.
    """

    ref: NDArray[np.float64]
    expo: NDArray[np.intp]
    pexp: int
    c: NDArray[np.float64]
    d2: NDArray[np.float64]
    d3: NDArray[np.float64]
    m1: NDArray[np.float64]
    m2: NDArray[np.float64]


def local_derivatives(
    curve: BSplineCurve, u: NDArray[np.float64], order: int = 3, frame: bool = False
) -> LocalDerivatives:
    """Point and derivatives at checked ``u`` ((m,) float) in coordinates local to the span.

    Rational curves, with ``A`` the homogeneous numerator of the shifted points and
    ``c = C - b_ref``: ``c = A / w``, ``C' = (A' - w' c) / w``,
    ``C'' = (A'' - 2 w' C' - w'' c) / w``,
    ``C''' = (A''' - 3 w' C'' - 3 w'' C' - w''' c) / w`` (Leibniz). The terms along
    ``C'`` and ``C''`` cancel in ``C' x C''`` and ``det(C', C'', C''')`` but their
    rounding does not, so those are formed from the reduced derivatives
    ``D2 = (A'' - w'' c) / w`` and ``D3 = (A''' - w''' c) / w``, with
    ``C' x C'' = C' x D2`` and ``det(C', C'', C''') = det(C', D2, D3)`` exactly.
    For integral curves ``D2 = C''`` and ``D3 = C'''``.

    ``m_k = sum_j |N_j^(k)| w_j |b_j - C| / w`` over the span's basis functions
    (bounded above through ``|D_k|``, see :class:`_SpanTable`) is what rounding of
    the data and of the sums can put into ``C^(k)``, in units of the unit roundoff.

    ``frame=True`` asks only for what the Frenet apparatus needs: for a rational
    curve ``c[0]``, ``c[1]``, ``d2``, ``d3``, ``m1``, ``m2`` then come from
    :func:`_rational_frame_terms` (``d2`` and ``d3`` further reduced), and ``c[2]``,
    ``c[3]`` hold ``d2`` and ``d3``, not ``C''`` and ``C'''``.
    """
    order = max(order, 2)
    rational = curve.weights is not None
    if frame and rational:
        table = _span_table(curve, order)
        span = find_spans(curve, u)
        slot = table.slot[span]
        c0, c1, d2, d3, m1, m2 = _rational_frame_terms(curve, u, span, table)
        c = np.stack([c0, c1, d2, d3])
        return LocalDerivatives(table.ref[slot].T, table.expo[slot], table.pexp, c, d2, d3, m1, m2)
    h, slot, table = _local_homogeneous(curve, u, order)
    dim = 3
    a = h[:, :dim]
    p, q = h[:, -2], h[:, -1]
    if not rational:
        c = a  # a view of the homogeneous rows: nothing to divide
        c0 = a[0]
        d2 = c[2]
        d3 = c[3] if order >= 3 else np.zeros_like(c0)
        dist = np.sqrt(np.einsum("im,im->m", c0, c0))
        m1 = p[1] + dist * q[1]
        m2 = p[2] + dist * q[2]
    else:
        c = np.empty((order + 1, 3, u.size))
        w = h[:, dim]
        inv = 1.0 / w[0]
        c0 = a[0] * inv
        c[0] = c0
        for k in range(1, order + 1):
            v = a[k].copy()
            for i in range(1, k + 1):
                v -= comb(k, i) * w[i] * c[k - i]
            c[k] = v * inv
        d2 = (a[2] - w[2] * c0) * inv
        d3 = (a[3] - w[3] * c0) * inv if order >= 3 else np.zeros_like(c0)
        dist = np.sqrt(np.einsum("im,im->m", c0, c0))
        m1 = (p[1] + dist * q[1]) * inv
        m2 = (p[2] + dist * q[2]) * inv
    return LocalDerivatives(table.ref[slot].T, table.expo[slot], table.pexp, c, d2, d3, m1, m2)


def component_derivatives(
    curve: BSplineCurve, u: NDArray[np.float64], order: int
) -> NDArray[np.float64]:
    """``(order + 1, 3, m)``: ``C .. C^(order)`` by coordinate rows, at checked ``u`` ((m,)).

    The layout the frame assembly works in; :func:`derivatives` is the public form.
    Computed by :func:`local_derivatives` and taken back to the curve's coordinates
    (exactly, by powers of two; a value too large for a float comes back infinite).
    """
    loc = local_derivatives(curve, u, order)
    out = np.empty((order + 1, 3, u.size))
    out[0] = loc.ref + np.ldexp(loc.c[0], loc.expo)
    for k in range(1, order + 1):
        out[k] = np.ldexp(loc.c[k], loc.expo - k * loc.pexp)
    return out


@guarded
def derivatives(curve: BSplineCurve, t: ArrayLike, order: int = 3) -> NDArray[np.float64]:
    """Point and derivatives ``C, C', .., C^(order)`` at ``t``.

    Uses the derivative control points of the seed's proof of Thm 3.1 with the
    basis of degree ``d - r`` for the ``r``-th derivative (Piegl & Tiller A3.2);
    rational curves go through homogeneous coordinates and the Leibniz rule
    ``C^(k) = (A^(k) - sum_{i=1..k} binom(k, i) w^(i) C^(k-i)) / w``.

    Parameters
    ----------
    curve : BSplineCurve
    t : float or (m,) array_like of float
        Parameters in ``curve.domain``.
    order : int
        Highest derivative, ``>= 0``.

    Returns
    -------
    (order + 1, 3) float for a scalar ``t``, (order + 1, m, 3) float for an array.
    """
    require_curve(curve)
    t = parameters(t)
    order = count(order, "order", 0, 64)
    if order < 0:
        raise ParameterError(f"order must be >= 0, got {order}")
    scalar = np.ndim(t) == 0
    u = check_parameters(curve, t)
    out = np.ascontiguousarray(component_derivatives(curve, u, order).transpose(0, 2, 1))
    return out[:, 0] if scalar else out


@guarded
def evaluate(curve: BSplineCurve, t: ArrayLike) -> NDArray[np.float64]:
    """Points on the curve: (3,) float for a scalar ``t``, (m, 3) float for an array."""
    require_curve(curve)
    return derivatives(curve, t, 0)[0]


@guarded
def derivative_curve(curve: BSplineCurve) -> BSplineCurve:
    """The first derivative as a B-spline of degree ``d - 1`` (proof of seed Thm 3.1).

    Only integral curves of degree >= 2 without C0 knots: the derivative of a
    rational curve is not a B-spline of the same kind, a degree-0 curve is outside
    the model, and at a knot of multiplicity ``d`` the derivative jumps.
    """
    require_curve(curve)
    if curve.is_rational:
        raise CurveError("the derivative of a rational curve is not a B-spline curve")
    if curve.degree < 2:
        raise CurveError("the derivative of a degree-1 curve has degree 0, outside the model")
    k, d = curve.knots, curve.degree
    a, b = curve.domain
    values, counts = np.unique(k[(k > a) & (k < b)], return_counts=True)
    if np.any(counts >= d):
        at = float(values[np.argmax(counts >= d)])
        raise CurveError(f"the curve is only C0 at the knot {at!r}: its derivative jumps there")
    pts = derivative_control_points(curve.control_points, k, d, 1)[1]
    return BSplineCurve(d - 1, k[1:-1], pts)


def _insert(
    knots: NDArray[np.float64], p: int, pw: NDArray[np.float64], u: float, times: int
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Boehm's insertion (Piegl & Tiller A5.1) on ``(n + 1, D)`` rows of any width."""
    s = int(np.count_nonzero(knots == u))
    if times == 0:
        return knots, pw
    if s + times > p:
        raise ParameterError(f"knot {u!r} would reach multiplicity {s + times} > degree {p}")
    k = int(np.searchsorted(knots, u, side="right") - 1)
    n = pw.shape[0] - 1
    qk = np.concatenate([knots[: k + 1], np.full(times, u), knots[k + 1 :]])
    qw = np.empty((n + times + 1, pw.shape[1]))
    qw[: k - p + 1] = pw[: k - p + 1]
    qw[k - s + times :] = pw[k - s :]
    rw = pw[k - p : k - s + 1].copy()
    lo = k - p
    for j in range(1, times + 1):
        lo = k - p + j
        for i in range(p - j - s + 1):
            alpha = (u - knots[lo + i]) / (knots[i + k + 1] - knots[lo + i])
            rw[i] = alpha * rw[i + 1] + (1.0 - alpha) * rw[i]
        qw[lo] = rw[0]
        qw[k + times - j - s] = rw[p - j - s]
    for i in range(lo + 1, k - s):
        qw[i] = rw[i - lo]
    return qk, qw


@guarded
def insert_knot(curve: BSplineCurve, t: float, times: int = 1) -> BSplineCurve:
    """Insert the knot ``t`` ``times`` times (Boehm; Piegl & Tiller A5.1).

    The shape is unchanged; rational curves are refined in homogeneous coordinates.
    The multiplicity may not exceed the degree inside the domain.
    """
    require_curve(curve)
    t = number(t, "t")
    times = count(times, "times", 0, curve.degree)
    u = float(check_parameters(curve, t)[0])
    if times < 0:
        raise ParameterError(f"times must be >= 0, got {times}")
    qk, qw = _insert(curve.knots, curve.degree, curve.homogeneous, u, times)
    return BSplineCurve.from_homogeneous(curve.degree, qk, qw, curve.is_rational)


def _piece(
    knots: NDArray[np.float64], p: int, pw: NDArray[np.float64], u: float, right: bool
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Knots and rows of the piece right (or left) of ``u``, clamped at ``u``."""
    s = int(np.count_nonzero(knots == u))
    qk, qw = _insert(knots, p, pw, u, max(p - s, 0))
    idx = np.flatnonzero(qk == u)
    if right:
        b = int(idx[-1])
        return np.concatenate([np.full(p + 1, u), qk[b + 1 :]]), qw[b - p :]
    a = int(idx[0])
    return np.concatenate([qk[:a], np.full(p + 1, u)]), qw[:a]


@guarded
def right_piece(curve: BSplineCurve, t: float) -> BSplineCurve:
    """The piece on ``[t, t_{m-d}]``, clamped at ``t`` (the subdivision of seed Thm 3.5).

    Its first control points are the de Boor points ``b_r^d, b_r^{d-1}, ..`` at ``t``
    and its knot vector is ``[t]*(d+1), t_{r+1}, ..`` (erratum E3: the seed's
    interior formulas must read their knot differences here).
    """
    require_curve(curve)
    t = number(t, "t")
    u = float(check_parameters(curve, t)[0])
    if u >= curve.domain[1]:
        raise ParameterError(f"no curve is left to the right of the end {u!r}")
    knots, rows = _piece(curve.knots, curve.degree, curve.homogeneous, u, right=True)
    return BSplineCurve.from_homogeneous(curve.degree, knots, rows, curve.is_rational)


@guarded
def left_piece(curve: BSplineCurve, t: float) -> BSplineCurve:
    """The piece on ``[t_d, t]``, clamped at ``t``; its last control point is ``C(t)``."""
    require_curve(curve)
    t = number(t, "t")
    u = float(check_parameters(curve, t)[0])
    if u <= curve.domain[0]:
        raise ParameterError(f"no curve is left to the left of the start {u!r}")
    knots, rows = _piece(curve.knots, curve.degree, curve.homogeneous, u, right=False)
    return BSplineCurve.from_homogeneous(curve.degree, knots, rows, curve.is_rational)


@guarded
def split(curve: BSplineCurve, t: float) -> tuple[BSplineCurve, BSplineCurve]:
    """Split at an interior parameter into the pieces on ``[t_d, t]`` and ``[t, t_{m-d}]``."""
    require_curve(curve)
    t = number(t, "t")
    return left_piece(curve, t), right_piece(curve, t)


def leading_side(curve: BSplineCurve, t: float, count: int = 3) -> bool:
    """Whether the leading points at ``t`` are read on the mirrored left-hand piece.

    The leading points ``P_0 .. P_{count-1}`` of a piece clamped at ``t`` carry
    ``C^(i)(t)`` divided by products of the piece's first knot intervals, so a first
    interval ``h`` costs about ``eps / h**i``: a contact one ulp below a knot read on
    the right-hand piece (first interval one ulp) is garbage. As for the closed
    forms (``closed_form._side``), the side with the longer interval is taken: the
    left-hand piece, mirrored, when its last interval ``t - t_r`` is longer than the
    right-hand piece's first one ``t_{r+1} - t`` (always at the end of the domain,
    never at its start). At an interior knot of multiplicity ``s`` both pieces describe
    the same ``C, .., C^(count-1)`` only if ``d - s >= count - 1``; otherwise the
    right-hand piece is read (the right-hand limit, as everywhere else).
    """
    k, d = curve.knots, curve.degree
    a, b = curve.domain
    if t == b:
        return True
    if t == a:
        return False
    r = int(find_spans(curve, np.array([t]))[0])
    lo, hi = float(k[r]), float(k[r + 1])
    if lo < t:
        return t - lo > hi - t
    if d - int(np.count_nonzero(k == t)) < count - 1:
        return False
    below = float(k[np.searchsorted(k, t, side="left") - 1])
    return t - below > hi - t


def leading_points_matrix(curve: BSplineCurve, t: float, count: int) -> NDArray[np.float64]:
    """``(count, n + 1)``: the leading control points of the piece at ``t`` as a linear
    map of the curve's control points (weights held fixed).

    Row ``i`` gives ``P_i = sum_j A_ij b_j``. The piece is the better conditioned of
    the two at ``t`` (:func:`leading_side`): either the first points of the right-hand
    piece (``b_0, b_1, ..`` at a clamped start; the de Boor points
    ``b_r^d, b_r^{d-1}, ..`` inside, seed Thm 3.5), or the mirrored last points of the
    left-hand piece (``b_n, b_{n-1}, ..`` on a clamped end; ``b_r^d, b_{r-1}^{d-1}, ..``
    inside), read as the start of the reversed piece.
    For a rational curve the map acts on Cartesian points: with the weights fixed,
    ``P_i = sum_j H_ij w_j b_j / sum_j H_ij w_j`` where ``H`` is the subdivision of
    the homogeneous points.
    """
    u = float(check_parameters(curve, t)[0])
    n1 = curve.n_control_points
    eye = np.eye(n1)
    mirrored = leading_side(curve, u, count)
    _, rows = _piece(curve.knots, curve.degree, eye, u, right=not mirrored)
    h = rows[::-1][:count] if mirrored else rows[:count]
    if curve.weights is None:
        return h
    hw = h * curve.weights[None, :]
    return hw / hw.sum(axis=1, keepdims=True)
