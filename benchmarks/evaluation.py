"""The evaluation of ALGORITHM.md §10-12 / the Results (docs/results.md): sweeps over the
scene families with every planner, paired by scene, and their tables.

    python benchmarks/evaluation.py run [--out eval] [--workers 2]     # the sweeps (offline, about an hour)
    python benchmarks/evaluation.py report [--out eval]                # the Results' tables from rows.csv files

The sweeps (scene indices 0-199; the tuning scenes of benchmarks/tune.py are
10000 on, disjoint):
  walking       200 random walking scenes, every planner
  static        200 static-target scenes (a person standing 5-9 m ahead behind low boxes), every planner
  biwi_hotel    every hotel track of 10 s or more, every planner
  biwi_eth      every eth track of 10 s or more, every planner
  crowds_zara02 every UCY zara02 track of 10 s or more, every planner (the pedestrian files are read from
                $ATSTAR_PEDESTRIANS, by default ../shared/pedestrians beside the checkout)
  grid-walking  60 walking scenes x follow_distance 1, 2, 3 m x v_max 0.5, 1.0, 1.5 m/s, AT* and A* (both pairs)
  grid-static   the same on static-target scenes
"""

from __future__ import annotations

import argparse
import os
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests" / "python"))
from shared_data import PEDESTRIANS  # noqa: E402  ($ATSTAR_PEDESTRIANS, or ../shared/pedestrians)

from atstar.sim import PLANNERS  # noqa: E402
from atstar.stats import student_t_interval, wilson_interval  # noqa: E402
from atstar.sweep import SweepSpec, read_rows, run_sweep  # noqa: E402

PAIRS = ["atstar", "astar", "atstar_paper", "astar_paper"]
GRID = {"follow_distance": [1.0, 2.0, 3.0], "v_max": [0.5, 1.0, 1.5]}


def sweeps() -> dict[str, SweepSpec]:
    out = {"walking": SweepSpec(scenarios=200, family="walking", planners=PLANNERS),
           "static": SweepSpec(scenarios=200, family="static", planners=PLANNERS, duration=15.0)}
    for name in ("biwi_hotel", "biwi_eth", "crowds_zara02"):
        path = PEDESTRIANS / f"{name}.txt"
        if path.is_file():
            out[name] = SweepSpec(family="pedestrians", pedestrians=str(path), planners=PLANNERS)
        else:
            print(f"{name}: {path} not found, its sweep is left out (set ATSTAR_PEDESTRIANS to the folder of the "
                  "ETH BIWI files)", file=sys.stderr)
    out["grid-walking"] = SweepSpec(scenarios=60, family="walking", planners=PAIRS, grid=GRID)
    out["grid-static"] = SweepSpec(scenarios=60, family="static", planners=PAIRS, grid=GRID, duration=15.0)
    return out


def run(out: str, workers: int) -> None:
    os.makedirs(out, exist_ok=True)
    for name, spec in sweeps().items():
        path = os.path.join(out, f"{name}.csv")
        t0 = time.perf_counter()
        rows = run_sweep(spec, path, workers=workers, resume=os.path.exists(path))
        print(f"{name}: {len(rows)} runs, {time.perf_counter() - t0:.0f} s", flush=True)


def _mean_ci(v: list[float]) -> str:
    a = np.array([x for x in v if x is not None], dtype=float)
    if len(a) < 2:
        return "-"
    return f"{a.mean():.1f} ± {student_t_interval(a):.1f}"


def _rate(hits: int, n: int) -> str:
    lo, hi = wilson_interval(hits, n)
    return f"{100 * hits / n:.1f} % [{100 * lo:.1f}, {100 * hi:.1f}]"


def family_table(rows: list[dict], title: str) -> str:
    by: dict[str, dict[str, dict]] = {}
    for r in rows:
        by.setdefault(r["planner"], {})[r["scenario"]] = r
    planners = [p for p in PLANNERS if p in by]
    scenes = sorted(set.intersection(*(set(v) for v in by.values())))
    n = len(scenes)
    lines = [f"**{title}** ({n} scenes, every planner on the same scenes and seeds)", "",
             "| planner | runs with a contact | contacts (people) | at-fault runs | success | max \\|Δγ\\| (°) | "
             "p95 \\|Δγ\\| (°) | mean \\|Δγ\\| (°) | path vs A\\* | follow (m) | following zone | "
             "vs AT\\*: max \\|Δγ\\| diff (°) | wins / ties / losses |",
             "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|"]
    base = by.get("astar")
    ref = by.get("atstar")
    for p in planners:
        rs = [by[p][s] for s in scenes]
        path = "-"
        if base is not None:
            ratio = [by[p][s]["path_length_m"] / base[s]["path_length_m"] for s in scenes
                     if base[s]["path_length_m"] and by[p][s]["path_length_m"] is not None]
            path = f"{100 * (np.mean(ratio) - 1):+.1f} %"
        diff, wlt = "-", "-"
        if ref is not None and p != "atstar":
            d = np.array([(by[p][s]["max_heading_change_deg"] or 0.0) - (ref[s]["max_heading_change_deg"] or 0.0)
                          for s in scenes])
            diff = f"{d.mean():+.1f} ± {student_t_interval(d):.1f}" if len(d) > 1 else "-"
            # AT*'s wins, ties, losses on max |Δγ| per scene (a tie: within 0.5°)
            wlt = f"{int((d > 0.5).sum())} / {int((np.abs(d) <= 0.5).sum())} / {int((d < -0.5).sum())}"
        contacts = int(sum(r["collisions"] or 0 for r in rs))
        people = int(sum(r["collisions_people"] or 0 for r in rs))
        lines.append(
            f"| {p} | {_rate(sum((r['collisions'] or 0) > 0 for r in rs), n)} | {contacts} ({people}) | "
            f"{_rate(sum((r['collisions_at_fault'] or 0) > 0 for r in rs), n)} | "
            f"{_rate(sum(bool(r['success']) for r in rs), n)} | {_mean_ci([r['max_heading_change_deg'] for r in rs])} | "
            f"{_mean_ci([r['p95_heading_change_deg'] for r in rs])} | {_mean_ci([r['mean_heading_change_deg'] for r in rs])} | "
            f"{path} | {np.mean([r['mean_follow_distance_m'] for r in rs]):.2f} | "
            f"{np.mean([r['following_zone_ratio'] for r in rs]):.2f} | {diff} | {wlt} |")
    return "\n".join(lines)


def grid_table(rows: list[dict], title: str) -> str:
    lines = [f"**{title}**: AT\\* minus A\\* per scene (mean ± 95 % t), recommended pair and paper pair; "
             "scenes where the two differ at all", "",
             "| follow distance | v_max | AT\\* − A\\* max \\|Δγ\\| (°) | differ | paper AT\\* − A\\* (°) | differ |",
             "|---:|---:|---:|---:|---:|---:|"]
    cells: dict[tuple, dict[str, dict]] = {}
    for r in rows:
        cells.setdefault((r["follow_distance"], r["v_max"]), {}).setdefault(r["planner"], {})[r["scenario"]] = r
    for (fd, vm), by in sorted(cells.items()):
        out = []
        for a, b in (("atstar", "astar"), ("atstar_paper", "astar_paper")):
            scenes = sorted(set(by[a]) & set(by[b]))
            d = np.array([(by[a][s]["max_heading_change_deg"] or 0) - (by[b][s]["max_heading_change_deg"] or 0)
                          for s in scenes])
            out += [f"{d.mean():+.1f} ± {student_t_interval(d):.1f}", f"{int((np.abs(d) > 1e-9).sum())} / {len(d)}"]
        lines.append(f"| {fd:g} m | {vm:g} m/s | {out[0]} | {out[1]} | {out[2]} | {out[3]} |")
    return "\n".join(lines)


def report(out: str) -> None:
    titles = {"walking": "Walking people, random boxes and discs", "static": "Static targets behind low boxes",
              "biwi_hotel": "Real pedestrians, ETH BIWI hotel", "biwi_eth": "Real pedestrians, ETH BIWI eth",
              "crowds_zara02": "Real pedestrians, UCY zara02"}
    for name, title in titles.items():
        path = os.path.join(out, f"{name}.csv")
        if os.path.exists(path):
            print(family_table(read_rows(path), title) + "\n")
    for name in ("grid-walking", "grid-static"):
        path = os.path.join(out, f"{name}.csv")
        if os.path.exists(path):
            print(grid_table(read_rows(path), name) + "\n")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("what", choices=("run", "report"))
    ap.add_argument("--out", default="eval")
    ap.add_argument("--workers", type=int, default=2)
    args = ap.parse_args()
    if args.what == "run":
        run(args.out, args.workers)
    else:
        report(args.out)
    return None


if __name__ == "__main__":
    sys.exit(main())
