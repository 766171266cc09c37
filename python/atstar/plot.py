"""Pictures of grids and paths (matplotlib, imported on first use).

Grids are drawn with cell (row, col) at image row ``row`` and column ``col``:
row 0 at the top, as numpy prints the array.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any, Optional

import numpy as np


def draw_grid(ax: Any, free: Any, *, title: Optional[str] = None) -> None:
    """Draw walkable cells white and obstacles dark grey on ``ax``."""
    grid = np.asarray(free, dtype=bool)
    ax.imshow(~grid, cmap="Greys", vmin=0, vmax=1.4, interpolation="nearest", origin="upper")
    ax.set_xlabel("col")
    ax.set_ylabel("row")
    if title:
        ax.set_title(title)


def draw_path(ax: Any, path: Any, *, label: Optional[str] = None, color: Optional[str] = None, **kw: Any) -> None:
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
    start: Optional[Sequence[int]] = None,
    goal: Optional[Sequence[int]] = None,
    title: Optional[str] = None,
) -> None:
    """Write a PNG of ``free`` with labelled paths, start (green) and goal (red)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    grid = np.asarray(free, dtype=bool)
    aspect = grid.shape[1] / max(grid.shape[0], 1)
    fig, ax = plt.subplots(figsize=(min(4.5 * aspect + 1.5, 14), 4.8), dpi=120)
    draw_grid(ax, grid, title=title)
    colors = ["tab:blue", "tab:orange", "tab:purple", "tab:cyan"]
    for i, (label, path) in enumerate(paths):
        if path is not None:
            draw_path(ax, path, label=label, color=colors[i % len(colors)])
    if start is not None:
        ax.plot(start[1], start[0], marker="o", color="tab:green", markersize=8, label="start")
    if goal is not None:
        ax.plot(goal[1], goal[0], marker="*", color="tab:red", markersize=12, label="goal")
    ax.legend(loc="upper right", fontsize=8, framealpha=0.9)
    fig.tight_layout()
    fig.savefig(filename)
    plt.close(fig)
