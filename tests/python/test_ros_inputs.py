"""What a follower node does with its messages, without ROS (atstar.ros.inputs, atstar.ros.simio), the
messages it sends and checks (atstar.ros.messages), and the in-process twin of a ROS 2 run (--as-messages)."""

from __future__ import annotations

import json
import math
import sys

import numpy as np
import pytest

import atstar
from atstar import cli, plot, ros, sim
from atstar.ros.inputs import FollowerInputs, follower_takes
from atstar.ros.simio import SIM_T0_NS, MessageLink, SensorMessages, cycle_stamp_ns

MS = 1_000_000


def stamp(t_ns):
    return {"sec": t_ns // 10**9, "nanosec": t_ns % 10**9}


def scan_msg(t_ns, ranges=None, **over):
    scan = atstar.Scan(np.full(181, 4.0) if ranges is None else ranges, -math.pi / 2, math.pi / 180, 0.0, 8.0)
    msg = ros.scan_to_msg(scan, "laser", stamp(t_ns))
    msg.update(over)
    return msg


def imu_msg(t_ns, yaw=0.0):
    return ros.imu_to_msg(yaw, "imu_link", stamp(t_ns))


def odom_msg(t_ns, pose):
    return ros.odometry_to_msg(pose, "odom", "base_link", stamp(t_ns))


class Recorder:
    """A follower that records what step was given (and answers like a Follower)."""

    def __init__(self, detections=False):
        self.inner = atstar.Follower("astar")
        self.calls = []
        if detections:
            self.step = self._step_with_detections

    def step(self, scan, heading, target=None, *, bearing=None, odometry=None, dt=0.1):
        self.calls.append({"scan": scan, "heading": heading, "target": target, "bearing": bearing,
                           "odometry": odometry, "dt": dt})
        return self.inner.step(scan if not isinstance(scan, list) else scan[0], heading, target, bearing=bearing,
                               odometry=odometry, dt=dt)

    def halt(self):
        self.inner.halt()

    def _step_with_detections(self, scan, heading, target=None, *, bearing=None, odometry=None, dt=0.1,
                              detections=None):
        cmd = Recorder.step(self, scan, heading, target, bearing=bearing, odometry=odometry, dt=dt)
        self.calls[-1]["detections"] = detections
        return cmd


def fed(recorder=None, **kw):
    rec = recorder or Recorder()
    inputs = FollowerInputs(rec, **kw)
    inputs.reset_clock(0)
    return rec, inputs


# ---------------------------------------------------------------------------
# Messages out and their checks
# ---------------------------------------------------------------------------


def test_sensor_messages_hold_float32_fields_and_read_back():
    scan = atstar.Scan(np.array([1.0, np.inf, -np.inf, np.nan, 0.0, 2.123456789]), -0.3, 0.1, 0.05, 8.0)
    msg = ros.scan_to_msg(scan, "laser", 1.5, scan_time=0.1)
    assert msg["ranges"].dtype == np.float32 and msg["angle_increment"] == float(np.float32(0.1))
    assert msg["header"] == {"stamp": {"sec": 1, "nanosec": 500_000_000}, "frame_id": "laser"}
    back = ros.check_scan(msg)
    assert back.ranges[5] == float(np.float32(2.123456789)) and np.isnan(back.ranges[3])
    assert list(back.ranges[:3]) == [1.0, np.inf, -np.inf] and back.ranges[4] == 0.0  # readings, not dropped
    assert ros.check_imu(imu_msg(0, 0.7)) == pytest.approx(0.7, abs=1e-15)
    assert ros.check_odometry(odom_msg(0, (1.0, -2.0, 3.0))) == pytest.approx((1.0, -2.0, 3.0), abs=1e-15)
    assert ros.stamp_ns({"header": {"stamp": {"sec": 2, "nanosec": 5}}}) == 2_000_000_005


@pytest.mark.parametrize(("check", "msg", "match"), [
    (ros.check_scan, scan_msg(0, angle_increment=math.nan), r"scan.angle_increment: expected a finite number"),
    (ros.check_scan, scan_msg(0, angle_increment=0.0), r"nonzero increment"),
    (ros.check_scan, scan_msg(0, range_min=-1.0), r"range_min"),
    (ros.check_scan, scan_msg(0, range_max=math.nan), r"scan.range_max: expected a number"),
    (ros.check_scan, scan_msg(0, angle_increment=0.1), r"span more than a full turn"),
    (ros.check_scan, {**scan_msg(0), "header": {"stamp": {"sec": 1, "nanosec": 2_000_000_000}}}, r"nanosec"),
    (ros.check_scan, {**scan_msg(0), "header": {"stamp": {"sec": -3, "nanosec": 0}}}, r"sec must be >= 0"),
    (ros.check_imu, {**imu_msg(0), "orientation": {"x": 0.0, "y": 0.0, "z": math.nan, "w": 1.0}},
     r"imu.orientation.z: expected a finite number"),
    (ros.check_imu, {**imu_msg(0), "orientation": {"x": 0.0, "y": 0.0, "z": 0.0, "w": 0.0}}, r"unit quaternion"),
    (ros.check_imu, {**imu_msg(0), "orientation_covariance": [-1.0] + [0.0] * 8}, r"gives no orientation"),
    (ros.check_odometry, {**odom_msg(0, (0.0, 0.0, 0.0)), "pose": {"pose": {
        "position": {"x": math.inf, "y": 0.0, "z": 0.0}, "orientation": ros.quaternion_from_yaw(0.0)}}},
     r"odom.pose.pose.position.x: expected a finite number"),
])
def test_bad_messages_are_one_clear_error(check, msg, match):
    with pytest.raises((TypeError, ValueError), match=match):
        check(msg)


def test_a_nan_twist_is_refused():
    msg = odom_msg(0, (0.0, 0.0, 0.0))
    msg["twist"]["twist"]["angular"]["z"] = math.nan
    with pytest.raises(ValueError, match=r"odom.twist.twist.angular.z"):
        ros.check_odometry(msg)


def test_window_grid_places_cells_where_the_window_does():
    window = atstar.FollowerConfig().window
    free = np.ones((window.cells, window.cells), dtype=bool)
    free[30, 7] = False  # x = 0.7 m, y = (30 - 25) * 0.1 = 0.5 m
    msg = ros.window_to_msg(free, window, "base_link", 0.0)
    info = msg["info"]
    i = int(np.flatnonzero(msg["data"] == 100)[0])
    row, col = divmod(i, info["width"])
    x = info["origin"]["position"]["x"] + (col + 0.5) * info["resolution"]
    y = info["origin"]["position"]["y"] + (row + 0.5) * info["resolution"]
    assert (x, y) == pytest.approx((0.7, 0.5), abs=1e-6)
    with pytest.raises(ValueError, match="free: expected the window's 50 x 50 cells"):
        ros.window_to_msg(free[:3], window, "base_link", 0.0)


def test_markers_of_a_thinning_replan_and_of_people():
    run = sim.simulate("static", "atstar", seed=1)  # seed 1: an AT* connection re-plan
    snap = next(s for s in run.snapshots if s["plan"].branch == "connection")
    window = atstar.FollowerConfig().window

    class Person:
        def __init__(self, pid, xy, velocity, followed):
            self.id, self.xy, self.velocity, self.followed = pid, xy, velocity, followed

    class Cmd:
        plan = snap["plan"]
        target = (2.0, 0.1)
        people = [Person(3, (2.0, 0.1), (0.5, 0.0), True), Person(7, (1.0, -1.5), (0.0, 0.2), False)]

    msg = ros.markers_to_msg(Cmd(), window, "base_link", 3.0)
    by_ns = {}
    for m in msg["markers"]:
        by_ns.setdefault(m["ns"], []).append(m)
    assert msg["markers"][0]["action"] == 3  # DELETEALL first
    assert len(by_ns["skeleton"][0]["points"]) == int(snap["plan"].skeleton.sum())
    assert len(by_ns["candidates"][0]["points"]) == len(snap["plan"].candidates)
    cp = window.to_xy(snap["plan"].connection_point)
    assert (by_ns["connection"][0]["pose"]["position"]["x"], by_ns["connection"][0]["pose"]["position"]["y"]) == \
        pytest.approx(tuple(cp))
    assert [m["id"] for m in by_ns["people"]] == [3, 7]
    assert by_ns["people"][0]["color"]["r"] == 1.0 and by_ns["people"][1]["color"]["b"] == 1.0  # followed: red
    assert by_ns["people_velocity"][1]["points"][1] == {"x": 1.0, "y": -1.3, "z": 0.0}
    assert by_ns["target"][0]["pose"]["position"]["x"] == 2.0


def test_state_round_trips_floats_exactly():
    values = {"state": "following", "desired_heading": 0.1 + 0.2, "goal": None, "seen": True}
    msg = ros.state_to_msg(values, 1.0, level=ros.messages.WARN, message="following")
    back = ros.state_values(msg)
    assert float(back["desired_heading"]) == 0.1 + 0.2 and back["goal"] == "" and back["seen"] == "True"
    assert msg["status"][0]["level"] == 1


def test_people_from_pose_array_and_similarities():
    poses = {"header": {"stamp": stamp(0), "frame_id": "base_link"},
             "poses": [{"position": {"x": 1.0, "y": 2.0, "z": 0.0}}, {"position": {"x": 3.0, "y": -1.0, "z": 0.0}}]}
    assert ros.people_from_msg(poses) == [(1.0, 2.0), (3.0, -1.0)]
    assert ros.people_from_msg(poses, {"data": [0.25, 1.0]}) == [(1.0, 2.0, 0.25), (3.0, -1.0, 1.0)]
    with pytest.raises(ValueError, match="people: 1 similarities for 2 poses"):
        ros.people_from_msg(poses, {"data": [0.5]})
    with pytest.raises(ValueError, match=r"similarities\[1\] = nan is not in \[0, 1\]"):
        ros.people_from_msg(poses, {"data": [0.5, math.nan]})
    bad = {"poses": [{"position": {"x": math.nan, "y": 0.0, "z": 0.0}}]}
    with pytest.raises(ValueError, match=r"people.poses\[0\].position.x: expected a finite number"):
        ros.people_from_msg(bad)
    with pytest.raises(TypeError, match="expected geometry_msgs/PoseArray"):
        ros.people_from_msg({"data": []})


def test_laser_poses_from_tf_static_compose_chains():
    def tf(parent, child, x, y, yaw):
        return {"header": {"frame_id": parent}, "child_frame_id": child,
                "transform": {"translation": {"x": x, "y": y, "z": 0.3}, "rotation": ros.quaternion_from_yaw(yaw)}}

    msgs = [{"transforms": [tf("base_link", "mount", 0.2, 0.0, math.pi / 2)]},
            {"transforms": [tf("mount", "laser_front", 0.1, 0.0, 0.0), tf("/base_link", "laser_rear", -0.3, 0.0,
                                                                            math.pi)]}]
    poses = ros.laser_poses_from_tf(msgs, "base_link", ["laser_front", "laser_rear", "camera"])
    assert poses["laser_front"] == pytest.approx((0.2, 0.1, math.pi / 2))
    assert poses["laser_rear"] == pytest.approx((-0.3, 0.0, math.pi))
    assert "camera" not in poses


def test_odometry_buffer_interpolates_and_clamps():
    buf = ros.OdometryBuffer()
    assert buf.at(0) is None
    buf.add(100, (0.0, 0.0, 3.0))
    buf.add(200, (1.0, 2.0, -3.0))  # the yaw crosses pi: the short way round
    assert buf.at(50) is None and buf.at(100) == (0.0, 0.0, 3.0) and buf.at(300) == (1.0, 2.0, -3.0)
    x, y, yaw = buf.at(150)
    assert (x, y) == (0.5, 1.0) and abs(yaw) == pytest.approx(math.pi, abs=1e-12)
    assert not buf.add(150, (0.0, 0.0, 0.0))  # older than the newest: refused


def test_carry_point_moves_a_base_frame_point_with_the_robot():
    assert ros.carry_point((2.0, 0.0), (0.0, 0.0, 0.0), (1.0, 0.0, 0.0)) == (1.0, 0.0)
    assert ros.carry_point((2.0, 0.0), (0.0, 0.0, 0.0), (0.0, 0.0, math.pi / 2)) == pytest.approx((0.0, -2.0))
    assert ros.carry_point((2.0, 0.0), None, (1.0, 0.0, 0.0)) == (2.0, 0.0)


# ---------------------------------------------------------------------------
# FollowerInputs: the node's rules
# ---------------------------------------------------------------------------


def test_scans_step_with_odometry_interpolated_to_their_stamps():
    rec, inp = fed()
    inp.on_imu(imu_msg(0, 0.1), 0)
    inp.on_odom(odom_msg(0, (0.0, 0.0, 0.0)), 0)
    inp.on_odom(odom_msg(200 * MS, (2.0, 0.0, 0.0)), 200 * MS)
    first = inp.on_scan(scan_msg(50 * MS), 50 * MS)
    second = inp.on_scan(scan_msg(150 * MS), 150 * MS)
    assert first.command is not None and second.command is not None
    assert rec.calls[0]["odometry"] is None and rec.calls[0]["dt"] == float(np.float32(0.1))  # scan_time
    assert rec.calls[1]["odometry"] == pytest.approx((1.0, 0.0, 0.0)) and rec.calls[1]["dt"] == 0.1
    assert rec.calls[1]["heading"] == pytest.approx(0.1)
    assert inp.on_scan(scan_msg(150 * MS), 160 * MS) is None  # not newer than the last: dropped
    assert inp.dropped["scan"] == 1


def test_a_scan_early_for_its_odometry_waits_for_it_at_most_odom_wait():
    rec, inp = fed(odom_wait_s=0.05)
    inp.on_imu(imu_msg(0), 0)
    assert inp.on_odom(odom_msg(0, (0.0, 0.0, 0.0)), 0) is None
    assert inp.on_scan(scan_msg(50 * MS), 52 * MS) is None and inp.deadline == 102 * MS  # no odometry after 50 ms
    assert inp.poll(101 * MS) is None and not rec.calls
    cycle = inp.on_odom(odom_msg(100 * MS, (1.0, 0.0, 0.0)), 101 * MS)  # it covers the scan: the scan goes on
    assert cycle.stamp_ns == 50 * MS and cycle.command is not None and rec.calls[0]["odometry"] is None
    assert inp.on_scan(scan_msg(150 * MS), 150 * MS) is None  # waits; nothing comes
    assert inp.poll(199 * MS) is None
    cycle = inp.poll(200 * MS)  # waited 50 ms: on with the latest pose, counted
    assert cycle.stamp_ns == 150 * MS and inp.odom_late == 1 and inp.held is None
    assert rec.calls[1]["odometry"] == pytest.approx((0.5, 0.0, 0.0))  # from 0.5 m (interpolated) to the latest
    assert inp.on_scan(scan_msg(250 * MS), 250 * MS) is None
    cycle = inp.on_scan(scan_msg(350 * MS), 351 * MS)  # a newer scan: the waiting one goes on, late, this one waits
    assert cycle.stamp_ns == 250 * MS and inp.held[0] == 350 * MS and inp.odom_late == 2
    assert inp.on_scan(scan_msg(340 * MS), 352 * MS) is None and inp.dropped["scan"] == 1  # older than the waiting
    assert inp.on_odom(odom_msg(400 * MS, (1.0, 0.0, 0.0)), 360 * MS).stamp_ns == 350 * MS
    # 10 Hz odometry 70 ms after each 10 Hz scan, fed in stamp order as a replay feeds a bag: with the
    # node's 50 ms every scan goes on late, and is counted; waiting 0.1 s none does
    from atstar.ros.replay import replay_cycles

    class Stream:
        def __init__(self, items):
            self.items = items

        def in_stamp_order(self):
            return iter(self.items)

    items = [(0, "heading", imu_msg(0)), (0, "odom", odom_msg(0, (0.0, 0.0, 0.0)))]
    for k in range(1, 11):
        items += [(100 * k * MS, "scan", scan_msg(100 * k * MS)),
                  (100 * k * MS + 70 * MS, "odom", odom_msg(100 * k * MS + 70 * MS, (0.1 * k, 0.0, 0.0))),
                  (100 * k * MS + 80 * MS, "heading", imu_msg(100 * k * MS + 80 * MS))]
    for wait, late in ((0.1, 0), (0.05, 10)):
        _, replayed = fed(odom_wait_s=wait)
        cycles = list(replay_cycles(Stream(items), replayed))
        assert [c.stamp_ns for c in cycles] == [100 * k * MS for k in range(1, 11)]
        assert replayed.odom_late == late
    _, at_once = fed(odom_wait_s=0.0)
    at_once.on_imu(imu_msg(0), 0)
    at_once.on_odom(odom_msg(0, (0.0, 0.0, 0.0)), 0)
    assert at_once.on_scan(scan_msg(50 * MS), 50 * MS).command is not None  # 0: no waiting
    for bad in (-0.1, math.nan, "0.1", True):
        with pytest.raises(ValueError, match="odom_wait_s: expected seconds >= 0"):
            FollowerInputs(Recorder(), odom_wait_s=bad)


def test_a_person_is_used_once_and_carried_by_odometry():
    rec, inp = fed(odom_wait_s=0.0)  # scans go on with the latest pose at once (waiting: tested below)
    inp.on_imu(imu_msg(0), 0)
    inp.on_odom(odom_msg(0, (0.0, 0.0, 0.0)), 0)
    inp.on_odom(odom_msg(100 * MS, (0.5, 0.0, 0.0)), 100 * MS)
    inp.on_person(ros.point_to_msg((2.0, 0.0), "base_link", stamp(0)), 0)
    inp.on_scan(scan_msg(100 * MS), 100 * MS)
    inp.on_scan(scan_msg(200 * MS), 200 * MS)
    assert rec.calls[0]["target"] == pytest.approx((1.5, 0.0))  # seen at t = 0, the robot 0.5 m on since
    assert rec.calls[1]["target"] is None  # used once
    inp.on_person(ros.point_to_msg((3.0, 1.0), "odom", stamp(250 * MS)), 250 * MS)  # the odometry frame
    inp.on_scan(scan_msg(240 * MS), 240 * MS)  # older than the person: it waits
    inp.on_scan(scan_msg(300 * MS), 300 * MS)
    assert rec.calls[2]["target"] is None and rec.calls[3]["target"] == pytest.approx((2.5, 1.0))
    inp.on_person(ros.point_to_msg((1.0, 0.0), "map", stamp(300 * MS)), 300 * MS)
    inp.on_person({"header": {"stamp": stamp(300 * MS), "frame_id": "base_link"},
                   "point": {"x": 1.0, "y": math.nan, "z": 0.0}}, 300 * MS)
    inp.on_person(ros.point_to_msg((40.0, 0.0), "base_link", stamp(300 * MS)), 300 * MS)
    inp.on_scan(scan_msg(400 * MS), 400 * MS)
    assert rec.calls[4]["target"] is None and inp.dropped["person"] == 3
    inp.on_person(ros.point_to_msg((2.0, 0.0), "base_link", stamp(400 * MS)), 400 * MS)
    inp.on_imu(imu_msg(850 * MS), 850 * MS)
    inp.on_scan(scan_msg(901 * MS), 901 * MS)  # 0.501 s after it: not seen
    assert rec.calls[5]["target"] is None


def test_bearing_once_and_fresh():
    rec, inp = fed()
    inp.on_imu(imu_msg(0), 0)
    inp.on_bearing({"data": 0.2}, 0)
    inp.on_scan(scan_msg(100 * MS), 100 * MS)
    inp.on_imu(imu_msg(150 * MS), 150 * MS)
    inp.on_scan(scan_msg(200 * MS), 200 * MS)
    inp.on_bearing({"data": 4.0}, 200 * MS)  # beyond pi: dropped
    inp.on_bearing({"data": math.nan}, 200 * MS)
    inp.on_scan(scan_msg(300 * MS), 300 * MS)
    assert [c["bearing"] for c in rec.calls] == [0.2, None, None] and inp.dropped["person_bearing"] == 2


def test_staleness_by_receive_time():
    rec, inp = fed()
    assert inp.stale(400 * MS) == "no heading yet"
    assert inp.stale(501 * MS).startswith("no scan for 0.50")
    inp.on_imu(imu_msg(0), 0)
    cycle = inp.on_scan(scan_msg(600 * MS), 600 * MS)  # the heading is 0.6 s old
    assert (cycle.state, cycle.reason) == ("stale", "heading 0.60 s old") and cycle.command is None
    assert (cycle.v, cycle.omega) == (0.0, 0.0) and not rec.calls
    inp.on_imu(imu_msg(650 * MS), 650 * MS)
    assert inp.stale(700 * MS) is None and inp.on_scan(scan_msg(700 * MS), 700 * MS).command is not None
    assert inp.stale(1201 * MS).startswith("no scan for 0.50")


def _following(inp, ks, heading=True):
    """Cycles ``ks`` (100 ms apart) with the person 2.5 m ahead, the IMU too unless ``heading`` is False."""
    cycles = []
    for k in ks:
        t = k * 100 * MS
        if heading:
            inp.on_imu(imu_msg(t), t)
            inp.on_person(ros.point_to_msg((2.5, 0.0), "base_link", stamp(t)), t)
        cycles.append(inp.on_scan(scan_msg(t), t))
    return cycles


@pytest.mark.parametrize("dropout", ["heading", "scans"])
def test_after_a_stop_the_command_ramps_from_zero_within_the_limits(dropout):
    """The follower at full speed; then 1 s of stale cycles (no IMU) or no scans at all (the node's watchdog
    publishes zero). The first command after is within accel_max of zero over one cycle, and the next ones
    within it of the one before; the tracker still gets the whole gap as dt."""
    rec, inp = fed()
    cfg = rec.inner.config
    before = _following(inp, range(15))
    assert before[-1].v == cfg.v_max  # at full speed
    if dropout == "heading":
        stale = _following(inp, range(15, 25), heading=False)
        assert [c.state for c in stale[-5:]] == ["stale"] * 5 and all(c.v == 0.0 for c in stale[-5:])
    after = _following(inp, range(25, 32))
    assert rec.calls[len(before) + (5 if dropout == "heading" else 0)]["dt"] == pytest.approx(
        0.6 if dropout == "heading" else 1.1)  # the time since the last step
    v = [0.0] + [c.v for c in after]
    steps = np.diff(v)
    assert after[0].state == "following" and 0 < after[0].v <= cfg.accel_max * 0.1 + 1e-12
    assert np.all(np.abs(steps) <= cfg.accel_max * 0.1 + 1e-12), v


def test_a_dropped_scan_is_counted_never_raised():
    rec, inp = fed()
    inp.on_imu(imu_msg(0), 0)
    assert inp.on_scan(scan_msg(0, angle_increment=math.nan), 0) is None
    assert inp.on_scan({"header": {"stamp": stamp(0)}}, 0) is None
    assert inp.dropped["scan"] == 2 and not rec.calls
    assert inp.on_scan(scan_msg(10 * MS, ranges=np.full(181, np.nan)), 10 * MS).command is not None


def test_a_step_that_raises_is_an_error_cycle_and_the_next_goes_on():
    rec, inp = fed()
    inp.on_imu(imu_msg(0), 0)
    real = rec.step

    def broken(*args, **kwargs):
        raise ZeroDivisionError("a bug in the follower")

    rec.step = broken
    cycle = inp.on_scan(scan_msg(0), 0)
    assert (cycle.state, cycle.v, cycle.omega, cycle.command) == ("error", 0.0, 0.0, None)
    assert cycle.reason == "Follower.step raised ZeroDivisionError: a bug in the follower" == inp.last_error
    assert inp.errors == 1
    rec.step = real
    assert inp.on_scan(scan_msg(100 * MS), 100 * MS).command is not None


def test_odometry_whose_difference_overflows_is_dropped_at_the_check():
    rec, inp = fed()
    for k, x in enumerate((1e308, -1e308, 1e9 + 1.0)):  # each finite; 1e308 - -1e308 is not
        t = k * 100 * MS
        inp.on_imu(imu_msg(t), t)
        inp.on_odom(odom_msg(t, (x, 0.0, 0.0)), t)
        assert inp.on_scan(scan_msg(t), t).command is not None
    assert inp.dropped["odom"] == 3 and "farther than 1e+09 m" in inp.last_drop and inp.errors == 0
    assert [c["odometry"] for c in rec.calls] == [None] * 3
    with pytest.raises(ValueError, match=r"odom.pose.pose.position.x: 1e\+308 m is farther than"):
        ros.check_odometry(odom_msg(0, (1e308, 0.0, 0.0)))
    assert ros.check_odometry(odom_msg(0, (5e8, -1e7, 0.0)))[:2] == (5e8, -1e7)  # UTM-sized: taken


def test_several_lasers_go_in_as_a_list_in_order():
    rec, inp = fed(lasers=2)
    inp.on_imu(imu_msg(0), 0)
    assert inp.on_scan(scan_msg(0), 0).reason.startswith("no scan of laser 1")
    inp.on_scan(scan_msg(5 * MS, ranges=np.full(181, 2.0)), 5 * MS, laser=1)
    inp.on_scan(scan_msg(10 * MS), 10 * MS)
    scans = rec.calls[0]["scan"]
    assert isinstance(scans, list) and [s.ranges[0] for s in scans] == [4.0, 2.0]
    _, single = fed(lasers=1)
    single.on_imu(imu_msg(0), 0)
    single.on_scan(scan_msg(0), 0)
    assert isinstance(single.follower.calls[0]["scan"], atstar.Scan)


def test_detections_go_to_a_follower_that_takes_them():
    people = {"header": {"stamp": stamp(0), "frame_id": "base_link"},
              "poses": [{"position": {"x": 2.0, "y": 0.5, "z": 0.0}}, {"position": {"x": 4.0, "y": -1.0, "z": 0.0}}]}
    assert not follower_takes(Recorder(), "detections") and follower_takes(Recorder(True), "detections")
    rec, inp = fed(Recorder(detections=True))
    inp.on_imu(imu_msg(0), 0)
    inp.on_similarities({"data": [0.9, 0.1]}, 0)
    inp.on_people(people, 0)
    inp.on_scan(scan_msg(0), 0)
    inp.on_scan(scan_msg(100 * MS), 100 * MS)
    assert rec.calls[0]["detections"] == [(2.0, 0.5, pytest.approx(0.9)), (4.0, -1.0, pytest.approx(0.1))]
    assert rec.calls[1].get("detections") is None  # used once
    inp.on_similarities({"data": [0.9]}, 100 * MS)  # does not fit: the positions alone, counted
    inp.on_people(people, 150 * MS)
    inp.on_scan(scan_msg(200 * MS), 200 * MS)
    assert rec.calls[2]["detections"] == [(2.0, 0.5), (4.0, -1.0)] and inp.dropped["people_similarity"] == 1
    plain, inp2 = fed()  # today's Follower: no detections keyword, the people are parsed but not passed
    inp2.on_imu(imu_msg(0), 0)
    inp2.on_people(people, 0)
    assert inp2.on_scan(scan_msg(0), 0).inputs["detections"] == [(2.0, 0.5), (4.0, -1.0)]
    assert "detections" not in plain.calls[0]


# ---------------------------------------------------------------------------
# The in-process twin of a ROS 2 run
# ---------------------------------------------------------------------------


def test_sensor_messages_integrate_the_wheel_odometry():
    msgs = SensorMessages(dt=0.1)
    scan = atstar.Scan(np.full(5, 3.0), -0.2, 0.1)
    base = {"scan": scan, "heading": 0.3, "target": None, "bearing": None, "dt": 0.1}
    first = msgs.cycle({**base, "odometry": None}, cycle_stamp_ns(0, 0.1))
    second = msgs.cycle({**base, "odometry": (1.0, 0.0, math.pi / 2), "target": (2.0, 0.0), "bearing": 0.1},
                        cycle_stamp_ns(1, 0.1))
    assert first["person"] is None and first["person_bearing"] is None
    assert ros.pose2d_from_msg(second["odom"]) == pytest.approx((1.0, 0.0, math.pi / 2))
    assert second["person"]["header"]["frame_id"] == "base_link" and second["person_bearing"] == {"data": 0.1}
    assert ros.stamp_ns(second["scan"]) == SIM_T0_NS + 100_000_000


@pytest.mark.parametrize("scene", ["static", "moving"])
def test_a_run_through_messages_is_the_run_up_to_their_rounding(scene):
    plain = sim.simulate(scene, "atstar", seed=3)
    through = sim.simulate(scene, "atstar", seed=3, link=MessageLink)
    again = sim.simulate(scene, "atstar", seed=3, link=MessageLink)
    for key in ("robot_x", "robot_y", "v", "omega"):
        assert np.array_equal(through.log[key], again.log[key])  # deterministic
        assert np.allclose(through.log[key], plain.log[key], atol=0.05)  # float32 ranges, quaternions: near
    assert through.metrics["success"] == plain.metrics["success"]


def test_a_rear_laser_goes_through_messages_as_its_own_scan_topic():
    from atstar.ros.simio import scan_topics

    spec = sim.scenario("moving")
    spec.update(name="moving_rear", duration=6.0, rear_laser={"fov_deg": 180})
    simulation = sim.Simulation(spec, seed=2)
    msgs = SensorMessages().cycle(simulation.sense(), cycle_stamp_ns(0, 0.1))
    assert scan_topics(2) == ["scan", "scan_1"]
    assert msgs["scan"]["header"]["frame_id"] == "laser" and msgs["scan_1"]["header"]["frame_id"] == "laser_1"
    assert len(msgs["scan_1"]["ranges"]) == len(simulation.config.lasers[1].angles)
    plain = sim.simulate(spec, "atstar", seed=2)
    through = sim.simulate(spec, "atstar", seed=2, link=MessageLink)
    for key in ("robot_x", "robot_y", "v", "omega"):
        assert np.allclose(through.log[key], plain.log[key], atol=0.05), key
    assert through.metrics["success"] == plain.metrics["success"]


def test_the_link_refuses_what_the_node_would_drop():
    link = MessageLink(atstar.Follower("astar"), sim.SimConfig())
    bad = {"scan": atstar.Scan(np.full(5, 3.0), -0.2, 0.1), "heading": math.nan, "target": None, "bearing": None,
           "odometry": None}
    with pytest.raises((RuntimeError, ValueError)):
        link.step(bad)


def test_run_bag_replays_as_the_run_through_messages(tmp_path, capsys):
    pytest.importorskip("rosbags", reason="rosbags (the atstar[ros] extra, Python >= 3.10) is not installed")
    spec = sim.scenario("moving")
    spec["duration"] = 4.0
    scen = tmp_path / "short.json"
    scen.write_text(json.dumps(spec))
    out, bag = tmp_path / "out", tmp_path / "bag"
    assert cli.main(["run", "--scenario", str(scen), "--as-messages", "--bag", str(bag), "--out", str(out),
                     "--json"]) == 0
    run = json.loads(capsys.readouterr().out)
    assert run["metrics"]["cycles"] == 40 and (bag / "metadata.yaml").is_file()
    log = np.load(out / "log_moving_atstar.npz")
    assert cli.main(["replay", str(bag), "--scan", "/scan", "--heading", "/imu", "--target", "/person", "--bearing",
                     "/person_bearing", "--odom", "/odom", "--people", "/people", "--out", str(tmp_path / "replayed"),
                     "--no-gif", "--json"]) == 0
    summary = json.loads(capsys.readouterr().out)
    import csv

    with open(tmp_path / "replayed" / "commands.csv") as fh:
        rows = list(csv.DictReader(fh))
    assert summary["scans"] == 40
    assert [float(r["v"]) for r in rows] == log["v"].tolist()
    assert [float(r["omega"]) for r in rows] == log["omega"].tolist()
    assert cli.main(["run", "--scenario", str(scen), "--bag", str(bag), "--out", str(out), "--json"]) == 2
    err = capsys.readouterr().err
    assert err.startswith("atstar run: error: --bag: ") and "exists already" in err and err.count("\n") == 1


def test_heading_plot_leaves_cycles_without_a_heading_empty():
    g = np.array([0.1, np.nan, 3.1, -3.1, np.nan])
    deg = plot.heading_curve_deg(g)
    assert np.isnan(deg[1]) and np.isnan(deg[4])
    assert deg[0] == pytest.approx(math.degrees(0.1)) and deg[3] == pytest.approx(math.degrees(2 * math.pi - 3.1))


# ---------------------------------------------------------------------------
# The parameters and the ros2 commands without ROS
# ---------------------------------------------------------------------------


def test_every_follower_field_is_a_described_parameter():
    from dataclasses import fields

    from atstar.ros import params

    declared = {p.name: p for p in params.parameters()}
    for f in fields(atstar.FollowerConfig):
        if f.name in ("laser_pose", "lasers"):  # the mounts: laser_poses
            continue
        assert f.name in declared, f.name
        assert declared[f.name].description != f"FollowerConfig.{f.name}", f"{f.name}: add it to FOLLOWER_DESCRIPTIONS"
        assert declared[f.name].runtime
    assert declared["turn_start_deg"].range_text == "0 .. 180" and declared["path_mode"].choices == ("pulled", "grid")
    assert declared["v_max"].description.endswith("> 0") and declared["planner"].choices == sim.PLANNERS
    assert len(declared) == len(params.parameters())  # no name twice


def test_follower_config_from_parameters():
    from atstar.ros import params

    values = {p.name: p.default for p in params.parameters()}
    assert params.follower_config(values) == atstar.FollowerConfig()
    got = params.follower_config({**values, "v_max": 0.7, "laser_poses": [0.2, 0.0, 0.1],
                                  "candidate_radii": [4.0, 8.0]})
    assert (got.v_max, got.laser_pose, got.candidate_radii) == (0.7, (0.2, 0.0, 0.1), (4.0, 8.0))
    with pytest.raises(ValueError, match=r"laser_poses: expected 3 numbers \(x, y, yaw\) per laser, 6 for 2"):
        params.follower_config({**values, "scan_topics": ["a", "b"]})
    if not hasattr(atstar.FollowerConfig(), "lasers"):
        with pytest.raises(ValueError, match="2 lasers need a follower with FollowerConfig.lasers"):
            params.follower_config({**values, "scan_topics": ["a", "b"], "laser_poses": [0.0] * 6})
    with pytest.raises(ValueError, match="turn_stop_deg"):
        params.follower_config({**values, "turn_stop_deg": 90.0})


def test_params_module_prints_the_table_and_the_file(capsys):
    import yaml

    from atstar.ros import params

    assert params.main(["--table"]) == 0 and capsys.readouterr().out.startswith("| parameter | type |")
    assert params.main(["--yaml"]) == 0
    values = yaml.safe_load(capsys.readouterr().out)["atstar_follower"]["ros__parameters"]
    assert values["v_max"] == 1.5 and values["scan_topics"] == ["scan"] and values["candidate_radii"] == [4.0, 8.0, 12.0]
    assert params.main([]) == 2 and "usage" in capsys.readouterr().err


def test_ros2_commands_without_rclpy_say_what_to_install(capsys, monkeypatch):
    monkeypatch.setitem(sys.modules, "rclpy", None)  # import rclpy now raises ImportError
    for argv in (["ros2", "follow"], ["ros2", "sim", "--scenario", "static"]):
        assert cli.main(argv) == 2
        err = capsys.readouterr().err
        assert err.count("\n") == 1 and "atstar ros2 needs ROS 2 Jazzy's rclpy" in err and "atstar[ros2]" in err


def test_ros_args_go_only_to_ros2_commands(capsys):
    with pytest.raises(SystemExit) as exc:
        cli.main(["scenario", "list", "--ros-args", "-p", "x:=1"])
    assert exc.value.code == 2
    err = capsys.readouterr().err
    assert "--ros-args: only 'atstar ros2' commands take ROS arguments" in err and err.count("\n") == 1
    assert cli.ros2.split_ros_args(["ros2", "follow", "--ros-args", "-p", "v_max:=1.0"]) == \
        (["ros2", "follow"], ["-p", "v_max:=1.0"])


def test_ros2_sim_checks_its_arguments_before_ros(capsys):
    assert cli.main(["ros2", "sim", "--scenario", "static", "--rate", "0"]) == 2
    assert "--rate: expected a real-time factor > 0, got 0.0" in capsys.readouterr().err
    assert cli.main(["ros2", "sim"]) == 2
    assert "--scenario: required" in capsys.readouterr().err
    with pytest.raises(SystemExit):
        cli.main(["ros2"])
    assert "say which: atstar ros2 follow or atstar ros2 sim" in capsys.readouterr().err


def test_set_target_waits_for_a_follower_that_can_switch_and_a_first_cycle():
    from atstar.ros.inputs import choose_nearest_ahead, nearest_ahead

    class P:
        def __init__(self, pid, xy):
            self.id, self.xy = pid, xy

    people = [P(1, (2.5, 1.0)), P(2, (1.0, 0.5)), P(3, (-0.5, 0.0)), P(4, (3.5, 0.0))]
    assert nearest_ahead(people).id == 2 and nearest_ahead([P(3, (-0.5, 0.0))]) is None
    ok, text = choose_nearest_ahead(atstar.Follower("astar"), None)  # before the node's first cycle
    assert not ok and text == "no cycle yet: nobody tracked (call again after the first scan)"
    ok, text = choose_nearest_ahead(object(), None)
    assert not ok and "cannot switch" in text

    class Switching:
        chosen = None

        def set_target(self, track_id):
            self.chosen = track_id

    class Cmd:
        pass

    cmd = Cmd()
    cmd.people = people
    f = Switching()
    assert choose_nearest_ahead(f, cmd) == (True, "following track 2 at (1.00, 0.50) m") and f.chosen == 2
    cmd.people = [P(4, (3.5, 0.0))]
    assert choose_nearest_ahead(f, cmd) == (False, "no tracked person ahead within 3 m")
