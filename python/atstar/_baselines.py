"""The field's standard fixes against side switching, as baselines with the
planners' interface ``plan(free, start, goal, prev_heading=None, ...)``
(ALGORITHM.md has none of them; docs/algorithm.md, "Baselines"):

- HysteresisPlanner: keep the previous path while it stays valid; re-plan
  only when it is blocked in the new window or the goal moved too far
  (Nav2's replan-on-invalid policy).
- BiasedAStarPlanner: A* with a history cost that makes cells near the
  previous path cheaper (a cost-multiplier grid).
- HeadingPenaltyPlanner: A* over (cell, direction) whose every change of
  direction pays, the first move's against the previous heading (the
  "rotation penalty" of robot soccer path planners, Smac's change penalty).
- HomotopyPlanner: the best path of each homotopy class around the largest
  obstacle blobs, switching class only when another is clearly cheaper (TEB's
  homotopy-class selection, ``selection_prefer_initial_plan``).

Hysteresis, biased and homotopy carry what they kept into the new window by
the robot's motion since the last cycle from wheel odometry (``motion = (dx,
dy, dtheta)`` in the previous robot frame, metres and radians). The heading
penalty and AT* need none: they keep only the previous heading, which the
compass turns into each new window.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import numpy.typing as npt

from . import _core
from ._astar import AStar, astar, heading_astar, obstacle_distance, path_length
from ._convert import as_cell, as_free_grid, as_real, as_reals
from ._planning import ATStarPlanner, Plan, _path_mode, los_heading, shape_path
from .frames import Window

__all__ = ["BiasedAStarPlanner", "HeadingPenaltyPlanner", "HistoryATStarPlanner", "HomotopyPlanner", "HysteresisPlanner",
           "carry_points", "history_cost"]

Points = npt.NDArray[np.float64]


def carry_points(points: Points, motion: Any, window: Window) -> Points:
    """Window points (cell units) of the previous cycle, seen from the robot after ``motion``."""
    dx, dy, dth = (float(v) for v in motion)
    xy = window.to_xy(points) - (dx, dy)
    c, s = math.cos(-dth), math.sin(-dth)
    moved = np.stack([c * xy[:, 0] - s * xy[:, 1], s * xy[:, 0] + c * xy[:, 1]], axis=1)
    return window.to_cells(moved)


def _motion(motion: Any) -> tuple[float, float, float] | None:
    if motion is None:
        return None
    dx, dy, dtheta = as_reals(motion, "motion", "dx, dy, dtheta")
    return (dx, dy, dtheta)


class _Carrying:
    uses_odometry = True

    def __init__(self, lookahead: float, window: Window | None, path_mode: str, clearance: float) -> None:
        self.lookahead = as_real(lookahead, "lookahead", positive=True)
        self.window = window or Window()
        _path_mode(path_mode)
        self.path_mode = path_mode
        self.clearance = as_real(clearance, "clearance", nonnegative=True)
        self._points: Points | None = None
        self._goal: Points | None = None

    def reset(self) -> None:
        """Forget the previous path (a new run)."""
        self._points = self._goal = None

    def _carried(self, motion: tuple[float, float, float] | None) -> tuple[Points, Points] | None:
        if self._points is None or self._goal is None or motion is None:
            return None
        return carry_points(self._points, motion, self.window), carry_points(self._goal[None, :], motion, self.window)[0]

    def _plain(self, free: Any, start: tuple[int, int], goal: tuple[int, int], cost: Any = None) -> Plan:
        path = astar(free, start, goal, cost=cost)
        if path is None:
            self.reset()
            return Plan(path=None, smoothed=None, heading=None, astar_heading=None, branch="no_path")
        vertices, pts = shape_path(path, free, self.path_mode, self.clearance)
        heading = los_heading(pts, start, self.lookahead)
        self._points, self._goal = pts, np.array(goal, dtype=float)
        return Plan(path=path, vertices=vertices, smoothed=pts, heading=heading, astar_heading=heading,
                    branch="astar", astar_path=path)


class HysteresisPlanner(_Carrying):
    """Keep the previous path unless it is blocked or the goal moved more than ``goal_tolerance`` cells.

    The kept path is the previous smoothed path carried into the new window by
    the odometry ``motion``, trimmed to start at its point nearest the robot;
    the plan's branch is then "hold" (its ``path`` is None: only points).
    """

    def __init__(self, *, lookahead: float = 4.0, goal_tolerance: float = 2.0, window: Window | None = None,
                 path_mode: str = "pulled", clearance: float = 1.0) -> None:
        super().__init__(lookahead, window, path_mode, clearance)
        self.goal_tolerance = as_real(goal_tolerance, "goal_tolerance", nonnegative=True)

    def plan(self, free: Any, start: Any, goal: Any, prev_heading: float | None = None, *,
             motion: Any = None) -> Plan:
        grid = as_free_grid(free)
        s, g = as_cell(start, "start"), as_cell(goal, "goal")
        carried = self._carried(_motion(motion))
        if carried is not None:
            pts, old_goal = carried
            if math.hypot(old_goal[0] - g[0], old_goal[1] - g[1]) <= self.goal_tolerance:
                near = int(np.argmin(np.hypot(pts[:, 0] - s[0], pts[:, 1] - s[1])))
                rest = np.vstack([np.array(s, dtype=float)[None, :], pts[near:]])
                cells = np.floor(rest + 0.5).astype(int)
                inside = ((cells >= 0) & (cells < np.array(grid.shape))).all(axis=1)
                if inside.all() and (grid[cells[:, 0], cells[:, 1]] != 0).all():
                    self._points, self._goal = rest, old_goal
                    heading = los_heading(rest, s, self.lookahead)
                    return Plan(path=None, vertices=rest, smoothed=rest, heading=heading, astar_heading=None,
                                branch="hold")
        return self._plain(grid, s, g)

    def __repr__(self) -> str:
        return (f"HysteresisPlanner(lookahead={self.lookahead}, goal_tolerance={self.goal_tolerance}, "
                f"path_mode={self.path_mode!r}, clearance={self.clearance})")


def history_cost(shape: tuple[int, ...], points: Points, bias: float, radius: float) -> npt.NDArray[np.float64] | None:
    """The history cost of the biased baselines: a cell ``d`` cells from the carried ``points``
    (window cell units) costs ``1 + bias * min(d, radius) / radius``; None when no point lies in
    the window or ``bias`` is 0."""
    if bias <= 0:
        return None
    cells = np.floor(points + 0.5).astype(int)
    keep = ((cells >= 0) & (cells < np.array(shape))).all(axis=1)
    if not keep.any():
        return None
    mask = np.ones(shape, dtype=bool)
    mask[cells[keep, 0], cells[keep, 1]] = False  # "obstacles" = the previous path
    d = obstacle_distance(mask)
    cost: npt.NDArray[np.float64] = 1.0 + bias * np.minimum(d, radius) / radius
    return cost


def _history_inputs(planner: Any, free: Any, start: Any, goal: Any, motion: Any) -> tuple[Any, Any, Any, Any]:
    """A history-cost planner's checked grid, start, goal and cost: its carried path (moved by ``motion``)
    made into `history_cost()` with its ``bias`` and ``radius`` (None with nothing carried)."""
    grid = as_free_grid(free)
    s, g = as_cell(start, "start"), as_cell(goal, "goal")
    carried = planner._carried(_motion(motion))
    cost = None if carried is None else history_cost(grid.shape, carried[0], planner.bias, planner.radius)
    return grid, s, g, cost


class BiasedAStarPlanner(_Carrying):
    """A* with a history cost: moving into a cell costs ``1 + bias * min(d, radius) / radius``,
    ``d`` its distance in cells from the previous path (carried by odometry)."""

    def __init__(self, *, lookahead: float = 4.0, bias: float = 2.0, radius: float = 6.0,
                 window: Window | None = None, path_mode: str = "pulled", clearance: float = 1.0) -> None:
        super().__init__(lookahead, window, path_mode, clearance)
        self.bias = as_real(bias, "bias", nonnegative=True)
        self.radius = as_real(radius, "radius", positive=True)

    def plan(self, free: Any, start: Any, goal: Any, prev_heading: float | None = None, *,
             motion: Any = None) -> Plan:
        grid, s, g, cost = _history_inputs(self, free, start, goal, motion)
        return self._plain(grid, s, g, cost)

    def __repr__(self) -> str:
        return (f"BiasedAStarPlanner(lookahead={self.lookahead}, bias={self.bias}, radius={self.radius}, "
                f"path_mode={self.path_mode!r}, clearance={self.clearance})")


class HistoryATStarPlanner(_Carrying):
    """AT* whose every A* search also carries the biased baseline's history cost: a move into a
    cell costs ``1 + bias * min(d, radius) / radius``, ``d`` its distance in cells from the previous
    smoothed path carried into the window by the odometry ``motion`` (issue 33 §1's AT* that also
    carries the history cost). ``heading_threshold``, ``candidate_radii`` and ``commitment`` as for
    [`ATStarPlanner`][atstar.ATStarPlanner]; the plan is AT*'s, so are its branches.
    """

    def __init__(self, *, heading_threshold: float = math.radians(15.0), candidate_radii: Any = (4.0, 8.0, 12.0),
                 commitment: bool = False, bias: float = 2.0, radius: float = 6.0, lookahead: float = 4.0,
                 window: Window | None = None, path_mode: str = "pulled", clearance: float = 1.0) -> None:
        super().__init__(lookahead, window, path_mode, clearance)
        self.bias = as_real(bias, "bias", nonnegative=True)
        self.radius = as_real(radius, "radius", positive=True)
        self._atstar = ATStarPlanner(heading_threshold=heading_threshold, candidate_radii=candidate_radii,
                                     commitment=commitment, lookahead=self.lookahead, path_mode=path_mode,
                                     clearance=self.clearance)

    def reset(self) -> None:
        super().reset()
        self._atstar.reset()

    def plan(self, free: Any, start: Any, goal: Any, prev_heading: float | None = None, *,
             motion: Any = None) -> Plan:
        grid, s, g, cost = _history_inputs(self, free, start, goal, motion)
        plan = self._atstar.plan(grid, s, g, prev_heading, cost=cost)
        if plan.smoothed is None:
            self._points = self._goal = None
        else:
            self._points, self._goal = plan.smoothed, np.array(g, dtype=float)
        return plan

    def __repr__(self) -> str:
        return (f"HistoryATStarPlanner({self._atstar!r}, bias={self.bias}, radius={self.radius})")


class HeadingPenaltyPlanner:
    """A* whose path pays ``weight`` cells per radian for every change of direction, the first
    move's against the previous heading (the field's rotation / change penalty: robot-soccer
    path planners, Nav2's Smac planners). A path that keeps the robot's heading is preferred
    to a barely shorter one that turns, so a side is kept. Needs the previous heading only.

    Exactly: `heading_astar()` (in `atstar._astar`), an A* over (cell, direction) states
    minimising octile length + ``weight`` x the sum of |heading change| (8 moves, no corner
    cutting); ``weight=0`` is plain A* (its path). The heading is taken on the pulled path; the
    branch is "penalty" where the path differs from plain A*'s, else "astar".

    (Until issue 33 only the move leaving the start cell paid, against the previous heading, so the
    weight barely mattered: weights 1 to 8 tuned to the same score. That planner is gone.)
    """

    def __init__(self, *, weight: float = 0.5, lookahead: float = 4.0, path_mode: str = "pulled",
                 clearance: float = 1.0) -> None:
        self.weight = as_real(weight, "weight", nonnegative=True)
        self.lookahead = as_real(lookahead, "lookahead", positive=True)
        _path_mode(path_mode)
        self.path_mode = path_mode
        self.clearance = as_real(clearance, "clearance", nonnegative=True)
        self._search = AStar()

    def plan(self, free: Any, start: Any, goal: Any, prev_heading: float | None = None) -> Plan:
        grid = as_free_grid(free)
        s, g = as_cell(start, "start"), as_cell(goal, "goal")
        prev = None if prev_heading is None else as_real(prev_heading, "prev_heading")
        astar_path = self._search.search(grid, s, g)
        if astar_path is None:
            return Plan(path=None, smoothed=None, heading=None, astar_heading=None, branch="no_path")
        path = astar_path
        if self.weight > 0:
            penalised = heading_astar(grid, s, g, prev, weight=self.weight)
            if penalised is not None and not np.array_equal(penalised, astar_path):
                path = penalised
        vertices, pts = shape_path(path, grid, self.path_mode, self.clearance)
        heading = los_heading(pts, s, self.lookahead)
        astar_heading = heading if path is astar_path else los_heading(
            shape_path(astar_path, grid, self.path_mode, self.clearance)[1], s, self.lookahead)
        return Plan(path=path, vertices=vertices, smoothed=pts, heading=heading, astar_heading=astar_heading,
                    branch="astar" if path is astar_path else "penalty", astar_path=astar_path)

    def __repr__(self) -> str:
        return (f"HeadingPenaltyPlanner(weight={self.weight}, lookahead={self.lookahead}, "
                f"path_mode={self.path_mode!r}, clearance={self.clearance})")


class HomotopyPlanner(_Carrying):
    """The best path of each homotopy class around the window's largest obstacle blobs, switching
    class only when another class's best path costs less than ``switch_factor`` x the current
    class's (TEB's homotopy-class planning with ``selection_prefer_initial_plan``).

    Blobs are the 8-connected components of blocked cells; the ``blobs`` (4)
    largest by area within ``reach`` cells of the robot -> goal segment define
    the classes: which side of each the path passes (at most 2^4 = 16 classes).
    A class's best path is A* with a ray of cells blocked from each of its blobs
    to the border on the side the class does not pass. The current class is
    carried into the next window by matching its blobs' centroids, moved by the
    odometry ``motion``, to the new blobs (within ``match`` cells); a class one
    of whose blobs vanished is dropped.
    """

    def __init__(self, *, lookahead: float = 4.0, blobs: int = 4, switch_factor: float = 0.95, reach: float = 10.0,
                 match: float = 5.0, window: Window | None = None, path_mode: str = "pulled",
                 clearance: float = 1.0) -> None:
        super().__init__(lookahead, window, path_mode, clearance)
        if isinstance(blobs, bool) or not isinstance(blobs, int) or not 1 <= blobs <= 6:
            raise ValueError(f"blobs: expected 1..6 blobs, got {blobs!r}")
        self.blobs = blobs
        self.switch_factor = as_real(switch_factor, "switch_factor", positive=True)
        self.reach = as_real(reach, "reach", positive=True)
        self.match = as_real(match, "match", positive=True)
        self._class: list[tuple[Points, int]] = []  # (centroid, side) of the current class's blobs
        self._search = AStar()

    def reset(self) -> None:
        super().reset()
        self._class = []

    def _candidate_blobs(self, grid: npt.NDArray[Any], s: tuple[int, int], g: tuple[int, int]) -> list[dict[str, Any]]:
        labels, n = _core.label_obstacles(grid)
        if n == 0:
            return []
        cells = np.argwhere(labels > 0)
        ids = labels[cells[:, 0], cells[:, 1]]
        a, b = np.array(s, float), np.array(g, float)
        ab = b - a
        t = np.clip(((cells - a) @ ab) / max(float(ab @ ab), 1e-12), 0.0, 1.0)
        near = np.hypot(*(cells - (a + t[:, None] * ab)).T)
        out = []
        for k in range(1, n + 1):
            mine = ids == k
            if near[mine].min() > self.reach:
                continue
            pts = cells[mine]
            out.append({"area": int(mine.sum()), "centroid": pts.mean(axis=0), "cells": pts})
        out.sort(key=lambda blob: (-blob["area"], tuple(blob["centroid"])))
        return out[: self.blobs]

    def _class_path(self, grid: npt.NDArray[Any], s: tuple[int, int], g: tuple[int, int],
                    blobs: list[dict[str, Any]], sides: tuple[int, ...]) -> tuple[float, Any]:
        """A* with a ray blocked from each blob to the border on the side the class does not pass."""
        a, b = np.array(s, float), np.array(g, float)
        ab = b - a
        normal = np.array([ab[1], -ab[0]]) / max(float(np.hypot(*ab)), 1e-12)  # (row, col) to the right of a->b
        cut = grid.copy()
        rows, cols = grid.shape
        for blob, side in zip(blobs, sides):
            # side +1: the path passes left of the blob, so block the right; -1: the left.
            direction = normal if side > 0 else -normal
            proj = blob["cells"] @ direction
            start = blob["cells"][int(np.argmax(proj))].astype(float)
            for k in range(1, rows + cols):
                r, c = np.floor(start + k * 0.5 * direction + 0.5).astype(int)
                if not (0 <= r < rows and 0 <= c < cols):
                    break
                cut[r, c] = False
        if not (cut[s] and cut[g]):
            return math.inf, None
        path = self._search.search(cut, s, g)
        return (math.inf, None) if path is None else (path_length(path), path)

    def plan(self, free: Any, start: Any, goal: Any, prev_heading: float | None = None, *,
             motion: Any = None) -> Plan:
        grid = as_free_grid(free)
        s, g = as_cell(start, "start"), as_cell(goal, "goal")
        m = _motion(motion)
        plain = astar(grid, s, g)
        if plain is None:
            self.reset()
            return Plan(path=None, smoothed=None, heading=None, astar_heading=None, branch="no_path")
        blobs = self._candidate_blobs(grid, s, g)
        classes = [tuple(1 if (k >> i) & 1 else -1 for i in range(len(blobs))) for k in range(2 ** len(blobs))]
        results = {c: self._class_path(grid, s, g, blobs, c) for c in classes}
        best = min(classes, key=lambda c: (results[c][0], c))
        keep = self._current(blobs, m)
        chosen = best
        if keep is not None:
            consistent = [c for c in classes if all(c[i] == side for i, side in keep.items())]
            current = min(consistent, key=lambda c: (results[c][0], c)) if consistent else None
            if current is not None and math.isfinite(results[current][0]) and \
                    not results[best][0] < self.switch_factor * results[current][0]:
                chosen = current
        cost, path = results[chosen]
        if path is None:  # every class blocked by its rays (a blob touching the robot or goal): plain A*
            path = plain
            self._class = []
        else:
            self._class = [(blob["centroid"], side) for blob, side in zip(blobs, chosen)]
        vertices, pts = shape_path(path, grid, self.path_mode, self.clearance)
        heading = los_heading(pts, s, self.lookahead)
        self._points, self._goal = pts, np.array(g, dtype=float)
        return Plan(path=path, vertices=vertices, smoothed=pts, heading=heading, astar_heading=None,
                    branch="astar" if chosen == best else "keep", astar_path=results[best][1])

    def _current(self, blobs: list[dict[str, Any]], motion: tuple[float, float, float] | None) -> dict[int, int] | None:
        """The carried class as {index of the matching new blob: side}, or None (dropped or none)."""
        if not self._class or motion is None or not blobs:
            return None
        old = carry_points(np.array([c for c, _ in self._class]), motion, self.window)
        new = np.array([blob["centroid"] for blob in blobs])
        out: dict[int, int] = {}
        for (_, side), centre in zip(self._class, old):
            d = np.hypot(*(new - centre).T)
            k = int(np.argmin(d))
            if d[k] > self.match or k in out:
                return None  # a blob of the class vanished (or merged): the class is dropped
            out[k] = side
        return out

    def __repr__(self) -> str:
        return (f"HomotopyPlanner(lookahead={self.lookahead}, blobs={self.blobs}, switch_factor={self.switch_factor}, "
                f"path_mode={self.path_mode!r}, clearance={self.clearance})")
