"""``atstar ros2 follow`` and ``atstar ros2 sim``: the follower node and the simulator
node ([`atstar.ros.node`][atstar.ros.node], [`atstar.ros.simnode`][atstar.ros.simnode]). Arguments after
``--ros-args`` go to ROS (parameters, remapping, a params file)."""

from __future__ import annotations

import argparse
import json
from typing import Any

from .._extras import MissingExtra
from ._common import Parser, Progress, metrics_table, writable_dir

#: What to do when rclpy is missing (one line).
NEEDS_ROS2 = ("atstar ros2 needs ROS 2 Jazzy's rclpy and message packages: python -m pip install 'atstar[ros2]' "
              "(Linux x86_64, Python 3.10 to 3.14), or source a ROS 2 installation (source /opt/ros/jazzy/setup.bash)")


def require_rclpy() -> None:
    """Check that rclpy and the message packages import, or say in one line how to get them."""
    try:
        import diagnostic_msgs.msg  # noqa: F401
        import geometry_msgs.msg  # noqa: F401
        import nav_msgs.msg  # noqa: F401
        import rclpy  # noqa: F401
        import rosgraph_msgs.msg  # noqa: F401
        import sensor_msgs.msg  # noqa: F401
        import std_srvs.srv  # noqa: F401
        import visualization_msgs.msg  # noqa: F401
    except ImportError as exc:
        raise MissingExtra(f"{NEEDS_ROS2} ({exc})") from None


def _follow(args: argparse.Namespace) -> int:
    """The follower node until Ctrl-C."""
    require_rclpy()
    from ..ros.node import run

    return run(autostart=args.autostart, args=["atstar", "--ros-args", *args.ros_args] if args.ros_args else None)


def _sim(args: argparse.Namespace) -> int:
    """The simulator node: one scenario to its end, then the same outputs as atstar run."""
    from ..sim import SimConfig, Simulation
    from .simulate import _run_spec, write_run_outputs

    spec = _run_spec(args)
    if not args.rate > 0:
        raise ValueError(f"--rate: expected a real-time factor > 0, got {args.rate}")
    for option, value in (("--timeout", args.timeout), ("--wait", args.wait)):
        if not value > 0:
            raise ValueError(f"{option}: expected seconds > 0, got {value}")
    require_rclpy()
    from ..ros.simnode import run_sim

    writable_dir(args.out)
    cfg = SimConfig()
    sim = Simulation(spec, seed=args.seed, config=cfg)
    bar = Progress(sim.steps, f"{spec['name']} over ROS 2", quiet=args.json, unit="cycles")
    run = run_sim(sim, lockstep=args.lockstep, rate=args.rate, qos="reliable" if args.lockstep else args.qos,
                  follower_state=args.follower_state, stamped=args.stamped, timeout=args.timeout,
                  args=["atstar", "--ros-args", *args.ros_args] if args.ros_args else None,
                  progress=lambda done, total: bar.advance(done - bar.done), wait=args.wait)
    result = write_run_outputs(args.out, run, sim.config, quiet=args.json)
    result["lockstep"] = args.lockstep
    if args.json:
        print(json.dumps(result, indent=2))
    else:
        print(metrics_table([(run.scenario, run.planner, run.metrics)]))
        print(f"\nwrote the trajectory, headings, log and metrics to {args.out}/")
    return 0


def split_ros_args(argv: list[str]) -> tuple[list[str], list[str]]:
    """``argv`` before ``--ros-args`` and the ROS arguments after it (ROS's own syntax, not argparse's)."""
    if "--ros-args" not in argv:
        return argv, []
    i = argv.index("--ros-args")
    return argv[:i], argv[i + 1:]


def register(sub: Any) -> None:
    """Add ros2 follow and ros2 sim to the subcommands ``sub``."""
    ros2 = sub.add_parser("ros2", help="the follower and the simulator as ROS 2 nodes (needs atstar[ros2] or a "
                          "sourced ROS 2)", description="The follower and the simulator as ROS 2 nodes. Arguments "
                          "after --ros-args go to ROS: -p NAME:=VALUE, --params-file FILE.yaml, -r FROM:=TO.")
    cmds = ros2.add_subparsers(dest="ros2_command", metavar="COMMAND", parser_class=Parser)
    follow = cmds.add_parser("follow", help="the follower node atstar_follower (a lifecycle node)",
                             description="Run the follower node atstar_follower until Ctrl-C: configured and activated "
                             "at start unless --no-autostart (then: ros2 lifecycle set /atstar_follower configure). "
                             "Parameters: docs/ros2.md; python -m atstar.ros.params --yaml prints a params file.")
    follow.add_argument("--no-autostart", dest="autostart", action="store_false",
                        help="leave the node unconfigured (as Nav2's lifecycle manager without autostart)")
    follow.set_defaults(func=_follow, ros_args=[])

    simp = cmds.add_parser("sim", help="the simulator node atstar_sim: sensors out, cmd_vel in",
                           description="Simulate one scenario over ROS 2: publish /clock, scan, imu, odom, person and "
                           "person_bearing, move the robot by cmd_vel, and write what atstar run writes. --lockstep: a "
                           "cycle only when the command for the last scan has arrived (reliable QoS): deterministic, "
                           "the same as 'atstar run --as-messages'; run the follower with -p qos:=reliable -p "
                           "use_sim_time:=true.")
    simp.add_argument("--scenario", default=None, help="built-in scenario name or a scenario file")
    simp.add_argument("--pedestrians", default=None, metavar="FILE",
                      help="follow a real pedestrian of an ETH/UCY track file instead")
    simp.add_argument("--follow", type=int, default=None, metavar="ID", help="with --pedestrians: whom to follow")
    simp.add_argument("--seed", type=int, default=0, help="seed of sensor noise and person motion")
    simp.add_argument("--lockstep", action="store_true", help="advance only when the command has arrived")
    simp.add_argument("--rate", type=float, default=1.0, help="free-running: the real-time factor (default: 1)")
    simp.add_argument("--qos", choices=("reliable", "sensor_data"), default="sensor_data",
                      help="free-running: the sensors' QoS, the node's parameter qos (lockstep is always reliable)")
    simp.add_argument("--stamped", action="store_true",
                      help="the follower publishes TwistStamped (its enable_stamped_cmd_vel)")
    simp.add_argument("--follower-state", default="atstar_follower/state", metavar="TOPIC",
                      help="the follower's ~/state, for the logs (\"\" not to read it)")
    simp.add_argument("--timeout", type=float, default=10.0,
                      help="lockstep: seconds to wait for each answer (default: 10)")
    simp.add_argument("--wait", type=float, default=30.0,
                      help="seconds to wait for the follower to come up (default: 30)")
    simp.add_argument("--out", default="atstar-out", help="output folder (default: ./atstar-out)")
    simp.add_argument("--json", action="store_true", help="print the metrics as JSON")
    simp.set_defaults(func=_sim, ros_args=[])
    ros2.set_defaults(func=lambda args: ros2.error("say which: atstar ros2 follow or atstar ros2 sim"))
