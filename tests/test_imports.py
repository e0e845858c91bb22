"""Layout: every module of the package imports on its own in a fresh interpreter,
the modules form no import cycle, and no module imports a wing above its own.

The wings, from the ground up: the model (every module at the root, ``stability``
and ``replication``); the simulation (``sim``) and the command line (``cli``), which
use the model; the figures (``plotting``), which draw the model and the simulation;
the explorers (``widgets``) and the book's tables and quoted numbers (``book``),
which use all of these.  Run ``python tests/test_imports.py`` to print the graph
between the wings.
"""
from __future__ import annotations

import ast
import pkgutil
import subprocess
import sys
from pathlib import Path

import pytest

import springgrasp

SRC = Path(springgrasp.__file__).parent


def _modules() -> list[str]:
    return sorted(m.name for m in pkgutil.walk_packages(springgrasp.__path__, "springgrasp.")
                  if not m.name.endswith("__main__"))


def _module_path(name: str) -> Path:
    rel = Path(*name.split(".")[1:])
    pkg = SRC / rel / "__init__.py"
    return pkg if pkg.exists() else (SRC / rel).with_suffix(".py")


def _imports(name: str) -> set[str]:
    """Modules of the package that ``name`` imports (at module level or inside a function)."""
    path = _module_path(name)
    package = name if path.name == "__init__.py" else name.rsplit(".", 1)[0]
    found: set[str] = set()
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")
                base = base[: len(base) - node.level + 1]
                mod = ".".join(base + ([node.module] if node.module else []))
            else:
                mod = node.module or ""
            if mod.startswith("springgrasp"):
                found.add(mod)
                for alias in node.names:  # "from . import x" imports the submodule x
                    if f"{mod}.{alias.name}" in ALL:
                        found.add(f"{mod}.{alias.name}")
        elif isinstance(node, ast.Import):
            found.update(a.name for a in node.names if a.name.startswith("springgrasp"))
    return {m for m in found if m in ALL and m != name}


ALL = set(_modules())


def test_no_import_cycle():
    graph = {m: _imports(m) for m in ALL}
    # a package's __init__ may import its own submodules; a submodule importing its
    # package's __init__ would close a cycle and is caught below
    state: dict[str, int] = {}
    stack: list[str] = []

    def visit(m: str) -> None:
        state[m] = 1
        stack.append(m)
        for n in sorted(graph[m]):
            if state.get(n) == 1:
                pytest.fail("import cycle: " + " -> ".join(stack[stack.index(n):] + [n]))
            if n not in state:
                visit(n)
        stack.pop()
        state[m] = 2

    for m in sorted(graph):
        if m not in state:
            visit(m)


#: The floor of each wing; a module imports only from its own wing or from lower floors.
FLOORS = {"model": 0, "sim": 1, "cli": 1, "plotting": 2, "widgets": 3, "book": 3}


def wing(name: str) -> str:
    """The wing of module ``name``: its subpackage of the root if that is a wing, else the model."""
    parts = name.split(".")
    return parts[1] if len(parts) > 1 and parts[1] in FLOORS else "model"


def wing_graph() -> dict[str, set[str]]:
    """Which wings each wing imports (its own left out)."""
    graph: dict[str, set[str]] = {w: set() for w in FLOORS}
    for m in ALL:
        graph[wing(m)].update(wing(n) for n in _imports(m) if wing(n) != wing(m))
    return graph


def test_no_import_from_a_wing_above():
    upward = sorted(f"{m} -> {n}" for m in ALL for n in _imports(m)
                    if wing(n) != wing(m) and FLOORS[wing(n)] >= FLOORS[wing(m)])
    assert not upward, "imports of a wing on the same floor or above:\n" + "\n".join(upward)


def test_the_model_draws_nothing():
    """Neither the model nor the simulation imports matplotlib at module level (a figure is
    the plotting wing's)."""
    drawing = []
    for m in ALL:
        if FLOORS[wing(m)] > 1:
            continue
        tree = ast.parse(_module_path(m).read_text(encoding="utf-8"))
        for node in ast.walk(tree):
            names = ([a.name for a in node.names] if isinstance(node, ast.Import)
                     else [node.module or ""] if isinstance(node, ast.ImportFrom) else [])
            if any(n.split(".")[0] == "matplotlib" for n in names):
                drawing.append(f"{m}:{node.lineno}")
    assert not drawing, drawing


@pytest.mark.parametrize("name", ["springgrasp.cli", "springgrasp.cli._common", "springgrasp.cli.ranges",
                                  "springgrasp.cli.design", "springgrasp.replication.paper",
                                  "springgrasp.replication.conventions", "springgrasp.replication.fits",
                                  "springgrasp.replication.report"])
def test_imports_in_fresh_interpreter(name):
    proc = subprocess.run([sys.executable, "-c", f"import {name}"], capture_output=True, text=True)
    assert proc.returncode == 0, proc.stderr


if __name__ == "__main__":
    for w, deps in sorted(wing_graph().items(), key=lambda kv: (FLOORS[kv[0]], kv[0])):
        print(f"floor {FLOORS[w]}  {w:9s} -> {', '.join(sorted(deps, key=FLOORS.get)) or '-'}")
