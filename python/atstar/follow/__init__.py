"""The following stack as a library (ALGORITHM.md §11): one object per stage
of the loop, composed once in :class:`Follower`.

    scan -> Perception (window) -> Tracker (person) -> goal -> planner -> Controller (v, omega)

A robot, a recorded bag and the simulator drive the same ``Follower.step``.
"""

from .config import FollowerConfig
from .control import STATES, Controller
from .follower import PLANNERS, Command, Follower, make_planner
from .footprint import Footprint
from .perception import Perception, WindowView, rasterize
from .scan import Scan, ScanReading, as_scan, as_scans, read_scans, scan_points, scans_points
from .tracker import Clusters, Estimate, Tracker, cluster_points

__all__ = [
    "PLANNERS",
    "STATES",
    "Clusters",
    "Command",
    "Controller",
    "Estimate",
    "Follower",
    "FollowerConfig",
    "Footprint",
    "Perception",
    "Scan",
    "ScanReading",
    "Tracker",
    "WindowView",
    "as_scan",
    "as_scans",
    "cluster_points",
    "make_planner",
    "rasterize",
    "read_scans",
    "scan_points",
    "scans_points",
]
