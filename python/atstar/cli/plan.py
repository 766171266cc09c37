"""``atstar plan`` and ``atstar thin``: planning and thinning on a map file."""

from __future__ import annotations

import argparse
import csv
import json
import math
import os
import time
from typing import Any

import numpy as np

from .._files import open_replacing
from ._common import EXIT_INTERRUPTED, EXIT_NO_PATH, EXIT_USAGE, pair, writable_file


def _load_for_cli(args: argparse.Namespace) -> tuple[Any, Any]:
    from .. import maps
    from .._astar import inflate

    if args.inflate < 0 or not math.isfinite(args.inflate):
        raise ValueError(f"--inflate: expected metres >= 0, got {args.inflate}")
    grid = maps.load_map(args.map, unknown=args.unknown)
    free = grid.free
    if args.inflate:
        free = inflate(free, args.inflate / grid.resolution)
    return grid, free


def _endpoint(text: str, option: str, grid: Any, free: Any, args: argparse.Namespace) -> tuple[int, int]:
    """--start / --goal as a walkable cell, or one line saying why it is not one."""
    rows, cols = free.shape
    if args.cells:
        r, c = (int(v) for v in pair(text, option, True))
        if not (0 <= r < rows and 0 <= c < cols):
            raise IndexError(f"{option} ({r}, {c}) is outside the map's grid: rows 0..{rows - 1}, "
                             f"cols 0..{cols - 1} ({grid.describe_extent()})")
        cell = (r, c)
        where = f"cell ({r}, {c})"
    else:
        x, y = pair(text, option, False)
        if not grid.contains((x, y)):
            raise IndexError(f"{option} ({x:g}, {y:g}) is outside the map: {grid.describe_extent()}")
        r, c = (int(v) for v in grid.world_to_cell((x, y), strict=True))
        cell = (r, c)
        where = f"({x:g}, {y:g}) m (cell ({r}, {c}))"
    if not free[cell]:
        occupancy = grid.occupancy
        if occupancy is not None and occupancy[cell] == -1 and args.unknown == "obstacle":
            raise ValueError(f"{option} {where} is in an unknown (unmapped) part of the map; "
                             "--unknown free counts unknown cells as walkable")
        if grid.free[cell]:
            raise ValueError(f"{option} {where} is within --inflate {args.inflate:g} m of an obstacle")
        raise ValueError(f"{option} {where} is an obstacle cell")
    return cell


def _world_points(grid: Any, points: Any) -> list[list[float]] | None:
    """Cell-unit points as world metres (None without points, or on a map without a resolution)."""
    if points is None or not grid.has_resolution:
        return None
    xy = grid.cell_to_world(np.asarray(points, dtype=float))
    return [[round(float(x), 6), round(float(y), 6)] for x, y in xy]


def _plan(args: argparse.Namespace) -> int:
    """Plan on a map file and draw it."""
    from .. import plot
    from .._astar import AStar, path_length
    from .._planning import AStarPlanner, ATStarPlanner
    from .._thinning import thin

    writable_file(args.out)
    if args.path_csv:
        writable_file(args.path_csv, "--path-csv")
    grid, free = _load_for_cli(args)
    start = _endpoint(args.start, "--start", grid, free, args)
    goal = _endpoint(args.goal, "--goal", grid, free, args)
    prev = None if args.prev_heading is None else grid.world_heading_to_grid(math.radians(args.prev_heading))
    planner = ATStarPlanner() if args.planner == "atstar" else AStarPlanner()
    t0 = time.perf_counter()
    plan = planner.plan(free, start, goal, prev_heading=prev)
    elapsed_ms = (time.perf_counter() - t0) * 1e3
    searcher = AStar()
    searcher.search(free, start, goal)
    skeleton = thin(free, [start, goal]) if args.thin else None
    length_cells = None if plan.path is None else path_length(plan.path)
    path_m = _world_points(grid, plan.path)
    result = {
        "map": args.map, "shape": list(free.shape), "resolution_m": grid.resolution if grid.has_resolution else None, "origin": list(grid.origin),
        "start_cell": list(start), "goal_cell": list(goal), "planner": args.planner, "found": plan.found,
        "branch": plan.branch, "length_cells": length_cells,
        "length_m": None if length_cells is None or not grid.has_resolution else length_cells * grid.resolution,
        "cells": None if plan.path is None else len(plan.path), "expansions": searcher.expansions,
        "time_ms": round(elapsed_ms, 3),
        "heading_deg": None if plan.heading is None else math.degrees(grid.grid_heading_to_world(plan.heading)),
        "path_m": path_m, "smoothed_m": _world_points(grid, plan.smoothed),
    }
    paths: list[tuple[str, Any]] = [("path (grid cells)", plan.path), ("smoothed", plan.smoothed)]
    if plan.branch == "connection":
        paths.append(("A* path", plan.astar_path))
    plot.save_map(args.out, grid, free=free, paths=paths, start=start, goal=goal, skeleton=skeleton,
                  title=f"{os.path.basename(args.map)}: {args.planner} ({plan.branch})",
                  units="cells" if args.cells or not grid.has_resolution else "m")
    if args.path_csv:
        with open_replacing(args.path_csv, "w", newline="") as fh:
            writer = csv.writer(fh)
            if grid.has_resolution:
                writer.writerow(["x_m", "y_m"])
                writer.writerows(path_m or [])
            else:  # no metres to give: the cells
                writer.writerow(["row", "col"])
                writer.writerows([] if plan.path is None else plan.path.tolist())
    if args.json:
        print(json.dumps(result, indent=2))
        return 0 if plan.found else EXIT_NO_PATH
    if plan.found:
        extra = f" and {args.path_csv}" if args.path_csv else ""
        metres = f" = {result['length_m']:.2f} m" if result["length_m"] is not None else ""
        print(f"{args.planner}: {plan.branch}, {result['cells']} cells, length {length_cells:.2f} cells{metres}, "
              f"{searcher.expansions} A* expansions, {elapsed_ms:.3f} ms; wrote {args.out}{extra}")
    else:
        print(f"{args.planner}: no path from {start} to {goal}; wrote {args.out}")
        return EXIT_NO_PATH
    return 0


def _thin(args: argparse.Namespace) -> int:
    """The skeleton of a map file's walkable area, drawn."""
    from .. import plot
    from .._thinning import thin

    writable_file(args.out)
    grid, free = _load_for_cli(args)
    t0 = time.perf_counter()
    skeleton = thin(free)
    ms = (time.perf_counter() - t0) * 1e3
    plot.save_map(args.out, grid, free=free, skeleton=skeleton, title=f"{os.path.basename(args.map)}: skeleton",
                  units=args.units if grid.has_resolution else "cells")
    result = {"map": args.map, "shape": list(free.shape), "skeleton_cells": int(skeleton.sum()), "time_ms": round(ms, 3)}
    if args.json:
        print(json.dumps(result, indent=2))
    else:
        print(f"{int(skeleton.sum())} skeleton cells of {free.shape[0]}x{free.shape[1]} in {ms:.2f} ms; wrote {args.out}")
    return 0


def register(sub: Any) -> None:
    def map_options(p: argparse.ArgumentParser) -> None:
        p.add_argument("map", help="map file: ROS map_server .yaml, MovingAI .map, .png/.pgm image or .npy")
        p.add_argument("--inflate", type=float, default=0.0, metavar="M",
                       help="grow obstacles by M metres (an exact Euclidean radius) first; cells on a map without a "
                       "resolution (MovingAI .map, .npy, images)")
        p.add_argument("--unknown", choices=["obstacle", "free"], default="obstacle",
                       help="how unknown cells of a ROS map count (default: obstacle)")
        p.add_argument("--json", action="store_true", help="print the results as JSON")

    plan = sub.add_parser(
        "plan",
        help="plan on a map file and draw the path",
        description="Plan from --start to --goal on a map and draw the map (axes in metres), the path, the smoothed "
        "path and (with --thin) the skeleton. Coordinates are world metres X,Y (from the map's resolution and "
        "origin; negative values as in --start -2.5,-1.0) or, with --cells, ROW,COL. Prints the length, A* "
        "expansions and planning time; --json adds the path in metres, --path-csv writes it.",
        epilog=f"Exit status: 0 a path was found; {EXIT_NO_PATH} no path (the picture and --json are still written); "
        f"{EXIT_USAGE} bad input (a message names the option and the value); {EXIT_INTERRUPTED} interrupted (Ctrl-C).",
    )
    map_options(plan)
    plan.add_argument("--start", required=True, help="X,Y in metres (or ROW,COL with --cells)")
    plan.add_argument("--goal", required=True, help="X,Y in metres (or ROW,COL with --cells)")
    plan.add_argument("--cells", action="store_true", help="--start and --goal are ROW,COL cells (axes in cells)")
    plan.add_argument("--planner", choices=["astar", "atstar"], default="astar")
    plan.add_argument("--prev-heading", type=float, default=None, metavar="DEG",
                      help="previous heading for AT*, degrees counter-clockwise from the world's +x")
    plan.add_argument("--thin", action="store_true", help="also draw the skeleton (start and goal kept)")
    plan.add_argument("--out", default="plan.png", help="picture to write (default: plan.png)")
    plan.add_argument("--path-csv", default=None, metavar="FILE",
                      help="write the path as world x_m,y_m per cell centre, start to goal")
    plan.set_defaults(func=_plan)

    thin_cmd = sub.add_parser("thin", help="draw the skeleton of a map file",
                              description="Zhang-Suen skeleton of a map's walkable area, drawn over the map.")
    map_options(thin_cmd)
    thin_cmd.add_argument("--out", default="skeleton.png", help="picture to write (default: skeleton.png)")
    thin_cmd.add_argument("--units", choices=["m", "cells"], default="m", help="axes in metres or cells (default: m)")
    thin_cmd.set_defaults(func=_thin)
