"""The compiled kernel of ``topocli.search.engine.AugmentedSearch`` (numba): the same algorithm,
state encoding, tie-breaking, equal-f stack, class keys, bounds and per-vertex pruning as the
Python reference ``AugmentedSearch._run_python``, over flat arrays, for homotopy (a word trie)
and homology (H vectors interned by hash with probing). Tests check both engines agree.

Why by hand and compiled: this loop is the whole cost of `topocli classes`, and pure Python
tops out near 100,000 expansions per second; no library offers A* over a lazily built product
graph with interned words. The search state is made by ``new_state``: the signature tables
in numba typed containers, g and parents in an open-addressing table and the open list in a
4-ary heap over plain arrays (see ``_slot`` and ``_heap_push``). ``step`` runs until a class
is found, the bound pauses or ends the search, the budget or the graph is exhausted, or
``chunk_mask + 1`` expansions have passed (so the caller can re-read a live bound and report
progress), and can be called again to continue.
The compiled code is cached on disk (``cache=True``), so only the first run pays for it.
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
    from numba import njit, types
    from numba.typed import Dict, List


_I64 = types.int64
FOUND, PAUSED, ENDED, CHUNK = 0, 1, 2, 3
_TABLE0_BITS = 12
_TABLE0 = 1 << _TABLE0_BITS
@njit(cache=True)
def _vector_hash(v):
    """FNV-style hash of an H vector (collisions are resolved by probing)."""
    hv = np.int64(-3750763034362895579)
    for a in v:
        hv = (hv ^ a) * np.int64(1099511628211)
    return hv


_VECS = types.ListType(types.int64[::1])
_TABLE = (types.ListType(_I64), types.ListType(_I64), types.ListType(types.boolean), types.DictType(_I64, _I64),
          _VECS, types.DictType(_I64, _I64))


@njit(_I64(types.int64[::1], *_TABLE), cache=True)
def _intern_vector(v, parent, last, repeat, children, vecs, vindex):
    """Id of the H vector ``v`` (a hash with linear probing)."""
    n = len(v)
    hv = _vector_hash(v)
    while hv in vindex:
        old = vindex[hv]
        other = vecs[old]
        same = True
        for j in range(n):
            if other[j] != v[j]:
                same = False
                break
        if same:
            return old
        hv += 1
    c = len(vecs)
    vecs.append(v)
    vindex[hv] = c
    rep = False
    for a in v:
        if abs(a) > 1:
            rep = True
    parent.append(-1)  # unused in homology mode; kept aligned with repeat
    last.append(0)
    repeat.append(rep)
    return c


# An explicit signature: numba cannot infer the type of a loop-carried signature id otherwise.
@njit(_I64(types.boolean, _I64, _I64, _I64, _I64, *_TABLE), cache=True)
def _append(homology, w, x, n, stride, parent, last, repeat, children, vecs, vindex):
    """Id of signature ``w`` followed by letter ``x``: the reduced word (a trie: parent/last)
    or, with ``homology``, the H vector."""
    if not homology and last[w] == -x:
        return parent[w]
    key = w * stride + x + n
    c = children.get(key, -1)
    if c != -1:
        return c
    if homology:
        v = vecs[w].copy()
        v[abs(x) - 1] += 1 if x > 0 else -1
        c = _intern_vector(v, parent, last, repeat, children, vecs, vindex)
        children[key] = c
        return c
    c = len(parent)
    rep = repeat[w]
    if not rep:
        ax = abs(x)
        u = w
        while u > 0:
            if abs(last[u]) == ax:
                rep = True
                break
            u = parent[u]
    parent.append(w)
    last.append(x)
    repeat.append(rep)
    children[key] = c
    return c


@njit(cache=True)
def _intern(letters, lo, hi, homology, n, parent, last, repeat, children, vecs, vindex):
    w = np.int64(0)
    stride = 2 * n + 1
    for i in range(lo, hi):
        w = _append(homology, w, letters[i], n, stride, parent, last, repeat, children, vecs, vindex)
    return w


@njit(cache=True)
def new_state(N, n_rays, homology, start, start_letters, target_letters, has_target, excl_ptr, excl_vals, h,
              count_cells):
    """A fresh search state: word table, state table (g and parent), heap and stack, seen classes,
    excluded ids, per-cell visit and expansion counts, integer counters and the frontier.

    Counters: expanded, pushed, pruned, truncated, exhausted, max_cost_reached, target id, heap
    size, stack size, state table entries."""
    parent = List.empty_list(types.int64)
    parent.append(-1)
    last = List.empty_list(types.int64)
    last.append(0)
    repeat = List.empty_list(types.boolean)
    repeat.append(False)
    children = Dict.empty(key_type=types.int64, value_type=types.int64)
    vecs = List.empty_list(types.int64[::1])
    vecs.append(np.zeros(n_rays, dtype=np.int64))
    vindex = Dict.empty(key_type=types.int64, value_type=types.int64)
    vindex[_vector_hash(vecs[0])] = 0
    scal = np.zeros(10, dtype=np.int64)
    scal[6] = -1
    if has_target:
        scal[6] = _intern(target_letters, 0, len(target_letters), homology, n_rays, parent, last, repeat,
                          children, vecs, vindex)
    excluded = Dict.empty(key_type=types.int64, value_type=types.boolean)
    for e in range(len(excl_ptr) - 1):
        excluded[_intern(excl_vals, excl_ptr[e], excl_ptr[e + 1], homology, n_rays, parent, last, repeat,
                         children, vecs, vindex)] = True
    # The state table (see ``_slot``) in ``table[0]``, its entry count in scal[9].
    table = List.empty_list(types.int64[::1])
    table.append(_new_table(_TABLE0))
    # Open list: a heap and the equal-f stack over growable arrays of (f, -g, key); numba's
    # heapq on a typed List is about ten times slower than on these.
    fl = List.empty_list(types.float64[::1])
    il = List.empty_list(types.int64[::1])
    il.append(np.empty(3 * 1024, dtype=np.int64))  # the heap (see _heap_push)
    fl.append(np.empty(1024))  # the stack: f, -g, key
    fl.append(np.empty(1024))
    il.append(np.empty(1024, dtype=np.int64))
    w0 = _intern(start_letters, 0, len(start_letters), homology, n_rays, parent, last, repeat, children,
                 vecs, vindex)
    if repeat[w0]:
        scal[3] = -1  # a start signature with a repeat: step() ends at once under no_repeat
    key0 = w0 * N + start
    t0 = table[0]
    i0 = _slot(t0, key0, _home(w0, start))
    t0[3 * i0], t0.view(np.float64)[3 * i0 + 1], t0[3 * i0 + 2] = key0, 0.0, -1
    scal[9] = 1
    scal[7] = _heap_push(il[0].view(np.float64), il[0], 0, h[start], -0.0, key0)
    scal[1] = 1
    seen = Dict.empty(key_type=types.int64, value_type=types.boolean)
    visits = np.zeros(N, dtype=np.int32)
    counts = np.zeros(N if count_cells else 0, dtype=np.int64)
    frontier = np.zeros(1)
    return (parent, last, repeat, children, vecs, vindex, table, fl, il, seen, excluded, visits, counts,
            scal, frontier)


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
_MULT = np.uint64(0x9E3779B97F4A7C15)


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
         chunk_mask, bound, parent, last, repeat, children, vecs, vindex, table, fl, il, seen, excluded, visits,
         counts, scal, frontier):
    """Run the search from ``state`` (the arguments after ``bound``) until something to report.

    Returns ``(code, cost, goal, signature id, path)``: code FOUND (a new class), PAUSED (the
    next state's f exceeds ``bound`` and ``resumable``; it is back on the heap, f in
    ``frontier[0]``), CHUNK (``chunk_mask + 1`` more expansions) or ENDED (see the counters)."""
    N = mask.shape[0]
    stride = 2 * n_rays + 1
    empty = np.empty(0, dtype=np.int64)
    count = len(counts) > 0
    push_bound = np.inf if resumable else bound
    target = scal[6]
    hi, sf, sg, sk = il[0], fl[0], fl[1], il[1]
    hv = hi.view(np.float64)
    hn, sn = scal[7], scal[8]
    tt = table[0]
    tv = tt.view(np.float64)
    used = scal[9]
    if scal[3] == -1:
        scal[3] = 0
        if no_repeat:
            hn = 0
    expanded, pushed, pruned = scal[0], scal[1], scal[2]
    code = ENDED
    cost = 0.0
    goal = np.int64(-1)
    found_w = np.int64(-1)
    path = empty
    while True:
        if sn > 0:
            sn -= 1
            f, ng, key = sf[sn], sg[sn], sk[sn]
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
                frontier[0] = f
                code = PAUSED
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
        hw = _home(w, 0)
        hit = False
        if is_goal[v]:
            wf = w
            t = tail_idx[v]
            if t >= 0:
                for i in range(tail_ptr[t], tail_ptr[t + 1]):
                    wf = _append(homology, wf, tail_vals[i], n_rays, stride, parent, last, repeat, children,
                                 vecs, vindex)
            if not (no_repeat and repeat[wf]):
                if class_key == 0:
                    ck = wf
                elif class_key == 1:
                    ck = wf * N + v
                else:
                    grp = group_of[v]
                    cw = wf
                    if homology and modulo_ones[grp]:
                        vec = vecs[wf] - vecs[wf][0]
                        cw = _intern_vector(vec, parent, last, repeat, children, vecs, vindex)
                    ck = cw * n_groups + grp
                if ck not in seen:
                    seen[ck] = True
                    if wf not in excluded and (target < 0 or wf == target):
                        hit = True
                        code = FOUND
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
                    w2 = _append(homology, w2, let_vals[i], n_rays, stride, parent, last, repeat, children,
                                 vecs, vindex)
                if no_repeat and repeat[w2]:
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
                if sn == len(sf):
                    sf, sg, sk = _grown(sf), _grown(sg), _grown(sk)
                sf[sn], sg[sn], sk[sn] = f2, -g2, k2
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
            code = CHUNK
            break
    scal[0], scal[1], scal[2] = expanded, pushed, pruned
    il[0], fl[0], fl[1], il[1] = hi, sf, sg, sk
    scal[7], scal[8] = hn, sn
    table[0] = tt
    scal[9] = used
    return code, cost, goal, found_w, path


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
    ptr = [0]
    vals: list[int] = []
    for w in words:
        vals.extend(w)
        ptr.append(len(vals))
    return np.asarray(ptr, dtype=np.int64), np.asarray(vals, dtype=np.int64)


@njit(cache=True)
def word_array(w, parent, last):
    """The letters of trie word ``w``, first to last, as an array.

    Compiled and cached: reading a numba typed List from interpreted Python compiles its
    ``__getitem__`` at every process start (seconds, never cached), so the tables made by
    ``new_state`` are only ever read in here."""
    n = 0
    u = w
    while u > 0:
        n += 1
        u = parent[u]
    out = np.empty(n, dtype=np.int64)
    u = w
    for i in range(n - 1, -1, -1):
        out[i] = last[u]
        u = parent[u]
    return out


@njit(cache=True)
def vector_array(w, vecs):
    """A copy of H vector ``w`` of the table made by ``new_state`` (see ``word_array``)."""
    return vecs[w].copy()


def word_of(w: int, parent, last) -> tuple[int, ...]:
    """The letters of trie word ``w`` as a tuple of ints."""
    return tuple(word_array(np.int64(w), parent, last).tolist())


if __name__ == "__main__":  # `make warm`: compile the kernels into numba's cache
    from topocli.search.classes import warm_up

    warm_up()
