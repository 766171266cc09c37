"""The robot's person detector (issue 24): every person in the camera's field of
view, as a detector sees them, instead of the oracle camera.

A [`Detector`][Detector] (the scenario's ``detector`` section) sees each person (the
followed one and every disc that is a person) in its field of view and range
whose body is at least ``visible_fraction`` unoccluded (by tall obstacles, the
map's walls and other people's bodies), detects each with probability
``recall``, reports their bearing with ``bearing_noise_deg`` and their range
with a noise of ``range_noise x range²`` (a depth camera's quadratic error),
adds Poisson(``false_positives``) false detections a frame anywhere in its
field of view, gives each detection an appearance ``similarity`` to the
followed person (noisy, so that re-identification can be imperfect), and
delivers each frame ``latency`` seconds after it was taken: at the first
control cycle after that, with its ``age``. The detections of a frame are in
bearing order, right to left: nothing in the list says which one is the
followed person. ``detector: ideal`` keeps the oracle camera
([`atstar.sim.sensors.Camera`][atstar.sim.sensors.Camera]): the followed person alone, at once,
similarity 1. Defaults and their sources: docs/sensors.md.
"""

from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass, fields
from typing import Any

import numpy as np
import numpy.typing as npt

from .. import _core
from .world import World

__all__ = ["Detection", "Detector", "DetectorStream"]

Array = npt.NDArray[np.float64]

#: Where the visibility rays cross a body, in body radii either side of the centre line.
_SILHOUETTE = np.array([-0.8, -0.4, 0.0, 0.4, 0.8])
#: False detections lie at least this far (m) from the camera.
_FP_NEAREST = 0.5


@dataclass(frozen=True)
class Detection:
    """One detection, with the fields of ``atstar.follow.Detection`` (issue 22): ``bearing``
    (radians, robot frame), ``range`` (m; None for a bearing-only detector), ``similarity`` (the
    appearance score against the followed person, 0..1; None when there is none) and ``age``
    (seconds from the image to the scan it comes with)."""

    bearing: float
    range: float | None
    similarity: float | None
    age: float

    @property
    def xy(self) -> tuple[float, float] | None:
        """The position (x, y) in the robot frame when it was seen, or None (bearing only)."""
        if self.range is None:
            return None
        return (self.range * math.cos(self.bearing), self.range * math.sin(self.bearing))


@dataclass(frozen=True)
class Detector:
    """A person detector on an RGB-D camera at the robot's centre (defaults and sources:
    docs/sensors.md).

    ``fov_deg`` / ``max_range``: what it covers; ``recall``: the chance it detects a visible
    person in a frame; ``false_positives``: the mean number of false detections a frame;
    ``bearing_noise_deg`` (σ, degrees) and ``range_noise`` (σ = range_noise x range², 1/m);
    ``latency`` (s from the image to the detection); ``similarity_target`` /
    ``similarity_other`` / ``similarity_noise``: the appearance score's mean for the followed
    person and for anyone (or anything) else, and its σ (clipped to [0, 1]);
    ``visible_fraction``: how much of a body's width must be unoccluded for it to be
    detectable at all.
    """

    fov_deg: float = 57.0
    max_range: float = 8.0
    recall: float = 0.85
    false_positives: float = 0.15
    bearing_noise_deg: float = 0.5
    range_noise: float = 0.0016
    latency: float = 0.05
    similarity_target: float = 0.64
    similarity_other: float = 0.30
    similarity_noise: float = 0.15
    visible_fraction: float = 0.5

    def __post_init__(self) -> None:
        for f in fields(self):
            v = getattr(self, f.name)
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
                raise ValueError(f"{f.name}: expected a finite number, got {v!r}")
        checks = {
            "fov_deg": (0.0, 360.0, False), "max_range": (0.0, math.inf, False), "recall": (0.0, 1.0, True),
            "false_positives": (0.0, math.inf, True), "bearing_noise_deg": (0.0, math.inf, True),
            "range_noise": (0.0, math.inf, True), "latency": (0.0, math.inf, True),
            "similarity_target": (0.0, 1.0, True), "similarity_other": (0.0, 1.0, True),
            "similarity_noise": (0.0, math.inf, True), "visible_fraction": (0.0, 1.0, False)}
        for name, (lo, hi, closed) in checks.items():
            v = getattr(self, name)
            if not ((lo <= v if closed else lo < v) and v <= hi):
                bracket = "[" if closed else "("
                raise ValueError(f"{name}: expected a value in {bracket}{lo}, {hi}], got {v!r}")

    @classmethod
    def from_dict(cls, data: dict[str, Any], base: Detector | None = None) -> Detector:
        """A detector from the scenario's mapping of keys, over ``base`` (default: the defaults)."""
        values = {f.name: getattr(base or cls(), f.name) for f in fields(cls)}
        unknown = sorted(set(data) - set(values))
        if unknown:
            raise ValueError(f"unknown key(s) {', '.join(map(repr, unknown))}; allowed: {', '.join(sorted(values))}")
        return cls(**{**values, **data})

    def observe(self, world: World, pose: tuple[float, float, float], rng: np.random.Generator,
                with_range: bool = True) -> list[Detection]:
        """The detections of one frame taken now (age 0), in bearing order."""
        xy, radius = _people(world)
        ox, oy, theta = pose
        dx, dy = xy[:, 0] - ox, xy[:, 1] - oy
        dist = np.hypot(dx, dy)
        # bearings in the robot frame, wrapped to (-pi, pi]: the visible ones are within the half field of view
        bearing = np.arctan2(np.sin(np.arctan2(dy, dx) - theta), np.cos(np.arctan2(dy, dx) - theta))
        half = math.radians(self.fov_deg) / 2
        seen = np.flatnonzero((np.abs(bearing) <= half) & (dist <= self.max_range) & (dist > radius))
        if len(seen):
            seen = seen[self._visible(world, (ox, oy), xy[seen], radius[seen], dist[seen])]
        k = len(seen)
        # the draws: for each candidate whether it is detected and its three noises, then the false positives
        u = rng.random(k + 1)
        n_false = _poisson(self.false_positives, float(u[k]))
        z = rng.standard_normal(3 * k + n_false)
        out = []
        sigma_b = math.radians(self.bearing_noise_deg)
        for j in range(k):
            if u[j] >= self.recall:
                continue
            i = int(seen[j])
            r = float(dist[i])
            mean = self.similarity_target if i == 0 else self.similarity_other
            b = float(bearing[i]) + sigma_b * float(z[3 * j])
            b = b - 2 * math.pi if b > math.pi else b + 2 * math.pi if b <= -math.pi else b
            out.append(Detection(b, max(0.0, r + self.range_noise * r * r * float(z[3 * j + 1])) if with_range else None,
                                 _clip(mean + self.similarity_noise * float(z[3 * j + 2])), 0.0))
        if n_false:
            where = rng.random((n_false, 2))
            for j in range(n_false):
                r = max(_FP_NEAREST, self.max_range * math.sqrt(float(where[j, 1])))  # uniform over the view's area
                out.append(Detection((2.0 * float(where[j, 0]) - 1.0) * half, r if with_range else None,
                                     _clip(self.similarity_other + self.similarity_noise * float(z[3 * k + j])), 0.0))
        if len(out) > 1:
            out.sort(key=lambda d: d.bearing)
        return out

    def _visible(self, world: World, origin: tuple[float, float], centre: Array, radius: Array,
                 dist: Array) -> npt.NDArray[np.bool_]:
        """Which bodies are at least ``visible_fraction`` unoccluded: rays from the camera across
        each body's width, each blocked by anything tall it meets before it reaches that body
        (cast in C++, ``atstar._core.visible_fraction``; with a map, in numpy and on the map)."""
        if world.map is not None and world.map.tall:
            return visible_share(world, origin, centre, radius, dist, self.max_range) >= self.visible_fraction - 1e-12
        p = world.person
        bodies = np.empty((len(centre), 3))
        bodies[:, :2], bodies[:, 2] = centre, radius
        share: Array = _core.visible_fraction(float(origin[0]), float(origin[1]), bodies, _SILHOUETTE,
                                              world.segments(tall_only=True),
                                              world.circles(tall_only=True, extra=(p.x, p.y, p.radius)),
                                              float(self.max_range))
        visible: npt.NDArray[np.bool_] = share >= self.visible_fraction - 1e-12
        return visible


def visible_share(world: World, origin: tuple[float, float], centre: Array, radius: Array, dist: Array,
                  max_range: float) -> Array:
    """The share of each body's silhouette rays that reach it unoccluded, in numpy (and against the
    world's map): what ``atstar._core.visible_fraction`` computes, for worlds with a map."""
    ox, oy = origin
    u = (centre - np.asarray(origin)) / dist[:, None]
    normal = np.stack([-u[:, 1], u[:, 0]], axis=1)
    points = centre[:, None, :] + (_SILHOUETTE[None, :, None] * radius[:, None, None]) * normal[:, None, :]
    w = points - np.asarray(origin)  # (k, S, 2)
    length = np.hypot(w[..., 0], w[..., 1])
    angles = np.ascontiguousarray(np.arctan2(w[..., 1], w[..., 0]).reshape(-1))
    # where each ray enters its own body
    along = (w[..., 0] * u[:, None, 0] + w[..., 1] * u[:, None, 1]) / length * dist[:, None]
    off2 = np.maximum(dist[:, None] ** 2 - along**2, 0.0)
    entry = (along - np.sqrt(np.maximum(radius[:, None] ** 2 - off2, 0.0))).reshape(-1)
    p = world.person
    seg = world.segments(tall_only=True)
    circ = world.circles(tall_only=True, extra=(p.x, p.y, p.radius))
    hits: Array = _core.cast_rays(float(ox), float(oy), angles, seg, circ, float(max_range))
    if world.map is not None and world.map.tall:
        hits = np.minimum(hits, world.map.cast((ox, oy), angles, float(max_range)))
    clear = (hits >= entry - 1e-9).reshape(len(centre), len(_SILHOUETTE))
    share: Array = clear.mean(axis=1)
    return share


def _clip(v: float) -> float:
    return float(min(1.0, max(0.0, v)))


def _people(world: World) -> tuple[Array, Array]:
    """Every person's centre (k, 2) and body radius (k,) now, the followed person first (index 0)."""
    p = world.person
    if not world.discs:
        return np.array([[p.x, p.y]]), np.array([p.radius])
    xy, present = world.disc_states(world.t)
    table = world.disc_arrays()
    keep = np.flatnonzero(present & table.person)
    centres = np.empty((len(keep) + 1, 2))
    centres[0] = (p.x, p.y)
    centres[1:] = xy[keep]
    radius = np.empty(len(keep) + 1)
    radius[0] = p.radius
    radius[1:] = table.radius[keep]
    return centres, radius


def _poisson(mean: float, u: float) -> int:
    """The Poisson(``mean``) count whose cumulative probability first reaches ``u`` (0 <= u < 1)."""
    n, term = 0, math.exp(-mean)
    total = term
    while total <= u and n < 1000:
        n += 1
        term *= mean / n
        total += term
    return n


class DetectorStream:
    """A detector's frames in time: one taken each control cycle, each delivered at the first cycle
    at least ``latency`` seconds later, with its age then (the newest ready frame; each once)."""

    def __init__(self, latency: float) -> None:
        self.latency = float(latency)
        self._frames: deque[tuple[float, list[Detection]]] = deque()

    def push(self, t: float, detections: list[Detection]) -> None:
        """A frame taken at time ``t`` (s)."""
        self._frames.append((t, detections))

    def ready(self, now: float) -> list[Detection] | None:
        """The newest frame ready at ``now`` with each detection's age, or None when none is."""
        newest = None
        while self._frames and self._frames[0][0] + self.latency <= now + 1e-9:
            newest = self._frames.popleft()
        if newest is None:
            return None
        t, dets = newest
        age = round(now - t, 9)
        return [Detection(d.bearing, d.range, d.similarity, age) for d in dets]
