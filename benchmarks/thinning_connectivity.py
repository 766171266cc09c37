"""How often does the improved thinning join two kept cells through the skeleton?

Zhang-Suen is known to erase 2x2 blocks and two-cell-thick diagonal strokes
entirely, so it does not always keep connectivity. Over N seeded random maps
(random obstacles, sparse noise, mazes) with two kept cells each (corners,
edges, inner cells, cells beside obstacles, pairs close together), this
counts the trials whose two kept cells lie in one walkable component and
reports how many of those are joined through the skeleton, with the first
failures drawn to PNG files.

    python benchmarks/thinning_connectivity.py [--trials 1000] [--seed 12345] [--draw DIR]
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests" / "python"))
from thinning_cases import connectivity_trial  # noqa: E402

import atstar  # noqa: E402


def measure(trials: int, seed: int):
    rng = np.random.default_rng(seed)
    same = joined = 0
    failures = []
    for i in range(trials):
        free, keep, s, j = connectivity_trial(rng)
        same += s
        joined += s and j
        if s and not j:
            failures.append((i, free, keep))
    return same, joined, failures


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--trials", type=int, default=1000)
    parser.add_argument("--seed", type=int, default=12345)
    parser.add_argument("--draw", type=Path, default=None, help="folder for pictures of the first failures")
    args = parser.parse_args(argv)
    same, joined, failures = measure(args.trials, args.seed)
    print(f"{args.trials} trials, {same} with both kept cells in one walkable component")
    print(f"joined through the skeleton: {joined} / {same} = {joined / max(same, 1):.2%}")
    print(f"not joined: {len(failures)} (trial indices {[f[0] for f in failures[:20]]})")
    if args.draw and failures:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        args.draw.mkdir(parents=True, exist_ok=True)
        for i, free, keep in failures[:6]:
            skel = atstar.thin(free, keep)
            walk, _ = atstar.keep_modification(free, keep)
            fig, ax = plt.subplots(figsize=(6, 6), dpi=110)
            ax.imshow(np.where(skel, 2, walk.astype(int)), cmap="viridis", interpolation="nearest")
            for r, c in keep:
                ax.plot(c, r, "r*", markersize=12)
            ax.set_title(f"trial {i}: kept cells not joined")
            fig.savefig(args.draw / f"failure_{i}.png")
            plt.close(fig)
        print(f"pictures in {args.draw}")


if __name__ == "__main__":
    main()
