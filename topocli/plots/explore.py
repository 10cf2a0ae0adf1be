"""Plots of `topocli explore`: final maps with traversed and planned paths (Fig. 4.4 style),
coverage curves, snapshots at planning cycles, and an animated GIF.

Drawn with Pillow, as the classes, plan-trajectory and separate plots (whose font, axis, tick,
title, legend and GIF helpers it uses): with matplotlib the three PNGs made a fig4_1b run 2.8 s
against 1.8 s with --no-plot (median of 5 on a shared machine; with Pillow 1.8 s). The pictures
keep what the matplotlib ones had: each map panel has the occupancy raster at the map's own
resolution (nearest-neighbour scaled; light yellow unknown, white free, black obstacle), the
true obstacles' outline in light grey, the traversed paths black, the planned paths purple, the
robots as dots in their colours, axis ticks in metres and a title; the coverage plot has every
strategy's curve with axes, ticks, labels, a light grid and a legend. The GIF keeps its width
per strategy (360 px), its frames (one per ``--frame-every`` iterations, strategies side by
side) and its 80 ms a frame.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from topocli.explore.occupancy import FREE, OBSTACLE, UNKNOWN
from topocli.plots.classes import TAB10, _font, _rgb, nice_ticks
from topocli.plots.separate import _legend, _line_sample, _text_up, _title
from topocli.plots.teams import _corner
from topocli.plots.trajectory import _axes, _Panel

# Fig. 4.4's colours: white known free, light yellow unknown, black obstacles.
_LUT = np.zeros((max(UNKNOWN, FREE, OBSTACLE) + 1, 3), dtype=np.uint8)
_LUT[UNKNOWN], _LUT[FREE], _LUT[OBSTACLE] = (255, 247, 191), (255, 255, 255), (0, 0, 0)
_ROBOT_COLOURS = ("#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd", "#8c564b", "#e377c2", "#17becf")
TRAVERSED, PLANNED = "#000000", "#8e44ad"
OUTLINE = "#bebebe"  # matplotlib drew the contour #999999 0.4 pt wide, anti-aliased: lighter than a pixel of it
GRID = (235, 235, 235)  # matplotlib's grid (#b0b0b0) at alpha 0.3 over white
FINAL_PX, SNAPSHOT_PX = 480, 230  # the longer side of a map panel's plotting area, in pixels
MARGIN = (46, 26, 14, 26)  # left (tick labels), top (title), right, bottom (tick labels)


def _image(state: np.ndarray) -> np.ndarray:
    """RGB (uint8) of an occupancy state array, rows as stored (bottom row first)."""
    return _LUT[np.asarray(state, dtype=np.intp)]


def _extent(run: Any) -> tuple[float, float, float, float]:
    t = run.truth
    ny, nx = t.blocked.shape
    return (t.origin[0], t.origin[0] + nx * t.resolution, t.origin[1], t.origin[1] + ny * t.resolution)


def _results(run: Any) -> dict:
    return getattr(run.result, "strategies", None) or {run.result.strategy: run.result}


def _map_size(run: Any, longer: int) -> tuple[int, int]:
    x0, x1, y0, y1 = _extent(run)
    s = longer / max(x1 - x0, y1 - y0)
    return max(1, round((x1 - x0) * s)), max(1, round((y1 - y0) * s))


def _outline(blocked: np.ndarray, size: tuple[int, int]) -> np.ndarray:
    """Pixels (rows top first) of the picture ``size`` on the edge of the true obstacles: the
    matplotlib plot's 0.5 contour of ``truth.blocked``, one pixel wide."""
    from PIL import Image

    b = np.asarray(Image.fromarray(np.ascontiguousarray(blocked[::-1]).astype(np.uint8) * 255, "L")
                   .resize(size, Image.NEAREST)) > 0
    edge = np.zeros_like(b)
    edge[:, 1:] |= b[:, 1:] != b[:, :-1]
    edge[1:, :] |= b[1:, :] != b[:-1, :]
    return edge


class _MapPanels:
    """The map panels of one picture: their size, and what every panel shares (the true
    obstacles' outline) computed once."""

    def __init__(self, run: Any, longer: int, ticks: int) -> None:
        self.run = run
        self.w, self.h = _map_size(run, longer)
        self.edge = _outline(run.truth.blocked, (self.w, self.h))
        self.ticks = ticks  # nice_ticks' target per axis
        self.small = _font(10)

    def draw(self, img: Any, left: int, top: int, state: np.ndarray, positions: np.ndarray, planned: list,
             poses: np.ndarray | None, title: str, font: Any) -> None:
        """One panel with its plotting area's upper left at ``(left, top)``."""
        from PIL import Image, ImageDraw

        x0, x1, y0, y1 = _extent(self.run)
        pn = _Panel(left, top, self.w, self.h, (x0, x1), (y0, y1))
        rgb = _image(state)[::-1]
        raster = np.array(Image.fromarray(np.ascontiguousarray(rgb), "RGB").resize((self.w, self.h), Image.NEAREST))
        raster[self.edge] = _rgb(OUTLINE)
        img.paste(Image.fromarray(raster, "RGB"), (left, top))
        draw = ImageDraw.Draw(img)
        if poses is not None:
            for r in range(poses.shape[1]):
                if len(poses) > 1:
                    draw.line(pn.px(poses[:, r, :2]), fill=TRAVERSED, width=1)
        for path in planned:
            p = np.asarray(path)
            if len(p) > 1:
                draw.line(pn.px(p[:, :2]), fill=PLANNED, width=2, joint="curve")
        for r, (x, y) in enumerate(pn.px(np.asarray(positions)[:, :2])):
            draw.ellipse((x - 3, y - 3, x + 3, y + 3), fill=_ROBOT_COLOURS[r % len(_ROBOT_COLOURS)], outline="black")
        _axes(draw, pn, self.small, "", None, nice_ticks(x0, x1, self.ticks), nice_ticks(y0, y1, self.ticks))
        _title(draw, pn, title, font, img.width, y=top - MARGIN[1] + 7)


def plot_final(run: Any, path: Path) -> None:
    """One panel per strategy: the explored map, traversed paths (black), last planned paths
    (purple), final robot positions.

    Parameters
    ----------
    run
        The exploration run (its ``truth``, ``records`` and ``result``).
    path
        PNG file to write.
    """
    from PIL import Image

    panels = _MapPanels(run, FINAL_PX, 8)
    names = list(run.records)
    cell_w, cell_h = MARGIN[0] + panels.w + MARGIN[2], MARGIN[1] + panels.h + MARGIN[3]
    img = Image.new("RGB", (cell_w * len(names), cell_h), "white")
    font = _font(12)
    results = _results(run)
    for k, name in enumerate(names):
        rec, res = run.records[name], results[name]
        panels.draw(img, k * cell_w + MARGIN[0], MARGIN[1], rec.state, rec.poses[-1], rec.planned, rec.poses,
                    f"{name}: {res.status}, {res.iterations} iterations, {100 * res.coverage[-1][1]:.1f} % known",
                    font)
    img.save(path, format="PNG", compress_level=1)


def plot_coverage(run: Any, path: Path) -> None:
    """Known fraction of the reachable cells against iterations, every strategy in one plot.

    Parameters
    ----------
    run
        The exploration run.
    path
        PNG file to write.
    """
    from PIL import Image, ImageDraw

    results = _results(run)
    curves = {name: np.asarray(res.coverage, dtype=float).reshape(-1, 2) * (1.0, 100.0)
              for name, res in results.items()}
    pts = np.vstack(list(curves.values()))
    xlo, xhi = float(pts[:, 0].min()), float(pts[:, 0].max())
    ylo, yhi = float(pts[:, 1].min()), float(pts[:, 1].max())
    # matplotlib's 5 % margins
    dx, dy = (xhi - xlo) * 0.05 or 0.5, (yhi - ylo) * 0.05 or 0.5
    left, top, w, h = 70, 14, 570, 330
    img = Image.new("RGB", (left + w + 20, top + h + 44), "white")
    draw = ImageDraw.Draw(img)
    pn = _Panel(left, top, w, h, (xlo - dx, xhi + dx), (ylo - dy, yhi + dy))
    small = _font(12)
    xt = nice_ticks(xlo - dx, xhi + dx, 10)
    yt = nice_ticks(ylo - dy, yhi + dy, 10)
    for x in xt:
        (px, _), = pn.px(np.array([[x, pn.y0]]))
        draw.line([(px, top), (px, top + h)], fill=GRID)
    for y in yt:
        (_, py), = pn.px(np.array([[pn.x0, y]]))
        draw.line([(left, py), (left + w, py)], fill=GRID)
    entries = []
    for i, (name, cov) in enumerate(curves.items()):
        colour = TAB10[i % len(TAB10)]
        if len(cov) > 1:
            draw.line(pn.px(cov), fill=colour, width=2, joint="curve")
        else:
            (px, py), = pn.px(cov)
            draw.ellipse((px - 2, py - 2, px + 2, py + 2), fill=colour)
        entries.append((_line_sample(colour, 2), f"{name} ({results[name].iterations} it.)"))
    _axes(draw, pn, small, "iteration", None, xt, yt)
    _text_up(img, (16, top + h / 2), "reachable cells known [%]", small)
    lw = 34 + max(draw.textlength(text, font=small) for _, text in entries)
    _legend(img, draw, *_corner(img, pn, lw, 14 * len(entries) + 6), entries, small)
    img.save(path, format="PNG", compress_level=1)


def plot_snapshots(run: Any, path: Path, per_strategy: int = 4) -> None:
    """The map, robots and planned paths at a few planning cycles of each strategy.

    Parameters
    ----------
    run
        The exploration run.
    path
        PNG file to write.
    per_strategy
        Snapshots per strategy (one row each), evenly spread over the recorded planning cycles.
    """
    from PIL import Image

    panels = _MapPanels(run, SNAPSHOT_PX, 6)
    names = list(run.records)
    cell_w, cell_h = MARGIN[0] + panels.w + MARGIN[2], MARGIN[1] + panels.h + MARGIN[3]
    img = Image.new("RGB", (cell_w * per_strategy, cell_h * len(names)), "white")
    font = _font(12)
    for row, name in enumerate(names):
        snaps = run.records[name].snapshots
        pick = np.unique(np.linspace(0, len(snaps) - 1, per_strategy).round().astype(int)) if snaps else []
        for col in range(min(per_strategy, len(pick))):
            s = snaps[pick[col]]
            panels.draw(img, col * cell_w + MARGIN[0], row * cell_h + MARGIN[1], s.state, s.positions, s.planned,
                        None, f"{name}, iteration {s.iteration}", font)
    img.save(path, format="PNG", compress_level=1)


def write_gif(run: Any, path: Path, width: int = 360) -> None:
    """An animated GIF of the maps (one frame per ``--frame-every`` iterations; strategies side
    by side), drawn straight from the state arrays.

    Parameters
    ----------
    run
        The exploration run (its records' ``frames``).
    path
        GIF file to write (nothing is written when no strategy recorded a frame).
    width
        Width of each strategy's tile, in pixels.
    """
    from PIL import Image

    from topocli.plots.teams import write_gif as write_frames

    names = list(run.records)
    frames_of = {n: run.records[n].frames for n in names}
    count = max((len(f) for f in frames_of.values()), default=0)
    if count == 0:
        return
    res, (x0, y0) = run.truth.resolution, run.truth.origin
    images = []
    for i in range(count):
        tiles = []
        for n in names:
            if not frames_of[n]:
                continue
            fr = frames_of[n][min(i, len(frames_of[n]) - 1)]
            img = _image(fr.state)[::-1].copy()
            ny, nx = fr.state.shape
            for x, y in fr.positions[:, :2]:
                c, r = int((x - x0) / res), ny - 1 - int((y - y0) / res)
                img[max(0, r - 2):r + 3, max(0, c - 2):c + 3] = (214, 39, 40)
            tiles.append(Image.fromarray(img, "RGB").resize((width, max(1, int(width * ny / nx))), Image.NEAREST))
        canvas = Image.new("RGB", (sum(t.width for t in tiles), max(t.height for t in tiles)), "white")
        x = 0
        for t in tiles:
            canvas.paste(t, (x, 0))
            x += t.width
        images.append(canvas)
    # every frame's colours come from the same five (unknown, free, obstacle, robot, white)
    write_frames(images, path, fps=12.5, sample_every=max(1, len(images) // 8))
