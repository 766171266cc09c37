"""A* against an independent oracle (scipy Dijkstra) on seeded random grids."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import assert_valid_path, reference_costs

import atstar

MODES = [
    pytest.param({"diagonal": True, "corner_cutting": False}, id="octile"),
    pytest.param({"diagonal": True, "corner_cutting": True}, id="octile-corner-cutting"),
    pytest.param({"diagonal": False, "corner_cutting": False}, id="4-connected"),
]


def random_case(rng, max_side=48):
    rows, cols = rng.integers(1, max_side, size=2)
    density = rng.uniform(0.0, 0.45)
    free = rng.random((rows, cols)) >= density
    start = (int(rng.integers(rows)), int(rng.integers(cols)))
    goal = (int(rng.integers(rows)), int(rng.integers(cols)))
    free[start] = free[goal] = True
    return free, start, goal


@pytest.mark.parametrize("mode", MODES)
def test_cost_equals_dijkstra_and_reverse(mode):
    rng = np.random.default_rng(1234)
    searcher = atstar.AStar(**mode)
    plain = atstar.AStar(**mode, jump_points=False)
    reached = unreachable = 0
    for _ in range(250):
        free, start, goal = random_case(rng)
        ref = reference_costs(free, start, **mode)[goal]
        path = searcher.search(free, start, goal)
        if np.isinf(ref):
            unreachable += 1
            assert path is None
            assert atstar.astar(free, goal, start, **mode) is None
            continue
        reached += 1
        assert_valid_path(free, path, start, goal, **mode)
        assert searcher.cost == pytest.approx(ref, rel=1e-12, abs=1e-12)
        assert atstar.path_length(path) == pytest.approx(ref, rel=1e-12, abs=1e-12)
        back = atstar.astar(free, goal, start, **mode)
        assert atstar.path_length(back) == pytest.approx(ref, rel=1e-12, abs=1e-12)
        plain.search(free, start, goal)
        assert plain.cost == pytest.approx(ref, rel=1e-12, abs=1e-12)
    assert reached > 100 and unreachable > 10  # both outcomes were exercised


def test_four_connected_is_the_manhattan_optimum_on_open_grids():
    rng = np.random.default_rng(5)
    for _ in range(50):
        rows, cols = rng.integers(1, 30, size=2)
        free = np.ones((rows, cols), dtype=bool)
        s = (int(rng.integers(rows)), int(rng.integers(cols)))
        g = (int(rng.integers(rows)), int(rng.integers(cols)))
        path = atstar.astar(free, s, g, diagonal=False)
        assert len(path) - 1 == abs(s[0] - g[0]) + abs(s[1] - g[1])


@pytest.mark.parametrize("mode", MODES)
def test_cost_multipliers_match_weighted_dijkstra(mode):
    rng = np.random.default_rng(99)
    searcher = atstar.AStar(**mode)
    checked = 0
    for _ in range(150):
        free, start, goal = random_case(rng, max_side=36)
        cost = rng.uniform(1.0, 5.0, size=free.shape)
        cost[rng.random(free.shape) < 0.5] = 1.0
        ref = reference_costs(free, start, cost=cost, **mode)[goal]
        path = searcher.search(free, start, goal, cost=cost)
        if np.isinf(ref):
            assert path is None
            continue
        checked += 1
        assert_valid_path(free, path, start, goal, **mode)
        assert searcher.cost == pytest.approx(ref, rel=1e-9)
        # the reported cost is the path's own weighted cost
        d = np.abs(np.diff(path, axis=0)).sum(axis=1)
        steps = np.where(d == 2, np.sqrt(2.0), 1.0)
        assert float((steps * cost[path[1:, 0], path[1:, 1]]).sum()) == pytest.approx(ref, rel=1e-9)
    assert checked > 60


def test_all_ones_cost_grid_equals_uniform():
    rng = np.random.default_rng(8)
    for _ in range(60):
        free, start, goal = random_case(rng)
        uniform = atstar.astar(free, start, goal)
        weighted = atstar.astar(free, start, goal, cost=np.ones(free.shape))
        if uniform is None:
            assert weighted is None
        else:
            assert atstar.path_length(weighted) == pytest.approx(atstar.path_length(uniform), rel=1e-12)


def test_one_cell_wide_grids():
    for n in (1, 2, 17):
        row = np.ones((1, n), dtype=bool)
        assert len(atstar.astar(row, (0, 0), (0, n - 1))) == n
        col = np.ones((n, 1), dtype=bool)
        assert len(atstar.astar(col, (n - 1, 0), (0, 0))) == n


def test_deterministic():
    rng = np.random.default_rng(77)
    free = rng.random((200, 200)) > 0.2
    free[0, 0] = free[-1, -1] = True
    first = atstar.astar(free, (0, 0), (199, 199))
    for _ in range(3):
        assert np.array_equal(atstar.astar(free, (0, 0), (199, 199)), first)
        assert np.array_equal(atstar.AStar().search(free.copy(), (0, 0), (199, 199)), first)
