"""Plots of a `separate --teams` run in the style of thesis Figs. 6.19 and 6.21: workspaces
(yellow), baskets (red and blue outlines), the robots' paths (magenta), the cables of the
manipulations (green), the objects where they started (faint) and where they ended."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from topocli.plots.common import KIND_COLOURS, new_figure, save
from topocli.teams.models import TeamsResult
from topocli.world.model import World


def _frame(ax: Any, result: TeamsResult, world: World, upto: int | None, title: str) -> None:
    from matplotlib.patches import Circle, Polygon as Patch, Rectangle

    for b in world.baskets:
        ax.add_patch(Patch(b.polygon, closed=True, fill=False, lw=2.0, ec=KIND_COLOURS[b.kind]))
    done: dict[str, int] = {}
    for t in result.teams:
        for r in t.history:
            for oid in r.enclosed:
                done[oid] = r.round
    last = upto if upto is not None else max(done.values(), default=0)
    for t in result.teams:
        for r in t.history:
            if r.round > last:
                continue
            now = r.round == last
            x0, y0, x1, y1 = r.workspace
            ax.add_patch(Rectangle((x0, y0), x1 - x0, y1 - y0, fill=now, fc="#ffff99", ec="#d4b000",
                                   alpha=0.35 if now else 0.15, lw=0.6))
            if now and r.window is not None:  # the edge window the round planned in
                wx0, wy0, wx1, wy1 = r.window
                ax.add_patch(Rectangle((wx0, wy0), wx1 - wx0, wy1 - wy0, fill=False, ec="#ff7f0e", lw=0.8, ls="--"))
            cable = np.vstack([np.asarray(r.left_path)[::-1], np.asarray(r.right_path)[1:]])
            ax.plot(cable[:, 0], cable[:, 1], color="#2ca02c", lw=1.2 if now else 0.4, alpha=1.0 if now else 0.5)
            for path in r.transit + r.transport:
                p = np.asarray(path)
                ax.plot(p[:, 0], p[:, 1], color="#e377c2", lw=0.5, alpha=0.6)
    obs = {o.id: o for o in world.obstacles}
    # With --dynamics every object is where the simulated transports up to this round left it.
    records = sorted((r.round, k, r) for k, t in enumerate(result.teams) for r in t.history if r.dynamics is not None)
    at = {oid: p for rnd, _, r in records if rnd <= last for oid, p in r.dynamics.positions.items()}
    for o in result.objects:
        ob = obs[o.id]
        moved = o.id in done and done[o.id] <= last
        c = at.get(o.id, ob.center) if records else o.final if moved else ob.center
        ax.add_patch(Circle(c, ob.radius, color=KIND_COLOURS.get(o.kind, "#7f7f7f"), lw=0))
    ax.set_title(title, fontsize=9)


def plot_teams(result: TeamsResult, world: World, path: Path) -> None:
    """The whole run in one picture (Fig. 6.21 style) as a PNG at ``path``."""
    fig, ax = new_figure(world)
    tot = result.totals
    _frame(ax, result, world, None, f"{result.world}: {tot.delivered}/{tot.objects} delivered in {tot.rounds} "
                                    f"rounds, {tot.simulated_time:.0f} s simulated, status {result.status}")
    save(fig, path)


def animate_teams(result: TeamsResult, world: World, path: Path, fps: int = 2) -> None:
    """An animated GIF, one frame per round (pillow writer)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.animation import FuncAnimation, PillowWriter

    fig, ax = new_figure(world, size=6.0)
    ws = world.workspace
    frames = list(range(0, result.totals.rounds + 1))

    def update(k: int) -> list:
        ax.clear()
        ax.set_xlim(ws.xmin, ws.xmax)
        ax.set_ylim(ws.ymin, ws.ymax)
        ax.set_aspect("equal")
        _frame(ax, result, world, k, f"round {k}")
        return []

    anim = FuncAnimation(fig, update, frames=frames, blit=False)
    anim.save(str(path), writer=PillowWriter(fps=fps))
    plt.close(fig)
