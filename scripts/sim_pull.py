#!/usr/bin/env python
"""Simulated pull-outs against the analytic ones (springgrasp.sim.pull, springgrasp.hold).

Usage::

    python scripts/sim_pull.py [--workers 2] [--out src/springgrasp/data/sim_pull.json]
    python scripts/sim_pull.py --engine pymunk   # the same pulls in pymunk (the document's "pymunk" list)
    python scripts/sim_pull.py --reanalyse     # the comparisons again from the stored pulls (no simulation)

Runs every case of ``springgrasp.sim.pull.PULL_CASES`` in MuJoCo (a slow pull at constant Ta from
the analytic curve's first state) and writes the document read by ``springgrasp.sim.pull``:
per case the analytic and the simulated hold force, the first change of grasp in each, the
release displacements, whether the targets (peak force within 5 %, change within 2 % of r_obj)
are met, and both curves thinned to 120 points.
"""
from __future__ import annotations

import argparse
import sys
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "src"))

from springgrasp import _json  # noqa: E402
from springgrasp.sim.pull import (PULL_CASES, PULL_SETTINGS, PULL_TARGETS, compare_records,  # noqa: E402
                                  default_pull_path, pull_case, within_targets)


def _one(job):
    case, engine = job
    return pull_case(*case, engine=engine)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--out", type=Path, default=default_pull_path())
    ap.add_argument("--reanalyse", action="store_true", help="recompute the comparisons of the stored pulls")
    ap.add_argument("--engine", choices=("mujoco", "pymunk"), default="mujoco",
                    help="engine to simulate (its list of the document: 'cases' for MuJoCo, 'pymunk')")
    args = ap.parse_args(argv)
    import json

    old = json.loads(args.out.read_text(encoding="utf-8")) if args.out.exists() else {}
    key = "cases" if args.engine == "mujoco" else "pymunk"
    if args.reanalyse:
        for k in ("cases", "pymunk"):
            for r in old.get(k, []):
                if "sim" in r:
                    st = r["sim"]["settings"]
                    r["comparison"] = compare_records(r["analytic"], r["sim"], r["r_obj"], st["speed"] * st["window"])
                    r["within_targets"] = within_targets(r["comparison"])
        records = old.get(key, [])
    else:
        with ProcessPoolExecutor(args.workers) as pool:
            records = list(pool.map(_one, [(c, args.engine) for c in PULL_CASES]))
    for r in records:
        c = r.get("comparison")
        print(f'{r["finger"]:8s} {r["grasp_type"]:7s} K={r["K"]:<5g} '
              + (f'hold {c["hold_analytic"]:.4f} / {c["hold_sim"]:.4f} ({100 * c["hold_rel_diff"]:+.1f} %)  '
                 f'change {c["change_diff_r"] if c["change_diff_r"] is None else round(100 * c["change_diff_r"], 2)} % r'
                 if c else r["analytic"].get("reason", "")))
    doc = {"description": "Simulated pull-outs against the analytic pull-out curves (springgrasp.hold): "
                          "Ta 1, mu 0.5, r_obj 1.5, the object pulled away from the palm at constant Ta; 'cases': "
                          "MuJoCo, 'pymunk': pymunk",
           "settings": PULL_SETTINGS, "targets": PULL_TARGETS, "cases": old.get("cases", []), "pymunk": old.get("pymunk", [])}
    doc[key] = records
    _json.write(args.out, doc)
    print(f"wrote {args.out}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
