"""Frenet apparatus throughput: cadbertrand against two baselines, side by side.

Run with ``make bench`` (or ``.venv/bin/python benchmarks/frames.py``).

Curves: build123d's ``Helix(pitch=5, height=20, radius=3)`` (degree 12, 90 poles)
and a random cubic with 200 control points. Parameter counts 1e5 and 1e6, evenly
spaced over the domain.

* cadbertrand: ``frenet(curve, t)`` (point, T, N, B, curvature, torsion, masks).
* (a) scipy: ``BSpline(t, c, k)(x, nu)`` for nu = 0..3, then the frame assembled
  with numpy (``cross``, ``norm``, ``einsum``), the way a user would write it.
* (b) OCCT: a Python loop over ``GeomLProp_CLProps`` (tangent, normal, curvature)
  plus ``D3`` for the torsion, per point. It is timed on the first 20,000
  parameters of each set and reported as throughput (points per second); running
  it on a million points would take minutes and measure the same rate.

Each timing is the best of ``REPEATS`` runs, the methods interleaved within each
repeat so that load on the shared machine hits them alike. Ratios are throughput
ratios (higher is better for cadbertrand).
"""

from __future__ import annotations

import time

import numpy as np
from scipy.interpolate import BSpline

from cadbertrand import BSplineCurve, frenet, load_curve, to_occ

REPEATS = 5
OCC_POINTS = 20_000


def scipy_frames(spl: BSpline, u: np.ndarray) -> tuple[np.ndarray, ...]:
    p, d1, d2, d3 = (spl(u, nu=r) for r in range(4))
    speed = np.linalg.norm(d1, axis=1)
    c = np.cross(d1, d2)
    cn = np.linalg.norm(c, axis=1)
    tangent = d1 / speed[:, None]
    binormal = c / cn[:, None]
    normal = np.cross(binormal, tangent)
    kappa = cn / speed**3
    tau = np.einsum("ij,ij->i", c, d3) / cn**2
    return p, tangent, normal, binormal, kappa, tau


def occ_frames(geom, u: np.ndarray) -> int:
    from OCP.GeomLProp import GeomLProp_CLProps
    from OCP.gp import gp_Dir, gp_Pnt, gp_Vec

    props = GeomLProp_CLProps(geom, 3, 1e-12)
    tangent, normal = gp_Dir(), gp_Dir()
    pnt, v1, v2, v3 = gp_Pnt(), gp_Vec(), gp_Vec(), gp_Vec()
    for t in u.tolist():
        props.SetParameter(t)
        props.Value()
        props.Tangent(tangent)
        props.Normal(normal)
        props.Curvature()
        geom.D3(t, pnt, v1, v2, v3)
        c = v1.Crossed(v2)
        c.Dot(v3) / c.SquareMagnitude()
    return u.size


def best(fn, *args) -> float:
    start = time.perf_counter()
    fn(*args)
    return time.perf_counter() - start


def random_cubic(n: int = 200, seed: int = 1) -> BSplineCurve:
    rng = np.random.default_rng(seed)
    inner = np.sort(rng.uniform(0, 1, n - 4))
    knots = np.r_[np.zeros(4), inner, np.ones(4)]
    return BSplineCurve(3, knots, np.cumsum(rng.normal(size=(n, 3)), axis=0))


def main() -> None:
    cases = {
        "helix (degree 12, 90 poles)": load_curve("example:helix"),
        "random cubic (200 poles)": random_cubic(),
    }
    print(f"best of {REPEATS} runs; OCCT loop timed on {OCC_POINTS:,} points per set\n")
    header = (
        "| curve | points | cadbertrand | (a) scipy + numpy | (b) OCCT loop "
        "| vs (a) | vs (b) |\n|---|---:|---:|---:|---:|---:|---:|"
    )
    print(header)
    for name, curve in cases.items():
        spl = BSpline(curve.knots, curve.control_points, curve.degree)
        geom = to_occ(curve)
        a, b = curve.domain
        for n in (10**5, 10**6):
            u = np.linspace(a, b, n)
            sub = u[:: max(1, n // OCC_POINTS)][:OCC_POINTS]
            times: dict[str, list[float]] = {"ours": [], "scipy": [], "occ": []}
            frenet(curve, u)  # warm-up: first-touch allocation of the result arrays
            for _ in range(REPEATS):
                times["ours"].append(best(frenet, curve, u))
                times["scipy"].append(best(scipy_frames, spl, u))
                times["occ"].append(best(occ_frames, geom, sub))
            ours = n / min(times["ours"])
            sci = n / min(times["scipy"])
            occ = sub.size / min(times["occ"])
            print(
                f"| {name} | {n:,} | {ours:,.0f}/s | {sci:,.0f}/s | {occ:,.0f}/s "
                f"| {ours / sci:.1f}x | {ours / occ:.0f}x |"
            )


if __name__ == "__main__":
    main()
