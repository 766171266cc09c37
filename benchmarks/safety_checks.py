"""The safety layer's checks compared (docs/algorithm.md §11): every contact
counted, per scene family and check.

Families: ``crowd`` (CrowdNav-like walkers, tuning indices 10000+),
``walking`` and ``static`` (tuning indices 10000+), ``door`` (door passages
0-49), ``lcorridor`` (0-19), ``builtin`` (the built-in scenes x seeds 0-4), and
the pedestrian files ``eth``, ``hotel``, ``zara02`` (every followable track,
the evaluation sweep's seeds n x 1009). Checks: ``rollout``,
``velocity_obstacle``, ``none`` (the collision monitor alone). Scenes 200-399
of the generated families and crowds_zara03 are held out and never run here.

    python benchmarks/safety_checks.py --families crowd,walking,static --checks rollout,velocity_obstacle,none
    python benchmarks/safety_checks.py --families eth,hotel,zara02 --checks rollout --json out.json

``--families encounters`` runs the safety stage alone on synthetic encounters
with known predictions (see :func:`encounter`): the checks compared where the
predictions are right, as the multi-person tracker will provide them.

``--specs-out FILE`` writes the scenes (JSON) instead of running them, and
``--specs-in FILE`` runs scenes from such a file: the same scenes can then be
run by another checkout (e.g. main before the safety layer, ``--checks main``).
"""

from __future__ import annotations

import argparse
import json
import os
import time
from concurrent.futures import ProcessPoolExecutor
from dataclasses import fields
from typing import Any

import numpy as np

import atstar.sim as sim
from atstar.follow import FollowerConfig
from atstar.frames import arc_pose
from atstar.sim.runner import SimConfig

PEDESTRIANS = os.environ.get("ATSTAR_PEDESTRIANS", "/work/shared/pedestrians")
FILES = {"eth": "biwi_eth.txt", "hotel": "biwi_hotel.txt", "zara02": "crowds_zara02.txt"}
TUNING = 10000


def family_specs(name: str, n: int) -> list[tuple[dict[str, Any], int]]:
    from atstar.sim.safety_scenes import crowd_scenario, door_scenario, office_door_scenario
    from atstar.sim.scenarios import l_corridor, random_scenario, static_target_scenario

    if name == "crowd":
        return [(crowd_scenario(TUNING + i), TUNING + i) for i in range(n)]
    if name == "walking":
        return [(random_scenario(TUNING + i), TUNING + i) for i in range(n)]
    if name == "static":
        return [(static_target_scenario(TUNING + i), TUNING + i) for i in range(n)]
    if name == "door":
        return [(door_scenario(i), i) for i in range(min(n, 50))]
    if name == "lcorridor":
        return [(l_corridor(i, lead=6.0, corner=(1.0, 2.0)), i) for i in range(min(n, 20))]
    if name == "builtin":
        return [(sim.scenario(s), seed) for s in sorted(sim.SCENARIOS) for seed in range(5)]
    if name == "office":
        return [(office_door_scenario(), seed) for seed in range(min(n, 5))]
    if name in FILES:
        from atstar.sim.pedestrians import default_step, followable, pedestrian_scenario, pedestrian_tracks

        path = os.path.join(PEDESTRIANS, FILES[name])
        ids = followable(pedestrian_tracks(path, default_step(path)))
        return [(pedestrian_scenario(path, pid), k * 1009) for k, pid in enumerate(ids)][:n]
    raise ValueError(f"family: unknown {name!r}")


def one(job: tuple[dict[str, Any], int, str, str]) -> dict[str, Any]:
    spec, seed, check, planner = job
    names = {f.name for f in fields(FollowerConfig)}
    follower = FollowerConfig(safety_check=check) if "safety_check" in names and check != "main" else FollowerConfig()
    t0 = time.perf_counter()
    run = sim.simulate(spec, planner, seed=seed, config=SimConfig(follower=follower))
    m = run.metrics
    states = run.log["state"]
    safety = run.log["safety"] if "safety" in run.log else np.array([])
    return {"collisions": m["collisions"], "people": m["collisions_people"], "gap": m["min_gap_people_m"],
            "stops": m["emergency_stops"], "success": bool(m["success"]), "zone": m["following_zone_ratio"] or 0.0,
            "blocked": float(np.isin(states, ("blocked", "waiting", "recovering")).mean()),
            "monitor": float((safety != "none").mean()) if len(safety) else 0.0, "cycles": m["cycles"],
            "s": time.perf_counter() - t0}


def encounter(job: tuple[int, str]) -> dict[str, Any]:
    """The safety stage alone with known inputs (as a unit test feeds it): a robot wanting (1.0, 0.0)
    straight on; one walker on a collision course (straight, 0.8-1.5 m/s, from any direction, meeting
    the robot's line 1.5-3 s on), predicted at its true constant velocity; 6 s. Contact, the least gap,
    emergency stops and progress (distance along the robot's line / 6 m)."""
    index, check = job
    rng = np.random.default_rng([index, 23])
    tm, speed, phi = float(rng.uniform(1.5, 3.0)), float(rng.uniform(0.8, 1.5)), float(rng.uniform(-np.pi, np.pi))
    wv = speed * np.array([np.cos(phi), np.sin(phi)])
    w0 = np.array([tm * 1.0, 0.0]) - wv * tm
    if np.hypot(*w0) < 1.0:  # it would start on top of the robot
        w0 = w0 + 1.0 * wv / speed * -1.0
    from atstar.follow import PredictedPeople, Safety

    safety = Safety(FollowerConfig(safety_check=check))
    x = y = th = 0.0
    v = w = 0.0
    dt, k = 0.1, 21
    t_pred = np.arange(k) * dt
    gap, stops, t0 = np.inf, 0, time.perf_counter()
    state = "none"
    for n in range(60):
        wp = w0 + wv * n * dt
        c, sn = np.cos(th), np.sin(th)
        rel = np.array([c * (wp[0] - x) + sn * (wp[1] - y), -sn * (wp[0] - x) + c * (wp[1] - y)])
        rv = np.array([c * wv[0] + sn * wv[1], -sn * wv[0] + c * wv[1]])
        people = PredictedPeople.of((rel + rv * t_pred[:, None])[None], np.full((1, k), 0.3), [False], dt)
        r = safety.step((1.0, 0.0), (v, w), np.zeros((0, 2)), people, dt)
        stops += r.action == "emergency" and state != "emergency"
        state = r.action
        v, w = r.v, r.omega
        for sub in range(4):  # the motion of the cycle in pieces, contact tested at each
            h = dt / 4
            x, y, th = arc_pose(v, w, h, (x, y, th))
            pw = w0 + wv * (n * dt + (sub + 1) * h)
            gap = min(gap, float(np.hypot(pw[0] - x, pw[1] - y)) - 0.55)
    return {"collisions": int(gap < 0), "people": int(gap < 0), "gap": gap, "stops": stops, "success": gap >= 0,
            "zone": x / 6.0, "blocked": 0.0, "monitor": 0.0, "cycles": 60, "s": time.perf_counter() - t0}


def summary(rows: list[dict[str, Any]]) -> dict[str, Any]:
    gaps = [r["gap"] for r in rows if r["gap"] is not None]
    n = len(rows)
    return {"runs": n, "contact_runs": sum(r["collisions"] > 0 for r in rows),
            "contacts": sum(r["collisions"] for r in rows), "people_contacts": sum(r["people"] for r in rows),
            "median_min_gap_people_m": round(float(np.median(gaps)), 3) if gaps else None,
            "emergency_stops": sum(r["stops"] for r in rows), "success": sum(r["success"] for r in rows),
            "following_zone_ratio": round(float(np.mean([r["zone"] for r in rows])), 3),
            "blocked_ratio": round(float(np.mean([r["blocked"] for r in rows])), 4),
            "realtime_x": round(sum(r["cycles"] for r in rows) * 0.1 / sum(r["s"] for r in rows), 1)}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--families", default="crowd,walking,static")
    ap.add_argument("--checks", default="rollout,velocity_obstacle,none")
    ap.add_argument("--planner", default="atstar")
    ap.add_argument("--scenes", type=int, default=40)
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--json", default=None, help="write the summaries here")
    ap.add_argument("--specs-out", default=None)
    ap.add_argument("--specs-in", default=None)
    args = ap.parse_args()
    if args.families == "encounters":
        print(f"{'check':<19}{'encounters':>11}{'contacts':>9}{'gap med':>8}{'e-stops':>8}{'progress':>9}")
        with ProcessPoolExecutor(args.workers) as pool:
            for check in args.checks.split(","):
                rows = list(pool.map(encounter, [(i, check) for i in range(TUNING, TUNING + args.scenes)],
                                     chunksize=8))
                print(f"{check:<19}{len(rows):>11}{sum(r['collisions'] for r in rows):>9}"
                      f"{np.median([r['gap'] for r in rows]):>8.3f}{sum(r['stops'] for r in rows):>8}"
                      f"{np.mean([r['zone'] for r in rows]):>9.3f}", flush=True)
        return
    if args.specs_in:
        with open(args.specs_in) as fh:
            families = {k: [(s, seed) for s, seed in v] for k, v in json.load(fh).items()}
    else:
        families = {f: family_specs(f, args.scenes) for f in args.families.split(",")}
    if args.specs_out:
        with open(args.specs_out, "w") as fh:
            json.dump(families, fh)
        return
    out: dict[str, Any] = {}
    print(f"{'family':<10}{'check':<19}{'runs':>5}{'contact runs':>13}{'people':>7}{'gap med':>8}{'e-stops':>8}"
          f"{'success':>8}{'zone':>6}{'blocked':>8}{'x real':>7}")
    with ProcessPoolExecutor(args.workers) as pool:
        for fam, specs in families.items():
            for check in args.checks.split(","):
                rows = list(pool.map(one, [(s, seed, check, args.planner) for s, seed in specs], chunksize=2))
                s = summary(rows)
                out[f"{fam}/{check}"] = s
                print(f"{fam:<10}{check:<19}{s['runs']:>5}{s['contact_runs']:>13}{s['people_contacts']:>7}"
                      f"{s['median_min_gap_people_m'] if s['median_min_gap_people_m'] is not None else '-':>8}"
                      f"{s['emergency_stops']:>8}{s['success']:>8}{s['following_zone_ratio']:>6}"
                      f"{s['blocked_ratio']:>8}{s['realtime_x']:>7}", flush=True)
    if args.json:
        with open(args.json, "w") as fh:
            json.dump(out, fh, indent=1)


if __name__ == "__main__":
    main()
