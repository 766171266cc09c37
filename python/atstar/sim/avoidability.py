"""Every counted contact labelled, after the run (outside the timed loop; issue 30 §3): by its cause
and by whether some admissible motion of the robot would have kept clear of every body.

Cause ([`cause()`][cause]), the first of these that holds:

- ``appeared``: the body entered the world less than
  [`APPEARED`][atstar.sim.contacts.APPEARED] s before the contact (not counted);
- ``drove into``: the contact's "at fault" label (the robot's own motion over the last cycle closed
  in on the body, held where it is; [`atstar.sim.contacts`][atstar.sim.contacts]);
- ``struck while stopped``: the robot's speed at the onset under [`STOPPED`][STOPPED] m/s;
- ``struck while driving``: the rest (the robot moving, its motion not closing in).

Avoidable ([`avoidability()`][avoidability]): from the robot's state (pose, speed, turn rate)
[`BEFORE`][BEFORE] s before the onset (the run's start, if later), a search over the robot's
commands, knowing the true motion of every body (the world's tracks, the followed person's logged
positions), for one that keeps every body clear of the robot's disc from then to
[`AFTER`][AFTER] s after the onset (the run's end, if earlier). Kept clear to the onset alone
would call a contact avoidable that a motion only put off by a cycle; [`AFTER`][AFTER] is the
safety check's horizon (``check_horizon``).

The commands are held for a cycle (``dt``, as the simulator applies them) and chosen every
[`PERIOD`][PERIOD] s: a target (v, omega) of a grid ([`V_STEPS`][V_STEPS] speeds from
``-backoff_speed`` (the loop's reverse limit) to ``v_max``, [`OMEGA_STEPS`][OMEGA_STEPS] turn rates
over +-``omega_max``), approached from cycle to cycle within ``accel_max`` / ``decel_max`` (the
speed's magnitude rising / falling) and ``alpha_max``. A beam search keeps the [`BEAM`][BEAM]
partial motions with the widest least gap so far (one per cell of 5 cm, 15°, 0.1 m/s, 0.25 rad/s
of the robot's state), each checked at [`SUBSTEPS`][SUBSTEPS] straight pieces a cycle against
the discs (closest approach exact on a piece) and at the pieces' ends against the static bodies.
A motion that keeps clear is then checked again by [`Contacts`][atstar.sim.contacts.Contacts],
the run's own swept count, and is the answer only if it finds no contact either.

"Not avoidable" means that this search found no such motion: not avoidable *at this resolution*
(a finer grid or a wider beam might find one). A body the robot already overlapped at the start of
the window is not asked about (no motion keeps it clear). The robot's body is its disc
(``robot_radius``, or a disc footprint's radius); a polygon footprint is refused.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
import numpy.typing as npt

from ..follow import FollowerConfig
from ..frames import STRAIGHT_OMEGA, arc_pose
from .contacts import Contact, Contacts, _closest

__all__ = ["AFTER", "BEAM", "BEFORE", "CAUSES", "OMEGA_STEPS", "PERIOD", "STOPPED", "SUBSTEPS", "V_STEPS",
           "Avoidance", "Label", "avoidability", "cause", "label_contacts"]

Array = npt.NDArray[np.float64]

#: The causes, in the order they are tested.
CAUSES = ("appeared", "drove into", "struck while stopped", "struck while driving")
#: Under this speed (m/s) at the onset the robot is taken as stopped (fixed before any run was labelled).
STOPPED = 0.05
#: The window begins this long (s) before the onset ...
BEFORE = 2.0
#: ... and ends this long (s) after it.
AFTER = 2.0
#: A new target command every this many seconds (rounded to whole cycles).
PERIOD = 0.3
#: Target speeds, -backoff_speed .. v_max, and turn rates, -omega_max .. omega_max.
V_STEPS = 7
OMEGA_STEPS = 7
#: Partial motions kept from one decision to the next.
BEAM = 64
#: Straight pieces per cycle in the search's check.
SUBSTEPS = 4
#: The beam's cells: no two kept motions whose state (x, y, yaw, v, omega) falls in one cell.
_CELL = np.array([0.05, 0.05, math.radians(15.0), 0.1, 0.25])


@dataclass(frozen=True)
class Avoidance:
    """The answer for one contact: ``avoidable``; the window searched (``start``, ``end``, s);
    ``commands``, the motion found ((v, omega) per cycle from ``start``; empty when none was);
    ``least_gap``, the found motion's least surface gap (m) to any body over the window (when none
    was found: the widest least gap of the motions that lasted longest); ``lasted``, how long (s)
    from ``start`` the best motion kept clear; ``searched``, the partial motions checked."""

    avoidable: bool
    start: float
    end: float
    commands: tuple[tuple[float, float], ...]
    least_gap: float
    lasted: float
    searched: int


@dataclass(frozen=True)
class Label:
    """A counted contact with its [`cause`][cause] and [`Avoidance`][Avoidance]."""

    contact: Contact
    cause: str
    avoidance: Avoidance

    @property
    def avoidable(self) -> bool:
        return self.avoidance.avoidable


def cause(contact: Contact, stopped: float = STOPPED) -> str:
    """The contact's cause, one of `CAUSES` (see the module's docstring)."""
    if contact.appeared:
        return "appeared"
    if contact.at_fault:
        return "drove into"
    if abs(contact.speed) < stopped:
        return "struck while stopped"
    return "struck while driving"


def label_contacts(run: Any, config: FollowerConfig | None = None, dt: float | None = None) -> list[Label]:
    """Every counted contact of ``run`` (a [`RunResult`][atstar.sim.RunResult]) with its cause and
    avoidability. ``config`` and ``dt``: the run's (by default ``run.config``)."""
    follower, step = _config(run, config, dt)
    return [Label(c, cause(c), avoidability(run, c, follower, step)) for c in run.contacts if not c.appeared]


def _config(run: Any, config: FollowerConfig | None, dt: float | None) -> tuple[FollowerConfig, float]:
    sim_cfg = getattr(run, "config", None)
    if config is None:
        if sim_cfg is None:
            raise ValueError("config: the run carries no config; pass the run's FollowerConfig")
        config = sim_cfg.follower
    if dt is None:
        dt = sim_cfg.dt if sim_cfg is not None else float(np.median(np.diff(run.log["t"])))
    if not isinstance(config, FollowerConfig):
        raise TypeError(f"config: expected a FollowerConfig, got {type(config).__name__}")
    if not (isinstance(dt, (int, float)) and math.isfinite(dt) and dt > 0):
        raise ValueError(f"dt: expected a finite value > 0, got {dt!r}")
    return config, float(dt)


def avoidability(run: Any, contact: Contact, config: FollowerConfig | None = None, dt: float | None = None, *,
                 before: float = BEFORE, after: float = AFTER, period: float = PERIOD, beam: int = BEAM,
                 v_steps: int = V_STEPS, omega_steps: int = OMEGA_STEPS) -> Avoidance:
    """Whether some admissible motion of the robot from ``before`` s before ``contact``'s onset would
    have kept every body clear until ``after`` s after it (see the module's docstring).
    ``run``: the [`RunResult`][atstar.sim.RunResult] the contact is of; ``config`` and ``dt``: the
    run's (by default ``run.config``)."""
    config, dt = _config(run, config, dt)
    for name, value in (("before", before), ("after", after), ("period", period)):
        if not (isinstance(value, (int, float)) and math.isfinite(value) and value >= 0):
            raise ValueError(f"{name}: expected a finite value >= 0, got {value!r}")
    for name, n, lowest in (("beam", beam, 1), ("v_steps", v_steps, 2), ("omega_steps", omega_steps, 2)):
        if isinstance(n, bool) or not isinstance(n, int) or n < lowest:
            raise ValueError(f"{name}: expected a whole number >= {lowest}, got {n!r}")
    fp = config.footprint
    if fp is not None and fp.polygon is not None:
        raise ValueError("config.footprint: a polygon footprint is not searched (the robot's disc only)")
    radius = float(fp.radius) if fp is not None and fp.radius is not None else config.robot_radius
    log = run.log
    t_log = np.asarray(log["t"], dtype=float)
    n_log = len(t_log)
    k0 = max(0, int(math.floor((contact.t - before) / dt + 1e-9)))
    k0 = min(k0, n_log - 1)
    k_end = min(n_log, int(math.ceil((contact.t + after) / dt - 1e-9)))  # cycles k0 .. k_end - 1
    cycles = max(1, k_end - k0)
    start = float(t_log[k0])
    pose0 = (float(log["robot_x"][k0]), float(log["robot_y"][k0]), float(log["robot_theta"][k0]))
    v0 = float(log["v_applied"][k0 - 1]) if k0 > 0 else 0.0
    w0 = float(log["omega_applied"][k0 - 1]) if k0 > 0 else 0.0
    person = np.column_stack([log["person_x"], log["person_y"]]).astype(float)
    bodies = _Bodies(run.world, person, t_log, dt, radius)
    bodies.exclude_touching(start, pose0)
    every = max(1, int(round(period / dt)))
    vs = np.linspace(-config.backoff_speed, config.v_max, v_steps)
    ws = np.linspace(-config.omega_max, config.omega_max, omega_steps)
    targets = np.array([(a, b) for a in vs for b in ws])  # (T, 2)
    # the beam: state (x, y, yaw, v, omega), least gap so far, commands so far
    states = np.array([[*pose0, v0, w0]])
    least = np.array([math.inf])
    history = np.zeros((1, 0, 2))
    searched = 0
    best: tuple[float, float, Array] = (0.0, -math.inf, np.zeros((0, 2)))  # lasted, gap, commands
    k = 0
    while k < cycles and len(states):
        m = min(every, cycles - k)
        n = len(states)
        # every beam member x every target, m cycles of approach
        st = np.repeat(states, len(targets), axis=0)
        tg = np.tile(targets, (n, 1))
        parent = np.repeat(np.arange(n), len(targets))
        cmds = np.zeros((len(st), m, 2))
        xs = np.zeros((len(st), m * SUBSTEPS + 1, 2))
        xs[:, 0] = st[:, :2]
        for j in range(m):
            v, w = _limit(config, dt, tg[:, 0], tg[:, 1], st[:, 3], st[:, 4])
            cmds[:, j, 0], cmds[:, j, 1] = v, w
            taus: Array = np.arange(1, SUBSTEPS + 1, dtype=np.float64) * (dt / SUBSTEPS)
            px, py, pt = _arcs(v[:, None], w[:, None], taus[None, :], st[:, 0:1], st[:, 1:2], st[:, 2:3])
            xs[:, j * SUBSTEPS + 1:(j + 1) * SUBSTEPS + 1, 0] = px
            xs[:, j * SUBSTEPS + 1:(j + 1) * SUBSTEPS + 1, 1] = py
            st = np.column_stack([px[:, -1], py[:, -1], pt[:, -1], v, w])
        # the same commands from one parent give the same motion: keep the first of each
        _, first = np.unique(np.column_stack([parent, cmds.reshape(len(st), -1)]).round(9), axis=0,
                             return_index=True)
        keep = np.sort(first)
        st, cmds, xs, parent = st[keep], cmds[keep], xs[keep], parent[keep]
        searched += len(st)
        t0 = start + k * dt
        times = t0 + np.arange(m * SUBSTEPS + 1) * (dt / SUBSTEPS)
        gap_pieces = bodies.gaps(xs, times)  # (N, m * S): least surface gap on each piece
        hit = gap_pieces <= 0.0
        clear = ~hit.any(axis=1)
        gap = np.minimum(least[parent], gap_pieces.min(axis=1))
        hist = np.concatenate([history[parent], cmds], axis=1)
        # the longest-lasting motion so far, for the answer when nothing keeps clear
        first_hit = np.where(hit.any(axis=1), hit.argmax(axis=1), m * SUBSTEPS)
        lasted = (k * SUBSTEPS + first_hit) * (dt / SUBSTEPS)
        i = int(np.lexsort((-gap, -lasted))[0])
        if (lasted[i], gap[i]) > best[:2]:
            best = (float(lasted[i]), float(gap[i]), hist[i])
        k += m
        if k >= cycles:
            for i in np.nonzero(clear)[0][np.argsort(-gap[clear], kind="stable")]:
                if _verified(run.world, person, t_log, dt, radius, pose0, k0, hist[i], bodies):
                    return Avoidance(True, start, start + cycles * dt, tuple(map(tuple, hist[i].tolist())),
                                     float(gap[i]), cycles * dt, searched)
            break
        st, gap, hist = st[clear], gap[clear], hist[clear]
        order = np.argsort(-gap, kind="stable")
        cell = np.floor(st[order] / _CELL).astype(np.int64)
        _, uniq = np.unique(cell, axis=0, return_index=True)
        kept = order[np.sort(uniq)]
        # ranked by what lies ahead as well: the least gap so far and along the best of a few ways on
        ahead = _ahead(config, dt, bodies, st[kept], start + k * dt, cycles - k)
        score = np.minimum(gap[kept], ahead)
        chosen = kept[np.argsort(-score, kind="stable")[:beam]]
        states, least, history = st[chosen], gap[chosen], hist[chosen]
    return Avoidance(False, start, start + cycles * dt, (), best[1], best[0], searched)


def _ahead(cfg: FollowerConfig, dt: float, bodies: _Bodies, states: Array, t0: float, cycles: int) -> Array:
    """For each state (x, y, yaw, v, omega) at ``t0``: the widest least gap (m) over the ``cycles``
    left of three ways on (holding the command, braking to a stop, backing off), checked at the
    cycles' ends (a ranking of the beam, not a check)."""
    if cycles <= 0 or not len(states):
        return np.full(len(states), np.inf)
    best = np.full(len(states), -np.inf)
    n = len(states)
    times = t0 + np.arange(cycles + 1) * dt
    for way in ("hold", "stop", "back"):
        st = states.copy()
        xs = np.zeros((n, cycles + 1, 2))
        xs[:, 0] = st[:, :2]
        for j in range(cycles):
            if way == "hold":
                v, w = st[:, 3], st[:, 4]
            else:
                target = np.zeros(n) if way == "stop" else np.full(n, -cfg.backoff_speed)
                v, w = _limit(cfg, dt, target, np.zeros(n), st[:, 3], st[:, 4])
            px, py, pt = _arcs(v, w, np.full(n, dt), st[:, 0], st[:, 1], st[:, 2])
            st = np.column_stack([px, py, pt, v, w])
            xs[:, j + 1] = st[:, :2]
        best = np.maximum(best, bodies.gaps(xs, times).min(axis=1))
    return best


def _arcs(v: Array, w: Array, t: Array, x0: Array, y0: Array, th0: Array) -> tuple[Array, Array, Array]:
    """[`arc_pose`][atstar.frames.arc_pose] for arrays of commands and starts (broadcast)."""
    turning = np.abs(w) > STRAIGHT_OMEGA
    safe_w = np.where(turning, w, 1.0)
    th = th0 + w * t
    r = v / safe_w
    x = np.where(turning, x0 + r * (np.sin(th) - np.sin(th0)), x0 + v * t * np.cos(th0))
    y = np.where(turning, y0 - r * (np.cos(th) - np.cos(th0)), y0 + v * t * np.sin(th0))
    return x, y, th


def _limit(cfg: FollowerConfig, dt: float, v: Array, w: Array, v0: Array, w0: Array) -> tuple[Array, Array]:
    """The targets (v, w) approached from (v0, w0) over one cycle within the limits: the speed's
    magnitude rising at accel_max at most, falling at decel_max (through 0: falling, then rising
    for the rest of the cycle), the turn rate changing at alpha_max; speed in [-backoff_speed, v_max]."""
    fwd = v0 >= 0
    hi_f = v0 + cfg.accel_max * dt
    lo_f = np.where(v0 > cfg.decel_max * dt, v0 - cfg.decel_max * dt,
                    -cfg.accel_max * (dt - v0 / cfg.decel_max))
    lo_b = v0 - cfg.accel_max * dt
    hi_b = np.where(-v0 > cfg.decel_max * dt, v0 + cfg.decel_max * dt,
                    cfg.accel_max * (dt + v0 / cfg.decel_max))
    lo, hi = np.where(fwd, lo_f, lo_b), np.where(fwd, hi_f, hi_b)
    lo, hi = np.maximum(lo, -cfg.backoff_speed), np.minimum(hi, cfg.v_max)
    vv = np.clip(v, lo, np.maximum(lo, hi))
    ww = np.clip(w, np.maximum(w0 - cfg.alpha_max * dt, -cfg.omega_max),
                 np.minimum(w0 + cfg.alpha_max * dt, cfg.omega_max))
    return vv, ww


class _Bodies:
    """The run's bodies as the search checks them: discs (the world's tracks), the followed person
    (the logged positions, straight between cycles), static polygons and the map's walls."""

    def __init__(self, world: Any, person: Array, t_log: Array, dt: float, radius: float) -> None:
        self.world, self.person, self.t_log, self.dt, self.radius = world, person, t_log, dt, radius
        table = world.disc_arrays() if world.discs else None
        self.disc_r = np.zeros(0) if table is None else np.asarray(table.radius, dtype=float)
        self.skip_discs = np.zeros(len(self.disc_r), dtype=bool)
        self.skip_person = False
        self.person_r = float(world.person.radius)
        self.polygons = [np.asarray(p.points, dtype=float) for p in world.polygons]
        self.skip_polygons = np.zeros(len(self.polygons), dtype=bool)
        self.skip_map = False

    def person_at(self, t: Array) -> Array:
        """The followed person's position at each time (linear between the logged cycles)."""
        f = np.clip((t - self.t_log[0]) / self.dt, 0.0, len(self.t_log) - 1)
        i = np.minimum(np.floor(f).astype(int), len(self.t_log) - 2) if len(self.t_log) > 1 else np.zeros_like(f, int)
        w = (f - i)[:, None]
        if len(self.t_log) == 1:
            return np.repeat(self.person[:1], len(t), axis=0)
        return self.person[i] * (1 - w) + self.person[i + 1] * w

    def exclude_touching(self, t: float, pose: tuple[float, float, float]) -> None:
        """Bodies the robot already overlaps at ``t`` are not asked about."""
        xy = np.array([[[pose[0], pose[1]], [pose[0], pose[1]]]])
        g = self.gaps(xy, np.array([t, t]), each=True)
        for key, gap in g.items():
            if gap[0, 0] <= 0.0:
                kind, i = key
                if kind == "disc":
                    self.skip_discs[i] = True
                elif kind == "person":
                    self.skip_person = True
                elif kind == "polygon":
                    self.skip_polygons[i] = True
                else:
                    self.skip_map = True

    def gaps(self, xs: Array, times: Array, each: bool = False) -> Any:
        """The least surface gap (m) of the robot's disc on each straight piece between its positions
        ``xs`` (N, P + 1, 2) at ``times`` (P + 1): (N, P); ``each``: per body, {(kind, i): (N, P)}."""
        out: dict[tuple[str, int], Array] = {}
        r = self.radius
        a, b = xs[:, :-1], xs[:, 1:]
        if len(self.disc_r):
            states = [self.world.disc_states(float(t)) for t in times]
            c = np.stack([s[0] for s in states])  # (P + 1, D, 2)
            on = np.stack([s[1] for s in states])
            lo, hi = xs.reshape(-1, 2).min(axis=0), xs.reshape(-1, 2).max(axis=0)
            cmin, cmax = c.min(axis=0), c.max(axis=0)
            reach = r + self.disc_r + 0.5
            near = np.nonzero(on.any(axis=0) & ~self.skip_discs & (cmin[:, 0] - reach <= hi[0]) &
                              (cmax[:, 0] + reach >= lo[0]) & (cmin[:, 1] - reach <= hi[1]) &
                              (cmax[:, 1] + reach >= lo[1]))[0]
            if len(near):
                d, _ = _closest(a[:, :, None], b[:, :, None], c[None, :-1, near], c[None, 1:, near])  # (N, P, k)
                present = (on[:-1, near] | on[1:, near])[None]
                d = np.where(present, d - self.disc_r[near] - r, np.inf)
                if each:
                    for j, disc in enumerate(near):
                        out[("disc", int(disc))] = d[:, :, j]
                else:
                    out[("disc", -1)] = d.min(axis=2)
        if not self.skip_person:
            p = self.person_at(times)
            d, _ = _closest(a, b, p[None, :-1], p[None, 1:])
            out[("person", 0)] = d - self.person_r - r
        ends = b.reshape(-1, 2)
        for i, poly in enumerate(self.polygons):
            if self.skip_polygons[i]:
                continue
            pmin, pmax = poly.min(axis=0) - r - 0.5, poly.max(axis=0) + r + 0.5
            box = (ends[:, 0] >= pmin[0]) & (ends[:, 0] <= pmax[0]) & (ends[:, 1] >= pmin[1]) & (ends[:, 1] <= pmax[1])
            if not box.any():
                continue
            g = np.full(len(ends), np.inf)
            g[box] = _polygon_distance(poly, ends[box]) - r
            out[("polygon", i)] = g.reshape(b.shape[:2])
        if self.world.map is not None and not self.skip_map:
            m = self.world.map
            out[("map", 0)] = np.array([m.clearance(float(x), float(y)) for x, y in ends]).reshape(b.shape[:2]) - r
        if each:
            return out
        if not out:
            return np.full(b.shape[:2], np.inf)
        return np.minimum.reduce(list(out.values()))


def _polygon_distance(poly: Array, points: Array) -> Array:
    from .world import polygon_distance

    return polygon_distance(poly, points)


def _verified(world: Any, person: Array, t_log: Array, dt: float, radius: float, pose0: tuple[float, float, float],
              k0: int, commands: Array, bodies: _Bodies) -> bool:
    """The motion checked by the run's own swept count ([`Contacts`][atstar.sim.contacts.Contacts]):
    no contact begins with any body the search asks about."""
    counter = Contacts(world, radius, dt)
    pose = pose0
    n = len(t_log)
    # bodies already overlapped at the start: the counter sees them as touching (not as a new contact)
    start_xy = np.array([[[pose0[0], pose0[1]], [pose0[0], pose0[1]]]])
    counter.touching([key for key, g in bodies.gaps(start_xy, np.array([t_log[k0]] * 2), each=True).items()
                      if g[0, 0] <= 0.0])
    counter.touching([("disc", int(i)) for i in np.nonzero(bodies.skip_discs)[0]] +
                     ([("person", 0)] if bodies.skip_person else []) +
                     [("polygon", int(i)) for i in np.nonzero(bodies.skip_polygons)[0]] +
                     ([("map", 0)] if bodies.skip_map else []))
    for j, (v, w) in enumerate(commands):
        k = k0 + j
        p0 = person[min(k, n - 1)]
        p1 = person[min(k + 1, n - 1)]
        t0 = float(t_log[0] + k * dt)
        new = counter.step(t0, pose, float(v), float(w), (float(p0[0]), float(p0[1])), (float(p1[0]), float(p1[1])))
        if any(_asked(c, bodies) for c in new):
            return False
        x, y, th = arc_pose(float(v), float(w), dt, pose)
        pose = (float(x), float(y), float(th))
    return True


def _asked(c: Contact, bodies: _Bodies) -> bool:
    if c.kind == "disc":
        return not bool(bodies.skip_discs[c.index])
    if c.kind == "person":
        return not bodies.skip_person
    if c.kind == "polygon":
        return not bool(bodies.skip_polygons[c.index])
    return not bodies.skip_map
