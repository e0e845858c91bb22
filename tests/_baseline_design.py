"""Frozen copy of the design module before vectorisation, used only by the
benchmarks and the regression tests as the baseline (not part of the library).

Stiffness design (Section 5): S(K) sweeps, the K in each grasp type's range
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
  stiffness is not negative; the ``physical`` flag marks such ranges).
* The 5-point equilibrium (Eq. 15) does not depend on K, so neither does
  ``S``; its ``K_opt`` is reported as the **midpoint** of the range (the K
  with the largest margin to both ends), ``S_max`` as the constant area.
* Since the equilibria depend on K only through ``K / Ta`` and Eq. (11) is
  proportional to ``Ta``, ``K_opt`` is exactly proportional to ``Ta``.

Robust design
-------------
For samples ``(mu_i, r_j)`` on a grid over the given ranges, the area a
spring ``K`` gives is ``S_ij(K)`` if ``K`` lies in that sample's range of the
grasp type and 0 otherwise (the grasp type does not occur).  Per grasp type
the robust stiffness maximises the worst case ``min_ij S_ij(K)`` (and,
separately, the mean); the resulting grasp type is the one with the largest
worst-case area.  The loss against the nominal design is the area the robust
``K`` gives up at the nominal ``(mu, r_obj)``: ``S_nom(K_nominal) -
S_nom(K_worst)``.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any, Callable, Mapping, Sequence

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.optimize import minimize_scalar

from _baseline_stability import GraspPlane, _arr
from springgrasp.equilibrium import Theta1Rule
from springgrasp.errors import InvalidParameterError
from springgrasp.geometry import FingerGeometry, load_geometry

__all__ = [
    "DESIGN_MODES",
    "ModeDesign",
    "Design",
    "RobustMode",
    "RobustDesign",
    "area_sweep",
    "optimal_stiffness",
    "design",
    "robust_design",
]

#: Grasp types that the design procedure treats (the 2-point grasp is not stable, Section 4.2).
DESIGN_MODES = ("3-point", "4-point", "5-point")

Progress = Callable[[int, int], None]


def _int_arg(name: str, value: Any, lo: int) -> int:
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < lo:
        raise InvalidParameterError(name, f"must be an integer >= {lo}, got {value!r}")
    return int(value)


def _range_arg(name: str, value: Any, *, positive: bool = False, nonnegative: bool = False) -> tuple[float, float]:
    arr = _arr(name, value)
    if arr.shape != (2,):
        raise InvalidParameterError(name, "must be two numbers LO HI")
    lo, hi = float(arr[0]), float(arr[1])
    if lo > hi:
        raise InvalidParameterError(name, f"LO must not exceed HI, got {lo:g} > {hi:g}")
    if positive and not lo > 0:
        raise InvalidParameterError(name, f"must be > 0, got {lo:g}")
    if nonnegative and not lo >= 0:
        raise InvalidParameterError(name, f"must be >= 0, got {lo:g}")
    return lo, hi


def _check_scalar_inputs(Ta: Any, mu: Any, r_obj: Any) -> tuple[float, float, float]:
    Ta_a = _arr("Ta", Ta, positive=True)
    mu_a = _arr("mu", mu, nonnegative=True)
    r_a = _arr("r_obj", r_obj, positive=True)
    for name, a in (("Ta", Ta_a), ("mu", mu_a), ("r_obj", r_a)):
        if a.ndim != 0:
            raise InvalidParameterError(name, "must be a scalar")
    if float(mu_a) > 100:
        raise InvalidParameterError("mu", "must be <= 100")
    return float(Ta_a), float(mu_a), float(r_a)


# --------------------------------------------------------------------------- sweeps
def area_sweep(
    K: ArrayLike,
    Ta: float = 1.0,
    mu: float = 0.5,
    r_obj: float = 1.5,
    mode: str = "3-point",
    geometry: FingerGeometry | None = None,
    theta1_rule: Theta1Rule = None,
    plane: GraspPlane | None = None,
) -> NDArray[np.float64]:
    """``S(K)`` [rad] by the boundary integral (method a), vectorised over ``K``.

    Parameters
    ----------
    K : array_like
        Stiffnesses [N m / rad].
    Ta : float
        Motor torque [N m], > 0.
    mu : float
        Friction coefficient.
    r_obj : float
        Object radius [length unit].
    mode : {"3-point", "4-point", "5-point"}
    geometry : FingerGeometry, optional
    theta1_rule : see :func:`springgrasp.equilibrium.grasp_theta1`
    plane : GraspPlane, optional
        A prepared plane (then ``mu, r_obj, mode, geometry, theta1_rule`` are ignored).
    """
    K = _arr("K", K)
    Ta = float(_arr("Ta", Ta, positive=True))
    if plane is None:
        plane = GraspPlane(mode, geometry, mu, r_obj, theta1_rule)
    return plane.area_boundary(K / Ta)


def optimal_stiffness(
    K_lo: float,
    K_hi: float,
    Ta: float = 1.0,
    mu: float = 0.5,
    r_obj: float = 1.5,
    mode: str = "3-point",
    geometry: FingerGeometry | None = None,
    theta1_rule: Theta1Rule = None,
    n_k: int = 401,
    xatol: float | None = None,
    plane: GraspPlane | None = None,
) -> tuple[float, float, NDArray[np.float64], NDArray[np.float64]]:
    """The K in ``[K_lo, K_hi]`` that maximises ``S`` (steps 3-4 of Section 5).

    Parameters
    ----------
    K_lo, K_hi : float
        Search interval [N m / rad].
    Ta : float
        Motor torque [N m], > 0.
    mu : float
        Friction coefficient.
    r_obj : float
        Object radius [length unit].
    mode : {"3-point", "4-point", "5-point"}
    geometry : FingerGeometry, optional
    theta1_rule : see :func:`springgrasp.equilibrium.grasp_theta1`
    n_k : int
        Points of the uniform sweep (>= 2).
    xatol : float, optional
        Tolerance of the final bounded search [N m / rad]; default ``1e-6``
        times the scale of the interval.
    plane : GraspPlane, optional
        A prepared plane.

    Returns
    -------
    K_opt : float
        [N m / rad].
    S_max : float
        [rad].
    K, S : ndarray
        The sampled sweep (``n_k`` points).
    """
    K_lo = float(_arr("K_lo", K_lo))
    K_hi = float(_arr("K_hi", K_hi))
    if not K_lo <= K_hi:
        raise InvalidParameterError("K_lo", f"must not exceed K_hi, got {K_lo:g} > {K_hi:g}")
    n_k = _int_arg("n_k", n_k, 2)
    Ta = float(_arr("Ta", Ta, positive=True))
    if plane is None:
        plane = GraspPlane(mode, geometry, mu, r_obj, theta1_rule)
    Ks = np.linspace(K_lo, K_hi, n_k)
    S = plane.area_boundary(Ks / Ta)
    i = int(np.argmax(S))
    if K_hi == K_lo:
        return K_lo, float(S[0]), Ks, S
    tol = xatol if xatol is not None else 1e-6 * max(abs(K_hi), abs(K_lo), Ta)
    a, b = Ks[max(i - 1, 0)], Ks[min(i + 1, n_k - 1)]
    res = minimize_scalar(lambda K: -float(plane.area_boundary(K / Ta)), bounds=(a, b), method="bounded",
                          options={"xatol": tol})
    if res.success and -res.fun >= S[i]:
        return float(res.x), float(-res.fun), Ks, S
    return float(Ks[i]), float(S[i]), Ks, S


# --------------------------------------------------------------------------- nominal design
@dataclass(frozen=True)
class ModeDesign:
    """Design result of one grasp type.

    Attributes
    ----------
    mode : str
    feasible : bool
        The grasp type can occur and its K range is usable (``K_max > 0``).
    reason : str
        Why not, if not feasible; otherwise empty.
    K_min, K_max : float
        The K range from :func:`springgrasp.stiffness.k_ranges` [N m / rad]
        (NaN if not feasible).
    K_search : tuple of float
        The interval searched: ``[max(K_min, 0), K_max]`` [N m / rad].
    K_opt : float
        Maximiser of ``S`` in the range [N m / rad] (5-point: the midpoint).
    S_max : float
        ``S(K_opt)`` [rad].
    K, S : ndarray
        The sampled curve ``S(K)`` over ``K_search``.
    resolution : float
        Sweep step [N m / rad].
    K_peak, S_peak : float
        Maximiser and maximum of ``S`` over a wide sweep ``[0, K_wide]``
        regardless of the range (NaN for the 5-point grasp).
    note : str
        How ``K_opt`` was chosen when that is not a maximisation.
    """

    mode: str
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


@dataclass(frozen=True)
class Design:
    """Result of :func:`design` (Section 5 for one ``Ta``, ``mu``, ``r_obj``).

    Attributes
    ----------
    Ta, mu, r_obj : float
    geometry : FingerGeometry
    modes : dict of str to ModeDesign
    best_mode : str or None
        Feasible grasp type with the largest ``S_max``.
    """

    Ta: float
    mu: float
    r_obj: float
    geometry: FingerGeometry
    modes: dict[str, ModeDesign]
    best_mode: str | None


def _lead_ranges(geometry: FingerGeometry, mu: ArrayLike, r_obj: ArrayLike, Ta: float) -> Mapping[str, Any]:
    from springgrasp.stiffness import k_ranges

    return k_ranges(geometry, mu=mu, r_obj=r_obj, Ta=Ta)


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
    Ta: float = 1.0,
    mu: float = 0.5,
    r_obj: float = 1.5,
    geometry: FingerGeometry | None = None,
    theta1_rule: Theta1Rule = None,
    n_k: int = 401,
    K_wide: float | None = None,
    ranges: Mapping[str, Any] | None = None,
    progress: Progress | None = None,
) -> Design:
    """The design procedure of Section 5 for one set of conditions.

    Parameters
    ----------
    Ta : float
        Motor torque [N m], > 0.
    mu : float
        Friction coefficient, >= 0.
    r_obj : float
        Object radius [length unit], > 0.
    geometry : FingerGeometry, optional
    theta1_rule : see :func:`springgrasp.equilibrium.grasp_theta1`
    n_k : int
        Points of the K sweep over each range (>= 2).
    K_wide : float, optional
        Upper end of the range-independent sweep for ``K_peak``; default
        ``10 Ta`` [N m / rad].
    ranges : mapping, optional
        K ranges keyed by grasp type with attributes ``K_min``, ``K_max``,
        ``feasible``, ``reason`` (default: :func:`springgrasp.stiffness.k_ranges`).
    progress : callable, optional
        Called as ``progress(done, total)``.
    """
    Ta, mu, r_obj = _check_scalar_inputs(Ta, mu, r_obj)
    g = load_geometry(geometry)
    n_k = _int_arg("n_k", n_k, 2)
    K_wide = 10.0 * Ta if K_wide is None else float(_arr("K_wide", K_wide, positive=True))
    if ranges is None:
        ranges = _lead_ranges(g, mu, r_obj, Ta)
    out: dict[str, ModeDesign] = {}
    total = len(DESIGN_MODES)
    for n, mode in enumerate(DESIGN_MODES):
        out[mode] = _design_mode(mode, ranges.get(mode), Ta, mu, r_obj, g, theta1_rule, n_k, K_wide)
        if progress is not None:
            progress(n + 1, total)
    feas = [m for m in DESIGN_MODES if out[m].feasible]
    best = max(feas, key=lambda m: out[m].S_max) if feas else None
    return Design(Ta, mu, r_obj, g, out, best)


def _plane_or_reason(mode, g, mu, r_obj, theta1_rule) -> tuple[GraspPlane | None, str]:
    try:
        return GraspPlane(mode, g, mu, r_obj, theta1_rule), ""
    except InvalidParameterError as exc:
        if exc.parameter != "geometry":
            raise
        return None, exc.condition


def _design_mode(mode, entry, Ta, mu, r_obj, g, theta1_rule, n_k, K_wide, plane=None) -> ModeDesign:
    nan = math.nan
    if plane is None:
        plane, why = _plane_or_reason(mode, g, mu, r_obj, theta1_rule)
        if plane is None:
            return ModeDesign(mode, False, why, nan, nan, (nan, nan), nan, nan, np.empty(0), np.empty(0), nan, nan, nan)
    if mode == "5-point":
        K_peak, S_peak = nan, nan
    else:
        Kw = np.linspace(0.0, K_wide, 201)
        Sw = plane.area_boundary(Kw / Ta)
        K_peak, S_peak = float(Kw[int(np.argmax(Sw))]), float(np.max(Sw))
    if entry is None:
        return ModeDesign(mode, False, "no K range for this grasp type", nan, nan, (nan, nan), nan, nan,
                          np.empty(0), np.empty(0), nan, K_peak, S_peak)
    feas, kmin, kmax, reason = _range_of(entry)
    if not feas:
        return ModeDesign(mode, False, reason or "this grasp type cannot occur for this object", kmin if feas else nan,
                          kmax if feas else nan, (nan, nan), nan, nan, np.empty(0), np.empty(0), nan, K_peak, S_peak)
    lo, hi = max(kmin, 0.0), kmax
    note = "" if kmin > 0 else "the K range reaches K <= 0; searched on K >= 0 only"
    if mode == "5-point":
        Ks = np.linspace(lo, hi, n_k)
        S = plane.area_boundary(Ks / Ta)
        K_opt = 0.5 * (lo + hi)
        S_max = float(plane.area_boundary(K_opt / Ta))
        note = (note + "; " if note else "") + "S does not depend on K (Eq. 15): K_opt is the midpoint of the range"
        res = (hi - lo) / (n_k - 1)
        return ModeDesign(mode, True, "", kmin, kmax, (lo, hi), K_opt, S_max, Ks, S, res, K_peak, S_peak, note)
    K_opt, S_max, Ks, S = optimal_stiffness(lo, hi, Ta, mode=mode, n_k=n_k, plane=plane)
    res = (hi - lo) / (n_k - 1)
    return ModeDesign(mode, True, "", kmin, kmax, (lo, hi), K_opt, S_max, Ks, S, res, K_peak, S_peak, note)


# --------------------------------------------------------------------------- robust design
@dataclass(frozen=True)
class RobustMode:
    """Robust design of one grasp type over the sampled ``(mu, r_obj)``.

    Attributes
    ----------
    mode : str
    K : ndarray
        Candidate stiffnesses [N m / rad] (union of the sampled ranges, K >= 0).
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

    mode: str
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
    modes : dict of str to RobustMode
    grasp_type : str or None
        Grasp type with the largest worst-case area (None if every worst case is 0).
    grasp_type_mean : str or None
        Grasp type with the largest mean area.
    """

    Ta: float
    mu_samples: NDArray[np.float64]
    r_obj_samples: NDArray[np.float64]
    nominal: Design
    modes: dict[str, RobustMode] = field(default_factory=dict)
    grasp_type: str | None = None
    grasp_type_mean: str | None = None


def robust_design(
    Ta: float = 1.0,
    mu: float = 0.5,
    r_obj: float = 1.5,
    mu_range: Sequence[float] | None = None,
    r_obj_range: Sequence[float] | None = None,
    geometry: FingerGeometry | None = None,
    theta1_rule: Theta1Rule = None,
    n_mu: int = 5,
    n_r: int = 5,
    n_k: int = 201,
    ranges_fn: Callable[[FingerGeometry, NDArray, NDArray, float], Mapping[str, Any]] | None = None,
    progress: Progress | None = None,
) -> RobustDesign:
    """Robust stiffness over ranges of ``mu`` and ``r_obj`` (see the module docstring).

    Parameters
    ----------
    Ta, mu, r_obj : float
        Motor torque [N m] and the nominal friction and object radius.
    mu_range, r_obj_range : (float, float), optional
        Ranges sampled with ``n_mu`` / ``n_r`` points; if one is omitted its
        nominal value is used alone.
    geometry : FingerGeometry, optional
    theta1_rule : see :func:`springgrasp.equilibrium.grasp_theta1`
    n_mu, n_r : int
        Samples of the ranges.
    n_k : int
        Candidate stiffnesses.
    ranges_fn : callable, optional
        ``ranges_fn(geometry, mu_array, r_array, Ta)`` returning K ranges like
        :func:`springgrasp.stiffness.k_ranges` (the default).
    progress : callable, optional
        ``progress(done, total)``.
    """
    Ta, mu, r_obj = _check_scalar_inputs(Ta, mu, r_obj)
    g = load_geometry(geometry)
    n_mu = _int_arg("n_mu", n_mu, 1)
    n_r = _int_arg("n_r", n_r, 1)
    n_k = _int_arg("n_k", n_k, 2)
    if mu_range is None and r_obj_range is None:
        raise InvalidParameterError("mu_range", "give mu_range and/or r_obj_range for a robust design")
    mus = np.array([mu])
    rs = np.array([r_obj])
    if mu_range is not None:
        lo, hi = _range_arg("mu_range", mu_range, nonnegative=True)
        if hi > 100:
            raise InvalidParameterError("mu_range", "must be <= 100")
        mus = np.linspace(lo, hi, n_mu) if hi > lo else np.array([lo])
    if r_obj_range is not None:
        lo, hi = _range_arg("r_obj_range", r_obj_range, positive=True)
        rs = np.linspace(lo, hi, n_r) if hi > lo else np.array([lo])
    rf = ranges_fn if ranges_fn is not None else _lead_ranges
    M, Rr = np.meshgrid(mus, rs, indexing="ij")
    ranges = rf(g, M, Rr, Ta)
    nominal_ranges = rf(g, mu, r_obj, Ta)
    n_samples = M.size
    total = len(DESIGN_MODES) * (n_samples + 1)
    done = 0
    nominal_modes: dict[str, ModeDesign] = {}
    robust: dict[str, RobustMode] = {}
    for mode in DESIGN_MODES:
        nominal_plane, why = _plane_or_reason(mode, g, mu, r_obj, theta1_rule)
        if nominal_plane is None:
            raise InvalidParameterError("geometry", why)
        nominal_modes[mode] = _design_mode(mode, nominal_ranges.get(mode), Ta, mu, r_obj, g, theta1_rule, 401, 10 * Ta,
                                           plane=nominal_plane)
        done += 1
        if progress is not None:
            progress(done, total)
        entry = ranges.get(mode)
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
        # theta1 when d = 0 (T1 = Ta), hence not on r_obj
        planes: dict[tuple, GraspPlane] = {}
        keys = []
        for idx, (feas, _, _) in zip(np.ndindex(M.shape), samples):
            mu_s, r_s = float(M[idx]), float(Rr[idx])
            if mode == "5-point":
                key: tuple = ("5",)
            elif mode == "3-point" and g.d == 0 and theta1_rule in (None, "palm", "tangent"):
                key = (mu_s,)
            else:
                key = (mu_s, r_s)
            keys.append(key)
            if feas and key not in planes:
                planes[key] = GraspPlane(mode, g, mu_s, r_s, theta1_rule)

        def sample_areas(K: NDArray[np.float64], report: bool = False) -> NDArray[np.float64]:
            nonlocal done
            K = np.atleast_1d(np.asarray(K, dtype=float))
            out = np.zeros((n_samples, K.size))
            cache: dict[tuple, NDArray] = {}
            for s_i, (key, (feas, kmin, kmax)) in enumerate(zip(keys, samples)):
                if feas:
                    if key not in cache:
                        cache[key] = planes[key].area_boundary(K / Ta)
                    out[s_i] = np.where((K >= kmin) & (K <= kmax), cache[key], 0.0)
                if report:
                    done += 1
                    if progress is not None:
                        progress(done, total)
            return out

        Smat = sample_areas(Kc, report=True)
        S_worst = Smat.min(axis=0)
        S_mean = Smat.mean(axis=0)

        def refine(curve: NDArray[np.float64], reduce: Callable[[NDArray], NDArray]) -> tuple[float, float]:
            i = int(np.argmax(curve))
            best_k, best_v = float(Kc[i]), float(curve[i])
            if best_v <= 0:
                return math.nan, 0.0
            if Kc.size > 2:
                a, b = Kc[max(i - 1, 0)], Kc[min(i + 1, Kc.size - 1)]
                res = minimize_scalar(lambda K: -float(reduce(sample_areas(np.array([K])))[0]), bounds=(a, b),
                                      method="bounded", options={"xatol": 1e-6 * max(abs(Khi), Ta)})
                if res.success and -res.fun > best_v:
                    best_k, best_v = float(res.x), float(-res.fun)
            return best_k, best_v

        K_worst, worst = refine(S_worst, lambda m: m.min(axis=0))
        K_mean, mean = refine(S_mean, lambda m: m.mean(axis=0))
        if mode == "5-point" and worst > 0:
            ok = Kc[S_worst >= worst - 1e-12]
            K_worst = float(0.5 * (ok.min() + ok.max()))
        if len(feas_s) == n_samples and feas_s:
            ilo, ihi = max(0.0, max(s[1] for s in feas_s)), min(s[2] for s in feas_s)
            interval = (ilo, ihi) if ilo <= ihi else (math.nan, math.nan)
        else:
            interval = (math.nan, math.nan)
        nom = nominal_modes[mode]
        K_nom = nom.K_opt
        if nom.feasible and math.isfinite(K_worst):
            S_nom_rob = float(nominal_plane.area_boundary(K_worst / Ta)) if nom.K_search[0] <= K_worst <= nom.K_search[1] else 0.0
        else:
            S_nom_rob = math.nan
        S_nom_nom = nom.S_max if nom.feasible else math.nan
        loss = S_nom_nom - S_nom_rob if math.isfinite(S_nom_rob) else math.nan
        frac = loss / S_nom_nom if math.isfinite(loss) and S_nom_nom > 0 else math.nan
        if nom.feasible and math.isfinite(K_nom):
            worst_nom = float(sample_areas(np.array([K_nom])).min())
        else:
            worst_nom = math.nan
        robust[mode] = RobustMode(mode, Kc, S_worst, S_mean, K_worst, worst, K_mean, mean, interval, K_nom,
                                  S_nom_nom, S_nom_rob, loss, frac, worst_nom, len(feas_s) / n_samples)
    feas_nom = [m for m in DESIGN_MODES if nominal_modes[m].feasible]
    best_nom = max(feas_nom, key=lambda m: nominal_modes[m].S_max) if feas_nom else None
    nominal = Design(Ta, mu, r_obj, g, nominal_modes, best_nom)
    cand = [m for m in DESIGN_MODES if robust[m].worst > 0]
    gt = max(cand, key=lambda m: robust[m].worst) if cand else None
    cand = [m for m in DESIGN_MODES if robust[m].mean > 0]
    gt_mean = max(cand, key=lambda m: robust[m].mean) if cand else None
    return RobustDesign(Ta, mus, rs, nominal, robust, gt, gt_mean)
