"""The simulator's per-cycle work moved into atstar._core or vectorised (issue 31) gives the same
results, bit for bit, as the Python it replaced (tests/python/sim_reference.py, the oracle)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from shared_data import PEDESTRIANS
from sim_reference import NumpyContacts, note_people

import atstar.sim as sim
import atstar.sim.runner as runner
from atstar import _core
from atstar.frames import arc_pose
from atstar.sim.contacts import Contacts, _closest, _pieces
from atstar.sim.pedestrians import default_step, followable, pedestrian_scenario, pedestrian_tracks


def same(a, b) -> bool:
    a, b = np.asarray(a), np.asarray(b)
    return np.array_equal(a, b, equal_nan=a.dtype.kind == "f")


def test_closest_approach_is_the_numpy_closest_bit_for_bit():
    rng = np.random.default_rng(31)
    for trial in range(300):
        s, k = int(rng.integers(1, 6)), int(rng.integers(0, 7))
        robot = rng.uniform(-3, 3, (s + 1, 2)) * rng.choice([1e-3, 1.0, 50.0])
        bodies = robot[:, None, :] + rng.normal(0, rng.choice([0.05, 0.5, 2.0]), (s + 1, k, 2))
        if trial % 5 == 0:  # standing bodies and a standing robot: pieces with no relative motion
            bodies[:] = bodies[0]
            robot[:] = robot[0]
        if trial % 7 == 0 and k:  # a body moving with the robot
            bodies[:, 0] = robot + 0.3
        reach = rng.uniform(0, 1.0, k) if trial % 3 else np.zeros(k)
        d, onset = _pieces(robot, bodies, reach)
        assert d.shape == onset.shape == (s, k)
        d0, onset0 = _closest(robot[:-1, None], robot[1:, None], bodies[:-1], bodies[1:], reach)
        assert same(d, d0) and same(onset, onset0), trial
        if k:  # the broadcasts the contact count uses: one robot piece against every body, one body's pieces
            whole, _ = _closest(robot[0], robot[-1], bodies[0], bodies[-1])
            assert same(_pieces(robot[[0, -1]], np.stack([bodies[0], bodies[-1]]), np.zeros(k))[0][0], whole)
            dp, op = _closest(robot[:-1], robot[1:], bodies[:-1, 0], bodies[1:, 0], float(reach[0]))
            d1, o1 = _pieces(robot, bodies[:, :1], reach[:1])
            assert same(d1[:, 0], dp) and same(o1[:, 0], op)


def test_closest_approach_refuses_bodies_that_do_not_fit():
    robot = np.zeros((3, 2))
    with pytest.raises(ValueError, match="bodies: expected 3 x 2"):
        _core.closest_approach(robot, np.zeros((5, 2)), np.zeros(2))
    with pytest.raises(ValueError, match="robot: expected at least 2 points"):
        _core.closest_approach(np.zeros((1, 2)), np.zeros((0, 2)), np.zeros(0))
    with pytest.raises(TypeError, match="reach"):
        _core.closest_approach(robot, np.zeros((6, 2)), np.zeros((2, 1)))


def _random_world(rng: np.random.Generator) -> sim.World:
    discs = []
    for _ in range(int(rng.integers(1, 9))):
        x, y = rng.uniform(-3, 3, 2)
        kind = rng.integers(0, 3)
        if kind == 0:
            discs.append(sim.Disc(x, y, 0.3, velocity=tuple(rng.uniform(-1.5, 1.5, 2))))
        elif kind == 1:
            times = np.sort(rng.uniform(-1, 8, 6))
            track = np.column_stack([times, x + np.cumsum(rng.normal(0, 0.8, 6)), y + np.cumsum(rng.normal(0, 0.8, 6))])
            discs.append(sim.Disc(x, y, 0.3, track=track, appear=float(times[1]), disappear=float(times[-2])))
        else:
            discs.append(sim.Disc(x, y, float(rng.uniform(0.1, 0.5))))
    polygons = [sim.Polygon.box(*rng.uniform(-3, 3, 2), *rng.uniform(0.1, 1.0, 2), float(rng.uniform(-3, 3)))
                for _ in range(int(rng.integers(0, 3)))]
    return sim.World(polygons=polygons, discs=discs, person=sim.Person(kind="static", x=50.0, y=50.0))


def test_the_contact_count_is_the_numpy_oracle_bit_for_bit():
    rng = np.random.default_rng(310)
    events = 0
    kinds: set[str] = set()
    for trial in range(60):
        world, twin = _random_world(np.random.default_rng([trial, 1])), _random_world(np.random.default_rng([trial, 1]))
        ours, oracle = Contacts(world, 0.25, 0.1), NumpyContacts(twin, 0.25, 0.1)
        pose = (float(rng.uniform(-1, 1)), float(rng.uniform(-1, 1)), float(rng.uniform(-math.pi, math.pi)))
        person = np.array([0.5, 0.0])
        for k in range(60):
            v, omega = float(rng.uniform(-1.0, 1.5)), float(rng.uniform(-2.0, 2.0))
            step = rng.normal(0, 0.15, 2)
            p0, p1 = tuple(person), tuple(person + step)
            a = ours.step(k * 0.1, pose, v, omega, p0, p1)
            b = oracle.step(k * 0.1, pose, v, omega, p0, p1)
            assert a == b, (trial, k)
            world.t += 0.1
            twin.t += 0.1
            x, y, th = arc_pose(v, omega, 0.1, pose)
            pose, person = (float(x), float(y), float(th)), person + step
        assert ours.events == oracle.events and ours.contact_s == oracle.contact_s
        assert ours.min_gap_people == oracle.min_gap_people or (math.isinf(ours.min_gap_people)
                                                                 and math.isinf(oracle.min_gap_people))
        events += len(ours.events)
        kinds |= {e.kind for e in ours.events}
    assert events > 100 and kinds == {"disc", "person", "polygon"}  # the comparison saw contacts begin


def _run(spec, oracle: bool, monkeypatch: pytest.MonkeyPatch):
    with monkeypatch.context() as m:
        if oracle:
            m.setattr(runner, "Contacts", NumpyContacts)
            m.setattr(runner.Simulation, "_note_people", note_people)
        return sim.simulate(spec, "atstar", seed=3)


def _scene(name: str):
    if not name.startswith("biwi_eth"):
        return name
    path = PEDESTRIANS / "biwi_eth.txt"
    if not path.is_file():
        pytest.skip(f"{path} is missing (set ATSTAR_PEDESTRIANS)")
    tracks = pedestrian_tracks(path, default_step(path))
    spec = pedestrian_scenario(path, followable(tracks)[7])  # three contacts at seed 3
    return {**spec, "rear_laser": {"fov_deg": 180}} if name.endswith("rear") else spec


@pytest.mark.parametrize("name", ["moving", "crossing", "cluttered", "biwi_eth", "biwi_eth_rear"])
def test_a_run_is_the_oracles_run_bit_for_bit(name, monkeypatch):
    spec = _scene(name)
    ours, oracle = _run(spec, False, monkeypatch), _run(spec, True, monkeypatch)
    assert ours.contacts == oracle.contacts
    timed = {"planner_ms", "planner_ms_mean", "planner_ms_p99"}  # the planner's wall time: not a result
    assert {k: v for k, v in ours.metrics.items() if k not in timed} == \
        {k: v for k, v in oracle.metrics.items() if k not in timed}
    assert ours.log.keys() == oracle.log.keys()
    assert all(same(ours.log[k], oracle.log[k]) for k in ours.log if k not in timed)
    assert ours.truth_frames == oracle.truth_frames and ours.track_frames == oracle.track_frames
    assert [list(f) for f in ours.truth_frames] == [list(f) for f in oracle.truth_frames]  # in the same order
    assert sum(map(len, ours.track_frames)) > 0  # tracks were compared
    if name.startswith("biwi_eth"):
        assert any(len(f) > 1 for f in ours.truth_frames)  # others than the followed person in view
