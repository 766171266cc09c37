"""Where the tests and the benchmarks find the data sets that are not in the repository
(a plain module: benchmarks/ import it too, without pytest).

Each folder comes from an environment variable, or else from ``../shared/...``
beside the checkout (the development machines' layout):

- ``ATSTAR_MOVINGAI``: the MovingAI benchmark maps and scenarios
  (https://movingai.com/benchmarks/grids.html; ``arena.map``, ``brc202d.map``, ...).
- ``ATSTAR_PEDESTRIANS``: the ETH BIWI / UCY pedestrian files in the
  ``frame ped_id x y`` format (``biwi_hotel.txt``, ``biwi_eth.txt``, ...).
- ``ATSTAR_REALSCANS``: two real Hokuyo recordings (ROS 1 bags) from leg_tracker
  (``positive_1.bag``, ``demo_stationary_simple_environment.bag``).

A test that needs a folder skips, saying which variable to set, when it is absent.
"""

from __future__ import annotations

import os
from pathlib import Path

__all__ = ["MOVINGAI", "PEDESTRIANS", "REALSCANS", "REPO", "shared_folder"]

REPO = Path(__file__).resolve().parents[2]


def shared_folder(variable: str, *default: str) -> Path:
    """The folder named by the environment variable ``variable``, or ``../shared/<default...>`` beside the
    checkout when it is unset or empty."""
    return Path(os.environ.get(variable) or REPO.parent.joinpath("shared", *default))


MOVINGAI = shared_folder("ATSTAR_MOVINGAI", "benchdata", "movingai")
PEDESTRIANS = shared_folder("ATSTAR_PEDESTRIANS", "pedestrians")
REALSCANS = shared_folder("ATSTAR_REALSCANS", "realscans")
