"""The simulator: re-creates the paper's Webots experiments without Webots
(ALGORITHM.md §10): world, sensors, perception, the control loop, metrics
and scenarios."""

from .perception import Perception
from .runner import METRIC_KEYS, PLANNERS, Robot, RunResult, SimConfig, make_planner, simulate
from .scenarios import SCENARIOS, build_world, load_scenario, scenario
from .sensors import Camera, Compass, Laser, cast_rays
from .world import Disc, Person, Polygon, World

__all__ = [
    "METRIC_KEYS",
    "PLANNERS",
    "SCENARIOS",
    "Camera",
    "Compass",
    "Disc",
    "Laser",
    "Perception",
    "Person",
    "Polygon",
    "Robot",
    "RunResult",
    "SimConfig",
    "World",
    "build_world",
    "cast_rays",
    "load_scenario",
    "make_planner",
    "scenario",
    "simulate",
]
