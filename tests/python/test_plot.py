"""Pictures: what the plot helpers compute (cell colours, crops, identical runs, progress),
and that every picture writer produces a PNG or GIF."""

from __future__ import annotations

import numpy as np
import pytest

from atstar import maps, plot


def test_map_image_gives_each_cell_kind_its_own_shade():
    occ = np.array([[0, 100, -1], [0, 0, 0]], np.int8)
    grid = maps.GridMap(free=occ == 0, resolution=0.5, occupancy=occ)
    planned = grid.free.copy()
    planned[1, 0] = False  # inflation took this cell
    img, kinds = plot.map_image(grid, planned)
    assert tuple(img[0, 0]) == plot.FREE_RGB and tuple(img[0, 1]) == plot.OBSTACLE_RGB
    assert tuple(img[0, 2]) == plot.UNKNOWN_RGB and tuple(img[1, 0]) == plot.INFLATED_RGB
    assert len({plot.FREE_RGB, plot.OBSTACLE_RGB, plot.UNKNOWN_RGB, plot.INFLATED_RGB}) == 4
    assert kinds == {"free": True, "obstacle": True, "unknown": True, "inflated": True}
    # an unknown cell counted walkable (--unknown free) still shows as unknown
    img2, _ = plot.map_image(maps.GridMap(free=occ != 100, occupancy=occ))
    assert tuple(img2[0, 2]) == plot.UNKNOWN_RGB


def test_large_maps_are_cropped_around_the_path():
    path = np.array([[300, 400], [420, 610]])
    r0, r1, c0, c1 = plot._crop_box((2000, 2400), [path], max_cells=660)
    assert r0 <= 300 and r1 > 420 and c0 <= 400 and c1 > 610 and (r1 - r0) < 400 and (c1 - c0) < 400
    assert plot._crop_box((200, 300), [path[:1] // 10], max_cells=660) == (0, 200, 0, 300)  # small: whole
    assert plot._crop_box((2000, 2400), [], max_cells=660) == (0, 2000, 0, 2400)  # nothing to crop around


def test_map_axes_are_metres_from_the_origin():
    grid = maps.GridMap(free=np.ones((4, 6), bool), resolution=0.5, origin=(-2.0, -1.0, 0.0))
    axes = plot._MapAxes(grid, "m")
    x, y = axes.xy([(3, 0), (0, 5)])
    assert np.allclose(x, grid.cell_to_world([(3, 0), (0, 5)])[:, 0])
    assert np.allclose(y, grid.cell_to_world([(3, 0), (0, 5)])[:, 1])
    assert axes.extent(0, 4, 0, 6) == [-2.0, 1.0, -1.0, 1.0]
    with pytest.raises(ValueError, match="units"):
        plot._MapAxes(grid, "feet")


def test_pictures_are_written(tmp_path):
    from atstar import sim

    occ = np.zeros((30, 40), np.int8)
    occ[10:20, 15] = 100
    occ[:5, :5] = -1
    grid = maps.GridMap(free=occ == 0, resolution=0.1, origin=(-1.0, -1.0, 0.0), occupancy=occ)
    path = np.array([[25, 2], [25, 10], [5, 30]])
    assert plot.save_map(str(tmp_path / "m.png"), grid, paths=[("path", path)], start=(25, 2), goal=(5, 30))
    plot.save_paths_figure(str(tmp_path / "p.png"), grid.free, [("path", path)], start=(25, 2), goal=(5, 30))
    spec = sim.scenario("crossing")  # moving discs: drawn along their tracks
    spec["duration"] = 3.0
    a = sim.simulate(spec, "astar", seed=0, snapshot_every=5)
    b = sim.simulate(spec, "astar", seed=0)
    c = sim.simulate(spec, "vfh", seed=0)
    assert plot._twins([a, b, c]) == [None, "astar", None]
    plot.save_trajectories(str(tmp_path / "t.png"), [a, b, c], title="crossing")
    plot.save_headings(str(tmp_path / "h.png"), [a, b, c], title="crossing")
    calls = []
    plot.save_animation(str(tmp_path / "a.gif"), a, every=10, progress=lambda i, n: calls.append((i, n)))
    frames = plot.animation_frames(a, every=10)
    assert calls == [(i, frames) for i in range(1, frames + 1)]
    for name in ("m.png", "p.png", "t.png", "h.png"):
        assert (tmp_path / name).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n", name
    assert (tmp_path / "a.gif").read_bytes()[:6] == b"GIF89a"


def test_sweep_plots_with_no_collisions(tmp_path):
    hist = " ".join(["3"] + ["0"] * 89)
    rows = [{"planner": p, "max_heading_change_deg": 10.0 + i, "collisions": 0, "collisions_at_fault": 0, "collisions_struck": 0, "dgamma_hist": hist}
            for p in ("atstar", "astar") for i in range(3)]
    written = plot.save_sweep_plots(str(tmp_path), rows)
    assert [p.rsplit("/", 1)[-1] for p in written] == ["box_max_heading.png", "collision_rate.png", "cdf_dgamma.png"]
