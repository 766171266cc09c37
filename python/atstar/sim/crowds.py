"""The field's crowd scenes: CrowdNav's circle crossing (Chen et al., "Crowd-Robot Interaction",
ICRA 2019), with the robot following one of the humans (Francis et al.'s "following a human"
scenario, ACM THRI 2025), in two settings and with two crowd models.

``humans`` humans of radius 0.3 m and preferred speed 1 m/s stand on a circle of radius 4 m
(CrowdNav's ``circle_radius``), each at a random angle with a position noise of up to +-0.5 m
(its ``px_noise`` / ``py_noise`` of v_pref / 2), no start closer than their radii plus 0.2 m
(its discomfort distance) to another human's start or goal; each walks to the point opposite their start and stands there. The
robot starts 1.5 m behind human 0 — the followed person — on their line to their goal, facing
them, outside the circle; the scene lasts ``duration`` s (the crossing takes about 8 s).

Settings:

- **invisible**: the humans avoid each other and never the robot (nobody sees it), so their
  paths are computed once, before the run, and are the scene's tracks (plain ``track`` discs).
- **reactive**: the humans avoid the robot too. Their motion depends on the robot's, so they are
  stepped online: the scene has a ``crowd`` section, `atstar.sim.scenarios.build_world` makes a
  [`Crowd`][Crowd] of it, and each cycle the simulator's `World.step` hands the crowd the robot's
  true position and velocity (and radius; a polygon footprint's: the disc about its origin that
  holds it) and the crowd moves every human one step.

Models (the crowd's own, never the follower's constant-velocity prediction):

- ``orca``: ORCA (``pyrvo``, the C++ RVO2 library: neighbour distance 10 m, 10 neighbours, time
  horizons 5 s — CrowdNav's ORCA parameters). Reactive: the robot is one more ORCA agent whose
  position and velocity are set to the robot's each step (it is never moved by ORCA), as CrowdNav
  puts a visible robot into each human's ORCA; ORCA assumes every agent takes half of each
  avoidance, so the humans leave the robot its half, which it may or may not take.
- ``social_force``: the social force model of Helbing & Molnar (1995) with the anisotropic,
  velocity-aware interaction of Moussaïd et al. (2009), as IR-SIM implements it
  (``irsim.lib.algorithm.social_force_model.SocialForceModelBatch``, IR-SIM's default
  parameters); reactive: the robot is an external neighbour that pushes the humans and is not
  moved by them. Chosen over ``pysocialforce`` (last release 1.1.2 in 2020, needs numba, whose JIT
  compiles for seconds in each process) and written by nobody here: IR-SIM is maintained (2.12),
  MIT, plain NumPy, and its batch evaluates every agent from one snapshot (order-free).

CrowdNav reports in the invisible setting (its Table I, 5 humans): ORCA 0.43 success, 0.57
collision rate; its attention-based SARL near 1.00 / 0.00 — for a robot crossing to its own goal,
not following; the numbers are the anchor, not the same task.

Needs ``pyrvo`` (``pip install atstar[crowd]``) for ORCA and ``ir-sim`` (``atstar[socialforce]``)
for the social force; a scene itself is a plain scenario dict.
"""

from __future__ import annotations

import bisect
import importlib.util
import math
import os
from typing import Any

import numpy as np
import numpy.typing as npt

from .._extras import MissingExtra

__all__ = ["CIRCLE_RADIUS", "CROWD_MODELS", "EVALUATION_INDICES", "HUMAN_RADIUS", "SETTINGS", "Crowd",
           "OrcaCrowd", "SocialForceCrowd", "circle_crossing_scenario", "make_crowd"]

Array = npt.NDArray[np.float64]

#: CrowdNav's circle crossing: the circle's radius (m), the humans' radius (m) and preferred speed (m/s).
CIRCLE_RADIUS = 4.0
HUMAN_RADIUS = 0.3
HUMAN_SPEED = 1.0
#: CrowdNav's discomfort distance (m): no two humans start closer than their radii plus this.
DISCOMFORT = 0.2
#: The robot starts this far (m) behind the followed human.
ROBOT_OFFSET = 1.5
#: The invisible setting's paths are computed at this step (s).
STEP = 0.1
#: Seeds of the circle crossing scenes are this far from every other family's (index n: this + n).
SEED_BASE = 40_000
#: Scene indices kept for the one final evaluation (issue 33 §4): never run during development
#: (benchmarks refuse them, as they refuse indices 200-399 of every family).
EVALUATION_INDICES = range(1000, 2000)
#: The crowd models and the settings.
CROWD_MODELS = ("orca", "social_force")
SETTINGS = ("invisible", "reactive")

#: The robot as the crowd sees it: x, y (m), vx, vy (m/s), radius (m).
RobotState = tuple[float, float, float, float, float]


def _pyrvo() -> Any:
    try:
        import pyrvo
    except ImportError:
        raise MissingExtra("the circle crossing scenes need the pyrvo package (ORCA): "
                           "python -m pip install 'atstar[crowd]'") from None
    return pyrvo


_SFM: list[Any] = []


def _irsim_sfm() -> Any:
    """IR-SIM's ``SocialForceModelBatch``, its module loaded alone (it needs math and NumPy only):
    importing the ``irsim`` package runs its GUI set-up, which switches matplotlib's backend for
    the whole process and prints for each backend it cannot load."""
    if not _SFM:
        spec = importlib.util.find_spec("irsim")  # finds the package without running its __init__
        path = None if spec is None or not spec.submodule_search_locations else \
            os.path.join(list(spec.submodule_search_locations)[0], "lib", "algorithm", "social_force_model.py")
        if path is None or not os.path.isfile(path):
            raise MissingExtra("the social force crowd needs the ir-sim package: "
                               "python -m pip install 'atstar[socialforce]'")
        module_spec = importlib.util.spec_from_file_location("_atstar_irsim_social_force", path)
        assert module_spec is not None and module_spec.loader is not None
        module = importlib.util.module_from_spec(module_spec)
        module_spec.loader.exec_module(module)
        _SFM.append(module.SocialForceModelBatch)
    return _SFM[0]


def _points(value: npt.ArrayLike, name: str) -> Array:
    """``value`` as (n, 2) finite positions (m), or one ValueError naming ``name``."""
    try:
        out = np.array(value, dtype=np.float64)
    except (TypeError, ValueError):
        out = None
    if out is None or out.ndim != 2 or out.shape[1] != 2 or not np.isfinite(out).all():
        raise ValueError(f"{name}: expected finite positions [[x, y], ...] in metres, got {value!r}")
    return out


class Crowd:
    """Humans walking from ``starts`` to ``goals`` ((n, 2), m) at ``speed`` (m/s), bodies of
    ``radius`` (m), stepped online: [`step()`][step] moves every human one step, seeing the robot
    when ``reactive``; [`positions_at()`][positions_at] gives where they were at any time so far
    (linear between steps, as each step moves them in a straight line). A subclass gives the
    model's velocities (`_velocities`)."""

    model = ""

    def __init__(self, starts: npt.ArrayLike, goals: npt.ArrayLike, *, reactive: bool,
                 radius: float = HUMAN_RADIUS, speed: float = HUMAN_SPEED) -> None:
        self.starts, self.goals = _points(starts, "starts"), _points(goals, "goals")
        if len(self.starts) == 0 or self.starts.shape != self.goals.shape:
            raise ValueError(f"goals: expected one goal per start ({len(self.starts)} starts), "
                             f"got {len(self.goals)}")
        for name, v in (("radius", radius), ("speed", speed)):
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not (math.isfinite(v) and v > 0):
                raise ValueError(f"{name}: expected a number > 0, got {v!r}")
        self.reactive, self.radius, self.speed = bool(reactive), float(radius), float(speed)
        self.reset()

    def __len__(self) -> int:
        return len(self.starts)

    def reset(self) -> None:
        """Back to the start (time 0, standing)."""
        self.t = 0.0
        self.positions = self.starts.copy()
        self.velocities = np.zeros_like(self.starts)
        self._times = [0.0]
        self._history = [self.positions.copy()]

    def preferred(self, dt: float) -> Array:
        """Each human's preferred velocity (m/s): toward their goal at ``speed``, slowing to arrive
        within the step, zero there."""
        d = self.goals - self.positions
        dist = np.hypot(d[:, 0], d[:, 1])
        speed = np.minimum(self.speed, dist / dt)
        out: Array = np.where(dist[:, None] > 1e-9, d / np.where(dist > 1e-9, dist, 1.0)[:, None] * speed[:, None],
                              0.0)
        return out

    def step(self, dt: float, robot: RobotState | None = None) -> None:
        """Move every human by one step of ``dt`` s; a reactive crowd sees ``robot`` (its state at the
        step's start), an invisible one never does."""
        if isinstance(dt, bool) or not (isinstance(dt, (int, float)) and math.isfinite(dt) and dt > 0):
            raise ValueError(f"dt: expected a step > 0 (s), got {dt!r}")
        self.positions, self.velocities = self._advance(dt, robot if self.reactive else None)
        self.t += dt
        self._times.append(self.t)
        self._history.append(self.positions.copy())

    def _advance(self, dt: float, robot: RobotState | None) -> tuple[Array, Array]:
        raise NotImplementedError

    def positions_at(self, t: float) -> Array:
        """Every human's position (n, 2) at time ``t`` (s): linear between the steps taken, the start
        before 0 and the last position after the last step."""
        times = self._times
        k = bisect.bisect_right(times, t)
        if k <= 0:
            return self._history[0]
        if k >= len(times):
            return self._history[-1]
        t0, t1 = times[k - 1], times[k]
        w = (t - t0) / (t1 - t0)
        out: Array = self._history[k - 1] * (1.0 - w) + self._history[k] * w
        return out

    def tracks(self, duration: float, dt: float) -> Array:
        """From the start, without a robot: every human's track (n, steps + 1, 3) of (t, x, y) over
        ``duration`` s at steps of ``dt`` s (the invisible setting's paths)."""
        self.reset()
        steps = int(round(duration / dt))
        out = np.zeros((len(self), steps + 1, 3))
        for k in range(steps + 1):
            out[:, k, 0] = k * dt
            out[:, k, 1:] = self.positions
            if k < steps:
                self.step(dt, None)
        return out


class OrcaCrowd(Crowd):
    """ORCA (pyrvo, CrowdNav's parameters: see the module's text); reactive: the robot is one more
    agent, placed where the robot is with the robot's velocity each step."""

    model = "orca"

    def reset(self) -> None:
        super().reset()
        # ORCA (RVO2) holds positions in single precision: the humans start where it holds them
        self.positions = self.starts.astype(np.float32).astype(np.float64)
        self._history = [self.positions.copy()]
        self._sim: Any = None
        self._robot_agent = False

    def _simulator(self, dt: float) -> Any:
        if self._sim is None:
            pyrvo = _pyrvo()
            self._sim = pyrvo.RVOSimulator(dt, 10.0, 10, 5.0, 5.0, self.radius, self.speed)
            for x, y in self.starts.tolist():
                self._sim.add_agent((x, y))
        elif self._sim.get_time_step() != dt:
            self._sim.set_time_step(dt)
        return self._sim

    def _advance(self, dt: float, robot: RobotState | None) -> tuple[Array, Array]:
        sim = self._simulator(dt)
        n = len(self)
        for i, (vx, vy) in enumerate(self.preferred(dt).tolist()):
            sim.set_agent_pref_velocity(i, (vx, vy))
        if robot is not None:
            x, y, vx, vy, r = robot
            if not self._robot_agent:  # agent n: the robot, fast enough never to be clipped
                sim.add_agent((x, y), 10.0, 10, 5.0, 5.0, float(r), 10.0)
                self._robot_agent = True
            sim.set_agent_position(n, (x, y))
            sim.set_agent_velocity(n, (vx, vy))
            sim.set_agent_pref_velocity(n, (vx, vy))
            sim.set_agent_radius(n, float(r))
        sim.do_step()
        pos = np.empty((n, 2))
        vel = np.empty((n, 2))
        for i in range(n):
            p, v = sim.get_agent_position(i), sim.get_agent_velocity(i)
            pos[i] = (p.x, p.y)
            vel[i] = (v.x, v.y)
        return pos, vel


class SocialForceCrowd(Crowd):
    """The social force model as IR-SIM implements it (see the module's text): each step every
    human's velocity from one snapshot of everyone, then a straight move at it; reactive: the
    robot is an external neighbour (pushes, is not moved)."""

    model = "social_force"
    #: IR-SIM's speed cap (m/s): people speed up a little to make way.
    VMAX = 1.5

    def _advance(self, dt: float, robot: RobotState | None) -> tuple[Array, Array]:
        n = len(self)
        states = np.zeros((n, 8))
        states[:, 0:2] = self.positions
        states[:, 2:4] = self.velocities
        states[:, 4] = self.radius
        states[:, 5:7] = self.preferred(dt)
        neighbours = None if robot is None else np.array([robot], dtype=np.float64)
        model = _irsim_sfm()(states, neighbours, None, vmax=self.VMAX, step_time=dt)
        vel: Array = model.cal_vel()
        return self.positions + vel * dt, vel


def make_crowd(model: str, starts: npt.ArrayLike, goals: npt.ArrayLike, *, reactive: bool,
               radius: float = HUMAN_RADIUS, speed: float = HUMAN_SPEED) -> Crowd:
    """A [`Crowd`][Crowd] of ``model`` ("orca" or "social_force")."""
    if model == "orca":
        return OrcaCrowd(starts, goals, reactive=reactive, radius=radius, speed=speed)
    if model == "social_force":
        return SocialForceCrowd(starts, goals, reactive=reactive, radius=radius, speed=speed)
    raise ValueError(f"model: expected one of {', '.join(CROWD_MODELS)}, got {model!r}")


#: Draws of a start before a scene is refused: the circle holds only so many humans at CrowdNav's spacing.
_MAX_TRIES = 100_000


def _starts(rng: np.random.Generator, humans: int) -> list[tuple[float, float]]:
    """CrowdNav's ``generate_circle_crossing_human``: a random angle on the circle, a noise of
    +-v_pref / 2 on each coordinate, redrawn while too close to a start or to a goal already taken
    (another human's goal is minus their start: |p - (-q)| = |p + q|)."""
    out: list[tuple[float, float]] = []
    gap = 2 * HUMAN_RADIUS + DISCOMFORT
    tries = 0
    while len(out) < humans:
        tries += 1
        if tries > _MAX_TRIES:
            raise ValueError(f"humans: {humans} humans do not fit on the circle with CrowdNav's spacing "
                             f"(placed {len(out)} in {_MAX_TRIES} draws); use fewer")
        angle = rng.random() * 2 * math.pi
        px = CIRCLE_RADIUS * math.cos(angle) + (rng.random() - 0.5) * HUMAN_SPEED
        py = CIRCLE_RADIUS * math.sin(angle) + (rng.random() - 0.5) * HUMAN_SPEED
        if all(math.hypot(px - qx, py - qy) >= gap and math.hypot(px + qx, py + qy) >= gap for qx, qy in out):
            out.append((px, py))
    return out


def circle_crossing_scenario(index: int, humans: int = 5, duration: float = 14.0, *,
                             setting: str = "invisible", model: str = "orca") -> dict[str, Any]:
    """Circle crossing scene ``index`` (seeded) with ``humans`` humans, the robot following human 0,
    in ``setting`` ("invisible": tracks computed before the run; "reactive": a ``crowd`` section,
    stepped with the robot) with crowd ``model`` ("orca" or "social_force"); the same starts for
    every setting and model at one index (see the module's text)."""
    if isinstance(index, bool) or not isinstance(index, int) or index < 0:
        raise ValueError(f"index: expected a scene number >= 0, got {index!r}")
    if isinstance(humans, bool) or not isinstance(humans, int) or not 1 <= humans <= 50:
        raise ValueError(f"humans: expected 1 to 50 humans, got {humans!r}")
    if isinstance(duration, bool) or not isinstance(duration, (int, float)) or not 1.0 <= duration <= 120.0:
        raise ValueError(f"duration: expected 1 to 120 s, got {duration!r}")
    if setting not in SETTINGS:
        raise ValueError(f"setting: expected one of {', '.join(SETTINGS)}, got {setting!r}")
    if model not in CROWD_MODELS:
        raise ValueError(f"model: expected one of {', '.join(CROWD_MODELS)}, got {model!r}")
    rng = np.random.default_rng(SEED_BASE + index)
    starts = _starts(rng, humans)
    goals = [(-x, -y) for x, y in starts]
    (sx, sy), (gx, gy) = starts[0], goals[0]
    heading = math.atan2(gy - sy, gx - sx)
    robot = (sx - ROBOT_OFFSET * math.cos(heading), sy - ROBOT_OFFSET * math.sin(heading))
    tag = "" if model == "orca" else "sf-"
    spec: dict[str, Any] = {
        "name": f"circle{humans}-{tag}{index}" if setting == "invisible" else f"circle{humans}-{tag}reactive-{index}",
        "duration": float(duration),
        "robot": {"x": round(robot[0], 4), "y": round(robot[1], 4), "theta": round(heading, 6)},
    }
    if setting == "reactive":
        spec["person"] = {"kind": "crowd"}
        spec["obstacles"] = []
        spec["crowd"] = {"model": model, "starts": [[round(x, 6), round(y, 6)] for x, y in starts],
                         "goals": [[round(x, 6), round(y, 6)] for x, y in goals],
                         "radius": HUMAN_RADIUS, "speed": HUMAN_SPEED}
        return spec
    tracks = make_crowd(model, starts, goals, reactive=False).tracks(duration, STEP)
    spec["person"] = {"kind": "track", "radius": HUMAN_RADIUS, "track": tracks[0].round(4).tolist()}
    spec["obstacles"] = [{"type": "disc", "r": HUMAN_RADIUS, "track": tracks[i].round(4).tolist()}
                         for i in range(1, humans)]
    return spec
