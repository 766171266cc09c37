"""The field's crowd scenes (issue 33 §3): the circle crossing in its invisible and reactive
settings, with ORCA and with the social force; the mixed scenes."""

import hashlib
import json
import math

import numpy as np
import pytest

import atstar
from atstar.sim.crowds import HUMAN_RADIUS, OrcaCrowd, SocialForceCrowd, circle_crossing_scenario, make_crowd
from atstar.sim.runner import Simulation
from atstar.sim.scenarios import build_world, check_scenario
from atstar.sim.schema import ScenarioError

pytest.importorskip("pyrvo", reason="pyrvo (the atstar[crowd] extra) is ORCA")

#: sha256 (first 16 hex digits) of json.dumps(circle_crossing_scenario(index, humans), sort_keys=True) once
#: the starts kept CrowdNav's spacing from the other humans' goals as well (2026-12-25): the invisible
#: scenes stay as they are, bit for bit. Main 19c9a73's generator gave the same (5, 1), (5, 22) and (5, 123),
#: whose starts it happened to place apart from every goal; (5, 22), (5, 123) and (20, 10) are scenes whose
#: starts ORCA rounds (single precision) across a track's 4th decimal or its first step.
PINNED = {(5, 0): "4b17392e337b33a4", (5, 1): "ce190d99e16662e8", (5, 7): "989f7aa18a7a5e76",
          (10, 0): "0469a2a222740619", (10, 1): "674ed90c3a9f028a", (20, 7): "c9b6a55781d3ed9b",
          (5, 22): "5c7b8d853e39d73c", (5, 123): "bf1875cfcf49d1bb", (20, 10): "f0f17e4358b71ee7"}


def _digest(spec):
    return hashlib.sha256(json.dumps(spec, sort_keys=True).encode()).hexdigest()[:16]


def test_invisible_tracks_unchanged():
    for (humans, index), want in PINNED.items():
        assert _digest(circle_crossing_scenario(index, humans)) == want, (humans, index)


@pytest.mark.parametrize("humans", [5, 10, 20])
def test_no_start_within_crowdnavs_spacing_of_another_humans_goal(humans):
    # CrowdNav's generate_circle_crossing_human redraws a start closer than 2 radii + discomfort to any other
    # human's start or goal (the goal is minus the start). The generator checked the start twice and the
    # goals never: 88 of 200 five-human scenes had a start within 0.8 m of another human's goal.
    gap = 2 * HUMAN_RADIUS + 0.2
    for index in range(40):
        tracks = [circle_crossing_scenario(index, humans)["person"]["track"]] + \
            [o["track"] for o in circle_crossing_scenario(index, humans)["obstacles"]]
        starts = np.array([t[0][1:] for t in tracks])
        goals = -starts
        d = np.hypot(starts[:, None, 0] - goals[None, :, 0], starts[:, None, 1] - goals[None, :, 1])
        np.fill_diagonal(d, np.inf)
        assert d.min() >= gap - 2e-4, (index, d.min())  # tracks are rounded to 0.1 mm


def test_more_humans_than_the_circle_holds_is_one_clear_error():
    with pytest.raises(ValueError, match="humans: 40 humans do not fit"):
        circle_crossing_scenario(0, 40)


def _sfm():
    pytest.importorskip("irsim", reason="ir-sim (the atstar[socialforce] extra) is the social force")


@pytest.mark.parametrize("model", ["orca", "social_force"])
def test_reactive_human_makes_way_for_a_robot_standing_on_its_path(model):
    if model == "social_force":
        _sfm()
    # one human from (-3, 0) to (3, 0); the robot (radius 0.25 m) stands on their way, 0.1 m off
    # their line (exactly on it, ORCA's symmetric case stands still before it: a deadlock)
    robot = (0.0, 0.1, 0.0, 0.0, 0.25)
    paths = {}
    for reactive in (False, True):
        crowd = make_crowd(model, [[-3.0, 0.0]], [[3.0, 0.0]], reactive=reactive)
        xy = [crowd.positions[0].copy()]
        for _ in range(80):
            crowd.step(0.1, robot)
            xy.append(crowd.positions[0].copy())
        paths[reactive] = np.array(xy)
    blind, seeing = paths[False], paths[True]
    gap_blind = np.hypot(blind[:, 0], blind[:, 1] - 0.1).min()
    gap_seeing = np.hypot(seeing[:, 0], seeing[:, 1] - 0.1).min()
    assert np.abs(blind[:, 1]).max() < 1e-9 and gap_blind < 0.11  # invisible: straight through the robot
    assert np.abs(seeing[:, 1]).max() > 0.3  # reactive: steps aside ...
    # ... and keeps off the robot's body (ORCA: at most a graze of its step; the social force is soft:
    # measured 0.45 m, 0.1 m into the body)
    assert gap_seeing > (0.3 + 0.25 - 0.01 if model == "orca" else 0.4)
    assert np.hypot(*(seeing[-1] - (3.0, 0.0))) < 0.1  # and still gets there


def test_invisible_crowd_online_is_the_precomputed_tracks():
    """The crowd stepped online by the simulator, blind to the robot, walks the invisible scene's tracks."""
    invisible = circle_crossing_scenario(2, 5)
    online = circle_crossing_scenario(2, 5, setting="reactive")
    online["crowd"]["reactive"] = False
    sim = Simulation(online, seed=0)
    follower = atstar.Follower("atstar", sim.config.follower)
    from atstar.sim.runner import Cycle
    for _ in range(40):
        inp = sim.sense()
        cmd = follower.step(inp["scan"], inp["heading"], inp["target"], bearing=inp["bearing"],
                            odometry=inp["odometry"], dt=inp["dt"], detections=inp["people"])
        sim.advance(Cycle.of(cmd))
    world = sim.world
    want = [np.array(invisible["person"]["track"])] + [np.array(o["track"]) for o in invisible["obstacles"]]
    got = np.vstack([[world.person.x, world.person.y], world.disc_states(world.t)[0]])
    assert np.abs(got - [w[40, 1:] for w in want]).max() <= 6e-5  # the tracks are rounded to 0.1 mm


@pytest.mark.parametrize("model", ["orca", "social_force"])
def test_reactive_scene_sees_the_robot_and_is_deterministic(model):
    if model == "social_force":
        _sfm()
    spec = circle_crossing_scenario(0, 5, setting="reactive", model=model)
    check_scenario(spec)
    assert spec["name"] == ("circle5-reactive-0" if model == "orca" else "circle5-sf-reactive-0")
    a = atstar.sim.simulate(spec, "atstar", seed=3)
    b = atstar.sim.simulate(circle_crossing_scenario(0, 5, setting="reactive", model=model), "atstar", seed=3)
    for key in ("person_x", "person_y", "robot_x", "robot_y", "v", "omega"):
        assert np.array_equal(a.log[key], b.log[key]), key
    timing = ("planner_ms_mean", "planner_ms_p99")
    assert {k: v for k, v in a.metrics.items() if k not in timing} == \
        {k: v for k, v in b.metrics.items() if k not in timing}
    # the followed human walks another path than in the invisible setting: the robot behind them is seen
    blind = atstar.sim.simulate(circle_crossing_scenario(0, 5, model=model), "atstar", seed=3)
    assert np.abs(a.log["person_x"] - blind.log["person_x"]).max() > 1e-3
    # a different scene is a different crowd
    other = circle_crossing_scenario(1, 5, setting="reactive", model=model)
    assert other["crowd"]["starts"] != spec["crowd"]["starts"]


def test_reactive_scene_world_moves_its_discs_with_the_crowd():
    spec = circle_crossing_scenario(4, 10, setting="reactive")
    world = build_world(spec)
    assert world.crowd is not None and len(world.discs) == 9 and world.person.kind == "crowd"
    assert all(d.is_person and not d.static for d in world.discs)
    robot = (9.0, 9.0, 0.0, 0.0, 0.25)  # far off
    for _ in range(5):
        world.step(0.1, robot)
    xy, present = world.disc_states(world.t)
    assert present.all() and np.allclose(xy, world.crowd.positions[1:])
    assert (world.person.x, world.person.y) == tuple(world.crowd.positions[0])
    half = world.disc_states(world.t - 0.05)[0]  # between two steps: linear
    assert np.allclose(half, 0.5 * (world.crowd.positions_at(world.t - 0.1)[1:] + world.crowd.positions[1:]))
    assert np.allclose(world.discs[0].center(world.t), world.crowd.positions[1])


def test_social_force_scenes_are_deterministic_by_seed():
    _sfm()
    a, b = circle_crossing_scenario(5, 10, model="social_force"), circle_crossing_scenario(5, 10, model="social_force")
    assert a == b and a != circle_crossing_scenario(6, 10, model="social_force")
    assert a != circle_crossing_scenario(5, 10)  # not ORCA's paths
    tracks = np.stack([np.array(a["person"]["track"])] + [np.array(o["track"]) for o in a["obstacles"]])
    starts = tracks[:, 0, 1:]
    assert np.hypot(*(tracks[:, -1, 1:] + starts).T).max() < 1.0  # each reaches the opposite point
    assert a["name"] == "circle10-sf-5"


def test_crowd_section_is_checked():
    spec = circle_crossing_scenario(0, 5, setting="reactive")
    bad = {**spec, "crowd": {**spec["crowd"], "goals": spec["crowd"]["goals"][:3]}}
    with pytest.raises(ScenarioError, match="crowd.goals"):
        check_scenario(bad)
    with pytest.raises(ScenarioError, match="crowd.model"):
        check_scenario({**spec, "crowd": {**spec["crowd"], "model": "boids"}})
    with pytest.raises(ScenarioError, match="person.kind"):
        check_scenario({k: v for k, v in spec.items() if k != "crowd"})
    with pytest.raises(ValueError, match="setting"):
        circle_crossing_scenario(0, setting="visible")
    with pytest.raises(ValueError, match="model"):
        circle_crossing_scenario(0, model="boids")
    with pytest.raises(ValueError, match="goals"):
        OrcaCrowd([[0, 0], [1, 1]], [[1, 1]], reactive=True)
    with pytest.raises(ValueError, match="dt"):
        SocialForceCrowd([[0, 0]], [[1, 1]], reactive=True).step(0.0)
    for starts, goals, name in (([[0, 0, 1]], [[1, 1, 1]], "starts"), ([[0, math.nan]], [[1, 1]], "starts"),
                                ([[0, 0]], [[1, math.inf]], "goals"), ([[0, 0], [1, 1]], [[0, 0, 1, 1]], "goals"),
                                ([["a", 0]], [[1, 1]], "starts")):
        with pytest.raises(ValueError, match=rf"^{name}: "):  # one error naming the argument, not NaN humans
            make_crowd("orca", starts, goals, reactive=False)
    with pytest.raises(ValueError, match="dt"):
        OrcaCrowd([[0, 0]], [[1, 1]], reactive=True).step(True)
    assert math.isclose(HUMAN_RADIUS, 0.3)


def _segment_box_distance(a, b, corners):
    """Exact distance (m) from segment a-b to a convex box (0 when they meet): the least of the
    segment's ends to the box's edges and the box's corners to the segment, unless they cross."""
    def point_segment(p, s0, s1):
        d = s1 - s0
        t = np.clip(np.dot(p - s0, d) / max(np.dot(d, d), 1e-18), 0.0, 1.0)
        return float(np.hypot(*(s0 + t * d - p)))

    def crosses(p0, p1, q0, q1):
        def side(o, u, v):
            return np.sign((u[0] - o[0]) * (v[1] - o[1]) - (u[1] - o[1]) * (v[0] - o[0]))
        return side(p0, p1, q0) != side(p0, p1, q1) and side(q0, q1, p0) != side(q0, q1, p1)

    edges = list(zip(corners, np.roll(corners, -1, axis=0)))
    if any(crosses(a, b, e0, e1) for e0, e1 in edges):
        return 0.0
    from atstar.sim.world import polygon_distance
    if polygon_distance(corners, np.array([a]))[0] <= 0:
        return 0.0
    return min([point_segment(a, e0, e1) for e0, e1 in edges] + [point_segment(b, e0, e1) for e0, e1 in edges]
               + [point_segment(c, a, b) for c in corners])


def test_mixed_scene_boxes_never_touch_a_track():
    from shared_data import PEDESTRIANS

    from atstar.sim.mixed import ROUTE_CLEARANCE, TRACK_CLEARANCE, mixed_scenario
    from atstar.sim.pedestrians import PEDESTRIAN_RADIUS
    from atstar.sim.world import Polygon

    path = PEDESTRIANS / "biwi_hotel.txt"
    if not path.is_file():
        pytest.skip(f"{path} is missing (set ATSTAR_PEDESTRIANS)")
    placed = 0
    for follow, index in ((5, 0), (6, 1), (24, 0)):
        spec = mixed_scenario(path, follow, index)
        assert spec == mixed_scenario(path, follow, index) and spec != mixed_scenario(path, follow, index + 1)
        check_scenario(spec)
        boxes = [o for o in spec["obstacles"] if o["type"] == "box"]
        placed += len(boxes)
        tracks = [np.array(spec["person"]["track"])[:, 1:]] + \
            [np.array(o["track"])[:, 1:] for o in spec["obstacles"] if o["type"] == "disc"]
        r = spec["robot"]
        way = [tracks[0], np.array([[r["x"], r["y"]], tracks[0][0]])]
        for b in boxes:
            corners = Polygon.box(b["x"], b["y"], b["width"], b["height"], b["angle"]).points
            near = min(_segment_box_distance(p, q, corners) for tr in tracks for p, q in zip(tr[:-1], tr[1:]))
            assert near >= PEDESTRIAN_RADIUS + TRACK_CLEARANCE - 1e-9, (spec["name"], b)
            off = min(_segment_box_distance(p, q, corners) for tr in way for p, q in zip(tr[:-1], tr[1:]))
            assert off >= ROUTE_CLEARANCE - 1e-9, (spec["name"], b)
    assert placed >= 15  # (18 of 18 on this commit)
    run = atstar.sim.simulate(mixed_scenario(path, 24, 0), "atstar", seed=0)
    assert run.metrics["cycles"] > 0 and run.world.polygons  # the boxes are in the world
    with pytest.raises(ValueError, match="boxes"):
        mixed_scenario(path, 24, boxes=-1)


def test_people_benchmark_refuses_the_evaluation_scenes(tmp_path, monkeypatch):
    import runpy
    import sys

    _sfm()
    from conftest import REPO

    people = runpy.run_path(str(REPO / "benchmarks" / "people.py"), run_name="imported")
    with pytest.raises(SystemExit, match="held out"):
        people["tasks"]([], 0, [], ("atstar",), circle=201)
    with pytest.raises(SystemExit, match="held out"):
        people["tasks"]([], 0, [], ("atstar",), mixed=["crowds_zara03"])
    with pytest.raises(SystemExit, match="--settings"):
        people["tasks"]([], 0, [], ("atstar",), circle=1, settings=["visible"])
    # bad crowd sizes and box counts are refused before --out is opened (it would be emptied first)
    with pytest.raises(SystemExit, match="--humans"):
        people["tasks"]([], 0, [], ("atstar",), circle=1, humans=[100])
    out = tmp_path / "people.csv"
    for flags, name in ((["--circle", "1", "--humans", "5,x"], "--humans"), (["--circle", "1", "--humans", "0"], "--humans"),
                        (["--mixed", "biwi_hotel", "--boxes", "-1"], "--boxes")):
        monkeypatch.setattr(sys, "argv", ["people.py", *flags, "--out", str(out)])
        with pytest.raises(SystemExit, match=name):
            people["main"]()
        assert not out.exists()
    got = people["tasks"]([], 0, [], ("atstar",), circle=2, humans=[5, 20], settings=["invisible", "reactive"],
                          models=["orca", "social_force"])
    assert len(got) == 2 * 2 * 2 * 2 and max(t["index"] for t in got) == 1
    for t in got:  # the benchmark's names are the scenes' own
        assert circle_crossing_scenario(t["index"], t["humans"], setting=t["setting"],
                                        model=t["model"])["name"] == t["scenario"]


def test_irsim_adapter_runs_a_short_scene():
    """benchmarks/irsim_compare.py: IR-SIM's scan of the scene is the scene as atstar casts it (bodies,
    the robot's frame), and a short scene runs closed-loop through the Follower."""
    _sfm()
    import runpy

    from conftest import REPO

    from atstar.sim.sensors import cast_rays

    bench = runpy.run_path(str(REPO / "benchmarks" / "irsim_compare.py"), run_name="imported")
    spec = {**circle_crossing_scenario(0, 5), "duration": 3.0}
    env, cfg, place = bench["irsim_scene"](spec, 0)
    xy = place(0.0)
    env.step([0.0, 0.0])
    scan = bench["irsim_scan"](env, cfg.lasers[0].max_range)
    r = spec["robot"]
    assert np.allclose(env.robot.state[:3, 0], [r["x"], r["y"], r["theta"]])
    angles = r["theta"] + scan.angle_min + scan.angle_increment * np.arange(len(scan.ranges))
    circles = np.array([[x, y, HUMAN_RADIUS] for x, y in xy])
    want = cast_rays((r["x"], r["y"]), angles, np.zeros((0, 4)), circles, cfg.lasers[0].max_range)
    assert len(scan.ranges) == 361 and np.isfinite(want).sum() >= 20  # the followed person and others ahead
    assert (np.isfinite(scan.ranges) == np.isfinite(want)).mean() > 0.97  # (beams grazing a body may differ)
    both = np.isfinite(scan.ranges) & np.isfinite(want)
    assert np.abs(scan.ranges[both] - want[both]).max() < 0.06  # IR-SIM's noise: sigma 0.01 m
    out = bench["run_irsim"](spec, "atstar", 0)
    assert out["final_distance"] < 1.5 + 0.5  # followed the person off (starts 1.5 m behind them)
    assert out["mean_distance"] > 0.5 and out["max_dgamma"] is not None and out["collisions"] == 0


@pytest.mark.parametrize("package", ["pyrvo", "irsim"])
def test_a_missing_crowd_model_names_the_extra_that_installs_it(package, monkeypatch):
    import importlib.util
    import re
    import sys

    from conftest import REPO

    from atstar import _extras
    from atstar.sim import crowds

    if package == "pyrvo":
        monkeypatch.setitem(sys.modules, "pyrvo", None)  # import pyrvo: ImportError
        load = crowds._pyrvo
    else:
        find_spec = importlib.util.find_spec
        monkeypatch.setattr(importlib.util, "find_spec", lambda name, *a: None if name == "irsim" else
                            find_spec(name, *a))
        monkeypatch.setattr(crowds, "_SFM", [])
        load = crowds._irsim_sfm
    with pytest.raises(_extras.MissingExtra) as err:
        load()
    extra = re.search(r"atstar\[(\w+)\]", str(err.value))
    assert extra, str(err.value)
    listed = re.search(rf"^{extra.group(1)} = \[(.*?)\]", (REPO / "pyproject.toml").read_text(),
                       flags=re.MULTILINE | re.DOTALL)
    wheel = {"pyrvo": "pyrvo", "irsim": "ir-sim"}[package]
    assert listed and f'"{wheel}' in listed.group(1), f"atstar[{extra.group(1)}] does not install {wheel}"


def test_a_reactive_crowd_sees_a_polygon_robot_as_a_disc_that_holds_it():
    """The crowd's robot is a disc (ORCA's agents, the social force's neighbours): for a polygon
    footprint, the disc about the base origin that holds every vertex, not robot_radius."""
    from atstar.follow import FollowerConfig
    from atstar.sim import SimConfig
    from atstar.sim.runner import Cycle

    box = [[0.45, 0.3], [-0.35, 0.3], [-0.35, -0.3], [0.45, -0.3]]  # reach 0.541 m; robot_radius 0.25 m
    spec = circle_crossing_scenario(0, 5, setting="reactive")
    sim = Simulation(spec, seed=0, config=SimConfig(follower=FollowerConfig(footprint=box)))
    seen = []
    step = sim.world.crowd.step
    sim.world.crowd.step = lambda dt, robot=None: (seen.append(robot), step(dt, robot))[1]
    follower = atstar.Follower("atstar", sim.config.follower)
    for _ in range(3):
        inp = sim.sense()
        cmd = follower.step(inp["scan"], inp["heading"], inp["target"], bearing=inp["bearing"],
                            odometry=inp["odometry"], dt=inp["dt"], detections=inp["people"])
        sim.advance(Cycle.of(cmd))
    assert len(seen) == 3
    reach = max(math.hypot(x, y) for x, y in box)
    assert all(math.isclose(robot[4], reach) for robot in seen), [robot[4] for robot in seen]
    disc = Simulation(spec, seed=0, config=SimConfig(follower=FollowerConfig(footprint=0.4)))
    assert disc._crowd_radius == 0.4 and Simulation(spec, seed=0)._crowd_radius == 0.25  # a disc: its radius


def test_irsim_adapter_logs_the_robot_and_the_person_at_the_same_time():
    """benchmarks/irsim_compare.py: a cycle's row pairs the robot with the person where both are at
    that cycle's start (as atstar's log does), not with the person a step later."""
    _sfm()
    import runpy

    from conftest import REPO

    from atstar.sim.world import track_position

    bench = runpy.run_path(str(REPO / "benchmarks" / "irsim_compare.py"), run_name="imported")
    spec = {**circle_crossing_scenario(0, 5), "duration": 0.1}  # one cycle: the robot at its start
    out = bench["run_irsim"](spec, "atstar", 0)
    r = spec["robot"]
    px, py = track_position(np.array(spec["person"]["track"]), 0.0)
    assert math.isclose(out["final_distance"], math.hypot(px - r["x"], py - r["y"]), abs_tol=1e-9)
