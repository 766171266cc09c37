"""Everyone tracked (issue 30): the tracker's tracks of every person, bodies for the safety layer,
the followed person's identity, and the follower that only watches."""

import math

import numpy as np
import pytest

import atstar
from atstar.follow import Follower, FollowerConfig, People, Person, Scan
from atstar.sim.runner import Cycle, Simulation


def legs_scan(people, n=361, fov=math.pi):
    """A scan (robot at the origin) of people as two legs of 0.07 m, 0.2 m apart across the ray:
    ``people`` is a list of (x, y) body centres."""
    inc = fov / (n - 1)
    a = -fov / 2 + inc * np.arange(n)
    ranges = np.full(n, np.inf)
    for cx, cy in people:
        d = math.hypot(cx, cy)
        ux, uy = cx / d, cy / d
        for side in (-0.1, 0.1):
            lx, ly = cx - uy * side, cy + ux * side
            # ray-circle intersection
            proj = lx * np.cos(a) + ly * np.sin(a)
            perp2 = lx * lx + ly * ly - proj * proj
            hit = (perp2 <= 0.07 ** 2) & (proj > 0)
            t = proj - np.sqrt(np.maximum(0.07 ** 2 - perp2, 0.0))
            ranges = np.where(hit & (t < ranges), t, ranges)
    return Scan(ranges, -fov / 2, inc, 0.0, 8.0)


def test_a_follower_that_only_watches_tracks_everyone():
    f = Follower("astar")
    people = None
    for k in range(12):  # two walkers crossing ahead, nobody to follow (target None every step)
        walkers = [(2.0, -1.2 + 0.1 * k), (3.5, 1.2 - 0.1 * k)]
        cmd = f.step(legs_scan(walkers), 0.0, None, odometry=(0.0, 0.0, 0.0))
        people = cmd.people
    assert cmd.state == "no_target" and cmd.v == 0.0
    assert isinstance(people, People) and len(people) == 2
    got = sorted(people, key=lambda p: p.xy[0])
    assert all(isinstance(p, Person) and p.confirmed and not p.followed for p in got)
    assert got[0].xy == pytest.approx((2.0, -0.1), abs=0.1) and got[0].velocity[1] == pytest.approx(1.0, abs=0.3)
    assert got[1].xy == pytest.approx((3.5, 0.1), abs=0.1) and got[1].velocity[1] == pytest.approx(-1.0, abs=0.3)
    assert got[0].covariance[0][0] > 0 and got[0].covariance[0][1] == got[0].covariance[1][0]


def test_set_target_follows_another_track_and_the_node_picks_the_nearest_ahead():
    from atstar.ros.inputs import choose_nearest_ahead

    f = Follower("astar")
    for k in range(8):
        cmd = f.step(legs_scan([(3.0, 0.0), (1.5, -1.0 + 0.1 * k)]), 0.0, (3.0, 0.0) if k == 0 else None,
                     odometry=(0.0, 0.0, 0.0))
    followed = [p for p in cmd.people if p.followed]
    others = [p for p in cmd.people if not p.followed]
    assert len(followed) == 1 and followed[0].xy == pytest.approx((3.0, 0.0), abs=0.06) and len(others) == 1
    ok, text = choose_nearest_ahead(f, cmd)  # the walker is nearer
    assert ok and str(others[0].id) in text
    cmd = f.step(legs_scan([(3.0, 0.0), (1.5, -0.2)]), 0.0, odometry=(0.0, 0.0, 0.0))
    assert cmd.target == pytest.approx((1.5, -0.2), abs=0.12)
    assert [p.id for p in cmd.people if p.followed] == [others[0].id]
    assert not f.set_target(987654)
    with pytest.raises(TypeError, match="track_id"):
        f.set_target("3")


def test_bad_detections_get_one_clear_error():
    f = Follower("astar")
    scan = legs_scan([])
    with pytest.raises(TypeError, match="detections"):
        f.step(scan, 0.0, detections=5)
    with pytest.raises(TypeError, match="detections"):
        f.step(scan, 0.0, detections=[("a", 1.0)])
    with pytest.raises(ValueError, match="detections"):
        f.step(scan, 0.0, detections=[(math.nan, 1.0)])
    for bad in ([{}], [{"x": 1.0, "y": 2.0}], [(1.0,)], [(1.0, 2.0), None]):  # the bad item named
        with pytest.raises(TypeError, match=r"detections\[\d\]"):
            f.step(scan, 0.0, detections=bad)
    cmd = f.step(scan, 0.0, detections=[(2.0, 0.5, 0.3), (4.0, -1.0)])  # (x, y, similarity) as the node gives
    assert len(cmd.people) == 2 and not any(p.confirmed for p in cmd.people)


def test_a_bystander_who_appears_is_a_body_to_the_safety_layer():
    # A leg pair that was not there before, 0.55 m to the side of the robot's way: as points the robot
    # would pass 0.38 m from the legs' centre - inside their body (0.3 m) plus the people margin; as a
    # body the check turns the command away or slows it.
    cfg = FollowerConfig()
    f = Follower("astar", cfg)
    cmd = f.step(legs_scan([(3.0, 0.0), (0.9, -0.55)]), 0.0, (3.0, 0.0), odometry=(0.0, 0.0, 0.0))
    people = f.predicted_people()
    assert len(people) == 2 and people.followed.tolist() == [True, False]
    assert people.xy[1, 0] == pytest.approx((0.9, -0.55), abs=0.06)
    assert people.radius[1, 0] == pytest.approx(cfg.person_radius)
    stop, others = f.safety.times(1.0, 0.0, np.zeros((0, 2)), people)
    assert others < cfg.people_time  # driving straight on meets the bystander's body
    watcher = Follower("astar", FollowerConfig(track_people=False))
    watcher.step(legs_scan([(3.0, 0.0), (0.9, -0.55)]), 0.0, (3.0, 0.0), odometry=(0.0, 0.0, 0.0))
    assert len(watcher.predicted_people()) == 1  # the first releases' loop: the followed person alone
    assert cmd.safety is not None


def test_the_simulator_passes_everyone_the_detector_saw_to_the_tracker():
    from atstar.sim.scenarios import crossing_scenario

    spec = {**crossing_scenario(0), "detector": "ideal"}
    s = Simulation(spec, seed=0)
    f = Follower("atstar", s.config.follower)
    tracked = 0
    while not s.done:
        inp = s.sense()
        cmd = f.step(inp["scan"], inp["heading"], inp["target"], bearing=inp["bearing"], odometry=inp["odometry"],
                     dt=inp["dt"], detections=inp["people"])
        tracked = max(tracked, int(np.sum(cmd.people.confirmed & ~cmd.people.followed)))
        s.advance(Cycle.of(cmd, None))
    assert tracked >= 1  # the crossing walkers became confirmed tracks
    assert atstar.follow.People is People


def test_target_id_chooses_a_track_by_its_id():
    from atstar.ros.inputs import choose_track

    f = Follower("astar")
    for k in range(6):
        cmd = f.step(legs_scan([(3.0, 0.0), (1.5, -1.0 + 0.1 * k)]), 0.0, (3.0, 0.0) if k == 0 else None,
                     odometry=(0.0, 0.0, 0.0))
    other = next(p for p in cmd.people if not p.followed)
    assert choose_track(f, other.id) == (True, f"following track {other.id}")
    assert choose_track(f, 999)[0] is False and "no track 999" in choose_track(f, 999)[1]
    assert choose_track(f, True)[0] is False
    assert choose_track(object(), 1) == (False, "this follower cannot switch (it has no Follower.set_target)")


def test_clear_mot_scores_as_the_field_does():
    from atstar.mot import clear_mot, following_kept, people_frames

    truth = [{"a": (0.0, 0.0), "b": (5.0, 0.0)} for _ in range(10)]
    perfect = [{1: (0.05, 0.0), 2: (5.0, 0.1)} for _ in range(10)]
    s = clear_mot(truth, perfect)
    assert s.mota == pytest.approx(1.0) and s.idf1 == pytest.approx(1.0) and s.switches == 0
    assert s.motp == pytest.approx((0.05 + 0.1) / 2) and s.objects == 20 and s.frames == 10
    # the tracks swap identities half-way: one switch each; a track 1 m off is a miss and a false positive
    swapped = perfect[:5] + [{2: (0.0, 0.0), 1: (5.0, 0.0)} for _ in range(5)]
    assert clear_mot(truth, swapped).switches == 2
    off = [{1: (1.0, 0.0), 2: (5.0, 0.0)} for _ in range(10)]
    s = clear_mot(truth, off)
    assert s.misses == 10 and s.false_positives == 10 and s.mota == pytest.approx(0.0)
    assert clear_mot(truth, off, gate=1.5).misses == 0
    with pytest.raises(ValueError, match="hypotheses: expected 10 frames"):
        clear_mot(truth, perfect[:3])
    with pytest.raises(ValueError, match="gate"):
        clear_mot(truth, perfect, gate=0)
    with pytest.raises(TypeError, match=r"truth\[0\]\['a'\]"):
        clear_mot([{"a": "x"}], [{}])
    with pytest.raises(ValueError, match="not a finite position"):
        clear_mot([{"a": (math.nan, 0.0)}], [{}])
    # a following recording: the share of annotated scans whose target is within 0.75 m
    assert following_kept([(0.0, 0.0), None, (2.0, 0.0), (9.0, 9.0)], [(0.1, 0.0), (1.0, 1.0), None, (0.0, 0.0)]) \
        == pytest.approx(1 / 3)
    with pytest.raises(ValueError, match="no annotated scan"):
        following_kept([None], [None])
    f = Follower("astar")
    for k in range(12):
        cmd = f.step(legs_scan([(2.0, -1.2 + 0.1 * k)]), 0.0, odometry=(0.0, 0.0, 0.0))
    frames = people_frames([cmd.people])
    assert len(frames) == 1 and len(frames[0]) == 1


def test_a_simulated_run_scores_its_tracks():
    from atstar.sim.scenarios import crossing_scenario

    run = atstar.sim.simulate(crossing_scenario(0), "atstar", seed=0)
    assert len(run.truth_frames) == len(run.track_frames) == run.metrics["cycles"]
    assert all("person" in f for f in run.truth_frames[:5])  # the followed person starts in view
    scores = run.mot()
    assert scores.frames == run.metrics["cycles"] and scores.objects >= run.metrics["cycles"] // 2
    assert 0.5 < scores.mota <= 1.0 and 0.5 < scores.idf1 <= 1.0  # measured 0.88 / 0.94 on this commit
    assert run.metrics["target_id_switches"] == 0 and run.metrics["target_error_m"] < 0.2


def test_circle_crossing_scenes_are_possible_and_seeded():
    from atstar.sim.crowds import CIRCLE_RADIUS, HUMAN_RADIUS, circle_crossing_scenario
    from atstar.sim.scenarios import check_scenario

    a, b = circle_crossing_scenario(3), circle_crossing_scenario(3)
    assert a == b and a != circle_crossing_scenario(4)
    for i in range(5):
        spec = circle_crossing_scenario(i, humans=10)
        check_scenario(spec)
        tracks = [np.array(spec["person"]["track"])] + [np.array(o["track"]) for o in spec["obstacles"]]
        assert len(tracks) == 10
        starts = np.array([t[0, 1:] for t in tracks])
        assert (np.abs(np.hypot(*starts.T) - CIRCLE_RADIUS) <= 0.75).all()  # on the circle, with its noise
        # ORCA keeps the humans apart (a graze of ORCA's own step at most), each ends near the opposite point
        xy = np.stack([t[:, 1:] for t in tracks])
        gaps = np.hypot(xy[:, None, :, 0] - xy[None, :, :, 0], xy[:, None, :, 1] - xy[None, :, :, 1])
        gaps[np.arange(10), np.arange(10)] = np.inf
        assert gaps.min() >= 2 * HUMAN_RADIUS - 0.02
        # each walks most of the way across (8 m); a crowd of 10 may still be finishing after 14 s
        left = np.hypot(*(xy[:, -1] + starts).T)
        assert (left < 4.0).all() and (left < 1.0).sum() >= 8, left
        # the robot starts behind human 0, clear of everyone
        r = spec["robot"]
        assert np.hypot(starts[:, 0] - r["x"], starts[:, 1] - r["y"]).min() >= 0.25 + HUMAN_RADIUS
    with pytest.raises(ValueError, match="humans"):
        circle_crossing_scenario(0, humans=0)
    with pytest.raises(ValueError, match="index"):
        circle_crossing_scenario(-1)


def test_predicted_people_are_the_tracks_the_safety_layer_takes_at_constant_velocity():
    # A hand-made step's tracks: the followed person (seen), a confirmed walker, a tentative leg pair seen
    # where nothing stood, one standing where something stood (a post: stays points) and one unseen
    # tentative (not a body). The prediction: the followed person first (the estimate's position and
    # velocity), then the bodies in track order, a tentative one standing; radii person_radius growing
    # by people_spread; the arrays the same for two calls and the shared ones read-only.
    cfg = FollowerConfig()
    f = Follower("astar", cfg)
    f.step(legs_scan([(3.0, 0.0)]), 0.0, (3.0, 0.0), odometry=(0.0, 0.0, 0.0))
    est = f._estimate
    assert est is not None and est.seen
    n = 5
    flags = lambda *v: np.array(v, dtype=bool)  # noqa: E731
    people = People(ids=np.arange(n, dtype=np.int64),
                    xy=np.array([[3.0, 0.0], [2.0, 1.0], [1.5, -0.75], [4.0, 2.0], [5.0, -3.0]]),
                    velocity=np.array([[0.5, 0.0], [-0.25, 0.75], [0.5, 0.5], [1.0, 0.0], [0.0, 1.0]]),
                    covariance=np.zeros((n, 3)), confirmed=flags(0, 1, 0, 0, 0), followed=flags(1, 0, 0, 0, 0),
                    seen=flags(1, 1, 1, 1, 0), age=np.zeros(n), points=np.zeros((n, 2), dtype=np.int64),
                    still=flags(0, 0, 0, 1, 0))
    p = f.predicted_people(people)
    t = np.arange(round(cfg.check_horizon / cfg.check_step) + 1) * cfg.check_step
    starts = [est.xy, (2.0, 1.0), (1.5, -0.75)]
    speeds = [est.velocity, (-0.25, 0.75), (0.0, 0.0)]
    want = np.array([[(x + vx * ti, y + vy * ti) for ti in t] for (x, y), (vx, vy) in zip(starts, speeds)])
    assert p.xy.shape == want.shape and np.array_equal(p.xy, want)
    assert p.followed.tolist() == [True, False, False] and p.step == cfg.check_step
    assert np.array_equal(p.radius, np.tile(cfg.person_radius + cfg.people_spread * t, (3, 1)))
    q = f.predicted_people(people)
    assert np.array_equal(q.xy, p.xy) and np.array_equal(q.radius, p.radius) and q.xy is not p.xy
    with pytest.raises(ValueError):
        q.radius[0, 0] = 9.0
    assert np.array_equal(p.radius, q.radius)


def test_detections_as_one_table_or_item_by_item_are_the_same():
    rows = [(2.0, 0.5, 0.3), (4.0, -1.0, 0.9)]
    a = Follower("astar").step(legs_scan([]), 0.0, detections=rows)
    b = Follower("astar").step(legs_scan([]), 0.0, detections=[(x, y, "person") for x, y, _ in rows])
    c = Follower("astar").step(legs_scan([]), 0.0, detections=np.array(rows))
    for cmd in (b, c):
        assert np.array_equal(cmd.people.xy, a.people.xy) and len(a.people) == 2


def test_the_followed_persons_legs_leave_the_window_with_the_wall_seen_between_them():
    # A person 2 m ahead in mid-stride, legs 0.3 m apart across the beams, a wall 1 m behind them: the
    # beams between the legs return from the wall. Both legs are the person's, so their cell is the
    # goal; one leg left in the window (inflated by robot_radius + margin, 0.35 m) blocks it.
    n, inc = 361, math.pi / 360
    a = -math.pi / 2 + inc * np.arange(n)
    ranges = np.where(np.abs(a) < math.radians(60), 3.0 / np.cos(a), np.inf)
    for ly in (-0.15, 0.15):
        proj = 2.0 * np.cos(a) + ly * np.sin(a)
        perp2 = 2.0 ** 2 + ly ** 2 - proj ** 2
        hit = (perp2 <= 0.07 ** 2) & (proj > 0)
        ranges = np.where(hit, np.minimum(ranges, proj - np.sqrt(np.maximum(0.07 ** 2 - perp2, 0.0))), ranges)
    scan = Scan(ranges, -math.pi / 2, inc, 0.0, 8.0)
    f = Follower("astar")
    for k in range(5):
        cmd = f.step(scan, 0.0, (2.0, 0.0) if k == 0 else None, odometry=(0.0, 0.0, 0.0))
    assert cmd.estimate is not None and cmd.estimate.seen
    assert cmd.target == pytest.approx((2.0, 0.0), abs=0.05)  # the legs' centre, not one leg's body
    legs = np.flatnonzero(ranges[np.isfinite(ranges)] < 2.5)  # the scan's points, in beam order
    assert sorted(cmd.estimate.points.tolist()) == legs.tolist()  # every leg return, no wall return
    row, col = f.config.window.to_cells(np.array([cmd.target]))[0]
    assert cmd.window[int(round(row)), int(round(col))] and cmd.goal == (int(round(row)), int(round(col)))
