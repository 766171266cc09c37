"""ROS map_server maps, OccupancyGrid arrays, images, .npy; inflation; the
plan and thin commands. Every map here is written by the test itself."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from scipy import ndimage

import atstar
from atstar import cli, maps


def write_pgm(path, image, maxval=255, magic="P5"):
    h, w = image.shape
    if magic == "P5":
        path.write_bytes(f"P5\n# test\n{w} {h}\n{maxval}\n".encode() + image.astype(np.uint8).tobytes())
    else:
        path.write_text(f"P2\n{w} {h}\n{maxval}\n" + " ".join(str(int(v)) for v in image.ravel()) + "\n")


def write_yaml(path, image="m.pgm", **kw):
    meta = {"image": image, "resolution": 0.05, "origin": [-1.0, 2.0, 0.0], "negate": 0,
            "occupied_thresh": 0.65, "free_thresh": 0.196}
    meta.update(kw)
    path.write_text("\n".join(f"{k}: {json.dumps(v)}" for k, v in meta.items()) + "\n")


def test_trinary_thresholds_and_negate(tmp_path):
    img = np.array([[254, 0, 205], [200, 100, 160]], dtype=np.uint8)
    write_pgm(tmp_path / "m.pgm", img)
    write_yaml(tmp_path / "m.yaml")
    g = maps.load_ros_map(tmp_path / "m.yaml")
    # occ = (255 - p) / 255: 254 -> 0.004 free; 0 -> 1 occupied; 205 -> 0.196 unknown (not < 0.196);
    # 200 -> 0.216 unknown; 100 -> 0.61 unknown; 160 -> 0.37 unknown
    assert g.occupancy.tolist() == [[0, 100, -1], [-1, -1, -1]]
    assert g.free.tolist() == [[True, False, False], [False, False, False]]
    assert maps.load_ros_map(tmp_path / "m.yaml", unknown="free").free.tolist() == [[True, False, True], [True, True, True]]
    write_yaml(tmp_path / "n.yaml", negate=1)
    n = maps.load_ros_map(tmp_path / "n.yaml")
    assert n.occupancy.tolist()[0][:2] == [100, 0]  # negate: p / 255 is the occupancy
    write_yaml(tmp_path / "s.yaml", mode="scale")
    s = maps.load_ros_map(tmp_path / "s.yaml")
    assert s.occupancy[0, 0] == 0 and s.occupancy[0, 1] == 100 and 0 < s.occupancy[1, 1] < 100
    write_yaml(tmp_path / "r.yaml", mode="raw")
    raw_img = np.array([[0, 50, 100, 255]], dtype=np.uint8)
    write_pgm(tmp_path / "m.pgm", raw_img)
    assert maps.load_ros_map(tmp_path / "r.yaml").occupancy.tolist() == [[0, 50, 100, -1]]


def test_round_trip_and_ascii_pgm(tmp_path):
    free = atstar.maps.random_obstacles((40, 70), seed=2)
    maps.save_ros_map(tmp_path / "office.yaml", free, resolution=0.1, origin=(3.0, -2.0, 0.0))
    assert (tmp_path / "office.pgm").exists()
    g = maps.load_ros_map(tmp_path / "office.yaml")
    assert np.array_equal(g.free, free) and g.resolution == pytest.approx(0.1) and g.origin == (3.0, -2.0, 0.0)
    maps.save_ros_map(tmp_path / "again.yaml", g)
    assert np.array_equal(maps.load_ros_map(tmp_path / "again.yaml").occupancy, g.occupancy)
    write_pgm(tmp_path / "a.pgm", np.array([[254, 0], [0, 254]]), magic="P2")
    write_yaml(tmp_path / "a.yaml", image="a.pgm")
    assert maps.load_ros_map(tmp_path / "a.yaml").free.tolist() == [[True, False], [False, True]]
    write_pgm(tmp_path / "w.pgm", np.array([[65535, 0]]) // 257 * 257, maxval=65535, magic="P2")
    write_yaml(tmp_path / "w.yaml", image="w.pgm")
    assert maps.load_ros_map(tmp_path / "w.yaml").free.tolist() == [[True, False]]


def test_png_maps(tmp_path):
    from PIL import Image

    img = np.full((6, 9), 254, np.uint8)
    img[2, 3] = 0
    Image.fromarray(img).save(tmp_path / "m.png")
    write_yaml(tmp_path / "m.yaml", image="m.png")
    g = maps.load_ros_map(tmp_path / "m.yaml")
    assert g.free.sum() == 53 and not g.free[2, 3]
    rgb = np.stack([img] * 3, axis=2)
    Image.fromarray(rgb).save(tmp_path / "rgb.png")
    assert np.array_equal(maps.load_map(tmp_path / "rgb.png").free, img >= 128)


def test_origin_and_resolution_conversion():
    g = maps.GridMap(free=np.ones((4, 6), bool), resolution=0.5, origin=(10.0, 20.0, 0.0))
    # ROS's origin is the lower-left corner: the last row is the bottom row
    assert np.allclose(g.cell_to_world((3, 0)), (10.25, 20.25))
    assert np.allclose(g.cell_to_world((0, 5)), (12.75, 21.75))
    assert g.world_to_cell((10.25, 20.25)).tolist() == [3, 0]
    assert g.world_to_cell((12.9, 21.9)).tolist() == [0, 5]
    cells = np.array([[0, 0], [2, 3], [3, 5]])
    assert np.array_equal(g.world_to_cell(g.cell_to_world(cells)), cells)
    r = maps.GridMap(free=np.ones((4, 6), bool), resolution=0.5, origin=(1.0, 1.0, math.pi / 2))
    assert np.allclose(r.cell_to_world((3, 0)), (0.75, 1.25))  # the map's x axis points along world +y
    assert np.array_equal(r.world_to_cell(r.cell_to_world(cells)), cells)
    assert g.world_heading_to_grid(math.pi / 2) == pytest.approx(-math.pi / 2)  # world +y is "up": row - 1


def test_occupancy_grid_conversion():
    occ = np.array([[0, 10, 49, 50, 100, -1]], dtype=np.int8)
    assert maps.occupancy_to_free(occ).tolist() == [[True, True, True, False, False, False]]
    assert maps.occupancy_to_free(occ, unknown="free").tolist()[0][-1] is True
    assert maps.occupancy_to_free(occ, threshold=20).tolist() == [[True, True, False, False, False, False]]
    with pytest.raises(ValueError, match="not in 0..100 or -1"):
        maps.occupancy_to_free(np.array([[0, 101]]))
    with pytest.raises(ValueError, match="unknown: expected"):
        maps.occupancy_to_free(occ, unknown="maybe")
    with pytest.raises(TypeError, match="integer values"):
        maps.occupancy_to_free(occ.astype(float))


@pytest.mark.parametrize(
    ("setup", "message", "exc"),
    [
        (lambda p: write_yaml(p / "m.yaml", image="missing.pgm"), "does not exist", FileNotFoundError),
        (lambda p: (p / "m.yaml").write_text("image: m.pgm\nresolution: 0.05\n"), r"missing key\(s\) \['origin'\]",
         ValueError),
        (lambda p: (p / "m.yaml").write_text(": : :\n- [\n"), "not valid YAML", ValueError),
        (lambda p: (write_yaml(p / "m.yaml"), (p / "m.pgm").write_bytes(b"not an image at all")), "not a PGM image",
         ValueError),
        (lambda p: (write_yaml(p / "m.yaml"), (p / "m.pgm").write_bytes(b"P5\n10 10\n255\n" + b"\0" * 20)),
         "truncated PGM", ValueError),
        (lambda p: (write_yaml(p / "m.yaml", image="m.png"), (p / "m.png").write_bytes(b"\x89PNG garbage")),
         "cannot read|not an image", ValueError),
        (lambda p: (write_yaml(p / "m.yaml", resolution=-1), write_pgm(p / "m.pgm", np.zeros((2, 2)))),
         "resolution must be > 0", ValueError),
        (lambda p: (write_yaml(p / "m.yaml", mode="fancy"), write_pgm(p / "m.pgm", np.zeros((2, 2)))),
         "mode must be", ValueError),
    ],
)
def test_bad_map_files(tmp_path, setup, message, exc):
    setup(tmp_path)
    with pytest.raises(exc, match=message):
        maps.load_ros_map(tmp_path / "m.yaml")


def test_npy_and_dispatch(tmp_path):
    arr = atstar.maps.random_obstacles((20, 30), seed=1)
    np.save(tmp_path / "g.npy", arr.astype(np.uint8))
    assert np.array_equal(maps.load_map(tmp_path / "g.npy").free, arr)
    np.save(tmp_path / "bad.npy", np.ones(5))
    with pytest.raises(ValueError, match="2-D"):
        maps.load_map(tmp_path / "bad.npy")
    with pytest.raises(FileNotFoundError):
        maps.load_map(tmp_path / "nope.yaml")


def test_inflate_matches_scipy():
    rng = np.random.default_rng(4)
    for i in range(30):
        free = rng.random((int(rng.integers(1, 60)), int(rng.integers(1, 60)))) > 0.05 + 0.01 * i
        radius = float(rng.uniform(0, 6))
        d = ndimage.distance_transform_edt(free)  # distance to the nearest obstacle (0 there)
        expected = free & (d > radius + 1e-9) if (~free).any() else free
        assert np.array_equal(atstar.inflate(free, radius), expected)
        if (~free).any():
            assert np.allclose(atstar.obstacle_distance(free), d)
    with pytest.raises(ValueError, match="radius"):
        atstar.inflate(np.ones((3, 3)), -1)
    with pytest.raises(TypeError, match="radius"):
        atstar.inflate(np.ones((3, 3)), "2")


def test_plan_and_thin_commands(tmp_path, capsys):
    free = np.ones((40, 60), bool)
    free[10:30, 25:30] = False
    maps.save_ros_map(tmp_path / "room.yaml", free, resolution=0.1, origin=(0.0, 0.0, 0.0))
    out = tmp_path / "plan.png"
    # world (0.55, 2.05) is cell (19, 5); (5.55, 2.05) is (19, 55)
    assert cli.main(["plan", str(tmp_path / "room.yaml"), "--start", "0.55,2.05", "--goal", "5.55,2.05",
                     "--inflate", "0.2", "--thin", "--out", str(out), "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["start_cell"] == [19, 5] and data["goal_cell"] == [19, 55] and data["found"]
    assert data["length_m"] == pytest.approx(data["length_cells"] * 0.1)
    assert out.read_bytes()[:4] == b"\x89PNG"
    assert cli.main(["plan", str(tmp_path / "room.yaml"), "--start", "19,5", "--goal", "19,55", "--cells",
                     "--planner", "atstar", "--prev-heading", "-90", "--out", str(out)]) == 0
    assert "atstar" in capsys.readouterr().out
    assert cli.main(["thin", str(tmp_path / "room.yaml"), "--out", str(tmp_path / "sk.png")]) == 0
    assert "skeleton cells" in capsys.readouterr().out and (tmp_path / "sk.png").exists()
    assert cli.main(["plan", str(tmp_path / "room.yaml"), "--start", "1,2,3", "--goal", "1,1",
                     "--out", str(out)]) == 2
    assert "--start: expected two numbers" in capsys.readouterr().err
    assert cli.main(["thin", str(tmp_path / "missing.yaml")]) == 2
    assert "no such map file" in capsys.readouterr().err
