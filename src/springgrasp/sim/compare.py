"""The simulated stability area ``S_sim(K)`` against the analytic ``S(K)``:
the analytic curves, each curve's ``K_opt``, its regret and rank correlation,
the verdict, and the stored analysis (``springgrasp/data/sim_area.json``,
written by ``scripts/sim_area_campaign.py``).

The paper chooses the spring that maximises the area ``S(K)`` of the
stability region (Eq. 63, :func:`springgrasp.stability.stability_area`);
:mod:`springgrasp.sim.area_campaign` measures the same area on the simulated
gripper.
"""
from __future__ import annotations

import math
from pathlib import Path
from typing import Any, Sequence

import numpy as np

from .._docstrings import with_parameters
from .._validation import choice_arg, int_arg, real_list, real_scalar
from ..errors import InvalidParameterError
from ..geometry import FingerGeometry, load_geometry
from .area import BIT, adaptive_area, coulomb_labeler, plane_grid
from .._stored import document_loader, stored_path

__all__ = ["METRICS", "analytic_curves", "compare_curves", "verdict", "default_study_path", "load_study",
           "load_finger_study"]

def default_study_path() -> Path:
    """``springgrasp/data/sim_area.json`` inside the package (the analysed campaign)."""
    return Path(__file__).resolve().parent.parent / "data" / "sim_area.json"


load_study = document_loader(
    "load_study", __name__, default_study_path, ":func:`default_study_path`", ("sweeps", "config"), "a study document",
    "Read the analysed campaign (``scripts/sim_area_campaign.py --analyse``).",
    "``config``, ``sweeps`` (``main``, ``mu``, ``ta``, ``fixed``: ``K`` [N m/rad], ``sim``, ``analytic``, "
    "``compare``), ``runs``, ``records``, ``halving`` and ``examples`` (stored closings).")

load_finger_study = document_loader(
    "load_finger_study", __name__, lambda: stored_path("sim_area_fourbar.json"),
    "``springgrasp/data/sim_area_fourbar.json``", ("K", "sim", "analytic", "compare"),
    "a finger's simulated-area document",
    "Read S_sim(K) of the classic four-bar finger against its metrics (``scripts/fingers_sim_area.py --analyse``).",
    "``finger``, ``mu``, ``Ta``, ``r_obj``, ``levels``, ``K`` [N m/rad], ``sim`` (grasp type and grasp type + "
    "``\"_se\"`` -> areas [rad] per K), ``analytic`` (grasp type -> ``paper``, ``coulomb`` -> areas [rad] per K), "
    "``compare`` (grasp type -> :func:`compare_curves`), ``n_records``, ``sim_cpu_s``.")


def verdict(compare: dict[str, Any], S_sim_se: Sequence[float], K_values: Sequence[float], metric: str) -> str:
    """Does ``metric`` pick the right spring?  ``"yes"`` if the simulated area
    at its ``K_opt`` is within two standard errors of the largest simulated
    area, ``"no"`` otherwise, ``"untestable"`` if no K gives a simulated
    stable grasp of the type.

    Parameters
    ----------
    compare : dict
        Output of :func:`compare_curves`.
    S_sim_se : sequence of float
        Standard errors of ``S_sim`` on ``K_values`` [rad].
    K_values : sequence of float
        The sweep [N m/rad].
    metric : str
        Key of ``compare["metrics"]``.

    Returns
    -------
    str
    """
    Ks = real_list("K_values", K_values).tolist()
    S_sim_se = real_list("S_sim_se", S_sim_se, nonnegative=True).tolist()
    m = compare["metrics"][metric]
    if not compare["S_sim_max"] > 0 or compare["S_sim_max"] <= 2.0 * S_sim_se[Ks.index(compare["K_opt_sim"])]:
        return "untestable"
    if m["K_opt"] is None:
        return "no"
    i_opt, i_max = Ks.index(m["K_opt"]), Ks.index(compare["K_opt_sim"])
    tol = 2.0 * math.hypot(S_sim_se[i_opt], S_sim_se[i_max])
    return "yes" if compare["S_sim_max"] - m["S_sim_at_K_opt"] <= tol else "no"


#: Analytic area curves compared with the simulation (see :func:`analytic_curves`).
METRICS = ("paper", "coulomb", "coulomb_feasible", "paper_feasible")


@with_parameters
def analytic_curves(geometry: FingerGeometry | None, K_values: Sequence[float], Ta: float = 1.0, mu: float = 0.5,
                    r_obj: float = 1.5, *, levels: int = 3,
                    object_mode: str = "free") -> dict[str, dict[str, list[float]]]:
    """The analytic areas ``S(K)`` of the 3- and 4-point planes [rad].

    * ``paper`` -- Eq. (63), :func:`springgrasp.stability.stability_area`
      (the book's metric: contact point fixed in space, friction of a closing
      motion);
    * ``coulomb`` -- the Coulomb-aware metric (the book's (C1)-(C4)):
      :func:`springgrasp.stability.stability_area` with ``method="grid",
      metric="coulomb"`` on 400 x 400 cells;
    * ``coulomb_feasible`` -- the same motion (:func:`coulomb_outcomes` with
      its defaults, the metric's walker and lattice), by :func:`adaptive_area`
      (24 x 24 cells, ``levels`` refinements), counting only the states that
      can be set up in the simulation (``object_mode``: the object free on the
      symmetry line, or held fixed in space);
    * ``paper_feasible`` -- the same walker with the paper's sign of friction
      on the trajectories of Eq. (18) (``metric="paper", trajectory="fixed_point"``),
      counting only those states.

    Parameters
    ----------
    <<geometry>>
    K_values : sequence of float
        Stiffnesses [N m/rad].
    <<Ta, mu, r_obj>>
    levels : int
        Refinements of the adaptive areas.
    object_mode : {"free", "fixed"}
        Set-up rule of the ``*_feasible`` curves.

    Returns
    -------
    dict
        ``{grasp_type: {metric: [S per K], metric + "_se": [standard error per K]}}``.
    """
    from ..stability import stability_area

    g = load_geometry(geometry)
    Ks = real_list("K_values", K_values, nonnegative=True).tolist()
    Ta, mu = real_scalar("Ta", Ta, positive=True), real_scalar("mu", mu, nonnegative=True)
    r_obj, levels = real_scalar("r_obj", r_obj, positive=True), int_arg("levels", levels, 0)
    choice_arg("object_mode", object_mode, ("free", "fixed"))
    plane = plane_grid(g, mu, r_obj)
    out: dict[str, dict[str, list[float]]] = {}
    for gt in BIT:
        cur: dict[str, list[float]] = {"paper": [float(v) for v in stability_area(g, gt, np.asarray(Ks), Ta, mu, r_obj)]}
        # the engine's Coulomb-aware area (method b, 400 x 400 cells); its sampling error is below 1e-3 rad
        cur["coulomb"] = [float(v) for v in stability_area(g, gt, np.asarray(Ks), Ta, mu, r_obj, method="grid",
                                                           metric="coulomb", n_theta=400)]
        for name, kw in (("coulomb_feasible", {"feasible_only": True, "object_mode": object_mode}),
                         ("paper_feasible", {"feasible_only": True, "metric": "paper", "trajectory": "fixed_point",
                                             "object_mode": object_mode})):
            res = [adaptive_area(plane, coulomb_labeler(g, gt, K, Ta, mu, r_obj, **kw), levels) for K in Ks]
            cur[name] = [r.area[gt] for r in res]
            cur[name + "_se"] = [r.std_error[gt] for r in res]
        out[gt] = cur
    return out


def compare_curves(K_values: Sequence[float], S_sim: Sequence[float], curves: dict[str, Sequence[float]]) -> dict[str, Any]:
    """``K_opt`` of each curve, the regret of choosing it and its rank correlation with ``S_sim``.

    Parameters
    ----------
    K_values : sequence of float
        Stiffnesses [N m/rad] of the sweep.
    S_sim : sequence of float
        Simulated areas [rad].
    curves : dict
        Metric name -> analytic areas [rad] on the same ``K_values``.

    Returns
    -------
    dict
        ``K_opt_sim``, ``S_sim_max`` and per metric ``K_opt``, ``S_sim_at_K_opt``,
        ``regret`` (``S_sim(K_opt) / max S_sim``; None if ``S_sim`` is 0
        everywhere) and ``spearman`` (None if a curve is constant).
    """
    Ks = real_list("K_values", K_values)
    ss = real_list("S_sim", S_sim)
    if ss.shape != Ks.shape:
        raise InvalidParameterError("S_sim", f"must have one value per K ({Ks.size}), got {ss.size}")
    curves = {name: real_list(f"curves[{name!r}]", cur) for name, cur in curves.items()}
    from scipy.stats import spearmanr

    smax = float(ss.max())
    out: dict[str, Any] = {"K_opt_sim": float(Ks[int(np.argmax(ss))]) if smax > 0 else None, "S_sim_max": smax,
                           "metrics": {}}
    for name, cur in curves.items():
        c = np.asarray(cur, dtype=float)
        i = int(np.argmax(c))
        rho = None
        if np.ptp(c) > 0 and np.ptp(ss) > 0:
            rho = float(spearmanr(c, ss).statistic)
        out["metrics"][name] = {"K_opt": float(Ks[i]) if c.max() > 0 else None, "S_sim_at_K_opt": float(ss[i]),
                                "regret": float(ss[i] / smax) if smax > 0 else None, "spearman": rho}
    return out
