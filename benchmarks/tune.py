"""Tuning every planner alike (issue 33 §1): one budget, the same tuning scenes, the same loop.

Every planner with parameters of its own gets the same budget: ``BUDGET`` (N = 16)
configurations in a first round, drawn by a seeded, centred Latin hypercube over its own
parameters (for one parameter, the N centres of N equal strata of its range: a grid). A
winner whose value of a numeric parameter lies in the lowest or highest stratum is on an
edge of its range: the script widens that range once, beyond the edge (by the range's
width, on a log scale for the log parameters, never past the parameter's hard limits), and
runs a second round of N configurations with that parameter drawn from the new part. The
winner over both rounds is reported, and flagged again if it is on an edge of the widened
range or on an edge of another parameter's range (not widened a second time). A winner on a hard limit (a switch factor of 1, a weight
of 0) is flagged so and not widened.

Why N = 16, fixed before any tuning run: every one-parameter range gets 16 values (a 1/16
spacing), every parameter of a planner with more 16 strata; the seven tuned planners x at most
two rounds x 80 scenes are at most 18 000 runs, about 25 minutes of two free cores at 0.12-0.19 s
a run (measured at 19c9a73, load 6.8, one process). AT* had 24 configurations before issue 33 and
each baseline 2-5; now each has 16 (+16 after a widening).

The scenes: 40 walking (`random_scenario`) and 40 static-target scenes, indices 10000-10039
(the evaluation uses 0-199 and holds out 200-399). The score: mean max |Δγ| + mean p95 |Δγ|
(degrees) among configurations with no at-fault collision on any scene whose mean path is
at most 3 % longer than plain A*'s on the same scenes; lower is better. Vehicle and loop
parameters (v_max, omega_max, alpha_max, the accelerations, the gains, the safety layer,
the window, lookahead, path mode, clearance) are FollowerConfig's and SimConfig's defaults
for every planner and are not tuned; the file written lists them.

"atstar_history" is AT* whose searches also carry the biased baseline's history cost
(HistoryATStarPlanner: AT*'s three parameters and the history cost's bias and radius).

Also run at the winners, untuned: plain A* (no parameters) and AT* without odometry
("atstar_no_odometry": the follower is given no odometry, so the tracker, the obstacle
memory and the window are carried by its own last command, executed for dt).

    python benchmarks/tune.py [--budget 16] [--scenes 40] [--workers 2] [--out docs/tuning.txt] [--json FILE]

writes ``--out`` (ranges, budgets, every configuration's measures, winners, edge flags,
the commit) and prints it as it goes.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import subprocess
import sys
import time
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass, fields
from pathlib import Path
from typing import Any

import numpy as np

import atstar
import atstar.sim as sim
from atstar._baselines import HistoryATStarPlanner
from atstar.follow import Follower, FollowerConfig
from atstar.sim.config import SimConfig
from atstar.sim.scenarios import random_scenario, static_target_scenario

TUNING_OFFSET = 10000  # evaluation scenes are 0..199 (200..399 held out): no overlap
BUDGET = 16  # N: configurations per planner and round, the same for every planner
SEED = 33  # the Latin hypercube's seed
PATH_SLACK = 1.03  # a qualifying configuration's mean path is at most this x plain A*'s
REPO = Path(__file__).resolve().parent.parent


@dataclass(frozen=True)
class Num:
    """A numeric parameter drawn from [low, high] (log-uniform when ``log``); the widening stays
    within [hard_low, hard_high]."""

    name: str
    low: float
    high: float
    hard_low: float
    hard_high: float
    log: bool = False

    def value(self, u: float, low: float | None = None, high: float | None = None) -> float:
        lo, hi = self.low if low is None else low, self.high if high is None else high
        v = math.exp(math.log(lo) + u * (math.log(hi) - math.log(lo))) if self.log else lo + u * (hi - lo)
        return float(f"{v:.4g}")

    def widen(self, side: str) -> tuple[float, float] | None:
        """The new part of the range beyond ``side`` ("low" / "high"), or None at a hard limit."""
        if self.log:
            ratio = self.high / self.low
            lo, hi = (max(self.low / ratio, self.hard_low), self.low) if side == "low" else \
                (self.high, min(self.high * ratio, self.hard_high))
        else:
            width = self.high - self.low
            lo, hi = (max(self.low - width, self.hard_low), self.low) if side == "low" else \
                (self.high, min(self.high + width, self.hard_high))
        lo, hi = float(f"{lo:.4g}"), float(f"{hi:.4g}")
        return None if hi <= lo else (lo, hi)


@dataclass(frozen=True)
class Choice:
    """A categorical parameter: no edges."""

    name: str
    options: tuple[Any, ...]


Param = Num | Choice

#: Each tuned planner's own parameters and their first-round ranges (hard limits: where the
#: parameter stops meaning anything, or the planner refuses it).
SPACES: dict[str, tuple[Param, ...]] = {
    "atstar": (Num("heading_threshold_deg", 5.0, 30.0, 1.0, 90.0),
               Choice("candidate_radii", ((4.0,), (4.0, 8.0), (4.0, 8.0, 12.0), (8.0, 12.0))),
               Choice("commitment", (False, True))),
    "atstar_history": (Num("heading_threshold_deg", 5.0, 30.0, 1.0, 90.0),
                       Choice("candidate_radii", ((4.0,), (4.0, 8.0), (4.0, 8.0, 12.0), (8.0, 12.0))),
                       Choice("commitment", (False, True)),
                       Num("bias", 0.25, 4.0, 0.01, 100.0, log=True), Num("radius", 3.0, 12.0, 1.0, 25.0)),
    "heading_penalty": (Num("weight", 0.1, 4.0, 0.001, 100.0, log=True),),
    "biased": (Num("bias", 0.25, 4.0, 0.01, 100.0, log=True), Num("radius", 3.0, 12.0, 1.0, 25.0)),
    "hysteresis": (Num("goal_tolerance", 1.0, 6.0, 0.0, 25.0),),
    "homotopy": (Num("switch_factor", 0.7, 1.0, 0.3, 1.0), Num("reach", 5.0, 20.0, 1.0, 50.0)),
    "vfh": (Num("prev_weight", 0.0, 6.0, 0.0, 60.0), Num("threshold", 2.0, 10.0, 0.5, 40.0)),
}

#: What each planner knows besides the window, the robot cell and the goal, from the code
#: (docs/tuning.md's table is this one).
INFORMATION = {
    "astar": ("-", "-", "-"),
    "atstar": ("yes", "the committed side (commitment on)", "-"),
    "atstar_no_odometry": ("yes", "the committed side (commitment on)", "-"),
    "atstar_history": ("yes", "the smoothed path (history cost); the committed side", "yes"),
    "heading_penalty": ("yes", "-", "-"),
    "biased": ("-", "the smoothed path", "yes"),
    "hysteresis": ("-", "the smoothed path and goal", "yes"),
    "homotopy": ("-", "the class (blob centroids and sides)", "yes"),
    "vfh": ("yes", "-", "-"),
}


def design(space: tuple[Param, ...], n: int, seed: int,
           ranges: dict[str, tuple[float, float]] | None = None) -> list[dict[str, Any]]:
    """``n`` configurations: a centred Latin hypercube (each numeric parameter's range cut into
    ``n`` strata, one configuration at each stratum's centre, the strata paired at random), a
    categorical parameter's options dealt out evenly. ``ranges`` overrides numeric ranges."""
    rng = np.random.default_rng(seed)
    out: list[dict[str, Any]] = [{} for _ in range(n)]
    for p in space:
        perm = rng.permutation(n)
        for i in range(n):
            if isinstance(p, Choice):
                out[i][p.name] = p.options[int(perm[i]) * len(p.options) // n]
            else:
                lo, hi = (ranges or {}).get(p.name, (p.low, p.high))
                out[i][p.name] = p.value((perm[i] + 0.5) / n, lo, hi)
    return out


def stratum(p: Num, value: float, n: int, lo: float, hi: float) -> int:
    """The stratum (0..n-1) of ``value`` in [lo, hi] cut into n."""
    if p.log:
        u = (math.log(value) - math.log(lo)) / (math.log(hi) - math.log(lo))
    else:
        u = (value - lo) / (hi - lo)
    return min(n - 1, max(0, int(u * n)))


def edges(space: tuple[Param, ...], best: dict[str, Any], n: int,
          ranges: dict[str, tuple[float, float]] | None = None) -> dict[str, str]:
    """{parameter: "low" / "high"} for the numeric parameters whose best value lies in the
    outermost stratum of its range."""
    out = {}
    for p in space:
        if isinstance(p, Num):
            lo, hi = (ranges or {}).get(p.name, (p.low, p.high))
            k = stratum(p, best[p.name], n, lo, hi)
            if k == 0:
                out[p.name] = "low"
            elif k == n - 1:
                out[p.name] = "high"
    return out


def off_centre(space: tuple[Param, ...], params: dict[str, Any]) -> float:
    """How far ``params`` lie from the centre of the first-round ranges (the largest |u - 1/2|)."""
    out = 0.0
    for p in space:
        if isinstance(p, Num):
            lo, hi = (math.log(p.low), math.log(p.high)) if p.log else (p.low, p.high)
            v = math.log(params[p.name]) if p.log else params[p.name]
            out = max(out, abs((v - lo) / (hi - lo) - 0.5))
    return out


def make(kind: str, params: dict[str, Any]) -> Any:
    """The planner, with every parameter it does not tune from FollowerConfig (as make_planner)."""
    cfg = FollowerConfig()
    shared = {"lookahead": cfg.lookahead, "path_mode": cfg.path_mode, "clearance": cfg.clearance}
    if kind in ("atstar", "atstar_no_odometry"):
        return atstar.ATStarPlanner(heading_threshold=math.radians(params["heading_threshold_deg"]),
                                    candidate_radii=params["candidate_radii"], commitment=params["commitment"],
                                    **shared)
    if kind == "atstar_history":
        return HistoryATStarPlanner(heading_threshold=math.radians(params["heading_threshold_deg"]),
                                    candidate_radii=params["candidate_radii"], commitment=params["commitment"],
                                    bias=params["bias"], radius=params["radius"], window=cfg.window, **shared)
    if kind == "astar":
        return atstar.AStarPlanner(**shared)
    if kind == "heading_penalty":
        return atstar.HeadingPenaltyPlanner(**params, **shared)
    if kind == "biased":
        return atstar.BiasedAStarPlanner(window=cfg.window, **params, **shared)
    if kind == "hysteresis":
        return atstar.HysteresisPlanner(window=cfg.window, **params, **shared)
    if kind == "homotopy":
        return atstar.HomotopyPlanner(window=cfg.window, **params, **shared)
    if kind == "vfh":
        return atstar.VFHPlanner(**params)
    raise ValueError(f"kind: no planner {kind!r}")


class NoOdometry:
    """A link that gives the follower every reading but the odometry (``simulate(..., link=)``)."""

    def __init__(self, follower: Follower, config: SimConfig) -> None:
        self.follower = follower

    def step(self, inp: dict[str, Any]) -> Any:
        return self.follower.step(inp["scan"], inp["heading"], inp["target"], bearing=inp["bearing"], odometry=None,
                                  dt=inp["dt"], detections=inp["people"])


def scenes(n: int) -> list[dict]:
    return ([random_scenario(TUNING_OFFSET + i) for i in range(n)]
            + [static_target_scenario(TUNING_OFFSET + i) for i in range(n)])


MEASURES = ("max_heading_change_deg", "p95_heading_change_deg", "collisions_at_fault", "path_length_m",
            "angular_jerk_applied_mean", "omega_swings")


def one(job: tuple[str, dict[str, Any], dict, int]) -> list[float]:
    kind, params, spec, seed = job
    link = NoOdometry if kind == "atstar_no_odometry" else None
    m = sim.simulate(spec, make(kind, params), seed=seed, link=link).metrics
    return [float(m[k] or 0.0) for k in MEASURES]


@dataclass
class Result:
    kind: str
    params: dict[str, Any]
    round: int
    runs: np.ndarray  # (scenes, len(MEASURES))

    def mean(self, name: str) -> float:
        return float(self.runs[:, MEASURES.index(name)].mean())

    @property
    def score(self) -> float:
        return self.mean("max_heading_change_deg") + self.mean("p95_heading_change_deg")

    @property
    def at_fault_runs(self) -> int:
        return int((self.runs[:, MEASURES.index("collisions_at_fault")] > 0).sum())


def qualifies(r: Result, base_path: float) -> bool:
    """No at-fault collision in any tuning run and a mean path at most PATH_SLACK x plain A*'s."""
    return r.at_fault_runs == 0 and r.mean("path_length_m") <= PATH_SLACK * base_path


def commit() -> str:
    def git(*args: str) -> str:
        return subprocess.run(["git", *args], capture_output=True, text=True, cwd=REPO).stdout.strip()
    head = git("rev-parse", "--short", "HEAD") or "unknown"
    dirty = [line for line in git("status", "--porcelain", "--untracked-files=no").splitlines()
             if not line.endswith("docs/tuning.txt")]
    return head + (" (with uncommitted changes)" if dirty else "")


def fmt(params: dict[str, Any]) -> str:
    return ", ".join(f"{k}={v}" for k, v in params.items()) or "-"


class Tuner:
    def __init__(self, budget: int, n_scenes: int, workers: int, out: list[str]) -> None:
        self.budget, self.workers, self.lines = budget, workers, out
        self.tuning = scenes(n_scenes)
        self.pool = ProcessPoolExecutor(workers)

    def say(self, line: str = "") -> None:
        print(line, flush=True)
        self.lines.append(line)

    def run(self, kind: str, configs: list[dict[str, Any]], rnd: int) -> list[Result]:
        jobs = [(kind, p, spec, TUNING_OFFSET + k) for p in configs for k, spec in enumerate(self.tuning)]
        flat = np.array(list(self.pool.map(one, jobs, chunksize=4)))
        s = len(self.tuning)
        results = [Result(kind, p, rnd, flat[i * s:(i + 1) * s]) for i, p in enumerate(configs)]
        for r in results:
            self.say(f"  {rnd}  {fmt(r.params):<66} max {r.mean('max_heading_change_deg'):6.2f}  "
                     f"p95 {r.mean('p95_heading_change_deg'):5.2f}  score {r.score:6.2f}  "
                     f"at-fault runs {r.at_fault_runs:2d}  path {r.mean('path_length_m'):5.2f} m  "
                     f"jerk {r.mean('angular_jerk_applied_mean'):6.2f}  swings {r.mean('omega_swings'):5.2f}")
        return results

    def best(self, results: list[Result], base_path: float, space: tuple[Param, ...] = ()) -> Result | None:
        """The qualifying configuration of least score; among equal scores the one nearest the
        centre of the first-round ranges (so that a tie is not reported as an edge), then the
        earlier round. When none qualifies, the least-score one without an at-fault run (then of
        all): a planner is never dropped, its winner is flagged as not qualifying (``qualifies``)
        and its edges are widened like any other's. None only for no results."""
        ok = [r for r in results if qualifies(r, base_path)] or [r for r in results if r.at_fault_runs == 0] \
            or results
        return min(ok, key=lambda r: (round(r.score, 9), off_centre(space, r.params), r.round, fmt(r.params))) \
            if ok else None


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--budget", type=int, default=BUDGET, help="configurations per planner and round (N)")
    ap.add_argument("--scenes", type=int, default=40, help="tuning scenes per family (walking, static)")
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--planners", default=",".join(SPACES), help="the tuned planners (default: all)")
    ap.add_argument("--out", default=str(REPO / "docs" / "tuning.txt"), help="the file written ('-': none)")
    ap.add_argument("--json", default="", help="also write the winners here as JSON (benchmarks/final.py reads it)")
    args = ap.parse_args()
    if args.budget < 2 or args.scenes < 1 or args.workers < 1:
        ap.error("--budget must be >= 2, --scenes and --workers >= 1")
    kinds = [k for k in args.planners.split(",") if k]
    for k in kinds:
        if k not in SPACES:
            ap.error(f"--planners: no tuned planner {k!r} (expected some of {', '.join(SPACES)})")
    lines: list[str] = []
    t0 = time.perf_counter()
    tuner = Tuner(args.budget, args.scenes, args.workers, lines)
    cfg, scfg = FollowerConfig(), SimConfig()
    label = "" if (args.budget, args.scenes) == (BUDGET, 40) else \
        f"  (NOT the default run, N = {BUDGET} on 2 x 40 scenes)"
    tuner.say(f"benchmarks/tune.py on commit {commit()}, {time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())}, "
              f"{args.workers} workers, load {os.getloadavg()[0]:.1f} at the start")
    tuner.say(f"budget N = {args.budget} configurations per planner and round{label}; "
              f"scenes: {args.scenes} walking + {args.scenes} static-target, indices {TUNING_OFFSET}-"
              f"{TUNING_OFFSET + args.scenes - 1}, seed = index")
    tuner.say("score = mean max |dgamma| + mean p95 |dgamma| (deg), among configurations with no at-fault "
              f"collision and mean path <= {PATH_SLACK} x plain A*'s; jerk = mean angular jerk of the applied "
              "omega (rad/s^3), swings = left-right swings of omega per run")
    same = ("v_max", "omega_max", "alpha_max", "accel_max", "decel_max", "steer_gain", "speed_gain", "safety_check",
            "window_cells", "cell", "lookahead", "path_mode", "clearance", "memory")
    tuner.say("equal for every planner, not tuned: " + ", ".join(f"{k}={getattr(cfg, k)}" for k in same)
              + f"; SimConfig: dt={scfg.dt}, " + ", ".join(f"{f.name}={getattr(scfg, f.name)}" for f in fields(scfg)
                                                           if f.name.startswith("odometry")))
    tuner.say()
    tuner.say("astar (no parameters of its own)")
    base = tuner.run("astar", [{}], 1)[0]
    base_path = base.mean("path_length_m")
    winners: dict[str, tuple[Result | None, str, int]] = {"astar": (base, "-", 1)}
    for kind in kinds:
        space = SPACES[kind]
        tuner.say()
        tuner.say(f"{kind}: " + "; ".join(
            f"{p.name} in [{p.low}, {p.high}]{' (log)' if p.log else ''}, limits [{p.hard_low}, {p.hard_high}]"
            if isinstance(p, Num) else f"{p.name} one of {list(p.options)}" for p in space))
        results = tuner.run(kind, design(space, args.budget, SEED), 1)
        best = tuner.best(results, base_path, space)
        note, total = "", args.budget
        if best is None:
            note = "no configuration ran"
        else:
            edge = edges(space, best.params, args.budget)
            nums = {p.name: p for p in space if isinstance(p, Num)}
            wider = {name: nums[name].widen(side) for name, side in edge.items()}
            at_limit = [f"{name} at its {edge[name]} limit" for name, w in wider.items() if w is None]
            grow = {name: w for name, w in wider.items() if w is not None}
            if not edge:
                note = "inside its range"
            if at_limit:
                note = "; ".join(at_limit) + " (not widened)"
            if grow:
                tuner.say(f"  winner {fmt(best.params)} on the edge: " + ", ".join(
                    f"{n} {edge[n]} -> widened to [{lo}, {hi}]" for n, (lo, hi) in grow.items()))
                results += tuner.run(kind, design(space, args.budget, SEED + 1, grow), 2)
                total += args.budget
                best = tuner.best(results, base_path, space)
                assert best is not None
                union = {n: (min(nums[n].low, lo), max(nums[n].high, hi)) for n, (lo, hi) in grow.items()}
                still = {n: s for n, s in edges(space, best.params, args.budget, grow).items()
                         if n in grow and s == edge[n] and best.round == 2}
                others = {n: s for n, s in edges(space, best.params, args.budget).items() if n not in grow}
                note = ("widened once: " + ", ".join(f"{n} [{lo}, {hi}]" for n, (lo, hi) in union.items())
                        + ("; STILL on the edge: " + ", ".join(f"{n} {s}" for n, s in still.items()) if still else
                           "; inside the widened range")
                        + ("; now on the edge of a range not widened (one widening per planner): "
                           + ", ".join(f"{n} {s}" for n, s in others.items()) if others else "")
                        + ("; " + "; ".join(at_limit) if at_limit else ""))
        if best is not None and not qualifies(best, base_path):
            note = (f"NO configuration qualifies (an at-fault run or a mean path over {PATH_SLACK} x plain A*'s in "
                    "each): the least-score one, flagged; " + note)
        winners[kind] = (best, note, total)
        tuner.say(f"  -> {kind}: " + (f"{fmt(best.params)}  score {best.score:.2f}  ({note})" if best else note))
    if "atstar" in kinds and winners["atstar"][0] is not None:
        tuner.say()
        tuner.say("atstar_no_odometry: AT*'s winner, the follower given no odometry (untuned)")
        r = tuner.run("atstar_no_odometry", [winners["atstar"][0].params], 1)[0]
        winners["atstar_no_odometry"] = (r, "AT*'s winner, not tuned", 1)
    tuner.say()
    tuner.say(f"plain A* path {base_path:.2f} m. Winners (configurations run; what each planner uses "
              "besides the window: previous heading / carried state / odometry for it):")
    for kind, (best, note, total) in winners.items():
        info = " / ".join(INFORMATION[kind])
        text = f"{fmt(best.params)}  score {best.score:.2f}  jerk {best.mean('angular_jerk_applied_mean'):.2f}  " \
               f"swings {best.mean('omega_swings'):.2f}" if best else "no configuration ran"
        flag = "" if best is None or qualifies(best, base_path) else "  (does not qualify)"
        tuner.say(f"  {kind:<19} {total:3d}  {text}{flag}  [{note}]  uses: {info}")
    tuner.say()
    tuner.say(f"{time.perf_counter() - t0:.0f} s, load {os.getloadavg()[0]:.1f} at the end")
    tuner.pool.shutdown()
    if args.out != "-":
        Path(args.out).write_text("\n".join(lines) + "\n", encoding="utf-8")
        print(f"wrote {args.out}", file=sys.stderr)
    if args.json:
        Path(args.json).write_text(json.dumps(winners_json(winners, base_path, args), indent=1) + "\n",
                                   encoding="utf-8")
        print(f"wrote {args.json}", file=sys.stderr)


def winners_json(winners: dict[str, tuple[Result | None, str, int]], base_path: float,
                 args: argparse.Namespace) -> dict[str, Any]:
    """The winners as plain data: each planner's parameters (tuples as lists), score, measures and note."""
    out: dict[str, Any] = {"commit": commit(), "budget": args.budget, "scenes": args.scenes,
                           "astar_path_m": base_path, "winners": {}}
    for kind, (best, note, total) in winners.items():
        out["winners"][kind] = None if best is None else {
            "params": {k: list(v) if isinstance(v, tuple) else v for k, v in best.params.items()},
            "score": best.score, "round": best.round, "configurations": total, "note": note,
            "qualifies": qualifies(best, base_path),
            "means": {k: best.mean(k) for k in MEASURES}}
    return out


if __name__ == "__main__":
    main()
