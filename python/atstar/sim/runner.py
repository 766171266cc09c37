"""The simulation loop (ALGORITHM.md §10): the world and the sensors here,
everything the robot does in :class:`atstar.Follower`:

    sensors (laser, compass, camera, wheel odometry) -> Follower.step -> unicycle kinematics -> world.step
"""

from __future__ import annotations

import csv
import math
from dataclasses import dataclass, field
from typing import Any, Callable

import numpy as np
import numpy.typing as npt

from .._files import open_replacing, replacing
from ..follow import PLANNERS, Follower, FollowerConfig, Scan, make_planner
from ..frames import wrap
from ..stats import heading_change_stats
from .scenarios import build_world, check_scenario, scenario, scenario_config
from .sensors import Camera, Compass, Laser

__all__ = ["METRIC_KEYS", "PLANNERS", "RunResult", "SimConfig", "make_planner", "simulate"]

METRIC_KEYS = (
    "max_heading_change_deg",
    "mean_heading_change_deg",
    "p95_heading_change_deg",
    "heading_changes_over_threshold",
    "robot_heading_change_max_deg",
    "collisions",
    "collisions_at_fault",
    "collisions_struck",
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
    "jerk_mean",
    "angular_jerk_mean",
)

#: A contact counts against the robot when its own last move brought it closer to what it
#: touches by more than this speed (m/s) times the step, the world held still at the contact's time.
MOVING = 0.01
#: Another person's disc this close (m) to the robot's disc is an intrusion (Follow-Bench's personal space).
INTRUSION = 0.45
#: A run succeeds when it ends with the person within the following distance plus this (m).
SUCCESS_MARGIN = 1.0


@dataclass(frozen=True)
class SimConfig:
    """The simulated world around the follower (defaults: ALGORITHM.md §10).

    ``follower`` owns every parameter of the robot's loop (radius, speeds,
    margins, tracker, planner); the rest is the world's: the control period
    ``dt``, the sensors, and the wheel odometry's noise (relative noise on the
    distance travelled, and rad per sqrt(s) on the turn) that the follower
    receives. ``camera_range`` sends the camera's detection with its coarse
    range (from the person's apparent size) as the follower's ``target``;
    without it only the bearing goes in (the paper's method: the range comes
    from the laser).
    """

    dt: float = 0.1
    follower: FollowerConfig = field(default_factory=FollowerConfig)
    laser: Laser = field(default_factory=Laser)
    compass: Compass = field(default_factory=Compass)
    camera: Camera = field(default_factory=Camera)
    camera_range: bool = True
    odometry_noise: float = 0.02
    odometry_turn_noise: float = 0.02

    def __post_init__(self) -> None:
        if not (isinstance(self.dt, (int, float)) and math.isfinite(self.dt) and self.dt > 0):
            raise ValueError(f"dt: expected a finite value > 0, got {self.dt!r}")
        for name in ("odometry_noise", "odometry_turn_noise"):
            v = getattr(self, name)
            if not (isinstance(v, (int, float)) and math.isfinite(v) and v >= 0):
                raise ValueError(f"{name}: expected a finite value >= 0, got {v!r}")
        if not isinstance(self.follower, FollowerConfig):
            raise TypeError(f"follower: expected a FollowerConfig, got {type(self.follower).__name__}")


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
    #: With ``simulate(record_inputs=True)``: per cycle, what the follower was given
    #: (``scan``, ``heading``, ``target``, ``bearing``, ``odometry``, ``dt``): enough to replay the run.
    inputs: list[dict[str, Any]] = field(default_factory=list)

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


def _metrics(log: dict[str, npt.NDArray[Any]], follower: FollowerConfig, at_fault: int, struck: int,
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
    return {
        **heading_change_stats(log["desired_heading"], follower.heading_threshold_deg),
        "robot_heading_change_max_deg": f(dth.max()) if len(dth) else None,
        "collisions": int(at_fault + struck),
        "collisions_at_fault": int(at_fault),
        "collisions_struck": int(struck),
        "min_clearance_m": f(log["clearance"].min()) if len(log["clearance"]) else None,
        "mean_follow_distance_m": f(dist.mean()) if n else None,
        "path_length_m": f(step.sum()),
        "time_to_reach_s": f(log["t"][reach[0]]) if len(reach) else None,
        "planner_ms_mean": f(ms.mean()) if len(ms) else None,
        "planner_ms_p99": f(np.percentile(ms, 99)) if len(ms) else None,
        "thinning_replans": int(np.sum(log["thinned"])),
        "cycles": int(n),
        "success": (bool(at_fault == 0 and dist[-1] <= follow + SUCCESS_MARGIN and unseen_run <= follower.lost_timeout)
                    if n else None),
        "target_visible_ratio": f(seen.mean()) if n else None,
        "following_zone_ratio": f((np.abs(dist - follow) <= 0.5).mean()) if n else None,
        "intrusion_s": f((log["people_gap"] < INTRUSION).sum() * dt) if n else None,
        "jerk_mean": jerk(log["v"]),
        "angular_jerk_mean": jerk(log["omega"]),
    }


class _Sensors:
    """The simulated sensors of one run, with its random streams."""

    def __init__(self, cfg: SimConfig, seed: int, theta: float) -> None:
        self.cfg = cfg
        self.rng = np.random.default_rng(seed)
        self.odo_rng = np.random.default_rng([seed, 2])  # its own stream: odometry leaves the others' draws alone
        self.last_compass = theta
        self.faults = 0
        lz = cfg.laser
        self.angle_min = -math.radians(lz.fov_deg) / 2
        self.angle_increment = math.radians(lz.resolution_deg)

    def scan(self, world: Any, pose: tuple[float, float, float]) -> Scan:
        ranges = self.cfg.laser.scan(world, pose, self.rng)  # inf: no return; NaN: a failed beam (REP-117)
        if not (isinstance(ranges, np.ndarray) and ranges.dtype == np.float64 and ranges.ndim == 1 and len(ranges)):
            return Scan(ranges, self.angle_min, self.angle_increment, 0.0, self.cfg.laser.max_range)
        return Scan.checked(ranges, self.angle_min, self.angle_increment, 0.0, float(self.cfg.laser.max_range))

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

    def odometry(self, v: float, omega: float) -> tuple[float, float, float]:
        """Wheel odometry of a step (previous robot frame, noisy)."""
        dt = self.cfg.dt
        n_travel, n_turn = self.odo_rng.normal(size=2).tolist()  # the same draws as two normal() calls
        travel = v * dt * (1.0 + self.cfg.odometry_noise * n_travel)
        turn = omega * dt + self.cfg.odometry_turn_noise * math.sqrt(dt) * n_turn * (v > 0 or omega != 0)
        return (travel * math.cos(turn / 2), travel * math.sin(turn / 2), turn)


def _people_gap(world: Any, x: float, y: float, radius: float) -> float:
    """Distance (m) from the robot's disc to the nearest other person (a moving disc present now)."""
    gaps = [math.hypot(cx - x, cy - y) - d.r - radius for d in world.discs if not d.static and d.present(world.t)
            for cx, cy in [d.center(world.t)]]
    return min(gaps) if gaps else math.inf


def _clearance(world: Any, x: float, y: float, present_at: float | None = None) -> float:
    """Distance (m) from (x, y) to the nearest obstacle surface or the person's body (negative
    inside); with ``present_at``, of the things that were there at that time as well."""
    return float(min(world.clearance(x, y, present_at=present_at),
                     math.hypot(world.person.x - x, world.person.y - y) - world.person.radius))


def _robot_closed_in(world: Any, now: tuple[float, float], before: tuple[float, float], radius: float,
                     dt: float) -> bool:
    """Whether a contact that begins now is the robot's fault: it touches something that was
    there a cycle ago (not a pedestrian who entered the recorded data right on it), and its own
    last move (``before`` -> ``now``) brought it closer to that, the world held as it is now. A
    robot standing still, or driving away from someone who walks into it from behind or the
    side, is struck; one that drives into a box or a person is at fault."""
    since = world.t - dt
    if _clearance(world, *now, present_at=since) >= radius:
        return False
    return _clearance(world, *before, present_at=since) - _clearance(world, *now, present_at=since) > MOVING * dt


def _move(x: float, y: float, theta: float, v: float, omega: float, dt: float) -> tuple[float, float, float]:
    """Unicycle kinematics, an exact arc."""
    if abs(omega) > 1e-9:
        x += v / omega * (math.sin(theta + omega * dt) - math.sin(theta))
        y -= v / omega * (math.cos(theta + omega * dt) - math.cos(theta))
    else:
        x += v * dt * math.cos(theta)
        y += v * dt * math.sin(theta)
    return x, y, float(wrap(theta + omega * dt))


_LOG_KEYS = ("t", "robot_x", "robot_y", "robot_theta", "person_x", "person_y", "target_x", "target_y",
             "goal_row", "goal_col", "desired_heading", "window_heading", "v", "omega", "planner_ms", "clearance",
             "people_gap", "branch", "state", "target_seen", "thinned", "sensor_faults")


def simulate(
    spec: str | dict[str, Any],
    planner: str | Any = "atstar",
    *,
    seed: int = 0,
    config: SimConfig | None = None,
    snapshot_every: int = 0,
    progress: Callable[[int, int], None] | None = None,
    record_inputs: bool = False,
) -> RunResult:
    """Run one scenario with one planner; seeded and deterministic.

    ``spec`` is a scenario name or dict; ``planner`` a name from
    :data:`PLANNERS` or a planner object. ``snapshot_every`` keeps the window,
    plan and pose of every n-th cycle and of every thinning re-plan (for
    pictures and animations). ``progress(cycle, total)`` is called per cycle.
    ``record_inputs`` keeps the follower's inputs per cycle (``RunResult.inputs``).
    """
    spec = scenario(spec) if isinstance(spec, str) else spec
    check_scenario(spec, str(spec.get("name", "scenario")) if isinstance(spec, dict) else "scenario")
    cfg = scenario_config(spec, config or SimConfig())
    world = build_world(spec)
    name = spec.get("name", "custom")
    follower = Follower(planner, cfg.follower)
    pname = planner if isinstance(planner, str) else follower.planner_name
    world.person.reset(seed + 1)
    r0 = spec.get("robot", {})
    x, y, theta = float(r0.get("x", 0.0)), float(r0.get("y", 0.0)), float(r0.get("theta", 0.0))
    sensors = _Sensors(cfg, seed, theta)
    steps = int(round(float(spec.get("duration", 30.0)) / cfg.dt))
    radius = cfg.follower.robot_radius
    rows: list[tuple[Any, ...]] = []  # one tuple per cycle in _LOG_KEYS' order
    snapshots: list[dict[str, Any]] = []
    at_fault = struck = 0
    in_contact = False
    prev_xy = (x, y)
    odometry: tuple[float, float, float] | None = None
    state_since: tuple[str, float] = ("", 0.0)
    inputs: list[dict[str, Any]] = []
    for k in range(steps):
        t = k * cfg.dt
        pose = (x, y, theta)
        scan = sensors.scan(world, pose)
        heading = sensors.compass(theta)
        seen = sensors.camera(world, pose)
        detection = None
        if seen is not None and cfg.camera_range:
            detection = (seen[1] * math.cos(seen[0]), seen[1] * math.sin(seen[0]))
        prev_world = follower.prev_heading
        bearing = None if seen is None else seen[0]
        if record_inputs:
            inputs.append({"scan": scan, "heading": heading, "target": detection, "bearing": bearing,
                           "odometry": odometry, "dt": cfg.dt})
        cmd = follower.step(scan, heading, detection, bearing=bearing, odometry=odometry, dt=cfg.dt)
        clearance = _clearance(world, x, y) - radius
        if clearance < 0 and not in_contact:
            if _robot_closed_in(world, (x, y), prev_xy, radius, cfg.dt):
                at_fault += 1
            else:
                struck += 1
        in_contact = clearance < 0
        if cmd.state != state_since[0]:
            state_since = (cmd.state, t)
        plan = cmd.plan
        tx = ty = math.nan
        if cmd.target is not None:
            c, s = math.cos(theta), math.sin(theta)
            tx, ty = x + c * cmd.target[0] - s * cmd.target[1], y + s * cmd.target[0] + c * cmd.target[1]
        row = (t, x, y, theta, world.person.x, world.person.y, tx, ty,
               cmd.goal[0] if cmd.goal else -1, cmd.goal[1] if cmd.goal else -1,
               math.nan if cmd.desired_heading is None else cmd.desired_heading,
               math.nan if plan is None or plan.heading is None else plan.heading,
               cmd.v, cmd.omega, cmd.timings["planning"] / 1e3 if plan else math.nan,
               clearance, _people_gap(world, x, y, radius), plan.branch if plan else "none", cmd.state,
               bool(cmd.estimate is not None and cmd.estimate.seen), plan is not None and plan.skeleton is not None,
               sensors.faults)
        rows.append(row)
        if plan is not None and (plan.skeleton is not None or (snapshot_every and k % snapshot_every == 0)):
            snapshots.append({"t": t, "cycle": k, "pose": pose, "free": cmd.window, "plan": plan, "goal": cmd.goal,
                              "target": None if cmd.target is None else np.array(cmd.target), "prev_window":
                              None if prev_world is None else float(wrap(prev_world - heading)),
                              "state": cmd.state})
        odometry = sensors.odometry(cmd.v, cmd.omega)
        prev_xy = (x, y)
        x, y, theta = _move(x, y, theta, cmd.v, cmd.omega, cfg.dt)
        world.step(cfg.dt)
        if progress:
            progress(k + 1, steps)
    columns = list(zip(*rows)) if rows else [() for _ in _LOG_KEYS]
    arrays = {k: np.asarray(vals) for k, vals in zip(_LOG_KEYS, columns)}
    metrics = _metrics(arrays, cfg.follower, at_fault, struck, cfg.dt)
    final, since = state_since
    end_reason = "duration" if final in ("following", "close", "") else f"{final} since t = {since:.1f} s"
    return RunResult(name, pname, seed, arrays, metrics, snapshots, world, end_reason, inputs)
