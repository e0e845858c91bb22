#!/usr/bin/env python
"""Simulate S_sim(K) of the classic four-bar finger and compare it with the two metrics.

The same campaign as the paper's finger's main sweep (springgrasp.sim.area_campaign: a
24 x 24 grid of the 3-point plane, cells whose label differs from a neighbour's refined,
mu = 0.5, Ta = 1 N m, r_obj = 1.5, the object free), for ``springgrasp.FourBarFinger()``
(Table 1's linkage with d = 0, the torsion spring at the distal joint, rest angle 180 deg).
Every simulation is appended to ``data/records/sim_area_fourbar_records.jsonl``; running the command
again continues where it stopped.  ``--analyse`` writes ``data/sim_area_fourbar.json``:
S_sim per K with its standard error, the paper's S(K) (Eq. 63) and the Coulomb-aware area
per K, and their comparison (springgrasp.sim.compare.compare_curves).

Usage::

    python scripts/fingers_sim_area.py [--workers 2] [--levels 1]
    python scripts/fingers_sim_area.py --analyse
"""
from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

DATA = Path(__file__).resolve().parents[1] / "src" / "springgrasp" / "data"
RECORDS = DATA.parents[2] / "data" / "records" / "sim_area_fourbar_records.jsonl"
OUT = DATA / "sim_area_fourbar.json"

#: K values [N m/rad]: the metric's ranges lie near 0.40-0.48 (see the chapter), the rest spans the
#: K where the simulated gripper starts to grasp.
K_VALUES = (0.2, 0.3, 0.4, 0.45, 0.5, 0.6, 0.8, 1.0, 1.5, 2.0, 3.0)
MU, TA, R_OBJ = 0.5, 1.0, 1.5


def cases(levels):
    from springgrasp.sim.area_campaign import Case

    return [Case(MU, TA, float(K), "base", levels) for K in K_VALUES]


def run(workers, levels):
    import springgrasp as sg
    from springgrasp.sim.area_campaign import run_area_campaign
    from springgrasp.sim.documents import terminal_progress

    t0 = time.time()
    out = run_area_campaign(cases(levels), RECORDS, geometry=sg.FourBarFinger(), r_obj=R_OBJ, workers=workers,
                            progress=terminal_progress())
    print(f"{out['n_new']} new, {out['n_reused']} reused simulations in {time.time() - t0:.0f} s", file=sys.stderr)
    for c in cases(levels):
        a = out["areas"][c.tag()]
        print(f"K = {c.K:5.2f}: S_sim 3-point {a.area['3-point']:.4f} +- {a.std_error['3-point']:.4f}, "
              f"4-point {a.area['4-point']:.4f}", file=sys.stderr)


def analyse(levels):
    import springgrasp as sg
    from springgrasp._json import write
    from springgrasp.sim.area_campaign import campaign_areas, read_records
    from springgrasp.sim.compare import compare_curves
    from springgrasp.stability import stability_area

    f = sg.FourBarFinger()
    header, recs = read_records(RECORDS)
    areas = campaign_areas(RECORDS, cases(levels), geometry=f, r_obj=R_OBJ)
    Ks = [float(k) for k in K_VALUES]
    doc = {"_about": "Written by scripts/fingers_sim_area.py --analyse from sim_area_fourbar_records.jsonl: the "
                     "simulated stability area S_sim(K) of springgrasp.FourBarFinger() (mu = 0.5, Ta = 1, r_obj = 1.5, "
                     "object free) against the paper's S(K) (Eq. 63) and the Coulomb-aware area of the same finger.",
           "finger": f.to_dict(), "mu": MU, "Ta": TA, "r_obj": R_OBJ, "levels": levels, "K": Ks,
           "n_records": len(recs), "sim_cpu_s": float(sum(r["w"] for r in recs.values())), "sim": {}, "analytic": {},
           "compare": {}}
    for gt in ("3-point", "4-point"):
        doc["sim"][gt] = [areas[c.tag()].area[gt] for c in cases(levels)]
        doc["sim"][gt + "_se"] = [areas[c.tag()].std_error[gt] for c in cases(levels)]
        cur = {"paper": [float(v) for v in stability_area(f, gt, Ks, TA, MU, R_OBJ)],
               "coulomb": [float(v) for v in stability_area(f, gt, Ks, TA, MU, R_OBJ, method="grid", metric="coulomb")]}
        doc["analytic"][gt] = cur
        doc["compare"][gt] = compare_curves(Ks, doc["sim"][gt], cur)
    write(OUT, doc)
    print(f"wrote {OUT}", file=sys.stderr)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--levels", type=int, default=1, help="refinements of the adaptive area (default 1)")
    ap.add_argument("--analyse", action="store_true")
    args = ap.parse_args(argv)
    if args.analyse:
        analyse(args.levels)
    else:
        run(args.workers, args.levels)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
