"""Laser scans as sensor_msgs/LaserScan holds them (ROS REP-117), and the hit
points they give in the robot frame."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
import numpy.typing as npt

from .. import _core
from .footprint import Footprint

__all__ = ["Scan", "ScanReading", "as_scan", "as_scans", "read_scans", "scan_points", "scans_points"]

Array = npt.NDArray[np.float64]


@dataclass(frozen=True)
class Scan:
    """A planar laser scan (the fields of sensor_msgs/LaserScan that matter).

    ``ranges[i]`` is measured along ``angle_min + i * angle_increment``
    (radians, the laser's frame: 0 ahead, counter-clockwise positive). REP-117:
    ``+inf`` no return within range, ``-inf`` an object too close to measure,
    NaN an invalid reading; finite values outside ``[range_min, range_max]``
    are invalid too.
    """

    ranges: Array
    angle_min: float
    angle_increment: float
    range_min: float = 0.0
    range_max: float = math.inf

    def __post_init__(self) -> None:
        try:
            r = np.asarray(self.ranges, dtype=float)
        except (TypeError, ValueError):
            raise TypeError(f"ranges: expected a sequence of numbers, got {type(self.ranges).__name__}") from None
        if r.ndim != 1 or len(r) == 0:
            raise ValueError(f"ranges: expected a non-empty 1-D sequence, got shape {r.shape}")
        object.__setattr__(self, "ranges", r)
        for name in ("angle_min", "angle_increment", "range_min", "range_max"):
            v = getattr(self, name)
            if isinstance(v, bool) or not isinstance(v, (int, float, np.floating, np.integer)):
                raise TypeError(f"{name}: expected a number, got {v!r}")
            object.__setattr__(self, name, float(v))
        if not (math.isfinite(self.angle_min) and math.isfinite(self.angle_increment) and self.angle_increment != 0):
            raise ValueError(f"angle_min, angle_increment: expected finite angles with a nonzero increment, got "
                             f"{self.angle_min!r}, {self.angle_increment!r}")
        if not (math.isfinite(self.range_min) and self.range_min >= 0):
            raise ValueError(f"range_min: expected a finite value >= 0, got {self.range_min!r}")
        if not (self.range_max > self.range_min):
            raise ValueError(f"range_max: expected a value > range_min ({self.range_min}), got {self.range_max!r}")

    @classmethod
    def checked(cls, ranges: Array, angle_min: float, angle_increment: float, range_min: float,
                range_max: float) -> Scan:
        """A scan from values the caller has already checked (a float64 1-D array, finite angles,
        a nonzero increment, 0 <= range_min < range_max): no validation, for a simulator's 10 kHz loop."""
        scan = object.__new__(cls)
        for name, value in (("ranges", ranges), ("angle_min", angle_min), ("angle_increment", angle_increment),
                            ("range_min", range_min), ("range_max", range_max)):
            object.__setattr__(scan, name, value)
        return scan

    @property
    def angles(self) -> Array:
        """The beam angles (radians, laser frame)."""
        a: Array = self.angle_min + self.angle_increment * np.arange(len(self.ranges), dtype=np.float64)
        return a


def as_scan(scan: Any) -> Scan:
    """A [`Scan`][Scan] from anything with LaserScan's fields: a ROS message, a
    rosbags message, a dict, a namespace (duck typing)."""
    if isinstance(scan, Scan):
        return scan
    def get(key: str) -> Any:
        return scan.get(key) if isinstance(scan, dict) else getattr(scan, key, None)

    missing = [k for k in ("angle_min", "angle_increment", "ranges") if get(k) is None]
    if missing:
        raise TypeError(f"scan: expected the fields of sensor_msgs/LaserScan, missing {', '.join(missing)} "
                        f"(got {type(scan).__name__})")
    range_max = get("range_max")
    return Scan(ranges=get("ranges"), angle_min=get("angle_min"), angle_increment=get("angle_increment"),
                range_min=get("range_min") or 0.0, range_max=math.inf if range_max in (None, 0, 0.0) else range_max)


def as_scans(scan: Any, count: int) -> list[Scan]:
    """One [`Scan`][Scan] per laser mount: ``scan`` is one scan (``count`` 1) or a list / tuple of
    ``count`` of them, in the mounts' order (see [`as_scan()`][as_scan] for what a scan may be)."""
    if isinstance(scan, (list, tuple)):
        if len(scan) != count:
            raise ValueError(f"scan: expected one scan per laser mount ({count}, FollowerConfig.mounts), "
                             f"got {len(scan)}")
        return [as_scan(s) for s in scan]
    if count != 1:
        raise ValueError(f"scan: expected a list of {count} scans, one per laser mount (FollowerConfig.mounts), "
                         f"got one {type(scan).__name__}")
    return [as_scan(scan)]


@dataclass(frozen=True)
class ScanReading:
    """One cycle's scans read into points ([`read_scans()`][read_scans]).

    ``points``: every laser's points (robot frame, m), one laser after the other, the robot's
    own returns dropped; ``segments``: where each laser's points begin and where the laser stands
    ((k, 3) of begin, x, y), as [`atstar.follow.cluster_points()`][atstar.follow.cluster_points] and the tracker take them;
    ``self_returns``: returns inside the footprint, dropped; ``blind``: the indices of the scans
    with no reading that tells of the world (REP-117: every reading NaN, an error code, out of
    limits, or the robot itself; an all-``+inf`` scan is valid, "nothing within range");
    ``beams``: per scan, the indices of the beams whose return gave a point, beyond the
    footprint (the space along such a beam, up to the return, was seen free).
    """

    points: Array
    segments: Array
    self_returns: int
    blind: tuple[int, ...]
    beams: tuple[npt.NDArray[np.int64], ...] = ()


def read_scans(scans: list[Scan], mounts: tuple[tuple[float, float, float], ...],
               footprint: Footprint | None = None) -> ScanReading:
    """Every scan's points in the robot frame (see [`scan_points()`][scan_points]), without the returns inside
    ``footprint``, and what the readings were ([`ScanReading`][ScanReading])."""
    fp = None if footprint is None else footprint.core
    parts, beams, own, blind = [], [], 0, []
    for i, (sc, m) in enumerate(zip(scans, mounts)):
        ranges = sc.ranges if sc.ranges.flags.c_contiguous else np.ascontiguousarray(sc.ranges)
        pts, idx, (n, inside, _close, no_return, _bad) = _core.scan_points(
            ranges, sc.angle_min, sc.angle_increment, sc.range_min, sc.range_max, float(m[0]), float(m[1]),
            float(m[2]), fp)
        parts.append(pts)
        beams.append(idx)
        own += inside
        if n == 0 and no_return == 0:
            blind.append(i)
    if len(parts) == 1:
        return ScanReading(parts[0], np.array([[0.0, mounts[0][0], mounts[0][1]]]), int(own), tuple(blind),
                           tuple(beams))
    begins = np.cumsum([0] + [len(p) for p in parts[:-1]])
    segments = np.array([[b, m[0], m[1]] for b, m, p in zip(begins, mounts, parts) if len(p)] or [[0.0, 0.0, 0.0]],
                        dtype=np.float64)
    return ScanReading(np.ascontiguousarray(np.concatenate(parts)), segments, int(own), tuple(blind), tuple(beams))


def scans_points(scans: list[Scan], mounts: tuple[tuple[float, float, float], ...],
                 footprint: Footprint | None = None) -> tuple[Array, Array]:
    """Every scan's points (robot frame, m), one laser after the other, and the segments
    that say where each laser's points begin: a (k, 3) array of (begin, x, y) with the
    laser's position (m, robot frame), as [`atstar.follow.cluster_points()`][atstar.follow.cluster_points] and the
    tracker take them. Returns inside ``footprint`` are dropped ([`read_scans()`][read_scans] also
    counts them)."""
    reading = read_scans(scans, mounts, footprint)
    return reading.points, reading.segments


def scan_points(scan: Scan, laser_pose: tuple[float, float, float] = (0.0, 0.0, 0.0),
                footprint: Footprint | None = None) -> tuple[Array, npt.NDArray[np.intp]]:
    """The scan's obstacle points in the robot frame and their beam indices.

    Returns ``(points, beams)``: an ``(k, 2)`` array of (x, y) metres and the
    index of each point's beam. REP-117: valid finite ranges (within
    ``[range_min, range_max]``) give a point; ``-inf`` (too close to measure)
    gives a point at ``range_min`` (an obstacle is there, as near as can be);
    ``+inf`` (nothing within range), NaN (invalid) and finite values outside
    ``[range_min, range_max]`` give none: so does ``0.0``, the error code
    Hokuyo drivers write, below any ``range_min`` > 0 (a scan that says
    ``range_min`` 0 makes a 0.0 a return at the laser: contact, the safe reading). Points strictly inside
    ``footprint`` (the robot's own body) are dropped. ``laser_pose`` is the
    scanner's (x, y, yaw) in the robot frame. Computed in C++
    (``atstar._core.scan_points``).
    """
    ranges = scan.ranges if scan.ranges.flags.c_contiguous else np.ascontiguousarray(scan.ranges)
    lx, ly, lyaw = laser_pose
    points, beams, _ = _core.scan_points(ranges, scan.angle_min, scan.angle_increment, scan.range_min,
                                         scan.range_max, float(lx), float(ly), float(lyaw),
                                         None if footprint is None else footprint.core)
    return points, beams
