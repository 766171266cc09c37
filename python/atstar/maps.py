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
from typing import Any, NamedTuple, Union

import numpy as np
import numpy.typing as npt

from ._files import open_replacing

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
    "read_pixels",
    "ros_occupancy",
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
    lower-left cell, as in ROS map_server. ``has_resolution`` is False for a
    map whose format has no resolution (MovingAI, .npy, plain images): its
    ``resolution`` 1.0 and zero origin then count cells, not metres.
    """

    free: npt.NDArray[np.bool_]
    resolution: float = 1.0
    origin: tuple[float, float, float] = (0.0, 0.0, 0.0)
    occupancy: npt.NDArray[np.int8] | None = None
    has_resolution: bool = True

    @property
    def shape(self) -> tuple[int, int]:
        return (int(self.free.shape[0]), int(self.free.shape[1]))

    def map_to_world(self) -> npt.NDArray[np.float64]:
        """The 3x3 homogeneous transform from the map's own frame to the world: map-frame metres
        ``(mx, my)`` from the lower-left corner (``mx`` along the columns, ``my`` up the rows) ->
        world ``(x, y)``, a rotation by the origin's yaw and a shift to its position. Every
        conversion between cells and the world goes through it (and so do pictures of the map)."""
        ox, oy, yaw = self.origin
        cs, sn = math.cos(yaw), math.sin(yaw)
        return np.array([[cs, -sn, ox], [sn, cs, oy], [0.0, 0.0, 1.0]])

    def cell_to_map(self, cells: npt.ArrayLike) -> npt.NDArray[np.float64]:
        """(row, col) cell-unit points (..., 2) -> map-frame metres (mx, my) (see [`map_to_world()`][map_to_world]);
        an integer cell gives its centre, ``(r - 0.5, c - 0.5)`` its upper-left corner."""
        c = np.asarray(cells, dtype=float)
        mx = (c[..., 1] + 0.5) * self.resolution  # along the map's x axis from its origin
        my = (self.free.shape[0] - 1 - c[..., 0] + 0.5) * self.resolution  # row 0 is the top: the largest y
        return np.stack([mx, my], axis=-1)

    def cell_to_world(self, cells: npt.ArrayLike) -> npt.NDArray[np.float64]:
        """(row, col) cells (..., 2) -> world (x, y) of their centres."""
        m = self.cell_to_map(cells)
        t = self.map_to_world()
        return np.stack([t[0, 2] + t[0, 0] * m[..., 0] + t[0, 1] * m[..., 1],
                         t[1, 2] + t[1, 0] * m[..., 0] + t[1, 1] * m[..., 1]], axis=-1)

    def extent(self) -> tuple[float, float, float, float]:
        """The map's bounds in world metres, ``(x_min, x_max, y_min, y_max)`` (of its corners)."""
        return self.crop_extent(0, self.shape[0], 0, self.shape[1])

    def crop_extent(self, r0: int, r1: int, c0: int, c1: int) -> tuple[float, float, float, float]:
        """The world bounds ``(x_min, x_max, y_min, y_max)`` of the cells ``[r0:r1, c0:c1]`` (their corners)."""
        corners = self.cell_to_world([[r0 - 0.5, c0 - 0.5], [r0 - 0.5, c1 - 0.5], [r1 - 0.5, c0 - 0.5],
                                      [r1 - 0.5, c1 - 0.5]])
        x, y = corners[:, 0], corners[:, 1]
        return (float(x.min()), float(x.max()), float(y.min()), float(y.max()))

    def describe_extent(self) -> str:
        """The extent as text, e.g. ``"x -5.00..10.00 m, y -3.00..4.50 m (300x150 cells of 0.05 m)"``."""
        x0, x1, y0, y1 = self.extent()
        rows, cols = self.shape
        if not self.has_resolution:
            return f"x {x0:g}..{x1:g}, y {y0:g}..{y1:g} in cells ({cols}x{rows} cells; the map has no resolution)"
        return f"x {x0:.2f}..{x1:.2f} m, y {y0:.2f}..{y1:.2f} m ({cols}x{rows} cells of {self.resolution:g} m)"

    def _raw_cells(self, xy: npt.ArrayLike) -> npt.NDArray[np.float64]:
        p = np.asarray(xy, dtype=float)
        if p.shape[-1:] != (2,):
            raise ValueError(f"xy: expected (x, y) points of shape (..., 2), got shape {p.shape}")
        ox, oy, yaw = self.origin
        cs, sn = math.cos(yaw), math.sin(yaw)
        dx, dy = p[..., 0] - ox, p[..., 1] - oy
        mx, my = cs * dx + sn * dy, -sn * dx + cs * dy
        col = np.floor(mx / self.resolution)
        row = self.free.shape[0] - 1 - np.floor(my / self.resolution)
        return np.stack([row, col], axis=-1)

    def contains(self, xy: npt.ArrayLike) -> npt.NDArray[np.bool_] | bool:
        """Whether world points (x, y) (..., 2) lie on the map (a bool, or an array of them)."""
        cells = self._raw_cells(xy)
        rows, cols = self.shape
        inside = np.isfinite(cells).all(axis=-1) & (cells[..., 0] >= 0) & (cells[..., 0] < rows) \
            & (cells[..., 1] >= 0) & (cells[..., 1] < cols)
        return bool(inside) if inside.ndim == 0 else inside

    def world_to_cell(self, xy: npt.ArrayLike, *, strict: bool = False) -> npt.NDArray[np.int64]:
        """World (x, y) (..., 2) -> the (row, col) cells containing them.

        Without ``strict`` a point off the map gives a cell outside the grid
        (negative or too large: do not index ``free`` with it, numpy would wrap
        it around); with ``strict=True`` such a point raises ``IndexError``
        naming the point and the map's extent. See also [`contains()`][contains].
        """
        cells = self._raw_cells(xy)
        if strict:
            inside = np.atleast_1d(self.contains(xy))
            if not inside.all():
                bad = np.atleast_2d(np.asarray(xy, dtype=float).reshape(-1, 2))[int(np.argmin(inside.ravel()))]
                raise IndexError(f"xy: the point ({bad[0]:g}, {bad[1]:g}) is outside the map: {self.describe_extent()}")
        elif not np.isfinite(cells).all():
            raise ValueError("xy: points must be finite numbers")
        return cells.astype(np.int64)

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
        hint = (" (a nav_msgs/OccupancyGrid message's flat data, rows from the origin up: "
                "atstar.ros.grid_from_msg reads the message)" if occ.ndim == 1 else "")
        raise ValueError(f"occupancy: expected a 2-D grid, got shape {occ.shape}{hint}")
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


def _to_8bit(values: npt.NDArray[Any], maxval: int) -> npt.NDArray[np.uint8]:
    """Samples of ``0..maxval`` as 8-bit values, rounded half up: ``floor(v * 255 / maxval + 0.5)``.

    For 16-bit data (maxval 65535) that is ``(v + 128) // 257``, the 8-bit
    reduction GraphicsMagick makes when Nav2's map server reads a 16-bit
    image as 8-bit grey; a 16-bit copy of an 8-bit map (v = 257 p) gives p back.
    """
    v = np.minimum(np.asarray(values, dtype=np.float64), maxval)
    if maxval == 255:
        return v.astype(np.uint8)
    return np.floor(v * 255.0 / maxval + 0.5).astype(np.uint8)


def _read_pgm(path: PathLike) -> npt.NDArray[np.uint8]:
    """A binary (P5) or ASCII (P2) PGM as 8-bit grey; other maxvals are scaled to 0..255."""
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
        try:
            ascii_img = np.array([int(v) for v in values[: width * height]], dtype=np.int64).reshape(height, width)
        except ValueError:
            raise ValueError(f"{where}: an ASCII PGM holds whole numbers only") from None
        return _to_8bit(np.clip(ascii_img, 0, maxval), maxval)
    body = data[i + 1 :]
    size = 2 if maxval > 255 else 1
    if len(body) < width * height * size:
        raise ValueError(f"{where}: truncated PGM: {len(body)} of {width * height * size} pixel bytes")
    dtype = np.dtype(">u2") if size == 2 else np.dtype(np.uint8)
    img = np.frombuffer(body[: width * height * size], dtype=dtype).reshape(height, width)
    return _to_8bit(img, maxval)


def _write_pgm(path: PathLike, image: npt.NDArray[np.uint8]) -> None:
    h, w = image.shape
    with open_replacing(path, "wb") as fh:
        fh.write(f"P5\n# written by atstar\n{w} {h}\n255\n".encode("ascii"))
        fh.write(np.ascontiguousarray(image, dtype=np.uint8).tobytes())


#: Pillow modes holding one grey channel of more than 8 bits (16-bit PNGs open as these).
_WIDE_GREY_MODES = ("I", "I;16", "I;16B", "I;16L", "I;16N")


def read_pixels(path: PathLike) -> tuple[npt.NDArray[np.uint8], npt.NDArray[np.uint8] | None]:
    """An image as 8-bit samples: ``(colour, alpha)``.

    ``colour`` is ``(H, W, 1)`` for grey images and ``(H, W, 3)`` for colour
    ones (palette images are expanded); ``alpha`` is ``(H, W)`` (255 = opaque)
    or None. Images of more than 8 bits per sample are reduced to 8 bits, as
    Nav2's map server does: 16-bit grey PNG and PGM samples become
    ``(v + 128) // 257``. (16-bit colour PNGs are reduced by Pillow itself, to
    their high byte.) PGMs are read here; everything else through Pillow.
    """
    where = os.fspath(path)
    if where.lower().endswith(".pgm"):
        return _read_pgm(path)[..., None], None
    try:
        from PIL import Image, UnidentifiedImageError
    except ImportError:  # pragma: no cover
        raise ImportError("reading PNG maps needs Pillow (installed with matplotlib)") from None
    try:
        with Image.open(path) as im:
            im.load()
            mode = im.mode
            if mode in _WIDE_GREY_MODES:
                wide = np.asarray(im).astype(np.int64)
                return _to_8bit(np.clip(wide, 0, 65535), 65535)[..., None], None
            if mode == "1":
                im, mode = im.convert("L"), "L"
            elif mode == "P":
                has_alpha = "transparency" in im.info
                im, mode = im.convert("RGBA" if has_alpha else "RGB"), ("RGBA" if has_alpha else "RGB")
            elif mode == "PA":
                im, mode = im.convert("RGBA"), "RGBA"
            elif mode not in ("L", "LA", "RGB", "RGBA"):
                im, mode = im.convert("RGB"), "RGB"
            arr = np.asarray(im, dtype=np.uint8)
    except UnidentifiedImageError:
        raise ValueError(f"{where}: not an image file Pillow can read") from None
    except OSError as exc:
        raise ValueError(f"{where}: cannot read the image: {exc}") from None
    if arr.ndim == 2:
        return arr[..., None], None
    if mode in ("LA", "RGBA"):
        return np.ascontiguousarray(arr[..., :-1]), np.ascontiguousarray(arr[..., -1])
    return arr, None


def _colour_sum(colour: npt.NDArray[np.uint8]) -> npt.NDArray[np.float64]:
    """R + G + B per pixel (a grey sample counts for all three, as an image library expands it)."""
    total: npt.NDArray[np.float64] = colour.sum(axis=2, dtype=np.float64)
    return total * 3.0 if colour.shape[2] == 1 else total


def read_image(path: PathLike) -> npt.NDArray[np.uint16]:
    """An 8-bit grey image (H, W): the mean of R, G and B, rounded (alpha is ignored).

    PGM or any image file Pillow reads; 16-bit images are reduced to 8 bits
    first (see [`read_pixels()`][read_pixels]).
    """
    colour, _ = read_pixels(path)
    return np.floor(_colour_sum(colour) / 3.0 + 0.5).astype(np.uint16)


#: The keys a map_server YAML file must hold (``mode`` is optional, "trinary" by default).
ROS_MAP_KEYS = ("image", "resolution", "origin", "negate", "occupied_thresh", "free_thresh")


def _ros_metadata(where: str, meta: Any) -> tuple[str, float, tuple[float, float, float], bool, float, float, str]:
    if not isinstance(meta, dict):
        raise ValueError(f"{where}: a map_server YAML file holds a mapping of keys, got {type(meta).__name__}")
    missing = [k for k in ROS_MAP_KEYS if meta.get(k) is None]
    if missing:
        raise ValueError(f"{where}: missing key(s) {missing}; a map_server YAML needs {', '.join(ROS_MAP_KEYS)} "
                         "(and optionally mode), as map_server does")
    numbers = {}
    for key in ("resolution", "occupied_thresh", "free_thresh"):
        value = meta[key]
        if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
            raise ValueError(f"{where}: '{key}' must be a number, got {value!r}")
        numbers[key] = float(value)
    resolution, occ_t, free_t = numbers["resolution"], numbers["occupied_thresh"], numbers["free_thresh"]
    negate_value = meta["negate"]
    if not isinstance(negate_value, (bool, int)):
        raise ValueError(f"{where}: 'negate' must be 0, 1, true or false, got {negate_value!r}")
    raw_origin = meta["origin"]
    try:
        origin = tuple(float(v) for v in raw_origin)
    except (TypeError, ValueError):
        raise ValueError(f"{where}: 'origin' must be [x, y, yaw] numbers, got {raw_origin!r}") from None
    if len(origin) != 3 or not all(math.isfinite(v) for v in origin):
        raise ValueError(f"{where}: 'origin' must be [x, y, yaw], got {raw_origin!r}")
    if resolution <= 0:
        raise ValueError(f"{where}: resolution must be > 0 m/cell, got {resolution}")
    if not 0 <= free_t <= occ_t <= 1:
        raise ValueError(f"{where}: need 0 <= free_thresh <= occupied_thresh <= 1, got {free_t}, {occ_t}")
    mode = str(meta.get("mode", "trinary"))
    if mode not in ("trinary", "scale", "raw"):
        raise ValueError(f"{where}: mode must be trinary, scale or raw, got {mode!r}")
    if mode == "scale" and free_t == occ_t:
        raise ValueError(f"{where}: mode scale needs free_thresh < occupied_thresh, got both {free_t}")
    image = str(meta["image"])
    if not image:
        raise ValueError(f"{where}: 'image' is empty")
    return image, resolution, (origin[0], origin[1], origin[2]), bool(negate_value), occ_t, free_t, mode


def ros_occupancy(colour: npt.NDArray[np.uint8], alpha: npt.NDArray[np.uint8] | None, *, mode: str = "trinary",
                  negate: bool = False, occupied_thresh: float = 0.65,
                  free_thresh: float = 0.196) -> npt.NDArray[np.int8]:
    """OccupancyGrid values (0..100, -1 unknown) from 8-bit pixels, by Nav2 map_server's rules.

    ``colour`` is ``(H, W, 1)`` grey or ``(H, W, 3)`` RGB, ``alpha`` ``(H, W)``
    or None (see [`read_pixels()`][read_pixels]). Let ``m`` be the mean of R, G and B
    (unrounded) and ``shade = m / 255``; ``occ = 1 - shade`` (``shade`` with
    ``negate``).

    - trinary: ``occ > occupied_thresh`` -> 100, ``occ < free_thresh`` -> 0,
      else -1. With an alpha channel ``m`` is the mean of R, G, B *and* alpha:
      both map servers (ROS 1's and Nav2's) average it in here, so a
      transparent pixel reads darker and an opaque grey one lighter; it is kept
      so that a map loads as it does in ROS. (Of a grey + alpha image Nav2
      averages grey, grey, grey and alpha.)
    - scale: a pixel that is not fully opaque -> -1; otherwise 100 and 0 by
      the thresholds as above, and between them
      ``rint((occ - free_thresh) / (occupied_thresh - free_thresh) * 100)``
      (Nav2: values 0..100). ROS 1's map_server instead writes
      ``trunc(99 * (occ - free_thresh) / (occupied_thresh - free_thresh))``
      (0..99) and marks only fully transparent pixels (alpha 0) unknown.
    - raw: ``round(m)`` itself when it is 0..100, else -1; ``negate`` does not
      apply (Nav2; ROS 1 applies ``negate`` to raw values and truncates).
    """
    csum = _colour_sum(colour)
    if mode == "trinary" and alpha is not None:
        mean = (csum + alpha) / 4.0
    else:
        mean = csum / 3.0
    if mode == "raw":
        value = np.floor(mean + 0.5)
        out: npt.NDArray[np.int8] = np.where(value <= 100, value, -1).astype(np.int8)
        return out
    shade = mean / 255.0
    occ = shade if negate else 1.0 - shade
    occupancy = np.full(occ.shape, -1, dtype=np.int8)
    occupancy[occ > occupied_thresh] = 100
    occupancy[occ < free_thresh] = 0
    if mode == "scale":
        between = (occ >= free_thresh) & (occ <= occupied_thresh)
        occupancy[between] = np.rint((occ[between] - free_thresh) / (occupied_thresh - free_thresh) * 100.0)
        if alpha is not None:
            occupancy[alpha != 255] = -1
    return occupancy


def load_ros_map(path: PathLike, *, unknown: str = "obstacle") -> GridMap:
    """Read a ROS map_server map: the YAML file and the image it names (PGM, PNG, ...).

    The YAML keys ``image`` (relative to the YAML file's folder unless
    absolute), ``resolution`` (m/cell), ``origin`` [x, y, yaw] (the pose of
    the lower-left corner), ``negate``, ``occupied_thresh`` and
    ``free_thresh`` are required, as map_server requires them; ``mode`` is
    "trinary" (the default), "scale" or "raw". Pixels become occupancy values
    as Nav2's map server computes them ([`ros_occupancy()`][ros_occupancy]); 16-bit images
    are reduced to 8 bits first ([`read_pixels()`][read_pixels]). ``unknown`` decides
    whether unknown cells (-1) are walkable; a cell is walkable when its value
    is below 50 ([`occupancy_to_free()`][occupancy_to_free]).
    """
    from . import _yaml

    if unknown not in UNKNOWN_POLICIES:
        raise ValueError(f"unknown: expected one of {UNKNOWN_POLICIES}, got {unknown!r}")
    where = os.fspath(path)
    with open(path, encoding="utf-8") as fh:
        try:
            meta = _yaml.load(fh)  # 5e-2 is a number, as map_server's yaml-cpp reads it
        except _yaml.YAMLError as exc:
            raise ValueError(f"{where}: not valid YAML: {exc}") from None
    image, resolution, origin, negate, occ_t, free_t, mode = _ros_metadata(where, meta)
    image_path = os.path.join(os.path.dirname(where), image)
    if not os.path.isfile(image_path):
        raise FileNotFoundError(f"{where}: the image it names, {image_path}, does not exist")
    colour, alpha = read_pixels(image_path)
    occupancy = ros_occupancy(colour, alpha, mode=mode, negate=negate, occupied_thresh=occ_t, free_thresh=free_t)
    free = occupancy_to_free(occupancy, unknown=unknown)
    return GridMap(free=free, resolution=resolution, origin=origin, occupancy=occupancy)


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
    with open_replacing(path, "w", encoding="utf-8") as fh:
        fh.write(f"image: {stem}.pgm\nmode: trinary\nresolution: {resolution}\n"
                 f"origin: [{origin[0]}, {origin[1]}, {origin[2]}]\nnegate: 0\n"
                 "occupied_thresh: 0.65\nfree_thresh: 0.196\n")


def load_map(path: PathLike, *, unknown: str = "obstacle", threshold: int = 128) -> GridMap:
    """Any supported map by its extension.

    .yaml/.yml: ROS map_server; .map: MovingAI; .npy: an array (nonzero =
    walkable; NaN or infinite cells are an error naming the file and the
    cell, as [`atstar.astar()`][atstar.astar] has them); .png/.pgm/other images: grey
    values >= ``threshold`` walkable (white = free). Only map_server maps have
    a resolution; the others come with ``has_resolution=False``.
    """
    from ._convert import as_free_grid

    where = os.fspath(path)
    ext = os.path.splitext(where)[1].lower()
    if not os.path.isfile(where):
        raise FileNotFoundError(f"{where}: no such map file")
    if ext in (".yaml", ".yml"):
        return load_ros_map(path, unknown=unknown)
    if ext == ".map":
        return GridMap(free=load_movingai(path), has_resolution=False)
    if ext == ".npy":
        try:
            arr = np.load(where, allow_pickle=False)
        except ValueError as exc:
            raise ValueError(f"{where}: not a numeric .npy array: {exc}") from None
        if arr.ndim != 2 or arr.size == 0:
            raise ValueError(f"{where}: expected a non-empty 2-D array, got shape {arr.shape}")
        return GridMap(free=np.asarray(as_free_grid(arr, where), dtype=bool), has_resolution=False)
    return GridMap(free=read_image(path) >= threshold, has_resolution=False)
