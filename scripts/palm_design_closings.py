#!/usr/bin/env python
"""Simulate S_sim at the stiffnesses the palm-aware metric picks, where the stored sweeps did not.

The stored sweeps of S_sim (``data/records/sim_area_records.jsonl``, ``data/records/sim_area_fourbar_records.jsonl``)
were run at fixed K, so the simulated area at the palm-aware design's ``K_opt`` is known only
between two of them.  This runs the area campaign of the reference (24 x 24 cells of the 3-point
plane, refined as the reference sweep is: the paper's finger 2 levels, the four-bar 1; mu 0.5,
Ta 1 N m, r_obj 1.5, the object free) at the K that ``scripts/palm_metric_comparison.py`` reports
for each finger: ``design(..., metric="palm")``'s 3-point ``K_opt`` and the best of the
palm-aware area over the 3-point range with the object on the palm.  Records are appended to
``data/records/sim_palm_design_records.jsonl`` (resumable); the comparison reads them.

Usage::

    python scripts/palm_design_closings.py [--workers 2]
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

DATA = Path(__file__).resolve().parents[1] / "src" / "springgrasp" / "data"
RECORDS = {"paper": DATA.parents[2] / "data" / "records" / "sim_palm_design_records.jsonl",
           "four-bar": DATA.parents[2] / "data" / "records" / "sim_palm_design_fourbar_records.jsonl"}
LEVELS = {"paper": 2, "four-bar": 1}


#: The friction range of the robust pick (the design's sensitivity, mu -+ 0.1) and its samples.
ROBUST_MU, ROBUST_SAMPLES = (0.4, 0.6), 5


def robust_pick(g) -> float:
    """The palm-aware robust design's 3-point ``K_worst`` over ``mu`` in :data:`ROBUST_MU` (r_obj 1.5)."""
    from springgrasp.design import robust_design

    return float(robust_design(g, mu_range=ROBUST_MU, n_mu=ROBUST_SAMPLES, n_r=1,
                               metric="palm").grasp_types["3-point"].K_worst)


def picks():
    """``{finger: (geometry, [K, ...])}``: the palm-aware picks of each finger at the reference conditions
    (the design's ``K_opt``, the best over the palm range, and the robust pick over ``mu`` 0.4-0.6)."""
    import springgrasp as sg
    from palm_metric_comparison import palm_picks

    return {"paper": (None, palm_picks(None) + [robust_pick(None)]),
            "four-bar": (sg.FourBarFinger(), palm_picks(sg.FourBarFinger()) + [robust_pick(sg.FourBarFinger())])}


def main():
    from springgrasp.sim.area_campaign import Case, run_area_campaign
    from springgrasp.sim.documents import terminal_progress

    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--workers", type=int, default=1)
    a = ap.parse_args()
    for finger, (g, Ks) in picks().items():
        cases = [Case(0.5, 1.0, float(K), "base", LEVELS[finger]) for K in Ks]
        out = run_area_campaign(cases, RECORDS[finger], geometry=g, r_obj=1.5, workers=a.workers,
                                progress=terminal_progress())
        for c in cases:
            ar = out["areas"][c.tag()]
            print(f"{finger}: K = {c.K:.6g}: S_sim 3-point {ar.area['3-point']:.4f} +- {ar.std_error['3-point']:.4f}"
                  f" ({out['n_new']} new)", file=sys.stderr)


if __name__ == "__main__":
    main()
