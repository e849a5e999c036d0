"""The Frenet apparatus: tangent, principal normal, binormal, curvature, torsion.

From derivatives: ``T = C'/|C'|``, ``B = C' x C'' / |C' x C''|``, ``N = B x T``,
``kappa = |C' x C''| / |C'|^3``, ``tau = det(C', C'', C''') / |C' x C''|^2``.

Where the curvature vanishes (a straight run, an inflection), or is smaller than
what rounding can put into ``C''`` across ``C'``, the normal, binormal and torsion are
undefined: they are NaN and ``valid`` is False there; nothing is guessed. Where the
speed vanishes (or is rounding noise) the tangent is undefined too (``regular``
False). Derivatives come from :func:`cadbertrand.bspline.local_derivatives`, in
coordinates local to each span; the cross product and the determinant from the
reduced ``D2`` and ``D3``, which give them exactly, without the quotient rule's
rounding along ``C'``.
"""

from __future__ import annotations

import enum
import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from . import compiled
from .bspline import check_parameters, local_derivatives
from .checks import guarded, member, parameters, positive, require_curve, reraise
from .curve import BSplineCurve
from .errors import CadBertrandError, DegenerateGeometryError
from .pointwise import frame_lists, in_domain, small_query_limit

__all__ = ["FrenetFrame", "FrenetMethod", "frame_from_components", "frenet"]

#: Largest angle (rad) by which rounding may move a reported normal: the normal is
#: undefined where ``u (M2 + |C''| M1 / |C'|)``, what rounding can put into the part
#: of ``C''`` perpendicular to ``C'``, exceeds this times that part (``u`` the unit
#: roundoff, ``M_k = sum_j |N_j^(k)| w_j |b_j - C| / w`` over the span's basis
#: functions). A straight run (``C''`` pure rounding noise) and a numerical
#: inflection fail it; a well-posed point passes with many digits to spare.
DEFAULT_CURVATURE_RTOL = 1e-6
#: Largest angle (rad) by which rounding may move a reported tangent: the speed counts
#: as zero where ``u M1`` exceeds this times ``|C'|``.
DEFAULT_SPEED_RTOL = 1e-6
#: Unit roundoff of float64.
_U = 2.0**-53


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
        True where the normal is defined (the curvature exceeds what rounding can
        produce), so normal, binormal and torsion are reported; they are NaN
        elsewhere (curvature is then reported as 0).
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


def _assemble(
    t: NDArray[np.float64],
    point: NDArray[np.float64],
    c1: NDArray[np.float64],
    d2: NDArray[np.float64],
    d3: NDArray[np.float64],
    m1: NDArray[np.float64],
    m2: NDArray[np.float64],
    expo: NDArray[np.intp] | int,
    pexp: int,
    curvature_rtol: float,
    speed_rtol: float = DEFAULT_SPEED_RTOL,
) -> FrenetFrame:
    """The apparatus from local derivatives (rows (3, m); see
    :func:`cadbertrand.bspline.local_derivatives`).

    ``T = C'/|C'|``, ``B = C' x D2 / |C' x D2|``, ``N = B x T``,
    ``kappa = |C' x D2| / |C'|^3``, ``tau = det(C', D2, D3) / |C' x D2|^2``, in local
    units and then scaled back exactly (``kappa`` and ``tau`` by ``2**-expo``, the
    speed by ``2**(expo - pexp)``). Regular where ``u m1 <= speed_rtol |C'|``; valid
    where also ``u (m2 |C'| + |D2| m1) <= curvature_rtol |C' x D2|``.
    """
    # row by row on contiguous (m,) arrays, in the small-query path's order
    x1, y1, z1 = c1
    x2, y2, z2 = d2
    speed = x1 * x1 + y1 * y1
    speed += z1 * z1
    acc = x2 * x2 + y2 * y2
    acc += z2 * z2
    np.sqrt(speed, out=speed)
    np.sqrt(acc, out=acc)
    # cx = y1 z2 - z1 y2, cy = z1 x2 - x1 z2, cz = x1 y2 - y1 x2
    cx = y1 * z2
    cx -= z1 * y2
    cy = z1 * x2
    cy -= x1 * z2
    cz = x1 * y2
    cz -= y1 * x2
    cn2 = cx * cx + cy * cy
    cn2 += cz * cz
    cn = np.sqrt(cn2)
    regular = (speed > 0) & (_U * m1 <= speed_rtol * speed)
    valid = regular & (cn > 0) & (_U * (m2 * speed + acc * m1) <= curvature_rtol * cn)
    m = speed.size
    tangent, normal, binormal = np.empty((m, 3)), np.empty((m, 3)), np.empty((m, 3))
    tx, ty, tz = tangent.T  # (m,) column views, written in place
    nx, ny, nz = normal.T
    bx, by, bz = binormal.T
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        for v, w in ((x1, tx), (y1, ty), (z1, tz)):
            np.divide(v, speed, out=w)
        for v, w in ((cx, bx), (cy, by), (cz, bz)):
            np.divide(v, cn, out=w)
        down = -expo
        kappa = np.ldexp(cn / (speed * speed * speed), down)
        det = cx * d3[0] + cy * d3[1]
        det += cz * d3[2]
        torsion = np.ldexp(det / cn2, down)
        speed = np.ldexp(speed, expo - pexp)
    # N = B x T
    np.multiply(by, tz, out=nx)
    nx -= bz * ty
    np.multiply(bz, tx, out=ny)
    ny -= bx * tz
    np.multiply(bx, ty, out=nz)
    nz -= by * tx
    if valid.all():
        finite = np.isfinite(speed).all() and np.isfinite(kappa * torsion).all()
        zero = (speed == 0).any() or (kappa == 0).any()
    else:
        bad = ~valid
        normal[bad] = np.nan
        binormal[bad] = np.nan
        torsion[bad] = np.nan
        kappa[bad & regular] = 0.0
        kappa[~regular] = np.nan
        tangent[~regular] = np.nan
        finite = (
            np.isfinite(speed[regular]).all() and np.isfinite(kappa[valid] * torsion[valid]).all()
        )
        zero = np.any(speed[regular] == 0) or np.any(kappa[valid] == 0)
    if not finite or zero:
        raise DegenerateGeometryError(
            "the curve's size and parameter range are too far apart in magnitude: its speed, "
            "curvature or torsion is not representable as a float"
        )
    return FrenetFrame(t, point, tangent, normal, binormal, kappa, torsion, speed, valid, regular)


def frame_from_components(
    t: NDArray[np.float64],
    d: NDArray[np.float64],
    scale: float,
    domain_length: float,
    curvature_rtol: float = DEFAULT_CURVATURE_RTOL,
) -> FrenetFrame:
    """Assemble the apparatus from ``d``: (4, 3, m) float, coordinate rows of the point
    and derivatives 1-3 of any curve (not necessarily a B-spline).

    Only the rounding of the given values is known here, so ``M1 = |C'|`` and
    ``M2 = |C''|``; the speed also counts as zero where
    ``|C'| domain_length <= 1e-12 scale``.
    """
    speed = np.sqrt(np.einsum("im,im->m", d[1], d[1]))
    acc = np.sqrt(np.einsum("im,im->m", d[2], d[2]))
    frame = _assemble(
        t, np.ascontiguousarray(d[0].T), d[1], d[2], d[3], speed, acc, 0, 0, curvature_rtol
    )
    slow = frame.regular & ~(speed * domain_length > 1e-12 * max(scale, np.finfo(float).tiny))
    if slow.any():
        for name in ("normal", "binormal", "tangent"):
            getattr(frame, name)[slow] = np.nan
        frame.torsion[slow] = np.nan
        frame.curvature[slow] = np.nan
        frame.valid[slow] = False
        frame.regular[slow] = False
    return frame


#: Parameters per chunk of a bulk query: each chunk is evaluated and written into
#: the preallocated result, so the peak memory is the result plus one chunk.
_CHUNK = 1 << 15


def _frame_chunk(curve: BSplineCurve, u: NDArray[np.float64], curvature_rtol: float) -> FrenetFrame:
    loc = local_derivatives(curve, u, 3, frame=True)
    point = loc.ref.T + np.ldexp(loc.c[0], loc.expo).T  # (m, 3), C-ordered like ref.T
    return _assemble(
        u,
        np.ascontiguousarray(point),
        loc.c[1],
        loc.d2,
        loc.d3,
        loc.m1,
        loc.m2,
        loc.expo,
        loc.pexp,
        curvature_rtol,
    )


def _frame(curve: BSplineCurve, u: NDArray[np.float64], curvature_rtol: float) -> FrenetFrame:
    """The default path: local derivatives (:func:`local_derivatives`) assembled, in
    chunks of ``_CHUNK`` parameters streamed into preallocated fields; up to
    :func:`~cadbertrand.pointwise.small_query_limit` parameters on Python floats
    (:mod:`cadbertrand.pointwise`)."""
    if u.size <= small_query_limit(curve):
        recs = frame_lists(curve, u.tolist(), curvature_rtol, DEFAULT_SPEED_RTOL)
        small = _frame_of_records(recs, u.tolist(), False)
        # writable fields, like the vectorized path's (callers may amend them)
        return FrenetFrame(u, *(np.array(getattr(small, f)) for f in _FIELDS[1:]))
    if u.size >= compiled.COMPILED_MIN and not curve.is_rational and compiled.available():
        return _compiled_frame(curve, u, curvature_rtol)
    if u.size <= _CHUNK:
        return _frame_chunk(curve, u, curvature_rtol)
    m = u.size
    vec = [np.empty((m, 3)) for _ in range(4)]
    num = [np.empty(m) for _ in range(3)]
    flags = [np.empty(m, dtype=bool) for _ in range(2)]
    out = FrenetFrame(u, *vec, *num, *flags)
    names = [f for f in FrenetFrame.__dataclass_fields__ if f != "t"]
    for lo in range(0, m, _CHUNK):
        part = _frame_chunk(curve, u[lo : lo + _CHUNK], curvature_rtol)
        for name in names:
            getattr(out, name)[lo : lo + _CHUNK] = getattr(part, name)
    return out


def _compiled_frame(
    curve: BSplineCurve, u: NDArray[np.float64], curvature_rtol: float
) -> FrenetFrame:
    """A bulk query by the compiled kernel (:mod:`cadbertrand.compiled`), written
    straight into the result's fields; the same checks as :func:`_assemble`."""
    m = u.size
    fields = [np.empty((m, 3)) for _ in range(4)] + [np.empty(m) for _ in range(3)]
    fields += [np.empty(m, dtype=bool) for _ in range(2)]
    compiled.frame_arrays(curve, u, curvature_rtol, DEFAULT_SPEED_RTOL, fields)
    frame = FrenetFrame(u, *fields)
    kappa, torsion, speed, valid, regular = fields[4:]
    finite = np.isfinite(speed[regular]).all() and np.isfinite(kappa[valid] * torsion[valid]).all()
    if not finite or np.any(speed[regular] == 0) or np.any(kappa[valid] == 0):
        raise DegenerateGeometryError(
            "the curve's size and parameter range are too far apart in magnitude: its speed, "
            "curvature or torsion is not representable as a float"
        )
    return frame


def _freeze(frame: FrenetFrame) -> FrenetFrame:
    """Make the frame's arrays read-only: the result is a value, like the curve."""
    for name in frame.__dataclass_fields__:
        value = getattr(frame, name)
        if isinstance(value, np.ndarray):
            value.setflags(write=False)
    return frame


def _unwrap(frame: FrenetFrame) -> FrenetFrame:
    return FrenetFrame(*(getattr(frame, f)[0] for f in frame.__dataclass_fields__))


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
        The largest angle (rad) by which rounding may move a reported normal; the
        normal is undefined where it could move more (see
        :data:`DEFAULT_CURVATURE_RTOL`).

    Returns
    -------
    FrenetFrame
        Scalars for a scalar ``t``; ``(m, 3)`` / ``(m,)`` arrays otherwise.
    """
    # the common arguments skip the general checks (what they would refuse goes there);
    # failures past the checks become the project's errors on both routes
    if (
        type(curve) is BSplineCurve
        and method is FrenetMethod.DERIVATIVES
        and type(curvature_rtol) is float
        and 0.0 < curvature_rtol < math.inf
    ):
        frame = _fast_query(curve, t, curvature_rtol)
        if frame is not None:
            return frame
    return _frenet(curve, t, method=method, curvature_rtol=curvature_rtol)


_F64 = np.dtype(np.float64)
_FIELDS = tuple(FrenetFrame.__dataclass_fields__)


def _new_frame(*values: object) -> FrenetFrame:
    """A FrenetFrame of ``values`` (in field order) without the frozen dataclass's
    per-field ``object.__setattr__``: the same object, built for the one-point path."""
    frame = object.__new__(FrenetFrame)
    frame.__dict__.update(zip(_FIELDS, values, strict=True))
    return frame


def _readonly(value: list, dtype: type = np.float64) -> NDArray:
    out = np.array(value, dtype=dtype)
    out.flags.writeable = False
    return out


def _fast_query(curve: BSplineCurve, t: object, curvature_rtol: float) -> FrenetFrame | None:
    """:func:`frenet` without the general argument handling, for the common arguments:
    a plain float (or ``np.float64``) or a flat float64 array, every parameter in the
    domain. Up to :func:`~cadbertrand.pointwise.small_query_limit` parameters on the
    small-query path (:mod:`cadbertrand.pointwise`), more on the default path. Anything
    else, including every argument the checks would refuse, returns None and takes the
    general path."""
    kind = type(t)
    if kind is float or kind is np.float64:
        u = [float(t)]  # type: ignore[arg-type]
        scalar = True
    elif kind is np.ndarray and t.dtype is _F64 and t.ndim == 1 and t.size:  # type: ignore[attr-defined]
        if t.size > small_query_limit(curve):  # type: ignore[attr-defined]
            a, b = curve.domain
            # NaN and infinities fail these too, and go to the general path's message
            if not (a <= t.min() and t.max() <= b):  # type: ignore[attr-defined]
                return None
            return _bulk(curve, t.copy(), curvature_rtol)  # type: ignore[attr-defined]
        u = t.tolist()  # type: ignore[attr-defined]
        scalar = False
    else:
        return None
    if not in_domain(curve, u):
        return None
    try:
        recs = frame_lists(curve, u, curvature_rtol, DEFAULT_SPEED_RTOL)
    except CadBertrandError:
        raise
    except (Exception, RecursionError, MemoryError) as exc:
        reraise(exc)
    return _frame_of_records(recs, u, scalar)


def _frame_of_records(recs: list[tuple], u: list[float], scalar: bool) -> FrenetFrame:
    """The frame of :func:`cadbertrand.pointwise.frame_lists`' records: one read-only
    buffer for the float fields (the vectors are views of it), one for the flags."""
    if scalar:
        p, tg, nm, bn, kappa, tau, speed, valid, regular = recs[0]
        buf = _readonly([*p, *tg, *nm, *bn])
        return _new_frame(
            np.float64(u[0]),
            buf[0:3],
            buf[3:6],
            buf[6:9],
            buf[9:12],
            np.float64(kappa),
            np.float64(tau),
            np.float64(speed),
            np.bool_(valid),
            np.bool_(regular),
        )
    m = len(u)
    cols = list(zip(*recs, strict=True))
    flat = [x for col in cols[:4] for v in col for x in v]
    buf = _readonly([*flat, *cols[4], *cols[5], *cols[6]])
    vecs = list(buf[: 12 * m].reshape(4, m, 3))
    nums = list(buf[12 * m :].reshape(3, m))
    flags = list(_readonly([*cols[7], *cols[8]], bool).reshape(2, m))
    return _new_frame(_readonly(u), *vecs, *nums, *flags)


@guarded
def _bulk(curve: BSplineCurve, u: NDArray[np.float64], curvature_rtol: float) -> FrenetFrame:
    """A checked array of parameters in the domain (the frame owns ``u``) on the
    default path."""
    return _freeze(_frame(curve, u, curvature_rtol))


@guarded
def _frenet(
    curve: BSplineCurve,
    t: ArrayLike,
    *,
    method: FrenetMethod | str = FrenetMethod.DERIVATIVES,
    curvature_rtol: float = DEFAULT_CURVATURE_RTOL,
) -> FrenetFrame:
    """:func:`frenet` with the general argument handling (every input)."""
    require_curve(curve)
    t = parameters(t)
    method = member(FrenetMethod, method, "method")
    curvature_rtol = positive(curvature_rtol, "curvature_rtol")
    scalar = np.ndim(t) == 0
    u = check_parameters(curve, t).copy()  # the frame owns (and freezes) its t
    if method is FrenetMethod.CLOSED_FORM:
        from .closed_form import frenet_closed_form

        frame = frenet_closed_form(curve, u, curvature_rtol)
    elif scalar:
        return _scalar_frame(curve, u, curvature_rtol)
    else:
        frame = _frame(curve, u, curvature_rtol)
    frame = _freeze(frame)
    return _unwrap(frame) if scalar else frame


def _scalar_frame(
    curve: BSplineCurve, u: NDArray[np.float64], curvature_rtol: float
) -> FrenetFrame:
    """One parameter on the small-query path, built as the scalar-shaped frame directly
    (what ``_unwrap`` of the one-element frame gives, without building that first)."""
    recs = frame_lists(curve, u.tolist(), curvature_rtol, DEFAULT_SPEED_RTOL)
    return _frame_of_records(recs, u.tolist(), True)
