"""The comparison table of the replication report (``data/reproduction.json``):
model against paper per printed K bound, with the most likely cause of each
difference and the pose diagnostics.

Units: K in [N m/rad], Ta in [N m], lengths [L], angles [rad].
"""
from __future__ import annotations

import math
from dataclasses import replace
from typing import Any

import numpy as np

from .._validation import real_scalar
from ..geometry import TABLE1
from ..kinematics import wrap_angle
from ..stiffness import k_ranges
from .paper import (PAPER_ROW_QUANTITY, QUANTITIES, QUANTITY_BOUNDS, _paper_rows, paper_ratio, paper_values,
                    printed_decimals, read_data, section5_inputs, within_printed_precision)
from .conventions import DEFAULT_READING, _best_reading_index, OFFSET_GEOMETRY, Reading, _gamma, _j2_reorder, _linkage, _logerr, discrete_readings, discrete_search, evaluate_readings, quantities, ratio_test, readings_searched, required_y2_over_y1, section5_bounds, solve_ratio_offsets
from .fits import fit_hidden_parameters

__all__ = [
    "range_deviation",
    "stored_table",
    "stored_design_table",
    "pose_diagnostics",
    "build_table",
]

# --------------------------------------------------------------------------- the table
def range_deviation(model: float, lo: float, hi: float) -> float:
    """Relative deviation of ``model`` from the range ``[lo, hi]``: 0 inside, else
    ``(model - end) / end`` for the nearer end (negative below, positive above).

    Parameters
    ----------
    model : float
        A computed value, e.g. an optimal K [N m/rad].
    lo, hi : float
        The range printed in the paper, same unit.

    Returns
    -------
    float
    """
    model, lo, hi = (real_scalar(n, v) for n, v in (("model", model), ("lo", lo), ("hi", hi)))
    if lo <= model <= hi:
        return 0.0
    end = lo if model < lo else hi
    return (model - end) / end


def stored_table() -> dict[str, Any]:
    """The comparison table as stored in ``data/reproduction.json`` (written by
    ``scripts/search_conventions.py`` from :func:`build_table`)."""
    return read_data("reproduction")


def stored_design_table() -> dict[str, Any]:
    """The optimal-stiffness rows of Section 5 as stored in ``data/reproduction_design.json``
    (written by ``scripts/make_design_table.py``)."""
    return read_data("reproduction_design")


def _cause_text(row_id: str, q: str, ctx: dict[str, Any]) -> str:
    """Most likely cause of the difference for one row (built from computed values only)."""
    common = ("Not determinable from the paper: Eq. (11) needs J2 and gamma of the actuation linkage at the bound's "
              "pose, and the paper does not give the fixed link d, its angle alpha, how psi enters phi3 or the zero "
              "and sign of gamma. ")
    ratio = (f"The convention-free ratio test (K(R5min)/K(R5max) depends only on J2 at the 5-point pose) needs "
             f"Y2/Y1 = {ctx['required']:.3f} there for d = 0, while Table 1's linkage gives {ctx['model_y']:.3f} "
             f"(default), and the ratio is {ctx['ratios']} for the phi3 offsets -60/-120 deg on branch +1/-1 (+60 and "
             "+120 deg do not close) with J2 as printed, whatever gamma is, against the paper's "
             f"{ctx['paper_ratio']:.4f}: the paper's J2 is not that of this linkage under any plausible d = 0 "
             "convention, so the most likely cause is an unstated linkage dimension (d != 0, alpha) or a linkage "
             "different from the one Table 1 and Eq. (4) describe. ")
    text = {
        "K(R5min)": common + ratio,
        "K(R5max)": common + ratio,
        "K(R4min)": common + ratio + (f"In this model K(R4min) even has the wrong sign: gamma - gamma0 is positive at "
                                      f"both the 5-point and the enveloping pose ({ctx['dg5']:.1f} and "
                                      f"{ctx['dg4']:.1f} deg), but Y1 changes sign between them ({ctx['Y1_5']:.3f} "
                                      f"and {ctx['Y1_4']:.3f}), so the numerator of Eq. (11) does; no spring "
                                      "convention that keeps gamma - gamma0 of one sign fixes it. The Eq. (42) "
                                      "misprint changes R4min by about 2 % only."),
        "K(R3max)": common + ratio + ("Table 1 lies exactly on the case boundary L1 = L2 - L0 of R3max (Eqs. 44-45 vs "
                                      "46-47); the printed Eq. (47) evaluated there is one of the readings searched."),
    }[q]
    if row_id == "K5_min_Ta0.5":
        text += (" In addition, the paper's own value is not half its Ta = 1 value, which Eq. (11) (K exactly "
                 "proportional to Ta) requires: an internal inconsistency of the paper (see 'consistency').")
    return text


def _default_y2_over_y1() -> float:
    b = section5_bounds()["K(R5min)"]
    _, _, X1, Y1, X2, Y2, _ = _linkage(np.array([b["theta1"]]), np.array([b["theta2"]]), DEFAULT_READING.branch,
                                       np.array([DEFAULT_READING.phi3_offset_deg]))
    return float(Y2[0, 0] / Y1[0, 0])


def pose_diagnostics(reading: Reading = DEFAULT_READING) -> dict[str, dict[str, float]]:
    """Per quantity, under one reading: the pose, gamma, gamma - gamma0, J2, the R bound, the ratio
    ``R_0`` at which Eq. (11) gives K = 0 (the ratio the motor alone
    produces) and K (Ta = 1).  ``R_0 = -Y1 / (Y2 - Y1)`` zeroes the numerator of Eq. (11).
    Angles [deg].

    Parameters
    ----------
    reading : Reading
        Conventions (default: this model).
    """
    inp = section5_inputs()
    b = section5_bounds(reading.mu_sign * inp["mu"], inp["r_obj"], reading.variant)
    th1 = np.array([b[q]["theta1"] for q in QUANTITIES])
    th2 = np.array([b[q]["theta2"] for q in QUANTITIES])
    phi1, phi2, X1, Y1, X2, Y2, closes = _linkage(np.concatenate([th1, th1]), np.concatenate([th2, 0 * th2]),
                                                  reading.branch, np.array([reading.phi3_offset_deg]),
                                                  reading.d, reading.alpha_deg)
    gam = _gamma(reading.gamma_def, reading.gamma_sign, reading.gamma_offset_deg, phi1[0], phi2[0])
    gamma0 = gam[4:] if reading.gamma0_def == "initial" else np.full(4, TABLE1.gamma0)
    x1, y1, x2, y2 = _j2_reorder(reading.j2_order, X1[0, :4], Y1[0, :4], X2[0, :4], Y2[0, :4])
    K = evaluate_readings([reading])[0]
    out = {}
    for k, q in enumerate(QUANTITIES):
        with np.errstate(divide="ignore", invalid="ignore"):
            r0 = -y1[k] / (y2[k] - y1[k])
        out[q] = {"theta1_deg": math.degrees(th1[k]), "theta2_deg": math.degrees(th2[k]), "p2": b[q]["p2"],
                  "gamma_deg": math.degrees(gam[k]), "gamma0_deg": math.degrees(gamma0[k]),
                  "dgamma_deg": math.degrees(float(wrap_angle(gam[k] - gamma0[k]))),
                  "X1": float(x1[k]), "Y1": float(y1[k]), "X2": float(x2[k]), "Y2": float(y2[k]),
                  "R": b[q]["R"], "R_at_K_zero": float(r0), "K": float(K[k])}
    return out


def _closure_table() -> list[dict[str, Any]]:
    """Where the d = 0 linkage closes at the four bound poses, per branch and phi3 offset."""
    combos = [(b, o) for b in (1, -1) for o in OFFSET_GEOMETRY]
    v = evaluate_readings([Reading(branch=b, phi3_offset_deg=o) for b, o in combos])
    return [{"branch": b, "phi3_offset_deg": o, "closes_at": [q for q, x in zip(QUANTITIES, row) if np.isfinite(x)]}
            for (b, o), row in zip(combos, v)]


def build_table(search: dict[str, Any] | None = None, ratio: list | None = None, roots: list | None = None,
                fit_summary: dict[str, Any] | None = None, core: dict[str, Any] | None = None) -> dict[str, Any]:
    """The comparison table of Section 5 (``data/reproduction.json``).

    Parameters
    ----------
    search : dict, optional
        Result of :func:`discrete_search`; default: the full search (about a second).
    core : dict, optional
        :func:`discrete_search` over the 64 conventions only (``discrete_readings(full=False)``).
    ratio, roots : list, optional
        Results of :func:`ratio_test`, :func:`solve_ratio_offsets`.
    fit_summary : dict, optional
        A summary of :func:`fit_hidden_parameters` to quote in the notes.

    Returns
    -------
    dict
        ``rows`` (one per K bound of Section 5), ``consistency`` (the Ta
        scaling of the paper's own numbers, 0.5 / 1.5 vs 1), ``r4min`` (printed
        vs derived), ``ratio_test`` summary, ``optimum_ranges`` (reported, not
        evaluated here) and ``notes``.
    """
    if search is None:
        search = discrete_search()
    ratio = ratio_test() if ratio is None else ratio
    roots = solve_ratio_offsets(step_deg=0.05) if roots is None else roots
    pv = paper_values()
    rows_p = _paper_rows()
    inp = section5_inputs()
    default = quantities(DEFAULT_READING)
    kr = {Ta: k_ranges(TABLE1, mu=inp["mu"], r_obj=inp["r_obj"], Ta=Ta) for Ta in (0.5, 1.0, 1.5)}
    if core is None:
        core = discrete_search(discrete_readings(full=False))
    vals, readings = search["values"], search["readings"]
    jbest = search["joint"][0]
    cbest = core["joint"][0]
    diag = pose_diagnostics()
    d0r = [r["ratio"] for r in ratio if r["ratio"] is not None and r["j2_order"] == "printed" and r["mu_sign"] == 1]
    ctx = {"required": required_y2_over_y1(), "model_y": _default_y2_over_y1(),
           "ratios": ", ".join(f"{r:.3g}" for r in sorted(d0r)), "paper_ratio": paper_ratio()["value"],
           "dg5": diag["K(R5min)"]["dgamma_deg"], "dg4": diag["K(R4min)"]["dgamma_deg"],
           "Y1_5": diag["K(R5min)"]["Y1"], "Y1_4": diag["K(R4min)"]["Y1"]}
    rows = []
    for rid, q in PAPER_ROW_QUANTITY.items():
        pr = rows_p[rid]
        Ta, p = pr["Ta"], pr["value"]
        k = QUANTITIES.index(q)
        model = Ta * default[q]
        # the same quantity straight from stiffness.k_ranges (must agree)
        gt, end = QUANTITY_BOUNDS[q]
        rng = kr[Ta][gt]
        via_library = float(rng.K_at_R_min if end == "min" else rng.K_at_R_max)
        col = Ta * vals[:, k]
        err = _logerr(col, p)
        i = _best_reading_index(err, readings)
        best = float(col[i])
        joint_val = Ta * jbest["values"][q]
        ok_model = within_printed_precision(model, p)
        ok_joint = within_printed_precision(joint_val, p)
        rows.append({
            "id": rid, "Ta": Ta, "grasp_type": pr["grasp_type"], "end": pr["end"], "quantity": q,
            "paper": p, "paper_source": pr["source"],
            "printed_tolerance_abs": 0.5 * 10.0 ** -printed_decimals(p),
            "model": model, "model_via_k_ranges": via_library,
            "model_range_end": float(rng.K_min if pr["end"] == "min" else rng.K_max),
            "model_rel_error": model / p - 1,
            "best_single_reading_value": best, "best_single_reading_rel_error": best / p - 1,
            "best_single_reading": readings[i].label(),
            "best_joint_reading_value": joint_val, "best_joint_reading_rel_error": joint_val / p - 1,
            "best_joint_reading": jbest["label"],
            "best_joint_convention_value": Ta * cbest["values"][q],
            "best_joint_convention_rel_error": Ta * cbest["values"][q] / p - 1,
            "best_joint_convention": cbest["label"],
            "verdict": "reproduced within printed precision" if (ok_model or ok_joint) else "not reproduced",
            "most_likely_cause": _cause_text(rid, q, ctx),
        })
    # the paper's own Ta scaling (Eq. 11: K is proportional to Ta)
    cons = []
    for rid_hi, rid_1 in (("K5_min_Ta0.5", "K5_min_Ta1"), ("K5_max_Ta0.5", "K5_max_Ta1"),
                          ("K5_min_Ta1.5", "K5_min_Ta1"), ("K5_max_Ta1.5", "K5_max_Ta1")):
        a, b = rows_p[rid_hi], rows_p[rid_1]
        s = a["Ta"] / b["Ta"]
        hb = 0.5 * 10.0 ** -printed_decimals(b["value"])
        ha = 0.5 * 10.0 ** -printed_decimals(a["value"])
        lo, hi = s * (b["value"] - hb), s * (b["value"] + hb)
        consistent = (a["value"] + ha >= lo) and (a["value"] - ha <= hi)
        model_scale = float(kr[a["Ta"]]["5-point"].K_min / kr[1.0]["5-point"].K_min)
        cons.append({
            "id": rid_hi, "paper": a["value"], "implied_by_Ta1_value": s * b["value"],
            "implied_interval": [lo, hi], "rel_difference": a["value"] / (s * b["value"]) - 1,
            "consistent_with_eq11_scaling": bool(consistent), "model_scale_factor": model_scale,
            "note": ("the paper's own numbers contradict Eq. (11)'s exact proportionality K ~ Ta"
                     if not consistent else "consistent with K ~ Ta within the printed digits"),
        })
    # R4min printed vs derived
    r4 = {}
    for var in ("derived", "printed"):
        b = section5_bounds(inp["mu"], inp["r_obj"], var)
        r4[var] = {"R4min": b["K(R4min)"]["R"],
                   "K(R4min)_default_conventions": quantities(replace(DEFAULT_READING, variant=var))["K(R4min)"]}
    r4["R4min_rel_difference_printed_vs_derived"] = r4["printed"]["R4min"] / r4["derived"]["R4min"] - 1
    r4["paper_K4_max_Ta1"] = rows_p["K4_max_Ta1"]["value"]
    r4["note"] = ("Eq. (42) as printed has L1 (cos th1 + mu sin th1) where the derivation from Eqs. (8), (12) gives "
                  "L1 (cos th2 + mu sin th2); the misprint moves R4min by about 2 %, far less than the gap to the paper.")
    pr_ = paper_ratio()
    d0 = [r for r in ratio if r["ratio"] is not None and r["j2_order"] == "printed" and r["mu_sign"] == 1]
    ratio_summary = {
        "paper_ratio": pr_, "model_ratio_default": default["K(R5min)"] / default["K(R5max)"],
        "d0_printed_j2_mu_plus_range": [min(r["ratio"] for r in d0), max(r["ratio"] for r in d0)] if d0 else None,
        "n_conventions": len(ratio),
        "n_within_rounding_interval": sum(1 for r in ratio if r["ratio"] is not None and pr_["low"] <= r["ratio"] <= pr_["high"]),
        "by_convention_printed_j2_mu_plus": [r for r in ratio if r["j2_order"] == "printed" and r["mu_sign"] == 1],
        "offsets_that_give_the_paper_ratio": roots,
        "required_Y2_over_Y1_for_d0": required_y2_over_y1(),
        "model_Y2_over_Y1_default": _default_y2_over_y1(),
    }
    notes = [
        "Model = this library with its default conventions (d = 0, branch +1, psi_sign +1, gamma_sign +1, "
        "gamma zero 0, gamma0 = 90 deg, derived R bounds); model values are computed, paper values are read from "
        "data/paper_values.json.",
        "best_single_reading picks, for each number separately, the discrete reading closest to it out of "
        f"{search['n_readings']} readings ({search['n_distinct_outcomes']} distinct outcomes): cherry-picked, not a "
        "reproduction. best_joint_reading is the one reading that is closest on all four independent numbers at once "
        "(smallest worst |log error|).",
        f"best_joint_convention is the same over the {core['n_readings']} d = 0 conventions alone (branch, phi3 "
        "offset, gamma sign and zero, R-bound variant), ranked first by the number of wrong-sign values "
        f"(no convention gives all four positive: {core['n_all_four_positive']} do).",
        "Verdict 'reproduced within printed precision' requires the default model or the best joint reading to be "
        "within half a unit of the paper's last printed digit.",
        "The quantity column identifies each printed bound with an R bound: K(R5min) is shared by the 5- and 4-point "
        "ranges (R4max = R5min, Eq. 38), K(R5max) by the 5- and 3-point ranges (R3min = R5max, Eq. 55).",
    ]
    if fit_summary is not None:
        within = {t: n for t, n in fit_summary.get("n_distinct_within", {}).items()
                  if float(t) != fit_summary.get("match_tol", 0.02)}
        notes.append("Fits of d, alpha and the phi3 offset (convention_search.json 'part4_fits'): "
                     f"{fit_summary.get('n_distinct_matching')} distinct fits match all four independent numbers within "
                     f"{100 * fit_summary.get('match_tol', 0.02):g} %"
                     + (", " + ", ".join(f"{n} within {100 * float(t):g} %" for t, n in within.items()) if within else "")
                     + (f"; the best fit's largest relative error is {100 * fit_summary['best_max_abs_rel_error']:.2f} %"
                        if fit_summary.get("best_max_abs_rel_error") is not None else "")
                     + ". A fit of unstated parameters, not a reproduction.")
    return {
        "_about": "Reproduction of Section 5 of Cui, Yan, Hu, Chu (Table 1, mu = 0.5, r_obj = 1.5): every K bound the "
                  "paper reports against this model. Generated by scripts/search_conventions.py with "
                  "springgrasp.reproduction.build_table; paper values from paper_values.json.",
        "inputs": inp,
        "quantities": list(QUANTITIES),
        "rows": rows,
        "consistency": cons,
        "r4min_printed_vs_derived": r4,
        "ratio_test": ratio_summary,
        "pose_diagnostics_default": pose_diagnostics(),
        "readings_searched": readings_searched(),
        "closure_d0": _closure_table(),
        "optimum_ranges": [dict(o, evaluated=False, note="from the stability-area metric (Eq. 63, Figs. 16-23); "
                                "not evaluated by this table") for o in pv.get("k_optimum", [])],
        "notes": notes,
    }
