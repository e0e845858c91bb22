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

Error bars: the sampling standard error of a condition's ``S_sim`` is
combined in quadrature with two systematic spreads, the choices of the
simulation that are not physics of the gripper.  *Labels*: half the range of
the condition's own ``S_sim`` over the fingertip thresholds 0.97, 0.99 and
0.999 of ``L2`` (its own closings relabelled, on the cells its refinement
made).  *Protocol* (:func:`systematic_spread`): half the range of ``S_sim`` at
the same K across the reference and its variants that change the closing
(every closing run to rest, the spring at full K with ``Ta`` ramped, both as
steps), taken at the reference's nearest K with a variant (ties: the larger)
and scaled down by the condition's ``S_sim`` over the reference's there
when that is smaller (a condition with smaller areas gets a smaller spread;
never a larger one than the reference's).

:func:`judge` then gives, per metric, ``K_opt`` (its largest ``S`` on the
condition's K values), the simulated area there as a fraction of the best,
the regret ``max S_sim - S_sim(K_opt)`` [rad], the rank correlation with
``S_sim`` over the whole sweep and over ``K in [2.5, 8]``, and the verdict:
``"holds"`` if the regret is within two combined errors, ``"fails"`` if not,
``"not sampled"`` if no simulated K lies in Eq. (11)'s range;
``"untestable"`` if no K gives a simulated area above two errors (or above
:data:`MIN_CELLS` cells of the condition's finest sampling: a region of one
or two cells, or starts, ranks nothing), ``"no choice"`` if Eq. (11) admits
no K for the grasp type under the condition.
The method's choice is the metric's largest ``S`` on the sampled K that lie
in Eq. (11)'s range, as the design tool chooses; the area's own maximiser on
every sampled K is judged beside it.  A tie goes to the smallest K.
"""
from __future__ import annotations

import math
from os import PathLike
from typing import Any, Sequence

import numpy as np

from .._stored import stored_path
from .._validation import choice_arg, int_arg, real_list, real_scalar
from ..errors import InvalidParameterError
from ..geometry import FingerGeometry
from .area import AREA_MASKS, TIP_FRACTION
from .area_campaign import VARIANTS, campaign_areas, read_records, record_key
from .conditions import GROUPS, N_CURVE, REFERENCE, conditions
from .documents import read_document

__all__ = ["VARIANT_CONDITIONS", "K_BAND", "condition_curves", "systematic_spread", "judge", "analyse_conditions",
           "load_conditions", "settable_release", "label_changes", "patched"]

#: The conditions whose spread about the reference is the systematic error.
VARIANT_CONDITIONS = ("threshold 0.97", "threshold 0.999", "to rest", "Ta ramp", "step")
#: Of those, the ones that change the closing (settling and load), whose spread is carried to the
#: other conditions; the thresholds are applied to every condition's own closings.
PROTOCOL_CONDITIONS = ("to rest", "Ta ramp", "step")
#: The other fingertip thresholds every condition is relabelled with.
LABEL_TIPS = (0.97, 0.999)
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
    sim_tip: dict[str, dict[str, list[float]]] = {f"{t:g}": {gt: [] for gt in AREA_MASKS} for t in LABEL_TIPS}
    n_sims, outcomes = [], []
    if cond.setup != "plane":
        from dataclasses import replace

        from .start_curves import curve_measure

        for c in cases:
            m = curve_measure(cond.setup, c, path, geometry=grp.finger(), r_obj=grp.r_obj, n=N_CURVE)
            for gt in AREA_MASKS:
                sim[gt].append(m["measure"][gt])
                sim[gt + "_se"].append(m["se"][gt])
            for t in LABEL_TIPS:
                mt = curve_measure(cond.setup, replace(c, tip=t), path, geometry=grp.finger(), r_obj=grp.r_obj, n=N_CURVE)
                for gt in AREA_MASKS:
                    sim_tip[f"{t:g}"][gt].append(mt["measure"][gt])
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
            leaf_recs = {k: recs[record_key(c, *k)] for k in a.leaves if record_key(c, *k) in recs}
            outcomes.append(_outcome_counts(list(leaf_recs.values()), grp, c.tip))
            n_sims.append(sum(outcomes[-1].values()))
            for t in LABEL_TIPS:
                for gt, v in _relabelled(leaf_recs, t, cond, grp).items():
                    sim_tip[f"{t:g}"][gt].append(v)
    out = {"name": cond.name, "factor": cond.factor, "label": cond.label, "setup": cond.setup, "group": grp.name,
           "r_obj": grp.r_obj, "K": Ks, "sim": sim, "sim_tip": sim_tip, "n_sims": n_sims, "outcomes": outcomes,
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


#: A verdict whose margin (the deciding quantity over its threshold) lies within this factor of 1 is
#: a knife edge: reported as such.
EDGE = 1.25

#: A largest simulated area below this many cells (or starts) of the condition's finest sampling
#: leaves the condition untestable.
MIN_CELLS = 3


def _relabelled(leaf_recs: dict[tuple, dict[str, Any]], tip: float, cond, grp) -> dict[str, float]:
    """Areas of the same leaves with the fingertip threshold ``tip`` (no new closing: the cells
    are those the condition's own labels refined)."""
    from .area import plane_grid, record_label
    from .model import theta2_limits

    g = grp.finger()
    lim = theta2_limits(g)
    plane = plane_grid(g, cond.mu, grp.r_obj, shift=grp.shift)
    mode = "fixed" if grp.params.replace(**VARIANTS[cond.variant]).fixed_object else "free"
    out = {gt: 0.0 for gt in AREA_MASKS}
    for k, r in leaf_recs.items():
        lab = record_label(r, lim, g.L2, mode, tip_fraction=tip)
        for gt, mask in AREA_MASKS.items():
            if lab & mask:
                out[gt] += plane.cell_area(k[0])
    return out


def _outcome_counts(recs: list[dict[str, Any]], grp, tip: float = TIP_FRACTION) -> dict[str, int]:
    """Counts of :func:`springgrasp.sim.area.outcome_kind` over the closings of a condition's leaves."""
    from .area import outcome_kind
    from .model import theta2_limits

    g = grp.finger()
    lim = theta2_limits(g)
    cnt: dict[str, int] = {}
    for r in recs:
        kind = outcome_kind(r, lim, g.L2, tip_fraction=tip)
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
    """The reference's systematic spread per K [rad], in its two parts.

    ``protocol``: half the range of ``S_sim`` at the same K across the
    reference and its variants that change the closing
    (:data:`PROTOCOL_CONDITIONS`: run to rest, the spring at full K with
    ``Ta`` ramped, both as steps); ``labels``: half the range across the
    fingertip thresholds (:data:`LABEL_TIPS` and the default) applied to the
    reference's own closings; ``spread`` combines them in quadrature.

    Parameters
    ----------
    curves : dict
        Condition name -> :func:`condition_curves`; must hold the reference
        and those of :data:`PROTOCOL_CONDITIONS` that were run.
    grasp_type : str
        Key of ``AREA_MASKS``.

    Returns
    -------
    dict
        ``{"K", "S_ref", "protocol", "labels", "spread", "n_variants"}``, lists over the K of the reference.
    """
    grasp_type = choice_arg("grasp_type", grasp_type, tuple(AREA_MASKS))
    if REFERENCE not in curves:
        raise InvalidParameterError("curves", f"must hold the reference condition {REFERENCE!r}")
    ref = curves[REFERENCE]
    prot, nvar = [], []
    for i, K in enumerate(ref["K"]):
        vals = [ref["sim"][grasp_type][i]]
        for v in PROTOCOL_CONDITIONS:
            cv = curves.get(v)
            if cv is not None and K in cv["K"]:
                vals.append(cv["sim"][grasp_type][cv["K"].index(K)])
        prot.append(0.5 * (max(vals) - min(vals)))
        nvar.append(len(vals) - 1)
    labels = _label_spread(ref, grasp_type)
    return {"K": list(ref["K"]), "S_ref": list(ref["sim"][grasp_type]), "protocol": prot, "labels": labels,
            "spread": [math.hypot(a, b) for a, b in zip(prot, labels)], "n_variants": nvar}


def _label_spread(curve: dict[str, Any], grasp_type: str) -> list[float]:
    """Half the range of a condition's own ``S_sim`` over the fingertip thresholds, per K [rad]."""
    own = curve["sim"][grasp_type]
    tips = curve.get("sim_tip", {})
    out = []
    for i, v in enumerate(own):
        vals = [v] + [t[grasp_type][i] for t in tips.values()]
        out.append(0.5 * (max(vals) - min(vals)))
    return out


def _protocol_at(spread: dict[str, list[float]], K: float, S: float) -> float:
    """The reference's protocol spread at the K nearest to ``K`` that has a variant (ties: the larger
    spread), scaled down by ``S / S_ref`` there for a condition whose area is smaller than the
    reference's (never scaled up: where the reference's area is nearly 0, a ratio would be noise)."""
    cand = [i for i, n in enumerate(spread["n_variants"]) if n > 0 and spread["K"][i] is not None]
    if not cand:
        return 0.0
    d = min(abs(spread["K"][i] - K) for i in cand)
    near = [i for i in cand if abs(abs(spread["K"][i] - K) - d) <= 1e-12]
    i = max(near, key=lambda j: spread["protocol"][j])
    s_ref = spread["S_ref"][i]
    return float(spread["protocol"][i] * (min(1.0, S / s_ref) if s_ref > 0 else 1.0))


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
        ``K_opt_sim_position`` (``"interior"``, ``"smallest K"`` or ``"largest K"`` of the
        sweep; None if ``S_sim`` is 0 everywhere), ``K_opt_sim_bracketed`` (interior, and
        ``S_sim`` at the first and at the last K below the maximum by more than two combined
        errors: the optimum is found in the sweep),
        and per metric (``paper``, ``coulomb``): ``K_opt``, ``S_sim_at_K_opt``,
        ``fraction`` (of the best; None if ``S_sim`` is 0 everywhere),
        ``regret`` [rad], ``regret_error`` [rad] and ``verdict`` of the
        method's choice (within Eq. 11's range), the same with the suffix
        ``_area`` for the area's maximiser on every sampled K, ``margin``
        (and ``margin_area``: the regret over two errors, or the largest area
        over its threshold of testability where that is nearer 1; between
        :data:`EDGE` and its inverse the verdict is a knife edge), ``spearman``
        and ``spearman_band`` (``K`` in :data:`K_BAND`).
    """
    grasp_type = choice_arg("grasp_type", grasp_type, JUDGED)
    Ks = real_list("K", curve["K"]).tolist()
    res = float(curve.get("resolution", 0.0))
    ss = np.asarray(curve["sim"][grasp_type], dtype=float)
    se = np.asarray(curve["sim"][grasp_type + "_se"], dtype=float)
    lab = _label_spread(curve, grasp_type)
    prot = [_protocol_at(spread, K, S) for K, S in zip(Ks, ss)]
    err = np.array([math.sqrt(a * a + b * b + c * c) for a, b, c in zip(se, lab, prot)])
    i_max = int(np.argmax(ss))
    smax = float(ss[i_max])
    band = [i for i, K in enumerate(Ks) if K_BAND[0] <= K <= K_BAND[1]]
    out: dict[str, Any] = {"K_opt_sim": Ks[i_max] if smax > 0 else None, "S_sim_max": smax, "error": err.tolist(),
                           "metrics": {}}
    # where the simulated optimum lies in the sweep, and whether S_sim falls off it beyond two errors on both sides
    below = lambda j: float(ss[j]) < smax - 2.0 * math.hypot(err[j], err[i_max])  # noqa: E731
    out["K_opt_sim_position"] = (None if not smax > 0 else "largest K" if i_max == len(Ks) - 1
                                 else "smallest K" if i_max == 0 else "interior")
    out["K_opt_sim_bracketed"] = bool(smax > 0 and 0 < i_max < len(Ks) - 1 and below(0) and below(len(Ks) - 1))
    rng = curve.get("K_range", {}).get(grasp_type)
    inside = [] if rng is None else [i for i, K in enumerate(Ks) if rng[0] - 1e-9 <= K <= rng[1] + 1e-9]
    out["K_range"] = rng

    def pick(c, cand, status=None):
        i = cand[int(np.argmax(c[cand]))]  # ties: the smallest K
        regret = smax - float(ss[i])
        r_err = math.hypot(err[i], err[i_max]) if i != i_max else 0.0
        margin = None  # the deciding quantity over its threshold (near 1: a knife edge)
        testable = min(smax / (2.0 * err[i_max]) if err[i_max] > 0 else math.inf,
                       smax / (MIN_CELLS * res) if res > 0 else math.inf)
        if status is not None:
            v = status
        elif c[i] <= 0:
            v = "no choice"
        elif not smax > 2.0 * err[i_max] or smax < MIN_CELLS * res:
            v = "untestable"
            margin = testable
        else:
            v = "holds" if regret <= 2.0 * r_err else "fails"
            margin = regret / (2.0 * r_err) if r_err > 0 else (math.inf if regret > 0 else 0.0)
            if 1.0 / EDGE <= testable <= EDGE:  # testable by a hair: that is the edge
                margin = testable
        return i, regret, r_err, v, margin

    status = "no choice" if rng is None else ("not sampled" if not inside else None)
    for m, cur in curve["metrics"][grasp_type].items():
        c = np.asarray(cur, dtype=float)
        # the method's choice: the largest S on the sampled K inside Eq. (11)'s range
        i, regret, r_err, v, mg = pick(c, inside or list(range(len(Ks))), status)
        # the area alone: the largest S on every sampled K
        i_a, regret_a, r_err_a, v_a, mg_a = pick(c, list(range(len(Ks))))
        out["metrics"][m] = {
            "K_opt": Ks[i] if c[i] > 0 else None, "S_sim_at_K_opt": float(ss[i]),
            "fraction": float(ss[i] / smax) if smax > 0 else None, "regret": regret, "regret_error": r_err,
            "verdict": v, "margin": None if mg is None or not math.isfinite(mg) else mg,
            "K_opt_area": Ks[i_a] if c[i_a] > 0 else None,
            "fraction_area": float(ss[i_a] / smax) if smax > 0 else None, "regret_area": regret_a,
            "regret_area_error": r_err_a, "verdict_area": v_a,
            "margin_area": None if mg_a is None or not math.isfinite(mg_a) else mg_a,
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
    sim_tip = {t: {gt: [pick(K, lambda c: c["sim_tip"][t][gt]) for K in Ks] for gt in reference["sim_tip"][t]}
               for t in reference.get("sim_tip", {}) if t in curve.get("sim_tip", {})}
    met = {gt: {m: [pick(K, lambda c: c["metrics"][gt][m]) for K in Ks] for m in reference["metrics"][gt]}
           for gt in reference["metrics"]}
    return {"K": Ks, "sim": sim, "sim_tip": sim_tip, "metrics": met, "K_range": reference["K_range"],
            "from_condition": list(curve["K"]),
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
