"""The follower node's messages out, built as rclpy messages directly (for ``atstar.ros.node``).

[`atstar.ros.writing`][atstar.ros.writing] writes every message as a dict, which
``atstar.ros.rosmsg.to_ros`` copies into an rclpy message: one message object per nested field, built
through each class's ``__init__`` (a 41-pose path cost 1.6-2.3 ms a cycle at load 10, measured on
bb3a44f with ``benchmarks/ros2_node.py``). [`NodeOutputs`][NodeOutputs] fills the same messages in place: one message object per output,
kept and refilled each cycle (rclpy serializes a message when it is published, so the object is free again
when ``publish`` returns), its poses, markers, points and key/values taken from pools that grow to the
largest cycle seen. The messages are the dict writers' field for field, the same message once serialized
and read back (tests/python/test_ros_outputs.py); the dict writers stay the reference and what the bags and the
in-process link use.

Not thread-safe: one node's single executor calls it.
"""

from __future__ import annotations

import array
import math
from typing import Any

import numpy as np
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from geometry_msgs.msg import Point, PoseStamped, Twist, TwistStamped
from nav_msgs.msg import OccupancyGrid, Path
from std_msgs.msg import Header
from visualization_msgs.msg import Marker, MarkerArray

from ..frames import Window
from .fields import _number
from .writing import (
    _ADD,
    _ARROW,
    _COLOURS,
    _CUBE_LIST,
    _CYLINDER,
    _DELETEALL,
    _SPHERE,
    _SPHERE_LIST,
    _command_pair,
    _path_points,
)

__all__ = ["NodeOutputs"]


def _set_stamp(header: Any, stamp_ns: int, frame_id: str) -> None:
    header.stamp.sec, header.stamp.nanosec = divmod(stamp_ns, 1_000_000_000)
    header.frame_id = frame_id


def _finite(value: Any, name: str) -> float:
    """``value`` as a float when it is a finite number (the dict writers' ``_number``), else their error."""
    if isinstance(value, (float, int, np.floating, np.integer)) and not isinstance(value, bool):
        v = float(value)
        if math.isfinite(v):
            return v
    return _number(value, name)  # raises, worded as the dict writers word it


class NodeOutputs:
    """The node's outputs as rclpy messages, filled in place (see the module's docstring)."""

    def __init__(self) -> None:
        self._twist = Twist()
        self._twist_stamped = TwistStamped()
        self._path = Path()
        self._poses: list[Any] = []
        self._grid = OccupancyGrid()
        self._grid_key: tuple[int, float] | None = None
        self._markers = MarkerArray()
        self._marker_pool: list[Any] = []
        self._point_pools: dict[int, list[Any]] = {}
        self._delete_all = Marker()
        self._state = DiagnosticArray()
        self._status = DiagnosticStatus()
        self._state.status = [self._status]
        self._key_values: list[Any] = []

    # -- cmd_vel ------------------------------------------------------------

    def twist(self, command: Any, *, stamped: bool = False, frame_id: str = "", stamp_ns: int = 0) -> Any:
        """geometry_msgs/Twist (``linear.x`` = v, ``angular.z`` = omega, the rest 0), or TwistStamped in
        ``frame_id`` at ``stamp_ns``, of an [`atstar.Command`][atstar.Command] or a (v, omega) pair:
        `atstar.ros.writing.twist_to_msg()`'s message (and its TypeError / ValueError for a bad one)."""
        v, omega = _command_pair(command)
        v, omega = _finite(v, "command.v"), _finite(omega, "command.omega")
        if stamped:
            msg = self._twist_stamped
            _set_stamp(msg.header, stamp_ns, frame_id)
            msg.twist.linear.x, msg.twist.angular.z = v, omega
            return msg
        msg = self._twist
        msg.linear.x, msg.angular.z = v, omega
        return msg

    # -- ~/state --------------------------------------------------------------

    def state(self, values: dict[str, Any], stamp_ns: int, *, name: str, level: int, message: str) -> Any:
        """diagnostic_msgs/DiagnosticArray: `atstar.ros.writing.state_to_msg()`'s message."""
        msg, status = self._state, self._status
        _set_stamp(msg.header, stamp_ns, "")
        status.level = bytes((level,))
        status.name, status.message, status.hardware_id = name, message, ""
        pool = self._key_values
        while len(pool) < len(values):
            pool.append(KeyValue())
        for kv, (k, v) in zip(pool, values.items()):
            kv.key = str(k)
            kv.value = "" if v is None else repr(v) if isinstance(v, float) else str(v)
        status.values = pool[:len(values)]
        return msg

    # -- ~/path -------------------------------------------------------------

    def path(self, plan: Any, window: Window, frame_id: str, stamp_ns: int) -> Any:
        """nav_msgs/Path of a plan in the rolling window: `atstar.ros.writing.path_to_msg()`'s message."""
        points = _path_points(plan)
        xy = window.to_xy(points) if len(points) else np.zeros((0, 2))
        msg = self._path
        _set_stamp(msg.header, stamp_ns, frame_id)
        pool = self._poses
        n = len(xy)
        while len(pool) < n:
            pool.append(PoseStamped())
        xs, ys = xy[:, 0].tolist(), xy[:, 1].tolist()
        yaw = 0.0
        for i in range(n):
            if i + 1 < n:
                dx, dy = xs[i + 1] - xs[i], ys[i + 1] - ys[i]
                if dx or dy:
                    yaw = math.atan2(dy, dx)
            pose = pool[i]
            _set_stamp(pose.header, stamp_ns, frame_id)
            p = pose.pose
            p.position.x, p.position.y = xs[i], ys[i]
            half = 0.5 * yaw
            p.orientation.z, p.orientation.w = math.sin(half), math.cos(half)
        msg.poses = pool[:n]
        return msg

    # -- ~/window -----------------------------------------------------------

    def window(self, free: Any, window: Window, frame_id: str, stamp_ns: int) -> Any:
        """nav_msgs/OccupancyGrid of the rolling window: `atstar.ros.writing.window_to_msg()`'s message."""
        grid = np.asarray(free, dtype=bool)
        if grid.shape != (window.cells, window.cells):
            raise ValueError(f"free: expected the window's {window.cells} x {window.cells} cells, got {grid.shape}")
        msg = self._grid
        _set_stamp(msg.header, stamp_ns, frame_id)
        info = msg.info
        info.map_load_time.sec, info.map_load_time.nanosec = msg.header.stamp.sec, msg.header.stamp.nanosec
        if self._grid_key != (window.cells, window.cell):
            c, half = window.cell, window.cells // 2
            info.resolution = float(np.float32(c))
            info.width = info.height = window.cells
            info.origin.position.x, info.origin.position.y, info.origin.position.z = -0.5 * c, -(half + 0.5) * c, 0.0
            info.origin.orientation.z, info.origin.orientation.w = 0.0, 1.0
            self._grid_key = (window.cells, window.cell)
        data = array.array("b")
        data.frombytes(np.where(grid, 0, 100).astype(np.int8).tobytes())
        msg.data = data
        return msg

    # -- ~/markers ----------------------------------------------------------

    def _marker(self, i: int, ns: str, mid: int, kind: int, header: Any, *, xy: tuple[float, float] = (0.0, 0.0),
                scale: tuple[float, float, float], colour: str, points: Any = None, yaw: float = 0.0) -> Any:
        pool = self._marker_pool
        while len(pool) <= i:
            pool.append(Marker())
        m = pool[i]
        m.header = header
        m.ns, m.id, m.type, m.action = ns, mid, kind, _ADD
        m.pose.position.x, m.pose.position.y = float(xy[0]), float(xy[1])
        half = 0.5 * yaw
        m.pose.orientation.z, m.pose.orientation.w = math.sin(half), math.cos(half)
        m.scale.x, m.scale.y, m.scale.z = scale
        m.color.r, m.color.g, m.color.b, m.color.a = _COLOURS[colour]
        if points is None or not len(points):
            m.points = []
        else:
            xs, ys = points[:, 0].tolist(), points[:, 1].tolist()
            own = self._point_pools.setdefault(i, [])
            while len(own) < len(xs):
                own.append(Point())
            for p, x, y in zip(own, xs, ys):
                p.x, p.y = x, y
            m.points = own[:len(xs)]
        return m

    def markers(self, command: Any, window: Window, frame_id: str, stamp_ns: int) -> Any:
        """visualization_msgs/MarkerArray of one step: `atstar.ros.writing.markers_to_msg()`'s message."""
        header = Header()
        _set_stamp(header, stamp_ns, frame_id)
        c = window.cell
        clear = self._delete_all
        clear.header, clear.action = header, _DELETEALL
        out = [clear]
        plan = getattr(command, "plan", None)
        if plan is not None and plan.skeleton is not None:
            rows, cols = np.nonzero(plan.skeleton)
            out.append(self._marker(len(out), "skeleton", 0, _CUBE_LIST, header, scale=(c, c, 0.02),
                                    colour="skeleton",
                                    points=window.to_xy(np.stack([rows, cols], axis=-1)) if len(rows) else None))
        if plan is not None and len(plan.candidates):
            out.append(self._marker(len(out), "candidates", 0, _SPHERE_LIST, header, scale=(2 * c, 2 * c, 2 * c),
                                    colour="candidates", points=window.to_xy(np.asarray(plan.candidates, dtype=float))))
        if plan is not None and plan.connection_point is not None:
            out.append(self._marker(len(out), "connection", 0, _SPHERE, header,
                                    xy=tuple(window.to_xy(plan.connection_point)), scale=(3 * c, 3 * c, 3 * c),
                                    colour="connection"))
        for person in getattr(command, "people", None) or ():
            colour = "followed" if person.followed else "people"
            pid = int(person.id)
            x, y = person.xy
            out.append(self._marker(len(out), "people", pid, _SPHERE, header, xy=(x, y), scale=(0.4, 0.4, 0.4),
                                    colour=colour))
            vx, vy = person.velocity
            out.append(self._marker(len(out), "people_velocity", pid, _ARROW, header, scale=(0.05, 0.1, 0.1),
                                    colour=colour, points=np.array([[x, y], [x + vx, y + vy]], dtype=float)))
        target = getattr(command, "target", None)
        if target is not None:
            out.append(self._marker(len(out), "target", 0, _CYLINDER, header, xy=target, scale=(0.6, 0.6, 1.7),
                                    colour="target"))
        self._markers.markers = out
        return self._markers
