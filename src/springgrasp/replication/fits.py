"""Least-squares fits of the hidden parameters ``d``, ``alpha`` and the
``phi3`` offset to the four numbers of Section 5: fits, not reproductions.

Units: K in [N m/rad], lengths [L], angles in degrees where a name ends in ``_deg``.
"""
from __future__ import annotations

import itertools
import math
from dataclasses import asdict, dataclass
from typing import Any, Sequence

import numpy as np
from numpy.typing import NDArray

from .._validation import int_arg, real_scalar
from ..geometry import TABLE1, FingerGeometry
from ..kinematics import _j2_of_angles, wrap_angle
from ..statics import _stiffness_for_ratio
from .paper import QUANTITIES, paper_targets, section5_inputs
from .conventions import Reading, _gamma, evaluate_readings, quantities, section5_bounds

__all__ = [
    "FitSpec",
    "fit_specs",
    "fit_hidden_parameters",
]

# --------------------------------------------------------------------------- fits
@dataclass(frozen=True)
class FitSpec:
    """Discrete part of a fit: everything of :class:`Reading` except d, alpha, phi3 offset."""

    branch: int = 1
    gamma_def: str = "signed"
    gamma_sign: int = 1
    gamma_offset_deg: float = 0.0
    gamma0_def: str = "table"

    def reading(self, d: float, alpha_deg: float, off_deg: float) -> Reading:
        return Reading(branch=self.branch, gamma_def=self.gamma_def, gamma_sign=self.gamma_sign,
                       gamma_offset_deg=self.gamma_offset_deg, gamma0_def=self.gamma0_def,
                       d=float(d), alpha_deg=float(alpha_deg), phi3_offset_deg=float(off_deg))


def fit_specs() -> list[FitSpec]:
    """Branch (2) x {signed gamma with sign +/-1 and zero 0/180 deg, Table 1 gamma0} (4) + {gamma0 at the initial pose, sign +/-1} (2) = 12."""
    out = []
    for br in (1, -1):
        for gs, go in itertools.product((1, -1), (0.0, 180.0)):
            out.append(FitSpec(br, "signed", gs, go, "table"))
        for gs in (1, -1):
            out.append(FitSpec(br, "signed", gs, 0.0, "initial"))
    return out


def _fit_values(x: NDArray, spec: FitSpec, poses) -> tuple[NDArray, bool]:
    """The four quantities at fit parameters ``x = (d, alpha_deg, offset_deg)``: the loop closure of
    :func:`springgrasp.kinematics.solve_linkage` with a scalar geometry (no :class:`FingerGeometry`
    per evaluation) for the hot loop of the fits, then J2 by the kernel of
    :func:`~springgrasp.kinematics.j2_entries` (tested against :func:`evaluate_readings`)."""
    d, alpha_deg, off_deg = float(max(x[0], 0.0)), float(x[1]), float(x[2])
    th1, th2, R, g = poses
    al = math.radians(alpha_deg)
    a, b, c, L1 = g.a, g.b, g.c, g.L1
    m = d * complex(math.cos(al), math.sin(al))
    phi4 = th1
    phi3 = th1 + th2 + math.radians(off_deg)
    bpt = L1 * np.exp(1j * phi4) - c * np.exp(1j * phi3)
    dv = bpt - m
    dist = np.abs(dv)
    if not np.all(dist > 0):
        return np.full(4, np.nan), False
    cb = (a * a + dist * dist - b * b) / (2.0 * a * dist)
    if not np.all(np.abs(cb) <= 1.0 + 1e-12):
        return np.full(4, np.nan), False
    p1 = np.angle(dv) - spec.branch * np.arccos(np.clip(cb, -1.0, 1.0))
    p2 = np.angle(bpt - (m + a * np.exp(1j * p1)))
    X1, Y1, X2, Y2 = _j2_of_angles(p1, p2, phi3, phi4, d, a, b, c, L1, al)  # Eq. 3b
    gam = _gamma(spec.gamma_def, spec.gamma_sign, spec.gamma_offset_deg, p1, p2)
    gamma0 = gam[4:] if spec.gamma0_def == "initial" else g.gamma0
    dg = wrap_angle(gam[:4] - gamma0)
    return _stiffness_for_ratio(R, 1.0, dg, X1[:4], Y1[:4], X2[:4], Y2[:4]), True


def _fit_residuals(x: NDArray, spec: FitSpec, logt: NDArray, poses) -> NDArray:
    K, closes = _fit_values(x, spec, poses)
    if not closes:
        return np.full(4, 10.0)
    # log(K / K_paper), continued linearly (C1) below K / K_paper = e^-3 so that
    # a negative K is penalised smoothly and the optimiser is pushed to K > 0
    x = K / np.exp(logt)
    x0 = math.exp(-3.0)
    with np.errstate(divide="ignore", invalid="ignore"):
        res = np.where(x > x0, np.log(np.where(x > x0, x, 1.0)), -3.0 + (x - x0) / x0)
    return np.where(np.isfinite(res), res, 10.0)


def fit_hidden_parameters(n_starts: int = 40, specs: Sequence[FitSpec] | None = None, seed: int = 20240601,
                          d_max: float = 3.0, match_tol: float = 0.02, geometry: FingerGeometry = TABLE1
                          ) -> dict[str, Any]:
    """Fit ``d``, ``alpha`` and the phi3 offset to the four paper numbers (Ta = 1).

    Parameters
    ----------
    n_starts : int
        Random starts per spec.
    specs : sequence of FitSpec, optional
        Discrete conventions; default :func:`fit_specs` (12).
    seed : int
        Seed of the random starts.
    d_max : float
        Starts draw ``d`` from [0, d_max] [L].
    match_tol : float
        A fit matches if every ``|K / K_paper - 1| < match_tol``.
    geometry : FingerGeometry
        Lengths (Table 1 default).

    For each :class:`FitSpec` (discrete conventions), ``n_starts`` starts drawn
    uniformly (``d`` in [0, d_max], ``alpha`` and offset in [-180, 180) deg)
    are refined by :func:`scipy.optimize.least_squares` on the residuals
    ``log(K_i / K_paper_i)`` (a negative K is penalised).  Four residuals, three
    parameters: one degree of freedom is left to test the fit.

    Returns
    -------
    dict
        ``fits`` (every converged fit with parameters, values, residuals,
        max relative error), ``matching`` (fits with every ``|K/K_paper - 1| <
        match_tol`` and K > 0), ``n_distinct_matching`` (distinct after rounding
        d to 0.01 and angles to 1 deg), the parameter scatter of the matching
        fits, and a roundness check of the best fits.  These are fits: no
        fitted parameter is stated in the paper.
    """
    n_starts = int_arg("n_starts", n_starts, 1)
    seed = int_arg("seed", seed, 0)
    d_max = real_scalar("d_max", d_max, positive=True)
    match_tol = real_scalar("match_tol", match_tol, positive=True)
    from scipy.optimize import least_squares

    specs = list(fit_specs() if specs is None else specs)
    inp = section5_inputs()
    ref = section5_bounds(inp["mu"], inp["r_obj"], "derived", geometry)
    th1 = np.array([ref[q]["theta1"] for q in QUANTITIES])
    th2 = np.array([ref[q]["theta2"] for q in QUANTITIES])
    poses = (np.concatenate([th1, th1]), np.concatenate([th2, np.zeros(4)]),
             np.array([ref[q]["R"] for q in QUANTITIES]), geometry)
    tgt = paper_targets()
    logt = np.log(tgt)
    rng = np.random.default_rng(seed)
    fits = []
    n_runs = 0
    for spec in specs:
        # starts drawn uniformly, kept only where the linkage closes at all poses (rejection sampling)
        starts = []
        n_drawn = 0
        while len(starts) < n_starts and n_drawn < 200 * n_starts:
            n_drawn += 1
            x0 = np.array([rng.uniform(0, d_max), rng.uniform(-180, 180), rng.uniform(-180, 180)])
            if np.all(_fit_residuals(x0, spec, logt, poses) != 10.0):
                starts.append(x0)
        for x0 in starts:
            n_runs += 1
            sol = least_squares(_fit_residuals, x0, args=(spec, logt, poses), bounds=([0, -np.inf, -np.inf], [5.0, np.inf, np.inf]),
                                x_scale=[0.1, 10.0, 10.0], xtol=1e-12, ftol=1e-12, max_nfev=400)
            d, al, off = sol.x
            al = (al + 180) % 360 - 180
            off = (off + 180) % 360 - 180
            rd = spec.reading(d, al, off)
            K = evaluate_readings([rd], geometry=geometry)[0]
            if not np.all(np.isfinite(K)):
                continue
            rel = K / tgt - 1
            fits.append({
                "spec": asdict(spec), "d": float(d), "alpha_deg": float(al), "phi3_offset_deg": float(off),
                "values": {q: float(v) for q, v in zip(QUANTITIES, K)},
                "log_residuals": {q: float(v) for q, v in zip(QUANTITIES, np.log(np.abs(K)) - logt)},
                "rel_errors": {q: float(v) for q, v in zip(QUANTITIES, rel)},
                "max_abs_rel_error": float(np.max(np.abs(rel))),
                "all_positive": bool(np.all(K > 0)),
                "rms_log_residual": float(np.sqrt(np.mean((np.log(np.abs(K)) - logt) ** 2))),
            })
    fits.sort(key=lambda f: f["max_abs_rel_error"])

    def key(f):
        return (tuple(sorted(f["spec"].items())), round(f["d"], 2), round(f["alpha_deg"]), round(f["phi3_offset_deg"]))

    distinct: dict[tuple, dict] = {}
    for f in fits:  # sorted: the first of a cluster is its best member
        if f["all_positive"]:
            distinct.setdefault(key(f), f)
    dall = list(distinct.values())

    def scatter(group, name):
        v = np.array([f[name] for f in group])
        return {"min": float(v.min()), "max": float(v.max()), "std": float(v.std())} if v.size else None

    def roundness(f):
        dn = round(f["d"] / 0.05) * 0.05
        an = 15 * round(f["alpha_deg"] / 15)
        on = 15 * round(f["phi3_offset_deg"] / 15)
        return {"d_nearest_0.05": dn, "d_off_by": abs(f["d"] - dn),
                "alpha_nearest_15deg": an, "alpha_off_by_deg": abs(f["alpha_deg"] - an),
                "offset_nearest_15deg": on, "offset_off_by_deg": abs(f["phi3_offset_deg"] - on),
                "round": bool(abs(f["d"] - dn) < 0.005 and abs(f["alpha_deg"] - an) < 0.5
                              and abs(f["phi3_offset_deg"] - on) < 0.5)}

    by_tol = {}
    for tol in (match_tol, 0.03, 0.05, 0.10):
        grp = [f for f in dall if f["max_abs_rel_error"] < tol]
        by_tol[f"{tol:g}"] = {"n_fits": sum(1 for f in fits if f["all_positive"] and f["max_abs_rel_error"] < tol),
                              "n_distinct": len(grp),
                              "n_specs": len({tuple(sorted(f["spec"].items())) for f in grp}),
                              "scatter": {k: scatter(grp, k) for k in ("d", "alpha_deg", "phi3_offset_deg")}}
    matching = [f for f in dall if f["max_abs_rel_error"] < match_tol]
    return {
        "kind": "fit (NOT a reproduction): d, alpha and the phi3 offset are not stated in the paper",
        "method": "scipy.optimize.least_squares on log(K_i / K_paper_i), i over the four independent quantities "
                  "(4 residuals, 3 parameters); "
                  f"{n_starts} uniform random starts per discrete spec (seed {seed}), kept where the linkage closes; "
                  f"d in [0, {d_max}] for the starts; distinct = after rounding d to 0.01 and angles to 1 deg",
        "n_specs": len(specs), "n_starts_per_spec": n_starts, "n_runs": n_runs, "n_converged_finite": len(fits),
        "match_tol": match_tol,
        "n_matching": by_tol[f"{match_tol:g}"]["n_fits"], "n_distinct_matching": len(matching),
        "n_distinct_positive": len(dall),
        "by_tolerance": by_tol,
        "best_distinct": [dict(f, roundness=roundness(f)) for f in dall[:15]],
        "fits": fits,
    }
