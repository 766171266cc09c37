"""Scenarios as data: dicts, or YAML / JSON files of the same shape, checked
strictly (the format, key by key, is in `atstar.sim.schema` and
docs/scenarios.md).

``scenario(name)`` returns a fresh copy of a built-in one; ``load_scenario(path)``
reads a user's file and rejects impossible scenes; ``build_world(spec)`` turns
either into a World; ``scenario_config(spec, base)`` applies a scenario's
follower, laser and camera sections to a SimConfig. Scene families for sweeps:
``random_scenario``, ``static_target_scenario``, ``l_corridor``,
``crossing_scenario`` (walkers crossing between the robot and the person; not
the built-in scene "crossing"); real pedestrians: [`atstar.sim.pedestrians`][atstar.sim.pedestrians].
"""

from __future__ import annotations

import copy
import json
import math
import os
from typing import Any

import numpy as np

from .config import SimConfig
from .people import Gait, PeopleModel
from .schema import ScenarioError, validate
from .world import Disc, MapWorld, Person, Polygon, World, polygon_distance, track_position

__all__ = ["PERSON_CLEARANCE", "SCENARIOS", "build_world", "check_scenario", "crossing_scenario", "l_corridor",
           "load_scenario",
           "people_model", "person_path_problem", "person_route", "random_scenario", "scenario", "scenario_config",
           "static_target_scenario"]

SCENARIOS: dict[str, dict[str, Any]] = {
    # Paper Fig. 15: the target 6.5 m straight ahead, an obstacle on the line between.
    "static": {
        "name": "static",
        "duration": 15.0,
        "robot": {"x": 0.0, "y": 0.0, "theta": 0.0},
        "person": {"kind": "static", "x": 6.5, "y": 0.0},
        "obstacles": [{"type": "box", "x": 3.2, "y": 0.0, "width": 0.6, "height": 1.4, "low": True}],
    },
    # Paper Fig. 20: the target walks past an obstacle that the robot must go around: round its
    # left side (its body clear of the box) and back onto the line behind it.
    "moving": {
        "name": "moving",
        "duration": 20.0,
        "robot": {"x": 0.0, "y": 0.0, "theta": 0.0},
        "person": {"kind": "waypoints", "x": 2.0, "y": 0.0, "speed": 1.0,
                   "points": [[3.4, 1.15], [4.9, 1.15], [5.6, 0.0], [9.5, 0.0]]},
        "obstacles": [{"type": "box", "x": 4.2, "y": 0.0, "width": 0.6, "height": 1.4, "low": True}],
    },
    "corridor": {
        "name": "corridor",
        "duration": 15.0,
        "robot": {"x": 0.0, "y": 0.0, "theta": 0.0},
        "person": {"kind": "line", "x": 1.8, "y": 0.0, "velocity": [1.0, 0.0]},
        "obstacles": [
            {"type": "box", "x": 7.0, "y": 1.3, "width": 16.0, "height": 0.2},
            {"type": "box", "x": 7.0, "y": -1.3, "width": 16.0, "height": 0.2},
            {"type": "box", "x": 5.0, "y": 0.6, "width": 0.5, "height": 0.5},
            {"type": "box", "x": 8.0, "y": -0.6, "width": 0.5, "height": 0.5},
        ],
    },
    "cluttered": {
        "name": "cluttered",
        "duration": 15.0,
        "robot": {"x": 0.0, "y": 0.0, "theta": 0.0},
        "person": {"kind": "waypoints", "x": 1.5, "y": 0.0, "speed": 1.1, "points": [[10.0, 0.5]]},
        "obstacles": [],
        "random_obstacles": {"count": 14, "x": [2.0, 9.5], "y": [-2.5, 2.5], "size": [0.3, 0.8], "seed": 4,
                             "keep_clear": [[0.0, 0.0]]},
    },
    "crossing": {
        "name": "crossing",
        "duration": 18.0,
        "robot": {"x": 0.0, "y": 0.0, "theta": 0.0},
        "person": {"kind": "waypoints", "x": 3.0, "y": -1.8, "speed": 1.2,
                   "points": [[3.4, 1.8], [7.2, 1.8], [7.9, -1.5], [10.0, -1.5]]},
        "obstacles": [
            {"type": "box", "x": 5.2, "y": 0.0, "width": 0.6, "height": 1.2},
            {"type": "disc", "x": 6.8, "y": -0.2, "r": 0.35},
            {"type": "disc", "x": 8.8, "y": 0.3, "r": 0.3, "vx": 0.0, "vy": -0.1},
        ],
    },
}
# The first release's walking speed (0.3 m/s), kept for comparison; the person's route is the same.
for _name in ("moving", "corridor", "cluttered", "crossing"):
    _slow = copy.deepcopy(SCENARIOS[_name])
    _slow["name"] = f"{_name}_slow"
    _p = _slow["person"]
    if "speed" in _p:
        _p["speed"] = 0.3
    if "velocity" in _p:
        _p["velocity"] = [0.3 * v for v in _p["velocity"]]
    _slow["duration"] = {"moving": 35.0, "corridor": 40.0, "cluttered": 40.0, "crossing": 35.0}[_name]
    SCENARIOS[_slow["name"]] = _slow

#: How close (m) a static obstacle may come to the person's body along their route.
PERSON_CLEARANCE = 0.05


def scenario(name: str) -> dict[str, Any]:
    """A copy of the built-in scenario ``name``."""
    if name not in SCENARIOS:
        raise ValueError(f"scenario: unknown name {name!r}; choose one of {sorted(SCENARIOS)} or load a file")
    return copy.deepcopy(SCENARIOS[name])


def load_scenario(path: str | os.PathLike[str]) -> dict[str, Any]:
    """Read a scenario from a YAML or JSON file, strictly (see `atstar.sim.schema`).

    Raises `ScenarioError` (a ValueError) with one line
    naming the file and the key: unknown keys, wrong types, out-of-range values,
    syntax errors (with the line number), and impossible scenes (the robot or the
    person starting inside a static obstacle, a person's route through one).
    A missing file raises FileNotFoundError saying so.
    """
    where = os.fspath(path)
    if not os.path.isfile(where):
        raise FileNotFoundError(f"{where}: no such scenario file")
    with open(where, encoding="utf-8") as fh:
        text = fh.read()
    if where.endswith(".json"):
        try:
            data = json.loads(text)
        except json.JSONDecodeError as exc:
            raise ScenarioError(f"{where}: line {exc.lineno}: JSON syntax error: {exc.msg}") from None
    else:
        from .. import _yaml

        try:
            data = _yaml.load(text)  # 1e-2 is a number, as in YAML 1.2
        except _yaml.YAMLError as exc:
            mark = getattr(exc, "problem_mark", None)
            line = f"line {mark.line + 1}: " if mark is not None else ""
            problem = getattr(exc, "problem", None) or str(exc).splitlines()[0]
            raise ScenarioError(f"{where}: {line}YAML syntax error: {problem}") from None
    if not isinstance(data, dict):
        raise ScenarioError(f"{where}: a scenario file must hold a mapping of keys, got {type(data).__name__}")
    data.setdefault("name", os.path.splitext(os.path.basename(where))[0])
    if isinstance(data.get("map"), str) and not os.path.isabs(data["map"]):
        data["map"] = os.path.join(os.path.dirname(os.path.abspath(where)), data["map"])
    check_scenario(data, where)
    return data


def check_scenario(spec: Any, where: str = "scenario") -> None:
    """Validate a scenario (keys, types, ranges) and reject impossible scenes; raises ScenarioError."""

    def possible(data: dict[str, Any]) -> None:
        try:
            cfg = scenario_config(data)  # the follower, laser and camera sections' own ranges
            people_model(data)
        except ValueError as exc:
            raise ScenarioError(f"{where}: {exc}") from None
        world = build_world(data)
        robot = data.get("robot", {}) or {}
        radius = cfg.follower.robot_radius
        rx, ry = float(robot.get("x", 0.0)), float(robot.get("y", 0.0))
        if world.static_clearance([[rx, ry]])[0] < radius:
            raise ScenarioError(f"{where}: robot: starts inside (or touching) a static obstacle at ({rx}, {ry}) m")
        problem = person_path_problem(data, world)
        if problem:
            raise ScenarioError(f"{where}: person: {problem}")

    validate(spec, where, possible)


def _route_corners(person: dict[str, Any], duration: float) -> np.ndarray:
    start = np.array([[float(person.get("x", 0.0) or 0.0), float(person.get("y", 0.0) or 0.0)]])
    kind = person.get("kind", "static")
    if kind == "line":
        vx, vy = (float(v) for v in person.get("velocity", (0.0, 0.0)))
        return np.vstack([start, start + (vx * duration, vy * duration)])
    if kind == "waypoints":
        return np.vstack([start, np.asarray(person.get("points", []), dtype=float).reshape(-1, 2)])
    if kind == "track":
        track = np.asarray(person.get("track"), dtype=float).reshape(-1, 3)
        inside = track[(track[:, 0] > 0) & (track[:, 0] < duration)]
        ends = np.array([track_position(track, 0.0), track_position(track, duration)])
        return np.vstack([ends[:1], inside[:, 1:], ends[1:]])
    return start


def person_route(person: dict[str, Any], duration: float, step: float = 0.05) -> np.ndarray:
    """The points (k, 2) the person's centre passes through within ``duration``, at most ``step``
    m apart. For a random walk (steered round obstacles by the simulation) only its start is known."""
    corners = _route_corners(person, duration)
    out = [corners[:1]]
    for a, b in zip(corners[:-1], corners[1:]):
        k = max(1, int(math.ceil(np.hypot(*(b - a)) / step)))
        out.append(a + np.linspace(0, 1, k + 1)[1:, None] * (b - a))
    return np.vstack(out)


def _planned(spec: dict[str, Any]) -> dict[str, Any]:
    """The person's section; for a crowd's human 0, the straight walk from their start to their
    goal that they set out on (the crowd may turn them off it)."""
    person = spec.get("person", {}) or {}
    crowd = spec.get("crowd")
    if person.get("kind") == "crowd" and crowd:
        (sx, sy), goal = crowd["starts"][0], crowd["goals"][0]
        return {"kind": "waypoints", "x": sx, "y": sy, "points": [goal]}
    return person


def person_path_problem(spec: dict[str, Any], world: World | None = None) -> str | None:
    """Why the scene is impossible, or None: the person's body (radius included) entering a static
    obstacle anywhere along their route (a random walk: at its start)."""
    world = world or build_world(spec)
    route = person_route(_planned(spec), float(spec.get("duration", 30.0)))
    clear = world.static_clearance(route) - world.person.radius
    bad = np.nonzero(clear < 0)[0]
    if len(bad):
        x, y = route[bad[0]]
        what = "starts inside" if bad[0] == 0 else "walks into"
        return f"the person's body {what} a static obstacle at ({x:.2f}, {y:.2f}) m, {-clear[bad[0]]:.2f} m deep"
    return None


def scenario_config(spec: dict[str, Any], base: Any = None) -> Any:
    """The SimConfig for a scenario: ``base`` (a SimConfig, default SimConfig()) with the
    scenario's ``follower``, ``laser``, ``rear_laser``, ``camera`` and ``detector`` sections
    applied on top."""
    from dataclasses import replace

    from ..follow import FollowerConfig
    from .sensors import Camera, Laser

    cfg = base if base is not None else SimConfig()
    changes: dict[str, Any] = {}
    if spec.get("latency") is not None:
        changes["latency"] = spec["latency"]
    if spec.get("follower"):
        changes["follower"] = FollowerConfig.from_dict({**_fields_of(cfg.follower), **spec["follower"]}, "follower")
    for name, cls in (("laser", Laser), ("rear_laser", Laser), ("camera", Camera)):
        if spec.get(name) is not None:
            here = getattr(cfg, name)
            try:
                changes[name] = cls(**{**(_fields_of(here) if here is not None else {}), **spec[name]})
            except (TypeError, ValueError) as exc:
                raise ValueError(f"{name}: {exc}") from None
    det = spec.get("detector")
    if det is not None:
        from .detector import Detector

        if det == "ideal":
            changes["detector"] = "ideal"
        elif det == "model":
            changes["detector"] = Detector()
        elif isinstance(det, dict):
            try:
                changes["detector"] = Detector.from_dict(det, cfg.detector if isinstance(cfg.detector, Detector) else None)
            except (TypeError, ValueError) as exc:
                raise ValueError(f"detector: {exc}") from None
        else:
            raise ValueError(f"detector: expected ideal, model or a mapping of the detector's keys, got {det!r}")
    try:
        return replace(cfg, **changes) if changes else cfg
    except ValueError as exc:  # the lasers and the follower's mounts disagree
        raise ValueError(f"follower: {exc}") from None


def _fields_of(obj: Any) -> dict[str, Any]:
    from dataclasses import fields

    return {f.name: getattr(obj, f.name) for f in fields(obj) if not f.name.startswith("_")}


def _obstacles(spec: dict[str, Any]) -> tuple[list[Polygon], list[Disc]]:
    polygons: list[Polygon] = []
    discs: list[Disc] = []
    for ob in spec.get("obstacles", []) or []:
        low = bool(ob.get("low", False))
        if ob["type"] == "box":
            polygons.append(Polygon.box(float(ob["x"]), float(ob["y"]), float(ob["width"]), float(ob["height"]),
                                        float(ob.get("angle", 0.0)), low))
        elif ob["type"] == "polygon":
            polygons.append(Polygon(np.asarray(ob["points"], dtype=float), low))
        else:
            track = None if ob.get("track") is None else np.asarray(ob["track"], dtype=float).reshape(-1, 3)
            appear = -math.inf if ob.get("appear") is None else float(ob["appear"])
            disappear = math.inf if ob.get("disappear") is None else float(ob["disappear"])
            x, y = (track_position(track, 0.0) if track is not None else (float(ob["x"]), float(ob["y"])))
            person = None if ob.get("person") is None else bool(ob["person"])
            discs.append(Disc(x, y, float(ob["r"]), (float(ob.get("vx", 0.0)), float(ob.get("vy", 0.0))), low,
                              track, appear, disappear, person))
    return polygons, discs


def _random_obstacles(spec: dict[str, Any], polygons: list[Polygon], discs: list[Disc]) -> None:
    """Seeded boxes and discs, never on the person's route (their body plus PERSON_CLEARANCE),
    nor within 0.9 m of keep_clear."""
    rand = spec["random_obstacles"]
    route = person_route(_planned(spec), float(spec.get("duration", 30.0) or 30.0))
    body = float((spec.get("person") or {}).get("radius", 0.3)) + PERSON_CLEARANCE
    rng = np.random.default_rng(int(rand.get("seed", 0)))
    (x0, x1), (y0, y1) = rand.get("x", [2.0, 9.0]), rand.get("y", [-2.5, 2.5])
    s0, s1 = rand.get("size", [0.3, 0.8])
    clear = np.asarray(rand.get("keep_clear", []), dtype=float).reshape(-1, 2)
    placed = 0
    for _ in range(1000):
        if placed >= int(rand.get("count", 10)):
            break
        x, y, w, h = rng.uniform(x0, x1), rng.uniform(y0, y1), rng.uniform(s0, s1), rng.uniform(s0, s1)
        if len(clear) and (np.hypot(clear[:, 0] - x, clear[:, 1] - y) < 0.9 + max(w, h) / 2).any():
            continue
        box = rng.random() < 0.5
        angle = rng.uniform(0, math.pi) if box else 0.0
        if box:
            poly = Polygon.box(x, y, w, h, angle)
            if (polygon_distance(poly.points, route) < body).any():
                continue
            polygons.append(poly)
        else:
            if (np.hypot(route[:, 0] - x, route[:, 1] - y) - w / 2 < body).any():
                continue
            discs.append(Disc(x, y, w / 2))
        placed += 1


def build_world(spec: dict[str, Any]) -> World:
    """A World from a scenario dict (validated first: errors name the key)."""
    validate(spec)
    polygons, discs = _obstacles(spec)
    if spec.get("random_obstacles"):
        _random_obstacles(spec, polygons, discs)
    p = spec["person"]
    crowd = _crowd(spec)
    if crowd is not None:  # humans 1.. are people the scene adds, after its obstacles
        first = 1 if p.get("kind") == "crowd" else 0
        discs = discs + [Disc(float(x), float(y), crowd.radius, live=(crowd, i), person=True)
                         for i, (x, y) in enumerate(crowd.starts.tolist()) if i >= first]
    person = Person(
        kind=str(p.get("kind", "static")),
        x=float(p.get("x", 0.0) or 0.0),
        y=float(p.get("y", 0.0) or 0.0),
        radius=float(p.get("radius", 0.3)),
        velocity=tuple(float(v) for v in p.get("velocity", (0.0, 0.0))),  # type: ignore[arg-type]
        points=None if p.get("points") is None else np.asarray(p["points"], dtype=float),
        speed=float(p.get("speed", 1.1)),
        turn_sigma=float(p.get("turn_sigma", 0.8)),
        heading=float(p.get("heading", 0.0)),
        track=None if p.get("track") is None else np.asarray(p["track"], dtype=float),
        crowd=crowd if p.get("kind") == "crowd" else None,
    )
    if person.kind == "crowd":
        person.radius = crowd.radius
    world = World(polygons=polygons, discs=discs, person=person, map=_map_world(spec), crowd=crowd)
    model = people_model(spec)
    if model.model == "legs":
        world.gait = Gait(model, world)
    return world


def _crowd(spec: dict[str, Any]) -> Any:
    """The scenario's ``crowd`` section as an `atstar.sim.crowds.Crowd` (None without one)."""
    c = spec.get("crowd")
    if c is None:
        return None
    from .crowds import make_crowd

    return make_crowd(str(c.get("model", "orca")), c["starts"], c["goals"], reactive=bool(c.get("reactive", True)),
                      radius=float(c.get("radius", 0.3)), speed=float(c.get("speed", 1.0)))


def people_model(spec: dict[str, Any]) -> PeopleModel:
    """The scenario's ``people`` section (how the lasers see people), defaults filled in."""
    try:
        return PeopleModel(**(spec.get("people") or {}))
    except (TypeError, ValueError) as exc:
        raise ScenarioError(f"people: {exc}") from None


def _map_world(spec: dict[str, Any]) -> MapWorld | None:
    """The scenario's ``map``: a ROS map_server YAML whose obstacle cells (and, with
    ``map_unknown: obstacle``, its unknown cells) are static walls."""
    if spec.get("map") is None:
        return None
    from ..maps import load_map

    unknown = spec.get("map_unknown", "obstacle")
    path = spec["map"]
    try:
        key = (os.path.abspath(path), os.path.getmtime(path) if os.path.isfile(path) else -1.0, unknown)
        if key not in _MAPS:  # a run checks the scene and then builds it: read the file once
            grid = load_map(path, unknown=unknown)
            walls = np.ascontiguousarray(~grid.free)
            walls.setflags(write=False)  # shared by every world built from this map
            _MAPS.clear()
            _MAPS[key] = MapWorld(walls, float(grid.resolution),
                                  tuple(float(v) for v in grid.origin))  # type: ignore[arg-type]
    except (OSError, ValueError) as exc:
        raise ScenarioError(f"map: {exc}") from None
    return _MAPS[key]


#: The last map a scene loaded (MapWorld is read-only), by (path, mtime, map_unknown).
_MAPS: dict[tuple[str, float, str], MapWorld] = {}


def l_corridor(index: int, lead: float = 1.8, corner: tuple[float, float] = (1.5, 3.5)) -> dict[str, Any]:
    """A seeded L-shaped corridor scene (ALGORITHM.md §11's lost-target case).

    A main corridor 1.8-3 m wide along +x; at 5-7 m a side corridor 1.4-2.4 m
    wide branches off to the left or right; the person (0.8-1.3 m/s) starts
    ``lead`` m ahead of the robot, walks on for ``corner`` (a range, m) to the
    crossing and turns 90 degrees into the side corridor, out of sight behind
    the corner wall for a robot that is far enough behind. Walls are tall (they
    hide the person from the camera) and 0.2 m thick.
    """
    rng = np.random.default_rng([index, 11])
    wm, ws = float(rng.uniform(1.8, 3.0)), float(rng.uniform(1.4, 2.4))
    xc, speed = lead + float(rng.uniform(*corner)), float(rng.uniform(0.8, 1.3))
    side = 1.0 if rng.random() < 0.5 else -1.0
    length, t = 5.0, 0.2  # side corridor length, wall thickness
    xe = xc + ws / 2 + 3.0  # the main corridor ends 3 m past the opening
    y_wall = side * (wm / 2 + t / 2)

    def wall(x0: float, x1: float, y0: float, y1: float) -> dict[str, Any]:
        return {"type": "box", "x": (x0 + x1) / 2, "y": (y0 + y1) / 2, "width": abs(x1 - x0), "height": abs(y1 - y0)}

    far = -side * (wm / 2 + t / 2)
    top = side * (wm / 2 + length)
    obstacles = [
        wall(-1.5, xe, far - t / 2, far + t / 2),                                   # the far wall, full length
        wall(-1.5, xc - ws / 2, y_wall - t / 2, y_wall + t / 2),                    # near wall, up to the corner
        wall(xc + ws / 2, xe, y_wall - t / 2, y_wall + t / 2),                      # near wall, after the opening
        wall(xe, xe + t, -wm / 2 - t, wm / 2 + t),                                  # the main corridor's end
        wall(xc - ws / 2 - t, xc - ws / 2, side * wm / 2, top + side * t),          # side corridor walls
        wall(xc + ws / 2, xc + ws / 2 + t, side * wm / 2, top + side * t),
        wall(xc - ws / 2 - t, xc + ws / 2 + t, top, top + side * t),                # its end
    ]
    end = [xc, side * (wm / 2 + length - 1.0)]
    route = (xc - lead) + abs(end[1])
    return {
        "name": f"lcorridor-{index}",
        "duration": round(route / speed + 6.0, 1),
        "robot": {"x": 0.0, "y": 0.0, "theta": 0.0},
        "person": {"kind": "waypoints", "x": lead, "y": 0.0, "speed": speed, "points": [[xc, 0.0], end]},
        "obstacles": obstacles,
    }


def random_scenario(index: int, *, density: float = 0.5, person_speed: float = 1.1,
                    duration: float = 25.0) -> dict[str, Any]:
    """A seeded random following scene: boxes and discs between the robot and a walking person.

    The person walks through three random waypoints at ``person_speed``; no
    obstacle comes within the person's body (plus 0.05 m) of their route, so
    the scene is possible (ALGORITHM.md §10).
    """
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
                             "size": [0.3, 0.8], "seed": int(rng.integers(1 << 30)), "keep_clear": [[0.0, 0.0]]},
    }


def static_target_scenario(index: int, *, duration: float = 15.0) -> dict[str, Any]:
    """A seeded static-target scene (the paper's first experiment, varied): a person standing
    5-9 m ahead, 1-3 low boxes between them and the robot (the camera sees over them)."""
    rng = np.random.default_rng([index, 13])
    px, py = float(rng.uniform(5.0, 9.0)), float(rng.uniform(-1.0, 1.0))
    obstacles = []
    for _ in range(int(rng.integers(1, 4))):
        for _try in range(50):
            x = float(rng.uniform(2.0, px - 1.2))
            y = py * x / px + float(rng.uniform(-0.6, 0.6))  # near the line robot -> person
            w, h, angle = float(rng.uniform(0.3, 0.8)), float(rng.uniform(0.8, 1.8)), float(rng.uniform(-0.4, 0.4))
            box = {"type": "box", "x": x, "y": y, "width": w, "height": h, "angle": angle, "low": True}
            corners = Polygon.box(x, y, w, h, angle).points
            if np.hypot(corners[:, 0] - px, corners[:, 1] - py).min() > 0.9 and np.hypot(*corners.T).min() > 1.0:
                obstacles.append(box)
                break
    return {
        "name": f"static-{index}",
        "duration": duration,
        "robot": {"x": 0.0, "y": 0.0, "theta": 0.0},
        "person": {"kind": "static", "x": px, "y": py},
        "obstacles": obstacles,
    }


#: What [`crossing_scenario()`][crossing_scenario] guarantees on the robot's nominal course: each walker hides the
#: person's centre from the camera this long (s) at least; and keeps these gaps (m, body to body).
CROSSING_OCCLUSION = 0.6
CROSSING_GAP_PERSON = 0.2
CROSSING_GAP_WALKERS = 0.1
CROSSING_GAP_ROBOT = 0.3
_WALKER_R = 0.3


def _nominal_robot(gap0: float, speed: float, times: np.ndarray) -> np.ndarray:
    """How far behind the person (m, along their line) a robot following at FollowerConfig's defaults
    (1 m following distance, speed gain 1.2 /s, 1.5 m/s, 1.5 m/s²) would be at each time."""
    out = np.empty(len(times))
    gap, v, t_prev = gap0, 0.0, 0.0
    for i, t in enumerate(times):
        h = t - t_prev
        want = min(1.5, max(0.0, speed + 1.2 * (gap - 1.0)))
        v = min(want, v + 1.5 * h) if want > v else max(want, v - 3.0 * h)
        gap += (speed - v) * h
        out[i], t_prev = gap, t
    return out


def crossing_scenario(index: int, *, duration: float = 20.0) -> dict[str, Any]:
    """A seeded scene of the ``crossing`` family: 1-3 walkers (0.8-1.4 m/s) cross between the robot
    and the person it follows, each hiding the person from the camera for at least 0.5 s.

    The person walks a straight line (0.9-1.3 m/s) from 3-4 m ahead of the robot in open space.
    Each walker crosses the line of sight robot -> person at 35-65 % of the way, at a time when a
    robot following at the default settings would still be 2.2 m or more behind (a walker passes
    between with room); its path is tilted so that it crosses the line of sight no faster than
    0.95 m/s, which makes the person's centre hidden for at least CROSSING_OCCLUSION = 0.6 s on that
    nominal course; it walks 5 m to and 5 m past the crossing, present only then. Walkers keep
    clear of the person, of each other and of the nominal robot (the gaps above); a draw that
    does not is drawn again. Scene id ``crossing-N`` (the built-in scene ``crossing`` is another
    thing: one person, a box and discs).
    """
    rng = np.random.default_rng([index, 17])
    lead, y0 = float(rng.uniform(3.0, 4.0)), float(rng.uniform(-0.3, 0.3))
    psi, speed = float(rng.uniform(-0.15, 0.15)), float(rng.uniform(0.9, 1.3))
    u = np.array([math.cos(psi), math.sin(psi)])
    start = np.array([lead, y0])
    times = np.arange(0.0, duration + 1e-9, 0.02)
    person = start[None, :] + (speed * times)[:, None] * u[None, :]
    # the nominal robot: on the person's line, the nominal gap behind them
    robot = person - _nominal_robot(lead, speed, times)[:, None] * u[None, :]
    robot[0] = (0.0, 0.0)
    gap = np.hypot(*(person - robot).T)
    roomy = times[(gap >= 2.2) & (times >= 0.8)]
    walkers: list[dict[str, Any]] = []
    paths: list[np.ndarray] = []
    count = int(rng.integers(1, 4))
    for _ in range(200):
        if len(walkers) == count or len(roomy) == 0:
            break
        tc = float(rng.choice(roomy))
        if any(abs(tc - w["_t"]) < 1.2 for w in walkers):
            continue
        f, v = float(rng.uniform(0.35, 0.65)), float(rng.uniform(0.8, 1.4))
        across = float(rng.uniform(0.55, min(1.0, 0.95 / v)))  # sin of the angle to the line of sight
        side = 1.0 if rng.random() < 0.5 else -1.0
        ahead = 1.0 if rng.random() < 0.5 else -1.0  # with the robot or towards it
        k = int(round(tc / 0.02))
        pc = robot[k] + f * (person[k] - robot[k])
        normal = np.array([-u[1], u[0]])
        d = ahead * math.sqrt(1.0 - across * across) * u + side * across * normal
        t0, t1 = tc - 5.0 / v, tc + 5.0 / v
        path = pc[None, :] + ((times - tc) * v)[:, None] * d[None, :]
        on = (times >= t0) & (times <= t1)
        if not _crossing_ok(path, on, person, robot, paths, times):
            continue
        a = max(0.0, t0)
        p0, p1 = pc + (a - tc) * v * d, pc + (t1 - tc) * v * d
        walkers.append({"_t": tc, "type": "disc", "r": _WALKER_R, "person": True,
                        "track": [[round(a, 4), round(float(p0[0]), 4), round(float(p0[1]), 4)],
                                  [round(t1, 4), round(float(p1[0]), 4), round(float(p1[1]), 4)]],
                        "appear": round(a, 4), "disappear": round(t1, 4)})
        paths.append(np.where(on[:, None], path, np.nan))
    for w in walkers:
        del w["_t"]
    end = start + speed * duration * u
    return {
        "name": f"crossing-{index}",
        "duration": duration,
        "robot": {"x": 0.0, "y": 0.0, "theta": 0.0},
        "person": {"kind": "waypoints", "x": float(start[0]), "y": float(start[1]), "speed": speed,
                   "points": [[float(end[0]), float(end[1])]]},
        "obstacles": walkers,
    }


def _crossing_ok(path: np.ndarray, on: np.ndarray, person: np.ndarray, robot: np.ndarray,
                 others: list[np.ndarray], times: np.ndarray) -> bool:
    """A walker's path keeps its gaps and hides the person long enough on the nominal course."""
    if (np.hypot(*(path[on] - person[on]).T) < 2 * _WALKER_R + CROSSING_GAP_PERSON).any():
        return False
    if (np.hypot(*(path[on] - robot[on]).T) < _WALKER_R + 0.25 + CROSSING_GAP_ROBOT).any():
        return False
    for other in others:
        both = on & np.isfinite(other[:, 0])
        if (np.hypot(*(path[both] - other[both]).T) < 2 * _WALKER_R + CROSSING_GAP_WALKERS).any():
            return False
    # the person's centre hidden: the walker's disc meets the segment robot -> person
    seg = person - robot
    t = np.clip(((path - robot) * seg).sum(1) / np.maximum((seg * seg).sum(1), 1e-12), 0.0, 1.0)
    near = np.hypot(*(robot + t[:, None] * seg - path).T) < _WALKER_R
    hidden = near & on
    longest, run = 0, 0
    for h in hidden:
        run = run + 1 if h else 0
        longest = max(longest, run)
    return bool(longest * (times[1] - times[0]) >= CROSSING_OCCLUSION)
