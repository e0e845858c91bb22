#!/usr/bin/env python
"""Simulate S_sim(K) of the four-bar and the tendon finger under three set-ups and compare it with the metrics.

The same campaign as the paper's finger's main sweep (springgrasp.sim.area_campaign: a 24 x 24 grid
of the 3-point plane, cells whose label differs from a neighbour's refined once, mu = 0.5, Ta = 1 N m,
r_obj = 1.5) for

* ``--finger four-bar``: ``springgrasp.FourBarFinger()`` (Table 1's linkage with d = 0, the torsion
  spring at the distal joint, rest angle 180 deg);
* ``--finger tendon``: ``springgrasp.TendonFinger(r1=0.3, r2=0.15)`` (the fingers chapter's tendon
  finger: pulleys of 0.3 L and 0.15 L, the spring at the distal joint, rest angle 0);

under the set-ups (``--setup``, several allowed)

* ``free``: the object free on the symmetry line, starting where Eq. (20) puts it (the plane);
* ``fixed``: the object held in space (the paper's assumption, Eq. 18; the plane);
* ``palm``: the object resting on the palm with the distal phalanx touching it, at 64 values of
  theta2 along that curve (springgrasp.sim.start_curves; its measure is in rad of theta2);
* ``pymunk``: the object free, in the second engine (springgrasp.sim.pymunk_gripper), level 0, at
  the four-bar's K of PYMUNK_K, beside MuJoCo's level-0 areas and cell-by-cell agreement.

Every simulation is appended to the finger's records files (``data/records/sim_area_<finger>_records.jsonl``
for the plane, ``data/records/sim_area_<finger>_setups.jsonl`` for the palm curve); running the command again
continues where it stopped.  ``--analyse`` writes ``src/springgrasp/data/sim_area_<finger>.json``: per set-up and K
the simulated area (or curve measure) of each grasp type with its standard error and outcome counts,
the metrics' areas (the paper's S(K) of Eq. 63 and the Coulomb-aware area; on the palm curve the
starts each metric predicts stable) and their comparison (springgrasp.sim.compare.compare_curves).
The top-level ``K``, ``sim``, ``analytic`` and ``compare`` keys are the free set-up's.

Usage::

    python scripts/fingers_sim_area.py --finger four-bar --setup fixed palm [--workers 2]
    python scripts/fingers_sim_area.py --finger tendon --setup free palm --analyse
"""
from __future__ import annotations

import argparse
import sys
import time

#: The fingers: constructor arguments, the K values [N m/rad] and the file stem.
#: The four-bar's metric ranges lie near 0.40-0.48 (Eq. 11); its K span where the simulated
#: gripper starts to grasp.  The tendon finger's Eq. 11 ranges are [-0.20, 0.05] (3-point) and
#: [0.10, 0.39] (4-point); its closings from the palm turn from pinches to 4-point grasps between
#: K 0.3 and 1, so the list spans 0.02-2.
FINGERS = {
    "four-bar": {"K": (0.2, 0.3, 0.4, 0.45, 0.5, 0.6, 0.8, 1.0, 1.5, 2.0, 3.0), "stem": "fourbar"},
    "tendon": {"K": (0.02, 0.05, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.8, 1.0, 2.0), "stem": "tendon"},
}
SETUPS = ("free", "fixed", "palm", "pymunk")
#: The K of the second engine's closings (``--setup pymunk``: the object free, pymunk, level 0 only).
PYMUNK_K = {"four-bar": (0.4, 0.6, 0.8, 1.5)}
#: Variant of the area campaign per set-up on the plane.
VARIANT = {"free": "base", "fixed": "fixed_object"}
MU, TA, R_OBJ, N_CURVE = 0.5, 1.0, 1.5, 64
GRASPS = ("3-point", "4-point")


def finger(name):
    import springgrasp as sg

    return sg.FourBarFinger() if name == "four-bar" else sg.TendonFinger(r1=0.3, r2=0.15)


#: Directory of the records files (``--records-dir``; default the package's data directory).
RECORDS_DIR = None


def paths(name):
    from pathlib import Path

    from springgrasp._stored import stored_path

    stem = FINGERS[name]["stem"]
    rec = [f"sim_area_{stem}_records.jsonl", f"sim_area_{stem}_setups.jsonl"]
    rec = [stored_path(n) if RECORDS_DIR is None else Path(RECORDS_DIR) / n for n in rec]
    return rec[0], rec[1], stored_path(f"sim_area_{stem}.json")


def pymunk_path(name):
    from pathlib import Path

    from springgrasp._stored import stored_path

    n = f"sim_area_{FINGERS[name]['stem']}_pymunk_records.jsonl"
    return stored_path(n) if RECORDS_DIR is None else Path(RECORDS_DIR) / n


def pymunk_params():
    from springgrasp.sim.area_campaign import STUDY_PARAMS

    return STUDY_PARAMS.replace(engine="pymunk")


def cases(name, setup, levels):
    from springgrasp.sim.area_campaign import Case

    return [Case(MU, TA, float(K), VARIANT.get(setup, "base"), levels) for K in FINGERS[name]["K"]]


def run(name, setups, workers, levels, K=None):
    """Simulate the set-ups; with ``K`` (a subset of the finger's K, in the order given) one K after
    another, so that each K's area is complete before the next starts."""
    from springgrasp.sim.area_campaign import Case, run_area_campaign
    from springgrasp.sim.documents import terminal_progress
    from springgrasp.sim.start_curves import run_start_curves

    f = finger(name)
    plane, curves, _ = paths(name)
    if K is not None:
        bad = [k for k in K if k not in FINGERS[name]["K"]]
        if bad:
            raise SystemExit(f"--K {bad}: not among the {name} finger's K {FINGERS[name]['K']}")
    groups = [None] if K is None else [[k] for k in K]
    for s in setups:
        for ks in groups:
            cs = [c for c in cases(name, s, levels) if ks is None or c.K in ks]
            t0 = time.time()
            if s == "pymunk":
                cs = [Case(MU, TA, float(k), "base", 0) for k in PYMUNK_K.get(name, ()) if ks is None or k in ks]
                out = run_area_campaign(cs, pymunk_path(name), geometry=f, r_obj=R_OBJ, params=pymunk_params(),
                                        workers=workers, progress=terminal_progress())
            elif s == "palm":
                out = run_start_curves(["palm"], cs, curves, geometry=f, r_obj=R_OBJ, n=N_CURVE,
                                       workers=workers, progress=terminal_progress())
            else:
                out = run_area_campaign(cs, plane, geometry=f, r_obj=R_OBJ, workers=workers,
                                        progress=terminal_progress())
            print(f"{name} {s} K {'all' if ks is None else ks}: {out['n_new']} new, {out['n_reused']} reused "
                  f"simulations in {time.time() - t0:.0f} s", file=sys.stderr, flush=True)


def _outcomes(recs, keys):
    out = {}
    for k in keys:
        r = recs.get(k)
        if r is not None:
            out[r["o"]] = out.get(r["o"], 0) + 1
    return out


def _palm_metric(f, Ks):
    """The palm-aware area of the 3-point plane per K [rad] (springgrasp.stability, metric "palm")."""
    from springgrasp.stability import stability_area

    return [float(v) for v in stability_area(f, "3-point", Ks, TA, MU, R_OBJ, method="grid", metric="palm")]


def analyse_setup(name, setup, levels):
    """The document part of one set-up: S_sim per K and its standard error, outcome counts, the metrics."""
    from springgrasp.errors import InvalidParameterError
    from springgrasp.sim.area_campaign import Case, campaign_areas, read_records
    from springgrasp.sim.compare import compare_curves
    from springgrasp.sim.start_curves import curve_measure, metric_curve_measure
    from springgrasp.stability import stability_area

    f = finger(name)
    plane, curves, _ = paths(name)
    if setup == "pymunk":
        return _analyse_pymunk(name, f, plane)
    cs = cases(name, setup, levels)
    Ks = [c.K for c in cs]
    part = {"K": Ks, "sim": {}, "analytic": {}, "compare": {}, "outcomes": []}
    if setup == "palm":
        part["unit"] = "rad of theta2 along the palm curve (64 starts)"
        ms = [curve_measure("palm", c, curves, geometry=f, r_obj=R_OBJ, n=N_CURVE) for c in cs]
        part["n_starts"] = [m["n"] for m in ms]
        part["outcomes"] = [m["outcomes"] for m in ms]
        part["theta2_range"] = list(ms[0]["theta2_range"])
        for gt in GRASPS:
            part["sim"][gt] = [m["measure"][gt] for m in ms]
            part["sim"][gt + "_se"] = [m["se"][gt] for m in ms]
            part["sim"][gt + "+tip"] = [m["measure"][gt + "+tip"] for m in ms]
            cur = {met: [metric_curve_measure("palm", gt, K, metric=met, geometry=f, Ta=TA, mu=MU, r_obj=R_OBJ,
                                              n=N_CURVE)["measure"] for K in Ks] for met in ("paper", "coulomb")}
            if gt == "3-point":  # the palm-aware area of the plane beside the measure of the curve
                cur["palm"] = _palm_metric(f, Ks)
            part["analytic"][gt] = cur
            part["compare"][gt] = compare_curves(Ks, part["sim"][gt], cur)
        return part
    part["unit"] = "rad (the plane theta2 x p2 / L2)"
    _, recs = read_records(plane)
    # each K at the finest level its records complete (``levels``, else 0); a K with neither is missing
    areas, done, lev_of = {}, [], []
    for c in cs:
        for lev in sorted({levels, 0}, reverse=True):
            cc = Case(c.mu, c.Ta, c.K, c.variant, lev)
            try:
                areas[c.K] = campaign_areas(plane, [cc], geometry=f, r_obj=R_OBJ)[cc.tag()]
            except InvalidParameterError:
                continue
            done.append(c)
            lev_of.append(lev)
            break
    if not done:
        raise InvalidParameterError("path", f"{plane.name} holds no complete K of the {setup} set-up")
    part["K_missing"] = [c.K for c in cs if c not in done]
    cs = done
    Ks = part["K"] = [c.K for c in cs]
    part["levels"] = lev_of
    for c in cs:
        keys = [k for k in recs if k.startswith(c.sim_tag() + "|")]
        part["outcomes"].append(_outcomes(recs, keys))
    part["n_records"] = [sum(part["outcomes"][i].values()) for i in range(len(cs))]
    for gt in GRASPS:
        part["sim"][gt] = [areas[c.K].area[gt] for c in cs]
        part["sim"][gt + "_se"] = [areas[c.K].std_error[gt] for c in cs]
        part["sim"][gt + "+tip"] = [areas[c.K].area[gt + "+tip"] for c in cs]
        if setup in ("free", "fixed"):  # the metrics hold the object in space: the same curves for both
            cur = {"paper": [float(v) for v in stability_area(f, gt, Ks, TA, MU, R_OBJ)],
                   "coulomb": [float(v) for v in stability_area(f, gt, Ks, TA, MU, R_OBJ, method="grid",
                                                                metric="coulomb")]}
            if gt == "3-point":
                cur["palm"] = _palm_metric(f, Ks)
        part["analytic"][gt] = cur
        part["compare"][gt] = compare_curves(Ks, part["sim"][gt], cur)
    return part


def _analyse_pymunk(name, f, plane):
    """The second engine at level 0 beside MuJoCo's level-0 areas of the same K, and the agreement of
    the two engines cell by cell (outcome and label of every level-0 cell both simulated)."""
    from springgrasp.sim.area import record_label
    from springgrasp.sim.area_campaign import Case, campaign_areas, read_records
    from springgrasp.sim.model import theta2_limits

    path = pymunk_path(name)
    cs = [Case(MU, TA, float(k), "base", 0) for k in PYMUNK_K[name]]
    ap = campaign_areas(path, cs, geometry=f, r_obj=R_OBJ, params=pymunk_params())
    am = campaign_areas(plane, cs, geometry=f, r_obj=R_OBJ)
    _, pm = read_records(path)
    _, mj = read_records(plane)
    lim = theta2_limits(f)
    part = {"unit": "rad (the plane theta2 x p2 / L2), level 0", "K": [c.K for c in cs], "levels": [0] * len(cs),
            "sim": {}, "mujoco_level0": {}, "agreement": []}
    for gt in GRASPS:
        part["sim"][gt] = [ap[c.tag()].area[gt] for c in cs]
        part["sim"][gt + "_se"] = [ap[c.tag()].std_error[gt] for c in cs]
        part["sim"][gt + "+tip"] = [ap[c.tag()].area[gt + "+tip"] for c in cs]
        part["mujoco_level0"][gt] = [am[c.tag()].area[gt] for c in cs]
        part["mujoco_level0"][gt + "_se"] = [am[c.tag()].std_error[gt] for c in cs]
    for c in cs:
        keys = sorted(k for k in pm if k.startswith(c.sim_tag() + "|0|") and k in mj)
        part["agreement"].append({"n": len(keys), "same_outcome": sum(pm[k]["o"] == mj[k]["o"] for k in keys),
                                  "same_label": sum(record_label(pm[k], lim, f.L2) == record_label(mj[k], lim, f.L2)
                                                    for k in keys)})
    return part


def analyse(name, levels):
    from springgrasp._json import write
    from springgrasp.sim.area_campaign import read_records

    f = finger(name)
    plane, curves, out = paths(name)
    _, recs = read_records(plane)
    doc = {"_about": f"Written by scripts/fingers_sim_area.py --finger {name} --analyse from "
                     f"{plane.name} and {curves.name}: the simulated stability area S_sim(K) of the {name} "
                     f"finger (mu = {MU}, Ta = {TA}, r_obj = {R_OBJ}) with the object free (Eq. 20's start), "
                     f"held in space (Eq. 18) and resting on the palm (the palm curve, a measure in rad of "
                     f"theta2), against the paper's S(K) (Eq. 63), the Coulomb-aware and (3-point) the "
                     f"palm-aware area of the same finger.",
           "finger": f.to_dict(), "mu": MU, "Ta": TA, "r_obj": R_OBJ, "levels": levels,
           "K": [float(k) for k in FINGERS[name]["K"]], "setups": {}}
    for s in SETUPS:
        if s == "pymunk" and name not in PYMUNK_K:
            continue
        try:
            doc["setups"][s] = analyse_setup(name, s, levels)
        except Exception as exc:  # noqa: BLE001 -- a set-up not simulated yet is named, not fatal
            doc["setups"][s] = {"missing": f"{type(exc).__name__}: {exc}"}
            print(f"{name} {s}: not analysed ({exc})", file=sys.stderr)
    free = doc["setups"]["free"]
    if "missing" not in free:
        doc["K"] = free["K"]
        doc["sim"] = {k: v for k, v in free["sim"].items() if not k.endswith("+tip")}
        doc["analytic"], doc["compare"] = free["analytic"], free["compare"]
    free_keys = [k for k in recs if k.split("|")[3] == "base"]
    doc["n_records"] = len(free_keys)  # the free set-up's closings
    doc["sim_cpu_s"] = float(sum(recs[k]["w"] for k in free_keys))
    doc["n_records_all"] = len(recs)  # with the object held in space too
    doc["grasps_at"] = {s: {gt: [K for K, v in zip(p["K"], p["sim"][gt]) if v > 0] for gt in GRASPS}
                        for s, p in doc["setups"].items() if "missing" not in p}
    write(out, doc)
    print(f"wrote {out}", file=sys.stderr)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--finger", choices=sorted(FINGERS), default="four-bar")
    ap.add_argument("--setup", nargs="+", choices=SETUPS, default=["free"], help="set-ups to simulate")
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--levels", type=int, default=1, help="refinements of the adaptive area (default 1)")
    ap.add_argument("--K", type=float, nargs="+", default=None,
                    help="simulate only these of the finger's K, one after another in this order")
    ap.add_argument("--analyse", action="store_true", help="do not simulate: write the finger's document")
    ap.add_argument("--records-dir", default=None, metavar="DIR",
                    help="read and append the records files in DIR instead of the package's data directory")
    args = ap.parse_args(argv)
    global RECORDS_DIR
    RECORDS_DIR = args.records_dir
    if args.analyse:
        analyse(args.finger, args.levels)
    else:
        run(args.finger, args.setup, args.workers, args.levels, args.K)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
