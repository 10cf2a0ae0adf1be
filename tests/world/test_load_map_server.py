"""The ROS map_server reader (YAML + PGM/PNG) on hand-made and real maps."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import shapely
from PIL import Image
from world_files import ROS, blocked_at, note_counts, write

from topocli.errors import InputError
from topocli.world.load import load_world


def _image_occupied_pixel(pgm: Path) -> tuple[int, int, int]:
    """An occupied pixel (image row, col) whose vertical mirror is free; and the image height."""
    img = np.asarray(Image.open(pgm))
    h = img.shape[0]
    mirror = img[::-1]
    rows, cols = np.nonzero((img == 0) & (mirror >= 254))
    return int(rows[0]), int(cols[0]), h


@pytest.mark.parametrize("name, shape, origin, res, holes", [
    ("lse_arena", (60, 80), (0.0, 0.0), 0.05, 0),
    ("turtlebot3_world", (384, 384), (-10.0, -10.0), 0.05, 9),
    ("willow-full", (526, 584), (0.0, 0.0), 0.1, None),
    ("intel", (848, 888), (0.0, 0.0), 0.05, None),
])
def test_map_server_real(name: str, shape, origin, res, holes) -> None:
    w = load_world(ROS / f"{name}.yaml")
    r = w.raster
    assert r is not None and r.shape == shape and r.origin == origin and r.resolution == res
    assert w.workspace.xmin == origin[0] and w.workspace.ymin == origin[1]
    assert w.workspace.xmax == pytest.approx(origin[0] + shape[1] * res)
    assert w.workspace.ymax == pytest.approx(origin[1] + shape[0] * res)
    assert w.grid.resolution == res and w.grid.connectivity == 8
    n_holes, _ = note_counts(w)
    assert n_holes == len(w.obstacles)
    if holes is None:
        assert len(w.obstacles) > 10
    else:
        assert len(w.obstacles) == holes
    # The image's row 0 is the top: an occupied pixel lands at the mirrored raster row.
    i, j, h = _image_occupied_pixel(ROS / f"{name}.pgm")
    x = origin[0] + (j + 0.5) * res
    y = origin[1] + (h - i - 0.5) * res
    assert blocked_at(w, x, y)
    assert not blocked_at(w, x, origin[1] + (i + 0.5) * res)
    # Every hole's reference point is in a blocked cell inside its own polygon.
    for ob in w.obstacles:
        assert ob.ref_point is not None and blocked_at(w, *ob.ref_point)
        assert shapely.Polygon(ob.points).contains(shapely.Point(ob.ref_point))
    assert [ob.id for ob in w.obstacles[:3]] == ["H1", "H2", "H3"][: len(w.obstacles[:3])]


def test_map_server_unknown_is_blocked_free_thresh_strict(tmp_path: Path) -> None:
    # 4x1 image: 0 (occupied), 205 (p = 0.19608: unknown under ROS 1's strict comparison),
    # 254 (free), 204 (p = 0.2: unknown; with free_thresh 0.2 still not free, as p < 0.2 fails).
    data = bytes([0, 205, 254, 204])
    (tmp_path / "m.pgm").write_bytes(b"P5\n# c\n4 1\n255\n" + data)
    p = write(tmp_path, "m.yaml", "image: m.pgm\nresolution: 0.5\norigin: [1, 2, 0]\nnegate: 0\n"
                                   "occupied_thresh: 0.65\nfree_thresh: 0.196\n")
    w = load_world(p)
    assert w.raster.occupied.tolist() == [[True, True, False, True]]
    assert (w.workspace.xmin, w.workspace.ymin, w.workspace.xmax, w.workspace.ymax) == (1, 2, 3, 2.5)
    p2 = write(tmp_path, "m2.yaml", "image: m.pgm\nresolution: 0.5\norigin: [0, 0, 0]\nnegate: 0\n"
                                    "occupied_thresh: 0.65\nfree_thresh: 0.2\n")
    assert load_world(p2).raster.occupied.tolist() == [[True, False, False, True]]
    p3 = write(tmp_path, "m3.yaml", "image: m.pgm\nresolution: 0.5\norigin: [0, 0, 0]\nnegate: 1\n")
    assert load_world(p3).raster.occupied.tolist() == [[False, True, True, True]]


def _ring_pgm(tmp_path: Path, ascii_16bit: bool) -> Path:
    """6 wide x 5 high: a 2x2 occupied block whose top-left pixel is (row 1, col 1)."""
    img = np.full((5, 6), 254, dtype=np.int64)
    img[1:3, 1:3] = 0
    img[1, 3] = 0  # makes the hole asymmetric under a vertical flip
    if ascii_16bit:
        vals = img * 257  # 254 -> 65278, scale to 16 bits
        body = "\n".join(" ".join(str(v) for v in row) for row in vals)
        (tmp_path / "r.pgm").write_text(f"P2\n# ascii\n6 5\n65535\n{body}\n")
    else:
        (tmp_path / "r.pgm").write_bytes(b"P5 6 5 255\n" + img.astype(np.uint8).tobytes())
    return write(tmp_path, "r.yaml", "image: r.pgm\nresolution: 1.0\norigin: [0.0, 0.0, 0.0]\n")


@pytest.mark.parametrize("ascii_16bit", [False, True])
def test_map_server_pgm_variants_and_hole_polygon(tmp_path: Path, ascii_16bit: bool) -> None:
    w = load_world(_ring_pgm(tmp_path, ascii_16bit))
    assert len(w.obstacles) == 1
    hole = w.obstacles[0]
    # image rows 1-2 -> y in [2, 4]; the extra pixel (row 1, col 3) -> cell [3, 4] x [3, 4]
    expected = shapely.union_all([shapely.box(1, 2, 3, 4), shapely.box(3, 3, 4, 4)])
    assert shapely.Polygon(hole.points).equals(expected)
    assert len(hole.points) == 6  # no collinear vertices
    assert hole.ref_point == (2.5, 3.5)  # the cell nearest the centroid (2.3, 3.1)
    assert hole.id == "H1"


def test_map_server_errors(tmp_path: Path) -> None:
    (tmp_path / "ok.pgm").write_bytes(b"P5\n2 2\n255\n" + bytes([0, 254, 254, 254]))
    with pytest.raises(InputError) as ei:
        load_world(write(tmp_path, "a.yaml", "image: missing.pgm\nresolution: 0.1\n"))
    assert ei.value.field == "image" and "not found" in ei.value.message
    with pytest.raises(InputError) as ei:
        load_world(write(tmp_path, "b.yaml", "image: ok.pgm\nresolution: 0.1\norigin: [0, 0, 0.5]\n"))
    assert ei.value.field == "origin.2" and "yaw" in ei.value.message
    with pytest.raises(InputError) as ei:
        load_world(write(tmp_path, "c.yaml", "image: ok.pgm\n"))
    assert ei.value.field == "resolution"
    (tmp_path / "bad.pgm").write_bytes(b"P5\nxx 2\n255\n")
    with pytest.raises(InputError) as ei:
        load_world(write(tmp_path, "d.yaml", "image: bad.pgm\nresolution: 0.1\n"))
    assert ei.value.field == "header" and ei.value.file.endswith("bad.pgm")
    (tmp_path / "short.pgm").write_bytes(b"P5\n4 4\n255\n" + bytes(3))
    with pytest.raises(InputError, match="truncated"):
        load_world(write(tmp_path, "e.yaml", "image: short.pgm\nresolution: 0.1\n"))
    (tmp_path / "junk.png").write_bytes(b"not an image at all")
    with pytest.raises(InputError, match="cannot read the image"):
        load_world(write(tmp_path, "f.yaml", "image: junk.png\nresolution: 0.1\n"))
    with pytest.raises(InputError) as ei:
        load_world(write(tmp_path, "g.yaml", "image: ok.pgm\nresolution: 0.1\nmode: fancy\n"))
    assert ei.value.field == "mode"
    w = load_world(write(tmp_path, "h.yaml", "image: ok.pgm\nresolution: 0.1\nextra_key: 1\n"))
    assert w.notes[-1] == "unused map_server fields: extra_key"
