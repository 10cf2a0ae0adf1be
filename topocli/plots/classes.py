"""Plot of a `classes` result: the world, its rays and every class's path in its own colour."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from topocli.plots.common import draw_world, new_figure, save
from topocli.search.classes import ClassesResult
from topocli.world.model import World


def plot_classes(result: ClassesResult, world: World, path: Path) -> None:
    """Render ``result`` over ``world`` to a PNG at ``path``."""
    import matplotlib

    fig, ax = new_figure(world, legend_width=4.0)
    refs = np.array([r.point for r in result.reference_points]).reshape(-1, 2)
    draw_world(ax, world, refs, result.ray_direction)
    cmap = matplotlib.colormaps["tab10" if len(result.classes) <= 10 else "tab20"]
    for i, c in enumerate(result.classes):
        pts = np.asarray(c.path)
        mark = "" if c.verification.ok else "  (CHECK FAILED)"
        ax.plot(pts[:, 0], pts[:, 1], lw=1.8, color=cmap(i % cmap.N),
                label=f"#{c.rank} cost {c.cost:.3f}  H={c.H if len(c.H) <= 8 else '...'}  h={c.h_text[:28]}{mark}")
    ax.plot(*result.start, "go", ms=7, label="start")
    ax.plot(*result.goal, "r*", ms=10, label="goal")
    ax.set_title(f"{result.world}: {len(result.classes)} cheapest {result.invariant} classes")
    ax.legend(fontsize=6.5, loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0.0)
    width = fig.get_size_inches()[0]
    fig.subplots_adjust(left=0.7 / width, right=1.0 - 4.2 / width, bottom=0.09, top=0.94)
    save(fig, path, tight=False)
