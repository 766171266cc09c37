"""Frames and conversions (ALGORITHM.md §1): the one Python module where world
metres, the robot frame, window cells and headings meet.

- World: ``(x, y)`` metres, headings counter-clockwise from +x, ``(-pi, pi]``.
- Robot frame (ROS REP-103): ``x`` forward, ``y`` left, origin at the robot.
- Window: ``N x N`` cells of size ``c``, in the robot frame. The robot stands
  at the centre of its cell ``(N // 2, 0)``, the middle of the rear edge, so
  cell ``(row, col)``'s centre is ``x = col c``, ``y = (row - N // 2) c``, and
  the window spans ``x`` from ``-c/2`` to ``W - c/2``. Points in cell units
  ``(row, col)`` extend that to fractions of cells. Window headings are
  ``atan2(d_row, d_col)``: the same angles as robot-frame headings, 0 straight
  ahead.
- Motion: the unicycle's exact arc, [`arc_pose()`][arc_pose], the one formula the follower,
  the simulator and the contacts move by (the C++ safety core's ``arc_pose`` is the same).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
import numpy.typing as npt

__all__ = ["STRAIGHT_OMEGA", "Window", "arc_pose", "robot_to_world", "world_to_robot", "wrap"]

Array = npt.NDArray[np.float64]


def wrap(angle: float | Array) -> float | Array:
    """Angle(s) wrapped to (-pi, pi]."""
    if type(angle) is float:  # a plain float: the same arithmetic without numpy (Python's % is numpy's mod)
        v = (angle + math.pi) % (2 * math.pi) - math.pi
        return math.pi if v == -math.pi else v
    w = np.mod(np.asarray(angle, dtype=float) + np.pi, 2 * np.pi) - np.pi
    w = np.where(w == -np.pi, np.pi, w)
    return float(w) if np.ndim(w) == 0 else w


#: Below this turn rate (rad/s, in magnitude) an arc is driven as the straight line it tends to
#: (the C++ core's ``kStraightOmega``, ``cpp/src/safety.cpp``).
STRAIGHT_OMEGA = 1e-9


def arc_pose(v: float, omega: float, t: float | Array,
             start: tuple[float, float, float] = (0.0, 0.0, 0.0)) -> tuple[Any, Any, Any]:
    """Where a unicycle driving ``v`` (m/s), ``omega`` (rad/s) from ``start`` (x, y, theta) is after
    ``t`` s: the exact arc

        x = x0 + v / omega (sin(theta0 + omega t) - sin theta0)
        y = y0 - v / omega (cos(theta0 + omega t) - cos theta0)
        theta = theta0 + omega t   (not wrapped)

    and, for ``|omega| <=`` [`STRAIGHT_OMEGA`][STRAIGHT_OMEGA], its limit omega -> 0, the straight
    line ``x0 + v t cos theta0``, ``y0 + v t sin theta0``. From the origin (the default ``start``)
    this is the robot's motion in its own frame, ``v / omega sin(omega t)``,
    ``v / omega (1 - cos(omega t))``, as the C++ core's one arc (``cpp/include/atstar/arc.hpp``,
    ``atstar._core.arc_pose``) computes it, bit for bit.

    ``t`` a number: floats (``math``, the same libm as the C++ core); an array of times: arrays
    of its shape (numpy). Returns (x, y, theta).
    """
    x0, y0, theta0 = start
    if isinstance(t, (int, float)):
        if abs(omega) > STRAIGHT_OMEGA:
            r = v / omega
            th = theta0 + omega * t
            return x0 + r * (math.sin(th) - math.sin(theta0)), y0 - r * (math.cos(th) - math.cos(theta0)), th
        return x0 + v * t * math.cos(theta0), y0 + v * t * math.sin(theta0), theta0 + omega * t
    times = np.asarray(t, dtype=float)
    if abs(omega) > STRAIGHT_OMEGA:
        r = v / omega
        th = theta0 + omega * times
        return x0 + r * (np.sin(th) - math.sin(theta0)), y0 - r * (np.cos(th) - math.cos(theta0)), th
    return x0 + v * times * math.cos(theta0), y0 + v * times * math.sin(theta0), theta0 + omega * times


def world_to_robot(points: npt.ArrayLike, pose: tuple[float, float, float]) -> Array:
    """World points (..., 2) into the robot frame of ``pose = (x, y, theta)``."""
    p = np.asarray(points, dtype=float) - (pose[0], pose[1])
    c, s = math.cos(pose[2]), math.sin(pose[2])
    return np.stack([c * p[..., 0] + s * p[..., 1], -s * p[..., 0] + c * p[..., 1]], axis=-1)


def robot_to_world(points: npt.ArrayLike, pose: tuple[float, float, float]) -> Array:
    """Robot-frame points (..., 2) into the world frame."""
    p = np.asarray(points, dtype=float)
    c, s = math.cos(pose[2]), math.sin(pose[2])
    return np.stack([pose[0] + c * p[..., 0] - s * p[..., 1], pose[1] + s * p[..., 0] + c * p[..., 1]], axis=-1)


@dataclass(frozen=True)
class Window:
    """The rolling window's geometry: ``cells`` a side, ``cell`` metres each."""

    cells: int = 50
    cell: float = 0.10

    def __post_init__(self) -> None:
        if not isinstance(self.cells, (int, np.integer)) or self.cells < 3:
            raise ValueError(f"cells: expected an integer >= 3, got {self.cells!r}")
        if not (math.isfinite(self.cell) and self.cell > 0):
            raise ValueError(f"cell: expected a size in metres > 0, got {self.cell!r}")

    @property
    def robot_cell(self) -> tuple[int, int]:
        """The robot's cell: the middle of the rear edge."""
        return (self.cells // 2, 0)

    @property
    def size(self) -> float:
        """Side length in metres."""
        return self.cells * self.cell

    def to_xy(self, points: npt.ArrayLike) -> Array:
        """Cell-unit points (..., 2) as (row, col) -> robot-frame metres (x, y)."""
        p = np.asarray(points, dtype=float)
        x = p[..., 1] * self.cell
        y = (p[..., 0] - self.cells // 2) * self.cell
        return np.stack([x, y], axis=-1)

    def to_cells(self, xy: npt.ArrayLike) -> Array:
        """Robot-frame metres (..., 2) -> cell-unit points (row, col)."""
        p = np.asarray(xy, dtype=float)
        col = p[..., 0] / self.cell
        row = p[..., 1] / self.cell + self.cells // 2
        return np.stack([row, col], axis=-1)
