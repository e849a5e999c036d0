"""The seed's closed forms for derivatives and the Frenet apparatus, errata corrected.

* End derivatives: Thm 2.6 (eqs. 2.3, 2.4), Thm 3.1 (eqs. 3.1, 3.2) and Thm 3.2
  (eqs. 3.3, 3.4), as printed (they are right).
* The apparatus at ``t_d``: Thm 3.3 (eq. 3.5), with **erratum E1** mended: the factor
  ``(t_{d+1} - t_1)`` in ``kappa`` is squared (the proof's last line also writes
  ``cos Phi`` for ``sin Phi``).
* The apparatus at ``t_{m-d}``: Thm 3.4 (eq. 3.6), with **erratum E2** mended: the
  torsion's leading minus sign is dropped (``sigma`` is the printed angle between
  ``b_{n-3} - b_{n-2}`` and ``(b_n - b_{n-1}) x (b_{n-1} - b_{n-2})``).
* The apparatus at any other ``t*``: Thm 3.5 through subdivision, with **erratum E3**
  mended: Thm 3.3 is applied to the right-hand piece, whose knot vector
  ``[t*]*(d+1), t_{r+1}, ..`` is the one the knot differences must be read in.
  Past the middle of a span the left-hand piece and Thm 3.4 are used instead (same
  values, better conditioning; see ``_piece``).

For rational curves the control-point forms of Thms 3.3/3.4 do not hold; there the
end derivatives of Thms 2.6, 3.1, 3.2 are taken of the weighted points ``(w b, w)``
and divided out by the quotient rule, and the apparatus follows from them.
An unclamped end is first clamped by subdivision, so every ``t`` in the domain is
covered. This is a per-parameter reference path; :func:`cadbertrand.frenet`'s
default vectorized path is the fast one.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from .bspline import left_piece, right_piece
from .curve import BSplineCurve
from .frenet import FrenetFrame, frame_from_components

__all__ = ["end_derivatives", "frenet_at_end", "frenet_at_start", "frenet_closed_form"]

Vec = NDArray[np.float64]


def _start_derivatives_h(p: Vec, t: Vec, d: int) -> tuple[Vec, Vec, Vec, Vec]:
    """Seed eqs. (2.3), (3.1), (3.3): ``B(t_d) .. B'''(t_d)`` of points ``p`` (clamped start)."""
    zero = np.zeros_like(p[0])
    dp = [p[i + 1] - p[i] if i + 1 < len(p) else zero for i in range(3)]
    d1 = d / (t[d + 1] - t[1]) * dp[0]
    d2 = zero
    if d >= 2:
        c = d * (d - 1) / (t[d + 1] - t[2])
        d2 = c / (t[d + 2] - t[2]) * dp[1] - c / (t[d + 1] - t[1]) * dp[0]
    d3 = zero
    if d >= 3:
        c = d * (d - 1) * (d - 2) / (t[d + 1] - t[3])
        d3 = (
            c / ((t[d + 2] - t[3]) * (t[d + 3] - t[3])) * dp[2]
            - c
            * (t[d + 1] - t[2] + t[d + 2] - t[3])
            / ((t[d + 2] - t[2]) * (t[d + 2] - t[3]) * (t[d + 1] - t[2]))
            * dp[1]
            + c / ((t[d + 1] - t[2]) * (t[d + 1] - t[1])) * dp[0]
        )
    return p[0], d1, d2, d3


def _end_derivatives_h(p: Vec, t: Vec, d: int) -> tuple[Vec, Vec, Vec, Vec]:
    """Seed eqs. (2.4), (3.2), (3.4): ``B(t_{m-d}) .. B'''(t_{m-d})`` (clamped end)."""
    m, n = t.size - 1, len(p) - 1
    zero = np.zeros_like(p[0])
    # dq[0] = b_n - b_{n-1}, dq[1] = b_{n-1} - b_{n-2}, dq[2] = b_{n-2} - b_{n-3}
    dq = [p[n - i] - p[n - i - 1] if n - i - 1 >= 0 else zero for i in range(3)]
    d1 = d / (t[m - 1] - t[m - d - 1]) * dq[0]
    d2 = zero
    if d >= 2:
        c = d * (d - 1) / (t[m - 2] - t[m - d - 1])
        d2 = c / (t[m - 1] - t[m - d - 1]) * dq[0] - c / (t[m - 2] - t[m - d - 2]) * dq[1]
    d3 = zero
    if d >= 3:
        c = d * (d - 1) * (d - 2) / (t[m - 3] - t[m - d - 1])
        d3 = (
            c / ((t[m - 2] - t[m - d - 1]) * (t[m - 1] - t[m - d - 1])) * dq[0]
            - c
            * (t[m - 3] - t[m - d - 2] + t[m - 2] - t[m - d - 1])
            / ((t[m - 2] - t[m - d - 2]) * (t[m - 2] - t[m - d - 1]) * (t[m - 3] - t[m - d - 2]))
            * dq[1]
            + c / ((t[m - 3] - t[m - d - 2]) * (t[m - 3] - t[m - d - 3])) * dq[2]
        )
    return p[n], d1, d2, d3


def _dehomogenize(h: tuple[Vec, Vec, Vec, Vec], rational: bool) -> NDArray[np.float64]:
    """``(4, 3)``: Cartesian ``C, C', C'', C'''`` from homogeneous derivatives (Leibniz)."""
    if not rational:
        return np.array(h)
    a = [v[:3] for v in h]
    w = [float(v[3]) for v in h]
    c0 = a[0] / w[0]
    c1 = (a[1] - w[1] * c0) / w[0]
    c2 = (a[2] - 2 * w[1] * c1 - w[2] * c0) / w[0]
    c3 = (a[3] - 3 * w[1] * c2 - 3 * w[2] * c1 - w[3] * c0) / w[0]
    return np.array([c0, c1, c2, c3])


def _piece(curve: BSplineCurve, t: float) -> tuple[BSplineCurve, bool]:
    """A piece of ``curve`` clamped at ``t`` and whether ``t`` is its end (else its start).

    Inside a span the piece on the side of the longer part of the span is taken:
    the piece's control points near ``t`` are spaced like its first knot interval,
    and derivatives read from them lose about ``eps / h**k`` for an interval ``h``,
    so Thm 3.5's right-hand piece alone is ill-conditioned just before a knot.
    Both sides give the same derivatives there (the curve is polynomial on the span).
    At a knot the right-hand piece is taken (the right-hand limit, as OCCT).
    """
    a, b = curve.domain
    if t == b:
        return (curve if curve.clamped_end else left_piece(curve, t)), True
    if t == a:
        return (curve if curve.clamped_start else right_piece(curve, t)), False
    k = curve.knots
    r = int(np.searchsorted(k, t, side="right") - 1)
    if k[r] != t and t - k[r] > k[r + 1] - t:
        return left_piece(curve, t), True
    return right_piece(curve, t), False


def end_derivatives(curve: BSplineCurve, at_end: bool) -> NDArray[np.float64]:
    """``(4, 3)``: ``C, C', C'', C'''`` at ``t_d`` (or ``t_{m-d}``) of a clamped curve.

    Seed Thms 2.6, 3.1 and 3.2; for a rational curve applied to ``(w b, w)``.
    """
    f = _end_derivatives_h if at_end else _start_derivatives_h
    return _dehomogenize(f(curve.homogeneous, curve.knots, curve.degree), curve.is_rational)


def _angle(u: Vec, v: Vec) -> float:
    return float(np.arctan2(np.linalg.norm(np.cross(u, v)), np.dot(u, v)))


def frenet_at_start(curve: BSplineCurve) -> tuple[Vec, Vec, Vec, float, float]:
    """Seed Thm 3.3 at ``t_d`` of a clamped, integral curve: ``T, N, B, kappa, tau``.

    Erratum E1: ``kappa`` carries ``(t_{d+1} - t_1)**2``, not the printed first power.
    The result is NaN where ``Phi = 0`` (the normal is undefined).
    """
    b, t, d = curve.control_points, curve.knots, curve.degree
    u1 = b[1] - b[0]
    u2 = b[2] - b[1] if len(b) > 2 else np.zeros(3)
    u3 = b[3] - b[2] if len(b) > 3 else np.zeros(3)
    x = np.cross(u1, u2)
    l1, l2, l3, lx = (float(np.linalg.norm(v)) for v in (u1, u2, u3, x))
    tangent = u1 / l1
    with np.errstate(divide="ignore", invalid="ignore"):
        big_phi = _angle(u1, u2)
        binormal = x / lx
        normal = u2 / l2 / np.sin(big_phi) - u1 / l1 / np.tan(big_phi)
        kappa = 0.0
        if d >= 2:
            kappa = (
                (d - 1)
                * (t[d + 1] - t[1]) ** 2  # E1: squared
                * l2
                * np.sin(big_phi)
                / (d * (t[d + 1] - t[2]) * (t[d + 2] - t[2]) * l1**2)
            )
        tau = 0.0
        if d >= 3:
            small_phi = _angle(u3, x)
            tau = (
                (d - 2)
                * (t[d + 1] - t[1])
                * (t[d + 1] - t[2])
                * (t[d + 2] - t[2])
                * l3
                * np.cos(small_phi)
                / (
                    d
                    * (t[d + 1] - t[3])
                    * (t[d + 2] - t[3])
                    * (t[d + 3] - t[3])
                    * l1
                    * l2
                    * np.sin(big_phi)
                )
            )
    return tangent, normal, binormal, float(kappa), float(tau)


def frenet_at_end(curve: BSplineCurve) -> tuple[Vec, Vec, Vec, float, float]:
    """Seed Thm 3.4 at ``t_{m-d}`` of a clamped, integral curve: ``T, N, B, kappa, tau``.

    Erratum E2: the torsion's printed leading minus is dropped.
    """
    b, t, d = curve.control_points, curve.knots, curve.degree
    m, n = t.size - 1, len(b) - 1
    v1 = b[n] - b[n - 1]
    v2 = b[n - 1] - b[n - 2] if n >= 2 else np.zeros(3)
    v3 = b[n - 2] - b[n - 3] if n >= 3 else np.zeros(3)
    y = np.cross(v1, v2)
    l1, l2, l3, ly = (float(np.linalg.norm(v)) for v in (v1, v2, v3, y))
    tangent = v1 / l1
    with np.errstate(divide="ignore", invalid="ignore"):
        theta = _angle(v1, v2)
        binormal = -y / ly
        normal = -v2 / l2 / np.sin(theta) + v1 / l1 / np.tan(theta)
        kappa = 0.0
        if d >= 2:
            kappa = (
                (d - 1)
                * (t[m - 1] - t[m - d - 1]) ** 2
                * l2
                * np.sin(theta)
                / (d * (t[m - 2] - t[m - d - 1]) * (t[m - 2] - t[m - d - 2]) * l1**2)
            )
        tau = 0.0
        if d >= 3:
            sigma = _angle(-v3, y)
            tau = (  # E2: no leading minus
                (d - 2)
                / d
                * (t[m - 1] - t[m - d - 1])
                * (t[m - 2] - t[m - d - 1])
                * (t[m - 2] - t[m - d - 2])
                / (
                    (t[m - 3] - t[m - d - 1])
                    * (t[m - 3] - t[m - d - 2])
                    * (t[m - 3] - t[m - d - 3])
                )
                * l3
                * np.cos(sigma)
                / ly
            )
    return tangent, normal, binormal, float(kappa), float(tau)


def frenet_closed_form(
    curve: BSplineCurve, u: NDArray[np.float64], curvature_rtol: float
) -> FrenetFrame:
    """The apparatus at each of ``u`` ((m,) float, in the domain) by the closed forms.

    Validity masks, point and speed come from the closed-form end derivatives with
    the same criteria as the derivative path; for integral curves the frame,
    curvature and torsion are then those of Thm 3.3 / 3.4 on the clamped piece.
    """
    d = np.empty((4, 3, u.size))
    exact: list[tuple[Vec, Vec, Vec, float, float] | None] = []
    for i, ti in enumerate(u):
        piece, at_end = _piece(curve, float(ti))
        d[:, :, i] = end_derivatives(piece, at_end)
        if curve.is_rational:
            exact.append(None)
        else:
            exact.append((frenet_at_end if at_end else frenet_at_start)(piece))
    a, b = curve.domain
    frame = frame_from_components(u, d, curve.scale, b - a, curvature_rtol)
    for i, e in enumerate(exact):
        if e is None or not frame.valid[i]:
            continue
        frame.tangent[i], frame.normal[i], frame.binormal[i] = e[0], e[1], e[2]
        frame.curvature[i], frame.torsion[i] = e[3], e[4]
    return frame
