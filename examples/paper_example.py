"""The seed's Example 3.10: the Frenet apparatus of its cubic at the ends and inside.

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


if __name__ == "__main__":
    main()
