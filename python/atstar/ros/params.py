"""The follower node's parameters, declared once (without ROS): names, defaults,
descriptions and ranges. [`atstar.ros.node`][atstar.ros.node] declares them on the node; the
docs' table and the sample params file are made from them
(``python -m atstar.ros.params --table`` / ``--yaml``).

Every [`atstar.FollowerConfig`][atstar.FollowerConfig] field is a parameter of the same name
(``laser_pose`` is the first mount of ``laser_poses``), plus ``planner``, the
topics, the frames, the QoS and the node's own limits.
"""

from __future__ import annotations

import math
import sys
from dataclasses import dataclass, fields
from typing import Any

from ..follow import PLANNERS, FollowerConfig
from ..follow import config as _config

__all__ = ["NODE_PARAMETERS", "Param", "follower_config", "parameters", "sample_yaml", "table"]


@dataclass(frozen=True)
class Param:
    """One parameter: ``name``, ``default`` (its type is the parameter's), ``description``,
    ``choices`` (strings) or ``low``/``high`` (a number's range, inclusive), and ``runtime`` (a
    change applies at once; else at the next configure)."""

    name: str
    default: Any
    description: str
    choices: tuple[str, ...] = ()
    low: float | None = None
    high: float | None = None
    runtime: bool = False

    @property
    def type_name(self) -> str:
        d = self.default
        if isinstance(d, bool):
            return "bool"
        if isinstance(d, int):
            return "int"
        if isinstance(d, float):
            return "double"
        if isinstance(d, str):
            return "string"
        if isinstance(d, (list, tuple)) and all(isinstance(v, str) for v in d) and d:
            return "string[]"
        return "double[]"

    @property
    def range_text(self) -> str:
        if self.choices:
            return " / ".join(self.choices)
        if self.low is None and self.high is None:
            return ""
        low = "" if self.low is None else f"{self.low:g}"
        high = "" if self.high is None or self.high >= sys.float_info.max else f"{self.high:g}"
        return f"{low} .. {high}".strip()


#: One line per FollowerConfig field (the class docstring says more).
FOLLOWER_DESCRIPTIONS = {
    "window_cells": "rolling window side in cells",
    "cell": "window cell size (m)",
    "robot_radius": "robot radius (m)",
    "safety_margin": "extra inflation beyond the radius (m)",
    "v_max": "top speed (m/s)",
    "omega_max": "top turn rate (rad/s)",
    "accel_max": "speeding up (m/s^2)",
    "decel_max": "slowing down (m/s^2)",
    "follow_distance": "stop this far from the person, centre to centre (m)",
    "steer_gain": "turn rate per rad of heading error (1/s)",
    "speed_gain": "speed per metre beyond follow_distance (1/s)",
    "max_heading_error_deg": "no forward speed beyond this heading error (deg)",
    "lost_timeout": "stop after this long without a sighting (s)",
    "turn_start_deg": "lost target: turn in place beyond this bearing (deg)",
    "turn_stop_deg": "lost target: stop turning within this bearing (deg)",
    "turn_delay": "lost target: unseen this long before turning (s)",
    "look_distance": "lost target: stop and look within follow_distance + this (m)",
    "heading_threshold_deg": "paper AT*'s threshold l; heading changes counted above it (deg)",
    "lookahead": "line-of-sight lookahead Delta (cells)",
    "clearance": "string pulling clearance (cells)",
    "path_mode": "path the heading is taken on",
    "candidate_radii": "AT* connection candidate circles (cells)",
    "commitment": "AT* keeps the side of its last connection point",
    "atstar_threshold_deg": "recommended AT*'s heading threshold (deg)",
    "memory": "obstacles remembered beside and behind the robot (s)",
    "shadows_blocked": "cells the laser has not seen are obstacles",
    "cluster_gap": "scan points closer than this chain into a cluster (m)",
    "person_radius": "a person's body radius (m)",
    "person_max_width": "widest cluster taken for a person (m)",
    "person_clear": "own returns cleared within person_radius + this (m)",
    "gate_min": "association gate around the prediction (m)",
    "gate_growth": "gate growth per second unseen (m/s)",
    "gate_max": "largest association gate (m)",
    "detector_gate": "a detection is refined by a cluster within this (m)",
    "static_after": "a cluster where obstacles were this long ago is static (s)",
    "accel_noise": "person filter process noise (m/s^2)",
    "coast_time": "an unseen person's predicted speed fades with this time constant (s)",
    "people_timeout": "another person's confirmed track unseen this long is dropped (s)",
    "track_people": "track everyone and give the safety layer their bodies (false: the followed person alone)",
    "alpha_max": "largest change of the turn rate (rad/s^2)",
    "safety_check": "how a command is checked over the horizon",
    "check_horizon": "the command is checked this far ahead (s)",
    "check_step": "time between the checked poses (s)",
    "check_margin": "stop at least this short of an obstacle point (m)",
    "people_margin": "keep other people this far off (m)",
    "people_time": "meet no other person within this time (s)",
    "people_spread": "a predicted person's radius grows this much per second (m/s)",
    "reaction_time": "time before braking starts (s)",
    "emergency_decel": "braking of an emergency stop (m/s^2)",
    "stop_margin": "collision monitor: stop for a body this close ahead (m)",
    "slowdown_margin": "collision monitor: slow down for a body this close (m)",
    "slowdown_ratio": "collision monitor: speed cap within slowdown_margin (x v_max)",
    "time_before_collision": "collision monitor: the next collision at least this far ahead (s)",
    "wait_time": "blocked: wait this long before recovering (s)",
    "recovery_time": "recovery lasts this long (s)",
    "backoff_speed": "recovery: backing-off speed (m/s)",
    "face_start_deg": "a person seen beyond this bearing is turned to in place (deg)",
    "yield_horizon": "out of the way: a walker who would reach the robot standing within this time is escaped (s; 0: off)",
    "yield_margin": "out of the way: the gap to a walker that counts as reached (m)",
}

#: The follower fields that are not single parameters: the mounts come from laser_poses, the footprint
#: from the string parameter footprint (as Nav2's costmaps take it).
_NOT_PARAMETERS = ("laser_pose", "lasers", "footprint")


def _follower_params() -> list[Param]:
    defaults = FollowerConfig()
    out = []
    for f in fields(FollowerConfig):
        if f.name in _NOT_PARAMETERS:
            continue
        value = getattr(defaults, f.name)
        if isinstance(value, tuple):
            value = [float(v) for v in value]
        low: float | None = None
        high: float | None = None
        choices: tuple[str, ...] = ()
        if f.name in _config._ANGLES:
            low, high = 0.0, 180.0
        elif f.name in _config._POSITIVE or f.name in _config._NONNEGATIVE:
            low, high = 0.0, sys.float_info.max
        elif f.name == "window_cells":
            low, high = 3, 10_000
        elif f.name == "path_mode":
            choices = ("pulled", "grid")
        elif f.name == "safety_check":
            choices = _config.SAFETY_CHECKS
        description = FOLLOWER_DESCRIPTIONS.get(f.name, f"FollowerConfig.{f.name}")
        if f.name in _config._POSITIVE:
            description += ", > 0"
        out.append(Param(f.name, value, description, choices, low, high, runtime=True))
    return out


#: The node's own parameters (beside the follower's).
NODE_PARAMETERS = (
    Param("planner", "atstar", "the planner", choices=PLANNERS, runtime=True),
    Param("footprint", "", "the robot's body in base_frame, as Nav2 writes it: \"[[x, y], ...]\" (a polygon, m) or a "
          "radius \"0.3\" (m); laser returns inside it are the robot itself; empty: the disc of robot_radius",
          runtime=True),
    Param("scan_topics", ["scan"], "sensor_msgs/LaserScan topics, one per laser; the first drives the cycle"),
    Param("laser_poses", [0.0, 0.0, 0.0], "each laser's mount x, y, yaw in the base frame (m, m, rad), 3 per topic"),
    Param("laser_poses_from", "parameters", "the mounts from laser_poses, or from /tf_static (read once, by the "
          "scans' frame ids)", choices=("parameters", "tf_static")),
    Param("heading_source", "imu", "the compass: sensor_msgs/Imu on imu_topic, or the odometry's yaw",
          choices=("imu", "odom")),
    Param("imu_topic", "imu", "sensor_msgs/Imu (orientation)"),
    Param("odom_topic", "odom", "nav_msgs/Odometry: the motion between scans (and the heading with "
          "heading_source odom)"),
    Param("person_topic", "person", "the followed person: geometry_msgs/PointStamped or PoseStamped (person_type), "
          "in base_frame or odom_frame"),
    Param("person_type", "point", "the person topic's type: PointStamped or PoseStamped", choices=("point", "pose")),
    Param("person_bearing_topic", "person_bearing", "std_msgs/Float64: a camera bearing to the person (rad)"),
    Param("people_topic", "people", "geometry_msgs/PoseArray: everyone a detector sees (stamped)"),
    Param("people_similarity_topic", "people_similarity", "std_msgs/Float32MultiArray: appearance similarities in "
          "[0, 1], in the PoseArray's order"),
    Param("cmd_vel_topic", "cmd_vel", "the command out: geometry_msgs/Twist (TwistStamped with "
          "enable_stamped_cmd_vel)"),
    Param("enable_stamped_cmd_vel", False, "publish geometry_msgs/TwistStamped (stamped with the scan's stamp), "
          "as Nav2's parameter of that name"),
    Param("base_frame", "base_link", "the robot's frame (commands, path, window, markers)"),
    Param("odom_frame", "odom", "the odometry frame (a person may be given in it)"),
    Param("qos", "sensor_data", "sensor subscriptions: best effort (sensor_data) or reliable (what atstar ros2 sim "
          "--lockstep needs)", choices=("sensor_data", "reliable")),
    Param("stale_timeout", 0.5, "no scan for this long, or a heading this old, publishes a zero command (s), > 0",
          low=0.0, high=sys.float_info.max, runtime=True),
    Param("odom_wait", 0.05, "a scan stamped after the newest odometry waits this long for the odometry covering "
          "its stamp, then goes on with the latest pose, counted in odom_late (s; one odometry period, as tf2's "
          "message filter tolerance; 0: no wait)", low=0.0, high=sys.float_info.max, runtime=True),
    Param("person_max_range", 20.0, "a person farther from the robot is dropped (m), > 0", low=0.0,
          high=sys.float_info.max, runtime=True),
    Param("publish_window", True, "publish ~/window (nav_msgs/OccupancyGrid) each cycle it has a subscriber", runtime=True),
    Param("publish_markers", True, "publish ~/markers (visualization_msgs/MarkerArray) each cycle it has a "
          "subscriber", runtime=True),
)


def parameters() -> list[Param]:
    """Every parameter of the follower node, the follower's first."""
    return [*_follower_params(), *NODE_PARAMETERS]


def follower_config(values: dict[str, Any]) -> FollowerConfig:
    """A FollowerConfig from parameter values (the follower's fields; ``laser_poses`` gives the mounts).

    With several mounts the config needs a follower that takes them
    (``FollowerConfig.lasers``); otherwise that is a ValueError naming
    ``laser_poses``. Bad values are the ValueError of FollowerConfig.
    """
    names = {f.name for f in fields(FollowerConfig)}
    kwargs: dict[str, Any] = {k: (tuple(v) if isinstance(v, list) else v) for k, v in values.items()
              if k in names and k not in _NOT_PARAMETERS}
    kwargs["footprint"] = footprint(values.get("footprint", ""))
    poses = mounts(values.get("laser_poses", [0.0, 0.0, 0.0]), len(values.get("scan_topics", ["scan"])))
    kwargs["laser_pose"] = poses[0]
    if len(poses) > 1:
        if "lasers" not in names:
            raise ValueError(f"laser_poses: {len(poses)} lasers need a follower with FollowerConfig.lasers "
                             "(this atstar takes one)")
        kwargs["lasers"] = tuple(poses)
    return FollowerConfig(**kwargs)


def footprint(text: Any) -> Any:
    """The ``footprint`` parameter: "" (None: no footprint), a radius "0.3" or a polygon "[[x, y], ...]"
    (Nav2's form), as [`atstar.follow.Footprint`][atstar.follow.Footprint] takes it; a ValueError naming ``footprint`` else."""
    import yaml

    if not isinstance(text, str):
        raise ValueError(f"footprint: expected a string such as \"[[0.3, 0.2], [-0.3, 0.2], [-0.3, -0.2]]\" or "
                         f"\"0.3\", got {text!r}")
    if not text.strip():
        return None
    try:
        value = yaml.safe_load(text)
    except yaml.YAMLError:
        value = text
    if isinstance(value, bool) or not isinstance(value, (int, float, list)):
        raise ValueError(f"footprint: expected a radius \"0.3\" or a polygon \"[[x, y], ...]\" (m), got {text!r}")
    return value


def mounts(flat: Any, count: int) -> list[tuple[float, float, float]]:
    """``laser_poses`` (3 numbers per laser) as ``count`` (x, y, yaw) mounts."""
    values = [float(v) for v in flat]
    if len(values) != 3 * count:
        raise ValueError(f"laser_poses: expected 3 numbers (x, y, yaw) per laser, {3 * count} for {count} "
                         f"scan topic(s), got {len(values)}")
    if not all(math.isfinite(v) for v in values):
        raise ValueError(f"laser_poses: expected finite numbers, got {values}")
    return [(values[i], values[i + 1], values[i + 2]) for i in range(0, len(values), 3)]


def table() -> str:
    """The parameters as a Markdown table (the docs' table is this, checked by the docs test)."""
    rows = ["| parameter | type | default | range | at once | what |", "|---|---|---|---|---|---|"]
    for p in parameters():
        default = p.default
        shown = (str(default).lower() if isinstance(default, bool)
                 else "[" + ", ".join(f"{v:g}" if isinstance(v, float) else str(v) for v in default) + "]"
                 if isinstance(default, list) else f"{default:g}" if isinstance(default, float) else str(default))
        rows.append(f"| `{p.name}` | {p.type_name} | `{shown}` | {p.range_text} | {'yes' if p.runtime else 'no'} | "
                    f"{p.description} |")
    return "\n".join(rows)


def sample_yaml(node: str = "atstar_follower") -> str:
    """A params file with every parameter at its default (``--ros-args --params-file``)."""
    import yaml

    values = {p.name: p.default for p in parameters()}
    return yaml.safe_dump({node: {"ros__parameters": values}}, sort_keys=False, default_flow_style=None)


def main(argv: list[str] | None = None) -> int:
    args = sys.argv[1:] if argv is None else argv
    if args == ["--table"]:
        print(table())
    elif args == ["--yaml"]:
        print(sample_yaml(), end="")
    else:
        print("usage: python -m atstar.ros.params --table | --yaml", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
