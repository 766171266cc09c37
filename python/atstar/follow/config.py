"""FollowerConfig: every parameter of the following loop, one owner each
(ALGORITHM.md §1, §10, §11). Lengths in metres, times in seconds, angles in
degrees where the name says ``_deg`` (radians nowhere else here)."""

from __future__ import annotations

import math
from dataclasses import dataclass, fields
from typing import Any

from .._planning import PATH_MODES
from ..frames import Window
from .footprint import Footprint

__all__ = ["SAFETY_CHECKS", "FollowerConfig"]

_POSITIVE = (
    "cell", "robot_radius", "v_max", "omega_max", "accel_max", "decel_max", "follow_distance", "steer_gain",
    "speed_gain", "lost_timeout", "lookahead", "turn_delay", "cluster_gap", "person_radius", "person_max_width", "gate_min",
    "detector_gate", "accel_noise", "static_after", "memory", "gate_max", "coast_time", "atstar_threshold_deg",
    "people_timeout",
    "alpha_max", "check_horizon", "check_step", "emergency_decel", "backoff_speed", "recovery_time", "slowdown_ratio",
)
_NONNEGATIVE = ("look_distance", "safety_margin", "person_clear", "gate_growth", "clearance", "heading_threshold_deg",
                "check_margin", "people_margin", "people_time", "reaction_time", "stop_margin", "slowdown_margin",
                "time_before_collision", "wait_time", "people_spread", "yield_horizon", "yield_margin")
_ANGLES = ("turn_start_deg", "turn_stop_deg", "max_heading_error_deg", "face_start_deg")
#: The safety layer's checks (docs/algorithm.md §11): "rollout" (the command held over the horizon on its
#: arc, against the points and the people at their predicted positions), "velocity_obstacle" (straight-line
#: velocity obstacles, people at constant velocity), "none" (the collision monitor alone).
SAFETY_CHECKS = ("rollout", "velocity_obstacle", "none")


def _mount(value: Any, name: str) -> tuple[float, float, float]:
    """A laser mount (x, y, yaw): three finite numbers (m, m, rad)."""
    try:
        pose = tuple(float(v) for v in value)
    except (TypeError, ValueError):
        raise ValueError(f"{name}: expected (x, y, yaw), got {value!r}") from None
    if len(pose) != 3 or not all(math.isfinite(v) for v in pose):
        raise ValueError(f"{name}: expected three finite numbers (x, y, yaw), got {value!r}")
    return (pose[0], pose[1], pose[2])


@dataclass(frozen=True)
class FollowerConfig:
    """Parameters of [`atstar.Follower`][atstar.Follower] (defaults: ALGORITHM.md).

    Window (§1): ``window_cells`` x ``window_cells`` cells of ``cell`` m in
    front of the robot, which stands at the centre of cell
    ``(window_cells // 2, 0)``.

    Robot: ``robot_radius``; obstacles are inflated by radius +
    ``safety_margin`` from the laser hits, counting the cell rounding (§11);
    ``v_max`` (m/s), ``omega_max`` (rad/s), ``accel_max`` / ``decel_max``
    (m/s², speeding up / slowing down).

    Following: stop within ``follow_distance`` of the person (centre to
    centre); turn rate ``steer_gain`` x heading error; speed = the person's
    speed along the heading + ``speed_gain`` x (distance - follow_distance),
    times cos(heading error), and zero beyond ``max_heading_error_deg``.

    Lost target (§11): drive to the last-seen / predicted position while it is
    ahead; once unseen for ``turn_delay`` s, turn in place when it is predicted
    beyond ``turn_start_deg`` until it is within ``turn_stop_deg``; within
    ``follow_distance + look_distance`` of the prediction, stop and face it so
    that the camera can see the person again; stop after ``lost_timeout``
    without a sighting.

    Planner (used when the planner is given by name): ``heading_threshold_deg``
    (AT*'s l), ``lookahead`` (cells, Delta), ``clearance`` (cells, string
    pulling), ``path_mode``; the recommended AT*'s ``candidate_radii`` (cells),
    ``commitment`` (keep the side of the last connection point) and
    ``atstar_threshold_deg``, chosen by ``benchmarks/tune.py`` on tuning scenes
    (docs/tuning.txt); ``heading_threshold_deg`` is the paper's AT*'s and the
    threshold the metrics count heading changes above.

    Footprint: ``footprint``, the robot's body in the base frame (a radius in m, a list of
    polygon vertices [[x, y], ...], or a [`Footprint`][atstar.follow.Footprint]; None: none). Laser
    returns inside it are the robot itself: they are dropped and counted
    (`atstar.follow.Command.self_returns`); the simulator counts the contacts of this shape
    instead of the ``robot_radius`` disc. Planning keeps inflating by ``robot_radius``.

    Lasers: ``laser_pose`` (x, y, yaw) of the scanner in the robot frame (m, m,
    rad); for several scanners (front and rear, or any set) ``lasers``, one
    mount (x, y, yaw) each, in the order [`atstar.Follower.step()`][atstar.Follower.step] takes
    their scans (``laser_pose`` is then the first, or left at its default);
    [`mounts`][mounts] is the tuple in use either way. ``memory`` seconds of obstacles remembered beside and behind the
    robot, carried by the compass and the robot's motion; ``shadows_blocked``
    treats cells the laser has not seen as obstacles.

    Tracker (§11): scan points closer than ``cluster_gap`` chain into a cluster;
    a person is a cluster at most ``person_max_width`` wide, of a body of
    ``person_radius``; association gate ``gate_min`` + ``gate_growth`` x
    (seconds since the last update), at most ``gate_max``, around the
    prediction; a detector's position is refined by the cluster within
    ``detector_gate``; a cluster where obstacles already were ``static_after``
    s ago is static and not taken for a walking person; ``accel_noise``
    (m/s²) is the constant-velocity filter's process noise, and an unseen
    person's predicted speed fades with time constant ``coast_time``; the
    person's own returns (the points of their track's measurement: both legs
    of a pair) are cleared, and remembered points within ``person_clear`` of
    a fresh estimate; a bystander beside them stays an obstacle. Everyone else
    is tracked too (``track_people``): their tracks die unseen for
    ``people_timeout`` s, and every track reaches the safety layer as a body
    of ``person_radius`` (confirmed tracks at their predicted velocity,
    tentative ones seen this step standing); ``track_people=False`` keeps
    only the followed person's track (the first releases' loop).

    Vehicle limits and safety (docs/algorithm.md §11): ``alpha_max`` (rad/s²)
    bounds the change of the turn rate. ``safety_check`` (one of
    `SAFETY_CHECKS`) checks the command over ``check_horizon`` s against
    the obstacle points (every laser and the memory) and the predicted people
    (``check_step`` s apart; the prediction's radius grows by
    ``people_spread`` m per s): the robot must be able to stop (after
    ``reaction_time`` s, then at ``decel_max``) ``check_margin`` m short of a
    point or the followed person, and meet no other person (kept
    ``people_margin`` m off) within ``people_time`` s. The collision monitor
    then stops the robot for a body within ``stop_margin`` of it in the
    direction of motion, caps the speed at ``slowdown_ratio`` x ``v_max``
    within ``slowdown_margin``, and slows it so that the current command's
    collision lies ``time_before_collision`` s ahead (approach); a stop that
    ``decel_max`` cannot make in time brakes at ``emergency_decel``
    (state "emergency_stop"). Blocked, the robot waits ``wait_time`` s, then
    recovers for ``recovery_time`` s (turns toward the person, backs off at
    ``backoff_speed`` into space a laser sees behind it or that it drove
    through within ``memory`` s, or side-steps); a person seen beyond
    ``face_start_deg`` (behind or beside) is turned to in place.

    Out of the way (`atstar.follow.yielding`, docs/contacts.md): when another person's
    constant-velocity prediction would come within ``yield_margin`` m of the robot standing where it
    is within ``yield_horizon`` s, and the desired command does not keep that clear either, the
    motion within the limits that keeps the widest gap over that horizon is taken instead
    (``yield_horizon`` 0, the default: off; 3 s is the setting measured in docs/contacts.md).
    """

    window_cells: int = 50
    cell: float = 0.10
    robot_radius: float = 0.25
    safety_margin: float = 0.10
    v_max: float = 1.5
    omega_max: float = 1.5
    accel_max: float = 1.5
    decel_max: float = 3.0
    follow_distance: float = 1.0
    steer_gain: float = 2.0
    speed_gain: float = 1.2
    max_heading_error_deg: float = 45.0
    lost_timeout: float = 5.0
    turn_start_deg: float = 60.0
    turn_stop_deg: float = 30.0
    turn_delay: float = 1.0
    look_distance: float = 0.5
    heading_threshold_deg: float = 30.0
    lookahead: float = 4.0
    clearance: float = 1.0
    path_mode: str = "pulled"
    candidate_radii: tuple[float, ...] = (4.0, 8.0, 12.0)
    commitment: bool = False
    atstar_threshold_deg: float = 15.0
    laser_pose: tuple[float, float, float] = (0.0, 0.0, 0.0)
    lasers: tuple[tuple[float, float, float], ...] = ()
    memory: float = 1.0
    shadows_blocked: bool = False
    cluster_gap: float = 0.15
    person_radius: float = 0.3
    person_max_width: float = 0.8
    person_clear: float = 0.15
    gate_min: float = 0.4
    gate_growth: float = 1.5
    gate_max: float = 3.0
    detector_gate: float = 0.5
    static_after: float = 0.5
    accel_noise: float = 1.0
    coast_time: float = 2.0
    people_timeout: float = 2.0
    track_people: bool = True
    alpha_max: float = 6.0
    safety_check: str = "rollout"
    check_horizon: float = 2.0
    check_step: float = 0.1
    check_margin: float = 0.05
    people_margin: float = 0.15
    people_time: float = 2.0
    people_spread: float = 0.2
    reaction_time: float = 0.1
    emergency_decel: float = 6.0
    stop_margin: float = 0.03
    slowdown_margin: float = 0.10
    slowdown_ratio: float = 0.5
    time_before_collision: float = 1.0
    wait_time: float = 1.0
    recovery_time: float = 1.5
    backoff_speed: float = 0.25
    face_start_deg: float = 90.0
    yield_horizon: float = 0.0
    yield_margin: float = 0.15
    footprint: Footprint | None = None

    def __post_init__(self) -> None:
        if isinstance(self.window_cells, bool) or not isinstance(self.window_cells, int) or self.window_cells < 3:
            raise ValueError(f"window_cells: expected an integer >= 3, got {self.window_cells!r}")
        for name in _POSITIVE + _NONNEGATIVE + _ANGLES:
            v = getattr(self, name)
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
                raise ValueError(f"{name}: expected a finite number, got {v!r}")
            if name in _POSITIVE and v <= 0:
                raise ValueError(f"{name}: expected a value > 0, got {v!r}")
            if name in _NONNEGATIVE and v < 0:
                raise ValueError(f"{name}: expected a value >= 0, got {v!r}")
            if name in _ANGLES and not 0 < v <= 180:
                raise ValueError(f"{name}: expected an angle in (0, 180] degrees, got {v!r}")
        if self.turn_stop_deg > self.turn_start_deg:
            raise ValueError(f"turn_stop_deg: {self.turn_stop_deg} must not exceed turn_start_deg "
                             f"{self.turn_start_deg} (the hysteresis)")
        if self.safety_check not in SAFETY_CHECKS:
            raise ValueError(f"safety_check: expected one of {', '.join(SAFETY_CHECKS)}, got {self.safety_check!r}")
        if self.emergency_decel < self.decel_max:
            raise ValueError(f"emergency_decel: {self.emergency_decel} m/s² is below decel_max {self.decel_max} "
                             "(the emergency stop brakes harder)")
        if self.people_time > self.check_horizon:
            raise ValueError(f"people_time: {self.people_time} s exceeds check_horizon {self.check_horizon} s")
        if not 0 < self.slowdown_ratio <= 1:
            raise ValueError(f"slowdown_ratio: expected a value in (0, 1], got {self.slowdown_ratio!r}")
        if self.path_mode not in PATH_MODES:
            raise ValueError(f"path_mode: expected 'pulled' or 'grid', got {self.path_mode!r}")
        for flag in ("shadows_blocked", "commitment", "track_people"):
            if not isinstance(getattr(self, flag), bool):
                raise ValueError(f"{flag}: expected true or false, got {getattr(self, flag)!r}")
        try:
            radii = tuple(float(v) for v in self.candidate_radii)
        except (TypeError, ValueError):
            raise ValueError(f"candidate_radii: expected radii in cells, got {self.candidate_radii!r}") from None
        if not radii or not all(math.isfinite(v) and v > 0 for v in radii):
            raise ValueError(f"candidate_radii: expected one or more finite radii > 0 (cells), got {self.candidate_radii!r}")
        object.__setattr__(self, "candidate_radii", radii)
        pose = _mount(self.laser_pose, "laser_pose")
        object.__setattr__(self, "laser_pose", pose)
        if isinstance(self.lasers, (str, bytes)) or not hasattr(self.lasers, "__iter__"):
            raise ValueError(f"lasers: expected a list of mounts (x, y, yaw), got {self.lasers!r}")
        lasers = tuple(_mount(m, f"lasers[{i}]") for i, m in enumerate(self.lasers))
        if lasers:
            if pose != (0.0, 0.0, 0.0) and pose != lasers[0]:
                raise ValueError(f"laser_pose: {pose} differs from lasers[0] {lasers[0]}; give the mounts once, "
                                 "in lasers (laser_pose is the one-laser form)")
            object.__setattr__(self, "laser_pose", lasers[0])
        object.__setattr__(self, "lasers", lasers)
        try:
            object.__setattr__(self, "footprint", Footprint.of(self.footprint))
        except (TypeError, ValueError) as exc:
            raise ValueError(f"footprint: {exc}".replace("footprint: footprint", "footprint")) from None
        Window(self.window_cells, self.cell)  # validates the geometry

    @property
    def window(self) -> Window:
        """The rolling window's geometry."""
        return Window(self.window_cells, self.cell)

    @property
    def mounts(self) -> tuple[tuple[float, float, float], ...]:
        """The laser mounts (x, y, yaw) in use, one per scan that [`atstar.Follower.step()`][atstar.Follower.step] takes."""
        return self.lasers or (self.laser_pose,)

    @property
    def inflation(self) -> float:
        """Robot radius plus safety margin (m)."""
        return self.robot_radius + self.safety_margin

    @classmethod
    def from_dict(cls, data: dict[str, Any], where: str = "follower") -> FollowerConfig:
        """A config from a mapping of field names (unknown keys are an error naming them)."""
        if not isinstance(data, dict):
            raise ValueError(f"{where}: expected a mapping of FollowerConfig fields, got {type(data).__name__}")
        names = {f.name for f in fields(cls)}
        unknown = sorted(set(data) - names)
        if unknown:
            raise ValueError(f"{where}: unknown key(s) {', '.join(map(repr, unknown))}; allowed: {', '.join(sorted(names))}")
        try:
            return cls(**data)
        except (TypeError, ValueError) as exc:
            raise ValueError(f"{where}: {exc}") from None
