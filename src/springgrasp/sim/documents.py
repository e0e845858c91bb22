"""Reading the stored simulation documents, and the campaigns' progress bar."""
from __future__ import annotations

import time
from typing import Callable

from .._stored import read_document

__all__ = ["read_document", "terminal_progress"]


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
