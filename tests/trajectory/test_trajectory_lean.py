"""What keeps `plan-trajectory` lean: no scipy in the corridor QP (Clarabel reads :class:`CSC`,
the equality parts are summed in CSR order), the Pillow plot, and the imports of the command."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import clarabel
import numpy as np
import scipy.sparse as sp
import yaml
from PIL import Image

from topocli.plots.classes import TAB10, _rgb
from topocli.plots.trajectory import VIRIDIS, plot_trajectories, viridis
from topocli.trajectory.model import TrajectoryRequest
from topocli.trajectory.planner import plan_trajectory
from topocli.trajectory.qp import Boundary, CorridorQP, Region, equality_system
from topocli.world.model import World

ROOT = Path(__file__).resolve().parents[2]


def _world() -> World:
    return World.model_validate(yaml.safe_load((ROOT / "maps/trajectory/fig3_6.yaml").read_text()))


def _qp() -> tuple[CorridorQP, np.ndarray]:
    box = Region(A=np.array([[1.0, 0], [-1, 0], [0, 1], [0, -1]]), b=np.array([10.0, 0, 10, 0]))
    low = Region(A=np.vstack([box.A, [[-1.0, 1.0]]]), b=np.append(box.b, 0.5))  # below y = x + 0.5
    bc = Boundary(start=np.array([1.0, 1.0]), goal=np.array([9.0, 9.0]), start_vel=np.zeros(2),
                  goal_vel=np.zeros(2))
    return CorridorQP([box, low, low, box], bc, 8, 2, 2), np.array([2.0, 3.0, 3.0, 2.0])


def test_clarabel_reads_csc_as_it_reads_a_scipy_csc_matrix():
    qp, T = _qp()
    P, A, b = qp.matrices(T)
    assert np.allclose(sp.csc_matrix(P.toarray()).toarray(), P.toarray())
    settings = clarabel.DefaultSettings()
    settings.verbose = False
    ours = clarabel.DefaultSolver(P, np.zeros(qp.nv), A, b, qp._cones, settings).solve()
    ref = clarabel.DefaultSolver(sp.csc_matrix((P.data, P.indices, P.indptr), shape=P.shape), np.zeros(qp.nv),
                                 sp.csc_matrix((A.data, A.indices, A.indptr), shape=A.shape), b, qp._cones,
                                 settings).solve()
    assert str(ours.status) == str(ref.status) and "Solved" in str(ours.status)
    assert np.array_equal(np.asarray(ours.x), np.asarray(ref.x))  # the same matrices, bit for bit
    # and the solution is a real one: every inequality row holds, the start is the start
    x = np.asarray(ours.x)
    assert np.all(qp._G @ x <= qp._h + 1e-7) and np.allclose(x[:2], [1.0, 1.0], atol=1e-7)


def test_equality_parts_are_summed_as_a_csr_matrix_sums_them():
    bc = Boundary(start=np.array([1.0, 1.0]), goal=np.array([9.0, 9.0]), start_vel=np.array([0.3, 0.0]),
                  goal_vel=np.zeros(2))
    eqs = equality_system(5, 8, np.array([1.7, 2.1, 0.9, 3.3, 2.0]), bc, 2)
    rng = np.random.default_rng(3)
    csr = sp.csr_matrix(eqs.parts)
    for _ in range(20):
        x, y = rng.normal(size=eqs.parts.shape[1]), rng.normal(size=eqs.parts.shape[0])
        assert np.array_equal(eqs.parts_times(x), csr @ x)
        assert np.array_equal(eqs.parts_t_times(y), csr.T @ y)
    # A is the sum of each row's parts (what miqp's SCIP model reads)
    A = np.zeros_like(eqs.A)
    for k, r in enumerate(eqs.part_row):
        A[r] += eqs.parts[k]
    assert np.array_equal(A, eqs.A) and A.shape[0] == len(eqs.b)


def test_viridis_is_matplotlibs_within_five_levels():
    from matplotlib import colormaps

    v = np.linspace(0, 1, 257)
    ref = np.rint(255 * colormaps["viridis"](v)[:, :3])
    assert np.abs(viridis(v).astype(int) - ref).max() <= 5
    assert np.array_equal(viridis(np.array([0.0, 1.0])), VIRIDIS[[0, -1]].astype(np.uint8))


def test_the_plot_draws_every_class_its_speed_and_its_anytime_curve(tmp_path):
    world = _world()
    res = plan_trajectory(world, TrajectoryRequest(class_spec="all", k=2, qp_budget=8))
    assert len(res.trajectories) == 2
    out = tmp_path / "plot.png"
    plot_trajectories(world, res, out)
    img = np.asarray(Image.open(out).convert("RGB"))
    third = img.shape[1] // 3
    left, mid, right = img[:, :third], img[:, third: 2 * third], img[:, 2 * third:]

    def count(part: np.ndarray, rgb) -> int:  # noqa: ANN001
        return int(np.all(part == np.asarray(rgb), axis=-1).sum())

    for i in range(2):  # each class's colour on the class panel and on the anytime panel
        assert count(left, _rgb(TAB10[i])) > 200 and count(right, _rgb(TAB10[i])) > 50
    speeds = {tuple(c) for c in viridis(np.linspace(0, 1, 600)).tolist()}
    mid_colours = {tuple(c) for c in np.unique(mid.reshape(-1, 3), axis=0).tolist()}
    assert len(speeds & mid_colours) > 50  # the speed-coloured curves and the colour bar
    assert count(left, _rgb(TAB10[2])) > 0  # the start marker (green)


def test_plan_trajectory_imports_neither_numba_matplotlib_cvxpy_nor_scipy(tmp_path):
    code = ("import sys\nfrom topocli.__main__ import main\n"
            "try:\n    main(sys.argv[1:])\nexcept SystemExit:\n    pass\n"
            "sys.stderr.write('\\nMODULES ' + ' '.join(sorted({m.split('.')[0] for m in sys.modules})))\n")
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    out = tmp_path / "run"
    r = subprocess.run([sys.executable, "-c", code, "plan-trajectory", "maps/trajectory/fig3_6.yaml", "--class",
                        "all", "-k", "2", "--qp-budget", "6", "--out", str(out)], capture_output=True, text=True,
                       cwd=ROOT, env=env)
    mods = set([ln for ln in r.stderr.splitlines() if ln.startswith("MODULES ")][-1].split()[1:])
    assert (out / "plan.json").is_file() and (out / "plot.png").stat().st_size > 10_000
    heavy = {"numba", "matplotlib", "cvxpy", "scipy"}
    assert not mods & heavy, sorted(mods & heavy)
