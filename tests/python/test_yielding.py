"""The yield stage (atstar.follow.yielding, docs/contacts.md): out of the way of a walker who will not
avoid the robot, before the walker is within reach."""

from __future__ import annotations

from dataclasses import replace
from typing import Any

import numpy as np
import pytest

from atstar.follow import FollowerConfig, PredictedPeople
from atstar.follow.footprint import Footprint
from atstar.follow.yielding import ESCAPES, Yield, escape_name
from atstar.sim import SimConfig, simulate
from atstar.sim.avoidability import label_contacts

STEP = 0.1
K = 21  # the safety layer's predictions: 2 s every 0.1 s


def _people(walker_xy: tuple[float, float], walker_v: tuple[float, float],
            followed_xy: tuple[float, float] = (1.2, 0.0)) -> PredictedPeople:
    """The followed person standing at ``followed_xy`` and a walker at constant velocity (robot frame)."""
    t = np.arange(K) * STEP
    xy = np.zeros((2, K, 2))
    xy[0] = followed_xy
    xy[1] = np.asarray(walker_xy) + np.outer(t, walker_v)
    return PredictedPeople.of(xy, 0.3, [True, False], STEP)


def _gap_standing(people: PredictedPeople, horizon: float, reach: float) -> float:
    """The least gap (m) between a robot standing at the origin and the walker over ``horizon`` s."""
    t = np.arange(1, int(round(horizon / STEP)) + 1) * STEP
    p0, v = people.xy[1, 0], (people.xy[1, 1] - people.xy[1, 0]) / STEP
    d = np.hypot(p0[0] + v[0] * t, p0[1] + v[1] * t)
    return float(d.min() - reach - 0.3)


def _yield(**changes: Any) -> Yield:
    cfg = FollowerConfig(**{"yield_horizon": 3.0, **changes})  # the setting measured (the default is off)
    return Yield(cfg, Footprint(cfg.robot_radius))


def test_a_walker_heading_at_a_standing_robot_is_escaped_before_reach():
    # 3.5 m off, at 1 m/s, straight at the robot from its front right: within reach in 2.9 s, not now
    d = 1 / np.sqrt(2)
    people = _people((2.5, -2.5), (-d, d))
    y = _yield()
    assert _gap_standing(people, y.horizon, y.reach) < 0 < np.hypot(2.5, 2.5) - y.reach - 0.3 - 2.0
    esc = y.step((0.0, 0.0), (0.0, 0.0), np.zeros((0, 2)), people)
    assert esc is not None
    assert esc.standing_gap < y.margin and esc.desired_gap < y.margin  # standing still is reported unsafe
    assert esc.gap >= y.margin  # the escape keeps the walker clear over the whole horizon
    assert esc.kind in ESCAPES and esc.kind == escape_name(esc.v, esc.omega) and esc.kind != "stand"
    assert esc == y.step((0.0, 0.0), (0.0, 0.0), np.zeros((0, 2)), people)  # the same input, the same escape


def test_no_escape_without_a_threat():
    d = 1 / np.sqrt(2)
    y = _yield()
    none = np.zeros((0, 2))
    assert y.step((0.0, 0.0), (0.0, 0.0), none, _people((2.5, -2.5), (d, -d))) is None  # walking away
    assert y.step((0.0, 0.0), (0.0, 0.0), none, _people((2.5, -2.5), (0.0, 1.0))) is None  # passing 2.5 m ahead
    assert y.step((0.0, 0.0), (0.0, 0.0), none, _people((2.5, -2.5), (-0.2, 0.2))) is None  # slower than 0.3 m/s
    assert y.step((0.0, 0.0), (0.0, 0.0), none, _people((8.0, -8.0), (-d, d))) is None  # beyond the horizon
    assert _yield(yield_horizon=0.0).step((0.0, 0.0), (0.0, 0.0), none, _people((2.5, -2.5), (-d, d))) is None


def test_a_desired_command_that_keeps_clear_is_left_alone():
    # the walker crosses the robot's spot from its right; the desired command (ahead, 1 m/s) is past it first
    people = _people((0.0, -2.4), (0.0, 1.0), followed_xy=(6.0, 0.0))
    y = _yield()
    assert y.step((0.0, 0.0), (0.0, 0.0), np.zeros((0, 2)), people) is not None
    assert y.step((1.5, 0.0), (1.5, 0.0), np.zeros((0, 2)), people) is None


def test_the_escape_stops_short_of_obstacle_points():
    # a wall across every way but back left and back right; reversing not allowed: the rollout stops at the
    # wall, and the escape chosen keeps the walker off no less than any other target of the grid would
    d = 1 / np.sqrt(2)
    people = _people((2.5, -2.5), (-d, d), followed_xy=(1.2, 0.0))
    wall = np.column_stack((np.full(81, 0.45), np.linspace(-4, 4, 81)))
    y = _yield()
    esc = y.step((0.0, 0.0), (0.0, 0.0), wall, people)
    assert esc is not None and esc.v >= 0
    vt, wt = y._targets(0.0, (0.0, 0.0))
    xs, ys = y._rollout(vt, wt, 0.0, 0.0, wall, np.array([[1.2, 0.0, 0.3]]))
    assert (xs < 0.45 - y.reach - 0.04).all()  # no rollout goes through the wall
    free, _ = y._rollout(vt, wt, 0.0, 0.0, np.zeros((0, 2)), np.zeros((0, 3)))
    assert (free >= 0.45 - y.reach).any()  # the points do stop it: without them some rollout goes through


# A short scene in which the loop without the stage stands and is struck: the robot waits 1.2 m behind a
# standing person, a pedestrian of 0.3 m walks at 1 m/s from 4.2 m ahead-right straight through the robot.
DIAGONAL: dict[str, Any] = {
    "duration": 7.0, "robot": {"x": 0.0, "y": 0.0, "theta": 0.0},
    "person": {"kind": "static", "x": 1.2, "y": 0.0},
    "obstacles": [{"type": "disc", "r": 0.3, "track": [[0.0, 3.0, -3.0], [8.49, -3.0, 3.0]]}]}


def _mirrored(spec: dict[str, Any]) -> dict[str, Any]:
    obstacles = [dict(o, track=[[t, x, -y] for t, x, y in o["track"]]) for o in spec["obstacles"]]
    return dict(spec, obstacles=obstacles)


@pytest.mark.parametrize("spec", [DIAGONAL, _mirrored(DIAGONAL)], ids=["from_the_right", "from_the_left"])
def test_the_loop_gets_out_of_the_way_where_standing_is_struck(spec):
    before = simulate(spec, "atstar", seed=0)  # the default: the stage off, the loop as it was
    assert before.config.follower.yield_horizon == 0.0
    labels = label_contacts(before)
    assert labels and labels[0].cause == "struck while stopped"  # the loop without the stage: struck standing
    assert set(before.log["escape"]) == {""}
    on = SimConfig(follower=FollowerConfig(yield_horizon=3.0))
    run = simulate(spec, "atstar", seed=0, config=on)
    assert run.metrics["collisions"] == 0 and run.metrics["success"]
    escapes = [str(e) for e in run.log["escape"] if e]
    assert escapes and set(escapes) <= set(ESCAPES)  # the log says which motion was taken
    again = simulate(spec, "atstar", seed=0, config=on)
    assert np.array_equal(run.log["v"], again.log["v"]) and list(run.log["escape"]) == list(again.log["escape"])


def test_yield_config_is_checked():
    with pytest.raises(ValueError, match="yield_horizon"):
        FollowerConfig(yield_horizon=-1.0)
    with pytest.raises(ValueError, match="yield_margin"):
        replace(FollowerConfig(), yield_margin=float("nan"))


def test_the_followed_person_walking_back_at_the_robot_is_a_threat_too():
    # the followed person 1.5 m ahead turns round and walks at the waiting robot at 1 m/s; the other
    # person stands far off: the escape is from the followed person (row 0)
    t = np.arange(K) * STEP
    xy = np.zeros((2, K, 2))
    xy[0] = np.column_stack((1.5 - t, np.zeros(K)))
    xy[1] = (6.0, 4.0)
    people = PredictedPeople.of(xy, 0.3, [True, False], STEP)
    y = _yield()
    esc = y.step((0.0, 0.0), (0.0, 0.0), np.zeros((0, 2)), people, v_min=-0.25)
    assert esc is not None and esc.threats == (0,)
    assert esc.gap > esc.desired_gap
    # standing still, the followed person not moving: no threat
    xy[0] = (1.5, 0.0)
    assert y.step((0.0, 0.0), (0.0, 0.0), np.zeros((0, 2)), PredictedPeople.of(xy, 0.3, [True, False], STEP)) is None


def test_the_bucketed_point_test_is_the_brute_force_one():
    from atstar.follow.yielding import _within

    rng = np.random.default_rng(0)
    limit = 0.3
    for n in (0, 1, 50, 700):
        pts = rng.uniform(-5, 5, (n, 2))
        pts = np.vstack([pts, np.round(pts * 10) / 10])  # points on the cells' edges as well
        px, py = rng.uniform(-5, 5, 2000), rng.uniform(-5, 5, 2000)
        px[:len(pts)] = (pts[:, 0] + limit)[:2000]  # positions exactly one limit off a point
        py[:len(pts)] = pts[:2000, 1]
        d2 = (px[:, None] - pts[None, :, 0]) ** 2 + (py[:, None] - pts[None, :, 1]) ** 2
        brute = d2.min(axis=1) < limit * limit if len(pts) else np.zeros(len(px), dtype=bool)
        assert np.array_equal(_within(px, py, pts, limit), brute)
        assert brute.any() or not len(pts)
