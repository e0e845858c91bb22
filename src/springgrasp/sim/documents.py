"""Reading the stored simulation documents, and the campaigns' progress bar."""
from __future__ import annotations

import json
import time
from os import PathLike
from pathlib import Path
from typing import Any, Callable

from .._stored import is_stored, missing_file
from ..errors import InvalidParameterError

__all__ = ["read_document", "terminal_progress"]


def read_document(path: str | PathLike[str], keys: tuple[str, ...], what: str) -> dict[str, Any]:
    """Read a JSON document that must be an object with ``keys``.

    Parameters
    ----------
    path : path-like
        The file.
    keys : tuple of str
        Keys the document must have.
    what : str
        What it is, for the error message.

    Returns
    -------
    dict

    Raises
    ------
    InvalidParameterError
        (``path``) if the file cannot be read, is not JSON or lacks a key.
    FileNotFoundError
        If ``path`` is a file stored with the package and is missing (the
        message names the command that regenerates it).
    """
    path = Path(path)
    try:
        with open(path, encoding="utf-8") as fh:
            doc = json.load(fh)
    except FileNotFoundError as exc:
        if is_stored(path):
            raise missing_file(path) from None
        raise InvalidParameterError("path", f"cannot read {str(path)!r}: {exc.strerror}") from None
    except OSError as exc:
        raise InvalidParameterError("path", f"cannot read {str(path)!r}: {exc.strerror}") from None
    except json.JSONDecodeError as exc:
        raise InvalidParameterError("path", f"{str(path)!r} is not valid JSON: {exc.msg}") from None
    if not isinstance(doc, dict) or any(k not in doc for k in keys):
        raise InvalidParameterError("path", f"{str(path)!r} is not {what}")
    return doc


def terminal_progress(stream=None) -> Callable[[int, int, str], None]:
    """A ``progress(done, total, label)`` callback that draws a bar on
    ``stream`` (default ``sys.stderr``) when it is a terminal, and does
    nothing otherwise.

    Parameters
    ----------
    stream : file-like, optional
        Where to draw.

    Returns
    -------
    callable
    """
    import sys

    out = sys.stderr if stream is None else stream
    tty = hasattr(out, "isatty") and out.isatty()
    t0 = time.perf_counter()

    def progress(done: int, total: int, label: str) -> None:
        if not tty:
            return
        frac = done / total if total else 1.0
        n = int(30 * frac)
        el = time.perf_counter() - t0
        eta = el / frac - el if frac > 0 else 0.0
        out.write(f"\r[{'#' * n}{'.' * (30 - n)}] {done}/{total} {label:<28s} {el:6.0f} s, ETA {eta:5.0f} s")
        out.flush()
        if done >= total:
            out.write("\n")

    return progress
