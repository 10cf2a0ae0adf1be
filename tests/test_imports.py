"""The module import graph of topocli, built from the source (AST): no cycle among module-level
imports, no function-level ``topocli`` import that hides one, and every module imports first in a
fresh interpreter. Lazy imports of topocli modules are allowed (start-up speed: ``cli`` imports
the commands' libraries only when a command runs) as long as the module-level graph has no path
back, i.e. the import could be moved to the top without making a cycle."""

from __future__ import annotations

import ast
import functools
import subprocess
import sys
from pathlib import Path

import networkx as nx
import pytest

ROOT = Path(__file__).resolve().parents[1]


def _modules() -> dict[str, Path]:
    out = {}
    for p in sorted((ROOT / "topocli").rglob("*.py")):
        parts = list(p.relative_to(ROOT).with_suffix("").parts)
        if parts[-1] == "__init__":
            parts = parts[:-1]
        out[".".join(parts)] = p
    return out


MODULES = _modules()


def _targets(node: ast.Import | ast.ImportFrom, module: str) -> list[str]:
    """The topocli modules an import statement executes (parent packages included)."""
    names: list[str] = []
    if isinstance(node, ast.Import):
        names = [a.name for a in node.names]
    else:
        base = node.module or ""
        if node.level:
            pkg = module.split(".") if MODULES[module].name == "__init__.py" else module.split(".")[:-1]
            base = ".".join(pkg[:len(pkg) - node.level + 1] + ([base] if base else []))
        names = [f"{base}.{a.name}" if f"{base}.{a.name}" in MODULES else base for a in node.names]
    out = []
    for name in names:
        parts = name.split(".")
        out += [".".join(parts[:i]) for i in range(1, len(parts) + 1) if ".".join(parts[:i]) in MODULES]
    # A module's own parent packages are always imported before it runs: not an edge.
    return [t for t in out if t != module and not module.startswith(t + ".")]


def _imports(module: str) -> tuple[set[str], list[tuple[str, int]]]:
    """(module-level targets, [(function-level target, line)]); ``if __name__ == "__main__"``
    blocks are script code, not imports of the module."""
    top: set[str] = set()
    lazy: list[tuple[str, int]] = []

    def visit(node: ast.AST, in_function: bool) -> None:
        for child in ast.iter_child_nodes(node):
            if isinstance(child, ast.If) and ast.unparse(child.test) in ('__name__ == "__main__"',
                                                                         "__name__ == '__main__'"):
                continue
            if isinstance(child, (ast.Import, ast.ImportFrom)):
                for t in _targets(child, module):
                    if in_function:
                        lazy.append((t, child.lineno))
                    else:
                        top.add(t)
            visit(child, in_function or isinstance(child, (ast.FunctionDef, ast.AsyncFunctionDef, ast.Lambda)))

    visit(ast.parse(MODULES[module].read_text(encoding="utf-8")), False)
    return top, lazy


@functools.cache
def _graph() -> tuple[nx.DiGraph, dict[str, list[tuple[str, int]]]]:
    G = nx.DiGraph()
    lazy = {}
    for m in MODULES:
        top, lazy[m] = _imports(m)
        G.add_node(m)
        G.add_edges_from((m, t) for t in top)
    return G, lazy


def test_the_graph_sees_the_known_edges() -> None:
    # A check that finds nothing must be shown able to find something.
    G, lazy = _graph()
    assert G.has_edge("topocli.search.engine", "topocli.search.graph")
    assert G.has_edge("topocli.world", "topocli.world.model")  # a package __init__ re-export
    assert "topocli.search.kernel" in {t for t, _ in lazy["topocli.search.engine"]}
    assert "topocli.search.fast" in {t for t, _ in lazy["topocli.search.kernel"]}
    assert not G.has_edge("topocli.search.fast", "topocli.search.classes")  # only its __main__ block


def test_no_cycle_among_module_level_imports() -> None:
    G, _ = _graph()
    assert list(nx.simple_cycles(G)) == []


def test_no_function_level_import_hides_a_cycle() -> None:
    G, lazy = _graph()
    hidden = [f"{m}:{line} imports {t} in a function, and {t} reaches {m} at module level"
              for m, imports in lazy.items() for t, line in imports if nx.has_path(G, t, m)]
    assert hidden == []


# Lazy imports kept on purpose, for start-up time (issue 10), each with its reason.
START_UP_LAZY = {
    # the grid readers pull in scipy.ndimage; `validate` on a YAML world must not pay for it
    ("topocli.world.load", "topocli.world.movingai"),
    ("topocli.world.load", "topocli.world.map_server"),
}


@pytest.mark.parametrize("pkg", ["topology", "world", "trajectory", "tow", "separate"])
def test_library_packages_import_their_siblings_at_module_level(pkg: str) -> None:
    """The algorithm packages have no start-up concern: every topocli import is at the top."""
    _, lazy = _graph()
    found = {m: kept for m, imports in lazy.items() if m.startswith(f"topocli.{pkg}.")
             and (kept := [(t, line) for t, line in imports if (m, t) not in START_UP_LAZY])}
    assert found == {}


def test_every_module_imports_first_in_a_fresh_interpreter() -> None:
    # Each module is imported with no topocli module loaded before it (third-party ones stay
    # cached, which keeps this fast): an import order that only works from one entry point fails.
    code = ("import importlib, sys\n"
            "for name in sys.argv[1:]:\n"
            "    for m in [k for k in sys.modules if k == 'topocli' or k.startswith('topocli.')]:\n"
            "        del sys.modules[m]\n"
            "    importlib.import_module(name)\n")
    r = subprocess.run([sys.executable, "-c", code, *MODULES], capture_output=True, text=True, cwd=ROOT)
    assert r.returncode == 0, r.stderr[-2000:]
