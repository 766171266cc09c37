"""Follower.step with ten walking people in view against the step with only the followed person in view
(issue 30's target: at most 2.5x), interleaved in one run, the tracker and the prediction on (the
defaults), the sensors as they are (people as two legs, as a 361-beam scan sees them; the detector
model).

Both scenes: the robot at the origin facing +x, the followed person 2 m ahead walking away at 0.8 m/s;
in the crowd scene ten more people walk across the robot's view 1.5-6 m ahead (seeded). Each scene's
inputs are recorded once (AT*), then replayed through fresh Followers, the two scenes alternating,
``--passes`` times; prints each median, the p90 and the ratio of the medians.

    python benchmarks/people_step.py [--passes 5] [--seconds 8]
"""

from __future__ import annotations

import argparse
import os
import platform
import statistics
import time

import numpy as np

import atstar.sim as sim
from atstar.follow import Follower


def scene(walkers: int, seconds: float, seed: int = 7) -> dict:
    rng = np.random.default_rng(seed)
    obstacles = []
    for _ in range(walkers):
        x = float(rng.uniform(1.5, 6.0))
        side = float(rng.choice([-1.0, 1.0]))
        y0 = side * float(rng.uniform(1.0, 3.0))
        speed = float(rng.uniform(0.6, 1.3))
        obstacles.append({"type": "disc", "r": 0.3, "person": True, "x": x, "y": y0, "vx": 0.0, "vy": -side * speed})
    return {"name": f"walkers-{walkers}", "duration": seconds,
            "person": {"kind": "line", "x": 2.0, "y": 0.0, "velocity": [0.8, 0.0]}, "obstacles": obstacles}


def steps(inputs: list[dict]) -> list[float]:
    f = Follower("atstar")
    out = []
    for i in inputs:
        t0 = time.perf_counter()
        f.step(i["scan"], i["heading"], i["target"], bearing=i["bearing"], odometry=i["odometry"], dt=i["dt"],
               detections=i.get("people"))
        out.append((time.perf_counter() - t0) * 1e6)
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--passes", type=int, default=5)
    ap.add_argument("--seconds", type=float, default=8.0)
    args = ap.parse_args()
    alone = sim.simulate(scene(0, args.seconds), "atstar", seed=0, record_inputs=True).inputs
    crowd = sim.simulate(scene(10, args.seconds), "atstar", seed=0, record_inputs=True).inputs
    a: list[float] = []
    b: list[float] = []
    for _ in range(args.passes):
        a += steps(alone)
        b += steps(crowd)
    ma, mb = statistics.median(a), statistics.median(b)
    print(f"CPU: {platform.processor() or platform.machine()}, {os.cpu_count()} cores, load "
          f"{os.getloadavg()[0]:.2f}")
    print(f"the followed person alone: median {ma:.1f} us, p90 {np.percentile(a, 90):.1f} us ({len(a)} steps)")
    print(f"ten walkers in view too:   median {mb:.1f} us, p90 {np.percentile(b, 90):.1f} us ({len(b)} steps)")
    print(f"ratio of the medians: {mb / ma:.2f}x (target at most 2.5x)")


if __name__ == "__main__":
    main()
