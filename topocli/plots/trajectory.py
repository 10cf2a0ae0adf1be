"""Plots of `plan-trajectory` results: trajectories over obstacles and rays, and anytime curves."""

from __future__ import annotations

from pathlib import Path

import numpy as np


def _draw_world(ax, world, result) -> None:  # noqa: ANN001
    from matplotlib.patches import Circle, Polygon

    from topocli.world.model import DiskObstacle

    ws = world.workspace
    for ob in world.obstacles:
        if isinstance(ob, DiskObstacle):
            ax.add_patch(Circle(ob.center, ob.radius, color="0.35", zorder=2))
        else:
            ax.add_patch(Polygon(np.asarray(ob.points), closed=True, color="0.35", zorder=2))
    d = np.asarray(result.ray_direction)
    L = 2 * max(ws.width, ws.height)
    for i, p in enumerate(result.reference_points):
        p = np.asarray(p)
        q = p + L * d
        ax.plot([p[0], q[0]], [p[1], q[1]], ls="--", lw=0.8, color="0.55", zorder=1)
        ax.plot(*p, "k.", ms=4, zorder=3)
        ax.annotate(f"r{i + 1}", p, textcoords="offset points", xytext=(3, -9), fontsize=7, zorder=4)
    ax.plot(*result.start, "go", ms=6, zorder=5)
    ax.plot(*result.goal, "r*", ms=9, zorder=5)
    ax.set_xlim(ws.xmin, ws.xmax)
    ax.set_ylim(ws.ymin, ws.ymax)
    ax.set_aspect("equal")


def plot_trajectories(world, result, path: Path, color_by: str = "class") -> None:  # noqa: ANN001
    """Draw every trajectory of a result over the obstacles and rays, with cost labels.

    Parameters
    ----------
    world
        The World.
    result
        A TrajectoryResult.
    path
        PNG file to write.
    color_by
        ``class`` (one colour per class) or ``speed`` (a colour map of the speed).
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.collections import LineCollection

    fig, ax = plt.subplots(figsize=(7, 7))
    _draw_world(ax, world, result)
    cmap = plt.get_cmap("tab10" if len(result.trajectories) <= 10 else "tab20")
    lc_last = None
    for i, tr in enumerate(result.trajectories):
        S = np.asarray(tr.samples)
        label = f"{tr.H} {tr.h_text}: J={tr.cost:.3g}"
        if color_by == "speed":
            seg = np.stack([S[:-1, 1:3], S[1:, 1:3]], axis=1)
            speed = np.hypot(S[:, 3], S[:, 4])
            lc_last = LineCollection(seg, array=0.5 * (speed[:-1] + speed[1:]), cmap="viridis", lw=2, zorder=6)
            ax.add_collection(lc_last)
            mid = S[len(S) // 2, 1:3]
            ax.annotate(f"J={tr.cost:.3g}", mid, fontsize=7, zorder=7)
        else:
            ax.plot(S[:, 1], S[:, 2], lw=1.8, color=cmap(i % cmap.N), label=label, zorder=6)
            junctions = np.asarray([sg.control_points[0] for sg in tr.segments[1:]]).reshape(-1, 2)
            if len(junctions):
                ax.plot(junctions[:, 0], junctions[:, 1], ".", color=cmap(i % cmap.N), ms=4, zorder=7)
    if color_by == "speed" and lc_last is not None:
        fig.colorbar(lc_last, ax=ax, label="speed")
    elif result.trajectories:
        ax.legend(fontsize=7, loc="upper left", framealpha=0.8)
    ax.set_title(f"{result.world}: {result.method}, {len(result.trajectories)} trajectory(ies), "
                 f"r={result.order}, t_f={result.tf:g}", fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def plot_anytime(result, path: Path) -> None:  # noqa: ANN001
    """Cost against solver time for each trajectory's anytime history (Fig. 3.7/3.8 style).

    Parameters
    ----------
    result
        A TrajectoryResult.
    path
        PNG file to write.
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(7, 4))
    cmap = plt.get_cmap("tab10" if len(result.trajectories) <= 10 else "tab20")
    for i, tr in enumerate(result.trajectories):
        if not tr.anytime:
            continue
        h = np.asarray(tr.anytime, float)
        t = np.maximum(h[:, 0], 1e-4)
        ax.step(t, h[:, 1], where="post", color=cmap(i % cmap.N), label=f"{tr.H} {tr.h_text}")
        ax.plot(t[-1], h[-1, 1], "o", color=cmap(i % cmap.N), ms=3)
    ax.set_xscale("log")
    ax.set_xlabel("solver time [s]")
    ax.set_ylabel("cost J")
    ax.set_title(f"{result.world}: anytime cost ({result.method})", fontsize=9)
    if result.trajectories:
        ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
