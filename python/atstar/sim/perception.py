"""Perception: the rolling window from a laser scan, and the target estimate
(ALGORITHM.md §1 and §10)."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from ..frames import Window

Array = npt.NDArray[np.float64]


@dataclass
class Perception:
    """Builds the window in the robot's frame with the robot on its rear edge.

    Scan hits inside the window are obstacles, inflated by ``inflation`` metres
    (robot radius + safety margin); the person's own returns (a disc of
    ``person_clear`` metres around the target estimate) are cleared; the
    robot's cell and its neighbours stay walkable. Cells in the laser's shadow
    are walkable unless ``shadows_blocked``.
    """

    window: Window
    inflation: float = 0.35
    person_clear: float = 0.45
    shadows_blocked: bool = False

    def __post_init__(self) -> None:
        n = self.window.cells
        rows, cols = np.mgrid[0:n, 0:n]
        xy = self.window.to_xy(np.stack([rows, cols], axis=-1).astype(float))
        self._cell_range = np.hypot(xy[..., 0], xy[..., 1])
        self._cell_bearing = np.arctan2(xy[..., 1], xy[..., 0])
        k = int(math.ceil(self.inflation / self.window.cell))
        dr, dc = np.mgrid[-k : k + 1, -k : k + 1]
        keep = np.hypot(dr, dc) * self.window.cell <= self.inflation + 1e-9
        self._offsets = np.stack([dr[keep], dc[keep]], axis=1)

    def build(self, ranges: Array, angles: Array, target_xy: Array | None) -> npt.NDArray[np.bool_]:
        """The window (True = walkable) from a scan in the robot frame."""
        n = self.window.cells
        hit = np.isfinite(ranges)
        pts = np.stack([ranges[hit] * np.cos(angles[hit]), ranges[hit] * np.sin(angles[hit])], axis=1)
        if target_xy is not None and len(pts):
            pts = pts[np.hypot(pts[:, 0] - target_xy[0], pts[:, 1] - target_xy[1]) > self.person_clear]
        cells = np.floor(self.window.to_cells(pts) + 0.5).astype(int) if len(pts) else np.zeros((0, 2), int)
        inside = (cells >= 0).all(axis=1) & (cells < n).all(axis=1)
        cells = np.unique(cells[inside], axis=0)
        blocked = np.zeros((n, n), dtype=bool)
        if len(cells):
            grown = (cells[:, None, :] + self._offsets[None, :, :]).reshape(-1, 2)
            ok = (grown >= 0).all(axis=1) & (grown < n).all(axis=1)
            blocked[grown[ok, 0], grown[ok, 1]] = True
        if self.shadows_blocked:
            idx = np.clip(np.round((self._cell_bearing - angles[0]) / (angles[1] - angles[0])).astype(int), 0,
                          len(angles) - 1)
            blocked |= self._cell_range > ranges[idx] + self.window.cell
        rr, rc = self.window.robot_cell
        blocked[max(rr - 1, 0) : rr + 2, 0:2] = False
        free: npt.NDArray[np.bool_] = ~blocked
        return free

    @staticmethod
    def target_from(observation: tuple[float, float] | None, ranges: Array, angles: Array,
                    person_radius: float, gate: float = 0.6) -> Array | None:
        """Target (robot frame, m): the camera bearing, at the laser's range along it.

        The laser's return (plus the person's radius) is used when it agrees
        with the camera's coarse range within ``gate`` metres; otherwise that
        return is something else in front of the person, and the camera's
        range stands.
        """
        if observation is None:
            return None
        bearing, coarse = observation
        i = int(np.argmin(np.abs(angles - bearing)))
        d = coarse
        if np.isfinite(ranges[i]) and abs(ranges[i] + person_radius - coarse) <= gate:
            d = float(ranges[i]) + person_radius
        return np.array([d * math.cos(bearing), d * math.sin(bearing)])
