"""MovingAI .map / .scen readers on files the tests write themselves."""

from __future__ import annotations

import numpy as np
import pytest

from atstar import maps

MAP = "type octile\nheight 3\nwidth 4\nmap\n.@T.\nGS.W\n..O.\n"


@pytest.mark.parametrize("newline", ["\n", "\r\n"])
def test_load_movingai(tmp_path, newline):
    p = tmp_path / "tiny.map"
    p.write_bytes(MAP.replace("\n", newline).encode())
    free = maps.load_movingai(p)
    assert free.dtype == np.bool_ and free.shape == (3, 4)
    assert free.tolist() == [
        [True, False, False, True],
        [True, True, True, False],
        [True, True, False, True],
    ]
    assert maps.load_movingai(str(p)).tolist() == free.tolist()


def test_load_scenarios(tmp_path):
    p = tmp_path / "tiny.map.scen"
    p.write_text("version 1\n0\tmaps/x/tiny.map\t4\t3\t0\t1\t3\t2\t3.41421\n2\ttiny.map\t4\t3\t1\t0\t0\t0\t1\n")
    rows = maps.load_scenarios(p)
    assert len(rows) == 2
    s = rows[0]
    assert s.bucket == 0 and s.map_name == "maps/x/tiny.map" and (s.width, s.height) == (4, 3)
    assert s.start == (1, 0) and s.goal == (2, 3)  # x is the column, y the row
    assert s.optimal == pytest.approx(3.41421)
    assert rows[1].start == (0, 1)


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("type octile\nheight 3\nwidth 4\n", "no 'map' line"),
        ("type octile\nwidth 4\nmap\n....\n", "header lacks 'height'"),
        ("type octile\nheight x\nwidth 4\nmap\n....\n", "not integers"),
        ("type octile\nheight 3\nwidth 4\nmap\n....\n....\n", "only 2 map rows follow"),
        ("type octile\nheight 2\nwidth 4\nmap\n....\n...\n", "map row 1 has 3 characters"),
        ("type octile\nheight 0\nwidth 4\nmap\n", "empty map"),
    ],
)
def test_bad_map_files(tmp_path, text, message):
    p = tmp_path / "bad.map"
    p.write_text(text)
    with pytest.raises(ValueError, match=message):
        maps.load_movingai(p)


def test_bad_bytes_and_scen(tmp_path):
    p = tmp_path / "bin.map"
    p.write_bytes(b"\x89PNG\r\n\x1a\n")
    with pytest.raises(ValueError, match="not a MovingAI text file"):
        maps.load_movingai(p)
    s = tmp_path / "bad.scen"
    s.write_text("version 1\n0\tm.map\t4\t3\t0\t1\n")
    with pytest.raises(ValueError, match="expected 9 fields"):
        maps.load_scenarios(s)
    s.write_text("version 1\n0\tm.map\t4\t3\ta\t1\t3\t2\t3.4\n")
    with pytest.raises(ValueError, match="non-numeric"):
        maps.load_scenarios(s)
    with pytest.raises(FileNotFoundError):
        maps.load_movingai(tmp_path / "missing.map")
