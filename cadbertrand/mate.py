"""Whole-curve Bertrand mates ``alpha + lambda N``, fitted and measured.

A curve has a Bertrand mate along its whole length iff it is planar (every
distance: the planar offset) or satisfies ``a kappa + b tau = 1`` with constants
``a != 0``, ``b`` (then the mate at distance ``a``); a circular helix (constant
``kappa``, ``tau``) has one at every distance. ``alpha + lambda N`` of a B-spline is
not a B-spline in general, so the mate is fitted (scipy's least-squares B-spline,
with knots refined where the error is too large) and its error is measured on an
independent, denser sampling and reported.
"""

from __future__ import annotations

import enum
import warnings
from dataclasses import dataclass, field
from typing import NamedTuple

import numpy as np
from numpy.typing import NDArray

from .bspline import evaluate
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
    ``samples`` points per knot span.
    """
    require_curve(curve)
    rtol = positive(rtol, "rtol")
    samples = count(samples, "samples", 2, 100_000)
    pts = curve.control_points
    centred = pts - pts.mean(axis=0)
    sv = np.linalg.svd(centred, compute_uv=False)
    flat = float(sv[-1] / sv[0]) if sv[0] > 0 else 0.0
    if flat <= 1e-10:
        return Classification(CurveKind.PLANAR, None, None, flat)
    f = frenet(curve, check_samples(curve, samples))
    if not f.valid.all():
        return Classification(CurveKind.NOT_BERTRAND, None, None, float("inf"))
    kappa, tau = f.curvature, f.torsion
    spread_k = float(np.ptp(kappa) / np.mean(kappa))
    spread_t = float(np.ptp(tau) / max(np.mean(np.abs(tau)), np.finfo(float).tiny))
    if spread_k <= rtol and spread_t <= rtol:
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


def _require_normal(curve: BSplineCurve, t: NDArray[np.float64]) -> None:
    """Refuse curves whose normal vanishes or flips inside, naming the intervals."""
    f = frenet(curve, t)
    flips = np.flatnonzero(np.einsum("ij,ij->i", f.normal[1:], f.normal[:-1]) < 0)
    bad = np.flatnonzero(~f.valid)
    where = sorted(
        {(float(t[max(i - 1, 0)]), float(t[min(i + 1, t.size - 1)])) for i in bad}
        | {(float(t[i]), float(t[i + 1])) for i in flips}
    )
    if where:
        merged: list[list[float]] = []
        for lo, hi in where:
            if merged and lo <= merged[-1][1]:
                merged[-1][1] = max(merged[-1][1], hi)
            else:
                merged.append([lo, hi])
        spans = ", ".join(f"[{lo:.6g}, {hi:.6g}]" for lo, hi in merged[:5])
        raise DegenerateGeometryError(
            f"the curvature vanishes inside the curve, where the normal flips or is undefined: "
            f"t in {spans}; split the curve there"
        )


def _require_continuous_normal(
    curve: BSplineCurve, distance: float, tol: float, angle_tol: float
) -> None:
    """Refuse curves whose normal jumps at a knot (where the curve is only C1 or C0
    and not G2 either): there ``alpha + lambda N`` itself jumps, by about
    ``|lambda|`` times the angle. A jump within ``angle_tol`` that moves the offset
    by no more than ``tol`` passes (build123d's helix: 1e-10 rad)."""
    from .bspline import left_piece

    a, b = curve.domain
    k = curve.knots
    values, counts = np.unique(k[(k > a) & (k < b)], return_counts=True)
    for t in values[counts >= curve.degree - 1]:
        right = frenet(curve, float(t))
        left = frenet(left_piece(curve, float(t)), float(t))
        jump = float(line_angles(right.normal[None], left.normal[None])[0])
        if not right.valid or not left.valid or jump > angle_tol or abs(distance) * jump > tol:
            raise DegenerateGeometryError(
                f"the principal normal jumps by {jump:.3g} rad at the knot t = {float(t)!r} "
                "(the curve is not G2 there), so alpha + lambda N jumps too; split the curve "
                "at that knot"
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


def _fit(
    target_t: NDArray[np.float64], target: NDArray[np.float64], knots: NDArray[np.float64], p: int
) -> BSplineCurve:
    from scipy.interpolate import make_lsq_spline  # 0.5 s to import: only when fitting

    spl = make_lsq_spline(target_t, target, knots, p)
    return BSplineCurve(p, knots, spl.c)


def _gauss_samples(knots: NDArray[np.float64], count: int) -> NDArray[np.float64]:
    g, _ = np.polynomial.legendre.leggauss(count)
    br = np.unique(knots)
    mid, half = (br[1:] + br[:-1]) / 2, np.diff(br) / 2
    return np.r_[br[0], (mid[:, None] + np.outer(half, g)).ravel(), br[-1]]


def line_angles(n1: NDArray[np.float64], n2: NDArray[np.float64]) -> NDArray[np.float64]:
    """Angles (rad) between the lines of unit vectors ``n1``, ``n2`` ((m, 3) float)."""
    dots = np.abs(np.einsum("ij,ij->i", n1, n2))
    return np.arctan2(np.linalg.norm(np.cross(n1, n2), axis=1), dots)


class _Target:
    """``alpha + lambda N`` and ``N`` at a growing set of check parameters (sorted)."""

    def __init__(self, curve: BSplineCurve, distance: float, t: NDArray[np.float64]) -> None:
        self.curve, self.distance = curve, distance
        self.t = np.empty(0)
        self.points = np.empty((0, 3))
        self.normals = np.empty((0, 3))
        self.extend(t)

    def __call__(self, t: NDArray[np.float64]) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        f = frenet(self.curve, t)
        return f.point + self.distance * f.normal, f.normal

    def extend(self, t: NDArray[np.float64]) -> None:
        fresh = np.setdiff1d(t, self.t)
        if not fresh.size:
            return
        points, normals = self(fresh)
        order = np.argsort(np.r_[self.t, fresh])
        self.t = np.r_[self.t, fresh][order]
        self.points = np.r_[self.points, points][order]
        self.normals = np.r_[self.normals, normals][order]


class _Fit(NamedTuple):
    curve: BSplineCurve
    deviation: float
    angle: float


def _fit_adaptive(
    target: _Target,
    knots: NDArray[np.float64],
    p: int,
    tol: float,
    angle_tol: float | None,
    max_refinements: int,
    budget: int,
) -> _Fit | None:
    """Least-squares fits on ``knots``, halving every span where a check point misses
    ``tol`` (or, with ``angle_tol``, where the mate's normal strays from the curve's
    by more), until none does. None once the fit would need more than ``budget``
    control points (another candidate already does better). The check sampling
    grows with the knots so that it stays denser than they are."""
    for _ in range(max_refinements + 1):
        if knots.size - p - 1 > budget:
            return None
        fit_t = _gauss_samples(knots, p + 2)
        mate = _fit(fit_t, target(fit_t)[0], knots, p)
        err = np.linalg.norm(evaluate(mate, target.t) - target.points, axis=1)
        bad = err > tol
        angle = 0.0
        if angle_tol is not None:
            f = frenet(mate, target.t)
            angles = np.where(f.valid, line_angles(f.normal, target.normals), np.pi / 2)
            angle = float(angles.max())
            bad |= angles > angle_tol
        if not bad.any():
            break
        br = np.unique(knots)
        hot = np.unique(
            np.clip(np.searchsorted(br, target.t[bad], side="right") - 1, 0, br.size - 2)
        )
        knots = np.sort(np.r_[knots, (br[hot] + br[hot + 1]) / 2])
        target.extend(span_samples(np.unique(knots), 8))
    return _Fit(mate, float(err.max()), angle)


def _number(name: str, value: object, positive: bool = False) -> float:
    """``value`` as a finite float (and > 0 if ``positive``), else a ParameterError."""
    try:
        x = float(value)  # type: ignore[arg-type]
    except (TypeError, ValueError):
        x = float("nan")
    if not np.isfinite(x) or (positive and x <= 0):
        kind = "a positive number" if positive else "a finite number"
        raise ParameterError(f"{name} must be {kind}, got {value!r}")
    return x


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

    Returns
    -------
    MateResult
        ``(curve, report)``. The report says what the first curve is and whether the
        pair is a true Bertrand pair; when it is not, a warning says so (the offset
        is still returned) and a :class:`UserWarning` is issued.

    Raises
    ------
    DegenerateGeometryError
        Where the curvature vanishes inside the curve (the interval is named), or
        where the normal jumps at a knot (the knot is named).
    ParameterError
        For a non-finite distance or a non-positive tolerance.
    """
    require_curve(curve)
    max_refinements = count(max_refinements, "max_refinements", 0, 64)
    check_per_span = count(check_per_span, "check_per_span", 2, 100_000)
    require_magnitude(curve, MAX_COORDINATE, "the mate", distance=number(distance, "distance"))
    size = max(curve.scale, abs(number(distance, "distance")))
    span = max(curve.scale, np.finfo(float).tiny)
    if angle_tol is None and not np.isfinite(100.0 * positive(tol, "tol") / span):
        raise ParameterError(
            f"tol {tol:g} is too large for a curve of size {curve.scale:.3g}: the default "
            "angle tolerance (100 tol / size) overflows"
        )
    if positive(tol, "tol") < 64 * np.finfo(float).eps * size:
        raise ParameterError(
            f"tol {tol:g} is below what float64 resolves at the size of the curve and the "
            f"distance ({size:.3g}): at least {64 * np.finfo(float).eps * size:.2g}"
        )
    distance = _number("distance", distance)
    tol = _number("tol", tol, positive=True)
    if angle_tol is None:
        angle_tol = 100.0 * tol / max(curve.scale, np.finfo(float).tiny)
    angle_tol = _number("angle_tol", angle_tol, positive=True)
    if curve.degree < 2:
        raise DegenerateGeometryError("a degree-1 curve has no principal normal")
    check_t = check_samples(curve, check_per_span)
    _require_normal(curve, check_t)
    _require_continuous_normal(curve, distance, tol, angle_tol)
    cls = classify(curve)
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

    # Candidates in degrees 3..8 and the curve's own: one span refined as needed,
    # then the curve's breakpoints (with the multiplicities the offset's continuity
    # needs there). Of those within the tolerances the one with the fewest control
    # points wins, else the closest; a candidate stops refining once it needs more
    # control points than the best so far.
    a, b = curve.domain
    target = _Target(curve, float(distance), check_t)
    wanted_angle = angle_tol if is_pair else None
    degrees = sorted({*range(3, 9), max(curve.degree, 3)})
    starts = [(p, np.r_[np.full(p + 1, a), np.full(p + 1, b)]) for p in degrees]
    starts += [(p, _mate_knots(curve, p)) for p in degrees]
    best: tuple[tuple[int, float], _Fit] | None = None
    for p, knots in starts:
        budget = best[0][0] if best is not None and best[0][0] < 10**9 else 10**9
        fit = _fit_adaptive(target, knots, p, tol, wanted_angle, max_refinements, budget)
        if fit is None:
            continue
        ok = fit.deviation <= tol and (wanted_angle is None or fit.angle <= wanted_angle)
        key = (fit.curve.n_control_points if ok else 10**9, fit.deviation)
        if best is None or key < best[0]:
            best = (key, fit)
    mate = best[1].curve if best is not None else curve

    # the report: measured afresh on the whole (densest) check sampling
    err = np.linalg.norm(evaluate(mate, target.t) - target.points, axis=1)
    f2 = frenet(mate, target.t)
    angles = line_angles(target.normals[f2.valid], f2.normal[f2.valid])
    max_angle = float(angles.max()) if angles.size else float("nan")
    if float(err.max()) > tol:
        notes.append(f"tolerance {tol:g} not reached: max deviation {float(err.max()):.3g}")
    if is_pair and not max_angle <= angle_tol:
        notes.append(f"normals within {max_angle:.3g} rad, not {angle_tol:g}")
    if not f2.valid.all():
        notes.append("the mate has points without a principal normal (cusps or inflections)")
    for note in notes:
        warnings.warn(note, UserWarning, stacklevel=2)
    report = MateReport(
        distance=float(distance),
        tol=float(tol),
        max_deviation=float(err.max()),
        max_normal_angle=max_angle,
        classification=cls,
        is_bertrand_pair=is_pair,
        degree=mate.degree,
        n_control_points=mate.n_control_points,
        check_samples=int(target.t.size),
        warnings=tuple(notes),
    )
    return MateResult(mate, report)
