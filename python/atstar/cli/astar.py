"""``atstar astar``: grid A* in every mode on an embedded, seeded map."""

from __future__ import annotations

import argparse
import json
import os
import time
from typing import Any

from .._files import open_replacing
from ._common import writable_dir


def _time_us(fn: Any, repeat: int = 20) -> float:
    best = float("inf")
    for _ in range(repeat):
        t0 = time.perf_counter_ns()
        fn()
        best = min(best, time.perf_counter_ns() - t0)
    return best / 1000.0


def _astar_demo(args: argparse.Namespace) -> int:
    """Plan across an embedded, seeded obstacle map in every A* mode and draw the paths."""
    from .. import __version__, maps
    from .._astar import AStar, PreparedGrid, path_length
    from ..plot import save_map

    writable_dir(args.out)
    free = maps.random_obstacles((128, 192), seed=args.seed)
    start, goal = (64, 2), (64, 189)
    free[start] = free[goal] = True
    t0 = time.perf_counter()
    prepared = PreparedGrid(free)
    build_ms = (time.perf_counter() - t0) * 1e3
    modes: list[tuple[str, AStar, Any]] = [
        ("octile (JPS)", AStar(), free),
        ("octile (plain A*)", AStar(jump_points=False), free),
        ("octile (PreparedGrid)", AStar(), prepared),
        ("octile, corner cutting", AStar(corner_cutting=True), free),
        ("4-connected", AStar(diagonal=False), free),
    ]
    rows: list[dict[str, Any]] = []
    drawn: list[tuple[str, Any]] = []
    for label, searcher, grid in modes:
        path = searcher.search(grid, start, goal)
        us = _time_us(lambda s=searcher, m=grid: s.search(m, start, goal))
        rows.append({
            "mode": label,
            "found": path is not None,
            "cells": None if path is None else len(path),
            "cost": searcher.cost,
            "octile_length": None if path is None else path_length(path),
            "expansions": searcher.expansions,
            "time_us": round(us, 1),
        })
        if label in ("octile (JPS)", "4-connected"):
            drawn.append((label, path))
    png = os.path.join(args.out, "astar.png")
    save_map(png, maps.GridMap(free=free), paths=drawn, start=start, goal=goal, units="cells",
             title=f"atstar A* on a seeded {free.shape[0]}x{free.shape[1]} map")
    result = {
        "map": {"shape": list(free.shape), "seed": args.seed},
        "start": start,
        "goal": goal,
        "modes": rows,
        "prepared_grid": {"build_ms": round(build_ms, 2), "nbytes": prepared.nbytes, "landmarks": len(prepared.landmarks)},
    }
    with open_replacing(os.path.join(args.out, "astar.json")) as fh:
        json.dump(result, fh, indent=2)
    if args.json:
        print(json.dumps(result, indent=2))
        return 0
    print(f"atstar {__version__}: A* from {start} to {goal} on a seeded {free.shape[0]}x{free.shape[1]} map")
    print(f"{'mode':<24}{'cells':>7}{'cost':>10}{'expansions':>12}{'time µs':>10}")
    for row in rows:
        cost = "-" if row["cost"] is None else f"{row['cost']:.3f}"
        print(f"{row['mode']:<24}{row['cells'] or '-':>7}{cost:>10}{row['expansions']:>12}{row['time_us']:>10.1f}")
    print(f"(the PreparedGrid was built once in {build_ms:.1f} ms: {prepared.nbytes / 1e6:.1f} MB, "
          f"{len(prepared.landmarks)} landmarks)")
    print(f"wrote {png} and {os.path.join(args.out, 'astar.json')}")
    return 0


def register(sub: Any) -> None:
    grid = sub.add_parser(
        "astar",
        help="grid A* in every mode on an embedded map",
        description="Plan across an embedded, seeded obstacle map with every A* mode (JPS, plain A*, a "
        "PreparedGrid of the map, corner cutting, 4-connected), print a comparison table and write astar.png and "
        "astar.json to --out. No input files are needed.",
    )
    grid.add_argument("--out", default="atstar-out", help="output folder (default: ./atstar-out)")
    grid.add_argument("--seed", type=int, default=0, help="seed of the embedded map (default: 0)")
    grid.add_argument("--json", action="store_true", help="print the results as JSON instead of a table")
    grid.set_defaults(func=_astar_demo)
