"""Plot of a `classes` result: the world, its rays and every class's path in its own colour.

Drawn with Pillow, not matplotlib: the plot is part of every `classes` run, and importing
matplotlib (about 1.2 s CPU) and rendering through it (0.7-1.7 s, a third of it PNG
encoding) cost more than the search. The picture has what the matplotlib one had: the
workspace with axis ticks in metres, a grid map's raster drawn once at the map's own
resolution (nearest-neighbour scaled) or the vector obstacles filled by kind, each
reference point with its dotted ray and label, every class's path, start and goal, a title
and a legend of rank, cost, h-word (and short H) per class.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from topocli.search.classes import ClassesResult
from topocli.world.model import DiskObstacle, World

MAP_PX = 650  # the longer side of the map area, in pixels
LEGEND_PX = 300
MARGIN = (62, 34, 16, 44)  # left, top, right, bottom: tick labels, title
# matplotlib's tab10 and tab20 (the colours the plot had), then a grey for the obstacles.
TAB10 = ("#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b", "#e377c2", "#7f7f7f",
         "#bcbd22", "#17becf")
TAB20 = ("#1f77b4", "#aec7e8", "#ff7f0e", "#ffbb78", "#2ca02c", "#98df8a", "#d62728", "#ff9896",
         "#9467bd", "#c5b0d5", "#8c564b", "#c49c94", "#e377c2", "#f7b6d2", "#7f7f7f", "#c7c7c7",
         "#bcbd22", "#dbdb8d", "#17becf", "#9edae5")
KIND_COLOURS = {"red": "#d62728", "blue": "#1f77b4"}
OBSTACLE = "#7f7f7f"
RASTER_BLOCKED = 95  # grey level of a blocked raster cell


def class_label(c, width: int = 24) -> str:
    """Legend text of one class: ``#rank cost h`` (and ``H`` when it is short)."""
    h = c.h_text if len(c.h_text) <= width else c.h_text[:width - 3] + "..."
    label = f"#{c.rank} {c.cost:.3f}  {h}"
    if len(c.H) <= 4:
        label += f"  H={c.H}"
    if not c.verification.ok:
        label += "  (CHECK FAILED)"
    return label


def _rgb(hex_colour: str) -> tuple[int, int, int]:
    return tuple(int(hex_colour[i:i + 2], 16) for i in (1, 3, 5))  # type: ignore[return-value]


def _faded(hex_colour: str, alpha: float = 0.55) -> tuple[int, int, int]:
    """The colour at ``alpha`` over white (the obstacles' translucent fill)."""
    return tuple(round(255 - alpha * (255 - v)) for v in _rgb(hex_colour))  # type: ignore[return-value]


def _font(size: int):  # noqa: ANN202 - a PIL font
    from PIL import ImageFont

    try:
        return ImageFont.load_default(size=size)
    except (TypeError, ValueError, OSError):  # Pillow without FreeType: the bitmap font
        return ImageFont.load_default()


def nice_ticks(lo: float, hi: float, target: int = 6) -> list[float]:
    """Round tick values within [lo, hi], about ``target`` of them (steps of 1, 2 or 5 x 10^n)."""
    span = hi - lo
    if not (span > 0 and math.isfinite(span)):
        return [lo]
    raw = span / target
    mag = 10.0 ** math.floor(math.log10(raw))
    step = next(m * mag for m in (1, 2, 5, 10) if m * mag >= raw)
    first = math.ceil(lo / step - 1e-9)
    return [t * step for t in range(first, int(math.floor(hi / step + 1e-9)) + 1)]


class _Frame:
    """World coordinates to pixels of the map area."""

    def __init__(self, world: World) -> None:
        ws = world.workspace
        self.ws = ws
        scale = MAP_PX / max(ws.width, ws.height)
        self.w = max(1, round(ws.width * scale))
        self.h = max(1, round(ws.height * scale))
        self.sx, self.sy = self.w / ws.width, self.h / ws.height
        self.left, self.top = MARGIN[0], MARGIN[1]

    def px(self, xy: np.ndarray) -> list[tuple[float, float]]:
        xy = np.asarray(xy, dtype=float).reshape(-1, 2)
        x = self.left + (xy[:, 0] - self.ws.xmin) * self.sx
        y = self.top + (self.ws.ymax - xy[:, 1]) * self.sy
        return list(zip(x.tolist(), y.tolist()))


def _draw_world(img, draw, frame: _Frame, world: World) -> None:
    from PIL import Image

    raster = world.raster
    if raster is not None:
        ny, nx = raster.shape
        grey = np.where(raster.occupied[::-1], RASTER_BLOCKED, 255).astype(np.uint8)
        x0, y0 = raster.origin
        (a, b), (c, d) = frame.px(np.array([[x0, y0 + ny * raster.resolution], [x0 + nx * raster.resolution, y0]]))
        size = (max(1, round(c - a)), max(1, round(d - b)))
        img.paste(Image.fromarray(grey, "L").resize(size, Image.NEAREST).convert("RGB"), (round(a), round(b)))
        return
    for ob in world.obstacles:
        fill = _faded(KIND_COLOURS.get(ob.kind or "", OBSTACLE))
        if isinstance(ob, DiskObstacle):
            (x, y), = frame.px(np.asarray([ob.center]))
            rx, ry = ob.radius * frame.sx, ob.radius * frame.sy
            draw.ellipse((x - rx, y - ry, x + rx, y + ry), fill=fill, outline="black")
        else:
            draw.polygon(frame.px(np.asarray(ob.points)), fill=fill, outline="black")
            for hole in ob.holes:
                draw.polygon(frame.px(np.asarray(hole)), fill="white", outline="black")


def _dotted(draw, a: tuple[float, float], b: tuple[float, float], colour: str, dash: float = 3.0) -> None:
    length = math.dist(a, b)
    n = int(length // (2 * dash))
    for i in range(n + 1):
        t0, t1 = 2 * i * dash / length if length else 0.0, min(1.0, (2 * i + 1) * dash / length) if length else 0.0
        draw.line([(a[0] + t0 * (b[0] - a[0]), a[1] + t0 * (b[1] - a[1])),
                   (a[0] + t1 * (b[0] - a[0]), a[1] + t1 * (b[1] - a[1]))], fill=colour, width=1)


def _star(x: float, y: float, r: float) -> list[tuple[float, float]]:
    pts = []
    for i in range(10):
        rr = r if i % 2 == 0 else r * 0.45
        a = math.pi / 2 + i * math.pi / 5
        pts.append((x + rr * math.cos(a), y - rr * math.sin(a)))
    return pts


def _ray_end(p: np.ndarray, d: np.ndarray, world: World) -> np.ndarray:
    """Where the ray from ``p`` along ``d`` leaves the workspace (or ``p`` if it starts outside)."""
    ws = world.workspace
    t = math.inf
    for c, lo, hi, dc in ((p[0], ws.xmin, ws.xmax, d[0]), (p[1], ws.ymin, ws.ymax, d[1])):
        if dc > 0:
            t = min(t, (hi - c) / dc)
        elif dc < 0:
            t = min(t, (lo - c) / dc)
    return p + max(0.0, t if math.isfinite(t) else 0.0) * d


def _draw_rays(draw, frame, world: World, points, direction, font) -> None:  # noqa: ANN001
    """Each reference point with its dotted ray to the workspace's edge (labels up to 40 rays);
    ``frame`` maps world coordinates to pixels (``px``), as :class:`_Frame` does."""
    refs = np.asarray(points, dtype=float).reshape(-1, 2)
    d = np.asarray(direction, dtype=float)
    for j, p in enumerate(refs):
        a, b = frame.px(np.vstack([p, _ray_end(p, d, world)]))
        _dotted(draw, a, b, "#555555")
        draw.ellipse((a[0] - 2, a[1] - 2, a[0] + 2, a[1] + 2), fill="black")
        if len(refs) <= 40:
            draw.text((a[0] + 3, a[1] + 3), f"r{j + 1}", fill="black", font=font)


def _axes(draw, frame: _Frame, font) -> None:
    ws = frame.ws
    draw.rectangle((frame.left, frame.top, frame.left + frame.w, frame.top + frame.h), outline="black")
    for x in nice_ticks(ws.xmin, ws.xmax, max(2, min(6, frame.w // 80))):
        (px, py), = frame.px(np.array([[x, ws.ymin]]))
        draw.line([(px, py), (px, py + 4)], fill="black")
        draw.text((px, py + 6), f"{x:g}", fill="black", font=font, anchor="mt")
    for y in nice_ticks(ws.ymin, ws.ymax, max(2, min(6, frame.h // 80))):
        (px, py), = frame.px(np.array([[ws.xmin, y]]))
        draw.line([(px - 4, py), (px, py)], fill="black")
        draw.text((px - 6, py), f"{y:g}", fill="black", font=font, anchor="rm")
    draw.text((frame.left + frame.w / 2, frame.top + frame.h + 22), "x [m]", fill="black", font=font, anchor="mt")
    draw.text((8, frame.top + frame.h / 2), "y [m]", fill="black", font=font, anchor="lm")


def plot_classes(result: ClassesResult, world: World, path: Path) -> None:
    """Render ``result`` over ``world`` to a PNG at ``path``."""
    from PIL import Image, ImageDraw  # lazy: only when a plot is drawn

    frame = _Frame(world)
    n_legend = len(result.classes) + 2
    width = MARGIN[0] + frame.w + MARGIN[2] + LEGEND_PX
    height = max(MARGIN[1] + frame.h + MARGIN[3], MARGIN[1] + 16 * n_legend + 10)
    img = Image.new("RGB", (width, height), "white")
    draw = ImageDraw.Draw(img)
    font, small = _font(12), _font(10)
    _draw_world(img, draw, frame, world)
    _draw_rays(draw, frame, world, [r.point for r in result.reference_points], result.ray_direction, small)
    palette = TAB10 if len(result.classes) <= 10 else TAB20
    for i, c in enumerate(result.classes):
        draw.line(frame.px(np.asarray(c.path)), fill=palette[i % len(palette)], width=2, joint="curve")
    (sx, sy), (gx, gy) = frame.px(np.array([result.start, result.goal]))
    draw.ellipse((sx - 4, sy - 4, sx + 4, sy + 4), fill="#2ca02c", outline="black")
    draw.polygon(_star(gx, gy, 7), fill="#d62728", outline="black")
    _axes(draw, frame, small)
    title = f"{result.world}: {len(result.classes)} cheapest {result.invariant} classes"
    half = draw.textlength(title, font=font) / 2  # centred over the map, kept inside the image
    draw.text((max(frame.left + frame.w / 2, half + 4), 10), title, fill="black", font=font, anchor="mt")
    x = frame.left + frame.w + MARGIN[2] + 8
    y = MARGIN[1]
    for i, c in enumerate(result.classes):
        draw.line([(x, y + 7), (x + 22, y + 7)], fill=palette[i % len(palette)], width=3)
        draw.text((x + 28, y + 7), class_label(c), fill="black", font=small, anchor="lm")
        y += 16
    draw.ellipse((x + 7, y + 3, x + 15, y + 11), fill="#2ca02c", outline="black")
    draw.text((x + 28, y + 7), "start", fill="black", font=small, anchor="lm")
    y += 16
    draw.polygon(_star(x + 11, y + 7, 6), fill="#d62728", outline="black")
    draw.text((x + 28, y + 7), "goal", fill="black", font=small, anchor="lm")
    img.save(path, format="PNG", compress_level=1)
