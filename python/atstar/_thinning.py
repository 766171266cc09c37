"""Walkable-area thinning (ALGORITHM.md section 7): Zhang-Suen and the paper's
improved variant that keeps chosen cells (robot, goal) on the skeleton."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
import numpy.typing as npt

from . import _core
from ._convert import as_cells, as_free_grid

__all__ = ["Thinning", "keep_modification", "thin", "zhang_suen_table"]

BoolGrid = npt.NDArray[np.bool_]

_BORDERS = ("obstacle", "fixed")
_METHODS = ("auto", "contour", "bitwise", "full-scan")
_FIXED = {"obstacle": False, "fixed": True}
_METHOD_CODES = {name: code for code, name in enumerate(_METHODS)}


def _options(border: str, method: str) -> tuple[bool, int]:
    fixed = _FIXED.get(border) if type(border) is str else None
    if fixed is None:
        raise ValueError(f"border: expected one of {_BORDERS}, got {border!r}")
    how = _METHOD_CODES.get(method) if type(method) is str else None
    if how is None:
        raise ValueError(f"method: expected one of {_METHODS}, got {method!r}")
    return fixed, how


def _keep(keep: Any) -> npt.NDArray[np.int32] | Sequence[tuple[int, int]] | None:
    if keep is None:
        return None
    if type(keep) is list or type(keep) is tuple:
        # A few (row, col) tuples of ints (robot, goal) go to the core as they
        # are: it reads them directly, faster than an array conversion.
        for cell in keep:
            if not (type(cell) is tuple and len(cell) == 2 and type(cell[0]) is int and type(cell[1]) is int):
                break
        else:
            return keep if keep else None
    cells = as_cells(keep, "keep")
    return cells if len(cells) else None


def thin(free: Any, keep: Any = None, *, border: str = "obstacle", method: str = "auto") -> BoolGrid:
    """Zhang-Suen skeleton of the walkable area.

    Parameters
    ----------
    free : array_like, shape (rows, cols)
        Walkable flags (nonzero / True = walkable, the foreground).
    keep : sequence of (row, col), optional
        Cells to keep on the skeleton (the paper's improved thinning, eqs.
        15-18): each is modified as a corner, edge or inner cell (see
        [`keep_modification()`][keep_modification]) and the protected cells are never deleted.
    border : {"obstacle", "fixed"}
        "obstacle" (default): cells outside the grid are obstacles, which is
        ``cv2.ximgproc.thinning`` on the grid padded with one obstacle cell,
        cropped back. "fixed": OpenCV's own convention on the unpadded image,
        where the outermost rows and columns are never deleted.
    method : {"auto", "contour", "bitwise", "full-scan"}
        How cells are visited; every method gives the same skeleton.
        "bitwise" decides 64 cells at once on bit planes, skipping rows
        whose neighbourhood did not change; "contour" queues only the cells
        that can change and decides each by a lookup table, which is faster
        on thick open areas (one layer of cells goes each sub-iteration, so
        most of a word's 64 lanes are idle there); "auto" (default) runs
        "bitwise" and hands the grid over to "contour" when an estimate of
        the work left says the queue is cheaper (see ``Thinning.method_used``);
        "full-scan" is the slow reference definition.

    Returns
    -------
    ndarray of bool, shape (rows, cols)
        True on skeleton cells.
    """
    fixed, how = _options(border, method)
    grid = as_free_grid(free)
    skeleton: BoolGrid = _core.thin(grid, _keep(keep), fixed, how)
    return skeleton


def keep_modification(free: Any, keep: Any) -> tuple[BoolGrid, BoolGrid]:
    """The improved thinning's modification step, on its own (paper eqs. 15-18).

    For every kept cell, it and its 8 neighbours become walkable (eq. 15);
    then a corner cell's diagonal neighbour (eq. 16), an edge cell's inward
    perpendicular neighbour (eq. 17) or an inner cell itself (eq. 18) becomes
    an obstacle, never on a cell another kept cell needs protected.

    Returns
    -------
    (walkable, protected) : two bool arrays of the grid's shape
        The modified walkable area, and the cells that thinning will keep: a
        corner or edge cell itself, an inner cell's 8 neighbours.
    """
    grid = as_free_grid(free)
    cells = _keep(keep)
    walkable, protected = _core.modify_for_keep(grid, cells)
    return walkable, protected


class Thinning:
    """Thinning with a workspace kept between calls, and statistics.

    One object must not be used from two threads at once (that raises
    ``RuntimeError``); the GIL is released while it runs.
    """

    __slots__ = ("_impl", "_method")

    def __init__(self) -> None:
        self._impl = _core.Thinning()
        self._method: int | None = None

    def thin(self, free: Any, keep: Any = None, *, border: str = "obstacle", method: str = "auto") -> BoolGrid:
        """See [`thin()`][thin]."""
        self._method = None
        fixed, how = _options(border, method)
        skeleton: BoolGrid = self._impl.thin(as_free_grid(free), _keep(keep), fixed, how)
        self._method = how
        return skeleton

    __call__ = thin

    @property
    def sub_iterations(self) -> int:
        """Sub-iterations run by the last call (the last one deleted nothing)."""
        return int(self._impl.sub_iterations)

    @property
    def evaluations(self) -> int:
        """Cell evaluations made by the last call: lookup-table tests, and 64
        for each 64-bit word the bitwise method evaluated."""
        return int(self._impl.evaluations)

    @property
    def method_used(self) -> str | None:
        """The method(s) the last call ran: "bitwise", "contour", "full-scan",
        or "bitwise+contour" when ``method="auto"`` handed the grid over to
        the contour queue (thick open areas) after [`hand_over`][hand_over]
        sub-iterations; None before the first successful call."""
        if self._method is None:
            return None
        if self._impl.hand_over:
            return "bitwise+contour"
        return "bitwise" if self._method == 0 else _METHODS[self._method]

    @property
    def hand_over(self) -> int:
        """Sub-iterations run bitwise before ``method="auto"`` handed the grid
        over to the contour queue in the last call; 0 when it did not."""
        return int(self._impl.hand_over)


def zhang_suen_table(sub: int) -> npt.NDArray[np.uint8]:
    """The 256-entry deletion table of sub-iteration ``sub`` (0 or 1).

    Entry ``code`` is 1 when a walkable cell whose neighbours P2..P9 (N, NE, E,
    SE, S, SW, W, NW) are bits 0..7 of ``code`` is deleted.
    """
    if sub not in (0, 1):
        raise ValueError(f"sub: expected 0 or 1, got {sub!r}")
    table: npt.NDArray[np.uint8] = _core.zhang_suen_table(sub)
    return table
