"""The benchmark scripts as a user runs them: without the test dependencies, with the
shared data folders wherever the environment says. (What they measure is in the
README, never asserted here.)"""

from __future__ import annotations

import os
import subprocess
import sys

import pytest
from conftest import REPO

BENCHMARKS = sorted(p.name for p in (REPO / "benchmarks").glob("*.py") if not p.name.startswith("_"))


def _python(code, env=None, cwd=None):
    full = dict(os.environ, MPLBACKEND="Agg", **(env or {}))
    full.pop("PYTHONPATH", None)
    return subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120,
                          env=full, cwd=cwd or REPO)


@pytest.mark.parametrize("script", BENCHMARKS)
def test_benchmark_scripts_import_without_pytest(script):
    """`python benchmarks/X.py` must not need the test extra: pytest is blocked while the script is imported."""
    code = (f"import sys, runpy; sys.modules['pytest'] = None; sys.path.insert(0, 'benchmarks'); "
            f"runpy.run_path('benchmarks/{script}', run_name='imported')")
    done = _python(code)
    assert done.returncode == 0, done.stderr[-2000:]


def test_the_shared_data_folders_come_from_the_environment(tmp_path):
    """ATSTAR_PEDESTRIANS / ATSTAR_MOVINGAI name the folders for the tests and the benchmarks alike;
    without them, ../shared/... beside the checkout."""
    code = ("import sys; sys.path[:0] = ['tests/python', 'benchmarks']; import shared_data, evaluation; "
            "print(shared_data.PEDESTRIANS); print(shared_data.MOVINGAI); print(evaluation.PEDESTRIANS)")
    done = _python(code, env={"ATSTAR_PEDESTRIANS": str(tmp_path / "peds"), "ATSTAR_MOVINGAI": str(tmp_path / "mai")})
    assert done.returncode == 0, done.stderr[-2000:]
    assert done.stdout.split() == [str(tmp_path / "peds"), str(tmp_path / "mai"), str(tmp_path / "peds")]
    env = {k: "" for k in ("ATSTAR_PEDESTRIANS", "ATSTAR_MOVINGAI")}
    done = _python(code, env=env)
    assert done.stdout.split() == [str(REPO.parent / "shared" / "pedestrians"),
                                   str(REPO.parent / "shared" / "benchdata" / "movingai"),
                                   str(REPO.parent / "shared" / "pedestrians")]


def test_the_simulator_benchmark_table_fits_every_planner_name(capsys):
    sys.path.insert(0, str(REPO / "benchmarks"))
    try:
        import sim as bench_sim
    finally:
        sys.path.remove(str(REPO / "benchmarks"))
    from atstar.sim import PLANNERS

    bench_sim.realtime_table(["moving"], measure=lambda name, planner: (1234.0, 81.0))
    lines = capsys.readouterr().out.strip().splitlines()
    assert lines[-2].split() == ["scene", *PLANNERS], lines[-2]
    assert lines[-1].split() == ["moving", *["1234x"] * len(PLANNERS)]
    assert len(lines[-2]) == len(lines[-1])
