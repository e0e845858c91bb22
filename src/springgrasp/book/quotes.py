"""The replication at a glance: the numbers the book's introduction quotes.

:func:`at_a_glance` computes (with the library) or reads (from the stored data)
every number of the introduction's summary, by name; the introduction glues
them into its prose with :func:`springgrasp.book.table.quote`.  Nothing here is
typed: the paper's values come from ``data/paper_values.json``, the model's
from :func:`springgrasp.k_ranges` and :func:`springgrasp.design.design`, the
search from ``data/reproduction.json``, the simulation from the stored study
(``data/sim_area.json``).
"""
from __future__ import annotations

import math
from typing import Any

__all__ = ["at_a_glance", "GLANCE_FORMATS", "example_quotes", "replication_quotes", "simulation_quotes",
           "regeneration_quotes", "finger_sim_quotes", "condition_quotes"]

#: Fixed formats of the listing (the drift gate's reference).
GLANCE_FORMATS = {
    "k5_min": ".4f", "k5_max": ".4f", "paper_k5_min": ".4f", "paper_k5_max": ".4f",
    "n_conventions": "d", "n_readings": ",d", "n_within_factor_2": "d", "best_worst_factor": ".3f",
    "paper_ratio": ".4f", "model_ratio": ".4f", "n_kopt4_inside": "d", "n_Ta": "d",
    "kopt3_above_min": ".4f", "kopt3_above_max": ".4f", "k4min_model": ".4f",
    "sim_mu": ".2f", "sim_r_obj": ".2f", "sim_Ta": ".2f", "sim_K_paper": ".2f", "sim_S_paper": ".4f",
    "sim_K_coulomb": ".2f", "sim_regret_coulomb": ".4f", "sim_K_best": ".2f", "sim_S_best": ".4f",
    "sim_n_K": "d", "sim_n_sims": "d", "design_K_coulomb": ".4f", "design_K_paper": ".4f",
}


def at_a_glance(mu: float = 0.5, r_obj: float = 1.5) -> dict[str, Any]:
    """Every number of the introduction's summary, by name (see :data:`GLANCE_FORMATS`).

    Parameters
    ----------
    mu : float
        Friction coefficient of Section 5.
    r_obj : float
        Object radius of Section 5 [L].

    Returns
    -------
    dict
        ``k5_min``, ``k5_max``: this model's 5-point K range at Ta = 1 N m [N m/rad], with
        ``paper_k5_min``, ``paper_k5_max`` the paper's; ``k4min_model``: the model's K(R4min);
        ``n_conventions``, ``n_readings``: the d = 0 conventions and the readings searched,
        ``n_within_factor_2``: readings within a factor 2 of all four numbers,
        ``best_worst_factor``: the best reading's worst factor; ``paper_ratio``,
        ``model_ratio``: K(R5min)/K(R5max); ``n_kopt4_inside`` of ``n_Ta`` motor torques
        with the 4-point optimum inside the paper's range; ``kopt3_above_min``,
        ``kopt3_above_max``: how far above the paper's range the 3-point optimum lies
        (fractions); the simulation (3-point plane of the main sweep): ``sim_mu``,
        ``sim_r_obj``, ``sim_Ta``, ``sim_n_K`` stiffnesses, ``sim_n_sims`` simulations,
        ``sim_K_paper`` / ``sim_S_paper`` (the paper's metric's spring and its simulated
        area), ``sim_K_coulomb`` / ``sim_regret_coulomb`` (the Coulomb-aware metric's spring
        and its fraction of the best area), ``sim_K_best`` / ``sim_S_best``; the design
        tool's 3-point optimum with each metric, ``design_K_paper``, ``design_K_coulomb``.
    """
    from ..design import design
    from ..geometry import TABLE1
    from ..replication import paper_value, range_deviation, stored_design_table, stored_table
    from ..sim.compare import load_study
    from ..stiffness import k_ranges

    kr = k_ranges(TABLE1, Ta=1.0, mu=mu, r_obj=r_obj)
    table = stored_table()
    s = table["search_summary"]
    designs = {Ta: design(Ta=Ta, mu=mu, r_obj=r_obj, n_k=201) for Ta in (0.5, 1.0, 1.5)}
    inside4, above3 = 0, []
    for row in stored_design_table()["rows"]:
        dev = range_deviation(designs[row["Ta"]].grasp_types[row["grasp_type"]].K_opt, *row["paper"])
        if row["grasp_type"] == "4-point":
            inside4 += dev == 0
        else:
            above3.append(dev)
    study = load_study()
    main = study["sweeps"]["main"]
    cmp3 = main["compare"]["3-point"]
    coulomb = design(Ta=1.0, mu=mu, r_obj=r_obj, metric="coulomb").grasp_types["3-point"]
    return {
        "k5_min": float(kr["5-point"].K_at_R_min), "k5_max": float(kr["5-point"].K_at_R_max),
        "paper_k5_min": paper_value("K5_min_Ta1"), "paper_k5_max": paper_value("K5_max_Ta1"),
        "k4min_model": float(kr["4-point"].K_at_R_min),
        "n_conventions": s["conventions_d0"]["n_readings"],
        "n_readings": s["conventions_and_readings_d0"]["n_readings"],
        "n_within_factor_2": s["conventions_and_readings_d0"]["n_all_four_within_factor_2"],
        "best_worst_factor": s["best_joint_readings_d0"]["worst_factor"],
        "paper_ratio": table["ratio_test"]["paper_ratio"]["value"],
        "model_ratio": table["ratio_test"]["model_ratio_default"],
        "n_kopt4_inside": int(inside4), "n_Ta": len(designs),
        "kopt3_above_min": min(above3), "kopt3_above_max": max(above3),
        "sim_mu": main["mu"], "sim_r_obj": study["config"]["r_obj"], "sim_Ta": main["Ta"],
        "sim_n_K": len(main["K"]), "sim_n_sims": int(sum(main["n_sims"])),
        "sim_K_paper": cmp3["metrics"]["paper"]["K_opt"], "sim_S_paper": cmp3["metrics"]["paper"]["S_sim_at_K_opt"],
        "sim_K_coulomb": cmp3["metrics"]["coulomb"]["K_opt"], "sim_regret_coulomb": cmp3["metrics"]["coulomb"]["regret"],
        "sim_K_best": cmp3["K_opt_sim"], "sim_S_best": cmp3["S_sim_max"],
        "design_K_paper": designs[1.0].grasp_types["3-point"].K_opt, "design_K_coulomb": coulomb.K_opt,
    }


def example_quotes(designs: dict[float, Any]) -> dict[str, Any]:
    """The numbers the Section 5 chapter quotes, by name.

    Parameters
    ----------
    designs : dict
        ``Ta -> springgrasp.design.design(Ta=Ta, mu=0.5, r_obj=1.5)`` for Ta = 0.5, 1, 1.5 N m.

    Returns
    -------
    dict
        ``kopt3_above_min``, ``kopt3_above_max``: how far above the paper's ranges the 3-point
        optima lie (fractions); ``kopt4_rule_min``, ``kopt4_rule_max``: the 4-point optimum over
        the theta1 rules [N m/rad at Ta = 1]; ``fit2_d`` (the second-best fit's d [L]) with
        ``fit2_kopt4_min/max`` and ``fit2_kopt3_min/max`` over the theta1 rules; ``fit1_d``;
        ``plateau_lo``, ``plateau_hi``: the K interval with S >= 0.99 S_max (3-point, Ta = 1);
        ``k_touch3``: the K at which the 3-point curve first touches p2 = L2 (Ta = 1);
        ``paper_opt3_hi_scaled``: 1.5 times the upper end of the paper's 3-point range at
        Ta = 1, with ``paper_opt3_hi_Ta1p5`` the upper end it prints at Ta = 1.5 N m.
    """
    from ..replication import paper_optimum_ranges, range_deviation, stored_design_table

    st = stored_design_table()
    above3 = [range_deviation(designs[r["Ta"]].grasp_types[r["grasp_type"]].K_opt, *r["paper"])
              for r in st["rows"] if r["grasp_type"] == "3-point"]
    rules4 = st["sensitivity_of_K_opt_over_Ta"]["theta1_rule_d0"]["4-point"].values()
    fit1, fit2 = st["sensitivity_of_K_opt_over_Ta"]["best_fits"][:2]
    row3 = next(r for r in st["rows"] if r["id"] == "Kopt3_Ta1")
    lo, hi = row3["near_optimal_S_ge_0.99_S_max"]
    p1, p15 = paper_optimum_ranges(Ta=1.0), paper_optimum_ranges(Ta=1.5)
    return {
        "kopt3_above_min": min(above3), "kopt3_above_max": max(above3),
        "kopt4_rule_min": min(rules4), "kopt4_rule_max": max(rules4),
        "fit1_d": fit1["d"], "fit2_d": fit2["d"],
        "fit2_kopt4_min": min(fit2["K_opt_over_Ta"]["4-point"].values()),
        "fit2_kopt4_max": max(fit2["K_opt_over_Ta"]["4-point"].values()),
        "fit2_kopt3_min": min(fit2["K_opt_over_Ta"]["3-point"].values()),
        "fit2_kopt3_max": max(fit2["K_opt_over_Ta"]["3-point"].values()),
        "plateau_lo": lo, "plateau_hi": hi, "k_touch3": row3["K_touch"],
        "paper_opt3_hi_scaled": 1.5 * p1["3-point"][1], "paper_opt3_hi_Ta1p5": p15["3-point"][1],
    }


def _eq14_consistent_r5_min(mu: float, r_obj: float) -> float:
    """R5min of Eq. (37) with C_F2 of Eq. (14) given the friction direction of Eq. (2)."""
    from .. import grasptypes, statics
    from ..geometry import TABLE1

    g = TABLE1
    pose = grasptypes.five_point_pose(g, r_obj=r_obj)
    t1, t2 = float(pose.theta1), float(pose.theta2)
    cf1 = statics.c_f1(t1, mu)
    cf2 = statics.c_f2(t1, t2, -mu)  # cos(t1 + t2) + mu sin(t1 + t2)
    p2 = g.L1 - g.L0
    return float(p2 * cf1 / ((p2 + g.L1 * statics.friction_lever(t2, mu)) * cf1 - g.L0 * cf2))


def replication_quotes(mu: float = 0.5, r_obj: float = 1.5) -> dict[str, Any]:
    """The numbers the replication report quotes, by name (stored search and fits, computed bounds).

    Parameters
    ----------
    mu : float
        Friction coefficient of Section 5.
    r_obj : float
        Object radius of Section 5 [L].

    Returns
    -------
    dict
        The search (``n_conventions``, ``n_readings``), the ratio test (``paper_ratio``;
        ``off_b1``, ``off_bm1``: the phi3 offsets [deg] that would give the paper's ratio with
        J2 as printed and mu > 0 on branch +1 / -1, ``psi_b1``, ``psi_bm1`` the psi they imply;
        ``off_neg_b1``, ``off_neg_bm1`` with mu < 0; ``n_offsets`` over all readings;
        ``off_near``, ``psi_near``: the one near a plausible value (branch -1, J2 transposed);
        ``ratio_near_at_120``, ``ratio_near_rel``: that reading's ratio at psi = 120 deg and its
        relative difference, ``ratio_near_slope`` that difference per degree of psi), the two best fits (``fit1_d``, ``fit1_alpha``, ``fit1_offset``,
        ``fit2_*``; ``fit_r4r3_err``: their largest error on K(R4min), K(R3max);
        ``fit_r5_err_min/max``: their errors on the 5-point pair), the paper's optimal ranges
        scaled to Ta = 1.5 N m (``scaled3_lo/hi``, ``scaled4_lo/hi``) against those printed
        (``printed3_lo/hi``, ``printed4_lo/hi``), the misprints (``r4_limit_printed``,
        ``r4_limit_derived``, ``r4min_printed``, ``r4min_derived``, ``r4min_rel``,
        ``k4min_rel``), ``r5min_consistent`` and ``r5max`` (Eq. 14 with the friction of
        Eq. 2), and ``k4min_model`` (K(R4min), default conventions) [N m/rad].
    """
    from .. import grasptypes, rbounds
    from ..geometry import TABLE1
    from ..replication import paper_optimum_ranges, read_data, stored_table

    table = stored_table()
    search = read_data("convention_search")
    offs = search["part3_ratio_test"]["offsets_giving_paper_ratio"]

    def off(branch: int, j2: str, mu_sign: int) -> dict[str, Any]:
        return next(o for o in offs if o["branch"] == branch and o["j2_order"] == j2 and o["mu_sign"] == mu_sign)

    near = min((o for o in offs if o["j2_order"] != "printed"),
               key=lambda o: abs(o["psi_deg_if_psi_sign_plus"] - TABLE1.psi_deg))
    conv_near = next(c for c in search["part3_ratio_test"]["conventions"]
                     if c["branch"] == near["branch"] and c["j2_order"] == near["j2_order"]
                     and c["mu_sign"] == near["mu_sign"] and c["phi3_offset_deg"] == TABLE1.psi_deg - 180.0)
    fits = search["part4_fits"]["best_distinct"][:2]
    r4r3 = max(abs(f["rel_errors"][q]) for f in fits for q in ("K(R4min)", "K(R3max)"))
    r5 = [abs(f["rel_errors"][q]) for f in fits for q in ("K(R5min)", "K(R5max)")]
    p1, p15 = paper_optimum_ranges(Ta=1.0), paper_optimum_ranges(Ta=1.5)
    lim = {v: grasptypes.object_size_limits(TABLE1, v)["4-point"].r_max for v in ("derived", "printed")}
    r4 = table["r4min_printed_vs_derived"]
    out = {
        "n_conventions": table["search_summary"]["conventions_d0"]["n_readings"],
        "n_readings": table["search_summary"]["conventions_and_readings_d0"]["n_readings"],
        "paper_ratio": table["ratio_test"]["paper_ratio"]["value"],
        "n_offsets": len(offs),
        "off_near": near["phi3_offset_deg"], "psi_near": near["psi_deg_if_psi_sign_plus"],
        "ratio_near_at_120": conv_near["ratio"], "ratio_near_rel": conv_near["rel_error"],
        "ratio_near_slope": conv_near["rel_error"] / abs(near["phi3_offset_deg"] - conv_near["phi3_offset_deg"]),
        "fit_r4r3_err": r4r3, "fit_r5_err_min": min(r5), "fit_r5_err_max": max(r5),
        "scaled3_lo": 1.5 * p1["3-point"][0], "scaled3_hi": 1.5 * p1["3-point"][1],
        "scaled4_lo": 1.5 * p1["4-point"][0], "scaled4_hi": 1.5 * p1["4-point"][1],
        "printed3_lo": p15["3-point"][0], "printed3_hi": p15["3-point"][1],
        "printed4_lo": p15["4-point"][0], "printed4_hi": p15["4-point"][1],
        "r4_limit_printed": float(lim["printed"]), "r4_limit_derived": float(lim["derived"]),
        "r4min_printed": r4["printed"]["R4min"], "r4min_derived": r4["derived"]["R4min"],
        "r4min_rel": r4["R4min_rel_difference_printed_vs_derived"],
        "k4min_rel": r4["printed"]["K(R4min)_default_conventions"] / r4["derived"]["K(R4min)_default_conventions"] - 1,
        "r5min_consistent": _eq14_consistent_r5_min(mu, r_obj),
        "r5max": float(rbounds.r5_max(TABLE1, mu, r_obj).R),
        "k4min_model": r4["derived"]["K(R4min)_default_conventions"],
    }
    for name, (b, j2, s) in {"b1": (1, "printed", 1), "bm1": (-1, "printed", 1),
                             "neg_b1": (1, "printed", -1), "neg_bm1": (-1, "printed", -1)}.items():
        o = off(b, j2, s)
        out[f"off_{name}"] = o["phi3_offset_deg"]
        out[f"psi_{name}"] = o["psi_deg_if_psi_sign_plus"]
    for i, f in enumerate(fits, 1):
        out[f"fit{i}_d"], out[f"fit{i}_alpha"], out[f"fit{i}_offset"] = f["d"], f["alpha_deg"], f["phi3_offset_deg"]
    return out


def _t2_at_five_point(K: float, Ta: float, r_obj: float) -> float:
    """T2 [N m] of Eq. (10) at the 5-point pose of Table 1 for a spring K."""
    from .. import grasptypes, kinematics, statics
    from ..geometry import TABLE1

    pose5 = grasptypes.five_point_pose(TABLE1, r_obj=r_obj)
    pose = kinematics.solve_linkage(float(pose5.theta1), float(pose5.theta2), TABLE1)
    X1, Y1, X2, Y2 = kinematics.j2_entries(pose, TABLE1)
    _, T2 = statics.joint_torques(Ta, statics.spring_torque(K, pose.gamma, TABLE1), X1, Y1, X2, Y2)
    return float(T2)


def simulation_quotes(doc: dict[str, Any], study: dict[str, Any]) -> dict[str, Any]:
    """The numbers the simulation chapter quotes, by name, from the stored campaign and study.

    Parameters
    ----------
    doc : dict
        :func:`springgrasp.sim.outcome_map.load_campaign`.
    study : dict
        :func:`springgrasp.sim.compare.load_study`.

    Returns
    -------
    dict
        Settings of the closing (``settle_speed`` [1/tau], ``hold``, ``lost`` [tau], ``object_mass``),
        the campaign (``campaign_wall`` [s], ``closing_median``, ``closing_max`` [s], ``theta2_grid_max``
        [deg], ``unsettled_max`` of ``unsettled_n`` closings of one K, ``unsettled_frac``), geometry
        (``clear_frac90``: the smallest p2/L2 at which the cylinder clears the proximal phalanx at
        theta2 = 90 deg, roughly; ``theta2_5pt`` [deg]; ``K_t2_neg``: the largest campaign K with
        T2 < 0 at the 5-point pose, ``t2_at_k6`` [N m] at the next), agreements (``coul_agree_a``,
        ``coul_agree_b`` at the two stiffest campaign K, ``fixed_err_max``, ``eq16_lo``, ``eq16_hi``), the
        study (``n_theta``, ``n_refined``, ``closing_mean`` [s]; ``K_paper``, ``K_coulomb``, ``K_best``,
        ``regret_coulomb``, ``sp_coulomb``, ``sp_paper``, ``sp_fixed``; ``K_collapse_lo``/``hi``: where
        the face-contact area collapses; ``K_last``; ``s4_max`` [rad]; the Ta check ``z_tip_max``,
        ``K_face_ok``, the two K/Ta beyond it ``z_bad1_K``, ``z_bad2_K`` with their ``z_bad1``, ``z_bad2``; the mu sweep ``mu_K_best``, ``mu_K_coulomb``,
        ``mu_regret_coulomb``, ``mu_K_paper``, ``mu_regret_paper``, ``mu_sp_paper``, ``mu_sp_coulomb``;
        halving: ``h_K1`` .. ``h_K4``, ``h_rate_K``, ``h_damp_max``, ``h_damp_base8``,
        ``h_damp_var8``), and the Coulomb metric's sampling (``coulomb_n_theta``, ``coulomb_n_p``,
        ``coulomb_levels``: the base grid and its splits at the boundary; ``coulomb_n_k``,
        ``coulomb_n_k_robust``: the sweep; ``coulomb_rounds``, ``coulomb_rounds_robust``: the
        refinement of the optimum).
    """
    from ..design import COULOMB_GRID, COULOMB_N_K, COULOMB_ROUNDS
    from ..geometry import TABLE1

    cfg, S = doc["config"], doc["summary"]
    p = cfg["params"]
    Ks = [float(k) for k in cfg["K_values"]]
    t2 = {K: _t2_at_five_point(K, cfg["Ta"], cfg["r_obj"]) for K in Ks}
    k_neg = max(K for K in Ks if t2[K] < 0)
    k_next = min(K for K in Ks if K > k_neg)
    counts = S["counts"]["free"]
    n_grid = len(cfg["theta2_deg"]) * len(cfg["p2_frac"])
    unsettled = max(n_grid - c["settled"] for c in counts.values())
    agree = S["agreement"]["free"]
    ka, kb = sorted(agree, key=float)[-2:]
    eqe = S["equilibrium_error"]["fixed"]
    e16 = [v for e in eqe.values() for v in (e["eq16_4point_abs_over_L2"]["median"],) if v is not None]
    from .. import grasptypes

    main, mu, fixed = (study["sweeps"][k] for k in ("main", "mu", "fixed"))
    c3, m3 = main["compare"]["3-point"], mu["compare"]["3-point"]
    K = main["K"]
    s3 = main["sim"]["3-point"]
    i_best = max(range(len(K)), key=lambda i: s3[i])
    i_coll = next(i for i in range(i_best + 1, len(K)) if s3[i] < 0.5 * s3[i_best])
    z = {r["K_over_Ta"]: r for r in study["k_over_ta"]}
    zf = lambda r, gt: abs(r[gt]["diff"] / r[gt]["se"]) if r[gt]["se"] > 0 else 0.0
    bad = sorted(k for k, r in z.items() if zf(r, "3-point") >= 1)
    face_ok = max(k for k, r in z.items() if all(zf(z[j], "3-point") < 1 for j in z if j <= k))
    hk = study["config"]["halving_K"]
    h = study["halving"]
    rate_changed = [float(k) for k, x in h["closing_rate/2"].items() if x["n"] != x["same_label"]]
    damp8 = h["damping/2"][next(k for k in h["damping/2"] if float(k) == c3["K_opt_sim"])]["area_checker"]
    out = {
        "settle_speed": p["settle_speed"], "hold": p["hold"], "lost": p["lost"], "object_mass": p["object_mass"],
        "campaign_wall": S["total_wall_time_s"], "closing_median": S["time_per_sim"]["median_s"],
        "closing_max": S["time_per_sim"]["max_s"], "theta2_grid_max": max(cfg["theta2_deg"]),
        "unsettled_max": unsettled, "unsettled_n": n_grid, "unsettled_frac": unsettled / n_grid,
        "clear_frac90": cfg["r_obj"] * math.tan(math.radians(45.0)) / TABLE1.L2,
        "theta2_5pt": math.degrees(float(grasptypes.five_point_pose(TABLE1, r_obj=cfg["r_obj"]).theta2)),
        "K_t2_neg": k_neg, "K_t2_next": k_next, "t2_at_k6": t2[k_next],
        "coul_agree_a": agree[ka]["cylinder_coulomb"]["stability_agreement"],
        "coul_agree_b": agree[kb]["cylinder_coulomb"]["stability_agreement"],
        "fixed_err_max": max(e["vs_coulomb_final_p2_over_L2"]["max"] for e in eqe.values()
                             if e["vs_coulomb_final_p2_over_L2"]["max"] is not None),
        "eq16_lo": min(e16), "eq16_hi": max(e16),
        "n_theta": study["config"]["plane"]["n_theta"],
        "n_refined": study["config"]["plane"]["n_theta"] * 2 ** study["config"]["sweeps"]["main"]["levels"],
        "closing_mean": study["records"]["sim_cpu_s"] / study["records"]["n_records"],
        "K_paper": c3["metrics"]["paper"]["K_opt"], "K_coulomb": c3["metrics"]["coulomb"]["K_opt"],
        "K_best": c3["K_opt_sim"], "regret_coulomb": c3["metrics"]["coulomb"]["regret"],
        "sp_coulomb": c3["metrics"]["coulomb"]["spearman"], "sp_paper": c3["metrics"]["paper"]["spearman"],
        "sp_fixed": fixed["compare"]["3-point"]["metrics"]["coulomb_feasible"]["spearman"],
        "K_collapse_lo": K[i_coll - 1], "K_collapse_hi": K[i_coll], "K_last": K[-1],
        "s4_max": max(main["sim"]["4-point"]),
        "z_tip_max": max(zf(r, "3-point+tip") for r in z.values()), "K_face_ok": face_ok,
        "z_bad1_K": bad[0], "z_bad1": zf(z[bad[0]], "3-point"),
        "z_bad2_K": bad[1], "z_bad2": zf(z[bad[1]], "3-point"),
        "mu_K_best": m3["K_opt_sim"], "mu_K_coulomb": m3["metrics"]["coulomb"]["K_opt"],
        "mu_regret_coulomb": m3["metrics"]["coulomb"]["regret"], "mu_K_paper": m3["metrics"]["paper"]["K_opt"],
        "mu_regret_paper": m3["metrics"]["paper"]["regret"], "mu_sp_paper": m3["metrics"]["paper"]["spearman"],
        "mu_sp_coulomb": m3["metrics"]["coulomb"]["spearman"],
        "h_rate_K": rate_changed[0] if len(rate_changed) == 1 else None, "h_n_rate": len(rate_changed),
        "h_damp_max": max(x["n"] - x["same_label"] for x in h["damping/2"].values()),
        "h_damp_base8": damp8["base"]["3-point"], "h_damp_var8": damp8["variant"]["3-point"],
        "coulomb_n_theta": COULOMB_GRID[0], "coulomb_n_p": COULOMB_GRID[1], "coulomb_levels": COULOMB_GRID[2],
        "coulomb_n_k": COULOMB_N_K[0], "coulomb_n_k_robust": COULOMB_N_K[1],
        "coulomb_rounds": COULOMB_ROUNDS[0], "coulomb_rounds_robust": COULOMB_ROUNDS[1],
    }
    for i, k in enumerate(hk, 1):
        out[f"h_K{i}"] = k
    return out


def regeneration_quotes(doc: dict[str, Any] | None = None) -> dict[str, Any]:
    """The numbers the simulation chapter quotes on how the stored closings regenerate.

    Parameters
    ----------
    doc : dict, optional
        :func:`springgrasp.sim.regeneration.load_regeneration` (default: the stored measurement).

    Returns
    -------
    dict
        ``reg_n`` (sample size); from the stored starts ``reg0_same`` (outcomes as stored) and
        ``reg0_state`` (end states within ``reg_floor`` [rad, L]); from starts ``reg_eps`` [rad, L]
        away ``regp_same``, ``regp_dec`` (decided records), ``regp_dec_same``, ``regp_diff`` (outcomes
        that changed), ``regp_diff_unsettled`` (of them, in closings that had not settled),
        ``regp_state``, ``regp_settled``, ``regp_settled_state``.
    """
    from ..sim.regeneration import END_STATE_FLOOR, PERTURBATION, load_regeneration

    doc = load_regeneration() if doc is None else doc
    base, pert = doc["runs"]
    if base["perturbation"] != 0.0 or pert["perturbation"] != PERTURBATION:
        raise ValueError("the stored regeneration measurement is not of the stored and the perturbed starts")
    return {"reg_n": doc["sample"], "reg0_same": base["n_same_outcome"], "reg0_state": base["n_same_end_state"],
            "reg_eps": PERTURBATION, "reg_floor": END_STATE_FLOOR, "regp_same": pert["n_same_outcome"],
            "regp_dec": pert["n_decided"], "regp_dec_same": pert["n_decided_same_outcome"],
            "regp_diff": len(pert["differing"]), "regp_diff_unsettled": sum(not d["settled"] for d in pert["differing"]),
            "regp_state": pert["n_same_end_state"], "regp_settled": pert["n_settled"],
            "regp_settled_state": pert["n_settled_same_end_state"]}


def finger_sim_quotes(doc: dict[str, Any] | None = None) -> dict[str, Any]:
    """The numbers the chapter on other fingers quotes from the four-bar finger's S_sim(K).

    Parameters
    ----------
    doc : dict, optional
        :func:`springgrasp.sim.compare.load_finger_study` (default: the stored document).

    Returns
    -------
    dict
        3-point plane: ``fb_K_sim`` and ``fb_S_sim`` (the simulated optimum on the K grid [N m/rad],
        its S_sim [rad]), ``fb_K_next`` and ``fb_S_next`` (the runner-up), ``fb_se_max`` (the larger
        standard error of the two [rad]), ``fb_K_paper`` and ``fb_K_coulomb`` (each metric's best K on
        the grid), ``fb_S_at_paper`` (S_sim there), ``fb_sp_paper``, ``fb_sp_coulomb`` (rank
        correlations with S_sim), ``fb_K_lo``, ``fb_K_hi`` (the K range with S_sim > 0), ``fb_S4_max``
        (the largest S_sim of the 4-point plane); ``fb_n`` closings; ``fb_ratio`` = ``fb_K_sim / fb_K_paper``.
    """
    from ..sim.compare import load_finger_study

    doc = load_finger_study() if doc is None else doc
    Ks, s3, se3 = doc["K"], doc["sim"]["3-point"], doc["sim"]["3-point_se"]
    c = doc["compare"]["3-point"]
    order = sorted(range(len(Ks)), key=lambda i: (-s3[i], Ks[i]))
    i, j = order[0], order[1]
    pos = [K for K, s in zip(Ks, s3) if s > 0]
    return {"fb_K_sim": Ks[i], "fb_S_sim": s3[i], "fb_K_next": Ks[j], "fb_S_next": s3[j],
            "fb_se_max": max(se3[i], se3[j]), "fb_K_paper": c["metrics"]["paper"]["K_opt"],
            "fb_K_coulomb": c["metrics"]["coulomb"]["K_opt"], "fb_S_at_paper": c["metrics"]["paper"]["S_sim_at_K_opt"],
            "fb_sp_paper": c["metrics"]["paper"]["spearman"], "fb_sp_coulomb": c["metrics"]["coulomb"]["spearman"],
            "fb_K_lo": min(pos), "fb_K_hi": max(pos), "fb_S4_max": max(doc["sim"]["4-point"]), "fb_n": doc["n_records"],
            "fb_ratio": Ks[i] / c["metrics"]["paper"]["K_opt"]}


def condition_quotes(doc: dict[str, Any] | None = None) -> dict[str, Any]:
    """The numbers the simulation chapter quotes from the design of experiments.

    Parameters
    ----------
    doc : dict, optional
        :func:`springgrasp.sim.verdict.load_conditions` (default: the stored document).

    Returns
    -------
    dict
        ``c_n`` conditions judged; per metric ``m`` in ``paper``, ``coulomb`` and verdict ``v`` in
        ``holds``, ``fails``, ``untestable``, ``nochoice``: ``c_{m}_{v}`` (3-point plane) and
        ``c4_{m}_{v}`` (4-point plane) counts of the design's choice, ``ca_{m}_{v}`` and ``c4a_{m}_{v}`` of
        the area's maximiser on every simulated K; the reference (``ref_K_best``, ``ref_S_max``, ``ref_err``
        [rad] there, ``ref_paper_K``, ``ref_paper_frac``, ``ref_coulomb_K``, ``ref_coulomb_frac``,
        ``ref_coulomb_regret`` and ``ref_coulomb_regret_err`` [rad], the rank correlations
        ``ref_sp_paper``, ``ref_sp_paper_band``, ``ref_sp_coulomb``, ``ref_sp_coulomb_band``); the onset
        (``onset_K_first``: the smallest K with S_sim > 0, ``onset_K_last0``: the largest K below it,
        ``onset_K_lib``: the library's K_opt, ``onset_S_lib`` [rad] S_sim there, ``onset_S_3``
        [rad] at K = 3, ``onset_paper_flat``: the paper's S at K = 3 over its largest on the onset sweep,
        ``onset_paper_drop`` = 1 - that, ``onset_frac_3``: S_sim at K = 3 over the reference's largest);
        the pinch at K = 2.5 of the reference (``pinch_n`` of ``pinch_total`` closings end as a 2-point
        hold with the distal joints on their stops, ``pinch_off`` off them); the settable states at K = 2.5
        about the angle where F2 turns positive (``rel_area_pressing``, ``rel_area_opening`` [rad],
        ``rel_theta_max`` [deg]: :func:`springgrasp.sim.verdict.settable_release`); every closing at K in
        [7, 9.5] run to rest against the early decision (``rest_n`` cells, ``rest_same`` labels and
        ``rest_same_outcome`` outcomes unchanged, ``rest_worst_K`` with ``rest_worst_changed`` of
        ``rest_worst_n``); ``sys_max`` [rad] the largest systematic spread
        and the K where it is (``sys_max_K``); the design (``n_curve`` starts per curve, ``tip_lo``,
        ``tip_hi`` thresholds, ``n_seeds``, the onset's ``onset_K_lo``, ``onset_K_hi``, ``onset_step``,
        ``n_shifted`` K of the shifted grid, ``rest_K_lo``, ``rest_K_hi``, ``n_radii``, the band of the
        second rank correlation ``band_lo``, ``band_hi``); the campaign (``camp_closings``, ``camp_wall_min``,
        ``camp_cpu_h``); ``c_{m}_other`` (and ``c4_...``): the conditions judged neither way;
        ``ref_paper_band_drop``: the fall of the paper's S over the band; ``coul_frac_min``,
        ``coul_frac_max``: the Coulomb-aware choice's fraction of the best across the reference, its
        variants and pymunk; ``fixed_paper_frac``; on the palm, ``palm_paper_curve_max`` (the most starts
        the paper's metric labels stable [rad]), ``palm_coulomb_curve_8`` and ``palm_sim_8`` at the reference's best K;
        ``cell0_area`` [rad] of a level-0 cell; ``n_seeds_sim`` random states simulated per onset K;
        ``r1_coulomb_area_frac``: at r_obj = 1, S_sim at the Coulomb-aware area's own
        maximiser over the best.
    """
    from ..sim.verdict import load_conditions

    doc = load_conditions() if doc is None else doc
    conds = doc["conditions"]
    q: dict[str, Any] = {"c_n": len(conds)}
    for pre, gt in (("c", "3-point"), ("c4", "4-point")):
        for m in ("paper", "coulomb"):
            for v in ("holds", "fails", "untestable", "no choice"):
                for suffix, key in (("", "verdict"), ("a", "verdict_area")):
                    q[f"{pre}{suffix}_{m}_{v.replace(' ', '')}"] = sum(c["judged"][gt]["metrics"][m][key] == v
                                                                      for c in conds.values())
    for pre, gt in (("c", "3-point"), ("c4", "4-point")):
        for m in ("paper", "coulomb"):
            q[f"{pre}_{m}_other"] = q["c_n"] - q[f"{pre}_{m}_holds"] - q[f"{pre}_{m}_fails"]
    ref = conds["reference"]
    j = ref["judged"]["3-point"]
    i_best = ref["K"].index(j["K_opt_sim"])
    q.update({"ref_K_best": j["K_opt_sim"], "ref_S_max": j["S_sim_max"], "ref_err": j["error"][i_best]})
    for m in ("paper", "coulomb"):
        x = j["metrics"][m]
        q.update({f"ref_{m}_K": x["K_opt"], f"ref_{m}_frac": x["fraction"], f"ref_{m}_regret": x["regret"],
                  f"ref_{m}_regret_err": x["regret_error"], f"ref_sp_{m}": x["spearman"],
                  f"ref_sp_{m}_band": x["spearman_band"]})
    on = conds["onset"]
    s = on["sim"]["3-point"]
    first = next(i for i, v in enumerate(s) if v > 0)
    from ..sim.conditions import K_ONSET

    K_lib = next(K for K in on["K"] if K not in K_ONSET)  # the library's K_opt, added to the onset's grid
    paper = on["metrics"]["3-point"]["paper"]
    q.update({"onset_K_first": on["K"][first], "onset_K_last0": on["K"][first - 1] if first else None,
              "onset_K_lib": K_lib, "onset_S_lib": s[on["K"].index(K_lib)], "onset_S_3": s[on["K"].index(3.0)],
              "onset_paper_flat": paper[on["K"].index(3.0)] / max(paper),
              "onset_paper_drop": 1.0 - paper[on["K"].index(3.0)] / max(paper),
              "onset_frac_3": s[on["K"].index(3.0)] / j["S_sim_max"]})
    # the reference's paper's S over the band, the Coulomb-aware choice across the variants and engines
    pap = ref["metrics"]["3-point"]["paper"]
    lo, hi = doc["K_band"]
    q["ref_paper_band_drop"] = 1.0 - pap[ref["K"].index(hi)] / pap[ref["K"].index(lo)]
    same_closing = ("reference", "threshold 0.97", "threshold 0.999", "to rest", "Ta ramp", "step", "pymunk")
    fr = [conds[n]["judged"]["3-point"]["metrics"]["coulomb"]["fraction"] for n in same_closing if n in conds]
    q.update({"coul_frac_min": min(fr), "coul_frac_max": max(fr)})
    q["fixed_paper_frac"] = conds["fixed object"]["judged"]["3-point"]["metrics"]["paper"]["fraction"]
    palm = conds.get("on the palm")
    if palm is not None:
        k8 = palm["K"].index(q["ref_K_best"])
        q.update({"palm_paper_curve_max": max(palm["metrics_on_curve"]["3-point"]["paper"]),
                  "palm_coulomb_curve_8": palm["metrics_on_curve"]["3-point"]["coulomb"][k8],
                  "palm_sim_8": palm["sim"]["3-point"][k8]})
    from ..sim.area import plane_grid
    from ..sim.area_campaign import read_records
    from ..sim.conditions import GROUPS, condition_cases

    q["cell0_area"] = plane_grid().cell_area(0)
    _, recs = read_records(GROUPS["reference"].path())
    onset_case = next(c for c in condition_cases("onset")[1] if c.K == q["onset_K_last0"])
    q["n_seeds_sim"] = sum(1 for k in recs if k.startswith(onset_case.sim_tag() + "|-1|"))
    r1 = conds.get("r_obj 1")
    if r1 is not None:
        q["r1_coulomb_area_frac"] = r1["judged"]["3-point"]["metrics"]["coulomb"]["fraction_area"]
    out25 = ref["outcomes"][ref["K"].index(2.5)]
    q.update({"pinch_n": out25.get("2-point (on stop)", 0), "pinch_total": sum(out25.values()),
              "pinch_off": out25.get("2-point", 0)})
    from ..sim.verdict import settable_release

    rel = settable_release(2.5, levels=3)
    q.update({"rel_area_pressing": rel["area_pressing"], "rel_area_opening": rel["area_opening"],
              "rel_theta_max": rel["theta2_max_pressing"]})
    rest = doc.get("label_checks", {}).get("to rest", {})
    if rest:
        q.update({"rest_n": sum(v["n"] for v in rest.values()), "rest_same": sum(v["same_label"] for v in rest.values()),
                  "rest_same_outcome": sum(v["same_outcome"] for v in rest.values())})
        worst = max(rest, key=lambda k: rest[k]["n"] - rest[k]["same_label"])
        q.update({"rest_worst_K": float(worst), "rest_worst_changed": rest[worst]["n"] - rest[worst]["same_label"],
                  "rest_worst_n": rest[worst]["n"]})
    sp = doc["systematic"]["3-point"]
    k = max(range(len(sp["spread"])), key=lambda i: sp["spread"][i])
    q.update({"sys_max": sp["spread"][k], "sys_max_K": sp["K"][k]})
    from ..sim.conditions import N_CURVE, conditions

    cs = conditions()
    q.update({"n_curve": N_CURVE, "tip_lo": cs["threshold 0.97"].tip, "tip_hi": cs["threshold 0.999"].tip,
              "n_seeds": cs["onset"].seeds, "onset_K_lo": K_ONSET[0], "onset_K_hi": K_ONSET[-1],
              "onset_step": round(K_ONSET[1] - K_ONSET[0], 10), "n_shifted": len(cs["shifted grid"].K),
              "rest_K_lo": min(cs["to rest"].K), "rest_K_hi": max(cs["to rest"].K),
              "n_radii": sum(c.factor == "r_obj" for c in cs.values()),
              "band_lo": doc["K_band"][0], "band_hi": doc["K_band"][1]})
    runs = doc.get("runs", [])
    q.update({"camp_closings": sum(r.get("n_new", 0) for r in runs),
              "camp_wall_min": sum(r.get("wall_time_s", 0.0) for r in runs) / 60.0,
              "camp_cpu_h": sum(r.get("sim_cpu_s", 0.0) for r in runs) / 3600.0})
    return q
