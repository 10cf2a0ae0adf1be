"""No import cycles in trajectory/ and tow/: no function imports a sibling module (the old way of
dodging a cycle), and every module imports first in a fresh interpreter."""

from __future__ import annotations

import ast
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
PACKAGES = ("trajectory", "tow")
MODULES = sorted(f"topocli.{pkg}.{p.stem}" for pkg in PACKAGES for p in (ROOT / "topocli" / pkg).glob("*.py")
                 if p.stem != "__init__")


def _function_level_imports(path: Path) -> list[str]:
    found = []
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
            for inner in ast.walk(node):
                if isinstance(inner, ast.ImportFrom) and inner.module and inner.module.startswith("topocli."):
                    found.append(f"{node.name}: from {inner.module}")
                elif isinstance(inner, ast.Import):
                    found += [f"{node.name}: import {a.name}" for a in inner.names if a.name.startswith("topocli.")]
    return found


@pytest.mark.parametrize("pkg", PACKAGES)
def test_no_function_level_imports_of_topocli_modules(pkg: str) -> None:
    offenders = {p.name: _function_level_imports(p) for p in (ROOT / "topocli" / pkg).glob("*.py")}
    assert {k: v for k, v in offenders.items() if v} == {}


def test_every_module_imports_first_in_a_fresh_interpreter() -> None:
    code = ("import importlib, sys\n"
            "for name in sys.argv[1:]:\n"
            "    for m in [k for k in sys.modules if k.startswith('topocli')]:\n"
            "        del sys.modules[m]\n"
            "    importlib.import_module(name)\n")
    r = subprocess.run([sys.executable, "-c", code, *MODULES], capture_output=True, text=True, cwd=ROOT)
    assert r.returncode == 0, r.stderr[-2000:]
