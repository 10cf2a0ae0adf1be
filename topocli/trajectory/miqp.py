"""Section 3.2: the MIQP with homology constraints (eq. 3.2.8), solved by SCIP (PySCIPOpt's own API).

Model (``N_s`` Bezier segments of degree ``p``, durations fixed to the warm start's; ``N_c``
intermediate points per segment on the curve):

- (3.1.1) ``u_l . q_k >= c_l - M1_l b_kl`` for every face line l (outward normal ``u_l``, offset by
  the robot radius), ``sum_{l in o} b_kl <= n_o - 1``; (3.1.2) ``u_l . q_k <= c_l - gap + M2_l (1 - b_kl)``
  (disjoint cells; the gap keeps a point off the line so no crossing can be faked);
- (3.2.1) adjacent points differ in at most one bit per obstacle, linearised with substitution
  binaries ``d = b b'`` (3.2.4): ``d <= b``, ``d <= b'``, ``d >= b + b' - 1``;
- (3.2.3)/(3.2.7) ``H_o = sum_k b_(o,2,k) (b_(o,1,k+1) - b_(o,1,k)) = H_d,o`` through two more
  substitution binaries per obstacle and step;
- every control point of segment j on the free side of one face per obstacle (face binaries
  ``e_jl``, same big-M form): by the convex-hull property the whole curve is collision-free,
  and the chord and arc between adjacent points lie in one convex free region, so the H counted
  from the binaries is the curve's;
- big-M per face from the workspace box (control points are bounded by the box);
- cost ``sum_j ||L_j^T P_j||^2 <= t`` (a convex quadratic constraint; SCIP's objective is linear).

The H_d of (3.2.3) counts crossings of the thesis's rays (face 1 extended beyond the vertex it
shares with the last face); it is obtained from the requested class by counting the warm
start's crossings of those rays. SCIP runs in a child process with a watchdog: a crash or hang
becomes a status. The warm start is the ``guided`` solution with regions restricted to face
half-planes, so that it is feasible for this model.
"""

from __future__ import annotations

import os
import pickle
import subprocess
import sys
import time
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

from topocli.trajectory.bernstein import basis, cost_matrix
from topocli.trajectory.cells import Arrangement, build_arrangement
from topocli.trajectory.check import sample
from topocli.trajectory.context import ClassSolution, Context
from topocli.trajectory.model import SolverInfo
from topocli.trajectory.qp import equality_system, trajectory_cost


def thesis_rays(arr: Arrangement, obstacles) -> list[np.ndarray]:  # noqa: ANN001
    """Per obstacle the polyline ray of eq. 3.2.2: interior point -> offset corner -> far away.

    The corner is where the (offset) lines of the last face and face 1 meet; the ray follows
    face 1's line away from face 1.
    """
    rays = []
    x0, y0, x1, y1 = arr.box
    far = 4.0 * max(x1 - x0, y1 - y0)
    for i, ob in enumerate(obstacles):
        lines = np.nonzero(arr.owner == i)[0]
        l1, ln = lines[0], lines[-1]
        A = np.vstack([arr.U[ln], arr.U[l1]])
        corner = np.linalg.solve(A, np.array([arr.c[ln], arr.c[l1]]))
        u = arr.U[l1]
        r = np.array([u[1], -u[0]])  # minus face 1's direction (CCW faces)
        inside = ob.center if ob.vertices is None else ob.vertices.mean(axis=0)
        rays.append(np.vstack([inside, corner, corner + far * r]))
    return rays


def ray_crossings(path: np.ndarray, ray: np.ndarray) -> int:
    """Signed crossings of a polyline with a polyline ray (+1 when the path crosses it with the
    ray pointing to the path's left, i.e. from face 1's outer side to its inner side)."""
    total = 0
    P = np.asarray(path, float)
    for a, b in zip(ray[:-1], ray[1:]):
        e = b - a
        p, q = P[:-1], P[1:]
        d = q - p

        def cr(x: np.ndarray, y: np.ndarray) -> np.ndarray:
            return x[..., 0] * y[..., 1] - x[..., 1] * y[..., 0]

        s1 = cr(e[None, :], p - a)
        s2 = cr(e[None, :], q - a)
        t1 = cr(d, a[None, :] - p)
        t2 = cr(d, b[None, :] - p)
        hit = (np.sign(s1) != np.sign(s2)) & (np.sign(t1) != np.sign(t2)) & (s1 != s2)
        total += int(np.sum(np.where(cr(e[None, :], d[hit]) < 0, 1, -1)))
    return total


def build_data(ctx: "Context", arr: Arrangement, warm: "ClassSolution", Hd: list[int], n_c: int,
               time_limit: float) -> dict[str, Any]:
    """Everything the SCIP child needs, as plain arrays (picklable)."""
    req = ctx.req
    p = req.degree
    ns = len(warm.control)
    T = np.asarray(warm.durations, float)
    eqs = equality_system(ns, p, T, ctx.bc, ctx.continuity)
    Aeq, beq = eqs.A, eqs.b
    chol = []
    for j in range(ns):
        Q = cost_matrix(p, req.order, float(T[j]))
        w, V = np.linalg.eigh(Q)
        chol.append(V * np.sqrt(np.maximum(w, 0.0))[None, :])  # Q = L L^T
    s = np.arange(n_c) / n_c
    B = basis(p, s)
    Bend = basis(p, np.array([1.0]))
    x0, y0, x1, y1 = arr.box
    corners = np.array([[x0, y0], [x1, y0], [x1, y1], [x0, y1]])
    proj = corners @ arr.U.T
    M1 = np.maximum(arr.c - proj.min(axis=0), 0.0) + 1e-6
    scale = max(x1 - x0, y1 - y0)
    gap = 1e-6 * scale
    M2 = np.maximum(proj.max(axis=0) - arr.c + gap, 0.0) + 1e-6
    faces12 = []
    for i in range(arr.n_obstacles):
        lines = np.nonzero(arr.owner == i)[0]
        faces12.append((int(lines[0]), int(lines[1])))
    return dict(ns=ns, p=p, Aeq=Aeq, beq=beq, chol=chol, B=B, Bend=Bend, U=arr.U, c=arr.c,
                owner=arr.owner, n_obs=arr.n_obstacles, M1=M1, M2=M2, gap=gap, box=arr.box, faces12=faces12,
                Hd=list(Hd), warm=np.asarray(warm.control), time_limit=float(time_limit), seed=int(req.seed))


def _child_main() -> None:  # pragma: no cover - runs in the solver process
    """Solver process: read the pickled model data on stdin, write the pickled outcome on stdout.

    C-level output of the solver is sent to /dev/null so that it cannot corrupt the pickle.
    """
    data = pickle.load(sys.stdin.buffer)
    out_fd = os.dup(1)
    devnull = os.open(os.devnull, os.O_WRONLY)
    os.dup2(devnull, 1)
    try:
        payload = ("ok", _scip_solve(data))
    except BaseException as exc:  # noqa: BLE001 - reported to the parent as a status
        payload = ("error", f"{exc.__class__.__name__}: {exc}")
    with os.fdopen(out_fd, "wb") as f:
        pickle.dump(payload, f)


def _scip_solve(data: dict[str, Any]) -> dict[str, Any]:
    from pyscipopt import SCIP_EVENTTYPE, Eventhdlr, Model, quicksum

    ns, p, U, c = data["ns"], data["p"], data["U"], data["c"]
    nb = p + 1
    owner, n_obs = data["owner"], data["n_obs"]
    nL = len(c)
    x0, y0, x1, y1 = data["box"]
    m = Model("miqp_3_2_8")
    m.hideOutput()
    m.setParam("limits/time", data["time_limit"])
    m.setParam("randomization/randomseedshift", data["seed"])
    m.setParam("parallel/maxnthreads", 1)
    P = [[(m.addVar(lb=x0, ub=x1, name=f"px{j}_{k}"), m.addVar(lb=y0, ub=y1, name=f"py{j}_{k}"))
          for k in range(nb)] for j in range(ns)]
    flat = [v for j in range(ns) for k in range(nb) for v in P[j][k]]
    Aeq, beq = data["Aeq"], data["beq"]
    for r in range(len(beq)):
        nz = np.nonzero(Aeq[r])[0]
        m.addCons(quicksum(float(Aeq[r, i]) * flat[i] for i in nz) == float(beq[r]))
    # Intermediate points q = sum_k B[s, k] P_jk (and the final point).
    pts = []
    for j in range(ns):
        for srow in data["B"]:
            pts.append([quicksum(float(srow[k]) * P[j][k][a] for k in range(nb) if srow[k] != 0) for a in (0, 1)])
    pts.append([P[ns - 1][p][0] + 0.0, P[ns - 1][p][1] + 0.0])
    N = len(pts)
    b = [[m.addVar(vtype="B", name=f"b{k}_{l}") for l in range(nL)] for k in range(N)]
    M1, M2, gap = data["M1"], data["M2"], data["gap"]
    groups = [np.nonzero(owner == i)[0] for i in range(n_obs)]
    for k in range(N):
        for l in range(nL):
            lin = float(U[l, 0]) * pts[k][0] + float(U[l, 1]) * pts[k][1]
            m.addCons(lin >= float(c[l]) - float(M1[l]) * b[k][l])                      # (3.1.1)
            m.addCons(lin <= float(c[l]) - gap + float(M2[l]) * (1 - b[k][l]))          # (3.1.2)
        for g in groups:
            m.addCons(quicksum(b[k][l] for l in g) <= len(g) - 1)

    def product(u, v, name):  # noqa: ANN001, ANN202 - substitution binary (3.2.4)
        d = m.addVar(vtype="B", name=name)
        m.addCons(d <= u)
        m.addCons(d <= v)
        m.addCons(d >= u + v - 1)
        return d

    dd = {}
    for k in range(N - 1):
        for g in groups:                                                                # (3.2.1)
            terms = []
            for l in g:
                dd[k, l] = product(b[k][l], b[k + 1][l], f"d{k}_{l}")
                terms.append(b[k][l] + b[k + 1][l] - 2 * dd[k, l])
            m.addCons(quicksum(terms) <= 1)
    for i, (l1, l2) in enumerate(data["faces12"]):                                      # (3.2.3), (3.2.7)
        ys = [product(b[k][l2], b[k + 1][l1], f"hy{i}_{k}") for k in range(N - 1)]
        zs = [product(b[k][l2], b[k][l1], f"hz{i}_{k}") for k in range(N - 1)]
        m.addCons(quicksum(ys) - quicksum(zs) == int(data["Hd"][i]))
    e = [[m.addVar(vtype="B", name=f"e{j}_{l}") for l in range(nL)] for j in range(ns)]
    for j in range(ns):
        for l in range(nL):
            for k in range(nb):
                lin = float(U[l, 0]) * P[j][k][0] + float(U[l, 1]) * P[j][k][1]
                m.addCons(lin >= float(c[l]) - float(M1[l]) * e[j][l])
        for g in groups:
            m.addCons(quicksum(e[j][l] for l in g) <= len(g) - 1)
    tvar = m.addVar(lb=0.0, name="J")
    wv = []
    for j in range(ns):
        L = data["chol"][j]
        for a in (0, 1):
            for col in range(L.shape[1]):
                if np.all(np.abs(L[:, col]) < 1e-14):
                    continue
                w = m.addVar(lb=None, ub=None, name=f"w{j}_{a}_{col}")
                m.addCons(w == quicksum(float(L[k, col]) * P[j][k][a] for k in range(nb) if L[k, col] != 0))
                wv.append(w)
    m.addCons(quicksum(w * w for w in wv) <= tvar)
    m.setObjective(tvar, "minimize")

    history: list[tuple[float, float]] = []

    class Incumbents(Eventhdlr):
        def eventinit(self) -> None:
            self.model.catchEvent(SCIP_EVENTTYPE.BESTSOLFOUND, self)

        def eventexec(self, event) -> None:  # noqa: ANN001
            history.append((float(self.model.getNNodes()), self.model.getPrimalbound()))

    m.includeEventhdlr(Incumbents(), "incumbents", "records each new incumbent")
    # Warm start: the face-restricted guided solution, with its binaries derived from geometry.
    W = data["warm"]
    sol = m.createSol()
    for j in range(ns):
        for k in range(nb):
            m.setSolVal(sol, P[j][k][0], float(W[j, k, 0]))
            m.setSolVal(sol, P[j][k][1], float(W[j, k, 1]))
    q = np.vstack([data["B"] @ W[j] for j in range(ns)] + [W[-1, -1][None, :]])
    # A point within the gap of a line is counted on its free side (b = 0), within SCIP's tolerance.
    bv = (q @ U.T < c - data["gap"]).astype(int)
    for k in range(N):
        for l in range(nL):
            m.setSolVal(sol, b[k][l], float(bv[k, l]))
    for (k, l), d in dd.items():
        m.setSolVal(sol, d, float(bv[k, l] * bv[k + 1, l]))
    accepted = _set_products_and_try(m, sol, data, bv, W, e, P)
    t0 = time.perf_counter()
    m.optimize()
    wall = time.perf_counter() - t0
    status = m.getStatus()
    out: dict[str, Any] = {"status": status, "warm_accepted": accepted, "history": history, "wall": wall,
                           "n_binaries": sum(1 for v in m.getVars() if v.vtype() == "BINARY"),
                           "n_vars": m.getNVars(), "n_conss": m.getNConss()}
    if m.getNSols() > 0:
        best = m.getBestSol()
        ctrl = np.array([[[m.getSolVal(best, P[j][k][0]), m.getSolVal(best, P[j][k][1])] for k in range(nb)]
                         for j in range(ns)])
        out.update(control=ctrl, primal=m.getPrimalbound(), dual=m.getDualbound(), gap=m.getGap())
    return out


def _set_products_and_try(m, sol, data, bv, W, e, P) -> bool:  # noqa: ANN001 - SCIP handles
    """Fill the remaining warm-start values (H products, face binaries, cost) and offer the start."""
    byname = {v.name: v for v in m.getVars()}
    for i, (l1, l2) in enumerate(data["faces12"]):
        for k in range(len(bv) - 1):
            m.setSolVal(sol, byname[f"hy{i}_{k}"], float(bv[k, l2] * bv[k + 1, l1]))
            m.setSolVal(sol, byname[f"hz{i}_{k}"], float(bv[k, l2] * bv[k, l1]))
    U, c = data["U"], data["c"]
    total = 0.0
    for j in range(data["ns"]):
        ok = np.all(W[j] @ U.T >= c[None, :] - 1e-9, axis=0)
        for l in range(len(c)):
            m.setSolVal(sol, e[j][l], 0.0 if ok[l] else 1.0)
        L = data["chol"][j]
        for a in (0, 1):
            vals = W[j, :, a] @ L
            for col in range(L.shape[1]):
                name = f"w{j}_{a}_{col}"
                if name in byname:
                    m.setSolVal(sol, byname[name], float(vals[col]))
                    total += float(vals[col]) ** 2
    m.setSolVal(sol, byname["J"], total * (1 + 1e-9) + 1e-12)
    return bool(m.addSol(sol, free=True))


def solve_miqp(ctx: "Context", guide: np.ndarray,
               warm_start: Callable[[list[np.ndarray] | None], "ClassSolution | None"]) -> "ClassSolution | None":
    """The MIQP (3.2.8) for one class, warm-started, in a watchdog subprocess.

    Parameters
    ----------
    ctx
        The planner's context.
    guide
        A path of the class (used through the warm start).
    warm_start
        Computes the ``guided`` solution with the given per-obstacle face normals (or unrestricted
        with None).

    Returns
    -------
    ClassSolution or None
        The incumbent (status ``optimal``, ``timelimit``, ...) with gap and bound; the warm start
        itself with status ``warm_start_only`` when SCIP crashed or found nothing better; None when
        there is no warm start.
    """
    req = ctx.req
    arr = build_arrangement(ctx.obstacles, ctx.world.workspace, ctx.radius + ctx.pad)
    normals = [arr.U[arr.owner == i] for i in range(arr.n_obstacles)]
    t0 = time.perf_counter()
    try:
        warm = warm_start(normals)
    except ValueError:
        warm = None
    if warm is None:
        return None
    S = sample(warm.control, warm.durations, 400)
    Hd = [ray_crossings(S[:, 1:3], ray) for ray in thesis_rays(arr, ctx.obstacles)]
    n_c = 4
    data = build_data(ctx, arr, warm, Hd, n_c, req.time_limit)
    outcome = run_watchdog(data, req.time_limit + 20.0 + 0.5 * req.time_limit)
    elapsed = time.perf_counter() - t0
    if outcome.status == "hung":
        status = f"solver_hung ({outcome.reason})"
    elif outcome.status == "crashed":
        status = f"solver_crashed ({outcome.reason})"
    elif outcome.status == "error":
        status = f"solver_error: {outcome.reason}"
    else:
        status = str(outcome.payload["status"])
    info = outcome.payload or {}
    if info:
        status += "; warm start " + ("accepted" if info.get("warm_accepted") else "rejected")
    base = SolverInfo(name="SCIP (PySCIPOpt) MIQP 3.2.8, warm-started from guided", status=status,
                      solve_time=elapsed, qp_solves=warm.solver.qp_solves)
    # SCIP's incumbents against its solving time (0: the warm start): time-dependent by nature.
    hist = [(0.0, float(warm.cost))] + [(float(t), float(v)) for t, v in info.get("history", [])
                                        if float(v) < warm.cost]
    if "control" in info:
        base.gap = float(info["gap"]) if np.isfinite(info["gap"]) else None
        base.bound = float(info["dual"])
        base.iterations = int(info.get("n_binaries", 0))
        cost = trajectory_cost(info["control"], warm.durations, req.order)  # not the epigraph variable
        return ClassSolution(control=info["control"], durations=warm.durations, cost=cost,
                             cost_initial=warm.cost, status=status, solver=base, anytime=hist, regions=None)
    if info:
        base.gap = float(info["gap"]) if "gap" in info and np.isfinite(info["gap"]) else None
        base.bound = float(info["dual"]) if "dual" in info else None
    base.status = f"{status}; warm start returned"
    return ClassSolution(control=warm.control, durations=warm.durations, cost=warm.cost, cost_initial=warm.cost,
                         status="warm_start_only", solver=base, anytime=hist, regions=warm.regions)


@dataclass(frozen=True)
class WatchdogOutcome:
    """How the solver child ended: ``ok`` (a payload), ``hung`` (killed after the timeout),
    ``crashed`` (died, or wrote no readable payload) or ``error`` (the solver raised)."""

    status: str
    reason: str
    payload: dict[str, Any] | None = None
    exit_code: int | None = None


CHILD_ENTRY = "from topocli.trajectory.miqp import _child_main; _child_main()"


def run_watchdog(data: dict[str, Any], timeout: float, entry: str = CHILD_ENTRY) -> WatchdogOutcome:
    """Run the SCIP child (``python -c entry``) on ``data``; kill it after ``timeout`` seconds.

    Parameters
    ----------
    data
        The model data, pickled to the child's stdin.
    timeout
        Seconds before the child is killed.
    entry
        The child's code (tests pass a child that hangs or crashes).

    Returns
    -------
    WatchdogOutcome
    """
    proc = subprocess.Popen([sys.executable, "-c", entry], stdin=subprocess.PIPE, stdout=subprocess.PIPE,
                            stderr=subprocess.DEVNULL)
    try:
        out, _ = proc.communicate(pickle.dumps(data), timeout=timeout)
    except subprocess.TimeoutExpired:
        proc.kill()
        proc.communicate()
        return WatchdogOutcome("hung", f"killed by the watchdog after {timeout:g} s")
    code = proc.returncode
    if code != 0 or not out:
        return WatchdogOutcome("crashed", f"the solver process died (exit {code})", exit_code=code)
    try:
        kind, value = pickle.loads(out)
    except Exception:  # noqa: BLE001 - a truncated pickle means the child died mid-write
        return WatchdogOutcome("crashed", "the solver process wrote no readable result", exit_code=code)
    if kind == "error":
        return WatchdogOutcome("error", str(value), exit_code=code)
    return WatchdogOutcome("ok", "", payload=value, exit_code=code)
