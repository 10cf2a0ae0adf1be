"""The plot of a `plan-trajectory` result: one figure of three panels (trajectories by class,
the same coloured by speed, and the anytime cost curves), written once.

Drawn with Pillow, as the classes plot (``topocli.plots.classes``, whose world drawing it
shares): importing matplotlib (about 1.2 s CPU) and rendering the three panels through it
(about 0.6 s) cost more than planning the four trajectories of Fig. 3.6. The picture keeps what
the matplotlib one had: the workspace with axis ticks in metres, the obstacles, each
reference point with its dotted ray, every trajectory in its class's colour with its junctions
and a legend of H, h and cost, the same trajectories coloured by speed (viridis, with a colour
bar), and each trajectory's anytime cost against QP evaluations (or SCIP nodes) on a log axis.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from topocli.plots.classes import TAB10, TAB20, _draw_rays, _draw_world, _font, _star, nice_ticks
from topocli.world.model import World

PANEL_PX = 420  # the longer side of each panel's plotting area, in pixels
MARGIN = (48, 30, 14, 42)  # left, top, right, bottom of each panel: tick labels, title
GAP = 36  # between panels (the speed panel's colour bar sits in it)
BAR_PX = (14, 34)  # colour bar width and its tick labels
#: matplotlib's viridis at 0, 1/16, ..., 1 (linear in between: within 5 levels of the original).
VIRIDIS = np.array([(68, 1, 84), (72, 24, 106), (71, 45, 123), (66, 64, 134), (59, 82, 139), (51, 99, 141),
                    (44, 114, 142), (38, 130, 142), (33, 145, 140), (31, 160, 136), (40, 174, 128),
                    (63, 188, 115), (94, 201, 98), (132, 212, 75), (173, 220, 48), (216, 226, 25),
                    (253, 231, 37)], dtype=float)


def panel_size(ws, longest: int) -> tuple[int, int]:  # noqa: ANN001 - a Workspace
    """Pixel width and height of a map panel whose longer side is ``longest`` pixels."""
    scale = longest / max(ws.width, ws.height)
    return max(1, round(ws.width * scale)), max(1, round(ws.height * scale))


def viridis(v: np.ndarray) -> np.ndarray:
    """RGB rows (uint8) of values in [0, 1] on the viridis colour map."""
    v = np.clip(np.asarray(v, dtype=float), 0.0, 1.0) * (len(VIRIDIS) - 1)
    i = np.minimum(v.astype(int), len(VIRIDIS) - 2)
    w = (v - i)[:, None]
    return np.rint((1 - w) * VIRIDIS[i] + w * VIRIDIS[i + 1]).astype(np.uint8)


class _Panel:
    """Data coordinates to pixels of one panel's plotting area (``xlog``: a log10 x axis)."""

    def __init__(self, left: float, top: float, w: int, h: int, xlim: tuple[float, float],
                 ylim: tuple[float, float], xlog: bool = False) -> None:
        self.left, self.top, self.w, self.h = left, top, w, h
        self.xlog = xlog
        self.x0, self.x1 = (math.log10(xlim[0]), math.log10(xlim[1])) if xlog else xlim
        self.y0, self.y1 = ylim
        self.sx = w / (self.x1 - self.x0)
        self.sy = h / (self.y1 - self.y0)

    def px(self, xy: np.ndarray) -> list[tuple[float, float]]:
        xy = np.asarray(xy, dtype=float).reshape(-1, 2)
        xs = np.log10(xy[:, 0]) if self.xlog else xy[:, 0]
        x = self.left + (xs - self.x0) * self.sx
        y = self.top + (self.y1 - xy[:, 1]) * self.sy
        return list(zip(x.tolist(), y.tolist()))


def _axes(draw, pn: _Panel, font, xlabel: str, ylabel: str | None, xticks: list[float],
          yticks: list[float], ylabels: bool = True, xlabels: bool = True) -> None:
    draw.rectangle((pn.left, pn.top, pn.left + pn.w, pn.top + pn.h), outline="black")
    for x in xticks:
        (px, py), = pn.px(np.array([[x, pn.y0]]))
        draw.line([(px, py), (px, py + 4)], fill="black")
        if xlabels:
            draw.text((px, py + 6), f"{x:g}", fill="black", font=font, anchor="mt")
    for y in yticks:
        (px, py), = pn.px(np.array([[10 ** pn.x0 if pn.xlog else pn.x0, y]]))
        draw.line([(px - 4, py), (px, py)], fill="black")
        if ylabels:
            draw.text((px - 6, py), f"{y:g}", fill="black", font=font, anchor="rm")
    draw.text((pn.left + pn.w / 2, pn.top + pn.h + 22), xlabel, fill="black", font=font, anchor="mt")
    if ylabel:
        draw.text((pn.left - 44, pn.top - 16), ylabel, fill="black", font=font, anchor="lm")


def _map_panel(img, draw, pn: _Panel, world: World, result, font, small, ylabels: bool) -> None:
    ws = world.workspace
    _draw_world(img, draw, pn, world)
    _draw_rays(draw, pn, world, result.reference_points, result.ray_direction, small)
    ticks = max(2, min(5, pn.w // 90))
    _axes(draw, pn, small, "x [m]", "y [m]" if ylabels else None, nice_ticks(ws.xmin, ws.xmax, ticks),
          nice_ticks(ws.ymin, ws.ymax, ticks), ylabels)


def _endpoints(draw, pn: _Panel, result) -> None:
    (sx, sy), (gx, gy) = pn.px(np.array([result.start, result.goal]))
    draw.ellipse((sx - 4, sy - 4, sx + 4, sy + 4), fill="#2ca02c", outline="black")
    draw.polygon(_star(gx, gy, 7), fill="#d62728", outline="black")


def _label(tr) -> str:  # noqa: ANN001
    return f"{tr.H} {tr.h_text}"


def plot_trajectories(world: World, result, path: Path) -> None:  # noqa: ANN001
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
    from PIL import Image, ImageDraw  # lazy: only when a plot is drawn

    ws = world.workspace
    w, h = panel_size(ws, PANEL_PX)
    ml, mt, mr, mb = MARGIN
    lefts = [ml, ml + w + mr + 8, 0]
    lefts[2] = lefts[1] + w + GAP + sum(BAR_PX) + ml
    aw = max(w, 300)
    width = lefts[2] + aw + mr
    height = mt + h + mb
    img = Image.new("RGB", (width, height), "white")
    draw = ImageDraw.Draw(img)
    font, small = _font(12), _font(10)
    box = ((ws.xmin, ws.xmax), (ws.ymin, ws.ymax))
    pc = _Panel(lefts[0], mt, w, h, *box)
    ps = _Panel(lefts[1], mt, w, h, *box)
    _map_panel(img, draw, pc, world, result, font, small, ylabels=True)
    _map_panel(img, draw, ps, world, result, font, small, ylabels=False)
    trs = result.trajectories
    palette = TAB10 if len(trs) <= 10 else TAB20
    samples = [np.asarray(tr.samples, dtype=float).reshape(-1, 7) for tr in trs]
    speeds = [np.hypot(S[:, 3], S[:, 4]) for S in samples]
    vmax = max((float(v.max()) for v in speeds if len(v)), default=1.0) or 1.0
    for i, (tr, S, v) in enumerate(zip(trs, samples, speeds)):
        colour = palette[i % len(palette)]
        draw.line(pc.px(S[:, 1:3]), fill=colour, width=2, joint="curve")
        for x, y in pc.px(np.asarray([sg.control_points[0] for sg in tr.segments[1:]]).reshape(-1, 2)):
            draw.ellipse((x - 2, y - 2, x + 2, y + 2), fill=colour)
        pts = ps.px(S[:, 1:3])
        rgb = viridis(0.5 * (v[:-1] + v[1:]) / vmax) if len(v) > 1 else np.zeros((0, 3), np.uint8)
        for a, b, c in zip(pts[:-1], pts[1:], map(tuple, rgb.tolist())):
            draw.line([a, b], fill=c, width=2)
    _endpoints(draw, pc, result)
    _endpoints(draw, ps, result)
    # legend in the class panel's upper left, on a white box
    if trs:
        labels = [f"{_label(tr)}: J={tr.cost:.3g}" for tr in trs]
        lw = 30 + max(draw.textlength(s, font=small) for s in labels)
        x, y = pc.left + 6, pc.top + 6
        draw.rectangle((x, y, x + lw, y + 14 * len(trs) + 4), fill="white", outline="#cccccc")
        for i, s in enumerate(labels):
            yy = y + 9 + 14 * i
            draw.line([(x + 4, yy), (x + 22, yy)], fill=palette[i % len(palette)], width=3)
            draw.text((x + 26, yy), s, fill="black", font=small, anchor="lm")
    # the speed panel's colour bar
    bx = ps.left + ps.w + 8
    bar = viridis(np.linspace(1.0, 0.0, h))[:, None, :].repeat(BAR_PX[0], axis=1)
    img.paste(Image.fromarray(np.ascontiguousarray(bar), "RGB"), (round(bx), mt))
    draw.rectangle((bx, mt, bx + BAR_PX[0], mt + h), outline="black")
    for t in nice_ticks(0.0, vmax, 4):
        yy = mt + h - t / vmax * h
        draw.line([(bx + BAR_PX[0], yy), (bx + BAR_PX[0] + 3, yy)], fill="black")
        draw.text((bx + BAR_PX[0] + 5, yy), f"{t:g}", fill="black", font=small, anchor="lm")
    title = (f"{result.world}: {result.method}, {len(trs)} trajectory(ies), r={result.order}, "
             f"t_f={result.tf:g}")
    draw.text((pc.left + pc.w / 2, 10), title, fill="black", font=font, anchor="mt")
    draw.text((ps.left + ps.w / 2, 10), "speed", fill="black", font=font, anchor="mt")
    _anytime_panel(draw, lefts[2], mt, aw, h, result, palette, font, small)
    img.save(path, format="PNG", compress_level=1)


def _anytime_panel(draw, left: float, top: float, w: int, h: int, result, palette, font, small) -> None:  # noqa: ANN001
    """Each trajectory's best cost so far against QP evaluations (SCIP nodes), log x axis."""
    lo = 1e-2 if result.method == "miqp" else 1.0
    curves = []
    for tr in result.trajectories:
        if tr.anytime:
            a = np.asarray(tr.anytime, dtype=float).reshape(-1, 2)
            curves.append((np.maximum(a[:, 0], lo), a[:, 1]))
        else:
            curves.append(None)
    xs = [c[0] for c in curves if c is not None]
    ys = [c[1] for c in curves if c is not None]
    xmax = max((float(x.max()) for x in xs), default=10.0)
    xlim = (lo, max(10 * lo, xmax * 1.15))
    ymin = min((float(y.min()) for y in ys), default=0.0)
    ymax = max((float(y.max()) for y in ys), default=1.0)
    pad = 0.05 * (ymax - ymin) or 0.05 * max(abs(ymax), 1.0)
    pn = _Panel(left, top, w, h, xlim, (ymin - pad, ymax + pad), xlog=True)
    decades = range(math.ceil(math.log10(xlim[0]) - 1e-9), math.floor(math.log10(xlim[1]) + 1e-9) + 1)
    xlabel = "SCIP branch-and-bound nodes" if result.method == "miqp" else "QP evaluations"
    _axes(draw, pn, small, xlabel, "cost J", [10.0 ** e for e in decades], nice_ticks(ymin - pad, ymax + pad, 5))
    for i, c in enumerate(curves):
        if c is None:
            continue
        x, y = c
        pts = pn.px(np.column_stack([np.repeat(x, 2)[1:], np.repeat(y, 2)[:-1]]))  # steps "post"
        colour = palette[i % len(palette)]
        draw.line(pts, fill=colour, width=2)
        (px, py), = pn.px(np.array([[x[-1], y[-1]]]))
        draw.ellipse((px - 3, py - 3, px + 3, py + 3), fill=colour)
    draw.text((pn.left + pn.w / 2, 10), f"anytime cost ({result.method})", fill="black", font=font, anchor="mt")
