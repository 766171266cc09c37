"""``atstar demo``, ``atstar run`` and ``atstar compare``: simulated following runs."""

from __future__ import annotations

import argparse
import json
import os
from collections.abc import Sequence
from typing import Any

import numpy as np

from .._files import open_replacing, safe_file_name
from ._common import Progress, metrics_table, writable_dir

#: What demo runs: the recommended AT* and plain A* (string-pulled headings), the paper's literal pair,
#: and VFH (run, compare and sweep offer every planner of sim.PLANNERS).
DEMO_PLANNERS = ("atstar", "astar", "atstar_paper", "astar_paper", "vfh")
#: File extensions that make --scenario a file name rather than a built-in name.
SCENARIO_FILES = (".yaml", ".yml", ".json")


def scenario_spec(text: str) -> dict[str, Any]:
    """--scenario: a built-in name or a YAML / JSON file (which must exist)."""
    from ..sim import load_scenario, scenario

    if os.path.isfile(text):
        return load_scenario(text)
    if text.lower().endswith(SCENARIO_FILES) or os.sep in text or (os.altsep and os.altsep in text):
        raise FileNotFoundError(f"--scenario: the file {text!r} does not exist")
    try:
        return scenario(text)
    except ValueError as exc:
        raise ValueError(f"--scenario: {exc}") from None


def run_file(out: str, kind: str, run: Any, ext: str) -> str:
    """``out/KIND_SCENARIO_PLANNER.EXT`` with the scene id made a safe file name (``biwi_hotel:5`` ->
    ``biwi_hotel_5``); the id itself stays as it is in tables and JSON."""
    return os.path.join(out, safe_file_name(f"{kind}{'_' if kind else ''}{run.scenario}_{run.planner}{ext}"))


def _write_run_logs(out: str, run: Any) -> None:
    run.save_npz(run_file(out, "log", run, ".npz"))
    run.save_csv(run_file(out, "log", run, ".csv"))


def _steps(spec: dict[str, Any], dt: float) -> int:
    return int(round(float(spec.get("duration", 30.0)) / dt))


#: The demo's two scenes: the paper's static target (Fig. 15) and its walking target (Fig. 20).
DEMO_SCENARIOS = ("static", "moving")


def demo_runs(seed: int = 0, *, config: Any = None, scenarios: Sequence[str] = DEMO_SCENARIOS,
              gif: bool = False, progress: Any = None) -> dict[str, list[Any]]:
    """What ``atstar demo`` simulates: each scene of ``scenarios`` with every planner of `DEMO_PLANNERS`,
    seed ``seed``, ``config`` (default ``SimConfig()``) -> {scene: [RunResult per planner]}. With ``gif``
    the moving AT* run keeps a window every second cycle (for its animation); ``progress(cycles)`` is
    called once a cycle as the runs go."""
    from ..sim import SimConfig, simulate

    cfg = config if config is not None else SimConfig()
    out: dict[str, list[Any]] = {}
    for scen in scenarios:
        out[scen] = [simulate(scen, planner, seed=seed, config=cfg,
                              snapshot_every=2 if (planner == "atstar" and scen == "moving" and gif) else 0,
                              progress=progress)
                     for planner in DEMO_PLANNERS]
    return out


def demo_titles(scen: str) -> tuple[str, str]:
    """The titles of the demo's trajectory and heading pictures of scene ``scen``."""
    return (f"{scen}: robot paths (paper Fig. {'18' if scen == 'static' else '23'})",
            f"{scen}: desired heading and |Δγ| per cycle (paper Fig. 19)")


def demo_window(runs_by_scenario: dict[str, list[Any]]) -> tuple[str, str, dict[str, Any], str] | None:
    """The window ``window_replan.png`` shows: the first AT* re-plan (recommended AT* first, then the
    paper's), else its first thinning, else a window in the middle of those runs -> (scene, planner,
    snapshot, title), or None without a window kept."""
    candidates = [(scen, run) for name in ("atstar", "atstar_paper") for scen, runs in runs_by_scenario.items()
                  for run in runs if run.planner == name]
    snaps = [(scen, run.planner, s) for scen, run in candidates for s in run.snapshots]
    pick = (next((x for x in snaps if x[2]["plan"].branch == "connection"), None)
            or next((x for x in snaps if x[2]["plan"].skeleton is not None), None)
            or (snaps[len(snaps) // 2] if snaps else None))
    if pick is None:
        return None
    scen, name, snap = pick
    what = "AT* re-plan (paper Figs. 12 / 17)" if snap["plan"].branch == "connection" else f"{snap['plan'].branch}"
    return scen, name, snap, f"{scen} / {name}, t = {snap['t']:.1f} s: {what}"


def _demo(args: argparse.Namespace) -> int:
    """The paper's two experiments, static and moving, with AT*, A* (recommended and paper-literal) and VFH."""
    from .. import plot
    from ..sim import SimConfig, scenario

    writable_dir(args.out)
    cfg = SimConfig()
    total = sum(_steps(scenario(s), cfg.dt) for s in DEMO_SCENARIOS) * len(DEMO_PLANNERS)
    bar = Progress(total, "simulating", quiet=args.json, unit="cycles")
    runs_by_scenario = demo_runs(args.seed, config=cfg, gif=args.gif, progress=bar.callback())
    results = {scen: {run.planner: run.metrics for run in runs} for scen, runs in runs_by_scenario.items()}
    rows = [(scen, run.planner, run.metrics) for scen, runs in runs_by_scenario.items() for run in runs]
    gif_run = runs_by_scenario["moving"][0]
    gif_frames = plot.animation_frames(gif_run, every=4) if args.gif else 0
    drawing = Progress(len(DEMO_SCENARIOS) * 2 + 1 + gif_frames, "drawing", quiet=args.json,
                       unit="pictures and frames")
    for scen, runs in runs_by_scenario.items():
        for run in runs:
            _write_run_logs(args.out, run)
        paths_title, headings_title = demo_titles(scen)
        plot.save_trajectories(os.path.join(args.out, f"trajectories_{scen}.png"), runs, title=paths_title)
        drawing.advance()
        plot.save_headings(os.path.join(args.out, f"headings_{scen}.png"), runs, config=cfg.follower,
                           title=headings_title)
        drawing.advance()
    window = demo_window(runs_by_scenario)
    if window is not None:
        plot.save_window(os.path.join(args.out, "window_replan.png"), window[2], title=window[3])
    drawing.advance()
    if args.gif:
        plot.save_animation(os.path.join(args.out, "atstar_moving.gif"), gif_run, every=4,
                            progress=drawing.callback())
    with open_replacing(os.path.join(args.out, "metrics.json")) as fh:
        json.dump({"seed": args.seed, "metrics": results}, fh, indent=2)
    if args.json:
        print(json.dumps({"seed": args.seed, "metrics": results}, indent=2))
        return 0
    print(metrics_table(rows))
    print(f"\nwrote trajectories_*.png, headings_*.png, window_replan.png, "
          f"{'atstar_moving.gif, ' if args.gif else ''}metrics.json and logs to {args.out}/")
    return 0


def _run_spec(args: argparse.Namespace) -> dict[str, Any]:
    """--scenario NAME|FILE, or --pedestrians FILE --follow ID."""
    from ..sim.pedestrians import pedestrian_scenario

    if args.pedestrians:
        if args.scenario:
            raise ValueError("--scenario and --pedestrians: give one of them")
        if args.follow is None:
            raise ValueError("--pedestrians: say which pedestrian to follow with --follow ID")
        return pedestrian_scenario(args.pedestrians, args.follow)
    if not args.scenario:
        raise ValueError("--scenario: required (a built-in name or a scenario file), or --pedestrians FILE --follow ID")
    return scenario_spec(args.scenario)


def _run(args: argparse.Namespace) -> int:
    """One scenario with one planner."""
    from ..sim import SimConfig, simulate
    from ..sim.scenarios import scenario_config

    spec = _run_spec(args)
    writable_dir(args.out)
    cfg = SimConfig()
    bar = Progress(_steps(spec, cfg.dt), f"{spec['name']}/{args.planner}", quiet=args.json, unit="cycles")
    if args.bag:
        from ..ros.bag import require_rosbags

        require_rosbags()
        _new_bag_folder(args.bag)
    link = None
    if args.as_messages:  # the in-process twin of a run over ROS 2
        from ..ros.simio import MessageLink

        link = MessageLink
    run = simulate(spec, args.planner, seed=args.seed, config=cfg, snapshot_every=2 if args.gif else 0,
                   progress=bar.callback(), record_inputs=bool(args.bag), link=link)
    result = write_run_outputs(args.out, run, scenario_config(spec, cfg), gif=args.gif, quiet=args.json)
    if args.bag:
        from ..ros.bag import write_run_bag

        write_run_bag(args.bag, run.inputs, cfg.dt, zip(run.log["v"].tolist(), run.log["omega"].tolist()))
    if args.json:
        print(json.dumps(result, indent=2))
    else:
        print(metrics_table([(run.scenario, run.planner, run.metrics)]))
        print(f"\nwrote the trajectory, headings, log and metrics to {args.out}/"
              + (f"; the sensors as a ROS 2 bag to {args.bag}/" if args.bag else ""))
    return 0


def _new_bag_folder(path: str) -> None:
    """--bag: a folder that does not exist yet, in one that does (checked before the run)."""
    if os.path.exists(path):
        raise FileExistsError(f"--bag: {path} exists already; remove it or give a new folder")
    parent = os.path.dirname(os.path.abspath(path))
    if not os.path.isdir(parent):
        raise FileNotFoundError(f"--bag: the folder {parent} does not exist")


def write_run_outputs(out: str, run: Any, cfg: Any, *, gif: bool = False, quiet: bool = False) -> dict[str, Any]:
    """What ``atstar run`` writes for a run into ``out``: logs, trajectory and headings plots, the GIF
    (``gif``), and ``metrics_SCENARIO_PLANNER.json`` (file names through [`run_file()`][run_file]); returns
    what that file holds. ``cfg``: the run's SimConfig with its scenario applied (the thresholds the
    run's planner had are drawn)."""
    from .. import plot

    frames = plot.animation_frames(run, every=4) if gif else 0
    drawing = Progress(2 + frames, "drawing", quiet=quiet, unit="pictures and frames")
    _write_run_logs(out, run)
    plot.save_trajectories(run_file(out, "trajectory", run, ".png"), [run], title=f"{run.scenario} / {run.planner}")
    drawing.advance()
    plot.save_headings(run_file(out, "headings", run, ".png"), [run], config=cfg.follower,
                       title=f"{run.scenario} / {run.planner}")
    drawing.advance()
    if gif:
        plot.save_animation(run_file(out, "", run, ".gif"), run, every=4, progress=drawing.callback())
    result = {"scenario": run.scenario, "planner": run.planner, "seed": run.seed, "end": run.end_reason,
              "metrics": run.metrics}
    with open_replacing(run_file(out, "metrics", run, ".json")) as fh:
        json.dump(result, fh, indent=2)
    return result


def planner_list(text: str, option: str) -> list[str]:
    """A comma list of planner names from sim.PLANNERS."""
    from ..sim import PLANNERS

    planners = [p.strip() for p in text.split(",") if p.strip()]
    bad = [p for p in planners if p not in PLANNERS]
    if bad or not planners:
        raise ValueError(f"{option}: expected a comma list of {', '.join(PLANNERS)}; got {text!r}")
    return planners


def _compare(args: argparse.Namespace) -> int:
    """Planners side by side on one scenario, averaged over seeds 0..N-1."""
    from ..sim import METRIC_KEYS, SimConfig, simulate

    planners = planner_list(args.planners, "--planners")
    if args.seeds < 1:
        raise ValueError(f"--seeds: expected a count >= 1, got {args.seeds}")
    spec = scenario_spec(args.scenario)
    cfg = SimConfig()
    bar = Progress(_steps(spec, cfg.dt) * args.seeds * len(planners), f"{spec['name']}", quiet=args.json,
                   unit="cycles")
    out: dict[str, Any] = {}
    rows = []
    for planner in planners:
        per_seed = [simulate(spec, planner, seed=s, config=cfg, progress=bar.callback()).metrics
                    for s in range(args.seeds)]
        mean: dict[str, Any] = {}
        for key in METRIC_KEYS:
            values = [m[key] for m in per_seed if m[key] is not None]
            mean[key] = None if not values else round(float(np.mean(values)), 4)
        out[planner] = {"mean": mean, "per_seed": per_seed}
        rows.append((spec["name"], planner, mean))
    if args.json:
        print(json.dumps(out, indent=2))
    else:
        print(f"mean over seeds 0..{args.seeds - 1}:")
        print(metrics_table(rows))
    return 0


def register(sub: Any) -> None:
    """Add demo, run and compare to the subcommands ``sub``."""
    from ..sim import PLANNERS

    demo = sub.add_parser(
        "demo",
        help="the paper's experiments: static and moving target, AT* vs A* (recommended and paper's) vs VFH "
        "(the main command)",
        description="Simulate the paper's two experiments (static target behind an obstacle, Fig. 15; a target "
        "walking past an obstacle, Fig. 20) with AT* and plain A* re-planning (string-pulled headings and the "
        "paper's grid paths) and VFH; print a comparison table "
        "and write trajectory plots (Figs. 18, 23), heading curves (Fig. 19), a rolling-window snapshot at an "
        "AT* re-plan (Figs. 12, 17), an animated GIF of the AT* run, metrics.json and per-cycle logs.",
    )
    demo.add_argument("--out", default="atstar-out", help="output folder (default: ./atstar-out)")
    demo.add_argument("--seed", type=int, default=0, help="seed of sensor noise (default: 0)")
    demo.add_argument("--no-gif", dest="gif", action="store_false", help="skip the animated GIF")
    demo.add_argument("--json", action="store_true", help="print the metrics as JSON instead of a table")
    demo.set_defaults(func=_demo)

    run = sub.add_parser(
        "run",
        help="simulate one scenario with one planner",
        description="Simulate one scenario (a built-in name, see 'atstar scenario list'; a YAML / JSON scenario "
        "file, see 'atstar scenario show'; or a real pedestrian with --pedestrians FILE --follow ID) with one "
        "planner, and write its plots, log (.npz, .csv) and metrics.",
    )
    run.add_argument("--scenario", default=None, help="built-in scenario name or a scenario file")
    run.add_argument("--pedestrians", default=None, metavar="FILE",
                     help="follow a real pedestrian of an ETH/UCY track file (frame ped_id x y) instead")
    run.add_argument("--follow", type=int, default=None, metavar="ID", help="with --pedestrians: whom to follow")
    run.add_argument("--planner", choices=PLANNERS, default="atstar")
    run.add_argument("--seed", type=int, default=0, help="seed of sensor noise and person motion")
    run.add_argument("--out", default="atstar-out", help="output folder (default: ./atstar-out)")
    run.add_argument("--gif", action="store_true", help="also write an animated GIF")
    run.add_argument("--json", action="store_true", help="print the metrics as JSON")
    run.add_argument("--as-messages", action="store_true",
                     help="send the sensors to the follower as the ROS 2 messages 'atstar ros2 sim' publishes, read "
                     "back as 'atstar ros2 follow' reads them (float32 ranges, quaternions, odometry poses): the "
                     "in-process twin of a run over ROS 2")
    run.add_argument("--bag", metavar="DIR",
                     help="also write the sensors as a ROS 2 bag (mcap) in the new folder DIR (/scan, /imu, /odom, "
                     "/person, /person_bearing), to try 'atstar replay' on (needs atstar[ros])")
    run.set_defaults(func=_run)

    compare = sub.add_parser(
        "compare",
        help="planners side by side on one scenario over several seeds",
        description="Simulate one scenario with several planners over seeds 0..N-1 and print a metrics table "
        "per planner (the mean over seeds); with --json, {planner: {mean, per_seed}} on stdout.",
    )
    compare.add_argument("--scenario", required=True, help="built-in scenario name or a scenario file")
    compare.add_argument("--planners", default=",".join(DEMO_PLANNERS),
                         help=f"comma list of {', '.join(PLANNERS)} (default: {','.join(DEMO_PLANNERS)})")
    compare.add_argument("--seeds", type=int, default=5, help="number of seeds, 0..N-1 (default: 5)")
    compare.add_argument("--json", action="store_true", help="print JSON instead of a table")
    compare.set_defaults(func=_compare)
