"""The scan's edge values (ROS REP-117 as real drivers give them) and the robot's footprint: what
counts as a reading, what is the robot itself, and what is a sensor fault."""

from __future__ import annotations

import math

import numpy as np
import pytest

from atstar.follow import Follower, FollowerConfig, Footprint, Scan, read_scans
from atstar.sim import check_scenario, scenario
from atstar.sim.schema import ScenarioError
from atstar.sim.world import polygon_distance

N = 361


def scan(ranges, range_min=0.05):
    return Scan(np.asarray(ranges, dtype=float), -math.pi / 2, math.radians(0.5), range_min, 8.0)


def free():
    return scan(np.full(N, np.inf))


def test_an_all_nan_scan_is_a_sensor_fault_not_free_space():
    f = Follower("atstar")
    assert f.step(free(), 0.0, (3.0, 0.0)).state == "following"
    close = np.full(N, np.inf)
    close[180] = -np.inf
    held = f.step(scan(close), 0.0, (3.0, 0.0))  # too close: an obstacle at range_min holds the robot
    assert held.state == "waiting" and held.v == 0.0
    fault = f.step(scan(np.full(N, np.nan)), 0.0, (3.0, 0.0))
    assert (fault.state, fault.v, fault.omega, fault.plan, fault.goal) == ("sensor_fault", 0.0, 0.0, None, None)
    assert fault.target is not None  # the detector still saw the person: the tracker kept them
    assert not fault.window.any()
    # a driver's error codes and out-of-limit values only: no reading either
    assert f.step(scan([0.0] * 100 + [np.nan] * 100 + [0.01] * 100 + [9.5] * 61), 0.0, (3.0, 0.0)).state == \
        "sensor_fault"
    again = f.step(free(), 0.0, (3.0, 0.0))  # the laser is back: follow again, from standstill
    assert again.state == "following" and 0.0 < again.v <= FollowerConfig().accel_max * 0.1 + 1e-9


def test_an_all_inf_scan_is_valid_nothing_within_range():
    f = Follower("atstar")
    for _ in range(5):
        cmd = f.step(free(), 0.0, (3.0, 0.0))
        assert cmd.state == "following" and cmd.v > 0
    # one +inf beam among NaNs still says the laser sees: nothing along that beam
    mixed = np.full(N, np.nan)
    mixed[10] = np.inf
    assert f.step(scan(mixed), 0.0, (3.0, 0.0)).state == "following"


def test_zero_is_no_reading_below_range_min_and_contact_without_one():
    # Hokuyo drivers write 0.0 for a failed beam, below their range_min: no reading
    r = np.full(N, np.inf)
    r[170:190] = 0.0
    reading = read_scans([scan(r, range_min=0.02)], ((0.0, 0.0, 0.0),))
    assert len(reading.points) == 0 and not reading.blind
    assert Follower("atstar").step(scan(r, range_min=0.02), 0.0, (3.0, 0.0)).state == "following"
    # a scan that says range_min = 0 (the simulator's, with its laser inside a body) makes it a return at
    # the laser: contact, the safe reading
    reading = read_scans([scan(r, range_min=0.0)], ((0.0, 0.0, 0.0),))
    assert len(reading.points) == 20 and np.abs(reading.points).max() == 0.0
    held = Follower("atstar").step(scan(r, range_min=0.0), 0.0, (3.0, 0.0))
    assert held.state == "waiting" and held.v == 0.0


def test_a_laser_seeing_only_the_robot_itself_is_blind():
    cfg = FollowerConfig(footprint=0.3)
    r = np.full(N, np.nan)
    r[:50] = 0.2  # inside the footprint
    r[50] = -np.inf  # too close: at range_min, inside too
    cmd = Follower("atstar", cfg).step(scan(r), 0.0, (3.0, 0.0))
    assert cmd.state == "sensor_fault" and cmd.self_returns == 51


def test_one_blind_laser_of_two_stops_the_robot():
    cfg = FollowerConfig(lasers=((0.2, 0.0, 0.0), (-0.2, 0.0, math.pi)))
    f = Follower("atstar", cfg)
    assert f.step([free(), free()], 0.0, (3.0, 0.0)).state == "following"
    assert f.step([free(), scan(np.full(N, np.nan))], 0.0, (3.0, 0.0)).state == "sensor_fault"


def test_the_footprint_drops_the_robots_own_returns_and_counts_them():
    # a laser at the front of a 1.0 x 0.6 m base sees the base's corners behind it, and a wall 2 m ahead
    base = [[-0.5, -0.3], [0.5, -0.3], [0.5, 0.3], [-0.5, 0.3]]
    mount = (0.45, 0.0, 0.0)
    r = np.full(N, np.inf)
    r[:6] = 0.28  # beams -90..-87.5 deg: 0.28 m to the right, inside the base
    r[-6:] = 0.28
    r[175:186] = 2.0
    bare = Follower("atstar", FollowerConfig(laser_pose=mount)).step(scan(r), 0.0, (1.8, 0.0))
    cmd = Follower("atstar", FollowerConfig(laser_pose=mount, footprint=base)).step(scan(r), 0.0, (1.8, 0.0))
    assert bare.self_returns == 0 and cmd.self_returns == 12
    # the base's returns were obstacles beside the robot without the footprint, and are gone with it
    assert bare.window.sum() < cmd.window.sum()


def test_footprint_distances_equal_an_independent_polygon_distance():
    rng = np.random.default_rng(5)
    # concave, the base origin inside
    poly = np.array([[0.0, 0.0], [1.2, 0.1], [1.0, 0.8], [0.5, 0.4], [0.1, 1.0]]) - [0.5, 0.2]
    pts = rng.uniform(-1.0, 1.0, size=(500, 2))
    fp = Footprint(poly)
    np.testing.assert_allclose(fp.distance(pts), polygon_distance(poly, pts), atol=1e-12)
    assert (fp.inside(pts) == (polygon_distance(poly, pts) < 0)).all()
    disc = Footprint(0.25)
    np.testing.assert_allclose(disc.distance(pts), np.hypot(*pts.T) - 0.25, atol=1e-15)
    assert disc.radius == 0.25 and disc.polygon is None and fp.radius is None and fp.reach == pytest.approx(
        math.hypot(-0.4, 0.8)) == pytest.approx(np.hypot(*poly.T).max())
    world = fp.posed((1.0, 2.0, math.pi / 2))
    np.testing.assert_allclose(world[1], [1.1, 2.7], atol=1e-12)
    assert Footprint.of(None) is None and Footprint.of(fp) is fp and Footprint.of(0.3) == Footprint(0.3)


@pytest.mark.parametrize("bad, message", [
    (0.0, "a radius must be a finite number of metres > 0"),
    (math.nan, "a radius must be a finite number of metres > 0"),
    ([[0, 0], [1, 0]], "at least 3 vertices"),
    ([[0, 0], [1, 0], [2, 0]], "its area is zero"),
    ([[0, 0], [1, 0], [0, 1]], "the base origin (0, 0) must lie inside"),
    ([[1, -1], [2, -1], [2, 1], [1, 1]], "the base origin (0, 0) must lie inside"),
    ([[0, 0], [2, 2], [2, 0], [0, 1]], "must be simple"),
    ([[0, 0], [1, np.inf], [1, 1]], "vertex 1 is not finite"),
    ([1, 2, 3], "a polygon is a list of [x, y] vertices"),
])
def test_bad_footprints_name_what_is_wrong(bad, message):
    with pytest.raises(ValueError, match="footprint") as err:
        FollowerConfig(footprint=bad)
    assert message in str(err.value)
    with pytest.raises(TypeError, match="footprint"):
        Footprint("round")


def test_the_scenario_key_takes_a_radius_or_a_polygon():
    spec = scenario("static")
    spec["follower"] = {"footprint": [[-0.3, -0.3], [0.3, -0.3], [0.3, 0.3], [-0.3, 0.3]]}
    check_scenario(spec)
    spec["follower"] = {"footprint": 0.3}
    check_scenario(spec)
    for bad in (-0.1, [[0, 0]], "disc"):
        spec["follower"] = {"footprint": bad}
        with pytest.raises(ScenarioError, match="follower.footprint: expected a radius > 0"):
            check_scenario(spec)
    spec["follower"] = {"footprint": [[0, 0], [2, 2], [2, 0], [0, 1]]}
    with pytest.raises(ScenarioError, match="footprint.*must be simple"):
        check_scenario(spec)
