#!/usr/bin/env python
"""The gripper in a second physics engine (pymunk) against MuJoCo: records, throughput and the summary.

Usage::

    python scripts/sim_engines.py --campaign [--workers 2]     # pymunk records (resumable)
    python scripts/sim_engines.py --throughput OUT [--n 40]     # sims per second per core, both engines
    python scripts/sim_engines.py --summary [--throughput-file OUT] [--notes NOTES.json]

``--campaign`` simulates with pymunk (``STUDY_PARAMS`` with ``engine="pymunk"``) the curve
``S_sim(K)`` (mu 0.5, Ta 1, levels 1) and the halving checks (the level-0 checkerboard at
K = 2.5, 6, 8 with the time step, the damping or the closing rate halved), appending every
simulation to ``src/springgrasp/data/sim_area_pymunk_records.jsonl``.  ``--summary`` compares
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
RECORDS = ROOT / "src" / "springgrasp" / "data" / "sim_area_pymunk_records.jsonl"
SUMMARY = ROOT / "src" / "springgrasp" / "data" / "sim_engines.json"
#: The pymunk curve S_sim(K) (mu 0.5, Ta 1) and its refinement levels.
K_CURVE = (1.0, 2.0, 2.5, 3.0, 4.0, 6.0, 8.0, 10.0)
LEVELS = 1
#: K values of the cell-by-cell comparison with MuJoCo (level 0) and of the halving checks.
K_COMPARE = (2.5, 3.0, 6.0, 8.0)
HALVING_K = (2.5, 6.0, 8.0)
HALVING = ("timestep/2", "damping/2", "closing_rate/2")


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
    out = {"n": n, "K": K_COMPARE, "cells": "random level-0 cells (seed 0), each at every K"}
    for eng in ("mujoco", "pymunk"):
        p = STUDY_PARAMS.replace(engine=eng)
        l0, c0, w0 = os.getloadavg(), time.process_time(), time.perf_counter()
        sim_t = 0.0
        for K in K_COMPARE:
            for i, j in cells:
                sim_t += simulate(*pl.centre(0, i, j), None, K, params=p).sim_time
        cpu, wall = time.process_time() - c0, time.perf_counter() - w0
        out[eng] = {"sims": n * len(K_COMPARE), "cpu_s": cpu, "wall_s": wall, "sims_per_cpu_s": n * len(K_COMPARE) / cpu,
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


def engine_summary(records, bench, notes, *, K_curve, K_compare, halving_K, levels) -> dict:
    """The document of ``sim_engines.json`` (see :func:`springgrasp.sim.engines.load_engine_comparison`)."""
    from collections import Counter

    import mujoco
    import pymunk

    from springgrasp.sim.area import AREA_MASKS, plane_grid
    from springgrasp.sim.area_campaign import STUDY_PARAMS, default_records_path, read_records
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
    for K in K_compare:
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
    pm_params = STUDY_PARAMS.replace(engine="pymunk")
    ap = _areas(records, K_curve, pm_params, levels)
    am = _areas(default_records_path(), K_curve, STUDY_PARAMS, levels)
    main = load_study()["sweeps"]["main"]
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
    return {
        "config": {"params": pm_params.to_dict(), "mu": 0.5, "Ta": 1.0, "r_obj": 1.5, "object": "free",
                   "pymunk_solver": SOLVER, "pymunk_version": pymunk.version, "mujoco_version": mujoco.__version__,
                   "K_curve": list(K_curve), "K_compare": list(K_compare), "levels": levels,
                   "plane": pl.to_dict(), "records": Path(records).name},
        "agreement": agreement, "S_sim": S, "halving": halving, "throughput": bench or {}, "notes": list(notes),
    }


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--campaign", action="store_true")
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--throughput", metavar="OUT")
    ap.add_argument("--n", type=int, default=40)
    ap.add_argument("--summary", action="store_true")
    ap.add_argument("--throughput-file", default=None)
    ap.add_argument("--notes", default=None, help="JSON file: a list of notes for the summary")
    a = ap.parse_args(argv)
    if a.campaign:
        print(json.dumps(campaign(a.workers), indent=1))
    if a.throughput:
        Path(a.throughput).write_text(json.dumps(throughput(a.n), indent=1) + "\n", encoding="utf-8")
    if a.summary:
        bench = json.loads(Path(a.throughput_file).read_text()) if a.throughput_file else None
        notes = json.loads(Path(a.notes).read_text()) if a.notes else []
        doc = engine_summary(RECORDS, bench, notes, K_curve=K_CURVE, K_compare=K_COMPARE, halving_K=HALVING_K,
                             levels=LEVELS)
        SUMMARY.write_text(json.dumps(doc, indent=1) + "\n", encoding="utf-8")
    return 0


if __name__ == "__main__":
    sys.exit(main())
