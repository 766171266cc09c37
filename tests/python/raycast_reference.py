"""The simulator's former ray caster in numpy: the bit-for-bit reference of the C++ caster in
test_raycast.py and its peer in benchmarks/sim.py (a plain module: no pytest, so that a
benchmark runs without the test dependencies)."""

from __future__ import annotations

import numpy as np


def numpy_cast_rays(origin, angles, segments, circles, max_range):
    """The simulator's former caster: every ray against every edge and disc, vectorised."""
    ox, oy = origin
    dx, dy = np.cos(angles)[:, None], np.sin(angles)[:, None]
    best = np.full(len(angles), np.inf)
    if len(segments):
        ax, ay = segments[:, 0][None, :] - ox, segments[:, 1][None, :] - oy
        ex, ey = (segments[:, 2] - segments[:, 0])[None, :], (segments[:, 3] - segments[:, 1])[None, :]
        den = dx * ey - dy * ex
        with np.errstate(divide="ignore", invalid="ignore"):
            t = (ax * ey - ay * ex) / den
            u = (ax * dy - ay * dx) / den
        hit = (np.abs(den) > 1e-12) & (t >= 0) & (u >= 0) & (u <= 1)
        best = np.minimum(best, np.where(hit, t, np.inf).min(axis=1))
    if len(circles):
        cx, cy, r = circles[:, 0][None, :] - ox, circles[:, 1][None, :] - oy, circles[:, 2][None, :]
        b = dx * cx + dy * cy
        disc = b * b - (cx * cx + cy * cy - r * r)
        root = np.sqrt(np.maximum(disc, 0.0))
        t0, t1 = b - root, b + root
        t = np.where(t0 >= 0, t0, t1)
        hit = (disc >= 0) & (t >= 0)
        best = np.minimum(best, np.where(hit, t, np.inf).min(axis=1))
    return np.where(best <= max_range, best, np.inf)
