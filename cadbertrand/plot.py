"""Pictures: a PNG of curves in a 3-D view, with common normals and curvature combs.

matplotlib is imported lazily and used through its object interface (``Figure``
and the Agg canvas), so no global pyplot state or display is involved.
"""

from __future__ import annotations

import os
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from .bspline import evaluate
from .checks import count, guarded, require_curves
from .curve import BSplineCurve
from .frenet import frenet

__all__ = ["plot_curves"]

COLOURS = ("#1f5fa8", "#c8501e", "#2e8b57", "#8a3ea8", "#a88a1f")


@guarded
def plot_curves(
    path: str | os.PathLike[str],
    curves: Sequence[BSplineCurve],
    names: Sequence[str] | None = None,
    *,
    normals_between: tuple[int, int] | None = None,
    comb: bool = True,
    samples: int = 400,
    size: tuple[float, float] = (8.0, 6.0),
    dpi: int = 100,
) -> tuple[int, int]:
    """Draw ``curves`` into the PNG file ``path`` (written atomically).

    Parameters
    ----------
    curves : sequence of BSplineCurve
    names : sequence of str, optional
        Legend entries.
    normals_between : (i, j), optional
        Draw the common normals as segments from ``curves[i](t)`` to ``curves[j](t)``
        at 25 equal parameters (the rulings of the Bertrand strip).
    comb : bool
        Draw each curve's curvature comb: teeth along ``-N`` of length proportional
        to ``kappa`` (away from the centre of curvature), tips joined.
    size, dpi
        Figure size in inches and resolution: the PNG is ``size * dpi`` pixels.

    Returns
    -------
    (width, height) : the image size in pixels.
    """
    require_curves(curves, names)
    samples = count(samples, "samples", 2, 100_000)
    dpi = count(dpi, "dpi", 10, 1000)
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    from .sources import atomic_write

    fig = Figure(figsize=size, dpi=dpi)
    FigureCanvasAgg(fig)
    ax = fig.add_subplot(projection="3d")
    names = list(names) if names is not None else [f"curve {i}" for i in range(len(curves))]
    span = max(c.scale for c in curves)
    everything = []
    for i, curve in enumerate(curves):
        colour = COLOURS[i % len(COLOURS)]
        t = np.linspace(*curve.domain, samples)
        f = frenet(curve, t)
        ax.plot(*f.point.T, color=colour, linewidth=2.0, label=names[i])
        everything.append(f.point)
        if comb and f.valid.any():
            k = np.where(f.valid, f.curvature, 0.0)
            teeth = np.where(f.valid[:, None], f.normal, 0.0)
            scale = 0.07 * span / max(float(k.max()), np.finfo(float).tiny)
            tips = f.point - scale * k[:, None] * teeth
            for p, q in zip(f.point[::4], tips[::4], strict=True):
                ax.plot(*np.c_[p, q], color=colour, linewidth=0.4, alpha=0.35)
            ax.plot(*tips.T, color=colour, linewidth=0.6, alpha=0.5)
            everything.append(tips)
    if normals_between is not None:
        i, j = normals_between
        a, b = curves[i], curves[j]
        t = np.linspace(*a.domain, 25)
        pa, pb = evaluate(a, t), evaluate(b, np.clip(t, *b.domain))
        for p, q in zip(pa, pb, strict=True):
            ax.plot(*np.c_[p, q], color="black", linewidth=1.2)
        ax.plot([], [], color="black", linewidth=1.2, label="common normals")
    pts = np.vstack(everything)
    lo, hi = pts.min(axis=0), pts.max(axis=0)
    centre, half = (lo + hi) / 2, max(float((hi - lo).max()) / 2, 1e-9)
    ax.set_xlim(centre[0] - half, centre[0] + half)
    ax.set_ylim(centre[1] - half, centre[1] + half)
    ax.set_zlim(centre[2] - half, centre[2] + half)
    ax.set_box_aspect((1, 1, 1))
    ax.set_xlabel("x")
    ax.set_ylabel("y")
    ax.set_zlabel("z")
    ax.legend(loc="upper left", fontsize="small")
    fig.tight_layout()

    def write(tmp: str) -> None:
        fig.savefig(tmp, format="png", dpi=dpi)

    atomic_write(Path(path), write)
    w, h = fig.get_size_inches() * dpi
    return round(float(w)), round(float(h))
