"""MkDocs hook: the CLI reference, made from atstar's own argparse parsers at build time.

docs/cli.md holds the marker line ``<!-- cli-reference -->``; this hook replaces it
with one section per command (``atstar run``, ``atstar scenario show``, ...), each
the ``--help`` text that ``atstar.cli.build_parser`` prints, so that the reference
is never written twice. tests/python/test_docs.py checks that every command appears.
"""

from __future__ import annotations

import argparse
import os
from collections.abc import Iterator

MARKER = "<!-- cli-reference -->"
WIDTH = "100"  # argparse wraps help text to $COLUMNS


def commands(parser: argparse.ArgumentParser, name: str = "atstar") -> Iterator[tuple[str, str, argparse.ArgumentParser]]:
    """(full command, one-line help, parser) of ``parser`` and of every sub-command below it, depth first."""
    yield name, parser.description or "", parser
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            helps = {choice.dest: choice.help or "" for choice in action._choices_actions}
            for sub_name, sub in action.choices.items():
                for full, help_text, p in commands(sub, f"{name} {sub_name}"):
                    yield full, (helps.get(sub_name, "") if p is sub else help_text), p


def reference() -> str:
    """The Markdown of the whole reference: a table of the commands, then each command's --help."""
    from atstar.cli import build_parser

    old = os.environ.get("COLUMNS")
    os.environ["COLUMNS"] = WIDTH
    try:
        found = list(commands(build_parser()))
        rows = ["| command | what it does |", "|---|---|"]
        rows += [f"| [`{full}`](#{_slug(full)}) | {help_text} |" for full, help_text, _ in found[1:]]
        sections = [f"## {full}\n\n```text\n{p.format_help().rstrip()}\n```\n" for full, _, p in found]
    finally:
        if old is None:
            del os.environ["COLUMNS"]
        else:
            os.environ["COLUMNS"] = old
    return "\n".join(rows) + "\n\n" + "\n".join(sections)


def _slug(title: str) -> str:
    return title.lower().replace(" ", "-")


def on_page_markdown(markdown: str, page, config, files) -> str:
    if MARKER in markdown:
        return markdown.replace(MARKER, reference())
    return markdown
