"""``atstar_sim``: the simulator as a ROS 2 node (rclpy), ``atstar ros2 sim``.

Each cycle it publishes ``/clock`` (rosgraph_msgs/Clock, for ``use_sim_time``),
the odometry, the IMU, the person and the bearing when the camera sees them,
the other lasers' scans (``scan_1``, ... with a rear laser or more mounts),
then the first laser's ``scan`` (the messages of
[`atstar.ros.simio.SensorMessages`][atstar.ros.simio.SensorMessages], stamped with the cycle's simulated
time; run the follower with ``scan_topics`` and ``laser_poses`` to match), and moves the robot with the
``cmd_vel`` it receives. The follower node's ``~/state`` (matched by stamp)
gives what the metrics log (state, branch, headings, the tracked person).

- ``lockstep``: the next cycle starts only when the command (and state) for
  the last scan has arrived, with reliable QoS. A cycle's other inputs are
  published first, and the scan only once the follower's readers have
  acknowledged them (``wait_for_all_acked``): messages on different topics
  may arrive in any order, and a person that came after its scan would go to
  the next one. The follower creates its scan subscriptions last, so that
  its executor takes a cycle's inputs before its scan. So a run over ROS 2
  is deterministic, the same as ``atstar run --as-messages`` with the same
  seed, which the tests check bit for bit. Under Fast DDS the process's
  writers send heartbeats every 2 ms (``fastdds_lockstep.xml``), without
  which an acknowledgement waits a heartbeat period (~1 s). Run the
  follower with ``qos:=reliable`` and ``use_sim_time:=true``.
- free-running: a cycle every ``dt / rate`` seconds of wall time, the robot
  moved by the latest command received; ``qos`` chooses the publishers'
  reliability (sensor_data: best effort).
"""

from __future__ import annotations

import math
import os
import time
from pathlib import Path
from typing import Any, Callable

import rclpy
from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import PointStamped, PoseArray, Twist, TwistStamped
from nav_msgs.msg import Odometry
from rcl_interfaces.msg import ParameterDescriptor
from rclpy.duration import Duration
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import Imu, LaserScan
from std_msgs.msg import Float64

from ..sim import Simulation
from . import messages as m
from .node import sensor_qos
from .rosmsg import to_ros
from .simio import SensorMessages, cycle_from_state, cycle_stamp_ns, scan_topics

__all__ = ["SIM_NODE_NAME", "LockstepTimeout", "SimNode"]

SIM_NODE_NAME = "atstar_sim"
#: How long (s) to wait for the follower to come up by default (a node started at the same time imports
#: numpy, matplotlib and rclpy first).
FIRST_CONTACT_S = 30.0


class LockstepTimeout(TimeoutError):
    """The follower did not answer a scan in time (lockstep)."""


class SimNode(Node):
    """Publishes a [`atstar.sim.Simulation`][atstar.sim.Simulation]'s sensors and moves its robot by ``cmd_vel``.

    ``qos``: "reliable" (lockstep needs it) or "sensor_data"; ``follower_state``:
    the follower's ``~/state`` topic ("" not to read it); ``stamped``: the
    follower publishes TwistStamped; ``timeout``: seconds to wait for an answer.
    """

    def __init__(self, sim: Simulation, *, lockstep: bool = True, qos: str = "reliable",
                 follower_state: str = "atstar_follower/state", stamped: bool = False, timeout: float = 10.0,
                 **kwargs: Any) -> None:
        super().__init__(SIM_NODE_NAME, **kwargs)
        self.declare_parameter("qos", qos, ParameterDescriptor(
            description="the sensors' QoS: sensor_data (best effort) or reliable (lockstep needs it)",
            read_only=True))
        qos = self.get_parameter("qos").value
        if qos not in ("sensor_data", "reliable"):
            raise ValueError(f"qos: expected one of sensor_data, reliable, got {qos!r}")
        if lockstep and qos != "reliable":
            raise ValueError(f"qos: lockstep needs 'reliable', got {qos!r}")
        self.sim, self.lockstep, self.timeout, self.stamped = sim, lockstep, timeout, stamped
        self.sensors = SensorMessages(dt=sim.config.dt)
        q = sensor_qos(qos)
        self.pubs = {"clock": self.create_publisher(Clock, "/clock", QoSProfile(depth=10,
                                                                                 reliability=ReliabilityPolicy.RELIABLE)),
                     "odom": self.create_publisher(Odometry, "odom", q), "imu": self.create_publisher(Imu, "imu", q),
                     "person": self.create_publisher(PointStamped, "person", q),
                     "person_bearing": self.create_publisher(Float64, "person_bearing", q),
                     "people": self.create_publisher(PoseArray, "people", q)}
        self.types = {"odom": Odometry, "imu": Imu, "person": PointStamped, "person_bearing": Float64,
                      "people": PoseArray}
        self.scan_topics = scan_topics(len(sim.config.lasers))  # scan (drives the cycle), scan_1, ...
        for topic in self.scan_topics:
            self.pubs[topic] = self.create_publisher(LaserScan, topic, q)
            self.types[topic] = LaserScan
        self.twists: list[tuple[int | None, float, float]] = []  # (stamp or None, v, omega), as received
        self.create_subscription(TwistStamped if stamped else Twist, "cmd_vel", self._on_twist,
                                 QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE))
        self.states: dict[int, dict[str, str]] = {}
        self.received: list[tuple[int, dict[str, str]]] = []  # every state, for a look afterwards
        self.follower_state = follower_state
        if follower_state:
            latched = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE,
                                 durability=DurabilityPolicy.TRANSIENT_LOCAL)
            self.create_subscription(DiagnosticArray, follower_state, self._on_state, latched)
        self.last = (0.0, 0.0)
        self.planner = "ros2"  # the follower's planner, once its state names it

    def _on_twist(self, msg: Any) -> None:
        twist = msg.twist if self.stamped else msg
        stamp = m.stamp_ns(msg) if self.stamped else None
        self.twists.append((stamp, float(twist.linear.x), float(twist.angular.z)))

    def _on_state(self, msg: Any) -> None:
        values = m.state_values(msg)
        self.states[m.stamp_ns(msg)] = values
        self.received.append((m.stamp_ns(msg), values))
        self.planner = values.get("planner", self.planner)

    def _spin_until(self, done: Callable[[], bool], what: str, timeout: float | None = None) -> None:
        limit = self.timeout if timeout is None else timeout
        deadline = time.monotonic() + limit
        while not done():
            if time.monotonic() > deadline:
                raise LockstepTimeout(f"no {what} within {limit:g} s: is 'atstar ros2 follow' running on the "
                                      "same ROS_DOMAIN_ID, with qos:=reliable (and use_sim_time:=true)?")
            rclpy.spin_once(self, timeout_sec=0.01)

    def wait_for_follower(self, settle: float = 0.3, wait: float = FIRST_CONTACT_S) -> None:
        """Until every sensor publisher has matched the follower's subscription, its command publisher is
        matched (and its state has arrived), then ``settle`` s more; all the while /clock says the first
        cycle's time, so that a follower under use_sim_time has a clock before the first message."""
        t0 = cycle_stamp_ns(self.sim.k, self.sim.config.dt)
        clock = to_ros(Clock, m.clock_to_msg({"sec": t0 // 10**9, "nanosec": t0 % 10**9}))

        def ready() -> bool:
            self.pubs["clock"].publish(clock)
            subs = all(self.pubs[k].get_subscription_count() > 0 for k in self.types)
            return subs and self.count_publishers("cmd_vel") > 0 and (not self.follower_state or bool(self.states))

        self._spin_until(ready, "follower (its scan, imu, odom, person, person_bearing and people subscriptions, cmd_vel "
                         "and state)", wait)
        end = time.monotonic() + settle
        while time.monotonic() < end:
            self.pubs["clock"].publish(clock)
            rclpy.spin_once(self, timeout_sec=0.02)
        self.states.clear()
        self.twists.clear()

    def _publish(self, role: str, value: Any) -> None:
        self.pubs[role].publish(to_ros(self.types[role], value))

    def publish_cycle(self) -> int:
        """Sense and publish one cycle's messages (the scan last); returns the cycle's stamp (ns)."""
        sim = self.sim
        t = cycle_stamp_ns(sim.k, sim.config.dt)
        self.pubs["clock"].publish(to_ros(Clock, m.clock_to_msg({"sec": t // 10**9, "nanosec": t % 10**9})))
        msgs = self.sensors.cycle(sim.sense(), t, self.last)
        sent = []
        for role in ("odom", "imu", "person", "person_bearing", "people", *self.scan_topics[1:]):
            if msgs[role] is not None:
                self._publish(role, msgs[role])
                sent.append(role)
        if self.lockstep:  # every input of the cycle is in the follower's readers before the scan leaves
            for role in sent:
                if not self.pubs[role].wait_for_all_acked(Duration(seconds=self.timeout)):
                    raise LockstepTimeout(f"the follower did not acknowledge {role} within {self.timeout:g} s")
        self.twists.clear()
        self._publish("scan", msgs["scan"])
        return t

    def _answer(self, t: int) -> tuple[float, float] | None:
        for stamp, v, w in self.twists:
            if stamp is None or stamp == t:
                return (v, w)
        return None

    def step_lockstep(self) -> None:
        """One lockstep cycle: publish, wait for the command (and state) of this scan, move."""
        t = self.publish_cycle()
        self._spin_until(lambda: self._answer(t) is not None and (not self.follower_state or t in self.states),
                         f"command for the scan at {t / 1e9:.1f} s")
        v, w = self._answer(t)  # type: ignore[misc]
        self.last = (v, w)
        self.sim.advance(cycle_from_state(self.states.pop(t, {}), v, w))

    def run_free(self, rate: float) -> None:
        """Free-running: a cycle every dt / rate s of wall time, moved by the latest command."""
        period = self.sim.config.dt / rate
        start = time.monotonic()
        t = self.publish_cycle()
        while True:
            next_at = start + (self.sim.k + 1) * period
            while time.monotonic() < next_at:
                rclpy.spin_once(self, timeout_sec=max(0.0, min(0.005, next_at - time.monotonic())))
            if self.twists:
                self.last = self.twists[-1][1:]
            self.sim.advance(cycle_from_state(self.states.pop(t, {}), *self.last))
            if self.sim.done:
                return
            t = self.publish_cycle()


def run_sim(sim: Simulation, *, lockstep: bool, rate: float = 1.0, qos: str = "reliable",
            follower_state: str = "atstar_follower/state", stamped: bool = False, timeout: float = 10.0,
            args: list[str] | None = None, progress: Callable[[int, int], None] | None = None,
            wait: float = FIRST_CONTACT_S) -> Any:
    """Run ``sim`` over ROS 2 to its end; returns its [`atstar.sim.RunResult`][atstar.sim.RunResult]."""
    if not (isinstance(rate, (int, float)) and math.isfinite(rate) and rate > 0):
        raise ValueError(f"--rate: expected a real-time factor > 0, got {rate!r}")
    if lockstep and "FASTRTPS_DEFAULT_PROFILES_FILE" not in os.environ:
        os.environ["FASTRTPS_DEFAULT_PROFILES_FILE"] = str(Path(__file__).with_name("fastdds_lockstep.xml"))
    rclpy.init(args=args)
    try:
        node = SimNode(sim, lockstep=lockstep, qos=qos, follower_state=follower_state, stamped=stamped,
                       timeout=timeout)
    except BaseException:
        rclpy.try_shutdown()
        raise
    try:
        node.wait_for_follower(wait=wait)
        if lockstep:
            while not sim.done:
                node.step_lockstep()
                if progress:
                    progress(sim.k, sim.steps)
        else:
            node.run_free(rate)
    finally:
        node.destroy_node()
        rclpy.try_shutdown()
    return sim.result(node.planner)

