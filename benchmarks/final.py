"""The final evaluation of issue 33 §4-§5, by one command, as docs/evaluation-plan.md fixes it.

    python benchmarks/final.py                   # the one run: refuses unless the plan names this commit
    python benchmarks/final.py --rehearse        # the whole pipeline on development scenes, into a temp folder
    python benchmarks/final.py --estimate        # per-run times on development scenes -> the final run's wall time

What it does, top to bottom:

1. Reads the plan: the one fenced ``yaml`` block of docs/evaluation-plan.md (``load_plan``).
2. Refuses (one line, exit 2) while the plan's ``commit`` is unset, when the code differs from it
   (``git diff --quiet COMMIT HEAD -- . ':!docs'``: the plan and the results may be committed
   after it) or when the tree is dirty (``check_tree``).
3. Runs the tuning of §1 on this commit (``benchmarks/tune.py`` as a subprocess, the plan's budget
   and scenes, its winners as JSON) and picks the recommended AT* by the plan's rule (``recommend``).
4. Runs every family of the plan with its planners, at the tuned winners; rows go to one CSV per
   family under the output folder named by the commit, resumable, with progress and an ETA.
5. Writes the report (``report``): every table with intervals, paired differences and wins /
   ties / losses per scene, the anchors' published figures, the target check, and the plan's
   "what changed since the last release". The report goes into the output folder and, for the real
   run, is added to ``docs/results-final.md`` as a new run: an earlier run stays beside it.

The rehearsal maps every family to development scenes (``rehearsal_family``: indices 0-4 of the
generated families, UCY zara02 for zara03, circle crossing indices 0-2, tuning budget 2 on 2 + 2
scenes), writes into a temporary folder and never touches docs/. No task whose scene is held out
(indices 200-399 of a generated family, crowds_zara03, circle indices 1000-1999) runs in a
rehearsal or an estimate: ``run_task`` refuses it unless the run is the real one.
"""

from __future__ import annotations

import argparse
import csv
import json
import math
import multiprocessing
import os
import re
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable, Iterable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

HERE = Path(__file__).resolve().parent
REPO = HERE.parent
sys.path.insert(0, str(HERE))
sys.path.insert(0, str(REPO / "tests" / "python"))
from shared_data import PEDESTRIANS  # noqa: E402  ($ATSTAR_PEDESTRIANS, or ../shared/pedestrians)

import tune  # noqa: E402
from atstar.stats import student_t_interval, wilson_interval  # noqa: E402

PLAN = REPO / "docs" / "evaluation-plan.md"
HELD_OUT_INDICES = range(200, 400)  # of every generated family
HELD_OUT_FILES = ("crowds_zara03",)


class PlanError(ValueError):
    """A plan that cannot be read: the message names the key and the value."""


# ---------------------------------------------------------------------------------------------- the plan

#: The plan's keys and what each must be (the doc's yaml block; nothing else is read).
TOP_KEYS = ("commit", "configurations", "labelled", "tuning", "recommendation", "statistics", "families",
            "targets", "anchors", "rehearsal", "output")
CONFIGURATIONS = ("atstar", "atstar_history", "atstar_no_odometry", "astar", "heading_penalty", "biased",
                  "hysteresis", "homotopy", "vfh")
FAMILY_KINDS = ("generated", "pedestrians", "mixed", "circle")
GENERATED = ("walking", "static", "lcorridor", "crossing")
FAMILY_KEYS = {"name", "kind", "family", "indices", "file", "humans", "setting", "model", "boxes", "duration",
               "planners", "role"}
METRICS = ("angular_jerk_applied_mean", "omega_swings", "omega_limit_s", "max_heading_change_deg",
           "p95_heading_change_deg", "max_heading_change_unchanged_deg", "p95_heading_change_unchanged_deg",
           "path_length_m", "collisions", "collisions_people", "collisions_at_fault", "success", "timeout",
           "stalled_s", "following_zone_ratio", "mean_follow_distance_m", "min_gap_people_m", "intrusion_s",
           "min_ttc_s", "speed_mean_mps", "accel_max_mps2", "jerk_applied_mean", "jerk_applied_max",
           "safety_changed_ratio", "target_id_switches", "cycles")


@dataclass(frozen=True)
class Family:
    """One family of the plan: what scenes, which configurations."""

    name: str
    kind: str  # generated / pedestrians / mixed / circle
    planners: tuple[str, ...]
    role: str = ""  # "static", "walking", "ucy", "crowd" (a §5 family), else ""
    family: str = ""  # a generated family's name
    indices: tuple[int, int] = (0, -1)  # first, last (inclusive)
    file: str = ""  # a pedestrian file's stem
    humans: int = 5
    setting: str = "invisible"
    model: str = "orca"
    boxes: int = 6
    duration: float = 25.0

    def count(self) -> int:
        return self.indices[1] - self.indices[0] + 1


@dataclass(frozen=True)
class Plan:
    commit: str | None
    configurations: tuple[str, ...]
    labelled: tuple[str, ...]  # the configurations whose contacts are labelled (cause, avoidability)
    tuning: dict[str, int]
    recommendation: dict[str, Any]
    statistics: dict[str, Any]
    families: tuple[Family, ...]
    targets: dict[str, Any]
    anchors: list[dict[str, Any]]
    rehearsal: dict[str, Any]
    output: dict[str, str]
    changes: str  # the doc's section "What changed since the last release"


def _bad(key: str, value: Any, expected: str) -> PlanError:
    return PlanError(f"plan: {key}: expected {expected}, got {value!r}")


def _int(key: str, value: Any, lo: int, hi: int) -> int:
    if isinstance(value, bool) or not isinstance(value, int) or not lo <= value <= hi:
        raise _bad(key, value, f"a whole number from {lo} to {hi}")
    return value


def _names(key: str, value: Any, allowed: Iterable[str]) -> tuple[str, ...]:
    allowed = tuple(allowed)
    if not isinstance(value, list) or not value or any(v not in allowed for v in value):
        raise _bad(key, value, f"a list of names from {', '.join(allowed)}")
    return tuple(value)


def _section(text: str, heading: str) -> str:
    """The markdown section under ``## heading`` (to the next ``## ``), stripped."""
    m = re.search(rf"^## {re.escape(heading)}\s*\n(.*?)(?=^## |\Z)", text, flags=re.S | re.M)
    return m.group(1).strip() if m else ""


def parse_plan(text: str) -> Plan:
    """The plan of a docs/evaluation-plan.md text: its one fenced yaml block, checked key by key."""
    import yaml

    blocks = re.findall(r"^```yaml\n(.*?)^```", text, flags=re.S | re.M)
    if len(blocks) != 1:
        raise PlanError(f"plan: expected one fenced yaml block, found {len(blocks)}")
    try:
        raw = yaml.safe_load(blocks[0])
    except yaml.YAMLError as e:
        raise PlanError(f"plan: the yaml block does not parse: {e}") from None
    if not isinstance(raw, dict):
        raise _bad("(the block)", raw, "a mapping of keys")
    for k in raw:
        if k not in TOP_KEYS:
            raise _bad(str(k), raw[k], f"no such key (the keys: {', '.join(TOP_KEYS)})")
    for k in TOP_KEYS:
        if k not in raw:
            raise PlanError(f"plan: {k}: missing")
    commit = raw["commit"]
    if commit is not None and not (isinstance(commit, str) and re.fullmatch(r"[0-9a-f]{7,40}", commit)):
        raise _bad("commit", commit, "a commit hash (7-40 hex digits) or null (unset)")
    configs = _names("configurations", raw["configurations"], CONFIGURATIONS)
    if "astar" not in configs or "atstar" not in configs:
        raise _bad("configurations", raw["configurations"], "a list holding at least astar and atstar")
    tuning = raw["tuning"]
    if not isinstance(tuning, dict) or set(tuning) != {"budget", "scenes"}:
        raise _bad("tuning", tuning, "a mapping of budget and scenes")
    tuning = {"budget": _int("tuning.budget", tuning["budget"], 2, 64),
              "scenes": _int("tuning.scenes", tuning["scenes"], 1, 200)}
    rec = raw["recommendation"]
    if not isinstance(rec, dict) or set(rec) != {"candidates", "prefer", "tie_score_deg"}:
        raise _bad("recommendation", rec, "a mapping of candidates, prefer and tie_score_deg")
    cands = _names("recommendation.candidates", rec["candidates"], ("atstar", "atstar_history"))
    if rec["prefer"] not in cands:
        raise _bad("recommendation.prefer", rec["prefer"], f"one of the candidates {list(cands)}")
    tie = rec["tie_score_deg"]
    if isinstance(tie, bool) or not isinstance(tie, (int, float)) or not 0 <= tie <= 10:
        raise _bad("recommendation.tie_score_deg", tie, "degrees from 0 to 10")
    stats = raw["statistics"]
    if not isinstance(stats, dict) or "ties" not in stats or not isinstance(stats["ties"], dict):
        raise _bad("statistics", stats, "a mapping with ties: {metric: tolerance}")
    for k, v in stats["ties"].items():
        if k not in METRICS or isinstance(v, bool) or not isinstance(v, (int, float)) or v < 0:
            raise _bad(f"statistics.ties.{k}", v, "a metric of the rows and a tolerance >= 0")
    if stats.get("jerk") != "applied":
        raise _bad("statistics.jerk", stats.get("jerk"), "applied (the wheels' omega; the only series the rows carry)")
    sw = stats.get("swing_omega")
    if isinstance(sw, bool) or not isinstance(sw, (int, float)) or not 0 < sw < 10:
        raise _bad("statistics.swing_omega", sw, "rad/s above 0")
    families = tuple(_family(i, f, configs) for i, f in enumerate(_list("families", raw["families"])))
    names = [f.name for f in families]
    if len(set(names)) != len(names):
        raise _bad("families", names, "distinct names")
    for i, a in enumerate(_list("anchors", raw["anchors"])):
        if not isinstance(a, dict) or set(a) != {"family", "source", "method", "figures", "note"}:
            raise _bad(f"anchors[{i}]", a, "a mapping of family, source, method, figures and note")
    _check_targets(raw["targets"], set(names))
    _check_rehearsal(raw["rehearsal"])
    if not isinstance(raw["output"], dict) or not str(raw["output"].get("results", "")).startswith("docs/"):
        raise _bad("output.results", raw["output"], "a page under docs/ ({results: docs/results-final.md})")
    labelled = _names("labelled", raw["labelled"], configs)
    return Plan(commit, configs, labelled, tuning, {**rec, "candidates": cands}, stats, families, dict(raw["targets"]),
                list(raw["anchors"]), dict(raw["rehearsal"]), dict(raw["output"]),
                _section(text, "What changed since the last release"))


def _check_targets(t: Any, families: set[str]) -> None:
    if not isinstance(t, dict) or set(t) != {"path_slack", "circle_contacts", "issue30"}:
        raise _bad("targets", t, "a mapping of path_slack, circle_contacts and issue30")
    if isinstance(t["path_slack"], bool) or not isinstance(t["path_slack"], (int, float)) or t["path_slack"] < 1:
        raise _bad("targets.path_slack", t["path_slack"], "a ratio >= 1")
    c = t["circle_contacts"]
    if not isinstance(c, dict) or set(c) != {"family", "max_rate", "min_runs"} or c["family"] not in families:
        raise _bad("targets.circle_contacts", c, "{family: a family of the plan, max_rate, min_runs}")
    allowed = {"what", "family", "planners", "max_contact_rate", "max_drove_into", "min_within_3m", "max_heading"}
    for i, spec in enumerate(_list("targets.issue30", t["issue30"])):
        if not isinstance(spec, dict) or not set(spec) <= allowed or spec.get("family") not in families:
            raise _bad(f"targets.issue30[{i}]", spec, f"a mapping of {', '.join(sorted(allowed))}, its family "
                       "one of the plan's")


def _check_rehearsal(r: Any) -> None:
    """The rehearsal's scenes: development ones only (a held-out index, seed or file is an error)."""
    from atstar.sim.crowds import EVALUATION_INDICES

    keys = {"indices", "circle_indices", "files", "tracks", "tuning_budget", "tuning_scenes", "estimate_scenes"}
    if not isinstance(r, dict) or set(r) != keys:
        raise _bad("rehearsal", r, f"a mapping of {', '.join(sorted(keys))}")
    for k in ("indices", "circle_indices"):
        v = r[k]
        if not (isinstance(v, list) and len(v) == 2 and all(isinstance(x, int) and not isinstance(x, bool)
                                                            for x in v) and 0 <= v[0] <= v[1]):
            raise _bad(f"rehearsal.{k}", v, "[first, last] scene indices")
        held = [i for i in range(v[0], v[1] + 1) if i in HELD_OUT_INDICES or (k == "circle_indices"
                                                                            and i in EVALUATION_INDICES)]
        if held:
            raise _bad(f"rehearsal.{k}", v, f"development indices (held out: {held[0]}"
                       f"{'...' if len(held) > 1 else ''})")
    if not isinstance(r["files"], dict) or any(v in HELD_OUT_FILES for v in r["files"].values()):
        raise _bad("rehearsal.files", r["files"], "development files for the held-out ones")
    for k in ("tracks", "tuning_budget", "tuning_scenes", "estimate_scenes"):
        _int(f"rehearsal.{k}", r[k], 2 if k == "tuning_budget" else 1, 200)


def _list(key: str, value: Any) -> list[Any]:
    if not isinstance(value, list) or not value:
        raise _bad(key, value, "a non-empty list")
    return value


def _family(i: int, f: Any, configs: tuple[str, ...]) -> Family:
    where = f"families[{i}]"
    if not isinstance(f, dict):
        raise _bad(where, f, "a mapping")
    for k in f:
        if k not in FAMILY_KEYS:
            raise _bad(f"{where}.{k}", f[k], f"no such key (the keys: {', '.join(sorted(FAMILY_KEYS))})")
    name = f.get("name")
    if not isinstance(name, str) or not re.fullmatch(r"[a-z0-9_+-]+", name):
        raise _bad(f"{where}.name", name, "a name of a-z, 0-9, _, + and -")
    where = f"families.{name}"
    kind = f.get("kind")
    if kind not in FAMILY_KINDS:
        raise _bad(f"{where}.kind", kind, f"one of {', '.join(FAMILY_KINDS)}")
    planners = configs if f.get("planners") == "all" else _names(f"{where}.planners", f.get("planners"), configs)
    out: dict[str, Any] = {"name": name, "kind": kind, "planners": planners, "role": f.get("role", "")}
    if out["role"] not in ("", "static", "walking", "ucy", "crowd"):
        raise _bad(f"{where}.role", out["role"], "one of static, walking, ucy, crowd (or none)")
    if kind in ("generated", "circle"):
        ind = f.get("indices")
        if not (isinstance(ind, list) and len(ind) == 2 and all(isinstance(v, int) and not isinstance(v, bool)
                                                               for v in ind) and 0 <= ind[0] <= ind[1]):
            raise _bad(f"{where}.indices", ind, "[first, last] scene indices, first <= last")
        out["indices"] = (ind[0], ind[1])
    if kind == "generated":
        if f.get("family") not in GENERATED:
            raise _bad(f"{where}.family", f.get("family"), f"one of {', '.join(GENERATED)}")
        out["family"] = f["family"]
    if kind in ("pedestrians", "mixed"):
        if not isinstance(f.get("file"), str) or not re.fullmatch(r"[a-z0-9_]+", f["file"]):
            raise _bad(f"{where}.file", f.get("file"), "a pedestrian file's stem (crowds_zara03)")
        out["file"] = f["file"]
    if kind == "mixed":
        out["boxes"] = _int(f"{where}.boxes", f.get("boxes", 6), 0, 50)
    if kind == "circle":
        from atstar.sim.crowds import CROWD_MODELS, SETTINGS

        out["humans"] = _int(f"{where}.humans", f.get("humans"), 1, 50)
        if f.get("setting") not in SETTINGS:
            raise _bad(f"{where}.setting", f.get("setting"), f"one of {', '.join(SETTINGS)}")
        if f.get("model") not in CROWD_MODELS:
            raise _bad(f"{where}.model", f.get("model"), f"one of {', '.join(CROWD_MODELS)}")
        out["setting"], out["model"] = f["setting"], f["model"]
    if "duration" in f:
        d = f["duration"]
        if isinstance(d, bool) or not isinstance(d, (int, float)) or not 1 <= d <= 120:
            raise _bad(f"{where}.duration", d, "seconds from 1 to 120")
        out["duration"] = float(d)
    return Family(**out)


def load_plan(path: Path = PLAN) -> Plan:
    return parse_plan(path.read_text(encoding="utf-8"))


# --------------------------------------------------------------------------------- the commit's checks

def git(repo: Path, *args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run(["git", *args], capture_output=True, text=True, cwd=repo)


def check_tree(plan: Plan, repo: Path = REPO) -> str | None:
    """Why the final run may not run on this tree (one line), or None."""
    if plan.commit is None:
        return ("the plan's commit is unset (docs/evaluation-plan.md, `commit:`): the lead sets it at freeze "
                "time; use --rehearse or --estimate before that")
    if git(repo, "cat-file", "-e", f"{plan.commit}^{{commit}}").returncode != 0:
        return f"the plan's commit {plan.commit} is not a commit of this repository"
    if git(repo, "diff", "--quiet", plan.commit, "HEAD", "--", ".", ":!docs").returncode != 0:
        head = git(repo, "rev-parse", "--short", "HEAD").stdout.strip()
        return (f"the code differs from the plan's commit {plan.commit} (HEAD is {head}; only docs/ may "
                "change after it)")
    dirty = git(repo, "status", "--porcelain", "--untracked-files=no", "--", ".", ":!docs").stdout.strip()
    plan_dirty = git(repo, "status", "--porcelain", "--", "docs/evaluation-plan.md").stdout.strip()
    if dirty or plan_dirty:
        first = (dirty or plan_dirty).splitlines()[0]
        return f"the tree is dirty ({first.strip()}...): commit or stash first"
    return None


# --------------------------------------------------------------------------------- tuning, the rule

def run_tuning(budget: int, scenes: int, workers: int, out: Path) -> dict[str, Any]:
    """benchmarks/tune.py on this tree; its winners (JSON)."""
    cmd = [sys.executable, str(HERE / "tune.py"), "--budget", str(budget), "--scenes", str(scenes),
           "--workers", str(workers), "--out", str(out / "tuning.txt"), "--json", str(out / "tuning.json")]
    print("tuning:", " ".join(cmd[1:]), flush=True)
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
    data: dict[str, Any] = json.loads((out / "tuning.json").read_text())
    return data


def recommend(winners: dict[str, Any], rule: dict[str, Any]) -> tuple[str, str]:
    """The recommended AT* (a configuration name) and why, from the tuning's winners alone: the
    qualifying candidate of least tuning score; the preferred candidate when its score is within
    ``tie_score_deg`` of that."""
    ok = {k: winners[k] for k in rule["candidates"] if winners.get(k) and winners[k]["qualifies"]}
    if not ok:
        return rule["prefer"], "no candidate qualifies on the tuning scenes: the preferred one, flagged"
    best = min(ok, key=lambda k: (ok[k]["score"], k != rule["prefer"]))
    pref = ok.get(rule["prefer"])
    if best != rule["prefer"] and pref is not None and pref["score"] <= ok[best]["score"] + rule["tie_score_deg"]:
        return rule["prefer"], (f"{rule['prefer']} {pref['score']:.2f} within {rule['tie_score_deg']} of "
                                f"{best} {ok[best]['score']:.2f}: the preferred one")
    others = ", ".join(f"{k} {v['score']:.2f}" for k, v in ok.items() if k != best)
    return best, f"least tuning score {ok[best]['score']:.2f}" + (f" (against {others})" if others else "")


def planner_params(kind: str, winners: dict[str, Any]) -> dict[str, Any]:
    """A configuration's parameters: its tuning winner's (AT* without odometry: AT*'s)."""
    w = winners.get("atstar" if kind == "atstar_no_odometry" else kind)
    if kind == "astar":
        return {}
    if not w:
        raise ValueError(f"winners: no tuned winner for {kind!r}")
    return {k: tuple(v) if isinstance(v, list) else v for k, v in w["params"].items()}


# --------------------------------------------------------------------------------- scenes and runs

def is_held_out(task: dict[str, Any]) -> bool:
    """Whether a task's scene is one the final run keeps (never run before it)."""
    from atstar.sim.crowds import EVALUATION_INDICES

    if task["kind"] == "generated":
        return task["index"] in HELD_OUT_INDICES
    if task["kind"] == "circle":
        return task["index"] in HELD_OUT_INDICES or task["index"] in EVALUATION_INDICES
    return task["file"] in HELD_OUT_FILES


def family_tasks(f: Family) -> list[dict[str, Any]]:
    """A family's scenes (one task per scene; the configurations are added by the caller), each with
    its seed: the sweep's (index x 1009) for generated and circle scenes, the sweep's for a file."""
    base = {"family": f.name, "kind": f.kind, "duration": f.duration, "file": f.file}
    if f.kind == "generated":
        prefix = {"walking": "random", "static": "static", "lcorridor": "lcorridor", "crossing": "crossing"}[f.family]
        return [{**base, "generated": f.family, "scenario": f"{prefix}-{i}", "index": i, "seed": i * 1009}
                for i in range(f.indices[0], f.indices[1] + 1)]
    if f.kind == "circle":
        return [{**base, "scenario": f"{f.name}-{i}", "index": i, "seed": i * 1009, "humans": f.humans,
                 "setting": f.setting, "model": f.model} for i in range(f.indices[0], f.indices[1] + 1)]
    from atstar.sweep import SweepSpec, iter_tasks

    path = PEDESTRIANS / f"{f.file}.txt"
    if not path.is_file():
        raise SystemExit(f"families.{f.name}: {path} is missing (set ATSTAR_PEDESTRIANS)")
    spec = SweepSpec(family="pedestrians", pedestrians=str(path), planners=("astar",))
    out = []
    for t in iter_tasks(spec):  # the scenes' ids only: nothing runs here
        follow = int(str(t["scenario"]).rpartition(":")[2])
        scenario = t["scenario"] + ("+boxes" if f.kind == "mixed" else "")
        out.append({**base, "scenario": scenario, "index": t["task"], "seed": t["seed"], "follow": follow,
                    "path": str(path), "boxes": f.boxes})
    return out


def scene(task: dict[str, Any]) -> dict[str, Any]:
    """The scenario dict of a task."""
    if task["kind"] == "generated":
        from atstar.sweep import PARAMETERS, scene_spec

        return scene_spec({"family": task["generated"], "scenario": task["scenario"],
                           **{k: v[2] for k, v in PARAMETERS.items()}}, task["duration"])
    if task["kind"] == "circle":
        from atstar.sim.crowds import circle_crossing_scenario

        return circle_crossing_scenario(task["index"], humans=task["humans"], setting=task["setting"],
                                        model=task["model"])
    if task["kind"] == "mixed":
        from atstar.sim.mixed import mixed_scenario

        return mixed_scenario(task["path"], task["follow"], 0, boxes=task["boxes"])
    from atstar.sim.pedestrians import pedestrian_scenario

    return pedestrian_scenario(task["path"], task["follow"])


COLUMNS = ["family", "scenario", "seed", "config", "kind", *METRICS, "drove_into", "struck_stopped", "struck_driving",
           "avoidable", "not_avoidable", "final_distance_m", "wall_s"]


def run_task(job: tuple[dict[str, Any], str, str, dict[str, Any], bool, bool]) -> dict[str, Any]:
    """One scene with one configuration -> one row. Refuses a held-out scene unless ``final``;
    labels the counted contacts (cause, avoidability) when ``label``."""
    from atstar.sim import simulate
    from atstar.sim.avoidability import cause, label_contacts

    task, config, kind, params, final, label = job
    if not final and is_held_out(task):
        raise RuntimeError(f"{task['scenario']}: a held-out scene outside the final run")
    link = tune.NoOdometry if kind == "atstar_no_odometry" else None
    t0 = time.perf_counter()
    r = simulate(scene(task), tune.make(kind, params), seed=task["seed"], link=link)
    wall = time.perf_counter() - t0
    m = r.metrics
    d = np.hypot(r.log["person_x"] - r.log["robot_x"], r.log["person_y"] - r.log["robot_y"])
    # each counted contact's cause and avoidability (after the timed run; seconds a contact in a dense crowd)
    labels = label_contacts(r) if label else []
    causes = [cause(c) for c in r.contacts if not c.appeared]  # (the cause alone is cheap: every configuration)
    return {"family": task["family"], "scenario": task["scenario"], "seed": task["seed"], "config": config,
            "kind": kind, **{k: m[k] for k in METRICS},
            "drove_into": sum(c.person and c.at_fault for c in r.contacts if not c.appeared),
            "struck_stopped": causes.count("struck while stopped"), "struck_driving": causes.count("struck while driving"),
            "avoidable": sum(lab.avoidable for lab in labels) if label else None,
            "not_avoidable": sum(not lab.avoidable for lab in labels) if label else None,
            "final_distance_m": round(float(d[-1]), 4) if len(d) else None, "wall_s": round(wall, 4)}


def run_family(jobs: list[tuple[Any, ...]], path: Path, workers: int, say: Callable[[str], None]) -> list[dict]:
    """Run ``jobs`` into the CSV at ``path``, skipping those already in it (resumable); all its rows."""
    done: set[tuple[str, str, str]] = set()
    if path.exists():  # resumed: keep the whole rows (an interrupted write may have left half of one)
        with open(path, newline="") as fh:
            whole = [r for r in csv.DictReader(fh) if None not in r.values() and None not in r]
        with open(path, "w", newline="") as fh:
            w = csv.DictWriter(fh, fieldnames=COLUMNS)
            w.writeheader()
            w.writerows(whole)
        done = {(r["scenario"], r["seed"], r["config"]) for r in whole}
        say(f"  {path.stem}: resumed, {len(done)} runs there")
    todo = [j for j in jobs if (j[0]["scenario"], str(j[0]["seed"]), j[1]) not in done]
    t0 = time.time()
    with open(path, "a", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=COLUMNS)
        if fh.tell() == 0:
            w.writeheader()
        with multiprocessing.Pool(workers) as pool:
            for i, row in enumerate(pool.imap(run_task, todo, chunksize=2), 1):
                w.writerow(row)
                if i % 25 == 0 or i == len(todo):
                    fh.flush()
                    el = time.time() - t0
                    say(f"  {path.stem}: {i}/{len(todo)} runs, {el:.0f} s, ETA {el / i * (len(todo) - i):.0f} s")
    return read_rows(path)


def read_rows(path: Path) -> list[dict[str, Any]]:
    """A family's CSV, typed (`atstar.sweep.typed_row`), in the order written."""
    from atstar.sweep import typed_row

    with open(path, newline="") as fh:
        return [typed_row(r, ("family", "scenario", "config", "kind")) for r in csv.DictReader(fh)]


# --------------------------------------------------------------------------------- statistics

def paired(rows: list[dict[str, Any]], a: str, b: str, metric: str, tie: float) -> dict[str, Any] | None:
    """``a`` minus ``b`` per scene on ``metric`` (scenes both ran, the metric defined in both): the
    mean, its 95 % Student-t interval, and a's wins (lower by more than ``tie``) / ties / losses."""
    by: dict[str, dict[tuple[Any, Any], Any]] = {a: {}, b: {}}
    for r in rows:
        if r["config"] in by:
            by[r["config"]][(r["scenario"], r["seed"])] = r[metric]
    keys = sorted(k for k in by[a] if k in by[b] and by[a][k] is not None and by[b][k] is not None)
    if len(keys) < 2:
        return None
    d = np.array([float(by[a][k]) - float(by[b][k]) for k in keys])
    half = student_t_interval(d)
    mean = float(d.mean())
    return {"n": len(d), "mean": mean, "lo": mean - half, "hi": mean + half,
            "wins": int((d < -tie).sum()), "ties": int((np.abs(d) <= tie).sum()), "losses": int((d > tie).sum()),
            "verdict": "below" if mean + half < 0 else "above" if mean - half > 0 else "tie"}


def rate(hits: int, n: int) -> str:
    lo, hi = wilson_interval(hits, n)
    return f"{hits} / {n} ({100 * hits / n:.1f} % [{100 * lo:.1f}, {100 * hi:.1f}])"


def mean_ci(values: list[Any]) -> str:
    v = np.array([float(x) for x in values if x is not None and math.isfinite(float(x))])
    if len(v) < 2:
        return f"{v.mean():.2f}" if len(v) else "-"
    return f"{v.mean():.2f} ± {student_t_interval(v):.2f}"


def path_ratio(rows: list[dict[str, Any]], config: str) -> float | None:
    """The mean over scenes of the configuration's path over plain A*'s on the same scene, minus one."""
    base = {(r["scenario"], r["seed"]): r["path_length_m"] for r in rows if r["config"] == "astar"}
    ratios = [r["path_length_m"] / base[k] for r in rows if r["config"] == config
              and (k := (r["scenario"], r["seed"])) in base and base[k] and r["path_length_m"] is not None]
    return float(np.mean(ratios)) - 1.0 if ratios else None


# --------------------------------------------------------------------------------- the report

PRIMARY = ("angular_jerk_applied_mean", "omega_swings", "max_heading_change_deg", "p95_heading_change_deg")
FIELD = ("path_length_m", "speed_mean_mps", "accel_max_mps2", "jerk_applied_mean", "jerk_applied_max", "min_ttc_s",
         "intrusion_s", "max_heading_change_unchanged_deg", "p95_heading_change_unchanged_deg")
LABEL = {"angular_jerk_applied_mean": "angular jerk (rad/s³)", "omega_swings": "ω swings / run",
         "omega_limit_s": "at the ω limit (s)", "max_heading_change_deg": "max \\|Δγ\\| (°)",
         "p95_heading_change_deg": "p95 \\|Δγ\\| (°)", "max_heading_change_unchanged_deg": "max \\|Δγ\\| unchanged (°)",
         "p95_heading_change_unchanged_deg": "p95 \\|Δγ\\| unchanged (°)", "path_length_m": "path (m)",
         "stalled_s": "stalled (s)", "min_gap_people_m": "min gap to people (m)", "intrusion_s": "intrusion (s)",
         "min_ttc_s": "min TTC (s)", "speed_mean_mps": "mean speed (m/s)", "jerk_applied_mean": "jerk (m/s³)",
         "following_zone_ratio": "following zone", "accel_max_mps2": "max accel. (m/s²)",
         "jerk_applied_max": "max jerk (m/s³)"}


def family_section(f: Family, rows: list[dict[str, Any]], rec: str, ties: dict[str, float]) -> list[str]:
    configs = [c for c in f.planners if any(r["config"] == c for r in rows)]
    n_scenes = len({(r["scenario"], r["seed"]) for r in rows})
    out = [f"### {f.name} ({n_scenes} scenes; {_describe(f)})", ""]
    out += ["| configuration | runs | with a contact | drove into | contacts: drove into / struck stopped / struck "
            "driving | avoidable / not | success | timeouts | "
            "path vs A\\* | " + " | ".join(LABEL[m] for m in PRIMARY + ("omega_limit_s", "stalled_s", "min_gap_people_m",
                                                                       "following_zone_ratio")) + " |",
            "|---|---:|---:|---:|---:|---:|---:|---:|---:|" + "---:|" * 8]
    for c in configs:
        rs = [r for r in rows if r["config"] == c]
        n = len(rs)
        p = path_ratio(rows, c)
        cells = [mean_ci([r[m] for r in rs]) for m in PRIMARY + ("omega_limit_s", "stalled_s", "min_gap_people_m",
                                                                 "following_zone_ratio")]
        out.append(f"| {c}{' (recommended)' if c == rec else ''} | {n} | "
                   f"{rate(sum((r['collisions'] or 0) > 0 for r in rs), n)} | "
                   f"{rate(sum((r['drove_into'] or 0) > 0 for r in rs), n)} | "
                   f"{int(sum(r['drove_into'] or 0 for r in rs))} / {int(sum(r['struck_stopped'] or 0 for r in rs))} / "
                   f"{int(sum(r['struck_driving'] or 0 for r in rs))} | {_labels(rs)} | "
                   f"{rate(sum(r['success'] for r in rs), n)} | "
                   f"{sum(r['timeout'] for r in rs)} | {'-' if p is None else f'{100 * p:+.1f} %'} | "
                   + " | ".join(cells) + " |")
    out += ["", "The field's measures (Francis et al., ACM THRI 2025) and the heading over the cycles the safety "
                "layer left alone; means ± the 95 % t half-width:", "",
            "| configuration | " + " | ".join(LABEL[m] for m in FIELD) + " | safety changed the command |",
            "|---|" + "---:|" * (len(FIELD) + 1)]
    for c in configs:
        rs = [r for r in rows if r["config"] == c]
        out.append(f"| {c} | " + " | ".join(mean_ci([r[m] for r in rs]) for m in FIELD)
                   + f" | {mean_ci([r['safety_changed_ratio'] for r in rs])} |")
    out += ["", f"Paired per scene, {rec} minus each configuration: mean [95 % t interval]; wins / ties / "
                "losses of the recommended (a tie: within the plan's tolerance); below / tie / above zero.", "",
            "| against | " + " | ".join(LABEL[m] for m in PRIMARY) + " | runs with a contact (rec. / other) |",
            "|---|" + "---|" * (len(PRIMARY) + 1)]
    for c in configs:
        if c == rec:
            continue
        cells = []
        for m in PRIMARY:
            s = paired(rows, rec, c, m, ties.get(m, 0.0))
            cells.append("-" if s is None else f"{s['mean']:+.2f} [{s['lo']:+.2f}, {s['hi']:+.2f}] "
                                                f"{s['wins']}/{s['ties']}/{s['losses']} {s['verdict']}")
        hits = [sum((r["collisions"] or 0) > 0 for r in rows if r["config"] == x) for x in (rec, c)]
        out.append(f"| {c} | " + " | ".join(cells) + f" | {hits[0]} / {hits[1]} |")
    return out + [""]


def _labels(rs: list[dict[str, Any]]) -> str:
    """Avoidable / not avoidable counted contacts, or "not labelled" (a configuration the plan does not label)."""
    if any(r["avoidable"] is None for r in rs):
        return "not labelled"
    return f"{int(sum(r['avoidable'] for r in rs))} / {int(sum(r['not_avoidable'] for r in rs))}"


def _describe(f: Family) -> str:
    """A family's scenes in words (a rehearsal's: its development stand-ins)."""
    if f.kind == "generated":
        return f"generated `{f.family}`, indices {f.indices[0]}-{f.indices[1]}, {f.duration:g} s"
    if f.kind == "circle":
        return (f"circle crossing, {f.humans} humans, {f.setting}, {f.model}, indices "
                f"{f.indices[0]}-{f.indices[1]}")
    return f"`{f.file}.txt`, every track of 10 s or more" + (f", {f.boxes} boxes" if f.kind == "mixed" else "")


def target_check(plan: Plan, fams: dict[str, Family], rows: dict[str, list[dict]], rec: str) -> list[str]:
    """§5 and issue 30's targets, met or missed by how much."""
    t = plan.targets
    ties = plan.statistics["ties"]
    out = ["## Target check", "", "| target | family | measured | verdict |", "|---|---|---|---|"]
    for name, f in fams.items():
        if f.role == "" or name not in rows:
            continue
        rs = rows[name]
        others = [c for c in f.planners if c != rec and any(r["config"] == c for r in rs)]
        for m in PRIMARY:
            verdicts = {c: paired(rs, rec, c, m, ties.get(m, 0.0)) for c in others}
            missed = [f"{c}: fewer than two paired scenes" if s is None else
                      f"{c} {s['mean']:+.2f} [{s['lo']:+.2f}, {s['hi']:+.2f}] ({s['verdict']})"
                      for c, s in verdicts.items() if s is None or s["verdict"] != "below"]
            out.append(f"| §5 smallest mean {LABEL[m]} | {name} | {len(others) - len(missed)} of {len(others)} "
                       f"intervals below zero | {'met' if not missed else 'missed: ' + '; '.join(missed)} |")
        hit = {c: sum((r["collisions"] or 0) > 0 for r in rs if r["config"] == c) for c in f.planners}
        baselines = [c for c in others if not c.startswith("atstar")]
        best = min((hit[c] for c in baselines), default=None)
        if best is not None:
            out.append(f"| §5 no more runs with a contact than the best baseline | {name} | {hit[rec]} against "
                       f"{best} | {'met' if hit[rec] <= best else f'missed by {hit[rec] - best} runs'} |")
        p = path_ratio(rs, rec)
        if p is not None:
            lim = t["path_slack"] - 1.0
            out.append(f"| §5 path at most {100 * lim:.0f} % longer than plain A\\* | {name} | {100 * p:+.2f} % | "
                       + ("met" if p <= lim else f"missed by {100 * (p - lim):.2f} points") + " |")
    c5 = t["circle_contacts"]
    if c5["family"] in rows:
        rs = [r for r in rows[c5["family"]] if r["config"] == rec]
        n, hits = len(rs), sum((r["collisions"] or 0) > 0 for r in rs)
        ok = n >= c5["min_runs"] and hits <= c5["max_rate"] * n
        out.append(f"| §5 contacts in at most {100 * c5['max_rate']:g} % of at least {c5['min_runs']} runs | "
                   f"{c5['family']} | {rate(hits, n) if n else '-'} | "
                   + ("met" if ok else f"missed ({n} runs, {hits} with a contact)") + " |")
    for spec in t.get("issue30", []):
        out.append(_issue30(spec, rows, rec))
    return out + [""]


def _issue30(spec: dict[str, Any], rows: dict[str, list[dict]], rec: str) -> str:
    fam = spec["family"]
    if fam not in rows:
        return f"| issue 30: {spec['what']} | {fam} | not run | - |"
    parts, ok = [], True
    for c in spec.get("planners", [rec]):
        c = rec if c == "recommended" else c
        rs = [r for r in rows[fam] if r["config"] == c]
        n = len(rs) or 1
        contact = sum((r["collisions"] or 0) > 0 for r in rs)
        drove = sum((r["drove_into"] or 0) > 0 for r in rs)
        near = sum((r["final_distance_m"] or math.inf) <= 3.0 for r in rs)
        if "max_contact_rate" in spec:
            ok &= contact <= spec["max_contact_rate"] * n
            parts.append(f"{c}: with a contact {contact} of {len(rs)}")
        if "max_drove_into" in spec:
            ok &= drove <= spec["max_drove_into"]
            parts.append(f"drove into {drove}")
        if "min_within_3m" in spec:
            ok &= near >= spec["min_within_3m"] * n
            parts.append(f"within 3 m at the end {near}")
        if "max_heading" in spec:
            mx = np.mean([r["max_heading_change_deg"] for r in rs if r["max_heading_change_deg"] is not None])
            p95 = np.mean([r["p95_heading_change_deg"] for r in rs if r["p95_heading_change_deg"] is not None])
            lim_max, lim_p95 = spec["max_heading"]
            ok &= mx <= lim_max and p95 <= lim_p95
            parts.append(f"{c}: max / p95 {mx:.1f} / {p95:.1f}° against at most {lim_max} / {lim_p95}°")
    return f"| issue 30: {spec['what']} | {fam} | {'; '.join(parts)} | {'met' if ok else 'missed'} |"


def anchors_section(plan: Plan, rows: dict[str, list[dict]], rec: str) -> list[str]:
    out = ["## The anchors' published figures beside ours", "",
           "| scene | source | their method | their figures | ours (recommended AT\\*) | note |", "|---|---|---|---|---|---|"]
    for a in plan.anchors:
        rs = [r for r in rows.get(a["family"], []) if r["config"] == rec]
        n = len(rs)
        ours = "not run" if not n else (f"success {rate(sum(r['success'] for r in rs), n)}; with a contact "
                                        f"{rate(sum((r['collisions'] or 0) > 0 for r in rs), n)}")
        out.append(f"| {a['family']} | {a['source']} | {a['method']} | {a['figures']} | {ours} | {a['note']} |")
    return out + [""]


def report(plan: Plan, commit: str, tuning: dict[str, Any], rec: str, why: str, rows: dict[str, list[dict]],
           rehearsal: bool, load: str) -> str:
    fams = {f.name: rehearsal_family(f, plan.rehearsal) if rehearsal else f for f in plan.families}
    title = "Rehearsal (development scenes only, NOT the final result)" if rehearsal else "Final evaluation"
    out = [f"# {title}: commit {commit}, {time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())}", "",
           f"`python benchmarks/final.py{' --rehearse' if rehearsal else ''}` on commit {commit}; {load}. "
           "The plan: docs/evaluation-plan.md (its yaml block, read by the script).", "",
           "## Tuning and the recommended AT\\*", "",
           f"Tuning (benchmarks/tune.py, N = {tuning['budget']}, {tuning['scenes']} + {tuning['scenes']} tuning "
           f"scenes, on {tuning['commit']}): plain A\\* path {tuning['astar_path_m']:.2f} m.", "",
           "| planner | winner | tuning score (°) | qualifies | note |", "|---|---|---:|---|---|"]
    for k, w in tuning["winners"].items():
        out.append(f"| {k} | " + ("no configuration ran | - | - | - |" if w is None else
                                   f"{tune.fmt(w['params'])} | {w['score']:.2f} | {w['qualifies']} | {w['note']} |"))
    out += ["", f"**Recommended: {rec}** ({why}; the rule of the plan, from the tuning scenes alone).", "",
            "## The families", ""]
    for name, rs in rows.items():
        out += family_section(fams[name], rs, rec, plan.statistics["ties"])
    out += target_check(plan, fams, rows, rec)
    out += anchors_section(plan, rows, rec)
    out += ["## What changed since the last release and why", "", plan.changes or "(the plan gives none)", ""]
    return "\n".join(out)


def add_to_results(text: str, commit: str, path: Path) -> None:
    """Add a run's report to ``path`` as a new run; an earlier run (this commit's too) stays."""
    old = path.read_text(encoding="utf-8") if path.exists() else ""
    runs = len(re.findall(r"^<!-- final run \d+", old, flags=re.M))
    same = len(re.findall(rf"^<!-- final run \d+ on {re.escape(commit)} -->", old, flags=re.M))
    note = (f"\n\n> A re-run on the same commit {commit}: run {runs + 1}; the earlier "
            f"{'run' if same == 1 else 'runs'} on it stay{'s' if same == 1 else ''} above, not overwritten.\n"
            if same else "")
    header = "" if old else "# Final evaluation (issue 33 §4)\n\nWritten by `benchmarks/final.py`; every run stays.\n"
    path.write_text(old + header + f"\n<!-- final run {runs + 1} on {commit} -->\n" + note
                    + "\n" + _demote(text) + "\n", encoding="utf-8")


def _demote(text: str) -> str:
    """Headings one level down (the page has its own title)."""
    return re.sub(r"^(#+) ", lambda m: "#" + m.group(1) + " ", text, flags=re.M)


# --------------------------------------------------------------------------------- rehearsal, estimate

def rehearsal_family(f: Family, r: dict[str, Any]) -> Family:
    """The development stand-in of a family: generated indices ``r['indices']``, circle indices
    ``r['circle_indices']``, the file ``r['files'][f.file]`` (zara02 for zara03)."""
    from dataclasses import replace

    if f.kind == "generated":
        return replace(f, indices=tuple(r["indices"]))
    if f.kind == "circle":
        return replace(f, indices=tuple(r["circle_indices"]))
    return replace(f, file=r["files"].get(f.file, f.file))


def rehearsal_tasks(f: Family, r: dict[str, Any]) -> list[dict[str, Any]]:
    """A rehearsal family's tasks, the pedestrian files cut to their first ``r['tracks']`` scenes."""
    ts = family_tasks(rehearsal_family(f, r))
    return ts[:r["tracks"]] if f.kind in ("pedestrians", "mixed") else ts


def estimate(plan: Plan, winners: dict[str, Any], workers: int, per: int, say: Callable[[str], None]) -> float:
    """CPU seconds per run on ``per`` development scenes of every family and configuration (one
    process; CPU time, not wall time, so that the other users of a shared machine inflate it
    less), their mean times the plan's counts, over ``workers`` free cores: the final run's
    estimated seconds."""
    r = plan.rehearsal
    total = 0.0
    say(f"{'family':<24} {'configuration':<20} {'cpu s/run':>9} {'runs':>6} {'core-s':>8}")
    for f in plan.families:
        dev = rehearsal_tasks(f, r)[:per]
        final_count = len(family_tasks(f))  # (a file's scenes are counted from its tracks: nothing runs)
        for c in f.planners:
            cpu = []
            for t in dev:
                t0 = time.process_time()
                run_task((t, c, c, planner_params(c, winners), False, c in plan.labelled))
                cpu.append(time.process_time() - t0)
            s = float(np.mean(cpu))
            total += s * final_count
            say(f"{f.name:<24} {c:<20} {s:9.3f} {final_count:6d} {s * final_count:8.0f}")
    tune_runs = _tuning_runs(plan)
    cpu = []
    for spec in tune.scenes(per):  # (the tuning scenes: indices 10000 on)
        for k in ("astar", "atstar", "atstar_history", "biased", "homotopy", "vfh"):
            t0 = time.process_time()
            tune.one((k, planner_params(k, winners), spec, 0))
            cpu.append(time.process_time() - t0)
    tune_s = float(np.mean(cpu)) * tune_runs
    say(f"{'tuning':<24} {'(every planner)':<20} {np.mean(cpu):9.3f} {tune_runs:6d} {tune_s:8.0f}"
        "  (at most: every planner widened once)")
    wall = (total + tune_s) / workers
    say(f"estimate: {total:.0f} s of families + {tune_s:.0f} s of tuning = {total + tune_s:.0f} CPU s: "
        f"{wall / 60:.0f} min on {workers} free cores")
    return wall


def _tuning_runs(plan: Plan) -> int:
    """At most: plain A* and AT* without odometry once, every tuned planner over two rounds."""
    return (2 + 2 * plan.tuning["budget"] * len(tune.SPACES)) * 2 * plan.tuning["scenes"]


# --------------------------------------------------------------------------------- the command

def run_folder(base: Path, commit: str) -> Path:
    """The output folder of a run on ``commit``: final/COMMIT, an unfinished run's to resume it;
    after a finished run (its report.md written) a re-run gets final/COMMIT-run2, -run3, ..."""
    k = 1
    while True:
        path = base / (commit if k == 1 else f"{commit}-run{k}")
        if not (path / "report.md").exists():
            return path
        k += 1


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--rehearse", action="store_true", help="the pipeline on development scenes, into a temp folder")
    ap.add_argument("--estimate", action="store_true", help="per-run times on development scenes; the final wall time")
    ap.add_argument("--plan", default=str(PLAN), help="the plan (docs/evaluation-plan.md)")
    ap.add_argument("--out", default="", help="the output folder (default: final/COMMIT, rehearsal: a temp folder)")
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--tuning", default="", help="(rehearsal, estimate) a tune.py --json file to use instead of tuning")
    args = ap.parse_args(argv)
    if args.workers < 1:
        print(f"final.py: --workers: expected a count >= 1, got {args.workers}", file=sys.stderr)
        return 2
    try:
        plan = load_plan(Path(args.plan))
    except (OSError, PlanError) as e:
        print(f"final.py: {e}", file=sys.stderr)
        return 2
    from atstar.sim.runner import SWING_OMEGA

    if SWING_OMEGA != plan.statistics["swing_omega"]:
        print(f"final.py: refused: the code's swing threshold SWING_OMEGA = {SWING_OMEGA} rad/s differs from the "
              f"plan's statistics.swing_omega = {plan.statistics['swing_omega']}", file=sys.stderr)
        return 2
    final = not (args.rehearse or args.estimate)
    if final:
        why = check_tree(plan)
        if why:
            print(f"final.py: refused: {why}", file=sys.stderr)
            return 2
    if args.tuning and final:
        print("final.py: --tuning: the final run tunes on its own commit (rehearsal and estimate only)",
              file=sys.stderr)
        return 2
    head = git(REPO, "rev-parse", "--short", "HEAD").stdout.strip() or "unknown"
    # the final run names the plan's commit (HEAD differs from it in docs/ at most); a rehearsal HEAD
    commit = git(REPO, "rev-parse", "--short", plan.commit).stdout.strip() if final and plan.commit else head
    out = Path(args.out) if args.out else (run_folder(REPO / "final", commit) if final else
                                           Path(tempfile.mkdtemp(prefix="atstar-final-")))
    out.mkdir(parents=True, exist_ok=True)
    log = open(out / "progress.log", "a", encoding="utf-8")

    def say(line: str) -> None:
        print(line, flush=True)
        log.write(line + "\n")
        log.flush()

    load = f"load {os.getloadavg()[0]:.1f} at the start" + ("" if commit == head else f"; run from HEAD {head}, "
                                                              "the same code (docs/ may differ)")
    say(f"final.py {'rehearsal' if args.rehearse else 'estimate' if args.estimate else 'FINAL RUN'} on {commit}, "
        f"{args.workers} workers, {load}; output {out}")
    r = plan.rehearsal
    if args.tuning:
        tuning = json.loads(Path(args.tuning).read_text())
    elif (out / "tuning.json").exists():  # resumed: the tuning of this folder's run
        tuning = json.loads((out / "tuning.json").read_text())
        say("tuning: resumed from " + str(out / "tuning.json"))
    elif final:
        tuning = run_tuning(plan.tuning["budget"], plan.tuning["scenes"], args.workers, out)
    else:
        tuning = run_tuning(r["tuning_budget"], r["tuning_scenes"], args.workers, out)
    winners = tuning["winners"]
    if args.estimate:
        estimate(plan, winners, args.workers, r["estimate_scenes"], say)
        return 0
    rec, why = recommend(winners, plan.recommendation)
    say(f"recommended AT*: {rec} ({why})")
    rows: dict[str, list[dict]] = {}
    for f in plan.families:
        ts = family_tasks(f) if final else rehearsal_tasks(f, r)
        jobs = [(t, c, c, planner_params(c, winners), final, c in plan.labelled) for t in ts for c in f.planners]
        say(f"{f.name}: {len(ts)} scenes x {len(f.planners)} configurations = {len(jobs)} runs")
        rows[f.name] = run_family(jobs, out / f"{f.name}.csv", args.workers, say)
    text = report(plan, commit, tuning, rec, why, rows, not final,
                  load + f", {os.getloadavg()[0]:.1f} at the end")
    (out / "report.md").write_text(text, encoding="utf-8")
    say(f"wrote {out / 'report.md'}")
    if final:
        target = REPO / plan.output["results"]
        add_to_results(text, commit, target)
        say(f"added the run to {target}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
