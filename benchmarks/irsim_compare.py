"""The circle crossing (invisible setting) closed-loop in IR-SIM against atstar's own simulator, through
the same `atstar.follow.Follower` (issue 33 §3).

IR-SIM (``pip install 'atstar[socialforce]'``, ir-sim >= 2.12) owns the world and the robot there:

- **the world**: every human (the followed one too) is an IR-SIM circle obstacle of 0.3 m, placed each
  step on the scene's precomputed ORCA track (the invisible setting: nobody reacts to the robot, so
  the tracks are the same in both simulators);
- **the laser**: IR-SIM's ``lidar2d`` with atstar's default laser's figures (180°, 361 beams, 8 m,
  Gaussian range noise σ 0.01 m, IR-SIM's own random stream seeded by the run's seed); a beam without
  a return is +inf for the follower;
- **the kinematics**: IR-SIM's differential drive (an Euler step of the command, its own velocity
  and acceleration limits set to the follower's v_max, omega_max, emergency_decel and alpha_max);
- **the contacts**: IR-SIM's own collision flag (shapely geometry at each 0.1 s step, the robot's disc
  of robot_radius against the bodies), with ``collision_mode: unobstructed`` (nothing stops).

What atstar gives the follower in IR-SIM, as its own simulator's ``detector: ideal`` does: the
compass (IR-SIM's yaw), the odometry (IR-SIM's pose change, without noise) and the oracle camera
(`atstar.sim.sensors.Camera`, field of view and noise as atstar's, occluded by the humans' bodies).
atstar's simulator runs the same scenes and seeds with ``people: {model: disc}`` and
``detector: ideal`` (the laser sees bodies as IR-SIM's does), and counts contacts by its swept check.

    python benchmarks/irsim_compare.py --scenes 20 --humans 5 --planners atstar

Circle crossing indices 200-399 and 1000-1999 are held out (refused).
"""

from __future__ import annotations

import argparse
import contextlib
import io
import math
import os
import sys
import tempfile
import time
from typing import Any, Callable

import numpy as np

from atstar.follow import Follower, Scan
from atstar.frames import wrap
from atstar.sim import simulate
from atstar.sim.crowds import EVALUATION_INDICES, HUMAN_RADIUS, circle_crossing_scenario
from atstar.sim.detector import Detection
from atstar.sim.runner import SUCCESS_MARGIN, SWING_OMEGA, _swings, detector_inputs
from atstar.sim.scenarios import scenario_config
from atstar.sim.world import Disc, Person, World, track_position
from atstar.stats import heading_change_stats

#: The comparison's atstar variant: people as bodies for the laser, the oracle camera.
IDEAL_DISC = {"detector": "ideal", "people": {"model": "disc"}}


def _world_yaml(spec: dict[str, Any], cfg: Any, humans: int, path: str) -> None:
    f, laser = cfg.follower, cfg.lasers[0]
    r = spec["robot"]
    beams = int(round(laser.fov_deg / laser.resolution_deg)) + 1
    states = ", ".join("[0.0, 0.0, 0.0]" for _ in range(humans))
    text = f"""world:
  height: 40
  width: 40
  offset: [-20, -20]
  step_time: {cfg.dt}
  sample_time: {cfg.dt}
  collision_mode: 'unobstructed'
robot:
  - kinematics: {{name: 'diff'}}
    shape: {{name: 'circle', radius: {f.robot_radius}}}
    state: [{float(r['x'])}, {float(r['y'])}, {float(r['theta'])}]
    goal: [100.0, 100.0, 0.0]
    vel_min: [{-f.v_max}, {-f.omega_max}]
    vel_max: [{f.v_max}, {f.omega_max}]
    acce: [{f.emergency_decel}, {f.alpha_max}]
    sensors:
      - name: 'lidar2d'
        range_min: 0.0
        range_max: {laser.max_range}
        angle_range: {math.radians(laser.fov_deg)}
        number: {beams}
        noise: {bool(laser.noise > 0)}
        std: {laser.noise}
obstacle:
  - number: {humans}
    distribution: {{name: 'manual'}}
    kinematics: {{name: 'omni'}}
    shape: {{name: 'circle', radius: {HUMAN_RADIUS}}}
    state: [{states}]
"""
    with open(path, "w", encoding="utf-8") as fh:
        fh.write(text)


def _irsim() -> Any:
    """The irsim package, imported without its prints (it tries each plotting backend in turn)."""
    with contextlib.redirect_stdout(io.StringIO()):
        import irsim
    return irsim


def irsim_scene(spec: dict[str, Any], seed: int) -> tuple[Any, Any, Callable[[float], list[tuple[float, float]]]]:
    """IR-SIM's world of a circle crossing scene: the environment, the SimConfig (atstar's, with
    `IDEAL_DISC`) and ``place(t)``, which puts every human (the followed one first) where their
    track is at ``t`` and returns their positions."""
    irsim = _irsim()
    cfg = scenario_config({**spec, **IDEAL_DISC})
    tracks = [np.asarray(spec["person"]["track"], dtype=float)] + \
        [np.asarray(o["track"], dtype=float) for o in spec["obstacles"]]
    with tempfile.TemporaryDirectory() as tmp:
        path = os.path.join(tmp, "world.yaml")
        _world_yaml(spec, cfg, len(tracks), path)
        env = irsim.make(path, headless=True, seed=seed, log_level="ERROR")

    def place(t: float) -> list[tuple[float, float]]:
        xy = [track_position(tr, t) for tr in tracks]
        for body, (x, y) in zip(env.obstacle_list, xy):
            body.set_state([x, y, 0.0])
        return xy

    return env, cfg, place


def irsim_scan(env: Any, max_range: float) -> Scan:
    """IR-SIM's lidar scan now as the follower takes it (a beam without a return: +inf)."""
    data = env.get_lidar_scan()
    ranges = np.where(np.asarray(data["valid"], dtype=bool), np.asarray(data["ranges"], dtype=float), np.inf)
    return Scan.checked(np.ascontiguousarray(ranges), float(data["angle_min"]), float(data["angle_increment"]), 0.0,
                        float(max_range))


def run_irsim(spec: dict[str, Any], planner: str, seed: int) -> dict[str, Any]:
    """One scene closed-loop in IR-SIM (see the module's text): the metrics atstar's simulator gives."""
    env, cfg, place = irsim_scene(spec, seed)
    robot = env.robot
    f = cfg.follower
    dt = cfg.dt
    steps = int(round(float(spec["duration"]) / dt))
    xy = place(0.0)
    env.step([0.0, 0.0])  # the bodies in place and a first scan of them (the robot stands: v = 0)
    follower = Follower(planner, f)
    rng = np.random.default_rng([seed, 1])
    camera = cfg.camera
    laser = cfg.lasers[0]
    motion: list[tuple[float, float, float]] = []
    odometry = None
    rows = []
    contact_steps = clipped = 0
    wall = time.perf_counter()
    for k in range(steps):
        t = k * dt
        x, y, theta = (float(v) for v in robot.state[:3, 0])
        scan = irsim_scan(env, laser.max_range)
        # the oracle camera on a mirror of IR-SIM's world (the other humans occlude the person)
        mirror = World(discs=[Disc(px, py, HUMAN_RADIUS) for px, py in xy[1:]],
                       person=Person("static", xy[0][0], xy[0][1], HUMAN_RADIUS))
        seen = camera.observe(mirror, (x, y, theta), rng)
        detections = [] if seen is None else [Detection(seen[0], seen[1] if cfg.camera_range else None, 1.0, 0.0)]
        target, bearing = detector_inputs(detections, motion, dt)
        cmd = follower.step(scan, theta, target, bearing=bearing, odometry=odometry, dt=dt, detections=[])
        v_cmd, w_cmd = float(cmd.v), float(cmd.omega)
        person = xy[0]  # where the person is at t, with the robot (the row's time)
        xy = place(t + dt)
        env.step([v_cmd, w_cmd])
        x1, y1, theta1 = (float(v) for v in robot.state[:3, 0])
        c, s = math.cos(theta), math.sin(theta)
        dx, dy = x1 - x, y1 - y
        odometry = (c * dx + s * dy, -s * dx + c * dy, float(wrap(theta1 - theta)))
        motion.append(odometry)
        vel = robot.velocity.ravel()
        clipped += abs(float(vel[0]) - v_cmd) > 1e-6 or abs(float(vel[1]) - w_cmd) > 1e-6
        hit = bool(robot.collision)
        contact_steps += hit
        rows.append((t, x, y, person[0], person[1], math.nan if cmd.desired_heading is None else cmd.desired_heading,
                     float(vel[0]), float(vel[1]), bool(cmd.estimate is not None and cmd.estimate.seen), hit))
    wall = time.perf_counter() - wall
    log = np.array(rows, dtype=float)
    dist = np.hypot(log[:, 3] - log[:, 1], log[:, 4] - log[:, 2])
    seen = log[:, 8].astype(bool)
    unseen, run = 0.0, 0
    for s_ in seen:
        run = 0 if s_ else run + 1
        unseen = max(unseen, run * dt)
    contacts = int(np.sum(np.diff(np.concatenate([[0.0], log[:, 9]])) > 0))  # contact onsets
    wa = log[:, 7]
    stats = heading_change_stats(log[:, 5], f.heading_threshold_deg)
    return {"collisions": contacts, "contact_steps": contact_steps,
            "success": bool(contacts == 0 and dist[-1] <= f.follow_distance + SUCCESS_MARGIN
                            and unseen <= f.lost_timeout),
            "max_dgamma": stats["max_heading_change_deg"], "p95_dgamma": stats["p95_heading_change_deg"],
            "angular_jerk": float(np.abs(np.diff(wa, 2)).mean() / dt ** 2) if len(wa) > 2 else None,
            "omega_swings": _swings(wa, SWING_OMEGA), "final_distance": float(dist[-1]),
            "mean_distance": float(dist.mean()), "clipped": clipped / steps, "wall_s": wall}


def run_atstar(spec: dict[str, Any], planner: str, seed: int) -> dict[str, Any]:
    wall = time.perf_counter()
    r = simulate({**spec, **IDEAL_DISC}, planner, seed=seed)
    wall = time.perf_counter() - wall
    m = r.metrics
    dist = np.hypot(r.log["person_x"] - r.log["robot_x"], r.log["person_y"] - r.log["robot_y"])
    return {"collisions": m["collisions"], "contact_steps": None, "success": bool(m["success"]),
            "max_dgamma": m["max_heading_change_deg"], "p95_dgamma": m["p95_heading_change_deg"],
            "angular_jerk": m["angular_jerk_applied_mean"], "omega_swings": m["omega_swings"],
            "final_distance": float(dist[-1]), "mean_distance": float(dist.mean()), "clipped": 0.0, "wall_s": wall}


def _mean(rows: list[dict[str, Any]], key: str) -> str:
    v = np.array([r[key] for r in rows if r[key] is not None and math.isfinite(r[key])], dtype=float)
    return f"{v.mean():.3f}" if len(v) else "-"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--scenes", type=int, default=20, help="circle crossing scenes 0..N-1 (at most 200)")
    ap.add_argument("--humans", type=int, default=5)
    ap.add_argument("--planners", default="atstar")
    args = ap.parse_args()
    if args.scenes > 200 or any(i in EVALUATION_INDICES for i in range(args.scenes)):
        raise SystemExit("--scenes: circle crossing scenes 200-399 and 1000-1999 are held out (at most 200 here)")
    results: dict[tuple[str, str], list[dict[str, Any]]] = {}
    per_scene = []
    control = []
    for i in range(args.scenes):
        spec = circle_crossing_scenario(i, humans=args.humans)
        for planner in args.planners.split(","):
            seed = i * 1009
            a = run_atstar(spec, planner, seed)
            b = run_irsim(spec, planner, seed)
            c = run_atstar(spec, planner, seed + 1)  # the control: atstar's simulator with other noise draws
            results.setdefault(("atstar sim", planner), []).append(a)
            results.setdefault(("IR-SIM", planner), []).append(b)
            results.setdefault(("atstar sim, seed + 1", planner), []).append(c)
            per_scene.append((spec["name"], planner, a, b))
            control.append((a, c))
            print(f"{spec['name']} {planner}: atstar contacts {a['collisions']} success {a['success']} | "
                  f"IR-SIM contacts {b['collisions']} success {b['success']}", file=sys.stderr)
    print(f"circle crossing, {args.humans} humans, invisible, scenes 0-{args.scenes - 1}; "
          f"atstar's simulator with {IDEAL_DISC}")
    print("| simulator | planner | runs | with a contact | success | max / p95 |Δγ| ° | angular jerk rad/s³ | "
          "ω swings / run | mean distance m | commands IR-SIM clipped | wall s / run |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for (sim, planner), rows in results.items():
        nr = len(rows)
        contact = sum(r["collisions"] > 0 for r in rows)
        ok = sum(r["success"] for r in rows)
        print(f"| {sim} | {planner} | {nr} | {contact} | {ok} | {_mean(rows, 'max_dgamma')} / "
              f"{_mean(rows, 'p95_dgamma')} | {_mean(rows, 'angular_jerk')} | {_mean(rows, 'omega_swings')} | "
              f"{_mean(rows, 'mean_distance')} | {_mean(rows, 'clipped')} | {_mean(rows, 'wall_s')} |")
    same_contact = sum((a["collisions"] > 0) == (b["collisions"] > 0) for _, _, a, b in per_scene)
    same_success = sum(a["success"] == b["success"] for _, _, a, b in per_scene)
    print(f"scenes agreeing, atstar's simulator and IR-SIM: contact or not {same_contact} of {len(per_scene)}, "
          f"success {same_success} of {len(per_scene)}")
    cc = sum((a["collisions"] > 0) == (c["collisions"] > 0) for a, c in control)
    cs = sum(a["success"] == c["success"] for a, c in control)
    print(f"scenes agreeing, atstar's simulator at seed and seed + 1 (the noise alone): contact or not {cc} of "
          f"{len(control)}, success {cs} of {len(control)}")
    for name, planner, a, b in per_scene:
        if (a["collisions"] > 0) != (b["collisions"] > 0) or a["success"] != b["success"]:
            print(f"  differ: {name} {planner}: atstar contacts {a['collisions']}, success {a['success']}, final "
                  f"{a['final_distance']:.2f} m; IR-SIM contacts {b['collisions']} ({b['contact_steps']} steps), "
                  f"success {b['success']}, final {b['final_distance']:.2f} m")


if __name__ == "__main__":
    main()
