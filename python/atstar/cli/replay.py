"""``atstar replay``: the follower on a recorded bag (ROS 1 ``.bag``, ROS 2
sqlite3 or mcap); the work is [`atstar.ros.bag.replay()`][atstar.ros.replay.replay]."""

from __future__ import annotations

import argparse
import json
import math
from typing import Any

from ..ros.bag import STALE_S
from ._common import Progress


def laser_pose(text: str | None) -> tuple[float, float, float]:
    """``--laser-pose X,Y,YAW`` (metres, metres, radians)."""
    if text is None:
        return (0.0, 0.0, 0.0)
    parts = text.replace(" ", "").split(",")
    try:
        if len(parts) != 3:
            raise ValueError
        x, y, yaw = (float(p) for p in parts)
    except ValueError:
        raise ValueError(f"--laser-pose: expected three numbers X,Y,YAW (m, m, rad), got {text!r}") from None
    if not all(math.isfinite(v) for v in (x, y, yaw)):
        raise ValueError(f"--laser-pose: expected finite numbers, got {text!r}")
    return (x, y, yaw)


def _replay(args: argparse.Namespace) -> int:
    """Run the follower on a recorded bag and write what it commanded."""
    from ..ros.bag import CommandBag, replay

    pose = laser_pose(args.laser_pose)
    bars: dict[str, Progress] = {}

    def progress(what: str, done: int, total: int) -> None:
        bar = bars.get(what)
        if bar is None:
            bar = bars[what] = Progress(total, what, quiet=args.json, unit="scans" if what == "replaying" else "frames")
        if done > bar.done:
            bar.advance(done - bar.done)

    summary = replay(args.bag, scan=args.scan, heading=args.heading, target=args.target, bearing=args.bearing,
                     odom=args.odom, people=args.people, laser_pose=pose, planner=args.planner, out=args.out, gif=args.gif,
                     progress=progress)
    if args.json:
        print(json.dumps(summary, indent=2))
        return 0
    threshold = 30.0 if summary.get("heading_threshold_deg") is None else summary["heading_threshold_deg"]
    states = ", ".join(f"{k} {v}" for k, v in summary["states"].items())
    print(f"{summary['scans']} scans over {summary['seconds']:.1f} s ({states}); "
          f"max |Δγ| {_deg(summary['max_heading_change_deg'])}, mean {_deg(summary['mean_heading_change_deg'])}, "
          f"{summary['heading_changes_over_threshold'] or 0} above {threshold:g}°")
    bag_name = summary["outputs"]["bag"]
    topics = ", ".join(topic for topic, _ in CommandBag.TOPICS)
    print(f"wrote commands.csv, metrics.json, headings.png{', windows.gif' if args.gif else ''} and "
          f"{bag_name} ({topics}) to {args.out}/")
    return 0


def _deg(v: float | None) -> str:
    return "-" if v is None else f"{v:.1f}°"


def register(sub: Any) -> None:
    """Add replay to the subcommands ``sub``."""
    from ..follow import PLANNERS

    p = sub.add_parser(
        "replay",
        help="run the follower on a recorded ROS bag (needs atstar[ros])",
        description="Run the follower on a ROS 1 .bag or a ROS 2 bag (sqlite3 or mcap; a folder or its file), read "
        "with rosbags (python -m pip install 'atstar[ros]'). The messages go to the follower node's own rules in "
        "the order of their header stamps (std_msgs/Float64, which has none, by its receive time), each taken "
        "at its stamp: the odometry interpolated to each scan's stamp, a target carried from its stamp to the "
        f"scan's and used once, if at most {STALE_S:g} s old there; a heading that old stops the robot. Without "
        "--odom no motion is assumed between scans. Writes commands.csv, metrics.json, headings.png, windows.gif and a "
        "bag with /cmd_vel and /atstar/path (commands.bag for ROS 1 input, the ROS 2 sqlite3 folder commands/ for "
        "ROS 2 input) to --out. 'atstar run --bag DIR' makes a bag to try it on.",
    )
    p.add_argument("bag", help="ROS 1 .bag file, or ROS 2 bag folder (or its .db3 / .mcap file)")
    p.add_argument("--scan", required=True, metavar="TOPIC", help="sensor_msgs/LaserScan")
    p.add_argument("--heading", required=True, metavar="TOPIC",
                   help="sensor_msgs/Imu or nav_msgs/Odometry (yaw of the orientation) or std_msgs/Float64 (radians)")
    p.add_argument("--target", metavar="TOPIC",
                   help="geometry_msgs/PointStamped or PoseStamped: the person in the robot's base frame (optional)")
    p.add_argument("--bearing", metavar="TOPIC", help="std_msgs/Float64: a camera bearing to the person (radians)")
    p.add_argument("--odom", metavar="TOPIC", help="nav_msgs/Odometry: the robot's motion between scans")
    p.add_argument("--people", metavar="TOPIC",
                   help="geometry_msgs/PoseArray: everyone else a detector saw, base frame (optional; the tracker "
                        "tracks everyone)")
    p.add_argument("--laser-pose", metavar="X,Y,YAW", help="the laser in the base frame (m, m, rad; default 0,0,0)")
    p.add_argument("--planner", choices=PLANNERS, default="atstar")
    p.add_argument("--out", default="atstar-replay", metavar="DIR", help="output folder (default: ./atstar-replay)")
    p.add_argument("--no-gif", dest="gif", action="store_false", help="skip the GIF of the windows")
    p.add_argument("--json", action="store_true", help="print the summary as JSON")
    p.set_defaults(func=_replay)
