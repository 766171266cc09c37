"""Headings from geometry (ALGORITHM.md §12): per-cycle |Δγ| of every path
planner with the paper's grid paths (path_mode="grid", the first release's
behaviour) against string-pulled paths (path_mode="pulled", the default), over
the built-in scenes and seeds 0-9, in one run. Prints the distributions and the
share of window headings that sit on grid angles. (The histogram of docs/guide/atstar.md is
drawn by tools/figures.py from a smaller run of the same loop: AT* and A*, seed 0.)

    python benchmarks/heading_geometry.py [--seeds 10]
"""

from __future__ import annotations

import argparse
import sys
from dataclasses import replace

import numpy as np

import atstar.sim as sim
from atstar.follow.follower import make_planner
from atstar.frames import wrap

# (label, simulator planner name): each built with the simulator's defaults and only path_mode changed
PLANNERS = {"AT*": "atstar", "A*": "astar", "hysteresis": "hysteresis", "biased A*": "biased",
            "heading penalty": "heading_penalty"}
MODES = ("grid", "pulled")


def collect(seeds: int) -> dict[tuple[str, str], dict[str, np.ndarray]]:
    cfg = sim.SimConfig()
    out: dict[tuple[str, str], dict[str, list[float]]] = {}
    for name in sorted(sim.SCENARIOS):
        for label, make in PLANNERS.items():
            for mode in MODES:
                acc = out.setdefault((label, mode), {"dgamma": [], "window": [], "max": [], "coll": []})
                for seed in range(seeds):
                    planner = make_planner(make, replace(cfg.follower, path_mode=mode))
                    run = sim.simulate(name, planner, seed=seed, config=cfg)
                    g = run.log["desired_heading"]
                    g = g[np.isfinite(g)]
                    acc["dgamma"].extend(np.degrees(np.abs(wrap(np.diff(g)))))
                    w = run.log["window_heading"]
                    acc["window"].extend(np.degrees(w[np.isfinite(w)]))
                    acc["max"].append(run.metrics["max_heading_change_deg"] or 0.0)
                    acc["coll"].append(run.metrics["collisions_at_fault"])
                print(f"  {name:<10}{label:<12}{mode:<7} done", file=sys.stderr)
    return {k: {kk: np.asarray(vv) for kk, vv in v.items()} for k, v in out.items()}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--seeds", type=int, default=10)
    args = ap.parse_args()
    data = collect(args.seeds)
    print(f"\n{len(sim.SCENARIOS)} scenes x {args.seeds} seeds; per-cycle |Δγ| in degrees")
    head = (f"{'planner':<16}{'mode':<8}{'cycles':>8}{'mean':>7}{'p95':>7}{'max':>7}{'10-20°':>8}{'>30°':>6}"
            f"{'heading = 0':>12}{'on 45° grid':>12}{'max/run':>9}{'at-fault runs':>14}")
    print(head)
    print("-" * len(head))
    for (label, mode), d in data.items():
        dg, w = d["dgamma"], d["window"]
        # window headings exactly straight ahead, and on the 8 grid directions (within 0.01°)
        zero = np.mean(np.abs(w) < 1e-6) * 100
        grid = np.mean(np.abs(w - np.round(w / 45) * 45) < 1e-2) * 100
        band = np.mean((dg >= 10) & (dg < 20)) * 100
        print(f"{label:<16}{mode:<8}{len(dg):>8}{dg.mean():>7.2f}{np.percentile(dg, 95):>7.1f}{dg.max():>7.1f}"
              f"{band:>7.1f}%{int((dg > 30).sum()):>6}{zero:>11.1f}%{grid:>11.1f}%{np.median(d['max']):>9.1f}"
              f"{int((d['coll'] > 0).sum()):>14}")


if __name__ == "__main__":
    main()
