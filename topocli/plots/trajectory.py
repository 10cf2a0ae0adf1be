"""The plot of a `plan-trajectory` result: one figure of three panels (trajectories by class,
coloured by speed, and the anytime cost curves), written once.

One figure instead of three files: the fixed cost of a figure (creation, a full draw, PNG
encoding) was most of the plotting time, which was a third of the whole command. Text is most
of what is left (each tick label, title and legend entry is laid out at every draw), so the
panels carry few ticks: the two map panels share their y axis and few ticks, the anytime
panel's log axis has no minor ticks, and the speed panel is labelled by its colour bar only.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np


def _draw_world(ax, world, result) -> None:  # noqa: ANN001
    from topocli.plots.common import draw_world

    draw_world(ax, world, np.asarray(result.reference_points, float).reshape(-1, 2), tuple(result.ray_direction))
    ax.plot(*result.start, "go", ms=6, zorder=5)
    ax.plot(*result.goal, "r*", ms=9, zorder=5)


def _workspace_axes(ax, world) -> None:  # noqa: ANN001
    from matplotlib.ticker import MaxNLocator

    ws = world.workspace
    ax.set_xlim(ws.xmin, ws.xmax)
    ax.set_ylim(ws.ymin, ws.ymax)
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.xaxis.set_major_locator(MaxNLocator(5))
    ax.yaxis.set_major_locator(MaxNLocator(5))


def plot_trajectories(world, result, path: Path) -> None:  # noqa: ANN001
    """Draw the result's trajectories by class (cost labels, junctions), the same coloured by
    speed, and each trajectory's anytime cost (Fig. 3.7/3.8 style) side by side in one PNG.

    Parameters
    ----------
    world
        The World.
    result
        A TrajectoryResult.
    path
        PNG file to write.
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.collections import LineCollection

    from matplotlib.ticker import FuncFormatter, LogLocator, MaxNLocator, NullLocator

    from topocli.plots.common import save

    ws = world.workspace
    side = 4.6
    height = max(3.0, side * ws.height / ws.width)
    fig = plt.figure(figsize=(3 * side + 1.2, height + 0.6))
    ax_c = fig.add_subplot(1, 3, 1)
    ax_s = fig.add_subplot(1, 3, 2, sharey=ax_c)
    ax_a = fig.add_subplot(1, 3, 3)
    ax_s.tick_params(labelleft=False)
    for ax in (ax_c, ax_s):
        _workspace_axes(ax, world)
        _draw_world(ax, world, result)
    ax_c.set_ylabel("y [m]")
    cmap = plt.get_cmap("tab10" if len(result.trajectories) <= 10 else "tab20")
    lc_last = None
    for i, tr in enumerate(result.trajectories):
        S = np.asarray(tr.samples)
        colour = cmap(i % cmap.N)
        ax_c.plot(S[:, 1], S[:, 2], lw=1.8, color=colour, label=f"{tr.H} {tr.h_text}: J={tr.cost:.3g}", zorder=6)
        junctions = np.asarray([sg.control_points[0] for sg in tr.segments[1:]]).reshape(-1, 2)
        if len(junctions):
            ax_c.plot(junctions[:, 0], junctions[:, 1], ".", color=colour, ms=4, zorder=7)
        seg = np.stack([S[:-1, 1:3], S[1:, 1:3]], axis=1)
        speed = np.hypot(S[:, 3], S[:, 4])
        lc_last = LineCollection(seg, array=0.5 * (speed[:-1] + speed[1:]), cmap="viridis", lw=2, zorder=6)
        ax_s.add_collection(lc_last)
        if tr.anytime:
            h = np.asarray(tr.anytime, float)
            t = np.maximum(h[:, 0], 1e-2 if result.method == "miqp" else 1.0)
            ax_a.step(t, h[:, 1], where="post", color=colour, label=f"{tr.H} {tr.h_text}")
            ax_a.plot(t[-1], h[-1, 1], "o", color=colour, ms=3)
    if result.trajectories:
        ax_c.legend(fontsize=7, loc="upper left", framealpha=0.8)  # "best" tries every spot at draw time
    if lc_last is not None:
        cb = fig.colorbar(lc_last, ax=ax_s, label="speed", fraction=0.046, pad=0.02)
        cb.locator = MaxNLocator(4)
        cb.update_ticks()
    ax_c.set_title(f"{result.world}: {result.method}, {len(result.trajectories)} trajectory(ies), "
                   f"r={result.order}, t_f={result.tf:g}", fontsize=9)
    ax_s.set_title("speed", fontsize=9)
    ax_a.set_xscale("log")
    ax_a.xaxis.set_major_locator(LogLocator(numticks=4))
    ax_a.xaxis.set_minor_locator(NullLocator())
    ax_a.xaxis.set_major_formatter(FuncFormatter(lambda v, _: f"{v:g}"))  # plain text: no mathtext parse
    ax_a.yaxis.set_major_locator(MaxNLocator(5))
    ax_a.set_xlabel("SCIP branch-and-bound nodes" if result.method == "miqp" else "QP evaluations")
    ax_a.set_ylabel("cost J")
    ax_a.set_title(f"anytime cost ({result.method})", fontsize=9)
    # A fixed layout: tight_layout costs as much as drawing the whole figure.
    fig.subplots_adjust(left=0.04, right=0.99, bottom=0.1, top=0.93, wspace=0.32)
    save(fig, path, tight=False, dpi=90)
