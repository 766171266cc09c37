"""People as people (issue 30), measured: contacts, driving into people, success, following, heading,
the followed track's error and identity switches, on the generated families (indices 0..N-1, the
sweep's scenes and seeds) and the ETH/UCY files (every track of 10 s or more), for

    tracked        the loop as it is: everyone tracked, every track a body to the safety layer (default)
    followed_only  the same loop with FollowerConfig(track_people=False): the followed person's track alone
                   reaches the safety layer, everyone else is laser points (the loop before issue 30's
                   bodies, on this commit)
    ideal_disc     the first release's sensors: the oracle camera, people as body discs for the laser
    laser_only     the loop as it is with SimConfig(detector_once=True): the detector's detections until the first
                   one of the followed person, none after it (the person kept from the laser alone)

Every counted contact is labelled after the run (atstar.sim.avoidability, outside the timed part): its cause
(drove into, struck while stopped, struck while driving) and whether some admissible motion from 2 s before, knowing
every body's true motion, would have kept clear (avoidable at the search's resolution, or not); the tables give
both rates and name the runs.

Rows go to a CSV as they come (``--resume`` continues one); the tables are printed at the end
(``--report`` prints them from the CSV). "drove into" is a counted contact with a person that the
robot's own motion closed (the contact's "at fault" label: over the last cycle the robot came
nearer to the body held where it is, by more than 0.01 m/s: atstar.sim.contacts.MOVING, stricter than
the 0.1 m/s of issue 30's wording).

    python benchmarks/people.py --families crossing,walking,static,lcorridor --scenes 200
    python benchmarks/people.py --pedestrians biwi_eth,biwi_hotel,crowds_zara02
    python benchmarks/people.py --circle 200 --humans 5      # CrowdNav's circle crossing, invisible
    python benchmarks/people.py --circle 20 --humans 5,10,20 --settings invisible,reactive --models orca,social_force
    python benchmarks/people.py --mixed biwi_hotel,crowds_zara02 --boxes 6   # recorded people and boxes
    python benchmarks/people.py --report --out people.csv

Scene indices 200-399 of every family and crowds_zara03 are held out for the evaluation, and the
circle crossing's indices 1000-1999 (atstar.sim.crowds.EVALUATION_INDICES) are kept for its one run:
refused here.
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

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "tests", "python"))
from shared_data import PEDESTRIANS  # noqa: E402  ($ATSTAR_PEDESTRIANS, or ../shared/pedestrians)

from atstar.follow import FollowerConfig  # noqa: E402
from atstar.sim import SimConfig, simulate  # noqa: E402
from atstar.sim.avoidability import label_contacts  # noqa: E402
from atstar.sweep import SweepSpec, iter_tasks, scene_spec  # noqa: E402

VARIANTS = ("tracked", "followed_only", "ideal_disc", "laser_only")
COLUMNS = ["family", "scenario", "seed", "planner", "variant", "collisions", "people_contacts", "drove_into",
           "struck", "appeared", "struck_stopped", "struck_driving", "avoidable", "not_avoidable", "labels", "success", "following_zone_ratio", "max_dgamma", "p95_dgamma", "target_error_m",
           "target_within", "cycles",
           "target_id_switches", "mota", "idf1", "wall_s"]
DURATION = 25.0
#: "Following": the follower's target within this distance (m) of the person (issue 30 §3, laser only).
WITHIN = 0.5


def circle_tasks(scenes: int, humans: list[int], settings: list[str], models: list[str],
                 planners: tuple[str, ...]) -> list[dict]:
    """The circle crossing's development scenes 0..scenes-1 (atstar.sim.crowds), every crowd size,
    setting and model; refuses the held-out and the evaluation's indices."""
    from atstar.sim.crowds import CROWD_MODELS, EVALUATION_INDICES, SETTINGS

    if scenes > 200:
        raise SystemExit("--circle: scenes 200-399 are held out for the evaluation (at most 200 here)")
    for h in humans:
        if isinstance(h, bool) or not isinstance(h, int) or not 1 <= h <= 50:
            raise SystemExit(f"--humans: {h!r} is not a number of humans from 1 to 50")
    for v, allowed, flag in [(s, SETTINGS, "--settings") for s in settings] + [(m, CROWD_MODELS, "--models")
                                                                             for m in models]:
        if v not in allowed:
            raise SystemExit(f"{flag}: {v!r} is not one of {', '.join(allowed)}")
    out = []
    for n in range(scenes):
        if 200 <= n < 400 or n in EVALUATION_INDICES:  # (cannot happen below 200; kept as the rule)
            raise SystemExit(f"--circle: scene {n} is held out for the evaluation")
        for h in humans:
            for setting in settings:
                for model in models:
                    # the scene's own name (circle_crossing_scenario's)
                    tag = ("" if model == "orca" else "-sf") + ("" if setting == "invisible" else "-reactive")
                    for planner in planners:
                        out.append({"family": f"circle{h}{tag}", "scenario": f"circle{h}{tag}-{n}",
                                    "seed": n * 1009, "planner": planner, "humans": h, "index": n,
                                    "setting": setting, "model": model})
    return out


def tasks(families: list[str], scenes: int, pedestrians: list[str], planners: tuple[str, ...],
          circle: int = 0, humans: int | list[int] = 5, settings: list[str] | None = None,
          models: list[str] | None = None, mixed: list[str] | None = None) -> list[dict]:
    out = circle_tasks(circle, [humans] if isinstance(humans, int) else humans, settings or ["invisible"],
                       models or ["orca"], planners) if circle else []
    for fam in families:
        if scenes > 200:
            raise SystemExit("--scenes: indices 200-399 are held out for the evaluation (at most 200 here)")
        out += list(iter_tasks(SweepSpec(family=fam, scenarios=scenes, planners=planners)))
    for name in pedestrians:
        if name == "crowds_zara03":
            raise SystemExit("--pedestrians: crowds_zara03 is held out for the evaluation")
        path = PEDESTRIANS / f"{name}.txt"
        if not path.is_file():
            raise SystemExit(f"--pedestrians: {path} is missing (set ATSTAR_PEDESTRIANS)")
        out += list(iter_tasks(SweepSpec(family="pedestrians", pedestrians=str(path), planners=planners)))
    for name in mixed or []:
        if name == "crowds_zara03":
            raise SystemExit("--mixed: crowds_zara03 is held out for the evaluation")
        path = PEDESTRIANS / f"{name}.txt"
        if not path.is_file():
            raise SystemExit(f"--mixed: {path} is missing (set ATSTAR_PEDESTRIANS)")
        for t in iter_tasks(SweepSpec(family="pedestrians", pedestrians=str(path), planners=planners)):
            out.append({**t, "family": "mixed", "scenario": f"{t['scenario']}+boxes-0"})
    return out


def run(job: tuple[dict, str, bool]) -> dict:
    task, variant, mot = job
    if str(task["family"]).startswith("circle"):
        from atstar.sim.crowds import circle_crossing_scenario

        spec = circle_crossing_scenario(task["index"], humans=task["humans"],
                                        setting=task.get("setting", "invisible"), model=task.get("model", "orca"))
    elif task["family"] == "mixed":
        from atstar.sim.mixed import mixed_scenario

        follow = int(str(task["scenario"]).split("+")[0].rpartition(":")[2])
        spec = mixed_scenario(task["pedestrians"], follow, 0, boxes=task.get("boxes", 6))
    else:
        spec = scene_spec(task, DURATION)
    config = None
    if variant == "ideal_disc":
        spec = {**spec, "detector": "ideal", "people": {"model": "disc"}}
    elif variant == "followed_only":  # the scenario's own sections go on top of this, as always
        config = SimConfig(follower=FollowerConfig(track_people=False))
    elif variant == "laser_only":
        config = SimConfig(detector_once=True)
    t0 = time.perf_counter()
    r = simulate(spec, task["planner"], seed=task["seed"], config=config)
    wall = time.perf_counter() - t0
    m = r.metrics
    counted = [c for c in r.contacts if not c.appeared]
    scores = r.mot() if mot else None
    labels = label_contacts(r)
    error = np.hypot(r.log["target_x"] - r.log["person_x"], r.log["target_y"] - r.log["person_y"])
    within = int(np.count_nonzero(error <= WITHIN))  # no target (NaN): not within
    causes = [lab.cause for lab in labels]
    return {"family": task["family"], "scenario": task["scenario"], "seed": task["seed"], "planner": task["planner"],
            "variant": variant, "collisions": m["collisions"], "people_contacts": m["collisions_people"],
            "drove_into": sum(c.person and c.at_fault for c in counted),
            "struck": sum(c.person and not c.at_fault for c in counted), "appeared": m["collisions_appeared"],
            "struck_stopped": causes.count("struck while stopped"), "struck_driving": causes.count("struck while driving"),
            "avoidable": sum(lab.avoidable for lab in labels), "not_avoidable": sum(not lab.avoidable for lab in labels),
            "labels": "; ".join(f"{lab.contact.t:.2f} s {lab.contact.kind} {lab.contact.index}"
                                f"{' (person)' if lab.contact.person else ''}: {lab.cause}, "
                                f"{'avoidable' if lab.avoidable else 'not avoidable'}" for lab in labels),
            "success": bool(m["success"]), "following_zone_ratio": m["following_zone_ratio"],
            "max_dgamma": m["max_heading_change_deg"], "p95_dgamma": m["p95_heading_change_deg"],
            # (.get: the script also measures older commits, which have neither)
            "target_error_m": m.get("target_error_m"), "target_id_switches": m.get("target_id_switches"),
            "target_within": within, "cycles": len(error),
            "mota": None if scores is None else round(scores.mota, 4),
            "idf1": None if scores is None else round(scores.idf1, 4), "wall_s": round(wall, 3)}


def _num(rows: list[dict], key: str) -> np.ndarray:
    vals = [r[key] for r in rows]
    return np.array([float(v) for v in vals if v not in (None, "", "None") and math.isfinite(float(v))])


def within(rows: list[dict]) -> str:
    """The share of all the rows' cycles with the target within WITHIN of the person, and the least run's."""
    if not rows or rows[0].get("target_within") in (None, ""):
        return "-"
    hits, cycles = _num(rows, "target_within"), _num(rows, "cycles")
    return f"{100 * hits.sum() / cycles.sum():.1f} % (least run {100 * (hits / cycles).min():.1f} %)"


def report(rows: list[dict]) -> None:
    groups: dict[tuple[str, str, str], list[dict]] = {}
    for r in rows:
        fam = r["family"] if r["family"] not in ("pedestrians", "mixed") else str(r["scenario"]).split(":")[0]
        fam = f"{fam}+boxes" if r["family"] == "mixed" else fam
        groups.setdefault((fam, r["variant"], r["planner"]), []).append(r)
    print("| scenes | variant | planner | runs | with a contact | drove into a person | success | "
          "following zone | max / p95 |Δγ| ° | target error m | target within 0.5 m (cycles) | id switches / run | "
          "MOTA | IDF1 |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    labelled = []
    for (fam, variant, planner), g in sorted(groups.items()):
        n = len(g)
        contact = sum(int(r["collisions"]) > 0 for r in g)
        drove = sum(int(r["drove_into"]) > 0 for r in g)
        success = sum(str(r["success"]) == "True" for r in g)

        def mean(key: str) -> str:
            v = _num(g, key)
            return f"{v.mean():.3f}" if len(v) else "-"

        print(f"| {fam} | {variant} | {planner} | {n} | {contact} ({100 * contact / n:.1f} %) | {drove} | "
              f"{success} ({100 * success / n:.1f} %) | {mean('following_zone_ratio')} | "
              f"{mean('max_dgamma')} / {mean('p95_dgamma')} | {mean('target_error_m')} | {within(g)} | "
              f"{mean('target_id_switches')} | {mean('mota')} | {mean('idf1')} |")
        labelled.append((fam, variant, planner, g))
    print()
    print("Counted contacts by cause and avoidability (avoidable: some admissible motion from 2 s before, knowing the "
          "true tracks, keeps every body clear to 2 s after the onset; not: none found at the search's resolution)")
    print()
    print("| scenes | variant | planner | contacts | drove into | struck while stopped | struck while driving | "
          "avoidable | not avoidable | runs with an avoidable contact | runs with only unavoidable ones |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for fam, variant, planner, g in labelled:
        if not g or "avoidable" not in g[0]:
            continue
        n = len(g)
        total = {k: sum(int(r[k] or 0) for r in g) for k in ("struck_stopped", "struck_driving", "avoidable",
                                                              "not_avoidable")}
        drove = sum(int(r["collisions"]) - int(r["struck_stopped"] or 0) - int(r["struck_driving"] or 0) for r in g)
        contacts = total["avoidable"] + total["not_avoidable"]
        avoid_runs = sum(int(r["avoidable"] or 0) > 0 for r in g)
        only_not = sum(int(r["avoidable"] or 0) == 0 and int(r["not_avoidable"] or 0) > 0 for r in g)

        def pct(k: int, of: int) -> str:
            return f"{k} ({100 * k / of:.1f} %)" if of else "0"

        print(f"| {fam} | {variant} | {planner} | {contacts} | {pct(drove, contacts)} | "
              f"{pct(total['struck_stopped'], contacts)} | {pct(total['struck_driving'], contacts)} | "
              f"{pct(total['avoidable'], contacts)} | {pct(total['not_avoidable'], contacts)} | "
              f"{pct(avoid_runs, n)} | {pct(only_not, n)} |")
    for fam, variant, planner, g in labelled:
        named = [r for r in g if r.get("labels")]
        if named:
            print(f"\n{fam} / {variant} / {planner}, the runs with a counted contact:")
            for r in named:
                print(f"- {r['scenario']} (seed {r['seed']}): {r['labels']}")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--families", default="", help="comma-separated: walking, static, lcorridor, crossing")
    ap.add_argument("--scenes", type=int, default=200)
    ap.add_argument("--pedestrians", default="", help="comma-separated: biwi_eth, biwi_hotel, crowds_zara02")
    ap.add_argument("--circle", type=int, default=0, help="circle crossing scenes 0..N-1 (atstar.sim.crowds)")
    ap.add_argument("--humans", default="5", help="comma-separated: humans of the circle crossing (5, 10, 20)")
    ap.add_argument("--settings", default="invisible", help="comma-separated: invisible, reactive")
    ap.add_argument("--models", default="orca", help="comma-separated crowd models: orca, social_force")
    ap.add_argument("--mixed", default="", help="comma-separated pedestrian files, each with boxes (atstar.sim.mixed)")
    ap.add_argument("--boxes", type=int, default=6, help="boxes of each mixed scene")
    ap.add_argument("--planners", default="atstar,astar")
    ap.add_argument("--variants", default="tracked", help=f"comma-separated, of {', '.join(VARIANTS)}")
    ap.add_argument("--mot", action="store_true", help="score every run's tracks (MOTA, IDF1; slower)")
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--out", default="people.csv")
    ap.add_argument("--resume", action="store_true")
    ap.add_argument("--report", action="store_true", help="only print the tables of --out")
    args = ap.parse_args()
    if args.report:
        with open(args.out) as fh:
            report(list(csv.DictReader(fh)))
        return
    variants = [v for v in args.variants.split(",") if v]
    for v in variants:
        if v not in VARIANTS:
            raise SystemExit(f"--variants: {v!r} is not one of {', '.join(VARIANTS)}")
    if not 0 <= args.boxes <= 50:  # refused before --out is opened (and emptied)
        raise SystemExit(f"--boxes: {args.boxes} is not a number of boxes from 0 to 50")
    try:
        humans = [int(h) for h in args.humans.split(",") if h]
    except ValueError:
        raise SystemExit(f"--humans: expected comma-separated numbers of humans, got {args.humans!r}") from None
    ts = tasks([f for f in args.families.split(",") if f], args.scenes,
               [p for p in args.pedestrians.split(",") if p], tuple(args.planners.split(",")), args.circle,
               humans, [s for s in args.settings.split(",") if s],
               [m for m in args.models.split(",") if m], [m for m in args.mixed.split(",") if m])
    for t in ts:
        t.setdefault("boxes", args.boxes)
    jobs = [(t, v, args.mot) for t in ts for v in variants]
    done = set()
    if args.resume and os.path.exists(args.out):
        with open(args.out) as fh:
            done = {(r["scenario"], r["seed"], r["planner"], r["variant"]) for r in csv.DictReader(fh)}
    jobs = [j for j in jobs if (str(j[0]["scenario"]), str(j[0]["seed"]), j[0]["planner"], j[1]) not in done]
    new = not (args.resume and os.path.exists(args.out))
    t0 = time.time()
    with open(args.out, "w" if new else "a", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=COLUMNS)
        if new:
            w.writeheader()
        with multiprocessing.Pool(args.workers) as pool:
            for i, row in enumerate(pool.imap(run, jobs, chunksize=4), 1):
                w.writerow(row)
                if i % 50 == 0 or i == len(jobs):
                    fh.flush()
                    el = time.time() - t0
                    print(f"{i}/{len(jobs)} runs, {el:.0f} s, ETA {el / i * (len(jobs) - i):.0f} s", file=sys.stderr)
    with open(args.out) as fh:
        report(list(csv.DictReader(fh)))


if __name__ == "__main__":
    main()
