"""The simulator's ray casting in C++ (ALGORITHM.md §10): rays against segments
and discs equal the former numpy caster bit for bit, and rays against a grid
map's squares equal a brute-force reference built from GridMap's own cell
geometry."""

from __future__ import annotations

import math

import numpy as np
import pytest
from raycast_reference import numpy_cast_rays

import atstar.sim as sim
from atstar import data, maps
from atstar.sim.sensors import cast_rays, cast_rays_grid


def test_cast_rays_equals_the_numpy_caster_bit_for_bit():
    rng = np.random.default_rng(7)
    hits = 0
    for trial in range(200):
        segments = rng.uniform(-6, 6, (int(rng.integers(0, 25)), 4))
        n = int(rng.integers(0, 8))
        circles = np.column_stack([rng.uniform(-6, 6, (n, 2)), rng.uniform(0.1, 1.5, n)])
        # every fourth origin inside a disc (the exit counts)
        origin = tuple(circles[0, :2] + 0.05) if trial % 4 == 0 and n else tuple(rng.uniform(-3, 3, 2))
        angles = rng.uniform(-4, 4, 181)
        got = cast_rays(origin, angles, segments, circles, 8.0)
        want = numpy_cast_rays(origin, angles, segments, circles, 8.0)
        assert np.array_equal(got, want), trial
        hits += np.isfinite(got).sum()
    assert hits > 10000
    # every built-in scene, as the laser sees it
    for name in sorted(sim.SCENARIOS):
        world = sim.build_world(sim.scenario(name))
        circles = np.vstack([world.circles(), [[world.person.x, world.person.y, world.person.radius]]])
        angles = sim.Laser().angles + 0.3
        assert np.array_equal(cast_rays((0.1, -0.2), angles, world.segments(), circles, 8.0),
                              numpy_cast_rays((0.1, -0.2), angles, world.segments(), circles, 8.0)), name


def square_reference(grid_map, obstacles, origin, angles, max_range):
    """Brute force in world metres: each obstacle cell as the square around GridMap.cell_to_world's centre."""
    cells = np.argwhere(obstacles)
    centre = grid_map.cell_to_world(cells)
    yaw, h = grid_map.origin[2], grid_map.resolution / 2
    u = np.array([math.cos(yaw), math.sin(yaw)]) * h  # the map's x axis
    v = np.array([-math.sin(yaw), math.cos(yaw)]) * h  # its y axis
    corners = [centre - u - v, centre + u - v, centre + u + v, centre - u + v]
    segments = np.concatenate([np.hstack([corners[k], corners[(k + 1) % 4]]) for k in range(4)])
    out = numpy_cast_rays(origin, angles, segments, np.zeros((0, 3)), max_range)
    # an origin in (or on) an obstacle square gives 0
    rel = np.asarray(origin) - centre
    inside = (np.abs(rel @ u) <= h * h + 1e-12) & (np.abs(rel @ v) <= h * h + 1e-12)
    if inside.any():
        out[:] = 0.0
    return out


@pytest.mark.parametrize(("seed", "yaw"), [(1, 0.0), (2, 0.4), (3, -2.5)])
def test_cast_rays_grid_equals_brute_force_on_squares(seed, yaw):
    rng = np.random.default_rng(seed)
    hits = total = 0
    for trial in range(25):
        rows, cols = int(rng.integers(3, 20)), int(rng.integers(3, 20))
        obstacles = rng.random((rows, cols)) < rng.uniform(0.05, 0.3)
        grid_map = maps.GridMap(~obstacles, float(rng.uniform(0.05, 1.0)), (float(rng.uniform(-3, 3)),
                                                                            float(rng.uniform(-3, 3)), yaw))
        x0, x1, y0, y1 = grid_map.extent()
        origin = (float(rng.uniform(x0 - 1, x1 + 1)), float(rng.uniform(y0 - 1, y1 + 1)))
        angles = rng.uniform(-math.pi, math.pi, 40)
        max_range = math.inf if trial % 3 == 0 else float(rng.uniform(1, 10))
        got = cast_rays_grid(origin, angles, obstacles, grid_map.resolution, grid_map.origin, max_range)
        want = square_reference(grid_map, obstacles, origin, angles, max_range)
        assert np.array_equal(np.isinf(got), np.isinf(want)), trial
        finite = np.isfinite(want)
        assert np.allclose(got[finite], want[finite], rtol=0, atol=1e-9), trial
        hits += finite.sum()
        total += len(angles)
    assert 0.2 * total < hits < total


def test_cast_rays_grid_conventions():
    # 3 x 4 map of 0.5 m cells, origin (1, 2): cell (row, col) covers x in [1 + col/2, 1.5 + col/2],
    # y in [2 + (2 - row)/2, 2.5 + (2 - row)/2]; row 0 is the top (largest y)
    obstacles = np.zeros((3, 4), dtype=bool)
    obstacles[0, 3] = True  # x 2.5..3.0, y 3.0..3.5
    obstacles[2, 1] = True  # x 1.5..2.0, y 2.0..2.5
    res, origin = 0.5, (1.0, 2.0, 0.0)
    r = cast_rays_grid((0.0, 3.25), [0.0], obstacles, res, origin)
    assert r[0] == pytest.approx(2.5)  # straight along row 0 to the square at col 3
    assert cast_rays_grid((0.0, 2.5), [0.0], obstacles, res, origin)[0] == pytest.approx(1.5)  # along an edge: a hit
    assert cast_rays_grid((1.75, 2.25), [1.0], obstacles, res, origin)[0] == 0.0  # from inside an obstacle
    assert np.isinf(cast_rays_grid((0.0, 3.25), [0.0], obstacles, res, origin, max_range=2.0)[0])
    assert np.isinf(cast_rays_grid((0.0, 5.0), [0.0], obstacles, res, origin)[0])  # above the map: nothing
    # the same cell through GridMap's conversions
    grid_map = maps.GridMap(~obstacles, res, origin)
    assert tuple(grid_map.world_to_cell((2.75, 3.25))) == (0, 3)
    # a map turned by 90 degrees: its x axis is the world's y
    # (cell (0, 3) is then x -1.5..-1.0, y 2.5..3.0)
    turned = cast_rays_grid((-1.25, 0.0), [math.pi / 2], obstacles, res, (0.0, 1.0, math.pi / 2))
    assert turned[0] == pytest.approx(2.5)


def test_cast_rays_grid_on_a_ros_map():
    office = maps.load_map(data.path("office.yaml"))
    angles = np.linspace(-math.pi, math.pi, 24, endpoint=False)
    # (off the cells' edge lines: rays along an edge touch the squares on both sides, which the
    # segment reference does not see reliably; test_cast_rays_grid_conventions checks those exactly)
    got = cast_rays_grid((-0.97, 0.53), angles, ~office.free, office.resolution, office.origin, 8.0)
    want = square_reference(office, ~office.free, (-0.97, 0.53), angles, 8.0)
    assert np.array_equal(np.isinf(got), np.isinf(want))
    assert np.allclose(got[np.isfinite(got)], want[np.isfinite(want)], rtol=0, atol=1e-9)
    assert np.isfinite(got).sum() >= 12


def test_cast_rays_grid_bad_input():
    grid = np.zeros((4, 4), dtype=bool)
    with pytest.raises(ValueError, match="resolution"):
        cast_rays_grid((0, 0), [0.0], grid, 0.0)
    with pytest.raises(ValueError, match="map_origin"):
        cast_rays_grid((0, 0), [0.0], grid, 0.1, (0.0, 0.0, math.nan))
    with pytest.raises(TypeError, match="map_origin"):
        cast_rays_grid((0, 0), [0.0], grid, 0.1, (0.0, 0.0))
    with pytest.raises(ValueError, match="origin"):
        cast_rays_grid((math.inf, 0), [0.0], grid, 0.1)
    with pytest.raises(ValueError, match="max_range"):
        cast_rays_grid((0, 0), [0.0], grid, 0.1, max_range=-1.0)
    with pytest.raises(ValueError, match="obstacles"):
        cast_rays_grid((0, 0), [0.0], np.zeros((2, 2, 2)), 0.1)
    with pytest.raises(TypeError, match="angles"):
        cast_rays_grid((0, 0), ["ahead"], grid, 0.1)
    with pytest.raises(ValueError, match="segments"):
        cast_rays((0, 0), np.zeros(3), np.zeros((2, 3)), np.zeros((0, 3)), 8.0)
    with pytest.raises(ValueError, match="circles"):
        cast_rays((0, 0), np.zeros(3), np.zeros((0, 4)), np.zeros((1, 2)), 8.0)
    with pytest.raises(ValueError, match="angles"):
        cast_rays((0, 0), np.zeros((3, 2)), np.zeros((0, 4)), np.zeros((0, 3)), 8.0)
