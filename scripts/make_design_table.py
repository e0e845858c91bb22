#!/usr/bin/env python
"""Compute the reproduction rows of the optimal stiffness (Section 5) and write
``src/springgrasp/data/reproduction_design.json``.

Every number in the output is computed here, except the paper's ranges, which
are read from ``paper_values.json`` (expected values typed from the paper,
with their source).  Usage::

    python scripts/make_design_table.py [--out PATH] [--n-k N]

Takes about a minute.
"""
from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path

import numpy as np
from scipy.optimize import brentq

from springgrasp import TABLE1
from springgrasp.design import design, optimal_stiffness
from springgrasp.equilibrium import residual_coefficients
from springgrasp.grasptypes import five_point_pose
from springgrasp.replication import paper_values, range_deviation
from springgrasp.stability import GraspPlane

DATA = Path(__file__).resolve().parents[1] / "src" / "springgrasp" / "data"
MU, R_OBJ = 0.5, 1.5


def clean(x):
    if isinstance(x, dict):
        return {k: clean(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [clean(v) for v in x]
    if isinstance(x, (np.floating, float)):
        x = float(x)
        return x if math.isfinite(x) else None
    if isinstance(x, (np.integer,)):
        return int(x)
    if isinstance(x, np.bool_):
        return bool(x)
    return x


def k_touch(grasp_type: str, geometry=TABLE1, theta1_rule=None) -> float:
    """K / Ta at which the top of the equilibrium hump first reaches p2 = L2."""
    plane = GraspPlane(geometry, grasp_type, MU, R_OBJ, theta1_rule=theta1_rule)
    th = np.linspace(plane.theta_lo, plane.theta_top, 20001)
    co = residual_coefficients(th, geometry, grasp_type, mu=MU, r_obj=R_OBJ, theta1_rule=theta1_rule)

    def peak(K_over_Ta):
        with np.errstate(divide="ignore", invalid="ignore"):
            e = (co.B0 + co.B1 * K_over_Ta) / (co.A0 + co.A1 * K_over_Ta)
        return float(np.max(np.where(np.isfinite(e) & (e > 0), np.minimum(e, 10 * geometry.L2), 0.0)))

    ks = np.linspace(0.01, 20, 400)
    vals = np.array([peak(K_over_Ta) for K_over_Ta in ks]) - geometry.L2
    j = np.flatnonzero(vals >= 0)
    if j.size == 0 or j[0] == 0:
        return math.nan
    return brentq(lambda K_over_Ta: peak(K_over_Ta) - geometry.L2, ks[j[0] - 1], ks[j[0]], xtol=1e-9)


def unconstrained_peak(plane: GraspPlane, k_hi: float = 15.0) -> tuple[float, float]:
    K, S, _, _ = optimal_stiffness(plane.geometry, plane.grasp_type, 1e-6, k_hi, 1.0, plane=plane, n_k=1500)
    return K, S


def near_optimal(Ks, S, S_max, frac=0.99):
    ok = Ks[S >= frac * S_max]
    return [float(ok.min()), float(ok.max())] if ok.size else [math.nan, math.nan]


def verdict(model: float, lo: float, hi: float) -> tuple[str, float]:
    dev = range_deviation(model, lo, hi)
    if dev == 0:
        # inside the printed range, but not evidence of a reproduction (see most_likely_cause)
        return "inside the paper's range", 0.0
    return ("close" if abs(dev) <= 0.10 else "not reproduced"), dev


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default=str(DATA / "reproduction_design.json"))
    ap.add_argument("--n-k", type=int, default=801)
    args = ap.parse_args(argv)

    targets = paper_values()["k_optimum"]

    planes = {m: GraspPlane(TABLE1, m, MU, R_OBJ) for m in ("3-point", "4-point", "5-point")}
    touch = {m: k_touch(m) for m in ("3-point", "4-point")}
    peak = {m: unconstrained_peak(planes[m]) for m in ("3-point", "4-point")}
    designs = {Ta: design(Ta=Ta, mu=MU, r_obj=R_OBJ, n_k=args.n_k) for Ta in sorted({t["Ta"] for t in targets})}

    # sensitivity of the optimum (K / Ta) to the theta1 rule and to the best fits of d, alpha, phi3 offset
    t5 = float(five_point_pose(TABLE1, R_OBJ).theta1)  # 5-point pose, Eq. 22
    rules = {"tangent (default 4-point)": "tangent", "palm (default 3-point)": "palm",
             "constant theta1 of the 5-point pose (Eq. 22)": t5}
    sens = {"theta1_rule_d0": {}, "best_fits": []}
    for grasp_type in ("3-point", "4-point"):
        sens["theta1_rule_d0"][grasp_type] = {
            name: unconstrained_peak(GraspPlane(TABLE1, grasp_type, MU, R_OBJ, theta1_rule=rule))[0] for name, rule in rules.items()}
    try:
        cs = json.loads((DATA / "convention_search.json").read_text())
        fits = cs["part4_fits"]["best_distinct"][:2]
    except (OSError, KeyError, ValueError):
        fits = []
    for f in fits:
        sp = f["spec"]
        if sp.get("gamma_def") != "signed" or sp.get("gamma0_def") != "table":
            continue
        g = TABLE1.replace(branch=sp["branch"], psi_deg=f["phi3_offset_deg"] + 180.0, psi_sign=1, d=f["d"],
                           alpha_deg=f["alpha_deg"], gamma_sign=sp["gamma_sign"], gamma_offset_deg=sp["gamma_offset_deg"])
        entry = {"d": f["d"], "alpha_deg": f["alpha_deg"], "phi3_offset_deg": f["phi3_offset_deg"], "spec": sp,
                 "fit_max_abs_rel_error_of_K_bounds": f.get("max_abs_rel_error"), "K_opt_over_Ta": {}}
        for grasp_type in ("3-point", "4-point"):
            entry["K_opt_over_Ta"][grasp_type] = {}
            for name, rule in rules.items():
                K, _ = unconstrained_peak(GraspPlane(g, grasp_type, MU, R_OBJ, theta1_rule=rule))
                entry["K_opt_over_Ta"][grasp_type][name] = K if K < 14.9 else None  # None: no maximum below 15
        sens["best_fits"].append(entry)

    rows = []
    for t in targets:
        Ta, gt = t["Ta"], t["grasp_type"]
        md = designs[Ta].grasp_types[gt]
        model = md.K_opt
        v, dev = verdict(model, t["low"], t["high"])
        kt = touch[gt] * Ta
        near = near_optimal(md.K, md.S, md.S_max)
        if gt == "4-point":
            cause = (f"This model's 4-point optimum is the K at which the top of the equilibrium hump (Eq. 16) first "
                     f"reaches p2 = L2 (K_touch = {touch[gt]:.4g} Ta); beyond it the states under the truncated top slide "
                     f"off the tip.  It lies in the paper's range under the default conventions, but depends on the "
                     f"theta1 rule the paper does not give (K_opt/Ta = "
                     + ", ".join(f"{v_:.3g}" for v_ in sens["theta1_rule_d0"][gt].values())
                     + " for the rules tried) and on the unstated linkage dimensions; agreement is therefore no "
                       "evidence that the model recovers the authors' mechanism.")
        else:
            cause = (f"The 3-point hump (Eq. 17) first reaches p2 = L2 at K_touch = {touch[gt]:.4g} Ta, inside the "
                     f"paper's range, but in this model S keeps growing after the truncation (the bounding trajectory "
                     f"through the point where the curve comes back below L2 rises while the rising side moves to "
                     f"smaller theta2) up to {peak[gt][0]:.4g} Ta.  The paper gives no rule for truncated curves; a "
                     f"construction that stops at the truncation would land in its range.  The maximum is flat "
                     f"(S >= 0.99 S_max for K in [{near[0]:.3g}, {near[1]:.3g}]), so a coarse sweep, or the linkage "
                     f"conventions the paper leaves open (with d = 0 the 3-point curve does not depend on theta1), "
                     f"could move it into the printed range.")
        rows.append({
            "id": t["id"], "Ta": Ta, "grasp_type": gt,
            "quantity": "optimal K: the K in the grasp type's range that maximises S (Section 5)",
            "paper": [t["low"], t["high"]], "paper_source": t["source"],
            "model": model, "S_max": md.S_max, "resolution": md.resolution,
            "K_range": [md.K_min, md.K_max], "K_search": list(md.K_search),
            "model_unconstrained": peak[gt][0] * Ta,
            "K_touch": kt,
            "near_optimal_S_ge_0.99_S_max": near,
            "relative_deviation_from_paper_range": dev,
            "verdict": v,
            "most_likely_cause": cause,
        })

    # qualitative claims of Section 4.2 / 5
    qual = []
    for gt in ("3-point", "4-point"):
        plane = planes[gt]
        Ks = np.linspace(0.0, 10.0, 1001)
        S = plane.area_boundary(Ks)
        i = int(np.argmax(S))
        qual.append({
            "claim": f"{gt}: small area for a soft spring (soft interval), small for a stiff one (stiff interval), maximum in between",
            "source": "Section 4.2 (Figs. 11, 14)",
            "S_at_K_0.1_Ta_over_S_max": float(plane.area_boundary(0.1) / S[i]),
            "S_at_K_10_Ta_over_S_max": float(S[-1] / S[i]),
            "K_opt_over_Ta": peak[gt][0],
            "holds": "soft interval: yes; maximum in between: yes; stiff interval: only weakly - S falls slowly "
                     f"beyond the optimum (to {S[-1] / S[i]:.0%} of S_max at K = 10 Ta)",
        })
    s5 = planes["5-point"].area_boundary(np.array([0.1, 1.0, 10.0]))
    qual.append({
        "claim": "5-point: the equilibrium (Eq. 15) does not depend on K, so K can be chosen anywhere in its range",
        "source": "Section 4.2 (Fig. 15), Section 5",
        "S_5point_at_K_0.1_1_10": s5.tolist(),
        "holds": "yes: S is the same for every K (" + f"{s5[0]:.4f} rad)",
    })
    qual.append({
        "claim": "the optimal stiffness grows with the motor torque Ta",
        "source": "Section 5 (comparison of Ta = 0.5, 1, 1.5)",
        "K_opt_over_Ta": {f"{gt} Ta={Ta:g}": designs[Ta].grasp_types[gt].K_opt / Ta for Ta in designs for gt in ("3-point", "4-point")},
        "holds": "yes, and exactly proportionally: the equilibria depend on K only through K / Ta and Eq. (11) is "
                 "proportional to Ta (the paper says the relation is 'difficult to find')",
    })
    for gt in ("3-point", "4-point"):
        md = designs[1.0].grasp_types[gt]
        qual.append({
            "claim": f"{gt}: the area-maximising K lies inside the grasp type's K range (Fig. 18)",
            "source": "Section 5",
            "K_range": [md.K_min, md.K_max], "K_opt_unconstrained": peak[gt][0],
            "holds": "yes" if md.K_search[0] <= peak[gt][0] <= md.K_search[1] else "no: the range cuts the maximum off",
        })

    # agreement of the two area methods at the optima (method b on a 200 x 200 grid)
    agree = []
    for gt in ("3-point", "4-point", "5-point"):
        plane = planes[gt]
        for K_over_Ta in ((peak[gt][0], 1.0, 4.0) if gt != "5-point" else (1.0,)):
            Sa = float(plane.area_boundary(K_over_Ta))
            Sb = float(plane.area_grid(K_over_Ta, n_theta=200))
            cell = plane.grid(200)[2]
            agree.append({"grasp_type": gt, "K_over_Ta": K_over_Ta, "S_boundary": Sa, "S_grid_200": Sb,
                          "difference": Sa - Sb, "difference_in_cells": (Sa - Sb) / cell})

    out = {
        "_about": "Optimal stiffness of Section 5 (Table 1, mu = 0.5, r_obj = 1.5) against this model. Generated by "
                  "scripts/make_design_table.py; paper ranges from paper_values.json; every other number computed. "
                  "S in rad (plane theta2 [rad] x p2/L2), K in N m / rad. Verdict: 'inside the paper's range' (not a reproduction: the K ranges themselves are not reproduced) = model inside the "
                  "paper's range, 'close' = within 10 % of its nearer end, else 'not reproduced'.",
        "inputs": {"mu": MU, "r_obj": R_OBJ, "geometry": TABLE1.to_dict(), "n_k": args.n_k,
                   "area_method": "boundary integral (springgrasp.stability, method a)",
                   "K_ranges": "springgrasp.stiffness.k_ranges"},
        "rows": rows,
        "K_touch_over_Ta": touch,
        "qualitative_claims": qual,
        "sensitivity_of_K_opt_over_Ta": sens,
        "area_method_agreement": agree,
    }
    Path(args.out).write_text(json.dumps(clean(out), indent=1, allow_nan=False) + "\n")
    for r in rows:
        print(f"Ta={r['Ta']:<4} {r['grasp_type']}: paper {r['paper']}, model {r['model']:.4f}, {r['verdict']}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
