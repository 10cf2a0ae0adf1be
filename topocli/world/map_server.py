"""ROS map_server worlds: a YAML naming a PGM (P5/P2, 8 or 16 bit; PNG/BMP through Pillow),
thresholded as ROS 1 map_server does (unknown counts as blocked)."""

from __future__ import annotations

import math
import re
from pathlib import Path
from typing import Any

import numpy as np

from topocli.errors import InputError
from topocli.world.gridmap import grid_world
from topocli.world.model import World
from topocli.world.reading import is_number

Point = tuple[float, float]


def read_pgm(path: Path) -> tuple[np.ndarray, int]:
    """Read a binary (P5) or ASCII (P2) PGM, 8- or 16-bit: (integer pixel values, maxval)."""
    try:
        raw = path.read_bytes()
    except OSError as exc:
        raise InputError(f"cannot read the image: {exc.strerror}", file=str(path)) from None
    magic = raw[:2]
    if magic not in (b"P5", b"P2"):
        return _read_image_pillow(path)
    # Header: magic, width, height, maxval, separated by whitespace and '#' comments.
    pos = 2
    fields: list[int] = []
    n = len(raw)
    while len(fields) < 3:
        while pos < n and raw[pos:pos + 1].isspace():
            pos += 1
        if pos < n and raw[pos:pos + 1] == b"#":
            while pos < n and raw[pos:pos + 1] not in (b"\n", b"\r"):
                pos += 1
            continue
        m = re.match(rb"\d+", raw[pos:pos + 20])
        if m is None:
            raise InputError("bad PGM header", file=str(path), field="header",
                             hint="expected width, height and maxval after P5/P2")
        fields.append(int(m.group()))
        pos += m.end()
    width, height, maxval = fields
    if width <= 0 or height <= 0 or not (0 < maxval < 65536):
        raise InputError(f"bad PGM header: width {width}, height {height}, maxval {maxval}",
                         file=str(path), field="header")
    if magic == b"P5":
        pos += 1  # exactly one whitespace byte before the raster
        dtype = np.dtype(">u2") if maxval > 255 else np.dtype("u1")
        count = width * height
        if n - pos < count * dtype.itemsize:
            raise InputError(f"PGM data is truncated: expected {width}x{height} pixels",
                             file=str(path), field="data")
        img = np.frombuffer(raw, dtype=dtype, count=count, offset=pos).reshape(height, width)
    else:
        body = re.sub(rb"#[^\n\r]*", b" ", raw[pos:])
        try:
            vals = np.array(body.split(), dtype=np.int64)
        except ValueError:
            raise InputError("PGM (P2) data has a non-number", file=str(path), field="data") from None
        if vals.size < width * height:
            raise InputError(f"PGM data is truncated: expected {width}x{height} pixels",
                             file=str(path), field="data")
        img = vals[: width * height].reshape(height, width)
    if img.max(initial=0) > maxval:
        raise InputError(f"PGM pixel values exceed maxval {maxval}", file=str(path), field="data")
    return img.astype(np.int64), maxval


def _read_image_pillow(path: Path) -> tuple[np.ndarray, int]:
    try:
        from PIL import Image

        with Image.open(path) as im:
            mode = im.mode
            if mode.startswith("I;16"):
                return np.asarray(im, dtype=np.int64), 65535
            return np.asarray(im.convert("L"), dtype=np.int64), 255
    except Exception as exc:  # noqa: BLE001 - any decoder failure is the user's file
        raise InputError(f"cannot read the image ({exc.__class__.__name__}: {exc})", file=str(path),
                         hint="map_server images here are PGM (P5 or P2), PNG or BMP") from None


def _num(data: dict[str, Any], key: str, path: Path, default: float | None = None) -> float:
    if key not in data:
        if default is None:
            raise InputError(f"missing '{key}'", file=str(path), field=key, hint="add it to the map YAML")
        return default
    v = data[key]
    if not is_number(v):
        raise InputError(f"expected a number, got {v!r}", file=str(path), field=key)
    return float(v)


_MAP_SERVER_KEYS = {"image", "resolution", "origin", "negate", "occupied_thresh", "free_thresh", "mode"}


def load_map_server(path: Path, data: dict[str, Any], min_obstacle_area: float | None,
                    start: Point | None = None) -> World:
    """The World of a map_server YAML (already parsed) and its image."""
    file = str(path)
    # map_server itself ignores other keys, and real map files carry some: so do we, and say so.
    unknown = sorted(str(k) for k in data if k not in _MAP_SERVER_KEYS)
    if "image" not in data:
        raise InputError("missing 'image'", file=file, field="image",
                         hint="name the map's PGM/PNG image, e.g. `image: map.pgm`")
    image = data["image"]
    if not isinstance(image, str) or not image:
        raise InputError("expected an image file name", file=file, field="image")
    res = _num(data, "resolution", path)
    if res <= 0:
        raise InputError("must be > 0", file=file, field="resolution", hint="metres per pixel")
    origin = data.get("origin", [0.0, 0.0, 0.0])
    if not (isinstance(origin, list) and len(origin) in (2, 3) and all(is_number(v) for v in origin)):
        raise InputError(f"expected [x, y, yaw], got {origin!r}", file=file, field="origin")
    if len(origin) == 3 and origin[2] != 0:
        raise InputError(f"a rotated map (yaw {origin[2]}) is not supported", file=file, field="origin.2",
                         hint="set yaw to 0 (rotate the image instead)")
    negate = data.get("negate", 0)
    if negate not in (0, 1, True, False):
        raise InputError(f"expected 0 or 1, got {negate!r}", file=file, field="negate")
    occ_t = _num(data, "occupied_thresh", path, 0.65)
    free_t = _num(data, "free_thresh", path, 0.196)
    if not (0 <= free_t <= occ_t <= 1):
        raise InputError(f"need 0 <= free_thresh ({free_t}) <= occupied_thresh ({occ_t}) <= 1", file=file,
                         field="free_thresh")
    mode = data.get("mode", "trinary")
    if mode not in ("trinary", "scale", "raw"):
        raise InputError(f"unknown mode {mode!r}", file=file, field="mode",
                         hint="mode is trinary, scale or raw")

    try:
        img_path = Path(image) if Path(image).is_absolute() else path.parent / image
        found = img_path.is_file()
    except (OSError, ValueError) as exc:  # a NUL byte or an over-long name
        raise InputError(f"bad image file name ({exc})", file=file, field="image") from None
    if not found:
        raise InputError(f"image {image!r} not found next to the YAML", file=file, field="image",
                         hint=f"expected it at {img_path}")
    value, maxval = read_pgm(img_path)
    if mode == "raw":
        # Raw: the pixel value is the occupancy in percent (0 free, 100 occupied, 255 unknown).
        free = value < free_t * 100.0
    else:
        # As ROS 1 computes it: p = (maxval - v) / maxval, or v / maxval when negated.
        p = value / float(maxval) if negate else (maxval - value) / float(maxval)
        # ROS 1 map_server: strict comparisons; anything neither free nor occupied is unknown
        # (trinary) or an intermediate cost (scale). Both count as blocked.
        free = p < free_t
    blocked = ~free[::-1]  # image row 0 is the top; raster row 0 is the bottom
    h, w = blocked.shape
    x0, y0 = float(origin[0]), float(origin[1])
    if not all(math.isfinite(v) and v > lo for v, lo in ((x0 + w * res, x0), (y0 + h * res, y0))):
        raise InputError(f"resolution {res:g} with origin ({x0:g}, {y0:g}) gives a map extent that is not "
                         "a finite positive size", file=file, field="resolution", hint="metres per pixel, e.g. 0.05")
    name = path.stem
    desc = (f"map_server {path.name}: {w}x{h} cells at {res:g} m, origin ({origin[0]:g}, {origin[1]:g}), "
            f"mode {mode}; unknown counts as blocked")
    world = grid_world(name, blocked, (x0, y0), res, min_obstacle_area, desc, start)
    if unknown:
        world.notes.append(f"unused map_server fields: {', '.join(unknown)}")
    return world


