"""Plots of `topocli explore`: final maps with traversed and planned paths (Fig. 4.4 style),
coverage curves, snapshots at planning cycles, and an animated GIF."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from topocli.explore.occupancy import FREE, OBSTACLE

# Fig. 4.4's colours: white known free, light yellow unknown, black obstacles.
_RGB = {0: (1.0, 0.97, 0.75), FREE: (1.0, 1.0, 1.0), OBSTACLE: (0.0, 0.0, 0.0)}
_ROBOT_COLOURS = ["#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd", "#8c564b", "#e377c2", "#17becf"]


def _image(state: np.ndarray) -> np.ndarray:
    img = np.empty(state.shape + (3,))
    for s, rgb in _RGB.items():
        img[state == s] = rgb
    return img


def _extent(run) -> tuple[float, float, float, float]:
    t = run.truth
    ny, nx = t.blocked.shape
    return (t.origin[0], t.origin[0] + nx * t.resolution, t.origin[1], t.origin[1] + ny * t.resolution)


def _plt():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _panel(ax, run, state, positions, planned, poses=None, title: str = "") -> None:
    ax.imshow(_image(state), origin="lower", extent=_extent(run), interpolation="nearest")
    ax.contour(np.linspace(_extent(run)[0], _extent(run)[1], state.shape[1]),
               np.linspace(_extent(run)[2], _extent(run)[3], state.shape[0]),
               run.truth.blocked.astype(float), levels=[0.5], colors="#999999", linewidths=0.4)
    if poses is not None:
        for r in range(poses.shape[1]):
            ax.plot(poses[:, r, 0], poses[:, r, 1], "-", color="black", lw=0.8)
    for path in planned:
        p = np.asarray(path)
        if len(p) > 1:
            ax.plot(p[:, 0], p[:, 1], "-", color="#8e44ad", lw=1.2)
    for r, (x, y) in enumerate(np.asarray(positions)[:, :2]):
        ax.plot(x, y, "o", ms=4, color=_ROBOT_COLOURS[r % len(_ROBOT_COLOURS)], mec="black", mew=0.4)
    ax.set_aspect("equal")
    ax.set_title(title, fontsize=9)
    ax.tick_params(labelsize=7)


def plot_final(run, path: Path) -> None:
    """One panel per strategy: the explored map, traversed paths (black), last planned paths
    (purple), final robot positions."""
    plt = _plt()
    names = list(run.records)
    fig, axes = plt.subplots(1, len(names), figsize=(5.2 * len(names), 5.2), squeeze=False)
    results = getattr(run.result, "strategies", None) or {run.result.strategy: run.result}
    for ax, name in zip(axes[0], names):
        rec = run.records[name]
        res = results[name]
        _panel(ax, run, rec.state, rec.poses[-1], rec.planned, rec.poses,
               f"{name}: {res.status}, {res.iterations} iterations, {100 * res.coverage[-1][1]:.1f} % known")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def plot_coverage(run, path: Path) -> None:
    """Known fraction of the reachable cells against iterations, every strategy in one plot."""
    plt = _plt()
    fig, ax = plt.subplots(figsize=(6, 3.6))
    results = getattr(run.result, "strategies", None) or {run.result.strategy: run.result}
    for name, res in results.items():
        cov = np.asarray(res.coverage)
        ax.plot(cov[:, 0], 100 * cov[:, 1], label=f"{name} ({res.iterations} it.)")
    ax.set_xlabel("iteration")
    ax.set_ylabel("reachable cells known [%]")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def plot_snapshots(run, path: Path, per_strategy: int = 4) -> None:
    """The map, robots and planned paths at a few planning cycles of each strategy."""
    plt = _plt()
    names = list(run.records)
    fig, axes = plt.subplots(len(names), per_strategy, figsize=(3.2 * per_strategy, 3.3 * len(names)),
                             squeeze=False)
    for row, name in enumerate(names):
        snaps = run.records[name].snapshots
        pick = np.unique(np.linspace(0, len(snaps) - 1, per_strategy).round().astype(int)) if snaps else []
        for col in range(per_strategy):
            ax = axes[row][col]
            if col >= len(pick):
                ax.axis("off")
                continue
            s = snaps[pick[col]]
            _panel(ax, run, s.state, s.positions, s.planned, None, f"{name}, iteration {s.iteration}")
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)


def write_gif(run, path: Path, width: int = 360) -> None:
    """An animated GIF of the maps (one frame per ``--frame-every`` iterations; strategies side
    by side), drawn with Pillow straight from the state arrays."""
    from PIL import Image

    names = list(run.records)
    frames_of = {n: run.records[n].frames for n in names}
    count = max((len(f) for f in frames_of.values()), default=0)
    if count == 0:
        return
    images = []
    for i in range(count):
        tiles = []
        for n in names:
            fr = frames_of[n][min(i, len(frames_of[n]) - 1)]
            img = (_image(fr.state)[::-1] * 255).astype(np.uint8)
            ny, nx = fr.state.shape
            res, (x0, y0) = run.truth.resolution, run.truth.origin
            for x, y in fr.positions[:, :2]:
                c, r = int((x - x0) / res), ny - 1 - int((y - y0) / res)
                img[max(0, r - 2):r + 3, max(0, c - 2):c + 3] = (214, 39, 40)
            tile = Image.fromarray(img)
            tile = tile.resize((width, max(1, int(width * ny / nx))), Image.NEAREST)
            tiles.append(tile)
        canvas = Image.new("RGB", (sum(t.width for t in tiles), max(t.height for t in tiles)), "white")
        x = 0
        for t in tiles:
            canvas.paste(t, (x, 0))
            x += t.width
        images.append(canvas.convert("P", palette=Image.ADAPTIVE, colors=64))
    images[0].save(path, save_all=True, append_images=images[1:], duration=80, loop=0, optimize=False)
