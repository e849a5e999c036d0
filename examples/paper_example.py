"""The seed's Example 3.10: the Frenet apparatus of its cubic and its Bertrand pair.

Run: ``python examples/paper_example.py``
"""

from __future__ import annotations

import numpy as np

import cadbertrand as cb


def main() -> None:
    curve = cb.load_curve("example:paper-3.10")
    t = np.array([0.0, 0.5, 1.0])
    exact = cb.frenet(curve, t, method="closed-form")  # seed Thms 3.3-3.5, corrected
    general = cb.frenet(curve, t)  # the vectorized derivative path
    for i, ti in enumerate(t):
        print(
            f"t = {ti:g}: kappa = {exact.curvature[i]:.12g}, tau = {exact.torsion[i]:.12g} "
            f"(derivative path: {general.curvature[i]:.12g}, {general.torsion[i]:.12g})"
        )

    # Thm 3.6 with theta = 0, k = 1, c0 = (4, 0, 3): the example's pair, corrected (E5)
    pair = cb.pair_at(curve, "start", theta=0.0, k=1.0, through=[4, 0, 3])
    print("c0..c3 =", pair.control_points.tolist())
    n1, n2 = cb.frenet(curve, 0.0).normal, cb.frenet(pair, 0.0).normal
    print(f"|N1 x N2| at t = 0: {np.linalg.norm(np.cross(n1, n2)):.1e}")
    printed = curve.with_control_points([[4, 0, 3], [2, -1, 5], [3, 3, 6], [3, 4, 10]])
    n3 = cb.frenet(printed, 0.0).normal
    print(f"the seed's printed pair: |N1 x N2| at t = 0 = {np.linalg.norm(np.cross(n1, n3)):.3f}")


if __name__ == "__main__":
    main()
