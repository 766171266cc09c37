"""PreparedGrid: a static map indexed once (jump table, components,
landmarks). Every search on it is optimal: the MovingAI scenario files and
scipy's Dijkstra are the oracles, as for the plain search."""

from __future__ import annotations

import threading

import numpy as np
import pytest
from conftest import MOVINGAI_MAPS, assert_valid_path, reference_costs

import atstar
from atstar import maps


@pytest.mark.parametrize("name", MOVINGAI_MAPS)
def test_every_scenario_is_optimal_on_a_prepared_map(movingai_dir, name):
    free = maps.load_movingai(movingai_dir / f"{name}.map")
    scenarios = maps.load_scenarios(movingai_dir / f"{name}.map.scen")
    prepared = atstar.PreparedGrid(free)
    assert prepared.shape == free.shape
    assert 1 <= len(prepared.landmarks) <= 8
    searcher = atstar.AStar()
    plain = atstar.AStar()
    ours = theirs = 0
    for s in scenarios:
        path = searcher.search(prepared, s.start, s.goal)
        assert path is not None, f"{name}: {s} reported unreachable"
        length = atstar.path_length(path)
        assert abs(length - s.optimal) <= 1e-5 * max(s.optimal, 1.0), f"{name}: {s}: {length} vs {s.optimal}"
        assert searcher.cost == pytest.approx(length, rel=1e-12)
        assert_valid_path(free, path, s.start, s.goal)
        plain.search(free, s.start, s.goal)
        ours += searcher.expansions
        theirs += plain.expansions
    # The landmark heuristic is at least as tight as octile: no more expansions over a whole file.
    assert ours <= theirs


@pytest.mark.parametrize("landmarks", [0, 1, 8])
@pytest.mark.parametrize("jump_cap", [2, 5, 32767])
def test_random_grids_match_dijkstra(landmarks, jump_cap):
    rng = np.random.default_rng(100 + landmarks * 7 + jump_cap)
    searcher = atstar.AStar()
    reached = unreachable = 0
    for _ in range(60):
        rows, cols = rng.integers(1, 40, size=2)
        free = rng.random((rows, cols)) >= rng.uniform(0.0, 0.45)
        start = (int(rng.integers(rows)), int(rng.integers(cols)))
        goal = (int(rng.integers(rows)), int(rng.integers(cols)))
        free[start] = free[goal] = True
        prepared = atstar.PreparedGrid(free, landmarks=landmarks, _jump_cap=jump_cap)
        ref = reference_costs(free, start)[goal]
        path = searcher.search(prepared, start, goal)
        if np.isinf(ref):
            unreachable += 1
            assert path is None and searcher.status == "unreachable"
            assert prepared.component(start) != prepared.component(goal)
            continue
        reached += 1
        assert prepared.component(start) == prepared.component(goal)
        assert_valid_path(free, path, start, goal)
        assert searcher.cost == pytest.approx(ref, rel=1e-12, abs=1e-12)
        back = atstar.astar(prepared, goal, start)
        assert atstar.path_length(back) == pytest.approx(ref, rel=1e-12, abs=1e-12)
    assert reached > 20 and unreachable > 3


def test_other_modes_and_costs_use_the_copy():
    rng = np.random.default_rng(9)
    free = rng.random((30, 35)) >= 0.25
    free[0, 0] = free[29, 34] = True
    prepared = atstar.PreparedGrid(free, landmarks=2)
    cost = 1.0 + rng.random(free.shape) * 3
    for kw in ({"diagonal": False}, {"corner_cutting": True}, {"cost": cost}, {}):
        a = atstar.astar(free, (0, 0), (29, 34), **kw)
        b = atstar.astar(prepared, (0, 0), (29, 34), **kw)
        if a is None:
            assert b is None
            continue
        if kw:  # the same search on the same cells: the same path
            np.testing.assert_array_equal(a, b)
        else:
            assert atstar.path_length(a) == pytest.approx(atstar.path_length(b), rel=1e-12)


def test_the_copy_is_independent_of_the_array():
    free = np.ones((10, 10), dtype=bool)
    prepared = atstar.PreparedGrid(free)
    free[:, 5] = False  # later changes do not reach the prepared copy
    assert atstar.astar(free, (0, 0), (0, 9)) is None
    assert atstar.astar(prepared, (0, 0), (0, 9)) is not None
    assert prepared.free.all() and prepared.free.dtype == np.bool_


def test_properties_and_repr():
    free = np.zeros((6, 8), dtype=np.uint8)
    free[:, :3] = 1
    free[:, 5:] = 1
    prepared = atstar.PreparedGrid(free, landmarks=3)
    assert prepared.components == 2
    assert prepared.component((0, 0)) == prepared.component((5, 2)) != prepared.component((0, 7))
    assert prepared.component((0, 4)) == -1
    lm = prepared.landmarks
    assert lm.dtype == np.int32 and lm.shape == (3, 2)
    assert all(free[r, c] for r, c in lm)
    assert prepared.nbytes == 48 * (21 + 8 * 3) + 3 * 8
    assert "PreparedGrid(shape=(6, 8), landmarks=3, components=2" in repr(prepared)
    assert len(atstar.PreparedGrid(free, landmarks=0).landmarks) == 0
    tiny = atstar.PreparedGrid(np.ones((1, 2), dtype=bool), landmarks=8)
    assert len(tiny.landmarks) == 2  # no more landmarks than cells


def test_bad_input():
    free = np.ones((5, 5), dtype=bool)
    free[2, 2] = False
    with pytest.raises(ValueError, match="landmarks"):
        atstar.PreparedGrid(free, landmarks=65)
    with pytest.raises(ValueError, match="landmarks"):
        atstar.PreparedGrid(free, landmarks=-1)
    with pytest.raises(TypeError, match="landmarks"):
        atstar.PreparedGrid(free, landmarks=2.5)
    with pytest.raises(TypeError, match="landmarks"):
        atstar.PreparedGrid(free, landmarks=True)
    with pytest.raises(ValueError, match="free"):
        atstar.PreparedGrid(np.ones(5))
    with pytest.raises(ValueError, match="empty"):
        atstar.PreparedGrid(np.ones((0, 4)))
    prepared = atstar.PreparedGrid(free)
    with pytest.raises(ValueError, match="start"):
        atstar.astar(prepared, (2, 2), (0, 0))
    with pytest.raises(IndexError, match="goal"):
        atstar.AStar().search(prepared, (0, 0), (5, 0))
    with pytest.raises(ValueError, match="cost"):
        atstar.astar(prepared, (0, 0), (4, 4), cost=np.ones((4, 4)))
    with pytest.raises(IndexError, match="outside"):
        prepared.component((9, 9))
    assert atstar.astar(prepared, (0, 0), (0, 0)).tolist() == [[0, 0]]


def test_pickles_as_map_and_options():
    import pickle

    rng = np.random.default_rng(12)
    free = rng.random((40, 50)) >= 0.3
    free[0, 0] = free[39, 49] = True
    prepared = atstar.PreparedGrid(free, landmarks=3)
    again = pickle.loads(pickle.dumps(prepared))
    assert again.shape == prepared.shape and again.nbytes == prepared.nbytes
    np.testing.assert_array_equal(again.landmarks, prepared.landmarks)
    a, b = atstar.astar(prepared, (0, 0), (39, 49)), atstar.astar(again, (0, 0), (39, 49))
    assert (a is None and b is None) or np.array_equal(a, b)


def test_shared_between_threads():
    rng = np.random.default_rng(4)
    free = rng.random((200, 200)) >= 0.2
    cells = np.argwhere(free)
    queries = [tuple(map(tuple, cells[rng.integers(len(cells), size=2)])) for _ in range(80)]
    prepared = atstar.PreparedGrid(free)
    serial = [atstar.astar(prepared, s, g) for s, g in queries]
    results: dict[int, list] = {}

    def work(k):
        searcher = atstar.AStar()
        results[k] = [searcher.search(prepared, s, g) for s, g in queries]

    threads = [threading.Thread(target=work, args=(k,)) for k in range(4)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for k in range(4):
        for a, b in zip(serial, results[k]):
            assert (a is None and b is None) or np.array_equal(a, b)
