"""Draw every figure of the README and docs/ from the current code, with seeded, fixed inputs.

    python tools/figures.py [OUT] [--only NAME,NAME] [--list]

OUT is the folder to write to (default: docs/figures of this checkout). Each figure is drawn the
way the library draws it (atstar.plot, the simulator, atstar demo's and atstar plan's own code);
one that shows numbers (legend degrees, counts, speeds) also writes them beside it as NAME.json,
and tests/python/test_figures.py computes those numbers again from a fresh run and compares. A
figure that shows no number is listed as such (NUMBER_FREE). One progress line per figure.
"""

from __future__ import annotations

import argparse
import contextlib
import io
import json
import math
import os
import shutil
import sys
import tempfile
import time
from dataclasses import dataclass
from functools import cache
from pathlib import Path
from typing import Any, Callable

import numpy as np

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO / "tests" / "python"))
from shared_data import REALSCANS  # noqa: E402  ($ATSTAR_REALSCANS, or ../shared/realscans)

#: What every figure is drawn from, fixed before drawing: the demo's seed; the standing-person sweep
#: (scenes, seconds each; every planner); the headings-from-geometry runs (every built-in scene).
SEED = 0
SWEEP_SCENES, SWEEP_DURATION = 20, 10.0
GEOMETRY_PLANNERS = {"AT*": "atstar", "A*": "astar"}
GEOMETRY_MODES = ("grid", "pulled")
#: README's plan command (the picture beside it is what it draws): README.md and
#: docs/tutorials/own-map.md show it with --out plan.png --path-csv path.csv.
PLAN_ARGS = ("--start", "-1.0,0.5", "--goal", "12.5,0.3", "--inflate", "0.3", "--thin")
#: The real scan of docs/sensors.md: leg_tracker's positive_1.bag, scan 150, the wheelchair's right
#: laser and footprint (leg_tracker's urdf/FRMI_model.urdf.xacro, as in tests/python/test_realscans.py).
REAL_BAG, REAL_SCAN = "positive_1.bag", 150
RIGHT_LASER = (0.862, -0.232019, -0.785398)
CHAIR = np.array([[-0.25, -0.325], [0.912, -0.325], [0.912, 0.325], [-0.25, 0.325]])


def _r(x: Any, nd: int = 4) -> Any:
    """A number as a sidecar keeps it: rounded (None stays None)."""
    return None if x is None else round(float(x), nd)


# ---------------------------------------------------------------------------
# The demo's runs: trajectories_static, headings_static, window_replan
# ---------------------------------------------------------------------------


@cache
def demo() -> dict[str, list[Any]]:
    """``atstar demo``'s runs (seed 0, both scenes, every demo planner), as the demo makes them."""
    from atstar.cli.simulate import demo_runs

    return demo_runs(SEED)


def _identical_to(runs: list[Any]) -> list[str | None]:
    """For each run, the planner of an earlier run that drove the very same robot path (the pictures
    draw it dashed and say so), or None."""
    def same(a: Any, b: Any) -> bool:
        return len(a.log["t"]) == len(b.log["t"]) and all(np.array_equal(a.log[k], b.log[k])
                                                          for k in ("robot_x", "robot_y"))
    return [next((runs[j].planner for j in range(i) if same(runs[j], run)), None) for i, run in enumerate(runs)]


def trajectories_numbers(runs_by_scenario: dict[str, list[Any]]) -> dict[str, Any]:
    """The legend of trajectories_static: each planner's max |Δγ| (drawn rounded to degrees) and
    collisions, and which run is identical to an earlier one."""
    runs = runs_by_scenario["static"]
    return {"scenario": "static", "seed": SEED,
            "runs": [{"planner": run.planner, "max_heading_change_deg": _r(run.metrics["max_heading_change_deg"]),
                      "collisions": run.metrics["collisions"], "identical_to": twin}
                     for run, twin in zip(runs, _identical_to(runs))]}


def draw_trajectories(path: str, runs_by_scenario: dict[str, list[Any]]) -> None:
    from atstar import plot
    from atstar.cli.simulate import demo_titles

    plot.save_trajectories(path, runs_by_scenario["static"], title=demo_titles("static")[0])


def thresholds_deg(planners: list[str], config: Any) -> dict[str, float]:
    """The heading threshold (degrees) each AT* planner among ``planners`` is built with: the dotted
    lines of the heading picture."""
    from atstar import ATStarPlanner
    from atstar.follow import make_planner

    out = {}
    for name in planners:
        planner = make_planner(name, config)
        if isinstance(planner, ATStarPlanner):
            out[name] = _r(math.degrees(planner.heading_threshold))
    return out


def headings_numbers(runs_by_scenario: dict[str, list[Any]]) -> dict[str, Any]:
    """headings_static: the thresholds drawn, and per planner the highest |Δγ| of its curve and how many
    cycles its curve has over its threshold (the demo table's ``>thr``)."""
    from atstar.sim import SimConfig
    from atstar.stats import heading_changes_deg

    runs = runs_by_scenario["static"]
    return {"scenario": "static", "seed": SEED,
            "thresholds_deg": thresholds_deg([run.planner for run in runs], SimConfig().follower),
            "runs": [{"planner": run.planner,
                      "max_heading_change_deg": _r(heading_changes_deg(run.log["desired_heading"]).max()),
                      "heading_changes_over_threshold": run.metrics["heading_changes_over_threshold"],
                      "identical_to": twin}
                     for run, twin in zip(runs, _identical_to(runs))]}


def draw_headings(path: str, runs_by_scenario: dict[str, list[Any]]) -> None:
    from atstar import plot
    from atstar.cli.simulate import demo_titles
    from atstar.sim import SimConfig

    plot.save_headings(path, runs_by_scenario["static"], config=SimConfig().follower,
                       title=demo_titles("static")[1])


def window_numbers(runs_by_scenario: dict[str, list[Any]]) -> dict[str, Any]:
    """window_replan: the window the demo picks (scene, planner, time in the title), its branch, how many
    candidates it drew and the three headings (degrees, window frame: 0 straight ahead, left positive)."""
    from atstar.cli.simulate import demo_window

    pick = demo_window(runs_by_scenario)
    if pick is None:
        raise RuntimeError("the demo's runs kept no window to draw")
    scen, planner, snap, title = pick
    plan = snap["plan"]

    def deg(a: Any) -> Any:
        return None if a is None else _r(math.degrees(a), 2)
    return {"scenario": scen, "planner": planner, "seed": SEED, "title": title, "t_s": _r(snap["t"], 2),
            "cycle": int(snap["cycle"]), "branch": plan.branch, "candidates": len(plan.candidates),
            "heading_deg": deg(plan.heading), "astar_heading_deg": deg(plan.astar_heading),
            "previous_heading_deg": deg(snap.get("prev_window"))}


def draw_window(path: str, runs_by_scenario: dict[str, list[Any]]) -> None:
    from atstar import plot
    from atstar.cli.simulate import demo_window

    pick = demo_window(runs_by_scenario)
    assert pick is not None  # window_numbers said why, had it been None
    plot.save_window(path, pick[2], title=pick[3])


# ---------------------------------------------------------------------------
# The standing-person sweep: box_max_heading, cdf_dgamma
# ---------------------------------------------------------------------------


@cache
def sweep_rows() -> list[dict[str, Any]]:
    """``atstar sweep --family static --scenarios 20 --duration 10`` (every planner), its rows in order."""
    from atstar.sweep import SweepSpec, iter_tasks, run_task

    spec = SweepSpec(family="static", scenarios=SWEEP_SCENES, duration=SWEEP_DURATION)
    return [run_task(task, SWEEP_DURATION) for task in iter_tasks(spec)]


def _planners(rows: list[dict[str, Any]]) -> list[str]:
    return list(dict.fromkeys(r["planner"] for r in rows))


def box_numbers(rows: list[dict[str, Any]]) -> dict[str, Any]:
    """box_max_heading: runs per planner (the title) and each planner's max |Δγ| per scene (the box),
    with the median and quartiles the box draws."""
    out: dict[str, Any] = {"family": "static", "scenes": SWEEP_SCENES, "duration_s": SWEEP_DURATION, "planners": {}}
    for p in _planners(rows):
        v = [r["max_heading_change_deg"] for r in rows if r["planner"] == p]
        w = np.array([x for x in v if x is not None], dtype=float)
        q1, med, q3 = np.percentile(w, [25, 50, 75]) if len(w) else (None, None, None)
        out["planners"][p] = {"runs": len(v), "max_heading_change_deg": [_r(x) for x in v],
                              "median": _r(med), "q1": _r(q1), "q3": _r(q3)}
    return out


def cdf_numbers(rows: list[dict[str, Any]]) -> dict[str, Any]:
    """cdf_dgamma: per planner the cycles counted and the share of them with |Δγ| <= 2°, 10°, 30° and 90°
    (points of its curve)."""
    from atstar.sweep import HIST_BINS

    out: dict[str, Any] = {"family": "static", "scenes": SWEEP_SCENES, "duration_s": SWEEP_DURATION, "planners": {}}
    for p in _planners(rows):
        hist = np.sum([np.array(r["dgamma_hist"].split(), dtype=float) for r in rows if r["planner"] == p], axis=0)
        cdf = np.cumsum(hist) / max(hist.sum(), 1)
        at = {f"le_{d}deg": _r(cdf[int(np.searchsorted(HIST_BINS, d)) - 1], 6) for d in (2, 10, 30, 90)}
        out["planners"][p] = {"cycles": int(hist.sum()), **at}
    return out


def _sweep_picture(name: str) -> Callable[[str, list[dict[str, Any]]], None]:
    def draw(path: str, rows: list[dict[str, Any]]) -> None:
        from atstar import plot

        with tempfile.TemporaryDirectory() as tmp:
            written = plot.save_sweep_plots(tmp, rows)
            shutil.copyfile(next(w for w in written if os.path.basename(w) == name), path)
    return draw


# ---------------------------------------------------------------------------
# Headings from geometry: dgamma_hist
# ---------------------------------------------------------------------------


@cache
def geometry_runs() -> dict[tuple[str, str], np.ndarray]:
    """Per-cycle |Δγ| (degrees) of AT* and A* in both path modes on every built-in scene, seed 0, each
    planner built with the simulator's defaults and only ``path_mode`` changed
    (benchmarks/heading_geometry.py runs seeds 0-9 and every path planner)."""
    from dataclasses import replace

    import atstar.sim as sim
    from atstar.follow import make_planner
    from atstar.stats import heading_changes_deg

    cfg = sim.SimConfig()
    out = {}
    for label, name in GEOMETRY_PLANNERS.items():
        for mode in GEOMETRY_MODES:
            dg = [heading_changes_deg(sim.simulate(scene, make_planner(name, replace(cfg.follower, path_mode=mode)),
                                                   seed=SEED, config=cfg).log["desired_heading"])
                  for scene in sorted(sim.SCENARIOS)]
            out[label, mode] = np.concatenate(dg)
    return out


def geometry_numbers(data: dict[tuple[str, str], np.ndarray]) -> dict[str, Any]:
    """dgamma_hist: per planner and mode the cycles, the mean |Δγ| (its legend), the share in the
    10-20° band (quantised switches) and the changes over 30°."""
    import atstar.sim as sim

    return {"scenes": sorted(sim.SCENARIOS), "seed": SEED,
            "curves": {f"{label} {mode}": {"cycles": len(dg), "mean_deg": _r(dg.mean()),
                                           "band_10_20_pct": _r(np.mean((dg >= 10) & (dg < 20)) * 100, 2),
                                           "over_30": int((dg > 30).sum())}
                       for (label, mode), dg in data.items()}}


def _pyplot() -> Any:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def draw_geometry(path: str, data: dict[tuple[str, str], np.ndarray]) -> None:
    import atstar.sim as sim

    plt = _pyplot()
    fig, axes = plt.subplots(1, len(GEOMETRY_PLANNERS), figsize=(4.6 * len(GEOMETRY_PLANNERS), 3.6), sharey=True)
    bins = np.arange(0, 62, 2.0)
    for ax, label in zip(axes, GEOMETRY_PLANNERS):
        for mode, colour in zip(GEOMETRY_MODES, ("#d62728", "#1f77b4")):
            dg = data[label, mode]
            ax.hist(np.clip(dg, 0, 60), bins=bins, histtype="step", lw=1.6, color=colour,
                    label=f"{mode} (mean {dg.mean():.2f}°, {int((dg > 30).sum())} over 30°)")
        ax.set_yscale("log")
        ax.set_title(label)
        ax.set_xlabel("|Δγ| per cycle (°; > 60 in the last bin)")
        ax.legend(fontsize=8)
    axes[0].set_ylabel("cycles")
    fig.suptitle(f"per-cycle heading change on the {len(sim.SCENARIOS)} built-in scenes, seed {SEED}: "
                 "grid paths vs string pulling", fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


# ---------------------------------------------------------------------------
# Sensors: scan_legs
# ---------------------------------------------------------------------------

#: The simulated panel's scene: the person walking, a standing person and a walking pedestrian
#: (both discs that are people) and a wall; the gait seeded as a run's ([seed, 20]), 0.8 s walked.
LEGS_SCENE = {"name": "legs", "duration": 5.0, "robot": {"x": 0.0, "y": 0.0, "theta": 0.0},
              "person": {"kind": "line", "x": 2.6, "y": -1.2, "velocity": [0.2, 1.2]},
              "obstacles": [{"type": "disc", "r": 0.3, "x": 3.6, "y": 1.1, "person": True},
                            {"type": "disc", "r": 0.3, "x": 4.4, "y": -1.6, "vx": -0.3, "vy": 1.1},
                            {"type": "box", "x": 5.6, "y": 0.0, "width": 0.3, "height": 4.0}]}


@cache
def scans() -> dict[str, Any]:
    """The simulated scan of LEGS_SCENE (a 0.5° laser at the origin) and, where the recording is at hand
    (``$ATSTAR_REALSCANS``, else ../shared/realscans), the real one."""
    import atstar.sim as sim

    world = sim.build_world(LEGS_SCENE)
    world.gait.reset(np.random.default_rng([1, 20]), world)
    for _ in range(8):
        world.step(0.1)
    laser = sim.Laser(resolution_deg=0.5)
    out: dict[str, Any] = {"world": world, "laser": laser,
                           "ranges": laser.scan(world, (0.0, 0.0, 0.0), np.random.default_rng(0)), "real": None}
    path = REALSCANS / REAL_BAG
    if path.is_file():
        from rosbags.highlevel import AnyReader
        from rosbags.typesys import Stores, get_typestore

        with AnyReader([path], default_typestore=get_typestore(Stores.ROS1_NOETIC)) as reader:
            msgs = [reader.deserialize(raw, c.msgtype) for c, _, raw in reader.messages()]
        out["real"] = msgs[REAL_SCAN]
    return out


def _chair_in_laser_frame() -> np.ndarray:
    c, s = math.cos(RIGHT_LASER[2]), math.sin(RIGHT_LASER[2])
    rel = CHAIR - np.asarray(RIGHT_LASER[:2])
    return np.stack([c * rel[:, 0] + s * rel[:, 1], -s * rel[:, 0] + c * rel[:, 1]], axis=1)


def real_returns(m: Any) -> dict[str, Any]:
    """A real scan's returns as points (laser frame), and the beams whose return lies inside the chair's
    footprint, in runs of consecutive beams on one surface."""
    from matplotlib.path import Path as Polygon

    r = np.asarray(m.ranges, dtype=float)
    a = m.angle_min + m.angle_increment * np.arange(len(r))
    ok = np.isfinite(r) & (r >= m.range_min) & (r <= m.range_max)
    xy = np.stack([r * np.cos(a), r * np.sin(a)], axis=1)
    inside = np.nonzero(ok & Polygon(_chair_in_laser_frame()).contains_points(np.where(ok[:, None], xy, 0.0)))[0]
    # a run: consecutive beams whose ranges differ by at most 0.1 m (one surface)
    cut = np.nonzero((np.diff(inside) != 1) | (np.abs(np.diff(r[inside])) > 0.1))[0] + 1
    groups = np.split(inside, cut) if len(inside) else []
    return {"r": r, "xy": xy, "ok": ok,
            "inside": [{"beams": [int(g[0]), int(g[-1])], "min_range_m": _r(r[g].min(), 2)} for g in groups]}


def scan_numbers(data: dict[str, Any]) -> dict[str, Any]:
    """scan_legs: the simulated laser's resolution and noise, the leg radius and the walking speeds
    written on the left; on the right the real scan's beams, frame and resolution and the runs of beams
    inside the chair's footprint (the chair's frame: the first run, annotated)."""
    world, laser = data["world"], data["laser"]
    radii = sorted({_r(c[2], 3) for c in world.laser_circles()})
    out: dict[str, Any] = {"simulated": {"resolution_deg": _r(laser.resolution_deg, 3), "noise_m": _r(laser.noise, 3),
                                         "leg_radius_m": radii, "speeds_m_s": [_r(v, 1) for v in world.gait.speed],
                                         "returns": int(np.isfinite(data["ranges"]).sum())}}
    m = data["real"]
    if m is not None:
        rr = real_returns(m)
        out["real"] = {"bag": REAL_BAG, "scan": REAL_SCAN, "beams": len(rr["r"]), "frame": m.header.frame_id,
                       "resolution_deg": _r(math.degrees(m.angle_increment), 2), "inside_footprint": rr["inside"]}
    return out


def _draw_simulated(ax: Any, data: dict[str, Any]) -> None:
    plt = _pyplot()
    world, laser, r = data["world"], data["laser"], data["ranges"]
    a = laser.angles
    ok = np.isfinite(r)
    xy, _ = world.disc_states(world.t)
    for x, y in [(world.person.x, world.person.y)] + [(x, y) for x, y in xy]:
        ax.add_patch(plt.Circle((x, y), 0.3, fill=False, ls="--", color="0.6", lw=1))
    for k, c in enumerate(world.laser_circles()):
        ax.add_patch(plt.Circle(c[:2], c[2], color="tab:orange", alpha=0.5, lw=0,
                                label=f"legs (radius {c[2]:.2f} m)" if k == 0 else None))
    ax.plot(r[ok] * np.cos(a[ok]), r[ok] * np.sin(a[ok]), ".", ms=3, color="tab:blue", label="laser returns")
    ax.plot([0], [0], marker=(3, 0, -90), ms=12, color="k", ls="none",
            label=f"laser ({laser.resolution_deg:g}°, σ {laser.noise * 100:g} cm)")
    speeds = world.gait.speed
    ax.annotate(f"walking {speeds[0]:.1f} m/s", (world.person.x + 0.35, world.person.y - 0.1), fontsize=8)
    ax.annotate("standing: legs together", (3.95, 1.05), fontsize=8)
    walker = world.discs[1].center(world.t)
    ax.annotate(f"walking {speeds[2]:.1f} m/s", (walker[0] - 0.4, walker[1] - 0.5), fontsize=8)
    ax.plot([], [], ls="--", color="0.6", label="bodies (contacts, camera)")
    ax.set_xlim(1.5, 6.0)
    ax.set_ylim(-2.3, 2.0)
    ax.set_title("simulated: people as two legs for the laser")
    ax.legend(loc="lower left", fontsize=7)


def _draw_real(ax: Any, m: Any) -> None:
    plt = _pyplot()
    if m is None:
        ax.text(0.5, 0.5, f"{REALSCANS / REAL_BAG} not found", ha="center", transform=ax.transAxes)
        return
    rr = real_returns(m)
    xy, ok = rr["xy"], rr["ok"]
    ax.plot(xy[ok, 0], xy[ok, 1], ".", ms=3, color="tab:blue", label="returns")
    ax.add_patch(plt.Polygon(_chair_in_laser_frame(), fill=False, ls="--", color="tab:green", lw=1.2,
                             label="footprint: returns inside are the chair, dropped"))
    ax.plot([0], [0], marker=(3, 0, -90), ms=12, color="k", ls="none",
            label=f"Hokuyo ({math.degrees(m.angle_increment):.2f}°), the chair's right laser")
    ax.annotate("legs", (1.55, -0.15), fontsize=8)
    arrow = {"arrowstyle": "->", "color": "0.3", "lw": 0.8}
    frame = rr["inside"][0]
    b0, b1 = frame["beams"]
    ax.annotate(f"the chair's frame\n({frame['min_range_m']:.2f} m, beams {b0}-{b1})", xy=tuple(xy[b0] * 1.05),
                xytext=(-1.45, -1.15), fontsize=8, arrowprops=arrow)
    other = rr["inside"][-1]
    ax.annotate("the other laser", xy=tuple(xy[other["beams"][0]]), xytext=(-1.2, 0.75), fontsize=8,
                arrowprops=arrow)
    ax.set_xlim(-1.5, 2.5)
    ax.set_ylim(-2.3, 2.0)
    ax.set_title(f"real: {REAL_BAG}, scan {REAL_SCAN} ({len(rr['r'])} beams, frame {m.header.frame_id})")
    ax.legend(loc="lower left", fontsize=7)


def draw_scans(path: str, data: dict[str, Any]) -> None:
    plt = _pyplot()
    fig, axes = plt.subplots(1, 2, figsize=(12, 5.2))
    _draw_simulated(axes[0], data)
    _draw_real(axes[1], data["real"])
    for ax in axes:
        ax.set_aspect("equal")
        ax.grid(alpha=0.3)
        ax.set_xlabel("x (m, forward)")
    axes[0].set_ylabel("y (m, left)")
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


# ---------------------------------------------------------------------------
# Maps: plan_office
# ---------------------------------------------------------------------------


def draw_plan(path: str, _: Any) -> None:
    """What the README's ``atstar plan`` command draws, run through the command line itself."""
    from atstar import data
    from atstar.cli import main

    with contextlib.redirect_stdout(io.StringIO()):
        code = main(["plan", data.path("office.yaml"), *PLAN_ARGS, "--out", path])
    if code != 0:
        raise RuntimeError(f"atstar plan exited with {code}")


# ---------------------------------------------------------------------------
# The figures
# ---------------------------------------------------------------------------


@dataclass(frozen=True)
class Figure:
    """One picture: what it is drawn from (``inputs``, computed once and shared), the numbers it shows
    (``numbers(inputs)``; None: it shows none) and how it is drawn (``draw(path, inputs)``)."""

    name: str
    about: str
    inputs: Callable[[], Any]
    numbers: Callable[[Any], dict[str, Any]] | None
    draw: Callable[[str, Any], None]


FIGURES = {f.name: f for f in (
    Figure("trajectories_static.png", "atstar demo, static scene, seed 0: robot paths", demo, trajectories_numbers,
           draw_trajectories),
    Figure("headings_static.png", "atstar demo, static scene, seed 0: headings and |Δγ|", demo, headings_numbers,
           draw_headings),
    Figure("window_replan.png", "atstar demo, seed 0: the window at the first AT* re-plan", demo, window_numbers,
           draw_window),
    Figure("plan_office.png", "the README's atstar plan on the shipped office map", lambda: None, None, draw_plan),
    Figure("box_max_heading.png", f"{SWEEP_SCENES} standing-person scenes x every planner: max |Δγ| per run",
           sweep_rows, box_numbers, _sweep_picture("box_max_heading.png")),
    Figure("cdf_dgamma.png", f"{SWEEP_SCENES} standing-person scenes x every planner: CDF of |Δγ|", sweep_rows,
           cdf_numbers, _sweep_picture("cdf_dgamma.png")),
    Figure("dgamma_hist.png", "AT* and A* on every built-in scene in both path modes: |Δγ| histograms",
           geometry_runs, geometry_numbers, draw_geometry),
    Figure("scan_legs.png", "a simulated scan of legs beside a real Hokuyo scan", scans, scan_numbers, draw_scans),
)}
#: The figures that show no number (axes aside): no sidecar.
NUMBER_FREE = tuple(name for name, f in FIGURES.items() if f.numbers is None)


def sidecar(name: str) -> str:
    """The sidecar file of a figure: NAME.json beside NAME.png."""
    return os.path.splitext(name)[0] + ".json"


def numbers(name: str) -> dict[str, Any]:
    """The numbers figure ``name`` shows, computed now (what its sidecar must hold), as JSON has them."""
    fig = FIGURES[name]
    if fig.numbers is None:
        raise ValueError(f"{name} shows no numbers")
    return json.loads(json.dumps(fig.numbers(fig.inputs())))


def make(name: str, out: str) -> None:
    """Draw figure ``name`` into the folder ``out``, with its sidecar."""
    fig = FIGURES[name]
    inputs = fig.inputs()
    if fig.numbers is not None:
        side = {"figure": name, "drawn_by": "tools/figures.py", "from": fig.about, "numbers": numbers(name)}
        with open(os.path.join(out, sidecar(name)), "w") as fh:
            json.dump(side, fh, indent=1, ensure_ascii=False)
            fh.write("\n")
    fig.draw(os.path.join(out, name), inputs)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0], epilog=__doc__.split("\n\n", 2)[2],
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("out", nargs="?", default=str(REPO / "docs" / "figures"),
                    help="folder to write the figures and sidecars to (default: docs/figures)")
    ap.add_argument("--only", default=None, metavar="NAME,NAME", help="only these figures (file names)")
    ap.add_argument("--list", action="store_true", help="list the figures and what each is drawn from")
    args = ap.parse_args(argv)
    if args.list:
        for name, fig in FIGURES.items():
            print(f"{name:<24}{'number-free' if fig.numbers is None else sidecar(name):<26}{fig.about}")
        return 0
    names = list(FIGURES) if args.only is None else [n.strip() for n in args.only.split(",") if n.strip()]
    unknown = [n for n in names if n not in FIGURES]
    if unknown:
        ap.error(f"--only: unknown figures {unknown}; see --list")
    os.makedirs(args.out, exist_ok=True)
    start = time.perf_counter()
    for i, name in enumerate(names, 1):
        t0 = time.perf_counter()
        make(name, args.out)
        size = os.path.getsize(os.path.join(args.out, name)) / 1024
        side = "" if FIGURES[name].numbers is None else f" + {sidecar(name)}"
        print(f"[{i}/{len(names)}] {name}{side}: {size:.0f} KB, {time.perf_counter() - t0:.1f} s "
              f"({FIGURES[name].about})", flush=True)
    print(f"wrote {len(names)} figures to {args.out} in {time.perf_counter() - start:.1f} s")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
