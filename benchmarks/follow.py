"""Follower.step from Python on recorded inputs: the "moving" scene (361-beam
scans, compass, detector, odometry) recorded once per seed, then replayed through
a fresh Follower with AT* several times. Prints the step's median and p99, the
share of cycles in which the A* path was accepted (branch "astar") and the
median over those, and each stage's median (Command.timings).

``--sensors`` records with the sensors as they are (the default: people as legs,
the detector model) or the first release's (the oracle camera, body discs);
``--footprint`` replays with the footprint filter on: the robot's disc as a
polygon of 16 vertices (every return tested against it).

    python benchmarks/follow.py [--seeds 3] [--passes 5] [--planner atstar] [--sensors default|first-release]
                                [--footprint]
"""

from __future__ import annotations

import argparse
import math
import statistics
import time

import numpy as np

import atstar.sim as sim
from atstar.follow import Follower, FollowerConfig

STAGES = ("perception", "tracking", "planning", "control")


SENSORS = {"default": {}, "first-release": {"detector": "ideal", "people": {"model": "disc"}}}
#: The robot's 0.25 m disc as a polygon: the footprint filter's cost with a polygon.
DISC16 = [[0.25 * math.cos(2 * math.pi * k / 16), 0.25 * math.sin(2 * math.pi * k / 16)] for k in range(16)]


def record(scene: str, seeds: range, sensors: str = "default") -> list[list[dict]]:
    """The follower's inputs per cycle of each seed's run."""
    spec = {**sim.scenario(scene), **SENSORS[sensors]}
    return [sim.simulate(spec, "atstar", seed=s, record_inputs=True).inputs for s in seeds]


def replay(runs: list[list[dict]], planner: str, passes: int, footprint: bool = False):
    """Per step: wall µs around Follower.step, the plan's branch, and the stage timings."""
    total, branches, stages = [], [], {k: [] for k in STAGES}
    config = FollowerConfig(footprint=DISC16) if footprint else FollowerConfig()
    for _ in range(passes):
        for inputs in runs:
            f = Follower(planner, config)
            for i in inputs:
                t0 = time.perf_counter_ns()
                cmd = f.step(i["scan"], i["heading"], i["target"], bearing=i["bearing"], odometry=i["odometry"],
                             dt=i["dt"])
                total.append((time.perf_counter_ns() - t0) / 1e3)
                branches.append(cmd.plan.branch if cmd.plan is not None else "none")
                for k in STAGES:
                    stages[k].append(cmd.timings[k])
    return np.array(total), np.array(branches), {k: np.array(v) for k, v in stages.items()}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scene", default="moving")
    ap.add_argument("--seeds", type=int, default=3)
    ap.add_argument("--passes", type=int, default=5)
    ap.add_argument("--planner", default="atstar")
    ap.add_argument("--sensors", choices=sorted(SENSORS), default="default")
    ap.add_argument("--footprint", action="store_true", help="replay with a 16-vertex footprint polygon")
    args = ap.parse_args()
    runs = record(args.scene, range(args.seeds), args.sensors)
    scan = runs[0][0]["scan"]
    replay(runs[:1], args.planner, 1, args.footprint)  # warm-up
    total, branch, stages = replay(runs, args.planner, args.passes, args.footprint)
    accepted = branch == "astar"
    print(f"Follower.step on recorded {args.scene!r} inputs ({args.sensors} sensors"
          f"{', footprint polygon' if args.footprint else ''}), planner {args.planner}: {len(runs)} seeds x "
          f"{len(runs[0])} cycles x {args.passes} passes, {len(scan.ranges)}-beam scans")
    print(f"  all cycles           median {np.median(total):7.1f} µs   p99 {np.percentile(total, 99):7.1f} µs   "
          f"({len(total)} steps)")
    if accepted.any():
        a = total[accepted]
        print(f"  A* path accepted     median {np.median(a):7.1f} µs   p99 {np.percentile(a, 99):7.1f} µs   "
              f"({accepted.mean():.0%} of cycles)")
    for name in sorted(set(branch) - {"astar"}):
        sel = branch == name
        print(f"  branch {name:<13} median {np.median(total[sel]):7.1f} µs   p99 {np.percentile(total[sel], 99):7.1f} µs"
              f"   ({sel.mean():.0%} of cycles)")
    print("  stage medians (Command.timings): " + ", ".join(
        f"{k} {statistics.median(stages[k]):.1f} µs" for k in STAGES))


if __name__ == "__main__":
    main()
