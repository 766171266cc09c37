"""The field's crowd scene: CrowdNav's circle crossing (Chen et al., "Crowd-Robot Interaction",
ICRA 2019), in its *invisible* setting, with the robot following one of the humans (Francis et
al.'s "following a human" scenario, ACM THRI 2025).

``humans`` humans of radius 0.3 m and preferred speed 1 m/s stand on a circle of radius 4 m
(CrowdNav's ``circle_radius``), each at a random angle with a position noise of up to +-0.5 m
(its ``px_noise`` / ``py_noise`` of v_pref / 2), no two closer than their radii plus 0.2 m
(its discomfort distance); each walks to the point opposite their start and stands there. They
avoid each other by ORCA (``pyrvo``, the C++ RVO2 library: neighbour distance 10 m, 10
neighbours, time horizons 5 s, CrowdNav's ORCA parameters) and never the robot: in the invisible
setting nobody sees it, so the humans' paths are computed once, before the run, and are the
scene's tracks. The robot starts 1.5 m behind human 0 — the followed person — on their line to
their goal, facing them, outside the circle; the scene lasts ``duration`` s (the crossing takes
about 8 s).

CrowdNav reports in this setting (its Table I, 5 humans, invisible robot): ORCA 0.43 success, 0.57
collision rate; its attention-based SARL near 1.00 / 0.00 — for a robot crossing to its own goal,
not following; the numbers are the anchor, not the same task.

Needs ``pyrvo`` (``pip install atstar[crowd]``) to make a scene; the scene itself is a plain
scenario dict.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from .._extras import MissingExtra

__all__ = ["CIRCLE_RADIUS", "HUMAN_RADIUS", "circle_crossing_scenario"]

#: CrowdNav's circle crossing: the circle's radius (m), the humans' radius (m) and preferred speed (m/s).
CIRCLE_RADIUS = 4.0
HUMAN_RADIUS = 0.3
HUMAN_SPEED = 1.0
#: CrowdNav's discomfort distance (m): no two humans start closer than their radii plus this.
DISCOMFORT = 0.2
#: The robot starts this far (m) behind the followed human.
ROBOT_OFFSET = 1.5
#: The humans' paths are computed at this step (s).
STEP = 0.1
#: Seeds of the circle crossing scenes are this far from every other family's (index n: this + n).
SEED_BASE = 40_000


def _pyrvo() -> Any:
    try:
        import pyrvo
    except ImportError:
        raise MissingExtra("the circle crossing scenes need the pyrvo package (ORCA): "
                           "python -m pip install 'atstar[crowd]'") from None
    return pyrvo


def _starts(rng: np.random.Generator, humans: int) -> list[tuple[float, float]]:
    """CrowdNav's ``generate_circle_crossing_human``: a random angle on the circle, a noise of
    +-v_pref / 2 on each coordinate, redrawn while too close to a start or goal already taken."""
    out: list[tuple[float, float]] = []
    while len(out) < humans:
        angle = rng.random() * 2 * math.pi
        px = CIRCLE_RADIUS * math.cos(angle) + (rng.random() - 0.5) * HUMAN_SPEED
        py = CIRCLE_RADIUS * math.sin(angle) + (rng.random() - 0.5) * HUMAN_SPEED
        gap = 2 * HUMAN_RADIUS + DISCOMFORT
        if all(math.hypot(px - qx, py - qy) >= gap and math.hypot(-px + qx, -py + qy) >= gap for qx, qy in out):
            out.append((px, py))
    return out


def circle_crossing_scenario(index: int, humans: int = 5, duration: float = 14.0) -> dict[str, Any]:
    """Circle crossing scene ``index`` (seeded) with ``humans`` humans, the robot following human 0;
    the invisible setting (see the module's docstring)."""
    if isinstance(index, bool) or not isinstance(index, int) or index < 0:
        raise ValueError(f"index: expected a scene number >= 0, got {index!r}")
    if isinstance(humans, bool) or not isinstance(humans, int) or not 1 <= humans <= 50:
        raise ValueError(f"humans: expected 1 to 50 humans, got {humans!r}")
    if isinstance(duration, bool) or not isinstance(duration, (int, float)) or not 1.0 <= duration <= 120.0:
        raise ValueError(f"duration: expected 1 to 120 s, got {duration!r}")
    pyrvo = _pyrvo()
    rng = np.random.default_rng(SEED_BASE + index)
    starts = _starts(rng, humans)
    goals = [(-x, -y) for x, y in starts]
    sim = pyrvo.RVOSimulator(STEP, 10.0, 10, 5.0, 5.0, HUMAN_RADIUS, HUMAN_SPEED)
    for x, y in starts:
        sim.add_agent((x, y))
    steps = int(round(duration / STEP))
    tracks = np.zeros((humans, steps + 1, 3))
    for k in range(steps + 1):
        for i in range(humans):
            p = sim.get_agent_position(i)
            tracks[i, k] = (k * STEP, p.x, p.y)
            dx, dy = goals[i][0] - p.x, goals[i][1] - p.y
            d = math.hypot(dx, dy)
            speed = min(HUMAN_SPEED, d / STEP)  # arrive, then stand
            sim.set_agent_pref_velocity(i, (dx / d * speed if d > 1e-9 else 0.0,
                                            dy / d * speed if d > 1e-9 else 0.0))
        if k < steps:
            sim.do_step()
    (sx, sy), (gx, gy) = starts[0], goals[0]
    heading = math.atan2(gy - sy, gx - sx)
    robot = (sx - ROBOT_OFFSET * math.cos(heading), sy - ROBOT_OFFSET * math.sin(heading))
    obstacles = [{"type": "disc", "r": HUMAN_RADIUS, "track": tracks[i].round(4).tolist()} for i in range(1, humans)]
    return {
        "name": f"circle{humans}-{index}",
        "duration": float(duration),
        "robot": {"x": round(robot[0], 4), "y": round(robot[1], 4), "theta": round(heading, 6)},
        "person": {"kind": "track", "radius": HUMAN_RADIUS, "track": tracks[0].round(4).tolist()},
        "obstacles": obstacles,
    }
