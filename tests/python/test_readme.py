"""Every code block of the README and of the documentation site (every page under
docs/, subfolders included) runs as written, each on its own, in an empty folder
with the installed package: the ```python blocks with this environment's Python,
the ```bash blocks with bash -e and this environment's `atstar` on PATH (the ROS 2
ones on a domain of their own, the ETH BIWI ones where the files are). A block that
cannot run here says why, on its first line (``# not run: <reason>``) or in an HTML
comment right above it (``<!-- not run: <reason> -->``, invisible on the page).
docs/ros2.md's parameter table is the one the declarations make, and its params
YAML holds parameters the node has, with values it takes. The example data the
README reads ships in atstar.data."""

from __future__ import annotations

import os
import re
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest
from conftest import REPO
from shared_data import PEDESTRIANS

README = REPO / "README.md"
ROS2_DOC = REPO / "docs" / "ros2.md"
SKIP = "# not run:"


def blocks(path: Path, language: str) -> list[tuple[str, str]]:
    """(where, code) of each ```LANGUAGE block of a Markdown file (indented ones, in lists, dedented); a
    block with ``<!-- not run: reason -->`` right above it comes back starting with ``# not run: reason``."""
    text = path.read_text(encoding="utf-8")
    found = []
    pattern = rf"^([ \t]*)```{language}\n(.*?)^\1```"
    for match in re.finditer(pattern, text, flags=re.MULTILINE | re.DOTALL):
        line = text.count("\n", 0, match.start()) + 1
        code = textwrap.dedent(match.group(2))
        above = text[:match.start()].rstrip()
        comment = above[above.rfind("<!--"):] if above.endswith("-->") else ""
        if comment[4:-3].strip().startswith("not run:"):
            code = f"{SKIP} {' '.join(comment[4:-3].strip()[len('not run:'):].split())}\n{code}"
        found.append((f"{path.relative_to(REPO)}:{line}", code))
    return found


#: The README and every page of the site: each one's python and bash blocks run.
PAGES = [README, *sorted((REPO / "docs").rglob("*.md"))]
BLOCKS = [b for page in PAGES for b in blocks(page, "python")]
SHELL_BLOCKS = [b for page in PAGES for b in blocks(page, "bash")]


def _pages_with(found: list[tuple[str, str]]) -> set[str]:
    return {where.rsplit(":", 1)[0] for where, _ in found}


def test_the_readme_and_the_site_have_their_blocks():
    """The blocks that ran from the README before the site existed still run, from the page they moved to."""
    assert len([w for w, _ in BLOCKS if w.startswith("README")]) >= 1  # the simulator example
    assert len([w for w, _ in SHELL_BLOCKS if w.startswith("README")]) >= 4  # a map, the simulator, a bag, ROS 2
    moved = {"docs/guide/astar.md", "docs/tutorials/own-map.md", "docs/guide/atstar.md", "docs/guide/follower.md",
             "docs/tutorials/simulator.md", "docs/tutorials/replay.md", "docs/contacts.md", "docs/ros2.md",
             "docs/contributing/planners.md"}
    assert moved <= _pages_with(BLOCKS), sorted(moved - _pages_with(BLOCKS))
    assert len([w for w, _ in BLOCKS if w.startswith("docs/guide/astar")]) >= 2  # Use, PreparedGrid
    assert len([w for w, _ in BLOCKS if w.startswith("docs/ros2")]) >= 2
    assert len([w for w, _ in SHELL_BLOCKS if w.startswith("docs/ros2")]) >= 3
    runs = [w for w, code in SHELL_BLOCKS if not code.lstrip().startswith(SKIP)]
    assert {"docs/getting-started.md", "docs/tutorials/own-map.md", "docs/tutorials/pedestrians.md",
            "docs/tutorials/replay.md"} <= _pages_with([(w, "") for w in runs])


def _env() -> dict[str, str]:
    env = dict(os.environ, MPLBACKEND="Agg")
    env.pop("PYTHONPATH", None)  # the installed package, not the source tree
    return env


def _skip_if_marked(where: str, code: str) -> None:
    first = code.lstrip().splitlines()[0] if code.strip() else ""
    if first.startswith(SKIP):
        reason = first[len(SKIP):].strip()
        assert reason, f"{where}: '{SKIP}' needs a reason"
        pytest.skip(f"{where}: {reason}")


@pytest.mark.parametrize(("where", "code"), BLOCKS, ids=[where for where, _ in BLOCKS])
def test_python_block_runs_in_an_empty_folder(tmp_path, where, code):
    _skip_if_marked(where, code)
    done = subprocess.run([sys.executable, "-c", code], cwd=tmp_path, env=_env(), capture_output=True, text=True,
                          timeout=300)
    assert done.returncode == 0, f"{where} failed:\n{done.stderr[-3000:]}"


@pytest.mark.parametrize(("where", "code"), SHELL_BLOCKS, ids=[where for where, _ in SHELL_BLOCKS])
def test_shell_block_runs_in_an_empty_folder(tmp_path, where, code):
    _skip_if_marked(where, code)
    env = _env()
    env["PATH"] = f"{Path(sys.executable).parent}{os.pathsep}{env.get('PATH', '')}"  # this environment's atstar
    if "atstar ros2" in code:
        from ros2_helpers import new_domain, require_ros2

        require_ros2()
        env["ROS_DOMAIN_ID"] = str(new_domain())
    if "rosbags" not in sys.modules and ("atstar replay" in code or "--bag" in code):
        pytest.importorskip("rosbags", reason="rosbags (the atstar[ros] extra, Python >= 3.10) is not installed")
    if "$ATSTAR_PEDESTRIANS" in code:
        if not (PEDESTRIANS / "biwi_hotel.txt").is_file() or not (PEDESTRIANS / "biwi_eth.txt").is_file():
            pytest.skip(f"{where}: the ETH BIWI files are not in {PEDESTRIANS} (set ATSTAR_PEDESTRIANS)")
        env["ATSTAR_PEDESTRIANS"] = str(PEDESTRIANS)
    done = subprocess.run(["bash", "-e", "-c", code], cwd=tmp_path, env=env, capture_output=True, text=True,
                          timeout=300)
    assert done.returncode == 0, f"{where} failed:\n{done.stdout[-2000:]}\n{done.stderr[-3000:]}"


def test_ros2_doc_parameter_table_is_the_declared_one():
    from atstar.ros import params

    text = ROS2_DOC.read_text(encoding="utf-8")
    assert params.table() in text, "docs/ros2.md: paste the output of python -m atstar.ros.params --table"
    shipped = (REPO / "python" / "atstar" / "ros" / "params.yaml").read_text()
    assert shipped == params.sample_yaml(), "python/atstar/ros/params.yaml: python -m atstar.ros.params --yaml"


def test_ros2_doc_params_yaml_holds_parameters_the_node_takes():
    import yaml

    from atstar.ros import params

    (where, text), = blocks(ROS2_DOC, "yaml")
    values = yaml.safe_load(text)["atstar_follower"]["ros__parameters"]
    declared = {p.name: p for p in params.parameters()}
    assert set(values) <= set(declared), f"{where}: {sorted(set(values) - set(declared))} are not parameters"
    for name, value in values.items():
        assert type(value) is type(declared[name].default), f"{where}: {name}: {value!r} is not a {declared[name].type_name}"
    params.follower_config({**{p.name: p.default for p in declared.values()}, **values})


def test_example_data_ships_and_is_what_the_generator_makes(tmp_path):
    import numpy as np

    from atstar import data, maps

    for name in data.FILES:
        assert os.path.isfile(data.path(name)), name
    with pytest.raises(ValueError, match="name: expected one of"):
        data.path("nosuch.map")
    office = maps.load_map(data.path("office.yaml"))
    assert office.shape == (220, 360) and office.origin == (-3.0, -2.0, 0.0)
    assert set(np.unique(office.occupancy)) == {-1, 0, 100}
    # the generator is seeded: run again into a scratch copy, the bytes are the same
    script = (REPO / "tools" / "make_example_data.py").read_text()
    scratch = tmp_path / "tools"
    scratch.mkdir()
    (scratch / "make_example_data.py").write_text(script)
    (tmp_path / "python" / "atstar" / "data").mkdir(parents=True)
    subprocess.run([sys.executable, str(scratch / "make_example_data.py")], check=True, capture_output=True)
    for name in data.FILES:
        made = (tmp_path / "python" / "atstar" / "data" / name).read_bytes()
        assert made == Path(data.path(name)).read_bytes(), name
    rows = maps.load_scenarios(data.path("rooms.map.scen"))
    free = maps.load_movingai(data.path("rooms.map"))
    import atstar

    for row in rows:  # the generator's own Dijkstra agrees with atstar's A*
        assert atstar.AStar().search(free, row.start, row.goal) is not None
        search = atstar.AStar()
        search.search(free, row.start, row.goal)
        assert search.cost == pytest.approx(row.optimal, abs=1e-6)
