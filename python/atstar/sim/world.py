"""The simulated world: static polygons and discs, a grid map of walls
([`MapWorld`][MapWorld], from a ROS map_server map), moving discs (at a constant
velocity or along a recorded track, present between their appear and
disappear times), and the followed person."""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np
import numpy.typing as npt

from .. import _core

if TYPE_CHECKING:
    from .crowds import Crowd, RobotState
    from .people import Gait

Array = npt.NDArray[np.float64]

#: How close (m) a random-walking person's body comes to a static obstacle.
WALK_CLEARANCE = 0.05


def track_position(track: Array, t: float) -> tuple[float, float]:
    """Position on a track (k, 3) of (t, x, y) at time ``t``: linear between samples, standing
    before the first and after the last."""
    x = float(np.interp(t, track[:, 0], track[:, 1]))
    y = float(np.interp(t, track[:, 0], track[:, 2]))
    return x, y


@dataclass
class Disc:
    """A disc obstacle. ``velocity`` (m/s) moves it in a straight line; ``track``
    ((k, 3) of t, x, y) along a recorded path instead. It exists only between
    ``appear`` and ``disappear`` (s): absent for the laser, the camera and
    collisions outside them. ``person`` says whether it is a person (two legs
    for the laser, a body the detector detects); None: a disc that moves (a
    velocity, a track or an appear / disappear time) is one, a static one is
    not."""

    x: float
    y: float
    r: float
    velocity: tuple[float, float] = (0.0, 0.0)
    low: bool = False  # below the camera's line of sight
    track: Array | None = None
    appear: float = -math.inf
    disappear: float = math.inf
    person: bool | None = None
    #: (crowd, index): a human of a `atstar.sim.crowds.Crowd` stepped online
    #: (a reactive crowd's); its position is the crowd's human ``index``'s.
    live: tuple[Any, int] | None = None

    def center(self, t: float) -> tuple[float, float]:
        if self.live is not None:
            x, y = self.live[0].positions_at(t)[self.live[1]]
            return float(x), float(y)
        if self.track is not None:
            return track_position(self.track, t)
        return (self.x + self.velocity[0] * t, self.y + self.velocity[1] * t)

    def present(self, t: float) -> bool:
        return self.appear <= t <= self.disappear

    @property
    def static(self) -> bool:
        return self.track is None and self.live is None and self.velocity == (0.0, 0.0) and \
            math.isinf(self.appear) and math.isinf(self.disappear)

    @property
    def is_person(self) -> bool:
        return (not self.static) if self.person is None else bool(self.person)


@dataclass
class Polygon:
    """A static polygon obstacle (vertices in order, metres)."""

    points: Array
    low: bool = False  # below the camera's line of sight

    def __post_init__(self) -> None:
        self.points = np.asarray(self.points, dtype=float)
        if self.points.ndim != 2 or self.points.shape[1] != 2 or len(self.points) < 3:
            raise ValueError(f"polygon: expected at least 3 (x, y) vertices, got shape {self.points.shape}")

    @staticmethod
    def box(x: float, y: float, width: float, height: float, angle: float = 0.0, low: bool = False) -> Polygon:
        """A rectangle centred at (x, y): ``width`` along its x axis, ``height`` along y, rotated by ``angle``."""
        hw, hh = width / 2, height / 2
        corners = np.array([(-hw, -hh), (hw, -hh), (hw, hh), (-hw, hh)])
        c, s = math.cos(angle), math.sin(angle)
        rot = corners @ np.array([[c, s], [-s, c]])
        return Polygon(rot + (x, y), low)

    def segments(self) -> Array:
        """(k, 4) array of edges (x0, y0, x1, y1)."""
        p = self.points
        return np.hstack([p, np.roll(p, -1, axis=0)])


@dataclass
class Person:
    """The followed person (radius 0.3 m).

    kind: "static"; "line" (constant ``velocity``); "waypoints" (``points``
    visited at ``speed``, then standing still); "random_walk" (``speed``, the
    heading diffusing with ``turn_sigma`` rad/sqrt(s), seeded, steering round
    static obstacles); "track" (``track`` (k, 3) of t, x, y: linear between
    samples, standing before the first and after the last); "crowd" (human 0 of ``crowd``, an
    `atstar.sim.crowds.Crowd` the world steps online).
    """

    kind: str = "static"
    x: float = 0.0
    y: float = 0.0
    radius: float = 0.3
    velocity: tuple[float, float] = (0.0, 0.0)
    points: Array | None = None
    speed: float = 1.1
    turn_sigma: float = 0.8
    heading: float = 0.0
    track: Array | None = None
    crowd: Any = None
    _rng: Any = field(default=None, repr=False)
    _wp: int = field(default=0, repr=False)
    _t: float = field(default=0.0, repr=False)
    _start: tuple[float, float, float] = field(default=(0.0, 0.0, 0.0), repr=False)

    def __post_init__(self) -> None:
        if self.kind not in ("static", "line", "waypoints", "random_walk", "track", "crowd"):
            raise ValueError(f"person kind: expected static, line, waypoints, random_walk, track or crowd, "
                             f"got {self.kind!r}")
        if self.kind == "waypoints":
            if self.points is None or len(self.points) == 0:
                raise ValueError("person: kind 'waypoints' needs 'points'")
            self.points = np.asarray(self.points, dtype=float)
        if self.kind == "track":
            if self.track is None or len(self.track) == 0:
                raise ValueError("person: kind 'track' needs 'track'")
            self.track = np.asarray(self.track, dtype=float).reshape(-1, 3)
            self.x, self.y = track_position(self.track, 0.0)
        if self.kind == "crowd":
            if self.crowd is None:
                raise ValueError("person: kind 'crowd' needs 'crowd'")
            self.x, self.y = (float(v) for v in self.crowd.starts[0])
        self._start = (self.x, self.y, self.heading)

    def reset(self, seed: int) -> None:
        """Back to the start (a new run), with the random walk's seed."""
        self._rng = np.random.default_rng(seed)
        self._wp = 0
        self._t = 0.0
        self.x, self.y, self.heading = self._start

    def step(self, dt: float, world: World | None = None) -> None:
        self._t += dt
        if self.kind == "track":
            assert self.track is not None
            self.x, self.y = track_position(self.track, self._t)
            return
        if self.kind == "crowd":  # the world stepped the crowd first
            self.x, self.y = (float(v) for v in self.crowd.positions[0])
            return
        if self.kind == "line":
            self.x += self.velocity[0] * dt
            self.y += self.velocity[1] * dt
        elif self.kind == "waypoints":
            assert self.points is not None
            budget = self.speed * dt
            while budget > 0 and self._wp < len(self.points):
                tx, ty = self.points[self._wp]
                d = math.hypot(tx - self.x, ty - self.y)
                if d <= budget:
                    self.x, self.y = float(tx), float(ty)
                    budget -= d
                    self._wp += 1
                else:
                    self.x += (tx - self.x) / d * budget
                    self.y += (ty - self.y) / d * budget
                    budget = 0
        elif self.kind == "random_walk":
            self.heading += float(self._rng.normal(0.0, self.turn_sigma * math.sqrt(dt)))
            self._walk(dt, world)

    def _walk(self, dt: float, world: World | None) -> None:
        """A random walk's step that steers round static obstacles: the first heading, turning
        away from the drawn one in 15 degree steps either way, that keeps the body clear; none: stand."""
        step = self.speed * dt
        for k in range(13):
            for side in ((1, -1) if k else (1,)):
                h = self.heading + side * k * math.radians(15)
                x, y = self.x + step * math.cos(h), self.y + step * math.sin(h)
                if world is None or world.static_clearance([[x, y]])[0] >= self.radius + WALK_CLEARANCE:
                    self.x, self.y, self.heading = x, y, h
                    return


#: How many times' disc states World keeps (a cycle asks for its start, its end and a few instants between).
_STATES_KEPT = 8

_NO_CIRCLES = np.zeros((0, 3))
_NO_CIRCLES.setflags(write=False)

@dataclass(frozen=True)
class MapWorld:
    """A grid map as static obstacles (a ROS map_server map): ``obstacles`` (True where a
    cell is an obstacle) laid out as [`atstar.maps.GridMap`][atstar.maps.GridMap] lays out ``free``, cells
    of ``resolution`` m, ``origin`` (x, y, yaw) the world pose of its lower-left corner."""

    obstacles: npt.NDArray[np.bool_]
    resolution: float
    origin: tuple[float, float, float]
    tall: bool = True  # walls: they hide the person from the camera

    def clearance(self, x: float, y: float, reach: float = 2.0) -> float:
        """Distance (m) to the nearest obstacle cell, looked for within ``reach`` (0 inside one)."""
        return float(_core.grid_clearance(x, y, self.obstacles, self.resolution, *self.origin, reach))

    def cast(self, origin: tuple[float, float], angles: Array, max_range: float) -> Array:
        out: Array = _core.cast_rays_grid(float(origin[0]), float(origin[1]), np.ascontiguousarray(angles),
                                          self.obstacles, self.resolution, *self.origin, float(max_range))
        return out


@dataclass
class World:
    """Obstacles and the person at time ``t``: polygons (static), discs (static, moving or
    appearing), and optionally a grid map (static walls). With a ``gait``
    (`atstar.sim.people.Gait`) the lasers see people as two legs
    ([`laser_circles()`][laser_circles]); the camera and the contacts see their bodies."""

    polygons: list[Polygon] = field(default_factory=list)
    discs: list[Disc] = field(default_factory=list)
    person: Person = field(default_factory=Person)
    t: float = 0.0
    map: MapWorld | None = None
    gait: Gait | None = None
    #: A crowd stepped online (a reactive crowd: `atstar.sim.crowds`), moved first in [`step()`][step].
    crowd: Crowd | None = None
    _cache: dict[Any, Any] = field(default_factory=dict, repr=False, compare=False)

    def polygon_edges(self, tall_only: bool = False) -> tuple[Array, npt.NDArray[np.int32]]:
        """The polygons' edges (k, 4: x0, y0, x1, y1; tall ones only with ``tall_only``) and where
        each polygon's edges end (cumulative counts, int32); cached while the polygon list stays
        the same (polygons do not move)."""
        key = (tall_only, tuple((id(p), p.low) for p in self.polygons))
        hit = self._cache.get(tall_only)
        if hit is None or hit[0] != key:
            polys = [p for p in self.polygons if not (tall_only and p.low)]
            seg = np.ascontiguousarray(np.vstack([p.segments() for p in polys])) if polys else np.zeros((0, 4))
            ends = np.cumsum([len(p.points) for p in polys]).astype(np.int32)
            hit = (key, seg, ends)
            self._cache[tall_only] = hit
        return hit[1], hit[2]

    def segments(self, tall_only: bool = False) -> Array:
        """(k, 4) edges (x0, y0, x1, y1) of the polygons (tall ones only with ``tall_only``)."""
        return self.polygon_edges(tall_only)[0]

    def circles(self, tall_only: bool = False, static_only: bool = False,
                extra: tuple[float, float, float] | None = None, present_at: float | None = None) -> Array:
        """(k, 3) discs present at time t: (x, y, r), and ``extra`` (x, y, r) after them;
        with ``present_at``, only the discs that were also present at that time."""
        if not self.discs:
            return np.array([extra], dtype=np.float64) if extra is not None else _NO_CIRCLES
        xy, present = self.disc_states(self.t)
        table = self._table()
        keep = present
        if tall_only:
            keep = keep & ~table.low
        if static_only:
            keep = keep & table.static
        if present_at is not None:
            keep = keep & (table.appear <= present_at) & (present_at <= table.disappear)
        rows = np.concatenate([xy[keep], table.radius[keep, None]], axis=1)
        if extra is not None:
            rows = np.vstack([rows, np.asarray(extra, dtype=np.float64)[None]])
        return np.ascontiguousarray(rows) if len(rows) else _NO_CIRCLES

    def laser_circles(self) -> Array:
        """The discs the lasers see now: every disc present and the followed person's body, or,
        with a gait, the discs that are not people and two legs for each person."""
        if self.gait is not None:
            return self.gait.circles(self)
        p = self.person
        return self.circles(extra=(p.x, p.y, p.radius))

    def clearance(self, x: float, y: float, static_only: bool = False, present_at: float | None = None) -> float:
        """Distance from (x, y) to the nearest obstacle surface (negative inside a polygon or disc;
        a map's cells within 2 m count, 0 inside one); ``static_only`` leaves the moving discs out,
        ``present_at`` the discs that were absent at that time."""
        seg, ends = self.polygon_edges(False)
        circles = self.circles(static_only=static_only, present_at=present_at)
        best = float(_core.signed_clearance(float(x), float(y), seg, ends, np.ascontiguousarray(circles)))
        if self.map is not None:
            best = min(best, self.map.clearance(x, y))
        return best

    def disc_states(self, t: float) -> tuple[Array, npt.NDArray[np.bool_]]:
        """Every disc's centre (m, 2) at time ``t`` and whether it is present then, in the order
        of ``discs``; all discs at once (a table of the tracks on the union of their sample
        times, linear between, as `Disc.center()` is)."""
        table = self._table()
        recent = self._cache.setdefault("states", {})  # the last few times asked for (a cycle's instants)
        hit = recent.get(t)
        if hit is not None:
            return hit
        states = table.at(t)
        if len(recent) >= _STATES_KEPT:
            del recent[next(iter(recent))]  # the oldest
        recent[t] = states
        return states

    def disc_arrays(self) -> DiscArrays:
        """Every disc's radius, flags and presence window as arrays, in the order of ``discs``
        (read-only; made once while the list stays the same)."""
        return self._table()

    def _table(self) -> _DiscTable:
        d = self.discs  # the list and its ends: a new list, or one grown, shrunk or with new ends, is seen
        key = (id(d), len(d), id(d[0]) if d else 0, id(d[-1]) if d else 0)
        table = self._cache.get("discs")
        if table is None or table[0] != key:
            table = (key, _DiscTable(self.discs))
            self._cache["discs"] = table
            self._cache.pop("states", None)
        return table[1]

    def static_clearance(self, points: npt.ArrayLike) -> Array:
        """Distance from each point (k, 2) to the nearest static obstacle surface (negative inside)."""
        pts = np.asarray(points, dtype=float).reshape(-1, 2)
        best = np.full(len(pts), np.inf)
        for poly in self.polygons:
            best = np.minimum(best, polygon_distance(poly.points, pts))
        for d in self.discs:
            if d.static:
                best = np.minimum(best, np.hypot(pts[:, 0] - d.x, pts[:, 1] - d.y) - d.r)
        if self.map is not None:
            best = np.minimum(best, [self.map.clearance(x, y) for x, y in pts])
        return best

    def step(self, dt: float, robot: RobotState | None = None) -> None:
        """Move the world on by ``dt`` s: the crowd (which sees ``robot``, its x, y, vx, vy and
        radius at the step's start, if it is reactive), the person, the legs."""
        if self.crowd is not None:
            self.crowd.step(dt, robot)
            # states asked for beyond the crowd's last step stood still there: ask again
            recent = self._cache.get("states")
            if recent:
                for t in [t for t in recent if t > self.t]:
                    del recent[t]
        self.t += dt
        self.person.step(dt, self)
        if self.gait is not None:
            self.gait.advance(self, dt)


class DiscArrays:
    """A world's discs as arrays (what [`World.disc_arrays()`][atstar.sim.world.World.disc_arrays] gives),
    one entry per disc in the order of ``World.discs``, read-only: ``radius`` (m), ``low``,
    ``static``, ``person`` ([`Disc.is_person`][atstar.sim.world.Disc.is_person]), ``appear`` and
    ``disappear`` (s)."""

    def __init__(self, discs: list[Disc]) -> None:
        def column(values: list[Any], dtype: type) -> npt.NDArray[Any]:
            a: npt.NDArray[Any] = np.array(values, dtype=dtype)
            a.flags.writeable = False  # shared by every caller while the discs stay the same
            return a

        self.radius: Array = column([d.r for d in discs], float)
        self.low: npt.NDArray[np.bool_] = column([d.low for d in discs], bool)
        self.static: npt.NDArray[np.bool_] = column([d.static for d in discs], bool)
        self.person: npt.NDArray[np.bool_] = column([d.is_person for d in discs], bool)
        self.appear: Array = column([d.appear for d in discs], float)
        self.disappear: Array = column([d.disappear for d in discs], float)


class _DiscTable(DiscArrays):
    """The discs' motion as arrays: start and velocity for the straight-line ones, and every
    track resampled on the union of all tracks' sample times (exact: no track bends between
    two consecutive union times)."""

    def __init__(self, discs: list[Disc]) -> None:
        super().__init__(discs)
        m = len(discs)
        self.start = np.array([(d.x, d.y) for d in discs], dtype=float).reshape(m, 2)
        self.velocity = np.array([d.velocity if d.track is None else (0.0, 0.0) for d in discs],
                                 dtype=float).reshape(m, 2)
        self.tracked = np.array([d.track is not None and d.live is None for d in discs], dtype=bool)
        self.live = np.array([d.live is not None for d in discs], dtype=bool)
        live = [d.live for d in discs if d.live is not None]
        self.crowd = live[0][0] if live else None
        if any(c is not self.crowd for c, _ in live):
            raise ValueError("discs: the live discs of one world belong to one crowd")
        self.live_index = np.array([i for _, i in live], dtype=np.intp)
        tracks = [d.track for d in discs if d.track is not None and d.live is None]
        self.times = np.unique(np.concatenate([tr[:, 0] for tr in tracks])) if tracks else np.zeros(0)
        self.table = np.zeros((len(self.times), int(self.tracked.sum()), 2))
        for j, tr in enumerate(tracks):
            self.table[:, j, 0] = np.interp(self.times, tr[:, 0], tr[:, 1])
            self.table[:, j, 1] = np.interp(self.times, tr[:, 0], tr[:, 2])

    def at(self, t: float) -> tuple[Array, npt.NDArray[np.bool_]]:
        xy = self.start + self.velocity * t
        if len(self.times):
            k = int(np.searchsorted(self.times, t))
            if k <= 0:
                row = self.table[0]
            elif k >= len(self.times):
                row = self.table[-1]
            else:
                t0, t1 = self.times[k - 1], self.times[k]
                w = (t - t0) / (t1 - t0)
                row = self.table[k - 1] * (1.0 - w) + self.table[k] * w
            xy[self.tracked] = row
        if self.crowd is not None:
            xy[self.live] = self.crowd.positions_at(t)[self.live_index]
        return xy, (self.appear <= t) & (t <= self.disappear)


def polygon_distance(poly: Array, points: Array) -> Array:
    """Signed distance from each point (k, 2) to a polygon's boundary: negative inside."""
    a = poly
    b = np.roll(poly, -1, axis=0)
    ab = b - a
    px, py = points[:, 0][:, None], points[:, 1][:, None]
    t = np.clip(((px - a[:, 0]) * ab[:, 0] + (py - a[:, 1]) * ab[:, 1]) / np.maximum((ab**2).sum(1), 1e-12), 0, 1)
    d = np.hypot(a[:, 0] + t * ab[:, 0] - px, a[:, 1] + t * ab[:, 1] - py).min(axis=1)
    # even-odd rule, vectorised over points and edges
    crosses = ((a[:, 1] > py) != (b[:, 1] > py)) & (
        px < (b[:, 0] - a[:, 0]) * (py - a[:, 1]) / np.where(b[:, 1] == a[:, 1], 1e-12, b[:, 1] - a[:, 1]) + a[:, 0])
    inside = crosses.sum(axis=1) % 2 == 1
    return np.where(inside, -d, d)
