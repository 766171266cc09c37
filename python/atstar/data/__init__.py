"""Example data shipped with atstar, made by the project (``tools/make_example_data.py``).

- ``office.yaml`` + ``office.pgm``: a ROS map_server map of a small office as a
  SLAM run leaves it (0.05 m cells, origin (-3, -2), unknown outside and in one
  unvisited room, laser speckles).
- ``rooms.map`` + ``rooms.map.scen``: a 64x64 MovingAI map and ten scenario
  rows with their optimal lengths.
- ``plaza.txt``: 24 walkers crossing a 16 x 12 m plaza in the ETH/UCY
  pedestrian format (``frame ped_id x y``, tab separated, frame ids stepping by
  10 = 0.4 s), moved by atstar's own person model, no two bodies overlapping;
  walker 1 crosses the whole plaza (``atstar run --pedestrians PATH --follow 1``).

``atstar.data.path(name)`` gives a file's path, ready for ``maps.load_map`` (or
``sim.pedestrians.pedestrian_tracks`` for ``plaza.txt``).
"""

from __future__ import annotations

import os

__all__ = ["FILES", "path"]

#: The files of the package.
FILES = ("office.yaml", "office.pgm", "rooms.map", "rooms.map.scen", "plaza.txt")

_HERE = os.path.dirname(os.path.abspath(__file__))


def path(name: str) -> str:
    """The path of the example file ``name`` (one of `FILES`)."""
    if name not in FILES:
        raise ValueError(f"name: expected one of {', '.join(FILES)}, got {name!r}")
    where = os.path.join(_HERE, name)
    if not os.path.isfile(where):  # pragma: no cover - a broken installation
        raise FileNotFoundError(f"{where}: the example file is missing from the installed atstar package")
    return where
