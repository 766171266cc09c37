"""The whole loop's safety and pace (ALGORITHM.md §11): at-fault and struck
collisions, following distance, and the lost-target cases, for every planner
asked for, over the built-in scenes x seeds 0-9, N random walking scenes,
N static-target scenes (a person standing 5-9 m ahead behind low boxes) and 20
L-shaped corridors where the person turns out of sight. Seeds and scene
generators are fixed in the code; one run, a process pool.

    python benchmarks/follow_safety.py [--scenes 200] [--planners atstar,astar] [--workers 2]
"""

from __future__ import annotations

import argparse
import math
import time
from concurrent.futures import ProcessPoolExecutor

import atstar.sim as sim
from atstar.sim.scenarios import l_corridor, random_scenario, static_target_scenario


def family_specs(name: str, n: int) -> list[tuple[dict, int]]:
    if name == "built-in":
        return [(sim.scenario(s), seed) for s in sorted(sim.SCENARIOS) for seed in range(10)]
    if name == "walking":
        return [(random_scenario(i), i) for i in range(n)]
    if name == "static target":
        return [(static_target_scenario(i), i) for i in range(n)]
    return [(l_corridor(i, lead=6.0, corner=(1.0, 2.0)), i) for i in range(20)]


def one(job: tuple[dict, int, str]) -> dict:
    spec, seed, planner = job
    run = sim.simulate(spec, planner, seed=seed)
    log = run.log
    gap = math.hypot(log["person_x"][-1] - log["robot_x"][-1], log["person_y"][-1] - log["robot_y"][-1])
    walking = (abs(log["person_x"][-1] - log["person_x"][0]) + abs(log["person_y"][-1] - log["person_y"][0])) > 0.5
    return {"fault": run.metrics["collisions_at_fault"], "struck": run.metrics["collisions_struck"],
            "follow": run.metrics["mean_follow_distance_m"], "end_gap": gap, "walking": walking,
            "unseen_s": float((~log["target_seen"]).sum() * 0.1)}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--scenes", type=int, default=200)
    ap.add_argument("--planners", default="atstar,astar")
    ap.add_argument("--workers", type=int, default=2)
    args = ap.parse_args()
    planners = args.planners.split(",")
    families = ("built-in", "walking", "static target", "L corridor")
    t0 = time.perf_counter()
    width = max(len("planner"), *map(len, planners)) + 2  # heading_penalty does not run into the next column
    print(f"{'family':<15}{'planner':<{width}}{'runs':>6}{'at-fault runs':>15}{'struck runs':>13}"
          f"{'mean follow m':>15}{'end within 2 m':>16}{'unseen s/run':>14}")
    with ProcessPoolExecutor(args.workers) as pool:
        for fam in families:
            specs = family_specs(fam, args.scenes)
            for planner in planners:
                rows = list(pool.map(one, [(s, seed, planner) for s, seed in specs], chunksize=4))
                n = len(rows)
                follow = sum(r["follow"] for r in rows) / n
                print(f"{fam:<15}{planner:<{width}}{n:>6}{sum(r['fault'] > 0 for r in rows):>15}"
                      f"{sum(r['struck'] > 0 for r in rows):>13}{follow:>15.2f}"
                      f"{sum(r['end_gap'] <= 2.0 for r in rows):>11}/{n:<4}"
                      f"{sum(r['unseen_s'] for r in rows) / n:>14.2f}", flush=True)
    print(f"\n{time.perf_counter() - t0:.0f} s")


if __name__ == "__main__":
    main()
