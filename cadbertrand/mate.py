"""Whole-curve Bertrand mates ``alpha + lambda N``, fitted and measured.

A curve has a Bertrand mate along its whole length iff it is planar (every
distance: the planar offset) or satisfies ``a kappa + b tau = 1`` with constants
``a != 0``, ``b`` (then the mate at distance ``a``); a circular helix (constant
``kappa``, ``tau``) has one at every distance. ``alpha + lambda N`` of a B-spline is
not a B-spline in general, so the mate is fitted (banded least-squares B-splines,
knots refined where a check misses; the candidate search is in
:mod:`cadbertrand.mate_fit`) and its error is measured on a sampling that holds no
fitting point, and reported. A mate must be regular: its speed
``|alpha'| |(1 - lambda kappa) T + lambda tau B|`` (Frenet) must not vanish.
"""

from __future__ import annotations

import enum
import warnings
from dataclasses import dataclass, field
from typing import NamedTuple

import numpy as np
from numpy.typing import NDArray

from .bounds import curvature_reaches
from .bspline import derivatives, evaluate, find_spans
from .checks import (
    MAX_COORDINATE,
    count,
    guarded,
    number,
    positive,
    require_curve,
    require_magnitude,
)
from .curve import BSplineCurve
from .errors import DegenerateGeometryError, ParameterError
from .frenet import frenet
from .mate_fit import CHUNK, Fit, Search, Target, frames, line_angles
from .pieces import DEFAULT_ZERO_TOL, BreakKind, NormalBreak, normal_breaks, sub_curve

__all__ = [
    "Classification",
    "CurveKind",
    "MateReport",
    "MateResult",
    "bertrand_mate",
    "classify",
]

#: Relative tolerance for "constant" curvature and torsion and for ``a kappa + b tau = 1``.
SHAPE_RTOL = 1e-6
#: The most least-squares fits one mate may take, over all its candidates.
MAX_FITS = 120
#: The pole budget of a mate: this many, plus :data:`POLES_PER_POLE` per control
#: point of the curve.
POLE_FLOOR = 256
POLES_PER_POLE = 32
#: About the most parameters in the report's (and the classification's) sampling.
REPORT_SAMPLES = 400_000
#: ``kappa L`` at a sample below which its span is searched for zeros of the curvature.
SCREEN_KAPPA = 1e-3
#: Turn of the normal (rad) between neighbouring samples beyond which their span is searched.
SCREEN_ANGLE = 0.5


class CurveKind(enum.Enum):
    """What a curve is, as far as Bertrand mates go."""

    PLANAR = "planar"
    CIRCULAR_HELIX = "circular helix"
    BERTRAND = "Bertrand curve"
    NOT_BERTRAND = "not Bertrand"


@dataclass(frozen=True)
class Classification:
    """The kind of a curve, with the fitted Bertrand constants where they apply.

    Attributes
    ----------
    kind : CurveKind
    a, b : float or None
        ``a kappa + b tau = 1`` (a true mate exists at distance ``a``); None for
        planar curves, circular helices (every ``a`` fits) and non-Bertrand curves.
    residual : float
        For a Bertrand or non-Bertrand curve ``max |a kappa + b tau - 1|`` over the
        samples; for a helix the relative spread of ``kappa`` and ``tau``; for a
        planar curve the out-of-plane spread of the control points over their size.
    """

    kind: CurveKind
    a: float | None
    b: float | None
    residual: float


def span_samples(breakpoints: NDArray[np.float64], per_span: int) -> NDArray[np.float64]:
    """The breakpoints and ``per_span`` evenly placed points inside each span between them.

    The inner points sit at ``(i + 1/2) / per_span`` of a span, away from the Gauss
    nodes the mate is fitted at.
    """
    frac = (np.arange(per_span) + 0.5) / per_span
    inner = (breakpoints[:-1, None] + np.outer(np.diff(breakpoints), frac)).ravel()
    return np.unique(np.r_[breakpoints, inner])


def check_samples(curve: BSplineCurve, per_span: int) -> NDArray[np.float64]:
    """Dense parameters: ends, knots and ``per_span`` points in each non-empty span."""
    a, b = curve.domain
    return span_samples(np.unique(curve.knots[(curve.knots >= a) & (curve.knots <= b)]), per_span)


@guarded
def classify(curve: BSplineCurve, rtol: float = SHAPE_RTOL, samples: int = 64) -> Classification:
    """Planar, circular helix, Bertrand (``a kappa + b tau = 1``) or not Bertrand.

    Planarity is read from the control points (a B-spline, rational or not, lies in
    a plane iff its control points do); the rest from curvature and torsion at
    ``samples`` points per knot span (fewer on curves of very many spans, at least 4).
    """
    require_curve(curve)
    rtol = positive(rtol, "rtol")
    samples = count(samples, "samples", 2, 100_000)
    spans = max(int(np.unique(curve.knots).size) - 1, 1)
    t = check_samples(curve, max(4, min(samples, REPORT_SAMPLES // spans)))
    parts = frames(curve, t)
    return _classify(
        curve,
        t,
        np.concatenate([f.curvature for f in parts]),
        np.concatenate([f.torsion for f in parts]),
        np.concatenate([f.valid for f in parts]),
        rtol,
    )


def _rounding_noise(
    curve: BSplineCurve, t: NDArray[np.float64], tau: NDArray[np.float64]
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """What rounding can put into the relative curvature and torsion at ``t``.

    The ``k``-th derivative is formed from differences of control points scaled by
    up to ``(2 d / h)^k`` on a span of length ``h``, so it carries an absolute error of
    about ``u A (2 d / h)^k``, with ``A`` the largest control point of the span (in
    absolute coordinates, as the differences are taken) and ``u`` the unit roundoff.
    Curvature reads ``C''`` across ``C'`` (relative error ``u A (2 d / h)^2 / |C''_perp|``),
    torsion ``C'''`` along the binormal (``u A (2 d / h)^3 |C'| / |C' x C''|``). On the
    long spans of a design curve these are far below 1e-6; on the short spans of a
    finely split curve of high degree they are not, and the classification must not
    read that noise as shape.
    """
    d = curve.degree
    r = find_spans(curve, t)
    h = curve.knots[r + 1] - curve.knots[r]
    size = np.linalg.norm(curve.control_points, axis=1)
    if curve.weights is not None:
        size = size * float(curve.weights.max() / curve.weights.min())
    span_size = np.lib.stride_tricks.sliding_window_view(size, d + 1).max(axis=1)[r - d]
    der = derivatives(curve, t, 2)
    speed = np.linalg.norm(der[1], axis=1)
    cross = np.linalg.norm(np.cross(der[1], der[2]), axis=1)
    u = np.finfo(float).eps / 2
    g = 2.0 * d / h
    with np.errstate(divide="ignore", invalid="ignore"):
        noise_k = u * span_size * (g**2 * speed / cross + 3.0 * g / speed)
        noise_t = u * span_size * g**3 * speed / cross / np.abs(tau) + 2.0 * noise_k
    return np.nan_to_num(noise_k, nan=np.inf), np.nan_to_num(noise_t, nan=np.inf)


def _constant(
    curve: BSplineCurve,
    t: NDArray[np.float64],
    kappa: NDArray[np.float64],
    tau: NDArray[np.float64],
    rtol: float,
) -> bool:
    """Whether curvature and torsion are constant to ``rtol`` (relative to their
    medians), allowing at each sample what rounding can put there
    (:func:`_rounding_noise`, computed only where ``rtol`` alone is exceeded), so
    that the answer does not depend on how finely the same curve is split."""
    km, tm = float(np.median(kappa)), float(np.median(tau))
    if km <= 0 or tm == 0:
        return False
    dev_k = np.abs(kappa - km) / km
    dev_t = np.abs(tau - tm) / abs(tm)
    out = np.flatnonzero((dev_k > rtol) | (dev_t > rtol))
    if not out.size:
        return True
    if out.size > t.size // 2:  # most samples disagree: no helix, whatever the noise
        return False
    noise_k, noise_t = _rounding_noise(curve, t[out], tau[out])
    return bool(np.all(dev_k[out] <= rtol + noise_k) and np.all(dev_t[out] <= rtol + noise_t))


def _classify(
    curve: BSplineCurve,
    t: NDArray[np.float64],
    kappa: NDArray[np.float64],
    tau: NDArray[np.float64],
    valid: NDArray[np.bool_],
    rtol: float,
) -> Classification:
    """:func:`classify` from curvature and torsion sampled along the curve."""
    pts = curve.control_points
    centred = pts - pts.mean(axis=0)
    sv = np.linalg.svd(centred, compute_uv=False)
    flat = float(sv[-1] / sv[0]) if sv[0] > 0 else 0.0
    if flat <= 1e-10:
        return Classification(CurveKind.PLANAR, None, None, flat)
    if not valid.all():
        return Classification(CurveKind.NOT_BERTRAND, None, None, float("inf"))
    spread_k = float(np.ptp(kappa) / np.mean(kappa))
    spread_t = float(np.ptp(tau) / max(np.mean(np.abs(tau)), np.finfo(float).tiny))
    if _constant(curve, t, kappa, tau, rtol):
        # every (a, b) with a kappa + b tau = 1 fits: no single pair to report
        return Classification(CurveKind.CIRCULAR_HELIX, None, None, max(spread_k, spread_t))
    design = np.c_[kappa, tau]
    (a, b), *_ = np.linalg.lstsq(design, np.ones_like(kappa), rcond=None)
    residual = float(np.abs(design @ [a, b] - 1.0).max())
    if residual <= rtol and abs(a) * np.mean(kappa) > rtol:
        return Classification(CurveKind.BERTRAND, float(a), float(b), residual)
    return Classification(CurveKind.NOT_BERTRAND, None, None, residual)


@dataclass(frozen=True)
class MateReport:
    """What :func:`bertrand_mate` measured about its result.

    Attributes
    ----------
    distance, tol : float
        As asked.
    max_deviation : float
        ``max |mate(t) - (alpha(t) + distance N(t))|`` on an independent check
        sampling (``check_samples`` parameters, none of them a fitting sample).
    max_normal_angle : float
        Largest angle (rad) between the principal-normal lines of the mate and of
        the curve at corresponding parameters; NaN where the mate has no normal.
    classification : Classification
    is_bertrand_pair : bool
        Whether curve and exact offset form a Bertrand pair at this distance.
    degree, n_control_points, check_samples : int
    warnings : tuple of str
    """

    distance: float
    tol: float
    max_deviation: float
    max_normal_angle: float
    classification: Classification
    is_bertrand_pair: bool
    degree: int
    n_control_points: int
    check_samples: int
    warnings: tuple[str, ...] = field(default=())

    def to_dict(self) -> dict[str, object]:
        """A JSON-ready dict (NaN as ``None``)."""
        c = self.classification

        def num(x: float | None) -> float | None:
            return None if x is None or not np.isfinite(x) else float(x)

        return {
            "distance": self.distance,
            "tol": self.tol,
            "max_deviation": num(self.max_deviation),
            "max_normal_angle": num(self.max_normal_angle),
            "kind": c.kind.value,
            "bertrand_a": num(c.a),
            "bertrand_b": num(c.b),
            "residual": num(c.residual),
            "is_bertrand_pair": self.is_bertrand_pair,
            "degree": self.degree,
            "n_control_points": self.n_control_points,
            "check_samples": self.check_samples,
            "warnings": list(self.warnings),
        }


class MateResult(NamedTuple):
    """The fitted mate and its report (unpacks as ``mate, report``)."""

    curve: BSplineCurve
    report: MateReport


def _breaks_text(breaks: list[NormalBreak]) -> str:
    def one(brk: NormalBreak) -> str:
        if brk.kind is BreakKind.STRAIGHT:
            return f"t in [{brk.start:.9g}, {brk.end:.9g}] (straight)"
        return f"t = {brk.start:.9g} ({brk.kind.value})"

    more = f" and {len(breaks) - 5} more" if len(breaks) > 5 else ""
    return ", ".join(one(b) for b in breaks[:5]) + more


def _require_normal_from(
    curve: BSplineCurve,
    t: NDArray[np.float64],
    valid: NDArray[np.bool_],
    normal: NDArray[np.float64],
    kappa: NDArray[np.float64],
) -> None:
    """Refuse curves whose curvature vanishes somewhere (the normal is undefined there,
    or flips), naming where.

    The zeros are those of ``C' x C''`` that :func:`cadbertrand.pieces.normal_breaks`
    finds per span (roots of a polynomial, not a sampled sign test: a normal that
    turns fast between samples is no flip). It searches the spans where the frames at
    the sorted parameters ``t`` leave any doubt: a normal undefined at a sample,
    ``kappa L`` below :data:`SCREEN_KAPPA` at one, or a turn of more than
    :data:`SCREEN_ANGLE` between neighbouring samples (an inflection flips ``N``, a
    turn of about ``pi``). The rest, where the normal turns gently between samples
    that all have curvature, it clears without the root search (measured: 1 to 3 ms a
    span; on every span of the helix example, 8 spans of degree 12, 22 ms, 40% of
    its whole mate).
    """
    k = curve.knots
    size = max(curve.scale, np.finfo(float).tiny)
    turn = line_angles(normal[1:], normal[:-1])
    turn = np.where(np.einsum("ij,ij->i", normal[1:], normal[:-1]) < 0, np.pi, turn)
    low = ~valid | (kappa * size < SCREEN_KAPPA)
    doubt = ~(np.isfinite(turn) & (turn <= SCREEN_ANGLE)) | low[1:] | low[:-1]
    mid = 0.5 * (t[1:] + t[:-1])
    spans = np.unique(np.r_[find_spans(curve, mid[doubt]), find_spans(curve, t[low])])
    found: list[NormalBreak] = []
    runs = np.split(spans, np.flatnonzero(np.diff(spans) != 1) + 1) if spans.size else []
    for run in runs:
        lo, hi = float(k[run[0]]), float(k[run[-1] + 1])
        piece = sub_curve(curve, lo, hi)
        # kappa * piece.scale <= zero_tol * piece.scale / L: the curve's own threshold
        zero_tol = DEFAULT_ZERO_TOL * max(piece.scale, np.finfo(float).tiny) / size
        found += [
            brk
            for brk in normal_breaks(piece, zero_tol=zero_tol, angle_tol=np.pi)
            if brk.kind is not BreakKind.JUMP
        ]
    hint = "cadbertrand.normal_pieces splits the curve into the pieces along which a mate exists"
    if found:
        raise DegenerateGeometryError(
            "the curvature vanishes on the curve, so the principal normal is undefined or "
            f"flips there: {_breaks_text(found)}; {hint}"
        )
    bad = np.flatnonzero(~valid)
    if bad.size:  # below what the frame resolves, though not zero by normal_breaks
        raise DegenerateGeometryError(
            f"the curvature vanishes to rounding at t = {float(t[bad[0]]):.9g}: the principal "
            f"normal is undefined there; {hint}"
        )


def _require_continuous_normal(
    curve: BSplineCurve, distance: float, tol: float, angle_tol: float
) -> None:
    """Refuse curves whose normal jumps at a knot (where the curve is only C1 or C0
    and not G2 either): there ``alpha + lambda N`` itself jumps, by about
    ``|lambda|`` times the angle. A jump within ``angle_tol`` that moves the offset
    by no more than ``tol`` passes (build123d's helix: 1e-10 rad)."""
    a, b = curve.domain
    k = curve.knots
    values, counts = np.unique(k[(k > a) & (k < b)], return_counts=True)
    at = values[counts >= curve.degree - 1]
    if not at.size:
        return
    reverse = _reversed(curve)  # its right-hand limits are the curve's left-hand ones
    right = frenet(curve, at)
    left = frenet(reverse, np.clip((a + b) - at, a, b))
    jumps = line_angles(right.normal, left.normal)
    ok = right.valid & left.valid & (jumps <= angle_tol) & (abs(distance) * jumps <= tol)
    bad = np.flatnonzero(~ok)
    if bad.size:
        i = int(bad[0])
        raise DegenerateGeometryError(
            f"the principal normal jumps by {float(jumps[i]):.3g} rad at the knot "
            f"t = {float(at[i])!r} (the curve is not G2 there), so alpha + lambda N jumps "
            "too; split the curve at that knot (cadbertrand.normal_pieces splits the curve "
            "into the pieces along which a mate exists)"
        )


def _mate_knots(curve: BSplineCurve, degree: int) -> NDArray[np.float64]:
    """Clamped knots for the mate: the curve's breakpoints, each with the multiplicity
    that lets the mate be as smooth as ``alpha + lambda N`` is there (two orders less
    than the curve), and at least a simple knot."""
    a, b = curve.domain
    k = curve.knots
    values, counts = np.unique(k[(k > a) & (k < b)], return_counts=True)
    mults = np.clip(degree - curve.degree + counts + 2, 1, degree)
    inner = np.repeat(values, mults)
    return np.r_[np.full(degree + 1, a), inner, np.full(degree + 1, b)]


def _require_regular_mate(
    curve: BSplineCurve,
    kind: CurveKind,
    distance: float,
    t: NDArray[np.float64],
    kappa: NDArray[np.float64],
    tau: NDArray[np.float64],
) -> None:
    """Refuse a mate that is not a regular curve.

    ``(alpha + lambda N)' = |alpha'| ((1 - lambda kappa) T + lambda tau B)`` (Frenet):
    the mate's speed vanishes where ``lambda kappa = 1`` and ``tau = 0``. Along a
    planar curve (``tau = 0``) that is wherever ``lambda kappa`` reaches 1, decided
    with the guaranteed per-span curvature bound (a circle at its own radius
    collapses to its centre, refused at once). Elsewhere the speed ratio
    ``sigma = |(1 - lambda kappa, lambda tau)|`` is minimized around each sampled
    local minimum below 1/4 and refused where it comes within ``1e-6`` of zero.
    """
    if distance == 0.0:
        return
    if kind is CurveKind.PLANAR:
        if distance < 0.0:
            return  # lambda kappa <= 0 < 1
        where = curvature_reaches(curve, 1.0 / distance)
        if where is None:
            return
        f = frenet(curve, where)
        rho = 1.0 / float(f.curvature) if f.regular and f.curvature > 0 else 0.0
        raise DegenerateGeometryError(
            f"the distance {distance:g} reaches the radius of curvature ({rho:.6g} at "
            f"t = {where:.9g}): there the planar offset alpha + lambda N has zero speed "
            "(a cusp, or a collapse to the centre) and no normal; a mate needs a distance "
            "below the smallest radius of curvature"
        )
    def sigma(x: NDArray[np.float64]) -> NDArray[np.float64]:
        f = frenet(curve, x)
        return np.hypot(1.0 - distance * f.curvature, distance * f.torsion)

    s = np.hypot(1.0 - distance * kappa, distance * tau)
    # near-zeros of the speed ratio: the (at most 1,000 lowest) local minima of the
    # samples below 1/4, refined by golden-section search between their neighbours
    # (a zero where 1 - lambda kappa touches 0 as tau crosses it hides between samples)
    i = np.flatnonzero((s[1:-1] <= s[:-2]) & (s[1:-1] <= s[2:]) & (s[1:-1] < 0.25)) + 1
    if s[0] < 0.25:
        i = np.r_[0, i]
    if s[-1] < 0.25:
        i = np.r_[i, s.size - 1]
    i = i[np.argsort(s[i], kind="stable")[:1000]]
    best_t, best = t[i], s[i]
    if i.size:
        lo, hi = t[np.maximum(i - 1, 0)], t[np.minimum(i + 1, t.size - 1)]
        g = (np.sqrt(5.0) - 1.0) / 2.0
        x1, x2 = hi - g * (hi - lo), lo + g * (hi - lo)
        f1, f2 = sigma(x1), sigma(x2)
        for _ in range(60):
            left = f1 <= f2
            hi = np.where(left, x2, hi)
            lo = np.where(left, lo, x1)
            x2n = np.where(left, x1, lo + g * (hi - lo))
            x1n = np.where(left, hi - g * (hi - lo), x2)
            fx = sigma(np.where(left, x1n, x2n))
            f1, f2 = np.where(left, fx, f2), np.where(left, f1, fx)
            x1, x2 = x1n, x2n
        x = np.where(f1 <= f2, x1, x2)
        fx = np.minimum(f1, f2)
        better = fx < best
        best_t, best = np.where(better, x, best_t), np.where(better, fx, best)
    low = np.flatnonzero(best <= 1e-6)
    if low.size:
        j = int(low[np.argmin(best[low])])
        raise DegenerateGeometryError(
            f"the mate alpha + {distance:g} N has (nearly) zero speed near "
            f"t = {float(best_t[j]):.9g}: there lambda kappa = 1 and "
            "the torsion vanishes, so |(1 - lambda kappa) T + lambda tau B| = 0 (a cusp)"
        )


def _report_samples(curve: BSplineCurve, per_span: int) -> NDArray[np.float64]:
    """The report's sampling: ``per_span`` points per span, fewer on very long curves
    (at least 4, at most about :data:`REPORT_SAMPLES` in all)."""
    spans = max(int(np.unique(curve.knots).size) - 1, 1)
    return check_samples(curve, max(4, min(per_span, REPORT_SAMPLES // spans)))


@guarded
def bertrand_mate(
    curve: BSplineCurve,
    distance: float,
    tol: float = 1e-6,
    *,
    angle_tol: float | None = None,
    max_refinements: int = 12,
    check_per_span: int = 40,
) -> MateResult:
    """The curve's Bertrand mate ``alpha(t) + distance N(t)``, fitted within ``tol``.

    Parameters
    ----------
    curve : BSplineCurve
        Degree >= 2, with a defined normal everywhere (no inflection inside).
    distance : float
        ``lambda``: signed distance along the principal normal.
    tol : float
        Largest allowed deviation ``|mate(t) - (alpha(t) + lambda N(t))|`` at the same
        parameter ``t``; the mate keeps the parameter correspondence, so a ruled
        surface between the two by parameter has the common normals as rulings.
    angle_tol : float, optional
        For a true Bertrand pair, the largest allowed angle (rad) between the mate's
        principal normal and the curve's at corresponding points: a fit within
        ``tol`` in position can still bend its normals, so these are refined too.
        Default ``100 * tol / L`` with ``L`` the size of the curve's control polygon
        (``curve.scale``): for build123d's helix (``L = 22``) at ``tol = 1e-6``, 4.6e-6
        rad, within the 1e-4 rad that :func:`cadbertrand.check_pair` asks by default.
        An offset that is no Bertrand mate has other normals; there only ``tol``
        applies.
    max_refinements : int
        Halvings of the knot spans per candidate.
    check_per_span : int
        Points per knot span of the curve in the report's sampling (fewer on curves
        of more than 10,000 spans, at least 4).

    Returns
    -------
    MateResult
        ``(curve, report)``. The report says what the first curve is and whether the
        pair is a true Bertrand pair; when it is not, a warning says so (the offset
        is still returned) and a :class:`UserWarning` is issued. Its deviation and
        normal angle are measured with the project's evaluator on the curve's own
        sampling and the winning fit's check points together.

    Raises
    ------
    DegenerateGeometryError
        Where the curvature vanishes on the curve (the parameters are named, found
        as roots per span by :func:`cadbertrand.pieces.normal_breaks`),
        where the normal jumps at a knot (the knot is named), or where the mate
        would not be regular: ``lambda kappa = 1`` with ``tau = 0`` (a cusp; along a
        planar curve wherever the distance reaches the radius of curvature).
    ParameterError
        For a non-finite distance or a non-positive tolerance, or when no fit
        within ``tol`` is found within the work bounds (:data:`MAX_FITS` fits, a
        pole budget of :data:`POLE_FLOOR` + :data:`POLES_PER_POLE` per control point
        of the curve).
    """
    require_curve(curve)
    max_refinements = count(max_refinements, "max_refinements", 0, 64)
    check_per_span = count(check_per_span, "check_per_span", 2, 100_000)
    distance = number(distance, "distance")
    tol = positive(tol, "tol")
    require_magnitude(curve, MAX_COORDINATE, "the mate", distance=distance)
    size = max(curve.scale, abs(distance))
    span = max(curve.scale, np.finfo(float).tiny)
    if angle_tol is None:
        angle_tol = 100.0 * tol / span
        if not np.isfinite(angle_tol):
            raise ParameterError(
                f"tol {tol:g} is too large for a curve of size {curve.scale:.3g}: the "
                "default angle tolerance (100 tol / size) overflows"
            )
    angle_tol = positive(angle_tol, "angle_tol")
    if tol < 64 * np.finfo(float).eps * size:
        raise ParameterError(
            f"tol {tol:g} is below what float64 resolves at the size of the curve and the "
            f"distance ({size:.3g}): at least {64 * np.finfo(float).eps * size:.2g}"
        )
    if curve.degree < 2:
        raise DegenerateGeometryError("a degree-1 curve has no principal normal")
    check_t = _report_samples(curve, check_per_span)
    parts = frames(curve, check_t)
    kappa = np.concatenate([f.curvature for f in parts])
    tau = np.concatenate([f.torsion for f in parts])
    valid = np.concatenate([f.valid for f in parts])
    normals = np.concatenate([f.normal for f in parts])
    _require_normal_from(curve, check_t, valid, normals, kappa)
    _require_continuous_normal(curve, distance, tol, angle_tol)
    cls = _classify(curve, check_t, kappa, tau, valid, SHAPE_RTOL)
    _require_regular_mate(curve, cls.kind, distance, check_t, kappa, tau)
    notes: list[str] = []
    if cls.kind in (CurveKind.PLANAR, CurveKind.CIRCULAR_HELIX):
        is_pair = True
    elif cls.kind is CurveKind.BERTRAND:
        is_pair = abs(distance - (cls.a or 0.0)) <= tol
        if not is_pair:
            notes.append(
                f"a Bertrand curve has its mate at distance a = {cls.a:.9g} only; the offset "
                f"at {distance:g} is not a Bertrand pair"
            )
    else:
        is_pair = False
        notes.append(
            "the curve is not a Bertrand curve (a kappa + b tau = 1 misses by "
            f"{cls.residual:.3g}): the offset is not a Bertrand pair, its normals "
            "are not the curve's"
        )

    plane = _plane(curve, tol) if cls.kind is CurveKind.PLANAR else None
    target = Target(curve, float(distance), plane)
    target._add(check_t)  # the report's sampling, evaluated once (normals checked above)
    best = _search(curve, target, tol, angle_tol if is_pair else None, max_refinements)
    mate = best.curve

    # the report: the project's evaluator on the curve's sampling and the fit's checks
    report_t = np.union1d(check_t, best.check_t)
    # normals everywhere for a true pair (they are part of the promise), else on the
    # curve's own sampling (the angle only shows that they differ)
    framed = np.ones(report_t.size, bool) if is_pair else np.isin(report_t, check_t)
    err, angles, mate_valid = _measure(mate, target, report_t, framed)
    max_angle = float(angles.max()) if angles.size else float("nan")
    if err > tol:
        notes.append(f"tolerance {tol:g} not reached: max deviation {err:.3g}")
    if is_pair and not max_angle <= angle_tol:
        notes.append(f"normals within {max_angle:.3g} rad, not {angle_tol:g}")
    if not mate_valid:
        notes.append("the mate has points without a principal normal (cusps or inflections)")
    for note in notes:
        warnings.warn(note, UserWarning, stacklevel=2)
    report = MateReport(
        distance=float(distance),
        tol=float(tol),
        max_deviation=err,
        max_normal_angle=max_angle,
        classification=cls,
        is_bertrand_pair=is_pair,
        degree=mate.degree,
        n_control_points=mate.n_control_points,
        check_samples=int(report_t.size),
        warnings=tuple(notes),
    )
    return MateResult(mate, report)


#: A relative jump of a curve's first or second derivative at a knot beyond which
#: the offset has a kink there.
KINK_RTOL = 1e-3
#: How far over ``tol`` a kink estimate must be to rule out simple knots.
KINK_FACTOR = 100.0


def _reversed(curve: BSplineCurve) -> BSplineCurve:
    """The curve run backwards, ``t -> a + b - t`` (same normals, derivatives of odd
    order negated; its right-hand limits are the curve's left-hand ones)."""
    a, b = curve.domain
    return BSplineCurve(
        curve.degree,
        (a + b) - curve.knots[::-1],
        curve.control_points[::-1],
        None if curve.weights is None else curve.weights[::-1],
    )


def _kinked(curve: BSplineCurve, distance: float, tol: float) -> bool:
    """Whether ``alpha + lambda N`` has a kink at an interior knot that a fit with
    simple knots could not follow within ``tol`` at the curve's own span lengths.

    A jump of the first or second derivative (more than :data:`KINK_RTOL` of its
    size) is a kink; a jump ``dC3`` of the third turns ``N'`` by about
    ``|dC3| / |C''|``, so the offset's slope jumps by ``|lambda|`` times that, and a
    polynomial across the knot misses it by about a quarter of the jump times the
    span: a kink if that exceeds :data:`KINK_FACTOR` times ``tol`` (a rough estimate,
    kept on the safe side: it only decides which candidates are tried).
    """
    a, b = curve.domain
    k = curve.knots
    br = np.unique(k[(k >= a) & (k <= b)])
    knots = br[1:-1]
    if not knots.size:
        return False
    right = derivatives(curve, knots, 3)
    left = derivatives(_reversed(curve), np.clip((a + b) - knots, a, b), 3)
    jumps = [np.linalg.norm(right[j] - (-1) ** j * left[j], axis=1) for j in (1, 2, 3)]
    sizes = [np.linalg.norm(right[j], axis=1) for j in (1, 2)]
    if np.any(jumps[0] > KINK_RTOL * sizes[0]) or np.any(jumps[1] > KINK_RTOL * sizes[1]):
        return True
    span = np.minimum(np.diff(br)[:-1], np.diff(br)[1:])
    with np.errstate(divide="ignore", invalid="ignore"):
        miss = abs(distance) * jumps[2] / sizes[1] * span / 4.0
    return bool(np.any(np.nan_to_num(miss, nan=np.inf) > KINK_FACTOR * tol))


#: Curves of at most this many spans start their simple-knot candidates at their
#: own breakpoints.
SIMPLE_START = 16
#: A lower degree that misses by more than this (error over tolerance) where the
#: higher degree ended is not tried again from one refinement before.
RETRY_SCORE = 4.0


def _plane(
    curve: BSplineCurve, tol: float
) -> tuple[NDArray[np.float64], NDArray[np.float64]] | None:
    """The plane of a planar curve's control points (their centroid and unit normal,
    the least principal axis), if they lie in it within ``tol / 1000``: projecting
    onto it then moves the mate by far less than its tolerance."""
    pts = curve.control_points
    origin = pts.mean(axis=0)
    normal = np.linalg.svd(pts - origin)[2][-1]
    return (origin, normal) if np.abs((pts - origin) @ normal).max() <= tol / 1000 else None


def _search(
    curve: BSplineCurve,
    target: Target,
    tol: float,
    angle_tol: float | None,
    max_refinements: int,
) -> Fit:
    """Candidates in degrees 3..8 and the curve's own, highest first, from one span
    and from the curve's breakpoints (with the multiplicities the offset's
    continuity needs there); of those within the tolerances the one with the fewest
    control points wins, else the closest."""
    a, b = curve.domain
    k = curve.knots
    breakpoints = np.unique(k[(k >= a) & (k <= b)])
    budget = POLE_FLOOR + POLES_PER_POLE * curve.n_control_points
    degrees = sorted({*range(3, 9), max(curve.degree, 3)}, reverse=True)
    simple = breakpoints[1:-1] if breakpoints.size <= SIMPLE_START + 1 else np.empty(0)
    search = Search(
        target,
        breakpoints,
        tol,
        angle_tol,
        max_refinements,
        budget,
        MAX_FITS,
        2 * (degrees[0] + 2),
    )
    families = [
        # simple knots: at the curve's breakpoints when it has few spans (where every
        # fit from one span would split anyway), else one span
        lambda p: np.r_[np.full(p + 1, a), simple, np.full(p + 1, b)],
        lambda p: _mate_knots(curve, p),
    ]
    if breakpoints.size == 2:
        families = families[:1]  # one span: both families are the same
    elif _kinked(curve, target.distance, tol):
        families = families[1:]  # simple knots cannot follow the offset's kinks
    best: tuple[tuple[float, float], Fit] | None = None
    for family in families:
        # breakpoints the last successful (higher) degree of this family added: where
        # it ended, and one refinement before
        reached: list[NDArray[np.float64]] = []
        for p in degrees:
            base = family(p)
            for extra in reached or [np.empty(0)]:
                knots = np.sort(np.r_[base, np.setdiff1d(extra, base)])
                limit = int(best[0][0]) if best is not None and np.isfinite(best[0][0]) else budget
                fit = search.candidate(knots, p, limit)
                if (fit is not None and fit.ok) or search.first_score > RETRY_SCORE:
                    break  # passed, or missed too far for a coarser start to do better
            if fit is None:
                continue
            key = (float(fit.curve.n_control_points) if fit.ok else np.inf, fit.deviation)
            if fit.ok:
                own = np.unique(base)
                reached = [
                    np.setdiff1d(np.unique(fit.curve.knots), own),
                    np.setdiff1d(np.unique(fit.coarser), own),
                ]
            if best is None or key < best[0]:
                best = (key, fit)
    if best is None:
        raise ParameterError(
            f"no fit of alpha + lambda N within tol {tol:g}"
            + ("" if angle_tol is None else f" and normals within {angle_tol:g} rad")
            + f" in {search.fits} fits with at most {budget} control points "
            f"({POLE_FLOOR} + {POLES_PER_POLE} per control point of the curve): loosen tol, "
            "or split the curve where it bends sharply"
        )
    return search.verify(best[1]) if best[1].ok else best[1]


def _measure(
    mate: BSplineCurve, target: Target, t: NDArray[np.float64], frames_at: NDArray[np.bool_]
) -> tuple[float, NDArray[np.float64], bool]:
    """Largest deviation at ``t``, and where ``frames_at`` the normal-line angles
    where the mate has a normal and whether it has one everywhere (the project's
    evaluator, in chunks)."""
    err, angles, valid = 0.0, [np.empty(0)], True
    for i in range(0, t.size, CHUNK):
        chunk, framed = t[i : i + CHUNK], frames_at[i : i + CHUNK]
        points, normals = target(chunk)
        err = max(err, float(np.linalg.norm(evaluate(mate, chunk) - points, axis=1).max()))
        if framed.any():
            f = frenet(mate, chunk[framed])
            angles.append(line_angles(normals[framed][f.valid], f.normal[f.valid]))
            valid &= bool(f.valid.all())
    return err, np.concatenate(angles), valid
