"""Scene families for the safety layer (docs/algorithm.md §11): a CrowdNav-like
crowd, door passages, and the office map's door frame.

- [`crowd_scenario()`][crowd_scenario]: 5-20 walkers that do not react to the robot, on
  straight or gently curved paths at 0.8-1.5 m/s, crossing the area between
  the robot and the followed person, who walks among them; no two bodies
  (walkers, the person, the robot's start) ever overlap.
- [`door_scenario()`][door_scenario]: a wall with one opening 0.8-1.2 m wide; the person
  approaches it at 0-60 degrees, walks through and on; the robot follows.
- [`office_door_scenario()`][office_door_scenario]: the office map (``atstar.data``) with the
  person walking at 1.0 m/s along the route ``atstar plan office.yaml --start
  -0.075,2.275 --goal 12.525,0.775 --inflate 0.36`` gives; the robot starts at
  (-0.8, 1.0), heading 1.2 rad; 40 s.

Indices 0-199 are development scenes, 200-399 held out for a later
evaluation, 10000 and up tuning scenes.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import numpy.typing as npt

from ..frames import arc_pose

__all__ = ["crowd_scenario", "door_scenario", "office_door_scenario", "walk"]

Array = npt.NDArray[np.float64]

#: Walkers' and the person's body radius (m), and the gap (m) every pair of bodies keeps.
BODY = 0.3
GAP = 0.05
_ROBOT = 0.25


def walk(points: Array, speed: float, times: Array) -> Array:
    """Positions (k, 2) at ``times`` (s) of someone walking the polyline ``points`` at ``speed``, then standing."""
    pts = np.asarray(points, dtype=float)
    seg = np.hypot(*np.diff(pts, axis=0).T)
    dist = np.concatenate([[0.0], np.cumsum(seg)])
    s = np.clip(np.asarray(times, dtype=float) * speed, 0.0, dist[-1])
    return np.stack([np.interp(s, dist, pts[:, 0]), np.interp(s, dist, pts[:, 1])], axis=1)


def _arc_path(centre: Array, heading: float, curvature: float, s: Array) -> Array:
    """Points at arc lengths ``s`` (m, negative before) along a path of constant curvature through ``centre``:
    the unicycle's arc at 1 m/s turning ``curvature`` rad/s, ``s`` seconds from ``centre``."""
    x, y, _ = arc_pose(1.0, curvature, s, (float(centre[0]), float(centre[1]), heading))
    return np.stack([x, y], axis=1)


def crowd_scenario(index: int, *, duration: float = 25.0) -> dict[str, Any]:
    """A seeded crowd scene (see the module's text); walkers are disc obstacles on tracks."""
    rng = np.random.default_rng([index, 17])
    speed = float(rng.uniform(0.9, 1.3))
    start = np.array([1.5, 0.0])
    waypoints = np.array([start] + [[x, float(rng.uniform(-1.5, 1.5))] for x in (8.0, 15.0, 24.0)])
    dt = 0.2
    times = np.arange(0.0, duration + 1e-9, dt)
    person = walk(waypoints, speed, times)
    count = int(rng.integers(5, 21))
    walkers: list[tuple[Array, Array]] = []  # (times, positions)
    for _ in range(count):
        for _try in range(100):
            tc = float(rng.uniform(1.5, duration - 3.0))
            k = int(round(tc / dt))
            # crossing between the robot (about a metre behind the person) and the person
            cross = person[k] + np.array([float(rng.uniform(-2.0, 0.5)), float(rng.normal(0.0, 0.5))])
            heading = float(rng.uniform(-math.pi, math.pi))
            curvature = 0.0 if rng.random() < 0.5 else float(rng.uniform(-0.08, 0.08))
            v = float(rng.uniform(0.8, 1.5))
            half = float(rng.uniform(5.0, 8.0))  # metres walked before and after the crossing
            t_cross = tc + float(rng.uniform(-1.0, 1.0))
            t = np.arange(max(0.0, t_cross - half / v), min(duration, t_cross + half / v) + 1e-9, dt)
            if len(t) < 3:
                continue
            xy = _arc_path(cross, heading, curvature, (t - t_cross) * v)
            idx = np.round(t / dt).astype(int)
            if (np.hypot(*(xy - person[idx]).T) < 2 * BODY + GAP).any():
                continue
            if t[0] < 1e-9 and math.hypot(*xy[0]) < _ROBOT + BODY + 0.5:
                continue
            clash = False
            for wt, wxy in walkers:
                common, a, b = np.intersect1d(idx, np.round(wt / dt).astype(int), return_indices=True)
                if len(common) and (np.hypot(*(xy[a] - wxy[b]).T) < 2 * BODY + GAP).any():
                    clash = True
                    break
            if clash:
                continue
            walkers.append((t, xy))
            break
    obstacles = []
    for t, xy in walkers:
        track = np.column_stack([t, xy]).round(4)
        obstacles.append({"type": "disc", "r": BODY, "track": track.tolist(), "appear": float(track[0, 0]),
                          "disappear": float(track[-1, 0])})
    return {
        "name": f"crowd-{index}",
        "duration": duration,
        "robot": {"x": 0.0, "y": 0.0, "theta": 0.0},
        "person": {"kind": "waypoints", "x": float(start[0]), "y": float(start[1]), "speed": speed,
                   "points": waypoints[1:].round(4).tolist()},
        "obstacles": obstacles,
    }


def door_scenario(index: int) -> dict[str, Any]:
    """A seeded door passage: a tall wall 0.2 m thick across x = 4-5 m with one opening 0.8-1.2 m wide
    at y = 0; the person approaches a point 1 m before it at 0-60 degrees (either side), walks through
    on the wall's normal and 4 m on; the robot starts 1.5 m behind the person, facing them."""
    rng = np.random.default_rng([index, 19])
    width = float(rng.uniform(0.8, 1.2))
    angle = math.radians(float(rng.uniform(0.0, 60.0))) * (1.0 if rng.random() < 0.5 else -1.0)
    wall_x = float(rng.uniform(4.0, 5.0))
    speed = float(rng.uniform(0.8, 1.2))
    before = np.array([wall_x - 1.0, 0.0])
    d = np.array([math.cos(angle), math.sin(angle)])
    person = before - 2.0 * d
    robot = person - 1.5 * d
    route = [before.tolist(), [wall_x + 1.0, 0.0], [wall_x + 5.0, 0.0]]
    length = 2.0 + 6.0
    half_t, reach = 0.1, 8.0

    def box(y0: float, y1: float) -> dict[str, Any]:
        return {"type": "box", "x": wall_x, "y": (y0 + y1) / 2, "width": 2 * half_t, "height": abs(y1 - y0)}

    return {
        "name": f"door-{index}",
        "duration": round(length / speed + 8.0, 1),
        "robot": {"x": round(float(robot[0]), 4), "y": round(float(robot[1]), 4), "theta": round(angle, 4)},
        "person": {"kind": "waypoints", "x": round(float(person[0]), 4), "y": round(float(person[1]), 4),
                   "speed": round(speed, 4), "points": [[round(a, 4), round(b, 4)] for a, b in route]},
        "obstacles": [box(width / 2, reach), box(-reach, -width / 2)],
        "description": f"door {width:.2f} m wide, approached at {math.degrees(angle):.0f} deg",
    }


def office_door_route() -> Array:
    """The person's route through the office: what ``atstar plan office.yaml --start -0.075,2.275 --goal
    12.525,0.775 --inflate 0.36 --path-csv route.csv`` writes (plain A*, the CLI's default), in metres."""
    from .. import data, maps
    from .._astar import inflate
    from .._planning import AStarPlanner

    grid = maps.load_map(data.path("office.yaml"))
    free = inflate(grid.free, 0.36 / grid.resolution)
    start = tuple(int(v) for v in grid.world_to_cell((-0.075, 2.275), strict=True))
    goal = tuple(int(v) for v in grid.world_to_cell((12.525, 0.775), strict=True))
    plan = AStarPlanner().plan(free, start, goal)
    if plan.path is None:  # pragma: no cover - the shipped map has the route
        raise RuntimeError("office.yaml: no route from the start to the goal")
    route: Array = grid.cell_to_world(np.asarray(plan.path, dtype=float))
    return route


def office_door_scenario() -> dict[str, Any]:
    """The office map's door-frame scene (see the module's text)."""
    from .. import data

    route = office_door_route()
    return {
        "name": "office-door",
        "duration": 40.0,
        "map": data.path("office.yaml"),
        "robot": {"x": -0.8, "y": 1.0, "theta": 1.2},
        "person": {"kind": "waypoints", "x": float(route[0, 0]), "y": float(route[0, 1]), "speed": 1.0,
                   "points": route[1:].round(4).tolist()},
        "obstacles": [],
    }
