"""Simulator speed: one 361-beam laser scan, one window built from it, a whole
control cycle (scan + perception + goal + AT* plan + control), and simulated
seconds per wall second for every scenario and planner. Also the paper's
claims over seeds 0-9 on static and moving.

    python benchmarks/sim.py
"""

from __future__ import annotations

import statistics
import time

import numpy as np

import atstar.sim as sim
from atstar.frames import Window


def per_call_us(fn, n=200):
    fn()
    t0 = time.perf_counter()
    for _ in range(n):
        fn()
    return (time.perf_counter() - t0) / n * 1e6


def main():
    laser = sim.Laser()
    perception = sim.Perception(Window())
    rng = np.random.default_rng(0)
    print(f"{'scenario':<10}{'edges':>6}{'discs':>6}{'scan µs':>10}{'window µs':>11}{'cycle ms':>10}")
    for name in sorted(sim.SCENARIOS):
        world = sim.build_world(sim.scenario(name))
        scan = per_call_us(lambda: laser.scan(world, (0.0, 0.0, 0.0), rng))
        r = laser.scan(world, (0.0, 0.0, 0.0), rng)
        win = per_call_us(lambda: perception.build(r, laser.angles, None))
        t0 = time.perf_counter()
        run = sim.simulate(name, "atstar", seed=0)
        cycle = (time.perf_counter() - t0) / run.metrics["cycles"] * 1e3
        print(f"{name:<10}{len(world.segments()):>6}{len(world.discs):>6}{scan:>10.1f}{win:>11.1f}{cycle:>10.2f}")
    print("\nsimulated seconds per wall second (seed 0):")
    print(f"{'scenario':<10}" + "".join(f"{p:>10}" for p in ("atstar", "astar", "vfh")))
    for name in sorted(sim.SCENARIOS):
        cells = []
        for planner in ("atstar", "astar", "vfh"):
            t0 = time.perf_counter()
            run = sim.simulate(name, planner, seed=0)
            cells.append(run.log["t"][-1] / (time.perf_counter() - t0))
        print(f"{name:<10}" + "".join(f"{c:>9.0f}x" for c in cells))
    print("\nclaims over seeds 0-9 (max |Δγ| deg, changes over 30°, collisions):")
    for name in ("static", "moving"):
        for planner in ("atstar", "astar", "vfh"):
            ms = [sim.simulate(name, planner, seed=s).metrics for s in range(10)]
            mh = [m["max_heading_change_deg"] or 0 for m in ms]
            print(f"  {name:<7}{planner:<7} max |Δγ| median {statistics.median(mh):6.1f} (range {min(mh):.1f}-{max(mh):.1f})"
                  f"  over 30°: {sum(m['heading_changes_over_threshold'] or 0 for m in ms):3d}"
                  f"  collisions: {sum(m['collisions'] for m in ms)}  runs with a collision: "
                  f"{sum(m['collisions'] > 0 for m in ms)}/10")


if __name__ == "__main__":
    main()
