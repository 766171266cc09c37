"""Scenarios as data: dicts (or YAML / JSON files of the same shape).

    name: static
    duration: 25.0            # seconds
    robot: {x: 0, y: 0, theta: 0}
    person: {kind: static, x: 6.5, y: 0.0}       # or line / waypoints / random_walk
    obstacles:
      - {type: box, x: 3.0, y: 0.1, width: 0.6, height: 1.2}
      - {type: disc, x: 4.0, y: 1.0, r: 0.3, vx: 0.0, vy: -0.2}
      - {type: polygon, points: [[1, 1], [2, 1], [2, 2]]}
    random_obstacles: {count: 12, x: [1.5, 8], y: [-2.5, 2.5], size: [0.3, 0.8], seed: 4}

``scenario(name)`` returns a fresh copy of a built-in one; ``load_scenario(path)``
reads a user's file; ``build_world(spec)`` turns either into a World.
"""

from __future__ import annotations

import copy
import json
import math
import os
from typing import Any

import numpy as np

from .world import Disc, Person, Polygon, World

__all__ = ["SCENARIOS", "build_world", "load_scenario", "scenario"]

SCENARIOS: dict[str, dict[str, Any]] = {
    # Paper Fig. 15: the target 6.5 m straight ahead, an obstacle on the line between.
    "static": {
        "name": "static",
        "duration": 25.0,
        "robot": {"x": 0.0, "y": 0.0, "theta": 0.0},
        "person": {"kind": "static", "x": 6.5, "y": 0.0},
        "obstacles": [{"type": "box", "x": 3.2, "y": 0.0, "width": 0.6, "height": 1.4, "low": True}],
    },
    # Paper Fig. 20: the target walks past an obstacle that the robot must go around: round
    # its left side and back onto the line behind it, so A*'s best side keeps flipping.
    "moving": {
        "name": "moving",
        "duration": 35.0,
        "robot": {"x": 0.0, "y": 0.0, "theta": 0.0},
        "person": {"kind": "waypoints", "x": 2.0, "y": 0.0, "speed": 0.3,
                   "points": [[3.5, 0.9], [5.5, 0.0], [9.5, 0.0]]},
        "obstacles": [{"type": "box", "x": 4.2, "y": 0.0, "width": 0.6, "height": 1.4, "low": True}],
    },
    "corridor": {
        "name": "corridor",
        "duration": 40.0,
        "robot": {"x": 0.0, "y": 0.0, "theta": 0.0},
        "person": {"kind": "line", "x": 1.8, "y": 0.0, "velocity": [0.3, 0.0]},
        "obstacles": [
            {"type": "box", "x": 7.0, "y": 1.3, "width": 16.0, "height": 0.2},
            {"type": "box", "x": 7.0, "y": -1.3, "width": 16.0, "height": 0.2},
            {"type": "box", "x": 5.0, "y": 0.6, "width": 0.5, "height": 0.5},
            {"type": "box", "x": 8.0, "y": -0.55, "width": 0.5, "height": 0.5},
        ],
    },
    "cluttered": {
        "name": "cluttered",
        "duration": 40.0,
        "robot": {"x": 0.0, "y": 0.0, "theta": 0.0},
        "person": {"kind": "waypoints", "x": 1.5, "y": 0.0, "speed": 0.3, "points": [[10.0, 0.5]]},
        "obstacles": [],
        "random_obstacles": {"count": 14, "x": [2.0, 9.5], "y": [-2.5, 2.5], "size": [0.3, 0.8], "seed": 4,
                             "keep_clear": [[0.0, 0.0], [1.5, 0.0], [10.0, 0.5]]},
    },
    "crossing": {
        "name": "crossing",
        "duration": 35.0,
        "robot": {"x": 0.0, "y": 0.0, "theta": 0.0},
        "person": {"kind": "waypoints", "x": 3.0, "y": -1.8, "speed": 0.3,
                   "points": [[3.4, 1.8], [7.0, 1.8], [7.5, -1.5], [10.0, -1.5]]},
        "obstacles": [
            {"type": "box", "x": 5.2, "y": 0.0, "width": 0.6, "height": 1.2},
            {"type": "disc", "x": 6.8, "y": -0.2, "r": 0.35},
            {"type": "disc", "x": 8.8, "y": 0.3, "r": 0.3, "vx": 0.0, "vy": -0.1},
        ],
    },
}


def scenario(name: str) -> dict[str, Any]:
    """A copy of the built-in scenario ``name``."""
    if name not in SCENARIOS:
        raise ValueError(f"scenario: unknown name {name!r}; choose one of {sorted(SCENARIOS)} or load a file")
    return copy.deepcopy(SCENARIOS[name])


def load_scenario(path: str | os.PathLike[str]) -> dict[str, Any]:
    """Read a scenario from a YAML or JSON file (the dict shape above)."""
    with open(path, encoding="utf-8") as fh:
        text = fh.read()
    where = os.fspath(path)
    if where.endswith(".json"):
        data = json.loads(text)
    else:
        import yaml

        data = yaml.safe_load(text)
    if not isinstance(data, dict):
        raise ValueError(f"{where}: a scenario file must hold a mapping, got {type(data).__name__}")
    data.setdefault("name", os.path.splitext(os.path.basename(where))[0])
    build_world(data)  # validate now: a bad file fails on load, not mid-run
    return data


def _num(d: dict[str, Any], key: str, where: str, default: Any = None) -> float:
    v = d.get(key, default)
    if v is None:
        raise ValueError(f"{where}: missing '{key}'")
    try:
        f = float(v)
    except (TypeError, ValueError):
        raise ValueError(f"{where}: '{key}' must be a number, got {v!r}") from None
    if not math.isfinite(f):
        raise ValueError(f"{where}: '{key}' must be finite, got {v!r}")
    return f


def build_world(spec: dict[str, Any]) -> World:
    """A World from a scenario dict (validated: errors name the field)."""
    if not isinstance(spec, dict):
        raise TypeError(f"scenario: expected a dict, got {type(spec).__name__}")
    polygons: list[Polygon] = []
    discs: list[Disc] = []
    for i, ob in enumerate(spec.get("obstacles", []) or []):
        where = f"obstacles[{i}]"
        kind = ob.get("type") if isinstance(ob, dict) else None
        if kind == "box":
            polygons.append(Polygon.box(_num(ob, "x", where), _num(ob, "y", where), _num(ob, "width", where),
                                        _num(ob, "height", where), _num(ob, "angle", where, 0.0),
                                        bool(ob.get("low", False))))
        elif kind == "disc":
            discs.append(Disc(_num(ob, "x", where), _num(ob, "y", where), _num(ob, "r", where),
                              (_num(ob, "vx", where, 0.0), _num(ob, "vy", where, 0.0)), bool(ob.get("low", False))))
        elif kind == "polygon":
            polygons.append(Polygon(np.asarray(ob.get("points"), dtype=float), bool(ob.get("low", False))))
        else:
            raise ValueError(f"{where}: 'type' must be box, disc or polygon, got {kind!r}")
    rand = spec.get("random_obstacles")
    if rand:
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
            if rng.random() < 0.5:
                polygons.append(Polygon.box(x, y, w, h, rng.uniform(0, math.pi)))
            else:
                discs.append(Disc(x, y, w / 2))
            placed += 1
    p = spec.get("person")
    if not isinstance(p, dict):
        raise ValueError("person: missing (a mapping with 'kind', 'x', 'y', ...)")
    person = Person(
        kind=str(p.get("kind", "static")),
        x=_num(p, "x", "person"),
        y=_num(p, "y", "person"),
        velocity=tuple(float(v) for v in p.get("velocity", (0.0, 0.0))),  # type: ignore[arg-type]
        points=None if p.get("points") is None else np.asarray(p["points"], dtype=float),
        speed=_num(p, "speed", "person", 0.4),
        turn_sigma=_num(p, "turn_sigma", "person", 0.8),
        heading=_num(p, "heading", "person", 0.0),
    )
    r = spec.get("robot", {})
    _num(r, "x", "robot", 0.0), _num(r, "y", "robot", 0.0), _num(r, "theta", "robot", 0.0)
    duration = _num(spec, "duration", "scenario", 30.0)
    if duration <= 0:
        raise ValueError(f"scenario: 'duration' must be > 0, got {duration}")
    return World(polygons=polygons, discs=discs, person=person)
