"""The command line, run in-process."""

from __future__ import annotations

import json
import os
import re

import numpy as np
import pytest

from atstar import cli, maps


def test_demo_runs_the_paper_experiments(tmp_path, capsys):
    assert cli.main(["demo", "--out", str(tmp_path)]) == 0
    out = capsys.readouterr().out
    for word in ("static", "moving", "atstar", "astar", "vfh"):
        assert word in out
    for name in ("trajectories_static.png", "trajectories_moving.png", "headings_static.png", "headings_moving.png",
                 "window_replan.png"):
        assert (tmp_path / name).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n", name
    assert (tmp_path / "atstar_moving.gif").read_bytes()[:6] == b"GIF89a"
    metrics = json.loads((tmp_path / "metrics.json").read_text())["metrics"]
    assert set(metrics) == {"static", "moving"}
    assert set(metrics["static"]) == {"atstar", "astar", "atstar_paper", "astar_paper", "vfh"}
    assert (tmp_path / "log_static_atstar.csv").exists() and (tmp_path / "log_moving_vfh.npz").exists()


def test_run_command(tmp_path, capsys):
    assert cli.main(["run", "--scenario", "corridor", "--planner", "astar", "--out", str(tmp_path), "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["scenario"] == "corridor" and data["planner"] == "astar" and "max_heading_change_deg" in data["metrics"]
    assert (tmp_path / "trajectory_corridor_astar.png").exists()
    assert cli.main(["run", "--scenario", "nope", "--out", str(tmp_path)]) == 2
    assert "unknown name" in capsys.readouterr().err


def test_astar_command_writes_pictures_and_json(tmp_path, capsys):
    assert cli.main(["astar", "--out", str(tmp_path)]) == 0
    out = capsys.readouterr().out
    assert "octile (JPS)" in out and "4-connected" in out
    png = tmp_path / "astar.png"
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    data = json.loads((tmp_path / "astar.json").read_text())
    costs = {m["mode"]: m["cost"] for m in data["modes"]}
    # every octile mode finds the same optimal cost; 4-connected costs more
    assert costs["octile (JPS)"] == pytest.approx(costs["octile (plain A*)"])
    assert costs["octile (PreparedGrid)"] == pytest.approx(costs["octile (JPS)"], rel=1e-12)
    assert costs["4-connected"] > costs["octile (JPS)"]
    assert data["prepared_grid"]["landmarks"] == 8 and data["prepared_grid"]["nbytes"] > 0
    jps = next(m for m in data["modes"] if m["mode"] == "octile (JPS)")
    plain = next(m for m in data["modes"] if m["mode"] == "octile (plain A*)")
    assert jps["expansions"] < plain["expansions"]


def test_astar_json_flag(tmp_path, capsys):
    assert cli.main(["astar", "--out", str(tmp_path), "--json", "--seed", "3"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["map"]["seed"] == 3 and len(data["modes"]) == 5


def test_help_and_version(capsys):
    with pytest.raises(SystemExit) as exc:
        cli.main(["--help"])
    assert exc.value.code == 0
    assert "demo" in capsys.readouterr().out
    with pytest.raises(SystemExit):
        cli.main(["--version"])
    assert "atstar" in capsys.readouterr().out
    assert cli.main([]) == 2


def test_random_obstacles_is_seeded():
    a = maps.random_obstacles((40, 60), seed=5)
    b = maps.random_obstacles((40, 60), seed=5)
    c = maps.random_obstacles((40, 60), seed=6)
    assert a.shape == (40, 60) and a.dtype == np.bool_
    assert np.array_equal(a, b) and not np.array_equal(a, c)
    assert 0.05 < 1 - a.mean() < 0.9
    with pytest.raises(ValueError, match="shape"):
        maps.random_obstacles((0, 5))


def test_compare_command(capsys):
    assert cli.main(["compare", "--scenario", "static", "--planners", "atstar,astar", "--seeds", "2", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert set(data) == {"atstar", "astar"}
    assert len(data["atstar"]["per_seed"]) == 2 and "max_heading_change_deg" in data["atstar"]["mean"]
    per = [m["max_heading_change_deg"] for m in data["astar"]["per_seed"]]
    assert data["astar"]["mean"]["max_heading_change_deg"] == pytest.approx(sum(per) / 2, abs=1e-3)
    assert cli.main(["compare", "--scenario", "static", "--planners", "rrt"]) == 2
    assert "--planners" in capsys.readouterr().err
    assert cli.main(["compare", "--scenario", "static", "--seeds", "0"]) == 2


def _one_line_error(capsys):
    err = capsys.readouterr().err.strip()
    assert err and "\n" not in err, err
    assert "Traceback" not in err
    return err


@pytest.fixture()
def office(tmp_path):
    """A 6 m x 4 m room at negative coordinates: a wall, an unknown corner, 0.1 m cells."""
    occ = np.zeros((40, 60), np.int8)
    occ[10:30, 25:30] = 100
    occ[:8, 50:] = -1
    grid = maps.GridMap(free=occ == 0, resolution=0.1, origin=(-3.0, -2.0, 0.0), occupancy=occ)
    maps.save_ros_map(tmp_path / "office.yaml", grid)
    return tmp_path / "office.yaml"


def test_plan_accepts_negative_world_coordinates_and_exports_the_path(office, tmp_path, capsys):
    csv_path = tmp_path / "path.csv"
    assert cli.main(["plan", str(office), "--start", "-2.5,-1.0", "--goal", "2.5,-1.0", "--out",
                     str(tmp_path / "p.png"), "--path-csv", str(csv_path), "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    g = maps.load_map(office)
    assert data["start_cell"] == g.world_to_cell((-2.5, -1.0)).tolist() == [29, 5]
    path_m = np.array(data["path_m"])
    assert path_m.shape == (data["cells"], 2)
    assert np.allclose(path_m[0], (-2.45, -0.95)) and np.allclose(path_m[-1], (2.55, -0.95))  # cell centres
    assert g.world_to_cell(path_m).tolist()[0] == data["start_cell"]
    rows = csv_path.read_text().strip().splitlines()
    assert rows[0] == "x_m,y_m" and len(rows) == 1 + data["cells"]
    assert np.allclose(np.array([r.split(",") for r in rows[1:]], float), path_m)
    assert len(data["smoothed_m"]) >= 2 and np.allclose(data["smoothed_m"][0], path_m[0])
    # the negative form works with --cells too, and --start=... as argparse spells it
    assert cli.main(["plan", str(office), "--start=-2.5,-1.0", "--goal", "2.5,-1", "--out", str(tmp_path / "p.png")]) == 0


@pytest.mark.parametrize(
    ("start", "extra", "message"),
    [
        ("-3.5,0", [], r"--start \(-3.5, 0\) is outside the map: x -3.00..3.00 m, y -2.00..2.00 m"),
        ("0,2.0", [], r"--start \(0, 2\) is outside the map"),
        ("2.5,1.5", [], r"--start \(2.5, 1.5\) m \(cell \(4, 55\)\) is in an unknown \(unmapped\) part of the map; "
                        r"--unknown free"),
        ("-0.3,0", [], r"is an obstacle cell"),
        ("-0.6,0", ["--inflate", "0.2"], r"is within --inflate 0.2 m of an obstacle"),
        ("45,5", ["--cells"], r"--start \(45, 5\) is outside the map's grid: rows 0..39, cols 0..59"),
        ("1,2,3", [], r"--start: expected two numbers X,Y"),
    ],
)
def test_plan_names_bad_endpoints_in_one_line(office, tmp_path, capsys, start, extra, message):
    goal = "10,10" if "--cells" in extra else "2.5,-1.0"
    assert cli.main(["plan", str(office), "--start", start, "--goal", goal, "--out", str(tmp_path / "p.png"),
                     *extra]) == 2
    err = _one_line_error(capsys)
    assert re.search(message, err), err
    assert not (tmp_path / "p.png").exists()


def test_unknown_start_is_walkable_with_unknown_free(office, tmp_path, capsys):
    assert cli.main(["plan", str(office), "--start", "2.5,1.5", "--goal", "2.5,-1.0", "--unknown", "free",
                     "--out", str(tmp_path / "p.png")]) == 0


def test_run_rejects_missing_files_and_unwritable_folders_before_simulating(tmp_path, capsys, monkeypatch):
    import atstar.sim

    def no_simulation(*a, **k):
        raise AssertionError("simulated although the command should have failed first")

    monkeypatch.setattr(atstar.sim, "simulate", no_simulation)
    assert cli.main(["run", "--scenario", "nosuch.yaml", "--out", str(tmp_path)]) == 2
    assert "the file 'nosuch.yaml' does not exist" in _one_line_error(capsys)
    assert cli.main(["run", "--scenario", str(tmp_path / "sub" / "scene.json")]) == 2
    assert "does not exist" in _one_line_error(capsys)
    (tmp_path / "afile").write_text("")
    assert cli.main(["run", "--scenario", "static", "--out", str(tmp_path / "afile" / "out")]) == 2
    assert "--out: cannot write to the folder" in _one_line_error(capsys)


def test_every_planner_of_the_simulator_is_accepted(tmp_path, capsys):
    from atstar.sim import PLANNERS

    scene = tmp_path / "short.yaml"
    scene.write_text("name: short\nduration: 1.0\nperson: {kind: static, x: 3.0, y: 0.0}\n"
                     "obstacles: [{type: box, x: 1.5, y: 0.0, width: 0.3, height: 0.6}]\n")
    for planner in PLANNERS:
        assert cli.main(["run", "--scenario", str(scene), "--planner", planner, "--out", str(tmp_path), "--json"]) == 0
        assert json.loads(capsys.readouterr().out)["planner"] == planner
    assert cli.main(["compare", "--scenario", str(scene), "--planners", ",".join(PLANNERS), "--seeds", "1",
                     "--json"]) == 0
    assert set(json.loads(capsys.readouterr().out)) == set(PLANNERS)


def test_ctrl_c_is_one_line_and_exit_130(tmp_path, capsys, monkeypatch):
    import atstar.sim
    import atstar.sweep

    def interrupted(*a, **k):
        raise KeyboardInterrupt

    monkeypatch.setattr(atstar.sim, "simulate", interrupted)
    assert cli.main(["run", "--scenario", "static", "--out", str(tmp_path)]) == 130
    assert _one_line_error(capsys) == "atstar run: interrupted"
    monkeypatch.setattr(atstar.sweep, "run_sweep", interrupted)
    assert cli.main(["sweep", "--scenarios", "1", "--out", str(tmp_path / "sw")]) == 130
    err = _one_line_error(capsys)
    assert err.startswith("atstar sweep: interrupted:") and "--resume" in err


def test_argparse_errors_are_one_line(capsys):
    with pytest.raises(SystemExit) as exc:
        cli.main(["plan"])
    assert exc.value.code == 2
    err = _one_line_error(capsys)
    assert err.startswith("atstar plan: error:") and "--help" in err
    with pytest.raises(SystemExit):
        cli.main(["run", "--scenario", "static", "--planner", "rrt"])
    assert "invalid choice" in _one_line_error(capsys)


def test_sweep_help_and_progress_eta(capsys):
    with pytest.raises(SystemExit):
        cli.main(["sweep", "--help"])
    out = capsys.readouterr().out
    assert "95 % Student-t intervals" in " ".join(out.split()) and "%%" not in out
    bar = cli.Progress(10, "work")
    for _ in range(10):
        bar.advance()
    lines = capsys.readouterr().err.strip().splitlines()
    assert lines[-1].startswith("work: 100%  10/10") and lines[-1].endswith("done")
    assert any("ETA" in line for line in lines[:-1])


def test_tables_size_their_columns_from_the_content():
    from atstar.cli._common import metrics_table, text_table
    from atstar.sim import METRIC_KEYS

    metrics = dict.fromkeys(METRIC_KEYS, 12.9)
    table = metrics_table([("biwi_hotel:231", "heading_penalty", metrics), ("static", "atstar", metrics)])
    head, rule, *rows = table.splitlines()
    assert rows[0].split()[:3] == ["biwi_hotel:231", "heading_penalty", "12.9"], rows[0]
    assert rows[1].split()[:2] == ["static", "atstar"]
    assert len({len(head), len(rule), *map(len, rows)}) == 1  # every line as wide: the columns line up
    assert head.index("planner") == rows[0].index("heading_penalty") == rows[1].index("atstar")
    wide = text_table(["group", "runs"], [["heading_penalty 20.0 1.5 0.5 0.01", "12"], ["vfh", "3"]], "lr")
    lines = wide.splitlines()
    assert lines[2].split() == ["heading_penalty", "20.0", "1.5", "0.5", "0.01", "12"]
    assert len({len(line) for line in lines}) == 1 and lines[3].endswith(" 3")


def test_output_file_names_are_safe_on_every_system(tmp_path, capsys):
    scene = tmp_path / "scene.yaml"
    scene.write_text('name: "biwi hotel:5/b"\nduration: 1.0\nperson: {kind: static, x: 3.0, y: 0.0}\n')
    out = tmp_path / "out"
    assert cli.main(["run", "--scenario", str(scene), "--gif", "--out", str(out), "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["scenario"] == "biwi hotel:5/b"  # the id itself is kept
    names = sorted(p.name for p in out.iterdir())
    assert "trajectory_biwi_hotel_5_b_atstar.png" in names, names
    assert all(re.fullmatch(r"[A-Za-z0-9._-]+", n) for n in names), names
    from atstar._files import safe_file_name

    assert safe_file_name("trajectory_biwi_hotel:5_atstar.png") == "trajectory_biwi_hotel_5_atstar.png"
    assert safe_file_name('a<b>c"d|e?f*g\\h') == "a_b_c_d_e_f_g_h"


def test_plan_refuses_nan_cells_and_reports_cells_without_a_resolution(tmp_path, capsys):
    from atstar import data

    grid = np.ones((10, 10))
    grid[5, 5] = np.nan
    np.save(tmp_path / "nan.npy", grid)
    assert cli.main(["plan", str(tmp_path / "nan.npy"), "--start", "0,0", "--goal", "9,9", "--cells",
                     "--out", str(tmp_path / "p.png")]) == 2
    err = _one_line_error(capsys)
    assert "nan.npy" in err and "nan at cell (5, 5)" in err and "not finite" in err, err
    with pytest.raises(ValueError, match=r"nan\.npy: value nan at cell \(5, 5\)"):
        maps.load_map(tmp_path / "nan.npy")
    # a MovingAI map has no resolution: lengths in cells only, none in metres
    rooms = data.path("rooms.map")
    assert cli.main(["plan", rooms, "--start", "1,1", "--goal", "62,62", "--cells", "--out",
                     str(tmp_path / "r.png")]) == 0
    out = capsys.readouterr().out
    assert "length 113.40 cells," in out and " m," not in out and "113.40 m" not in out, out
    assert cli.main(["plan", rooms, "--start", "1,1", "--goal", "62,62", "--cells", "--out",
                     str(tmp_path / "r.png"), "--json"]) == 0
    result = json.loads(capsys.readouterr().out)
    assert result["length_cells"] == pytest.approx(113.40, abs=0.01)
    assert result["length_m"] is None and result["resolution_m"] is None and result["path_m"] is None
    assert not maps.load_map(rooms).has_resolution and maps.load_map(data.path("office.yaml")).has_resolution


def test_plan_takes_and_draws_world_coordinates_on_a_rotated_map(tmp_path, capsys):
    """stata's map has origin yaw 3.14: a start typed in world metres is that point, drawn there."""
    free = np.ones((40, 60), bool)
    free[10:30, 25:30] = False
    grid = maps.GridMap(free=free, resolution=0.1, origin=(10.0, 20.0, 3.14))
    maps.save_ros_map(tmp_path / "turned.yaml", grid)
    loaded = maps.load_map(tmp_path / "turned.yaml")
    start, goal = (9.3, 19.2), (5.2, 17.4)
    assert cli.main(["plan", str(tmp_path / "turned.yaml"), "--start", f"{start[0]},{start[1]}", "--goal",
                     f"{goal[0]},{goal[1]}", "--out", str(tmp_path / "p.png"), "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["start_cell"] == loaded.world_to_cell(start).tolist()
    first, last = np.array(data["path_m"][0]), np.array(data["path_m"][-1])
    assert np.hypot(*(first - start)) < 0.08 and np.hypot(*(last - goal)) < 0.08  # within a cell's half-diagonal


def test_no_path_has_its_own_exit_code(tmp_path, capsys):
    from atstar.cli._common import EXIT_NO_PATH, EXIT_USAGE

    assert EXIT_NO_PATH not in (0, EXIT_USAGE, 130)
    free = np.ones((20, 30), bool)
    free[:, 14:16] = False  # a wall from top to bottom
    maps.save_ros_map(tmp_path / "split.yaml", free, resolution=0.1)
    argv = ["plan", str(tmp_path / "split.yaml"), "--start", "5,5", "--goal", "5,25", "--cells", "--out",
            str(tmp_path / "p.png")]
    assert cli.main(argv) == EXIT_NO_PATH
    assert "no path" in capsys.readouterr().out and (tmp_path / "p.png").exists()  # still drawn
    assert cli.main([*argv, "--json", "--planner", "atstar"]) == EXIT_NO_PATH
    assert json.loads(capsys.readouterr().out)["found"] is False
    with pytest.raises(SystemExit):
        cli.main(["plan", "--help"])
    text = " ".join(capsys.readouterr().out.split())
    assert f"{EXIT_NO_PATH} no path" in text and f"{EXIT_USAGE} bad input" in text, text


def test_ctrl_c_while_writing_leaves_no_partial_file(tmp_path, capsys, monkeypatch):
    """Ctrl-C during the GIF of atstar demo: no atstar_moving.gif with some of its frames, no temporary file."""
    from atstar import plot

    write_gif = plot.save_animation

    def interrupted_half_way(filename, run, *, every=2, fps=10, progress=None):
        def stop(i, n):
            if i == n // 2:
                raise KeyboardInterrupt
        write_gif(filename, run, every=every, fps=fps, progress=stop)

    monkeypatch.setattr(plot, "save_animation", interrupted_half_way)
    assert cli.main(["demo", "--out", str(tmp_path), "--json"]) == 130
    assert not (tmp_path / "atstar_moving.gif").exists()
    assert not [p.name for p in tmp_path.iterdir() if p.name.startswith(".")], list(tmp_path.iterdir())
    assert (tmp_path / "trajectories_static.png").exists()  # what was finished before stays


def test_every_writer_replaces_its_file_whole(tmp_path):
    from atstar._files import replacing

    target = tmp_path / "metrics.json"
    target.write_text("old")
    with pytest.raises(KeyboardInterrupt), replacing(target) as part:
        assert os.path.dirname(part) == str(tmp_path) and part.endswith(".json")
        with open(part, "w") as fh:
            fh.write("half")
        raise KeyboardInterrupt
    assert target.read_text() == "old" and sorted(os.listdir(tmp_path)) == ["metrics.json"]
    with replacing(target) as part, open(part, "w") as fh:
        fh.write("new")
    assert target.read_text() == "new" and sorted(os.listdir(tmp_path)) == ["metrics.json"]
