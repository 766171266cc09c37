"""Real laser scans as the recordings give them (``../shared/realscans``, two Hokuyo ROS 1 bags from
leg_tracker, Leigh et al. ICRA 2015): every scan goes through the follower's perception; with the
footprint set, the wheelchair of ``positive_1.bag`` is not blocked by its own body.

The folder is read from ``ATSTAR_REALSCANS``, by default ``../shared/realscans`` beside the checkout;
the tests skip, saying so, where it (or rosbags) is absent."""

from __future__ import annotations

import math
from collections import Counter

import numpy as np
import pytest
from shared_data import REALSCANS  # $ATSTAR_REALSCANS, or ../shared/realscans

from atstar.follow import STATES, Follower, FollowerConfig, as_scan, read_scans

# The wheelchair of positive_1.bag (leg_tracker's urdf/FRMI_model.urdf.xacro): its right laser, the one
# recorded on "right_scan", at (0.862, -0.232) m facing -45 deg in base_link; the base a 0.72 x 0.65 m box
# centred 0.11 m ahead of base_link, the chair's frame reaching forward to its lasers (housings of 0.05 m
# radius at x = 0.842 and 0.862).
RIGHT_LASER = (0.862, -0.232019, -0.785398)
CHAIR = np.array([[-0.25, -0.325], [0.912, -0.325], [0.912, 0.325], [-0.25, 0.325]])


def messages(name: str) -> list:
    path = REALSCANS / name
    if not path.is_file():
        pytest.skip(f"{name} not found in {REALSCANS}: the real scans are read from ../shared/realscans beside the "
                    "checkout (or set ATSTAR_REALSCANS)")
    pytest.importorskip("rosbags", reason="rosbags (the atstar[ros] extra, Python >= 3.10) reads the bags")
    from rosbags.highlevel import AnyReader
    from rosbags.typesys import Stores, get_typestore

    with AnyReader([path], default_typestore=get_typestore(Stores.ROS1_NOETIC)) as reader:
        return [reader.deserialize(raw, c.msgtype) for c, _, raw in reader.messages()]


@pytest.fixture(scope="module")
def positive():
    return messages("positive_1.bag")


@pytest.fixture(scope="module")
def demo():
    return messages("demo_stationary_simple_environment.bag")


def in_laser_frame(polygon: np.ndarray, mount: tuple[float, float, float]) -> np.ndarray:
    """A base-frame polygon seen from a laser at ``mount``: the footprint when the scan's frame is the base."""
    c, s = math.cos(mount[2]), math.sin(mount[2])
    rel = polygon - np.asarray(mount[:2])
    return np.stack([c * rel[:, 0] + s * rel[:, 1], -s * rel[:, 0] + c * rel[:, 1]], axis=1)


def step_all(msgs, config, target=None, dt=0.1):
    follower = Follower("atstar", config)
    return [follower.step(m, 0.0, target, dt=dt) for m in msgs]


def test_every_scan_of_both_recordings_goes_through_perception(positive, demo):
    for msgs, counts in ((positive, (400, 768)), (demo, (1265, 512))):
        assert (len(msgs), len(msgs[0].ranges)) == counts
        for cmd in step_all(msgs, FollowerConfig()):
            assert cmd.state in STATES and cmd.state != "sensor_fault"
            assert math.isfinite(cmd.v) and math.isfinite(cmd.omega)
            assert cmd.window.shape == (50, 50)
    # the recordings' edge values, as SOURCE.md counts them: they reach perception as they are
    r = np.array([m.ranges for m in positive], dtype=float)
    assert (r == 0.0).sum() == 34205 and np.isneginf(r).sum() == 264 and np.isposinf(r).sum() == 424
    d = np.array([m.ranges for m in demo], dtype=float)
    assert np.isnan(d).sum() == 4413 and np.isposinf(d).sum() == 426298


def test_zeros_nan_and_too_close_readings_are_read_by_rep117(positive):
    scan = as_scan(positive[0])
    reading = read_scans([scan], ((0.0, 0.0, 0.0),))
    r = scan.ranges
    valid = np.isfinite(r) & (r >= scan.range_min) & (r <= scan.range_max)
    # one point per valid reading and one at range_min per -inf; none for 0.0, +inf or below range_min
    assert len(reading.points) == valid.sum() + np.isneginf(r).sum()
    close = np.hypot(*reading.points.T) <= scan.range_min + 1e-6
    assert close.sum() == np.isneginf(r).sum()


def test_with_its_footprint_the_wheelchair_is_not_blocked_by_its_own_body(positive):
    # The bag has no tf: replayed as it comes the scan's frame is the base. A person 0.5 m ahead (a
    # detector's target): without a footprint the chair's own returns (0.16 m behind the laser, and the
    # -inf readings at 0.03 m) touch the robot's disc: the collision monitor stops it and it keeps trying
    # to get away from itself (recovering).
    target = (0.5, 0.0)
    bare = step_all(positive, FollowerConfig(), target)
    assert sum(c.safety.action in ("stop", "emergency") or c.state == "recovering" for c in bare) >= 250
    assert Counter(c.state for c in bare)["close"] <= 120
    footprint = in_laser_frame(CHAIR, RIGHT_LASER)
    cmds = step_all(positive, FollowerConfig(footprint=footprint), target)
    # with the footprint nothing stops it; it stands "close" to the person, but for the two times a
    # passer-by closes in on the chair from behind within people_margin (scans 272 and 321): it turns away
    assert not any(c.safety.action == "stop" for c in cmds)
    states = Counter(c.state for c in cmds)
    assert set(states) <= {"close", "recovering"} and states["close"] >= 380
    own = np.array([c.self_returns for c in cmds])
    assert own.min() >= 3  # at least beams 0-2, the chair's frame behind the laser, every scan
    # with the laser at its mount and the chair's footprint in base_link the same returns are dropped
    mounted = step_all(positive, FollowerConfig(laser_pose=RIGHT_LASER, footprint=CHAIR))
    assert [c.self_returns for c in mounted] == own.tolist()


def test_what_the_footprint_drops_is_the_chair_and_nothing_else(positive):
    scan = as_scan(positive[0])
    with_fp = read_scans([scan], (RIGHT_LASER,), FollowerConfig(footprint=CHAIR).footprint)
    without = read_scans([scan], (RIGHT_LASER,))
    assert len(without.points) - len(with_fp.points) == with_fp.self_returns > 0
    # every dropped point lies inside the chair; every kept one outside it
    dropped = np.array([p for p in without.points.tolist() if p not in with_fp.points.tolist()])
    inside = (dropped[:, 0] > -0.25) & (dropped[:, 0] < 0.912) & (np.abs(dropped[:, 1]) < 0.325)
    assert inside.all()
    kept = with_fp.points
    assert not ((kept[:, 0] > -0.25) & (kept[:, 0] < 0.912) & (np.abs(kept[:, 1]) < 0.325)).any()


def test_people_walking_past_a_stationary_laser_become_tracks_and_the_background_none(demo):
    # leg_tracker's stationary recording: people walk past a laser that stands still. With no one to
    # follow (target None) the follower tracks everyone: people walking past become confirmed tracks;
    # the static background (walls, furniture) makes none that stays put.
    follower = Follower("atstar", FollowerConfig())
    paths: dict[int, list[tuple[float, float]]] = {}
    for msg in demo:
        for p in follower.step(msg, 0.0, None, dt=0.1).people:
            if p.confirmed:
                paths.setdefault(p.id, []).append(p.xy)
    travel = {i: float(np.hypot(*np.diff(np.array(v), axis=0).T).sum()) if len(v) > 1 else 0.0
              for i, v in paths.items()}
    walkers = sum(t >= 1.0 for t in travel.values())
    still = sum(t < 1.0 for t in travel.values())
    assert walkers >= 30  # measured on this commit: 38 confirmed tracks, every one walked 1 m or more
    assert still <= 2
