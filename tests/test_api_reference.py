"""The book's API reference (book/api.md) documents every public module of the library."""
from __future__ import annotations

import pkgutil
import re
from pathlib import Path

import springgrasp

API = Path(__file__).resolve().parent.parent / "book" / "api.md"


def test_every_public_module_is_in_the_api_reference() -> None:
    listed = set(re.findall(r"automodule:: (\S+)", API.read_text(encoding="utf-8")))
    modules = [m.name for m in pkgutil.walk_packages(springgrasp.__path__, "springgrasp.")
               if not any(part.startswith("_") for part in m.name.split("."))]
    assert [m for m in modules if m not in listed] == []
