"""Pictures of maps, paths, runs and sweeps (matplotlib, imported on first use).

Maps ([`save_map()`][save_map]) are drawn in world metres by default (x right, y up,
from the map's resolution and origin) or in cells (``units="cells"``: column
right, row 0 at the top, as numpy prints the array). Walkable cells are white,
obstacles dark, unknown cells a blue-grey, and the band that inflation added
around obstacles light red; a raw grid path is drawn under its smoothed path.
"""

from __future__ import annotations

import math
import os
from collections.abc import Sequence
from typing import Any, Callable

import numpy as np
import numpy.typing as npt

from ._files import replacing

#: Cell colours of map pictures (RGB in 0..1).
FREE_RGB = (1.0, 1.0, 1.0)
OBSTACLE_RGB = (0.18, 0.18, 0.20)
UNKNOWN_RGB = (0.62, 0.68, 0.78)
INFLATED_RGB = (0.96, 0.76, 0.72)
SKELETON_COLOR = "tab:cyan"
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


def _pyplot() -> Any:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _finish(fig: Any, filename: str, dpi: float | None = None) -> str:
    """Write and close a figure (tight bounding box: no label is clipped), whole or not at all
    ([`atstar._files.replacing()`][atstar._files.replacing]); returns the file name."""
    plt = _pyplot()
    try:
        with replacing(filename) as part:
            fig.savefig(part, bbox_inches="tight", pad_inches=0.08, dpi=dpi or "figure")
    finally:
        plt.close(fig)
    return filename


# ---------------------------------------------------------------------------
# Maps and paths
# ---------------------------------------------------------------------------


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
    plt = _pyplot()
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
    return _finish(fig, filename, dpi=dpi)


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
    from .maps import GridMap

    save_map(filename, GridMap(free=np.asarray(free, dtype=bool)), paths=paths, start=start, goal=goal,
             title=title, skeleton=skeleton, units="cells")


# ---------------------------------------------------------------------------
# Simulated runs
# ---------------------------------------------------------------------------

PLANNER_COLORS = {"atstar": "tab:blue", "astar": "tab:orange", "vfh": "tab:green", "hysteresis": "tab:purple",
                  "biased": "tab:brown", "atstar_paper": "tab:cyan", "astar_paper": "tab:pink",
                  "heading_penalty": "tab:olive", "homotopy": "tab:red"}
#: Colours of a run's world: static obstacles (tall, low), a map's occupied cells, and the other people
#: (every moving disc: pedestrians of a recording, walkers of a scene), a colour no planner has.
OBSTACLE_COLOR, LOW_OBSTACLE_COLOR = "0.35", "0.55"
PEOPLE_COLOR = "goldenrod"
#: Metres of margin round what a run picture shows (robot, person, static obstacles); more on a map,
#: so that the walls beside the robot's way show.
VIEW_PAD = 0.4
MAP_VIEW_PAD = 1.0
#: Moving discs are drawn only where they come within this many metres of that view.
PEOPLE_REACH = 2.0


def _same_run(a: Any, b: Any) -> bool:
    la, lb = a.log, b.log
    return len(la["t"]) == len(lb["t"]) and all(np.array_equal(la[k], lb[k]) for k in ("robot_x", "robot_y"))


def _twins(runs: Sequence[Any]) -> list[str | None]:
    """For each run, the planner of an earlier run with the identical robot trajectory (or None)."""
    out: list[str | None] = []
    for i, run in enumerate(runs):
        out.append(next((runs[j].planner for j in range(i) if _same_run(runs[j], run)), None))
    return out


def _draw_map_walls(ax: Any, world_map: Any, view: tuple[float, float, float, float]) -> bool:
    """A scene's grid map ([`atstar.sim.world.MapWorld`][atstar.sim.world.MapWorld]): its occupied cells within ``view``, in the
    obstacle colour, drawn in world coordinates. Returns whether any cell was drawn."""
    from .maps import GridMap

    walls = np.asarray(world_map.obstacles, dtype=bool)
    grid = GridMap(free=~walls, resolution=float(world_map.resolution), origin=tuple(world_map.origin))
    x0, x1, y0, y1 = view
    corners = grid.world_to_cell(np.array([[x0, y0], [x0, y1], [x1, y0], [x1, y1]]))  # the view's cells
    rows, cols = walls.shape
    r0, r1 = max(0, int(corners[:, 0].min()) - 1), min(rows, int(corners[:, 0].max()) + 2)
    c0, c1 = max(0, int(corners[:, 1].min()) - 1), min(cols, int(corners[:, 1].max()) + 2)
    if r0 >= r1 or c0 >= c1 or not walls[r0:r1, c0:c1].any():
        return False
    from matplotlib.colors import to_rgba

    img = np.zeros((r1 - r0, c1 - c0, 4))
    img[walls[r0:r1, c0:c1]] = to_rgba(OBSTACLE_COLOR)  # free cells stay transparent
    _MapAxes(grid, "m").draw_image(ax, img, r0, r1, c0, c1, zorder=0.5)
    return True


def _draw_world(ax: Any, world: Any, duration: float = 0.0, at: float | None = None,
                view: tuple[float, float, float, float] | None = None) -> list[Any]:
    """A run's world on ``ax``: the map's walls and the static obstacles, and the other people (every
    moving disc) as people: their tracks over ``duration`` s faded, each one's body where they are at
    time ``at`` (default: the end), in a colour of their own. Returns legend handles.

    ``view`` (x0, x1, y0, y1) limits the map drawn and the people shown to that area (default: the
    world's own bounds); the axes limits are left to the caller.
    """
    from matplotlib.lines import Line2D
    from matplotlib.patches import Circle, Patch
    from matplotlib.patches import Polygon as PolygonPatch

    handles: list[Any] = []
    when = duration if at is None else at
    if view is None:
        view = _world_bounds(world, duration)
    if world.map is not None and _draw_map_walls(ax, world.map, view):
        handles.append(Patch(color=OBSTACLE_COLOR, label="map (occupied cells)"))
    static = [d for d in world.discs if d.static]
    for poly in world.polygons:
        ax.add_patch(PolygonPatch(poly.points, closed=True, color=LOW_OBSTACLE_COLOR if poly.low else OBSTACLE_COLOR,
                                  zorder=1))
    for d in static:
        ax.add_patch(Circle((d.x, d.y), d.r, color=LOW_OBSTACLE_COLOR if d.low else OBSTACLE_COLOR, zorder=1))
    if any(not p.low for p in world.polygons) or any(not d.low for d in static):
        handles.append(Patch(color=OBSTACLE_COLOR, label="obstacle"))
    if any(p.low for p in world.polygons) or any(d.low for d in static):
        handles.append(Patch(color=LOW_OBSTACLE_COLOR, label="low obstacle (below the camera)"))
    x0, x1, y0, y1 = view
    shown = False
    times = np.linspace(0.0, max(duration, when, 0.0), max(2, int(max(duration, when) / 0.2) + 1))
    for d in world.discs:
        if d.static:
            continue
        here = np.array([d.present(float(t)) for t in times])
        centres = np.array([d.center(float(t)) for t in times])
        near = here & (centres[:, 0] > x0 - PEOPLE_REACH) & (centres[:, 0] < x1 + PEOPLE_REACH) \
            & (centres[:, 1] > y0 - PEOPLE_REACH) & (centres[:, 1] < y1 + PEOPLE_REACH)
        if not near.any():
            continue
        shown = True
        track = np.where(here[:, None], centres, np.nan)  # gaps where they are not there
        ax.plot(track[:, 0], track[:, 1], color=PEOPLE_COLOR, linewidth=1.0, alpha=0.35, zorder=1.5)
        if d.present(when):
            ax.add_patch(Circle(d.center(when), d.r, facecolor=PEOPLE_COLOR, edgecolor="0.2", linewidth=0.6,
                                alpha=0.85, zorder=2.5))
    if shown:
        handles.append(Line2D([], [], color=PEOPLE_COLOR, marker="o", markersize=8, markeredgecolor="0.2",
                              linewidth=1.0, alpha=0.85,
                              label=f"other people / moving discs: tracks (faded), where they are at t = {when:.1f} s"))
    return handles


def _world_bounds(world: Any, duration: float, runs: Sequence[Any] = ()) -> tuple[float, float, float, float]:
    """What a run picture shows: the robots' and the person's paths, the static obstacles and the other
    people while within PEOPLE_REACH of those, padded (a map is drawn where it falls inside, not fitted)."""
    xs = [np.asarray(r.log[k], dtype=float) for r in runs for k in ("robot_x", "person_x")]
    ys = [np.asarray(r.log[k], dtype=float) for r in runs for k in ("robot_y", "person_y")]
    xs.append(np.array([world.person.x]))
    ys.append(np.array([world.person.y]))
    for poly in world.polygons:
        xs.append(poly.points[:, 0])
        ys.append(poly.points[:, 1])
    for d in world.discs:
        if d.static:
            xs.append(np.array([d.x - d.r, d.x + d.r]))
            ys.append(np.array([d.y - d.r, d.y + d.r]))
    x_all, y_all = np.concatenate(xs), np.concatenate(ys)
    x_all, y_all = x_all[np.isfinite(x_all)], y_all[np.isfinite(y_all)]
    x0, x1, y0, y1 = float(x_all.min()), float(x_all.max()), float(y_all.min()), float(y_all.max())
    times = np.linspace(0.0, max(duration, 0.0), max(2, int(duration / 0.2) + 1))
    for d in world.discs:  # the people who come near: in view whole
        if d.static:
            continue
        c = np.array([d.center(float(t)) for t in times if d.present(float(t))]).reshape(-1, 2)
        c = c[(c[:, 0] > x0 - PEOPLE_REACH) & (c[:, 0] < x1 + PEOPLE_REACH) & (c[:, 1] > y0 - PEOPLE_REACH)
              & (c[:, 1] < y1 + PEOPLE_REACH)]
        if len(c):
            x0, x1 = min(x0, float(c[:, 0].min()) - d.r), max(x1, float(c[:, 0].max()) + d.r)
            y0, y1 = min(y0, float(c[:, 1].min()) - d.r), max(y1, float(c[:, 1].max()) + d.r)
    pad = VIEW_PAD if world.map is None else MAP_VIEW_PAD
    return (x0 - pad, x1 + pad, y0 - pad, y1 + pad)


def _run_label(run: Any, twin: str | None) -> str:
    m = run.metrics
    text = (f"{run.planner}: max |Δγ| {m['max_heading_change_deg'] or 0:.0f}°, "
            f"{m['collisions']} collision{'s' if m['collisions'] != 1 else ''}")
    return text + (f" (identical to {twin})" if twin else "")


def save_trajectories(filename: str, runs: Sequence[Any], *, title: str = "") -> str:
    """Robot and person trajectories of runs of one scenario (paper Figs. 18 and 23).

    The canvas fits the robots, the person and the static obstacles; a scene's
    map is drawn under them; other people (moving discs) are drawn as people,
    their tracks faded and their bodies where they are at the end; the legend
    sits below; a planner whose run is identical to an earlier one's is drawn
    dashed and says so in the legend.
    """
    plt = _pyplot()
    from matplotlib.lines import Line2D

    world = runs[0].world
    log0 = runs[0].log
    duration = float(log0["t"][-1]) if len(log0["t"]) else 0.0
    x0, x1, y0, y1 = _world_bounds(world, duration, runs)
    width = 9.0
    height = min(7.0, max(2.2, width * (y1 - y0) / max(x1 - x0, 1e-9)))
    fig, ax = plt.subplots(figsize=(width, height), dpi=120)
    handles = _draw_world(ax, world, duration, view=(x0, x1, y0, y1))
    px, py = np.asarray(log0["person_x"]), np.asarray(log0["person_y"])
    moved = np.hypot(px - px[0], py - py[0]).max() > 0.05 if len(px) else False
    if moved:
        ax.plot(px, py, color="tab:red", linestyle="--", linewidth=1.2, zorder=2)
        ax.plot(px[0], py[0], "o", color="tab:red", markersize=6, zorder=3)
    ax.plot(px[-1], py[-1], "*", color="tab:red", markersize=13, markeredgecolor="k", markeredgewidth=0.5, zorder=3)
    handles.append(Line2D([], [], color="tab:red", linestyle="--" if moved else "none", marker="*", markersize=9,
                          label="person (walking from the dot to the star)" if moved else "person (standing)"))
    for run, twin in zip(runs, _twins(runs)):
        colour = PLANNER_COLORS.get(run.planner)
        ax.plot(run.log["robot_x"], run.log["robot_y"], color=colour, linewidth=2.4 if not twin else 1.6,
                linestyle=(0, (5, 4)) if twin else "-", zorder=4)
        handles.append(Line2D([], [], color=colour, linewidth=2, linestyle="--" if twin else "-",
                              label=_run_label(run, twin)))
    ax.plot(log0["robot_x"][0], log0["robot_y"][0], "^", color="tab:green", markersize=10, markeredgecolor="k",
            markeredgewidth=0.5, zorder=5)
    handles.append(Line2D([], [], marker="^", color="tab:green", linestyle="none", markersize=8, label="robot start"))
    ax.set_xlim(x0, x1)
    ax.set_ylim(y0, y1)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    if title:
        ax.set_title(title)
    ax.grid(alpha=0.3)
    below = 0.5 / max(0.75 * height, 1e-9)  # room for the x label, in axes heights
    ax.legend(handles=handles, loc="upper center", bbox_to_anchor=(0.5, -below), ncol=2, fontsize=8, frameon=False)
    return _finish(fig, filename)


def heading_curve_deg(headings: npt.ArrayLike) -> npt.NDArray[np.float64]:
    """Headings (radians, NaN for a cycle without one) as the degrees a heading plot draws: unwrapped
    across the cycles that have one, NaN (a gap in the curve, not 0°) where there is none."""
    g = np.asarray(headings, dtype=float)
    out = np.full(g.shape, np.nan)
    ok = np.isfinite(g)
    out[ok] = np.degrees(np.unwrap(g[ok]))
    return out


def _threshold_lines(runs: Sequence[Any], config: Any) -> dict[float, list[str]]:
    """The heading threshold (degrees) of each AT* planner among the runs -> the planners with it:
    what each planner was built with ([`atstar.follow.make_planner()`][atstar.follow.make_planner]), not a fixed number."""
    from ._planning import ATStarPlanner
    from .follow import PLANNERS, FollowerConfig, make_planner

    cfg = config if config is not None else FollowerConfig()
    out: dict[float, list[str]] = {}
    for run in runs:
        if run.planner not in PLANNERS:
            continue
        planner = make_planner(run.planner, cfg)
        if isinstance(planner, ATStarPlanner):
            names = out.setdefault(round(math.degrees(planner.heading_threshold), 6), [])
            if run.planner not in names:
                names.append(run.planner)
    return out


def save_headings(filename: str, runs: Sequence[Any], *, threshold_deg: float | None = None, config: Any = None,
                  title: str = "") -> str:
    """Desired heading per cycle and |Δγ| per cycle (paper Fig. 19).

    The lower panel marks the heading threshold of each AT* planner shown, as
    that planner was built from ``config`` (a FollowerConfig; default the
    defaults: 15° for the recommended "atstar", 30° for "atstar_paper"), in
    the planner's colour; ``threshold_deg`` draws that one line instead.
    """
    plt = _pyplot()
    fig, (a1, a2) = plt.subplots(2, 1, figsize=(9, 5.8), dpi=120, sharex=True)
    for run, twin in zip(runs, _twins(runs)):
        t, g = run.log["t"], run.log["desired_heading"]
        colour = PLANNER_COLORS.get(run.planner)
        style = (0, (5, 4)) if twin else "-"
        label = run.planner + (f" (identical to {twin})" if twin else "")
        a1.plot(t, heading_curve_deg(g), color=colour, label=label, linewidth=1.2, linestyle=style)
        dg = np.degrees(np.abs((np.diff(g) + np.pi) % (2 * np.pi) - np.pi))
        a2.plot(t[1:], dg, color=colour, linewidth=1.0, linestyle=style)
    if threshold_deg is not None:
        a2.axhline(threshold_deg, color="k", linestyle=":", linewidth=1, label=f"threshold {threshold_deg:g}°")
    else:
        for deg, names in _threshold_lines(runs, config).items():
            a2.axhline(deg, color=PLANNER_COLORS.get(names[0], "k"), linestyle=":", linewidth=1.4,
                       label=f"{', '.join(names)} threshold {deg:g}°")
    a1.set_ylabel("desired heading γ (deg)")
    a2.set_ylabel("|Δγ| per cycle (deg)")
    a2.set_xlabel("time (s)")
    if title:
        a1.set_title(title)
    a1.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.01, 1.0), frameon=False)
    if a2.get_legend_handles_labels()[0]:
        a2.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.01, 1.0), frameon=False)
    for a in (a1, a2):
        a.grid(alpha=0.3)
    return _finish(fig, filename)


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
    plt = _pyplot()
    fig, ax = plt.subplots(figsize=(5.6, 5.6), dpi=120)
    draw_window(ax, snapshot, title=title, legend="outside", fontsize=9)
    return _finish(fig, filename)


def _animation_snapshots(run: Any, every: int) -> list[dict[str, Any]]:
    return [s for s in run.snapshots if s["cycle"] % every == 0] or list(run.snapshots)


def animation_frames(run: Any, *, every: int = 2) -> int:
    """How many frames [`save_animation()`][save_animation] writes for ``run`` (for a progress bar)."""
    return len(_animation_snapshots(run, every))


def draw_run_world(ax: Any, run: Any, snapshot: dict[str, Any],
                   view: tuple[float, float, float, float] | None = None) -> None:
    """The world panel of a run's GIF at one snapshot: the map and the obstacles, the other people
    where they are then (tracks faded), the robot's and the person's paths so far, the robot's pose.

    ``view`` (x0, x1, y0, y1) is the same for every frame: default, what the
    whole run covers (as [`save_trajectories()`][save_trajectories] shows it), so nothing the
    run reaches is cut off; the axes are labelled in metres.
    """
    from matplotlib.patches import Circle

    log = run.log
    duration = float(log["t"][-1]) if len(log["t"]) else 0.0
    view = view if view is not None else _world_bounds(run.world, duration, [run])
    t = float(snapshot["t"])
    _draw_world(ax, run.world, duration, at=t, view=view)
    k = snapshot["cycle"]
    ax.plot(log["robot_x"][: k + 1], log["robot_y"][: k + 1], color="tab:blue", linewidth=1.5, zorder=4)
    ax.plot(log["person_x"][: k + 1], log["person_y"][: k + 1], "--", color="tab:red", linewidth=1, zorder=3)
    x, y, th = snapshot["pose"]
    ax.add_patch(Circle((x, y), 0.25, fill=False, color="tab:blue", zorder=5))
    ax.plot([x, x + 0.5 * math.cos(th)], [y, y + 0.5 * math.sin(th)], color="tab:blue", zorder=5)
    ax.plot(log["person_x"][k], log["person_y"][k], "o", color="tab:red", zorder=5)
    ax.set_xlim(view[0], view[1])
    ax.set_ylim(view[2], view[3])
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)", fontsize=8)
    ax.set_ylabel("y (m)", fontsize=8)
    ax.tick_params(labelsize=7)
    ax.set_title(f"{run.scenario} / {run.planner}  t = {t:.1f} s", fontsize=9)


def save_animation(filename: str, run: Any, *, every: int = 2, fps: int = 10,
                   progress: Callable[[int, int], None] | None = None) -> None:
    """An animated GIF of a run: the world with robot, person and other people ([`draw_run_world()`][draw_run_world],
    one view for the whole run), and the rolling window.

    ``progress(frame, frames)`` is called as each frame is encoded.
    """
    plt = _pyplot()
    from matplotlib.animation import FuncAnimation

    snaps = _animation_snapshots(run, every)
    if not snaps:
        raise ValueError("run has no snapshots: simulate(..., snapshot_every=N) keeps them")
    fig, (aw, ax) = plt.subplots(1, 2, figsize=(10, 4.4), dpi=80)
    duration = float(run.log["t"][-1]) if len(run.log["t"]) else 0.0
    view = _world_bounds(run.world, duration, [run])

    def frame(i: int) -> None:
        s = snaps[i]
        aw.clear()
        ax.clear()
        draw_run_world(aw, run, s, view)
        draw_window(ax, s, title=f"window: {s['plan'].branch}", legend="none")

    anim = FuncAnimation(fig, frame, frames=len(snaps))
    try:
        _save_animation(anim, filename, fps, progress)
    finally:
        plt.close(fig)


def _save_animation(anim: Any, filename: str, fps: int, progress: Callable[[int, int], None] | None) -> None:
    """Encode a GIF whole or not at all: Pillow writes the frames so far when the encoding is stopped
    (Ctrl-C), and that partial GIF is removed here rather than left under ``filename``."""
    from matplotlib.animation import PillowWriter

    with replacing(filename) as part:
        anim.save(part, writer=PillowWriter(fps=fps),
                  progress_callback=None if progress is None else (lambda i, n: progress(i + 1, n)))


def save_window_animation(filename: str, snapshots: Sequence[dict[str, Any]], *, fps: int = 5,
                          progress: Callable[[int, int], None] | None = None) -> None:
    """An animated GIF of rolling windows alone (no world: a replayed bag), one frame per snapshot.

    A snapshot holds ``free``, ``plan`` (or None: the window and the robot
    only), ``goal``, ``prev_window``, ``t``, ``state`` and optionally
    ``target_cell`` (the tracked person in window cells).
    """
    plt = _pyplot()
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
        _save_animation(anim, filename, fps, progress)
    finally:
        plt.close(fig)


# ---------------------------------------------------------------------------
# Sweeps
# ---------------------------------------------------------------------------


#: Line styles and markers of the sweep's CDF curves, by the planner's place in the plot.
CDF_LINESTYLES = ["-", "--", "-.", ":"]
CDF_MARKERS = ["o", "s", "^", "D", "v", "P", "X", "*", "h", "<", ">"]


def _empty_note(ax: Any, text: str) -> None:
    ax.text(0.5, 0.5, text, transform=ax.transAxes, ha="center", va="center", fontsize=10, color="0.3",
            bbox={"boxstyle": "round", "facecolor": "0.95", "edgecolor": "0.7"})


def save_sweep_plots(out_dir: str, rows: Sequence[dict[str, Any]]) -> list[str]:
    """Box plots of max |Δγ| per planner, collision rate bars, and the CDF of |Δγ| per cycle."""
    plt = _pyplot()
    planners = sorted({r["planner"] for r in rows}, key=lambda p: list(PLANNER_COLORS).index(p)
                      if p in PLANNER_COLORS else 99)
    runs = {p: sum(r["planner"] == p for r in rows) for p in planners}
    per = f"{min(runs.values())} runs per planner" if len(set(runs.values())) == 1 else "runs per planner differ"
    written = []
    fig, ax = plt.subplots(figsize=(7, 4), dpi=120)
    data = [[r["max_heading_change_deg"] for r in rows if r["planner"] == p and r["max_heading_change_deg"] is not None]
            for p in planners]
    if any(data):
        ax.boxplot([d if d else [np.nan] for d in data], tick_labels=planners, showfliers=True)
    else:
        ax.set_xticks(range(1, len(planners) + 1), planners)
        _empty_note(ax, "no run had a heading change to measure")
    ax.set_ylabel("max |Δγ| per run (deg)")
    ax.set_title(f"largest heading change per run ({per})")
    ax.tick_params(axis="x", labelrotation=30)
    ax.grid(alpha=0.3, axis="y")
    written.append(_finish(fig, os.path.join(out_dir, "box_max_heading.png")))

    fig, ax = plt.subplots(figsize=(7, 3.6), dpi=120)
    # every contact counts (ALGORITHM.md §11); the at-fault label only splits the bar
    hits = [sum((r.get("collisions_at_fault") or 0) > 0 for r in rows if r["planner"] == p) for p in planners]
    contact = [sum((r.get("collisions") or 0) > 0 for r in rows if r["planner"] == p) for p in planners]
    rates = [h / max(runs[p], 1) for h, p in zip(hits, planners)]
    extra = [(c - h) / max(runs[p], 1) for c, h, p in zip(contact, hits, planners)]
    ax.bar(planners, rates, color=[PLANNER_COLORS.get(p, "0.5") for p in planners],
           label="with an at-fault contact")
    bars = ax.bar(planners, extra, bottom=rates, color="0.85", edgecolor="0.6",
                  label="other contacts only (standing, or hit by a walker)")
    ax.bar_label(bars, labels=[f"{c} / {runs[p]}" for c, p in zip(contact, planners)], fontsize=8, padding=2)
    ax.tick_params(axis="x", labelrotation=30)
    ax.set_ylabel("runs with a contact")
    ax.set_ylim(0, max(0.05, max(r + e for r, e in zip(rates, extra)) * 1.25))
    ax.set_title(f"share of runs with any contact ({per})")
    ax.legend(fontsize=8, loc="upper left")
    if not any(contact):
        _empty_note(ax, "no run collided with any planner")
    ax.grid(alpha=0.3, axis="y")
    written.append(_finish(fig, os.path.join(out_dir, "collision_rate.png")))

    fig, ax = plt.subplots(figsize=(7, 4), dpi=120)
    edges = np.arange(0.0, 182.0, 2.0)
    drawn = False
    # curves of different planners often coincide (atstar and homotopy): each its own line style and
    # marker (spaced evenly along the curve as drawn, staggered per planner), atstar drawn last and widest,
    # so every curve shows; the legend keeps the planners' order
    for i, p in enumerate(sorted(planners, key=lambda name: name == "atstar")):
        hists = [np.array(r["dgamma_hist"].split(), dtype=float) for r in rows if r["planner"] == p]
        hist = np.sum(hists, axis=0) if hists else np.zeros(len(edges) - 1)
        if hist.sum() == 0:
            continue
        k = planners.index(p)
        ax.step(edges[1:], np.cumsum(hist) / hist.sum(), where="post", label=p, color=PLANNER_COLORS.get(p),
                linestyle=CDF_LINESTYLES[k % len(CDF_LINESTYLES)], marker=CDF_MARKERS[k % len(CDF_MARKERS)],
                markevery=(0.015 * k, 0.1), markersize=5, markerfacecolor="none",
                linewidth=2.4 if p == "atstar" else 1.4, zorder=3 + i)
        drawn = True
    ax.set_xscale("symlog", linthresh=10)
    ax.set_xlabel("|Δγ| per cycle (deg)")
    ax.set_ylabel("fraction of cycles ≤")
    ax.set_title("heading change per cycle, all runs (CDF)")
    if drawn:
        handles, labels = ax.get_legend_handles_labels()
        order = sorted(range(len(labels)), key=lambda i: planners.index(labels[i]))
        ax.legend([handles[i] for i in order], [labels[i] for i in order], fontsize=8, loc="lower right")
    else:
        _empty_note(ax, "no cycle had a heading change to measure")
    ax.grid(alpha=0.3)
    written.append(_finish(fig, os.path.join(out_dir, "cdf_dgamma.png")))
    return written
