"""Sensors as they are (issue 24), measured: success and following-zone ratio on scenes 0..N-1 of the
walking, static and crossing families, AT* (the sweep's seeds: scene n runs with seed n x 1009), for

    ideal_disc    the oracle camera, people as body discs for the laser (the first release's sensors)
    ideal_legs    the oracle camera, people as two legs
    model_legs    the detector model with its defaults, legs (the default now)
    model2_legs   the detector model at twice its miss and false-positive rates (recall 0.70, 0.30 a frame)
    model_disc    the detector model, body discs
    camgeo_legs   the detector model with the oracle camera's field of view and range (60 deg, 10 m): what
                  the narrower, shorter view costs, apart from the detector's errors

and prints paired differences in percentage points (by scene and seed) with 95 % intervals. Rows are
appended to a CSV as they come (``--resume`` continues one).

    python benchmarks/sensors.py [--scenes 200] [--workers 2] [--out sensors.csv] [--resume]

Scene indices 200-399 of every family are kept for a held-out evaluation: this script refuses them.
"""

from __future__ import annotations

import argparse
import csv
import math
import multiprocessing
import os
import sys
import time

import numpy as np

from atstar.sim import simulate
from atstar.sim.scenarios import crossing_scenario, random_scenario, static_target_scenario

FAMILIES = ("walking", "static", "crossing")
VARIANTS = {
    "ideal_disc": {"detector": "ideal", "people": {"model": "disc"}},
    "ideal_legs": {"detector": "ideal"},
    "model_legs": {},
    "model2_legs": {"detector": {"recall": 0.70, "false_positives": 0.30}},
    "model_disc": {"people": {"model": "disc"}},
    "camgeo_legs": {"detector": {"fov_deg": 60.0, "max_range": 10.0}},
}
COMPARISONS = (  # (label, variant, against)
    ("default detector vs ideal camera (legs)", "model_legs", "ideal_legs"),
    ("2x misses and false positives vs ideal camera (legs)", "model2_legs", "ideal_legs"),
    ("2x misses and false positives vs default detector (legs)", "model2_legs", "model_legs"),
    ("legs vs discs (ideal camera)", "ideal_legs", "ideal_disc"),
    ("legs vs discs (default detector)", "model_legs", "model_disc"),
    ("the camera's 60 deg / 10 m view vs the detector's 57 deg / 8 m (legs)", "camgeo_legs", "model_legs"),
    ("sensors as they are vs the first release's (default vs ideal_disc)", "model_legs", "ideal_disc"),
)
DURATION = 25.0
COLUMNS = ["family", "scene", "seed", "variant", "success", "following_zone_ratio", "target_visible_ratio",
           "collisions", "end_reason", "wall_s"]


def scene(family: str, n: int) -> dict:
    if 200 <= n <= 399:
        raise ValueError(f"scene {n}: indices 200-399 are held out for the evaluation")
    if family == "walking":
        return random_scenario(n, duration=DURATION)
    if family == "static":
        return static_target_scenario(n, duration=DURATION)
    return crossing_scenario(n, duration=DURATION)


def run(task: tuple[str, int, str]) -> dict:
    family, n, variant = task
    spec = scene(family, n)
    spec.update(VARIANTS[variant])
    t0 = time.perf_counter()
    r = simulate(spec, "atstar", seed=n * 1009)
    m = r.metrics
    return {"family": family, "scene": n, "seed": n * 1009, "variant": variant, "success": bool(m["success"]),
            "following_zone_ratio": m["following_zone_ratio"], "target_visible_ratio": m["target_visible_ratio"],
            "collisions": m["collisions"], "end_reason": r.end_reason, "wall_s": round(time.perf_counter() - t0, 3)}


def paired(a: np.ndarray, b: np.ndarray) -> tuple[float, float]:
    """Mean of a - b in percentage points and its 95 % half-width (normal, paired)."""
    d = 100.0 * (a - b)
    half = 1.96 * d.std(ddof=1) / math.sqrt(len(d)) if len(d) > 1 else math.nan
    return float(d.mean()), float(half)


def report(rows: list[dict]) -> None:
    by = {(r["family"], r["variant"]): {} for r in rows}
    for r in rows:
        by[(r["family"], r["variant"])][int(r["scene"])] = r
    print("\n| family | variant | scenes | success % | following zone % | visible % | runs with a contact |")
    print("|---|---|---|---|---|---|---|")
    for family in FAMILIES:
        for variant in VARIANTS:
            got = by.get((family, variant), {})
            if not got:
                continue
            rs = list(got.values())
            s = np.mean([r["success"] in (True, "True") for r in rs]) * 100
            z = np.mean([float(r["following_zone_ratio"]) for r in rs]) * 100
            v = np.mean([float(r["target_visible_ratio"]) for r in rs]) * 100
            c = sum(int(float(r["collisions"])) > 0 for r in rs)
            print(f"| {family} | {variant} | {len(rs)} | {s:.1f} | {z:.1f} | {v:.1f} | {c} |")
    print("\n| comparison | family | success, points (95 %) | following zone, points (95 %) |")
    print("|---|---|---|---|")
    for label, va, vb in COMPARISONS:
        for family in FAMILIES:
            a, b = by.get((family, va), {}), by.get((family, vb), {})
            common = sorted(set(a) & set(b))
            if not common:
                continue
            sa = np.array([a[n]["success"] in (True, "True") for n in common], dtype=float)
            sb = np.array([b[n]["success"] in (True, "True") for n in common], dtype=float)
            za = np.array([float(a[n]["following_zone_ratio"]) for n in common])
            zb = np.array([float(b[n]["following_zone_ratio"]) for n in common])
            (ds, hs), (dz, hz) = paired(sa, sb), paired(za, zb)
            print(f"| {label} | {family} | {ds:+.1f} ± {hs:.1f} | {dz:+.1f} ± {hz:.1f} |")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scenes", type=int, default=200)
    ap.add_argument("--first", type=int, default=0)
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--families", default=",".join(FAMILIES))
    ap.add_argument("--variants", default=",".join(VARIANTS))
    ap.add_argument("--out", default="sensors.csv")
    ap.add_argument("--resume", action="store_true")
    ap.add_argument("--report", action="store_true", help="only print the tables of --out")
    args = ap.parse_args()
    if args.report:
        with open(args.out, newline="") as fh:
            report(list(csv.DictReader(fh)))
        return
    scenes = range(args.first, args.first + args.scenes)
    if any(200 <= n <= 399 for n in scenes):
        sys.exit("scenes 200-399 are held out for the evaluation: use --first 0 --scenes <= 200, or --first 10000")
    todo = [(f, n, v) for f in args.families.split(",") for n in scenes for v in args.variants.split(",")]
    done = set()
    if os.path.exists(args.out):
        if not args.resume:
            sys.exit(f"{args.out} exists: pass --resume to continue it")
        with open(args.out, newline="") as fh:
            done = {(r["family"], int(r["scene"]), r["variant"]) for r in csv.DictReader(fh)}
    todo = [t for t in todo if t not in done]
    new = not os.path.exists(args.out)
    t0 = time.perf_counter()
    with open(args.out, "a", newline="") as fh, multiprocessing.Pool(args.workers) as pool:
        w = csv.DictWriter(fh, fieldnames=COLUMNS)
        if new:
            w.writeheader()
        for k, row in enumerate(pool.imap_unordered(run, todo, chunksize=4), 1):
            w.writerow(row)
            fh.flush()
            if k % 100 == 0:
                print(f"{k}/{len(todo)} runs, {time.perf_counter() - t0:.0f} s", file=sys.stderr)
    with open(args.out, newline="") as fh:
        report(list(csv.DictReader(fh)))


if __name__ == "__main__":
    main()
