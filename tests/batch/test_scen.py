"""MovingAI .scen files and the plain octile Dijkstra that gives their optimal lengths."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from topocli.batch.scen import make_rows, optimal_lengths, read_map_grid, read_scen, write_scen
from topocli.errors import InputError

SQ2 = math.sqrt(2.0)


def test_no_corner_cutting() -> None:
    free = np.array([[True, False],
                     [True, True]])
    d = optimal_lengths(free, (0, 0))  # (col, row)
    assert d[1, 0] == 1.0
    assert d[1, 1] == 2.0  # the diagonal would cut past the blocked cell (1, 0)
    assert math.isinf(d[0, 1])


def test_octile_lengths_open_grid() -> None:
    free = np.ones((4, 5), dtype=bool)
    d = optimal_lengths(free, (0, 0))
    assert d[3, 4] == pytest.approx(3 * SQ2 + 1)
    assert d[0, 4] == 4.0


def test_scen_round_trip(tmp_path: Path) -> None:
    rows = make_rows(Path("maps/real/movingai/maze-32-32-2.map"), 5, seed=3)
    path = tmp_path / "m.scen"
    path.write_text(write_scen(rows))
    back = read_scen(path)
    assert [(r.start, r.goal, r.bucket) for r in back] == [(r.start, r.goal, r.bucket) for r in rows]
    assert all(abs(a.optimal - b.optimal) < 1e-8 for a, b in zip(back, rows))
    free = read_map_grid(Path("maps/real/movingai/maze-32-32-2.map"))
    for r in back:
        assert free[r.start[1], r.start[0]] and free[r.goal[1], r.goal[0]]
        assert r.bucket == int(r.optimal // 4)


def test_bundled_scen_rows_are_optimal() -> None:
    for scen in sorted(Path("maps/sweeps").glob("*.scen")):
        rows = read_scen(scen)
        assert rows
        free = read_map_grid(scen.parent / rows[0].map)
        for r in rows:
            assert (r.width, r.height) == (free.shape[1], free.shape[0])
            assert optimal_lengths(free, r.start)[r.goal[1], r.goal[0]] == pytest.approx(r.optimal, abs=1e-8)


def test_bad_scen_line(tmp_path: Path) -> None:
    path = tmp_path / "bad.scen"
    path.write_text("version 1\n0\tm.map\t4\t4\t0\t0\t1\n")
    with pytest.raises(InputError, match="line 2"):
        read_scen(path)
