"""Every scenario row of the nine MovingAI maps: optimal length and a valid path."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import MOVINGAI_MAPS, assert_valid_path

import atstar
from atstar import maps


@pytest.mark.parametrize("name", MOVINGAI_MAPS)
def test_every_scenario_is_optimal(movingai_dir, name):
    free = maps.load_movingai(movingai_dir / f"{name}.map")
    scenarios = maps.load_scenarios(movingai_dir / f"{name}.map.scen")
    assert scenarios, f"{name}: no scenarios read"
    searcher = atstar.AStar()
    worst = 0.0
    for s in scenarios:
        assert (s.height, s.width) == free.shape
        path = searcher.search(free, s.start, s.goal)
        assert path is not None, f"{name}: {s} reported unreachable"
        length = atstar.path_length(path)
        rel = abs(length - s.optimal) / max(s.optimal, 1.0)
        worst = max(worst, rel)
        assert rel <= 1e-5, f"{name}: {s}: length {length} vs optimal {s.optimal}"
        assert searcher.cost == pytest.approx(length, rel=1e-12)
        assert_valid_path(free, path, s.start, s.goal)
    assert worst <= 1e-5


def test_map_shapes(movingai_dir):
    # The header gives height before width: brc202d is 530 wide and 481 high.
    assert maps.load_movingai(movingai_dir / "brc202d.map").shape == (481, 530)
    assert maps.load_movingai(movingai_dir / "ost100d.map").shape == (1025, 1024)
    assert maps.load_movingai(movingai_dir / "den312d.map").shape == (81, 65)
    boston = maps.load_movingai(movingai_dir / "Boston_0_512.map")  # CRLF line endings
    assert boston.shape == (512, 512) and boston.dtype == np.bool_
