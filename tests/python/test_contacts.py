"""Every contact counted, over the motion between cycles (ALGORITHM.md §10-11): the swept
test, one event per contact, bodies that had just appeared counted apart, the at-fault label."""

from __future__ import annotations

import math

import numpy as np
import pytest

import atstar.sim as sim
from atstar.follow import Footprint
from atstar.sim.contacts import APPEARED, Contacts

FAR = sim.Person(kind="static", x=50.0, y=50.0)
R, DT = 0.25, 0.1


def run(world, poses_and_commands, person=(50.0, 50.0)):
    """Step a Contacts counter through (pose, v, omega) cycles, moving the world as the simulator does."""
    c = Contacts(world, R, DT)
    for k, (pose, v, w) in enumerate(poses_and_commands):
        c.step(k * DT, pose, v, w, person, person)
        world.t += DT
    return c


def test_a_contact_between_two_cycle_instants_is_counted():
    # a disc crossing the standing robot at 20 m/s: 1 m away at both instants, through it in between
    fast = sim.Disc(0.0, 0.0, 0.3, track=np.array([[0.0, -1.0, 0.0], [0.1, 1.0, 0.0], [9.0, 1.0, 0.0]]))
    world = sim.World(discs=[fast], person=FAR)
    assert world.clearance(0.0, 0.0) > R and (world.t, world.discs[0].center(0.1)) == (0.0, (1.0, 0.0))
    c = run(world, [((0.0, 0.0, 0.0), 0.0, 0.0)])
    assert len(c.counted) == 1 and c.counted[0].kind == "disc" and c.counted[0].person
    assert not c.counted[0].at_fault  # it ran into a standing robot
    assert 0 < c.contact_s <= DT  # counted in pieces of dt / 4


def test_the_robot_sweeping_past_a_corner_between_instants():
    # a thin post the robot drives through within one cycle at 3 m/s (0.3 m per cycle)
    post = sim.Polygon.box(0.15, 0.0, 0.02, 0.02)
    world = sim.World(polygons=[post], person=FAR)
    start = (-0.4, 0.0, 0.0)
    assert world.clearance(-0.4, 0.0) > R and world.clearance(-0.1, 0.0) > 0.0
    c = run(world, [(start, 3.0, 0.0)])
    assert [(e.kind, e.at_fault) for e in c.counted] == [("polygon", True)]


def test_every_kind_of_body_counts_and_each_contact_once():
    box = sim.Polygon.box(1.0, 0.0, 0.4, 0.4)  # its face at x = 0.8
    world = sim.World(polygons=[box], discs=[sim.Disc(-2.0, 3.0, 0.3)], person=FAR)
    # drive into the box, stay against it for 5 cycles, back off, drive in again
    cycles = [((0.5, 0.0, 0.0), 0.5, 0.0)] + [((0.56, 0.0, 0.0), 0.0, 0.0)] * 5 + \
        [((0.56, 0.0, 0.0), -1.0, 0.0), ((0.46, 0.0, 0.0), 1.0, 0.0)]
    c = run(world, cycles)
    assert [e.kind for e in c.counted] == ["polygon", "polygon"]  # two contacts, not eight
    assert c.contact_s == pytest.approx(5 * 0.1 + 2 * 0.025)  # 5 cycles against it, a piece on each side
    # the static disc, the followed person and a map wall
    world = sim.World(discs=[sim.Disc(0.5, 0.0, 0.2)], person=FAR)
    assert [e.kind for e in run(world, [((0.0, 0.0, 0.0), 1.0, 0.0)]).counted] == ["disc"]
    world = sim.World(person=sim.Person(kind="static", x=0.62, y=0.0))
    c = Contacts(world, R, DT)
    c.step(0.0, (0.0, 0.0, 0.0), 1.0, 0.0, (0.62, 0.0), (0.62, 0.0))
    assert [(e.kind, e.person, e.at_fault) for e in c.counted] == [("person", True, True)]
    walls = np.zeros((20, 20), dtype=bool)
    walls[:, 12] = True  # a wall at x = 0.60-0.65 m (cells of 0.05 m, the map's lower-left corner at 0, 0)
    world = sim.World(person=FAR, map=sim.world.MapWorld(walls, 0.05, (0.0, 0.0, 0.0)))
    c = run(world, [((0.25, 0.5, 0.0), 1.5, 0.0)])  # to x = 0.4 m: 0.2 m from the wall
    assert [e.kind for e in c.counted] == ["map"]


def test_a_body_that_has_just_appeared_is_counted_apart():
    late = sim.Disc(0.0, 0.0, 0.3, track=np.array([[0.0, 0.2, 0.0], [10.0, 0.2, 0.0]]), appear=1.0)
    world = sim.World(discs=[late], person=FAR)
    c = run(world, [((0.0, 0.0, 0.0), 0.0, 0.0)] * 20)
    assert len(c.events) == 1 and c.events[0].appeared and c.events[0].t == pytest.approx(1.0)
    assert c.counted == []
    # one that walks into the robot a while after entering counts
    walker = sim.Disc(0.0, 0.0, 0.3, track=np.array([[0.0, -3.0, 0.0], [10.0, 7.0, 0.0]]), appear=0.0)
    c = run(sim.World(discs=[walker], person=FAR), [((0.0, 0.0, 0.0), 0.0, 0.0)] * 30)
    assert len(c.counted) == 1 and c.counted[0].t > APPEARED and not c.counted[0].at_fault
    assert c.min_gap_people < 0


def test_metrics_count_every_contact_and_success_needs_none():
    # the robot starts 1.2 m behind a standing person; a pedestrian walks straight through it
    spec = {"duration": 4.0, "robot": {"x": 0.0, "y": 0.0, "theta": 0.0},
            "person": {"kind": "static", "x": 1.2, "y": 0.0},
            "obstacles": [{"type": "disc", "r": 0.3, "track": [[0.0, 0.0, -4.0], [4.0, 0.0, 4.0]]}]}
    run = sim.simulate(spec, "atstar", seed=0)
    m = run.metrics
    assert m["collisions"] == 1 == m["collisions_people"] and m["collisions_appeared"] == 0
    assert m["contact_s"] > 0.2 and m["min_gap_people_m"] < 0 and m["emergency_stops"] == 0
    assert m["success"] is False  # the person is within reach, but a contact fails the run
    assert run.contacts[0].kind == "disc" and math.isfinite(run.contacts[0].t)


# -- a polygon footprint: the robot's body is that shape, turning with it -----------------------------

BOX = Footprint([[-0.3, -0.2], [0.5, -0.2], [0.5, 0.2], [-0.3, 0.2]])  # 0.8 x 0.4 m, reaching 0.5 m ahead


def run_box(world, cycles, person=(50.0, 50.0), footprint=BOX):
    c = Contacts(world, R, DT, footprint)
    for k, (pose, v, w) in enumerate(cycles):
        c.step(k * DT, pose, v, w, person, person)
        world.t += DT
    return c


def test_a_polygon_footprint_touches_what_its_disc_would_not():
    # a post 0.4 m ahead: clear of the 0.25 m disc, inside the box's nose
    post = sim.Polygon.box(0.42, 0.0, 0.02, 0.02)
    world = sim.World(polygons=[post], person=FAR)
    assert [e.kind for e in run(world, [((0.0, 0.0, 0.0), 0.0, 0.0)]).counted] == []
    world = sim.World(polygons=[post], person=FAR)
    assert [e.kind for e in run_box(world, [((0.0, 0.0, 0.0), 0.0, 0.0)]).counted] == ["polygon"]
    # and misses what the disc touches: 0.24 m to the left of the centre, beside its 0.2 m half-width?
    # no: a post 0.22 m to the left is clear of the box (half-width 0.2) but inside the disc
    side = sim.Polygon.box(0.0, 0.235, 0.02, 0.02)
    assert [e.kind for e in run(sim.World(polygons=[side], person=FAR), [((0.0, 0.0, 0.0), 0.0, 0.0)]).counted] == \
        ["polygon"]
    assert run_box(sim.World(polygons=[side], person=FAR), [((0.0, 0.0, 0.0), 0.0, 0.0)]).counted == []


def test_a_turning_box_sweeps_its_corners_into_a_disc():
    # a disc 0.55 m to the left: clear of the box facing +x (its corners at 0.54 m from the centre, 0.2 m
    # to the side), struck by the nose when the robot turns in place by 90 degrees within a cycle
    disc = sim.Disc(0.0, 0.55, 0.05)
    world = sim.World(discs=[disc], person=FAR)
    c = run_box(world, [((0.0, 0.0, 0.0), 0.0, 0.0)])
    assert c.counted == []
    world = sim.World(discs=[disc], person=FAR)
    c = run_box(world, [((0.0, 0.0, 0.0), 0.0, math.pi / 2 / DT)])
    assert [(e.kind, e.at_fault) for e in c.counted] == [("disc", True)]
    assert 0 < c.counted[0].t < DT


def test_a_box_robot_driving_into_the_person_and_a_wall():
    world = sim.World(person=sim.Person(kind="static", x=1.2, y=0.0))
    c = Contacts(world, R, DT, BOX)
    # the nose reaches 0.5 + 0.45 = 0.95 m at the cycle's end, into the person's body (from 0.9 m)
    c.step(0.0, (0.0, 0.0, 0.0), 4.5, 0.0, (1.2, 0.0), (1.2, 0.0))
    assert [(e.kind, e.person) for e in c.counted] == [("person", True)]
    walls = np.zeros((20, 20), dtype=bool)
    walls[:, 12] = True  # x = 0.60-0.65 m
    world = sim.World(person=FAR, map=sim.world.MapWorld(walls, 0.05, (0.0, 0.0, 0.0)))
    assert run_box(world, [((0.0, 0.5, 0.0), 0.9, 0.0)]).counted == []  # the nose 0.5 -> 0.59 m
    world = sim.World(person=FAR, map=sim.world.MapWorld(walls, 0.05, (0.0, 0.0, 0.0)))
    assert [e.kind for e in run_box(world, [((0.0, 0.5, 0.0), 1.2, 0.0)]).counted] == ["map"]  # -> 0.62 m


def test_the_simulator_counts_the_footprints_contacts_and_logs_its_gaps():
    spec = {"duration": 3.0, "robot": {"x": 0.0, "y": 0.0, "theta": 0.0},
            "person": {"kind": "static", "x": 3.0, "y": 0.0},
            "obstacles": [{"type": "box", "x": 0.0, "y": 0.45, "width": 0.3, "height": 0.1, "low": True}],
            "follower": {"footprint": [[-0.3, -0.2], [0.5, -0.2], [0.5, 0.2], [-0.3, 0.2]]}, "detector": "ideal"}
    run = sim.simulate(spec, "atstar", seed=0)
    # the box's face at y = 0.40: 0.20 m from the footprint's side (0.15 m beyond the disc's 0.25 m)
    assert run.log["clearance"][0] == pytest.approx(0.2, abs=1e-9)
    spec["follower"] = {"footprint": 0.3}
    assert sim.simulate(spec, "atstar", seed=0).log["clearance"][0] == pytest.approx(0.1, abs=1e-9)
