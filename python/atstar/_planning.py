"""AT* (ALGORITHM.md sections 2-9): goal selection, smoothing, LOS heading,
connection candidates, and the planners with one interface,
``plan(free, start, goal, prev_heading=None) -> Plan``.

All positions here are in the window's cells: cells ``(row, col)`` and points
in cell units ``(row, col)`` (cell ``(r, c)``'s centre is ``(r, c)``).
Headings are window headings, ``atan2(d_row, d_col)`` in radians, ``(-pi, pi]``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import numpy.typing as npt

from . import _core
from ._convert import as_cell, as_cells, as_cost, as_flag, as_free_grid, as_real

__all__ = [
    "BRANCHES",
    "PATH_MODES",
    "AStarPlanner",
    "ATStarPlanner",
    "Plan",
    "VFHPlanner",
    "connection_candidates",
    "los_heading",
    "los_point",
    "select_goal",
    "smooth",
    "smooth_vertices",
    "string_pull",
]

#: Branch names of a [`Plan`][Plan], by the core's branch codes; VFH adds "vfh".
BRANCHES = ("astar", "connection", "fallback", "no_path")

#: How a cell path becomes the curve the heading is taken on, by the core's codes:
#: "pulled" (string pulling with clearance, then eq. 2 over the pulled vertices; the default)
#: and "grid" (the paper's: eq. 2 over the grid path's inflection points).
PATH_MODES = ("pulled", "grid")


def _path_mode(value: Any) -> int:
    if not isinstance(value, str) or value not in PATH_MODES:
        raise ValueError(f"path_mode: expected one of {PATH_MODES}, got {value!r}")
    return PATH_MODES.index(value)


def _point(value: Any, name: str) -> tuple[float, float]:
    if type(value) is tuple and len(value) == 2:  # the common case, two finite floats: no numpy
        a, b = value
        if type(a) is float and type(b) is float and math.isfinite(a) and math.isfinite(b):
            return a, b
    try:
        a = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise TypeError(f"{name}: expected a (row, col) pair of numbers, got {value!r}") from None
    if a.shape != (2,):
        raise ValueError(f"{name}: expected a (row, col) pair, got shape {a.shape}")
    if not np.isfinite(a).all():
        raise ValueError(f"{name}: {tuple(a)} is not a finite point")
    return float(a[0]), float(a[1])


def _points(value: Any, name: str) -> npt.NDArray[np.float64]:
    try:
        a = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise TypeError(f"{name}: expected an (m, 2) array of (row, col) points") from None
    if a.ndim != 2 or a.shape[1] != 2:
        raise ValueError(f"{name}: expected an array of shape (m, 2), got shape {a.shape}")
    if len(a) == 0:
        raise ValueError(f"{name}: the path is empty")
    if not np.isfinite(a).all():
        raise ValueError(f"{name}: contains a non-finite point")
    return np.ascontiguousarray(a)


def select_goal(free: Any, robot: Any, target: Any, prev_heading: float | None = None, *, reachable: bool = False,
                diagonal: bool = True, corner_cutting: bool = False) -> tuple[int, int] | None:
    """The goal cell for a target at ``target`` (cell units; may lie outside the window).

    Inside the window: the target's cell, or the walkable cell nearest it.
    Outside: the border cell where the segment robot -> target leaves the
    window, or the nearest walkable border cell from there, alternating one
    cell each way. The walk starts toward the side whose first cell's bearing
    is closer to ``prev_heading`` (radians, this window's frame), else
    counter-clockwise. ``None`` when there is no walkable cell.

    With ``reachable``, a goal the robot cannot reach by A*'s moves
    (``diagonal``, ``corner_cutting`` as for [`astar()`][astar]) is replaced by the
    reachable cell nearest the target (one flood fill); ``None`` also when the
    robot's own cell is blocked.
    """
    grid = as_free_grid(free)
    r, c = as_cell(robot, "robot")
    tr, tc = _point(target, "target")
    prev = _prev(prev_heading)
    goal: tuple[int, int] | None
    if as_flag(reachable, "reachable"):
        goal = _core.select_reachable_goal(grid, r, c, tr, tc, prev, as_flag(diagonal, "diagonal"),
                                           as_flag(corner_cutting, "corner_cutting"))
    else:
        goal = _core.select_goal(grid, r, c, tr, tc, prev)
    return goal


def smooth(path: Any, free: Any = None) -> npt.NDArray[np.float64]:
    """Quadratic B-spline smoothing of a cell path (paper eq. 2).

    Returns an ``(m, 2)`` float64 array of points in cell units, from the
    path's start to its goal, at most one cell apart. With ``free``, a segment
    that would touch an obstacle cell keeps the raw polyline instead.
    """
    cells = as_cells(path, "path")
    if len(cells) == 0:
        raise ValueError("path: the path is empty")
    grid = None if free is None else as_free_grid(free)
    points: npt.NDArray[np.float64] = _core.smooth(cells, grid)
    return points


def string_pull(path: Any, free: Any, clearance: float = 1.0) -> npt.NDArray[np.float64]:
    """String pulling with clearance (ALGORITHM.md §12): the pulled vertices of a cell path.

    Keeps the start, the goal and a cell of ``path`` only where the straight
    segment from the last kept vertex to the next cell would pass closer than
    ``clearance`` cells to an obstacle cell's square; where the grid path
    itself is closer (a one-cell gap), the pulled path may come as close as it,
    not closer. Returns an ``(k, 2)`` float64 array of cell centres (cell units).
    """
    grid = as_free_grid(free)
    cells = as_cells(path, "path")
    if len(cells) == 0:
        raise ValueError("path: the path is empty")
    c = as_real(clearance, "clearance", nonnegative=True)
    vertices: npt.NDArray[np.float64] = _core.string_pull(grid, cells, c)
    return vertices


def smooth_vertices(vertices: Any, free: Any = None, clearance: float = 1.0) -> npt.NDArray[np.float64]:
    """Eq. 2 over given control vertices (e.g. [`string_pull()`][string_pull]'s), clamped ends.

    With ``free``, a segment keeps its control polyline unless the curve keeps
    the clearance of the two legs it rounds (capped at ``clearance`` cells).
    Returns ``(m, 2)`` float64 points at most one cell apart.
    """
    pts = _points(vertices, "vertices")
    grid = None if free is None else as_free_grid(free)
    c = as_real(clearance, "clearance", nonnegative=True)
    points: npt.NDArray[np.float64] = _core.smooth_vertices(pts, grid, c)
    return points


def shape_path(path: Any, free: Any, path_mode: str = "pulled",
               clearance: float = 1.0) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]:
    """``(vertices, smoothed)`` of a cell path, exactly as the planners make them for ``path_mode``.

    "pulled": [`string_pull()`][string_pull] then [`smooth_vertices()`][smooth_vertices]; "grid": the
    path's inflection points and [`smooth()`][smooth] (``free`` may then be None).
    """
    mode = _path_mode(path_mode)
    cells = as_cells(path, "path")
    if len(cells) == 0:
        raise ValueError("path: the path is empty")
    if free is None and mode == 0:
        raise ValueError("free: string pulling (path_mode='pulled') needs the grid")
    grid = None if free is None else as_free_grid(free)
    c = as_real(clearance, "clearance", nonnegative=True)
    vertices, smoothed = _core.shape_path(cells, grid, mode, c)
    return vertices, smoothed


def los_point(points: Any, origin: Any, lookahead: float) -> tuple[float, float]:
    """The first point of ``points`` at distance ``lookahead`` (cells) from ``origin``.

    Interpolated on the segment that crosses the circle; a path that never
    leaves the circle gives its last point.
    """
    pts = _points(points, "points")
    orow, ocol = _point(origin, "origin")
    la = as_real(lookahead, "lookahead", positive=True)
    row, col = _core.los_point(pts, orow, ocol, la)
    return float(row), float(col)


def los_heading(points: Any, origin: Any, lookahead: float) -> float:
    """The desired heading gamma (eq. 7): from ``origin`` toward [`los_point()`][los_point]."""
    row, col = los_point(points, origin, lookahead)
    orow, ocol = _point(origin, "origin")
    return math.atan2(row - orow, col - ocol)


def connection_candidates(skeleton: Any, robot: Any, lookahead: float) -> npt.NDArray[np.int32]:
    """Skeleton cells on the lookahead circle, one per 8-connected run (ALGORITHM.md §8.2).

    Returns an ``(n, 2)`` int32 array, sorted by heading from the robot.
    """
    grid = as_free_grid(skeleton, "skeleton")
    r, c = as_cell(robot, "robot")
    la = as_real(lookahead, "lookahead", positive=True)
    cells: npt.NDArray[np.int32] = _core.connection_candidates(grid, r, c, la)
    return cells


@dataclass(frozen=True)
class Plan:
    """One planning cycle's result (enough to draw paper Figs. 5, 12, 17 and 22).

    Attributes
    ----------
    path : (k, 2) int32 or None
        The 8-connected cells from start to goal (None when there is no path,
        or for VFH).
    vertices : (k, 2) float64 or None
        The control polygon of ``smoothed`` in cell units: the pulled polyline
        (``path_mode="pulled"``) or the grid path's inflection points ("grid").
    smoothed : (m, 2) float64 or None
        The smoothed path in cell units, the one the robot follows and the
        heading is taken on.
    heading : float or None
        The desired heading: LOS heading of ``smoothed`` (VFH: its sector).
    astar_heading : float or None
        LOS heading of the plain A* path, for comparison.
    branch : str
        "astar", "connection", "fallback" or "no_path" ("vfh" for VFH).
    connection_point : (row, col) or None
        The chosen connection point on the "connection" branch.
    candidates : (n, 2) int32
        Connection candidates when AT* thinned the window (else empty).
    skeleton : bool array or None
        The improved-thinning skeleton when AT* thinned the window.
    astar_path : (k, 2) int32 or None
        The plain A* path (equal to ``path`` unless the branch is "connection").
    timings : dict
        Microseconds per stage: astar, smoothing, thinning, candidates,
        connection, total.
    """

    path: npt.NDArray[np.int32] | None
    smoothed: npt.NDArray[np.float64] | None
    heading: float | None
    astar_heading: float | None
    branch: str
    connection_point: tuple[int, int] | None = None
    candidates: npt.NDArray[np.int32] = field(default_factory=lambda: np.zeros((0, 2), dtype=np.int32))
    skeleton: npt.NDArray[np.bool_] | None = None
    astar_path: npt.NDArray[np.int32] | None = None
    timings: dict[str, float] = field(default_factory=dict)
    histogram: npt.NDArray[np.float64] | None = None
    vertices: npt.NDArray[np.float64] | None = None

    @property
    def found(self) -> bool:
        """True unless the branch is "no_path"."""
        return self.branch != "no_path"


def _prev(prev_heading: Any) -> float | None:
    return None if prev_heading is None else as_real(prev_heading, "prev_heading")


class _Replanning:
    """Shared by the A* and AT* planners: one C++ planner keeps the workspaces."""

    __slots__ = ("_impl", "_options")

    def __init__(self, *, thinning: bool, lookahead: float, heading_threshold: float, diagonal: bool,
                 corner_cutting: bool, path_mode: str, clearance: float, candidate_radii: Any = None,
                 commitment: bool = False) -> None:
        la = as_real(lookahead, "lookahead", positive=True)
        th = as_real(heading_threshold, "heading_threshold", nonnegative=True)
        mode = _path_mode(path_mode)
        self._options: dict[str, Any] = {
            "lookahead": la,
            "heading_threshold": th,
            "diagonal": as_flag(diagonal, "diagonal"),
            "corner_cutting": as_flag(corner_cutting, "corner_cutting"),
            "path_mode": path_mode,
            "clearance": as_real(clearance, "clearance", nonnegative=True),
        }
        radii: list[float] = []
        if candidate_radii is not None:
            if isinstance(candidate_radii, (str, bytes)) or not hasattr(candidate_radii, "__iter__"):
                raise TypeError(f"candidate_radii: expected a sequence of radii in cells, got {candidate_radii!r}")
            radii = [as_real(r, "candidate_radii", positive=True) for r in candidate_radii]
            if not radii:
                raise ValueError("candidate_radii: expected at least one radius (None: the lookahead circle)")
        if thinning:
            self._options["candidate_radii"] = tuple(radii) if radii else None
            self._options["commitment"] = as_flag(commitment, "commitment")
        self._impl = _core.Replanner(la, th, thinning, self._options["diagonal"], self._options["corner_cutting"],
                                     mode, self._options["clearance"], radii, bool(self._options.get("commitment")))

    def reset(self) -> None:
        """Forget what carries between cycles (AT*'s committed side): a new run."""
        self._impl.reset()

    def plan(self, free: Any, start: Any, goal: Any, prev_heading: float | None = None, *,
             cost: Any = None) -> Plan:
        """Plan from ``start`` to ``goal`` on the window ``free``.

        ``prev_heading`` is the heading accepted in the previous cycle, already
        turned into this window's frame (None on the first cycle). ``cost``:
        per-cell cost multipliers (finite, >= 1, the shape of ``free``) for
        every A* search of the plan, as for [`astar()`][astar] (None: none).
        """
        grid = as_free_grid(free)
        sr, sc = as_cell(start, "start")
        gr, gc = as_cell(goal, "goal")
        costs = None if cost is None else as_cost(cost, grid.shape)
        out = self._impl.plan(grid, sr, sc, gr, gc, _prev(prev_heading), costs)
        return Plan(
            path=out["path"],
            vertices=out["vertices"],
            smoothed=out["smoothed"],
            heading=out["heading"],
            astar_heading=out["astar_heading"],
            branch=BRANCHES[out["branch"]],
            connection_point=out["connection_point"],
            candidates=out["candidates"],
            skeleton=out["skeleton"],
            astar_path=out["astar_path"],
            timings=out["timings"],
        )

    def __repr__(self) -> str:
        opts = ", ".join(f"{k}={v!r}" for k, v in self._options.items())
        return f"{type(self).__name__}({opts})"


class AStarPlanner(_Replanning):
    """Plain A* re-planning, the paper's baseline: every cycle takes the A* path.

    ``path_mode="pulled"`` (default) takes the heading on the string-pulled
    path (``clearance`` cells from obstacle cells, see [`string_pull()`][string_pull]);
    ``"grid"`` on the paper's B-spline over the grid path's inflection points.
    """

    __slots__ = ()

    def __init__(self, *, lookahead: float = 4.0, diagonal: bool = True, corner_cutting: bool = False,
                 path_mode: str = "pulled", clearance: float = 1.0) -> None:
        super().__init__(thinning=False, lookahead=lookahead, heading_threshold=0.0, diagonal=diagonal,
                         corner_cutting=corner_cutting, path_mode=path_mode, clearance=clearance)


class ATStarPlanner(_Replanning):
    """AT*: A* re-planning under a heading constraint (ALGORITHM.md §6 and §8).

    The A* path is accepted when its LOS heading is within
    ``heading_threshold`` (radians) of ``prev_heading``; otherwise the window
    is thinned with start and goal kept and the path goes through the
    reachable connection candidate closest to ``prev_heading`` (closer than
    the A* path's heading). No such candidate: the A* path ("fallback").
    ``path_mode`` and ``clearance`` as for [`AStarPlanner`][AStarPlanner]; a connection
    path is pulled in two legs that meet at the connection point.

    ``candidate_radii`` (cells): take candidates on these circles, all ranked
    together (None: the paper's one circle of radius ``lookahead``).
    ``commitment``: after a connection, prefer candidates on the same side of
    the robot -> goal line until the plain A* heading agrees again.
    """

    __slots__ = ()

    def __init__(self, *, heading_threshold: float = math.radians(30), lookahead: float = 4.0, diagonal: bool = True,
                 corner_cutting: bool = False, path_mode: str = "pulled", clearance: float = 1.0,
                 candidate_radii: Any = None, commitment: bool = False) -> None:
        super().__init__(thinning=True, lookahead=lookahead, heading_threshold=heading_threshold, diagonal=diagonal,
                         corner_cutting=corner_cutting, path_mode=path_mode, clearance=clearance,
                         candidate_radii=candidate_radii, commitment=commitment)

    @property
    def heading_threshold(self) -> float:
        """The heading change (radians) above which AT* re-plans through a connection point."""
        threshold: float = self._options["heading_threshold"]
        return threshold


class VFHPlanner:
    """Vector Field Histogram (ALGORITHM.md §9) with VFH+'s valley choice: a heading, no path.

    Obstacle cells within ``d_max`` cells vote ``d_max - d`` into sectors of
    ``sector_deg`` degrees; the histogram is smoothed over ``smoothing``
    sectors each side; sectors below ``threshold`` are free. Only free sectors
    within ``fov_deg`` of straight ahead are candidates (behind the robot the
    window reads free because the laser cannot see there), and the heading is
    the candidate minimising ``target_weight x |c - goal direction| +
    prev_weight x |c - prev_heading|`` (VFH+, Ulrich & Borenstein 1998: the
    last valley is kept unless another is clearly better; ``prev_weight=0`` is
    the plain nearest-to-goal rule).
    """

    __slots__ = ("d_max", "fov_deg", "prev_weight", "sector_deg", "smoothing", "target_weight", "threshold")

    def __init__(self, *, d_max: float = 20.0, sector_deg: float = 10.0, threshold: float = 5.0,
                 smoothing: int = 2, fov_deg: float = 180.0, target_weight: float = 5.0,
                 prev_weight: float = 2.0) -> None:
        self.d_max = as_real(d_max, "d_max", positive=True)
        self.sector_deg = as_real(sector_deg, "sector_deg", positive=True)
        n = 360.0 / self.sector_deg
        if abs(n - round(n)) > 1e-9:
            raise ValueError(f"sector_deg: {self.sector_deg} must divide 360 into a whole number of sectors")
        self.threshold = as_real(threshold, "threshold", nonnegative=True)
        if isinstance(smoothing, (bool, np.bool_)) or not isinstance(smoothing, (int, np.integer)):
            raise TypeError(f"smoothing: expected an integer number of sectors, got {smoothing!r}")
        if not 0 <= int(smoothing) <= 17:
            raise ValueError(f"smoothing: {smoothing} must be 0..17 sectors")
        self.smoothing = int(smoothing)
        self.fov_deg = as_real(fov_deg, "fov_deg", positive=True)
        if self.fov_deg > 360:
            raise ValueError(f"fov_deg: {self.fov_deg} must be at most 360 degrees")
        self.target_weight = as_real(target_weight, "target_weight", nonnegative=True)
        self.prev_weight = as_real(prev_weight, "prev_weight", nonnegative=True)

    def plan(self, free: Any, start: Any, goal: Any, prev_heading: float | None = None) -> Plan:
        """Heading from ``start`` toward ``goal``, kept near ``prev_heading`` (this window's frame)."""
        grid = as_free_grid(free)
        sr, sc = as_cell(start, "start")
        gr, gc = as_cell(goal, "goal")
        heading, hist = _core.vfh(grid, sr, sc, float(gr), float(gc), self.d_max, self.sector_deg, self.threshold,
                                  self.smoothing, self.fov_deg, self.target_weight, self.prev_weight,
                                  _prev(prev_heading))
        return Plan(path=None, smoothed=None, heading=heading, astar_heading=None,
                    branch="vfh" if heading is not None else "no_path", histogram=hist)

    def __repr__(self) -> str:
        return (f"VFHPlanner(d_max={self.d_max}, sector_deg={self.sector_deg}, threshold={self.threshold}, "
                f"smoothing={self.smoothing}, fov_deg={self.fov_deg}, target_weight={self.target_weight}, "
                f"prev_weight={self.prev_weight})")
