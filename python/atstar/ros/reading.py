"""ROS messages in, and their checks, by their fields (duck typed: rclpy and rospy messages,
``rosbags``' classes, dicts, namespaces).

- [`yaw_from_msg()`][yaw_from_msg], [`point_from_msg()`][point_from_msg], [`pose2d_from_msg()`][pose2d_from_msg]:
  the headings, positions and odometry poses that [`atstar.Follower.step()`][atstar.Follower.step] takes, from
  sensor_msgs/Imu, nav_msgs/Odometry, std_msgs/Float64, geometry_msgs/PointStamped and PoseStamped.
- [`scan_from_msg()`][scan_from_msg]: sensor_msgs/LaserScan -> [`atstar.Scan`][atstar.Scan] (REP-117);
  [`grid_from_msg()`][grid_from_msg]: nav_msgs/OccupancyGrid -> [`atstar.maps.GridMap`][atstar.maps.GridMap].
- [`people_from_msg()`][people_from_msg]: everyone a detector sees (geometry_msgs/PoseArray, similarities
  from std_msgs/Float32MultiArray) as detections.
- Checks that a node turns into a dropped, counted message rather than an exception:
  [`stamp_ns()`][stamp_ns], [`check_scan()`][check_scan], [`check_imu()`][check_imu], [`check_odometry()`][check_odometry].
- [`laser_poses_from_tf()`][laser_poses_from_tf]: mount poses from a tf2_msgs/TFMessage (``/tf_static``);
  [`state_values()`][state_values]: the key/values of a follower node's ``~/state``.
"""

from __future__ import annotations

import array
import math
from typing import Any

import numpy as np
import numpy.typing as npt

from ..follow.scan import Scan, as_scan
from ..frames import wrap
from ..maps import UNKNOWN_POLICIES, GridMap, occupancy_to_free
from .fields import (
    _MISSING,
    _field,
    _has,
    _is_rclpy,
    _number,
    _require,
    _stamp_fast,
    _yaw,
    stamp_to_msg,
    yaw_from_quaternion,
)
from .odometry import _compose

__all__ = ["MAX_POSITION_M", "check_imu", "check_odometry", "check_scan", "frame_of", "grid_from_msg",
           "laser_poses_from_tf", "people_from_msg", "point_from_msg", "pose2d_from_msg", "scan_from_msg", "stamp_ns",
           "state_values", "yaw_from_msg"]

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
    if _is_rclpy(msg):
        xy = _point_fast(msg)
        if xy is not None:
            return xy
    for path in ("point", "pose.position", "position", ""):
        p = msg if not path else _field(msg, path)
        if p is not _MISSING and _has(p, "x") and _has(p, "y"):
            where = f"{name}.{path}" if path else name
            return (_number(_field(p, "x"), f"{where}.x"), _number(_field(p, "y"), f"{where}.y"))
    raise TypeError(f"{name}: expected geometry_msgs/PointStamped, PoseStamped, Pose or Point, "
                    f"got {type(msg).__name__}")


def _point_fast(msg: Any) -> tuple[float, float] | None:
    """`point_from_msg()` of an rclpy message by attribute, when its x and y are plainly finite floats;
    else None (the generic path then reads it, or says what is wrong)."""
    p = getattr(msg, "point", None)
    if p is None:
        p = getattr(getattr(msg, "pose", None), "position", None)
        if p is None:
            p = getattr(msg, "position", None)
    x, y = getattr(p, "x", None), getattr(p, "y", None)
    if type(x) is float and type(y) is float and math.isfinite(x + y):  # a NaN or inf makes the sum one
        return (x, y)
    return None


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


# ---------------------------------------------------------------------------
# sensor_msgs/LaserScan, nav_msgs/OccupancyGrid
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


# ---------------------------------------------------------------------------
# Checks: a node drops a bad message (and counts it) instead of raising
# ---------------------------------------------------------------------------


def stamp_ns(msg: Any, name: str = "header") -> int:
    """A message's ``header.stamp`` in integer nanoseconds (``sec`` >= 0, ``nanosec`` in 0..999999999).

    Raises ValueError (TypeError for a message without a header) naming ``name``:
    a node catches it, drops the message and counts it.
    """
    if _is_rclpy(msg):
        fast = _stamp_fast(msg)
        if fast is not None:
            return fast
    stamp = _field(msg, "header.stamp")
    if stamp is _MISSING:
        raise TypeError(f"{name}: expected a message with header.stamp, got {type(msg).__name__}")
    t = stamp_to_msg(stamp)
    if t["sec"] < 0:
        raise ValueError(f"{name}.stamp: sec must be >= 0, got {t['sec']}")
    return t["sec"] * 1_000_000_000 + t["nanosec"]


def frame_of(msg: Any) -> str:
    """``header.frame_id`` without a leading "/" (ROS 1's tf prefix), "" if absent."""
    frame = getattr(getattr(msg, "header", None), "frame_id", None) if _is_rclpy(msg) else None
    if frame is None:
        frame = _field(msg, "header.frame_id")
    return frame.lstrip("/") if isinstance(frame, str) else ""


def check_scan(msg: Any, name: str = "scan") -> Scan:
    """A sensor_msgs/LaserScan's [`Scan`][Scan], after checking its header and metadata.

    NaN, +-inf and 0.0 in ``ranges`` are readings (REP-117) and pass; a NaN
    or out-of-range stamp, angle, increment or range limit is a ValueError.
    """
    return _scan_with_stamp(msg, name)[0]


def _scan_with_stamp(msg: Any, name: str = "scan") -> tuple[Scan, int]:
    """`check_scan()` and `stamp_ns()` together: an rclpy message by attribute when every check plainly
    passes (`_scan_fast()`), anything else field by field, each check naming what is wrong."""
    if _is_rclpy(msg):
        fast = _scan_fast(msg)
        if fast is not None:
            return fast
    t = stamp_ns(msg, f"{name}.header")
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
        return as_scan(msg), t
    except (TypeError, ValueError) as exc:
        raise ValueError(f"{name}: {exc}") from None


def _scan_fast(msg: Any) -> tuple[Scan, int] | None:
    """`check_scan()` and `stamp_ns()` of an rclpy LaserScan by attribute, when every check plainly passes
    (the same checks, the same Scan: float32 ranges as float64, ``range_max`` 0 as no limit); else None
    (the generic path then says what is wrong)."""
    t = _stamp_fast(msg)
    a0, inc = getattr(msg, "angle_min", None), getattr(msg, "angle_increment", None)
    low, high, ranges = getattr(msg, "range_min", None), getattr(msg, "range_max", None), getattr(msg, "ranges", None)
    if t is None or not (type(a0) is float and type(inc) is float and type(low) is float and type(high) is float
                         and type(ranges) is array.array and ranges.typecode == "f"):
        return None
    if high == 0.0:  # a driver that does not set it: no upper limit (as_scan)
        high = math.inf
    n = len(ranges)
    if not (math.isfinite(a0) and math.isfinite(inc) and inc != 0.0 and math.isfinite(low) and low >= 0.0
            and high > low and n and abs(inc) * (n - 1) <= 2 * math.pi + 1e-6):
        return None
    return Scan.checked(np.frombuffer(ranges, dtype=np.float32).astype(np.float64), a0, inc, low, high), t


def check_imu(msg: Any, name: str = "imu") -> float:
    """The yaw of a sensor_msgs/Imu, after checking its header and orientation.

    An IMU that does not give an orientation (``orientation_covariance[0] ==
    -1``, as sensor_msgs/Imu says) or gives the zero quaternion is a ValueError.
    """
    if _is_rclpy(msg) and _stamp_fast(msg) is not None:
        cov = getattr(msg, "orientation_covariance", None)
        if cov is not None and len(cov) and float(cov[0]) != -1.0:
            yaw = _unit_yaw_fast(getattr(msg, "orientation", None))
            if yaw is not None:
                return yaw
    stamp_ns(msg, f"{name}.header")
    cov = _field(msg, "orientation_covariance")
    if cov is not _MISSING and len(cov) and float(cov[0]) == -1.0:
        raise ValueError(f"{name}: orientation_covariance[0] is -1: this IMU gives no orientation")
    q = _field(msg, "orientation")
    if q is _MISSING:
        raise TypeError(f"{name}: expected sensor_msgs/Imu (orientation), got {type(msg).__name__}")
    _check_quaternion(q, f"{name}.orientation")
    return yaw_from_quaternion(q, f"{name}.orientation")


def _unit_yaw_fast(q: Any) -> float | None:
    """The yaw of an rclpy Quaternion that `_check_quaternion()` plainly passes (finite floats, norm
    in (0.5, 1.5), summed in its order), else None."""
    x, y, z, w = (getattr(q, "x", None), getattr(q, "y", None), getattr(q, "z", None), getattr(q, "w", None))
    if not (type(x) is float and type(y) is float and type(z) is float and type(w) is float
            and math.isfinite(x + y + z + w)):
        return None
    norm = math.sqrt(x * x + y * y + z * z + w * w)
    return _yaw(x, y, z, w) if 0.5 < norm < 1.5 else None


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
    return _odometry_with_stamp(msg, name)[0]


def _odometry_with_stamp(msg: Any, name: str = "odom") -> tuple[tuple[float, float, float], int]:
    """`check_odometry()` and `stamp_ns()` together: an rclpy message by attribute when every check
    plainly passes (`_odometry_fast()`), anything else field by field, each check naming what is wrong."""
    if _is_rclpy(msg):
        fast = _odometry_fast(msg)
        if fast is not None:
            return fast
    t = stamp_ns(msg, f"{name}.header")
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
    return pose, t


def _odometry_fast(msg: Any) -> tuple[tuple[float, float, float], int] | None:
    """`check_odometry()` and `stamp_ns()` of an rclpy Odometry by attribute, when every check plainly
    passes; else None (the generic path then says what is wrong)."""
    t = _stamp_fast(msg)
    pose = getattr(getattr(msg, "pose", None), "pose", None)
    twist = getattr(getattr(msg, "twist", None), "twist", None)
    position, linear, angular = (getattr(pose, "position", None), getattr(twist, "linear", None),
                                 getattr(twist, "angular", None))
    if t is None or position is None or linear is None or angular is None:
        return None
    yaw = _unit_yaw_fast(getattr(pose, "orientation", None))
    x, y = getattr(position, "x", None), getattr(position, "y", None)
    rates = (getattr(linear, "x", None), getattr(linear, "y", None), getattr(linear, "z", None),
             getattr(angular, "x", None), getattr(angular, "y", None), getattr(angular, "z", None))
    if yaw is None or not (type(x) is float and type(y) is float and all(type(v) is float for v in rates)
                           and math.isfinite(x + y + sum(rates))  # type: ignore[arg-type]
                           and abs(x) <= MAX_POSITION_M and abs(y) <= MAX_POSITION_M):
        return None
    return (x, y, yaw), t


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
# Mount poses from /tf_static, a node's state read back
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


def state_values(msg: Any) -> dict[str, str]:
    """The key/values of a DiagnosticArray's first status (the ``~/state`` a follower node publishes)."""
    status = _field(msg, "status")
    if status is _MISSING or not len(status):
        return {}
    return {str(_field(kv, "key")): str(_field(kv, "value")) for kv in _field(status[0], "values")}
