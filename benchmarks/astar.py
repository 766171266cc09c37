"""Grid A* benchmark: atstar against pyastar2d and tcod (libtcod's A*) in one run.

For each map, the 200 longest scenario rows of its MovingAI .scen file are
run through every planner (after one warm-up pass) and the per-query times
are recorded. Two comparisons with pyastar2d, because its diagonal mode prices
a diagonal like a straight move:

  4-connected: atstar(diagonal=False) vs pyastar2d(allow_diagonal=False),
               the same metric; their path costs are checked to be equal.
  octile:      atstar (default: octile, no corner cutting) vs
               pyastar2d(allow_diagonal=True) and tcod.path.AStar(diagonal=sqrt 2).
  prepared:    atstar on an atstar.PreparedGrid of the map (built once before
               the timed loop, like tcod's AStar object; its build time and
               memory are printed) vs pyastar2d(allow_diagonal=True).

The peers are called through their public Python APIs with the grids they
need prepared once outside the timed loop (pyastar2d: float32 weights with inf
obstacles; tcod: an int8 cost array). Prints per-query medians in
microseconds and the ratios peer / atstar (> 1 means atstar is faster).

    python benchmarks/astar.py [--maps arena brc202d ...] [--rows 200] [--repeat 3]
"""

from __future__ import annotations

import argparse
import math
import statistics
import sys
import time
from pathlib import Path

import numpy as np

import atstar
from atstar import maps

sys.path.insert(0, str(Path(__file__).resolve().parent))
sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests" / "python"))
from shared_data import MOVINGAI  # noqa: E402  ($ATSTAR_MOVINGAI, or ../shared/benchdata/movingai)

from _timing import best_per_call_us  # noqa: E402

DEFAULT_DIR = MOVINGAI
DEFAULT_MAPS = ["arena", "brc202d", "ost100d", "maze512-1-0", "random512-10-0"]


def time_queries(fn, queries, repeat):
    """Median and total per-query time in µs (best of ``repeat`` runs per query)."""
    per_query = best_per_call_us(fn, queries, repeat)
    return statistics.median(per_query), sum(per_query)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--dir", type=Path, default=DEFAULT_DIR, help="folder of MovingAI .map/.scen files")
    parser.add_argument("--maps", nargs="+", default=DEFAULT_MAPS)
    parser.add_argument("--rows", type=int, default=200, help="longest scenario rows per map")
    parser.add_argument("--repeat", type=int, default=3, help="timed runs per query (best is kept)")
    args = parser.parse_args(argv)

    try:
        import pyastar2d
        import tcod
    except ImportError as exc:
        sys.exit(f"needs the peers: pip install pyastar2d tcod ({exc})")
    if not (args.dir / "arena.map").is_file():
        sys.exit(f"MovingAI maps not found in {args.dir}")

    header = (
        f"{'map':<16}{'rows':>5} | {'4-conn µs: atstar':>18}{'pyastar2d':>11}{'ratio':>7} | "
        f"{'octile µs: atstar':>18}{'pyastar2d':>11}{'ratio':>7}{'tcod':>10}{'ratio':>7} | "
        f"{'prepared µs':>12}{'ratio':>7}{'build ms':>10}{'MB':>6}"
    )
    print(header)
    print("-" * len(header))
    for name in args.maps:
        free = maps.load_movingai(args.dir / f"{name}.map")
        scen = maps.load_scenarios(args.dir / f"{name}.map.scen")
        scen = sorted(scen, key=lambda s: -s.optimal)[: args.rows]
        queries = [(s.start, s.goal) for s in scen]

        weights = np.where(free, 1.0, np.inf).astype(np.float32)
        tcod_cost = free.astype(np.int8)
        tcod_astar = tcod.path.AStar(tcod_cost, diagonal=math.sqrt(2.0))
        four = atstar.AStar(diagonal=False)
        octile = atstar.AStar()

        # Same metric in 4-connected mode: equal path costs (steps).
        for s, g in queries:
            ours = four.search(free, s, g)
            theirs = pyastar2d.astar_path(weights, s, g, allow_diagonal=False)
            if len(ours) != len(theirs):
                sys.exit(f"{name}: 4-connected costs differ for {s}->{g}: {len(ours) - 1} vs {len(theirs) - 1}")

        a4, _ = time_queries(lambda s, g: four.search(free, s, g), queries, args.repeat)
        p4, _ = time_queries(lambda s, g: pyastar2d.astar_path(weights, s, g, allow_diagonal=False), queries, args.repeat)
        a8, _ = time_queries(lambda s, g: octile.search(free, s, g), queries, args.repeat)
        p8, _ = time_queries(lambda s, g: pyastar2d.astar_path(weights, s, g, allow_diagonal=True), queries, args.repeat)
        t8, _ = time_queries(lambda s, g: tcod_astar.get_path(s[0], s[1], g[0], g[1]), queries, args.repeat)
        t0 = time.perf_counter()
        prepared = atstar.PreparedGrid(free)
        build_ms = (time.perf_counter() - t0) * 1e3
        for s, g in queries:  # the same optimal costs as the plain search
            if abs(atstar.path_length(octile.search(prepared, s, g)) - atstar.path_length(octile.search(free, s, g))) > 1e-9:
                sys.exit(f"{name}: prepared and plain costs differ for {s}->{g}")
        pp, _ = time_queries(lambda s, g: octile.search(prepared, s, g), queries, args.repeat)
        print(
            f"{name:<16}{len(queries):>5} | {a4:>18.1f}{p4:>11.1f}{p4 / a4:>7.1f} | "
            f"{a8:>18.1f}{p8:>11.1f}{p8 / a8:>7.1f}{t8:>10.1f}{t8 / a8:>7.1f} | "
            f"{pp:>12.1f}{p8 / pp:>7.1f}{build_ms:>10.1f}{prepared.nbytes / 1e6:>6.1f}",
            flush=True,
        )
    f = np.ones((49, 49), dtype=bool)
    fn = atstar.astar
    print(f"\n(atstar.astar function form on an open 49x49 grid, corner to corner: "
          f"{time_queries(lambda s, g: fn(f, s, g), [((0, 0), (48, 48))] * 50, 5)[0]:.1f} µs)")


if __name__ == "__main__":
    main()
