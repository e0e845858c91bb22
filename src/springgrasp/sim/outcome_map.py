"""The outcome maps: where simulated closings from a grid of the grasp-state
plane end, against the analytic prediction, with the equilibrium-point error
and the halving check.

:func:`run_campaign` returns (and :func:`save_campaign` writes) one JSON
document; the book chapter reads it back with :func:`load_campaign` and never
re-simulates.  Categories used for the comparison (:func:`sim_category`,
:func:`analytic_category`):

* ``"distal"`` -- the finger settles with the distal phalanx alone touching
  (simulated 3-point or 2-point grasp; analytic ``stable`` or ``stuck``): the
  state lies in the stability region of the 3-point analysis;
* ``"enveloping"`` -- the proximal phalanx touches in the end, the distal joint
  off its stop (simulated 4- or 5-point grasp or proximal-only contact;
  analytic ``joint``: the contact reached the distal joint);
* ``"ejection"`` -- no contact left (analytic ``tip``: the contact left the tip);
* ``"limit"`` -- the distal joint ends on its stop (analytic ``limit``, or
  ``release``: the distal contact force would be negative, the spring opens
  the distal phalanx onto its stop).

The simulated category is decided in this order: ejection, then the stop,
then proximal contact (enveloping), then distal-only (distal).
"""
from __future__ import annotations

import math
import time
from os import PathLike
from pathlib import Path
from typing import Any, Callable, Iterable

import numpy as np

from .._validation import choice_arg, int_arg, range_arg, real_list, real_scalar
from ..errors import InvalidParameterError
from ..geometry import FingerGeometry, load_geometry
from ..equilibrium import _eq16_4point, _eq17_3point
from .analytic import equilibrium_3pt, follow
from .._stored import document_loader
from .model import SimParams, theta2_limits
from .run import initial_state, simulate

__all__ = [
    "CATEGORIES", "CATEGORY_OF_OUTCOME", "ANALYTIC_VARIANTS", "setup_bound", "sim_category", "analytic_category",
    "run_campaign", "save_campaign", "load_campaign", "default_data_path", "summarize",
]

CATEGORIES = ("distal", "enveloping", "ejection", "limit")
#: Category of each outcome name of the motion (the table of the book's nomenclature).
CATEGORY_OF_OUTCOME = {"stable": "distal", "stuck": "distal", "joint": "enveloping", "tip": "ejection",
                       "release": "limit", "limit": "limit"}

#: Analytic variants: (trajectory, metric) of :func:`springgrasp.sim.analytic.follow`.
#: ``paper`` is the paper's model (Eq. 18: contact point fixed in space, friction
#: of a closing motion); ``cylinder`` follows the exact trajectory on a fixed
#: cylinder; ``cylinder_coulomb`` also lets the friction sign follow the motion
#: (static friction can hold a state).
ANALYTIC_VARIANTS = {"paper": ("fixed_point", "paper"), "cylinder": ("cylinder", "paper"),
                     "cylinder_coulomb": ("cylinder", "coulomb")}

_LIMIT_TOL = math.radians(1.0)


def default_data_path() -> Path:
    """``springgrasp/data/sim_campaign.json`` inside the package."""
    return Path(__file__).resolve().parent.parent / "data" / "sim_campaign.json"


def sim_category(outcome: str, theta2: float, theta2_range: tuple[float, float]) -> str | None:
    """Comparison category of a simulated outcome (None if infeasible).

    ``"ejection"`` if no contact is left; otherwise ``"limit"`` if the distal
    joint ends on a stop; otherwise ``"enveloping"`` if the proximal phalanx
    touches, ``"distal"`` if only the distal phalanx does.

    Parameters
    ----------
    outcome : str
        :attr:`SimResult.outcome <springgrasp.sim.run.SimResult.outcome>`.
    theta2 : float
        Final distal joint angle [rad] (NaN if unknown).
    theta2_range : (float, float)
        Joint limits of ``theta2`` [rad]; within 1 deg of one counts as on the stop.

    Returns
    -------
    str or None
    """
    theta2 = real_scalar("theta2", theta2, finite=False)
    theta2_range = range_arg("theta2_range", theta2_range)
    if outcome == "infeasible":
        return None
    if outcome == "ejection":
        return "ejection"
    if np.isfinite(theta2) and (theta2 - theta2_range[0] < _LIMIT_TOL or theta2_range[1] - theta2 < _LIMIT_TOL):
        return "limit"
    if outcome in ("3-point", "2-point"):
        return "distal"
    return "enveloping"


def analytic_category(outcome: str) -> str | None:
    """Comparison category of an analytic outcome.

    Parameters
    ----------
    outcome : str
        One of :data:`springgrasp.stability.MOTION_OUTCOMES`.

    Returns
    -------
    str or None
        None for ``singular`` and ``stall``.
    """
    return CATEGORY_OF_OUTCOME.get(outcome)


def setup_bound(theta2: float, r_obj: float, geometry: FingerGeometry | None = None, *, tol: float = 1e-4) -> float:
    """Smallest ``p2 / L2`` at which the contact state ``(theta2, p2)`` can be set
    up with the object free on the symmetry line (:func:`initial_state`); 1 if none.
    Feasibility is monotone in ``p2`` over the plane used here (the cylinder
    clears the proximal phalanx and the palm once the contact is far enough
    out), which the bisection assumes.

    Parameters
    ----------
    theta2 : float
        Distal joint angle [rad].
    r_obj : float
        Object radius [length].
    geometry : FingerGeometry, optional
        Finger geometry; default :data:`springgrasp.TABLE1`.
    tol : float
        Resolution of the bisection in ``p2 / L2``.

    Returns
    -------
    float
    """
    g = load_geometry(geometry)
    theta2, r_obj = real_scalar("theta2", theta2), real_scalar("r_obj", r_obj, positive=True)
    tol = real_scalar("tol", tol, positive=True)
    if not initial_state(theta2, g.L2 * (1 - tol), g, r_obj).feasible:
        return 1.0
    lo, hi = tol, 1 - tol
    if initial_state(theta2, g.L2 * lo, g, r_obj).feasible:
        return lo
    for _ in range(30):
        mid = 0.5 * (lo + hi)
        if initial_state(theta2, g.L2 * mid, g, r_obj).feasible:
            hi = mid
        else:
            lo = mid
    return hi + tol


def _one(args):
    """Worker: one simulation -> the numbers the campaign keeps."""
    t, q, K, Ta, mu, r_obj, gdict, pdict = args
    r = simulate(t, q, load_geometry(gdict), K=K, Ta=Ta, mu=mu, r_obj=r_obj,
                 params=SimParams(**pdict), record_every=10)
    return {"outcome": r.outcome, "settled": bool(r.settled), "theta1": r.theta1, "theta2": r.theta2, "p1": r.p1,
            "p2": r.p2, "y_obj": r.y_obj, "F_palm": r.contacts["palm"], "F_prox": r.contacts["proximal"],
            "F_dist": r.contacts["distal"], "wall_time": r.wall_time, "sim_time": r.sim_time}


def _run_tasks(tasks, workers, progress, counter, label):
    results = [None] * len(tasks)
    if workers <= 1 or len(tasks) < 2:
        for k, tk in enumerate(tasks):
            results[k] = _one(tk)
            counter[0] += 1
            if progress is not None:
                progress(counter[0], counter[1], label)
        return results
    from concurrent.futures import ProcessPoolExecutor, as_completed

    with ProcessPoolExecutor(max_workers=workers) as ex:
        futs = {ex.submit(_one, tk): k for k, tk in enumerate(tasks)}
        for fu in as_completed(futs):
            results[futs[fu]] = fu.result()
            counter[0] += 1
            if progress is not None:
                progress(counter[0], counter[1], label)
    return results


def _grid_from(results, shape):
    keys = ("theta1", "theta2", "p1", "p2", "y_obj", "F_palm", "F_prox", "F_dist", "wall_time", "sim_time")
    res: dict[str, Any] = {k: np.full(shape, np.nan) for k in keys}
    res["outcome"] = np.full(shape, "infeasible", dtype=object)
    res["settled"] = np.zeros(shape, dtype=bool)
    for k, r in enumerate(results):
        i, j = divmod(k, shape[1])
        res["outcome"][i, j] = r["outcome"]
        if r["outcome"] == "infeasible":
            continue
        res["settled"][i, j] = r["settled"]
        for key in keys:
            res[key][i, j] = r[key]
    return res


def _jsonable(x: Any, digits: int | None = None) -> Any:
    if isinstance(x, dict):
        return {str(k): _jsonable(v, digits) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [_jsonable(v, digits) for v in x]
    if isinstance(x, np.ndarray):
        return _jsonable(x.tolist(), digits)
    if isinstance(x, (np.floating, float)):
        v = float(x)
        if not math.isfinite(v):
            return None
        return float(f"{v:.{digits}g}") if digits else v
    if isinstance(x, (np.integer,)):
        return int(x)
    if isinstance(x, (np.bool_,)):
        return bool(x)
    return x


def run_campaign(
    K_values: Iterable[float] = (1.0, 2.5, 4.5),
    *,
    theta2_deg: Iterable[float] = tuple(np.linspace(15.0, 105.0, 8)),
    p2_frac: Iterable[float] = tuple(np.linspace(1 / 16, 15 / 16, 8)),
    Ta: float = 1.0,
    mu: float = 0.5,
    r_obj: float = 1.5,
    geometry: FingerGeometry | None = None,
    params: SimParams | None = None,
    object_modes: Iterable[str] = ("free", "fixed"),
    halving: bool = True,
    halving_stride: int = 2,
    robustness: bool = True,
    fine_shape: tuple[int, int] = (91, 81),
    grid: str = "rectangular",
    workers: int = 1,
    progress: Callable[[int, int, str], None] | None = None,
) -> dict[str, Any]:
    """Simulate a grid of initial contact states for several K and compare.

    Parameters
    ----------
    K_values : iterable of float
        Spring stiffnesses [N m / rad].
    theta2_deg, p2_frac : iterable of float
        Grid of initial states: distal angle [deg] and ``p2 / L2``.
    Ta, mu, r_obj : float
        Motor torque [N m], friction, object radius [length].
    geometry : FingerGeometry, optional
        Default Table 1.
    params : SimParams, optional
        Baseline numerical settings (default ``SimParams()``).
    object_modes : iterable of {"free", "fixed"}
        ``free``: the two-finger gripper with the object free on the symmetry
        line; ``fixed``: one finger, the object held in space.
    halving : bool
        Also re-run every ``halving_stride``-th grid point (free mode) with the
        time step, the damping and the closing rate halved, one at a time.
    halving_stride : int
        See ``halving`` (grid points with ``(i + j) % halving_stride == 0``).
    robustness : bool
        With ``halving``, also re-run those points with the object modelled as
        a sphere (same planar section, MuJoCo's exact sphere-box collider) and
        with the object free to slide sideways (symmetry not enforced).
    fine_shape : (int, int)
        Size of the fine analytic grid drawn under the maps.
    grid : {"rectangular", "feasible"}
        ``rectangular``: the initial states are ``theta2_deg x p2_frac``.
        ``feasible``: for each ``theta2`` the values ``p2_frac`` are positions
        in the band of states that can be set up, ``p2/L2 = b + s (1 - b)``
        with ``b`` from :func:`setup_bound`, so no grid point is wasted on a
        state where the cylinder would overlap the proximal phalanx or the palm.
    workers : int
        Worker processes for the simulations (1: in this process).
    progress : callable, optional
        ``progress(done, total, label)`` after each simulation.

    Returns
    -------
    dict
        JSON-serialisable campaign document (see :func:`summarize` for the
        figures it contains).
    """
    g = load_geometry(geometry)
    Ks = real_list("K_values", K_values, nonnegative=True).tolist()
    th2 = np.radians(real_list("theta2_deg", theta2_deg))
    q = real_list("p2_frac", p2_frac)
    if np.any((q <= 0) | (q >= 1)):
        raise InvalidParameterError("p2_frac", f"must lie in (0, 1), got {float(q[(q <= 0) | (q >= 1)][0])!r}")
    Ta, mu = real_scalar("Ta", Ta, positive=True), real_scalar("mu", mu, nonnegative=True)
    r_obj = real_scalar("r_obj", r_obj, positive=True)
    halving_stride = int_arg("halving_stride", halving_stride, 1)
    fine_shape = (int_arg("fine_shape", fine_shape[0], 2), int_arg("fine_shape", fine_shape[1], 2))
    workers = int_arg("workers", workers, 1)
    grid = choice_arg("grid", grid, ("rectangular", "feasible"))
    object_modes = list(object_modes)
    for m_ in object_modes:
        if m_ not in ("free", "fixed"):
            raise InvalidParameterError("object_modes", f"must contain only 'free' and 'fixed', got {m_!r}")
    p = SimParams() if params is None else params
    if not isinstance(p, SimParams):
        raise InvalidParameterError("params", f"must be a SimParams, got {type(p).__name__}")
    if grid == "feasible":
        lo_b = np.array([setup_bound(t, r_obj, g) for t in th2])
        Q = lo_b[:, None] + q[None, :] * (1.0 - lo_b[:, None])
    else:
        Q = np.broadcast_to(q[None, :], (th2.size, q.size)).copy()
    P2 = Q * g.L2
    lim = theta2_limits(g)
    t_start = time.perf_counter()
    halving_pts = [(i, j) for i in range(th2.size) for j in range(q.size) if (i + j) % halving_stride == 0]
    variants = {"timestep": {"timestep": p.timestep / 2},
                "damping": {"damping": p.damping / 2},
                "closing_rate": {"ramp": p.ramp * 2}}
    if robustness:  # model checks, not halvings: the object's primitive and the enforced symmetry
        variants["sphere_object"] = {"object_shape": "sphere"}
        variants["object_free_x"] = {"object_free_x": True}
    n_feas_half = sum(initial_state(th2[i], P2[i, j], g, r_obj).feasible for i, j in halving_pts)
    counter = [0, len(object_modes) * len(Ks) * th2.size * q.size + (len(variants) * len(Ks) * n_feas_half if halving else 0)]
    doc: dict[str, Any] = {
        "config": {"K_values": Ks, "theta2_deg": np.degrees(th2), "p2_frac": q, "grid": grid, "p2_frac_grid": Q, "Ta": Ta, "mu": mu, "r_obj": r_obj,
                   "geometry": g.to_dict(), "params": p.to_dict(), "modes": object_modes, "theta2_limits_deg": np.degrees(lim)},
        "sim": {}, "analytic": {}, "fine": {}, "curves": {},
    }
    try:  # the K ranges of the library (Section 4.1), for the record
        from ..stiffness import k_ranges

        kr = k_ranges(g, Ta=Ta, mu=mu, r_obj=r_obj)
        doc["k_ranges"] = {name: {"K_min": float(v.K_min), "K_max": float(v.K_max), "feasible": bool(v.feasible)}
                           for name, v in kr.items()}
    except Exception as exc:  # noqa: BLE001 - the library may still be in flux
        doc["k_ranges"] = {"error": f"{type(exc).__name__}: {exc}"}
    gd, pd = g.to_dict(), p.to_dict()
    for object_mode in object_modes:
        doc["sim"][object_mode] = {}
        pm = p.replace(fixed_object=(object_mode == "fixed")).to_dict()
        for K in Ks:
            tasks = [(float(th2[i]), float(P2[i, j]), K, Ta, mu, r_obj, gd, pm)
                     for i in range(th2.size) for j in range(q.size)]
            res = _run_tasks(tasks, workers, progress, counter, f"{object_mode} K={K:g}")
            doc["sim"][object_mode][f"{K:g}"] = _grid_from(res, (th2.size, q.size))
    T = np.broadcast_to(th2[:, None], P2.shape).copy()
    P = P2
    ft = np.linspace(0.0, math.radians(130.0), fine_shape[0])
    fq = np.linspace(0.5 / fine_shape[1], 1 - 0.5 / fine_shape[1], fine_shape[1])
    FT, FP = np.meshgrid(ft, fq * g.L2, indexing="ij")
    codes = {"stable": 0, "stuck": 1, "joint": 2, "tip": 3, "limit": 4, "release": 5, "singular": 6, "stall": 7}
    feas_fine = np.array([[initial_state(a, b, g, r_obj).feasible for b in fq * g.L2] for a in ft])
    doc["fine"] = {"theta2_deg": np.degrees(ft), "p2_frac": fq, "codes": codes, "feasible_free": feas_fine}
    for name, (traj, metric) in ANALYTIC_VARIANTS.items():
        doc["analytic"][name] = {}
        doc["fine"][name] = {}
        for K in Ks:
            a = follow(T, P, K=K, Ta=Ta, mu=mu, r_obj=r_obj, trajectory=traj, geometry=g, theta2_range=lim,
                       metric=metric)
            doc["analytic"][name][f"{K:g}"] = {"outcome": a["outcome"], "theta2": a["theta2"], "p2": a["p2"]}
            fa = follow(FT, FP, K=K, Ta=Ta, mu=mu, r_obj=r_obj, trajectory=traj, geometry=g, theta2_range=lim,
                        metric=metric)
            doc["fine"][name][f"{K:g}"] = np.vectorize(codes.get)(fa["outcome"]).astype(int)
    # the library's own 3-point stability region (springgrasp.stability), when available
    try:
        from ..stability import in_stability_region

        doc["library_region"] = {"source": "springgrasp.stability.in_stability_region(grasp_type='3-point')"}
        doc["fine"]["library"] = {}
        for K in Ks:
            doc["library_region"][f"{K:g}"] = in_stability_region(T, P, g, "3-point", K, Ta, mu, r_obj)
            doc["fine"]["library"][f"{K:g}"] = in_stability_region(FT, FP, g, "3-point", K, Ta, mu, r_obj)
    except Exception as exc:  # noqa: BLE001 - optional: that module is developed alongside
        doc["library_region"] = {"error": f"{type(exc).__name__}: {exc}"}
    ct = np.linspace(0.0, math.radians(130.0), 261)
    doc["curves"] = {"theta2_deg": np.degrees(ct)}
    for K in Ks:
        doc["curves"][f"{K:g}"] = {"e_plus": equilibrium_3pt(ct, K, Ta, mu, g), "e_minus": equilibrium_3pt(ct, K, Ta, -mu, g)}
    if halving:
        base = doc["sim"].get("free")
        feas_pts = [(i, j) for i, j in halving_pts if initial_state(th2[i], P2[i, j], g, r_obj).feasible]
        half: dict[str, Any] = {"points": [[float(np.degrees(th2[i])), float(Q[i, j])] for i, j in feas_pts],
                                "variants": {k: v for k, v in variants.items()}, "runs": {}}
        pfree = p.replace(fixed_object=False)
        for vname, change in variants.items():
            pv = pfree.replace(**change).to_dict()
            half["runs"][vname] = {}
            for K in Ks:
                tasks = [(float(th2[i]), float(P2[i, j]), K, Ta, mu, r_obj, gd, pv) for i, j in feas_pts]
                res = _run_tasks(tasks, workers, progress, counter, f"halving {vname} K={K:g}")
                if base is None:
                    tb = [(float(th2[i]), float(P2[i, j]), K, Ta, mu, r_obj, gd, pfree.to_dict()) for i, j in feas_pts]
                    rb = _run_tasks(tb, workers, None, [0, 0], "")
                    base_out = [r["outcome"] for r in rb]
                    base_p2 = [r["p2"] for r in rb]
                else:
                    base_out = [base[f"{K:g}"]["outcome"][i, j] for i, j in feas_pts]
                    base_p2 = [base[f"{K:g}"]["p2"][i, j] for i, j in feas_pts]
                half["runs"][vname][f"{K:g}"] = {"outcome": [r["outcome"] for r in res], "p2": [r["p2"] for r in res],
                                                 "settled": [r["settled"] for r in res],
                                                 "baseline_outcome": base_out, "baseline_p2": base_p2}
        doc["halving"] = half
    # a few time histories for the chapter: the first state of each category (largest K first)
    doc["examples"] = []
    if "free" in doc["sim"]:
        pfree = p.replace(fixed_object=False)
        seen = set()
        for K in sorted(Ks, reverse=True):
            s = doc["sim"]["free"][f"{K:g}"]
            for i in range(th2.size):
                for j in range(q.size):
                    c = sim_category(s["outcome"][i, j], s["theta2"][i, j], lim)
                    if c is None or c in seen:
                        continue
                    seen.add(c)
                    r = simulate(th2[i], P2[i, j], g, K=K, Ta=Ta, mu=mu, r_obj=r_obj, params=pfree, record_every=10)
                    doc["examples"].append({
                        "K": K, "theta2_deg": float(np.degrees(th2[i])), "p2_frac": float(Q[i, j]), "category": c,
                        "outcome": r.outcome, "L2": g.L2, "history": {k: v for k, v in r.history.items()},
                        "title": (f"K = {K:g}, start theta2 = {np.degrees(th2[i]):.1f} deg, p2/L2 = {Q[i, j]:.3f}: "
                                  f"{r.outcome} ({c})"),
                    })
    doc["total_wall_time"] = time.perf_counter() - t_start
    doc = _jsonable(doc)
    doc["summary"] = summarize(doc)
    return doc


def _arr(x, dtype=float):
    return np.array([[np.nan if v is None else v for v in row] for row in x], dtype=dtype) if dtype is float else np.array(x, dtype=dtype)


def summarize(doc: dict[str, Any]) -> dict[str, Any]:
    """The campaign's figures: agreement per object mode, K, analytic variant and
    category; equilibrium-point errors; time per simulation; halving check.

    Parameters
    ----------
    doc : dict
        Campaign document (as returned by :func:`run_campaign` or read back by
        :func:`load_campaign`).

    Returns
    -------
    dict
    """
    cfg = doc["config"]
    g = load_geometry(cfg["geometry"])
    lim = tuple(math.radians(v) for v in cfg["theta2_limits_deg"])
    Ta, mu = cfg["Ta"], cfg["mu"]
    L2 = g.L2
    out: dict[str, Any] = {"agreement": {}, "equilibrium_error": {}, "time_per_sim": {}, "counts": {}}
    walls = []
    for object_mode, byK in doc["sim"].items():
        out["agreement"][object_mode] = {}
        out["equilibrium_error"][object_mode] = {}
        out["counts"][object_mode] = {}
        for Kk, s in byK.items():
            K = float(Kk)
            oc = np.array(s["outcome"], dtype=object)
            th = _arr(s["theta2"])
            th1 = _arr(s["theta1"])
            pp = _arr(s["p2"])
            wall = _arr(s["wall_time"])
            walls.extend(wall[np.isfinite(wall)].tolist())
            cat_s = np.array([[sim_category(oc[i, j], th[i, j], lim) for j in range(oc.shape[1])] for i in range(oc.shape[0])], dtype=object)
            feas = cat_s != None  # noqa: E711
            vals, cnt = np.unique(oc, return_counts=True)
            out["counts"][object_mode][Kk] = {str(v): int(c) for v, c in zip(vals, cnt)}
            out["counts"][object_mode][Kk]["settled"] = int(np.sum(np.asarray(s["settled"], dtype=bool)))
            out["agreement"][object_mode][Kk] = {}
            for vname, byKa in doc["analytic"].items():
                a = np.array(byKa[Kk]["outcome"], dtype=object)
                cat_a = np.vectorize(analytic_category, otypes=[object])(a)
                n = int(feas.sum())
                agree = (cat_a == cat_s) & feas
                stab_a = cat_a == "distal"
                stab_s = cat_s == "distal"
                per = {}
                for c in CATEGORIES:
                    m = (cat_a == c) & feas
                    per[c] = {"n_analytic": int(m.sum()), "n_sim": int(((cat_s == c) & feas).sum()),
                              "agree": int((agree & m).sum()),
                              "fraction": float((agree & m).sum() / m.sum()) if m.sum() else None}
                out["agreement"][object_mode][Kk][vname] = {
                    "n_feasible": n, "category_agreement": float(agree.sum() / n) if n else None,
                    "stability_agreement": float(((stab_a == stab_s) & feas).sum() / n) if n else None,
                    "per_category": per,
                }
            lib = doc.get("library_region", {}).get(Kk)
            if lib is not None:
                lr = np.array(lib, dtype=bool)
                n = int(feas.sum())
                out["agreement"][object_mode][Kk]["library_3point_region"] = {
                    "n_feasible": n, "stability_agreement": float(((lr == (cat_s == "distal")) & feas).sum() / n) if n else None,
                    "n_in_region": int((lr & feas).sum()), "n_sim_distal": int(((cat_s == "distal") & feas).sum()),
                }
            # equilibrium-point errors of the distal equilibria (settled runs only)
            settled = np.asarray(s["settled"], dtype=bool)
            dmask = np.isin(oc, ["3-point", "2-point"]) & np.isfinite(pp) & (cat_s == "distal") & settled
            e_p = _eq17_3point(np.zeros_like(th), th, K, Ta, mu, g)  # final states, NaN where infeasible
            e_m = _eq17_3point(np.zeros_like(th), th, K, Ta, -mu, g)
            err = np.abs(pp - e_p)[dmask] / L2
            lo, hi = np.minimum(e_p, e_m), np.maximum(e_p, e_m)
            inband = ((pp >= lo - 0.01 * L2) & (pp <= hi + 0.01 * L2))[dmask]
            an = doc["analytic"]["paper"][Kk]
            ap2 = _arr(an["p2"])
            aoc = np.array(an["outcome"], dtype=object)
            both = dmask & (aoc == "stable")
            ac = doc["analytic"]["cylinder_coulomb"][Kk]
            cp2, cth = _arr(ac["p2"]), _arr(ac["theta2"])
            coc = np.array(ac["outcome"], dtype=object)
            bothc = dmask & np.isin(coc, ["stable", "stuck"])
            dist_band = np.maximum(0.0, np.maximum(lo - pp, pp - hi))[dmask] / L2
            e5 = np.abs(pp - (g.L1 - g.L0))[(oc == "5-point") & np.isfinite(pp) & settled] / L2
            m4 = (oc == "4-point") & np.isfinite(pp) & np.isfinite(th1) & settled
            e4 = np.abs(pp[m4] - _eq16_4point(th1[m4], th[m4], K, Ta, mu, g)) / L2
            stat = lambda x: {"n": int(x.size), "median": float(np.median(x)) if x.size else None,
                              "max": float(np.max(x)) if x.size else None}
            out["equilibrium_error"][object_mode][Kk] = {
                "eq17_abs_over_L2": stat(err),
                "in_static_friction_band": {"n": int(inband.size), "inside": int(inband.sum())},
                "distance_to_band_over_L2": stat(dist_band),
                "vs_paper_final_p2_over_L2": stat(np.abs(pp - ap2)[both] / L2),
                "vs_coulomb_final_p2_over_L2": stat(np.abs(pp - cp2)[bothc] / L2),
                "vs_coulomb_final_theta2_deg": stat(np.degrees(np.abs(th - cth))[bothc]),
                "eq15_5point_abs_over_L2": stat(e5),
                "eq16_4point_abs_over_L2": stat(e4),
            }
    w = np.asarray(walls)
    out["time_per_sim"] = {"n": int(w.size), "mean_s": float(w.mean()) if w.size else None,
                           "median_s": float(np.median(w)) if w.size else None, "max_s": float(w.max()) if w.size else None}
    if "halving" in doc:
        hv = {}
        for vname, byK in doc["halving"]["runs"].items():
            same = tot = 0
            dps = []
            changed = []
            for Kk, r in byK.items():
                for pt, o, ob, pv, pb in zip(doc["halving"]["points"], r["outcome"], r["baseline_outcome"], r["p2"], r["baseline_p2"]):
                    tot += 1
                    same += o == ob
                    if o == ob and pv is not None and pb is not None:
                        dps.append(abs(pv - pb) / L2)
                    if o != ob:
                        changed.append({"K": float(Kk), "theta2_deg": pt[0], "p2_frac": pt[1], "baseline": ob, "halved": o})
            hv[vname] = {"n": tot, "same_outcome": same, "fraction": same / tot if tot else None,
                         "max_dp2_over_L2": max(dps) if dps else None, "changed": changed}
        out["halving"] = hv
    out["total_wall_time_s"] = doc.get("total_wall_time")
    return out


def save_campaign(doc: dict[str, Any], path: str | PathLike[str] | None = None) -> Path:
    """Write the campaign document (floats to 7 significant digits; reviewable
    JSON, one member per line).

    Parameters
    ----------
    doc : dict
        Campaign document from :func:`run_campaign`.
    path : path-like, optional
        Output file; default :func:`default_data_path`.

    Returns
    -------
    Path
        The document.
    """
    from .._json import write

    path = default_data_path() if path is None else Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    return write(path, _jsonable(doc, 7))


load_campaign = document_loader(
    "load_campaign", __name__, lambda: default_data_path(), ":func:`default_data_path`", ("sim", "config"),
    "a simulation campaign document", "Read a campaign document written by :func:`save_campaign`.",
    "``config``, ``sim`` (object mode -> K -> outcomes on the grid), ``analytic`` (variant -> K -> "
    "categories), ``fine``, ``curves``, ``k_ranges``, ``halving``, ``examples`` and ``summary``.")
