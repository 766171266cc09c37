"""Maps and paths: a map in world metres or cells, with paths, start, goal and a skeleton."""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import numpy as np

from . import _base
from ._base import FREE_RGB, INFLATED_RGB, OBSTACLE_RGB, SKELETON_COLOR, UNKNOWN_RGB

PATH_STYLES = [  # (colour, line width, marker) per path in order: raw grid path, smoothed, another
    ("tab:orange", 2.6, "s"),
    ("tab:blue", 1.6, ""),
    ("tab:purple", 1.4, ""),
    ("tab:green", 1.4, ""),
]
#: Figure size limits (inches) and resolution of map pictures.
MAP_DPI = 120
MAP_MAX_DPI = 300
MAP_MAX_INCHES = 11.0
#: Below this many screen pixels per cell a map picture is cropped around the path (when there is one).
MIN_CELL_PIXELS = 2.0


def map_image(grid: Any, free: Any = None) -> tuple[Any, dict[str, bool]]:
    """The RGB picture ``(H, W, 3)`` of a map and which of its cell kinds occur.

    ``grid`` is a [`GridMap`][atstar.maps.GridMap]; ``free`` the grid that was
    planned on (inflated), default ``grid.free``. Kinds: "free", "obstacle",
    "unknown" (occupancy -1, whichever way ``--unknown`` counted it),
    "inflated" (walkable in the map, blocked in ``free``).
    """
    base = np.asarray(grid.free, dtype=bool)
    planned = base if free is None else np.asarray(free, dtype=bool)
    unknown = np.zeros(base.shape, bool) if grid.occupancy is None else np.asarray(grid.occupancy) == -1
    obstacle = ~base & ~unknown
    inflated = base & ~planned
    img = np.empty(base.shape + (3,), dtype=float)
    img[...] = FREE_RGB
    img[obstacle] = OBSTACLE_RGB
    img[unknown] = UNKNOWN_RGB
    img[inflated] = INFLATED_RGB
    kinds = {"free": bool((base & planned & ~unknown).any()), "obstacle": bool(obstacle.any()),
             "unknown": bool(unknown.any()), "inflated": bool(inflated.any())}
    return img, kinds


def _crop_box(shape: tuple[int, int], points: list[Any], max_cells: int) -> tuple[int, int, int, int]:
    """Rows r0:r1, cols c0:c1 to draw: the whole map, or a window around ``points`` when it is too large."""
    rows, cols = shape
    if (rows <= max_cells and cols <= max_cells) or not points:
        return 0, rows, 0, cols
    pts = np.concatenate([np.asarray(p, dtype=float).reshape(-1, 2) for p in points])
    r_lo, c_lo = pts.min(axis=0)
    r_hi, c_hi = pts.max(axis=0)
    pad = max(15.0, 0.15 * max(r_hi - r_lo, c_hi - c_lo))
    r0, r1 = int(max(0, math.floor(r_lo - pad))), int(min(rows, math.ceil(r_hi + pad + 1)))
    c0, c1 = int(max(0, math.floor(c_lo - pad))), int(min(cols, math.ceil(c_hi + pad + 1)))
    return r0, r1, c0, c1


class _MapAxes:
    """Cell-unit points (row, col) to plot coordinates: world metres (the map's own conversion,
    [`atstar.maps.GridMap.cell_to_world()`][atstar.maps.GridMap.cell_to_world], so a rotated origin is drawn rotated) or cells."""

    def __init__(self, grid: Any, units: str) -> None:
        if units not in ("m", "cells"):
            raise ValueError(f"units: expected 'm' or 'cells', got {units!r}")
        self.units = units
        self.grid = grid

    def xy(self, points: Any) -> tuple[Any, Any]:
        p = np.asarray(points, dtype=float).reshape(-1, 2)
        if self.units == "cells":
            return p[:, 1], p[:, 0]
        w = self.grid.cell_to_world(p)
        return w[:, 0], w[:, 1]

    def extent(self, r0: int, r1: int, c0: int, c1: int) -> list[float]:
        """The image's extent for cells [r0:r1, c0:c1]: in cells, or in world metres for an unrotated map."""
        if self.units == "cells":
            return [c0 - 0.5, c1 - 0.5, r1 - 0.5, r0 - 0.5]
        x0, x1, y0, y1 = self.grid.crop_extent(r0, r1, c0, c1)
        return [x0, x1, y0, y1]

    def draw_image(self, ax: Any, img: Any, r0: int, r1: int, c0: int, c1: int, zorder: float = 0) -> Any:
        """Draw ``img`` (the cells [r0:r1, c0:c1]) where those cells are: in the map's own frame, turned
        and shifted into the world by the map's origin; the axes limits are the crop's bounds."""
        if self.units == "cells":
            image = ax.imshow(img, interpolation="nearest", origin="upper", extent=self.extent(r0, r1, c0, c1),
                              zorder=zorder)
            left, right, bottom, top = self.extent(r0, r1, c0, c1)
            ax.set_xlim(left, right)
            ax.set_ylim(bottom, top)
            return image
        from matplotlib.transforms import Affine2D

        lo, hi = self.grid.cell_to_map([[r1 - 0.5, c0 - 0.5], [r0 - 0.5, c1 - 0.5]])  # lower-left, upper-right
        image = ax.imshow(img, interpolation="nearest", origin="upper", extent=[lo[0], hi[0], lo[1], hi[1]],
                          zorder=zorder)
        image.set_transform(Affine2D(self.grid.map_to_world()) + ax.transData)
        x0, x1, y0, y1 = self.grid.crop_extent(r0, r1, c0, c1)
        ax.set_xlim(x0, x1)
        ax.set_ylim(y0, y1)
        return image

    def labels(self) -> tuple[str, str]:
        return ("col", "row") if self.units == "cells" else ("x (m)", "y (m)")


def save_map(
    filename: str,
    grid: Any,
    *,
    free: Any = None,
    paths: Sequence[tuple[str, Any]] = (),
    start: Sequence[float] | None = None,
    goal: Sequence[float] | None = None,
    skeleton: Any = None,
    title: str | None = None,
    units: str = "m",
) -> str:
    """Write a PNG of a map with paths (cell-unit ``(row, col)`` points), start, goal and a skeleton.

    ``paths`` is a list of ``(label, points)``; the first is drawn as a wide
    line with a marker on every cell, so that a smoothed path drawn after it
    stays visible on top of it. Axes are in metres (``units="m"``, from the
    map's resolution and origin) or cells. A map too large to show its cells
    (fewer than `MIN_CELL_PIXELS` screen pixels each) is cropped around
    the path, start and goal; without those it is drawn whole.
    """
    plt = _base.pyplot()
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch

    if units == "m" and not getattr(grid, "has_resolution", True):
        units = "cells"  # a map without a resolution has no metres to draw
    axes = _MapAxes(grid, units)
    img, kinds = map_image(grid, free)
    rows, cols = img.shape[:2]
    drawn = [p for _, p in paths if p is not None and len(p)]
    marks = drawn + [np.asarray(q, dtype=float) for q in (start, goal) if q is not None]
    max_cells = int(MAP_MAX_INCHES * MAP_DPI / MIN_CELL_PIXELS)
    r0, r1, c0, c1 = _crop_box((rows, cols), marks, max_cells)
    cropped = (r0, r1, c0, c1) != (0, rows, 0, cols)
    h, w = r1 - r0, c1 - c0
    scale = min(MAP_MAX_INCHES / max(w, 1), MAP_MAX_INCHES * 0.8 / max(h, 1), 0.25)
    fig_w, fig_h = max(3.5, w * scale), max(2.5, h * scale)
    # a map drawn whole that is too large for its cells to show at MAP_DPI gets more pixels (up to 300 dpi)
    dpi = int(min(MAP_MAX_DPI, max(MAP_DPI, math.ceil(MIN_CELL_PIXELS * max(w, h * fig_w / fig_h) / fig_w))))
    fig, ax = plt.subplots(figsize=(fig_w, fig_h), dpi=dpi)
    axes.draw_image(ax, img[r0:r1, c0:c1], r0, r1, c0, c1)
    ax.set_autoscale_on(False)  # what is drawn outside the crop stays outside the picture
    cell_px = fig_w * dpi / max(w, 1)

    def points(px: float, lo: float, hi: float) -> float:  # a marker of ``px`` screen pixels, clamped, in points
        return min(hi, max(lo, px)) * 72.0 / dpi
    handles: list[Any] = []
    names = {"obstacle": ("obstacle", OBSTACLE_RGB), "unknown": ("unknown (not mapped)", UNKNOWN_RGB),
             "inflated": ("inflation", INFLATED_RGB), "free": ("walkable", FREE_RGB)}
    for kind in ("free", "obstacle", "unknown", "inflated"):
        if kinds[kind]:
            label, colour = names[kind]
            handles.append(Patch(facecolor=colour, edgecolor="0.5", linewidth=0.5, label=label))
    if skeleton is not None:
        r, c = np.nonzero(np.asarray(skeleton, dtype=bool)[r0:r1, c0:c1])  # the crop's part only
        x, y = axes.xy(np.stack([r + r0, c + c0], axis=1))
        ax.plot(x, y, "s", color=SKELETON_COLOR, markersize=points(0.9 * cell_px, 1.0, 6.0), linestyle="none",
                markeredgewidth=0)
        handles.append(Line2D([], [], color=SKELETON_COLOR, marker="s", linestyle="none", label="skeleton"))
    for i, (label, path) in enumerate(paths):
        if path is None or not len(path):
            continue
        line_colour, width, marker = PATH_STYLES[i % len(PATH_STYLES)]
        x, y = axes.xy(path)
        size = points(0.8 * cell_px, 1.5, 6.0) if marker else 0
        ax.plot(x, y, color=line_colour, linewidth=width, marker=marker or None, markersize=size,
                alpha=0.85 if marker else 1, markeredgewidth=0, solid_capstyle="round")
        handles.append(Line2D([], [], color=line_colour, linewidth=width, marker=marker or None, markersize=4,
                              label=label))
    for point, style, mark_colour, size, label in ((start, "o", "tab:green", 9, "start"),
                                                   (goal, "*", "tab:red", 14, "goal")):
        if point is not None:
            x, y = axes.xy(point)
            ax.plot(x, y, style, color=mark_colour, markersize=size, markeredgecolor="k", markeredgewidth=0.6)
            handles.append(Line2D([], [], marker=style, color=mark_colour, linestyle="none", markersize=size * 0.7,
                                  markeredgecolor="k", markeredgewidth=0.6, label=label))
    xlabel, ylabel = axes.labels()
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.set_aspect("equal")
    note = f" (crop: rows {r0}-{r1 - 1}, cols {c0}-{c1 - 1} of {rows}x{cols})" if cropped else ""
    if title or note:
        ax.set_title((title or "") + note, fontsize=10)
    if handles:
        ax.legend(handles=handles, loc="upper left", bbox_to_anchor=(1.02, 1.0), fontsize=8, framealpha=0.95,
                  borderaxespad=0.0)
    return _base.finish(fig, filename, dpi=dpi)


def draw_grid(ax: Any, free: Any, *, title: str | None = None) -> None:
    """Draw walkable cells white and obstacles dark on ``ax``, in cells (row 0 at the top)."""
    grid = np.asarray(free, dtype=bool)
    img = np.empty(grid.shape + (3,))
    img[...] = FREE_RGB
    img[~grid] = OBSTACLE_RGB
    ax.imshow(img, interpolation="nearest", origin="upper")
    ax.set_xlabel("col")
    ax.set_ylabel("row")
    if title:
        ax.set_title(title)


def draw_path(ax: Any, path: Any, *, label: str | None = None, color: str | None = None, **kw: Any) -> None:
    """Draw a (k, 2) path of (row, col) points (cells or float points) on ``ax``, in cells."""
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
    """A plain grid with labelled paths, drawn in cells ([`save_map()`][save_map] for maps with metres)."""
    from ..maps import GridMap

    save_map(filename, GridMap(free=np.asarray(free, dtype=bool)), paths=paths, start=start, goal=goal,
             title=title, skeleton=skeleton, units="cells")
