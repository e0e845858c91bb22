"""Stored JSON written so that a regeneration shows as a readable diff: one
object member or container element per line, lists of numbers or strings on
one line (a row of a table, a curve), so a changed value changes one line."""
from __future__ import annotations

import json
from os import PathLike
from pathlib import Path
from typing import Any

__all__ = ["dumps", "write"]


def _key(k: Any) -> str:
    if isinstance(k, bool):
        return "true" if k else "false"
    if k is None:
        return "null"
    return str(k)  # str, int and float keys as json.dumps converts them


def _enc(x: Any, level: int, indent: int, allow_nan: bool) -> str:
    pad, end = " " * (indent * (level + 1)), " " * (indent * level)
    if isinstance(x, dict):
        if not x:
            return "{}"
        items = (f"{pad}{json.dumps(_key(k))}: {_enc(v, level + 1, indent, allow_nan)}" for k, v in x.items())
        return "{\n" + ",\n".join(items) + "\n" + end + "}"
    if isinstance(x, (list, tuple)):
        if all(not isinstance(v, (dict, list, tuple)) for v in x):
            return json.dumps(list(x), allow_nan=allow_nan)
        return "[\n" + ",\n".join(pad + _enc(v, level + 1, indent, allow_nan) for v in x) + "\n" + end + "]"
    return json.dumps(x, allow_nan=allow_nan)


def dumps(doc: Any, *, indent: int = 1, allow_nan: bool = True) -> str:
    """``doc`` as reviewable JSON text (module docstring), ending in a newline.

    Parameters
    ----------
    doc : JSON-serialisable object
        Dicts, lists, tuples, str, numbers, bool, None.
    indent : int
        Spaces per level.
    allow_nan : bool
        As in :func:`json.dumps`.

    Returns
    -------
    str
        Text that :func:`json.loads` reads back to ``doc`` (tuples as lists).
    """
    return _enc(doc, 0, indent, allow_nan) + "\n"


def write(path: str | PathLike[str], doc: Any, **kw: Any) -> Path:
    """Write :func:`dumps` of ``doc`` to ``path`` (UTF-8).

    Parameters
    ----------
    path : path-like
        Output file.
    doc : JSON-serialisable object
        The document.
    **kw :
        Options of :func:`dumps`.

    Returns
    -------
    Path
    """
    path = Path(path)
    path.write_text(dumps(doc, **kw), encoding="utf-8")
    return path
