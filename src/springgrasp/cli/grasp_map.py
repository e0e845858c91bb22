"""``springgrasp grasp-map``: the ability to grasp of a finger over a range of objects
(:func:`springgrasp.grasp_map.grasp_map`): per radius, the share of the starting states of the
3-point plane ending in a 3-point grasp on the palm or in a pinch, the hold force of each, the
share that ends in a grasp that holds, and the graspable range of radii.

With ``--json`` the output is one JSON object, :meth:`springgrasp.grasp_map.GraspMap.to_dict`
with ``"inputs"``: ``"radii"`` [L], ``"n_starts"``, ``"share"`` (per outcome, [1]), ``"hold"``
(``"3-point"``, ``"pinch"`` [N m / L]), ``"grasped"`` [1] and ``"graspable"`` ([L, L] or null).
"""
from __future__ import annotations

import argparse
import json
from typing import Any

from ..geometry import load_geometry
from ..grasp_map import grasp_map
from ._common import count, number

__all__ = ["add_parser", "run"]


def add_parser(subparsers: Any) -> argparse.ArgumentParser:
    """Register the subcommand ``grasp-map``.

    Parameters
    ----------
    subparsers : argparse._SubParsersAction
        From ``ArgumentParser.add_subparsers`` of the ``springgrasp`` parser.

    Returns
    -------
    argparse.ArgumentParser
        The parser of ``springgrasp grasp-map``.
    """
    p = subparsers.add_parser("grasp-map", help="share of objects grasped and their hold force, per object radius")
    p.add_argument("--k", dest="K", type=number("--k"), required=True, help="spring stiffness K [N m/rad]")
    p.add_argument("--ta", type=number("--ta"), default=1.0, help="motor torque Ta [N m] (default 1)")
    p.add_argument("--mu", type=number("--mu"), default=0.5, help="static friction coefficient (default 0.5)")
    p.add_argument("--r-range", dest="r_range", nargs=2, type=number("--r-range"), metavar=("R_MIN", "R_MAX"),
                   default=(1.0, 2.0), help="smallest and largest object radius [L] (default 1 2)")
    p.add_argument("--n-r", dest="n_r", type=count("--n-r"), default=11, help="radii, equally spaced (default 11)")
    p.add_argument("--geometry", metavar="FILE.json", default=None,
                   help="finger as JSON (as for springgrasp design); default Table 1")
    p.add_argument("--json", action="store_true", help="print one JSON object instead of a table")
    p.set_defaults(func=run)
    return p


def run(args: argparse.Namespace) -> int:
    """Execute ``springgrasp grasp-map``.

    Parameters
    ----------
    args : argparse.Namespace
        Parsed arguments (``K, ta, mu, r_range, n_r, geometry, json``).

    Returns
    -------
    int
        Exit status 0.
    """
    g = load_geometry(args.geometry)
    m = grasp_map(g, args.K, args.ta, args.mu, tuple(args.r_range), n_r=args.n_r)
    if args.json:
        print(json.dumps({"inputs": {"K": args.K, "Ta": args.ta, "mu": args.mu, "r_range": list(args.r_range),
                                     "n_r": args.n_r}, **m.to_dict()}, indent=2, allow_nan=False))
        return 0
    print(f"Ability to grasp ({g.kind} finger, K = {args.K:g} N m/rad, Ta = {args.ta:g} N m, mu = {args.mu:g}): "
          "share of the starting states of the 3-point plane ending in each grasp (object free on the "
          "symmetry line, palm present), hold forces [N m / L]")
    print(m.text())
    return 0
