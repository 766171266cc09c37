"""Map I/O.

MovingAI benchmark maps and scenarios (https://movingai.com/benchmarks/formats.html):
``.map`` files hold a header (``type``, ``height``, ``width``, ``map``) and
then ``height`` rows of ``width`` characters, where ``.``, ``G`` and ``S``
are walkable and everything else (``@``, ``O``, ``T``, ``W``) is blocked.
``.scen`` files list queries as ``bucket map width height start_x start_y
goal_x goal_y optimal_length`` with ``x`` the column and ``y`` the row.
"""

from __future__ import annotations

import os
from typing import NamedTuple, Union

import numpy as np
import numpy.typing as npt

__all__ = ["Scenario", "load_movingai", "load_scenarios", "maze", "random_obstacles"]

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
        r, c = rng.uniform(0, rows), rng.uniform(0, cols)
        free[(rr - r) ** 2 + (cc - c) ** 2 <= radius**2] = False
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
