"""The package's import graph, read from the source with `ast` (every import statement,
function-level ones included, and `import_module("flapfoil....")`): no circle, and every
arrow points down the layers of docs/architecture.md (or stays within one layer)."""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

SRC = Path(__file__).parents[1] / "src"

#: lowest first; a module belongs to the longest prefix listed (names below `flapfoil.`)
LAYERS = {
    "core": ["errors", "files", "parallel", "case", "kinematics", "kinematics_kernel", "sections", "sections_io",
             "history", "metrics", "run_dataset", "plots", "case_table",
             "extensions", "cfd.table", "design.tables", "models.tables", "rig.table", "vehicle.tables",
             "waves.table"],   # the case-table registry and its schema-only tables
    "physics": ["forces", "unsteady", "span"],
    "polars": ["polars", "thin_airfoil", "stall_constants"],
    "solvers": ["panel", "cfd"],
    "models": ["models", "runner"],
    "tools": ["validation", "api", "sweep", "design", "vehicle", "waves", "explore", "optimize", "rig",
              "cfd.reference"],   # the CFD reference set: points from a sweep spec, stored runs
    "interfaces": ["cli", "__main__", "explore.app"],
}


def modules(root: Path = SRC / "flapfoil") -> dict[str, tuple[Path, bool]]:
    """Dotted name -> (file, is a package) of every module under `root`."""
    out = {}
    for path in sorted(root.rglob("*.py")):
        parts = list(path.relative_to(root.parent).with_suffix("").parts)
        package = parts[-1] == "__init__"
        out[".".join(parts[:-1] if package else parts)] = (path, package)
    return out


def import_graph(mods: dict[str, tuple[Path, bool]]) -> dict[str, set[str]]:
    """Module -> the package's modules it imports. An import of one of its own parent packages
    is no arrow (Python imports the parents first, and a package's __init__ imports its children)."""
    graph = {}
    for name, (path, package) in mods.items():
        here = name if package else name.rpartition(".")[0]
        targets = set()
        for node in ast.walk(ast.parse(path.read_text(), str(path))):
            if isinstance(node, ast.ImportFrom):
                base = node.module or ""
                if node.level:
                    up = here.split(".")[: len(here.split(".")) - node.level + 1]
                    base = ".".join(up + ([node.module] if node.module else []))
                names = [f"{base}.{a.name}" for a in node.names]
                targets |= {n for n in names if n in mods} or {base}
            elif isinstance(node, ast.Import):
                targets |= {a.name for a in node.names}
            elif (isinstance(node, ast.Call) and getattr(node.func, "id", getattr(node.func, "attr", "")) == "import_module"
                  and node.args and isinstance(node.args[0], ast.Constant) and isinstance(node.args[0].value, str)):
                targets.add(node.args[0].value)
        graph[name] = {t for t in targets if t in mods and t != name and not name.startswith(t + ".")}
    return graph


def cycles(graph: dict[str, set[str]]) -> list[list[str]]:
    """The strongly connected components of more than one module (Tarjan), each as one circle."""
    index, low, stack, on, out = {}, {}, [], set(), []

    def visit(v):
        index[v] = low[v] = len(index)
        stack.append(v)
        on.add(v)
        for w in sorted(graph[v]):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            component = []
            while not component or component[-1] != v:
                component.append(stack.pop())
                on.discard(component[-1])
            if len(component) > 1:
                out.append(circle(graph, set(component)))

    for v in sorted(graph):
        if v not in index:
            visit(v)
    return out


def circle(graph, component: set[str]) -> list[str]:
    """One closed path through a strongly connected component, from its first module back to it."""
    start = min(component)
    paths, seen = {start: [start]}, {start}
    while True:
        for v, path in list(paths.items()):
            for w in sorted(graph[v] & component):
                if w == start:
                    return path + [start]
                if w not in seen:
                    seen.add(w)
                    paths[w] = path + [w]


def layer_of(name: str) -> int:
    short = name.removeprefix("flapfoil.")
    best = max(((len(p), rank) for rank, prefixes in enumerate(LAYERS.values()) for p in prefixes
                if short == p or short.startswith(p + ".")), default=None)
    if best is None:
        raise AssertionError(f"{name} is in no layer of LAYERS (tests/test_layers.py): add it where it belongs")
    return best[1]


def upward(graph: dict[str, set[str]]) -> list[str]:
    names = list(LAYERS)
    return [f"{a} ({names[layer_of(a)]}) -> {b} ({names[layer_of(b)]})" for a in sorted(graph) for b in sorted(graph[a])
            if a != "flapfoil" and layer_of(b) > layer_of(a)]


GRAPH = import_graph(modules())


def test_the_import_graph_has_no_circle():
    found = cycles(GRAPH)
    assert not found, "import circles:\n" + "\n".join(" -> ".join(c) for c in found)


def test_every_import_points_down_the_layers():
    found = upward(GRAPH)
    assert not found, "imports up the layers:\n" + "\n".join(found)


def test_the_checks_see_function_level_imports_relative_imports_and_circles(tmp_path):
    pkg = tmp_path / "flapfoil"
    (pkg / "models").mkdir(parents=True)
    (pkg / "__init__.py").write_text("")
    (pkg / "models" / "__init__.py").write_text("from .a import x\n")
    (pkg / "models" / "a.py").write_text("def f():\n    from ..case import y\n")
    (pkg / "case.py").write_text("from importlib import import_module\ndef g():\n"
                                 "    return import_module('flapfoil.models.a')\n")
    graph = import_graph(modules(pkg))
    assert graph == {"flapfoil": set(), "flapfoil.models": {"flapfoil.models.a"},
                     "flapfoil.models.a": {"flapfoil.case"}, "flapfoil.case": {"flapfoil.models.a"}}
    assert cycles(graph) == [["flapfoil.case", "flapfoil.models.a", "flapfoil.case"]]
    assert upward(graph) == ["flapfoil.case (core) -> flapfoil.models.a (models)"]
    with pytest.raises(AssertionError, match="in no layer"):
        layer_of("flapfoil.nowhere")
