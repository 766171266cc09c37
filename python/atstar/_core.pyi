# Type stub of the compiled core atstar._core (private; the public API is the
# atstar package). Checked against the module by mypy.stubtest in CI.
from collections.abc import Sequence
from typing import Any

import numpy as np
import numpy.typing as npt

__version__: str

_Cells = npt.NDArray[np.int32]
_Points = npt.NDArray[np.float64]
_BoolGrid = npt.NDArray[np.bool_]
_KeepCells = _Cells | Sequence[tuple[int, int]]  # a list or tuple of int tuples, or an int32 array

def astar(
    free: npt.NDArray[Any],
    start_row: int,
    start_col: int,
    goal_row: int,
    goal_col: int,
    diagonal: bool,
    corner_cutting: bool,
    cost: npt.NDArray[np.float64] | None,
    max_expansions: int,
) -> tuple[_Cells | None, float, int, int]: ...

def heading_astar(
    free: npt.NDArray[Any],
    start_row: int,
    start_col: int,
    goal_row: int,
    goal_col: int,
    prev_heading: float | None,
    weight: float,
    corner_cutting: bool,
    max_expansions: int,
) -> tuple[_Cells | None, float, float, float, int, int]: ...

class PreparedGrid:
    def __init__(self, free: npt.NDArray[Any], landmarks: int, jump_cap: int) -> None: ...
    @property
    def rows(self) -> int: ...
    @property
    def cols(self) -> int: ...
    @property
    def memory_bytes(self) -> int: ...
    @property
    def components(self) -> int: ...
    @property
    def landmarks(self) -> _Cells: ...
    def free(self) -> npt.NDArray[np.uint8]: ...
    def component(self, row: int, col: int) -> int: ...

def astar_prepared(
    grid: PreparedGrid,
    start_row: int,
    start_col: int,
    goal_row: int,
    goal_col: int,
    diagonal: bool,
    corner_cutting: bool,
    cost: npt.NDArray[np.float64] | None,
    max_expansions: int,
) -> tuple[_Cells | None, float, int, int]: ...

class AStar:
    def __init__(self, diagonal: bool, corner_cutting: bool, jump_points: bool, max_expansions: int) -> None: ...
    def search_prepared(
        self,
        grid: PreparedGrid,
        start_row: int,
        start_col: int,
        goal_row: int,
        goal_col: int,
        cost: npt.NDArray[np.float64] | None,
    ) -> tuple[_Cells | None, float, int, int]: ...
    def search(
        self,
        free: npt.NDArray[Any],
        start_row: int,
        start_col: int,
        goal_row: int,
        goal_col: int,
        cost: npt.NDArray[np.float64] | None,
    ) -> tuple[_Cells | None, float, int, int]: ...
    @property
    def diagonal(self) -> bool: ...
    @property
    def corner_cutting(self) -> bool: ...
    @property
    def jump_points(self) -> bool: ...
    @property
    def queries(self) -> int: ...
    @property
    def total_expansions(self) -> int: ...
    @property
    def last_expansions(self) -> int: ...
    @property
    def last_cost(self) -> float: ...
    @property
    def last_found(self) -> bool: ...
    @property
    def max_expansions(self) -> int: ...
    @property
    def last_status(self) -> int: ...

def path_length(path: npt.NDArray[np.int32]) -> float: ...
def thin(
    free: npt.NDArray[Any], keep: _KeepCells | None, fixed_border: bool, method: int
) -> _BoolGrid: ...

class Thinning:
    def __init__(self) -> None: ...
    def thin(
        self, free: npt.NDArray[Any], keep: _KeepCells | None, fixed_border: bool, method: int
    ) -> _BoolGrid: ...
    @property
    def sub_iterations(self) -> int: ...
    @property
    def evaluations(self) -> int: ...
    @property
    def hand_over(self) -> int: ...

def modify_for_keep(free: npt.NDArray[Any], keep: _KeepCells | None) -> tuple[_BoolGrid, _BoolGrid]: ...
def keep_kind(row: int, col: int, rows: int, cols: int) -> str: ...
def zhang_suen_table(sub: int) -> npt.NDArray[np.uint8]: ...
def select_goal(
    free: npt.NDArray[Any],
    robot_row: int,
    robot_col: int,
    target_row: float,
    target_col: float,
    prev_heading: float | None,
) -> tuple[int, int] | None: ...
def select_reachable_goal(
    free: npt.NDArray[Any],
    robot_row: int,
    robot_col: int,
    target_row: float,
    target_col: float,
    prev_heading: float | None,
    diagonal: bool,
    corner_cutting: bool,
) -> tuple[int, int] | None: ...
def smooth(path: _Cells, free: npt.NDArray[Any] | None) -> _Points: ...
def string_pull(free: npt.NDArray[Any], path: _Cells, clearance: float) -> _Points: ...
def smooth_vertices(vertices: _Points, free: npt.NDArray[Any] | None, clearance: float) -> _Points: ...
def shape_path(
    path: _Cells, free: npt.NDArray[Any] | None, path_mode: int, clearance: float
) -> tuple[_Points, _Points]: ...
def segment_clearance(
    free: npt.NDArray[Any], a_row: float, a_col: float, b_row: float, b_col: float, cap: float
) -> float: ...
def los_point(points: _Points, origin_row: float, origin_col: float, lookahead: float) -> tuple[float, float]: ...
def connection_candidates(skeleton: npt.NDArray[Any], robot_row: int, robot_col: int, lookahead: float) -> _Cells: ...

class Replanner:
    def __init__(
        self,
        lookahead: float,
        heading_threshold: float,
        thinning: bool,
        diagonal: bool,
        corner_cutting: bool,
        path_mode: int,
        clearance: float,
        candidate_radii: list[float],
        commit_side: bool,
    ) -> None: ...
    def reset(self) -> None: ...
    def plan(
        self,
        free: npt.NDArray[Any],
        start_row: int,
        start_col: int,
        goal_row: int,
        goal_col: int,
        prev_heading: float | None,
        cost: npt.NDArray[np.float64] | None = None,
    ) -> dict[str, Any]: ...

def vfh(
    free: npt.NDArray[Any],
    robot_row: int,
    robot_col: int,
    target_row: float,
    target_col: float,
    d_max: float,
    sector_deg: float,
    threshold: float,
    smoothing: int,
    fov_deg: float,
    target_weight: float,
    prev_weight: float,
    prev_heading: float | None,
) -> tuple[float | None, npt.NDArray[np.float64]]: ...
def inflate(free: npt.NDArray[Any], radius: float) -> _BoolGrid: ...
def obstacle_distance(free: npt.NDArray[Any]) -> npt.NDArray[np.float64]: ...
def cast_rays(
    origin_x: float,
    origin_y: float,
    angles: npt.NDArray[np.float64],
    segments: npt.NDArray[np.float64],
    circles: npt.NDArray[np.float64],
    max_range: float,
) -> npt.NDArray[np.float64]: ...
def visible_fraction(
    origin_x: float,
    origin_y: float,
    bodies: npt.NDArray[np.float64],
    offsets: npt.NDArray[np.float64],
    segments: npt.NDArray[np.float64],
    circles: npt.NDArray[np.float64],
    max_range: float,
) -> npt.NDArray[np.float64]: ...
def cast_rays_grid(
    origin_x: float,
    origin_y: float,
    angles: npt.NDArray[np.float64],
    obstacles: npt.NDArray[Any],
    resolution: float,
    map_x: float,
    map_y: float,
    map_yaw: float,
    max_range: float,
) -> npt.NDArray[np.float64]: ...
def rasterize_window(
    points: npt.NDArray[np.float64], cells: int, cell: float, inflation: float, robot_radius: float
) -> tuple[_BoolGrid, float]: ...
def label_obstacles(free: npt.NDArray[Any]) -> tuple[npt.NDArray[np.int32], int]: ...
def cluster_points(
    points: _Points,
    gap: float,
    body_radius: float,
    segments: npt.NDArray[np.float64],
    old: _Points,
    previous: _Points,
) -> tuple[
    npt.NDArray[np.int64],
    npt.NDArray[np.int64],
    _Points,
    npt.NDArray[np.float64],
    _Points,
    _BoolGrid,
    _BoolGrid,
    _BoolGrid,
]: ...
def predict_bodies(
    xy: _Points,
    velocity: _Points,
    confirmed: npt.NDArray[np.bool_],
    seen: npt.NDArray[np.bool_],
    still: npt.NDArray[np.bool_],
    followed: npt.NDArray[np.bool_],
    first: tuple[float, float, float, float] | None,
    times: npt.NDArray[np.float64],
) -> npt.NDArray[np.float64] | None: ...

class TrackerCore:
    def __init__(
        self,
        cluster_gap: float,
        person_radius: float,
        person_max_width: float,
        detector_gate: float,
        gate_min: float,
        gate_growth: float,
        gate_max: float,
        accel_noise: float,
        coast_time: float,
        lost_timeout: float,
        people_timeout: float = 2.0,
        tentative_timeout: float = 0.3,
        leg_width: float = 0.25,
        leg_pair_distance: float = 0.55,
        legs_width: float = 0.40,
        leg_radius: float = 0.07,
        mahalanobis_gate: float = 9.21,
        confirm_hits: int = 3,
        confirm_travel: float = 0.5,
    ) -> None: ...
    def update(
        self,
        points: _Points,
        segments: npt.NDArray[np.float64],
        pose_x: float,
        pose_y: float,
        pose_yaw: float,
        dt: float,
        bearing: float | None,
        detection: Sequence[float] | None,
        old: _Points,
        others: _Points,
    ) -> tuple[float, float, float, float, bool, float, int, int, int, int, int] | None: ...
    def reset(self) -> None: ...
    def people(
        self,
    ) -> tuple[
        npt.NDArray[np.int64],
        _Points,
        _Points,
        npt.NDArray[np.float64],
        _BoolGrid,
        _BoolGrid,
        _BoolGrid,
        npt.NDArray[np.float64],
        npt.NDArray[np.int64],
        _BoolGrid,
    ]: ...
    def follow(self, id: int) -> bool: ...
    def unfollow(self) -> None: ...
    @property
    def has_track(self) -> bool: ...
    @property
    def ever_seen(self) -> bool: ...
    @property
    def state(self) -> npt.NDArray[np.float64]: ...
    @property
    def covariance(self) -> npt.NDArray[np.float64]: ...

def scan_points(
    ranges: npt.NDArray[np.float64],
    angle_min: float,
    angle_increment: float,
    range_min: float,
    range_max: float,
    laser_x: float,
    laser_y: float,
    laser_yaw: float,
    footprint: FootprintCore | None = None,
) -> tuple[_Points, npt.NDArray[np.int64], tuple[int, int, int, int, int]]: ...

class FootprintCore:
    def __init__(self, radius: float, vertices: _Points | None) -> None: ...
    def distance(self, points: _Points) -> npt.NDArray[np.float64]: ...
    @property
    def reach(self) -> float: ...
    @property
    def is_polygon(self) -> bool: ...
    @property
    def radius(self) -> float: ...
    @property
    def edges(self) -> npt.NDArray[np.float64]: ...

class PerceptionCore:
    def __init__(
        self,
        cells: int,
        cell: float,
        inflation: float,
        robot_radius: float,
        memory: float,
        static_after: float,
        person_clear_radius: float,
    ) -> None: ...
    def reset(self) -> None: ...
    def carry(self, dx: float, dy: float, dyaw: float, dt: float) -> None: ...
    def old_points(self, age: float) -> _Points: ...
    def build(
        self,
        points: _Points,
        person_x: float | None,
        person_y: float,
        person_points: npt.NDArray[np.int64],
        views: npt.NDArray[np.float64],
    ) -> tuple[_BoolGrid, float, _Points]: ...
    @property
    def points(self) -> _Points: ...
    @property
    def ages(self) -> npt.NDArray[np.float64]: ...
    @property
    def person_flags(self) -> _BoolGrid: ...
def signed_clearance(
    x: float, y: float, segments: npt.NDArray[np.float64], polygon_ends: npt.NDArray[np.int32],
    circles: npt.NDArray[np.float64]
) -> float: ...
def swept_polygon_clearance(
    x0: float,
    y0: float,
    x1: float,
    y1: float,
    segments: npt.NDArray[np.float64],
    polygon_ends: npt.NDArray[np.int32],
) -> float: ...
def closest_approach(
    robot: npt.NDArray[np.float64],
    bodies: npt.NDArray[np.float64],
    reach: npt.NDArray[np.float64],
) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]: ...
def grid_clearance(
    x: float,
    y: float,
    obstacles: npt.NDArray[Any],
    resolution: float,
    map_x: float,
    map_y: float,
    map_yaw: float,
    reach: float,
) -> float: ...

def arc_pose(v: float, omega: float, t: float) -> tuple[float, float, float]: ...

class SafetyOptions:
    mode: int
    horizon: float
    margin: float
    people_margin: float
    people_time: float
    reaction: float
    v_max: float
    omega_max: float
    accel_max: float
    decel_max: float
    alpha_max: float
    emergency_decel: float
    v_samples: int
    omega_samples: int
    window_time: float
    vo_turn_time: float
    stop_margin: float
    slowdown_margin: float
    slowdown_ratio: float
    time_before_collision: float
    def __init__(self) -> None: ...

class SafetyCore:
    def __init__(self, footprint: FootprintCore, options: SafetyOptions) -> None: ...
    def step(
        self,
        v: float,
        omega: float,
        v0: float,
        omega0: float,
        dt: float,
        v_min: float,
        points: _Points,
        people_xy: npt.NDArray[np.float64],
        people_radius: npt.NDArray[np.float64],
        people_followed: npt.NDArray[np.bool_],
        people_step: float,
    ) -> tuple[float, float, bool, bool, int, int, float]: ...
    def times(
        self,
        v: float,
        omega: float,
        points: _Points,
        people_xy: npt.NDArray[np.float64],
        people_radius: npt.NDArray[np.float64],
        people_followed: npt.NDArray[np.bool_],
        people_step: float,
    ) -> tuple[float, float]: ...
    def limit(self, v: float, omega: float, v0: float, omega0: float, dt: float, v_min: float) -> tuple[float, float]: ...
    def clearance(self, x: float, y: float) -> float: ...
