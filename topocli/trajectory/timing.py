"""Time-allocation refinement (eq. 3.3.2) as an anytime loop.

With ``t_f`` fixed, the segment durations are optimised by descent on the QP's optimal cost
``J*(T)``: a finite-difference gradient in log-durations (one QP per segment), projected so the
durations keep summing to ``t_f``, with a backtracking step. Every accepted step is recorded
as (elapsed time, cost), the anytime curve of Fig. 3.7/3.8.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from topocli.trajectory.qp import QPSolution


@dataclass
class TimingResult:
    """The best solution found and the anytime history."""

    best: QPSolution
    history: list[tuple[float, float]] = field(default_factory=list)
    iterations: int = 0
    qp_solves: int = 0


def refine_durations(solve: Callable[..., QPSolution], durations0: np.ndarray, tf: float,
                     time_limit: float, max_iter: int = 300, min_fraction: float = 0.02,
                     rel_tol: float = 1e-5) -> TimingResult:
    """Improve the durations of a fixed-corridor QP.

    Parameters
    ----------
    solve
        Maps durations (and ``gradient=True``) to the QP solution, with ``dJ*/dT`` when it can;
        otherwise the gradient is taken by finite differences.
    durations0
        Initial durations (positive, summing to ``tf``).
    tf
        Final time.
    time_limit
        Wall-clock budget in seconds (the initial solve always runs).
    max_iter
        Maximum number of descent iterations.
    min_fraction
        Lower bound on each duration as a fraction of ``tf / N_s``.
    rel_tol
        Stop when an iteration improves the cost by less than this fraction.

    Returns
    -------
    TimingResult
    """
    t0 = time.perf_counter()
    T = np.asarray(durations0, dtype=float) * (tf / float(np.sum(durations0)))
    best = solve(T, gradient=True)
    res = TimingResult(best=best, qp_solves=1)
    if best.status != "optimal":
        return res
    res.history.append((time.perf_counter() - t0, best.cost))
    n = len(T)
    if n < 2:
        return res
    tmin = min_fraction * tf / n
    if best.gradient is not None and np.all(T > tmin):
        return _lbfgs(solve, res, T, tf, tmin, t0, time_limit, max_iter, rel_tol)
    z = np.log(T)
    step = 0.5
    h = 1e-4
    for it in range(max_iter):
        if time.perf_counter() - t0 > time_limit:
            break
        if best.gradient is not None:
            # z = log-weights, T = tf softmax(z): dJ/dz_k = T_k (dJ/dT_k - sum_j T_j dJ/dT_j / tf)
            dT = best.gradient
            Tb = best.durations
            g = Tb * (dT - float(Tb @ dT) / tf)
        else:
            g = np.zeros(n)
            for j in range(n):
                zz = z.copy()
                zz[j] += h
                sj = solve(_normalise(np.exp(zz), tf, tmin))
                res.qp_solves += 1
                g[j] = (sj.cost - best.cost) / h if sj.status == "optimal" else 0.0
            g -= g.mean()
        gn = np.linalg.norm(g)
        if gn == 0:
            break
        d = -g / gn
        improved = False
        while step > 1e-4:
            if time.perf_counter() - t0 > time_limit:
                break
            zt = np.log(_normalise(np.exp(z + step * d), tf, tmin))
            st = solve(np.exp(zt), gradient=True)
            res.qp_solves += 1
            if st.status == "optimal" and st.cost < best.cost:
                rel = (best.cost - st.cost) / max(best.cost, 1e-300)
                best, z = st, zt
                res.history.append((time.perf_counter() - t0, best.cost))
                step = min(step * 1.5, 2.0)
                improved = True
                break
            step *= 0.5
        res.iterations = it + 1
        if not improved or rel < rel_tol:
            break
    res.best = best
    return res


def _lbfgs(solve: Callable[..., QPSolution], res: TimingResult, T: np.ndarray, tf: float, tmin: float,
           t0: float, time_limit: float, max_iter: int, rel_tol: float) -> TimingResult:
    """L-BFGS on ``T = tmin + (tf - n tmin) softmax(z)`` with the exact gradient dJ*/dT."""
    from scipy.optimize import minimize

    n = len(T)
    span = tf - n * tmin
    z0 = np.log(np.maximum(T - tmin, 1e-12 * tf) / span)

    def durations(z: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        e = np.exp(z - z.max())
        sig = e / e.sum()
        return tmin + span * sig, sig

    def fun(z: np.ndarray) -> tuple[float, np.ndarray]:
        if time.perf_counter() - t0 > time_limit:
            raise StopIteration
        Tz, sig = durations(z)
        sol = solve(Tz, gradient=True)
        res.qp_solves += 1
        if sol.status != "optimal" or sol.gradient is None:
            return 1e30, np.zeros(n)
        if sol.cost < res.best.cost:
            res.best = sol
            res.history.append((time.perf_counter() - t0, sol.cost))
        g = sol.gradient
        return sol.cost, span * sig * (g - float(sig @ g))

    def callback(*_args: object) -> None:
        res.iterations += 1
        if time.perf_counter() - t0 > time_limit:
            raise StopIteration

    try:
        minimize(fun, z0, jac=True, method="L-BFGS-B", callback=callback,
                 options={"maxiter": max_iter, "ftol": rel_tol * 1e-2, "gtol": 1e-9})
    except StopIteration:
        pass
    return res


def _normalise(T: np.ndarray, tf: float, tmin: float) -> np.ndarray:
    T = np.maximum(T, tmin)
    return T * (tf / T.sum())
