"""Whole-curve Bertrand mates: cadbertrand's fit against OCCT's, side by side.

Run with ``make bench`` (or ``.venv/bin/python benchmarks/mate.py``).

For each curve and tolerance:

* cadbertrand: ``bertrand_mate(curve, distance, tol)``, which keeps the parameter
  correspondence ``mate(t) ~ alpha(t) + distance N(t)`` and measures its own error.
* OCCT: ``GeomAPI_PointsToBSpline`` (degree 3-8, C2, ``Tol3D = tol``) fitted to 400
  samples of the exact mate ``alpha + distance N``, OCCT choosing its own
  parametrization. The sampling is part of its timing.

Times are the best of ``REPEATS`` runs, interleaved. Deviations of both fits are
measured on 2,001 points of the exact mate: for cadbertrand at the same parameter,
for OCCT as the distance to its curve (it has its own parameter).
"""

from __future__ import annotations

import time
import warnings

import numpy as np

from cadbertrand import BSplineCurve, bertrand_mate, evaluate, frenet, load_curve

REPEATS = 3


def twisted_cubic() -> BSplineCurve:
    def blossom(u1: float, u2: float, u3: float) -> list[float]:
        return [(u1 + u2 + u3) / 3, (u1 * u2 + u1 * u3 + u2 * u3) / 3, u1 * u2 * u3]

    a, b = -1.0, 1.0
    pts = [blossom(a, a, a), blossom(a, a, b), blossom(a, b, b), blossom(b, b, b)]
    return BSplineCurve(3, [a] * 4 + [b] * 4, pts)


PLANAR = BSplineCurve(
    3, [0, 0, 0, 0, 0.5, 1, 1, 1, 1], [[0, 0, 1], [1, 2, 1], [3, 2.5, 1], [5, 1, 1], [5.5, -1, 1]]
)


def occ_fit(curve: BSplineCurve, distance: float, tol: float):
    from OCP.GeomAbs import GeomAbs_C2
    from OCP.GeomAPI import GeomAPI_PointsToBSpline
    from OCP.gp import gp_Pnt

    from cadbertrand.ocp_compat import array1_pnt

    t = np.linspace(*curve.domain, 400)
    f = frenet(curve, t)
    pts = f.point + distance * f.normal
    arr = array1_pnt()(1, len(pts))
    for i, p in enumerate(pts, start=1):
        arr.SetValue(i, gp_Pnt(*p))
    return GeomAPI_PointsToBSpline(arr, 3, 8, GeomAbs_C2, tol).Curve()


def occ_deviation(geom, pts: np.ndarray) -> float:
    from OCP.GeomAPI import GeomAPI_ProjectPointOnCurve
    from OCP.gp import gp_Pnt

    return max(GeomAPI_ProjectPointOnCurve(gp_Pnt(*p), geom).LowerDistance() for p in pts)


def timed(fn, *args):
    start = time.perf_counter()
    out = fn(*args)
    return time.perf_counter() - start, out


def main() -> None:
    warnings.simplefilter("ignore", UserWarning)
    cases = [
        ("build123d helix, d = 1", load_curve("example:helix"), 1.0),
        ("twisted cubic, d = 0.2", twisted_cubic(), 0.2),
        ("planar cubic, d = 0.3", PLANAR, 0.3),
    ]
    print(
        "| curve | tol | cadbertrand poles (degree) | OCCT poles (degree) | cadbertrand "
        "max dev | OCCT max dev | cadbertrand time | OCCT time |\n"
        "|---|---:|---:|---:|---:|---:|---:|---:|"
    )
    for name, curve, dist in cases:
        t = np.linspace(*curve.domain, 2001)
        f = frenet(curve, t)
        exact = f.point + dist * f.normal
        for tol in (1e-4, 1e-6):
            ours_t, occ_t = [], []
            for _ in range(REPEATS):
                dt, (mate, _report) = timed(bertrand_mate, curve, dist, tol)
                ours_t.append(dt)
                dt, geom = timed(occ_fit, curve, dist, tol)
                occ_t.append(dt)
            ours_dev = float(np.linalg.norm(evaluate(mate, t) - exact, axis=1).max())
            print(
                f"| {name} | {tol:g} | {mate.n_control_points} ({mate.degree}) "
                f"| {geom.NbPoles()} ({geom.Degree()}) | {ours_dev:.2e} "
                f"| {occ_deviation(geom, exact):.2e} | {min(ours_t) * 1e3:.0f} ms "
                f"| {min(occ_t) * 1e3:.0f} ms |"
            )


if __name__ == "__main__":
    main()
