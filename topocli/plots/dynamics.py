"""Plots of a `separate --simulate` run in the style of thesis Fig. 6.17: snapshots with the cable
(gray), the robots (black dots), the planned paths in force at that moment (green), the robots'
footprints so far (magenta) and the floating disks in their colours; and an animated GIF."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from topocli.plots.common import KIND_COLOURS, save
from topocli.world.model import World


def _plans_at(tr: dict[str, np.ndarray], t: float) -> list[np.ndarray]:
    """The two planned paths in force at time ``t``."""
    times, pts, offs = tr["path_times"], tr["path_points"], tr["path_offsets"]
    k = max(0, int(np.searchsorted(times, t, side="right")) - 1)
    return [pts[offs[2 * k + r]:offs[2 * k + r + 1]] for r in range(2)]


def _draw_frame(ax: Any, world: World, tr: dict[str, np.ndarray], i: int, title: str) -> None:
    from matplotlib.patches import Circle

    ws = world.workspace
    ax.set_xlim(ws.xmin, ws.xmax)
    ax.set_ylim(ws.ymin, ws.ymax)
    ax.set_aspect("equal")
    ax.set_xticks([])
    ax.set_yticks([])
    t = float(tr["t"][i])
    for p in _plans_at(tr, t):
        ax.plot(p[:, 0], p[:, 1], color="#2ca02c", lw=1.2)
    rob = tr["robots"][: i + 1]
    for r in range(2):
        ax.plot(rob[:, r, 0], rob[:, r, 1], color="#e377c2", lw=1.0)
    for c, rad, kind in zip(tr["objects"][i], tr["radii"], tr["object_kinds"]):
        ax.add_patch(Circle(c, rad, color=KIND_COLOURS.get(str(kind), "#7f7f7f"), alpha=0.85, lw=0))
    j = tr["joints"][i]
    ax.plot(j[:, 0], j[:, 1], color="#7f7f7f", lw=2.0)
    ax.plot(j[[0, -1], 0], j[[0, -1], 1], "o", color="black", ms=5)
    ax.set_title(title, fontsize=8)


def snapshot_frames(tr: dict[str, np.ndarray], replan_times: list[float], count: int = 6) -> list[int]:
    """Frame indices to show: the start, each re-plan (up to the panel budget), the end, evenly
    filled in between."""
    t = tr["t"]
    want = [0, len(t) - 1] + [int(np.searchsorted(t, rt)) for rt in replan_times[: max(0, count - 2)]]
    for s in np.linspace(0, len(t) - 1, count):
        if len(set(want)) >= count:
            break
        want.append(int(round(s)))
    return sorted(set(min(max(0, k), len(t) - 1) for k in want))[:count]


def plot_simulation(world: World, tr: dict[str, np.ndarray], replan_times: list[float], title: str,
                    path: Path) -> None:
    """Snapshots of the run (Fig. 6.17 style) to a PNG at ``path``."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    frames = snapshot_frames(tr, replan_times)
    cols = 3
    rows = (len(frames) + cols - 1) // cols
    ws = world.workspace
    w = 4.2
    fig, axes = plt.subplots(rows, cols, figsize=(cols * w, rows * (w * ws.height / ws.width + 0.35) + 0.5),
                             squeeze=False)
    for ax in axes.ravel()[len(frames):]:
        ax.axis("off")
    marks = set(int(np.searchsorted(tr["t"], rt)) for rt in replan_times)
    for ax, i, letter in zip(axes.ravel(), frames, "abcdefghijkl"):
        tag = " (re-plan)" if i in marks else ""
        _draw_frame(ax, world, tr, i, f"({letter}) t = {tr['t'][i]:.1f} s{tag}")
    fig.suptitle(title, fontsize=9)
    save(fig, path)


def animate_simulation(world: World, tr: dict[str, np.ndarray], path: Path, max_frames: int = 150,
                       fps: int = 10) -> None:
    """An animated GIF of the run (pillow writer), at most ``max_frames`` frames."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.animation import FuncAnimation, PillowWriter

    n = len(tr["t"])
    idx = np.unique(np.linspace(0, n - 1, min(n, max_frames)).round().astype(int))
    ws = world.workspace
    fig, ax = plt.subplots(figsize=(6, max(3.0, 6 * ws.height / ws.width)))

    def update(k: int) -> list:
        ax.clear()
        _draw_frame(ax, world, tr, int(idx[k]), f"t = {tr['t'][idx[k]]:.1f} s")
        return []

    anim = FuncAnimation(fig, update, frames=len(idx), blit=False)
    anim.save(str(path), writer=PillowWriter(fps=fps))
    plt.close(fig)
