"""Sweeps: identical rows however they run, the CSV schema, early errors, resume."""

from __future__ import annotations

import csv

import pytest

from atstar import cli
from atstar.sweep import COLUMNS, SweepSpec, run_sweep, summarize, tasks

SPEC = SweepSpec(scenarios=2, planners=["atstar", "hysteresis"], grid={"heading_threshold_deg": [20, 40]}, duration=6.0)


def strip(rows):
    # wall-clock timings are the only columns that may differ between runs
    return [{k: v for k, v in r.items() if k not in ("planner_ms_mean", "planner_ms_p99")} for r in rows]


def test_same_rows_for_1_and_2_workers_and_dask(tmp_path):
    one = run_sweep(SPEC, str(tmp_path / "one.csv"), workers=1)
    two = run_sweep(SPEC, str(tmp_path / "two.csv"), workers=2)
    assert len(one) == len(tasks(SPEC)) == 8
    assert strip(one) == strip(two)
    from dask.distributed import LocalCluster

    with LocalCluster(n_workers=1, threads_per_worker=2, processes=False, dashboard_address=None) as cluster:
        on_dask = run_sweep(SPEC, str(tmp_path / "dask.csv"), dask=cluster.scheduler_address)  # as --dask does
    assert strip(on_dask) == strip(one)


def test_csv_schema(tmp_path):
    run_sweep(SPEC, str(tmp_path / "rows.csv"))
    with open(tmp_path / "rows.csv", newline="") as fh:
        reader = csv.DictReader(fh)
        rows = list(reader)
    assert reader.fieldnames == COLUMNS
    assert {r["planner"] for r in rows} == {"atstar", "hysteresis"}
    assert {float(r["heading_threshold_deg"]) for r in rows} == {20.0, 40.0}
    assert all(len(r["dgamma_hist"].split()) == 90 for r in rows)
    summary = summarize(run_sweep(SPEC, str(tmp_path / "rows.csv"), resume=True), by=["planner"])
    assert {s["planner"] for s in summary} == {"atstar", "hysteresis"} and all(s["runs"] == 4 for s in summary)


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"grid": {"speed": [1.0]}}, "unknown parameter 'speed'"),
        ({"grid": {"lookahead": []}}, "non-empty list"),
        ({"grid": {"lookahead": [0.0]}}, r"value 0.0 is not a number in \[1.0, 20.0\]"),
        ({"grid": {"laser_noise": [float("nan")]}}, "is not a number"),
        ({"planners": ["rrt"]}, "planners"),
        ({"scenarios": 0}, "scenarios"),
    ],
)
def test_bad_grid_fails_before_any_work(kwargs, message):
    with pytest.raises(ValueError, match=message):
        SweepSpec(**kwargs)


def test_interrupted_sweep_keeps_rows_and_resumes(tmp_path):
    path = str(tmp_path / "rows.csv")

    def stop_after_three(done, total):
        if done == 3:
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        run_sweep(SPEC, path, progress=stop_after_three)
    with open(path) as fh:
        assert len(fh.read().strip().splitlines()) == 1 + 3  # header and the rows written so far
    with pytest.raises(ValueError, match="exists"):
        run_sweep(SPEC, path)
    resumed = run_sweep(SPEC, path, resume=True)
    full = run_sweep(SPEC, str(tmp_path / "full.csv"))
    assert strip(resumed) == strip(full)


def test_sweep_command(tmp_path, capsys):
    out = tmp_path / "sw"
    assert cli.main(["sweep", "--scenarios", "1", "--planners", "atstar,astar", "--duration", "5", "--out", str(out),
                     "--json"]) == 0
    import json

    data = json.loads(capsys.readouterr().out)
    assert data["tasks"] == 2 and {s["planner"] for s in data["summary"]} == {"atstar", "astar"}
    for name in ("rows.csv", "summary.csv", "box_max_heading.png", "collision_rate.png", "cdf_dgamma.png"):
        assert (out / name).exists(), name
    assert cli.main(["sweep", "--grid", "lookahead=0", "--out", str(tmp_path / "bad")]) == 2
    assert "lookahead" in capsys.readouterr().err
    assert not (tmp_path / "bad" / "rows.csv").exists()  # nothing ran


@pytest.mark.parametrize("workers", [1, 2])
def test_ctrl_c_stops_the_workers_and_keeps_finished_rows(tmp_path, workers):
    import multiprocessing

    path = str(tmp_path / "rows.csv")
    huge = SweepSpec(scenarios=100_000_000, planners=["astar"], duration=1.0)  # lazily generated: starts at once
    seen = []

    def interrupt(done, total):
        seen.append((done, total))
        if done == 2:
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        run_sweep(huge, path, workers=workers, progress=interrupt)
    assert seen[-1] == (2, 100_000_000)
    assert multiprocessing.active_children() == []  # the pool's workers were stopped, nothing runs on
    with open(path) as fh:
        rows = list(csv.DictReader(fh))
    assert len(rows) == 2 and {int(r["task"]) for r in rows} <= {0, 1, 2, 3, 4, 5}


def test_tasks_are_generated_lazily():
    from atstar.sweep import iter_tasks, task_count

    spec = SweepSpec(scenarios=10**9, planners=["atstar", "vfh"], grid={"lookahead": [2, 4]})
    it = iter_tasks(spec)
    first = [next(it) for _ in range(5)]
    assert [t["task"] for t in first] == [0, 1, 2, 3, 4]
    assert [(t["scenario"], t["lookahead"], t["planner"]) for t in first] == [
        ("random-0", 2, "atstar"), ("random-0", 2, "vfh"), ("random-0", 4, "atstar"), ("random-0", 4, "vfh"),
        ("random-1", 2, "atstar")]
    assert [t["seed"] for t in first] == [0, 0, 1, 1, 1009]  # the same seed for every planner of a scene
    assert task_count(spec) == 4 * 10**9
    assert tasks(SPEC) == list(iter_tasks(SPEC)) and len(tasks(SPEC)) == task_count(SPEC)


def _without_dask(monkeypatch):
    """Imports of dask fail, as on an installation without the dask extra."""
    import sys

    for name in [m for m in sys.modules if m == "dask" or m.startswith("dask.")]:
        monkeypatch.delitem(sys.modules, name)
    monkeypatch.setitem(sys.modules, "dask", None)
    monkeypatch.setitem(sys.modules, "dask.distributed", None)


def test_dask_without_dask_is_one_line_naming_the_extra_and_leaves_nothing(tmp_path, capsys, monkeypatch):
    import re

    from conftest import REPO

    _without_dask(monkeypatch)
    out = tmp_path / "z"
    argv = ["sweep", "--scenarios", "1", "--planners", "astar", "--duration", "2", "--dask", "tcp://127.0.0.1:1",
            "--out", str(out)]
    assert cli.main(argv) == 2
    err = capsys.readouterr().err
    assert len(err.strip().splitlines()) == 1 and "Traceback" not in err
    extra = re.search(r"atstar\[(\w+)\]", err)
    assert extra and "--dask" in err, err
    pyproject = (REPO / "pyproject.toml").read_text()
    assert re.search(rf"^{extra.group(1)} = \[\s*\"dask\[distributed\]", pyproject, flags=re.MULTILINE), \
        "the extra the message names installs dask.distributed"
    assert not out.exists()  # nothing left behind: a rerun starts afresh
    assert cli.main(argv) == 2 and "--resume" not in capsys.readouterr().err
    with pytest.raises(ImportError, match=r"atstar\[dask\]"):  # the API says so too, before touching the file
        run_sweep(SPEC, str(tmp_path / "api.csv"), dask="tcp://127.0.0.1:1")
    assert not (tmp_path / "api.csv").exists()


def test_an_existing_sweep_is_named_in_cli_words(tmp_path, capsys):
    out = tmp_path / "sw"
    argv = ["sweep", "--scenarios", "1", "--planners", "astar", "--duration", "2", "--workers", "1", "--out", str(out),
            "--json"]
    assert cli.main(argv) == 0
    capsys.readouterr()
    assert cli.main(argv) == 2
    err = capsys.readouterr().err
    assert "--resume" in err and "resume=True" not in err, err


def test_a_sweep_whose_first_run_fails_leaves_no_csv(tmp_path, monkeypatch):
    import atstar.sweep as sweep_module

    def broken(task, duration=25.0):
        raise RuntimeError("a planner broke")

    monkeypatch.setattr(sweep_module, "run_task", broken)
    with pytest.raises(RuntimeError):
        run_sweep(SPEC, str(tmp_path / "rows.csv"))
    assert not (tmp_path / "rows.csv").exists()  # so the same command can be run again without --resume
