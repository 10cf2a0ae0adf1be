"""MovingAI benchmark ``.map`` worlds (``type octile``; 1 m cells, row 0 at the top)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from topocli.errors import InputError
from topocli.world.gridmap import grid_world
from topocli.world.model import World

_MOVINGAI_FREE = frozenset(".GS")
_MOVINGAI_BLOCKED = frozenset("@OTW")
# Byte -> is it free / blocked: one table lookup per cell.
_FREE_LUT = np.zeros(256, dtype=bool)
_FREE_LUT[[ord(c) for c in _MOVINGAI_FREE]] = True
_BLOCKED_LUT = np.zeros(256, dtype=bool)
_BLOCKED_LUT[[ord(c) for c in _MOVINGAI_BLOCKED]] = True


def load_movingai(path: Path, text: str, min_obstacle_area: float | None,
                  start: tuple[float, float] | None = None) -> World:
    """The World of a MovingAI map's text."""
    file = str(path)
    lines = text.splitlines()
    header: dict[str, str] = {}
    k = 0
    while k < len(lines):
        line = lines[k].strip()
        k += 1
        if not line:
            continue
        if line == "map":
            break
        key, _, value = line.partition(" ")
        if key not in ("type", "height", "width"):
            raise InputError(f"unexpected header line {line[:40]!r}", file=file, field=f"line {k}",
                             hint="a MovingAI map starts with type, height, width and map")
        header[key] = value.strip()
    else:
        raise InputError("no 'map' line", file=file, field="header",
                         hint="the header ends with a line `map`")
    for key in ("type", "height", "width"):
        if key not in header:
            raise InputError(f"missing '{key}' in the header", file=file, field=key)
    if header["type"] != "octile":
        raise InputError(f"unsupported map type {header['type']!r}", file=file, field="type",
                         hint="only `type octile` maps are read")
    try:
        height, width = int(header["height"]), int(header["width"])
    except ValueError:
        raise InputError("height and width must be integers", file=file, field="height") from None
    if height <= 0 or width <= 0:
        raise InputError("height and width must be positive", file=file, field="height")
    rows = [ln.rstrip() for ln in lines[k:]]
    while rows and not rows[-1]:
        rows.pop()
    if len(rows) != height:
        raise InputError(f"expected {height} rows, found {len(rows)}", file=file, field="map",
                         hint="the height in the header must match the rows")
    for r, row in enumerate(rows):
        if len(row) != width:
            raise InputError(f"row {r} has {len(row)} cells, expected {width}", file=file,
                             field=f"map.row {r}")
    codes = np.frombuffer("".join(rows).encode("latin-1", "replace"), dtype=np.uint8).reshape(height, width)
    blocked_img = _BLOCKED_LUT[codes]
    free_img = _FREE_LUT[codes]
    bad = ~(blocked_img | free_img)
    if bad.any():
        r, c = map(int, np.argwhere(bad)[0])
        raise InputError(f"unknown cell character {rows[r][c]!r} at column {c}", file=file,
                         field=f"map.row {r}", hint="cells are . G S (free) or @ O T W (blocked)")
    blocked = blocked_img[::-1]  # benchmark row 0 is the top
    desc = (f"MovingAI {path.name}: {width}x{height} cells; cell (col, row) has its centre at "
            f"(col + 0.5, {height} - row - 0.5)")
    return grid_world(path.stem, blocked, (0.0, 0.0), 1.0, min_obstacle_area, desc, start)


