"""Poses in time: the motion between two odometry poses, odometry interpolated to a stamp
([`OdometryBuffer`][OdometryBuffer]), and a point seen at one pose carried to another."""

from __future__ import annotations

import bisect
import math

from ..frames import wrap

__all__ = ["OdometryBuffer", "carry_point", "relative_pose"]

def relative_pose(previous: tuple[float, float, float], current: tuple[float, float, float]
                  ) -> tuple[float, float, float]:
    """``current`` in the frame of ``previous``: ``(dx, dy, dyaw)``, the motion
    between two odometry poses as [`atstar.Follower.step()`][atstar.Follower.step] takes it
    (``odometry=``, in the previous robot frame)."""
    px, py, pyaw = (float(v) for v in previous)
    cx, cy, cyaw = (float(v) for v in current)
    c, s = math.cos(pyaw), math.sin(pyaw)
    dx, dy = cx - px, cy - py
    return (c * dx + s * dy, -s * dx + c * dy, float(wrap(cyaw - pyaw)))


def _compose(pose: tuple[float, float, float], point: tuple[float, float]) -> tuple[float, float]:
    x, y, yaw = pose
    c, s = math.cos(yaw), math.sin(yaw)
    return (x + c * point[0] - s * point[1], y + s * point[0] + c * point[1])


def _inverse(pose: tuple[float, float, float], point: tuple[float, float]) -> tuple[float, float]:
    x, y, yaw = pose
    c, s = math.cos(yaw), math.sin(yaw)
    dx, dy = point[0] - x, point[1] - y
    return (c * dx + s * dy, -s * dx + c * dy)


def carry_point(point: tuple[float, float], at: tuple[float, float, float] | None,
                now: tuple[float, float, float] | None) -> tuple[float, float]:
    """A point seen in the base frame when the robot stood at odometry pose ``at``, in the base
    frame at pose ``now`` (unchanged when either is None or they are the same pose)."""
    if at is None or now is None or at == now:
        return point
    return _inverse(now, _compose(at, point))


class OdometryBuffer:
    """Odometry poses by stamp (ns), interpolated to any stamp in between.

    A stamp before the first pose gives None; after the last, the last pose
    (no extrapolation: the motion left out is counted at the next scan, since
    the motion between scans is the difference of the poses there). Poses
    older than ``keep_ns`` before the newest are forgotten.
    """

    def __init__(self, keep_ns: int = 2_000_000_000) -> None:
        self.keep_ns = keep_ns
        self._t: list[int] = []
        self._pose: list[tuple[float, float, float]] = []

    def __len__(self) -> int:
        return len(self._t)

    @property
    def newest(self) -> int | None:
        return self._t[-1] if self._t else None

    def add(self, t_ns: int, pose: tuple[float, float, float]) -> bool:
        """Add a pose; one older than the newest is refused (returns False)."""
        if self._t and t_ns < self._t[-1]:
            return False
        if self._t and t_ns == self._t[-1]:
            self._pose[-1] = pose
            return True
        self._t.append(t_ns)
        self._pose.append(pose)
        cut = 0
        while cut < len(self._t) - 2 and self._t[cut + 1] < t_ns - self.keep_ns:
            cut += 1
        if cut:
            del self._t[:cut], self._pose[:cut]
        return True

    def at(self, t_ns: int) -> tuple[float, float, float] | None:
        if not self._t or t_ns < self._t[0]:
            return None
        if t_ns >= self._t[-1]:
            return self._pose[-1]
        i = bisect.bisect_right(self._t, t_ns)
        t0, t1 = self._t[i - 1], self._t[i]
        p0, p1 = self._pose[i - 1], self._pose[i]
        if t_ns == t0:
            return p0
        f = (t_ns - t0) / (t1 - t0)
        return (p0[0] + f * (p1[0] - p0[0]), p0[1] + f * (p1[1] - p0[1]), float(wrap(p0[2] + f * wrap(p1[2] - p0[2]))))
