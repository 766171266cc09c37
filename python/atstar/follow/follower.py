"""The following stack composed once (ALGORITHM.md §11): scan -> perception ->
tracker -> goal -> planner -> controller, in [`Follower.step()`][Follower.step], the only
place where the stages meet."""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field, replace
from typing import Any, Union

import numpy as np
import numpy.typing as npt

from .. import _core
from .._baselines import BiasedAStarPlanner, HeadingPenaltyPlanner, HomotopyPlanner, HysteresisPlanner
from .._convert import as_reals
from .._planning import AStarPlanner, ATStarPlanner, Plan, VFHPlanner, select_goal
from ..frames import arc_pose, wrap
from .config import FollowerConfig
from .control import Controller
from .perception import Perception
from .safety import PredictedPeople, Safety, SafetyResult
from .scan import Scan, as_scans, read_scans
from .tracker import Estimate, People, Tracker
from .yielding import Yield

__all__ = ["PLANNERS", "Command", "Follower", "make_planner"]

#: A goal this close (cells) to the robot while the person is farther than the following distance
#: plus look_distance means the robot cannot get nearer: blocked (it waits, then recovers).
_STUCK_CELLS = 2.0
#: A body that came this much nearer (m) over this many steps to a standing robot is closing in on it.
_CLOSING = 0.02
_CLOSING_CYCLES = 5
#: The rear counts as seen when, of a laser's beams within this angle (rad) of straight behind,
#: this share returned beyond the footprint or saw nothing within range (``_sees_behind``).
_REAR_SECTOR = math.radians(30.0)
_REAR_SEEN = 0.8

Planner = Union[AStarPlanner, ATStarPlanner, VFHPlanner, HysteresisPlanner, BiasedAStarPlanner,
                HeadingPenaltyPlanner, HomotopyPlanner]

#: Planners by name. "atstar" is the recommended AT* (string-pulled headings, candidates on
#: FollowerConfig.candidate_radii, commitment); "atstar_paper" and "astar_paper" are the paper's
#: literal AT* and A* (one candidate circle, path_mode "grid"); "astar" is plain A* re-planning
#: with string-pulled headings; the field's fixes: "heading_penalty" (previous heading only),
#: "hysteresis", "biased" and "homotopy" (which carry what they kept by odometry); "vfh"
#: (VFH+, a heading only).
PLANNERS = ("atstar", "astar", "atstar_paper", "astar_paper", "heading_penalty", "hysteresis", "biased", "homotopy",
            "vfh")


def make_planner(name: str, config: FollowerConfig | None = None) -> Planner:
    """A planner by name (one of `PLANNERS`), with the config's planner parameters."""
    cfg = config or FollowerConfig()
    la, cl, mode = cfg.lookahead, cfg.clearance, cfg.path_mode
    if name == "atstar":
        return ATStarPlanner(heading_threshold=math.radians(cfg.atstar_threshold_deg), lookahead=la, path_mode=mode,
                             clearance=cl, candidate_radii=cfg.candidate_radii, commitment=cfg.commitment)
    if name == "atstar_paper":
        return ATStarPlanner(heading_threshold=math.radians(cfg.heading_threshold_deg), lookahead=la,
                             path_mode="grid", clearance=cl)
    if name in ("astar", "astar_paper"):
        return AStarPlanner(lookahead=la, path_mode="grid" if name == "astar_paper" else mode, clearance=cl)
    if name == "vfh":
        return VFHPlanner()
    if name == "hysteresis":
        return HysteresisPlanner(lookahead=la, window=cfg.window, path_mode=mode, clearance=cl)
    if name == "biased":
        return BiasedAStarPlanner(lookahead=la, window=cfg.window, path_mode=mode, clearance=cl)
    if name == "heading_penalty":
        return HeadingPenaltyPlanner(lookahead=la, path_mode=mode, clearance=cl)
    if name == "homotopy":
        return HomotopyPlanner(lookahead=la, window=cfg.window, path_mode=mode, clearance=cl)
    raise ValueError(f"planner: expected one of {', '.join(PLANNERS)}, got {name!r}")


@dataclass(frozen=True)
class Command:
    """One step's output.

    ``v`` (m/s) and ``omega`` (rad/s) to send to the base; ``state`` (one of
    `atstar.follow.STATES`); ``plan`` (the planner's [`Plan`][Plan], or
    None); ``goal`` (window cell or None); ``target`` (the tracked person,
    robot frame (x, y) m, or None); ``desired_heading`` (the plan's heading
    in the compass frame, radians, or None); ``window`` (the walkable grid
    planned in); ``safety`` (what the check and the monitor did, a
    [`SafetyResult`][atstar.follow.SafetyResult]); ``timings`` (µs per stage); ``self_returns`` (laser
    returns inside ``FollowerConfig.footprint``, the robot itself, dropped this step);
    ``people`` (every track, the followed person first: [`People`][atstar.follow.People], whose items
    are [`Person`][atstar.follow.Person] objects with ``id``, ``xy``, ``velocity``, ``covariance``,
    ``confirmed`` and ``followed``, robot frame).
    """

    v: float
    omega: float
    state: str
    plan: Plan | None
    goal: tuple[int, int] | None
    target: tuple[float, float] | None
    desired_heading: float | None
    window: npt.NDArray[np.bool_]
    estimate: Estimate | None = None
    timings: dict[str, float] = field(default_factory=dict)
    safety: SafetyResult | None = None
    self_returns: int = 0
    people: People = field(default_factory=People.none)


def _triple(value: Any, name: str) -> tuple[float, float, float]:
    dx, dy, dyaw = as_reals(value, name, "dx, dy, dyaw")
    return (dx, dy, dyaw)


def _pair(value: Any, name: str) -> tuple[float, float]:
    x, y = as_reals(value, name, "x, y", " in metres")
    return (x, y)


_NO_DETECTIONS: npt.NDArray[np.float64] = np.zeros((0, 2))


def _detections(value: Any) -> npt.NDArray[np.float64]:
    """``detections`` as a (k, 2) array of (x, y) m: items (x, y) or (x, y, similarity, ...)."""
    if value is None:
        return _NO_DETECTIONS
    if isinstance(value, np.ndarray) and value.dtype == np.float64 and value.ndim == 2 and value.shape[1] >= 2:
        rows = value[:, :2]
    else:
        try:
            items = list(value)
        except TypeError:
            raise TypeError(f"detections: expected a list of (x, y) positions in metres, got "
                            f"{type(value).__name__}") from None
        if not items:
            return _NO_DETECTIONS
        try:  # items of one length, numbers only (as the ROS node and the simulator give them): one conversion
            table = np.array(items, dtype=np.float64)
        except (TypeError, ValueError):
            table = None
        if table is not None and table.ndim == 2 and table.shape[1] >= 2:
            rows = table[:, :2]
        else:
            out = np.empty((len(items), 2), dtype=np.float64)
            for i, d in enumerate(items):
                try:
                    out[i] = float(d[0]), float(d[1])
                except (TypeError, ValueError, IndexError, KeyError):
                    raise TypeError(f"detections[{i}]: expected an item (x, y) or (x, y, similarity) in metres, "
                                    f"got {d!r}") from None
            rows = out
    if not np.isfinite(rows).all():
        raise ValueError("detections: expected finite (x, y) positions in metres")
    return np.ascontiguousarray(rows)


def _angle(value: Any, name: str) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float, np.floating, np.integer)):
        raise TypeError(f"{name}: expected an angle in radians, got {value!r}")
    v = float(value)
    if not math.isfinite(v):
        raise ValueError(f"{name}: {v!r} is not a finite angle (radians)")
    return v


class Follower:
    """Follows a person: one [`step()`][step] per laser scan.

    ``planner`` is a name from `PLANNERS` (built with ``config``'s
    planner parameters) or a planner object with ``plan(free, start, goal,
    prev_heading=None)``. ``config`` is a [`FollowerConfig`][FollowerConfig].
    """

    def __init__(self, planner: str | Any = "atstar", config: FollowerConfig | None = None) -> None:
        if config is not None and not isinstance(config, FollowerConfig):
            raise TypeError(f"config: expected a FollowerConfig, got {type(config).__name__}")
        self.config = config or FollowerConfig()
        if isinstance(planner, str):
            self.planner_name, self.planner = planner, make_planner(planner, self.config)
        elif callable(getattr(planner, "plan", None)):
            self.planner_name, self.planner = type(planner).__name__, planner
        else:
            raise TypeError(f"planner: expected a name ({', '.join(PLANNERS)}) or an object with plan(), got "
                            f"{type(planner).__name__}")
        self.perception = Perception(self.config)
        self.tracker = Tracker(self.config)
        self.controller = Controller(self.config)
        self.safety = Safety(self.config)
        self.yielding = Yield(self.config, self.safety.footprint)
        self._mounts = self.config.mounts
        self._rear_key: tuple[tuple[float, float, int], ...] = ()
        self._rear: list[npt.NDArray[np.intp]] = []  # per laser, its beams in the rear sector
        cfg = self.config
        steps = int(round(cfg.check_horizon / cfg.check_step)) + 1
        self._no_people = PredictedPeople.none(steps, cfg.check_step)
        self._people_t = np.arange(steps, dtype=np.float64) * np.float64(cfg.check_step)
        self._people_xy = np.zeros((1, steps, 2))
        self._spread = cfg.person_radius + cfg.people_spread * self._people_t
        self._people_cache: dict[tuple[int, bool], tuple[npt.NDArray[np.float64], npt.NDArray[np.bool_]]] = {}
        self._followed_person = PredictedPeople(self._people_xy, self._spread[None, :].copy(), np.ones(1, dtype=bool),
                                                cfg.check_step)
        window = self.config.window
        self._robot, self._cell, self._half = window.robot_cell, window.cell, window.cells // 2
        self.reset()

    def reset(self) -> None:
        """Forget everything (a new run)."""
        self.perception.reset()
        self.tracker.reset()
        self.controller.reset()
        if hasattr(self.planner, "reset"):
            self.planner.reset()
        self._pose = (0.0, 0.0, 0.0)  # dead-reckoned (odometry frame): compass yaw, integrated translation
        self._heading: float | None = None
        self._prev_world: float | None = None  # the last accepted desired heading, compass frame
        self._command = (0.0, 0.0)
        self._period: float | None = None  # the last step's dt (s), unless it followed a halt
        self._halted = False  # halt() since the last step: the next command ramps from standstill
        self._estimate: Estimate | None = None  # the followed person's estimate of the last step
        self._travel: list[float] = []  # forward distance (m) of each of the last memory / dt cycles
        self._nearest: list[float] = []  # the nearest obstacle point's gap to the footprint (m), the last steps

    @property
    def prev_heading(self) -> float | None:
        """The desired heading accepted last (compass frame, radians), or None."""
        return self._prev_world

    def _motion(self, heading: float, odometry: tuple[float, float, float] | None,
                dt: float) -> tuple[float, float, float]:
        """The robot's motion since the last step, in the previous robot frame."""
        if self._heading is None:
            return (0.0, 0.0, 0.0)
        dyaw = float(wrap(heading - self._heading))  # the compass says how far it turned
        if odometry is not None:
            dx, dy, _ = odometry
        else:  # its own last command, executed for dt (an exact arc)
            dx, dy, _ = arc_pose(*self._command, dt)
        return (dx, dy, dyaw)

    def halt(self) -> None:
        """The robot was stopped from outside (a watchdog's zero command, a failed cycle): the next
        step's command ramps from standstill, within ``accel_max`` and ``alpha_max`` over one cycle
        (the last step's ``dt``), however long the robot stood; a manoeuvre under way is dropped.
        The tracker and the window go on: the next ``dt`` is still the time since the last step."""
        self.controller.halt()
        self._command = (0.0, 0.0)
        self._halted = True

    def set_target(self, track_id: int) -> bool:
        """Follow the tracked person ``track_id`` (an ``id`` of `Command.people`) from the next
        step on; False (and nothing changes) when there is no such track."""
        return self.tracker.follow(track_id)

    def predicted_people(self, people: People | None = None) -> PredictedPeople:
        """Every track of the last step (or ``people``) as the safety layer takes them: bodies of
        ``person_radius`` (the uncertainty growing by ``people_spread`` m/s) predicted over
        ``check_horizon`` every ``check_step`` s, robot frame (see `_safety_people()`)."""
        return self._safety_people(self._estimate, self.tracker.people if people is None else people)

    def step(self, scan: Any, heading: float, target: Any = None, *, bearing: float | None = None,
             odometry: Any = None, dt: float = 0.1, detections: Any = None) -> Command:
        """One cycle: the scan, the compass heading, and the person if a detector saw them.

        ``scan``: sensor_msgs/LaserScan-like (see [`atstar.follow.as_scan()`][atstar.follow.as_scan]),
        or with several lasers (``config.lasers``) a list of them, one per
        mount in that order. REP-117: ``+inf`` is "nothing within range",
        ``-inf`` an obstacle closer than ``range_min``, NaN, ``0.0`` and values
        outside the limits no reading; returns inside ``config.footprint`` are
        the robot itself. A scan with no reading that tells of the world (all
        NaN, say) is a sensor fault: the command is zero and the state
        ``"sensor_fault"``; an all-``+inf`` scan is valid.
        ``heading``: compass / IMU yaw (radians, world frame). ``target``: the
        person's (x, y) in the robot frame from a detector, or None;
        ``bearing``: a camera bearing to the person (radians, robot frame)
        whose range comes from the scan's cluster. ``odometry``: the robot's
        motion since the previous step ``(dx, dy, dyaw)`` in the previous robot
        frame; None assumes the last command was executed for ``dt`` seconds.
        ``detections``: the other people a detector saw, (x, y) in the robot frame
        (or (x, y, similarity) items, as the ROS node passes them); they feed the
        tracker, which tracks everyone (``config.track_people``).
        """
        t0 = time.perf_counter()
        scans = as_scans(scan, len(self._mounts))
        yaw = _angle(heading, "heading")
        detection = None if target is None else _pair(target, "target")
        seen_bearing = None if bearing is None else _angle(bearing, "bearing")
        odo = None if odometry is None else _triple(odometry, "odometry")
        others = _detections(detections)
        if isinstance(dt, bool) or not isinstance(dt, (int, float)) or not (math.isfinite(dt) and dt > 0):
            raise ValueError(f"dt: expected a time step in seconds > 0, got {dt!r}")
        cfg = self.config
        dx, dy, dyaw = self._motion(yaw, odo, dt)
        px, py, pyaw = self._pose
        self._pose = (px + math.cos(pyaw) * dx - math.sin(pyaw) * dy, py + math.sin(pyaw) * dx + math.cos(pyaw) * dy,
                      yaw)
        self._heading = yaw
        self.perception.carry(dx, dy, dyaw, dt)
        reading = read_scans(scans, self._mounts, cfg.footprint)
        points, segments = reading.points, reading.segments
        t1 = time.perf_counter()
        estimate = self.tracker.update(points, self._pose, dt, bearing=seen_bearing, detection=detection,
                                       old=self.perception.old_points(cfg.static_after), segments=segments,
                                       detections=others)
        t2 = time.perf_counter()
        self._estimate = estimate
        if reading.blind:  # no reading tells of the world: a sensor fault, not free space
            return self._fault(estimate, reading.self_returns, t0, t1, t2)
        view = self.perception.build(scans, points, estimate)
        t3 = time.perf_counter()
        goal, plan = self._plan(view.free, estimate, (dx, dy, dyaw))
        t4 = time.perf_counter()
        heading_w = plan.heading if plan is not None and plan.heading is not None else None
        self._note_travel(dx, dt)
        may_reverse = sum(self._travel) >= cfg.backoff_speed * dt or self._sees_behind(scans, reading.beams)
        self.controller.may_reverse = may_reverse
        self.controller.crowded = self._crowded(view.points, view.nearest)
        v_d, w_d, state = self.controller.step(estimate, heading_w, self.tracker.ever_seen, dt)
        t5 = time.perf_counter()
        people = self._safety_people(estimate, self.tracker.people)
        # after a halt the command starts from standstill over one cycle, not over the time stood
        ramp = min(dt, self._period) if self._halted and self._period is not None else dt
        self._halted, self._period = False, ramp
        v_min = -cfg.backoff_speed if may_reverse else 0.0
        escape = self.yielding.step((v_d, w_d), self._command, view.points, people, v_min)
        if escape is not None:  # out of a walker's way, before they are within reach; checked as any command is
            v_d, w_d = escape.v, escape.omega
        safe = self.safety.step((v_d, w_d), self._command, view.points, people, ramp, v_min)
        if escape is not None:
            safe = replace(safe, escape=escape.kind)
        v, omega = safe.v, safe.omega
        if safe.action == "emergency":
            state = "emergency_stop"
        self.controller.sent(v, omega, abs(v_d) > 0.05 and abs(v) < 0.02 and not safe.passed)
        self._command = (v, omega)
        desired = None if heading_w is None else float(wrap(yaw + heading_w))
        if desired is not None:
            self._prev_world = desired
        t6 = time.perf_counter()
        us = 1e6
        timings = {"perception": (t1 - t0 + t3 - t2) * us, "tracking": (t2 - t1) * us, "planning": (t4 - t3) * us,
                   "control": (t5 - t4) * us, "safety": (t6 - t5) * us, "total": (t6 - t0) * us}
        return Command(v, omega, state, plan, goal, None if estimate is None else estimate.xy, desired, view.free,
                       estimate, timings, safe, reading.self_returns, self.tracker.people)

    def _safety_people(self, estimate: Estimate | None, people: People) -> PredictedPeople:
        """The people the safety layer checks against, predicted over ``check_horizon`` every ``check_step``
        s (robot frame): the ONE adapter between the tracker and the checks. Every body that may be a
        person is a body of ``person_radius``, its radius growing by ``people_spread`` m/s: the followed
        person when seen this cycle (their returns are out of the obstacle points then) at constant
        velocity; every other confirmed track at its constant velocity (a track coasting unseen, from
        where it is predicted now); every other tentative track seen this cycle where nothing stood
        ``static_after`` s before, standing where it is (a leg pair or a lone leg that appeared or
        moves). A tentative track on a cluster that was there before is a post, a chair leg or a
        person standing out of the detector's view: the laser cannot tell which, and it stays an
        obstacle as its points. With ``config.track_people`` off, the followed
        person alone (everyone else is in the obstacle points)."""
        followed_seen = estimate is not None and estimate.seen
        xy = None
        if self.config.track_people and len(people):
            # the others taken (confirmed, or seen where nothing stood; not the followed one), after the
            # followed person when seen, each at velocity x t + position (tentative ones standing), in C++
            first = (*estimate.xy, *estimate.velocity) if followed_seen else None  # type: ignore[union-attr]
            xy = _core.predict_bodies(people.xy, people.velocity, people.confirmed, people.seen, people.still,
                                      people.followed, first, self._people_t)
        if xy is None:
            if not followed_seen:
                return self._no_people
            return self._followed_alone(estimate)  # type: ignore[arg-type]
        radius, followed = self._people_arrays(len(xy), followed_seen)
        return PredictedPeople(xy, radius, followed, self.config.check_step)

    def _people_arrays(self, n: int, followed_seen: bool) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.bool_]]:
        """The radii (n, K) and followed flags (n,) of ``n`` predicted people, the first the followed
        person when ``followed_seen``: the same for every step with as many, so made once (read-only)."""
        key = (n, followed_seen)
        arrays = self._people_cache.get(key)
        if arrays is None:
            radius = np.broadcast_to(self._spread, (n, len(self._spread))).copy()
            followed = np.zeros(n, dtype=bool)
            followed[0] = followed_seen
            radius.flags.writeable = followed.flags.writeable = False
            arrays = self._people_cache[key] = (radius, followed)
        return arrays

    def _followed_alone(self, estimate: Estimate) -> PredictedPeople:
        """The followed person alone, at constant velocity (preallocated: the common case)."""
        t, xy = self._people_t, self._people_xy  # buffers: the checks read them within this step only
        np.multiply(t, estimate.velocity[0], out=xy[0, :, 0])
        xy[0, :, 0] += estimate.xy[0]
        np.multiply(t, estimate.velocity[1], out=xy[0, :, 1])
        xy[0, :, 1] += estimate.xy[1]
        return self._followed_person

    def _crowded(self, points: npt.NDArray[np.float64], nearest: float) -> float | None:
        """The bearing (rad) of the nearest obstacle point when it lies within people_margin of the
        footprint (the polygon's own distance when ``config.footprint`` is one, else the disc's) and
        came nearer since the last step while the robot stood (a body closing in on it), else None."""
        cfg = self.config
        fp = self.safety.footprint
        polygon = fp.polygon is not None
        if polygon:
            gaps = fp.distance(points) if len(points) else np.zeros(0)
            gap = float(gaps.min()) if len(gaps) else math.inf
        else:
            gap = nearest - fp.reach
        history = self._nearest
        history.append(gap)
        del history[:-_CLOSING_CYCLES]
        standing = abs(self._command[0]) < 0.05
        closing = len(history) == _CLOSING_CYCLES and gap < history[0] - _CLOSING
        if not (standing and closing and gap < cfg.people_margin) or not len(points):
            return None
        if polygon:
            k = int(np.argmin(gaps))
        else:
            k = int(np.argmin(np.einsum("ij,ij->i", points, points)))
        return math.atan2(float(points[k, 1]), float(points[k, 0]))

    def _note_travel(self, dx: float, dt: float) -> None:
        """Remember the forward travel of the last ``memory`` seconds: backing off along it stays in space
        the robot has just driven through (seen free); reversing uses it up."""
        keep = max(1, int(round(self.config.memory / dt)))
        self._travel.append(dx)
        if len(self._travel) > keep:
            del self._travel[:-keep]

    def _sees_behind(self, scans: list[Scan], beams: tuple[npt.NDArray[np.int64], ...]) -> bool:
        """Space straight behind the robot was seen free this cycle: some laser's field of view
        covers straight behind (a rear laser, a 360° scanner) and at least half of the sector within
        ``_REAR_SECTOR`` of straight behind, and of its beams there at least ``_REAR_SEEN`` returned beyond the footprint
        (``beams``: each scan's beams that gave a point) or saw nothing within range (+inf). A
        beam that ends on the robot's own body, or reads nothing (NaN, an error code), saw nothing
        behind it: a 360° scanner whose rear is hidden by the robot's frame does not see behind."""
        key = tuple((s.angle_min, s.angle_increment, len(s.ranges)) for s in scans)
        if key != self._rear_key:
            self._rear_key, self._rear = key, []
            for (lo, inc, n), (_, _, yaw) in zip(key, self._mounts):
                span = abs(inc) * (n - 1)
                first = min(lo, lo + inc * (n - 1))
                back = float((math.pi - yaw - first) % (2 * math.pi))
                covers = span >= 2 * math.pi - 2 * abs(inc) or back <= span
                off = np.abs(wrap(yaw + lo + inc * np.arange(n) - math.pi))  # each beam from straight behind
                rear = np.flatnonzero(off <= _REAR_SECTOR) if covers else np.zeros(0, dtype=np.intp)
                if len(rear) < 0.5 * 2 * _REAR_SECTOR / abs(inc):  # a field of view that just reaches behind
                    rear = np.zeros(0, dtype=np.intp)
                self._rear.append(rear)
        for scan, rear, hit in zip(scans, self._rear, beams):
            if len(rear) == 0:
                continue
            returned = np.zeros(len(scan.ranges), dtype=bool)
            returned[hit] = True
            seen = returned[rear] | (scan.ranges[rear] == math.inf)
            if np.count_nonzero(seen) >= _REAR_SEEN * len(rear):
                return True
        return False

    def _fault(self, estimate: Estimate | None, self_returns: int, t0: float, t1: float, t2: float) -> Command:
        """A scan with no reading that tells of the world (every beam NaN, an error code, out of
        limits, or the robot itself): stop at once, state "sensor_fault". The tracker has predicted
        (and taken a detection, if one came); no window is built and nothing is planned."""
        self.controller.halt()
        self._command = (0.0, 0.0)
        t3 = time.perf_counter()
        us = 1e6
        timings = {"perception": (t1 - t0) * us, "tracking": (t2 - t1) * us, "planning": 0.0,
                   "control": (t3 - t2) * us, "total": (t3 - t0) * us}
        n = self.config.window_cells
        return Command(0.0, 0.0, "sensor_fault", None, None, None if estimate is None else estimate.xy, None,
                       np.zeros((n, n), dtype=bool), estimate, timings, None, self_returns)

    def _plan(self, free: npt.NDArray[np.bool_], estimate: Estimate | None,
              motion: tuple[float, float, float]) -> tuple[tuple[int, int] | None, Plan | None]:
        robot = self._robot
        if estimate is None or not free[robot]:
            return None, None
        prev = None if self._prev_world is None or self._heading is None else float(wrap(self._prev_world - self._heading))
        x, y = estimate.xy  # the person in window cell units, as Window.to_cells computes them
        goal = select_goal(free, robot, (y / self._cell + self._half, x / self._cell), prev, reachable=True)
        if goal is None or goal == robot:  # nowhere to go: the robot cannot get nearer
            return goal, None
        if math.hypot(goal[0] - robot[0], goal[1] - robot[1]) <= _STUCK_CELLS and \
                estimate.distance > self.config.follow_distance + self.config.look_distance:
            return goal, None  # the reachable cell nearest a person far away is beside the robot: blocked
        planner: Any = self.planner
        if getattr(planner, "uses_odometry", False):  # the baselines that carry their last path
            plan = planner.plan(free, robot, goal, prev_heading=prev, motion=motion)
        else:
            plan = planner.plan(free, robot, goal, prev_heading=prev)
        return goal, plan
