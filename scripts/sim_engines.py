#!/usr/bin/env python
"""The gripper in a second physics engine (pymunk) against MuJoCo: records, throughput and the summary.

Usage::

    python scripts/sim_engines.py --campaign [--workers 2]     # pymunk records (resumable)
    python scripts/sim_engines.py --nodecide [--workers 2]     # pymunk without the early decision
    python scripts/sim_engines.py --throughput OUT [--n 40]     # sims per second per core, both engines
    python scripts/sim_engines.py --link-mass OUT2 [--workers 2]  # links of other masses (pymunk)
    python scripts/sim_engines.py --summary --throughput-file OUT --link-mass-file OUT2 [--notes NOTES.json]
    python scripts/sim_engines.py --end-states   # only the end-state comparison of the stored summary

``--campaign`` simulates with pymunk (``STUDY_PARAMS`` with ``engine="pymunk"``) the curve
``S_sim(K)`` (mu 0.5, Ta 1, levels 1) and the halving checks (the level-0 checkerboard at
K = 2.5, 6, 8 with the time step, the damping or the closing rate halved), appending every
simulation to ``data/records/sim_area_pymunk_records.jsonl``; ``--nodecide`` runs the
level-0 checkerboard at K = 2.5, 4, 6, 8 again until settled (``SimParams.decide = 0``) into
``sim_area_pymunk_nodecide_records.jsonl``.  ``--summary`` compares
its level-0 cells with the stored MuJoCo records (both labelled by
:func:`springgrasp.sim.area.record_label`), takes the areas of both engines at the same refinement
from their records, and writes
``src/springgrasp/data/sim_engines.json`` (read by
:func:`springgrasp.sim.engines.load_engine_comparison`).
"""
from __future__ import annotations

import argparse
import json
import os
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
RECORDS = ROOT / "data" / "records" / "sim_area_pymunk_records.jsonl"
#: pymunk without the early decision (SimParams.decide = 0) on the level-0 checkerboard.
NODECIDE = ROOT / "data" / "records" / "sim_area_pymunk_nodecide_records.jsonl"
NODECIDE_K = (2.5, 4.0, 6.0, 8.0)
SUMMARY = ROOT / "src" / "springgrasp" / "data" / "sim_engines.json"
#: The pymunk curve S_sim(K) (mu 0.5, Ta 1) and its refinement levels.
K_CURVE = (1.0, 2.0, 2.5, 3.0, 4.0, 6.0, 8.0, 10.0)
LEVELS = 1
#: K values of the throughput measurement; the cell-by-cell comparison with MuJoCo takes every K of K_CURVE.
K_THROUGHPUT = (2.5, 3.0, 6.0, 8.0)
HALVING_K = (2.5, 6.0, 8.0)
HALVING = ("timestep/2", "damping/2", "closing_rate/2")
#: The check of the links' mass: K values and mass factors (against the bars of the model).
LINK_MASS_K = (6.0, 8.0)
LINK_MASS_SCALES = (0.25, 4.0)


#: What the investigation of the cells where the engines or the checks disagree found (the runs are
#: described so that they can be repeated; the counts themselves are computed by --summary).
NOTES = [
    "Model: the paper's finger (Table 1) with the linkage as bodies (links a, b; c rigid with the distal "
    "phalanx), pivot joints at O1, O2, M, A and at the b-c joint closing the loop, the spring a rotary spring on "
    "q = phi2 - phi1 (rest angle spring_reference), every joint damped by c, Ta on link a, the distal stop a "
    "rotary limit, the object a circle on a groove along the symmetry line (damped by c along it, 0.1 c in "
    "rotation), friction mu on object contacts only, no restitution, gravity 0; the same initial state, load "
    "ramp, settle / lost / decide rules and outcome classification as with MuJoCo (springgrasp.sim.run).",
    "Links a, b and c have the mass of bars of the phalanges' cross-section (0.064, 0.088, 0.048) instead of "
    "the MJCF's capsules (about 1e-3): with the capsules' masses pymunk's iterative solver leaves the loop open "
    "by 0.1 L within 2 tau (30 or 100 iterations); with the bars it stays below 1e-6 L. Their inertia is "
    "negligible against the damping either way (I / c < 0.04 s, tau = 1 s).",
    "Solver settings chosen before the campaign, not fitted to MuJoCo: collision_slop 1e-4 L; joint and "
    "contact errors decay with contact_timeconst = 5 ms (MuJoCo's solref of the same model); 30 iterations: "
    "on 60 closings (20 random checkerboard cells at K = 2.5, 6, 8) 10, 30 and 60 iterations and 30 with half "
    "the time step gave the same outcome and label everywhere (mean wall time per closing 0.13, 0.15, 0.22, "
    "0.30 s on the shared machine).",
    "Statics at rest (tests/test_sim_pymunk.py): object fixed, mu = 0, a closing that settles in a 4-point "
    "grasp balances the joint torques of Eqs. 8-10: |T2 - F2 p2| = 1e-10 N m, |T1 - F1 p1 - F2 (p2 + L1 cos "
    "theta2)| = 2e-9 N m (MuJoCo, averaged soft contacts: 7e-4 and 4e-6 N m).",
    "Loop closure: during a quasi-static closing the b-c pivot stays closed to < 1e-6 L (5e-8 L in the 3-point "
    "grasp of the tests); an impact of the object on the distal phalanx reopens it for a few steps (3e-5 to "
    "7e-5 L) and it closes again within 10 contact_timeconst. MuJoCo's soft equality constraint opens by "
    "3e-4 to 6e-4 L under the load in the same closings (1.6e-3 L at the impact).",
    "Level 0, K = 8, cell (18, 23): the one label that differs. Both engines settle in a 3-point grasp near "
    "the fingertip, p2 = 1.9795 L (MuJoCo) and 1.9816 L (pymunk), on the two sides of the fingertip threshold "
    "TIP_FRACTION L2 = 1.98 L (theta2 differs by 1.5e-3 rad). Not contact softness: the penetrations are "
    "4e-6 L (MuJoCo) and 3e-5 L (pymunk; 1e-4 L, the slop, at the palm), and the contact forces agree to "
    "0.2 % (palm 1.497 / 1.494 N, distal 1.060 / 1.059 N). The grasp is held by static friction, and a "
    "sticking contact may stop anywhere in the friction band of Eq. 17: where it stops depends on the "
    "transient (MuJoCo's soft elliptic friction cone against pymunk's hard Coulomb law, the links' inertia) "
    "by a few 1e-3 L. The three level-1 differences at K = 8 are the same (3-point face to fingertip, p2 "
    "within 0.006 L of 1.98 L in both).",
    "Level 1, K = 4, cell (29, 46): the one outcome that differs, from the early decision (SimParams.decide). "
    "Both engines start a slow slide of the object along the distal phalanx that accelerates; at t = 4 tau, "
    "the first moment the rule may decide (2 tau after the ramp), the largest joint speed is 1.08e-2 rad/s "
    "with MuJoCo (above the bound of 10 settle speeds, 1e-2) and 8.4e-3 rad/s with pymunk (below it: MuJoCo's "
    "slide runs about 0.2 tau ahead), so pymunk stops there with a 2-point contact while MuJoCo goes on to a "
    "3-point fingertip hold. Run without the early decision, pymunk ends in the same fingertip hold "
    "(theta2 = 1.8705 rad against MuJoCo's 1.8703).",
    "Links' mass (--link-mass, link_mass_check): with links of a quarter of the bars' mass (towards the "
    "MJCF's capsules) the loop opens to 2e-4 L and about a quarter of the checkerboard closings at K = 6 and 8 "
    "that end held on the stop with a distal contact (2-point, in both engines) lose the contact (ejection): "
    "an artefact of the unconverged solver, with few label changes; with four times the mass no outcome "
    "changes and only labels at the fingertip threshold do.",
    "Halving: the time step and the closing rate change no label; halving the damping moves a few 3-point "
    "face contacts at K = 6 and 8 to fingertip holds (no outcome changes), in the same direction as with "
    "MuJoCo: with less damping the inertia of the sliding contact counts more (I / c against tau) and it "
    "slides further before it sticks.",
    "Throughput is measured as CPU time of one process on the same 160 closings (40 random level-0 cells at "
    "K = 2.5, 3, 6, 8) for each engine, one after the other, on 2 cores shared with other work (load average "
    "recorded): wall-clock rates were about 2.3 times lower than the per-core rates.",
    "Not built in pymunk: the four-bar and the tendon finger and the object free to slide along x "
    "(InvalidParameterError naming engine or object_free_x); the MJCF's +-3.1 rad range of the proximal "
    "joint, which no closing reaches, is left out.",
]


def cases():
    from springgrasp.sim.area_campaign import Case

    out = [Case(0.5, 1.0, K, "base", LEVELS) for K in K_CURVE]
    out += [Case(0.5, 1.0, K, v, 0, "checker") for v in HALVING for K in HALVING_K]
    return out


def campaign(workers: int) -> dict:
    from springgrasp.sim.area_campaign import STUDY_PARAMS, run_area_campaign
    from springgrasp.sim.documents import terminal_progress

    load0 = os.getloadavg()
    out = run_area_campaign(cases(), RECORDS, params=STUDY_PARAMS.replace(engine="pymunk"), workers=workers,
                            progress=terminal_progress())
    return {"n_new": out["n_new"], "n_reused": out["n_reused"], "wall_time_s": out["wall_time_s"],
            "sim_cpu_s": out["sim_cpu_s"], "loadavg_start": load0, "loadavg_end": os.getloadavg()}


def nodecide_campaign(workers: int) -> dict:
    """pymunk's checkerboard at NODECIDE_K run until settled, ``hold`` or ``lost`` (no early decision)."""
    from springgrasp.sim.area_campaign import STUDY_PARAMS, Case, run_area_campaign

    load0 = os.getloadavg()
    out = run_area_campaign([Case(0.5, 1.0, K, "base", 0, "checker") for K in NODECIDE_K], NODECIDE,
                            params=STUDY_PARAMS.replace(engine="pymunk", decide=0.0), workers=workers)
    return {"n_new": out["n_new"], "wall_time_s": out["wall_time_s"], "loadavg_start": load0,
            "loadavg_end": os.getloadavg()}


def _link_mass_task(args):
    scale, K, i, j = args
    from springgrasp.sim import pymunk_gripper as pg
    from springgrasp.sim import simulate
    from springgrasp.sim.area import plane_grid
    from springgrasp.sim.area_campaign import STUDY_PARAMS

    bar = pg._bar
    pg._bar = lambda L, t, rho: tuple(scale * x for x in bar(L, t, rho))  # links of scale times the bars' mass
    try:
        r = simulate(*plane_grid().centre(0, i, j), None, K, params=STUDY_PARAMS.replace(engine="pymunk"))
    finally:
        pg._bar = bar
    nan_none = lambda x: None if x != x else x  # noqa: E731
    return scale, K, i, j, {"o": r.outcome, "t2": nan_none(r.theta2), "p2": nan_none(r.p2)}, float(max(r.history["loop_gap"]))


def link_mass_check(workers: int) -> dict:
    """The level-0 checkerboard at K = 6, 8 with links of LINK_MASS_SCALES times the bars' mass, against the records."""
    from concurrent.futures import ProcessPoolExecutor

    from springgrasp.sim.area import record_label
    from springgrasp.sim.area_campaign import Case, read_records, record_key
    from springgrasp.sim.model import theta2_limits

    _, pm = read_records(RECORDS)
    lim = theta2_limits()
    tasks = []
    for K in LINK_MASS_K:
        for key in sorted(pm):
            if key.startswith(Case(0.5, 1.0, K).tag() + "|0|"):
                i, j = (int(x) for x in key.split("|")[-2:])
                if (i + j) % 2 == 0:
                    tasks += [(sc, K, i, j) for sc in LINK_MASS_SCALES]
    with ProcessPoolExecutor(workers) as ex:
        res = list(ex.map(_link_mass_task, tasks, chunksize=4))
    out = {}
    for sc, K, i, j, rec, gap in res:
        base = pm[record_key(Case(0.5, 1.0, K), 0, i, j)]
        o = out.setdefault(f"{sc:g}", {}).setdefault(f"{K:g}", {"n": 0, "label_changed": [], "outcome_changed": [],
                                                                 "max_loop_gap": 0.0})
        o["n"] += 1
        o["max_loop_gap"] = max(o["max_loop_gap"], gap)
        if record_label(rec, lim, 2.0) != record_label(base, lim, 2.0):
            o["label_changed"].append([i, j])
        if rec["o"] != base["o"]:
            o["outcome_changed"].append([i, j])
            t = o.setdefault("outcome_confusion", {})
            t[f"{base['o']}->{rec['o']}"] = t.get(f"{base['o']}->{rec['o']}", 0) + 1
    return out


def throughput(n: int) -> dict:
    """Sims per second per core of both engines on the same ``n`` level-0 cells (one process)."""
    import random

    from springgrasp.sim import simulate
    from springgrasp.sim.area import plane_grid
    from springgrasp.sim.area_campaign import STUDY_PARAMS
    from springgrasp.sim.run import initial_state

    pl = plane_grid()
    cells = [(i, j) for i in range(24) for j in range(24)
             if pl.in_domain(*pl.centre(0, i, j)) and initial_state(*pl.centre(0, i, j), None, 1.5).feasible]
    random.seed(0)
    cells = random.sample(cells, n)
    out = {"n": n, "K": K_THROUGHPUT, "cells": "random level-0 cells (seed 0), each at every K"}
    for eng in ("mujoco", "pymunk"):
        p = STUDY_PARAMS.replace(engine=eng)
        l0, c0, w0 = os.getloadavg(), time.process_time(), time.perf_counter()
        sim_t = 0.0
        for K in K_THROUGHPUT:
            for i, j in cells:
                sim_t += simulate(*pl.centre(0, i, j), None, K, params=p).sim_time
        cpu, wall = time.process_time() - c0, time.perf_counter() - w0
        out[eng] = {"sims": n * len(K_THROUGHPUT), "cpu_s": cpu, "wall_s": wall,
                    "sims_per_cpu_s": n * len(K_THROUGHPUT) / cpu,
                    "simulated_s_per_cpu_s": sim_t / cpu, "loadavg_start": l0, "loadavg_end": os.getloadavg()}
    return out


def _labels(recs, K, variant, cells, lim, L2):
    from springgrasp.sim.area import record_label
    from springgrasp.sim.area_campaign import Case, record_key

    out = {}
    for i, j in cells:
        r = recs.get(record_key(Case(0.5, 1.0, K, variant), 0, i, j))
        if r is not None:
            out[(i, j)] = (r["o"], record_label(r, lim, L2))
    return out


def _areas(path, Ks, params, levels):
    """Areas of the cases from a records file (read from a copy: the file is not touched)."""
    import shutil
    import tempfile

    from springgrasp.sim.area_campaign import Case, campaign_areas

    with tempfile.TemporaryDirectory() as tmp:
        cp = Path(tmp) / "records.jsonl"
        shutil.copy(path, cp)
        cs = [Case(0.5, 1.0, K, "base", levels) for K in Ks]
        ar = campaign_areas(cp, cs, params=params)
    return {K: ar[c.tag()] for K, c in zip(Ks, cs)}


def engine_summary(records, bench, notes, *, K_curve, halving_K, levels) -> dict:
    """The document of ``sim_engines.json`` (see :func:`springgrasp.sim.engines.load_engine_comparison`)."""
    from collections import Counter

    import mujoco
    import pymunk

    from springgrasp.sim.area import AREA_MASKS, plane_grid, record_label
    from springgrasp.sim.area_campaign import STUDY_PARAMS, Case, default_records_path, read_records
    from springgrasp.sim.compare import load_study
    from springgrasp.sim.model import theta2_limits
    from springgrasp.sim.pymunk_gripper import SOLVER
    from springgrasp.sim.run import initial_state

    pl = plane_grid()
    lim, L2 = theta2_limits(), pl.L2
    _, mj = read_records(default_records_path())
    _, pm = read_records(records)
    cells = [(i, j) for i in range(pl.n_theta) for j in range(pl.n_p)
             if pl.in_domain(*pl.centre(0, i, j)) and initial_state(*pl.centre(0, i, j), None, 1.5).feasible]
    agreement = {}
    for K in K_curve:
        a, b = _labels(mj, K, "base", cells, lim, L2), _labels(pm, K, "base", cells, lim, L2)
        both = sorted(set(a) & set(b))
        agreement[f"{K:g}"] = {
            "n": len(both), "missing_mujoco": len(set(cells) - set(a)), "missing_pymunk": len(set(cells) - set(b)),
            "same_outcome": sum(a[c][0] == b[c][0] for c in both),
            "same_label": sum(a[c][1] == b[c][1] for c in both),
            "label_confusion": dict(sorted(Counter(f"{a[c][1]}->{b[c][1]}" for c in both).items())),
            "outcome_confusion": dict(sorted(Counter(f"{a[c][0]}->{b[c][0]}" for c in both).items())),
            "label_differs": [list(c) for c in both if a[c][1] != b[c][1]],
        }
        # the level-1 cells both engines simulated (where both refined: the labels of level 0 agreed around them)
        c = Case(0.5, 1.0, K)
        pre = c.tag() + "|1|"
        both1 = [k for k in pm if k.startswith(pre) and k in mj]
        agreement[f"{K:g}"]["level1"] = {
            "n": len(both1), "same_outcome": sum(pm[k]["o"] == mj[k]["o"] for k in both1),
            "same_label": sum(record_label(pm[k], lim, L2) == record_label(mj[k], lim, L2) for k in both1),
            "differs": {k.split("|", 4)[4]: [mj[k]["o"], record_label(mj[k], lim, L2), pm[k]["o"], record_label(pm[k], lim, L2)]
                        for k in both1 if record_label(pm[k], lim, L2) != record_label(mj[k], lim, L2)
                        or pm[k]["o"] != mj[k]["o"]},
        }
    pm_params = STUDY_PARAMS.replace(engine="pymunk")
    ap = _areas(records, K_curve, pm_params, levels)
    am = _areas(default_records_path(), K_curve, STUDY_PARAMS, levels)
    study = load_study()
    main, study_halving = study["sweeps"]["main"], study.get("halving", {})
    S = {}
    for K in K_curve:
        row = {}
        for eng, ar in (("pymunk", ap[K]), ("mujoco", am[K])):
            row[eng] = {gt: ar.area[gt] for gt in AREA_MASKS} | {f"{gt}_se": ar.std_error[gt] for gt in AREA_MASKS}
            row[eng]["n_evaluated"] = ar.n_evaluated
        if K in main["K"]:
            k = main["K"].index(K)
            row["mujoco_levels2"] = {gt: main["sim"][gt][k] for gt in ("3-point", "4-point") if gt in main["sim"]}
        S[f"{K:g}"] = row
    halving = {}
    for v in HALVING:
        halving[v] = {}
        for K in halving_K:
            chk = [c for c in cells if (c[0] + c[1]) % 2 == 0]
            base, ch = _labels(pm, K, "base", chk, lim, L2), _labels(pm, K, v, chk, lim, L2)
            both = sorted(set(base) & set(ch))
            halving[v][f"{K:g}"] = {"n": len(both), "label_changed": [list(c) for c in both if base[c][1] != ch[c][1]],
                                    "outcome_changed": [list(c) for c in both if base[c][0] != ch[c][0]]}
            mh = study_halving.get(v, {}).get(f"{K:g}")
            if mh is not None:  # MuJoCo's check on the same cells (the stored study)
                halving[v][f"{K:g}"]["mujoco"] = {k: mh[k] for k in ("n", "same_outcome", "same_label")}
    decide = {}
    if NODECIDE.exists():
        _, nd = read_records(NODECIDE)
        for K in NODECIDE_K:
            chk = [c for c in cells if (c[0] + c[1]) % 2 == 0]
            base, full = _labels(pm, K, "base", chk, lim, L2), _labels(nd, K, "base", chk, lim, L2)
            both = sorted(set(base) & set(full))
            decide[f"{K:g}"] = {"n": len(both), "label_changed": [list(c) for c in both if base[c][1] != full[c][1]],
                                "outcome_changed": [list(c) for c in both if base[c][0] != full[c][0]]}
    return {
        "config": {"params": pm_params.to_dict(), "mu": 0.5, "Ta": 1.0, "r_obj": 1.5, "object": "free",
                   "pymunk_solver": SOLVER, "pymunk_version": pymunk.version, "mujoco_version": mujoco.__version__,
                   "K_curve": list(K_curve), "levels": levels,
                   "plane": pl.to_dict(), "records": Path(records).name},
        "agreement": agreement, "S_sim": S, "halving": halving, "decide_check": decide, "throughput": bench or {}, "notes": list(notes),
        "end_states": end_states(records),
    }


def end_states(records=RECORDS) -> dict:
    """The end states of every closing both engines simulated (springgrasp.sim.engines.end_state_comparison)."""
    from springgrasp.sim.area_campaign import default_records_path, read_records
    from springgrasp.sim.engines import end_state_comparison

    _, mj = read_records(default_records_path())
    _, pm = read_records(records)
    return end_state_comparison(mj, pm)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--campaign", action="store_true")
    ap.add_argument("--nodecide", action="store_true", help="pymunk's checkerboard without the early decision")
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--throughput", metavar="OUT")
    ap.add_argument("--link-mass", metavar="OUT", help="the check of the links' mass (JSON)")
    ap.add_argument("--link-mass-file", default=None)
    ap.add_argument("--n", type=int, default=40)
    ap.add_argument("--summary", action="store_true")
    ap.add_argument("--throughput-file", default=None)
    ap.add_argument("--notes", default=None, help="JSON file: a list of notes for the summary (default NOTES)")
    ap.add_argument("--end-states", action="store_true",
                    help="recompute only the end-state comparison of the stored summary from the records")
    a = ap.parse_args(argv)
    if a.end_states:
        doc = json.loads(SUMMARY.read_text(encoding="utf-8"))
        doc["end_states"] = end_states()
        SUMMARY.write_text(json.dumps(doc, indent=1) + "\n", encoding="utf-8")
    if a.campaign:
        print(json.dumps(campaign(a.workers), indent=1))
    if a.nodecide:
        print(json.dumps(nodecide_campaign(a.workers), indent=1))
    if a.throughput:
        Path(a.throughput).write_text(json.dumps(throughput(a.n), indent=1) + "\n", encoding="utf-8")
    if a.link_mass:
        Path(a.link_mass).write_text(json.dumps(link_mass_check(a.workers), indent=1) + "\n", encoding="utf-8")
    if a.summary:
        bench = json.loads(Path(a.throughput_file).read_text()) if a.throughput_file else None
        notes = json.loads(Path(a.notes).read_text()) if a.notes else NOTES
        doc = engine_summary(RECORDS, bench, notes, K_curve=K_CURVE, halving_K=HALVING_K, levels=LEVELS)
        if a.link_mass_file:
            doc["link_mass_check"] = json.loads(Path(a.link_mass_file).read_text())
        SUMMARY.write_text(json.dumps(doc, indent=1) + "\n", encoding="utf-8")
    return 0


if __name__ == "__main__":
    sys.exit(main())
