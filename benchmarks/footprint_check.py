"""What a polygon footprint costs the safety layer, against a disc of the same reach, in one run:
a box in Nav2's form (a base 0.8 m x 0.56 m, its origin 0.2 m ahead of the rear), front and rear
lasers (722 points in a 2.4 m wide corridor closed by a wall 0.9 m ahead of the base origin), the robot
at 1.5 m/s toward the wall: the desired command is unsafe, so the check searches the dynamic
window (its targets cheapest first up to the first safe one, each rolled out against the points it
can reach until they show it unsafe; the count printed is the targets checked). ``Safety.step`` timed over ``--calls``
calls (CPU time, so that other processes on a shared machine do not count): median, p99, worst,
and the polygon's ratio to the disc.

    python benchmarks/footprint_check.py [--calls 1000]

Issue 31's targets: with the polygon, Safety.step at most 0.2 ms at the 99th percentile, and the
polygon's worst step at most 2x the disc's.
"""

from __future__ import annotations

import argparse
import math
import platform
import time

import numpy as np

from atstar.follow import FollowerConfig, Footprint, PredictedPeople, Safety

#: The base in the base frame (x forward, y left, m), counter-clockwise from the rear right.
BOX = [[-0.2, -0.28], [0.6, -0.28], [0.6, 0.28], [-0.2, 0.28]]


def scene_points(beams: int = 361, wall: float = 0.9) -> np.ndarray:
    """A front laser at (0.55, 0) looking ahead and a rear one at (-0.15, 0) looking back (180°,
    ``beams`` each), in a corridor 2.4 m wide closed by a wall ``wall`` m ahead of the base origin."""
    out = []
    front = BOX[1][0]
    for x0, base in ((front - 0.05, 0.0), (-0.15, math.pi)):
        a = base + np.linspace(-math.pi / 2, math.pi / 2, beams)
        c, s = np.cos(a), np.sin(a)
        side = 1.2 / np.maximum(np.abs(s), 1e-9)  # to a side wall
        ahead = np.where(c > 1e-9, (wall - x0) / np.maximum(c, 1e-9), np.inf)  # to the end wall
        r = np.minimum(np.minimum(side, ahead), 8.0)
        out.append(np.column_stack([x0 + r * c, r * s]))
    return np.ascontiguousarray(np.vstack(out))


def times_us(safety: Safety, points: np.ndarray, calls: int) -> tuple[np.ndarray, int]:
    none = PredictedPeople.none(21)
    r = safety.step((1.5, 0.0), (1.5, 0.0), points, none, 0.1)
    out = np.empty(calls)
    for i in range(calls):
        t0 = time.process_time_ns()
        safety.step((1.5, 0.0), (1.5, 0.0), points, none, 0.1)
        out[i] = (time.process_time_ns() - t0) / 1e3
    return out, r.evaluated


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--calls", type=int, default=1000)
    args = ap.parse_args()
    pts = scene_points()
    box = Footprint(BOX)
    disc = Footprint(box.reach)
    print(f"{platform.processor() or platform.machine()}, {len(pts)} points, 1.5 m/s, a wall 0.9 m ahead; "
          f"footprint reach {box.reach:.3f} m")
    rows = {}
    for name, fp in (("disc", disc), ("polygon", box)):
        t, evaluated = times_us(Safety(FollowerConfig(footprint=fp, v_max=1.5)), pts, args.calls)
        rows[name] = t
        print(f"{name:<8} Safety.step median {np.median(t):8.1f} µs   p99 {np.percentile(t, 99):8.1f} µs   "
              f"worst {t.max():8.1f} µs   ({evaluated} candidates)")
    print(f"polygon / disc: median {np.median(rows['polygon']) / np.median(rows['disc']):.2f}x, "
          f"worst {rows['polygon'].max() / rows['disc'].max():.2f}x")


if __name__ == "__main__":
    main()
