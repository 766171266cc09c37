"""AT* improved (candidates on several radii, commitment) and the field's
anti-oscillation baselines: heading penalty, homotopy classes, VFH+."""

from __future__ import annotations

import math

import numpy as np
import pytest

import atstar
import atstar.sim as sim
from atstar._core import label_obstacles

ROBOT, GOAL = (25, 0), (25, 49)


def wall_ahead():
    w = np.ones((50, 50), bool)
    w[18:33, 10:16] = False  # a box straight ahead: passing left or right costs the same
    return w


def test_candidates_on_several_radii():
    w = wall_ahead()
    one = atstar.ATStarPlanner().plan(w, ROBOT, GOAL, prev_heading=0.9)
    many = atstar.ATStarPlanner(candidate_radii=(4, 8, 12)).plan(w, ROBOT, GOAL, prev_heading=0.9)
    assert [tuple(c) for c in one.candidates] == [(25, 4)]  # the paper's circle shows only the spur ahead
    radii = sorted({round(math.hypot(r - 25, c)) for r, c in many.candidates})
    assert radii == [4, 8, 12]
    assert many.connection_point[0] > 25 and many.heading > 0.8  # through the fork on the left, as last cycle
    assert abs(many.heading - 0.9) < abs(one.heading - 0.9)
    with pytest.raises(ValueError, match="candidate_radii"):
        atstar.ATStarPlanner(candidate_radii=())
    with pytest.raises(ValueError, match="candidate_radii"):
        atstar.ATStarPlanner(candidate_radii=(4, -1))


def test_commitment_keeps_the_side_until_astar_agrees():
    w = wall_ahead()
    free, kept = (atstar.ATStarPlanner(candidate_radii=(4, 8, 12), commitment=c) for c in (False, True))
    for p in (free, kept):
        first = p.plan(w, ROBOT, GOAL, prev_heading=0.9)
        assert first.branch == "connection" and first.connection_point[0] > 25  # left
    # next cycle the previous heading is nearly straight: uncommitted AT* takes the spur ahead,
    # committed AT* stays on the left
    assert free.plan(w, ROBOT, GOAL, prev_heading=0.3).connection_point == (25, 4)
    assert kept.plan(w, ROBOT, GOAL, prev_heading=0.3).connection_point[0] > 25
    # once the plain A* heading agrees (within the threshold), the commitment is forgotten
    a = kept.plan(w, ROBOT, GOAL, prev_heading=-0.7)
    assert a.branch == "astar"
    assert kept.plan(w, ROBOT, GOAL, prev_heading=0.3).connection_point == (25, 4)
    kept.reset()


def test_heading_penalty_keeps_the_previous_side():
    from test_heading_astar import turning

    w = wall_ahead()
    plain = atstar.AStarPlanner().plan(w, ROBOT, GOAL)
    for prev in (-0.8, 0.8):
        plan = atstar.HeadingPenaltyPlanner(weight=2.0).plan(w, ROBOT, GOAL, prev_heading=prev)
        assert math.copysign(1, plan.heading) == math.copysign(1, prev)  # the side the robot was heading for
        # it costs no more than plain A*'s path at the same price of turning
        assert atstar.path_length(plan.path) + 2.0 * turning(plan.path, prev) <= \
            atstar.path_length(plain.path) + 2.0 * turning(plain.path, prev) + 1e-9
        assert plan.path[0].tolist() == list(ROBOT) and plan.path[-1].tolist() == list(GOAL)
        assert np.array_equal(plan.astar_path, plain.path)
    assert np.array_equal(atstar.HeadingPenaltyPlanner(weight=0.0).plan(w, ROBOT, GOAL, prev_heading=0.8).path,
                          plain.path)
    assert atstar.HeadingPenaltyPlanner(weight=0.0).plan(w, ROBOT, GOAL, prev_heading=0.8).branch == "astar"
    with pytest.raises(ValueError, match="weight"):
        atstar.HeadingPenaltyPlanner(weight=-1)


def test_heading_penalty_prices_every_turn():
    # Issue 33: the old planner priced only the first move, so once that move was
    # taken every weight gave the same path. Now a larger weight straightens the
    # path all along: its turning after the first move never grows, and falls in
    # these seeded clutters.
    from test_heading_astar import turning

    total = {}
    for seed in range(5):
        rng = np.random.default_rng(seed)
        w = np.ones((50, 50), bool)
        for _ in range(12):
            r, c = rng.integers(0, 46, 2)
            w[r:r + 4, c:c + 3] = False
        goal = (12, 45)
        w[ROBOT] = w[goal] = True
        after_first = []
        for weight in (0.0, 0.25, 1.0, 4.0):
            path = atstar.HeadingPenaltyPlanner(weight=weight).plan(w, ROBOT, goal, prev_heading=0.0).path
            after_first.append(turning(path[1:], None))
        assert all(b <= a + 1e-9 for a, b in zip(after_first[:-1], after_first[1:])), (seed, after_first)
        total[seed] = after_first
    assert sum(t[-1] for t in total.values()) < sum(t[0] for t in total.values()) - 1.0


def test_homotopy_keeps_its_class_unless_another_is_clearly_cheaper():
    w = wall_ahead()
    h = atstar.HomotopyPlanner()
    first = h.plan(w, ROBOT, GOAL, prev_heading=None, motion=(0.0, 0.0, 0.0))
    side = math.copysign(1, first.heading)
    # the box shifts so that the other side becomes a little cheaper: the class is kept
    w2 = np.ones((50, 50), bool)
    w2[17 + (2 if side > 0 else -2): 32 + (2 if side > 0 else -2), 10:16] = False
    plain = atstar.AStarPlanner().plan(w2, ROBOT, GOAL)
    assert math.copysign(1, plain.heading) == -side  # plain A* flips
    kept = h.plan(w2, ROBOT, GOAL, motion=(0.0, 0.0, 0.0))
    assert kept.branch == "keep" and math.copysign(1, kept.heading) == side
    # much cheaper on the other side: it switches
    w3 = np.ones((50, 50), bool)
    w3[10 + (10 if side > 0 else -10): 40 + (10 if side > 0 else -10), 10:16] = False
    switched = h.plan(w3, ROBOT, GOAL, motion=(0.0, 0.0, 0.0))
    assert math.copysign(1, switched.heading) == -side
    # the blob vanishes: the class is dropped, the plan is plain A*
    h.plan(w, ROBOT, GOAL, motion=(0.0, 0.0, 0.0))
    assert h.plan(np.ones((50, 50), bool), ROBOT, GOAL, motion=(0.0, 0.0, 0.0)).heading == pytest.approx(0.0)


def test_atstar_with_a_cost_grid():
    w = wall_ahead()
    at = atstar.ATStarPlanner(candidate_radii=(4, 8, 12))
    bare = at.plan(w, ROBOT, GOAL, prev_heading=0.9)
    ones = at.plan(w, ROBOT, GOAL, prev_heading=0.9, cost=np.ones((50, 50)))
    assert ones.branch == bare.branch and ones.heading == pytest.approx(bare.heading, abs=1e-9)
    dear = np.ones((50, 50))
    dear[25:, :] = 4.0  # rows >= 25 dear: the plain path goes the other way
    plain = at.plan(w, ROBOT, GOAL, cost=dear)
    assert plain.branch == "astar" and (plain.path[1:-1, 0] < 25).all()
    with pytest.raises(ValueError, match="cost"):
        at.plan(w, ROBOT, GOAL, cost=np.zeros((50, 50)))
    with pytest.raises(ValueError, match="cost"):
        at.plan(w, ROBOT, GOAL, cost=np.ones((3, 3)))


def test_history_atstar_keeps_its_side_by_the_history_cost():
    from atstar._baselines import HistoryATStarPlanner

    w = wall_ahead()
    h = HistoryATStarPlanner(bias=2.0)
    first = h.plan(w, ROBOT, GOAL, prev_heading=None, motion=(0.0, 0.0, 0.0))
    assert first.branch == "astar"  # nothing carried yet: AT*'s plan
    side = math.copysign(1, first.heading)
    w2 = np.ones((50, 50), bool)
    w2[17 + (2 if side > 0 else -2): 32 + (2 if side > 0 else -2), 10:16] = False
    assert math.copysign(1, atstar.AStarPlanner().plan(w2, ROBOT, GOAL).heading) == -side  # plain A* flips
    kept = h.plan(w2, ROBOT, GOAL, prev_heading=None, motion=(0.0, 0.0, 0.0))
    assert math.copysign(1, kept.heading) == side  # the carried path's history cost keeps the side
    h.reset()
    assert math.copysign(1, h.plan(w2, ROBOT, GOAL, motion=(0.0, 0.0, 0.0)).heading) == -side  # forgotten
    run = [sim.simulate("static", HistoryATStarPlanner(), seed=3).metrics["max_heading_change_deg"] for _ in range(2)]
    assert run[0] == run[1]


def test_label_obstacles():
    g = np.ones((5, 6), bool)
    g[0, 0] = g[1, 1] = False  # diagonal neighbours: one blob
    g[3, 3:5] = False
    labels, n = label_obstacles(g)
    assert n == 2 and labels[0, 0] == labels[1, 1] == 1 and (labels[3, 3:5] == 2).all() and labels[2, 2] == 0


def test_vfh_plus_sees_only_its_field_of_view_and_keeps_its_valley():
    w = np.ones((50, 50), bool)
    w[:, 8] = False  # a wall across the whole view, 0.8 m ahead
    w[10:14, 8] = True  # a gap on the right
    w[36:40, 8] = True  # and on the left
    plan = atstar.VFHPlanner().plan(w, ROBOT, GOAL)
    assert plan.heading is not None and abs(plan.heading) <= math.pi / 2  # never into the unseen half-plane
    blind = np.zeros((50, 50), bool)
    blind[25, 0] = True
    assert atstar.VFHPlanner().plan(blind, ROBOT, GOAL).heading is None  # boxed in: no heading, not "behind"
    left = atstar.VFHPlanner().plan(w, ROBOT, GOAL, prev_heading=0.9).heading
    right = atstar.VFHPlanner().plan(w, ROBOT, GOAL, prev_heading=-0.9).heading
    assert left > 0 > right  # the last valley is kept when the goal is between them
    assert atstar.VFHPlanner(prev_weight=0.0).plan(w, ROBOT, GOAL, prev_heading=0.9).heading == pytest.approx(
        atstar.VFHPlanner(prev_weight=0.0).plan(w, ROBOT, GOAL, prev_heading=-0.9).heading)


@pytest.mark.parametrize("planner", ["heading_penalty", "homotopy", "vfh", "atstar", "atstar_paper"])
def test_every_planner_runs_in_the_simulator(planner):
    run = sim.simulate("static", planner, seed=1)
    assert run.metrics["cycles"] == 150 and run.metrics["collisions_at_fault"] == 0
    assert run.metrics["path_length_m"] > 3.0
