"""Map I/O: MovingAI maps and scenarios, ROS map_server maps (YAML + PGM/PNG),
OccupancyGrid arrays, plain images and .npy, and seeded map generators.

MovingAI benchmark maps and scenarios (https://movingai.com/benchmarks/formats.html):
``.map`` files hold a header (``type``, ``height``, ``width``, ``map``) and
then ``height`` rows of ``width`` characters, where ``.``, ``G`` and ``S``
are walkable and everything else (``@``, ``O``, ``T``, ``W``) is blocked.
``.scen`` files list queries as ``bucket map width height start_x start_y
goal_x goal_y optimal_length`` with ``x`` the column and ``y`` the row.
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass
from typing import NamedTuple, Union

import numpy as np
import numpy.typing as npt

__all__ = [
    "GridMap",
    "Scenario",
    "load_map",
    "load_movingai",
    "load_ros_map",
    "load_scenarios",
    "maze",
    "occupancy_to_free",
    "random_obstacles",
    "read_image",
    "save_ros_map",
]

PathLike = Union[str, "os.PathLike[str]"]

_WALKABLE = np.zeros(256, dtype=bool)
for _ch in b".GS":
    _WALKABLE[_ch] = True


class Scenario(NamedTuple):
    """One MovingAI scenario row; cells are ``(row, col)``."""

    bucket: int
    map_name: str
    width: int
    height: int
    start: tuple[int, int]
    goal: tuple[int, int]
    optimal: float


def _read_lines(path: PathLike) -> list[str]:
    with open(path, "rb") as fh:
        data = fh.read()
    try:
        text = data.decode("ascii")
    except UnicodeDecodeError as exc:
        raise ValueError(f"{os.fspath(path)}: not a MovingAI text file (byte {exc.start} is not ASCII)") from None
    return text.splitlines()  # handles LF and CRLF


def load_movingai(path: PathLike) -> npt.NDArray[np.bool_]:
    """Read a MovingAI ``.map`` file as a bool grid of shape (height, width), True = walkable."""
    where = os.fspath(path)
    lines = _read_lines(path)
    header: dict[str, str] = {}
    i = 0
    while i < len(lines):
        line = lines[i].strip()
        i += 1
        if not line:
            continue
        if line.lower() == "map":
            break
        key, _, value = line.partition(" ")
        header[key.lower()] = value.strip()
    else:
        raise ValueError(f"{where}: no 'map' line; not a MovingAI .map file")
    try:
        height = int(header["height"])
        width = int(header["width"])
    except KeyError as exc:
        raise ValueError(f"{where}: header lacks '{exc.args[0]}'") from None
    except ValueError:
        raise ValueError(f"{where}: height/width in the header are not integers: {header}") from None
    if height <= 0 or width <= 0:
        raise ValueError(f"{where}: header gives an empty map ({height} x {width})")
    rows = lines[i : i + height]
    if len(rows) < height:
        raise ValueError(f"{where}: header says height {height} but only {len(rows)} map rows follow")
    for r, row in enumerate(rows):
        if len(row) != width:
            raise ValueError(f"{where}: map row {r} has {len(row)} characters, the header says width {width}")
    raw = np.frombuffer("".join(rows).encode("ascii"), dtype=np.uint8).reshape(height, width)
    return _WALKABLE[raw]


def load_scenarios(path: PathLike) -> list[Scenario]:
    """Read a MovingAI ``.scen`` file (version 1). Coordinates become ``(row, col)`` cells."""
    where = os.fspath(path)
    out: list[Scenario] = []
    for n, line in enumerate(_read_lines(path), start=1):
        if not line.strip() or line.lower().startswith("version"):
            continue
        parts = line.split("\t") if "\t" in line else line.split()
        if len(parts) != 9:
            raise ValueError(f"{where}:{n}: expected 9 fields, got {len(parts)}: {line!r}")
        try:
            bucket, width, height, sx, sy, gx, gy = (int(parts[k]) for k in (0, 2, 3, 4, 5, 6, 7))
            optimal = float(parts[8])
        except ValueError:
            raise ValueError(f"{where}:{n}: non-numeric field in {line!r}") from None
        out.append(Scenario(bucket, parts[1], width, height, (sy, sx), (gy, gx), optimal))
    return out


def random_obstacles(
    shape: tuple[int, int] = (128, 192),
    *,
    rectangles: int = 24,
    discs: int = 16,
    max_size: int = 18,
    seed: int = 0,
) -> npt.NDArray[np.bool_]:
    """A seeded map of random rectangles and discs: True = walkable.

    The same arguments always give the same map. Useful as an embedded default
    and for tests and benchmarks.
    """
    rows, cols = shape
    if rows <= 0 or cols <= 0:
        raise ValueError(f"shape: expected positive (rows, cols), got {shape}")
    if rectangles < 0 or discs < 0 or max_size < 1:
        raise ValueError(
            f"rectangles, discs must be >= 0 and max_size >= 1, got {rectangles}, {discs}, {max_size}"
        )
    rng = np.random.default_rng(seed)
    free = np.ones((rows, cols), dtype=bool)
    for _ in range(rectangles):
        h, w = rng.integers(1, max_size + 1, size=2)
        r, c = rng.integers(0, rows), rng.integers(0, cols)
        free[r : r + h, c : c + w] = False
    rr, cc = np.mgrid[0:rows, 0:cols]
    for _ in range(discs):
        radius = rng.uniform(1.0, max_size / 2)
        cy, cx = rng.uniform(0, rows), rng.uniform(0, cols)
        free[(rr - cy) ** 2 + (cc - cx) ** 2 <= radius**2] = False
    return free


def maze(
    shape: tuple[int, int] = (63, 63), *, corridor: int = 1, wall: int = 1, seed: int = 0
) -> npt.NDArray[np.bool_]:
    """A seeded perfect maze (randomised depth-first search): True = walkable.

    Corridors are ``corridor`` cells wide and walls ``wall`` cells thick; the
    grid is cropped or padded with walls to ``shape``.
    """
    rows, cols = shape
    if rows <= 0 or cols <= 0:
        raise ValueError(f"shape: expected positive (rows, cols), got {shape}")
    if corridor < 1 or wall < 1:
        raise ValueError(f"corridor and wall must be >= 1, got {corridor} and {wall}")
    pitch = corridor + wall
    n_r = max(1, (rows - wall) // pitch)
    n_c = max(1, (cols - wall) // pitch)
    rng = np.random.default_rng(seed)
    free = np.zeros((rows, cols), dtype=bool)

    def open_cell(i: int, j: int) -> None:
        r0, c0 = wall + i * pitch, wall + j * pitch
        free[r0 : r0 + corridor, c0 : c0 + corridor] = True

    seen = np.zeros((n_r, n_c), dtype=bool)
    stack = [(0, 0)]
    seen[0, 0] = True
    open_cell(0, 0)
    while stack:
        i, j = stack[-1]
        options = [
            (i + di, j + dj)
            for di, dj in ((-1, 0), (1, 0), (0, -1), (0, 1))
            if 0 <= i + di < n_r and 0 <= j + dj < n_c and not seen[i + di, j + dj]
        ]
        if not options:
            stack.pop()
            continue
        ni, nj = options[int(rng.integers(len(options)))]
        seen[ni, nj] = True
        open_cell(ni, nj)
        # knock down the wall between (i, j) and (ni, nj)
        r0, c0 = wall + min(i, ni) * pitch, wall + min(j, nj) * pitch
        if ni != i:
            free[r0 + corridor : r0 + pitch, c0 : c0 + corridor] = True
        else:
            free[r0 : r0 + corridor, c0 + corridor : c0 + pitch] = True
        stack.append((ni, nj))
    return free


# ---------------------------------------------------------------------------
# Maps with a resolution and an origin: ROS map_server, images, .npy
# ---------------------------------------------------------------------------

UNKNOWN_POLICIES = ("obstacle", "free")


@dataclass
class GridMap:
    """A walkable grid with its place in the world.

    ``free[row, col]`` is True where walkable; row 0 is the image's top row.
    ``occupancy`` holds nav_msgs/OccupancyGrid-style values (0..100, -1
    unknown) when the map has them. ``resolution`` is metres per cell;
    ``origin = (x, y, yaw)`` is the world pose of the lower-left corner of the
    lower-left cell, as in ROS map_server.
    """

    free: npt.NDArray[np.bool_]
    resolution: float = 1.0
    origin: tuple[float, float, float] = (0.0, 0.0, 0.0)
    occupancy: npt.NDArray[np.int8] | None = None

    @property
    def shape(self) -> tuple[int, int]:
        return (int(self.free.shape[0]), int(self.free.shape[1]))

    def cell_to_world(self, cells: npt.ArrayLike) -> npt.NDArray[np.float64]:
        """(row, col) cells (..., 2) -> world (x, y) of their centres."""
        c = np.asarray(cells, dtype=float)
        height = self.free.shape[0]
        mx = (c[..., 1] + 0.5) * self.resolution  # along the map's x axis from its origin
        my = (height - 1 - c[..., 0] + 0.5) * self.resolution  # row 0 is the top: the largest y
        ox, oy, yaw = self.origin
        cs, sn = math.cos(yaw), math.sin(yaw)
        return np.stack([ox + cs * mx - sn * my, oy + sn * mx + cs * my], axis=-1)

    def world_to_cell(self, xy: npt.ArrayLike) -> npt.NDArray[np.int64]:
        """World (x, y) (..., 2) -> the (row, col) cells containing them (may lie outside the grid)."""
        p = np.asarray(xy, dtype=float)
        ox, oy, yaw = self.origin
        cs, sn = math.cos(yaw), math.sin(yaw)
        dx, dy = p[..., 0] - ox, p[..., 1] - oy
        mx, my = cs * dx + sn * dy, -sn * dx + cs * dy
        col = np.floor(mx / self.resolution)
        row = self.free.shape[0] - 1 - np.floor(my / self.resolution)
        return np.stack([row, col], axis=-1).astype(np.int64)

    def world_heading_to_grid(self, heading: float) -> float:
        """A world heading (radians, CCW from +x) as a grid heading atan2(d_row, d_col).

        Rows grow downward (toward -y), so the grid heading is the mirror image.
        """
        return -(heading - self.origin[2])

    def grid_heading_to_world(self, heading: float) -> float:
        return -heading + self.origin[2]


def occupancy_to_free(
    occupancy: npt.ArrayLike, *, unknown: str = "obstacle", threshold: int = 50
) -> npt.NDArray[np.bool_]:
    """Walkable mask from OccupancyGrid values: 0..100 occupancy, -1 unknown.

    A cell is walkable when its value is in [0, threshold); unknown cells
    follow ``unknown`` ("obstacle" or "free").
    """
    if unknown not in UNKNOWN_POLICIES:
        raise ValueError(f"unknown: expected one of {UNKNOWN_POLICIES}, got {unknown!r}")
    occ = np.asarray(occupancy)
    if occ.ndim != 2:
        raise ValueError(f"occupancy: expected a 2-D grid, got shape {occ.shape}")
    if occ.dtype.kind not in "iu":
        raise TypeError(f"occupancy: expected integer values (0..100, -1 unknown), got dtype {occ.dtype}")
    bad = (occ < -1) | (occ > 100)
    if bad.any():
        r, c = np.argwhere(bad)[0]
        raise ValueError(f"occupancy: value {occ[r, c]} at cell ({r}, {c}) is not in 0..100 or -1")
    if not 0 < threshold <= 101:
        raise ValueError(f"threshold: expected 1..101, got {threshold}")
    free: npt.NDArray[np.bool_] = (occ >= 0) & (occ < threshold)
    if unknown == "free":
        free |= occ == -1
    return free


def _read_pgm(path: PathLike) -> npt.NDArray[np.uint16]:
    where = os.fspath(path)
    with open(path, "rb") as fh:
        data = fh.read()
    magic = data[:2]
    if magic not in (b"P5", b"P2"):
        raise ValueError(f"{where}: not a PGM image (magic {magic!r}, expected P5 or P2)")
    tokens: list[bytes] = []
    i = 2
    while len(tokens) < 3:
        while i < len(data) and data[i : i + 1].isspace():
            i += 1
        if i < len(data) and data[i : i + 1] == b"#":
            while i < len(data) and data[i : i + 1] not in (b"\n", b"\r"):
                i += 1
            continue
        j = i
        while j < len(data) and not data[j : j + 1].isspace():
            j += 1
        if j == i:
            raise ValueError(f"{where}: truncated PGM header")
        tokens.append(data[i:j])
        i = j
    try:
        width, height, maxval = (int(t) for t in tokens)
    except ValueError:
        raise ValueError(f"{where}: bad PGM header {tokens!r}") from None
    if width <= 0 or height <= 0 or not 0 < maxval < 65536:
        raise ValueError(f"{where}: bad PGM size {width}x{height} or maxval {maxval}")
    if magic == b"P2":
        values = data[i:].split()
        if len(values) < width * height:
            raise ValueError(f"{where}: truncated PGM: {len(values)} of {width * height} pixels")
        return np.array([int(v) for v in values[: width * height]], dtype=np.uint16).reshape(height, width)
    body = data[i + 1 :]
    size = 2 if maxval > 255 else 1
    if len(body) < width * height * size:
        raise ValueError(f"{where}: truncated PGM: {len(body)} of {width * height * size} pixel bytes")
    dtype = np.dtype(">u2") if size == 2 else np.dtype(np.uint8)
    img = np.frombuffer(body[: width * height * size], dtype=dtype).reshape(height, width)
    if maxval != 255:
        img = np.round(img.astype(np.float64) * 255.0 / maxval)
    return img.astype(np.uint16)


def _write_pgm(path: PathLike, image: npt.NDArray[np.uint8]) -> None:
    h, w = image.shape
    with open(path, "wb") as fh:
        fh.write(f"P5\n# written by atstar\n{w} {h}\n255\n".encode("ascii"))
        fh.write(np.ascontiguousarray(image, dtype=np.uint8).tobytes())


def read_image(path: PathLike) -> npt.NDArray[np.uint16]:
    """An 8-bit grey image (H, W) from a PGM or any image file Pillow reads (colours averaged)."""
    where = os.fspath(path)
    if where.lower().endswith(".pgm"):
        return _read_pgm(path)
    try:
        from PIL import Image, UnidentifiedImageError
    except ImportError:  # pragma: no cover
        raise ImportError("reading PNG maps needs Pillow (installed with matplotlib)") from None
    try:
        with Image.open(path) as im:
            im.load()
            arr = np.asarray(im.convert("RGBA") if im.mode not in ("L", "LA", "RGB", "RGBA") else im)
    except UnidentifiedImageError:
        raise ValueError(f"{where}: not an image file Pillow can read") from None
    except OSError as exc:
        raise ValueError(f"{where}: cannot read the image: {exc}") from None
    if arr.ndim == 3:
        channels = 1 if arr.shape[2] in (1, 2) else 3  # average colours, ignore alpha (map_server does too)
        arr = arr[..., :channels].mean(axis=2)
    return np.round(arr).astype(np.uint16)


def load_ros_map(path: PathLike, *, unknown: str = "obstacle") -> GridMap:
    """Read a ROS map_server map: the YAML file and the image it names (PGM or PNG).

    Keys: ``image``, ``resolution``, ``origin`` [x, y, yaw], ``occupied_thresh``,
    ``free_thresh``, ``negate``, and optionally ``mode`` ("trinary", the
    default, "scale" or "raw"). As map_server does: ``occ = (255 - p) / 255``
    (``p / 255`` with ``negate``); trinary: occ > occupied_thresh -> 100,
    occ < free_thresh -> 0, else -1 (unknown); scale: the values between
    scale linearly to 0..100; raw: the pixel value itself (> 100 is unknown).
    ``unknown`` decides whether unknown cells are walkable.
    """
    import yaml

    where = os.fspath(path)
    with open(path, encoding="utf-8") as fh:
        try:
            meta = yaml.safe_load(fh)
        except yaml.YAMLError as exc:
            raise ValueError(f"{where}: not valid YAML: {exc}") from None
    if not isinstance(meta, dict):
        raise ValueError(f"{where}: a map_server YAML file holds a mapping of keys, got {type(meta).__name__}")
    missing = [k for k in ("image", "resolution", "origin") if k not in meta]
    if missing:
        raise ValueError(f"{where}: missing key(s) {missing}; a map_server YAML needs image, resolution and origin")
    try:
        resolution = float(meta["resolution"])
        origin = tuple(float(v) for v in meta["origin"])
        negate = int(meta.get("negate", 0))
        occ_t = float(meta.get("occupied_thresh", 0.65))
        free_t = float(meta.get("free_thresh", 0.196))
    except (TypeError, ValueError):
        raise ValueError(f"{where}: resolution, origin, negate and the thresholds must be numbers") from None
    if not (math.isfinite(resolution) and resolution > 0):
        raise ValueError(f"{where}: resolution must be > 0 m/cell, got {resolution}")
    if len(origin) != 3:
        raise ValueError(f"{where}: origin must be [x, y, yaw], got {meta['origin']!r}")
    if not 0 <= free_t <= occ_t <= 1:
        raise ValueError(f"{where}: need 0 <= free_thresh <= occupied_thresh <= 1, got {free_t}, {occ_t}")
    mode = str(meta.get("mode", "trinary"))
    if mode not in ("trinary", "scale", "raw"):
        raise ValueError(f"{where}: mode must be trinary, scale or raw, got {mode!r}")
    image_path = os.path.join(os.path.dirname(where), str(meta["image"]))
    if not os.path.isfile(image_path):
        raise FileNotFoundError(f"{where}: the image it names, {image_path}, does not exist")
    pixels = read_image(image_path).astype(np.float64)
    if mode == "raw":
        occupancy = np.where(pixels > 100, -1, pixels).astype(np.int8)
    else:
        occ = pixels / 255.0 if negate else (255.0 - pixels) / 255.0
        occupancy = np.full(occ.shape, -1, dtype=np.int8)
        occupancy[occ > occ_t] = 100
        occupancy[occ < free_t] = 0
        if mode == "scale":
            mid = (occ >= free_t) & (occ <= occ_t)
            occupancy[mid] = np.round(99.0 * (occ[mid] - free_t) / max(occ_t - free_t, 1e-12)).astype(np.int8)
    free = occupancy_to_free(occupancy, unknown=unknown)
    return GridMap(free=free, resolution=resolution, origin=(origin[0], origin[1], origin[2]), occupancy=occupancy)


def save_ros_map(path: PathLike, grid: GridMap | npt.ArrayLike, *, resolution: float = 0.05,
                 origin: tuple[float, float, float] = (0.0, 0.0, 0.0)) -> None:
    """Write a map_server map: ``path`` (YAML) and a PGM beside it, as map_saver does
    (free 254, occupied 0, unknown 205; trinary thresholds 0.65 / 0.196)."""
    if isinstance(grid, GridMap):
        occupancy = grid.occupancy
        free, resolution, origin = grid.free, grid.resolution, grid.origin
    else:
        free, occupancy = np.asarray(grid, dtype=bool), None
    if occupancy is None:
        occupancy = np.where(free, 0, 100).astype(np.int8)
    image = np.full(occupancy.shape, 205, dtype=np.uint8)
    image[(occupancy >= 0) & (occupancy <= 19)] = 254
    image[occupancy >= 65] = 0
    where = os.fspath(path)
    stem = os.path.splitext(os.path.basename(where))[0]
    _write_pgm(os.path.join(os.path.dirname(where), stem + ".pgm"), image)
    with open(path, "w", encoding="utf-8") as fh:
        fh.write(f"image: {stem}.pgm\nmode: trinary\nresolution: {resolution}\n"
                 f"origin: [{origin[0]}, {origin[1]}, {origin[2]}]\nnegate: 0\n"
                 "occupied_thresh: 0.65\nfree_thresh: 0.196\n")


def load_map(path: PathLike, *, unknown: str = "obstacle", threshold: int = 128) -> GridMap:
    """Any supported map by its extension.

    .yaml/.yml: ROS map_server; .map: MovingAI; .npy: an array (nonzero =
    walkable); .png/.pgm/other images: grey values >= ``threshold`` walkable
    (white = free), resolution 1 m per cell.
    """
    where = os.fspath(path)
    ext = os.path.splitext(where)[1].lower()
    if not os.path.isfile(where):
        raise FileNotFoundError(f"{where}: no such map file")
    if ext in (".yaml", ".yml"):
        return load_ros_map(path, unknown=unknown)
    if ext == ".map":
        return GridMap(free=load_movingai(path))
    if ext == ".npy":
        try:
            arr = np.load(where, allow_pickle=False)
        except ValueError as exc:
            raise ValueError(f"{where}: not a numeric .npy array: {exc}") from None
        if arr.ndim != 2 or arr.size == 0:
            raise ValueError(f"{where}: expected a non-empty 2-D array, got shape {arr.shape}")
        return GridMap(free=np.asarray(arr != 0))
    return GridMap(free=read_image(path) >= threshold)
