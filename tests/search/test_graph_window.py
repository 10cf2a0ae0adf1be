"""``build_grid_graph`` works only over the bounding box of the free cells and only over the
edges near a ray's line: on random free regions of a large grid it gives what a whole-grid
build gives (every edge's moves and letters)."""

from pathlib import Path

import numpy as np
import pytest

from topocli.search.graph import DIRECTIONS, allowed_moves, build_grid_graph
from topocli.topology.rays import group_letters
from topocli.world.grid import Occupancy, occupancy_grid
from topocli.world.load import load_world

ROOT = Path(__file__).resolve().parents[2]


def whole_grid_moves(free: np.ndarray, connectivity: int, cut_corners: bool) -> np.ndarray:
    """The move masks computed over the whole grid, one cell at a time (the reference)."""
    ny, nx = free.shape
    mask = np.zeros(ny * nx, dtype=np.int64)
    for row, col in zip(*np.nonzero(free)):
        for d, (dc, dr) in enumerate(DIRECTIONS[:connectivity]):
            r2, c2 = row + dr, col + dc
            ok = 0 <= r2 < ny and 0 <= c2 < nx and free[r2, c2]
            if ok and d >= 4 and not cut_corners:
                ok = bool(free[row, c2] and free[r2, col])
            if ok:
                mask[row * nx + col] |= 1 << d
    return mask


def random_regions(shape, seed: int, n: int = 4) -> list[np.ndarray]:
    """Free regions grown by random rectangles added and cut (a known region as it changes)."""
    rng = np.random.default_rng(seed)
    free = np.zeros(shape, dtype=bool)
    out = []
    for _ in range(n):
        for _ in range(3):
            r0, c0 = rng.integers(0, shape[0] - 5), rng.integers(0, shape[1] - 5)
            h, w = rng.integers(2, 40, size=2)
            free[r0:r0 + h, c0:c0 + w] = True
        r0, c0 = rng.integers(0, shape[0] - 5), rng.integers(0, shape[1] - 5)
        free[r0:r0 + 6, c0:c0 + 6] = False
        free &= rng.random(shape) > 0.02   # specks
        out.append(free.copy())
    return out


@pytest.mark.parametrize("seed", [0, 1])
def test_moves_over_the_free_box_equal_the_whole_grid_s(seed):
    for free in random_regions((90, 120), seed):
        for conn in (4, 8):
            for cut in (False, True):
                assert np.array_equal(allowed_moves(free, conn, cut), whole_grid_moves(free, conn, cut))
    empty = np.zeros((5, 7), dtype=bool)
    assert not allowed_moves(empty, 8).any() and allowed_moves(empty, 8).shape == (35,)


def test_letters_near_the_rays_equal_every_edge_s_crossings():
    world = load_world(ROOT / "maps/bench/random400_20.yaml")
    occ = occupancy_grid(world, 0.5)
    checked = 0
    for free in random_regions(occ.shape, 7):
        free = free & ~occ.blocked
        graph = build_grid_graph(world, Occupancy(blocked=~free, origin=occ.origin, resolution=occ.resolution),
                                 8, cut_corners=True)
        assert np.array_equal(graph.mask_array, whole_grid_moves(free, 8, True))
        # Every edge of the graph, crossed with the graph's rays exactly.
        nx = graph.nx
        src = np.concatenate([np.flatnonzero(graph.mask_array >> d & 1) for d in range(8)])
        dirs = np.concatenate([np.full(int((graph.mask_array >> d & 1).sum()), d) for d in range(8)])
        dst = src + np.asarray([dc + dr * nx for dc, dr in DIRECTIONS])[dirs]
        seg, letter = graph.rays.edge_crossings(graph.coords(src), graph.coords(dst))
        expected = {int(src[i] * 8 + dirs[i]): w for i, w in group_letters(seg, letter).items()}
        assert graph.letters == expected
        crosses = np.zeros(graph.n_cells, dtype=np.uint8)
        crosses[[k // 8 for k in expected]] = 1
        assert bytes(graph.crosses) == crosses.tobytes()
        mask, _, _, idx, ptr, vals = graph.kernel_arrays()
        for key, word in expected.items():
            assert tuple(vals[ptr[idx[key]]:ptr[idx[key] + 1]].tolist()) == word
        assert int((idx >= 0).sum()) == len(expected)
        checked += len(expected)
    assert checked > 50, "too few crossing edges to test the letters"
