"""Plots of `plan-trajectory` results: trajectories over obstacles and rays, and anytime curves."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from topocli.plots.common import draw_world, new_figure, save


def _draw_world(ax, world, result) -> None:  # noqa: ANN001
    draw_world(ax, world, np.asarray(result.reference_points, float).reshape(-1, 2), tuple(result.ray_direction))
    ax.plot(*result.start, "go", ms=6, zorder=5)
    ax.plot(*result.goal, "r*", ms=9, zorder=5)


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
    import matplotlib.pyplot as plt
    from matplotlib.collections import LineCollection

    fig, ax = new_figure(world)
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
        ax.legend(fontsize=7, loc="best", framealpha=0.8)
    ax.set_title(f"{result.world}: {result.method}, {len(result.trajectories)} trajectory(ies), "
                 f"r={result.order}, t_f={result.tf:g}", fontsize=9)
    # A fixed layout: tight_layout costs as much as drawing the whole figure.
    fig.subplots_adjust(left=0.09, right=0.97 if color_by != "speed" else 0.93, bottom=0.08, top=0.94)
    save(fig, path, tight=False)


def plot_anytime(result, path: Path) -> None:  # noqa: ANN001
    """Cost against QP evaluations (miqp: SCIP's solving time) for each trajectory's anytime
    history (Fig. 3.7/3.8 style).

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
        t = np.maximum(h[:, 0], 1e-2 if result.method == "miqp" else 1.0)
        ax.step(t, h[:, 1], where="post", color=cmap(i % cmap.N), label=f"{tr.H} {tr.h_text}")
        ax.plot(t[-1], h[-1, 1], "o", color=cmap(i % cmap.N), ms=3)
    ax.set_xscale("log")
    ax.set_xlabel("SCIP solving time [s]" if result.method == "miqp" else "QP evaluations")
    ax.set_ylabel("cost J")
    ax.set_title(f"{result.world}: anytime cost ({result.method})", fontsize=9)
    if result.trajectories:
        ax.legend(fontsize=7)
    fig.subplots_adjust(left=0.1, right=0.97, bottom=0.13, top=0.92)
    save(fig, path, tight=False)
