"""Decoupled planning (section 6.4.2): one h-augmented search per robot, run concurrently,
goal cells bookmarked per new class in cost order, compatible pairs checked as they arrive.

Termination: with the best compatible pair so far costing ``c*`` (sum) or ``max*`` (sorted
lexicographic order), robot j stops once its next class costs more than ``c* - lb_other``
(``lb_other``: the other robot's cheapest possible cost, its plain distance to a goal edge) or
than ``max*``. Classes are found in increasing cost, so no later one can do better; when both
searches stop the best pair is optimal.

``workers``: ``processes`` runs the two searches in forked processes (both cores), ``threads`` in
two threads (concurrent, not parallel, under the GIL), ``serial`` interleaves them in cost order
in one thread. The concurrent searches exchange bookmarks and bounds in lockstep rounds
(:class:`SyncedBound`), so their result and statistics are deterministic too.
"""

from __future__ import annotations

import ctypes
import math
import os
import queue as _queue
import signal
import sys
import threading
import time
from collections.abc import Callable
from dataclasses import dataclass, field, replace
from typing import Literal

from topocli.separate.pairs import CostOrder, PairIndex, lower_bound_other, pair_key, robot_vector
from topocli.separate.problem import Problem
from topocli.search.classes import warm_up
from topocli.search.engine import Bound, SearchStats, compiled_available
from topocli.separate.search import Bookmark, RobotSearch

Workers = Literal["processes", "threads", "serial"]
_PR_SET_PDEATHSIG = 1  # linux/prctl.h


@dataclass
class PairSolution:
    """The best compatible pair a planner found (costs include the start stubs)."""

    b1: Bookmark
    b2: Bookmark
    key: tuple[float, float]


@dataclass
class DecoupledOutcome:
    """What the decoupled planner returns."""

    best: PairSolution | None
    stats: list[SearchStats]
    bookmarks: list[list[tuple[float, int]]]
    pairs_checked: int
    cell_counts: list[list[int] | None] = field(default_factory=lambda: [None, None])
    truncated: bool = False
    worker_peak_mib: list[float] = field(default_factory=list)


def _make_search(problem: Problem, robot: int, bound, max_states: int | None, count: bool) -> RobotSearch:
    return RobotSearch(problem, robot, bound=bound, max_states=max_states, count_cells=count)


class _Matcher:
    """Main-thread logic: receive bookmarks, match pairs, keep the best, compute the bounds."""

    def __init__(self, problem: Problem, order: CostOrder, lbs: tuple[float, float]) -> None:
        self.problem = problem
        self.order = order
        self.index = PairIndex(problem)
        self.best: PairSolution | None = None
        self.lbs = lbs
        self.checked = 0
        self.log: list[list[tuple[float, int]]] = [[], []]

    def receive(self, b: Bookmark) -> None:
        p = self.problem
        cost = b.cost + p.stub_cost[b.robot]
        b = replace(b, cost=cost)
        share = robot_vector(p, b.robot, b.word, b.down_key)
        mates = self.index.add(b.robot, b.side, share, b)
        self.log[b.robot].append((cost, len(b.word)))
        for m in mates:
            self.checked += 1
            b1, b2 = (b, m) if b.robot == 0 else (m, b)
            key = pair_key(b1.cost, b2.cost, self.order)
            tie = (key, b1.cost, b2.cost, b1.word, b2.word, b1.vertex, b2.vertex)
            if self.best is None or tie < (self.best.key, self.best.b1.cost, self.best.b2.cost, self.best.b1.word,
                                           self.best.b2.word, self.best.b1.vertex, self.best.b2.vertex):
                self.best = PairSolution(b1=b1, b2=b2, key=key)

    def bound(self, robot: int) -> float:
        """Bound on robot's search cost (grid cost, i.e. without its start stub)."""
        best = self.best.key if self.best is not None else None
        lim = lower_bound_other(self.order, best, self.lbs[1 - robot])
        return lim - self.problem.stub_cost[robot]


def plan_decoupled(problem: Problem, order: CostOrder = "sum", max_states: int | None = 1_000_000,
                   workers: Workers = "processes", count_cells: bool = True,
                   progress: Callable[[str], None] | None = None) -> DecoupledOutcome:
    """Run the decoupled planner.

    Parameters
    ----------
    problem
        The separation problem.
    order
        ``sum`` or ``max`` (sorted lexicographic) pair order.
    max_states
        Expansion budget per robot.
    workers
        ``processes``, ``threads`` or ``serial``.
    count_cells
        Record per-cell expansion counts (for the plot).
    progress
        Optional callback for log lines.
    """
    lbs = tuple(float(min(problem.dist[k][1][problem.start_v[k]], problem.dist[k][2][problem.start_v[k]]))
                + problem.stub_cost[k] for k in range(2))
    matcher = _Matcher(problem, order, lbs)  # type: ignore[arg-type]
    if workers == "serial":
        return _serial(problem, matcher, max_states, count_cells)
    if workers == "threads":
        return _threads(problem, matcher, max_states, count_cells)
    return _processes(problem, matcher, max_states, count_cells)


def _outcome(matcher: _Matcher, stats, counts) -> DecoupledOutcome:
    return DecoupledOutcome(best=matcher.best, stats=stats, bookmarks=matcher.log, pairs_checked=matcher.checked,
                            cell_counts=counts, truncated=any(s.truncated for s in stats))


def _serial(problem: Problem, matcher: _Matcher, max_states, count_cells) -> DecoupledOutcome:
    bounds = [Bound(), Bound()]
    searches = [_make_search(problem, k, bounds[k], max_states, count_cells) for k in range(2)]
    its = [iter(s) for s in searches]
    heads: list[Bookmark | None] = [next(it, None) for it in its]
    while any(hd is not None for hd in heads):
        k = min((i for i in range(2) if heads[i] is not None), key=lambda i: (heads[i].cost, i))  # type: ignore
        b = heads[k]
        if b.cost > matcher.bound(k):  # type: ignore[union-attr]
            heads[k] = None
            searches[k].stats.max_cost_reached = True
            continue
        matcher.receive(b)  # type: ignore[arg-type]
        for i in range(2):
            bounds[i].value = matcher.bound(i)
        heads[k] = next(its[k], None)
    return _outcome(matcher, [s.stats for s in searches], [s.cell_counts for s in searches])


class SyncedBound:
    """A worker's bound that is only ever changed at synchronisation rounds (lockstep).

    Every ``every``-th read of ``value`` (the compiled engine reads it once per chunk of
    expansions, the Python engine at every pop) sends ``("sync",)`` on ``channel`` and waits
    for the coordinator's new bound. The coordinator answers a round only when every running
    search has reached it, after feeding the matcher all bookmarks sent before it in one fixed
    order, so what each search sees, expands and finds depends on nothing but the inputs: the
    concurrent planners give the same ``plan.json`` on an idle or a loaded machine.
    """

    def __init__(self, channel, every: int) -> None:
        self.channel = channel
        self.every = every
        self.reads = 0
        self.current = math.inf

    @property
    def value(self) -> float:
        if self.reads % self.every == 0:
            self.channel.send(("sync", None))
            self.current = self.channel.recv()
        self.reads += 1
        return self.current


def _search_loop(search: RobotSearch, bound: SyncedBound, channel, pack: Callable[[Bookmark], object]) -> None:
    """A worker's part: stream bookmarks until the search ends or passes its bound."""
    for b in search:
        channel.send(("b", pack(b)))
        if b.cost > bound.current:
            break


def _coordinate(matcher: _Matcher, channels: list, unpack: Callable[[int, object], Bookmark],
                alive: Callable[[int], bool]) -> list:
    """The coordinator's part of the lockstep protocol (see :class:`SyncedBound`).

    Returns the ``done`` payload of each search."""
    pending: list[list[Bookmark]] = [[], []]
    waiting = [False, False]
    finished = [False, False]
    done: list = [None, None]
    bounds = [math.inf, math.inf]
    while True:
        for k in range(2):  # read each running search up to its next round (or its end)
            while not finished[k] and not waiting[k]:
                if not channels[k].poll(1.0):
                    if not alive(k) and not channels[k].poll(0):
                        raise RuntimeError(f"the search process of robot {k + 1} died; try --workers serial")
                    continue
                kind, payload = channels[k].recv()
                if kind == "b":
                    pending[k].append(unpack(k, payload))
                elif kind == "sync":
                    waiting[k] = True
                else:
                    finished[k], done[k] = True, payload
        arrived = sorted(pending[0] + pending[1], key=lambda b: (b.cost, b.robot))
        pending = [[], []]
        for b in arrived:
            if b.cost <= bounds[b.robot]:
                matcher.receive(b)
                bounds = [matcher.bound(0), matcher.bound(1)]
        if all(finished):
            return done
        for k in range(2):
            if waiting[k]:
                waiting[k] = False
                channels[k].send(bounds[k])


class _QueueChannel:
    """One end of a two-queue channel between threads, with a Pipe's ``send/recv/poll``."""

    def __init__(self, inbox: _queue.Queue, outbox: _queue.Queue) -> None:
        self.inbox, self.outbox = inbox, outbox
        self._held: list = []

    def send(self, msg) -> None:
        self.outbox.put(msg)

    def recv(self):
        return self._held.pop() if self._held else self.inbox.get()

    def poll(self, timeout: float) -> bool:
        if self._held:
            return True
        try:
            self._held.append(self.inbox.get(timeout=timeout) if timeout else self.inbox.get_nowait())
        except _queue.Empty:
            return False
        return True


def _sync_every(search: RobotSearch) -> int:
    return 1 if search.search.uses_compiled() else 1024


def _threads(problem: Problem, matcher: _Matcher, max_states, count_cells) -> DecoupledOutcome:
    pairs = [(_queue.Queue(), _queue.Queue()) for _ in range(2)]
    parent_ends = [_QueueChannel(a, b) for a, b in pairs]
    child_ends = [_QueueChannel(b, a) for a, b in pairs]
    searches: list = [None, None]

    def work(k: int) -> None:  # the search is made in its thread: making it may read the bound
        try:
            bound = SyncedBound(child_ends[k], 1)
            searches[k] = _make_search(problem, k, bound, max_states, count_cells)
            bound.every = _sync_every(searches[k])
            _search_loop(searches[k], bound, child_ends[k], lambda b: b)
        finally:
            child_ends[k].send(("done", None))

    threads = [threading.Thread(target=work, args=(k,), daemon=True) for k in range(2)]
    for t in threads:
        t.start()
    _coordinate(matcher, parent_ends, lambda k, b: b, lambda k: threads[k].is_alive())
    for t in threads:
        t.join()
    return _outcome(matcher, [s.stats for s in searches], [s.cell_counts for s in searches])


def die_with_parent(parent_pid: int, poll_s: float = 0.2) -> None:
    """Make this (forked) process end as soon as its parent does, however the parent ends
    (SIGKILL included): on Linux the kernel's parent-death signal; everywhere a daemon thread
    that notices the re-parenting. Interrupts are the parent's to handle, so SIGINT (Ctrl-C
    reaches the whole process group) is ignored here; the parent terminates its workers."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    if sys.platform.startswith("linux"):
        try:
            ctypes.CDLL(None, use_errno=True).prctl(_PR_SET_PDEATHSIG, signal.SIGKILL)
        except (OSError, AttributeError):
            pass

    def watch() -> None:
        while os.getppid() == parent_pid:
            time.sleep(poll_s)
        os._exit(1)

    if os.getppid() != parent_pid:  # the parent died before we got here
        os._exit(1)
    threading.Thread(target=watch, daemon=True, name="parent-watch").start()


def _pack(b: Bookmark) -> tuple:
    return (b.cost, b.side, b.word, b.vertex, b.vertices, b.down_key)


def _unpack(k: int, payload: tuple) -> Bookmark:
    cost, side, word, vertex, vertices, dk = payload
    return Bookmark(robot=k, cost=cost, side=side, word=word, vertex=vertex, vertices=vertices, down_key=dk)


def _worker(problem: Problem, k: int, channel, max_states, count_cells, parent_pid: int) -> None:
    die_with_parent(parent_pid)
    bound = SyncedBound(channel, 1)
    search = _make_search(problem, k, bound, max_states, count_cells)
    bound.every = _sync_every(search)
    try:
        _search_loop(search, bound, channel, _pack)
    finally:
        import resource  # POSIX only, as is this fork-only code path

        peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0
        channel.send(("done", (search.stats, search.cell_counts, peak)))


def _processes(problem: Problem, matcher: _Matcher, max_states, count_cells) -> DecoupledOutcome:
    import multiprocessing as mp

    try:
        ctx = mp.get_context("fork")
    except ValueError:  # no fork on this platform
        return _threads(problem, matcher, max_states, count_cells)
    if mp.current_process().daemon:  # e.g. a Dask worker: it may not have children; same result
        return _threads(problem, matcher, max_states, count_cells)
    if compiled_available():  # load the compiled kernel once, here: the forked workers inherit it
        warm_up()
    ends = [ctx.Pipe(duplex=True) for _ in range(2)]
    procs = [ctx.Process(target=_worker, args=(problem, k, ends[k][1], max_states, count_cells, os.getpid()),
                         daemon=True) for k in range(2)]
    for p in procs:
        p.start()
    try:
        done = _coordinate(matcher, [e[0] for e in ends], _unpack, lambda k: procs[k].is_alive())
    except BaseException:  # interrupted (Ctrl-C, SIGTERM) or failed: stop the workers now
        for p in procs:
            p.terminate()
        raise
    finally:
        for p in procs:
            p.join(timeout=5)
            if p.is_alive():
                p.kill()
    stats = [d[0] for d in done]
    counts = [d[1] for d in done]
    peaks = [d[2] for d in done]
    result = _outcome(matcher, stats, counts)
    result.worker_peak_mib = peaks
    return result
