"""build123d: an S-shaped spline split where its normal vanishes, a mate along each
piece, and curvature and torsion combs to show next to the part.

Run: ``python examples/pieces_and_combs.py`` (writes ``s-pieces.step`` here). In
ocp_vscode, ``show(spline, *mates, comb)`` shows them side by side.
"""

from __future__ import annotations

import warnings

import build123d as bd

import cadbertrand as cb


def main() -> None:
    spline = bd.Spline((0, 0, 0), (10, 5, 2), (20, -5, 4), (30, 0, 6))
    curve = cb.from_occ(spline)
    for brk in cb.normal_breaks(curve):
        print(f"the normal breaks: {brk.kind.value} at t = {brk.start:.6g}")

    pieces = cb.normal_pieces(spline)  # build123d Edges, in the spline's direction
    print(f"{len(pieces)} pieces, lengths {', '.join(f'{p.length:.4f}' for p in pieces)}")
    mates = []
    for piece in pieces:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", UserWarning)  # the report says it too
            mate, report = cb.bertrand_mate(cb.from_occ(piece), 0.5, tol=1e-5)
        print(f"  mate at 0.5: {report.classification.kind.value}, deviation "
              f"{report.max_deviation:.1e}, a Bertrand pair: {report.is_bertrand_pair}")
        mates.append(cb.to_build123d(mate))

    comb = cb.curvature_comb(spline, count=60)  # a bd.Compound of line edges
    # the spline is planar (z = x / 5), so its torsion is 0: a twisted rail for that
    rail = bd.Spline((0, 10, 0), (10, 15, 6), (20, 5, -2), (30, 10, 6))
    twist = cb.torsion_comb(rail, count=60)
    print(f"curvature comb: {len(comb.edges())} edges; torsion comb: {len(twist.edges())}")
    bd.export_step(bd.Compound([spline, *mates, comb, rail, twist]), "s-pieces.step")
    print("wrote s-pieces.step")


if __name__ == "__main__":
    main()
