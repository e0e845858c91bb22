#!/usr/bin/env python
"""The palm-aware metric against the stored simulated areas: S_palm(K) beside S_sim(K).

For every stored sweep of S_sim of the 3-point plane (the paper's finger: each condition of
``data/sim_conditions.json`` and the mu and Ta sweeps of ``data/sim_area.json``; the classic
four-bar: ``data/sim_area_fourbar.json``) the
palm-aware area (``springgrasp.stability.palm_motion``, the design's cells: 80 x 40 split
twice) is evaluated at the sweep's K with the condition's finger, friction, motor torque,
object radius and fingertip threshold.  A sweep on a curve of starts (the object on the palm,
or touching both phalanges) is compared as a measure along the curve, the starts of
``springgrasp.sim.start_curves``.  The document (``data/palm_metric.json``) gives, per sweep:

* ``S_palm`` and ``S_sim`` [rad] per K, their Spearman rank correlation (None if either is
  constant);
* ``K_best_palm``: the sweep's K of the largest ``S_palm`` (of equal areas the middle one), with
  ``S_sim`` there and its ``fraction_of_best`` (``S_sim(K) / max S_sim``);
* ``design``: ``springgrasp.design.design(..., metric="palm")`` at the sweep's conditions,
  its 3-point ``K_opt`` (over the K range of Eq. 11, the object held in space) and ``K_peak``
  (also over the wide sweep), and, since the simulation was run only at the sweep's K, the
  ``fraction_of_best`` of the sweep's K on either side of each (``bracket``);
* ``palm_range``: the argmax of ``S_palm`` over the 3-point range with the object on the palm
  (``springgrasp.stiffness.k_ranges(..., setup="palm")``, 201 points) and its bracket;
* ``applies``: False where the simulated set-up is not the metric's (the object held in space);
* ``rest_offset`` (the reference and the four-bar): per K, the quantiles of the motion's rest
  ``p2`` minus the simulated end ``p2`` [L2] over the closings both end on the palm;
* ``picks_simulated`` (the reference and the four-bar): ``S_sim`` simulated at the picks by
  ``scripts/palm_design_closings.py`` (its records in ``data/records/sim_palm_design*_records.jsonl``).

Usage::

    python scripts/palm_metric_comparison.py          # writes data/palm_metric.json and prints a table
"""
from __future__ import annotations

import json
import math
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

import numpy as np

DATA = Path(__file__).resolve().parents[1] / "src" / "springgrasp" / "data"
OUT = DATA / "palm_metric.json"


def _spearman(a, b):
    from scipy.stats import spearmanr

    a, b = np.asarray(a, float), np.asarray(b, float)
    if np.ptp(a) == 0 or np.ptp(b) == 0:
        return None
    return float(spearmanr(a, b).statistic)


def _best(K, S):
    from springgrasp.design import _best

    return _best(np.asarray(K, float), np.asarray(S, float))


def _bracket(K, S_sim, k):
    """The fraction of the best ``S_sim`` at the sweep's K on either side of ``k`` (one if ``k`` is in the sweep)."""
    K = np.asarray(K, float)
    S = np.asarray(S_sim, float)
    top = S.max()
    if not (math.isfinite(k) and top > 0):
        return None
    if not K.min() <= k <= K.max():
        return None  # outside the sweep
    hit = np.flatnonzero(np.isclose(K, k, rtol=0, atol=1e-9))
    idx = hit.tolist() if hit.size else [int(np.searchsorted(K, k)) - 1, int(np.searchsorted(K, k))]
    return [{"K": float(K[i]), "S_sim": float(S[i]), "fraction_of_best": float(S[i] / top)} for i in idx]


def palm_picks(g, Ta=1.0, mu=0.5, r=1.5, tip=0.99):
    """The palm-aware metric's 3-point picks at these conditions: the design's ``K_opt`` and the
    best of ``S_palm`` over the 3-point range with the object on the palm (201 points)."""
    from springgrasp.design import design
    from springgrasp.stability.palm_motion import area_grid_palm
    from springgrasp.stiffness import k_ranges

    out = [design(g, Ta, mu, r, metric="palm").grasp_types["3-point"].K_opt]
    pr = k_ranges(g, Ta, mu, r, setup="palm")["3-point"]
    if bool(pr.feasible):
        Ks = np.linspace(max(0.0, float(pr.K_min)), float(pr.K_max), 201)
        out.append(float(Ks[_best(Ks, area_grid_palm(_plane(g, mu, r), Ks / Ta, tip_fraction=tip))]))
    return [float(k) for k in out if math.isfinite(k)]


def _plane(g, mu, r):
    from springgrasp.stability import GraspPlane

    return GraspPlane(g, "3-point", mu, r)


def _design_entry(g, Ta, mu, r, K, S_sim, tip):
    from springgrasp.design import design
    from springgrasp.stability.palm_motion import area_grid_palm
    from springgrasp.stiffness import k_ranges

    d = design(g, Ta, mu, r, metric="palm").grasp_types["3-point"]
    out = {"K_opt": d.K_opt, "S_palm_at_K_opt": d.S_max, "K_range": list(d.K_search), "K_opt_step": d.K_opt_step,
           "K_opt_bracket": _bracket(K, S_sim, d.K_opt), "K_peak": d.K_peak, "K_peak_bracket": _bracket(K, S_sim, d.K_peak)}
    pr = k_ranges(g, Ta, mu, r, setup="palm")["3-point"]
    if bool(pr.feasible):
        lo, hi = max(0.0, float(pr.K_min)), float(pr.K_max)
        Ks = np.linspace(lo, hi, 201)
        Sp = area_grid_palm(_plane(g, mu, r), Ks / Ta, tip_fraction=tip)
        i = _best(Ks, Sp)
        pal = {"K_range": [lo, hi], "K_best": float(Ks[i]), "S_palm": float(Sp[i]),
               "bracket": _bracket(K, S_sim, float(Ks[i]))}
    else:
        pal = {"K_range": None, "K_best": None, "S_palm": None, "bracket": None}
    return out, pal


def _entry(name, label, finger, g, Ta, mu, r, tip, K, S_sim, S_palm, applies, kind):
    K = [float(k) for k in K]
    i = _best(K, S_palm)
    top = max(S_sim)
    e = {"name": name, "label": label, "finger": finger, "kind": kind, "applies": applies, "Ta": Ta, "mu": mu,
         "r_obj": r, "tip_fraction": tip, "K": K, "S_sim": [float(s) for s in S_sim],
         "S_palm": [float(s) for s in S_palm], "spearman": _spearman(S_palm, S_sim),
         "K_best_palm": K[i], "S_sim_at_K_best_palm": float(S_sim[i]),
         "fraction_of_best": float(S_sim[i] / top) if top > 0 else None,
         "K_best_sim": K[int(np.argmax(S_sim))] if top > 0 else None}
    if kind == "plane" and applies:
        e["design"], e["palm_range"] = _design_entry(g, Ta, mu, r, K, S_sim, tip)
    return e


def _curve_palm(setup, g, r, mu, Ta, K, tip, n):
    from springgrasp.sim.start_curves import start_curve
    from springgrasp.stability.palm_motion import PALM_GRASP, palm_outcomes

    cur = start_curve(setup, g, r, n=n)
    ok = cur.feasible
    o = palm_outcomes(_plane(g, mu, r), cur.theta2[ok], cur.p2[ok], np.asarray(K, float) / Ta, tip_fraction=tip)
    return (o == PALM_GRASP).sum(axis=1) * cur.width


def measured_picks(finger, K_sim_best):
    """S_sim at the palm-aware picks simulated by ``scripts/palm_design_closings.py`` (if its records
    exist): ``[{"K", "S_sim", "S_sim_se", "fraction_of_best"}]``, the fraction of the stored sweep's best."""
    import springgrasp as sg
    from springgrasp.sim.area_campaign import Case, campaign_areas, read_records

    from palm_design_closings import LEVELS, RECORDS

    path = RECORDS[finger]
    if not path.exists():
        return None
    _, recs = read_records(path)
    Ks = sorted({float(key.split("|")[2][2:]) for key in recs})
    g = sg.FourBarFinger() if finger == "four-bar" else None
    cases = [Case(0.5, 1.0, K, "base", LEVELS[finger]) for K in Ks]
    try:
        areas = campaign_areas(path, cases, geometry=g, r_obj=1.5)
    except Exception as exc:  # an unfinished campaign
        return [{"unfinished": str(exc)}]
    return [{"K": c.K, "S_sim": areas[c.tag()].area["3-point"], "S_sim_se": areas[c.tag()].std_error["3-point"],
             "fraction_of_best": areas[c.tag()].area["3-point"] / K_sim_best} for c in cases]


def rest_offsets(records, g, mu=0.5, Ta=1.0):
    """Per K of a records file (level >= 0 cells, variant ``base``): over the closings that end in
    a 3-point grasp in the simulation and land on the palm in the motion, the quantiles (10, 50,
    90 %) of the motion's rest ``p2`` minus the simulated end ``p2``, in units of L2 (negative:
    the simulated contact slid further towards the tip)."""
    from springgrasp.sim.area import plane_grid
    from springgrasp.sim.area_campaign import read_records
    from springgrasp.stability import palm_motion as pm

    from springgrasp._stored import stored_path

    head, recs = read_records(stored_path(records))
    r = head["r_obj"]
    grid = plane_grid(g, mu, r, n_theta=head["plane"]["n_theta"], n_p=head["plane"]["n_p"])
    plane = _plane(g, mu, r)
    cur = pm.palm_curve(plane)
    by = {}
    for key, d in recs.items():
        pa = key.split("|")
        lev = int(pa[4])
        if (pa[0], pa[1], pa[3]) != (f"mu={mu}", f"Ta={Ta}", "base") or lev < 0 or d["o"] != "3-point":
            continue
        by.setdefault(float(pa[2][2:]), []).append((grid.centre(lev, int(pa[5]), int(pa[6])), d["p2"]))
    out = {}
    for K, rows in sorted(by.items()):
        t = np.array([x[0][0] for x in rows])
        p = np.array([x[0][1] for x in rows])
        sim_p2 = np.array([x[1] for x in rows])
        st = pm._starts(plane, t, p, mu)
        end, _ = pm._palm_walk(cur, np.array([K / Ta]), mu, plane.L1, plane.L2)
        e = np.where(st.land >= 0, end[0, np.maximum(st.land, 0)], cur.theta2.size)
        ok = e < cur.theta2.size
        if ok.any():
            d = (cur.p2[e[ok]] - sim_p2[ok]) / plane.L2
            out[repr(K)] = {"n": int(ok.sum()), "quantiles_10_50_90": [float(v) for v in np.percentile(d, [10, 50, 90])]}
    return out


def build():
    import springgrasp as sg
    from springgrasp.sim.conditions import GROUPS, N_CURVE, conditions

    docs = []
    cond = json.loads((DATA / "sim_conditions.json").read_text())["conditions"]
    defs = conditions()
    for name, c in cond.items():
        cd = defs[name]
        grp = GROUPS[cd.group]
        g, r = grp.finger(), grp.r_obj
        S_sim = c["sim"]["3-point"]
        if c["setup"] == "plane":
            S_palm = _area(g, cd.mu, r, np.asarray(c["K"], float) / cd.Ta, cd.tip)
            kind = "plane"
        else:
            S_palm = _curve_palm(c["setup"], g, r, cd.mu, cd.Ta, c["K"], cd.tip, N_CURVE)
            kind = f"curve: {c['setup']}"
        applies = cd.variant != "fixed_object"
        docs.append(_entry(name, c["label"], "paper", g, cd.Ta, cd.mu, r, cd.tip, c["K"], S_sim, S_palm, applies, kind))
    study = json.loads((DATA / "sim_area.json").read_text())
    for name in ("mu", "ta"):  # the reference's other sweeps (sim_area_records.jsonl)
        sw = study["sweeps"][name]
        r = study["config"]["r_obj"]
        S_palm = _area(None, sw["mu"], r, np.asarray(sw["K"], float) / sw["Ta"], 0.99)
        docs.append(_entry(f"sweep {name}", f"MuJoCo, object free, r_obj {r:g}, mu {sw['mu']:g}, Ta {sw['Ta']:g} N m",
                           "paper", None, sw["Ta"], sw["mu"], r, 0.99, sw["K"], sw["sim"]["3-point"], S_palm, True,
                           "plane"))
    fb = json.loads((DATA / "sim_area_fourbar.json").read_text())
    g = sg.FourBarFinger(**{k: v for k, v in fb["finger"].items() if k != "type"})
    S_palm = _area(g, fb["mu"], fb["r_obj"], np.asarray(fb["K"], float) / fb["Ta"], 0.99)
    docs.append(_entry("four-bar", "the classic four-bar finger, MuJoCo, object free, r_obj 1.5", "four-bar", g, fb["Ta"],
                       fb["mu"], fb["r_obj"], 0.99, fb["K"], fb["sim"]["3-point"], S_palm, True, "plane"))
    for e, finger in ((docs[0], "paper"), (docs[-1], "four-bar")):
        e["picks_simulated"] = measured_picks(finger, max(e["S_sim"]))
    docs[0]["rest_offset"] = rest_offsets("sim_area_records.jsonl", sg.TABLE1)
    docs[-1]["rest_offset"] = rest_offsets("sim_area_fourbar_records.jsonl", g)
    return {"_about": "The palm-aware metric (springgrasp.stability.palm_motion, metric='palm') against the stored "
                      "simulated areas S_sim of the 3-point plane; written by scripts/palm_metric_comparison.py",
            "cells": {"n_theta": 80, "n_p": 40, "levels": 2}, "sweeps": docs}


def _area(g, mu, r, k, tip):
    from springgrasp.stability.palm_motion import area_grid_palm

    return area_grid_palm(_plane(g, mu, r), k, tip_fraction=tip)


def _f(x, fmt="{:.3f}"):
    return "-" if x is None else fmt.format(x)


def main():
    from springgrasp._json import write

    doc = build()
    write(OUT, doc)
    print(f"{'sweep':16s} {'Spearman':>8s} {'K_best':>7s} {'frac':>6s} {'K_opt':>7s} {'bracket':>11s} {'K_palm':>7s} {'bracket':>11s}")
    for e in doc["sweeps"]:
        d = e.get("design", {})
        pr = e.get("palm_range", {})
        br = lambda b: "-" if not b else "/".join(f"{x['fraction_of_best']:.3f}" for x in b)  # noqa: E731
        print(f"{e['name']:16s} {_f(e['spearman']):>8s} {e['K_best_palm']:7.3g} {_f(e['fraction_of_best']):>6s} "
              f"{_f(d.get('K_opt'), '{:.4g}'):>7s} {br(d.get('K_opt_bracket')):>11s} "
              f"{_f(pr.get('K_best'), '{:.4g}'):>7s} {br(pr.get('bracket')):>11s}"
              + ("" if e["applies"] else "  (set-up not the metric's)"))
        for m in e.get("picks_simulated") or []:
            print(f"{'':16s} simulated at K = {m['K']:.4g}: S_sim = {m['S_sim']:.4f} +- {m['S_sim_se']:.4f},"
                  f" fraction of the sweep's best {m['fraction_of_best']:.3f}" if "K" in m else f"{'':16s} {m}")


if __name__ == "__main__":
    main()
