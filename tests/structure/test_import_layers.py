"""The package's rooms and the one-way flow of its imports (issue 28): every import counted, at module level,
inside functions and under ``TYPE_CHECKING``, read from the sources with :mod:`ast` (nothing is imported).

The rooms, lowest first; a module may import from its own room and the rooms below it, never above, and no
module may import another's underscore names. A new room, or a module outside every room, fails here until it
is placed in :data:`LAYERS` (and in docs/architecture.md).
"""

from __future__ import annotations

import ast
import subprocess
import sys
from pathlib import Path

import pytest

import wheelflat

#: the rooms of the pipeline, lowest first (docs/architecture.md); rooms on one line may not import each other
LAYERS: list[tuple[str, ...]] = [
    ("errors", "_util"),
    ("params",),
    ("inputs",),
    ("track",),
    ("model",),
    ("solve",),
    ("outputs",),
    ("api",),
    ("study",),
    ("paper",),
    ("cli",),
    ("__main__", ""),  # the entry point and the package itself, whose names load on first use
]

PACKAGE = Path(wheelflat.__file__).parent


def modules(root: Path) -> dict[str, Path]:
    """Every module under the package folder ``root``, by its dotted name (a package by its folder's)."""
    out = {}
    for f in sorted(root.rglob("*.py")):
        parts = list(f.relative_to(root.parent).with_suffix("").parts)
        if parts[-1] == "__init__":
            parts = parts[:-1]
        out[".".join(parts)] = f
    return out


def imports(root: Path) -> tuple[dict[str, set[str]], list[str]]:
    """Each module's imports of the package's modules (``from pkg import module`` counts as the module), and
    the imports of another module's underscore names, as ``"importer -> module.name"``."""
    mods = modules(root)
    pkg = root.name
    edges: dict[str, set[str]] = {m: set() for m in mods}
    private = []

    def owner(name: str) -> str:
        while name not in mods and "." in name:
            name = name.rsplit(".", 1)[0]
        return name

    for m, f in mods.items():
        here = m.split(".") if f.name == "__init__.py" else m.split(".")[:-1]
        for node in ast.walk(ast.parse(f.read_text(encoding="utf-8"))):
            if isinstance(node, ast.Import):
                targets = [(owner(a.name), None) for a in node.names if a.name.split(".")[0] == pkg]
            elif isinstance(node, ast.ImportFrom):
                if node.level:
                    base = here[: len(here) - node.level + 1]
                    target = ".".join(base + ([node.module] if node.module else []))
                elif node.module and node.module.split(".")[0] == pkg:
                    target = node.module
                else:
                    continue
                targets = []
                for a in node.names:
                    sub = f"{target}.{a.name}"
                    if sub in mods:
                        targets.append((sub, None))
                    else:
                        targets.append((owner(target), a.name))
            else:
                continue
            for t, name in targets:
                if t != m:
                    edges[m].add(t)
                    if name and name.startswith("_") and not name.startswith("__"):
                        private.append(f"{m} -> {t}.{name}")
    return edges, private


def circles(edges: dict[str, set[str]]) -> list[list[str]]:
    """The strongly connected components of more than one module (Tarjan's algorithm, iterative)."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on: set[str] = set()
    found = []
    for start in edges:
        if start in index:
            continue
        work = [(start, iter(sorted(edges[start])))]
        index[start] = low[start] = len(index)
        stack.append(start)
        on.add(start)
        while work:
            v, children = work[-1]
            w = next(children, None)
            if w is not None:
                if w not in index:
                    index[w] = low[w] = len(index)
                    stack.append(w)
                    on.add(w)
                    work.append((w, iter(sorted(edges.get(w, ())))))
                elif w in on:
                    low[v] = min(low[v], index[w])
                continue
            work.pop()
            if work:
                low[work[-1][0]] = min(low[work[-1][0]], low[v])
            if low[v] == index[v]:
                comp = []
                while True:
                    x = stack.pop()
                    on.discard(x)
                    comp.append(x)
                    if x == v:
                        break
                if len(comp) > 1:
                    found.append(sorted(comp))
    return found


def room(module: str) -> str:
    """A module's room: the first name below the package (``""`` for the package itself)."""
    parts = module.split(".")
    return parts[1] if len(parts) > 1 else ""


def layer_of(module: str) -> int:
    for i, rooms in enumerate(LAYERS):
        if room(module) in rooms:
            return i
    raise AssertionError(f"{module}: its room {room(module)!r} is in no layer of LAYERS (docs/architecture.md)")


def upward(edges: dict[str, set[str]]) -> list[str]:
    """The imports that go up the layers, or across between two rooms of one layer."""
    bad = []
    for m, targets in edges.items():
        for t in targets:
            a, b = layer_of(m), layer_of(t)
            if b > a or (a == b and room(m) != room(t)):
                bad.append(f"{m} ({room(m) or 'package'}) -> {t} ({room(t) or 'package'})")
    return sorted(bad)


def test_the_package_has_no_import_circles_not_even_inside_functions():
    edges, _ = imports(PACKAGE)
    assert circles(edges) == []


def test_every_import_goes_down_the_rooms_of_the_pipeline():
    edges, _ = imports(PACKAGE)
    assert upward(edges) == []


def test_no_module_imports_another_modules_underscore_names():
    _, private = imports(PACKAGE)
    assert private == []


def test_every_module_lives_in_a_room_of_the_pipeline():
    for m in modules(PACKAGE):
        layer_of(m)


def _package(tmp_path: Path, files: dict[str, str]) -> Path:
    root = tmp_path / "wheelflat"
    for name, text in files.items():
        path = root / name
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(text)
    return root


def test_the_checks_see_a_circle_closed_inside_a_function_and_under_type_checking(tmp_path):
    # the same reader over a made-up package: a circle held open only by a function-local import, another
    # only by TYPE_CHECKING, an upward import and an underscore name are each found
    root = _package(tmp_path, {
        "__init__.py": "",
        "model/__init__.py": "",
        "model/a.py": "def f():\n    from .b import g\n",
        "model/b.py": "from typing import TYPE_CHECKING\nif TYPE_CHECKING:\n    from ..outputs.c import C\n",
        "outputs/__init__.py": "",
        "outputs/c.py": "from ..model import a\nfrom ..model.b import _hidden\n",
        "track/__init__.py": "",
        "track/d.py": "from ..model.a import f\n",
    })  # fmt: skip
    edges, private = imports(root)
    assert circles(edges) == [["wheelflat.model.a", "wheelflat.model.b", "wheelflat.outputs.c"]]
    assert "wheelflat.model.b (model) -> wheelflat.outputs.c (outputs)" in upward(edges)
    assert "wheelflat.track.d (track) -> wheelflat.model.a (model)" in upward(edges)
    assert private == ["wheelflat.outputs.c -> wheelflat.model.b._hidden"]


def test_a_module_outside_every_room_is_named(tmp_path):
    root = _package(tmp_path, {"__init__.py": "", "helpers.py": ""})
    with pytest.raises(AssertionError, match="helpers: its room 'helpers' is in no layer"):
        for m in modules(root):
            layer_of(m)


def test_every_module_has_its_row_in_the_tests_map():
    # tests/README.md maps each module to its tests: a module added without its row fails here
    rows = set()
    text = (Path(__file__).parents[1] / "README.md").read_text(encoding="utf-8")
    for line in text.splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if len(cells) == 3:
            for name in cells[1].split(","):
                rows.add((cells[0].strip("`"), name.strip().strip("`")))
    missing = []
    for m, f in modules(PACKAGE).items():
        parts = m.split(".")[1:]
        if not parts or (f.name == "__init__.py" and parts != ["params", "presets"]):
            continue  # the package and its rooms' folders, which only say what they hold
        listed = (
            any(name == parts[0] for _, name in rows) if len(parts) == 1 else (parts[0], ".".join(parts[1:])) in rows
        )
        if not listed:
            missing.append(m)
    assert missing == []


def test_the_command_line_loads_without_numpy_numba_or_scipy():
    # the command line parses, answers --help and Ctrl-C before the numerical libraries load (0.1-0.3 s each
    # here): a room's module imported by the parameters (params/geometry.py) loading numpy once put them back
    code = "import sys, wheelflat.cli, wheelflat; print(sorted({'numpy', 'numba', 'scipy'} & set(sys.modules)))"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip() == "[]"
