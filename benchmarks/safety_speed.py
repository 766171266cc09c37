"""What the safety layer costs per step (µs): the check and the monitor
(``Safety.step``, one call into C++) on front + rear laser points and 10
predicted people over 2 s, when the desired command passes and when the check
has to search the dynamic window; and ``Follower.step`` with it, replayed from
a simulated run with a rear laser. Medians of repeated calls, in CPU time (the
follower's own timings are wall-clock); nothing here is asserted in a test.

    python benchmarks/safety_speed.py [--repeat 2000]
"""

from __future__ import annotations

import argparse
import math
import time

import numpy as np

import atstar.sim as sim
from atstar.follow import Follower, FollowerConfig, PredictedPeople, Safety
from atstar.sim.sensors import Laser


def corridor_points(n: int = 361) -> np.ndarray:
    """A front and a rear laser's points in a 2.4 m wide corridor (robot frame)."""
    out = []
    for base in (0.0, math.pi):
        a = base + np.linspace(-math.pi / 2, math.pi / 2, n)
        r = np.minimum(1.2 / np.maximum(np.abs(np.sin(a)), 1e-9), 8.0)
        out.append(np.column_stack([r * np.cos(a), r * np.sin(a)]))
    return np.ascontiguousarray(np.vstack(out))


def people(n: int = 10, k: int = 21, rng: np.random.Generator | None = None, clear: bool = False) -> PredictedPeople:
    """10 people ahead in the corridor walking every way (the desired command meets some: the check
    searches), or (``clear``) 3-6 m behind the robot walking away (it passes)."""
    rng = rng or np.random.default_rng(0)
    if clear:
        start = np.column_stack([rng.uniform(-6.0, -3.0, n), rng.uniform(-1.0, 1.0, n)])
        vel = np.column_stack([rng.uniform(-1.2, -0.8, n), np.zeros(n)])
    else:
        start = np.column_stack([rng.uniform(1.0, 6.0, n), rng.uniform(-1.0, 1.0, n)])
        vel = rng.uniform(-1.2, 1.2, (n, 2))
    t = np.arange(k) * 0.1
    xy = start[:, None, :] + vel[:, None, :] * t[None, :, None]
    return PredictedPeople.of(xy, 0.3 + 0.2 * t[None, :].repeat(n, 0), np.arange(n) == 0, 0.1)


def median_us(fn, repeat: int) -> float:
    """Median CPU time (µs) of a call: process time, so that other processes on a shared machine do
    not count (wall-clock medians moved 40x between two runs on two busy cores)."""
    times = []
    for _ in range(repeat):
        t0 = time.process_time_ns()
        fn()
        times.append(time.process_time_ns() - t0)
    return float(np.median(times) / 1e3)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--repeat", type=int, default=2000)
    args = ap.parse_args()
    pts = corridor_points()
    crowd = people()
    behind = people(clear=True)
    none = PredictedPeople.none(21)
    print(f"{len(pts)} points, {len(crowd)} predicted people x 21 steps")
    for check in ("rollout", "velocity_obstacle", "none"):
        s = Safety(FollowerConfig(safety_check=check))
        free = median_us(lambda: s.step((1.0, 0.05), (1.0, 0.05), pts, none, 0.1), args.repeat)
        clear = median_us(lambda: s.step((1.0, 0.05), (1.0, 0.05), pts, behind, 0.1), args.repeat)
        busy = median_us(lambda: s.step((1.0, 0.05), (1.0, 0.05), pts, crowd, 0.1), args.repeat)
        r = s.step((1.0, 0.05), (1.0, 0.05), pts, crowd, 0.1)
        print(f"{check:<18} points only {free:7.1f} µs   + 10 people, passes {clear:7.1f} µs   + 10 people in the "
              f"way {busy:7.1f} µs ({r.evaluated} candidates checked)")
    spec = sim.scenario("crossing")
    for rear in (False, True):
        cfg = sim.SimConfig(rear_laser=Laser() if rear else None)
        run = sim.simulate(spec, "atstar", seed=0, config=cfg, record_inputs=True)
        f = Follower("atstar", cfg.follower)
        totals, safety = [], []
        for _ in range(3):
            f.reset()
            for i in run.inputs:
                c = f.step(i["scan"], i["heading"], i["target"], bearing=i["bearing"], odometry=i["odometry"],
                           dt=i["dt"])
                totals.append(c.timings["total"])
                safety.append(c.timings["safety"])
        print(f"Follower.step on 'crossing'{' + rear laser' if rear else ''}: median {np.median(totals):.1f} µs, "
              f"of which safety (adapter + check + monitor) {np.median(safety):.1f} µs")


if __name__ == "__main__":
    main()
