"""Pictures: what the plot helpers compute (cell colours, crops, identical runs, progress),
and that every picture writer produces a PNG or GIF."""

from __future__ import annotations

import math

import numpy as np
import pytest
from matplotlib.colors import to_rgb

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
    r0, r1, c0, c1 = plot._maps._crop_box((2000, 2400), [path], max_cells=660)
    assert r0 <= 300 and r1 > 420 and c0 <= 400 and c1 > 610 and (r1 - r0) < 400 and (c1 - c0) < 400
    assert plot._maps._crop_box((200, 300), [path[:1] // 10], max_cells=660) == (0, 200, 0, 300)  # small: whole
    assert plot._maps._crop_box((2000, 2400), [], max_cells=660) == (0, 2000, 0, 2400)  # nothing to crop around


def test_map_axes_are_metres_from_the_origin():
    grid = maps.GridMap(free=np.ones((4, 6), bool), resolution=0.5, origin=(-2.0, -1.0, 0.0))
    axes = plot._maps._MapAxes(grid, "m")
    x, y = axes.xy([(3, 0), (0, 5)])
    assert np.allclose(x, grid.cell_to_world([(3, 0), (0, 5)])[:, 0])
    assert np.allclose(y, grid.cell_to_world([(3, 0), (0, 5)])[:, 1])
    assert axes.extent(0, 4, 0, 6) == [-2.0, 1.0, -1.0, 1.0]
    with pytest.raises(ValueError, match="units"):
        plot._maps._MapAxes(grid, "feet")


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
    assert plot._runs._twins([a, b, c]) == [None, "astar", None]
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


# ------------------------------------------------------------------ what a figure shows (its artists)


@pytest.fixture()
def figures(monkeypatch):
    """The figures the plot helpers write, kept for a look at their artists."""
    kept = []
    write = plot._base.finish

    def keep(fig, filename, dpi=None):
        kept.append(fig)
        return write(fig, filename, dpi)

    monkeypatch.setattr(plot._base, "finish", keep)  # every picture is written by it
    return kept


def _line(ax, label):
    found = [ln for ln in ax.get_lines() if ln.get_label() == label]
    assert found, f"no line labelled {label!r}: {[ln.get_label() for ln in ax.get_lines()]}"
    return found[0]


def test_a_rotated_map_is_drawn_in_world_coordinates(tmp_path, figures):
    """Origin yaw 180 deg (as stata's map): a start typed in world metres is drawn at those metres,
    and so is every cell of the image."""
    rows, cols, res = 40, 60, 0.1
    grid = maps.GridMap(free=np.ones((rows, cols), bool), resolution=res, origin=(10.0, 20.0, math.pi))
    start = tuple(int(v) for v in grid.world_to_cell((9.03, 19.52), strict=True))
    goal = tuple(int(v) for v in grid.world_to_cell((5.0, 17.0), strict=True))
    plot.save_map(str(tmp_path / "r.png"), grid, paths=[("path", np.array([start, goal]))], start=start, goal=goal)
    ax = figures[-1].axes[0]
    x_start, y_start = grid.cell_to_world(start)
    assert any(np.allclose(ln.get_xydata(), [[x_start, y_start]]) for ln in ax.get_lines())
    assert ax.get_xlabel() == "x (m)" and ax.get_ylabel() == "y (m)"
    x0, x1, y0, y1 = grid.extent()  # x 4..10, y 16..20
    assert sorted(ax.get_xlim()) == pytest.approx([x0, x1]) and sorted(ax.get_ylim()) == pytest.approx([y0, y1])
    # the image's cell (row 0, col 0) is drawn where cell_to_world puts it
    image = ax.get_images()[0]
    to_data = image.get_transform() - ax.transData
    left, right, bottom, top = image.get_extent()
    corner = (left + (right - left) * 0.5 / cols, top - (top - bottom) * 0.5 / rows)
    assert to_data.transform(corner) == pytest.approx(grid.cell_to_world((0, 0)))


def test_a_cropped_plan_draws_nothing_outside_the_crop(tmp_path, figures):
    import atstar

    free = maps.random_obstacles((1000, 1000), seed=3)
    free[490:511, 490:521] = True
    skeleton = atstar.thin(free)
    grid = maps.GridMap(free=free, resolution=0.05)
    plot.save_map(str(tmp_path / "c.png"), grid, paths=[("path", np.array([[500, 495], [500, 515]]))],
                  start=(500, 495), goal=(500, 515), skeleton=skeleton)
    ax = figures[-1].axes[0]
    left, right, bottom, top = ax.get_images()[0].get_extent()
    assert ax.get_xlim() == pytest.approx((left, right)) and ax.get_ylim() == pytest.approx((bottom, top))
    sk = next(ln for ln in ax.get_lines() if ln.get_color() == plot.SKELETON_COLOR).get_xydata()
    assert len(sk) and (sk[:, 0] >= left).all() and (sk[:, 0] <= right).all()
    assert (sk[:, 1] >= bottom).all() and (sk[:, 1] <= top).all()
    assert len(sk) < skeleton.sum()


def test_the_window_picture_shows_every_legend_entry(tmp_path, figures):
    """Candidates, the new heading and the A* heading sit on top of the paths, in colours of their own."""
    import atstar

    window = np.ones((50, 50), dtype=bool)
    window[19:32, 6:12] = False
    planner = atstar.ATStarPlanner(heading_threshold=math.radians(30), lookahead=4.0)
    plan = planner.plan(window, (25, 0), (27, 49), prev_heading=-0.7)
    assert plan.branch == "connection"
    snapshot = {"free": window, "plan": plan, "goal": (27, 49), "prev_window": -0.7}
    plot.save_window(str(tmp_path / "w.png"), snapshot)
    ax = figures[-1].axes[0]
    paths = [_line(ax, "A* path"), _line(ax, "connection path (smoothed)")]
    top_of_paths = max(p.get_zorder() for p in paths)
    path_colours = {tuple(np.round(to_rgb(p.get_color()), 3)) for p in paths}
    for label in ("candidates r_i", "new heading", "A* heading", "connection point"):
        artist = _line(ax, label)
        assert artist.get_zorder() > top_of_paths, label
        if label != "connection point":
            assert tuple(np.round(to_rgb(artist.get_color()), 3)) not in path_colours, label
    ring, dot = _line(ax, "candidates r_i"), _line(ax, "connection point")
    assert ring.get_markersize() > dot.get_markersize() + 3 and ring.get_zorder() > dot.get_zorder()
    assert _line(ax, "new heading").get_linewidth() >= 2 and _line(ax, "A* heading").get_linewidth() >= 2


def test_heading_plots_draw_the_threshold_of_each_planner_shown(tmp_path, figures):
    from atstar import sim
    from atstar.follow import FollowerConfig

    spec = sim.scenario("moving")
    spec["duration"] = 2.0
    runs = [sim.simulate(spec, p, seed=0) for p in ("atstar", "atstar_paper", "astar")]
    cfg = FollowerConfig()
    plot.save_headings(str(tmp_path / "h.png"), runs, config=cfg)
    lower = figures[-1].axes[1]
    lines = {ln.get_label(): ln.get_ydata()[0] for ln in lower.get_lines() if "threshold" in ln.get_label()}
    assert lines == {f"atstar threshold {cfg.atstar_threshold_deg:g}°": cfg.atstar_threshold_deg,
                     f"atstar_paper threshold {cfg.heading_threshold_deg:g}°": cfg.heading_threshold_deg}
    plot.save_headings(str(tmp_path / "h1.png"), runs[:1])  # the default config's recommended AT*: 15 deg
    lower = figures[-1].axes[1]
    assert [ln.get_ydata()[0] for ln in lower.get_lines() if "threshold" in ln.get_label()] == [15.0]


def test_every_curve_of_the_sweep_cdf_is_visible(tmp_path, figures):
    """Identical CDFs (atstar and homotopy often are) still show: each planner its own line style and
    marker, atstar drawn on top."""
    from atstar.sim import PLANNERS

    hist = " ".join(["3", "1"] + ["0"] * 88)
    rows = [{"planner": p, "max_heading_change_deg": 10.0, "collisions": 0, "collisions_at_fault": 0,
             "collisions_struck": 0, "dgamma_hist": hist} for p in PLANNERS]
    plot.save_sweep_plots(str(tmp_path), rows)
    ax = figures[-1].axes[0]
    curves = {ln.get_label(): ln for ln in ax.get_lines() if ln.get_label() in PLANNERS}
    assert set(curves) == set(PLANNERS)
    styles = {(str(ln.get_linestyle()), str(ln.get_marker())) for ln in curves.values()}
    assert len(styles) == len(PLANNERS)
    assert curves["atstar"].get_zorder() > max(ln.get_zorder() for p, ln in curves.items() if p != "atstar")


def _map_scene(tmp_path):
    """A corridor of a map at y = 3.5 m (beyond the GIF's former -3..3 m) and a walker."""
    free = np.ones((100, 200), dtype=bool)  # 10 x 5 m, 5 cm cells, lower-left at (-1, 0)
    free[:2, :] = free[-2:, :] = False
    free[:, :2] = free[:, -2:] = False
    free[40:60, 60:140] = False  # a block in the middle: y from 2 to 3 m, x from 2 to 6 m
    maps.save_ros_map(tmp_path / "hall.yaml", free, resolution=0.05, origin=(-1.0, 0.0, 0.0))
    (tmp_path / "hall_scene.yaml").write_text(
        "map: hall.yaml\nduration: 3\nrobot: {x: 0.0, y: 3.5}\n"
        "person: {kind: line, x: 1.5, y: 3.5, velocity: [1.0, 0.0]}\n"
        "obstacles: [{type: disc, r: 0.3, track: [[0, 8.0, 4.2], [3, 5.0, 4.2]]}]\n")
    from atstar import sim

    return sim.simulate(sim.load_scenario(tmp_path / "hall_scene.yaml"), "atstar", seed=0, snapshot_every=5)


def test_run_pictures_draw_the_map_and_people_as_people(tmp_path, figures):
    run = _map_scene(tmp_path)
    plot.save_trajectories(str(tmp_path / "t.png"), [run])
    ax = figures[-1].axes[0]
    assert ax.get_images(), "the map is drawn"
    labels = [t.get_text() for t in ax.get_legend().get_texts()]
    assert any(lab.startswith("other people") for lab in labels), labels
    assert "obstacle" not in labels  # the walker is not a static obstacle (the map's walls are "map wall")
    assert any(lab.startswith("map") for lab in labels), labels
    # the GIF's world panel: the map, the corridor at y = 3.5 m in view, labelled axes, the walker where it is
    fig, ax = plot._base.pyplot().subplots()
    snap = run.snapshots[-1]
    plot.draw_run_world(ax, run, snap)
    lo, hi = ax.get_ylim()
    assert lo < 3.0 and hi > 4.2 and ax.get_xlabel() == "x (m)" and ax.get_ylabel() == "y (m)"
    assert ax.get_images()
    walker = run.world.discs[0].center(float(snap["t"]))
    from matplotlib.patches import Circle

    assert any(isinstance(p, Circle) and np.allclose(p.center, walker) for p in ax.patches)
