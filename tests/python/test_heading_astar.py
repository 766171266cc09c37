"""The heading-penalised A* (the field's rotation / change penalty) against an independent
Dijkstra over (cell, last move) states on seeded random grids; weight 0 against plain A*;
a larger weight never turns more; bad input."""

from __future__ import annotations

import heapq
import math

import numpy as np
import pytest

import atstar
from atstar._astar import heading_astar

MOVES = [(dr, dc) for dr in (-1, 0, 1) for dc in (-1, 0, 1) if (dr, dc) != (0, 0)]


def change(a, b):
    """|heading change| (rad) between two moves, from their cross and dot products."""
    return math.atan2(abs(a[0] * b[1] - a[1] * b[0]), a[0] * b[0] + a[1] * b[1])


def first_change(move, prev):
    if prev is None:
        return 0.0
    d = math.atan2(move[0], move[1]) - prev
    return abs(math.atan2(math.sin(d), math.cos(d)))


def walkable(free, r, c):
    return 0 <= r < free.shape[0] and 0 <= c < free.shape[1] and bool(free[r, c])


def oracle(free, start, goal, prev, weight, corner_cutting=False):
    """Least length + weight x turning over (cell, last move) states: plain Dijkstra."""
    best = {(start, None): 0.0}
    heap = [(0.0, start, -1)]
    while heap:
        d, cell, k = heapq.heappop(heap)
        if d > best.get((cell, k if k >= 0 else None), math.inf):
            continue
        if cell == goal:
            return d
        for j, (dr, dc) in enumerate(MOVES):
            r, c = cell[0] + dr, cell[1] + dc
            if not walkable(free, r, c):
                continue
            diag = dr != 0 and dc != 0
            if diag and not corner_cutting and not (walkable(free, cell[0] + dr, cell[1]) and
                                                    walkable(free, cell[0], cell[1] + dc)):
                continue
            turn = first_change((dr, dc), prev) if k < 0 else change(MOVES[k], (dr, dc))
            nd = d + (math.sqrt(2) if diag else 1.0) + weight * turn
            if nd < best.get(((r, c), j), math.inf):
                best[(r, c), j] = nd
                heapq.heappush(heap, (nd, (r, c), j))
    return math.inf


def turning(path, prev):
    steps = [tuple(int(v) for v in b - a) for a, b in zip(path[:-1], path[1:])]
    if not steps:
        return 0.0
    return first_change(steps[0], prev) + sum(change(a, b) for a, b in zip(steps[:-1], steps[1:]))


def valid(free, path, start, goal, corner_cutting=False):
    if path[0].tolist() != list(start) or path[-1].tolist() != list(goal):
        return False
    for a, b in zip(path[:-1], path[1:]):
        dr, dc = (int(v) for v in b - a)
        if max(abs(dr), abs(dc)) != 1 or not walkable(free, *b):
            return False
        if dr and dc and not corner_cutting and not (free[a[0] + dr, a[1]] and free[a[0], a[1] + dc]):
            return False
    return True


def random_case(rng, side=12):
    rows, cols = (int(v) for v in rng.integers(2, side, size=2))
    free = rng.random((rows, cols)) >= rng.uniform(0.0, 0.4)
    start = (int(rng.integers(rows)), int(rng.integers(cols)))
    goal = (int(rng.integers(rows)), int(rng.integers(cols)))
    free[start] = free[goal] = True
    return free, start, goal


def test_cost_is_optimal_against_dijkstra_over_states():
    rng = np.random.default_rng(33)
    reached = 0
    for trial in range(200):
        free, start, goal = random_case(rng)
        prev = None if trial % 4 == 0 else float(rng.uniform(-math.pi, math.pi))
        weight = float(rng.uniform(0.0, 5.0))
        cut = trial % 5 == 0
        ref = oracle(free, start, goal, prev, weight, cut)
        path = heading_astar(free, start, goal, prev, weight=weight, corner_cutting=cut)
        if math.isinf(ref):
            assert path is None
            continue
        reached += 1
        assert valid(free, path, start, goal, cut)
        assert atstar.path_length(path) + weight * turning(path, prev) == pytest.approx(ref, abs=1e-9)
    assert reached > 120


def test_weight_zero_costs_what_plain_astar_costs():
    rng = np.random.default_rng(34)
    for _ in range(150):
        free, start, goal = random_case(rng, 30)
        plain = atstar.astar(free, start, goal)
        path = heading_astar(free, start, goal, float(rng.uniform(-3, 3)), weight=0.0)
        assert (path is None) == (plain is None)
        if plain is not None:
            assert atstar.path_length(path) == pytest.approx(atstar.path_length(plain), abs=1e-9)


def test_a_larger_weight_never_turns_more():
    rng = np.random.default_rng(35)
    moved = 0
    for _ in range(80):
        free, start, goal = random_case(rng, 25)
        prev = float(rng.uniform(-math.pi, math.pi))
        last_turning, last_length = math.inf, 0.0
        for w in (0.0, 0.2, 0.5, 1.0, 2.0, 5.0):
            path = heading_astar(free, start, goal, prev, weight=w)
            if path is None:
                break
            t, n = turning(path, prev), atstar.path_length(path)
            assert t <= last_turning + 1e-9 and n >= last_length - 1e-9
            moved += t < last_turning - 1e-9 and last_turning < math.inf
            last_turning, last_length = t, n
    assert moved > 15


def test_one_turn_instead_of_a_staircase():
    free = np.ones((4, 10), bool)
    path = heading_astar(free, (0, 0), (3, 9), 0.0, weight=2.0)  # heading east
    assert path.tolist() == [[0, c] for c in range(7)] + [[1, 7], [2, 8], [3, 9]]
    # heading south-east: the diagonal moves first
    assert heading_astar(free, (0, 0), (3, 9), math.pi / 4, weight=2.0)[:4].tolist() == [[0, 0], [1, 1], [2, 2],
                                                                                          [3, 3]]
    assert heading_astar(free, (1, 1), (1, 1), 0.0).tolist() == [[1, 1]]
    blocked = np.ones((3, 5), bool)
    blocked[:, 2] = False
    assert heading_astar(blocked, (0, 0), (0, 4), 0.0) is None
    assert heading_astar(np.ones((20, 20), bool), (0, 0), (19, 19), 0.0, max_expansions=2) is None


def test_bad_input_names_the_argument():
    free = np.ones((3, 3), bool)
    free[0, 2] = False
    with pytest.raises(ValueError, match="weight"):
        heading_astar(free, (0, 0), (2, 2), 0.0, weight=-1.0)
    with pytest.raises(ValueError, match="prev_heading"):
        heading_astar(free, (0, 0), (2, 2), math.nan)
    with pytest.raises(ValueError, match=r"goal \(0, 2\) is an obstacle"):
        heading_astar(free, (0, 0), (0, 2), 0.0)
    with pytest.raises(IndexError, match="start"):
        heading_astar(free, (5, 0), (2, 2), 0.0)
    with pytest.raises(TypeError, match="weight"):
        heading_astar(free, (0, 0), (2, 2), 0.0, weight="1")
    with pytest.raises(ValueError, match="max_expansions"):
        heading_astar(free, (0, 0), (2, 2), 0.0, max_expansions=0)
