"""The simulator's per-cycle Python as it was before it moved into numpy-vectorised code or
atstar._core (issue 31): the tests' oracle, which the simulator must match bit for bit.

`NumpyContacts` is `atstar.sim.contacts.Contacts` with the disc footprint's ``step`` and
``_record`` of main bb3a44f, verbatim: the closest approaches by `_closest` (numpy), the
contacts' beginnings by numpy over each body's pieces. `note_people` is bb3a44f's
``Simulation._note_people``, verbatim: each cycle's truth and tracks for the MOT scores, by
numpy per cycle.
"""

from __future__ import annotations

import math  # noqa: F401  (the verbatim code's names)
from typing import Any

import numpy as np

from atstar import _core
from atstar.frames import arc_pose, robot_to_world, wrap
from atstar.sim.contacts import _NEAR, SUBSTEPS, Contact, Contacts, _closest
from atstar.sim.sensors import mounted

Array = Any


class NumpyContacts(Contacts):
    """Contacts counted by the Python of bb3a44f (the oracle)."""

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
            whole, _ = _closest(robot[0], robot[-1], c0, c1)
            gap = whole - self._disc_r - r
            people = self._disc_person & (on0 | on1)
            if people.any():
                self.min_gap_people = min(self.min_gap_people, float(gap[people].min()))
            near = np.nonzero((gap < _NEAR) & (on0 | on1))[0]
            if len(near):
                states = [w.disc_states(t0 + s) for s in taus[1:-1]]
                centres = np.stack([c0] + [c for c, _ in states] + [c1])[:, near]  # (S + 1, k, 2)
                present = np.stack([on0] + [p for _, p in states] + [on1])[:, near]
                d, onset = _closest(robot[:-1, None], robot[1:, None], centres[:-1], centres[1:],
                                    self._disc_r[near] + r)  # (S, k)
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
        d, onset = _closest(robot[:-1], robot[1:], pe[:-1], pe[1:], w.person.radius + r)
        dist[("person", 0)] = d - w.person.radius
        self._onset[("person", 0)] = onset
        # the map's walls, at the pieces' ends and at most 1 cm apart along the robot's path
        if w.map is not None:
            dist[("map", 0)] = self._map_pieces(robot)
        return self._record(t0, h, robot, dist, v)

    def _record(self, t0: float, h: float, robot: Array, dist: dict[tuple[str, int], Array],
                v: float, threshold: float | None = None) -> list[Contact]:
        r = self.radius if threshold is None else threshold
        new: list[Contact] = []
        touching_now: set[tuple[str, int]] = set()
        any_piece = np.zeros(len(robot) - 1, dtype=bool)
        for body, d in dist.items():
            hit = d < r
            any_piece |= hit
            touching = body in self._touching
            for k in np.nonzero(hit != np.concatenate([[touching], hit[:-1]]))[0]:  # where it changes
                if hit[k]:  # a contact begins in piece k
                    onset = self._onset.get(body)
                    new.append(self._event(body, t0 + (k + (0.0 if onset is None else onset[k])) * h, robot,
                                           int(k), v))
            if hit[-1]:
                touching_now.add(body)
        self._touching = touching_now
        self.contact_s += float(any_piece.sum()) * h
        self._previous = robot
        if self.footprint is not None:
            self._before = self._poses[0]
        self.events.extend(new)
        return new


def note_people(self: Any, x: float, y: float, theta: float, cmd: Any) -> None:
    """This cycle's people for the tracking scores (world frame): truth, everyone present within some
    laser's range and field of view from where the robot sensed (occlusion not taken out); the
    follower's confirmed tracks."""
    world = self.world
    keys: list[Any] = ["person"]
    pts = np.array([[world.person.x, world.person.y]])
    if world.discs:
        xy, present = world.disc_states(world.t)
        idx = np.flatnonzero(present & world.disc_arrays().person)
        keys += idx.tolist()
        pts = np.vstack([pts, xy[idx]])
    visible = np.zeros(len(pts), dtype=bool)
    for lz, (mx, my, myaw) in zip(self.config.lasers, self.config.follower.mounts):
        lx, ly, _ = mounted((x, y, theta), (mx, my, myaw))
        d = np.hypot(pts[:, 0] - lx, pts[:, 1] - ly)
        bearing = np.abs(wrap(np.arctan2(pts[:, 1] - ly, pts[:, 0] - lx) - theta - myaw))
        visible |= (d <= lz.max_range) & (bearing <= math.radians(lz.fov_deg) / 2)
    truth = {keys[k]: (float(pts[k, 0]), float(pts[k, 1])) for k in np.flatnonzero(visible)}
    tracks: dict[int, tuple[float, float]] = {}
    people_now = getattr(cmd, "people", None) if cmd is not None else None
    if people_now is not None and len(people_now):
        keep = people_now.confirmed
        world_xy = robot_to_world(people_now.xy[keep], (x, y, theta))
        tracks = {int(t): (float(a), float(b)) for t, (a, b) in zip(people_now.ids[keep], world_xy)}
    self.truth_frames.append(truth)
    self.track_frames.append(tracks)
