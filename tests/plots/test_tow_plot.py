"""The `tow` plots (Pillow): the command imports no matplotlib, and the PNGs show the footprints,
cables, robots, goal, phi and tension curves, aerial configurations and the coupler curve."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from PIL import Image

from topocli.plots.classes import TAB10, _rgb
from topocli.plots.tow import (AERIAL_PX, GREEN, OBSTACLE, RED, footprint_indices, render_aerial, render_coupler,
                               render_ground, render_phi)
from topocli.plots.trajectory import viridis
from topocli.tow.aerial_model import AerialRequest, AerialScene
from topocli.tow.ground_model import GroundRequest, GroundScene
from topocli.tow.scene import load_scene
from topocli.tow.solve import solve

ROOT = Path(__file__).resolve().parents[2]
TOW = ROOT / "maps" / "tow"


@pytest.fixture(scope="module")
def planned() -> Any:
    """A planned ground run round two obstacles (a goal footprint, a slack stretch)."""
    return solve(load_scene(TOW / "plan_obstacles.yaml", GroundScene), GroundRequest())


@pytest.fixture(scope="module")
def three() -> Any:
    return solve(load_scene(TOW / "three_robots.yaml", GroundScene), GroundRequest())


@pytest.fixture(scope="module")
def n2() -> Any:
    return solve(load_scene(TOW / "aerial_n2.yaml", AerialScene), AerialRequest())


@pytest.mark.parametrize("args", [["ground", "one_robot_line.yaml"], ["aerial", "aerial_n2.yaml"]])
def test_the_tow_command_with_its_plots_imports_no_matplotlib(tmp_path: Path, args: list[str]) -> None:
    # matplotlib's import and drawing were about 1.2 s of a 2.35 s `tow ground` run
    code = ("import sys\nfrom topocli.__main__ import main\n"
            "try:\n    main(sys.argv[1:])\nexcept SystemExit:\n    pass\n"
            "sys.stderr.write('\\nMODULES ' + ' '.join(sorted(sys.modules)))\n")
    out = tmp_path / "run"
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    cmd = [sys.executable, "-c", code, "tow", args[0], str(TOW / args[1]), "--out", str(out)]
    r = subprocess.run(cmd, capture_output=True, text=True, cwd=ROOT, env=env)
    line = [ln for ln in r.stderr.splitlines() if ln.startswith("MODULES ")]
    assert line, r.stderr
    mods = {m.split(".")[0] for m in line[-1].split()[1:]}
    pngs = ["plot.png", "phi.png"] if args[0] == "ground" else ["plot.png", "coupler.png"]
    assert (out / "plan.json").is_file()
    for name in pngs:
        assert Image.open(out / name).format == "PNG"
    assert "PIL" in mods and "matplotlib" not in mods


def _count(px: np.ndarray, colour: tuple[int, int, int]) -> int:
    return int(np.all(px.reshape(-1, 3) == colour, axis=1).sum())


def _png(path: Path) -> np.ndarray:
    img = Image.open(path)
    assert img.format == "PNG" and img.mode == "RGB"
    return np.asarray(img)


def test_the_ground_plot_shows_obstacles_footprints_robots_and_goal(tmp_path: Path, planned) -> None:
    out = tmp_path / "plot.png"
    render_ground(planned, out)
    px = _png(out)
    assert 500 <= px.shape[1] <= 800 and 400 <= px.shape[0] <= 700, px.shape
    assert len(np.unique(px.reshape(-1, 3), axis=0)) > 50  # blended footprints, text
    assert _count(px, _rgb(OBSTACLE)) > 5000  # the box and the disk
    assert _count(px, _rgb(RED)) > 100  # the goal footprint
    assert _count(px, _rgb(TAB10[0])) > 100  # the robot's dashed path and its end dot
    # each footprint's edge (and its cables) in its viridis colour: the first and the last
    n = len(planned.payload)
    idx = footprint_indices(n)
    assert len(idx) == 12 and idx[0] == 0 and idx[-1] == n - 1
    first, last = (tuple(c) for c in viridis(np.array([0.0, 1.0])).tolist())
    assert _count(px, first) > 30 and _count(px, last) > 30


def test_every_robot_has_its_colour_and_the_footprints_are_translucent(tmp_path: Path, three) -> None:
    out = tmp_path / "plot.png"
    render_ground(three, out)
    px = _png(out)
    for j in range(len(three.robots)):
        assert _count(px, _rgb(TAB10[j])) > 50, j
    # a footprint's fill: its colour at 25 % over white (so, light), not the opaque colour
    mid = px[px.shape[0] // 4: 3 * px.shape[0] // 4, px.shape[1] // 4: 3 * px.shape[1] // 4].reshape(-1, 3)
    tinted = (mid.min(axis=1) > 150) & (mid.max(axis=1) - mid.min(axis=1) > 10)
    assert tinted.sum() > 2000


def test_the_phi_plot_has_both_panels_with_a_curve_per_robot(tmp_path: Path, three) -> None:
    out = tmp_path / "phi.png"
    render_phi(three, out)
    px = _png(out)
    h = px.shape[0]
    for j in range(len(three.robots)):
        colour = _rgb(TAB10[j])
        assert _count(px[: h // 2], colour) > 100 and _count(px[h // 2:], colour) > 100, j


def test_the_aerial_plot_shows_robots_cables_and_payload(tmp_path: Path, n2) -> None:
    out = tmp_path / "plot.png"
    render_aerial(n2, out)
    px = _png(out)
    assert AERIAL_PX <= max(px.shape[:2]) <= AERIAL_PX + 120, px.shape
    assert _count(px, _rgb(GREEN)) > 40  # the two robots
    assert _count(px, _rgb(TAB10[0])) > 100  # the cables
    assert _count(px, _rgb(RED)) > 300  # the payload, 3 pixels wide


def test_the_inverse_problem_draws_every_sample_and_the_3d_scene_a_side_view(tmp_path: Path) -> None:
    path = solve(load_scene(TOW / "aerial_n2_path.yaml", AerialScene), AerialRequest())
    pose = solve(load_scene(TOW / "aerial_n3_pose.yaml", AerialScene), AerialRequest())
    assert path.mode == pose.mode == "inverse" and pose.dim == 3
    render_aerial(path, tmp_path / "path.png")
    render_aerial(pose, tmp_path / "pose.png")
    a, b = _png(tmp_path / "path.png"), _png(tmp_path / "pose.png")
    assert _count(a, _rgb(GREEN)) > 20 * len(path.inverse)  # a triangle per robot and sample
    assert _count(a, (0, 128, 0)) > 30  # the robots' paths, dotted "g"
    assert _count(b, _rgb(GREEN)) > 60 and _count(b, _rgb(RED)) > 100


def test_the_coupler_plot_marks_stable_and_unstable_equilibria(tmp_path: Path, n2) -> None:
    cnt = n2.equilibrium_counts
    assert cnt.get("stable", 0) >= 1 and cnt.get("unstable", 0) >= 1
    out = tmp_path / "coupler.png"
    render_coupler(n2, out)
    px = _png(out)
    assert _count(px, (0, 0, 0)) > 500  # the curve (and the text)
    assert _count(px, _rgb(GREEN)) > 40
    red = _count(px, _rgb(RED))
    # a filled diamond has many more red pixels than an open one
    only_stable = n2.model_copy(deep=True)
    only_stable.equilibria = [e for e in only_stable.equilibria if e.stable]
    render_coupler(only_stable, tmp_path / "stable.png")
    assert 0 < red - _count(_png(tmp_path / "stable.png"), _rgb(RED)) < 60
