"""``springgrasp ranges``: the K range of every grasp type (Section 4.1, Eq. 11).

With ``--json`` the output is one JSON object: ``"inputs"``, ``"geometry"``
and ``"grasp_types"``, which maps each grasp type to its R and K bounds
(``"R_min"``, ``"R_max"`` [1], ``"K_min"``, ``"K_max"``, ``"K_at_R_min"``,
``"K_at_R_max"`` [N m/rad]) and the poses of the bounds (angles in degrees,
contact locations ``"p1"``, ``"p2"`` [L]).  ``"setup"`` names the set-up of
the object (``--setup fixed``, the default: held in space, the paper's ranges;
``--setup palm``: free with the palm present, the 3-point range being the K at
which a 3-point grasp on the palm exists, :func:`springgrasp.palm.palm_k_interval`).
``"modes"`` is a copy of ``"grasp_types"`` kept for one release.
"""
from __future__ import annotations

import argparse
import json
import math
from typing import Any

import numpy as np

from .._validation import real_scalar
from ..geometry import FingerGeometry, load_geometry
from ..grasptypes import GRASP_TYPES
from ..palm import SETUPS, setup_arg
from ..stiffness import _k_ranges, _palm_k_ranges
from ._common import add_common_arguments, finite_or_none as _finite, fmt as _fmt

__all__ = ["add_parser", "ranges_result", "run"]


def add_parser(subparsers: Any) -> argparse.ArgumentParser:
    """Register the K ranges subcommand ``ranges``.

    Parameters
    ----------
    subparsers : argparse._SubParsersAction
        From ``ArgumentParser.add_subparsers`` of the ``springgrasp`` parser.

    Returns
    -------
    argparse.ArgumentParser
        The parser of ``springgrasp ranges``.
    """
    p = subparsers.add_parser("ranges", help="K range of every grasp type (Section 4.1, Eq. 11)")
    add_common_arguments(p)
    p.add_argument("--setup", choices=SETUPS, default="fixed",
                   help="the object held in space ('fixed', the paper's ranges, default) or free with the palm "
                        "present ('palm': the 3-point range where a 3-point grasp on the palm exists)")
    p.set_defaults(func=run)
    return p


def ranges_result(geometry: FingerGeometry | None, Ta: float, mu: float, r_obj: float,
                  setup: str = "fixed") -> dict[str, Any]:
    """The JSON-ready result of ``springgrasp ranges`` (see the module docstring).

    Parameters
    ----------
    geometry : FingerGeometry or None
        Finger geometry; None gives :data:`springgrasp.TABLE1`.
    Ta : float
        Motor torque [N m], ``> 0``.
    mu : float
        Static friction coefficient [1], ``>= 0``.
    r_obj : float
        Object radius [L], ``> 0``.
    setup : {"fixed", "palm"}
        See :func:`springgrasp.stiffness.k_ranges`.

    Returns
    -------
    dict
        ``"inputs"``, ``"geometry"``, ``"setup"``, ``"grasp_types"`` (and its copy ``"modes"``).
    """
    geometry = load_geometry(geometry)
    Ta = real_scalar("Ta", Ta, positive=True)
    mu = real_scalar("mu", mu, nonnegative=True)
    r_obj = real_scalar("r_obj", r_obj, positive=True)
    setup = setup_arg(setup)
    if setup == "palm":
        ranges = _palm_k_ranges(geometry, np.asarray(Ta), np.asarray(mu), np.asarray(r_obj))
    else:
        ranges = _k_ranges(geometry, np.asarray(Ta), np.asarray(mu), np.asarray(r_obj), "derived")
    grasp_types: dict[str, Any] = {}
    for gt in sorted(GRASP_TYPES):
        kr = ranges[gt]
        feasible = bool(kr.feasible)
        entry: dict[str, Any] = {
            "feasible": feasible,
            "R_min": _finite(kr.R_min) if feasible else None,
            "R_max": _finite(kr.R_max) if feasible else None,
            "K_min": _finite(kr.K_min) if feasible else None,
            "K_max": _finite(kr.K_max) if feasible else None,
            "K_at_R_min": _finite(kr.K_at_R_min) if feasible else None,
            "K_at_R_max": _finite(kr.K_at_R_max) if feasible else None,
        }
        if not feasible:
            entry["reason"] = str(kr.reason) or "this grasp type cannot occur for this object"
        else:
            entry["physical"] = bool(kr.physical)
            if not kr.physical:
                entry["note"] = "Eq. (11) gives K <= 0 at a bound: part of this range needs a negative stiffness"
        poses = {}
        for key, pose in kr.poses.items():
            vals = {
                "theta1_deg": math.degrees(float(pose["theta1"])) if np.isfinite(pose["theta1"]) else None,
                "theta2_deg": math.degrees(float(pose["theta2"])) if np.isfinite(pose["theta2"]) else None,
                "p1": _finite(pose["p1"]),
                "p2": _finite(pose["p2"]),
            }
            poses[key] = vals if feasible else None
        entry["poses"] = poses
        grasp_types[gt] = entry
    return {
        "inputs": {"Ta": Ta, "mu": mu, "r_obj": r_obj},
        "geometry": geometry.to_dict(),
        "setup": setup,
        "grasp_types": grasp_types,
        "modes": grasp_types,
    }


def run(args: argparse.Namespace) -> int:
    """Execute ``springgrasp ranges``.

    Parameters
    ----------
    args : argparse.Namespace
        Parsed arguments (``ta, mu, r_obj, geometry, json``).

    Returns
    -------
    int
        Exit status 0.
    """
    geometry = load_geometry(args.geometry)
    res = ranges_result(geometry, args.ta, args.mu, args.r_obj, getattr(args, "setup", "fixed"))
    if args.json:
        print(json.dumps(res, indent=2, allow_nan=False))
        return 0
    print(f"K ranges (Eq. 11, Section 4.1) for Ta = {args.ta:g} N m, mu = {args.mu:g}, r_obj = {args.r_obj:g}"
          f" (set-up: {res['setup']})")
    print(f"{'grasp':8s} {'R_min':>9s} {'R_max':>9s} {'K_min':>9s} {'K_max':>9s}  note")
    for gt, e in res["grasp_types"].items():
        note = e.get("reason", e.get("note", ""))
        print(f"{gt:8s} {_fmt(e['R_min']):>9s} {_fmt(e['R_max']):>9s} {_fmt(e['K_min']):>9s} {_fmt(e['K_max']):>9s}  {note}")
    return 0
