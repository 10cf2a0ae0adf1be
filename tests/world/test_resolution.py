"""A grid resolution outside what the workspace allows is bad input for classes and validate:
exit 2, one line naming --resolution and the range that works, nothing else on stderr."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

from topocli.errors import InputError
from topocli.world.grid import check_resolution
from topocli.world.load import load_world

ROOT = Path(__file__).resolve().parents[2]


def run(*args: str) -> subprocess.CompletedProcess:
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    return subprocess.run([sys.executable, "-m", "topocli", *args], capture_output=True, text=True, cwd=ROOT,
                          env=env, timeout=120)


@pytest.mark.parametrize("command", ["classes", "validate"])
@pytest.mark.parametrize("world", ["maps/single_obstacle.yaml", "maps/two_blocks.yaml"])
def test_a_resolution_coarser_than_the_workspace_is_bad_input(tmp_path, command, world):
    out = tmp_path / "run"
    extra = ["--no-plot", "--out", str(out)] if command == "classes" else []
    r = run(command, world, "--resolution", "1e308", *extra)
    assert r.returncode == 2, (r.returncode, r.stderr)
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1, r.stderr  # no RuntimeWarning from shapely, no traceback
    assert "--resolution" in lines[0] and "too coarse" in lines[0] and " to " in lines[0]
    assert not out.exists()


def test_the_range_is_the_workspace_s():
    world = load_world(ROOT / "maps/single_obstacle.yaml")  # 8 x 8 m
    check_resolution(world, 4.0, option=True)  # two cells a side: fine
    check_resolution(world, 8 / 5000, option=True)
    with pytest.raises(InputError, match="too coarse") as ei:
        check_resolution(world, 4.01, option=True)
    assert ei.value.field == "--resolution" and "0.0016 to 4 m" in ei.value.hint
    with pytest.raises(InputError, match="more than 5000") as ei:
        check_resolution(world, 8 / 5001, option=False)
    assert ei.value.field == "grid.resolution"
