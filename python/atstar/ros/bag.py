"""Bags: the follower replayed on a recorded bag (what ``atstar replay`` does,
callable from Python: [`replay()`][replay]), and a simulator run written as a bag
([`write_run_bag()`][write_run_bag], ``atstar run --bag``). Read and written with the
pure-Python ``rosbags`` package (the ``atstar[ros]`` extra): ROS 1 ``.bag``,
ROS 2 sqlite3 and mcap.

A replay does what the follower node does: the bag's messages go to the
node's [`FollowerInputs`][atstar.ros.inputs.FollowerInputs] in the order of their
header stamps (a message without a header, std_msgs/Float64, by its receive
time; at one stamp a cycle's other inputs before its scan), each received at
its stamp. A bag is all there, so nothing waits: the odometry is interpolated
to each scan's stamp, a person carried from its stamp to the scan's, and
the receive times' jitter of a real recording changes nothing. The robot's
motion between two scans is what its odometry says (``odom``), never what
atstar commands; without odometry it is taken to stand.
"""

from __future__ import annotations

import csv
import heapq
import json
import math
import os
import shutil
import sys
from collections import Counter
from collections.abc import Iterable, Iterator
from dataclasses import dataclass, field
from pathlib import Path
from types import SimpleNamespace
from typing import Any, Callable

import numpy as np

from .._extras import MissingExtra
from .._files import open_replacing
from .._paths import writable_dir
from ..sim import Cycle
from ..stats import heading_change_stats
from . import inputs as _inputs
from .fields import stamp_to_msg
from .inputs import FollowerInputs
from .reading import frame_of, stamp_ns
from .writing import path_to_msg, twist_to_msg

__all__ = ["BagError", "BagReader", "MissingExtra", "TOPIC_TYPES", "replay", "replay_cycles", "replay_steps",
           "require_rosbags", "write_run_bag"]


#: A target or bearing this much older (seconds) than the scan it belongs to counts as not seen (the node's rule).
STALE_S = _inputs.STALE_S
#: A message received more than this (seconds) after its stamp is taken where it was received: late, as a node
#: takes it (a scan older than the last one is dropped, counted).
REORDER_S = 5.0
#: At most this many frames in the GIF of the windows (every n-th scan).
GIF_FRAMES = 100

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
                heapq.heappush(heap, (key, _ROLE_ORDER.index(role), seq, role, msg))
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


def _has_header(msg: Any) -> bool:
    header = getattr(msg, "header", None)
    return header is not None and getattr(header, "stamp", None) is not None


def replay_cycles(reader: BagReader, inputs: FollowerInputs) -> Iterator[Cycle]:
    """Feed ``inputs`` (the node's [`FollowerInputs`][atstar.ros.inputs.FollowerInputs]) the bag's messages in
    stamp order, each received at its stamp; yield every cycle (stepped, stale or failed) as it comes.
    A scan that waits for its odometry goes on when that comes or when the next message is
    ``odom_wait_s`` later (as the node's timer would), at the end of the bag at its deadline."""
    feed: dict[str, Callable[[Any, int], Cycle | None]] = {
        "scan": inputs.on_scan, "heading": inputs.on_heading, "target": inputs.on_person,
        "bearing": inputs.on_bearing, "odom": inputs.on_odom, "people": inputs.on_people}
    for t, role, msg in reader.in_stamp_order():
        for cycle in (inputs.poll(t), feed[role](msg, t)):
            if cycle is not None:
                yield cycle
    deadline = inputs.deadline
    if deadline is not None:
        last = inputs.poll(deadline)
        if last is not None:
            yield last


def _why(exc: BaseException) -> str:
    text = " ".join(str(exc).split()) or type(exc).__name__
    return f"{type(exc).__name__}: {text}" if type(exc).__name__ not in text else text


# ---------------------------------------------------------------------------
# The output bag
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


#: The files a replay writes into --out (and replaces there); the bag is commands.bag or the folder commands/.
OUTPUT_FILES = ("commands.csv", "metrics.json", "headings.png", "windows.gif")
_OUR_BAG_FILES = {"metadata.yaml", "commands.db3", "commands.db3-shm", "commands.db3-wal"}


def _remove_old_outputs(out: Path) -> None:
    """An earlier replay's outputs are replaced; a folder named ``commands`` that is not our bag is an error."""
    folder = out / "commands"
    if folder.is_dir() and not {p.name for p in folder.iterdir()} <= _OUR_BAG_FILES:
        raise OSError(f"--out: {folder} exists and is not a bag written by atstar replay; remove it or choose "
                      "another --out")
    if folder.exists() and not folder.is_dir():
        raise OSError(f"--out: {folder} exists and is not a bag written by atstar replay")
    for path in [out / name for name in OUTPUT_FILES] + [out / "commands.bag", folder]:
        _remove_path(path)


# ---------------------------------------------------------------------------
# The command
# ---------------------------------------------------------------------------


@dataclass
class Step:
    """What the follower commanded for one scan (what the summary and the plot need); a stale or failed
    cycle is a zero command with state "stale" or "error", as the node publishes it."""

    t_ns: int  # the scan's stamp
    v: float
    omega: float
    state: str
    branch: str
    heading: float  # commanded heading (compass frame, radians), NaN without a plan
    target: tuple[float, float] | None  # the tracked person (base frame)
    planner_ms: float
    thinned: bool
    detection: bool  # a fresh target message went in
    bearing: bool  # a fresh bearing went in


class ReplayWriter:
    """commands.csv and the commands bag, written as the scans are stepped; on an error both are removed."""

    def __init__(self, out: str, ros1: bool, window: Any, frame_id: str, t0_ns: int = 0) -> None:
        self.out, self.window, self.frame_id, self.t0_ns = Path(out), window, frame_id, t0_ns
        _remove_old_outputs(self.out)
        self.csv_path = self.out / "commands.csv"
        self._fh = open(self.csv_path, "w", newline="")
        self._csv = csv.writer(self._fh)
        self._csv.writerow(["t", "v", "omega", "state", "branch", "heading", "target_x", "target_y"])
        try:
            self.bag = CommandBag(self.out / ("commands.bag" if ros1 else "commands"), ros1)
        except BaseException:
            self._fh.close()
            self.csv_path.unlink()
            raise

    def write(self, cycle: Cycle, step: Step) -> None:
        tx, ty = (math.nan, math.nan) if step.target is None else step.target
        self._csv.writerow([(step.t_ns - self.t0_ns) / 1e9, step.v, step.omega, step.state, step.branch,
                            step.heading, tx, ty])
        stamp = stamp_to_msg(step.t_ns / 1e9)
        plan = None if cycle.command is None else cycle.command.plan
        self.bag.write("/cmd_vel", step.t_ns, twist_to_msg((step.v, step.omega)))
        self.bag.write("/atstar/path", step.t_ns, path_to_msg(plan, self.window, self.frame_id, stamp))

    def __enter__(self) -> ReplayWriter:
        return self

    def __exit__(self, exc_type: Any, *rest: object) -> None:
        self._fh.close()
        if exc_type is None:
            self.bag.close()
        else:
            self.bag.abort()
            self.csv_path.unlink()


def replay_steps(cycles: Iterable[Cycle], window: Any, *, on_step: Any = None, every: int = 0,
                 t0_ns: int | None = None) -> tuple[list[Step], list[dict[str, Any]], int]:
    """A [`Step`][Step] per cycle; ``on_step(cycle, step)`` after each. Cycles before the first heading
    ("no heading yet": the node stands) are left out and counted. Returns the steps, every ``every``-th
    stepped window (for the GIF; times from ``t0_ns``, by default the first cycle's stamp) and the count
    left out."""
    from ..frames import wrap

    steps: list[Step] = []
    snapshots: list[dict[str, Any]] = []
    skipped = 0
    for cycle in cycles:
        assert cycle.stamp_ns is not None
        if t0_ns is None:
            t0_ns = cycle.stamp_ns
        if cycle.state == "stale" and cycle.reason == "no heading yet":
            skipped += 1
            continue
        given = cycle.inputs
        step = Step(cycle.stamp_ns, cycle.v, cycle.omega, cycle.state, cycle.branch, cycle.desired_heading,
                    cycle.target, cycle.planner_ms, cycle.thinned, given.get("target") is not None,
                    given.get("bearing") is not None)
        steps.append(step)
        if on_step is not None:
            on_step(cycle, step)
        cmd = cycle.command
        k = len(steps) - 1
        if every and k % every == 0 and cmd is not None:
            prev = cycle.prev_heading
            snapshots.append({"t": (cycle.stamp_ns - t0_ns) / 1e9, "cycle": k, "free": cmd.window, "plan": cmd.plan,
                              "goal": cmd.goal, "state": cmd.state,
                              "prev_window": None if prev is None else float(wrap(prev - given["heading"])),
                              "target_cell": None if cmd.target is None else tuple(window.to_cells(cmd.target))})
    return steps, snapshots, skipped


#: FollowerInputs' roles (its counters' keys) by the replay's topic roles.
_INPUT_ROLES = {"scan": "scan", "heading": "heading", "odom": "odom", "target": "person", "bearing": "person_bearing",
                "people": "people"}


def _summary(bag: str, planner: str, reader: BagReader, inputs: FollowerInputs, steps: list[Step], skipped: int,
             t0: int, threshold_deg: float) -> dict[str, Any]:
    ms = np.array([s.planner_ms for s in steps])
    ms = ms[np.isfinite(ms)]
    stats = reader.stats
    dropped: Counter[str] = Counter()
    for role, topic in reader.topics.items():
        dropped[topic] += inputs.dropped[_INPUT_ROLES[role]]
    return {
        "bag": os.fspath(bag),
        "format": reader.format,
        "planner": planner,
        "topics": dict(reader.topics),
        "scans": len(steps),
        "scans_in_bag": stats.scans_in_bag,
        "skipped_before_first_heading": skipped,
        "messages": dict(sorted(stats.messages.items())),
        "dropped_messages": {k: v for k, v in sorted(dropped.items()) if v},
        "stale_cycles": sum(s.state == "stale" for s in steps),
        "failed_cycles": inputs.errors,
        "odom_late": inputs.odom_late,
        "seconds": round((steps[-1].t_ns - steps[0].t_ns) / 1e9, 6),
        "first_scan_s": round((steps[0].t_ns - t0) / 1e9, 6),
        "scans_with_target": sum(s.detection for s in steps),
        "scans_with_bearing": sum(s.bearing for s in steps),
        "states": dict(sorted(Counter(s.state for s in steps).items())),
        "branches": dict(sorted(Counter(s.branch for s in steps).items())),
        **heading_change_stats([s.heading for s in steps], threshold_deg),
        "heading_threshold_deg": threshold_deg,
        "planner_ms_mean": round(float(ms.mean()), 4) if len(ms) else None,
        "planner_ms_p99": round(float(np.percentile(ms, 99)), 4) if len(ms) else None,
        "thinning_replans": sum(s.thinned for s in steps),
    }


def save_figures(out: str, name: str, planner: str, config: Any, steps: list[Step], t0_ns: int,
                 snapshots: list[dict[str, Any]] | None, progress: Callable[[int, int], None] | None = None) -> None:
    """A replay's pictures in ``out``: ``headings.png`` (the commanded heading and |Δγ| per scan, titled by the
    bag's ``name``) and, given ``snapshots``, ``windows.gif`` (the windows with their plans)."""
    from .. import plot

    t = np.array([(s.t_ns - t0_ns) / 1e9 for s in steps])
    run = SimpleNamespace(planner=planner, log={"t": t, "desired_heading": np.array([s.heading for s in steps])})
    plot.save_headings(os.path.join(out, "headings.png"), [run], config=config,
                       title=f"{name}: commanded heading and |Δγ| per scan")
    if snapshots is not None:
        plot.save_window_animation(os.path.join(out, "windows.gif"), snapshots, progress=progress)


def replay(bag: str | os.PathLike[str], *, scan: str, heading: str, target: str | None = None,
           bearing: str | None = None, odom: str | None = None, people: str | None = None,
           laser_pose: tuple[float, float, float] = (0.0, 0.0, 0.0), planner: str = "atstar",
           out: str | os.PathLike[str] = "atstar-replay", gif: bool = True,
           progress: Callable[[str, int, int], None] | None = None) -> dict[str, Any]:
    """Run the follower on a recorded bag and write what it commanded to ``out``; returns the summary.

    ``scan``: sensor_msgs/LaserScan topic; ``heading``: sensor_msgs/Imu,
    nav_msgs/Odometry or std_msgs/Float64; ``target`` (optional):
    geometry_msgs/PointStamped or PoseStamped, the person in the base frame;
    ``bearing`` (optional): std_msgs/Float64; ``odom`` (optional):
    nav_msgs/Odometry; ``people`` (optional): geometry_msgs/PoseArray, everyone else a
    detector saw (base frame), for the tracker. Writes ``commands.csv``, ``metrics.json`` (the
    summary), ``headings.png``, ``windows.gif`` (``gif``) and a bag of
    /cmd_vel and /atstar/path in the input's format. ``progress(what, done,
    total)`` is called per scan ("replaying") and per GIF frame ("drawing").
    A bag that cannot be replayed raises [`BagError`][BagError] (a ValueError),
    a missing rosbags [`MissingExtra`][atstar._extras.MissingExtra]; then nothing is
    left in ``out`` (nor ``out`` itself, when the replay made it).
    """
    from ..follow import Follower, FollowerConfig

    require_rosbags()
    out = os.fspath(out)
    config = FollowerConfig(laser_pose=laser_pose)
    made = not os.path.exists(out)
    writable_dir(out)
    try:
        return _replay_into(os.fspath(bag), out, {"scan": scan, "heading": heading, "target": target,
                                                  "bearing": bearing, "odom": odom, "people": people}, config,
                            planner, gif, Follower, progress)
    except BaseException:
        if made and os.path.isdir(out) and not os.listdir(out):
            os.rmdir(out)
        raise


def _replay_into(bag: str, out: str, topics: dict[str, str | None], config: Any, planner: str, gif: bool,
                 follower_class: Any, progress: Callable[[str, int, int], None] | None) -> dict[str, Any]:
    def tick(what: str, done: int, total: int) -> None:
        if progress is not None:
            progress(what, done, total)

    with BagReader(bag, topics) as reader:
        frame_id = frame_of(reader.first("target")) or frame_of(reader.first("people")) or "base_link"
        odom_frame = frame_of(reader.first("odom")) or "odom"
        total = reader.stats.scans_in_bag
        every = max(1, math.ceil(total / GIF_FRAMES)) if gif else 0
        follower = follower_class(planner, config)
        inputs = FollowerInputs(follower, base_frame=frame_id, odom_frame=odom_frame,
                                still_without_odometry="odom" not in reader.topics)
        with ReplayWriter(out, reader.format == "ros1", config.window, frame_id) as writer:
            first: list[int] = []

            def on_step(cycle: Cycle, step: Step) -> None:
                writer.write(cycle, step)
                tick("replaying", reader.stats.scans_read, total)

            def stamped() -> Iterator[Cycle]:
                for cycle in replay_cycles(reader, inputs):
                    if not first:
                        first.append(cycle.stamp_ns or 0)
                        writer.t0_ns = first[0]
                    yield cycle

            steps, snapshots, skipped = replay_steps(stamped(), config.window, on_step=on_step, every=every)
            if not steps:
                raise BagError(f"--heading {topics['heading']}: no heading was received at or before any of the "
                               f"{total} scans of {bag}")
        tick("replaying", total, total)
    t0 = first[0]
    summary = _summary(bag, planner, reader, inputs, steps, skipped, t0, config.heading_threshold_deg)
    try:
        save_figures(out, os.path.basename(os.path.normpath(bag)), planner, config, steps, t0,
                     snapshots if gif else None, lambda i, n: tick("drawing", i, n))
        bag_name = "commands.bag" if reader.format == "ros1" else "commands"
        summary["outputs"] = {"commands_csv": "commands.csv", "metrics": "metrics.json", "headings": "headings.png",
                              "gif": "windows.gif" if gif else None, "bag": bag_name,
                              "bag_topics": [topic for topic, _ in CommandBag.TOPICS], "path_frame": frame_id}
        with open_replacing(os.path.join(out, "metrics.json")) as fh:
            json.dump(summary, fh, indent=2)
    except BaseException:
        _remove_old_outputs(Path(out))
        raise
    return summary


# ---------------------------------------------------------------------------
# A simulator run as a bag
# ---------------------------------------------------------------------------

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
