"""Bags: the follower replayed on a recorded bag (what ``atstar replay`` does,
callable from Python: [`replay()`][replay]), and a simulator run written as a bag
([`write_run_bag()`][write_run_bag], ``atstar run --bag``). Read and written with the
pure-Python ``rosbags`` package (the ``atstar[ros]`` extra): ROS 1 ``.bag``,
ROS 2 sqlite3 and mcap.

Every topic is matched by the bag's receive time (log time): for each scan,
the latest heading and odometry received at or before it, and the target and
bearing received at or before it and not yet used (messages received at the
same instant as the scan count). A target or bearing is used once, at the
scan it belongs to, and only if it is at most `STALE_S` old there; on
later scans it is not seen (the follower's tracker carries the person between
detections). The robot's motion between two scans is what its odometry says
(``odom``), never what atstar commands; without odometry no translation is
assumed.
"""

from __future__ import annotations

import csv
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
from ..stats import heading_change_stats
from .messages import (
    path_to_msg,
    people_from_msg,
    point_from_msg,
    pose2d_from_msg,
    relative_pose,
    scan_from_msg,
    stamp_to_msg,
    twist_to_msg,
    yaw_from_msg,
)

__all__ = ["BagError", "BagInputs", "MissingExtra", "ScanInput", "TOPIC_TYPES", "replay", "replay_steps",
           "require_rosbags", "write_run_bag"]


#: A target or bearing received longer than this before the scan it belongs to (seconds) counts as not seen.
STALE_S = 0.5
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
class ScanInput:
    """What [`atstar.Follower.step()`][atstar.Follower.step] is given for one scan."""

    t_ns: int  # receive time
    scan: Any  # the atstar.Scan of the message
    stamp: Any  # the scan's header.stamp (or None)
    heading: float
    target: tuple[float, float] | None
    bearing: float | None
    odometry: tuple[float, float, float]
    dt: float
    detections: list[tuple[float, float]] | None = None  # everyone else the detector saw (base frame)


@dataclass
class BagStats:
    """Counts made while reading."""

    scans_in_bag: int = 0
    skipped_no_heading: int = 0
    messages: Counter[str] = field(default_factory=Counter)
    bad: Counter[str] = field(default_factory=Counter)
    first_scan_ns: int | None = None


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


class BagInputs:
    """The follower's inputs from a bag, one [`ScanInput`][ScanInput] per scan (a context manager).

    ``topics`` maps "scan", "heading" and optionally "target", "bearing",
    "odom" and "people" to topic names (or None); the option names (``--scan``, ...) are
    used in the messages. A target, bearing or people message goes to one scan only (the
    first received at or after it, if at most `STALE_S` later). Bad bags raise [`BagError`][BagError] (a ValueError)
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

    def __enter__(self) -> BagInputs:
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

    def __iter__(self) -> Iterator[ScanInput]:
        roles_of: dict[str, list[str]] = {}
        for role, topic in self.topics.items():
            roles_of.setdefault(topic, []).append(role)
        latest: dict[str, tuple[int, Any]] = {}  # role -> (receive time, decoded value)
        pending: list[tuple[int, Any]] = []  # scans received at the instant being read
        state: dict[str, Any] = {"prev_ns": None, "odom_at_step": None}
        decode = {"heading": yaw_from_msg, "target": point_from_msg, "bearing": yaw_from_msg, "odom": pose2d_from_msg,
                  "people": lambda msg, where: people_from_msg(msg, name=where)}

        def flush() -> Iterator[ScanInput]:
            for t_ns, msg in pending:
                made = self._scan_input(t_ns, msg, latest, state)
                if made is not None:
                    yield made
            pending.clear()

        for t_ns, topic, msg in self._messages():
            if pending and t_ns > pending[0][0]:
                yield from flush()
            self.stats.messages[topic] += 1
            for role in roles_of[topic]:
                if role == "scan":
                    pending.append((t_ns, msg))
                    if self.stats.first_scan_ns is None:
                        self.stats.first_scan_ns = t_ns
                    continue
                try:
                    latest[role] = (t_ns, decode[role](msg, f"{topic} at {t_ns} ns"))
                except (TypeError, ValueError):  # a non-finite value: the message is dropped, the last one stands
                    self.stats.bad[topic] += 1
        yield from flush()

    def _scan_input(self, t_ns: int, msg: Any, latest: dict[str, tuple[int, Any]],
                    state: dict[str, Any]) -> ScanInput | None:
        if "heading" not in latest:
            self.stats.skipped_no_heading += 1
            return None
        try:
            scan = scan_from_msg(msg)
        except (TypeError, ValueError):
            self.stats.bad[self.topics["scan"]] += 1
            return None

        def fresh(role: str) -> Any:  # used once: the next scan does not see it again
            seen = latest.pop(role, None)
            return None if seen is None or t_ns - seen[0] > STALE_S * 1e9 else seen[1]

        odometry = (0.0, 0.0, 0.0)
        if "odom" in latest:
            pose = latest["odom"][1]
            if state["odom_at_step"] is not None:
                odometry = relative_pose(state["odom_at_step"], pose)
            state["odom_at_step"] = pose
        prev = state["prev_ns"]
        nominal = float(getattr(msg, "scan_time", 0.0) or 0.0)
        nominal = nominal if math.isfinite(nominal) and nominal > 0 else 0.1
        dt = (t_ns - prev) / 1e9 if prev is not None and t_ns > prev else nominal
        state["prev_ns"] = t_ns
        header = getattr(msg, "header", None)
        return ScanInput(t_ns, scan, getattr(header, "stamp", None), latest["heading"][1], fresh("target"),
                         fresh("bearing"), odometry, dt, fresh("people"))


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
    """What the follower commanded for one scan (what the summary and the plot need)."""

    t_ns: int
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

    def __init__(self, out: str, ros1: bool, window: Any, frame_id: str, t0_ns: int) -> None:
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

    def write(self, inp: ScanInput, cmd: Any, step: Step) -> None:
        tx, ty = (math.nan, math.nan) if step.target is None else step.target
        self._csv.writerow([(step.t_ns - self.t0_ns) / 1e9, step.v, step.omega, step.state, step.branch,
                            step.heading, tx, ty])
        stamp = stamp_to_msg(inp.stamp if inp.stamp is not None else inp.t_ns / 1e9)
        self.bag.write("/cmd_vel", inp.t_ns, twist_to_msg(cmd))
        self.bag.write("/atstar/path", inp.t_ns, path_to_msg(cmd.plan, self.window, self.frame_id, stamp))

    def __enter__(self) -> ReplayWriter:
        return self

    def __exit__(self, exc_type: Any, *rest: object) -> None:
        self._fh.close()
        if exc_type is None:
            self.bag.close()
        else:
            self.bag.abort()
            self.csv_path.unlink()


def replay_steps(inputs: Iterable[ScanInput], follower: Any, *, on_step: Any = None, every: int = 0,
                 t0_ns: int = 0) -> tuple[list[Step], list[dict[str, Any]]]:
    """Step the follower on every scan input; ``on_step(input, command, step)`` after each. Returns the
    steps and every ``every``-th window (for the GIF)."""
    from ..frames import wrap

    window = follower.config.window
    steps: list[Step] = []
    snapshots: list[dict[str, Any]] = []
    for inp in inputs:
        prev = follower.prev_heading
        cmd = follower.step(inp.scan, inp.heading, inp.target, bearing=inp.bearing, odometry=inp.odometry,
                            dt=inp.dt, detections=inp.detections)
        plan = cmd.plan
        step = Step(inp.t_ns, cmd.v, cmd.omega, cmd.state, "none" if plan is None else plan.branch,
                    math.nan if cmd.desired_heading is None else cmd.desired_heading, cmd.target,
                    cmd.timings["planning"] / 1e3 if plan is not None else math.nan,
                    plan is not None and plan.skeleton is not None, inp.target is not None, inp.bearing is not None)
        steps.append(step)
        if on_step is not None:
            on_step(inp, cmd, step)
        k = len(steps) - 1
        if every and k % every == 0:
            snapshots.append({"t": (inp.t_ns - t0_ns) / 1e9, "cycle": k, "free": cmd.window, "plan": plan,
                              "goal": cmd.goal, "state": cmd.state,
                              "prev_window": None if prev is None else float(wrap(prev - inp.heading)),
                              "target_cell": None if cmd.target is None else tuple(window.to_cells(cmd.target))})
    return steps, snapshots


def _summary(bag: str, planner: str, inputs: BagInputs, steps: list[Step], threshold_deg: float) -> dict[str, Any]:
    t0 = inputs.stats.first_scan_ns or 0
    ms = np.array([s.planner_ms for s in steps])
    ms = ms[np.isfinite(ms)]
    stats = inputs.stats
    return {
        "bag": os.fspath(bag),
        "format": inputs.format,
        "planner": planner,
        "topics": dict(inputs.topics),
        "scans": len(steps),
        "scans_in_bag": stats.scans_in_bag,
        "skipped_before_first_heading": stats.skipped_no_heading,
        "messages": dict(sorted(stats.messages.items())),
        "dropped_messages": dict(sorted(stats.bad.items())),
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
    from .. import plot
    from ..follow import Follower, FollowerConfig

    require_rosbags()
    out = os.fspath(out)
    config = FollowerConfig(laser_pose=laser_pose)
    made = not os.path.exists(out)
    writable_dir(out)
    try:
        return _replay_into(os.fspath(bag), out, {"scan": scan, "heading": heading, "target": target,
                                                  "bearing": bearing, "odom": odom, "people": people}, config,
                            planner, gif, plot,
                            Follower, progress)
    except BaseException:
        if made and os.path.isdir(out) and not os.listdir(out):
            os.rmdir(out)
        raise


def _replay_into(bag: str, out: str, topics: dict[str, str | None], config: Any, planner: str, gif: bool,
                 plot: Any, follower_class: Any, progress: Callable[[str, int, int], None] | None) -> dict[str, Any]:
    def tick(what: str, done: int, total: int) -> None:
        if progress is not None:
            progress(what, done, total)

    with BagInputs(bag, topics) as inputs:
        first_target = inputs.first("target")
        frame_id = str(getattr(getattr(first_target, "header", None), "frame_id", "") or "base_link")
        total = inputs.stats.scans_in_bag
        every = max(1, math.ceil(total / GIF_FRAMES)) if gif else 0
        t0 = inputs.first_time("scan")
        with ReplayWriter(out, inputs.format == "ros1", config.window, frame_id, t0) as writer:

            def on_step(inp: ScanInput, cmd: Any, step: Step) -> None:
                writer.write(inp, cmd, step)
                tick("replaying", inputs.stats.messages[topics["scan"] or ""], total)

            steps, snapshots = replay_steps(inputs, follower_class(planner, config), on_step=on_step, every=every,
                                            t0_ns=t0)
            if not steps:
                raise BagError(f"--heading {topics['heading']}: no heading was received at or before any of the "
                               f"{total} scans of {bag}")
        tick("replaying", total, total)
    summary = _summary(bag, planner, inputs, steps, config.heading_threshold_deg)
    try:
        t = np.array([(s.t_ns - t0) / 1e9 for s in steps])
        run = SimpleNamespace(planner=planner, log={"t": t, "desired_heading": np.array([s.heading for s in steps])})
        plot.save_headings(os.path.join(out, "headings.png"), [run], config=config,
                           title=f"{os.path.basename(os.path.normpath(bag))}: commanded heading and |Δγ| per scan")
        if gif:
            plot.save_window_animation(os.path.join(out, "windows.gif"), snapshots,
                                       progress=lambda i, n: tick("drawing", i, n))
        bag_name = "commands.bag" if inputs.format == "ros1" else "commands"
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
