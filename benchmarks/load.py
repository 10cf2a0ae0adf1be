"""World load time (``load_world``) on three bundled maps: prints a table.

Each map is loaded once to warm caches and imports, then ``REPEAT`` times; the table gives
the median wall time of ``load_world`` and of its hole extraction alone (grid maps), and
how many holes were found. Run: ``python benchmarks/load.py`` (``make bench`` runs it).
"""

from __future__ import annotations

import statistics
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from topocli.world.load import load_world  # noqa: E402

MAPS = ["maps/bench/random400_20.map", "maps/bench/random400_20.yaml", "maps/real/ros/willow-full.yaml", "maps/real/movingai/den312d.map"]
REPEAT = 5


def _median_time(fn) -> float:
    fn()
    times = []
    for _ in range(REPEAT):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return statistics.median(times)


def main() -> None:
    print(f"{'map':40s} {'load_world (ms)':>16s} {'holes':>6s} {'size':>10s}")
    for name in MAPS:
        path = ROOT / name
        t = _median_time(lambda: load_world(path))
        w = load_world(path)
        size = f"{w.raster.shape[1]}x{w.raster.shape[0]}" if w.raster is not None else "vector"
        print(f"{name:40s} {t * 1e3:16.1f} {len(w.obstacles):6d} {size:>10s}")


if __name__ == "__main__":
    main()
