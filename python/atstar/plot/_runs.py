"""Simulated runs: trajectories among the world's obstacles and people, headings per cycle, and the
GIF of a run (the world beside the rolling window)."""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any, Callable

import numpy as np
import numpy.typing as npt

from . import _base
from ._base import PLANNER_COLORS
from ._maps import _MapAxes
from ._window import draw_window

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
    from ..maps import GridMap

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
    plt = _base.pyplot()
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
    return _base.finish(fig, filename)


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
    from .._planning import ATStarPlanner
    from ..follow import PLANNERS, FollowerConfig, make_planner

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
    plt = _base.pyplot()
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
    return _base.finish(fig, filename)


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
    plt = _base.pyplot()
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
        _base.save_gif(anim, filename, fps, progress)
    finally:
        plt.close(fig)
