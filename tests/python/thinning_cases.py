"""Seeded map families for the thinning tests and measurements."""

from __future__ import annotations

import numpy as np

from atstar import maps


def random_map(rng: np.random.Generator, index: int) -> np.ndarray:
    """One seeded map of a family chosen by ``index`` (sizes 1x1 to 300x300)."""
    family = index % 8
    if index < 8:  # the degenerate shapes first
        special = [
            np.ones((1, 1), bool),
            np.zeros((1, 1), bool),
            np.ones((1, 17), bool),
            np.ones((23, 1), bool),
            np.ones((40, 60), bool),
            np.zeros((31, 29), bool),
            np.ones((2, 2), bool),
            np.ones((300, 300), bool),
        ]
        return special[index]
    rows, cols = (int(v) for v in rng.integers(1, 301, size=2))
    if family in (0, 1, 2):  # noise, densities 0-90 %
        return rng.random((rows, cols)) >= rng.uniform(0.0, 0.9)
    if family in (3, 4):  # rectangles and discs
        n = int(rng.integers(0, 60))
        return maps.random_obstacles(
            (rows, cols), rectangles=n, discs=n // 2, max_size=int(rng.integers(2, 40)), seed=int(rng.integers(1 << 30))
        )
    if family in (5, 6):  # mazes; corridor 1 gives one-cell corridors
        return maps.maze(
            (rows, cols), corridor=int(rng.integers(1, 5)), wall=int(rng.integers(1, 3)), seed=int(rng.integers(1 << 30))
        )
    # rectangles carved out of a blocked map: rooms and corridors of every width
    free = np.zeros((rows, cols), bool)
    for _ in range(int(rng.integers(1, 25))):
        r, c = rng.integers(0, rows), rng.integers(0, cols)
        h, w = rng.integers(1, max(2, rows // 2)), rng.integers(1, max(2, cols // 2))
        free[r : r + h, c : c + w] = True
    return free


def _pick_keep(rng: np.random.Generator, free: np.ndarray, kind: str) -> tuple[int, int]:
    rows, cols = free.shape
    if kind == "corner":
        return (int(rng.choice([0, rows - 1])), int(rng.choice([0, cols - 1])))
    if kind == "edge":
        if rng.random() < 0.5:
            return (int(rng.choice([0, rows - 1])), int(rng.integers(1, max(2, cols - 1))))
        return (int(rng.integers(1, max(2, rows - 1))), int(rng.choice([0, cols - 1])))
    if kind == "beside":  # a walkable cell next to an obstacle
        padded = np.pad(free, 1, constant_values=True)
        near = np.zeros_like(free)
        for dr in (-1, 0, 1):
            for dc in (-1, 0, 1):
                near |= ~padded[1 + dr : 1 + dr + rows, 1 + dc : 1 + dc + cols]
        cand = np.argwhere(free & near)
        if len(cand):
            r, c = cand[int(rng.integers(len(cand)))]
            return (int(r), int(c))
    return (int(rng.integers(rows)), int(rng.integers(cols)))


def connectivity_trial(rng: np.random.Generator):
    """One seeded trial: a random map and two kept cells.

    Returns ``(free, keep, same_component, joined)``: whether the two kept cells
    lie in one 8-connected component of the modified walkable area, and
    whether their protected cells are joined through the skeleton.
    """
    from scipy import ndimage

    import atstar

    rows, cols = (int(v) for v in rng.integers(12, 70, size=2))
    family = int(rng.integers(3))
    if family == 0:
        n = int(rng.integers(1, 20))
        free = maps.random_obstacles((rows, cols), rectangles=n, discs=n // 2, max_size=12, seed=int(rng.integers(1 << 30)))
    elif family == 1:
        free = rng.random((rows, cols)) >= rng.uniform(0.0, 0.55)
    else:
        free = maps.maze((rows, cols), corridor=int(rng.integers(1, 4)), seed=int(rng.integers(1 << 30)))
    kinds = ["corner", "edge", "inner", "beside"]
    p = _pick_keep(rng, free, kinds[int(rng.integers(4))])
    if rng.random() < 0.2:  # two kept cells close together
        q = (min(rows - 1, max(0, p[0] + int(rng.integers(-3, 4)))), min(cols - 1, max(0, p[1] + int(rng.integers(-3, 4)))))
    else:
        q = _pick_keep(rng, free, kinds[int(rng.integers(4))])
    keep = [p, q]
    walkable, protected = atstar.keep_modification(free, keep)
    skeleton = atstar.thin(free, keep)
    eight = np.ones((3, 3), bool)
    area, _ = ndimage.label(walkable, structure=eight)
    skel, _ = ndimage.label(skeleton, structure=eight)

    def marks(cell: tuple[int, int], labels: np.ndarray) -> set[int]:
        single = np.zeros_like(free)
        single[cell] = True
        _, prot = atstar.keep_modification(np.ones_like(free), [cell])
        mask = protected & (prot | single)
        return {int(v) for v in labels[mask] if v}

    same = bool(marks(p, area) & marks(q, area))
    joined = bool(marks(p, skel) & marks(q, skel))
    return free, keep, same, joined
