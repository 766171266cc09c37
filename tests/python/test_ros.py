"""atstar.ros: ROS messages in and out by duck typing (dicts, namespaces, rosbags' message classes)."""

from __future__ import annotations

import math
from types import SimpleNamespace

import numpy as np
import pytest

import atstar
from atstar import data, maps, ros, sim
from atstar.frames import Window


def quat(yaw, scale=1.0):
    return {"x": 0.0, "y": 0.0, "z": scale * math.sin(yaw / 2), "w": scale * math.cos(yaw / 2)}


def occupancy_msg(data, width, height, resolution=0.5, origin=(1.0, -2.0, 0.0)):
    return {"header": {"stamp": {"sec": 3, "nanosec": 0}, "frame_id": "map"},
            "info": {"width": width, "height": height, "resolution": resolution,
                     "origin": {"position": {"x": origin[0], "y": origin[1], "z": 0.0},
                                "orientation": quat(origin[2])}},
            "data": data}


# ---------------------------------------------------------------------------
# Angles, points, poses, stamps
# ---------------------------------------------------------------------------


def test_yaw_from_quaternion():
    for yaw in (0.0, 0.3, -1.2, math.pi / 2, 3.0, -3.0):
        assert ros.yaw_from_quaternion(quat(yaw)) == pytest.approx(yaw, abs=1e-12)
        assert ros.yaw_from_quaternion(quat(yaw, 2.5)) == pytest.approx(yaw, abs=1e-12)  # no unit norm needed
    assert ros.yaw_from_quaternion(quat(0.0)) == 0.0
    assert ros.yaw_from_quaternion({"x": 0, "y": 0, "z": 0, "w": 0}) == 0.0  # ROS 1's default quaternion
    assert ros.yaw_from_quaternion({"x": 0, "y": 0, "z": 1.0, "w": 0.0}) == math.pi  # never -pi
    # a rotation about x (roll) then yaw: the yaw is what remains in the plane
    roll, yaw = 0.4, 0.9
    cr, sr, cy, sy = math.cos(roll / 2), math.sin(roll / 2), math.cos(yaw / 2), math.sin(yaw / 2)
    q = {"w": cy * cr, "x": cy * sr, "y": sy * sr, "z": sy * cr}
    assert ros.yaw_from_quaternion(q) == pytest.approx(yaw, abs=1e-12)
    with pytest.raises(TypeError, match=r"orientation: expected the fields of geometry_msgs/Quaternion, missing w"):
        ros.yaw_from_quaternion({"x": 0, "y": 0, "z": 0})
    with pytest.raises(ValueError, match=r"orientation.z: expected a finite number, got nan"):
        ros.yaw_from_quaternion({"x": 0, "y": 0, "z": math.nan, "w": 1})
    q = ros.quaternion_from_yaw(1.0)
    assert q["x"] == q["y"] == 0.0 and q["z"] ** 2 + q["w"] ** 2 == pytest.approx(1.0)


def test_yaw_point_and_pose_from_messages():
    imu = SimpleNamespace(orientation=SimpleNamespace(**quat(0.7)), angular_velocity=None)
    odom = {"pose": {"pose": {"position": {"x": 1.0, "y": 2.0, "z": 0.0}, "orientation": quat(-0.4)}}}
    pose_stamped = {"header": {}, "pose": {"position": {"x": 3.0, "y": -1.0, "z": 0.0}, "orientation": quat(2.0)}}
    assert ros.yaw_from_msg(imu) == pytest.approx(0.7)
    assert ros.yaw_from_msg(odom) == pytest.approx(-0.4)
    assert ros.yaw_from_msg(pose_stamped) == pytest.approx(2.0)
    assert ros.yaw_from_msg({"data": 1.25}) == 1.25 and ros.yaw_from_msg(-0.5) == -0.5
    with pytest.raises(TypeError, match=r"heading: expected sensor_msgs/Imu, nav_msgs/Odometry"):
        ros.yaw_from_msg({"linear": 1.0})
    with pytest.raises(ValueError, match=r"heading.data: expected a finite number, got inf"):
        ros.yaw_from_msg({"data": math.inf})
    assert ros.point_from_msg({"point": {"x": 1.5, "y": -0.5, "z": 9.0}}) == (1.5, -0.5)
    assert ros.point_from_msg(pose_stamped) == (3.0, -1.0)
    assert ros.point_from_msg(SimpleNamespace(x=1, y=2)) == (1.0, 2.0)
    with pytest.raises(TypeError, match=r"target: expected geometry_msgs/PointStamped, PoseStamped"):
        ros.point_from_msg({"data": 1.0})
    assert ros.pose2d_from_msg(odom) == pytest.approx((1.0, 2.0, -0.4))
    assert ros.pose2d_from_msg(pose_stamped) == pytest.approx((3.0, -1.0, 2.0))
    with pytest.raises(TypeError, match=r"odometry: expected nav_msgs/Odometry"):
        ros.pose2d_from_msg({"point": {"x": 0, "y": 0}})


def test_relative_pose_undoes_composition():
    rng = np.random.default_rng(4)
    for _ in range(200):
        a = (rng.uniform(-5, 5), rng.uniform(-5, 5), rng.uniform(-math.pi, math.pi))
        step = (rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1))
        c, s = math.cos(a[2]), math.sin(a[2])
        b = (a[0] + c * step[0] - s * step[1], a[1] + s * step[0] + c * step[1], a[2] + step[2])
        assert ros.relative_pose(a, b) == pytest.approx(step, abs=1e-12)
    # across the +-pi seam the turn is the short way round
    assert ros.relative_pose((0, 0, 3.1), (0, 0, -3.1))[2] == pytest.approx(2 * math.pi - 6.2)


def test_stamps():
    assert ros.stamp_to_msg(12.25) == {"sec": 12, "nanosec": 250_000_000}
    assert ros.stamp_to_msg(None) == {"sec": 0, "nanosec": 0}
    assert ros.stamp_to_msg(SimpleNamespace(sec=5, nanosec=7)) == {"sec": 5, "nanosec": 7}
    assert ros.stamp_to_msg({"secs": 5, "nsecs": 9}) == {"sec": 5, "nanosec": 9}  # rospy's names
    assert ros.stamp_to_msg(0.9999999999) == {"sec": 1, "nanosec": 0}
    with pytest.raises(ValueError, match="nanosec must be in 0..999999999"):
        ros.stamp_to_msg({"sec": 1, "nanosec": 10**9})
    with pytest.raises(TypeError, match="stamp: expected a number"):
        ros.stamp_to_msg("now")


# ---------------------------------------------------------------------------
# LaserScan
# ---------------------------------------------------------------------------


def test_scan_from_msg_rep117_and_follower_takes_the_message():
    ranges = np.array([1.0, np.inf, -np.inf, np.nan, 0.05, 9.0, 2.0], dtype=np.float32)
    msg = SimpleNamespace(angle_min=np.float32(-0.3), angle_max=np.float32(0.3), angle_increment=np.float32(0.1),
                          range_min=np.float32(0.1), range_max=np.float32(8.0), ranges=ranges, intensities=[],
                          header=None)
    scan = ros.scan_from_msg(msg)
    assert isinstance(scan, atstar.Scan)
    assert scan.angle_min == float(np.float32(-0.3)) and scan.range_max == 8.0
    points, beams = atstar.follow.scan_points(scan)
    # +inf, NaN, 0.05 (< range_min) and 9.0 (> range_max) give no point; -inf an obstacle at range_min
    assert beams.tolist() == [0, 2, 6]
    assert np.hypot(*points[1]) == pytest.approx(0.1)
    as_dict = {k: getattr(msg, k) for k in ("angle_min", "angle_increment", "range_min", "range_max", "ranges")}
    assert np.array_equal(ros.scan_from_msg(as_dict).ranges, scan.ranges, equal_nan=True)
    with pytest.raises(TypeError, match="missing angle_increment"):
        ros.scan_from_msg({"angle_min": 0.0, "ranges": [1.0]})
    # Follower.step takes the message itself: the same command as from the Scan
    run = sim.simulate({**sim.scenario("static"), "duration": 1.0}, "atstar", record_inputs=True)
    a, b = atstar.Follower(), atstar.Follower()
    for inp in run.inputs:
        s = inp["scan"]
        m = SimpleNamespace(angle_min=s.angle_min, angle_increment=s.angle_increment, range_min=s.range_min,
                            range_max=s.range_max, ranges=list(s.ranges))
        kw = {"bearing": inp["bearing"], "odometry": inp["odometry"], "dt": inp["dt"]}
        ca = a.step(m, inp["heading"], inp["target"], **kw)
        cb = b.step(ros.scan_from_msg(m), inp["heading"], inp["target"], **kw)
        assert (ca.v, ca.omega, ca.state, ca.desired_heading) == (cb.v, cb.omega, cb.state, cb.desired_heading)


# ---------------------------------------------------------------------------
# OccupancyGrid
# ---------------------------------------------------------------------------


def test_grid_from_msg_flips_rows_and_keeps_unknown():
    # 3 wide, 2 high; data row 0 is the bottom row (at the origin)
    msg = occupancy_msg([0, 100, -1,
                         0, 0, 30], width=3, height=2)
    g = ros.grid_from_msg(msg)
    assert g.occupancy.tolist() == [[0, 0, 30], [0, 100, -1]]  # GridMap row 0 = the top
    assert g.free.tolist() == [[True, True, True], [True, False, False]]
    assert ros.grid_from_msg(msg, unknown="free").free[1, 2]
    assert not ros.grid_from_msg(msg, threshold=25).free[0, 2]
    assert g.resolution == 0.5 and g.origin == (1.0, -2.0, 0.0)
    # the world point in the bottom-right cell (i = 2, j = 0) is that cell, data[0 * 3 + 2]
    assert tuple(g.world_to_cell((1.0 + 2.5 * 0.5, -2.0 + 0.25))) == (1, 2)


def test_grid_cells_agree_with_the_message_index_for_rotated_origins():
    rng = np.random.default_rng(7)
    width, height, res = 7, 5, 0.2
    data = rng.integers(-1, 101, width * height).tolist()
    for yaw in (0.0, 0.6, -2.0, math.pi / 2):
        origin = (rng.uniform(-3, 3), rng.uniform(-3, 3), yaw)
        g = ros.grid_from_msg(occupancy_msg(data, width, height, res, origin))
        for _ in range(50):
            i, j = rng.uniform(0, width), rng.uniform(0, height)  # map-frame cell coordinates
            x = origin[0] + math.cos(yaw) * i * res - math.sin(yaw) * j * res
            y = origin[1] + math.sin(yaw) * i * res + math.cos(yaw) * j * res
            r, c = g.world_to_cell((x, y))
            assert g.occupancy[r, c] == data[int(j) * width + int(i)]  # ROS: index = j * width + i


def test_grid_round_trip_is_exact():
    rng = np.random.default_rng(1)
    occupancy = rng.integers(-1, 101, (13, 21)).astype(np.int8)
    for origin in ((-3.5, 2.25, 0.0), (0.1, -7.3, 0.8), (5.0, 5.0, -2.9)):
        g = maps.GridMap(free=maps.occupancy_to_free(occupancy), resolution=0.05, origin=origin, occupancy=occupancy)
        msg = ros.grid_to_msg(g, frame_id="map", stamp=4.5)
        assert msg["info"]["width"] == 21 and msg["info"]["height"] == 13 and len(msg["data"]) == 13 * 21
        assert msg["data"][:21] == occupancy[-1].tolist()  # the bottom row first
        assert msg["header"] == {"stamp": {"sec": 4, "nanosec": 500_000_000}, "frame_id": "map"}
        back = ros.grid_from_msg(msg)
        assert np.array_equal(back.occupancy, occupancy) and back.occupancy.dtype == np.int8
        assert np.array_equal(back.free, g.free)
        assert back.resolution == 0.05 and back.origin[:2] == origin[:2]
        assert back.origin[2] == pytest.approx(origin[2], abs=1e-15)
        assert ros.grid_to_msg(back)["data"] == msg["data"]
    office = maps.load_map(data.path("office.yaml"))
    back = ros.grid_from_msg(ros.grid_to_msg(office))
    assert np.array_equal(back.occupancy, office.occupancy) and back.origin == office.origin
    # without occupancy values: 0 / 100 from the free mask
    free = maps.random_obstacles((9, 11), rectangles=3, discs=1, max_size=3, seed=3)
    msg = ros.grid_to_msg(maps.GridMap(free=free))
    assert set(msg["data"]) == {0, 100}
    assert np.array_equal(ros.grid_from_msg(msg).free, free)


def test_grid_msg_errors():
    with pytest.raises(TypeError, match=r"msg: expected the fields of nav_msgs/OccupancyGrid, missing info.resolution"):
        ros.grid_from_msg({"info": {"width": 1, "height": 1, "origin": {}}, "data": [0]})
    with pytest.raises(ValueError, match=r"msg.data: holds 5 values, info.width x info.height = 3 x 2 = 6"):
        ros.grid_from_msg(occupancy_msg([0] * 5, 3, 2))
    with pytest.raises(ValueError, match=r"msg.data: value 101 at index 4 is not in 0..100 or -1"):
        ros.grid_from_msg(occupancy_msg([0, 0, 0, 0, 101, 0], 3, 2))
    with pytest.raises(TypeError, match=r"msg.data: expected a flat sequence of integers"):
        ros.grid_from_msg(occupancy_msg([0.5] * 6, 3, 2))
    with pytest.raises(ValueError, match=r"msg.info.width: expected a cell count > 0, got 0"):
        ros.grid_from_msg(occupancy_msg([], 0, 2))
    with pytest.raises(ValueError, match=r"msg.info.resolution: expected metres per cell > 0"):
        ros.grid_from_msg(occupancy_msg([0] * 6, 3, 2, resolution=0.0))
    with pytest.raises(ValueError, match=r"unknown: expected one of"):
        ros.grid_from_msg(occupancy_msg([0] * 6, 3, 2), unknown="maybe")
    with pytest.raises(TypeError, match=r"grid: expected an atstar.maps.GridMap"):
        ros.grid_to_msg(np.ones((2, 2), bool))
    assert ros.grid_from_msg(occupancy_msg(bytes([0, 100, 255, 0, 0, 0]), 3, 2)).occupancy[1].tolist() == [0, 100, -1]
    with pytest.raises(ValueError, match=r"shape \(6,\) \(a nav_msgs/OccupancyGrid message's flat data.*grid_from_msg"):
        maps.occupancy_to_free([0, 100, -1, 0, 0, 0])


# ---------------------------------------------------------------------------
# Path, Twist
# ---------------------------------------------------------------------------


def test_path_to_msg_in_the_window_and_on_a_map():
    window = Window(50, 0.1)
    msg = ros.path_to_msg([(25, 0), (25, 10), (35, 10)], window, "base_link", {"sec": 2, "nanosec": 5})
    assert msg["header"] == {"stamp": {"sec": 2, "nanosec": 5}, "frame_id": "base_link"}
    xy = [(p["pose"]["position"]["x"], p["pose"]["position"]["y"]) for p in msg["poses"]]
    assert np.allclose(xy, [(0.0, 0.0), (1.0, 0.0), (1.0, 1.0)], rtol=0, atol=1e-12)
    yaws = [ros.yaw_from_quaternion(p["pose"]["orientation"]) for p in msg["poses"]]
    assert yaws == pytest.approx([0.0, math.pi / 2, math.pi / 2])  # each faces the next; the last keeps its own
    assert all(p["header"]["frame_id"] == "base_link" for p in msg["poses"])
    grid = maps.GridMap(free=np.ones((4, 6), bool), resolution=0.5, origin=(10.0, 20.0, 0.0))
    on_map = ros.path_to_msg(np.array([[3, 0], [0, 5]]), grid, "map")
    first, last = (p["pose"]["position"] for p in (on_map["poses"][0], on_map["poses"][-1]))
    assert (first["x"], first["y"]) == (10.25, 20.25) and (last["x"], last["y"]) == (12.75, 21.75)
    # a Plan gives its smoothed path; no plan, no poses
    free = np.ones((50, 50), bool)
    plan = atstar.ATStarPlanner().plan(free, (25, 0), (40, 45))
    from_plan = ros.path_to_msg(plan, window)
    assert len(from_plan["poses"]) == len(plan.smoothed)
    end = from_plan["poses"][-1]["pose"]["position"]
    assert (end["x"], end["y"]) == pytest.approx(tuple(window.to_xy(plan.smoothed[-1])))
    assert ros.path_to_msg(None, window)["poses"] == []
    assert ros.path_to_msg(atstar.VFHPlanner().plan(free, (25, 0), (40, 45)), window)["poses"] == []
    with pytest.raises(ValueError, match=r"path: expected \(k, 2\) \(row, col\) cells, got shape \(3,\)"):
        ros.path_to_msg([1, 2, 3], window)
    with pytest.raises(TypeError, match="frame: expected an atstar.maps.GridMap or an atstar.frames.Window"):
        ros.path_to_msg([(0, 0)], "base_link")
    with pytest.raises(TypeError, match="frame_id: expected a string"):
        ros.path_to_msg([(0, 0)], window, 5)


def test_twist_to_msg():
    cmd = atstar.Follower().step({"angle_min": -1.0, "angle_increment": 0.5, "ranges": [5.0] * 5}, 0.0, (2.0, 0.5))
    msg = ros.twist_to_msg(cmd)
    assert msg == {"linear": {"x": cmd.v, "y": 0.0, "z": 0.0}, "angular": {"x": 0.0, "y": 0.0, "z": cmd.omega}}
    assert ros.twist_to_msg((0.5, -0.25))["angular"]["z"] == -0.25
    with pytest.raises(TypeError, match=r"command: expected an atstar.Command or \(v, omega\)"):
        ros.twist_to_msg(0.5)
    with pytest.raises(ValueError, match=r"command.v: expected a finite number, got nan"):
        ros.twist_to_msg((math.nan, 0.0))


# ---------------------------------------------------------------------------
# rosbags' message classes
# ---------------------------------------------------------------------------


@pytest.fixture(scope="module")
def rosbags_stores():
    pytest.importorskip("rosbags", reason="rosbags (the atstar[ros] extra, Python >= 3.10) is not installed")
    from rosbags.typesys import Stores, get_typestore

    return {"ros1": get_typestore(Stores.ROS1_NOETIC), "ros2": get_typestore(Stores.ROS2_HUMBLE)}


@pytest.mark.parametrize("store", ["ros1", "ros2"])
def test_rosbags_messages_in_and_out(rosbags_stores, store):
    from atstar.ros.bag import to_rosbags

    ts = rosbags_stores[store]
    ser = ts.serialize_ros1 if store == "ros1" else ts.serialize_cdr
    de = ts.deserialize_ros1 if store == "ros1" else ts.deserialize_cdr

    def through_bytes(value, typename):
        return de(ser(to_rosbags(ts, typename, value), typename), typename)

    occupancy = np.random.default_rng(2).integers(-1, 101, (6, 9)).astype(np.int8)
    g = maps.GridMap(free=maps.occupancy_to_free(occupancy), resolution=0.1, origin=(-1.5, 2.0, 0.4),
                     occupancy=occupancy)
    msg = through_bytes(ros.grid_to_msg(g, stamp=7.0), "nav_msgs/msg/OccupancyGrid")
    assert msg.data.dtype == np.int8 and msg.info.width == 9 and msg.header.stamp.sec == 7
    back = ros.grid_from_msg(msg)
    assert np.array_equal(back.occupancy, occupancy) and back.origin[:2] == (-1.5, 2.0)
    assert back.origin[2] == pytest.approx(0.4, abs=1e-15)

    T = ts.types
    ranges = np.array([1.0, np.inf, 0.5], dtype=np.float32)
    header = to_rosbags(ts, "std_msgs/msg/Header", {"frame_id": "laser"})
    scan_msg = T["sensor_msgs/msg/LaserScan"](header=header, angle_min=-0.1, angle_max=0.1, angle_increment=0.1,
                                              time_increment=0.0, scan_time=0.1, range_min=0.0, range_max=4.0,
                                              ranges=ranges, intensities=np.zeros(0, np.float32))
    scan_msg = de(ser(scan_msg, "sensor_msgs/msg/LaserScan"), "sensor_msgs/msg/LaserScan")
    scan = ros.scan_from_msg(scan_msg)
    assert scan.angle_min == float(np.float32(-0.1)) and np.array_equal(scan.ranges, ranges.astype(float))

    twist = through_bytes(ros.twist_to_msg((0.4, -0.2)), "geometry_msgs/msg/Twist")
    assert (twist.linear.x, twist.angular.z) == (0.4, -0.2)
    path = through_bytes(ros.path_to_msg([(25, 0), (30, 4)], Window(), "base_link", 1.5), "nav_msgs/msg/Path")
    assert path.header.frame_id == "base_link" and len(path.poses) == 2
    assert ros.point_from_msg(path.poses[1].pose) == pytest.approx((0.4, 0.5))
    odom = through_bytes({"pose": {"pose": {"position": {"x": 2.0, "y": 1.0}, "orientation": quat(0.3)}}},
                         "nav_msgs/msg/Odometry")
    assert ros.pose2d_from_msg(odom) == pytest.approx((2.0, 1.0, 0.3))
    imu = through_bytes({"orientation": quat(-1.1)}, "sensor_msgs/msg/Imu")
    assert ros.yaw_from_msg(imu) == pytest.approx(-1.1)


def test_fields_are_read_by_key_from_any_mapping_and_by_attribute_from_anything_else():
    """The message layer reads a field by key from a Mapping (a dict, an OrderedDict, a mapping
    proxy) and by attribute from anything else (rclpy's and rosbags' message classes), each type
    asked once; a missing part is missing, whatever the type."""
    import collections
    import types

    from atstar.ros.fields import _MISSING, _field

    class Message:
        def __init__(self, **kw):
            self.__dict__.update(kw)

        def get(self, key, default=None):  # a method named get does not make it a Mapping
            return "not a field"

    inner = Message(x=1.5)
    for msg in ({"pose": {"position": inner}}, collections.OrderedDict(pose={"position": inner}),
                types.MappingProxyType({"pose": types.MappingProxyType({"position": inner})}),
                Message(pose=Message(position=inner))):
        assert _field(msg, "pose.position.x") == 1.5
        assert _field(msg, "pose.position.y") is _MISSING
        assert _field(msg, "pose.orientation.x") is _MISSING
