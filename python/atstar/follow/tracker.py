"""Target tracking (ALGORITHM.md §11): scan clusters, a constant-velocity
Kalman filter in the odometry frame, and association that a static obstacle
cannot capture.

The clustering, the association and the filter run in C++
(``cpp/include/atstar/tracking.hpp``); this module converts and names.

The odometry frame is the robot's dead-reckoned frame (compass heading,
translation from odometry or its own commands): it drifts slowly, but over
the seconds a track lives it is a frame in which a walking person moves and a
box does not, so the filter's velocity is the person's over ground.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
import numpy.typing as npt

from .. import _core
from .config import FollowerConfig

__all__ = ["Clusters", "Estimate", "People", "Person", "Tracker", "cluster_points"]

Array = npt.NDArray[np.float64]

_EMPTY: Array = np.zeros((0, 2))
_CENTRED: Array = np.zeros((1, 3))  # one laser at the robot's centre


def _pairs(points: Any, name: str) -> Array:
    """``points`` as a C-contiguous (k, 2) float64 array of (x, y) metres."""
    if type(points) is np.ndarray and points.dtype == np.float64 and points.ndim == 2 and points.shape[1] == 2 \
            and points.flags.c_contiguous:
        return points
    try:
        a = np.asarray(points, dtype=np.float64)
    except (TypeError, ValueError):
        raise TypeError(f"{name}: expected an (k, 2) array of (x, y) metres, got {type(points).__name__}") from None
    if a.size == 0:
        return _EMPTY
    if a.ndim != 2 or a.shape[1] != 2:
        raise ValueError(f"{name}: expected an array of shape (k, 2) of (x, y) metres, got shape {a.shape}")
    return np.ascontiguousarray(a)


@dataclass(frozen=True)
class Clusters:
    """Scan points chained into clusters (all in the robot frame)."""

    start: npt.NDArray[np.intp]  # index of each cluster's first point
    stop: npt.NDArray[np.intp]  # one past its last point
    centre: Array  # (n, 2) the body centre a cluster stands for
    width: Array  # (n,) distance between its first and last point
    span: Array  # (n, 2) bearing interval (radians) of its points, seen from the robot
    static: npt.NDArray[np.bool_]  # was already there some time ago
    foreground: npt.NDArray[np.bool_]  # nothing nearer in the beams just beside it (not a fragment seen past an edge)
    continues: npt.NDArray[np.bool_]  # overlaps the points taken for the person last step


def cluster_points(points: Array, gap: float, body_radius: float, origin: tuple[float, float] = (0.0, 0.0),
                   old: Array | None = None, previous: Array | None = None) -> Clusters:
    """Chain consecutive scan points closer than ``gap`` into clusters.

    ``points`` are in beam order (robot frame). ``origin`` is the laser's
    position (the viewing rays start there). A cluster's centre is its
    centroid moved ``2 / pi x body_radius`` away from the laser (the visible
    half of a disc seen from afar has its centroid that far in front of the
    disc's centre). A cluster is static when at least half of its points lie
    within ``gap`` of the ``old`` points (where obstacles were some time ago,
    carried into this frame); it is in the foreground when the points just
    before and after it are farther from the laser than its own ends (a person
    in a corridor is; the end of a wall seen past a corner is not); it
    continues ``previous`` (the points taken for the person last step) when
    half of its points lie within ``gap`` of them. Computed in C++
    (``atstar._core.cluster_points``).
    """
    pts = _pairs(points, "points")
    olds = _EMPTY if old is None else _pairs(old, "old")
    prev = _EMPTY if previous is None else _pairs(previous, "previous")
    segments = np.array([[0.0, float(origin[0]), float(origin[1])]])
    start, stop, centre, width, span, static, foreground, continues = _core.cluster_points(
        pts, float(gap), float(body_radius), segments, olds, prev)
    return Clusters(start, stop, centre, width, span, static, foreground, continues)


@dataclass(frozen=True)
class Estimate:
    """The tracked person, in the robot frame (x forward, y left, metres)."""

    xy: tuple[float, float]
    velocity: tuple[float, float]  # over ground, robot axes (m/s)
    seen: bool  # a measurement (cluster, detector or camera bearing) this step
    age: float  # seconds since the last measurement
    points: npt.NDArray[np.intp]  # indices of the scan points that are the person's (may be empty)
    id: int = -1  # the followed track's id (Command.people), -1 when not from the tracker

    @property
    def distance(self) -> float:
        return math.hypot(*self.xy)

    @property
    def bearing(self) -> float:
        return math.atan2(self.xy[1], self.xy[0])


@dataclass(frozen=True)
class Person:
    """One tracked person, in the robot frame (REP-103: x forward, y left) now.

    ``id`` (the track's, kept while it lives), ``xy`` (m), ``velocity`` over
    ground in the robot's axes (m/s), ``covariance`` of the position
    ((xx, xy), (xy, yy), m²), ``confirmed`` (a person: the detector and the
    laser agreed, or it moved; tentative tracks are bodies that may be one),
    ``followed`` (the person being followed), ``seen`` (measured this step),
    ``age`` (seconds since the last measurement).
    """

    id: int
    xy: tuple[float, float]
    velocity: tuple[float, float]
    covariance: tuple[tuple[float, float], tuple[float, float]]
    confirmed: bool
    followed: bool
    seen: bool
    age: float

    @property
    def distance(self) -> float:
        return math.hypot(*self.xy)


@dataclass(frozen=True)
class People:
    """Every track of one step as arrays (robot frame): ``ids`` (k,), ``xy`` (k, 2) m,
    ``velocity`` (k, 2) m/s, ``covariance`` (k, 3: xx, xy, yy) m², ``confirmed``,
    ``followed``, ``seen`` (k,) flags, ``age`` (k,) s, ``points`` (k, 2) the
    [first, last) scan points of each track's measurement this step (a leg pair's span: the
    background seen between the legs included; the followed person's own are `Estimate.points`),
    ``still`` (k,) measured this step by a cluster where something already
    stood ``static_after`` s before. The followed person, when there is one,
    comes first. Iterating gives [`Person`][Person] objects."""

    ids: npt.NDArray[np.int64]
    xy: Array
    velocity: Array
    covariance: Array
    confirmed: npt.NDArray[np.bool_]
    followed: npt.NDArray[np.bool_]
    seen: npt.NDArray[np.bool_]
    age: Array
    points: npt.NDArray[np.int64]
    still: npt.NDArray[np.bool_]

    def __len__(self) -> int:
        return len(self.ids)

    def __getitem__(self, i: int) -> Person:
        c = self.covariance[i]
        return Person(int(self.ids[i]), (float(self.xy[i, 0]), float(self.xy[i, 1])),
                      (float(self.velocity[i, 0]), float(self.velocity[i, 1])),
                      ((float(c[0]), float(c[1])), (float(c[1]), float(c[2]))), bool(self.confirmed[i]),
                      bool(self.followed[i]), bool(self.seen[i]), float(self.age[i]))

    def __iter__(self) -> Any:
        return (self[i] for i in range(len(self)))

    @classmethod
    def none(cls) -> People:
        z2 = np.zeros((0, 2))
        nb = np.zeros(0, dtype=bool)
        return cls(np.zeros(0, dtype=np.int64), z2, z2, np.zeros((0, 3)), nb, nb, nb, np.zeros(0),
                   np.zeros((0, 2), dtype=np.int64), nb)


class Tracker:
    """Tracks everyone: the followed person from scan clusters, a detector or a camera bearing,
    and everyone else from leg-like clusters, leg pairs, body-sized clusters and detections.

    ``update(points, pose, dt, bearing=None, detection=None, old=None,
    segments=None)`` each step, with the scans' points (robot frame, each
    laser's in beam order, one laser after the other; ``segments`` says where
    each laser's points begin and where it stands, as
    [`atstar.follow.scans_points()`][atstar.follow.scans_points] gives it; None: one laser at the
    robot's centre), the robot's
    dead-reckoned pose (x, y, yaw) in the odometry frame, the step's time,
    a camera bearing (radians, robot frame) and/or a detector's position
    (robot frame), and the obstacle points of ``static_after`` seconds ago
    (robot frame). Returns an [`Estimate`][Estimate], or None when there is no
    track (never seen, or lost for longer than ``lost_timeout``).
    ``detections``: the detector's (x, y) of the other people it saw (robot
    frame; a detection of the followed person among them is recognised and
    left out). After each update `people` holds every track.

    Everyone else (``cpp/src/tracking.cpp``): two leg-like clusters side by side
    (each at most 0.25 m wide, centroids within 0.55 m) are one person's legs
    and a cluster at most 0.40 m wide in the foreground one person's legs seen together (the
    body's centre is the legs' centre); a wider person-sized cluster is a body.
    These candidates, and the detections that no laser candidate within
    ``detector_gate`` explains, are shared among the tracks by one global
    assignment per step (the Hungarian method on the Mahalanobis distance,
    gated at chi-square 9.21, 99 %, and ``gate_max``); a candidate no track
    takes starts a tentative track when a detector saw it or it is in the
    open where nothing stood ``static_after`` s ago. A track is confirmed
    when the detector and the laser agree on it twice, or once measured 3 times
    where nothing stood ``static_after`` s before and 0.5 m from where it was
    born; tracks die unseen for ``people_timeout``
    (tentative ones after 0.3 s); one within 0.35 m of the followed person or
    of an older track is a duplicate and dies. The followed person's own
    association comes first, as below, and takes both legs of a pair.

    Association and the filter run in C++ (``atstar._core.TrackerCore``,
    ``cpp/include/atstar/tracking.hpp``): a detector's position is refined by
    the person-sized cluster within ``detector_gate`` of it (a detection of the
    followed person must fit the prediction: within ``gate_min`` of it, or within
    ``gate_max`` and the 99.9 % Mahalanobis gate of the prediction's covariance and
    the detector's errors); otherwise the
    nearest person-sized cluster within the gate around the prediction is
    taken, clusters that contain the camera bearing first; a static cluster is
    not taken for a walking person (above 0.4 m/s) unless it continues the
    person's cluster of the last step; after a gap (0.5 s) a cluster must be
    confirmed by the camera or be a non-static one in the foreground within
    ``gate_min`` + 0.5 m/s x the gap of the prediction; a
    fragment seen past an edge only if confirmed or continuing. With only a
    bearing the filter takes a bearing update. Just lost, the track keeps its
    velocity only if the filter is sure of it (speed above 2 sigma).
    """

    def __init__(self, config: FollowerConfig | None = None) -> None:
        self.config = config or FollowerConfig()
        c = self.config
        self._core = _core.TrackerCore(c.cluster_gap, c.person_radius, c.person_max_width, c.detector_gate, c.gate_min,
                                       c.gate_growth, c.gate_max, c.accel_noise, c.coast_time, c.lost_timeout,
                                       people_timeout=c.people_timeout)
        self.people = People.none()

    def reset(self) -> None:
        self._core.reset()
        self.people = People.none()

    def follow(self, track_id: int) -> bool:
        """Follow the track ``track_id`` from now on; False when there is no such track."""
        if isinstance(track_id, bool) or not isinstance(track_id, (int, np.integer)):
            raise TypeError(f"track_id: expected a track's id (an int), got {track_id!r}")
        return bool(self._core.follow(int(track_id)))

    def unfollow(self) -> None:
        """Follow no one (the tracks are kept)."""
        self._core.unfollow()

    @property
    def has_track(self) -> bool:
        return bool(self._core.has_track)

    @property
    def ever_seen(self) -> bool:
        """True once the person has been seen (a measurement taken)."""
        return bool(self._core.ever_seen)

    def update(self, points: Array, pose: tuple[float, float, float], dt: float, bearing: float | None = None,
               detection: tuple[float, float] | None = None, old: Array | None = None,
               segments: Array | None = None, detections: Array | None = None) -> Estimate | None:
        segs = _CENTRED if segments is None else segments
        out = self._core.update(_pairs(points, "points"), segs, pose[0], pose[1], pose[2], dt, bearing, detection,
                                _EMPTY if old is None else _pairs(old, "old"),
                                _EMPTY if detections is None else _pairs(detections, "detections"))
        self.people = People(*self._core.people())
        if out is None:
            return None
        x, y, vx, vy, seen, age, first, last, tid, gap_first, gap_last = out
        mine = np.arange(first, last, dtype=np.intp)
        if gap_last > gap_first:  # the background seen between their legs is not theirs
            mine = np.concatenate([mine[:gap_first - first], mine[gap_last - first:]])
        return Estimate((x, y), (vx, vy), seen, age, mine, tid)
