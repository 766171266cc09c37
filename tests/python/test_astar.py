"""atstar.astar / atstar.AStar / atstar.path_length: behaviour and errors."""

from __future__ import annotations

import math
import threading

import numpy as np
import pytest
from conftest import assert_valid_path

import atstar
from atstar import _core
from atstar._convert import as_free_grid

SQRT2 = math.sqrt(2.0)


def grid(*rows: str) -> np.ndarray:
    return np.array([[ch != "#" for ch in row] for row in rows], dtype=bool)


def test_straight_and_diagonal_paths():
    free = np.ones((5, 5), dtype=bool)
    path = atstar.astar(free, (0, 0), (4, 4))
    assert path.dtype == np.int32 and path.shape == (5, 2)
    assert path.tolist() == [[0, 0], [1, 1], [2, 2], [3, 3], [4, 4]]
    assert atstar.path_length(path) == pytest.approx(4 * SQRT2)
    path4 = atstar.astar(free, (0, 0), (4, 4), diagonal=False)
    assert len(path4) == 9
    assert_valid_path(free, path4, (0, 0), (4, 4), diagonal=False)


def test_detour_and_corner_rule():
    free = grid(
        ".......",
        "...#...",
        "...#...",
        "...#...",
        ".......",
    )
    path = atstar.astar(free, (2, 0), (2, 6))
    assert_valid_path(free, path, (2, 0), (2, 6))
    assert atstar.path_length(path) == pytest.approx(4 * SQRT2 + 2)
    pinch = grid(".#", "#.")
    assert atstar.astar(pinch, (0, 0), (1, 1)) is None
    cut = atstar.astar(pinch, (0, 0), (1, 1), corner_cutting=True)
    assert cut.tolist() == [[0, 0], [1, 1]]


def test_unreachable_is_none_not_error():
    free = grid("..#..", "..#..")
    assert atstar.astar(free, (0, 0), (1, 4)) is None
    a = atstar.AStar()
    assert a.search(free, (0, 0), (1, 4)) is None
    assert a.cost is None


def test_start_equals_goal():
    path = atstar.astar(np.ones((3, 3), dtype=np.uint8), (1, 1), (1, 1))
    assert path.tolist() == [[1, 1]]
    assert atstar.path_length(path) == 0.0


def test_cost_multipliers():
    free = np.ones((3, 3), dtype=bool)
    cost = np.ones((3, 3))
    cost[1, 1] = 10.0
    cost[2, 1] = 2.0
    path = atstar.astar(free, (1, 0), (1, 2), cost=cost)
    assert path.tolist() == [[1, 0], [0, 1], [1, 2]]
    # float32 and integer multipliers are accepted too
    assert atstar.astar(free, (1, 0), (1, 2), cost=cost.astype(np.float32)).tolist() == path.tolist()
    assert atstar.astar(free, (1, 0), (1, 2), cost=cost.astype(int)).tolist() == path.tolist()


def test_accepts_any_array_like_and_numpy_integers():
    lists = [[1, 1, 1], [0, 0, 1], [1, 1, 1]]
    expected = [[0, 0], [0, 1], [0, 2], [1, 2], [2, 2], [2, 1], [2, 0]]  # no corner cut past (1, 1)
    assert atstar.astar(lists, (0, 0), (2, 0)).tolist() == expected
    assert atstar.astar(np.array(lists, dtype=np.int64), [0, 0], np.array([2, 0])).tolist() == expected
    assert atstar.astar(np.array(lists, dtype=float), (np.int64(0), np.int32(0)), (2, 0)).tolist() == expected
    fortran = np.asfortranarray(np.array(lists, dtype=bool))
    assert atstar.astar(fortran, (0, 0), (2, 0)).tolist() == expected
    view = np.array(lists, dtype=bool)[::-1][::-1]
    assert atstar.astar(view, (0, 0), (2, 0)).tolist() == expected
    padded = np.ones((3, 8), dtype=bool)
    padded[:, :3] = lists
    assert atstar.astar(padded[:, :3], (0, 0), (2, 0)).tolist() == expected


def test_contiguous_bool_and_uint8_are_not_copied():
    for dtype in (bool, np.uint8):
        a = np.ones((4, 6), dtype=dtype)
        assert as_free_grid(a) is a
    # the binding itself refuses what it would have to copy
    with pytest.raises(TypeError, match="bool or uint8"):
        _core.astar(np.ones((3, 3), dtype=np.int64), 0, 0, 1, 1, True, False, None, 0)
    with pytest.raises(TypeError, match="contiguous"):
        _core.astar(np.ones((3, 6), dtype=bool)[:, ::2], 0, 0, 1, 1, True, False, None, 0)


@pytest.mark.parametrize(
    ("free", "start", "goal", "kwargs", "exc", "message"),
    [
        (np.ones(5, dtype=bool), (0, 0), (0, 1), {}, ValueError, r"free: expected a 2-D grid .* shape \(5,\)"),
        (np.ones((2, 2, 2), dtype=bool), (0, 0), (0, 1), {}, ValueError, "free: expected a 2-D grid"),
        (np.ones((0, 3), dtype=bool), (0, 0), (0, 1), {}, ValueError, r"free: grid is empty \(shape \(0, 3\)\)"),
        (np.ones((3, 3), dtype=complex), (0, 0), (0, 1), {}, TypeError, "free: dtype complex128 is not supported"),
        (np.array([[object()]]), (0, 0), (0, 0), {}, TypeError, "free: dtype object"),
        ([[1, 1], [1]], (0, 0), (0, 1), {}, ValueError, "free: cannot read list"),
        (np.array([[1.0, np.nan]]), (0, 0), (0, 0), {}, ValueError, r"free: value nan at cell \(0, 1\)"),
        (np.ones((3, 3)), (3, 0), (0, 1), {}, IndexError, r"start \(3, 0\) is outside the grid of shape 3x3"),
        (np.ones((3, 3)), (0, 0), (0, -1), {}, IndexError, r"goal \(0, -1\) is outside the grid"),
        (np.ones((3, 3)), (0, 0), (2**40, 0), {}, IndexError, "goal .* is outside the grid"),
        (grid("#.."), (0, 0), (0, 2), {}, ValueError, r"start \(0, 0\) is an obstacle cell"),
        (grid("..#"), (0, 0), (0, 2), {}, ValueError, r"goal \(0, 2\) is an obstacle cell"),
        (np.ones((3, 3)), (0.0, 0), (0, 1), {}, TypeError, "start: coordinates must be integers"),
        (np.ones((3, 3)), (True, 0), (0, 1), {}, TypeError, "start: coordinates must be integers, got the bool"),
        (np.ones((3, 3)), (0, 0, 0), (0, 1), {}, ValueError, r"start: expected a \(row, col\) pair, got 3 values"),
        (np.ones((3, 3)), 5, (0, 1), {}, TypeError, r"start: expected a \(row, col\) pair"),
        (np.ones((3, 3)), "ab", (0, 1), {}, TypeError, r"start: expected a \(row, col\) pair"),
        (np.ones((3, 3)), (0, 0), (0, 1), {"cost": np.ones((2, 3))}, ValueError, r"cost: shape \(2, 3\) differs"),
        (np.ones((3, 3)), (0, 0), (0, 1), {"cost": np.full((3, 3), 0.5)}, ValueError, "not a finite multiplier >= 1"),
        (np.ones((3, 3)), (0, 0), (0, 1), {"cost": np.full((3, 3), np.nan)}, ValueError, "cost: value nan"),
        (np.ones((3, 3)), (0, 0), (0, 1), {"cost": np.full((3, 3), np.inf)}, ValueError, "cost: value inf"),
        (np.ones((3, 3)), (0, 0), (0, 1), {"cost": np.ones((3, 3), complex)}, TypeError, "cost: dtype complex"),
        (np.ones((3, 3)), (0, 0), (0, 1), {"diagonal": "yes"}, TypeError, "diagonal: expected True or False"),
        (np.ones((3, 3)), (0, 0), (0, 1), {"corner_cutting": 1}, TypeError, "corner_cutting: expected True"),
    ],
)
def test_bad_input_gets_a_clear_error(free, start, goal, kwargs, exc, message):
    with pytest.raises(exc, match=message):
        atstar.astar(free, start, goal, **kwargs)
    if set(kwargs) <= {"cost"}:
        with pytest.raises(exc, match=message):
            atstar.AStar().search(free, start, goal, **kwargs)


def test_class_keeps_statistics():
    rng = np.random.default_rng(3)
    free = rng.random((40, 40)) > 0.2
    free[0, 0] = free[39, 39] = True
    a = atstar.AStar()
    assert a.queries == 0 and a.expansions == 0 and a.cost is None
    p1 = a.search(free, (0, 0), (39, 39))
    assert p1 is not None
    e1 = a.expansions
    assert e1 > 0 and a.cost == pytest.approx(atstar.path_length(p1))
    p2 = a(free, (0, 0), (39, 39))
    assert np.array_equal(p1, p2) and a.expansions == e1
    assert a.queries == 2 and a.total_expansions == 2 * e1
    plain = atstar.AStar(jump_points=False)
    p3 = plain.search(free, (0, 0), (39, 39))
    assert plain.cost == pytest.approx(a.cost)
    assert atstar.path_length(p3) == pytest.approx(atstar.path_length(p1))
    assert plain.expansions > e1  # JPS expands jump points only
    assert "queries=2" in repr(a)
    four = atstar.AStar(diagonal=False)
    assert not four.diagonal and four.jump_points and not four.corner_cutting


def test_path_length():
    assert atstar.path_length([(0, 0), (1, 1), (1, 2)]) == pytest.approx(1 + SQRT2)
    assert atstar.path_length(np.zeros((0, 2), dtype=np.int32)) == 0.0
    assert atstar.path_length([]) == 0.0
    with pytest.raises(ValueError, match="not 8-adjacent"):
        atstar.path_length([(0, 0), (0, 2)])
    with pytest.raises(ValueError, match="not 8-adjacent"):
        atstar.path_length([(0, 0), (0, 0)])
    with pytest.raises(ValueError, match=r"shape \(k, 2\)"):
        atstar.path_length([1, 2, 3])
    with pytest.raises(TypeError, match="path: expected"):
        atstar.path_length(None)
    with pytest.raises(TypeError, match="cells must be integers"):
        atstar.path_length([(0.5, 0.0), (1.0, 1.0)])


def test_threads_search_in_parallel_and_match_serial():
    rng = np.random.default_rng(11)
    grids = []
    for _ in range(8):
        g = rng.random((120, 120)) > 0.3
        g[0, 0] = g[-1, -1] = True
        grids.append(g)
    serial = [atstar.astar(g, (0, 0), (119, 119)) for g in grids]
    results: list = [None] * len(grids)

    def work(i):
        a = atstar.AStar()
        for _ in range(20):
            results[i] = a.search(grids[i], (0, 0), (119, 119))

    threads = [threading.Thread(target=work, args=(i,)) for i in range(len(grids))]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for s, r in zip(serial, results):
        assert (s is None and r is None) or np.array_equal(s, r)
