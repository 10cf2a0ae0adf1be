"""The homotopy A* of ``astar.ClassSearch`` compiled with numba: the same algorithm, state
encoding, tie-breaking, equal-f stack and per-vertex pruning, over flat arrays.

Why by hand and compiled: this loop is the whole cost of `topocli classes`, and pure Python
tops out near 100,000 expansions per second; no library offers A* over a lazily built product
graph with interned words. ``astar.ClassSearch`` stays the reference (and the engine for
homology, for incremental consumers, and where numba is missing); tests check both agree.
The compiled code is cached on disk (``cache=True``), so only the first run pays for it.
"""

from __future__ import annotations

import heapq

import numpy as np
from numba import njit, types
from numba.typed import Dict, List


_I64 = types.int64


@njit(cache=True)
def _vector_hash(v):
    """FNV-style hash of an H vector (collisions are resolved by probing)."""
    hv = np.int64(-3750763034362895579)
    for a in v:
        hv = (hv ^ a) * np.int64(1099511628211)
    return hv

_VECS = types.ListType(types.int64[::1])
_APPEND_SIG = _I64(types.boolean, _I64, _I64, types.ListType(_I64), types.ListType(_I64),
                   types.ListType(types.boolean), types.DictType(_I64, _I64), _I64, _I64, _VECS,
                   types.DictType(_I64, _I64))


# An explicit signature: numba cannot infer the type of a loop-carried signature id otherwise.
@njit(_APPEND_SIG, cache=True)
def _append(homology, w, x, parent, last, repeat, children, n, stride, vecs, vindex):
    """Id of signature ``w`` followed by letter ``x``: the reduced word (a trie: parent/last)
    or, with ``homology``, the H vector (interned by a hash with linear probing)."""
    if not homology and last[w] == -x:
        return parent[w]
    key = w * stride + x + n
    c = children.get(key, -1)
    if c != -1:
        return c
    if not homology:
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
    v = vecs[w].copy()
    v[abs(x) - 1] += 1 if x > 0 else -1
    hv = _vector_hash(v)
    while hv in vindex:
        old = vindex[hv]
        same = True
        other = vecs[old]
        for j in range(n):
            if other[j] != v[j]:
                same = False
                break
        if same:
            children[key] = old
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
    children[key] = c
    return c


@njit(cache=True)
def _intern(letters, lo, hi, homology, parent, last, repeat, children, n, stride, vecs, vindex):
    w = np.int64(0)
    for i in range(lo, hi):
        w = _append(homology, w, letters[i], parent, last, repeat, children, n, stride, vecs, vindex)
    return w


@njit(cache=True)
def _filled(lst, out):
    """Copy a typed list into the array ``out`` (of the same length) and return it."""
    for i in range(len(lst)):
        out[i] = lst[i]
    return out


@njit(cache=True)
def _arrays(cost, goal, word, path_ptr, path_vals, stats, parent, last, vecs, homology):
    i64 = np.int64
    n = len(vecs[0])
    found_vecs = np.zeros((len(word) if homology else 0, n), dtype=i64)
    if homology:
        for i in range(len(word)):
            found_vecs[i] = vecs[word[i]]
    return (found_vecs, _filled(cost, np.empty(len(cost))), _filled(goal, np.empty(len(goal), i64)),
            _filled(word, np.empty(len(word), i64)), _filled(path_ptr, np.empty(len(path_ptr), i64)),
            _filled(path_vals, np.empty(len(path_vals), i64)), stats,
            _filled(parent, np.empty(len(parent), i64)), _filled(last, np.empty(len(last), i64)))


@njit(cache=True, nogil=True)  # nogil: the CLI's progress thread keeps drawing meanwhile
def search_classes(mask, offs, costs, let_idx, let_ptr, let_vals, h, start, start_letters,
                    is_goal, tail_idx, tail_ptr, tail_vals, n_rays, k, prune, no_repeat,
                    max_states, bound, eps, target_letters, has_target, excl_ptr, excl_vals, homology):
    """Run the search; returns arrays (H vectors of the found classes in homology mode, costs,
    goals, signature ids, path ptr, path vertices, stats, trie parent, trie last letter)."""
    N = mask.shape[0]
    stride = 2 * n_rays + 1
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
    target = np.int64(-1)
    if has_target:
        target = _intern(target_letters, 0, len(target_letters), homology, parent, last, repeat, children,
                         n_rays, stride, vecs, vindex)
    excluded = Dict.empty(key_type=types.int64, value_type=types.boolean)
    for e in range(len(excl_ptr) - 1):
        excluded[_intern(excl_vals, excl_ptr[e], excl_ptr[e + 1], homology, parent, last, repeat,
                         children, n_rays, stride, vecs, vindex)] = True
    out_cost = List.empty_list(types.float64)
    out_goal = List.empty_list(types.int64)
    out_word = List.empty_list(types.int64)
    path_ptr = List.empty_list(types.int64)
    path_ptr.append(0)
    path_vals = List.empty_list(types.int64)
    # stats: expanded, pushed, pruned, truncated, exhausted, max_cost_reached
    stats = np.zeros(6, dtype=np.int64)
    w0 = _intern(start_letters, 0, len(start_letters), homology, parent, last, repeat, children, n_rays, stride, vecs, vindex)
    if no_repeat and repeat[w0]:
        stats[4] = 1
        return _arrays(out_cost, out_goal, out_word, path_ptr, path_vals, stats, parent, last, vecs, homology)
    g = Dict.empty(key_type=types.int64, value_type=types.float64)
    par = Dict.empty(key_type=types.int64, value_type=types.int64)
    key0 = w0 * N + start
    g[key0] = 0.0
    par[key0] = -1
    heap = [(h[start], -0.0, key0)]
    stack = [(0.0, 0.0, key0)]
    stack.pop()
    visits = np.zeros(N, dtype=np.int32)
    seen = Dict.empty(key_type=types.int64, value_type=types.boolean)
    expanded = 0
    pushed = 1
    pruned = 0
    n_found = 0
    while True:
        if len(stack) > 0:
            f, ng, key = stack.pop()
        elif len(heap) > 0:
            f, ng, key = heapq.heappop(heap)
        else:
            stats[4] = 1
            break
        gk = -ng
        if gk > g[key]:
            continue
        v = key % N
        if prune:
            if visits[v] >= k:
                pruned += 1
                continue
            visits[v] += 1
        if f > bound:
            stats[5] = 1
            break
        if expanded >= max_states:
            stats[3] = 1
            break
        expanded += 1
        w = key // N
        if is_goal[v]:
            wf = w
            t = tail_idx[v]
            if t >= 0:
                for i in range(tail_ptr[t], tail_ptr[t + 1]):
                    wf = _append(homology, wf, tail_vals[i], parent, last, repeat, children, n_rays, stride, vecs, vindex)
            if wf not in seen and not (no_repeat and repeat[wf]):
                seen[wf] = True
                if wf not in excluded and (not has_target or wf == target):
                    n_found += 1
                    out_cost.append(gk)
                    out_goal.append(v)
                    out_word.append(wf)
                    kk = key
                    start_at = len(path_vals)
                    while kk != -1:
                        path_vals.append(kk % N)
                        kk = par[kk]
                    # reverse this path in place
                    i, j = start_at, len(path_vals) - 1
                    while i < j:
                        tmp = path_vals[i]
                        path_vals[i] = path_vals[j]
                        path_vals[j] = tmp
                        i += 1
                        j -= 1
                    path_ptr.append(len(path_vals))
                    if has_target or (k > 0 and n_found >= k):
                        break
        f_flat = f + eps
        m = mask[v]
        li = v * 8
        for d in range(8):
            if not (m >> d) & 1:
                continue
            u = v + offs[d]
            w2 = w
            e = let_idx[li + d]
            if e >= 0:
                for i in range(let_ptr[e], let_ptr[e + 1]):
                    w2 = _append(homology, w2, let_vals[i], parent, last, repeat, children, n_rays, stride, vecs, vindex)
                if no_repeat and repeat[w2]:
                    continue
            g2 = gk + costs[d]
            f2 = g2 + h[u]
            if f2 > bound:
                continue
            k2 = w2 * N + u
            old = g.get(k2, np.inf)
            if g2 < old - eps:
                g[k2] = g2
                par[k2] = key
                if f2 <= f_flat:
                    stack.append((f2, -g2, k2))
                else:
                    heapq.heappush(heap, (f2, -g2, k2))
                pushed += 1
    stats[0] = expanded
    stats[1] = pushed
    stats[2] = pruned
    # Plain arrays out: touching numba's typed containers from Python would compile more code.
    return _arrays(out_cost, out_goal, out_word, path_ptr, path_vals, stats, parent, last, vecs, homology)


@njit(cache=True, nogil=True)
def grid_distances(mask, offs, costs, sources):
    """Dijkstra on the plain grid graph from ``sources``: distance of every cell (inf if
    unreachable). Same values as ``astar.plain_distances`` (scipy), without building a matrix."""
    N = mask.shape[0]
    dist = np.full(N, np.inf)
    heap = [(0.0, np.int64(0))]
    heap.pop()
    for s in sources:
        dist[s] = 0.0
        heap.append((0.0, np.int64(s)))
    heapq.heapify(heap)
    while len(heap) > 0:
        d, v = heapq.heappop(heap)
        if d > dist[v]:
            continue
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


def word_of(w: int, parent, last) -> tuple[int, ...]:
    out = []
    while w > 0:
        out.append(int(last[w]))
        w = int(parent[w])
    return tuple(reversed(out))


def warm_up() -> None:
    """Compile (or load from the on-disk cache) the kernel with a search on a tiny grid."""
    from topocli.search.astar import ClassSearch
    from topocli.search.classes import build_graph
    from topocli.world.model import World

    world = World.model_validate({"workspace": {"xmin": 0, "ymin": 0, "xmax": 4, "ymax": 4},
                                  "grid": {"resolution": 1.0},
                                  "obstacles": [{"type": "disk", "center": [2.0, 2.0], "radius": 0.4}]})
    graph = build_graph(world, None, None, 0.0)
    list(ClassSearch(graph, graph.vertex_at((0.5, 0.5)), [graph.vertex_at((3.5, 3.5))], k=2,
                     engine="compiled"))


if __name__ == "__main__":
    warm_up()
