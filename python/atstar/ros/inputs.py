"""What the follower node does with its messages, without ROS: stamps, odometry,
the person, staleness, then one [`atstar.Follower.step()`][atstar.Follower.step] per cycle.

[`FollowerInputs`][FollowerInputs] is fed messages (anything shaped like them: rclpy
messages in the node, dicts in ``atstar run --as-messages``) with the time
they were received on the node's clock, and returns a [`atstar.sim.Cycle`][atstar.sim.Cycle]
(the simulator's type: one for both) for each scan of the first laser (the one that drives the cycle):

- every message is checked first; a bad one (a NaN or out-of-range header,
  scan metadata, orientation, pose, twist, person point) is dropped and
  counted in `FollowerInputs.dropped` by topic role and reason, never
  raised. NaN, +-inf and 0.0 in ``ranges`` are readings and go to the follower.
- the odometry is matched to each scan by stamp (interpolated, see
  [`OdometryBuffer`][atstar.ros.odometry.OdometryBuffer]); the motion between two
  scans is the relative pose of the odometry at their stamps. A scan that
  arrives before the odometry covering its stamp (none stamped at or after
  it yet) waits for it, at most ``odom_wait_s`` (one odometry period, as
  tf2's message filter waits for a transform): `on_odom()` steps it when that
  odometry comes, `poll()` once it has waited that long, with the latest pose
  then (counted in `FollowerInputs.odom_late`). A newer scan meanwhile steps
  it at once and waits in its place. Without any odometry yet, nothing waits.
- a person (PointStamped / PoseStamped) in the base frame is carried by the
  odometry from its stamp to the scan's; one in the odometry frame is put into
  the base frame at the scan's stamp. It is used once, at the first scan
  stamped at or after it (a newer one replaces it before that); one older
  than ``stale_s`` at that scan counts as not seen. So is a bearing, by its
  receive time (std_msgs/Float64 has no stamp), and the detector's people.
- no scan for ``stale_s`` (by receive time), or a heading received longer ago
  than that, makes the cycle "stale": the node publishes a zero command.
  After any zero command (stale, failed, the watchdog's) the follower's next
  command ramps from standstill within its limits ([`atstar.Follower.halt()`][atstar.Follower.halt]);
  ``dt`` stays the time since its last step (the tracker predicts over it).
- a step that raises (any exception) makes the cycle "error": a zero command,
  the exception named in ``reason`` and counted in `FollowerInputs.errors`; the next
  scan is stepped as usual.
"""

from __future__ import annotations

import inspect
import math
from collections import Counter
from typing import Any

from ..sim import Cycle
from .fields import _has
from .odometry import OdometryBuffer, _inverse, carry_point, relative_pose
from .reading import (
    _odometry_with_stamp,
    _scan_with_stamp,
    check_imu,
    check_odometry,
    frame_of,
    people_from_msg,
    point_from_msg,
    stamp_ns,
    yaw_from_msg,
)

__all__ = ["ODOM_WAIT_S", "SET_TARGET_RANGE", "STALE_S", "FollowerInputs", "choose_nearest_ahead", "choose_track",
           "describe", "follower_takes", "nearest_ahead"]

#: A scan stream silent for this long, or a heading this old (seconds), stops the robot.
STALE_S = 0.5
#: A scan early for its odometry waits for it at most this long (s): one period of 20 Hz odometry.
ODOM_WAIT_S = 0.05


#: ``~/set_target`` picks the nearest tracked person ahead within this distance (m).
SET_TARGET_RANGE = 3.0
#: The follower method that makes a track the followed person (the one place that names it).
CHOOSE_TRACK = "set_target"


def nearest_ahead(people: Any, max_range: float = SET_TARGET_RANGE) -> Any:
    """The nearest of ``people`` (items with ``.xy`` in the base frame) ahead of the robot (x > 0)
    within ``max_range`` m, or None."""
    ahead = [p for p in people or () if p.xy[0] > 0 and math.hypot(*p.xy) <= max_range]
    return min(ahead, key=lambda p: math.hypot(*p.xy)) if ahead else None


def choose_nearest_ahead(follower: Any, command: Any) -> tuple[bool, str]:
    """``~/set_target``: make the nearest track ahead within `SET_TARGET_RANGE` of the last
    command's ``people`` the followed person. Returns (success, message)."""
    choose = getattr(follower, CHOOSE_TRACK, None)
    if follower is None:
        return False, "the node is not configured"
    if choose is None:
        return False, f"this follower tracks one person and cannot switch (it has no Follower.{CHOOSE_TRACK})"
    if command is None:
        return False, "no cycle yet: nobody tracked (call again after the first scan)"
    if not hasattr(command, "people"):
        return False, "this follower's commands carry no people (Command.people): nobody to choose from"
    person = nearest_ahead(command.people)
    if person is None:
        return False, f"no tracked person ahead within {SET_TARGET_RANGE:g} m"
    choose(person.id)
    return True, f"following track {person.id} at ({person.xy[0]:.2f}, {person.xy[1]:.2f}) m"


def choose_track(follower: Any, track_id: Any) -> tuple[bool, str]:
    """``~/target_id`` (std_msgs/Int32): make track ``track_id`` (an id of ``Command.people``) the
    followed person. Returns (success, message); an unknown id changes nothing."""
    choose = getattr(follower, CHOOSE_TRACK, None)
    if choose is None:
        return False, f"this follower cannot switch (it has no Follower.{CHOOSE_TRACK})"
    if isinstance(track_id, bool) or not isinstance(track_id, int):
        return False, f"target_id: expected a track's id (an integer), got {track_id!r}"
    if not choose(track_id):
        return False, f"no track {track_id}: the follower goes on as it was"
    return True, f"following track {track_id}"


def describe(exc: BaseException) -> str:
    """An exception in one line: its type and message (``ZeroDivisionError: division by zero``)."""
    text = " ".join(str(exc).split())
    return f"{type(exc).__name__}: {text}" if text else type(exc).__name__


def follower_takes(follower: Any, name: str) -> bool:
    """Whether ``follower.step`` takes the keyword ``name`` (the one place that asks: ``detections``
    comes with a newer follower)."""
    try:
        return name in inspect.signature(follower.step).parameters
    except (TypeError, ValueError):
        return False


class FollowerInputs:
    """Messages in, [`atstar.Follower.step()`][atstar.Follower.step] calls out (see the module's docstring).

    ``follower``: an [`atstar.Follower`][atstar.Follower]; ``lasers``: how many scan
    topics (scans of laser 0 drive the cycle; with several, the latest scan of
    each goes in as a list, in order); ``heading``: "imu" (sensor_msgs/Imu) or
    "odom" (the odometry's yaw), or any heading message given to `on_heading()`;
    ``base_frame`` / ``odom_frame``: the frames a person may be given in;
    ``person_max_range`` (m): a person farther from the robot is out of range
    (dropped); ``odom_wait_s`` (s, >= 0): how long a scan waits for the
    odometry covering its stamp; ``still_without_odometry``: with no odometry
    at all, the robot is taken to stand between scans (a bag's robot did not
    execute these commands) rather than to have executed its last command.
    """

    def __init__(self, follower: Any, *, lasers: int = 1, heading: str = "imu", base_frame: str = "base_link",
                 odom_frame: str = "odom", stale_s: float = STALE_S, person_max_range: float = 20.0,
                 odom_wait_s: float = ODOM_WAIT_S, still_without_odometry: bool = False) -> None:
        if heading not in ("imu", "odom"):
            raise ValueError(f"heading: expected 'imu' or 'odom', got {heading!r}")
        if isinstance(lasers, bool) or not isinstance(lasers, int) or lasers < 1:
            raise ValueError(f"lasers: expected a count >= 1, got {lasers!r}")
        if isinstance(odom_wait_s, bool) or not isinstance(odom_wait_s, (int, float)) or \
                not (math.isfinite(odom_wait_s) and odom_wait_s >= 0):
            raise ValueError(f"odom_wait_s: expected seconds >= 0, got {odom_wait_s!r}")
        self.follower, self.lasers, self.heading_source = follower, lasers, heading
        self.base_frame, self.odom_frame = base_frame.lstrip("/"), odom_frame.lstrip("/")
        self.stale_ns = int(stale_s * 1e9)
        self.odom_wait_ns = int(round(odom_wait_s * 1e9))
        self.still_without_odometry = still_without_odometry
        self.odom_late = 0  # scans that went on with the latest pose after waiting odom_wait_s
        self.person_max_range = person_max_range
        self.takes_detections = follower_takes(follower, "detections")
        self.dropped: Counter[str] = Counter()
        self.received: Counter[str] = Counter()
        self.errors = 0  # steps that raised
        self.last_error = ""
        self.odom = OdometryBuffer()
        self.reset_clock(None)

    def reset_clock(self, now_ns: int | None) -> None:
        """Forget every message (activation): staleness counts from ``now_ns``."""
        self.scans: list[tuple[int, Any] | None] = [None] * self.lasers  # (receive time, Scan)
        self.heading: tuple[int, float] | None = None  # (receive time, yaw)
        self.person: tuple[int, str, tuple[float, float]] | None = None  # (stamp, frame, xy)
        self.bearing: tuple[int, float] | None = None  # (receive time, radians)
        self.people: tuple[int, str, list[Any]] | None = None  # (stamp, frame, detections)
        self.similarities: tuple[int, Any] | None = None  # (receive time, message)
        self.prev_stamp: int | None = None
        self.prev_pose: tuple[float, float, float] | None = None
        self.held: tuple[int, Any, Any, int] | None = None  # a scan waiting for odometry: stamp, Scan, msg, receive
        self.odom = OdometryBuffer()
        self.since = now_ns  # staleness counts from here before the first scan

    def _drop(self, role: str, exc: BaseException) -> None:
        self.dropped[role] += 1
        self.last_drop = f"{role}: {' '.join(str(exc).split())}"

    # -- the messages -------------------------------------------------------

    def on_imu(self, msg: Any, now_ns: int) -> None:
        self.received["imu"] += 1
        try:
            yaw = check_imu(msg)
        except (TypeError, ValueError) as exc:
            return self._drop("imu", exc)
        if self.heading_source == "imu":
            self.heading = (now_ns, yaw)

    def on_heading(self, msg: Any, now_ns: int) -> None:
        """A heading from a topic of its own, whatever ``heading`` says: sensor_msgs/Imu (checked as
        `on_imu()` checks it), nav_msgs/Odometry (its yaw) or std_msgs/Float64 (radians)."""
        self.received["heading"] += 1
        try:
            if _has(msg, "orientation"):
                yaw = check_imu(msg, "heading")
            elif _has(msg, "pose"):
                yaw = check_odometry(msg, "heading")[2]
            else:
                yaw = yaw_from_msg(msg, "heading")
        except (TypeError, ValueError) as exc:
            return self._drop("heading", exc)
        self.heading = (now_ns, yaw)

    def on_odom(self, msg: Any, now_ns: int) -> Cycle | None:
        """An odometry message; the cycle of a scan that waited for it (its stamp covers the scan's), or None."""
        self.received["odom"] += 1
        try:
            pose, t = _odometry_with_stamp(msg, "odom")
        except (TypeError, ValueError) as exc:
            self._drop("odom", exc)
            return None
        if not self.odom.add(t, pose):
            self._drop("odom", ValueError(f"stamp {t} ns is older than the last one"))
            return None
        if self.heading_source == "odom":
            self.heading = (now_ns, pose[2])
        if self.held is not None and t >= self.held[0]:
            return self._release()
        return None

    def poll(self, now_ns: int) -> Cycle | None:
        """The cycle of a scan that has waited ``odom_wait_s`` for its odometry by ``now_ns`` (it goes on with
        the latest pose, counted in `odom_late`), or None. The node calls it on a timer and with every message."""
        if self.held is not None and now_ns - self.held[3] >= self.odom_wait_ns:
            self.odom_late += 1
            return self._release()
        return None

    @property
    def deadline(self) -> int | None:
        """When (receive time, ns) the waiting scan goes on without its odometry, or None."""
        return None if self.held is None else self.held[3] + self.odom_wait_ns

    def on_person(self, msg: Any, now_ns: int) -> None:
        self.received["person"] += 1
        try:
            t = stamp_ns(msg, "person.header")
            xy = point_from_msg(msg, "person")
            frame = self._frame(msg, "person")
        except (TypeError, ValueError) as exc:
            return self._drop("person", exc)
        self.person = (t, frame, xy)

    def on_bearing(self, msg: Any, now_ns: int) -> None:
        self.received["person_bearing"] += 1
        value = getattr(msg, "data", msg.get("data") if isinstance(msg, dict) else None)
        if isinstance(value, bool) or not isinstance(value, (int, float)) or not -math.pi <= float(value) <= math.pi:
            return self._drop("person_bearing", ValueError(f"expected a bearing in [-pi, pi] rad, got {value!r}"))
        self.bearing = (now_ns, float(value))

    def on_people(self, msg: Any, now_ns: int) -> None:
        self.received["people"] += 1
        try:
            t = stamp_ns(msg, "people.header")
            frame = self._frame(msg, "people")
            sim = self.similarities
            paired = None
            if sim is not None and now_ns - sim[0] <= self.stale_ns:
                try:
                    paired = people_from_msg(msg, sim[1])
                except ValueError as exc:  # similarities that do not fit: the positions alone
                    self._drop("people_similarity", exc)
            detections = paired if paired is not None else people_from_msg(msg)
        except (TypeError, ValueError) as exc:
            return self._drop("people", exc)
        self.people = (t, frame, detections)
        self.similarities = None

    def on_similarities(self, msg: Any, now_ns: int) -> None:
        self.received["people_similarity"] += 1
        self.similarities = (now_ns, msg)

    def _frame(self, msg: Any, role: str) -> str:
        frame = frame_of(msg) or self.base_frame
        if frame not in (self.base_frame, self.odom_frame):
            raise ValueError(f"{role}.header.frame_id: {frame!r} is neither the base frame {self.base_frame!r} "
                             f"nor the odometry frame {self.odom_frame!r}")
        return frame

    # -- the cycle ----------------------------------------------------------

    def stale(self, now_ns: int) -> str | None:
        """Why the robot must stand now (no scan, an old heading), or None."""
        last = self.scans[0][0] if self.scans[0] is not None else self.since
        if last is None:
            return "no scan yet"
        if now_ns - last > self.stale_ns:
            return f"no scan for {(now_ns - last) / 1e9:.2f} s"
        for i, seen in enumerate(self.scans[1:], 1):
            if seen is None or now_ns - seen[0] > self.stale_ns:
                return f"no scan of laser {i} for more than {self.stale_ns / 1e9:g} s"
        if self.heading is None:
            return "no heading yet"
        if now_ns - self.heading[0] > self.stale_ns:
            return f"heading {(now_ns - self.heading[0]) / 1e9:.2f} s old"
        return None

    def on_scan(self, msg: Any, now_ns: int, laser: int = 0) -> Cycle | None:
        """A scan of laser ``laser``; for laser 0 the cycle's outcome (None: the scan was dropped): the
        step's command, or a stop (state "stale", the reason in ``reason``: the node publishes a zero
        command)."""
        role = "scan" if laser == 0 else f"scan_{laser}"
        self.received[role] += 1
        try:
            scan, t = _scan_with_stamp(msg, role)
        except (TypeError, ValueError) as exc:
            self._drop(role, exc)
            return None
        if laser:
            self.scans[laser] = (now_ns, scan)
            return None
        last = self.prev_stamp if self.held is None else self.held[0]
        if last is not None and t <= last:
            self._drop("scan", ValueError(f"stamp {t} ns is not after the last scan's {last} ns"))
            return None
        if self.stale(now_ns) is not None and self.scans[0] is not None:
            self.stop()  # a scan stream silent for stale_s: the watchdog stopped the robot meanwhile
        self.scans[0] = (now_ns, scan)
        released = None
        if self.held is not None:  # a newer scan: the waiting one goes on, with the latest pose if no odometry covers it
            newest = self.odom.newest
            if newest is None or newest < self.held[0]:
                self.odom_late += 1
            released = self._release()
        newest = self.odom.newest
        self.held = (t, scan, msg, now_ns)
        if released is not None or (newest is not None and newest < t and self.odom_wait_ns > 0):
            return released  # this one waits for the odometry covering its stamp
        return self._release()

    def _release(self) -> Cycle:
        """The waiting scan's cycle: a stop if it was stale when it arrived, else the step."""
        assert self.held is not None
        t, scan, msg, now_ns = self.held
        self.held = None
        reason = self.stale(now_ns)
        if reason is not None:
            self.stop()
            return Cycle.stop(t, "stale", reason)
        return self._step(t, scan, msg, now_ns)

    def stop(self) -> None:
        """The robot was sent a zero command (a stale or failed cycle, the node's watchdog): the
        follower's next command ramps from standstill ([`atstar.Follower.halt()`][atstar.Follower.halt])."""
        halt = getattr(self.follower, "halt", None)
        if halt is not None:
            halt()

    def _fresh(self, item: Any, t: int) -> bool:
        return item is not None and t - item[0] <= self.stale_ns

    def _in_base(self, stamp: int, frame: str, xy: tuple[float, float], pose: Any) -> tuple[float, float] | None:
        if frame == self.odom_frame:
            return None if pose is None else _inverse(pose, xy)
        if stamp == self._t:
            return xy
        return carry_point(xy, self.odom.at(stamp), pose)

    def _step(self, t: int, scan: Any, msg: Any, now_ns: int) -> Cycle:
        self._t = t
        pose = self.odom.at(t)
        odometry = None
        if pose is not None and self.prev_pose is not None:
            odometry = relative_pose(self.prev_pose, pose)
        elif pose is None and self.still_without_odometry:
            odometry = (0.0, 0.0, 0.0)
        if self.prev_stamp is not None:
            dt = (t - self.prev_stamp) / 1e9
        else:
            nominal = getattr(msg, "scan_time", None) if not isinstance(msg, dict) else msg.get("scan_time")
            dt = float(nominal) if isinstance(nominal, (int, float)) and math.isfinite(nominal) and nominal > 0 else 0.1
        self.prev_stamp, self.prev_pose = t, pose
        target = None
        if self.person is not None and self.person[0] <= t:
            stamp, frame, xy = self.person
            self.person = None
            if t - stamp <= self.stale_ns:
                target = self._checked_person(self._in_base(stamp, frame, xy, pose), "person")
        bearing = None
        if self.bearing is not None:
            bearing = self.bearing[1] if self._fresh(self.bearing, now_ns) else None
            self.bearing = None
        detections = None
        if self.people is not None and self.people[0] <= t:
            stamp, frame, found = self.people
            self.people = None
            if t - stamp <= self.stale_ns:
                detections = []
                for d in found:
                    at = self._checked_person(self._in_base(stamp, frame, (d[0], d[1]), pose), "people")
                    if at is not None:
                        detections.append((*at, *d[2:]))
        heading = self.heading[1]  # type: ignore[index]  # stale() saw it
        scans = [scan] + [s[1] for s in self.scans[1:]]  # type: ignore[index]
        inputs = {"scan": scans[0] if self.lasers == 1 else scans, "heading": heading, "target": target,
                  "bearing": bearing, "odometry": odometry, "dt": dt}
        kwargs: dict[str, Any] = {"bearing": bearing, "odometry": odometry, "dt": dt}
        if detections is not None and self.takes_detections:
            kwargs["detections"] = detections
        inputs["detections"] = detections
        prev_heading = getattr(self.follower, "prev_heading", None)
        try:
            command = self.follower.step(inputs["scan"], heading, target, **kwargs)
        except Exception as exc:  # one bad cycle: a zero command, and the next one goes on
            self.errors += 1
            self.last_error = f"Follower.step raised {describe(exc)}"
            self.stop()
            return Cycle.stop(t, "error", self.last_error)
        return Cycle.of(command, prev_heading, stamp_ns=t, inputs=inputs)

    def _checked_person(self, xy: tuple[float, float] | None, role: str) -> tuple[float, float] | None:
        if xy is None:
            self._drop(role, ValueError("in the odometry frame before any odometry"))
            return None
        if not math.hypot(*xy) <= self.person_max_range:  # NaN too (a point carried by huge poses)
            self._drop(role, ValueError(f"at {math.hypot(*xy):.1f} m, beyond person_max_range "
                                        f"{self.person_max_range:g} m"))
            return None
        return xy

