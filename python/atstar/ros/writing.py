"""ROS messages out, as plain dicts with the fields of the ROS message, nested as in the message
(``{"linear": {"x": ...}, ...}``), which a node copies into its message type
(``atstar.ros.rosmsg.to_ros``) and a replay writes into bags.

- Sensors (a simulator's, a bag's): [`scan_to_msg()`][scan_to_msg], [`imu_to_msg()`][imu_to_msg],
  [`odometry_to_msg()`][odometry_to_msg], [`point_to_msg()`][point_to_msg], [`people_to_msg()`][people_to_msg],
  [`clock_to_msg()`][clock_to_msg].
- Commands and plans: [`twist_to_msg()`][twist_to_msg], [`twist_stamped_to_msg()`][twist_stamped_to_msg],
  [`path_to_msg()`][path_to_msg]; maps: [`grid_to_msg()`][grid_to_msg].
- What a follower node shows: [`window_to_msg()`][window_to_msg], [`markers_to_msg()`][markers_to_msg] and
  its diagnostics, [`state_to_msg()`][state_to_msg] (levels `OK`, `WARN`, `ERROR`, `STALE`).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import numpy.typing as npt

from ..follow.scan import as_scan
from ..frames import Window
from ..maps import GridMap
from .fields import _header, _number, float32, quaternion_from_yaw, stamp_to_msg

__all__ = ["ERROR", "OK", "STALE", "WARN", "clock_to_msg", "grid_to_msg", "imu_to_msg", "markers_to_msg",
           "odometry_to_msg", "path_to_msg", "people_to_msg", "point_to_msg", "scan_to_msg", "state_to_msg",
           "twist_stamped_to_msg", "twist_to_msg", "window_to_msg"]

def grid_to_msg(grid: GridMap, *, frame_id: str = "map", stamp: Any = 0.0) -> dict[str, Any]:
    """A nav_msgs/OccupancyGrid (dict) of a [`GridMap`][atstar.maps.GridMap].

    ``data`` is a flat list of ints, row-major from the origin up (the
    GridMap's rows flipped); a GridMap without ``occupancy`` is written as 0
    (walkable) and 100 (blocked) from its ``free`` mask. [`grid_from_msg()`][grid_from_msg]
    gives the grid back: free mask, occupancy (-1 kept), resolution and
    origin position exactly, the origin's yaw through its quaternion (to
    rounding, ~1e-16 rad).
    """
    if not isinstance(grid, GridMap):
        raise TypeError(f"grid: expected an atstar.maps.GridMap, got {type(grid).__name__}")
    free = np.asarray(grid.free, dtype=bool)
    if free.ndim != 2 or free.size == 0:
        raise ValueError(f"grid.free: expected a non-empty 2-D grid, got shape {free.shape}")
    if grid.occupancy is None:
        occupancy = np.where(free, 0, 100).astype(np.int8)
    else:
        occupancy = np.asarray(grid.occupancy)
        if occupancy.shape != free.shape:
            raise ValueError(f"grid.occupancy: shape {occupancy.shape} differs from grid.free's {free.shape}")
    height, width = free.shape
    ox, oy, oyaw = (_number(v, "grid.origin") for v in grid.origin)
    header = _header(frame_id, stamp)
    return {
        "header": header,
        "info": {
            "map_load_time": dict(header["stamp"]),
            "resolution": _number(grid.resolution, "grid.resolution"),
            "width": int(width),
            "height": int(height),
            "origin": {"position": {"x": ox, "y": oy, "z": 0.0}, "orientation": quaternion_from_yaw(oyaw)},
        },
        "data": occupancy[::-1].astype(np.int8).ravel().tolist(),
    }


# ---------------------------------------------------------------------------
# nav_msgs/Path, geometry_msgs/Twist
# ---------------------------------------------------------------------------


def _path_points(path: Any) -> npt.NDArray[np.float64]:
    if path is None:
        return np.zeros((0, 2))
    if hasattr(path, "branch") and hasattr(path, "smoothed"):  # a Plan: the path the robot follows
        points = path.smoothed if path.smoothed is not None else path.path
        return np.zeros((0, 2)) if points is None else np.asarray(points, dtype=float)
    try:
        p = np.asarray(path, dtype=float)
    except (TypeError, ValueError):
        raise TypeError(f"path: expected a Plan or (k, 2) (row, col) cells, got {type(path).__name__}") from None
    if p.size == 0:
        return np.zeros((0, 2))
    if p.ndim != 2 or p.shape[1] != 2:
        raise ValueError(f"path: expected (k, 2) (row, col) cells, got shape {p.shape}")
    if not np.isfinite(p).all():
        raise ValueError("path: cells must be finite numbers")
    return p


def path_to_msg(path: Any, frame: GridMap | Window, frame_id: str = "base_link", stamp: Any = 0.0) -> dict[str, Any]:
    """A nav_msgs/Path (dict) of a plan or of cells.

    ``path``: a [`atstar.Plan`][atstar.Plan] (its smoothed path, the one the robot
    follows, else its grid path; none: no poses) or ``(k, 2)`` (row, col)
    cells (fractions allowed). ``frame`` places the cells: a
    [`GridMap`][atstar.maps.GridMap] (world metres of the map's frame) or a
    rolling [`atstar.frames.Window`][atstar.frames.Window] (metres in the robot frame, x
    forward, y left). Each pose faces the next point (the last one the
    direction it arrived from). ``stamp``: seconds or a ROS time (see
    [`stamp_to_msg()`][stamp_to_msg]).
    """
    points = _path_points(path)
    if isinstance(frame, GridMap):
        xy = frame.cell_to_world(points) if len(points) else np.zeros((0, 2))
    elif isinstance(frame, Window):
        xy = frame.to_xy(points) if len(points) else np.zeros((0, 2))
    else:
        raise TypeError(f"frame: expected an atstar.maps.GridMap or an atstar.frames.Window, got "
                        f"{type(frame).__name__}")
    header = _header(frame_id, stamp)
    poses = []
    yaw = 0.0
    for i in range(len(xy)):
        if i + 1 < len(xy):
            dx, dy = xy[i + 1] - xy[i]
            if dx or dy:
                yaw = math.atan2(float(dy), float(dx))
        poses.append({"header": {"stamp": dict(header["stamp"]), "frame_id": frame_id},
                      "pose": {"position": {"x": float(xy[i, 0]), "y": float(xy[i, 1]), "z": 0.0},
                               "orientation": quaternion_from_yaw(yaw)}})
    return {"header": header, "poses": poses}


def _command_pair(command: Any) -> tuple[Any, Any]:
    """(v, omega) of an [`atstar.Command`][atstar.Command] (anything with ``v`` and ``omega``) or a
    pair, unchecked; anything else is one TypeError naming ``command``."""
    if hasattr(command, "v") and hasattr(command, "omega"):
        return command.v, command.omega
    try:
        v, omega = command
    except (TypeError, ValueError):
        raise TypeError(f"command: expected an atstar.Command or (v, omega), got {command!r}") from None
    return v, omega


def twist_to_msg(command: Any) -> dict[str, dict[str, float]]:
    """A geometry_msgs/Twist (dict) of a command: an [`atstar.Command`][atstar.Command]
    (anything with ``v`` and ``omega``) or a ``(v, omega)`` pair; ``linear.x``
    = v (m/s), ``angular.z`` = omega (rad/s), the rest 0."""
    v, omega = _command_pair(command)
    return {"linear": {"x": _number(v, "command.v"), "y": 0.0, "z": 0.0},
            "angular": {"x": 0.0, "y": 0.0, "z": _number(omega, "command.omega")}}


# ---------------------------------------------------------------------------
# Sensors (a simulator's, a bag's), commands, what a node shows
# ---------------------------------------------------------------------------


def scan_to_msg(scan: Any, frame_id: str, stamp: Any, scan_time: float = 0.1) -> dict[str, Any]:
    """A sensor_msgs/LaserScan (dict) of a [`atstar.Scan`][atstar.Scan]: float32 ranges and limits, as the
    message holds them (``ranges`` a float32 array; ``range_max`` inf kept)."""
    sc = as_scan(scan)
    n = len(sc.ranges)
    return {"header": _header(frame_id, stamp), "angle_min": float32(sc.angle_min),
            "angle_max": float32(sc.angle_min + sc.angle_increment * (n - 1)),
            "angle_increment": float32(sc.angle_increment), "time_increment": 0.0,
            "scan_time": float32(scan_time), "range_min": float32(sc.range_min), "range_max": float32(sc.range_max),
            "ranges": np.asarray(sc.ranges, dtype=np.float32), "intensities": np.zeros(0, dtype=np.float32)}


def imu_to_msg(yaw: float, frame_id: str, stamp: Any) -> dict[str, Any]:
    """A sensor_msgs/Imu (dict) that gives an orientation only (the rates' covariances -1: not given)."""
    no = np.zeros(9)
    no[0] = -1.0
    zero = {"x": 0.0, "y": 0.0, "z": 0.0}
    return {"header": _header(frame_id, stamp), "orientation": quaternion_from_yaw(yaw),
            "orientation_covariance": np.zeros(9), "angular_velocity": dict(zero),
            "angular_velocity_covariance": no.copy(), "linear_acceleration": dict(zero),
            "linear_acceleration_covariance": no.copy()}


def odometry_to_msg(pose: tuple[float, float, float], frame_id: str, child_frame_id: str, stamp: Any,
                    twist: tuple[float, float] = (0.0, 0.0)) -> dict[str, Any]:
    """A nav_msgs/Odometry (dict): ``pose`` (x, y, yaw) in ``frame_id``, ``twist`` (v, omega) in the child frame."""
    x, y, yaw = (_number(v, "pose") for v in pose)
    v, w = (_number(t, "twist") for t in twist)
    return {"header": _header(frame_id, stamp), "child_frame_id": child_frame_id,
            "pose": {"pose": {"position": {"x": x, "y": y, "z": 0.0}, "orientation": quaternion_from_yaw(yaw)},
                     "covariance": np.zeros(36)},
            "twist": {"twist": {"linear": {"x": v, "y": 0.0, "z": 0.0}, "angular": {"x": 0.0, "y": 0.0, "z": w}},
                      "covariance": np.zeros(36)}}


def point_to_msg(xy: tuple[float, float], frame_id: str, stamp: Any) -> dict[str, Any]:
    """A geometry_msgs/PointStamped (dict)."""
    x, y = (_number(v, "point") for v in xy)
    return {"header": _header(frame_id, stamp), "point": {"x": x, "y": y, "z": 0.0}}


def people_to_msg(points: Any, frame_id: str, stamp: Any) -> dict[str, Any]:
    """A geometry_msgs/PoseArray (dict) of people's (x, y) positions, identity orientations."""
    poses = []
    for xy in points:
        x, y = (_number(v, "people") for v in xy[:2])
        poses.append({"position": {"x": x, "y": y, "z": 0.0}, "orientation": {"x": 0.0, "y": 0.0, "z": 0.0, "w": 1.0}})
    return {"header": _header(frame_id, stamp), "poses": poses}


def clock_to_msg(stamp: Any) -> dict[str, Any]:
    """A rosgraph_msgs/Clock (dict)."""
    return {"clock": stamp_to_msg(stamp)}


def twist_stamped_to_msg(command: Any, frame_id: str, stamp: Any) -> dict[str, Any]:
    """A geometry_msgs/TwistStamped (dict) of a command (see [`twist_to_msg()`][twist_to_msg])."""
    return {"header": _header(frame_id, stamp), "twist": twist_to_msg(command)}


def window_to_msg(free: Any, window: Window, frame_id: str, stamp: Any) -> dict[str, Any]:
    """The rolling window as a nav_msgs/OccupancyGrid (dict) in the base frame: 0 walkable, 100 not.

    The window's row index grows with y and its column with x, the
    message's layout (row-major from the origin up), so no flip; the origin
    is the corner of cell (0, 0): ``(-cell / 2, -(N // 2 + 1/2) cell)``.
    """
    grid = np.asarray(free, dtype=bool)
    if grid.shape != (window.cells, window.cells):
        raise ValueError(f"free: expected the window's {window.cells} x {window.cells} cells, got {grid.shape}")
    c, half = window.cell, window.cells // 2
    header = _header(frame_id, stamp)
    return {"header": header,
            "info": {"map_load_time": dict(header["stamp"]), "resolution": float32(c), "width": window.cells,
                     "height": window.cells,
                     "origin": {"position": {"x": -0.5 * c, "y": -(half + 0.5) * c, "z": 0.0},
                                "orientation": quaternion_from_yaw(0.0)}},
            "data": np.where(grid, 0, 100).astype(np.int8).ravel()}


#: visualization_msgs/Marker constants used here.
_SPHERE, _ARROW, _CYLINDER, _SPHERE_LIST, _CUBE_LIST = 2, 0, 3, 7, 6


_ADD, _DELETEALL = 0, 3


_COLOURS = {"skeleton": (0.1, 0.6, 0.1, 0.8), "candidates": (0.6, 0.2, 0.8, 0.9), "connection": (1.0, 0.5, 0.0, 1.0),
            "people": (0.2, 0.4, 1.0, 0.8), "followed": (1.0, 0.1, 0.1, 0.9), "target": (1.0, 0.1, 0.1, 0.6)}


def _marker(ns: str, mid: int, kind: int, header: dict[str, Any], *, xy: tuple[float, float] = (0.0, 0.0),
            scale: tuple[float, float, float], colour: str, points: Any = (), yaw: float = 0.0) -> dict[str, Any]:
    r, g, b, a = _COLOURS[colour]
    return {"header": dict(header), "ns": ns, "id": mid, "type": kind, "action": _ADD,
            "pose": {"position": {"x": float(xy[0]), "y": float(xy[1]), "z": 0.0}, "orientation": quaternion_from_yaw(yaw)},
            "scale": {"x": scale[0], "y": scale[1], "z": scale[2]}, "color": {"r": r, "g": g, "b": b, "a": a},
            "lifetime": {"sec": 0, "nanosec": 0}, "frame_locked": False,
            "points": [{"x": float(x), "y": float(y), "z": 0.0} for x, y in points]}


def markers_to_msg(command: Any, window: Window, frame_id: str, stamp: Any) -> dict[str, Any]:
    """A visualization_msgs/MarkerArray (dict) of one step, in the base frame.

    A DELETEALL first (the last step's markers go), then: the skeleton
    (``skeleton``, a cube per cell) and the connection candidates
    (``candidates``) when AT* thinned the window, the chosen connection point
    (``connection``), the tracked people (``people``: a sphere each and an
    arrow of its velocity; the followed one red) when the command has
    ``people`` (items with ``.id``, ``.xy``, ``.velocity``, ``.followed``), and
    the followed person's estimate (``target``).
    """
    header = _header(frame_id, stamp)
    c = window.cell
    out: list[dict[str, Any]] = [{"header": dict(header), "ns": "", "id": 0, "type": 0, "action": _DELETEALL}]
    plan = getattr(command, "plan", None)
    if plan is not None and plan.skeleton is not None:
        rows, cols = np.nonzero(plan.skeleton)
        out.append(_marker("skeleton", 0, _CUBE_LIST, header, scale=(c, c, 0.02), colour="skeleton",
                           points=window.to_xy(np.stack([rows, cols], axis=-1)) if len(rows) else ()))
    if plan is not None and len(plan.candidates):
        out.append(_marker("candidates", 0, _SPHERE_LIST, header, scale=(2 * c, 2 * c, 2 * c), colour="candidates",
                           points=window.to_xy(np.asarray(plan.candidates, dtype=float))))
    if plan is not None and plan.connection_point is not None:
        out.append(_marker("connection", 0, _SPHERE, header, xy=tuple(window.to_xy(plan.connection_point)),
                           scale=(3 * c, 3 * c, 3 * c), colour="connection"))
    for person in getattr(command, "people", None) or ():
        colour = "followed" if person.followed else "people"
        pid = int(person.id)
        x, y = person.xy
        out.append(_marker("people", pid, _SPHERE, header, xy=(x, y), scale=(0.4, 0.4, 0.4), colour=colour))
        vx, vy = person.velocity
        out.append(_marker("people_velocity", pid, _ARROW, header, scale=(0.05, 0.1, 0.1), colour=colour,
                           points=[(x, y), (x + vx, y + vy)]))
    target = getattr(command, "target", None)
    if target is not None:
        out.append(_marker("target", 0, _CYLINDER, header, xy=target, scale=(0.6, 0.6, 1.7), colour="target"))
    return {"markers": out}


#: diagnostic_msgs/DiagnosticStatus levels.
OK, WARN, ERROR, STALE = 0, 1, 2, 3


def state_to_msg(values: dict[str, Any], stamp: Any, *, name: str = "atstar_follower", level: int = OK,
                 message: str = "", hardware_id: str = "") -> dict[str, Any]:
    """A diagnostic_msgs/DiagnosticArray (dict) with one status whose key/values are ``values``.

    Floats are written with ``repr`` (they read back exactly, see
    [`state_values()`][state_values]), None as "", everything else with ``str``.
    """
    def text(v: Any) -> str:
        if v is None:
            return ""
        if isinstance(v, float):
            return repr(v)
        return str(v)

    status = {"level": level, "name": name, "message": message, "hardware_id": hardware_id,
              "values": [{"key": str(k), "value": text(v)} for k, v in values.items()]}
    return {"header": _header("", stamp), "status": [status]}
