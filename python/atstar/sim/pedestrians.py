"""Real pedestrians (ETH / UCY format): tracks and following scenes from them.

A file holds rows ``frame ped_id x y`` (tab or space separated; x, y in metres
on the ground plane). Frame ids step by 10 between annotations; one such step
is ``dt`` seconds. For the ETH BIWI files: 0.4 s for "hotel" (median walking
speed 1.27 m/s); for "eth" the file was resampled from an annotation that
stepped by 6 frames at 0.4 s, so one step of 10 is 0.4 x 10 / 6 = 0.667 s
(median speed 1.47 m/s; at 0.4 s it would read 2.45 m/s, which nobody walks).
[`default_step()`][default_step] knows both.
"""

from __future__ import annotations

import math
import os
from typing import Any

import numpy as np
import numpy.typing as npt

from .world import track_position

__all__ = ["PEDESTRIAN_RADIUS", "default_step", "followable", "pedestrian_scenario", "pedestrian_tracks"]

#: The body radius of every pedestrian (m).
PEDESTRIAN_RADIUS = 0.3
#: Seconds per 10 frames, by file name (see the module's text).
STEPS = {"biwi_eth": 0.4 * 10 / 6, "biwi_hotel": 0.4}


def default_step(path: str | os.PathLike[str]) -> float:
    """Seconds per frame step of 10 for a known file (biwi_eth: 0.667, biwi_hotel: 0.4), else 0.4."""
    stem = os.path.splitext(os.path.basename(os.fspath(path)))[0]
    return STEPS.get(stem, 0.4)


def pedestrian_tracks(path: str | os.PathLike[str], dt: float = 0.4) -> dict[int, npt.NDArray[np.float64]]:
    """``{ped_id: (k, 3) array of t, x, y}``, t in seconds from the file's first frame.

    Raises ValueError naming the file and the line for rows that are not four numbers.
    """
    where = os.fspath(path)
    if not (isinstance(dt, (int, float)) and math.isfinite(dt) and dt > 0):
        raise ValueError(f"dt: expected seconds per 10 frames > 0, got {dt!r}")
    if not os.path.isfile(where):
        raise FileNotFoundError(f"{where}: no such pedestrian file")
    key = (os.path.abspath(where), os.path.getmtime(where), float(dt))
    if key not in _CACHE:  # a sweep reads the same file for each of its scenes
        _CACHE.clear()
        _CACHE[key] = _read_tracks(where, float(dt))
    return {pid: tr.copy() for pid, tr in _CACHE[key].items()}


_CACHE: dict[tuple[str, float, float], dict[int, npt.NDArray[np.float64]]] = {}


def _read_tracks(where: str, dt: float) -> dict[int, npt.NDArray[np.float64]]:
    rows = []
    with open(where, encoding="utf-8") as fh:
        for n, line in enumerate(fh, 1):
            parts = line.split()
            if not parts:
                continue
            try:
                frame, pid, x, y = (float(v) for v in parts)
            except ValueError:
                raise ValueError(f"{where}: line {n}: expected 'frame ped_id x y' (four numbers), got {line.strip()!r}") from None
            if not all(math.isfinite(v) for v in (frame, pid, x, y)):
                raise ValueError(f"{where}: line {n}: non-finite value in {line.strip()!r}")
            rows.append((frame, pid, x, y))
    if not rows:
        raise ValueError(f"{where}: no pedestrian rows")
    data = np.array(rows)
    first = data[:, 0].min()
    out: dict[int, npt.NDArray[np.float64]] = {}
    for pid in np.unique(data[:, 1]):
        r = data[data[:, 1] == pid]
        r = r[np.argsort(r[:, 0])]
        t = (r[:, 0] - first) / 10.0 * dt
        out[int(pid)] = np.column_stack([t, r[:, 2], r[:, 3]])
    return out


def followable(tracks: dict[int, npt.NDArray[np.float64]], min_duration: float = 10.0) -> list[int]:
    """Ids of the tracks lasting at least ``min_duration`` seconds, in order."""
    return [pid for pid, tr in sorted(tracks.items()) if tr[-1, 0] - tr[0, 0] >= min_duration]


#: The robot's start keeps this gap (m) to the disc of everyone present at t = 0 (its radius is 0.25 m).
START_GAP = 0.1


def _robot_start(me: npt.NDArray[np.float64], direction: float, offset: float,
                 others: list[npt.NDArray[np.float64]]) -> tuple[float, float]:
    """The robot's start ``offset`` m behind the person, or, where another pedestrian stands
    there at t = 0 (people walk in groups), the nearest offset in 0.25 m steps (1-3 m) that is
    clear by START_GAP; the clearest of them if none is."""
    t0 = float(me[0, 0])
    now = []
    for tr in others:
        if tr[0, 0] <= t0 <= tr[-1, 0]:
            now.append(track_position(tr, t0))
    offsets = [offset] + sorted((o for o in np.arange(1.0, 3.01, 0.25) if abs(o - offset) > 1e-9),
                                key=lambda o: (abs(o - offset), o))
    best, best_gap = None, -math.inf
    for o in offsets:
        x = float(me[0, 1]) - o * math.cos(direction)
        y = float(me[0, 2]) - o * math.sin(direction)
        gap = min((math.hypot(px - x, py - y) for px, py in now), default=math.inf) - PEDESTRIAN_RADIUS - 0.25
        if gap >= START_GAP:
            return x, y
        if gap > best_gap:
            best, best_gap = (x, y), gap
    assert best is not None
    return best


def pedestrian_scenario(path: str | os.PathLike[str], follow: int, *, robot_offset: float = 1.5,
                        dt: float | None = None) -> dict[str, Any]:
    """A following scene from real data: the robot follows pedestrian ``follow``.

    The followed pedestrian is a ``track`` person (radius 0.3 m) with t = 0 at
    their own first sample; every other pedestrian is a disc of radius 0.3 m
    moving along their real track, present only while they are in the data;
    the robot starts ``robot_offset`` m behind the person on their initial
    direction of motion, facing them (where another pedestrian walks there at
    t = 0, at the nearest offset between 1 and 3 m clear of them); the
    duration is the track's. ``dt`` defaults to [`default_step()`][default_step]. The scene
    has no static obstacles: its
    results measure following among people.
    """
    step = default_step(path) if dt is None else dt
    tracks = pedestrian_tracks(path, step)
    if follow not in tracks:
        raise ValueError(f"follow: pedestrian {follow!r} is not in {os.fspath(path)} (ids {min(tracks)}..{max(tracks)})")
    me = tracks[follow]
    t0, t1 = float(me[0, 0]), float(me[-1, 0])
    if t1 - t0 < 2 * step:
        raise ValueError(f"follow: pedestrian {follow} is in the data for {t1 - t0:.1f} s only; too short to follow")
    # the initial direction of motion: toward where they are 1 s on (at least one step)
    ahead = me[min(len(me) - 1, max(1, int(round(1.0 / step))))]
    direction = math.atan2(ahead[2] - me[0, 2], ahead[1] - me[0, 1])
    others = [tr for pid, tr in sorted(tracks.items()) if pid != follow and tr[-1, 0] >= t0 and tr[0, 0] <= t1]
    rx, ry = _robot_start(me, direction, robot_offset, others)
    obstacles = []
    for pid, tr in sorted(tracks.items()):
        if pid == follow or tr[-1, 0] < t0 or tr[0, 0] > t1:
            continue
        rel = tr.copy()
        rel[:, 0] -= t0
        obstacles.append({"type": "disc", "r": PEDESTRIAN_RADIUS, "track": rel.round(4).tolist(),
                          "appear": round(float(rel[0, 0]), 4), "disappear": round(float(rel[-1, 0]), 4)})
    person = me.copy()
    person[:, 0] -= t0
    stem = os.path.splitext(os.path.basename(os.fspath(path)))[0]
    return {
        "name": f"{stem}:{follow}",
        "duration": round(t1 - t0, 4),
        "robot": {"x": rx, "y": ry, "theta": direction},
        "person": {"kind": "track", "radius": PEDESTRIAN_RADIUS, "track": person.round(4).tolist()},
        "obstacles": obstacles,
    }
