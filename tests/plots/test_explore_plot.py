"""The `explore` plots and GIF (Pillow): the command imports no matplotlib, the PNGs show the
occupancy shades, paths and robots, the coverage plot every strategy's curve, and the GIF one
frame per ``--frame-every`` iterations."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from topocli.explore.known import load_explore_world
from topocli.explore.model import ExploreRequest
from topocli.explore.solve import solve
from topocli.plots.classes import TAB10, _rgb
from topocli.plots.explore import (_LUT, _ROBOT_COLOURS, GRID, OUTLINE, PLANNED, plot_coverage, plot_final,
                                   plot_snapshots, write_gif)
from topocli.explore.occupancy import FREE, OBSTACLE, UNKNOWN

ROOT = Path(__file__).resolve().parents[2]
BOX = (Path(__file__).resolve().parents[2] / "maps" / "explore" / "box.yaml").read_text()
FRAME_EVERY = 7
YELLOW, WHITE, BLACK = (tuple(int(v) for v in _LUT[s]) for s in (UNKNOWN, FREE, OBSTACLE))


@pytest.fixture(scope="module")
def box(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, object]:
    path = tmp_path_factory.mktemp("w") / "box.yaml"
    path.write_text(BOX)
    world, known = load_explore_world(path)
    req = ExploreRequest(strategy="both", range=2.5, beams=120, max_iterations=400, animate=True,
                         frame_every=FRAME_EVERY)
    return path, solve(world, req, known)


@pytest.mark.parametrize("animate", [False, True])
def test_the_explore_command_with_its_plots_imports_no_matplotlib(tmp_path: Path, box, animate: bool) -> None:
    code = ("import sys\nfrom topocli.__main__ import main\n"
            "try:\n    main(sys.argv[1:])\nexcept SystemExit:\n    pass\n"
            "sys.stderr.write('\\nMODULES ' + ' '.join(sorted(sys.modules)))\n")
    out = tmp_path / "run"
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    args = ["explore", str(box[0]), "--range", "2.5", "--beams", "120", "--max-iterations", "400",
            "--out", str(out)] + (["--animate"] if animate else [])
    r = subprocess.run([sys.executable, "-c", code, *args], capture_output=True, text=True, cwd=ROOT, env=env)
    line = [ln for ln in r.stderr.splitlines() if ln.startswith("MODULES ")]
    assert line, r.stderr
    mods = {m.split(".")[0] for m in line[-1].split()[1:]}
    assert (out / "plan.json").is_file()
    for name in ("plot.png", "coverage.png", "snapshots.png"):
        assert (out / name).stat().st_size > 3_000, name
    assert (out / "explore.gif").is_file() == animate
    assert "PIL" in mods and "matplotlib" not in mods


def _count(px: np.ndarray, colour: tuple[int, int, int], tol: int = 0) -> int:
    return int((np.abs(px.reshape(-1, 3).astype(int) - colour).max(axis=1) <= tol).sum())


def test_the_final_map_shows_shades_paths_and_robots(tmp_path: Path, box) -> None:
    run = box[1]
    out = tmp_path / "plot.png"
    plot_final(run, out)
    img = Image.open(out)
    assert img.format == "PNG" and img.mode == "RGB"
    assert img.width > 1.8 * img.height  # one panel per strategy, side by side
    px = np.asarray(img)
    assert _count(px, BLACK) > 2_000  # the obstacle (and the traversed paths, the axes)
    assert _count(px, WHITE) > 50_000
    for k in range(2):  # both robots' dots
        assert _count(px, _rgb(_ROBOT_COLOURS[k])) > 20
    assert _count(px, _rgb(OUTLINE)) > 50  # the true obstacle's outline


def test_the_coverage_plot_has_both_curves_grid_and_legend(tmp_path: Path, box) -> None:
    out = tmp_path / "coverage.png"
    plot_coverage(box[1], out)
    px = np.asarray(Image.open(out))
    assert _count(px, _rgb(TAB10[0])) > 100 and _count(px, _rgb(TAB10[1])) > 100  # two strategies
    assert _count(px, GRID) > 500
    assert len(np.unique(px.reshape(-1, 3), axis=0)) > 20  # text, anti-aliased


def test_the_snapshots_show_unknown_cells_and_planned_paths(tmp_path: Path, box) -> None:
    run = box[1]
    out = tmp_path / "snapshots.png"
    plot_snapshots(run, out)
    img = Image.open(out)
    assert img.width > img.height  # 4 columns, 2 rows
    px = np.asarray(img)
    assert _count(px, YELLOW) > 5_000  # the first cycles know little
    assert _count(px, _rgb(PLANNED)) > 50


def test_the_gif_has_one_frame_per_frame_every_iterations(tmp_path: Path, box) -> None:
    run = box[1]
    out = tmp_path / "explore.gif"
    write_gif(run, out)
    img = Image.open(out)
    want = max(len(r.frames) for r in run.records.values())
    iterations = max(s.iterations for s in run.result.strategies.values())
    assert want == iterations // FRAME_EVERY  # after iterations k * FRAME_EVERY, k >= 1
    assert img.format == "GIF" and img.n_frames == want and img.info.get("duration") == 80
    assert img.size == (2 * 360, round(360 * 4 / 6))  # two tiles 360 wide, the map's aspect
    frames = []
    for k in range(img.n_frames):
        img.seek(k)
        frames.append(np.asarray(img.convert("RGB")))
    for f in frames:
        assert _count(f, (214, 39, 40), 2) >= 2 * 25 * (360 / 60) ** 2 // 4  # the robots' red squares
        assert _count(f, BLACK, 2) > 0
    assert _count(frames[0], YELLOW, 2) > _count(frames[-1], YELLOW, 2) + 10_000  # the map fills in
