"""Generate the example data shipped in ``atstar.data`` (run from the repository root, with atstar installed):

    python tools/make_example_data.py          # rewrites python/atstar/data/office.*, rooms.map* and plaza.txt

- ``office.yaml`` + ``office.pgm``: a ROS map_server map of a small office as
  a SLAM run leaves it: 0.05 m cells, an origin with negative coordinates,
  walls 0.15 m thick with doors, desks and shelves, a meeting-room table, the
  outside and one room the robot never entered unknown (grey 205), scattered
  occupied speckles and ragged wall faces from laser noise.
- ``rooms.map`` + ``rooms.map.scen``: a 64x64 MovingAI map (rooms joined by
  doors, some trees) and a scenario file whose optimal lengths this script
  computes with an independent Dijkstra search (not atstar's A*).
- ``plaza.txt``: pedestrians in the ETH/UCY format (``frame ped_id x y``, tab
  separated, frame ids stepping by 10 = 0.4 s): walkers crossing a 16 x 12 m
  plaza on straight and curved paths at 0.8-1.5 m/s, moved by atstar's own
  person model (``atstar.sim.world.Person``, kind "waypoints"), no two bodies
  (radius 0.3 m) ever closer than :data:`PLAZA_GAP`; walker 1 crosses the
  whole plaza from the west for a following run (``atstar run --pedestrians
  plaza.txt --follow 1``).

Everything is drawn from a seeded generator, so the files are the same on
every run. The project made these maps; they are not copies of any other map.
"""

from __future__ import annotations

import heapq
import math
import os
import sys

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
DATA = os.path.join(HERE, "..", "python", "atstar", "data")

FREE, OCCUPIED, UNKNOWN = 254, 0, 205


def office() -> tuple[np.ndarray, float, tuple[float, float, float]]:
    """The office as a map_saver image (254 free, 0 occupied, 205 unknown), resolution, origin."""
    res = 0.05
    width_m, height_m = 18.0, 11.0
    rows, cols = int(round(height_m / res)), int(round(width_m / res))
    img = np.full((rows, cols), UNKNOWN, np.uint8)
    rng = np.random.default_rng(20240611)

    def box(x0: float, y0: float, x1: float, y1: float, value: int) -> None:
        # metres from the building's lower-left outer corner at (1.0, 1.0) of the image
        c0, c1 = int(round((x0 + 1.0) / res)), int(round((x1 + 1.0) / res))
        r0, r1 = rows - int(round((y1 + 1.0) / res)), rows - int(round((y0 + 1.0) / res))
        img[max(r0, 0):max(r1, 0), max(c0, 0):max(c1, 0)] = value

    wall = 0.15
    bw, bh = 16.0, 9.0  # the building's outer size
    box(0, 0, bw, bh, FREE)
    for x0, y0, x1, y1 in ((0, 0, bw, wall), (0, bh - wall, bw, bh), (0, 0, wall, bh), (bw - wall, 0, bw, bh)):
        box(x0, y0, x1, y1, OCCUPIED)
    # a corridor along y = 3.6..5.4 between two rows of rooms
    box(0, 3.6 - wall, bw, 3.6, OCCUPIED)
    box(0, 5.4, bw, 5.4 + wall, OCCUPIED)
    for x in (4.0, 8.0, 12.0):  # room walls, south and north of the corridor
        box(x - wall / 2, 0, x + wall / 2, 3.6, OCCUPIED)
        box(x - wall / 2, 5.4, x + wall / 2, bh, OCCUPIED)
    for x in (1.4, 5.4, 9.4, 13.4):  # doors 0.9 m wide onto the corridor
        box(x, 3.6 - wall - 0.01, x + 0.9, 3.6 + 0.01, FREE)
        box(x + 0.6, 5.4 - 0.01, x + 1.5, 5.4 + wall + 0.01, FREE)
    box(8.0 - wall, 1.2, 8.0 + wall, 2.1, FREE)  # a door between two southern rooms
    # desks and shelves
    for x0, y0, x1, y1 in ((0.5, 0.5, 2.1, 1.2), (2.5, 0.5, 3.7, 1.2), (4.5, 2.4, 6.0, 3.1), (6.6, 0.4, 7.6, 1.8),
                           (8.6, 0.5, 10.4, 1.1), (10.9, 2.5, 11.6, 3.2), (12.5, 0.4, 15.5, 0.8),
                           (0.4, 8.2, 3.6, 8.6), (4.6, 6.0, 5.4, 6.8), (6.3, 7.6, 7.6, 8.5),
                           (12.6, 8.3, 15.6, 8.6), (13.0, 6.2, 14.2, 7.0)):
        box(x0, y0, x1, y1, OCCUPIED)
    # the meeting room's round table (north-west of the middle)
    rr, cc = np.mgrid[0:rows, 0:cols]
    tx, ty, tr = 10.0, 7.2, 0.7
    inside = np.hypot((cc + 0.5) * res - 1.0 - tx, (rows - rr - 0.5) * res - 1.0 - ty) <= tr
    img[inside] = OCCUPIED
    # the room the robot never entered (north-east): unknown behind its door
    box(12.0 + wall / 2, 5.4 + wall, bw - wall, bh - wall, UNKNOWN)
    box(13.4 + 0.6, 5.4 + wall, 13.4 + 1.5, 5.4 + wall + 0.6, FREE)  # what the laser saw through the door
    # laser noise: ragged wall faces and speckles in free space
    occupied = img == OCCUPIED
    edge = np.zeros_like(occupied)
    edge[1:-1, 1:-1] = ~occupied[1:-1, 1:-1] & (img[1:-1, 1:-1] == FREE) & (
        occupied[:-2, 1:-1] | occupied[2:, 1:-1] | occupied[1:-1, :-2] | occupied[1:-1, 2:])
    img[edge & (rng.random(img.shape) < 0.08)] = OCCUPIED
    free = img == FREE
    img[free & (rng.random(img.shape) < 0.0004)] = OCCUPIED
    origin = (-3.0, -2.0, 0.0)  # the building's corner at (-2.0, -1.0) in the map frame
    return img, res, origin


def write_pgm(path: str, img: np.ndarray) -> None:
    h, w = img.shape
    with open(path, "wb") as fh:
        fh.write(f"P5\n# CREATOR: atstar tools/make_example_data.py {0.05:.3f} m/pix\n{w} {h}\n255\n".encode("ascii"))
        fh.write(np.ascontiguousarray(img).tobytes())


def rooms_map() -> np.ndarray:
    """A 64x64 MovingAI map as characters: '.' ground, '@' walls, 'T' trees."""
    n = 64
    rng = np.random.default_rng(7)
    grid = np.full((n, n), ".", dtype="<U1")
    grid[0, :] = grid[-1, :] = grid[:, 0] = grid[:, -1] = "@"
    for k in (16, 32, 48):
        grid[k, :] = "@"
        grid[:, k] = "@"
    for k in (16, 32, 48):  # doors through each wall segment, at seeded places
        for lo in (0, 16, 32, 48):
            for axis in (0, 1):
                door = int(rng.integers(lo + 3, lo + 13))
                if rng.random() < 0.8:
                    if axis == 0:
                        grid[k, door:door + 2] = "."
                    else:
                        grid[door:door + 2, k] = "."
    trees = rng.random((n, n)) < 0.06
    grid[(grid == ".") & trees] = "T"
    grid[1:4, 1:4] = "."
    grid[-4:-1, -4:-1] = "."
    return grid


def dijkstra(free: np.ndarray, start: tuple[int, int]) -> np.ndarray:
    """Octile distances from ``start`` (no corner cutting), by a plain Dijkstra search."""
    rows, cols = free.shape
    dist = np.full(free.shape, math.inf)
    dist[start] = 0.0
    heap = [(0.0, start)]
    while heap:
        d, (r, c) = heapq.heappop(heap)
        if d > dist[r, c]:
            continue
        for dr in (-1, 0, 1):
            for dc in (-1, 0, 1):
                if not (dr or dc):
                    continue
                nr, nc = r + dr, c + dc
                if not (0 <= nr < rows and 0 <= nc < cols) or not free[nr, nc]:
                    continue
                if dr and dc and not (free[r + dr, c] and free[r, c + dc]):
                    continue
                nd = d + (math.sqrt(2.0) if dr and dc else 1.0)
                if nd < dist[nr, nc]:
                    dist[nr, nc] = nd
                    heapq.heappush(heap, (nd, (nr, nc)))
    return dist


#: The plaza's size (m), the frame step (s per 10 frames), how long the recording lasts (s) and how many walk.
PLAZA_SIZE = (16.0, 12.0)
PLAZA_STEP = 0.4
PLAZA_SECONDS = 60.0
PLAZA_WALKERS = 24
#: Closest two walkers' centres ever come (m): two bodies of 0.3 m and a 0.1 m gap.
PLAZA_GAP = 0.7


def _walk(points: list[tuple[float, float]], speed: float, frames: int) -> np.ndarray:
    """(k, 2) positions every PLAZA_STEP s along ``points`` at ``speed``, from the first point until the last
    is reached (at most ``frames``): atstar's waypoint person."""
    from atstar.sim.world import Person

    person = Person(kind="waypoints", x=points[0][0], y=points[0][1], speed=speed, points=np.array(points[1:]))
    person.reset(0)
    out = [(person.x, person.y)]
    end = points[-1]
    while len(out) < frames and math.hypot(person.x - end[0], person.y - end[1]) > 1e-9:
        person.step(PLAZA_STEP)
        out.append((person.x, person.y))
    return np.array(out)


def _closest(a: np.ndarray, ta: int, b: np.ndarray, tb: int) -> float:
    """The smallest distance between two walkers while both are there (positions from frame numbers ta, tb;
    linear between frames, as the file is read), inf if they never are."""
    lo, hi = max(ta, tb), min(ta + len(a), tb + len(b)) - 1
    if hi < lo:
        return math.inf
    d = a[lo - ta:hi - ta + 1] - b[lo - tb:hi - tb + 1]  # their offset at each shared frame
    best = float(np.hypot(d[:, 0], d[:, 1]).min())
    if len(d) > 1:  # between frames the offset moves on a straight line: its closest point to 0
        p, q = d[:-1], d[1:] - d[:-1]
        t = np.clip(-(p * q).sum(axis=1) / np.maximum((q * q).sum(axis=1), 1e-12), 0.0, 1.0)
        best = min(best, float(np.hypot(p[:, 0] + t * q[:, 0], p[:, 1] + t * q[:, 1]).min()))
    return best


def _route(rng: np.random.Generator, width: float, height: float) -> list[tuple[float, float]]:
    """A crossing from a point on one side of the plaza to one on the opposite side, straight or curved
    (a quadratic Bezier curve sampled every ~0.5 m, its control point up to 3 m off the chord)."""
    side = int(rng.integers(4))
    if side < 2:  # west -> east or east -> west
        a, b = (0.0, rng.uniform(1.0, height - 1.0)), (width, rng.uniform(1.0, height - 1.0))
    else:  # south -> north or north -> south
        a, b = (rng.uniform(1.0, width - 1.0), 0.0), (rng.uniform(1.0, width - 1.0), height)
    if side % 2:
        a, b = b, a
    if rng.random() < 0.5:
        return [a, b]
    ax, ay = a
    bx, by = b
    length = math.hypot(bx - ax, by - ay)
    bend = rng.uniform(-3.0, 3.0)
    cx, cy = (ax + bx) / 2 - bend * (by - ay) / length, (ay + by) / 2 + bend * (bx - ax) / length
    n = max(2, int(length / 0.5))
    s = np.linspace(0.0, 1.0, n + 1)
    xs = (1 - s) ** 2 * ax + 2 * (1 - s) * s * cx + s**2 * bx
    ys = (1 - s) ** 2 * ay + 2 * (1 - s) * s * cy + s**2 * by
    return [(float(x), float(y)) for x, y in zip(xs, ys)]


def plaza(seed: int = 2026) -> list[tuple[int, int, float, float]]:
    """Rows (frame, ped_id, x, y) of walkers crossing the plaza, no two closer than PLAZA_GAP."""
    rng = np.random.default_rng(seed)
    width, height = PLAZA_SIZE
    frames = int(round(PLAZA_SECONDS / PLAZA_STEP))
    # walker 1: across the whole plaza from the west at t = 0, curving gently, for a following run
    first = [(0.0, 5.0), (5.0, 6.2), (10.0, 6.8), (width, 6.0)]
    walkers: list[tuple[int, np.ndarray]] = [(0, _walk(first, 1.1, frames))]
    tries = 0
    while len(walkers) < PLAZA_WALKERS and tries < 5000:
        tries += 1
        start = int(rng.integers(0, frames - 20))
        track = _walk(_route(rng, width, height), float(rng.uniform(0.8, 1.5)), frames - start)
        if all(_closest(track, start, other, t0) >= PLAZA_GAP for t0, other in walkers):
            walkers.append((start, track))
    if len(walkers) < PLAZA_WALKERS:
        raise RuntimeError(f"placed only {len(walkers)} of {PLAZA_WALKERS} walkers in {tries} tries")
    rows = [(10 * (t0 + k), pid, float(x), float(y)) for pid, (t0, track) in enumerate(walkers, start=1)
            for k, (x, y) in enumerate(track)]
    return sorted(rows)


def main() -> int:
    os.makedirs(DATA, exist_ok=True)
    img, res, origin = office()
    write_pgm(os.path.join(DATA, "office.pgm"), img)
    with open(os.path.join(DATA, "office.yaml"), "w") as fh:
        fh.write(f"image: office.pgm\nmode: trinary\nresolution: {res}\norigin: [{origin[0]}, {origin[1]}, {origin[2]}]\n"
                 "negate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n")
    grid = rooms_map()
    n = grid.shape[0]
    with open(os.path.join(DATA, "rooms.map"), "w") as fh:
        fh.write(f"type octile\nheight {n}\nwidth {n}\nmap\n")
        fh.write("\n".join("".join(row) for row in grid) + "\n")
    free = grid == "."
    rng = np.random.default_rng(11)
    cells = np.argwhere(free)
    lines = ["version 1"]
    pairs = [((1, 1), (n - 2, n - 2))]
    while len(pairs) < 10:
        a, b = cells[rng.integers(len(cells))], cells[rng.integers(len(cells))]
        pairs.append(((int(a[0]), int(a[1])), (int(b[0]), int(b[1]))))
    for start, goal in pairs:
        d = dijkstra(free, start)[goal]
        if not math.isfinite(d):
            continue
        bucket = int(d // 4)
        # MovingAI rows: bucket, map, width, height, start x (col), start y (row), goal x, goal y, optimal length
        lines.append(f"{bucket}\trooms.map\t{n}\t{n}\t{start[1]}\t{start[0]}\t{goal[1]}\t{goal[0]}\t{d:.8f}")
    with open(os.path.join(DATA, "rooms.map.scen"), "w") as fh:
        fh.write("\n".join(lines) + "\n")
    people = plaza()
    with open(os.path.join(DATA, "plaza.txt"), "w") as fh:  # as the ETH BIWI files: frame, id, x, y
        fh.writelines(f"{frame}\t{pid:.1f}\t{x:.2f}\t{y:.2f}\n" for frame, pid, x, y in people)
    print(f"wrote office.yaml/.pgm ({img.shape[1]}x{img.shape[0]} cells), rooms.map and rooms.map.scen "
          f"({len(lines) - 1} rows), plaza.txt ({len({p for _, p, _, _ in people})} walkers, {len(people)} rows) "
          f"to {os.path.normpath(DATA)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
