"""People as a knee-height laser sees them (issue 24): two legs with a gait; their bodies stay for the
camera and the contacts."""

from __future__ import annotations

import math

import numpy as np
import pytest

import atstar.sim as sim
from atstar.follow import cluster_points, scan_points
from atstar.sim.people import PeopleModel
from atstar.sim.schema import ScenarioError

MODEL = PeopleModel()


def walker_world(vy=1.2, x=3.0, model=None):
    spec = {"duration": 10.0, "robot": {"x": 0.0, "y": 0.0, "theta": 0.0},
            "person": {"kind": "line", "x": x, "y": -2.0, "velocity": [0.0, vy]}}
    if model is not None:
        spec["people"] = model
    world = sim.build_world(spec)
    if world.gait is not None:
        world.gait.reset(np.random.default_rng(3), world)
    return world


def test_legs_are_apart_mid_stride_as_leg_tracker_sees_them_and_together_standing():
    # about 0.3-0.5 m apart at mid-stride for everyday walking speeds (centre to centre, at knee height;
    # leg_tracker pairs legs up to 0.8 m apart): 0.30 m at 0.8 m/s, 0.33 m at 1.1, 0.37 m at 1.4
    for v, want in ((0.8, 0.297), (1.1, 0.333), (1.4, 0.367)):
        apart = math.hypot(float(MODEL.separation(v)), MODEL.leg_spacing)
        assert apart == pytest.approx(want, abs=5e-4) and 0.29 < apart < 0.5
    assert float(MODEL.separation(0.0)) == 0.0
    # stride lengths of walking adults (Alexander's relation): 1.1-1.4 m at 1.0-1.5 m/s
    assert 1.0 < float(MODEL.stride(1.0)) < float(MODEL.stride(1.5)) < 1.45
    world = walker_world()
    gap, ahead = [], []
    for _ in range(40):
        world.step(0.1)
        legs, present = world.gait.legs(world)
        left, right = legs[0]
        centre = np.array([world.person.x, world.person.y])
        assert np.allclose((left + right) / 2, centre)  # the legs straddle the body's centre
        gap.append(float(np.hypot(*(left - right))))
        ahead.append(float(left[1] - right[1]))  # along the walking direction (+y)
        assert abs(left[0] - right[0]) == pytest.approx(MODEL.leg_spacing)  # side by side across it
    # they swing through a full stride: each ahead in turn, at most the step apart
    assert max(ahead) > 0.9 * float(MODEL.separation(1.2)) and min(ahead) < -0.9 * float(MODEL.separation(1.2))
    assert max(abs(a) for a in ahead) <= float(MODEL.separation(1.2)) + 1e-9
    # one stride a stride length: 4 s at 1.2 m/s is 4.8 m, four strides (and each leg ahead 4 times)
    crossings = sum(1 for a, b in zip(ahead, ahead[1:]) if a < 0 <= b)
    assert abs(crossings - 4.8 / float(MODEL.stride(1.2))) <= 1.0
    # standing, the legs stand together, side by side
    still = walker_world(vy=0.0)
    still.step(0.1)
    legs, _ = still.gait.legs(still)
    assert float(np.hypot(*(legs[0, 0] - legs[0, 1]))) == pytest.approx(MODEL.leg_spacing)


def test_the_laser_sees_two_legs_where_the_disc_model_sees_one_body():
    laser = sim.Laser(noise=0.0)
    rng = np.random.default_rng(0)
    # mid-stride: step until the legs are far apart fore and aft, the walker crossing in front
    world = walker_world()
    for _ in range(100):
        world.step(0.05)
        legs, _ = world.gait.legs(world)
        if abs(legs[0, 0, 1] - legs[0, 1, 1]) > 0.9 * float(MODEL.separation(1.2)):
            break
    pts, _ = scan_points(sim_scan(laser, world, rng))
    c = cluster_points(pts, 0.15, 0.07)
    assert len(c.start) == 2
    assert (c.width <= 2 * MODEL.leg_radius + 0.02).all()  # leg-sized: a leg's visible chord
    disc = walker_world(model={"model": "disc"})
    disc.person.x, disc.person.y = world.person.x, world.person.y
    pts, _ = scan_points(sim_scan(laser, disc, rng))
    c = cluster_points(pts, 0.15, 0.3)
    assert len(c.start) == 1 and 0.45 < c.width[0] <= 0.6  # the 0.3 m body


def sim_scan(laser, world, rng):
    from atstar.follow import Scan

    angle_min, inc = laser.beam_geometry
    return Scan(laser.scan(world, (0.0, 0.0, 0.0), rng), angle_min, inc, 0.0, laser.max_range)


def test_the_camera_and_the_contacts_still_see_bodies():
    spec = sim.scenario("moving")
    legs = sim.simulate(spec, "atstar", seed=2, record_inputs=True)
    spec["people"] = {"model": "disc"}
    disc = sim.simulate(spec, "atstar", seed=2, record_inputs=True)
    # the detector sees the person's body either way: the first frame (before the runs part) is the same
    assert legs.inputs[1]["detections"] == disc.inputs[1]["detections"]
    assert legs.inputs[0]["scan"].ranges.tolist() != disc.inputs[0]["scan"].ranges.tolist()
    # a disc that is a person walks on legs for the laser; one said not to be keeps its body
    spec = {"duration": 1.0, "person": {"kind": "static", "x": 5.0, "y": 3.0},
            "obstacles": [{"type": "disc", "x": 2.0, "y": 0.0, "r": 0.3, "vx": 0.0, "vy": 0.5},
                          {"type": "disc", "x": 2.0, "y": 0.0, "r": 0.3, "vx": 0.0, "vy": 0.5, "person": False},
                          {"type": "disc", "x": 4.0, "y": -2.0, "r": 0.3, "person": True}]}
    world = sim.build_world(spec)
    assert [d.is_person for d in world.discs] == [True, False, True]
    circles = world.laser_circles()
    assert len(circles) == 1 + 2 * 3  # the cart's body, two legs each for two discs and the person
    assert circles[0].tolist() == [2.0, 0.0, 0.3]
    assert (circles[1:, 2] == MODEL.leg_radius).all()


def test_legs_are_seeded():
    spec = sim.scenario("crossing")
    a = sim.simulate(spec, "atstar", seed=4, record_inputs=True)
    b = sim.simulate(spec, "atstar", seed=4, record_inputs=True)
    assert [i["scan"].ranges.tolist() for i in a.inputs] == [i["scan"].ranges.tolist() for i in b.inputs]
    spec["laser"] = {"noise": 0.0}  # no range noise: the first scans differ by the legs' phases alone
    first = [sim.simulate(spec, "atstar", seed=s, record_inputs=True).inputs[0]["scan"].ranges for s in (4, 5)]
    assert not np.array_equal(first[0], first[1])


@pytest.mark.parametrize("section, message", [
    ({"model": "stilts"}, "people.model: expected one of legs, disc"),
    ({"leg_radius": 0.0}, "people.leg_radius: expected a number > 0"),
    ({"scan_height": 1.0}, "people: scan_height: expected a height in [0, hip_height 0.9)"),
    ({"knees": 2}, "people.knees: unknown key"),
])
def test_people_keys_are_checked(section, message):
    spec = sim.scenario("static")
    spec["people"] = section
    with pytest.raises(ScenarioError, match=message.replace("[", r"\[").replace("(", r"\(").replace(")", r"\)")):
        sim.check_scenario(spec)
