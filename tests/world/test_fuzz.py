"""Fuzz every world format: random mutations of valid files (NaN, Inf, huge, negative, wrong
types, missing keys, truncated or corrupted bytes) must give an InputError or a valid World,
never another exception. A few hundred cases per format here; many more under ``-m slow``."""

from __future__ import annotations

import copy
import json
import math
import tempfile
from pathlib import Path
from typing import Any

import pytest
import shapely
import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from world_files import MAPS

from topocli.errors import InputError
from topocli.world.endpoints import check_start_goal
from topocli.world.grid import occupancy_grid
from topocli.world.load import load_world
from topocli.world.model import PolygonObstacle, World

FAST = settings(max_examples=200, deadline=None, database=None, derandomize=True,
                suppress_health_check=[HealthCheck.too_slow])  # the same cases every run
SLOW = settings(max_examples=3000, deadline=None, database=None, suppress_health_check=[HealthCheck.too_slow])

NASTY: list[Any] = [math.nan, math.inf, -math.inf, 1e308, -1e308, 1e-320, -1, 0, 0.0, 3, 2**70, "abc", "",
                    None, True, [], {}, [1], [1, 2, 3], [[0, 0]], {"a": 1}, "\x00", [math.nan, 0], [0, math.inf]]

YAML_SEEDS = [yaml.safe_load((MAPS / name).read_text()) for name in
              ("fig2_3.yaml", "two_blocks.yaml", "corridor_disk_robot.yaml", "separate/objects11.yaml")]
GEOJSON_SEED = json.loads((MAPS / "two_blocks.geojson").read_text())
MOVINGAI_TEXT = (MAPS / "building_ring.map").read_text()
PGM = b"P5\n# small test map\n12 10\n255\n" + bytes(
    0 if (r in (0, 9) or c in (0, 11) or (3 <= r <= 5 and 4 <= c <= 6)) else 254
    for r in range(10) for c in range(12))
MAP_SERVER = {"image": "m.pgm", "resolution": 0.5, "origin": [-1.0, 2.0, 0.0], "negate": 0,
              "occupied_thresh": 0.65, "free_thresh": 0.196, "mode": "trinary"}


_DUMPER = getattr(yaml, "CSafeDumper", yaml.SafeDumper)


def _paths(tree: Any, prefix: tuple = ()) -> list[tuple]:
    """Every location in a JSON-like tree (the root excluded)."""
    out = []
    items = tree.items() if isinstance(tree, dict) else enumerate(tree) if isinstance(tree, list) else []
    for k, v in items:
        out.append(prefix + (k,))
        out.extend(_paths(v, prefix + (k,)))
    return out


def _mutate(tree: Any, data: st.DataObject) -> Any:
    """One to three random edits of a copy of ``tree``: replace a value, delete a key or an
    item, or duplicate an item."""
    tree = copy.deepcopy(tree)
    for _ in range(data.draw(st.integers(1, 3), label="edits")):
        locs = _paths(tree)
        if not locs:
            break
        loc = data.draw(st.sampled_from(locs), label="where")
        parent = tree
        for k in loc[:-1]:
            parent = parent[k]
        op = data.draw(st.sampled_from(["replace", "replace", "delete", "dup", "scale"]), label="op")
        key = loc[-1]
        if op == "replace":
            parent[key] = copy.deepcopy(data.draw(st.sampled_from(NASTY), label="value"))
        elif op == "delete":
            del parent[key]
        elif op == "dup" and isinstance(parent, list):
            parent.insert(key, copy.deepcopy(parent[key]))
        elif op == "scale" and isinstance(parent[key], (int, float)) and not isinstance(parent[key], bool):
            parent[key] = parent[key] * data.draw(st.sampled_from([-1, 0, 1e-9, 1e9, 1e300]), label="factor")
    return tree


def _corrupt(text: bytes, data: st.DataObject) -> bytes:
    """Truncate, or overwrite or insert a few bytes at random places."""
    op = data.draw(st.sampled_from(["truncate", "overwrite", "insert"]), label="byte op")
    at = data.draw(st.integers(0, max(0, len(text) - 1)), label="at")
    if op == "truncate":
        return text[:at]
    junk = data.draw(st.binary(min_size=1, max_size=4) | st.sampled_from([b"\n", b" ", b"-", b"9", b"@", b":"]),
                     label="junk")
    return text[:at] + junk + (text[at + len(junk):] if op == "overwrite" else text[at:])


def _check(path: Path, **kwargs: Any) -> None:
    """Load: an InputError, or a World whose geometry is sound."""
    try:
        w = load_world(path, **kwargs)
    except InputError as err:
        assert err.message, "an InputError must say what is wrong"
        return
    assert isinstance(w, World)
    ws = w.workspace
    assert all(math.isfinite(v) for v in (ws.xmin, ws.ymin, ws.xmax, ws.ymax)) and ws.width > 0 < ws.height
    for ob in w.obstacles:
        if isinstance(ob, PolygonObstacle):
            assert shapely.Polygon(ob.points, ob.holes).is_valid
        else:
            assert math.isfinite(ob.radius) and ob.radius > 0
    # What the planners do next must not crash either: the endpoint check and a raster.
    try:
        check_start_goal(w, start=kwargs.get("start"), optional=True)
    except InputError:
        pass
    occ = occupancy_grid(w, w.default_resolution() if w.raster is not None else max(ws.width, ws.height) / 50)
    assert occ.blocked.shape[0] >= 1


def _yaml_case(data: st.DataObject) -> None:
    seed = data.draw(st.sampled_from(range(len(YAML_SEEDS))), label="seed")
    tree = _mutate(YAML_SEEDS[seed], data)
    text = yaml.dump(tree, Dumper=_DUMPER).encode()
    if data.draw(st.booleans(), label="corrupt bytes"):
        text = _corrupt(text, data)
    with tempfile.TemporaryDirectory() as d:
        p = Path(d) / data.draw(st.sampled_from(["w.yaml", "w.json", "w.yml"]), label="name")
        p.write_bytes(text)
        _check(p)


def _geojson_case(data: st.DataObject) -> None:
    tree = _mutate(GEOJSON_SEED, data)
    text = json.dumps(tree).encode()  # NaN and Infinity as the JSON extensions Python reads
    if data.draw(st.booleans(), label="corrupt bytes"):
        text = _corrupt(text, data)
    with tempfile.TemporaryDirectory() as d:
        p = Path(d) / "w.geojson"
        p.write_bytes(text)
        _check(p)


def _map_server_case(data: st.DataObject) -> None:
    meta = _mutate(MAP_SERVER, data) if data.draw(st.booleans(), label="mutate yaml") else dict(MAP_SERVER)
    pgm = _corrupt(PGM, data) if data.draw(st.booleans(), label="corrupt pgm") else PGM
    with tempfile.TemporaryDirectory() as d:
        (Path(d) / "m.pgm").write_bytes(pgm)
        p = Path(d) / "m.yaml"
        p.write_text(yaml.dump(meta, Dumper=_DUMPER))
        start = data.draw(st.sampled_from([None, (1.0, 4.0), (math.nan, 0.0), (1e9, 1e9)]), label="start")
        _check(p, start=start)


def _movingai_edit(lines: list[str], data: st.DataObject) -> list[str]:
    """A MovingAI-shaped edit: cells, header numbers, whole lines."""
    op = data.draw(st.sampled_from(["cells", "cells", "cells", "header", "drop line", "dup line"]), label="op")
    k = data.draw(st.integers(0, len(lines) - 1), label="line")
    if op == "cells" and k >= 4 and lines[k]:
        row = list(lines[k])
        for _ in range(data.draw(st.integers(1, 20), label="cells")):
            row[data.draw(st.integers(0, len(row) - 1), label="col")] = data.draw(
                st.sampled_from(list(".@GSOTW") + ["x", " ", "\t"]), label="char")
        lines[k] = "".join(row)
    elif op == "header":
        key = data.draw(st.sampled_from(["type", "height", "width"]), label="key")
        val = data.draw(st.sampled_from(["0", "-3", "1", "29", "31", "1e3", "abc", "octile", "hex", ""]),
                        label="value")
        lines = [f"{key} {val}" if ln.split(" ")[0] == key else ln for ln in lines]
    elif op == "drop line":
        del lines[k]
    elif op == "dup line":
        lines.insert(k, lines[k])
    return lines


def _movingai_case(data: st.DataObject) -> None:
    lines = MOVINGAI_TEXT.splitlines()
    for _ in range(data.draw(st.integers(1, 3), label="edits")):
        lines = _movingai_edit(lines, data) if lines else lines
    text = "\n".join(lines).encode()
    if data.draw(st.integers(0, 3), label="corrupt bytes") == 0:
        text = _corrupt(text, data)
    with tempfile.TemporaryDirectory() as d:
        p = Path(d) / "m.map"
        p.write_bytes(text)
        area = data.draw(st.sampled_from([None, 0.0, 1e9]), label="min area")
        _check(p, min_obstacle_area=area)


CASES = {"yaml": _yaml_case, "geojson": _geojson_case, "map_server": _map_server_case, "movingai": _movingai_case}


@pytest.mark.parametrize("fmt", sorted(CASES))
@FAST
@given(data=st.data())
def test_fuzz_world_formats(fmt: str, data: st.DataObject) -> None:
    CASES[fmt](data)


@pytest.mark.slow
@pytest.mark.parametrize("fmt", sorted(CASES))
@SLOW
@given(data=st.data())
def test_fuzz_world_formats_long(fmt: str, data: st.DataObject) -> None:
    CASES[fmt](data)
