"""Thinning benchmark: atstar.thin against cv2.ximgproc.thinning (Zhang-Suen)
and skimage.morphology.skeletonize, in one run.

Maps: a 1024x1024 map of ~300 random rectangles and discs, a 512x512 maze,
the MovingAI maps, and 50x50 rolling windows. OpenCV is timed single-threaded
(cv2.setNumThreads(1)) and with its default threads, on the grid padded with
one obstacle cell and scaled to 0/255 beforehand (its input preparation is
not timed); atstar is timed through its Python API, call overhead included.
Every atstar result is checked to equal OpenCV's cell for cell. skimage's
skeletonize is a different algorithm (a speed peer, not an oracle).

Prints the best-of-N time in ms and the ratios peer / atstar (> 1: atstar faster).

    python benchmarks/thinning.py [--repeat 5] [--windows 200]
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np

import atstar
from atstar import maps

MOVINGAI = Path(__file__).resolve().parents[2] / "shared" / "benchdata" / "movingai"
MOVINGAI_MAPS = ["arena", "den312d", "lak303d", "brc202d", "ost100d", "Boston_0_512", "maze512-1-0",
                 "8room_000", "random512-10-0"]


def best_ms(fn, repeat):
    best = float("inf")
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t0)
    return best * 1e3


def windows(count, seed=0):
    """50x50 rolling windows: random boxes and discs in front of a robot on the rear edge."""
    rng = np.random.default_rng(seed)
    out = []
    for _ in range(count):
        w = maps.random_obstacles((50, 50), rectangles=int(rng.integers(1, 6)), discs=int(rng.integers(0, 4)),
                                  max_size=12, seed=int(rng.integers(1 << 30)))
        w[23:28, 0:3] = True  # the robot's cells
        out.append(w)
    return out


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--repeat", type=int, default=5)
    parser.add_argument("--windows", type=int, default=200)
    args = parser.parse_args(argv)
    try:
        import cv2
        from skimage.morphology import skeletonize
    except ImportError as exc:
        sys.exit(f"needs the peers: pip install opencv-contrib-python-headless scikit-image ({exc})")

    cases = [
        ("1024x1024 obstacles", maps.random_obstacles((1024, 1024), rectangles=150, discs=150, max_size=60, seed=1)),
        ("512x512 maze", maps.maze((512, 512), corridor=3, wall=2, seed=1)),
    ]
    if (MOVINGAI / "arena.map").is_file():
        cases += [(name, maps.load_movingai(MOVINGAI / f"{name}.map")) for name in MOVINGAI_MAPS]
    else:
        print(f"(MovingAI maps not found in {MOVINGAI}: skipped)")

    default_threads = cv2.getNumThreads()

    def cv(img):
        return cv2.ximgproc.thinning(img, thinningType=cv2.ximgproc.THINNING_ZHANGSUEN)

    print(f"{'map':<22}{'cells':>9} | {'atstar ms':>10}{'cv2 1T ms':>11}{'ratio':>7}"
          f"{'cv2 ' + str(default_threads) + 'T ms':>11}{'ratio':>7}{'skimage ms':>12}{'ratio':>7}")
    print("-" * 98)
    for name, free in cases:
        img = np.pad(free.astype(np.uint8) * 255, 1)
        ours = atstar.thin(free)
        if not np.array_equal(ours, cv(img)[1:-1, 1:-1] > 0):
            sys.exit(f"{name}: atstar differs from OpenCV")
        t_ours = best_ms(lambda: atstar.thin(free), args.repeat)
        cv2.setNumThreads(1)
        t_cv1 = best_ms(lambda: cv(img), args.repeat)
        cv2.setNumThreads(default_threads)
        t_cvn = best_ms(lambda: cv(img), args.repeat)
        t_sk = best_ms(lambda: skeletonize(free), args.repeat)
        print(f"{name:<22}{free.size:>9} | {t_ours:>10.2f}{t_cv1:>11.2f}{t_cv1 / t_ours:>7.1f}"
              f"{t_cvn:>11.2f}{t_cvn / t_ours:>7.1f}{t_sk:>12.2f}{t_sk / t_ours:>7.1f}", flush=True)

    # 50x50 windows: per call, averaged over the set (best of --repeat passes).
    ws = windows(args.windows)
    imgs = [np.pad(w.astype(np.uint8) * 255, 1) for w in ws]
    for w, img in zip(ws, imgs):
        if not np.array_equal(atstar.thin(w), cv(img)[1:-1, 1:-1] > 0):
            sys.exit("window: atstar differs from OpenCV")
    per = len(ws) / 1e3  # ms -> µs per window
    t_ours = best_ms(lambda: [atstar.thin(w) for w in ws], args.repeat) / per
    t_keep = best_ms(lambda: [atstar.thin(w, [(25, 0), (10, 49)]) for w in ws], args.repeat) / per
    cv2.setNumThreads(1)
    t_cv1 = best_ms(lambda: [cv(i) for i in imgs], args.repeat) / per
    cv2.setNumThreads(default_threads)
    t_cvn = best_ms(lambda: [cv(i) for i in imgs], args.repeat) / per
    t_sk = best_ms(lambda: [skeletonize(w) for w in ws], args.repeat) / per
    print(f"\n50x50 windows ({len(ws)}), µs per window: atstar {t_ours:.1f} (with 2 kept cells {t_keep:.1f}), "
          f"cv2 1 thread {t_cv1:.1f} (ratio {t_cv1 / t_ours:.1f}), cv2 {default_threads} threads {t_cvn:.1f} "
          f"(ratio {t_cvn / t_ours:.1f}), skimage {t_sk:.1f} (ratio {t_sk / t_ours:.1f})")


if __name__ == "__main__":
    main()
