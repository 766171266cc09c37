"""The following stack as a library (ALGORITHM.md §11): scans, the window's
margins, memory, tracking, the controller's states, the composed Follower, and
the whole loop as a robot meets it (lost target round a corner, collisions,
keeping up with a walker)."""

from __future__ import annotations

import math
from types import SimpleNamespace

import numpy as np
import pytest

import atstar
import atstar.sim as sim
from atstar.follow import (
    STATES,
    Controller,
    Estimate,
    Follower,
    FollowerConfig,
    Perception,
    Scan,
    Tracker,
    as_scan,
    cluster_points,
    rasterize,
    scan_points,
)
from atstar.sim.scenarios import l_corridor, person_path_problem, random_scenario, static_target_scenario

CFG = FollowerConfig()
#: The first release's sensors (the oracle camera, people as body discs for the laser): the tests of the
#: following stack's behaviour that were written for them run with them, and again with the sensors as
#: they are (the default): since the multi-person tracker (issue 30) both pass.
FIRST_RELEASE = {"detector": "ideal", "people": {"model": "disc"}}


# ------------------------------------------------------------------ scans


def test_scan_rep117_and_laser_pose():
    scan = Scan([1.0, math.inf, -math.inf, math.nan, 9.0, 0.05, 2.0], angle_min=-math.pi / 2,
                angle_increment=math.pi / 6, range_min=0.1, range_max=8.0)
    pts, beams = scan_points(scan)
    # a finite return, "too close" as a point at range_min, nothing for +inf / NaN / out of range
    assert beams.tolist() == [0, 2, 6]
    assert np.allclose(pts[0], (0.0, -1.0)) and np.allclose(pts[1], (0.1 * math.cos(-math.pi / 6), -0.05))
    assert np.allclose(pts[2], (0.0, 2.0))
    shifted, _ = scan_points(scan, (0.2, 0.1, math.pi / 2))  # mounted 0.2 m ahead, 0.1 m left, looking left
    assert np.allclose(shifted[0], (1.2, 0.1))


def test_as_scan_accepts_messages_dicts_and_namespaces():
    fields = {"angle_min": -0.5, "angle_increment": 0.25, "range_min": 0.0, "range_max": 8.0, "ranges": [1, 2, 3, 4, 5]}
    a, b = as_scan(fields), as_scan(SimpleNamespace(**fields))
    assert a == as_scan(a) and np.array_equal(a.ranges, b.ranges) and a.angles[-1] == pytest.approx(0.5)
    with pytest.raises(TypeError, match="missing angle_increment"):
        as_scan({"angle_min": 0.0, "ranges": [1.0]})
    with pytest.raises(ValueError, match="ranges: expected a non-empty"):
        Scan([], 0.0, 0.1)
    with pytest.raises(ValueError, match="nonzero increment"):
        Scan([1.0], 0.0, 0.0)
    with pytest.raises(ValueError, match="range_max"):
        Scan([1.0], 0.0, 0.1, range_min=2.0, range_max=1.0)


# ------------------------------------------------------------------ the window


def square_distance(points, cells, cell):
    """Distance (m) from each point to each cell's square (cells in window units, robot at (25, 0))."""
    cx, cy = cells[:, 1] * cell, (cells[:, 0] - 25) * cell
    dx = np.maximum(np.abs(points[:, None, 0] - cx[None]) - cell / 2, 0)
    dy = np.maximum(np.abs(points[:, None, 1] - cy[None]) - cell / 2, 0)
    return np.hypot(dx, dy)


def test_window_keeps_the_margin_from_every_hit_counting_the_rounding():
    rng = np.random.default_rng(5)
    for _ in range(30):
        pts = np.column_stack([rng.uniform(-0.6, 5.6, 40), rng.uniform(-3.0, 3.0, 40)])
        free, nearest = rasterize(pts, CFG)
        assert nearest == pytest.approx(np.hypot(pts[:, 0], pts[:, 1]).min())
        cells = np.argwhere(free)
        own = np.hypot(cells[:, 1] * 0.1, (cells[:, 0] - 25) * 0.1) <= CFG.inflation + 1e-9  # the robot's neighbourhood
        d = square_distance(pts, cells[~own], CFG.cell).min(axis=0)
        assert d.min() >= CFG.inflation - 1e-9  # every point of every walkable cell keeps radius + margin
        # and the inflation is not wider than it must be: a blocked cell's square comes within it
        blocked = np.argwhere(~free)
        away = np.hypot(blocked[:, 1] * 0.1, (blocked[:, 0] - 25) * 0.1) > CFG.inflation + 1e-9
        assert (square_distance(pts, blocked[away], CFG.cell).min(axis=0) < CFG.inflation + 1e-9).all()
        # in the robot's neighbourhood a cell is blocked exactly when a hit is within the robot's radius
        zone = np.argwhere(np.hypot(*np.mgrid[-25:25, 0:50]) * 0.1 <= CFG.inflation + 1e-9) + (25, 0) - (25, 0)
        zone = zone[(zone[:, 0] >= 0)]
        rows = np.argwhere(np.ones((50, 50), bool))
        rows = rows[np.hypot(rows[:, 1] * 0.1, (rows[:, 0] - 25) * 0.1) <= CFG.inflation + 1e-9]
        touch = square_distance(pts, rows, CFG.cell).min(axis=0) < CFG.robot_radius
        own = (rows == (25, 0)).all(axis=1)
        touch[own] = nearest < CFG.robot_radius  # the robot's own cell: contact with its disc only
        assert np.array_equal(~free[rows[:, 0], rows[:, 1]], touch)
    # a hit just outside the window still blocks the border cells its inflation reaches
    free, _ = rasterize(np.array([[2.0, 2.6]]), CFG)
    assert not free[49, 20]


def test_window_clears_the_margin_around_the_robot_but_never_contact():
    close = np.array([[0.31, 0.0]])  # inside the margin (0.35), outside the radius (0.25)
    free, nearest = rasterize(close, CFG)
    assert nearest == pytest.approx(0.31) and free[25, 0]  # the robot can plan its way out
    assert not free[25, 1]  # but a cell whose square is within its radius of the hit stays blocked
    path = atstar.astar(free, (25, 0), (25, 49))
    assert path is not None
    touching = np.array([[0.2, 0.0]])
    free, nearest = rasterize(touching, CFG)
    assert nearest < CFG.robot_radius and not free[25, 0]  # contact: never cleared


def test_perception_clears_the_person_and_remembers_what_it_passed():
    p = Perception(CFG)
    scan = Scan(np.full(361, np.inf), -math.pi / 2, math.radians(0.5), 0.0, 8.0)
    # an obstacle 0.6 m to the left, in view now
    scan.ranges[360] = 0.6
    view = p.build(scan, scan_points(scan)[0], None)
    assert not view.free[31:, 0].all()
    # the robot drives 0.5 m on: the obstacle is now behind-left, outside the 180 degree field of view
    empty = Scan(np.full(361, np.inf), -math.pi / 2, math.radians(0.5), 0.0, 8.0)
    p.carry(0.5, 0.0, 0.0, 0.1)
    view = p.build(empty, scan_points(empty)[0], None)
    assert len(view.points) == 1 and np.allclose(view.points[0], (-0.5, 0.6))  # remembered, carried
    for _ in range(int(round(CFG.memory / 0.1))):
        p.carry(0.0, 0.0, 0.0, 0.1)
        view = p.build(empty, scan_points(empty)[0], None)
    assert len(view.points) == 0  # forgotten after `memory` seconds
    # the person's own returns (their track's points) are cleared for a fresh estimate, not for a stale one
    person = Scan(np.full(361, np.inf), -math.pi / 2, math.radians(0.5), 0.0, 8.0)
    person.ranges[175:186] = 2.0
    pts, _ = scan_points(person)
    seen = Estimate((2.1, 0.0), (0.0, 0.0), True, 0.0, np.arange(len(pts), dtype=np.intp))
    stale = Estimate((2.1, 0.0), (0.0, 0.0), False, 1.0, np.arange(len(pts), dtype=np.intp))
    assert Perception(CFG).build(person, pts, seen).free.all()
    assert not Perception(CFG).build(person, pts, stale).free.all()
    # a bystander beside them (0.4 m to the side, within person_radius + person_clear of the estimate)
    # is not the person: their returns stay obstacles
    bystander = Scan(np.full(361, np.inf), -math.pi / 2, math.radians(0.5), 0.0, 8.0)
    bystander.ranges[175:186] = 2.0
    bystander.ranges[192:196] = 2.05
    pts, _ = scan_points(bystander)
    own = np.arange(11, dtype=np.intp)  # the person's eleven returns come first in beam order
    view = Perception(CFG).build(bystander, pts, Estimate((2.1, 0.0), (0.0, 0.0), True, 0.0, own))
    assert len(view.points) == 4 and (view.points[:, 1] > 0.2).all()
    assert not view.free.all()


# ------------------------------------------------------------------ tracking


def test_clusters_static_and_foreground():
    # a person-like arc in front of a wall
    wall = np.column_stack([np.full(20, 3.0), np.linspace(-1.0, 1.0, 20)])
    arc = np.column_stack([1.5 + 0.0 * np.arange(5), np.linspace(-0.15, 0.15, 5)])
    pts = np.concatenate([wall[:8], arc, wall[12:]])
    c = cluster_points(pts, 0.15, 0.3, old=wall)
    assert len(c.start) == 3
    person = int(np.argmin(c.centre[:, 0]))
    assert c.foreground[person] and not c.static[person]
    assert c.static[[i for i in range(3) if i != person]].all()  # the wall was there before
    assert not c.foreground[[i for i in range(3) if i != person]].any()  # its pieces end at the person's edges
    assert c.centre[person, 0] == pytest.approx(1.5 + 2 / math.pi * 0.3)  # the body's centre behind the arc


def walk_past_a_box(config=None, camera_range=True, sensors=FIRST_RELEASE):
    spec = {"name": "past_box", "duration": 8.0,
            "person": {"kind": "waypoints", "x": 1.8, "y": 0.0, "speed": 1.1, "points": [[3.4, 0.0], [7.0, 0.0]]},
            "obstacles": [{"type": "box", "x": 3.4, "y": -0.6, "width": 0.6, "height": 0.5, "low": True}], **sensors}
    assert person_path_problem(spec) is None
    return sim.simulate(spec, "atstar", seed=1, config=sim.SimConfig(camera_range=camera_range, **(config or {})))


@pytest.mark.parametrize("camera_range", [True, False])
def test_the_estimate_stays_on_a_person_passing_close_to_a_box(camera_range):
    stays_on_the_person(walk_past_a_box(camera_range=camera_range))


@pytest.mark.parametrize("camera_range", [True, False])
def test_the_estimate_stays_on_a_person_passing_close_to_a_box_with_the_sensors_as_they_are(camera_range):
    stays_on_the_person(walk_past_a_box(camera_range=camera_range, sensors={}))


def stays_on_the_person(run):
    log = run.log
    have = np.isfinite(log["target_x"])
    assert have.mean() > 0.95
    err = np.hypot(log["target_x"] - log["person_x"], log["target_y"] - log["person_y"])[have]
    assert err.max() <= 0.3, err.max()  # never captured by the box 0.25 m beside the person's route


def test_tracker_ignores_a_detection_far_from_the_prediction():
    # A detector's false positive that passed its appearance score, 5 m from where the person stands
    # (the static demo, seed 0, cycle 34 with the detector model): not the person; nor is its bearing.
    t = Tracker(CFG)
    pose = (0.0, 0.0, 0.0)
    body = np.column_stack([np.full(5, 3.0), np.linspace(-0.12, 0.12, 5)])
    wall = np.column_stack([np.full(9, 6.0), np.linspace(4.6, 5.4, 9)])  # something person-wide there
    for _ in range(5):
        est = t.update(np.concatenate([body, wall]), pose, 0.1, detection=(3.05, 0.0), bearing=0.0)
    assert est is not None and est.seen and est.xy[0] == pytest.approx(3.1, abs=0.15)
    est = t.update(wall, pose, 0.1, detection=(6.1, 5.0), bearing=math.atan2(5.0, 6.1))
    assert est is not None and not est.seen and math.hypot(est.xy[0] - 3.1, est.xy[1]) < 0.3
    # within gate_max of the prediction a detection is taken
    est = t.update(np.concatenate([body, wall]), pose, 0.1, detection=(3.5, 0.5))
    assert est.seen


def test_tracker_does_not_take_a_static_obstacle_for_a_walking_person():
    t = Tracker(CFG)
    box = np.column_stack([np.full(6, 2.0), np.linspace(0.6, 0.9, 6)])  # a box face 2 m ahead, left
    pose = (0.0, 0.0, 0.0)
    # a person walking away at 1 m/s, straight ahead, seen by the laser
    for k in range(10):
        body = np.column_stack([np.full(9, 1.5 + 0.1 * k), np.linspace(-0.27, 0.27, 9)])  # a body, not legs
        est = t.update(np.concatenate([body, box]), pose, 0.1, bearing=0.0, old=box if k else None)
    assert est is not None and est.seen and est.velocity[0] == pytest.approx(1.0, abs=0.25)
    # the person vanishes; the box is near the prediction, but static: the track coasts on
    for _ in range(5):
        est = t.update(box, pose, 0.1, old=box)
        assert est is not None and not est.seen and est.xy[1] < 0.3
    # without any sighting for lost_timeout the track is dropped
    for _ in range(int(CFG.lost_timeout / 0.1) + 1):
        est = t.update(np.zeros((0, 2)), pose, 0.1)
    assert est is None and t.ever_seen


def test_after_a_gap_an_unconfirmed_cluster_must_be_near_the_prediction():
    # A person standing 4 m ahead, seen; then hidden (behind a low box) for 1 s; then a box face
    # the laser never saw before shows up 1.2 m from the prediction, in the open: "not static",
    # but too far from where a standing person can be without the camera's confirmation.
    t = Tracker(CFG)
    pose = (0.0, 0.0, 0.0)
    body = np.column_stack([np.full(9, 4.0), np.linspace(-0.27, 0.27, 9)])  # wider than legs: a body
    centre = 4.0 + 2 / math.pi * 0.3
    for _ in range(5):
        est = t.update(body, pose, 0.1, bearing=0.0)
    assert est is not None and est.seen
    for _ in range(10):
        est = t.update(np.zeros((0, 2)), pose, 0.1)
    face = np.column_stack([np.full(5, 3.0), np.linspace(0.7, 0.95, 5)])
    est = t.update(face, pose, 0.1)
    assert est is not None and not est.seen and est.xy[0] == pytest.approx(centre, abs=0.05)
    # the person, still standing there before a far wall, seen by the laser only: re-acquired
    wall_r = np.column_stack([np.full(8, 7.0), np.linspace(-2.0, -0.6, 8)])
    wall_l = np.column_stack([np.full(8, 7.0), np.linspace(0.6, 2.0, 8)])
    est = t.update(np.concatenate([wall_r, body, wall_l]), pose, 0.1)
    assert est is not None and est.seen and est.xy[0] == pytest.approx(centre, abs=0.05)


# ------------------------------------------------------------------ the controller


def estimate(x, y, seen=True, vel=(0.0, 0.0)):
    return Estimate((x, y), vel, seen, 0.0 if seen else 1.5, np.zeros(0, dtype=np.intp))


def test_searching_near_the_prediction_stops_to_look():
    # unseen (0.5 s), the prediction 1.3 m away at 50° (outside a 60° camera): stop and face it
    c = Controller(CFG)
    x, y = 1.3 * math.cos(math.radians(50)), 1.3 * math.sin(math.radians(50))
    est = Estimate((x, y), (0.0, 0.0), False, 0.5, np.zeros(0, dtype=np.intp))
    v, w, state = c.step(est, 0.0, True, 0.1)  # the plan says straight ahead
    assert state == "searching" and v == 0.0 and w == pytest.approx(CFG.omega_max)
    # farther than follow_distance + look_distance: drive along the plan
    est = Estimate((2.0 * x, 2.0 * y), (0.0, 0.0), False, 0.5, np.zeros(0, dtype=np.intp))
    v, w, state = Controller(CFG).step(est, 0.0, True, 0.1)
    assert state == "searching" and v > 0 and w == 0.0


def test_controller_states():
    # the controller gives the desired command; the limits and the checks come after it (test_safety.py)
    c = Controller(CFG)
    assert c.step(None, None, False, 0.1)[2] == "no_target"
    assert c.step(None, None, True, 0.1)[2] == "lost"
    assert c.step(estimate(3.0, 0.0), None, True, 0.1) == (0.0, 0.0, "waiting")  # no path: wait first
    v, w, state = c.step(estimate(0.8, 0.1), 0.1, True, 0.1)
    assert state == "close" and v == 0.0 and w > 0
    c.reset()
    v, _, state = c.step(estimate(4.0, 0.0), 0.0, True, 0.1)
    assert state == "following" and v == pytest.approx(CFG.v_max)  # the desired speed; the ramp is the limits'
    v, w, _ = c.step(estimate(4.0, 0.0), math.radians(50), True, 0.1)  # beyond the heading-error limit
    assert v == 0.0 and w == CFG.omega_max
    c.reset()
    # not seen: turning starts beyond 60 deg, stops within 30 deg (hysteresis)
    assert c.step(estimate(0.5, 1.5, seen=False), 0.2, True, 0.1)[2] == "turning"  # 72 deg
    assert c.step(estimate(2.0, 1.5, seen=False), 0.2, True, 0.1)[2] == "turning"  # 37 deg: still turning
    assert c.step(estimate(2.0, 0.5, seen=False), 0.2, True, 0.1)[2] == "searching"  # 14 deg: drives
    assert c.step(estimate(2.0, 1.5, seen=False), 0.2, True, 0.1)[2] == "searching"  # 37 deg: no turn yet
    # seen behind or beside (beyond face_start_deg): turned to in place, until within turn_stop_deg
    c.reset()
    assert c.step(estimate(-2.0, 1.5), 0.0, True, 0.1) == (0.0, CFG.omega_max, "turning")
    assert c.step(estimate(1.0, 1.0), 0.0, True, 0.1)[2] == "turning"  # 45 deg: still turning
    assert c.step(estimate(2.0, 0.5), 0.0, True, 0.1)[2] == "following"
    # blocked: wait for wait_time, then recover (back off only where the space behind is known free)
    c.reset()
    states = [c.step(estimate(3.0, 0.0), None, True, 0.1)[2] for _ in range(12)]
    assert states[:10] == ["waiting"] * 10 and states[10] == "recovering"
    c.reset()
    c.may_reverse = True
    for _ in range(10):
        c.step(estimate(3.0, 0.0), None, True, 0.1)
    v, w, state = c.step(estimate(3.0, 0.0), None, True, 0.1)
    assert state == "recovering" and v == -CFG.backoff_speed and w == 0.0
    assert set(STATES) == {"following", "close", "searching", "turning", "waiting", "recovering", "emergency_stop",
                           "lost", "no_target", "sensor_fault"}


def test_follower_turns_toward_a_person_who_left_the_field_of_view():
    f = Follower("atstar")
    angles = np.radians(np.linspace(-90, 90, 361))

    def scan_with(person):
        ranges = np.full(361, np.inf)
        if person is not None:  # a body of radius 0.3 m: the beams that hit it
            d, b = math.hypot(*person), math.atan2(person[1], person[0])
            hit = np.abs(angles - b) < math.asin(min(1.0, 0.3 / d))
            ranges[hit] = d - 0.3 * np.cos(np.arcsin(np.clip(np.sin(angles[hit] - b) * d / 0.3, -1, 1)))
        return Scan(ranges, -math.pi / 2, math.radians(0.5), 0.0, 8.0)

    # seen ahead-left, then walking left and back out of the laser's 180 degrees
    track = [(2.0, 0.5), (1.8, 0.8), (1.5, 1.1), (1.1, 1.4), (0.7, 1.7), (0.3, 2.0), (-0.1, 2.3)]
    for p in track:
        cmd = f.step(scan_with(p), 0.0, bearing=math.atan2(p[1], p[0]) if abs(math.atan2(p[1], p[0])) < 0.5 else None,
                     odometry=(0.0, 0.0, 0.0))
    states = []
    for _ in range(int(CFG.turn_delay / 0.1) + 5):  # turning starts once the person is unseen for turn_delay
        cmd = f.step(scan_with(None), 0.0, odometry=(0.0, 0.0, 0.0))
        states.append(cmd.state)
        assert cmd.v == 0.0 or cmd.state != "turning"
    assert "turning" in states and cmd.omega > 0  # toward the side the person left by


def test_follower_config_validation():
    with pytest.raises(ValueError, match="v_max: expected a value > 0"):
        FollowerConfig(v_max=0)
    with pytest.raises(ValueError, match="turn_stop_deg"):
        FollowerConfig(turn_start_deg=20, turn_stop_deg=40)
    with pytest.raises(ValueError, match="laser_pose"):
        FollowerConfig(laser_pose=(0.0, 1.0))
    with pytest.raises(ValueError, match="unknown key.*'vmax'"):
        FollowerConfig.from_dict({"vmax": 1.0})
    assert FollowerConfig.from_dict({"v_max": 1.0}).v_max == 1.0


def test_follower_step_input_errors():
    f = Follower("astar")
    scan = {"angle_min": -1.0, "angle_increment": 0.1, "ranges": [5.0] * 21}
    with pytest.raises(ValueError, match="heading"):
        f.step(scan, math.nan)
    with pytest.raises(ValueError, match="target"):
        f.step(scan, 0.0, target=(1.0, math.inf))
    with pytest.raises(TypeError, match="bearing"):
        f.step(scan, 0.0, bearing="left")
    with pytest.raises(ValueError, match="odometry"):
        f.step(scan, 0.0, odometry=(0.1, 0.0))
    with pytest.raises(ValueError, match="dt"):
        f.step(scan, 0.0, dt=0)
    with pytest.raises(ValueError, match="planner: expected one of"):
        Follower("dijkstra")
    with pytest.raises(TypeError, match="config"):
        Follower("astar", config={"v_max": 1})
    cmd = f.step(scan, 0.0, target=(3.0, 0.2))
    assert cmd.state == "following" and cmd.goal is not None and cmd.plan is not None
    assert set(cmd.timings) == {"perception", "tracking", "planning", "control", "safety", "total"}
    assert cmd.safety is not None and cmd.safety.action == "none"


# ------------------------------------------------------------------ the composed loop


@pytest.mark.parametrize("planner", ["atstar", "hysteresis"])
def test_stepping_a_follower_by_hand_gives_the_simulators_commands(planner):
    run = sim.simulate("moving", planner, seed=2, record_inputs=True)
    f = Follower(planner)
    got = [f.step(i["scan"], i["heading"], i["target"], bearing=i["bearing"], odometry=i["odometry"], dt=i["dt"],
                  detections=i["people"])
           for i in run.inputs]
    assert np.array_equal([c.v for c in got], run.log["v"])
    assert np.array_equal([c.omega for c in got], run.log["omega"])
    assert [c.state for c in got] == run.log["state"].tolist()


def lost_round_a_corner(sensors):
    good = lost_sight = 0
    for i in range(20):
        spec = {**l_corridor(i, lead=6.0, corner=(1.0, 2.0)), **sensors}
        assert person_path_problem(spec) is None
        run = sim.simulate(spec, "atstar", seed=i)
        log = run.log
        gap = math.hypot(log["person_x"][-1] - log["robot_x"][-1], log["person_y"][-1] - log["robot_y"][-1])
        good += gap <= 2.0 and run.metrics["collisions"] == 0
        lost_sight += (~log["target_seen"]).sum() >= 5  # out of sight for half a second at least
    return good, lost_sight


def test_lost_target_round_a_corner():
    """L-shaped corridors (ALGORITHM.md §11): the person turns 90 degrees out of sight."""
    good, lost_sight = lost_round_a_corner(FIRST_RELEASE)
    assert lost_sight >= 15  # the scenes do test the lost-target behaviour
    assert good >= 18


def test_lost_target_round_a_corner_with_the_sensors_as_they_are():
    good, _ = lost_round_a_corner({})
    assert good >= 18


def at_fault_runs(sensors):
    scenes = [sim.scenario(n) for n in sorted(sim.SCENARIOS)] + [random_scenario(i) for i in range(12)]
    scenes += [static_target_scenario(i) for i in range(8)]
    bad = []
    for spec in scenes:
        assert person_path_problem(spec) is None, spec["name"]
        for planner in ("atstar", "astar"):
            m = sim.simulate({**spec, **sensors}, planner, seed=3).metrics
            if m["collisions_at_fault"]:
                bad.append((spec["name"], planner))
    return bad


def test_no_at_fault_collisions_on_possible_scenes():
    assert at_fault_runs(FIRST_RELEASE) == []


def test_no_at_fault_collisions_with_the_sensors_as_they_are():
    assert at_fault_runs({}) == []


def keeps_up(sensors):
    rng = np.random.default_rng(21)
    for i in range(4):
        spec = {**random_scenario(100 + i, person_speed=float(rng.uniform(0.9, 1.3)), density=0.3), **sensors}
        run = sim.simulate(spec, "atstar", seed=i)
        assert run.metrics["mean_follow_distance_m"] < 2.0, i
        assert run.metrics["collisions_at_fault"] == 0, i


def test_keeps_up_with_a_walker():
    keeps_up(FIRST_RELEASE)


def test_keeps_up_with_a_walker_with_the_sensors_as_they_are():
    keeps_up({})


def test_overtaken_from_behind_is_struck():
    spec = {"duration": 6.0, "person": {"kind": "line", "x": 2.0, "y": 0.0, "velocity": [0.6, 0.0]},
            "obstacles": [{"type": "disc", "r": 0.3, "track": [[0.0, -2.0, 0.0], [6.0, 10.0, 0.0]]}]}
    m = sim.simulate(spec, "atstar", seed=0).metrics
    # a contact all the same (every contact counts, ALGORITHM.md §11); "at fault" is the secondary label
    assert m["collisions"] >= 1 and m["collisions_struck"] >= 1 and m["collisions_at_fault"] == 0
    assert m["collisions_people"] == m["collisions"] and not m["success"]


def test_after_halt_the_command_ramps_from_standstill_over_one_cycle():
    """Follower.halt(): the robot was stopped from outside. The next command starts from zero, within accel_max
    over the last cycle's dt, not over the (long) dt since the last step; without halt it resumes at once."""
    scan = atstar.Scan(np.full(181, 4.0), -math.pi / 2, math.pi / 180, 0.0, 8.0)

    def at_speed():
        follower = atstar.Follower("astar")
        for _ in range(15):
            cmd = follower.step(scan, 0.0, (2.5, 0.0), odometry=(0.0, 0.0, 0.0), dt=0.1)
        assert cmd.v == follower.config.v_max
        return follower

    resumed = at_speed().step(scan, 0.0, (2.5, 0.0), odometry=(0.0, 0.0, 0.0), dt=1.0)
    assert resumed.v == atstar.FollowerConfig().v_max  # its own last command: no ramp
    follower = at_speed()
    follower.halt()
    first = follower.step(scan, 0.0, (2.5, 0.0), odometry=(0.0, 0.0, 0.0), dt=1.0)
    second = follower.step(scan, 0.0, (2.5, 0.0), odometry=(0.0, 0.0, 0.0), dt=0.1)
    accel = follower.config.accel_max
    assert first.state == "following" and 0 < first.v <= accel * 0.1 + 1e-12
    assert second.v - first.v <= accel * 0.1 + 1e-12
