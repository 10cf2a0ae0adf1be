"""Plots of a `separate --simulate` run in the style of thesis Fig. 6.17: snapshots with the cable
(gray), the robots (black dots), the planned paths in force at that moment (green), the robots'
footprints so far (magenta) and the floating disks in their colours; and an animated GIF.

Drawn with Pillow, as the classes, plan-trajectory, separate and --teams plots (whose font,
panel, title and GIF helpers it uses): with matplotlib the snapshots were about 1.2 s of a 3.3 s
run (fig6_17) and the animation, redrawn from scratch for each of its 150 frames, another 8 s.
The pictures keep what the matplotlib ones had: each panel the workspace's box without ticks,
the plans in force, the footprints, the disks (85 % opaque, over the lines), the cable, the
robots at its ends and a title (letter, time, "re-plan" at a re-plan), the snapshots under one
title; the GIF at most 150 frames at 10 frames a second, 600 pixels wide. In the GIF the
plans and the footprints so far are kept on one picture (redrawn at a re-plan, else only the
footprints' new pieces added) that each frame copies before drawing the disks and the cable.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from topocli.plots.classes import KIND_COLOURS, TAB10, _font, _rgb
from topocli.plots.separate import _title
from topocli.plots.teams import write_gif
from topocli.plots.trajectory import _Panel
from topocli.world.model import World

PLAN, FOOTPRINT, CABLE = TAB10[2], TAB10[6], TAB10[7]  # green, magenta, grey: the matplotlib plot's
DISK_ALPHA = 0.85
PANEL_PX = 440  # the longer side of a snapshot's map, in pixels (the matplotlib panels' size)
COLS = 3
GAP = 16  # around and between the snapshots
TITLE_PX, PANEL_TITLE_PX = 34, 20  # the picture's title row, each panel's
GIF_WIDTH = 600  # the matplotlib GIF's: 6 inches at 100 dpi


@dataclass(frozen=True)
class _Style:
    """Stroke widths (pixels) and the robots' dot radius: matplotlib's points at the picture's dpi."""

    plan: int
    footprint: int
    cable: int
    dot: float


PNG_STYLE = _Style(plan=2, footprint=2, cable=3, dot=4.0)  # 110 dpi
GIF_STYLE = _Style(plan=2, footprint=2, cable=3, dot=3.5)  # 100 dpi


def _plan_index(tr: dict[str, np.ndarray], t: float) -> int:
    """The index of the plan in force at time ``t`` (the last one made at or before it)."""
    return max(0, int(np.searchsorted(tr["path_times"], t, side="right")) - 1)


def _plans_at(tr: dict[str, np.ndarray], t: float) -> list[np.ndarray]:
    """The two planned paths in force at time ``t``."""
    pts, offs = tr["path_points"], tr["path_offsets"]
    k = _plan_index(tr, t)
    return [pts[offs[2 * k + r]:offs[2 * k + r + 1]] for r in range(2)]


def _map_panel(world: World, w: int, h: int) -> _Panel:
    """World coordinates to the pixels of a ``w`` x ``h`` map image (its own origin)."""
    ws = world.workspace
    return _Panel(0, 0, w, h, (ws.xmin, ws.xmax), (ws.ymin, ws.ymax))


def _line(draw: Any, pn: _Panel, xy: np.ndarray, colour: str, width: int) -> None:
    if len(xy) > 1:
        draw.line(pn.px(xy), fill=colour, width=width, joint="curve" if width > 2 else None)


def _lines(img: Any, pn: _Panel, tr: dict[str, np.ndarray], i: int, style: _Style, start: int = 0,
           plans: bool = True) -> None:
    """What stays put once drawn until the next re-plan: the plans in force at frame ``i`` (if
    ``plans``) and the robots' footprints from frame ``start`` to ``i``."""
    from PIL import ImageDraw

    draw = ImageDraw.Draw(img)
    if plans:
        for p in _plans_at(tr, float(tr["t"][i])):
            _line(draw, pn, np.asarray(p), PLAN, style.plan)
    rob = tr["robots"][start:i + 1]
    for r in range(2):
        _line(draw, pn, rob[:, r], FOOTPRINT, style.footprint)


def _moving(img: Any, pn: _Panel, tr: dict[str, np.ndarray], i: int, style: _Style) -> None:
    """What moves: the disks at frame ``i`` (85 % opaque, over the lines), the cable and the robots."""
    from PIL import ImageDraw

    draw = ImageDraw.Draw(img, "RGBA")
    alpha = round(255 * DISK_ALPHA)
    for (x, y), rad, kind in zip(pn.px(tr["objects"][i]), tr["radii"], tr["object_kinds"]):
        r = float(rad) * pn.sx
        draw.ellipse((x - r, y - r, x + r, y + r), fill=(*_rgb(KIND_COLOURS.get(str(kind), CABLE)), alpha))
    joints = np.asarray(tr["joints"][i])
    _line(draw, pn, joints, CABLE, style.cable)
    d = style.dot
    for x, y in pn.px(joints[[0, -1]]):
        draw.ellipse((x - d, y - d, x + d, y + d), fill="black")


def _snapshot(world: World, tr: dict[str, np.ndarray], i: int, w: int, h: int, style: _Style) -> Any:
    """Frame ``i`` as a ``w`` x ``h`` map image (the strokes clipped at the workspace's edge)."""
    from PIL import Image

    img = Image.new("RGB", (w, h), "white")
    pn = _map_panel(world, w, h)
    _lines(img, pn, tr, i, style)
    _moving(img, pn, tr, i, style)
    return img


def _map_size(world: World, longer: int) -> tuple[int, int]:
    ws = world.workspace
    scale = longer / max(ws.width, ws.height)
    return max(1, round(ws.width * scale)), max(1, round(ws.height * scale))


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
    """Snapshots of the run (Fig. 6.17 style), three to a row, to a PNG.

    Parameters
    ----------
    world
        The World simulated (its workspace).
    tr
        The trajectory (``trajectory.npz``'s arrays: ``t``, ``joints``, ``robots``, ``objects``,
        ``radii``, ``object_kinds``, ``path_times``, ``path_points``, ``path_offsets``).
    replan_times
        The re-plans' times (s): each gets a panel while the budget of six lasts.
    title
        The picture's title.
    path
        PNG file to write.
    """
    from PIL import Image, ImageDraw  # lazy: only when a plot is drawn

    frames = snapshot_frames(tr, replan_times)
    rows = (len(frames) + COLS - 1) // COLS
    w, h = _map_size(world, PANEL_PX)
    cell_w, cell_h = w + GAP, PANEL_TITLE_PX + h + GAP
    img = Image.new("RGB", (GAP + COLS * cell_w, TITLE_PX + rows * cell_h), "white")
    draw = ImageDraw.Draw(img)
    font, small = _font(14), _font(12)
    marks = set(int(np.searchsorted(tr["t"], rt)) for rt in replan_times)
    for k, (i, letter) in enumerate(zip(frames, "abcdefghijkl")):
        left = GAP + (k % COLS) * cell_w
        top = TITLE_PX + (k // COLS) * cell_h + PANEL_TITLE_PX
        img.paste(_snapshot(world, tr, i, w, h, PNG_STYLE), (left, top))
        draw.rectangle((left, top, left + w, top + h), outline="black")
        tag = " (re-plan)" if i in marks else ""
        _title(draw, _Panel(left, top, w, h, (0, 1), (0, 1)), f"({letter}) t = {tr['t'][i]:.1f} s{tag}", small,
               img.width, y=top - PANEL_TITLE_PX + 4)
    draw.text((img.width / 2, 10), title, fill="black", font=font, anchor="mt")
    img.save(path, format="PNG", compress_level=1)


def animate_simulation(world: World, tr: dict[str, np.ndarray], path: Path, max_frames: int = 150,
                       fps: int = 10) -> None:
    """An animated GIF of the run, at most ``max_frames`` frames evenly spread over it.

    Parameters
    ----------
    world
        The World simulated (its workspace).
    tr
        The trajectory, as for :func:`plot_simulation`.
    path
        GIF file to write.
    max_frames
        Most frames in the GIF (every simulation frame if there are fewer).
    fps
        Frames per second.
    """
    from PIL import Image, ImageDraw  # lazy: only when a plot is drawn

    n = len(tr["t"])
    idx = np.unique(np.linspace(0, n - 1, min(n, max_frames)).round().astype(int))
    ws = world.workspace
    size = (GIF_WIDTH, round(max(3.0, 6 * ws.height / ws.width) * 100))  # the matplotlib GIF's size
    top, bottom, side = 26, 8, 8  # the title above the map
    scale = min((size[0] - 2 * side) / ws.width, (size[1] - top - bottom) / ws.height)
    w, h = max(1, round(ws.width * scale)), max(1, round(ws.height * scale))
    left = (size[0] - w) // 2
    box = _Panel(left, top, w, h, (0, 1), (0, 1))
    pn = _map_panel(world, w, h)
    base = Image.new("RGB", size, "white")
    ImageDraw.Draw(base).rectangle((left, top, left + w, top + h), outline="black")
    font = _font(12)
    lines, plan, last = None, -1, 0
    frames = []
    for i in map(int, idx):
        k = _plan_index(tr, float(tr["t"][i]))
        if k != plan:  # a re-plan (or the first frame): the new plans, then every footprint so far
            lines = Image.new("RGB", (w, h), "white")
            _lines(lines, pn, tr, i, GIF_STYLE)
            plan = k
        else:  # only the footprints' pieces since the last frame
            _lines(lines, pn, tr, i, GIF_STYLE, start=last, plans=False)
        last = i
        snap = lines.copy()
        _moving(snap, pn, tr, i, GIF_STYLE)
        frame = base.copy()
        frame.paste(snap.crop((1, 1, w, h)), (left + 1, top + 1))  # inside the box
        draw = ImageDraw.Draw(frame)
        _title(draw, box, f"t = {tr['t'][i]:.1f} s", font, size[0], y=7)
        frames.append(frame)
    # every 5th frame has all the colours there are (a hundred or so)
    write_gif(frames, path, fps, sample_every=5)
