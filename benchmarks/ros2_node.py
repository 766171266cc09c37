"""The follower node's scan callback in this process, stage by stage: where the time from a scan's arrival to
the ``cmd_vel`` publish goes, and what the node does after it (state, path, window, markers).

The node (``atstar.ros.node.FollowerNode``, default parameters) is built in this process and its
subscription callbacks are called directly with rclpy messages built beforehand, as the executor would call
them: per cycle the odometry, IMU and person (a PointStamped in the base frame, 2 m ahead), then the scan
(361 beams, a wall on the robot's right, so that every cycle plans), 0.1 s of stamps apart. No DDS wait is
timed: what is left is the node's own work (benchmarks/ros2_latency.py measures it over DDS). With
``--subscribed``, a second node subscribes to every output (as RViz and a diagnostics aggregator would);
without it only ``cmd_vel`` and ``~/state`` have a subscriber (as in benchmarks/ros2_latency.py).

    python benchmarks/ros2_node.py [--cycles 400] [--subscribed] [--profile]     (needs atstar[ros2])

Stages (median µs per cycle): ``check_scan`` (the scan's checks and its Scan), ``step`` (Follower.step),
``inputs other`` (the rest of FollowerInputs.on_scan: stamps, odometry at the stamp, the person, the
inputs), ``cmd_vel`` (building and publishing the Twist), ``to cmd_vel`` (callback entry to the publish's
return: the node's share of the latency), then each output after it and the callback's total; then the
same steps replayed on a fresh follower (back to back, and 10 ms apart), and Python's garbage collections
during the timed cycles.
"""

from __future__ import annotations

import argparse
import cProfile
import gc
import math
import os
import pstats
import sys
import time
from functools import partial
from typing import Any

import numpy as np


class _Proxy:
    """A publisher whose ``publish`` records when it returned (``marks[name]``)."""

    def __init__(self, pub: Any, name: str, marks: dict[str, float]) -> None:
        self._pub, self._name, self._marks = pub, name, marks

    def publish(self, msg: Any) -> None:
        self._pub.publish(msg)
        self._marks[self._name] = time.perf_counter()

    def __getattr__(self, name: str) -> Any:
        return getattr(self._pub, name)


def messages(cycles: int) -> list[dict[str, Any]]:
    """Per cycle the rclpy messages (odom, imu, person, scan), stamps 0.1 s apart."""
    from geometry_msgs.msg import PointStamped
    from nav_msgs.msg import Odometry
    from sensor_msgs.msg import Imu, LaserScan

    import atstar
    from atstar import ros
    from atstar.ros.rosmsg import to_ros

    ranges = np.full(361, 6.0)
    ranges[170:191] = 2.0
    ranges[40:80] = 2.5
    scan = atstar.Scan(ranges, -math.pi / 2, math.pi / 360, 0.05, 8.0)
    out = []
    t0 = 1_000 * 10**9
    for k in range(cycles):
        t = t0 + k * 100_000_000
        stamp = {"sec": t // 10**9, "nanosec": t % 10**9}
        out.append({"odom": to_ros(Odometry, ros.odometry_to_msg((0.0, 0.0, 0.0), "odom", "base_link", stamp)),
                    "imu": to_ros(Imu, ros.imu_to_msg(0.0, "imu_link", stamp)),
                    "person": to_ros(PointStamped, ros.point_to_msg((2.0, 0.0), "base_link", stamp)),
                    "scan": to_ros(LaserScan, ros.scan_to_msg(scan, "laser", stamp))})
    return out


class _Collections:
    """Python's garbage collections while ``timing`` is set: per generation, each one's duration (µs)."""

    def __init__(self) -> None:
        self.timing = False
        self.spans: dict[int, list[float]] = {0: [], 1: [], 2: []}
        self._began = 0.0

    def __call__(self, phase: str, info: dict[str, Any]) -> None:
        if phase == "start":
            self._began = time.perf_counter()
        elif self.timing:
            self.spans[info["generation"]].append((time.perf_counter() - self._began) * 1e6)


def run(cycles: int, subscribed: bool, profile: bool) -> dict[str, list[float]]:
    import rclpy
    from diagnostic_msgs.msg import DiagnosticArray
    from geometry_msgs.msg import Twist
    from nav_msgs.msg import OccupancyGrid, Path
    from rclpy.executors import SingleThreadedExecutor
    from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
    from visualization_msgs.msg import MarkerArray

    import atstar.ros.inputs as inputs_module
    from atstar.ros.node import FollowerNode

    context = rclpy.Context()
    rclpy.init(context=context, domain_id=90 + os.getpid() % 10)
    node = FollowerNode(context=context)
    node.trigger_configure()
    node.trigger_activate()
    other = rclpy.create_node("atstar_bench", context=context)
    reliable = QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE)
    latched = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.TRANSIENT_LOCAL)
    outputs = [(Twist, "cmd_vel", reliable), (DiagnosticArray, "atstar_follower/state", latched)]
    if subscribed:
        outputs += [(Path, "atstar_follower/path", reliable), (OccupancyGrid, "atstar_follower/window", reliable),
                    (MarkerArray, "atstar_follower/markers", reliable)]
    for kind, topic, qos in outputs:
        other.create_subscription(kind, topic, lambda msg: None, qos)
    executor = SingleThreadedExecutor(context=context)
    executor.add_node(other)
    deadline = time.monotonic() + 20
    want = {"cmd_vel": 1, "state": 1, "path": int(subscribed), "window": int(subscribed), "markers": int(subscribed)}
    while any(node._pubs[k].get_subscription_count() < n for k, n in want.items()):
        executor.spin_once(timeout_sec=0.05)
        if time.monotonic() > deadline:
            raise RuntimeError("the subscriptions did not match")

    marks: dict[str, float] = {}
    node._pubs = {k: _Proxy(p, k, marks) for k, p in node._pubs.items()}
    feeds = {k: node._feed(f"on_{k}") for k in ("odom", "imu", "person")}
    on_scan = node._guarded(partial(node._on_scan, laser=0))
    inputs = node.inputs
    assert inputs is not None
    spent = {"step": 0.0, "check_scan": 0.0, "on_scan": 0.0}
    # the scan's checks: check_scan (main before 2026-12-25's fast paths; its stamp then parsed again, counted
    # in "inputs other"), or _scan_with_stamp (both at once)
    checks = "_scan_with_stamp" if hasattr(inputs_module, "_scan_with_stamp") else "check_scan"
    step, check_scan, inner_on_scan = inputs.follower.step, getattr(inputs_module, checks), inputs.on_scan

    given: list[tuple[Any, Any]] = []  # each step's arguments, replayed on a fresh follower after the run

    def timed(fn: Any, key: str) -> Any:
        def call(*args: Any, **kwargs: Any) -> Any:
            if key == "step":
                given.append((args, kwargs))
            t = time.perf_counter()
            try:
                return fn(*args, **kwargs)
            finally:
                spent[key] += time.perf_counter() - t
        return call

    inputs.follower.step = timed(step, "step")
    setattr(inputs_module, checks, timed(check_scan, "check_scan"))
    inputs.on_scan = timed(inner_on_scan, "on_scan")  # type: ignore[method-assign]
    stages: dict[str, list[float]] = {k: [] for k in (
        "odom + imu + person callbacks", "check_scan", "step", "inputs other", "cmd_vel", "to cmd_vel", "state",
        "path", "window", "markers", "after cmd_vel", "scan callback total")}
    msgs = messages(cycles + 20)
    profiler = cProfile.Profile() if profile else None
    collections = _Collections()
    gc.callbacks.append(collections)
    for k, cycle in enumerate(msgs):
        if k == 20:
            collections.timing = True
            if profiler is not None:
                profiler.enable()
        for key in spent:
            spent[key] = 0.0
        marks.clear()
        t0 = time.perf_counter()
        for key in ("odom", "imu", "person"):
            feeds[key](cycle[key])
        t1 = time.perf_counter()
        on_scan(cycle["scan"])
        t2 = time.perf_counter()
        executor.spin_once(timeout_sec=0.0)  # the other node takes what came
        if k < 20:
            continue
        if "cmd_vel" not in marks:
            raise RuntimeError(f"cycle {k}: no cmd_vel published (state {node._last and node._last.state})")
        before = spent["on_scan"] - spent["step"] - spent["check_scan"]
        us = 1e6
        stages["odom + imu + person callbacks"].append((t1 - t0) * us)
        stages["check_scan"].append(spent["check_scan"] * us)
        stages["step"].append(spent["step"] * us)
        stages["inputs other"].append(before * us)
        stages["to cmd_vel"].append((marks["cmd_vel"] - t1) * us)
        stages["cmd_vel"].append((marks["cmd_vel"] - t1 - spent["on_scan"]) * us)  # with the callback's own calls
        last = marks["cmd_vel"]
        for name in ("state", "path", "window", "markers"):
            if name in marks:
                stages[name].append((marks[name] - last) * us)
                last = marks[name]
        stages["after cmd_vel"].append((t2 - marks["cmd_vel"]) * us)
        stages["scan callback total"].append((t2 - t1) * us)
    collections.timing = False
    gc.callbacks.remove(collections)
    for generation, spans in collections.spans.items():
        stages[f"garbage collections of generation {generation} (each)"] = spans
    if profiler is not None:
        profiler.disable()
        pstats.Stats(profiler, stream=sys.stderr).sort_stats("tottime").print_stats(30)
    # the same steps again on a fresh follower of the same configuration, back to back, nothing else between
    fresh = type(inputs.follower)(node._values["planner"], inputs.follower.config)
    alone = []
    for k, (args, kwargs) in enumerate(given):
        t = time.perf_counter()
        fresh.step(*args, **kwargs)
        if k >= 20:
            alone.append((time.perf_counter() - t) * 1e6)
    stages["step alone (the same inputs, a fresh follower, back to back)"] = alone
    fresh, paced = type(inputs.follower)(node._values["planner"], inputs.follower.config), []
    for k, (args, kwargs) in enumerate(given):
        time.sleep(0.01)  # the machine's other work between steps, as between scans
        t = time.perf_counter()
        fresh.step(*args, **kwargs)
        if k >= 20:
            paced.append((time.perf_counter() - t) * 1e6)
    stages["step alone, 10 ms apart"] = paced
    executor.shutdown()
    other.destroy_node()
    node.destroy_node()
    rclpy.try_shutdown(context=context)
    return stages


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cycles", type=int, default=400, help="cycles timed (default: 400, after 20 of warm-up)")
    parser.add_argument("--subscribed", action="store_true", help="every output has a subscriber")
    parser.add_argument("--profile", action="store_true", help="cProfile the timed cycles (to stderr)")
    args = parser.parse_args()
    import atstar

    print(f"atstar from {os.path.dirname(atstar.__file__)}; load average (1, 5, 15 min) {os.getloadavg()} on "
          f"{os.cpu_count()} cores; {args.cycles} cycles, outputs subscribed: "
          f"{'all' if args.subscribed else 'cmd_vel and state'}")
    print()
    stages = run(args.cycles, args.subscribed, args.profile)
    print("| stage | median µs | p90 µs | max µs | cycles |")
    print("|---|---:|---:|---:|---:|")
    for name, values in stages.items():
        if values:
            a = np.array(values)
            print(f"| {name} | {np.median(a):.0f} | {np.percentile(a, 90):.0f} | {a.max():.0f} | {len(a)} |")
        else:
            print(f"| {name} | none | | | 0 |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
