#!/usr/bin/env python
"""Run the MuJoCo outcome campaign (outcome maps over the analytic regions, Table 1, mu 0.5, r_obj 1.5, Ta 1) and save its results.

Usage::

    python scripts/sim_campaign.py [--K 1 2.5 4.5] [--grid 8 8] [--workers 2]
                                   [--out src/springgrasp/data/sim_campaign.json]
                                   [--no-halving] [--quick]

Writes the campaign document (read by ``book/simulation.ipynb``).  A progress
bar is drawn on stderr when it is a terminal.  Needs the ``sim`` extra (mujoco).
"""
from __future__ import annotations

import argparse
import json
import sys

import numpy as np


def _bar():
    from springgrasp.sim.documents import terminal_progress

    return terminal_progress()


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--K", type=float, nargs="+", default=[1.0, 2.5, 4.5, 6.0], help="spring stiffnesses [N m/rad]")
    ap.add_argument("--grid", type=int, nargs=2, default=[8, 8], metavar=("N_THETA2", "N_P2"))
    ap.add_argument("--theta2-range", type=float, nargs=2, default=[30.0, 100.0], metavar=("LO", "HI"),
                    help="initial theta2 range [deg]")
    ap.add_argument("--rectangular", action="store_true",
                    help="p2/L2 on a fixed grid (default: spread over the band of states that can be set up)")
    ap.add_argument("--mu", type=float, default=0.5)
    ap.add_argument("--r-obj", type=float, default=1.5)
    ap.add_argument("--ta", type=float, default=1.0)
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--out", default=None, help="output JSON (default: the package data file)")
    ap.add_argument("--no-halving", action="store_true", help="skip the halving check")
    ap.add_argument("--quick", action="store_true", help="a 4 x 4 grid, one K, for a smoke test")
    a = ap.parse_args(argv)
    try:
        from springgrasp.errors import InvalidParameterError
        from springgrasp.sim.outcome_map import run_campaign, save_campaign
    except ImportError as exc:  # pragma: no cover
        print(f"error: {exc} (install the 'sim' extra: pip install springgrasp[sim])", file=sys.stderr)
        return 2
    if a.quick:
        a.K, a.grid = a.K[:1], [4, 4]
    n1, n2 = a.grid
    if n1 < 1 or n2 < 1:
        print("error: --grid: both sizes must be >= 1", file=sys.stderr)
        return 2
    th = np.linspace(a.theta2_range[0], a.theta2_range[1], n1)
    q = (np.arange(n2) + 0.5) / n2
    try:
        doc = run_campaign(a.K, theta2_deg=th, p2_frac=q, Ta=a.ta, mu=a.mu, r_obj=a.r_obj,
                           halving=not a.no_halving, workers=a.workers, progress=_bar(),
                           grid="rectangular" if a.rectangular else "feasible")
    except InvalidParameterError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    path = save_campaign(doc, a.out)
    s = doc["summary"]
    print(f"wrote {path}")
    print(f"total {s['total_wall_time_s']:.1f} s; time per simulation: mean {s['time_per_sim']['mean_s']:.3f} s, "
          f"max {s['time_per_sim']['max_s']:.3f} s")
    for mode, byK in s["agreement"].items():
        for K, byv in byK.items():
            line = ", ".join(
                f"{v}: {x['category_agreement']:.2f}/{x['stability_agreement']:.2f}" if "category_agreement" in x
                else f"{v}: -/{x['stability_agreement']:.2f}" for v, x in byv.items())
            print(f"  {mode:5s} K={K:>4s}  category/stability agreement  {line}")
    if "halving" in s:
        print("  halving: " + json.dumps({k: round(v["fraction"], 3) if v["fraction"] is not None else None
                                          for k, v in s["halving"].items()}))
    return 0


if __name__ == "__main__":
    sys.exit(main())
