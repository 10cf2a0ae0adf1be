"""Independent verification of an exploration run, from its record only.

The map is rebuilt by replaying every scan from the recorded poses with the verifier's own
beam sweep (``topocli.explore.replay``): noise-free runs recompute each scan from the true
grid, noisy runs apply the recorded ranges after checking them against the true ones. The
rebuilt map must equal the simulator's, cell for cell, and give the recorded coverage at
every iteration. Every pose, and the middle of every move, must keep the robot's radius of
clearance from every truly blocked cell (exact point-to-square distances, scipy's k-d tree
for the candidates; the least clearance reported is exact) and from the workspace's edge; no
move may exceed the speed.
"""

from __future__ import annotations

import math

import numpy as np
from scipy.spatial import cKDTree

from topocli.explore.occupancy import MapModel, OccupancyMap
from topocli.explore.raycast import HIT
from topocli.explore.replay import replay_scan
from topocli.explore.sensor import Laser
from topocli.result import Check


def replay_map(poses: np.ndarray, scans, truth_blocked: np.ndarray, origin, res: float, known: np.ndarray,
               laser: Laser, model: MapModel, target: np.ndarray) -> tuple[OccupancyMap, list[float], int]:
    """Rebuild the map from the poses (and recorded scans when noisy). Returns the map, the
    coverage after each iteration's scans, and how many recorded ranges disagree with the truth."""
    amap = OccupancyMap(shape=truth_blocked.shape, origin=origin, resolution=res, model=model)
    amap.seed(known, truth_blocked)
    n_target = max(1, int(target.sum()))
    covs: list[float] = []
    bad = 0
    k = 0
    tol = 6.0 * laser.range_noise + 1e-9
    for t in range(poses.shape[0]):
        for r in range(poses.shape[1]):
            x, y, h = poses[t, r]
            angles = laser.angles(float(h))
            true_r = np.empty(len(angles))
            true_o = np.empty(len(angles), np.int8)
            if scans is None:
                # Noise-free: the scan is the truth, recomputed here and applied at once.
                ranges, outcome = true_r, true_o
            else:
                ranges, outcome = scans[k]
            replay_scan(truth_blocked, amap.logodds, amap.state, origin[0], origin[1], res, x, y, angles,
                        laser.range, ranges, outcome, true_r, true_o, model.l_free, model.l_occ, model.l_min,
                        model.l_max, model.th_free, model.th_obs, scans is None)
            if scans is not None:
                given = ranges >= 0
                hit = outcome == HIT
                bad += int(np.count_nonzero(given & (outcome != true_o)))
                bad += int(np.count_nonzero(given & hit & (np.abs(ranges - true_r) > tol)))
                bad += int(np.count_nonzero(given & ~hit & (ranges != true_r)))
            k += 1
        covs.append(float((amap.known & target).sum()) / n_target)
    return amap, covs, bad


def _square_distances(pts: np.ndarray, centres: np.ndarray, res: float) -> np.ndarray:
    """Exact distance from each point to the cell square centred at the matching centre."""
    dx = np.maximum(np.abs(pts[:, 0] - centres[:, 0]) - res / 2, 0.0)
    dy = np.maximum(np.abs(pts[:, 1] - centres[:, 1]) - res / 2, 0.0)
    return np.sqrt(dx * dx + dy * dy)


def least_clearance(points: np.ndarray, truth_blocked: np.ndarray, origin, res: float, workspace) -> float:
    """The least distance from any of ``points`` to a truly blocked cell (exact, to the cell's
    square) or to the workspace's edge, whichever is nearer (inf for no points).

    Each point's nearest cell centre bounds its clearance from above (the distance to that
    cell's square) and from below (the centre distance less half the cell's diagonal); only the
    points whose lower bound is under the best upper bound found are resolved exactly, over the
    cells whose centres lie within their own bound."""
    pts = np.asarray(points, dtype=float).reshape(-1, 2)
    if len(pts) == 0:
        return math.inf
    edge = np.minimum.reduce([pts[:, 0] - workspace.xmin, workspace.xmax - pts[:, 0],
                              pts[:, 1] - workspace.ymin, workspace.ymax - pts[:, 1]])
    rows, cols = np.nonzero(truth_blocked)
    if len(rows) == 0:
        return float(edge.min())
    centres = np.column_stack([origin[0] + (cols + 0.5) * res, origin[1] + (rows + 0.5) * res])
    tree = cKDTree(centres)
    near, idx = tree.query(pts)
    half_diagonal = res * math.sqrt(0.5)
    best = float(min(edge.min(), _square_distances(pts, centres[idx], res).min()))
    for i in np.nonzero(near - half_diagonal < best)[0]:
        cells = centres[tree.query_ball_point(pts[i], near[i] + half_diagonal + 1e-9)]
        best = min(best, float(_square_distances(np.broadcast_to(pts[i], cells.shape), cells, res).min()))
    return best


def verify_run(record, truth, known: np.ndarray, laser: Laser, model: MapModel, radius: float, speed: float,
               coverage_goal: float, workspace, reported_distances: list[float]) -> list[Check]:
    """The named checks of one run (see the module docstring)."""
    checks: list[Check] = []
    amap, covs, bad = replay_map(record.poses, record.scans, truth.blocked, truth.origin, truth.resolution,
                                 known, laser, model, truth.target)
    same = int(np.count_nonzero(amap.state != record.state))
    checks.append(Check(name="map_replayed", passed=same == 0,
                        detail=f"map rebuilt from {record.poses.shape[0]} x {record.poses.shape[1]} recorded poses"
                               f"{' and scans' if record.scans is not None else ''}: {same} cells differ"))
    if record.scans is not None:
        checks.append(Check(name="scans_match_truth", passed=bad == 0,
                            detail=f"{bad} recorded beams disagree with the true grid beyond 6 sigma"))
    recorded = [c for _, c in record.coverage]
    n = min(len(recorded), len(covs))
    worst = max((abs(a - b) for a, b in zip(recorded[:n], covs[:n])), default=0.0)
    checks.append(Check(name="coverage_matches", passed=len(recorded) == len(covs) and worst <= 1e-12,
                        detail=f"{len(covs)} iterations replayed, largest coverage difference {worst:.3g}"))
    poses = record.poses[:, :, :2]
    mids = 0.5 * (poses[1:] + poses[:-1]) if len(poses) > 1 else poses[:0]
    pts = np.concatenate([poses.reshape(-1, 2), mids.reshape(-1, 2)])
    low = least_clearance(pts, truth.blocked, truth.origin, truth.resolution, workspace)
    checks.append(Check(name="poses_in_free_space", passed=low >= radius - 1e-9,
                        detail=f"least clearance {low:.4f} m over {len(pts)} poses and move midpoints "
                               f"(robot radius {radius:g} m)"))
    steps = np.linalg.norm(np.diff(poses, axis=0), axis=2) if len(poses) > 1 else np.zeros((0, poses.shape[1]))
    fastest = float(steps.max()) if steps.size else 0.0
    checks.append(Check(name="speed_respected", passed=fastest <= speed + 1e-9,
                        detail=f"longest step {fastest:.4f} m (speed {speed:g} m per iteration)"))
    dist = steps.sum(axis=0) if steps.size else np.zeros(poses.shape[1])
    off = max((abs(a - b) for a, b in zip(dist.tolist(), reported_distances)), default=0.0)
    checks.append(Check(name="distances_match", passed=off <= 1e-6,
                        detail=f"robot distances recomputed from the poses, largest difference {off:.3g} m"))
    final = covs[-1] if covs else 0.0
    if record.status == "complete":
        ok = final >= coverage_goal - 1e-12
    elif record.status == "stalled":
        ok = final < coverage_goal
    else:
        ok = True
    checks.append(Check(name="status_consistent", passed=ok,
                        detail=f"status {record.status} with replayed final coverage {final:.4f} "
                               f"(goal {coverage_goal:g})"))
    return checks
