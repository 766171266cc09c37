"""Bags: the follower replayed on a recorded bag (what ``atstar replay`` does,
callable from Python: [`replay()`][atstar.ros.replay.replay]), and a simulator run written as a
bag ([`write_run_bag()`][atstar.ros.bagfile.write_run_bag], ``atstar run --bag``). Read and written with the
pure-Python ``rosbags`` package (the ``atstar[ros]`` extra): ROS 1 ``.bag``,
ROS 2 sqlite3 and mcap. The one import for all of it, made of three modules:

- [`atstar.ros.bagfile`][atstar.ros.bagfile]: bags read (by topic role, in stamp order) and written.
- [`atstar.ros.replay`][atstar.ros.replay]: the replay, which gives the bag's messages to the node's
  own [`FollowerInputs`][atstar.ros.inputs.FollowerInputs] in the order of their header stamps,
  each at its stamp: it does what the node does, and a recording's jittered receive times change nothing.
- [`atstar.ros.replay_figures`][atstar.ros.replay_figures]: a replay's pictures.
"""

from __future__ import annotations

from .._extras import MissingExtra
from .bagfile import REORDER_S, TOPIC_TYPES, BagError, BagReader, CommandBag, require_rosbags, to_rosbags, write_run_bag
from .replay import STALE_S, replay, replay_cycles, replay_steps

__all__ = ["REORDER_S", "STALE_S", "TOPIC_TYPES", "BagError", "BagReader", "CommandBag", "MissingExtra", "replay",
           "replay_cycles", "replay_steps", "require_rosbags", "to_rosbags", "write_run_bag"]
