"""The ahead-of-time compiled kernel (``search.aot``, numba's pycc): built from the one source
``fast.py``, used when current, refused when stale, and equal to numba's JIT bit for bit."""

from __future__ import annotations

import math
import os
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from topocli.search import fast, kernel
from topocli.search.classes import build_graph
from topocli.search.engine import AugmentedSearch, Bound
from topocli.world.load import load_world

ROOT = Path(__file__).resolve().parents[2]
AOT = kernel.aot_module()


def needs_aot() -> None:
    """Skip without a current AOT module, except under ``make test`` (which builds it: there a
    missing or stale module is a failure)."""
    if AOT is None:
        if os.environ.get("TOPOCLI_REQUIRE_AOT"):
            pytest.fail("no current AOT kernel: `python -m topocli.search.aot` failed or was not run")
        pytest.skip("no current AOT kernel (run `make` or `python -m topocli.search.aot`)")


def test_the_kernel_in_use_is_the_aot_module_when_built():
    needs_aot()
    assert kernel.uses_aot() and kernel.load().aot


def test_a_stale_or_foreign_module_is_refused():
    needs_aot()
    assert kernel.aot_module(expected=kernel.source_key() + 1) is None
    assert kernel.aot_module(expected=kernel.source_key()) is not None


def test_an_edited_kernel_source_falls_back_to_the_jit(tmp_path):
    # a copy of the package whose fast.py differs by one comment from what the module was built from
    needs_aot()
    shutil.copytree(ROOT / "topocli", tmp_path / "topocli", ignore=shutil.ignore_patterns("__pycache__"))
    src = tmp_path / "topocli" / "search" / "fast.py"
    src.write_text(src.read_text() + "\n# edited\n")
    code = ("import sys\nfrom topocli.search import kernel\nassert kernel.aot_module() is None\n"
            "assert 'numba' not in sys.modules\nk = kernel.load()\n"
            "assert k.__name__ == 'topocli.search.fast' and not kernel.uses_aot(), k\n"
            "assert 'numba' in sys.modules\n")
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=tmp_path,
                       env=dict(os.environ, PYTHONPATH=str(tmp_path)))
    assert r.returncode == 0, r.stderr


def test_wrong_dtypes_are_converted_not_read_as_raw_memory():
    # pycc checks only an array's item size: the wrappers convert, so int32, float and strided
    # arrays give the JIT's distances
    needs_aot()
    graph = build_graph(load_world(ROOT / "maps/two_blocks.yaml"), None, None, 0.0)
    mask, offs, costs = graph.kernel_arrays()[:3]
    src = np.asarray([int(np.flatnonzero(graph.free)[0])])
    ref = fast.grid_distances(mask, offs, costs, src.astype(np.int64))
    got = AOT.grid_distances(mask.astype(np.int32), offs.astype(np.float64), np.repeat(costs, 2)[::2],
                             src.astype(np.int32))
    np.testing.assert_array_equal(got, ref)
    with pytest.raises(TypeError):
        AOT.grid_distances(mask, offs, costs)


def run(graph, s, goals, kern, **kw):
    """Everything a search reports with kernel ``kern``: classes (exact floats), counters, the
    frontier at each pause and the per-cell counts."""
    saved = kernel._loaded.get("kernel")
    kernel._loaded["kernel"] = kern
    try:
        S = AugmentedSearch(graph, s, goals, engine="compiled", count_cells=True, **kw)
        name = S.table.word if kw.get("invariant", "homotopy") == "homotopy" else S.table.vector
        out = []
        for f in S:
            if f is None:  # paused: raise the live bound past the frontier
                out.append(("pause", S.frontier))
                kw["bound"].value = S.frontier + 3.0
                continue
            out.append((f.cost, name(f.signature_id), f.goal, f.group, f.signature, tuple(f.vertices)))
        st = S.stats
        return out, (st.expanded, st.pushed, st.pruned, st.truncated, st.exhausted, st.max_cost_reached,
                     st.found), np.asarray(S.cell_counts).tolist()
    finally:
        if saved is None:
            kernel._loaded.pop("kernel", None)
        else:
            kernel._loaded["kernel"] = saved


CASES = [
    ("maps/bench/random400_20.yaml", dict(k=20)),
    ("maps/bench/random400_20.yaml", dict(k=12, invariant="homology")),
    ("maps/bench/random400_20.yaml", dict(k=4, no_repeat=True, max_states=40_000)),
    ("maps/fig2_3.yaml", dict(k=6, exclude=frozenset({()}))),
    ("maps/fig2_3.yaml", dict(k=None, target=(1, 0, 0), invariant="homology")),
    ("maps/real/movingai/den312d.map", dict(k=15, invariant="homology")),
    ("maps/real/movingai/maze-32-32-2.map", dict(k=40)),
    ("maps/two_blocks.yaml", dict(k=10, bound="live", resumable=True)),
    ("maps/two_blocks.yaml", dict(k=8, class_key="group", invariant="homology", groups=True)),
]


@pytest.mark.parametrize("path,opts", CASES)
def test_aot_and_jit_give_the_same_search_to_the_last_bit(path, opts):
    needs_aot()
    world = load_world(ROOT / path)
    graph = build_graph(world, None, None, 0.0)
    free = np.flatnonzero(graph.free)
    if world.robots:
        s, g = graph.vertex_at(world.robots[0].start), graph.vertex_at(world.robots[0].goal)
    else:
        s, g = int(free[len(free) // 7]), int(free[-1])
    goals = [g]
    opts = dict(opts)
    if opts.pop("groups", False):  # two goals, one group compared modulo the all-ones vector
        goals = [g, int(free[len(free) // 2])]
        opts.update(goal_groups=[0, 1], group_modulo_ones=[False, True])
    results = []
    for kern in (AOT, fast):
        kw = dict(opts)
        if kw.get("bound") == "live":
            kw["bound"] = Bound(0.0)
        results.append(run(graph, s, goals, kern, **kw))
    assert results[0][0], "the search found nothing"
    assert results[0] == results[1]


def test_the_heuristic_distances_are_bit_identical():
    needs_aot()
    for name in ("maps/bench/random400_20.yaml", "maps/real/movingai/den312d.map"):
        graph = build_graph(load_world(ROOT / name), None, None, 0.0)
        mask, offs, costs = graph.kernel_arrays()[:3]
        free = np.flatnonzero(graph.free)
        src = free[[0, len(free) // 3]].astype(np.int64)
        full = AOT.grid_distances(mask, offs, costs, src)
        assert np.isfinite(full).sum() > 1000 and not math.isnan(full.sum())
        np.testing.assert_array_equal(full, fast.grid_distances(mask, offs, costs, src))
        tg = free[-5:].astype(np.int64)
        np.testing.assert_array_equal(AOT.grid_distances_until(mask, offs, costs, src, tg),
                                      fast.grid_distances_until(mask, offs, costs, src, tg))


@pytest.mark.slow
def test_pycc_still_builds_the_module_from_fast_py(tmp_path):
    # pycc is pending deprecation in numba: a fresh build into a scratch folder must still work
    # and carry the sources' hash
    from topocli.search import aot

    path = aot.build(tmp_path)
    code = ("import importlib.util, sys\n"
            f"spec = importlib.util.spec_from_file_location('_fast_aot', {str(path)!r})\n"
            "m = importlib.util.module_from_spec(spec); spec.loader.exec_module(m)\n"
            "print(m.source_key()); assert 'numba' not in sys.modules\n")
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    assert int(r.stdout) == kernel.source_key()
