"""The package's layers point one way (docs/contributing/layout.md):

    core  <-  follow  <-  sim  <-  ros  <-  cli

a module imports only from its own layer or a lower one, at the top of the file, in a function or for
type checking alike; the modules' imports form no cycle; ``import atstar`` (or any layer) loads no
module of a higher layer; and no module reaches into another module's objects' private state."""

from __future__ import annotations

import ast
import json
import subprocess
import sys
from collections.abc import Iterator
from pathlib import Path

from conftest import REPO

#: The sources (not the installed copy: the documentation page lies beside them).
PACKAGE = REPO / "python" / "atstar"

#: The layers, lowest first.
LAYERS = ("core", "follow", "sim", "ros", "cli")
#: Every top-level module and subpackage of atstar, and its layer: a new one gets a place here.
#: ``atstar`` itself (the public API: the planners and the follower) stands with ``follow``.
PLACES = {
    "atstar": "follow",
    "_core": "core", "_astar": "core", "_baselines": "core", "_convert": "core", "_extras": "core",
    "_files": "core", "_paths": "core", "_planning": "core", "_thinning": "core", "_yaml": "core",
    "data": "core", "frames": "core", "maps": "core", "mot": "core", "stats": "core",
    "follow": "follow",
    "sim": "sim", "sweep": "sim", "plot": "sim",
    "ros": "ros",
    "cli": "cli", "__main__": "cli",
}


def _modules() -> dict[str, Path]:
    """Every module of the package by its dotted name (a package by its ``__init__.py``)."""
    out = {}
    for path in sorted(PACKAGE.rglob("*.py")):
        parts = ("atstar", *path.relative_to(PACKAGE).with_suffix("").parts)
        if parts[-1] == "__init__":
            parts = parts[:-1]
        out[".".join(parts)] = path
    return out


MODULES = _modules()
KNOWN = set(MODULES) | {"atstar._core"}  # the compiled core has no source here


def layer(module: str) -> str:
    parts = module.split(".")
    return PLACES["atstar" if len(parts) == 1 else parts[1]]


def _type_checking_only(tree: ast.Module) -> set[ast.AST]:
    """The import statements under ``if TYPE_CHECKING:`` (for annotations only, never run)."""
    out: set[ast.AST] = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.If) and "TYPE_CHECKING" in ast.unparse(node.test):
            out.update(n for stmt in node.body for n in ast.walk(stmt) if isinstance(n, (ast.Import, ast.ImportFrom)))
    return out


def imports(module: str) -> Iterator[tuple[str, int, bool]]:
    """The atstar modules ``module`` imports: (module, line, at run time), every import statement of the
    file (module level, in functions, for type checking); ``from package import name`` is the submodule
    ``package.name`` when there is one, else the package."""
    path = MODULES[module]
    tree = ast.parse(path.read_text(encoding="utf-8"), str(path))
    typing_only = _type_checking_only(tree)
    package = module if path.name == "__init__.py" else module.rpartition(".")[0]
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            targets = [alias.name for alias in node.names]
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")[: len(package.split(".")) - node.level + 1]
                source = ".".join(base + ([node.module] if node.module else []))
            else:
                source = node.module or ""
            targets = [f"{source}.{a.name}" if f"{source}.{a.name}" in KNOWN else source for a in node.names]
        else:
            continue
        for target in targets:
            if target == "atstar" or target.startswith("atstar."):
                while target not in KNOWN:  # import atstar.sim.world as w: the module named
                    target = target.rpartition(".")[0]
                yield target, node.lineno, node not in typing_only


def test_no_layer_imports_a_higher_one():
    assert len(MODULES) > 50
    unplaced = sorted({m.split(".")[1] for m in MODULES if m != "atstar"} - set(PLACES))
    assert not unplaced, f"give these a layer in PLACES (and docs/contributing/layout.md): {unplaced}"
    rank = {name: i for i, name in enumerate(LAYERS)}
    wrong = []
    for module in MODULES:
        for target, line, _ in imports(module):
            if rank[layer(target)] > rank[layer(module)]:
                wrong.append(f"{MODULES[module].relative_to(PACKAGE.parent)}:{line}: {module} ({layer(module)}) "
                             f"imports {target} ({layer(target)})")
    assert not wrong, "a lower layer imports a higher one:\n" + "\n".join(wrong)


def _cycles(graph: dict[str, set[str]]) -> list[list[str]]:
    """The strongly connected components of more than one module (Tarjan), each sorted."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on: set[str] = set()
    out: list[list[str]] = []

    def visit(v: str) -> None:
        index[v] = low[v] = len(index)
        stack.append(v)
        on.add(v)
        for w in sorted(graph.get(v, ())):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            group = []
            while True:
                w = stack.pop()
                on.discard(w)
                group.append(w)
                if w == v:
                    break
            if len(group) > 1:
                out.append(sorted(group))

    for v in sorted(graph):
        if v not in index:
            visit(v)
    return out


def test_the_imports_form_no_cycle():
    """Run-time imports only (a function's imports too); ``if TYPE_CHECKING:`` imports never run."""
    assert _cycles({"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a"}}) == [["a", "b", "c"]]  # the finder finds
    assert _cycles({"a": {"b"}, "b": set()}) == []
    graph = {m: {t for t, _, runtime in imports(m) if runtime and t != m} for m in MODULES}
    assert _cycles(graph) == [], "modules that import each other (through others)"


LOADED = """
import importlib, json, sys
importlib.import_module(sys.argv[1])
print(json.dumps(sorted(m for m in sys.modules if m == "atstar" or m.startswith("atstar.")
                        or m.split(".")[0] in ("rclpy", "rosbags", "matplotlib", "dask"))))
"""


def test_importing_a_layer_loads_no_higher_one():
    """In a fresh interpreter each: ``import atstar`` loads neither atstar.ros nor rclpy; each layer's
    package loads nothing of a layer above it (nor matplotlib, dask, rosbags: they load where used)."""
    rank = {name: i for i, name in enumerate(LAYERS)}
    wrong = {}
    for package in ("atstar", "atstar.follow", "atstar.sim", "atstar.ros", "atstar.cli"):
        out = subprocess.run([sys.executable, "-c", LOADED, package], capture_output=True, text=True, check=True)
        loaded = json.loads(out.stdout)
        if package == "atstar":
            assert "atstar.follow" in loaded  # what is looked for is there to be found
        above = [m for m in loaded if not m.startswith("atstar") or rank[layer(m)] > rank[layer(package)]]
        if above:
            wrong[package] = above
    assert wrong == {}, "import <package> loads <modules of a higher layer>"


def _owned(tree: ast.Module) -> set[str]:
    """The private names a module defines: its functions, classes and their members, the attributes it
    assigns (``x._name = ...``) and the names in its ``__slots__``."""
    names: set[str] = set()
    for node in ast.walk(tree):
        if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef)):
            names.add(node.name)
        elif isinstance(node, ast.Attribute) and isinstance(node.ctx, ast.Store):
            names.add(node.attr)
        elif isinstance(node, ast.Name) and isinstance(node.ctx, ast.Store):
            names.add(node.id)
        elif isinstance(node, ast.Assign) and any(isinstance(t, ast.Name) and t.id == "__slots__" for t in node.targets):
            names.update(c.value for c in ast.walk(node.value) if isinstance(c, ast.Constant) and isinstance(c.value, str))
    return {n for n in names if n.startswith("_")}


def test_no_module_reaches_into_another_modules_objects():
    """``obj._name`` outside the module that defines ``_name`` (``self``, ``cls`` and modules aside: a
    module's private names are its package's to share) is a public accessor missing."""
    wrong = []
    for path in MODULES.values():
        tree = ast.parse(path.read_text(encoding="utf-8"))
        owned = _owned(tree)
        aliases = {a.asname or a.name.split(".")[0] for n in ast.walk(tree) if isinstance(n, (ast.Import, ast.ImportFrom))
                   for a in n.names}
        for node in ast.walk(tree):
            if not (isinstance(node, ast.Attribute) and node.attr.startswith("_") and not node.attr.startswith("__")):
                continue
            if isinstance(node.value, ast.Name) and node.value.id in {"self", "cls"} | aliases:
                continue
            if node.attr not in owned:
                wrong.append(f"{path.relative_to(PACKAGE.parent)}:{node.lineno}: {ast.unparse(node)}")
    assert not wrong, "private state of another module's objects:\n" + "\n".join(wrong)


def test_the_layout_page_places_every_module():
    """docs/contributing/layout.md's table names every top-level module and subpackage in its layer's rows."""
    page = (REPO / "docs" / "contributing" / "layout.md").read_text(encoding="utf-8")
    rows: dict[str, str] = {}
    current = ""
    for line in page.splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")] if line.startswith("|") else []
        if len(cells) == 3 and cells[0] not in ("layer", "---"):
            current = cells[0] or current
            rows[current] = rows.get(current, "") + " " + cells[1]
    assert set(rows) == set(LAYERS), "one group of rows per layer"
    missing = [f"{name} ({place})" for name, place in PLACES.items()
               if not any(f"`{name}{end}" in rows[place] for end in ("`", "/`"))]
    assert not missing, f"docs/contributing/layout.md: not in their layer's rows: {missing}"
