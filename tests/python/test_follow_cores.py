"""The following stack's C++ cores seen from Python (ALGORITHM.md §11): a scan's
points and the clusters equal the former numpy code, the perception's window
equals rasterize() of what it remembered, and bad input names the argument."""

from __future__ import annotations

import math

import numpy as np
import pytest

import atstar.sim as sim
from atstar.follow import Follower, FollowerConfig, Perception, Scan, Tracker, cluster_points, rasterize, scan_points

CFG = FollowerConfig()


def numpy_scan_points(scan, laser_pose=(0.0, 0.0, 0.0)):
    """REP-117 in numpy, as atstar computed it before the C++ core."""
    r = scan.ranges
    with np.errstate(invalid="ignore"):
        valid = np.isfinite(r) & (r >= scan.range_min) & (r <= scan.range_max)
    beams = np.nonzero(valid | np.isneginf(r))[0]
    dist = np.where(np.isneginf(r)[beams], scan.range_min, r[beams])
    a = scan.angle_min + scan.angle_increment * beams + laser_pose[2]
    return np.stack([laser_pose[0] + dist * np.cos(a), laser_pose[1] + dist * np.sin(a)], axis=1), beams


def numpy_overlaps(points, start, stop, other, gap):
    out = np.zeros(len(start), dtype=bool)
    if other is None or len(other) == 0:
        return out
    for i, (a, b) in enumerate(zip(start, stop)):
        pts = points[a:b]
        d = np.hypot(pts[:, None, 0] - other[None, :, 0], pts[:, None, 1] - other[None, :, 1]).min(axis=1)
        out[i] = np.mean(d <= gap) >= 0.5
    return out


def numpy_clusters(points, gap, body_radius, origin, old, previous):
    """cluster_points as atstar computed it in numpy before the C++ core."""
    n = len(points)
    step = np.hypot(*np.diff(points, axis=0).T)
    breaks = np.nonzero(step > gap)[0] + 1
    start, stop = np.concatenate([[0], breaks]).astype(np.intp), np.concatenate([breaks, [n]]).astype(np.intp)
    centroid = np.stack([np.add.reduceat(points[:, 0], start), np.add.reduceat(points[:, 1], start)], axis=1)
    centroid /= (stop - start).astype(float)[:, None]
    ray = centroid - origin
    dist = np.maximum(np.hypot(ray[:, 0], ray[:, 1]), 1e-9)
    centre = centroid + ray / dist[:, None] * (2.0 / math.pi * body_radius)
    width = np.hypot(*(points[stop - 1] - points[start]).T)
    bearing = np.array([math.atan2(y, x) for x, y in points])
    span = np.stack([np.minimum.reduceat(bearing, start), np.maximum.reduceat(bearing, start)], axis=1)
    rng = np.hypot(points[:, 0] - origin[0], points[:, 1] - origin[1])
    before = np.where(start > 0, rng[np.maximum(start - 1, 0)], np.inf) > rng[start]
    after = np.where(stop < n, rng[np.minimum(stop, n - 1)], np.inf) > rng[stop - 1]
    return (start, stop, centre, width, span, numpy_overlaps(points, start, stop, old, gap), before & after,
            numpy_overlaps(points, start, stop, previous, gap))


def recorded_scans(name="moving", seed=1):
    run = sim.simulate(name, "atstar", seed=seed, record_inputs=True)
    return [i["scan"] for i in run.inputs]


def test_scan_points_equal_numpy_on_recorded_scans():
    scans = recorded_scans("cluttered", 2)
    for k, scan in enumerate(scans[::5]):
        ranges = scan.ranges.copy()
        ranges[k % 7::13] = -np.inf  # "too close" readings, as a real scanner reports them
        ranges[k % 5::17] = np.nan
        s = Scan(ranges, scan.angle_min, scan.angle_increment, 0.05, 7.5)
        for pose in [(0.0, 0.0, 0.0), (0.2, -0.1, 0.3)]:
            got, got_beams = scan_points(s, pose)
            want, want_beams = numpy_scan_points(s, pose)
            assert np.array_equal(got_beams, want_beams) and np.array_equal(got, want)


def test_clusters_equal_numpy_on_recorded_scans():
    """Clusters of recorded scans against the obstacle points of half a second earlier and the
    person's last points: every flag equal, the centres bit for bit (numpy's pairwise sums)."""
    scans = recorded_scans("cluttered", 2)
    rng = np.random.default_rng(0)
    statics = 0
    for k in range(5, len(scans), 7):
        pts, _ = scan_points(scans[k])
        old, _ = scan_points(scans[k - 5])
        old = old + rng.normal(0, 0.03, old.shape)  # the robot moved a little since
        previous = pts[len(pts) // 3: len(pts) // 3 + 15] + 0.05
        got = cluster_points(pts, 0.15, 0.3, (0.05, 0.0), old, previous)
        want = numpy_clusters(pts, 0.15, 0.3, np.array([0.05, 0.0]), old, previous)
        for field, w in zip(("start", "stop", "centre", "width", "span", "static", "foreground", "continues"), want):
            assert np.array_equal(getattr(got, field), w), (k, field)
        statics += got.static.sum()
    assert statics > 20


def test_clusters_of_nothing_and_bad_input():
    c = cluster_points(np.zeros((0, 2)), 0.15, 0.3)
    assert len(c.start) == 0 and c.centre.shape == (0, 2)
    one = cluster_points([[1.0, 0.0]], 0.15, 0.3, old=[[1.0, 0.1]])
    assert one.static.tolist() == [True] and one.width.tolist() == [0.0]
    with pytest.raises(ValueError, match="points: expected an array of shape"):
        cluster_points(np.zeros((3, 3)), 0.15, 0.3)
    with pytest.raises(ValueError, match="gap"):
        cluster_points(np.zeros((3, 2)), 0.0, 0.3)
    with pytest.raises(TypeError, match="old"):
        cluster_points(np.zeros((3, 2)), 0.15, 0.3, old="walls")


def test_perception_window_is_rasterize_of_its_points():
    """Over a recorded run the window equals rasterize() of the obstacle points it reports: this scan's
    points less the person's, then remembered points the laser cannot see."""
    run = sim.simulate("crossing", "atstar", seed=4, record_inputs=True)
    f = Follower("atstar")
    stage = f.perception
    build = stage.build
    remembered = cleared = 0

    def checked(scan, points, person):
        memory = stage.old_points(0.0)
        view = build(scan, points, person)
        free, nearest = rasterize(view.points, CFG)
        assert np.array_equal(view.free, free) and view.nearest == nearest
        own = (view.points[:, None, :] == points[None, :, :]).all(axis=2).any(axis=1)
        k = int(own.sum())
        assert own[:k].all() and not own[k:].any()  # the scan's points first, then remembered ones
        old = view.points[k:]
        assert ((old[:, None, :] == memory[None, :, :]).all(axis=2).any(axis=1)).all()
        assert (np.abs(np.arctan2(old[:, 1], old[:, 0])) > math.pi / 2 - 1e-9).all()  # out of view
        nonlocal remembered, cleared
        remembered += len(old)
        cleared += len(points) - k
        return view

    stage.build = checked  # type: ignore[method-assign]
    for i in run.inputs:
        f.step(i["scan"], i["heading"], i["target"], bearing=i["bearing"], odometry=i["odometry"], dt=i["dt"])
    assert remembered > 100 and cleared > 100  # both memory and the person's clearing were at work
    # the stage alone: a box left behind stays in the window while it is out of view
    p = Perception(CFG)
    ahead = Scan(np.full(361, np.inf), -math.pi / 2, math.radians(0.5), 0.0, 8.0)
    ahead.ranges[300:330] = 0.5
    first = p.build(ahead, scan_points(ahead)[0], None)
    p.carry(0.0, 0.0, math.radians(-60), 0.1)  # turned right: the box (60-75 degrees left) is now behind-left
    empty = Scan(np.full(361, np.inf), -math.pi / 2, math.radians(0.5), 0.0, 8.0)
    later = p.build(empty, scan_points(empty)[0], None)
    assert len(later.points) == len(first.points) and not later.free.all()
    assert len(p.old_points(0.1)) == 30 and len(p.old_points(0.2)) == 0


def test_tracker_state_and_bad_input():
    t = Tracker(CFG)
    assert not t.has_track and not t.ever_seen
    est = t.update(np.zeros((0, 2)), (0.0, 0.0, 0.0), 0.1, detection=(2.0, 0.5))
    assert est is not None and est.seen and est.xy == pytest.approx((2.0, 0.5)) and len(est.points) == 0
    assert t.has_track and t.ever_seen
    t.reset()
    assert not t.has_track and not t.ever_seen
    with pytest.raises(ValueError, match="points: expected an array of shape"):
        t.update(np.zeros((4, 3)), (0.0, 0.0, 0.0), 0.1)
    with pytest.raises(IndexError, match="outside the scan"):
        Perception(CFG).build(Scan([1.0, 1.0], 0.0, 0.1), np.array([[1.0, 0.0], [1.0, 0.1]]),
                              _estimate_with_points([5]))


def _estimate_with_points(indices):
    from atstar.follow import Estimate

    return Estimate((1.0, 0.0), (0.0, 0.0), True, 0.0, np.asarray(indices, dtype=np.intp))


def numpy_safety_people(f, estimate, people):
    """Follower._safety_people in numpy, as atstar computed it before _core.predict_bodies: the
    positions (n, K, 2) of the bodies the safety layer takes, None when there are none."""
    followed_seen = estimate is not None and estimate.seen
    others = np.zeros(0, dtype=np.intp)
    if f.config.track_people and len(people):
        others = np.flatnonzero((people.confirmed | (people.seen & ~people.still)) & ~people.followed)
    if not len(others):
        return None
    first = 1 if followed_seen else 0
    n = first + len(others)
    xy0, vel = np.empty((n, 2)), np.empty((n, 2))
    if followed_seen:
        xy0[0], vel[0] = estimate.xy, estimate.velocity
    people.xy.take(others, axis=0, out=xy0[first:])
    people.velocity.take(others, axis=0, out=vel[first:])
    vel[first:][~people.confirmed[others]] = 0.0
    xy = vel[:, None, :] * f._people_t[:, None]
    xy += xy0[:, None, :]
    return xy


def same_bodies(f, estimate, people):
    """The follower's prediction of ``people`` equals the numpy one bit for bit; how many bodies."""
    got = f._safety_people(estimate, people)
    want = numpy_safety_people(f, estimate, people)
    if want is None:  # the followed person alone, or no one
        seen = estimate is not None and estimate.seen
        assert len(got) == (1 if seen else 0)
        return 0
    assert got.xy.shape == want.shape and got.xy.tobytes() == want.tobytes()
    assert got.radius.shape == want.shape[:2] and got.followed.tolist() == [estimate is not None and estimate.seen] \
        + [False] * (len(want) - 1)
    return len(want)


def test_safety_people_equal_numpy_on_recorded_walkers_and_seeded_tracks():
    """The bodies the safety layer takes (Follower._safety_people, in C++ since predict_bodies) equal
    the former numpy code's bit for bit: on every step of a run with ten walkers crossing the view
    (benchmarks/people_step.py's scene) and on seeded sets of tracks with every mix of flags, signed
    zeros among their numbers, with and without the followed person seen."""
    walkers = [{"type": "disc", "r": 0.3, "person": True, "x": 1.5 + 0.45 * k, "y": (-1) ** k * 2.0, "vx": 0.0,
                "vy": (-1) ** (k + 1) * (0.6 + 0.07 * k)} for k in range(10)]
    scene = {"name": "walkers", "duration": 6.0, "person": {"kind": "line", "x": 2.0, "y": 0.0, "velocity": [0.8, 0.0]},
             "obstacles": walkers}
    run = sim.simulate(scene, "atstar", seed=0, record_inputs=True)
    f = Follower("atstar")
    bodies = 0
    for i in run.inputs:
        f.step(i["scan"], i["heading"], i["target"], bearing=i["bearing"], odometry=i["odometry"], dt=i["dt"],
               detections=i.get("people"))
        bodies += same_bodies(f, f._estimate, f.tracker.people)
    assert bodies > 5 * len(run.inputs)  # several walkers a step were bodies
    rng = np.random.default_rng(30)
    from atstar.follow.tracker import Estimate, People
    for k in range(300):
        n = int(rng.integers(0, 8))
        flags = [rng.random(n) < 0.5 for _ in range(5)]
        xy, vel = rng.normal(0, 3, (n, 2)), rng.normal(0, 1, (n, 2))
        xy[rng.random((n, 2)) < 0.1] = -0.0
        vel[rng.random((n, 2)) < 0.2] = -0.0
        people = People(np.arange(n), xy, vel, np.zeros((n, 3)), flags[0], flags[1], flags[2], np.zeros(n),
                        np.zeros((n, 2), dtype=np.int64), flags[3])
        est = None if k % 3 == 0 else Estimate((float(rng.normal(2, 1)), -0.0), (-0.0, float(rng.normal())),
                                               bool(k % 3 == 1), 0.0, np.zeros(0, dtype=np.intp))
        same_bodies(f, est, people)
