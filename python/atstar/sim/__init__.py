"""The simulator: re-creates the paper's Webots experiments without Webots
(ALGORITHM.md §10): the world, the sensors and the kinematics around an
[`atstar.Follower`][atstar.Follower], metrics and scenarios."""

from .config import SimConfig
from .detector import Detection, Detector
from .people import PeopleModel
from .runner import METRIC_KEYS, PLANNERS, Cycle, Link, RunResult, Simulation, make_planner, simulate
from .scenarios import SCENARIOS, build_world, check_scenario, load_scenario, scenario, scenario_config
from .sensors import Camera, Compass, Laser, cast_rays, cast_rays_grid
from .world import Disc, DiscArrays, Person, Polygon, World

__all__ = [
    "METRIC_KEYS",
    "PLANNERS",
    "SCENARIOS",
    "Camera",
    "Compass",
    "Cycle",
    "Detection",
    "Detector",
    "Disc",
    "DiscArrays",
    "Laser",
    "Link",
    "PeopleModel",
    "Person",
    "Polygon",
    "RunResult",
    "SimConfig",
    "Simulation",
    "World",
    "build_world",
    "check_scenario",
    "cast_rays",
    "cast_rays_grid",
    "load_scenario",
    "make_planner",
    "scenario",
    "scenario_config",
    "simulate",
]
