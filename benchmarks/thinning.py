"""Thinning benchmark: every atstar.thin method against cv2.ximgproc.thinning
(Zhang-Suen) and skimage.morphology.skeletonize, in one run.

Map classes: an all-free 1024x1024 grid, a few large boxes, ~300 random boxes
and discs, mazes (3- and 15-cell corridors), 10 / 30 / 50 % salt noise, the
MovingAI maps, and 50x50 rolling windows with and without the robot and a goal
kept. Each map is thinned by every atstar method ("auto", the default, plus
"bitwise", "contour" and "full-scan") and by OpenCV single-threaded
(cv2.setNumThreads(1)) and with its default threads, on the grid padded with
one obstacle cell and scaled to 0/255 beforehand (its input preparation is not
timed); atstar is timed through its Python API, call overhead included. Every
atstar result is checked to equal OpenCV's cell for cell, and every method
the others'. skimage's skeletonize is a different algorithm (a speed peer,
not an oracle).

Maps: best-of-N time in ms (N = --repeat, 3 for calls slower than 50 ms),
the contenders interleaved round by round, each
timed call after an untimed one, in a seeded random order each round.
Windows: the median of per-call times in µs, over every window and --repeat
passes (interleaved the same way). "picked" is what "auto" ran
(Thinning.method_used); "auto/best" is the default's time over the fastest
atstar method's; ratios peer / auto > 1 mean atstar is faster.

    python benchmarks/thinning.py [--repeat 15] [--windows 400] [--no-full-scan] [--maps TEXT]
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time
from pathlib import Path

import numpy as np

import atstar
from atstar import maps

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests" / "python"))
from shared_data import MOVINGAI  # noqa: E402  ($ATSTAR_MOVINGAI, or ../shared/benchdata/movingai)

MOVINGAI_MAPS = ["arena", "den312d", "lak303d", "brc202d", "ost100d", "Boston_0_512", "maze512-1-0",
                 "8room_000", "random512-10-0"]
METHODS = ["auto", "bitwise", "contour", "full-scan"]
ROBOT, GOAL = (25, 0), (10, 49)  # the planner keeps the robot (rear edge) and a goal cell


def best_ms(runs, repeat):
    """Best-of-`repeat` ms of each (name, setup, fn, rounds) in `runs`, interleaved
    round by round in a seeded random order (so that a load spike from
    another process, or what the contender before leaves behind, hits them
    alike); each timed call follows an untimed one (warm caches)."""
    best = {name: float("inf") for name, *_ in runs}
    order = np.random.default_rng(0)
    for i in range(repeat):
        for j in order.permutation(len(runs)):
            name, setup, fn, rounds = runs[j]
            if i >= rounds:
                continue
            setup()
            fn()
            t0 = time.perf_counter()
            fn()
            best[name] = min(best[name], time.perf_counter() - t0)
    return {name: t * 1e3 for name, t in best.items()}


def median_us(runs, items, repeat):
    """Median per-call µs of each (name, setup, fn) over `items` x `repeat`,
    interleaved by pass, the passes in a seeded random order."""
    times = {name: [] for name, *_ in runs}
    clock = time.perf_counter
    order = np.random.default_rng(0)
    for _ in range(repeat):
        for j in order.permutation(len(runs)):
            name, setup, fn = runs[j]
            setup()
            out = times[name]
            for item in items:
                t0 = clock()
                fn(item)
                out.append(clock() - t0)
    return {name: statistics.median(t) * 1e6 for name, t in times.items()}


def fmt(x, width=10):
    """Three significant digits (small maps take microseconds)."""
    return f"{x:>{width}.3g}" if x < 1000 else f"{x:>{width}.0f}"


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


def map_cases():
    rng = np.random.default_rng(5)
    few = np.ones((1024, 1024), bool)
    for _ in range(4):
        r, c = rng.integers(0, 850, 2)
        few[r:r + int(rng.integers(60, 170)), c:c + int(rng.integers(60, 170))] = False
    cases = [
        ("1024x1024 all free", np.ones((1024, 1024), bool)),
        ("1024x1024, 4 large boxes", few),
        ("1024x1024, 300 boxes and discs",
         maps.random_obstacles((1024, 1024), rectangles=150, discs=150, max_size=60, seed=1)),
        ("512x512 maze, 3-wide corridors", maps.maze((512, 512), corridor=3, wall=2, seed=1)),
        ("1024x1024 maze, 15-wide corridors", maps.maze((1024, 1024), corridor=15, wall=3, seed=1)),
    ]
    for p in (10, 30, 50):
        cases.append((f"1024x1024, {p} % salt noise", np.random.default_rng(p).random((1024, 1024)) >= p / 100))
    if (MOVINGAI / "arena.map").is_file():
        cases += [(name, maps.load_movingai(MOVINGAI / f"{name}.map")) for name in MOVINGAI_MAPS]
    else:
        print(f"(MovingAI maps not found in {MOVINGAI}: skipped; set ATSTAR_MOVINGAI to their folder)")
    return cases


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--repeat", type=int, default=15)
    parser.add_argument("--windows", type=int, default=400)
    parser.add_argument("--no-full-scan", action="store_true", help="skip the slow reference method on maps")
    parser.add_argument("--maps", default="", help="only the maps whose name contains this text (no windows)")
    args = parser.parse_args(argv)
    try:
        import cv2
        from skimage.morphology import skeletonize
    except ImportError as exc:
        sys.exit(f"needs the peers: pip install opencv-contrib-python-headless scikit-image ({exc})")

    default_threads = cv2.getNumThreads()

    def cv(img):
        return cv2.ximgproc.thinning(img, thinningType=cv2.ximgproc.THINNING_ZHANGSUEN)

    methods = [m for m in METHODS if not (args.no_full_scan and m == "full-scan")]
    head = "".join(f"{m:>10}" for m in methods)
    print(f"{'map':<36}{'cells':>8} |{head} {'picked':>16}{'auto/best':>10} |"
          f"{'cv2 1T':>9}{'ratio':>7}{'cv2 ' + str(default_threads) + 'T':>9}{'ratio':>7}{'skimage':>9}{'ratio':>7}")
    print("-" * (36 + 8 + 2 + 10 * len(methods) + 28 + 48))
    probe = atstar.Thinning()

    def one_thread():
        cv2.setNumThreads(1)

    def all_threads():
        cv2.setNumThreads(default_threads)

    def nothing():
        pass

    def rounds(name, setup, fn):
        """--repeat rounds, or 3 for a contender slower than 50 ms a call (its noise is small)."""
        setup()
        t0 = time.perf_counter()
        fn()
        return args.repeat if time.perf_counter() - t0 < 0.05 else min(args.repeat, 3)

    for name, free in map_cases():
        if args.maps not in name:
            continue
        img = np.pad(free.astype(np.uint8) * 255, 1)
        reference = cv(img)[1:-1, 1:-1] > 0
        for m in methods:
            if not np.array_equal(atstar.thin(free, method=m), reference):
                sys.exit(f"{name}: method {m} differs from OpenCV")
        runs = [(m, nothing, lambda m=m: atstar.thin(free, method=m)) for m in methods]
        runs += [("cv1", one_thread, lambda: cv(img)), ("cvn", all_threads, lambda: cv(img)),
                 ("skimage", nothing, lambda: skeletonize(free))]
        times = best_ms([(*run, rounds(*run)) for run in runs], args.repeat)
        probe.thin(free)
        picked = probe.method_used + (f" @{probe.hand_over}" if probe.hand_over else "")
        t_cv1, t_cvn, t_sk = times["cv1"], times["cvn"], times["skimage"]
        auto = times["auto"]
        fastest = min(times[m] for m in methods if m != "auto")
        cols = "".join(fmt(times[m]) for m in methods)
        print(f"{name:<36}{free.size:>8} |{cols} {picked:>16}{auto / fastest:>10.2f} |"
              f"{fmt(t_cv1, 9)}{t_cv1 / auto:>7.1f}{fmt(t_cvn, 9)}{t_cvn / auto:>7.1f}{fmt(t_sk, 9)}{t_sk / auto:>7.1f}",
              flush=True)

    if args.maps:
        return
    # 50x50 windows, per call (µs): plain, and with the robot and a goal kept
    # as the AT* planner does. OpenCV thins the same windows (it has no kept cells).
    ws = windows(args.windows)
    imgs = [np.pad(w.astype(np.uint8) * 255, 1) for w in ws]
    keep = [ROBOT, GOAL]
    for w, img in zip(ws, imgs):
        plain = atstar.thin(w)
        kept = atstar.thin(w, keep)
        if not np.array_equal(plain, cv(img)[1:-1, 1:-1] > 0):
            sys.exit("window: atstar differs from OpenCV")
        for m in methods:
            if not (np.array_equal(atstar.thin(w, method=m), plain)
                    and np.array_equal(atstar.thin(w, keep, method=m), kept)):
                sys.exit(f"window: method {m} differs")
    peers = median_us([("cv1", one_thread, cv), ("cvn", all_threads, cv)], imgs, args.repeat)
    peers.update(median_us([("skimage", nothing, skeletonize)], ws, args.repeat))
    t_cv1, t_cvn, t_sk = peers["cv1"], peers["cvn"], peers["skimage"]
    for label, kept_cells in (("50x50 window (µs, median)", None), ("50x50 window, robot+goal kept (µs)", keep)):
        runs = [(m, nothing, lambda w, m=m, k=kept_cells: atstar.thin(w, k, method=m)) for m in methods]
        times = median_us(runs, ws, args.repeat)
        picked = {probe.thin(w, kept_cells) is not None and probe.method_used for w in ws}
        auto = times["auto"]
        fastest = min(times[m] for m in methods if m != "auto")
        cols = "".join(fmt(times[m]) for m in methods)
        print(f"{label:<36}{2500:>8} |{cols} {'/'.join(sorted(picked)):>16}{auto / fastest:>10.2f} |"
              f"{fmt(t_cv1, 9)}{t_cv1 / auto:>7.1f}{fmt(t_cvn, 9)}{t_cvn / auto:>7.1f}{fmt(t_sk, 9)}{t_sk / auto:>7.1f}")
    print(f"\n{len(ws)} windows x {args.repeat} passes; OpenCV and skimage thin the windows without kept cells.")


if __name__ == "__main__":
    main()
