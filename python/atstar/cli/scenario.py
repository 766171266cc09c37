"""``atstar scenario``: list the built-in scenes, print one as YAML to start from, check a file."""

from __future__ import annotations

import argparse
from typing import Any


def _list(args: argparse.Namespace) -> int:
    from ..sim import SCENARIOS

    for name, spec in SCENARIOS.items():
        person = spec["person"]
        speed = person.get("speed", (sum(v * v for v in person.get("velocity", (0, 0))) ** 0.5 or None))
        what = person["kind"] + (f" at {speed:g} m/s" if speed else "")
        print(f"{name:<16}{spec['duration']:>5g} s   person {what}, {len(spec.get('obstacles', []))} obstacles"
              + (", random obstacles" if spec.get("random_obstacles") else ""))
    return 0


def _show(args: argparse.Namespace) -> int:
    import yaml

    from ..sim import scenario

    spec = scenario(args.name)
    print(f"# atstar scenario '{args.name}': save as a .yaml file, edit, and run it with"
          f" atstar run --scenario FILE\n# the keys are in docs/scenarios.md")
    print(yaml.safe_dump(spec, sort_keys=False, default_flow_style=None).rstrip())
    return 0


def _check(args: argparse.Namespace) -> int:
    from ..sim import load_scenario

    spec = load_scenario(args.file)
    print(f"{args.file}: a possible scenario ('{spec['name']}', {spec.get('duration', 30.0):g} s)")
    return 0


def register(sub: Any) -> None:
    """Add ``scenario list | show NAME | check FILE``."""
    cmd = sub.add_parser("scenario", help="list the built-in scenes, print one as YAML, check a scenario file",
                         description="Scenario files: 'list' the built-in scenes, 'show NAME' prints one as YAML "
                         "(a file to start from), 'check FILE' validates a file as 'atstar run' would.")
    sub2 = cmd.add_subparsers(dest="action", metavar="ACTION", parser_class=type(cmd), required=True)
    p = sub2.add_parser("list", help="the built-in scenes")
    p.set_defaults(func=_list)
    p = sub2.add_parser("show", help="print a built-in scene as YAML")
    p.add_argument("name", help="a built-in scene (see 'atstar scenario list')")
    p.set_defaults(func=_show)
    p = sub2.add_parser("check", help="validate a scenario file")
    p.add_argument("file", help="a YAML or JSON scenario file")
    p.set_defaults(func=_check)
