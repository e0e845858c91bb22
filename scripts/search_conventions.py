#!/usr/bin/env python
"""Run the full reproduction search of Section 5 and write its data.

Writes

* ``src/springgrasp/data/convention_search.json``: every discrete reading
  evaluated (columnar), the ratio test, the phi3 offsets that would give the
  paper's ratio, and every least-squares fit of d, alpha and the phi3 offset;
* ``src/springgrasp/data/reproduction.json``: the comparison table
  (:func:`springgrasp.replication.build_table`).

Usage::

    python scripts/search_conventions.py [--starts N] [--quick]

Takes about two minutes with the default 100 starts per fit spec.
"""
from __future__ import annotations

import argparse
import json
import math
import sys
import time
from pathlib import Path


from springgrasp import replication as rp
from springgrasp._json import write as write_json

DATA = Path(__file__).resolve().parents[1] / "src" / "springgrasp" / "data"


clean = rp.jsonable


def summary(search: dict) -> dict:
    return {k: v for k, v in search.items() if k not in ("values", "readings")}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--starts", type=int, default=100, help="random starts per fit spec (default 100)")
    ap.add_argument("--quick", action="store_true", help="few starts, coarse root scan; for a smoke test")
    ap.add_argument("--out", type=Path, default=DATA)
    args = ap.parse_args(argv)
    n_starts = 4 if args.quick else args.starts
    t0 = time.time()

    core = rp.discrete_search(rp.discrete_readings(full=False))
    full = rp.discrete_search(rp.discrete_readings(full=True))
    print(f"discrete search: {core['n_readings']} conventions, {full['n_readings']} readings "
          f"({full['n_distinct_outcomes']} distinct) in {time.time() - t0:.1f} s", file=sys.stderr)
    ratio = rp.ratio_test()
    roots = rp.solve_ratio_offsets(step_deg=0.05)
    print(f"ratio test: {len(ratio)} conventions, {len(roots)} roots", file=sys.stderr)
    scan = rp.input_scan()
    print(f"input scan: {scan['n_points']} (mu, r_obj) points", file=sys.stderr)
    t1 = time.time()
    fits = rp.fit_hidden_parameters(n_starts=n_starts)
    print(f"fits: {fits['n_runs']} runs, {fits['n_distinct_matching']} distinct within 2 % "
          f"in {time.time() - t1:.1f} s", file=sys.stderr)
    fit_summary = {"n_distinct_matching": fits["n_distinct_matching"], "match_tol": fits["match_tol"],
                   "n_distinct_within": {t: v["n_distinct"] for t, v in fits["by_tolerance"].items()},
                   "best_max_abs_rel_error": fits["best_distinct"][0]["max_abs_rel_error"] if fits["best_distinct"] else None}
    table = rp.build_table(search=full, ratio=ratio, roots=roots, fit_summary=fit_summary, core=core)
    table["search_summary"] = {
        "conventions_d0": {k: core[k] for k in ("n_readings", "n_distinct_outcomes", "n_all_four_positive",
                                                "n_all_four_within_2pct", "n_all_four_within_factor_2")},
        "conventions_and_readings_d0": {k: full[k] for k in ("n_readings", "n_distinct_outcomes", "n_all_four_positive",
                                                             "n_all_four_within_2pct", "n_all_four_within_factor_2")},
        "best_joint_conventions_d0": core["joint"][0],
        "best_joint_readings_d0": full["joint"][0],
        "fits": {k: fits[k] for k in ("kind", "method", "n_runs", "n_converged_finite", "match_tol", "n_matching",
                                      "n_distinct_matching", "n_distinct_positive", "by_tolerance")},
        "best_fits": fits["best_distinct"][:5],
        "input_scan": {k: scan[k] for k in ("kind", "n_points", "n_all_four_positive")} | {
            "best_by_worst_log_error": scan["best_by_worst_log_error"][:1], "closest_ratio": scan["closest_ratio"][:1]},
    }
    table["fit_summary"] = fit_summary

    cols = [c for c in rp.Reading.__dataclass_fields__ if c not in ("d", "alpha_deg")]  # d = alpha = 0 throughout
    codes = {c: sorted({getattr(r, c) for r in full["readings"]}, key=str) for c in cols
             if isinstance(getattr(rp.DEFAULT_READING, c), str)}

    def row(r, v, digits=None):
        cells = [codes[c].index(getattr(r, c)) if c in codes else getattr(r, c) for c in cols]
        return cells + [float(f"{x:.{digits}g}") if digits and math.isfinite(x) else x for x in v]

    search_out = {
        "_about": "Full results of scripts/search_conventions.py (springgrasp.replication). Paper values are in "
                  "paper_values.json; every number here is computed. K in N m / rad (or N m / deg for "
                  "dgamma_unit = deg) at Ta = 1, mu = 0.5 (times mu_sign), r_obj = 1.5, Table 1 lengths.",
        "quantities": list(rp.QUANTITIES),
        "paper_targets_from_paper_values_json": list(rp.paper_targets()),
        "reading_reasons": rp.READING_REASONS,
        "columns_note": "rows: one reading each, columns as listed (d = alpha = 0); string-valued columns are "
                        "stored as indices into 'codes'; part 2 values rounded to 7 significant digits",
        "codes": codes,
        "part1_conventions_d0": {"summary": summary(core), "columns": cols + list(rp.QUANTITIES),
                                 "rows": [row(r, v) for r, v in zip(core["readings"], core["values"])]},
        "part2_readings_d0": {"summary": summary(full), "columns": cols + list(rp.QUANTITIES),
                              "rows": [row(r, v, 7) for r, v in zip(full["readings"], full["values"])]},
        "part3_ratio_test": {"paper_ratio": rp.paper_ratio(), "conventions": ratio, "offsets_giving_paper_ratio": roots},
        "part4_fits": fits,
        "part5_input_scan": scan,
    }
    args.out.mkdir(parents=True, exist_ok=True)
    write_json(args.out / "convention_search.json", clean(search_out))
    (args.out / "reproduction.json").write_text(json.dumps(clean(table), indent=1) + "\n")
    print(f"wrote {args.out / 'reproduction.json'} and convention_search.json in {time.time() - t0:.1f} s",
          file=sys.stderr)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
