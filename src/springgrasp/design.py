"""Stiffness design (Section 5): the K in each grasp type's range
that maximises the area of the stability region, and a robust design over
ranges of friction and object size (beyond the paper).

The procedure of Section 5
--------------------------
1. K range of each grasp type from the R bounds (Eq. 11, Section 4.1) -
   :func:`springgrasp.stiffness.k_ranges`.
2. ``S(K)`` of the stability region (Eq. 63) - method (a) of
   :mod:`springgrasp.stability`.
3. ``K_opt`` = the K in the range that maximises ``S``: a uniform sweep of
   ``n_k`` points over the range, then a bounded scalar search between the
   neighbours of the best sample (tolerance ``xatol``).  The reported
   ``resolution`` is the sweep step.

Conventions:

* A range that reaches ``K <= 0`` is searched on ``K >= 0`` only (a spring
  stiffness is not negative; the ``physical`` flag of the K ranges marks such
  ranges).
* The 5-point equilibrium (Eq. 15) does not depend on K, so neither does
  ``S``; its ``K_opt`` is reported as the **midpoint** of the range (the K
  with the largest margin to both ends), ``S_max`` as the constant area.
* Since the equilibria depend on K only through ``K / Ta`` and Eq. (11) is
  proportional to ``Ta``, ``K_opt`` is exactly proportional to ``Ta``.

The metric
----------
``metric="paper"`` (the default) is the paper's ``S(K)``: Eq. (63), the
boundary integral of :mod:`springgrasp.stability`.  ``metric="coulomb"`` is the
area of the states of the same plane from which the *Coulomb-aware* motion
ends at rest (:func:`springgrasp.stability.stability_area` with
``method="grid", metric="coulomb"``), the rule that predicts the simulated
gripper of :mod:`springgrasp.sim`: the book's rules (C1)-(C4) (simulation
chapter).

It changes the area and the last step, not the ranges: the same K ranges, a sweep over each
range, then a refinement of the best point instead of the bounded search.

* The area (:data:`COULOMB_GRID`) is counted on ``80 x 40`` cells whose cells at the region's
  boundary are split twice (:func:`springgrasp.stability.motion.area_grid_coulomb`, ``levels=2``);
  against the plain count on ``800 x 800`` cells it differs by at most 4.2e-4 rad over the sweeps
  of Table 1 (tests: within 1e-3 rad of ``600 x 600`` cells).  The motion's lattice has 200 steps.
* The area is a step function of ``K`` (a sum of cells), so ``K_opt`` is found by successive
  refinement, not by a continuous search: a sweep of ``n_k`` points (default
  :data:`COULOMB_N_K`, 21), then :data:`COULOMB_ROUNDS` rounds (4; robust design 3) that each
  evaluate ``K_b +- h / 2`` around the best point so far ``K_b`` (spacing ``h`` of the previous
  round) and halve ``h``.  Of equal areas the middle one in ``K`` is taken (a plateau gives its
  middle).  ``K_opt`` is the best of all evaluated points, never worse than the best of the sweep;
  ``K_opt_step``, the final spacing (the sweep step / 16), says how far it is resolved in ``K``.
* ``K_peak`` is the best of the range's points and of the wide sweep's points outside the range
  (21 over ``[0, K_wide]``).

``metric="palm"`` is the area of the 3-point plane from which the closing, with the object
free on the symmetry line and the palm present, ends in a 3-point grasp on the palm
(:func:`springgrasp.stability.palm_motion.area_grid_palm`, the cells of :data:`COULOMB_GRID`);
it is found as the Coulomb-aware optimum is, and on the 4-point plane it is the Coulomb-aware area.
Its 3-point range is that of the palm set-up: the K at which a 3-point grasp on the palm exists
(:func:`springgrasp.stiffness.k_ranges` with ``setup="palm"``), since outside it no closing can
end in one; the 4- and 5-point grasps keep Eq. (11)'s ranges.

The 5-point area (Eq. 15) does not depend on K and is the paper's under every metric.

Robust design
-------------
For samples ``(mu_i, r_j)`` on a grid over the given ranges, the area a
spring ``K`` gives is ``S_ij(K)`` if ``K`` lies in that sample's range of the
grasp type and 0 otherwise (the grasp type does not occur).  Per grasp type
the robust stiffness maximises the worst case ``min_ij S_ij(K)`` (and,
separately, the mean); the resulting grasp type is the one with the largest
worst-case area.  The areas of all samples at one ``K`` are computed in one
vectorised evaluation of method (a) over the planes of the samples
(:func:`springgrasp.stability.boundary.area_rows`).  With ``metric="coulomb"`` the worst case and
the mean are refined together from the best candidates as above, each round evaluating every
sample at the new points (final spacing: the candidates' step / 8); the ends of the robust
interval are evaluated first, since the worst case is 0 outside it and often largest at its end.  The loss against the nominal design is the area the robust
``K`` gives up at the nominal ``(mu, r_obj)``: ``S_nom(K_nominal) -
S_nom(K_worst)``.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any, Callable, Mapping, Sequence

import numpy as np
from numpy.typing import NDArray

from ._validation import choice_arg, int_arg, range_arg, real_scalar
from .equilibrium import EQUILIBRIUM_GRASP_TYPES, Theta1Rule, _theta1_rule
from .errors import InvalidParameterError
from .geometry import FingerGeometry, load_geometry
from .stability import METRICS, GraspPlane
from .stability import boundary as _boundary

__all__ = [
    "DESIGN_GRASP_TYPES",
    "GraspTypeDesign",
    "Design",
    "RobustGraspType",
    "RobustDesign",
    "optimal_stiffness",
    "design",
    "robust_design",
]

#: Grasp types that the design procedure treats (the 2-point grasp is not stable, Section 4.2).
DESIGN_GRASP_TYPES = EQUILIBRIUM_GRASP_TYPES

Progress = Callable[[int, int], None]


def _mu_arg(name: str, mu: Any) -> float:
    mu = real_scalar(name, mu, nonnegative=True)
    if mu > 100:
        raise InvalidParameterError(name, "must be <= 100")
    return mu


#: The Coulomb-aware area of the design (metric "coulomb"): cells of the base grid in
#: ``theta2`` and ``p2``, levels of refinement at the region's boundary and lattice steps of
#: the motion (:func:`springgrasp.stability.motion.area_grid_coulomb`).
COULOMB_GRID = (80, 40, 2, 200)
#: Default sweep points of the Coulomb-aware design (nominal, robust).
COULOMB_N_K = (21, 21)
#: Rounds of the refinement of a Coulomb-aware optimum (nominal, robust; each halves the spacing of K).
COULOMB_ROUNDS = (4, 3)


def _area(plane: GraspPlane, K: NDArray[np.float64], Ta: float, metric: str = "paper") -> NDArray[np.float64]:
    if metric == "palm" and plane.grasp_type == "3-point":
        from .stability import palm_motion as _palm

        n_theta, n_p, levels, _ = COULOMB_GRID
        return _palm.area_grid_palm(plane, np.asarray(K, dtype=float) / Ta, n_theta, n_p, levels)
    if metric in ("coulomb", "palm") and plane.grasp_type != "5-point":
        from .stability import motion as _motion

        n_theta, n_p, levels, n_steps = COULOMB_GRID
        return _motion.area_grid_coulomb(plane, np.asarray(K, dtype=float) / Ta, n_theta, n_p, n_steps, levels)
    return _boundary.area(plane, np.asarray(K, dtype=float) / Ta)


def _best(K: NDArray[np.float64], S: NDArray[np.float64]) -> int:
    """Index of the maximum of ``S``; of several equal maxima, the middle one in the order of ``K``
    (the lower of the two middle ones)."""
    top = np.flatnonzero(S == S.max())
    return int(top[np.argsort(K[top], kind="stable")[(top.size - 1) // 2]])


def _refine(evaluate: Callable[[NDArray[np.float64]], NDArray[np.float64]], K: NDArray[np.float64],
            S: NDArray[np.float64], lo: float, hi: float, h: float, rounds: int):
    """Successive refinement of the maximisers of step-like functions of ``K`` in ``[lo, hi]``.

    ``S`` (objectives x len(K)) holds the functions at the evaluated points ``K`` (a sweep
    of spacing ``h``, and any other points).  Each round puts two new points at ``K_b +- h
    / 2`` around the best point so far ``K_b`` of each function (:func:`_best`: of equal
    values the middle one), inside ``[lo, hi]`` and not evaluated yet, evaluates them
    together (``evaluate(K)`` returns objectives x len(K)) and halves ``h``.  The optimum
    is the best of all evaluated points, so it is never worse than the best of the given
    ones.  A function with no positive value (an area of 0: the grasp type does not occur)
    is not refined.

    Returns
    -------
    K_best, S_best : ndarray (objectives,)
    K_all, S_all : ndarray
        The evaluated points (the given ones first) and the objectives there.
    h : float
        Final spacing of the evaluated ``K`` around each ``K_best`` [N m/rad].
    """
    Ka = np.asarray(K, dtype=float)
    Sa = np.atleast_2d(S)
    for _ in range(rounds if h > 0 else 0):
        h /= 2.0
        new: list[float] = []
        for k in (Ka[_best(Ka, row)] + m * h for row in Sa if row.max() > 0 for m in (-1.0, 1.0)):
            if lo <= k <= hi and not np.any(np.abs(np.concatenate([Ka, new]) - k) <= 1e-9 * h):
                new.append(k)
        if new:
            Ka = np.concatenate([Ka, new])
            Sa = np.concatenate([Sa, np.atleast_2d(evaluate(np.array(new)))], axis=1)
    ib = [_best(Ka, row) for row in Sa]
    return Ka[ib], Sa[np.arange(len(ib)), ib], Ka, Sa, h


def _metric_arg(metric: Any) -> str:
    return choice_arg("metric", metric, METRICS)


def _conditions(geometry: Any, Ta: Any, mu: Any, r_obj: Any, theta1_rule: Any, metric: Any, n_k: Any, robust: bool):
    """The validated conditions of :func:`design` and :func:`robust_design`: ``(geometry, Ta,
    mu, r_obj, theta1_rule, metric, n_k)``, ``n_k`` defaulting by the metric (401 / 201 points
    for the paper's, :data:`COULOMB_N_K` for the Coulomb-aware area)."""
    g = load_geometry(geometry)
    Ta = real_scalar("Ta", Ta, positive=True)
    mu = _mu_arg("mu", mu)
    r_obj = real_scalar("r_obj", r_obj, positive=True)
    rule = _theta1_rule(theta1_rule)
    metric = _metric_arg(metric)
    if n_k is None:
        n_k = ((201 if robust else 401) if metric == "paper" else COULOMB_N_K[int(robust)])
    return g, Ta, mu, r_obj, rule, metric, int_arg("n_k", n_k, 2)


@dataclass(frozen=True)
class _Minimum:
    x: float
    fun: float
    success: bool


def _minimize_bounded(func: Callable[[float], float], x1: float, x2: float, xatol: float,
                      maxiter: int = 500) -> _Minimum:
    """Brent's bounded scalar minimisation (golden section and parabolic steps;
    Forsythe, Malcolm and Moler, *Computer Methods for Mathematical
    Computations*, 1977): the iteration of ``scipy.optimize.minimize_scalar(...,
    method="bounded")``, step for step, so that the command line does not
    need to import SciPy (0.2-0.5 s of its start-up)."""
    sqrt_eps = math.sqrt(2.2e-16)
    golden_mean = 0.5 * (3.0 - math.sqrt(5.0))
    a, b = x1, x2
    fulc = a + golden_mean * (b - a)
    nfc, xf = fulc, fulc
    rat = e = 0.0
    x = xf
    fx = func(x)
    num = 1
    fu = math.inf
    ffulc = fnfc = fx
    xm = 0.5 * (a + b)
    tol1 = sqrt_eps * abs(xf) + xatol / 3.0
    tol2 = 2.0 * tol1
    ok = True
    while abs(xf - xm) > (tol2 - 0.5 * (b - a)):
        golden = True
        if abs(e) > tol1:  # parabolic fit
            golden = False
            r = (xf - nfc) * (fx - ffulc)
            q = (xf - fulc) * (fx - fnfc)
            p = (xf - fulc) * q - (xf - nfc) * r
            q = 2.0 * (q - r)
            if q > 0.0:
                p = -p
            q = abs(q)
            r = e
            e = rat
            if (abs(p) < abs(0.5 * q * r)) and (p > q * (a - xf)) and (p < q * (b - xf)):
                rat = (p + 0.0) / q
                x = xf + rat
                if ((x - a) < tol2) or ((b - x) < tol2):
                    si = float(np.sign(xm - xf)) + ((xm - xf) == 0)
                    rat = tol1 * si
            else:
                golden = True
        if golden:  # golden-section step
            e = (a - xf) if xf >= xm else (b - xf)
            rat = golden_mean * e
        si = float(np.sign(rat)) + (rat == 0)
        x = xf + si * max(abs(rat), tol1)
        fu = func(x)
        num += 1
        if fu <= fx:
            if x >= xf:
                a = xf
            else:
                b = xf
            fulc, ffulc = nfc, fnfc
            nfc, fnfc = xf, fx
            xf, fx = x, fu
        else:
            if x < xf:
                a = x
            else:
                b = x
            if (fu <= fnfc) or (nfc == xf):
                fulc, ffulc = nfc, fnfc
                nfc, fnfc = x, fu
            elif (fu <= ffulc) or (fulc == xf) or (fulc == nfc):
                fulc, ffulc = x, fu
        xm = 0.5 * (a + b)
        tol1 = sqrt_eps * abs(xf) + xatol / 3.0
        tol2 = 2.0 * tol1
        if num >= maxiter:
            ok = False
            break
    if math.isnan(xf) or math.isnan(fx) or math.isnan(fu):
        ok = False
    return _Minimum(float(xf), float(fx), ok)


# --------------------------------------------------------------------------- sweeps
def optimal_stiffness(
    geometry: FingerGeometry | None,
    grasp_type: str,
    K_lo: float,
    K_hi: float,
    Ta: float = 1.0,
    mu: float = 0.5,
    r_obj: float = 1.5,
    *,
    theta1_rule: Theta1Rule = None,
    n_k: int = 401,
    xatol: float | None = None,
    plane: GraspPlane | None = None,
) -> tuple[float, float, NDArray[np.float64], NDArray[np.float64]]:
    """The K in ``[K_lo, K_hi]`` that maximises ``S`` (steps 3-4 of Section 5).

    Parameters
    ----------
    geometry : FingerGeometry or None
        ``None`` takes :data:`springgrasp.TABLE1`.
    grasp_type : {"3-point", "4-point", "5-point"}
    K_lo, K_hi : float
        Search interval [N m/rad].
    Ta : float
        Motor torque [N m], > 0.
    mu : float
        Friction coefficient.
    r_obj : float
        Object radius [L].
    theta1_rule : see :func:`springgrasp.equilibrium.grasp_theta1`
    n_k : int
        Points of the uniform sweep (>= 2).
    xatol : float, optional
        Tolerance of the final bounded search [N m/rad]; default ``1e-6``
        times the scale of the interval.
    plane : GraspPlane, optional
        A prepared plane (then ``geometry, grasp_type, mu, r_obj, theta1_rule``
        are not used).

    Returns
    -------
    K_opt : float
        [N m/rad].
    S_max : float
        [rad].
    K, S : ndarray
        The sampled sweep (``n_k`` points).
    """
    K_lo = real_scalar("K_lo", K_lo, nonnegative=True)
    K_hi = real_scalar("K_hi", K_hi, nonnegative=True)
    if not K_lo <= K_hi:
        raise InvalidParameterError("K_lo", f"must not exceed K_hi, got {K_lo:g} > {K_hi:g}")
    n_k = int_arg("n_k", n_k, 2)
    Ta = real_scalar("Ta", Ta, positive=True)
    if xatol is not None:
        xatol = real_scalar("xatol", xatol, positive=True)
    if plane is None:
        plane = GraspPlane(geometry, grasp_type, mu, r_obj, theta1_rule=theta1_rule)
    return _optimal(plane, K_lo, K_hi, Ta, n_k, xatol)


def _optimal(plane: GraspPlane, K_lo: float, K_hi: float, Ta: float, n_k: int, xatol: float | None,
             S: NDArray[np.float64] | None = None):
    """Kernel of :func:`optimal_stiffness` (trusted input; ``S`` the sweep if already computed)."""
    Ks = np.linspace(K_lo, K_hi, n_k)
    if S is None:
        S = _area(plane, Ks, Ta)
    i = int(np.argmax(S))
    if K_hi == K_lo:
        return K_lo, float(S[0]), Ks, S
    tol = xatol if xatol is not None else 1e-6 * max(abs(K_hi), abs(K_lo), Ta)
    a, b = Ks[max(i - 1, 0)], Ks[min(i + 1, n_k - 1)]
    res = _minimize_bounded(lambda K: -float(_area(plane, np.array(K), Ta)), float(a), float(b), tol)
    if res.success and -res.fun >= S[i]:
        return float(res.x), float(-res.fun), Ks, S
    return float(Ks[i]), float(S[i]), Ks, S


# --------------------------------------------------------------------------- nominal design
@dataclass(frozen=True)
class GraspTypeDesign:
    """Design result of one grasp type.

    Attributes
    ----------
    grasp_type : str
    feasible : bool
        The grasp type can occur and its K range is usable (``K_max > 0``).
    reason : str
        Why not, if not feasible; otherwise empty.
    K_min, K_max : float
        The K range from :func:`springgrasp.stiffness.k_ranges` [N m/rad]
        (NaN if not feasible).
    K_search : tuple of float
        The interval searched: ``[max(K_min, 0), K_max]`` [N m/rad].
    K_opt : float
        Maximiser of ``S`` in the range [N m/rad] (5-point: the midpoint).
    S_max : float
        ``S(K_opt)`` [rad].
    K, S : ndarray
        The sampled curve ``S(K)`` over ``K_search``.
    resolution : float
        Sweep step [N m/rad].
    K_peak, S_peak : float
        Maximiser and maximum of ``S`` over a wide sweep ``[0, K_wide]``
        regardless of the range (NaN for the 5-point grasp).
    note : str
        How ``K_opt`` was chosen when that is not a maximisation.
    K_opt_step : float
        How far ``K_opt`` is resolved [N m/rad]: with the Coulomb-aware area, the spacing
        of the evaluated ``K`` around it after the refinement (module docstring); NaN for
        the paper's metric (a bounded search to ``1e-6`` of the range's scale) and for the
        5-point grasp.
    """

    grasp_type: str
    feasible: bool
    reason: str
    K_min: float
    K_max: float
    K_search: tuple[float, float]
    K_opt: float
    S_max: float
    K: NDArray[np.float64]
    S: NDArray[np.float64]
    resolution: float
    K_peak: float
    S_peak: float
    note: str = ""
    K_opt_step: float = math.nan


@dataclass(frozen=True)
class Design:
    """Result of :func:`design` (Section 5 for one ``Ta``, ``mu``, ``r_obj``).

    Attributes
    ----------
    Ta, mu, r_obj : float
    geometry : FingerGeometry
    grasp_types : dict of str to GraspTypeDesign
    best_grasp_type : str or None
        Feasible grasp type with the largest ``S_max``.
    metric : str
        The area used: ``"paper"`` (Eq. 63) or ``"coulomb"`` (module docstring).
    """

    Ta: float
    mu: float
    r_obj: float
    geometry: FingerGeometry
    grasp_types: dict[str, GraspTypeDesign]
    best_grasp_type: str | None
    metric: str = "paper"


def _k_ranges(geometry: FingerGeometry, mu: Any, r_obj: Any, Ta: float, metric: str = "paper") -> Mapping[str, Any]:
    """The K ranges the design searches: Eq. (11)'s (Section 4.1); with ``metric="palm"`` the 3-point
    range is that of the palm set-up (the K with a 3-point grasp on the palm, ``k_ranges(setup="palm")``),
    the other grasp types keep Eq. (11)'s (their palm set-up is not derived)."""
    from .stiffness import _k_ranges as _stiffness_k_ranges, _palm_k_ranges  # kernels: input validated here

    args = (geometry, np.asarray(Ta, dtype=float), np.asarray(mu, dtype=float), np.asarray(r_obj, dtype=float))
    out = _stiffness_k_ranges(*args, "derived")
    if metric == "palm":
        out = dict(out)
        out["3-point"] = _palm_k_ranges(*args)["3-point"]
    return out


def _range_of(entry: Any, idx: tuple = ()) -> tuple[bool, float, float, str]:
    feas = bool(np.asarray(entry.feasible)[idx]) if np.ndim(entry.feasible) else bool(entry.feasible)
    kmin = float(np.asarray(entry.K_min, dtype=float)[idx]) if np.ndim(entry.K_min) else float(entry.K_min)
    kmax = float(np.asarray(entry.K_max, dtype=float)[idx]) if np.ndim(entry.K_max) else float(entry.K_max)
    reason = entry.reason
    reason = str(np.asarray(reason)[idx]) if np.ndim(reason) else str(reason)
    if feas and not (math.isfinite(kmin) and math.isfinite(kmax)):
        return False, math.nan, math.nan, reason or "the K range is not finite"
    if feas and kmax <= 0:
        return False, kmin, kmax, "the whole K range is K <= 0 (no positive spring stiffness realises this grasp type)"
    return feas, kmin, kmax, reason


def design(
    geometry: FingerGeometry | None = None,
    Ta: float = 1.0,
    mu: float = 0.5,
    r_obj: float = 1.5,
    *,
    theta1_rule: Theta1Rule = None,
    n_k: int | None = None,
    K_wide: float | None = None,
    ranges: Mapping[str, Any] | None = None,
    progress: Progress | None = None,
    metric: str = "paper",
    objective: str = "area",
) -> Design:
    """The design procedure of Section 5 for one set of conditions.

    Parameters
    ----------
    geometry : FingerGeometry or None
        ``None`` takes :data:`springgrasp.TABLE1`.
    Ta : float
        Motor torque [N m], > 0.
    mu : float
        Friction coefficient, >= 0.
    r_obj : float
        Object radius [L], > 0.
    theta1_rule : see :func:`springgrasp.equilibrium.grasp_theta1`
    n_k : int, optional
        Points of the K sweep over each range (>= 2); default 401 (``metric="paper"``)
        or 81 (``"coulomb"``).
    K_wide : float, optional
        Upper end of the range-independent sweep for ``K_peak``; default
        ``10 Ta`` [N m/rad].
    ranges : mapping, optional
        K ranges keyed by grasp type with attributes ``K_min``, ``K_max``,
        ``feasible``, ``reason`` (default: :func:`springgrasp.stiffness.k_ranges`).
    progress : callable, optional
        Called as ``progress(done, total)``.
    metric : {"paper", "coulomb", "palm"}
        The area ``S(K)`` that is maximised: the paper's Eq. (63), the
        Coulomb-aware area or the palm-aware one (module docstring).  Default ``"paper"``.
    objective : {"area", "hold"}
        What the 3-point grasp type's ``K_opt`` maximises: its area (default) or the hold-weighted
        area ``S_hold`` of the palm-aware motion over the same range
        (:func:`springgrasp.grasp_map.hold_objective`).
    """
    g, Ta, mu, r_obj, rule, metric, n_k = _conditions(geometry, Ta, mu, r_obj, theta1_rule, metric, n_k, robust=False)
    K_wide = 10.0 * Ta if K_wide is None else real_scalar("K_wide", K_wide, positive=True)
    objective = choice_arg("objective", objective, ("area", "hold"))
    d = _design(g, Ta, mu, r_obj, rule, n_k, K_wide, ranges, progress, metric=metric)
    if objective == "hold":
        from .grasp_map import hold_objective

        d = hold_objective(d)
    return d


def _design(g: FingerGeometry, Ta: float, mu: float, r_obj: float, rule: Theta1Rule, n_k: int, K_wide: float,
            ranges: Mapping[str, Any] | None, progress: Progress | None,
            planes: Mapping[str, GraspPlane | None] | None = None, metric: str = "paper") -> Design:
    """Kernel of :func:`design` (trusted input)."""
    if ranges is None:
        ranges = _k_ranges(g, mu, r_obj, Ta, metric)
    out: dict[str, GraspTypeDesign] = {}
    total = len(DESIGN_GRASP_TYPES)
    for n, gt in enumerate(DESIGN_GRASP_TYPES):
        plane = planes.get(gt) if planes is not None else None
        out[gt] = _design_grasp_type(gt, ranges.get(gt), Ta, mu, r_obj, g, rule, n_k, K_wide, plane, metric)
        if progress is not None:
            progress(n + 1, total)
    feas = [m for m in DESIGN_GRASP_TYPES if out[m].feasible]
    best = max(feas, key=lambda m: out[m].S_max) if feas else None
    return Design(Ta, mu, r_obj, g, out, best, metric)


def _plane_or_reason(grasp_type, g, mu, r_obj, theta1_rule) -> tuple[GraspPlane | None, str]:
    try:
        return GraspPlane._trusted(g, grasp_type, mu, r_obj, theta1_rule), ""
    except InvalidParameterError as exc:
        if exc.parameter != "geometry":
            raise
        return None, exc.condition


def _design_grasp_type(grasp_type, entry, Ta, mu, r_obj, g, theta1_rule, n_k, K_wide, plane=None,
                       metric="paper") -> GraspTypeDesign:
    nan = math.nan
    none = np.empty(0)
    if plane is None:
        plane, why = _plane_or_reason(grasp_type, g, mu, r_obj, theta1_rule)
        if plane is None:
            return GraspTypeDesign(grasp_type, False, why, nan, nan, (nan, nan), nan, nan, none, none, nan, nan, nan)
    feas, kmin, kmax, reason = _range_of(entry) if entry is not None else (False, nan, nan, "")
    lo, hi = (max(kmin, 0.0), kmax) if feas else (nan, nan)
    coulomb = metric != "paper" and grasp_type != "5-point"  # a step function of K: refined, not searched
    # one vectorised evaluation for the wide sweep and the sweep over the range; the
    # Coulomb-aware design takes the wide sweep outside the range only (inside, the range's
    # own points count)
    if grasp_type == "5-point":
        Kw = none
    else:
        Kw = np.linspace(0.0, K_wide, 201 if metric == "paper" else COULOMB_N_K[1])
        Kw = Kw[~((Kw >= lo) & (Kw <= hi))] if coulomb and feas else Kw
    Ks = np.linspace(lo, hi, n_k) if feas else none
    S_all = _area(plane, np.concatenate([Kw, Ks]), Ta, metric) if (Kw.size + Ks.size) else none
    Sw, S = S_all[:Kw.size], S_all[Kw.size:]
    if grasp_type == "5-point" or not Kw.size:
        K_peak, S_peak = nan, nan
    else:
        K_peak, S_peak = float(Kw[int(np.argmax(Sw))]), float(np.max(Sw))
    if not feas:
        why = ("no K range for this grasp type" if entry is None
               else reason or "this grasp type cannot occur for this object")
        return GraspTypeDesign(grasp_type, False, why, nan, nan, (nan, nan), nan, nan, none, none, nan, K_peak, S_peak)
    note = "" if kmin > 0 else "the K range reaches K <= 0; searched on K >= 0 only"
    res = (hi - lo) / (n_k - 1)
    if grasp_type == "5-point":
        K_opt = 0.5 * (lo + hi)
        S_max = float(_area(plane, np.array(K_opt), Ta))
        note = (note + "; " if note else "") + "S does not depend on K (Eq. 15): K_opt is the midpoint of the range"
        return GraspTypeDesign(grasp_type, True, "", kmin, kmax, (lo, hi), K_opt, S_max, Ks, S, res, K_peak, S_peak, note)
    if not coulomb:
        K_opt, S_max, Ks, S = _optimal(plane, lo, hi, Ta, n_k, None, S)
        return GraspTypeDesign(grasp_type, True, "", kmin, kmax, (lo, hi), K_opt, S_max, Ks, S, res, K_peak, S_peak,
                               note)
    Kb, Sb, Ka, Sa, step = _refine(lambda K: _area(plane, K, Ta, metric), Ks, S, lo, hi, res, COULOMB_ROUNDS[0])
    Kp, Sp = np.concatenate([Kw, Ka]), np.concatenate([Sw, Sa[0]])
    i = _best(Kp, Sp)
    return GraspTypeDesign(grasp_type, True, "", kmin, kmax, (lo, hi), float(Kb[0]), float(Sb[0]), Ks, S, res,
                           float(Kp[i]), float(Sp[i]), note, step if hi > lo else nan)


# --------------------------------------------------------------------------- robust design
@dataclass(frozen=True)
class RobustGraspType:
    """Robust design of one grasp type over the sampled ``(mu, r_obj)``.

    Attributes
    ----------
    grasp_type : str
    K : ndarray
        Candidate stiffnesses [N m/rad] (union of the sampled ranges, K >= 0).
    S_worst, S_mean : ndarray
        Worst-case and mean area over the samples at each candidate [rad].
    K_worst, worst : float
        Maximiser of the worst case and its value (NaN / 0 if no single K keeps
        the grasp type for every sample).
    K_mean, mean : float
        Maximiser of the mean and its value.
    robust_interval : tuple of float
        Intersection of the sampled K ranges (NaN if empty).
    K_nominal : float
        Nominal design (:func:`design` at the nominal ``mu``, ``r_obj``).
    S_nominal_at_K_nominal, S_nominal_at_K_worst : float
        Area at the nominal conditions with the nominal and the robust K [rad].
    area_loss, area_loss_fraction : float
        ``S_nominal_at_K_nominal - S_nominal_at_K_worst`` and its ratio to
        ``S_nominal_at_K_nominal``.
    worst_at_K_nominal : float
        Worst case over the samples with the nominal K [rad].
    feasible_fraction : float
        Fraction of the samples for which the grasp type can occur at all.
    """

    grasp_type: str
    K: NDArray[np.float64]
    S_worst: NDArray[np.float64]
    S_mean: NDArray[np.float64]
    K_worst: float
    worst: float
    K_mean: float
    mean: float
    robust_interval: tuple[float, float]
    K_nominal: float
    S_nominal_at_K_nominal: float
    S_nominal_at_K_worst: float
    area_loss: float
    area_loss_fraction: float
    worst_at_K_nominal: float
    feasible_fraction: float


@dataclass(frozen=True)
class RobustDesign:
    """Result of :func:`robust_design`.

    Attributes
    ----------
    Ta : float
    mu_samples, r_obj_samples : ndarray
    nominal : Design
    grasp_types : dict of str to RobustGraspType
    grasp_type : str or None
        Grasp type with the largest worst-case area (None if every worst case is 0).
    grasp_type_mean : str or None
        Grasp type with the largest mean area.
    """

    Ta: float
    mu_samples: NDArray[np.float64]
    r_obj_samples: NDArray[np.float64]
    nominal: Design
    grasp_types: dict[str, RobustGraspType] = field(default_factory=dict)
    grasp_type: str | None = None
    grasp_type_mean: str | None = None


def robust_design(
    geometry: FingerGeometry | None = None,
    Ta: float = 1.0,
    mu: float = 0.5,
    r_obj: float = 1.5,
    *,
    mu_range: Sequence[float] | None = None,
    r_obj_range: Sequence[float] | None = None,
    theta1_rule: Theta1Rule = None,
    n_mu: int = 5,
    n_r: int = 5,
    n_k: int | None = None,
    ranges_fn: Callable[[FingerGeometry, NDArray, NDArray, float], Mapping[str, Any]] | None = None,
    progress: Progress | None = None,
    metric: str = "paper",
) -> RobustDesign:
    """Robust stiffness over ranges of ``mu`` and ``r_obj`` (see the module docstring).

    Parameters
    ----------
    geometry : FingerGeometry or None
        ``None`` takes :data:`springgrasp.TABLE1`.
    Ta, mu, r_obj : float
        Motor torque [N m] and the nominal friction and object radius [L].
    mu_range, r_obj_range : (float, float), optional
        Ranges sampled with ``n_mu`` / ``n_r`` points; if one is omitted its
        nominal value is used alone.
    theta1_rule : see :func:`springgrasp.equilibrium.grasp_theta1`
    n_mu, n_r : int
        Samples of the ranges.
    n_k : int, optional
        Candidate stiffnesses; default 201 (``metric="paper"``) or 41 (``"coulomb"``).
    ranges_fn : callable, optional
        ``ranges_fn(geometry, mu_array, r_array, Ta)`` returning K ranges like
        :func:`springgrasp.stiffness.k_ranges` (the default).
    progress : callable, optional
        ``progress(done, total)``.
    metric : {"paper", "coulomb", "palm"}
        The area of every sample and of the nominal design (see :func:`design`).
    """
    g, Ta, mu, r_obj, rule, metric, n_k = _conditions(geometry, Ta, mu, r_obj, theta1_rule, metric, n_k, robust=True)
    n_mu = int_arg("n_mu", n_mu, 1)
    n_r = int_arg("n_r", n_r, 1)
    if mu_range is None and r_obj_range is None:
        raise InvalidParameterError("mu_range", "give mu_range and/or r_obj_range for a robust design")
    mus = np.array([mu])
    rs = np.array([r_obj])
    if mu_range is not None:
        lo, hi = range_arg("mu_range", mu_range, nonnegative=True)
        if hi > 100:
            raise InvalidParameterError("mu_range", "must be <= 100")
        mus = np.linspace(lo, hi, n_mu) if hi > lo else np.array([lo])
    if r_obj_range is not None:
        lo, hi = range_arg("r_obj_range", r_obj_range, positive=True)
        rs = np.linspace(lo, hi, n_r) if hi > lo else np.array([lo])
    return _robust_design(g, Ta, mu, r_obj, mus, rs, rule, n_k, ranges_fn, progress, metric)


def _worst_and_mean(S: NDArray[np.float64]) -> NDArray[np.float64]:
    """The worst case and the mean over the samples (rows) of ``S_ij(K)``."""
    return np.stack([S.min(axis=0), S.mean(axis=0)])


def _robust_design(g: FingerGeometry, Ta: float, mu: float, r_obj: float, mus: NDArray[np.float64],
                   rs: NDArray[np.float64], theta1_rule: Theta1Rule, n_k: int, ranges_fn, progress,
                   metric: str = "paper") -> RobustDesign:
    """Kernel of :func:`robust_design` (trusted input)."""
    rf = ranges_fn if ranges_fn is not None else (lambda *a: _k_ranges(*a, metric))
    M, Rr = np.meshgrid(mus, rs, indexing="ij")
    ranges = rf(g, M, Rr, Ta)
    nominal_ranges = rf(g, mu, r_obj, Ta)
    n_samples = M.size
    total = len(DESIGN_GRASP_TYPES) * (n_samples + 1)
    done = 0
    nominal_gts: dict[str, GraspTypeDesign] = {}
    robust: dict[str, RobustGraspType] = {}
    for gt in DESIGN_GRASP_TYPES:
        nominal_plane, why = _plane_or_reason(gt, g, mu, r_obj, theta1_rule)
        if nominal_plane is None:
            raise InvalidParameterError("geometry", why)
        nominal_gts[gt] = _design_grasp_type(gt, nominal_ranges.get(gt), Ta, mu, r_obj, g, theta1_rule,
                                             401 if metric == "paper" else COULOMB_N_K[0], 10 * Ta,
                                             plane=nominal_plane, metric=metric)
        done += 1
        if progress is not None:
            progress(done, total)
        entry = ranges.get(gt)
        samples = []
        for idx in np.ndindex(M.shape):
            if entry is None:
                samples.append((False, math.nan, math.nan))
            else:
                feas, kmin, kmax, _ = _range_of(entry, idx)
                samples.append((feas, kmin, kmax))
        feas_s = [s for s in samples if s[0]]
        if feas_s:
            Klo = max(0.0, min(s[1] for s in feas_s))
            Khi = max(s[2] for s in feas_s)
        else:
            Klo, Khi = 0.0, 0.0
        Kc = np.linspace(Klo, Khi, n_k) if Khi > Klo else np.array([Klo])
        # one plane per distinct sample; the 3-point residual does not depend on
        # theta1 when the transmission does not (the paper's with d = 0, T1 = Ta), hence not on r_obj
        planes: dict[tuple, GraspPlane] = {}
        keys = []
        for idx, (feas, _, _) in zip(np.ndindex(M.shape), samples):
            mu_s, r_s = float(M[idx]), float(Rr[idx])
            if gt == "5-point":
                key: tuple = ("5",)
            elif gt == "3-point" and g._theta1_free and theta1_rule in (None, "palm", "tangent") and metric != "palm":
                key = (mu_s,)
            else:
                key = (mu_s, r_s)
            keys.append(key)
            if feas and key not in planes:
                planes[key] = GraspPlane._trusted(g, gt, mu_s, r_s, theta1_rule)
        plane_list = list(planes.values())
        plane_id = {key: i for i, key in enumerate(planes)}
        lo_s = np.array([s[1] if s[0] else np.inf for s in samples])
        hi_s = np.array([s[2] if s[0] else -np.inf for s in samples])
        sid = np.array([plane_id.get(key, -1) for key in keys])

        def sample_areas(K: NDArray[np.float64]) -> NDArray[np.float64]:
            """``S_ij(K)`` (samples x K): one vectorised evaluation over the planes and
            the ``K`` inside each sample's range."""
            K = np.atleast_1d(np.asarray(K, dtype=float))
            inr = (K[None, :] >= lo_s[:, None]) & (K[None, :] <= hi_s[:, None])  # (samples, K)
            out = np.zeros((n_samples, K.size))
            if not plane_list or not inr.any():
                return out
            need = np.zeros((len(plane_list), K.size), bool)
            ok_s = sid >= 0
            np.logical_or.at(need, sid[ok_s], inr[ok_s])
            pid, kk = np.nonzero(need)
            if gt == "5-point" or all(_boundary._constant(p) for p in plane_list):
                vals = np.full(pid.size, float(_boundary.area(plane_list[0], np.array(K[0] / Ta))))
            elif metric != "paper":  # one grid evaluation per plane over the K it needs
                vals = np.empty(pid.size)
                for q in np.unique(pid):
                    sel = pid == q
                    vals[sel] = _area(plane_list[q], K[kk[sel]], Ta, metric)
            else:
                vals = np.empty(pid.size)
                chunk = _boundary._ROWS
                for a in range(0, pid.size, chunk):
                    vals[a:a + chunk] = _boundary.area_rows(plane_list, pid[a:a + chunk], K[kk[a:a + chunk]] / Ta)
            table = np.zeros((len(plane_list), K.size))
            table[pid, kk] = vals
            out[ok_s] = np.where(inr[ok_s], table[sid[ok_s]], 0.0)
            return out

        S_worst, S_mean = _worst_and_mean(sample_areas(Kc))
        done += n_samples
        if progress is not None:
            progress(done, total)

        def refine(curve: NDArray[np.float64], reduce: Callable[[NDArray], NDArray]) -> tuple[float, float]:
            i = int(np.argmax(curve))
            best_k, best_v = float(Kc[i]), float(curve[i])
            if best_v <= 0:
                return math.nan, 0.0
            if Kc.size > 2 and metric == "paper":
                a, b = Kc[max(i - 1, 0)], Kc[min(i + 1, Kc.size - 1)]
                res = _minimize_bounded(lambda K: -float(reduce(sample_areas(np.array([K])))[0]), float(a), float(b),
                                        1e-6 * max(abs(Khi), Ta))
                if res.success and -res.fun > best_v:
                    best_k, best_v = float(res.x), float(-res.fun)
            return best_k, best_v

        if len(feas_s) == n_samples and feas_s:
            ilo, ihi = max(0.0, max(s[1] for s in feas_s)), min(s[2] for s in feas_s)
            interval = (ilo, ihi) if ilo <= ihi else (math.nan, math.nan)
        else:
            interval = (math.nan, math.nan)
        if metric != "paper" and gt != "5-point" and Kc.size > 1:
            # both curves refined together (module docstring), the ends of the robust interval
            # (the worst case is 0 outside it) evaluated first
            ends = np.array([e for e in interval if math.isfinite(e) and Klo <= e <= Khi and not np.any(Kc == e)])
            K0, S0 = Kc, np.stack([S_worst, S_mean])
            if ends.size:
                K0, S0 = np.concatenate([Kc, ends]), np.concatenate([S0, _worst_and_mean(sample_areas(ends))], axis=1)
            Kb, Sb, _, _, _ = _refine(lambda K: _worst_and_mean(sample_areas(K)), K0, S0, Klo, Khi, Kc[1] - Kc[0],
                                      COULOMB_ROUNDS[1])
            (K_worst, worst), (K_mean, mean) = [(float(k), float(v)) if v > 0 else (math.nan, 0.0)
                                                for k, v in zip(Kb, Sb)]
        else:
            K_worst, worst = refine(S_worst, lambda m: m.min(axis=0))
            K_mean, mean = refine(S_mean, lambda m: m.mean(axis=0))
        if gt == "5-point" and worst > 0:
            ok = Kc[S_worst >= worst - 1e-12]
            K_worst = float(0.5 * (ok.min() + ok.max()))
        nom = nominal_gts[gt]
        K_nom = nom.K_opt
        if nom.feasible and math.isfinite(K_worst):
            S_nom_rob = (float(_area(nominal_plane, np.array(K_worst), Ta, metric))
                         if nom.K_search[0] <= K_worst <= nom.K_search[1] else 0.0)
        else:
            S_nom_rob = math.nan
        S_nom_nom = nom.S_max if nom.feasible else math.nan
        loss = S_nom_nom - S_nom_rob if math.isfinite(S_nom_rob) else math.nan
        frac = loss / S_nom_nom if math.isfinite(loss) and S_nom_nom > 0 else math.nan
        if nom.feasible and math.isfinite(K_nom):
            worst_nom = float(sample_areas(np.array([K_nom])).min())
        else:
            worst_nom = math.nan
        robust[gt] = RobustGraspType(gt, Kc, S_worst, S_mean, K_worst, worst, K_mean, mean, interval, K_nom,
                                     S_nom_nom, S_nom_rob, loss, frac, worst_nom, len(feas_s) / n_samples)
    feas_nom = [m for m in DESIGN_GRASP_TYPES if nominal_gts[m].feasible]
    best_nom = max(feas_nom, key=lambda m: nominal_gts[m].S_max) if feas_nom else None
    nominal = Design(Ta, mu, r_obj, g, nominal_gts, best_nom, metric)
    cand = [m for m in DESIGN_GRASP_TYPES if robust[m].worst > 0]
    gt_worst = max(cand, key=lambda m: robust[m].worst) if cand else None
    cand = [m for m in DESIGN_GRASP_TYPES if robust[m].mean > 0]
    gt_mean = max(cand, key=lambda m: robust[m].mean) if cand else None
    return RobustDesign(Ta, mus, rs, nominal, robust, gt_worst, gt_mean)
