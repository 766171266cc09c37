"""Mixed scenes (issue 33 §3): recorded pedestrians (an ETH / UCY file, as
[`pedestrian_scenario()`][atstar.sim.pedestrians.pedestrian_scenario] makes a following scene of
it) with static boxes placed where no recorded person walks.

The rule, fixed before any run:

- ``boxes`` boxes (default 6) are drawn from their own random stream, seeded by the file's name,
  the followed pedestrian and ``index``: sides uniform in 0.4-1.0 m, any rotation, centres uniform
  over the followed person's track's bounding box grown by 3 m on every side. Draws that break a
  rule below are redrawn, at most 200 draws a box; a box that finds no place is left out (the
  scene's ``description`` says how many were placed).
- **Off every track**: each box keeps ``TRACK_CLEARANCE`` (0.2 m) between its edge and the body
  (radius 0.3 m) of every pedestrian of the scene — everyone present at any time while the robot
  follows — along their whole recorded track (linear between samples, as the simulator moves
  them), the followed person included. No recorded person ever touches a box, at any time.
- **Off the robot's way**: each box keeps ``ROUTE_CLEARANCE`` (1.0 m) from the followed person's
  path (centre line) and from the straight line from the robot's start to the person's start: a
  robot that follows in the person's footsteps (radius 0.25 m) has 0.75 m beyond its body.
- Boxes may touch each other (a larger obstacle).

Boxes are tall (they hide the person from the camera, as walls do). The scene's name is the
pedestrian scene's with ``+boxes-<index>``.
"""

from __future__ import annotations

import math
import os
import zlib
from typing import Any

import numpy as np
import numpy.typing as npt

from .pedestrians import PEDESTRIAN_RADIUS, pedestrian_scenario
from .world import Polygon, polygon_distance

__all__ = ["ROUTE_CLEARANCE", "TRACK_CLEARANCE", "densify", "mixed_scenario"]

Array = npt.NDArray[np.float64]

#: Between a box's edge and every recorded body (m).
TRACK_CLEARANCE = 0.2
#: Between a box and the followed person's path, and the robot's line to the person's start (m).
ROUTE_CLEARANCE = 1.0
#: The boxes' sides (m), the area they are drawn in beyond the person's track (m), draws per box.
SIDES = (0.4, 1.0)
MARGIN = 3.0
DRAWS = 200
#: Tracks are checked at points at most this far apart (m); the clearances allow for half of it.
SPACING = 0.05


def densify(xy: npt.ArrayLike, spacing: float = SPACING) -> Array:
    """The points (k, 2) of a polyline ``xy`` (m, 2), at most ``spacing`` m apart, its corners included."""
    pts = np.asarray(xy, dtype=np.float64).reshape(-1, 2)
    if len(pts) < 2:
        return pts.copy()
    out = [pts[:1]]
    for a, b in zip(pts[:-1], pts[1:]):
        k = max(1, int(math.ceil(float(np.hypot(*(b - a))) / spacing)))
        out.append(a + np.linspace(0.0, 1.0, k + 1)[1:, None] * (b - a))
    return np.vstack(out)


def mixed_scenario(path: str | os.PathLike[str], follow: int, index: int = 0, *, boxes: int = 6,
                   dt: float | None = None) -> dict[str, Any]:
    """Pedestrian ``follow`` of the file at ``path`` followed among the file's people and ``boxes``
    static boxes placed by the module's rule (seeded by the file's name, ``follow`` and ``index``)."""
    if isinstance(index, bool) or not isinstance(index, int) or index < 0:
        raise ValueError(f"index: expected a scene number >= 0, got {index!r}")
    if isinstance(boxes, bool) or not isinstance(boxes, int) or not 0 <= boxes <= 50:
        raise ValueError(f"boxes: expected 0 to 50 boxes, got {boxes!r}")
    spec = pedestrian_scenario(path, follow, dt=dt)
    person = np.asarray(spec["person"]["track"], dtype=np.float64)[:, 1:]
    tracks = [person] + [np.asarray(o["track"], dtype=np.float64)[:, 1:] for o in spec["obstacles"]]
    bodies = np.vstack([densify(t) for t in tracks])
    r = spec["robot"]
    way = np.vstack([densify(person), densify([[r["x"], r["y"]], person[0]])])
    lo, hi = person.min(axis=0) - MARGIN, person.max(axis=0) + MARGIN
    stem = os.path.splitext(os.path.basename(os.fspath(path)))[0]
    rng = np.random.default_rng([zlib.crc32(stem.encode()), int(follow), index, 33])
    placed: list[dict[str, Any]] = []
    for _ in range(boxes):
        for _ in range(DRAWS):
            x, y = rng.uniform(lo, hi)
            w, h = rng.uniform(*SIDES, size=2)
            angle = float(rng.uniform(-math.pi, math.pi))
            corners = Polygon.box(float(x), float(y), float(w), float(h), angle).points
            if polygon_distance(corners, bodies).min() < PEDESTRIAN_RADIUS + TRACK_CLEARANCE + SPACING / 2:
                continue
            if polygon_distance(corners, way).min() < ROUTE_CLEARANCE + SPACING / 2:
                continue
            placed.append({"type": "box", "x": round(float(x), 4), "y": round(float(y), 4),
                           "width": round(float(w), 4), "height": round(float(h), 4), "angle": round(angle, 6)})
            break
    spec["obstacles"] = placed + spec["obstacles"]
    spec["name"] = f"{spec['name']}+boxes-{index}"
    spec["description"] = (f"{spec['name']}: {len(placed)} of {boxes} boxes placed off every track "
                           f"(atstar.sim.mixed)")
    return spec
