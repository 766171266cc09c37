"""A replay's pictures: the commanded heading per scan and the GIF of the windows."""

from __future__ import annotations

import os
from types import SimpleNamespace
from typing import TYPE_CHECKING, Any, Callable

import numpy as np

if TYPE_CHECKING:
    from .replay import Step

__all__ = ["save_figures"]


def save_figures(out: str, name: str, planner: str, config: Any, steps: list[Step], t0_ns: int,
                 snapshots: list[dict[str, Any]] | None, progress: Callable[[int, int], None] | None = None) -> None:
    """A replay's pictures in ``out``: ``headings.png`` (the commanded heading and |Δγ| per scan, titled by the
    bag's ``name``) and, given ``snapshots``, ``windows.gif`` (the windows with their plans)."""
    from .. import plot

    t = np.array([(s.t_ns - t0_ns) / 1e9 for s in steps])
    run = SimpleNamespace(planner=planner, log={"t": t, "desired_heading": np.array([s.heading for s in steps])})
    plot.save_headings(os.path.join(out, "headings.png"), [run], config=config,
                       title=f"{name}: commanded heading and |Δγ| per scan")
    if snapshots is not None:
        plot.save_window_animation(os.path.join(out, "windows.gif"), snapshots, progress=progress)
