"""benchmarks/tune.py's search: the same budget for every planner, a seeded Latin hypercube,
edges found and widened once within the hard limits (what it measures is never asserted)."""

from __future__ import annotations

import sys

import pytest
from conftest import REPO

sys.path.insert(0, str(REPO / "benchmarks"))
import tune  # noqa: E402


def test_one_parameter_gets_the_centres_of_n_strata():
    p = tune.Num("w", 0.0, 8.0, 0.0, 100.0)
    values = sorted(c["w"] for c in tune.design((p,), 8, seed=1))
    assert values == [0.5, 1.5, 2.5, 3.5, 4.5, 5.5, 6.5, 7.5]
    log = tune.Num("w", 0.1, 10.0, 0.001, 100.0, log=True)
    assert sorted(c["w"] for c in tune.design((log,), 2, seed=1)) == [pytest.approx(0.3162, abs=1e-4),
                                                                     pytest.approx(3.162, abs=1e-3)]


def test_every_parameter_is_stratified_and_the_design_is_seeded():
    space = tune.SPACES["atstar"]
    a = tune.design(space, 16, seed=33)
    assert a == tune.design(space, 16, seed=33) and a != tune.design(space, 16, seed=34)
    strata = sorted(tune.stratum(space[0], c["heading_threshold_deg"], 16, 5.0, 30.0) for c in a)
    assert strata == list(range(16))
    for choice in space[1:]:  # each option dealt out equally often
        counts = [sum(c[choice.name] == o for c in a) for o in choice.options]
        assert counts == [16 // len(choice.options)] * len(choice.options)


def test_every_tuned_planner_gets_the_same_budget():
    for kind, space in tune.SPACES.items():
        configs = tune.design(space, tune.BUDGET, tune.SEED)
        assert len(configs) == tune.BUDGET
        tune.make(kind, configs[0])  # each configuration builds its planner


def test_edges_and_one_widening_within_the_limits():
    p = tune.Num("x", 1.0, 5.0, 0.0, 7.0)
    assert tune.edges((p,), {"x": 1.1}, 8) == {"x": "low"}
    assert tune.edges((p,), {"x": 4.9}, 8) == {"x": "high"}
    assert tune.edges((p,), {"x": 3.0}, 8) == {}
    assert p.widen("low") == (0.0, 1.0)  # the range's width, cut at the hard limit
    assert p.widen("high") == (5.0, 7.0)
    at_limit = tune.Num("f", 0.7, 1.0, 0.3, 1.0)
    assert at_limit.widen("high") is None
    log = tune.Num("w", 0.1, 4.0, 0.001, 100.0, log=True)
    assert log.widen("low") == (0.0025, 0.1) and log.widen("high") == (4.0, 100.0)


def test_ties_go_to_the_centre_not_to_an_edge():
    p = tune.Num("x", 0.0, 1.0, 0.0, 1.0)
    assert tune.off_centre((p,), {"x": 0.5}) == 0.0 and tune.off_centre((p,), {"x": 0.0}) == 0.5


def result(score: float, path: float, at_fault: int = 0, rnd: int = 1) -> tune.Result:
    import numpy as np
    row = np.zeros((1, len(tune.MEASURES)))
    row[0, tune.MEASURES.index("max_heading_change_deg")] = score
    row[0, tune.MEASURES.index("path_length_m")] = path
    row[0, tune.MEASURES.index("collisions_at_fault")] = at_fault
    return tune.Result("vfh", {"x": score}, rnd, row)


def test_a_planner_none_of_whose_configurations_qualifies_still_gets_its_best_one_flagged():
    best = tune.Tuner.best
    ok, long_, faulty = result(30.0, 10.0), result(20.0, 10.5), result(10.0, 10.0, at_fault=1)
    assert best(None, [ok, long_, faulty], 10.0) is ok  # a qualifying one wins over lower scores
    assert best(None, [long_, faulty, result(25.0, 11.0)], 10.0) is long_  # none: least score, no at-fault run
    assert best(None, [faulty, result(12.0, 10.0, at_fault=2)], 10.0) is faulty  # all at fault: least score
    assert best(None, [], 10.0) is None
    assert tune.qualifies(ok, 10.0) and not tune.qualifies(long_, 10.0) and not tune.qualifies(faulty, 10.0)
