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

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .checks import count, guarded, number, parameters, require_curve
from .curve import BSplineCurve
from .errors import CurveError, ParameterError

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
    "left_piece",
    "right_piece",
    "split",
]

# Parameters per block in the vectorized evaluators: keeps the (degree, block)
# temporaries in cache and bounds memory for million-point queries.
_BLOCK = 16384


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
    r = np.searchsorted(k, u, side="right") - 1
    return np.clip(r, d, last)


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


#: Below this many parameters per span on average, evaluation gathers control
#: points per parameter instead of looping over spans (which costs Python time
#: per span).
_GROUP_MIN = 128


def _homogeneous_derivatives(
    curve: BSplineCurve, u: NDArray[np.float64], order: int
) -> NDArray[np.float64]:
    """``(order + 1, dim, m)``: derivatives of the (homogeneous) polynomial curve.

    The ``k``-th derivative is the basis of degree ``d - k`` times the derivative
    control points ``b^(k)_{r-d} .. b^(k)_{r-k}`` (A3.2 of Piegl & Tiller). Many
    parameters per span: grouped by span, where the control points are fixed and
    each derivative is one small matrix product. Few: one vectorized pass with the
    control points gathered per parameter. Products may sum in another order for
    other block sizes, so a scalar and an array query agree to a few ulps, not
    always bit for bit.
    """
    d = curve.degree
    top = min(order, d)
    dcp = _cached_dcp(curve, order)
    span = find_spans(curve, u)
    dim = curve.homogeneous.shape[1]
    out = np.zeros((order + 1, dim, u.size))
    if u.size < _GROUP_MIN * np.unique(span).size:
        for c0 in range(0, u.size, _BLOCK):
            sl = slice(c0, c0 + _BLOCK)
            rows = _basis_rows(curve.knots, d, u[sl], span[sl], d - top)
            first = span[sl] - d
            for k in range(top + 1):
                basis, acc = rows[top - k], out[k, :, sl]
                for j in range(d - k + 1):
                    acc += dcp[k][first + j].T * basis[j]
        return out
    perm = None
    if u.size > 1 and np.any(span[1:] < span[:-1]):
        perm = np.argsort(span, kind="stable")
        u, span = u[perm], span[perm]
    cuts = np.r_[0, np.flatnonzero(np.diff(span)) + 1, u.size]
    for lo, hi in pairwise(cuts.tolist()):
        r = int(span[lo])
        for c0 in range(lo, hi, _BLOCK):
            c1 = min(c0 + _BLOCK, hi)
            rows = _basis_rows(curve.knots, d, u[c0:c1], span[lo : lo + 1], d - top)
            for k in range(top + 1):
                np.matmul(dcp[k][r - d : r - k + 1].T, rows[top - k], out=out[k, :, c0:c1])
    if perm is not None:
        unsorted = np.empty_like(out)
        unsorted[:, :, perm] = out
        out = unsorted
    return out


def _cached_dcp(curve: BSplineCurve, order: int) -> list[NDArray[np.float64]]:
    cache = curve.__dict__.setdefault("_dcp_cache", {})
    key = min(order, curve.degree)
    if key not in cache:
        cache[key] = derivative_control_points(curve.homogeneous, curve.knots, curve.degree, key)
    return cache[key]


def component_derivatives(
    curve: BSplineCurve, u: NDArray[np.float64], order: int
) -> NDArray[np.float64]:
    """``(order + 1, 3, m)``: ``C .. C^(order)`` by coordinate rows, at checked ``u`` ((m,)).

    The layout the frame assembly works in; :func:`derivatives` is the public form.
    Rational curves: the Leibniz rule on the homogeneous derivatives.
    """
    h = _homogeneous_derivatives(curve, u, order)
    if curve.weights is None:
        return h
    a, w = h[:, :3], h[:, 3]
    out = np.empty((order + 1, 3, u.size))
    for k in range(order + 1):
        v = a[k].copy()
        for i in range(1, k + 1):
            v -= comb(k, i) * w[i] * out[k - i]
        out[k] = v / w[0]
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


def leading_points_matrix(curve: BSplineCurve, t: float, count: int) -> NDArray[np.float64]:
    """``(count, n + 1)``: the leading control points of the piece at ``t`` as a linear
    map of the curve's control points (weights held fixed).

    Row ``i`` gives ``P_i = sum_j A_ij b_j``: at the end of the domain the mirrored
    last points of the left-hand piece (``b_n, b_{n-1}, ..`` on a clamped end),
    elsewhere the first points of the right-hand piece (``b_0, b_1, ..`` at a
    clamped start; the de Boor points ``b_r^d, b_r^{d-1}, ..`` inside, seed Thm 3.5).
    For a rational curve the map acts on Cartesian points: with the weights fixed,
    ``P_i = sum_j H_ij w_j b_j / sum_j H_ij w_j`` where ``H`` is the subdivision of
    the homogeneous points.
    """
    u = float(check_parameters(curve, t)[0])
    n1 = curve.n_control_points
    eye = np.eye(n1)
    at_end = u == curve.domain[1]
    _, rows = _piece(curve.knots, curve.degree, eye, u, right=not at_end)
    h = rows[::-1][:count] if at_end else rows[:count]
    if curve.weights is None:
        return h
    hw = h * curve.weights[None, :]
    return hw / hw.sum(axis=1, keepdims=True)
