"""Every public function of every module of the package documents every parameter
(numpydoc), in the style of python-control's docstring test: a new parameter without
documentation fails CI."""
from __future__ import annotations

import importlib
import inspect
import pkgutil
import re

import pytest

import springgrasp

#: Every module of the package (walked, so a new module is guarded without being listed).
MODULES = sorted(m.name for m in pkgutil.walk_packages(springgrasp.__path__, "springgrasp.")
                 if not m.name.endswith("__main__") and not any(p.startswith("_") for p in m.name.split(".")))


def _public_functions():
    for modname in MODULES:
        mod = importlib.import_module(modname)
        for name in getattr(mod, "__all__", []):
            obj = getattr(mod, name)
            if inspect.isfunction(obj) and obj.__module__ == modname:
                yield pytest.param(obj, id=f"{modname}.{name}")


def _numpydoc_parameters(doc: str) -> set[str]:
    """Names declared in the numpydoc ``Parameters`` section (``name : type`` or
    ``name1, name2 : type`` lines at the section's indentation)."""
    lines = doc.splitlines()
    names: set[str] = set()
    for i, line in enumerate(lines[:-1]):
        if line.strip() == "Parameters" and set(lines[i + 1].strip()) == {"-"}:
            for item in lines[i + 2:]:
                if item and not item.startswith(" "):
                    if set(item.strip()) == {"-"}:
                        break
                    m = re.match(r"^([\w, ]+?)\s*(:|$)", item)
                    if m:
                        names.update(n.strip() for n in m.group(1).split(","))
            break
    return names


@pytest.mark.parametrize("func", list(_public_functions()))
def test_parameters_documented(func):
    doc = inspect.getdoc(func) or ""
    assert doc, f"{func.__qualname__} has no docstring"
    documented = _numpydoc_parameters(doc)
    missing = []
    for pname, p in inspect.signature(func).parameters.items():
        if p.kind in (p.VAR_POSITIONAL, p.VAR_KEYWORD) or pname.startswith("_"):
            continue
        if pname not in documented:
            missing.append(pname)
    assert not missing, f"{func.__module__}.{func.__qualname__}: undocumented parameters {missing}"
