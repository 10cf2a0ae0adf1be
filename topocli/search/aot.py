"""Compile the search kernel (``topocli.search.fast``) ahead of time: ``python -m topocli.search.aot``.

``make`` runs it (the warm-up target). numba's ``pycc`` compiles the very functions of ``fast``
(their Python source, ``py_func``) for the types of ``kernel.SIGNATURES`` into the extension
module ``topocli/search/_fast_aot*.so``, with the hash of the sources (``kernel.source_key``)
compiled in as ``source_key()``: ``kernel.load`` uses the module only while that hash matches,
so an edited ``fast.py`` falls back to numba's JIT until ``make`` rebuilds it. Importing the
module needs numpy only (numba's runtime, NRT, is compiled into it), which saves a command
numba's import and first dispatch (about 1 s CPU).

``pycc`` is marked pending deprecation in numba (0.68.1 here; its successor is not released):
``tests/search/test_aot.py`` checks that it still builds a module that gives the JIT's results,
and a failed build only leaves the JIT path (``make`` says so).

The module is compiled for a generic x86-64 CPU (pycc's default), so it runs wherever it is
copied; the kernel's float arithmetic is additions and comparisons (no fused multiply-add can
arise), so its floats are the JIT's bit for bit (tested).
"""

from __future__ import annotations

import os
import sys
import tempfile
from pathlib import Path

from topocli.search import kernel

_CODES = {"i8": "int64", "i4": "int32", "f8": "float64", "b1": "boolean"}


def numba_type(code: str):  # noqa: ANN201 - a numba type
    """The numba type of one code of ``kernel.SIGNATURES`` (``i8``, ``f8[]``, ``(i8 f8[])``...)."""
    from numba import types

    code = code.strip()
    if code.startswith("("):
        return types.Tuple([numba_type(c) for c in code[1:-1].split()])
    if code.endswith("[]"):
        return getattr(types, _CODES[code[:-2]])[::1]
    return getattr(types, _CODES[code])


def signature(name: str):  # noqa: ANN201 - a numba signature
    """The numba signature of kernel function ``name``."""
    args, ret = kernel.SIGNATURES[name]
    return numba_type(ret)(*[numba_type(a) for a in args.split()])


def build(out_dir: Path = kernel.HERE) -> Path:
    """Compile the AOT module into ``out_dir``; its path."""
    import numba.pycc.compiler
    from numba.pycc import CC

    from topocli.search import fast

    class _Flags(numba.pycc.compiler.Flags):
        """pycc's flags with the GIL released around each call, as ``nogil=True`` does for the
        JIT's ``step`` and ``grid_distances`` (every kernel function touches arrays only)."""

        def __init__(self, *args, **kwargs) -> None:
            super().__init__(*args, **kwargs)
            self.release_gil = True

    key = kernel.source_key()
    cc = CC(kernel.AOT_MODULE.rsplit(".", 1)[1])
    for name in kernel.SIGNATURES:
        cc.export(name, signature(name))(getattr(fast, name).py_func)
    exec(f"def source_key():\n    return {key}", ns := {})  # the hash, compiled in as a constant
    cc.export("source_key", "i8()")(ns["source_key"])
    plain = numba.pycc.compiler.Flags
    numba.pycc.compiler.Flags = _Flags
    try:
        with tempfile.TemporaryDirectory(dir=out_dir) as tmp:
            cc.output_dir = tmp
            cc.compile()
            built = Path(tmp) / cc.output_file
            path = out_dir / cc.output_file
            os.replace(built, path)  # whole, at once: a command starting meanwhile loads the old or the new
    finally:
        numba.pycc.compiler.Flags = plain
    return path

if __name__ == "__main__":
    try:
        path = build()
    except Exception as exc:  # noqa: BLE001 - any failure leaves the JIT path, said once
        sys.stderr.write(f"AOT kernel not built ({type(exc).__name__}: {exc}); the search uses numba's JIT\n")
        sys.exit(1)
    print(f"built {path}")
