"""build123d: a helix, its Bertrand mate, tubes swept along both, all into one STEP file.

Run: ``python examples/build123d_helix.py`` (writes ``helix-pair.step`` here).
"""

from __future__ import annotations

import build123d as bd
import numpy as np

import cadbertrand as cb
from cadbertrand.occ import write_step
from cadbertrand.shapes import bertrand_strip, tube


def main() -> None:
    helix_edge = bd.Helix(pitch=5, height=20, radius=3)
    helix = cb.from_occ(helix_edge)

    f = cb.frenet(helix, np.linspace(*helix.domain, 5))
    print(f"curvature {f.curvature.mean():.9f}, torsion {f.torsion.mean():.9f}")

    mate, report = cb.bertrand_mate(helix, 1.0, tol=1e-6)
    print(
        f"the mate: {report.classification.kind.value}, {report.n_control_points} poles, "
        f"max deviation {report.max_deviation:.2e}"
    )
    mate_edge = cb.to_build123d(mate)  # a build123d Edge, ready for a BuildPart

    # a build123d sweep of a circle along the mate
    path = bd.Wire([mate_edge])
    plane = bd.Plane(origin=mate_edge.position_at(0), z_dir=mate_edge.tangent_at(0))
    swept = bd.sweep(bd.Circle(0.3).moved(bd.Location(plane)).faces()[0], path=path)
    print(f"build123d sweep of the mate: volume {swept.volume:.4f}")

    write_step(
        "helix-pair.step",
        [
            ("helix", helix_edge.wrapped),
            ("mate", mate_edge.wrapped),
            ("helix-tube", tube(helix, 0.3)),
            ("mate-sweep", swept.wrapped),
            ("bertrand-strip", bertrand_strip(helix, mate)),
        ],
    )
    print("wrote helix-pair.step")


if __name__ == "__main__":
    main()
