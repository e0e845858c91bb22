"""The tables of the simulation chapter."""
from __future__ import annotations

from typing import Any

import numpy as np

from .table import Column, Table
from ._common import _GT3, _K, _METRIC_NAMES

__all__ = [
    "campaign_setup", "agreement", "per_category", "equilibrium_error", "halving_campaign", "settable",
    "study_setup", "area_curve", "verdicts", "k_over_ta", "halving_study", "metric_designs", "conditions_table",
    "conditions_correlations", "onset_table", "systematic_table", "engine_agreement", "engine_areas", "engine_checks",
]


# ---------------------------------------------------------------------------------- simulation
def campaign_setup(doc: dict[str, Any]) -> Table:
    """The settings of the stored MuJoCo outcome-map campaign.

    Parameters
    ----------
    doc : dict
        :func:`springgrasp.sim.outcome_map.load_campaign`.
    """
    cfg, S = doc["config"], doc["summary"]
    p, t = cfg["params"], S["time_per_sim"]
    rows = [["K values", ", ".join(f"{k:#.3g}" for k in cfg["K_values"]), _K],
            ["Ta, mu, r_obj", f"{cfg['Ta']:#.3g}, {cfg['mu']:#.3g}, {cfg['r_obj']:#.3g}", "N m, 1, L"],
            ["grid of states", f"{len(cfg['theta2_deg'])} x {len(cfg['p2_frac'])} ({cfg['grid']})", None],
            ["theta2", f"{cfg['theta2_deg'][0]:#.4g} to {cfg['theta2_deg'][-1]:#.4g}", "deg"],
            ["time step", f"{p['timestep']:#.3g}", "s"],
            ["damping (tau)", f"{p['damping']:#.3g} ({p['damping'] / cfg['Ta']:#.3g} s)", "N m s/rad"],
            ["ramp, hold", f"{p['ramp']:#.3g}, {p['hold']:#.3g}", "tau"],
            ["simulations", f"{t['n']}", None],
            ["time per simulation: mean, median, max", f"{t['mean_s']:#.3g}, {t['median_s']:#.3g}, {t['max_s']:#.3g}",
             "s"],
            ["whole campaign", f"{S['total_wall_time_s']:.0f}", "s"]]
    return Table([Column("setting", align="left"), Column("value"), Column("unit", align="left")], rows)


def agreement(doc: dict[str, Any]) -> Table:
    """Agreement of each analytic variant with the simulated outcomes, per object mode and K.

    Parameters
    ----------
    doc : dict
        :func:`springgrasp.sim.outcome_map.load_campaign`.
    """
    variants: list[str] = []
    for byK in doc["summary"]["agreement"].values():
        for byv in byK.values():
            variants += [v for v in byv if v not in variants]
    rows = []
    for mode, byK in doc["summary"]["agreement"].items():
        for K, byv in byK.items():
            row: list[Any] = [mode, float(K)]
            for v in variants:
                x = byv.get(v, {})
                cat = x.get("category_agreement")
                row.append(f"{cat:.3f} / {x['stability_agreement']:.3f}" if cat is not None
                           else f"- / {x['stability_agreement']:.3f}")
            rows.append(row)
    return Table([Column("object", align="left"), Column("K", _K, ".2f")] + [Column(v.replace("_", " ")) for v in variants],
                 rows, notes="Each cell: category agreement / stability agreement (fractions of the grid).")


def per_category(doc: dict[str, Any]) -> Table:
    """States per predicted category of the paper's rule: analytic count / simulated count (fraction agreeing).

    Parameters
    ----------
    doc : dict
        :func:`springgrasp.sim.outcome_map.load_campaign`.
    """
    cats: list[str] = []
    rows = []
    for mode, byK in doc["summary"]["agreement"].items():
        for K, byv in byK.items():
            pc = byv["paper"]["per_category"]
            cats += [c for c in pc if c not in cats]
            rows.append((mode, float(K), pc))
    out = [[mode, K] + [f"{pc[c]['n_analytic']}/{pc[c]['n_sim']}" + ("" if pc[c]["fraction"] is None
                                                                       else f" ({pc[c]['fraction']:.3f})")
                        for c in cats] for mode, K, pc in rows]
    return Table([Column("object", align="left"), Column("K", _K, ".2f")] + [Column(c) for c in cats], out,
                 notes="Each cell: states predicted / simulated in the category (fraction of the predicted that agree).")


def equilibrium_error(doc: dict[str, Any]) -> Table:
    """Where simulated 3-point grasps settle, against Eq. (17) and the Coulomb end state.

    Parameters
    ----------
    doc : dict
        :func:`springgrasp.sim.outcome_map.load_campaign`.
    """
    rows = []
    for mode, byK in doc["summary"]["equilibrium_error"].items():
        for K, e in byK.items():
            b = e["in_static_friction_band"]
            rows.append([mode, float(K), e["eq17_abs_over_L2"]["n"], e["eq17_abs_over_L2"]["median"],
                         e["eq17_abs_over_L2"]["max"], f"{b['inside']}/{b['n']}",
                         e["vs_coulomb_final_p2_over_L2"]["median"], e["vs_coulomb_final_p2_over_L2"]["max"],
                         e["vs_coulomb_final_theta2_deg"]["median"],
                         f"{e['eq16_4point_abs_over_L2']['n']}, {e['eq15_5point_abs_over_L2']['n']}"])
    return Table([Column("object", align="left"), Column("K", _K, ".2f"), Column("n", fmt="d"),
                  Column("|p2 - e|/L2 median", fmt="#.3g"), Column("max", fmt="#.3g"),
                  Column("in band"), Column("|dp2|/L2 vs Coulomb, median", fmt="#.3g"), Column("max", fmt="#.3g"),
                  Column("|dtheta2| median", "deg", "#.3g"), Column("n Eq. 16, Eq. 15")], rows,
                 notes="e from Eq. (17) with +mu; in band: inside the static-friction band; the Coulomb "
                       "columns compare with the end state of the Coulomb-aware motion.")


def halving_campaign(doc: dict[str, Any]) -> Table:
    """Outcomes that survive halving the time step, damping, closing rate (and two model changes).

    Parameters
    ----------
    doc : dict
        :func:`springgrasp.sim.outcome_map.load_campaign`.
    """
    rows = []
    for v, h in doc["summary"]["halving"].items():
        changed = "; ".join(f"K = {c['K']:#.3g}, theta2 = {c['theta2_deg']:#.4g} deg, p2/L2 = {c['p2_frac']:#.3g}: "
                            f"{c['baseline']} -> {c['halved']}" for c in h["changed"])
        rows.append([v.replace("_", " "), f"{h['same_outcome']}/{h['n']}", h["fraction"], h["max_dp2_over_L2"],
                     changed])
    return Table([Column("change", align="left"), Column("same outcome"), Column("fraction", fmt="#.3f"),
                  Column("max |dp2|/L2", fmt="#.3g"), Column("changed states", align="left")], rows)


def settable(doc: dict[str, Any]) -> Table:
    """How much of each distal-contact region a real cylinder can set up, and where F2 turns positive.

    Parameters
    ----------
    doc : dict
        :func:`springgrasp.sim.outcome_map.load_campaign`.
    """
    from ..sim.analytic import distal_force_sign

    cfg, fine = doc["config"], doc["fine"]
    feas = np.asarray(fine["feasible_free"], dtype=bool)
    th = np.radians(np.linspace(0.0, 130.0, 1301))
    rows = []
    for K in cfg["K_values"]:
        Kk = f"{K:g}"
        paper = np.isin(np.asarray(fine["paper"][Kk]), [fine["codes"]["stable"], fine["codes"]["stuck"]])
        lib = np.asarray(fine["library"][Kk], dtype=bool) if "library" in fine else None
        flips = np.degrees(th[1:][np.diff(distal_force_sign(th, K, cfg["Ta"])) != 0])
        rows.append([K, paper.mean(), (paper & feas).sum() / max(paper.sum(), 1),
                     None if lib is None else lib.mean(),
                     None if lib is None else (lib & feas).sum() / max(lib.sum(), 1),
                     float(flips[0]) if flips.size else None])
    return Table([Column("K", _K, ".2f"), Column("paper's region", fmt=".3f"), Column("of it set up", fmt=".3f"),
                  Column("library's region", fmt=".3f"), Column("of it set up", fmt=".3f"),
                  Column("F2 > 0 above theta2", "deg", "#.3g")], rows,
                 notes="Regions as fractions of the plane; 'set up': a cylinder can be placed in that state.")


def study_setup(study: dict[str, Any]) -> Table:
    """The settings and the run record of the stored S_sim(K) study.

    Parameters
    ----------
    study : dict
        :func:`springgrasp.sim.compare.load_study`.
    """
    scfg = study["config"]
    pl, pp = scfg["plane"], scfg["params"]
    rows = [["plane", f"theta2 {np.degrees(pl['theta_lo']):#.4g} to {np.degrees(pl['theta_top']):#.4g} deg, "
             f"p2/L2 0 to 1; {pl['n_theta']} x {pl['n_p']} cells at level 0, a cell "
             f"{(pl['theta_top'] - pl['theta_lo']) / pl['n_theta'] / pl['n_p']:#.3g} rad"]]
    for name, sw in study["sweeps"].items():
        lev = scfg["sweeps"][name]["levels"]
        rows.append([f"sweep {name}", f"mu = {sw['mu']:#.2g}, Ta = {sw['Ta']:#.2g} N m, {len(sw['K'])} K values "
                     f"{sw['K'][0]:#.3g} to {sw['K'][-1]:#.3g} N m/rad, {lev} refinements, "
                     f"{sum(sw['n_sims'])} simulations"])
    rows.append(["halving checks", f"{', '.join(scfg['variants'])} at K = "
                 f"{', '.join(f'{k:#.3g}' for k in scfg['halving_K'])} N m/rad (every other level-0 cell)"])
    rows.append(["settings", f"time step {pp['timestep']:#.3g} s, damping {pp['damping']:#.3g}, ramp "
                 f"{pp['ramp']:#.3g} tau, a run ends when decided after {pp['decide']:#.3g} tau"])
    rows.append(["records", f"{study['records']['n_records']} simulations, run times summing to "
                 f"{study['records']['sim_cpu_s']:.0f} s"])
    runs = study["runs"].values()
    run_wall, run_new = sum(r["wall_time_s"] for r in runs), sum(r["n_new"] for r in runs)
    rows.append(["campaign, resumed", f"{run_new} simulations in {len(study['runs'])} runs, {run_wall:.0f} s wall on 2 "
                 f"workers ({run_new / run_wall / 2:#.3g} per s per core; machine shared, load average "
                 f"{min(r['loadavg_start'][0] for r in runs):#.2g}-{max(r['loadavg_end'][0] for r in runs):#.2g})"])
    for b in study["throughput"]:
        rows.append(["throughput", f"{b['sims_per_s_per_core']:#.3g} simulations per s per core with {b['workers']} "
                     f"worker(s) (load average {b['loadavg_start'][0]:#.2g} at the start)"])
    rr = study.get("rerun")
    if rr:
        rows.append(["one run from scratch", f"{rr['n_new']} simulations in {rr['wall_time_s']:.0f} s wall on "
                     f"{rr['workers']} workers ({rr['sims_per_s_per_core']:#.3g} per s per core, load average "
                     f"{rr['loadavg_start'][0]:#.2g}-{rr['loadavg_end'][0]:#.2g}); records identical to the stored "
                     f"ones: {'yes' if rr['identical_records'] else 'no'}"])
    return Table([Column("", align="left"), Column("value", align="left")], rows)


def area_curve(study: dict[str, Any], sweep: str = "main") -> Table:
    """S_sim(K) of the 3-point plane with its standard error, against the analytic areas, and the outcomes.

    Parameters
    ----------
    study : dict
        :func:`springgrasp.sim.compare.load_study`.
    sweep : str
        Name of the sweep.
    """
    sw = study["sweeps"][sweep]
    an = sw["analytic"]["3-point"]
    rows = []
    for i, K in enumerate(sw["K"]):
        oc = sw["outcomes"][i]
        rows.append([K, sw["sim"]["3-point"][i], sw["sim"]["3-point_se"][i], sw["sim"]["3-point+tip"][i],
                     an["paper"][i], an["coulomb"][i], an["coulomb_feasible"][i], oc.get("3-point", 0),
                     oc.get("3-point (fingertip)", 0), sw["n_sims"][i]])
    s4 = ", ".join(f"{v:.4f}" for v in sorted(set(sw["sim"]["4-point"])))
    return Table([Column("K", _K, ".2f"), Column("S_sim", "rad", ".4f"), Column("s.e.", "rad", ".4f"),
                  Column("S_sim, +tip", "rad", ".4f"), Column("paper, Eq. 63", "rad", ".4f"),
                  Column("Coulomb, whole", "rad", ".4f"), Column("Coulomb, set up", "rad", ".4f"),
                  Column("3-point", fmt="d"), Column("at the tip", fmt="d"), Column("closings", fmt="d")], rows,
                 notes=f"Last three columns: simulated closings ending in a 3-point grasp, at the fingertip, "
                       f"and all. S_sim of the 4-point plane takes only the values {s4} rad.")




def verdicts(study: dict[str, Any], sweep: str = "main") -> Table:
    """For one sweep: the simulated optimum and each metric's spring, regret, rank correlation, verdict.

    Parameters
    ----------
    study : dict
        :func:`springgrasp.sim.compare.load_study`.
    sweep : str
        Name of the sweep (``main``, ``mu``, ``ta``, ``fixed``).
    """
    from ..sim.compare import verdict

    sw = study["sweeps"][sweep]
    rows = []
    for gt in ("3-point", "4-point", "3-point+tip"):
        c = sw["compare"][gt]
        rows.append([gt, "simulation", c["K_opt_sim"], c["S_sim_max"], None, None, ""])
        for m, x in c["metrics"].items():
            rows.append(["", _METRIC_NAMES[m], x["K_opt"], x["S_sim_at_K_opt"], x["regret"], x["spearman"],
                         verdict(c, sw["sim"][gt + "_se"], sw["K"], m)])
    return Table([Column("plane", align="left"), Column("metric", align="left"), Column("K_opt", _K, ".2f"),
                  Column("S_sim(K_opt)", "rad", ".4f"), Column("regret", fmt=".3f"), Column("Spearman", fmt=".3f"),
                  Column("right spring?", align="left")], rows,
                 caption=f"sweep {sweep}: mu = {sw['mu']:g}, Ta = {sw['Ta']:g} N m")


def k_over_ta(study: dict[str, Any]) -> Table:
    """S_sim at equal K/Ta for Ta = 1 and 1.5 N m, with the difference in standard errors.

    Parameters
    ----------
    study : dict
        :func:`springgrasp.sim.compare.load_study`.
    """
    rows = []
    for row in study.get("k_over_ta", []):
        r = [row["K_over_Ta"]]
        for gt in ("3-point", "3-point+tip"):
            x = row[gt]
            r += [f"{x['S_main']:.4f} / {x['S_ta']:.4f}", x["diff"] / x["se"] if x["se"] > 0 else 0.0]
        r.append(f"{row['4-point']['S_main']:.4f} / {row['4-point']['S_ta']:.4f}")
        rows.append(r)
    return Table([Column("K/Ta", "1/rad", ".2f"), Column("3-point", "rad"), Column("diff.", "s.e.", "+.1f"),
                  Column("3-point + tip", "rad"), Column("diff.", "s.e.", "+.1f"), Column("4-point", "rad")], rows,
                 notes="Each area: Ta = 1 N m / Ta = 1.5 N m (mu = 0.5).")


def halving_study(study: dict[str, Any]) -> Table:
    """The study's halving checks: outcomes and areas on the checked cells, base and halved.

    Parameters
    ----------
    study : dict
        :func:`springgrasp.sim.compare.load_study`.
    """
    rows = []
    for v, byK in study["halving"].items():
        for K, h in byK.items():
            a = h["area_checker"]
            rows.append([v.replace("_", " "), float(K), h["n"], h["same_outcome"], h["same_label"],
                         f"{a['base']['3-point']:.4f} → {a['variant']['3-point']:.4f}",
                         f"{a['base']['3-point+tip']:.4f} → {a['variant']['3-point+tip']:.4f}"])
    return Table([Column("change", align="left"), Column("K", _K, ".2f"), Column("cells", fmt="d"),
                  Column("same outcome", fmt="d"), Column("same label", fmt="d"),
                  Column("S_sim, 3-point", "rad"), Column("S_sim, 3-point + tip", "rad")], rows,
                 notes="Areas on the checked cells, base → changed.")


def metric_designs(designs: dict[str, Any]) -> Table:
    """The design with each metric: K range, optimum and that metric's own area at it.

    Parameters
    ----------
    designs : dict
        ``metric -> springgrasp.design.design(metric=...)`` for ``paper`` and ``coulomb``.
    """
    rows = []
    for gt in _GT3:
        p, c = designs["paper"].grasp_types[gt], designs["coulomb"].grasp_types[gt]
        rng = f"{p.K_search[0]:.3f} to {p.K_search[1]:.3f}" if p.feasible else "-"
        rows.append([gt, rng, p.K_opt, p.S_max, c.K_opt, c.S_max])
    return Table([Column("grasp", align="left"), Column("K range", _K), Column("K_opt, paper", _K, ".3f"),
                  Column("S_max, paper", "rad", ".4f"), Column("K_opt, Coulomb", _K, ".3f"),
                  Column("S_max, Coulomb", "rad", ".4f")], rows,
                 notes="Each metric's own area at its own optimum.")


# ---------------------------------------------------------------------------------- conditions of the simulation
_VERDICT_TEXT = {"holds": "holds", "fails": "fails", "untestable": "untestable", "no choice": "no K (Eq. 11)",
                 "not sampled": "range unsampled"}


def _verdict_text(verdict: str, margin: float | None) -> str:
    from ..sim.verdict import EDGE

    edge = margin is not None and 1.0 / EDGE <= margin <= EDGE
    return _VERDICT_TEXT[verdict] + (" (edge)" if edge else "")


def conditions_table(doc: dict[str, Any], metric: str = "paper", grasp_type: str = "3-point") -> Table:
    """One row per condition of the design: the simulated optimum and ``metric``'s choice, with error bars.

    Parameters
    ----------
    doc : dict
        :func:`springgrasp.sim.verdict.load_conditions`.
    metric : {"paper", "coulomb"}
        The metric whose choice is judged.
    grasp_type : {"3-point", "4-point"}
        The plane.
    """
    rows = []
    for name, c in doc["conditions"].items():
        j = c["judged"][grasp_type]
        m = j["metrics"][metric]
        Ks = c.get("on_reference", c)["K"]  # the sweep judged
        i_max = Ks.index(j["K_opt_sim"]) if j["K_opt_sim"] is not None else None
        area = "-" if m["K_opt_area"] is None else (
            f"{m['K_opt_area']:.4g}: " + ("-" if m["fraction_area"] is None else f"{m['fraction_area']:.2f}")
            + ", " + _verdict_text(m["verdict_area"], m.get("margin_area")))
        rows.append([name, j["K_opt_sim"], j["S_sim_max"], None if i_max is None else j["error"][i_max],
                     m["K_opt"], m["fraction"], _verdict_text(m["verdict"], m.get("margin")), area])
    return Table([Column("condition", align="left"), Column("best K", fmt=".4g"),
                  Column("max S_sim", fmt=".3f"), Column("±", fmt=".3f"),
                  Column("design K", fmt=".4g"), Column("/ max", fmt=".2f"), Column("verdict", align="left"),
                  Column("area alone", align="left")], rows,
                 caption=f"{_METRIC_NAMES.get(metric, metric)}, {grasp_type} plane (K in {_K}, areas in rad). "
                         "best K: the simulated optimum; design K: the design's choice (within the range of "
                         "Eq. 11); / max: S_sim there over the best; area alone: the largest S on every simulated "
                         "K, S_sim there over the best, its verdict; ± combines the sampling standard error with "
                         "the systematic spread (two of them decide a verdict); (edge): the deciding quantity "
                         "within a factor 1.25 of its threshold (the rank correlations are in the next table)")


def conditions_correlations(doc: dict[str, Any], grasp_type: str = "3-point") -> Table:
    """Per condition, the rank correlation of each metric's ``S(K)`` with ``S_sim(K)``, over the whole
    sweep and over the band of :data:`springgrasp.sim.verdict.K_BAND`.

    Parameters
    ----------
    doc : dict
        :func:`springgrasp.sim.verdict.load_conditions`.
    grasp_type : {"3-point", "4-point"}
        The plane.
    """
    lo, hi = doc["K_band"]
    rows = []
    for name, c in doc["conditions"].items():
        ms = c["judged"][grasp_type]["metrics"]
        rows.append([name, ms["paper"]["spearman"], ms["paper"]["spearman_band"], ms["coulomb"]["spearman"],
                     ms["coulomb"]["spearman_band"]])
    return Table([Column("condition", align="left"), Column("paper, all K", fmt="+.2f"),
                  Column(f"paper, K {lo:g}–{hi:g}", fmt="+.2f"), Column("Coulomb-aware, all K", fmt="+.2f"),
                  Column(f"Coulomb-aware, K {lo:g}–{hi:g}", fmt="+.2f")], rows,
                 caption=f"{grasp_type} plane: Spearman rank correlation of each metric's S(K) with S_sim(K) "
                         "(-: a constant curve)")


def onset_table(doc: dict[str, Any], name: str = "onset", grasp_type: str = "3-point") -> Table:
    """``S_sim`` and both metrics' ``S`` per K of one condition (the onset of grasps near the paper's spring).

    Parameters
    ----------
    doc : dict
        :func:`springgrasp.sim.verdict.load_conditions`.
    name : str
        Condition.
    grasp_type : {"3-point", "4-point"}
        The plane.
    """
    c = doc["conditions"][name]
    j = c["judged"][grasp_type]
    judged_K = c.get("on_reference", c)["K"]
    err = [j["error"][judged_K.index(K)] for K in c["K"]]
    rows = [[K, s, e, n, c["metrics"][grasp_type]["paper"][i], c["metrics"][grasp_type]["coulomb"][i]]
            for i, (K, s, e, n) in enumerate(zip(c["K"], c["sim"][grasp_type], err, c["n_sims"]))]
    return Table([Column("K", _K, ".4g"), Column("S_sim", "rad", ".4f"), Column("±", "rad", ".4f"),
                  Column("closings", fmt="d"), Column("paper's S", "rad", ".4f"), Column("Coulomb-aware S", "rad", ".4f")],
                 rows, caption=f"{name}: {c['label']}; {grasp_type} plane")


def systematic_table(doc: dict[str, Any], grasp_type: str = "3-point") -> Table:
    """``S_sim`` of the reference and of its variants per K, and the two parts of the systematic spread.

    Parameters
    ----------
    doc : dict
        :func:`springgrasp.sim.verdict.load_conditions`.
    grasp_type : {"3-point", "4-point"}
        The plane.
    """
    ref = doc["conditions"]["reference"]
    sp = doc["systematic"][grasp_type]
    names = [v for v in doc["variant_conditions"] if v in doc["conditions"]]
    rows = []
    for i, K in enumerate(ref["K"]):
        row = [K, ref["sim"][grasp_type][i]]
        for v in names:
            cv = doc["conditions"][v]
            row.append(cv["sim"][grasp_type][cv["K"].index(K)] if K in cv["K"] else None)
        rows.append(row + [sp["labels"][i], sp["protocol"][i] if sp["n_variants"][i] else None])
    return Table([Column("K", _K, ".4g"), Column("reference", "rad", ".3f")]
                 + [Column(v, "rad", ".3f") for v in names]
                 + [Column("labels", "rad", ".3f"), Column("protocol", "rad", ".3f")], rows,
                 caption=f"{grasp_type} plane: S_sim of the reference and of its variants; labels: half the range "
                         "of the reference's own closings relabelled with the three thresholds; protocol: half the "
                         "range over the reference, to rest, Ta ramp and step")


def engine_agreement(doc: dict[str, Any]) -> Table:
    """Cell by cell, MuJoCo against pymunk: the same outcome, the same label, and the labels that differ.

    Parameters
    ----------
    doc : dict
        :func:`springgrasp.sim.engines.load_engine_comparison`.
    """
    rows = []
    for K, a in doc["agreement"].items():
        diff = ", ".join(f"{k.replace('->', ' to ')} ({n})" for k, n in a["label_confusion"].items()
                         if k.split("->")[0] != k.split("->")[1])
        l1 = a.get("level1", {})
        rows.append([float(K), a["n"], a["same_outcome"], a["same_label"], diff or "none",
                     l1.get("n", 0), l1.get("same_outcome", 0), l1.get("same_label", 0)])
    return Table([Column("K", _K, ".2f"), Column("cells", fmt="d"), Column("same outcome", fmt="d"),
                  Column("same label", fmt="d"), Column("labels that differ, MuJoCo to pymunk", align="left"),
                  Column("level-1 cells", fmt="d"), Column("same outcome", fmt="d"), Column("same label", fmt="d")],
                 rows, notes="Labels: 1 a 3-point grasp off the stop, 4 the same held by the fingertip, 0 neither "
                             "(springgrasp.sim.area.sim_label). Level-1 cells: those both engines refined.")


def engine_areas(doc: dict[str, Any]) -> Table:
    """S_sim(K) of the 3-point plane in both engines at the same refinement, with the fingertip holds.

    Parameters
    ----------
    doc : dict
        :func:`springgrasp.sim.engines.load_engine_comparison`.
    """
    rows = []
    for K, r in doc["S_sim"].items():
        m, p = r["mujoco"], r["pymunk"]
        rows.append([float(K), m["3-point"], m["3-point_se"], p["3-point"], p["3-point_se"],
                     m["3-point+tip"], p["3-point+tip"], m["4-point"], p["4-point"]])
    return Table([Column("K", _K, ".2f"), Column("MuJoCo S_sim", "rad", ".4f"), Column("s.e.", "rad", ".4f"),
                  Column("pymunk S_sim", "rad", ".4f"), Column("s.e.", "rad", ".4f"),
                  Column("MuJoCo, +tip", "rad", ".4f"), Column("pymunk, +tip", "rad", ".4f"),
                  Column("MuJoCo, 4-point", "rad", ".4f"), Column("pymunk, 4-point", "rad", ".4f")], rows,
                 notes=f"Both from their records with {doc['config']['levels']} level(s) of refinement.")


def engine_checks(doc: dict[str, Any]) -> Table:
    """pymunk's halving checks and the check of the early decision: labels and outcomes that change.

    Parameters
    ----------
    doc : dict
        :func:`springgrasp.sim.engines.load_engine_comparison`.
    """
    rows = []
    checks = [(v, doc["halving"][v]) for v in doc["halving"]] + [("no early decision", doc.get("decide_check", {}))]
    for name, per_K in checks:
        for K, c in per_K.items():
            mj = c.get("mujoco")
            rows.append([name, float(K), c["n"], len(c["label_changed"]), len(c["outcome_changed"]),
                         None if mj is None else mj["n"] - mj["same_label"],
                         None if mj is None else mj["n"] - mj["same_outcome"]])
    tp = doc["throughput"]
    rate = ", ".join(f"{e} {tp[e]['sims_per_cpu_s']:.1f}" for e in ("mujoco", "pymunk") if e in tp)
    return Table(["check", Column("K", _K, ".2f"), Column("cells", fmt="d"), Column("labels changed", fmt="d"),
                  Column("outcomes changed", fmt="d"), Column("MuJoCo: labels changed", fmt="d"),
                  Column("MuJoCo: outcomes changed", fmt="d")], rows,
                 notes=f"Level-0 checkerboard; MuJoCo's columns: the same check of the stored study. "
                       f"Closings per second per core: {rate}.")
