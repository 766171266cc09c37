"""The following stack as a library (ALGORITHM.md §11): one object per stage
of the loop, composed once in [`Follower`][Follower].

    scan -> Perception (window) -> Tracker (person) -> goal -> planner -> Controller (v, omega)
         -> Safety (limits, check, collision monitor) -> (v, omega) sent

A robot, a recorded bag and the simulator drive the same ``Follower.step``.
"""

from .config import SAFETY_CHECKS, FollowerConfig
from .control import STATES, Controller
from .follower import PLANNERS, Command, Follower, make_planner
from .footprint import Footprint
from .perception import Perception, WindowView, rasterize
from .safety import ACTIONS, PredictedPeople, Safety, SafetyResult
from .scan import Scan, ScanReading, as_scan, as_scans, read_scans, scan_points, scans_points
from .tracker import Clusters, Estimate, People, Person, Tracker, cluster_points

__all__ = [
    "ACTIONS",
    "PLANNERS",
    "SAFETY_CHECKS",
    "STATES",
    "Clusters",
    "Command",
    "Controller",
    "Estimate",
    "People",
    "Person",
    "Follower",
    "FollowerConfig",
    "Footprint",
    "Perception",
    "PredictedPeople",
    "Safety",
    "SafetyResult",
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
