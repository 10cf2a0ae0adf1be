"""The compiled search kernel, from wherever it loads fastest: ahead of time or numba's JIT.

``topocli.search.fast`` is the one source of the kernel. ``make`` also compiles it ahead of time
(``python -m topocli.search.aot``, numba's ``pycc``) into the extension module ``_fast_aot``
next to this file, keyed on a hash of ``fast.py``, ``codes.py``, this file (the exported
signatures below) and numpy's version. :func:`load` returns that module when it is present and
built from these very sources: importing it needs numpy only, not numba (about 1 s CPU of
numba's import, registries and runtime saved per command). Otherwise, silently, ``fast``
itself (numba's JIT, its on-disk cache). Both run the same code and give the same results
(tested).

This module imports no numba, so the engine can decide which kernel to use without it.
"""

from __future__ import annotations

import hashlib
import importlib
import os
from pathlib import Path
from types import SimpleNamespace
from typing import Any

import numpy as np

from topocli.search.codes import CHUNK, ENDED, FOUND, FRONTIER, PAUSED  # noqa: F401 - the kernel's codes


#: Every function of ``fast`` the engine calls, with its argument and return types in numba's
#: notation (``X[]``: a C-contiguous 1-d array of dtype X). ``pycc`` compiles each for exactly
#: these types; the AOT wrappers convert their arguments to them (an array of another dtype would
#: otherwise be read as raw memory of this one). The state arrays, which ``step`` changes in
#: place, come from ``new_state`` with these dtypes, so they pass through uncopied.
_STATE = "i8[] i8[] i8[] i8[] i8[] i8[] i8[] i8[] i8[] i4[] i8[] i8[]"
SIGNATURES: dict[str, tuple[str, str]] = {
    "new_state": ("i8 i8 b1 i8 i8[] i8[] b1 i8[] i8[] f8[] b1 i8[] i8[]", f"({_STATE})"),
    "step": ("i8[] i8[] f8[] i8[] i8[] i8[] f8[] b1[] i8[] i8[] i8[] i8[] b1[] i8 i8 i8 i8 b1 b1 i8 f8 b1 b1 i8 f8 "
             + _STATE, f"(i8 f8 i8 i8 i8[] {_STATE})"),
    "grid_distances": ("i8[] i8[] f8[] i8[]", "f8[]"),
    "grid_distances_until": ("i8[] i8[] f8[] i8[] i8[]", "f8[]"),
    "word_array": ("i8 i8[]", "i8[]"),
    "vector_array": ("i8 i8[] i8", "i8[]"),
}
AOT_MODULE = "topocli.search._fast_aot"
HERE = Path(__file__).resolve().parent


def source_key() -> int:
    """The hash the AOT module must carry (63 bits): of ``fast.py``, ``codes.py`` and this file,
    and of numpy's version (the module is built against numpy's C API). Raises OSError when a
    source is not there to read."""
    h = hashlib.sha256(np.__version__.encode())
    for name in ("fast.py", "codes.py", "kernel.py"):
        h.update((HERE / name).read_bytes())
    return int.from_bytes(h.digest()[:8], "little") >> 1


def _converter(spec: str):  # noqa: ANN202 - a function converting one argument
    if spec.endswith("[]"):
        dtype = np.dtype({"b1": np.bool_}.get(spec[:-2], spec[:-2]))
        return lambda a: np.ascontiguousarray(a, dtype=dtype)
    return lambda a: a


def _wrapped(fn, spec: str):  # noqa: ANN001, ANN202 - an AOT function and its argument types
    convert = [_converter(s) for s in spec.split()]

    def call(*args: Any) -> Any:
        if len(args) != len(convert):
            raise TypeError(f"{fn.__name__} takes {len(convert)} arguments ({len(args)} given)")
        return fn(*(c(a) for c, a in zip(convert, args)))

    call.__name__ = call.__qualname__ = fn.__name__
    call.__doc__ = fn.__doc__
    return call


_loaded: dict[str, Any] = {}


def aot_module(expected: int | None = None) -> Any | None:
    """The AOT-compiled kernel (its functions taking ``SIGNATURES``' types), or None when it is
    absent, fails to load, or was built from other sources than these (``expected``: the key to
    match, default :func:`source_key`). ``TOPOCLI_KERNEL=jit`` refuses it (tests, comparisons)."""
    if os.environ.get("TOPOCLI_KERNEL") == "jit":
        return None
    if expected is None and "aot" in _loaded:
        return _loaded["aot"]
    try:
        mod = importlib.import_module(AOT_MODULE)
        key = int(mod.source_key())
        want = source_key() if expected is None else expected
    except (ImportError, AttributeError, OSError):
        return None
    ns = None
    if key == want:
        ns = SimpleNamespace(**{name: _wrapped(getattr(mod, name), args) for name, (args, _) in SIGNATURES.items()},
                             aot=True)
    if expected is None:
        _loaded["aot"] = ns
    return ns


def load() -> Any:
    """The kernel's functions (``SIGNATURES``' names): the AOT module when usable, else
    ``topocli.search.fast`` (numba's JIT; raises ImportError without numba). Loaded once."""
    if "kernel" not in _loaded:
        mod = aot_module()
        if mod is None:
            from topocli.search import fast  # the AOT module is missing or stale

            mod = fast
        _loaded["kernel"] = mod
    return _loaded["kernel"]


def available() -> bool:
    """Whether the compiled engine can run: the AOT module is usable, or numba importable."""
    if "kernel" in _loaded or aot_module() is not None:
        return True
    try:
        import numba  # noqa: F401  (heavy: imported only when a search asks)
    except ImportError:
        return False
    return True


def uses_aot() -> bool:
    """Whether :func:`load` gives (or would give) the AOT module."""
    return getattr(load(), "aot", False) if "kernel" in _loaded else aot_module() is not None


def frontier(scal: np.ndarray) -> float:
    """The f at which ``step`` paused (PAUSED), from the state's counters ``scal``."""
    return float(scal.view(np.float64)[FRONTIER])


def flat_letters(mapping: dict[int, tuple[int, ...]], size: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """A dict key -> letters as (index per key or -1, ptr, values) arrays."""
    idx = np.full(size, -1, dtype=np.int64)
    ptr = [0]
    vals: list[int] = []
    for i, (key, word) in enumerate(mapping.items()):
        idx[key] = i
        vals.extend(word)
        ptr.append(len(vals))
    return idx, np.asarray(ptr, dtype=np.int64), np.asarray(vals, dtype=np.int64)


def flat_words(words: list[tuple[int, ...]]) -> tuple[np.ndarray, np.ndarray]:
    """Words as (ptr, values) arrays: word i is ``values[ptr[i]:ptr[i + 1]]``."""
    ptr = [0]
    vals: list[int] = []
    for w in words:
        vals.extend(w)
        ptr.append(len(vals))
    return np.asarray(ptr, dtype=np.int64), np.asarray(vals, dtype=np.int64)
