"""Shared fixtures: the data folders outside the repository (MovingAI maps, ETH BIWI
pedestrians: shared_data.py, $ATSTAR_MOVINGAI and $ATSTAR_PEDESTRIANS) and an
independent shortest-path oracle (scipy's Dijkstra on the same neighbour graph)."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from shared_data import MOVINGAI, PEDESTRIANS, REPO

__all__ = ["MOVINGAI", "PEDESTRIANS", "REPO", "needs_pedestrians"]

MOVINGAI_MAPS = [
    "arena",
    "den312d",
    "lak303d",
    "brc202d",
    "ost100d",
    "Boston_0_512",
    "maze512-1-0",
    "8room_000",
    "random512-10-0",
]


@pytest.fixture(scope="session")
def movingai_dir() -> Path:
    if not (MOVINGAI / "arena.map").is_file():
        pytest.skip(
            f"MovingAI benchmark maps not found in {MOVINGAI}: they are read from ../shared/benchdata/movingai "
            "beside the checkout (or set ATSTAR_MOVINGAI)"
        )
    return MOVINGAI


#: For the tests that read the real ETH BIWI pedestrian files (tests/python/test_scenarios.py).
needs_pedestrians = pytest.mark.skipif(
    not (PEDESTRIANS / "biwi_hotel.txt").is_file() or not (PEDESTRIANS / "biwi_eth.txt").is_file(),
    reason=f"ETH BIWI pedestrian files (biwi_hotel.txt, biwi_eth.txt) not found in {PEDESTRIANS}: they are read "
    "from ../shared/pedestrians beside the checkout (or set ATSTAR_PEDESTRIANS); see docs/contributing/testing.md",
)


def neighbour_graph(free, *, diagonal=True, corner_cutting=False, cost=None):
    """Sparse directed graph of legal moves; edge weight = step length x cost of the cell entered."""
    from scipy.sparse import csr_matrix

    free = np.asarray(free, dtype=bool)
    rows, cols = free.shape
    idx = np.arange(rows * cols).reshape(rows, cols)
    mult = np.ones((rows, cols)) if cost is None else np.asarray(cost, dtype=float)
    moves = [(-1, 0), (1, 0), (0, -1), (0, 1)]
    if diagonal:
        moves += [(-1, -1), (-1, 1), (1, -1), (1, 1)]
    src, dst, w = [], [], []
    padded = np.zeros((rows + 2, cols + 2), dtype=bool)
    padded[1:-1, 1:-1] = free

    def shifted(dr, dc):
        return padded[1 + dr : 1 + dr + rows, 1 + dc : 1 + dc + cols]

    for dr, dc in moves:
        ok = free & shifted(dr, dc)
        if dr and dc and not corner_cutting:
            ok &= shifted(dr, 0) & shifted(0, dc)
        r, c = np.nonzero(ok)
        src.append(idx[r, c])
        dst.append(idx[r + dr, c + dc])
        w.append((math.sqrt(2.0) if dr and dc else 1.0) * mult[r + dr, c + dc])
    n = rows * cols
    return csr_matrix((np.concatenate(w), (np.concatenate(src), np.concatenate(dst))), shape=(n, n))


def reference_costs(free, start, **kw):
    """Optimal cost from ``start`` to every cell (inf where unreachable)."""
    from scipy.sparse.csgraph import dijkstra

    free = np.asarray(free, dtype=bool)
    graph = neighbour_graph(free, **kw)
    dist = dijkstra(graph, directed=True, indices=start[0] * free.shape[1] + start[1])
    return dist.reshape(free.shape)


def assert_valid_path(free, path, start, goal, *, diagonal=True, corner_cutting=False):
    """start..goal, walkable cells, adjacent steps, no corner cut (unless allowed)."""
    free = np.asarray(free, dtype=bool)
    path = np.asarray(path)
    assert path.ndim == 2 and path.shape[1] == 2 and path.dtype == np.int32
    assert tuple(path[0]) == tuple(start) and tuple(path[-1]) == tuple(goal)
    assert free[path[:, 0], path[:, 1]].all(), "path enters an obstacle"
    d = np.diff(path.astype(np.int64), axis=0)
    assert (np.abs(d) <= 1).all() and (np.abs(d).sum(axis=1) > 0).all(), "non-adjacent step"
    diag = (d[:, 0] != 0) & (d[:, 1] != 0)
    if not diagonal:
        assert not diag.any(), "diagonal step in 4-connected mode"
    elif not corner_cutting and diag.any():
        p = path[:-1][diag]
        dd = d[diag]
        assert free[p[:, 0] + dd[:, 0], p[:, 1]].all() and free[p[:, 0], p[:, 1] + dd[:, 1]].all(), "corner cut"
