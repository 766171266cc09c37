"""The simulation loop (ALGORITHM.md §10): the world and the sensors here,
everything the robot does in [`atstar.Follower`][atstar.Follower]:

    sensors (laser, compass, detector, wheel odometry) -> Follower.step -> unicycle kinematics -> world.step

The detector gives a list of [`Detection`][atstar.sim.detector.Detection] per
cycle (every person it sees, with their age): the one most like the followed
person becomes ``target`` / ``bearing`` (`detector_inputs()`), everyone else goes
to ``Follower.step(..., detections=...)`` (`detected_people()`).
"""

from __future__ import annotations

import csv
import itertools
import math
from collections import deque
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any, Callable, Protocol

import numpy as np
import numpy.typing as npt

from .._files import open_replacing, replacing
from ..follow import PLANNERS, Follower, FollowerConfig, Scan, make_planner
from ..frames import arc_pose, wrap
from ..mot import GATE as MOT_GATE
from ..stats import heading_change_stats
from .config import SimConfig
from .contacts import Contacts
from .detector import Detection, Detector, DetectorStream
from .scenarios import build_world, check_scenario, scenario, scenario_config
from .sensors import mounted

__all__ = ["METRIC_KEYS", "PLANNERS", "REID_THRESHOLD", "Cycle", "Link", "RunResult", "SimConfig", "Simulation",
           "detected_people", "detector_inputs", "make_planner", "simulate"]

METRIC_KEYS = (
    "max_heading_change_deg",
    "mean_heading_change_deg",
    "p95_heading_change_deg",
    "heading_changes_over_threshold",
    "robot_heading_change_max_deg",
    "collisions",
    "collisions_people",
    "collisions_appeared",
    "collisions_at_fault",
    "collisions_struck",
    "contact_s",
    "min_gap_people_m",
    "emergency_stops",
    "min_clearance_m",
    "mean_follow_distance_m",
    "path_length_m",
    "time_to_reach_s",
    "planner_ms_mean",
    "planner_ms_p99",
    "thinning_replans",
    "cycles",
    "success",
    "target_visible_ratio",
    "following_zone_ratio",
    "intrusion_s",
    "target_error_m",
    "target_id_switches",
    "jerk_mean",
    "angular_jerk_mean",
    # the robot's own motion (the applied command, after latency) and the field's measures
    "angular_jerk_applied_mean",
    "omega_swings",
    "omega_limit_s",
    "speed_mean_mps",
    "speed_max_mps",
    "accel_mean_mps2",
    "accel_max_mps2",
    "jerk_applied_mean",
    "jerk_applied_max",
    "stalled_s",
    "timeout",
    "min_ttc_s",
    "safety_changed_ratio",
    "max_heading_change_unchanged_deg",
    "p95_heading_change_unchanged_deg",
)

#: A left-right swing: the applied turn rate goes from beyond +this to beyond -this (rad/s), or back.
SWING_OMEGA = 0.2
#: The turn rate counts as at its limit from this share of omega_max on.
OMEGA_LIMIT_SHARE = 0.98
#: Stalled: the robot stands (|v|, |omega| below these, m/s and rad/s) while the person is farther than
#: the following distance plus STALL_MARGIN (m) — it should be following.
STALL_V = 0.05
STALL_OMEGA = 0.05
STALL_MARGIN = 0.5
#: Another person's disc this close (m) to the robot's disc is an intrusion (Follow-Bench's personal space).
INTRUSION = 0.45
#: A run succeeds when it ends with the person within the following distance plus this (m).
SUCCESS_MARGIN = 1.0
#: The adapter takes the detection most like the followed person, if its similarity is at least
#: this: midway between the default detector's means for the person (0.64) and anyone else (0.30).
REID_THRESHOLD = 0.47


@dataclass
class RunResult:
    """A run's per-cycle log (arrays) and metrics.

    ``end_reason`` says how the run ended: "duration" when the robot was
    following (or close to) the person at the end; otherwise the state it
    ended in and since when, e.g. "lost since t = 12.3 s".
    """

    scenario: str
    planner: str
    seed: int
    log: dict[str, npt.NDArray[Any]]
    metrics: dict[str, Any]
    snapshots: list[dict[str, Any]] = field(default_factory=list)
    world: Any = None
    end_reason: str = "duration"
    #: Every contact of the run ([`atstar.sim.contacts.Contact`][atstar.sim.contacts.Contact]), those with bodies that had just
    #: appeared included (they are not in ``metrics["collisions"]``).
    contacts: list[Any] = field(default_factory=list)
    #: With ``simulate(record_inputs=True)``: per cycle, what the follower was given
    #: (``scan``, ``heading``, ``target``, ``bearing``, ``odometry``, ``dt``): enough to replay the run;
    #: and the cycle's ``detections``, as the detector gave them.
    inputs: list[dict[str, Any]] = field(default_factory=list)
    #: Per cycle, world frame: the people some laser could see ({"person" or disc index: (x, y)}) and the
    #: follower's confirmed tracks ({track id: (x, y)}), for [`mot()`][mot].
    truth_frames: list[dict[Any, tuple[float, float]]] = field(default_factory=list)
    track_frames: list[dict[int, tuple[float, float]]] = field(default_factory=list)
    #: The run's [`SimConfig`][atstar.sim.SimConfig] (the scenario's own sections applied), for scoring
    #: after the run ([`atstar.sim.avoidability`][atstar.sim.avoidability]).
    config: Any = None

    def mot(self, gate: float = MOT_GATE) -> Any:
        """The run's tracking scored as the field scores it (`atstar.mot.clear_mot()`: MOTA, MOTP,
        IDF1, identity switches at a ``gate`` m match), computed now, after the run."""
        from ..mot import clear_mot

        return clear_mot(self.truth_frames, self.track_frames, gate)

    def save_npz(self, path: str) -> None:
        path = path if str(path).endswith(".npz") else f"{path}.npz"  # as numpy names it
        with replacing(path) as part:  # whole or not at all
            np.savez_compressed(part, **self.log)  # type: ignore[arg-type]  # numpy's stub types **kwds oddly

    def save_csv(self, path: str) -> None:
        keys = [k for k, v in self.log.items() if v.ndim == 1]
        with open_replacing(path, "w", newline="") as fh:
            w = csv.writer(fh)
            w.writerow(keys)
            for i in range(len(self.log["t"])):
                w.writerow([self.log[k][i] for k in keys])


def _metrics(log: dict[str, npt.NDArray[Any]], follower: FollowerConfig, contacts: Contacts,
             dt: float) -> dict[str, Any]:
    follow = follower.follow_distance
    th = log["robot_theta"]
    dth = np.degrees(np.abs(wrap(np.diff(th)))) if len(th) > 1 else np.zeros(0)
    dist = np.hypot(log["person_x"] - log["robot_x"], log["person_y"] - log["robot_y"])
    step = np.hypot(np.diff(log["robot_x"]), np.diff(log["robot_y"]))
    reach = np.nonzero(dist <= follow + 0.3)[0]
    ms = log["planner_ms"][np.isfinite(log["planner_ms"])]
    seen = log["target_seen"].astype(bool)
    unseen_run = 0.0
    run = 0
    for s in seen:  # the longest stretch without a sighting, in seconds
        run = 0 if s else run + 1
        unseen_run = max(unseen_run, run * dt)

    def f(v: Any) -> float | None:
        return None if v is None or not np.isfinite(v) else round(float(v), 4)

    def jerk(x: npt.NDArray[Any]) -> float | None:
        return f(np.abs(np.diff(x, 2)).mean() / dt**2) if len(x) > 2 else None

    n = len(dist)
    err = np.hypot(log["target_x"] - log["person_x"], log["target_y"] - log["person_y"])
    err = err[np.isfinite(err)]  # the follower's target against the true person, where it had one
    ids = log["target_id"][log["target_id"] >= 0]
    switches = int(np.sum(ids[1:] != ids[:-1]))  # the followed track's identity changed
    counted = contacts.counted
    at_fault = sum(c.at_fault for c in counted)
    states = log["state"]
    stops = int(np.sum((states[1:] == "emergency_stop") & (states[:-1] != "emergency_stop"))) + int(
        len(states) > 0 and states[0] == "emergency_stop")
    va, wa = log["v_applied"].astype(float), log["omega_applied"].astype(float)
    accel = np.abs(np.diff(va)) / dt
    jerk_v = np.abs(np.diff(va, 2)) / dt**2
    changed = log["safety_changed"].astype(bool)
    ttc = log["ttc"].astype(float)
    g = log["desired_heading"].astype(float)
    left_alone = np.isfinite(g[1:]) & np.isfinite(g[:-1]) & ~changed[1:] & ~changed[:-1]
    dg_alone = np.degrees(np.abs(wrap(np.diff(g))))[left_alone] if n > 1 else np.zeros(0)
    succeeded = bool(not counted and dist[-1] <= follow + SUCCESS_MARGIN and unseen_run <= follower.lost_timeout) \
        if n else None
    return {
        **heading_change_stats(log["desired_heading"], follower.heading_threshold_deg),
        "robot_heading_change_max_deg": f(dth.max()) if len(dth) else None,
        "collisions": len(counted),
        "collisions_people": sum(c.person for c in counted),
        "collisions_appeared": len(contacts.events) - len(counted),
        "collisions_at_fault": int(at_fault),
        "collisions_struck": len(counted) - int(at_fault),
        "contact_s": f(contacts.contact_s),
        "min_gap_people_m": f(contacts.min_gap_people),
        "emergency_stops": stops,
        "min_clearance_m": f(log["clearance"].min()) if len(log["clearance"]) else None,
        "mean_follow_distance_m": f(dist.mean()) if n else None,
        "path_length_m": f(step.sum()),
        "time_to_reach_s": f(log["t"][reach[0]]) if len(reach) else None,
        "planner_ms_mean": f(ms.mean()) if len(ms) else None,
        "planner_ms_p99": f(np.percentile(ms, 99)) if len(ms) else None,
        "thinning_replans": int(np.sum(log["thinned"])),
        "cycles": int(n),
        "success": succeeded,
        "target_visible_ratio": f(seen.mean()) if n else None,
        "following_zone_ratio": f((np.abs(dist - follow) <= 0.5).mean()) if n else None,
        "intrusion_s": f((log["people_gap"] < INTRUSION).sum() * dt) if n else None,
        "target_error_m": f(err.mean()) if len(err) else None,
        "target_id_switches": switches,
        "jerk_mean": jerk(log["v"]),
        "angular_jerk_mean": jerk(log["omega"]),
        "angular_jerk_applied_mean": jerk(wa),
        "omega_swings": _swings(wa, SWING_OMEGA),
        "omega_limit_s": f((np.abs(wa) >= OMEGA_LIMIT_SHARE * follower.omega_max).sum() * dt) if n else None,
        "speed_mean_mps": f(np.abs(va).mean()) if n else None,
        "speed_max_mps": f(np.abs(va).max()) if n else None,
        "accel_mean_mps2": f(accel.mean()) if len(accel) else None,
        "accel_max_mps2": f(accel.max()) if len(accel) else None,
        "jerk_applied_mean": f(jerk_v.mean()) if len(jerk_v) else None,
        "jerk_applied_max": f(jerk_v.max()) if len(jerk_v) else None,
        "stalled_s": f(((np.abs(va) < STALL_V) & (np.abs(wa) < STALL_OMEGA) & (dist > follow + STALL_MARGIN)).sum()
                       * dt) if n else None,
        "timeout": (not succeeded and not counted) if n else None,
        "min_ttc_s": f(ttc.min()) if n else None,
        "safety_changed_ratio": f(changed.mean()) if n else None,
        "max_heading_change_unchanged_deg": f(dg_alone.max()) if len(dg_alone) else None,
        "p95_heading_change_unchanged_deg": f(np.percentile(dg_alone, 95)) if len(dg_alone) else None,
    }


def _swings(omega: npt.NDArray[np.float64], threshold: float) -> int:
    """Left-right swings of a turn-rate series: how often it goes from beyond +``threshold`` to beyond
    -``threshold`` or back (the excursions in between, within the band, do not count)."""
    side = np.sign(omega) * (np.abs(omega) > threshold)
    beyond = side[side != 0]
    return int(np.count_nonzero(beyond[1:] != beyond[:-1]))


class _Sensors:
    """The simulated sensors of one run, with its random streams."""

    def __init__(self, cfg: SimConfig, seed: int, theta: float) -> None:
        self.cfg = cfg
        self.rng = np.random.default_rng(seed)
        self.odo_rng = np.random.default_rng([seed, 2])  # its own stream: odometry leaves the others' draws alone
        self.last_compass = theta
        self.faults = 0
        # the front laser draws from the run's stream (as it always has); each further laser from its own
        self.laser_rngs = [self.rng] + [np.random.default_rng([seed, 3 + i]) for i in range(len(cfg.lasers) - 1)]
        self.mounts = cfg.follower.mounts
        self.geometry = [lz.beam_geometry for lz in cfg.lasers]
        self.det_rng = np.random.default_rng([seed, 21])  # the detector model's own stream
        self.stream = DetectorStream(cfg.detector.latency if isinstance(cfg.detector, Detector) else 0.0)

    def scan(self, world: Any, pose: tuple[float, float, float]) -> Scan | list[Scan]:
        """One scan per laser (a list with several lasers), each cast from its mount."""
        out = []
        for lz, mount, rng, (angle_min, increment) in zip(self.cfg.lasers, self.mounts, self.laser_rngs,
                                                          self.geometry):
            ranges = lz.scan(world, pose, rng, mount)  # inf: no return; NaN: a failed beam (REP-117)
            if isinstance(ranges, np.ndarray) and ranges.dtype == np.float64 and ranges.ndim == 1 and len(ranges):
                out.append(Scan.checked(ranges, angle_min, increment, 0.0, float(lz.max_range)))
            else:
                out.append(Scan(ranges, angle_min, increment, 0.0, lz.max_range))
        return out[0] if len(out) == 1 else out

    def compass(self, theta: float) -> float:
        reading = self.cfg.compass.read(theta, self.rng)
        if math.isfinite(reading):
            self.last_compass = reading
        else:  # a failed reading: the last good one stands in
            self.faults += 1
        return self.last_compass

    def camera(self, world: Any, pose: tuple[float, float, float]) -> tuple[float, float] | None:
        seen = self.cfg.camera.observe(world, pose, self.rng)
        if seen is not None and not all(math.isfinite(v) for v in seen):
            self.faults += 1
            return None
        return seen

    def detections(self, world: Any, pose: tuple[float, float, float], t: float) -> list[Detection]:
        """What the detector delivers this cycle: the ideal camera's sighting of the followed person
        (similarity 1, age 0), or the detector model's newest frame ready now (each frame is taken
        at a cycle and delivered ``latency`` later, with its age)."""
        if self.cfg.detector == "ideal":
            seen = self.camera(world, pose)
            if seen is None:
                return []
            return [Detection(seen[0], seen[1] if self.cfg.camera_range else None, 1.0, 0.0)]
        det = self.cfg.detector
        assert isinstance(det, Detector)
        self.stream.push(t, det.observe(world, pose, self.det_rng, self.cfg.camera_range))
        return self.stream.ready(t) or []

    def odometry(self, v: float, omega: float) -> tuple[float, float, float]:
        """Wheel odometry of a step (previous robot frame, noisy)."""
        dt = self.cfg.dt
        n_travel, n_turn = self.odo_rng.normal(size=2).tolist()  # the same draws as two normal() calls
        travel = v * dt * (1.0 + self.cfg.odometry_noise * n_travel)
        turn = omega * dt + self.cfg.odometry_turn_noise * math.sqrt(dt) * n_turn * (v > 0 or omega != 0)
        return (travel * math.cos(turn / 2), travel * math.sin(turn / 2), turn)


def detector_inputs(detections: list[Detection], motion: Sequence[tuple[float, float, float]], dt: float,
                    threshold: float = REID_THRESHOLD) -> tuple[tuple[float, float] | None, float | None]:
    """A cycle's detections as ``Follower.step``'s ``target`` and ``bearing``: the followed person's
    (the others reach the follower through `detected_people()`).

    The detection most like the followed person (the highest ``similarity``, at least
    ``threshold``) is the person: nothing else is known of who is who. A late detection (``age``
    > 0) is moved into the robot's frame now by the robot's own motion since (``motion``: the
    odometry steps (dx, dy, dyaw) of the last cycles of ``dt`` seconds, oldest first, as the
    follower was given them; a bearing without a range is only turned); the person's own
    motion meanwhile is the tracker's to predict.
    """
    best = _most_like(detections, threshold)
    if best is None:
        return None, None
    return _carried(best, motion, dt)


def _most_like(detections: list[Detection], threshold: float) -> Detection | None:
    """The detection most like the followed person (the highest similarity, at least ``threshold``)."""
    best, most = None, -math.inf
    for d in detections:
        if d.similarity is not None and d.similarity >= threshold and d.similarity > most:
            best, most = d, d.similarity
    return best


def _carried(d: Detection, motion: Sequence[tuple[float, float, float]],
             dt: float) -> tuple[tuple[float, float] | None, float]:
    """A detection's position and bearing moved into the robot's frame now (a late one by the robot's motion)."""
    bearing = d.bearing
    xy = d.xy
    if d.age > 0 and motion:
        n = max(1, int(round(d.age / dt)))
        steps = list(itertools.islice(reversed(motion), n))[::-1]  # the last n, oldest first
        x, y = xy if xy is not None else (math.cos(bearing), math.sin(bearing))  # a bearing: turn a unit ray
        for dx, dy, dyaw in steps:  # into each later frame: translate, then rotate
            if xy is not None:
                x, y = x - dx, y - dy
            c, s = math.cos(dyaw), math.sin(dyaw)
            x, y = c * x + s * y, -s * x + c * y
        bearing = math.atan2(y, x)
        xy = None if xy is None else (x, y)
    return xy, bearing


def detected_people(detections: list[Detection], motion: Sequence[tuple[float, float, float]], dt: float,
                    followed: Detection | None = None) -> list[tuple[float, float]]:
    """Everyone else the detector saw (those with a range, but ``followed``: the one
    `detector_inputs()` takes for the followed person), robot frame now:
    ``Follower.step(..., detections=...)``."""
    out = []
    for d in detections:
        if d is followed or d.range is None:
            continue
        xy, _ = _carried(d, motion, dt)
        if xy is not None:
            out.append(xy)
    return out


def _people_gap(world: Any, x: float, y: float, radius: float) -> float:
    """Distance (m) from the robot's disc to the nearest other person (a moving disc present now)."""
    if not world.discs:
        return math.inf
    xy, present = world.disc_states(world.t)
    table = world.disc_arrays()
    people = present & table.person
    if not people.any():
        return math.inf
    return float((np.hypot(xy[people, 0] - x, xy[people, 1] - y) - table.radius[people]).min() - radius)


def _clearance(world: Any, x: float, y: float) -> float:
    """Distance (m) from (x, y) to the nearest obstacle surface or the person's body (negative inside)."""
    return float(min(world.clearance(x, y), math.hypot(world.person.x - x, world.person.y - y) - world.person.radius))


#: Cycles of odometry the adapter keeps to move a late detection into the present.
_MOTION_KEPT = 50

_LOG_KEYS = ("t", "robot_x", "robot_y", "robot_theta", "person_x", "person_y", "target_x", "target_y",
             "goal_row", "goal_col", "desired_heading", "window_heading", "v", "omega", "planner_ms", "clearance",
             "people_gap", "branch", "state", "target_seen", "thinned", "sensor_faults", "safety", "target_id",
             "safety_changed", "ttc", "escape", "v_applied", "omega_applied")


@dataclass(frozen=True)
class Cycle:
    """What the robot's loop answered for one cycle: what the simulator logs, and what a follower
    node's [`FollowerInputs`][atstar.ros.inputs.FollowerInputs] returns for a scan (the one type of both).

    ``v``, ``omega`` move the robot; the rest is logged: ``state``,
    ``branch`` ("none" without a plan), ``target`` (the tracked person,
    robot frame), ``goal`` (window cell), ``desired_heading`` (compass frame)
    and ``window_heading`` (robot frame), ``planner_ms``, ``seen`` (a
    measurement of the person this cycle), ``thinned`` (AT* thinned the
    window). `of()` makes one from an [`atstar.Command`][atstar.Command]; a ROS 2
    simulation makes one from the follower node's ``cmd_vel`` and ``~/state``.
    ``command`` and ``prev_heading`` (the follower's accepted heading before
    the step) are kept for snapshots, when there is a Command.
    ``stamp_ns`` is the scan's stamp (ns) and ``inputs`` what the follower was
    given, when messages went in; `stop()` makes the cycle of a robot that
    stands without a step (a zero command): ``state`` "stale" or "error",
    ``reason`` why. ``safety_changed``: the safety layer changed the command
    (the check did not pass the desired one, or the monitor acted); ``ttc``:
    the monitor's time before collision of the command it was given (s); ``escape``: the motion
    the yield stage took out of a walker's way (`atstar.follow.yielding.ESCAPES`), "" when none.
    """

    v: float
    omega: float
    state: str = "unknown"
    branch: str = "none"
    target: tuple[float, float] | None = None
    goal: tuple[int, int] | None = None
    desired_heading: float = math.nan
    window_heading: float = math.nan
    planner_ms: float = math.nan
    seen: bool = False
    thinned: bool = False
    safety: str = "none"
    command: Any = None
    prev_heading: float | None = None
    target_id: int = -1
    stamp_ns: int | None = None
    reason: str | None = None
    inputs: dict[str, Any] = field(default_factory=dict)
    safety_changed: bool = False
    ttc: float = math.inf
    escape: str = ""

    @classmethod
    def of(cls, cmd: Any, prev_heading: float | None = None, *, stamp_ns: int | None = None,
           inputs: dict[str, Any] | None = None) -> Cycle:
        plan = cmd.plan
        return cls(cmd.v, cmd.omega, cmd.state, plan.branch if plan else "none", cmd.target, cmd.goal,
                   math.nan if cmd.desired_heading is None else cmd.desired_heading,
                   math.nan if plan is None or plan.heading is None else plan.heading,
                   cmd.timings["planning"] / 1e3 if plan else math.nan,
                   bool(cmd.estimate is not None and cmd.estimate.seen),
                   plan is not None and plan.skeleton is not None,
                   "none" if cmd.safety is None else cmd.safety.action, cmd, prev_heading,
                   -1 if cmd.estimate is None else getattr(cmd.estimate, "id", -1), stamp_ns, None,
                   {} if inputs is None else inputs, *cls.safety_of(cmd),
                   "" if cmd.safety is None else cmd.safety.escape)

    @staticmethod
    def safety_of(cmd: Any) -> tuple[bool, float]:
        """What the safety layer did to a Command: whether it changed it (the check did not pass the
        desired command, or the monitor acted) and the monitor's time before collision (s)."""
        safety = cmd.safety
        if safety is None:
            return False, math.inf
        return bool(not safety.passed or safety.action != "none"), float(safety.time_to_collision)

    @classmethod
    def stop(cls, stamp_ns: int | None, state: str, reason: str) -> Cycle:
        """A zero command without a step: ``state`` "stale" (an input too old) or "error" (the step raised)."""
        return cls(0.0, 0.0, state, stamp_ns=stamp_ns, reason=reason)


class Simulation:
    """One run's world, sensors and robot, a cycle at a time: [`sense()`][sense] gives what the follower
    is given, [`advance()`][advance] takes what it answered (a [`Cycle`][Cycle]), moves the robot and the
    world and logs the cycle; [`result()`][result] when `done`. [`simulate()`][simulate] drives it with an
    in-process [`atstar.Follower`][atstar.Follower]; ``atstar ros2 sim`` with a follower node over ROS 2.
    """

    def __init__(self, spec: str | dict[str, Any], *, seed: int = 0, config: SimConfig | None = None,
                 snapshot_every: int = 0, record_inputs: bool = False) -> None:
        spec = scenario(spec) if isinstance(spec, str) else spec
        check_scenario(spec, str(spec.get("name", "scenario")) if isinstance(spec, dict) else "scenario")
        self.spec = spec
        self.config = cfg = scenario_config(spec, config or SimConfig())
        self.world = world = build_world(spec)
        self.name = spec.get("name", "custom")
        self.seed = seed
        world.person.reset(seed + 1)
        if world.gait is not None:  # the legs' phases and facings: a stream of their own
            world.gait.reset(np.random.default_rng([seed, 20]), world)
        r0 = spec.get("robot", {})
        self.x, self.y, self.theta = float(r0.get("x", 0.0)), float(r0.get("y", 0.0)), float(r0.get("theta", 0.0))
        self.sensors = _Sensors(cfg, seed, self.theta)
        self.steps = int(round(float(spec.get("duration", 30.0)) / cfg.dt))
        self.snapshot_every, self.record_inputs = snapshot_every, record_inputs
        self.k = 0
        self.rows: list[tuple[Any, ...]] = []  # one tuple per cycle in _LOG_KEYS' order
        #: per cycle, world frame: the people a laser could see (truth) and the follower's tracks
        self.truth_frames: list[dict[Any, tuple[float, float]]] = []
        self.track_frames: list[dict[int, tuple[float, float]]] = []
        self._noted: list[tuple[Any, ...]] = []  # per cycle, what _frames() makes them of
        self.snapshots: list[dict[str, Any]] = []
        self.inputs: list[dict[str, Any]] = []
        footprint = cfg.follower.footprint
        self.contacts = Contacts(world, cfg.follower.robot_radius, cfg.dt, footprint)
        self._polygon = footprint is not None and footprint.polygon is not None
        # the robot's body: a disc footprint's radius, else robot_radius (a polygon is measured by Contacts)
        self._radius = float(footprint.radius) if footprint is not None and footprint.radius is not None \
            else cfg.follower.robot_radius
        # what a reactive crowd sees of it (a disc: ORCA's agent, the social force's neighbour): that disc,
        # or the one about the base origin that holds a polygon's every vertex
        polygon = None if footprint is None else footprint.polygon
        self._crowd_radius = self._radius if polygon is None else float(np.hypot(polygon[:, 0], polygon[:, 1]).max())
        self.moved: deque[tuple[float, float, float]] = deque(maxlen=_MOTION_KEPT)  # the last cycles' odometry
        self.pending = deque([(0.0, 0.0)] * cfg.latency)  # commands sent and not yet applied (latency)
        self.odometry: tuple[float, float, float] | None = None
        self.state_since: tuple[str, float] = ("", 0.0)
        self._sensed: dict[str, Any] | None = None
        self._detected = False  # a detection of the followed person has reached the follower (detector_once)

    @property
    def done(self) -> bool:
        return self.k >= self.steps

    @property
    def t(self) -> float:
        """This cycle's time (s)."""
        return self.k * self.config.dt

    def sense(self) -> dict[str, Any]:
        """This cycle's sensor readings as the follower takes them: ``scan``, ``heading``, ``target``
        and ``bearing`` (from the cycle's detections as `detector_inputs()` takes them: the robot-frame
        position and the bearing of the one most like the followed person, or None), ``odometry``
        (the wheel odometry of the last step, None at the first cycle), ``dt``, and ``detections``
        (everyone the detector reported this cycle, with their ages)."""
        cfg, sensors, world = self.config, self.sensors, self.world
        pose = (self.x, self.y, self.theta)
        scan = sensors.scan(world, pose)
        heading = sensors.compass(self.theta)
        detections = sensors.detections(world, pose, self.t)  # drawn each cycle, so the streams stay as they are
        if cfg.detector_once and self._detected:
            detections = []  # the laser alone after the first detection of the followed person
        # The one adapter: the detection most like the followed person is the target, the others
        # are everyone else the tracker is given.
        followed = _most_like(detections, REID_THRESHOLD)
        detection, bearing = (None, None) if followed is None else _carried(followed, self.moved, cfg.dt)
        self._detected = self._detected or followed is not None
        others = detected_people(detections, self.moved, cfg.dt, followed)
        self._sensed = {"scan": scan, "heading": heading, "target": detection, "bearing": bearing,
                        "odometry": self.odometry, "dt": cfg.dt, "detections": detections, "people": others}
        if self.record_inputs:
            self.inputs.append(self._sensed)
        return self._sensed

    def advance(self, cycle: Cycle) -> None:
        """Log the cycle, move the robot by ``cycle.v``, ``cycle.omega`` for ``dt`` and step the world."""
        if self._sensed is None:
            raise RuntimeError("Simulation.advance: call sense() first")
        cfg, world = self.config, self.world
        x, y, theta, t, k = self.x, self.y, self.theta, self.t, self.k
        radius = self._radius
        if self._polygon:
            clearance, people_gap = self.contacts.gaps_now(t, (x, y, theta), (world.person.x, world.person.y))
        else:
            clearance, people_gap = _clearance(world, x, y) - radius, _people_gap(world, x, y, radius)
        if cycle.state != self.state_since[0]:
            self.state_since = (cycle.state, t)
        tx = ty = math.nan
        if cycle.target is not None:
            c, s = math.cos(theta), math.sin(theta)
            tx, ty = x + c * cycle.target[0] - s * cycle.target[1], y + s * cycle.target[0] + c * cycle.target[1]
        goal = cycle.goal
        self.rows.append((t, x, y, theta, world.person.x, world.person.y, tx, ty,
                          goal[0] if goal else -1, goal[1] if goal else -1, cycle.desired_heading,
                          cycle.window_heading, cycle.v, cycle.omega, cycle.planner_ms, clearance,
                          people_gap, cycle.branch, cycle.state, cycle.seen, cycle.thinned,
                          self.sensors.faults, cycle.safety, cycle.target_id, cycle.safety_changed, cycle.ttc,
                          cycle.escape)
                         + self._apply(cycle))
        cmd = cycle.command
        self._note_people(x, y, theta, cmd)
        plan = None if cmd is None else cmd.plan
        if plan is not None and (plan.skeleton is not None or (self.snapshot_every and k % self.snapshot_every == 0)):
            prev = cycle.prev_heading
            self.snapshots.append({"t": t, "cycle": k, "pose": (x, y, theta), "free": cmd.window, "plan": plan,
                                   "goal": cmd.goal, "target": None if cmd.target is None else np.array(cmd.target),
                                   "prev_window": None if prev is None else float(wrap(prev - self._sensed["heading"])),
                                   "state": cmd.state})
        v, omega = self.rows[-1][-2:]  # what the wheels do this cycle (the command sent latency cycles ago)
        self.odometry = self.sensors.odometry(v, omega)
        self.moved.append(self.odometry)
        person_before = (world.person.x, world.person.y)
        self.x, self.y, theta1 = arc_pose(v, omega, cfg.dt, (x, y, theta))  # unicycle kinematics, an exact arc
        self.theta = float(wrap(theta1))
        # a reactive crowd sees the robot where it is, moving as its wheels move it this cycle
        world.step(cfg.dt, (x, y, v * math.cos(theta), v * math.sin(theta), self._crowd_radius))
        self.contacts.step(t, (x, y, theta), v, omega, person_before, (world.person.x, world.person.y))
        self.k += 1
        self._sensed = None

    def _apply(self, cycle: Cycle) -> tuple[float, float]:
        """The command the wheels apply this cycle: ``cycle``'s after ``latency`` cycles."""
        self.pending.append((cycle.v, cycle.omega))
        v, omega = self.pending.popleft()
        return (v, omega)

    def _note_people(self, x: float, y: float, theta: float, cmd: Any) -> None:
        """Keep this cycle's people for the tracking scores: where the robot sensed from, the people
        present (the world's disc states now: arrays nothing writes to) and the follower's confirmed
        tracks (robot frame). `_frames()` turns them into ``truth_frames`` and
        ``track_frames`` after the run, every cycle at once."""
        world = self.world
        states = world.disc_states(world.t) if world.discs else None
        people_now = getattr(cmd, "people", None) if cmd is not None else None
        tracks = None
        if people_now is not None and len(people_now):
            keep = people_now.confirmed
            tracks = (people_now.ids[keep], people_now.xy[keep])  # copies: the follower's arrays may be reused
        self._noted.append((x, y, theta, world.person.x, world.person.y, states, tracks))

    def _frames(self) -> None:
        """``truth_frames`` and ``track_frames`` (world frame) of the cycles noted since the last call:
        truth, everyone present within some laser's range and field of view from where the robot
        sensed (occlusion not taken out); the follower's confirmed tracks. The arithmetic of each
        cycle's own numpy, element for element, over every cycle at once."""
        noted = self._noted[len(self.truth_frames):]
        if not noted:
            return
        n = len(noted)
        x, y, theta = (np.array([c[i] for c in noted], dtype=np.float64) for i in range(3))
        # the people of each cycle: the followed person first, then the discs that are people present then
        cycle = np.arange(n)
        key: list[Any] = ["person"] * n
        px = np.array([c[3] for c in noted], dtype=np.float64)
        py = np.array([c[4] for c in noted], dtype=np.float64)
        if self.world.discs:
            xy = np.stack([c[5][0] for c in noted])  # (n, m, 2)
            on = np.stack([c[5][1] for c in noted]) & self.world.disc_arrays().person
            rows, cols = np.nonzero(on)  # by cycle, then disc index: each cycle's flatnonzero
            order = np.argsort(np.concatenate([cycle, rows]), kind="stable")  # each cycle's person, then its discs
            cycle = np.concatenate([cycle, rows])[order]
            key = [key[k] if k < n else int(cols[k - n]) for k in order.tolist()]
            px = np.concatenate([px, xy[rows, cols, 0]])[order]
            py = np.concatenate([py, xy[rows, cols, 1]])[order]
        visible = np.zeros(len(cycle), dtype=bool)
        for lz, (mx, my, myaw) in zip(self.config.lasers, self.config.follower.mounts):
            at = [mounted((c[0], c[1], c[2]), (mx, my, myaw)) for c in noted]
            lx = np.array([m[0] for m in at], dtype=np.float64)[cycle]
            ly = np.array([m[1] for m in at], dtype=np.float64)[cycle]
            d = np.hypot(px - lx, py - ly)
            bearing = np.abs(wrap(np.arctan2(py - ly, px - lx) - theta[cycle] - myaw))
            visible |= (d <= lz.max_range) & (bearing <= math.radians(lz.fov_deg) / 2)
        truth: list[dict[Any, tuple[float, float]]] = [{} for _ in range(n)]
        for c, k, a, b in zip(cycle[visible].tolist(), itertools.compress(key, visible.tolist()),
                              px[visible].tolist(), py[visible].tolist()):
            truth[c][k] = (a, b)
        self.truth_frames.extend(truth)
        tracked = [i for i, c in enumerate(noted) if c[6] is not None]
        frames: list[dict[int, tuple[float, float]]] = [{} for _ in range(n)]
        if tracked:
            ids = np.concatenate([noted[i][6][0] for i in tracked])
            pts = np.concatenate([noted[i][6][1] for i in tracked]).reshape(-1, 2)
            counts = [len(noted[i][6][0]) for i in tracked]  # each tracked cycle's confirmed tracks
            owner = np.repeat(tracked, counts)
            c, s = (np.repeat(np.array([f(float(noted[i][2])) for i in tracked], dtype=np.float64), counts)
                    for f in (math.cos, math.sin))
            wx = x[owner] + c * pts[:, 0] - s * pts[:, 1]  # robot_to_world's arithmetic
            wy = y[owner] + s * pts[:, 0] + c * pts[:, 1]
            for i, t, a, b in zip(owner.tolist(), ids.tolist(), wx.tolist(), wy.tolist()):
                frames[i][int(t)] = (a, b)
        self.track_frames.extend(frames)

    def result(self, planner: str) -> RunResult:
        """The run so far as a [`RunResult`][RunResult] (its metrics over the cycles logged)."""
        self._frames()
        columns = list(zip(*self.rows)) if self.rows else [() for _ in _LOG_KEYS]
        arrays = {k: np.asarray(vals) for k, vals in zip(_LOG_KEYS, columns)}
        metrics = _metrics(arrays, self.config.follower, self.contacts, self.config.dt)
        final, since = self.state_since
        end_reason = "duration" if final in ("following", "close", "") else f"{final} since t = {since:.1f} s"
        return RunResult(self.name, planner, self.seed, arrays, metrics, self.snapshots, self.world, end_reason,
                         contacts=list(self.contacts.events), inputs=self.inputs, truth_frames=self.truth_frames,
                         track_frames=self.track_frames, config=self.config)


class Link(Protocol):
    """A way from a cycle's sensor readings (what [`Simulation.sense()`][atstar.sim.Simulation.sense]
    gives) to the follower's [`atstar.Command`][atstar.Command]: ``simulate(..., link=...)``."""

    def step(self, readings: dict[str, Any]) -> Any: ...


def simulate(
    spec: str | dict[str, Any],
    planner: str | Any = "atstar",
    *,
    seed: int = 0,
    config: SimConfig | None = None,
    snapshot_every: int = 0,
    progress: Callable[[int, int], None] | None = None,
    record_inputs: bool = False,
    link: Callable[[Follower, SimConfig], Link] | None = None,
) -> RunResult:
    """Run one scenario with one planner; seeded and deterministic.

    ``spec`` is a scenario name or dict; ``planner`` a name from
    `PLANNERS` or a planner object. ``snapshot_every`` keeps the window,
    plan and pose of every n-th cycle and of every thinning re-plan (for
    pictures and animations). ``progress(cycle, total)`` is called per cycle.
    ``record_inputs`` keeps the follower's inputs per cycle (``RunResult.inputs``).
    ``link`` is the way the readings reach the follower: ``link(follower, config)`` makes a
    [`Link`][Link], whose ``step(readings)`` returns the follower's [`atstar.Command`][atstar.Command];
    None calls ``Follower.step`` with the readings. [`atstar.ros.simio.MessageLink`][atstar.ros.simio.MessageLink]
    is one: it sends them as the ROS 2 messages
    ``atstar ros2 sim`` publishes, read back as ``atstar ros2 follow`` reads them (float32 ranges,
    quaternions, odometry poses): the in-process twin of a run over ROS 2 (``atstar run --as-messages``).
    """
    sim = Simulation(spec, seed=seed, config=config, snapshot_every=snapshot_every, record_inputs=record_inputs)
    follower = Follower(planner, sim.config.follower)
    pname = planner if isinstance(planner, str) else follower.planner_name
    if link is not None:
        step: Callable[[dict[str, Any]], Any] = link(follower, sim.config).step
    else:
        def step(inp: dict[str, Any]) -> Any:
            return follower.step(inp["scan"], inp["heading"], inp["target"], bearing=inp["bearing"],
                                 odometry=inp["odometry"], dt=inp["dt"], detections=inp["people"])
    while not sim.done:
        inp = sim.sense()
        prev_world = follower.prev_heading
        sim.advance(Cycle.of(step(inp), prev_world))
        if progress:
            progress(sim.k, sim.steps)
    return sim.result(pname)
