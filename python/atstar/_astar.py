"""Grid A* (ALGORITHM.md section 3): the function form and the reusable class."""

from __future__ import annotations

from typing import Any

import numpy as np
import numpy.typing as npt

from . import _core
from ._convert import as_cell, as_cells, as_cost, as_flag, as_free_grid, as_real

__all__ = ["AStar", "PreparedGrid", "astar", "heading_astar", "inflate", "obstacle_distance", "path_length"]

Path = npt.NDArray[np.int32]


class PreparedGrid:
    """A static map copied and indexed once, for many fast exact A* queries.

    Pass it to [`astar()`][astar] or [`AStar.search()`][AStar.search] in place of ``free``. For
    the default search (8-connected, octile costs, no corner cutting) the
    index makes each query much faster and the result stays exactly optimal
    (the same cost as on the plain grid; where several optimal paths exist
    the one returned may differ):

    - a jump table (JPS+): every jump point search jump is one table read
      instead of a scan of the grid;
    - connected components: a query between two components returns None at
      once;
    - ``landmarks`` landmark cells placed farthest-first in the largest
      component, with their exact distances to every cell (differential
      heuristics, the "ALT" family). The search's heuristic becomes
      ``max(octile, |d(L, n) - d(L, goal)|)`` for the two landmarks that bound
      the query best: consistent, so optimal, and far tighter than octile
      around obstacles (many times fewer expansions on mazes and clutter).

    Other searches (4-connected, corner cutting, a cost grid) run as usual on
    the prepared copy. The object is immutable: it may be shared by any number
    of [`AStar`][AStar] objects and threads. A changed map needs a new
    PreparedGrid; for a map that changes every cycle (the rolling window)
    pass the array itself.

    Building costs one Dijkstra search of the largest component per landmark,
    plus one (about 0.2 s for a 512 x 512 map with 8 landmarks; 20 ms with
    none; not interruptible). Memory: ``21 + 8 * landmarks`` bytes per cell
    (85 with the default 8); see [`nbytes`][nbytes]. It pickles as the map and
    its options (a process that unpickles it builds the index again).

    Parameters
    ----------
    free : array_like, shape (rows, cols)
        Walkable flags (nonzero / True is walkable); copied.
    landmarks : int
        Number of landmarks, 0..64 (default 8; 0 for the jump table and
        components only). Fewer are placed if the largest component is tiny.
    """

    __slots__ = ("_impl", "_shape", "_options")

    def __init__(self, free: Any, *, landmarks: int = 8, _jump_cap: int = 32767) -> None:
        grid = as_free_grid(free)
        if isinstance(landmarks, (bool, np.bool_)) or not isinstance(landmarks, (int, np.integer)):
            raise TypeError(f"landmarks: expected an integer, got {landmarks!r}")
        if not 0 <= landmarks <= 64:
            raise ValueError(f"landmarks: expected 0..64, got {landmarks}")
        self._impl = _core.PreparedGrid(grid, int(landmarks), int(_jump_cap))
        self._shape = (int(grid.shape[0]), int(grid.shape[1]))
        self._options = (int(landmarks), int(_jump_cap))

    def __reduce__(self) -> tuple[Any, ...]:
        # Pickled as the map and the options (worker processes rebuild the index).
        return (_rebuild_prepared, (self.free, *self._options))

    @property
    def shape(self) -> tuple[int, int]:
        """(rows, cols) of the map."""
        return self._shape

    @property
    def free(self) -> npt.NDArray[np.bool_]:
        """A copy of the prepared walkable flags."""
        return self._impl.free().view(np.bool_)  # the copy holds 0 / 1 bytes

    @property
    def landmarks(self) -> Path:
        """The landmark cells, ``(k, 2) int32`` ``(row, col)``."""
        return self._impl.landmarks

    @property
    def components(self) -> int:
        """Number of connected components of walkable cells (no corner cutting: 4-connected)."""
        return int(self._impl.components)

    def component(self, cell: Any) -> int:
        """Component label of ``cell`` (-1 for an obstacle); equal labels reach each other."""
        r, c = as_cell(cell, "cell")
        return int(self._impl.component(r, c))

    @property
    def nbytes(self) -> int:
        """Bytes held by the index."""
        return int(self._impl.memory_bytes)

    def __repr__(self) -> str:
        return (
            f"PreparedGrid(shape={self.shape}, landmarks={len(self.landmarks)}, components={self.components}, "
            f"nbytes={self.nbytes})"
        )


def _rebuild_prepared(free: Any, landmarks: int, jump_cap: int) -> PreparedGrid:
    return PreparedGrid(free, landmarks=landmarks, _jump_cap=jump_cap)


def astar(
    free: Any,
    start: Any,
    goal: Any,
    *,
    diagonal: bool = True,
    corner_cutting: bool = False,
    cost: Any = None,
    max_expansions: int | None = None,
) -> Path | None:
    """Shortest grid path from ``start`` to ``goal``.

    Parameters
    ----------
    free : array_like, shape (rows, cols), or PreparedGrid
        Walkable flags: nonzero / True is walkable. C-contiguous bool and uint8
        arrays are used in place (no copy). A [`PreparedGrid`][PreparedGrid] (a static
        map indexed once) makes repeated queries much faster.
    start, goal : (row, col)
        Integer cell indices.
    diagonal : bool
        8-connected (default; straight moves cost 1, diagonals sqrt(2)) or
        4-connected.
    corner_cutting : bool
        When False (default) a diagonal move needs both side cells walkable.
    cost : array_like, shape (rows, cols), optional
        Per-cell cost multipliers, finite and >= 1: a move costs its step
        length times the multiplier of the cell it enters.
    max_expansions : int, optional
        Give up (return None) after this many expansions; ``AStar.status``
        tells a limit from an unreachable goal.

    Returns
    -------
    ndarray of shape (k, 2), int32, or None
        The optimal path's cells ``(row, col)`` from start to goal inclusive,
        or None when the goal is unreachable (or the limit was reached).
        ``start == goal`` gives one cell. Ctrl-C interrupts a long search
        (``KeyboardInterrupt``) within milliseconds.

    Raises
    ------
    ValueError
        ``free`` is not a non-empty 2-D grid, start or goal is an obstacle, or
        ``cost`` has the wrong shape or a NaN, infinite or < 1 value.
    IndexError
        start or goal lies outside the grid.
    TypeError
        an argument has an unsupported type or dtype.
    """
    sr, sc = as_cell(start, "start")
    gr, gc = as_cell(goal, "goal")
    flags = (as_flag(diagonal, "diagonal"), as_flag(corner_cutting, "corner_cutting"))
    if isinstance(free, PreparedGrid):
        costs = None if cost is None else as_cost(cost, free.shape)
        path: Path | None = _core.astar_prepared(free._impl, sr, sc, gr, gc, *flags, costs, _limit(max_expansions))[0]
        return path
    grid = as_free_grid(free)
    costs = None if cost is None else as_cost(cost, grid.shape)
    path = _core.astar(grid, sr, sc, gr, gc, *flags, costs, _limit(max_expansions))[0]
    return path


def heading_astar(
    free: Any,
    start: Any,
    goal: Any,
    prev_heading: float | None = None,
    *,
    weight: float = 1.0,
    corner_cutting: bool = False,
    max_expansions: int | None = None,
) -> Path | None:
    """The least-cost 8-connected path when every change of direction costs ``weight`` cells per radian.

    An A* over (cell, direction) states: a path costs its octile length plus
    ``weight`` x the sum of its heading changes, between consecutive moves and
    the first move's against ``prev_heading`` (radians, the window's frame,
    ``atan2(d_row, d_col)``; None: the first move turns for free). This is the
    field's rotation / change penalty (robot-soccer path planners, Nav2's Smac
    planners). ``weight=0`` gives a shortest path; ties go the same way on every
    run. ``free``, ``start``, ``goal``, ``corner_cutting`` and
    ``max_expansions`` as for [`astar()`][astar] (no cost grid, no PreparedGrid).

    Returns the ``(k, 2)`` int32 cells from start to goal, or None.

    Raises
    ------
    ValueError
        as [`astar()`][astar]; also a negative or non-finite ``weight`` or ``prev_heading``.
    IndexError
        start or goal lies outside the grid.
    TypeError
        an argument has an unsupported type or dtype.
    """
    grid = as_free_grid(free)
    sr, sc = as_cell(start, "start")
    gr, gc = as_cell(goal, "goal")
    prev = None if prev_heading is None else as_real(prev_heading, "prev_heading")
    w = as_real(weight, "weight", nonnegative=True)
    path: Path | None = _core.heading_astar(grid, sr, sc, gr, gc, prev, w, as_flag(corner_cutting, "corner_cutting"),
                                            _limit(max_expansions))[0]
    return path


STATUSES = ("found", "unreachable", "limit", "interrupted")


def _limit(max_expansions: Any) -> int:
    if max_expansions is None:
        return 0
    if isinstance(max_expansions, (bool, np.bool_)) or not isinstance(max_expansions, (int, np.integer)):
        raise TypeError(f"max_expansions: expected an integer or None, got {max_expansions!r}")
    if max_expansions < 1:
        raise ValueError(f"max_expansions: expected >= 1 (or None for no limit), got {max_expansions}")
    return int(max_expansions)


class AStar:
    """A* with a workspace kept between queries.

    Repeated queries on grids of one size allocate nothing in C++ and clear
    nothing (nodes carry generation stamps), which is what a rolling window
    re-planned at 10 Hz wants. Statistics of the last query and totals are
    kept.

    One object must not be used from two threads at once (doing so raises
    ``RuntimeError``); create one per thread. The GIL is released while the
    search runs, so different objects search in parallel.

    Parameters
    ----------
    diagonal, corner_cutting
        As for [`astar()`][astar].
    jump_points : bool
        Use Jump Point Search where it applies (8-connected, no corner
        cutting, no cost grid). The cost is the same; False gives plain A*
        (useful to compare expansion counts).
    max_expansions : int, optional
        Stop a search after this many expansions (``status == "limit"``).

    Notes
    -----
    Memory: the workspace holds 16 bytes per grid cell for the nodes (8 more
    once a 4-connected search runs) and 1 byte per cell for the jump point
    search's event words and marks, taken zeroed from the OS so that only the
    pages a search touches become resident: a 20000 x 20000 grid needs 400 MB
    for the grid itself and up to 6.8 GB of address space for the workspace.
    """

    __slots__ = ("_impl",)

    def __init__(self, *, diagonal: bool = True, corner_cutting: bool = False, jump_points: bool = True,
                 max_expansions: int | None = None) -> None:
        self._impl = _core.AStar(
            as_flag(diagonal, "diagonal"), as_flag(corner_cutting, "corner_cutting"), as_flag(jump_points, "jump_points"),
            _limit(max_expansions),
        )

    def search(self, free: Any, start: Any, goal: Any, *, cost: Any = None) -> Path | None:
        """Shortest path from ``start`` to ``goal`` over an array or a [`PreparedGrid`][PreparedGrid]; see [`astar()`][astar]."""
        sr, sc = as_cell(start, "start")
        gr, gc = as_cell(goal, "goal")
        if isinstance(free, PreparedGrid):
            costs = None if cost is None else as_cost(cost, free.shape)
            path: Path | None = self._impl.search_prepared(free._impl, sr, sc, gr, gc, costs)[0]
            return path
        grid = as_free_grid(free)
        costs = None if cost is None else as_cost(cost, grid.shape)
        path = self._impl.search(grid, sr, sc, gr, gc, costs)[0]
        return path

    __call__ = search

    @property
    def diagonal(self) -> bool:
        """True when 8-connected."""
        return bool(self._impl.diagonal)

    @property
    def corner_cutting(self) -> bool:
        """True when diagonal moves may cut corners."""
        return bool(self._impl.corner_cutting)

    @property
    def jump_points(self) -> bool:
        """True when Jump Point Search is used where it applies."""
        return bool(self._impl.jump_points)

    @property
    def status(self) -> str | None:
        """Outcome of the last search: "found", "unreachable" or "limit" (None before any)."""
        return STATUSES[self._impl.last_status] if self.queries else None

    @property
    def max_expansions(self) -> int | None:
        """The expansion limit (None: no limit)."""
        return int(self._impl.max_expansions) or None

    @property
    def queries(self) -> int:
        """Number of searches run."""
        return int(self._impl.queries)

    @property
    def expansions(self) -> int:
        """Nodes expanded by the last search (jump points under JPS); 0 before any."""
        return int(self._impl.last_expansions)

    @property
    def total_expansions(self) -> int:
        """Expansions summed over all searches."""
        return int(self._impl.total_expansions)

    @property
    def cost(self) -> float | None:
        """Cost of the last path found, in cells; None if the last search found none."""
        return float(self._impl.last_cost) if self._impl.last_found else None

    def __repr__(self) -> str:
        return (
            f"AStar(diagonal={self.diagonal}, corner_cutting={self.corner_cutting}, "
            f"jump_points={self.jump_points}; queries={self.queries})"
        )


def path_length(path: Any) -> float:
    """Octile length of a cell path, in cells (straight step 1, diagonal sqrt(2)).

    Raises ``ValueError`` when two consecutive cells are not 8-adjacent.
    """
    return float(_core.path_length(as_cells(path)))


def inflate(free: Any, radius: float) -> npt.NDArray[np.bool_]:
    """Obstacles grown by an exact Euclidean ``radius`` in cells (a costmap's inflation).

    A walkable cell stays walkable only if its centre is farther than
    ``radius`` from every obstacle cell's centre. Cells outside the grid are
    not obstacles.
    """
    grid = as_free_grid(free)
    r = as_real(radius, "radius", nonnegative=True)
    out: npt.NDArray[np.bool_] = _core.inflate(grid, r)
    return out


def obstacle_distance(free: Any) -> npt.NDArray[np.float64]:
    """Euclidean distance in cells from every cell centre to the nearest obstacle cell (inf: none)."""
    grid = as_free_grid(free)
    out: npt.NDArray[np.float64] = _core.obstacle_distance(grid)
    return out
