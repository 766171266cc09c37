"""The rolling window of one cycle: the walkable area, the skeleton, the candidates, the paths and the
headings (paper Figs. 12 / 17), alone or as a GIF of windows (a replayed bag)."""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any, Callable

import numpy as np

from . import _base
from ._base import FREE_RGB, OBSTACLE_RGB, SKELETON_COLOR

#: Z-order of the window picture's layers, bottom to top: what the legend names is never hidden.
_WINDOW_Z = {"skeleton": 2, "astar_path": 3, "path": 4, "heading": 6, "connection": 7, "candidates": 8, "marks": 9}


def draw_window(ax: Any, snapshot: dict[str, Any], *, title: str = "", legend: str = "outside",
                fontsize: float = 8) -> None:
    """One cycle's rolling window: walkable area, skeleton, candidates, paths, chosen point (Figs. 12 / 17).

    The candidates (rings), the connection point (a dot inside its ring) and
    the three headings (10-cell rays from the robot, colours of their own)
    are drawn above the paths, so each entry of the legend can be found.
    ``legend`` is "outside" (right of the axes), "inside" or "none".
    """
    z = _WINDOW_Z
    free, plan = snapshot["free"], snapshot["plan"]
    img = np.empty(free.shape + (3,))
    img[...] = FREE_RGB
    img[~free] = OBSTACLE_RGB
    ax.imshow(img, origin="lower", interpolation="nearest")
    if plan.skeleton is not None:
        r, c = np.nonzero(plan.skeleton)
        ax.plot(c, r, "s", color=SKELETON_COLOR, markersize=2.2, label="skeleton", markeredgewidth=0,
                zorder=z["skeleton"])
    if plan.astar_path is not None and plan.branch != "astar":
        ax.plot(plan.astar_path[:, 1], plan.astar_path[:, 0], color="tab:orange", linewidth=1.6, label="A* path",
                zorder=z["astar_path"])
    if plan.smoothed is not None:
        ax.plot(plan.smoothed[:, 1], plan.smoothed[:, 0], color="tab:blue", linewidth=2.0,
                label=f"{plan.branch} path (smoothed)", zorder=z["path"])
    n = free.shape[0]
    prev = snapshot.get("prev_window")
    for angle, style, colour, label in ((prev, "--", "k", "previous heading"),
                                        (plan.heading, "-", "magenta", "new heading"),
                                        (plan.astar_heading, "-.", "saddlebrown", "A* heading")):
        if angle is not None:
            ax.plot([0, 10 * math.cos(angle)], [n // 2, n // 2 + 10 * math.sin(angle)], linestyle=style,
                    color=colour, linewidth=2.4, label=label, zorder=z["heading"], solid_capstyle="round")
    if plan.connection_point is not None:
        ax.plot(plan.connection_point[1], plan.connection_point[0], "o", color="tab:purple", markersize=7,
                markeredgecolor="white", markeredgewidth=0.8, label="connection point", zorder=z["connection"])
    if len(plan.candidates):
        ax.plot(plan.candidates[:, 1], plan.candidates[:, 0], "o", mfc="none", color="darkviolet", markersize=13,
                markeredgewidth=2.2, linestyle="none", label="candidates r_i", zorder=z["candidates"])
    if snapshot.get("goal") is not None:
        ax.plot(snapshot["goal"][1], snapshot["goal"][0], "*", color="tab:red", markersize=13, markeredgecolor="k",
                markeredgewidth=0.5, label="goal", zorder=z["marks"])
    ax.plot(0, n // 2, "^", color="tab:green", markersize=10, markeredgecolor="k", markeredgewidth=0.5, label="robot",
            zorder=z["marks"])
    ax.set_xlim(-0.5, n - 0.5)
    ax.set_ylim(-0.5, n - 0.5)
    ax.set_xlabel("col (x, forward)")
    ax.set_ylabel("row (y, left)")
    ax.set_title(title, fontsize=fontsize + 1)
    if legend == "outside":
        ax.legend(fontsize=fontsize, loc="upper left", bbox_to_anchor=(1.02, 1.0), borderaxespad=0.0)
    elif legend == "inside":
        ax.legend(fontsize=fontsize, loc="upper right", framealpha=0.85)


def save_window(filename: str, snapshot: dict[str, Any], *, title: str = "") -> str:
    """A PNG of one rolling-window snapshot (legend beside the window)."""
    plt = _base.pyplot()
    fig, ax = plt.subplots(figsize=(5.6, 5.6), dpi=120)
    draw_window(ax, snapshot, title=title, legend="outside", fontsize=9)
    return _base.finish(fig, filename)


def save_window_animation(filename: str, snapshots: Sequence[dict[str, Any]], *, fps: int = 5,
                          progress: Callable[[int, int], None] | None = None) -> None:
    """An animated GIF of rolling windows alone (no world: a replayed bag), one frame per snapshot.

    A snapshot holds ``free``, ``plan`` (or None: the window and the robot
    only), ``goal``, ``prev_window``, ``t``, ``state`` and optionally
    ``target_cell`` (the tracked person in window cells).
    """
    plt = _base.pyplot()
    from matplotlib.animation import FuncAnimation

    if not snapshots:
        raise ValueError("snapshots: expected at least one window to draw")
    fig, ax = plt.subplots(figsize=(5.2, 5.0), dpi=80)

    def frame(i: int) -> None:
        s = snapshots[i]
        ax.clear()
        branch = s["plan"].branch if s["plan"] is not None else "no plan"
        title = f"t = {s['t']:.1f} s: {s['state']}, {branch}"
        if s["plan"] is not None:
            draw_window(ax, s, title=title, legend="none")
        else:
            free = s["free"]
            img = np.empty(free.shape + (3,))
            img[...] = FREE_RGB
            img[~free] = OBSTACLE_RGB
            n = free.shape[0]
            ax.imshow(img, origin="lower", interpolation="nearest")
            ax.plot(0, n // 2, "^", color="tab:green", markersize=10, markeredgecolor="k", markeredgewidth=0.5)
            ax.set_xlim(-0.5, n - 0.5)
            ax.set_ylim(-0.5, n - 0.5)
            ax.set_title(title, fontsize=9)
        target = s.get("target_cell")
        if target is not None:
            ax.plot(target[1], target[0], "o", color="tab:red", markersize=8, markeredgecolor="k",
                    markeredgewidth=0.5)

    anim = FuncAnimation(fig, frame, frames=len(snapshots))
    try:
        _base.save_gif(anim, filename, fps, progress)
    finally:
        plt.close(fig)
