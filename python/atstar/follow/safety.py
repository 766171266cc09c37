"""The safety layer (docs/algorithm.md §11): the command checked in space and
time against the obstacle points and the predicted people, then a collision
monitor in the style of Nav2's ``collision_monitor``, the last layer before the
wheels.

    desired (v, omega) -> limits (accel, decel, alpha) -> check -> monitor -> sent (v, omega)

Both run in C++ (``atstar._core.SafetyCore``, ``cpp/include/atstar/safety.hpp``).
The people come as arrays ([`PredictedPeople`][PredictedPeople]: positions over time, an
uncertainty radius per time, a flag for the followed person), the obstacles as
points in the robot frame (every laser's and the perception's memory), so the
source of the predictions can change without touching the checks.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
import numpy.typing as npt

from .. import _core
from .config import SAFETY_CHECKS, FollowerConfig
from .footprint import Footprint

__all__ = ["ACTIONS", "PredictedPeople", "Safety", "SafetyResult", "footprint_of"]

Array = npt.NDArray[np.float64]

#: What the monitor did, from none to the hardest: "slowdown" (a body in the slow-down zone),
#: "approach" (the current command's collision too near), "stop" (a body in the stop zone),
#: "emergency" (decel_max could not stop the robot in time: it brakes at emergency_decel).
ACTIONS = ("none", "slowdown", "approach", "stop", "emergency")

_NO_POINTS: Array = np.zeros((0, 2))


@dataclass(frozen=True)
class PredictedPeople:
    """People predicted in the robot frame at times 0, ``step``, 2 ``step``, ... s.

    ``xy`` (n, K, 2) positions (m); ``radius`` (n, K) the body's radius plus
    the prediction's uncertainty (m); ``followed`` (n,) True for the followed
    person (followed at the following distance: the robot only has to be able
    to stop before them; the others are avoided).
    """

    xy: Array
    radius: Array
    followed: npt.NDArray[np.bool_]
    step: float

    @classmethod
    def none(cls, steps: int = 1, step: float = 0.1) -> PredictedPeople:
        return cls(np.zeros((0, steps, 2)), np.zeros((0, steps)), np.zeros(0, dtype=bool), step)

    @classmethod
    def of(cls, xy: Any, radius: Any, followed: Any, step: float) -> PredictedPeople:
        """Checked and converted arrays (the shapes named in the error)."""
        p = np.ascontiguousarray(np.asarray(xy, dtype=np.float64))
        if p.ndim != 3 or p.shape[2] != 2 or p.shape[1] < 1:
            raise ValueError(f"xy: expected an (n, K, 2) array of positions (m), K >= 1, got shape {p.shape}")
        r = np.ascontiguousarray(np.broadcast_to(np.asarray(radius, dtype=np.float64), p.shape[:2]))
        f = np.ascontiguousarray(np.asarray(followed, dtype=bool).reshape(-1))
        if len(f) != len(p):
            raise ValueError(f"followed: expected {len(p)} flags (one per person), got {len(f)}")
        if not (np.isfinite(p).all() and np.isfinite(r).all() and (r >= 0).all()):
            raise ValueError("xy, radius: expected finite positions and radii >= 0")
        if isinstance(step, bool) or not isinstance(step, (int, float)) or not (math.isfinite(step) and step > 0):
            raise ValueError(f"step: expected seconds > 0 between predictions, got {step!r}")
        return cls(p, r, f, float(step))

    def __len__(self) -> int:
        return len(self.xy)


@dataclass(frozen=True)
class SafetyResult:
    """What the safety layer sent and why.

    ``v``, ``omega``: the command sent (m/s, rad/s); ``passed``: the desired
    command (within the limits) passed the check unchanged; ``feasible``: some
    command of the dynamic window met every requirement; ``evaluated``: the
    candidates checked (the desired command, then the window's targets cheapest
    first up to the first safe one; all of them when none is); ``action``: the monitor's (one of `ACTIONS`);
    ``time_to_collision``: of the command the monitor was given (s; inf: none
    within the horizon); ``escape``: the motion the yield stage took out of a walker's way (one
    of `atstar.follow.yielding.ESCAPES`), "" when it did not act (the desired command was the controller's).
    """

    v: float
    omega: float
    passed: bool
    feasible: bool
    evaluated: int
    action: str
    time_to_collision: float
    escape: str = ""


def footprint_of(config: FollowerConfig) -> Footprint:
    """The robot's footprint for the checks: ``config.footprint`` (an [`atstar.follow.Footprint`][atstar.follow.Footprint],
    a disc or a polygon in the base frame) when the config has one, else the disc of ``robot_radius``."""
    return config.footprint if config.footprint is not None else Footprint(config.robot_radius)


class Safety:
    """The check and the monitor with ``config``'s limits and margins.

    ``step(desired, current, points, people, dt, v_min=0.0)``: ``desired``
    (v, omega) from the controller, ``current`` (v, omega) the command sent
    last, ``points`` (k, 2) obstacle points (robot frame, m), ``people`` a
    [`PredictedPeople`][PredictedPeople], ``v_min`` (<= 0) how fast the robot may reverse
    now. Returns a [`SafetyResult`][SafetyResult].
    """

    def __init__(self, config: FollowerConfig | None = None) -> None:
        self.config = cfg = config or FollowerConfig()
        self.footprint = footprint_of(cfg)
        options = _core.SafetyOptions()  # the fields FollowerConfig does not own keep the core's defaults
        options.mode = SAFETY_CHECKS.index(cfg.safety_check)
        options.horizon = cfg.check_horizon
        options.margin = cfg.check_margin
        options.people_margin = cfg.people_margin
        options.people_time = cfg.people_time
        options.reaction = cfg.reaction_time
        options.v_max = cfg.v_max
        options.omega_max = cfg.omega_max
        options.accel_max = cfg.accel_max
        options.decel_max = cfg.decel_max
        options.alpha_max = cfg.alpha_max
        options.emergency_decel = cfg.emergency_decel
        options.stop_margin = cfg.stop_margin
        options.slowdown_margin = cfg.slowdown_margin
        options.slowdown_ratio = cfg.slowdown_ratio
        options.time_before_collision = cfg.time_before_collision
        self._core = _core.SafetyCore(self.footprint.core, options)

    def step(self, desired: tuple[float, float], current: tuple[float, float], points: Array,
             people: PredictedPeople, dt: float, v_min: float = 0.0) -> SafetyResult:
        pts = points if type(points) is np.ndarray and points.dtype == np.float64 and points.ndim == 2 \
            and points.flags.c_contiguous else np.ascontiguousarray(points, dtype=np.float64).reshape(-1, 2)
        v, w, passed, feasible, evaluated, action, ttc = self._core.step(
            float(desired[0]), float(desired[1]), float(current[0]), float(current[1]), float(dt), float(v_min), pts,
            people.xy, people.radius, people.followed, people.step)
        return SafetyResult(v, w, passed, feasible, evaluated, ACTIONS[action], ttc)

    def times(self, v: float, omega: float, points: Array, people: PredictedPeople) -> tuple[float, float]:
        """The command's times before collision (s): with the points and the followed person, with the others."""
        pts = np.ascontiguousarray(points, dtype=np.float64).reshape(-1, 2)
        stop, others = self._core.times(float(v), float(omega), pts, people.xy, people.radius, people.followed,
                                        people.step)
        return stop, others

    def limit(self, desired: tuple[float, float], current: tuple[float, float], dt: float,
              v_min: float = 0.0) -> tuple[float, float]:
        """The desired command within accel_max / decel_max / alpha_max of the current one, and the speed limits."""
        v, w = self._core.limit(float(desired[0]), float(desired[1]), float(current[0]), float(current[1]), float(dt),
                                float(v_min))
        return v, w
