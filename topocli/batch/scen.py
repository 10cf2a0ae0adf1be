"""MovingAI scenario files (``.scen``, version 1) and plain optimal path lengths on ``.map`` grids.

A row is ``bucket  map  width  height  start_x  start_y  goal_x  goal_y  optimal_length``
(tab-separated; x is the column, y the row counted from the top). The optimal length is the
benchmark's: 8-connected moves of cost 1 and sqrt(2), a diagonal move only when both cells it
cuts past are free (no corner cutting). ``optimal_lengths`` computes it with one scipy Dijkstra
per start, independently of topocli's own search, so it can check it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from topocli.errors import InputError

BLOCKED = frozenset("@OTW")
"""MovingAI terrain that cannot be entered (out of bounds, trees, water); the rest is free
(the same rule as ``topocli.world.movingai``)."""


@dataclass(frozen=True)
class ScenRow:
    """One scenario: start and goal cells (column, row from the top) and the optimal length."""

    index: int
    bucket: int
    map: str
    width: int
    height: int
    start: tuple[int, int]
    goal: tuple[int, int]
    optimal: float

    def world_point(self, cell: tuple[int, int]) -> tuple[float, float]:
        """World coordinates of a cell's centre (``topocli.world.movingai``'s convention)."""
        return (cell[0] + 0.5, self.height - cell[1] - 0.5)


def read_scen(path: Path) -> list[ScenRow]:
    """Parse a ``.scen`` file; ``InputError`` naming the line for anything malformed."""
    try:
        lines = path.read_text(encoding="utf-8").splitlines()
    except OSError as exc:
        raise InputError(f"cannot read the scenario file ({exc.strerror})", file=str(path)) from None
    if not lines or not lines[0].strip().lower().startswith("version"):
        raise InputError("not a MovingAI scenario file: the first line must be 'version 1'", file=str(path))
    rows = []
    for number, line in enumerate(lines[1:], start=2):
        if not line.strip():
            continue
        parts = line.split("\t") if "\t" in line else line.split()
        try:
            if len(parts) != 9:
                raise ValueError
            b, w, h, sx, sy, gx, gy = (int(parts[i]) for i in (0, 2, 3, 4, 5, 6, 7))
            opt = float(parts[8])
            if not math.isfinite(opt):
                raise ValueError
        except ValueError:
            raise InputError("expected 9 fields: bucket map width height start_x start_y goal_x goal_y "
                             "optimal_length", file=str(path), field=f"line {number}") from None
        rows.append(ScenRow(len(rows), b, parts[1].strip(), w, h, (sx, sy), (gx, gy), opt))
    return rows


def write_scen(rows: list[ScenRow]) -> str:
    """The text of a ``.scen`` file holding ``rows`` (lengths with 8 decimals, as the benchmark)."""
    out = ["version 1"]
    for r in rows:
        out.append("\t".join(str(v) for v in (r.bucket, r.map, r.width, r.height, *r.start, *r.goal))
                   + f"\t{r.optimal:.8f}")
    return "\n".join(out) + "\n"


def read_map_grid(path: Path) -> np.ndarray:
    """Free-cell mask (rows from the top) of a MovingAI ``.map`` file."""
    lines = path.read_text(encoding="utf-8").splitlines()
    start = next(i for i, line in enumerate(lines) if line.strip().lower() == "map") + 1
    height = int(next(line.split()[1] for line in lines if line.lower().startswith("height")))
    grid = [line.rstrip("\n") for line in lines[start:start + height]]
    return np.array([[c not in BLOCKED for c in row] for row in grid], dtype=bool)


def octile_graph(free: np.ndarray):  # noqa: ANN201 - scipy.sparse.csr_matrix
    """Sparse graph of free cells (index row * width + col): 8-connected, no corner cutting."""
    from scipy.sparse import coo_matrix

    h, w = free.shape
    idx = np.arange(h * w).reshape(h, w)
    src, dst, cost = [], [], []
    for dr, dc in ((0, 1), (1, 0), (1, 1), (1, -1)):
        r0, r1 = max(0, -dr), h - max(0, dr)
        c0, c1 = max(0, -dc), w - max(0, dc)
        a = free[r0:r1, c0:c1] & free[r0 + dr:r1 + dr, c0 + dc:c1 + dc]
        if dr and dc:  # both cells the diagonal passes between must be free
            a = a & free[r0 + dr:r1 + dr, c0:c1] & free[r0:r1, c0 + dc:c1 + dc]
        s = idx[r0:r1, c0:c1][a]
        t = idx[r0 + dr:r1 + dr, c0 + dc:c1 + dc][a]
        src += [s, t]
        dst += [t, s]
        cost += [np.full(2 * len(s), math.sqrt(2.0) if dr and dc else 1.0)]
    n = h * w
    return coo_matrix((np.concatenate(cost), (np.concatenate(src), np.concatenate(dst))), shape=(n, n)).tocsr()


def optimal_lengths(free: np.ndarray, start: tuple[int, int]) -> np.ndarray:
    """Optimal octile (no corner cutting) length from cell ``start`` (col, row) to every cell,
    ``inf`` where unreachable; shape ``free.shape``."""
    from scipy.sparse.csgraph import dijkstra

    h, w = free.shape
    dist = dijkstra(octile_graph(free), indices=start[1] * w + start[0])
    return dist.reshape(h, w)


def make_rows(map_path: Path, count: int, seed: int, map_name: str | None = None) -> list[ScenRow]:
    """``count`` random start/goal pairs in one free component of a map, with their optimal
    lengths (seeded; bucket = floor(length / 4), as the benchmark's), sorted by bucket."""
    free = read_map_grid(map_path)
    h, w = free.shape
    rng = np.random.default_rng(seed)
    cells = np.argwhere(free)
    rows: list[ScenRow] = []
    while len(rows) < count:
        sr, sc = cells[rng.integers(len(cells))]
        dist = optimal_lengths(free, (int(sc), int(sr)))
        reach = np.argwhere(np.isfinite(dist) & (dist > 0))
        if not len(reach):
            continue
        gr, gc = reach[rng.integers(len(reach))]
        opt = float(dist[gr, gc])
        rows.append(ScenRow(0, int(opt // 4), map_name or map_path.name, w, h, (int(sc), int(sr)),
                            (int(gc), int(gr)), opt))
    rows.sort(key=lambda r: (r.bucket, r.optimal))
    return [ScenRow(i, r.bucket, r.map, r.width, r.height, r.start, r.goal, r.optimal) for i, r in enumerate(rows)]


def main(argv: list[str] | None = None) -> None:
    """``python -m topocli.batch.scen MAP COUNT SEED [MAP_NAME]``: print a .scen file."""
    import sys

    args = sys.argv[1:] if argv is None else argv
    path, count, seed = Path(args[0]), int(args[1]), int(args[2])
    sys.stdout.write(write_scen(make_rows(path, count, seed, args[3] if len(args) > 3 else None)))


if __name__ == "__main__":
    main()
