"""``atstar sweep``: the scenes of a family (random walking scenes, static targets, L corridors,
walkers crossing, real pedestrian tracks) x planners x a parameter grid."""

from __future__ import annotations

import argparse
import csv
import json
import os
from typing import Any

from .._files import open_replacing, replacing
from ._common import MissingExtra, Progress, text_table, writable_dir


def _grid(items: list[str] | None) -> dict[str, list[float]]:
    grid: dict[str, list[float]] = {}
    for item in items or []:
        name, sep, values = item.partition("=")
        if not sep:
            raise ValueError(f"--grid: expected NAME=V1,V2,..., got {item!r}")
        try:
            grid[name] = [float(v) for v in values.split(",") if v]
        except ValueError:
            raise ValueError(f"--grid {name}: values must be numbers, got {values!r}") from None
    return grid


def _sweep(args: argparse.Namespace) -> int:
    from .. import plot
    from ..sweep import COLUMNS, SweepSpec, require_dask, run_sweep, summarize, task_count
    from .simulate import planner_list

    grid = _grid(args.grid)
    family = "pedestrians" if args.pedestrians else args.family
    follow = _ids(args.follow) if args.follow else None
    if follow and not args.pedestrians:
        raise ValueError("--follow: pedestrian ids go with --pedestrians FILE")
    spec = SweepSpec(scenarios=args.scenarios, planners=planner_list(args.planners, "--planners"), grid=grid,
                     duration=args.duration, family=family, pedestrians=args.pedestrians,
                     follow=follow)  # validated here, before any work starts
    if args.dask:
        try:
            require_dask()
        except ImportError as exc:
            raise MissingExtra(f"--dask: {exc}") from None
    csv_path = os.path.join(args.out, "rows.csv")
    if os.path.exists(csv_path) and not args.resume:
        raise ValueError(f"--out: {csv_path} holds an earlier sweep: --resume continues it; or remove it, or "
                         "choose another --out")
    writable_dir(args.out)
    bar = Progress(task_count(spec), "sweep", quiet=args.json, unit="runs")
    state = {"last": 0}

    def advance(done: int, total: int) -> None:
        bar.advance(done - state["last"])
        state["last"] = done

    try:
        rows = run_sweep(spec, csv_path, workers=args.workers, dask=args.dask, resume=args.resume, progress=advance)
    except KeyboardInterrupt:
        kept = f"{state['last']} of {bar.total} runs are" if state["last"] else "the finished runs are"
        raise KeyboardInterrupt(f"{kept} in {csv_path}; --resume runs the rest") from None
    try:
        import pyarrow as pa
        import pyarrow.parquet as pq

        with replacing(os.path.join(args.out, "rows.parquet")) as part:
            pq.write_table(pa.Table.from_pylist(rows), part)
    except ImportError:
        pass
    by = ["planner"] + [k for k, v in grid.items() if len(v) > 1]
    summary = summarize(rows, by=by)
    with open_replacing(os.path.join(args.out, "summary.csv"), "w", newline="") as fh:
        writer = csv.DictWriter(fh, fieldnames=list(summary[0]))
        writer.writeheader()
        writer.writerows(summary)
    plot.save_sweep_plots(args.out, rows)
    if args.json:
        print(json.dumps({"tasks": len(rows), "summary": summary}, indent=2))
        return 0
    columns = [("max|Δγ|°", "max_heading_change_deg", 1), ("±95%", "max_heading_change_deg_ci95", 1),
               ("p95°", "p95_heading_change_deg", 1), (">thr", "heading_changes_over_threshold", 2),
               ("at fault", "at_fault_rate", 3), ("success", "success_rate", 3),
               ("follow m", "mean_follow_distance_m", 2), ("visible", "target_visible_ratio", 2),
               ("path m", "path_length_m", 2)]
    cells = [[" ".join(str(s[b]) for b in by), str(s["runs"]), *(_num(s[k], d) for _, k, d in columns)]
             for s in summary]
    print(text_table(["group", "runs", *(h for h, _, _ in columns)], cells, "l" + "r" * (1 + len(columns))))
    print(f"\nwrote rows.csv ({len(COLUMNS)} columns), summary.csv and plots to {args.out}/")
    return 0


def _ids(text: str) -> list[int]:
    try:
        return [int(v) for v in text.split(",") if v.strip()]
    except ValueError:
        raise ValueError(f"--follow: expected a comma list of pedestrian ids, got {text!r}") from None


def _num(value: Any, digits: int) -> str:
    return "-" if value is None else f"{value:.{digits}f}"


def register(sub: Any) -> None:
    from ..sim import PLANNERS
    from ..sweep import FAMILIES, PARAMETERS

    sweep = sub.add_parser(
        "sweep",
        help="an evaluation sweep: scenes of a family x planners x a parameter grid",
        description="Run N seeded scenes of a family (walking: a person walking through random boxes and discs; "
        "static: a person standing 5-9 m ahead behind low boxes; lcorridor: the person turns out of sight round "
        "a corner; crossing: 1-3 walkers cross between the robot and the person, hiding them for 0.5 s or more, "
        "scenes crossing-N, not the built-in scene 'crossing' of atstar run) or every real pedestrian track of an ETH/UCY file, with every planner and every combination "
        "of the --grid values; write one row per run to rows.csv (and rows.parquet with pyarrow), a summary "
        "(means with 95 % Student-t intervals, rates with 95 % Wilson intervals, per planner and varied "
        "parameter) and plots. Every planner runs a scene with the same seed (paired comparisons); the rows are "
        "the same for any --workers and on Dask. Ctrl-C stops at once and keeps the finished rows (--resume "
        f"continues). Parameters: {', '.join(PARAMETERS)}.",
    )
    sweep.add_argument("--family", choices=[f for f in FAMILIES if f != "pedestrians"], default="walking",
                       help="the scenes (default: walking)")
    sweep.add_argument("--pedestrians", default=None, metavar="FILE",
                       help="real pedestrian tracks (frame ped_id x y): every track of 10 s or more")
    sweep.add_argument("--follow", default=None, metavar="IDS", help="with --pedestrians: only these ids (comma list)")
    sweep.add_argument("--scenarios", type=int, default=20, help="scenes of the family (default: 20)")
    sweep.add_argument("--planners", default=",".join(PLANNERS), help=f"comma list (default: {','.join(PLANNERS)})")
    sweep.add_argument("--grid", action="append", metavar="NAME=V1,V2",
                       help="vary a parameter, e.g. --grid heading_threshold_deg=20,30,45 (repeatable)")
    sweep.add_argument("--duration", type=float, default=25.0, help="simulated seconds per run (default: 25)")
    sweep.add_argument("--workers", type=int, default=os.cpu_count() or 1,
                       help="local worker processes (default: one per CPU core)")
    sweep.add_argument("--dask", default=None, metavar="ADDRESS", help="run on a Dask cluster, e.g. tcp://host:8786 (needs the dask extra: "
                       "python -m pip install 'atstar[dask]')")
    sweep.add_argument("--out", default="atstar-sweep", help="output folder (default: ./atstar-sweep)")
    sweep.add_argument("--resume", action="store_true", help="continue an interrupted sweep in --out")
    sweep.add_argument("--json", action="store_true", help="print the summary as JSON")
    sweep.set_defaults(func=_sweep)
