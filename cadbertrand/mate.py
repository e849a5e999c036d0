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
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import NamedTuple

import numpy as np
from numpy.typing import NDArray
from scipy.interpolate import make_lsq_spline

from .bspline import evaluate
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


def check_samples(curve: BSplineCurve, per_span: int) -> NDArray[np.float64]:
    """Dense parameters: ends, knots and ``per_span`` points in each non-empty span."""
    a, b = curve.domain
    k = np.unique(curve.knots[(curve.knots >= a) & (curve.knots <= b)])
    # offsets that avoid the Gauss nodes used for fitting
    frac = (np.arange(per_span) + 0.5) / per_span
    inner = (k[:-1, None] + np.outer(np.diff(k), frac)).ravel()
    return np.unique(np.r_[k, inner])


def classify(curve: BSplineCurve, rtol: float = SHAPE_RTOL, samples: int = 64) -> Classification:
    """Planar, circular helix, Bertrand (``a kappa + b tau = 1``) or not Bertrand.

    Planarity is read from the control points (a B-spline, rational or not, lies in
    a plane iff its control points do); the rest from curvature and torsion at
    ``samples`` points per knot span.
    """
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


def _mate_knots(curve: BSplineCurve, degree: int) -> NDArray[np.float64]:
    """Clamped knots for the mate: the curve's breakpoints, each with the multiplicity
    that lets the mate be as smooth as ``alpha + lambda N`` is there (two orders less
    than the curve)."""
    a, b = curve.domain
    k = curve.knots
    values, counts = np.unique(k[(k > a) & (k < b)], return_counts=True)
    mults = np.minimum(degree, degree - curve.degree + counts + 2)
    inner = np.repeat(values, mults)
    return np.r_[np.full(degree + 1, a), inner, np.full(degree + 1, b)]


def _fit(
    target_t: NDArray[np.float64], target: NDArray[np.float64], knots: NDArray[np.float64], p: int
) -> BSplineCurve:
    spl = make_lsq_spline(target_t, target, knots, p)
    return BSplineCurve(p, knots, spl.c)


def _gauss_samples(knots: NDArray[np.float64], count: int) -> NDArray[np.float64]:
    g, _ = np.polynomial.legendre.leggauss(count)
    br = np.unique(knots)
    mid, half = (br[1:] + br[:-1]) / 2, np.diff(br) / 2
    return np.r_[br[0], (mid[:, None] + np.outer(half, g)).ravel(), br[-1]]


def _fit_adaptive(
    offset: Callable[[NDArray[np.float64]], NDArray[np.float64]],
    knots: NDArray[np.float64],
    p: int,
    tol: float,
    check_t: NDArray[np.float64],
    exact_check: NDArray[np.float64],
    max_refinements: int,
) -> tuple[BSplineCurve, float, NDArray[np.float64], NDArray[np.float64]]:
    """Least-squares fits on ``knots``, halving every span where a check point misses
    ``tol``, until none does. Returns the fit, its error and the check sampling used
    (kept denser than the knots)."""
    for _ in range(max_refinements + 1):
        fit_t = _gauss_samples(knots, p + 2)
        mate = _fit(fit_t, offset(fit_t), knots, p)
        err = np.linalg.norm(evaluate(mate, check_t) - exact_check, axis=1)
        worst = float(err.max())
        if worst <= tol:
            break
        br = np.unique(knots)
        hot = np.unique(
            np.clip(np.searchsorted(br, check_t[err > tol], side="right") - 1, 0, br.size - 2)
        )
        knots = np.sort(np.r_[knots, (br[hot] + br[hot + 1]) / 2])
        extra = check_samples(BSplineCurve(p, knots, np.zeros((knots.size - p - 1, 3))), 8)
        fresh = np.setdiff1d(extra, check_t)
        if fresh.size:
            check_t = np.r_[check_t, fresh]
            exact_check = np.r_[exact_check, offset(fresh)]
            order = np.argsort(check_t)
            check_t, exact_check = check_t[order], exact_check[order]
    return mate, worst, check_t, exact_check


def bertrand_mate(
    curve: BSplineCurve,
    distance: float,
    tol: float = 1e-6,
    *,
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

    Returns
    -------
    MateResult
        ``(curve, report)``. The report says what the first curve is and whether the
        pair is a true Bertrand pair; when it is not, a warning says so (the offset
        is still returned) and a :class:`UserWarning` is issued.

    Raises
    ------
    DegenerateGeometryError
        Where the curvature vanishes inside the curve (the interval is named).
    ParameterError
        For a non-finite distance or a non-positive tolerance.
    """
    if not np.isfinite(distance):
        raise ParameterError(f"distance must be a finite number, got {distance!r}")
    if not (np.isfinite(tol) and tol > 0):
        raise ParameterError(f"tol must be a positive number, got {tol!r}")
    if curve.degree < 2:
        raise DegenerateGeometryError("a degree-1 curve has no principal normal")
    check_t = check_samples(curve, check_per_span)
    _require_normal(curve, check_t)

    def offset(t: NDArray[np.float64]) -> NDArray[np.float64]:
        f = frenet(curve, t)
        return f.point + distance * f.normal

    exact_check = offset(check_t)
    a, b = curve.domain
    best: tuple[int, float, BSplineCurve, NDArray[np.float64], NDArray[np.float64]] | None = None
    # Candidates: degrees 3..8 and the curve's own, each started from the curve's
    # breakpoints (with the multiplicities the offset's continuity needs) and from a
    # single span; the one with the fewest control points within tol wins.
    for p in sorted({*range(3, 9), max(curve.degree, 3)}):
        for knots in (_mate_knots(curve, p), np.r_[np.full(p + 1, a), np.full(p + 1, b)]):
            fit = _fit_adaptive(offset, knots, p, tol, check_t, exact_check, max_refinements)
            mate, worst, ct, ex = fit
            key = (mate.n_control_points if worst <= tol else 10**9, worst)
            if best is None or key < best[:2]:
                best = (*key, mate, ct, ex)
    assert best is not None
    _, _, mate, check_t, exact_check = best

    err = np.linalg.norm(evaluate(mate, check_t) - exact_check, axis=1)
    f1, f2 = frenet(curve, check_t), frenet(mate, check_t)
    dots = np.abs(np.einsum("ij,ij->i", f1.normal, f2.normal))
    crosses = np.linalg.norm(np.cross(f1.normal, f2.normal), axis=1)
    angles = np.arctan2(crosses, dots)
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
    if float(err.max()) > tol:
        notes.append(f"tolerance {tol:g} not reached: max deviation {float(err.max()):.3g}")
    if not f2.valid.all():
        notes.append("the mate has points without a principal normal (cusps or inflections)")
    for note in notes:
        warnings.warn(note, UserWarning, stacklevel=2)
    report = MateReport(
        distance=float(distance),
        tol=float(tol),
        max_deviation=float(err.max()),
        max_normal_angle=float(np.nanmax(angles)) if f2.valid.any() else float("nan"),
        classification=cls,
        is_bertrand_pair=is_pair,
        degree=mate.degree,
        n_control_points=mate.n_control_points,
        check_samples=int(check_t.size),
        warnings=tuple(notes),
    )
    return MateResult(mate, report)
