"""Argument conversion and checking: the one place where user input becomes
what the compiled core accepts.

Every public function calls these helpers, so every bad input gets the same
clear exception naming the argument: ``ValueError`` for a bad value or shape,
``TypeError`` for a bad type, ``IndexError`` for a cell outside the grid.
"""

from __future__ import annotations

import math
import operator
from typing import Any

import numpy as np
import numpy.typing as npt

_INT32_MIN = -(2**31)
_INT32_MAX = 2**31 - 1
_MAX_CELLS = 2**31 - 1


def as_free_grid(free: Any, name: str = "free") -> npt.NDArray[Any]:
    """Return ``free`` as a 2-D C-contiguous bool or uint8 array (nonzero = walkable).

    C-contiguous bool and uint8 arrays are returned as they are (no copy);
    other numeric arrays become ``free != 0``.
    """
    if (
        type(free) is np.ndarray
        and free.ndim == 2
        and free.dtype.char in "?B"
        and free.flags.c_contiguous
        and free.size
    ):
        return free
    return _convert_free(free, name)


def _convert_free(free: Any, name: str) -> npt.NDArray[Any]:
    try:
        a = np.asarray(free)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"{name}: cannot read {type(free).__name__} as a 2-D grid: {exc}") from None
    if a.ndim != 2:
        raise ValueError(f"{name}: expected a 2-D grid (rows, cols), got an array of shape {a.shape}")
    if a.size > _MAX_CELLS:
        raise ValueError(
            f"{name}: grid of shape {a.shape} has {a.size} cells, more than the 2^31 - 1 atstar indexes; "
            "split the map or lower its resolution"
        )
    if a.size == 0:
        raise ValueError(f"{name}: grid is empty (shape {a.shape}); it needs at least one row and one column")
    kind = a.dtype.kind
    if kind in "bu" and a.dtype.itemsize == 1:
        return np.ascontiguousarray(a)
    if kind in "iu":
        return np.ascontiguousarray(a != 0)
    if kind == "f":
        bad = ~np.isfinite(a)
        if bad.any():
            row, col = np.argwhere(bad)[0]
            raise ValueError(
                f"{name}: value {a[row, col]} at cell ({row}, {col}) is not finite; "
                "walkable flags must be finite numbers (nonzero = walkable)"
            )
        return np.ascontiguousarray(a != 0)
    raise TypeError(
        f"{name}: dtype {a.dtype} is not supported; pass walkable flags as a bool, integer or float array"
    )


def as_cell(cell: Any, name: str) -> tuple[int, int]:
    """Return ``cell`` as a ``(row, col)`` pair of Python ints.

    Bounds are checked by the core against the grid (``IndexError``).
    """
    if type(cell) is tuple and len(cell) == 2:
        row, col = cell
        if (
            type(row) is int
            and type(col) is int
            and _INT32_MIN <= row <= _INT32_MAX
            and _INT32_MIN <= col <= _INT32_MAX
        ):
            return row, col
    return _convert_cell(cell, name)


def _convert_cell(cell: Any, name: str) -> tuple[int, int]:
    if isinstance(cell, (str, bytes)) or not hasattr(cell, "__len__"):
        raise TypeError(f"{name}: expected a (row, col) pair of integers, got {cell!r}")
    values = list(cell)
    if len(values) != 2:
        raise ValueError(f"{name}: expected a (row, col) pair, got {len(values)} values: {cell!r}")
    out = []
    for v in values:
        if isinstance(v, (bool, np.bool_)):
            raise TypeError(f"{name}: coordinates must be integers, got the bool {v!r}")
        try:
            out.append(operator.index(v))
        except TypeError:
            raise TypeError(
                f"{name}: coordinates must be integers (cell indices), got {v!r} of type {type(v).__name__}"
            ) from None
    row, col = out
    if not (_INT32_MIN <= row <= _INT32_MAX and _INT32_MIN <= col <= _INT32_MAX):
        raise IndexError(f"{name} ({row}, {col}) is outside the grid")
    return row, col


def as_cost(cost: Any, shape: tuple[int, ...], name: str = "cost") -> npt.NDArray[np.float64]:
    """Return ``cost`` as a C-contiguous float64 array of ``shape``.

    Values (finite, >= 1) are checked by the core, which names the first bad cell.
    """
    try:
        a = np.asarray(cost)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"{name}: cannot read {type(cost).__name__} as a 2-D grid: {exc}") from None
    if a.dtype.kind not in "biuf":
        raise TypeError(f"{name}: dtype {a.dtype} is not supported; pass a real-valued array of multipliers >= 1")
    if a.shape != shape:
        raise ValueError(f"{name}: shape {a.shape} differs from the shape of free, {shape}")
    return np.ascontiguousarray(a, dtype=np.float64)


def as_flag(value: Any, name: str) -> bool:
    """Return ``value`` as a bool; only bools (Python or numpy) are accepted."""
    if value is True or value is False:
        return value
    if isinstance(value, np.bool_):
        return bool(value)
    raise TypeError(f"{name}: expected True or False, got {value!r}")


def as_cells(path: Any, name: str = "path") -> npt.NDArray[np.int32]:
    """Return ``path`` (a sequence of (row, col) cells) as a C-contiguous ``(k, 2)`` int32 array."""
    try:
        a = np.asarray(path)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"{name}: cannot read {type(path).__name__} as (k, 2) cells: {exc}") from None
    if a.dtype.kind == "O":
        raise TypeError(f"{name}: expected a (k, 2) array of integer (row, col) cells, got {type(path).__name__}")
    if a.size == 0:
        return np.zeros((0, 2), dtype=np.int32)
    if a.ndim != 2 or a.shape[1] != 2:
        raise ValueError(f"{name}: expected an array of shape (k, 2) of (row, col) cells, got shape {a.shape}")
    if a.dtype.kind not in "iu":
        raise TypeError(f"{name}: cells must be integers, got dtype {a.dtype}")
    if a.min() < _INT32_MIN or a.max() > _INT32_MAX:
        raise ValueError(f"{name}: cell indices must fit in 32 bits")
    return np.ascontiguousarray(a, dtype=np.int32)


def as_real(value: Any, name: str, *, positive: bool = False, nonnegative: bool = False) -> float:
    """Return a finite real ``value`` as a float (optionally > 0 or >= 0)."""
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (int, float, np.integer, np.floating)):
        raise TypeError(f"{name}: expected a real number, got {value!r}")
    v = float(value)
    if not math.isfinite(v):
        raise ValueError(f"{name}: {v} is not finite")
    if positive and v <= 0:
        raise ValueError(f"{name}: {v} must be > 0")
    if nonnegative and v < 0:
        raise ValueError(f"{name}: {v} must be >= 0")
    return v


_COUNT_WORDS = {2: "two", 3: "three"}


def as_reals(value: Any, name: str, fields: str, unit: str = "") -> tuple[float, ...]:
    """``value`` as a tuple of finite floats, one per name in ``fields`` ("dx, dy, dyaw").

    TypeError when it holds something that is not a number, ValueError for the wrong count or a
    non-finite value; both name the argument, the fields and ``unit`` (" in metres").
    """
    n = fields.count(",") + 1
    if type(value) is tuple and len(value) == n and all(type(v) is float and math.isfinite(v) for v in value):
        return value  # the common case: finite floats already
    try:
        t = tuple(float(v) for v in value)
    except (TypeError, ValueError):
        raise TypeError(f"{name}: expected ({fields}) numbers{unit}, got {value!r}") from None
    if len(t) != n or not all(math.isfinite(v) for v in t):
        raise ValueError(f"{name}: expected {_COUNT_WORDS.get(n, str(n))} finite numbers ({fields}){unit}, got {value!r}")
    return t
