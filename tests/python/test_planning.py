"""AT* building blocks and planners from Python."""

from __future__ import annotations

import math

import numpy as np
import pytest
from conftest import assert_valid_path

import atstar


def test_select_goal():
    free = np.ones((11, 11), bool)
    robot = (5, 0)
    assert atstar.select_goal(free, robot, (5.0, 40.0)) == (5, 10)
    assert atstar.select_goal(free, robot, (40.0, 0.0)) == (10, 0)
    assert atstar.select_goal(free, robot, (-40.0, 0.0)) == (0, 0)
    assert atstar.select_goal(free, robot, (60.0, 60.0)) == (10, 6)  # beyond a corner
    assert atstar.select_goal(free, robot, (3.2, 6.7)) == (3, 7)  # inside
    free[3, 7] = False
    assert atstar.select_goal(free, robot, (3.2, 6.7)) == (3, 6)
    far = np.ones((9, 9), bool)
    far[2:7, 8] = False
    assert atstar.select_goal(far, (4, 0), (4.0, 30.0)) == (7, 8)  # counter-clockwise first
    far[7, 8] = False
    assert atstar.select_goal(far, (4, 0), (4.0, 30.0)) == (1, 8)
    ring = np.ones((6, 6), bool)
    ring[[0, -1], :] = ring[:, [0, -1]] = False
    assert atstar.select_goal(ring, (2, 2), (2.0, 40.0)) is None
    with pytest.raises(ValueError, match="target"):
        atstar.select_goal(free, robot, (math.nan, 1.0))
    with pytest.raises(IndexError, match=r"robot \(11, 0\)"):
        atstar.select_goal(free, (11, 0), (1.0, 1.0))
    with pytest.raises(ValueError, match="target: expected a"):
        atstar.select_goal(free, robot, (1.0, 2.0, 3.0))


def test_smooth_matches_eq2_by_hand():
    path = [(0, 0), (0, 1), (0, 2), (1, 3), (2, 4)]
    pts = atstar.smooth(path)
    assert pts.dtype == np.float64 and pts.shape[1] == 2
    assert tuple(pts[0]) == (0.0, 0.0) and np.allclose(pts[-1], (2.0, 4.0))
    # inflection points (0,0), (0,2), (2,4); the middle segment at t = 1/3:
    # 2/9 (0,0) + 13/18 (0,2) + 1/18 (2,4) = (1/9, 5/3)
    assert np.isclose(pts, (1 / 9, 5 / 3)).all(axis=1).any()
    assert (np.linalg.norm(np.diff(pts, axis=0), axis=1) <= 1 + 1e-12).all()
    assert atstar.smooth([(3, 4)]).tolist() == [[3.0, 4.0]]
    with pytest.raises(ValueError, match="not 8-adjacent"):
        atstar.smooth([(0, 0), (0, 2)])
    with pytest.raises(ValueError, match="empty"):
        atstar.smooth([])
    with pytest.raises(IndexError, match="outside the grid"):
        atstar.smooth([(0, 0), (0, 1)], free=np.ones((1, 1), bool))


def test_smooth_avoids_obstacles():
    path = [(4, 0), (3, 0), (2, 0), (1, 0), (0, 0), (0, 1), (0, 2), (0, 3), (0, 4)]
    free = np.ones((5, 5), bool)
    assert np.isclose(atstar.smooth(path), (0.5, 0.5)).all(axis=1).any()  # the curve cuts (1, 1)
    free[1, 1] = False
    pts = atstar.smooth(path, free)
    cells = np.floor(pts + 0.5).astype(int)
    assert free[cells[:, 0], cells[:, 1]].all()


@pytest.mark.parametrize("k", range(8))
def test_los_straight_paths(k):
    a = k * math.pi / 4
    pts = np.array([(20 + i * math.sin(a), 20 + i * math.cos(a)) for i in range(11)])
    p = atstar.los_point(pts, (20, 20), 4.0)
    assert math.hypot(p[0] - 20, p[1] - 20) == pytest.approx(4.0)
    assert abs(math.remainder(atstar.los_heading(pts, (20, 20), 4.0) - a, 2 * math.pi)) < 1e-9


def test_los_short_and_reentrant_paths():
    assert atstar.los_point([(0, 0), (1, 1)], (0, 0), 4.0) == (1.0, 1.0)
    assert atstar.los_point([(0, 0), (0, 5), (0, 0), (0, -9)], (0, 0), 4.0) == pytest.approx((0.0, 4.0))
    for bad in (0.0, -1.0, math.nan, math.inf):
        with pytest.raises(ValueError, match="lookahead"):
            atstar.los_point([(0, 0), (0, 5)], (0, 0), bad)
    with pytest.raises(ValueError, match="empty"):
        atstar.los_point(np.zeros((0, 2)), (0, 0), 4.0)


def test_connection_candidates():
    sk = np.zeros((11, 11), bool)
    sk[5, :] = True
    sk[:, 8] = True
    c = atstar.connection_candidates(sk, (5, 0), 4.0)
    assert c.dtype == np.int32 and c.tolist() == [[5, 4]]
    fork = np.zeros((21, 21), bool)
    for i in range(10):  # a Y: two branches leaving the robot at +-45 degrees
        fork[10 + i, i] = fork[10 - i, i] = True
    c = atstar.connection_candidates(fork, (10, 0), 4.0)
    assert len(c) == 2
    headings = [math.atan2(r - 10, col) for r, col in c]
    assert headings[0] < 0 < headings[1]  # sorted by heading


def fork_window():
    """Paper Figs. 3/5/12: an obstacle ahead, close enough that passages fork near the robot."""
    free = np.ones((50, 50), bool)
    free[19:32, 6:12] = False
    return free, (25, 0), (29, 49)


def test_fig12_connection_branch():
    free, start, goal = fork_window()
    astar_plan = atstar.AStarPlanner().plan(free, start, goal)
    assert astar_plan.branch == "astar" and astar_plan.heading > 0.5  # A* passes on the left (+row)
    prev = -0.7  # last cycle passed the obstacle on the right
    plan = atstar.ATStarPlanner().plan(free, start, goal, prev_heading=prev)
    assert plan.branch == "connection"
    assert_valid_path(free, plan.path, start, goal)
    assert plan.connection_point is not None and tuple(plan.connection_point) in map(tuple, plan.path.tolist())
    assert len(plan.candidates) >= 2 and plan.skeleton is not None and plan.skeleton.shape == free.shape
    change = abs(math.remainder(plan.heading - prev, 2 * math.pi))
    astar_change = abs(math.remainder(plan.astar_heading - prev, 2 * math.pi))
    assert astar_change > math.radians(30)
    assert change < astar_change
    assert plan.heading < 0  # it keeps to the right
    assert np.array_equal(plan.astar_path, astar_plan.path)
    assert plan.smoothed[0].tolist() == list(start) and np.allclose(plan.smoothed[-1], goal)
    assert set(plan.timings) == {"astar", "smoothing", "thinning", "candidates", "connection", "total"}
    assert plan.timings["total"] >= plan.timings["thinning"] > 0


def test_branches():
    free, start, goal = fork_window()
    at = atstar.ATStarPlanner()
    first = at.plan(free, start, goal)  # no previous heading: A* accepted
    assert first.branch == "astar" and first.skeleton is None and len(first.candidates) == 0
    near = at.plan(free, start, goal, prev_heading=first.heading + math.radians(20))
    assert near.branch == "astar"  # a change below the threshold keeps A*
    # beyond the threshold on the A* side: the candidate on that side is closer still
    steeper = at.plan(free, start, goal, prev_heading=first.heading + math.radians(60))
    assert steeper.branch == "connection" and steeper.heading > 0
    blocked = free.copy()
    blocked[:, 30] = False
    none = at.plan(blocked, start, goal, prev_heading=0.0)
    assert none.branch == "no_path" and none.path is None and none.heading is None and not none.found
    # open space: the skeleton's only crossing is the spur straight ahead, no
    # better than A*: fallback, with the A* path
    open_free = np.ones((50, 50), bool)
    open_plan = at.plan(open_free, (25, 0), (25, 49), prev_heading=1.2)
    assert open_plan.branch == "fallback" and open_plan.candidates.tolist() == [[25, 4]]
    assert np.array_equal(open_plan.path, atstar.astar(open_free, (25, 0), (25, 49)))
    assert atstar.AStarPlanner().plan(free, start, goal, prev_heading=-0.7).branch == "astar"


def test_random_windows_property():
    rng = np.random.default_rng(2024)
    at = atstar.ATStarPlanner()
    seen = set()
    for i in range(250):
        free = atstar.maps.random_obstacles((50, 50), rectangles=int(rng.integers(1, 8)), discs=int(rng.integers(0, 5)),
                                            max_size=14, seed=i)
        start = (25, 0)
        free[24:27, 0:2] = True
        goal = atstar.select_goal(free, start, (float(rng.uniform(-30, 80)), float(rng.uniform(20, 90))))
        if goal is None:
            continue
        prev = float(rng.uniform(-math.pi / 2, math.pi / 2))
        plan = at.plan(free, start, goal, prev_heading=prev)
        seen.add(plan.branch)
        if plan.branch == "no_path":
            assert atstar.astar(free, start, goal) is None
            continue
        assert_valid_path(free, plan.path, start, goal)
        if plan.branch != "fallback":
            change = abs(math.remainder(plan.heading - prev, 2 * math.pi))
            astar_change = abs(math.remainder(plan.astar_heading - prev, 2 * math.pi))
            assert change <= astar_change + 1e-12
    assert {"astar", "connection", "fallback"} <= seen


def test_vfh_planner():
    free = np.ones((21, 21), bool)
    plan = atstar.VFHPlanner().plan(free, (10, 0), (10, 20))
    assert plan.branch == "vfh" and plan.path is None and plan.heading == pytest.approx(math.radians(5))
    free[5:16, 4] = False
    plan = atstar.VFHPlanner().plan(free, (10, 0), (10, 20))
    assert abs(plan.heading) > math.radians(40) and plan.histogram.shape == (36,)
    boxed = np.zeros((21, 21), bool)
    boxed[10, 10] = True  # boxed in on every side
    assert atstar.VFHPlanner(threshold=0.5).plan(boxed, (10, 10), (10, 20)).branch == "no_path"


@pytest.mark.parametrize(
    ("make", "exc", "message"),
    [
        (lambda: atstar.ATStarPlanner(lookahead=0), ValueError, "lookahead: 0.0 must be > 0"),
        (lambda: atstar.ATStarPlanner(lookahead=-2), ValueError, "lookahead"),
        (lambda: atstar.ATStarPlanner(lookahead=math.nan), ValueError, "lookahead: nan is not finite"),
        (lambda: atstar.ATStarPlanner(heading_threshold=-0.1), ValueError, "heading_threshold"),
        (lambda: atstar.ATStarPlanner(heading_threshold="30"), TypeError, "heading_threshold: expected a real"),
        (lambda: atstar.AStarPlanner(lookahead=math.inf), ValueError, "lookahead"),
        (lambda: atstar.VFHPlanner(sector_deg=7), ValueError, "sector_deg"),
        (lambda: atstar.VFHPlanner(smoothing=1.5), TypeError, "smoothing"),
        (lambda: atstar.VFHPlanner(d_max=0), ValueError, "d_max"),
    ],
)
def test_bad_parameters(make, exc, message):
    with pytest.raises(exc, match=message):
        make()


def test_bad_plan_input():
    free, start, goal = fork_window()
    at = atstar.ATStarPlanner()
    with pytest.raises(ValueError, match="prev_heading: nan"):
        at.plan(free, start, goal, prev_heading=math.nan)
    with pytest.raises(IndexError, match="goal"):
        at.plan(free, start, (60, 0))
    with pytest.raises(ValueError, match="start .* is an obstacle"):
        at.plan(free, (20, 7), goal)
    assert "heading_threshold" in repr(at)
