"""Plot of a `classes` result: the world, its rays and every class's path in its own colour.

Drawn for speed as well as reading (it is part of every `classes` run): text is what costs in
matplotlib (per glyph), so legend entries are short (rank, cost, h-word; H only when short).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from topocli.plots.common import draw_world, new_figure, save
from topocli.search.classes import ClassesResult
from topocli.world.model import World

LEGEND_WIDTH = 3.0  # inches to the right of the axes
DPI = 100


def class_label(c, width: int = 24) -> str:
    """Legend text of one class: ``#rank cost h`` (and ``H`` when it is short)."""
    h = c.h_text if len(c.h_text) <= width else c.h_text[:width - 3] + "..."
    label = f"#{c.rank} {c.cost:.3f}  {h}"
    if len(c.H) <= 4:
        label += f"  H={c.H}"
    if not c.verification.ok:
        label += "  (CHECK FAILED)"
    return label


def plot_classes(result: ClassesResult, world: World, path: Path) -> None:
    """Render ``result`` over ``world`` to a PNG at ``path``."""
    import matplotlib

    fig, ax = new_figure(world, size=6.5, legend_width=LEGEND_WIDTH)
    refs = np.array([r.point for r in result.reference_points]).reshape(-1, 2)
    draw_world(ax, world, refs, result.ray_direction)
    cmap = matplotlib.colormaps["tab10" if len(result.classes) <= 10 else "tab20"]
    for i, c in enumerate(result.classes):
        pts = np.asarray(c.path)
        ax.plot(pts[:, 0], pts[:, 1], lw=1.6, color=cmap(i % cmap.N), label=class_label(c))
    ax.plot(*result.start, "go", ms=7, label="start")
    ax.plot(*result.goal, "r*", ms=10, label="goal")
    ax.set_title(f"{result.world}: {len(result.classes)} cheapest {result.invariant} classes", fontsize=10)
    ax.legend(fontsize=6.5, loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0.0)
    width = fig.get_size_inches()[0]
    fig.subplots_adjust(left=0.7 / width, right=1.0 - (LEGEND_WIDTH + 0.2) / width, bottom=0.09, top=0.94)
    save(fig, path, tight=False, dpi=DPI)
