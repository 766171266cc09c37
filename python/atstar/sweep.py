"""Evaluation sweeps: N seeded random scenarios x planners x a parameter grid.

Every task (scenario index, planner, parameter combination) is seeded by its
own index, so the rows are identical whichever process or Dask worker runs
them and however many there are. Rows are appended to the CSV as they come,
so an interrupted sweep keeps what it has and ``resume`` skips those tasks.
"""

from __future__ import annotations

import csv
import itertools
import math
import os
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from typing import Any, Callable

import numpy as np

from .sim import METRIC_KEYS, PLANNERS, Laser, SimConfig, simulate

__all__ = ["PARAMETERS", "SweepSpec", "random_scenario", "run_sweep", "run_task", "summarize", "tasks"]

#: Parameters a sweep may vary, with their allowed ranges and defaults.
PARAMETERS: dict[str, tuple[float, float, float]] = {
    "heading_threshold_deg": (1.0, 90.0, 30.0),
    "lookahead": (1.0, 20.0, 4.0),
    "laser_noise": (0.0, 0.2, 0.01),
    "person_speed": (0.05, 0.5, 0.3),
    "obstacle_density": (0.0, 1.0, 0.5),
}
HIST_BINS = np.arange(0.0, 182.0, 2.0)  # |delta gamma| histogram per row, degrees
COLUMNS = ["task", "scenario", "planner", *PARAMETERS, *METRIC_KEYS, "end_reason", "dgamma_hist"]


@dataclass
class SweepSpec:
    """What a sweep runs. ``grid`` maps parameter names to lists of values."""

    scenarios: int = 20
    planners: Sequence[str] = PLANNERS
    grid: dict[str, list[float]] = field(default_factory=dict)
    duration: float = 25.0

    def __post_init__(self) -> None:
        if not isinstance(self.scenarios, int) or self.scenarios < 1:
            raise ValueError(f"scenarios: expected a count >= 1, got {self.scenarios!r}")
        bad = [p for p in self.planners if p not in PLANNERS]
        if bad or not self.planners:
            raise ValueError(f"planners: expected names from {PLANNERS}, got {list(self.planners)!r}")
        for name, values in self.grid.items():
            if name not in PARAMETERS:
                raise ValueError(f"grid: unknown parameter {name!r}; choose from {sorted(PARAMETERS)}")
            if not isinstance(values, (list, tuple)) or not values:
                raise ValueError(f"grid[{name!r}]: expected a non-empty list of values, got {values!r}")
            lo, hi, _ = PARAMETERS[name]
            for v in values:
                if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v) or not lo <= v <= hi:
                    raise ValueError(f"grid[{name!r}]: value {v!r} is not a number in [{lo}, {hi}]")
        if not (math.isfinite(self.duration) and self.duration > 0):
            raise ValueError(f"duration: expected seconds > 0, got {self.duration!r}")

    def combos(self) -> list[dict[str, float]]:
        names = list(PARAMETERS)
        values = [list(self.grid.get(n, [PARAMETERS[n][2]])) for n in names]
        return [dict(zip(names, c)) for c in itertools.product(*values)]


def tasks(spec: SweepSpec) -> list[dict[str, Any]]:
    """All tasks of a sweep, in a fixed order; a task's index is its seed."""
    out: list[dict[str, Any]] = []
    for scenario, combo, planner in itertools.product(range(spec.scenarios), spec.combos(), spec.planners):
        out.append({"task": len(out), "scenario": scenario, "planner": planner, **combo})
    return out


def random_scenario(index: int, *, density: float = 0.5, person_speed: float = 0.3,
                    duration: float = 25.0) -> dict[str, Any]:
    """A seeded random following scene: boxes and discs between the robot and a walking person."""
    rng = np.random.default_rng([index, 7])
    goal_y = float(rng.uniform(-1.5, 1.5))
    waypoints = [[float(x), float(rng.uniform(-1.5, 1.5))] for x in (3.5, 6.0)] + [[10.0, goal_y]]
    return {
        "name": f"random-{index}",
        "duration": duration,
        "robot": {"x": 0.0, "y": 0.0, "theta": 0.0},
        "person": {"kind": "waypoints", "x": 1.8, "y": float(rng.uniform(-0.5, 0.5)), "speed": person_speed,
                   "points": waypoints},
        "obstacles": [],
        "random_obstacles": {"count": int(round(4 + 16 * density)), "x": [2.0, 9.5], "y": [-2.5, 2.5],
                             "size": [0.3, 0.8], "seed": int(rng.integers(1 << 30)),
                             "keep_clear": [[0.0, 0.0], [1.8, 0.0], *waypoints]},
    }


def run_task(task: dict[str, Any], duration: float = 25.0) -> dict[str, Any]:
    """One task -> one tidy row (metrics, parameters, a histogram of |delta gamma| per cycle)."""
    cfg = SimConfig(heading_threshold_deg=float(task["heading_threshold_deg"]), lookahead=float(task["lookahead"]),
                    laser=Laser(noise=float(task["laser_noise"])))
    spec = random_scenario(int(task["scenario"]), density=float(task["obstacle_density"]),
                           person_speed=float(task["person_speed"]), duration=duration)
    run = simulate(spec, task["planner"], seed=int(task["task"]), config=cfg)
    g = run.log["desired_heading"]
    g = g[np.isfinite(g)]
    dg = np.degrees(np.abs((np.diff(g) + np.pi) % (2 * np.pi) - np.pi)) if len(g) > 1 else np.zeros(0)
    hist, _ = np.histogram(dg, bins=HIST_BINS)
    row = {k: task[k] for k in ("task", "scenario", "planner", *PARAMETERS)}
    row.update(run.metrics)
    row["end_reason"] = run.end_reason
    row["dgamma_hist"] = " ".join(str(int(v)) for v in hist)
    return row


def _done(path: str) -> set[int]:
    if not os.path.exists(path):
        return set()
    with open(path, newline="") as fh:
        reader = csv.DictReader(fh)
        if reader.fieldnames != COLUMNS:
            raise ValueError(f"{path}: not a sweep file of this version (columns differ); remove it or pick another --out")
        return {int(r["task"]) for r in reader}


def run_sweep(spec: SweepSpec, out_csv: str, *, workers: int = 1, dask: str | None = None, resume: bool = False,
              progress: Callable[[int, int], None] | None = None, client: Any = None) -> list[dict[str, Any]]:
    """Run a sweep, appending rows to ``out_csv``; returns all rows sorted by task.

    ``workers`` > 1 uses a local process pool; ``dask`` (an address such as
    tcp://host:8786) or ``client`` (a dask.distributed Client) runs the tasks
    on a Dask cluster. With ``resume``, tasks already in ``out_csv`` are
    skipped; without it an existing file is an error.
    """
    if not isinstance(workers, int) or workers < 1:
        raise ValueError(f"workers: expected a count >= 1, got {workers!r}")
    all_tasks = tasks(spec)
    if os.path.exists(out_csv) and not resume:
        raise ValueError(f"{out_csv} exists: pass resume=True (--resume) to continue it, or remove it")
    done = _done(out_csv) if resume else set()
    todo = [t for t in all_tasks if t["task"] not in done]
    new_file = not os.path.exists(out_csv)
    with open(out_csv, "a", newline="") as fh:
        writer = csv.DictWriter(fh, fieldnames=COLUMNS)
        if new_file:
            writer.writeheader()
            fh.flush()
        count = len(done)
        for row in _execute(todo, spec.duration, workers, dask, client):
            writer.writerow(row)
            fh.flush()
            count += 1
            if progress:
                progress(count, len(all_tasks))
    return read_rows(out_csv)


def _execute(todo: list[dict[str, Any]], duration: float, workers: int, dask: str | None,
             client: Any) -> Iterable[dict[str, Any]]:
    if client is not None or dask:
        from dask.distributed import Client, as_completed

        own = client is None
        c = client if client is not None else Client(dask)
        try:
            futures = c.map(run_task, todo, duration=duration, pure=False)
            for fut in as_completed(futures):
                yield fut.result()
        finally:
            if own:
                c.close()
        return
    if workers == 1:
        for t in todo:
            yield run_task(t, duration)
        return
    from concurrent.futures import ProcessPoolExecutor
    from concurrent.futures import as_completed as done_first

    with ProcessPoolExecutor(max_workers=workers) as pool:
        futs = [pool.submit(run_task, t, duration) for t in todo]
        for f in done_first(futs):
            yield f.result()


def read_rows(path: str) -> list[dict[str, Any]]:
    """Rows of a sweep CSV, typed, sorted by task."""
    with open(path, newline="") as fh:
        rows = list(csv.DictReader(fh))
    out = []
    for r in rows:
        row: dict[str, Any] = {}
        for k, v in r.items():
            if k in ("planner", "end_reason", "dgamma_hist"):
                row[k] = v
            elif k in ("task", "scenario"):
                row[k] = int(v)
            else:
                row[k] = None if v in ("", "None") else float(v)
        out.append(row)
    return sorted(out, key=lambda r: r["task"])


def summarize(rows: list[dict[str, Any]], by: Sequence[str] = ("planner",)) -> list[dict[str, Any]]:
    """Mean and 95 % confidence interval (normal approximation) of the main metrics per group."""
    keys = ["max_heading_change_deg", "mean_heading_change_deg", "heading_changes_over_threshold", "collisions",
            "min_clearance_m", "mean_follow_distance_m", "path_length_m", "time_to_reach_s"]
    groups: dict[tuple[Any, ...], list[dict[str, Any]]] = {}
    for r in rows:
        groups.setdefault(tuple(r[b] for b in by), []).append(r)
    out = []
    for g, rs in sorted(groups.items(), key=lambda kv: [str(x) for x in kv[0]]):
        s: dict[str, Any] = dict(zip(by, g))
        s["runs"] = len(rs)
        s["collision_rate"] = float(np.mean([(r["collisions"] or 0) > 0 for r in rs]))
        for k in keys:
            v = np.array([r[k] for r in rs if r[k] is not None], dtype=float)
            s[k] = float(v.mean()) if len(v) else None
            s[k + "_ci95"] = float(1.96 * v.std(ddof=1) / math.sqrt(len(v))) if len(v) > 1 else None
        out.append(s)
    return out
