"""Perception (ALGORITHM.md §1, §11): the rolling window from a laser scan,
with the person's returns cleared and a short memory of obstacles the laser
no longer sees."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from .. import _core
from .config import FollowerConfig
from .scan import Scan
from .tracker import Estimate

__all__ = ["Perception", "WindowView"]

Array = npt.NDArray[np.float64]

_NO_POINTS = np.zeros(0, dtype=np.int64)


@dataclass(frozen=True)
class WindowView:
    """One cycle's window (True = walkable) and what it was made from."""

    free: npt.NDArray[np.bool_]
    points: Array  # the obstacle points rasterised (robot frame, m): this scan's and remembered ones
    nearest: float  # distance (m) from the robot's centre to the nearest of them


class Perception:
    """Builds the window in the robot frame, the robot at the centre of cell (N // 2, 0).

    ``carry(dx, dy, dyaw)`` moves the remembered points into the robot's new
    frame (its motion since the last step, in the previous frame);
    ``build(scans, points, person)`` rasterises this step's points (every
    laser's) and the remembered points that no laser sees now (outside every
    scan's field of view from its mount, seen within ``memory`` seconds) with
    the inflation rules of [`rasterize()`][rasterize], after removing the person's
    returns, and remembers these points. ``scans`` is one scan or the list of
    them in the order of ``config.mounts``.
    ``old_points(age)`` gives where obstacles were ``age`` seconds ago (for
    the tracker's static test). The memory, the person's clearing and the
    rasterisation run in C++ (``atstar._core.PerceptionCore``,
    ``cpp/include/atstar/perception.hpp``).
    """

    def __init__(self, config: FollowerConfig | None = None) -> None:
        self.config = config or FollowerConfig()
        cfg = self.config
        self._core = _core.PerceptionCore(cfg.window_cells, cfg.cell, cfg.inflation, cfg.robot_radius, cfg.memory,
                                          cfg.static_after,
                                          cfg.person_clear if cfg.track_people else cfg.person_radius + cfg.person_clear)
        self._mounts = cfg.mounts
        self._views = np.zeros((len(self._mounts), 5))
        self._views[:, :3] = self._mounts
        self._views_key: tuple[tuple[float, float], ...] = ()
        n = cfg.window_cells
        rows, cols = np.mgrid[0:n, 0:n]
        self._cell_xy = cfg.window.to_xy(np.stack([rows, cols], axis=-1).astype(float))

    def reset(self) -> None:
        self._core.reset()

    def carry(self, dx: float, dy: float, dyaw: float, dt: float) -> None:
        """Move the memory by the robot's motion (previous frame) and age it by ``dt``."""
        self._core.carry(dx, dy, dyaw, dt)

    def old_points(self, age: float) -> Array:
        """Remembered points seen at least ``age`` seconds ago (robot frame), the person's included."""
        pts: Array = self._core.old_points(age)
        return pts

    def build(self, scans: Scan | Sequence[Scan], points: Array, person: Estimate | None) -> WindowView:
        cfg = self.config
        sc = [scans] if isinstance(scans, Scan) else list(scans)
        if len(sc) != len(self._mounts):
            raise ValueError(f"scans: expected one scan per laser mount ({len(self._mounts)}), got {len(sc)}")
        pts = points if type(points) is np.ndarray and points.dtype == np.float64 and points.flags.c_contiguous \
            else np.ascontiguousarray(points, dtype=np.float64).reshape(-1, 2)
        views = self._fields_of_view(sc)
        if person is None or not person.seen:  # a prediction only: clearing around it could erase a real obstacle
            free, nearest, obstacles = self._core.build(pts, None, 0.0, _NO_POINTS, views)
        else:
            free, nearest, obstacles = self._core.build(pts, person.xy[0], person.xy[1],
                                                        np.ascontiguousarray(person.points, dtype=np.int64), views)
        if cfg.shadows_blocked:
            free &= ~self._shadow(sc)
        return WindowView(free, obstacles, nearest)

    def _fields_of_view(self, scans: list[Scan]) -> Array:
        """(k, 5) rows of (mount x, y, yaw, first beam, last beam): each scan's field of view, as
        bearings from its laser."""
        key = tuple((s.angle_min, s.angle_increment * (len(s.ranges) - 1)) for s in scans)
        if key != self._views_key:
            for i, (lo, span) in enumerate(key):
                self._views[i, 3:] = (lo, lo + span)
            self._views_key = key
        return self._views

    def _shadow(self, scans: list[Scan]) -> npt.NDArray[np.bool_]:
        """Cells some laser sees to lie behind its beam's return (farther than it by more than a
        cell) and no laser sees in front of its return."""
        behind = np.zeros(self._cell_xy.shape[:2], dtype=bool)
        seen = np.zeros_like(behind)
        for scan, (lx, ly, lyaw) in zip(scans, self._mounts):
            dist = np.hypot(self._cell_xy[..., 0] - lx, self._cell_xy[..., 1] - ly)
            bearing = np.arctan2(self._cell_xy[..., 1] - ly, self._cell_xy[..., 0] - lx) - lyaw
            ranges = np.where(np.isfinite(scan.ranges), scan.ranges, np.inf)
            idx = np.round((bearing - scan.angle_min) / scan.angle_increment).astype(int)
            # the beam's index, the bearing wrapped into the scan's sweep (a 360 deg scan starts anywhere)
            period = int(round(2 * np.pi / abs(scan.angle_increment)))
            idx = np.where((idx < 0) | (idx >= len(ranges)), np.mod(idx, period), idx)
            inside = (idx >= 0) & (idx < len(ranges))
            far = np.zeros_like(behind)
            far[inside] = dist[inside] > ranges[idx[inside]] + self.config.cell
            behind |= far
            seen |= inside & ~far
        return behind & ~seen


def rasterize(points: Array, config: FollowerConfig) -> tuple[npt.NDArray[np.bool_], float]:
    """The window from obstacle points (robot frame, m), and the nearest point's distance.

    A cell is blocked when any point of its square lies closer than robot
    radius + margin to a point (the cell rounding counted: a robot centre
    anywhere in a walkable cell keeps the margin); around the robot (cells
    within that distance of its centre) only points closer than the robot's
    radius block, so a robot that came closer than the margin can plan its
    way out, while contact is never cleared; the robot's own cell is blocked
    exactly when a point touches the robot's disc.
    """
    pts = np.ascontiguousarray(points, dtype=np.float64).reshape(-1, 2)
    free, nearest = _core.rasterize_window(pts, config.window_cells, config.cell, config.inflation,
                                           config.robot_radius)
    return free, float(nearest)
