"""Command line: ``springgrasp ranges`` (K ranges per grasp type, Section 4.1,
module :mod:`springgrasp.cli.ranges`), ``springgrasp design`` (stiffness
design, Section 5, module :mod:`springgrasp.cli.design`) and ``springgrasp grasp-map``
(the ability to grasp over a range of objects, :mod:`springgrasp.cli.grasp_map`).

Bad input exits with status 2 and one line on stderr naming the offending
parameter; no traceback, never NaN in the output.
"""
from __future__ import annotations

import argparse
import sys
from typing import Sequence

from ..errors import InvalidParameterError
from . import design, grasp_map, ranges
from ._common import Parser, check_common, error
from .ranges import ranges_result

__all__ = ["main", "build_parser", "ranges_result"]


def build_parser() -> argparse.ArgumentParser:
    """The ``springgrasp`` argument parser with its subcommands."""
    parser = Parser(prog="springgrasp", description="Spring stiffness of underactuated fingers (Cui et al.)")
    sub = parser.add_subparsers(dest="command", required=True, parser_class=Parser)
    ranges.add_parser(sub)
    design.add_parser(sub)
    grasp_map.add_parser(sub)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``springgrasp`` console script.

    Parameters
    ----------
    argv : sequence of str, optional
        Command-line words after the program name; default ``sys.argv[1:]``.

    Returns
    -------
    int
        Exit status: 0, or 2 on bad input (one line on stderr naming the parameter).
    """
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        check_common(getattr(args, "ta", 1.0), getattr(args, "mu", 0.0), getattr(args, "r_obj", 1.0))
        return int(args.func(args))
    except InvalidParameterError as exc:
        return error(str(exc))
    except BrokenPipeError:  # output piped into e.g. `head`
        sys.stderr.close()
        return 0
