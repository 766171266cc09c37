"""Tracking scored as the field scores it: CLEAR MOT (MOTA, MOTP, identity switches) and IDF1
with ``motmetrics``, at a distance gate (0.75 m, as leg_tracker's paper scores its recordings:
Leigh et al., ICRA 2015), and, for a following recording, the share of annotated scans whose
target lies within the gate of the followed person.

Frames are lists, one item per scan: a mapping ``{id: (x, y)}`` of the people there (any
frame, the same for truth and hypotheses, metres). From the simulator, a run's
``RunResult.truth_frames`` and ``track_frames`` are them (truth: every person present in some
laser's field of view and range; hypotheses: the confirmed tracks of ``Command.people``;
``RunResult.mot()`` scores them); for a recording, annotate each scan's
people in the robot's frame and take each step's ``Command.people``.

Needs the ``mot`` extra (``pip install atstar[mot]``: motmetrics).
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from ._extras import MissingExtra

__all__ = ["GATE", "MotScores", "clear_mot", "following_kept", "people_frames"]

#: Distance (m) within which a track matches a person (leg_tracker's CLEAR MOT gate).
GATE = 0.75

Frame = Mapping[Any, "tuple[float, float]"]


@dataclass(frozen=True)
class MotScores:
    """CLEAR MOT and identity scores of one sequence: ``mota``, ``motp`` (mean matched distance, m),
    ``idf1``, ``switches`` (identity switches), ``misses``, ``false_positives``, ``objects`` (person
    instances annotated), ``frames``."""

    mota: float
    motp: float
    idf1: float
    switches: int
    misses: int
    false_positives: int
    objects: int
    frames: int

    def as_dict(self) -> dict[str, float | int]:
        return {k: getattr(self, k) for k in self.__dataclass_fields__}


def _motmetrics() -> Any:
    try:
        import motmetrics
    except ImportError:  # pragma: no cover - the test extra has it
        raise MissingExtra("scoring tracks (CLEAR MOT, IDF1) needs the motmetrics package: "
                           "python -m pip install 'atstar[mot]'") from None
    return motmetrics


def _check_frames(frames: Any, name: str) -> list[Frame]:
    if isinstance(frames, (str, bytes)) or not isinstance(frames, Sequence):
        raise TypeError(f"{name}: expected a list of frames ({{id: (x, y)}} per scan), got {type(frames).__name__}")
    out = []
    for i, f in enumerate(frames):
        if not isinstance(f, Mapping):
            raise TypeError(f"{name}[{i}]: expected a mapping {{id: (x, y)}}, got {type(f).__name__}")
        for key, xy in f.items():
            try:
                x, y = float(xy[0]), float(xy[1])
            except (TypeError, ValueError, IndexError):
                raise TypeError(f"{name}[{i}][{key!r}]: expected (x, y) in metres, got {xy!r}") from None
            if not (math.isfinite(x) and math.isfinite(y)):
                raise ValueError(f"{name}[{i}][{key!r}]: ({x}, {y}) is not a finite position")
        out.append(f)
    return out


def clear_mot(truth: Sequence[Frame], hypotheses: Sequence[Frame], gate: float = GATE) -> MotScores:
    """CLEAR MOT and IDF1 of ``hypotheses`` against ``truth`` (the same number of frames), a track
    matching a person within ``gate`` m (motmetrics' Euclidean distances, squared gate)."""
    t = _check_frames(truth, "truth")
    h = _check_frames(hypotheses, "hypotheses")
    if len(t) != len(h):
        raise ValueError(f"hypotheses: expected {len(t)} frames (one per frame of truth), got {len(h)}")
    if isinstance(gate, bool) or not isinstance(gate, (int, float)) or not (math.isfinite(gate) and gate > 0):
        raise ValueError(f"gate: expected a distance in metres > 0, got {gate!r}")
    mm = _motmetrics()
    acc = mm.MOTAccumulator(auto_id=True)
    numbers: dict[tuple[int, Any], int] = {}  # motmetrics takes numeric ids: any id gets one of its own

    def number(side: int, key: Any) -> int:
        return numbers.setdefault((side, key), len(numbers))

    for ft, fh in zip(t, h):
        oids, hids = [number(0, k) for k in ft], [number(1, k) for k in fh]
        ft = {number(0, k): v for k, v in ft.items()}
        fh = {number(1, k): v for k, v in fh.items()}
        a = np.array([ft[k] for k in oids], dtype=float).reshape(-1, 2)
        b = np.array([fh[k] for k in hids], dtype=float).reshape(-1, 2)
        dist = mm.distances.norm2squared_matrix(a, b, max_d2=gate * gate)
        acc.update(oids, hids, np.sqrt(dist))
    mh = mm.metrics.create()
    s = mh.compute(acc, metrics=["mota", "motp", "idf1", "num_switches", "num_misses", "num_false_positives",
                                 "num_objects", "num_frames"], name="run")
    row = s.loc["run"]

    def real(v: Any) -> float:
        v = float(v)
        return v if math.isfinite(v) else math.nan

    return MotScores(real(row["mota"]), real(row["motp"]), real(row["idf1"]), int(row["num_switches"]),
                     int(row["num_misses"]), int(row["num_false_positives"]), int(row["num_objects"]),
                     int(row["num_frames"]))


def following_kept(targets: Sequence[Any], person: Sequence[Any], gate: float = GATE) -> float:
    """The share of annotated scans (``person[i]`` not None) whose follower target ``targets[i]``
    (None: no target) lies within ``gate`` m of the followed person: leg_tracker's score of a
    following recording (its misses counted against the annotated scans)."""
    if len(targets) != len(person):
        raise ValueError(f"targets: expected {len(person)} (one per scan of person), got {len(targets)}")
    annotated = kept = 0
    for tgt, p in zip(targets, person):
        if p is None:
            continue
        annotated += 1
        if tgt is not None and math.hypot(float(tgt[0]) - float(p[0]), float(tgt[1]) - float(p[1])) <= gate:
            kept += 1
    if annotated == 0:
        raise ValueError("person: no annotated scan to score")
    return kept / annotated


def people_frames(people_per_step: Sequence[Any], confirmed_only: bool = True) -> list[dict[int, tuple[float, float]]]:
    """Hypothesis frames from each step's ``Command.people`` (robot frame): ``{track id: xy}``,
    the confirmed tracks (``confirmed_only``) or every track."""
    out = []
    for people in people_per_step:
        frame = {}
        for p in people:
            if confirmed_only and not p.confirmed:
                continue
            frame[int(p.id)] = (float(p.xy[0]), float(p.xy[1]))
        out.append(frame)
    return out
