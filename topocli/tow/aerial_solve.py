"""`tow aerial`: the direct problem (with equilibria when uniqueness fails) and the inverse problem."""

from __future__ import annotations

import math

import numpy as np

from topocli.result import Check

from topocli.tow.aerial import (DirectSolution, cone_coefficients, inverse_robots, kkt_multipliers,
                                pairs_of, planar_anchors, solve_relaxation, spatial_anchors)
from topocli.tow.aerial_model import AerialScene
from topocli.tow.aerial_result import (AerialResult, AerialVerification, Configuration, DirectInfo,
                                       EquilibriumInfo, InverseSample, Uniqueness)
from topocli.tow.equilibria import coupler_curve, four_bar_equilibria, pendulum_equilibria

TOL = 1e-5


def _config(anchors: np.ndarray, com: np.ndarray, tensions: np.ndarray, mg: float) -> Configuration:
    return Configuration(anchors=np.asarray(anchors).tolist(), com=np.asarray(com).tolist(),
                         tensions=np.asarray(tensions).tolist(), potential=mg * float(com[-1]),
                         feasible=bool(np.all(np.asarray(tensions) >= -TOL * mg)))


def uniqueness(n: int, q: np.ndarray, sol: DirectSolution, size: float) -> Uniqueness:
    """Proposition 5.2.1 (n = 2) or 5.2.2 (n = 3) evaluated for robots ``q`` and solution ``sol``."""
    if n == 1:
        return Uniqueness(condition="n = 1: the pendulum hangs straight down (always unique)",
                          holds=True, value=None)
    if n == 2:
        v = float(np.linalg.norm(q[0] - q[1])) - size
        return Uniqueness(condition="Proposition 5.2.1: ||q1 - q2|| >= R", holds=v >= -1e-12, value=v)
    coef = cone_coefficients(sol.anchors, q)
    v = float(np.nanmin(coef)) if np.isfinite(coef).any() else None
    holds = bool(np.all(np.isfinite(coef)) and np.all(coef > 0))
    return Uniqueness(condition="Proposition 5.2.2: q_i - p_i strictly inside the cone of "
                      "{p_i - p_j, p_i - p_k, e3}", holds=holds, value=v)


def direct_info(scene: AerialScene, q: np.ndarray) -> tuple[DirectInfo, DirectSolution]:
    """Solve the relaxed direct problem for robot positions ``q``."""
    pl = scene.payload
    mg = pl.mass * pl.gravity
    sol = solve_relaxation(q, scene.cable_length, pl.size, pl.mass, pl.gravity, r=pl.com_offset)
    relax = _config(sol.anchors, sol.com, sol.tensions, mg)
    info = DirectInfo(robots=q.tolist(), relaxation=relax, relaxation_status=sol.status,
                      relaxation_tight=sol.tight, payload_gaps=sol.gaps.tolist(),
                      internal_forces=sol.internal.tolist(), uniqueness=uniqueness(scene.n, q, sol, pl.size),
                      configuration=relax if sol.tight else None, solve_time_s=sol.solve_time_s)
    return info, sol


def _verify(q: np.ndarray, conf: Configuration | None, l: float, mg: float, mass: float,
            gravity: float, inverse_err: float | None = None) -> AerialVerification:
    method = "force balance with least-squares multipliers recomputed from the geometry; cable lengths"
    if conf is None:
        return AerialVerification(passed=False, checks=[Check(name="configuration", passed=False,
                                                              detail="no configuration to check")],
                                  method=method, kkt_residual=math.nan, tension_gap=math.nan,
                                  cable_excess=math.nan, min_tension=math.nan, inverse_max_error=inverse_err)
    P = np.asarray(conf.anchors)
    C = np.asarray(conf.com)
    tens, _, res = kkt_multipliers(P, C, q, mass, gravity)
    gap = float(np.max(np.abs(tens - np.asarray(conf.tensions)))) / mg
    excess = float(np.max((np.linalg.norm(P - q, axis=1) - l) / l))
    tmin = float(np.min(tens)) / mg
    checks = [Check(name="force_balance", passed=res < 1e-4, detail=f"{res:.3g}"),
              Check(name="tensions_match", passed=gap < 1e-3, detail=f"{gap:.3g}"),
              Check(name="cables_within_length", passed=excess < 1e-6, detail=f"{excess:.3g}"),
              Check(name="tensions_non_negative", passed=tmin > -1e-6, detail=f"{tmin:.3g}")]
    if inverse_err is not None:
        checks.append(Check(name="inverse_recovered", passed=inverse_err < 1e-4, detail=f"{inverse_err:.3g}"))
    return AerialVerification(passed=all(c.passed for c in checks), checks=checks, method=method,
                              kkt_residual=res, tension_gap=gap, cable_excess=excess, min_tension=tmin,
                              inverse_max_error=inverse_err)


def _local_minima(scene: AerialScene, q: np.ndarray, seed: int, starts: int = 12) -> list[Configuration]:
    """n = 3 without a tight relaxation: local minima of (5.2.12) by SLSQP from seeded starts."""
    from scipy.optimize import minimize

    pl = scene.payload
    l, R, mg = scene.cable_length, pl.size, pl.mass * pl.gravity
    rng = np.random.default_rng(seed)
    found: list[tuple[float, np.ndarray]] = []
    def cable(x: np.ndarray, i: int) -> float:
        return l * l - float(np.sum((x.reshape(3, 3)[i] - q[i]) ** 2))

    def cable_jac(x: np.ndarray, i: int) -> np.ndarray:
        g = np.zeros((3, 3))
        g[i] = -2 * (x.reshape(3, 3)[i] - q[i])
        return g.ravel()

    def edge(x: np.ndarray, i: int, j: int) -> float:
        P = x.reshape(3, 3)
        return float(np.sum((P[i] - P[j]) ** 2)) - R * R

    def edge_jac(x: np.ndarray, i: int, j: int) -> np.ndarray:
        P = x.reshape(3, 3)
        g = np.zeros((3, 3))
        g[i] = 2 * (P[i] - P[j])
        g[j] = -g[i]
        return g.ravel()

    cons = [{"type": "ineq", "fun": cable, "jac": cable_jac, "args": (i,)} for i in range(3)]
    cons += [{"type": "eq", "fun": edge, "jac": edge_jac, "args": (i, j)} for i, j in pairs_of(3)]
    grad = np.zeros((3, 3))
    grad[:, 2] = 1.0 / 3.0
    for _ in range(starts):
        x0 = (q + rng.normal(scale=l, size=(3, 3)) - np.array([0, 0, l])).ravel()
        res = minimize(lambda x: float(np.mean(x.reshape(3, 3)[:, 2])), x0, method="SLSQP",
                       jac=lambda x: grad.ravel(), constraints=cons,
                       options={"maxiter": 300, "ftol": 1e-12})
        if not res.success:
            continue
        P = res.x.reshape(3, 3)
        if any(np.allclose(P, Q, atol=1e-4) for _, Q in found):
            continue
        found.append((float(res.fun), P))
    out = []
    for _, P in sorted(found, key=lambda t: t[0]):
        tens, _, _ = kkt_multipliers(P, P.mean(axis=0), q, pl.mass, pl.gravity)
        out.append(_config(P, P.mean(axis=0), tens, mg))
    return out


def solve_direct(scene: AerialScene, seed: int = 0) -> AerialResult:
    """The direct problem: the payload's configuration for the scene's robot positions.

    When the relaxation is not tight the equilibria are enumerated (n = 2, eq. 5.2.19-5.2.22) or
    local minima searched from seeded starts (n = 3), and the payload's configuration is the
    lowest stable one with non-negative tensions.
    """
    pl = scene.payload
    mg = pl.mass * pl.gravity
    q = np.asarray(scene.robots, dtype=float)
    info, sol = direct_info(scene, q)
    eqs: list[EquilibriumInfo] = []
    counts: dict[str, int] = {}
    minima: list[Configuration] = []
    curve: list[list[list[float]]] = []
    if scene.n in (1, 2):
        raw = (pendulum_equilibria(q[0], scene.cable_length, pl.com_offset, pl.mass, pl.gravity)
               if scene.n == 1 else
               four_bar_equilibria(q, scene.cable_length, pl.size, pl.mass, pl.gravity))
        for e in raw:
            eqs.append(EquilibriumInfo(angles=list(e.angles), configuration=_config(e.anchors, e.com, e.tensions, mg),
                                       second_derivative=e.second_derivative, stable=e.stable))
        counts = {"total": len(eqs), "stable": sum(e.stable for e in eqs),
                  "unstable": sum(not e.stable for e in eqs),
                  "stable_feasible": sum(e.stable and e.configuration.feasible for e in eqs)}
        if scene.n == 2:
            for br in coupler_curve(q, scene.cable_length, pl.size):
                ok = np.isfinite(br[:, 0])
                edges = np.flatnonzero(np.diff(np.concatenate([[0], ok.astype(int), [0]])))
                for a, b in zip(edges[::2], edges[1::2]):
                    if b - a > 1:
                        curve.append(br[a:b].tolist())
    if not sol.tight:
        if scene.n == 2:
            cands = [e.configuration for e in eqs if e.stable and e.configuration.feasible]
            info.configuration = cands[0] if cands else None
        elif scene.n == 3:
            minima = _local_minima(scene, q, seed)
            feas = [c for c in minima if c.feasible]
            info.configuration = feas[0] if feas else None
    status, reason, msg = "ok", "solved", ""
    if sol.status not in ("optimal", "optimal_inaccurate"):
        status, reason, msg = "error", "solver_failed", f"the relaxation solver returned {sol.status}"
    elif info.configuration is None:
        status, reason, msg = ("infeasible", "no_stable_configuration",
                               "no stable configuration with all tensions non-negative was found")
    elif not sol.tight:
        msg = "relaxation not tight: the configuration is the lowest stable feasible equilibrium"
    ver = _verify(q, info.configuration, scene.cable_length, mg, pl.mass, pl.gravity)
    return AerialResult(status=status, reason=reason, message=msg, mode="direct", scene=scene.name, n=scene.n,
                        dim=scene.dim, cable_length=scene.cable_length, size=pl.size,
                        com_offset=pl.com_offset, mass=pl.mass, direct=info, equilibria=eqs,
                        equilibrium_counts=counts, local_minima=minima, coupler_curve=curve,
                        seed=seed if scene.n == 3 else None, verification=ver).finalize()


def pose_anchors(scene: AerialScene, pose: list[float]) -> tuple[np.ndarray, np.ndarray]:
    """Anchors and centre of mass of a payload pose."""
    pl = scene.payload
    if scene.n == 3:
        return spatial_anchors(np.asarray(pose, dtype=float), pl.size)
    return planar_anchors(scene.n, np.asarray(pose, dtype=float), pl.size, pl.com_offset)


def solve_inverse(scene: AerialScene) -> AerialResult:
    """The inverse problem: robot positions holding each pose, verified by the direct problem."""
    pl = scene.payload
    mg = pl.mass * pl.gravity
    poses = [scene.pose] if scene.pose is not None else list(scene.path or [])
    samples: list[InverseSample] = []
    last_info: DirectInfo | None = None
    worst = 0.0
    for pose in poses:
        P, C = pose_anchors(scene, pose)
        q, T = inverse_robots(P, C, scene.cable_length, pl.mass, pl.gravity, scene.spread)
        info, sol = direct_info(scene, q)
        solved = bool(np.isfinite(sol.anchors).all())
        err = float(np.max(np.linalg.norm(sol.anchors - P, axis=1))) if solved else math.inf
        worst = max(worst, err)
        t_err = float(np.max(np.abs(sol.tensions - T))) / mg if solved else math.inf
        samples.append(InverseSample(pose=list(pose), anchors=P.tolist(), com=C.tolist(),
                                     robots=q.tolist(), tensions=T.tolist(), direct_back_error=err,
                                     direct_back_tension_error=t_err, direct_back_tight=sol.tight,
                                     uniqueness_holds=info.uniqueness.holds))
        last_info = info
    assert last_info is not None
    bad = [k for k, s in enumerate(samples) if not (s.direct_back_tight and s.uniqueness_holds
                                                     and s.direct_back_error < 1e-4)]
    status, reason = ("ok", "solved") if not bad else ("infeasible", "not_recovered")
    msg = "" if not bad else f"{len(bad)} of {len(samples)} poses not recovered by the direct problem (first: {bad[0]})"
    q_last = np.asarray(samples[-1].robots)
    ver = _verify(q_last, last_info.configuration, scene.cable_length, mg, pl.mass, pl.gravity, worst)
    return AerialResult(status=status, reason=reason, message=msg, mode="inverse", scene=scene.name, n=scene.n,
                        dim=scene.dim, cable_length=scene.cable_length, size=pl.size,
                        com_offset=pl.com_offset, mass=pl.mass, direct=last_info, inverse=samples,
                        verification=ver).finalize()


def solve_aerial(scene: AerialScene, seed: int = 0) -> AerialResult:
    """Direct problem when the scene gives robots, inverse problem when it gives a pose or path."""
    return solve_direct(scene, seed) if scene.robots is not None else solve_inverse(scene)
