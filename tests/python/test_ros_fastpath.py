"""The readers' fast paths for rclpy's message classes (attribute access, the stamp read once) against the
generic path (fields by path, for dicts, namespaces and rosbags' classes): the same values, and the same
exception (type and message) for a bad message, on hand-picked and on seeded random messages."""

from __future__ import annotations

import array
import math
import random

import numpy as np
import pytest
from ros2_helpers import require_ros2

require_ros2()

from geometry_msgs.msg import PointStamped, Pose, PoseArray, PoseStamped  # noqa: E402
from nav_msgs.msg import Odometry  # noqa: E402
from sensor_msgs.msg import Imu, LaserScan  # noqa: E402

import atstar  # noqa: E402
from atstar.ros import fields, reading  # noqa: E402
from atstar.ros.rosmsg import to_ros  # noqa: E402


def as_dict(msg):
    """An rclpy message as nested dicts (what the generic path reads), arrays as they are."""
    if not hasattr(type(msg), "get_fields_and_field_types"):
        return msg
    out = {}
    for name in msg.get_fields_and_field_types():
        value = getattr(msg, name)
        out[name] = [as_dict(v) for v in value] if isinstance(value, list) else as_dict(value)
    return out


def outcome(fn, *args):
    """What ``fn(*args)`` gives: ("ok", value) or ("raised", type, message)."""
    try:
        value = fn(*args)
    except (TypeError, ValueError) as exc:
        return ("raised", type(exc).__name__, str(exc))
    if isinstance(value, atstar.Scan):
        return ("ok", "Scan", value.ranges.dtype, value.ranges.shape, value.ranges.tobytes(), value.angle_min,
                value.angle_increment, value.range_min, value.range_max,
                [type(getattr(value, k)) for k in ("angle_min", "angle_increment", "range_min", "range_max")])
    if isinstance(value, tuple) and value and isinstance(value[0], atstar.Scan):
        return ("ok", outcome(lambda: value[0])[1:], value[1])
    return ("ok", value, [type(v) for v in value] if isinstance(value, tuple) else type(value))


def same(fn, msg, *args):
    """Whether ``fn`` gives the same for the rclpy message and for its dict (an error naming the
    message's type names the dict's)."""
    a, b = outcome(fn, msg, *args), outcome(fn, as_dict(msg), *args)
    if a[0] == b[0] == "raised":
        a = (*a[:2], a[2].replace(f"got {type(msg).__name__}", "got dict"))
    return a == b


def scan_msg(**fields_):
    ranges = np.full(361, 6.0)
    ranges[170:191] = 2.0
    ranges[5] = np.nan
    ranges[6] = np.inf
    msg = to_ros(LaserScan, atstar.ros.scan_to_msg(atstar.Scan(ranges, -math.pi / 2, math.pi / 360, 0.05, 8.0),
                                                     "laser", {"sec": 12, "nanosec": 345}))
    for key, value in fields_.items():
        if key in ("sec", "nanosec"):
            setattr(msg.header.stamp, key, value)
        else:
            setattr(msg, key, value)
    return msg


def odom_msg(x=1.0, y=2.0, q=(0.0, 0.0, 0.6, 0.8), rates=(0.5, 0.0, 0.0, 0.0, 0.0, 0.1), sec=3, nanosec=4):
    msg = Odometry()
    msg.header.stamp.sec, msg.header.stamp.nanosec = sec, nanosec
    msg.header.frame_id = "odom"
    msg.pose.pose.position.x, msg.pose.pose.position.y = x, y
    o = msg.pose.pose.orientation
    o.x, o.y, o.z, o.w = q
    lin, ang = msg.twist.twist.linear, msg.twist.twist.angular
    lin.x, lin.y, lin.z, ang.x, ang.y, ang.z = rates
    return msg


def imu_msg(q=(0.0, 0.0, 0.6, 0.8), cov0=0.0, sec=3, nanosec=4):
    msg = Imu()
    msg.header.stamp.sec, msg.header.stamp.nanosec = sec, nanosec
    o = msg.orientation
    o.x, o.y, o.z, o.w = q
    msg.orientation_covariance[0] = cov0
    return msg


SCANS = [scan_msg(), scan_msg(range_max=0.0), scan_msg(range_max=-0.0), scan_msg(range_max=math.inf),
         scan_msg(range_min=0.0), scan_msg(angle_increment=-math.pi / 360), scan_msg(angle_min=math.nan),
         scan_msg(angle_increment=0.0), scan_msg(angle_increment=math.inf), scan_msg(range_min=-0.1),
         scan_msg(range_min=math.nan), scan_msg(range_max=math.nan), scan_msg(range_max=0.01),
         scan_msg(range_max=0.05), scan_msg(angle_increment=0.02), scan_msg(ranges=array.array("f")),
         scan_msg(sec=-1), scan_msg(nanosec=1_000_000_000), scan_msg(sec=1.5), scan_msg(range_min=1),
         scan_msg(range_min="x"), scan_msg(angle_min=None), scan_msg(ranges=[1.0, 2.0]),
         scan_msg(ranges=np.array([1.0, 2.0]))]


@pytest.mark.parametrize("i", range(len(SCANS)))
def test_a_scan_reads_the_same_by_attribute_as_by_field(i):
    msg = SCANS[i]
    assert same(reading.check_scan, msg)
    assert same(reading.stamp_ns, msg, "scan.header")
    assert same(reading._scan_with_stamp, msg)
    assert same(reading.frame_of, msg)


def test_the_hand_picked_scans_cover_the_fast_path_and_its_fall_back():
    """Both ways are exercised: some of the scans above read fast, some fall back (and raise or not)."""
    fast = [reading._scan_fast(m) is not None for m in SCANS]
    assert 3 <= sum(fast) < len(SCANS)
    assert any(outcome(reading.check_scan, m)[0] == "ok" and not f for m, f in zip(SCANS, fast))  # ranges a list


def planar(yaw):
    return (0.0, 0.0, math.sin(yaw / 2), math.cos(yaw / 2))


SPECIAL = [0.0, -0.0, 1.0, -1.0, 0.6, 0.8, 1e-9, 1e9, 1e9 + 1, 1e308, -1e308, math.nan, math.inf, -math.inf]


def test_random_odometry_imu_and_points_read_the_same_by_attribute_as_by_field():
    rng = random.Random(31)
    kinds = {"same": 0, "raised": 0}
    for _ in range(3000):
        pick = lambda: rng.choice(SPECIAL) if rng.random() < 0.3 else rng.uniform(-2, 2)  # noqa: E731
        q = (pick(), pick(), pick(), pick()) if rng.random() < 0.5 else planar(rng.uniform(-4, 4))
        rates = tuple(pick() if rng.random() < 0.2 else 0.0 for _ in range(6))
        sec = rng.choice([0, 5, -1, 2**31 - 1])
        msg = odom_msg(pick(), pick(), q, rates, sec=sec)
        for fn in (reading.check_odometry, reading._odometry_with_stamp):
            assert same(fn, msg), (fn.__name__, msg)
            kinds["same" if outcome(fn, msg)[0] == "ok" else "raised"] += 1
        imu = imu_msg(q, cov0=rng.choice([0.0, -1.0, 0.01]), sec=sec)
        assert same(reading.check_imu, imu), imu
        point = PointStamped()
        point.point.x, point.point.y = pick(), pick()
        pose = PoseStamped()
        pose.pose.position.x, pose.pose.position.y = pick(), pick()
        bare = Pose()
        bare.position.x = pick()
        for m in (point, pose, bare, msg):
            assert same(reading.point_from_msg, m), m
    assert kinds["same"] > 500 and kinds["raised"] > 500  # both outcomes are compared, many times


def test_people_read_the_same_by_attribute_as_by_field():
    msg = PoseArray()
    for x, y in ((1.0, 2.0), (math.nan, 0.0), (3.0, -1.0)):
        p = Pose()
        p.position.x, p.position.y = x, y
        msg.poses.append(p)
    assert same(reading.people_from_msg, msg)
    msg.poses.pop(1)
    assert same(reading.people_from_msg, msg)


def test_an_rclpy_message_is_read_without_a_field_look_up(monkeypatch):
    """The fast path is the one taken for valid rclpy messages (the generic look-up raises here)."""
    def boom(*args):
        raise AssertionError("a field looked up by path")

    scan, odom, imu = scan_msg(), odom_msg(), imu_msg()
    point = PointStamped()
    point.header.frame_id = "base_link"
    monkeypatch.setattr(reading, "_field", boom)
    monkeypatch.setattr(fields, "_field", boom)
    assert reading.check_scan(scan).ranges.shape == (361,)
    assert reading._scan_with_stamp(scan)[1] == 12_000_000_345
    assert reading.check_odometry(odom) == reading._odometry_with_stamp(odom)[0] == (1.0, 2.0, 2 * math.atan2(0.6, 0.8))
    assert reading.check_imu(imu) == pytest.approx(2 * math.atan2(0.6, 0.8))
    assert reading.stamp_ns(odom) == 3_000_000_004
    assert reading.point_from_msg(point) == (0.0, 0.0)
    assert reading.frame_of(point) == "base_link"
    with pytest.raises(AssertionError, match="by path"):  # and a dict does look up
        reading.stamp_ns(as_dict(odom))
