"""The ``atstar`` command line.

    atstar demo [--out DIR] [--seed N] [--json]   the README's main command
    atstar --version
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import time
from collections.abc import Sequence
from typing import Any, Optional

import numpy as np

from . import __version__, maps
from ._astar import AStar, path_length


def _time_us(fn: Any, repeat: int = 20) -> float:
    best = float("inf")
    for _ in range(repeat):
        t0 = time.perf_counter_ns()
        fn()
        best = min(best, time.perf_counter_ns() - t0)
    return best / 1000.0


def _demo(args: argparse.Namespace) -> int:
    """Plan across an embedded, seeded obstacle map in every A* mode and draw the paths."""
    free = maps.random_obstacles((128, 192), seed=args.seed)
    start, goal = (64, 2), (64, 189)
    free[start] = free[goal] = True
    modes = [
        ("octile (JPS)", AStar()),
        ("octile (plain A*)", AStar(jump_points=False)),
        ("octile, corner cutting", AStar(corner_cutting=True)),
        ("4-connected", AStar(diagonal=False)),
    ]
    rows: list[dict[str, Any]] = []
    drawn: list[tuple[str, Any]] = []
    for label, searcher in modes:
        path = searcher.search(free, start, goal)
        us = _time_us(lambda s=searcher: s.search(free, start, goal))
        row = {
            "mode": label,
            "found": path is not None,
            "cells": None if path is None else len(path),
            "cost": searcher.cost,
            "octile_length": None if path is None else path_length(path),
            "expansions": searcher.expansions,
            "time_us": round(us, 1),
        }
        rows.append(row)
        if label in ("octile (JPS)", "4-connected"):
            drawn.append((label, path))
    os.makedirs(args.out, exist_ok=True)
    png = os.path.join(args.out, "astar.png")
    from .plot import save_paths_figure

    save_paths_figure(
        png, free, drawn, start=start, goal=goal, title=f"atstar A* on a seeded {free.shape[0]}x{free.shape[1]} map"
    )
    result = {"map": {"shape": list(free.shape), "seed": args.seed}, "start": start, "goal": goal, "modes": rows}
    with open(os.path.join(args.out, "astar.json"), "w") as fh:
        json.dump(result, fh, indent=2)
    if args.json:
        print(json.dumps(result, indent=2))
        return 0
    print(f"atstar {__version__}: A* from {start} to {goal} on a seeded {free.shape[0]}x{free.shape[1]} map")
    print(f"{'mode':<24}{'cells':>7}{'cost':>10}{'expansions':>12}{'time µs':>10}")
    for row in rows:
        cost = "-" if row["cost"] is None else f"{row['cost']:.3f}"
        print(f"{row['mode']:<24}{row['cells'] or '-':>7}{cost:>10}{row['expansions']:>12}{row['time_us']:>10.1f}")
    print(f"wrote {png} and {os.path.join(args.out, 'astar.json')}")
    return 0


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="atstar",
        description="AT*: heading-stable path re-planning for person-following robots.",
    )
    parser.add_argument("--version", action="version", version=f"atstar {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    demo = sub.add_parser(
        "demo",
        help="plan on an embedded map and write pictures (the README's main command)",
        description="Plan across an embedded, seeded obstacle map with every A* mode, print a comparison "
        "table and write astar.png and astar.json to --out. No input files are needed.",
    )
    demo.add_argument("--out", default="atstar-out", help="output folder (default: ./atstar-out)")
    demo.add_argument("--seed", type=int, default=0, help="seed of the embedded map (default: 0)")
    demo.add_argument("--json", action="store_true", help="print the results as JSON instead of a table")
    demo.set_defaults(func=_demo)
    return parser


def main(argv: Optional[Sequence[str]] = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    if not getattr(args, "func", None):
        parser.print_help()
        return 2
    result: int = args.func(args)
    return result


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
