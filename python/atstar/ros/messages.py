"""ROS messages in and out, without a ROS installation.

Everything here works on anything shaped like the messages (duck typing):
ROS 2 (rclpy) and ROS 1 (rospy) message objects, the message classes of the
``rosbags`` package, dicts and simple namespaces. Messages going out are
plain dicts with the fields of the ROS message, nested as in the message
(``{"linear": {"x": ...}, ...}``), which a ROS node copies into its message
type and ``atstar replay`` writes into bags.

- [`scan_from_msg()`][scan_from_msg]: sensor_msgs/LaserScan -> [`atstar.Scan`][atstar.Scan] (REP-117).
- [`grid_from_msg()`][grid_from_msg] / [`grid_to_msg()`][grid_to_msg]: nav_msgs/OccupancyGrid <->
  [`atstar.maps.GridMap`][atstar.maps.GridMap]. The message's ``data`` is row-major with row 0
  at the origin (the bottom of the map); a GridMap's row 0 is the image's top
  row, so the rows are flipped both ways.
- [`path_to_msg()`][path_to_msg]: a plan or cells -> nav_msgs/Path; [`twist_to_msg()`][twist_to_msg]:
  a command -> geometry_msgs/Twist.
- [`yaw_from_msg()`][yaw_from_msg], [`point_from_msg()`][point_from_msg], [`pose2d_from_msg()`][pose2d_from_msg],
  [`relative_pose()`][relative_pose]: the headings, positions and odometry that
  [`atstar.Follower.step()`][atstar.Follower.step] takes, from sensor_msgs/Imu, nav_msgs/Odometry,
  std_msgs/Float64, geometry_msgs/PointStamped and PoseStamped.
- [`people_from_msg()`][people_from_msg]: everyone a detector sees (geometry_msgs/PoseArray,
  similarities from std_msgs/Float32MultiArray) as detections.
- Checks that drop a bad message rather than raise into a node:
  [`stamp_ns()`][stamp_ns], [`check_scan()`][check_scan], [`check_imu()`][check_imu], [`check_odometry()`][check_odometry].
- Messages out for a node and a bag: [`scan_to_msg()`][scan_to_msg], [`imu_to_msg()`][imu_to_msg],
  [`odometry_to_msg()`][odometry_to_msg], [`point_to_msg()`][point_to_msg], [`twist_stamped_to_msg()`][twist_stamped_to_msg],
  [`window_to_msg()`][window_to_msg], [`markers_to_msg()`][markers_to_msg], [`state_to_msg()`][state_to_msg] (and
  [`state_values()`][state_values] back), [`clock_to_msg()`][clock_to_msg].
- [`laser_poses_from_tf()`][laser_poses_from_tf]: mount poses from a tf2_msgs/TFMessage (``/tf_static``);
  [`OdometryBuffer`][OdometryBuffer]: odometry poses interpolated to a stamp.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

import numpy as np
import numpy.typing as npt

from ..follow.scan import Scan, as_scan
from ..frames import Window, wrap
from ..maps import UNKNOWN_POLICIES, GridMap, occupancy_to_free

__all__ = [
    "MAX_POSITION_M",
    "OdometryBuffer",
    "carry_point",
    "check_imu",
    "check_odometry",
    "check_scan",
    "clock_to_msg",
    "float32",
    "grid_from_msg",
    "imu_to_msg",
    "laser_poses_from_tf",
    "markers_to_msg",
    "odometry_to_msg",
    "people_from_msg",
    "people_to_msg",
    "point_to_msg",
    "scan_to_msg",
    "stamp_ns",
    "state_to_msg",
    "state_values",
    "twist_stamped_to_msg",
    "window_to_msg",
    "grid_to_msg",
    "path_to_msg",
    "point_from_msg",
    "pose2d_from_msg",
    "quaternion_from_yaw",
    "relative_pose",
    "scan_from_msg",
    "stamp_to_msg",
    "twist_to_msg",
    "yaw_from_msg",
    "yaw_from_quaternion",
]

_MISSING = object()


def _field(msg: Any, path: str) -> Any:
    """``msg.a.b`` (or ``msg["a"]["b"]``) for ``path = "a.b"``; ``_MISSING`` where a part is absent."""
    value = msg
    for key in path.split("."):
        if isinstance(value, Mapping):
            value = value.get(key, _MISSING)
        else:
            value = getattr(value, key, _MISSING)
        if value is _MISSING:
            return _MISSING
    return value


def _has(msg: Any, path: str) -> bool:
    return _field(msg, path) is not _MISSING


def _number(value: Any, name: str) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)):
        raise TypeError(f"{name}: expected a number, got {value!r}")
    v = float(value)
    if not math.isfinite(v):
        raise ValueError(f"{name}: expected a finite number, got {v!r}")
    return v


def _require(msg: Any, paths: tuple[str, ...], what: str, name: str) -> list[Any]:
    values = [_field(msg, p) for p in paths]
    missing = [p for p, v in zip(paths, values) if v is _MISSING]
    if missing:
        raise TypeError(f"{name}: expected the fields of {what}, missing {', '.join(missing)} "
                        f"(got {type(msg).__name__})")
    return values


# ---------------------------------------------------------------------------
# Angles and poses
# ---------------------------------------------------------------------------


def yaw_from_quaternion(q: Any, name: str = "orientation") -> float:
    """The yaw (radians, (-pi, pi]) of a geometry_msgs/Quaternion (``x, y, z, w``).

    ``atan2(2 (w z + x y), w² + x² - y² - z²)``, which does not need a unit
    quaternion; for a planar one (x = y = 0) it is ``2 atan2(z, w)``. The
    all-zero quaternion (ROS 1's default) gives 0.
    """
    x, y, z, w = (_number(v, f"{name}.{k}") for k, v in zip("xyzw", _require(q, ("x", "y", "z", "w"),
                                                                              "geometry_msgs/Quaternion", name)))
    yaw = math.atan2(2.0 * (w * z + x * y), w * w + x * x - y * y - z * z)
    return math.pi if yaw == -math.pi else yaw


def quaternion_from_yaw(yaw: float) -> dict[str, float]:
    """A geometry_msgs/Quaternion (dict) of a rotation by ``yaw`` radians about z."""
    half = 0.5 * _number(yaw, "yaw")
    return {"x": 0.0, "y": 0.0, "z": math.sin(half), "w": math.cos(half)}


def yaw_from_msg(msg: Any, name: str = "heading") -> float:
    """A heading (radians) from sensor_msgs/Imu (``orientation``), nav_msgs/Odometry
    (``pose.pose.orientation``), geometry_msgs/PoseStamped or Pose, std_msgs/Float64
    (``data``, radians) or a plain number."""
    if isinstance(msg, (int, float, np.integer, np.floating)) and not isinstance(msg, bool):
        return _number(msg, name)
    for path in ("orientation", "pose.pose.orientation", "pose.orientation"):
        q = _field(msg, path)
        if q is not _MISSING:
            return yaw_from_quaternion(q, f"{name}.{path}")
    data = _field(msg, "data")
    if data is not _MISSING:
        return _number(data, f"{name}.data")
    raise TypeError(f"{name}: expected sensor_msgs/Imu, nav_msgs/Odometry, geometry_msgs/PoseStamped, "
                    f"std_msgs/Float64 or a number, got {type(msg).__name__}")


def point_from_msg(msg: Any, name: str = "target") -> tuple[float, float]:
    """(x, y) metres from geometry_msgs/PointStamped (``point``), PoseStamped
    (``pose.position``), Pose (``position``) or Point (``x``, ``y``)."""
    for path in ("point", "pose.position", "position", ""):
        p = msg if not path else _field(msg, path)
        if p is not _MISSING and _has(p, "x") and _has(p, "y"):
            where = f"{name}.{path}" if path else name
            return (_number(_field(p, "x"), f"{where}.x"), _number(_field(p, "y"), f"{where}.y"))
    raise TypeError(f"{name}: expected geometry_msgs/PointStamped, PoseStamped, Pose or Point, "
                    f"got {type(msg).__name__}")


def pose2d_from_msg(msg: Any, name: str = "odometry") -> tuple[float, float, float]:
    """(x, y, yaw) of nav_msgs/Odometry (``pose.pose``), geometry_msgs/PoseStamped
    (``pose``) or Pose."""
    for path in ("pose.pose", "pose", ""):
        p = msg if not path else _field(msg, path)
        if p is not _MISSING and _has(p, "position") and _has(p, "orientation"):
            where = f"{name}.{path}" if path else name
            x, y = point_from_msg(p, where)
            return (x, y, yaw_from_quaternion(_field(p, "orientation"), f"{where}.orientation"))
    raise TypeError(f"{name}: expected nav_msgs/Odometry, geometry_msgs/PoseStamped or Pose, "
                    f"got {type(msg).__name__}")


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


def stamp_to_msg(stamp: Any = 0.0) -> dict[str, int]:
    """A builtin_interfaces/Time (dict ``sec``, ``nanosec``) from seconds (a
    number) or from anything with ``sec`` and ``nanosec`` (a message's
    ``header.stamp``; ROS 1's ``secs`` / ``nsecs`` too)."""
    if stamp is None:
        return {"sec": 0, "nanosec": 0}
    for sec_key, ns_key in (("sec", "nanosec"), ("secs", "nsecs")):
        if _has(stamp, sec_key) and _has(stamp, ns_key):
            sec, ns = _field(stamp, sec_key), _field(stamp, ns_key)
            if not all(isinstance(v, (int, np.integer)) and not isinstance(v, bool) for v in (sec, ns)):
                raise TypeError(f"stamp: expected integer {sec_key} and {ns_key}, got {sec!r} and {ns!r}")
            if not 0 <= int(ns) < 1_000_000_000:
                raise ValueError(f"stamp: {ns_key} must be in 0..999999999, got {ns}")
            return {"sec": int(sec), "nanosec": int(ns)}
    seconds = _number(stamp, "stamp")
    total = int(round(seconds * 1e9))
    sec, ns = divmod(total, 1_000_000_000)
    return {"sec": sec, "nanosec": ns}


def _header(frame_id: str, stamp: Any) -> dict[str, Any]:
    if not isinstance(frame_id, str):
        raise TypeError(f"frame_id: expected a string, got {frame_id!r}")
    return {"stamp": stamp_to_msg(stamp), "frame_id": frame_id}


# ---------------------------------------------------------------------------
# sensor_msgs/LaserScan
# ---------------------------------------------------------------------------


def scan_from_msg(msg: Any) -> Scan:
    """A [`atstar.Scan`][atstar.Scan] from a sensor_msgs/LaserScan (REP-117).

    ``angle_min``, ``angle_increment``, ``range_min``, ``range_max`` and
    ``ranges`` are taken as they are (float32 ranges become float64 exactly):
    ``+inf`` no return, ``-inf`` too close, NaN and values outside
    ``[range_min, range_max]`` invalid. ``range_max`` 0 (a driver that does
    not set it) counts as no upper limit. [`atstar.Follower.step()`][atstar.Follower.step] takes
    the message itself as well.
    """
    return as_scan(msg)


# ---------------------------------------------------------------------------
# nav_msgs/OccupancyGrid
# ---------------------------------------------------------------------------

_GRID_FIELDS = ("info.width", "info.height", "info.resolution", "info.origin.position.x", "info.origin.position.y",
                "info.origin.orientation", "data")


def grid_from_msg(msg: Any, *, unknown: str = "obstacle", threshold: int = 50) -> GridMap:
    """A [`GridMap`][atstar.maps.GridMap] from a nav_msgs/OccupancyGrid.

    ``data`` (``info.width`` x ``info.height`` values 0..100, -1 unknown,
    row-major from the origin up) becomes ``occupancy`` with row 0 at the top;
    ``origin`` is ``info.origin``'s (x, y, yaw), the pose of the corner of
    cell (0, 0), as in a map_server YAML file. A cell is walkable when its
    value is below ``threshold``; unknown cells follow ``unknown``
    ("obstacle" or "free"), as [`atstar.maps.occupancy_to_free()`][atstar.maps.occupancy_to_free] says.
    """
    if unknown not in UNKNOWN_POLICIES:
        raise ValueError(f"unknown: expected one of {UNKNOWN_POLICIES}, got {unknown!r}")
    width, height, resolution, x, y, orientation, data = _require(msg, _GRID_FIELDS, "nav_msgs/OccupancyGrid", "msg")
    for key, v in (("info.width", width), ("info.height", height)):
        if isinstance(v, bool) or not isinstance(v, (int, np.integer)) or v <= 0:
            raise ValueError(f"msg.{key}: expected a cell count > 0, got {v!r}")
    res = _number(resolution, "msg.info.resolution")
    if res <= 0:
        raise ValueError(f"msg.info.resolution: expected metres per cell > 0, got {res!r}")
    origin = (_number(x, "msg.info.origin.position.x"), _number(y, "msg.info.origin.position.y"),
              yaw_from_quaternion(orientation, "msg.info.origin.orientation"))
    if isinstance(data, (bytes, bytearray, memoryview)):
        values = np.frombuffer(bytes(data), dtype=np.int8)
    else:
        try:
            values = np.asarray(data)
        except (TypeError, ValueError):
            raise TypeError(f"msg.data: expected a sequence of int8 values, got {type(data).__name__}") from None
    if values.ndim != 1 or (values.size and values.dtype.kind not in "iu"):
        raise TypeError(f"msg.data: expected a flat sequence of integers (0..100, -1 unknown), got "
                        f"{values.dtype} of shape {values.shape}")
    w, h = int(width), int(height)
    if values.size != w * h:
        raise ValueError(f"msg.data: holds {values.size} values, info.width x info.height = {w} x {h} = {w * h}")
    bad = (values < -1) | (values > 100)
    if bad.any():
        i = int(np.argmax(bad))
        raise ValueError(f"msg.data: value {values[i]} at index {i} is not in 0..100 or -1")
    occupancy: npt.NDArray[np.int8] = np.ascontiguousarray(values.astype(np.int8).reshape(h, w)[::-1])
    free = occupancy_to_free(occupancy, unknown=unknown, threshold=threshold)
    return GridMap(free=free, resolution=res, origin=origin, occupancy=occupancy)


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


def twist_to_msg(command: Any) -> dict[str, dict[str, float]]:
    """A geometry_msgs/Twist (dict) of a command: an [`atstar.Command`][atstar.Command]
    (anything with ``v`` and ``omega``) or a ``(v, omega)`` pair; ``linear.x``
    = v (m/s), ``angular.z`` = omega (rad/s), the rest 0."""
    if hasattr(command, "v") and hasattr(command, "omega"):
        v, omega = command.v, command.omega
    else:
        try:
            v, omega = command
        except (TypeError, ValueError):
            raise TypeError(f"command: expected an atstar.Command or (v, omega), got {command!r}") from None
    return {"linear": {"x": _number(v, "command.v"), "y": 0.0, "z": 0.0},
            "angular": {"x": 0.0, "y": 0.0, "z": _number(omega, "command.omega")}}


# ---------------------------------------------------------------------------
# Checks: a node drops a bad message (and counts it) instead of raising
# ---------------------------------------------------------------------------


def stamp_ns(msg: Any, name: str = "header") -> int:
    """A message's ``header.stamp`` in integer nanoseconds (``sec`` >= 0, ``nanosec`` in 0..999999999).

    Raises ValueError (TypeError for a message without a header) naming ``name``:
    a node catches it, drops the message and counts it.
    """
    stamp = _field(msg, "header.stamp")
    if stamp is _MISSING:
        raise TypeError(f"{name}: expected a message with header.stamp, got {type(msg).__name__}")
    t = stamp_to_msg(stamp)
    if t["sec"] < 0:
        raise ValueError(f"{name}.stamp: sec must be >= 0, got {t['sec']}")
    return t["sec"] * 1_000_000_000 + t["nanosec"]


def frame_of(msg: Any) -> str:
    """``header.frame_id`` without a leading "/" (ROS 1's tf prefix), "" if absent."""
    frame = _field(msg, "header.frame_id")
    return frame.lstrip("/") if isinstance(frame, str) else ""


def check_scan(msg: Any, name: str = "scan") -> Scan:
    """A sensor_msgs/LaserScan's [`Scan`][Scan], after checking its header and metadata.

    NaN, +-inf and 0.0 in ``ranges`` are readings (REP-117) and pass; a NaN
    or out-of-range stamp, angle, increment or range limit is a ValueError.
    """
    stamp_ns(msg, f"{name}.header")
    for key in ("angle_min", "angle_increment", "range_min"):
        _number(_field(msg, key), f"{name}.{key}")
    range_max = _field(msg, "range_max")
    if range_max is not _MISSING and not (isinstance(range_max, (int, float, np.floating, np.integer))
                                          and not math.isnan(float(range_max))):
        raise ValueError(f"{name}.range_max: expected a number, got {range_max!r}")
    increment = float(_field(msg, "angle_increment"))
    n = len(_field(msg, "ranges"))
    if n and abs(increment) * (n - 1) > 2 * math.pi + 1e-6:
        raise ValueError(f"{name}: {n} beams of {increment!r} rad span more than a full turn")
    try:
        return as_scan(msg)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"{name}: {exc}") from None


def check_imu(msg: Any, name: str = "imu") -> float:
    """The yaw of a sensor_msgs/Imu, after checking its header and orientation.

    An IMU that does not give an orientation (``orientation_covariance[0] ==
    -1``, as sensor_msgs/Imu says) or gives the zero quaternion is a ValueError.
    """
    stamp_ns(msg, f"{name}.header")
    cov = _field(msg, "orientation_covariance")
    if cov is not _MISSING and len(cov) and float(cov[0]) == -1.0:
        raise ValueError(f"{name}: orientation_covariance[0] is -1: this IMU gives no orientation")
    q = _field(msg, "orientation")
    if q is _MISSING:
        raise TypeError(f"{name}: expected sensor_msgs/Imu (orientation), got {type(msg).__name__}")
    _check_quaternion(q, f"{name}.orientation")
    return yaw_from_quaternion(q, f"{name}.orientation")


def _check_quaternion(q: Any, name: str) -> None:
    values = [_number(v, f"{name}.{k}") for k, v in zip("xyzw", _require(q, ("x", "y", "z", "w"),
                                                                         "geometry_msgs/Quaternion", name))]
    norm = math.sqrt(sum(v * v for v in values))
    if not 0.5 < norm < 1.5:
        raise ValueError(f"{name}: expected a unit quaternion, got norm {norm:.6g}")


#: An odometry position farther than this from its frame's origin (m) is refused: UTM coordinates
#: (~1e7 m) are well inside, and the difference of two poses within it cannot overflow.
MAX_POSITION_M = 1e9


def check_odometry(msg: Any, name: str = "odom") -> tuple[float, float, float]:
    """(x, y, yaw) of a nav_msgs/Odometry, after checking its header, pose and twist (finite) and
    its position (within `MAX_POSITION_M` of the origin: two finite poses whose difference
    overflows, x = 1e308 then -1e308, would make a step fail)."""
    stamp_ns(msg, f"{name}.header")
    q = _field(msg, "pose.pose.orientation")
    if q is _MISSING:
        raise TypeError(f"{name}: expected nav_msgs/Odometry (pose.pose), got {type(msg).__name__}")
    _check_quaternion(q, f"{name}.pose.pose.orientation")
    pose = pose2d_from_msg(msg, name)
    for k, v in zip("xy", pose[:2]):
        if abs(v) > MAX_POSITION_M:
            raise ValueError(f"{name}.pose.pose.position.{k}: {v!r} m is farther than {MAX_POSITION_M:g} m from "
                             "the odometry frame's origin")
    twist = _field(msg, "twist.twist")
    if twist is not _MISSING:
        for part in ("linear", "angular"):
            for k in "xyz":
                v = _field(twist, f"{part}.{k}")
                if v is not _MISSING:
                    _number(v, f"{name}.twist.twist.{part}.{k}")
    return pose


# ---------------------------------------------------------------------------
# Poses in time: odometry interpolated to a stamp, a point carried by it
# ---------------------------------------------------------------------------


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
        import bisect

        i = bisect.bisect_right(self._t, t_ns)
        t0, t1 = self._t[i - 1], self._t[i]
        p0, p1 = self._pose[i - 1], self._pose[i]
        if t_ns == t0:
            return p0
        f = (t_ns - t0) / (t1 - t0)
        return (p0[0] + f * (p1[0] - p0[0]), p0[1] + f * (p1[1] - p0[1]), float(wrap(p0[2] + f * wrap(p1[2] - p0[2]))))


# ---------------------------------------------------------------------------
# Detections: geometry_msgs/PoseArray (+ std_msgs/Float32MultiArray similarities)
# ---------------------------------------------------------------------------


def people_from_msg(poses: Any, similarities: Any = None, name: str = "people"
                    ) -> list[tuple[float, float] | tuple[float, float, float]]:
    """Everyone a detector sees, as the follower's ``detections``.

    ``poses``: geometry_msgs/PoseArray (its ``poses``' positions, in the frame
    of its header); ``similarities``: std_msgs/Float32MultiArray (``data``,
    one appearance similarity in [0, 1] per pose, in the same order) or None.
    Returns ``(x, y)`` per person, ``(x, y, similarity)`` with similarities.
    A non-finite position, a similarity outside [0, 1] or NaN, or a count that
    differs from the poses' is a ValueError naming it.
    """
    items = _field(poses, "poses")
    if items is _MISSING:
        raise TypeError(f"{name}: expected geometry_msgs/PoseArray (poses), got {type(poses).__name__}")
    xy = [point_from_msg(p, f"{name}.poses[{i}]") for i, p in enumerate(items)]
    if similarities is None:
        return list(xy)
    data = similarities if isinstance(similarities, (list, tuple, np.ndarray)) else _field(similarities, "data")
    if data is _MISSING:
        raise TypeError(f"{name}: similarities: expected std_msgs/Float32MultiArray (data), got "
                        f"{type(similarities).__name__}")
    values = [float(v) for v in data]
    if len(values) != len(xy):
        raise ValueError(f"{name}: {len(values)} similarities for {len(xy)} poses")
    for i, v in enumerate(values):
        if not 0.0 <= v <= 1.0:
            raise ValueError(f"{name}: similarities[{i}] = {v!r} is not in [0, 1]")
    return [(x, y, s) for (x, y), s in zip(xy, values)]


# ---------------------------------------------------------------------------
# Mount poses from /tf_static
# ---------------------------------------------------------------------------


def laser_poses_from_tf(messages: Any, base_frame: str, frames: list[str]) -> dict[str, tuple[float, float, float]]:
    """The planar pose (x, y, yaw) in ``base_frame`` of each of ``frames`` found in tf2_msgs/TFMessage(s).

    ``messages``: one TFMessage or a list of them (``transforms``: each a
    geometry_msgs/TransformStamped, parent ``header.frame_id``, child
    ``child_frame_id``). Chains (base -> mount -> laser) are composed in the
    plane (z, roll and pitch left out). Frames not reachable from
    ``base_frame`` are left out of the result.
    """
    batches = messages if isinstance(messages, (list, tuple)) else [messages]
    parent: dict[str, tuple[str, tuple[float, float, float]]] = {}
    for msg in batches:
        for i, tf in enumerate(_field(msg, "transforms") if _has(msg, "transforms") else []):
            where = f"tf_static.transforms[{i}]"
            child = _field(tf, "child_frame_id")
            if not isinstance(child, str):
                raise TypeError(f"{where}: expected geometry_msgs/TransformStamped, got {type(tf).__name__}")
            x = _number(_field(tf, "transform.translation.x"), f"{where}.transform.translation.x")
            y = _number(_field(tf, "transform.translation.y"), f"{where}.transform.translation.y")
            yaw = yaw_from_quaternion(_field(tf, "transform.rotation"), f"{where}.transform.rotation")
            parent[child.lstrip("/")] = (frame_of(tf), (x, y, yaw))
    found: dict[str, tuple[float, float, float]] = {}
    base = base_frame.lstrip("/")
    for frame in frames:
        chain, at, seen = [], frame.lstrip("/"), set()
        while at != base and at in parent and at not in seen:
            seen.add(at)
            up, pose = parent[at]
            chain.append(pose)
            at = up
        if at != base:
            continue
        pose = (0.0, 0.0, 0.0)
        for step in reversed(chain):
            px, py = _compose(pose, step[:2])
            pose = (px, py, float(wrap(pose[2] + step[2])))
        found[frame] = pose
    return found


# ---------------------------------------------------------------------------
# Messages out: sensors (a simulator's, a bag's), commands, what a node shows
# ---------------------------------------------------------------------------


def float32(value: float) -> float:
    """``value`` rounded to float32, as a float32 message field holds it."""
    return float(np.float32(value))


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


def state_values(msg: Any) -> dict[str, str]:
    """The key/values of a DiagnosticArray's first status (the ``~/state`` a follower node publishes)."""
    status = _field(msg, "status")
    if status is _MISSING or not len(status):
        return {}
    return {str(_field(kv, "key")): str(_field(kv, "value")) for kv in _field(status[0], "values")}
