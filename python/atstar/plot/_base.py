"""What every picture of atstar.plot shares: matplotlib (imported on first use, the Agg backend),
writing a figure or a GIF whole or not at all, and the colours of cells and planners."""

from __future__ import annotations

from typing import Any, Callable

from .._files import replacing

#: Cell colours of map pictures (RGB in 0..1).
FREE_RGB = (1.0, 1.0, 1.0)
OBSTACLE_RGB = (0.18, 0.18, 0.20)
UNKNOWN_RGB = (0.62, 0.68, 0.78)
INFLATED_RGB = (0.96, 0.76, 0.72)
SKELETON_COLOR = "tab:cyan"
#: A planner's colour in every picture of runs and sweeps (docs/contributing/planners.md).
PLANNER_COLORS = {"atstar": "tab:blue", "astar": "tab:orange", "vfh": "tab:green", "hysteresis": "tab:purple",
                  "biased": "tab:brown", "atstar_paper": "tab:cyan", "astar_paper": "tab:pink",
                  "heading_penalty": "tab:olive", "homotopy": "tab:red"}


def pyplot() -> Any:
    """matplotlib.pyplot, on the Agg backend (files, no window)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def finish(fig: Any, filename: str, dpi: float | None = None) -> str:
    """Write and close a figure (tight bounding box: no label is clipped), whole or not at all
    ([`atstar._files.replacing()`][atstar._files.replacing]); returns the file name."""
    plt = pyplot()
    try:
        with replacing(filename) as part:
            fig.savefig(part, bbox_inches="tight", pad_inches=0.08, dpi=dpi or "figure")
    finally:
        plt.close(fig)
    return filename


def save_gif(anim: Any, filename: str, fps: int, progress: Callable[[int, int], None] | None) -> None:
    """Encode a GIF whole or not at all: Pillow writes the frames so far when the encoding is stopped
    (Ctrl-C), and that partial GIF is removed here rather than left under ``filename``."""
    from matplotlib.animation import PillowWriter

    with replacing(filename) as part:
        anim.save(part, writer=PillowWriter(fps=fps),
                  progress_callback=None if progress is None else (lambda i, n: progress(i + 1, n)))
