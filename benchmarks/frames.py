"""Frenet apparatus throughput: cadbertrand against two baselines, side by side.

Run with ``make bench`` (or ``.venv/bin/python benchmarks/frames.py``; parameter
counts given as arguments, e.g. ``frames.py 1 1000``, run only those sizes).

Curves: build123d's ``Helix(pitch=5, height=20, radius=3)`` (degree 12, 90 poles)
and a random cubic with 200 control points. Parameters evenly spaced over the
domain.

* cadbertrand: ``frenet(curve, t)`` (point, T, N, B, curvature, torsion, masks).
* (a) scipy: ``BSpline(t, c, k)(x, nu)`` for nu = 0..3, then the frame assembled
  with numpy (``cross``, ``norm``, ``einsum``), the way a user would write it.
* (b) OCCT: a Python loop over ``GeomLProp_CLProps`` (tangent, normal, curvature)
  plus ``D3`` for the torsion, per point. It is timed on at most 20,000 parameters
  of each set and scaled to the set's size; running it on a million points would
  take minutes and measure the same rate.

Parameter counts 1, 10 and 1,000 report the time per call (one parameter is what a
build123d script, ``pair_at`` and the command line ask for); 1e5 and 1e6 report
throughput. A last table gives the traced peak memory per point of 4e5- and
4e6-point calls and their time per point.

Each timing is the best of ``REPEATS`` runs, the methods interleaved within each
repeat so that load on the shared machine hits them alike. Ratios are the baseline's
time over cadbertrand's (higher is better for cadbertrand).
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


def per_call(fn, *args) -> float:
    """Seconds per call, over enough calls to run for about 20 ms."""
    calls, elapsed = 1, 0.0
    while True:
        start = time.perf_counter()
        for _ in range(calls):
            fn(*args)
        elapsed = time.perf_counter() - start
        if elapsed > 0.02:
            return elapsed / calls
        calls *= 4


def memory(curve: BSplineCurve) -> None:
    """Traced peak allocation per point of ``frenet`` (the result is 130 bytes per
    point: four (m, 3) and three (m,) float arrays, two masks and the frame's own
    copy of ``t``), and the time per point against a call ten times smaller."""
    import tracemalloc

    a, b = curve.domain
    print("\n| points | traced peak per point | kept per point | time per point |")
    print("|---:|---:|---:|---:|")
    for n in (4 * 10**5, 4 * 10**6):
        u = np.linspace(a, b, n)
        frenet(curve, u[:100])
        tracemalloc.start()
        start = time.perf_counter()
        f = frenet(curve, u)
        elapsed = time.perf_counter() - start
        current, peak = tracemalloc.get_traced_memory()
        tracemalloc.stop()
        del f
        # untraced timing (tracing slows allocation), best of REPEATS
        elapsed = min(best(frenet, curve, u) for _ in range(REPEATS))
        print(f"| {n:,} | {peak / n:.0f} B | {current / n:.0f} B | {elapsed / n * 1e9:.0f} ns |")


def main(sizes: tuple[int, ...] = (1, 10, 1000, 10**5, 10**6), mem: bool = True) -> None:
    cases = {
        "helix (degree 12, 90 poles)": load_curve("example:helix"),
        "random cubic (200 poles)": random_cubic(),
    }
    print(f"best of {REPEATS} runs; OCCT loop timed on at most {OCC_POINTS:,} points per set\n")
    header = (
        "| curve | points | cadbertrand | (a) scipy + numpy | (b) OCCT loop "
        "| vs (a) | vs (b) |\n|---|---:|---:|---:|---:|---:|---:|"
    )
    print(header)
    for name, curve in cases.items():
        spl = BSpline(curve.knots, curve.control_points, curve.degree)
        geom = to_occ(curve)
        a, b = curve.domain
        for n in sizes:
            u = np.linspace(a, b, n) if n > 1 else np.array([0.3 * a + 0.7 * b])
            sub = u[:: max(1, n // OCC_POINTS)][:OCC_POINTS]
            times: dict[str, list[float]] = {"ours": [], "scipy": [], "occ": []}
            frenet(curve, u)  # warm-up: first-touch allocation of the result arrays
            small = n <= 1000
            timer = per_call if small else best
            for _ in range(REPEATS):
                times["ours"].append(timer(frenet, curve, u))
                times["scipy"].append(timer(scipy_frames, spl, u))
                times["occ"].append(timer(occ_frames, geom, sub))
            ours = min(times["ours"])
            sci = min(times["scipy"])
            occ = min(times["occ"]) * n / sub.size  # the loop's cost for all n points
            if small:
                cells = f"{ours * 1e6:,.1f} us | {sci * 1e6:,.1f} us | {occ * 1e6:,.1f} us"
            else:
                cells = f"{n / ours:,.0f}/s | {n / sci:,.0f}/s | {n / occ:,.0f}/s"
            print(f"| {name} | {n:,} | {cells} | {sci / ours:.2f}x | {occ / ours:.2f}x |")
    if mem:
        memory(cases["helix (degree 12, 90 poles)"])


if __name__ == "__main__":
    import sys

    # optional: the parameter counts to run (e.g. ``1 1000``); the memory table then
    # is left out
    args = [int(float(a)) for a in sys.argv[1:]]
    main(tuple(args), mem=False) if args else main()
