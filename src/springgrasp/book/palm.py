"""The tables and quoted numbers of the chapter on the palm (:mod:`springgrasp.palm`)."""
from __future__ import annotations

import math
from typing import Any, Mapping

import numpy as np

from ..palm import TIP, palm_grasps, palm_k_interval, palm_window_measure
from ._common import _K
from .table import Column, Table

__all__ = ["palm_fingers", "palm_finger_table", "palm_starts_table", "palm_pick_table", "palm_pick_rows",
           "palm_quotes", "palm_recommendation_quotes", "simulated_grasping_range"]


def palm_fingers() -> dict[str, Any]:
    """The three fingers of the chapter, by name (the book's defaults of :mod:`springgrasp.fingers`)."""
    import springgrasp as sg

    return {"paper's linkage (Table 1)": sg.TABLE1, "four-bar": sg.FourBarFinger(),
            "tendon (r1 0.3, r2 0.15)": sg.TendonFinger(r1=0.3, r2=0.15)}


def simulated_grasping_range(K, S) -> tuple[float, float] | None:
    """The smallest and the largest sampled ``K`` with a positive simulated area [N m/rad] (None if none).

    Parameters
    ----------
    K, S : sequence of float
        Sampled stiffnesses [N m/rad] and simulated areas [rad].
    """
    pos = [k for k, s in zip(K, S) if s > 0]
    return (min(pos), max(pos)) if pos else None


def _interval_text(ivs) -> str:
    if not ivs:
        return "none"
    return ", ".join(f"{a:.3g}-{b:.3g}" if math.isfinite(b) else f"{a:.3g}-inf" for a, b in ivs)


def palm_finger_table(designs: Mapping[str, Mapping[str, Any]], sims: Mapping[str, Any]) -> Table:
    """Per finger: the K with a 3-point grasp on the palm, the K at which the simulated gripper grasps
    (object free), and each metric's 3-point pick with the palm window there.

    Parameters
    ----------
    designs : mapping
        Finger name -> ``{metric: Design}`` (:func:`springgrasp.design.design`).
    sims : mapping
        Finger name -> ``(K, S_sim)`` of the free object's 3-point plane, or None where not simulated.
    """
    fingers = palm_fingers()
    rows = []
    for name, by_metric in designs.items():
        g = fingers[name]
        sim = sims.get(name)
        rng = simulated_grasping_range(*sim) if sim is not None else None
        row = [name, _interval_text(palm_k_interval(g)),
               "not simulated" if sim is None else ("none" if rng is None else f"{rng[0]:.3g}-{rng[1]:.3g}")]
        for metric in ("paper", "coulomb"):
            md = by_metric[metric].grasp_types["3-point"]
            K = md.K_opt if md.feasible else math.nan
            row += [K, palm_grasps(g, K=K).measure if math.isfinite(K) else None]
        rows.append(row)
    return Table([Column("finger"), Column("palm grasp", _K), Column("S_sim > 0", _K),
                  Column("K_opt paper", _K, ".3f"), Column("window", "rad", ".3f"),
                  Column("K_opt Coulomb", _K, ".3f"), Column("window", "rad", ".3f")], rows,
                 notes="3-point grasp, Ta = 1 N m, mu = 0.5, r_obj = 1.5. 'palm grasp': the K at which some "
                       "state of the palm curve is a 3-point grasp on the palm (springgrasp.palm.palm_k_interval); "
                       "'S_sim > 0': the smallest and largest simulated K whose closings of the free object grasp "
                       "in 3 points (MuJoCo, stored); 'window': the measure of theta2 on the palm curve in "
                       "equilibrium at the metric's K_opt (paper: Eq. 63; Coulomb: the Coulomb-aware area).")


def palm_starts_table(cond: Mapping[str, Any]) -> Table:
    """Closings started on the palm (stored, MuJoCo) against the palm window, K by K.

    Parameters
    ----------
    cond : mapping
        The condition ``"on the palm"`` of :func:`springgrasp.sim.verdict.load_conditions`.
    """
    K = cond["K"]
    meas = palm_window_measure(None, K, 1.0, 0.5, cond["r_obj"])
    rows = [[k, float(w), cond["sim"]["3-point"][i], cond["sim"]["3-point_se"][i]] for i, (k, w) in enumerate(zip(K, meas))]
    return Table([Column("K", _K, ".2f"), Column("palm window", "rad", ".3f"),
                  Column("palm starts that grasp", "rad", ".3f"), Column("s.e.", "rad", ".3f")],
                 rows, notes="The paper's finger, mu = 0.5, Ta = 1 N m, r_obj = 1.5. Both columns are measures of "
                             "theta2 along the palm curve: the states in equilibrium (statics), and the starts from "
                             "which the simulated closing ends in a 3-point grasp on a face of the distal phalanx.")


def _agreement(ivs, K, S) -> tuple[int, int]:
    """How many sampled ``K`` have a positive simulated area exactly when they lie in ``ivs``, of how many."""
    inside = [any(a <= k <= b for a, b in ivs) for k in K]
    return sum((s > 0) == i for s, i in zip(S, inside)), len(K)


def palm_quotes(cond: Mapping[str, Any], records: Mapping[str, Mapping[str, Any]], onset: Mapping[str, Any],
                free: Mapping[str, Any], fourbar: Mapping[str, Any], mu: float = 0.5,
                r_obj: float = 1.5) -> dict[str, Any]:
    """The numbers the chapter quotes.

    Parameters
    ----------
    cond : mapping
        The condition ``"on the palm"`` of :func:`springgrasp.sim.verdict.load_conditions`.
    onset : mapping
        Its condition ``"onset"`` (the free object, K close to where the simulated gripper starts to grasp).
    free : mapping
        The main sweep of :func:`springgrasp.sim.compare.load_study` (the paper's finger, object free).
    fourbar : mapping
        :func:`springgrasp.sim.compare.load_finger_study` (the four-bar finger, object free).
    records : mapping
        The records of ``sim_conditions_setups.jsonl`` by key (:func:`springgrasp.sim.area_campaign.read_records`).
    mu, r_obj : float
        Friction coefficient [1] and object radius [L] of the chapter.
    """
    import springgrasp as sg

    w = palm_grasps(None, K=4.0, mu=mu, r_obj=r_obj)
    phi = np.degrees(w.theta1 + w.theta2)[np.isfinite(w.theta1)]
    tol = math.radians(1.0)
    n_face = n_in = 0
    grasped = {}
    for key, rec in records.items():
        setup, m, ta, k, variant, _ = key.split("|")
        if setup != "palm" or variant != "base" or m != f"mu={mu:g}" or ta != "Ta=1.0":
            continue
        K = float(k[2:])
        if rec["o"] == "3-point" and rec["p2"] is not None and rec["p2"] < TIP * 2.0:
            iv = palm_grasps(None, K=K, mu=mu, r_obj=r_obj).intervals
            n_face += 1
            n_in += any(a - tol <= rec["t2"] <= b + tol for a, b in iv)
        grasped.setdefault(K, False)
        grasped[K] |= rec["o"] == "3-point"
    (lo_p, hi_p), = palm_k_interval(None, mu=mu, r_obj=r_obj)
    (lo_f, hi_f), = palm_k_interval(sg.FourBarFinger(), mu=mu, r_obj=r_obj)
    sim_k = [k for k, g in sorted(grasped.items()) if g]
    dry = [k for k, g in sorted(grasped.items()) if not g and k < sim_k[0]]
    meas = palm_window_measure(None, cond["K"], 1.0, mu, r_obj)
    S = np.asarray(cond["sim"]["3-point"])
    big = np.abs(meas - S) > 0.05
    ivs_p, ivs_f = palm_k_interval(None, mu=mu, r_obj=r_obj), palm_k_interval(sg.FourBarFinger(), mu=mu, r_obj=r_obj)
    agree_p = _agreement(ivs_p, free["K"], free["sim"]["3-point"])
    agree_f = _agreement(ivs_f, fourbar["K"], fourbar["sim"]["3-point"])
    oK, oS = onset["K"], onset["sim"]["3-point"]
    first = min(k for k, v in zip(oK, oS) if v > 0)
    last_dry = max(k for k, v in zip(oK, oS) if v == 0 and k < first)
    return {
        "free_agree_paper": agree_p[0], "free_n_paper": agree_p[1],
        "free_agree_fourbar": agree_f[0], "free_n_fourbar": agree_f[1],
        "onset_first_K": first, "onset_last_dry_K": last_dry,
        "onset_window_at_last_dry": float(palm_window_measure(None, [last_dry], 1.0, mu, r_obj)[0]),
        "palm_phi_min_deg": float(phi.min()), "palm_phi_max_deg": float(phi.max()),
        "lift_limit_deg": 90.0 + math.degrees(math.atan(mu)),
        "palm_K_lo_paper": lo_p, "palm_K_hi_paper": hi_p, "palm_K_lo_fourbar": lo_f, "palm_K_hi_fourbar": hi_f,
        "palm_face_ends": n_face, "palm_face_ends_inside": n_in,
        "palm_start_first_K": sim_k[0], "palm_start_last_dry_K": dry[-1],
        "palm_starts_max_gap": float(np.max(np.abs(meas - S)[~big])) if (~big).any() else float("nan"),
        "palm_starts_outlier_K": float(np.asarray(cond["K"])[big][0]) if big.any() else float("nan"),
        "palm_starts_outlier_window": float(meas[big][0]) if big.any() else float("nan"),
        "palm_starts_outlier_sim": float(S[big][0]) if big.any() else float("nan"),
    }


def palm_pick_table(rows) -> Table:
    """The palm-aware metric's 3-point picks and what the simulated gripper does there.

    Parameters
    ----------
    rows : sequence of (finger, pick, K, S_sim, se, S_sim_best, K_best, knife_edge)
        Per pick: the finger's name, which pick (str), ``K`` [N m/rad], the simulated area of the free
        object's 3-point plane there and its standard error [rad], the best simulated area of the
        finger's stored sweep and its ``K``, and whether the design flags the pick as a knife edge.
    """
    out = [[f, pick, K, S, se, S / best if best > 0 else None, best, Kb, edge]
           for f, pick, K, S, se, best, Kb, edge in rows]
    return Table([Column("finger"), Column("pick"), Column("K", _K, ".3f"), Column("S_sim", "rad", ".4f"),
                  Column("s.e.", "rad", ".4f"), Column("of best", "", ".2f"), Column("best S_sim", "rad", ".4f"),
                  Column("at K", _K, ".2f"), Column("knife edge")], out,
                 notes="The palm-aware metric (metric='palm'): 'nominal' is design(..., metric='palm')'s 3-point "
                       "K_opt at mu = 0.5; 'robust' is robust_design(..., metric='palm', mu_range=(0.4, 0.6), "
                       "5 samples)'s K_worst. S_sim: MuJoCo closings of the free object on the 3-point plane at "
                       "that K (stored, the refinement of the finger's reference sweep), against the best of the "
                       "stored sweep (Ta = 1 N m, r_obj = 1.5). 'knife edge': the design's outlook finds the "
                       "area below half its maximum within 1.5 sweep steps of the pick.")


def palm_pick_rows(name: str, g: Any, records: str, levels: int, sweep_K, sweep_S, *, Ta: float = 1.0,
                   mu: float = 0.5, r_obj: float = 1.5, robust_mu: tuple[float, float] = (0.4, 0.6)) -> list:
    """The rows of :func:`palm_pick_table` for one finger: its nominal and robust palm-aware picks.

    Parameters
    ----------
    name : str
        The finger's name in the table.
    g : Finger or None
        The finger.
    records : str
        Name of the stored records of the closings at the picks (a file of ``data/records/``).
    levels : int
        Refinement levels of those closings (the finger's reference sweep's).
    sweep_K, sweep_S : sequence of float
        The finger's stored sweep of the free object's 3-point plane: ``K`` [N m/rad] and ``S_sim`` [rad].
    Ta, mu, r_obj : float
        Motor torque [N m], friction coefficient [1], object radius [L].
    robust_mu : (float, float)
        The friction range of the robust pick.
    """
    from .._stored import stored_path
    from ..design import design, robust_design
    from ..outlook import design_outlook
    from ..sim.area_campaign import Case, campaign_areas

    nominal = design(g, Ta, mu, r_obj, metric="palm")
    robust = robust_design(g, Ta, mu, r_obj, mu_range=robust_mu, n_mu=5, n_r=1, metric="palm")
    edge = design_outlook(nominal, sensitivity=False).picks["3-point"].cliff
    i = int(np.argmax(sweep_S))
    rows = []
    for pick, K in (("nominal", nominal.grasp_types["3-point"].K_opt), ("robust", robust.grasp_types["3-point"].K_worst)):
        case = Case(mu, Ta, float(K), "base", levels)
        a = campaign_areas(stored_path(records), [case], geometry=g, r_obj=r_obj)[case.tag()]
        rows.append((name, pick, float(K), a.area["3-point"], a.std_error["3-point"], float(sweep_S[i]),
                     float(sweep_K[i]), pick == "nominal" and bool(np.isfinite(edge))))
    return rows


def palm_recommendation_quotes(free: Mapping[str, Any], fourbar: Mapping[str, Any]) -> dict[str, Any]:
    """The numbers of the introduction's recommendation: the palm-aware picks of the paper's finger and
    the four-bar and the fraction of the best simulated area each keeps, and the four-bar with the
    object held in space.

    Parameters
    ----------
    free : mapping
        The main sweep of :func:`springgrasp.sim.compare.load_study` (the paper's finger, object free).
    fourbar : mapping
        :func:`springgrasp.sim.compare.load_finger_study` (the four-bar: its ``setups``).
    """
    import springgrasp as sg
    from ..design import design

    p = {r[1]: r for r in palm_pick_rows("paper", None, "sim_palm_design_records.jsonl", 2, free["K"],
                                         free["sim"]["3-point"])}
    f = {r[1]: r for r in palm_pick_rows("four-bar", sg.FourBarFinger(), "sim_palm_design_fourbar_records.jsonl", 1,
                                         fourbar["K"], fourbar["sim"]["3-point"])}
    fixed = fourbar["setups"]["fixed"]
    K_fb_paper = design(sg.FourBarFinger()).grasp_types["3-point"].K_opt
    Kf, Sf = np.asarray(fixed["K"]), np.asarray(fixed["sim"]["3-point"])
    j = int(np.argmin(np.abs(Kf - K_fb_paper)))
    return {
        "rec_K_palm_robust": p["robust"][2], "rec_frac_palm_robust": p["robust"][3] / p["robust"][5],
        "rec_K_palm_nominal": p["nominal"][2], "rec_frac_palm_nominal": p["nominal"][3] / p["nominal"][5],
        "rec_K_fb_palm": f["nominal"][2], "rec_frac_fb_palm": f["nominal"][3] / f["nominal"][5],
        "rec_K_fb_paper": K_fb_paper, "rec_K_fb_fixed_sampled": float(Kf[j]),
        "rec_frac_fb_fixed": float(Sf[j] / Sf.max()), "rec_K_fb_fixed_best": float(Kf[int(np.argmax(Sf))]),
    }
