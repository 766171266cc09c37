"""Realistic evaluation: the strict scenario format, impossible scenes, timed
tracks and appearing discs, real pedestrian tracks, the field's metrics and the
sweep's intervals."""

from __future__ import annotations

import json
import math
import re
from pathlib import Path

import numpy as np
import pytest
import yaml
from conftest import PEDESTRIANS, REPO, needs_pedestrians

import atstar.sim as sim
from atstar import cli
from atstar.sim.pedestrians import default_step, followable, pedestrian_scenario, pedestrian_tracks
from atstar.sim.scenarios import check_scenario, l_corridor, random_scenario, static_target_scenario
from atstar.sim.schema import ScenarioError, key_table
from atstar.sim.world import track_position as track_point
from atstar.stats import student_t_interval, student_t_quantile, wilson_interval


def write(tmp_path, text, name="scene.yaml"):
    p = tmp_path / name
    p.write_text(text)
    return p


# ------------------------------------------------------------------ the format


def test_built_in_scenes_and_generators_are_valid_and_possible():
    for name in sim.SCENARIOS:
        check_scenario(sim.scenario(name), name)
    for i in range(10):
        for spec in (random_scenario(i), static_target_scenario(i), l_corridor(i)):
            check_scenario(spec, spec["name"])


def test_scenario_show_round_trips(tmp_path, capsys):
    for name in ("moving", "cluttered", "crossing_slow"):
        assert cli.main(["scenario", "show", name]) == 0
        text = capsys.readouterr().out
        p = write(tmp_path, text, f"{name}.yaml")
        assert sim.load_scenario(p) == sim.scenario(name)
    assert cli.main(["scenario", "list"]) == 0 and "moving_slow" in capsys.readouterr().out


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("person: {kind: static, x: 3, y: 0}\nduraton: 5\n", r"duraton: unknown key; allowed here: .*duration"),
        ("person: {kind: static, x: 3, y: 0}\nobstacle: []\n", r"obstacle: unknown key; allowed here: .*obstacles"),
        ("robot: [0, 0, 0]\nperson: {kind: static, x: 3, y: 0}\n", r"robot: expected a mapping, got list"),
        ("person: {kind: static, x: 3, y: 0}\nduration: -1\n", r"duration: expected a number > 0 \(s\), got -1"),
        ("person: {kind: static, x: 3, y: 0, radius: -0.3}\n", r"person.radius: expected a number > 0"),
        ("person: {kind: flying, x: 3, y: 0}\n", r"person.kind: expected one of static, line, waypoints"),
        ("person: {kind: static, x: 3}\n", r"person.y: missing \(required\)"),
        ("person: {kind: static, x: 3, y: 0, speed: 1}\n", r"person.speed: unknown key"),
        ("person: {kind: static, x: 3, y: 0}\nobstacles: [{type: box, x: 5, y: 0, width: 0, height: 1}]\n",
         r"obstacles\[0\].width: expected a number > 0"),
        ("person: {kind: static, x: 3, y: 0}\nobstacles: [{type: star}]\n", r"obstacles\[0\].type: expected one of"),
        ("person: {kind: track, track: [[0, 1, 1], [0, 2, 2]]}\n", r"person.track: the times t must increase"),
        ("person: {kind: static, x: 3, y: 0}\nobstacles: [{type: disc, r: 0.3, x: 1, track: [[0, 5, 5]]}]\n",
         r"obstacles\[0\].x: not with track"),
        ("person: {kind: static, x: 3, y: 0}\nfollower: {vmax: 1}\n", r"follower.vmax: unknown key"),
        ("person: {kind: static, x: 3, y: 0}\nfollower: {v_max: -1}\n", r"v_max: expected a value > 0"),
        ("person: {kind: static, x: 3, y: 0}\nlaser: {noise: high}\n", r"laser.noise: expected a number"),
        ("person: {kind: static, x: 3, y: 0\nduration: 5\n", r"line \d+: YAML syntax error"),
        ("- just a list\n", r"a scenario file must hold a mapping"),
        # impossible scenes
        ("person: {kind: static, x: 3, y: 0}\nobstacles: [{type: box, x: 3, y: 0, width: 1, height: 1}]\n",
         r"person: the person's body starts inside a static obstacle"),
        ("person: {kind: line, x: 2, y: 0, velocity: [1, 0]}\nduration: 5\n"
         "obstacles: [{type: disc, x: 4, y: 0.2, r: 0.3}]\n", r"person: the person's body walks into a static obstacle"),
        ("person: {kind: static, x: 3, y: 0}\nobstacles: [{type: disc, x: 0.1, y: 0, r: 0.3}]\n",
         r"robot: starts inside \(or touching\) a static obstacle"),
    ],
)
def test_bad_files_give_one_line_naming_file_and_key(tmp_path, capsys, text, message):
    p = write(tmp_path, text)
    with pytest.raises(ScenarioError, match=message) as exc:
        sim.load_scenario(p)
    assert str(exc.value).startswith(str(p)) and "\n" not in str(exc.value)
    assert cli.main(["run", "--scenario", str(p), "--out", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err
    assert re.search(message, err) and "Traceback" not in err and err.count("\n") == 1


def test_json_syntax_errors_and_missing_files(tmp_path):
    p = write(tmp_path, '{"person": {"kind": "static", "x": 3,, "y": 0}}', "scene.json")
    with pytest.raises(ScenarioError, match=r"scene.json: line 1: JSON syntax error"):
        sim.load_scenario(p)
    with pytest.raises(FileNotFoundError, match="no such scenario file"):
        sim.load_scenario(tmp_path / "nosuch.yaml")


def test_moving_people_may_overlap_the_person_and_sections_apply(tmp_path):
    text = ("duration: 6\nperson: {kind: line, x: 2, y: 0, velocity: [1.0, 0]}\n"
            "obstacles: [{type: disc, r: 0.3, track: [[0, 2.2, 0], [6, 8.2, 0]]}]\n"  # walks along with the person
            "follower: {v_max: 0.8, follow_distance: 1.5}\nlaser: {noise: 0.0, resolution_deg: 1.0}\n"
            "camera: {fov_deg: 90}\n")
    spec = sim.load_scenario(write(tmp_path, text))
    cfg = sim.scenario_config(spec)
    assert cfg.follower.v_max == 0.8 and cfg.follower.follow_distance == 1.5 and cfg.laser.noise == 0.0
    assert len(cfg.laser.angles) == 181 and cfg.camera.fov_deg == 90
    run = sim.simulate(spec, "astar", seed=0)
    assert run.log["v"].max() <= 0.8 + 1e-12


# ------------------------------------------------------------------ tracks, discs, walks


def test_track_person_and_appearing_discs():
    spec = {"duration": 12.0, "person": {"kind": "track", "track": [[1.0, 3.0, 0.0], [3.0, 5.0, 0.0], [4.0, 5.0, 1.0]]},
            "obstacles": [{"type": "disc", "r": 0.3, "track": [[0, 2.0, 2.0], [10, 2.0, -2.0]], "appear": 2.0,
                           "disappear": 6.0}],
            "people": {"model": "disc"}}  # the laser sees the walking disc's body: 1.7 m ahead at t = 5
    check_scenario(spec)
    world = sim.build_world(spec)
    p, disc = world.person, world.discs[0]
    positions = []
    for _ in range(70):
        positions.append((round(world.t, 6), p.x, p.y, len(world.circles())))
        world.step(0.1)
    at = {t: (x, y, n) for t, x, y, n in positions}
    assert at[0.0][:2] == (3.0, 0.0) and at[0.5][:2] == (3.0, 0.0)  # standing before the first sample
    assert at[2.0][:2] == pytest.approx((4.0, 0.0))  # linear between samples
    assert at[3.5][:2] == pytest.approx((5.0, 0.5))
    assert at[5.0][:2] == pytest.approx((5.0, 1.0))  # standing after the last
    assert at[1.0][2] == 0 and at[2.0][2] == 1 and at[6.0][2] == 1 and at[6.1][2] == 0  # present in [2, 6] only
    assert disc.center(5.0) == pytest.approx((2.0, 0.0))
    # absent for the laser (and so for everything built on it)
    rng = np.random.default_rng(0)
    laser = sim.Laser(noise=0.0)
    world.t = 1.0
    before = laser.scan(world, (0.0, 0.0, math.pi / 2), rng)
    world.t = 5.0  # the disc at (2, 0): ahead of a robot at the origin looking along +x
    during = laser.scan(world, (0.0, 0.0, 0.0), rng)
    world.t = 7.0
    after = laser.scan(world, (0.0, 0.0, 0.0), rng)
    ahead = np.argmin(np.abs(laser.angles))
    assert during[ahead] == pytest.approx(1.7) and not np.isfinite(after[ahead]) and before.shape == during.shape


def test_random_walk_steers_round_obstacles():
    spec = {"duration": 60.0, "person": {"kind": "random_walk", "x": 0.0, "y": 0.0, "speed": 1.3, "turn_sigma": 1.5},
            "obstacles": [{"type": "box", "x": 0.0, "y": 3.0, "width": 8.0, "height": 0.4},
                          {"type": "box", "x": 0.0, "y": -3.0, "width": 8.0, "height": 0.4},
                          {"type": "box", "x": 3.0, "y": 0.0, "width": 0.4, "height": 6.0},
                          {"type": "box", "x": -3.0, "y": 0.0, "width": 0.4, "height": 6.0},
                          {"type": "disc", "x": 1.0, "y": 1.0, "r": 0.4}]}
    world = sim.build_world(spec)
    world.person.reset(7)
    moved = 0.0
    for _ in range(600):
        x, y = world.person.x, world.person.y
        world.step(0.1)
        moved += math.hypot(world.person.x - x, world.person.y - y)
        assert world.static_clearance([[world.person.x, world.person.y]])[0] >= world.person.radius
    assert moved > 30.0  # it kept walking inside the room


# ------------------------------------------------------------------ real pedestrians


@needs_pedestrians
def test_pedestrian_tracks_and_their_timing():
    hotel = pedestrian_tracks(PEDESTRIANS / "biwi_hotel.txt", 0.4)
    first = min(tr[0, 0] for tr in hotel.values())
    assert first == 0.0 and all(np.all(np.diff(tr[:, 0]) > 0) for tr in hotel.values())
    assert default_step(PEDESTRIANS / "biwi_eth.txt") == pytest.approx(0.4 * 10 / 6)
    for name, want in (("biwi_hotel", 1.27), ("biwi_eth", 1.47)):
        tracks = pedestrian_tracks(PEDESTRIANS / f"{name}.txt", default_step(PEDESTRIANS / f"{name}.txt"))
        speed = np.concatenate([np.hypot(*np.diff(t[:, 1:], axis=0).T) / np.diff(t[:, 0]) for t in tracks.values()
                                if len(t) > 1])
        assert np.median(speed) == pytest.approx(want, abs=0.01)  # walking speeds, with the right time step
    assert len(followable(hotel)) == 47


@needs_pedestrians
def test_pedestrian_scenario_follows_the_real_track():
    path = PEDESTRIANS / "biwi_hotel.txt"
    tracks = pedestrian_tracks(path, 0.4)
    pid = followable(tracks)[3]
    spec = pedestrian_scenario(path, pid)
    check_scenario(spec, spec["name"])
    me = tracks[pid]
    assert spec["name"] == f"biwi_hotel:{pid}" and spec["duration"] == pytest.approx(me[-1, 0] - me[0, 0])
    start = np.array(spec["person"]["track"][0][1:])
    assert math.hypot(*(np.array([spec["robot"]["x"], spec["robot"]["y"]]) - start)) == pytest.approx(1.5)
    world = sim.build_world(spec)
    err = 0.0
    for _ in range(int(spec["duration"] / 0.1)):
        t = world.t + me[0, 0]
        want = (np.interp(t, me[:, 0], me[:, 1]), np.interp(t, me[:, 0], me[:, 2]))
        err = max(err, math.hypot(world.person.x - want[0], world.person.y - want[1]))
        present = [d for d in world.discs if d.present(world.t)]
        for d in present:  # every other pedestrian is where the data has them, only while it has them
            assert d.appear <= world.t <= d.disappear
        world.step(0.1)
    assert err < 1e-6
    run = sim.simulate(spec, "atstar", seed=0)
    assert run.metrics["cycles"] == int(round(spec["duration"] / 0.1))
    with pytest.raises(ValueError, match="follow: pedestrian 99999 is not in"):
        pedestrian_scenario(path, 99999)


@needs_pedestrians
def test_the_robot_never_starts_inside_a_pedestrian():
    # People walk in groups: 1.5 m behind the followed person someone else may be walking.
    # The robot then starts at the nearest clear offset (1-3 m), never inside anyone.
    moved = 0
    for name in ("biwi_eth", "biwi_hotel"):
        path = PEDESTRIANS / f"{name}.txt"
        for pid in followable(pedestrian_tracks(path, default_step(path))):
            spec = pedestrian_scenario(path, pid)
            world = sim.build_world(spec)
            rx, ry = spec["robot"]["x"], spec["robot"]["y"]
            assert world.clearance(rx, ry) - 0.25 >= 0.1 - 1e-9, spec["name"]
            start = spec["person"]["track"][0][1:]
            offset = math.hypot(rx - start[0], ry - start[1])
            assert 1.0 - 1e-9 <= offset <= 3.0 + 1e-9
            moved += abs(offset - 1.5) > 1e-9
    assert moved == 12  # of 210 scenes (10 eth, 2 hotel)


@needs_pedestrians
def test_cli_runs_and_sweeps_pedestrians(tmp_path, capsys):
    path = str(PEDESTRIANS / "biwi_hotel.txt")
    pid = followable(pedestrian_tracks(path, 0.4))[0]
    assert cli.main(["run", "--pedestrians", path, "--follow", str(pid), "--out", str(tmp_path), "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["scenario"] == f"biwi_hotel:{pid}"
    assert cli.main(["sweep", "--pedestrians", path, "--follow", f"{pid}", "--planners", "atstar,astar",
                     "--workers", "1", "--out", str(tmp_path / "sw"), "--json"]) == 0
    rows = (tmp_path / "sw" / "rows.csv").read_text().splitlines()
    assert len(rows) == 3 and f"biwi_hotel:{pid}" in rows[1]
    assert cli.main(["run", "--pedestrians", path, "--out", str(tmp_path)]) == 2
    assert "--follow" in capsys.readouterr().err


# ------------------------------------------------------------------ metrics and intervals


def test_the_fields_metrics():
    run = sim.simulate("crossing", "atstar", seed=0)
    m, log = run.metrics, run.log
    assert set(m) == set(sim.METRIC_KEYS)
    dist = np.hypot(log["person_x"] - log["robot_x"], log["person_y"] - log["robot_y"])
    assert m["target_visible_ratio"] == pytest.approx(log["target_seen"].mean(), abs=1e-4)
    assert m["following_zone_ratio"] == pytest.approx((np.abs(dist - 1.0) <= 0.5).mean(), abs=1e-4)
    assert m["jerk_mean"] == pytest.approx(np.abs(np.diff(log["v"], 2)).mean() / 0.01, rel=1e-3)
    assert m["angular_jerk_mean"] == pytest.approx(np.abs(np.diff(log["omega"], 2)).mean() / 0.01, rel=1e-3)
    assert m["intrusion_s"] == pytest.approx((log["people_gap"] < 0.45).sum() * 0.1, abs=1e-6)
    assert m["success"] == bool(m["collisions"] == 0 and dist[-1] <= 2.0)  # every contact fails a run
    behind = {"duration": 3.0, "person": {"kind": "static", "x": -3.0, "y": 0.0}}
    never = sim.simulate({**behind, "detector": "ideal"}, "astar")
    assert never.metrics["success"] is False and never.metrics["target_visible_ratio"] == 0.0
    # the detector model's false positives that look like the person count as sightings (the tracker's)
    phantoms = sim.simulate(behind, "astar")
    assert phantoms.metrics["success"] is False and 0.0 < phantoms.metrics["target_visible_ratio"] < 0.2


def test_intervals_against_scipy():
    scipy_stats = pytest.importorskip("scipy.stats")
    for df in (1, 2, 5, 10, 29, 30, 31, 50, 120, 1000):
        assert student_t_quantile(df) == pytest.approx(scipy_stats.t.ppf(0.975, df), abs=2e-5)
    v = np.random.default_rng(1).normal(size=12)
    want = scipy_stats.t.ppf(0.975, 11) * v.std(ddof=1) / math.sqrt(12)
    assert student_t_interval(v) == pytest.approx(want, rel=1e-5)
    lo, hi = wilson_interval(3, 20)
    p, n, z = 0.15, 20, scipy_stats.norm.ppf(0.975)
    c = (p + z * z / (2 * n)) / (1 + z * z / n)
    h = z / (1 + z * z / n) * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n))
    assert (lo, hi) == pytest.approx((c - h, c + h))
    assert wilson_interval(0, 10)[0] == 0.0 and wilson_interval(10, 10)[1] == pytest.approx(1.0)
    with pytest.raises(ValueError, match="hits, n"):
        wilson_interval(3, 2)


SCENARIO_DOC = REPO / "docs" / "scenarios.md"


def test_the_docs_document_every_scenario_key():
    page = SCENARIO_DOC.read_text()
    assert key_table() in page, "docs/scenarios.md's key tables differ from atstar.sim.schema.key_table()"


def test_the_docs_example_scenario_loads_and_runs(tmp_path):
    page = SCENARIO_DOC.read_text()
    block = page.split("```yaml\n", 1)[1].split("```", 1)[0]
    spec = sim.load_scenario(write(tmp_path, block, "my_scene.yaml"))
    assert spec["name"] == "my_scene" and sim.simulate(spec, "atstar").metrics["cycles"] == 200


def test_yaml_of_a_generated_scene_loads(tmp_path):
    spec = random_scenario(3)
    p = write(tmp_path, yaml.safe_dump(spec))
    assert sim.load_scenario(p)["name"] == "random-3"


# ------------------------------------------------------------------ a map as the static world


def _wall_map(tmp_path):
    """A 6 x 4 m room (5 cm cells, lower-left corner at (-1, -2)) with walls round it
    and a wall at x = 3 m from y = -2 to y = 1 m: a gap to its left (y > 1)."""
    from atstar.maps import save_ros_map

    free = np.ones((80, 120), dtype=bool)
    free[:2, :] = free[-2:, :] = False
    free[:, :2] = free[:, -2:] = False
    free[20:, 80:82] = False  # rows 20.. are y < 1 m; cols 80-81 are x in [3, 3.1)
    save_ros_map(tmp_path / "room.yaml", free, resolution=0.05, origin=(-1.0, -2.0, 0.0))
    return free


def test_a_map_is_the_static_world(tmp_path):
    _wall_map(tmp_path)
    write(tmp_path, "map: room.yaml\nduration: 3\nperson: {kind: static, x: 4.0, y: 0.0}\n")
    spec = sim.load_scenario(tmp_path / "scene.yaml")  # relative to the scenario file
    world = sim.build_world(spec)
    assert world.map is not None and world.map.obstacles.shape == (80, 120)
    # The laser sees the wall 3 m ahead, the side walls 1.9 m left and 1.9 m right.
    laser = sim.Laser(noise=0.0)
    world.person.x = 50.0  # out of the way
    r = laser.scan(world, (0.0, 0.0, 0.0), np.random.default_rng(0))
    mid = len(r) // 2
    assert r[mid] == pytest.approx(3.0, abs=1e-9)
    assert r[0] == pytest.approx(1.9, abs=1e-9) and r[-1] == pytest.approx(1.9, abs=1e-9)
    assert world.clearance(2.5, 0.0) == pytest.approx(0.5, abs=1e-9)
    assert world.clearance(3.05, 0.0) == 0.0 and world.static_clearance([[3.05, 0.0]])[0] == 0.0
    # The wall hides the person behind it from the camera, not one in the gap.
    cam = sim.Camera(noise_deg=0.0)
    world.person.x, world.person.y = 4.0, 0.0
    assert cam.observe(world, (0.0, 0.0, 0.0), np.random.default_rng(0)) is None
    world.person.y = 1.5
    assert cam.observe(world, (0.0, 1.5, 0.0), np.random.default_rng(0)) is not None


def test_a_map_scene_rejects_impossible_paths_and_runs(tmp_path):
    _wall_map(tmp_path)
    through = "map: room.yaml\nperson: {kind: waypoints, x: 1.0, y: 0.0, speed: 1.0, points: [[5, 0]]}\n"
    with pytest.raises(ScenarioError, match=r"person: .*obstacle"):
        sim.load_scenario(write(tmp_path, through))
    inside = "map: room.yaml\nrobot: {x: 3.05, y: 0.0}\nperson: {kind: static, x: 1.0, y: 0.0}\n"
    with pytest.raises(ScenarioError, match=r"robot: starts inside"):
        sim.load_scenario(write(tmp_path, inside))
    with pytest.raises(ScenarioError, match=r"map: .*nowhere.yaml"):
        sim.load_scenario(write(tmp_path, "map: nowhere.yaml\nperson: {kind: static, x: 1, y: 0}\n"))
    # Round the wall through the gap: the robot follows without touching the map's walls.
    around = ("map: room.yaml\nduration: 12\nperson: {kind: waypoints, x: 1.0, y: 0.0, speed: 1.0, "
              "points: [[2.0, 1.5], [4.0, 1.5], [4.3, -1.0]]}\n")
    spec = sim.load_scenario(write(tmp_path, around))
    run = sim.simulate(spec, "atstar", seed=0)
    assert run.metrics["collisions_at_fault"] == 0 and run.metrics["collisions_struck"] == 0
    assert run.log["clearance"].min() > 0.0
    assert run.log["robot_x"].max() > 3.0  # it went round the wall's end, not through it


def test_a_person_reaching_the_robot_on_a_map_is_a_collision_not_a_crash(tmp_path):
    """The person walks into the robot: with a map the camera's occlusion cast got a negative range
    (the person's centre closer than their radius) and the run stopped with an error; it is a contact,
    as without a map."""
    _wall_map(tmp_path)
    into = "duration: 4\nperson: {kind: waypoints, x: 2.0, y: 0.0, speed: 1.0, points: [[0.1, 0.0]]}\n"
    runs = {}
    for name, text in (("map", "map: room.yaml\n" + into), ("open", into)):
        spec = sim.load_scenario(write(tmp_path, text, f"{name}.yaml"))
        runs[name] = sim.simulate(spec, "atstar", seed=0)
    for run in runs.values():
        assert run.metrics["collisions"] >= 1
    assert runs["map"].metrics["collisions"] == runs["open"].metrics["collisions"]
    # and the camera itself, the person's body over the robot's centre
    world = sim.build_world(sim.load_scenario(tmp_path / "map.yaml"))
    world.person.x, world.person.y = 0.1, 0.0
    assert sim.Camera(noise_deg=0.0).observe(world, (0.0, 0.0, 0.0), np.random.default_rng(0)) is not None


def test_numbers_in_exponent_form_are_numbers(tmp_path, capsys):
    """PyYAML (YAML 1.1) reads 1e-2 as a string; a scenario (and a map) reads it as YAML 1.2 does: 0.01."""
    text = ("duration: 2e0\nlaser: {noise: 1e-2, max_range: 8E+0}\nfollower: {v_max: 12e-1}\n"
            "person: {kind: static, x: 3e0, y: -5e-1}\n")
    spec = sim.load_scenario(write(tmp_path, text))
    assert spec["laser"] == {"noise": 0.01, "max_range": 8.0} and spec["duration"] == 2.0
    assert spec["person"]["y"] == -0.5 and spec["follower"]["v_max"] == pytest.approx(1.2)
    assert sim.scenarios.scenario_config(spec).laser.noise == 0.01
    assert cli.main(["scenario", "check", str(tmp_path / "scene.yaml")]) == 0
    capsys.readouterr()
    # a quoted string stays a string, and the message says what it got
    with pytest.raises(ScenarioError, match=r"laser.noise: expected a number \(m\), got '1e-2' \(a string\)"):
        sim.load_scenario(write(tmp_path, "laser: {noise: '1e-2'}\nperson: {kind: static, x: 3, y: 0}\n"))
    # ROS map YAML files too (map_server reads them with yaml-cpp, as YAML 1.2)
    from atstar.maps import load_map, save_ros_map

    save_ros_map(tmp_path / "m.yaml", np.ones((4, 4), bool), resolution=0.05)
    meta = (tmp_path / "m.yaml").read_text().replace("resolution: 0.05", "resolution: 5e-2")
    (tmp_path / "m.yaml").write_text(meta)
    assert load_map(tmp_path / "m.yaml").resolution == 0.05


def test_the_shipped_plaza_is_an_eth_file_of_walkers_who_never_overlap(tmp_path, capsys):
    """atstar.data's plaza.txt: the ETH/UCY format (tab separated frame ped_id x y, frames stepping by 10),
    10-30 walkers at 0.8-1.5 m/s, no two bodies (0.3 m) overlapping, a followable walker 1; a clone with no
    ../shared runs the documented command on it (docs/tutorials/pedestrians.md)."""
    from atstar import data

    path = data.path("plaza.txt")
    rows = [line.split("\t") for line in Path(path).read_text().splitlines()]
    assert all(len(r) == 4 for r in rows)
    frames = np.array([int(r[0]) for r in rows])
    assert frames.min() == 0 and (frames % 10 == 0).all()
    tracks = pedestrian_tracks(path, default_step(path))
    assert default_step(path) == 0.4 and 10 <= len(tracks) <= 30
    for pid, tr in tracks.items():
        assert np.allclose(np.diff(tr[:, 0]), 0.4), pid  # no gaps
        speed = np.hypot(*np.diff(tr[:, 1:], axis=0).T) / 0.4
        assert 0.8 - 0.03 <= speed[:-1].min() and speed.max() <= 1.5 + 0.03, pid  # the last step may be short
    ids = sorted(tracks)
    for i, a in enumerate(ids):
        for b in ids[i + 1:]:
            ta, tb = tracks[a], tracks[b]
            common = np.intersect1d(np.round(ta[:, 0], 6), np.round(tb[:, 0], 6))
            if len(common):
                pa = np.array([track_point(ta, t) for t in np.linspace(common[0], common[-1], 8 * len(common))])
                pb = np.array([track_point(tb, t) for t in np.linspace(common[0], common[-1], 8 * len(common))])
                assert np.hypot(*(pa - pb).T).min() >= 2 * 0.3, (a, b)
    assert 1 in followable(tracks)
    assert cli.main(["run", "--pedestrians", path, "--follow", "1", "--out", str(tmp_path), "--json"]) == 0
    result = json.loads(capsys.readouterr().out)
    assert result["scenario"] == "plaza:1" and result["metrics"]["cycles"] > 100


def test_the_docs_name_every_test_that_needs_the_real_pedestrians():
    """How to test (docs/contributing/testing.md, linked from the README's Test section) says which tests
    skip without the ETH BIWI files and where they are read from; the real files' source is cited."""
    import ast

    tree = ast.parse(Path(__file__).read_text())
    needing = [f.name for f in tree.body if isinstance(f, ast.FunctionDef)
               and any(getattr(d, "id", None) == "needs_pedestrians" for d in f.decorator_list)]
    testing = (REPO / "docs" / "contributing" / "testing.md").read_text()
    assert len(needing) == 4 and all(f"`{name}`" in testing for name in needing), needing
    assert "ATSTAR_PEDESTRIANS" in testing and "ATSTAR_MOVINGAI" in testing
    readme = (REPO / "README.md").read_text()
    test_section = readme[readme.index("\n## Test\n"):readme.index("\n## Three examples\n")]
    assert "ATSTAR_PEDESTRIANS" in test_section and "ATSTAR_MOVINGAI" in test_section
    assert "(docs/contributing/testing.md)" in test_section and "(docs/tutorials/pedestrians.md)" in test_section
    pedestrians = (REPO / "docs" / "tutorials" / "pedestrians.md").read_text()
    assert "Pellegrini" in pedestrians and "Lerner" in pedestrians  # the real files' source is cited
