"""Plot of a `separate` result: objects in their colours, reference rays, the initial cable, both
robot paths and the tightened final cable; a second panel with the states expanded per cell
(joint / decoupled) or the class pairs tried (sequential).

Drawn with Pillow, as the classes and plan-trajectory plots (whose world, ray, axis, font and
viridis helpers it uses): with matplotlib the plot cost about 0.8 s of a 1.8 s `separate` run
(grid100, decoupled), 0.6 s of it the import and 0.2-0.3 s ``tight_layout``. The picture keeps
what the matplotlib one had: the left panel with the objects filled by colour, each reference
point with its dotted ray and label, the initial cable, both robot paths with their start
(circle) and end (square) markers, the tight final cable dashed, a legend and a title with
status, cost, enclosed colour and verification; the right panel with the states expanded per
cell as a log-scaled viridis raster under the objects, with a colour bar, or for the
sequential planner the class pairs tried (grey: lower bounds at the queue head; red: both
costs exact) with axis labels and a legend.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np

from topocli.plots.classes import TAB10, _draw_rays, _draw_world, _font, _rgb, nice_ticks
from topocli.plots.trajectory import _axes, _Panel, panel_size, viridis
from topocli.separate.models import SeparateResult
from topocli.world.model import World

PANEL_PX = 540  # the longer side of each panel's plotting area, in pixels
MARGIN = (62, 30, 16, 44)  # left (y label, tick labels), top (title), right, bottom (ticks, x label)
GAP = 70  # between the panels: the right panel's y tick labels and label
BAR = (12, 14, 84)  # colour bar: gap to the raster, width, room for tick labels and label
ROBOT_COLOURS = (TAB10[2], "#e6b800")  # green, gold: the matplotlib plot's colours
INITIAL_CABLE = "#444444"
GREY, RED = "#999999", TAB10[3]


def _text_up(img: Any, xy: tuple[float, float], text: str, font: Any, fill: str = "black") -> None:
    """``text`` rotated 90 degrees anticlockwise (read bottom to top), centred on ``xy``."""
    from PIL import Image, ImageDraw

    box = ImageDraw.Draw(img).textbbox((0, 0), text, font=font)
    mask = Image.new("L", (box[2] + 2, box[3] + 2), 0)
    ImageDraw.Draw(mask).text((1, 1), text, fill=255, font=font)
    mask = mask.rotate(90, expand=True)
    img.paste(_rgb(fill) if fill.startswith("#") else fill,
              (round(xy[0] - mask.width / 2), round(xy[1] - mask.height / 2)), mask)


def _dashed(draw: Any, pts: list[tuple[float, float]], colour: str, width: int = 2, dash: float = 7.0,
            gap: float = 4.0) -> None:
    """A dashed polyline whose dash pattern runs on across vertices (a tightened cable is many
    short segments, each shorter than one dash)."""
    on, left = True, dash  # drawing a dash or a gap, and the pixels left of it
    run: list[tuple[float, float]] = [pts[0]] if pts else []
    for a, b in zip(pts[:-1], pts[1:]):
        seg = math.dist(a, b)
        t = 0.0
        while seg - t > left:
            t += left
            p = (a[0] + t / seg * (b[0] - a[0]), a[1] + t / seg * (b[1] - a[1]))
            if on:
                draw.line([*run, p], fill=colour, width=width, joint="curve")
            run = [p]
            on, left = not on, gap if on else dash
        left -= seg - t
        if on:
            run.append(b)
        else:
            run = [b]
    if on and len(run) > 1:
        draw.line(run, fill=colour, width=width, joint="curve")


def _start_marker(draw: Any, x: float, y: float, colour: str, r: float = 5.0) -> None:
    draw.ellipse((x - r, y - r, x + r, y + r), fill=colour, outline="black")


def _end_marker(draw: Any, x: float, y: float, colour: str, r: float = 4.5) -> None:
    draw.rectangle((x - r, y - r, x + r, y + r), fill=colour, outline="black")


def _legend(img: Any, draw: Any, x: float, y: float, entries: list[tuple[Any, str]], font: Any) -> None:
    """A legend box at ``(x, y)`` (upper left): each entry is a sample drawer ``f(draw, x, y)``
    (the sample's left end and middle) and its text; the box is white at 85 % over the plot."""
    from PIL import Image

    row = 14
    w = 34 + max(draw.textlength(text, font=font) for _, text in entries)
    box = tuple(round(v) for v in (x, y, x + w, y + row * len(entries) + 6))
    region = img.crop(box)
    img.paste(Image.blend(region, Image.new("RGB", region.size, "white"), 0.85), box[:2])
    draw.rectangle(box, outline="#cccccc")
    for i, (sample, text) in enumerate(entries):
        yy = y + 10 + row * i
        sample(draw, x + 5, yy)
        draw.text((x + 30, yy), text, fill="black", font=font, anchor="lm")


def _line_sample(colour: str, width: int) -> Any:
    return lambda draw, x, y: draw.line([(x, y), (x + 20, y)], fill=colour, width=width)


def _map_panel(img: Any, draw: Any, pn: _Panel, world: World, font: Any) -> None:
    """The panel's box with ticks and labels in metres (the world is drawn by the caller)."""
    ws = world.workspace
    _axes(draw, pn, font, "x [m]", None, nice_ticks(ws.xmin, ws.xmax, max(2, min(6, pn.w // 80))),
          nice_ticks(ws.ymin, ws.ymax, max(2, min(6, pn.h // 80))))
    _text_up(img, (pn.left - 48, pn.top + pn.h / 2), "y [m]", font)


def _plan_panel(img: Any, draw: Any, pn: _Panel, result: SeparateResult, world: World, font: Any,
                small: Any) -> None:
    """The world, the initial cable, both robot paths and the tight final cable, with a legend."""
    _draw_world(img, draw, pn, world)
    _draw_rays(draw, pn, world, [r.point for r in result.reference_points], result.ray_direction, small)
    entries: list[tuple[Any, str]] = []
    if len(result.initial_cable) > 1:
        draw.line(pn.px(np.asarray(result.initial_cable)), fill=INITIAL_CABLE, width=3, joint="curve")
        entries.append((_line_sample(INITIAL_CABLE, 3), "initial cable"))
    for rp, colour in zip(result.robots, ROBOT_COLOURS):
        pts = pn.px(np.asarray(rp.path))
        if len(pts) > 1:
            draw.line(pts, fill=colour, width=2, joint="curve")
        if pts:
            _start_marker(draw, *pts[0], colour)
            _end_marker(draw, *pts[-1], colour)
        entries.append((_line_sample(colour, 2), f"{rp.id}: {rp.cost:.2f} to {rp.goal_edge}  h={rp.h_text[:30]}"))
    if result.cable is not None:
        _dashed(draw, pn.px(np.asarray(result.cable.polyline)), "black")
        entries.append((lambda d, x, y: _dashed(d, [(x, y), (x + 20, y)], "black"),
                        f"final cable (tight, {result.cable.length:.2f})  H+arc={result.cable.H_closed}"))
    _map_panel(img, draw, pn, world, small)
    if entries:
        _legend(img, draw, pn.left + 6, pn.top + 6, entries, small)


def _cell_totals(result: SeparateResult) -> np.ndarray | None:
    """States expanded per cell, summed over the searches ((ny, nx), row 0 at the bottom), or
    None when the planner kept no counts."""
    counts = result._cell_counts
    if result.planner == "sequential" or not counts or result._grid_shape is None:
        return None
    ny, nx = result._grid_shape
    total = np.zeros(ny * nx)
    for c in counts:
        if c is not None:
            total += np.asarray(c, float)
    return total.reshape(ny, nx)


def _expanded_panel(img: Any, draw: Any, pn: _Panel, total: np.ndarray, result: SeparateResult, world: World,
                    font: Any, small: Any) -> None:
    """States expanded per cell on a log scale (viridis; cells never expanded stay white), the
    objects over them and a colour bar."""
    from PIL import Image

    vmax = max(2.0, float(total.max()))
    flat = total[::-1].ravel()  # image rows run top down
    rgb = np.full((flat.size, 3), 255, np.uint8)
    seen = flat > 0
    rgb[seen] = viridis(np.log(np.maximum(flat[seen], 1.0)) / math.log(vmax))
    heat = Image.fromarray(rgb.reshape(*total.shape, 3), "RGB").resize((pn.w, pn.h), Image.NEAREST)
    img.paste(heat, (round(pn.left), round(pn.top)))
    _draw_world(img, draw, pn, world)
    _map_panel(img, draw, pn, world, small)
    # the colour bar, log scale from 1 to vmax
    bx, bw = pn.left + pn.w + BAR[0], BAR[1]
    bar = viridis(np.linspace(1.0, 0.0, pn.h))[:, None, :].repeat(bw, axis=1)
    img.paste(Image.fromarray(np.ascontiguousarray(bar), "RGB"), (round(bx), round(pn.top)))
    draw.rectangle((bx, pn.top, bx + bw, pn.top + pn.h), outline="black")
    top = math.log10(vmax)
    decades = list(range(0, math.floor(top + 1e-9) + 1))
    labelled = {10 ** k for k in decades}
    if len(decades) < 2:  # less than a decade: label 2 and 5 as well
        labelled |= {m for m in (2, 5) if m <= vmax}
    label_w = 0.0
    for k in decades:
        for m in range(1, 10):
            v = m * 10 ** k
            if v > vmax:
                break
            yy = pn.top + pn.h - math.log10(v) / top * pn.h
            major = v in labelled
            draw.line([(bx + bw, yy), (bx + bw + (4 if major else 2), yy)], fill="black")
            if major:
                text = f"{v:,}"
                draw.text((bx + bw + 6, yy), text, fill="black", font=small, anchor="lm")
                label_w = max(label_w, draw.textlength(text, font=small))
    _text_up(img, (bx + bw + 6 + label_w + 12, pn.top + pn.h / 2), "states expanded per cell", font)
    names = ", ".join(f"{s.name}: {s.expanded:,}" for s in result.stats.searches)
    _title(draw, pn, f"expanded states ({names})", font, img.width)


def _padded(lo: float, hi: float) -> tuple[float, float]:
    """matplotlib's default data limits: 5 % of the span either side (a point: a unit-ish span)."""
    pad = 0.05 * (hi - lo) or 0.05 * max(abs(hi), 1.0)
    return lo - pad, hi + pad


def _pairs_panel(img: Any, draw: Any, pn_box: tuple[float, float, int, int], result: SeparateResult, font: Any,
                 small: Any) -> None:
    """The class pairs tried: each pair's bounds when it was at the queue head (grey), and the
    pairs whose two costs were exact (red, the accepted one among them)."""
    tried = result.stats.pairs_tried
    left, top, w, h = pn_box
    if tried:
        b = np.array([[t.bound1, t.bound2] for t in tried], dtype=float)
        exact = np.array([t.exact1 and t.exact2 for t in tried])
        pn = _Panel(left, top, w, h, _padded(float(b[:, 0].min()), float(b[:, 0].max())),
                    _padded(float(b[:, 1].min()), float(b[:, 1].max())))
    else:
        b, exact = np.zeros((0, 2)), np.zeros(0, bool)
        pn = _Panel(left, top, w, h, (0.0, 1.0), (0.0, 1.0))
    yticks = nice_ticks(pn.y0, pn.y1, max(2, min(8, h // 60)))
    _axes(draw, pn, small, "robot 1 class cost", None, nice_ticks(pn.x0, pn.x1, max(2, min(9, w // 60))), yticks)
    label_w = max((draw.textlength(f"{y:g}", font=small) for y in yticks), default=0.0)
    for (x, y) in pn.px(b[~exact]):
        draw.ellipse((x - 3, y - 3, x + 3, y + 3), fill=GREY)
    for (x, y) in pn.px(b[exact]):  # over the grey ones
        draw.ellipse((x - 4.5, y - 4.5, x + 4.5, y + 4.5), fill=RED)
    if tried:
        _text_up(img, (pn.left - 6 - label_w - 12, pn.top + pn.h / 2), "robot 2 class cost", small)
        entries = [(lambda d, x, y: d.ellipse((x + 7, y - 3, x + 13, y + 3), fill=GREY),
                    "pair at the queue head (current lower bounds)"),
                   (lambda d, x, y: d.ellipse((x + 5.5, y - 4.5, x + 14.5, y + 4.5), fill=RED),
                    "both costs exact (the accepted pair)")]
        lw = 34 + max(draw.textlength(t, font=small) for _, t in entries)
        lh = 14 * len(entries) + 6
        pts = np.asarray(pn.px(b))
        corners = [(pn.left + pn.w - 6 - lw, pn.top + 6), (pn.left + 6, pn.top + 6),
                   (pn.left + 6, pn.top + pn.h - 6 - lh), (pn.left + pn.w - 6 - lw, pn.top + pn.h - 6 - lh)]

        def covered(c: tuple[float, float]) -> int:
            inside = ((pts[:, 0] >= c[0] - 4) & (pts[:, 0] <= c[0] + lw + 4)
                      & (pts[:, 1] >= c[1] - 4) & (pts[:, 1] <= c[1] + lh + 4))
            return int(inside.sum())

        # matplotlib's loc="best" among the four corners: the first that hides the fewest points
        _legend(img, draw, *min(corners, key=covered), entries, small)
    _title(draw, pn, f"class pairs tried: {len(tried)}; class searches: {len(result.stats.searches)}", font,
           img.width)


def _title(draw: Any, pn: _Panel, text: str, font: Any, width: int, y: float = 10) -> None:
    """``text`` centred over the panel (its top at ``y``), kept inside the image."""
    half = draw.textlength(text, font=font) / 2
    x = min(max(pn.left + pn.w / 2, half + 4), width - half - 4)
    draw.text((x, y), text, fill="black", font=font, anchor="mt")


def plot_separate(result: SeparateResult, world: World, path: Path) -> None:
    """Render ``result`` over ``world`` to a PNG at ``path``: the plan (left) and the search
    (right: states expanded per cell, or the class pairs tried by the sequential planner).

    Parameters
    ----------
    result
        A SeparateResult, with its private per-cell counts when the planner kept them.
    world
        The World it was planned in (vector objects).
    path
        PNG file to write.
    """
    from PIL import Image, ImageDraw  # lazy: only when a plot is drawn

    ws = world.workspace
    w, h = panel_size(ws, PANEL_PX)
    ml, mt, mr, mb = MARGIN
    total = _cell_totals(result)
    right = ml + w + GAP
    if total is not None:
        width = right + w + sum(BAR) + mr
    else:
        width = right + w + mr
    img = Image.new("RGB", (width, mt + h + mb), "white")
    draw = ImageDraw.Draw(img)
    font, small = _font(12), _font(10)
    box = ((ws.xmin, ws.xmax), (ws.ymin, ws.ymax))
    pn = _Panel(ml, mt, w, h, *box)
    _plan_panel(img, draw, pn, result, world, font, small)
    ver = "verified" if result.verification.passed else "VERIFICATION FAILED"
    cost = f"{result.cost:.3f}" if result.cost is not None else "-"
    _title(draw, pn, f"{result.world}: {result.planner} ({result.cost_order}) {result.status}, cost {cost}, "
           f"encloses {result.enclosed_colour or '-'} ({ver})", font, width)
    if total is not None:
        _expanded_panel(img, draw, _Panel(right, mt, w, h, *box), total, result, world, font, small)
    else:
        _pairs_panel(img, draw, (right, mt, w, h), result, font, small)
    img.save(path, format="PNG", compress_level=1)
