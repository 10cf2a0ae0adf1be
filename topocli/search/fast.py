"""The compiled kernel of ``topocli.search.engine.AugmentedSearch`` (numba): the same algorithm,
state encoding, tie-breaking, equal-f stack, class keys, bounds and per-vertex pruning as the
Python reference ``AugmentedSearch._run_python``, over flat arrays, for homotopy (a word trie)
and homology (H vectors interned by hash with probing). Tests check both engines agree.

Why by hand and compiled: this loop is the whole cost of `topocli classes`, and pure Python
tops out near 100,000 expansions per second; no library offers A* over a lazily built product
graph with interned words. The search state, made by ``new_state``, is a tuple of plain numpy
arrays and nothing else (so that the same source also compiles ahead of time into an extension
module that needs no numba to run, ``topocli.search.aot``): the signature table, hash maps of
open addressing for the trie's children, the H vectors, the classes seen and the excluded ones,
g and parents in their own table (see ``_slot``), the open list in a 4-ary heap (see
``_heap_push``) and the equal-f stack. ``step`` runs until a class is found, the bound pauses or
ends the search, the budget or the graph is exhausted, or ``chunk_mask + 1`` expansions have
passed (so the caller can re-read a live bound and report progress), and returns the state
(arrays that grew are new objects) to call it again with.
The JIT-compiled code is cached on disk (``cache=True``), so only the first run pays for it.
"""

from __future__ import annotations

import heapq
import sys
import threading
from contextlib import contextmanager
from importlib.abc import MetaPathFinder

import numpy as np


class _NoScipyLinalgHere(MetaPathFinder):
    """Refuses ``scipy.linalg`` to one thread while numba loads its array registries."""

    def __init__(self) -> None:
        self.thread = threading.get_ident()

    def find_spec(self, name, path=None, target=None):  # noqa: ANN001, ANN201 - the finder protocol
        if name == "scipy.linalg" and threading.get_ident() == self.thread:
            raise ModuleNotFoundError("deferred while numba loads", name=name)
        return None


@contextmanager
def _numba_blas_probe_skipped():
    """Let numba's array registries load without importing ``scipy.linalg``.

    ``numba.np.arraymath`` (loaded with the first cached kernel) probes for BLAS at import by
    importing ``scipy.linalg.cython_blas``: about 0.85 s CPU of scipy's start-up, half the
    kernel's load, for a result (``_HAVE_BLAS``) that only picks the inner product of numba's
    ``np.correlate``/``np.convolve``, which no kernel here calls. ``np.dot`` and ``np.linalg``
    in numba code are unaffected (they import scipy when they are compiled). Scoped to this
    thread and to the import, and skipped when scipy.linalg is already loaded (nothing to save).
    """
    if "scipy.linalg" in sys.modules or "numba.np.arraymath" in sys.modules:
        yield
        return
    finder = _NoScipyLinalgHere()
    sys.meta_path.insert(0, finder)
    try:
        yield
    finally:
        sys.meta_path.remove(finder)
        if sys.modules.get("scipy.linalg", 0) is None:
            del sys.modules["scipy.linalg"]


with _numba_blas_probe_skipped():
    import numba.np.arraymath  # noqa: F401  (the registry that probes for BLAS; see above)
    from numba import njit

from topocli.search.codes import CHUNK, ENDED, FOUND, FRONTIER, PAUSED  # noqa: E402

_TABLE0_BITS = 12
_TABLE0 = 1 << _TABLE0_BITS
# scal, the state's counters (int64): expanded, pushed, pruned, truncated, exhausted,
# max_cost_reached, target id, heap size, stack size, state table entries; then the signature
# count, children and seen map entries, the room (signatures one expansion can add at most);
# the frontier f as a float64 in slot codes.FRONTIER (through scal's float64 view).
_NSIG, _NCHILD, _NSEEN, _ROOM = 10, 11, 12, 13
_MULT = np.uint64(0x9E3779B97F4A7C15)  # Fibonacci hashing: the high bits of key * _MULT


@njit(cache=True)
def _vector_hash(v):
    """FNV-style hash of an H vector (collisions are resolved by probing)."""
    hv = np.int64(-3750763034362895579)
    for a in v:
        hv = (hv ^ a) * np.int64(1099511628211)
    return hv


# The hash maps of the signature tables: int64 (key, value) records in one array, keys >= 0,
# -1 a free slot, linear probing from a multiplicative hash, at most half full (the caller
# grows them, see _reserve, before an expansion could fill them).
@njit(cache=True)
def _map_new(slots):
    return np.full(2 * slots, -1, dtype=np.int64)


@njit(cache=True, inline="always")
def _map_slot(m, key):
    """The slot of ``key`` in map ``m``: its own, or the free one where it goes."""
    mask = len(m) // 2 - 1
    i = np.int64((np.uint64(key) * _MULT) >> np.uint64(32)) & mask
    while True:
        k = m[2 * i]
        if k == key or k == -1:
            return i
        i = (i + 1) & mask


@njit(cache=True)
def _map_grown(m):
    """Map ``m`` at twice the slots, every entry re-inserted."""
    nm = _map_new(len(m))
    for j in range(0, len(m), 2):
        if m[j] != -1:
            i = _map_slot(nm, m[j])
            nm[2 * i], nm[2 * i + 1] = m[j], m[j + 1]
    return nm


@njit(cache=True, inline="always")
def _map_has(m, key):
    return m[2 * _map_slot(m, key)] == key


# The signature table ``words``: (parent, last letter, repeat flag) int64 records per signature
# id (the trie of reduced words; in homology mode parent -1 and letter 0, only the flag is
# used). H vectors: row id of ``vecs`` (rows of max(n, 1) ints), found through ``vslots``, an
# open-addressing table of ids by the vector's hash.
@njit(cache=True, inline="always")
def _row(n):
    return max(n, 1)


@njit(cache=True)
def _vec_slot(vslots, vecs, v):
    """The slot of H vector ``v`` in ``vslots``: the one holding its id, or the free one."""
    n = len(v)
    nr = _row(n)
    mask = len(vslots) - 1
    i = np.int64((np.uint64(_vector_hash(v)) * _MULT) >> np.uint64(32)) & mask
    while True:
        c = vslots[i]
        if c == -1:
            return i
        same = True
        for j in range(n):
            if vecs[c * nr + j] != v[j]:
                same = False
                break
        if same:
            return i
        i = (i + 1) & mask


@njit(cache=True)
def _vslots_grown(vslots, vecs, n, count):
    """``vslots`` at twice the size, the ``count`` vectors re-inserted."""
    nv = np.full(2 * len(vslots), -1, dtype=np.int64)
    nr = _row(n)
    for c in range(count):
        nv[_vec_slot(nv, vecs, vecs[c * nr:c * nr + n])] = c
    return nv


@njit(cache=True)
def _intern_vector(v, words, vecs, vslots, scal):
    """Id of the H vector ``v`` (room for one more is the caller's, see _reserve)."""
    i = _vec_slot(vslots, vecs, v)
    c = vslots[i]
    if c != -1:
        return c
    c = scal[_NSIG]
    nr = _row(len(v))
    vecs[c * nr:c * nr + len(v)] = v
    vslots[i] = c
    rep = 0
    for a in v:
        if abs(a) > 1:
            rep = 1
    words[3 * c], words[3 * c + 1], words[3 * c + 2] = -1, 0, rep
    scal[_NSIG] = c + 1
    return c


@njit(cache=True)
def _append(homology, w, x, n, stride, words, children, vecs, vslots, scal):
    """Id of signature ``w`` followed by letter ``x``: the reduced word (a trie: parent/last)
    or, with ``homology``, the H vector."""
    if not homology and words[3 * w + 1] == -x:
        return words[3 * w]
    key = w * stride + x + n
    i = _map_slot(children, key)
    if children[2 * i] == key:
        return children[2 * i + 1]
    if homology:
        nr = _row(n)
        v = vecs[w * nr:w * nr + n].copy()
        v[abs(x) - 1] += 1 if x > 0 else -1
        c = _intern_vector(v, words, vecs, vslots, scal)
    else:
        c = scal[_NSIG]
        rep = words[3 * w + 2]
        if rep == 0:
            ax = abs(x)
            u = w
            while u > 0:
                if abs(words[3 * u + 1]) == ax:
                    rep = 1
                    break
                u = words[3 * u]
        words[3 * c], words[3 * c + 1], words[3 * c + 2] = w, x, rep
        scal[_NSIG] = c + 1
    children[2 * i], children[2 * i + 1] = key, c
    scal[_NCHILD] += 1
    return c


@njit(cache=True)
def _reserve(room, homology, n, words, children, vecs, vslots, seen, scal):
    """The signature tables and the seen map, grown (new arrays) where ``room`` more signatures
    and one more class could fill them past their load."""
    ns = scal[_NSIG] + room
    while 3 * ns > len(words):
        words = _grown(words)
    if homology:
        while ns * _row(n) > len(vecs):
            vecs = _grown(vecs)
        while 2 * ns > len(vslots):
            vslots = _vslots_grown(vslots, vecs, n, scal[_NSIG])
    while 4 * (scal[_NCHILD] + room) > len(children):
        children = _map_grown(children)
    while 4 * (scal[_NSEEN] + 1) > len(seen):
        seen = _map_grown(seen)
    return words, children, vecs, vslots, seen


@njit(cache=True, inline="always")
def _roomy(room, homology, n, words, children, vecs, vslots, seen, scal):
    """Whether ``_reserve`` would leave every table as it is."""
    ns = scal[_NSIG] + room
    if 3 * ns > len(words) or 4 * (scal[_NCHILD] + room) > len(children) or 4 * (scal[_NSEEN] + 1) > len(seen):
        return False
    return not homology or (ns * _row(n) <= len(vecs) and 2 * ns <= len(vslots))


@njit(cache=True)
def _longest(ptr):
    most = 0
    for i in range(len(ptr) - 1):
        most = max(most, ptr[i + 1] - ptr[i])
    return most


@njit(cache=True)
def new_state(N, n_rays, homology, start, start_letters, target_letters, has_target, excl_ptr, excl_vals, h,
              count_cells, let_ptr, tail_ptr):
    """A fresh search state: ``(words, children, vecs, vslots, seen, excluded, table, heap,
    stack, visits, counts, scal)``, the signature tables, the classes seen, the excluded ids,
    the state table, the open list, the per-cell visit and expansion counts and the counters.

    ``let_ptr``/``tail_ptr`` (the ptr arrays of the edge and goal letters) give the most
    signatures one expansion can add (the tables are grown before each expansion)."""
    stride = 2 * n_rays + 1
    scal = np.zeros(16, dtype=np.int64)
    scal[6] = -1
    scal[_ROOM] = 8 * _longest(let_ptr) + _longest(tail_ptr) + 2
    words = np.empty(3 * 256, dtype=np.int64)
    words[0], words[1], words[2] = -1, 0, 0
    vecs = np.zeros(256 * _row(n_rays) if homology else _row(n_rays), dtype=np.int64)
    vslots = np.full(512 if homology else 2, -1, dtype=np.int64)
    vslots[_vec_slot(vslots, vecs, vecs[:n_rays])] = 0
    scal[_NSIG] = 1
    children = _map_new(512)
    seen = _map_new(64)
    excluded = _map_new(16)
    n_excl = len(excl_ptr) - 1
    w0 = np.int64(0)
    while 4 * n_excl > len(excluded):
        excluded = _map_new(len(excluded))
    for e in range(-2, n_excl):  # the start word, the target, then the excluded classes
        if e == -2:
            letters, lo, hi = start_letters, 0, len(start_letters)
        elif e == -1:
            if not has_target:
                continue
            letters, lo, hi = target_letters, 0, len(target_letters)
        else:
            letters, lo, hi = excl_vals, excl_ptr[e], excl_ptr[e + 1]
        words, children, vecs, vslots, seen = _reserve(hi - lo + 2, homology, n_rays, words, children, vecs,
                                                       vslots, seen, scal)
        w = np.int64(0)
        for i in range(lo, hi):
            w = _append(homology, w, letters[i], n_rays, stride, words, children, vecs, vslots, scal)
        if e == -2:
            w0 = w
        elif e == -1:
            scal[6] = w
        else:
            i = _map_slot(excluded, w)
            excluded[2 * i], excluded[2 * i + 1] = w, 1
    # The state table (see ``_slot``), its entry count in scal[9].
    table = _new_table(_TABLE0)
    # Open list: a heap and the equal-f stack, (f, -g, key) records over growable arrays;
    # numba's heapq on a typed List is about ten times slower than on these.
    heap = np.empty(3 * 1024, dtype=np.int64)  # the heap (see _heap_push)
    stack = np.empty(3 * 1024, dtype=np.int64)  # the stack, the same records
    if words[3 * w0 + 2]:
        scal[3] = -1  # a start signature with a repeat: step() ends at once under no_repeat
    key0 = w0 * N + start
    i0 = _slot(table, key0, _home(w0, start))
    table[3 * i0], table.view(np.float64)[3 * i0 + 1], table[3 * i0 + 2] = key0, 0.0, -1
    scal[9] = 1
    scal[7] = _heap_push(heap.view(np.float64), heap, 0, h[start], -0.0, key0)
    scal[1] = 1
    visits = np.zeros(N, dtype=np.int32)
    counts = np.zeros(N if count_cells else 0, dtype=np.int64)
    return words, children, vecs, vslots, seen, excluded, table, heap, stack, visits, counts, scal


@njit(cache=True, inline="always")
def _before(af, ag, ak, bf, bg, bk):
    """Tuple order of heap entries (f, -g, key), as Python compares them."""
    if af != bf:
        return af < bf
    if ag != bg:
        return ag < bg
    return ak < bk


# The open list's heap: 4-ary, entries (f, -g, key) interleaved in one int64 array (f and -g
# through its float64 view), so that a level's four children share one or two cache lines; the
# order is the tuple order above, a total order (no two entries are equal), so the states come
# off in exactly the order of the Python reference's binary heapq.
@njit(cache=True, inline="always")
def _heap_push(hv, hi, n, f, g, k):
    """Push (f, g, k) on the heap of size ``n`` (capacity checked by the caller)."""
    pos = n
    while pos > 0:
        p = (pos - 1) >> 2
        if not _before(f, g, k, hv[3 * p], hv[3 * p + 1], hi[3 * p + 2]):
            break
        hi[3 * pos], hi[3 * pos + 1], hi[3 * pos + 2] = hi[3 * p], hi[3 * p + 1], hi[3 * p + 2]
        pos = p
    hv[3 * pos], hv[3 * pos + 1], hi[3 * pos + 2] = f, g, k
    return n + 1


@njit(cache=True, inline="always")
def _heap_pop(hv, hi, n):
    """Pop the least entry of the heap of size ``n``: ``(f, g, k, new size)``."""
    f, g, k = hv[0], hv[1], hi[2]
    n -= 1
    if n > 0:
        lf, lg, lk = hv[3 * n], hv[3 * n + 1], hi[3 * n + 2]
        pos = 0
        while True:
            c = 4 * pos + 1
            if c >= n:
                break
            best = c
            bf, bg, bk = hv[3 * c], hv[3 * c + 1], hi[3 * c + 2]
            for j in range(c + 1, min(c + 4, n)):
                jf, jg, jk = hv[3 * j], hv[3 * j + 1], hi[3 * j + 2]
                if _before(jf, jg, jk, bf, bg, bk):
                    best, bf, bg, bk = j, jf, jg, jk
            if not _before(bf, bg, bk, lf, lg, lk):
                break
            hi[3 * pos], hi[3 * pos + 1], hi[3 * pos + 2] = hi[3 * best], hi[3 * best + 1], hi[3 * best + 2]
            pos = best
        hv[3 * pos], hv[3 * pos + 1], hi[3 * pos + 2] = lf, lg, lk
    return f, g, k, n


@njit(cache=True)
def _grown(a):
    b = np.empty(2 * len(a), dtype=a.dtype)
    b[:len(a)] = a
    return b


# The g and parent maps of the states: one open-addressing hash table, at most half full, of
# (key, g, parent key) records interleaved in one int64 array (g through its float64 view; key
# -1 marks a free slot). numba's typed Dict costs about 0.1 us per lookup (a call into its C
# hash table per probe), and the search does about 4 per pushed state. A state (w, v) has its
# home slot at hash(w) + v, so the states of one signature around a cell (the 8 neighbours the
# search looks up next) lie in a few cache lines; a taken slot is followed by double hashing
# (an odd step from the key's own hash, which reaches every slot of the power-of-two table), so
# that two signatures' runs do not merge into clusters.


@njit(cache=True)
def _new_table(n):
    t = np.empty(3 * n, dtype=np.int64)
    t[0::3] = -1
    return t


@njit(cache=True, inline="always")
def _home(w, v):
    """The unmasked home slot of state (w, v)."""
    return np.int64((np.uint64(w) * _MULT) >> np.uint64(24)) + v


@njit(cache=True, inline="always")
def _slot(t, key, home):
    """The slot of ``key`` in table ``t`` (its own, or the free one where it goes)."""
    mask = len(t) // 3 - 1
    i = home & mask
    k = t[3 * i]
    if k == key or k == -1:
        return i
    step = np.int64((np.uint64(key) * _MULT) >> np.uint64(33)) | 1
    while True:
        i = (i + step) & mask
        k = t[3 * i]
        if k == key or k == -1:
            return i


@njit(cache=True)
def _rehashed(t, N):
    """The table at twice the size, every entry re-inserted."""
    nt = _new_table(2 * (len(t) // 3))
    for j in range(0, len(t), 3):
        key = t[j]
        if key != -1:
            i = _slot(nt, key, _home(key // N, key % N))
            nt[3 * i], nt[3 * i + 1], nt[3 * i + 2] = key, t[j + 1], t[j + 2]
    return nt


@njit(cache=True)
def _path(t, key, N):
    n = 0
    kk = key
    while kk != -1:
        n += 1
        kk = t[3 * _slot(t, kk, _home(kk // N, kk % N)) + 2]
    out = np.empty(n, dtype=np.int64)
    kk = key
    for i in range(n - 1, -1, -1):
        out[i] = kk % N
        kk = t[3 * _slot(t, kk, _home(kk // N, kk % N)) + 2]
    return out


@njit(cache=True, nogil=True)  # nogil: the CLI's progress thread and separate's threads run meanwhile
def step(mask, offs, costs, let_idx, let_ptr, let_vals, h, is_goal, tail_idx, tail_ptr, tail_vals, group_of,
         modulo_ones, n_groups, class_key, n_rays, k, prune, no_repeat, max_states, eps, homology, resumable,
         chunk_mask, bound, words, children, vecs, vslots, seen, excluded, table, heap, stack, visits, counts,
         scal):
    """Run the search from the state (the arguments after ``bound``) until something to report.

    Returns ``(code, cost, goal, signature id, path)`` followed by the state to continue from
    (the same arrays, or new ones where a table grew): code FOUND (a new class), PAUSED (the
    next state's f exceeds ``bound`` and ``resumable``; it is back on the heap, its f in the
    counters, see ``kernel.frontier``), CHUNK (``chunk_mask + 1`` more expansions) or ENDED
    (see the counters)."""
    N = mask.shape[0]
    stride = 2 * n_rays + 1
    nr = _row(n_rays)
    room = scal[_ROOM]
    empty = np.empty(0, dtype=np.int64)
    count = len(counts) > 0
    push_bound = np.inf if resumable else bound
    target = scal[6]
    hi = heap
    hv = hi.view(np.float64)
    si = stack
    sv = si.view(np.float64)
    hn, sn = scal[7], scal[8]
    tt = table
    tv = tt.view(np.float64)
    used = scal[9]
    if scal[3] == -1:
        scal[3] = 0
        if no_repeat:
            hn = 0
    expanded, pushed, pruned = scal[0], scal[1], scal[2]
    code = np.int64(ENDED)
    cost = 0.0
    goal = np.int64(-1)
    found_w = np.int64(-1)
    path = empty
    while True:
        if sn > 0:
            sn -= 1
            f, ng, key = sv[3 * sn], sv[3 * sn + 1], si[3 * sn + 2]
        elif hn > 0:
            f, ng, key, hn = _heap_pop(hv, hi, hn)
        else:
            scal[4] = 1 - scal[5]
            break
        gk = -ng
        v = key % N
        w = key // N
        if gk > tv[3 * _slot(tt, key, _home(w, v)) + 1]:
            continue
        if f > bound:
            if resumable:
                if 3 * hn == len(hi):
                    hi = _grown(hi)
                    hv = hi.view(np.float64)
                hn = _heap_push(hv, hi, hn, f, ng, key)
                scal.view(np.float64)[FRONTIER] = f
                code = np.int64(PAUSED)
            else:
                scal[5] = 1
            break
        if prune:
            if visits[v] >= k:
                pruned += 1
                continue
            visits[v] += 1
        if expanded >= max_states:
            scal[3] = 1
            break
        expanded += 1
        if count:
            counts[v] += 1
        if not _roomy(room, homology, n_rays, words, children, vecs, vslots, seen, scal):
            words, children, vecs, vslots, seen = _reserve(room, homology, n_rays, words, children, vecs, vslots,
                                                           seen, scal)
        hw = _home(w, 0)
        hit = False
        if is_goal[v]:
            wf = w
            t = tail_idx[v]
            if t >= 0:
                for i in range(tail_ptr[t], tail_ptr[t + 1]):
                    wf = _append(homology, wf, tail_vals[i], n_rays, stride, words, children, vecs, vslots, scal)
            if not (no_repeat and words[3 * wf + 2]):
                if class_key == 0:
                    ck = wf
                elif class_key == 1:
                    ck = wf * N + v
                else:
                    grp = group_of[v]
                    cw = wf
                    if homology and modulo_ones[grp]:
                        row = vecs[wf * nr:wf * nr + n_rays]
                        cw = _intern_vector(row - row[0], words, vecs, vslots, scal)
                    ck = cw * n_groups + grp
                si_ = _map_slot(seen, ck)
                if seen[2 * si_] != ck:
                    seen[2 * si_], seen[2 * si_ + 1] = ck, 1
                    scal[_NSEEN] += 1
                    if not _map_has(excluded, wf) and (target < 0 or wf == target):
                        hit = True
                        code = np.int64(FOUND)
                        cost = gk
                        goal = v
                        found_w = wf
                        path = _path(tt, key, N)
        f_flat = f + eps
        m = mask[v]
        li = v * 8
        for d in range(8):
            if not (m >> d) & 1:
                continue
            u = v + offs[d]
            hu = h[u]
            if hu == np.inf:
                continue
            w2 = w
            e = let_idx[li + d]
            if e >= 0:
                for i in range(let_ptr[e], let_ptr[e + 1]):
                    w2 = _append(homology, w2, let_vals[i], n_rays, stride, words, children, vecs, vslots, scal)
                if no_repeat and words[3 * w2 + 2]:
                    continue
            g2 = gk + costs[d]
            f2 = g2 + hu
            if f2 > push_bound:
                scal[5] = 1
                continue
            k2 = w2 * N + u
            home = hw + u if w2 == w else _home(w2, u)
            i2 = _slot(tt, k2, home)
            if tt[3 * i2] == -1:
                if 6 * (used + 1) > len(tt):
                    tt = _rehashed(tt, N)
                    tv = tt.view(np.float64)
                    i2 = _slot(tt, k2, home)
                tt[3 * i2] = k2
                used += 1
            elif not g2 < tv[3 * i2 + 1] - eps:
                continue
            tv[3 * i2 + 1] = g2
            tt[3 * i2 + 2] = key
            if f2 <= f_flat:
                if 3 * sn == len(si):
                    si = _grown(si)
                    sv = si.view(np.float64)
                sv[3 * sn], sv[3 * sn + 1], si[3 * sn + 2] = f2, -g2, k2
                sn += 1
            else:
                if 3 * hn == len(hi):
                    hi = _grown(hi)
                    hv = hi.view(np.float64)
                hn = _heap_push(hv, hi, hn, f2, -g2, k2)
            pushed += 1
        if hit:
            break
        if not (expanded & chunk_mask):
            code = np.int64(CHUNK)
            break
    scal[0], scal[1], scal[2] = expanded, pushed, pruned
    scal[7], scal[8] = hn, sn
    scal[9] = used
    return (code, cost, goal, found_w, path, words, children, vecs, vslots, seen, excluded, tt, hi, si, visits,
            counts, scal)


@njit(cache=True, nogil=True)
def grid_distances(mask, offs, costs, sources):
    """Dijkstra on the plain grid graph from ``sources``: distance of every cell (inf if
    unreachable). Same values as ``distances.plain_distances`` (scipy), without building a matrix."""
    return grid_distances_until(mask, offs, costs, sources, np.empty(0, dtype=np.int64))


@njit(cache=True, nogil=True)
def grid_distances_until(mask, offs, costs, sources, targets):
    """``grid_distances`` that stops once every ``targets`` cell is settled (or the graph is
    exhausted): exact distances for the targets and every cell nearer than the farthest of
    them; farther cells keep a tentative value (at least their distance) or inf. No targets:
    every cell, to exhaustion."""
    N = mask.shape[0]
    dist = np.full(N, np.inf)
    want = np.zeros(N, dtype=np.bool_)
    left = 0
    for t in targets:
        if not want[t]:
            want[t] = True
            left += 1
    heap = [(0.0, np.int64(0))]
    heap.pop()
    for s in sources:
        dist[s] = 0.0
        heap.append((0.0, np.int64(s)))
    heapq.heapify(heap)
    every = left == 0
    while len(heap) > 0 and (every or left > 0):
        d, v = heapq.heappop(heap)
        if d > dist[v]:
            continue
        if want[v]:
            want[v] = False
            left -= 1
        m = mask[v]
        for k in range(8):
            if (m >> k) & 1:
                u = v + offs[k]
                nd = d + costs[k]
                if nd < dist[u]:
                    dist[u] = nd
                    heapq.heappush(heap, (nd, u))
    return dist


@njit(cache=True)
def word_array(w, words):
    """The letters of trie word ``w`` of the table made by ``new_state``, first to last."""
    n = 0
    u = w
    while u > 0:
        n += 1
        u = words[3 * u]
    out = np.empty(n, dtype=np.int64)
    u = w
    for i in range(n - 1, -1, -1):
        out[i] = words[3 * u + 1]
        u = words[3 * u]
    return out


@njit(cache=True)
def vector_array(w, vecs, n_rays):
    """A copy of H vector ``w`` of the table made by ``new_state``."""
    nr = _row(n_rays)
    return vecs[w * nr:w * nr + n_rays].copy()


if __name__ == "__main__":  # `make warm`: compile the kernels into numba's cache
    from topocli.search.classes import warm_up

    warm_up()
