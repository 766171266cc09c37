"""People as a laser at knee height sees them: two legs swinging with the gait
(issue 24). The body disc stays for contacts and for the camera; only the
laser's casting uses the legs.

Each person (the followed one and every disc that is a person) is two leg
discs of ``leg_radius``, ``leg_spacing`` apart side by side (centre to
centre), which swing fore and aft in antiphase: at gait phase ``phi`` each is
``A / 2 sin(phi)`` ahead of (or behind) the body's centre along the walking
direction, so the legs are ``A`` apart at mid-stride (double support, twice a
stride) and pass each other between. The phase advances by ``2 pi`` per stride
length walked; stride length from walking speed is Alexander's (1976)
``lambda = 2.3 h (v^2 / (g h))^0.3`` for hip height ``h``; the legs are
straight from hip to foot at double support, so at the scan plane's height
``z`` they are a step (half a stride) times ``1 - z / h`` apart. Standing
(speed 0) the stride is 0: the legs stand together, side by side. Defaults
and their sources: docs/sensors.md.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
import numpy.typing as npt

if TYPE_CHECKING:
    from .world import World

__all__ = ["GRAVITY", "PEOPLE_MODELS", "Gait", "PeopleModel"]

Array = npt.NDArray[np.float64]

#: m/s², for the Froude number of Alexander's stride-length relation.
GRAVITY = 9.81
#: How the laser sees people.
PEOPLE_MODELS = ("legs", "disc")
#: Below this speed (m/s) a person stands: their walking direction is kept.
_STANDING = 0.05


@dataclass(frozen=True)
class PeopleModel:
    """How the lasers see people (the scenario's ``people`` section).

    ``model``: "legs" (two leg discs with a gait) or "disc" (the body disc, as the camera and
    the contacts see them). ``leg_radius`` (m), ``leg_spacing`` (side by side, centre to
    centre, m), ``hip_height`` (m, for the stride length) and ``scan_height`` (m, the height
    at which the lasers cut the legs).
    """

    model: str = "legs"
    leg_radius: float = 0.07
    leg_spacing: float = 0.20
    hip_height: float = 0.90
    scan_height: float = 0.48

    def __post_init__(self) -> None:
        if self.model not in PEOPLE_MODELS:
            raise ValueError(f"model: expected one of {', '.join(PEOPLE_MODELS)}, got {self.model!r}")
        for name in ("leg_radius", "leg_spacing", "hip_height"):
            v = getattr(self, name)
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not (math.isfinite(v) and v > 0):
                raise ValueError(f"{name}: expected a finite length > 0 (m), got {v!r}")
        z = self.scan_height
        if isinstance(z, bool) or not isinstance(z, (int, float)) or not (math.isfinite(z) and 0 <= z < self.hip_height):
            raise ValueError(f"scan_height: expected a height in [0, hip_height {self.hip_height}) m, got {z!r}")

    def stride(self, speed: Array | float) -> Array:
        """Stride length (m, two steps) at walking ``speed`` (m/s): Alexander (1976)."""
        v = np.asarray(speed, dtype=np.float64)
        h = self.hip_height
        out: Array = 2.3 * h * (v * v / (GRAVITY * h)) ** 0.3
        return out

    def separation(self, speed: Array | float) -> Array:
        """How far apart (m) the legs are fore and aft at mid-stride, at the scan's height."""
        out: Array = 0.5 * self.stride(speed) * (1.0 - self.scan_height / self.hip_height)
        return out


class Gait:
    """The legs of every person of one world: the followed person first, then each disc that is
    a person ([`atstar.sim.world.Disc.is_person`][atstar.sim.world.Disc.is_person]), in the order of ``World.discs``.

    [`reset()`][reset] draws each person's initial phase and (for one who never walks) facing from
    its own random stream; [`advance()`][advance] moves the phases on by the distance each person
    walked over a step; [`circles()`][circles] gives the laser's discs at the world's time.
    """

    def __init__(self, model: PeopleModel, world: World) -> None:
        self.model = model
        table = world.disc_arrays() if world.discs else None
        self._people = np.nonzero(table.person)[0] if table is not None else np.zeros(0, dtype=np.intp)
        others = np.nonzero(~table.person)[0] if table is not None else np.zeros(0, dtype=np.intp)
        # the discs that are not people: static ones are fixed rows, moving ones are placed each time
        static = table.static[others] if table is not None else np.zeros(0, dtype=bool)
        self._fixed = np.array([[world.discs[i].x, world.discs[i].y, world.discs[i].r] for i in others[static]],
                               dtype=np.float64).reshape(-1, 3)
        self._moving = others[~static]
        m = 1 + len(self._people)
        self._rows = np.empty((2 * m, 3))  # the legs: (left, right) of each person in turn, (x, y, r)
        self._rows[:, 2] = model.leg_radius
        self._present = np.ones(2 * m, dtype=bool)  # which rows are of people present now
        self.phase = np.zeros(m)
        self.heading = np.zeros(m)
        self.speed = np.zeros(m)
        self.reset(np.random.default_rng(0), world)

    def reset(self, rng: np.random.Generator, world: World) -> None:
        """A new run: phases uniform over the cycle, facings uniform (kept until a person walks)."""
        m = len(self.phase)
        self.phase = rng.uniform(0.0, 2.0 * math.pi, m)
        self.heading = rng.uniform(-math.pi, math.pi, m)
        self.speed = np.zeros(m)
        self._xy = self._positions(world, world.t)
        self._place(world)

    def _positions(self, world: World, t: float) -> Array:
        p = world.person
        xy = np.empty((len(self.phase), 2))
        xy[0] = (p.x, p.y)
        if len(self._people):
            states, _ = world.disc_states(t)
            xy[1:] = states[self._people]
        return xy

    def advance(self, world: World, dt: float) -> None:
        """After the world has stepped by ``dt``: each person's speed, walking direction and phase."""
        xy = self._positions(world, world.t)
        d = xy - self._xy
        dist = np.hypot(d[:, 0], d[:, 1])
        self.speed = dist / dt
        walking = self.speed > _STANDING
        stride = self.model.stride(self.speed)
        self.heading = np.where(walking, np.arctan2(d[:, 1], d[:, 0]), self.heading)
        turned = self.phase + 2.0 * math.pi * dist / np.where(walking, stride, 1.0)
        self.phase = np.where(walking, np.mod(turned, 2.0 * math.pi), self.phase)
        self._xy = xy
        self._place(world, stride)

    def _place(self, world: World, stride: Array | None = None) -> None:
        """The legs now, and the laser's discs (computed once a step: every laser takes them)."""
        xy = self._xy
        if stride is None:
            stride = self.model.stride(self.speed)
        # each leg half the separation (a step x (1 - z / h)) ahead or behind, the step half the stride
        fore = (0.25 * (1.0 - self.model.scan_height / self.model.hip_height)) * stride * np.sin(self.phase)
        c, s = np.cos(self.heading), np.sin(self.heading)
        side = 0.5 * self.model.leg_spacing
        ox, oy = fore * c - side * s, fore * s + side * c  # the left leg's offset; the right's is minus it
        rows = self._rows
        rows[0::2, 0], rows[0::2, 1] = xy[:, 0] + ox, xy[:, 1] + oy
        rows[1::2, 0], rows[1::2, 1] = xy[:, 0] - ox, xy[:, 1] - oy
        if not (len(self._people) or len(self._moving)):
            self._circles = (world.t, np.vstack([self._fixed, rows]) if len(self._fixed) else rows.copy())
            return
        states, on = world.disc_states(world.t)
        parts = [self._fixed] if len(self._fixed) else []
        if len(self._moving):
            keep = self._moving[on[self._moving]]
            parts.append(np.column_stack([states[keep], world.disc_arrays().radius[keep]]))
        present = self._present
        present[2:] = np.repeat(on[self._people], 2)
        parts.append(rows[present])
        self._circles = (world.t, np.ascontiguousarray(np.vstack(parts)) if len(parts) > 1 else parts[0])

    def legs(self, world: World) -> tuple[Array, npt.NDArray[np.bool_]]:
        """Every person's two leg centres ((m, 2, 2): person, left / right, x / y) now, and whether
        each person is present (the followed person always is)."""
        if self._circles[0] != world.t:
            self._place(world)
        present = np.ones(len(self._xy), dtype=bool)
        if len(self._people):
            _, on = world.disc_states(world.t)
            present[1:] = on[self._people]
        return self._rows[:, :2].reshape(-1, 2, 2).copy(), present

    def circles(self, world: World) -> Array:
        """The laser's discs at the world's time: the discs that are not people (their bodies, present
        now), then two leg discs per person present (the followed person's first)."""
        if self._circles[0] != world.t:  # the world's time was set by hand: place the legs for it
            self._place(world)
        out: Array = self._circles[1]
        return out
