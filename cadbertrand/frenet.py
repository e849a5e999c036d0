"""The Frenet apparatus: tangent, principal normal, binormal, curvature, torsion.

From derivatives: ``T = C'/|C'|``, ``B = C' x C'' / |C' x C''|``, ``N = B x T``,
``kappa = |C' x C''| / |C'|^3``, ``tau = det(C', C'', C''') / |C' x C''|^2``.

Where the curvature vanishes (a straight run, an inflection) the normal, binormal
and torsion are undefined: they are NaN and ``valid`` is False there; nothing is
guessed. Where the speed vanishes the tangent is undefined too (``regular`` False).
"""

from __future__ import annotations

import enum
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .bspline import check_parameters, component_derivatives
from .checks import guarded, member, parameters, positive, require_curve
from .curve import BSplineCurve

__all__ = ["FrenetFrame", "FrenetMethod", "frame_from_components", "frenet"]

#: Sine of the angle between C' and C'' below which the normal counts as undefined.
#: The normal's angular rounding error is about machine epsilon divided by this
#: sine, so 1e-10 keeps every reported normal within about 1e-6 rad of the truth.
DEFAULT_CURVATURE_RTOL = 1e-10
#: Speed ``|C'|`` times the domain length, relative to the curve's size, below which
#: the speed counts as zero.
DEFAULT_SPEED_RTOL = 1e-12


class FrenetMethod(enum.Enum):
    """How :func:`frenet` computes the apparatus."""

    #: Vectorized derivatives through the derivative control points (any t, any curve).
    DERIVATIVES = "derivatives"
    #: The seed's closed forms: Thm 3.3 at the start, Thm 3.4 at the end, Thm 3.5
    #: (subdivision) inside, errata E1-E3 corrected; see :mod:`cadbertrand.closed_form`.
    CLOSED_FORM = "closed-form"


@dataclass(frozen=True)
class FrenetFrame:
    """The Frenet apparatus at one or more parameters.

    Attributes
    ----------
    t : (m,) float or float
    point, tangent, normal, binormal : (m, 3) float or (3,) float
    curvature, torsion, speed : (m,) float or float
    valid : (m,) bool or bool
        True where the curvature is non-zero, so normal, binormal and torsion are
        defined; they are NaN elsewhere (curvature is then reported, ~0).
    regular : (m,) bool or bool
        True where the speed is non-zero (the tangent is defined).

    Scalar-shaped fields come from a scalar parameter.
    """

    t: NDArray[np.float64]
    point: NDArray[np.float64]
    tangent: NDArray[np.float64]
    normal: NDArray[np.float64]
    binormal: NDArray[np.float64]
    curvature: NDArray[np.float64]
    torsion: NDArray[np.float64]
    speed: NDArray[np.float64]
    valid: NDArray[np.bool_]
    regular: NDArray[np.bool_]

    def records(self) -> list[dict[str, object]]:
        """One JSON-ready dict per parameter; undefined quantities are ``None``."""
        fields = ("point", "tangent", "normal", "binormal", "curvature", "torsion")
        cols = {f: np.atleast_1d(getattr(self, f)) for f in ("t", *fields)}
        for f in ("point", "tangent", "normal", "binormal"):
            cols[f] = cols[f].reshape(-1, 3)
        out = []
        for i in range(cols["t"].size):
            rec: dict[str, object] = {"t": float(cols["t"][i])}
            for f in fields:
                v = cols[f][i]
                if np.all(np.isfinite(v)):
                    rec[f] = v.tolist() if v.ndim else float(v)
                else:
                    rec[f] = None
            out.append(rec)
        return out


def frame_from_components(
    t: NDArray[np.float64],
    d: NDArray[np.float64],
    scale: float,
    domain_length: float,
    curvature_rtol: float = DEFAULT_CURVATURE_RTOL,
) -> FrenetFrame:
    """Assemble the apparatus from ``d``: (4, 3, m) float, coordinate rows of the point
    and derivatives 1-3.

    One pass of plain arithmetic per quantity on contiguous rows; then the
    undefined entries are marked and blanked.
    """
    (x1, y1, z1), (x2, y2, z2), (x3, y3, z3) = d[1], d[2], d[3]
    speed = np.sqrt(x1 * x1 + y1 * y1 + z1 * z1)
    acc = np.sqrt(x2 * x2 + y2 * y2 + z2 * z2)
    cx, cy, cz = y1 * z2 - z1 * y2, z1 * x2 - x1 * z2, x1 * y2 - y1 * x2
    cn2 = cx * cx + cy * cy + cz * cz
    cn = np.sqrt(cn2)
    regular = speed * domain_length > DEFAULT_SPEED_RTOL * max(scale, np.finfo(float).tiny)
    valid = regular & (cn > curvature_rtol * speed * acc)
    with np.errstate(divide="ignore", invalid="ignore"):
        tx, ty, tz = x1 / speed, y1 / speed, z1 / speed
        bx, by, bz = cx / cn, cy / cn, cz / cn
        kappa = cn / (speed * speed * speed)
        torsion = (cx * x3 + cy * y3 + cz * z3) / cn2
    tangent = np.stack([tx, ty, tz], axis=1)
    binormal = np.stack([bx, by, bz], axis=1)
    normal = np.stack([by * tz - bz * ty, bz * tx - bx * tz, bx * ty - by * tx], axis=1)
    if not valid.all():
        bad = ~valid
        normal[bad] = np.nan
        binormal[bad] = np.nan
        torsion[bad] = np.nan
        kappa[bad & regular] = 0.0
        kappa[~regular] = np.nan
        tangent[~regular] = np.nan
    point = np.ascontiguousarray(d[0].T)
    return FrenetFrame(t, point, tangent, normal, binormal, kappa, torsion, speed, valid, regular)


def _freeze(frame: FrenetFrame) -> FrenetFrame:
    """Make the frame's arrays read-only: the result is a value, like the curve."""
    for name in frame.__dataclass_fields__:
        value = getattr(frame, name)
        if isinstance(value, np.ndarray):
            value.setflags(write=False)
    return frame


def _unwrap(frame: FrenetFrame) -> FrenetFrame:
    return FrenetFrame(*(getattr(frame, f)[0] for f in frame.__dataclass_fields__))


@guarded
def frenet(
    curve: BSplineCurve,
    t: ArrayLike,
    *,
    method: FrenetMethod | str = FrenetMethod.DERIVATIVES,
    curvature_rtol: float = DEFAULT_CURVATURE_RTOL,
) -> FrenetFrame:
    """The Frenet apparatus of ``curve`` at ``t``.

    Parameters
    ----------
    curve : BSplineCurve
    t : float or (m,) array_like of float
        Parameters in ``curve.domain``, ends and knots included. At an interior
        knot the right-hand limit is taken (as OpenCascade does), at the domain's
        end the left-hand one.
    method : FrenetMethod or str
        ``"derivatives"`` (default, vectorized) or ``"closed-form"`` (the seed's
        Thms 3.3-3.5, corrected; a per-parameter reference path).
    curvature_rtol : float
        The normal is undefined where ``|C' x C''| <= curvature_rtol |C'| |C''|``.

    Returns
    -------
    FrenetFrame
        Scalars for a scalar ``t``; ``(m, 3)`` / ``(m,)`` arrays otherwise.
    """
    require_curve(curve)
    t = parameters(t)
    method = member(FrenetMethod, method, "method")
    curvature_rtol = positive(curvature_rtol, "curvature_rtol")
    method = FrenetMethod(method)
    scalar = np.ndim(t) == 0
    u = check_parameters(curve, t).copy()  # the frame owns (and freezes) its t
    a, b = curve.domain
    if method is FrenetMethod.CLOSED_FORM:
        from .closed_form import frenet_closed_form

        frame = frenet_closed_form(curve, u, curvature_rtol)
    else:
        d = component_derivatives(curve, u, 3)
        frame = frame_from_components(u, d, curve.scale, b - a, curvature_rtol)
    frame = _freeze(frame)
    return _unwrap(frame) if scalar else frame
