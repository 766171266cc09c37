"""atstar: heading-stable path re-planning for person-following robots.

AT* (A* + walkable-area thinning under a heading constraint) as a C++ core
with a Python API. Conventions: cells are ``(row, col)``; world points
``(x, y)`` in metres; headings in radians in ``(-pi, pi]``.
"""

from __future__ import annotations

try:
    from . import _core
except ImportError as exc:  # pragma: no cover - depends on the installation
    raise ImportError(
        "atstar's compiled core (atstar._core) could not be imported. Install the package with "
        "'python -m pip install .' from the source tree (it builds the C++ extension); do not run "
        "from the python/ folder of a checkout. Original error: " + str(exc)
    ) from exc

# atstar.ros (messages, bags, the nodes) is a layer above: ``import atstar.ros`` or ``from atstar import ros``
# when it is wanted (docs/contributing/layout.md)
from . import follow, maps
from ._astar import AStar, PreparedGrid, astar, inflate, obstacle_distance, path_length
from ._baselines import BiasedAStarPlanner, HeadingPenaltyPlanner, HomotopyPlanner, HysteresisPlanner
from ._planning import (
    PATH_MODES,
    AStarPlanner,
    ATStarPlanner,
    Plan,
    VFHPlanner,
    connection_candidates,
    los_heading,
    los_point,
    select_goal,
    shape_path,
    smooth,
    smooth_vertices,
    string_pull,
)
from ._thinning import Thinning, keep_modification, thin, zhang_suen_table
from .follow import Command, Follower, FollowerConfig, Scan

__version__: str = _core.__version__

__all__ = [
    "PATH_MODES",
    "AStar",
    "AStarPlanner",
    "ATStarPlanner",
    "BiasedAStarPlanner",
    "Command",
    "Follower",
    "FollowerConfig",
    "HeadingPenaltyPlanner",
    "HomotopyPlanner",
    "HysteresisPlanner",
    "Plan",
    "PreparedGrid",
    "Scan",
    "VFHPlanner",
    "connection_candidates",
    "los_heading",
    "los_point",
    "select_goal",
    "shape_path",
    "smooth",
    "smooth_vertices",
    "string_pull",
    "Thinning",
    "__version__",
    "astar",
    "inflate",
    "follow",
    "keep_modification",
    "maps",
    "obstacle_distance",
    "path_length",
    "thin",
    "zhang_suen_table",
]
