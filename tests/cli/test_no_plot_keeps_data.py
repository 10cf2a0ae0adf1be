"""`--no-plot` and TOPOCLI_NO_PLOT skip the pictures only: the data files of a run (the
simulation's trajectory.npz, the explored maps) are still written."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]


def _run(args: list[str], out: Path, **env: str) -> set[str]:
    proc = subprocess.run([sys.executable, "-m", "topocli", *args, "--out", str(out)], cwd=ROOT,
                          env={**os.environ, **env}, capture_output=True, text=True)
    assert proc.returncode == 0, proc.stderr
    return {p.name for p in out.iterdir()}


def test_simulate_no_plot_writes_the_trajectory(tmp_path):
    files = _run(["separate", "maps/separate/fig6_17.yaml", "--simulate", "--no-plot"], tmp_path / "s")
    assert "trajectory.npz" in files and "plan.json" in files
    assert not {f for f in files if f.endswith((".png", ".gif"))}


def test_explore_under_no_plot_env_writes_the_explored_maps(tmp_path):
    files = _run(["explore", "maps/explore/fig4_1b.yaml", "--strategy", "both"], tmp_path / "e", TOPOCLI_NO_PLOT="1")
    assert {"map_topological.pgm", "map_topological.yaml", "map_frontier.pgm", "trajectory.npz"} <= files
    assert not {f for f in files if f.endswith((".png", ".gif"))}
