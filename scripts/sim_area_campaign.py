#!/usr/bin/env python
"""Simulate the stability area S_sim(K) of the 3- and 4-point planes (springgrasp.sim.study).

Usage::

    python scripts/sim_area_campaign.py [--workers 2] [--sweeps main mu ta halving]
                                        [--records PATH] [--quick]

Every simulation is appended to the records file (JSON lines, default the
package's ``data/sim_area_records.jsonl``) as soon as it finishes; running
the same command again after an interruption continues where it stopped.  A
progress bar is drawn on stderr when it is a terminal.  At the end the
areas, the timings and the machine's load are printed as JSON (and written
with ``--summary PATH``).
"""
from __future__ import annotations

import argparse
import json
import os
import sys
import time

#: The sweeps of the stored campaign: (mu, Ta, K values, refinement levels).
K_MAIN = (0.25, 0.5, 0.75, 1.0, 1.5, 2.0, 2.5, 3.0, 3.5, 4.0, 4.5, 5.0, 6.0, 7.0, 8.0, 9.0, 10.0)
SWEEPS = {
    "main": (0.5, 1.0, K_MAIN, 2),
    "mu": (0.2, 1.0, (0.5, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 10.0), 1),
    "ta": (0.5, 1.5, tuple(1.5 * k for k in (1.0, 2.0, 3.0, 4.0, 6.0, 8.0, 10.0)), 1),
}
#: Halving checks: K values (mu 0.5, Ta 1) and the level-0 checkerboard.
HALVING_K = (2.5, 6.0, 10.0)


def cases_for(names):
    from springgrasp.sim.study import VARIANTS, Case

    out = []
    for name in names:
        if name == "halving":
            for v in VARIANTS:
                if v != "base":
                    out += [Case(0.5, 1.0, K, v, 0, "checker") for K in HALVING_K]
            continue
        mu, Ta, Ks, lev = SWEEPS[name]
        out += [Case(mu, Ta, float(K), "base", lev) for K in Ks]
    return out


def _bar():
    tty = sys.stderr.isatty()
    t0 = time.perf_counter()

    def progress(done: int, total: int, label: str) -> None:
        if not tty:
            return
        frac = done / total if total else 1.0
        n = int(30 * frac)
        el = time.perf_counter() - t0
        sys.stderr.write(f"\r[{'#' * n}{'.' * (30 - n)}] {done}/{total} {label:<10s} {el:6.0f} s")
        sys.stderr.flush()
        if done >= total:
            sys.stderr.write("\n")

    return progress


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--sweeps", nargs="+", default=["main", "mu", "ta", "halving"],
                    choices=["main", "mu", "ta", "halving"])
    ap.add_argument("--records", default=None, help="records file (default: the package data file)")
    ap.add_argument("--summary", default=None, help="also write the run's figures to this JSON file")
    ap.add_argument("--quick", action="store_true", help="a 6 x 6 grid, two K, no refinement (smoke test)")
    a = ap.parse_args(argv)
    try:
        from springgrasp.errors import InvalidParameterError
        from springgrasp.sim.study import Case, default_records_path, run_area_campaign
    except ImportError as exc:  # pragma: no cover
        print(f"error: {exc} (install the 'sim' extra)", file=sys.stderr)
        return 2
    path = a.records or default_records_path()
    kw = {}
    if a.quick:
        cases = [Case(0.5, 1.0, K, "base", 0) for K in (3.0, 6.0)]
        kw = {"n_theta": 6, "n_p": 6}
    else:
        cases = cases_for(a.sweeps)
    load0 = os.getloadavg()
    try:
        out = run_area_campaign(cases, path, workers=a.workers, progress=_bar(), **kw)
    except InvalidParameterError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    load1 = os.getloadavg()
    wall = out["wall_time_s"]
    rep = {"n_cases": len(cases), "n_new": out["n_new"], "n_reused": out["n_reused"], "wall_time_s": wall,
           "sim_cpu_s": out["sim_cpu_s"], "workers": a.workers,
           "sims_per_s_per_core": out["n_new"] / wall / a.workers if wall > 0 and out["n_new"] else None,
           "loadavg_start": load0, "loadavg_end": load1,
           "areas": {tag: {"area": r.area, "std_error": r.std_error, "bound": r.error, "n": r.n_evaluated}
                     for tag, r in out["areas"].items()}}
    print(json.dumps(rep, indent=1))
    if a.summary:
        with open(a.summary, "w", encoding="utf-8") as fh:
            json.dump(rep, fh, indent=1)
    return 0


if __name__ == "__main__":
    sys.exit(main())
