"""Contacts, counted as the field counts them (ALGORITHM.md §10-11): every contact
of the robot's body with any body, tested over each cycle's motion (the robot
on its arc, every body on its own path), not only at the cycle instants.

A contact begins when the robot's disc starts to overlap a body it did not
overlap; it is one event however long it lasts. A body that entered the world
less than [`APPEARED`][APPEARED] seconds before the contact (a pedestrian who walks
into the recorded data on top of the robot) is counted apart, in
``appeared``. Each event also carries the secondary "at fault" label: the
robot's own motion over the last cycle brought it closer to the body, the body
held where it is at the contact.

Bodies: each static polygon, each disc (static, moving or tracked: pedestrians
are discs), the followed person, and the map's walls as one body.

The robot's body is its disc of ``radius``, or the footprint given
([`atstar.follow.Footprint`][atstar.follow.Footprint]: a disc of its radius, or a polygon). A
polygon turns with the robot on its arc: its gap to each body is taken at
instants along the cycle no more than 1 cm of travel apart for any point of
the robot or of a body (bodies within a cycle moving straight between its
start and end), each exact at its instant; a contact is a gap of 0 or less
there (a graze of less than about 5 mm between two instants can be missed).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
import numpy.typing as npt

from .. import _core
from ..follow.footprint import Footprint
from ..frames import arc_pose

__all__ = ["APPEARED", "MOVING", "SUBSTEPS", "Contact", "Contacts"]

Array = npt.NDArray[np.float64]

#: A body that entered the world less than this (s) before a contact is counted apart.
APPEARED = 0.5
#: At fault: the robot's own last cycle of motion closed in on the body by more than this speed (m/s) x dt.
MOVING = 0.01
#: Each cycle's motion is split into this many pieces, each linear for the robot and for every body
#: (the robot's arc is sampled exactly at their ends); within a piece the closest approach is exact.
SUBSTEPS = 4
#: Discs farther than this (m) beyond contact over the straight-line motion of a whole cycle are not
#: looked at piece by piece (the arc leaves its chord by at most a few millimetres in a cycle).
_NEAR = 0.05
#: A polygon footprint's instants along a cycle are at most this far (m) of any point's travel apart.
_SPACING = 0.01
#: ... counting the bodies as moving this fast at most (m/s).
_BODY_SPEED = 2.0


@dataclass(frozen=True)
class Contact:
    """One contact: when it began (s), with what (``kind`` polygon / disc / person / map and the
    body's index among its kind), whether that body had just appeared, whether it is "at fault",
    the robot's speed (m/s) then, and whether the body is a person (the followed one or a
    moving disc)."""

    t: float
    kind: str
    index: int
    appeared: bool
    at_fault: bool
    speed: float
    person: bool


def _into(pose: Array | tuple[float, ...], point: Array) -> tuple[float, float]:
    """A world point in the frame of a robot at ``pose`` (x, y, yaw)."""
    c, s = math.cos(float(pose[2])), math.sin(float(pose[2]))
    dx, dy = float(point[0]) - float(pose[0]), float(point[1]) - float(pose[1])
    return (c * dx + s * dy, -s * dx + c * dy)


def _closest(r0: Array, r1: Array, c0: Array, c1: Array, reach: Array | float = 0.0) -> tuple[Array, Array]:
    """For pieces along the last axis pairs: the least distance between two points moving
    linearly, the robot r0 -> r1 and the bodies c0 -> c1 (broadcast), and the first moment
    (0..1 of the piece) they come within ``reach`` of each other (1 when they do not)."""
    d0 = r0 - c0
    dv = (r1 - r0) - (c1 - c0)
    a = (dv * dv).sum(-1)
    b = (d0 * dv).sum(-1)
    c = (d0 * d0).sum(-1)
    moving = a > 0
    tau = np.where(moving, np.clip(-b / np.where(moving, a, 1.0), 0.0, 1.0), 0.0)
    d = d0 + tau[..., None] * dv
    # |d0 + s dv| = reach: the smaller root, 0 when already within reach
    disc = np.maximum(b * b - a * (c - np.square(reach)), 0.0)
    onset = np.where(moving, (-b - np.sqrt(disc)) / np.where(moving, a, 1.0), 0.0)
    onset = np.where(c <= np.square(reach), 0.0, np.clip(onset, 0.0, 1.0))
    return np.sqrt((d * d).sum(-1)), onset


def _pieces(robot: Array, bodies: Array, reach: Array) -> tuple[Array, Array]:
    """`_closest()` over every piece of the robot's path ``robot`` ((S + 1, 2): the pieces' ends)
    against every body of ``bodies`` ((S + 1, k, 2): each at the same instants), within ``reach``
    (k,) of each: the least distances and the onsets, (S, k) each. In C++
    (``atstar._core.closest_approach``), the same arithmetic as `_closest()`, which the avoidability
    search (its broadcast shapes) and the tests' oracle still use."""
    out: tuple[Array, Array] = _core.closest_approach(np.ascontiguousarray(robot, dtype=np.float64),
                                                      np.ascontiguousarray(bodies, dtype=np.float64).reshape(-1, 2),
                                                      np.ascontiguousarray(reach, dtype=np.float64))
    return out


class Contacts:
    """Counts the contacts of one run. Call [`step()`][step] once per cycle with the robot's pose
    and command over it and the followed person's positions at its start and end."""

    def __init__(self, world: Any, radius: float, dt: float, footprint: Footprint | None = None) -> None:
        self.world, self.radius, self.dt = world, float(radius), float(dt)
        self.footprint = footprint if footprint is not None and footprint.polygon is not None else None
        if footprint is not None and footprint.polygon is None:
            self.radius = float(footprint.radius or radius)  # a disc footprint: that disc is the body
        self.events: list[Contact] = []
        self.contact_s = 0.0
        self.min_gap_people = math.inf  # surface to surface, m (negative: overlapping)
        self._touching: set[tuple[str, int]] = set()
        self._previous: Array | None = None  # the robot's positions over the last cycle (pieces' ends)
        self._person: tuple[float, Array, Array] = (0.0, np.zeros(2), np.zeros(2))
        self._onset: dict[tuple[str, int], Array] = {}  # body -> when in each piece it comes within reach
        self._before: Array | None = None  # a polygon footprint: its pose at the start of the last cycle
        self._poses: Array = np.zeros((1, 3))  # ... and at this cycle's instants
        seg, ends = world.polygon_edges(False)
        self._segments, self._ends = seg, ends
        starts = np.concatenate([[0], ends[:-1]]).astype(int) if len(ends) else np.zeros(0, dtype=int)
        self._polygons = [(np.ascontiguousarray(seg[a:b]), np.array([b - a], dtype=np.int32))
                          for a, b in zip(starts, ends)]
        boxes = [np.array([min(p[:, 0].min(), p[:, 2].min()), min(p[:, 1].min(), p[:, 3].min()),
                           max(p[:, 0].max(), p[:, 2].max()), max(p[:, 1].max(), p[:, 3].max())])
                 for p, _ in self._polygons]
        self._boxes = np.array(boxes).reshape(-1, 4)
        self._disc_r = np.array([d.r for d in world.discs], dtype=float)
        self._disc_person = np.array([d.is_person for d in world.discs], dtype=bool)
        self._disc_appear = np.array([d.appear for d in world.discs], dtype=float)

    def touching(self, bodies: list[tuple[str, int]]) -> None:
        """Take ``bodies`` ((kind, index) as in [`Contact`][Contact]) as touched already: a count begun in
        the middle of a run, no contact begins with them until they have come apart."""
        self._touching.update((str(kind), int(i)) for kind, i in bodies)

    @property
    def counted(self) -> list[Contact]:
        """The contacts that count (every one but those with a body that had just appeared)."""
        return [c for c in self.events if not c.appeared]

    def step(self, t0: float, pose: tuple[float, float, float], v: float, omega: float,
             person0: tuple[float, float], person1: tuple[float, float]) -> list[Contact]:
        """The contacts that begin over the cycle [t0, t0 + dt]; returns them (also kept in ``events``)."""
        if self.footprint is not None:
            return self._step_polygon(t0, pose, v, omega, person0, person1)
        w, r, dt = self.world, self.radius, self.dt
        h = dt / SUBSTEPS
        taus: Array = np.arange(SUBSTEPS + 1, dtype=np.float64) * h
        robot = np.stack(arc_pose(v, omega, taus, pose)[:2], axis=1)  # (S + 1, 2) on the exact arc
        dist = {}  # body -> least distance to its surface over each piece (S,)
        self._onset = {}  # body -> when in each piece it comes within reach
        # static polygons near the swept path
        if len(self._polygons):
            lo, hi = robot.min(axis=0) - r, robot.max(axis=0) + r
            near = np.nonzero((self._boxes[:, 0] <= hi[0]) & (self._boxes[:, 2] >= lo[0]) &
                              (self._boxes[:, 1] <= hi[1]) & (self._boxes[:, 3] >= lo[1]))[0]
            for i in near:
                seg, end = self._polygons[i]
                dist[("polygon", int(i))] = np.array([
                    _core.swept_polygon_clearance(float(a[0]), float(a[1]), float(b[0]), float(b[1]), seg, end)
                    for a, b in zip(robot[:-1], robot[1:])])
        # discs: first the whole cycle as one straight piece, then the near ones piece by piece
        if len(self._disc_r):
            c0, on0 = w.disc_states(t0)
            c1, on1 = w.disc_states(t0 + dt)
            whole = _pieces(robot[[0, -1]], np.stack([c0, c1]), np.zeros(len(c0)))[0][0]
            gap = whole - self._disc_r - r
            people = self._disc_person & (on0 | on1)
            if people.any():
                self.min_gap_people = min(self.min_gap_people, float(gap[people].min()))
            near = np.nonzero((gap < _NEAR) & (on0 | on1))[0]
            if len(near):
                states = [w.disc_states(t0 + s) for s in taus[1:-1]]
                centres = np.stack([c0] + [c for c, _ in states] + [c1])[:, near]  # (S + 1, k, 2)
                present = np.stack([on0] + [p for _, p in states] + [on1])[:, near]
                d, onset = _pieces(robot, centres, self._disc_r[near] + r)  # (S, k)
                d = np.where(present[:-1] | present[1:], d - self._disc_r[near], np.inf)
                for j, i in enumerate(near):
                    dist[("disc", int(i))] = d[:, j]
                    self._onset[("disc", int(i))] = onset[:, j]
                    if self._disc_person[i]:
                        self.min_gap_people = min(self.min_gap_people, float(d[:, j].min()) - r)
        # the followed person, straight from where they were to where they are
        p0, p1 = np.asarray(person0, dtype=float), np.asarray(person1, dtype=float)
        self._person = (t0, p0, p1)
        pe = p0 + (p1 - p0) * (taus / dt)[:, None]
        d, onset = _pieces(robot, pe[:, None, :], np.array([w.person.radius + r]))
        dist[("person", 0)] = d[:, 0] - w.person.radius
        self._onset[("person", 0)] = onset[:, 0]
        # the map's walls, at the pieces' ends and at most 1 cm apart along the robot's path
        if w.map is not None:
            dist[("map", 0)] = self._map_pieces(robot)
        return self._record(t0, h, robot, dist, v)

    # -- a polygon footprint ----------------------------------------------------------------------------

    def _step_polygon(self, t0: float, pose: tuple[float, float, float], v: float, omega: float,
                      person0: tuple[float, float], person1: tuple[float, float]) -> list[Contact]:
        fp, dt = self.footprint, self.dt
        assert fp is not None
        travel = (abs(v) + abs(omega) * fp.reach + _BODY_SPEED) * dt
        n = max(SUBSTEPS, int(math.ceil(travel / _SPACING)))
        h = dt / n
        taus: Array = np.arange(n + 1, dtype=np.float64) * h
        x, y, theta = arc_pose(v, omega, taus, pose)  # on the exact arc
        xy = np.stack([x, y], axis=1)
        poses = np.column_stack([xy, theta])  # (n + 1, 3)
        self._person = (t0, np.asarray(person0, dtype=float), np.asarray(person1, dtype=float))
        gaps = self.polygon_gaps(t0, poses, taus)
        self._onset = {body: np.ones(n) for body in gaps}  # a contact begins at the instant that shows it
        self._poses = poses
        return self._record(t0, h, xy, {body: g[1:] for body, g in gaps.items()}, v, threshold=0.0)

    def polygon_gaps(self, t0: float, poses: Array, taus: Array, margin: float = _NEAR) -> dict[tuple[str, int], Array]:
        """The footprint polygon's gap (m, surface to surface; 0 or less: touching) to each body within
        about ``margin`` of it, at each of the robot's ``poses`` (k, 3) at times ``t0 + taus``."""
        fp, w = self.footprint, self.world
        assert fp is not None
        reach = fp.reach
        corners = [fp.posed(tuple(p)) for p in poses]  # (k) x (m, 2)
        lo = np.min([c.min(axis=0) for c in corners], axis=0)
        hi = np.max([c.max(axis=0) for c in corners], axis=0)
        out: dict[tuple[str, int], Array] = {}
        if len(self._polygons):
            near = np.nonzero((self._boxes[:, 0] <= hi[0] + margin) & (self._boxes[:, 2] >= lo[0] - margin) &
                              (self._boxes[:, 1] <= hi[1] + margin) & (self._boxes[:, 3] >= lo[1] - margin))[0]
            for i in near:
                out[("polygon", int(i))] = np.array([self._polygon_gap(int(i), c, p) for c, p in zip(corners, poses)])
        frac = taus / self.dt
        if len(self._disc_r):
            c0, on0 = w.disc_states(t0)
            c1, on1 = w.disc_states(t0 + self.dt)
            centre = 0.5 * (poses[0, :2] + poses[-1, :2])
            span = float(np.hypot(*(poses[-1, :2] - poses[0, :2]))) / 2 + reach
            far = np.minimum(np.hypot(*(c0 - centre).T), np.hypot(*(c1 - centre).T)) - self._disc_r
            near = np.nonzero((far < span + _BODY_SPEED * self.dt + margin) & (on0 | on1))[0]
            for i in near:
                path = c0[i] + (c1[i] - c0[i]) * frac[:, None]
                gap = np.array([fp.distance_to(*_into(p, q)) for p, q in zip(poses, path)]) - self._disc_r[i]
                present = np.where(frac < 0.5, on0[i], on1[i])
                gap = np.where(present, gap, np.inf)
                out[("disc", int(i))] = gap
                if self._disc_person[i]:
                    self.min_gap_people = min(self.min_gap_people, float(gap.min()))
        _, p0, p1 = self._person
        path = p0 + (p1 - p0) * frac[:, None]
        out[("person", 0)] = np.array([fp.distance_to(*_into(p, q)) for p, q in zip(poses, path)]) - w.person.radius
        if w.map is not None:
            out[("map", 0)] = np.array([self._map_gap(c) for c in corners])
        return out

    def _polygon_gap(self, i: int, corners: Array, pose: Array) -> float:
        """The footprint at ``pose`` (its ``corners`` in the world) to static polygon ``i``: 0 where an
        edge crosses the polygon, negative where a corner lies inside it or a vertex of it inside the
        footprint (the deepest), else the least distance between them."""
        seg, end = self._polygons[i]
        fp = self.footprint
        assert fp is not None
        nxt = np.roll(corners, -1, axis=0)
        best = min(_core.swept_polygon_clearance(float(a[0]), float(a[1]), float(b[0]), float(b[1]), seg, end)
                   for a, b in zip(corners, nxt))
        verts = seg[:, :2]  # the polygon's vertices: inside the footprint?
        inside = fp.distance(np.array([_into(pose, q) for q in verts]))
        best = min(best, float(inside.min()))
        return best - 1e-12 if best == 0.0 else best  # edges crossing: touching

    def _map_gap(self, corners: Array) -> float:
        """The footprint's boundary (every 2 cm) to the map's walls."""
        m = self.world.map
        pts = []
        for a, b in zip(corners, np.roll(corners, -1, axis=0)):
            k = max(1, int(math.ceil(float(np.hypot(*(b - a))) / 0.02)))
            pts.append(a + (b - a) * (np.arange(k) / k)[:, None])
        gap = min(m.clearance(float(x), float(y)) for x, y in np.vstack(pts))
        return gap - 1e-12 if gap <= 0.0 else gap  # 0 in or on a wall's cell: touching

    def gaps_now(self, t: float, pose: tuple[float, float, float], person: tuple[float, float]) -> tuple[float, float]:
        """(clearance to obstacles and the followed person, gap to the nearest other person) of the
        footprint polygon at ``pose`` and time ``t`` (m, surface to surface)."""
        saved = self._person
        self._person = (t, np.asarray(person, dtype=float), np.asarray(person, dtype=float))
        gaps = self.polygon_gaps(t, np.array([pose], dtype=float), np.zeros(1), margin=math.inf)
        self._person = saved
        clear, people = math.inf, math.inf
        for (kind, i), g in gaps.items():
            if kind == "disc" and self._disc_person[i]:
                people = min(people, float(g[0]))
            else:
                clear = min(clear, float(g[0]))
        return clear, people

    def _map_pieces(self, robot: Array) -> Array:
        m = self.world.map
        out = np.empty(len(robot) - 1)
        for k, (a, b) in enumerate(zip(robot[:-1], robot[1:])):
            n = max(1, int(math.ceil(float(np.hypot(*(b - a))) / 0.01)))
            pts = a + (b - a) * (np.arange(n + 1) / n)[:, None]
            out[k] = min(m.clearance(float(x), float(y)) for x, y in pts)
        return out

    def _record(self, t0: float, h: float, robot: Array, dist: dict[tuple[str, int], Array],
                v: float, threshold: float | None = None) -> list[Contact]:
        r = self.radius if threshold is None else threshold
        new: list[Contact] = []
        touching_now: set[tuple[str, int]] = set()
        any_piece = [False] * (len(robot) - 1)
        for body, d in dist.items():
            hit: list[bool] = (d < r).tolist()
            before = body in self._touching
            for k, now in enumerate(hit):
                if now:
                    any_piece[k] = True
                    if not before:  # a contact begins in piece k (its time a numpy float, as round() takes it)
                        onset = self._onset.get(body)
                        t = t0 + (np.intp(k) + (0.0 if onset is None else onset[k])) * h
                        new.append(self._event(body, t, robot, k, v))
                before = now
            if hit[-1]:
                touching_now.add(body)
        self._touching = touching_now
        self.contact_s += float(sum(any_piece)) * h
        self._previous = robot
        if self.footprint is not None:
            self._before = self._poses[0]
        self.events.extend(new)
        return new

    def _event(self, body: tuple[str, int], t: float, robot: Array, k: int, v: float) -> Contact:
        kind, i = body
        if kind == "disc":
            t = max(t, float(self._disc_appear[i]))  # not before it is there
        appeared = kind == "disc" and t - self._disc_appear[i] < APPEARED
        person = kind == "person" or (kind == "disc" and bool(self._disc_person[i]))
        return Contact(round(t, 6), kind, i, bool(appeared), self._at_fault(body, t, robot, k), float(v), person)

    def _at_fault(self, body: tuple[str, int], t: float, robot: Array, k: int) -> bool:
        """The robot's motion over the last cycle (``dt``) brought it closer to the body, held at ``t``."""
        if self.footprint is not None:
            return self._at_fault_polygon(body, t, k)
        steps = SUBSTEPS
        before_pts = np.vstack([self._previous, robot[1:]]) if self._previous is not None else robot
        idx_now = (len(before_pts) - len(robot)) + k
        idx_before = max(0, idx_now - steps)
        now, before = before_pts[idx_now], before_pts[idx_before]
        return self._distance(body, t, now) - self._distance(body, t, before) < -MOVING * self.dt

    def _at_fault_polygon(self, body: tuple[str, int], t: float, k: int) -> bool:
        """As _at_fault, for the footprint polygon: its pose at the contact against its pose one cycle
        before (the start of the last cycle when this is the run's first), the body held at ``t``."""
        now = self._poses[k + 1]
        # about a cycle before the contact: this cycle's start, or the last one's for a contact early in it
        late = k + 1 >= len(self._poses) // 2 or self._before is None
        before = self._poses[0] if late else self._before
        t0 = t - self.dt
        saved = self._person
        _, p0, p1 = saved
        at = p0 + (p1 - p0) * min(max((t - saved[0]) / self.dt, 0.0), 1.0)
        self._person = (t0, at, at)
        gap_now = self.polygon_gaps(t0, np.array([now]), np.zeros(1)).get(body)
        gap_before = self.polygon_gaps(t0, np.array([before]), np.zeros(1)).get(body)
        self._person = saved
        if gap_now is None or gap_before is None:
            return False
        return float(gap_now[0]) - float(gap_before[0]) < -MOVING * self.dt

    def _distance(self, body: tuple[str, int], t: float, xy: Array) -> float:
        kind, i = body
        w = self.world
        x, y = float(xy[0]), float(xy[1])
        if kind == "polygon":
            seg, end = self._polygons[i]
            return float(_core.swept_polygon_clearance(x, y, x, y, seg, end))
        if kind == "disc":
            c, _ = w.disc_states(t)
            return float(math.hypot(c[i, 0] - x, c[i, 1] - y) - self._disc_r[i])
        if kind == "person":
            t0, p0, p1 = self._person
            px, py = p0 + (p1 - p0) * min(max((t - t0) / self.dt, 0.0), 1.0)
            return float(math.hypot(px - x, py - y) - w.person.radius)
        return float(w.map.clearance(x, y))
