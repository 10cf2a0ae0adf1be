"""The simulation driver: runs the compiled loop between frames and events, tracks the cable's
word from its geometry, applies the order-swap update to the target word, and calls a
re-planner on the triggers of 6.5.2.

The re-planner is a callback (``Replanner``) so that this package knows nothing of the
planners; ``topocli.separate.simulate`` supplies one built on the sequential planner.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from topocli.dynamics.chain import joints
from topocli.dynamics.control import Gains, arc_lengths
from topocli.dynamics.events import float_word, lateral_order
from topocli.dynamics.model import Scene
from topocli.dynamics.run import (
    EV_CROSSING,
    EV_ORDER,
    EV_PATH,
    ST_LCP_STEPS,
    ST_LEMKE_FAIL,
    ST_MAX_M,
    ST_MAX_PIVOTS,
    ST_MAX_RESIDUAL,
    ST_MIN_DIST,
    ST_STEPS,
    ST_SUM_M,
    ST_SUM_PIVOTS,
    new_stats,
    run_chunk,
)
from topocli.dynamics.tracking import cable_word
from topocli.dynamics.words import apply_order_change
from topocli.topology.homotopy import Word


@dataclass
class SimState:
    """What a re-planner sees."""

    time: float
    joints: np.ndarray
    centres: np.ndarray
    cable_word: Word
    target_word: Word
    trigger: str
    blocked_robot: int = -1


@dataclass
class NewPlan:
    """A re-planner's answer: new paths from the robots' current positions."""

    paths: tuple[np.ndarray, np.ndarray]
    words: tuple[Word, Word]
    cost: float
    candidates: int = 0
    note: str = ""


Replanner = Callable[[SimState], "NewPlan | None"]


@dataclass
class ReplanRecord:
    time: float
    trigger: str
    cable_word: Word
    target_word: Word
    words: tuple[Word, Word] | None
    cost: float | None
    seconds: float
    candidates: int
    note: str = ""


@dataclass
class Trajectory:
    """Recorded frames: time (k,), joints (k, n+1, 2), disk centres (k, N, 2), robot references."""

    t: list[float] = field(default_factory=list)
    joints: list[np.ndarray] = field(default_factory=list)
    centres: list[np.ndarray] = field(default_factory=list)
    words: list[Word] = field(default_factory=list)

    def arrays(self) -> dict[str, np.ndarray]:
        return {"t": np.asarray(self.t), "joints": np.asarray(self.joints), "objects": np.asarray(self.centres)}


@dataclass
class SimOutcome:
    """Everything a run produced."""

    q: np.ndarray
    qd: np.ndarray
    time: float
    steps: int
    wall: float
    finished: bool
    cable_word: Word
    target_word: Word
    replans: list[ReplanRecord]
    trajectory: Trajectory
    paths: list[tuple[float, np.ndarray]]
    stats: dict[str, float]
    word_changes: int


class Simulator:
    """Cable, robots and disks over time.

    Parameters
    ----------
    scene
        Constant parameters.
    q0, qd0
        Initial state.
    dt
        Time step.
    paths
        The two robots' planned paths (polylines from their current positions).
    gains
        PD gains per robot.
    direction
        Ray direction.
    target_word
        The separating configuration's word ``g_sc`` (its letters follow the order swaps).
    replanner
        Called on a trigger; None disables re-planning.
    frame_every
        Seconds between recorded frames.
    cooldown
        Minimum simulated seconds between two path-blocked re-plans.
    """

    def __init__(self, scene: Scene, q0: np.ndarray, qd0: np.ndarray, dt: float,
                 paths: tuple[np.ndarray, np.ndarray], gains: tuple[Gains, Gains], direction: tuple[float, float],
                 target_word: Word = (), replanner: Replanner | None = None, frame_every: float = 0.05,
                 cooldown: float = 1.0) -> None:
        self.scene = scene
        self.q = np.asarray(q0, dtype=float).copy()
        self.qd = np.asarray(qd0, dtype=float).copy()
        self.dt = float(dt)
        self.direction = (float(direction[0]), float(direction[1]))
        self.gains = np.array([[g.kp, g.kd, g.f_max, g.speed, g.max_lag] for g in gains], dtype=float)
        self.replanner = replanner
        self.frame_steps = max(1, int(round(frame_every / self.dt)))
        self.cooldown = cooldown
        self.t = 0.0
        self.stats = new_stats()
        self.replans: list[ReplanRecord] = []
        self.trajectory = Trajectory()
        self.path_log: list[tuple[float, np.ndarray]] = []
        self._set_paths(paths)
        w = self.joints()
        c = scene.objects(self.q)
        self.fword = np.zeros(max(1, scene.n * scene.n_obj), dtype=np.int64)
        self.fword_len = np.array([float_word(w, np.ascontiguousarray(c), self.direction[0], self.direction[1],
                                              self.fword)], dtype=np.int64)
        self.order = lateral_order(np.ascontiguousarray(c), self.direction[0], self.direction[1]).astype(np.int64)
        self.cable = cable_word(w, c, self.direction)
        self.target = tuple(target_word)
        self.word_changes = 0
        self._last_path_replan = -np.inf
        self._record()

    def _set_paths(self, paths: tuple[np.ndarray, np.ndarray]) -> None:
        self.paths = [np.ascontiguousarray(np.asarray(p, dtype=float).reshape(-1, 2)) for p in paths]
        self.scum = [arc_lengths(p) for p in self.paths]
        self.s_ref = np.zeros(2)
        for p in self.paths:
            self.path_log.append((self.t, p))

    def joints(self) -> np.ndarray:
        return joints(self.q, self.scene.L)

    def _record(self) -> None:
        self.trajectory.t.append(self.t)
        self.trajectory.joints.append(self.joints())
        self.trajectory.centres.append(self.scene.objects(self.q))
        self.trajectory.words.append(self.cable)

    def robots(self) -> np.ndarray:
        w = self.joints()
        return np.array([w[0], w[-1]])

    def arrived(self, tol: float, speed_tol: float) -> bool:
        """Both references at their paths' ends, both robots within ``tol`` of them and slow."""
        w = self.joints()
        ends = [p[-1] for p in self.paths]
        at_end = all(self.s_ref[k] >= self.scum[k][-1] - 1e-12 for k in range(2))
        close = np.hypot(*(w[0] - ends[0])) <= tol and np.hypot(*(w[-1] - ends[1])) <= tol
        n = self.scene.n
        th, dth = self.q[2:n + 2], self.qd[2:n + 2]
        v_right = self.qd[:2] + np.array([-(self.scene.L * np.sin(th)) @ dth, (self.scene.L * np.cos(th)) @ dth])
        v = max(np.hypot(*self.qd[:2]), np.hypot(*v_right))
        return bool(at_end and close and v <= speed_tol)

    def _replan(self, trigger: str, blocked: int = -1) -> None:
        if self.replanner is None:
            return
        state = SimState(time=self.t, joints=self.joints(), centres=self.scene.objects(self.q),
                         cable_word=self.cable, target_word=self.target, trigger=trigger, blocked_robot=blocked)
        t0 = time.perf_counter()
        plan = self.replanner(state)
        seconds = time.perf_counter() - t0
        if plan is not None:
            self._set_paths(plan.paths)
        self.replans.append(ReplanRecord(time=self.t, trigger=trigger, cable_word=self.cable, target_word=self.target,
                                         words=None if plan is None else plan.words,
                                         cost=None if plan is None else plan.cost, seconds=seconds,
                                         candidates=0 if plan is None else plan.candidates,
                                         note="" if plan is None else plan.note))

    def run(self, t_max: float, arrive_tol: float = 0.5, speed_tol: float = 0.05,
            wall_budget: float = np.inf, stop_on_arrival: bool = True) -> SimOutcome:
        """Simulate until both robots have arrived and stopped (if ``stop_on_arrival``), ``t_max``
        or ``wall_budget`` wall seconds."""
        sc = self.scene
        L, m = sc.L, sc.m
        radii = np.ascontiguousarray(sc.radii, dtype=float)
        c_obj = np.ascontiguousarray(sc.c_obj)
        bounds = np.asarray(sc.bounds, dtype=float)
        forces = np.zeros((2, 2))
        wall0 = time.perf_counter()
        finished = False
        until_frame = self.frame_steps
        while self.t < t_max - 1e-12:
            if stop_on_arrival and self.arrived(arrive_tol, speed_tol):
                finished = True
                break
            if time.perf_counter() - wall0 > wall_budget:
                break
            budget = min(until_frame, int(np.ceil((t_max - self.t) / self.dt - 1e-9)))
            check = self.t - self._last_path_replan >= self.cooldown
            old_order = self.order.copy()
            self.q, self.qd, steps, event, blocked = run_chunk(
                self.q, self.qd, self.dt, L, m, sc.m_left, sc.m_right, sc.c_v, sc.c_s, sc.m_obj, c_obj, radii,
                sc.r_end, bounds, sc.delta, self.paths[0], self.scum[0], self.paths[1], self.scum[1], self.s_ref,
                self.gains, self.direction[0], self.direction[1], self.fword, self.fword_len, self.order,
                check and self.replanner is not None, budget, self.stats, forces)
            self.t += steps * self.dt
            until_frame -= steps
            if event in (EV_CROSSING, EV_ORDER):
                word = cable_word(self.joints(), sc.objects(self.q), self.direction)
                if word != self.cable:
                    self.word_changes += 1
                self.cable = word
            if event == EV_ORDER:
                self.target = apply_order_change(self.target, old_order.tolist(), self.order.tolist())
                self._replan("order")
            elif event == EV_PATH:
                self._last_path_replan = self.t
                self._replan("path", blocked)
            if until_frame <= 0:
                self._record()
                until_frame = self.frame_steps
        if self.trajectory.t[-1] != self.t:
            self._record()
        wall = time.perf_counter() - wall0
        st = self.stats
        steps = int(st[ST_STEPS])
        lcp_steps = int(st[ST_LCP_STEPS])
        stats = {
            "steps": steps, "lcp_steps": lcp_steps, "max_contacts": int(st[ST_MAX_M]),
            "mean_contacts": float(st[ST_SUM_M] / max(lcp_steps, 1)),
            "mean_pivots": float(st[ST_SUM_PIVOTS] / max(lcp_steps, 1)), "max_pivots": int(st[ST_MAX_PIVOTS]),
            "max_residual": float(st[ST_MAX_RESIDUAL]), "min_distance": float(st[ST_MIN_DIST]),
            "lemke_failures": int(st[ST_LEMKE_FAIL]),
        }
        return SimOutcome(q=self.q, qd=self.qd, time=self.t, steps=steps, wall=wall, finished=finished,
                          cable_word=self.cable, target_word=self.target, replans=self.replans,
                          trajectory=self.trajectory, paths=self.path_log, stats=stats,
                          word_changes=self.word_changes)
