"""Sensors: an LMS291-like laser, a compass and a camera (ALGORITHM.md §10).

Ray casting is exact and vectorised: every beam against every obstacle edge
(ray-segment) and every disc, including the person's body (ray-circle).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from ..frames import wrap
from .world import World

Array = npt.NDArray[np.float64]


def cast_rays(origin: tuple[float, float], angles: Array, segments: Array, circles: Array, max_range: float) -> Array:
    """Distance along each world-frame ray to the first hit, ``inf`` if none within ``max_range``.

    ``segments``: (k, 4) edges (x0, y0, x1, y1); ``circles``: (m, 3) (x, y, r).
    """
    ox, oy = origin
    dx, dy = np.cos(angles)[:, None], np.sin(angles)[:, None]
    best = np.full(len(angles), np.inf)
    if len(segments):
        ax, ay = segments[:, 0][None, :] - ox, segments[:, 1][None, :] - oy
        ex, ey = (segments[:, 2] - segments[:, 0])[None, :], (segments[:, 3] - segments[:, 1])[None, :]
        den = dx * ey - dy * ex  # cross(d, e)
        with np.errstate(divide="ignore", invalid="ignore"):
            t = (ax * ey - ay * ex) / den  # along the ray
            u = (ax * dy - ay * dx) / den  # along the edge
        hit = (np.abs(den) > 1e-12) & (t >= 0) & (u >= 0) & (u <= 1)
        best = np.minimum(best, np.where(hit, t, np.inf).min(axis=1))
    if len(circles):
        cx, cy, r = circles[:, 0][None, :] - ox, circles[:, 1][None, :] - oy, circles[:, 2][None, :]
        b = dx * cx + dy * cy
        disc = b * b - (cx * cx + cy * cy - r * r)
        root = np.sqrt(np.maximum(disc, 0.0))
        t0, t1 = b - root, b + root
        t = np.where(t0 >= 0, t0, t1)  # from inside a circle: the exit
        hit = (disc >= 0) & (t >= 0)
        best = np.minimum(best, np.where(hit, t, np.inf).min(axis=1))
    return np.where(best <= max_range, best, np.inf)


@dataclass
class Laser:
    """SICK LMS291-like scanner: ``fov_deg`` to the front, one beam every ``resolution_deg``."""

    fov_deg: float = 180.0
    resolution_deg: float = 0.5
    max_range: float = 8.0
    noise: float = 0.01

    def __post_init__(self) -> None:
        for name in ("fov_deg", "resolution_deg", "max_range"):
            v = getattr(self, name)
            if not (math.isfinite(v) and v > 0):
                raise ValueError(f"laser {name}: expected a finite value > 0, got {v!r}")
        if not (math.isfinite(self.noise) and self.noise >= 0):
            raise ValueError(f"laser noise: expected a finite sigma >= 0, got {self.noise!r}")

    @property
    def angles(self) -> Array:
        """Beam angles in the robot frame, right (-fov/2) to left (+fov/2)."""
        n = int(round(self.fov_deg / self.resolution_deg)) + 1
        return np.radians(np.linspace(-self.fov_deg / 2, self.fov_deg / 2, n))

    def scan(self, world: World, pose: tuple[float, float, float], rng: np.random.Generator) -> Array:
        """Ranges (m) per beam; ``inf`` where nothing is within range. Returns from the person too."""
        circles = world.circles()
        p = world.person
        circles = np.vstack([circles, [[p.x, p.y, p.radius]]]) if len(circles) else np.array([[p.x, p.y, p.radius]])
        r = cast_rays((pose[0], pose[1]), self.angles + pose[2], world.segments(), circles, self.max_range)
        if self.noise > 0:
            finite = np.isfinite(r)
            r[finite] = np.maximum(0.0, r[finite] + rng.normal(0.0, self.noise, finite.sum()))
        return r


@dataclass
class Compass:
    """The robot's heading with Gaussian noise (``noise_deg`` sigma)."""

    noise_deg: float = 1.0

    def read(self, theta: float, rng: np.random.Generator) -> float:
        return float(wrap(theta + math.radians(self.noise_deg) * rng.normal()))


@dataclass
class Camera:
    """The person's bearing (robot frame) inside ``fov_deg``, unless an obstacle occludes it.

    It also gives a coarse range from the person's apparent size (relative
    noise ``range_noise``), which perception uses where the laser's return along
    the bearing is not the person's (a low obstacle in front of them). Low
    obstacles (``low: true`` in a scenario) are below the camera's line of
    sight: the laser sees them, the camera sees over them.
    """

    fov_deg: float = 60.0
    noise_deg: float = 0.5
    range_noise: float = 0.05
    max_range: float = 10.0  # detection range (m)

    def observe(self, world: World, pose: tuple[float, float, float],
                rng: np.random.Generator) -> tuple[float, float] | None:
        """(bearing, coarse range) of the person, or None when out of view or occluded."""
        p = world.person
        dx, dy = p.x - pose[0], p.y - pose[1]
        dist = math.hypot(dx, dy)
        b = float(wrap(math.atan2(dy, dx) - pose[2]))
        if abs(b) > math.radians(self.fov_deg) / 2 or dist < 1e-9 or dist > self.max_range:
            return None
        blocked = cast_rays((pose[0], pose[1]), np.array([math.atan2(dy, dx)]), world.segments(tall_only=True),
                            world.circles(tall_only=True), dist - p.radius)
        if np.isfinite(blocked[0]):
            return None
        return (b + math.radians(self.noise_deg) * float(rng.normal()),
                dist * (1.0 + self.range_noise * float(rng.normal())))
