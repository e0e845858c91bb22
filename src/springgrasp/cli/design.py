"""``springgrasp design``: the stiffness design of Section 5, and a robust design.

Usage::

    springgrasp design --ta TA --mu MU --r-obj R [--geometry FILE.json] [--json]
                       [--mu-range LO HI] [--r-obj-range LO HI] [--n-k N]
                       [--metric paper|coulomb|palm]

With ``--json`` the output is one JSON object whose ``"grasp_types"`` maps
``"3-point"``, ``"4-point"``, ``"5-point"`` to ``"K_min"``, ``"K_max"`` (the K
range, Section 4.1) [N m/rad], ``"K_opt"`` (the K in the range that maximises the area
``S`` of the stability region; for the 5-point grasp, whose ``S`` does not
depend on K, the midpoint of the range), ``"S_max"`` [rad] and the sampled
curve ``"S_of_K"`` (lists ``"K"`` and ``"S"``).  ``--mu-range`` and/or
``--r-obj-range`` add the robust design (``"robust"``).  ``"best_grasp_type"``
names the grasp type with the largest area, ``"metric"`` the area used:
``"paper"`` (default; Eq. 63), ``"coulomb"`` or ``"palm"`` (the Coulomb-aware and the
palm-aware area of :mod:`springgrasp.design`: a grid refined
at the region's boundary, 21 K per range and a refinement of the optimum, whose
spacing ``"K_opt_step"`` [N m/rad] says how far ``K_opt`` is resolved).  The keys ``"modes"`` and
``"best_mode"`` are copies of ``"grasp_types"`` and ``"best_grasp_type"``
kept for one release.  Bad input exits
with status 2 and one line on stderr naming the parameter.  A progress bar
is drawn on stderr only when it is a terminal, never with ``--json``, and
only once the computation has run for about two seconds.
"""
from __future__ import annotations

import argparse
import json
import math
import sys
import time
from typing import Any

from .._validation import int_arg, range_arg, real_scalar
from ..errors import InvalidParameterError
from ..geometry import load_geometry
from ._common import add_common_arguments, check_common, count, error, finite_or_none as _f, flag_of, fmt as _fmt, number

__all__ = ["add_parser", "run", "design_result"]


def add_parser(subparsers: Any) -> argparse.ArgumentParser:
    """Register the stiffness design subcommand ``design``.

    Parameters
    ----------
    subparsers : argparse._SubParsersAction
        From ``ArgumentParser.add_subparsers`` of the ``springgrasp`` parser.

    Returns
    -------
    argparse.ArgumentParser
        The parser of ``springgrasp design``.
    """
    p = subparsers.add_parser(
        "design",
        help="stiffness that maximises the stability region per grasp type (Section 5); robust over mu / r_obj",
        description="Section 5: K range of each grasp type and the K in it that maximises the area of the "
                    "stability region (Eq. 63, boundary integral).  --mu-range / --r-obj-range: robust design.",
    )
    add_common_arguments(p)
    p.add_argument("--mu-range", nargs=2, metavar=("LO", "HI"), type=number("--mu-range"), default=None,
                   help="robust design over mu in [LO, HI]")
    p.add_argument("--r-obj-range", nargs=2, metavar=("LO", "HI"), type=number("--r-obj-range"), default=None,
                   help="robust design over r_obj in [LO, HI]")
    p.add_argument("--n-k", dest="n_k", type=count("--n-k"), default=None,
                   help="points of the K sweep (default 401, robust 201; with --metric coulomb 21, robust 21)")
    p.add_argument("--samples", type=count("--samples"), default=5,
                   help="samples per range in the robust design (default 5)")
    p.add_argument("--metric", choices=("paper", "coulomb", "palm"), default="paper",
                   help="area maximised: 'paper' (Eq. 63, default) or 'coulomb' (Coulomb friction, cylinder "
                        "trajectory, release where F2 <= 0) or 'palm' (the object free with the palm present: "
                        "the closings that end in a 3-point grasp on the palm)")
    p.add_argument("--objective", choices=("area", "hold"), default="area",
                   help="what the 3-point K_opt maximises: its area (default) or S_hold, the area weighted by the "
                        "hold force of the grasp each closing ends in (nominal design only)")
    p.set_defaults(func=run)
    return p


# --------------------------------------------------------------------------- progress
class _Progress:
    """A one-line progress bar on a terminal's stderr, shown only after ``delay`` seconds."""

    def __init__(self, stream, delay: float = 2.0, label: str = "design") -> None:
        self.stream = stream
        self.delay = delay
        self.label = label
        self.t0 = time.monotonic()
        self.shown = False

    def __call__(self, done: int, total: int) -> None:
        if time.monotonic() - self.t0 < self.delay and done < total:
            return
        if not self.shown and done >= total:
            return
        self.shown = True
        width = 30
        frac = min(max(done / total if total else 1.0, 0.0), 1.0)
        bar = "#" * int(round(width * frac)) + "-" * (width - int(round(width * frac)))
        self.stream.write(f"\r{self.label} [{bar}] {100 * frac:5.1f}%")
        if done >= total:
            self.stream.write("\n")
        self.stream.flush()


def _progress_for(args: argparse.Namespace):
    stream = sys.stderr
    if getattr(args, "json", False):
        return None
    try:
        tty = stream.isatty()
    except (AttributeError, ValueError):
        tty = False
    return _Progress(stream) if tty else None


# --------------------------------------------------------------------------- result
#: The rule of each grid metric, in words.
_RULE = {"coulomb": "Coulomb-aware", "palm": "palm-aware"}


def _grid_words(metric: str = "coulomb") -> str:
    """The grid of a grid metric's area, in words (the palm-aware motion walks no theta2 lattice)."""
    from ..design import COULOMB_GRID

    n_theta, n_p, levels, n_steps = COULOMB_GRID
    cells = f"{n_theta} x {n_p} cells split {levels} times at the region's boundary"
    return cells if metric == "palm" else f"{cells}, {n_steps} lattice steps"


def _grasp_type_entry(md) -> dict[str, Any]:
    e: dict[str, Any] = {
        "feasible": bool(md.feasible),
        "K_min": _f(md.K_min) if md.feasible else None,
        "K_max": _f(md.K_max) if md.feasible else None,
        "K_opt": _f(md.K_opt) if md.feasible else None,
        "S_max": _f(md.S_max) if md.feasible else None,
        "S_of_K": {"K": [float(v) for v in md.K], "S": [float(v) for v in md.S]} if md.feasible else {"K": [], "S": []},
        "K_search": [_f(md.K_search[0]), _f(md.K_search[1])] if md.feasible else None,
        "resolution": _f(md.resolution) if md.feasible else None,
        "K_peak": _f(md.K_peak),
        "S_peak": _f(md.S_peak),
    }
    if not md.feasible:
        e["reason"] = md.reason or "this grasp type cannot occur for this object"
    if md.note:
        e["note"] = md.note
    if math.isfinite(md.K_opt_step):
        e["K_opt_step"] = md.K_opt_step
    if md.grasp_type == "5-point":
        e["K_opt_rule"] = "midpoint of the K range: the 5-point equilibrium (Eq. 15) and hence S do not depend on K"
    return e


def design_result(geometry, Ta: float, mu: float, r_obj: float, mu_range=None, r_obj_range=None,
                  n_k: int | None = None, samples: int = 5, progress=None, metric: str = "paper",
                  objective: str = "area") -> dict[str, Any]:
    """The JSON-ready result of ``springgrasp design`` (see the module docstring).

    Parameters
    ----------
    geometry : FingerGeometry or None
        Finger geometry; None gives :data:`springgrasp.TABLE1`.
    Ta, mu, r_obj : float
        Motor torque [N m], friction coefficient, object radius [L].
    mu_range, r_obj_range : (float, float), optional
        Ranges of the robust design.
    n_k : int, optional
        Points of the K sweep.
    samples : int
        Samples per range in the robust design.
    progress : callable, optional
        ``progress(done, total)``.
    metric : {"paper", "coulomb", "palm"}
        Area maximised (see :func:`springgrasp.design.design`).
    objective : {"area", "hold"}
        What the 3-point ``K_opt`` maximises (see :func:`springgrasp.design.design`; nominal design only).
    """
    from .._validation import choice_arg
    from ..design import DESIGN_GRASP_TYPES, design, robust_design
    from ..outlook import design_outlook
    from ..stability import METRICS

    geometry = load_geometry(geometry)
    Ta = real_scalar("Ta", Ta, positive=True)
    mu = real_scalar("mu", mu, nonnegative=True)
    r_obj = real_scalar("r_obj", r_obj, positive=True)
    n_k = None if n_k is None else int_arg("n_k", n_k, 2)
    samples = int_arg("samples", samples, 1)
    metric = choice_arg("metric", metric, METRICS)
    mu_range = None if mu_range is None else range_arg("mu_range", mu_range, nonnegative=True)
    r_obj_range = None if r_obj_range is None else range_arg("r_obj_range", r_obj_range, positive=True)
    robust = mu_range is not None or r_obj_range is not None
    objective = choice_arg("objective", objective, ("area", "hold"))
    if objective == "hold" and robust:
        raise InvalidParameterError("objective", "'hold' designs the nominal conditions only (no --mu-range/--r-obj-range)")
    out: dict[str, Any] = {
        "inputs": {"Ta": Ta, "mu": mu, "r_obj": r_obj,
                   "mu_range": list(mu_range) if mu_range is not None else None,
                   "r_obj_range": list(r_obj_range) if r_obj_range is not None else None},
        "geometry": geometry.to_dict(),
        "metric": metric,
        "objective": objective,
        "method": ("S by the boundary integral (method a) of springgrasp.stability" if metric == "paper" else
                   f"S by the {_RULE[metric]} rule (springgrasp.stability.stability_area, method='grid', metric='{metric}', "
                   f"{_grid_words(metric)}); K_opt refined around the best of the sweep")
                  + ("; K ranges from springgrasp.stiffness.k_ranges" if metric != "palm" else
                     "; K ranges from springgrasp.stiffness.k_ranges (the 3-point range with setup='palm')"),
        "units": {"K": "N m / rad", "S": "rad (area in the plane theta2 [rad] x p2 / L2)"},
    }
    if not robust:
        d = design(Ta=Ta, mu=mu, r_obj=r_obj, geometry=geometry, n_k=n_k, progress=progress, metric=metric,
                   objective=objective)
    else:
        rd = robust_design(Ta=Ta, mu=mu, r_obj=r_obj, mu_range=mu_range, r_obj_range=r_obj_range, geometry=geometry,
                           n_mu=samples, n_r=samples, n_k=n_k, progress=progress, metric=metric)
        d = rd.nominal
    out["grasp_types"] = {gt: _grasp_type_entry(d.grasp_types[gt]) for gt in DESIGN_GRASP_TYPES}
    out["modes"] = out["grasp_types"]  # copy kept for one release
    out["best_grasp_type"] = d.best_grasp_type
    out["best_mode"] = out["best_grasp_type"]  # copy kept for one release
    outlook = design_outlook(d)
    out["setup"] = outlook.setup
    out["outlook"] = outlook.to_dict()
    if robust:
        rob: dict[str, Any] = {}
        for gt in DESIGN_GRASP_TYPES:
            r = rd.grasp_types[gt]
            lo, hi = r.robust_interval
            rob[gt] = {
                "K_worst": _f(r.K_worst), "S_worst": _f(r.worst),
                "K_mean": _f(r.K_mean), "S_mean": _f(r.mean),
                "robust_interval": [_f(lo), _f(hi)] if _f(lo) is not None else None,
                "K_nominal": _f(r.K_nominal),
                "S_nominal_at_K_nominal": _f(r.S_nominal_at_K_nominal),
                "S_nominal_at_K_worst": _f(r.S_nominal_at_K_worst),
                "area_loss": _f(r.area_loss), "area_loss_fraction": _f(r.area_loss_fraction),
                "S_worst_at_K_nominal": _f(r.worst_at_K_nominal),
                "feasible_fraction": _f(r.feasible_fraction),
            }
        out["robust"] = {
            "mu_samples": [float(v) for v in rd.mu_samples],
            "r_obj_samples": [float(v) for v in rd.r_obj_samples],
            "definition": "S_ij(K) = S(K; mu_i, r_j) if K is in that sample's range of the grasp type, else 0; "
                          "K_worst maximises min_ij S_ij, K_mean the mean; area_loss = S_nominal(K_nominal) - S_nominal(K_worst)",
            "grasp_types": rob,
            "modes": rob,
            "grasp_type": rd.grasp_type,
            "grasp_type_mean": rd.grasp_type_mean,
        }
    return out


def _print_outlook(o: dict[str, Any]) -> None:
    """The outlook of the picks (:mod:`springgrasp.outlook`) as text."""
    ivs = o["palm_K_intervals"]
    where = ", ".join(f"[{_fmt(a)}, {_fmt(b) if b is not None else 'inf'}]" for a, b in ivs) or "none"
    print(f"\nSet-up the area assumes: {o['setup']}.  K with a 3-point grasp on the palm: {where}")
    lo, hi = o["mu_sensitivity"]
    print(f"{'grasp':8s} {'K_opt':>9s} {'palm':>7s} {'K_opt(mu=' + format(lo, 'g') + ')':>15s} "
          f"{'K_opt(mu=' + format(hi, 'g') + ')':>15s}")
    for gt, e in o["grasp_types"].items():
        print(f"{gt:8s} {_fmt(e['K_opt']):>9s} {_fmt(e['palm_window']):>7s} {_fmt(e['K_opt_mu_minus_0.1']):>15s} "
              f"{_fmt(e['K_opt_mu_plus_0.1']):>15s}")
    print("palm: measure of the 3-point grasps on the palm at K_opt [rad of theta2]")
    for w in o["warnings"]:
        print(f"warning: {w}")


def run(args: argparse.Namespace) -> int:
    """Execute ``springgrasp design``.

    Parameters
    ----------
    args : argparse.Namespace
        Parsed arguments (``ta, mu, r_obj, geometry, json, mu_range,
        r_obj_range, n_k, samples, metric``).

    Returns
    -------
    int
        Exit status: 0, or 2 on bad input (one line on stderr naming the parameter).
    """
    try:
        Ta, mu, r_obj = float(args.ta), float(args.mu), float(args.r_obj)
        check_common(Ta, mu, r_obj)
        geometry = load_geometry(args.geometry)
        res = design_result(geometry, Ta, mu, r_obj, getattr(args, "mu_range", None), getattr(args, "r_obj_range", None),
                            getattr(args, "n_k", None), getattr(args, "samples", 5), progress=_progress_for(args),
                            metric=getattr(args, "metric", "paper"), objective=getattr(args, "objective", "area"))
    except InvalidParameterError as exc:
        return error(flag_of(exc))
    if args.json:
        print(json.dumps(res, indent=2, allow_nan=False))
        return 0
    print(f"Stiffness design (Section 5) for Ta = {Ta:g} N m, mu = {mu:g}, r_obj = {r_obj:g} (metric: {res['metric']})")
    print(f"{'grasp':8s} {'K_min':>9s} {'K_max':>9s} {'K_opt':>9s} {'S_max':>8s}  note")
    for gt, e in res["grasp_types"].items():
        note = e.get("reason", e.get("note", ""))
        print(f"{gt:8s} {_fmt(e['K_min']):>9s} {_fmt(e['K_max']):>9s} {_fmt(e['K_opt']):>9s} {_fmt(e['S_max']):>8s}  {note}")
    print("K in N m / rad; S in rad (area in the plane theta2 x p2/L2, "
          + ("boundary integral of Eq. 63)" if res["metric"] == "paper" else f"{_RULE[res['metric']]} rule, {_grid_words(res['metric'])})"))
    _print_outlook(res["outlook"])
    if "robust" in res:
        rb = res["robust"]
        print(f"\nRobust design over mu in {res['inputs']['mu_range'] or [mu]} and r_obj in {res['inputs']['r_obj_range'] or [r_obj]}"
              f" ({len(rb['mu_samples'])} x {len(rb['r_obj_samples'])} samples)")
        print(f"{'grasp':8s} {'K_worst':>9s} {'S_worst':>8s} {'K_mean':>9s} {'S_mean':>8s} {'K_nom':>9s} {'loss':>8s}")
        for gt, e in rb["grasp_types"].items():
            print(f"{gt:8s} {_fmt(e['K_worst']):>9s} {_fmt(e['S_worst']):>8s} {_fmt(e['K_mean']):>9s} {_fmt(e['S_mean']):>8s}"
                  f" {_fmt(e['K_nominal']):>9s} {_fmt(e['area_loss']):>8s}")
        print(f"grasp type with the largest worst-case area: {rb['grasp_type'] or 'none (no K keeps any grasp type for every sample)'}")
    return 0
