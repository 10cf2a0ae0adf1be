"""The `separate --teams` plot and animation (Pillow): the command imports no matplotlib, the PNG
shows baskets, objects, cables and paths, and the GIF has one frame per round."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import yaml
from PIL import Image

from topocli.plots.classes import KIND_COLOURS, _faded, _rgb
from topocli.plots.separate import MARGIN
from topocli.plots.teams import (CABLE, GIF_MAP_PX, NOW_ALPHA, PATH_ALPHA, PATHS, PNG_MAP_PX, WORKSPACE_FILL,
                                 animate_teams, plot_teams)
from topocli.teams.models import TeamsResult, TransportDynamics
from topocli.teams.solve import solve
from topocli.world.model import World

ROOT = Path(__file__).resolve().parents[2]
SMALL = ROOT / "maps" / "separate" / "teams_small.yaml"
RED, BLUE = _rgb(KIND_COLOURS["red"]), _rgb(KIND_COLOURS["blue"])


@pytest.fixture(scope="module")
def small() -> tuple[World, TeamsResult]:
    world = World.model_validate(yaml.safe_load(SMALL.read_text()))
    result = solve(world)
    assert result.status == "complete" and result.totals.rounds >= 2
    return world, result


@pytest.mark.parametrize("animate", [False, True])
def test_the_teams_command_with_its_plot_imports_no_matplotlib(tmp_path: Path, animate: bool) -> None:
    # matplotlib's import alone was about 0.6 s of a 2 s run (fig6_21), its animation 3 s more
    code = ("import sys\nfrom topocli.__main__ import main\n"
            "try:\n    main(sys.argv[1:])\nexcept SystemExit:\n    pass\n"
            "sys.stderr.write('\\nMODULES ' + ' '.join(sorted(sys.modules)))\n")
    out = tmp_path / "run"
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    args = ["separate", str(SMALL), "--teams", "--out", str(out)] + (["--animate"] if animate else [])
    r = subprocess.run([sys.executable, "-c", code, *args], capture_output=True, text=True, cwd=ROOT, env=env)
    line = [ln for ln in r.stderr.splitlines() if ln.startswith("MODULES ")]
    assert line, r.stderr
    mods = {m.split(".")[0] for m in line[-1].split()[1:]}
    assert (out / "plan.json").is_file() and (out / "plot.png").stat().st_size > 10_000
    assert (out / "animation.gif").is_file() == animate
    assert "PIL" in mods and "matplotlib" not in mods


def _count(px: np.ndarray, colour: tuple[int, int, int]) -> int:
    return int(np.all(px.reshape(-1, 3) == colour, axis=1).sum())


def _near(px: np.ndarray, colour: tuple[int, int, int], tol: int) -> int:
    """Pixels within ``tol`` of ``colour`` in every channel (blended strokes)."""
    return int((np.abs(px.reshape(-1, 3).astype(int) - colour).max(axis=1) <= tol).sum())


def test_the_plot_shows_baskets_objects_cables_and_paths(tmp_path: Path, small) -> None:
    world, result = small
    out = tmp_path / "plot.png"
    plot_teams(result, world, out)
    img = Image.open(out)
    assert img.format == "PNG" and img.mode == "RGB"
    assert PNG_MAP_PX <= max(img.size) <= PNG_MAP_PX + 120 and min(img.size) >= 400, img.size
    px = np.asarray(img)
    assert len(np.unique(px.reshape(-1, 3), axis=0)) > 30  # text, blended fills and strokes
    # baskets outlined and objects filled in their colours
    assert _count(px, RED) > 200 and _count(px, BLUE) > 200
    assert _count(px, _rgb(CABLE)) > 20  # the last round's cable, full strength
    assert _near(px, _faded(PATHS, PATH_ALPHA), 2) > 50  # the paths, magenta over white
    assert _near(px, _faded(WORKSPACE_FILL, NOW_ALPHA), 2) > 100  # the last round's workspace, yellow


def test_the_animation_has_one_frame_per_round(tmp_path: Path, small) -> None:
    world, result = small
    out = tmp_path / "animation.gif"
    animate_teams(result, world, out)
    img = Image.open(out)
    assert img.format == "GIF" and img.n_frames == result.totals.rounds + 1
    assert img.info.get("loop") == 0 and img.info.get("duration") == 500  # 2 frames a second
    assert GIF_MAP_PX <= max(img.size) <= GIF_MAP_PX + 120, img.size
    frames = []
    for k in range(img.n_frames):
        img.seek(k)
        frames.append(np.asarray(img.convert("RGB")))
    for f in frames:
        assert len(np.unique(f.reshape(-1, 3), axis=0)) > 10
        assert _count(f, RED) > 100 and _count(f, BLUE) > 100
    assert _count(frames[0], _rgb(CABLE)) == 0  # round 0: no cable yet
    assert all(_count(f, _rgb(CABLE)) > 20 for f in frames[1:])
    assert not np.array_equal(frames[0], frames[-1])


def test_with_dynamics_the_objects_are_where_the_simulation_left_them(tmp_path: Path, small) -> None:
    world, result = small
    result = result.model_copy(deep=True)
    first = next(r for t in result.teams for r in t.history if r.round == 1)
    moved = first.enclosed[0]
    kind = next(o.kind for o in result.objects if o.id == moved)
    spot = (world.workspace.xmin + 2.0, world.workspace.ymax - 2.0)  # an empty corner
    first.dynamics = TransportDynamics(simulated=1.0, finished=True, carried_out=[], others_moved=[],
                                       positions={moved: spot})
    out = tmp_path / "plot.png"
    plot_teams(result, world, out)
    px = np.asarray(Image.open(out))
    ws = world.workspace
    # the map area starts after the margins; its longer side is PNG_MAP_PX
    scale = PNG_MAP_PX / max(ws.width, ws.height)
    x = round(MARGIN[0] + (spot[0] - ws.xmin) * scale)
    y = round(MARGIN[1] + (ws.ymax - spot[1]) * scale)
    assert tuple(px[y, x]) == _rgb(KIND_COLOURS[kind])
