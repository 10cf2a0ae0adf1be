"""Time stepping of the quasi-static towing model and the per-step verification."""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

import numpy as np

from topocli.tow.ground import (cable_rows, integrate_pose, normal_forces, rot, solve_twist,
                                support_matrices)
from topocli.result import Check
from topocli.tow.body import footprint
from topocli.tow.ground_model import GroundScene
from topocli.tow.ground_result import FinalState, GroundResult, GroundVerification, PlanInfo, RobotTrace
from topocli.tow.motion import Trajectory

TOL = 1e-5  # relative tolerance of the verification checks


class StepBudget:
    """The time steps one request may simulate in all (its simulations share it).

    A simulation asks for the steps it needs with :meth:`grant` before allocating anything, so
    a tiny ``dt`` or a far goal cannot exhaust memory; when it got fewer than it asked for it
    raises :class:`StepBudgetExhausted` with its partial trace after running them.

    Parameters
    ----------
    limit
        Steps in all.
    progress
        Called with the number of steps taken so far, every few hundred steps.
    """

    def __init__(self, limit: int, progress: Callable[[int], None] | None = None) -> None:
        if limit < 1:
            raise ValueError("the step budget must be at least 1")
        self.limit = int(limit)
        self.used = 0
        self.progress = progress

    def grant(self, wanted: int) -> int:
        """How many of ``wanted`` steps may run (at least 1 while any are left)."""
        return max(0, min(int(wanted), self.limit - self.used))

    def spend(self, steps: int) -> None:
        """Record ``steps`` taken."""
        self.used += int(steps)
        if self.progress is not None:
            self.progress(self.used)


class StepBudgetExhausted(Exception):
    """The step budget ran out; ``trace`` is what was simulated until then."""

    def __init__(self, trace: "SimTrace", limit: int) -> None:
        super().__init__(f"the step budget of {limit:,} steps ran out")
        self.trace = trace
        self.limit = limit


@dataclass
class TowSystem:
    """The payload and cables as plain arrays (body frame)."""

    supports: np.ndarray  # (3, 2)
    mass: float
    mu: float
    gravity: float
    anchors: np.ndarray  # (m, 2)
    lengths: np.ndarray  # (m,)
    lam_n: np.ndarray = field(init=False)
    B: np.ndarray = field(init=False)
    w: np.ndarray = field(init=False)

    def __post_init__(self) -> None:
        self.lam_n = normal_forces(self.supports, self.mass, self.gravity)
        self.B = support_matrices(self.supports)
        self.w = self.mu * self.lam_n

    @classmethod
    def from_scene(cls, scene: GroundScene) -> "TowSystem":
        """Arrays of a scene's payload and cables."""
        p = scene.payload
        return cls(np.asarray(p.supports, dtype=float), p.mass, p.mu, p.gravity,
                   np.array([r.anchor for r in scene.robots], dtype=float),
                   np.array([r.cable_length for r in scene.robots], dtype=float))


def default_start(pose: Sequence[float], anchor: Sequence[float], length: float) -> np.ndarray:
    """Robot start with a taut cable on the line from the centre of mass through the anchor."""
    a = np.asarray(anchor, dtype=float)
    n = float(np.linalg.norm(a))
    d = a / n if n > 1e-12 else np.array([1.0, 0.0])
    R = rot(pose[2])
    return np.asarray(pose[:2], dtype=float) + R @ (a + length * d)


def robot_trajectories(scene: GroundScene) -> list[Trajectory]:
    """Each robot's trajectory (its start resolved)."""
    out = []
    for r in scene.robots:
        start = r.start if r.start is not None else default_start(scene.payload.pose, r.anchor,
                                                                   r.cable_length)
        out.append(Trajectory(start, r.motion))
    return out


def wrap(a: float) -> float:
    """Angle wrapped into (-pi, pi]."""
    w = math.atan2(math.sin(a), math.cos(a))
    return math.pi if w == -math.pi else w


def phis(system: TowSystem, pose: np.ndarray, robots: np.ndarray) -> np.ndarray:
    """phi_j: angle from the centre-of-mass-to-anchor line to each cable (eq. 5.1.22)."""
    R = rot(pose[2])
    rho = system.anchors @ R.T
    P = pose[:2] + rho
    d = robots - P
    out = np.zeros(len(robots))
    for j in range(len(robots)):
        if np.linalg.norm(rho[j]) < 1e-12 or np.linalg.norm(d[j]) < 1e-12:
            continue
        out[j] = wrap(math.atan2(d[j, 1], d[j, 0]) - math.atan2(rho[j, 1], rho[j, 0]))
    return out


@dataclass
class SimTrace:
    """Raw arrays of a simulation (every step)."""

    times: np.ndarray
    poses: np.ndarray  # (N+1, 3)
    robots: np.ndarray  # (N+1, m, 2)
    tensions: np.ndarray  # (N+1, m)
    xis: np.ndarray  # (N, 3)
    checks: dict[str, float]
    failures: int
    wall: float
    stopped: str | None = None  # why the run ended early (the robots' motion is infeasible)


def simulate_arrays(system: TowSystem, pose0: Sequence[float], robots: np.ndarray,
                    dt: float, max_stretch: float = 0.02, budget: StepBudget | None = None) -> SimTrace:
    """Run the quasi-static model for prescribed robot positions.

    Parameters
    ----------
    system
        Payload and cables.
    pose0
        Initial payload pose (X, Y, theta).
    robots
        (N+1, m, 2) robot positions at times 0, dt, ..., N dt.
    dt
        Time step.
    max_stretch
        Relative cable stretch at which the prescribed robot motion counts as infeasible (the
        robots pull apart faster than any payload motion can follow); the run stops there.
    budget
        Counts the steps taken (and reports progress); the caller sized ``robots`` by it.

    Returns
    -------
    SimTrace
        Poses, tensions, twists and the worst violation of each optimality condition.
    """
    t0 = time.perf_counter()
    n = robots.shape[0] - 1
    m = robots.shape[1]
    poses = np.zeros((n + 1, 3))
    poses[0] = pose0
    tensions = np.zeros((n + 1, m))
    xis = np.zeros((n, 3))
    scale_f = system.mu * system.mass * system.gravity
    chk = dict(eq=0.0, cone=0.0, diss=0.0, comp=0.0, slack=math.inf, tmin=math.inf, stretch=-math.inf)
    failures = 0
    L = system.lengths
    stopped = None
    reported = 0
    for k in range(n):
        if budget is not None and k - reported >= 500:
            budget.spend(k - reported)
            reported = k
        pose = poses[k]
        Rm = rot(pose[2])
        P = pose[:2] + system.anchors @ Rm.T
        stretches = (np.linalg.norm(robots[k] - P, axis=1) - L) / L
        stretch = float(np.max(stretches))
        chk["stretch"] = max(chk["stretch"], stretch)
        if stretch > max_stretch:
            j = int(np.argmax(stretches))
            stopped = (f"at t = {k * dt:.3g} s cable {j} is stretched by {100 * stretch:.2g} %: the "
                       "robots pull apart in a way no payload motion can follow")
            n = k
            break
        dn = robots[k + 1] - P
        dd = np.linalg.norm(dn, axis=1)
        active = dd >= L
        idx = np.flatnonzero(active)
        u_body = (dn[idx] / dd[idx, None]) @ Rm
        A = cable_rows(u_body, system.anchors[idx])
        b = (dd[idx] - L[idx]) / dt
        sol = solve_twist(A, b, system.B, system.w)
        if not sol.ok:
            failures += 1
            if "Infeasible" in sol.status:
                stopped = (f"at t = {k * dt:.3g} s no payload twist satisfies every taut cable "
                           "(the robots' motion is kinematically incompatible)")
                n = k
                break
        xi = sol.xi
        xis[k] = xi
        tensions[k, idx] = sol.tensions
        if len(idx):
            _check_step(chk, system, A, b, sol.xi, sol.tensions, sol.friction, scale_f,
                        max(float(np.max(np.abs(b))), 1e-9))
        poses[k + 1] = integrate_pose(pose, xi, dt)
    if stopped is not None:
        poses, robots, tensions, xis = poses[:n + 1], robots[:n + 1], tensions[:n + 1], xis[:n]
    else:
        P = poses[n, :2] + system.anchors @ rot(poses[n, 2]).T
        chk["stretch"] = max(chk["stretch"], float(np.max((np.linalg.norm(robots[n] - P, axis=1) - L) / L)))
    tensions[n] = tensions[n - 1] if n > 0 else 0.0
    if budget is not None:
        budget.spend(n - reported)
    return SimTrace(np.arange(n + 1) * dt, poses, robots, tensions, xis, chk, failures,
                    time.perf_counter() - t0, stopped)


def _check_step(chk: dict[str, float], system: TowSystem, A: np.ndarray, b: np.ndarray,
                xi: np.ndarray, lam: np.ndarray, friction: np.ndarray, scale_f: float,
                scale_v: float) -> None:
    """Update the worst violations of eq. 5.1.6, 5.1.8, 5.1.12, 5.1.14 for one step."""
    B = system.B
    eq = sum(B[i].T @ friction[i] for i in range(3)) + A.T @ lam
    chk["eq"] = max(chk["eq"], float(np.linalg.norm(eq)) / scale_f)
    slack = A @ xi - b
    chk["slack"] = min(chk["slack"], float(np.min(slack)) / scale_v)
    chk["comp"] = max(chk["comp"], float(np.max(np.abs(lam * slack))) / (scale_f * scale_v))
    chk["tmin"] = min(chk["tmin"], float(np.min(lam)) / scale_f)
    for i in range(3):
        ft = float(np.linalg.norm(friction[i]))
        cap = system.mu * system.lam_n[i]
        chk["cone"] = max(chk["cone"], (ft - cap) / scale_f)
        v = B[i] @ xi
        nv = float(np.linalg.norm(v))
        if nv > 1e-4 * scale_v:
            chk["diss"] = max(chk["diss"], float(np.linalg.norm(friction[i] + cap * v / nv)) / scale_f)


def verification_of(trace: SimTrace, collision_free: bool | None = None) -> GroundVerification:
    """Summarise a trace's checks; ``passed`` when every condition holds to tolerance."""
    c = trace.checks
    n = len(trace.xis)
    slack = c["slack"] if math.isfinite(c["slack"]) else 0.0
    tmin = c["tmin"] if math.isfinite(c["tmin"]) else 0.0
    checks = [Check(name="solver_ok", passed=trace.failures == 0, detail=f"{trace.failures} failed step(s)"),
              Check(name="equilibrium_5_1_8", passed=c["eq"] < 1e-4, detail=f"{c['eq']:.3g}"),
              Check(name="friction_cone_5_1_12", passed=c["cone"] < 1e-4, detail=f"{max(c['cone'], 0.0):.3g}"),
              Check(name="max_dissipation_5_1_14", passed=c["diss"] < 1e-2, detail=f"{c['diss']:.3g}"),
              Check(name="complementarity_5_1_6", passed=c["comp"] < 1e-4, detail=f"{c['comp']:.3g}"),
              Check(name="cable_constraints", passed=slack > -1e-4 and tmin > -1e-6,
                    detail=f"slack {slack:.3g}, tension {tmin:.3g}"),
              Check(name="cable_stretch", passed=c["stretch"] < 1e-2, detail=f"{c['stretch']:.3g}")]
    if collision_free is not None:
        checks.append(Check(name="collision_free", passed=collision_free,
                            detail="payload footprints, robots and cables against the obstacles as given"))
    return GroundVerification(passed=all(ch.passed for ch in checks), checks=checks,
                              method="eq. 5.1.6-5.1.14 from each step's primal and dual values; shapely "
                                     "intersection of footprints and cables with the obstacles",
                              steps=n, solver_failures=trace.failures,
                              max_equilibrium_residual=c["eq"], max_friction_cone_excess=max(c["cone"], 0.0),
                              max_dissipation_gap=c["diss"], max_complementarity=c["comp"],
                              min_constraint_slack=slack, min_tension=tmin,
                              max_cable_stretch=c["stretch"], collision_free=collision_free)


def eq_5_1_23_residual(system: TowSystem, pose: np.ndarray, robots: np.ndarray,
                       velocity: np.ndarray) -> float | None:
    """|sin| of the angle between the eq. 5.1.22 cable force direction and the robots' velocity.

    Returns ``None`` unless there are exactly two robots moving (with the given common velocity).
    """
    if len(robots) != 2 or float(np.linalg.norm(velocity)) < 1e-12:
        return None
    Rm = rot(pose[2])
    vb = Rm.T @ velocity
    ph = phis(system, pose, robots)
    rho = np.linalg.norm(system.anchors, axis=1)
    al = np.arctan2(system.anchors[:, 1], system.anchors[:, 0])
    num = rho[1] * math.sin(ph[1]) * math.sin(al[0] + ph[0]) - rho[0] * math.sin(ph[0]) * math.sin(al[1] + ph[1])
    den = rho[1] * math.sin(ph[1]) * math.cos(al[0] + ph[0]) - rho[0] * math.sin(ph[0]) * math.cos(al[1] + ph[1])
    f = np.array([den, num])
    nf = float(np.linalg.norm(f))
    if nf < 1e-12:  # both cables through the centre of mass: pure translation trivially
        return 0.0
    return abs(float(f[0] * vb[1] - f[1] * vb[0])) / (nf * float(np.linalg.norm(vb)))


def default_outline(scene: GroundScene) -> list[tuple[float, float]]:
    """The payload footprint: the given outline or the hull of supports and anchors."""
    return footprint(scene.payload.supports, [r.anchor for r in scene.robots], scene.payload.outline)


def budget_times(wanted: int, dt: float, budget: StepBudget | None) -> tuple[np.ndarray, bool]:
    """The sample times ``0, dt, ..., n dt`` of a simulation wanting ``wanted`` steps, cut to the
    budget; and whether they were cut."""
    n = budget.grant(wanted) if budget is not None else wanted
    return np.arange(max(n, 0) + 1) * dt, n < wanted


def simulate_scene(scene: GroundScene, budget: StepBudget | None = None) -> tuple[SimTrace, TowSystem]:
    """Simulate a scene's prescribed robot motion.

    Raises
    ------
    StepBudgetExhausted
        When the motion needs more steps than the budget grants (after simulating those).
    """
    system = TowSystem.from_scene(scene)
    trajs = robot_trajectories(scene)
    dt = scene.simulation.dt
    duration = scene.simulation.duration or max((t.duration for t in trajs), default=0.0)
    times, cut = budget_times(max(1, int(round(duration / dt))), dt, budget)
    robots = np.stack([t.positions(times) for t in trajs], axis=1)
    trace = simulate_arrays(system, scene.payload.pose, robots, dt, budget=budget)
    if cut and trace.stopped is None:
        raise StepBudgetExhausted(trace, budget.limit)
    return trace, system


def build_result(scene: GroundScene, system: TowSystem, trace: SimTrace, *, mode: str = "simulate",
                 collision_free: bool | None = None, obstacles: list[list[tuple[float, float]]] | None = None,
                 reason: str = "simulated", message: str = "", plan: PlanInfo | None = None) -> GroundResult:
    """Assemble the :class:`GroundResult` of a trace.

    ``reason`` is the caller's finding (``simulated``, ``goal_reached``, ``not_converged``,
    ``collision``, ``step_budget``); a stretched cable or a solver failure in the trace takes
    precedence. The status follows from the reason (see :class:`GroundResult`), and
    ``finalize`` withholds success when a check failed.
    """
    every = scene.simulation.record_every
    n = len(trace.times) - 1
    keep = list(range(0, n + 1, every))
    if keep[-1] != n:
        keep.append(n)
    ph_all = np.array([phis(system, trace.poses[k], trace.robots[k]) for k in keep])
    scale = system.mu * system.mass * system.gravity
    traces = []
    for j, r in enumerate(scene.robots):
        ten = trace.tensions[keep, j]
        traces.append(RobotTrace(id=r.id, anchor=tuple(r.anchor), cable_length=r.cable_length,
                                 positions=[tuple(p) for p in trace.robots[keep, j]],
                                 tension=ten.tolist(), taut=(ten > 1e-6 * scale).tolist(),
                                 phi=ph_all[:, j].tolist()))
    vel = (trace.robots[n] - trace.robots[n - 1]) / (trace.times[1] - trace.times[0]) if n else np.zeros((1, 2))
    common = vel[0] if len(vel) and np.allclose(vel, vel[0], atol=1e-9) else np.zeros(2)
    final = FinalState(pose=tuple(trace.poses[n]), theta_rate=float(trace.xis[-1, 2]) if n else 0.0,
                       phi=phis(system, trace.poses[n], trace.robots[n]).tolist(),
                       eq_5_1_23_residual=eq_5_1_23_residual(system, trace.poses[n], trace.robots[n], common))
    ver = verification_of(trace, collision_free)
    notes = []
    if trace.stopped is not None:
        status, reason, message = "infeasible", "cable_stretched", trace.stopped
    elif trace.failures:
        status, reason = "error", "solver_failed"
        message = f"the SOCP solver failed on {trace.failures} of {n} steps"
    elif reason == "step_budget":
        status = "truncated"
        notes.append(f"{message}; raise it with --max-steps (or simulation.max_steps in the scene)")
    elif reason == "collision":
        status = "infeasible"
    elif reason == "not_converged":
        status = "truncated"
        notes.append("the planning rounds ran out before the payload ended within tolerance")
    else:
        status = "ok"
    result = GroundResult(status=status, reason=reason, message=message, notes=notes, mode=mode, scene=scene.name, dt=scene.simulation.dt,
                        steps=n, mass=system.mass, mu=system.mu,
                        supports=[tuple(s) for s in system.supports], normal_forces=system.lam_n.tolist(),
                        outline=default_outline(scene), obstacles=obstacles or [],
                        times=trace.times[keep].tolist(), payload=[tuple(p) for p in trace.poses[keep]],
                        robots=traces, final=final, plan=plan, verification=ver)
    result.finalize()
    return result
