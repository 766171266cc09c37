"""HysteresisPlanner and BiasedAStarPlanner: the path carried by odometry."""

from __future__ import annotations

import math

import numpy as np
import pytest

import atstar
import atstar.sim as sim
from atstar._baselines import carry_points
from atstar.frames import Window


def test_carry_points_follows_the_robot():
    w = Window()
    pts = np.array([[25.0, 10.0], [30.0, 20.0]])
    assert np.allclose(carry_points(pts, (0.0, 0.0, 0.0), w), pts)
    moved = carry_points(pts, (0.5, 0.0, 0.0), w)  # 0.5 m forward: 5 cells closer
    assert np.allclose(moved, pts - (0, 5))
    turned = carry_points(pts, (0.0, 0.0, math.pi / 2), w)  # turned left: what was ahead is now on the right
    xy = w.to_xy(turned)
    assert np.allclose(xy[:, 0], w.to_xy(pts)[:, 1], atol=1e-9) and np.allclose(xy[:, 1], -w.to_xy(pts)[:, 0])


def test_hysteresis_holds_then_replans():
    free = np.ones((50, 50), bool)
    free[19:32, 6:12] = False
    h = atstar.HysteresisPlanner()
    first = h.plan(free, (25, 0), (29, 49))
    assert first.branch == "astar" and first.path is not None
    held = h.plan(free, (25, 0), (29, 49), motion=(0.0, 0.0, 0.0))
    assert held.branch == "hold" and held.path is None and np.isclose(held.heading, first.heading, atol=0.2)
    moved_goal = h.plan(free, (25, 0), (10, 49), motion=(0.0, 0.0, 0.0))
    assert moved_goal.branch == "astar"  # the goal moved more than goal_tolerance
    blocked = free.copy()
    path_cells = np.floor(moved_goal.smoothed[len(moved_goal.smoothed) // 2] + 0.5).astype(int)
    blocked[path_cells[0] - 1 : path_cells[0] + 2, path_cells[1] - 1 : path_cells[1] + 2] = False
    again = h.plan(blocked, (25, 0), (10, 49), motion=(0.0, 0.0, 0.0))
    assert again.branch == "astar"  # the kept path was blocked
    assert h.plan(free, (25, 0), (10, 49)).branch == "astar"  # no odometry: nothing to carry
    with pytest.raises(ValueError, match="motion"):
        h.plan(free, (25, 0), (10, 49), motion=(0.0, math.nan, 0.0))
    with pytest.raises(TypeError, match="motion"):
        h.plan(free, (25, 0), (10, 49), motion="forward")


def test_biased_astar_prefers_the_previous_side():
    free = np.ones((50, 50), bool)
    free[19:32, 6:12] = False
    b = atstar.BiasedAStarPlanner(bias=2.0)
    first = b.plan(free, (25, 0), (29, 49))
    side = np.sign(first.heading)
    # the goal moves to the other side a little: plain A* flips, the history cost keeps the side
    plain = atstar.AStarPlanner().plan(free, (25, 0), (20, 49))
    biased = b.plan(free, (25, 0), (20, 49), motion=(0.0, 0.0, 0.0))
    assert np.sign(plain.heading) != side
    assert np.sign(biased.heading) == side
    with pytest.raises(ValueError, match="bias"):
        atstar.BiasedAStarPlanner(bias=-1)


@pytest.mark.parametrize("planner", ["hysteresis", "biased"])
def test_baselines_in_the_simulator(planner):
    run = sim.simulate("static", planner, seed=0)
    assert set(run.metrics) == set(sim.METRIC_KEYS) and run.metrics["path_length_m"] > 1
    branches = set(run.log["branch"])
    assert "astar" in branches
    if planner == "hysteresis":
        assert "hold" in branches
    again = sim.simulate("static", planner, seed=0)
    assert np.array_equal(again.log["robot_x"], run.log["robot_x"])
