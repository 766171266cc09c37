"""The ``crossing`` scene family (issue 24): 1-3 walkers at 0.8-1.4 m/s cross between the robot and the
person it follows, hiding the person for at least 0.5 s. Not the built-in scene "crossing"."""

from __future__ import annotations

import numpy as np
import pytest

import atstar.sim as sim
from atstar.sim.scenarios import crossing_scenario
from atstar.sweep import FAMILIES, SweepSpec, scene_spec, task_count, tasks


def walker_speeds(spec):
    out = []
    for ob in spec["obstacles"]:
        (t0, x0, y0), (t1, x1, y1) = ob["track"]
        out.append(np.hypot(x1 - x0, y1 - y0) / (t1 - t0))
    return out


def test_every_scene_is_possible_with_one_to_three_walkers_crossing():
    counts = []
    for n in list(range(200)) + [10000, 10001]:
        spec = crossing_scenario(n)
        sim.check_scenario(spec)
        assert spec["name"] == f"crossing-{n}" and spec == crossing_scenario(n)  # seeded
        walkers = spec["obstacles"]
        counts.append(len(walkers))
        assert 1 <= len(walkers) <= 3
        assert all(w["person"] and w["r"] == 0.3 for w in walkers)
        assert all(0.8 <= v <= 1.4 for v in walker_speeds(spec))
    assert set(counts) == {1, 2, 3}


def hidden_for(run):
    """For each walker, the longest time (s) it hid the person's centre from the robot's centre."""
    log, world = run.log, run.world
    out = []
    for j, disc in enumerate(world.discs):
        longest = stretch = 0
        for k, t in enumerate(log["t"]):
            xy, on = world.disc_states(t)
            robot = np.array([log["robot_x"][k], log["robot_y"][k]])
            sight = np.array([log["person_x"][k], log["person_y"][k]]) - robot
            u = np.clip((xy[j] - robot) @ sight / (sight @ sight), 0.0, 1.0)
            hidden = on[j] and np.hypot(*(robot + u * sight - xy[j])) < disc.r
            stretch = stretch + 1 if hidden else 0
            longest = max(longest, stretch)
        out.append(longest * 0.1)
    return out


@pytest.mark.parametrize("detector", ["ideal", "model"])
def test_the_walkers_really_hide_the_person_in_the_runs(detector):
    for n in range(8):
        spec = crossing_scenario(n)
        spec["detector"] = detector
        run = sim.simulate(spec, "atstar", seed=n)
        hidden = hidden_for(run)
        assert len(hidden) == len(spec["obstacles"])
        assert min(hidden) >= 0.5, (n, hidden)


def test_the_sweep_family_and_the_built_in_scene_stay_apart():
    assert "crossing" in FAMILIES
    spec = SweepSpec(scenarios=3, planners=["atstar"], family="crossing", duration=20.0)
    assert [spec.scene(n) for n in range(3)] == ["crossing-0", "crossing-1", "crossing-2"] and task_count(spec) == 3
    task = tasks(spec)[1]
    assert scene_spec(task, 20.0) == crossing_scenario(1)
    built_in = sim.scenario("crossing")
    assert built_in["name"] == "crossing" and len(built_in["obstacles"]) == 3  # a box and two discs, no walkers
