"""The verifier's least clearance against every blocked cell's square tried one by one."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest

from topocli.explore.verify import least_clearance


def _brute(pts: np.ndarray, blocked: np.ndarray, origin, res: float, ws) -> float:
    best = np.inf
    rows, cols = np.nonzero(blocked)
    for x, y in pts:
        best = min(best, x - ws.xmin, ws.xmax - x, y - ws.ymin, ws.ymax - y)
        for r, c in zip(rows, cols):
            x0, y0 = origin[0] + c * res, origin[1] + r * res
            dx = max(x0 - x, 0.0, x - (x0 + res))
            dy = max(y0 - y, 0.0, y - (y0 + res))
            best = min(best, float(np.hypot(dx, dy)))
    return best


@pytest.mark.parametrize("seed", range(6))
def test_least_clearance_is_exact(seed):
    rng = np.random.default_rng(seed)
    shape = (int(rng.integers(8, 30)), int(rng.integers(8, 30)))
    # Sparse specks, so that most points lie far from every blocked cell (the case where the
    # verifier once reported the workspace edge's distance instead).
    blocked = rng.random(shape) < rng.choice([0.005, 0.02, 0.1])
    res, origin = 0.25, (-1.0, 2.0)
    ws = SimpleNamespace(xmin=origin[0], ymin=origin[1], xmax=origin[0] + shape[1] * res, ymax=origin[1] + shape[0] * res)
    pts = np.column_stack([rng.uniform(ws.xmin, ws.xmax, 40), rng.uniform(ws.ymin, ws.ymax, 40)])
    got = least_clearance(pts, blocked, origin, res, ws)
    assert got == pytest.approx(_brute(pts, blocked, origin, res, ws), abs=1e-12)


def test_a_point_far_from_one_speck_reports_its_distance_not_the_edge():
    blocked = np.zeros((100, 100), dtype=bool)
    blocked[50, 50] = True                       # the square [5.0, 5.1] x [5.0, 5.1]
    ws = SimpleNamespace(xmin=0.0, ymin=0.0, xmax=10.0, ymax=10.0)
    got = least_clearance(np.array([[5.05, 7.1]]), blocked, (0.0, 0.0), 0.1, ws)
    assert got == pytest.approx(2.0)
