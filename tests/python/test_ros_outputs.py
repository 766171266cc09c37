"""The node's outputs built in place (``atstar.ros.outputs.NodeOutputs``) against the dict writers copied into
rclpy messages (``to_ros(cls, writing.*_to_msg(...))``, the reference): the same bytes once serialized, cycle
after cycle of simulated runs (the message objects reused), and the same errors for a bad command.
(Compared as they arrive: serialized and read back. The serialized bytes themselves are not compared: the
padding after a string is not zeroed by rmw, it holds whatever the buffer held.)"""

from __future__ import annotations

import math

import numpy as np
import pytest
from ros2_helpers import require_ros2

require_ros2()

from diagnostic_msgs.msg import DiagnosticArray  # noqa: E402
from geometry_msgs.msg import Twist, TwistStamped  # noqa: E402
from nav_msgs.msg import OccupancyGrid, Path  # noqa: E402
from rclpy.serialization import deserialize_message, serialize_message  # noqa: E402
from visualization_msgs.msg import MarkerArray  # noqa: E402

import atstar  # noqa: E402
from atstar import sim  # noqa: E402
from atstar.ros import writing  # noqa: E402
from atstar.ros.outputs import NodeOutputs  # noqa: E402
from atstar.ros.rosmsg import to_ros  # noqa: E402


def wire(msg):
    """``msg`` as a subscriber gets it: serialized, then read back (float32 fields rounded)."""
    return deserialize_message(serialize_message(msg), type(msg))


def stamp(ns):
    return {"sec": ns // 10**9, "nanosec": ns % 10**9}


@pytest.fixture(scope="module")
def commands():
    """Commands of three simulated runs (people tracked, plans thinned or not, no plan), in order."""
    out = []
    for name in ("static", "moving", "crossing"):
        run = sim.simulate(name, "atstar", record_inputs=True)
        follower = atstar.Follower()
        for i in run.inputs:
            out.append(follower.step(i["scan"], i["heading"], i["target"], bearing=i["bearing"],
                                     odometry=i["odometry"], dt=i["dt"], detections=i["people"]))
    return out


def test_the_commands_cover_every_marker_and_an_empty_path(commands):
    window = atstar.FollowerConfig().window
    namespaces = {m["ns"] for c in commands for m in writing.markers_to_msg(c, window, "b", 0.0)["markers"]}
    assert namespaces >= {"", "skeleton", "candidates", "connection", "people", "people_velocity", "target"}
    lengths = {len(writing.path_to_msg(c.plan, window)["poses"]) for c in commands}
    assert 0 in lengths and max(lengths) > 20


def test_every_output_is_the_dict_writers_message_on_the_wire(commands):
    out = NodeOutputs()
    window = atstar.FollowerConfig().window
    for k, cmd in enumerate(commands):
        t = 1_700_000_000 * 10**9 + k * 100_000_017
        frame = "base_link" if k % 3 else "/robot/base"
        pairs = [
            (out.twist(cmd), to_ros(Twist, writing.twist_to_msg(cmd))),
            (out.twist(cmd, stamped=True, frame_id=frame, stamp_ns=t),
             to_ros(TwistStamped, writing.twist_stamped_to_msg(cmd, frame, stamp(t)))),
            (out.path(cmd.plan, window, frame, t), to_ros(Path, writing.path_to_msg(cmd.plan, window, frame, stamp(t)))),
            (out.window(cmd.window, window, frame, t),
             to_ros(OccupancyGrid, writing.window_to_msg(cmd.window, window, frame, stamp(t)))),
            (out.markers(cmd, window, frame, t), to_ros(MarkerArray, writing.markers_to_msg(cmd, window, frame,
                                                                                             stamp(t)))),
        ]
        values = {"state": cmd.state, "v": cmd.v, "none": None, "seen": k % 2 == 0, "people": k, "nan": math.nan,
                  f"key_{k % 5}": -0.0}
        pairs.append((out.state(values, t, name="/ns/atstar_follower", level=k % 4, message=cmd.state),
                      to_ros(DiagnosticArray, writing.state_to_msg(values, stamp(t), name="/ns/atstar_follower",
                                                                   level=k % 4, message=cmd.state))))
        for i, (fast, reference) in enumerate(pairs):
            assert wire(fast) == wire(reference), (k, i)
            assert len(serialize_message(fast)) == len(serialize_message(reference))


def test_a_smaller_cycle_after_a_larger_one_leaves_nothing_behind():
    """The pools grow, then a cycle with fewer poses, points and key/values gives exactly its own."""
    out = NodeOutputs()
    window = atstar.FollowerConfig().window
    long_path = np.array([[25.0, c] for c in range(30)])
    assert len(out.path(long_path, window, "b", 1).poses) == 30
    short = out.path(long_path[:3], window, "b", 2)
    assert wire(short) == wire(to_ros(Path, writing.path_to_msg(long_path[:3], window, "b", stamp(2))))
    assert len(out.state({str(i): i for i in range(40)}, 1, name="n", level=0, message="").status[0].values) == 40
    assert [kv.key for kv in out.state({"a": 1}, 2, name="n", level=0, message="").status[0].values] == ["a"]


@pytest.mark.parametrize("command", [(math.nan, 0.0), (0.0, math.inf), ("1", 0.0), (True, 0.0), (1.0,), object()])
def test_a_bad_command_raises_as_the_dict_writer_does(command):
    with pytest.raises((TypeError, ValueError)) as expected:
        writing.twist_to_msg(command)
    with pytest.raises(expected.type, match=f"^{expected.value}$".replace("(", r"\(").replace(")", r"\)")):
        NodeOutputs().twist(command)
    assert NodeOutputs().twist((np.float64(0.5), 2)).angular.z == 2.0
