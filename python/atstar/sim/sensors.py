"""Sensors: an LMS291-like laser, a compass and a camera (ALGORITHM.md §10).

Ray casting is exact, in C++: every beam against every obstacle edge
(ray-segment) and every disc, including the person's body (ray-circle), and
against the squares of a grid map ([`cast_rays_grid()`][cast_rays_grid]).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from .. import _core
from .._convert import as_free_grid, as_real
from ..frames import wrap
from .world import World

Array = npt.NDArray[np.float64]


def cast_rays(origin: tuple[float, float], angles: Array, segments: Array, circles: Array, max_range: float) -> Array:
    """Distance along each world-frame ray to the first hit, ``inf`` if none within ``max_range``.

    ``segments``: (k, 4) edges (x0, y0, x1, y1); ``circles``: (m, 3) (x, y, r).
    Exact: a segment is hit where the ray meets it (end points included, never
    when parallel to the ray), a circle where the ray enters it, from inside a
    circle where it leaves it. Cast in C++ (``atstar._core.cast_rays``).
    """
    ox, oy = origin
    a = np.ascontiguousarray(angles, dtype=np.float64)
    seg = np.ascontiguousarray(segments, dtype=np.float64)
    circ = np.ascontiguousarray(circles, dtype=np.float64)
    if a.ndim != 1:
        raise ValueError(f"angles: expected a 1-D array of radians, got shape {a.shape}")
    if seg.ndim != 2 or seg.shape[1] != 4:
        if seg.size:
            raise ValueError(f"segments: expected a (k, 4) array of edges (x0, y0, x1, y1), got shape {seg.shape}")
        seg = seg.reshape(0, 4)
    if circ.ndim != 2 or circ.shape[1] != 3:
        if circ.size:
            raise ValueError(f"circles: expected an (m, 3) array of discs (x, y, r), got shape {circ.shape}")
        circ = circ.reshape(0, 3)
    out: Array = _core.cast_rays(float(ox), float(oy), a, seg, circ, float(max_range))
    return out


def cast_rays_grid(origin: tuple[float, float], angles: npt.ArrayLike, obstacles: npt.ArrayLike, resolution: float,
                   map_origin: tuple[float, float, float] = (0.0, 0.0, 0.0), max_range: float = math.inf) -> Array:
    """Distance along each world-frame ray to the first obstacle cell of a grid map, ``inf`` if none.

    ``obstacles``: a 2-D grid, nonzero / True where a cell is an obstacle, laid
    out as [`atstar.maps.GridMap`][atstar.maps.GridMap] lays out ``free``: row 0 is the map's
    top row, cells of ``resolution`` metres, and ``map_origin = (x, y, yaw)``
    is the world pose of the lower-left corner of the lower-left cell (ROS
    map_server). For a GridMap ``m``: ``cast_rays_grid(o, a, ~m.free,
    m.resolution, m.origin)``. Exact: the cells are closed squares, so a ray
    that touches an obstacle square's edge or corner hits it there; a ray that
    starts in or on an obstacle square gives 0; nothing lies outside the grid.
    Distances above ``max_range`` give ``inf``. Cast in C++.
    """
    try:
        ox, oy = (float(v) for v in origin)
    except (TypeError, ValueError):
        raise TypeError(f"origin: expected an (x, y) pair of numbers in metres, got {origin!r}") from None
    if not (math.isfinite(ox) and math.isfinite(oy)):
        raise ValueError(f"origin: expected a finite (x, y), got {origin!r}")
    try:
        mx, my, myaw = (float(v) for v in map_origin)
    except (TypeError, ValueError):
        raise TypeError(f"map_origin: expected (x, y, yaw) numbers, got {map_origin!r}") from None
    if not all(math.isfinite(v) for v in (mx, my, myaw)):
        raise ValueError(f"map_origin: expected three finite numbers (x, y, yaw), got {map_origin!r}")
    res = as_real(resolution, "resolution", positive=True)
    if isinstance(max_range, bool) or not isinstance(max_range, (int, float, np.integer, np.floating)):
        raise TypeError(f"max_range: expected a number of metres, got {max_range!r}")
    if not float(max_range) >= 0:
        raise ValueError(f"max_range: expected a value >= 0 (inf for no limit), got {max_range!r}")
    grid = as_free_grid(obstacles, "obstacles")
    try:
        a = np.ascontiguousarray(angles, dtype=np.float64).reshape(-1)
    except (TypeError, ValueError):
        raise TypeError(f"angles: expected a sequence of angles in radians, got {type(angles).__name__}") from None
    out: Array = _core.cast_rays_grid(ox, oy, a, grid, res, mx, my, myaw, float(max_range))
    return out


#: Where a rear laser sits on the robot (x, y, yaw in the robot frame) unless its mount is given.
REAR_MOUNT = (-0.2, 0.0, math.pi)


def mounted(pose: tuple[float, float, float], mount: tuple[float, float, float]) -> tuple[float, float, float]:
    """The world pose (x, y, yaw) of a sensor mounted at ``mount`` (robot frame) on a robot at ``pose``."""
    x, y, theta = pose
    c, s = math.cos(theta), math.sin(theta)
    return (x + c * mount[0] - s * mount[1], y + s * mount[0] + c * mount[1], theta + mount[2])


@dataclass
class Laser:
    """SICK LMS291-like scanner: ``fov_deg`` centred on its own x axis, one beam every
    ``resolution_deg`` (``fov_deg`` 360: a full turn, beams from -180° on, none repeated).
    It casts from its mount on the robot ([`scan()`][scan]'s ``mount``)."""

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
        if self.fov_deg > 360:
            raise ValueError(f"laser fov_deg: expected at most 360 degrees, got {self.fov_deg!r}")

    @property
    def angles(self) -> Array:
        """Beam angles in the laser's frame, right (-fov/2) to left (+fov/2)."""
        key = (self.fov_deg, self.resolution_deg)
        cached = self.__dict__.get("_angles")
        if cached is None or cached[0] != key:
            if self.fov_deg >= 360:  # a full turn: the beam at +180 deg would repeat the one at -180
                n = int(round(360 / self.resolution_deg))
                beams = -180.0 + 360.0 / n * np.arange(n)
            else:
                n = int(round(self.fov_deg / self.resolution_deg)) + 1
                beams = np.linspace(-self.fov_deg / 2, self.fov_deg / 2, n)
            cached = (key, np.radians(beams))
            self.__dict__["_angles"] = cached
        angles: Array = cached[1]
        return angles

    @property
    def beam_geometry(self) -> tuple[float, float]:
        """(angle_min, angle_increment) of its scans (radians), as sensor_msgs/LaserScan gives them."""
        if self.fov_deg >= 360:
            return -math.pi, math.radians(360.0 / int(round(360 / self.resolution_deg)))
        return -math.radians(self.fov_deg) / 2, math.radians(self.resolution_deg)

    def scan(self, world: World, pose: tuple[float, float, float], rng: np.random.Generator,
             mount: tuple[float, float, float] = (0.0, 0.0, 0.0)) -> Array:
        """Ranges (m) per beam from a laser at ``mount`` (x, y, yaw in the robot frame) on a robot
        at ``pose`` (world frame); ``inf`` where nothing is within range. Returns from the people
        (their legs with the world's gait, else their bodies) and from the world's map."""
        circles = world.laser_circles()  # people as legs with a gait, else their bodies
        ox, oy, yaw = mounted(pose, mount) if mount != (0.0, 0.0, 0.0) else pose
        world_angles = self.angles + yaw
        # the world's arrays are already contiguous float64 of the right shapes: no checks needed
        r: Array = _core.cast_rays(float(ox), float(oy), world_angles, world.segments(), circles,
                                   float(self.max_range))
        if world.map is not None:
            r = np.minimum(r, world.map.cast((ox, oy), world_angles, self.max_range))
        if self.noise > 0:
            finite = np.isfinite(r)
            r[finite] = np.maximum(0.0, r[finite] + self.noise * rng.standard_normal(np.count_nonzero(finite)))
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
        world_bearing = math.atan2(dy, dx)
        b = float(wrap(world_bearing - pose[2]))
        if abs(b) > math.radians(self.fov_deg) / 2 or dist < 1e-9 or dist > self.max_range:
            return None
        ray, reach = np.array([world_bearing]), max(0.0, dist - p.radius)  # 0: the person's body reaches the camera
        seg, circ = world.segments(tall_only=True), world.circles(tall_only=True)
        if (len(seg) or len(circ)) and np.isfinite(_core.cast_rays(float(pose[0]), float(pose[1]), ray, seg, circ,
                                                                    reach)[0]):
            return None
        if world.map is not None and world.map.tall and np.isfinite(world.map.cast((pose[0], pose[1]), ray,
                                                                                   reach)[0]):
            return None
        n_bearing, n_range = rng.normal(size=2).tolist()  # the same draws as two normal() calls
        return (b + math.radians(self.noise_deg) * n_bearing, dist * (1.0 + self.range_noise * n_range))
