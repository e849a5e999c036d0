"""The Frenet apparatus at a handful of parameters, on Python floats.

The same mathematics as the vectorized path (:func:`cadbertrand.bspline.local_derivatives`
and the frame assembly of :mod:`cadbertrand.frenet`), computed per parameter without
numpy's per-call overhead: at one parameter numpy spends most of its time dispatching
some hundreds of calls on one-element arrays. The operations are the same and in the
same order, so the results equal the vectorized path's to a few ulps (the vectorized
path may sum a span's products in another order). :func:`cadbertrand.frenet` takes
this path by itself up to :func:`small_query_limit` parameters.
"""

from __future__ import annotations

import math
from bisect import bisect_right

from .bspline import _span_table
from .curve import BSplineCurve
from .errors import DegenerateGeometryError

__all__ = [
    "SMALL_QUERY",
    "SMALL_QUERY_HIGH_DEGREE",
    "SMALL_QUERY_RATIONAL",
    "frame_lists",
    "in_domain",
    "small_query_limit",
]

#: Up to this many parameters :func:`cadbertrand.frenet` evaluates an integral curve
#: of degree up to 5 per parameter on Python floats: the measured crossover with the
#: vectorized path (200-pole cubic: 112 against 123 us at 10 parameters, 128 against
#: 123 us at 12).
SMALL_QUERY = 12
#: The same for integral curves of higher degree (the degree-12 helix: 214 against
#: 207 us at 8 parameters, 258 against 214 us at 10).
SMALL_QUERY_HIGH_DEGREE = 8
#: The same for rational curves (a rational cubic of 40 poles: 235 against 296 us at
#: 6 parameters, 303 against 294 us at 8).
SMALL_QUERY_RATIONAL = 8


def small_query_limit(curve: BSplineCurve) -> int:
    """The most parameters :func:`cadbertrand.frenet` evaluates on this path."""
    if curve.weights is not None:
        return SMALL_QUERY_RATIONAL
    return SMALL_QUERY if curve.degree <= 5 else SMALL_QUERY_HIGH_DEGREE

_U = 2.0**-53
_NAN = float("nan")
_NAN3 = (_NAN, _NAN, _NAN)


class _Curve:
    """A curve's knots and per-span local data as Python lists (cached on the curve)."""

    def __init__(self, curve: BSplineCurve) -> None:
        table = _span_table(curve, 3)
        k = curve.knots
        d = curve.degree
        last = k.size - d - 2
        while k[last] == k[last + 1]:
            last -= 1
        self.table = table
        self.knots = k.tolist()
        self.degree = d
        self.first, self.last = d, last
        self.domain = curve.domain
        self.rational = curve.weights is not None
        self.pexp = table.pexp
        self.spans: dict[int, tuple] = {}

    def span(self, r: int) -> tuple:
        """Span ``r``'s row: reference point, exponent, the local data (derivative control
        points by derivative, or the local points and weights of a rational curve), and
        the knots and knot differences of the basis recursion (constants of the span)."""
        row = self.spans.get(r)
        if row is None:
            t, kn, d = self.table, self.knots, self.degree
            s = int(t.slot[r])
            if self.rational:
                local = (t.loc[s].tolist(), t.w[s].tolist())
            else:
                # point and third derivative need only the coordinates, the first and
                # second also the two bound columns
                top = min(3, d)
                local = tuple(
                    [tuple(p) for p in t.dcp[s, k, : d - k + 1, : 5 if k in (1, 2) else 3].tolist()]
                    for k in range(top + 1)
                )
            lk = [kn[r + 1 - j] for j in range(1, d + 1)]
            rk = [kn[r + j] for j in range(1, d + 1)]
            dens = [[kn[r + 1 + q] - kn[r + 1 - j + q] for q in range(j)] for j in range(d + 1)]
            row = (t.ref[s].tolist(), int(t.expo[s]), local, lk, rk, dens)
            self.spans[r] = row
        return row


def _lists(curve: BSplineCurve) -> _Curve:
    cache = curve.__dict__
    data = cache.get("_pointwise")
    if data is None:
        data = cache["_pointwise"] = _Curve(curve)
    return data


def _rows(row: tuple, d: int, u: float, low: int) -> list[list[float]]:
    """Non-zero basis functions of degrees ``low..d`` at ``u`` on the span of ``row``
    (seed eq. 2.1; the span's knots and knot differences come with the row)."""
    _, _, _, lk, rk, dens = row
    left = [u - x for x in lk]  # left[j-1] = u - t_{r+1-j}
    right = [x - u for x in rk]  # right[j-1] = t_{r+j} - u
    prev = [1.0]
    rows = [prev] if low == 0 else []
    for j in range(1, d + 1):
        new = []
        push = new.append
        saved = 0.0
        for rs, ls, x, den in zip(right, left[j - 1 :: -1], prev, dens[j], strict=False):
            temp = x / den
            push(rs * temp + saved)
            saved = ls * temp
        push(saved)
        prev = new
        if j >= low:
            rows.append(new)
    return rows


def _dot3(basis: list[float], points: list[tuple]) -> tuple[float, float, float]:
    ax = ay = az = 0.0
    for b, (px, py, pz) in zip(basis, points, strict=True):
        ax += px * b
        ay += py * b
        az += pz * b
    return ax, ay, az


def _dot5(basis: list[float], points: list[tuple]) -> tuple[float, ...]:
    ax = ay = az = ap = aq = 0.0
    for b, (px, py, pz, pp, pq) in zip(basis, points, strict=True):
        ax += px * b
        ay += py * b
        az += pz * b
        ap += pp * b
        aq += pq * b
    return ax, ay, az, ap, aq


_ZERO3 = (0.0, 0.0, 0.0)
_ZERO5 = (0.0, 0.0, 0.0, 0.0, 0.0)


def _integral(data: _Curve, u: float, r: int) -> tuple:
    d = data.degree
    top = min(3, d)
    row = data.span(r)
    rows = _rows(row, d, u, d - top)
    dcp = row[2]
    # the k-th derivative: the basis of degree d - k against d - k + 1 derivative points
    c0 = _dot3(rows[top], dcp[0])
    x1, y1, z1, p1, q1 = _dot5(rows[top - 1], dcp[1]) if top >= 1 else _ZERO5
    x2, y2, z2, p2, q2 = _dot5(rows[top - 2], dcp[2]) if top >= 2 else _ZERO5
    c3 = _dot3(rows[0], dcp[3]) if top >= 3 else _ZERO3
    dist = math.sqrt(c0[0] * c0[0] + c0[1] * c0[1] + c0[2] * c0[2])
    m1 = p1 + dist * q1
    m2 = p2 + dist * q2
    return row[0], row[1], c0, (x1, y1, z1), (x2, y2, z2), c3, m1, m2


def _basis_derivatives(
    kn: list[float], row: tuple, d: int, u: float, r: int, pexp: int
) -> list[list[float]]:
    top = min(3, d)
    rows = _rows(row, d, u, d - top)
    out = [rows[top]]
    last = len(kn) - 1
    for k in range(1, 4):
        if k > top:
            out.append([0.0] * (d + 1))
            continue
        v = rows[top - k]
        for p in range(d - k + 1, d + 1):
            new = []
            for s in range(p + 1):
                j = r - p + s
                a = b = 0.0
                if s >= 1:
                    lo = math.ldexp(kn[min(j + p, last)] - kn[j], -pexp)
                    a = v[s - 1] / lo if lo > 0 else 0.0
                if s < p:
                    hi = math.ldexp(kn[min(j + p + 1, last)] - kn[min(j + 1, last)], -pexp)
                    b = v[s] / hi if hi > 0 else 0.0
                new.append(p * ((0.0 + a) - b))
            v = new
        out.append(v)
    return out


def _reduce(x: list[float], by: list[float], pivot: int) -> list[float]:
    piv = by[pivot]
    f = x[pivot] / piv if piv != 0 else 0.0
    y = [xi - f * bi for xi, bi in zip(x, by, strict=True)]
    if piv != 0:
        y[pivot] = 0.0
    return y


def _rational(data: _Curve, u: float, r: int) -> tuple:
    d = data.degree
    row = data.span(r)
    ref, expo, (loc, w) = row[0], row[1], row[2]
    g = _basis_derivatives(data.knots, row, d, u, r, data.pexp)
    nw = [[gk[j] * w[j] for j in range(d + 1)] for gk in g]
    wsum = 0.0
    for x in nw[0]:
        wsum += x
    beta = [x / wsum for x in nw[0]]
    p = [0.0, 0.0, 0.0]
    for j in range(d + 1):
        for i in range(3):
            p[i] += beta[j] * loc[j][i]
    q = [[loc[j][i] - p[i] for i in range(3)] for j in range(d + 1)]
    qn = [math.sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]) for v in q]
    a, b, c = ([x / wsum for x in nw[k]] for k in (1, 2, 3))
    j1 = max(range(d + 1), key=lambda j: abs(a[j]) * qn[j])
    b = _reduce(b, a, j1)
    c = _reduce(c, a, j1)
    j2 = max(range(d + 1), key=lambda j: abs(b[j]) * qn[j])
    c = _reduce(c, b, j2)
    sums = []
    for coef in (a, b, c):
        acc = [0.0, 0.0, 0.0]
        for j in range(d + 1):
            for i in range(3):
                acc[i] += coef[j] * q[j][i]
        sums.append(acc)
    m1 = m2 = 0.0
    for j in range(d + 1):
        m1 += abs(a[j]) * qn[j]
        m2 += abs(b[j]) * qn[j]
    return ref, expo, p, sums[0], sums[1], sums[2], m1, m2


def in_domain(curve: BSplineCurve, u: list[float]) -> bool:
    """True when every float of ``u`` lies in ``curve.domain`` (False for NaN)."""
    a, b = _lists(curve).domain
    return all(a <= t <= b for t in u)


def frame_lists(
    curve: BSplineCurve, u: list[float], curvature_rtol: float, speed_rtol: float
) -> list[tuple]:
    """The apparatus at checked ``u`` (a few floats in the domain), one tuple per
    parameter: point, tangent, normal, binormal (3-tuples), curvature, torsion, speed,
    valid, regular."""
    data = _lists(curve)
    kn, pexp = data.knots, data.pexp
    first, last = data.first, data.last
    fn = _rational if data.rational else _integral
    ldexp, sqrt, isfinite = math.ldexp, math.sqrt, math.isfinite
    out = []
    for t in u:
        r = min(max(bisect_right(kn, t) - 1, first), last)
        ref, expo, c0, (x1, y1, z1), (x2, y2, z2), (x3, y3, z3), m1, m2 = fn(data, t, r)
        speed = sqrt(x1 * x1 + y1 * y1 + z1 * z1)
        acc = sqrt(x2 * x2 + y2 * y2 + z2 * z2)
        cx, cy, cz = y1 * z2 - z1 * y2, z1 * x2 - x1 * z2, x1 * y2 - y1 * x2
        cn2 = cx * cx + cy * cy + cz * cz
        cn = sqrt(cn2)
        regular = speed > 0 and _U * m1 <= speed_rtol * speed
        valid = regular and cn > 0 and _U * (m2 * speed + acc * m1) <= curvature_rtol * cn
        point = (
            ref[0] + ldexp(c0[0], expo),
            ref[1] + ldexp(c0[1], expo),
            ref[2] + ldexp(c0[2], expo),
        )
        tangent = normal = binormal = _NAN3
        kappa = tau = _NAN
        try:
            out_speed = ldexp(speed, expo - pexp)
        except OverflowError:
            out_speed = math.inf
        if regular:
            tx, ty, tz = x1 / speed, y1 / speed, z1 / speed
            tangent = (tx, ty, tz)
            kappa = 0.0
            if valid:
                bx, by, bz = cx / cn, cy / cn, cz / cn
                binormal = (bx, by, bz)
                normal = (by * tz - bz * ty, bz * tx - bx * tz, bx * ty - by * tx)
                try:
                    kappa = ldexp(cn / (speed * speed * speed), -expo)
                    tau = ldexp((cx * x3 + cy * y3 + cz * z3) / cn2, -expo)
                except OverflowError:
                    kappa = math.inf
            bad = not isfinite(out_speed) or out_speed == 0
            if valid and (not isfinite(kappa * tau) or kappa == 0):
                bad = True
            if bad:
                raise DegenerateGeometryError(
                    "the curve's size and parameter range are too far apart in magnitude: "
                    "its speed, curvature or torsion is not representable as a float"
                )
        out.append((point, tangent, normal, binormal, kappa, tau, out_speed, valid, regular))
    return out
