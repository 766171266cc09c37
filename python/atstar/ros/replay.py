"""The follower replayed on a recorded bag: what ``atstar replay`` does, callable from Python
([`replay()`][replay]).

A replay does what the follower node does: the bag's messages go to the
node's [`FollowerInputs`][atstar.ros.inputs.FollowerInputs] in the order of their
header stamps (a message without a header, std_msgs/Float64, by its receive
time; at one stamp a cycle's other inputs before its scan), each received at
its stamp ([`replay_cycles()`][replay_cycles]). A bag is all there, so nothing
waits: the odometry is interpolated to each scan's stamp, a person carried
from its stamp to the scan's, and the receive times' jitter of a real
recording changes nothing. The robot's motion between two scans is what its
odometry says (``odom``), never what atstar commands; without odometry it is
taken to stand. Bags are read by [`atstar.ros.bagfile`][atstar.ros.bagfile],
the pictures drawn by [`atstar.ros.replay_figures`][atstar.ros.replay_figures].
"""

from __future__ import annotations

import csv
import json
import math
import os
from collections import Counter
from collections.abc import Iterable, Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Callable

import numpy as np

from .._files import open_replacing
from .._paths import writable_dir
from ..sim import Cycle
from ..stats import heading_change_stats
from .bagfile import BagError, BagReader, CommandBag, _remove_path, require_rosbags
from .fields import stamp_to_msg
from .inputs import STALE_S, FollowerInputs  # STALE_S: the node's rule, the same here
from .reading import frame_of
from .replay_figures import save_figures
from .writing import path_to_msg, twist_to_msg

__all__ = ["GIF_FRAMES", "OUTPUT_FILES", "STALE_S", "ReplayWriter", "Step", "replay", "replay_cycles", "replay_steps"]


#: At most this many frames in the GIF of the windows (every n-th scan).
GIF_FRAMES = 100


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


# ---------------------------------------------------------------------------
# The outputs
# ---------------------------------------------------------------------------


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


# ---------------------------------------------------------------------------
# The command
# ---------------------------------------------------------------------------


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
