"""Renderers for `tow` results (matplotlib, Agg backend; imported inside the functions)."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np


def _plt() -> Any:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _footprint(outline: np.ndarray, pose: tuple[float, float, float]) -> np.ndarray:
    c, s = math.cos(pose[2]), math.sin(pose[2])
    return outline @ np.array([[c, s], [-s, c]]) + np.array(pose[:2])


def render_ground(result: Any, path: Path, footprints: int = 12) -> None:
    """Robots, cables and payload footprints along the way (ground towing).

    Parameters
    ----------
    result
        A ``GroundResult``.
    path
        PNG file to write.
    footprints
        Number of payload footprints drawn along the trajectory.
    """
    plt = _plt()
    fig, ax = plt.subplots(figsize=(7, 6))
    for poly in result.obstacles:
        pts = np.asarray(poly)
        ax.fill(pts[:, 0], pts[:, 1], color="0.6", alpha=0.8, lw=0)
    outline = np.asarray(result.outline)
    poses = np.asarray(result.payload)
    n = len(poses)
    idx = sorted(set(np.linspace(0, n - 1, min(footprints, n)).astype(int).tolist()))
    cmap = plt.get_cmap("viridis")
    for k in idx:
        col = cmap(k / max(1, n - 1))
        fp = _footprint(outline, tuple(poses[k]))
        ax.fill(fp[:, 0], fp[:, 1], facecolor=col, alpha=0.25, edgecolor=col, lw=1)
        c, s = math.cos(poses[k][2]), math.sin(poses[k][2])
        for r in result.robots:
            a = np.asarray(r.anchor)
            P = poses[k][:2] + np.array([c * a[0] - s * a[1], s * a[0] + c * a[1]])
            R = np.asarray(r.positions[k])
            ax.plot([P[0], R[0]], [P[1], R[1]], color=col, lw=1.2 if r.taut[k] else 0.6,
                    ls="-" if r.taut[k] else ":")
    ax.plot(poses[:, 0], poses[:, 1], "k-", lw=1, label="payload centre of mass")
    for j, r in enumerate(result.robots):
        pts = np.asarray(r.positions)
        ax.plot(pts[:, 0], pts[:, 1], "--", lw=1, label=f"robot {r.id}")
        ax.plot(pts[-1, 0], pts[-1, 1], "o", ms=5, color=ax.lines[-1].get_color())
    if result.plan is not None:
        g = result.plan.goal
        fp = _footprint(outline, g)
        ax.plot(np.r_[fp[:, 0], fp[0, 0]], np.r_[fp[:, 1], fp[0, 1]], "r-", lw=1.5, label="goal")
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_title(f"{result.scene}: {result.status}")
    ax.legend(fontsize=7, loc="best")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def render_phi(result: Any, path: Path) -> None:
    """phi_j(t) and the cable tensions over time (ground towing)."""
    plt = _plt()
    fig, (a1, a2) = plt.subplots(2, 1, figsize=(7, 5), sharex=True)
    t = np.asarray(result.times)
    for r in result.robots:
        a1.plot(t, r.phi, label=f"phi {r.id}")
        a2.plot(t, r.tension, label=f"tension {r.id}")
    a1.axhline(0, color="k", lw=0.5)
    a1.set_ylabel("phi (rad)")
    a2.set_ylabel("tension (N)")
    a2.set_xlabel("t (s)")
    a1.legend(fontsize=7)
    a2.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def _draw_config(ax: Any, robots: np.ndarray, conf: Any, style: str = "-", label: bool = True) -> None:
    P = np.asarray(conf.anchors)
    C = np.asarray(conf.com)
    for i, (q, p) in enumerate(zip(robots, P)):
        ax.plot([q[0], p[0]], [q[-1], p[-1]], style, color="tab:blue", lw=1)
        if label:
            ax.annotate(f"{conf.tensions[i]:.2f} N", ((q[0] + p[0]) / 2, (q[-1] + p[-1]) / 2), fontsize=7)
    if len(P) > 1:
        loop = np.vstack([P, P[:1]]) if len(P) > 2 else P
        ax.plot(loop[:, 0], loop[:, -1], style, color="tab:red", lw=2.5)
    else:
        ax.plot([P[0, 0], C[0]], [P[0, -1], C[-1]], style, color="tab:red", lw=2.5)
    ax.plot(C[0], C[-1], "kx")


def _square_limits(ax: Any, margin: float = 0.15) -> None:
    """Equal axes that show all drawn data with a margin, never narrower than the other side."""
    xs, ys = [], []
    for line in ax.lines:
        x, y = np.asarray(line.get_xdata(), dtype=float), np.asarray(line.get_ydata(), dtype=float)
        xs.extend(x[np.isfinite(x)])
        ys.extend(y[np.isfinite(y)])
    if not xs:
        return
    cx, cy = (min(xs) + max(xs)) / 2, (min(ys) + max(ys)) / 2
    half = max(max(xs) - min(xs), max(ys) - min(ys), 1e-3) * (0.5 + margin)
    ax.set_xlim(cx - half, cx + half)
    ax.set_ylim(cy - half, cy + half)


def render_aerial(result: Any, path: Path) -> None:
    """The payload configuration(s) with cables and tensions (x against the vertical axis)."""
    plt = _plt()
    fig, ax = plt.subplots(figsize=(6, 5))
    if result.mode == "inverse":
        from types import SimpleNamespace

        for k, smp in enumerate(result.inverse):
            P = np.asarray(smp.anchors)
            conf = SimpleNamespace(anchors=P, com=P.mean(axis=0) if len(P) > 1 else np.asarray(smp.com),
                                   tensions=smp.tensions)
            q = np.asarray(smp.robots)
            ax.plot(q[:, 0], q[:, -1], "^", color="tab:green", ms=6)
            _draw_config(ax, q, conf, label=k == len(result.inverse) - 1)
        traj = np.array([smp.robots for smp in result.inverse])
        for i in range(traj.shape[1]):
            ax.plot(traj[:, i, 0], traj[:, i, -1], "g:", lw=1)
    elif result.direct is not None:
        q = np.asarray(result.direct.robots)
        ax.plot(q[:, 0], q[:, -1], "^", color="tab:green", ms=8, label="robots")
        if result.direct.configuration is not None:
            _draw_config(ax, q, result.direct.configuration)
        chosen = result.direct.configuration
        for e in result.equilibria:  # the other stable equilibria (cf. Fig. 5.7), dotted
            if e.stable and (chosen is None or
                             not np.allclose(e.configuration.com, chosen.com, atol=1e-6)):
                _draw_config(ax, q, e.configuration, style=":", label=False)
    ax.set_aspect("equal")
    _square_limits(ax)
    ax.set_xlabel("x (m)")
    ax.set_ylabel("z (m)" if result.dim == 3 else "y (m)")
    ax.set_title(f"{result.scene}: n = {result.n}, {result.mode}, {result.status}")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def render_coupler(result: Any, path: Path) -> None:
    """n = 2: the coupler curve with the equilibria (filled: stable, open: unstable)."""
    plt = _plt()
    fig, ax = plt.subplots(figsize=(6, 5))
    for piece in result.coupler_curve:
        pts = np.asarray(piece)
        ax.plot(pts[:, 0], pts[:, 1], "k-", lw=0.8)
    q = np.asarray(result.direct.robots)
    ax.plot(q[:, 0], q[:, 1], "^", color="tab:green", ms=8)
    for e in result.equilibria:
        c = e.configuration.com
        ax.plot(c[0], c[1], "D", ms=6, color="tab:red",
                markerfacecolor="tab:red" if e.stable else "none")
    cnt = result.equilibrium_counts
    ax.set_title(f"coupler curve: {cnt.get('stable', 0)} stable, {cnt.get('unstable', 0)} unstable "
                 f"({cnt.get('stable_feasible', 0)} stable with tensions >= 0)")
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
