"""CadQuery: a spline from a workplane, a Bertrand pair at an interior parameter, STEP out.

Run: ``python examples/cadquery_pair.py`` (writes ``cq-pair.step`` here).
"""

from __future__ import annotations

import cadquery as cq
import numpy as np

import cadbertrand as cb


def main() -> None:
    edge = (
        cq.Workplane("XY")
        .spline([(0, 0, 0), (10, 5, 3), (20, -5, 8), (30, 0, 12), (40, 6, 10)])
        .val()
    )
    curve = cb.from_occ(edge)
    a, b = curve.domain
    t = a + 0.4 * (b - a)  # an interior parameter

    # the second curve turns its tangent by 0.5 rad in the rectifying plane and
    # passes 2 units along the normal; only the control points of t's span move
    second = cb.pair_at(curve, t, theta=0.5, k=0.3, offset=2.0)
    f1, f2 = cb.frenet(curve, t), cb.frenet(second, t)
    gap = np.degrees(
        np.arctan2(np.linalg.norm(np.cross(f1.normal, f2.normal)), f1.normal @ f2.normal)
    )
    print(f"at t = {t:.4f}: angle between the principal normals {gap:.2e} degrees")

    cq_second = cb.to_cadquery(second)
    assembly = cq.Assembly()
    assembly.add(cq.Workplane().add(edge), name="curve")
    assembly.add(cq.Workplane().add(cq_second), name="bertrand-pair")
    assembly.export("cq-pair.step")
    print("wrote cq-pair.step")


if __name__ == "__main__":
    main()
