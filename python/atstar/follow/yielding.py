"""The yield stage (docs/contacts.md, issue 30 §2 "Out of the way"): between the controller and the
safety layer, it gets the robot out of the way of a walker who will not avoid it.

    Controller (v, omega) -> Yield (escape or unchanged) -> Safety (limits, check, monitor)

Recorded pedestrians and the invisible crowd never react to the robot: a robot that waits where
it stands is walked into. The safety layer's check only asks whether the robot's *own* motion meets
someone within ``people_time``, so standing still always passes it; once the walker is within reach
no command of its window opens the gap in time. The yield stage looks further ahead and acts
earlier:

- **Threat**: a person (anyone, the followed person too: a person who turns round walks into a
  robot that waits for them) moving at least ``_MOVING`` m/s whose constant-velocity prediction
  comes within ``yield_margin`` of the robot's footprint (its reach, a disc) within
  ``yield_horizon`` s *if the robot stood where it is*, and the desired command, rolled out, does
  not keep ``yield_margin`` clear of every person either.
- **Escape**: every target of a grid of speeds (from ``v_min`` — reversing only as the follower
  allows it — to ``v_max``) and turn rates (``±omega_max``), approached from the current command at
  ``accel_max`` / ``decel_max`` / ``alpha_max`` and then held, is rolled out over the horizon;
  where its path meets an obstacle point (within ``check_margin``; the walkers' own returns, where
  they are now, not counted) or a standing followed person, the robot is taken to stop there. Every
  moving person is predicted at constant velocity, their radius growing by the safety layer's
  ``people_spread``. The target whose least predicted gap to every person over the horizon is largest
  (up to ``yield_margin``; past that, the one nearest the desired command) is taken; ties go to the
  earlier target of the grid (speeds outer, turn rates inner), so the same input gives the same
  escape.
- The escape goes to the safety layer as the desired command and is checked as any desired command
  is (the points, the followed person, every person; the monitor after it). ``SafetyResult.escape``
  (and the simulator's log, column ``escape``) says which motion was taken (`ESCAPES`), "" when the
  stage did not act.

``yield_horizon = 0`` (the default) turns the stage off (the loop as it was); docs/contacts.md gives
what 3 s does on the recorded crowds and the circle crossing (fewer contacts on the first, more on
the second: not the default).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from .config import FollowerConfig
from .footprint import Footprint
from .safety import PredictedPeople

__all__ = ["ESCAPES", "Escape", "Yield"]

Array = npt.NDArray[np.float64]

#: A person moving slower than this (m/s) is not a threat of their own (fixed before any run).
_MOVING = 0.3
#: The escape's motions as the log names them: by the target's speed (forward, back, or turning in
#: place) and turn rate (left, right, straight).
ESCAPES = ("ahead", "ahead left", "ahead right", "turn left", "turn right", "stand", "back", "back left", "back right")
#: Gaps (m) wider than this rank alike: among them the target nearest the desired command is taken.
_CLEAR = 0.5
#: A moving person's own laser returns lie within their radius plus this (m) of their track.
_OWN_RETURNS = 0.1
_V_SAMPLES = 7
_OMEGA_SAMPLES = 9
#: Obstacle points farther than the robot can travel over the horizon plus this (m) are not looked at.
_POINTS_SLACK = 0.5
#: Offsets of the point cells' keys (cells of a few dm: any scan's points fit many times over).
_KEY = 1 << 21


def _within(px: Array, py: Array, points: Array, limit: float) -> npt.NDArray[np.bool_]:
    """Whether each position (px[i], py[i]) has an obstacle point closer than ``limit`` (squared
    distance < limit²): the points bucketed in cells of ``limit``, each position against the points of
    its cell and the eight around it (a nearer point lies in one of them), not against all."""
    hit = np.zeros(len(px), dtype=bool)
    if not len(points) or not len(px):
        return hit
    span = 2 * _KEY
    key = (np.floor(points[:, 0] / limit).astype(np.int64) + _KEY) * span \
        + np.floor(points[:, 1] / limit).astype(np.int64) + _KEY
    order = np.argsort(key, kind="stable")
    skey, sx, sy = key[order], points[order, 0], points[order, 1]
    qx = np.floor(px / limit).astype(np.int64) + _KEY
    qy = np.floor(py / limit).astype(np.int64) + _KEY
    lim2 = limit * limit
    for dx in (-1, 0, 1):
        for dy in (-1, 0, 1):
            k = (qx + dx) * span + qy + dy
            lo = np.searchsorted(skey, k, "left")
            cnt = np.searchsorted(skey, k, "right") - lo
            nz = np.flatnonzero(cnt)
            if not len(nz):
                continue
            c = cnt[nz]
            rep = np.repeat(nz, c)
            j = np.repeat(lo[nz] - (np.cumsum(c) - c), c) + np.arange(int(c.sum()))
            d2 = (px[rep] - sx[j]) ** 2 + (py[rep] - sy[j]) ** 2
            hit[rep[d2 < lim2]] = True
    return hit


def escape_name(v: float, omega: float) -> str:
    """The log's name of the motion toward the target (v, omega) (one of `ESCAPES`)."""
    side = " left" if omega > 1e-9 else " right" if omega < -1e-9 else ""
    if v > 1e-9:
        return "ahead" + side
    if v < -1e-9:
        return "back" + side
    return "turn" + side if side else "stand"


@dataclass(frozen=True)
class Escape:
    """The yield stage's choice: the target ``v`` (m/s), ``omega`` (rad/s) sent on to the safety layer
    as the desired command; ``kind`` (one of `ESCAPES`); ``gap`` the least predicted gap (m) to another
    person over the horizon along it; ``standing_gap`` and ``desired_gap`` the same for standing still
    and for the desired command; ``threats`` the rows of the people given whose prediction reaches
    the robot standing (the walkers escaped)."""

    v: float
    omega: float
    kind: str
    gap: float
    standing_gap: float
    desired_gap: float
    threats: tuple[int, ...] = ()


class Yield:
    """The yield stage with ``config``'s limits, ``yield_horizon`` and ``yield_margin``, for a robot of
    ``footprint`` (taken as the disc of its reach). ``step(...)`` returns an [`Escape`][Escape], or None
    when there is no threat or the desired command keeps clear."""

    def __init__(self, config: FollowerConfig, footprint: Footprint) -> None:
        self.config = cfg = config
        self.reach = footprint.reach
        self.horizon = cfg.yield_horizon
        self.margin = cfg.yield_margin
        steps = int(math.ceil(self.horizon / cfg.check_step - 1e-9))
        self._dt = cfg.check_step
        self._t = np.arange(1, steps + 1) * cfg.check_step  # (T,) the rollout's instants after now
        self._omegas = np.linspace(-cfg.omega_max, cfg.omega_max, _OMEGA_SAMPLES)

    @property
    def enabled(self) -> bool:
        return self.horizon > 0 and len(self._t) > 0

    def _targets(self, v_min: float, desired: tuple[float, float]) -> tuple[Array, Array]:
        """The grid's targets (speeds outer, turn rates inner), then the desired command last."""
        cfg = self.config
        speeds = np.linspace(0.0, cfg.v_max, _V_SAMPLES)
        if v_min < 0:
            speeds = np.concatenate(([v_min], speeds))
        v = np.repeat(speeds, len(self._omegas))
        w = np.tile(self._omegas, len(speeds))
        return np.append(v, float(np.clip(desired[0], v_min, cfg.v_max))), \
            np.append(w, float(np.clip(desired[1], -cfg.omega_max, cfg.omega_max)))

    def _rollout(self, vt: Array, wt: Array, v0: float, w0: float, points: Array,
                 bodies: Array) -> tuple[Array, Array]:
        """The robot's positions (C, T) x, y along each target's motion (ramped at the limits, then held;
        stopped where it first comes within check_margin of an obstacle point, or of a standing
        ``bodies`` row (x, y, radius): the followed person, whom the check lets it come no nearer)."""
        cfg, dt = self.config, self._dt
        c, steps = len(vt), len(self._t)
        xs, ys = np.empty((c, steps)), np.empty((c, steps))
        x, y, th = np.zeros(c), np.zeros(c), np.zeros(c)
        v, w = np.full(c, v0), np.full(c, w0)
        for k in range(steps):
            speeding = (np.sign(vt) == np.sign(v)) & (np.abs(vt) > np.abs(v))
            dv = np.where(speeding, cfg.accel_max, cfg.decel_max) * dt
            v = v + np.clip(vt - v, -dv, dv)
            w = w + np.clip(wt - w, -cfg.alpha_max * dt, cfg.alpha_max * dt)
            mid = th + 0.5 * w * dt
            x = x + v * dt * np.cos(mid)
            y = y + v * dt * np.sin(mid)
            th = th + w * dt
            xs[:, k], ys[:, k] = x, y
        travel = cfg.v_max * self.horizon + self.reach + _POINTS_SLACK
        near = points[np.einsum("ij,ij->i", points, points) < travel * travel] if len(points) else points
        if len(near) or len(bodies):
            limit = self.reach + cfg.check_margin
            blocked = _within(xs.ravel(), ys.ravel(), near, limit).reshape(c, steps)
            for bx, by, br in bodies:
                blocked |= (xs - bx) ** 2 + (ys - by) ** 2 < (limit + br) ** 2
            for i in np.flatnonzero(blocked.any(axis=1)):
                first = int(np.argmax(blocked[i]))
                px, py = (xs[i, first - 1], ys[i, first - 1]) if first > 0 else (0.0, 0.0)
                xs[i, first:], ys[i, first:] = px, py
        return xs, ys

    def step(self, desired: tuple[float, float], current: tuple[float, float], points: Array,
             people: PredictedPeople, v_min: float = 0.0) -> Escape | None:
        """The escape from a walker who will reach the robot where it stands, or None."""
        if not self.enabled or not len(people) or people.xy.shape[1] < 2:
            return None
        p0 = people.xy[:, 0]
        vel = (people.xy[:, 1] - p0) / people.step
        body = people.radius[:, 0]
        moving = np.einsum("ij,ij->i", vel, vel) >= _MOVING * _MOVING
        if not moving.any():
            return None
        t = self._t
        px = p0[:, 0, None] + vel[:, 0, None] * t  # (P, T)
        py = p0[:, 1, None] + vel[:, 1, None] * t
        reach = self.reach + body[:, None]
        standing = np.sqrt(px * px + py * py) - reach  # the gap to each person, the robot standing
        threat = moving & (standing.min(axis=1) < self.margin)
        if not threat.any():
            return None
        # the walkers' own returns are where they are now, not where they will be: not obstacles here
        pts = points
        if len(points):
            r = body[moving][:, None] + _OWN_RETURNS
            own = ((points[None, :, :] - p0[moving][:, None, :]) ** 2).sum(axis=2) < r * r
            pts = points[~own.any(axis=0)]
        f = np.flatnonzero(people.followed & ~moving)
        bodies = np.column_stack((people.xy[f, 0], people.radius[f, 0]))
        vt, wt = self._targets(v_min, desired)
        xs, ys = self._rollout(vt, wt, float(current[0]), float(current[1]), pts, bodies)
        dx = xs[:, None, :] - px[None, :, :]
        dy = ys[:, None, :] - py[None, :, :]
        # the prediction's uncertainty grows as the safety layer's does (its radius over the first step)
        spread = (people.radius[:, 1] - body) / people.step
        grown = reach + spread[:, None] * t
        gaps = (np.sqrt(dx * dx + dy * dy) - grown[None, :, :]).min(axis=(1, 2))  # (C,)
        desired_gap = float(gaps[-1])
        standing_gap = float(standing.min())
        if desired_gap >= self.margin:
            return None
        cfg = self.config
        capped = np.minimum(gaps[:-1], _CLEAR)
        cost = ((vt[:-1] - vt[-1]) / cfg.v_max) ** 2 + ((wt[:-1] - wt[-1]) / cfg.omega_max) ** 2
        order = np.lexsort((np.arange(len(capped)), cost, -capped))
        best = int(order[0])
        v, w = float(vt[best]), float(wt[best])
        return Escape(v, w, escape_name(v, w), float(gaps[best]), standing_gap, desired_gap,
                      tuple(int(i) for i in np.flatnonzero(threat)))
