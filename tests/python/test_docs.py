"""The documentation site: every page of docs/ is in mkdocs.yml's navigation, every
navigation entry is a page, and the CLI reference (docs/cli.md, made at build time by
docs/hooks/cli_reference.py from atstar.cli's parsers) has every command with the help
it prints. (mkdocs build --strict runs in tools/test.sh; the code blocks run in
test_readme.py.)"""

from __future__ import annotations

import argparse
import importlib.util
import re

import yaml
from conftest import REPO

DOCS = REPO / "docs"


def _nav_pages(entries) -> list[str]:
    pages = []
    for entry in entries:
        value = next(iter(entry.values())) if isinstance(entry, dict) else entry
        pages += _nav_pages(value) if isinstance(value, list) else [value]
    return pages


def test_every_page_is_in_the_navigation_and_every_entry_exists():
    nav = _nav_pages(yaml.safe_load((REPO / "mkdocs.yml").read_text())["nav"])
    pages = sorted(str(p.relative_to(DOCS)) for p in DOCS.rglob("*.md"))
    assert sorted(nav) == pages
    assert len(nav) == len(set(nav))


def test_the_readme_is_a_front_page():
    """At most 250 lines, with the install and test commands, and its links into the site resolve."""
    readme = (REPO / "README.md").read_text()
    assert len(readme.splitlines()) <= 250
    assert "python -m pip install . && atstar demo" in readme and "bash tools/test.sh" in readme
    for target in re.findall(r"\]\((docs/[^)#]+)", readme):
        assert (REPO / target).exists(), target


def _hook():
    spec = importlib.util.spec_from_file_location("cli_reference", DOCS / "hooks" / "cli_reference.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_the_cli_reference_is_every_parser_help():
    from atstar.cli import build_parser

    hook = _hook()
    page = (DOCS / "cli.md").read_text()
    assert page.count(hook.MARKER) == 1
    rendered = hook.on_page_markdown(page, None, None, None)
    assert hook.MARKER not in rendered
    parser = build_parser()
    subs = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
    assert {"demo", "run", "scenario", "compare", "sweep", "plan", "thin", "astar", "replay", "ros2"} <= set(subs.choices)
    for name, sub in subs.choices.items():
        assert f"\n## atstar {name}\n" in rendered, name
        assert f"usage: atstar {name}" in rendered, name
        for option in sub._option_string_actions:
            assert option in rendered, (name, option)
    for nested in ("atstar scenario show", "atstar scenario check", "atstar ros2 follow", "atstar ros2 sim"):
        assert f"\n## {nested}\n" in rendered and f"usage: {nested}" in rendered, nested
    assert rendered == hook.on_page_markdown(page, None, None, None)  # the same every build


SPHINX_ROLE = re.compile(r":(?:class|attr|func|meth|data|mod|exc|obj|py:\w+):`")


def test_no_sphinx_role_in_the_docstrings():
    """mkdocstrings does not resolve reStructuredText roles; a cross-reference is written
    [`name`][target] (mkdocs.yml: scoped and relative cross-references), which
    mkdocs build --strict checks."""
    found = [
        f"{path.relative_to(REPO)}:{n}: {line.strip()}"
        for path in sorted((REPO / "python").rglob("*.py*"))
        for n, line in enumerate(path.read_text().splitlines(), 1)
        if SPHINX_ROLE.search(line)
    ]
    assert found == []


def test_the_built_api_pages_show_no_raw_role(tmp_path):
    """The site as a browser shows it: no ':class:' or ':meth:' left in the API pages."""
    if importlib.util.find_spec("mkdocs") is None:
        import pytest

        pytest.skip("mkdocs is not installed (pip install -e '.[docs]')")
    import subprocess
    import sys

    site = tmp_path / "site"
    done = subprocess.run(
        [sys.executable, "-m", "mkdocs", "build", "--strict", "--quiet", "--site-dir", str(site)],
        cwd=REPO, capture_output=True, text=True, env={**__import__("os").environ, "NO_MKDOCS_2_WARNING": "1"},
    )
    assert done.returncode == 0, done.stderr[-2000:]
    pages = sorted((site / "api").rglob("*.html"))
    assert pages
    raw = re.compile(r":(?:class|attr|func|meth|data|mod|exc|obj):(?:</code>|<code>|`|\s)")
    found = [str(p.relative_to(site)) for p in pages if raw.search(p.read_text())]
    assert found == []
