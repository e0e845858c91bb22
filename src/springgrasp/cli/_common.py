"""Shared pieces of the command line: the number parsers, the common
arguments, the sign checks and the one-line error (exit status 2).

Units: lengths (``--r-obj``) in the unit L of the geometry, ``--ta`` in [N m].
"""
from __future__ import annotations

import argparse
import math
import sys
from typing import Any

from ..errors import InvalidParameterError

__all__ = ["add_common_arguments", "check_common", "error", "number", "count", "fmt", "finite_or_none", "flag_of"]

#: Command-line flag of each library parameter name (for error messages).
FLAGS = {"Ta": "--ta", "mu": "--mu", "r_obj": "--r-obj", "n_k": "--n-k", "mu_range": "--mu-range",
         "r_obj_range": "--r-obj-range", "samples": "--samples"}


class Parser(argparse.ArgumentParser):
    """ArgumentParser whose errors are one line on stderr and exit status 2."""

    def error(self, message: str) -> None:  # type: ignore[override]
        raise SystemExit(error(message))


def error(message: str) -> int:
    """Write the one-line error ``springgrasp: error: <message>`` to stderr; return exit status 2."""
    sys.stderr.write(f"springgrasp: error: {message}\n")
    return 2


def flag_of(exc: InvalidParameterError) -> str:
    """The message of ``exc`` with the library parameter name replaced by its command-line flag."""
    flag = FLAGS.get(exc.parameter)
    return f"{flag}: {exc.condition}" if flag else str(exc)


def finite_or_none(x: Any) -> float | None:
    """``float(x)`` if it is a finite number, else None (JSON ``null``)."""
    try:
        x = float(x)
    except (TypeError, ValueError):
        return None
    return x if math.isfinite(x) else None


def _typed(name: str, convert, what: str, finite: bool):
    def parse(text: str):
        try:
            value = convert(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{name} must be {what}, got {text!r}") from None
        if finite and not math.isfinite(value):
            raise argparse.ArgumentTypeError(f"{name} must be finite, got {text!r}")
        return value

    parse.__name__ = name
    return parse


def number(name: str):
    """An argparse ``type`` accepting a finite float; errors name ``name``."""
    return _typed(name, float, "a number", finite=True)


def count(name: str):
    """An argparse ``type`` accepting an integer; errors name ``name``."""
    return _typed(name, int, "an integer", finite=False)


def add_common_arguments(p: argparse.ArgumentParser) -> None:
    """``--ta``, ``--mu``, ``--r-obj``, ``--geometry``, ``--json`` (shared by the subcommands)."""
    p.add_argument("--ta", type=number("--ta"), default=1.0, help="motor torque Ta [N m] (default 1)")
    p.add_argument("--mu", type=number("--mu"), default=0.5, help="static friction coefficient (default 0.5)")
    p.add_argument("--r-obj", dest="r_obj", type=number("--r-obj"), default=1.5, help="object radius (default 1.5)")
    p.add_argument("--geometry", metavar="FILE.json", default=None,
                   help="finger as JSON: \"type\" paper (default; keys L0, L1, L2, a, b, c, d, psi_deg, alpha_deg, "
                        "gamma0_deg, ...), four-bar (L0, L1, L2, a, b, c, psi_deg, theta2_rest_deg, ...) or tendon "
                        "(r1, r2, L0, L1, L2, theta2_rest_deg); default Table 1")
    p.add_argument("--json", action="store_true", help="print one JSON object instead of a table")


def fmt(x: float | None, spec: str = "#.4g") -> str:
    return "-" if x is None else format(x, spec)


def check_common(ta: float, mu: float, r_obj: float) -> None:
    """Signs of ``--ta`` (> 0), ``--mu`` (>= 0) and ``--r-obj`` (> 0)."""
    if not ta > 0:
        raise InvalidParameterError("--ta", f"must be > 0, got {ta!r}")
    if not mu >= 0:
        raise InvalidParameterError("--mu", f"must be >= 0, got {mu!r}")
    if not r_obj > 0:
        raise InvalidParameterError("--r-obj", f"must be > 0, got {r_obj!r}")
