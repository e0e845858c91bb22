"""The verdict per condition of the design of experiments
(:mod:`springgrasp.sim.conditions`): does a metric's choice of K give the
largest simulated area?

For each condition, :func:`condition_curves` gives ``S_sim(K)`` from the
stored records with its sampling standard error, and the two metrics' ``S(K)``
under the same condition: the paper's (Eq. 63, the boundary integral of
:func:`springgrasp.stability.stability_area`) and the Coulomb-aware one (the
same function with ``method="grid", metric="coulomb"``), the areas a
designer maximises; for the set-ups on curves also the measure of the starts
each metric labels stable
(:func:`springgrasp.sim.start_curves.metric_curve_measure`).

Error bars (:func:`systematic_spread`): the sampling standard error is
combined with the *systematic* spread, half the range of ``S_sim`` at the
same K across the reference and its variants of labels, settling and load
protocol (fingertip threshold 0.97 / 0.999, every closing run to rest, the
spring at full K with ``Ta`` ramped, both as steps: the choices of the
simulation that are not physics of the gripper); a condition without its own
variants takes the reference's spread at the nearest K.

:func:`judge` then gives, per metric, ``K_opt`` (its largest ``S`` on the
condition's K values), the simulated area there as a fraction of the best,
the regret ``max S_sim - S_sim(K_opt)`` [rad], the rank correlation with
``S_sim`` over the whole sweep and over ``K in [2.5, 8]``, and the verdict:
``"holds"`` if the regret is within two combined errors, ``"fails"`` if not,
``"untestable"`` if no K gives a simulated area above two errors (or above
:data:`MIN_CELLS` cells of the condition's finest sampling: a region of one
or two cells, or starts, ranks nothing), ``"no
choice"`` if Eq. (11) admits no K for the grasp type under the condition.
The method's choice is the metric's largest ``S`` on the sampled K that lie
in Eq. (11)'s range (all sampled K if none does), as the design tool
chooses; the area's own maximiser on every sampled K is judged beside it.
A tie goes to the smallest K.
"""
from __future__ import annotations

import math
from os import PathLike
from typing import Any, Sequence

import numpy as np

from .._stored import stored_path
from .._validation import choice_arg, int_arg, real_list, real_scalar
from ..geometry import FingerGeometry
from ..errors import InvalidParameterError
from .area import AREA_MASKS, TIP_FRACTION
from .area_campaign import campaign_areas, read_records, record_key
from .conditions import GROUPS, N_CURVE, REFERENCE, conditions
from .documents import read_document

__all__ = ["VARIANT_CONDITIONS", "K_BAND", "condition_curves", "systematic_spread", "judge", "analyse_conditions",
           "load_conditions", "settable_release", "label_changes", "patched"]

#: The conditions whose spread about the reference is the systematic error.
VARIANT_CONDITIONS = ("threshold 0.97", "threshold 0.999", "to rest", "Ta ramp", "step")
#: The band of K of the second rank correlation [N m/rad].
K_BAND = (2.5, 8.0)
#: Grasp types judged.
JUDGED = ("3-point", "4-point")


def _metric_areas(cond, grp, Ks: list[float]) -> dict[str, dict[str, list[float]]]:
    """The metrics' ``S(K)`` of the grasp-state plane under the condition's finger, object and load
    (what a designer maximises, whatever the set-up of the simulation)."""
    from ..stability import stability_area

    g = grp.finger()
    K = np.asarray(Ks)
    return {gt: {"paper": [float(v) for v in stability_area(g, gt, K, cond.Ta, cond.mu, grp.r_obj)],
                 "coulomb": [float(v) for v in stability_area(g, gt, K, cond.Ta, cond.mu, grp.r_obj, method="grid",
                                                              metric="coulomb", n_theta=400)]}
            for gt in JUDGED}


def _curve_metric_measures(cond, grp, Ks: list[float]) -> dict[str, dict[str, list[float]]]:
    """For a set-up on a curve: the measure of its starts that each metric labels stable [rad]."""
    from .start_curves import metric_curve_measure

    g = grp.finger()
    return {gt: {m: [metric_curve_measure(cond.setup, gt, K, metric=m, geometry=g, Ta=cond.Ta, mu=cond.mu,
                                          r_obj=grp.r_obj, n=N_CURVE)["measure"] for K in Ks]
                 for m in ("paper", "coulomb")} for gt in JUDGED}


def condition_curves(name: str, *, records: dict[str, str | PathLike[str]] | None = None,
                     metrics: bool = True) -> dict[str, Any]:
    """``S_sim(K)`` of a condition from its records, and the metrics' ``S(K)`` under it.

    Parameters
    ----------
    name : str
        Key of :data:`springgrasp.sim.conditions.CONDITIONS`.
    records : dict, optional
        Group name -> records path, instead of the stored files.
    metrics : bool
        Also compute the metrics' areas (the slow part).

    Returns
    -------
    dict
        ``K`` [N m/rad], ``sim`` (key of ``AREA_MASKS`` -> areas per K [rad],
        and key + ``"_se"``), ``n_sims`` (closings of the leaves, or starts
        of a curve) and ``outcomes`` (their counts) per K, ``metrics``
        (grasp type -> ``paper``/``coulomb`` -> the plane's areas per K
        [rad]: what the design maximises), ``K_range`` (grasp type -> Eq.
        11's range, or None), for a set-up on a curve ``metrics_on_curve``
        (the same keys: the measure of its starts each metric labels stable
        [rad]), the condition's ``factor``, ``label``, ``setup``, ``r_obj``.

    Raises
    ------
    InvalidParameterError
        If a closing of the condition is missing from its records.
    """
    allc = conditions()
    cond = allc[choice_arg("name", name, tuple(allc))]
    grp = GROUPS[cond.group]
    path = (records or {}).get(grp.name, grp.path())
    cases = cond.cases()
    Ks = [float(k) for k in cond.K]
    sim: dict[str, list[float]] = {k: [] for gt in AREA_MASKS for k in (gt, gt + "_se")}
    n_sims, outcomes = [], []
    if cond.setup != "plane":
        from .start_curves import curve_measure

        for c in cases:
            m = curve_measure(cond.setup, c, path, geometry=grp.finger(), r_obj=grp.r_obj, n=N_CURVE)
            for gt in AREA_MASKS:
                sim[gt].append(m["measure"][gt])
                sim[gt + "_se"].append(m["se"][gt])
            n_sims.append(m["n"])
            outcomes.append(m["outcomes"])
    else:
        areas = campaign_areas(path, cases, geometry=grp.finger(), r_obj=grp.r_obj, shift=grp.shift, params=grp.params)
        _, recs = read_records(path)
        for c in cases:
            a = areas[c.tag()]
            for gt in AREA_MASKS:
                sim[gt].append(a.area[gt])
                sim[gt + "_se"].append(a.std_error[gt])
            outcomes.append(_outcome_counts([recs[record_key(c, *k)] for k in a.leaves if a.labels[k] >= 0
                                             and record_key(c, *k) in recs], grp))
            n_sims.append(sum(outcomes[-1].values()))
    out = {"name": cond.name, "factor": cond.factor, "label": cond.label, "setup": cond.setup, "group": grp.name,
           "r_obj": grp.r_obj, "K": Ks, "sim": sim, "n_sims": n_sims, "outcomes": outcomes,
           "resolution": _resolution(cond, grp)}
    if metrics:
        out["metrics"] = _metric_areas(cond, grp, Ks)
        out["K_range"] = _k_range(grp, cond)
        if cond.setup != "plane":
            out["metrics_on_curve"] = _curve_metric_measures(cond, grp, Ks)
    return out


def _resolution(cond, grp) -> float:
    """The smallest area a condition resolves [rad]: a cell of its finest level, or a start of a curve."""
    if cond.setup != "plane":
        from .start_curves import start_curve

        return start_curve(cond.setup, grp.finger(), grp.r_obj, n=N_CURVE).width
    from .area import plane_grid

    return plane_grid(grp.finger(), cond.mu, grp.r_obj, shift=grp.shift).cell_area(cond.levels)


#: A largest simulated area below this many cells (or starts) of the condition's finest sampling
#: leaves the condition untestable.
MIN_CELLS = 3


def _outcome_counts(recs: list[dict[str, Any]], grp) -> dict[str, int]:
    """Outcomes of the closings of a condition's leaves, with the distal joint on its stop or the
    object held by the fingertip said."""
    from .model import theta2_limits

    g = grp.finger()
    lim = theta2_limits(g)
    cnt: dict[str, int] = {}
    for r in recs:
        t2 = math.nan if r["t2"] is None else r["t2"]
        on_stop = math.isfinite(t2) and (t2 - lim[0] < math.radians(1) or lim[1] - t2 < math.radians(1))
        at_tip = r["p2"] is not None and r["p2"] >= TIP_FRACTION * g.L2
        kind = r["o"] + (" (on stop)" if on_stop else " (fingertip)" if at_tip else "")
        cnt[kind] = cnt.get(kind, 0) + 1
    return dict(sorted(cnt.items()))


def settable_release(K: float, *, geometry: FingerGeometry | None = None, Ta: float = 1.0, mu: float = 0.5,
                     r_obj: float = 1.5, levels: int = 3) -> dict[str, float]:
    """How the states that can be set up split about the angle where the distal force turns positive.

    ``F2 = T2 / p2`` (Eqs. 5, 10) changes sign at one ``theta2`` for a given
    ``K / Ta`` (:func:`springgrasp.sim.analytic.distal_force_sign`); below it
    the spring opens the distal phalanx.  The areas are those of the 3-point
    plane's states that can be set up with the object free on the symmetry
    line (:func:`springgrasp.sim.run.initial_state`), by
    :func:`springgrasp.sim.area.adaptive_area` on the 24 x 24 grid.

    Parameters
    ----------
    K : float
        Spring stiffness [N m/rad].
    geometry : FingerGeometry or None
        ``None`` takes Table 1.
    Ta, mu, r_obj : float
        Motor torque [N m], friction coefficient, object radius [L].
    levels : int
        Refinements.

    Returns
    -------
    dict
        ``area_pressing``, ``area_opening`` [rad] (settable states with
        ``F2 > 0`` and ``F2 <= 0``), ``theta2_max_pressing`` [deg] (the
        largest ``theta2`` of a settable leaf with ``F2 > 0``; NaN if none),
        ``area_settable`` [rad].
    """
    from ..geometry import load_geometry
    from .analytic import distal_force_sign
    from .area import BIT, _feasible, adaptive_area, plane_grid

    g = load_geometry(geometry)
    K = real_scalar("K", K, nonnegative=True)
    plane = plane_grid(g, mu, r_obj)
    gkey = tuple(sorted(g.to_dict().items()))

    def lab(cells):
        out = []
        for *_k, t, p in cells:
            if not _feasible(float(t), float(p), float(r_obj), gkey, False):
                out.append(0)
            else:
                out.append(BIT["3-point"] if distal_force_sign(t, K, Ta, g) > 0 else BIT["4-point"])
        return out

    res = adaptive_area(plane, lab, levels=int_arg("levels", levels, 0))
    press = [plane.centre(*k)[0] for k in res.leaves if res.labels[k] == BIT["3-point"]]
    return {"area_pressing": res.area["3-point"], "area_opening": res.area["4-point"],
            "area_settable": res.area["3-point"] + res.area["4-point"],
            "theta2_max_pressing": math.degrees(max(press)) if press else math.nan}


def _k_range(grp, cond) -> dict[str, list[float] | None]:
    """Eq. (11)'s range of K of each grasp type under the condition (None: no K gives the grasp)."""
    from ..design import design

    d = design(grp.finger(), cond.Ta, cond.mu, grp.r_obj)
    out = {}
    for gt in JUDGED:
        x = d.grasp_types[gt]
        out[gt] = [float(x.K_min), float(x.K_max)] if x.feasible and math.isfinite(x.K_min) else None
    return out


def systematic_spread(curves: dict[str, dict[str, Any]], grasp_type: str = "3-point") -> dict[str, list[float]]:
    """Half the range of ``S_sim`` across the reference and its variants, per K of the reference [rad].

    Parameters
    ----------
    curves : dict
        Condition name -> :func:`condition_curves`; must hold the reference
        and those of :data:`VARIANT_CONDITIONS` that were run.
    grasp_type : str
        Key of ``AREA_MASKS``.

    Returns
    -------
    dict
        ``{"K": [...], "spread": [...], "n_variants": [...]}`` (the K of the reference).
    """
    grasp_type = choice_arg("grasp_type", grasp_type, tuple(AREA_MASKS))
    if REFERENCE not in curves:
        raise InvalidParameterError("curves", f"must hold the reference condition {REFERENCE!r}")
    ref = curves[REFERENCE]
    spread, nvar = [], []
    for i, K in enumerate(ref["K"]):
        vals = [ref["sim"][grasp_type][i]]
        for v in VARIANT_CONDITIONS:
            cv = curves.get(v)
            if cv is not None and K in cv["K"]:
                vals.append(cv["sim"][grasp_type][cv["K"].index(K)])
        spread.append(0.5 * (max(vals) - min(vals)))
        nvar.append(len(vals) - 1)
    return {"K": list(ref["K"]), "spread": spread, "n_variants": nvar}


def _spread_at(spread: dict[str, list[float]], K: float) -> float:
    Ks = np.asarray(spread["K"])
    return float(spread["spread"][int(np.argmin(np.abs(Ks - K)))])


def _spearman(a: Sequence[float], b: Sequence[float]) -> float | None:
    from scipy.stats import spearmanr

    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    if a.size < 3 or np.ptp(a) == 0 or np.ptp(b) == 0:
        return None
    return float(spearmanr(a, b).statistic)


def judge(curve: dict[str, Any], spread: dict[str, list[float]], grasp_type: str = "3-point") -> dict[str, Any]:
    """Each metric's choice under one condition, with the combined error bars (module docstring).

    Parameters
    ----------
    curve : dict
        :func:`condition_curves` of the condition (with ``metrics``).
    spread : dict
        :func:`systematic_spread` of the same grasp type.
    grasp_type : {"3-point", "4-point"}
        The plane judged.

    Returns
    -------
    dict
        ``K_opt_sim``, ``S_sim_max``, ``error`` (combined error per K [rad]),
        and per metric (``paper``, ``coulomb``): ``K_opt``, ``S_sim_at_K_opt``,
        ``fraction`` (of the best; None if ``S_sim`` is 0 everywhere),
        ``regret`` [rad], ``regret_error`` [rad] and ``verdict`` of the
        method's choice (within Eq. 11's range), the same with the suffix
        ``_area`` for the area's maximiser on every sampled K, ``spearman``
        and ``spearman_band`` (``K`` in :data:`K_BAND`).
    """
    grasp_type = choice_arg("grasp_type", grasp_type, JUDGED)
    Ks = real_list("K", curve["K"]).tolist()
    res = float(curve.get("resolution", 0.0))
    ss = np.asarray(curve["sim"][grasp_type], dtype=float)
    se = np.asarray(curve["sim"][grasp_type + "_se"], dtype=float)
    err = np.array([math.hypot(s, _spread_at(spread, K)) for s, K in zip(se, Ks)])
    i_max = int(np.argmax(ss))
    smax = float(ss[i_max])
    band = [i for i, K in enumerate(Ks) if K_BAND[0] <= K <= K_BAND[1]]
    out: dict[str, Any] = {"K_opt_sim": Ks[i_max] if smax > 0 else None, "S_sim_max": smax, "error": err.tolist(),
                           "metrics": {}}
    rng = curve.get("K_range", {}).get(grasp_type)
    inside = [] if rng is None else [i for i, K in enumerate(Ks) if rng[0] - 1e-9 <= K <= rng[1] + 1e-9]
    out["K_range"] = rng
    def pick(c, cand, in_range):
        i = cand[int(np.argmax(c[cand]))]  # ties: the smallest K
        regret = smax - float(ss[i])
        r_err = math.hypot(err[i], err[i_max]) if i != i_max else 0.0
        if not smax > 2.0 * err[i_max] or smax < MIN_CELLS * res:
            v = "untestable"
        elif not in_range or c[i] <= 0:
            v = "no choice"
        else:
            v = "holds" if regret <= 2.0 * r_err else "fails"
        return i, regret, r_err, v

    for m, cur in curve["metrics"][grasp_type].items():
        c = np.asarray(cur, dtype=float)
        # the method's choice: the largest S on the sampled K inside Eq. (11)'s range
        i, regret, r_err, v = pick(c, inside or list(range(len(Ks))), rng is not None)
        # the area alone: the largest S on every sampled K
        i_a, regret_a, r_err_a, v_a = pick(c, list(range(len(Ks))), True)
        out["metrics"][m] = {
            "K_opt": Ks[i] if c[i] > 0 else None, "S_sim_at_K_opt": float(ss[i]),
            "fraction": float(ss[i] / smax) if smax > 0 else None, "regret": regret, "regret_error": r_err,
            "verdict": v,
            "K_opt_area": Ks[i_a] if c[i_a] > 0 else None,
            "fraction_area": float(ss[i_a] / smax) if smax > 0 else None, "regret_area": regret_a,
            "regret_area_error": r_err_a, "verdict_area": v_a,
            "spearman": _spearman(c, ss), "spearman_band": _spearman(c[band], ss[band])}
    return out


def label_changes(name: str, base: str = REFERENCE) -> dict[str, Any]:
    """Cell by cell, the labels of a condition against those of ``base`` on the cells both simulated.

    Parameters
    ----------
    name, base : str
        Conditions of the same records group (e.g. ``"to rest"`` against the
        reference: does the early decision change a label where contacts creep?).

    Returns
    -------
    dict
        Per K (str): ``n`` cells, ``same_label``, ``same_outcome``, ``changed``
        (``[cell, base outcome, outcome]`` of every changed label).
    """
    from .area import record_label
    from .model import theta2_limits

    allc = conditions()
    a, b = allc[choice_arg("name", name, tuple(allc))], allc[choice_arg("base", base, tuple(allc))]
    if a.group != b.group:
        raise InvalidParameterError("base", f"must share the records of {name!r} (group {a.group!r}), got {b.group!r}")
    grp = GROUPS[a.group]
    g = grp.finger()
    lim = theta2_limits(g)
    _, recs = read_records(grp.path())
    out = {}
    for ca in a.cases():
        cb = next((c for c in b.cases() if c.K == ca.K), None)
        if cb is None:
            continue
        pa, pb = ca.sim_tag() + "|", cb.sim_tag() + "|"
        n = same_l = same_o = 0
        changed = []
        for key, ra in recs.items():
            if not key.startswith(pa):
                continue
            rb = recs.get(pb + key[len(pa):])
            if rb is None:
                continue
            la = record_label(ra, lim, g.L2, tip_fraction=ca.tip)
            lb = record_label(rb, lim, g.L2, tip_fraction=cb.tip)
            n += 1
            same_l += la == lb
            same_o += ra["o"] == rb["o"]
            if la != lb:
                changed.append([key[len(pa):], rb["o"], ra["o"]])
        out[f"{ca.K:g}"] = {"n": n, "same_label": same_l, "same_outcome": same_o, "changed": changed}
    return out


def patched(reference: dict[str, Any], curve: dict[str, Any]) -> dict[str, Any]:
    """The reference's sweep with the K of ``curve`` put in (replaced, or added): how a condition
    that re-runs some K only (the onset, every closing run to rest) changes the reference's verdict.

    Parameters
    ----------
    reference, curve : dict
        :func:`condition_curves` of the reference and of the condition.

    Returns
    -------
    dict
        ``K``, ``sim``, ``metrics`` and ``K_range`` as :func:`condition_curves` gives them, and
        ``from_condition`` (the K taken from ``curve``).
    """
    Ks = sorted(set(reference["K"]) | set(curve["K"]))

    def pick(K, get):
        src = curve if K in curve["K"] else reference
        return get(src)[src["K"].index(K)]

    sim = {k: [pick(K, lambda c: c["sim"][k]) for K in Ks] for k in reference["sim"]}
    met = {gt: {m: [pick(K, lambda c: c["metrics"][gt][m]) for K in Ks] for m in reference["metrics"][gt]}
           for gt in reference["metrics"]}
    return {"K": Ks, "sim": sim, "metrics": met, "K_range": reference["K_range"], "from_condition": list(curve["K"]),
            "resolution": max(reference.get("resolution", 0.0), curve.get("resolution", 0.0))}


def analyse_conditions(names: Sequence[str] | None = None, *, runs: Sequence[dict[str, Any]] = ()) -> dict[str, Any]:
    """The whole analysis: curves of every condition run, the systematic spread and the verdicts.

    Parameters
    ----------
    names : sequence of str, optional
        Conditions (default: all whose records are complete; the others are
        listed under ``"missing"``).
    runs : sequence of dict
        Figures of the campaign's runs (``scripts/sim_conditions.py --log``) to store.

    Returns
    -------
    dict
        ``conditions`` (name -> curve and ``judged``: grasp type -> :func:`judge`; a
        condition that re-runs some K of the reference is judged on the reference's sweep with
        them put in, ``on_reference``: :func:`patched`),
        ``systematic`` (grasp type -> :func:`systematic_spread`), ``missing``, ``runs``.
    """
    allc = conditions()
    names = list(allc) if names is None else [choice_arg("names", n, tuple(allc)) for n in names]
    curves, missing = {}, {}
    for n in names:
        try:
            curves[n] = condition_curves(n)
        except (InvalidParameterError, FileNotFoundError) as exc:
            missing[n] = str(exc)
    spreads = {gt: systematic_spread(curves, gt) for gt in JUDGED} if REFERENCE in curves else {}
    for n, cur in curves.items():
        if allc[n].patch and REFERENCE in curves:
            cur["on_reference"] = patched(curves[REFERENCE], cur)
        cur["judged"] = {gt: judge(cur.get("on_reference", cur), spreads[gt], gt) for gt in JUDGED} if spreads else {}
    checks = {}
    if "to rest" in curves and REFERENCE in curves:
        checks["to rest"] = label_changes("to rest")
    return {"conditions": curves, "systematic": spreads, "missing": missing, "runs": list(runs), "label_checks": checks,
            "variant_conditions": list(VARIANT_CONDITIONS), "K_band": list(K_BAND)}


def load_conditions(path: str | PathLike[str] | None = None) -> dict[str, Any]:
    """Read the stored analysis of the design (``scripts/sim_conditions.py --analyse``).

    Parameters
    ----------
    path : path-like, optional
        Default the package's ``data/sim_conditions.json``.

    Returns
    -------
    dict
        See :func:`analyse_conditions`.
    """
    return read_document(stored_path("sim_conditions.json") if path is None else path,
                         ("conditions", "systematic"), "an analysis of the simulation's conditions")
