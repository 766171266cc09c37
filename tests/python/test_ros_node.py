"""The follower node in this process (rclpy, one executor for it and a test node, its own domain): a cycle
that raises does not end it; a scan early for its odometry waits for it at most ``odom_wait``."""

from __future__ import annotations

import math

import numpy as np
import pytest
from ros2_helpers import RosNode, new_domain, require_ros2

require_ros2()

from diagnostic_msgs.msg import DiagnosticArray  # noqa: E402
from geometry_msgs.msg import Twist  # noqa: E402
from nav_msgs.msg import Odometry  # noqa: E402
from rclpy.parameter import Parameter  # noqa: E402
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy  # noqa: E402
from sensor_msgs.msg import Imu, LaserScan  # noqa: E402

import atstar  # noqa: E402
from atstar import ros  # noqa: E402
from atstar.ros import messages  # noqa: E402
from atstar.ros.rosmsg import to_ros  # noqa: E402

RELIABLE = QoSProfile(depth=50, reliability=ReliabilityPolicy.RELIABLE)
LATCHED = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.TRANSIENT_LOCAL)
MS = 1_000_000


def level(value) -> int:
    """A DiagnosticStatus level (a byte in rclpy) as an int."""
    return value[0] if isinstance(value, bytes) else int(value)


class Bench:
    """The follower node and a test robot in one executor of this process."""

    def __init__(self, **params) -> None:
        from atstar.ros.node import FollowerNode

        self.test = RosNode(new_domain(), "atstar_node_test")
        params = {"qos": "reliable", "stale_timeout": 5.0, **params}  # a loaded machine is slow: nothing goes stale
        overrides = [Parameter(k, value=v) for k, v in params.items()]
        self.node = FollowerNode(context=self.test.context, parameter_overrides=overrides)
        self.test.executor.add_node(self.node)
        from rclpy.lifecycle import TransitionCallbackReturn

        assert self.node.trigger_configure() == TransitionCallbackReturn.SUCCESS
        assert self.node.trigger_activate() == TransitionCallbackReturn.SUCCESS
        nd = self.test.node
        self.pubs = {"scan": nd.create_publisher(LaserScan, "scan", RELIABLE),
                     "imu": nd.create_publisher(Imu, "imu", RELIABLE),
                     "odom": nd.create_publisher(Odometry, "odom", RELIABLE)}
        self.twists: list = []
        self.states: list = []
        nd.create_subscription(Twist, "cmd_vel", self.twists.append, RELIABLE)
        nd.create_subscription(DiagnosticArray, "atstar_follower/state",
                               lambda m: self.states.append(ros.state_values(m) | {"_message": m.status[0].message,
                                                                                   "_level": level(m.status[0].level)}),
                               LATCHED)
        self.test.spin_until(lambda: all(p.get_subscription_count() for p in self.pubs.values()), 20,
                             "the node's subscriptions")
        ranges = np.full(361, 6.0)
        ranges[170:191] = 2.0
        self.scan = atstar.Scan(ranges, -math.pi / 2, math.pi / 360, 0.05, 8.0)

    def send(self, topic: str, msg) -> None:
        kind = {"scan": LaserScan, "imu": Imu, "odom": Odometry}[topic]
        self.pubs[topic].publish(to_ros(kind, msg))
        self.test.spin_for(0.02)

    def cycle(self, t_ns: int, x: float = 0.0) -> None:
        stamp = {"sec": t_ns // 10**9, "nanosec": t_ns % 10**9}
        self.send("odom", ros.odometry_to_msg((x, 0.0, 0.0), "odom", "base_link", stamp))
        self.send("imu", ros.imu_to_msg(0.0, "imu_link", stamp))
        self.send("scan", ros.scan_to_msg(self.scan, "laser", stamp))

    def wait_state(self, what: str, ok=lambda s: "branch" in s) -> dict:
        """The latest ``~/state`` for which ``ok`` holds (default: a stepped cycle's), waiting for one."""
        return self.test.spin_until(lambda: next((s for s in reversed(self.states) if ok(s)), None), 5, what)

    def close(self) -> None:
        self.test.executor.remove_node(self.node)
        self.node.destroy_node()
        self.test.close()


@pytest.fixture
def bench():
    made: list[Bench] = []

    def make(**params):
        made.append(Bench(**params))
        return made[-1]

    yield make
    for b in made:
        b.close()


def test_a_step_that_raises_is_a_zero_command_and_an_error_then_the_node_goes_on(bench):
    b = bench()
    t0 = 5 * 10**9
    b.cycle(t0)
    b.test.spin_until(lambda: b.twists, 5, "a command")
    real_step = b.node.follower.step

    def broken(*args, **kwargs):
        raise ZeroDivisionError("a bug in the follower")

    b.node.follower.step = broken
    b.states.clear()
    b.twists.clear()
    b.cycle(t0 + 100 * MS)
    state = b.wait_state("the error state", lambda s: s["state"] == "error")
    assert state["state"] == "error" and state["_level"] == messages.ERROR
    assert "ZeroDivisionError: a bug in the follower" in state["_message"]
    assert state["errors"] == "1" and "ZeroDivisionError" in state["last_error"]
    assert [(t.linear.x, t.angular.z) for t in b.twists] == [(0.0, 0.0)]
    b.node.follower.step = real_step
    b.states.clear()
    b.cycle(t0 + 200 * MS)
    after = b.wait_state("stepped cycle")
    assert after["state"] not in ("error", "stale")  # stepped: the next cycle goes on


def test_a_callback_that_raises_outside_the_step_is_an_error_and_the_node_goes_on(bench):
    """The node's own guard (not the inputs' step guard): a subscription callback that raises — here the
    odometry's — gives a zero command and an ERROR naming it, and the next messages go on; so does a
    failure whose zero command cannot be published."""
    b = bench()
    t0 = 5 * 10**9
    b.cycle(t0)
    b.test.spin_until(lambda: b.twists, 5, "a command")
    inputs = b.node.inputs

    def broken(*args, **kwargs):
        raise RuntimeError("the odometry callback broke")

    inputs.on_odom = broken
    b.states.clear()
    b.twists.clear()
    b.send("odom", ros.odometry_to_msg((0.0, 0.0, 0.0), "odom", "base_link", {"sec": 5, "nanosec": 100 * MS}))
    state = b.wait_state("the error state", lambda s: s["state"] == "error")
    assert "RuntimeError: the odometry callback broke" in state["_message"] and state["_level"] == messages.ERROR
    b.test.spin_until(lambda: b.twists, 5, "the zero command")
    assert (b.twists[-1].linear.x, b.twists[-1].angular.z) == (0.0, 0.0)
    real_twist = b.node._publish_twist

    def no_twist(*args, **kwargs):
        raise OSError("the publisher is gone")

    b.node._publish_twist = no_twist  # the zero command itself fails: logged, the node still stands
    b.send("odom", ros.odometry_to_msg((0.0, 0.0, 0.0), "odom", "base_link", {"sec": 5, "nanosec": 150 * MS}))
    b.node._publish_twist = real_twist
    del inputs.on_odom
    b.states.clear()
    b.cycle(t0 + 300 * MS)
    after = b.wait_state("stepped cycle")
    assert after["state"] not in ("error", "stale")


def test_odometry_whose_difference_overflows_is_dropped_and_the_node_goes_on(bench):
    b = bench()
    t0 = 5 * 10**9
    b.cycle(t0, x=1e308)
    b.cycle(t0 + 100 * MS, x=-1e308)  # both finite: the difference is -inf
    b.cycle(t0 + 200 * MS, x=0.0)
    last = b.wait_state("a stepped cycle after two dropped odometry messages",
                        lambda s: "branch" in s and s.get("dropped_odom") == "2")
    assert last["errors"] == "0" and "1e+308" in last["last_dropped"]
    assert not [s for s in b.states if s["state"] == "error"]


def test_a_scan_early_for_its_odometry_waits_for_it_at_most_odom_wait(bench):
    b = bench(odom_wait=0.3)
    t0 = 5 * 10**9
    b.cycle(t0)
    b.wait_state("the first cycle")
    b.test.spin_until(lambda: b.twists, 5, "the first command")
    stamp = {"sec": 5, "nanosec": 50 * MS}
    b.twists.clear()
    b.send("scan", ros.scan_to_msg(b.scan, "laser", stamp))  # stamped after the newest odometry: it waits
    b.test.spin_for(0.1)
    assert not b.twists, b.states
    b.send("odom", ros.odometry_to_msg((0.1, 0.0, 0.0), "odom", "base_link", {"sec": 5, "nanosec": 100 * MS}))
    b.test.spin_until(lambda: b.twists, 2, "the command of the scan that waited")
    b.test.spin_until(lambda: "given_odometry" in b.states[-1], 2, "its state")
    assert b.states[-1]["odom_late"] == "0" and b.states[-1]["given_odometry"] == "True"
    b.twists.clear()
    b.send("scan", ros.scan_to_msg(b.scan, "laser", {"sec": 5, "nanosec": 200 * MS}))  # no odometry comes
    b.test.spin_for(0.15)
    assert not b.twists, b.states
    b.test.spin_until(lambda: b.twists, 2, "the command after odom_wait")
    b.test.spin_until(lambda: b.states[-1].get("odom_late") == "1", 2, "odom_late counted")
    assert "branch" in b.states[-1]


def test_a_follower_parameter_changed_at_run_time_keeps_the_inputs_flowing(bench):
    b = bench()
    t0 = 5 * 10**9
    b.cycle(t0)
    b.wait_state("the first cycle")
    assert b.node.set_parameters([Parameter("v_max", value=1.0)])[0].successful
    for k in range(1, 4):
        b.cycle(t0 + k * 100 * MS)
    b.test.spin_until(lambda: b.node.follower.config.v_max == 1.0 and "branch" in b.states[-1], 5,
                      "cycle of the new follower")
    assert b.states[-1]["state"] != "stale"  # its odometry and IMU reach the new follower's inputs


def test_path_window_and_markers_are_built_only_for_a_subscriber(bench):
    """Nobody subscribed: neither built nor published (the state is, always); a subscriber to the markers
    gets them, each cycle, and the path and window are still left out."""
    from collections import Counter

    from visualization_msgs.msg import MarkerArray

    b = bench()
    built: Counter[str] = Counter()
    def counting(name):
        build = getattr(b.node.outputs, name)

        def counted(*args):
            built[name] += 1
            return build(*args)

        return counted

    for name in ("path", "window", "markers"):
        setattr(b.node.outputs, name, counting(name))
    t0 = 5 * 10**9
    for k in range(3):
        b.cycle(t0 + k * 100 * MS)
    b.test.spin_until(lambda: sum("branch" in s for s in b.states) >= 3, 5, "three stepped cycles")
    assert built == Counter()
    got: list = []
    b.test.node.create_subscription(MarkerArray, "atstar_follower/markers", got.append, RELIABLE)
    b.test.spin_until(lambda: b.node.count_subscribers("/atstar_follower/markers"), 10, "the markers' subscriber")
    for k in range(3, 6):
        b.cycle(t0 + k * 100 * MS)
    b.test.spin_until(lambda: len(got) >= 3, 5, "three marker arrays")
    assert built["markers"] >= 3 and built["path"] == built["window"] == 0
    assert got[-1].markers[0].action == 3 and got[-1].markers[0].header.frame_id == "base_link"
