"""Pictures of maps, paths, runs and sweeps (matplotlib, imported on first use).

Maps ([`save_map()`][save_map]) are drawn in world metres by default (x right, y up,
from the map's resolution and origin) or in cells (``units="cells"``: column
right, row 0 at the top, as numpy prints the array). Walkable cells are white,
obstacles dark, unknown cells a blue-grey, and the band that inflation added
around obstacles light red; a raw grid path is drawn under its smoothed path.

Runs ([`save_trajectories()`][save_trajectories], [`save_headings()`][save_headings],
[`save_animation()`][save_animation]) are drawn among their world's obstacles and people; the
rolling window of one cycle by [`draw_window()`][draw_window]; a sweep's summary by
[`save_sweep_plots()`][save_sweep_plots]. The parts live in ``_maps``, ``_runs``, ``_window``
and ``_sweeps`` (``_base``: matplotlib, writing files, the colours); every name is here.
"""

from __future__ import annotations

from ._base import FREE_RGB, INFLATED_RGB, OBSTACLE_RGB, PLANNER_COLORS, SKELETON_COLOR, UNKNOWN_RGB
from ._maps import (
    MAP_DPI,
    MAP_MAX_DPI,
    MAP_MAX_INCHES,
    MIN_CELL_PIXELS,
    PATH_STYLES,
    draw_grid,
    draw_path,
    map_image,
    save_map,
    save_paths_figure,
)
from ._runs import (
    LOW_OBSTACLE_COLOR,
    MAP_VIEW_PAD,
    OBSTACLE_COLOR,
    PEOPLE_COLOR,
    PEOPLE_REACH,
    VIEW_PAD,
    animation_frames,
    draw_run_world,
    heading_curve_deg,
    save_animation,
    save_headings,
    save_trajectories,
)
from ._sweeps import CDF_LINESTYLES, CDF_MARKERS, save_sweep_plots
from ._window import draw_window, save_window, save_window_animation

__all__ = [
    # maps and paths
    "FREE_RGB", "OBSTACLE_RGB", "UNKNOWN_RGB", "INFLATED_RGB", "SKELETON_COLOR", "PATH_STYLES", "MAP_DPI",
    "MAP_MAX_DPI", "MAP_MAX_INCHES", "MIN_CELL_PIXELS",
    "map_image", "save_map", "draw_grid", "draw_path", "save_paths_figure",
    # runs
    "PLANNER_COLORS", "OBSTACLE_COLOR", "LOW_OBSTACLE_COLOR", "PEOPLE_COLOR", "VIEW_PAD", "MAP_VIEW_PAD",
    "PEOPLE_REACH",
    "save_trajectories", "heading_curve_deg", "save_headings", "animation_frames", "draw_run_world",
    "save_animation",
    # the window
    "draw_window", "save_window", "save_window_animation",
    # sweeps
    "CDF_LINESTYLES", "CDF_MARKERS", "save_sweep_plots",
]
