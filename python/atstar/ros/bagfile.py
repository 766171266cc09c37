"""Bags read and written with the pure-Python ``rosbags`` package (the ``atstar[ros]`` extra):
ROS 1 ``.bag``, ROS 2 sqlite3 and mcap.

- [`BagReader`][BagReader]: a bag's messages by topic role (checked topics and types), in stamp
  order ([`in_stamp_order()`][BagReader.in_stamp_order]), what a replay feeds the node's inputs.
- [`CommandBag`][CommandBag]: what a replay commanded, /cmd_vel and /atstar/path, in the input's format.
- [`write_run_bag()`][write_run_bag]: a simulator run as a ROS 2 bag (``atstar run --bag``).
"""

from __future__ import annotations

import heapq
import os
import shutil
import sys
from collections import Counter
from collections.abc import Iterable, Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from .._extras import MissingExtra
from .reading import stamp_ns

__all__ = ["REORDER_S", "RUN_BAG_TOPICS", "TOPIC_TYPES", "BagError", "BagReader", "BagStats", "CommandBag",
           "MissingExtra", "bag_format", "require_rosbags", "to_rosbags", "write_run_bag"]


#: A message received more than this (seconds) after its stamp is taken where it was received: late, as a node
#: takes it (a scan older than the last one is dropped, counted).
REORDER_S = 5.0

#: The message types each topic may hold (rosbags' names: ROS 1 types are read as pkg/msg/Name too).
TOPIC_TYPES: dict[str, tuple[str, ...]] = {
    "scan": ("sensor_msgs/msg/LaserScan",),
    "heading": ("sensor_msgs/msg/Imu", "nav_msgs/msg/Odometry", "std_msgs/msg/Float64"),
    "target": ("geometry_msgs/msg/PointStamped", "geometry_msgs/msg/PoseStamped"),
    "bearing": ("std_msgs/msg/Float64",),
    "odom": ("nav_msgs/msg/Odometry",),
    "people": ("geometry_msgs/msg/PoseArray",),
}


#: rosbags base types as numpy dtypes (for arrays in messages written out).
_DTYPES = {"bool": np.bool_, "byte": np.uint8, "char": np.uint8, "int8": np.int8, "uint8": np.uint8,
           "int16": np.int16, "uint16": np.uint16, "int32": np.int32, "uint32": np.uint32, "int64": np.int64,
           "uint64": np.uint64, "float32": np.float32, "float64": np.float64}


def _ros_name(msgtype: str) -> str:
    """``pkg/msg/Name`` as ROS users write it: ``pkg/Name``."""
    return msgtype.replace("/msg/", "/")


def require_rosbags() -> None:
    """Check that the rosbags package is there, or say in one line which extra installs it
    ([`MissingExtra`][MissingExtra], an ImportError)."""
    try:
        import rosbags.highlevel  # noqa: F401
        import rosbags.rosbag1  # noqa: F401
        import rosbags.rosbag2  # noqa: F401
        import rosbags.typesys  # noqa: F401
    except ImportError:
        where = "" if sys.version_info >= (3, 10) else f" (it needs Python >= 3.10; this is {sys.version.split()[0]})"
        raise MissingExtra("reading bags needs the rosbags package: python -m pip install 'atstar[ros]'"
                           + where) from None


class BagError(ValueError):
    """A bag that cannot be replayed (missing topic, wrong type, empty, truncated)."""


@dataclass
class BagStats:
    """Counts made while reading."""

    scans_in_bag: int = 0
    scans_read: int = 0  # in stamp order, so far
    messages: Counter[str] = field(default_factory=Counter)


def bag_format(path: Path) -> str:
    """"ros1", "ros2-sqlite3" or "ros2-mcap" (by the file name or the folder's storage files)."""
    if path.is_file():
        suffix = path.suffix.lower()
        formats = {".bag": "ros1", ".db3": "ros2-sqlite3", ".mcap": "ros2-mcap"}
        if suffix not in formats:
            raise BagError(f"{path}: not a bag: expected a ROS 1 .bag file or a ROS 2 bag (a folder with "
                           f"metadata.yaml, or a .db3 / .mcap file)")
        return formats[suffix]
    if not (path / "metadata.yaml").is_file():
        raise BagError(f"{path}: not a ROS 2 bag folder (it has no metadata.yaml)")
    return "ros2-mcap" if any(path.glob("*.mcap")) else "ros2-sqlite3"


class BagReader:
    """A bag's messages by role, in stamp order (a context manager; see [`in_stamp_order()`][in_stamp_order]).

    ``topics`` maps "scan", "heading" and optionally "target", "bearing",
    "odom" and "people" to topic names (or None); the option names (``--scan``, ...) are
    used in the messages. Bad bags raise [`BagError`][BagError] (a ValueError)
    naming the topic or the file.
    """

    def __init__(self, bag: str | os.PathLike[str], topics: dict[str, str | None]) -> None:
        require_rosbags()
        from rosbags.highlevel import AnyReader
        from rosbags.typesys import Stores, get_typestore

        self.path = Path(bag)
        if not self.path.exists():
            raise FileNotFoundError(f"{self.path}: no such bag (a ROS 1 .bag file or a ROS 2 bag folder)")
        self.format = bag_format(self.path)
        self.topics = {role: name for role, name in topics.items() if name}
        self.stats = BagStats()
        self._reader: Any = None
        try:
            self._reader = AnyReader([self.path], default_typestore=get_typestore(Stores.ROS2_HUMBLE))
            self._reader.open()
        except Exception as exc:  # rosbags raises many kinds on a damaged bag
            raise self._damaged(exc) from None
        try:
            self._connections = self._check_topics()
        except BaseException:
            self.close()
            raise

    def _damaged(self, exc: BaseException) -> BagError:
        return BagError(f"{self.path}: cannot read the bag, truncated or damaged? ({_why(exc)})")

    def close(self) -> None:
        if self._reader is not None:
            reader, self._reader = self._reader, None
            try:
                reader.close()
            except Exception:  # closing a damaged bag may fail again; the first error is the one to report
                pass

    def __enter__(self) -> BagReader:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def _check_topics(self) -> list[Any]:
        info = self._reader.topics
        connections: list[Any] = []
        for role, topic in self.topics.items():
            option = f"--{role}"
            if topic not in info:
                have = ", ".join(f"{t} ({_ros_name(i.msgtype or '?')})" for t, i in sorted(info.items())) or "none"
                raise BagError(f"{option} {topic}: no such topic in {self.path}; its topics: {have}")
            msgtype = info[topic].msgtype
            if msgtype not in TOPIC_TYPES[role]:
                expected = " or ".join(_ros_name(t) for t in TOPIC_TYPES[role])
                got = "several types" if msgtype is None else _ros_name(msgtype)
                raise BagError(f"{option} {topic}: expected {expected}, the bag has {got}")
            connections.extend(c for c in info[topic].connections if c not in connections)
        scans = info[self.topics["scan"]].msgcount
        if scans == 0:
            raise BagError(f"--scan {self.topics['scan']}: no messages in {self.path}")
        self.stats.scans_in_bag = scans
        return connections

    def _messages(self) -> Iterator[tuple[int, str, Any]]:
        """(receive time ns, topic, message), in receive-time order."""
        reader = self._reader
        it = reader.messages(connections=self._connections)
        last = -1
        while True:
            try:
                item = next(it, None)
                if item is None:
                    return
                conn, t_ns, raw = item
                msg = reader.deserialize(raw, conn.msgtype)
            except Exception as exc:  # a truncated or corrupt bag
                raise self._damaged(exc) from None
            if t_ns < last:
                raise BagError(f"{self.path}: messages are not in receive-time order ({conn.topic} at {t_ns} ns "
                               f"after {last} ns)")
            last = t_ns
            yield t_ns, conn.topic, msg

    def first(self, role: str) -> Any:
        """The first message of a role's topic (or None)."""
        topic = self.topics.get(role)
        if topic is None:
            return None
        conns = [c for c in self._connections if c.topic == topic]
        it = self._reader.messages(connections=conns)
        try:
            item = next(it, None)
            return None if item is None else self._reader.deserialize(item[2], item[0].msgtype)
        except Exception as exc:
            raise self._damaged(exc) from None
        finally:
            it.close()

    def first_time(self, role: str) -> int:
        """The receive time (ns) of the first message of a role's topic."""
        conns = [c for c in self._connections if c.topic == self.topics[role]]
        it = self._reader.messages(connections=conns)
        try:
            item = next(it, None)
        except Exception as exc:
            raise self._damaged(exc) from None
        finally:
            it.close()
        if item is None:
            raise BagError(f"--{role} {self.topics[role]}: no messages in {self.path}")
        return int(item[1])

    def in_stamp_order(self) -> Iterator[tuple[int, str, Any]]:
        """(time ns, role, message) for every message of the roles' topics (one per role a topic serves), in
        the order of the time: the header's stamp, or the receive time for a message without one (or with
        a stamp that does not read: the follower's check drops it). At one time, the odometry, heading,
        target, bearing and people before the scan, as the node takes a cycle's messages; then as received.
        A message received more than `REORDER_S` after its stamp comes where it was received (late)."""
        roles_of: dict[str, list[str]] = {}
        for role, topic in self.topics.items():
            roles_of.setdefault(topic, []).append(role)
        horizon = int(REORDER_S * 1e9)
        heap: list[tuple[int, int, int, str, Any]] = []
        seq = 0
        for received, topic, msg in self._messages():
            self.stats.messages[topic] += 1
            try:
                key = stamp_ns(msg) if _has_header(msg) else received
            except (TypeError, ValueError):
                key = received
            while heap and heap[0][0] + horizon < received:  # due before this one comes in
                yield self._pop(heap)
            for role in roles_of[topic]:
                heapq.heappush(heap, (key, _ROLE_RANK[role], seq, role, msg))
                seq += 1
        while heap:
            yield self._pop(heap)

    def _pop(self, heap: list[tuple[int, int, int, str, Any]]) -> tuple[int, str, Any]:
        key, _, _, role, msg = heapq.heappop(heap)
        if role == "scan":
            self.stats.scans_read += 1
        return key, role, msg


#: The order of a cycle's messages at one stamp: the scan last (as the node and ``atstar ros2 sim`` order them).
_ROLE_ORDER = ("odom", "heading", "target", "bearing", "people", "scan")
_ROLE_RANK = {role: rank for rank, role in enumerate(_ROLE_ORDER)}


def _has_header(msg: Any) -> bool:
    header = getattr(msg, "header", None)
    return header is not None and getattr(header, "stamp", None) is not None


def _why(exc: BaseException) -> str:
    text = " ".join(str(exc).split()) or type(exc).__name__
    return f"{type(exc).__name__}: {text}" if type(exc).__name__ not in text else text


# ---------------------------------------------------------------------------
# Bags written
# ---------------------------------------------------------------------------


def to_rosbags(typestore: Any, typename: str, value: Any) -> Any:
    """A rosbags message of ``typename`` from a dict shaped like it (missing fields: zero, empty)."""
    from rosbags.interfaces import Nodetype

    _, fields = typestore.fielddefs[typename]
    cls = typestore.types[typename]
    get = value.get if isinstance(value, dict) else (lambda k, d=None: getattr(value, k, d))
    kwargs: dict[str, Any] = {}
    for name, (kind, detail) in fields:
        v = get(name)
        if kind == Nodetype.BASE:
            base = detail[0]
            if base in ("string", "bounded_string"):
                kwargs[name] = "" if v is None else str(v)
            elif base == "bool":
                kwargs[name] = bool(v)
            elif base.startswith("float"):
                kwargs[name] = 0.0 if v is None else float(v)
            else:
                kwargs[name] = 0 if v is None else int(v)
        elif kind == Nodetype.NAME:
            kwargs[name] = to_rosbags(typestore, detail, v or {})
        else:  # ARRAY (fixed length) or SEQUENCE
            (sub_kind, sub), length = detail
            if sub_kind == Nodetype.NAME:
                kwargs[name] = [to_rosbags(typestore, sub, item) for item in (v or [])]
            else:
                empty = np.zeros(length if kind == Nodetype.ARRAY else 0)
                kwargs[name] = np.asarray(empty if v is None else v, dtype=_DTYPES[sub[0]])
    return cls(**kwargs)


class CommandBag:
    """Writes /cmd_vel (geometry_msgs/Twist) and /atstar/path (nav_msgs/Path) in the input's format:
    ROS 1 in, ROS 1 out (``DIR/commands.bag``); ROS 2 in, ROS 2 sqlite3 out (the folder ``DIR/commands``)."""

    TOPICS = (("/cmd_vel", "geometry_msgs/msg/Twist"), ("/atstar/path", "nav_msgs/msg/Path"))

    def __init__(self, path: Path, ros1: bool) -> None:
        from rosbags.rosbag1 import Writer as Writer1
        from rosbags.rosbag2 import Writer as Writer2
        from rosbags.typesys import Stores, get_typestore

        self.ros1, self.path = ros1, path
        self.typestore = get_typestore(Stores.ROS1_NOETIC if ros1 else Stores.ROS2_HUMBLE)
        self.writer: Any = Writer1(path) if ros1 else Writer2(path, version=Writer2.VERSION_LATEST)
        self.writer.open()
        self.connections = {topic: self.writer.add_connection(topic, msgtype, typestore=self.typestore)
                            for topic, msgtype in self.TOPICS}

    def write(self, topic: str, t_ns: int, value: dict[str, Any]) -> None:
        msgtype = dict(self.TOPICS)[topic]
        msg = to_rosbags(self.typestore, msgtype, value)
        data = self.typestore.serialize_ros1(msg, msgtype) if self.ros1 else self.typestore.serialize_cdr(msg, msgtype)
        self.writer.write(self.connections[topic], t_ns, data)

    def close(self) -> None:
        self.writer.close()

    def abort(self) -> None:
        try:
            self.writer.abort()
        finally:
            _remove_path(self.path)


def _remove_path(path: Path) -> None:
    if path.is_dir():
        shutil.rmtree(path)
    elif path.exists():
        path.unlink()


#: The topics [`write_run_bag()`][write_run_bag] writes, with their types (what ``atstar ros2 sim`` publishes).
RUN_BAG_TOPICS = (("/scan", "sensor_msgs/msg/LaserScan"), ("/imu", "sensor_msgs/msg/Imu"),
                  ("/odom", "nav_msgs/msg/Odometry"), ("/person", "geometry_msgs/msg/PointStamped"),
                  ("/person_bearing", "std_msgs/msg/Float64"), ("/people", "geometry_msgs/msg/PoseArray"))


def write_run_bag(path: str | os.PathLike[str], inputs: list[dict[str, Any]], dt: float,
                  commands: Iterable[tuple[float, float]] | None = None, storage: str = "mcap") -> Path:
    """Write a simulator run (``simulate(..., record_inputs=True).inputs``) as a ROS 2 bag folder.

    The messages are those ``atstar ros2 sim`` publishes
    ([`atstar.ros.simio.SensorMessages`][atstar.ros.simio.SensorMessages]), each received at its cycle's
    stamp: /scan, /imu, /odom, /people (everyone else the detector saw, base frame), and
    /person (base frame) and /person_bearing when the camera saw the person. ``commands`` (v, omega per cycle) fill the
    odometry's twist. ``storage``: "mcap" (Jazzy's default) or "sqlite3".
    ``path`` must not exist yet. Replay it with ``atstar replay PATH --scan
    /scan --heading /imu --target /person --bearing /person_bearing --odom /odom --people /people``.
    """
    require_rosbags()
    from rosbags.rosbag2 import StoragePlugin, Writer
    from rosbags.typesys import Stores, get_typestore

    from .simio import SensorMessages, cycle_stamp_ns

    if storage not in ("mcap", "sqlite3"):
        raise ValueError(f"storage: expected 'mcap' or 'sqlite3', got {storage!r}")
    target = Path(path)
    if target.exists():
        raise FileExistsError(f"--bag: {target} exists already; remove it or give a new folder")
    if not target.parent.is_dir():
        raise FileNotFoundError(f"--bag: the folder {target.parent} does not exist")
    typestore = get_typestore(Stores.ROS2_HUMBLE)
    plugin = StoragePlugin.MCAP if storage == "mcap" else StoragePlugin.SQLITE3
    writer = Writer(target, version=Writer.VERSION_LATEST, storage_plugin=plugin)
    twists = list(commands) if commands is not None else []
    sensors = SensorMessages(dt=dt)
    writer.open()
    try:
        conns = {topic: writer.add_connection(topic, msgtype, typestore=typestore) for topic, msgtype in RUN_BAG_TOPICS}
        for k, inp in enumerate(inputs):
            t = cycle_stamp_ns(k, dt)
            twist = twists[k - 1] if 0 < k <= len(twists) else (0.0, 0.0)
            msgs = sensors.cycle(inp, t, twist)
            for topic, msgtype in RUN_BAG_TOPICS:
                value = msgs[topic.lstrip("/")]
                if value is not None:
                    msg = to_rosbags(typestore, msgtype, value)
                    writer.write(conns[topic], t, typestore.serialize_cdr(msg, msgtype))
    except BaseException:
        writer.close()
        shutil.rmtree(target, ignore_errors=True)
        raise
    writer.close()
    return target
