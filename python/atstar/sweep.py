"""Evaluation sweeps: scenes of a family x planners x a parameter grid.

Families: "walking" (N seeded random scenes, a person walking through
boxes and discs), "static" (N seeded scenes, a person standing 5-9 m ahead
behind low boxes), "lcorridor" (N seeded L-shaped corridors, the person turning
out of sight), "crossing" (N seeded scenes, 1-3 walkers crossing between the
robot and the person; scene ids crossing-N, not the built-in scene
"crossing") and "pedestrians" (the real tracks of an ETH/UCY file). Every run
of a scene and parameter combination has the same seed for every planner
(common random numbers: the comparison is paired by scene), so the rows are
identical whichever process or Dask worker runs them and however many there are. Tasks are generated lazily and handed out a
few at a time, so a sweep of any size starts at once. Rows are appended to
the CSV as they come, so an interrupted sweep (Ctrl-C stops the workers at
once) keeps what it has and ``resume`` skips those tasks.
"""

from __future__ import annotations

import csv
import itertools
import math
import os
import queue
import signal
from collections.abc import Generator, Iterator, Sequence
from dataclasses import dataclass, field
from typing import Any, Callable

import numpy as np

from .follow import FollowerConfig
from .sim import METRIC_KEYS, PLANNERS, Laser, SimConfig, simulate
from .sim.pedestrians import default_step, followable, pedestrian_scenario, pedestrian_tracks
from .sim.scenarios import crossing_scenario, l_corridor, random_scenario, static_target_scenario
from .stats import heading_changes_deg, student_t_interval, wilson_interval

__all__ = ["FAMILIES", "PARAMETERS", "SweepSpec", "iter_tasks", "random_scenario", "run_sweep", "run_task",
           "summarize", "task_count", "tasks"]

#: Scene families a sweep draws from.
FAMILIES = ("walking", "static", "lcorridor", "crossing", "pedestrians")

#: Parameters a sweep may vary, with their allowed ranges and defaults.
PARAMETERS: dict[str, tuple[float, float, float]] = {
    "heading_threshold_deg": (1.0, 90.0, 30.0),
    "lookahead": (1.0, 20.0, 4.0),
    "laser_noise": (0.0, 0.2, 0.01),
    "person_speed": (0.05, 2.0, 1.1),
    "obstacle_density": (0.0, 1.0, 0.5),
    "follow_distance": (0.3, 5.0, 1.0),
    "v_max": (0.2, 3.0, 1.5),
}
HIST_BINS = np.arange(0.0, 182.0, 2.0)  # |delta gamma| histogram per row, degrees
COLUMNS = ["task", "family", "scenario", "seed", "planner", *PARAMETERS, *METRIC_KEYS, "end_reason", "dgamma_hist"]


@dataclass
class SweepSpec:
    """What a sweep runs: ``scenarios`` scenes of ``family`` (for "pedestrians": every track of
    ``pedestrians`` lasting 10 s or more, or the ids in ``follow``), every planner, every
    combination of the ``grid`` values (parameter name -> list)."""

    scenarios: int = 20
    planners: Sequence[str] = PLANNERS
    grid: dict[str, list[float]] = field(default_factory=dict)
    duration: float = 25.0
    family: str = "walking"
    pedestrians: str | None = None
    follow: Sequence[int] | None = None
    _scenes: list[str] = field(default_factory=list, init=False, repr=False)

    def __post_init__(self) -> None:
        if self.family not in FAMILIES:
            raise ValueError(f"family: expected one of {', '.join(FAMILIES)}, got {self.family!r}")
        if (self.family == "pedestrians") != (self.pedestrians is not None):
            raise ValueError("pedestrians: a pedestrian file goes with family 'pedestrians' (and only with it)")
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

        if self.pedestrians is not None:
            tracks = pedestrian_tracks(self.pedestrians, default_step(self.pedestrians))
            ids = followable(tracks)
            if self.follow:
                missing = [i for i in self.follow if i not in tracks]
                if missing:
                    raise ValueError(f"follow: pedestrian ids {missing} are not in {self.pedestrians}")
                ids = list(self.follow)
            self._scenes = [f"{os.path.splitext(os.path.basename(self.pedestrians))[0]}:{i}" for i in ids]

    def scene_count(self) -> int:
        """How many scenes the sweep runs."""
        return len(self._scenes) if self.family == "pedestrians" else self.scenarios

    def scene(self, n: int) -> str:
        """The id of scene ``n`` ("random-12", "static-3", "crossing-7", "biwi_hotel:231", ...)."""
        if self.family == "pedestrians":
            return self._scenes[n]
        return f"{ {'walking': 'random', 'static': 'static', 'lcorridor': 'lcorridor', 'crossing': 'crossing'}[self.family]}-{n}"

    def combos(self) -> list[dict[str, float]]:
        names = list(PARAMETERS)
        values = [list(self.grid.get(n, [PARAMETERS[n][2]])) for n in names]
        return [dict(zip(names, c)) for c in itertools.product(*values)]


def iter_tasks(spec: SweepSpec) -> Iterator[dict[str, Any]]:
    """The tasks of a sweep one by one, in a fixed order. The seed of a task is that of its scene
    and parameter combination, the same for every planner."""
    combos = spec.combos()
    index = 0
    for n in range(spec.scene_count()):
        scene = spec.scene(n)
        for c, combo in enumerate(combos):
            for planner in spec.planners:
                yield {"task": index, "family": spec.family, "scenario": scene, "seed": n * 1009 + c,
                       "planner": planner, "pedestrians": spec.pedestrians, **combo}
                index += 1


def task_count(spec: SweepSpec) -> int:
    """How many tasks [`iter_tasks()`][iter_tasks] yields."""
    return spec.scene_count() * len(spec.combos()) * len(spec.planners)


def scene_spec(task: dict[str, Any], duration: float) -> dict[str, Any]:
    """The scenario dict of a task's scene."""
    family, scene = task["family"], str(task["scenario"])
    if family == "pedestrians":
        return pedestrian_scenario(task["pedestrians"], int(scene.rpartition(":")[2]))
    index = int(scene.rpartition("-")[2])
    if family == "walking":
        return random_scenario(index, density=float(task["obstacle_density"]), person_speed=float(task["person_speed"]),
                               duration=duration)
    if family == "static":
        return static_target_scenario(index, duration=duration)
    if family == "crossing":
        return crossing_scenario(index, duration=duration)
    return l_corridor(index, lead=6.0, corner=(1.0, 2.0))


def tasks(spec: SweepSpec) -> list[dict[str, Any]]:
    """All tasks of a sweep as a list ([`iter_tasks()`][iter_tasks] for large sweeps)."""
    return list(iter_tasks(spec))


def run_task(task: dict[str, Any], duration: float = 25.0) -> dict[str, Any]:
    """One task -> one tidy row (metrics, parameters, a histogram of |delta gamma| per cycle)."""
    follower = FollowerConfig(heading_threshold_deg=float(task["heading_threshold_deg"]),
                              lookahead=float(task["lookahead"]), follow_distance=float(task["follow_distance"]),
                              v_max=float(task["v_max"]))
    cfg = SimConfig(follower=follower, laser=Laser(noise=float(task["laser_noise"])))
    run = simulate(scene_spec(task, duration), task["planner"], seed=int(task["seed"]), config=cfg)
    hist, _ = np.histogram(heading_changes_deg(run.log["desired_heading"]), bins=HIST_BINS)
    row = {k: task[k] for k in ("task", "family", "scenario", "seed", "planner", *PARAMETERS)}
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
            raise ValueError(f"{path}: not a sweep file of this version (columns differ); remove it or write the "
                             "sweep elsewhere")
        return {int(r["task"]) for r in reader}


def run_sweep(spec: SweepSpec, out_csv: str, *, workers: int = 1, dask: str | None = None, resume: bool = False,
              progress: Callable[[int, int], None] | None = None, client: Any = None) -> list[dict[str, Any]]:
    """Run a sweep, appending rows to ``out_csv``; returns all rows sorted by task.

    ``workers`` > 1 uses a local process pool; ``dask`` (an address such as
    tcp://host:8786) or ``client`` (a dask.distributed Client) runs the tasks
    on a Dask cluster. With ``resume``, tasks already in ``out_csv`` are
    skipped; without it an existing file is an error. ``progress(done,
    total)`` is called after each row. An exception or Ctrl-C
    (``KeyboardInterrupt``) stops the workers at once and cancels the queued
    tasks; the rows written until then stay in ``out_csv``.
    """
    if not isinstance(workers, int) or workers < 1:
        raise ValueError(f"workers: expected a count >= 1, got {workers!r}")
    if dask and client is None:
        require_dask()
    total = task_count(spec)
    if os.path.exists(out_csv) and not resume:
        raise ValueError(f"{out_csv} exists: pass resume=True to continue it, or remove it")
    done = _done(out_csv) if resume else set()
    todo = (t for t in iter_tasks(spec) if t["task"] not in done)
    count = len(done)
    rows = _execute(todo, spec.duration, workers, dask, client)
    fh = None
    try:
        for row in rows:
            if fh is None:  # the file appears with the first finished run: a sweep that fails first leaves none
                new_file = not os.path.exists(out_csv)
                fh = open(out_csv, "a", newline="")
                writer = csv.DictWriter(fh, fieldnames=COLUMNS)
                if new_file:
                    writer.writeheader()
            writer.writerow(row)
            fh.flush()
            count += 1
            if progress:
                progress(count, total)
    finally:
        rows.close()  # on an error or Ctrl-C: stop the workers, cancel what is queued
        if fh is not None:
            fh.close()
    if not os.path.exists(out_csv):  # nothing to run (a resumed sweep that was complete, or no task)
        with open(out_csv, "w", newline="") as new:
            csv.DictWriter(new, fieldnames=COLUMNS).writeheader()
    return read_rows(out_csv)


#: What installs dask.distributed for a sweep on a Dask cluster.
DASK_EXTRA = "atstar[dask]"


def require_dask() -> None:
    """Raise ImportError naming the extra to install when dask.distributed is not installed."""
    try:
        import dask.distributed  # noqa: F401
    except ImportError:
        raise ImportError(f"a sweep on a Dask cluster needs dask.distributed, which is not installed: "
                          f"python -m pip install '{DASK_EXTRA}'") from None


#: Tasks handed out ahead per worker: enough to keep the workers busy, few enough that nothing piles up.
_AHEAD = 2


Rows = Generator[dict[str, Any], None, None]


def _execute(todo: Iterator[dict[str, Any]], duration: float, workers: int, dask: str | None, client: Any) -> Rows:
    if client is not None or dask:
        return _on_dask(todo, duration, dask, client)
    if workers == 1:
        return (run_task(t, duration) for t in todo)
    return _on_pool(todo, duration, workers)


def _ignore_sigint() -> None:
    # Workers leave Ctrl-C to the main process, which stops them (no traceback from each worker).
    signal.signal(signal.SIGINT, signal.SIG_IGN)


def _on_pool(todo: Iterator[dict[str, Any]], duration: float, workers: int) -> Rows:
    import multiprocessing

    results: queue.SimpleQueue[tuple[bool, Any]] = queue.SimpleQueue()
    pool = multiprocessing.Pool(workers, initializer=_ignore_sigint)
    finished = False
    try:
        in_flight = 0
        for task in itertools.chain(todo, [None]):
            if task is not None:
                pool.apply_async(run_task, (task, duration), callback=lambda r: results.put((True, r)),
                                 error_callback=lambda e: results.put((False, e)))
                in_flight += 1
                if in_flight < _AHEAD * workers:
                    continue
            while in_flight and (task is None or in_flight >= _AHEAD * workers):
                ok, value = _next_result(results)
                in_flight -= 1
                if not ok:
                    raise value
                yield value
        finished = True
    finally:
        if finished:
            pool.close()
        else:
            pool.terminate()  # Ctrl-C, an error or an abandoned sweep: kill the workers now
        pool.join()


def _next_result(results: queue.SimpleQueue[tuple[bool, Any]]) -> tuple[bool, Any]:
    while True:  # short waits keep the main thread responsive to Ctrl-C
        try:
            return results.get(timeout=0.1)
        except queue.Empty:
            continue


def _on_dask(todo: Iterator[dict[str, Any]], duration: float, dask: str | None, client: Any) -> Rows:
    from dask.distributed import Client, as_completed

    own = client is None
    c = client if client is not None else Client(dask)
    futures: list[Any] = []
    try:
        ahead = _AHEAD * max(1, sum(c.nthreads().values()))
        first = [c.submit(run_task, t, duration=duration, pure=False) for t in itertools.islice(todo, ahead)]
        futures.extend(first)
        pending = as_completed(first)
        for fut in pending:
            row = fut.result()
            futures.remove(fut)
            for t in itertools.islice(todo, 1):
                nxt = c.submit(run_task, t, duration=duration, pure=False)
                futures.append(nxt)
                pending.add(nxt)
            yield row
    finally:
        if futures:
            c.cancel(futures)
        if own:
            c.close()


def typed_row(raw: dict[str, str], text: tuple[str, ...], ints: tuple[str, ...] = ()) -> dict[str, Any]:
    """A row of a results CSV (as csv.DictReader gives it) typed: the ``text`` columns as they are,
    ``ints`` as int, ``success`` and ``timeout`` as bool, every other column a float; an empty or
    "None" value of a bool or float column is None."""
    row: dict[str, Any] = {}
    for k, v in raw.items():
        if k in text:
            row[k] = v
        elif k in ints:
            row[k] = int(v)
        elif k in ("success", "timeout"):
            row[k] = None if v in ("", "None") else v == "True"
        else:
            row[k] = None if v in ("", "None") else float(v)
    return row


def read_rows(path: str) -> list[dict[str, Any]]:
    """Rows of a sweep CSV, typed, sorted by task."""
    with open(path, newline="") as fh:
        out = [typed_row(r, ("family", "scenario", "planner", "end_reason", "dgamma_hist"), ("task", "seed"))
               for r in csv.DictReader(fh)]
    return sorted(out, key=lambda r: r["task"])


#: The metrics a summary averages (a mean with a Student-t interval each).
SUMMARY_MEANS = ("max_heading_change_deg", "mean_heading_change_deg", "p95_heading_change_deg",
                 "heading_changes_over_threshold", "collisions", "min_clearance_m", "mean_follow_distance_m",
                 "path_length_m", "time_to_reach_s", "target_visible_ratio", "following_zone_ratio", "intrusion_s",
                 "jerk_mean", "angular_jerk_mean")


def summarize(rows: list[dict[str, Any]], by: Sequence[str] = ("planner",)) -> list[dict[str, Any]]:
    """Per group: the mean of each metric with its 95 % Student-t half-width (``KEY_ci95``), and the
    rates of runs with an at-fault collision, with any collision, and of successful runs, each with
    its 95 % Wilson interval (``RATE_lo``, ``RATE_hi``)."""
    groups: dict[tuple[Any, ...], list[dict[str, Any]]] = {}
    for r in rows:
        groups.setdefault(tuple(r[b] for b in by), []).append(r)
    out = []
    for g, rs in sorted(groups.items(), key=lambda kv: [str(x) for x in kv[0]]):
        s: dict[str, Any] = dict(zip(by, g))
        s["runs"] = len(rs)
        rates = {"at_fault_rate": [(r["collisions_at_fault"] or 0) > 0 for r in rs],
                 "collision_rate": [(r["collisions"] or 0) > 0 for r in rs],
                 "success_rate": [bool(r["success"]) for r in rs]}
        for name, hits in rates.items():
            k = int(sum(hits))
            s[name] = k / len(hits)
            s[name + "_lo"], s[name + "_hi"] = wilson_interval(k, len(hits))
        for key in SUMMARY_MEANS:
            v = np.array([r[key] for r in rs if r[key] is not None], dtype=float)
            s[key] = float(v.mean()) if len(v) else None
            s[key + "_ci95"] = student_t_interval(v) if len(v) > 1 else None
        out.append(s)
    return out
