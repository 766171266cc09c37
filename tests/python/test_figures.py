"""The figures of the README and docs/: each is drawn by tools/figures.py from the current code,
and the numbers each shows (its sidecar, docs/figures/NAME.json, written as it was drawn) are what
the same computation gives now — the runs made afresh, the pictures not drawn. A figure whose
sidecar is stale fails here: run ``python tools/figures.py`` and commit what it writes."""

from __future__ import annotations

import importlib.util
import json
import re
import sys

import pytest
from conftest import REPO

FIGURES_DIR = REPO / "docs" / "figures"
PAGES = [REPO / "README.md", *sorted((REPO / "docs").rglob("*.md"))]


def _load_script():
    spec = importlib.util.spec_from_file_location("atstar_figures_script", REPO / "tools" / "figures.py")
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module  # dataclasses look their module up
    spec.loader.exec_module(module)
    return module


FIG = _load_script()
WITH_NUMBERS = [name for name in FIG.FIGURES if name not in FIG.NUMBER_FREE]


def referenced_images() -> dict:
    """Every image a page shows (Markdown images and <img> tags), resolved against its page -> pages."""
    out: dict = {}
    for page in PAGES:
        text = page.read_text()
        targets = re.findall(r"!\[[^\]]*\]\(([^)\s]+)", text) + re.findall(r"<img[^>]*\ssrc=\"([^\"]+)\"", text)
        for target in targets:
            out.setdefault((page.parent / target).resolve(), []).append(str(page.relative_to(REPO)))
    return out


def test_every_image_the_docs_show_is_drawn_by_the_figure_script():
    images = referenced_images()
    assert images, "no image found: the pattern is wrong"
    for path, pages in images.items():
        assert path.parent == FIGURES_DIR, f"{path} (shown by {pages}) is not in docs/figures"
        assert path.name in FIG.FIGURES, f"{path.name} (shown by {pages}) is drawn by no figure of tools/figures.py"
        assert path.is_file(), f"{path} (shown by {pages}) does not exist"
        assert path.stat().st_size < 300_000, f"{path.name}: {path.stat().st_size} bytes"
        if path.name not in FIG.NUMBER_FREE:
            assert (FIGURES_DIR / FIG.sidecar(path.name)).is_file(), f"{path.name} has no sidecar"
    shown = sorted(p.name for p in images)
    # nothing drawn that no page shows, no picture or sidecar left over from an earlier script
    assert sorted(FIG.FIGURES) == shown
    assert sorted(p.name for p in FIGURES_DIR.iterdir() if p.suffix != ".json") == shown
    assert sorted(p.name for p in FIGURES_DIR.glob("*.json")) == sorted(FIG.sidecar(n) for n in WITH_NUMBERS)


@pytest.mark.parametrize("name", WITH_NUMBERS)
def test_the_numbers_a_figure_shows_are_a_fresh_runs(name):
    side = json.loads((FIGURES_DIR / FIG.sidecar(name)).read_text())
    assert side["figure"] == name
    fresh = FIG.numbers(name)
    if name == "scan_legs.png" and "real" not in fresh:
        assert fresh == {k: v for k, v in side["numbers"].items() if k != "real"}
        pytest.skip(f"the real scan's numbers need {FIG.REALSCANS / FIG.REAL_BAG} ($ATSTAR_REALSCANS)")
    assert fresh == side["numbers"]


def test_the_plan_figure_is_the_readmes_command():
    """plan_office.png is what the plan command that README.md and the map tutorial show draws."""
    command = 'atstar plan "$OFFICE" ' + " ".join(FIG.PLAN_ARGS) + " --out plan.png"
    for page in ("README.md", "docs/tutorials/own-map.md"):
        assert command in (REPO / page).read_text(), page


def test_the_script_writes_a_figure_its_sidecar_and_a_progress_line(tmp_path, capsys):
    assert FIG.main([str(tmp_path), "--only", "window_replan.png"]) == 0
    line = capsys.readouterr().out.splitlines()[0]
    assert line.startswith("[1/1] window_replan.png + window_replan.json: ")
    assert (tmp_path / "window_replan.png").stat().st_size > 10_000
    side = json.loads((tmp_path / "window_replan.json").read_text())
    assert side["numbers"] == json.loads((FIGURES_DIR / "window_replan.json").read_text())["numbers"]
    with pytest.raises(SystemExit):
        FIG.main([str(tmp_path), "--only", "nothing.png"])
