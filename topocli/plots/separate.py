"""Plot of a `separate` result: objects in their colours, reference rays, the initial cable, both
robot paths and the tightened final cable; a second panel with the states expanded per cell
(joint / decoupled) or the class pairs tried (sequential)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from topocli.plots.common import draw_world, save
from topocli.separate.models import SeparateResult
from topocli.world.model import World


def plot_separate(result: SeparateResult, world: World, path: Path) -> None:
    """Render ``result`` over ``world`` to a PNG at ``path``."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (ax, ax2) = plt.subplots(1, 2, figsize=(13, 6.2))
    ws = world.workspace
    for a in (ax, ax2):
        a.set_xlim(ws.xmin, ws.xmax)
        a.set_ylim(ws.ymin, ws.ymax)
        a.set_aspect("equal")
    refs = np.array([r.point for r in result.reference_points]).reshape(-1, 2)
    draw_world(ax, world, refs, result.ray_direction)
    cab = np.asarray(result.initial_cable)
    ax.plot(cab[:, 0], cab[:, 1], color="#444444", lw=2.5, label="initial cable")
    colours = ("#2ca02c", "#e6b800")
    for rp, c in zip(result.robots, colours):
        p = np.asarray(rp.path)
        ax.plot(p[:, 0], p[:, 1], color=c, lw=2.0, label=f"{rp.id}: {rp.cost:.2f} to {rp.goal_edge}  h={rp.h_text[:30]}")
        ax.plot(*p[0], "o", color=c, ms=7, mec="k")
        ax.plot(*p[-1], "s", color=c, ms=7, mec="k")
    if result.cable is not None:
        t = np.asarray(result.cable.polyline)
        ax.plot(t[:, 0], t[:, 1], color="black", lw=1.4, ls="--",
                label=f"final cable (tight, {result.cable.length:.2f})  H+arc={result.cable.H_closed}")
    ver = "verified" if result.verification.passed else "VERIFICATION FAILED"
    cost = f"{result.cost:.3f}" if result.cost is not None else "-"
    ax.set_title(f"{result.world}: {result.planner} ({result.cost_order}) {result.status}, cost {cost}, "
                 f"encloses {result.enclosed_colour or '-'} ({ver})", fontsize=9)
    ax.legend(fontsize=6.5, loc="upper left", framealpha=0.85)

    counts = result._cell_counts
    if result.planner != "sequential" and counts and result._grid_shape is not None:
        ny, nx = result._grid_shape
        total = np.zeros(ny * nx)
        for c in counts:
            if c is not None:
                total += np.asarray(c, float)
        img = np.ma.masked_equal(total.reshape(ny, nx), 0)
        im = ax2.imshow(img, origin="lower", extent=(ws.xmin, ws.xmax, ws.ymin, ws.ymax), cmap="viridis",
                        norm=matplotlib.colors.LogNorm(vmin=1, vmax=max(2.0, float(total.max()))))
        fig.colorbar(im, ax=ax2, fraction=0.046, pad=0.04, label="states expanded per cell")
        draw_world(ax2, world, None)
        names = ", ".join(f"{s.name}: {s.expanded:,}" for s in result.stats.searches)
        ax2.set_title(f"expanded states ({names})", fontsize=9)
    else:
        ax2.set_xlim(auto=True)
        ax2.set_ylim(auto=True)
        ax2.set_aspect("auto")
        tried = result.stats.pairs_tried
        if tried:
            b = np.array([[t.bound1, t.bound2] for t in tried])
            exact = np.array([t.exact1 and t.exact2 for t in tried])
            ax2.scatter(b[~exact, 0], b[~exact, 1], s=12, c="#999999", label="pair at the queue head (current lower bounds)")
            ax2.scatter(b[exact, 0], b[exact, 1], s=30, c="#d62728", label="both costs exact (the accepted pair)")
            ax2.set_xlabel("robot 1 class cost")
            ax2.set_ylabel("robot 2 class cost")
            ax2.legend(fontsize=7)
        ax2.set_title(f"class pairs tried: {len(tried)}; class searches: {len(result.stats.searches)}", fontsize=9)
    save(fig, path)
