"""build123d: a helix, its Bertrand mate, tubes swept along both, all into one STEP file.

Run: ``python examples/build123d_helix.py`` (writes ``helix-pair.step`` here).
"""

from __future__ import annotations

import build123d as bd
import numpy as np

import cadbertrand as cb


def main() -> None:
    helix = bd.Helix(pitch=5, height=20, radius=3)
    helix.label = "helix"

    # positions as build123d's: 0..1 by arc length, the frame at helix @ u
    f = cb.frenet(helix, np.linspace(0, 1, 5))
    print(f"curvature {f.curvature.mean():.9f}, torsion {f.torsion.mean():.9f}")

    mate, report = cb.bertrand_mate(helix, 1.0, tol=1e-6)  # a build123d Edge
    print(
        f"the mate: {report.classification.kind.value}, {report.n_control_points} poles, "
        f"max deviation {report.max_deviation:.2e}"
    )

    # builder mode: the tubes along the helix and its mate in a BuildPart
    with bd.BuildPart() as part:
        with bd.BuildLine():
            bd.Helix(pitch=5, height=20, radius=3)
        tubes = cb.BertrandTubes(0.3, 1.0)
    print(f"two tubes: volume {part.part.volume:.4f}, {[c.label for c in tubes.children]}")

    cb.write_step(
        "helix-pair.step",
        [helix, mate, *tubes.children, cb.bertrand_strip(helix, mate)],
    )
    print("wrote helix-pair.step")


if __name__ == "__main__":
    main()
