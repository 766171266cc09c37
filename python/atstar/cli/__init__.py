"""The ``atstar`` command line: one module per command group, one shared wrapper.

    atstar demo [--out DIR] [--seed N] [--no-gif] [--json]   the README's main command
    atstar run --scenario NAME|FILE | --pedestrians FILE --follow ID  [--planner NAME] [--seed N] [--out DIR] [--gif] [--json]
    atstar scenario list | show NAME | check FILE
    atstar compare --scenario NAME|FILE [--planners atstar,astar,vfh] [--seeds N] [--json]
    atstar sweep [--family walking|static|lcorridor|crossing | --pedestrians FILE [--follow IDS]] [--scenarios N]
                 [--planners ...] [--grid NAME=V1,V2] [--workers N | --dask ADDR] [--resume]
    atstar plan MAP --start X,Y --goal X,Y [--cells] [--planner astar|atstar --prev-heading DEG]
                [--inflate M] [--thin] [--out plan.png] [--path-csv FILE] [--json]
    atstar thin MAP [--out skeleton.png]
    atstar astar [--out DIR] [--seed N] [--json]             grid A* on an embedded map
    atstar replay BAG --scan TOPIC --heading TOPIC [--target TOPIC] [--bearing TOPIC] [--odom TOPIC]
                  [--laser-pose X,Y,YAW] [--planner NAME] [--out DIR] [--no-gif] [--json]   a recorded ROS bag
    atstar ros2 follow [--no-autostart] [--ros-args ...]      the follower as a ROS 2 lifecycle node
    atstar ros2 sim --scenario NAME|FILE | --pedestrians FILE --follow ID [--lockstep] [--rate X] [--out DIR]
                    [--ros-args ...]                          the simulator as a ROS 2 node
    atstar --version

A command module exposes ``register(subparsers)``, which adds its commands
with ``set_defaults(func=handler)``; [`main()`][main] runs the handler through
[`run_command()`][atstar.cli._common.run_command], so that every command answers bad
input with one line on stderr and exit code 2, and Ctrl-C with one line and
exit code 130. ``atstar plan`` exits with 1 when there is no path (a result,
not an error: the picture is written), so that a script can tell.
"""

from __future__ import annotations

import sys
from collections.abc import Sequence

from .. import __version__
from . import astar, plan, replay, ros2, scenario, simulate, sweep
from ._common import EXIT_USAGE, Parser, Progress, join_negative_values, run_command

__all__ = ["Progress", "build_parser", "main"]

#: The command modules, in the order --help lists them.
COMMAND_MODULES = (simulate, scenario, sweep, plan, astar, replay, ros2)


def build_parser() -> Parser:
    parser = Parser(prog="atstar", description="AT*: heading-stable path re-planning for person-following robots.")
    parser.add_argument("--version", action="version", version=f"atstar {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=Parser)
    for module in COMMAND_MODULES:
        module.register(sub)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line ``argv`` (default: ``sys.argv[1:]``); returns the exit code."""
    parser = build_parser()
    ours, ros_args = ros2.split_ros_args(list(sys.argv[1:] if argv is None else argv))
    args = parser.parse_args(join_negative_values(ours))
    if ros_args:
        if not hasattr(args, "ros_args"):
            parser.error(f"--ros-args: only 'atstar ros2' commands take ROS arguments (got {args.command})")
        args.ros_args = ros_args
    if not getattr(args, "func", None):
        parser.print_help()
        return EXIT_USAGE
    return run_command(f"atstar {args.command}", args.func, args)


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
