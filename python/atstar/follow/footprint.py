"""The robot's footprint: the shape of its body in the base frame (x forward,
y left, metres), one object for every part of the stack that needs it.

The follower drops the laser returns inside it (the robot's own body: a
wheelchair's frame, a neighbouring sensor, a bumper seen by a scanner mounted
behind it) and counts them in [`atstar.follow.Command.self_returns`][atstar.follow.Command.self_returns]; the
simulator counts the contacts of this shape ([`atstar.sim.contacts`][atstar.sim.contacts]).
Distances are computed in C++ (``cpp/include/atstar/footprint.hpp``).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import numpy.typing as npt

from .. import _core

__all__ = ["Footprint"]

Array = npt.NDArray[np.float64]


class Footprint:
    """A disc of ``radius`` m about the base origin, or a simple polygon of ``polygon`` vertices
    ((k, 2) x, y in the base frame, m, in order round the boundary, either direction).

    ``Footprint(0.25)``, ``Footprint([[-0.25, -0.33], [0.9, -0.33], [0.9, 0.33], [-0.25, 0.33]])``,
    or [`of()`][of] for what a configuration file holds (a number or a list of points).
    A bad shape is one ValueError saying what is wrong (a radius <= 0, fewer than 3 vertices, a
    zero area, crossing edges, the base origin not strictly inside).
    """

    __slots__ = ("_core", "_polygon")

    def __init__(self, shape: float | npt.ArrayLike) -> None:
        if isinstance(shape, bool):
            raise TypeError(f"footprint: expected a radius (m) or a polygon [[x, y], ...], got {shape!r}")
        if isinstance(shape, (int, float, np.integer, np.floating)):
            radius = float(shape)
            if not (math.isfinite(radius) and radius > 0):
                raise ValueError(f"footprint: a radius must be a finite number of metres > 0, got {shape!r}")
            self._core = _core.FootprintCore(radius, None)
            self._polygon: Array | None = None
            return
        try:
            pts = np.array(shape, dtype=np.float64)
        except (TypeError, ValueError):
            raise TypeError(f"footprint: expected a radius (m) or a polygon [[x, y], ...], got {shape!r}") from None
        if pts.ndim != 2 or pts.shape[1] != 2:
            raise ValueError(f"footprint: a polygon is a list of [x, y] vertices, got shape {pts.shape}")
        pts = np.ascontiguousarray(pts)
        try:  # the one check of a footprint (cpp/src/footprint.cpp), the base origin inside included
            self._core = _core.FootprintCore(0.0, pts)
        except ValueError as exc:
            raise ValueError(f"{exc}; got {pts.tolist()}") from None
        pts.setflags(write=False)
        self._polygon = pts

    @classmethod
    def of(cls, value: Any) -> Footprint | None:
        """A Footprint from a Footprint, a radius, a list of vertices, or None (no footprint)."""
        if value is None or isinstance(value, Footprint):
            return value
        return cls(value)

    @property
    def radius(self) -> float | None:
        """The disc's radius (m), or None for a polygon."""
        return None if self._polygon is not None else float(self._core.radius)

    @property
    def polygon(self) -> Array | None:
        """The polygon's vertices ((k, 2), m, read-only), or None for a disc."""
        return self._polygon

    @property
    def reach(self) -> float:
        """How far (m) the boundary reaches from the base origin at most."""
        return float(self._core.reach)

    def distance(self, points: npt.ArrayLike) -> Array:
        """Signed distance (m) from each point ((k, 2) or one (x, y), base frame) to the boundary:
        negative inside, 0 on it."""
        pts, single = _points(points)
        out: Array = self._core.distance(pts)
        return out[:1] if single else out

    def distance_to(self, x: float, y: float) -> float:
        """Signed distance (m) from one point (base frame) to the boundary: negative inside."""
        return float(self._core.distance(np.array([[float(x), float(y)]]))[0])

    def inside(self, points: npt.ArrayLike) -> npt.NDArray[np.bool_]:
        """Whether each point ((k, 2), base frame) lies strictly inside."""
        inside: npt.NDArray[np.bool_] = self.distance(points) < 0.0
        return inside

    def posed(self, pose: tuple[float, float, float]) -> Array:
        """The polygon's vertices in the world for a robot at ``pose`` (x, y, yaw); a polygon only."""
        if self._polygon is None:
            raise ValueError("posed: a disc footprint has no vertices (use its radius)")
        x, y, yaw = pose
        c, s = math.cos(yaw), math.sin(yaw)
        p = self._polygon
        out: Array = np.stack([x + c * p[:, 0] - s * p[:, 1], y + s * p[:, 0] + c * p[:, 1]], axis=1)
        return out

    @property
    def core(self) -> Any:
        """The compiled footprint (``atstar._core.FootprintCore``), for the C++ scan reading."""
        return self._core

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Footprint):
            return NotImplemented
        if self._polygon is None or other._polygon is None:
            return self._polygon is None and other._polygon is None and self.radius == other.radius
        return bool(self._polygon.shape == other._polygon.shape and np.array_equal(self._polygon, other._polygon))

    def __hash__(self) -> int:
        return hash(self.radius) if self._polygon is None else hash(self._polygon.tobytes())

    def __repr__(self) -> str:
        if self._polygon is None:
            return f"Footprint({self.radius!r})"
        return f"Footprint({self._polygon.tolist()!r})"


def _points(points: npt.ArrayLike) -> tuple[Array, bool]:
    try:
        a = np.asarray(points, dtype=np.float64)
    except (TypeError, ValueError):
        raise TypeError(f"points: expected (x, y) pairs in metres, got {type(points).__name__}") from None
    if a.ndim == 1 and a.shape == (2,):
        return np.ascontiguousarray(a.reshape(1, 2)), True
    if a.size == 0:
        return np.zeros((0, 2)), False
    if a.ndim != 2 or a.shape[1] != 2:
        raise ValueError(f"points: expected an array of shape (k, 2) of (x, y) metres, got shape {a.shape}")
    return np.ascontiguousarray(a), False
