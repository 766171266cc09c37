"""Contacts labelled after the run (atstar.sim.avoidability): the cause, and whether some admissible
motion from 2 s before would have kept every body clear."""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest

from atstar.follow import FollowerConfig
from atstar.sim import RunResult, SimConfig, build_world, simulate
from atstar.sim.avoidability import avoidability, cause, label_contacts
from atstar.sim.contacts import Contact, Contacts

DT = 0.1
WALL = 0.45  # the corridor's half width: a robot of 0.25 m and a pedestrian of 0.3 m cannot pass


def _corridor(length: float = 40.0) -> list[dict[str, Any]]:
    return [{"type": "box", "x": 0.0, "y": sign * (WALL + 0.1), "width": length, "height": 0.2} for sign in (1, -1)]


def _standing(spec: dict[str, Any]) -> RunResult:
    """A run of ``spec`` in which the robot stands still where it starts: its log and contacts as the
    simulator counts them."""
    world = build_world(spec)
    world.person.reset(1)
    cfg = SimConfig()
    r0 = spec["robot"]
    pose = (float(r0["x"]), float(r0["y"]), float(r0.get("theta", 0.0)))
    counter = Contacts(world, cfg.follower.robot_radius, DT)
    rows = []
    for k in range(int(round(spec["duration"] / DT))):
        before = (world.person.x, world.person.y)
        rows.append((k * DT, *pose, world.person.x, world.person.y, 0.0, 0.0))
        world.step(DT)
        counter.step(k * DT, pose, 0.0, 0.0, before, (world.person.x, world.person.y))
    keys = ("t", "robot_x", "robot_y", "robot_theta", "person_x", "person_y", "v_applied", "omega_applied")
    log = {key: np.array(col, dtype=float) for key, col in zip(keys, zip(*rows))}
    return RunResult("test", "none", 0, log, {}, world=world, contacts=list(counter.events), config=cfg)


def _only(run: RunResult) -> Contact:
    assert len(run.contacts) == 1, run.contacts
    return run.contacts[0]


def test_a_walker_the_robot_could_have_backed_away_from_is_avoidable() -> None:
    # a slow pedestrian walks down the corridor into the standing robot; backing off (0.25 m/s) outruns them
    spec = {"duration": 8.0, "robot": {"x": 0.0, "y": 0.0, "theta": 0.0},
            "person": {"kind": "static", "x": 15.0, "y": 0.0},
            "obstacles": _corridor() + [{"type": "disc", "r": 0.3, "vx": -0.2, "vy": 0.0, "x": 1.5, "y": 0.0}]}
    run = _standing(spec)
    c = _only(run)
    assert c.kind == "disc" and not c.appeared and c.t == pytest.approx(4.75, abs=0.03)
    assert cause(c) == "struck while stopped"
    a = avoidability(run, c)
    assert a.avoidable
    assert a.start == pytest.approx(2.7) and a.end == pytest.approx(6.8)
    assert len(a.commands) == round((a.end - a.start) / DT) and a.least_gap > 0
    assert min(v for v, _ in a.commands) < 0  # it backed off
    # the motion found, driven: no contact with anything (the run's own count)
    world = build_world(spec)
    counter = Contacts(world, 0.25, DT)
    pose = (0.0, 0.0, 0.0)
    from atstar.frames import arc_pose
    for j, (v, w) in enumerate(a.commands):
        counter.step(a.start + j * DT, pose, v, w, (15.0, 0.0), (15.0, 0.0))
        pose = tuple(float(q) for q in arc_pose(v, w, DT, pose))  # type: ignore[assignment]
    assert counter.events == []


def test_a_body_that_appears_on_the_robot_is_not_avoidable() -> None:
    # the robot stands in a box hardly larger than itself; a body appears on it
    box = [{"type": "box", "x": sx * 0.4, "y": sy * 0.4, "width": 0.2 if sx else 1.0, "height": 0.2 if sy else 1.0}
           for sx, sy in ((1, 0), (-1, 0), (0, 1), (0, -1))]
    spec = {"duration": 6.0, "robot": {"x": 0.0, "y": 0.0, "theta": 0.0},
            "person": {"kind": "static", "x": 5.0, "y": 0.0},
            "obstacles": box + [{"type": "disc", "r": 0.3, "x": 0.0, "y": 0.0, "appear": 3.0}]}
    run = _standing(spec)
    c = _only(run)
    assert c.appeared and cause(c) == "appeared"
    a = avoidability(run, c)
    assert not a.avoidable and a.commands == ()
    assert a.lasted < 2.0 + 0.2  # nothing kept clear much beyond the body's appearing
    assert label_contacts(run) == []  # an appeared contact is not counted, so not labelled
    # in the open the same body could have been left behind
    spec["obstacles"] = spec["obstacles"][-1:]
    run = _standing(spec)
    assert avoidability(run, _only(run)).avoidable


def test_a_pedestrian_faster_than_v_max_from_behind_in_a_corridor_is_not_avoidable() -> None:
    spec = {"duration": 8.0, "robot": {"x": 0.0, "y": 0.0, "theta": 0.0},
            "person": {"kind": "static", "x": 19.0, "y": 0.0},
            "obstacles": _corridor() + [{"type": "disc", "r": 0.3, "vx": 3.0, "vy": 0.0, "x": -9.0, "y": 0.0}]}
    run = _standing(spec)
    c = _only(run)
    assert c.t == pytest.approx(8.45 / 3.0, abs=0.03)
    a = avoidability(run, c)
    assert not a.avoidable
    # no motion lasts to the window's end; fleeing ahead puts the contact off beyond the onset
    assert c.t - a.start < a.lasted < a.end - a.start
    # the same walker at 1 m/s is outrun (driving ahead at v_max)
    spec["obstacles"][-1] = {"type": "disc", "r": 0.3, "vx": 1.0, "vy": 0.0, "x": -4.0, "y": 0.0}
    run = _standing(spec)
    assert avoidability(run, _only(run)).avoidable


def test_causes_of_a_simulated_run_and_bad_arguments() -> None:
    # a pedestrian walks through the robot, who waits behind a standing person (docs/contacts.md's example)
    spec = {"duration": 4.0, "robot": {"x": 0.0, "y": 0.0, "theta": 0.0},
            "person": {"kind": "static", "x": 1.2, "y": 0.0},
            "obstacles": [{"type": "disc", "r": 0.3, "track": [[0.0, 0.0, -4.0], [4.0, 0.0, 4.0]]}]}
    run = simulate(spec, "atstar", seed=0)
    labels = label_contacts(run)
    assert [lab.contact for lab in labels] == [c for c in run.contacts if not c.appeared] and labels
    for lab in labels:
        assert lab.cause in ("drove into", "struck while stopped", "struck while driving")
        assert lab.avoidance.start == pytest.approx(max(0.0, np.floor((lab.contact.t - 2.0) / DT + 1e-9) * DT))
    # the same labels again (deterministic)
    assert label_contacts(run) == labels
    c = labels[0].contact
    with pytest.raises(ValueError, match="beam"):
        avoidability(run, c, beam=0)
    with pytest.raises(ValueError, match="before"):
        avoidability(run, c, before=-1.0)
    with pytest.raises(TypeError, match="config"):
        avoidability(run, c, config=SimConfig())  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="footprint"):
        avoidability(run, c, config=FollowerConfig(footprint=[[0.3, 0.2], [-0.3, 0.2], [-0.3, -0.2], [0.3, -0.2]]))
