"""The follower node over real DDS: scan-to-cmd_vel latency, and the lockstep simulation's pace.

1. Latency: ``atstar ros2 follow`` in its own process (default parameters: sensor-data QoS); this process
   publishes a scan at 10 Hz and at 40 Hz, with the odometry, IMU and person for each scan half a period
   before it (sensors out of phase), and times each scan's publish to the cmd_vel that answers it, as this
   process's DDS reader received it (rmw's reception stamp; one clock, the system's) and as its Python
   callback saw it (its executor's wake-up included). The robot stands 2 m behind a person, a wall on its right, so every cycle plans.
2. Lockstep: ``atstar ros2 sim --lockstep`` against ``atstar ros2 follow`` on "moving" (200 cycles),
   against the same run in process (``simulate(..., link=MessageLink)``).

    python benchmarks/ros2_latency.py [--scans 400]        (needs atstar[ros2]; prints Markdown tables)

Each part runs on its own ROS_DOMAIN_ID with discovery limited to localhost.
"""

from __future__ import annotations

import argparse
import math
import os
import signal
import subprocess
import sys
import tempfile
import time

import numpy as np


def env(domain: int) -> dict[str, str]:
    return dict(os.environ, ROS_DOMAIN_ID=str(domain), ROS_AUTOMATIC_DISCOVERY_RANGE="LOCALHOST", MPLBACKEND="Agg")


def start(argv: list[str], domain: int, cwd: str) -> subprocess.Popen[bytes]:
    return subprocess.Popen([sys.executable, "-m", "atstar", *argv], env=env(domain), cwd=cwd,
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)


def stop(proc: subprocess.Popen[bytes]) -> None:
    proc.send_signal(signal.SIGINT)
    proc.wait(timeout=20)


def latency(rate: float, scans: int, domain: int, cwd: str) -> tuple[list[float], list[float], list[float]]:
    """(latencies ms at DDS reception, latencies ms as this process's Python callback saw them, the node's own
    time from the scan callback to the cmd_vel publish ms) of ``scans`` scans at ``rate`` Hz.

    The first is the scan's publish (system clock) to the cmd_vel's reception by this process's DDS reader
    (the ``received_timestamp`` rmw stamps on arrival, the same clock): the node's latency, without the
    time this process's executor takes to wake up and run its callback (rclpy's single-threaded executor
    rebuilds its wait set at each spin, up to about a millisecond here), which the second includes."""
    import rclpy
    from diagnostic_msgs.msg import DiagnosticArray
    from geometry_msgs.msg import PointStamped, Twist
    from nav_msgs.msg import Odometry
    from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy, qos_profile_sensor_data
    from sensor_msgs.msg import Imu, LaserScan

    import atstar
    from atstar import ros
    from atstar.ros.rosmsg import to_ros

    follower = start(["ros2", "follow"], domain, cwd)
    context = rclpy.Context()
    rclpy.init(context=context, domain_id=domain)
    node = rclpy.create_node("atstar_bench", context=context)
    from rclpy.executors import SingleThreadedExecutor

    executor = SingleThreadedExecutor(context=context)
    executor.add_node(node)
    q = qos_profile_sensor_data
    pubs = {"odom": node.create_publisher(Odometry, "odom", q), "imu": node.create_publisher(Imu, "imu", q),
            "person": node.create_publisher(PointStamped, "person", q), "scan": node.create_publisher(LaserScan, "scan", q)}
    answers: list[tuple[float, int]] = []  # (this process's callback time, DDS reception time ns)
    steps: list[float] = []
    node.create_subscription(Twist, "cmd_vel",
                             lambda m, info: answers.append((time.perf_counter(), info["received_timestamp"])),
                             QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE))
    latched = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.TRANSIENT_LOCAL)

    def on_state(msg):
        v = ros.state_values(msg)
        if "scan_to_cmd_us" in v:
            steps.append(float(v["scan_to_cmd_us"]) / 1e3)

    node.create_subscription(DiagnosticArray, "atstar_follower/state", on_state, latched)
    deadline = time.monotonic() + 30
    while not all(p.get_subscription_count() for p in pubs.values()) or node.count_publishers("cmd_vel") == 0:
        executor.spin_once(timeout_sec=0.05)
        if time.monotonic() > deadline:
            raise RuntimeError("the follower node did not come up")
    executor.spin_once(timeout_sec=0.5)
    ranges = np.full(361, 6.0)
    ranges[170:191] = 2.0
    ranges[40:80] = 2.5
    scan = atstar.Scan(ranges, -math.pi / 2, math.pi / 360, 0.05, 8.0)
    period = 1.0 / rate
    sent: list[tuple[float, int]] = []
    got: list[tuple[float, int]] = []
    t0 = time.monotonic_ns()
    for k in range(scans + 20):  # the first 20 warm up
        t_ns = t0 + int(k * period * 1e9)
        stamp = {"sec": t_ns // 10**9, "nanosec": t_ns % 10**9}
        msgs = {"scan": to_ros(LaserScan, ros.scan_to_msg(scan, "laser", stamp))}
        answers.clear()
        before, before_ns = time.perf_counter(), time.time_ns()
        pubs["scan"].publish(msgs["scan"])
        until = before + period
        while not answers and time.perf_counter() < until:
            executor.spin_once(timeout_sec=0.0005)
        if answers and k >= 20:
            sent.append((before, before_ns))
            got.append(answers[0])
        # the odometry, IMU and person of the next scan half a period before it, as sensors out of phase
        while time.perf_counter() < before + period / 2:
            executor.spin_once(timeout_sec=0.001)
        t_next = t0 + int((k + 1) * period * 1e9)
        nstamp = {"sec": t_next // 10**9, "nanosec": t_next % 10**9}
        pubs["odom"].publish(to_ros(Odometry, ros.odometry_to_msg((0.0, 0.0, 0.0), "odom", "base_link", nstamp)))
        pubs["imu"].publish(to_ros(Imu, ros.imu_to_msg(0.0, "imu_link", nstamp)))
        pubs["person"].publish(to_ros(PointStamped, ros.point_to_msg((2.0, 0.0), "base_link", nstamp)))
        while time.perf_counter() < until:
            executor.spin_once(timeout_sec=max(0.0, min(0.002, until - time.perf_counter())))
    executor.shutdown()
    node.destroy_node()
    rclpy.try_shutdown(context=context)
    stop(follower)
    at_reader = [(g[1] - s[1]) / 1e6 for s, g in zip(sent, got)]
    at_callback = [(g[0] - s[0]) * 1e3 for s, g in zip(sent, got)]
    return at_reader, at_callback, steps[20:]


def lockstep(domain: int, cwd: str) -> tuple[float, float, int]:
    """(seconds over ROS 2, seconds in process, cycles) of "moving"."""
    from atstar import sim
    from atstar.ros.simio import MessageLink

    follower = start(["ros2", "follow", "--ros-args", "-p", "qos:=reliable", "-p", "use_sim_time:=true"], domain, cwd)
    began = time.perf_counter()
    done = subprocess.run([sys.executable, "-m", "atstar", "ros2", "sim", "--scenario", "moving", "--lockstep",
                           "--out", os.path.join(cwd, "lockstep"), "--json"], env=env(domain), cwd=cwd,
                          capture_output=True, text=True)
    over_ros = time.perf_counter() - began
    stop(follower)
    if done.returncode:
        raise RuntimeError(done.stderr[-2000:])
    began = time.perf_counter()
    run = sim.simulate("moving", "atstar", seed=0, link=MessageLink)
    return over_ros, time.perf_counter() - began, run.metrics["cycles"]


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scans", type=int, default=400, help="scans timed per rate (default: 400)")
    args = parser.parse_args()
    base = 30 + os.getpid() % 50
    with tempfile.TemporaryDirectory() as tmp:
        print(f"load average (1, 5, 15 min) {os.getloadavg()} on {os.cpu_count()} cores")
        print()
        print("| rate | scans answered | latency median ms | p99 ms | max ms | seen by this process's callback: "
              "median / p99 ms | in the node (callback to publish) median ms |")
        print("|---|---|---|---|---|---|---|")
        for i, rate in enumerate((10.0, 40.0)):
            ms, seen, steps = latency(rate, args.scans, base + i, tmp)
            a, b = np.array(ms), np.array(seen)
            print(f"| {rate:g} Hz | {len(a)}/{args.scans} | {np.median(a):.3f} | {np.percentile(a, 99):.3f} | "
                  f"{a.max():.3f} | {np.median(b):.3f} / {np.percentile(b, 99):.3f} | {np.median(steps):.3f} |")
        over_ros, in_process, cycles = lockstep(base + 2, tmp)
        print()
        print("| moving, 200 cycles (20 s simulated) | seconds | cycles/s | x real time |")
        print("|---|---|---|---|")
        for what, s in (("atstar ros2 sim --lockstep + atstar ros2 follow (wall time of the sim command)", over_ros),
                        ("simulate(..., link=MessageLink), in process", in_process)):
            print(f"| {what} | {s:.2f} | {cycles / s:.0f} | {cycles * 0.1 / s:.1f} |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
