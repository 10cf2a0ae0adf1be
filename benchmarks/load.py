"""World load time (``load_world``) on four bundled maps: prints a table.

Each map is loaded once to warm caches and imports, then ``REPEAT`` times; the table gives the
median wall and CPU time of ``load_world`` and how many holes were found.
``maps/bench/random400_20.map`` is ``random400_20.yaml`` rasterized at 1 m (the 400x400 grid
map with 20 obstacles of issue 10). Run: ``python benchmarks/load.py`` (``make bench`` runs it).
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


def _median_times(fn) -> tuple[float, float]:
    """Median wall and CPU seconds of ``fn()`` (CPU time is steadier on a loaded machine)."""
    fn()
    wall, cpu = [], []
    for _ in range(REPEAT):
        t0, c0 = time.perf_counter(), time.process_time()
        fn()
        wall.append(time.perf_counter() - t0)
        cpu.append(time.process_time() - c0)
    return statistics.median(wall), statistics.median(cpu)


def main() -> None:
    print(f"{'map':34s} {'wall ms':>9s} {'cpu ms':>9s} {'holes':>6s} {'size':>9s}")
    for name in MAPS:
        path = ROOT / name
        wall, cpu = _median_times(lambda: load_world(path))
        w = load_world(path)
        size = f"{w.raster.shape[1]}x{w.raster.shape[0]}" if w.raster is not None else "vector"
        print(f"{name:34s} {wall * 1e3:9.1f} {cpu * 1e3:9.1f} {len(w.obstacles):6d} {size:>9s}")


if __name__ == "__main__":
    main()
