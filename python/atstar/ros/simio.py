"""The simulator's sensors as the ROS 2 messages ``atstar ros2 sim`` publishes,
and their in-process twin (``atstar run --as-messages``), without ROS.

[`SensorMessages`][SensorMessages] turns one cycle's readings (what
[`atstar.sim.Simulation.sense()`][atstar.sim.Simulation.sense] gives) into message dicts: the scan
(float32 ranges and limits), the compass as sensor_msgs/Imu (a quaternion),
the wheel odometry integrated into nav_msgs/Odometry poses, the camera's
detection as geometry_msgs/PointStamped in the base frame and its bearing as
std_msgs/Float64. [`MessageLink`][MessageLink] hands those dicts to the same
[`FollowerInputs`][atstar.ros.inputs.FollowerInputs] that the follower node runs, so
a run through it equals a run over ROS 2 bit for bit.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

from .inputs import FollowerInputs
from .writing import imu_to_msg, odometry_to_msg, people_to_msg, point_to_msg, scan_to_msg

__all__ = ["SIM_T0_NS", "Frames", "MessageLink", "SensorMessages", "cycle_from_state", "cycle_stamp_ns", "laser_frame",
           "scan_topics"]

#: The simulated clock's start (ns): 1 s, so that no stamp is the "unset" time 0.
SIM_T0_NS = 1_000_000_000


def cycle_stamp_ns(k: int, dt: float) -> int:
    """The stamp (ns) of cycle ``k`` of a run with period ``dt`` s."""
    return SIM_T0_NS + k * int(round(dt * 1e9))


@dataclass(frozen=True)
class Frames:
    """The frame ids of the messages (REP-105 names)."""

    base: str = "base_link"
    odom: str = "odom"
    laser: str = "laser"
    imu: str = "imu_link"


def _compose(pose: tuple[float, float, float], step: tuple[float, float, float]) -> tuple[float, float, float]:
    x, y, yaw = pose
    dx, dy, dyaw = step
    c, s = math.cos(yaw), math.sin(yaw)
    return (x + c * dx - s * dy, y + s * dx + c * dy, math.remainder(yaw + dyaw, 2 * math.pi))


def scan_topics(lasers: int) -> list[str]:
    """The scan topics of a simulated robot with ``lasers`` lasers: ``scan`` (the first mount, the one that
    drives the cycle), then ``scan_1``, ``scan_2``, ... (a scenario's ``rear_laser`` is ``scan_1``); the
    follower node takes them as ``scan_topics`` with the mounts as ``laser_poses``, in that order."""
    return ["scan"] + [f"scan_{i}" for i in range(1, lasers)]


def laser_frame(base: str, laser: int) -> str:
    """The frame id of laser ``laser`` (``laser``, ``laser_1``, ...)."""
    return base if laser == 0 else f"{base}_{laser}"


class SensorMessages:
    """One cycle's sensor readings as message dicts, by topic role: ``scan``, ``imu``, ``odom``,
    ``person`` (None when the camera did not see the person), ``person_bearing`` (None too) and
    ``people`` (everyone else the detector saw, a PoseArray in the base frame); with
    several lasers, ``scan_1``, ``scan_2``, ... for the other mounts (see [`scan_topics()`][scan_topics])."""

    def __init__(self, frames: Frames = Frames(), dt: float = 0.1) -> None:
        self.frames, self.dt = frames, dt
        self.pose = (0.0, 0.0, 0.0)  # the wheel odometry, integrated (odometry frame)

    def cycle(self, inputs: dict[str, Any], stamp_ns: int, twist: tuple[float, float] = (0.0, 0.0)
              ) -> dict[str, Any]:
        f = self.frames
        stamp = {"sec": stamp_ns // 1_000_000_000, "nanosec": stamp_ns % 1_000_000_000}
        if inputs["odometry"] is not None:
            self.pose = _compose(self.pose, inputs["odometry"])
        target, bearing = inputs["target"], inputs["bearing"]
        scans = inputs["scan"] if isinstance(inputs["scan"], (list, tuple)) else [inputs["scan"]]
        out = {"imu": imu_to_msg(inputs["heading"], f.imu, stamp),
               "odom": odometry_to_msg(self.pose, f.odom, f.base, stamp, twist),
               "person": None if target is None else point_to_msg(target, f.base, stamp),
               "person_bearing": None if bearing is None else {"data": float(bearing)},
               "people": people_to_msg(inputs.get("people") or (), f.base, stamp)}
        for i, (topic, scan) in enumerate(zip(scan_topics(len(scans)), scans)):
            out[topic] = scan_to_msg(scan, laser_frame(f.laser, i), stamp, scan_time=self.dt)
        return out


class MessageLink:
    """The follower behind messages, in process: each cycle's readings become the messages
    ``atstar ros2 sim`` publishes and go through [`FollowerInputs`][FollowerInputs] as in ``atstar ros2 follow``
    (received in the node's order: odometry, IMU, person, bearing, people, then the scan)."""

    def __init__(self, follower: Any, config: Any, frames: Frames = Frames()) -> None:
        self.messages = SensorMessages(frames, config.dt)
        self.lasers = len(config.lasers)
        self.inputs = FollowerInputs(follower, lasers=self.lasers, base_frame=frames.base, odom_frame=frames.odom)
        self.dt = config.dt
        self.k = 0
        self.last = (0.0, 0.0)
        self.inputs.reset_clock(cycle_stamp_ns(0, self.dt))

    def step(self, readings: dict[str, Any]) -> Any:
        t = cycle_stamp_ns(self.k, self.dt)
        self.k += 1
        msgs = self.messages.cycle(readings, t, self.last)
        inp = self.inputs
        inp.on_odom(msgs["odom"], t)
        inp.on_imu(msgs["imu"], t)
        if msgs["person"] is not None:
            inp.on_person(msgs["person"], t)
        if msgs["person_bearing"] is not None:
            inp.on_bearing(msgs["person_bearing"], t)
        inp.on_people(msgs["people"], t)
        for i, topic in enumerate(scan_topics(self.lasers)[1:], 1):  # the other lasers first, as the node's order
            inp.on_scan(msgs[topic], t, i)
        cycle = inp.on_scan(msgs["scan"], t)
        if cycle is None or cycle.command is None:
            raise RuntimeError(f"the message link dropped the cycle at {t} ns: {dict(inp.dropped)} "
                               f"{cycle.reason if cycle else ''}")
        self.last = (cycle.command.v, cycle.command.omega)
        return cycle.command


def cycle_from_state(values: dict[str, str], v: float, omega: float) -> Any:
    """A [`atstar.sim.Cycle`][atstar.sim.Cycle] from the command (``v``, ``omega``) and the key/values of the follower
    node's ``~/state`` for that scan (empty: the cycle is logged with state "unknown")."""
    from ..sim import Cycle

    if not values or "branch" not in values:
        return Cycle(v, omega, values.get("state", "unknown") if values else "unknown")

    def number(key: str) -> float:
        text = values.get(key, "")
        return float(text) if text else math.nan

    target = None if not values.get("target_x") else (number("target_x"), number("target_y"))
    goal = None if not values.get("goal_row") else (int(values["goal_row"]), int(values["goal_col"]))
    return Cycle(v, omega, values["state"], values["branch"], target, goal, number("desired_heading"),
                 number("window_heading"), number("planner_ms"), values.get("seen") == "True",
                 values.get("thinned") == "True", values.get("safety", "none"),
                 target_id=int(values["target_id"]) if values.get("target_id") else -1,
                 safety_changed=values.get("safety_changed") == "True",
                 ttc=float(values["ttc"]) if values.get("ttc") else math.inf)
