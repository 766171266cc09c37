"""The simulator: sensors against geometry, perception frames, determinism,
metrics, scenarios and the paper's claims on the static scene."""

from __future__ import annotations

import math

import numpy as np
import pytest

import atstar.sim as sim
from atstar.follow import FollowerConfig
from atstar.frames import Window, robot_to_world, world_to_robot, wrap


def test_frames_round_trip():
    w = Window()
    assert w.robot_cell == (25, 0) and w.size == pytest.approx(5.0)
    xy = w.to_xy([(25, 0), (0, 49)])
    assert np.allclose(xy, [(0.0, 0.0), (4.9, -2.5)])  # the robot stands at its cell's centre
    assert np.allclose(w.to_cells(xy), [(25, 0), (0, 49)])
    pose = (1.0, 2.0, 0.7)
    pts = np.array([[3.0, -1.0], [0.5, 0.5]])
    assert np.allclose(robot_to_world(world_to_robot(pts, pose), pose), pts)
    assert np.allclose(world_to_robot([[1.0 + math.cos(0.7), 2.0 + math.sin(0.7)]], pose), [[1.0, 0.0]])
    assert wrap(math.pi) == pytest.approx(math.pi) and wrap(-math.pi) == pytest.approx(math.pi)
    with pytest.raises(ValueError, match="cells"):
        Window(cells=2)


def test_laser_exact_geometry():
    world = sim.World(polygons=[sim.Polygon.box(3.0, 0.0, 1.0, 4.0)], discs=[sim.Disc(0.0, 2.0, 0.5)],
                      person=sim.Person(x=-5.0, y=-5.0))
    laser = sim.Laser(noise=0.0)
    r = laser.scan(world, (0.0, 0.0, 0.0), np.random.default_rng(0))
    a = laser.angles
    assert len(a) == 361 and a[0] == pytest.approx(-math.pi / 2) and a[-1] == pytest.approx(math.pi / 2)
    ahead = np.argmin(np.abs(a))
    assert r[ahead] == pytest.approx(2.5)  # the wall's face at x = 2.5
    i30 = np.argmin(np.abs(a - math.radians(30)))
    assert r[i30] == pytest.approx(2.5 / math.cos(math.radians(30)))
    left = np.argmin(np.abs(a - math.pi / 2))
    assert r[left] == pytest.approx(1.5)  # the disc at (0, 2), r = 0.5
    far = np.argmin(np.abs(a + math.radians(80)))
    assert np.isinf(r[far])  # nothing within 8 m to the lower right
    # the person's body returns too
    world.person = sim.Person(x=0.0, y=-1.0)
    r = laser.scan(world, (0.0, 0.0, 0.0), np.random.default_rng(0))
    assert r[np.argmin(np.abs(a + math.pi / 2))] == pytest.approx(0.7)


def test_laser_scan_is_fast():
    world = sim.build_world(sim.scenario("cluttered"))
    laser = sim.Laser()
    rng = np.random.default_rng(0)
    import time

    laser.scan(world, (0, 0, 0), rng)
    t0 = time.perf_counter()
    for _ in range(50):
        laser.scan(world, (0, 0, 0), rng)
    assert (time.perf_counter() - t0) / 50 < 0.02  # a sanity bound; measured figures are in the README


def test_camera_fov_and_occlusion():
    cam = sim.Camera(noise_deg=0.0, range_noise=0.0)
    rng = np.random.default_rng(0)
    world = sim.World(person=sim.Person(x=4.0, y=1.0))
    b, d = cam.observe(world, (0, 0, 0), rng)
    assert b == pytest.approx(math.atan2(1, 4)) and d == pytest.approx(math.hypot(4, 1))
    assert cam.observe(world, (0, 0, math.pi), rng) is None  # behind the robot
    world.polygons = [sim.Polygon.box(2.0, 0.5, 0.4, 0.6)]
    assert cam.observe(world, (0, 0, 0), rng) is None  # occluded
    world.polygons = [sim.Polygon.box(2.0, 0.5, 0.4, 0.6, low=True)]
    assert cam.observe(world, (0, 0, 0), rng) is not None  # a low box: the camera sees over it


def test_runs_are_deterministic_and_complete():
    a = sim.simulate("static", "atstar", seed=3)
    b = sim.simulate("static", "atstar", seed=3)
    assert set(a.metrics) == set(sim.METRIC_KEYS)
    timing = {"planner_ms_mean", "planner_ms_p99"}  # wall-clock: the only thing that may differ
    assert {k: v for k, v in a.metrics.items() if k not in timing} == {
        k: v for k, v in b.metrics.items() if k not in timing}
    for k in a.log:
        if k != "planner_ms":
            assert np.array_equal(a.log[k], b.log[k], equal_nan=a.log[k].dtype.kind == "f"), k
    c = sim.simulate("static", "atstar", seed=4)
    assert not np.array_equal(a.log["desired_heading"], c.log["desired_heading"], equal_nan=True)
    assert a.metrics["cycles"] == 150 and a.metrics["collisions"] == 0


@pytest.mark.parametrize("name", sorted(sim.SCENARIOS))
@pytest.mark.parametrize("planner", ["atstar", "astar", "vfh"])
def test_every_scenario_and_planner_runs(name, planner):
    run = sim.simulate(name, planner, seed=0)
    assert set(run.metrics) == set(sim.METRIC_KEYS)  # every key present (None where undefined)
    assert run.metrics["cycles"] == len(run.log["t"])
    assert run.metrics["path_length_m"] > 0.5  # the robot followed


def test_log_files(tmp_path):
    run = sim.simulate("static", "astar", seed=0)
    run.save_npz(str(tmp_path / "log.npz"))
    run.save_csv(str(tmp_path / "log.csv"))
    data = np.load(tmp_path / "log.npz")
    assert np.array_equal(data["robot_x"], run.log["robot_x"])
    header = (tmp_path / "log.csv").read_text().splitlines()[0].split(",")
    assert {"t", "robot_x", "robot_y", "person_x", "desired_heading", "branch"} <= set(header)


SEEDS = range(10)  # fixed before the results were looked at
#: The paper's sensors (the oracle camera, people as body discs for the laser), for the tests written for them.
FIRST_RELEASE = {"detector": "ideal", "people": {"model": "disc"}}


def test_the_papers_claims_as_measured():
    """What really happens over seeds 0-9 with the paper's literal algorithms (README: "The paper's
    claims, measured"): the first claim holds on the static scene, the second does not reproduce."""
    m = {(scene, p, s): sim.simulate({**sim.scenario(scene), **FIRST_RELEASE}, p, seed=s).metrics
         for scene in ("static", "moving") for p in ("atstar_paper", "astar_paper") for s in SEEDS}

    def col(scene, planner, key):
        return [m[scene, planner, s][key] for s in SEEDS]

    at, a = col("static", "atstar_paper", "max_heading_change_deg"), col("static", "astar_paper", "max_heading_change_deg")
    # static: AT*'s largest heading change is below A*'s in every seed (with alpha_max, 6 rad/s², it comes
    # from the first cycle: the robot turns slower while AT* takes its connection point)
    assert sum(x < y for x, y in zip(at, a)) == 10
    over_at, over_a = (sum(col("static", p, "heading_changes_over_threshold")) for p in ("atstar_paper", "astar_paper"))
    assert over_a >= 70 and 4 * over_at < over_a  # A* switches sides behind the box, AT* holds its side
    # moving, at walking speed around the box: the two behave identically, and neither collides
    assert col("moving", "atstar_paper", "max_heading_change_deg") == col("moving", "astar_paper", "max_heading_change_deg")
    assert not any(any(col(scene, p, "collisions")) for scene in ("static", "moving") for p in ("atstar_paper", "astar_paper"))


def test_lost_target_stops_after_the_timeout():
    # The person walks through a door too narrow for the robot with its margin (0.62 m) and on behind
    # the wall: the robot stops at the door, loses sight, and stops for good once lost_timeout passed.
    spec = {"name": "lost", "duration": 12.0, "person": {"kind": "waypoints", "x": 2.0, "y": 0.0, "speed": 0.8,
                                                          "points": [[3.6, 0.0], [3.6, 6.0]]},
            "obstacles": [{"type": "box", "x": 3.0, "y": 2.11, "width": 0.2, "height": 3.6},
                          {"type": "box", "x": 3.0, "y": -2.11, "width": 0.2, "height": 3.6}], **FIRST_RELEASE}
    run = sim.simulate(spec, "atstar", seed=0, config=sim.SimConfig(follower=FollowerConfig(lost_timeout=2.0)))
    seen = run.log["target_seen"]
    assert seen[:5].all() and not seen[-10:].any()
    last_seen = run.log["t"][np.nonzero(seen)[0][-1]]
    lost = run.log["t"] > last_seen + 2.0 + 1e-9
    assert (run.log["state"][lost] == "lost").all()
    cfg = FollowerConfig()
    unturned = run.log["t"] > last_seen + 2.0 + cfg.omega_max / cfg.alpha_max + 1e-9  # braking the turn in alpha_max
    assert (run.log["omega"][unturned] == 0).all()
    stopped = run.log["t"] > last_seen + 2.0 + 0.5 + 1e-9  # braking within decel_max
    assert (run.log["v"][stopped] == 0).all()
    assert run.end_reason.startswith("lost since t = ")
    never = sim.simulate({"duration": 8.0, "person": {"kind": "static", "x": -3.0, "y": 0.0}, **FIRST_RELEASE},
                         "astar", seed=0)
    assert never.end_reason == "no_target since t = 0.0 s" and never.metrics["path_length_m"] == 0
    assert never.metrics["max_heading_change_deg"] is None  # undefined, but present


def test_the_robots_own_motion_and_the_fields_measures():
    """Issue 33's robot-level metrics, from the applied command (after latency) as the log holds it:
    angular jerk, left-right swings of omega, time at the omega limit, speed / acceleration / jerk,
    stalled time, time-out, the least time before collision, the cycles the safety layer changed and
    the heading measures over the cycles it left alone."""
    from atstar.sim.runner import OMEGA_LIMIT_SHARE, SWING_OMEGA, _swings

    assert _swings(np.array([0.0, 0.3, 0.1, -0.3, -0.1, 0.25, 0.3, 0.15, -0.19]), 0.2) == 2  # +, -, +; -0.19 inside
    assert _swings(np.zeros(5), 0.2) == 0
    run = sim.simulate(sim.scenario("crossing"), "atstar", seed=3)
    log, m, dt = run.log, run.metrics, 0.1
    va, wa = log["v_applied"], log["omega_applied"]
    assert m["angular_jerk_applied_mean"] == pytest.approx(np.abs(np.diff(wa, 2)).mean() / dt**2, abs=1e-4)
    side = [1 if w > SWING_OMEGA else -1 for w in wa if abs(w) > SWING_OMEGA]
    assert m["omega_swings"] == sum(a != b for a, b in zip(side, side[1:]))
    cfg = sim.SimConfig().follower
    assert m["omega_limit_s"] == pytest.approx(np.sum(np.abs(wa) >= OMEGA_LIMIT_SHARE * cfg.omega_max) * dt)
    assert m["speed_max_mps"] == pytest.approx(np.abs(va).max(), abs=1e-4) and m["speed_max_mps"] <= cfg.v_max
    assert m["accel_max_mps2"] <= cfg.decel_max + 1e-6  # the vehicle limits hold at the wheels
    changed = log["safety_changed"].astype(bool)
    assert m["safety_changed_ratio"] == pytest.approx(changed.mean(), abs=1e-4)
    assert changed.any()  # a crossing walker: the safety layer acts in this scene
    assert m["min_ttc_s"] is None or m["min_ttc_s"] >= 0
    assert m["max_heading_change_unchanged_deg"] <= m["max_heading_change_deg"] + 1e-9
    assert m["timeout"] == (not m["success"] and m["collisions"] == 0)
    assert 0 <= m["stalled_s"] <= len(va) * dt
