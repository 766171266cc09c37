"""The command line, run in-process."""

from __future__ import annotations

import json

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
    assert set(metrics) == {"static", "moving"} and set(metrics["static"]) == {"atstar", "astar", "vfh"}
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
