"""The scenario format, strict: every key with its type, unit, default and
allowed values, as data (docs/scenarios.md's key tables are made from it and a test
checks they agree), and one validator whose errors name the file, the key and
what is allowed.

A scenario is a mapping (a dict, or a YAML / JSON file of the same shape)::

    name: my_scene
    duration: 20.0
    robot: {x: 0.0, y: 0.0, theta: 0.0}
    person: {kind: waypoints, x: 2.0, y: 0.0, speed: 1.1, points: [[5, 1], [9, 0]]}
    obstacles:
      - {type: box, x: 4.0, y: 0.0, width: 0.6, height: 1.4, low: true}
      - {type: disc, r: 0.3, track: [[0, 6, 2], [8, 6, -2]], appear: 1.0, disappear: 9.0}
    follower: {v_max: 1.2}
    laser: {noise: 0.02}
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields
from typing import Any, Callable

__all__ = ["SECTIONS", "Key", "ScenarioError", "key_table", "validate"]


class ScenarioError(ValueError):
    """A scenario that cannot be: one line naming the file, the key and what is allowed."""


@dataclass(frozen=True)
class Key:
    """One key of a section: its check, default, unit and meaning."""

    kind: str  # number, positive, nonnegative, count, bool, str, enum, xy, xyz, numbers, range, points, track, path,
    # section, list, mounts, footprint, detector
    default: Any
    unit: str
    doc: str
    values: tuple[str, ...] = ()


def _sections() -> dict[str, dict[str, Key]]:
    from ..follow import FollowerConfig
    from .detector import Detector
    from .people import PEOPLE_MODELS, PeopleModel
    from .sensors import Camera, Laser

    def dataclass_keys(cls: Any, units: dict[str, str], docs: dict[str, str]) -> dict[str, Key]:
        out = {}
        for f in fields(cls):
            if f.name.startswith("_"):
                continue
            default = f.default
            kind = ("bool" if isinstance(default, bool) else "str" if isinstance(default, str)
                    else "count" if isinstance(default, int) else "numbers" if f.name == "candidate_radii"
                    else "mounts" if f.name == "lasers" else "footprint" if f.name == "footprint"
                    else "xyz" if isinstance(default, tuple) else "number")
            out[f.name] = Key(kind, default, units.get(f.name, ""), docs.get(f.name, f"FollowerConfig.{f.name}"))
        return out

    follower = dataclass_keys(FollowerConfig, {
        "cell": "m", "robot_radius": "m", "safety_margin": "m", "v_max": "m/s", "omega_max": "rad/s",
        "accel_max": "m/s²", "decel_max": "m/s²", "follow_distance": "m", "speed_gain": "1/s",
        "max_heading_error_deg": "°", "lost_timeout": "s", "turn_start_deg": "°", "turn_stop_deg": "°",
        "turn_delay": "s", "look_distance": "m", "heading_threshold_deg": "°", "lookahead": "cells", "clearance": "cells",
        "candidate_radii": "cells", "atstar_threshold_deg": "°",
        "laser_pose": "m, m, rad", "lasers": "m, m, rad", "memory": "s", "cluster_gap": "m", "person_radius": "m",
        "person_max_width": "m", "person_clear": "m", "gate_min": "m", "gate_growth": "m/s", "gate_max": "m",
        "detector_gate": "m", "static_after": "s", "accel_noise": "m/s²", "coast_time": "s", "alpha_max": "rad/s²",
        "check_horizon": "s", "check_step": "s", "check_margin": "m", "people_margin": "m", "people_time": "s",
        "people_spread": "m/s", "reaction_time": "s", "emergency_decel": "m/s²", "stop_margin": "m",
        "slowdown_margin": "m", "time_before_collision": "s", "wait_time": "s", "recovery_time": "s",
        "backoff_speed": "m/s", "face_start_deg": "°", "yield_horizon": "s",
        "yield_margin": "m", "footprint": "m"},
        {"window_cells": "window side (cells)", "path_mode": "pulled or grid (§4, §12)",
         "candidate_radii": "AT*'s candidate circles (cells)", "commitment": "AT* keeps the last connection's side",
         "atstar_threshold_deg": "the recommended AT*'s heading threshold",
         "laser_pose": "the laser's mount in the robot frame; the simulator casts from it",
         "lasers": "several lasers' mounts [[x, y, yaw], ...] (front first; a rear_laser is the second)",
         "heading_threshold_deg": "the paper's AT*'s threshold; changes above it are counted",
         "safety_check": "rollout, velocity_obstacle or none (docs/algorithm.md §11)",
         "footprint": "the robot's body in the base frame, a radius or [[x, y], ...]: laser returns inside it "
                      "are the robot itself (dropped, counted); contacts are counted for this shape"})
    laser = dataclass_keys(Laser, {"fov_deg": "°", "resolution_deg": "°", "max_range": "m", "noise": "m"},
                           {"fov_deg": "field of view, centred ahead", "resolution_deg": "angle between beams",
                            "max_range": "farthest return", "noise": "range noise σ"})
    camera = dataclass_keys(Camera, {"fov_deg": "°", "noise_deg": "°", "range_noise": "", "max_range": "m"},
                            {"fov_deg": "field of view", "noise_deg": "bearing noise σ",
                             "range_noise": "relative noise of the coarse range", "max_range": "detection range"})
    detector = dataclass_keys(Detector, {
        "fov_deg": "°", "max_range": "m", "recall": "", "false_positives": "per frame", "bearing_noise_deg": "°",
        "range_noise": "1/m", "latency": "s", "similarity_target": "", "similarity_other": "",
        "similarity_noise": "", "visible_fraction": ""},
        {"fov_deg": "field of view, centred ahead", "max_range": "detection range",
         "recall": "chance a visible person is detected in a frame",
         "false_positives": "mean false detections a frame (Poisson), anywhere in view",
         "bearing_noise_deg": "bearing noise σ", "range_noise": "range noise σ = range_noise x range²",
         "latency": "image to detection; delivered at the next cycle after it, with its age",
         "similarity_target": "appearance score's mean for the followed person",
         "similarity_other": "its mean for anyone (anything) else",
         "similarity_noise": "its σ (clipped to [0, 1])",
         "visible_fraction": "share of a body's width that must be unoccluded to be detectable"})
    people = {
        "model": Key("enum", PeopleModel.model, "", "how the lasers see people: two legs with a gait, or the body "
                     "disc (the camera and the contacts always see bodies)", PEOPLE_MODELS),
        "leg_radius": Key("positive", PeopleModel.leg_radius, "m", "each leg's radius at the scan's height"),
        "leg_spacing": Key("positive", PeopleModel.leg_spacing, "m", "the legs side by side, centre to centre"),
        "hip_height": Key("positive", PeopleModel.hip_height, "m", "for the stride length (Alexander 1976)"),
        "scan_height": Key("nonnegative", PeopleModel.scan_height, "m", "where the lasers cut the legs (below "
                           "hip_height): the legs are a step x (1 - scan_height / hip_height) apart mid-stride"),
    }
    return {
        "scenario": {
            "name": Key("str", "the file's name", "", "shown in tables and file names"),
            "duration": Key("positive", 30.0, "s", "simulated time"),
            "robot": Key("section", None, "", "the robot's start"),
            "person": Key("section", None, "", "the followed person (required)"),
            "obstacles": Key("list", [], "", "static and moving obstacles"),
            "random_obstacles": Key("section", None, "", "seeded random boxes and discs, kept off the person's route"),
            "map": Key("path", None, "", "a ROS map_server YAML (relative to the scenario file): its occupied "
                                          "cells are static obstacles"),
            "map_unknown": Key("enum", "obstacle", "", "what the map's unknown cells are", ("obstacle", "free")),
            "follower": Key("section", None, "", "FollowerConfig fields (below)"),
            "laser": Key("section", None, "", "the laser's parameters (below); fov_deg 360 for a 360° scanner"),
            "rear_laser": Key("section", None, "", "a second laser looking backwards, the laser's keys (below); "
                                                   "its mount is follower.lasers[1], by default [-0.2, 0, π]"),
            "camera": Key("section", None, "", "the camera's parameters (below)"),
            "latency": Key("count", 0, "cycles", "the wheels apply each command this many cycles late"),
            "people": Key("section", None, "", "how the lasers see people (below); legs by default"),
            "detector": Key("detector", "model", "", "the person detector: ideal (the oracle camera: the "
                                                     "followed person alone, at once), model (the detector "
                                                     "model's defaults) or a mapping of its keys (below)"),
            "crowd": Key("section", None, "", "humans stepped online with the robot (below): human 0 is the "
                                              "person of kind crowd, the others are people the scene adds"),
            "description": Key("str", "", "", "free text"),
        },
        "robot": {
            "x": Key("number", 0.0, "m", "start position"), "y": Key("number", 0.0, "m", "start position"),
            "theta": Key("number", 0.0, "rad", "start heading"),
        },
        "person": {
            "kind": Key("enum", "static", "", "how the person moves",
                        ("static", "line", "waypoints", "random_walk", "track", "crowd")),
            "x": Key("number", None, "m", "start (every kind but track)"),
            "y": Key("number", None, "m", "start (every kind but track)"),
            "radius": Key("positive", 0.3, "m", "body radius (crowd: the crowd's radius)"),
            "velocity": Key("xy", [0.0, 0.0], "m/s", "line: constant velocity"),
            "points": Key("points", None, "m", "waypoints: [[x, y], ...] visited in order, then standing"),
            "speed": Key("positive", 1.1, "m/s", "waypoints and random_walk: walking speed"),
            "turn_sigma": Key("nonnegative", 0.8, "rad/√s", "random_walk: heading diffusion"),
            "heading": Key("number", 0.0, "rad", "random_walk: initial heading"),
            "track": Key("track", None, "s, m, m", "track: [[t, x, y], ...], t increasing; linear between "
                                                   "samples, standing before the first and after the last"),
        },
        "box": {
            "type": Key("enum", None, "", "obstacle type", ("box", "disc", "polygon")),
            "x": Key("number", None, "m", "centre"), "y": Key("number", None, "m", "centre"),
            "width": Key("positive", None, "m", "size along its own x axis"),
            "height": Key("positive", None, "m", "size along its own y axis"),
            "angle": Key("number", 0.0, "rad", "rotation"),
            "low": Key("bool", False, "", "below the camera's line of sight (the laser sees it, the camera "
                                          "sees over it)"),
        },
        "disc": {
            "type": Key("enum", None, "", "obstacle type", ("box", "disc", "polygon")),
            "x": Key("number", None, "m", "centre (not with track)"),
            "y": Key("number", None, "m", "centre (not with track)"),
            "r": Key("positive", None, "m", "radius"),
            "vx": Key("number", 0.0, "m/s", "constant velocity (not with track)"),
            "vy": Key("number", 0.0, "m/s", "constant velocity (not with track)"),
            "track": Key("track", None, "s, m, m", "[[t, x, y], ...] as the person's track"),
            "appear": Key("number", None, "s", "absent before (for the laser, the camera and collisions)"),
            "disappear": Key("number", None, "s", "absent after"),
            "low": Key("bool", False, "", "below the camera's line of sight"),
            "person": Key("bool", None, "", "a person: legs for the lasers, detected by the detector (default: "
                                            "true when it moves, false when it is static)"),
        },
        "polygon": {
            "type": Key("enum", None, "", "obstacle type", ("box", "disc", "polygon")),
            "points": Key("points", None, "m", "at least 3 vertices in order"),
            "low": Key("bool", False, "", "below the camera's line of sight"),
        },
        "random_obstacles": {
            "count": Key("count", 10, "", "how many"),
            "x": Key("range", [2.0, 9.0], "m", "[min, max] of the centres"),
            "y": Key("range", [-2.5, 2.5], "m", "[min, max] of the centres"),
            "size": Key("range", [0.3, 0.8], "m", "[min, max] of the sides / diameters"),
            "seed": Key("count", 0, "", "random seed"),
            "keep_clear": Key("points", [], "m", "points no obstacle comes within 0.9 m of"),
        },
        "crowd": {
            "model": Key("enum", "orca", "", "the humans' model: ORCA (pyrvo) or the social force (IR-SIM's)",
                         ("orca", "social_force")),
            "reactive": Key("bool", True, "", "the humans see the robot (its position, velocity and radius "
                                              "each step); false: they never do"),
            "starts": Key("points", None, "m", "each human's start [[x, y], ...] (required; human 0 is the "
                                               "followed person when the person's kind is crowd)"),
            "goals": Key("points", None, "m", "each human's goal, one per start (required); they stand there"),
            "radius": Key("positive", 0.3, "m", "every human's body radius"),
            "speed": Key("positive", 1.0, "m/s", "every human's preferred speed"),
        },
        "follower": follower,
        "laser": laser,
        "rear_laser": laser,
        "camera": camera,
        "people": people,
        "detector": detector,
    }


_CACHE: dict[str, dict[str, Key]] = {}


def sections() -> dict[str, dict[str, Key]]:
    if not _CACHE:
        _CACHE.update(_sections())
    return _CACHE


SECTIONS = ("scenario", "robot", "person", "box", "disc", "polygon", "random_obstacles", "crowd", "follower",
            "laser", "rear_laser", "camera", "people", "detector")


def _fail(where: str, key: str, what: str) -> ScenarioError:
    return ScenarioError(f"{where}: {key}: {what}")


def _number(v: Any) -> bool:
    return not isinstance(v, bool) and isinstance(v, (int, float)) and math.isfinite(v)


def _got(v: Any) -> str:
    """A value as a message shows it: '1e-2' in quotes, or from a dict (made only for a message: the
    repr of a recorded pedestrian's track is not made for each key that passes)."""
    return f"{v!r} (a string)" if isinstance(v, str) else repr(v)


def _check(where: str, key: str, spec: Key, v: Any) -> None:
    k = spec.kind
    if k == "number" and not _number(v):
        raise _fail(where, key, f"expected a number ({spec.unit or 'no unit'}), got {_got(v)}")
    if k == "positive" and not (_number(v) and v > 0):
        raise _fail(where, key, f"expected a number > 0 ({spec.unit}), got {_got(v)}")
    if k == "nonnegative" and not (_number(v) and v >= 0):
        raise _fail(where, key, f"expected a number >= 0 ({spec.unit}), got {_got(v)}")
    if k == "count" and not (isinstance(v, int) and not isinstance(v, bool) and v >= 0):
        raise _fail(where, key, f"expected a whole number >= 0, got {_got(v)}")
    if k == "bool" and not isinstance(v, bool):
        raise _fail(where, key, f"expected true or false, got {v!r}")
    if k in ("str", "path") and not isinstance(v, str):
        raise _fail(where, key, f"expected a string, got {v!r}")
    if k == "enum" and v not in spec.values:
        raise _fail(where, key, f"expected one of {', '.join(spec.values)}, got {v!r}")
    if k in ("xy", "range") and not (isinstance(v, (list, tuple)) and len(v) == 2 and all(map(_number, v))):
        raise _fail(where, key, f"expected two numbers [a, b] ({spec.unit}), got {v!r}")
    if k == "range" and v[0] > v[1]:
        raise _fail(where, key, f"expected [min, max] with min <= max, got {v!r}")
    if k == "numbers" and not (isinstance(v, (list, tuple)) and v and all(map(_number, v))):
        raise _fail(where, key, f"expected a list of numbers ({spec.unit}), got {v!r}")
    if k == "xyz" and not (isinstance(v, (list, tuple)) and len(v) == 3 and all(map(_number, v))):
        raise _fail(where, key, f"expected three numbers [x, y, yaw] ({spec.unit}), got {v!r}")
    if k == "mounts" and not (isinstance(v, (list, tuple)) and all(
            isinstance(m, (list, tuple)) and len(m) == 3 and all(map(_number, m)) for m in v)):
        raise _fail(where, key, f"expected a list of mounts [[x, y, yaw], ...] ({spec.unit}), got {v!r}")
    if k == "footprint" and not (
            (_number(v) and v > 0)
            or (isinstance(v, (list, tuple)) and len(v) >= 3
                and all(isinstance(p, (list, tuple)) and len(p) == 2 and all(map(_number, p)) for p in v))):
        raise _fail(where, key, f"expected a radius > 0 (m) or a polygon [[x, y], ...] of at least 3 vertices, "
                                f"got {v!r}")
    if k == "points":
        if not (isinstance(v, (list, tuple)) and all(isinstance(p, (list, tuple)) and len(p) == 2
                                                      and all(map(_number, p)) for p in v)):
            raise _fail(where, key, f"expected a list of [x, y] points in metres, got {v!r}")
    if k == "track":
        if not (isinstance(v, (list, tuple)) and len(v) >= 1 and all(
                isinstance(p, (list, tuple)) and len(p) == 3 and all(map(_number, p)) for p in v)):
            raise _fail(where, key, f"expected a non-empty list of [t, x, y] samples (s, m, m), got {v!r}")
        ts = [p[0] for p in v]
        if any(b <= a for a, b in zip(ts, ts[1:])):
            raise _fail(where, key, "the times t must increase strictly from sample to sample")
    if k == "detector" and not (v in ("ideal", "model") or isinstance(v, dict)):
        raise _fail(where, key, f"expected ideal, model or a mapping of the detector's keys, got {v!r}")
    if k == "section" and not isinstance(v, dict):
        raise _fail(where, key, f"expected a mapping, got {type(v).__name__}")
    if k == "list" and not isinstance(v, list):
        raise _fail(where, key, f"expected a list, got {type(v).__name__}")


def _section(where: str, prefix: str, data: Any, keys: dict[str, Key], required: tuple[str, ...] = (),
             allowed: tuple[str, ...] | None = None) -> None:
    if not isinstance(data, dict):
        raise _fail(where, prefix, f"expected a mapping, got {type(data).__name__}")
    names = set(keys) if allowed is None else set(allowed)
    for key in data:
        if key not in names:
            raise _fail(where, f"{prefix}.{key}" if prefix else str(key),
                        f"unknown key; allowed here: {', '.join(sorted(names))}")
    for key in required:
        if data.get(key) is None:
            raise _fail(where, f"{prefix}.{key}" if prefix else key, "missing (required)")
    for key, v in data.items():
        _check(where, f"{prefix}.{key}" if prefix else key, keys[key], v)


_PERSON_KINDS: dict[str, tuple[tuple[str, ...], tuple[str, ...]]] = {  # kind: (required, allowed)
    "static": (("x", "y"), ("kind", "x", "y", "radius")),
    "line": (("x", "y", "velocity"), ("kind", "x", "y", "radius", "velocity")),
    "waypoints": (("x", "y", "points"), ("kind", "x", "y", "radius", "points", "speed")),
    "random_walk": (("x", "y"), ("kind", "x", "y", "radius", "speed", "turn_sigma", "heading")),
    "track": (("track",), ("kind", "radius", "track")),
    "crowd": ((), ("kind",)),
}


def validate(spec: Any, where: str = "scenario", check: Callable[[dict[str, Any]], None] | None = None) -> None:
    """Raise [`ScenarioError`][ScenarioError] for anything that is not a possible scenario.

    ``where`` names the source in the message (a file name). ``check`` may add
    a test of the geometry (the loader passes the impossible-scene test).
    """
    s = sections()
    if not isinstance(spec, dict):
        raise ScenarioError(f"{where}: a scenario must be a mapping of keys, got {type(spec).__name__}")
    _section(where, "", spec, s["scenario"], required=("person",))
    if "robot" in spec:
        _section(where, "robot", spec["robot"], s["robot"])
    person = spec["person"]
    _section(where, "person", person, s["person"])
    kind = person.get("kind", "static")
    required, allowed = _PERSON_KINDS[kind]
    _section(where, "person", person, s["person"], required, allowed)
    if kind == "waypoints" and not person["points"]:
        raise _fail(where, "person.points", "expected at least one waypoint")
    for i, ob in enumerate(spec.get("obstacles", [])):
        pre = f"obstacles[{i}]"
        if not isinstance(ob, dict):
            raise _fail(where, pre, f"expected a mapping, got {type(ob).__name__}")
        typ = ob.get("type")
        if typ not in ("box", "disc", "polygon"):
            raise _fail(where, f"{pre}.type", f"expected one of box, disc, polygon, got {typ!r}")
        if typ == "box":
            _section(where, pre, ob, s["box"], ("x", "y", "width", "height"))
        elif typ == "polygon":
            _section(where, pre, ob, s["polygon"], ("points",))
            if len(ob["points"]) < 3:
                raise _fail(where, f"{pre}.points", f"expected at least 3 vertices, got {len(ob['points'])}")
        else:
            tracked = ob.get("track") is not None
            _section(where, pre, ob, s["disc"], ("r",) if tracked else ("x", "y", "r"))
            for key in ("x", "y", "vx", "vy"):
                if tracked and key in ob:
                    raise _fail(where, f"{pre}.{key}", "not with track (the track gives the position)")
            if ob.get("appear") is not None and ob.get("disappear") is not None and ob["disappear"] < ob["appear"]:
                raise _fail(where, f"{pre}.disappear", f"{ob['disappear']} is before appear {ob['appear']}")
    if spec.get("random_obstacles") is not None:
        _section(where, "random_obstacles", spec["random_obstacles"], s["random_obstacles"])
    crowd = spec.get("crowd")
    if crowd is not None:
        _section(where, "crowd", crowd, s["crowd"], ("starts", "goals"))
        if not crowd["starts"]:
            raise _fail(where, "crowd.starts", "expected at least one human")
        if len(crowd["goals"]) != len(crowd["starts"]):
            raise _fail(where, "crowd.goals", f"expected one goal per start ({len(crowd['starts'])}), "
                                              f"got {len(crowd['goals'])}")
    if kind == "crowd" and crowd is None:
        raise _fail(where, "person.kind", "crowd needs the scenario's crowd section")
    for name in ("follower", "laser", "rear_laser", "camera", "people"):
        if spec.get(name) is not None:
            _section(where, name, spec[name], s[name])
    if isinstance(spec.get("detector"), dict):
        _section(where, "detector", spec["detector"], s["detector"])
    if check is not None:
        check(spec)


def key_table() -> str:
    """The scenario format as Markdown tables (docs/scenarios.md's), one per section."""
    out = []
    for name in SECTIONS:
        if name == "rear_laser":  # the laser's keys, listed once
            continue
        keys = sections()[name]
        title = {"scenario": "top level", "box": "obstacles: box", "disc": "obstacles: disc",
                 "polygon": "obstacles: polygon"}.get(name, name)
        out.append(f"**{title}**\n\n| key | type | unit | default | meaning |\n|---|---|---|---|---|")
        for key, k in keys.items():
            kind = k.kind if k.kind != "enum" else " \\| ".join(k.values)
            default = "—" if k.default is None else k.default
            out.append(f"| `{key}` | {kind} | {k.unit} | {default} | {k.doc} |")
        out.append("")
    return "\n".join(out)
