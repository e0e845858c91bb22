#!/usr/bin/env python
"""Simulate the stability area S_sim(K) of the 3- and 4-point planes (springgrasp.sim.area_campaign) and analyse it (springgrasp.sim.compare).

Usage::

    python scripts/sim_area_campaign.py [--workers 2] [--sweeps main mu ta fixed halving]
                                        [--records PATH] [--quick] [--summary PATH]
    python scripts/sim_area_campaign.py --analyse src/springgrasp/data/sim_area.json --runs SUMMARIES
    python scripts/sim_area_campaign.py --curves src/springgrasp/data/sim_area.json
    python scripts/sim_area_campaign.py --throughput OUT [--workers N]

Every simulation is appended to the records file (JSON lines, default the
repository's ``data/records/sim_area_records.jsonl``) as soon as it finishes; running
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

from springgrasp.sim.conditions import K_FIXED, K_REFERENCE

#: The sweeps of the stored campaign: (mu, Ta, K values, refinement levels).
K_MAIN = K_REFERENCE
SWEEPS = {
    "main": (0.5, 1.0, K_MAIN, 2, "base"),
    "mu": (0.2, 1.0, (0.5, 1.0, 2.0, 3.0, 4.0, 4.5, 5.0, 5.5, 6.0, 7.0, 8.0, 10.0), 1, "base"),
    "ta": (0.5, 1.5, tuple(1.5 * k for k in (1.0, 2.0, 3.0, 4.0, 6.0, 8.0, 10.0)), 1, "base"),
    "fixed": (0.5, 1.0, K_FIXED, 1, "fixed_object"),
}
#: Halving checks: K values (mu 0.5, Ta 1) and the level-0 checkerboard.
HALVING_K = (2.5, 6.0, 8.0, 10.0)
#: Recorded closings for the animations: (category, mu, K, variant, level-0 cell i, j) of the campaign.
#: With mu = 0.5 no state of the plane ejects; at mu = 0.2 the straight finger squeezes the object out.
EXAMPLES = (("stable 3-point grasp", 0.5, 6.0, "base", 15, 20),
            ("held by the fingertip (p2 = L2)", 0.5, 10.0, "base", 15, 20),
            ("release: the spring opens the distal phalanx onto its stop", 0.5, 1.0, "base", 10, 20),
            ("ejection", 0.2, 3.0, "base", 1, 14))


def cases_for(names):
    from springgrasp.sim.area_campaign import VARIANTS, Case

    out = []
    for name in names:
        if name == "halving":
            for v in VARIANTS:
                if v not in ("base", "fixed_object"):
                    out += [Case(0.5, 1.0, K, v, 0, "checker") for K in HALVING_K]
            continue
        mu, Ta, Ks, lev, var = SWEEPS[name]
        out += [Case(mu, Ta, float(K), var, lev) for K in Ks]
    return out


def add_curves(sw):
    """The analytic curves of a sweep (``analytic``) and their comparison with its ``S_sim`` (``compare``)."""
    from springgrasp.sim.compare import METRICS, analytic_curves, compare_curves

    sw["analytic"] = analytic_curves(None, sw["K"], sw["Ta"], sw["mu"], object_mode=sw["object_mode"])
    sw["compare"] = {gt: compare_curves(sw["K"], sw["sim"][gt], {m: sw["analytic"][gt.split("+")[0]][m] for m in METRICS})
                     for gt in ("3-point", "4-point", "3-point+tip", "4-point+tip")}


def recompute_curves(path):
    """Recompute the analytic curves and comparisons of an analysed document in place
    (nothing is simulated; the simulated areas are kept)."""
    from springgrasp.sim.compare import load_study

    doc = load_study(path)
    for name, sw in doc["sweeps"].items():
        add_curves(sw)
        print(f"sweep {name}: curves done", file=sys.stderr)
    write_document(doc, path)
    print(f"wrote {path}", file=sys.stderr)


def write_document(doc, path):
    from springgrasp._json import write

    write(path, doc)


def analyse(records, runs, out_path, bench=(), rerun=None):
    """Areas, analytic curves, comparison, K/Ta test and halving checks -> one JSON document."""
    import math

    import numpy as np

    from springgrasp.sim.model import theta2_limits
    from springgrasp.sim.area import outcome_kind, record_label
    from springgrasp.sim.area_campaign import VARIANTS, Case, campaign_areas, read_records
    from springgrasp.sim.compare import METRICS

    header, recs = read_records(records)
    lim = theta2_limits()
    doc = {"config": {"plane": header["plane"], "params": header["params"], "r_obj": header["r_obj"],
                      "sweeps": {k: {"mu": v[0], "Ta": v[1], "K": list(v[2]), "levels": v[3], "variant": v[4]}
                                 for k, v in SWEEPS.items()},
                      "halving_K": list(HALVING_K), "variants": {k: v for k, v in VARIANTS.items() if k not in ("base", "fixed_object")},
                      "metrics": list(METRICS)},
           "sweeps": {}, "runs": runs, "throughput": list(bench), "rerun": rerun}
    tot = {"n_records": len(recs), "sim_cpu_s": float(sum(r["w"] for r in recs.values()))}
    doc["records"] = tot
    for name, (mu, Ta, Ks, lev, var) in SWEEPS.items():
        cases = [Case(mu, Ta, float(K), var, lev) for K in Ks]
        omode = "fixed" if VARIANTS[var].get("fixed_object") else "free"
        try:
            areas = campaign_areas(records, cases)
        except Exception as exc:  # noqa: BLE001 - a sweep not simulated yet
            print(f"sweep {name}: {exc}", file=sys.stderr)
            continue
        sw = {"mu": mu, "Ta": Ta, "object_mode": omode, "K": [float(k) for k in Ks], "K_over_Ta": [float(k) / Ta for k in Ks], "sim": {},
              "n_sims": [], "outcomes": []}
        for c in cases:
            rs = [r for k, r in recs.items() if k.startswith(c.tag() + "|")]
            sw["n_sims"].append(len(rs))
            cnt = {}
            for r in rs:
                kind = outcome_kind(r, lim, header["plane"]["L2"])
                cnt[kind] = cnt.get(kind, 0) + 1
            sw["outcomes"].append(cnt)
        for gt in ("3-point", "4-point", "3-point+tip", "4-point+tip"):
            sw["sim"][gt] = [areas[c.tag()].area[gt] for c in cases]
            sw["sim"][gt + "_se"] = [areas[c.tag()].std_error[gt] for c in cases]
            sw["sim"][gt + "_bound"] = [areas[c.tag()].error[gt] for c in cases]
        add_curves(sw)
        doc["sweeps"][name] = sw
        print(f"sweep {name}: done", file=sys.stderr)
    # K / Ta only?  the Ta sweep against the main sweep at equal K / Ta
    if "main" in doc["sweeps"] and "ta" in doc["sweeps"]:
        m, t = doc["sweeps"]["main"], doc["sweeps"]["ta"]
        rows = []
        for i, k in enumerate(t["K_over_Ta"]):
            j = int(np.argmin(np.abs(np.asarray(m["K_over_Ta"]) - k)))
            if abs(m["K_over_Ta"][j] - k) > 1e-9:
                continue
            row = {"K_over_Ta": k}
            for gt in ("3-point", "4-point", "3-point+tip"):
                a, b = m["sim"][gt][j], t["sim"][gt][i]
                se = math.hypot(m["sim"][gt + "_se"][j], t["sim"][gt + "_se"][i])
                row[gt] = {"S_main": a, "S_ta": b, "diff": b - a, "se": se}
            rows.append(row)
        doc["k_over_ta"] = rows
    # halving: variant labels on the checkerboard against the base labels of the same cells
    hv = {}
    for v in VARIANTS:
        if v in ("base", "fixed_object"):
            continue
        hv[v] = {}
        for K in HALVING_K:
            base_tag = Case(0.5, 1.0, float(K), "base").tag()
            var_tag = Case(0.5, 1.0, float(K), v, 0, "checker").tag()
            n = same_o = same_l = 0
            changed = []
            area = {side: {"3-point": 0.0, "4-point": 0.0, "3-point+tip": 0.0, "4-point+tip": 0.0}
                    for side in ("base", "variant")}
            for key, r in recs.items():
                if not key.startswith(var_tag + "|"):
                    continue
                cell = key[len(var_tag) + 1:]
                rb = recs.get(base_tag + "|" + cell)
                if rb is None:
                    continue
                lb = record_label(rb, lim, header["plane"]["L2"])
                lv = record_label(r, lim, header["plane"]["L2"])
                n += 1
                same_o += rb["o"] == r["o"]
                same_l += lb == lv
                for gt, bit in (("3-point", 1), ("4-point", 2), ("3-point+tip", 5), ("4-point+tip", 10)):
                    area["base"][gt] += bool(lb & bit)
                    area["variant"][gt] += bool(lv & bit)
                if lb != lv:
                    changed.append({"cell": cell, "base": rb["o"], "variant": r["o"]})
            cell_a = (header["plane"]["theta_top"] - header["plane"]["theta_lo"]) / header["plane"]["n_theta"] / header["plane"]["n_p"]
            for side in area.values():
                for gt in side:
                    side[gt] *= 2 * cell_a  # a checkerboard cell stands for two
            hv[v][f"{K:g}"] = {"n": n, "same_outcome": same_o, "same_label": same_l, "changed_labels": changed,
                               "area_checker": area}
    doc["halving"] = hv
    # recorded closings for the animations
    from springgrasp.sim.run import simulate
    from springgrasp.sim.model import SimParams

    doc["examples"] = []
    base_p = SimParams(**header["params"])
    L2 = header["plane"]["L2"]
    from springgrasp.sim.area import PlaneGrid

    plane = PlaneGrid(**header["plane"])
    for cat, mu_e, K, v, i, j in EXAMPLES:
        th, p2 = plane.centre(0, i, j)
        r = simulate(th, p2, None, K=K, Ta=1.0, mu=mu_e, r_obj=header["r_obj"],
                     params=base_p.replace(**VARIANTS[v]), record_every=10)  # as the campaign: the same run
        stored = recs.get(Case(mu_e, 1.0, K, v).tag() + f"|0|{i}|{j}")
        hist = {k: [None if not math.isfinite(x) else float(f"{x:.5g}") for x in vals] for k, vals in r.history.items()}
        doc["examples"].append({"category": cat, "mu": mu_e, "K": K, "theta2_deg": math.degrees(th), "p2_frac": p2 / L2,
                                "variant": v, "outcome": r.outcome, "stored_outcome": None if stored is None else stored["o"],
                                "L2": L2, "history": hist,
                                "title": (f"{cat}: mu = {mu_e:g}, K = {K:g} N m/rad, start theta2 = {math.degrees(th):.1f} deg, "
                                          f"p2/L2 = {p2 / L2:.3f}; ends {r.outcome}, theta2 = {math.degrees(r.theta2):.1f} deg"
                                          + ("" if not math.isfinite(r.p2) else f", p2/L2 = {r.p2 / L2:.2f}"))})
    write_document(doc, out_path)
    print(f"wrote {out_path}", file=sys.stderr)
    return doc


def _bar():
    from springgrasp.sim.documents import terminal_progress

    return terminal_progress()


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--workers", type=int, default=2, help="processes of the local pool (the default executor)")
    ap.add_argument("--scheduler", default=None, metavar="ADDRESS",
                    help="run the closings on the Dask cluster at ADDRESS (e.g. tcp://127.0.0.1:8786; "
                         "the records are the same as the local pool's)")
    ap.add_argument("--sweeps", nargs="+", default=["main", "mu", "ta", "fixed", "halving"],
                    choices=["main", "mu", "ta", "halving", "fixed"])
    ap.add_argument("--records", default=None, help="records file (default: the package data file)")
    ap.add_argument("--summary", default=None, help="also write the run's figures to this JSON file")
    ap.add_argument("--quick", action="store_true", help="a 6 x 6 grid, two K, no refinement (smoke test)")
    ap.add_argument("--analyse", metavar="OUT", default=None,
                    help="do not simulate: write the areas, analytic curves and comparison of the records to OUT")
    ap.add_argument("--curves", metavar="DOC", default=None,
                    help="do not simulate: recompute the analytic curves and comparisons of the analysed document DOC in place")
    ap.add_argument("--runs", nargs="*", default=[], help="with --analyse: run summaries (--summary files) to store")
    ap.add_argument("--bench", nargs="*", default=[], help="with --analyse: throughput measurements (JSON) to store")
    ap.add_argument("--rerun", default=None, help="with --analyse: summary (JSON) of a from-scratch rerun to store")
    ap.add_argument("--throughput", metavar="OUT", default=None,
                    help="measure simulations per second: the level-0 cells at K = 3 and 6 (mu 0.5, Ta 1) "
                         "with --workers workers into a scratch records file; write the result to OUT")
    a = ap.parse_args(argv)
    if a.curves:
        recompute_curves(a.curves)
        return 0
    if a.throughput:
        import tempfile

        from springgrasp.sim.area_campaign import Case, run_area_campaign

        with tempfile.TemporaryDirectory() as tmp:
            l0 = os.getloadavg()
            out = run_area_campaign([Case(0.5, 1.0, 6.0, "base", 0), Case(0.5, 1.0, 3.0, "base", 0)],
                                    os.path.join(tmp, "r.jsonl"), workers=a.workers)
        res = {"workers": a.workers, "n": out["n_new"], "wall_s": out["wall_time_s"],
               "sims_per_s_per_core": out["n_new"] / out["wall_time_s"] / a.workers,
               "loadavg_start": l0, "loadavg_end": os.getloadavg()}
        print(json.dumps(res))
        with open(a.throughput, "w", encoding="utf-8") as fh:
            json.dump(res, fh)
        return 0
    if a.analyse:
        from springgrasp.sim.area_campaign import default_records_path as _drp

        runs = {}
        for f in a.runs:
            with open(f, encoding="utf-8") as fh:
                r = json.load(fh)
            r.pop("areas", None)
            runs[os.path.basename(f)] = r
        bench = []
        for f in a.bench:
            with open(f, encoding="utf-8") as fh:
                bench.append(json.load(fh))
        rerun = None
        if a.rerun:
            with open(a.rerun, encoding="utf-8") as fh:
                rerun = json.load(fh)
        analyse(a.records or _drp(), runs, a.analyse, bench, rerun)
        return 0
    try:
        from springgrasp.errors import InvalidParameterError
        from springgrasp.sim.area_campaign import Case, default_records_path, run_area_campaign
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
    client = None
    if a.scheduler:
        from distributed import Client

        client = Client(a.scheduler)
        kw["executor"] = client.get_executor()
    try:
        out = run_area_campaign(cases, path, workers=a.workers, progress=_bar(), **kw)
    except InvalidParameterError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    finally:
        if client is not None:
            client.close()
    load1 = os.getloadavg()
    wall = out["wall_time_s"]
    rep = {"n_cases": len(cases), "n_new": out["n_new"], "n_reused": out["n_reused"], "wall_time_s": wall,
           "sim_cpu_s": out["sim_cpu_s"], "workers": a.workers, "scheduler": a.scheduler,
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
