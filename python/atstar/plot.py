"""Pictures of grids and paths (matplotlib, imported on first use).

Grids are drawn with cell (row, col) at image row ``row`` and column ``col``:
row 0 at the top, as numpy prints the array.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import numpy as np


def _finish(fig: Any, filename: str) -> str:
    """Lay out, write and close a figure; returns the file name."""
    import matplotlib.pyplot as plt

    fig.tight_layout()
    fig.savefig(filename)
    plt.close(fig)
    return filename


def draw_grid(ax: Any, free: Any, *, title: str | None = None) -> None:
    """Draw walkable cells white and obstacles dark grey on ``ax``."""
    grid = np.asarray(free, dtype=bool)
    ax.imshow(~grid, cmap="Greys", vmin=0, vmax=1.4, interpolation="nearest", origin="upper")
    ax.set_xlabel("col")
    ax.set_ylabel("row")
    if title:
        ax.set_title(title)


def draw_path(ax: Any, path: Any, *, label: str | None = None, color: str | None = None, **kw: Any) -> None:
    """Draw a (k, 2) path of (row, col) points (cells or float points) on ``ax``."""
    p = np.asarray(path, dtype=float)
    if p.size == 0:
        return
    ax.plot(p[:, 1], p[:, 0], label=label, color=color, linewidth=kw.pop("linewidth", 1.8), **kw)


def save_paths_figure(
    filename: str,
    free: Any,
    paths: Sequence[tuple[str, Any]],
    *,
    start: Sequence[int] | None = None,
    goal: Sequence[int] | None = None,
    title: str | None = None,
    skeleton: Any = None,
) -> None:
    """Write a PNG of ``free`` with labelled paths, start (green), goal (red) and an optional skeleton."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    grid = np.asarray(free, dtype=bool)
    aspect = grid.shape[1] / max(grid.shape[0], 1)
    fig, ax = plt.subplots(figsize=(min(4.5 * aspect + 1.5, 14), 4.8), dpi=120)
    draw_grid(ax, grid, title=title)
    if skeleton is not None:
        r, c = np.nonzero(np.asarray(skeleton, dtype=bool))
        ax.plot(c, r, "s", color="tab:cyan", markersize=max(0.5, 200 / max(grid.shape)), label="skeleton")
    colors = ["tab:blue", "tab:orange", "tab:purple", "tab:cyan"]
    for i, (label, path) in enumerate(paths):
        if path is not None:
            draw_path(ax, path, label=label, color=colors[i % len(colors)])
    if start is not None:
        ax.plot(start[1], start[0], marker="o", color="tab:green", markersize=8, label="start")
    if goal is not None:
        ax.plot(goal[1], goal[0], marker="*", color="tab:red", markersize=12, label="goal")
    if ax.get_legend_handles_labels()[0]:
        ax.legend(loc="upper right", fontsize=8, framealpha=0.9)
    _finish(fig, filename)


def _pyplot() -> Any:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _draw_world(ax: Any, world: Any) -> None:
    from matplotlib.patches import Circle
    from matplotlib.patches import Polygon as Patch

    for poly in world.polygons:
        ax.add_patch(Patch(poly.points, closed=True, color="0.35" if not poly.low else "0.55"))
    for d in world.discs:
        ax.add_patch(Circle(d.center(0.0), d.r, color="0.35"))


PLANNER_COLORS = {"atstar": "tab:blue", "astar": "tab:orange", "vfh": "tab:green", "hysteresis": "tab:purple",
                  "biased": "tab:brown"}


def save_trajectories(filename: str, runs: Sequence[Any], *, title: str = "") -> None:
    """Robot and person trajectories of runs of one scenario (paper Figs. 18 and 23)."""
    plt = _pyplot()
    fig, ax = plt.subplots(figsize=(8, 4.2), dpi=120)
    _draw_world(ax, runs[0].world)
    log0 = runs[0].log
    ax.plot(log0["person_x"], log0["person_y"], color="tab:red", linestyle="--", linewidth=1.2, label="person")
    ax.plot(log0["person_x"][-1], log0["person_y"][-1], "r*", markersize=12)
    for run in runs:
        ax.plot(run.log["robot_x"], run.log["robot_y"], color=PLANNER_COLORS.get(run.planner), linewidth=1.8,
                label=f"{run.planner} (max |Δγ| {run.metrics['max_heading_change_deg'] or 0:.0f}°, "
                f"{run.metrics['collisions']} collisions)")
    ax.plot(log0["robot_x"][0], log0["robot_y"][0], "g^", markersize=10, label="start")
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_title(title)
    ax.legend(fontsize=7, loc="best")
    ax.grid(alpha=0.3)
    _finish(fig, filename)


def save_headings(filename: str, runs: Sequence[Any], *, threshold_deg: float = 30.0, title: str = "") -> None:
    """Desired heading per cycle and |Δγ| per cycle (paper Fig. 19)."""
    plt = _pyplot()
    fig, (a1, a2) = plt.subplots(2, 1, figsize=(8, 5.5), dpi=120, sharex=True)
    for run in runs:
        t, g = run.log["t"], run.log["desired_heading"]
        color = PLANNER_COLORS.get(run.planner)
        a1.plot(t, np.degrees(np.unwrap(np.nan_to_num(g))), color=color, label=run.planner, linewidth=1.2)
        dg = np.degrees(np.abs((np.diff(g) + np.pi) % (2 * np.pi) - np.pi))
        a2.plot(t[1:], dg, color=color, label=run.planner, linewidth=1.0)
    a2.axhline(threshold_deg, color="k", linestyle=":", linewidth=1, label=f"threshold {threshold_deg:.0f}°")
    a1.set_ylabel("desired heading γ (deg)")
    a2.set_ylabel("|Δγ| per cycle (deg)")
    a2.set_xlabel("time (s)")
    a1.set_title(title)
    a1.legend(fontsize=8)
    a2.legend(fontsize=8)
    for a in (a1, a2):
        a.grid(alpha=0.3)
    _finish(fig, filename)


def draw_window(ax: Any, snapshot: dict[str, Any], *, title: str = "") -> None:
    """One cycle's rolling window: walkable area, skeleton, candidates, paths, chosen point (Figs. 12 / 17)."""
    free, plan = snapshot["free"], snapshot["plan"]
    ax.imshow(~free, cmap="Greys", vmin=0, vmax=1.4, origin="lower", interpolation="nearest")
    if plan.skeleton is not None:
        r, c = np.nonzero(plan.skeleton)
        ax.plot(c, r, "s", color="tab:cyan", markersize=2.2, label="skeleton")
    if plan.astar_path is not None and plan.branch != "astar":
        ax.plot(plan.astar_path[:, 1], plan.astar_path[:, 0], color="tab:orange", linewidth=1.4, label="A* path")
    if plan.smoothed is not None:
        ax.plot(plan.smoothed[:, 1], plan.smoothed[:, 0], color="tab:blue", linewidth=2.0,
                label=f"{plan.branch} (smoothed)")
    if len(plan.candidates):
        ax.plot(plan.candidates[:, 1], plan.candidates[:, 0], "o", mfc="none", color="tab:purple", markersize=8,
                label="candidates r_i")
    if plan.connection_point is not None:
        ax.plot(plan.connection_point[1], plan.connection_point[0], "o", color="tab:purple", markersize=7,
                label="connection point")
    n = free.shape[0]
    if snapshot.get("goal") is not None:
        ax.plot(snapshot["goal"][1], snapshot["goal"][0], "r*", markersize=12, label="goal")
    ax.plot(0, n // 2, "g^", markersize=10)
    prev = snapshot.get("prev_window")
    for angle, style, color, label in ((prev, "--", "k", "previous heading"), (plan.heading, "-", "tab:blue", "new heading"),
                                       (plan.astar_heading, ":", "tab:orange", "A* heading")):
        if angle is not None:
            ax.plot([0, 8 * math.cos(angle)], [n // 2, n // 2 + 8 * math.sin(angle)], linestyle=style, color=color,
                    linewidth=1.4, label=label)
    ax.set_xlim(-0.5, n - 0.5)
    ax.set_ylim(-0.5, n - 0.5)
    ax.set_xlabel("col (x, forward)")
    ax.set_ylabel("row (y, left)")
    ax.set_title(title, fontsize=9)
    ax.legend(fontsize=6, loc="upper right")


def save_window(filename: str, snapshot: dict[str, Any], *, title: str = "") -> None:
    plt = _pyplot()
    fig, ax = plt.subplots(figsize=(5.6, 5.6), dpi=120)
    draw_window(ax, snapshot, title=title)
    _finish(fig, filename)


def save_animation(filename: str, run: Any, *, every: int = 2, fps: int = 10) -> None:
    """An animated GIF of a run: the world with robot and person, and the rolling window."""
    plt = _pyplot()
    from matplotlib.animation import FuncAnimation, PillowWriter
    from matplotlib.patches import Circle

    snaps = [s for s in run.snapshots if s["cycle"] % every == 0] or run.snapshots
    if not snaps:
        raise ValueError("run has no snapshots: simulate(..., snapshot_every=N) keeps them")
    fig, (aw, ax) = plt.subplots(1, 2, figsize=(10, 4.4), dpi=80)
    log = run.log

    def frame(i: int) -> None:
        s = snaps[i]
        aw.clear()
        ax.clear()
        _draw_world(aw, run.world)
        k = s["cycle"]
        aw.plot(log["robot_x"][: k + 1], log["robot_y"][: k + 1], color="tab:blue", linewidth=1.5)
        aw.plot(log["person_x"][: k + 1], log["person_y"][: k + 1], "r--", linewidth=1)
        x, y, th = s["pose"]
        aw.add_patch(Circle((x, y), 0.25, fill=False, color="tab:blue"))
        aw.plot([x, x + 0.5 * math.cos(th)], [y, y + 0.5 * math.sin(th)], color="tab:blue")
        aw.plot(log["person_x"][k], log["person_y"][k], "ro")
        aw.set_xlim(float(log["robot_x"].min()) - 1, float(max(log["robot_x"].max(), log["person_x"].max())) + 1.5)
        aw.set_ylim(-3, 3)
        aw.set_aspect("equal")
        aw.set_title(f"{run.scenario} / {run.planner}  t = {s['t']:.1f} s", fontsize=9)
        draw_window(ax, s, title=f"window: {s['plan'].branch}")

    anim = FuncAnimation(fig, frame, frames=len(snaps))
    anim.save(filename, writer=PillowWriter(fps=fps))
    plt.close(fig)


def save_sweep_plots(out_dir: str, rows: Sequence[dict[str, Any]]) -> list[str]:
    """Box plots of max |Δγ| per planner, collision rate bars, and the CDF of |Δγ| per cycle."""
    import os

    plt = _pyplot()
    planners = sorted({r["planner"] for r in rows}, key=lambda p: list(PLANNER_COLORS).index(p)
                      if p in PLANNER_COLORS else 99)
    written = []
    fig, ax = plt.subplots(figsize=(7, 4), dpi=120)
    data = [[r["max_heading_change_deg"] for r in rows if r["planner"] == p and r["max_heading_change_deg"] is not None]
            for p in planners]
    ax.boxplot(data, tick_labels=planners, showfliers=True)
    ax.set_ylabel("max |Δγ| per run (deg)")
    ax.set_title(f"largest heading change per run ({len(rows) // max(len(planners), 1)} runs per planner)")
    ax.grid(alpha=0.3, axis="y")
    written.append(_finish(fig, os.path.join(out_dir, "box_max_heading.png")))

    fig, ax = plt.subplots(figsize=(7, 3.6), dpi=120)
    rates = [np.mean([(r["collisions"] or 0) > 0 for r in rows if r["planner"] == p]) for p in planners]
    ax.bar(planners, rates, color=[PLANNER_COLORS.get(p, "0.5") for p in planners])
    ax.set_ylabel("runs with a collision")
    ax.set_ylim(0, max(0.05, max(rates) * 1.2))
    ax.grid(alpha=0.3, axis="y")
    written.append(_finish(fig, os.path.join(out_dir, "collision_rate.png")))

    fig, ax = plt.subplots(figsize=(7, 4), dpi=120)
    edges = np.arange(0.0, 182.0, 2.0)
    for p in planners:
        hist = np.sum([np.array(r["dgamma_hist"].split(), dtype=float) for r in rows if r["planner"] == p], axis=0)
        cdf = np.cumsum(hist) / max(hist.sum(), 1)
        ax.step(edges[1:], cdf, where="post", label=p, color=PLANNER_COLORS.get(p))
    ax.set_xscale("symlog", linthresh=10)
    ax.set_xlabel("|Δγ| per cycle (deg)")
    ax.set_ylabel("fraction of cycles ≤")
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    written.append(_finish(fig, os.path.join(out_dir, "cdf_dgamma.png")))
    return written
