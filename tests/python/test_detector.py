"""The person detector (issue 24): everyone in view as a detector sees them (misses, false positives,
noise growing with range, latency, an appearance score), occluded by tall obstacles and other people's
bodies; the oracle camera kept as ``detector: ideal``; the one adapter to today's follower inputs."""

from __future__ import annotations

import math

import numpy as np
import pytest

import atstar.sim as sim
from atstar.sim.detector import Detection, Detector, DetectorStream
from atstar.sim.runner import REID_THRESHOLD, detector_inputs
from atstar.sim.schema import ScenarioError

POSE = (0.0, 0.0, 0.0)


def world_with(person=(4.0, 0.0), others=(), polygons=()):
    discs = [sim.Disc(x, y, 0.3, track=np.array([[0.0, x, y], [100.0, x, y]])) for x, y in others]
    return sim.World(polygons=list(polygons), discs=discs, person=sim.Person(kind="static", x=person[0], y=person[1]))


def frames(detector, world, n=3000, seed=1):
    rng = np.random.default_rng(seed)
    return [detector.observe(world, POSE, rng) for _ in range(n)]


def test_a_visible_person_is_detected_at_the_recall_with_noise_growing_with_range():
    det = Detector(false_positives=0.0)
    near, far = world_with((3.0, 0.0)), world_with((7.0, 0.5))
    for world, true_range, true_bearing in ((near, 3.0, 0.0), (far, math.hypot(7.0, 0.5), math.atan2(0.5, 7.0))):
        fs = frames(det, world)
        hits = [f[0] for f in fs if f]
        assert all(len(f) <= 1 for f in fs)
        n = len(fs)
        assert abs(len(hits) / n - 0.85) < 3 * math.sqrt(0.85 * 0.15 / n)  # the recall, within 3 sigma
        r = np.array([d.range for d in hits])
        b = np.array([d.bearing for d in hits])
        assert abs(r.mean() - true_range) < 0.01 and r.std() == pytest.approx(0.0016 * true_range**2, rel=0.1)
        assert abs(b.mean() - true_bearing) < 1e-3 and b.std() == pytest.approx(math.radians(0.5), rel=0.1)
        assert all(d.age == 0.0 for d in hits)
        sim_t = np.array([d.similarity for d in hits])
        assert sim_t.mean() == pytest.approx(0.64, abs=0.01) and ((0 <= sim_t) & (sim_t <= 1)).all()


def test_false_positives_a_frame_anywhere_in_view_and_unlike_the_person():
    det = Detector(recall=0.0, false_positives=0.4)
    fs = frames(det, world_with((50.0, 0.0)))
    counts = np.array([len(f) for f in fs])
    assert counts.mean() == pytest.approx(0.4, abs=0.04) and counts.var() == pytest.approx(0.4, abs=0.06)
    fps = [d for f in fs for d in f]
    b = np.array([d.bearing for d in fps])
    r = np.array([d.range for d in fps])
    assert np.abs(b).max() <= math.radians(57 / 2) and r.max() <= 8.0 and r.min() >= 0.5
    assert np.mean([d.similarity for d in fps]) == pytest.approx(0.30, abs=0.01)
    # so many that a few look like the person: re-identification can be wrong
    assert np.mean([d.similarity >= REID_THRESHOLD for d in fps]) == pytest.approx(0.13, abs=0.02)


def test_everyone_in_view_is_detected_in_bearing_order_and_out_of_view_no_one():
    det = Detector(recall=1.0, false_positives=0.0, bearing_noise_deg=0.0, range_noise=0.0)
    world = world_with((4.0, 0.0), others=[(3.0, 1.0), (3.0, -1.0), (3.0, 3.0), (9.0, 0.0), (-2.0, 0.0)])
    f = det.observe(world, POSE, np.random.default_rng(0))
    # in view: the person and the two 18 degrees either side; not 45 degrees off, 9 m away or behind
    assert [round(d.bearing, 4) for d in f] == [round(math.atan2(-1, 3), 4), 0.0, round(math.atan2(1, 3), 4)]
    assert [round(d.range, 4) for d in f] == [round(math.sqrt(10), 4), 4.0, round(math.sqrt(10), 4)]
    # the list does not say who is who: the order is by bearing, the person in the middle here


def test_a_person_hidden_behind_another_or_a_tall_box_is_not_seen_over_a_low_one_is():
    det = Detector(recall=1.0, false_positives=0.0)
    rng = np.random.default_rng(0)
    assert len(det.observe(world_with((4.0, 0.0), others=[(2.0, 0.0)]), POSE, rng)) == 1  # only the one in front
    # a body 2 m away spans twice the angle of one 4 m away: its edge 0.3 m from the line of sight
    # hides half of the person's width, 0.38 m a quarter
    half = world_with((4.0, 0.0), others=[(2.0, 0.30)])
    quarter = world_with((4.0, 0.0), others=[(2.0, 0.38)])
    assert len(det.observe(quarter, POSE, rng)) == 2
    assert len(Detector(recall=1.0, false_positives=0.0, visible_fraction=0.9).observe(quarter, POSE, rng)) == 1
    assert len(det.observe(world_with((4.0, 0.0), others=[(2.0, 0.22)]), POSE, rng)) == 1  # most of it hidden
    assert len(det.observe(half, POSE, rng)) >= 1
    tall = world_with((4.0, 0.0), polygons=[sim.Polygon.box(2.0, 0.0, 0.2, 1.0)])
    low = world_with((4.0, 0.0), polygons=[sim.Polygon.box(2.0, 0.0, 0.2, 1.0, low=True)])
    assert det.observe(tall, POSE, rng) == [] and len(det.observe(low, POSE, rng)) == 1


def test_late_frames_come_at_the_next_cycle_with_their_age():
    stream = DetectorStream(0.05)
    d = Detection(0.1, 3.0, 0.7, 0.0)
    stream.push(0.0, [d])
    assert stream.ready(0.0) is None
    stream.push(0.1, [])
    assert stream.ready(0.1) == [Detection(0.1, 3.0, 0.7, 0.1)]  # taken at 0.0, delivered at 0.1
    slow = DetectorStream(0.25)
    for k in range(5):
        slow.push(k * 0.1, [Detection(float(k), None, None, 0.0)])
    got = slow.ready(0.4)
    assert got == [Detection(1.0, None, None, 0.3)]  # the newest ready: taken at 0.1, 0.3 s old
    run = sim.simulate("moving", "atstar", seed=0, record_inputs=True)
    ages = {d.age for i in run.inputs for d in i["detections"]}
    assert ages == {0.1} and run.inputs[0]["detections"] == []  # nothing before the first frame is ready


def test_the_adapter_takes_the_most_similar_and_moves_it_by_the_robots_motion():
    dets = [Detection(0.3, 2.0, 0.52, 0.0), Detection(-0.2, 3.0, 0.61, 0.0), Detection(0.0, 1.0, 0.40, 0.0)]
    target, bearing = detector_inputs(dets, [], 0.1)
    assert bearing == -0.2 and target == pytest.approx((3 * math.cos(-0.2), 3 * math.sin(-0.2)))
    assert detector_inputs([Detection(0.0, 1.0, 0.40, 0.0)], [], 0.1) == (None, None)  # nobody like the person
    assert detector_inputs([Detection(0.1, None, 0.9, 0.0)], [], 0.1) == (None, 0.1)  # bearing only
    # 0.2 s old: the robot has since driven 0.3 m and turned 0.1 rad (its last two odometry steps)
    old = [Detection(0.0, 2.0, 0.9, 0.2)]
    target, bearing = detector_inputs(old, [(5.0, 5.0, 1.0), (0.1, 0.0, 0.0), (0.2, 0.0, 0.1)], 0.1)
    x, y = 2.0 - 0.3, 0.0
    want = (math.cos(0.1) * x + math.sin(0.1) * y, -math.sin(0.1) * x + math.cos(0.1) * y)
    assert target == pytest.approx(want) and bearing == pytest.approx(math.atan2(want[1], want[0]))
    assert detector_inputs([Detection(0.0, None, 0.9, 0.1)], [(0.2, 0.0, 0.1)], 0.1)[1] == pytest.approx(-0.1)


def test_the_ideal_detector_is_the_oracle_camera_and_gives_todays_inputs():
    spec = sim.scenario("moving")
    spec["detector"] = "ideal"
    run = sim.simulate(spec, "atstar", seed=3, record_inputs=True)
    for inp in run.inputs:
        dets = inp["detections"]
        assert len(dets) <= 1
        if dets:
            (d,) = dets
            assert (d.similarity, d.age) == (1.0, 0.0)
            assert inp["bearing"] == d.bearing and inp["target"] == (d.range * math.cos(d.bearing),
                                                                     d.range * math.sin(d.bearing))
        else:
            assert inp["target"] is None and inp["bearing"] is None
    spec["camera"] = {"fov_deg": 60.0}
    cfg = sim.SimConfig(camera_range=False)
    bearing_only = sim.simulate(spec, "atstar", seed=3, record_inputs=True, config=cfg)
    assert all(i["target"] is None for i in bearing_only.inputs)
    assert any(i["bearing"] is not None for i in bearing_only.inputs)


def test_the_model_is_the_default_and_each_parameter_a_scenario_key():
    assert isinstance(sim.SimConfig().detector, Detector)
    spec = sim.scenario("static")
    spec["detector"] = {"recall": 0.7, "false_positives": 0.3, "latency": 0.25}
    cfg = sim.scenario_config(spec)
    assert (cfg.detector.recall, cfg.detector.false_positives, cfg.detector.latency) == (0.7, 0.3, 0.25)
    assert cfg.detector.max_range == Detector().max_range
    spec["detector"] = "ideal"
    assert sim.scenario_config(spec).detector == "ideal"
    spec["detector"] = "model"
    assert sim.scenario_config(spec).detector == Detector()
    for bad, message in (("oracle", "detector: expected ideal, model or a mapping"),
                         ({"recall": 1.5}, "detector: recall: expected a value in [0.0, 1.0]"),
                         ({"recal": 0.5}, "detector.recal: unknown key"),
                         ({"fov_deg": 0.0}, "detector: fov_deg: expected a value in (0.0, 360.0]")):
        spec["detector"] = bad
        with pytest.raises(ScenarioError, match=message.replace("[", r"\[").replace("(", r"\(").replace(")", r"\)")):
            sim.check_scenario(spec)
    with pytest.raises(ValueError, match="detector: expected a Detector or 'ideal'"):
        sim.SimConfig(detector="perfect")


def test_the_cpp_occlusion_equals_the_numpy_one():
    from atstar import _core
    from atstar.sim.detector import _SILHOUETTE, visible_share

    rng = np.random.default_rng(8)
    for _ in range(40):
        others = [tuple(p) for p in rng.uniform([1.0, -2.0], [7.0, 2.0], size=(int(rng.integers(0, 6)), 2))]
        boxes = [sim.Polygon.box(float(x), float(y), 0.3, 0.6, float(a))
                 for x, y, a in rng.uniform([1.0, -2.0, 0.0], [7.0, 2.0, 3.0], size=(int(rng.integers(0, 3)), 3))]
        world = world_with(tuple(rng.uniform([2.0, -2.0], [7.0, 2.0])), others=others, polygons=boxes)
        xy = np.array([[world.person.x, world.person.y]] + [d.center(0.0) for d in world.discs])
        r = np.full(len(xy), 0.3)
        dist = np.hypot(*xy.T)
        p = world.person
        got = _core.visible_fraction(0.0, 0.0, np.ascontiguousarray(np.column_stack([xy, r])), _SILHOUETTE,
                                     world.segments(tall_only=True),
                                     world.circles(tall_only=True, extra=(p.x, p.y, p.radius)), 8.0)
        want = visible_share(world, (0.0, 0.0), xy, r, dist, 8.0)
        np.testing.assert_array_equal(got, want)


def test_detector_once_gives_the_follower_one_detection_and_then_the_laser_alone():
    spec = sim.scenario("moving")
    always = sim.simulate(spec, "atstar", seed=0, record_inputs=True)
    once = sim.simulate(spec, "atstar", seed=0, record_inputs=True, config=sim.SimConfig(detector_once=True))
    first = next(k for k, i in enumerate(once.inputs) if i["target"] is not None)
    assert first == next(k for k, i in enumerate(always.inputs) if i["target"] is not None)
    assert once.inputs[first]["detections"] == always.inputs[first]["detections"]  # the same frame, drawn alike
    after = once.inputs[first + 1:]
    assert after and all(i["target"] is None and i["bearing"] is None and i["detections"] == [] and i["people"] == []
                         for i in after)
    assert sum(i["target"] is not None for i in always.inputs[first + 1:]) > 10  # the detector did see them on
    with pytest.raises(TypeError, match="detector_once"):
        sim.SimConfig(detector_once=1)  # type: ignore[arg-type]
