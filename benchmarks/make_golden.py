#!/usr/bin/env python
"""Write tests/data/golden_baseline.json: what the library gave, before the stability
engine was vectorised (revision baseline.BASELINE_REV), on the inputs of the same-answer
tests of tests/stability/.  Run once; the tests compare the current library with it.

Usage::

    python benchmarks/make_golden.py
"""
from __future__ import annotations

import json
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from baseline import BASELINE_REV, ROOT, submodule  # noqa: E402

OUT = ROOT / "tests" / "data" / "golden_baseline.json"

#: The inputs (stored in the file beside the outputs).
AREA_CASES = [("3-point", 0.5), ("3-point", -0.2), ("4-point", 0.5), ("4-point", 0.2), ("5-point", 0.5)]
AREA_K = np.concatenate([np.linspace(0.05, 10.0, 120), [2.5, 2.76, 5.575, 5.6]])
DENSE_CASES = [(gt, mu, r) for gt in ("3-point", "4-point") for mu, r in ((0.3, 1.2), (0.5, 1.5), (0.7, 1.8))]
DENSE_K = np.concatenate([np.linspace(0.0, 12.0, 401), [2.5, 2.76, 5.575, 5.6]])
MOTION_CASES = [("3-point", 0.5, 2.5), ("4-point", 0.5, 2.76), ("3-point", -0.2, 5.6), ("4-point", 0.2, 4.0),
                ("3-point", 0.0, 10.0)]
REGION_CASES = [("3-point", 2.5), ("4-point", 2.76), ("4-point", 2.0), ("3-point", 1.0)]
REGION_FIELDS = ("area", "C_star", "theta_i1", "theta_i2", "theta_i3", "p_i", "area_eq63")


def motion_states():
    rng = np.random.default_rng(7)
    t = np.concatenate([rng.uniform(-0.1, 3.2, 1000), np.linspace(1.6, 2.2, 30)])
    p = np.concatenate([rng.uniform(-0.1, 2.1, 1000), -3.0 * np.cos(np.linspace(1.6, 2.2, 30))])  # + C = 0 states
    return t, p


def _f(x):
    x = float(x)
    return None if not np.isfinite(x) else float(f"{x:.17g}")


def main() -> int:
    st = submodule(BASELINE_REV, "stability")
    de = submodule(BASELINE_REV, "design")
    out = {"_about": f"Outputs of springgrasp at revision {BASELINE_REV} (before the stability engine was vectorised) "
                     "on the inputs of the same-answer tests (tests/stability/); written by "
                     "benchmarks/make_golden.py. Areas in rad, K in N m/rad (Ta = 1).",
           "revision": BASELINE_REV, "area": {}, "area_dense": {}, "motion": {}, "region": {}}
    t, p = motion_states()
    out["inputs"] = {"area_K": [_f(x) for x in AREA_K], "dense_K": [_f(x) for x in DENSE_K],
                     "motion_theta2": [_f(x) for x in t], "motion_p2": [_f(x) for x in p], "region_grid": 90}
    for gt, mu in AREA_CASES:
        out["area"][f"{gt}|{mu}"] = [_f(x) for x in st.GraspPlane(gt, mu=mu).area_boundary(AREA_K)]
    for gt, mu, r in DENSE_CASES:
        out["area_dense"][f"{gt}|{mu}|{r}"] = [_f(x) for x in st.GraspPlane(gt, mu=mu, r_obj=r).area_boundary(DENSE_K)]
    for gt, mu, K in MOTION_CASES:
        po = st.GraspPlane(gt, mu=mu)
        o, f = po.classify(t, p, K)
        out["motion"][f"{gt}|{mu}|{K}"] = {"outcome": "".join(str(int(x)) for x in o),
                                           "theta2_final": [_f(x) for x in f],
                                           "area_grid_60": _f(po.area_grid(K, n_theta=60))}
    for gt, K in REGION_CASES:
        po = st.GraspPlane(gt)
        T, P, _ = po.grid(90)
        mask = np.asarray(po.in_region(T, P, K), dtype=bool)
        reg = po.region(K)
        out["region"][f"{gt}|{K}"] = {"in_region_90": np.packbits(mask.ravel()).tobytes().hex(),
                                      "kind": reg.kind, "grasp_type": reg.mode,
                                      **{k: _f(getattr(reg, k)) for k in REGION_FIELDS}}
    d = de.design(Ta=1.0, mu=0.5, r_obj=1.5, n_k=201)
    out["design"] = {"best_grasp_type": d.best_mode,
                     "grasp_types": {gt: {"K_opt": _f(m.K_opt), "S_max": _f(m.S_max), "S": [_f(x) for x in m.S]}
                                     for gt, m in d.modes.items()}}
    kw = dict(mu_range=(0.3, 0.7), r_obj_range=(1.2, 1.6), n_mu=3, n_r=3, n_k=61)
    r = de.robust_design(Ta=1.0, mu=0.5, r_obj=1.5, **kw)
    out["robust_design"] = {"inputs": {k: list(v) if isinstance(v, tuple) else v for k, v in kw.items()},
                            "grasp_type": r.grasp_type, "grasp_type_mean": r.grasp_type_mean,
                            "grasp_types": {gt: {**{f: _f(getattr(m, f)) for f in ("K_worst", "worst", "K_mean", "mean",
                                                                                    "area_loss")},
                                                 "S_worst": [_f(x) for x in m.S_worst]}
                                            for gt, m in r.modes.items()}}
    OUT.parent.mkdir(parents=True, exist_ok=True)
    OUT.write_text(json.dumps(out, indent=1) + "\n")
    print(f"wrote {OUT} ({OUT.stat().st_size / 1e3:.0f} kB)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
