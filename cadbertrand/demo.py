"""``cadbertrand demo``: the main job, end to end, on the built-in examples."""

from __future__ import annotations

import argparse

import numpy as np

from .frenet import frenet
from .sources import load_curve

__all__ = ["run_demo"]


def run_demo(args: argparse.Namespace) -> int:
    """Print the Frenet apparatus of the seed's Example 3.10 and of build123d's helix."""
    from .cli import format_frames

    paper = load_curve("example:paper-3.10")
    print("Seed Example 3.10: the cubic b0..b3 = (4,2,2), (2,1,4), (3,4,1), (3,5,5) on [0, 1]")
    print(format_frames(frenet(paper, np.array([0.0, 0.5, 1.0]))))
    print()
    helix = load_curve("example:helix")
    a, b = helix.domain
    print(
        f"build123d Helix(pitch=5, height=20, radius=3): degree {helix.degree}, "
        f"{helix.n_control_points} poles; exact values kappa = 3/(9 + (5/2pi)^2) = "
        f"{3 / (9 + (5 / (2 * np.pi)) ** 2):.12g}, tau = (5/2pi)/(9 + (5/2pi)^2) = "
        f"{(5 / (2 * np.pi)) / (9 + (5 / (2 * np.pi)) ** 2):.12g}"
    )
    print(format_frames(frenet(helix, np.linspace(a, b, 3))))
    return 0
