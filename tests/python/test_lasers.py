"""Lasers as mounted: the simulator casts each laser from its mount, the follower
takes one scan per mount (front + rear, or a 360 degree scanner)."""

from __future__ import annotations

import math

import numpy as np
import pytest

import atstar.sim as sim
from atstar.follow import Follower, FollowerConfig, Perception, Scan, scans_points
from atstar.sim.runner import _Sensors
from atstar.sim.scenarios import random_scenario
from atstar.sim.sensors import REAR_MOUNT

#: The first release's sensors (the oracle camera, people as body discs for the laser), for the test written
#: for them; it runs again with the sensors as they are (the default).
FIRST_RELEASE = {"detector": "ideal", "people": {"model": "disc"}}


def independent_cast(origin, angles, boxes, discs, max_range):
    """Ray casting written out here (not atstar's): the nearest hit of each ray on the boxes'
    edges and the discs' circles, inf beyond max_range."""
    ox, oy = origin
    out = np.full(len(angles), np.inf)
    for i, a in enumerate(angles):
        dx, dy = math.cos(a), math.sin(a)
        best = math.inf
        for poly in boxes:
            for (x0, y0), (x1, y1) in zip(poly, np.roll(poly, -1, axis=0)):
                ex, ey = x1 - x0, y1 - y0
                den = dx * ey - dy * ex
                if abs(den) < 1e-15:
                    continue
                t = ((x0 - ox) * ey - (y0 - oy) * ex) / den
                u = ((x0 - ox) * dy - (y0 - oy) * dx) / den
                if t >= 0 and 0 <= u <= 1:
                    best = min(best, t)
        for cx, cy, r in discs:
            fx, fy = ox - cx, oy - cy
            b = fx * dx + fy * dy
            disc = b * b - (fx * fx + fy * fy - r * r)
            if disc >= 0:
                for t in (-b - math.sqrt(disc), -b + math.sqrt(disc)):
                    if t >= 0:
                        best = min(best, t)
                        break
        out[i] = best if best <= max_range else math.inf
    return out


@pytest.mark.parametrize("mount", [(0.3, 0.0, 0.0), (0.25, -0.1, 0.2), REAR_MOUNT])
def test_a_mounted_laser_casts_from_its_mount(mount):
    boxes = [sim.Polygon.box(3.0, 0.5, 1.0, 2.0, 0.3), sim.Polygon.box(-2.5, -1.0, 0.8, 0.8)]
    discs = [(1.0, 2.0, 0.5), (0.5, -1.5, 0.3)]
    world = sim.World(polygons=boxes, discs=[sim.Disc(x, y, r) for x, y, r in discs],
                      person=sim.Person(x=-1.0, y=2.5))
    laser = sim.Laser(noise=0.0)
    pose = (0.4, -0.2, 0.7)
    got = laser.scan(world, pose, np.random.default_rng(0), mount)
    c, s = math.cos(pose[2]), math.sin(pose[2])
    origin = (pose[0] + c * mount[0] - s * mount[1], pose[1] + s * mount[0] + c * mount[1])
    want = independent_cast(origin, laser.angles + pose[2] + mount[2], [b.points for b in boxes],
                            discs + [(-1.0, 2.5, 0.3)], laser.max_range)
    assert np.isfinite(want).sum() > 60
    np.testing.assert_allclose(got, want, rtol=0, atol=1e-9)
    # and not from the robot's centre, as the simulator once did
    centred = laser.scan(world, pose, np.random.default_rng(0))
    assert np.abs(centred[np.isfinite(centred) & np.isfinite(got)] - got[np.isfinite(centred) & np.isfinite(got)]
                  ).max() > 0.1


def test_a_360_degree_laser_sees_all_round_without_a_repeated_beam():
    laser = sim.Laser(fov_deg=360, resolution_deg=1.0, noise=0.0)
    a = laser.angles
    assert len(a) == 360 and a[0] == pytest.approx(-math.pi) and a[-1] == pytest.approx(math.pi - math.radians(1))
    angle_min, increment = laser.beam_geometry
    np.testing.assert_allclose(angle_min + increment * np.arange(360), a, atol=1e-12)
    world = sim.World(polygons=[sim.Polygon.box(-2.0, 0.0, 0.4, 2.0)], person=sim.Person(x=9.0, y=9.0))
    r = laser.scan(world, (0.0, 0.0, 0.0), np.random.default_rng(0))
    assert r[0] == pytest.approx(1.8)  # straight behind
    with pytest.raises(ValueError, match="fov_deg"):
        sim.Laser(fov_deg=400)


def test_follower_config_lasers():
    two = FollowerConfig(lasers=[[0.2, 0.0, 0.0], (-0.2, 0.0, math.pi)])
    assert two.mounts == ((0.2, 0.0, 0.0), (-0.2, 0.0, math.pi)) and two.laser_pose == (0.2, 0.0, 0.0)
    assert FollowerConfig(laser_pose=(0.1, 0.0, 0.0)).mounts == ((0.1, 0.0, 0.0),)
    assert FollowerConfig(laser_pose=(0.2, 0.0, 0.0), lasers=[(0.2, 0.0, 0.0)]).mounts == ((0.2, 0.0, 0.0),)
    with pytest.raises(ValueError, match="laser_pose.*lasers"):
        FollowerConfig(laser_pose=(0.1, 0.0, 0.0), lasers=[(0.2, 0.0, 0.0)])
    with pytest.raises(ValueError, match=r"lasers\[1\]"):
        FollowerConfig(lasers=[(0.0, 0.0, 0.0), (0.0, 1.0)])
    with pytest.raises(ValueError, match=r"lasers\[0\]"):
        FollowerConfig(lasers=[(0.0, math.nan, 0.0)])
    with pytest.raises(ValueError, match="lasers"):
        FollowerConfig(lasers=3)  # type: ignore[arg-type]


def _scan(ranges, fov=math.pi):
    n = len(ranges)
    return Scan(np.asarray(ranges, dtype=float), -fov / 2, fov / (n - 1), 0.05, 8.0)


def test_follower_takes_one_scan_per_mount():
    cfg = FollowerConfig(lasers=[(0.0, 0.0, 0.0), (-0.2, 0.0, math.pi)])
    f = Follower("atstar", cfg)
    free = _scan(np.full(181, np.inf))
    rear_wall = _scan(np.full(181, 0.6))  # the rear laser sees a wall 0.6 m behind it
    cmd = f.step([free, rear_wall], 0.0, (2.0, 0.0))
    assert cmd.state == "following"
    with pytest.raises(ValueError, match="scan: expected.*one per laser mount|one scan per laser mount"):
        f.step(free, 0.0, (2.0, 0.0))
    with pytest.raises(ValueError, match="scan: expected.*one per laser mount|one scan per laser mount"):
        f.step([free], 0.0, (2.0, 0.0))
    with pytest.raises(ValueError, match="scan: expected.*one per laser mount|one scan per laser mount"):
        Follower("atstar").step([free, free], 0.0, (2.0, 0.0))
    points, segments = scans_points([free, rear_wall], cfg.mounts)
    assert len(points) == 181 and segments.tolist() == [[0.0, -0.2, 0.0]]  # only the rear laser has points
    # a half circle of 0.6 m round the rear laser, 0.2 m behind the centre, looking back
    assert points[:, 0].max() < -0.2 + 1e-9 and points[:, 0].min() == pytest.approx(-0.8)
    assert np.allclose(np.hypot(points[:, 0] + 0.2, points[:, 1]), 0.6)


def test_what_a_rear_laser_sees_is_not_memory():
    """A box the robot has passed stays in the window's memory with a front laser only; a rear
    laser that sees the place free replaces the memory."""
    front = FollowerConfig(memory=1.0)
    both = FollowerConfig(memory=1.0, lasers=[(0.0, 0.0, 0.0), (0.0, 0.0, math.pi)])
    box_left = _scan(np.where(np.abs(np.linspace(-90, 90, 181) - 88) < 3, 0.5, np.inf))
    nothing = _scan(np.full(181, np.inf))
    for cfg, scans_now, remembered in ((front, [nothing], True), (both, [nothing, nothing], False)):
        p = Perception(cfg)
        first = [box_left] + ([nothing] if len(cfg.mounts) == 2 else [])
        pts, _ = scans_points(first, cfg.mounts)
        p.build(first, pts, None)
        p.carry(0.3, 0.0, 0.0, 0.1)  # drove on: the box is beside and behind now
        pts, _ = scans_points(scans_now, cfg.mounts)
        view = p.build(scans_now, pts, None)
        assert (len(view.points) > 0) == remembered


def test_simulator_rear_laser_and_scenario_keys():
    spec = {"name": "rear", "duration": 1.0, "robot": {"x": 0.0, "y": 0.0, "theta": 0.0},
            "person": {"kind": "static", "x": 3.0, "y": 0.0},
            "obstacles": [{"type": "box", "x": -1.5, "y": 0.0, "width": 0.4, "height": 2.0}],
            "rear_laser": {"fov_deg": 180, "noise": 0.0}}
    cfg = sim.scenario_config(spec)
    assert cfg.follower.mounts == ((0.0, 0.0, 0.0), REAR_MOUNT) and len(cfg.lasers) == 2
    sensors = _Sensors(cfg, 0, 0.0)
    scans = sensors.scan(sim.build_world(spec), (0.0, 0.0, 0.0))
    assert isinstance(scans, list) and len(scans) == 2
    rear = scans[1]
    ahead = np.argmin(np.abs(rear.angles))  # the rear laser's own straight ahead is the robot's behind
    assert rear.ranges[ahead] == pytest.approx(1.3 - 0.2)  # the box's face at x = -1.3, the laser at -0.2
    result = sim.simulate(spec, "atstar", seed=0)
    assert result.metrics["cycles"] == 10
    # a follower whose mounts do not match the simulated lasers is refused, naming the key
    bad = dict(spec, follower={"lasers": [[0, 0, 0], [0, 0, 3.1], [0, 0, 1.5]]})
    with pytest.raises(ValueError, match="follower"):
        sim.scenario_config(bad)
    with pytest.raises(ValueError, match="rear_laser"):
        sim.check_scenario(dict(spec, rear_laser={"fov": 90}), "rear.yaml")


def test_walking_with_an_offset_yawed_laser_touches_nothing():
    """The simulator and the follower agree on the mount: walking scenes with the laser 0.3 m
    ahead and yawed 0.2 rad run without contact (when the simulator cast from the centre,
    11 of 30 runs with a 0.3 m offset collided)."""
    for m in offset_laser_runs(FIRST_RELEASE):
        assert m["collisions"] == 0, m
        assert m["min_clearance_m"] > 0.1


def offset_laser_runs(sensors):
    cfg = sim.SimConfig(follower=FollowerConfig(laser_pose=(0.3, 0.0, 0.2)))
    return [sim.simulate({**random_scenario(i), **sensors}, "atstar", seed=i, config=cfg).metrics for i in range(12)]


def test_walking_with_an_offset_yawed_laser_and_the_sensors_as_they_are():
    assert all(m["collisions"] == 0 for m in offset_laser_runs({}))
