"""The safety layer (docs/algorithm.md §11): the check and the collision monitor
on synthetic predictions, the vehicle limits, the recovery from a blocked path,
the latency of the simulator's actuation, and the closed-loop scenes of issue 22
(the person behind the robot, walkers from the side and from behind, a door
frame, door passages)."""

from __future__ import annotations

import math

import numpy as np
import pytest

import atstar.sim as sim
from atstar.follow import ACTIONS, Follower, FollowerConfig, PredictedPeople, Safety, Scan
from atstar.frames import arc_pose
from atstar.sim.runner import SimConfig
from atstar.sim.safety_scenes import crowd_scenario, door_scenario, office_door_scenario, walk
from atstar.sim.scenarios import check_scenario, person_path_problem

CFG = FollowerConfig()
NONE = PredictedPeople.none(21)


def wall(x, half=1.0, step=0.05):
    """Points of a wall across the robot's path at x (robot frame)."""
    ys = np.arange(-half, half + 1e-9, step)
    return np.column_stack([np.full_like(ys, x), ys])


def person(x, y, vx, vy, followed=False, steps=21, step=0.1, radius=0.3):
    t = np.arange(steps) * step
    xy = np.stack([x + vx * t, y + vy * t], axis=1)[None]
    return PredictedPeople.of(xy, np.full((1, steps), radius), [followed], step)


# ------------------------------------------------------------------ the check and the monitor alone


def test_predicted_people_are_checked():
    with pytest.raises(ValueError, match=r"xy: expected an \(n, K, 2\)"):
        PredictedPeople.of(np.zeros((2, 3)), 0.3, [False, False], 0.1)
    with pytest.raises(ValueError, match="followed: expected 1 flags"):
        PredictedPeople.of(np.zeros((1, 3, 2)), 0.3, [False, True], 0.1)
    with pytest.raises(ValueError, match="step"):
        PredictedPeople.of(np.zeros((1, 3, 2)), 0.3, [False], 0.0)
    with pytest.raises(ValueError, match="radius"):
        PredictedPeople.of(np.zeros((1, 3, 2)), -0.3, [False], 0.1)
    with pytest.raises(TypeError, match="people_xy"):
        Safety()._core.step(0.0, 0.0, 0.0, 0.0, 0.1, 0.0, np.zeros((0, 2)), np.zeros((1, 2)), np.zeros((1, 1)),
                            np.zeros(1, dtype=bool), 0.1)


def test_config_validates_the_safety_fields():
    with pytest.raises(ValueError, match="safety_check: expected one of rollout"):
        FollowerConfig(safety_check="dwa")
    with pytest.raises(ValueError, match="emergency_decel"):
        FollowerConfig(emergency_decel=1.0)
    with pytest.raises(ValueError, match="people_time"):
        FollowerConfig(people_time=3.0)
    with pytest.raises(ValueError, match="alpha_max: expected a value > 0"):
        FollowerConfig(alpha_max=0.0)
    with pytest.raises(ValueError, match="slowdown_ratio"):
        FollowerConfig(slowdown_ratio=2.0)


def test_one_footprint_type_from_the_config_to_the_core():
    """One C++ Footprint (cpp/include/atstar/footprint.hpp) for the checks, the scan reading and the
    contacts: two classes of one name in one module broke the one-definition rule."""
    from conftest import REPO

    from atstar import _core
    from atstar.follow import Footprint

    headers = sorted((REPO / "cpp" / "include").rglob("*.hpp"))
    import re

    defined = [h.name for h in headers if re.search(r"\b(class|struct)\s+Footprint\b\s*[{:]", h.read_text())]
    assert defined == ["footprint.hpp"]
    box = Footprint([[-0.25, -0.33], [0.9, -0.33], [0.9, 0.33], [-0.25, 0.33]])
    safety = Safety(FollowerConfig(footprint=box))
    assert safety.footprint == box and Safety(FollowerConfig(robot_radius=0.3)).footprint == Footprint(0.3)
    pts = np.array([[1.2, 0.0], [0.0, 0.5], [0.1, 0.1], [-0.6, 0.4]])
    assert [safety._core.clearance(x, y) for x, y in pts] == box.distance(pts).tolist()
    with pytest.raises(TypeError):
        _core.SafetyCore(0.25, _core.SafetyOptions())  # a footprint object, not a radius
    defaults = _core.SafetyOptions()
    assert (defaults.v_samples, defaults.omega_samples, defaults.window_time, defaults.vo_turn_time) == (7, 9, 0.5, 0.5)
    with pytest.raises(ValueError, match="mode"):
        defaults.mode = 3


@pytest.mark.parametrize("check", ["rollout", "velocity_obstacle"])
def test_check_keeps_a_crossing_walker_at_people_time(check):
    cfg = FollowerConfig(safety_check=check)
    s = Safety(cfg)
    walker = person(1.6, -1.4, 0.0, 1.2)  # will cross 1.6 m ahead in about a second
    free = s.step((1.2, 0.0), (1.2, 0.0), np.zeros((0, 2)), NONE, 0.1)
    assert free.passed and free.v == 1.2 and free.action == "none"
    r = s.step((1.2, 0.0), (1.2, 0.0), np.zeros((0, 2)), walker, 0.1)
    assert not r.passed and r.evaluated > 1
    assert abs(r.v - 1.2) <= CFG.decel_max * 0.1 + 1e-9 and abs(r.omega) <= CFG.alpha_max * 0.1 + 1e-9
    _, others = s.times(r.v, r.omega, np.zeros((0, 2)), walker)
    _, before = s.times(1.2, 0.0, np.zeros((0, 2)), walker)
    assert min(others, cfg.check_horizon) > before  # later than the desired command would meet them


def test_the_followed_person_is_followed_not_avoided():
    s = Safety(CFG)
    ahead = person(1.2, 0.0, 1.0, 0.0, followed=True)  # the followed person 1.2 m ahead, walking away
    r = s.step((1.0, 0.0), (1.0, 0.0), np.zeros((0, 2)), ahead, 0.1)
    assert r.passed and r.action == "none" and r.v == 1.0
    # standing 1.2 m ahead: the robot can stop short of the followed person, so the check lets it go on
    assert s.step((1.0, 0.0), (1.0, 0.0), np.zeros((0, 2)), person(1.2, 0.0, 0.0, 0.0, followed=True), 0.1).passed
    # someone else standing there is met within people_time: not passed
    other = person(1.2, 0.0, 0.0, 0.0, followed=False)
    assert not s.step((1.0, 0.0), (1.0, 0.0), np.zeros((0, 2)), other, 0.1).passed


def drive_at(points, speed, check="none", steps=60, dt=0.1):
    """Drive straight at ``points`` (fixed in the world) wanting ``speed``: (speeds, actions, final gap)."""
    s = Safety(FollowerConfig(safety_check=check))
    x, v, out, acts = 0.0, speed, [speed], []
    for _ in range(steps):
        r = s.step((speed, 0.0), (v, 0.0), points - [x, 0.0], NONE, dt)
        x += r.v * dt
        v = r.v
        out.append(v)
        acts.append(r.action)
    return np.array(out), acts, float(np.hypot(points[:, 0] - x, points[:, 1]).min()) - CFG.robot_radius


@pytest.mark.parametrize("check", ["none", "rollout", "velocity_obstacle"])
def test_a_stop_within_decel(check):
    # a wall 3 m ahead at full speed: every cycle's braking within decel_max, no emergency, no contact
    speeds, actions, gap = drive_at(wall(3.0), CFG.v_max, check)
    assert (np.diff(speeds) >= -CFG.decel_max * 0.1 - 1e-9).all()
    assert "emergency" not in actions and speeds[-1] == 0.0
    assert 0.0 < gap < 0.5


def test_a_harder_stop_is_an_emergency():
    # a wall appearing 0.5 m ahead at full speed: decel_max cannot stop in time; braking within emergency_decel
    speeds, actions, gap = drive_at(wall(0.5), CFG.v_max, "none")
    assert actions[0] == "emergency" and set(actions) <= set(ACTIONS)
    assert (np.diff(speeds) >= -CFG.emergency_decel * 0.1 - 1e-9).all()
    assert gap > 0.0


def test_an_approaching_walker_from_behind_is_avoided_with_its_prediction():
    # a walker overtaking from behind along the robot's line at 1.8 m/s; the robot walks at 0.6 m/s
    s = Safety(FollowerConfig(safety_check="rollout"))
    rx = ry = th = 0.0
    v, w = 0.6, 0.0
    wx = -2.0
    gaps = []
    for _ in range(30):
        c, sn = math.cos(th), math.sin(th)
        rel = np.array([c * (wx - rx) + sn * (0.0 - ry), -sn * (wx - rx) + c * (0.0 - ry)])
        vel = np.array([c * 1.8, -sn * 1.8])
        r = s.step((0.6, 0.0), (v, w), np.zeros((0, 2)), person(*rel, *vel), 0.1)
        v, w = r.v, r.omega
        rx, ry, th = arc_pose(v, w, 0.1, (rx, ry, th))
        wx += 1.8 * 0.1
        gaps.append(math.hypot(wx - rx, ry) - 0.55)
    assert min(gaps) > 0.0  # it got out of the way (without the prediction the walker runs into it)


# ------------------------------------------------------------------ the follower: limits, facing, recovery


def empty_scan():
    return Scan(np.full(361, np.inf), -math.pi / 2, math.radians(0.5), 0.0, 8.0)


def test_the_person_behind_the_robot_is_faced_within_3_s():
    f = Follower("atstar")
    world = np.array([-2.0, 1.5])  # the person, standing; the robot at the origin turning in place
    theta, faced = 0.0, None
    for k in range(40):
        c, s = math.cos(theta), math.sin(theta)
        target = (c * world[0] + s * world[1], -s * world[0] + c * world[1])
        cmd = f.step(empty_scan(), theta, target=target, odometry=None)
        assert cmd.state not in ("waiting", "recovering")
        bearing = math.atan2(target[1], target[0])
        if faced is None and abs(bearing) <= math.radians(CFG.turn_stop_deg):
            faced = k * 0.1
        theta += cmd.omega * 0.1
    assert faced is not None and faced <= 3.0


def test_alpha_max_and_the_speed_limits_hold_in_closed_loop():
    for name in ("crossing", "cluttered", "moving"):
        run = sim.simulate(name, "atstar", seed=1)
        v, w, state = run.log["v"], run.log["omega"], run.log["state"][1:]
        dw = np.diff(w) / 0.1
        assert (np.abs(dw) <= CFG.alpha_max + 1e-6).all(), name
        normal = state != "emergency_stop"
        # braking (|v| falls, through zero too) within decel_max, speeding up (|v| grows) within accel_max
        v0, v1 = v[:-1], v[1:]
        same = v0 * v1 >= 0
        up = np.where(same, np.maximum(np.abs(v1) - np.abs(v0), 0.0), np.abs(v1)) / 0.1
        down = np.where(same, np.maximum(np.abs(v0) - np.abs(v1), 0.0), np.abs(v0)) / 0.1
        assert (down[normal] <= CFG.decel_max + 1e-6).all() and (up <= CFG.accel_max + 1e-6).all(), name
        assert (np.abs(w) <= CFG.omega_max + 1e-9).all() and (v <= CFG.v_max + 1e-9).all()


def test_blocked_waits_then_recovers_instead_of_standing():
    # a low wall 1.2 m ahead across the whole window, the person standing beyond it (the camera sees over it)
    spec = {"duration": 12.0, "person": {"kind": "static", "x": 3.5, "y": 0.0},
            "obstacles": [{"type": "box", "x": 1.6, "y": 0.0, "width": 0.2, "height": 12.0, "low": True}]}
    run = sim.simulate(spec, "atstar", seed=0)
    states = run.log["state"].tolist()
    assert "waiting" in states and "blocked" not in states
    assert run.metrics["collisions"] == 0
    stuck = "".join("1" if s == "waiting" else "0" for s in states)
    assert max(len(r) for r in stuck.split("0")) * 0.1 <= CFG.wait_time + 0.1  # waits, then does something
    still = "".join("1" if v == 0 and w == 0 else "0" for v, w in zip(run.log["v"], run.log["omega"]))
    assert max(len(r) for r in still.split("0")) * 0.1 <= 2.0  # never standing motionless for long


#: The first release's sensors (the oracle camera, people as body discs for the laser), as in test_follow.
FIRST_RELEASE = {"detector": "ideal", "people": {"model": "disc"}}
#: The sensors as they are (legs with a gait, the detector model): the scenario's defaults.
AS_THEY_ARE: dict = {}


@pytest.mark.parametrize("sensors", [FIRST_RELEASE, AS_THEY_ARE], ids=["first_release", "as_they_are"])
def test_latency_applies_commands_late_and_the_loop_stays_safe(sensors):
    spec = {**sim.scenario("moving"), **sensors}
    late = sim.simulate({**spec, "latency": 2}, "atstar", seed=0,
                        config=SimConfig(follower=FollowerConfig(reaction_time=0.3)))
    now = sim.simulate(spec, "atstar", seed=0)
    log = late.log
    assert np.array_equal(log["v_applied"][2:], log["v"][:-2]) and (log["v_applied"][:2] == 0).all()
    assert np.array_equal(now.log["v_applied"], now.log["v"])
    assert late.metrics["collisions"] == 0 and late.metrics["success"]
    with pytest.raises(ValueError, match="latency"):
        SimConfig(latency=-1)
    with pytest.raises(ValueError, match="latency"):
        check_scenario({**spec, "latency": 1.5})


# ------------------------------------------------------------------ closed-loop scenes


def test_a_walker_from_the_side_is_not_run_into():
    # the followed person walks ahead; a walker crosses the robot's path from the right
    spec = {"duration": 10.0, "person": {"kind": "line", "x": 1.5, "y": 0.0, "velocity": [1.0, 0.0]},
            "obstacles": [{"type": "disc", "r": 0.3, "track": [[0.0, 3.0, -4.0], [8.0, 3.0, 4.0]]}]}
    assert person_path_problem(spec) is None
    for seed in range(3):
        m = sim.simulate(spec, "atstar", seed=seed).metrics
        assert m["collisions"] == 0 and m["min_gap_people_m"] > 0.0, seed


def test_crowd_scenes_are_possible_and_seeded():
    a, b = crowd_scenario(10003), crowd_scenario(10003)
    assert a == b and a != crowd_scenario(10004)
    for i in range(10000, 10006):
        spec = crowd_scenario(i)
        check_scenario(spec)
        walkers = [np.array(o["track"]) for o in spec["obstacles"]]
        assert 5 <= len(walkers) <= 20
        t = np.arange(0.0, spec["duration"], 0.2)
        pts = np.array([spec["person"]["x"], spec["person"]["y"]])
        me = walk(np.vstack([pts, spec["person"]["points"]]), spec["person"]["speed"], t)
        for j, w in enumerate(walkers):
            speed = np.hypot(*np.diff(w[:, 1:], axis=0).T) / np.diff(w[:, 0])
            assert ((speed > 0.79) & (speed < 1.51)).all()
            inside = (t >= w[0, 0]) & (t <= w[-1, 0])
            at = np.stack([np.interp(t[inside], w[:, 0], w[:, k]) for k in (1, 2)], axis=1)
            assert (np.hypot(*(at - me[inside]).T) >= 0.6).all()  # never overlapping the person
            for w2 in walkers[j + 1:]:
                both = inside & (t >= w2[0, 0]) & (t <= w2[-1, 0])
                p1 = np.stack([np.interp(t[both], w[:, 0], w[:, k]) for k in (1, 2)], axis=1)
                p2 = np.stack([np.interp(t[both], w2[:, 0], w2[:, k]) for k in (1, 2)], axis=1)
                assert (np.hypot(*(p1 - p2).T) >= 0.6).all()  # nor each other


def test_the_office_door_frame_runs_without_contact():
    spec = office_door_scenario()
    check_scenario(spec)
    run = sim.simulate(spec, "atstar", seed=0)
    m = run.metrics
    assert m["collisions"] == 0, run.contacts
    states = run.log["state"]
    # no lasting "blocked": never more than 3 s in a row waiting or recovering
    stuck = np.isin(states, ("waiting", "recovering")).astype(int)
    longest = max((len(s) for s in "".join(map(str, stuck)).split("0")), default=0)
    assert longest * 0.1 <= 3.0


@pytest.mark.parametrize("sensors", [FIRST_RELEASE, AS_THEY_ARE], ids=["first_release", "as_they_are"])
def test_fifty_door_passages_run_without_contact(sensors):
    contacts = []
    for i in range(50):
        spec = {**door_scenario(i), **sensors}
        check_scenario(spec)
        m = sim.simulate(spec, "atstar", seed=i).metrics
        if m["collisions"]:
            contacts.append((spec["name"], spec["description"]))
    assert not contacts


def test_backing_off_needs_space_seen_behind():
    front = Scan(np.full(361, np.inf), -math.pi / 2, math.radians(0.5), 0.0, 8.0)
    f = Follower("atstar")
    f.step(front, 0.0, odometry=(0.0, 0.0, 0.0))
    assert not f.controller.may_reverse  # a front laser, and the robot has not driven: nothing known behind
    for _ in range(3):
        f.step(front, 0.0, odometry=(0.05, 0.0, 0.0))
    assert f.controller.may_reverse  # it drove through the space behind it within memory
    for _ in range(12):
        f.step(front, 0.0, odometry=(0.0, 0.0, 0.0))
    assert not f.controller.may_reverse  # longer ago than memory
    rear = Follower("atstar", FollowerConfig(lasers=((0.2, 0.0, 0.0), (-0.2, 0.0, math.pi))))
    rear.step([front, front], 0.0, odometry=(0.0, 0.0, 0.0))
    assert rear.controller.may_reverse  # a rear laser sees behind
    full = Follower("atstar")
    full.step(Scan(np.full(720, np.inf), -math.pi, math.radians(0.5), 0.0, 8.0), 0.0, odometry=(0.0, 0.0, 0.0))
    assert full.controller.may_reverse  # so does a 360 degree scanner


def test_a_360_scanner_whose_rear_hits_the_robot_does_not_see_behind():
    """A scanner at the front of a long body (a wheelchair's): its rear beams end on the robot's
    own frame. Those returns are dropped as the robot itself, and the space behind was not seen:
    no backing off on it (issue 32). With the rear beams passing the body, it sees behind."""
    body = [[-0.6, -0.35], [0.45, -0.35], [0.45, 0.35], [-0.6, 0.35]]
    cfg = FollowerConfig(footprint=body, lasers=((0.3, 0.0, 0.0),))
    angles = -math.pi + math.radians(0.5) * np.arange(720)
    rear = np.cos(angles) < -0.5  # within 60 degrees of straight behind: on the robot's frame, 0.6 m back
    ranges = np.where(rear, 0.85, np.inf)
    hidden = Follower("atstar", cfg)
    hidden.step(Scan(ranges, -math.pi, math.radians(0.5), 0.05, 8.0), 0.0, odometry=(0.0, 0.0, 0.0))
    assert hidden.controller.may_reverse is False
    open_rear = Follower("atstar", cfg)
    open_rear.step(Scan(np.full(720, np.inf), -math.pi, math.radians(0.5), 0.05, 8.0), 0.0,
                   odometry=(0.0, 0.0, 0.0))
    assert open_rear.controller.may_reverse is True
    nan_rear = Follower("atstar", cfg)  # no reading behind (NaN): not seen either
    nan_rear.step(Scan(np.where(rear, np.nan, np.inf), -math.pi, math.radians(0.5), 0.05, 8.0), 0.0,
                  odometry=(0.0, 0.0, 0.0))
    assert nan_rear.controller.may_reverse is False
