"""The pieces every ROS message atstar reads or writes is made of, duck typed: fields by path
(``msg.a.b`` or ``msg["a"]["b"]``), checked numbers, yaw <-> quaternion, stamps and headers.
[`atstar.ros.reading`][atstar.ros.reading] and [`atstar.ros.writing`][atstar.ros.writing] build on them."""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

import numpy as np

__all__ = ["float32", "quaternion_from_yaw", "stamp_to_msg", "yaw_from_quaternion"]

_MISSING = object()


_PATHS: dict[str, tuple[str, ...]] = {}  # "a.b" -> ("a", "b"), split once
_MAPPING: dict[type, bool] = {dict: True}  # whether a type is a Mapping, asked once per type


def _field(msg: Any, path: str) -> Any:
    """``msg.a.b`` (or ``msg["a"]["b"]``) for ``path = "a.b"``; ``_MISSING`` where a part is absent.
    A message class (rclpy's, rosbags') is read by attribute, a Mapping by key; which one a type is
    is asked once (``isinstance(x, Mapping)`` goes through the ABC machinery every time)."""
    keys = _PATHS.get(path)
    if keys is None:
        keys = _PATHS[path] = tuple(path.split("."))
    value = msg
    for key in keys:
        kind = type(value)
        mapping = _MAPPING.get(kind)
        if mapping is None:
            mapping = _MAPPING[kind] = isinstance(value, Mapping)
        value = value.get(key, _MISSING) if mapping else getattr(value, key, _MISSING)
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
# Angles, stamps, headers
# ---------------------------------------------------------------------------


def yaw_from_quaternion(q: Any, name: str = "orientation") -> float:
    """The yaw (radians, (-pi, pi]) of a geometry_msgs/Quaternion (``x, y, z, w``).

    ``atan2(2 (w z + x y), w² + x² - y² - z²)``, which does not need a unit
    quaternion; for a planar one (x = y = 0) it is ``2 atan2(z, w)``. The
    all-zero quaternion (ROS 1's default) gives 0.
    """
    x, y, z, w = (_number(v, f"{name}.{k}") for k, v in zip("xyzw", _require(q, ("x", "y", "z", "w"),
                                                                              "geometry_msgs/Quaternion", name)))
    return _yaw(x, y, z, w)


def _yaw(x: float, y: float, z: float, w: float) -> float:
    """`yaw_from_quaternion()`'s formula on checked numbers (the one place it is written)."""
    yaw = math.atan2(2.0 * (w * z + x * y), w * w + x * x - y * y - z * z)
    return math.pi if yaw == -math.pi else yaw


_RCLPY: dict[type, bool] = {}  # whether a type is an rclpy message class, asked once per type


def _is_rclpy(msg: Any) -> bool:
    """Whether ``msg`` is an instance of an rclpy (rosidl-generated) message class: every field an
    attribute, nested messages of such classes, numbers as Python ints and floats. The readers'
    fast paths take only these (and still check every value; anything unusual goes the generic way)."""
    kind = type(msg)
    known = _RCLPY.get(kind)
    if known is None:
        known = _RCLPY[kind] = (callable(getattr(kind, "get_fields_and_field_types", None))
                                and hasattr(kind, "__slots__") and hasattr(kind, "SLOT_TYPES"))
    return known


def _stamp_fast(msg: Any) -> int | None:
    """An rclpy message's ``header.stamp`` in ns when it is plainly valid (Python ints, ``sec`` >= 0,
    ``nanosec`` in 0..999999999), else None (the generic path then says what is wrong)."""
    stamp = getattr(getattr(msg, "header", None), "stamp", None)
    sec, ns = getattr(stamp, "sec", None), getattr(stamp, "nanosec", None)
    if type(sec) is int and type(ns) is int and sec >= 0 and 0 <= ns < 1_000_000_000:
        return sec * 1_000_000_000 + ns
    return None


def quaternion_from_yaw(yaw: float) -> dict[str, float]:
    """A geometry_msgs/Quaternion (dict) of a rotation by ``yaw`` radians about z."""
    half = 0.5 * _number(yaw, "yaw")
    return {"x": 0.0, "y": 0.0, "z": math.sin(half), "w": math.cos(half)}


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


def float32(value: float) -> float:
    """``value`` rounded to float32, as a float32 message field holds it."""
    return float(np.float32(value))
